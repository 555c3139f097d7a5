"""Dropouts: a run of one repeated sample value, in a whole record or across its blocks.

A vibration signal with any sensor noise changes from sample to sample, so a tenth of a second
of one value is a stopped recorder, a lost link or a signal below the converter's resolution,
and that part of the record carries no bearing evidence. The reader reports the longest such
run of an in-memory record (:func:`dropout_warnings`); a long record read block by block
(:mod:`bearingdiag.diagnose.streaming`) follows the run across the block edges
(:class:`RunTracker`), so both paths report the same run with the same text.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import numpy.typing as npt

#: A run of identical samples at least this long (and :data:`DROPOUT_MIN_SAMPLES` samples) is
#: reported as a dropout.
DROPOUT_MIN_S = 0.1
DROPOUT_MIN_SAMPLES = 1000


def min_dropout_samples(fs: float) -> int:
    """Samples a run must last to be a dropout at rate ``fs`` (Hz)."""
    return max(DROPOUT_MIN_SAMPLES, math.ceil(DROPOUT_MIN_S * fs))


def dropout_message(start: int, n_run: int, fs: float) -> str:
    """The warning for a run of ``n_run`` equal samples from sample ``start`` at ``fs`` Hz."""
    return (
        f"dropout: {n_run} samples ({n_run / fs:.3g} s) hold one value from {start / fs:.3g} s "
        "on (a stopped recorder, a lost link or a signal below the converter's resolution): "
        "that part carries no vibration"
    )


class RunTracker:
    """The longest run of one repeated value over consecutive blocks of one record.

    :meth:`add` takes each block with its first sample's index, in order and without overlap;
    a run that ends a block and goes on in the next is one run. The cost per block is one
    comparison of neighbours; run lengths are formed only where a long run can exist.
    """

    def __init__(self, fs: float) -> None:
        self.need = min_dropout_samples(fs)
        self.best_start, self.best_len = 0, 0
        self._start, self._len = 0, 0  # the run open at the end of the last block
        self._last: Any = None
        self._end = 0  # index one past the last sample seen

    def _offer(self, start: int, n_run: int) -> None:
        if n_run > self.best_len:
            self.best_start, self.best_len = start, n_run

    def add(self, start: int, x: npt.NDArray[Any]) -> None:
        """Follow the runs through ``x``, the samples ``start .. start + x.size``."""
        n = x.size
        if n == 0:
            return
        goes_on = self._last is not None and start == self._end and x[0] == self._last
        if not goes_on:  # the run open at the last block's end ended there
            self._offer(self._start, self._len)
        neq = x[1:] != x[:-1]
        if not neq.any():  # one value throughout: the open run grows or starts here
            self._start, self._len = (self._start, self._len + n) if goes_on else (start, n)
        else:
            head = int(np.argmax(neq)) + 1
            self._offer(*((self._start, self._len + head) if goes_on else (start, head)))
            if n - 1 - int(np.count_nonzero(neq)) >= self.need - 1:  # room for a long run
                edges = np.flatnonzero(neq) + 1
                runs = np.diff(edges)
                if runs.size:
                    k = int(np.argmax(runs))
                    self._offer(start + int(edges[k]), int(runs[k]))
            tail = int(np.argmax(neq[::-1])) + 1  # samples after the last change
            self._start, self._len = start + n - tail, tail
        self._last, self._end = x[-1], start + n

    def warnings(self, fs: float) -> list[str]:
        """The dropout warning, if the longest run (the open one included) lasts one."""
        self._offer(self._start, self._len)
        if self.best_len < self.need:
            return []
        return [dropout_message(self.best_start, self.best_len, fs)]


def dropout_warnings(x: npt.NDArray[Any], fs: float) -> list[str]:
    """The longest run of identical consecutive samples of ``x``, when it lasts a dropout."""
    runs = RunTracker(fs)
    if x.size >= runs.need:
        runs.add(0, x)
    return runs.warnings(fs)


__all__ = [
    "DROPOUT_MIN_S",
    "DROPOUT_MIN_SAMPLES",
    "RunTracker",
    "dropout_message",
    "dropout_warnings",
    "min_dropout_samples",
]
