"""How much evidence do the model's low-S/N misses hold? A bound for the joint statistic
(issue 14 item 1; docs/methods.md §6, "What the sum cannot find").

For every faulty record of ``benchmarks/accuracy_model.py`` whose miss its mechanism table calls
"no line above the null", the record is generated again (``benchmarks/_phenom.py``, the same
draws) and the tool's own harmonic sum (:func:`bearingdiag.diagnose.joint.joint_test`) is read
with everything a real analysis does not know given to it:

* the **true fundamental** (the record's mean impulse rate): no slip search, n_eff = 1;
* **oracle bands** around the fault's true resonance f_n (half-widths 0.5, 1, 2 and 4 × ζ·f_n,
  at least 1.5 × the fault rate);
* for a drifting record also the **true speed curve** (the squared envelope resampled to
  uniform shaft angle: the order domain with a perfect tacho);
* the **best number of harmonics K = 1…8** pooled.

The smallest p-value over all those choices, chosen in hindsight, is optimistic: it is a lower
bound on what the sum could reach in any of these bands. The tool tests each family at
p_fa / (families × bands) = 10⁻³/20 = 5·10⁻⁵ and, searching the slip window, multiplies by
n_eff ≈ 10²; a record whose bound stays above 5·10⁻⁵ holds too little in its SES for any
harmonic sum at the tool's false-alarm rate, whatever its K, band or speed.

Run (from the repository root; first the model run whose misses are examined)::

    python benchmarks/accuracy_model.py --quick --seed 0 --out m0.json
    python benchmarks/harmonic_sum_bound.py m0.json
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

from bearingdiag.diagnose.joint import JointConfig, joint_test  # noqa: E402

#: the level the tool tests one family in one band at (p_fa 1e-3 over 4 families × 5 bands)
LEVEL = 1e-3 / (4 * 5)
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


def bound(params: ph.Params) -> tuple[float, str]:
    """The smallest p-value of the family's harmonic sum over the oracle choices, and which."""
    rec = ph.generate(params)
    fam = params.fault
    f_hz = rec.truth["fault_hz"]
    shaft_hz = rec.truth["rpm_mean"] / 60.0
    mod_hz = {"outer": None, "inner": shaft_hz, "ball": rec.truth["kinematic_hz"]["ftf"]}[fam]
    fn, zeta = params.resonances_hz[0], params.damping[0]
    t = np.arange(rec.x.size) / rec.fs
    fr = ph.speed_profile(params, t)
    rev = np.concatenate(([0.0], np.cumsum(0.5 * (fr[1:] + fr[:-1]) / rec.fs)))
    domains = ("time", "order") if params.drift else ("time",)
    best, how = 1.0, ""
    for c in BAND_HALF_ZETA:
        half = max(c * zeta * fn, 1.5 * f_hz)
        for dom in domains:
            amp, res = _ses(rec.x, rec.fs, fn - half, fn + half, rev if dom == "order" else None)
            f0, fm = (f_hz, mod_hz)
            if dom == "order":
                f0, fm = rec.truth["order"], (None if mod_hz is None else mod_hz / shaft_hz)
            none = np.zeros(amp.size, dtype=bool)
            for k in range(1, K_MAX + 1):
                jt = joint_test(
                    res, amp, fault=fam, f_hz=f0, f_mod_hz=fm, tolerance=0.0, guard_bins=0,
                    exclude=none, shaft=none, cfg=JointConfig(n_harmonics=k),
                )  # fmt: skip
                if jt.p_value < best:
                    best, how = jt.p_value, f"{dom}, band ±{c:g}·ζ·f_n, K = {k}"
    return best, how


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("model_json", type=Path, help="accuracy_model.py --quick --out's file")
    args = ap.parse_args(argv)
    doc = json.loads(args.model_json.read_text())
    if doc.get("design") != "quick":
        print(f"{args.model_json}: only the quick design is supported", file=sys.stderr)
        return 2
    cases = make_cases(DESIGNS["quick"], int(doc["seed"]))
    print(
        f"# harmonic-sum bound on the misses of {args.model_json.name} (git {doc.get('git')}, "
        f"seed {doc['seed']}); level {LEVEL:.0e} per family and band\n"
    )
    print("| record | SNR dB | drift | interference | smallest p (oracle) | where |")
    print("|---|---|---|---|---|---|")
    ps = []
    for i, d in enumerate(doc["cases"]):
        m = mechanism(d)
        if d["fault"] == "none" or m is None or not m.startswith("no line above the null"):
            continue
        p = cases[i]["params"]
        pb, how = bound(p)
        ps.append(pb)
        print(
            f"| {p.bearing} {p.fault} {p.fs / 1000:g} kHz {p.duration_s:.1f} s | {p.snr_db:g} "
            f"| {100 * p.drift:+.1f} % | {p.interference} | {pb:.1e} | {how} |",
            flush=True,
        )
    a = np.array(ps)
    print(
        f"\n{a.size} misses 'no line above the null': the oracle bound stays at or above the "
        f"level {LEVEL:.0e} in {(a >= LEVEL).sum()}, below it in {(a < LEVEL).sum()} "
        f"(below {LEVEL / 100:.0e}, what a slip search over ~100 positions needs: "
        f"{(a < LEVEL / 100).sum()})"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
