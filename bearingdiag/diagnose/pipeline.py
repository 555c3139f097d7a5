"""The analysis pipeline: the one place that wires the stages together.

recording → speed → corrected frequencies → candidate envelope bands (fast kurtogram band,
cepstrally pre-whitened full band) → squared envelope spectra → fault-family detection →
indicators, ISO 10816 zone, severity → :class:`~bearingdiag.report.result.Result`.
Method: physics.md §4 (Randall & Antoni 2011; Antoni 2007; Smith & Randall 2015).
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from dataclasses import replace
from types import MappingProxyType
from typing import Any

import numpy as np

from bearingdiag._version import __version__
from bearingdiag.bearing.corrected import corrected_frequencies
from bearingdiag.bearing.geometry import Bearing
from bearingdiag.diagnose import detect
from bearingdiag.diagnose.bands import Band, _band_signal, _most_impulsive, candidate_bands
from bearingdiag.diagnose.config import AnalysisConfig, default_config
from bearingdiag.diagnose.context import Context, Overrides, Source, resolve_context, rpm_to_hz
from bearingdiag.diagnose.severity import SeverityOptions
from bearingdiag.errors import AnalysisError, ParameterError
from bearingdiag.report import result as rr
from bearingdiag.report.result import FamilyEvidence

# Every analyze needs these stages: imported with this module (scipy.fft, scipy.ndimage, the
# severity model) rather than inside the first call (issue 16); the CLI imports this module only
# when a command analyses, so `bearingdiag --help` does not pay for them.
for _stage in ("bearingdiag.dsp.envelope", "bearingdiag.dsp.kurtogram", "bearingdiag.dsp.speed",
               "bearingdiag.dsp.indicators", "bearingdiag.dsp.velocity",
               "bearingdiag.diagnose.severity", "scipy.ndimage"):  # fmt: skip
    __import__(_stage)

#: Defaults of :class:`AnalysisConfig` under their former module-level names.
MIN_PERIODS = AnalysisConfig().min_periods


#: Kept for callers of the first API: the options of :func:`analyze` are :class:`AnalysisConfig`.
AnalysisOptions = AnalysisConfig


def _to_ms2(rec: Any) -> tuple[np.ndarray, str | None]:
    from bearingdiag.io.recording import g_to_ms2

    unit = getattr(rec, "unit", "m/s^2")
    x = np.asarray(rec.x, dtype=np.float64)
    if unit == "g":
        return g_to_ms2(x), None
    if unit == "m/s^2":
        return x, None
    note = "samples are in counts (physical unit unknown): amplitudes, ISO zone and severity"
    return x, note + " are relative"


def _resolve_speed(
    x: np.ndarray,
    fs: float,
    ctx: Context,
    opts: AnalysisOptions,
    warnings: list[str],
) -> dict[str, Any]:
    """The nominal speed of the context, checked against (or, if absent, taken from) the signal."""
    from bearingdiag.dsp.speed import estimate_shaft_speed

    rpm, source = ctx.rpm, ctx.rpm_source
    est = None
    # A constant speed is resolved to ~0.01 % by 2^19 samples (10 s at 50 kHz) with peak
    # interpolation; longer records only cost memory.
    x = x[: opts.segment_max_samples]
    # the slowest speed a record can resolve: its 1x line ≥ 3 bins above DC
    rpm_min = _rpm_search_min(fs, x.size)
    try:
        if rpm is not None:
            est = estimate_shaft_speed(x, fs, rpm_nominal=rpm)
        elif rpm_min < opts.speed_search_max_rpm:
            est = estimate_shaft_speed(x, fs, rpm_range=(rpm_min, opts.speed_search_max_rpm))
    except ParameterError:
        est = None
    out: dict[str, Any] = {
        "rpm_given": rpm,
        "rpm_refined": False,
        "rpm_estimated": None,
        "rpm_confidence": None if est is None else float(est.confidence),
        "rpm_estimate_note": None,
    }
    c_min = opts.speed_confidence_min
    confident = est is not None and est.f_shaft_hz > 0 and est.confidence >= c_min
    if est is None or not est.f_shaft_hz > 0:
        out["rpm_estimate_note"] = "no shaft line found in the signal"
    elif not confident:
        # a weak comb's peak is anywhere: never shown as a speed that means something
        out["rpm_estimate_note"] = (
            f"shaft-line comb too weak: confidence {est.confidence:.2f} < {c_min}"
        )
    if rpm is None:
        if not confident:
            why = out["rpm_estimate_note"]
            raise AnalysisError(
                f"no shaft speed given and could not estimate the speed from the signal ({why}): "
                "pass --rpm"
            )
        out.update(rpm=est.rpm, rpm_source=Source.ESTIMATED, rpm_estimated=est.rpm)
        warnings.append(
            f"shaft speed estimated from the signal: {est.rpm:.1f} rpm "
            f"(confidence {est.confidence:.2f}); pass --rpm to override"
        )
        return out
    out.update(rpm=float(rpm), rpm_source=source)
    if not confident:
        warnings.append(
            f"speed check: could not estimate the speed from the signal "
            f"({out['rpm_estimate_note']}); the {source} {rpm:g} rpm is not checked"
        )
        return out
    out["rpm_estimated"] = est.rpm
    dis = est.rpm / rpm - 1.0
    out["rpm_disagreement_pct"] = 100 * dis
    if abs(dis) > opts.speed_tolerance:
        warnings.append(
            f"speed check: {source} rpm {rpm:g} but the signal's shaft line says "
            f"{est.rpm:.1f} rpm ({100 * dis:+.2f} %, confidence {est.confidence:.2f})"
        )
    elif est.confidence >= opts.speed_confidence_refine:
        # refine the nominal value with the signal's line (physics.md §4.5, §4.7)
        out["rpm"] = est.rpm
        out["rpm_refined"] = True
    return out


def _severity_options(
    given: SeverityOptions | Mapping[str, Any] | None, opts: AnalysisConfig
) -> SeverityOptions:
    """Per-call severity options, with the analysis configuration's severity section."""
    from dataclasses import replace as _replace

    so = SeverityOptions.of(given)
    return so if so.config is not None else _replace(so, config=opts.severity)


