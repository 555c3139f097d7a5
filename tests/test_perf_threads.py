"""The side work of one analysis (diagnose/_threads.py; issue 16): one second thread at most,
none when there is nothing to run beside, the caller's floating-point error handling on it,
and the arrays it shares with the calling thread read-only."""

from __future__ import annotations

import itertools
import threading

import numpy as np
import pytest

from bearingdiag.diagnose import _threads


def _inner_race_record():
    """An SKF 6205 inner-race fault at 1797 rpm (tests/synth.py), 2 s at 20 kHz."""
    from synth import impulse_train

    from bearingdiag.bearing.geometry import load_bearing
    from bearingdiag.bearing.kinematics import characteristic_frequencies
    from bearingdiag.io.recording import Recording

    b = load_bearing("skf-6205")
    f = characteristic_frequencies(b, 1797)
    x = impulse_train(f.bpfi_hz, 20_000.0, 2.0, f_mod=f.shaft_hz, snr_db=-5, seed=4)
    return Recording(x, 20_000.0, "m/s^2"), b


def _record_threads(monkeypatch) -> list[tuple[int, float, float]]:
    """(thread ident, start, end) of every piece of side work; the first piece is held 0.3 s
    so that a piece started beside it on another thread would overlap it."""
    import time

    seen: list[tuple[int, float, float]] = []
    started: list[float] = []
    real = _threads.SideThread._run

    def run(self, fn, args, err):
        t0 = time.monotonic()
        started.append(t0)
        if len(started) == 1:
            time.sleep(0.3)
        try:
            real(self, fn, args, err)
        finally:
            seen.append((threading.get_ident(), t0, time.monotonic()))

    monkeypatch.setattr(_threads.SideThread, "_run", run)
    return seen


def test_an_analysis_runs_its_side_work_on_one_second_thread(monkeypatch):
    """The indicators (beside the record's spectrum), the speed stage's drift search, the
    whitened bands, the other record-only stages and the plots' band-passed signal (the side
    pieces of the default configuration) run on one thread, not the caller's, one after the
    other (never two at once beside the caller: an analysis takes two cores at most); the
    lane's thread has ended when analyze returns."""
    from bearingdiag.diagnose import pipeline

    rec, b = _inner_race_record()
    before = threading.active_count()
    seen = _record_threads(monkeypatch)
    res = pipeline.analyze(rec, b, rpm=1797)
    assert res.fault == "inner"
    # the indicators, the spectrum of the plots' signal, the ISO zone, the drift search, the
    # four side bands (each queued there, and run there or, when the calling thread reached
    # it first, skipped there), the widest trend bands, the plots' signal
    assert len(seen) == 10
    assert threading.get_ident() not in {ident for ident, _, _ in seen}
    assert len({ident for ident, _, _ in seen}) == 1
    pieces = sorted(seen, key=lambda p: p[1])
    for (_, _, end), (_, start, _) in itertools.pairwise(pieces):
        assert start >= end  # each piece started after the one before had ended
    assert threading.active_count() == before


def test_no_side_thread_when_only_the_raw_kurtogram_band_is_asked(monkeypatch):
    """bands=("kurtogram",): nothing runs beside the raw kurtogram band, so the band stage
    starts no piece (only the record-only stages run on the second thread)."""
    from bearingdiag.diagnose import bands, pipeline

    rec, b = _inner_race_record()
    started = []
    real_either = bands.Either

    def spy(fn, *args):
        started.append(args[0])  # the band's name
        return real_either(fn, *args)

    monkeypatch.setattr(bands, "Either", spy)
    pipeline.analyze(rec, b, rpm=1797, bands=("kurtogram",))
    assert started == []
    pipeline.analyze(rec, b, rpm=1797)
    assert started == ["cpw", "targeted", "kurtogram-cpw", "kurtogram-low"]


