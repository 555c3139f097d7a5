"""The raw kurtogram's filter tables built ahead on the second thread (diagnose/pipeline.py,
``tables_ahead``; issue 16, the first call): they are the tables the raw kurtogram then
reads, the analysis' values do not change, the CLI's ``analyze`` asks for them and a library
caller does not unless it says so."""

from __future__ import annotations

import pytest

from bearingdiag.diagnose import pipeline


@pytest.fixture
def fresh_tables(monkeypatch):
    """Empty caches of the kurtogram's filter tables and of what was built ahead, and the
    switch restored after the test (it is process-wide)."""
    from bearingdiag.dsp import _kurtogram_filters

    _kurtogram_filters._responses_cached.cache_clear()
    monkeypatch.setattr(pipeline, "_TABLES_AHEAD", set())
    monkeypatch.setitem(pipeline._AHEAD, "on", False)
    yield
    _kurtogram_filters._responses_cached.cache_clear()


def _record(fs: float, duration_s: float, rpm: float):
    """An SKF 6205 inner-race fault (tests/synth.py) at ``rpm``."""
    from synth import impulse_train

    from bearingdiag.bearing.geometry import load_bearing
    from bearingdiag.bearing.kinematics import characteristic_frequencies
    from bearingdiag.io.recording import Recording

    b = load_bearing("skf-6205")
    f = characteristic_frequencies(b, rpm)
    x = impulse_train(f.bpfi_hz, fs, duration_s, f_mod=f.shaft_hz, snr_db=-5, seed=4)
    return Recording(x, fs, "m/s^2"), b


def _spy(monkeypatch) -> tuple[list[int], list[int]]:
    """(tree lengths built ahead, tree lengths every kurtogram asked tables for)."""
    from bearingdiag.dsp import kurtogram

    ahead: list[int] = []
    asked: list[int] = []
    real_ahead, real_responses = pipeline._kurtogram_tables, kurtogram._responses

    def built(n: int) -> None:
        ahead.append(n)
        real_ahead(n)

    def responses(n: int, *args):
        asked.append(n)
        return real_responses(n, *args)

    monkeypatch.setattr(pipeline, "_kurtogram_tables", built)
    monkeypatch.setattr(kurtogram, "_responses", responses)
    return ahead, asked


@pytest.mark.parametrize(
    ("fs", "duration_s", "rpm", "nlevel"),
    [(50_000.0, 6.0, 1797.0, None), (12_000.0, 10.0, 1797.0, None), (48_000.0, 3.0, 600.0, None),
     (50_000.0, 6.0, 1797.0, 4)],
)  # fmt: skip
def test_the_tables_built_ahead_are_those_the_raw_kurtogram_reads(
    fresh_tables, monkeypatch, fs, duration_s, rpm, nlevel
):
    """With the raw kurtogram the only band, the one tree length built ahead is the one its
    kurtogram asks for (its input's length and depth: the first ``kurtogram_max_samples``
    samples, the depth at the highest fault frequency at the given speed, or ``nlevel``);
    a second analysis of the same record builds nothing ahead (the tables are cached)."""
    pipeline.tables_ahead()
    rec, b = _record(fs, duration_s, rpm)
    ahead, asked = _spy(monkeypatch)
    pipeline.analyze(rec, b, rpm=rpm, bands=("kurtogram",), nlevel=nlevel)
    assert len(ahead) == 1
    assert asked == ahead
    pipeline.analyze(rec, b, rpm=rpm, bands=("kurtogram",), nlevel=nlevel)
    assert len(ahead) == 1 and asked == ahead * 2


def test_the_analysis_is_the_same_with_the_tables_built_ahead(fresh_tables):
    """The same tables, so the same result: the JSON document (timings aside) of a first
    analysis with the tables built ahead equals that of a first analysis without."""
    from bearingdiag.dsp import _kurtogram_filters

    rec, b = _record(50_000.0, 6.0, 1797.0)
    plain = pipeline.analyze(rec, b, rpm=1797.0).to_dict(timings=False)
    _kurtogram_filters._responses_cached.cache_clear()
    pipeline.tables_ahead()
    ahead = pipeline.analyze(rec, b, rpm=1797.0).to_dict(timings=False)
    assert pipeline._TABLES_AHEAD  # they were built ahead
    assert ahead == plain


def test_a_library_caller_builds_no_tables_ahead_unless_asked(fresh_tables, monkeypatch):
    """Off by default: a caller analysing records in a loop keeps the tables where the
    kurtogram builds them (docs/architecture.md, "Two cores, one process")."""
    rec, b = _record(50_000.0, 6.0, 1797.0)
    ahead, asked = _spy(monkeypatch)
    pipeline.analyze(rec, b, rpm=1797.0, bands=("kurtogram",))
    assert ahead == [] and len(asked) == 1


def test_the_cli_analyze_builds_the_tables_ahead(fresh_tables, tmp_path, capsys):
    """``bearingdiag analyze`` analyses one record per process: it asks for the tables ahead."""
    from bearingdiag.cli import main
    from bearingdiag.io import write_wav

    rec, _ = _record(20_000.0, 3.0, 1797.0)
    path = tmp_path / "rec.wav"
    write_wav(path, rec.x, rec.fs, unit="m/s^2")
    with pytest.raises(SystemExit) as end:
        main(["analyze", str(path), "-b", "skf-6205", "--rpm", "1797", "--json"])
    assert end.value.code == 0
    assert pipeline._AHEAD["on"] and pipeline._TABLES_AHEAD
