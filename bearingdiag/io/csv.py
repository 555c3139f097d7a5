"""CSV / TXT reader: delimiter, decimal mark, header and time column found from the file itself.

Parsing is pandas' C engine, or the pyarrow CSV reader when the file allows it (faster, threaded);
only the time column and the selected channel are converted (``usecols``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from bearingdiag.errors import InputError
from bearingdiag.io._common import (
    RawChannel,
    ReadContext,
    fail,
    select_also,
    select_channel,
    short,
)
from bearingdiag.io._csv_parse import (
    _parse_pandas,
    _parse_pyarrow,
    pandas_error,  # noqa: F401 (io.csv_blocks reads it from here)
    pandas_kwargs,  # noqa: F401 (io.csv_blocks reads it from here)
)
from bearingdiag.io._csv_sniff import (
    MAX_LINE_CHARS,  # noqa: F401 (the line-length limit users and tests read from io.csv)
    _check_line_lengths,
    _is_number,
    _Layout,
    _sniff,
    _split,
)
from bearingdiag.io._csv_time import (
    _INDEX_NAMES,
    FS_SNAP_REL,  # noqa: F401 (the documented tolerances of io.csv)
    TIME_DRIFT_TOLERANCE,  # noqa: F401
    TIME_STEP_TOLERANCE,  # noqa: F401
    _comment_fs,
    _find_time_column,
    _fs_from_time,
    _split_unit,
)
from bearingdiag.io.recording import normalize_unit

#: pyarrow's CSV reader: None = for files up to :data:`PYARROW_MAX_BYTES` (auto), True = whenever
#: the file allows it, False = never (benchmarks set it to compare).
USE_PYARROW: bool | None = None
#: pyarrow parses ~1.6× faster than pandas' C engine but buffers the whole text: reading one channel
#: of a 165 MB, 4-channel CSV peaked at 7.6× the channel's float64 size in RSS against 3.0× for the
#: C engine with ``usecols`` (benchmarks/bench_io.py). Above this size the C engine is used.
PYARROW_MAX_BYTES = 32 * 1024 * 1024


def read(ctx: ReadContext) -> RawChannel:
    """Read one column of a delimited text file.

    Parameters
    ----------
    ctx : ReadContext
        Path and channel selection. A name selects a header column (case-insensitive when
        unique); an integer (or digit string) is a 0-based column position counting every column,
        the time column too. Default: the sidecar's channel if present, else the first column that
        is neither the time column nor a sample-index column.

    Returns
    -------
    RawChannel
        Samples as float64; ``fs`` from a ``# fs_hz: …`` comment line or from the time column;
        ``unit`` from the column name (``accel [g]``, ``a (m/s^2)``) or a ``# unit: …`` comment.

    Notes
    -----
    Understood: header or none; ``,`` ``;`` tab ``|`` or whitespace delimiters; decimal comma
    (with a ``;``, tab or whitespace delimiter, or a single column); UTF-8 (with or without BOM),
    UTF-16 with BOM, else Latin-1; comment lines starting ``#`` ``%`` or ``//`` before the data
    (``#`` also later on); a time column named ``time``/``t``/``time [ms]`` … or, without a
    header, a strictly increasing first column. The time column must be uniform: every step
    within ±:data:`TIME_STEP_TOLERANCE` of the mean step and every timestamp within
    :data:`TIME_DRIFT_TOLERANCE` steps of the uniform grid; fs = (n − 1) / (t_last − t_first).
    """
    pl = plan(ctx)
    path, lay, names = pl.ctx.path, pl.lay, pl.names
    sel, time_idx = pl.sel, pl.time_idx
    also, pl_also = pl.also(time_idx)  # the tacho column, parsed in the same pass (issue 16)
    usecols = sorted(
        {sel}
        | ({time_idx} if time_idx is not None else set())
        | ({also} if also is not None else set())
    )
    cols = _parse(path, lay, usecols, names)
    time_result: tuple[float | None, float] | None = None
    if pl.guessed_time and time_idx is not None:
        try:
            t_col = cols[usecols.index(time_idx)]
            time_result = _fs_from_time(path, t_col, pl.time_scale, names[time_idx])
        except InputError:
            # Not a time base after all: an increasing signal in the sniffed lines.
            time_idx = None
            also = None  # its selection assumed the time column: read it on its own
            new_sel = pl.choose(None)
            if new_sel != sel or len(usecols) > 1:
                keep = cols[usecols.index(new_sel)] if new_sel in usecols else None
                sel = new_sel
                cols = [keep] if keep is not None else _parse(path, lay, [sel], names)
                usecols = [sel]
        t_col = None  # the time column is freed with ``cols`` below
    raw_meta = pl.file_meta()
    warnings: list[str] = []
    fs = _sampling_rate(
        path, lay, cols, usecols, time_idx, time_result, pl.time_scale, names, raw_meta, warnings
    )
    x = _own(cols[usecols.index(sel)])
    tacho = _own(cols[usecols.index(also)]) if also is not None else None
    del cols
    raw_also = None
    if tacho is not None and also is not None:
        raw_also = finish(pl_also, also, time_idx, tacho, fs, dict(raw_meta), list(warnings))
    raw = finish(pl, sel, time_idx, x, fs, raw_meta, warnings)
    raw.also = raw_also
    return raw


def _own(x: np.ndarray) -> np.ndarray:
    """A parsed column as its own contiguous float64 array (a row of pandas' multi-column
    block is copied, so the block and the other columns are freed)."""
    if x.base is not None and getattr(x.base, "size", 0) > x.size:
        x = x.copy()
    return np.ascontiguousarray(x, dtype=np.float64)


@dataclass
class Plan:
    """What the sniffed layout says before any data is parsed: columns, the time column and
    the selected channel (shared by :func:`read` and the chunked reader, ``io.csv_blocks``)."""

    ctx: ReadContext
    lay: _Layout
    names: list[str]
    full_names: list[str]
    time_idx: int | None
    time_scale: float
    guessed_time: bool
    index_cols: list[int]
    sel: int = 0

    def choose(self, time_col: int | None) -> int:
        """The selected column when ``time_col`` is the time column."""
        n_cols = len(self.names)
        candidates = [i for i in range(n_cols) if i != time_col and i not in self.index_cols]
        if not candidates:
            candidates = [i for i in range(n_cols) if i != time_col]
        if not candidates:
            raise fail(self.ctx.path, "only a time column, no signal column")
        excluded = [time_col] if time_col is not None else []
        return select_channel(
            self.ctx, self.names, default=candidates[0], excluded=excluded, what="column"
        )

    def also(self, time_col: int | None) -> tuple[int | None, Plan]:
        """The column of ``ctx.also`` (None when not asked or not a signal column) and the
        plan a read of that column alone would make."""
        want = self.ctx.also
        if isinstance(want, str) and want not in self.names and want in self.full_names:
            want = self.full_names.index(want)  # "tacho [V]" is column "tacho", as in plan()
        pl = replace(self, ctx=replace(self.ctx, channel=want, also=None))
        if want is None:
            return None, pl
        excluded = [time_col] if time_col is not None else []
        return select_also(replace(pl.ctx, also=want), self.names, excluded=excluded), pl

    def file_meta(self) -> dict[str, Any]:
        """The layout's facts for ``meta``."""
        return {
            "csv_delimiter": "whitespace" if self.lay.sep == r"\s+" else self.lay.sep,
            "csv_decimal": self.lay.decimal,
            "csv_header": self.lay.header,
        }


def plan(ctx: ReadContext) -> Plan:
    """Sniff the file and select the channel and time column (see :func:`read`)."""
    path = ctx.path
    _check_line_lengths(path)
    lay = _sniff(path)
    names = lay.names
    n_cols = len(names)
    if not lay.header and ctx.labels and len(ctx.labels) == n_cols:
        names = list(ctx.labels)

    full_names = names
    base_names = [_split_unit(n)[0].strip() for n in names]
    if len(set(base_names)) == len(base_names) and all(base_names):
        names = base_names  # "accel [g]" is channel "accel"; the full name still selects it
        if isinstance(ctx.channel, str) and ctx.channel not in names and ctx.channel in full_names:
            ctx = replace(ctx, channel=full_names.index(ctx.channel))
    time_idx, time_scale, index_idx = _find_time_column(lay, base_names, full_names)
    guessed_time = time_idx is not None and not lay.header
    index_cols = [
        i
        for i, b in enumerate(base_names)
        if lay.header and b.strip().lower() in _INDEX_NAMES and i != time_idx and n_cols > 1
    ]
    if index_idx is not None:
        index_cols.append(index_idx)
    pl = Plan(ctx, lay, names, full_names, time_idx, time_scale, guessed_time, index_cols)
    pl.sel = pl.choose(time_idx)
    return pl


def finish(
    pl: Plan,
    sel: int,
    time_idx: int | None,
    x: np.ndarray,
    fs: float | None,
    raw_meta: dict[str, Any],
    warnings: list[str],
) -> RawChannel:
    """The :class:`RawChannel` of column ``sel`` (unit, comments, the channel choice)."""
    ctx, names = pl.ctx, pl.names
    unit_norm = _unit_and_comments(pl.lay, pl.full_names[sel], raw_meta, warnings)
    n_cols = len(names)
    candidates = [i for i in range(n_cols) if i != time_idx and i not in pl.index_cols]
    signal_cols = [names[i] for i in candidates]
    if ctx.channel is None and len(candidates) > 1:
        raw_meta["channel_choice"] = (
            f"column {names[sel]!r}: "
            + (
                "the sidecar's channel"
                if ctx.soft_channel == names[sel]
                else "the first non-time column"
            )
            + f" of {len(candidates)} ({', '.join(signal_cols[:8])})"
        )
    return RawChannel(
        x=x,
        channel=names[sel],
        fs=fs,
        unit=unit_norm,
        channel_names=names,
        meta=raw_meta,
        warnings=warnings,
    )


def _sampling_rate(
    path: Path,
    lay: _Layout,
    cols: list[np.ndarray],
    usecols: list[int],
    time_idx: int | None,
    time_result: tuple[float | None, float] | None,
    time_scale: float,
    names: list[str],
    raw_meta: dict[str, Any],
    warnings: list[str],
) -> float | None:
    """fs from a ``# fs_hz`` comment, else from the time column (which is then checked)."""
    fs_comment = _comment_fs(path, lay.comments)
    fs: float | None = fs_comment
    if time_idx is None:
        return fs
    if time_result is None:
        t = cols[usecols.index(time_idx)]
        time_result = _fs_from_time(path, t, time_scale, names[time_idx])
    fs_time, jitter = time_result
    raw_meta["time_column"] = names[time_idx]
    if fs_time is not None:
        raw_meta["fs_from_time_column_hz"] = fs_time
        raw_meta["time_jitter_max_s"] = jitter
        if fs_comment is None:
            fs = fs_time
        elif not math.isclose(fs_comment, fs_time, rel_tol=1e-3):
            warnings.append(
                f"fs {fs_comment:g} Hz in the header comment differs from the time column's "
                f"{fs_time:g} Hz; using the comment"
            )
    return fs


def _unit_and_comments(
    lay: _Layout, full_name: str, raw_meta: dict[str, Any], warnings: list[str]
) -> str | None:
    """The channel's unit (column name, else a ``# unit`` comment); rpm and comments to meta."""
    unit = _split_unit(full_name)[1]
    unit_norm = normalize_unit(unit) if unit else None
    if unit_norm is None:
        for key in ("unit", "units"):
            if key in lay.comments:
                unit_norm = normalize_unit(lay.comments[key])
                if unit_norm is None:
                    warnings.append(f"header comment unit {lay.comments[key]!r} not understood")
                break
    if "rpm" in lay.comments:
        try:
            rpm = float(lay.comments["rpm"].replace(",", "."))
            if math.isfinite(rpm) and rpm > 0:
                raw_meta["rpm"] = rpm
        except ValueError:
            warnings.append(f"header comment rpm {short(lay.comments['rpm'])} is not a number")
    if lay.comments:
        raw_meta["csv_comments"] = dict(list(lay.comments.items())[:50])
    return unit_norm


# --- parsing ----------------------------------------------------------------------------------


def _parse(path: Path, lay: _Layout, usecols: list[int], names: list[str]) -> list[np.ndarray]:
    """Parse the wanted columns into float64 arrays (pyarrow when possible, else pandas C)."""
    use = USE_PYARROW
    if use is None:
        use = path.stat().st_size <= PYARROW_MAX_BYTES
    fast = (
        use
        and lay.encoding in ("utf-8", "utf-8-sig")
        and lay.sep in (",", ";", "\t", "|")
        and lay.decimal == "."
        and not lay.comments_later
    )
    if fast:
        try:
            return _parse_pyarrow(path, lay, usecols)
        except Exception:  # the C engine gives the precise message (or copes with the quirk)
            pass
    return _parse_pandas(path, lay, usecols, names)


def holds_samples(path: Path | str) -> bool:
    """Whether a text table looks like a recording: numeric sample columns, at most one text one.

    A recording's CSV holds sample columns (and perhaps one time-stamp column written as
    text); a table that *describes* recordings (an ``index.csv`` of ids, data sets, file
    names and a few numbers) has several text columns. A column counts as numeric when every
    examined data cell of it is a number. Used by batch discovery to skip description tables
    with a note instead of failing on them; when the file cannot be examined the reader is
    left to say why.

    Parameters
    ----------
    path : Path or str
        A ``.csv`` / ``.txt`` file.

    Returns
    -------
    bool
        False when the examined data rows have no numeric column or more than one text column.
    """
    try:
        lay = _sniff(Path(path))
    except (InputError, OSError):
        return True
    rows = [_split(line, lay.sep) for line in lay.sample[:50]]
    if not rows:
        return True
    n_cols = max(len(r) for r in rows)
    numeric = sum(
        all(i < len(r) and _is_number(r[i], lay.decimal) for r in rows) for i in range(n_cols)
    )
    return numeric >= 1 and n_cols - numeric <= 1
