"""Can the record tell a wide outer spall from a roller's load-zone entry below the floor?

Run (from the repository root)::

    python benchmarks/load_zone_edges.py          # ~4–6 min on one core
    python benchmarks/load_zone_edges.py --few    # the 3 FAG records, the spalls (~1 min)

``detection.flat_comb_ungated`` (off) finds the quick grid's four wide (0.53 mm) outer spalls at
−10 dB but adds three healthy alarms on ``first_harmonics_null.py``'s records (FAG 807811,
1800 rpm, 40 µm: 500 N −5 dB, 3000 N −5/−10 dB): a BPFO series below the floor without first
harmonics in a band that is not impulsive (validation.md, "Sensitivity below the floor"). This
script measures three candidate separations, each from physics, in the tool's ``kurtogram-low``
band, on those records, the spalls, FAG 807811 spalls at the same speed and load (the same
bearing and transfer path as the three healthy records), the 180 healthy records of
``first_harmonics_null.py`` and the null calibration's 24:

* **Two edges.** A fixed load zone has an entry and an exit edge n_l = 2ψ_l·Z/2π roller
  pitches apart (ψ_l from Harris's load distribution at the stated load and clearance,
  physics.md §2.4, ``bearing.contact.radial_load_distribution``). A comb from two such edges
  has harmonic magnitudes ∝ |cos(π k n_l)| along k, in the squared envelope (``r_ses``: the
  correlation of |h_k|, k·f₀ < B/2, with it) and in the record's raw comb k·f₀ inside the band
  (``r_raw``: the correlation of the lines' dB with the quasi-static load function's Fourier
  coefficients at k·Z, |∫₀^ψ_l (cos ψ − cos ψ_l)ⁿ cos(kZψ) dψ| in dB, both detrended linearly
  in k). A 0.53 mm spall's two edges are ~3 % of a pitch apart: a flat envelope.
* **The envelope's harmonic decay.** ``h2/h1``: the squared envelope spectrum's second BPFO
  harmonic over its first, each divided by the band's triangular weight 1 − k·f₀/B (the
  share of the band's bin pairs that carry cyclic frequency k·f₀): ≈ 1 for bursts shorter
  than 1/B, less for longer ones.
* **A healthy twin.** ``twin``: the modulation depth |h₁| (SES line over SES(0), triangle
  corrected) that a noise-free healthy bearing simulated at the record's stated bearing,
  speed, load and clearance makes in the same band. Additive content independent of the
  comb only lowers the depth (by S/(S+N)), whatever the transfer path's gain, so a record
  whose depth (``depth``) exceeds its twin's holds more than the twin's varying compliance
  (``rec/twin`` > 1).

A separating rule needs a statistic whose healthy and faulty ranges do not overlap; the
script prints each statistic's range per set at the end.
"""

from __future__ import annotations

import argparse
import itertools
import math
import sys
import time
import zlib
from pathlib import Path

import numpy as np
import scipy.fft as sfft

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE))

from _common import git_commit  # noqa: E402

BEARINGS = ("skf-6205", "skf-6203", "er-10k", "nsk-7314b", "fag-807811")  # first_harmonics_null
#: the healthy twin's SNR: practically noise-free (simulate()'s snr_db=None adds its default noise)
TWIN_SNR_DB = 60.0


def load_zone_pitches(bearing: str, load_n: float, clearance_um: float) -> tuple[float, float]:
    """(ψ_l in degrees, n_l = 2ψ_l·Z/360 roller pitches) from Harris's load distribution."""
    from bearingdiag.bearing.contact import hertz_constants, radial_load_distribution
    from bearingdiag.bearing.geometry import load_bearing

    b = load_bearing(bearing)
    k = hertz_constants(b)
    lz = radial_load_distribution(b.n_elements, k.k_total, load_n, clearance_um, k.exponent)
    return lz.half_angle_deg, 2.0 * lz.half_angle_deg / 360.0 * b.n_elements


