"""Shared CLI plumbing: error → one line + exit code, output helpers."""

from __future__ import annotations

import functools
import sys
import traceback
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal, TypeVar, overload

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
    gc_paused: bool = False  # main() paused the collector for its own process (resume_gc)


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


def pause_gc() -> None:
    """Pause the garbage collector for the start of this process's command (issue 16).

    Importing typer, pydantic, scipy and numba builds ~10⁵ long-lived objects and almost no
    garbage, yet the collector traverses them over and over as they are allocated (~150
    collections, ~0.15 s of an ``analyze`` under load; an ``analyze`` after its imports
    triggers 7). :func:`resume_gc` freezes what the imports built and resumes it.
    """
    import gc

    gc.disable()
    STATE.gc_paused = True


def resume_gc() -> None:
    """Resume the collector :func:`pause_gc` paused, the objects built so far frozen
    (:func:`gc.freeze`: never traversed again); nothing when it was not paused."""
    if STATE.gc_paused:
        import gc

        STATE.gc_paused = False
        gc.freeze()
        gc.enable()


Collector = Literal["resume", "after_imports", "paused"]


@overload
def command(func: F) -> F: ...
@overload
def command(*, collector: Collector = "resume") -> Callable[[F], F]: ...
def command(func: F | None = None, *, collector: Collector = "resume") -> Any:
    """Decorate a CLI command so library errors become one line and exit code 2.

    ``collector`` says when the garbage collector paused by :func:`pause_gc` resumes:
    ``"resume"`` when the command starts; ``"after_imports"`` when the command calls
    :func:`resume_gc` itself, once its heavy imports are done (``analyze``); ``"paused"``
    never, for a command whose whole run allocates a bounded set of objects (one
    simulation).
    """

    def decorate(f: F) -> F:
        @functools.wraps(f)
        def wrapper(*args: Any, **kwargs: Any) -> Any:
            if collector == "resume":
                resume_gc()
            try:
                return f(*args, **kwargs)
            except (typer.Exit, typer.Abort, SystemExit):
                raise
            except BaseException as exc:
                exit_on_exception(exc)

        return wrapper  # type: ignore[return-value]

    return decorate(func) if func is not None else decorate


def print_json(doc: Any) -> None:
    """Print exactly one JSON document on stdout."""
    import json

    sys.stdout.write(json.dumps(doc, indent=2, sort_keys=False, allow_nan=False) + "\n")
    sys.stdout.flush()
