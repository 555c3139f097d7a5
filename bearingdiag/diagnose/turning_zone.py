"""A load zone that turns with the inner ring (issue 14; methods.md §4, item 4): the band below
the demodulation floor on a line-contact bearing whose record shows a force turning with the
shaft."""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

from bearingdiag.bearing.geometry import LINE_CONTACT_EXPONENT

if TYPE_CHECKING:
    from bearingdiag.diagnose.bands import Band
    from bearingdiag.report.result import FamilyEvidence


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


__all__ = ["turning_zone_check"]
