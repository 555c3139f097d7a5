"""Variable-speed validation: run-ups and coast-downs from the simulator, diagnosed in orders.

Run (from the repository root, a few minutes on 2 shared cores)::

    nice -n 10 python benchmarks/accuracy_varspeed.py            # 2 seeds: 16 records of 10 s
    nice -n 10 python benchmarks/accuracy_varspeed.py --seeds 1  # quick look
    # held out: the tacholess records of seeds the tracker was never tuned on (its own: 7),
    # the tracker alone (no end-to-end analysis), and the run-ups of other seeds (own: 0, 1)
    nice -n 10 python benchmarks/accuracy_varspeed.py --only tacholess \\
        --tacholess-seeds 8 9 11 12 --tracker-only
    nice -n 10 python benchmarks/accuracy_varspeed.py --only runs --run-seeds 5 6
    # a machine whose speed varies: 72 records of 4 s a seed, ~4 min on 2 loaded cores
    nice -n 10 python benchmarks/accuracy_varspeed.py --only machine --machine-seeds 0 1
    nice -n 10 python benchmarks/accuracy_varspeed.py --only machine --machine-seeds 2 3  # held out
    # a speed wandering ±0.2–1 % within 2-s / 10-s records (benchmarks/_wander.py): 64 a seed
    nice -n 10 python benchmarks/accuracy_varspeed.py --only wander --wander-seeds 0 1
    nice -n 10 python benchmarks/accuracy_varspeed.py --only wander --wander-seeds 2 3  # held out

Every record is simulated by ``bearingdiag.sim.run.simulate`` (SKF 6205, preset ``cwru6205``,
10 s at 50 kHz) with a varying speed — run-up 600 → 2400 rpm or coast-down 2400 → 600 rpm over
the record — for an outer-race, inner-race, rolling-element (0.1778 mm) or no defect, at an SNR
of 0 dB (noise RMS = RMS of the noise-free record). Each record is analysed

* with the speed profile given (the simulator's truth curve, ``rpm_profile=``) and
* with a tacho channel made from the truth's shaft angle (1 pulse/rev, ``Recording.tacho``),
* with only the mean rpm given (no tacho, no profile: the analysis must see the speed vary
  itself and say the fault or "unknown", never "none" for a faulty bearing),

and the script prints the family accuracy (target ≥ 95 %), the order error of the correct
detections (target ≤ 1 %), the false alarms on the healthy run-ups (target 0), the speed-curve
error against the truth (tacho ≤ 0.1 %; tacholess ≤ 0.5 % on records with the sensor-floor noise
and a residual unbalance, shaft harmonics present), and the cost of an order-domain analysis of
10 s at 50 kHz against the constant-speed analysis of a 10 s record (target ≤ 2×), both timed in
this process.

The ``machine`` section (session 23) is what a train's or a drive's speed does to a healthy
machine: 4 s at 50 kHz of an SKF 6205 and an NSK 6203ZZ at 1797 rpm and the railway axlebox
FAG 807811 at 600 rpm (5000 N, 60 µm), the speed a ramp of +1 / −2 / +3 % or a run-up ±20 %
about its mean, shaft harmonics along the true shaft angle at the bearing record's RMS
(imbalance: 1× and the simulator's unbalance force; misalignment: 1×/2×/3× and the record
modulated at 1×; harmonics 1–10 falling as 1/√k), the rpm stated 0, ±1, ±2 % off the mean, at
the sensor floor and SNR 0 / −5 dB. Healthy records carry every shaft pattern at every speed; a
healthy one called faulty is re-run at the constant mean speed, which tells a varying-speed
false alarm from one the constant-speed analysis raises as well.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(ROOT))

from _common import git_commit, varspeed_summary  # noqa: E402

from bearingdiag.diagnose.pipeline import analyze  # noqa: E402
from bearingdiag.dsp.speed import SpeedCurve, parse_rpm_spec, track_speed  # noqa: E402
from bearingdiag.dsp.tacho import tacho_speed_curve  # noqa: E402
from bearingdiag.io.recording import Recording  # noqa: E402
from bearingdiag.sim.run import simulate  # noqa: E402

BEARING = "skf-6205"
FAULTS = ("outer", "inner", "ball", "none")
PROFILES = {"run-up": "600:2400", "coast-down": "2400:600"}
KEY = {"outer": "bpfo", "inner": "bpfi", "ball": "bdf"}
DURATION_S = 10.0


def _curve(truth: dict) -> SpeedCurve:
    p = truth["rpm_profile"]
    return SpeedCurve(np.asarray(p["time_s"]), np.asarray(p["rpm"]), "profile", 1.0, False)


def _tacho(curve: SpeedCurve, n: int, fs: float) -> np.ndarray:
    ph = curve.shaft_angle_rev(np.arange(n) / fs) % 1
    return np.clip(np.minimum(ph, 0.3 - ph) * 4 / 0.3, 0, 1) * 5.0 * (ph < 0.3)


def _curve_error(c: SpeedCurve, truth: SpeedCurve) -> float:
    inside = (c.time_s >= 0) & (c.time_s <= DURATION_S)
    return float(np.median(np.abs(c.rpm[inside] / truth.rpm_at(c.time_s[inside]) - 1)))


SECTIONS = ("runs", "drift", "nonlinear", "tacholess", "machine", "wander", "cost")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=2, help="seeds per fault and profile")
    ap.add_argument("--run-seeds", type=int, nargs="+", default=None,
                    help="explicit seeds of the runs section (default: 0 … --seeds − 1; "
                         "e.g. held-out 5 6)")  # fmt: skip
    ap.add_argument("--tacholess-seeds", type=int, nargs="+", default=[7],
                    help="seeds of the tacholess section (default: 7, the benchmark's own; "
                         "held out: 8 9 11 12)")  # fmt: skip
    ap.add_argument(
        "--tracker-only",
        action="store_true",
        help="tacholess section: the tracker against the truth only, no analysis",
    )
    ap.add_argument("--machine-seeds", type=int, nargs="+", default=[0],
                    help="seeds of the machine section (default: 0; development seeds 0 1, "
                         "held out: 2 3)")  # fmt: skip
    ap.add_argument("--wander-seeds", type=int, nargs="+", default=[0],
                    help="seeds of the wander section (default: 0; development seeds 0 1, "
                         "held out: 2 3)")  # fmt: skip
    ap.add_argument("--only", choices=SECTIONS, action="append",
                    help="run only this section (repeatable; default: all)")  # fmt: skip
    args = ap.parse_args(argv)
    print(f"bearingdiag accuracy_varspeed — commit {git_commit()}")
    only = args.only or SECTIONS
    if "runs" in only:
        _runs(args.run_seeds if args.run_seeds else list(range(args.seeds)))
    if "drift" in only:
        _drift(args.seeds)
    if "nonlinear" in only:
        _nonlinear(args.seeds)
    if "tacholess" in only:
        _tacholess(args.tacholess_seeds, analyse=not args.tracker_only)
    if "machine" in only:
        _machine(args.machine_seeds)
    if "wander" in only:
        from _wander import run as _wander

        _wander(args.wander_seeds)
    if "cost" in only:
        _cost()
    return 0


def _runs(seeds: list[int]) -> None:
    """Run-ups and coast-downs: profile given and tacho channel, every fault."""
    rows = []
    tacho_err: list[float] = []
    auto_domain: list[str] = []
    t_sim = 0.0
    for prof_name, prof in PROFILES.items():
        for fault in FAULTS:
            for seed in seeds:
                t0 = time.perf_counter()
                r = simulate(BEARING, 1797.0, fault, duration_s=DURATION_S, seed=100 + seed,
                             rpm_profile=prof, snr_db=0.0,
                             defect_width_mm=None if fault == "none" else 0.1778)  # fmt: skip
                t_sim += time.perf_counter() - t0
                truth = _curve(r.truth)
                rec = Recording(x=r.x, fs=r.fs, unit=r.unit, source="sim")
                for source in ("profile", "tacho", "mean rpm"):
                    if source == "profile":
                        res = analyze(rec, BEARING, rpm_profile=truth)
                    elif source == "mean rpm":
                        # auto mode: no tacho, no profile, only the mean rpm given
                        res = analyze(rec, BEARING, rpm=truth.stats(DURATION_S)["mean_rpm"])
                        auto_domain.append(res.operating.speed_profile.domain)
                    else:
                        tach = _tacho(truth, r.x.size, r.fs)
                        tacho_err.append(_curve_error(tacho_speed_curve(tach, r.fs), truth))
                        rec_t = Recording(x=r.x, fs=r.fs, unit=r.unit, source="sim", tacho=tach)
                        res = analyze(rec_t, BEARING)
                    verdict = res.diagnosis.fault
                    order_err = None
                    if fault != "none" and verdict == fault:
                        found = next(
                            o.found_order for o in res.diagnosis.orders if o.fault == fault
                        )
                        order_err = abs(found / r.truth["expected_orders"][KEY[fault]] - 1)
                    rows.append((prof_name, fault, seed, source, verdict, order_err))
                    print(f"  {prof_name:10s} {fault:5s} seed {seed} {source:7s} → {verdict:7s}"
                          + ("" if order_err is None else f" order error {100 * order_err:.2f} %"),
                          flush=True)  # fmt: skip

    print("\n#### Run-ups 600→2400 rpm and coast-downs 2400→600 rpm over 10 s, SNR 0 dB")
    print("| speed from | fault | correct | order error median / max | verdicts |")
    print("|---|---|---|---|---|")
    for source in ("profile", "tacho", "mean rpm"):
        for fault in FAULTS:
            sel = [rw for rw in rows if rw[3] == source and rw[1] == fault]
            ok = sum(rw[4] == fault for rw in sel)
            errs = [rw[5] for rw in sel if rw[5] is not None]
            e = f"{100 * np.median(errs):.2f} % / {100 * max(errs):.2f} %" if errs else "–"
            verdicts = ", ".join(sorted({rw[4] for rw in sel}))
            print(f"| {source} | {fault} | {ok}/{len(sel)} | {e} | {verdicts} |")
    auto = [rw for rw in rows if rw[3] == "mean rpm"]
    rows = [rw for rw in rows if rw[3] != "mean rpm"]
    faulty = [rw for rw in rows if rw[1] != "none"]
    acc = np.mean([rw[4] == rw[1] for rw in faulty])
    fa = sum(rw[4] not in ("none",) for rw in rows if rw[1] == "none")
    all_err = [rw[5] for rw in faulty if rw[5] is not None]
    print(f"\nfamily right: {100 * acc:.1f} % of {len(faulty)} faulty analyses (target ≥ 95 %); "
          f"order error max {100 * max(all_err):.2f} % (target ≤ 1 %); "
          f"false alarms on healthy: {fa} of {len(rows) - len(faulty)} (target 0)")  # fmt: skip
    print(f"tacho speed curve: median error {100 * np.median(tacho_err):.4f} % "
          f"(max over records {100 * max(tacho_err):.4f} %; target ≤ 0.1 %)")  # fmt: skip
    # auto mode: a wrong verdict is a fault family other than the truth's (a faulty record
    # called "none" included); "unknown" is no diagnosis, not a wrong one
    a_ok = sum(rw[4] == rw[1] for rw in auto)
    a_unk = sum(rw[4] == "unknown" for rw in auto)
    a_wrong = len(auto) - a_ok - a_unk
    print(f"only the mean rpm given (auto mode): {a_ok} right, {a_unk} unknown, {a_wrong} wrong "
          f"of {len(auto)}; order domain chosen in {auto_domain.count('order')} of "
          f"{len(auto_domain)} (target: 0 wrong)")  # fmt: skip
    print(f"(simulation time {t_sim:.0f} s)")


def _drift(n_seeds: int) -> None:
    """Slow linear drift within 3 s against the constant-speed twins."""
    # slow drift within 3 s at 0 dB (1-3 %, up and down), against the same faults at constant
    # speed; "mean rpm given" is what an analyst with one tachometer reading gives: the tool
    # must see the drift in the vibration itself (its speed_profile.domain counts "order")
    print("\n#### Slow drift within 3 s, SNR 0 dB (correct / records; order domain chosen)")
    print("| drift | fault | constant speed, rpm given | drift, mean rpm given | "
          "drift, profile given |")  # fmt: skip
    print("|---|---|---|---|---|")
    kw0 = {"severity": {"transmission": "none"}}
    for prof, label in (("1780:1815", "+2 %"), ("1824:1770", "−3 %"), ("1788:1806", "+1 %")):
        for fault in FAULTS:
            ok = [0, 0, 0]
            n_ord = 0
            for seed in range(max(2, n_seeds)):
                r = simulate(BEARING, 1797.5, fault, duration_s=3.0, seed=200 + seed,
                             rpm_profile=prof, snr_db=0.0)  # fmt: skip
                rc = simulate(BEARING, 1797.5, fault, duration_s=3.0, seed=200 + seed,
                              snr_db=0.0)  # fmt: skip
                rec = Recording(x=r.x, fs=r.fs, unit=r.unit, source="sim")
                recc = Recording(x=rc.x, fs=rc.fs, unit=rc.unit, source="sim")
                mean = analyze(rec, BEARING, rpm=1797.5, **kw0)
                n_ord += mean.operating.speed_profile.domain == "order"
                v = (
                    analyze(recc, BEARING, rpm=1797.5, **kw0).diagnosis.fault,
                    mean.diagnosis.fault,
                    analyze(rec, BEARING, rpm_profile=_curve(r.truth), **kw0).diagnosis.fault,
                )
                ok = [o + (vi == fault) for o, vi in zip(ok, v, strict=True)]
            n = max(2, n_seeds)
            print(f"| {label} | {fault} | {ok[0]}/{n} | {ok[1]}/{n} (order {n_ord}/{n}) | "
                  f"{ok[2]}/{n} |", flush=True)  # fmt: skip


def _quadratic(mean_rpm: float, rel: float, duration_s: float) -> SpeedCurve:
    """A speed that accelerates along a parabola: f̄(1 + rel·((t/T)² − 1/3)), mean f̄."""
    t = np.linspace(0.0, duration_s, 301)
    r = mean_rpm * (1 + rel * ((t / duration_s) ** 2 - 1 / 3))
    return SpeedCurve(t, r, "profile", 1.0, False, f"quadratic {100 * rel:+g} %")


def _nonlinear(n_seeds: int) -> None:
    """Slow non-linear drift (a sine hump, a full sine period, a parabola) within 3 s at 0 dB,
    only the mean rpm given, against the constant-speed twins."""
    print("\n#### Slow non-linear drift within 3 s, SNR 0 dB, mean rpm given (correct / records; "
          "order domain chosen)")  # fmt: skip
    print("| drift | spread | fault | constant speed | drift, mean rpm given | "
          "drift, profile given |")  # fmt: skip
    print("|---|---|---|---|---|---|")
    kw0 = {"severity": {"transmission": "none"}}
    dur = 3.0
    profiles = (
        ("sine hump (half period 3 s)", parse_rpm_spec("sine:1780:36:6", dur)),
        ("sine, one period in 3 s", parse_rpm_spec("sine:1797.5:27:3", dur)),
        ("parabola +3 %", _quadratic(1797.5, 0.03, dur)),
    )
    n = max(2, n_seeds)
    const = {}
    for label, prof in profiles:
        st = prof.stats(dur)
        mean = st["mean_rpm"]
        spread = (st["max_rpm"] - st["min_rpm"]) / mean
        for fault in FAULTS:
            ok = [0, 0, 0]
            n_ord = 0
            for seed in range(n):
                key = (round(mean, 3), fault, seed)
                if key not in const:
                    rc = simulate(BEARING, mean, fault, duration_s=dur, seed=300 + seed,
                                  snr_db=0.0)  # fmt: skip
                    recc = Recording(x=rc.x, fs=rc.fs, unit=rc.unit, source="sim")
                    const[key] = analyze(recc, BEARING, rpm=mean, **kw0).diagnosis.fault
                r = simulate(BEARING, mean, fault, duration_s=dur, seed=300 + seed,
                             rpm_profile=prof, snr_db=0.0)  # fmt: skip
                rec = Recording(x=r.x, fs=r.fs, unit=r.unit, source="sim")
                res = analyze(rec, BEARING, rpm=mean, **kw0)
                n_ord += res.operating.speed_profile.domain == "order"
                v = (
                    const[key],
                    res.diagnosis.fault,
                    analyze(rec, BEARING, rpm_profile=_curve(r.truth), **kw0).diagnosis.fault,
                )
                ok = [o + (vi == fault) for o, vi in zip(ok, v, strict=True)]
            print(f"| {label} | {100 * spread:.1f} % | {fault} | {ok[0]}/{n} | {ok[1]}/{n} "
                  f"(order {n_ord}/{n}) | {ok[2]}/{n} |", flush=True)  # fmt: skip


#: an unflagged stretch this far from the truth is a wrong speed stated as known
OFF_REL = 0.10


def _tacholess(seeds: list[int], *, analyse: bool = True) -> None:
    """The ridge tracker against the simulator's truth (errors over the record's time), and
    the analysis of the same records with the tracker's curve (unless not ``analyse``)."""
    # tacholess: the tracker against the truth, sensor-floor noise, a residual unbalance
    print("\n#### Tacholess speed curve (ridge on record + envelope, phase refinement) against the "
          f"simulator's truth, seed(s) {', '.join(map(str, seeds))}")  # fmt: skip
    print("| record | noise | median error | p90 error | median error where not lost | "
          "mean confidence | lost | unflagged ≥ 10 % off | "
          "tacholess analysis (mean rpm given) |")  # fmt: skip
    print("|---|---|---|---|---|---|---|---|---|")
    medians: list[tuple[float, str]] = []
    verdicts: list[tuple[str, str]] = []
    unflagged: list[float] = []
    for seed in seeds:
        for prof_name, prof in PROFILES.items():
            for fault, snr in (("none", None), ("outer", None), ("outer", 0.0), ("inner", 0.0),
                               ("none", 0.0)):  # fmt: skip
                r = simulate(BEARING, 1797.0, fault, duration_s=DURATION_S, seed=seed,
                             rpm_profile=prof, snr_db=snr, unbalance_kg_m=1e-3)  # fmt: skip
                truth = _curve(r.truth)
                bp = r.truth["expected_orders"]["bpfo"]
                c = track_speed(r.x, r.fs, orders=(1.0, 2.0, 3.0, bp, 2 * bp),
                                rpm_range=(300, 3000))  # fmt: skip
                # the error over the record's time (the curve's knots crowd where it turns fast)
                tt = np.linspace(0.0, DURATION_S, 2001)
                err = np.abs(c.rpm_at(tt) / truth.rpm_at(tt) - 1)
                st = c.stats(DURATION_S)
                found = np.interp(tt, c.time_s, c.lost.astype(float)) <= 0.5
                off = float(np.mean(found & (err >= OFF_REL)))
                unflagged.append(off)
                noise = "sensor floor (1 mg)" if snr is None else f"SNR {snr:g} dB"
                label = f"{prof_name} {fault}" + ("" if len(seeds) == 1 else f" s{seed}")
                verdict = "–"
                if analyse:
                    # end to end: no tacho, no profile, the mean rpm given, the tracker forced
                    rec = Recording(x=r.x, fs=r.fs, unit=r.unit, source="sim")
                    res = analyze(rec, BEARING, rpm=float(truth.stats(DURATION_S)["mean_rpm"]),
                                  tacholess="force", severity={"transmission": "none"})  # fmt: skip
                    sp = res.operating.speed_profile
                    verdicts.append((fault, res.diagnosis.fault))
                    verdict = res.diagnosis.fault
                    if verdict == "unknown":
                        verdict += f" ({sp.reason.split(':')[0]})"
                medians.append((float(np.median(err)), f"{label}, {noise}"))
                med_found = f"{100 * np.median(err[found]):.3f} %" if found.any() else "–"
                print(f"| {label} | {noise} | {100 * np.median(err):.3f} % | "
                      f"{100 * np.percentile(err, 90):.3f} % | {med_found} | "
                      f"{st['confidence']:.2f} | {100 * st['lost_fraction']:.0f} % | "
                      f"{100 * off:.1f} % | {verdict} |", flush=True)  # fmt: skip
    worst = max(medians)
    n_ok = sum(m <= 0.005 for m, _ in medians)
    print(f"\ntacholess speed curve: median error over the record, max over the {len(medians)} "
          f"records {100 * worst[0]:.3f} % ({worst[1]}; target ≤ 0.5 %); {n_ok} of "
          f"{len(medians)} ≤ 0.5 %; time unflagged yet ≥ {100 * OFF_REL:.0f} % off: max "
          f"{100 * max(unflagged):.1f} %, records with any: "
          f"{sum(u > 0 for u in unflagged)} of {len(unflagged)}")  # fmt: skip
    if analyse:
        wrong = sum(v not in (f, "unknown") for f, v in verdicts)
        print(f"tacholess analyses: {wrong} wrong verdict(s) of {len(verdicts)} "
              "(\"unknown\" is not wrong)")  # fmt: skip


