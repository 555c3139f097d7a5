"""Start-up and first call of `analyze` against a floor process (issue 16, part 1).

The *floor process* is a 7-line script that imports numpy, scipy.signal and soundfile, reads the
same 10 s, 50 kHz WAV and computes one squared envelope spectrum: what any envelope-analysis tool
written on this stack must pay. Both it and the whole-process ``bearingdiag analyze FILE --json``
are run N times in pairs (alternating, so both see the same machine load); the medians of their
wall time and peak RSS (GNU time's %M of the child alone) are compared. A fresh child process then
times the first ``analyze`` call in a process against a warm one, in-process.

Targets: wall ≤ 1.15× the floor, peak RSS ≤ 1.2× the floor, first call ≤ 1.5× a warm call,
warm call ≤ 0.1 s. Run: ``python benchmarks/bench_startup.py [N]`` (N = 5 paired runs).

The first call's ratio of one child spreads 1.2–1.8× on a shared 2-core machine (README),
so ``--pairs N [--against DIR]`` runs N fresh children of the first/warm timing alone, each
with its CPU time split into user and system time and its minor page faults (the first call
touches ~90 MB of fresh memory, ~24 000 faults, the warm ones ~10: its system time is where
the spread comes from, docs/architecture.md), and with ``--against DIR`` (an export of
another commit, run with ``PYTHONPATH=DIR``) alternates them with the same children of that
tree, so that both see the same minutes; it prints every run (with its CPU-time ratio beside
the wall ratio, and the transparent huge pages the child holds after its first call: numpy
advises them for arrays of 4 MiB or more, and on a virtual machine a 2 MiB first-touch fault
can cost 7-20 ms) and, per tree, the median and the worst ratio and how many runs are within
1.5×, and the same of the CPU ratios (on a loaded machine the wall ratio is the scheduler's
as much as the call's). These children call the library's
``analyze`` as a program embedding it does (no ``pipeline.tables_ahead()``); ``--cli`` adds,
per run, a child whose first call is made as the CLI's ``analyze`` makes it (its heap policy
— since session 27 the 1 MiB limit only for a long or streamed record, before it for every
record — and the raw kurtogram's tables built ahead), against the library child's warm call.

A fresh machine: README's main command (``analyze sample_data/outer.wav --json``) with an
empty severity cache, against the same with a filled one, and with the shipped cache entries
ignored (``$BEARINGDIAG_CACHE_SHIPPED=0``: what a fresh machine ran before they shipped).
"""

from __future__ import annotations

import json
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _common import stage_split

ROOT = Path(__file__).resolve().parents[1]

FLOOR = """\
import sys
import numpy as np
import scipy.signal
import soundfile as sf
x, fs = sf.read(sys.argv[1])
e = np.abs(scipy.signal.hilbert(x - x.mean())) ** 2
ses = np.abs(np.fft.rfft(e - e.mean())) / e.size
"""

MAKE = """\
import sys
sys.path.insert(0, sys.argv[2])
from synth import impulse_train
from bearingdiag.bearing.geometry import load_bearing
from bearingdiag.bearing.kinematics import characteristic_frequencies
from bearingdiag.io import write_sidecar, write_wav
f = characteristic_frequencies(load_bearing("skf-6205"), 1797)
x = impulse_train(f.bpfi_hz, 50000.0, 10.0, f_mod=f.shaft_hz, snr_db=-10, seed=1)
write_wav(sys.argv[1], x, 50000.0, unit="m/s^2")
"""

# first vs warm call in a fresh process (the CLI's own imports done first, as a CLI run does)
IN_PROCESS = """\
import json, sys, time
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.io import read
rec = read(sys.argv[1])
c0 = time.process_time(); t0 = time.perf_counter(); analyze(rec, "skf-6205", rpm=1797.0)
t1 = time.perf_counter(); c1 = time.process_time()
warm, warm_cpu = [], []
for _ in range(5):
    c = time.process_time(); s = time.perf_counter(); analyze(rec, "skf-6205", rpm=1797.0)
    warm.append(time.perf_counter() - s); warm_cpu.append(time.process_time() - c)
warm.sort(); warm_cpu.sort()
print(json.dumps({"first_s": t1 - t0, "warm_s": warm[2], "first_cpu_s": c1 - c0,
                  "warm_cpu_s": warm_cpu[2]}))
"""

