"""The analysis pipeline: the one place that wires the stages together.

recording → speed → corrected frequencies → candidate envelope bands (fast kurtogram band,
cepstrally pre-whitened full band) → squared envelope spectra → fault-family detection →
indicators, ISO 10816 zone, severity → :class:`~bearingdiag.report.result.Result`.

Each stage is its own module: :mod:`~bearingdiag.diagnose.prepare` (samples, speed, record
span), :mod:`~bearingdiag.diagnose.families` (bands, families, verdict) and
:mod:`~bearingdiag.diagnose.assemble` (indicators, ISO zone, severity, result).
Method: physics.md §4 (Randall & Antoni 2011; Antoni 2007; Smith & Randall 2015).
"""

from __future__ import annotations

import contextlib
import time
from collections.abc import Mapping
from dataclasses import replace
from typing import Any

from bearingdiag.bearing.corrected import corrected_frequencies
from bearingdiag.bearing.geometry import Bearing
from bearingdiag.diagnose import assemble as asm
from bearingdiag.diagnose._threads import Deferred, Either, SideThread, on_lane, side_lane
from bearingdiag.diagnose._threads import inline_side_stages as inline_side_stages  # batch
from bearingdiag.diagnose.bands import _most_impulsive, whitened_ahead
from bearingdiag.diagnose.config import AnalysisConfig, default_config
from bearingdiag.diagnose.context import Context, Overrides, resolve_context
from bearingdiag.diagnose.families import band_stage, detection_stage
from bearingdiag.diagnose.prepare import (
    Prepared,
    check_fs_for_any_speed,
    prepare,
    record_span,
    resolve_speed,
)
from bearingdiag.diagnose.severity import SeverityOptions
from bearingdiag.diagnose.speed_resolution import SpeedResolution
from bearingdiag.errors import ParameterError
from bearingdiag.report import result as rr
from bearingdiag.report.result_severity import EnvelopeTrend

# Every analyze needs these stages: imported with this module (scipy.fft, scipy.ndimage, the
# severity model) rather than inside the first call (issue 16); the CLI imports this module only
# when a command analyses, so `bearingdiag --help` does not pay for them.
for _stage in ("bearingdiag.dsp.envelope", "bearingdiag.dsp.kurtogram", "bearingdiag.dsp.speed",
               "bearingdiag.dsp.indicators", "bearingdiag.dsp.velocity",
               "bearingdiag.diagnose.severity", "scipy.ndimage",
               # the speed check every record without a tacho or profile runs, the band
               # stage's kurtogram selection, the shaft lines, the severity's model constants
               "bearingdiag.diagnose.order_domain", "bearingdiag.diagnose.speed_vibration",
               "bearingdiag.dsp.tacho", "bearingdiag.dsp.speed_drift",
               "bearingdiag.dsp.speed_frames", "bearingdiag.dsp.kurtogram_select",
               "bearingdiag.diagnose.machine",
               "bearingdiag.sim.params", "encodings.utf_8_sig"):  # fmt: skip
    __import__(_stage)

#: Defaults of :class:`AnalysisConfig` under their former module-level names.
MIN_PERIODS = AnalysisConfig().min_periods


#: Kept for callers of the first API: the options of :func:`analyze` are :class:`AnalysisConfig`.
AnalysisOptions = AnalysisConfig


