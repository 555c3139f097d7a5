"""Work of one analysis on a second core: :class:`SideThread` and where it runs inline.

An analysis holds independent pieces of work — the record-only stages (indicators, ISO zone,
the severity's envelope trend bands) beside the speed and band stages, the pre-whitened
candidate bands beside the raw ones. numpy and scipy.fft release the GIL, so on a second core
they run at the same time, with the same values (each piece is the same code on the same
inputs; no sum is split between threads). Where a second core is not the analysis' to take —
a worker process of a pool (batch, Dask), a thread other than the main one (a thread pool's
worker: its siblings share the cores already), a serial batch (:func:`inline_side_stages`:
``--jobs 1`` asks for one core) — every piece runs inline, in turn (issue 16).
"""

from __future__ import annotations

import contextlib
import contextvars
import sys
import threading
from collections.abc import Callable, Iterator
from typing import Any

_INLINE: contextvars.ContextVar[bool] = contextvars.ContextVar("bearingdiag_inline", default=False)


class SideThread:
    """``fn(*args)`` on a second thread, its result (or exception) on :meth:`result`.

    Runs inline where :func:`run_inline` says so, and where threads cannot start. The thread
    runs in a copy of the caller's context (``np.errstate`` and other context variables hold
    there too). A caller that leaves early (an exception) calls :meth:`join` first, so that
    the thread is not left running beside the caller's next work."""

    def __init__(self, fn: Callable[..., Any], *args: Any) -> None:
        self._out: Any = None
        self._err: BaseException | None = None
        self._thread: threading.Thread | None = None
        if not run_inline():
            try:
                ctx = contextvars.copy_context()
                self._thread = threading.Thread(
                    target=ctx.run, args=(self._run, fn, args), daemon=True
                )
                self._thread.start()
                return
            except RuntimeError:  # no thread can start (interpreter shutting down, limits)
                self._thread = None
        self._run(fn, args)

    def _run(self, fn: Callable[..., Any], args: tuple[Any, ...]) -> None:
        try:
            self._out = fn(*args)
        except BaseException as exc:  # re-raised in the caller's thread by result()
            self._err = exc

    def join(self) -> None:
        """Wait for the second thread, if any, to end."""
        if self._thread is not None:
            self._thread.join()

    def result(self) -> Any:
        """``fn(*args)``'s value, once the thread has ended; its exception is raised here."""
        self.join()
        if self._err is not None:
            raise self._err
        return self._out


@contextlib.contextmanager
def inline_side_stages() -> Iterator[None]:
    """Within this block every analysis runs all its work inline, on the calling thread (a
    serial batch: ``--jobs 1`` asks for one core)."""
    token = _INLINE.set(True)
    try:
        yield
    finally:
        _INLINE.reset(token)


def run_inline() -> bool:
    """True where an analysis must not take a second thread: inside
    :func:`inline_side_stages`, off the main thread (a thread pool's worker, or a
    :class:`SideThread` itself), or in a child process of :mod:`multiprocessing` (a batch or
    Dask worker)."""
    if _INLINE.get() or threading.current_thread() is not threading.main_thread():
        return True
    mp = sys.modules.get("multiprocessing")
    return mp is not None and mp.parent_process() is not None


__all__ = ["SideThread", "inline_side_stages", "run_inline"]
