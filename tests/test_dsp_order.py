"""Tacho pulses, tacholess tracking and computed order tracking (physics.md §4.7)."""

from __future__ import annotations

import numpy as np
import pytest

from bearingdiag.dsp.order import (
    angular_resample,
    order_spectrum,
    squared_envelope_order_spectrum,
)
from bearingdiag.dsp.speed import SpeedCurve, parse_rpm_spec, track_speed
from bearingdiag.dsp.tacho import pulse_times, tacho_speed_curve
from bearingdiag.errors import ParameterError

FS = 20_000.0


def _ramp_angle(spec="600:2400", dur=10.0, fs=FS):
    c = parse_rpm_spec(spec, dur)
    t = np.arange(round(dur * fs)) / fs
    return c, t, c.shaft_angle_rev(t)


def _pulses(theta, ppr=1, width=0.3, noise=0.05, seed=0):
    # a once-per-mark pulse with edges of finite slope (a real sensor's rise time spans
    # several samples; a perfect step would leave ±½ sample of quantisation in every edge)
    rng = np.random.default_rng(seed)
    ph = (theta * ppr) % 1
    y = np.clip(np.minimum(ph, width - ph) * 4 / width, 0, 1) * 5.0 * (ph < width)
    return y + noise * rng.standard_normal(theta.size)


def test_shaft_angle_is_the_integral_of_the_curve():
    c = parse_rpm_spec("600:2400", 10.0)
    # 600 → 2400 rpm linearly: mean 1500 rpm = 25 rev/s, 250 revolutions in 10 s
    assert c.shaft_angle_rev(np.array([10.0]))[0] == pytest.approx(250.0)
    assert c.shaft_angle_rev(np.array([5.0]))[0] == pytest.approx(87.5)
    st = c.stats()
    assert (st["min_rpm"], st["max_rpm"], st["mean_rpm"]) == pytest.approx((600, 2400, 1500))


@pytest.mark.parametrize("ppr", [1, 4])
def test_tacho_curve_on_a_run_up(ppr):
    c, _t, th = _ramp_angle()
    cur = tacho_speed_curve(_pulses(th, ppr), FS, ppr=ppr)
    err = np.abs(cur.rpm / c.rpm_at(cur.time_s) - 1)
    assert np.median(err) <= 0.001  # done-when: ≤ 0.1 % with a tacho
    assert cur.source == "tacho" and not cur.lost.any()


def test_tacho_edge_interpolation_beats_sample_quantisation():
    # 1 pulse/rev at 1797 rpm, 20 kHz: a plain sample index is off by up to 1/fs = 50 µs
    # (0.15 % of a 33 ms period); the interpolated crossing of a sloped edge is much closer
    t = np.arange(round(2 * FS)) / FS
    f = 1797 / 60
    tacho = np.clip(8 * np.sin(2 * np.pi * f * t), -1, 1)  # steep but not instantaneous
    p = pulse_times(tacho, FS)
    d = np.diff(p.times_s)
    assert np.max(np.abs(d * f - 1)) < 2e-4


def test_tacho_outliers_rejected_and_gaps_flagged():
    _c, _t, th = _ramp_angle("1200:1200", 5.0)
    y = _pulses(th)
    i = int(np.flatnonzero(np.diff((th % 1 < 0.05).astype(int)) == 1)[20]) + 400
    y[i : i + 6] = 5.0  # a spurious pulse mid-way between two real ones
    j = np.flatnonzero(np.diff((th % 1 < 0.05).astype(int)) == 1)[40] + 1
    y[j : j + round(0.3 * FS / 20)] = 0.0  # one real pulse missing
    cur = tacho_speed_curve(y, FS)
    assert "1 spurious rejected" in cur.method and "1 gap" in cur.method
    assert cur.lost.sum() == 1
    assert np.max(np.abs(cur.rpm / 1200 - 1)) < 5e-3  # a kept spurious pulse: -50 %


def test_tacho_flat_channel_is_an_error():
    with pytest.raises(ParameterError, match="flat"):
        pulse_times(np.ones(1000), FS)


def test_computed_order_tracking_of_a_chirp():
    # a component locked at order 3.7 of a run-up is a single line in the order spectrum
    _c, _t, th = _ramp_angle("600:2400", 4.0)
    x = np.cos(2 * np.pi * 3.7 * th) + 0.5 * np.cos(2 * np.pi * 11.0 * th)
    xa, grid = angular_resample(x, FS, th, 64)
    os_ = order_spectrum(xa, 64)
    k = np.argmax(os_.amplitude)
    assert os_.order[k] == pytest.approx(3.7, abs=os_.resolution_order)
    assert os_.amplitude[k] == pytest.approx(1.0, rel=0.05)
    assert grid[1] - grid[0] == pytest.approx(1 / 64)


