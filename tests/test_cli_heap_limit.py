"""The CLI's C-allocator policy (bearingdiag/_memory.py, issue 16; review26 finding 14): the
1 MiB mmap threshold of :func:`limit_heap_growth` bounds a long record's heap, but on a short
one it made every fresh array its own mapping, faulted in page by page (~101 000 faults and
~0.2 s of system time for a 10 s, 50 kHz ``analyze --json`` against ~40 000 with glibc's
adaptive thresholds, for 1.06× against 1.12× the floor process's peak RSS). ``analyze`` now
applies it to a streamed record or one above ``LONG_RECORD_SAMPLES``, as a batch worker does;
the other commands keep it."""

from __future__ import annotations

import json
import types

import pytest

from bearingdiag import _memory


@pytest.fixture
def mallopt_calls(monkeypatch):
    """The ``mallopt`` calls of the process, recorded instead of made."""
    calls: list[tuple[int, int]] = []

    def mallopt(param: int, value: int) -> int:
        calls.append((param, value))
        return 1

    libc = types.SimpleNamespace(gnu_get_libc_version=None, mallopt=mallopt)
    monkeypatch.setattr(_memory, "_libc", lambda: libc)
    return calls


LIMIT = (_memory.M_MMAP_THRESHOLD, _memory.THRESHOLD_BYTES)


def test_the_heap_limit_is_for_streamed_and_long_records(mallopt_calls):
    """One rule for both applications: above LONG_RECORD_SAMPLES (21 s at 50 kHz) or streamed
    (None), the 1 MiB threshold; at or below it, nothing is set."""
    from bearingdiag.batch.task import LONG_RECORD_SAMPLES

    assert LONG_RECORD_SAMPLES == _memory.LONG_RECORD_SAMPLES
    assert _memory.limit_heap_growth_for(500_000) is False
    assert _memory.limit_heap_growth_for(_memory.LONG_RECORD_SAMPLES) is False
    assert mallopt_calls == []
    assert _memory.limit_heap_growth_for(_memory.LONG_RECORD_SAMPLES + 1) is True
    assert _memory.limit_heap_growth_for(None) is True
    assert mallopt_calls == [LIMIT, LIMIT]


def test_the_cli_analyze_of_a_short_record_keeps_the_adaptive_thresholds(
    mallopt_calls, tmp_path, capsys
):
    """A 3 s inner-race record through ``bearingdiag analyze``: no mallopt call (the old CLI
    fixed the threshold for every command before parsing it); ``freqs`` still fixes it."""
    from synth import impulse_train

    from bearingdiag.bearing.geometry import load_bearing
    from bearingdiag.bearing.kinematics import characteristic_frequencies
    from bearingdiag.cli import main
    from bearingdiag.diagnose import pipeline
    from bearingdiag.io import write_wav

    f = characteristic_frequencies(load_bearing("skf-6205"), 1797.0)
    x = impulse_train(f.bpfi_hz, 20_000.0, 3.0, f_mod=f.shaft_hz, snr_db=-5, seed=4)
    path = tmp_path / "rec.wav"
    write_wav(path, x, 20_000.0, unit="m/s^2")
    ahead = pipeline._AHEAD["on"]
    try:
        with pytest.raises(SystemExit) as end:
            main(["analyze", str(path), "-b", "skf-6205", "--rpm", "1797", "--json"])
    finally:
        pipeline.tables_ahead(ahead)  # process-wide: as before the CLI run
    assert end.value.code == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["diagnosis"]["fault"] == "inner"  # the record's fault, found as before
    assert mallopt_calls == []
    with pytest.raises(SystemExit) as end:
        main(["freqs", "-b", "skf-6205", "--rpm", "1797"])
    assert end.value.code == 0
    assert mallopt_calls == [LIMIT]
