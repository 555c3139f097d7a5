"""The batch summary: ``summary.csv`` and the severity vocabulary shared by every batch output.

A row is any object with the attributes of :class:`bearingdiag.batch.Row` (``file``, ``asset``,
``fault``, ``confidence``, ``severity_class``, ``iso_zone``, ``margin_db``, ``expected_hz``,
``found_hz``, ``also_detected``, ``rpm``, ``rpm_source``, ``error``); this module renders rows
and computes nothing from signals.
"""

from __future__ import annotations

import csv
import io
import os
from collections.abc import Iterable
from pathlib import Path
from typing import Any

#: Columns of ``summary.csv``, in order.
SUMMARY_COLUMNS = (
    "file",
    "asset",
    "fault",
    "confidence",
    "severity_class",
    "iso_zone",
    "margin_db",
    "expected_hz",
    "found_hz",
    "also_detected",
    "rpm",
    "rpm_source",
    "error",
)
#: Severity classes, mildest first.
SEVERITY_CLASSES = ("good", "watch", "warning", "alarm")
#: Accepted ``--fail-on`` thresholds: a severity class, or ``fault`` (any detected fault).
FAIL_ON_CHOICES = ("watch", "warning", "alarm", "fault")


def effective_class(row: Any) -> str | None:
    """The severity class a row is judged by.

    The result's ``severity.class`` when it has one. Without it (a result from before the
    severity model, or a model that could not grade): ``"good"`` for a healthy verdict, and
    None ("unknown") for a detected fault.

    Returns
    -------
    str or None
    """
    cls = getattr(row, "severity_class", None)
    if cls in SEVERITY_CLASSES:
        return cls
    if getattr(row, "error", None) is None and getattr(row, "fault", None) == "none":
        return "good"
    return None


#: Verdicts that are not a detected fault ("unknown": too short for a verdict).
NO_FAULT_VERDICTS = ("none", "unknown")


def crosses(row: Any, fail_on: str) -> bool:
    """True when an analysed row is at or above the ``--fail-on`` threshold.

    Parameters
    ----------
    row : Row-like
    fail_on : {"watch", "warning", "alarm", "fault"}
        ``fault``: any verdict other than ``none`` and ``unknown`` (no verdict: a record too
        short). A class: the row's class ranks at or above it; a detected fault whose class is
        unknown counts as crossing (fail closed: a CI gate must not pass a damaged bearing
        because its severity could not be graded).

    Returns
    -------
    bool
        Never True for a row that could not be analysed (that is an error, not a verdict).

    Raises
    ------
    ValueError
        Unknown ``fail_on``.
    """
    if fail_on not in FAIL_ON_CHOICES:
        raise ValueError(f"fail_on must be one of {FAIL_ON_CHOICES}, got {fail_on!r}")
    if getattr(row, "error", None) is not None or getattr(row, "fault", None) is None:
        return False
    fault = row.fault
    if fault in NO_FAULT_VERDICTS:  # "unknown": a record too short for a verdict
        return False
    if fail_on == "fault":
        return True
    cls = effective_class(row)
    if cls is None:
        return True
    return SEVERITY_CLASSES.index(cls) >= SEVERITY_CLASSES.index(fail_on)


def severity_sort_key(row: Any) -> tuple[Any, ...]:
    """Sort key putting the worst first: alarm, warning, watch, ungraded faults, errors,
    healthy; then the higher confidence, then the file name.
    """
    cls = effective_class(row)
    if getattr(row, "error", None) is not None:
        rank = 2.0
    elif cls is None and getattr(row, "fault", None) == "unknown":
        rank = 0.5  # no verdict (too short)
    elif cls is None:
        rank = 2.5  # a detected fault without a grade
    else:
        rank = {"good": 0.0, "watch": 3.0, "warning": 4.0, "alarm": 5.0}[cls]
        if cls == "good" and getattr(row, "fault", "none") != "none":
            rank = 1.0
    conf = getattr(row, "confidence", None)
    return (-rank, -(conf if conf is not None else 0.0), str(getattr(row, "file", "")))


def _cell(value: Any, digits: int | None = None) -> str:
    if value is None:
        return ""
    if digits is not None and isinstance(value, int | float) and not isinstance(value, bool):
        return f"{float(value):.{digits}f}"
    return " ".join(str(value).split())


def summary_record(row: Any) -> dict[str, str]:
    """One ``summary.csv`` record (text cells; unknown → empty).

    Number formats are fixed (confidence 4 decimals, margin 2, rpm 2) so the file is
    byte-identical for identical results.
    """
    return {
        "file": _cell(row.file),
        "asset": _cell(getattr(row, "asset", None)),
        "fault": _cell(getattr(row, "fault", None)),
        "confidence": _cell(getattr(row, "confidence", None), 4),
        "severity_class": _cell(getattr(row, "severity_class", None)),
        "iso_zone": _cell(getattr(row, "iso_zone", None)),
        "margin_db": _cell(getattr(row, "margin_db", None), 2),
        "expected_hz": _cell(getattr(row, "expected_hz", None), 3),
        "found_hz": _cell(getattr(row, "found_hz", None), 3),
        "also_detected": ";".join(getattr(row, "also_detected", None) or ()),
        "rpm": _cell(getattr(row, "rpm", None), 2),
        "rpm_source": _cell(getattr(row, "rpm_source", None)),
        "error": _cell(getattr(row, "error", None)),
    }


def render_summary(rows: Iterable[Any]) -> str:
    """The text of ``summary.csv``: a header and one record per row, sorted by file.

    Parameters
    ----------
    rows : iterable of Row-like

    Returns
    -------
    str
        RFC 4180 CSV with ``\\n`` line ends, UTF-8 when written.
    """
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=SUMMARY_COLUMNS, lineterminator="\n")
    w.writeheader()
    for row in sorted(rows, key=lambda r: str(r.file)):
        w.writerow(summary_record(row))
    return buf.getvalue()


def write_summary(rows: Iterable[Any], path: str | os.PathLike[str]) -> Path:
    """Write ``summary.csv`` atomically (temp file in the same folder, then rename).

    Returns
    -------
    Path
        The file written.
    """
    from bearingdiag.io.write import atomic_path

    target = Path(os.fspath(path))
    text = render_summary(rows)
    with atomic_path(target) as tmp:
        tmp.write_text(text, encoding="utf-8", newline="")
    return target
