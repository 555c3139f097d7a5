"""A long CSV/TXT recording read in bounded memory (issue 16).

Text has no sample index: sample *k* sits wherever the line breaks put it. The file is
therefore parsed once, in chunks of :data:`CHUNK_ROWS` rows, with the layout, channel and time
column that :func:`bearingdiag.io.csv.read` sniffs (:func:`bearingdiag.io.csv.plan`) and the
same pandas C-engine arguments; the selected column (and the time column, when there is one) is
appended to an unlinked temporary file of float64, from which blocks are read by offset. Memory
is one chunk; the disk holds 8 bytes per sample per spilled column, released on close (or when
the process ends: the file has no name). The time column is checked exactly as
:func:`bearingdiag.io.csv._fs_from_time` checks it (every step within ±25 % of the mean step, no
drift over half a step), on the spilled copy, block by block.
"""

from __future__ import annotations

import math
import tempfile
from pathlib import Path
from typing import IO

import numpy as np

from bearingdiag.errors import InputError
from bearingdiag.io import csv as C
from bearingdiag.io._common import Opened, ReadContext, fail
from bearingdiag.io._csv_time import _not_finite, check_step, uniform_fs

#: Rows parsed per chunk (2¹⁸: ~4 MB of float64 per column).
CHUNK_ROWS = 1 << 18
#: Bytes read per step when counting line breaks.
_COUNT_BYTES = 1 << 24


def count_lines(path: Path) -> int:
    """Line breaks in the file plus one: an upper bound of its data rows."""
    n = 1
    with open(path, "rb") as fh:
        while chunk := fh.read(_COUNT_BYTES):
            n += chunk.count(b"\n")
    return n


class _Spill:
    """float64 columns appended to unlinked temporary files, read back by offset."""

    def __init__(self, path: Path, k: int) -> None:
        self.path = path
        self.files: list[IO[bytes]] = []
        try:
            for _ in range(k):
                self.files.append(tempfile.TemporaryFile(prefix="bearingdiag-"))
        except OSError as exc:  # no usable temporary folder (Python's message lists paths)
            self.close()
            raise fail(
                path,
                "cannot create the temporary copy of the parsed column "
                f"({exc.strerror or type(exc).__name__}); set TMPDIR to a writable folder",
            ) from None

    def append(self, i: int, x: np.ndarray) -> None:
        try:
            self.files[i].write(np.ascontiguousarray(x, dtype=np.float64).tobytes())
        except OSError as exc:
            raise fail(
                self.path,
                f"cannot write the temporary copy of the parsed column ({exc.strerror or exc}); "
                "free disk space in the temporary folder or set TMPDIR",
            ) from None

    def read(self, i: int, start: int, n: int) -> np.ndarray:
        fh = self.files[i]
        fh.seek(start * 8)
        return np.fromfile(fh, dtype=np.float64, count=n)

    def close(self) -> None:
        for fh in self.files:
            fh.close()


class _TimeStats:
    """First and last timestamp, smallest and largest step (with their positions)."""

    def __init__(self) -> None:
        self.n = 0
        self.first = self.last = math.nan
        self.lo, self.hi = math.inf, -math.inf
        self.i_lo = self.i_hi = 0

    def add(self, path: Path, t: np.ndarray, name: str) -> None:
        if t.size == 0:
            return
        if not np.all(np.isfinite(t)):
            raise _not_finite(path, name, t, rows_before=self.n)
        steps = np.diff(t) if self.n == 0 else np.diff(t, prepend=self.last)
        base = self.n if self.n == 0 else self.n - 1  # step j joins samples base+j, base+j+1
        if self.n == 0:
            self.first = float(t[0])
        if steps.size:
            a, b = int(np.argmin(steps)), int(np.argmax(steps))
            if steps[a] < self.lo:
                self.lo, self.i_lo = float(steps[a]), base + a
            if steps[b] > self.hi:
                self.hi, self.i_hi = float(steps[b]), base + b
        self.last = float(t[-1])
        self.n += t.size


