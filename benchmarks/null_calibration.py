"""Does the joint family test's null hold on healthy bearings? The achieved false-alarm rate.

Run (from the repository root)::

    python benchmarks/null_calibration.py            # 48 simulated healthy cases, ~2 min
    python benchmarks/null_calibration.py --real      # also the healthy real records
    python benchmarks/null_calibration.py --wide dev      # healthy records beyond the grid
    python benchmarks/null_calibration.py --wide heldout  # the same draw, other seeds: run once

Healthy bearings of several geometries (the CWRU drive- and fan-end bearings, the ADI rig's
ER-10K, an angular-contact NSK 7314B and the CRH380B railway tapered-roller unit FAG 807811)
are simulated with the 5-DOF model at several speeds, radial loads, clearances and SNRs, and
analysed with the defaults. For every record the script takes the smallest family p-value of
the joint test over families and bands, p_min, and its per-test level (p_fa divided among
families and bands). Under a null that holds, P(p_min < level) ≤ p_fa per record, and the
normalised p_min / (p_fa / m) is at least uniform: the share of records below 10, 100 × the
level is at most about 10·p_fa, 100·p_fa. The script prints those shares, the achieved
false-alarm rate (any fault verdict) and the verdicts, so the null's calibration is measured,
not assumed (issue 14.1; Antoni & Borghesani 2019 design indicators against exactly this
null).

``--wide`` (session 24, issue 14: "0 false alarms on every healthy case") draws healthy records
well beyond the grid, one random configuration per record: a bearing of ``WIDE_BEARINGS``
(ball, angular-contact, cylindrical and tapered roller, railway units), shaft speed log-uniform
in 300–6000 rpm, radial load log-uniform in 200–6000 N, clearance 2–60 µm, fs 12 / 25.6 / 40 /
50 kHz with the structural resonance at 12–35 % of fs, 2–10 s, SNR +10…−10 dB against the
noise-free bearing record or the simulator's default noise, and half of them with an
interference of ``accuracy_sim``'s groups (gear mesh, shaft lines of imbalance with the
unbalance force, misalignment with its modulation, random impacts). The draw of the
configurations and the records' seeds are the set's: ``dev`` draws with the generator seed
``WIDE_SEEDS["dev"]``, ``heldout`` with ``WIDE_SEEDS["heldout"]`` — a set no rule was looked at
on, to be run once, after the rules are fixed.
"""

from __future__ import annotations

import argparse
import itertools
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))
sys.path.insert(0, str(ROOT))

from _common import git_commit  # noqa: E402

BEARINGS = ("skf-6205", "skf-6203", "er-10k", "nsk-7314b", "fag-807811")
RPMS = (600.0, 1800.0, 3000.0)
LOADS_N = (500.0, 3000.0)
CLEARANCES_UM = (5.0, 40.0)
SNRS_DB = (10.0, -5.0)

WIDE_BEARINGS = ("skf-6205", "skf-6203", "skf-6206", "nsk-6203zz", "nsk-6205-ddu", "er-10k",
                 "er-16k", "uos-6204", "paderborn-6203", "paderborn-61806", "ims-za2115",
                 "mfpt-nice", "femto-pronostia", "ldk-uer204", "mafaulda", "nsk-7314b",
                 "fag-qj212tvp", "fag-nu2205", "uos-nj204", "dirg-b1", "trb-32208", "uos-30204",
                 "fag-807811", "paper-train")  # fmt: skip
WIDE_FS = (12_000.0, 25_600.0, 40_000.0, 50_000.0)
WIDE_INTERFERENCE = ("", "", "", "", "gear", "imbalance", "misalignment", "impacts")
#: generator seeds of the two sets (the held-out one is run once, at the end)
WIDE_SEEDS = {"dev": 24_014, "heldout": 24_914}


def wide_cases(which: str, n: int) -> list[dict]:
    """``n`` healthy configurations drawn for set ``which`` ("dev" or "heldout")."""
    rng = np.random.default_rng(WIDE_SEEDS[which])
    out = []
    for i in range(n):
        fs = float(rng.choice(WIDE_FS))
        snr = rng.choice([10.0, 0.0, -5.0, -10.0, np.nan])
        out.append(
            {
                "bearing": str(rng.choice(WIDE_BEARINGS)),
                "rpm": float(np.round(np.exp(rng.uniform(np.log(300), np.log(6000))), 1)),
                "load_n": float(np.round(np.exp(rng.uniform(np.log(200), np.log(6000))), -1)),
                "clearance_um": float(np.round(rng.uniform(2.0, 60.0), 1)),
                "fs": fs,
                "resonance_hz": float(np.round(rng.uniform(0.12, 0.35) * fs, -1)),
                "duration_s": float(rng.choice([2.0, 3.0, 5.0, 10.0])),
                "snr_db": None if np.isnan(snr) else float(snr),
                "interference": str(rng.choice(WIDE_INTERFERENCE)),
                "seed": int(WIDE_SEEDS[which] * 1000 + i),
            }
        )
    return out


