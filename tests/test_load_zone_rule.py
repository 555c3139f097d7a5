"""A healthy loaded bearing's varying compliance at any carrier (docs/methods.md §4, item 5;
``band_rules.load_zone_rule``): a BPFO series absent from the whitened carriers above its band
whose first lines k·BPFO (k = 1–3) are in the record's spectrum is not a fault; a spall under
the same load zone rings the modes above and stays "outer"."""

from __future__ import annotations

import pytest

from bearingdiag.diagnose.detect import DetectionConfig
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.io.recording import Recording

#: FAG 807811 (a roller bearing, 17 rollers) at 1800 rpm, 3000 N, 40 µm clearance, +10 dB:
#: the 5-DOF simulator's load zone gives a BPFO series in a band above the demodulation floor
_CASE = {"rpm": 1800.0, "radial_load_n": 3000.0, "clearance_um": 40.0}


def _rec(fault: str) -> Recording:
    from bearingdiag.sim.run import simulate

    sim = simulate("fag-807811", fault=fault, duration_s=1.0, snr_db=10.0, seed=1, **_CASE)
    return Recording(x=sim.x, fs=sim.fs, unit=sim.unit, source=f"sim {fault}")


def _analyze(rec: Recording, on: bool):
    return analyze(rec, "fag-807811", detection=DetectionConfig(load_zone_rule=on), **_CASE)


@pytest.fixture(scope="module")
def healthy():
    return _rec("none")


def test_healthy_loaded_roller_bearing_with_clearance_is_none(healthy):
    """Simulator truth: no defect. Its load-zone comb lives at low carriers only and its first
    lines are in the spectrum: "none", and the outer family's note names the varying
    compliance and the lines. Without the rule the same record is an outer-race call."""
    res = _analyze(healthy, True)
    assert res.fault == "none", res.diagnosis
    notes = [n for n in res.family("outer").notes if "varying compliance at any carrier" in n]
    assert notes and "first lines" in notes[0], res.family("outer").notes
    assert _analyze(healthy, False).fault == "outer"  # the rule is what makes it "none"


def test_outer_spall_under_the_same_load_zone_stays_outer():
    """Simulator truth: an outer-race spall on the same bearing, load and clearance. Its impacts
    ring the structure's modes above the band, so condition (a) fails and it is kept."""
    res = _analyze(_rec("outer"), True)
    assert res.fault == "outer", res.diagnosis
    assert not any("varying compliance at any carrier" in n for n in res.family("outer").notes)


def test_the_600_rpm_ball_bearing_alarm_is_none_with_the_rule():
    """Simulator truth: a healthy SKF 6205 at 600 rpm, 3000 N, 5 µm, 0 dB (the strict xfail of
    ``test_detect_loadzone.py`` by default): its varying compliance's BPFO series in a band above
    the floor (1.2 kHz) is absent above and its first lines are in the spectrum: "none"."""
    from bearingdiag.sim.run import simulate

    kw = {"radial_load_n": 3000.0, "clearance_um": 5.0}
    sim = simulate("skf-6205", 600.0, "none", duration_s=1.0, snr_db=0.0, seed=16, **kw)
    rec = Recording(x=sim.x, fs=sim.fs, unit=sim.unit, source="sim")
    on = DetectionConfig(load_zone_rule=True)
    res = analyze(rec, "skf-6205", rpm=600.0, detection=on, keep_artifacts=False, **kw)
    assert res.fault == "none", res.diagnosis


# ---------------------------------------------------------------- could the carriers above show it
def _mode_train(noise_rms: float, seed: int = 3, duration_s: float = 2.0):
    """An outer-race impact train (100 Hz, 1 % cumulative jitter) whose every impact is a force
    step ringing one structural mode (3 kHz, ζ = 0.05; the acceleration response of
    ``benchmarks/_phenom.py``'s model), plus white noise, at 20 kHz."""
    import numpy as np
    from scipy.signal import fftconvolve

    rng = np.random.default_rng(seed)
    fs = 20_000.0
    n = int(duration_s * fs)
    t_imp = np.cumsum(0.01 * (1 + 0.01 * rng.standard_normal(int(duration_s * 100) + 50)))
    x = np.zeros(n)
    idx = (t_imp * fs).astype(int)
    x[idx[idx < n]] = 1.0
    wn, zeta = 2 * np.pi * 3000.0, 0.05
    th = np.arange(int(0.01 * fs)) / fs
    h = np.exp(-zeta * wn * th) * (
        np.sqrt(1 - zeta**2) * np.cos(wn * np.sqrt(1 - zeta**2) * th)
        - zeta * np.sin(wn * np.sqrt(1 - zeta**2) * th)
    )
    sig = fftconvolve(x, h)[:n]
    sig /= np.std(sig)
    return sig + noise_rms * rng.standard_normal(n), fs


def _upper_prediction(x, fs):
    """The expected p above the band (``band_rules.expected_upper_p``) and the joint test's
    p there, for the outer family at 100 Hz in the band 2.5–3.5 kHz."""
    import numpy as np
    import scipy.fft as sfft

    from bearingdiag.diagnose import band_rules, carrier, detect
    from bearingdiag.diagnose.bands import Band
    from bearingdiag.dsp.envelope import ses_from_rfft

    spec = sfft.rfft(x - x.mean())
    n = x.size
    ses = ses_from_rfft(spec, n, fs, (2500.0, 3500.0), alpha_max_hz=600.0)
    band = Band("kurtogram", 3000.0, 1000.0, None, 0.0, 1.0, ses.alpha_hz, ses.amplitude,
                ses.dc, ses.resolution_hz)  # fmt: skip
    (lo, hi), up = carrier.upper_band_ses(band, (spec, n, fs, 600.0))
    cfg = detect.DetectionConfig()
    specs = detect.family_specs(bpfo_hz=100.0, bpfi_hz=162.0, bdf_hz=131.0, ftf_hz=11.0,
                                shaft_hz=27.0, test_cage=False)  # fmt: skip
    outer = next(s for s in specs if s.fault == "outer")
    view = detect.SESView(up.alpha_hz, up.amplitude, up.resolution_hz)
    jt = carrier.joint_in_view(view, outer, specs, shaft_hz=27.0, shaft_unc_hz=0.1, cfg=cfg)
    p_exp = band_rules.expected_upper_p(
        (spec, n, fs), band, (lo, hi), 100.0, (ses.amplitude, ses.resolution_hz, ses.dc),
        (up.amplitude, up.resolution_hz, up.dc), n_harmonics=4, n_eff=jt.n_eff,
    )  # fmt: skip
    assert np.isfinite(p_exp)
    return p_exp, jt.p_value


