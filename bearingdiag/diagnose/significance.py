"""Comparisons of two significances on the scale the null supports (issue 14; methods.md §6,
"What the null supports").

Three decisions compare families' or bands' p-values: which band a family is read in
(:func:`band_key`, :func:`~bearingdiag.diagnose.families.decide`), which family is the stronger
(the score itself; :mod:`~bearingdiag.diagnose.verdict`) and by how much
(:func:`share_against`, :func:`as_compared`, :func:`posterior_at_the_cap`). A p-value is a
statement of the fitted null, and below :data:`P_SUPPORTED` the null's floor shows nothing of
its law: two readings beyond it are tied (:func:`supported_db`). **A tie may add a caveat,
never remove one.** The family, its band and the secondary calls stay those the scores give
(the statistic's own order: every other order tried lost right calls, validation.md session
26), and the confidence is the smallest that the tied readings give: a family read beyond the
cap in several bands keeps the smallest share a test made in any of them shows
(:func:`tied_caveat`: the load-zone rule's 1/2, the carrier share, the slip window's 1/2), and
a winner's share against a rival, or its posterior against the strongest other family, is the
smaller of the scores' and the lines' reading (the rival's lines, the power of the harmonics).
All of it is decided here."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import replace
from typing import TYPE_CHECKING

from scipy.special import gammainccinv

from bearingdiag.diagnose.joint_null import LN2, rival_posterior, significance_db
from bearingdiag.diagnose.joint_shaft import SUPPLY_HARMONICS

if TYPE_CHECKING:
    from bearingdiag.diagnose.joint import LineTerm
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
        line_over_floor(ln)
        for ln in jt.lines
        if ln.order == 0 and ln.multiple >= 1 and not ln.masked and ln.power >= LINE_PRESENT
    )
    return 10.0 * math.log10(total) if total > 0 else 0.0


def line_over_floor(ln: LineTerm) -> float:
    """One joint line's power over the median of its floor, (z/ln 2)^(2/β) (0 without a
    fitted floor): the measurement :func:`line_level_db` sums, the same for any line."""
    return (ln.power / LN2) ** (2.0 / ln.beta) if ln.beta > 0 else 0.0


def share_against(
    winner: FamilyEvidence, rival: FamilyEvidence, rival_explains: bool | None = None
) -> float:
    """The winner's posterior share against one rival, on the significances the null supports.

    Below the cap (:data:`P_SUPPORTED`) both p-values are read as log-likelihood ratios against
    the null (:func:`rival_posterior`). A winner beyond the cap is known only to be at least
    that significant, so the lines are read as well: where the rival's lines do not explain
    the winner's series (``rival_explains`` False: the winner's fundamental lies on none of
    the rival's harmonics and sidebands, while the rival stands on the winner's comb), or the
    winner's harmonics are at least as strong as the rival's (:func:`line_level_db`), the
    lines give the winner its whole share; otherwise they give the share of the supported
    significances (at the cap 1/2, equal priors). A tie beyond the cap may add a caveat,
    never remove one: the share is the smaller of this reading and the scores'. A real ADI
    inner race at a stated speed 1 % low (``adi_2400_hir``, called outer at 10^-19.9 beside a
    ball series at 10^-98.6 on its sideband comb) kept the scores' share 0.0000; the lines
    alone had given it 1.0.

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
    by_scores = rival_posterior(float(rival.score_db) - float(winner.score_db))
    sw, sr = supported_db(winner.score_db), supported_db(rival.score_db)
    if sw >= SUPPORTED_DB and (
        rival_explains is False or line_level_db(winner) >= line_level_db(rival)
    ):
        return by_scores
    return min(by_scores, rival_posterior(sr - sw))


#: the significance of :data:`P_SUPPORTED` (dB)
SUPPORTED_DB = significance_db(math.log10(P_SUPPORTED))
#: a line is present when its two bins' normalised power passes the 1 % point of Gamma(2, 1)
LINE_PRESENT = float(gammainccinv(2, 0.01))


