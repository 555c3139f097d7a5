"""Stage 3 and 4 of :func:`~bearingdiag.diagnose.pipeline.analyze`: indicators, ISO 10816
zone and severity of the diagnosed record, then the typed
:class:`~bearingdiag.report.result.Result` the report draws.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, fields, replace
from types import MappingProxyType
from typing import Any

import numpy as np

from bearingdiag._version import __version__
from bearingdiag.bearing.geometry import Bearing
from bearingdiag.diagnose.bands import Band, whiten
from bearingdiag.diagnose.config import AnalysisConfig
from bearingdiag.diagnose.context import Context, rpm_to_hz
from bearingdiag.diagnose.severity import SeverityOptions
from bearingdiag.diagnose.speed_resolution import SpeedResolution
from bearingdiag.report import result as rr
from bearingdiag.report.result_severity import EnvelopeTrend


def severity_options(
    given: SeverityOptions | Mapping[str, Any] | None, opts: AnalysisConfig
) -> SeverityOptions:
    """Per-call severity options, with the analysis configuration's severity section."""
    so = SeverityOptions.of(given)
    return so if so.config is not None else replace(so, config=opts.severity)


def operating_block(speed: SpeedResolution, ctx: Context, freqs: Any) -> rr.Operating:
    """The operating point the analysis used: speed (and its check), loads, clearance.

    Every field of :class:`SpeedResolution` but those marked ``metadata={"operating": False}``
    (the detection's shaft candidates) is a field of :class:`Operating` of the same name."""
    shown = (f for f in fields(speed) if f.metadata.get("operating", True))
    resolved = {f.name: getattr(speed, f.name) for f in shown}
    resolved.update(rpm=float(speed.rpm), rpm_refined=bool(speed.rpm_refined))
    return rr.Operating(
        **resolved,
        shaft_hz=rpm_to_hz(speed.rpm),
        radial_load_n=ctx.radial_load_n,
        radial_load_source=ctx.radial_load_source,
        axial_load_n=ctx.axial_load_n,
        axial_load_source=ctx.axial_load_source,
        clearance_um=freqs.clearance_um,
        clearance_source=str(ctx.clearance_source or freqs.clearance_source),
    )


def severity_stage(
    *,
    short: bool,
    diagnosis: Mapping[str, Any],
    evidence: list[Any],
    shown: Band,
    freqs: Any,
    bearing: Bearing,
    operating: rr.Operating,
    ctx: Context,
    iso: rr.IsoZone,
    given: SeverityOptions | Mapping[str, Any] | None,
    opts: AnalysisConfig,
    x: np.ndarray | None,
    fs: float,
    runtime: dict[str, Any],
    x_spectrum: np.ndarray | None = None,
    envelope_trend: EnvelopeTrend | None = None,
) -> Any:
    """The severity of the diagnosed family (:func:`bearingdiag.diagnose.severity.assess`), or
    "not assessed" for a record too short for a verdict; ``x`` None when the unit is unknown,
    ``x_spectrum`` its rfft (mean removed) if the caller has it, ``envelope_trend`` the
    severity's trend bands of ``x`` if already computed (:func:`side_stages`)."""
    if short:
        return not_assessed(iso.zone)
    from bearingdiag.diagnose.severity import assess

    return assess(
        fault=diagnosis["fault"],
        evidence=next((e for e in evidence if e.fault == diagnosis["fault"]), None),
        ses_alpha_hz=shown.alpha_hz,
        ses_amplitude=shown.amplitude,
        ses_dc=shown.dc,
        frequencies=freqs.as_dict(),
        bearing=bearing,
        # severity tells a stated clearance ("given") from a default one, whoever stated it
        operating={
            **operating.to_dict(),
            "clearance_source": "given" if ctx.clearance_source else freqs.clearance_source,
        },
        iso_zone=iso.zone,
        options=severity_options(given, opts),
        x=x,
        fs=fs,
        runtime=runtime,
        x_spectrum=x_spectrum,
        envelope_trend=envelope_trend,
    )


@dataclass(frozen=True)
class SideStages:
    """What depends on the record alone: its indicators, ISO zone and the severity's
    envelope trend bands (None when not computed ahead)."""

    indicators: rr.Indicators
    iso: rr.IsoZone
    envelope_trend: EnvelopeTrend | None