#: the machine section's bearings at speeds of their use (the railway axlebox unit at 600 rpm,
#: ≈ 105 km/h on 0.92 m wheels, loaded as in accuracy_sim's geometry group)
MACHINE_GEOMETRIES = (
    ("skf-6205", 1797.0, {}),
    ("nsk-6203zz", 1797.0, {}),
    ("fag-807811", 600.0, {"radial_load_n": 5000.0, "clearance_um": 60.0}),
)
#: speed over the 4 s record as fractions of the mean: ramps of 1–3 % and a run-up
MACHINE_PROFILES = (
    ("ramp +1 %", 0.995, 1.005),
    ("ramp −2 %", 1.01, 0.99),
    ("ramp +3 %", 0.985, 1.015),
    ("run-up ±20 %", 0.8, 1.2),
)
#: shaft-synchronous content: relative amplitudes of shaft harmonics 1, 2, … (RMS = the bearing
#: record's), the unbalance force of the simulator, the once/twice-per-revolution modulation
MACHINE_SHAFT = {
    "imbalance": ((1.0,), 5e-3, 0.0),
    "misalignment": ((0.5, 1.0, 0.3), 0.0, 0.2),
    "harmonics 1–10": (tuple(1 / math.sqrt(k) for k in range(1, 11)), 0.0, 0.0),
}
MACHINE_STATED = (0.0, 0.01, -0.01, 0.02, -0.02)
#: SNR against the bearing record (None: the simulator's sensor floor only, strong lines)
MACHINE_SNR = (None, 0.0, -5.0)


