"""The typed result and its JSON document, checked against the schema generated from the types."""

from __future__ import annotations

import dataclasses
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

    names = ("source", "bearing", "operating", "frequencies", "band", "diagnosis", "indicators")
    for name in (*names, "iso10816"):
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


def test_bearing_and_frequencies_are_typed_with_the_bearing_layer_values(outer):
    from bearingdiag.bearing.corrected import corrected_frequencies
    from bearingdiag.bearing.geometry import load_bearing
    from bearingdiag.report.result_bearing import BearingInfo, Frequencies

    assert isinstance(outer.bearing, BearingInfo) and isinstance(outer.frequencies, Frequencies)
    b = load_bearing("skf-6205")
    assert outer.bearing.n_elements == b.n_elements == 9
    assert outer.bearing.element_diameter_mm == b.element_diameter_mm
    f = outer.frequencies
    ref = corrected_frequencies(
        b,
        f.operating.rpm,
        radial_load_n=f.operating.radial_load_n,
        clearance_um=f.operating.clearance_um,
    )
    # the classical BPFO of a 6205 is 3.585 x shaft (CWRU bearing data: 3.5848)
    assert f.classical.bpfo_hz / f.classical.shaft_hz == pytest.approx(3.5848, rel=1e-4)
    assert f.corrected.bpfo_hz == pytest.approx(ref.corrected.bpfo_hz, rel=1e-12)
    lo, hi = f.slip_window.bpfo_hz
    assert lo < f.corrected.bpfo_hz <= hi * (1 + 1e-12) and f.slip_window.slip_max == 0.02
    assert f.load_zone is not None and 0 < f.load_zone.half_angle_deg <= 180


def test_typed_blocks_have_no_mapping_reads(outer):
    # the /1 dictionary reads are gone: a block is read by attribute only
    with pytest.raises(TypeError):
        outer.operating["rpm"]
    with pytest.raises((TypeError, AttributeError)):
        outer.frequencies.get("classical")
    assert outer.operating.rpm == pytest.approx(1797.0)


def test_frequencies_block_round_trips_the_bearing_layer_json():
    from bearingdiag.bearing.corrected import corrected_frequencies
    from bearingdiag.bearing.geometry import load_bearing
    from bearingdiag.report.jsonsafe import clean_json
    from bearingdiag.report.result_bearing import BearingInfo, Frequencies, from_mapping

    b = load_bearing("skf-6205")
    for kw in ({}, {"radial_load_n": 1000.0, "axial_load_n": 300.0}):
        d = corrected_frequencies(b, 1797.0, **kw).as_dict()
        assert from_mapping(Frequencies, d).to_dict() == clean_json(d)
    assert from_mapping(BearingInfo, b.summary()).to_dict() == clean_json(b.summary())
    bad = corrected_frequencies(b, 1797.0).as_dict()
    bad["classical"]["bpfo"] = 1.0  # a key the types do not know
    with pytest.raises(TypeError, match="unknown keys"):
        from_mapping(Frequencies, bad)


def test_the_schema_rejects_an_unknown_frequency_key(outer):
    doc = outer.to_dict()
    doc["frequencies"]["corrected"]["bpfo"] = doc["frequencies"]["corrected"]["bpfo_hz"]
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(doc, rr.json_schema())


def test_one_nan_rule_for_every_block():
    from bearingdiag.report.jsonsafe import clean_json, json_float

    assert clean_json({"a": float("nan"), "b": [float("inf"), np.float64(-np.inf)]}) == {
        "a": None,
        "b": [None, None],
    }
    assert json_float(float("nan")) is None and json_float(None) is None
    assert json_float(np.float32(2.5)) == 2.5


def test_the_targeted_bands_cells_searched_is_in_the_document(outer):
    # the targeted band is the best of M cells and its p-values carry the factor M (methods.md §4
    # item 6): the JSON says M as a typed field, the same M the evidence note states
    import re

    doc = outer.to_dict()
    cands = {c["method"]: c["cells_searched"] for c in doc["band"]["candidates"]}
    assert cands.pop("targeted") > 1
    assert set(cands.values()) == {1}
    m = next(c.cells_searched for c in outer.band.candidates if c.method == "targeted")
    said = {
        int(g)
        for ev in outer.evidence
        for note in ev.notes
        for g in re.findall(r"best of (\d+) cells", note)
    }
    assert said <= {m} and said, said
    if doc["band"]["method"] == "targeted":
        assert doc["band"]["cells_searched"] == m


REAL = Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "real"


@pytest.mark.skipif(
    not (REAL / "mfpt_outer_vload_1.wav").exists(), reason="needs ../shared/data/real"
)
def test_the_carrier_cache_stays_out_of_the_json_and_the_schema():
    # MFPT's outer race at 25 lbf: the load-zone rule tests the carriers above the band and
    # hands the test to the carrier share (FamilyEvidence.carriers_above); a cache between two
    # rules, in no document (the share's note states it, with its units)
    import subprocess
    import sys

    wav = REAL / "mfpt_outer_vload_1.wav"
    res = analyze(read(wav))
    cached = res.family("outer").carriers_above
    assert isinstance(cached, rr.UpperCarrierTest) and cached.lo_hz < cached.hi_hz
    r = subprocess.run(
        [sys.executable, "-m", "bearingdiag", "analyze", str(wav), "--json"],
        capture_output=True, text=True, timeout=300, cwd=Path(__file__).resolve().parents[1],
    )  # fmt: skip
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    assert doc["diagnosis"]["fault"] == "outer"
    assert all("carriers_above" not in ev for ev in doc["evidence"]), doc["evidence"][0].keys()
    assert "carriers_above" not in res.to_json()
    schema = rr.json_schema()
    assert "carriers_above" not in schema["$defs"]["FamilyEvidence"]["properties"]
    assert "carriers_above" not in schema["$defs"]["FamilyEvidence"]["required"]
    jsonschema.validate(doc, schema)
    # internal: not part of the evidence's equality either
    assert dataclasses.replace(res.family("outer"), carriers_above=None) == res.family("outer")
