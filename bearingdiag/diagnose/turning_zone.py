"""A load zone that turns with the inner ring (issue 14; methods.md §4, item 4): the band below
the demodulation floor on a line-contact bearing whose record shows a force turning with the
shaft."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import TYPE_CHECKING

from bearingdiag.bearing.geometry import LINE_CONTACT_EXPONENT

if TYPE_CHECKING:
    from bearingdiag.diagnose.bands import Band
    from bearingdiag.report.result import FamilyEvidence

#: the share of the confidence an inner-race series keeps where the rule applies: a healthy
#: roller's turning load zone and a spall are equally likely on what the record shows
TURNING_SHARE = 0.5


def turning_zone_applies(band: Band, load_exponent: float | None) -> bool:
    """True where :func:`turning_zone_caveat` weighs the turning load zone: the band read below
    the demodulation floor (``kurtogram-low``) on a line-contact bearing."""
    line = load_exponent is not None and abs(load_exponent - LINE_CONTACT_EXPONENT) < 1e-9
    return line and band.method == "kurtogram-low"


def turning_zone_share(
    winner: FamilyEvidence,
    bands: dict[str, Band],
    cands: Sequence[FamilyEvidence],
    load_exponent: float | None,
) -> float:
    """The share of the confidence :func:`turning_zone_caveat` leaves an inner-race winner:
    :data:`TURNING_SHARE` where it is read in a band the caveat applies to
    (:func:`turning_zone_applies`) and its series passes in no band it does not apply to
    (``cands``: the inner family's evidence in every band), else 1. A band above the floor
    where the same series passes tests the alternative there (the carrier share), so the low
    band's prior is not the record's only reading (review28 finding 7: set J's and T2's
    line-contact inner races under imbalance, 1.00 in ``kurtogram-cpw`` on main, halved when
    read in ``kurtogram-low``)."""
    if not (winner.fault == "inner" and winner.detected):
        return 1.0
    if not turning_zone_applies(bands[winner.band_method], load_exponent):
        return 1.0
    elsewhere = any(
        c.detected and not turning_zone_applies(bands[c.band_method], load_exponent) for c in cands
    )
    return 1.0 if elsewhere else TURNING_SHARE


def turning_zone_caveat(
    winner: FamilyEvidence,
    bands: dict[str, Band],
    cands: Sequence[FamilyEvidence],
    floor_hz: float,
    load_exponent: float | None,
) -> FamilyEvidence:
    """An inner-race winner read below the demodulation floor, on a line-contact bearing whose
    record shows a force turning with the shaft, keeps the share :data:`TURNING_SHARE` of its
    confidence: what a healthy bearing's load zone makes there too.

    A force that turns with the shaft (imbalance, a bent shaft: the record's 1× line) and
    outweighs the static load carries the load zone round with the inner ring; the rolling
    elements then enter it at Z·(f_s − FTF) = BPFI, as they enter a fixed zone at BPFO under a
    fixed load. For a line contact (rollers, Q ∝ δ^(10/9)) the entering element's stiffness
    ∝ δ^(1/9) switches on almost as a step, so each entry is an impact that rings the
    structure's low modes and makes the band below the floor impulsive (the load-zone entry
    of :func:`~bearingdiag.diagnose.families.flat_comb_applies`), where a ball bearing's smooth
    entry (∝ δ^(1/2)) does not pass the impulsiveness gate. Whether the turning force
    outweighs the static load the record does not say (the 1× line's force needs the
    structure's transfer), and a real inner spall under the same imbalance makes the same
    series (the independent signal model's TRB 32208 at 1207 rpm, 50 kHz, inner 1.00 on main,
    was refused by the rule of session 27): the record does not choose between the two, so the
    series is a caveat, not a refusal — as the outer race's load-zone entry on a line contact
    (``families._FLAT_CAP``): the verdict stands at even odds at most, with the note. In the
    bands above, and in those that reach below the floor from above it, the same alternative
    is weighed by the carrier share (the inner race is gated under a shaft-synchronous force);
    on a point contact the series is evidence. The share is the winner's band's own (a prior
    on what the band cannot test, like the order domain's untested carriers), not a tied
    band's caveat (:func:`~bearingdiag.diagnose.significance.tied_caveat`), and it is not
    taken where the series passes in a band above the floor too (:func:`turning_zone_share`).

    Parameters
    ----------
    winner : FamilyEvidence
        The verdict's family (with a ``share``: a joint statistic's; else returned as it is).
    bands : dict
        Band name → :class:`~bearingdiag.diagnose.bands.Band`.
    cands : sequence of FamilyEvidence
        The inner family's evidence in every band.
    floor_hz : float
        The demodulation floor (``min_band_factor`` × the highest fault frequency).
    load_exponent : float or None
        The bearing's Hertz exponent n (None: unknown, left as it is).

    Returns
    -------
    FamilyEvidence
        ``winner``, or a copy with its share times :data:`TURNING_SHARE` and a note.
    """
    if not hasattr(winner, "share") or turning_zone_share(winner, bands, cands, load_exponent) >= 1:
        return winner
    band = bands[winner.band_method]
    lo = band.center_hz - band.bandwidth_hz / 2
    note = (
        f"band starts at {lo:.0f} Hz, below {floor_hz:.0f} Hz, and the record's 1x shaft line "
        "shows a force turning with the shaft: possibly a healthy roller's turning load zone "
        "(a line-contact bearing's rollers enter a load zone turning with the inner ring at "
        f"BPFI, each entry an impact): share {TURNING_SHARE:.2f} of the confidence"
    )
    share = float(winner.share) * TURNING_SHARE
    return replace(winner, share=share, notes=(*winner.notes, note))


__all__ = ["TURNING_SHARE", "turning_zone_applies", "turning_zone_caveat", "turning_zone_share"]
