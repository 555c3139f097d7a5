"""Long recordings analysed block-wise (issue 16): same verdict as the record's own content,
pooled indicators equal to the whole record's, and the reader's scaling and units kept."""

from __future__ import annotations

import numpy as np
import pytest
from synth import impulse_train, noise

from bearingdiag.bearing.geometry import load_bearing
from bearingdiag.bearing.kinematics import characteristic_frequencies
from bearingdiag.diagnose.streaming import StreamConfig, analyze_blocks, open_long
from bearingdiag.dsp.indicators import indicators
from bearingdiag.io import read, write_sidecar, write_wav

FS = 50_000.0
# small blocks so the tests run fast: 2.6 s blocks, streaming from 5.2 s on
CFG = StreamConfig(above_samples=2**18, block_samples=2**17)


def _inner(duration_s: float) -> np.ndarray:
    f = characteristic_frequencies(load_bearing("skf-6205"), 1797)
    return impulse_train(f.bpfi_hz, FS, duration_s, f_mod=f.shaft_hz, snr_db=-10, seed=3)


def test_short_record_takes_the_in_memory_path(tmp_path):
    p = write_wav(tmp_path / "short.wav", _inner(2.0), FS, unit="m/s^2")
    assert open_long(p, stream=CFG) is None  # 1e5 samples ≤ 2^18: read whole, as before
    assert open_long(tmp_path / "missing.wav", stream=CFG) is None  # read() names the problem


def test_streamed_inner_fault_is_found_with_the_whole_length_reported(tmp_path):
    x = _inner(12.0)
    p = write_wav(tmp_path / "long.wav", x, FS, unit="m/s^2")
    src = open_long(p, stream=CFG)
    assert src is not None and src.frames == x.size
    res = analyze_blocks(src, "skf-6205", rpm=1797.0, stream=CFG)
    assert res.fault == "inner"  # the simulated truth
    assert res.source.n_samples == x.size
    assert res.source.duration_s == pytest.approx(12.0)
    blocks = res.indicators.blocks
    # 600 000 samples in blocks of 131 072: 4 whole ones and a last one ending at the end
    assert len(blocks) == 5
    assert blocks[-1].start_s == pytest.approx((x.size - 2**17) / FS)
    assert any("long record" in w for w in res.warnings)


def test_streamed_noise_stays_healthy(tmp_path):
    p = write_wav(tmp_path / "noise.wav", noise(FS, 8.0, seed=5), FS, unit="m/s^2")
    res = analyze_blocks(open_long(p, stream=CFG), "skf-6205", rpm=1797.0, stream=CFG)
    assert res.fault == "none"


def test_a_dropout_anywhere_in_a_streamed_record_is_said_as_read_says_it(tmp_path):
    """A lost link of 0.4 s across the edge of the 2nd and 3rd blocks (the representative
    block is another): the whole record's warning, the one read() gives the same samples."""
    x = noise(FS, 8.0, seed=6)
    x[2**18 - 8000 : 2**18 + 12_000] = 0.0
    p = write_wav(tmp_path / "drop.wav", x, FS, unit="m/s^2")
    res = analyze_blocks(open_long(p, stream=CFG), "skf-6205", rpm=1797.0, stream=CFG)
    said = [w for w in res.warnings if w.startswith("dropout")]
    assert said == [w for w in read(p).meta["warnings"] if w.startswith("dropout")]
    assert len(said) == 1 and "20000 samples (0.4 s)" in said[0]


def test_a_dropout_over_the_middle_block_takes_the_bands_from_a_live_one(tmp_path):
    """A lost link over the record's middle: the record is not constant, so it is analysed,
    its speed and bands chosen on the nearest block that carries vibration (not refused as a
    dead channel, nor analysed on the dead block)."""
    x = _inner(12.0)
    x[200_000:400_000] = 0.0  # over the whole middle block (samples 234464..365536)
    p = write_wav(tmp_path / "midrop.wav", x, FS, unit="m/s^2")
    res = analyze_blocks(open_long(p, stream=CFG), "skf-6205", rpm=1797.0, stream=CFG)
    assert res.fault == "inner"  # the simulated truth, read on the live blocks
    assert any(w.startswith("dropout") for w in res.warnings)
    (note,) = [w for w in res.warnings if w.startswith("long record")]
    assert "from the block at 4.7 s" not in note  # the middle block's start, 234464 / FS