def _fs_from_spilled_time(
    path: Path, spill: _Spill, col: int, st: _TimeStats, scale: float, name: str
) -> tuple[float | None, float]:
    """:func:`bearingdiag.io.csv._fs_from_time` on a spilled time column (same rules, same
    messages; the drift is accumulated block by block)."""
    n = st.n
    if n < 2:
        return None, 0.0
    span = st.last - st.first
    if not span > 0:
        raise fail(path, f"time column {name!r} does not increase ({st.first:g} to {st.last:g})")
    dt = span / (n - 1)
    dev_hi, dev_lo = st.hi - dt, st.lo - dt
    worst, worst_dev = (st.i_hi, dev_hi) if abs(dev_hi) >= abs(dev_lo) else (st.i_lo, dev_lo)
    check_step(path, name, worst, worst_dev, dt)
    drift, carry, prev = 0.0, 0.0, None
    for start in range(0, n, CHUNK_ROWS):
        t = spill.read(col, start, min(CHUNK_ROWS, n - start))
        steps = np.diff(t) if prev is None else np.diff(t, prepend=prev)
        prev = float(t[-1])
        steps -= dt
        np.cumsum(steps, out=steps)
        steps += carry
        if steps.size:
            carry = float(steps[-1])
            drift = max(drift, float(steps.max()), -float(steps.min()))
    return uniform_fs(path, name, dt, drift, scale), abs(worst_dev) * scale


def _spill(
    pl: C.Plan, usecols: list[int], time_idx: int | None
) -> tuple[_Spill, int, _TimeStats | None]:
    """Parse ``usecols`` in chunks into a :class:`_Spill` (one file per column)."""
    import pandas as pd

    path, lay, names = pl.ctx.path, pl.lay, pl.names
    kwargs = C.pandas_kwargs(lay, usecols)
    spill = _Spill(path, len(usecols))
    st = _TimeStats() if time_idx is not None else None
    n = 0
    try:
        try:
            reader = pd.read_csv(path, dtype=np.float64, chunksize=CHUNK_ROWS, **kwargs)
            with reader:
                for df in reader:
                    for k in range(df.shape[1]):
                        col = df.iloc[:, k].to_numpy(dtype=np.float64, copy=False)
                        if st is not None and usecols[k] == time_idx:
                            st.add(path, col, names[time_idx])
                        spill.append(k, col)
                    n += df.shape[0]
                    del df
        except ValueError as exc:
            rows = f" in data rows {n + 1}-{n + CHUNK_ROWS}" if n else ""
            raise C.pandas_error(
                path, lay, usecols, names, kwargs, exc, rows, start_row=n
            ) from None
        if n == 0:
            raise fail(path, "no data rows (header only)")
    except BaseException:
        spill.close()
        raise
    return spill, n, st


def open_csv(ctx: ReadContext, head_samples: int, above_samples: int) -> Opened | None:
    """Block opener of a delimited text recording (see the module's docstring).

    Parameters
    ----------
    ctx : ReadContext
        As :func:`bearingdiag.io.csv.read`.
    head_samples : int
        Samples of the head.
    above_samples : int
        None is returned when the file cannot hold more rows than this (its line breaks
        counted), or when it turns out to hold no more after parsing.

    Returns
    -------
    Opened or None
    """
    path = ctx.path
    if path.stat().st_size <= 2 * above_samples or count_lines(path) <= above_samples:
        return None  # a row is at least 2 bytes ("0\n")
    pl = C.plan(ctx)
    sel, time_idx = pl.sel, pl.time_idx
    usecols = sorted({sel} | ({time_idx} if time_idx is not None else set()))
    spill, n, st = _spill(pl, usecols, time_idx)
    try:
        time_result: tuple[float | None, float] | None = None
        if time_idx is not None and st is not None:
            t_col = usecols.index(time_idx)
            try:
                time_result = _fs_from_spilled_time(
                    path, spill, t_col, st, pl.time_scale, pl.names[time_idx]
                )
            except InputError:
                if not pl.guessed_time:
                    raise
                # not a time base after all: an increasing signal in the sniffed lines
                time_idx, new_sel = None, pl.choose(None)
                if new_sel not in usecols:
                    spill.close()
                    spill, n, _ = _spill(pl, [new_sel], None)
                    usecols = [new_sel]
                sel = new_sel
        if n <= above_samples:
            spill.close()
            return None  # comment or blank lines: short after all, read whole
        x_col = usecols.index(sel)
        raw_meta = pl.file_meta()
        warnings: list[str] = []
        fs = C._sampling_rate(
            path, pl.lay, [], [], time_idx, time_result, pl.time_scale, pl.names, raw_meta,
            warnings,
        )  # fmt: skip
        head = spill.read(x_col, 0, min(head_samples, n))
        raw = C.finish(pl, sel, time_idx, head, fs, raw_meta, warnings)
        raw.meta["csv_streamed"] = "parsed once in chunks into a temporary float64 copy"
    except BaseException:
        spill.close()
        raise

    def fetch(start: int, k: int) -> np.ndarray:
        return spill.read(x_col, start, k)

    return Opened(raw=raw, frames=n, fetch=fetch, close=spill.close)
