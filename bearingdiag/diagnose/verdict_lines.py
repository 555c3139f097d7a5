"""The lines a detected family explains and the slip window (issue 14; methods.md §7): the
geometry of "explains", shared by :mod:`~bearingdiag.diagnose.verdict` and the gates that
release a refused series' lines."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from bearingdiag.diagnose.config import DetectionConfig
    from bearingdiag.diagnose.detect import FamilySpec
    from bearingdiag.report.result import FamilyEvidence

#: the orders of its own modulation's sidebands a winner explains of a secondary family: a
#: secondary call stands on lines the winner does not explain (issue 14 item 5), and a narrow
#: load zone (a line contact at a fast shaft) puts sidebands of high order on a race series
#: (review26 finding 4: set W's TRB 32208 inner race at 5988 rpm, "also: ball" read on
#: BPFI − 4·f_s)
SECONDARY_SIDEBAND_ORDERS = 6


def family_lines(
    ev: FamilyEvidence,
    spec: FamilySpec,
    k_max: int = 6,
    ftf_hz: float | None = None,
    m_max: int = 3,
) -> list[float]:
    """Frequencies a detected family explains: harmonics and their ±1..3 sidebands (of its
    own modulation ±1..``m_max``: :data:`SECONDARY_SIDEBAND_ORDERS` for a secondary call).

    A ball defect rides the cage in and out of the load zone, so the ball family also
    explains the cage frequency and its first harmonics (physics.md §1.1).
    """
    f = ev.found_hz if ev.found_hz else spec.f_hz
    lines = [k * f for k in range(1, k_max + 1)]
    if ftf_hz:
        # cage-rate modulation (load, cage unbalance) puts ±m·FTF sidebands on any family
        lines += [k * f + m * ftf_hz for k in range(1, 4) for m in (-3, -2, -1, 1, 2, 3)]
    if spec.f_mod_hz:
        ms = [m for m in range(-m_max, m_max + 1) if m]
        lines += [k * f + m * spec.f_mod_hz for k in range(1, 4) for m in ms]
        if spec.fault == "ball":
            lines += [k * spec.f_mod_hz for k in range(1, 4)]
    return lines


def within_slip(f: float, ref: float, resolution_hz: float, cfg: DetectionConfig) -> bool:
    """True when frequency ``f`` lies within the slip window of ``ref``: |f − ref| ≤
    ``tolerance``·ref + ``guard_bins`` SES bins.

    Rolling elements slip by 1–2 %, so a kinematic frequency is known to that tolerance only
    (Randall & Antoni 2011, §2.1), and a line is located to a bin or two of the SES. Two
    families this close explain the same lines. The one test for it (coincident share, the
    veto's families on a race series, a refused series); all in one unit (Hz or orders).
    """
    return abs(f - ref) <= cfg.tolerance * abs(ref) + cfg.guard_bins * resolution_hz


__all__ = ["SECONDARY_SIDEBAND_ORDERS", "family_lines", "within_slip"]