# the same, with each call's user and system CPU time and minor page faults (--pairs)
IN_PROCESS_FAULTS = """\
import json, os, resource, sys, time
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.io import read
rec = read(sys.argv[1])
if sys.argv[2:] == ["cli"]:  # the CLI's settings: its heap policy, the tables built ahead
    from bearingdiag import _memory
    from bearingdiag.diagnose.pipeline import tables_ahead  # (an older tree: this child fails)
    if hasattr(_memory, "limit_heap_growth_for"):  # the limit for long or streamed records
        _memory.limit_heap_growth_for(rec.n_samples)
    else:  # before session 27 the CLI fixed it for every record
        _memory.limit_heap_growth()
    tables_ahead()
def one():
    r0 = resource.getrusage(resource.RUSAGE_SELF); t0 = time.perf_counter()
    analyze(rec, "skf-6205", rpm=1797.0)
    t1 = time.perf_counter(); r1 = resource.getrusage(resource.RUSAGE_SELF)
    return {"wall": t1 - t0, "user": r1.ru_utime - r0.ru_utime, "sys": r1.ru_stime - r0.ru_stime,
            "faults": r1.ru_minflt - r0.ru_minflt}
def huge_mb():  # transparent huge pages this process holds (numpy advises them, >= 4 MiB)
    try:
        with open("/proc/self/smaps_rollup") as f:
            return sum(int(l.split()[1]) for l in f if l.startswith("AnonHugePages:")) / 1024
    except OSError:
        return None
first = one()
first["huge_mb"] = huge_mb()
warm = sorted((one() for _ in range(5)), key=lambda d: d["wall"])[2]
print(json.dumps({"first": first, "warm": warm, "load": os.getloadavg()[0]}))
"""


# where the whole process's time goes: the real CLI (``main()`` on its own command line, as
# ``python -m bearingdiag`` runs it) with stamps at the stage boundaries; the imports are done
# first, with the collector paused as main() pauses it
SPLIT = """\
import atexit, sys, time
stamps = {"start": time.time()}
atexit.register(lambda: print(repr(stamps), file=sys.stderr))
from bearingdiag.cli import _common
_common.pause_gc()
import bearingdiag.cli, bearingdiag.cli._speed, bearingdiag.diagnose.config
import bearingdiag.diagnose.pipeline as pipeline, bearingdiag.diagnose.streaming, bearingdiag.io
stamps["imports"] = time.time()
run = pipeline.analyze
def timed(*a, **k):
    stamps["setup"] = time.time()
    res = run(*a, **k)
    stamps["analysis"] = time.time()
    return res
pipeline.analyze = timed
atexit.register(lambda: stamps.setdefault("output", time.time()))
sys.argv = ["bearingdiag", "analyze", *sys.argv[1:]]
bearingdiag.cli.main()
"""
FLOOR_SPLIT = """\
import atexit, sys, time
stamps = {"start": time.time()}
atexit.register(lambda: print(repr(stamps), file=sys.stderr))
import numpy as np
import scipy.signal
import soundfile as sf
stamps["imports"] = time.time()
x, fs = sf.read(sys.argv[1])
stamps["setup"] = time.time()
e = np.abs(scipy.signal.hilbert(x - x.mean())) ** 2
ses = np.abs(np.fft.rfft(e - e.mean())) / e.size
stamps["analysis"] = time.time()
stamps["output"] = time.time()
"""
STAGES = ("start", "imports", "setup", "analysis", "output")


