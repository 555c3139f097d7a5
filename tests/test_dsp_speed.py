"""Tacholess constant-speed estimate (physics.md §4.7) on synthetic and real recordings."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from bearingdiag.dsp import check_speed, estimate_shaft_speed
from bearingdiag.errors import ParameterError

sf = pytest.importorskip("soundfile")


def shaft_signal(f_shaft, fs=12000.0, seconds=10.0, seed=0, amps=(1.0, 0.6, 0.4, 0.3, 0.2)):
    rng = np.random.default_rng(seed)
    t = np.arange(int(fs * seconds)) / fs
    x = sum(a * np.sin(2 * np.pi * (h + 1) * f_shaft * t + h) for h, a in enumerate(amps))
    return x + 2.0 * rng.standard_normal(t.size), fs


@pytest.mark.parametrize("f_true", [29.953, 24.71, 40.0])
def test_synthetic_near_nominal(f_true):
    x, fs = shaft_signal(f_true)
    e = estimate_shaft_speed(x, fs, rpm_nominal=f_true * 60 * 1.03)
    assert e.f_shaft_hz == pytest.approx(f_true, rel=2e-4)
    assert e.rpm == pytest.approx(60 * e.f_shaft_hz)
    assert e.confidence > 0.8
    assert e.harmonics_used[0] == 1 and len(e.harmonics_used) >= 4


def test_synthetic_free_range_and_octave():
    # odd harmonics weak: the comb at 2f is strong, the octave check must keep f
    x, fs = shaft_signal(25.0, amps=(0.5, 1.0, 0.3, 1.0, 0.2))
    e = estimate_shaft_speed(x, fs, rpm_range=(600, 4000))
    assert e.rpm == pytest.approx(1500.0, rel=1e-3)


def test_noise_has_low_confidence():
    x = np.random.default_rng(3).standard_normal(120000)
    e = estimate_shaft_speed(x, 12000.0, rpm_nominal=1800)
    assert e.confidence < 0.3


def test_check_speed():
    x, fs = shaft_signal(29.95)
    ok = check_speed(x, fs, 1797.0)
    assert ok.agrees and abs(ok.rel_diff) < 0.001
    bad = check_speed(x, fs, 1797.0 * 1.03)
    assert not bad.agrees
    assert bad.rpm_signal == pytest.approx(1797.0, rel=1e-3)
    assert bad.rel_diff == pytest.approx(1 / 1.03 - 1, rel=0.02)


def test_bad_parameters():
    x, fs = shaft_signal(30.0, seconds=1.0)
    with pytest.raises(ParameterError, match="rpm_nominal"):
        estimate_shaft_speed(x, fs, rpm_nominal=-5)
    with pytest.raises(ParameterError, match="rpm_range"):
        estimate_shaft_speed(x, fs, rpm_range=(3000, 100))
    with pytest.raises(ParameterError, match="too short"):
        estimate_shaft_speed(x[:2000], fs, rpm_nominal=120)
    with pytest.raises(ParameterError, match="fs"):
        estimate_shaft_speed(x, fs, rpm_nominal=400000)
    with pytest.raises(ParameterError, match="tolerance"):
        estimate_shaft_speed(x, fs, rpm_nominal=1800, tolerance=0.7)


def _records(real_data_dir, prefix):
    out = []
    for wav in sorted(real_data_dir.glob(f"{prefix}*.wav")):
        meta = yaml.safe_load(wav.with_suffix(".yaml").read_text())
        out.append((wav, meta))
    return out


@pytest.mark.realdata
def test_real_cwru_12k_speed(real_data_dir):
    recs = [(w, m) for w, m in _records(real_data_dir, "cwru_") if m["sample_rate_hz"] == 12000]
    assert recs
    for wav, meta in recs:
        x, fs = sf.read(wav, dtype="float64")
        rpm = float(meta["shaft_speed_rpm"])
        e = estimate_shaft_speed(x, fs, rpm_nominal=rpm)
        assert e.rpm == pytest.approx(rpm, rel=0.005), wav.name
        assert e.confidence > 0.15, wav.name
        assert check_speed(x, fs, rpm).agrees, wav.name


@pytest.mark.realdata
def test_real_cwru_48k_speed(real_data_dir):
    recs = [(w, m) for w, m in _records(real_data_dir, "cwru_") if m["sample_rate_hz"] == 48000]
    for wav, meta in recs:
        x, fs = sf.read(wav, dtype="float64")
        rpm = float(meta["shaft_speed_rpm"])
        assert estimate_shaft_speed(x, fs, rpm_nominal=rpm).rpm == pytest.approx(rpm, rel=0.005)


@pytest.mark.realdata
def test_real_mfpt_speed(real_data_dir):
    recs = _records(real_data_dir, "mfpt_")
    assert recs
    for wav, _ in recs:
        x, fs = sf.read(wav, dtype="float64")
        e = estimate_shaft_speed(x, fs, rpm_nominal=1500.0)
        assert 1480.0 <= e.rpm <= 1510.0, (wav.name, e.rpm)


@pytest.mark.realdata
def test_real_adi_speed_near_file_name(real_data_dir):
    # The file name's motor setting is right wherever the signal can say so: every estimate the
    # tool trusts (confidence >= 0.3, the level at which check_speed lets the signal contradict
    # a given speed) lies within 1 % of it. At 600 rpm a 2 s record holds 20 revolutions in
    # 0.5 Hz bins and its 1x line is no stronger than the largest of a few noise bins (about
    # 12 dB over the median); such an estimate (adi_0600_gob_bs_balo: 606 rpm from one line
    # at 12.2 dB) must come with a low confidence, never contradict the nominal speed.
    trusted = 0
    for wav, meta in _records(real_data_dir, "adi_"):
        x, fs = sf.read(wav, dtype="float64")
        rpm = float(meta["shaft_speed_rpm"])
        e = estimate_shaft_speed(x, fs, rpm_nominal=rpm)
        if e.confidence >= 0.3:
            trusted += 1
            assert e.rpm == pytest.approx(rpm, rel=0.01), wav.name
        assert check_speed(x, fs, rpm).agrees, wav.name
    assert trusted >= 5  # the higher speeds give confident estimates
