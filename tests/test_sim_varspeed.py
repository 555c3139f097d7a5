"""The simulator at a varying speed: angles integrate the instantaneous speed (simulator truth)."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from bearingdiag.dsp.order import angular_resample, order_spectrum
from bearingdiag.dsp.speed import SpeedCurve, parse_rpm_spec
from bearingdiag.errors import ParameterError
from bearingdiag.sim._write import write_simulation
from bearingdiag.sim.run import simulate


def _squared_envelope(x, fs, band=(8000.0, 20000.0)):
    from scipy.signal import butter, hilbert, sosfiltfilt

    sos = butter(4, band, btype="bandpass", fs=fs, output="sos")
    return np.abs(hilbert(sosfiltfilt(sos, x))) ** 2


def test_flat_profile_equals_constant_speed():
    # the speed table with one speed must reproduce the constant-speed model (θ = ω t up to
    # the rounding of a cumulative sum)
    a = simulate("skf-6205", 1797.0, "outer", duration_s=0.2, seed=4, noise_rms=0)
    flat = SpeedCurve(np.array([0.0, 0.2]), np.array([1797.0, 1797.0]), "profile", 1.0, False)
    b = simulate("skf-6205", 1797.0, "outer", duration_s=0.2, seed=4, noise_rms=0, rpm_profile=flat)
    assert np.max(np.abs(a.x - b.x)) <= 1e-6 * np.max(np.abs(a.x))


@pytest.mark.parametrize(("fault", "key"), [("outer", "bpfo"), ("inner", "bpfi")])
def test_ramp_impacts_follow_the_speed(fault, key):
    # 900 → 1800 rpm in 2 s: the squared envelope resampled to the truth's shaft angle has its
    # strongest line in the fault-order window at the kinematic order (physics.md §1), while a
    # constant-rpm reading of the same record would smear it over ±33 %
    r = simulate("skf-6205", 1797.0, fault, duration_s=2.0, seed=2, rpm_profile="900:1800")
    tr = r.truth
    assert tr["rpm_profile"]["min_rpm"] == pytest.approx(900.0)
    assert tr["rpm_profile"]["max_rpm"] == pytest.approx(1800.0)
    curve = SpeedCurve(
        np.asarray(tr["rpm_profile"]["time_s"]), np.asarray(tr["rpm_profile"]["rpm"]),
        "profile", 1.0, False,
    )  # fmt: skip
    e = _squared_envelope(r.x, r.fs)
    ang = curve.shaft_angle_rev(np.arange(r.x.size) / r.fs)
    xa, _ = angular_resample(e, r.fs, ang, 64)
    os_ = order_spectrum(xa, 64)
    o = tr["expected_orders"][key]
    win = (os_.order > 0.85 * o) & (os_.order < 1.15 * o)
    found = os_.order[win][np.argmax(os_.amplitude[win])]
    assert found == pytest.approx(o, rel=0.01)  # slip is ~1 %: within the slip window


def test_truth_sidecar_stores_the_curve(tmp_path):
    r = simulate(
        "skf-6205", 1797.0, "none", duration_s=0.5, seed=1, rpm_profile="sine:1500:300:0.5"
    )
    _, side = write_simulation(r, tmp_path / "s.wav", "skf-6205")
    doc = yaml.safe_load(side.read_text())
    assert "rpm" not in doc  # one rpm would misdescribe the record
    prof = doc["rpm_profile"]
    t = np.asarray(prof["time_s"])
    rpm = np.asarray(prof["rpm"])
    assert t[0] == 0.0 and t[-1] == pytest.approx(0.5)
    np.testing.assert_allclose(rpm, 1500 + 300 * np.sin(2 * np.pi * t / 0.5), rtol=1e-5)


def test_profile_spec_errors():
    with pytest.raises(ParameterError, match="START:END"):
        parse_rpm_spec("fast", 1.0)
    with pytest.raises(ParameterError, match="START:END"):
        parse_rpm_spec("sine:100:200:1", 1.0)  # amplitude >= mean: speed would reverse
    with pytest.raises(ParameterError, match="> 0"):
        SpeedCurve(np.array([0.0, 1.0]), np.array([100.0, -5.0]), "profile", 1.0, False)


def test_cli_simulate_rpm_profile_csv(tmp_path):
    from typer.testing import CliRunner

    from bearingdiag.cli import app

    prof = tmp_path / "p.csv"
    prof.write_text("time_s,rpm\n0,1200\n0.3,1800\n")
    out = tmp_path / "r.wav"
    res = CliRunner().invoke(
        app, ["simulate", "--rpm-profile", str(prof), "--duration", "0.3", "--out", str(out)]
    )
    assert res.exit_code == 0, res.output
    doc = yaml.safe_load(out.with_suffix(".yaml").read_text())
    assert doc["truth"]["rpm_profile"]["max_rpm"] == pytest.approx(1800.0)
    bad = tmp_path / "bad.csv"
    bad.write_text("time_s,rpm\n0,1200\n0,1800\n")
    res = CliRunner().invoke(
        app, ["simulate", "--rpm-profile", str(bad), "--duration", "0.3", "--out", str(out)]
    )
    assert res.exit_code == 2 and "increasing" in res.output