def _rpm_search_min(fs: float, n: int) -> float:
    """The slowest speed a record can resolve: its 1x line ≥ 3 bins above DC (≥ 120 rpm)."""
    return max(120.0, 1.01 * 180.0 * fs / n)


def _check_fs_for_any_speed(b: Bearing, fs: float, n: int, src: str, fs_per_fault: float) -> None:
    """With no speed given, refuse a sample rate too low for the bearing's fault frequencies
    at every speed the tacholess search could find (e.g. a time column in ms read as s)."""
    from bearingdiag.bearing.kinematics import characteristic_frequencies

    rpm_lo = _rpm_search_min(fs, n)
    f = characteristic_frequencies(b, rpm_lo)
    f_max = max(float(f.bpfi_hz), float(f.bdf_hz), float(f.bpfo_hz))
    if fs < fs_per_fault * f_max:
        raise AnalysisError(
            f"{src}: sample rate too low: fs = {fs:g} Hz cannot carry {b.name}'s fault "
            f"frequencies at any speed from {rpm_lo:.0f} rpm (highest {f_max:.1f} Hz there; "
            f"needs fs ≥ {fs_per_fault * f_max:.0f} Hz); check the time column's unit or "
            "pass --fs"
        )


def _detect_families(
    bands: dict[str, Band],
    freqs: Any,
    *,
    test_cage: bool,
    resolved: bool,
    short: bool,
    refined: bool,
    opts: AnalysisConfig,
    per: float = 1.0,
    floor_hz: float = 0.0,
) -> tuple[dict[str, Any], list[FamilyEvidence], str | None]:
    """Every family in every candidate band, then the verdict (``unknown`` when ``short``)."""
    fr = freqs.corrected
    c = freqs.corrected
    specs = detect.family_specs(
        bpfo_hz=float(c.bpfo_hz) / per,
        bpfi_hz=float(c.bpfi_hz) / per,
        bdf_hz=float(c.bdf_hz) / per,
        ftf_hz=float(c.ftf_hz) / per,
        shaft_hz=float(c.shaft_hz) / per,
        test_cage=test_cage,
    )
    cfg = opts.detection
    p_eff = cfg.p_fa / (len(specs) * len(bands))
    shaft_hz = float(fr.shaft_hz) / per
    shaft_unc = shaft_hz * (0.001 if refined else 0.003)
    per_band: dict[str, list[FamilyEvidence]] = {}
    for name, band in bands.items() if resolved else ():
        view = detect.SESView(band.alpha_hz, band.amplitude, band.resolution_hz)
        per_band[name] = [
            detect.evaluate_family(
                view,
                s,
                other_windows=detect.other_windows(view, specs, s.fault, cfg),
                shaft_hz=shaft_hz,
                shaft_unc_hz=shaft_unc,
                p_fa=p_eff,
                band_method=name,
                cfg=cfg,
            )
            for s in specs
        ]
        # below the demodulation floor a BPFO series is a loaded bearing's varying compliance
        per_band[name] = detect.varying_compliance_rule(
            per_band[name],
            band.center_hz - band.bandwidth_hz / 2,
            floor_hz,
            band.resolution_hz,
            cfg,
        )
    if resolved:
        diagnosis, evidence, win_band = _decide(per_band, bands, specs, opts)
    else:
        diagnosis, evidence, win_band = {"fault": "none", "also_detected": []}, [], None
    if short:  # the statistics stay, for information; the verdict is withheld
        diagnosis = {
            "fault": "unknown",
            "also_detected": [],
            "confidence": None,
            "reason": f"record shorter than {opts.min_periods} periods of the slowest fault "
            "frequency",
        }
    return diagnosis, evidence, win_band


