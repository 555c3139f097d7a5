"""The pipeline's checks of its inputs: the speed check, short snapshots, too-low sample rates."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from synth import impulse_train

from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.errors import AnalysisError
from bearingdiag.io import read
from bearingdiag.io.recording import Recording

SAMPLES = Path(__file__).resolve().parents[1] / "sample_data"
RUN_TO_FAILURE = Path(__file__).resolve().parents[2] / "shared" / "data" / "run_to_failure"


def _machine(fs: float, duration_s: float, shaft_hz: float, seed: int = 2) -> np.ndarray:
    """An outer-race impulse train (6205 BPFO at ``shaft_hz``) plus five shaft harmonics, the
    unbalance/misalignment comb a real machine shows and the tacholess estimate locks onto."""
    t = np.arange(int(fs * duration_s)) / fs
    shaft = sum(0.4 / h * np.sin(2 * np.pi * h * shaft_hz * t + h) for h in range(1, 6))
    return impulse_train(3.5848 * shaft_hz, fs, duration_s, snr_db=0, seed=seed) + shaft


def test_a_confident_estimate_within_a_motors_slip_is_the_speed_with_a_warning():
    """A nameplate 1720 rpm for a shaft at 1770 (−2.8 %, an induction motor's slip): the
    comb measures the speed, the analysis runs at it and finds the outer race it makes."""
    fs = 50_000.0
    rec = Recording(x=_machine(fs, 2.0, 29.5), fs=fs, unit="m/s^2")
    res = analyze(rec, "skf-6205", rpm=1720.0)
    op = res.operating
    assert op.rpm_confidence >= 0.5, op
    assert op.rpm_estimated == pytest.approx(1770.0, rel=2e-3)
    assert op.rpm_refined and op.rpm == pytest.approx(1770.0, rel=2e-3) and op.rpm_given == 1720
    said = [w for w in res.warnings if w.startswith("speed check: given rpm 1720")]
    assert len(said) == 1 and "1770" in said[0] and "analysed at the signal's speed" in said[0]
    assert res.fault == "outer"


@pytest.mark.parametrize("seed", [1, 2])
def test_the_mains_comb_at_a_synchronous_speed_is_not_taken_for_the_shaft(seed):
    """A 2-pole motor at a given 2950 rpm (its slip 1.7 %) on a 50 Hz supply: the electrical
    lines at 50·h Hz make a comb at the synchronous 3000 rpm. Beyond the 1 % tolerance a comb
    there is not the shaft's; the analysis stays at 2950 rpm and finds the inner race."""
    fs, dur = 50_000.0, 4.0
    t = np.arange(int(fs * dur)) / fs
    f_r = 2950.0 / 60.0
    x = impulse_train(5.4152 * f_r, fs, dur, snr_db=0, seed=seed)
    rms = float(np.std(x))
    x = x + sum(0.3 * rms / h * np.sin(2 * np.pi * h * f_r * t + h) for h in range(1, 5))
    x = x + sum(
        0.5 * rms / (1 if h % 2 == 0 else 2) * np.sin(2 * np.pi * 50.0 * h * t + 0.3 * h)
        for h in range(1, 9)
    )
    res = analyze(Recording(x=x, fs=fs, unit="m/s^2"), "skf-6205", rpm=2950.0)
    assert res.operating.rpm == 2950.0 and not res.operating.rpm_refined
    assert res.fault == "inner"


def test_a_confident_estimate_beyond_a_motors_slip_is_a_warning_only():
    fs = 50_000.0
    rec = Recording(x=_machine(fs, 2.0, 30.0), fs=fs, unit="m/s^2")
    res = analyze(rec, "skf-6205", rpm=1680.0)  # the shaft turns at 1800 rpm: +7.1 %
    op = res.operating
    assert op.rpm_estimated == pytest.approx(1800.0, rel=2e-3)
    assert op.rpm == 1680.0 and not op.rpm_refined
    said = [w for w in res.warnings if w.startswith("speed check: given rpm 1680")]
    assert len(said) == 1 and "analysed at the given speed" in said[0]


def test_an_agreeing_confident_estimate_refines_the_speed_silently():
    fs = 50_000.0
    rec = Recording(x=_machine(fs, 2.0, 30.0), fs=fs, unit="m/s^2")
    res = analyze(rec, "skf-6205", rpm=1799.0)
    assert res.operating.rpm_refined and res.operating.rpm == pytest.approx(1800, rel=5e-4)
    assert not any("speed check" in w for w in res.warnings)


def test_an_unconfident_estimate_is_never_shown_as_a_speed():
    # the simulated samples carry no shaft harmonics: the comb search finds nothing real
    res = analyze(read(SAMPLES / "outer.wav"))
    op = res.operating
    assert op.rpm_source == "sidecar" and op.rpm == 1797.0
    assert op.rpm_estimated is None and op.rpm_confidence < 0.3
    assert "too weak" in op.rpm_estimate_note
    assert any("could not estimate the speed" in w for w in res.warnings)
    assert res.fault == "outer"  # the verdict does not depend on the failed check


def test_no_speed_and_no_confident_estimate_is_refused():
    fs = 50_000.0
    x = impulse_train(107.36, fs, 1.0, snr_db=0, seed=1)  # no shaft line at all
    with pytest.raises(AnalysisError, match="could not estimate the speed"):
        analyze(Recording(x=x, fs=fs, unit="m/s^2"), "skf-6205")


def _snapshot_checks(res) -> None:
    assert res.fault == "unknown" and res.diagnosis.confidence is None
    assert any(w.startswith("short record") for w in res.warnings)
    assert res.indicators.kurtosis > 0 and res.indicators.crest_factor > 1
    assert res.iso10816.zone in ("A", "B", "C", "D")
    # 0.1 s resolves 10 Hz: 17 periods of a 168 Hz BPFO, the families are still evaluated
    assert {e.fault for e in res.evidence} >= {"outer", "inner", "ball"}
    assert res.severity.to_dict()["class"] is None
    doc = res.to_dict()
    assert doc["diagnosis"]["fault"] == "unknown"


def test_a_short_snapshot_gives_indicators_and_an_unknown_verdict():
    # PRONOSTIA's snapshots: 0.1 s at 25.6 kHz (Nectoux et al. 2012), 13-ball bearing
    fs = 25_600.0
    x = _machine(fs, 0.1, 30.0, seed=3)
    bearing = {
        "name": "pronostia",
        "n_elements": 13,
        "element_diameter_mm": 3.5,
        "pitch_diameter_mm": 25.6,
        "contact_angle_deg": 0.0,
    }
    from bearingdiag.bearing.geometry import bearing_from_sidecar

    res = analyze(Recording(x=x, fs=fs, unit="g"), bearing_from_sidecar(bearing, "test"), 1800.0)
    _snapshot_checks(res)


def test_a_real_pronostia_snapshot_is_analysed_with_an_unknown_verdict():
    files = sorted(RUN_TO_FAILURE.glob("pronostia-*.wav"))
    if not files:
        pytest.skip(f"run-to-failure recordings not found at {RUN_TO_FAILURE}")
    rec = read(files[0])
    _snapshot_checks(analyze(rec))


def test_fewer_than_five_periods_gives_no_family_statistics():
    fs = 50_000.0
    x = np.random.default_rng(0).normal(size=2048)  # 41 ms: 4.4 BPFO periods at 1797 rpm
    res = analyze(Recording(x=x, fs=fs, unit="m/s^2"), "skf-6205", rpm=1797.0)
    assert res.fault == "unknown" and res.evidence == ()
    assert res.iso10816.zone is not None


def test_a_sample_rate_too_low_for_any_speed_is_refused(tmp_path):
    # 50 kHz samples whose time column is in milliseconds (0.02 ms steps) under a 'time_s'
    # header: read as seconds, fs = 50 Hz
    n = 20_000
    t_ms = np.arange(n) * 0.02
    x = np.random.default_rng(1).normal(size=n)
    p = tmp_path / "ms.csv"
    np.savetxt(p, np.c_[t_ms, x], delimiter=",", header="time_s,acc_g", comments="")
    rec = read(p)
    assert rec.fs == pytest.approx(50.0)
    with pytest.raises(AnalysisError, match="sample rate too low"):
        analyze(rec, "skf-6205")


@pytest.mark.parametrize("value", [0.0, 0.5])
def test_a_constant_signal_is_refused_not_called_healthy(value):
    """A dead channel records no vibration: 'no bearing fault' would be a verdict on nothing."""
    rec = Recording(x=np.full(50_000, value), fs=50_000.0, unit="g")
    with pytest.raises(AnalysisError, match=r"constant signal \(every sample is .* m/s²\)"):
        analyze(rec, "skf-6205", rpm=1797.0)