@pytest.mark.parametrize("noise_rms", [0.05, 1.0, 2.0])
def test_at_high_sn_a_step_response_train_is_predicted_and_found_above(noise_rms):
    """Physics truth (a single mode's response to a force step reaches the carriers above its
    band): at a high S/N the prediction says the carriers above would show the series, and the
    joint test there does find it (p_expected < confirm_p ⇒ p_upper < confirm_p, here)."""
    p_exp, p_up = _upper_prediction(*_mode_train(noise_rms))
    assert p_exp < 1e-3
    assert p_up < 0.01


@pytest.mark.xfail(
    strict=True,
    reason="documented limit (review of session 18, finding 1; methods.md §7): "
    "expected_upper_p extrapolates f^-2 from the band's top quarter, which sits on the mode's "
    "flank, and takes p at the expected statistic; between high S/N and the band's threshold "
    "it predicts 'seen' (p << confirm_p) where the test above finds nothing",
)
@pytest.mark.parametrize("noise_rms", [3.0, 5.0, 7.0])
def test_in_between_a_predicted_series_is_found_above(noise_rms):
    """Physics truth, as above: where the prediction says "would be seen", the carriers above
    show the series (p_expected < confirm_p ⇒ p_upper < confirm_p). It does not hold at white
    noise 3–7× the signal's rms (p_expected 1e-287 to 1e-6, p_upper 0.1 to 1)."""
    p_exp, p_up = _upper_prediction(*_mode_train(noise_rms))
    assert not p_exp < 0.01 or p_up < 0.01, (p_exp, p_up)


def test_first_lines_false_rate_is_family_wise_over_the_three_harmonics():
    """Null truth (white noise holds no discrete line): the first-lines test of the load-zone
    rule's condition (b) and of the exception below the floor (k·f₀, k = 1, 2, 3 together)
    finds a "line" in at most ~2 % of records, the rate documented for one test at nominal 1 %
    (``comb_lines_present``: 1–2 % measured, its median floor being noisy). At 1 % per
    harmonic the three together gave 4.2 % on these records."""
    from types import SimpleNamespace

    import numpy as np
    import scipy.fft as sfft

    from bearingdiag.diagnose.band_rules import _no_first_harmonics

    rng = np.random.default_rng(0)
    fs, n, n_rec = 20_000.0, 40_000, 1000
    found = 0
    for _ in range(n_rec):
        spec = sfft.rfft(rng.standard_normal(n))
        part = SimpleNamespace(record_spectrum=lambda s=spec: (s, n, fs, None))
        ev = SimpleNamespace(fault="outer", detected=True, found_hz=rng.uniform(60.0, 140.0))
        found += not _no_first_harmonics([ev], SimpleNamespace(random_part=part))
    assert found / n_rec <= 0.03, found


def test_a_spall_whose_carriers_above_are_noise_is_not_judged_by_its_absence_there():
    """The same impacts under 200× more noise: the band still shows the series, the carriers
    above are noise (its test there finds nothing), and the prediction says so: they could not
    have shown it, so its absence there says nothing about a varying compliance (the rule
    keeps the series)."""
    import scipy.fft as sfft

    from bearingdiag.diagnose import carrier, detect
    from bearingdiag.dsp.envelope import ses_from_rfft

    x, fs = _mode_train(10.0)
    ses = ses_from_rfft(sfft.rfft(x - x.mean()), x.size, fs, (2500.0, 3500.0), alpha_max_hz=600.0)
    specs = detect.family_specs(bpfo_hz=100.0, bpfi_hz=162.0, bdf_hz=131.0, ftf_hz=11.0,
                                shaft_hz=27.0, test_cage=False)  # fmt: skip
    outer = next(s for s in specs if s.fault == "outer")
    view = detect.SESView(ses.alpha_hz, ses.amplitude, ses.resolution_hz)
    jt = carrier.joint_in_view(view, outer, specs, shaft_hz=27.0, shaft_unc_hz=0.1,
                               cfg=detect.DetectionConfig())  # fmt: skip
    assert jt.p_value < 0.01  # the band shows the series
    p_exp, p_up = _upper_prediction(x, fs)
    assert p_up >= 0.01
    assert p_exp >= 0.01


def test_by_default_a_load_zone_comb_is_never_a_confident_fault(healthy):
    """Simulator truth: no defect. With the rule off (the default) the load-zone comb that
    satisfies both conditions keeps its verdict but only the share 1/2 of its confidence (a
    varying compliance explains the same evidence): never a call at more than 0.5, and the
    note names the varying compliance and the first lines."""
    res = analyze(healthy, "fag-807811", **_CASE)
    assert res.fault == "none" or res.diagnosis.confidence <= 0.5, res.diagnosis
    notes = res.family("outer").notes
    assert any("varying compliance" in n and "first lines" in n for n in notes), notes