def analyze(
    recording: Any,
    bearing: Bearing | str | None = None,
    rpm: float | None = None,
    radial_load_n: float | None = None,
    axial_load_n: float | None = None,
    clearance_um: float | None = None,
    *,
    context: Context | None = None,
    config: AnalysisConfig | None = None,
    severity: SeverityOptions | Mapping[str, Any] | None = None,
    ses_average: Any = None,
    rpm_profile: Any = None,
    tacho_ppr: int = 1,
    tacholess: str = "auto",
    **options: Any,
) -> rr.Result:
    """Diagnose one recording.

    Parameters
    ----------
    recording : Recording
        From :func:`bearingdiag.read` (``x``, ``fs``, ``unit``, ``meta``).
    bearing : Bearing or str, optional
        Geometry, a catalog name or a YAML path; default from the sidecar.
    rpm : float, optional
        Shaft speed; default from the sidecar/file, else estimated from the signal.
    radial_load_n, axial_load_n, clearance_um : float, optional
        Operating point for the corrected frequencies and severity; default from the
        sidecar, else unknown (clearance: the bearing class middle). The loads are those the
        bearing carries (N, shaft weight included), as a simulate sidecar records them.
    context : Context, optional
        The recording's context already resolved by
        :func:`bearingdiag.diagnose.context.resolve_context` (batch: with its manifest);
        exclusive with ``bearing``, ``rpm``, loads and clearance.
    config : AnalysisConfig, optional
        Every parameter of the analysis; default :func:`~bearingdiag.diagnose.config.default_config`
        (``configs/analysis.yaml``).
    severity : SeverityOptions or mapping, optional
        Per-call severity options (``transmission``, ``defect_width_mm``, ``use_cache`` …;
        :class:`bearingdiag.diagnose.severity.SeverityOptions`); the severity *configuration*
        is ``config.severity``.
    ses_average : callable, optional
        Long records (:mod:`bearingdiag.diagnose.streaming`): called as ``f(bands, fs)`` once
        the bands are chosen on the representative block, returns them with their SES averaged
        over the whole record's blocks.
    rpm_profile : SpeedCurve, optional
        The shaft speed over the record (:mod:`bearingdiag.dsp.speed`; issue 15); a
        recording's ``tacho`` channel (pulses, ``tacho_ppr`` per revolution) wins over it.
    tacho_ppr : int
        Tacho pulses per shaft revolution.
    tacholess : {"auto", "off", "force"}
        Track the speed from the vibration when the record's halves disagree (auto), never,
        or always (diagnose/order_domain.py).
    **options
        Fields of :class:`AnalysisConfig` overriding ``config`` for this call (unknown names are
        a :class:`~bearingdiag.errors.ConfigError`).

    Returns
    -------
    Result

    Notes
    -----
    The stages, in order: the recording and its speed (:mod:`~bearingdiag.diagnose.prepare`),
    the corrected frequencies, bands and families (:mod:`~bearingdiag.diagnose.families`),
    indicators, severity and the result (:mod:`~bearingdiag.diagnose.assemble`).

    References
    ----------
    Randall & Antoni, MSSP 25 (2011) 485; Antoni, MSSP 21 (2007) 108; Smith & Randall,
    MSSP 64–65 (2015) 100; physics.md §4.6 for the decision rule.
    """
    t0 = time.perf_counter()
    opts = (config or default_config()).override(**options)
    given = Overrides(
        bearing=bearing,
        rpm=rpm,
        radial_load_n=radial_load_n,
        axial_load_n=axial_load_n,
        clearance_um=clearance_um,
    )
    if context is None:
        context = resolve_context(recording, given)
    elif given != Overrides():
        raise ParameterError("pass either context= or bearing/rpm/loads/clearance, not both")
    prep = prepare(recording)
    # one second thread for the analysis: the record-only stages, then the bands' side work
    # queued behind them (diagnose/_threads.py); the lane ends with the analysis
    with side_lane():
        ind, seg, iso = ahead = _record_pieces(prep, opts)
        # the raw kurtogram's filter tables, on a process's first record of this length
        tables = _kurtogram_tables_ahead(recording, prep, context, opts, rpm_profile)
        # the band stage's whitened spectrum: computed here where this thread waits for the
        # speed stage's drift search (a Deferred piece, beside the trend bands' part)
        white = (whitened_ahead(prep.spectrum) if {"cpw", "kurtogram-cpw"} & set(opts.bands)
                 else contextlib.nullcontext())  # fmt: skip
        # the severity's trend bands but the two widest: on this thread where it would wait
        # for the second one (the speed stage's drift search); the widest beside the detection
        bands_hz = _trend_bands(severity, opts)
        rest = Deferred(_trend, prep, opts, _trend_part(bands_hz, prep.fs, widest=False))
        try:
            with white:
                speed, sdec = _speed(recording, prep, context, opts, rpm_profile, tacho_ppr,
                                     tacholess)  # fmt: skip
                return _analyze_at_speed(recording, prep, context, opts, speed, sdec, t0,
                                         severity=severity, ses_average=ses_average,
                                         ind=ind, trend=(bands_hz, rest),
                                         iso=iso, seg_spec=seg, tables=tables)  # fmt: skip
        except BaseException:
            _join(ahead)  # not left running on the record beside the caller's next analysis
            if tables is not None:
                tables.join(run=False)
            raise