def _split_table(wav: Path, n: int) -> str:
    """The median split of the floor and of the tool over ``n`` paired runs, as text."""
    tool_args = [str(wav), "-b", "skf-6205", "--rpm", "1797", "--unit", "m/s^2", "--json"]
    fl, tl = [], []
    for _ in range(n):
        fl.append(stage_split(FLOOR_SPLIT, [str(wav)], STAGES))
        tl.append(stage_split(SPLIT, tool_args, STAGES))
    lines = [
        f"where the wall time goes ({n} paired runs, median per stage, s):",
        "          interpreter  imports  set-up  analysis  output   exit   total",
    ]
    for name, runs in (("floor", fl), ("analyze", tl)):
        med = {k: statistics.median(r[k] for r in runs) for k in runs[0]}
        total = statistics.median(sum(r.values()) for r in runs)
        lines.append(
            f"{name:9s} {med['interpreter']:11.3f} {med['imports']:8.3f} {med['setup']:7.3f} "
            f"{med['analysis']:9.3f} {med['output']:7.3f} {med['exit']:6.3f} {total:7.3f}"
        )
    lines.append(
        "  (set-up: argument parsing, configuration, reading; the floor's analysis is its one "
        "SES; exit: the interpreter's shutdown)"
    )
    return "\n".join(lines)


