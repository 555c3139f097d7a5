"""The lines a detected family explains and the slip window (issue 14; methods.md §7): the
geometry of "explains", shared by :mod:`~bearingdiag.diagnose.verdict` and the gates that
release a refused series' lines."""

from __future__ import annotations

from typing import TYPE_CHECKING

from bearingdiag.diagnose.significance import LINE_PRESENT, line_over_floor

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


def sideband_orders(spec: FamilySpec) -> int:
    """The highest order m of a winner's own ±m·f_mod sidebands that are its lines (for a
    secondary call, :func:`modulation_lines`): :data:`SECONDARY_SIDEBAND_ORDERS` for an inner
    race, 3 (the ±1…3 of :func:`family_lines`) for every other family.

    An inner-race spall is carried by the shaft through a load zone fixed in space, so its
    impacts' amplitude samples the load distribution once per turn: a narrow zone (a line
    contact at a fast shaft) gives shaft-rate sidebands of high order (review26 finding 4:
    BPFI − 4·f_s). A ball's defect crosses the zone at FTF while it spins, striking either
    race at no fixed orientation, so its cage-rate modulation is no such sampling; and a ±6·FTF
    comb (FTF ≈ 0.4 f_s) round each harmonic covers lines ~FTF apart, among them a real inner
    race's (review28 finding 3: an inner race beside a ball defect lost its "also: inner").
    """
    return SECONDARY_SIDEBAND_ORDERS if spec.fault == "inner" else 3


def family_lines(
    ev: FamilyEvidence,
    spec: FamilySpec,
    k_max: int = 6,
    ftf_hz: float | None = None,
    m_max: int = 3,
) -> list[float]:
    """Frequencies a detected family explains: harmonics and their ±1..3 sidebands (of its
    own modulation ±1..``m_max``: :func:`sideband_orders` for a secondary call).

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


def modulation_lines(
    carrier: FamilyEvidence,
    carrier_spec: FamilySpec,
    other: FamilyEvidence,
    resolution_hz: float,
    cfg: DetectionConfig,
) -> frozenset[int]:
    """The lines of ``other``'s joint test that are ``carrier``'s own modulation: each on a
    harmonic k·f of ``carrier``'s found series or on one of its sidebands k·f ± m·f_mod
    (``carrier_spec.f_mod_hz``: f_s for an inner race, FTF for a ball; 1 ≤ |m| ≤
    :func:`sideband_orders`; k a harmonic ``carrier``'s joint test reads), within
    the tolerance "explains" uses (``guard_bins`` bins + 0.5 %), and — a sideband — no
    stronger over its floor than the harmonic it flanks (the nearest in m; both as
    ``carrier``'s test reads them where it reads that line, else the sideband as ``other``'s
    does: :func:`~bearingdiag.diagnose.significance.line_over_floor`).

    A defect whose impacts are amplitude-modulated — an inner-race spall turning through the
    load zone at f_s, a ball carried through it by the cage at FTF — puts that modulation's
    sidebands round every harmonic of its series (McFadden & Smith, JSV 96 (1984) 69; Randall
    & Antoni, MSSP 25 (2011) 485, §2), of many orders where the load zone is narrow (a line
    contact at a fast shaft). A sideband of an amplitude modulation is bounded by its carrier
    (methods.md §6): a line that stands over its carrier is not that modulation. Returns the
    indices in ``other.joint.lines``; empty where either family has no joint test or
    ``carrier`` no modulation.
    """
    jo, jc = getattr(other, "joint", None), getattr(carrier, "joint", None)
    f, f_mod = carrier.found_hz, carrier_spec.f_mod_hz
    if jo is None or jc is None or not f or not f_mod:
        return frozenset()
    own = [ln for ln in jc.lines if not ln.masked and ln.at_hz is not None]
    carriers = {
        int(ln.multiple): line_over_floor(ln)
        for ln in own
        if ln.order == 0 and float(ln.multiple).is_integer() and ln.multiple >= 1
    }
    m_max, out = sideband_orders(carrier_spec), set()
    for i, ln in enumerate(jo.lines):
        if ln.masked or ln.at_hz is None:
            continue
        tol = cfg.guard_bins * resolution_hz + 0.005 * ln.at_hz
        near = []
        for k, level in carriers.items():
            m = round((ln.at_hz - k * f) / f_mod)
            if abs(m) <= m_max and abs(ln.at_hz - k * f - m * f_mod) <= tol:
                near.append((abs(m), -level))
        if not near:
            continue
        m_abs, minus_level = min(near)
        read = [line_over_floor(c) for c in own if c.order and abs(c.at_hz - ln.at_hz) <= tol]
        if m_abs == 0 or (read[0] if read else line_over_floor(ln)) <= -minus_level:
            out.add(i)
    return frozenset(out)


def is_modulation(
    carrier: FamilyEvidence,
    carrier_spec: FamilySpec,
    other: FamilyEvidence,
    resolution_hz: float,
    cfg: DetectionConfig,
) -> bool:
    """True when family ``other`` is ``carrier``'s own modulation, not a fault of its own:
    every line of its joint test that is present (its normalised power over the 1 % point of
    a line's null, :data:`~bearingdiag.diagnose.significance.LINE_PRESENT`) is one of
    ``carrier``'s harmonics or modulation sidebands (:func:`modulation_lines`), and without
    them its test no longer passes. The one test of it, for every pair of families
    (:func:`~bearingdiag.diagnose.verdict.explains`, the rival of
    :func:`~bearingdiag.diagnose.verdict.rival_share`), at any significance: it reads the
    lines, not the p-values (set W's ER-10K inner race at 3749 rpm, 12 kHz: a ball series at
    10^-15097 on BPFI − k·f_s, k = 1…4, beside the inner race's 10^-10717)."""
    drop = modulation_lines(carrier, carrier_spec, other, resolution_hz, cfg)
    return bool(drop) and rests_on(other, drop, cfg)


def present_lines(ev: FamilyEvidence) -> frozenset[int]:
    """The indices of ``ev``'s joint-test lines that are present: unmasked, found, and of
    normalised power over the 1 % point of a line's null
    (:data:`~bearingdiag.diagnose.significance.LINE_PRESENT`)."""
    return frozenset(
        i
        for i, ln in enumerate(ev.joint.lines)
        if not ln.masked and ln.at_hz is not None and ln.power >= LINE_PRESENT
    )


def rests_on(ev: FamilyEvidence, lines: frozenset[int], cfg: DetectionConfig) -> bool:
    """True when family ``ev`` rests on ``lines`` (indices of its joint test's lines) alone:
    it has present lines (:func:`present_lines`), every one of them is in ``lines``, and
    without them its test no longer passes — what :func:`is_modulation` and the race-comb
    rule (:func:`~bearingdiag.diagnose.race_comb.race_modulation_rule`) ask of the lines
    another series explains."""
    present = present_lines(ev)
    if not present or not present <= lines:
        return False
    return not ev.joint.without(set(lines)).passes(ev.p_level, cfg.joint.confirm_p)


__all__ = [
    "SECONDARY_SIDEBAND_ORDERS",
    "family_lines",
    "is_modulation",
    "modulation_lines",
    "present_lines",
    "rests_on",
    "sideband_orders",
    "within_slip",
]