def _record_pieces(prep: Prepared, opts: AnalysisConfig) -> list[Any]:
    """The indicators, the plots' band-passed signal's spectrum (None unless
    ``opts.keep_artifacts``) and the ISO zone, started on the second thread (in a lane).

    The first two read the samples only: they run there while the record's spectrum is
    computed here (:attr:`Prepared.spectrum`, computed by this call), the ISO zone then on
    that spectrum; all three before the speed stage's drift search, which this thread queues
    there only after its own first steps (the second thread was idle ~6 ms in between, the
    plots' spectrum and the ISO zone ran beside the detection and the severity; session 25's
    thread-CPU timeline)."""
    ind = SideThread(asm.indicator_block, prep.x, prep.fs, prep.relative)
    seg = SideThread(asm.band_signal_spectrum, prep.x, opts) if opts.keep_artifacts else None
    try:
        iso = SideThread(asm.iso_block, prep.x, prep.fs, opts, prep.relative, prep.spectrum)
    except BaseException:
        _join([ind, seg])
        raise
    return [ind, seg, iso]


#: whether analyses build the raw kurtogram's filter tables ahead on their second thread
#: (:func:`_kurtogram_tables_ahead`); set by an application whose process analyses one
#: record (:func:`tables_ahead`)
_AHEAD = {"on": False}
#: the raw kurtogram tree lengths whose filter tables :func:`_kurtogram_tables_ahead` had
#: built in this process (bounded: emptied when full; a length forgotten is only built ahead
#: again, a cache hit then)
_TABLES_AHEAD: set[int] = set()
_TABLES_AHEAD_MAX = 16


def tables_ahead(on: bool = True) -> None:
    """Let each analysis of this process build the raw kurtogram's filter tables on its second
    thread during the speed stage, when it is the process's first record of that length, rate
    and depth (:func:`_kurtogram_tables_ahead`); for an application whose process analyses
    one record (the CLI's ``analyze``), or that fixed the C allocator's thresholds.

    Elsewhere (a library caller analysing records in a loop under glibc's adaptive
    thresholds) the tables stay where the kurtogram builds them, on the calling thread in the
    band stage: by the order of the allocations they are what keeps that thread's heap top
    below glibc's trim threshold (2 × the largest mapped block freed so far: 12.4 MB on the
    10 s benchmark record), and built on the second thread they leave the band stage's
    temporaries at the top, ~12 MB given back at the end of every analysis and faulted in
    again by the next: ~3 000 faults per analysis in 9 of 9 fresh processes, against 4 of 20
    with the tables where they are (session 26, docs/architecture.md "Two cores, one
    process").

    Parameters
    ----------
    on : bool
        Build them ahead (True) or where the kurtogram does (False, the default).
    """
    _AHEAD["on"] = bool(on)


def _kurtogram_tables_ahead(
    recording: Any, prep: Prepared, ctx: Context, opts: AnalysisConfig, rpm_profile: Any
) -> Either | None:
    """The raw kurtogram's filter tables (:func:`bearingdiag.dsp._kurtogram_filters._responses`
    of its tree's length, with their single-precision spectra), queued on the second thread
    ahead of the speed stage's drift search where :func:`tables_ahead` allows it and this
    process has not built them yet (issue 16, the first call).

    A first analysis builds them on the calling thread at the start of the raw kurtogram, in
    the band stage, where that thread bounds the analysis and the second one ends its side
    bands early: 40–80 ms of the calling thread's CPU in a first call at load 2–7 (three
    transforms and ~12 MB of fresh memory per table; session 26: built before the call, the
    raw kurtogram band took 60 and 58 ms of CPU against 101 and 142, 49 warm). Queued behind
    the indicators and the ISO zone, the second thread builds them during the speed stage,
    whose drift search the calling thread then takes if it reaches it first (``Either``), and
    the band stage waits for them (:func:`_analyze_at_speed`). The tree's length is the raw
    kurtogram's (:func:`bearingdiag.dsp.kurtogram.fast_kurtogram`: the first
    ``kurtogram_max_samples`` samples, its depth at the highest fault frequency at the given
    speed); where the analysis reads another (the speed refined across a depth's edge, a
    curve), the tables built are only kept in the cache. The same tables the kurtogram builds,
    so the same values. None where nothing is built ahead: not allowed, off a lane, no raw
    kurtogram band, no given speed or bearing, a tacho channel or a speed curve, DRS, a tree
    outside the single-precision sizes, or tables built before."""
    if not _AHEAD["on"] or not on_lane() or "kurtogram" not in opts.bands or opts.drs:
        return None
    if ctx.rpm is None or ctx.bearing is None or rpm_profile is not None:
        return None
    if getattr(recording, "tacho", None) is not None:
        return None
    from bearingdiag.dsp import _kurtogram_tree as tree
    from bearingdiag.dsp.kurtogram import default_nlevel, tree_length

    n_k = min(prep.x.size, opts.kurtogram_max_samples)
    try:  # a failure here is the analysis' own to report, where it would arise anyway
        fr = corrected_frequencies(ctx.bearing, ctx.rpm, radial_load_n=ctx.radial_load_n,
                                   axial_load_n=ctx.axial_load_n,
                                   clearance_um=ctx.clearance_um).corrected  # fmt: skip
        f_max = max(float(fr.bpfi_hz), float(fr.bdf_hz), float(fr.bpfo_hz))
        depth = opts.nlevel or default_nlevel(n_k, prep.fs, f_max)
    except Exception:
        return None
    n_used = tree_length(n_k, depth)
    if n_used in _TABLES_AHEAD or not tree._SINGLE_MIN <= n_used <= tree._STACK_MAX:
        return None
    if len(_TABLES_AHEAD) >= _TABLES_AHEAD_MAX:
        _TABLES_AHEAD.clear()
    _TABLES_AHEAD.add(n_used)
    return Either(_kurtogram_tables, n_used)