def test_pooled_indicators_are_those_of_the_whole_record(tmp_path):
    x = _inner(6.0)
    p = write_wav(tmp_path / "long.wav", x, FS, unit="m/s^2")
    src = open_long(p, stream=CFG)
    res = analyze_blocks(src, "skf-6205", rpm=1797.0, stream=CFG)
    # the pooled moments over the blocks (each block mean-removed, the overlap of the last
    # block counted once) against indicators() of those same samples in one array
    b = 2**17
    starts = [*range(0, x.size - b + 1, b)]
    parts = [src.read(s, b) for s in starts]
    parts = [q - q.mean() for q in parts]
    last = src.read(x.size - b, b)
    last = last - last.mean()
    parts.append(last[starts[-1] + b - (x.size - b) :])
    whole = indicators(np.concatenate(parts), FS)
    ind = res.indicators
    assert ind.rms_m_s2 == pytest.approx(whole.rms, rel=1e-9)
    assert ind.peak_m_s2 == pytest.approx(whole.peak, rel=1e-9)
    for k in ("crest_factor", "kurtosis", "skewness"):
        assert getattr(ind, k) == pytest.approx(getattr(whole, k), rel=1e-9, abs=1e-12), k
    for k in ("shape_factor", "impulse_factor", "zero_crossing_rate_hz"):  # sums of |x|, signs
        assert getattr(ind, k) == pytest.approx(getattr(whole, k), rel=1e-3), k
    assert ind.n_samples == x.size
    assert len(res.to_dict()["indicators"]["blocks"]) == 3


def test_block_reader_scales_integer_pcm_like_read(tmp_path):
    x = 0.5 * _inner(6.0) / np.max(np.abs(_inner(6.0)))
    p = write_wav(tmp_path / "pcm.wav", x, FS, unit="counts", subtype="PCM_16")
    write_sidecar(tmp_path / "pcm.yaml", {"sensitivity": "100 mV/g @ 5 V", "unit": "g"})
    whole = read(p)
    src = open_long(p, stream=CFG)
    assert src.head.unit == whole.unit == "g"
    np.testing.assert_allclose(src.read(1000, 5000), whole.x[1000:6000], rtol=1e-12)


def test_the_analysis_configuration_sets_when_the_cli_streams(tmp_path):
    """The stream knobs live in the one AnalysisConfig (issue 13): a configuration whose
    ``stream.above_samples`` is below the record's length sends ``analyze`` down the
    block-wise path, which says so; the shipped defaults read the same 6 s record whole."""
    import json
    import subprocess
    import sys

    import yaml

    p = write_wav(tmp_path / "rec.wav", _inner(6.0), FS, unit="m/s^2")
    write_sidecar(p.with_suffix(".yaml"), {"fs": FS, "unit": "m/s^2", "rpm": 1797.0})
    cfg = tmp_path / "analysis.yaml"
    cfg.write_text(yaml.safe_dump({"stream": {"above_samples": 2**18, "block_samples": 2**17}}))
    base = [sys.executable, "-m", "bearingdiag", "analyze", str(p), "-b", "skf-6205", "--json"]
    runs = {}
    for name, extra in (("default", []), ("streamed", ["--config", str(cfg)])):
        r = subprocess.run(base + extra, capture_output=True, text=True, timeout=120)
        assert r.returncode == 0, r.stderr
        runs[name] = json.loads(r.stdout)
    assert not any("long record" in w for w in runs["default"]["warnings"])
    assert any("long record" in w for w in runs["streamed"]["warnings"])
    assert runs["streamed"]["diagnosis"]["fault"] == "inner"  # the simulated truth


def test_a_bad_sensitivity_fails_as_read_does_on_the_block_path(tmp_path):
    """The block reader shares read()'s argument checks: a sensitivity that does not parse is
    a one-line ParameterError naming the file on both paths, not a bare ValueError."""
    from bearingdiag.errors import ParameterError
    from bearingdiag.io.blocks import open_blocks

    p = write_wav(tmp_path / "rec.wav", _inner(1.0), FS, unit="m/s^2")
    with pytest.raises(ParameterError, match=r"rec\.wav") as e_read:
        read(p, sensitivity="banana")
    with pytest.raises(ParameterError, match=r"rec\.wav") as e_blocks:
        open_blocks(p, head_samples=2**12, sensitivity="banana")
    assert str(e_blocks.value) == str(e_read.value)
