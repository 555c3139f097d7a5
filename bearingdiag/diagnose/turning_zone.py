"""A load zone that turns with the inner ring (issue 14; methods.md §4, item 4): the band below
the demodulation floor on a line-contact bearing whose record shows a force turning with the
shaft."""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

from bearingdiag.bearing.geometry import LINE_CONTACT_EXPONENT

if TYPE_CHECKING:
    from bearingdiag.diagnose.bands import Band
    from bearingdiag.diagnose.config import DetectionConfig
    from bearingdiag.diagnose.detect import FamilySpec
    from bearingdiag.report.result import FamilyEvidence

#: the refusal's reason (:data:`~bearingdiag.diagnose.verdict.REFUSAL_TESTS`)
TURNING_ZONE = "turning load zone"


def turning_zone_check(
    ev: FamilyEvidence, band: Band, floor_hz: float, load_exponent: float | None
) -> FamilyEvidence:
    """An inner-race series below the demodulation floor, on a line-contact bearing whose
    record shows a force turning with the shaft: what the healthy bearing's load zone makes.

    A force that turns with the shaft (imbalance, a bent shaft: the record's 1× line) and
    outweighs the static load carries the load zone round with the inner ring; the rolling
    elements then enter it at Z·(f_s − FTF) = BPFI, as they enter a fixed zone at BPFO under a
    fixed load. Under a fixed load a BPFO series below the floor is no evidence (it is the
    varying compliance's, :func:`~bearingdiag.diagnose.detect.varying_compliance_rule`);
    under a turning load the same holds for the BPFI series — for a line contact (rollers,
    Q ∝ δ^(10/9)) without exception: its entering element's stiffness ∝ δ^(1/9) switches on
    almost as a step, so each entry is an impact that rings the structure's low modes and
    makes the band impulsive (the load-zone entry of
    :func:`~bearingdiag.diagnose.families.flat_comb_applies`), where a ball bearing's smooth
    entry (∝ δ^(1/2)) does not pass the impulsiveness gate. Whether the
    turning force outweighs the static load the record does not say (the 1× line's force
    needs the structure's transfer), so the series is refused wherever the record's 1× line
    stands out, in the band read below the floor (``kurtogram-low``: what passes its gate is
    impulsive, and impulsive is what the entering rollers are; it has no carrier test above
    it where the floor is capped at 0.4 fs). In the bands above, and in those that reach
    below the floor from above it, the same alternative is weighed by the carrier share (the
    inner race is gated under a shaft-synchronous force, :func:`decide`); on a point contact
    the series stays evidence. Deciding by the contact and the band, not by the force, is
    what the record allows (validation.md, session 26).

    Parameters
    ----------
    ev : FamilyEvidence
        The inner-race family in ``band``.
    band : Band
    floor_hz : float
        The demodulation floor (``min_band_factor`` × the highest fault frequency).
    load_exponent : float or None
        The bearing's Hertz exponent n (None: unknown, left as it is).

    Returns
    -------
    FamilyEvidence
        ``ev``, or a copy refused (not detected, score 0) with a note.
    """
    lo = band.center_hz - band.bandwidth_hz / 2
    line = load_exponent is not None and abs(load_exponent - LINE_CONTACT_EXPONENT) < 1e-9
    if not (ev.detected and line and band.method == "kurtogram-low"):
        return ev
    note = (
        f"band starts at {lo:.0f} Hz, below {floor_hz:.0f} Hz, and the record's 1x shaft line "
        "shows a force turning with the shaft: a BPFI series there is what a healthy "
        "line-contact bearing makes when its load zone turns with the inner ring (the rollers "
        "enter it at BPFI, each entry an impact)"
    )
    return replace(ev, detected=False, score_db=0.0, notes=(*ev.notes, note))


def release_turning_zone(
    per_band: dict[str, list[FamilyEvidence]],
    bands: dict[str, Band],
    floor_hz: float,
    load_exponent: float | None,
    specs: list[FamilySpec],
    cfg: DetectionConfig,
) -> dict[str, list[FamilyEvidence]]:
    """Every band's evidence with the inner-race series :func:`turning_zone_check` refuses,
    and its lines taken from the other families of that band.

    A refused series' lines are evidence for no other family, as for the load-zone and the
    carrier refusals (:func:`~bearingdiag.diagnose.verdict.release_refused_lines`, reason
    :data:`TURNING_ZONE`): the entering rollers' BPFI comb and its ±f_s sidebands are the
    healthy bearing's kinematics, present whatever the inner family's statistic reads, so its
    lines are taken from every family, a stronger one too (a ball family read on the comb's
    sideband may pass at a smaller p than the comb's own series: more lines), and a ball
    family read on BPFI − 3·f_s is no ball fault (review26
    finding 7: set Wi's healthy FAG 807811 at 4342 rpm under imbalance, and its inner twin,
    "ball 1.00" on 485.3 Hz = BPFI − 3·f_s before; "none" now).

    Parameters
    ----------
    per_band : dict
        Band name → the families' evidence there.
    bands : dict
        Band name → :class:`~bearingdiag.diagnose.bands.Band`.
    floor_hz, load_exponent
        As :func:`turning_zone_check`.
    specs : list of FamilySpec
        The families searched (the inner race's spec and the cage rate).
    cfg : DetectionConfig

    Returns
    -------
    dict
        ``per_band`` with the refused series and the lines released (a new dict).
    """
    from bearingdiag.diagnose import verdict

    spec = next((s for s in specs if s.fault == "inner"), None)
    if spec is None:
        return per_band
    ftf = next((s.f_mod_hz for s in specs if s.fault == "ball"), None)
    ftf = ftf if cfg.statistic == "joint" else None
    out = {}
    for name, evs in per_band.items():
        inner = next((e for e in evs if e.fault == "inner"), None)
        refused = None if inner is None else turning_zone_check(inner, bands[name], floor_hz,
                                                                  load_exponent)  # fmt: skip
        if refused is None or refused is inner:
            out[name] = evs
            continue
        evs = verdict.release_refused_lines(
            evs, inner, spec, bands[name].resolution_hz, cfg, ftf, TURNING_ZONE, any_strength=True
        )
        out[name] = [refused if e.fault == "inner" else e for e in evs]
    return out


__all__ = ["TURNING_ZONE", "release_turning_zone", "turning_zone_check"]