def _kurtogram_tables(n_used: int) -> None:
    """Build (or find in the cache) the filter tables of an ``n_used``-point kurtogram tree in
    single precision; never raises (the kurtogram builds them itself where this failed)."""
    from bearingdiag.dsp._kurtogram_filters import _responses

    with contextlib.suppress(Exception):
        _responses(n_used, True).full32()


def _join(pieces: list[SideThread | None]) -> None:
    """Wait for every piece of ``pieces`` (None: none) to end (a caller leaving early)."""
    for piece in pieces:
        if piece is not None:
            piece.join()


#: the record-only stages' thread (kept under its former name)
_Side = SideThread


def _side_stages(
    prep: Prepared,
    opts: AnalysisConfig,
    severity: SeverityOptions | Mapping[str, Any] | None,
    ind: SideThread | None = None,
    bands_hz: Mapping[str, tuple[float, float]] | str | None = "all",
    iso: SideThread | None = None,
) -> asm.SideStages:
    """:func:`~bearingdiag.diagnose.assemble.side_stages` of the prepared record, with the
    trend bands ``bands_hz`` (default: all those of the severity configuration this call
    resolves to, :func:`_trend_bands`); ``ind``, ``iso``: the indicators and the ISO zone
    started ahead (:func:`~bearingdiag.diagnose.assemble.indicator_block`,
    :func:`~bearingdiag.diagnose.assemble.iso_block`)."""
    if isinstance(bands_hz, str):
        bands_hz = _trend_bands(severity, opts)
    x_sev = None if prep.relative else prep.x[: opts.segment_max_samples]
    return asm.side_stages(prep.x, prep.fs, opts, prep.relative, prep.spectrum, bands_hz, x_sev,
                           indicators=None if ind is None else ind.result(),
                           iso=None if iso is None else iso.result())  # fmt: skip


def _trend_bands(
    severity: SeverityOptions | Mapping[str, Any] | None, opts: AnalysisConfig
) -> Mapping[str, tuple[float, float]] | None:
    """The trend bands of the severity configuration this call resolves to (None when the
    call's severity options are invalid: the severity stage then reports them)."""
    try:
        return asm.severity_options(severity, opts).resolved_config().envelope_bands_hz
    except Exception:  # reported where the severity stage resolves them
        return None


#: the trend bands computed beside the detection, the widest first (the others at the speed
#: stage's fill point): the detection leaves the second thread ~6 ms idle after the widest
#: alone, where the speed stage's fill point had no time to spare (session 23's thread-CPU
#: timeline)
_SIDE_TREND_BANDS = 2


