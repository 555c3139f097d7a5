"""Batch throughput: recordings per second with 1 and 2 workers, and peak memory per worker.

Generates N recordings (default 40) of 10 s at 50 kHz in a temporary folder (jittered impulse
trains at the skf-6205's BPFO / BPFI / BDF at 1797 rpm through a 12 kHz resonance, plus healthy
noise; float32 WAV + sidecar), then runs ``bearingdiag.batch.run`` on them with ``--jobs 1``
(in-process) and ``--jobs 2`` (process pool), each in a fresh interpreter so both pay the same
start-up, with and without the HTML reports. Prints the throughput (whole run, and "steady":
after each worker delivered its first recording, i.e. without the ~1 s a worker spends
importing numpy/scipy/matplotlib, which a long batch amortises), the speed-up of 2 workers over
1 (target ≥ 1.8 on the 2-core reference machine; judged on the whole run, worker start-up
included) and the peak RSS of each worker, and checks that both runs wrote byte-identical
summaries. Beside the wall times it prints the CPU seconds of each run (the run's process and
its workers): on a machine shared with other work the wall ratio also measures the others, while
``2 × CPU(1 job) / CPU(2 jobs)`` is the speed-up two free cores would give if the work divides
evenly (what parallel start-up and result transfer cost shows there as extra CPU). A "costs"
line then splits what the 2-worker run pays that the 1-worker run does not: the CPU outside
the tasks (each worker's start-up and the parent's share, from the rows' ``cpu_s``), the
tasks' own CPU on 1 and 2 workers, each worker's start-up in wall time (from ``run()`` to its
first task) and the idle tail at the end of the queue.

Each configuration runs ``--repeat`` times (default 3), alternating 1 and 2 workers so that a
change of the machine's load falls on both; the fastest run is kept for the table, and the
spread of the repeats is printed beneath it: every run's wall time, and the speed-up of the
median runs and of the worst 2-worker run against the best 1-worker run (on a shared machine
the spread is the measurement's uncertainty).
Run as ``python benchmarks/bench_batch.py [N] [--keep DIR] [--repeat R]``.
"""

from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

FS = 50_000.0
DURATION_S = 10.0
RPM = 1797.0
KINDS = ("outer", "inner", "ball", "healthy")


def _signal(kind: str, seed: int):
    import numpy as np

    from bearingdiag.bearing.geometry import load_bearing
    from bearingdiag.bearing.kinematics import characteristic_frequencies

    rng = np.random.default_rng(seed)
    n = int(FS * DURATION_S)
    x = 0.05 * rng.standard_normal(n)
    shaft = RPM / 60.0
    x += 0.2 * np.sin(2 * np.pi * shaft * np.arange(n) / FS)
    if kind == "healthy":
        return x.astype(np.float32)
    f = characteristic_frequencies(load_bearing("skf-6205"), rpm=RPM)
    f_fault = {"outer": f.bpfo_hz, "inner": f.bpfi_hz, "ball": f.bdf_hz}[kind]
    f_mod = {"outer": None, "inner": shaft, "ball": f.ftf_hz}[kind]
    period = 1.0 / f_fault
    times = np.arange(0.0, DURATION_S, period)
    times = times + rng.normal(0.0, 0.01 * period, times.size)
    times = times[(times >= 0) & (times < DURATION_S)]
    amps = np.ones(times.size) if f_mod is None else 1.0 + 0.8 * np.cos(2 * np.pi * f_mod * times)
    f_res, zeta = 12_000.0, 0.05
    t = np.arange(int(8 / (zeta * 2 * np.pi * f_res) * FS) + 1) / FS
    kernel = np.exp(-zeta * 2 * np.pi * f_res * t) * np.sin(2 * np.pi * f_res * t)
    idx = np.round(times * FS).astype(int)
    train = np.zeros(n)
    np.add.at(train, idx, amps)
    x += 0.6 * np.convolve(train, kernel)[:n]
    return x.astype(np.float32)


def make_recordings(folder: Path, count: int) -> list[Path]:
    """Write ``count`` recordings (WAV + sidecar) into ``folder``."""
    from bearingdiag.io import write_sidecar, write_wav

    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for i in range(count):
        kind = KINDS[i % len(KINDS)]
        p = folder / f"rec{i:03d}_{kind}.wav"
        if not p.exists():
            write_wav(p, _signal(kind, seed=i), FS, unit="m/s^2")
            write_sidecar(
                p.with_suffix(".yaml"),
                {"fs": FS, "unit": "m/s^2", "rpm": RPM, "bearing": "skf-6205"},
            )
        paths.append(p)
    return paths


