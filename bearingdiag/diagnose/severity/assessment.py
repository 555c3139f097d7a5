"""The severity of one analysis: raw content → load zone → T → compensation → class.

physics.md §5.2 (raw content), §5.3 (transmission factor T, novel [N]), §5.4 (load zone, novel
[N], experimental), §3.8 (what the model shows: in realistic ranges clearance does **not**
attenuate the fault lines). Each step is one function below; :func:`assess` chains them.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any, Literal

import numpy as np

from bearingdiag.bearing.geometry import Bearing
from bearingdiag.diagnose.severity import cache as _cache
from bearingdiag.diagnose.severity.classify import (
    classify,
    clearance_source,
    cyclic_fraction,
    summary,
)
from bearingdiag.diagnose.severity.config import SeverityConfig
from bearingdiag.diagnose.severity.content import envelope_trend_bands, family_content
from bearingdiag.diagnose.severity.transmission import transmission_factor
from bearingdiag.errors import ParameterError
from bearingdiag.report.result_severity import (
    ClassThresholds,
    Compensated,
    CyclicFraction,
    EnvelopeTrend,
    FamilyContent,
    LoadZoneEstimate,
    RawSeverity,
    Severity,
    Transmission,
)

_FAMILY_KEY = {"outer": "bpfo_hz", "inner": "bpfi_hz", "ball": "bdf_hz", "cage": "ftf_hz"}


@dataclass(frozen=True)
class SeverityOptions:
    """Per-call options of :func:`assess` (the configuration holds the defaults).

    ``transmission`` overrides the configured method (``simulator``, ``quasi_static`` or
    ``none``); ``reference_clearance_um`` P_ref (default mid-CN); ``defect_width_mm`` and
    ``defect_angle_deg`` (ψ_d from the load line) the defect of the model; ``cache`` a
    :class:`~bearingdiag.diagnose.severity.cache.GCache` or ``cache_dir`` its folder, and
    ``use_cache``; ``config`` a :class:`SeverityConfig` (``AnalysisConfig.severity``) or the
    path of an analysis YAML (default: the shipped one);
    ``load_zone`` and ``use_estimated_clearance`` override ``severity.load_zone``.
    """

    transmission: Literal["simulator", "quasi_static", "none"] | None = None
    reference_clearance_um: float | None = None
    defect_width_mm: float | None = None
    defect_angle_deg: float | None = None
    cache_dir: str | Path | None = None
    cache: _cache.GCache | None = None
    use_cache: bool = True
    config: str | Path | SeverityConfig | None = None
    load_zone: bool | None = None
    use_estimated_clearance: bool | None = None

    @classmethod
    def of(cls, value: SeverityOptions | Mapping[str, Any] | None) -> SeverityOptions:
        """Options from ``None``, an instance or a mapping (unknown keys are errors)."""
        if value is None:
            return cls()
        if isinstance(value, cls):
            return value
        known = {f.name for f in fields(cls)}
        bad = sorted(set(value) - known)
        if bad:
            raise ParameterError(f"unknown severity option(s) {bad}; known: {sorted(known)}")
        return cls(**dict(value))

    def resolved_config(self) -> SeverityConfig:
        """The configuration these options name."""
        if isinstance(self.config, SeverityConfig):
            return self.config
        # the one loader (a lazy import: diagnose.config imports this package)
        from bearingdiag.diagnose.config import load_analysis_config

        return load_analysis_config(self.config).severity

    def store(self) -> _cache.GCache:
        """The cache of the transmission factor."""
        if self.cache is not None:
            return self.cache
        return _cache.GCache(self.cache_dir, enabled=self.use_cache)


def _get(obj: Any, key: str) -> Any:
    """A field of a mapping or of a typed record (the pipeline's operating point)."""
    if obj is None:
        return None
    if isinstance(obj, Mapping):
        return obj.get(key)
    return getattr(obj, key, None)


def _corrected(frequencies: Any) -> Any:
    return _get(frequencies, "corrected") or {}


def _clearance(bearing: Bearing, op: Any, notes: list[str]) -> tuple[float | None, str]:
    """The clearance to compensate to, and where it came from."""
    src = clearance_source(_get(op, "clearance_source"))
    clearance = _get(op, "clearance_um")
    if clearance is None:  # called without the pipeline's operating point
        clearance, why = bearing.default_clearance()
        src = "bearing class" if bearing.clearance_class and clearance is not None else "default"
        notes.append(f"clearance not given: {why}")
    if clearance is not None and src == "given" and clearance < 1.0:
        notes.append(
            f"a clearance of {clearance:g} µm is below any ISO 5753-1 class (the seed paper's "
            "0.2/0.5 µm are of this kind; docs/paper-notes.md §1)"
        )
    return clearance, src


def _content(
    fault: str,
    evidence: Any,
    alpha: np.ndarray | None,
    amp: np.ndarray | None,
    dc: float | None,
    frequencies: Any,
    op: Any,
    cfg: SeverityConfig,
) -> FamilyContent | None:
    """H_{K,M} of the diagnosed family at its found fundamental (expected if not found)."""
    if fault not in _FAMILY_KEY or alpha is None or amp is None:
        return None
    corr = _corrected(frequencies)
    f_exp = float(_get(corr, _FAMILY_KEY[fault]) or float("nan"))
    f_found = getattr(evidence, "found_hz", None) if evidence is not None else None
    f0 = float(f_found) if f_found else f_exp
    scale = f0 / f_exp if f_exp > 0 else 1.0
    f_mod = None
    if fault == "inner":
        f_mod = float(
            _get(corr, "shaft_hz") or _get(op, "shaft_hz") or float(_get(op, "rpm")) / 60.0
        )
    elif fault == "ball":
        f_mod = float(_get(corr, "ftf_hz")) * scale  # the cage slips with the balls
    return family_content(
        np.asarray(alpha, float),
        np.asarray(amp, float),
        float(dc or 0.0),
        fault,
        f0,
        f_mod,
        harmonics=cfg.harmonics,
        sidebands=cfg.sidebands,
        search_bins=cfg.search_bins,
        line_p_fa=cfg.line_p_fa,
    )


def _uncertainty(content: FamilyContent | None, cfg: SeverityConfig) -> tuple[float, float | None]:
    """Measurement uncertainty of S_meas (dB): noise on the lines ⊕ repeatability."""
    u_rep = float(cfg.uncertainty.repeatability_db)
    if content is None or content.h_net <= 0:
        return u_rep, None
    u_stat = 10.0 * math.log10(1.0 + content.sigma / content.h_net)
    return math.hypot(u_stat, u_rep) * float(cfg.uncertainty.coverage), u_stat


def _load_zone(
    content: FamilyContent,
    alpha: np.ndarray,
    amp: np.ndarray,
    bearing: Bearing,
    op: Any,
    cfg: SeverityConfig,
    notes: list[str],
) -> LoadZoneEstimate | None:
    """Experimental load-zone estimate of an inner-race family (physics.md §5.4)."""
    from bearingdiag.bearing.contact import hertz_constants
    from bearingdiag.diagnose.clearance import estimate_load_zone

    lz = cfg.load_zone
    load_n = _get(op, "radial_load_n")
    try:
        # K is needed only to turn the half-angle into a clearance, which needs the load
        k_n = hertz_constants(bearing).k_total if load_n is not None else None
        return estimate_load_zone(
            np.asarray(alpha, float),
            np.asarray(amp, float),
            content.f0_hz,
            float(content.f_mod_hz or 0.0),
            radial_load_n=load_n,
            n_elements=bearing.n_elements,
            k_n=k_n,
            load_exponent=bearing.load_exponent,
            m_e=lz.m_e,
            sensor_angle_deg=lz.sensor_angle_deg,
            model_sigma=lz.model_sigma,
            confidence=lz.confidence,
        )
    except ParameterError as exc:
        notes.append(f"load-zone estimate not available: {exc}")
        return None


def _transmission(
    fault: str,
    bearing: Bearing,
    op: Any,
    clearance: float | None,
    opts: SeverityOptions,
    cfg: SeverityConfig,
    notes: list[str],
    runtime: dict[str, Any] | None,
) -> Transmission | None:
    """T, T_n and T_dc at the operating point, or ``None`` with the reason in ``notes``."""
    method = opts.transmission or cfg.transmission.method
    if fault == "cage":
        notes.append("no transmission factor for a cage family (not modelled)")
        return None
    if fault not in ("outer", "inner", "ball") or method == "none":
        return None
    if clearance is None:
        notes.append("clearance unknown and the bearing has no clearance classes: no T")
        return None
    if not _get(op, "rpm"):
        notes.append("shaft speed unknown: no T")
        return None
    counters = _cache.CacheCounters()
    try:
        tr = transmission_factor(
            bearing,
            float(_get(op, "rpm")),
            fault,
            float(clearance),
            reference_clearance_um=opts.reference_clearance_um,
            bearing_load_n=_get(op, "radial_load_n"),
            clearance_source=str(_get(op, "clearance_source") or ""),
            method=method,
            defect_width_mm=opts.defect_width_mm,
            defect_angle_deg=opts.defect_angle_deg,
            cache=opts.store(),
            config=cfg,
            counters=counters,
        )
    except ParameterError as exc:
        notes.append(f"transmission factor not computed: {exc}")
        return None
    if runtime is not None:
        runtime["cache"] = counters.as_dict()
        runtime["transmission_s"] = counters.elapsed_s
    if _get(op, "axial_load_n"):
        notes.append("axial load is not modelled by the 5-DOF simulator; T is radial only")
    return tr


def _compensate(
    content: FamilyContent,
    tr: Transmission | None,
    u_db: float,
    unit: str | None,
    cfg: SeverityConfig,
    notes: list[str],
) -> tuple[Transmission | None, Compensated | None, CyclicFraction | None]:
    """Compensated content (H/T, (H/DC)/T_n) and the cyclic fraction η."""
    ceiling = cfg.ceilings.of(content.fault)
    source = "configs/analysis.yaml severity.ceilings (6205, cwru6205 preset)"
    if tr is None:
        return None, None, cyclic_fraction(content.normalised, ceiling, source, 1.0)
    u_rel = 10 ** (u_db / 10.0) - 1.0
    significant = abs(tr.value - 1.0) > u_rel
    rng = None
    if tr.spread is not None:
        rng = (content.h_net / tr.spread.t_max, content.h_net / tr.spread.t_min)
    comp = Compensated(
        h_km=content.h_net / tr.value,
        h_km_normalised=content.normalised / tr.t_normalised,
        unit=unit,
        h_km_range_over_class=rng,
    )
    if tr.g_normalised:
        ceiling = float(tr.g_normalised)
        source = "noise-free model at the operating clearance (this operating point)"
    if not significant:
        notes.append(
            f"compensation not significant: |T − 1| = {abs(tr.value - 1):.3f} is below the "
            f"measurement uncertainty ({u_db:.1f} dB ≙ {u_rel:.2f})"
        )
    tr = _replace(tr, significant=significant, uncertainty_rel=u_rel)
    return tr, comp, cyclic_fraction(content.normalised, ceiling, source, tr.t_dc)


def _raw(
    fault: str,
    evidence: Any,
    ses: tuple[np.ndarray | None, np.ndarray | None, float | None],
    frequencies: Any,
    op: Any,
    cfg: SeverityConfig,
    signal: tuple[np.ndarray | None, float | None],
    notes: list[str],
    spec: np.ndarray | None = None,
    *,
    trend: EnvelopeTrend | None = None,
) -> tuple[RawSeverity, float]:
    """The raw block (content of the winning band, trend bands) and its uncertainty (dB);
    ``spec`` is the rfft of the mean-removed ``signal`` if the caller has it, ``trend`` the
    trend bands if already computed."""
    alpha, amp, dc = ses
    band_method = getattr(evidence, "band_method", None)
    content = _content(fault, evidence, alpha, amp, dc, frequencies, op, cfg)
    unit = None
    if content is not None:
        unit = "(m/s^2)^2" if band_method != "cpw" else "relative (pre-whitened band)"
        if band_method == "cpw":
            notes.append(
                "the winning band is the cepstrally pre-whitened one: absolute SES values "
                "are relative; use the normalised content"
            )
    u_db, u_stat = _uncertainty(content, cfg)
    x, fs = signal
    if trend is None and x is not None and fs:
        trend = envelope_trend_bands(x, fs, cfg.envelope_bands_hz, spec)
    raw = RawSeverity(
        ses_dc=None if dc is None else float(dc),
        envelope_bands=trend,
        content=content,
        band_method=band_method if content is not None else None,
        unit=unit,
        margin_db=getattr(evidence, "margin_db", None) if evidence is not None else None,
        uncertainty_stat_db=u_stat,
    )
    return raw, u_db


def _estimated_clearance(
    est: LoadZoneEstimate | None,
    clearance: float | None,
    src: str,
    opts: SeverityOptions,
    cfg: SeverityConfig,
) -> tuple[float | None, str]:
    """Replace a default clearance by the load-zone estimate, only when asked and it fits."""
    use = opts.use_estimated_clearance
    use = cfg.load_zone.use_for_clearance if use is None else use
    if est is None or not use or src != "default" or est.clearance_um is None or not est.fit_ok:
        return clearance, src
    return max(est.clearance_um, 0.0), "estimated"


def _replace(tr: Transmission, **kw: Any) -> Transmission:
    from dataclasses import replace

    return replace(tr, **kw)


def assess(
    *,
    fault: str,
    evidence: Any,
    ses_alpha_hz: np.ndarray | None,
    ses_amplitude: np.ndarray | None,
    ses_dc: float | None,
    frequencies: Any,
    bearing: Bearing,
    operating: Any,
    iso_zone: str | None,
    options: SeverityOptions | Mapping[str, Any] | None = None,
    x: np.ndarray | None = None,
    fs: float | None = None,
    runtime: dict[str, Any] | None = None,
    x_spectrum: np.ndarray | None = None,
    envelope_trend: EnvelopeTrend | None = None,
) -> Severity:
    """The severity of an analysis (physics.md §5.2–5.4).

    Parameters
    ----------
    fault : str
        The verdict (``none``, ``outer``, ``inner``, ``ball``, ``cage``).
    evidence : FamilyEvidence or None
        The winning family's evidence (``found_hz``, ``margin_db``, ``band_method``,
        ``detected``).
    ses_alpha_hz, ses_amplitude, ses_dc :
        The SES of the winning band (Hz, (m/s²)², (m/s²)²).
    frequencies : mapping
        ``Result.frequencies`` (``corrected.{bpfo,bpfi,bdf,ftf,shaft}_hz``).
    bearing : Bearing
        Geometry.
    operating : mapping or typed operating point
        ``rpm``, ``radial_load_n`` (the radial load the **bearing carries**, N, shaft weight
        included), ``axial_load_n``, ``clearance_um``, ``clearance_source``.
    iso_zone : str or None
        ISO 10816-3 zone (A–D).
    options : SeverityOptions or mapping, optional
        Per-call options (:class:`SeverityOptions`).
    x, fs : optional
        The recording (m/s²) and its rate, for the gE-like envelope trend bands.
    x_spectrum : ndarray, optional
        ``scipy.fft.rfft`` of ``x`` with its mean removed, if the caller has it (the
        pipeline's record spectrum; issue 16): the trend bands then take no FFT of their own.
    envelope_trend : EnvelopeTrend, optional
        The trend bands of ``x`` already computed for this configuration's
        ``envelope_bands_hz`` (:func:`~bearingdiag.diagnose.severity.content.envelope_trend_bands`;
        the pipeline computes them alongside its other stages), used instead of ``x``.
    runtime : dict, optional
        Filled (if given) with what varies from run to run and so stays out of the
        deterministic result: ``elapsed_s``, ``transmission_s`` and ``cache`` (hits, misses,
        corrupt entries, simulations run, folder).

    Returns
    -------
    Severity
        ``to_dict()`` is the JSON ``severity`` block.

    Notes
    -----
    The clearance compensation is a second-order correction in realistic ranges (T = 1.04 for
    a 6205 C3-mid against CN-mid at 1 kN, physics.md §5.3); clearance does not attenuate fault
    lines (§3.8, §7 X3). The class thresholds are documented in ``configs/analysis.yaml``.
    """
    t0 = time.perf_counter()
    opts = SeverityOptions.of(options)
    cfg = opts.resolved_config()
    notes: list[str] = []
    clearance, src = _clearance(bearing, operating, notes)
    detected = bool(evidence is not None and getattr(evidence, "detected", False))
    ses = (ses_alpha_hz, ses_amplitude, ses_dc)
    raw, u_db = _raw(
        fault, evidence, ses, frequencies, operating, cfg, (x, fs), notes, x_spectrum,
        trend=envelope_trend,
    )  # fmt: skip
    content, unit = raw.content, raw.unit
    est = None
    use_lz = cfg.load_zone.enabled if opts.load_zone is None else opts.load_zone
    if fault == "inner" and content is not None and detected and use_lz:
        est = _load_zone(content, ses_alpha_hz, ses_amplitude, bearing, operating, cfg, notes)
        clearance, src = _estimated_clearance(est, clearance, src, opts, cfg)
    tr = _transmission(fault, bearing, operating, clearance, opts, cfg, notes, runtime)
    comp = eta = None
    if content is not None:
        tr, comp, eta = _compensate(content, tr, u_db, unit, cfg, notes)
    cls, reasons = classify(fault, detected, None if eta is None else eta.eta, iso_zone, cfg)
    if fault == "none":
        reasons.insert(0, "no fault family detected")
        if not iso_zone:
            notes.append("ISO zone unavailable: the class rests on the envelope detection alone")
    significant = bool(tr is not None and tr.significant)
    if runtime is not None:
        runtime["elapsed_s"] = time.perf_counter() - t0
    return Severity(
        fault=fault,
        severity_class=cls,
        class_reasons=tuple(reasons),
        thresholds=ClassThresholds(cfg.classes.eta_warning, cfg.classes.eta_alarm),
        iso10816_zone=iso_zone,
        clearance_um=clearance,
        clearance_source=src,
        uncertainty_db=u_db,
        raw=raw,
        summary=summary(
            fault,
            cls,
            None if eta is None else eta.eta,
            None if tr is None else tr.value,
            clearance,
            significant,
            iso_zone,
        ),
        significant=significant,
        transmission=tr,
        compensated=comp,
        cyclic_fraction=eta,
        load_zone=est,
        notes=tuple(notes),
    )


__all__ = ["SeverityOptions", "assess"]