def _trend_part(
    bands_hz: Mapping[str, tuple[float, float]] | None, fs: float, *, widest: bool
) -> dict[str, tuple[float, float]] | None:
    """The :data:`_SIDE_TREND_BANDS` widest of the trend bands below Nyquist (the costliest:
    their analytic signals are the longest), or the others; None as ``bands_hz`` is."""
    if bands_hz is None:
        return None
    width = {nm: min(hi, fs / 2) - lo for nm, (lo, hi) in bands_hz.items()}
    top = set(sorted(width, key=width.__getitem__, reverse=True)[:_SIDE_TREND_BANDS])
    return {nm: b for nm, b in bands_hz.items() if (nm in top) == widest}


def _trend(
    prep: Prepared, opts: AnalysisConfig, bands_hz: Mapping[str, tuple[float, float]] | None
) -> EnvelopeTrend | None:
    """The trend bands ``bands_hz`` of the record's start the severity reads, as
    :func:`~bearingdiag.diagnose.assemble.side_stages` computes them (None where it does)."""
    from bearingdiag.diagnose.severity.content import envelope_trend_bands

    x_sev = None if prep.relative else prep.x[: opts.segment_max_samples]
    if bands_hz is None or x_sev is None or not prep.fs:
        return None
    x_spec = prep.spectrum if x_sev.size == prep.x.size else None
    return envelope_trend_bands(x_sev, prep.fs, bands_hz, x_spec)


def _merged_trend(
    bands_hz: Mapping[str, tuple[float, float]] | None,
    a: EnvelopeTrend | None,
    b: EnvelopeTrend | None,
) -> EnvelopeTrend | None:
    """The trend of every band of ``bands_hz``, in their order, from its two parts."""
    if a is None or b is None or bands_hz is None:
        return a if b is None else b
    order = list(bands_hz)
    both = sorted((*a.bands, *b.bands), key=lambda eb: order.index(eb.name))
    return replace(a, bands=tuple(both))


def _speed(
    recording: Any,
    prep: Prepared,
    ctx: Context,
    opts: AnalysisConfig,
    rpm_profile: Any,
    tacho_ppr: int,
    tacholess: str,
) -> tuple[SpeedResolution, Any]:
    """The speed the analysis uses: constant (checked against the signal) or a speed curve
    (:func:`bearingdiag.diagnose.order_domain.resolve`; issue 15)."""
    from bearingdiag.diagnose import order_domain as _od  # variable speed (issue 15)

    x, fs = prep.x, prep.fs

    def _constant_speed() -> SpeedResolution:
        if ctx.rpm is None:
            check_fs_for_any_speed(ctx.bearing, fs, x.size, prep.src, opts.fs_per_fault)
        return resolve_speed(x, fs, ctx, opts, prep.warnings, spec=prep.spectrum)

    sopts = _od.SpeedOptions(opts, rpm_profile, tacho_ppr, tacholess)
    return _od.resolve(
        recording, x, fs, ctx.rpm, prep.meta, ctx.bearing, sopts, prep.warnings, _constant_speed,
        spec=prep.spectrum,
    )  # fmt: skip


