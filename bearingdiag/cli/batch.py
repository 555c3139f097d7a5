"""The `batch` command: many recordings → per-file JSON/HTML, summary.csv, JUnit, index.html."""

from __future__ import annotations

import os
import signal
import sys
from pathlib import Path
from typing import Any

import typer

from bearingdiag.cli._common import EXIT_USAGE, command, err

_HELP = """Analyse many recordings in parallel; write one JSON (and HTML) per recording,
summary.csv, index.html and, with --junit, a JUnit XML file.

PATH is a recording, a folder (searched recursively for .wav .flac .csv .txt .mat .tdms) or a
glob ('data/**/*.wav'). Without PATH the manifest's entries are the inputs.

Values are taken, highest first, from: the command line (--bearing, --rpm, ...), the manifest
(CSV with a header or YAML; columns path, bearing, rpm, radial_load_n, axial_load_n,
clearance_um, asset, fs, channel, unit; a path may be a glob; later matching lines override
earlier ones), the recording's sidecar NAME.yaml, then the file itself.

A file that cannot be analysed becomes a row with its error and never stops the batch.
Outputs are written atomically; Ctrl-C (or SIGTERM) stops the workers, keeps what finished and
writes the summary with the rest marked "interrupted".

Exit codes: 0 every recording analysed and below --fail-on; 1 at least one recording at or
above --fail-on (a detected fault without a severity class counts as crossing); 2 usage error
(bad option, unreadable manifest, no inputs); 3 some files could not be analysed and none
crossed the threshold; 130 interrupted (143 on SIGTERM).
"""


@command
def batch(
    paths: list[str] | None = typer.Argument(
        None, help="Recordings, folders or glob patterns.", show_default=False
    ),
    out: Path = typer.Option(..., "--out", "-o", help="Output folder (created if missing)."),
    manifest: Path | None = typer.Option(
        None, "--manifest", "-m", help="CSV or YAML mapping recordings to bearing, rpm, loads."
    ),
    bearing: str | None = typer.Option(
        None, "--bearing", "-b", help="Bearing for every recording (catalog name or YAML path)."
    ),
    rpm: float | None = typer.Option(None, "--rpm", help="Shaft speed in rpm for every recording."),
    radial_load: float | None = typer.Option(
        None, "--radial-load", help="Radial load the bearing carries (N), shaft weight included."
    ),
    axial_load: float | None = typer.Option(None, "--axial-load", help="Axial load in N."),
    clearance: float | None = typer.Option(
        None, "--clearance", help="Diametral radial clearance in µm."
    ),
    jobs: int | None = typer.Option(
        None, "--jobs", "-j", help="Local worker processes (default: the number of CPUs).", min=1
    ),
    scheduler: str | None = typer.Option(
        None,
        "--scheduler",
        help="Dask scheduler address (tcp://host:8786); needs the 'cluster' extra.",
    ),
    junit: Path | None = typer.Option(None, "--junit", help="Write JUnit XML here."),
    fail_on: str = typer.Option(
        "alarm",
        "--fail-on",
        help=(
            "Threshold for exit code 1 and JUnit failures: watch, warning, alarm (severity "
            "classes) or fault (any detected fault). Exit codes: 0 all analysed and below the "
            "threshold; 1 threshold crossed (a fault without a severity class counts); 2 usage "
            "error; 3 some files could not be analysed (none crossed); 130 interrupted "
            "(143 on SIGTERM)."
        ),
    ),
    html: bool = typer.Option(
        True, "--html/--no-html", help="Write an HTML report per recording and index.html."
    ),
    store: str | None = typer.Option(
        None,
        "--store",
        help=(
            "File every result in the asset history (--store alone: the default store; or "
            "sqlite:///path.db, postgresql+psycopg://user@host/db). --fail-on trend-alarm then "
            "exits 1 on a new trend alarm."
        ),
    ),
    config: Path | None = typer.Option(
        None, "--config", help="Analysis configuration YAML (default: configs/analysis.yaml)."
    ),
) -> None:
    from bearingdiag import batch as bt

    trend_gate, cfg = _check_options(fail_on, store, config, out, bearing)
    given = bt.Params(
        bearing=bearing,
        rpm=rpm,
        radial_load_n=radial_load,
        axial_load_n=axial_load,
        clearance_um=clearance,
    )
    tasks = _plan(paths, manifest, out, given, html, cfg)
    sink = None
    if store is not None:
        from dataclasses import replace

        from bearingdiag.cli._history_hooks import BatchSink

        tasks = [replace(t, identify=True) for t in tasks]  # workers hash, the parent files

        sink = BatchSink(
            store,
            {
                "bearing": bearing,
                "rpm": rpm,
                "radial_load_n": radial_load,
                "axial_load_n": axial_load,
                "clearance_um": clearance,
            },
            config=cfg,
        )
    row_fail_on = "alarm" if trend_gate else fail_on
    outcome, stop_signal = _execute(
        tasks, out, jobs=jobs, scheduler=scheduler, sink=sink, fail_on=row_fail_on,
        junit=junit, html=html, trend_gate=trend_gate,
    )  # fmt: skip
    _finish(outcome, out, sink=sink, fail_on=row_fail_on, trend_gate=trend_gate,
            stop_signal=stop_signal)  # fmt: skip


