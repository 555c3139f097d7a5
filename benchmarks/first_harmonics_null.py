"""False alarms the first-harmonics test adds on healthy bearings it was not built on.

Run (from the repository root)::

    python benchmarks/first_harmonics_null.py        # 180 records, ~5 min on one core

Below the demodulation floor a BPFO series is refused as a healthy bearing's varying compliance
unless the record's spectrum lacks its first harmonics k·f₀, k = 1–3
(``families._no_first_harmonics``; methods.md §4, item 5). This script diagnoses 180 simulated
healthy records — the null calibration's five bearings × 600/1800/3000 rpm × 500/3000 N ×
5/40 µm × +10/−5/−10 dB, seeds other than ``null_calibration.py``'s — twice, with the test and
with the refusal unconditional (the rule before it), and prints every verdict that differs and
the fault verdicts of each.
"""

from __future__ import annotations

import itertools
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE))

from _common import git_commit  # noqa: E402

BEARINGS = ("skf-6205", "skf-6203", "er-10k", "nsk-7314b", "fag-807811")


def main() -> int:
    import bearingdiag
    from bearingdiag.diagnose import families
    from bearingdiag.diagnose.pipeline import analyze
    from bearingdiag.io import Recording
    from bearingdiag.sim.run import simulate

    test = families._no_first_harmonics
    grid = list(itertools.product(BEARINGS, (600.0, 1800.0, 3000.0), (500.0, 3000.0),
                                  (5.0, 40.0), (10.0, -5.0, -10.0)))  # fmt: skip
    t0 = time.perf_counter()
    rows, n_with, n_without = [], 0, 0
    for i, (b, rpm, load, cl, snr) in enumerate(grid):
        sim = simulate(b, rpm, "none", radial_load_n=load, clearance_um=cl, duration_s=1.0,
                       snr_db=snr, seed=7000 + i)  # fmt: skip
        rec = Recording(x=sim.x, fs=sim.fs, unit=sim.unit, source=f"sim healthy {i}")
        got = []
        for on in (True, False):
            families._no_first_harmonics = test if on else (lambda evs, band, *a: False)
            try:
                r = analyze(rec, b, rpm=rpm, radial_load_n=load, clearance_um=cl,
                            keep_artifacts=False)  # fmt: skip
            finally:
                families._no_first_harmonics = test
            got.append((r.fault, r.diagnosis.confidence))
        n_with += got[0][0] != "none"
        n_without += got[1][0] != "none"
        if got[0][0] != got[1][0]:
            rows.append((f"{b} {rpm:g} rpm {load:g} N {cl:g} µm {snr:g} dB", got))
    print(f"# bearingdiag {bearingdiag.__version__} (git {git_commit() or '?'}): {len(grid)} "
          f"healthy records in {time.perf_counter() - t0:.0f} s\n")  # fmt: skip
    print(f"fault verdicts: with the first-harmonics test {n_with}/{len(grid)}, "
          f"without {n_without}/{len(grid)}\n")  # fmt: skip
    print("| record | with the test | without |")
    print("|---|---|---|")
    for label, ((f1, c1), (f0, c0)) in rows:
        print(f"| {label} | {f1} ({c1}) | {f0} ({c0}) |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
