"""Round trips: write with numpy / soundfile / scipy.io / h5py / nptdms, read back with read()."""

from __future__ import annotations

import numpy as np
import pytest

from bearingdiag.io import read, write_csv, write_sidecar, write_wav

FS = 25_600
N = 8192


@pytest.fixture(scope="module")
def signal() -> np.ndarray:
    rng = np.random.default_rng(20261213)
    t = np.arange(N) / FS
    return 3.7 * np.sin(2 * np.pi * 162.0 * t) + rng.normal(scale=2.0, size=N)  # exceeds ±1


# --- WAV / FLAC (soundfile) -------------------------------------------------------------------


@pytest.mark.parametrize("subtype", ["FLOAT", "DOUBLE"])
def test_float_wav_is_physical_and_exact(tmp_path, signal, subtype):
    import soundfile as sf

    p = tmp_path / "a.wav"
    sf.write(p, signal, FS, subtype=subtype)
    rec = read(p, unit="g")
    want = signal.astype(np.float32).astype(np.float64) if subtype == "FLOAT" else signal
    np.testing.assert_array_equal(rec.x, want)
    assert rec.fs == FS and rec.unit == "g" and rec.meta["provenance"]["unit"] == "given"
    assert np.max(np.abs(rec.x)) > 5.0  # never clipped or rescaled


@pytest.mark.parametrize(
    ("fmt", "subtype", "bits"),
    [
        ("WAV", "PCM_16", 16),
        ("WAV", "PCM_24", 24),
        ("WAV", "PCM_32", 32),
        ("FLAC", "PCM_16", 16),
        ("FLAC", "PCM_24", 24),
    ],
)
def test_integer_pcm_counts_and_sensitivity(tmp_path, signal, fmt, subtype, bits):
    import soundfile as sf

    full = 2 ** (bits - 1)
    codes = np.round(signal / 20.0 * (full - 1)).astype(np.int64)  # ±20 g full scale
    p = tmp_path / ("a." + fmt.lower())
    sf.write(p, (codes / full).astype(np.float64), FS, subtype=subtype, format=fmt)
    rec = read(p)
    np.testing.assert_array_equal(rec.x, codes.astype(np.float64))
    assert rec.unit == "counts" and any("unknown unit" in w for w in rec.meta["warnings"])
    # 100 mV/g with a 2 V full-scale ADC: full scale = 20 g.
    cal = read(p, sensitivity="100 mV/g @ 2 V")
    assert cal.unit == "g" and cal.meta["provenance"]["unit"] == "given"
    np.testing.assert_allclose(cal.x, codes * 20.0 / full, rtol=1e-12, atol=0)
    assert np.max(np.abs(cal.x - signal)) <= 20.0 / full  # within one LSB of the original
    ms2 = read(p, sensitivity=(100.0, 2.0), unit="m/s^2")
    np.testing.assert_allclose(ms2.x, cal.x * 9.80665, rtol=1e-12)


def test_multichannel_wav_reads_only_the_chosen_channel(tmp_path, signal):
    import soundfile as sf

    data = np.stack([signal, -signal, 2 * signal, signal + 1], axis=1)
    p = tmp_path / "four.wav"
    sf.write(p, data, FS, subtype="DOUBLE")
    for k in range(4):
        rec = read(p, channel=k, unit="g")
        np.testing.assert_array_equal(rec.x, data[:, k])
        assert rec.channel == str(k) and rec.meta["n_channels"] == 4
    assert read(p, channel="2", unit="g").channel == "2"
    default = read(p, unit="g")
    np.testing.assert_array_equal(default.x, data[:, 0])
    assert default.meta["provenance"]["channel"] == "default"
    assert "first" in default.meta["channel_choice"]
    # the three channels not analysed are not dropped unseen: the default choice is a warning
    said = [w for w in default.meta["warnings"] if "4 channels in the file" in w]
    assert len(said) == 1 and "--channel" in said[0]
    chosen = read(p, channel=1, unit="g")
    assert not any("channels in the file" in w for w in chosen.meta["warnings"])