def side_stages(
    x: np.ndarray,
    fs: float,
    opts: AnalysisConfig,
    relative: bool,
    spec: np.ndarray,
    trend_bands_hz: Mapping[str, tuple[float, float]] | None,
    x_sev: np.ndarray | None,
    *,
    indicators: rr.Indicators | None = None,
    iso: rr.IsoZone | None = None,
) -> SideStages:
    """Indicators and ISO zone (``indicators``, ``iso`` if already computed:
    :func:`indicator_block`, :func:`iso_block`) and (for ``trend_bands_hz``) the trend bands
    of ``x_sev`` (the start of ``x`` the severity reads; its rfft is ``spec`` when it is the
    whole record)."""
    from bearingdiag.diagnose.severity.content import envelope_trend_bands

    trend = None
    if trend_bands_hz is not None and x_sev is not None and fs:
        x_spec = spec if x_sev.size == x.size else None
        trend = envelope_trend_bands(x_sev, fs, trend_bands_hz, x_spec)
    ind = indicator_block(x, fs, relative) if indicators is None else indicators
    iso = iso_block(x, fs, opts, relative, spec) if iso is None else iso
    return SideStages(ind, iso, trend)


def artifacts(
    x: np.ndarray,
    fs: float,
    shown: Band,
    kurtogram: Any,
    opts: AnalysisConfig,
    spec: np.ndarray | None = None,
    seg_spec: Any = None,
) -> rr.Artifacts:
    """The arrays the plots draw (empty unless ``opts.keep_artifacts``); ``spec`` is
    ``scipy.fft.rfft(x)`` if the caller has it, ``seg_spec`` the spectrum of the start of
    the record the band-passed signal is drawn from
    (:func:`band_signal_spectrum`), or a piece computing it (its
    ``result()`` is read)."""
    if not opts.keep_artifacts:
        return rr.Artifacts()
    if seg_spec is not None and hasattr(seg_spec, "result"):
        seg_spec = seg_spec.result()
    filtered, edges = _band_signal(x, fs, shown, opts, spec, seg_spec)
    return rr.Artifacts(
        ses_alpha_hz=shown.alpha_hz,
        ses_amplitude=shown.amplitude,
        ses_dc=shown.dc,
        kurtogram=kurtogram,
        filtered=filtered,
        filtered_fs=fs,
        filtered_band_hz=edges,
        raw=x,
        raw_fs=fs,
    )


def source_block(recording: Any, x: np.ndarray, fs: float, ctx: Context) -> rr.Source:
    """Where the record came from and its shape."""
    return rr.Source(
        file=str(getattr(recording, "source", "")),
        channel=str(getattr(recording, "channel", "")),
        fs_hz=fs,
        unit=str(getattr(recording, "unit", "m/s^2")),
        n_samples=int(x.size),
        duration_s=x.size / fs,
        asset_id=ctx.asset_id,
        point=ctx.point,
    )


def diagnosis_block(diagnosis: Mapping[str, Any]) -> rr.Diagnosis:
    """The verdict mapping of the detection stage as the typed block."""
    return rr.Diagnosis(
        fault=diagnosis["fault"],
        confidence=diagnosis.get("confidence"),
        also_detected=tuple(diagnosis.get("also_detected") or ()),
        reason=diagnosis.get("reason"),
        machine_hints=tuple(diagnosis.get("machine_hints") or ()),
        domain=diagnosis.get("domain", "time"),
        orders=tuple(diagnosis.get("orders") or ()),
    )


def result(
    *,
    source: rr.Source,
    bearing: Bearing,
    operating: rr.Operating,
    freqs: Any,
    band: rr.Band,
    diagnosis: Mapping[str, Any],
    evidence: list[Any],
    indicators: rr.Indicators,
    iso: rr.IsoZone,
    severity: rr.Severity | rr.SeverityNotAssessed,
    warnings: list[str],
    timings: dict[str, float],
    art: rr.Artifacts,
) -> rr.Result:
    """The :class:`~bearingdiag.report.result.Result` of one analysis (warnings deduplicated)."""
    return rr.Result(
        source=source,
        bearing=MappingProxyType(bearing.summary()),
        operating=operating,
        frequencies=MappingProxyType(freqs.as_dict()),
        band=band,
        diagnosis=diagnosis_block(diagnosis),
        evidence=tuple(evidence),
        indicators=indicators,
        iso10816=iso,
        severity=severity,
        warnings=tuple(dict.fromkeys(warnings)),
        timings_s=timings,
        version=__version__,
        artifacts=art,
    )


