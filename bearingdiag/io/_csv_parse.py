"""Parsing a sniffed CSV / TXT layout: pyarrow's reader or pandas' C engine, and their errors.

Moved out of :mod:`bearingdiag.io.csv` (issue 13's size rule); the choice between the two
engines (:func:`bearingdiag.io.csv._parse`, :data:`bearingdiag.io.csv.USE_PYARROW`) stays there.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from bearingdiag.errors import InputError
from bearingdiag.io._common import fail, short
from bearingdiag.io._csv_sniff import _Layout


def _parse_pyarrow(path: Path, lay: _Layout, usecols: list[int]) -> list[np.ndarray]:
    import pyarrow as pa
    import pyarrow.csv as pacsv

    n = len(lay.names)
    colnames = [f"c{i}" for i in range(n)]
    wanted = [colnames[i] for i in usecols]
    table = pacsv.read_csv(
        path,
        read_options=pacsv.ReadOptions(
            skip_rows=lay.skip_lines + (1 if lay.header else 0),
            column_names=colnames,
            block_size=1 << 22,
        ),
        parse_options=pacsv.ParseOptions(delimiter=lay.sep, ignore_empty_lines=True),
        convert_options=pacsv.ConvertOptions(
            include_columns=wanted,
            column_types=dict.fromkeys(wanted, pa.float64()),
            strings_can_be_null=False,
        ),
    )
    out = []
    for name in wanted:
        col = table.column(name)
        out.append(
            col.to_numpy() if col.num_chunks != 1 else col.chunk(0).to_numpy(zero_copy_only=False)
        )
    del table
    if out and out[0].shape[0] == 0:
        raise fail(path, "no data rows (header only)")
    return out


def _parse_pandas(
    path: Path, lay: _Layout, usecols: list[int], names: list[str]
) -> list[np.ndarray]:
    import pandas as pd

    kwargs = pandas_kwargs(lay, usecols)
    try:
        df = pd.read_csv(path, dtype=np.float64, **kwargs)
    except ValueError as exc:
        raise pandas_error(path, lay, usecols, names, kwargs, exc) from None
    if df.shape[0] == 0:
        raise fail(path, "no data rows (header only)")
    out = [df.iloc[:, k].to_numpy(dtype=np.float64, copy=False) for k in range(df.shape[1])]
    del df
    return out


def pandas_kwargs(lay: _Layout, usecols: list[int]) -> dict[str, Any]:
    """``pandas.read_csv`` arguments of the sniffed layout (shared with ``io.csv_blocks``)."""
    return dict(
        sep=lay.sep,
        decimal=lay.decimal,
        header=0 if lay.header else None,
        skiprows=lay.skip_lines,
        usecols=usecols,
        index_col=False,
        encoding=lay.encoding,
        comment="#",
        skip_blank_lines=True,
        engine="c",
    )


def pandas_error(
    path: Path,
    lay: _Layout,
    usecols: list[int],
    names: list[str],
    kwargs: dict[str, Any],
    exc: Exception,
    rows: str = "",
    start_row: int = 0,
) -> InputError:
    """The one-line error of a pandas parse failure.

    A non-numeric cell is named by its column and data row (:func:`_locate_non_numeric`);
    ``rows`` says where a chunked parse failed when the cell cannot be found, and
    ``start_row`` is the number of data rows that chunked parse had already converted.
    pandas' parse errors, empty-data errors and decoding errors are all ``ValueError``s."""
    msg = " ".join(str(exc).split())
    if "could not convert" in msg or "Unable to parse" in msg or "cannot safely" in msg:
        where = _locate_non_numeric(path, lay, usecols, names, kwargs, start_row)
        return fail(path, where or f"non-numeric value{rows} ({short(msg, 120)})")
    return fail(path, f"malformed CSV{rows} ({short(msg, 160)})")


#: Rows read as text per step when a non-numeric cell is looked for (memory: one chunk).
LOCATE_CHUNK_ROWS = 1 << 18


def _locate_non_numeric(
    path: Path,
    lay: _Layout,
    usecols: list[int],
    names: list[str],
    kwargs: dict[str, Any],
    start_row: int = 0,
) -> str | None:
    """Which column and data row hold the first non-numeric cell (None: not found).

    The file is read again as text in chunks of :data:`LOCATE_CHUNK_ROWS` rows, so memory
    stays one chunk whatever the file's length; the chunks before data row ``start_row``
    (0-based: a chunked parse converted them) are only counted. Within a chunk the first
    column holding a bad cell is named. This runs only on the error path.
    """
    import pandas as pd

    row0 = 0
    try:
        reader = pd.read_csv(
            path, dtype=str, keep_default_na=False, chunksize=LOCATE_CHUNK_ROWS, **kwargs
        )
        with reader:
            for df in reader:
                n = df.shape[0]
                if row0 + n > start_row:
                    hit = _first_bad_cell(df, lay.decimal)
                    if hit is not None:
                        k, row, value = hit
                        return (
                            f"non-numeric value {short(value)} in column {names[usecols[k]]!r} "
                            f"at data row {row0 + row + 1}"
                        )
                row0 += n
    except ValueError:  # the text read fails too: the caller says what pandas said
        return None
    return None


def _first_bad_cell(df: Any, decimal: str) -> tuple[int, int, str] | None:
    """(column position, row, text) of the first non-numeric cell of a text chunk, by column."""
    import pandas as pd

    for k in range(df.shape[1]):
        values = df.iloc[:, k]
        cleaned = values.str.strip()
        if decimal == ",":
            cleaned = cleaned.str.replace(",", ".", regex=False)
        num = pd.to_numeric(cleaned, errors="coerce")
        bad = num.isna() & (cleaned != "") & ~cleaned.str.lower().isin(["nan", "na", "null"])
        if bad.any():
            row = int(np.argmax(bad.to_numpy()))
            return k, row, str(values.iloc[row])
    return None
