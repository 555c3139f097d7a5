"""Severity class from the detection, the cyclic fraction η and the ISO 10816-3 zone.

η is the share of the band's envelope power carried by the fault's periodic impacts. For a
Gaussian background of band power P_n and fault impacts of band power P_s, the SES lines scale
with P_s and the SES DC with P_s + P_n, so (H/DC)/ceiling ≈ P_s/(P_s + P_n), where the ceiling
is the noise-free model's H/DC at the operating point (the content with nothing but the fault
in the band). Clearance changes P_s of an outer-race defect (by T_dc) but not the background,
so the share is brought to the reference clearance: η = η_op/(η_op + T_dc·(1 − η_op)).
The class boundaries (configs/analysis.yaml ``severity.classes``) act on that share: [N]
heuristic, no published standard exists for SES-based severity classes.
"""

from __future__ import annotations

import math

from bearingdiag.diagnose.severity.config import SeverityConfig
from bearingdiag.report.result_severity import CLASSES, CyclicFraction

_NAMES = {"outer": "Outer-race", "inner": "Inner-race", "ball": "Rolling-element", "cage": "Cage"}


def clearance_source(source: str | None) -> str:
    """The severity's clearance vocabulary (given, estimated, bearing class, default)."""
    s = str(source or "")
    if s in ("given", "sidecar"):
        return "given"
    if s == "estimated":
        return "estimated"
    if "not stated" in s or s in ("", "unknown", "default"):
        return "default"
    if "class" in s:
        return "bearing class"
    return "default"


def share_at_reference(eta_operating: float, t_dc: float) -> float:
    """η at the reference clearance from the share at the operating one.

    The fault's band power scales with T_dc = DC(P_d)/DC(P_ref) of the model; the background
    does not: η = (η_op/T_dc)/(η_op/T_dc + 1 − η_op). A measured share of 1 or more (no
    background left by this measure: the band differs from the model's) is returned as is.

    Parameters
    ----------
    eta_operating : float
        Share of the band's envelope power at the operating clearance.
    t_dc : float
        Ratio of the model's fault band power at P_d and at P_ref.

    Returns
    -------
    float
    """
    if not (math.isfinite(eta_operating) and math.isfinite(t_dc) and t_dc > 0):
        return float("nan")
    if eta_operating >= 1.0 or eta_operating <= 0.0:
        return eta_operating
    return eta_operating / (eta_operating + t_dc * (1.0 - eta_operating))


def cyclic_fraction(
    normalised: float, ceiling: float | None, ceiling_source: str, t_dc: float
) -> CyclicFraction | None:
    """η from the measured H/DC, the model ceiling at the operating point and T_dc."""
    if ceiling is None or not (math.isfinite(ceiling) and ceiling > 0):
        return None
    if not math.isfinite(normalised):
        return None
    eta_op = normalised / ceiling
    return CyclicFraction(
        eta=share_at_reference(eta_op, t_dc),
        eta_operating=eta_op,
        ceiling=ceiling,
        ceiling_source=ceiling_source,
    )


def classify(
    fault: str,
    detected: bool,
    eta: float | None,
    iso_zone: str | None,
    cfg: SeverityConfig,
) -> tuple[str, list[str]]:
    """Class from the detection, the cyclic fraction η and the ISO zone (the worst wins)."""
    reasons: list[str] = []
    cls = "good"
    th = cfg.classes
    if detected:
        cls = "watch"
        reasons.append(f"{fault} family detected (detection rule, docs/methods.md §6)")
        if eta is not None and math.isfinite(eta):
            if eta >= th.eta_alarm:
                cls = "alarm"
                reasons.append(f"cyclic fraction η = {eta:.2f} ≥ alarm {th.eta_alarm:g}")
            elif eta >= th.eta_warning:
                cls = "warning"
                reasons.append(f"cyclic fraction η = {eta:.2f} ≥ warning {th.eta_warning:g}")
            else:
                reasons.append(f"cyclic fraction η = {eta:.2f} < warning {th.eta_warning:g}")
    if iso_zone:
        z = str(iso_zone).upper()
        zc = getattr(cfg.iso_zone_class, z, None) if z in ("A", "B", "C", "D") else None
        if zc and CLASSES.index(zc) > CLASSES.index(cls):
            cls = zc
            reasons.append(f"ISO 10816-3 zone {z}")
    return cls, reasons


def summary(
    fault: str,
    cls: str,
    eta: float | None,
    t_value: float | None,
    clearance_um: float | None,
    significant: bool,
    iso_zone: str | None,
) -> str:
    """One line: family, class, η, T and the ISO zone."""
    zone = f", ISO zone {iso_zone}" if iso_zone else ""
    if fault == "none":
        return f"No bearing fault family detected: {cls}{zone}."
    s = f"{_NAMES.get(fault, fault)} fault: {cls}"
    parts = []
    if eta is not None and math.isfinite(eta):
        parts.append(f"η = {eta:.2f}")
    if t_value is not None:
        tail = "" if significant else ", not significant"
        parts.append(f"T = {t_value:.3f} at {clearance_um:g} µm{tail}")
    if parts:
        s += " (" + "; ".join(parts) + ")"
    return s + zone + "."


__all__ = ["classify", "clearance_source", "cyclic_fraction", "share_at_reference", "summary"]
