"""Sidecars: both layouts, precedence (argument > sidecar > file), provenance, unit rules."""

from __future__ import annotations

import numpy as np
import pytest

from bearingdiag.io import read, write_sidecar, write_wav
from bearingdiag.io.sidecar import N_PER_LBF

FS = 12_000
N = 8192


@pytest.fixture
def wav(tmp_path):
    x = np.sin(np.arange(N) * 0.05) * 2.5
    p = tmp_path / "rec.wav"
    write_wav(p, x, FS, unit="m/s^2")
    return p, x


REAL_STYLE = """
sample_rate_hz: 48000
units: "g"
channel: "DE"
shaft_speed_rpm: 1797.0
shaft_speed_suspect: true
shaft_speed_rpm_from_signal: 1772.5
load:
  value: 150.0
  unit: "lbf (radial load)"
bearing:
  designation: "SKF 6205-2RS JEM"
  n_balls: 9
  ball_diameter_mm: 7.94004
fault:
  type: "inner"
sensor_location: "drive end, 12 o'clock"
rms: 0.29
"""


def test_real_style_sidecar(wav):
    p, x = wav
    p.with_suffix(".yaml").write_text(REAL_STYLE, encoding="utf-8")
    rec = read(p)
    m = rec.meta
    assert rec.fs == 48000 and rec.unit == "g" and rec.channel == "DE"
    # The speed seen in the signal wins over the stated one, and provenance says so.
    assert m["rpm"] == 1772.5 and m["rpm_stated"] == 1797.0 and m["rpm_suspect"] is True
    assert m["provenance"]["rpm"] == "sidecar"
    assert "shaft_speed_rpm_from_signal" in m["provenance_detail"]["rpm"]
    assert m["radial_load_n"] == pytest.approx(150.0 * 4.4482216152605, rel=1e-12)
    assert m["bearing"]["n_balls"] == 9 and m["fault"] == {"type": "inner"}
    assert m["sensor"] == "drive end, 12 o'clock" and m["rms"] == 0.29
    # The float samples are untouched by the sidecar's unit (no rescaling, only a label).
    np.testing.assert_array_equal(rec.x, x.astype(np.float32))
    assert any("differs from the file" in w for w in m["warnings"])  # fs 48000 vs header 12000
    assert any("unit g differs" in w for w in m["warnings"])


def test_stated_rpm_used_when_no_signal_rpm(wav):
    p, _ = wav
    p.with_suffix(".yaml").write_text("shaft_speed_rpm: 1797\nshaft_speed_rpm_from_signal: null\n")
    rec = read(p)
    assert rec.meta["rpm"] == 1797.0
    assert rec.meta["provenance_detail"]["rpm"] == "sidecar key shaft_speed_rpm"


def test_hp_load_is_not_a_force(wav):
    p, _ = wav
    p.with_suffix(".yaml").write_text("load:\n  value: 2\n  unit: hp (motor load)\n")
    rec = read(p)
    assert rec.meta["radial_load_n"] is None and rec.meta["motor_load_hp"] == 2.0


@pytest.mark.parametrize(
    ("unit", "factor", "key"),
    [
        ("N", 1.0, "radial_load_n"),
        ("kN", 1e3, "radial_load_n"),
        ("lb (shaft load)", N_PER_LBF, "radial_load_n"),
        ("lbf axial", N_PER_LBF, "axial_load_n"),
    ],
)
def test_load_units(wav, unit, factor, key):
    p, _ = wav
    p.with_suffix(".yaml").write_text(f"load:\n  value: 10\n  unit: {unit}\n")
    assert read(p).meta[key] == pytest.approx(10 * factor, rel=1e-12)