def _run(cmd: list[str], gnu_time: str | None) -> tuple[float, float, float]:
    """Wall time (s), CPU time (user + system, s) and peak RSS (MB) of one child process
    (CPU and RSS NaN without GNU time)."""
    full = [gnu_time, "-f", "%U %S %M", *cmd] if gnu_time else cmd
    t0 = time.perf_counter()
    r = subprocess.run(full, check=True, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if not gnu_time:
        return wall, float("nan"), float("nan")
    user, system, rss = r.stderr.strip().splitlines()[-1].split()
    return wall, float(user) + float(system), int(rss) / 1024


def _pairs(n: int, against: str | None, cli: bool = False) -> None:
    """``--pairs``: ``n`` fresh children of :data:`IN_PROCESS_FAULTS` (alternating with the
    tree ``against``, if given); every run, then per tree the median and worst ratio. With
    ``cli`` each run also times, in another fresh child, the first call as the CLI's
    ``analyze`` makes it (its heap policy and ``pipeline.tables_ahead()``; the CLI analyses one
    record, so only its first call is read), against the library child's warm call."""
    import os

    trees = [("this tree", None)] + ([(Path(against).name or against, against)] if against else [])
    runs: dict[str, list[dict]] = {name: [] for name, _ in trees}
    with tempfile.TemporaryDirectory() as d:
        wav = Path(d) / "rec.wav"
        subprocess.run([sys.executable, "-c", MAKE, str(wav), str(ROOT / "tests")], check=True)
        print("run  tree        first/warm (CPU)  first ms (user+sys, sys)   warm ms (user+sys)  "
              "faults first / warm  THP MB  [load]")  # fmt: skip
        for i in range(n):
            for name, path in trees:
                env = dict(os.environ)
                if path is not None:
                    env["PYTHONPATH"] = path
                # run from the temporary folder: ``-c`` puts the working directory first on
                # sys.path, where a checkout would win over PYTHONPATH
                cmd = [sys.executable, "-c", IN_PROCESS_FAULTS, str(wav)]
                out = subprocess.run(cmd, check=True, capture_output=True, text=True, env=env,
                                     cwd=d)  # fmt: skip
                r = json.loads(out.stdout.strip().splitlines()[-1])
                if cli:
                    out = subprocess.run([*cmd, "cli"], check=False, capture_output=True,
                                         text=True, env=env, cwd=d)  # fmt: skip
                    lines = out.stdout.strip().splitlines()
                    r["cli_first"] = json.loads(lines[-1])["first"] if out.returncode == 0 else None
                runs[name].append(r)
                f, w = r["first"], r["warm"]
                hp = f.get("huge_mb")
                print(
                    f"{i + 1:3d}  {name[-10:]:10s}  {f['wall'] / w['wall']:5.2f}x "
                    f"({_cpu(f) / _cpu(w):4.2f}x)  {1e3 * f['wall']:6.1f} ({1e3 * _cpu(f):6.1f}, "
                    f"{1e3 * f['sys']:5.1f})      {1e3 * w['wall']:6.1f} "
                    f"({1e3 * _cpu(w):6.1f})    {f['faults']:6d} / {w['faults']:5d}"
                    f"  {'  -' if hp is None else f'{hp:4.0f}'}    [{r['load']:.2f}]"
                )
                c = r.get("cli_first")
                if c is not None:
                    print(
                        f"     CLI path: first call {1e3 * c['wall']:6.1f} ms "
                        f"({1e3 * (c['user'] + c['sys']):6.1f}) = {c['wall'] / w['wall']:4.2f}x "
                        f"the warm call above; faults {c['faults']}"
                    )
    for name, rs in runs.items():
        ratios = sorted(r["first"]["wall"] / r["warm"]["wall"] for r in rs)
        cpu_r = sorted(_cpu(r["first"]) / _cpu(r["warm"]) for r in rs)
        extra_sys = statistics.median(r["first"]["sys"] - r["warm"]["sys"] for r in rs)
        extra = statistics.median(_cpu(r["first"]) - _cpu(r["warm"]) for r in rs)
        print(
            f"{name}: first/warm median {statistics.median(ratios):.2f}x, worst "
            f"{ratios[-1]:.2f}x, {sum(q <= 1.5 for q in ratios)} of {len(ratios)} runs ≤ 1.5x; "
            f"the first call's extra system time (median) {1e3 * extra_sys:.1f} ms"
        )
        print(
            f"  CPU time (user+sys) first/warm median {statistics.median(cpu_r):.2f}x, worst "
            f"{cpu_r[-1]:.2f}x; the first call's extra CPU (median) {1e3 * extra:.1f} ms "
            "(the wall ratio on a loaded machine is the scheduler's as much as the call's)"
        )
        cli_r = sorted(r["cli_first"]["wall"] / r["warm"]["wall"] for r in rs if r.get("cli_first"))
        if cli_r:
            print(
                f"  CLI path (its heap policy + tables_ahead, first call only): median "
                f"{statistics.median(cli_r):.2f}x the library's warm call, worst {cli_r[-1]:.2f}x"
            )


def _cpu(call: dict) -> float:
    """A call's CPU time (user + system, s) from :data:`IN_PROCESS_FAULTS`'s figures."""
    return call["user"] + call["sys"]


def main() -> None:
    if "--pairs" in sys.argv[1:]:
        args = sys.argv[1:]
        n_pairs = int(args[args.index("--pairs") + 1])
        against = args[args.index("--against") + 1] if "--against" in args else None
        _pairs(n_pairs, against, cli="--cli" in args)
        return
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    gnu_time = shutil.which("time") or ("/usr/bin/time" if Path("/usr/bin/time").exists() else None)
    with tempfile.TemporaryDirectory() as d:
        wav = Path(d) / "rec.wav"
        floor = Path(d) / "floor.py"
        floor.write_text(FLOOR)
        subprocess.run([sys.executable, "-c", MAKE, str(wav), str(ROOT / "tests")], check=True)
        tool = [sys.executable, "-m", "bearingdiag", "analyze", str(wav), "-b", "skf-6205",
                "--rpm", "1797", "--unit", "m/s^2", "--json"]  # fmt: skip
        base = [sys.executable, str(floor), str(wav)]
        _run(base, gnu_time), _run(tool, gnu_time)  # warm the page cache and numba's cache
        fw, fc, fr, tw, tc, tr = [], [], [], [], [], []
        for _ in range(n):
            w, c, r = _run(base, gnu_time)
            fw.append(w), fc.append(c), fr.append(r)
            w, c, r = _run(tool, gnu_time)
            tw.append(w), tc.append(c), tr.append(r)
        out = subprocess.run(
            [sys.executable, "-c", IN_PROCESS, str(wav)], check=True, capture_output=True, text=True
        )
        ip = json.loads(out.stdout.strip().splitlines()[-1])
        split = _split_table(wav, n)
    f_w, f_c, f_r = statistics.median(fw), statistics.median(fc), statistics.median(fr)
    t_w, t_c, t_r = statistics.median(tw), statistics.median(tc), statistics.median(tr)
    first, warm = ip["first_s"], ip["warm_s"]
    print(f"10 s at 50 kHz, {n} paired runs (median)")
    print("                                          wall      CPU (user+sys)  peak RSS")
    print(f"floor (numpy+scipy.signal+soundfile, SES) {f_w:6.2f} s  {f_c:6.2f} s  {f_r:10.1f} MB")
    print(f"bearingdiag analyze --json                {t_w:6.2f} s  {t_c:6.2f} s  {t_r:10.1f} MB")
    print(
        f"ratio wall {t_w / f_w:5.2f}x (≤ 1.15)   CPU {t_c / f_c:5.2f}x   "
        f"peak RSS {t_r / f_r:5.2f}x (≤ 1.2)"
    )
    print(
        f"in-process: first call {first:6.3f} s, warm call {warm:6.3f} s, "
        f"ratio {first / warm:4.2f}x (≤ 1.5); warm ≤ 0.1 s: {'yes' if warm <= 0.1 else 'no'}"
    )
    print(
        f"            CPU: first call {ip['first_cpu_s']:6.3f} s, warm call "
        f"{ip['warm_cpu_s']:6.3f} s (the wall figures on a loaded machine are above these)"
    )
    ok = t_w / f_w <= 1.15 and t_r / f_r <= 1.2 and first / warm <= 1.5 and warm <= 0.1
    n_met = sum([t_w / f_w <= 1.15, t_r / f_r <= 1.2, first / warm <= 1.5, warm <= 0.1])
    print(f"{n_met} of 4 targets met" + (" (all)" if ok else ""))
    print(split)
    _fresh_machine(gnu_time)


def _fresh_machine(gnu_time: str | None) -> None:
    """README's main command with an empty cache (shipped entries used, then ignored) against
    a warm cache, in the same run."""
    import os

    cmd = [sys.executable, "-m", "bearingdiag", "analyze", str(ROOT / "sample_data" / "outer.wav"),
           "--json"]  # fmt: skip
    keys = ("BEARINGDIAG_CACHE", "BEARINGDIAG_CACHE_SHIPPED")
    old = {k: os.environ.get(k) for k in keys}
    try:
        with tempfile.TemporaryDirectory() as warm_dir:
            os.environ["BEARINGDIAG_CACHE"] = warm_dir
            os.environ["BEARINGDIAG_CACHE_SHIPPED"] = "0"
            _run(cmd, gnu_time)  # fills warm_dir with the simulated entries
            t_warm = _run(cmd, gnu_time)[0]
        del os.environ["BEARINGDIAG_CACHE_SHIPPED"]
        with tempfile.TemporaryDirectory() as empty:
            os.environ["BEARINGDIAG_CACHE"] = empty
            t_fresh = _run(cmd, gnu_time)[0]
            written = len(list(Path(empty).rglob("*.json")))
        with tempfile.TemporaryDirectory() as empty:
            os.environ["BEARINGDIAG_CACHE"] = empty
            os.environ["BEARINGDIAG_CACHE_SHIPPED"] = "0"
            t_cold = _run(cmd, gnu_time)[0]
            simulated = len(list(Path(empty).rglob("*.json")))
    finally:
        for k, v in old.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
    print(
        f"fresh machine, analyze sample_data/outer.wav: empty cache {t_fresh:.2f} s = "
        f"{t_fresh / t_warm:.2f}x a warm cache ({t_warm:.2f} s), {written} entries simulated; "
        f"without the shipped entries {t_cold:.2f} s = {t_cold / t_warm:.2f}x "
        f"({simulated} simulated; numba's compiled kernel was already cached here)"
    )


if __name__ == "__main__":
    main()
