"""Batch outputs: per-recording JSON/HTML written atomically, summary.csv, index.html, JUnit."""

from __future__ import annotations

import os
import re
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from bearingdiag.batch.backends import Outcome
    from bearingdiag.batch.task import Row

#: Temporary files left by an atomic write that was killed (``.NAME.XXXXXXXX.tmp``).
_STALE_TMP = re.compile(r"^\..+\.[A-Za-z0-9_]{8}\.tmp$")


def write_row_outputs(row: Row, out_dir: str | os.PathLike[str]) -> Row:
    """Write a row's JSON and HTML (atomically) under ``out_dir``; return it with their paths.

    Parameters
    ----------
    row : Row
    out_dir : path

    Returns
    -------
    Row
        With ``json_path`` / ``html_path`` set (relative POSIX paths) for what was written.
    """
    from bearingdiag.io.write import atomic_path

    out = Path(out_dir)
    updates: dict[str, Any] = {}
    for attr, suffix in (("json_text", ".json"), ("html_text", ".html")):
        text = getattr(row, attr)
        if text is None:
            continue
        rel = row.stem + suffix
        target = out / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        with atomic_path(target) as tmp:
            tmp.write_text(text, encoding="utf-8", newline="\n")
        updates[attr.replace("_text", "_path")] = rel
    return replace(row, **updates) if updates else row


def remove_stale_temporaries(out_dir: str | os.PathLike[str]) -> list[Path]:
    """Delete temporary files a killed atomic write left in ``out_dir`` (``.NAME.XXXX.tmp``).

    Returns
    -------
    list of Path
        What was removed.
    """
    removed = []
    for root, _dirs, names in os.walk(out_dir):
        for n in names:
            if _STALE_TMP.match(n):
                p = Path(root) / n
                try:
                    p.unlink()
                    removed.append(p)
                except OSError:
                    pass
    return removed


def write_reports(
    outcome: Outcome,
    out_dir: str | os.PathLike[str],
    *,
    fail_on: str = "alarm",
    junit: str | os.PathLike[str] | None = None,
    html: bool = True,
) -> dict[str, Path]:
    """Write ``summary.csv``, ``index.html`` (if ``html``) and the JUnit file (if asked).

    Parameters
    ----------
    outcome : Outcome
    out_dir : path
    fail_on : {"watch", "warning", "alarm", "fault"}
    junit : path, optional
        A relative path is taken as given (from the current folder), like any other option.
    html : bool

    Returns
    -------
    dict
        ``"summary"``, ``"index"``, ``"junit"`` → the files written.
    """
    from bearingdiag.report.junit import write_junit
    from bearingdiag.report.summary import write_summary

    out = Path(out_dir)
    written = {"summary": write_summary(outcome.rows, out / "summary.csv")}
    if html:
        from bearingdiag.report.html import write_index

        written["index"] = write_index(
            outcome.rows, out / "index.html", fail_on=fail_on, interrupted=outcome.interrupted
        )
    if junit is not None:
        written["junit"] = write_junit(outcome.rows, junit, fail_on=fail_on)
    return written
