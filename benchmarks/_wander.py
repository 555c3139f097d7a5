"""The ``wander`` section of ``accuracy_varspeed.py`` (session 24): a machine whose speed wanders
by a fraction of a percent within the record — a train's or a drive's speed is never held
exactly — with shaft-synchronous content that follows the shaft's angle.

Every record is built here from its truth (not the simulator: the speed curve is a sine, which
the simulator's ramp profiles do not make): the shaft turns at f̄·(1 + δ·sin(2πt/P + φ)), δ =
0.2 / 0.4 / 0.7 / 1 %, P = 0.5 / 1.3 / 3 s; on that angle lie shaft harmonics 1–8 of an
imbalance (1× dominant), a misalignment (2× dominant, 1×, 3×) or a looseness-like comb
(falling as 1/√k), and a rub once per revolution ringing a structural mode (0.15 fs) — the
shaft comb of the envelope spectrum; a defect's impacts ring a mode at 0.3 fs at the
defect's order of the same angle (outer race: BPFO, constant; inner race: BPFI, its load zone
modulating them once per revolution) with a random 0–1 % slip; white noise. Bearings: the
ADI rig's ER-10K (BPFO 3.052, BPFI 4.948, 2·BSF 3.984 orders: every family next to a shaft
harmonic) at 1800 / 2400 / 3000 rpm and the catalog's NSK 6203ZZ (BPFI 4.947, 2·BSF 3.988
orders) at 1797 rpm; 2 s at 20 kHz and 10 s at 12 / 50 kHz; the rpm stated 0, ±0.5, ±1 % off
the mean. A healthy record called faulty is re-run at the constant mean speed (its twin):
a false alarm the twin raises too is not the wander's.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from _common import varspeed_summary

from bearingdiag.bearing.geometry import load_bearing
from bearingdiag.bearing.kinematics import characteristic_frequencies
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.io.recording import Recording

ER10K = load_bearing("er-10k")  # the ADI rig's, from the cited catalog (configs/bearings)
#: (label, bearing, mean rpm per record index)
GEOMETRIES = (
    ("ER-10K", ER10K, (1800.0, 2400.0, 3000.0)),
    ("NSK 6203ZZ", "nsk-6203zz", (1797.0,)),
)
#: (duration s, sampling rates cycled)
DURATIONS = ((2.0, (20_000.0,)), (10.0, (12_000.0, 50_000.0)))
WANDERS = (0.002, 0.004, 0.007, 0.01)
PERIODS_S = (0.5, 1.3, 3.0)
STATED = (0.0, 0.005, -0.005, 0.01, -0.01)
SHAFT = {
    "imbalance": (1.0, 0.3, 0.15, 0.1, 0.05, 0.05, 0.03, 0.03),
    "misalignment": (0.5, 1.0, 0.4, 0.2, 0.1, 0.08, 0.05, 0.04),
    "harmonics": tuple(1 / math.sqrt(k) for k in range(1, 9)),
}
#: per (geometry, duration, wander): two healthy records (two shaft patterns), inner, outer
CASES = (("none", 0), ("none", 1), ("inner", 2), ("outer", 0))


def _ring(hits_s: np.ndarray, amps: np.ndarray, f_hz: float, fs: float, n: int) -> np.ndarray:
    """Impacts at ``hits_s`` ringing a mode at ``f_hz`` (damping 4 %)."""
    x = np.zeros(n)
    idx = np.round(hits_s * fs).astype(int)
    keep = idx < n
    np.add.at(x, idx[keep], amps[keep])
    m = int(fs * 6 / (2 * math.pi * f_hz * 0.04))
    t = np.arange(m) / fs
    h = np.exp(-2 * math.pi * f_hz * 0.04 * t) * np.sin(2 * math.pi * f_hz * t)
    return np.convolve(x, h)[:n]


def _hits(theta: np.ndarray, order: float, fs: float) -> np.ndarray:
    """Times (s) where ``order`` × the shaft angle (revolutions) passes an integer."""
    c = np.floor(order * theta)
    return np.nonzero(np.diff(c) > 0)[0] / fs


def orders_of(bearing: Any) -> dict[str, float]:
    """The bearing's defect orders (per shaft revolution)."""
    b = load_bearing(bearing) if isinstance(bearing, str) else bearing
    fr = characteristic_frequencies(b, 60.0)
    return {"outer": float(fr.bpfo_hz), "inner": float(fr.bpfi_hz)}