def test_simulator_sidecar_and_precedence(wav):
    p, _ = wav
    write_sidecar(
        p,
        {
            "fs": 25600,
            "unit": "g",
            "rpm": 1500,
            "bearing": "skf-6205",
            "radial_load_n": 2000.0,
            "axial_load_n": 100.0,
            "clearance_um": 15,
            "asset_id": "axle-12",
            "truth": {"fault": "outer", "defect_width_mm": 0.18},
            "warnings": ["from the simulator"],
        },
    )
    rec = read(p)
    assert rec.fs == 25600 and rec.unit == "g"
    assert rec.meta["provenance"]["fs"] == "sidecar" and rec.meta["provenance"]["unit"] == "sidecar"
    assert rec.meta["truth"]["defect_width_mm"] == 0.18
    assert rec.meta["axial_load_n"] == 100.0 and rec.meta["asset_id"] == "axle-12"
    assert rec.meta["sidecar_extra"]["warnings"] == ["from the simulator"]
    assert isinstance(rec.meta["warnings"], list)
    given = read(p, fs=10_000, unit="m/s^2")
    assert given.fs == 10_000 and given.unit == "m/s^2"
    assert given.meta["provenance"]["fs"] == "given" and given.meta["provenance"]["unit"] == "given"


def test_file_fs_and_unit_when_no_sidecar(wav):
    p, _ = wav
    rec = read(p)
    assert rec.fs == FS and rec.unit == "m/s^2" and rec.meta["sidecar"] is None
    assert rec.meta["provenance"] == {"fs": "file", "unit": "file", "channel": "file"}
    for key in (
        "rpm",
        "bearing",
        "radial_load_n",
        "axial_load_n",
        "clearance_um",
        "sensor",
        "asset_id",
    ):
        assert rec.meta[key] is None


def test_yml_and_double_suffix_sidecars(wav):
    p, _ = wav
    p.with_suffix(".yml").write_text("rpm: 1000\n")
    assert read(p).meta["rpm"] == 1000.0
    p.with_suffix(".yml").unlink()
    (p.parent / (p.name + ".yaml")).write_text("rpm: 1100\n")
    assert read(p).meta["rpm"] == 1100.0


def test_integer_pcm_with_sidecar_sensitivity(tmp_path):
    import soundfile as sf

    codes = (np.round(np.sin(np.arange(N) * 0.05) * 12000)).astype(np.int16)
    p = tmp_path / "pcm.wav"
    sf.write(p, codes, FS, subtype="PCM_16")
    p.with_suffix(".yaml").write_text("sensitivity_mv_per_g: 100\nfull_scale_v: 5\nunit: g\n")
    rec = read(p)
    assert rec.unit == "g" and rec.meta["provenance"]["unit"] == "sidecar"
    np.testing.assert_allclose(rec.x, codes * 50.0 / 32768, rtol=1e-12)
    # An explicit sensitivity wins over the sidecar's.
    rec2 = read(p, sensitivity="10 mV/g @ 5 V")
    np.testing.assert_allclose(rec2.x, codes * 500.0 / 32768, rtol=1e-12)
    assert rec2.meta["provenance"]["unit"] == "given"


def test_integer_pcm_unit_without_scale_stays_counts(tmp_path):
    import soundfile as sf

    p = tmp_path / "pcm.wav"
    sf.write(p, (np.sin(np.arange(N) * 0.05) * 0.5), FS, subtype="PCM_24")
    p.with_suffix(".yaml").write_text("unit: g\n")
    rec = read(p)
    assert rec.unit == "counts"
    assert any("g declared but no scale" in w for w in rec.meta["warnings"])


def test_sensitivity_on_float_data_is_ignored_with_a_warning(wav):
    p, x = wav
    rec = read(p, sensitivity="100 mV/g @ 5 V")
    np.testing.assert_array_equal(rec.x, x.astype(np.float32))
    assert any("sensitivity ignored" in w for w in rec.meta["warnings"])


def test_sidecar_channel_names_a_mono_file_and_selects_in_csv(tmp_path, wav):
    p, _ = wav
    p.with_suffix(".yaml").write_text("channel: DE\n")
    rec = read(p, channel="DE")
    assert rec.channel == "DE" and rec.meta["provenance"]["channel"] == "given"
    c = tmp_path / "multi.csv"
    c.write_text("# fs_hz: 1000\nde,fe\n" + "1,2\n" * 2000)
    c.with_suffix(".yaml").write_text("channel: fe\n")
    rc = read(c)
    assert rc.channel == "fe" and rc.x[0] == 2.0 and rc.meta["provenance"]["channel"] == "sidecar"
    c.with_suffix(".yaml").write_text("channel: absent\n")
    assert read(c).channel == "de"  # a sidecar's suggestion that does not exist is ignored