def test_multichannel_wav_streams_blocks(tmp_path, signal, monkeypatch):
    import soundfile as sf

    import bearingdiag.io.wav as wavmod

    monkeypatch.setattr(wavmod, "BLOCK_FRAMES", 1000)  # not a divisor of N: a partial last block
    data = np.stack([signal, -signal], axis=1)
    p = tmp_path / "two.wav"
    sf.write(p, data, FS, subtype="DOUBLE")
    np.testing.assert_array_equal(read(p, channel=1, unit="g").x, -signal)


def test_write_wav_round_trip_keeps_unit_and_is_atomic(tmp_path, signal):
    p = tmp_path / "sim.wav"
    write_wav(p, signal, FS, unit="m/s^2")
    rec = read(p)
    np.testing.assert_array_equal(rec.x, signal.astype(np.float32))
    assert rec.unit == "m/s^2" and rec.meta["provenance"]["unit"] == "file"
    assert [q.name for q in tmp_path.iterdir()] == ["sim.wav"]  # no temp file left behind
    import soundfile as sf

    assert sf.info(p).subtype == "FLOAT"


def test_write_wav_is_deterministic(tmp_path, signal):
    a, b = tmp_path / "a.wav", tmp_path / "b.wav"
    write_wav(a, signal, FS)
    write_wav(b, signal, FS)
    assert a.read_bytes() == b.read_bytes()


def test_write_flac_pcm24(tmp_path, signal):
    p = tmp_path / "a.flac"
    write_wav(p, signal / 20.0, FS, subtype="PCM_24")
    rec = read(p, sensitivity="20 g FS")
    assert np.max(np.abs(rec.x - signal)) <= 20.0 / 2**23


def test_failed_write_leaves_old_file(tmp_path, signal):
    from bearingdiag.errors import ParameterError

    p = tmp_path / "keep.wav"
    write_wav(p, signal, FS)
    before = p.read_bytes()
    with pytest.raises(ParameterError):
        write_wav(p, signal * 10, FS, subtype="PCM_16")  # out of [-1, 1]
    with pytest.raises(ParameterError):
        write_wav(p, signal, 1000.5)
    assert p.read_bytes() == before and len(list(tmp_path.iterdir())) == 1


# --- CSV (numpy / our writer) -----------------------------------------------------------------


def test_numpy_savetxt_csv_with_time_column(tmp_path, signal):
    p = tmp_path / "a.csv"
    t = np.arange(N) / FS
    np.savetxt(
        p,
        np.column_stack([t, signal, -signal]),
        delimiter=",",
        header="time,x,y",
        comments="",
        fmt="%.17g",
    )
    rec = read(p, channel="y")
    np.testing.assert_array_equal(rec.x, -signal)
    assert rec.fs == FS and rec.meta["provenance"]["fs"] == "file"
    assert rec.meta["time_column"] == "time"


def test_write_csv_round_trip_exact(tmp_path, signal):
    p = tmp_path / "a.csv"
    write_csv(p, signal, FS, unit="g")
    rec = read(p)
    np.testing.assert_array_equal(rec.x, signal)
    assert rec.fs == FS and rec.unit == "g" and rec.channel == "x"


def test_write_csv_multichannel_without_time(tmp_path, signal):
    p = tmp_path / "b.csv"
    write_csv(
        p,
        np.stack([signal, 2 * signal], axis=1),
        FS,
        unit="m/s^2",
        time_column=False,
        channel_names=["de", "fe"],
    )
    rec = read(p, channel="fe")
    np.testing.assert_array_equal(rec.x, 2 * signal)
    assert rec.fs == FS and rec.unit == "m/s^2" and rec.meta["channels"] == ["de", "fe"]


