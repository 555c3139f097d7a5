"""Does anything the tool measures tell a healthy loaded bearing's load-zone series from an
outer-race spall at the same operating point? (issue 14, false alarms; docs/validation.md,
null calibration.)

Pairs of simulated records (5-DOF model, Sawalhi & Randall 2008), healthy and with a 0.18 mm
outer-race spall, at the same bearing, speed, load, clearance and SNR: the slow, loaded
configurations whose healthy record the tool calls "outer" (null calibration, held-out set,
geometry group) and two of the SKF 6205 grid's. For each record it prints what the analysis
measured on its verdict's series — the band (centre, half-width), whether an octave of carriers
lies above it and the series' p-value there (carrier share, methods.md §7), the normalised
power of harmonics 1–4 (methods.md §6) — and, on the noise-free record, the SES harmonic profile
of BPFO (harmonics 2, 3, 4, 8 over harmonic 1, dB) in the carriers 2–6 kHz and 6–20 kHz: the
entry-and-exit pair of a load zone narrower than 180° puts a pattern on the harmonics
(Sunnersjö 1978) that a point defect's flat series does not.

    python benchmarks/loadzone_signatures.py            # 13 pairs, ~1 min on one core
    python benchmarks/loadzone_signatures.py --healthy  # 24 healthy SKF 6203 / ER-10K, ~30 s

``--healthy``: the two bearings whose 2·BSF is an integer order (4.0025 and 3.994 shaft
orders), healthy at 900/1200/2400 rpm, 500/3000 N, 5/40 µm, +10 dB: the verdicts, and whether
the ball family's sideband confirmation (methods.md §6, "Undecidable") fired on any of them.

Used to decide, not to tune: no threshold in the tool comes from it.
"""

from __future__ import annotations

import re
import sys
import time
from pathlib import Path

import numpy as np
import scipy.signal as ss

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from _common import git_commit  # noqa: E402

#: (bearing, rpm, radial load N, diametral clearance µm, SNR dB, seed)
PAIRS = [
    ("skf-6205", 600.0, 500.0, 5.0, 10.0, 11),
    ("skf-6205", 600.0, 3000.0, 5.0, -5.0, 12),
    ("skf-6203", 600.0, 3000.0, 40.0, 10.0, 13),
    ("er-10k", 600.0, 500.0, 40.0, 10.0, 14),
    ("fag-807811", 600.0, 3000.0, 5.0, 10.0, 15),
    ("fag-807811", 600.0, 5000.0, 60.0, 0.0, 16),
    ("fag-807811", 900.0, 4000.0, 40.0, 0.0, 17),
    ("fag-807811", 1800.0, 3000.0, 40.0, 10.0, 18),
    ("paper-train", 750.0, 3000.0, 40.0, 0.0, 19),
    ("trb-32208", 800.0, 3000.0, 30.0, 0.0, 20),
    ("er-10k", 900.0, 1500.0, 30.0, 0.0, 21),
    ("skf-6205", 1797.0, 500.0, 50.0, 0.0, 22),
    ("skf-6205", 1797.0, 2000.0, 5.0, 0.0, 23),
]


def harmonic_profile(x: np.ndarray, fs: float, f0: float, lo: float, hi: float) -> list[float]:
    """SES magnitude of harmonics 2, 3, 4, 8 of ``f0`` over harmonic 1 (dB) in [lo, hi] Hz."""
    sos = ss.butter(6, [lo, min(hi, 0.45 * fs)], btype="band", fs=fs, output="sos")
    e = np.abs(ss.hilbert(ss.sosfiltfilt(sos, x))) ** 2
    s = np.abs(np.fft.rfft((e - e.mean()) * np.hanning(e.size)))
    df = fs / e.size

    def at(k: int) -> float:
        i = round(k * f0 / df)
        return float(s[max(i - 3, 0) : i + 4].max())

    h1 = at(1)
    return [20 * np.log10(at(k) / h1) for k in (2, 3, 4, 8)]


def measured(res, fs: float) -> str:
    """What the analysis measured on its verdict's series (one table cell group)."""
    if res.fault in ("none", "unknown"):
        return f"{res.fault} | – | – | – |"
    w = next(e for e in res.evidence if e.fault == res.fault)
    b = res.band
    top = b.center_hz + b.bandwidth_hz / 2
    above = "yes" if 2 * top <= fs / 2 else "no"
    m = next(
        (re.search(r"whitened\): p ([0-9.e+-]+)", n) for n in w.notes if "whitened" in n), None
    )
    p_u = m.group(1) if m else ("< 0.01" if above == "yes" else "–")
    jt = getattr(w, "joint", None)
    z = (
        " ".join(
            f"{ln.power:.0f}"
            for ln in jt.lines
            if ln.order == 0 and float(ln.multiple).is_integer()
        )
        if jt is not None
        else "–"
    )
    conf = res.diagnosis.confidence
    return (
        f"{res.fault} {conf:.2f} | {b.center_hz:.0f}±{b.bandwidth_hz / 2:.0f} | {above}, p_u {p_u} "
        f"| {z} |"
    )