def _machine_record(geom: int, prof: int, fault: str, shaft: str, snr: float | None, seed: int,
                    constant: bool = False) -> tuple[np.ndarray, float, float]:  # fmt: skip
    """One record of the machine section: the simulator's noise-free bearing signal at the
    profile's speed (or constant at its mean), shaft harmonics along the true shaft angle at
    the bearing record's RMS, misalignment's modulation of the whole record, white noise at
    ``snr`` dB against the bearing record (None: the simulator's sensor floor). Returns
    (x, fs, mean rpm)."""
    from _sim_groups import shaft_lines

    bearing, rpm, kw = MACHINE_GEOMETRIES[geom]
    _, a, b = MACHINE_PROFILES[prof]
    amps, unbalance, depth = MACHINE_SHAFT[shaft]
    # the mean of a linear a → b ramp is (a + b) / 2 of the nominal rpm
    mean = rpm * (a + b) / 2
    r = simulate(bearing, mean, fault, duration_s=4.0, seed=400 + seed,
                 rpm_profile=None if constant else f"{rpm * a:.4f}:{rpm * b:.4f}",
                 unbalance_kg_m=unbalance, **({} if snr is None else {"noise_rms": 0.0}),
                 **kw)  # fmt: skip
    x = np.asarray(r.x, dtype=float)
    t = np.arange(x.size) / r.fs
    theta = t * mean / 60.0 if constant else _curve(r.truth).shaft_angle_rev(t)
    rng = np.random.default_rng([seed, geom, prof, FAULTS.index(fault), 15, len(amps)])
    ref = float(np.sqrt(np.mean(x * x)))
    noise = rng.normal(0.0, 0.0 if snr is None else ref * 10 ** (-snr / 20), x.size)
    if depth:
        mod = 1 + depth * np.cos(2 * np.pi * theta + rng.uniform(0, 2 * np.pi))
        x, noise = x * mod, noise * mod
    return x + shaft_lines(theta, amps, rng, ref) + noise, float(r.fs), mean