def test_write_sidecar_then_read_uses_it(tmp_path, signal):
    p = tmp_path / "sim.wav"
    write_wav(p, signal, FS, unit="m/s^2")
    side = write_sidecar(
        p,
        {
            "fs": FS,
            "unit": "m/s^2",
            "rpm": np.float64(1797.0),
            "bearing": "skf-6205",
            "radial_load_n": 1000,
            "axial_load_n": 0.0,
            "clearance_um": np.int64(20),
            "asset_id": "bogie-3/axle-12",
            "truth": {"fault": "inner", "bpfi_hz": np.float32(162.1)},
        },
    )
    assert side == tmp_path / "sim.yaml"
    rec = read(p)
    m = rec.meta
    assert (m["rpm"], m["bearing"], m["radial_load_n"], m["clearance_um"]) == (
        1797.0,
        "skf-6205",
        1000.0,
        20.0,
    )
    assert m["asset_id"] == "bogie-3/axle-12" and m["truth"]["fault"] == "inner"
    assert m["provenance"]["rpm"] == "sidecar"
    assert m["sidecar"] == str(side)


# --- MAT v5 (scipy.io) and v7.3 (h5py) --------------------------------------------------------


def test_cwru_style_mat_v5(tmp_path, signal):
    import scipy.io as sio

    p = tmp_path / "105.mat"
    sio.savemat(
        p,
        {
            "X105_DE_time": signal[:, None],
            "X105_FE_time": (0.5 * signal)[:, None],
            "X105RPM": 1797.0,
        },
    )
    rec = read(p, fs=12000)
    np.testing.assert_array_equal(rec.x, signal)
    assert rec.channel == "DE" and rec.fs == 12000 and rec.unit == "g"
    assert rec.meta["rpm"] == 1797.0 and rec.meta["provenance"]["rpm"] == "file"
    fe = read(p, fs=12000, channel="FE")
    np.testing.assert_array_equal(fe.x, 0.5 * signal)


def test_mfpt_style_struct_mat_v5(tmp_path, signal):
    import scipy.io as sio

    p = tmp_path / "InnerRaceFault_vload_1.mat"
    sio.savemat(p, {"bearing": {"gs": signal[:, None], "sr": 48828, "rate": 25, "load": 50}})
    rec = read(p)
    np.testing.assert_array_equal(rec.x, signal)
    assert rec.fs == 48828 and rec.meta["rpm"] == 1500.0
    assert rec.meta["radial_load_n"] == pytest.approx(50 * 4.4482216152605)


def test_generic_mat_single_vector_and_fs(tmp_path, signal):
    import scipy.io as sio

    p = tmp_path / "g.mat"
    sio.savemat(p, {"acc": signal.astype(np.float32), "Fs": float(FS), "label": "run 3"})
    rec = read(p)
    np.testing.assert_array_equal(rec.x, signal.astype(np.float32))
    assert rec.fs == FS and rec.unit == "counts"


def _write_mat73(path, datasets):
    import h5py

    with h5py.File(path, "w", userblock_size=512) as f:
        for name, value in datasets.items():
            if isinstance(value, dict):
                g = f.create_group(name)
                g.attrs["MATLAB_class"] = np.bytes_("struct")
                for k, v in value.items():
                    d = g.create_dataset(k, data=np.atleast_2d(v))
                    d.attrs["MATLAB_class"] = np.bytes_("double")
            else:
                d = f.create_dataset(name, data=np.atleast_2d(value))  # MATLAB's 1×N layout
                d.attrs["MATLAB_class"] = np.bytes_("double")
    header = b"MATLAB 7.3 MAT-file, Platform: GLNXA64, Created on: test HDF5 schema 1.00 ."
    with open(path, "r+b") as fh:
        fh.write(header.ljust(116, b" ") + b"\x00" * 8 + b"\x00\x02IM")


def test_cwru_style_mat_v73(tmp_path, signal):
    p = tmp_path / "v73.mat"
    _write_mat73(p, {"X222_DE_time": signal, "X222RPM": 1796.0})
    rec = read(p, fs=12000)
    np.testing.assert_array_equal(rec.x, signal)
    assert rec.meta["rpm"] == 1796.0 and rec.meta["format"] == "mat73" and rec.channel == "DE"


def test_mfpt_style_struct_mat_v73(tmp_path, signal):
    p = tmp_path / "mfpt73.mat"
    _write_mat73(p, {"bearing": {"gs": signal, "sr": 48828.0, "rate": 25.0, "load": 270.0}})
    rec = read(p)
    np.testing.assert_array_equal(rec.x, signal)
    assert rec.fs == 48828 and rec.meta["rpm"] == 1500.0


