"""Can a band's kurtosis, read at the S/N its own envelope spectrum measures, tell an impact
train from a smooth periodic source where §5's impulsiveness gate refuses a family?

Run (from the repository root)::

    python benchmarks/kurtosis_sn.py            # ~250 simulated records, ~4 min on one core
    python benchmarks/kurtosis_sn.py --quick    # the wide outer spalls and the grid's healthy

The physics (Antoni 2006, *MSSP* 20:282; Randall & Antoni 2011, §3). Let c = s + n be a band's
complex envelope, n circular Gaussian noise of power N independent of the source s of power S.
Then

    K = E|c|⁴ / (E|c|²)² − 2 = (E|s|⁴ − 2S²) / (S + N)² = K_s / (1 + N/S)²,

and with m(t) = E|s(t)|² the source's cycle-mean power (periodic at the fault period) and v(t)
the variance of |s(t)|² about it, E|s|⁴ = ⟨m²⟩ + ⟨v⟩, so

    K = ρ + ν − (S / (S + N))²,   ρ = Var_t(m) / (S + N)²,   ν = ⟨v⟩ / (S + N)² ≥ 0.

ρ is what the squared envelope spectrum measures: the power of its lines at the fault
harmonics, Σ_k a_k²/2, over SES(0)² (the mean of the squared envelope, S + N). So

* a **smooth** periodic source (a varying compliance: sinusoid-like envelope, K_s ≤ 0) gives
  K ≤ 0 at every S/N;
* an **impact train** of duty d (Var_t(m)/S² = 1/d − 1) gives (S/(S+N))² = ρ·d/(1 − d), hence
  K = ρ·(1 − d/(1 − d)) + ν ≥ ρ·(1 − 2d): at least ρ, less a small share, at every S/N.

The kurtosis of B·T independent complex samples has the null spread σ_K = 2/√(B·T). So the
band's kurtosis can refute the smooth source (K > z·σ_K), or refute the impact train the SES
measures (K < ρ − z·σ_K), only where the two predictions lie apart: ρ ≥ 2z·σ_K (z = 2.33,
1 % one-sided each). Below that the kurtosis cannot decide, whichever way the gate is set.

This script takes every family that passes the joint test in a band (after every band rule:
random-part re-test, varying-compliance rule, slip) but that §5's gate refuses (z < 3), and
every BPFO series kept below the floor, and prints K, σ_K and ρ of the band's own envelope
(the SES's band and spectrum; its whole record, no kurtogram selection), ρ / σ_K, K / ρ and
the decision: ``impacts`` (smooth refuted), ``smooth`` (impact train refuted) or
``undecidable``. Sets: the quick grid's wide (0.53 mm) outer spalls at −5/−10/−15 dB, its 32
healthy records, ``null_calibration.py``'s 24 healthy bearings and
``first_harmonics_null.py``'s 180 (the full run only).

``--calls`` prints instead K, σ_K and ρ in the band of every detected family of every fault
verdict, on ``first_harmonics_null.py``'s 180 healthy records (its false alarms) and on
``../shared/data/real`` (its calls, right or wrong): the derivation's check on what the tool
calls (an impact train: K ≈ ρ, more with ν > 0).
"""

from __future__ import annotations

import argparse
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

Z = 2.33  # one-sided 1 %


def envelope_sn(spec: np.ndarray, n: int, fs: float, band: tuple[float, float], f0: float):
    """K, σ_K and ρ of the band's complex envelope (the SES's FFT band method), the lines
    read at k·f0 (±1 bin) for every harmonic inside the envelope's bandwidth: the library's
    :func:`bearingdiag.dsp.envelope.envelope_shape`, which the load-zone rule reads."""
    from bearingdiag.dsp.envelope import envelope_shape

    sh = envelope_shape(spec, n, fs, band, f0)
    if sh is None:
        return float("nan"), float("nan"), float("nan")
    return sh.kurtosis, sh.kurtosis_sigma, sh.line_power_rel


def band_spectrum(name: str, spec, n, fs, shaft_hz, hi, p_line):
    from bearingdiag.diagnose.bands import whiten
    from bearingdiag.dsp.whitening import without_shaft_lines

    if name == "kurtogram-low":
        return without_shaft_lines(spec, n, fs, shaft_hz, hi, p_line)
    if name in ("kurtogram-cpw", "cpw"):
        return whiten(spec)
    return spec


def decision(k: float, sig: float, rho: float) -> str:
    if k > Z * sig:
        return "impacts"
    if k < rho - Z * sig:
        return "smooth"
    return "undecidable"


def examine(x, fs, bearing, rpm, load, cl):
    """Rows (band, family, z, K, σ_K, ρ) for the families of the module docstring."""
    from bearingdiag.io import Recording

    rec = Recording(x=x, fs=fs, unit="m/s^2", source="sim")
    return _rows(rec, bearing, dict(rpm=rpm, radial_load_n=load, clearance_um=cl), calls=False)