def more_significant(log10_p_a: float, log10_p_b: float) -> bool:
    """Whether a reading at log10 p ``log10_p_a`` is more significant than one at
    ``log10_p_b`` on the scale the null supports (:func:`supported_db`): two readings beyond
    :data:`P_SUPPORTED` are tied, so neither is (the near and far carriers of
    :func:`~bearingdiag.diagnose.order_carrier.order_carrier_share`)."""
    a = supported_db(significance_db(float(log10_p_a)))
    b = supported_db(significance_db(float(log10_p_b)))
    return a > b


def band_key(ev: FamilyEvidence) -> tuple[bool, bool, float, bool, float]:
    """The order in which a family's bands are read (the first is its evidence): detected and
    not on the supply's comb, detected, the score, a load-zone refusal shown before another
    undetected band, and the first harmonic's margin. Bands tied beyond the cap keep the
    scores' order (the capped significance, :func:`supported_db`, rises with the score, so it
    orders no differently), so the band, and with it the verdict, is the one the statistic
    reads; a caveat another tied band shows enters the confidence (:func:`tied_caveat`).

    The families are ordered by the score too (:mod:`~bearingdiag.diagnose.verdict`: the
    strongest family, "explains", a refused series). Beyond the cap the p-values are not
    probabilities the null supports, but −log p is still the statistic's measure of the
    lines' power over their fitted floors less a term per line (−ln p ≈ S − (2L − 1)·ln S +
    ln Γ(2L) for S ≫ 2L), and every order tried that leaves it out lost right calls: the
    harmonics' power over their floors (:func:`line_level_db`), with or without the fewer
    lines first for two families on one series, turned the quick grid's NSK 6203 inner race
    at −10 dB into "none", two paper-train records' right family into the other, and ADI's
    600-rpm outer race into "inner" 0.5 (validation.md, session 26). What the cap changes is
    the confidence, and only down (:func:`share_against`, :func:`tied_caveat`,
    :func:`posterior_at_the_cap`)."""
    return (ev.detected and ev.explained_by != SUPPLY_HARMONICS, ev.detected, ev.score_db,
            ev.load_zone == "refused", ev.margin_db)  # fmt: skip


