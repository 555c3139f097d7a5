"""The typed result and its JSON document, checked against the schema generated from the types."""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import numpy as np
import pytest

from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.io import read
from bearingdiag.io.recording import STANDARD_GRAVITY_MS2, Recording
from bearingdiag.report import result as rr

SAMPLES = Path(__file__).resolve().parents[1] / "sample_data"


@pytest.fixture(scope="module")
def outer() -> rr.Result:
    return analyze(read(SAMPLES / "outer.wav"))


def test_documents_validate_against_the_generated_schema(outer, tmp_path):
    schema = rr.json_schema()
    jsonschema.Draft202012Validator.check_schema(schema)
    jsonschema.validate(outer.to_dict(), schema)
    jsonschema.validate(json.loads(outer.to_json(timings=True)), schema)
    short = Recording(x=np.random.default_rng(0).normal(size=2048), fs=50_000.0, unit="g")
    jsonschema.validate(analyze(short, "skf-6205", rpm=1797.0).to_dict(), schema)


def test_the_schema_rejects_a_renamed_or_untyped_key(outer):
    schema = rr.json_schema()
    doc = outer.to_dict()
    doc["indicators"]["rms"] = doc["indicators"].pop("rms_m_s2")  # the /1 spelling
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(doc, schema)
    doc = outer.to_dict()
    doc["operating"]["rpm_source"] = "sidecar, refined from signal"
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(doc, schema)


def test_blocks_are_typed_frozen_dataclasses(outer):
    import dataclasses

    for name in ("source", "operating", "band", "diagnosis", "indicators", "iso10816"):
        block = getattr(outer, name)
        assert dataclasses.is_dataclass(block), name
        with pytest.raises(dataclasses.FrozenInstanceError):
            block.__setattr__(dataclasses.fields(block)[0].name, None)
    assert outer.operating.rpm_source is rr.ValueSource.SIDECAR
    assert outer.to_dict()["schema"] == rr.SCHEMA == "bearingdiag.result/2"


def test_indicator_units_are_m_s2_whatever_the_recording_unit(outer):
    # the same samples given in g: the m/s² indicators are g x 9.80665 (BIPM standard gravity)
    rec = read(SAMPLES / "outer.wav")
    in_g = Recording(x=rec.x / STANDARD_GRAVITY_MS2, fs=rec.fs, unit="g", meta=rec.meta)
    res = analyze(in_g)
    assert res.source.unit == "g"
    assert res.indicators.rms_m_s2 == pytest.approx(outer.indicators.rms_m_s2, rel=1e-9)
    assert res.indicators.kurtosis == pytest.approx(outer.indicators.kurtosis, rel=1e-9)
    counts = Recording(x=rec.x, fs=rec.fs, unit="counts", meta=rec.meta)
    rc = analyze(counts)
    assert rc.indicators.rms_m_s2 is None and rc.indicators.amplitude_unit == "counts"
    assert rc.iso10816.zone is None


def test_the_band_signal_travels_in_the_artifacts(outer):
    art = outer.artifacts
    lo, hi = art.filtered_band_hz
    assert lo == pytest.approx(outer.band.center_hz - outer.band.bandwidth_hz / 2, abs=1e-6)
    # nothing of the filtered start lies outside the diagnosis band
    spec = np.abs(np.fft.rfft(art.filtered))
    f = np.fft.rfftfreq(art.filtered.size, 1 / art.filtered_fs)
    assert spec[(f < lo - 1) | (f > hi + 1)].max() < 1e-9 * spec.max()