def _decide(
    per_band: dict[str, list[FamilyEvidence]],
    bands: dict[str, Band],
    specs: list[detect.FamilySpec],
    opts: AnalysisOptions,
) -> tuple[dict[str, Any], list[FamilyEvidence], str | None]:
    """Best band per family among impulsive bands; strongest family wins; explain away."""
    spec_of = {s.fault: s for s in specs}
    best: dict[str, FamilyEvidence] = {}
    for fam in spec_of:
        cands = []
        for name, evs in per_band.items():
            ev = next(e for e in evs if e.fault == fam)
            if not bands[name].z >= opts.impulsive_z and ev.detected:
                ev = replace(ev, detected=False, score_db=0.0)
                ev = _with_note(ev, f"band '{name}' is not impulsive (z = {bands[name].z:.1f})")
            cands.append(ev)
        cands.sort(key=lambda e: (e.detected, e.score_db, e.margin_db), reverse=True)
        best[fam] = cands[0]
    diag, final, winner = detect.decide(best, specs, _resolution(bands, best), opts.detection)
    if winner is None:
        diag["confidence"] = _none_confidence(best)
        return diag, final, None
    others = [e for e in final if e.fault in diag["also_detected"]]
    if isinstance(winner, detect.JointEvidence):
        diag["confidence"] = detect.confidence(winner, others)
    else:
        diag["confidence"] = _confidence(winner, others)
    return diag, final, winner.band_method


def _resolution(bands: dict[str, Band], best: dict[str, FamilyEvidence]) -> float:
    return min(bands[e.band_method].resolution_hz for e in best.values())


def _with_note(ev: FamilyEvidence, note: str) -> FamilyEvidence:
    return replace(ev, notes=(*ev.notes, note))


def _confidence(winner: FamilyEvidence, others: list[FamilyEvidence]) -> float:
    """1 − p of the weakest passing harmonic, shrunk by the runner-up's share of the score."""
    passing = [h for h in winner.harmonics if h.passed]
    ratios = [10 ** (h.margin_db / 20) for h in passing]
    worst = min(ratios) if ratios else 1.0
    p = detect.rayleigh_p_value(worst, 50)
    conf = 1.0 - p
    if winner.sidebands_confirmed:
        conf = 1.0 - (1.0 - conf) * 0.5
    if others:
        s2 = max(o.score_db for o in others)
        conf *= winner.score_db / (winner.score_db + s2)
    return float(round(min(max(conf, 0.0), 1.0), 4))