def test_squared_envelope_order_spectrum_finds_the_impact_order():
    # impacts at order 3.58 exciting 4 kHz; demodulated in Hz, read in orders
    c, t, th = _ramp_angle("900:1800", 4.0)
    rng = np.random.default_rng(1)
    phase = (th * 3.58) % 1
    tau = phase / (3.58 * c.rpm_at(t) / 60)  # time since the last impact
    x = np.exp(-tau * 800) * np.sin(2 * np.pi * 4000 * tau) + 0.3 * rng.standard_normal(t.size)
    from bearingdiag.dsp.envelope import _analytic_band_from_rfft

    z, fs_z, _ = _analytic_band_from_rfft(np.fft.rfft(x), x.size, FS, (2500, 5500), True)
    ang = c.shaft_angle_rev(np.arange(z.size) / fs_z)
    os_ = squared_envelope_order_spectrum(z, fs_z, ang, max_order=12)
    m = os_.order > 1
    assert os_.order[m][np.argmax(os_.amplitude[m])] == pytest.approx(3.58, rel=0.005)


def test_track_speed_on_a_synthetic_run_up():
    # shaft harmonics 1–3 of a run-up in noise: the tracker's median error ≤ 0.5 %
    c, t, th = _ramp_angle("600:2400", 10.0, fs=5000.0)
    rng = np.random.default_rng(2)
    x = sum(a * np.cos(2 * np.pi * h * th + h) for h, a in ((1, 1.0), (2, 0.6), (3, 0.4)))
    x = x + 1.0 * rng.standard_normal(t.size)
    cur = track_speed(x, 5000.0, orders=(1, 2, 3), rpm_range=(300, 3000))
    err = np.abs(cur.rpm / c.rpm_at(cur.time_s) - 1)
    assert np.median(err) <= 0.005
    assert cur.source == "tacholess" and cur.confidence.mean() > 0.5


@pytest.mark.parametrize("a_ball_pass", [0.0, 0.1])
def test_track_speed_does_not_lock_on_a_sub_harmonic_of_one_strong_line(a_ball_pass):
    # a healthy run-up: one strong 1x (unbalance) line, at most a weak ball-pass line, noise.
    # The comb's orders 3 and BPFO/f_s at 0.304 x the speed both fall on the 1x line's main
    # lobe (0.91 and 1.09 f); the tracker used to follow 0.30 x the truth with confidence 0.4.
    # One line counts once: the speed is right, or (a lone line, which a sub-multiple explains
    # as well) below the confidence an analysis trusts
    from bearingdiag.diagnose.order_domain import MIN_TRACK_CONFIDENCE

    bp = 3.5847755367599223  # SKF 6205 BPFO order
    c, t, th = _ramp_angle("600:2400", 10.0, fs=5000.0)
    rng = np.random.default_rng(4)
    x = np.cos(2 * np.pi * th) + a_ball_pass * np.cos(2 * np.pi * bp * th)
    x = x + rng.standard_normal(t.size)
    cur = track_speed(x, 5000.0, orders=(1.0, 2.0, 3.0, bp, 2 * bp), rpm_range=(300, 3000))
    err = np.median(np.abs(cur.rpm / c.rpm_at(cur.time_s) - 1))
    assert err <= 0.01 or cur.stats(10.0)["confidence"] < MIN_TRACK_CONFIDENCE
    if a_ball_pass > 0:
        assert err <= 0.01


def test_tacholess_inner_race_run_up_follows_the_envelope_shaft_orders():
    # issue 15's done-when on the simulator's truth: an inner-race run-up 600 -> 2400 rpm at
    # 0 dB (a residual unbalance, as on a real rotor), tracked with the comb of the record's
    # shaft and ball-pass orders. The inner race turns with the shaft, so the load zone
    # modulates its impacts' envelope at the shaft rate: the envelope's shaft harmonic, not
    # the weak 1x of the record at low speed, carries the shaft's phase. Median error over
    # the record's time <= 0.5 % (it was 0.84 % when the refinement read the record's 1x
    # through a circular band whose ends kept the ridge for 20 revolutions)
    from bearingdiag.sim.run import simulate

    r = simulate("skf-6205", 1797.0, "inner", duration_s=10.0, seed=7, rpm_profile="600:2400",
                 snr_db=0.0, unbalance_kg_m=1e-3)  # fmt: skip
    p = r.truth["rpm_profile"]
    truth = SpeedCurve(np.asarray(p["time_s"]), np.asarray(p["rpm"]), "profile", 1.0, False)
    bp = r.truth["expected_orders"]["bpfo"]
    cur = track_speed(r.x, r.fs, orders=(1.0, 2.0, 3.0, bp, 2 * bp), rpm_range=(300, 3000))
    tt = np.linspace(0.0, 10.0, 2001)
    err = np.abs(cur.rpm_at(tt) / truth.rpm_at(tt) - 1)
    assert np.median(err) <= 0.005
    # read on a shaft harmonic (never on a ball-pass order, whose phase slips with the cage)
    assert "the envelope's order" in cur.method
    assert cur.method.split("order ")[-1] in ("1", "2", "3")


