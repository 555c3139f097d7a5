"""Can a wide outer-race spall be told from a healthy bearing's varying compliance below the floor?

Run (from the repository root)::

    python benchmarks/low_band_vc.py          # ~1–2 min on one core

Below the demodulation floor (15 × the highest fault frequency) the tool refuses a BPFO series
as a loaded healthy bearing's varying compliance (VC; ``detect.varying_compliance_rule``,
methods.md §4). That rule is what leaves the simulator's wide (0.53 mm) outer spalls undetected
at −5 and −10 dB, where their series lives only in the ``kurtogram-low`` band. A rule that
lets them through must refuse the healthy VC that the same band shows. This script prints, for
the wide outer spalls of the quick grid and for healthy bearings (the grid's, the null
calibration's 24, the geometry group's two 0 dB cases), in the band the tool chooses below the
floor:

* ``z``: the band's impulsiveness (kurtogram statistic over its Bonferroni null, §5);
* ``h1 h2 h3``: the BPFO harmonics of the band's squared envelope spectrum, |SES| / SES(0);
* ``res/full``: the same harmonics in the SES of the band signal *minus its BPFO-synchronous
  average* (the deterministic part, averaged at the BPFO period found in the SES), over those
  of the band signal (mean of h1–h3). A deterministic, phase-locked VC leaves ≈ 0; a
  cyclostationary impact train with random slip leaves ≈ 1 (Antoni & Randall 2002; Randall &
  Antoni 2011, §4 on separating the deterministic part);
* ``fold``: the share of the folded squared envelope's excess (one BPFO period, 64 bins) within
  ±3 bins of its peak: one short burst per ball pass gives a large share;
* ``k1-3 dB``: the largest bin of the record's power spectrum at the BPFO harmonics k·f₀,
  k = 1, 2, 3 (each in ±(2 bins + 0.2 %)) over the median of its neighbourhood, and whether
  that is a line (``line``: :func:`bearingdiag.dsp.whitening.comb_lines_present`, the rule
  that keeps a BPFO series below the floor when it has none: methods.md §4, item 5). A healthy
  bearing's varying compliance falls steeply with harmonic order, so its first harmonics are
  its strongest lines; a spall's comb is flat up to k ≈ 25 and its first harmonics stay under
  the noise.

A separating rule needs a statistic whose healthy and faulty ranges do not overlap; the
script prints each statistic's range per set at the end.
"""

from __future__ import annotations

import itertools
import sys
import time
import zlib
from pathlib import Path

import numpy as np
import scipy.fft as sfft

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))
sys.path.insert(0, str(ROOT))

from _common import git_commit  # noqa: E402


