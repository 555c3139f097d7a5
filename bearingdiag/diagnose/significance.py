"""Comparisons of two significances on the scale the null supports (issue 14; methods.md §6,
"What the null supports").

Two decisions compare families' or bands' p-values: which band a family is read in
(:func:`band_key`, :func:`~bearingdiag.diagnose.families.decide`) and which family is the
stronger explanation and by how much (:func:`strength`, :func:`share_against`,
:func:`as_compared`; :mod:`~bearingdiag.diagnose.verdict`). A p-value is a statement of the
fitted null, and below :data:`P_SUPPORTED` the null's floor shows nothing of its law: every
comparison caps the significance there (:func:`supported_db`), and at the cap decides by what
is not a p-value — for a band, the shares its confidence keeps there; for a rival's share, the
lines (whether the rival's explain the winner's series, the power of the harmonics). The
families' order stays the score's (:func:`strength`). All of it is decided here.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace
from typing import TYPE_CHECKING

from scipy.special import gammainccinv

from bearingdiag.diagnose.joint_null import LN2, rival_posterior, significance_db
from bearingdiag.diagnose.joint_shaft import SUPPLY_HARMONICS

if TYPE_CHECKING:
    from bearingdiag.report.result import FamilyEvidence

#: The smallest family p-value the null supports (methods.md §6, "What the null supports").
#: Every line is normalised by a Weibull law fitted to its floor, ≥ 2 × 30 bins
#: (``JointConfig.min_floor_bins`` a side): the law's tail is seen in those bins only up to
#: their largest, on average H₆₀ = Σ 1/k (k ≤ 60) = 4.68 under the fitted law. A statistic
#: whose every bin lies at that value is the deepest one the floor itself shows the law to
#: hold for; beyond it the p-value extrapolates the fitted tail. For the largest family
#: (ball: harmonics 1–4, ±1 sidebands of 1–2 and BSF, 18 bins) that is Q(18, 18 × 4.68) =
#: 10^-18.3, times the slip search's Bonferroni factor (≤ 10^2.5: the bin positions the 4th
#: harmonic visits in a 10-s record's ±2 % window): 10^-16. ``null_calibration.py`` measures
#: the null on healthy records at the family-wise level itself (a few 10^-5 per test); it says
#: nothing below it.
P_SUPPORTED = 1e-16


def supported_db(score_db: float) -> float:
    """A significance (dB, :func:`significance_db`) on the scale the null supports: capped at
    that of :data:`P_SUPPORTED` (160 dB): two bands at the cap are not told apart by their
    p-values (:func:`band_key`), nor a rival's share by them (:func:`share_against`)."""
    return min(float(score_db), SUPPORTED_DB)


def line_level_db(ev: FamilyEvidence) -> float:
    """The family's evidence that is not a p-value: the power of its harmonics present over
    their floors, in dB.

    A line of the joint statistic (:class:`~bearingdiag.diagnose.joint.LineTerm`) with
    normalised power z = (a/λ)^β over its two bins has the amplitude (z/ln 2)^(1/β) times the
    median of its floor (m = λ·(ln 2)^(1/β)), whatever the fitted tail: its power over the
    floor is (z/ln 2)^(2/β), a measurement of the SES (the baseline's line-to-median-floor
    ratio, Smith & Randall 2015), not a tail probability. The family's is the sum over the
    harmonics k·f of its series present — z above the 1 % point of a line's null
    Gamma(2, 1), 6.64 —: the series' own power. Its sidebands and the ball-spin line are left
    out: a sideband is bounded by its carrier (methods.md §6), and cage-rate sidebands come
    with any family, so a family that adds them to the same harmonics explains no more of the
    series. A family without joint lines (the per-line rule) gives its ``margin_db``.

    Parameters
    ----------
    ev : FamilyEvidence
        A family's evidence (its ``joint`` statistic read when it has one).

    Returns
    -------
    float
        dB; 0 when no harmonic is present.
    """
    jt = getattr(ev, "joint", None)
    if jt is None:
        m = float(getattr(ev, "margin_db", 0.0))
        return m if math.isfinite(m) else 0.0
    total = sum(
        (ln.power / LN2) ** (2.0 / ln.beta)
        for ln in jt.lines
        if ln.order == 0
        and ln.multiple >= 1
        and not ln.masked
        and ln.power >= _LINE_PRESENT
        and ln.beta > 0
    )
    return 10.0 * math.log10(total) if total > 0 else 0.0


