"""``read(..., tacho=)``: the tacho channel comes from the vibration channel's own pass over a
WAV or CSV file, and is exactly what a read of that channel alone (as raw counts) gives."""

from __future__ import annotations

import numpy as np
import pytest

from bearingdiag.errors import InputError, ParameterError
from bearingdiag.io import read

FS = 10_000
N = 4096


def _signals() -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(16)
    x = rng.normal(scale=2.0, size=N)
    ph = (np.arange(N) / FS * 25.0) % 1  # 25 pulses per second, 30 % duty
    return x, np.where(ph < 0.3, 5.0, 0.0)


def _count(monkeypatch, module, name):
    calls = []
    orig = getattr(module, name)

    def counted(*args, **kwargs):
        calls.append(1)
        return orig(*args, **kwargs)

    monkeypatch.setattr(module, name, counted)
    return calls


def _same_as_alone(rec, path, tacho, **kw):
    alone = read(path, channel=tacho, unit="counts", **kw)
    np.testing.assert_array_equal(rec.tacho, alone.x)
    assert rec.meta["tacho_channel"] == alone.channel


@pytest.mark.parametrize("subtype", ["FLOAT", "PCM_16"])
def test_wav_tacho_read_in_the_same_pass(tmp_path, monkeypatch, subtype):
    import soundfile as sf

    from bearingdiag.io import wav

    x, t = _signals()
    p = tmp_path / "two.wav"
    scale = 8.0 if subtype == "PCM_16" else 1.0
    sf.write(p, np.column_stack([x, t]) / scale, FS, subtype=subtype)
    calls = _count(monkeypatch, wav, "read")
    rec = read(p, channel=0, unit="g", tacho=1, **({"sensitivity": "50 g FS"} if scale > 1 else {}))
    assert len(calls) == 1  # one pass over the file for both channels
    _same_as_alone(rec, p, 1)
    assert rec.tacho.max() > 0 and rec.x.std() > 0


def test_csv_tacho_parsed_in_the_same_pass(tmp_path, monkeypatch):
    from bearingdiag.io import csv

    x, t = _signals()
    p = tmp_path / "run.csv"
    time = np.arange(N) / FS
    np.savetxt(p, np.column_stack([time, x, t]), delimiter=",", fmt="%.9g",
               header="time,acc [g],tacho [V]", comments="")  # fmt: skip
    calls = _count(monkeypatch, csv, "_parse")
    rec = read(p, channel="acc", tacho="tacho [V]")
    assert len(calls) == 1  # one parse of the text for both columns
    _same_as_alone(rec, p, "tacho [V]")
    assert rec.fs == pytest.approx(FS) and rec.unit == "g"
    np.testing.assert_allclose(rec.tacho, t)


def test_bad_tacho_selections_keep_their_one_line_messages(tmp_path):
    import soundfile as sf

    x, t = _signals()
    p = tmp_path / "two.wav"
    sf.write(p, np.column_stack([x, t]), FS, subtype="FLOAT")
    with pytest.raises(ParameterError, match=r"two\.wav: no channel 7 "):
        read(p, channel=0, tacho=7)
    with pytest.raises(ParameterError, match="is the vibration channel"):
        read(p, channel=0, tacho=0)
    with pytest.raises(ParameterError, match="index must be >= 0"):
        read(p, channel=0, tacho=-1)
    c = tmp_path / "run.csv"
    np.savetxt(c, np.column_stack([np.arange(N) / FS, x]), delimiter=",", fmt="%.9g",
               header="time,acc", comments="")  # fmt: skip
    with pytest.raises(ParameterError, match="is the time column"):
        read(c, channel="acc", tacho="time")
    bad = tmp_path / "nan.csv"
    tn = t.copy()
    tn[100] = np.nan
    np.savetxt(bad, np.column_stack([x, tn]), delimiter=",", fmt="%.9g",
               header="acc,tacho", comments="")  # fmt: skip
    with pytest.raises(InputError, match=r"nan\.csv"):
        read(bad, channel="acc", tacho="tacho", fs=FS)
