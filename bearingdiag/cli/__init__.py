"""Command-line interface: parse, call the library, render.

Each command lives in its own module of this package and imports its heavy dependencies
inside the command body, so ``bearingdiag --help`` stays fast.
"""

from __future__ import annotations

import os
import sys
from typing import Any

import typer

from bearingdiag.cli import _common
from bearingdiag.cli.analyze import analyze
from bearingdiag.cli.batch import batch
from bearingdiag.cli.bearings import bearings_app
from bearingdiag.cli.freqs import freqs
from bearingdiag.cli.history import history_app
from bearingdiag.cli.simulate import simulate

app = typer.Typer(
    name="bearingdiag",
    help=(
        "Rolling-element bearing diagnostics from accelerometer recordings.\n\n"
        "Exit codes: 0 success; 1 --fail-on threshold crossed (batch); 2 usage or input error "
        "(one line on stderr naming the file and the problem); 3 some batch files could not be "
        "analysed."
    ),
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    context_settings={"help_option_names": ["-h", "--help"]},
)


@app.callback()
def _root(
    debug: bool = typer.Option(False, "--debug", help="Show the full traceback on errors."),
) -> None:
    _common.STATE.debug = debug


app.command(help="Characteristic fault frequencies: classical and load/clearance-corrected.")(freqs)
app.command(help="Diagnose one recording (terminal table, --json, --plot, --html).")(analyze)
app.command(help="Simulate the 5-DOF nonlinear bearing model; write signal + truth sidecar.")(
    simulate
)
app.command()(batch)  # its docstring carries the exit codes
app.add_typer(bearings_app, name="bearings", help="The built-in bearing catalog.")
app.add_typer(history_app, name="history")


def _store_flag(argv: list[str]) -> list[str]:
    """``--store`` may come without a value (the default store): give it one for click.

    The next word is the store's value only when it looks like one (``scheme://``, a ``.db``
    file); otherwise it is the command's next argument.
    """
    out = []
    for i, a in enumerate(argv):
        if a == "--store":
            nxt = argv[i + 1] if i + 1 < len(argv) else None
            if nxt is None or not ("://" in nxt or nxt.endswith((".db", ".sqlite", ".sqlite3"))):
                out.append("--store=default")
                continue
        out.append(a)
    return out


def main(argv: list[str] | None = None) -> None:
    """Run the CLI (console-script entry point).

    Every user mistake — a bad option value, an unknown option, a missing argument, a library
    :class:`~bearingdiag.errors.BearingDiagError` — ends as one line on stderr and exit code 2
    (click's boxed usage block is not shown); ``--help`` and a bare command print help.
    """
    click_exc = _click_exceptions()
    ending = argv is None  # this process's own command line: it ends with the command
    argv = _store_flag(list(argv if argv is not None else sys.argv[1:]))
    _common.STATE.debug = "--debug" in argv
    if ending:
        _common.pause_gc()
        # no pydantic plugin observes our own models: skip the entry-point scan of every
        # installed distribution that the first model or option adapter would run (pydantic's
        # documented switch; a value the user set is kept)
        os.environ.setdefault("PYDANTIC_DISABLE_PLUGINS", "__all__")
    if _command(argv) != "analyze":  # analyze decides per record (its length, streamed)
        from bearingdiag._memory import limit_heap_growth

        limit_heap_growth()
    try:
        code = app(args=argv, prog_name="bearingdiag", standalone_mode=False)
    except click_exc.NoArgsIsHelpError as exc:
        exc.show()
        raise SystemExit(exc.exit_code) from None
    except click_exc.ClickException as exc:
        _common.usage_error(exc)
    except click_exc.Abort:
        _common.err("aborted")
        raise SystemExit(130) from None
    except SystemExit:
        raise
    except BaseException as exc:
        _common.exit_on_exception(exc)
    else:
        raise SystemExit(code if isinstance(code, int) else 0)
    finally:
        if ending:
            _leave_to_the_os()


def _command(argv: list[str]) -> str | None:
    """The command word of ``argv`` (the first word that is not an option), or None."""
    return next((a for a in argv if not a.startswith("-")), None)


def _leave_to_the_os() -> None:
    """Let the interpreter's exit skip the garbage collector (issue 16; the start of the run
    pauses it: :func:`bearingdiag.cli._common.pause_gc`).

    numba's compiler, scipy and pydantic leave ~10⁵ objects, and numba's cache load cyclic
    garbage holding LLVM modules; the collections Python runs while it shuts down traverse and
    dispose of all of it: ~0.3 s of CPU of a ``simulate`` run, ~0.1 s of an ``analyze``
    (``benchmarks/bench_simulate.py --cli-only``, ``bench_startup.py``). Frozen
    (:func:`gc.freeze`), it is left to the operating system, which frees the whole process
    at once. Nothing is lost: every file is written and closed by then (atomic writes), the
    standard streams are flushed by the interpreter, and ``atexit`` handlers still run. Only
    the process's own run does this; a caller of :func:`main` with its own ``argv`` (tests)
    keeps its collector. The collector is enabled again after the freeze: a caller in the same
    process (``runpy``, a harness that sets ``sys.argv`` and catches :class:`SystemExit`) goes
    on with a working collector, while the frozen objects stay out of the shutdown's passes.
    """
    import gc

    gc.freeze()
    _common.STATE.gc_paused = False
    gc.enable()


def _click_exceptions() -> Any:
    """The exception module of the click typer runs on (typer ≥ 0.20 vendors its own)."""
    try:
        from typer._click import exceptions
    except ImportError:  # an older typer on the click package
        from click import exceptions
    if not hasattr(exceptions, "Abort"):
        import typer

        exceptions.Abort = typer.Abort  # type: ignore[attr-defined]
    return exceptions
