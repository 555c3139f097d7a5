"""A healthy machine whose speed wanders is not a bearing fault (issue 14.3/14.4; methods.md §2,
"The speed's wander within the record", §2a).

Truths: a synthetic record (not in shared/) whose shaft turns at f̄·(1 + δ·sin(2πt/P + φ)) — the
wander δ, its curve and its mean are known — with shaft harmonics and a rub once per revolution
ringing a 3 kHz mode (a comb of shaft orders in the envelope, frequency-modulated by the wander
as the shaft harmonics are); the ER-10K's kinematics (BPFI 4.94769, 2·BSF 3.984 shaft orders,
physics.md §1); the spread of a line of order n under a wander δ, n·f·(1 ± δ).
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.fft as sfft

from bearingdiag.bearing.geometry import Bearing, load_bearing
from bearingdiag.bearing.kinematics import characteristic_frequencies
from bearingdiag.diagnose.config import AnalysisConfig
from bearingdiag.diagnose.joint_shaft import on_candidate_comb
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.diagnose.prepare import shaft_candidates
from bearingdiag.dsp.speed import estimate_shaft_speed
from bearingdiag.dsp.speed_wander import speed_wander
from bearingdiag.io.recording import Recording

FS, DUR = 20_000.0, 2.0  # an ADI-like 2-s record: 0.5 Hz bins
ER10K = load_bearing("er-10k")  # the ADI rig's, from the cited catalog (configs/bearings)
_ORD = characteristic_frequencies(ER10K, 60.0)
BPFI_ORDERS = float(_ORD.bpfi_hz)
BALL_ORDERS = float(_ORD.bdf_hz)


def _ring(hits: np.ndarray, amps: np.ndarray, f_hz: float, n: int) -> np.ndarray:
    x = np.zeros(n)
    idx = np.round(hits * FS).astype(int)
    keep = idx < n
    np.add.at(x, idx[keep], amps[keep])
    t = np.arange(int(FS * 0.01)) / FS
    return np.convolve(x, np.exp(-2 * np.pi * f_hz * 0.04 * t) * np.sin(2 * np.pi * f_hz * t))[:n]


def _hits(theta: np.ndarray, order: float) -> np.ndarray:
    return np.nonzero(np.diff(np.floor(order * theta)) > 0)[0] / FS


def wandering(rpm: float, wander: float, period_s: float, fault: str | None, seed: int = 0):
    """Shaft harmonics 1–8, a rub once per revolution (3 kHz), white noise, on a shaft angle
    wandering by ±``wander``; ``fault`` "inner": BPFI impacts on the same angle, load-zone
    modulated once per revolution, ringing 6.5 kHz. Returns (x, true speed in rpm at t)."""
    rng = np.random.default_rng(seed)
    n = int(FS * DUR)
    t = np.arange(n) / FS
    rpm_t = rpm * (1 + wander * np.sin(2 * np.pi * t / period_s + rng.uniform(0, 6.3)))
    theta = np.cumsum(rpm_t / 60.0) / FS
    amps = (1.0, 0.6, 0.4, 0.5, 0.3, 0.25, 0.2, 0.15)
    x = sum(a * np.cos(2 * np.pi * k * theta + rng.uniform(0, 6.3)) for k, a in enumerate(amps, 1))
    revs = _hits(theta, 1.0)
    x = x + _ring(revs, np.full(revs.size, 0.8), 3000.0, n)
    if fault == "inner":
        hits = _hits(theta, BPFI_ORDERS * 0.995)
        th = np.interp(hits, t, theta)
        x = x + _ring(hits, 1.2 * (0.6 + 0.4 * np.cos(2 * np.pi * th)), 6500.0, n)
    return x + 0.3 * rng.standard_normal(n), rpm_t


def _wander_of(x: np.ndarray, rpm: float):
    est = estimate_shaft_speed(x, FS, rpm_nominal=rpm)
    return est, speed_wander(sfft.rfft(x), x.size, FS, est.f_shaft_hz, est.harmonics_used,
                             est.prominence_db)  # fmt: skip


@pytest.mark.parametrize(("wander", "period_s"), [(0.003, 1.3), (0.005, 0.8), (0.007, 1.9)])
def test_the_wander_is_measured_from_the_shaft_harmonics_phase(wander, period_s):
    """δ within 20 % of the truth, and the curve within 0.1 % of the true speed (median): the
    comb's mean σ (a stationary tone's Cramér–Rao bound where its lines agree) says nothing
    of it."""
    x, rpm_t = wandering(1800.0, wander, period_s, None, seed=3)
    est, w = _wander_of(x, 1800.0)
    assert w is not None and w.half_range_rel == pytest.approx(wander, rel=0.2)
    c = w.curve(est.f_shaft_hz)
    t = np.arange(x.size) / FS
    assert np.median(np.abs(c.rpm_at(t) / rpm_t - 1)) < 1e-3


def test_a_constant_speed_has_no_wander():
    """The same machine at a constant speed: the two harmonics' deviations are noise, not
    common to both: δ = 0 (no candidate, no curve)."""
    x, _ = wandering(1800.0, 0.0, 1.3, None, seed=4)
    _, w = _wander_of(x, 1800.0)
    assert w is None or w.half_range_rel <= 1e-3


def test_a_wander_widens_the_refined_speeds_comb_by_its_spread():
    """A refined speed whose record wanders ±0.5 % is a candidate comb of half-width δ·f (the
    lines of order n spread over n·f·(1 ± δ)): a ball series at 3.984 orders (its gap to 4×
    0.016·k orders) is on it, an inner-race series at 4.948 orders (0.052·k against 5·k·δ) is
    not. Without the wander a refined speed has no candidate."""
    opts = AnalysisConfig()
    x, _ = wandering(1800.0, 0.005, 1.3, None, seed=5)
    est, w = _wander_of(x, 1800.0)
    assert shaft_candidates(est, 1809.0, True, opts) == ()
    (c,) = shaft_candidates(est, 1809.0, True, opts, w.half_range_rel)
    assert c.half_width_hz == pytest.approx(w.half_range_rel * c.f_hz)
    guard = 1 / DUR
    f = c.f_hz
    assert on_candidate_comb(BALL_ORDERS * f, 2000.0, 4, f, c.half_width_hz, c.orders, guard)
    assert not on_candidate_comb(BPFI_ORDERS * f, 2000.0, 4, f, c.half_width_hz, c.orders, guard)


def _verdict(x: np.ndarray, rpm: float):
    rec = Recording(x=x, fs=FS, unit="m/s^2", source="synthetic wandering ADI-like machine")
    return analyze(rec, ER10K, rpm=rpm, keep_artifacts=False)


@pytest.mark.parametrize(
    ("rpm", "wander", "err", "seed"),
    [(1800.0, 0.005, 0.005, 11), (1800.0, 0.007, -0.005, 12), (2400.0, 0.005, 0.008, 13)],
)
def test_a_healthy_machine_whose_speed_wanders_is_not_faulty(rpm, wander, err, seed):
    """The rub's envelope comb, frequency-modulated by the wander, spreads beside its shaft
    orders (the 4th by ±0.5 % = ±0.6 Hz at 1800 rpm against 0.5-Hz bins) where the ball and
    inner windows lie. Before: a series there was called at a "refined constant speed"."""
    x, _ = wandering(rpm, wander, 1.3, None, seed=seed)
    res = _verdict(x, rpm * (1 + err))
    assert res.diagnosis.fault in ("none", "unknown"), res.diagnosis


@pytest.mark.parametrize(("rpm", "err"), [(1800.0, 0.005), (2400.0, -0.008), (3000.0, 0.0)])
def test_its_inner_race_twin_is_still_found(rpm, err):
    """The same wandering machine with BPFI impacts on the wandering angle: "inner"."""
    x, _ = wandering(rpm, 0.005, 1.3, "inner", seed=21)
    res = _verdict(x, rpm * (1 + err))
    assert res.diagnosis.fault == "inner", res.diagnosis


def _near_integer_inner_race(rpm: float, dur_s: float, seed: int) -> tuple[np.ndarray, Bearing]:
    """A constant-speed machine (shaft harmonics 1–8) with an inner-race fault whose BPFI lies
    0.4 % above the 5th shaft order (Z = 8, d/D = 0.255: BPFI = Z/2·(1 + d/D) = 5.020 orders,
    physics.md §1) and whose shaft-rate load-zone modulation shows in the raw spectrum as
    lines at BPFI + j orders — one offset from every shaft harmonic."""
    b = Bearing(name="Z8", n_elements=8, element_diameter_mm=8.5425, pitch_diameter_mm=33.5)
    bpfi = 4 * (1 + 8.5425 / 33.5)
    rng = np.random.default_rng(seed)
    n = int(FS * dur_s)
    theta = rpm / 60.0 * np.arange(n) / FS
    amps = (1.0, 0.6, 0.4, 0.4, 0.35, 0.25, 0.2, 0.15)
    x = sum(a * np.cos(2 * np.pi * k * theta + rng.uniform(0, 6.3)) for k, a in enumerate(amps, 1))
    x = x + 0.3 * rng.standard_normal(n)
    ph0, dph = rng.uniform(0, 6.3, 2)
    for j in range(-4, 4):
        x = x + 0.3 * 0.6 ** abs(j + 0.5) * np.cos(2 * np.pi * (bpfi + j) * theta + ph0 + j * dph)
    hits = _hits(theta, bpfi * 0.998)
    th = np.interp(hits, np.arange(n) / FS, theta)
    return x + _ring(hits, 0.6 + 0.4 * np.cos(2 * np.pi * th), 6500.0, n), b


def test_a_faults_own_sidebands_are_no_wander_and_the_fault_is_found():
    """At a constant speed, the inner race's lines at BPFI + j orders beat with the shaft
    harmonics beside them and correlate two harmonics' phases (review24 finding 4: δ read
    0.11–0.33 % at r 0.5–0.8 where the truth is 0, and the widened mask made this inner race
    "undecidable"). A wander moves every harmonic by the same relative amount; the beats do
    not, so what the two agree on beyond their difference (``agreed_rel``) is no wander, and
    the fault is called."""
    x, b = _near_integer_inner_race(1500.0, 5.0, 1000)
    rec = Recording(x=x, fs=FS, unit="m/s^2", source="synthetic near-integer inner race")
    res = analyze(rec, b, rpm=1500.0, keep_artifacts=False)
    assert res.diagnosis.fault == "inner", res.diagnosis
    assert not [w for w in res.warnings if "speed wanders" in w]  # the speed is constant


@pytest.mark.parametrize("seed", [32, 36])
def test_the_curve_is_decided_on_the_curve_not_on_the_smeared_combs_peak(seed):
    """A ±0.7 % wander about 3000 rpm smears the comb: its peak lies at ~2991 rpm, 1.1 % from
    a stated 3024 (beyond the 1 % tolerance), while the curve's own mean (the shaft's
    revolutions over the record) is within it. The curve carries the analysis (review24
    finding 9); at the stated speed alone the smeared rub comb was called "inner"."""
    x, _ = wandering(3000.0, 0.007, 1.3, None, seed=seed)
    res = _verdict(x, 3024.0)
    assert res.diagnosis.fault in ("none", "unknown"), res.diagnosis
    assert res.operating.speed_profile.method.startswith("phase of shaft orders")