def band_block(shown: Band, bands: dict[str, Band], f_lo: float, opts: AnalysisConfig) -> rr.Band:
    """The band shown (the winner's, else the most impulsive) and every candidate."""
    return rr.Band(
        method=shown.method,
        center_hz=shown.center_hz,
        bandwidth_hz=shown.bandwidth_hz,
        level=shown.level,
        kurtosis=shown.kurtosis,
        impulsive_z=shown.z,
        impulsive=shown.z >= opts.impulsive_z,
        min_band_hz=f_lo,
        cells_searched=shown.multiplicity,
        candidates=tuple(
            rr.BandCandidate(
                method=bd.method,
                center_hz=bd.center_hz,
                bandwidth_hz=bd.bandwidth_hz,
                level=bd.level,
                kurtosis=bd.kurtosis,
                impulsive_z=bd.z,
                cells_searched=bd.multiplicity,
            )
            for bd in bands.values()
        ),
    )


def indicator_block(x: np.ndarray, fs: float, relative: bool) -> rr.Indicators:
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


def not_assessed(iso_zone: str | None) -> rr.SeverityNotAssessed:
    """The severity of a record too short for a verdict: none, and why."""
    return rr.SeverityNotAssessed(
        status="not assessed",
        fault="unknown",
        iso10816_zone=iso_zone,
        summary="record too short for a verdict: no severity class",
    )


def iso_block(
    x: np.ndarray,
    fs: float,
    opts: AnalysisConfig,
    relative: bool,
    spec: np.ndarray | None = None,
) -> rr.IsoZone:
    """The ISO 10816-3 zone of the band velocity RMS (none when the unit is unknown);
    ``spec`` is ``scipy.fft.rfft(x)`` if the caller has it."""
    from bearingdiag.dsp.velocity import band_velocity, iso10816_zone

    if relative:
        return rr.IsoZone(v_rms_mm_s=None, zone=None, note="unit unknown")
    band_hz = opts.iso_band_hz
    v = band_velocity(x, fs, band_hz=band_hz, unit="m/s^2", spec=spec)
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


def band_signal_spectrum(x: np.ndarray, opts: AnalysisConfig) -> np.ndarray | None:
    """``scipy.fft.rfft`` of the start of the record :func:`_band_signal` band-passes, or None
    when that start is the whole record (whose spectrum the pipeline has): it depends on no
    band, so it is computed before the band to draw is known (diagnose/pipeline.py)."""
    import scipy.fft as sfft

    seg = x[: min(x.size, opts.filtered_max_samples)]
    return None if seg.size == x.size else sfft.rfft(seg)


def _band_signal(
    x: np.ndarray,
    fs: float,
    band: Band,
    opts: AnalysisConfig,
    spec: np.ndarray | None = None,
    seg_spec: np.ndarray | None = None,
) -> tuple[np.ndarray, tuple[float, float]]:
    """The start of the record band-passed in ``band`` with the SES's own spectral mask
    (pre-whitened first for the ``cpw`` band), for the report to draw. ``spec``:
    ``scipy.fft.rfft(x)`` if the caller has it (copied when the start is the whole record);
    ``seg_spec``: :func:`band_signal_spectrum` if the caller has it (copied)."""
    import scipy.fft as sfft

    seg = x[: min(x.size, opts.filtered_max_samples)]
    if spec is not None and seg.size == x.size:
        spec = np.array(spec)
    elif seg_spec is not None:
        spec = np.array(seg_spec)
    else:
        spec = sfft.rfft(seg)
    if band.method == "cpw":
        spec = whiten(spec)
    lo = max(band.center_hz - band.bandwidth_hz / 2, 0.0)
    hi = min(band.center_hz + band.bandwidth_hz / 2, fs / 2)
    f = np.arange(spec.size) * fs / seg.size
    spec[(f < lo) | (f > hi)] = 0.0
    return sfft.irfft(spec, n=seg.size), (float(lo), float(hi))
