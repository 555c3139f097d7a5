"""Work of one analysis on a second core: :class:`SideThread` and where it runs inline.

An analysis holds independent pieces of work — the indicators beside the record's spectrum,
the speed's drift search beside its frame check, the pre-whitened, targeted and low candidate
bands beside the raw one, the ISO zone and the widest trend bands beside the detection, and
:class:`Deferred` pieces (the other trend bands) run where the calling thread would wait
(:func:`fill`). numpy and scipy.fft release the GIL, so on a second core
they run at the same time, with the same values (each piece is the same code on the same
inputs; no sum is split between threads). One analysis takes one second thread at most
(:func:`side_lane`): its pieces queue there, in the order they are started, so an analysis
runs on two cores, never more. Where a second core is not the analysis' to take —
a worker process of a pool (batch, Dask), a thread other than the main one (a thread pool's
worker: its siblings share the cores already), a serial batch (:func:`inline_side_stages`:
``--jobs 1`` asks for one core) — every piece runs inline, in turn (issue 16).

No stage calls a threaded BLAS routine either: numpy's OpenBLAS splits a dot product of more
than ~10⁴ elements over its own thread pool, whose worker then spins ~0.1 s of a second core
after the call (it was the time-domain kurtosis: 36 ms of another thread's CPU per analysis at
load 6, the extra CPU of a serial batch), so long sums of products use ``numpy.einsum``
(tests/test_perf_threads.py). Batch workers are started with that pool (and OpenMP's, MKL's,
numba's) at one thread (:mod:`bearingdiag.batch.backends`): ``--jobs N`` means N cores.
"""

from __future__ import annotations

import contextlib
import contextvars
import sys
import threading
from collections.abc import Callable, Iterator
from concurrent.futures import Future, ThreadPoolExecutor
from typing import Any

import numpy as np

_INLINE: contextvars.ContextVar[bool] = contextvars.ContextVar("bearingdiag_inline", default=False)
_LANE: contextvars.ContextVar[ThreadPoolExecutor | None] = contextvars.ContextVar(
    "bearingdiag_side_lane", default=None
)
#: the calling thread's deferred pieces of the current lane (:class:`Deferred`) and that
#: thread's ident: :func:`fill` runs them there only
_FILL: contextvars.ContextVar[tuple[int, list[Deferred]] | None] = contextvars.ContextVar(
    "bearingdiag_fill", default=None
)


class SideThread:
    """``fn(*args)`` on a second thread, its result (or exception) on :meth:`result`.

    Runs inline where :func:`run_inline` says so, and where threads cannot start. Within
    :func:`side_lane` it queues on the lane's one thread (behind the pieces started before
    it); elsewhere it starts a thread of its own. It runs in a copy of the caller's context
    (context variables hold there) under the caller's ``np.errstate`` (``np.geterr()`` taken
    here and set there: on numpy < 2 errstate is thread-local, not a context variable). A
    caller that leaves early (an exception) calls :meth:`join` first, so that the piece is not
    left running beside the caller's next work."""

    def __init__(self, fn: Callable[..., Any], *args: Any) -> None:
        self._out: Any = None
        self._err: BaseException | None = None
        self._thread: threading.Thread | None = None
        self._future: Future[None] | None = None
        if not run_inline():
            ctx = contextvars.copy_context()
            call = (self._run, fn, args, np.geterr())
            lane = _LANE.get()
            try:
                if lane is not None:
                    self._future = lane.submit(ctx.run, *call)
                else:
                    self._thread = threading.Thread(target=ctx.run, args=call, daemon=True)
                    self._thread.start()
                return
            except RuntimeError:  # no thread can start (interpreter shutting down, limits)
                self._thread = self._future = None
        self._run(fn, args, None)

    def _run(
        self, fn: Callable[..., Any], args: tuple[Any, ...], err: dict[str, str] | None
    ) -> None:
        try:
            if err is None:
                self._out = fn(*args)
            else:
                with np.errstate(**err):
                    self._out = fn(*args)
        except BaseException as exc:  # re-raised in the caller's thread by result()
            self._err = exc

    def join(self) -> None:
        """Wait for the piece, if it runs on another thread, to end."""
        if self._thread is not None:
            self._thread.join()
        if self._future is not None:
            self._future.result()  # _run keeps fn's exception: none is raised here

    def result(self) -> Any:
        """``fn(*args)``'s value, once the thread has ended; its exception is raised here."""
        self.join()
        if self._err is not None:
            raise self._err
        return self._out


class Deferred:
    """``fn(*args)`` on the calling thread, at its first :func:`fill` point or, at the latest,
    at :meth:`result`.

    For work that may run at any time before its result is needed: a fill point is where the
    calling thread would otherwise wait for a :class:`SideThread` (the drift search of the
    speed stage: diagnose/speed_drift_search.py), so the piece takes that thread's idle time
    instead of a later stage's. Within :func:`side_lane` it is registered for the lane's
    :func:`fill` points; elsewhere it runs at :meth:`result`. The same code on the same
    inputs, so the same values wherever it runs."""

    def __init__(self, fn: Callable[..., Any], *args: Any) -> None:
        self._fn: Callable[..., Any] | None = fn
        self._args = args
        self._out: Any = None
        self._err: BaseException | None = None
        fill_list = _FILL.get()
        if fill_list is not None and fill_list[0] == threading.get_ident():
            fill_list[1].append(self)

    def run(self) -> None:
        """Compute the piece now (once; its exception is kept for :meth:`result`)."""
        fn, self._fn = self._fn, None
        if fn is None:
            return
        try:
            self._out = fn(*self._args)
        except Exception as exc:  # re-raised by result(), where the caller reads it
            self._err = exc
        finally:
            self._args = ()

    def result(self) -> Any:
        """``fn(*args)``'s value (computed now if no fill point ran it); its exception is
        raised here."""
        self.run()
        if self._err is not None:
            raise self._err
        return self._out


