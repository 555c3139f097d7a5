"""One task per recording: plan them (command line over manifest) and analyse one.

:func:`analyze_one` turns a :class:`Task` into one :class:`Row` and never raises for a bad
file; it is the task function of every backend (:mod:`bearingdiag.batch.backends`).
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from bearingdiag._memory import LONG_RECORD_SAMPLES as LONG_RECORD_SAMPLES  # re-export
from bearingdiag.batch.discover import _abs
from bearingdiag.batch.manifest import Manifest, Params
from bearingdiag.errors import (
    AnalysisError,
    BearingDiagError,
    ConfigError,
    InputError,
    ParameterError,
    one_line,
)

if TYPE_CHECKING:
    from bearingdiag.diagnose.context import Overrides


#: ``analyzer(recording, *, context, **options) -> Result``: the analysis a task runs.
Analyzer = Callable[..., Any]


@dataclass(frozen=True)
class Task:
    """Everything a worker needs to analyse one recording (small and picklable).

    Attributes
    ----------
    file : str
        The recording, as discovered (the ``file`` column and the sort key).
    stem : str
        Output name relative to ``--out`` (POSIX, e.g. ``"line2/axle12.wav"``); the outputs are
        ``STEM.json`` and ``STEM.html``.
    given : Params
        Command-line values.
    manifest : Params
        The manifest's values for this recording (sidecar and file fill the rest in the
        worker, through :func:`bearingdiag.diagnose.context.resolve_context`).
    sources : dict
        Field → ``"command line"`` or the manifest entry that set it.
    html : bool
        Render the HTML report.
    analyzer : callable or None
        A module-level function with the signature of
        :func:`bearingdiag.diagnose.pipeline.analyze` (picklable by reference); ``None`` is
        the pipeline itself.
    options : tuple of (str, object)
        Keyword options for the analyzer.
    missing : bool
        The path did not exist at planning time (the row is an error without reading).
    identify : bool
        Also return what the asset history files the result under (``batch --store``): the
        file's SHA-256 and the identity keys of its metadata, so the parent, the one store
        writer, reads and hashes nothing again.
    """

    file: str
    stem: str
    given: Params = field(default_factory=Params)
    manifest: Params = field(default_factory=Params)
    sources: dict[str, str] = field(default_factory=dict)
    html: bool = True
    analyzer: Analyzer | None = None
    options: tuple[tuple[str, Any], ...] = ()
    missing: bool = False
    identify: bool = False

    @property
    def params(self) -> Params:
        """Command-line values over manifest values."""
        return self.given.over(self.manifest)


@dataclass(frozen=True)
class Row:
    """The outcome of one task: the summary fields, an error, and the rendered outputs.

    Attributes
    ----------
    file, stem : str
        As in :class:`Task`.
    asset : str or None
        Manifest asset, else the sidecar's ``asset_id``.
    fault : str or None
        ``none`` / ``outer`` / ``inner`` / ``ball`` / ``cage`` (None when not analysed).
    confidence : float or None
    severity_class : str or None
        ``good`` / ``watch`` / ``warning`` / ``alarm``; None when the result has none.
    iso_zone : str or None
        ISO 10816 zone (A–D).
    margin_db : float or None
        Margin over the SES floor of the diagnosed family (None for ``none``).
    expected_hz, found_hz : float or None
        The diagnosed family's predicted and found fundamental in Hz.
    also_detected : tuple of str
        Secondary calls: other families that passed the rule.
    rpm : float or None
        Speed used.
    rpm_source : str or None
        Where it came from (given, manifest, sidecar, file, estimated ...).
    error : str or None
        One line when the recording could not be analysed.
    error_kind : str or None
        ``input`` (unreadable), ``config``, ``parameter``, ``analysis``, ``internal``,
        ``interrupted``.
    json_text, html_text : str or None
        The rendered outputs (dropped by the parent once written).
    json_path, html_path : str or None
        Where they were written, relative to ``--out`` (POSIX).
    report_error : str or None
        The HTML report failed (the analysis and JSON are still good).
    elapsed_s : float
        Wall time of the task in the worker.
    cpu_s : float
        CPU time of the task in the worker (all its threads), so a run's CPU outside the
        tasks (each worker's start-up, the parent's share) can be told from the analyses'.
    worker_pid : int
        Process that ran it.
    peak_rss_mb : float or None
        That process's peak resident memory so far.
    content_sha256 : str or None
        SHA-256 of the file's bytes (``Task.identify`` only).
    identity_meta : tuple of (str, object)
        The recording's metadata keys the history reads (asset, point, recording time;
        ``Task.identify`` only).
    """

    file: str
    stem: str
    asset: str | None = None
    fault: str | None = None
    confidence: float | None = None
    severity_class: str | None = None
    iso_zone: str | None = None
    margin_db: float | None = None
    expected_hz: float | None = None
    found_hz: float | None = None
    also_detected: tuple[str, ...] = ()
    rpm: float | None = None
    rpm_source: str | None = None
    error: str | None = None
    error_kind: str | None = None
    json_text: str | None = field(default=None, repr=False)
    html_text: str | None = field(default=None, repr=False)
    json_path: str | None = None
    html_path: str | None = None
    report_error: str | None = None
    elapsed_s: float = 0.0
    cpu_s: float = 0.0
    worker_pid: int = 0
    peak_rss_mb: float | None = None
    content_sha256: str | None = None
    identity_meta: tuple[tuple[str, Any], ...] = ()

    @property
    def ok(self) -> bool:
        """True when the recording was analysed."""
        return self.error is None


_ERROR_KINDS: tuple[tuple[type[BaseException], str], ...] = (
    (InputError, "input"),
    (ConfigError, "config"),
    (ParameterError, "parameter"),
    (AnalysisError, "analysis"),
    (BearingDiagError, "analysis"),
)


def _peak_rss_mb() -> float | None:
    try:
        import resource
    except ImportError:  # Windows
        return None
    kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return kb / 1024.0 if os.uname().sysname != "Darwin" else kb / 2**20


def analyze_one(task: Task) -> Row:
    """Analyse one recording; any failure of the recording becomes the row's error.

    The one task function of every backend. Reads the file (manifest ``fs``/``channel``/``unit``
    win over the sidecar), resolves the recording's context (bearing, speed, loads,
    clearance, asset) with :func:`bearingdiag.diagnose.context.resolve_context` exactly as
    ``analyze`` does, analyses it, renders the JSON document and (if asked) the HTML report.

    Parameters
    ----------
    task : Task

    Returns
    -------
    Row
        With ``json_text`` / ``html_text`` for the parent to write; never raises for a bad
        recording, a bad configuration or an analysis error (``KeyboardInterrupt`` and
        ``SystemExit`` pass through).
    """
    t0 = time.perf_counter()
    c0 = time.process_time()
    p = task.params
    base: dict[str, Any] = {"file": task.file, "stem": task.stem, "asset": p.asset}
    try:
        if task.missing and not os.path.exists(task.file):
            raise InputError(f"{task.file}: no such file")
        row = _analyze(task, base)
    except MemoryError:
        row = Row(**base, error=f"{task.file}: out of memory", error_kind="analysis")
    except Exception as exc:
        kind = next((k for t, k in _ERROR_KINDS if isinstance(exc, t)), "internal")
        msg = one_line(str(exc))
        if kind == "internal":
            msg = f"internal error ({type(exc).__name__}: {msg}); this is a bug, please report it"
        if task.file not in msg and kind != "input":
            msg = f"{task.file}: {msg}"
        row = Row(**base, error=msg, error_kind=kind)
    return replace(
        row,
        elapsed_s=time.perf_counter() - t0,
        cpu_s=time.process_time() - c0,
        worker_pid=os.getpid(),
        peak_rss_mb=_peak_rss_mb(),
    )


def _analyze(task: Task, base: dict[str, Any]) -> Row:
    from bearingdiag.diagnose.context import resolve_context
    from bearingdiag.io import read

    p = task.params
    channel: str | int | None = p.channel
    if isinstance(channel, str) and channel.isdigit():
        channel = int(channel)
    options = dict(task.options)
    src = None
    if task.analyzer is None:  # the tool's own analysis streams a long record, as analyze does
        from bearingdiag.diagnose.config import AnalysisConfig
        from bearingdiag.diagnose.streaming import open_long

        cfg = options.get("config") or AnalysisConfig()
        src = open_long(task.file, fs=p.fs, channel=channel, unit=p.unit, stream=cfg.stream)
    from bearingdiag._memory import keep_freed_memory, limit_heap_growth_for

    if src is not None:
        from bearingdiag.diagnose.streaming import analyze_blocks

        limit_heap_growth_for(None)  # streamed: bounded heap growth, as analyze does
        with src:
            context = resolve_context(src.head, _overrides(task.given), _overrides(task.manifest))
            result = analyze_blocks(src, context=context, **options)
        meta = src.head.meta
    else:
        rec = read(task.file, fs=p.fs, channel=channel, unit=p.unit)
        # a long record's arrays would otherwise fragment the heap (~1.5x peak RSS); short
        # ones reuse the heap, which is what lets two workers scale: a worker analyses many,
        # so no page faults for each one's temporaries (the rule: _memory.limit_heap_growth_for)
        if not limit_heap_growth_for(rec.n_samples):
            keep_freed_memory()
        context = resolve_context(rec, _overrides(task.given), _overrides(task.manifest))
        if task.analyzer is None:
            from bearingdiag.diagnose.pipeline import analyze
        else:
            analyze = task.analyzer
        result = analyze(rec, context=context, **options)
        meta = rec.meta
        del rec
    json_text = result.to_json()
    doc = result.to_dict()
    html_text = None
    report_error = None
    if task.html:
        try:
            from bearingdiag.report.html import render_report

            up = "../" * task.stem.count("/")
            html_text = render_report(result, title=task.file, index_href=f"{up}index.html")
        except Exception as exc:  # the analysis stands; the report is what failed
            report_error = f"HTML report failed ({type(exc).__name__}: {one_line(str(exc))})"
    ident: dict[str, Any] = {}
    if task.identify:
        from bearingdiag.history.ingest import file_sha256, identity_meta

        ident = {"content_sha256": file_sha256(task.file), "identity_meta": identity_meta(meta)}
    return Row(
        **{**base, "asset": context.asset_id},
        **summary_fields(doc),
        json_text=json_text,
        html_text=html_text,
        report_error=report_error,
        **ident,
    )


def _overrides(p: Params) -> Overrides:
    from bearingdiag.diagnose.context import Overrides

    return Overrides(
        bearing=p.bearing,
        rpm=p.rpm,
        radial_load_n=p.radial_load_n,
        axial_load_n=p.axial_load_n,
        clearance_um=p.clearance_um,
        asset_id=p.asset,
    )


def summary_fields(doc: dict[str, Any]) -> dict[str, Any]:
    """The summary columns of a ``bearingdiag.result/2`` document (missing keys → None).

    Parameters
    ----------
    doc : dict
        ``Result.to_dict()``.

    Returns
    -------
    dict
        ``fault``, ``confidence``, ``severity_class``, ``iso_zone``, ``margin_db`` (of the
        diagnosed family's evidence), ``expected_hz`` / ``found_hz`` (its fundamental),
        ``also_detected`` (secondary calls), ``rpm``, ``rpm_source``.
    """
    diag = doc.get("diagnosis") or {}
    sev = doc.get("severity") or {}
    iso = doc.get("iso10816") or {}
    op = doc.get("operating") or {}
    fault = diag.get("fault")
    margin = expected = found = None
    if fault and fault not in ("none", "unknown"):
        ev = next((e for e in doc.get("evidence") or [] if e.get("fault") == fault), {})
        margin, expected, found = ev.get("margin_db"), ev.get("expected_hz"), ev.get("found_hz")
    cls = sev.get("class")
    return {
        "fault": fault,
        "confidence": diag.get("confidence"),
        "severity_class": str(cls) if cls is not None else None,
        "iso_zone": None if iso.get("zone") is None else str(iso.get("zone")),
        "margin_db": margin,
        "expected_hz": expected,
        "found_hz": found,
        "also_detected": tuple(diag.get("also_detected") or ()),
        "rpm": op.get("rpm"),
        "rpm_source": op.get("rpm_source"),
    }


def plan(
    files: Sequence[str],
    *,
    missing: Sequence[str] = (),
    manifest: Manifest | None = None,
    given: Params | None = None,
    html: bool = True,
    analyzer: Analyzer | None = None,
    options: dict[str, Any] | None = None,
) -> list[Task]:
    """One :class:`Task` per recording, sorted by path, with command line over manifest.

    Parameters
    ----------
    files : sequence of str
        Recordings (from :func:`discover` and/or :meth:`Manifest.inputs`); duplicates dropped.
    missing : sequence of str
        Paths that do not exist (they become error rows).
    manifest : Manifest, optional
    given : Params, optional
        Command-line values.
    html : bool
        Render an HTML report per recording.
    analyzer : callable, optional
        A module-level function like :func:`bearingdiag.diagnose.pipeline.analyze`
        (default: the pipeline).
    options : dict, optional
        Keyword options for the analyzer.

    Returns
    -------
    list of Task
        Sorted by ``file``; ``stem`` is the path relative to the common folder of all inputs.
    """
    given = given or Params()
    entries: dict[str, bool] = {}
    seen_real: set[str] = set()
    for f in files:
        real = os.path.realpath(f)
        if real in seen_real:
            continue
        seen_real.add(real)
        entries.setdefault(os.path.normpath(f), False)
    for m in missing:
        entries.setdefault(os.path.normpath(m), True)
    if not entries:
        return []
    root = os.path.commonpath([os.path.dirname(_abs(f)) for f in entries])
    tasks = []
    opts = tuple(sorted((options or {}).items()))
    for f in sorted(entries):
        params, where = manifest.lookup(f) if manifest is not None else (Params(), {})
        sources = dict(where)
        sources.update(dict.fromkeys(given.given(), "command line"))
        stem = Path(os.path.relpath(_abs(f), root)).as_posix()
        tasks.append(
            Task(
                file=f,
                stem=stem,
                given=given,
                manifest=params,
                sources=sources,
                html=html,
                analyzer=analyzer,
                options=opts,
                missing=entries[f],
            )
        )
    return tasks