def wide_record(case: dict, fault: str = "none"):
    """Simulate one ``wide_cases`` configuration (healthy, or with a 0.18 mm ``fault``, its
    twin): (x, fs, unit)."""
    import math

    import _sim_groups as sg

    from bearingdiag.sim.params import get_preset
    from bearingdiag.sim.run import simulate

    p = get_preset("cwru6205")
    w = 2 * math.pi * case["resonance_hz"]
    k = p.resonator_mass_kg * w * w
    kw = {
        "resonator_stiffness_n_m": k,
        "resonator_damping_ns_m": 2
        * p.resonator_damping_ratio
        * math.sqrt(k * p.resonator_mass_kg),
    }
    if case["interference"] == "imbalance":
        kw["unbalance_kg_m"] = 5e-3
    if fault != "none":
        kw["defect_width_mm"] = 0.1778
    noisy = case["snr_db"] is None
    sim = simulate(case["bearing"], case["rpm"], fault, radial_load_n=case["load_n"],
                   clearance_um=case["clearance_um"], duration_s=case["duration_s"],
                   fs=case["fs"], seed=case["seed"], noise_rms=None if noisy else 0.0,
                   **kw)  # fmt: skip
    x = np.asarray(sim.x, dtype=float)
    if noisy and not case["interference"]:
        return x, float(sim.fs), sim.unit
    rng = np.random.default_rng(np.random.SeedSequence([case["seed"], 24]))
    ref = sg._rms(x)
    n, fs = x.size, float(sim.fs)
    theta = np.arange(n) / fs * case["rpm"] / 60.0
    inter = case["interference"]
    noise = 0.0 if noisy else rng.normal(0.0, 1.0, n) * ref * 10 ** (-case["snr_db"] / 20)
    if inter == "misalignment":
        mod = (1.0 + 0.2 * np.cos(2 * math.pi * theta + rng.uniform(0, 6.3))
               + 0.1 * np.cos(4 * math.pi * theta + rng.uniform(0, 6.3)))  # fmt: skip
        x = x * mod + sg.shaft_lines(theta, (0.5, 1.0, 0.3), rng, ref)
        noise = noise * mod
    elif inter == "imbalance":
        x = x + sg.shaft_lines(theta, (1.0,), rng, ref)
    elif inter == "gear":
        x = x + sg.gear_mesh(theta, rng, ref * 10 ** (6 / 20))
    elif inter == "impacts":
        x = x + sg.random_impacts(n, fs, rng, ref)
    return x + noise, fs, sim.unit


def wide_label(c: dict) -> str:
    snr = "default noise" if c["snr_db"] is None else f"{c['snr_db']:g} dB"
    return (f"{c['bearing']} {c['rpm']:g} rpm {c['load_n']:g} N {c['clearance_um']:g} µm "
            f"{c['fs'] / 1e3:g} kHz (mode {c['resonance_hz'] / 1e3:.1f} kHz) {c['duration_s']:g} s "
            f"{snr} {c['interference'] or 'clean'} seed {c['seed']}")  # fmt: skip