def strength(ev: FamilyEvidence) -> tuple[float, float]:
    """The key the verdict orders families by (:mod:`~bearingdiag.diagnose.verdict`: the
    strongest family, "explains", a refused series): the significance the null supports
    (:func:`supported_db`), then the significance itself as a score.

    Beyond the cap the p-values are not probabilities the null supports, but −log p is still
    the statistic's measure of the lines' power over their fitted floors less a term per line
    (−ln p ≈ S − (2L − 1)·ln S + ln Γ(2L) for S ≫ 2L), and every order tried that leaves it
    out lost right calls: the harmonics' power over their floors (:func:`line_level_db`), with
    or without the fewer lines first for two families on one series, turned the quick grid's
    NSK 6203 inner race at −10 dB into "none", two paper-train records' right family into the
    other, and ADI's 600-rpm outer race into "inner" 0.5 (validation.md, session 26). So the
    order of the families is the score's; what the cap changes is how much a rival takes
    (:func:`share_against`) and which band a family is read in (:func:`band_key`)."""
    return (supported_db(ev.score_db), float(ev.score_db))


def share_against(
    winner: FamilyEvidence, rival: FamilyEvidence, rival_explains: bool | None = None
) -> float:
    """The winner's posterior share against one rival, on the significances the null supports.

    Below the cap (:data:`P_SUPPORTED`) both p-values are read as log-likelihood ratios against
    the null (:func:`rival_posterior`). A winner beyond the cap is known only to be at least
    that significant, so what is not a p-value decides: where the rival's lines do not
    explain the winner's series (``rival_explains`` False: the winner's fundamental lies on
    none of the rival's harmonics and sidebands, while the rival stands on the winner's
    comb) the winner explains more than the rival and keeps its share, and so does a winner
    whose harmonics are at least as strong as the rival's (:func:`line_level_db`). Otherwise
    the winner counts at the cap against the rival's supported significance (at the cap too:
    1/2, equal priors).

    Parameters
    ----------
    winner, rival : FamilyEvidence
        ``score_db`` (:func:`significance_db`) and, beyond the cap, the joint lines.
    rival_explains : bool, optional
        Whether the rival's lines explain the winner's fundamental
        (:func:`~bearingdiag.diagnose.verdict.family_lines`).

    Returns
    -------
    float
        The share in [0, 1].
    """
    sw, sr = supported_db(winner.score_db), supported_db(rival.score_db)
    if sw >= SUPPORTED_DB and (
        rival_explains is False or line_level_db(winner) >= line_level_db(rival)
    ):
        return 1.0
    return rival_posterior(sr - sw)


#: the significance of :data:`P_SUPPORTED` (dB)
SUPPORTED_DB = significance_db(math.log10(P_SUPPORTED))
#: a line is present when its two bins' normalised power passes the 1 % point of Gamma(2, 1)
_LINE_PRESENT = float(gammainccinv(2, 0.01))


