"""Shared CLI plumbing: error → one line + exit code, output helpers."""

from __future__ import annotations

import functools
import sys
import traceback
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, TypeVar

import typer

from bearingdiag.errors import one_line as _one_line

F = TypeVar("F", bound=Callable[..., Any])

EXIT_OK = 0
EXIT_THRESHOLD = 1
EXIT_USAGE = 2
EXIT_PARTIAL = 3
EXIT_BUG = 70


@dataclass
class _State:
    debug: bool = False


STATE = _State()


def err(msg: str) -> None:
    """Write one line to stderr (no rich markup interpretation)."""
    sys.stderr.write(f"bearingdiag: {msg}\n")
    sys.stderr.flush()


def exit_on_exception(exc: BaseException) -> None:
    """Turn an exception into one stderr line and the documented exit code."""
    from bearingdiag.errors import BearingDiagError

    if isinstance(exc, KeyboardInterrupt):
        err("interrupted")
        raise SystemExit(130) from None
    if STATE.debug:
        traceback.print_exception(exc)
    if isinstance(exc, BearingDiagError):
        err(_one_line(str(exc)))
        raise SystemExit(EXIT_USAGE) from None
    if isinstance(exc, MemoryError):
        err("out of memory")
        raise SystemExit(EXIT_USAGE) from None
    err(
        f"internal error ({type(exc).__name__}: {_one_line(str(exc))}); this is a bug, "
        "please report it with the output of --debug"
    )
    raise SystemExit(EXIT_BUG) from None


def usage_error(exc: Any) -> None:
    """A click usage error (bad option value, unknown option …) → one line, exit code 2."""
    ctx = getattr(exc, "ctx", None)
    where = f" (see '{ctx.command_path} --help')" if ctx is not None else ""
    err(_one_line(f"{exc.format_message()}{where}"))
    raise SystemExit(EXIT_USAGE) from None


def command(func: F) -> F:
    """Decorate a CLI command so library errors become one line and exit code 2."""

    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return func(*args, **kwargs)
        except (typer.Exit, typer.Abort, SystemExit):
            raise
        except BaseException as exc:
            exit_on_exception(exc)

    return wrapper  # type: ignore[return-value]


def print_json(doc: Any) -> None:
    """Print exactly one JSON document on stdout."""
    import json

    sys.stdout.write(json.dumps(doc, indent=2, sort_keys=False, allow_nan=False) + "\n")
    sys.stdout.flush()