class Either:
    """``fn(*args)`` on the lane's second thread or on the calling thread, whichever reaches
    it first.

    Queued on the lane as a :class:`SideThread` is; the caller's :meth:`result` runs it here
    when the lane's thread has not started it yet (it is then skipped there), and waits for
    it otherwise. So pieces the caller would wait for are taken by the first free thread:
    the caller, done with its own share, takes the last queued pieces while the lane's
    thread works through the first ones (greedy list scheduling; issue 16). The same code on
    the same inputs wherever it runs, so the same values; pieces that share an input must
    not modify it (they may run at the same time). Where :func:`run_inline` says so, or
    outside a lane, it runs at :meth:`result` (or :meth:`join`: then its value is dropped)."""

    def __init__(self, fn: Callable[..., Any], *args: Any) -> None:
        self._fn: Callable[..., Any] | None = fn
        self._args = args
        self._out: Any = None
        self._err: BaseException | None = None
        self._lock = threading.Lock()
        self._claimed = False
        self._side: SideThread | None = None
        if not run_inline() and _LANE.get() is not None:
            self._side = SideThread(self._from_lane)

    def _claim(self) -> bool:
        with self._lock:
            if self._claimed:
                return False
            self._claimed = True
            return True

    def _execute(self) -> None:
        fn, args = self._fn, self._args
        self._fn, self._args = None, ()
        try:
            self._out = fn(*args)
        except BaseException as exc:  # re-raised by result(), in the caller's thread
            self._err = exc

    def _from_lane(self) -> None:
        if self._claim():
            self._execute()

    def join(self, run: bool = True) -> None:
        """Run the piece here if no thread has started it (with ``run``; else it is dropped:
        a caller that leaves early), or wait for the lane's thread to end it."""
        if self._claim():
            if run:
                self._execute()
            else:
                self._fn, self._args = None, ()
        elif self._side is not None:
            self._side.join()

    def result(self) -> Any:
        """``fn(*args)``'s value (computed here if no thread had started it); its exception
        is raised here."""
        self.join()
        if self._err is not None:
            raise self._err
        return self._out


class Once:
    """``fn()``, computed by the first thread that asks (the other waits for it) and only
    read then: the same code on the same inputs wherever it runs, so the same values."""

    def __init__(self, fn: Callable[[], Any]) -> None:
        self._fn: Callable[[], Any] | None = fn
        self._out: Any = None
        self._lock = threading.Lock()

    def get(self) -> Any:
        """``fn()``'s value (computed now if no thread has yet)."""
        with self._lock:
            if self._fn is not None:
                self._out, self._fn = self._fn(), None
            return self._out


def fill() -> None:
    """Run the :class:`Deferred` pieces of the current lane not run yet, when called on the
    thread that started them (elsewhere, and outside a lane, nothing)."""
    fill_list = _FILL.get()
    if fill_list is None or fill_list[0] != threading.get_ident():
        return
    pending, fill_list[1][:] = list(fill_list[1]), []
    for d in pending:
        d.run()


@contextlib.contextmanager
def side_lane() -> Iterator[None]:
    """Within this block (one analysis) every :class:`SideThread` started on this thread
    queues on one second thread, started at the first piece and ended when the block ends
    (after its last piece): an analysis takes two cores at most. Where :func:`run_inline`
    says so, or inside another lane, nothing changes (the pieces run inline, or on the outer
    lane)."""
    if run_inline() or _LANE.get() is not None:
        yield
        return
    pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="bearingdiag-side")
    token = _LANE.set(pool)
    token_fill = _FILL.set((threading.get_ident(), []))
    try:
        yield
    finally:
        _FILL.reset(token_fill)
        _LANE.reset(token)
        pool.shutdown(wait=True)


@contextlib.contextmanager
def inline_side_stages() -> Iterator[None]:
    """Within this block every analysis runs all its work inline, on the calling thread (a
    serial batch: ``--jobs 1`` asks for one core)."""
    token = _INLINE.set(True)
    try:
        yield
    finally:
        _INLINE.reset(token)


def on_lane() -> bool:
    """True where a piece started here queues on the current analysis' second thread (inside
    :func:`side_lane`, and not where :func:`run_inline` says so)."""
    return not run_inline() and _LANE.get() is not None


def run_inline() -> bool:
    """True where an analysis must not take a second thread: inside
    :func:`inline_side_stages`, off the main thread (a thread pool's worker, or a
    :class:`SideThread` itself), or in a child process of :mod:`multiprocessing` (a batch or
    Dask worker)."""
    if _INLINE.get() or threading.current_thread() is not threading.main_thread():
        return True
    mp = sys.modules.get("multiprocessing")
    return mp is not None and mp.parent_process() is not None


__all__ = [
    "Deferred",
    "Either",
    "Once",
    "SideThread",
    "fill",
    "inline_side_stages",
    "on_lane",
    "run_inline",
    "side_lane",
]