def healthy() -> int:
    """Healthy SKF 6203 and ER-10K records: verdicts and the sideband rule (``--healthy``)."""
    import itertools

    from bearingdiag.diagnose.detect import SIDEBAND_NOTE
    from bearingdiag.diagnose.pipeline import analyze
    from bearingdiag.io import Recording
    from bearingdiag.sim.run import simulate

    print("| bearing | rpm | load N | clearance µm | verdict | confidence | ball: sideband rule |")
    print("|---|---|---|---|---|---|---|")
    n = fa = fired = 0
    grid = itertools.product(("skf-6203", "er-10k"), (900.0, 1200.0, 2400.0), (500.0, 3000.0),
                             (5.0, 40.0))  # fmt: skip
    for i, (b, rpm, load, cl) in enumerate(grid):
        sim = simulate(b, rpm, "none", radial_load_n=load, clearance_um=cl, duration_s=1.0,
                       snr_db=10.0, seed=3000 + 2 * i)  # fmt: skip
        rec = Recording(x=sim.x, fs=sim.fs, unit=sim.unit, source=f"sim {b}")
        res = analyze(rec, b, rpm=rpm, radial_load_n=load, clearance_um=cl, keep_artifacts=False)
        ball = next(e for e in res.evidence if e.fault == "ball")
        hit = SIDEBAND_NOTE in ball.notes
        n, fa, fired = n + 1, fa + (res.fault != "none"), fired + hit
        c = res.diagnosis.confidence
        c_txt = "–" if c is None else f"{c:.2f}"
        print(f"| {b} | {rpm:g} | {load:g} | {cl:g} | {res.fault} | {c_txt} | "
              f"{'fired' if hit else '–'} |")  # fmt: skip
    print(f"\nhealthy records {n}: fault verdicts {fa}, sideband rule fired {fired}")
    return 0


def main() -> int:
    if "--healthy" in sys.argv[1:]:
        return healthy()
    import bearingdiag
    from bearingdiag.bearing.corrected import corrected_frequencies
    from bearingdiag.bearing.geometry import load_bearing
    from bearingdiag.diagnose.pipeline import analyze
    from bearingdiag.io import Recording
    from bearingdiag.sim.run import simulate

    t0 = time.perf_counter()
    print(
        "| bearing | rpm | load N | clearance µm | SNR dB | record | verdict, confidence | band Hz "
        "| octave above, p there | z of h1–h4 | noise-free 2–6 kHz: h2 h3 h4 h8 / h1 dB "
        "| 6–20 kHz |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for b, rpm, load, cl, snr, seed in PAIRS:
        bpfo = corrected_frequencies(
            load_bearing(b), rpm, radial_load_n=load, clearance_um=cl
        ).corrected.bpfo_hz
        for fault in ("none", "outer"):
            kw = {"defect_width_mm": 0.1778} if fault == "outer" else {}
            common = dict(radial_load_n=load, clearance_um=cl, duration_s=1.0, seed=seed, **kw)
            sim = simulate(b, rpm, fault, snr_db=snr, **common)
            clean = simulate(b, rpm, fault, noise_rms=0.0, **common)
            rec = Recording(x=sim.x, fs=sim.fs, unit=sim.unit, source=f"sim {b}")
            res = analyze(rec, b, rpm=rpm, radial_load_n=load, clearance_um=cl,
                          keep_artifacts=False)  # fmt: skip
            xc = np.asarray(clean.x, dtype=float)
            lo = harmonic_profile(xc, clean.fs, bpfo, 2000.0, 6000.0)
            hi = harmonic_profile(xc, clean.fs, bpfo, 6000.0, 20000.0)
            print(
                f"| {b} | {rpm:g} | {load:g} | {cl:g} | {snr:g} | "
                f"{'healthy' if fault == 'none' else 'outer spall'} | {measured(res, sim.fs)} "
                f"{' '.join(f'{v:.0f}' for v in lo)} | {' '.join(f'{v:.0f}' for v in hi)} |",
                flush=True,
            )
    print(
        f"\n# bearingdiag {bearingdiag.__version__} (git {git_commit() or '?'}): "
        f"{2 * len(PAIRS)} records in {time.perf_counter() - t0:.0f} s"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