def _check_options(
    fail_on: str, store: str | None, config: Path | None, out: Path, bearing: str | None
) -> tuple[bool, Any]:
    """Usage errors before any work: --fail-on, --config, --out, --bearing. Returns whether
    the trend gate is on and the analysis configuration."""
    from bearingdiag.diagnose.config import load_analysis_config
    from bearingdiag.errors import ParameterError
    from bearingdiag.report.summary import FAIL_ON_CHOICES

    trend_gate = fail_on == "trend-alarm"
    if trend_gate and store is None:
        raise ParameterError("--fail-on trend-alarm needs --store")
    if fail_on not in FAIL_ON_CHOICES and not trend_gate:
        raise ParameterError(
            f"--fail-on must be one of {', '.join(FAIL_ON_CHOICES)} or trend-alarm, got {fail_on!r}"
        )
    cfg = load_analysis_config(config)  # validated once, here: a bad file is a usage error
    if out.exists() and not out.is_dir():
        raise ParameterError(f"--out {out}: exists and is not a folder")
    if bearing is not None:
        from bearingdiag.bearing.geometry import load_bearing

        load_bearing(bearing)  # a bad --bearing is a usage error, not N row errors
    return trend_gate, cfg


def _plan(
    paths: list[str] | None,
    manifest: Path | None,
    out: Path,
    given: Any,
    html: bool,
    cfg: Any,
) -> list[Any]:
    """The recordings to analyse (from PATH... or the manifest), each with its parameters."""
    from bearingdiag import batch as bt

    man = bt.load_manifest(manifest) if manifest is not None else None
    inputs = list(paths or [])
    if not inputs:
        if man is None:
            err("no inputs: give PATH... or --manifest")
            raise typer.Exit(EXIT_USAGE)
        found = bt.discover(man.inputs(), exclude=[str(out)])
    else:
        found = bt.discover(inputs, exclude=[str(out)])
    for note in found.notes:
        err(note)
    if not found.files:  # nothing at all to analyse: a usage error, not a batch of errors
        what = ", ".join(found.missing) if found.missing else ", ".join(inputs or [str(manifest)])
        err(f"no recordings found ({'no such file: ' if found.missing else ''}{what})")
        raise typer.Exit(EXIT_USAGE)
    return bt.plan(
        found.files,
        missing=found.missing,
        manifest=man,
        given=given,
        html=html,
        options={"config": cfg},
    )


class _Progress:
    """A progress bar on a terminal, one line per recording otherwise."""

    def __init__(self) -> None:
        self.bar: Any = None
        self.task_id: Any = None
        if sys.stderr.isatty():
            from rich.console import Console
            from rich.progress import (
                BarColumn,
                MofNCompleteColumn,
                Progress,
                TextColumn,
                TimeElapsedColumn,
                TimeRemainingColumn,
            )

            self.bar = Progress(
                TextColumn("[bold]batch"),
                BarColumn(),
                MofNCompleteColumn(),
                TimeElapsedColumn(),
                TimeRemainingColumn(),
                TextColumn("{task.description}"),
                console=Console(stderr=True),
                transient=False,
            )

    def start(self, n_total: int) -> None:
        if self.bar is not None:
            self.bar.start()
            self.task_id = self.bar.add_task("", total=n_total)

    def stop(self) -> None:
        if self.bar is not None:
            self.bar.stop()

    def on_row(self, row: Any, n_done: int, n_total: int) -> None:
        line = _row_line(row)
        if self.bar is not None:
            self.bar.update(self.task_id, advance=1, description=Path(row.file).name)
            if row.error is not None:
                self.bar.console.print(
                    f"[red]error[/red] {row.error}", markup=True, highlight=False
                )
        else:
            sys.stderr.write(f"bearingdiag: [{n_done}/{n_total}] {line}\n")
            sys.stderr.flush()