def test_sidecar_n_samples_mismatch_warns(wav):
    p, _ = wav
    p.with_suffix(".yaml").write_text(f"n_samples: {N + 1}\n")
    assert any("n_samples" in w for w in read(p).meta["warnings"])


def test_clipped_and_constant_signals_warn(tmp_path):
    import soundfile as sf

    x = np.clip(np.sin(np.arange(N) * 0.05) * 3.0, -2.0, 2.0)
    p = tmp_path / "clip.wav"
    sf.write(p, x, FS, subtype="FLOAT")
    assert any(w.startswith("clipped") for w in read(p, unit="g").meta["warnings"])
    sf.write(p, np.full(N, 0.25), FS, subtype="FLOAT")
    assert any(w.startswith("constant") for w in read(p, unit="g").meta["warnings"])
    codes = np.clip(np.round(np.sin(np.arange(N) * 0.05) * 40000), -32768, 32767)
    sf.write(p, codes / 32768, FS, subtype="PCM_16")
    assert any("full scale" in w for w in read(p).meta["warnings"])
    sf.write(p, np.sin(np.arange(N) * 0.05) * 0.5, FS, subtype="PCM_16")
    assert not any(w.startswith("clipped") for w in read(p).meta["warnings"])


def test_a_written_sidecar_is_the_text_yaml_safe_dump_gives(tmp_path):
    """write_sidecar uses libyaml's emitter when present: the same text as PyYAML's own
    (long strings folded, unicode, nested lists, numpy scalars), read back to the same data."""
    import numpy as np
    import yaml

    doc = {
        "bearing": "skf-6205",
        "note": "Sawalhi & Randall 2008 (MSSP 22:1924), k_s = 0, K from geometry; " * 4,
        "unit": "m/s²",
        "ψ_l_deg": np.float64(71.25),
        "n": np.int64(9),
        "ok": np.bool_(True),
        "knots": [[0.0, 1e-12, -3.5e8], [np.float32(0.1), None, "x: y"]],
        "empty": {},
    }
    side = write_sidecar(tmp_path / "s.yaml", doc)
    text = side.read_text(encoding="utf-8")
    from bearingdiag.io.write import _plain

    expected = yaml.safe_dump(
        _plain(doc), sort_keys=False, allow_unicode=True, default_flow_style=False
    )
    assert text == expected
    assert yaml.safe_load(text) == _plain(doc)


def test_a_dropout_is_reported_with_where_it_starts(tmp_path):
    """A stopped recorder leaves a run of one value; sensor noise never holds one for 0.1 s."""
    import soundfile as sf

    fs = 10_000.0
    x = np.random.default_rng(3).normal(0.0, 0.1, 30_000)
    p = tmp_path / "drop.wav"
    sf.write(p, x, int(fs), subtype="FLOAT")
    assert not any(w.startswith("dropout") for w in read(p, unit="g").meta["warnings"])
    x[12_000:20_000] = 0.0  # 0.8 s of zeros from 1.2 s on
    sf.write(p, x, int(fs), subtype="FLOAT")
    said = [w for w in read(p, unit="g").meta["warnings"] if w.startswith("dropout")]
    assert len(said) == 1 and "8000 samples (0.8 s)" in said[0] and "from 1.2 s" in said[0]
    x[12_000:20_000] = np.random.default_rng(4).normal(0.0, 0.1, 8000)
    x[5000:5500] = x[5000]  # 50 ms held: shorter than a dropout
    sf.write(p, x, int(fs), subtype="FLOAT")
    assert not any(w.startswith("dropout") for w in read(p, unit="g").meta["warnings"])
