"""The shaft comb under a stated speed that is a little wrong (issue 14: a nameplate or drive
set-point 1–2 % off must not make a healthy machine "faulty").

Truths: a synthetic sum of shaft lines with a known true speed (the refined speed must land
within the record's own uncertainty of it), the Rife–Boorstyn bound of a line's frequency in
noise (Monte Carlo), and a healthy machine with strong shaft harmonics and a loaded bearing's
3.05× line analysed at a stated speed 1–2 % off (no bearing call).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.ndimage import median_filter

from bearingdiag.bearing.geometry import load_bearing
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.dsp.speed_comb import (
    _hann_spectrum,
    _parabolic,
    estimate_shaft_speed,
    line_sigma_bins,
)
from bearingdiag.io.recording import Recording

FS = 20_000.0
DUR = 2.0  # an ADI-like 2-s record: 0.5 Hz bins
F_TRUE = 40.0
#: the SpectraQuest MFS bearing (MB ER-10K) of the ADI records: BPFO 3.05×, BPFI 4.95×
ER10K = load_bearing("er-10k")  # the ADI rig's, from the cited catalog (configs/bearings)


def healthy_machine(seed: int = 0, wander: float = 1e-3) -> np.ndarray:
    """Shaft harmonics 1–6 (imbalance/misalignment; the 3rd weak) whose speed drifts by
    ``wander`` (relative) over the record, a loaded bearing's varying-compliance line at 3.05×
    and another line at 5.045× (neither a shaft harmonic), in white noise: no bearing fault.
    The two other lines pull the grid's comb centre off the shaft's (as on ADI's 2-s
    records), so windows centred on its multiples hold them at the 3rd and 5th harmonic."""
    rng = np.random.default_rng(seed)
    t = np.arange(int(FS * DUR)) / FS
    # instantaneous speed F·(1 + wander·(t/T − 1/2)): its mean is F_TRUE
    phase = 2 * np.pi * F_TRUE * (t + wander * (t**2 / (2 * DUR) - t / 2))
    amps = (1.0, 0.25, 0.03, 0.1, 0.05, 0.03)
    x = sum(a * np.sin((h + 1) * phase + h) for h, a in enumerate(amps))
    for i, order in enumerate((3.05, 5.045)):
        x = x + 0.25 * np.sin(2 * np.pi * order * F_TRUE * t + 6 + i)
    return x + 0.2 * rng.standard_normal(t.size)


@pytest.mark.parametrize("err", [0.01, -0.01, 0.02, -0.02])
def test_the_comb_finds_the_true_speed_under_a_stated_speed_off_by_err(err):
    """The windows follow the running estimate, not the grid's comb centre (which lines at
    3.05× and 5.045× pull off the shaft's), and a line joins within its own uncertainty and
    the record's wander: the comb is confident (≥ the 0.5 that refines a stated speed) and
    the estimate lies within 3σ of the truth, σ a small fraction of a bin."""
    x = healthy_machine()
    e = estimate_shaft_speed(x, FS, rpm_nominal=60 * F_TRUE * (1 + err))
    assert e.confidence >= 0.5, e
    assert e.harmonics_used[:2] == (1, 2) and len(e.harmonics_used) >= 4, e
    assert e.uncertainty_hz < 0.05 * e.resolution_hz
    assert abs(e.f_shaft_hz - F_TRUE) <= 3 * e.uncertainty_hz + 1e-4, e


def test_line_sigma_is_the_rife_boorstyn_bound_of_a_hann_peak():
    """Monte Carlo: a tone in white noise, its Hann peak interpolated; the spread of the
    estimated frequency is line_sigma_bins(P) of its median prominence within ±25 %."""
    rng = np.random.default_rng(1)
    n = 4096
    t = np.arange(n)
    w = 0.5 - 0.5 * np.cos(2 * np.pi * t / n)
    for p_db in (15.0, 25.0, 35.0):
        # tone amplitude for a Hann peak p_db over the median of the noise bins
        amp = math.sqrt(10 ** (p_db / 10) * math.log(2) * n * 0.375) * 2 / (n * 0.5)
        err, prom = [], []
        for _ in range(300):
            d = rng.uniform(-0.5, 0.5)
            x = amp * np.cos(2 * np.pi * (200 + d) * t / n + rng.uniform(0, 2 * np.pi))
            x = x + rng.standard_normal(n)
            level = 20 * np.log10(np.abs(np.fft.rfft(x * w)))
            p = level - median_filter(level, 31, mode="nearest")
            k = 198 + int(np.argmax(level[198:203]))
            err.append(k + _parabolic(level, k) - (200 + d))
            prom.append(p[k])
        ratio = float(np.std(err)) / line_sigma_bins(float(np.median(prom)))
        assert 0.75 < ratio < 1.25, (p_db, ratio)


def test_hann_spectrum_levels_match_the_direct_fft():
    """The comb reads the same Hann spectrum with or without the caller's rfft."""
    x = healthy_machine(seed=3)
    direct = _hann_spectrum(x, x.size, 400, None)
    via = _hann_spectrum(x, x.size, 400, np.fft.rfft(x))
    assert np.allclose(direct, via, rtol=1e-9, atol=1e-9 * np.abs(direct).max())