def _child(folder: str, out: str, jobs: int, html: bool) -> None:
    """One timed run in this (fresh) interpreter; prints one JSON line."""
    from bearingdiag import batch as bt

    t0 = time.perf_counter()
    files = bt.discover([folder]).files
    tasks = bt.plan(files, html=html)
    stamps: list[float] = []
    arrived: list[tuple[float, object]] = []

    def on_row(row: object, *_: object) -> None:
        stamps.append(time.perf_counter())
        arrived.append((stamps[-1], row))

    t_run = time.perf_counter()
    outcome = bt.run(tasks, out, jobs=jobs, on_row=on_row)
    bt.write_reports(outcome, out, html=html)
    wall = time.perf_counter() - t0
    peak: dict[int, float] = {}
    for r in outcome.rows:
        if r.peak_rss_mb is not None:
            peak[r.worker_pid] = max(peak.get(r.worker_pid, 0.0), r.peak_rss_mb)
    # per worker: when its first task started (its start-up, from run()), when its last
    # result arrived, and the CPU its tasks used
    first: dict[int, float] = {}
    last: dict[int, float] = {}
    for t, r in arrived:
        first.setdefault(r.worker_pid, t - r.elapsed_s - t_run)
        last[r.worker_pid] = t - t_run
    print(
        json.dumps(
            {
                "jobs": jobs,
                "html": html,
                "n": len(outcome.rows),
                "errors": sum(not r.ok for r in outcome.rows),
                "wall_s": wall,
                # after every worker has delivered once: the rate a long batch runs at
                "steady_per_s": (len(stamps) - jobs) / (stamps[-1] - stamps[jobs - 1])
                if len(stamps) > jobs
                else None,
                "task_s": sum(r.elapsed_s for r in outcome.rows),
                "task_cpu_s": sum(r.cpu_s for r in outcome.rows),
                "startup_s": sorted(first.values()),
                # the tail: how long the first worker to finish waited for the last one
                "end_idle_s": max(last.values()) - min(last.values()) if last else 0.0,
                "peak_rss_mb": sorted(peak.values()),
            }
        )
    )


def _cpu_children() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _timed(folder: Path, out: Path, jobs: int, html: bool) -> dict:
    c0 = _cpu_children()  # the child and the workers it reaped
    res = subprocess.run(
        [sys.executable, __file__, "--child", str(folder), str(out), str(jobs), str(int(html))],
        capture_output=True,
        text=True,
        check=True,
    )
    r = json.loads(res.stdout.strip().splitlines()[-1])
    r["cpu_s"] = _cpu_children() - c0
    return r


def _wall(r: dict) -> float:
    return float(r["wall_s"])


def _print_spread(runs: dict[int, list[dict]]) -> None:
    """Every repeat's wall time per worker count, and the speed-up's spread: median against
    median, and the worst 2-worker run against the best 1-worker run."""
    import statistics

    walls = {j: sorted(_wall(r) for r in rs) for j, rs in runs.items()}
    for j, rs in runs.items():
        w = walls[j]
        each = ", ".join(f"{_wall(r):.2f} [{r['load']:.1f}]" for r in rs)
        print(
            f"  {j} worker{'s' if j > 1 else ' '}: wall s [load before] of the {len(rs)} runs, "
            f"in order: {each}; spread {w[-1] - w[0]:.2f} s ({100 * (w[-1] / w[0] - 1):.0f} %)"
        )
    med = statistics.median(walls[1]) / statistics.median(walls[2])
    print(
        f"  speed-up: best/best {walls[1][0] / walls[2][0]:.2f}, median/median {med:.2f}, "
        f"best 1 worker / worst 2 workers {walls[1][0] / walls[2][-1]:.2f}"
    )