def test_tacholess_ridge_is_not_fooled_by_ball_pass_lines_at_three_halves():
    # the comb's ball-pass orders (BPFO/f_s and 2x) at 3/2 of the speed land on lines at
    # 1.5 and 3 x BPFO/f_s (BPFI/BPFO = 1.511 on the SKF 6205: an inner fault's lines), here
    # six times the shaft lines' amplitude: the full comb prefers 1.5 x the speed. The shaft
    # orders 1-3 alone (slip-free) share only one line between f and 1.5 f and decide: the
    # curve follows the truth (a 2400 -> 900 rpm coast-down) and no frame sits at 1.5 x
    bp = 3.5847755367599223  # SKF 6205 BPFO order
    c, t, th = _ramp_angle("2400:900", 10.0, fs=5000.0)
    lines = ((1.0, 0.5), (2.0, 0.5), (3.0, 0.5), (1.5 * bp, 3.0), (3.0 * bp, 3.0))
    x = sum(a * np.cos(2 * np.pi * o * th) for o, a in lines)
    x = x + np.random.default_rng(3).standard_normal(t.size)
    cur = track_speed(x, 5000.0, orders=(1.0, 2.0, 3.0, bp, 2 * bp), rpm_range=(300, 3000))
    ratio = cur.rpm / c.rpm_at(cur.time_s)
    assert np.median(np.abs(ratio - 1)) <= 0.005
    assert not np.any((np.abs(ratio - 1.5) < 0.05) & ~cur.lost)
    # the refinement keeps the ridge's notes: the frames moved are said (they were dropped)
    assert "moved to 2/3 of the ridge" in cur.method and "phase-refined" in cur.method


def test_track_speed_loses_noise():
    x = np.random.default_rng(5).standard_normal(50_000)
    cur = track_speed(x, 5000.0, orders=(1, 2, 3), rpm_range=(300, 3000))
    assert cur.lost.mean() > 0.5 or cur.confidence.mean() < 0.3


@pytest.mark.parametrize("spec", ["600:2400", "2400:600", "1500:1500"])
def test_frame_speed_check_sees_a_run_up_and_not_a_constant_speed(spec):
    # shaft harmonics 1-3 in noise: a run-up (600 -> 2400 rpm, the truth's curve) moves the
    # frames' comb; a constant speed with the same lines does not
    from bearingdiag.dsp.speed_frames import frame_speed_check

    c, t, th = _ramp_angle(spec, 10.0, fs=5000.0)
    rng = np.random.default_rng(7)
    x = sum(a * np.cos(2 * np.pi * h * th + h) for h, a in ((1, 1.0), (2, 0.6), (3, 0.4)))
    x = x + 1.0 * rng.standard_normal(t.size)
    chk = frame_speed_check([(x, 5000.0, 2250.0)], (1.0, 2.0, 3.0), (500.0, 4500.0))
    truth = c.stats(10.0)
    if truth["max_rpm"] > 1.5 * truth["min_rpm"]:
        assert chk.varies
        # the ridge spans the truth's range at the first and last frames' centres, within a
        # frame's resolution: at 600 rpm a 0.5 s frame's bin (2 Hz) is 6 % of the 3rd order
        # and the speed moves ±7 % within the frame
        ends = sorted(c.rpm_at(np.array([chk.frame_s / 2, 10.0 - chk.frame_s / 2])))
        assert chk.min_rpm == pytest.approx(ends[0], rel=0.13)
        assert chk.max_rpm == pytest.approx(ends[1], rel=0.13)
    else:
        assert not chk.varies
        assert chk.gain_db < 1.0
        # at one speed the best constant speed's comb is found wherever the ridge's is
        assert chk.found_share > 0.9 and chk.unexplained_share == 0.0