def wander_record(
    bearing: Any, rpm: float, fs: float, dur: float, fault: str, shaft: str, wander: float,
    period_s: float, seed: int,
) -> np.ndarray:  # fmt: skip
    """One record of the section (``wander`` 0: the constant-speed twin, same seed)."""
    rng = np.random.default_rng([seed, int(rpm), int(fs), int(dur), int(1e4 * wander),
                                 len(fault), len(shaft)])  # fmt: skip
    n = int(fs * dur)
    t = np.arange(n) / fs
    phase0 = rng.uniform(0, 2 * math.pi)
    f = rpm / 60.0 * (1.0 + wander * np.sin(2 * math.pi * t / period_s + phase0))
    theta = np.cumsum(f) / fs  # revolutions
    x = np.zeros(n)
    for k, a in enumerate(SHAFT[shaft], 1):
        x += a * np.cos(2 * math.pi * k * theta + rng.uniform(0, 2 * math.pi))
    # a rub once per revolution: a comb of shaft orders in the envelope
    revs = _hits(theta, 1.0, fs)
    x += _ring(revs, np.full(revs.size, 0.8), 0.15 * fs, fs, n)
    if fault != "none":
        order = orders_of(bearing)[fault] * (1.0 - rng.uniform(0.0, 0.01))
        hits = _hits(theta, order, fs)
        amps = np.full(hits.size, 1.2)
        if fault == "inner":  # the load zone, once per revolution
            th = np.interp(hits, t, theta)
            amps = amps * (0.6 + 0.4 * np.cos(2 * math.pi * th))
        x += _ring(hits, amps, 0.3 * fs, fs, n)
    return x + 0.3 * rng.standard_normal(n)


def _verdict(x: np.ndarray, fs: float, bearing: Any, rpm: float) -> str:
    rec = Recording(x=x, fs=fs, unit="m/s^2", source="wander")
    return analyze(rec, bearing, rpm=rpm, severity={"transmission": "none"}).diagnosis.fault


def run(seeds: list[int]) -> None:
    """Print every record's verdict, then the healthy false alarms and the faults found."""
    print(f"\n#### Wander: speed ±0.2–1 % within the record, seed(s) {', '.join(map(str, seeds))}")
    print("| bearing | rpm | T s | fs kHz | wander | period s | fault | shaft | stated | verdict "
          "| constant-speed twin |")  # fmt: skip
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    rows = []
    shafts = tuple(SHAFT)
    i = 0
    for seed in seeds:
        for label, bearing, rpms in GEOMETRIES:
            for dur, rates in DURATIONS:
                for wi, wander in enumerate(WANDERS):
                    for ci, (fault, si) in enumerate(CASES):
                        i += 1
                        rpm = rpms[(wi + ci + seed) % len(rpms)]
                        fs = rates[(wi + ci + seed) % len(rates)]
                        period = PERIODS_S[(wi + 2 * ci + seed) % len(PERIODS_S)]
                        err = STATED[(i + seed) % len(STATED)]
                        shaft = shafts[(si + wi + seed) % len(shafts)]
                        x = wander_record(bearing, rpm, fs, dur, fault, shaft, wander, period, seed)
                        v = _verdict(x, fs, bearing, rpm * (1 + err))
                        twin = "–"
                        if fault == "none" and v not in ("none", "unknown"):
                            xc = wander_record(
                                bearing, rpm, fs, dur, fault, shaft, 0.0, period, seed
                            )
                            twin = _verdict(xc, fs, bearing, rpm * (1 + err))
                        rows.append((label, dur, fault, v, twin))
                        print(f"| {label} | {rpm:.0f} | {dur:g} | {fs / 1e3:g} | "
                              f"{100 * wander:.1f} % | {period:g} | {fault} | {shaft} | "
                              f"{100 * err:+.1f} % | {v} | {twin} |", flush=True)  # fmt: skip
    print("\n| bearing | T s | fault | right | verdicts |")
    print("|---|---|---|---|---|")
    for label, _, _ in GEOMETRIES:
        for dur, _ in DURATIONS:
            for fault in ("none", "inner", "outer"):
                sel = [r for r in rows if r[0] == label and r[1] == dur and r[2] == fault]
                ok = sum(r[3] == fault for r in sel)
                vs = ", ".join(
                    f"{v} {sum(r[3] == v for r in sel)}" for v in sorted({r[3] for r in sel})
                )
                print(f"| {label} | {dur:g} | {fault} | {ok}/{len(sel)} | {vs} |")
    print("\n" + varspeed_summary("wander", rows))
