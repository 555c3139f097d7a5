"""Every real recording in ../shared/data/real reads with the fs, length and RMS of its YAML."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from bearingdiag.io import read

pytestmark = pytest.mark.realdata


def _wavs(folder: Path) -> list[Path]:
    return sorted(folder.glob("*.wav"))


def test_every_real_wav_matches_its_yaml(real_data_dir):
    wavs = _wavs(real_data_dir)
    assert len(wavs) >= 53, f"expected the 53 real recordings, found {len(wavs)}"
    for wav in wavs:
        truth = yaml.safe_load(wav.with_suffix(".yaml").read_text(encoding="utf-8"))
        rec = read(wav)
        assert rec.fs == float(truth["sample_rate_hz"]), wav.name
        assert rec.n_samples == truth["n_samples"], wav.name
        rms = float(np.sqrt(np.mean(rec.x**2)))
        assert rms == pytest.approx(truth["rms"], rel=1e-6), wav.name
        assert float(np.max(np.abs(rec.x))) == pytest.approx(truth["peak_abs"], rel=1e-7)
        assert rec.unit == "g" and rec.channel == str(truth["channel"])
        assert rec.meta["provenance"]["fs"] == "sidecar"
        # The speed seen in the signal, where the data set gives one, beats the stated speed
        # (README: "the YAML flags shaft_speed_suspect and gives the speed seen in the signal";
        # IMS test 2's lines sit at ~1950 rpm against the documented 2000 rpm). The stated
        # speed is kept beside it, and a record with a signal speed is one flagged suspect.
        seen = truth.get("shaft_speed_rpm_from_signal")
        if seen is None:
            assert rec.meta["rpm"] == pytest.approx(truth["shaft_speed_rpm"]), wav.name
        else:
            assert truth["shaft_speed_suspect"] is True, wav.name
            assert rec.meta["rpm"] == pytest.approx(seen), wav.name
            assert rec.meta["rpm_stated"] == pytest.approx(truth["shaft_speed_rpm"]), wav.name
        assert rec.meta["rpm_suspect"] is bool(truth.get("shaft_speed_suspect", False))
        assert rec.meta["provenance"]["rpm"] == "sidecar"
        assert rec.meta["bearing"]["n_balls"] == truth["bearing"]["n_balls"]
        assert rec.meta["fault"] == truth["fault"]
        assert rec.meta["warnings"] == [], (wav.name, rec.meta["warnings"])


def test_real_float_wavs_exceed_one_g_unclipped(real_data_dir):
    rec = read(real_data_dir / "mfpt_inner_vload_1.wav")
    assert float(np.max(np.abs(rec.x))) > 40.0  # 45.97 g peak: float data is never clipped


def test_real_loads_are_converted_to_newtons(real_data_dir):
    ims = read(real_data_dir / "ims_t1_20031022-120624_b1x.wav")
    assert ims.meta["radial_load_n"] == pytest.approx(6000 * 4.4482216152605, rel=1e-12)
    assert ims.meta["provenance"]["radial_load_n"] == "sidecar"
    cwru = read(real_data_dir / "cwru_210_de.wav")
    assert cwru.meta["radial_load_n"] is None  # hp is a motor load, not a bearing force
    assert cwru.meta["motor_load_hp"] == 1.0
    assert cwru.meta["rpm_suspect"] is False
