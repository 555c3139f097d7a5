"""The one context resolver: bearing, speed, loads, clearance, asset — and their precedence."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml

from bearingdiag.diagnose.context import Overrides, Source, check_rpm, resolve_context
from bearingdiag.errors import ConfigError, ParameterError
from bearingdiag.io import read
from bearingdiag.io.recording import Recording

SAMPLES = Path(__file__).resolve().parents[1] / "sample_data"
CATALOG = Path(__file__).resolve().parents[1] / "configs" / "bearings"

#: The SKF 6205 geometry as a data set's sidecar gives it (CWRU: 9 balls, 7.94 / 39.04 mm).
INLINE_6205 = {
    "designation": "SKF 6205-2RS JEM (deep groove ball bearing)",
    "n_balls": 9,
    "ball_diameter_mm": 7.94004,
    "pitch_diameter_mm": 39.0398,
    "contact_angle_deg": 0.0,
    "defect_multiples_published": {"bpfo": 3.5848, "bpfi": 5.4152},
}


def _rec(meta: dict | None = None) -> Recording:
    return Recording(x=np.zeros(8192), fs=12_000.0, unit="g", meta=meta or {})


def _with_sidecar(tmp_path: Path, sidecar: dict) -> Path:
    wav = tmp_path / "rec.wav"
    shutil.copyfile(SAMPLES / "outer.wav", wav)
    doc = yaml.safe_load((SAMPLES / "outer.yaml").read_text())
    doc.update(sidecar)
    (tmp_path / "rec.yaml").write_text(yaml.safe_dump(doc))
    return wav


def test_given_beats_manifest_beats_sidecar():
    rec = _rec({"rpm": 1797.0, "radial_load_n": 100.0, "asset_id": "s", "bearing": "skf-6205"})
    rec.meta["provenance"] = {"rpm": "sidecar"}
    ctx = resolve_context(rec)
    assert (ctx.rpm, ctx.rpm_source, ctx.bearing_source) == (1797.0, Source.SIDECAR, "sidecar")
    ctx = resolve_context(rec, manifest=Overrides(rpm=1750.0, asset_id="m"))
    assert (ctx.rpm, ctx.rpm_source, ctx.asset_id) == (1750.0, Source.MANIFEST, "m")
    ctx = resolve_context(rec, Overrides(rpm=1720.0), Overrides(rpm=1750.0))
    assert (ctx.rpm, ctx.rpm_source) == (1720.0, Source.GIVEN)
    assert (ctx.radial_load_n, ctx.radial_load_source) == (100.0, Source.SIDECAR)
    assert ctx.shaft_hz == pytest.approx(1720.0 / 60.0)


def test_a_file_speed_is_reported_as_the_file_s():
    rec = _rec({"rpm": 1796.0, "bearing": "skf-6205", "provenance": {"rpm": "file"}})
    assert resolve_context(rec).rpm_source is Source.FILE


def test_inline_sidecar_bearing_mapping_gives_the_published_multiples(tmp_path):
    rec = read(_with_sidecar(tmp_path, {"bearing": INLINE_6205}))
    ctx = resolve_context(rec)
    assert ctx.bearing_source is Source.SIDECAR
    assert ctx.bearing.n_elements == 9
    from bearingdiag.bearing.kinematics import characteristic_frequencies

    f = characteristic_frequencies(ctx.bearing, 60.0)  # 1 Hz shaft: the multiples themselves
    # Smith & Randall (2015) Table 2: BPFO 3.585x, BPFI 5.415x for the 6205 at 0° contact
    assert float(f.bpfo_hz) == pytest.approx(3.5848, rel=2e-3)
    assert float(f.bpfi_hz) == pytest.approx(5.4152, rel=2e-3)


def test_sidecar_bearing_path_is_taken_from_the_sidecar_folder(tmp_path, monkeypatch):
    (tmp_path / "b").mkdir()
    shutil.copyfile(CATALOG / "skf-6205.yaml", tmp_path / "b" / "axle.yaml")
    rec = read(_with_sidecar(tmp_path, {"bearing": "b/axle.yaml"}))
    monkeypatch.chdir(SAMPLES)  # not the recording's folder
    assert resolve_context(rec).bearing.n_elements == 9


def test_no_bearing_anywhere_is_one_config_error():
    with pytest.raises(ConfigError, match="no bearing given"):
        resolve_context(_rec())


@pytest.mark.parametrize("rpm", [0.0, -5.0, 1e7, float("nan"), "abc"])
def test_speed_out_of_range_is_a_parameter_error(rpm):
    with pytest.raises(ParameterError, match="rpm"):
        check_rpm(rpm)


def test_speed_above_the_record_s_nyquist_is_refused():
    # 3x shaft must stay below Nyquist (6 kHz): 100 000 rpm → 5 kHz passes, 150 000 → 7.5 kHz
    assert check_rpm(100_000.0, 12_000.0) == 100_000.0
    with pytest.raises(ParameterError, match="Nyquist"):
        check_rpm(150_000.0, 12_000.0)
