"""False alarms the first-harmonics test adds on healthy bearings it was not built on.

Run (from the repository root)::

    python benchmarks/first_harmonics_null.py            # 180 records, ~5 min on one core
    python benchmarks/first_harmonics_null.py --orders   # 66 healthy + 16 spalls, drifting

Below the demodulation floor a BPFO series is refused as a healthy bearing's varying compliance
unless the record's spectrum lacks its first harmonics k·f₀, k = 1–3
(``band_rules._no_first_harmonics``, read by ``band_chain``; methods.md §4, item 5). This
script diagnoses 180 simulated healthy records — the null calibration's five bearings ×
600/1800/3000 rpm × 500/3000 N × 5/40 µm × +10/−5/−10 dB, seeds other than
``null_calibration.py``'s — twice, with the test and with the refusal unconditional (the rule
before it), and prints every verdict that differs and the fault verdicts of each.

``--orders``: the same test in the order domain (``band_rules._OrderSpectrum``: the record's order
spectrum). 66 simulated healthy records of 3 s whose speed drifts (+2 % at 1800 rpm over the
five bearings, 500/3000 N, 5/40 µm, +10/−5/−10 dB; −3 % at 600 rpm for the SKF 6205 and the FAG
807811 at 3000 N, 40 µm), and the quick grid's wide (0.53 mm) outer spalls on the SKF 6205 at
1797 rpm with +2 % and −3 % drift at −5/−10 dB, each diagnosed in orders (the profile given)
with and without the test.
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


def orders_cases() -> list[tuple[str, str, float, float, float, float, float, float, int]]:
    """(kind, bearing, rpm, load N, clearance µm, SNR dB, drift, width mm or 0, seed)."""
    out = []
    for i, (b, cl, load, snr) in enumerate(itertools.product(BEARINGS, (5.0, 40.0),
                                           (500.0, 3000.0), (10.0, -5.0, -10.0))):  # fmt: skip
        out.append(("healthy", b, 1800.0, load, cl, snr, 0.02, 0.0, 900 + i))
    for j, (b, snr) in enumerate(itertools.product(("skf-6205", "fag-807811"),
                                                   (10.0, -5.0, -10.0))):  # fmt: skip
        out.append(("healthy", b, 600.0, 3000.0, 40.0, snr, -0.03, 0.0, 960 + j))
    for d, snr, cl, load in itertools.product((0.02, -0.03), (-5.0, -10.0), (5.0, 50.0),
                                              (500.0, 2000.0)):  # fmt: skip
        out.append(("wide outer spall", "skf-6205", 1797.0, load, cl, snr, d, 0.5334, 11))
    return out


def main_orders(opts: dict | None = None) -> int:
    import bearingdiag
    from bearingdiag.diagnose import band_chain
    from bearingdiag.diagnose.pipeline import analyze
    from bearingdiag.dsp.speed_curve import parse_rpm_spec
    from bearingdiag.io import Recording
    from bearingdiag.sim.run import simulate

    test = band_chain._no_first_harmonics
    t0 = time.perf_counter()
    rows, count, called = [], {}, []
    todo = orders_cases()
    for kind, b, r, load, cl, snr, d, w, seed in todo:
        prof = f"{r * (1 - d / 2):.4f}:{r * (1 + d / 2):.4f}"
        kw = {"defect_width_mm": w} if w else {}
        sim = simulate(bearing=b, rpm=r, fault="outer" if w else "none", clearance_um=cl,
                       radial_load_n=load, duration_s=3.0, snr_db=snr, seed=seed,
                       rpm_profile=prof, **kw)  # fmt: skip
        rec = Recording(x=sim.x, fs=sim.fs, unit=sim.unit, source=f"sim {kind} {seed}")
        got = []
        for on in (True, False):
            band_chain._no_first_harmonics = test if on else (lambda evs, band, *a: False)
            try:
                res = analyze(rec, b, rpm_profile=parse_rpm_spec(prof, 3.0), radial_load_n=load,
                              clearance_um=cl, keep_artifacts=False, **(opts or {}))  # fmt: skip
            finally:
                band_chain._no_first_harmonics = test
            dom = res.operating.speed_profile.domain if res.operating.speed_profile else "?"
            got.append((res.fault, res.diagnosis.confidence, dom))
        c = count.setdefault(kind, [0, 0, 0])
        c[0] += 1
        c[1] += got[0][0] != "none"
        c[2] += got[1][0] != "none"
        label = f"{b} {r:g} rpm {100 * d:+g} % {load:g} N {cl:g} µm {snr:g} dB seed {seed}"
        if got[0][0] != "none":
            called.append((kind, label, got[0]))
        if got[0][0] != got[1][0]:
            rows.append((kind, label, got))
    print(f"# bearingdiag {bearingdiag.__version__} (git {git_commit() or '?'}): {len(todo)} "
          f"records of 3 s in {time.perf_counter() - t0:.0f} s, analysed in orders\n")  # fmt: skip
    print("| set | records | fault verdicts with the test | without |")
    print("|---|---|---|---|")
    for kind, (n, a, b0) in count.items():
        print(f"| {kind} | {n} | {a} | {b0} |")
    print("\n| set | record | with the test | without |")
    print("|---|---|---|---|")
    for kind, label, ((f1, c1, d1), (f0, c0, d0)) in rows:
        print(f"| {kind} | {label} | {f1} ({c1}, {d1}) | {f0} ({c0}, {d0}) |")
    # every fault verdict with the test and its confidence (the calls >= 0.9 are what a
    # healthy record's alarm costs; session 29's carrier share in orders moves only these)
    print("\n| set | record | fault verdict with the test (confidence, domain) |")
    print("|---|---|---|")
    for kind, label, (f1, c1, d1) in called:
        print(f"| {kind} | {label} | {f1} ({c1}, {d1}) |")
    return 0


def main() -> int:
    import argparse

    from accuracy_sim import parse_options

    import bearingdiag
    from bearingdiag.diagnose import band_chain
    from bearingdiag.diagnose.pipeline import analyze
    from bearingdiag.io import Recording
    from bearingdiag.sim.run import simulate

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--opt", action="append", metavar="KEY=VALUE", help="analyze() option")
    ap.add_argument("--orders", action="store_true", help="the order-domain records")
    args = ap.parse_args()
    opts = parse_options(args.opt)
    if args.orders:
        return main_orders(opts)
    test = band_chain._no_first_harmonics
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
            band_chain._no_first_harmonics = test if on else (lambda evs, band, *a: False)
            try:
                r = analyze(rec, b, rpm=rpm, radial_load_n=load, clearance_um=cl,
                            keep_artifacts=False, **opts)  # fmt: skip
            finally:
                band_chain._no_first_harmonics = test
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