def _execute(
    tasks: list[Any],
    out: Path,
    *,
    jobs: int | None,
    scheduler: str | None,
    sink: Any,
    fail_on: str,
    junit: Path | None,
    html: bool,
    trend_gate: bool,
) -> tuple[Any, int | None]:
    """Run the tasks (SIGTERM stops them like Ctrl-C) and write the summary files; the
    outcome and the signal that stopped the batch, if any."""
    from bearingdiag import batch as bt

    progress = _Progress()
    stop: dict[str, int | None] = {"signal": None}

    def on_term(signum: int, _frame: object) -> None:
        stop["signal"] = signum
        raise KeyboardInterrupt

    where = (
        f"Dask scheduler {scheduler}" if scheduler else f"{jobs or os.cpu_count() or 1} process(es)"
    )
    old_term = signal.signal(signal.SIGTERM, on_term)
    try:
        try:
            if progress.bar is None:
                err(f"{len(tasks)} recordings, {where}, output in {out}")
            progress.start(len(tasks))
        except KeyboardInterrupt:  # stopped before the run began (bt.run handles it after)
            progress.stop()
            err("interrupted: no recording analysed")
            raise typer.Exit(143 if stop["signal"] == signal.SIGTERM else 130) from None
        try:
            outcome = bt.run(
                tasks, out, jobs=jobs, scheduler=scheduler, on_row=progress.on_row, sink=sink
            )
        finally:
            progress.stop()
        first_signal, stop["signal"] = stop["signal"], None
        # the summary files are written even after an interrupt; a second signal then aborts
        # with --store the index (linking the trend pages) and the JUnit file are the sink's
        no_sink = sink is None
        try:
            bt.write_reports(
                outcome,
                out,
                fail_on=fail_on,
                junit=junit if no_sink else None,
                html=html and no_sink,
            )
            if sink is not None:
                sink.finish()
                sink.write_outputs(
                    outcome, out, junit=junit, html=html, fail_on=fail_on, trend_gate=trend_gate
                )
        except KeyboardInterrupt:  # the signal of this abort, not the run's first one
            err("interrupted while writing the summary files")
            raise typer.Exit(143 if stop["signal"] == signal.SIGTERM else 130) from None
    finally:
        signal.signal(signal.SIGTERM, old_term)
        if sink is not None:
            sink.close()
    return outcome, first_signal


def _finish(
    outcome: Any,
    out: Path,
    *,
    sink: Any,
    fail_on: str,
    trend_gate: bool,
    stop_signal: int | None,
) -> None:
    """The closing line, then the exit code (raises :class:`typer.Exit`)."""
    from bearingdiag import batch as bt
    from bearingdiag.report.summary import crosses

    rows = outcome.rows
    bad = [r for r in rows if r.error is not None and r.error_kind != "interrupted"]
    # each error was printed once as its row arrived (on_row)
    for r in rows:
        if r.report_error:
            err(f"{r.file}: {r.report_error}")
    code = bt.exit_code(rows, fail_on)
    if trend_gate:  # only a new trend alarm fails; unanalysable files still give 3
        code = 1 if sink.new_alarms else (3 if bad else 0)
    n_cross = sum(crosses(r, fail_on) for r in rows)
    n_ok = sum(r.error is None for r in rows)
    faults: dict[str, int] = {}
    for r in rows:
        if r.error is None and r.fault not in (None, "none", "unknown"):
            faults[r.fault] = faults.get(r.fault, 0) + 1
    fault_text = ", ".join(f"{n} {f}" for f, n in sorted(faults.items())) or "no faults"
    err(
        f"{len(rows)} recordings: {n_ok} analysed ({fault_text}), {len(bad)} could not be "
        f"analysed, {n_cross} at or above {fail_on}; {outcome.wall_s:.1f} s on "
        f"{outcome.backend}; outputs in {out}"
    )
    if outcome.interrupted:
        n_left = sum(r.error_kind == "interrupted" for r in rows)
        err(f"interrupted: {n_left} recordings not analysed; finished outputs kept")
        raise typer.Exit(143 if stop_signal == signal.SIGTERM else 130)
    raise typer.Exit(code)


batch.__doc__ = _HELP


def _row_line(row: object) -> str:
    file = getattr(row, "file", "")
    if getattr(row, "error", None) is not None:
        return f"error: {row.error}"  # type: ignore[attr-defined]  (the error names the file)
    parts = [f"{file}: {row.fault}"]  # type: ignore[attr-defined]
    conf = getattr(row, "confidence", None)
    if conf is not None:
        parts.append(f"(confidence {conf:.2f})")
    cls = getattr(row, "severity_class", None)
    if cls:
        parts.append(cls)
    return " ".join(parts)
