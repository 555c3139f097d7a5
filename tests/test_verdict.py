"""Verdict between families (docs/methods.md §7): a ball defect's cage-rate modulation."""

from __future__ import annotations

import numpy as np
import pytest
from synth import impulse_train

from bearingdiag.bearing.geometry import load_bearing
from bearingdiag.bearing.kinematics import characteristic_frequencies
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.io.recording import Recording

FS = 48_000.0
RPM = 1797.0


@pytest.fixture(scope="module")
def b6205():
    return load_bearing("skf-6205")


@pytest.mark.parametrize("seed", [3, 4])
def test_cage_rate_modulated_ball_impacts_are_a_ball_fault(b6205, seed):
    """A ball defect whose spin axis wanders strikes at no steady 2·BSF rate (timing jitter 30 %
    of the period: the 2·BSF line keeps exp(−(2π·0.3)²) ≈ 3 % of its power), but it still rides
    the cage through the load zone once per cage revolution, so its impacts are modulated at
    FTF (Randall 2011 §5.5). The envelope then shows the FTF series only: the verdict is the
    ball (with a confidence that leaves room for a cage fault), never "cage"."""
    f = characteristic_frequencies(b6205, RPM)
    x = impulse_train(
        f.get("bdf"), FS, 4.0, jitter=0.3, f_mod=f.get("ftf"), mod_depth=0.95, snr_db=-6.0,
        seed=seed,
    )  # fmt: skip
    res = analyze(Recording(x, FS, "m/s^2"), b6205, rpm=RPM)
    cage = res.family("cage")
    assert cage.explained_by == "ball"  # the FTF series was found, and read as the ball's
    assert res.fault == "ball", res.diagnosis
    ball = res.family("ball")
    assert ball.detected and any("cage-rate modulation" in n for n in ball.notes)
    # the verdict's band is the one the FTF series was found in (the one drawn and assessed)
    assert ball.band_method == cage.band_method
    # both a ball and a cage fault explain an FTF series: the confidence says it
    assert res.diagnosis.confidence is not None and res.diagnosis.confidence < 0.9


def test_ball_impacts_at_two_bsf_keep_a_confident_ball_verdict(b6205):
    """A steady ball defect (2·BSF series with ±FTF sidebands) is still a confident ball call."""
    f = characteristic_frequencies(b6205, RPM)
    x = impulse_train(f.get("bdf"), FS, 4.0, f_mod=f.get("ftf"), snr_db=-6.0, seed=5)
    res = analyze(Recording(x, FS, "m/s^2"), b6205, rpm=RPM)
    assert res.fault == "ball"
    assert res.diagnosis.confidence >= 0.9
    assert not any("cage-rate modulation" in n for n in res.family("ball").notes)


def test_noise_with_a_sinusoidal_cage_line_is_not_a_fault(b6205):
    """A discrete line at FTF (cage unbalance seen directly, no impacts) is no envelope series
    of an impulsive band: no fault, ball or cage."""
    f = characteristic_frequencies(b6205, RPM)
    rng = np.random.default_rng(7)
    t = np.arange(int(4.0 * FS)) / FS
    x = rng.normal(0.0, 1.0, t.size) + 0.5 * np.sin(2 * np.pi * f.get("ftf") * t)
    res = analyze(Recording(x, FS, "m/s^2"), b6205, rpm=RPM)
    assert res.fault == "none"


def _sim_600(fault: str, seed: int = 1000):
    """SKF 6205 at 600 rpm, 500 N, 5 µm, 10 dB: the healthy case alarmed "outer" from its
    varying compliance (benchmarks/null_calibration.py)."""
    from bearingdiag.sim.run import simulate

    sim = simulate(
        "skf-6205", 600.0, fault, radial_load_n=500.0, clearance_um=5.0, duration_s=1.0,
        snr_db=10.0, seed=seed,
    )  # fmt: skip
    return Recording(x=sim.x, fs=sim.fs, unit=sim.unit, source="sim")


def _analyze_600(rec, **kw):
    return analyze(rec, "skf-6205", rpm=600.0, radial_load_n=500.0, clearance_um=5.0, **kw)


def test_healthy_loaded_bearing_at_600_rpm_is_not_a_confident_fault():
    """The varying compliance of a healthy loaded bearing at 600 rpm makes an outer-race series
    at 1.3–1.6 kHz that survives the random-part test (the balls' jitter smears its high
    harmonics); it is absent from the whitened carriers above, where a defect's impacts ring.
    By default its confidence says it could be either (≤ 0.5); as a veto
    (``carrier_gate``) the record is "none"."""
    from bearingdiag.diagnose.detect import DetectionConfig

    rec = _sim_600("none")
    res = _analyze_600(rec)
    assert res.fault == "none" or res.diagnosis.confidence <= 0.5, res.diagnosis
    gated = _analyze_600(rec, detection=DetectionConfig(carrier_gate=True))
    assert gated.fault == "none", gated.diagnosis


def test_seeded_outer_defect_at_600_rpm_rings_the_carriers_above():
    """The same bearing with a 0.18 mm outer-race defect: its impacts ring every carrier above
    the band, so it is a confident outer-race call, with or without the veto."""
    from bearingdiag.diagnose.detect import DetectionConfig

    rec = _sim_600("outer")
    res = _analyze_600(rec)
    assert res.fault == "outer" and res.diagnosis.confidence >= 0.9, res.diagnosis
    gated = _analyze_600(rec, detection=DetectionConfig(carrier_gate=True))
    assert gated.fault == "outer"


def test_families_on_the_same_series_share_the_confidence():
    """The paper-train roller bearing's 2·BSF (57.70 Hz) lies 0.9 % from its BPFO (58.21 Hz),
    inside the ±2 % slip window (Randall & Antoni 2011, §2.1): a series found at 58.02 Hz is
    either family's, so the winner keeps half the confidence and says why; a series far
    from any other family's fundamental keeps its share."""
    from bearingdiag.diagnose.detect import DetectionConfig, family_specs
    from bearingdiag.diagnose.joint import JointEvidence
    from bearingdiag.diagnose.verdict import coincident_share

    specs = family_specs(bpfo_hz=58.21, bpfi_hz=81.79, bdf_hz=57.70, ftf_hz=4.16, shaft_hz=10.0)
    cfg = DetectionConfig()

    def ev(fault, found):
        return JointEvidence(
            fault=fault, expected_hz=found, found_hz=found, apparent_slip=0.0, margin_db=20.0,
            p_value=1e-20, detected=True, score_db=200.0, band_method="kurtogram",
        )  # fmt: skip

    won = coincident_share(ev("ball", 58.02), specs, 1.0, cfg)
    assert won.share == 0.5 and any("indistinguishable from outer" in n for n in won.notes)
    assert coincident_share(ev("inner", 81.9), specs, 1.0, cfg).share == 1.0