def _print_costs(runs: dict[int, list[dict]]) -> None:
    """What the 2-worker run pays that the 1-worker run does not, medians of the repeats:
    CPU outside the tasks (the workers' start-up and the parent's share), the workers'
    start-up in wall time (run() to their first task), the idle tail at the end of the
    queue, and the tasks' own CPU (higher on 2 workers when two busy cores slow each other)."""
    import statistics

    def med(j: int, key: str) -> float:
        return statistics.median(float(r[key]) for r in runs[j])

    outside = {j: statistics.median(r["cpu_s"] - r["task_cpu_s"] for r in runs[j]) for j in runs}
    ups = [statistics.median(r["startup_s"][k] for r in runs[2]) for k in range(2)]
    up1 = statistics.median(r["startup_s"][0] for r in runs[1])
    print(
        f"  costs (medians): CPU outside the tasks {outside[1]:.2f} s (1 worker) vs "
        f"{outside[2]:.2f} s (2 workers); tasks' CPU {med(1, 'task_cpu_s'):.2f} vs "
        f"{med(2, 'task_cpu_s'):.2f} s ({med(2, 'task_cpu_s') / med(1, 'task_cpu_s'):.3f}x); "
        f"2 workers' start-up (run() to first task) {ups[0]:.2f} and {ups[1]:.2f} s, "
        f"1 worker {up1:.2f} s; idle tail {med(2, 'end_idle_s'):.2f} s"
    )


def main(argv: list[str]) -> None:
    if argv[:1] == ["--child"]:
        _child(argv[1], argv[2], int(argv[3]), bool(int(argv[4])))
        return
    count = int(argv[0]) if argv and argv[0].isdigit() else 40
    keep = argv[argv.index("--keep") + 1] if "--keep" in argv else None
    repeat = int(argv[argv.index("--repeat") + 1]) if "--repeat" in argv else 3
    tmp = None if keep else tempfile.TemporaryDirectory(prefix="bench_batch_")
    root = Path(keep or tmp.name)
    t0 = time.perf_counter()
    make_recordings(root / "in", count)
    print(
        f"{count} recordings of {DURATION_S:g} s at {FS / 1e3:g} kHz "
        f"(generated in {time.perf_counter() - t0:.1f} s); {os.cpu_count()} CPUs"
    )
    print(
        f"{'reports':8} {'jobs':>4} {'wall s':>8} {'rec/s':>7} {'speed-up':>8} "
        f"{'steady rec/s':>12} {'speed-up':>8} {'CPU s':>7} {'2xCPU1/CPU2':>11}  "
        "peak RSS per worker (MB)  [load avg before]"
    )
    verdict = []
    cpu_bound = []
    invalid = False
    for html in (False, True):
        base = None
        steady_base = None
        cpu_base = None
        outs = {}
        runs: dict[int, list[dict]] = {1: [], 2: []}
        for _ in range(repeat):  # 1 and 2 workers alternating: a load change falls on both
            for jobs in (1, 2):
                out = root / f"out_j{jobs}_{'html' if html else 'json'}"
                load = os.getloadavg()[0]  # other work on the machine skews the ratio
                runs[jobs].append({**_timed(root / "in", out, jobs, html), "load": load})
                outs[jobs] = out
        for jobs in (1, 2):
            # best of `repeat` runs: other load on the machine only ever slows a run down
            r = min(runs[jobs], key=_wall)
            load = r["load"]
            thr = r["n"] / r["wall_s"]
            base = base or thr
            steady = r["steady_per_s"] or float("nan")
            steady_base = steady_base or steady
            cpu_base = cpu_base or r["cpu_s"]
            bound = jobs * cpu_base / r["cpu_s"]
            rss = ", ".join(f"{m:.0f}" for m in r["peak_rss_mb"])
            label = "html" if html else "json+csv"
            print(
                f"{label:8} {jobs:>4} {r['wall_s']:8.2f} {thr:7.2f} {thr / base:8.2f} "
                f"{steady:12.2f} {steady / steady_base:8.2f} {r['cpu_s']:7.1f} {bound:11.2f}  "
                f"{rss:24}  [{load:.2f}]"
            )
            if r["errors"]:
                print(f"  {r['errors']} recordings failed: the figures above are not valid")
                invalid = True
        _print_spread(runs)
        _print_costs(runs)
        same = (outs[1] / "summary.csv").read_bytes() == (outs[2] / "summary.csv").read_bytes()
        print(f"  summary.csv identical for 1 and 2 workers: {same}")
        verdict.append(thr / base)
        cpu_bound.append(bound)
    ok = min(verdict) >= 1.8 and not invalid
    print(
        f"{'PASS' if ok else 'FAIL'} speed-up at 2 workers >= 1.8, whole run with start-up "
        f"(json+csv {verdict[0]:.2f}, with html {verdict[1]:.2f}); CPU bound 2xCPU1/CPU2 "
        f"json+csv {cpu_bound[0]:.2f}, html {cpu_bound[1]:.2f}; load average now "
        f"{os.getloadavg()[0]:.2f}"
    )
    if tmp is not None:
        tmp.cleanup()


if __name__ == "__main__":
    main(sys.argv[1:])