def tied_caveat(
    winner: FamilyEvidence,
    cands: Sequence[FamilyEvidence],
    band_share: Callable[[FamilyEvidence], tuple[float, str | None]],
) -> FamilyEvidence:
    """The winner with the caveat of every band its family is read in beyond the p the null
    supports: the smallest share a tied band shows.

    A family's series read beyond :data:`P_SUPPORTED` in two bands is read there equally well:
    the p-values cannot say which band's reading is the record's. What each band's tests find
    beside the p-value — the load-zone rule's 1/2, the carrier share (the series absent from
    the whitened carriers above the band, what a healthy loaded bearing's varying compliance
    makes; :func:`~bearingdiag.diagnose.carrier.carrier_share`), the slip window's 1/2 — is
    evidence about the record, so a caveat found in one of them stands: the confidence keeps
    the smallest share among them. A share that stands for a test not made is no evidence,
    either way: a band whose carriers above cannot be tested (its share 1, review26 finding 8)
    brings no precedence, since only the smallest share counts, and the 1/2 of a flat comb in
    a band that is not impulsive or of the order domain's untested carriers stays that band's
    own (``band_share`` leaves it out), and where the winner's own band found its series in
    the carriers above it (impacts ring them, a varying compliance does not), a higher tied
    band's carriers above that hold nothing lie beyond the modes the impacts ring: no caveat
    either (``band_share`` leaves its carrier share out; review27 finding 2, the quick grid's
    wide 0.53 mm spalls). The band and the verdict are the scores'
    (:func:`band_key`); only the confidence moves, and only down. Choosing the band with the
    largest share instead (session 26) raised four healthy 5-DOF alarms of the held-out sweep
    from 0.50-0.88 to 1.00: read in the band below the floor, whose carriers above hold the
    varying compliance's own lines.

    Parameters
    ----------
    winner : FamilyEvidence
        The verdict's family as the verdict left it (its ``share`` already holds the caveats
        of its own band and the rivals).
    cands : sequence of FamilyEvidence
        The family's evidence in every band (``band_method`` names the band).
    band_share : callable
        A band's share by its own tests and the note that says why (None where it is whole).

    Returns
    -------
    FamilyEvidence
        ``winner``, its share multiplied by the smallest tied share over its own band's, with
        a note naming that band, where that is smaller.
    """
    own = next((c for c in cands if c.band_method == winner.band_method), None)
    if own is None or not (own.detected and supported_db(own.score_db) >= SUPPORTED_DB):
        return winner
    tied = [
        c
        for c in cands
        if c is not own
        and c.detected
        and c.explained_by is None
        and supported_db(c.score_db) >= SUPPORTED_DB
    ]
    if not tied:
        return winner
    f_own = band_share(own)[0]
    got = [(*band_share(c), c) for c in tied]
    f, why, c = min(got, key=lambda g: g[0])
    if not f_own > 0.0 or f >= f_own - 1e-9:
        return winner
    note = (
        f"read beyond the p the null supports (1e-16) in band '{c.band_method}' too (log10 p "
        f"{-c.score_db / 10:.1f} against {-own.score_db / 10:.1f} here), which the p-values "
        f"cannot tell from this band's reading: its caveat stands"
        + (f" ({why})" if why else "")
        + f": share {f:.2f} there against {f_own:.2f} here, {f / f_own:.2f} of the confidence"
    )
    share = float(getattr(winner, "share", 1.0)) * f / f_own
    return replace(winner, share=share, notes=(*winner.notes, note))


def as_compared(winner: FamilyEvidence, others: list[FamilyEvidence]) -> list[FamilyEvidence]:
    """The other families as the winner's confidence weighs them by the lines
    (:func:`~bearingdiag.diagnose.detect.confidence`: its posterior share against the
    strongest of them, from the difference of their significances), on the scale the null
    supports: each one's significance set to the winner's plus the difference of their
    supported significances (:func:`supported_db`), so that the share is
    :func:`share_against`'s lines' reading; beside a winner beyond the cap, one whose
    harmonics are no stronger than the winner's (:func:`line_level_db`) is no alternative and
    is left out. :func:`posterior_at_the_cap` takes the smaller of this reading and the
    scores'."""
    out = []
    sw = supported_db(winner.score_db)
    for o in others:
        so = supported_db(o.score_db)
        if sw >= SUPPORTED_DB and line_level_db(winner) >= line_level_db(o):
            continue
        out.append(replace(o, score_db=winner.score_db + (so - sw)))
    return out


def posterior_at_the_cap(
    winner: FamilyEvidence,
    others: list[FamilyEvidence],
    confidence: Callable[[FamilyEvidence, list[FamilyEvidence]], float],
) -> float:
    """The winner's confidence against the other detected families
    (:func:`~bearingdiag.diagnose.detect.confidence`, which computes the posterior) as the
    smaller of the scores' reading (``others`` as they are) and the lines' reading beyond the
    cap (:func:`as_compared`): a tie beyond :data:`P_SUPPORTED` may add a caveat, never remove
    one."""
    return min(confidence(winner, others), confidence(winner, as_compared(winner, others)))


__all__ = [
    "LINE_PRESENT",
    "P_SUPPORTED",
    "SUPPORTED_DB",
    "as_compared",
    "band_key",
    "line_level_db",
    "line_over_floor",
    "posterior_at_the_cap",
    "share_against",
    "supported_db",
    "tied_caveat",
]