def _machine(seeds: list[int]) -> None:
    """Healthy and faulty bearings on a machine whose speed varies (1–3 % ramps, a run-up)
    with shaft-synchronous content (imbalance, misalignment, harmonics 1–10) and a stated rpm
    0, ±1, ±2 % off the mean, at the sensor floor and SNR 0 / −5 dB. Healthy records carry
    every shaft pattern at every speed; a healthy record called faulty is re-run at the
    constant mean speed (its twin), which tells a varying-speed alarm from one the constant-speed
    analysis raises too."""
    print("\n#### Machine: speed varying within 4 s, shaft harmonics drifting with it, stated rpm "
          f"off, seed(s) {', '.join(map(str, seeds))}")  # fmt: skip
    print("| bearing | speed | fault | shaft lines | stated | SNR | verdict | "
          "constant-speed twin |")  # fmt: skip
    print("|---|---|---|---|---|---|---|---|")
    rows = []
    kw0 = {"severity": {"transmission": "none"}}
    shafts = tuple(MACHINE_SHAFT)
    for seed in seeds:
        for gi, (bearing, _, _) in enumerate(MACHINE_GEOMETRIES):
            for pi, (plabel, _, _) in enumerate(MACHINE_PROFILES):
                # healthy with every shaft pattern, each fault with one (cycled over the seeds)
                cases = [("none", sh) for sh in shafts] + [
                    (f, shafts[(pi + fi + seed) % len(shafts)]) for fi, f in enumerate(FAULTS[:-1])
                ]
                for ci, (fault, shaft) in enumerate(cases):
                    # every seed covers every stated error and SNR
                    err = MACHINE_STATED[(2 * gi + pi + 2 * ci + seed) % len(MACHINE_STATED)]
                    snr = MACHINE_SNR[(gi + pi + ci + seed) % len(MACHINE_SNR)]
                    x, fs, mean = _machine_record(gi, pi, fault, shaft, snr, seed)
                    rec = Recording(x=x, fs=fs, unit="m/s^2", source="sim")
                    v = analyze(rec, bearing, rpm=mean * (1 + err), **kw0).diagnosis.fault
                    twin = "–"
                    if fault == "none" and v not in ("none", "unknown"):
                        xc, _, _ = _machine_record(gi, pi, fault, shaft, snr, seed, True)
                        recc = Recording(x=xc, fs=fs, unit="m/s^2", source="sim")
                        twin = analyze(recc, bearing, rpm=mean * (1 + err), **kw0).diagnosis.fault
                    rows.append((bearing, plabel, fault, v, twin))
                    print(f"| {bearing} | {plabel} | {fault} | {shaft} | {100 * err:+.0f} % | "
                          f"{'floor' if snr is None else f'{snr:g} dB'} | {v} | {twin} |",
                          flush=True)  # fmt: skip
    print("\n| bearing | fault | right | verdicts |")
    print("|---|---|---|---|")
    for bearing, _, _ in MACHINE_GEOMETRIES:
        for fault in FAULTS:
            sel = [rw for rw in rows if rw[0] == bearing and rw[2] == fault]
            ok = sum(rw[3] == fault for rw in sel)
            verdicts = ", ".join(f"{v} {sum(rw[3] == v for rw in sel)}"
                                 for v in sorted({rw[3] for rw in sel}))  # fmt: skip
            print(f"| {bearing} | {fault} | {ok}/{len(sel)} | {verdicts} |")
    print("\n" + varspeed_summary("machine", rows))