def _rows(rec, bearing, kw: dict, *, calls: bool):
    """The verdict and the rows: the gated families (``calls`` False) or every detected
    family of a fault verdict (``calls`` True)."""
    from bearingdiag.diagnose import families
    from bearingdiag.diagnose.pipeline import analyze

    cap: dict = {}
    orig = families.decide

    def spy(per_band, bands, specs, opts, **kw):
        cap["per_band"], cap["bands"], cap["opts"] = per_band, bands, opts
        return orig(per_band, bands, specs, opts, **kw)

    families.decide = spy
    try:
        res = analyze(rec, bearing, keep_artifacts=False, **kw)
    finally:
        families.decide = orig
    if "bands" not in cap or (calls and res.fault in ("none", "unknown")):
        return res.fault, []
    x = rec.x if rec.x.ndim == 1 else rec.x[:, 0]
    fs = rec.fs
    spec = sfft.rfft(x - x.mean())
    shaft = float(res.frequencies.corrected.shaft_hz)
    opts = cap["opts"]
    rows = []
    if calls:
        for ev in res.evidence:
            if ev.detected and ev.found_hz and ev.band_method in cap["bands"]:
                b = cap["bands"][ev.band_method]
                lo, hi = b.center_hz - b.bandwidth_hz / 2, b.center_hz + b.bandwidth_hz / 2
                sp = band_spectrum(ev.band_method, spec, x.size, fs, shaft, hi,
                                   opts.detection.line_p)  # fmt: skip
                k, sig, rho = envelope_sn(sp, x.size, fs, (lo, hi), float(ev.found_hz))
                rows.append((ev.band_method, ev.fault, b.z, k, sig, rho, (lo, hi)))
        return res.fault, rows
    for name, evs in cap["per_band"].items():
        b = cap["bands"][name]
        lo, hi = b.center_hz - b.bandwidth_hz / 2, b.center_hz + b.bandwidth_hz / 2
        for ev in evs:
            kept_low = ev.fault == "outer" and ev.no_first_harmonics
            if not ev.detected or not ev.found_hz or (b.z >= opts.impulsive_z and not kept_low):
                continue
            sp = band_spectrum(name, spec, x.size, fs, shaft, hi, opts.detection.line_p)
            k, sig, rho = envelope_sn(sp, x.size, fs, (lo, hi), float(ev.found_hz))
            rows.append((name, ev.fault, b.z, k, sig, rho, (lo, hi)))
    return res.fault, rows


def cases(quick: bool):
    from null_calibration import BEARINGS, CLEARANCES_UM, LOADS_N, RPMS, SNRS_DB

    out = []
    for c, f_r, snr in itertools.product((5.0, 50.0), (500.0, 2000.0), (-5.0, -10.0, -15.0)):
        tag = f"outer|0.5334|{c}|{f_r}|{snr}|0"  # accuracy_sim.py's quick-grid seed
        kw = dict(bearing="skf-6205", rpm=1797.0, fault="outer", clearance_um=c,
                  radial_load_n=f_r, duration_s=1.0, snr_db=snr, defect_width_mm=0.5334,
                  seed=zlib.crc32(tag.encode()) & 0x7FFFFFFF)  # fmt: skip
        out.append(("wide outer spall", f"{c:g} µm {f_r:g} N {snr:g} dB", kw))
    for c, f_r, snr, s in itertools.product((5.0, 50.0), (500.0, 2000.0),
                                            (0.0, -5.0, -10.0, -15.0), (0, 1)):  # fmt: skip
        tag = f"none|None|{c}|{f_r}|{snr}|{s}"
        kw = dict(bearing="skf-6205", rpm=1797.0, fault="none", clearance_um=c,
                  radial_load_n=f_r, duration_s=1.0, snr_db=snr,
                  seed=zlib.crc32(tag.encode()) & 0x7FFFFFFF)  # fmt: skip
        out.append(("healthy, grid", f"{c:g} µm {f_r:g} N {snr:g} dB #{s}", kw))
    if quick:
        return out
    grid = list(itertools.product(BEARINGS, RPMS, LOADS_N, CLEARANCES_UM, SNRS_DB))
    grid = [g for i, g in enumerate(grid) if i % 5 == 0]
    for seed, (b, rpm, load, cl, snr) in enumerate(grid):  # null_calibration.py's
        kw = dict(bearing=b, rpm=rpm, fault="none", radial_load_n=load, clearance_um=cl,
                  duration_s=1.0, snr_db=snr, seed=1000 + seed)  # fmt: skip
        out.append(("healthy, null", f"{b} {rpm:g} rpm {load:g} N {cl:g} µm {snr:g} dB", kw))
    fh = itertools.product(BEARINGS, (600.0, 1800.0, 3000.0), (500.0, 3000.0), (5.0, 40.0),
                           (10.0, -5.0, -10.0))  # fmt: skip
    for i, (b, rpm, load, cl, snr) in enumerate(fh):  # first_harmonics_null.py's
        kw = dict(bearing=b, rpm=rpm, fault="none", radial_load_n=load, clearance_um=cl,
                  duration_s=1.0, snr_db=snr, seed=7000 + i)  # fmt: skip
        out.append(("healthy, 180", f"{b} {rpm:g} rpm {load:g} N {cl:g} µm {snr:g} dB", kw))
    return out