def test_frame_speed_check_on_noise_says_constant():
    from bearingdiag.dsp.speed_frames import frame_speed_check

    for seed in range(3):
        x = np.random.default_rng(seed).standard_normal(50_000)
        chk = frame_speed_check([(x, 5000.0, 2250.0)], (1.0, 2.0, 3.0), (500.0, 4500.0))
        assert not chk.varies
        # no comb is followed: a noise frame's comb is "found" (3 dB) only now and then
        assert chk.found_share <= 0.5


def test_speed_curve_validation():
    with pytest.raises(ParameterError, match="increasing"):
        SpeedCurve(np.array([0.0, 0.0]), np.array([1.0, 2.0]), "profile", 1.0, False)
    with pytest.raises(ParameterError, match="finite"):
        SpeedCurve(np.array([0.0, np.nan]), np.array([1.0, 2.0]), "profile", 1.0, False)


def _drifting_impulses(drift, seed, snr_amp=1.0, fs=2000.0, dur=3.0, f0=30.0, order=3.58):
    """A squared envelope: impulses at a fixed shaft order of a linearly drifting speed."""
    t = np.arange(round(fs * dur)) / fs
    theta = f0 * (t + drift * (t * t / (2 * dur) - t / 2))  # mean f0 over the record
    # one smooth burst per period of the order (harmonics 1-4 only: no aliasing at fs)
    e = ((1 + np.cos(2 * np.pi * order * theta)) / 2) ** 4
    return snr_amp * e + np.random.default_rng(seed).exponential(1.0, t.size), fs, f0, order


@pytest.mark.parametrize("drift", [0.02, -0.03, 0.015])
def test_estimate_drift_finds_a_linear_ramp(drift):
    from bearingdiag.diagnose.speed_vibration import DRIFT_GAIN_DB
    from bearingdiag.dsp.speed_drift import estimate_drift

    # lines ~35 dB over the squared-envelope noise, as the simulated 0 dB faults give
    e, fs, f0, o = _drifting_impulses(drift, seed=1, snr_amp=4.0)
    est = estimate_drift(e, fs, f0, (o, 2 * o, 5.4, 4.7))
    # the synthetic truth: one bin of the 2nd harmonic over the record is 1/(2·o·f0·T)
    assert est.drift == pytest.approx(drift, abs=1 / (2 * o * f0 * 3.0))
    assert est.significant and est.gain_db > DRIFT_GAIN_DB
    assert est.smear_bins == pytest.approx(est.spread * est.line_order * f0 * 3.0)
    # a straight ramp has (nearly) no bend: its spread is the ramp's
    assert est.spread == pytest.approx(abs(drift), abs=1 / (2 * o * f0 * 3.0))


def test_estimate_drift_finds_a_bent_drift():
    from bearingdiag.dsp.speed_drift import estimate_drift

    # a speed that rises and falls back within the record (a sine's half period: +2 % at
    # mid-record, the mean kept): no straight ramp sharpens it, the bend does
    fs, dur, f0, order = 2000.0, 3.0, 30.0, 3.58
    t = np.arange(round(fs * dur)) / fs
    amp = 0.02
    mean_rel = 2 / np.pi
    # f(t) = f0·(1 + amp·(sin(πt/T) − 2/π)): angle its integral
    theta = f0 * (t + amp * (dur / np.pi * (1 - np.cos(np.pi * t / dur)) - mean_rel * t))
    e = ((1 + np.cos(2 * np.pi * order * theta)) / 2) ** 4
    e = 4.0 * e + np.random.default_rng(3).exponential(1.0, t.size)
    est = estimate_drift(e, fs, f0, (order, 2 * order, 5.4, 4.7))
    straight = estimate_drift(e, fs, f0, (order, 2 * order, 5.4, 4.7), curved=False)
    assert est.significant
    # the truth's spread is amp; a hump is a negative bend with no ramp
    assert est.curvature < 0 and abs(est.drift) < amp / 4
    assert est.spread == pytest.approx(amp, rel=0.25)
    assert est.gain_db > straight.gain_db + 1.0


def test_estimate_drift_constant_speed_and_noise():
    from bearingdiag.dsp.speed_drift import estimate_drift

    e, fs, f0, o = _drifting_impulses(0.0, seed=2, snr_amp=4.0)
    est = estimate_drift(e, fs, f0, (o, 2 * o, 5.4, 4.7))
    assert est.smear_bins < 2.0  # the order-domain rule's limit: stays in the time domain
    # exponential noise alone (a squared envelope without lines): nothing significant, at
    # the family-wise p_fa = 1e-3 of the search, over a few independent records
    hits = 0
    for seed in range(5):
        z = np.random.default_rng(10 + seed).exponential(1.0, e.size)
        hits += estimate_drift(z, fs, f0, (o, 2 * o, 5.4, 4.7)).significant
    assert hits == 0