def _none_confidence(best: dict[str, FamilyEvidence]) -> float:
    """Confidence in 'none': how far the strongest family is below its threshold."""
    gaps = []
    for e in best.values():
        h = e.harmonics[0] if e.harmonics else None
        if h is not None and math.isfinite(h.margin_db):
            gaps.append(h.threshold_db - h.margin_db)
    if not gaps:
        return 0.5
    g = min(gaps)
    return float(round(1.0 / (1.0 + math.exp(-g / 2.0)), 4))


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
    Longer than the other functions (≈ 170 lines of code) on purpose: it is the one place that
    wires the stages in order — context, speed, frequencies, record checks, bands
    (:func:`~bearingdiag.diagnose.bands.candidate_bands`), families, indicators, severity,
    result — and each stage is a call; splitting it further would only pass its locals around.

    References
    ----------
    Randall & Antoni, MSSP 25 (2011) 485; Antoni, MSSP 21 (2007) 108; Smith & Randall,
    MSSP 64–65 (2015) 100; physics.md §4.6 for the decision rule.
    """
    t0 = time.perf_counter()
    timings: dict[str, float] = {}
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
    ctx = context
    b = ctx.bearing
    meta = dict(getattr(recording, "meta", {}) or {})
    warnings: list[str] = list(meta.get("warnings", []))
    fs = float(recording.fs)
    x, unit_warn = _to_ms2(recording)
    if unit_warn:
        warnings.append(unit_warn)
    if x.ndim != 1 or x.size < 1024:
        raise AnalysisError(f"{_src(recording)}: recording too short ({x.size} samples)")
    if not np.all(np.isfinite(x)):
        raise AnalysisError(f"{_src(recording)}: recording contains NaN or Inf")
    x = x - x.mean()
    radial_load_n, axial_load_n = ctx.radial_load_n, ctx.axial_load_n
    from bearingdiag.diagnose import order_domain as _od  # variable speed (issue 15)

    def _constant_speed() -> dict[str, Any]:
        if ctx.rpm is None:
            _check_fs_for_any_speed(b, fs, x.size, _src(recording), opts.fs_per_fault)
        return _resolve_speed(x, fs, ctx, opts, warnings)

    sopts = _od.SpeedOptions(
        rpm_profile, tacho_ppr, tacholess, opts.speed_tolerance, opts.segment_max_samples
    )
    speed, sdec = _od.resolve(recording, x, fs, ctx.rpm, meta, b, sopts, warnings, _constant_speed)
    in_orders = sdec is not None and sdec.order_domain
    timings["speed"] = time.perf_counter() - t0
    freqs = corrected_frequencies(
        b,
        speed["rpm"],
        radial_load_n=radial_load_n,
        axial_load_n=axial_load_n,
        clearance_um=ctx.clearance_um,
    )
    fr = freqs.corrected
    f_max = max(float(fr.bpfi_hz), float(fr.bdf_hz), float(fr.bpfo_hz))
    if in_orders:  # bands and rate checks at the highest speed reached
        f_max *= sdec.stats["max_rpm"] / sdec.stats["mean_rpm"]
    f_min_race = min(float(fr.bpfo_hz), float(fr.bpfi_hz), float(fr.bdf_hz))
    need_fs = opts.fs_per_fault * f_max
    if fs < need_fs:
        raise AnalysisError(
            f"{_src(recording)}: sample rate too low: fs = {fs:g} Hz is below the "
            f"{need_fs:.0f} Hz the fault frequencies need (3 harmonics and ±3 sidebands of "
            f"{f_max:.1f} Hz, twice)"
        )
    dur = x.size / fs
    # a snapshot too short for a verdict still gets its indicators, ISO zone, kurtosis and, if
    # the SES resolves the fault lines, the per-family statistics; the verdict is "unknown"
    min_periods = opts.min_periods
    short = dur < min_periods / f_min_race
    resolved = dur >= opts.min_resolved_periods / f_min_race
    if short:
        warnings.append(
            f"short record: {dur:.3g} s is shorter than {min_periods} periods of the slowest "
            f"fault frequency ({f_min_race:.1f} Hz → {min_periods / f_min_race:.2f} s): no "
            "verdict (fault 'unknown'); indicators, ISO zone and kurtosis are given"
            + (
                ", and the per-family statistics for information only"
                if resolved
                else f"; fewer than {opts.min_resolved_periods} periods: no per-family statistics"
            )
        )
    test_cage = dur >= min_periods / float(fr.ftf_hz)
    if not test_cage and not short:
        warnings.append(
            f"record ({dur:.2f} s) shorter than {min_periods} cage periods: cage family not tested"
        )
    t1 = time.perf_counter()
    bands, kg, f_lo, alpha_max = candidate_bands(x, fs, f_max, float(fr.shaft_hz), opts)
    if ses_average is not None and not in_orders:  # a long record: SES averaged over blocks
        bands = ses_average(bands, fs)
    # in the order domain the same detector reads orders: every frequency / f_s, f_s = 1
    per = float(freqs.corrected.shaft_hz) if in_orders else 1.0
    if in_orders:
        import scipy.fft as sfft

        spec = sfft.rfft(x)
        max_order = alpha_max / float(fr.shaft_hz)
        for name in list(bands):
            bands[name] = _od.order_band(
                bands[name], spec, x.size, fs, sdec.curve, max_order, whiten=name == "cpw"
            )
        del spec
    timings["bands"] = time.perf_counter() - t1
    t2 = time.perf_counter()
    diagnosis, evidence, win_band = _detect_families(
        bands, freqs, test_cage=test_cage, resolved=resolved, short=short,
        refined=bool(speed["rpm_refined"]), opts=opts, per=per, floor_hz=f_lo,
    )  # fmt: skip
    if in_orders and resolved and not short:
        diagnosis["domain"] = "order"
        diagnosis["orders"] = _od.orders_doc(evidence)
        if not sdec.usable:
            diagnosis = {"fault": "unknown", "also_detected": [], "confidence": None,
                         "reason": sdec.reason, "domain": "order",
                         "orders": diagnosis["orders"]}  # fmt: skip
    if in_orders:
        evidence = [_od.to_hz(e, per) for e in evidence]
        bands = {  # severity and plots read Hz (at the mean speed)
            k: _od.replace(bd, alpha_hz=bd.alpha_hz * per, resolution_hz=bd.resolution_hz * per)
            for k, bd in bands.items()
        }
    from bearingdiag.diagnose.machine import machine_hints

    # shaft-synchronous lines: machine hints beside the bearing verdict, never instead of it
    # (at constant speed only: a varying speed smears the shaft orders in a plain spectrum)
    hints = (
        () if in_orders else machine_hints(x[: opts.kurtogram_max_samples], fs, float(fr.shaft_hz))
    )
    diagnosis["machine_hints"] = hints
    timings["detect"] = time.perf_counter() - t2
    t3 = time.perf_counter()
    ind = _indicator_block(x, fs, unit_warn is not None)
    iso = _iso(x, fs, opts, unit_warn is not None)
    timings["indicators"] = time.perf_counter() - t3
    shown = bands[win_band] if win_band else _most_impulsive(bands)
    operating = rr.Operating(
        rpm=float(speed["rpm"]),
        rpm_source=speed["rpm_source"],
        shaft_hz=rpm_to_hz(speed["rpm"]),
        rpm_given=speed["rpm_given"],
        rpm_refined=bool(speed["rpm_refined"]),
        rpm_estimated=speed["rpm_estimated"],
        rpm_confidence=speed["rpm_confidence"],
        rpm_estimate_note=speed["rpm_estimate_note"],
        rpm_disagreement_pct=speed.get("rpm_disagreement_pct"),
        radial_load_n=radial_load_n,
        radial_load_source=ctx.radial_load_source,
        axial_load_n=axial_load_n,
        axial_load_source=ctx.axial_load_source,
        clearance_um=freqs.clearance_um,
        clearance_source=str(ctx.clearance_source or freqs.clearance_source),
        speed_profile=speed.get("speed_profile"),
    )
    t4 = time.perf_counter()
    runtime: dict[str, Any] = {}
    if short:
        severity: Any = _not_assessed(iso.zone)
    else:
        from bearingdiag.diagnose.severity import assess

        severity = assess(
            fault=diagnosis["fault"],
            evidence=next((e for e in evidence if e.fault == diagnosis["fault"]), None),
            ses_alpha_hz=shown.alpha_hz,
            ses_amplitude=shown.amplitude,
            ses_dc=shown.dc,
            frequencies=freqs.as_dict(),
            bearing=b,
            # severity tells a stated clearance ("given") from a default one, whoever stated it
            operating={
                **operating.to_dict(),
                "clearance_source": "given" if ctx.clearance_source else freqs.clearance_source,
            },
            iso_zone=iso.zone,
            options=_severity_options(severity, opts),
            x=None if unit_warn else x[: opts.segment_max_samples],
            fs=fs,
            runtime=runtime,
        )
    timings["severity"] = time.perf_counter() - t4
    if "cache" in runtime:
        timings["severity_simulations"] = float(runtime["cache"].get("simulations", 0))
    timings["total"] = time.perf_counter() - t0
    art = rr.Artifacts()
    if opts.keep_artifacts:
        filtered, edges = _band_signal(x, fs, shown, opts)
        art = rr.Artifacts(
            ses_alpha_hz=shown.alpha_hz,
            ses_amplitude=shown.amplitude,
            ses_dc=shown.dc,
            kurtogram=kg,
            filtered=filtered,
            filtered_fs=fs,
            filtered_band_hz=edges,
            raw=x,
            raw_fs=fs,
        )
    return rr.Result(
        source=rr.Source(
            file=str(getattr(recording, "source", "")),
            channel=str(getattr(recording, "channel", "")),
            fs_hz=fs,
            unit=str(getattr(recording, "unit", "m/s^2")),
            n_samples=int(x.size),
            duration_s=dur,
            asset_id=ctx.asset_id,
            point=ctx.point,
        ),
        bearing=MappingProxyType(b.summary()),
        operating=operating,
        frequencies=MappingProxyType(freqs.as_dict()),
        band=_band_block(shown, bands, f_lo, opts),
        diagnosis=rr.Diagnosis(
            fault=diagnosis["fault"],
            confidence=diagnosis.get("confidence"),
            also_detected=tuple(diagnosis.get("also_detected") or ()),
            reason=diagnosis.get("reason"),
            machine_hints=tuple(diagnosis.get("machine_hints") or ()),
            domain=diagnosis.get("domain", "time"),
            orders=tuple(diagnosis.get("orders") or ()),
        ),
        evidence=tuple(evidence),
        indicators=ind,
        iso10816=iso,
        severity=severity,
        warnings=tuple(dict.fromkeys(warnings)),
        timings_s=timings,
        version=__version__,
        artifacts=art,
    )


def _band_block(shown: Band, bands: dict[str, Band], f_lo: float, opts: AnalysisOptions) -> rr.Band:
    return rr.Band(
        method=shown.method,
        center_hz=shown.center_hz,
        bandwidth_hz=shown.bandwidth_hz,
        level=shown.level,
        kurtosis=shown.kurtosis,
        impulsive_z=shown.z,
        impulsive=shown.z >= opts.impulsive_z,
        min_band_hz=f_lo,
        candidates=tuple(
            rr.BandCandidate(
                method=bd.method,
                center_hz=bd.center_hz,
                bandwidth_hz=bd.bandwidth_hz,
                level=bd.level,
                kurtosis=bd.kurtosis,
                impulsive_z=bd.z,
            )
            for bd in bands.values()
        ),
    )


def _indicator_block(x: np.ndarray, fs: float, relative: bool) -> rr.Indicators:
    """Indicators with their units (dimensional ones None when the unit is unknown)."""
    from bearingdiag.dsp.indicators import indicators

    i = indicators(x, fs)
    return rr.Indicators(
        rms_m_s2=None if relative else float(i.rms),
        peak_m_s2=None if relative else float(i.peak),
        mean_m_s2=None if relative else float(i.mean),
        crest_factor=float(i.crest_factor),
        kurtosis=float(i.kurtosis),
        excess_kurtosis=float(i.excess_kurtosis),
        skewness=float(i.skewness),
        impulse_factor=float(i.impulse_factor),
        shape_factor=float(i.shape_factor),
        clearance_factor=float(i.clearance_factor),
        zero_crossing_rate_hz=float(i.zero_crossing_rate_hz),
        n_samples=int(i.n),
        amplitude_unit="counts" if relative else "m/s^2",
    )


def _not_assessed(iso_zone: str | None) -> rr.SeverityNotAssessed:
    """The severity of a record too short for a verdict: none, and why."""
    return rr.SeverityNotAssessed(
        status="not assessed",
        fault="unknown",
        iso10816_zone=iso_zone,
        summary="record too short for a verdict: no severity class",
    )


def _iso(x: np.ndarray, fs: float, opts: AnalysisOptions, relative: bool) -> rr.IsoZone:
    from bearingdiag.dsp.velocity import band_velocity, iso10816_zone

    if relative:
        return rr.IsoZone(v_rms_mm_s=None, zone=None, note="unit unknown")
    band_hz = opts.iso_band_hz
    v = band_velocity(x, fs, band_hz=band_hz, unit="m/s^2")
    v_mm = float(getattr(v, "v_rms_mm_s", v))
    zone = iso10816_zone(v_mm, group=opts.iso_group, support=opts.iso_support)
    return rr.IsoZone(
        v_rms_mm_s=v_mm,
        zone=str(getattr(zone, "zone", zone)),
        group=opts.iso_group,
        support=opts.iso_support,
        band_hz=band_hz,
        edition="ISO 10816-3:2009 Annex A",
    )


def _src(rec: Any) -> str:
    return getattr(rec, "source", "") or "recording"