def band_key(
    ev: FamilyEvidence, known_share: float
) -> tuple[bool, bool, float, float, float, bool, float]:
    """The order in which a family's bands are read (the first is its evidence): detected and
    not on the supply's comb, detected, the significance the null supports
    (:func:`supported_db`), then — where bands are tied beyond the cap — the share of its
    confidence the series keeps there by what the band stage knows (``known_share``: the
    load-zone rule's 1/2, a flat comb's cap, untested carriers in orders, none for a series on
    another comb; for a gated family a band whose carriers above cannot be tested counts at
    most the best share of those where they can; :func:`~bearingdiag.diagnose.families.
    decide`), then the score, a load-zone refusal shown before another undetected band, and
    the first harmonic's margin. For a gated winner the carrier share then chooses among the
    bands still tied (:func:`tied_bands`)."""
    s = supported_db(ev.score_db) if ev.detected else 0.0
    known = known_share if ev.detected and s >= SUPPORTED_DB else 1.0
    return (ev.detected and ev.explained_by != SUPPLY_HARMONICS, ev.detected, s, known,
            ev.score_db, ev.load_zone == "refused", ev.margin_db)  # fmt: skip


def tied_bands(
    cands: list[FamilyEvidence],
    known_of: Callable[[FamilyEvidence], float],
    share_of: Callable[[FamilyEvidence], FamilyEvidence],
    tested_of: Callable[[FamilyEvidence], bool],
) -> FamilyEvidence | None:
    """The band a gated winner is read in where its first bands are tied beyond the p the null
    supports: among those whose carriers above can be tested, the one whose carrier share is
    largest.

    The share of its confidence a race series keeps against a healthy bearing's varying
    compliance is read from the carriers above its band (:func:`~bearingdiag.diagnose.
    carrier.carrier_share`), so it depends on the band, and the p-values cannot weigh the bands
    there. A band with less than an octave above it (``tested_of`` False: the full-band CPW, a
    band at the top of the record) cannot show the series there or its absence; its share of
    1 is no evidence, so it neither is chosen for it nor is left for another band when it is
    the first. ``cands`` are the family's bands in :func:`band_key`'s order, ``known_of`` their
    known shares (as given to :func:`band_key`), ``share_of`` the carrier test (the evidence
    with its share multiplied). Ties of the share keep the order.

    Returns
    -------
    FamilyEvidence or None
        The band's evidence; None where the first stands.
    """
    first = cands[0] if cands else None
    if first is None or not (first.detected and supported_db(first.score_db) >= SUPPORTED_DB):
        return None
    if not tested_of(first):
        return None
    k0 = known_of(first)
    tied = [
        c
        for c in cands
        if c.detected
        and c.explained_by != SUPPLY_HARMONICS
        and supported_db(c.score_db) >= SUPPORTED_DB
        and known_of(c) == k0
        and tested_of(c)
    ]
    if len(tied) < 2:
        return None
    own = [max(float(getattr(c, "share", 1.0)), 1e-12) for c in tied]
    factor = [float(getattr(share_of(c), "share", 1.0)) / w for c, w in zip(tied, own, strict=True)]
    return tied[max(range(len(tied)), key=lambda i: (factor[i], -i))]


def as_compared(winner: FamilyEvidence, others: list[FamilyEvidence]) -> list[FamilyEvidence]:
    """The other families as the winner's confidence weighs them
    (:func:`~bearingdiag.diagnose.detect.confidence`: its posterior share against the
    strongest of them, from the difference of their significances), on the scale the null
    supports: each one's significance set to the winner's plus the difference of their
    supported significances (:func:`supported_db`), so that the share is
    :func:`share_against`'s; beside a winner beyond the cap, one whose harmonics are no
    stronger than the winner's (:func:`line_level_db`) is no alternative and is left out
    (the share itself is computed by :func:`~bearingdiag.diagnose.detect.confidence`; the
    comparison is made here, in one place)."""
    out = []
    sw = supported_db(winner.score_db)
    for o in others:
        so = supported_db(o.score_db)
        if sw >= SUPPORTED_DB and line_level_db(winner) >= line_level_db(o):
            continue
        out.append(replace(o, score_db=winner.score_db + (so - sw)))
    return out


__all__ = [
    "P_SUPPORTED",
    "SUPPORTED_DB",
    "as_compared",
    "band_key",
    "line_level_db",
    "share_against",
    "strength",
    "supported_db",
    "tied_bands",
]