def _analyze_at_speed(
    recording: Any,
    prep: Prepared,
    ctx: Context,
    opts: AnalysisConfig,
    speed: SpeedResolution,
    sdec: Any,
    t0: float,
    *,
    severity: SeverityOptions | Mapping[str, Any] | None,
    ses_average: Any,
    ind: _Side | None = None,
    trend: tuple[Any, Deferred] | None = None,
    iso: _Side | None = None,
    seg_spec: _Side | None = None,
    tables: Either | None = None,
) -> rr.Result:
    """Frequencies, record span, bands, families, indicators, severity, result (timed);
    ``ind``, ``iso``: the indicators and the ISO zone started ahead
    (:func:`~bearingdiag.diagnose.assemble.indicator_block`,
    :func:`~bearingdiag.diagnose.assemble.iso_block` on a :class:`_Side`), else computed with
    the other record-only stages; ``seg_spec``: the piece computing
    :func:`~bearingdiag.diagnose.assemble.band_signal_spectrum` started ahead (else, when
    ``opts.keep_artifacts``, it is started after the band stage); ``trend``: the
    trend bands resolved ahead (:func:`_trend_bands`) and the :class:`Deferred` trend of all
    but the widest ones (:func:`_trend_part`), else all computed with the other record-only
    stages; ``tables``: the raw kurtogram's filter tables queued ahead
    (:func:`_kurtogram_tables_ahead`), waited for before the band stage.

    The other record-only stages (the widest trend bands; the ISO zone unless started ahead)
    start on the second thread once the bands are chosen: the detection then runs here
    beside them, while that thread
    would otherwise be idle (during the speed stage it searches the speed's drift, during the
    band stage it computes the side bands; diagnose/_threads.py)."""
    timings: dict[str, float] = {"speed": time.perf_counter() - t0}
    x, fs, b = prep.x, prep.fs, ctx.bearing
    freqs = corrected_frequencies(
        b,
        speed.rpm,
        radial_load_n=ctx.radial_load_n,
        axial_load_n=ctx.axial_load_n,
        clearance_um=ctx.clearance_um,
    )
    fr = freqs.corrected
    span = record_span(prep, fr, sdec, opts)
    t1 = time.perf_counter()
    if tables is not None:  # the raw kurtogram's tables, built ahead (_kurtogram_tables_ahead)
        tables.result()
    bs = band_stage(x, fs, span.f_max_hz, float(fr.shaft_hz), opts, sdec=sdec,
                    ses_average=ses_average, spec=prep.spectrum, fault_hz=fr)  # fmt: skip
    timings["bands"] = time.perf_counter() - t1
    if trend is None:
        side = _Side(_side_stages, prep, opts, severity, ind, "all", iso)
    else:
        side = _Side(_side_stages, prep, opts, severity, ind,
                     _trend_part(trend[0], fs, widest=True), iso)  # fmt: skip
    if seg_spec is None and opts.keep_artifacts:
        # the plots' band-passed signal's spectrum (no band needed) behind them, where the
        # second thread has time while the detection runs here
        seg_spec = _Side(asm.band_signal_spectrum, x, opts)
    t2 = time.perf_counter()
    try:
        det = detection_stage(bs, freqs, span, refined=bool(speed.rpm_refined), opts=opts,
                              x=x, fs=fs, sdec=sdec, spec=prep.spectrum,
                              load_exponent=b.load_exponent,
                              shaft_candidates=speed.shaft_candidates)  # fmt: skip
    except BaseException:
        side.join()
        if seg_spec is not None:
            seg_spec.join()
        raise
    timings["detect"] = time.perf_counter() - t2
    t3 = time.perf_counter()
    ss = side.result()
    if trend is not None:
        ss = replace(ss, envelope_trend=_merged_trend(trend[0], trend[1].result(),
                                                      ss.envelope_trend))  # fmt: skip
    ind, iso = ss.indicators, ss.iso
    timings["indicators"] = time.perf_counter() - t3
    shown = det.bands[det.win_band] if det.win_band else _most_impulsive(det.bands)
    # the plots' band-passed signal beside the severity stage (the lane's thread is idle by
    # now; the same call on the same inputs, so the same arrays)
    art = _Side(asm.artifacts, x, fs, shown, bs.kurtogram, opts, prep.spectrum, seg_spec)
    operating = asm.operating_block(speed, ctx, freqs)
    t4 = time.perf_counter()
    runtime: dict[str, Any] = {}
    x_sev = None if prep.relative else x[: opts.segment_max_samples]
    sev = asm.severity_stage(
        short=span.short, diagnosis=det.diagnosis, evidence=det.evidence, shown=shown,
        freqs=freqs, bearing=b, operating=operating, ctx=ctx, iso=iso, given=severity,
        opts=opts, x=x_sev, fs=fs, runtime=runtime,
        # the record's spectrum when the trend bands read the whole (mean-removed) record
        x_spectrum=prep.spectrum if x_sev is not None and x_sev.size == x.size else None,
        envelope_trend=ss.envelope_trend,
    )  # fmt: skip
    timings["severity"] = time.perf_counter() - t4
    if "cache" in runtime:
        timings["severity_simulations"] = float(runtime["cache"].get("simulations", 0))
    artifacts = art.result()
    timings["total"] = time.perf_counter() - t0  # the artifacts included (they were not)
    return asm.result(
        source=asm.source_block(recording, x, fs, ctx),
        bearing=b,
        operating=operating,
        freqs=freqs,
        band=asm.band_block(shown, det.bands, bs.f_lo_hz, opts),
        diagnosis=det.diagnosis,
        evidence=det.evidence,
        indicators=ind,
        iso=iso,
        severity=sev,
        warnings=prep.warnings,
        timings=timings,
        art=artifacts,
    )