def p_min(res) -> tuple[float, float]:
    """Smallest joint p-value over the families (each family's best band) and its level."""
    best = (1.0, 1e-300)  # no joint test at all: "infinitely" above its level
    for e in res.evidence:
        lvl = getattr(e, "p_level", 0.0) or 0.0
        if lvl > 0 and e.p_value / lvl < best[0] / best[1]:
            best = (float(e.p_value), float(lvl))
    return best


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--real", action="store_true", help="also the healthy real records")
    ap.add_argument("--duration", type=float, default=1.0, help="record length (s)")
    ap.add_argument(
        "--opt", action="append", metavar="KEY=VALUE", help="analyze() option (ablations)"
    )
    ap.add_argument("--wide", choices=("dev", "heldout"), help="the wide healthy sweep's set")
    ap.add_argument("-n", type=int, default=160, help="records of the wide sweep")
    ap.add_argument("--start", type=int, default=0, help="first record of the wide sweep")
    ap.add_argument("--out", help="write the wide sweep's fault verdicts with their notes (JSON)")
    ap.add_argument(
        "--twin",
        choices=("outer", "inner", "ball"),
        help="the wide sweep's spalled twins (0.18 mm) instead of the healthy units",
    )
    args = ap.parse_args(argv)
    from accuracy_sim import parse_options

    opts = parse_options(args.opt)
    import bearingdiag
    from bearingdiag.diagnose.pipeline import analyze
    from bearingdiag.io import Recording
    from bearingdiag.sim.run import simulate

    t0 = time.perf_counter()
    rows = []
    grid = list(itertools.product(BEARINGS, RPMS, LOADS_N, CLEARANCES_UM, SNRS_DB))
    # a balanced half of the grid: every factor level appears, the run stays short
    grid = [g for i, g in enumerate(grid) if i % 5 == 0]
    alarms: list[dict] = []
    if args.wide:
        grid = []
        for c in wide_cases(args.wide, args.n)[args.start :]:
            x, fs, unit = wide_record(c, args.twin or "none")
            rec = Recording(x=x, fs=fs, unit=unit, source=f"sim {c['bearing']}")
            res = analyze(rec, c["bearing"], rpm=c["rpm"], radial_load_n=c["load_n"],
                          clearance_um=c["clearance_um"], keep_artifacts=False, **opts)  # fmt: skip
            p, lvl = p_min(res)
            rows.append(("sim", wide_label(c), res.fault, p, lvl, res.diagnosis.confidence))
            if args.twin:
                alarms.append({**c, "verdict": res.fault, "confidence": res.diagnosis.confidence})
                conf = res.diagnosis.confidence
                print(f"# twin: {wide_label(c)}: {res.fault} {conf}", flush=True)
            elif res.fault not in ("none", "unknown"):
                win = next(e for e in res.evidence if e.fault == res.fault)
                alarms.append({**c, "verdict": res.fault, "confidence": res.diagnosis.confidence,
                               "band": win.band_method, "band_center_hz": res.band.center_hz,
                               "band_impulsive_z": res.band.impulsive_z,
                               "found_hz": win.found_hz, "notes": list(win.notes)})  # fmt: skip
                print(f"# false alarm: {wide_label(c)}: {res.fault} "
                      f"{res.diagnosis.confidence:.2f} ({win.band_method} "
                      f"{res.band.center_hz:.0f} Hz)", flush=True)  # fmt: skip
        if args.out:
            import json

            Path(args.out).write_text(json.dumps(alarms, indent=1, default=float))
    for seed, (b, rpm, load, cl, snr) in enumerate(grid):
        sim = simulate(b, rpm, "none", radial_load_n=load, clearance_um=cl,
                       duration_s=args.duration, snr_db=snr, seed=1000 + seed)  # fmt: skip
        rec = Recording(x=sim.x, fs=sim.fs, unit=sim.unit, source=f"sim {b}")
        res = analyze(
            rec, b, rpm=rpm, radial_load_n=load, clearance_um=cl, keep_artifacts=False, **opts
        )
        p, lvl = p_min(res)
        rows.append(("sim", f"{b} {rpm:g} rpm {load:g} N {cl:g} µm {snr:g} dB", res.fault, p, lvl,
                     res.diagnosis.confidence))  # fmt: skip
    if args.real:
        import csv

        from bearingdiag.io import read

        d = ROOT.parent / "shared" / "data" / "real"
        with (d / "index.csv").open(newline="") as fh:
            ids = [r["id"] for r in csv.DictReader(fh) if r["fault_type"] == "none"]
        for rid in ids:
            res = analyze(read(d / f"{rid}.wav"), keep_artifacts=False, **opts)
            p, lvl = p_min(res)
            rows.append(("real", rid, res.fault, p, lvl, res.diagnosis.confidence))
    el = time.perf_counter() - t0
    print(f"# bearingdiag {bearingdiag.__version__} (git {git_commit() or '?'}): {len(rows)} "
          f"healthy records in {el:.0f} s")  # fmt: skip
    print("\n| set | records | fault verdicts | p_min < level | < 10 × level | < 100 × level "
          "| fault verdicts at confidence ≥ 0.9 |")  # fmt: skip
    print("|---|---|---|---|---|---|---|")
    for kind in ("sim", "real"):
        sel = [r for r in rows if r[0] == kind]
        if not sel:
            continue
        ratio = np.array([r[3] / r[4] for r in sel])
        alarms = sum(1 for r in sel if r[2] not in ("none", "unknown"))
        sure = sum(1 for r in sel if r[2] not in ("none", "unknown") and (r[5] or 0) >= 0.9)
        print(f"| {kind} | {len(sel)} | {alarms} | {np.sum(ratio < 1)} | {np.sum(ratio < 10)} "
              f"| {np.sum(ratio < 100)} | {sure} |")  # fmt: skip
    print("\nNominal (a null that holds, p_fa = 1e-3 per record): p_min < level in ≤ 0.1 % of "
          "records, < 10 × level in ≤ 1 %, < 100 × level in ≤ 10 %.")  # fmt: skip
    print("\n| set | record | verdict | p_min | level | confidence |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        if r[3] / r[4] < 100 or r[2] != "none":
            lvl = f"{r[4]:.1e}" if r[4] > 1e-200 else "–"
            conf = f"{r[5]:.2f}" if r[5] is not None else "–"
            print(f"| {r[0]} | {r[1]} | {r[2]} | {r[3]:.2e} | {lvl} | {conf} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
