"""Long CSV, MAT and TDMS recordings streamed block-wise like WAV (issue 16): the block reader
gives read()'s samples and metadata, the streamed analysis finds the simulated fault, bad data
deep in a long file is one line naming the file; batch streams too; the streamed average of a
one-block record is the single-record analysis for every band; the speed profile of a streamed
record is the whole record's."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from synth import impulse_train

from bearingdiag.bearing.geometry import load_bearing
from bearingdiag.bearing.kinematics import characteristic_frequencies
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.diagnose.streaming import StreamConfig, analyze_blocks, open_long
from bearingdiag.errors import InputError
from bearingdiag.io import read, write_sidecar, write_wav

FS = 50_000.0
CFG = StreamConfig(above_samples=2**18, block_samples=2**17)


def _inner(duration_s: float, seed: int = 3) -> np.ndarray:
    f = characteristic_frequencies(load_bearing("skf-6205"), 1797)
    return impulse_train(f.bpfi_hz, FS, duration_s, f_mod=f.shaft_hz, snr_db=-10, seed=seed)


def _csv(path: Path, x: np.ndarray, *, time: bool) -> Path:
    cols = np.c_[np.arange(x.size) / FS, x] if time else x[:, None]
    header = "time [s],acc [m/s^2]" if time else "acc [m/s^2]"
    np.savetxt(path, cols, delimiter=",", header=header, comments="", fmt="%.10g")
    return path


def _mat5(path: Path, x: np.ndarray, **kw) -> Path:
    import scipy.io as sio

    sio.savemat(path, {"acc": x.reshape(-1, 1), "fs": FS, "rpm": 1797.0}, **kw)
    return path


def _mat73(path: Path, x: np.ndarray) -> Path:
    import h5py

    with h5py.File(path, "w") as f:
        f.create_dataset("acc", data=x.reshape(1, -1), chunks=(1, 65536))
        f["fs"] = np.array([[FS]])
    return path


def _tdms(path: Path, x: np.ndarray) -> Path:
    from nptdms import ChannelObject, TdmsWriter

    props = {"wf_increment": 1.0 / FS, "unit_string": "m/s^2"}
    with TdmsWriter(str(path)) as w:
        for part in np.array_split(x, 4):  # several segments, as a logger writes them
            w.write_segment([ChannelObject("vib", "acc", part, properties=props)])
    return path


WRITERS = {
    "csv_time": lambda p, x: _csv(p.with_suffix(".csv"), x, time=True),
    "csv": lambda p, x: _csv(p.with_suffix(".csv"), x, time=False),
    "mat5": lambda p, x: _mat5(p.with_suffix(".mat"), x),
    "mat73": lambda p, x: _mat73(p.with_suffix(".mat"), x),
    "tdms": lambda p, x: _tdms(p.with_suffix(".tdms"), x),
}


@pytest.mark.parametrize("fmt", sorted(WRITERS))
def test_every_format_streams_with_read_s_samples_and_metadata(tmp_path, fmt):
    x = _inner(6.0)
    p = WRITERS[fmt](tmp_path / "long", x)
    if fmt == "csv":
        write_sidecar(p.with_suffix(".yaml"), {"fs": FS, "unit": "m/s^2"})
    whole = read(p, unit="m/s^2")
    src = open_long(p, unit="m/s^2", stream=CFG)
    assert src is not None and src.frames == x.size == whole.n_samples
    assert src.fs == whole.fs == FS  # from the time column, sidecar, variable, wf_increment
    assert src.head.unit == whole.unit and src.head.channel == whole.channel
    np.testing.assert_array_equal(src.head.x, whole.x[: 2**17])
    np.testing.assert_array_equal(src.read(200_000, 50_000), whole.x[200_000:250_000])
    assert {k for k in whole.meta if src.head.meta.get(k) != whole.meta[k]} == set()
    res = analyze_blocks(src, "skf-6205", rpm=1797.0, stream=CFG)
    src.close()
    assert res.fault == "inner"  # the simulated truth
    assert res.source.n_samples == x.size
    assert any("long record" in w for w in res.warnings)


def test_a_short_file_and_a_compressed_mat_v5_variable_are_read_whole(tmp_path):
    # a compressed MAT v5 variable is one zlib stream: read whole by read(), as documented
    x = _inner(6.0)
    assert open_long(_mat5(tmp_path / "z.mat", x, do_compression=True), stream=CFG) is None
    assert open_long(_csv(tmp_path / "short.csv", x[:100_000], time=True), stream=CFG) is None


def test_no_usable_temporary_folder_is_one_line_naming_the_csv(tmp_path, monkeypatch):
    import tempfile

    p = _csv(tmp_path / "long.csv", _inner(6.0), time=False)
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path / "missing"))
    with pytest.raises(InputError, match=r"long\.csv: cannot create the temporary copy") as e:
        open_long(p, stream=CFG)
    msg = str(e.value)
    assert "TMPDIR" in msg and "missing" not in msg and "\n" not in msg


def test_bad_data_deep_in_a_long_csv_is_one_line_naming_the_file(tmp_path):
    x = _inner(6.0)
    p = _csv(tmp_path / "bad.csv", x, time=True)
    lines = p.read_text().splitlines()
    for row, where in ((250_000, "'12x.5' in column 'acc' at data row 250000"),
                       (280_000, "'12x.5' in column 'acc' at data row 280000")):  # fmt: skip
        bad = [*lines[:row], lines[row].split(",")[0] + ",12x.5", *lines[row + 1 :]]
        p.write_text("\n".join(bad) + "\n")
        with pytest.raises(InputError, match=r"bad\.csv: non-numeric value") as e:
            open_long(p, stream=CFG)
        assert where in str(e.value) and "\n" not in str(e.value)
    # a missing sample: the time column jumps, refused with read()'s own message
    q = tmp_path / "gap.csv"
    q.write_text("\n".join(lines[:200_000] + lines[200_001:250_000] + lines[250_001:]) + "\n")
    with pytest.raises(InputError, match=r"gap\.csv: non-uniform time column") as e_blocks:
        open_long(q, stream=CFG)
    with pytest.raises(InputError) as e_read:
        read(q)
    assert str(e_blocks.value) == str(e_read.value)


@pytest.mark.parametrize("cell", ["nan", "", "inf"])
def test_an_empty_or_non_finite_cell_deep_in_a_long_csv_names_its_column_and_row(tmp_path, cell):
    """Streamed or read whole, the refusal names the file, the column and the data row (the
    parse errors' count: data row k + 1 is sample k), in the signal and in the time column."""
    x = _inner(6.0)
    p = _csv(tmp_path / "cells.csv", x, time=True)
    lines = p.read_text().splitlines()
    good = lines[280_000]
    lines[280_000] = good.split(",")[0] + "," + cell
    p.write_text("\n".join(lines) + "\n")
    want = "(column 'acc', data row 280000: an empty, NaN or Inf cell)"
    with pytest.raises(InputError, match=r"cells\.csv: non-finite sample") as e:
        with open_long(p, stream=CFG) as src:
            for _ in src.blocks(CFG.block_samples):
                pass
    assert "at sample 279999 " + want in str(e.value), e.value
    with pytest.raises(InputError, match=r"cells\.csv: 1 non-finite sample") as e:
        read(p)
    assert "first at sample 279999 " + want in str(e.value), e.value
    lines[280_000] = cell + "," + good.split(",")[1]
    p.write_text("\n".join(lines) + "\n")
    for reader in (lambda: open_long(p, stream=CFG), lambda: read(p)):
        with pytest.raises(InputError, match=r"cells\.csv: time column 'time'") as e:
            reader()
        assert "non-finite values (first at data row 280000)" in str(e.value), e.value


def test_the_cli_streams_a_long_csv_and_exits_2_on_a_nan_deep_in_it(tmp_path):
    import yaml

    x = _inner(6.0)
    cfg = tmp_path / "analysis.yaml"
    cfg.write_text(yaml.safe_dump({"stream": {"above_samples": 2**18, "block_samples": 2**17}}))
    p = _csv(tmp_path / "rec.csv", x, time=True)
    cmd = [sys.executable, "-m", "bearingdiag", "analyze", "-b", "skf-6205", "--rpm", "1797",
           "--json", "--config", str(cfg)]  # fmt: skip
    r = subprocess.run([*cmd, str(p)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    assert doc["diagnosis"]["fault"] == "inner"
    assert any("long record" in w for w in doc["warnings"])
    lines = p.read_text().splitlines()
    lines[280_000] = lines[280_000].split(",")[0] + ",nan"
    p.write_text("\n".join(lines) + "\n")
    r = subprocess.run([*cmd, str(p)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 2
    err = r.stderr.strip().splitlines()
    assert len(err) == 1 and "rec.csv" in err[0] and "NaN" in err[0], r.stderr


def test_a_one_block_record_streamed_is_the_single_record_analysis(tmp_path):
    """Averaging over one block must reproduce the in-memory analysis of that block for every
    band, the pre-whitened ones included (the kurtogram-cpw band's SES was once averaged from
    the raw spectrum, which moved its evidence and p-values)."""
    n = 2**18
    x = _inner(n / FS + 0.01, seed=2)[:n]
    p = write_wav(tmp_path / "one.wav", x, FS, unit="m/s^2")
    cfg = StreamConfig(above_samples=2**16, block_samples=n)
    src = open_long(p, stream=cfg)
    streamed = analyze_blocks(src, "skf-6205", rpm=1797.0, stream=cfg).to_dict()
    single = analyze(read(p), "skf-6205", rpm=1797.0).to_dict()
    for doc in (streamed, single):  # the candidates' order is the stages', not a result
        doc["band"]["candidates"] = sorted(doc["band"]["candidates"], key=lambda b: b["method"])
    for key in ("band", "diagnosis", "evidence", "severity"):
        assert streamed[key] == single[key], key
    assert {e["band_method"] for e in single["evidence"]} >= {"kurtogram-cpw"}


def test_the_streamed_speed_profile_is_the_whole_record_s(tmp_path):
    from bearingdiag.dsp.speed import SpeedCurve
    from bearingdiag.sim.run import simulate

    r = simulate("skf-6205", 1797.0, "outer", duration_s=6.0, seed=21, rpm_profile="900:1800",
                 snr_db=-5.0)  # fmt: skip
    p = write_wav(tmp_path / "runup.wav", r.x, r.fs, unit="m/s^2")
    prof = r.truth["rpm_profile"]
    curve = SpeedCurve(np.asarray(prof["time_s"]), np.asarray(prof["rpm"]), "profile", 1.0, False)
    src = open_long(p, stream=CFG)
    res = analyze_blocks(src, "skf-6205", rpm_profile=curve, stream=CFG)
    sp = res.operating.speed_profile
    # the whole record runs 900 -> 1800 rpm; its middle block alone spans ~1240 -> 1460
    assert sp.min_rpm == pytest.approx(900.0, rel=0.01)
    assert sp.max_rpm == pytest.approx(1800.0, rel=0.01)
    assert sp.mean_rpm == pytest.approx(1350.0, rel=0.01)
    assert sp.curve.time_s[0] == pytest.approx(0.0) and sp.curve.time_s[-1] > 5.9


def test_batch_streams_a_long_recording(tmp_path):
    import yaml

    d = tmp_path / "fleet"
    d.mkdir()
    p = write_wav(d / "long.wav", _inner(6.0), FS, unit="m/s^2")
    write_sidecar(p.with_suffix(".yaml"), {"rpm": 1797.0, "bearing": "skf-6205"})
    cfg = tmp_path / "analysis.yaml"
    cfg.write_text(yaml.safe_dump({"stream": {"above_samples": 2**18, "block_samples": 2**17}}))
    out = tmp_path / "out"
    # --store: the asset history files the streamed result too (its identity from the head)
    cmd = [sys.executable, "-m", "bearingdiag", "batch", str(d), "--out", str(out), "--config",
           str(cfg), "--jobs", "1", "--store", f"sqlite:///{tmp_path / 'h.db'}"]  # fmt: skip
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert r.returncode in (0, 1), r.stderr  # 1: a fault was found
    doc = json.loads((out / "long.wav.json").read_text())
    assert doc["diagnosis"]["fault"] == "inner"
    assert any("long record" in w for w in doc["warnings"])
    assert len(doc["indicators"]["blocks"]) == 3
