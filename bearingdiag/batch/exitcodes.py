"""The batch's exit status (documented in ``bearingdiag batch --help``)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from bearingdiag.batch.task import Row


def exit_code(rows: Sequence[Row], fail_on: str, interrupted: bool = False) -> int:
    """The batch's exit status.

    Returns
    -------
    int
        1 when any recording is at or above ``fail_on``; else 3 when any could not be analysed;
        else 0. (An interrupted run is reported by the caller, 130.)
    """
    from bearingdiag.report.summary import crosses

    if any(crosses(r, fail_on) for r in rows):
        return 1
    if any(r.error is not None and r.error_kind != "interrupted" for r in rows):
        return 3
    return 0