def main(argv: list[str] | None = None) -> int:
    import bearingdiag
    from bearingdiag.sim.run import simulate

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="spalls and grid healthy only")
    ap.add_argument("--calls", action="store_true", help="every fault call's band instead")
    args = ap.parse_args(argv)
    if args.calls:
        return print_calls()
    t0 = time.perf_counter()
    rows = []
    todo = cases(args.quick)
    for kind, label, kw in todo:
        sim = simulate(**kw)
        verdict, found = examine(sim.x, sim.fs, kw["bearing"], kw["rpm"], kw["radial_load_n"],
                                 kw["clearance_um"])  # fmt: skip
        rows += [(kind, label, verdict, *r) for r in found]
    print(f"# bearingdiag {bearingdiag.__version__} (git {git_commit() or '?'}): {len(todo)} "
          f"records in {time.perf_counter() - t0:.0f} s; z = {Z} (1 % one-sided)\n")  # fmt: skip
    print("| set | record | verdict | band | family | Hz | gate z | K | σ_K | ρ | ρ/σ_K | K/ρ | "
          "kurtosis decides |")  # fmt: skip
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for kind, label, verdict, name, fam, zb, k, sig, rho, (lo, hi) in rows:
        kr = f"{k / rho:.2f}" if rho > 0 else "–"
        print(f"| {kind} | {label} | {verdict} | {name} | {fam} | {lo:.0f}–{hi:.0f} | {zb:.1f} | "
              f"{k:.3f} | {sig:.3f} | {rho:.3f} | {rho / sig:.2f} | {kr} | "
              f"{decision(k, sig, rho)} |")  # fmt: skip
    print("\nPer set, the families §5's gate refuses (z < 3):\n")
    print("| set | refused | impacts | smooth | undecidable | ρ/σ_K | K/σ_K |")
    print("|---|---|---|---|---|---|---|")
    for kind in dict.fromkeys(r[0] for r in todo):
        sel = [r for r in rows if r[0] == kind and r[5] < 3.0]
        if not sel:
            print(f"| {kind} | 0 | | | | | |")
            continue
        d = [decision(r[6], r[7], r[8]) for r in sel]
        rs = [r[8] / r[7] for r in sel]
        ks = [r[6] / r[7] for r in sel]
        print(f"| {kind} | {len(sel)} | {d.count('impacts')} | {d.count('smooth')} | "
              f"{d.count('undecidable')} | {min(rs):.2f}–{max(rs):.2f} | "
              f"{min(ks):.2f}–{max(ks):.2f} |")  # fmt: skip
    return 0


def print_calls() -> int:
    """``--calls``: the fault verdicts of the 180 healthy records and of the real records."""
    import accuracy_real as ar

    import bearingdiag
    from bearingdiag.io import Recording, read
    from bearingdiag.sim.run import simulate

    t0 = time.perf_counter()
    out = []
    for kind, label, kw in cases(False):
        if kind != "healthy, 180":
            continue
        sim = simulate(**kw)
        rec = Recording(x=sim.x, fs=sim.fs, unit=sim.unit, source=label)
        v, rows = _rows(rec, kw["bearing"], dict(rpm=kw["rpm"], radial_load_n=kw["radial_load_n"],
                        clearance_um=kw["clearance_um"]), calls=True)  # fmt: skip
        out += [(kind, label, "none", v, *r) for r in rows]
    data = ar.default_data_dir()
    if data.is_dir():
        for row in ar.read_index(data):
            rec = read(data / f"{row['id']}.wav")
            truth = str(ar._get(row, rec.meta, "fault_type", "fault", "type") or "none")
            v, rows = _rows(rec, ar.bearing_of(row, rec.meta), {}, calls=True)
            out += [("real", row["id"], truth.strip().lower(), v, *r) for r in rows]
    print(f"# bearingdiag {bearingdiag.__version__} (git {git_commit() or '?'}): fault calls in "
          f"{time.perf_counter() - t0:.0f} s\n")  # fmt: skip
    print("| set | record | truth | verdict | band | family | z | K | σ_K | ρ | K/ρ | kurtosis |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for kind, label, truth, v, name, fam, zb, k, sig, rho, _ in out:
        kr = f"{k / rho:.2f}" if rho > 0 else "–"
        print(f"| {kind} | {label} | {truth} | {v} | {name} | {fam} | {zb:.1f} | {k:.3f} | "
              f"{sig:.3f} | {rho:.3f} | {kr} | {decision(k, sig, rho)} |")  # fmt: skip
    print("\n| set | calls (verdict's own family) | K/ρ | impacts | smooth | undecidable |")
    print("|---|---|---|---|---|---|")
    for kind in ("healthy, 180", "real"):
        sel = [r for r in out if r[0] == kind and r[5] == r[3] and r[9] > 0]
        if not sel:
            continue
        d = [decision(r[7], r[8], r[9]) for r in sel]
        kr = [r[7] / r[9] for r in sel]
        print(f"| {kind} | {len(sel)} | {min(kr):.2f}–{max(kr):.2f} | {d.count('impacts')} | "
              f"{d.count('smooth')} | {d.count('undecidable')} |")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