def load_function_db(m: int, psi_l_deg: float, n: float) -> float:
    """|∫₀^ψ_l (cos ψ − cos ψ_l)ⁿ cos(mψ) dψ| in dB: a quasi-static load zone's m-th order."""
    from scipy.integrate import quad

    p = math.radians(psi_l_deg)
    v, _ = quad(lambda s: (math.cos(s) - math.cos(p)) ** n * math.cos(m * s), 0.0, p, limit=400)
    return 20.0 * math.log10(abs(v) + 1e-300)


def _band_envelope(x: np.ndarray, fs: float, lo: float, hi: float) -> np.ndarray:
    spec = sfft.rfft(x - x.mean())
    f = np.arange(spec.size) * fs / x.size
    an = np.zeros(x.size, dtype=complex)
    keep = (f >= lo) & (f <= hi)
    an[: spec.size][keep] = 2.0 * spec[keep]
    return np.abs(sfft.ifft(an)) ** 2


def _harmonics(e: np.ndarray, fs: float, f0: float, ks: list[int]) -> np.ndarray:
    t = np.arange(e.size) / fs
    ec = e - e.mean()
    return np.array([np.sum(ec * np.exp(-2j * np.pi * k * f0 * t)) for k in ks]) / np.sum(e)


def record_stats(x: np.ndarray, fs: float, kw: dict) -> dict | None:
    """The statistics of the module docstring in the tool's low band (None: no low band)."""
    from bearingdiag.bearing.contact import hertz_constants
    from bearingdiag.bearing.corrected import corrected_frequencies
    from bearingdiag.bearing.geometry import load_bearing
    from bearingdiag.diagnose.bands import candidate_bands
    from bearingdiag.diagnose.config import AnalysisConfig
    from bearingdiag.sim.run import simulate

    b = load_bearing(kw["bearing"])
    fr = corrected_frequencies(
        b, kw["rpm"], radial_load_n=kw["radial_load_n"], clearance_um=kw["clearance_um"]
    ).corrected
    n = x.size
    spec = sfft.rfft(x - x.mean())
    f_max = max(fr.bpfo_hz, fr.bpfi_hz, fr.bdf_hz)
    bands, *_ = candidate_bands(x, fs, f_max, fr.shaft_hz, AnalysisConfig(), spec=spec)
    band = bands.get("kurtogram-low")
    if band is None:
        return None
    lo, hi = band.center_hz - band.bandwidth_hz / 2, band.center_hz + band.bandwidth_hz / 2
    e = _band_envelope(x, fs, lo, hi)
    alpha = np.arange(n // 2 + 1) * fs / n
    ses = np.abs(sfft.rfft(e - e.mean()))
    win = (alpha > 0.98 * fr.bpfo_hz) & (alpha < 1.02 * fr.bpfo_hz)
    f0 = float(alpha[np.argmax(np.where(win, ses, 0.0))])
    grid = np.linspace(f0 - 0.5 * fs / n, f0 + 0.5 * fs / n, 25)
    f0 = float(grid[np.argmax([np.sum(np.abs(_harmonics(e, fs, g, [1, 2, 3])) ** 2)
                               for g in grid])])  # fmt: skip
    width = hi - lo
    ks = [k for k in range(1, 9) if k * f0 < width / 2] or [1]
    tri = np.array([1.0 - k * f0 / width for k in ks])
    h = np.abs(_harmonics(e, fs, f0, ks)) / tri
    # the SES floor at h1: median of ±10 % around it without ±3 bins
    c = round(f0 * n / fs)
    w = max(int(0.1 * c), 20)
    floor = float(np.median(np.concatenate((ses[max(c - w, 1) : c - 3], ses[c + 4 : c + w]))))
    h1_over_floor = float(abs(_harmonics(e, fs, f0, [1])[0]) * np.sum(e) / max(floor, 1e-300))
    psi_l, n_l = load_zone_pitches(kw["bearing"], kw["radial_load_n"], kw["clearance_um"])
    d = n_l % 1.0
    pattern = np.abs(np.cos(np.pi * np.array(ks) * d))
    r_ses = float(np.corrcoef(h, pattern)[0, 1]) if len(ks) >= 3 else float("nan")
    # the raw comb k·f0 inside the band against the quasi-static load function's orders k·Z
    p2 = np.abs(spec) ** 2
    df = fs / n
    kr = np.arange(max(1, math.ceil(lo / f0)), int(hi / f0) + 1)
    raw = []
    for k in kr:
        cc = k * f0 / df
        ww = 2 + math.ceil(k * f0 * 0.002 / df)
        i0, i1 = math.floor(cc) - ww, math.ceil(cc) + ww + 1
        fl = np.concatenate((p2[max(i0 - 60, 1) : i0], p2[i1 : i1 + 60]))
        raw.append(10.0 * math.log10(p2[i0:i1].max() / np.median(fl)))
    exponent = hertz_constants(b).exponent
    pred = np.array([load_function_db(int(k) * b.n_elements, psi_l, exponent) for k in kr])
    r_raw = float("nan")
    if kr.size >= 3:
        a = np.vstack([kr, np.ones(kr.size)]).T
        rr = np.asarray(raw) - a @ np.linalg.lstsq(a, np.asarray(raw), rcond=None)[0]
        pp = pred - a @ np.linalg.lstsq(a, pred, rcond=None)[0]
        r_raw = float(np.corrcoef(rr, pp)[0, 1])
    twin_kw = {k: v for k, v in kw.items() if k not in ("fault", "defect_width_mm", "snr_db")}
    twin = simulate(**{**twin_kw, "fault": "none", "snr_db": TWIN_SNR_DB})
    et = _band_envelope(twin.x, twin.fs, lo, hi)
    depth_twin = float(abs(_harmonics(et, twin.fs, f0, [1])[0]) / tri[0])
    return {"band": (lo, hi), "z": float(band.z), "n_l": n_l, "h1_floor": h1_over_floor,
            "depth": float(h[0]), "h2h1": float(h[1] / h[0]) if len(ks) > 1 else float("nan"),
            "r_ses": r_ses, "r_raw": r_raw, "twin": depth_twin,
            "ratio": float(h[0] / max(depth_twin, 1e-300))}  # fmt: skip


def cases(few: bool) -> list[tuple[str, str, dict]]:
    """(set, label, simulate() keywords) for every record examined."""
    out = []
    grid = itertools.product(BEARINGS, (600.0, 1800.0, 3000.0), (500.0, 3000.0), (5.0, 40.0),
                             (10.0, -5.0, -10.0))  # fmt: skip
    for i, (b, rpm, load, cl, snr) in enumerate(grid):
        kw = dict(bearing=b, rpm=rpm, fault="none", radial_load_n=load, clearance_um=cl,
                  duration_s=1.0, snr_db=snr, seed=7000 + i)  # fmt: skip
        label = f"{b} {rpm:g} rpm {load:g} N {cl:g} µm {snr:g} dB"
        if b == "fag-807811" and rpm == 1800.0 and cl == 40.0 and (load, snr) in (
            (500.0, -5.0), (3000.0, -5.0), (3000.0, -10.0)):  # fmt: skip
            out.append(("healthy FAG, the option's alarms", label, kw))
        elif not few:
            out.append(("healthy, first_harmonics_null", label, kw))
    for snr, cl, load in itertools.product((-10.0, -5.0), (5.0, 50.0), (500.0, 2000.0)):
        tag = f"outer|0.5334|{cl}|{load}|{snr}|0"  # accuracy_sim.py's quick-grid seed
        kw = dict(bearing="skf-6205", rpm=1797.0, fault="outer", clearance_um=cl,
                  radial_load_n=load, duration_s=1.0, snr_db=snr, defect_width_mm=0.5334,
                  seed=zlib.crc32(tag.encode()) & 0x7FFFFFFF)  # fmt: skip
        out.append((f"wide outer spall {snr:g} dB", f"{cl:g} µm {load:g} N", kw))
    for j, (w, load, snr) in enumerate(itertools.product((0.5334, 1.0), (500.0, 3000.0),
                                                         (-5.0, -10.0))):  # fmt: skip
        kw = dict(bearing="fag-807811", rpm=1800.0, fault="outer", clearance_um=40.0,
                  radial_load_n=load, duration_s=1.0, snr_db=snr, defect_width_mm=w,
                  seed=8100 + j)  # fmt: skip
        out.append(("FAG spall, 1800 rpm, 40 µm", f"{w:g} mm {load:g} N {snr:g} dB", kw))
    if not few:
        from null_calibration import BEARINGS as NB
        from null_calibration import CLEARANCES_UM, LOADS_N, RPMS, SNRS_DB

        grid = list(itertools.product(NB, RPMS, LOADS_N, CLEARANCES_UM, SNRS_DB))
        grid = [g for i, g in enumerate(grid) if i % 5 == 0]
        for seed, (b, rpm, load, cl, snr) in enumerate(grid):
            kw = dict(bearing=b, rpm=rpm, fault="none", radial_load_n=load, clearance_um=cl,
                      duration_s=1.0, snr_db=snr, seed=1000 + seed)  # fmt: skip
            out.append(("healthy, null calibration", f"{b} {rpm:g} rpm {load:g} N {cl:g} µm "
                        f"{snr:g} dB", kw))  # fmt: skip
    return out


def _fmt(v: float, spec: str = ".2f") -> str:
    return "–" if not math.isfinite(v) else format(v, spec)


def main() -> int:
    import bearingdiag
    from bearingdiag.sim.run import simulate

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--few", action="store_true", help="the 3 FAG records and the spalls only")
    args = ap.parse_args()
    t0 = time.perf_counter()
    rows = []
    for kind, label, kw in cases(args.few):
        sim = simulate(**kw)
        rows.append((kind, label, record_stats(sim.x, sim.fs, kw)))
    print(f"# bearingdiag {bearingdiag.__version__} (git {git_commit() or '?'}): {len(rows)} "
          f"records in {time.perf_counter() - t0:.0f} s\n")  # fmt: skip
    keys = ("z", "n_l", "h1_floor", "depth", "h2h1", "r_ses", "r_raw", "twin", "ratio")
    print("| set | record | low band Hz | " + " | ".join(keys) + " |")
    print("|---|---|---|" + "---|" * len(keys))
    for kind, label, st in rows:
        if st is None:
            continue
        if kind.startswith("healthy,") and st["h1_floor"] < 5.0:
            continue  # the long sets: only records whose band shows a BPFO line
        lo, hi = st["band"]
        print(f"| {kind} | {label} | {lo:.0f}–{hi:.0f} | "
              + " | ".join(_fmt(st[k], ".3f" if k in ("depth", "twin") else ".2f") for k in keys)
              + " |")  # fmt: skip
    print("\nRanges (healthy sets: records whose low band's SES line at f₀ stands ≥ 5× its floor "
          "median):\n")  # fmt: skip
    print("| set | records | " + " | ".join(keys[2:]) + " |")
    print("|---|---|" + "---|" * (len(keys) - 2))
    for kind in dict.fromkeys(r[0] for r in rows):
        sel = [r[2] for r in rows if r[0] == kind and r[2] is not None]
        if kind.startswith("healthy,"):
            sel = [s for s in sel if s["h1_floor"] >= 5.0]
        if not sel:
            print(f"| {kind} | 0 |" + " – |" * (len(keys) - 2))
            continue

        def rng(key: str, sel=sel) -> str:
            v = [s[key] for s in sel if math.isfinite(s[key])]
            return f"{min(v):.2f}–{max(v):.2f}" if v else "–"

        print(f"| {kind} | {len(sel)} | " + " | ".join(rng(k) for k in keys[2:]) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
