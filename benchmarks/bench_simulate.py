"""Speed of the 5-DOF simulator: simulated seconds per wall second at the default 5 µs RK4 step,
JIT compile time (reported apart), the ratio against scipy's solve_ivp on the same equations, and
the whole ``bearingdiag simulate`` CLI (start-up included) against a floor process.

Run: ``python benchmarks/bench_simulate.py [--seconds 2] [--ivp-span 0.005] [--cli-seconds 4]``.
Targets (issue 16): RK4 kernel ≥ 15 simulated s per wall s at 5 µs; ``bearingdiag simulate`` of
4 s ≥ 4 simulated s per wall s including start-up; ≥ 50× faster than ``solve_ivp`` (RK45,
max_step per physics.md §3.6: min(1/(20 f_r), traversal/10)). CPU seconds are printed beside
wall seconds: on a shared machine the wall time also counts waiting for a core.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from _common import stage_split

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

_COMPILE_SNIPPET = """
import time, numpy as np
t0 = time.perf_counter()
from bearingdiag.sim import model
from bearingdiag.sim.run import build_problem
pb = build_problem("skf-6205", 1797, "outer", duration_s=0.001)
t1 = time.perf_counter()
out = np.empty((10, model.N_OUT)); oq = np.empty((1, 9))
model.integrate_rk4(pb.y0, pb.par, pb.zeta, pb.dt, 10, out, oq, False, 0)
t2 = time.perf_counter()
print(f"{t1 - t0:.3f} {t2 - t1:.3f}")
"""


def _first_call_s(cache_dir: str) -> tuple[float, float]:
    env = dict(os.environ, NUMBA_CACHE_DIR=cache_dir, PYTHONPATH=str(ROOT))
    res = subprocess.run(
        [sys.executable, "-c", _COMPILE_SNIPPET],
        env=env,
        check=True,
        capture_output=True,
        text=True,
    )
    a, b = res.stdout.split()
    return float(a), float(b)


def main(argv: list[str] | None = None) -> int:
    """Print the figures."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=2.0, help="simulated span for RK4 (s)")
    ap.add_argument("--ivp-span", type=float, default=0.005, help="simulated span for solve_ivp")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--cli-seconds", type=float, default=4.0, help="record length for the CLI run")
    ap.add_argument("--cli-only", action="store_true", help="only the whole-CLI measurement")
    ap.add_argument(
        "--closed-loop",
        action="store_true",
        help="also sweep the SNR of simulate -> analyze (slow, about a minute)",
    )
    args = ap.parse_args(argv)
    if args.closed_loop:
        closed_loop()
        return 0
    if args.cli_only:
        cli_rate(args.cli_seconds, args.repeat)
        return 0

    from scipy.integrate import solve_ivp

    from bearingdiag.sim import model
    from bearingdiag.sim.run import build_problem, simulate

    with tempfile.TemporaryDirectory() as d:
        imp_cold, jit_cold = _first_call_s(d)  # empty cache: compiles
        _imp_warm, jit_warm = _first_call_s(d)  # now loads the cache
    print(
        f"numba JIT compile (cold cache): {jit_cold:.2f} s; cached load: {jit_warm:.3f} s "
        f"(imports + set-up {imp_cold:.2f} s)"
    )

    pb = build_problem("skf-6205", 1797, "outer", duration_s=args.seconds, seed=0)
    n = round(args.seconds / pb.dt)
    out = np.empty((n, model.N_OUT))
    oq = np.empty((1, 9))
    model.integrate_rk4(pb.y0, pb.par, pb.zeta, pb.dt, 100, out, oq, False, 0)  # warm
    best = best_cpu = np.inf
    for _ in range(args.repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        model.integrate_rk4(pb.y0, pb.par, pb.zeta, pb.dt, n, out, oq, False, 0)
        best = min(best, time.perf_counter() - t0)
        best_cpu = min(best_cpu, time.process_time() - c0)
    rk4_rate = args.seconds / best
    print(
        f"RK4 kernel, dt = {pb.dt * 1e6:g} µs, Z = 9, OR defect: {n} steps in {best:.3f} s -> "
        f"{rk4_rate:.1f} simulated s per wall s ({best / n * 1e9:.0f} ns/step; "
        f"{args.seconds / best_cpu:.1f} per CPU s)"
    )

    best_full = np.inf
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        simulate("skf-6205", 1797, "outer", duration_s=args.seconds, seed=0)
        best_full = min(best_full, time.perf_counter() - t0)
    total_sim = args.seconds + 0.1 + 0.002  # record + discarded transient + filter tail
    print(
        f"simulate() end to end ({args.seconds:g} s record + 0.1 s transient, static solve, "
        f"decimation, noise): {best_full:.3f} s -> {total_sim / best_full:.1f} simulated s "
        "per wall s"
    )

    # solve_ivp on the same equations: the compiled RHS (rhs_full) called from RK45.
    f_r = pb.params.resonator_frequency_hz
    max_step = min(1 / (20 * f_r), pb.traversal_s / 10)
    par, zeta = pb.par, pb.zeta

    def fun(t: float, y: np.ndarray) -> np.ndarray:
        return model.rhs_full(t, y, par, zeta)

    fun(0.0, pb.y0)
    span = args.ivp_span
    t0 = time.perf_counter()
    sol = solve_ivp(
        fun,
        (0.0, span),
        pb.y0,
        method="RK45",
        max_step=max_step,
        rtol=1e-6,
        atol=1e-12,
        dense_output=False,
    )
    t_ivp = time.perf_counter() - t0
    n_span = round(span / pb.dt)
    out_s = np.empty((n_span, model.N_OUT))
    t0 = time.perf_counter()
    y_rk4 = model.integrate_rk4(pb.y0, par, zeta, pb.dt, n_span, out_s, oq, False, 0)
    t_rk4_span = time.perf_counter() - t0
    ivp_rate = span / t_ivp
    rel = y_rk4[[0, 1]] - y_rk4[[2, 3]]
    rel_ivp = sol.y[[0, 1], -1] - sol.y[[2, 3], -1]
    print(
        f"solve_ivp RK45 (max_step {max_step * 1e6:.2f} µs = min(1/(20 f_r), traversal/10), "
        f"rtol 1e-6), {span * 1e3:g} ms span: {t_ivp:.3f} s, {sol.nfev} RHS calls -> "
        f"{ivp_rate:.4f} simulated s per wall s"
    )
    print(
        f"  agreement at t = {span * 1e3:g} ms: |Δ(y_s - y_h)| = "
        f"{abs(rel[1] - rel_ivp[1]):.2e} m of {abs(rel[1]):.2e} m (RK4 over the same span took "
        f"{t_rk4_span * 1e3:.2f} ms)"
    )
    print(
        f"RATIO RK4 kernel vs solve_ivp: {rk4_rate / ivp_rate:.0f}x "
        f"(target >= 50x); simulate() vs solve_ivp: {total_sim / best_full / ivp_rate:.0f}x"
    )
    cli = cli_rate(args.cli_seconds, args.repeat)
    print(
        f"TARGET kernel >= 15 simulated s per wall s: {rk4_rate:.1f}; simulate() "
        f"{total_sim / best_full:.1f}; TARGET whole CLI >= 4: {cli:.2f}"
    )
    return 0


_FLOOR = "from bearingdiag.sim.model import _t_half; _t_half(1, 1.0)"


def _child_run(cmd: list[str], env: dict[str, str]) -> tuple[float, float]:
    """Wall and CPU seconds (user + system) of one child process."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, env=env, check=True, capture_output=True)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)


# where the whole process's time goes: the real CLI (main() on its own command line) with
# stamps at the stage boundaries; imports first (the collector paused, as main() pauses it),
# then numba's target set-up (what the floor's one cached call pays) apart from the kernel
SIM_SPLIT = """\
import atexit, sys, time
stamps = {"start": time.time()}
atexit.register(lambda: print(repr(stamps), file=sys.stderr))
from bearingdiag.cli import _common
_common.pause_gc()
import bearingdiag.cli, bearingdiag.sim.run as run, bearingdiag.sim._write as w
stamps["imports"] = time.time()
from bearingdiag.sim.model import _t_half
_t_half(1, 1.0)
stamps["numba"] = time.time()
integrate, write = run._integrate, w.write_simulation
def timed_integrate(*a, **k):
    stamps["setup"] = time.time()
    out = integrate(*a, **k)
    stamps["kernel"] = time.time()
    return out
def timed_write(*a, **k):
    stamps["rest"] = time.time()
    out = write(*a, **k)
    stamps["write"] = time.time()
    return out
run._integrate, w.write_simulation = timed_integrate, timed_write
sys.argv = ["bearingdiag", "simulate", *sys.argv[1:]]
bearingdiag.cli.main()
"""
SIM_STAGES = ("start", "imports", "numba", "setup", "kernel", "rest", "write")


def cli_rate(seconds: float, repeat: int) -> float:
    """``bearingdiag simulate`` of ``seconds`` as a whole process, against a floor process that
    imports numpy and numba and calls one cached compiled function (what any numba program
    pays before it computes); returns the best simulated s per wall s."""
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    sim_s = seconds + 0.1 + 0.002  # record + discarded transient + filter tail
    with tempfile.TemporaryDirectory() as d:
        cmd = [sys.executable, "-m", "bearingdiag", "simulate", "--fault", "outer"]
        cmd += ["--duration", f"{seconds:g}", "--out", str(Path(d) / "s.wav")]
        _child_run(cmd, env)  # fills the numba cache if it is cold
        floor = [sys.executable, "-c", _FLOOR]
        runs = []
        for _ in range(repeat):
            runs.append((_child_run(floor, env), _child_run(cmd, env)))
        splits = [stage_split(SIM_SPLIT, cmd[4:], SIM_STAGES, env) for _ in range(repeat)]
    fw, fc = min(r[0][0] for r in runs), min(r[0][1] for r in runs)
    cw, cc = min(r[1][0] for r in runs), min(r[1][1] for r in runs)
    print(
        f"whole CLI `bearingdiag simulate --duration {seconds:g}` (best of {repeat}): wall "
        f"{cw:.2f} s, CPU {cc:.2f} s -> {sim_s / cw:.2f} simulated s per wall s "
        f"({sim_s / cc:.2f} per CPU s); floor process (numpy + numba + one cached call): wall "
        f"{fw:.2f} s, CPU {fc:.2f} s; CLI / floor: wall {cw / fw:.2f}x, CPU {cc / fc:.2f}x"
    )
    med = {k: statistics.median(r[k] for r in splits) for k in splits[0]}
    print(
        "  where the wall time goes (median per stage of the same number of runs, s): "
        + ", ".join(f"{k} {v:.3f}" for k, v in med.items())
        + " (numba: its target set-up and first cached call, what the floor pays; set-up: "
        "argument parsing, the static solution; kernel: RK4 with the decimation beside it; "
        "rest: noise and truth; exit: the interpreter's shutdown)"
    )
    return sim_s / cw


def closed_loop(seeds: int = 3, duration_s: float = 2.0) -> None:
    """simulate -> bearingdiag.analyze at falling SNR: the lowest SNR every seed is right."""
    from bearingdiag.diagnose.pipeline import analyze
    from bearingdiag.io.recording import Recording
    from bearingdiag.sim.run import simulate

    def verdict(fault: str, seed: int, **noise: float) -> str:
        r = simulate("skf-6205", 1797, fault, duration_s=duration_s, seed=seed, **noise)
        rec = Recording(r.x, r.fs, unit=r.unit, source=f"sim-{fault}-{seed}")
        return analyze(rec, "skf-6205", rpm=1797.0).fault

    want = {"none": "none", "outer": "outer", "inner": "inner", "ball": "ball"}
    for fault in ("outer", "inner", "ball"):
        lowest = None
        for snr in (0, -5, -8, -10, -12, -14, -16, -18, -20):
            got = [verdict(fault, 100 + k, snr_db=snr) for k in range(seeds)]
            ok = all(g == want[fault] for g in got)
            print(f"closed loop {fault:5s} SNR {snr:+4d} dB: {got}")
            if not ok:
                break
            lowest = snr
        print(f"  -> {fault}: correct for all {seeds} seeds down to SNR {lowest} dB (full band)")
    got = [verdict("none", 200 + k) for k in range(10)]
    print(f"closed loop healthy (default 0.01 m/s^2 noise), 10 seeds: {got}")
    got = [verdict("none", 300 + k, noise_rms=0.5) for k in range(5)]
    print(f"closed loop healthy with 0.5 m/s^2 noise (SNR about -18 dB), 5 seeds: {got}")


if __name__ == "__main__":
    raise SystemExit(main())
