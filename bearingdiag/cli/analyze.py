"""The `analyze` command: one recording → diagnosis."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import typer

from bearingdiag.cli._common import command, err, print_json


@command(collector="after_imports")
def analyze(
    file: Path = typer.Argument(..., help="Recording: WAV/FLAC, CSV/TXT, MAT, TDMS."),
    bearing: str | None = typer.Option(
        None, "--bearing", "-b", help="Catalog name or YAML path (default: from the sidecar)."
    ),
    rpm: str | None = typer.Option(
        None,
        "--rpm",
        help="Shaft speed in rpm (default: sidecar/file, else estimated); START:END (e.g. "
        "600:2400) for a linear run-up over the record.",
    ),
    fs: float | None = typer.Option(
        None, "--fs", help="Sampling rate in Hz (if the file lacks it)."
    ),
    channel: str | None = typer.Option(None, "--channel", "-c", help="Channel name or index."),
    unit: str | None = typer.Option(None, "--unit", help="Unit of the samples: g or m/s^2."),
    sensitivity: str | None = typer.Option(
        None, "--sensitivity", help="Integer PCM scale, e.g. '100 mV/g' with full-scale volts."
    ),
    radial_load: float | None = typer.Option(
        None, "--radial-load", help="Radial load the bearing carries (N), shaft weight included."
    ),
    axial_load: float | None = typer.Option(None, "--axial-load", help="Axial load in N."),
    clearance: float | None = typer.Option(
        None, "--clearance", help="Diametral radial clearance in µm."
    ),
    drs: bool = typer.Option(
        False, "--drs", help="Remove discrete components before the kurtogram."
    ),
    transmission: str | None = typer.Option(
        None,
        "--transmission",
        help="Clearance transmission factor T: simulator | quasi_static (outer race) | none "
        "(default from the configuration: simulator).",
    ),
    defect_width: float | None = typer.Option(
        None, "--defect-width", help="Assumed defect width in mm for T (default 0.1778)."
    ),
    defect_angle: float | None = typer.Option(
        None, "--defect-angle", help="Outer-race defect position, degrees from the load line."
    ),
    iso_group: int | None = typer.Option(
        None,
        "--iso-group",
        help="ISO 10816-3 machine group: 1 (300 kW-50 MW) or 2 (15-300 kW); default from the "
        "configuration (2).",
    ),
    iso_support: str | None = typer.Option(
        None, "--iso-support", help="ISO 10816-3 support: rigid or flexible (default rigid)."
    ),
    no_cache: bool = typer.Option(False, "--no-cache", help="Do not read or write the T cache."),
    clear_cache: bool = typer.Option(
        False, "--clear-cache", help="Empty the transmission-factor cache first."
    ),
    as_json: bool = typer.Option(False, "--json", help="Print one JSON document only."),
    plot: Path | None = typer.Option(
        None, "--plot", help="Write the SES, kurtogram and waveform figure (png/svg/pdf)."
    ),
    html: Path | None = typer.Option(None, "--html", help="Write a self-contained HTML report."),
    timings: bool = typer.Option(False, "--timings", help="Include per-stage timings."),
    tacho: str | None = typer.Option(
        None, "--tacho", help="Tacho channel (name or index: CSV column, WAV channel, MAT var)."
    ),
    ppr: int = typer.Option(1, "--ppr", help="Tacho pulses per shaft revolution."),
    rpm_profile: str | None = typer.Option(
        None, "--rpm-profile", help="Speed profile CSV (time_s, rpm) of a varying-speed record."
    ),
    order_plot: Path | None = typer.Option(
        None, "--order-plot", help="Write the speed curve / order map / order spectrum figure."
    ),
    store: str | None = typer.Option(
        None,
        "--store",
        help=(
            "File the result in the asset history: --store alone for the default store, or "
            "sqlite:///path.db, postgresql+psycopg://user@host/db."
        ),
    ),
    asset: str | None = typer.Option(
        None, "--asset", help="Asset id for --store (default: the sidecar's asset)."
    ),
    point: str | None = typer.Option(
        None, "--point", help="Measurement point for --store (default: the sidecar's point)."
    ),
    recorded_at: str | None = typer.Option(
        None, "--time", help="Recording time for --store, ISO 8601 (default: sidecar, else mtime)."
    ),
    config: Path | None = typer.Option(
        None, "--config", help="Analysis configuration YAML (default: configs/analysis.yaml)."
    ),
) -> None:
    """Diagnose one recording: fault family, frequencies found vs expected, margins, severity."""
    sev = _severity_options(clear_cache, transmission, defect_width, defect_angle, no_cache)
    for opt, target in (("--plot", plot), ("--html", html), ("--order-plot", order_plot)):
        if target is not None:
            _check_output(opt, target)
    res, meta = _run(
        file, bearing, rpm, rpm_profile, radial_load, axial_load, clearance, sev, config,
        read_opts={"fs": fs, "channel": channel, "unit": unit, "sensitivity": sensitivity},
        tacho=tacho, ppr=ppr,
        overrides={"drs": drs or None, "iso_group": iso_group, "iso_support": iso_support},
    )  # fmt: skip
    if store is not None:
        from bearingdiag.cli._history_hooks import store_analysis

        settings = _store_settings(
            bearing=bearing, rpm=rpm, fs=fs, channel=channel, unit=unit,
            sensitivity=sensitivity, radial_load_n=radial_load, axial_load_n=axial_load,
            clearance_um=clearance, drs=drs or None, severity=sev, iso_group=iso_group,
            iso_support=iso_support,
        )  # fmt: skip
        store_analysis(store, res.to_dict(), file, meta, settings, asset=asset, point=point,
                       recorded_at=recorded_at, config=config)  # fmt: skip
    _outputs(res, plot=plot, order_plot=order_plot, html=html, as_json=as_json, timings=timings)


def _store_settings(**given: Any) -> dict[str, Any]:
    """The analysis settings filed with a stored result; defaults are left out, so analyze
    and batch file one recording under one key."""
    sev = given["severity"]
    return given | {
        "severity": {k: v for k, v in sev.items() if (k, v) != ("transmission", "simulator")},
        "iso_group": None if given["iso_group"] == 2 else given["iso_group"],
        "iso_support": None if given["iso_support"] == "rigid" else given["iso_support"],
    }


def _severity_options(
    clear_cache: bool,
    transmission: str | None,
    defect_width: float | None,
    defect_angle: float | None,
    no_cache: bool,
) -> dict[str, Any]:
    """The per-call severity options of the command line (the cache emptied first if asked)."""
    from bearingdiag.errors import ParameterError

    if clear_cache:
        from bearingdiag.diagnose.severity.cache import clear_cache as _clear

        err(f"cleared {_clear()} cached transmission entries")
    if transmission is not None and transmission not in ("simulator", "quasi_static", "none"):
        raise ParameterError(
            f"--transmission must be simulator, quasi_static or none, got {transmission!r}"
        )
    sev: dict[str, Any] = {"transmission": transmission, "use_cache": not no_cache}
    if defect_width is not None:
        sev["defect_width_mm"] = defect_width
    if defect_angle is not None:
        sev["defect_angle_deg"] = defect_angle
    return sev


def _run(
    file: Path,
    bearing: str | None,
    rpm: str | None,
    rpm_profile: str | None,
    radial_load: float | None,
    axial_load: float | None,
    clearance: float | None,
    sev: dict[str, Any],
    config: Path | None,
    *,
    read_opts: dict[str, Any],
    tacho: str | None,
    ppr: int,
    overrides: dict[str, Any],
) -> tuple[Any, dict[str, Any]]:
    """Read (or open block-wise) and analyse the recording; the result and its metadata."""
    from bearingdiag._memory import limit_heap_growth_for
    from bearingdiag.cli._common import resume_gc
    from bearingdiag.cli._speed import speed_options  # variable speed (issue 15)
    from bearingdiag.diagnose.config import load_analysis_config
    from bearingdiag.diagnose.pipeline import analyze as run
    from bearingdiag.diagnose.pipeline import tables_ahead
    from bearingdiag.diagnose.streaming import analyze_blocks, open_long
    from bearingdiag.io import read

    # one record per process: its first (and only) analysis builds the raw kurtogram's tables
    # on the second thread during the speed stage, not on this one in the band stage
    tables_ahead()
    cfg = load_analysis_config(config)  # a bad file is one line and exit 2, before reading
    resume_gc()  # imports done: what they built is frozen, the analysis is collected as usual
    # only what was given on the command line overrides the configuration
    given = {k: v for k, v in overrides.items() if v is not None}
    # a long recording is analysed block-wise, in memory independent of its length (issue 16);
    # a tacho channel needs the whole record, so it takes the in-memory path
    src = None if tacho else open_long(file, **read_opts, stream=cfg.stream)
    if src is None:
        rec = read(file, **read_opts, tacho=tacho)
        duration_s = rec.x.size / rec.fs
        meta = rec.meta
    else:
        duration_s = src.duration_s
        meta = src.head.meta
    # a streamed or long record under the 1 MiB mmap threshold (its arrays would fragment
    # the heap); a short one keeps glibc's adaptive thresholds: ~60 000 page faults fewer
    limit_heap_growth_for(None if src is not None else rec.n_samples)
    try:
        rpm_value, curve = speed_options(rpm, rpm_profile, duration_s)
        # bearing, speed, loads and clearance: resolve_context() inside the pipeline, as in batch
        res = (run if src is None else analyze_blocks)(
            rec if src is None else src,
            bearing,
            rpm=rpm_value,
            radial_load_n=radial_load,
            axial_load_n=axial_load,
            clearance_um=clearance,
            severity=sev,
            config=cfg,
            **given,
            rpm_profile=curve,
            tacho_ppr=ppr,
        )
    finally:
        if src is not None:  # the block source's file handle and a CSV's temporary copy
            src.close()
    return res, meta


def _outputs(
    res: Any, *, plot: Path | None, order_plot: Path | None, html: Path | None, as_json: bool,
    timings: bool,
) -> None:  # fmt: skip
    """Figures and HTML as asked, then the JSON document or the terminal table."""
    if plot is not None:
        from bearingdiag.report.plots import plot_overview

        plot_overview(res, plot)
    if order_plot is not None:
        from bearingdiag.report.order_plots import plot_orders

        plot_orders(res, order_plot)
    if html is not None:
        from bearingdiag.report.html import write_report

        write_report(res, html)
    if as_json:
        print_json(res.to_dict(timings=timings))
        return
    from bearingdiag.report.terminal import render_result

    render_result(res, timings=timings)
    for w in res.warnings:
        err(f"warning: {w}")


def _check_output(option: str, path: Path) -> None:
    """Refuse an output path that cannot be written before spending time on the analysis."""
    from bearingdiag.errors import ParameterError

    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise ParameterError(f"{option} {path}: folder {parent} does not exist")
    if path.is_dir():
        raise ParameterError(f"{option} {path}: is a folder, not a file")
    if option in ("--plot", "--order-plot"):
        from matplotlib.backend_bases import FigureCanvasBase

        kinds = FigureCanvasBase.get_supported_filetypes()
        suffix = path.suffix.lower().lstrip(".")
        if suffix not in kinds:
            raise ParameterError(
                f"{option} {path}: unknown figure format {path.suffix or '(no suffix)'!r} "
                f"(use one of {', '.join('.' + k for k in sorted(kinds))})"
            )