def test_the_whitened_spectrum_is_computed_once_ahead_and_read_by_the_band_stage(monkeypatch):
    """The whitened spectrum computed ahead (bands.whitened_ahead: a Deferred piece of the
    calling thread, run where it waits for the speed stage's drift search) is the one the
    band stage's two whitened bands read: whiten runs once per analysis, on the record's
    spectrum, on the calling thread, and the bands are those of an analysis that computes it
    in the band stage (without the pipeline's prefetch)."""
    from bearingdiag.diagnose import bands, pipeline

    rec, b = _inner_race_record()
    calls = []
    real_whiten = bands.whiten

    def spy(spec):
        calls.append((spec.size, threading.get_ident()))
        return real_whiten(spec)

    monkeypatch.setattr(bands, "whiten", spy)
    ahead = pipeline.analyze(rec, b, rpm=1797)
    assert calls == [(rec.x.size // 2 + 1, threading.get_ident())]
    monkeypatch.setattr(pipeline, "whitened_ahead", lambda spec: _nothing())
    calls.clear()
    inside = pipeline.analyze(rec, b, rpm=1797)
    assert [size for size, _ in calls] == [rec.x.size // 2 + 1]  # in the band stage instead
    assert ahead.to_dict()["band"] == inside.to_dict()["band"]  # every candidate band
    assert ahead.to_dict()["evidence"] == inside.to_dict()["evidence"]


def _nothing():
    import contextlib

    return contextlib.nullcontext()


def test_once_computes_its_value_once_for_both_threads():
    """_threads.Once (the whitened kurtogram's input, asked for by the calling thread and by
    the second thread's piece): the first caller computes it, the other gets that array."""
    calls = []

    def fn():
        calls.append(threading.get_ident())
        return np.arange(5.0)

    once = _threads.Once(fn)
    got = []
    t = threading.Thread(target=lambda: got.append(once.get()))
    t.start()
    mine = once.get()
    t.join()
    assert len(calls) == 1 and got[0] is mine


def test_either_runs_where_it_is_reached_first():
    """An Either piece queued behind a busy lane is run by the caller when it asks first (and
    skipped on the lane's thread); one the lane started is waited for; the value and an
    exception are the caller's either way; a dropped piece never runs."""

    ran: list[tuple[str, int]] = []

    started, release = threading.Event(), threading.Event()

    def piece(name, hold=False):
        if hold:  # the lane's piece: say it runs, then keep the lane busy until released
            started.set()
            release.wait(10)
        ran.append((name, threading.get_ident()))
        if name == "bad":
            raise ValueError("bad piece")
        return name.upper()

    me = threading.get_ident()
    with _threads.side_lane():
        first = _threads.Either(piece, "first", True)  # the lane's thread takes it
        second = _threads.Either(piece, "second")  # queued behind it
        bad = _threads.Either(piece, "bad")
        dropped = _threads.Either(piece, "dropped")
        assert started.wait(10)  # the lane holds "first", however late its thread started
        assert second.result() == "SECOND"  # run here: the lane was busy
        with pytest.raises(ValueError, match="bad piece"):
            bad.result()
        dropped.join(run=False)
        release.set()
        assert first.result() == "FIRST"  # waited for
    where = dict(ran)
    assert where["second"] == me and where["bad"] == me and where["first"] != me
    assert "dropped" not in where and len(ran) == 3
    with _threads.inline_side_stages():
        assert _threads.Either(piece, "inline").result() == "INLINE"
    assert ran[-1] == ("inline", me)


@pytest.mark.parametrize("lane", [True, False])
def test_the_callers_errstate_holds_on_the_second_thread(lane):
    """np.errstate set by the caller holds where the piece runs (on a lane's thread or a
    thread of its own): on numpy < 2 errstate is thread-local, so it is passed, not inherited.
    1/0 in float64 then raises FloatingPointError there, and the caller gets it."""

    def divide():
        return np.geterr()["divide"], np.float64(1.0) / np.float64(0.0)

    with _threads.side_lane() if lane else _nothing():
        with np.errstate(divide="raise"):
            side = _threads.SideThread(divide)
            assert side._thread is not None or side._future is not None  # not inline
            with pytest.raises(FloatingPointError):
                side.result()
        with np.errstate(divide="ignore"):
            got = _threads.SideThread(divide).result()
    assert got[0] == "ignore" and got[1] == np.inf


class _nothing:
    def __enter__(self):
        return None

    def __exit__(self, *exc):
        return False


def test_an_in_place_write_into_the_shared_spectrum_raises():
    """prep.spectrum is read by both threads: writing into it fails loudly."""
    from bearingdiag.diagnose.prepare import prepare

    rec, _ = _inner_race_record()
    prep = prepare(rec)
    spec = prep.spectrum
    with pytest.raises(ValueError, match="read-only"):
        spec[0] = 0.0
    with pytest.raises(ValueError, match="read-only"):
        spec *= 2.0


def test_an_in_place_write_into_the_kurtogram_filter_responses_raises():
    """The cached filter responses (_Responses.half, and its complex64 copy) are read by both
    threads' kurtograms: writing into them fails loudly."""
    from bearingdiag.dsp._kurtogram_filters import _responses

    resp = _responses(2400)
    with pytest.raises(ValueError, match="read-only"):
        resp.half[0, 0] = 0.0
    with pytest.raises(ValueError, match="read-only"):
        resp._halves(np.complex64)[0, 0] = 0.0


def test_an_analysis_calls_no_threaded_dot_product_on_a_long_vector(monkeypatch):
    """numpy's BLAS splits a dot product of more than ~10⁴ elements over its own thread pool,
    whose worker then spins on a second core (~0.1 s of CPU after every call: the extra CPU of
    a serial batch) and whose sum depends on the number of cores: no stage of an analysis (nor
    a streamed record's pooled indicators) calls it. Fails on 4a2d5ab (dsp/indicators.py's
    kurtosis and skewness)."""
    from bearingdiag.diagnose import pipeline
    from bearingdiag.diagnose.streaming import _Pooled

    real_dot = np.dot
    long_calls: list[int] = []

    def dot(a, b, *args, **kwargs):
        size = max(np.size(a), np.size(b))
        if size > 10_000:
            long_calls.append(size)
        return real_dot(a, b, *args, **kwargs)

    monkeypatch.setattr(np, "dot", dot)
    rec, b = _inner_race_record()
    res = pipeline.analyze(rec, b, rpm=1797)
    assert res.fault == "inner"
    mom = _Pooled()
    mom.add(np.asarray(rec.x, float))
    assert long_calls == []


def test_a_deferred_piece_runs_at_the_callers_fill_point_only():
    """A Deferred piece of a lane runs at the first fill() on the thread that started it (once;
    not at a fill() of another thread), or at result() when no fill point came; its exception
    is raised by result(), where the caller reads it. Outside a lane fill() runs nothing."""
    calls: list[str] = []

    def piece(tag):
        calls.append(tag)
        if tag == "bad":
            raise ValueError("deferred failed")
        return tag

    with _threads.side_lane():
        a = _threads.Deferred(piece, "a")
        bad = _threads.Deferred(piece, "bad")
        # a fill() on the lane's thread (a side piece) is not the caller's: nothing runs there
        _threads.SideThread(_threads.fill).result()
        assert calls == []
        _threads.fill()
        assert calls == ["a", "bad"]
        _threads.fill()
        assert a.result() == "a" and calls == ["a", "bad"]  # run once
        with pytest.raises(ValueError, match="deferred failed"):
            bad.result()
        late = _threads.Deferred(piece, "late")
        assert late.result() == "late"  # no fill point: run at result()
    outside = _threads.Deferred(piece, "outside")
    _threads.fill()
    assert calls == ["a", "bad", "late"]
    assert outside.result() == "outside"


def test_the_trend_bands_in_two_parts_are_the_trend_of_all_bands():
    """The severity's trend bands are computed in two parts (the two widest beside the detection,
    the others at the speed stage's fill point): merged, they are the one call's result, band
    for band, in the configuration's order."""
    from bearingdiag.diagnose import pipeline
    from bearingdiag.diagnose.config import default_config
    from bearingdiag.diagnose.prepare import prepare
    from bearingdiag.diagnose.severity.content import envelope_trend_bands

    rec, _ = _inner_race_record()
    prep, opts = prepare(rec), default_config()
    bands_hz = pipeline._trend_bands(None, opts)
    assert len(bands_hz) == 4
    widest = pipeline._trend_part(bands_hz, prep.fs, widest=True)
    rest = pipeline._trend_part(bands_hz, prep.fs, widest=False)
    # at 20 kHz ENV4 (5-40 kHz) is cut at 10 kHz: ENV3 (0.5-10 kHz) is the widest, then ENV4
    assert list(widest) == ["ENV3", "ENV4"] and set(rest) == {"ENV1", "ENV2"}
    merged = pipeline._merged_trend(
        bands_hz, pipeline._trend(prep, opts, rest), pipeline._trend(prep, opts, widest)
    )
    one = envelope_trend_bands(prep.x, prep.fs, bands_hz, prep.spectrum)
    assert merged == one
    assert [eb.name for eb in merged.bands] == list(bands_hz)


def test_an_analysis_leaves_the_processs_allocator_alone(monkeypatch):
    """The library never changes process-wide state on its own (_memory.py; review22 finding
    6: from its second analysis on, analyze set glibc's malloc thresholds for the host
    program, which then kept its own freed memory too). No C library is even opened."""
    import ctypes

    from bearingdiag import _memory
    from bearingdiag.diagnose.pipeline import analyze
    from bearingdiag.io import Recording

    opened = []

    def no_libc(*args, **kwargs):
        opened.append(args)
        raise OSError("no C library in this test")

    monkeypatch.setattr(ctypes, "CDLL", no_libc)
    monkeypatch.setattr(_memory, "_ALLOCATOR_SET", False)
    for name in ("_ALLOCATOR_SET", "_ANALYSES"):  # the per-analysis counter it replaced
        monkeypatch.setattr(_threads, name, 0, raising=False)
    rng = np.random.default_rng(0)
    rec = Recording(x=rng.standard_normal(100_000), fs=50_000.0, unit="m/s^2")
    for _ in range(3):
        analyze(rec, "skf-6205", rpm=1797.0)
    assert opened == []


def test_keep_freed_memory_leaves_a_users_malloc_settings_alone(monkeypatch):
    from bearingdiag import _memory

    monkeypatch.setattr(_memory, "_ALLOCATOR_SET", False)
    monkeypatch.setenv("MALLOC_TRIM_THRESHOLD_", "131072")
    assert _memory.keep_freed_memory() is False
    assert _memory.keep_freed_memory() is False  # and only once


def test_the_record_in_hand_decides_a_batch_workers_allocator(monkeypatch):
    """A worker that analysed a short record (keep_freed_memory), then a long one
    (limit_heap_growth: 1 MiB), sets the short records' thresholds again for the next short
    one; before, the once-per-process flag left it at 1 MiB (review22 finding 6)."""
    import ctypes
    import types

    from bearingdiag import _memory

    set_to = []

    def mallopt(param, value):
        set_to.append((param, value))
        return 1

    libc = types.SimpleNamespace(gnu_get_libc_version=None, mallopt=mallopt)
    monkeypatch.setattr(ctypes, "CDLL", lambda *a, **k: libc)
    monkeypatch.setattr(_memory.sys, "platform", "linux")
    for k in _memory._MALLOC_ENV:
        monkeypatch.delenv(k, raising=False)
    monkeypatch.setattr(_memory, "_ALLOCATOR_SET", False)
    mmap = _memory.M_MMAP_THRESHOLD
    _memory.keep_freed_memory()
    _memory.limit_heap_growth()
    _memory.keep_freed_memory()
    assert [v for p, v in set_to if p == mmap] == [
        _memory.MMAP_THRESHOLD_BYTES,
        _memory.THRESHOLD_BYTES,
        _memory.MMAP_THRESHOLD_BYTES,
    ]