@pytest.mark.parametrize("err", [0.01, -0.01, 0.02, -0.02])
def test_a_healthy_machine_with_shaft_harmonics_at_a_stated_speed_off_is_not_faulty(err):
    """Stated 1–2 % off: the record's comb fixes the speed to a small fraction of a bin of the
    truth (the analysis runs at it), and the shaft harmonics are not a bearing fault."""
    rec = Recording(x=healthy_machine(seed=2), fs=FS, unit="m/s^2")
    res = analyze(rec, ER10K, rpm=60 * F_TRUE * (1 + err))
    op = res.operating
    assert op.rpm_refined, res.warnings
    assert op.rpm / 60 == pytest.approx(F_TRUE, abs=0.05 * FS / rec.x.size)
    assert res.fault == "none", res.diagnosis


@pytest.mark.parametrize("err", [0.015, 0.02, -0.02])
def test_a_lone_comb_at_a_synchronous_speed_leaves_the_given_speed(err):
    """Lines at 50·h Hz only: a drive set to 3000 rpm, or the supply's lines beside a 2-pole
    motor turning at its slip below it. The comb cannot tell them apart, so a given speed
    1–2 % away is kept and the warning says why (review22 finding 3)."""
    rng = np.random.default_rng(5)
    t = np.arange(int(FS * DUR)) / FS
    x = sum(
        a * np.sin(2 * np.pi * (h + 1) * 50.0 * t + h) for h, a in enumerate((1, 0.4, 0.2, 0.1))
    )
    x = x + 0.05 * rng.standard_normal(t.size)
    res = analyze(Recording(x=x, fs=FS, unit="m/s^2"), ER10K, rpm=3000.0 * (1 + err))
    assert not res.operating.rpm_refined, res.warnings
    assert res.operating.rpm == pytest.approx(3000.0 * (1 + err))
    said = [w for w in res.warnings if w.startswith("speed check")]
    assert len(said) == 1 and "may be the supply's lines" in said[0], said


def test_an_induction_motor_below_its_synchronous_speed_keeps_its_inner_call():
    """Simulated inner-race fault (SKF 6205) on a 2-pole 60 Hz motor at 3540 rpm (1.7 % slip),
    stated right, with the supply's lines at 60·h Hz and no shaft comb: refining to the
    supply's 3600 rpm moved every fault frequency by 1.7 % and lost the call (review22
    finding 3, the simulator's truth: inner)."""
    from bearingdiag.sim.run import simulate

    r = simulate("skf-6205", 3540.0, "inner", duration_s=4.0, fs=50_000.0, seed=3, snr_db=0)
    rng = np.random.default_rng(7)
    t = np.arange(r.x.size) / r.fs
    s = float(np.std(r.x))
    x = r.x + sum(
        s * a * np.cos(2 * np.pi * 60.0 * k * t + rng.uniform(0, 2 * np.pi))
        for k, a in enumerate((0.5, 0.8, 0.3, 0.3, 0.2, 0.2), start=1)
    )
    res = analyze(Recording(x=x, fs=r.fs, unit="m/s^2"), "skf-6205", rpm=3540.0)
    assert res.operating.rpm == pytest.approx(3540.0), res.warnings
    assert res.fault == "inner", res.diagnosis


def _half(rpm: float, sigma_rel: float):
    from bearingdiag.dsp.speed_comb import SpeedEstimate

    f = rpm / 60
    return SpeedEstimate(f, rpm, 0.8, "harmonic-comb", (1, 2, 3), (30.0,) * 3, (f * 0.9, f * 1.1),
                         1.0, uncertainty_hz=sigma_rel * f)  # fmt: skip


def test_halves_differ_only_beyond_their_own_noise():
    """The halves of ADI 1800 rpm "ma" are 0.26 % apart with σ 0.07 % each (2.6 σ of their
    difference): no evidence of a varying speed. The same gap between halves known to 0.01 %
    is (26 σ)."""
    from bearingdiag.diagnose.speed_vibration import _halves_differ

    assert not _halves_differ((_half(1800.0, 7e-4), _half(1804.7, 7e-4)), 0.002)
    assert _halves_differ((_half(1800.0, 1e-4), _half(1804.7, 1e-4)), 0.002)
    assert not _halves_differ((_half(1800.0, 1e-4), _half(1802.0, 1e-4)), 0.002)  # < 0.2 %


@pytest.mark.realdata
@pytest.mark.parametrize("err", [0.01, -0.01])
def test_a_healthy_adi_record_stated_one_percent_off_is_not_a_ball_fault(real_data_dir, err):
    """ADI 2400 rpm good bearing (file-name speed; shaft lines at 40.0·h Hz), stated 1 % off:
    on cf608d4 "ball 1.00" from the true 4th shaft harmonic at 160.0 Hz (2·BSF = 3.98
    orders), the comb at 40.0 Hz not confident. The record's comb now fixes the speed to a
    fraction of its 0.5 Hz bins and the line is the shaft's (review22 finding 7: a truth that
    fails on the old code)."""
    from bearingdiag.bearing.geometry import bearing_from_sidecar
    from bearingdiag.io import read

    rid = "adi_2400_gob_gs_balo_wa_11lb_y"
    rec = read(real_data_dir / f"{rid}.wav")
    res = analyze(rec, bearing_from_sidecar(rec.meta["bearing"], rid), rpm=2400.0 * (1 + err))
    assert res.operating.rpm_refined, res.warnings
    assert res.operating.rpm == pytest.approx(2400.0, rel=1e-3)
    assert res.fault == "none", res.diagnosis