def band_stats(x: np.ndarray, fs: float, bearing: str, rpm: float, load_n: float, cl_um: float):
    """The statistics of the module docstring in the tool's low band, or None (no low band)."""
    from bearingdiag.bearing.corrected import corrected_frequencies
    from bearingdiag.bearing.geometry import load_bearing
    from bearingdiag.diagnose.bands import candidate_bands
    from bearingdiag.diagnose.config import AnalysisConfig

    fr = corrected_frequencies(
        load_bearing(bearing), rpm, radial_load_n=load_n, clearance_um=cl_um
    ).corrected
    x = x - x.mean()
    n = x.size
    spec = sfft.rfft(x)
    f_max = max(fr.bpfo_hz, fr.bpfi_hz, fr.bdf_hz)
    bands, *_ = candidate_bands(x, fs, f_max, fr.shaft_hz, AnalysisConfig(), spec=spec)
    b = bands.get("kurtogram-low")
    if b is None:
        return None
    lo, hi = b.center_hz - b.bandwidth_hz / 2, b.center_hz + b.bandwidth_hz / 2
    f = np.arange(spec.size) * fs / n
    analytic = np.zeros(n, dtype=complex)
    keep = (f >= lo) & (f <= hi)
    analytic[: spec.size][keep] = 2.0 * spec[keep]
    z = sfft.ifft(analytic)
    t = np.arange(n) / fs
    e = np.abs(z) ** 2
    # the BPFO the band shows: the SES peak within ±2 %, refined to 1/24 bin on harmonics 1–3
    alpha = np.arange(n // 2 + 1) * fs / n
    ses = np.abs(sfft.rfft(e - e.mean()))
    win = (alpha > 0.98 * fr.bpfo_hz) & (alpha < 1.02 * fr.bpfo_hz)
    f0 = alpha[np.argmax(np.where(win, ses, 0.0))]
    grid = np.linspace(f0 - 0.5 * fs / n, f0 + 0.5 * fs / n, 25)

    def comb(ff: float, sig: np.ndarray) -> float:
        return sum(abs(np.sum(sig * np.exp(-2j * np.pi * k * ff * t))) ** 2 for k in (1, 2, 3))

    fb = float(grid[np.argmax([comb(ff, e) for ff in grid])])

    def lines(sig: np.ndarray) -> np.ndarray:
        ee = np.abs(sig) ** 2
        return np.array(
            [abs(np.sum(ee * np.exp(-2j * np.pi * k * fb * t))) for k in (1, 2, 3)]
        ) / np.sum(ee)

    phase = (t * fb) % 1.0
    # the BPFO-synchronous average of the real band signal, one bin per sample of a period
    nb = max(int(fs / fb), 8)
    idx = np.minimum((phase * nb).astype(int), nb - 1)
    cnt = np.maximum(np.bincount(idx, minlength=nb), 1)
    tsa = np.bincount(idx, z.real, nb) / cnt
    res = z.real - tsa[idx]
    r_spec = sfft.fft(res)
    r_spec[n // 2 :] = 0.0
    r_spec[1 : n // 2] *= 2.0
    full = lines(z)
    ratio = float(np.mean(lines(sfft.ifft(r_spec)) / np.maximum(full, 1e-300)))
    # folded squared envelope: share of its excess within ±3 of 64 bins around the peak
    i64 = np.minimum((phase * 64).astype(int), 63)
    fold = np.bincount(i64, e, 64) / np.maximum(np.bincount(i64, minlength=64), 1)
    exc = np.maximum(fold / fold.mean() - 1.0, 0.0)
    k = int(np.argmax(fold))
    conc = float(exc[[(k + j) % 64 for j in range(-3, 4)]].sum() / max(exc.sum(), 1e-300))
    from bearingdiag.dsp.whitening import comb_lines_present

    return {"band": (lo, hi), "z": b.z, "h": full, "ratio": ratio, "fold": conc,
            "k13_db": first_harmonics_db(spec, n, fs, fb),
            "line": comb_lines_present(spec, n, fs, fb, (1, 2, 3))}  # fmt: skip


def first_harmonics_db(spec: np.ndarray, n: int, fs: float, f0: float) -> float:
    """Largest |X|² bin at k·f0 (k = 1–3, ±(2 bins + 0.2 %)) over its neighbourhood's median, dB
    (the quantity :func:`~bearingdiag.dsp.whitening.comb_lines_present` tests)."""
    import math

    df, best = fs / n, 0.0
    p2 = np.abs(spec) ** 2
    for k in (1, 2, 3):
        c = k * f0 / df
        w = 2 + math.ceil(k * f0 * 0.002 / df)
        i0, i1 = math.floor(c) - w, math.ceil(c) + w + 1
        fl = np.concatenate((p2[max(i0 - 60, 1) : i0], p2[i1 : i1 + 60]))
        best = max(best, float(p2[i0:i1].max() / np.median(fl)))
    return 10.0 * math.log10(best)


def cases():
    """(set, label, simulate kwargs or a group case) for every record examined."""
    import _sim_groups as sg

    out = []
    for c, f_r, snr in itertools.product((5.0, 50.0), (500.0, 2000.0), (0.0, -5.0, -10.0)):
        tag = f"outer|0.5334|{c}|{f_r}|{snr}|0"  # accuracy_sim.py's quick-grid seed
        kw = dict(bearing="skf-6205", rpm=1797.0, fault="outer", clearance_um=c,
                  radial_load_n=f_r, duration_s=1.0, snr_db=snr, defect_width_mm=0.5334,
                  seed=zlib.crc32(tag.encode()) & 0x7FFFFFFF)  # fmt: skip
        out.append(("wide outer spall", f"{c:g} µm {f_r:g} N {snr:g} dB", kw))
    for c, f_r, snr in itertools.product((5.0, 50.0), (500.0, 2000.0), (10.0, 0.0)):
        tag = f"none|None|{c}|{f_r}|{snr}|0"
        kw = dict(bearing="skf-6205", rpm=1797.0, fault="none", clearance_um=c,
                  radial_load_n=f_r, duration_s=1.0, snr_db=snr,
                  seed=zlib.crc32(tag.encode()) & 0x7FFFFFFF)  # fmt: skip
        out.append(("healthy, grid", f"{c:g} µm {f_r:g} N {snr:g} dB", kw))
    # null_calibration.py's healthy bearings (same grid, same seeds)
    from null_calibration import BEARINGS, CLEARANCES_UM, LOADS_N, RPMS, SNRS_DB

    grid = list(itertools.product(BEARINGS, RPMS, LOADS_N, CLEARANCES_UM, SNRS_DB))
    grid = [g for i, g in enumerate(grid) if i % 5 == 0]
    for seed, (b, rpm, load, cl, snr) in enumerate(grid):
        kw = dict(bearing=b, rpm=rpm, fault="none", radial_load_n=load, clearance_um=cl,
                  duration_s=1.0, snr_db=snr, seed=1000 + seed)  # fmt: skip
        out.append(("healthy, null", f"{b} {rpm:g} rpm {load:g} N {cl:g} µm {snr:g} dB", kw))
    for g in sg.group_cases("quick", ("outer",), ("geometry",)):
        if g["fault"] == "none" and g["snr_db"] == 0.0:
            out.append(("healthy, geometry", f"{g['variant']} 0 dB", g))
    return out


def main() -> int:
    import _sim_groups as sg

    import bearingdiag
    from bearingdiag.sim.run import simulate

    t0 = time.perf_counter()
    rows = []
    for kind, label, kw in cases():
        if "group" in kw:
            sim = simulate(**sg.sim_kwargs(kw))
            x, rpm = sg.make_signal(kw, sim)
            st = band_stats(x, sim.fs, kw["bearing"], rpm, kw["load_n"], kw["clearance_um"])
        else:
            sim = simulate(**kw)
            st = band_stats(sim.x, sim.fs, kw["bearing"], kw["rpm"], kw["radial_load_n"],
                            kw["clearance_um"])  # fmt: skip
        rows.append((kind, label, st))
    print(f"# bearingdiag {bearingdiag.__version__} (git {git_commit() or '?'}): {len(rows)} "
          f"records in {time.perf_counter() - t0:.0f} s\n")  # fmt: skip
    print("| set | record | low band Hz | z | h1 h2 h3 | res/full | fold | k1-3 dB |")
    print("|---|---|---|---|---|---|---|---|")
    for kind, label, st in rows:
        if st is None:
            print(f"| {kind} | {label} | – | | | | | |")
            continue
        lo, hi = st["band"]
        h = " ".join(f"{v:.2f}" for v in st["h"])
        print(f"| {kind} | {label} | {lo:.0f}–{hi:.0f} | {st['z']:.1f} | {h} | "
              f"{st['ratio']:.2f} | {st['fold']:.2f} | {st['k13_db']:.1f}"
              f"{' line' if st['line'] else ''} |")  # fmt: skip
    print("\nRanges (records whose low band is impulsive, z ≥ 3, i.e. that the band could call):\n")
    print("| set | records | z | res/full | fold | k1-3 dB | with a line |")
    print("|---|---|---|---|---|---|---|")
    for kind in dict.fromkeys(r[0] for r in rows):
        sel = [r[2] for r in rows if r[0] == kind and r[2] is not None and r[2]["z"] >= 3.0]
        if not sel:
            print(f"| {kind} | 0 | – | – | – | – | – |")
            continue

        def rng(key: str, sel=sel) -> str:
            v = [s[key] for s in sel]
            return f"{min(v):.2f}–{max(v):.2f}"

        n_line = sum(bool(s["line"]) for s in sel)
        print(f"| {kind} | {len(sel)} | {rng('z')} | {rng('ratio')} | {rng('fold')} | "
              f"{rng('k13_db')} | {n_line}/{len(sel)} |")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