# --- TDMS (nptdms) ----------------------------------------------------------------------------


def test_tdms_group_channel_fs_unit(tmp_path, signal):
    from nptdms import ChannelObject, GroupObject, RootObject, TdmsWriter

    p = tmp_path / "a.tdms"
    with TdmsWriter(str(p)) as w:
        w.write_segment(
            [
                RootObject({}),
                GroupObject("vib"),
                ChannelObject(
                    "vib",
                    "axle12",
                    signal,
                    properties={"wf_increment": 1 / FS, "unit_string": "m/s^2"},
                ),
                ChannelObject(
                    "vib",
                    "axle13",
                    signal.astype(np.float32) * 2,
                    properties={"wf_increment": 1 / FS, "unit_string": "g"},
                ),
            ]
        )
    rec = read(p)
    np.testing.assert_array_equal(rec.x, signal)
    assert rec.fs == FS and rec.unit == "m/s^2" and rec.channel == "vib/axle12"
    other = read(p, channel="vib/axle13")
    np.testing.assert_array_equal(other.x, signal.astype(np.float32) * 2)
    assert other.unit == "g"
    assert read(p, channel="axle13").channel == "vib/axle13"
    assert read(p, channel=1).channel == "vib/axle13"


def test_multichannel_wav_memory_is_one_channel(tmp_path):
    import tracemalloc

    import soundfile as sf

    n, ch = 200_000, 8
    data = np.random.default_rng(1).normal(size=(n, ch)).astype(np.float32)
    p = tmp_path / "eight.wav"
    sf.write(p, data, FS, subtype="FLOAT")
    read(p, channel=5, unit="g")  # warm imports
    tracemalloc.start()
    try:
        rec = read(p, channel=5, unit="g")
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    np.testing.assert_array_equal(rec.x, data[:, 5])
    block = 65536 * ch * 8
    assert peak <= 1.5 * n * 8 + block, f"peak {peak / (n * 8):.2f}x one channel"  # not 8x


def test_content_wins_over_suffix_and_text_without_suffix(tmp_path, signal):
    import soundfile as sf

    flac_named_wav = tmp_path / "really_flac.wav"
    sf.write(flac_named_wav, signal / 20, FS, subtype="PCM_16", format="FLAC")
    rec = read(flac_named_wav, sensitivity="20 g FS")
    assert rec.meta["format"] == "flac"
    assert np.max(np.abs(rec.x - signal)) <= 20 / 2**15
    bare = tmp_path / "LOG0001"
    bare.write_text("# fs_hz: 25600\nacc [g]\n" + "\n".join(repr(v) for v in signal.tolist()))
    text = read(bare)
    assert text.meta["format"] == "csv" and text.unit == "g"
    np.testing.assert_array_equal(text.x, signal)


def test_unexpected_parser_exception_becomes_input_error(tmp_path, monkeypatch, signal):
    import bearingdiag.io.wav as wavmod
    from bearingdiag.errors import InputError

    p = tmp_path / "boom.wav"
    write_wav(p, signal, FS)

    def explode(ctx):
        raise KeyError("internal parser state")

    monkeypatch.setattr(wavmod, "read", explode)
    with pytest.raises(InputError, match=r"boom\.wav: cannot read \(KeyError"):
        read(p)


@pytest.mark.parametrize("subtype", ["PCM_16", "PCM_24", "PCM_32", "DOUBLE"])
def test_multichannel_block_path_is_exact(tmp_path, subtype):
    import soundfile as sf

    bits = {"PCM_16": 16, "PCM_24": 24, "PCM_32": 32, "DOUBLE": 0}[subtype]
    rng = np.random.default_rng(5)
    if bits:
        full = 2 ** (bits - 1)
        codes = rng.integers(-full, full, size=(70_000, 3))
        data = codes / full
    else:
        data = rng.normal(size=(70_000, 3)) * 7
    p = tmp_path / "three.wav"
    sf.write(p, data, FS, subtype=subtype)
    rec = read(p, channel=2, unit="g")
    want = codes[:, 2].astype(np.float64) if bits else data[:, 2]
    np.testing.assert_array_equal(rec.x, want)