def _cost() -> None:
    """Order-domain analysis of 10 s at 50 kHz against the constant-speed analysis."""
    # cost: order-domain analysis vs constant-speed analysis, 10 s at 50 kHz, same process
    r_var = simulate(BEARING, 1797.0, "outer", duration_s=DURATION_S, seed=9,
                     rpm_profile="600:2400", snr_db=0.0)  # fmt: skip
    r_cst = simulate(BEARING, 1500.0, "outer", duration_s=DURATION_S, seed=9, snr_db=0.0)
    rec_v = Recording(x=r_var.x, fs=r_var.fs, unit=r_var.unit, source="sim")
    rec_c = Recording(x=r_cst.x, fs=r_cst.fs, unit=r_cst.unit, source="sim")
    curve = _curve(r_var.truth)
    kw = {"keep_artifacts": False, "severity": {"transmission": "none"}}
    analyze(rec_c, BEARING, rpm=1500.0, **kw)  # warm
    analyze(rec_v, BEARING, rpm_profile=curve, **kw)
    tc, tv = [], []
    for _ in range(3):
        t0 = time.perf_counter()
        analyze(rec_c, BEARING, rpm=1500.0, **kw)
        tc.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        analyze(rec_v, BEARING, rpm_profile=curve, **kw)
        tv.append(time.perf_counter() - t0)
    print(f"\ncost, 10 s at 50 kHz: order domain {min(tv):.3f} s, constant speed {min(tc):.3f} s, "
          f"ratio {min(tv) / min(tc):.2f} (target ≤ 2)")  # fmt: skip


if __name__ == "__main__":
    raise SystemExit(main())
