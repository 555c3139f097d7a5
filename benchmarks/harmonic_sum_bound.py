"""How much evidence do the model's low-S/N misses hold? A bound for the joint statistic
(issue 14 item 1; docs/methods.md §6, "What the sum cannot find").

For every faulty record of ``benchmarks/accuracy_model.py`` whose miss its mechanism table calls
"no line above the null", the record is generated again (``benchmarks/_phenom.py``, the same
draws) and the tool's own harmonic sum (:func:`bearingdiag.diagnose.joint.joint_test`) is read
with everything a real analysis does not know given to it:

* the **true fundamental** (the record's mean impulse rate): no slip search, n_eff = 1;
* **oracle bands** around **each** of the record's resonances f_n (the model gives 1–2 and every
  impact rings all of them; half-widths 0.5, 1, 2 and 4 × ζ·f_n, at least 1.5 × the fault rate),
  and, with two modes, bands spanning both (the same half-widths beyond the outer modes);
* for a drifting record also the **true speed curve** (the squared envelope resampled to
  uniform shaft angle: the order domain with a perfect tacho);
* the **best number of harmonics K = 1…8** pooled.

The smallest p-value over all those choices, chosen in hindsight, is optimistic: it is a lower
bound on what the sum could reach in any of these bands. The tool tests each family at
p_fa / (families × bands) (``diagnose/families.py``), read here from the default
:class:`~bearingdiag.diagnose.config.AnalysisConfig`: p_fa = 10⁻³, its 5 bands, and 4 families
(3 when the record is shorter than ``min_periods`` cage periods: no cage test,
``diagnose/prepare.py``), so 5·10⁻⁵ or 6.7·10⁻⁵; searching the slip window multiplies p by
n_eff ≈ 10². A record whose bound stays above its level holds too little in its SES for the
tool's harmonic sum at the tool's false-alarm rate, whatever its K, its speed, or a band around
any of its resonances.

For the record's bound the script also prints the **in-band S/N** in the band the bound chose:
the fault signal's power over everything else's (interference, noise) between the band's edges,
each component generated separately with the record's own draws.

``--true-speed`` asks a narrower question of every **drifting** faulty record the tool missed
(any mechanism): what would a perfect drift check give? The record is analysed again by the
tool itself, unchanged, with the model's true speed curve as its ``rpm_profile`` (a perfect
tacho: the order domain wherever the drift smears the lines), and the script counts the records
it then gets right. That is the most any drift estimate can recover for the tool as it is; the
bound above also gives the band and the fundamental.

Run (from the repository root; first the model run whose misses are examined)::

    python benchmarks/accuracy_model.py --quick --seed 0 --out m0.json
    python benchmarks/harmonic_sum_bound.py m0.json
    python benchmarks/harmonic_sum_bound.py --true-speed m0.json
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
import scipy.fft as sfft
from scipy.signal import hilbert

ROOT = Path(__file__).resolve().parents[1]
HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))
sys.path.insert(0, str(ROOT))

import _phenom as ph  # noqa: E402
from accuracy_model import DESIGNS, make_cases, mechanism  # noqa: E402

from bearingdiag.diagnose.config import AnalysisConfig  # noqa: E402
from bearingdiag.diagnose.joint import JointConfig, joint_test  # noqa: E402

_CFG = AnalysisConfig()
#: the level the tool tests one family in one band at when all 4 families are tested
LEVEL = _CFG.detection.p_fa / (4 * len(_CFG.bands))
BAND_HALF_ZETA = (0.5, 1.0, 2.0, 4.0)
K_MAX = 8


def _ses(x: np.ndarray, fs: float, lo_hz: float, hi_hz: float, rev: np.ndarray | None):
    """SES amplitude of ``x`` band-passed to [lo, hi] Hz (ideal FFT filter) and its bin width:
    in Hz, or with ``rev`` (shaft revolutions at each sample) in orders."""
    spec = sfft.rfft(x)
    f = np.arange(spec.size) * fs / x.size
    spec[(f < lo_hz) | (f > hi_hz)] = 0
    e = np.abs(hilbert(sfft.irfft(spec, x.size))) ** 2
    if rev is None:
        return np.abs(sfft.rfft(e - e.mean())) / e.size, fs / x.size
    spr = 2 ** int(np.ceil(np.log2(x.size / rev[-1])))  # samples per revolution
    grid = np.arange(int(rev[-1] * spr)) / spr
    e = np.interp(grid, rev, e)
    return np.abs(sfft.rfft(e - e.mean())) / e.size, spr / grid.size


def level(params: ph.Params, ftf_hz: float) -> float:
    """The level the tool tests one family in one band of this record at: p_fa over families ×
    bands, the cage family tested only over ``min_periods`` cage periods (``prepare.py``)."""
    n_fam = 4 if params.duration_s >= _CFG.min_periods / ftf_hz else 3
    return _CFG.detection.p_fa / (n_fam * len(_CFG.bands))


def _oracle_bands(params: ph.Params, f_hz: float) -> list[tuple[str, float, float]]:
    """(name, lo Hz, hi Hz): around each resonance, and spanning all of them when there are two."""
    out = []
    modes = list(zip(params.resonances_hz, params.damping, strict=True))
    for c in BAND_HALF_ZETA:
        halves = [max(c * z * fn, 1.5 * f_hz) for fn, z in modes]
        for i, ((fn, _), h) in enumerate(zip(modes, halves, strict=True)):
            out.append((f"mode {i + 1}, ±{c:g}·ζ·f_n", fn - h, fn + h))
        if len(modes) > 1:
            lo = min(fn - h for (fn, _), h in zip(modes, halves, strict=True))
            hi = max(fn + h for (fn, _), h in zip(modes, halves, strict=True))
            out.append((f"all modes, ±{c:g}·ζ·f_n beyond", lo, hi))
    return out


def _band_power(spec: np.ndarray, f: np.ndarray, lo_hz: float, hi_hz: float) -> float:
    return float(np.sum(np.abs(spec[(f >= lo_hz) & (f <= hi_hz)]) ** 2))


def bound(params: ph.Params) -> tuple[float, str, float, float]:
    """The smallest p-value of the family's harmonic sum over the oracle choices, which choice,
    the in-band S/N (dB) in that choice's band, and the record's level."""
    rec = ph.generate(params)
    fam = params.fault
    f_hz = rec.truth["fault_hz"]
    shaft_hz = rec.truth["rpm_mean"] / 60.0
    ftf_hz = rec.truth["kinematic_hz"]["ftf"]
    mod_hz = {"outer": None, "inner": shaft_hz, "ball": ftf_hz}[fam]
    t = np.arange(rec.x.size) / rec.fs
    fr = ph.speed_profile(params, t)
    rev = np.concatenate(([0.0], np.cumsum(0.5 * (fr[1:] + fr[:-1]) / rec.fs)))
    domains = ("time", "order") if params.drift else ("time",)
    best, how, best_band = 1.0, "", (0.0, 0.0)
    none = np.zeros(0, dtype=bool)
    for name, lo, hi in _oracle_bands(params, f_hz):
        for dom in domains:
            amp, res = _ses(rec.x, rec.fs, lo, hi, rev if dom == "order" else None)
            f0, fm = (f_hz, mod_hz)
            if dom == "order":
                f0, fm = rec.truth["order"], (None if mod_hz is None else mod_hz / shaft_hz)
            if none.size != amp.size:
                none = np.zeros(amp.size, dtype=bool)
            for k in range(1, K_MAX + 1):
                jt = joint_test(
                    res, amp, fault=fam, f_hz=f0, f_mod_hz=fm, tolerance=0.0, guard_bins=0,
                    exclude=none, shaft=none, cfg=JointConfig(n_harmonics=k),
                )  # fmt: skip
                if jt.p_value < best:
                    best, how, best_band = jt.p_value, f"{dom}, {name}, K = {k}", (lo, hi)
    # the fault signal alone, from the same draws generate() made it with (its first use of rng)
    sig = ph.fault_signal(
        params, np.random.default_rng(np.random.SeedSequence([params.seed, 1984]))
    )[0]
    f = np.arange(rec.x.size // 2 + 1) * rec.fs / rec.x.size
    p_sig = _band_power(sfft.rfft(sig), f, *best_band)
    p_rest = _band_power(sfft.rfft(rec.x - sig), f, *best_band)
    snr_db = 10 * np.log10(p_sig / p_rest) if p_sig > 0 and p_rest > 0 else float("nan")
    return best, how, float(snr_db), level(params, ftf_hz)


def true_speed(doc: dict, cases: list[dict]) -> int:
    """``--true-speed``: the drifting misses analysed by the tool with the true speed curve."""
    from bearingdiag.bearing.geometry import load_bearing
    from bearingdiag.diagnose.pipeline import analyze
    from bearingdiag.dsp.speed import SpeedCurve, SpeedSource
    from bearingdiag.io import Recording

    print(f"# drifting misses of git {doc.get('git')}, seed {doc['seed']}, with the true speed\n")
    print("| record | SNR dB | drift | interference | mechanism | with the true speed curve |")
    print("|---|---|---|---|---|---|")
    n = right = 0
    for i, d in enumerate(doc["cases"]):
        m = mechanism(d)
        p = cases[i]["params"]
        if d["fault"] == "none" or m is None or not p.drift:
            continue
        rec = ph.generate(p)
        t = np.linspace(0.0, p.duration_s, 201)
        rpm = 60.0 * ph.speed_profile(p, t)
        curve = SpeedCurve(t, rpm, SpeedSource.PROFILE, np.ones(t.size), np.zeros(t.size, bool),
                           "the model's true speed")  # fmt: skip
        res = analyze(
            Recording(x=rec.x, fs=rec.fs, unit="m/s^2", source=f"phenom seed {p.seed}"),
            load_bearing(p.bearing), rpm=rec.truth["rpm_mean"], rpm_profile=curve,
            keep_artifacts=False,
        )  # fmt: skip
        v = res.diagnosis.fault
        conf = res.diagnosis.confidence  # None for "unknown" (no confidence is given)
        n += 1
        right += v == p.fault
        print(
            f"| {p.bearing} {p.fault} {p.fs / 1000:g} kHz {p.duration_s:.1f} s | {p.snr_db:g} "
            f"| {100 * p.drift:+.1f} % {p.drift_shape} | {p.interference} | {m} "
            f"| {v} {'–' if conf is None else f'{conf:.2f}'} |",
            flush=True,
        )
    print(f"\n{n} drifting misses; right with the true speed curve: {right}")
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("model_json", type=Path, help="accuracy_model.py --quick --out's file")
    ap.add_argument(
        "--true-speed", action="store_true",
        help="instead: the tool on the drifting misses, given the true speed curve",
    )  # fmt: skip
    args = ap.parse_args(argv)
    doc = json.loads(args.model_json.read_text())
    if doc.get("design") != "quick":
        print(f"{args.model_json}: only the quick design is supported", file=sys.stderr)
        return 2
    cases = make_cases(DESIGNS["quick"], int(doc["seed"]))
    if args.true_speed:
        return true_speed(doc, cases)
    print(
        f"# harmonic-sum bound on the misses of {args.model_json.name} (git {doc.get('git')}, "
        f"seed {doc['seed']}); level p_fa {_CFG.detection.p_fa:g} / (families × "
        f"{len(_CFG.bands)} bands) per family and band: {LEVEL:.1e} with 4 families\n"
    )
    print(
        "| record | SNR dB | drift | interference | impacts hold the band | smallest p (oracle) "
        "| level | where | in-band S/N dB |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    rows = []
    for i, d in enumerate(doc["cases"]):
        m = mechanism(d)
        if d["fault"] == "none" or m is None or not m.startswith("no line above the null"):
            continue
        p = cases[i]["params"]
        pb, how, snr, lev = bound(p)
        captured = m != "no line above the null"  # "...; the impacts hold the most impulsive band"
        rows.append((pb, lev, snr, how, captured))
        print(
            f"| {p.bearing} {p.fault} {p.fs / 1000:g} kHz {p.duration_s:.1f} s | {p.snr_db:g} "
            f"| {100 * p.drift:+.1f} % | {p.interference} | {'yes' if captured else 'no'} "
            f"| {pb:.1e} | {lev:.1e} | {how} "
            f"| {snr:.1f} |",
            flush=True,
        )
    if not rows:
        print("\nno misses 'no line above the null'")
        return 0
    pb, lev, snr = (np.array([r[i] for r in rows]) for i in range(3))
    above = pb >= lev
    k_of = np.array([int(r[3].rsplit("K = ", 1)[1]) for r in rows])
    n_orders = sum(
        1 for r, a in zip(rows, above, strict=True) if not a and r[3].startswith("order")
    )
    print(
        f"\n{pb.size} misses 'no line above the null': the oracle bound stays at or above its "
        f"record's level in {above.sum()}, below it in {(~above).sum()} (of those, only in "
        f"orders: {n_orders}; "
        f"below level/100, what a slip search over ~100 positions needs: {(pb < lev / 100).sum()})"
    )
    cap = np.array([r[4] for r in rows])
    for name, sel in (("plain misses", ~cap), ("impacts hold the band", cap)):
        for label, sub in (("all", sel), ("at or above the level", sel & above)):
            v = snr[sub & np.isfinite(snr)]
            span = (
                f"{v.min():.1f} to {v.max():.1f} dB (median {np.median(v):.1f})" if v.size else "-"
            )
            print(f"in-band S/N in the bound's band, {name}, {label} ({sub.sum()}): {span}")
    n_mode2 = sum(1 for r in rows if "mode 2" in r[3])
    n_all = sum(1 for r in rows if "all modes" in r[3])
    print(
        f"best K ≤ 3 in {(k_of <= 3).sum()} of {k_of.size}; the bound's band around mode 2 in "
        f"{n_mode2}, spanning both modes in {n_all}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
