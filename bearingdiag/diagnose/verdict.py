"""The verdict between fault families (physics.md §4.6 rule 6; docs/methods.md §7).

Which detected family explains which (a family whose fundamental sits on another's harmonics or
sidebands, the other being at least as strong), the lines of a weaker family that the winner
explains (not counted twice), and the verdict: the strongest family nobody explains; a cage
series alone is a ball defect's cage-rate modulation (issue 14.4). Moved out of
:mod:`bearingdiag.diagnose.detect` (size rule, issue 13), which still exposes these names.
References: Randall & Antoni, MSSP 25 (2011) 485; Smith & Randall, MSSP 64–65 (2015) 100.
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from bearingdiag.diagnose.joint import JointEvidence, significance_db
from bearingdiag.diagnose.joint_evidence import SHAFT_HARMONICS
from bearingdiag.diagnose.joint_null import rival_posterior
from bearingdiag.diagnose.joint_shaft import SUPPLY_HARMONICS
from bearingdiag.diagnose.race_comb import RACE_COMB
from bearingdiag.diagnose.significance import line_level_db, share_against
from bearingdiag.diagnose.verdict_cage import ball_from_cage, outer_cage
from bearingdiag.diagnose.verdict_lines import (
    family_lines,
    is_modulation,
    sideband_orders,
    within_slip,
)
from bearingdiag.report.result import FamilyEvidence

if TYPE_CHECKING:
    from bearingdiag.diagnose.bands import Band
    from bearingdiag.diagnose.detect import DetectionConfig, FamilySpec


def explains(
    a: FamilyEvidence,
    a_spec: FamilySpec,
    b: FamilyEvidence,
    resolution_hz: float,
    cfg: DetectionConfig,
    ftf_hz: float | None = None,
) -> bool:
    """True when family ``a`` explains ``b``: ``b``'s fundamental lies on one of ``a``'s lines
    and ``a`` is at least as strong (a weaker family never explains a stronger one away).

    Two exceptions: a ball defect's cage-rate modulation makes FTF lines that may be stronger
    than the ball lines themselves (physics.md §1.1), so a detected ball family explains the
    cage lines whatever their strength; and a family confirmed by its own sidebands explains
    a stronger one whose sidebands are missing (rule 5 of §4.6).
    """
    if b.found_hz is None:
        return False
    if is_modulation(a, a_spec, b, resolution_hz, cfg):
        return True  # whatever the two scores: b stands on a's own modulation's lines
    # A family that shows its own modulation pattern (±f_s for an inner race, ±FTF for a
    # ball) explains a stronger line of a family whose pattern is missing: an inner-race
    # defect under a fixed load is always modulated by the shaft (physics.md §4.6 rule 5).
    pattern_wins = a.sidebands_confirmed and bool(b.sidebands) and not b.sidebands_confirmed
    if (
        a.score_db < b.score_db
        and not (a.fault == "ball" and b.fault == "cage")
        and not (pattern_wins)
    ):
        return False
    lines = np.array(family_lines(a, a_spec, ftf_hz=ftf_hz))
    tol = cfg.guard_bins * resolution_hz + 0.005 * b.found_hz
    return bool(lines.size and np.min(np.abs(lines - b.found_hz)) <= tol)


def explain_away(
    weaker: FamilyEvidence,
    stronger: FamilyEvidence,
    stronger_spec: FamilySpec,
    resolution_hz: float,
    cfg: DetectionConfig,
    ftf_hz: float | None = None,
    m_max: int = 3,
) -> FamilyEvidence:
    """Drop harmonics of ``weaker`` that coincide with lines of ``stronger`` (§4.6 rule 6;
    ``m_max``: :func:`family_lines`).

    A harmonic whose found peak lies within ``guard_bins`` bins (plus 0.5 % of its frequency)
    of a line the stronger family explains is not independent evidence; the harmonic rule is
    then re-applied to what remains.
    """
    lines = np.array(family_lines(stronger, stronger_spec, ftf_hz=ftf_hz, m_max=m_max))
    return _explain_away_lines(weaker, stronger, lines, resolution_hz, cfg)


def _explain_away_lines(
    weaker: FamilyEvidence,
    stronger: FamilyEvidence,
    lines: np.ndarray,
    resolution_hz: float,
    cfg: DetectionConfig,
) -> FamilyEvidence:
    """:func:`explain_away` against a given set of ``stronger``'s lines (Hz)."""
    if isinstance(weaker, JointEvidence) and weaker.joint is not None:
        return _explain_away_joint(weaker, stronger, lines, resolution_hz, cfg)
    kept = []
    for h in weaker.harmonics:
        if h.passed and h.found_hz is not None and lines.size:
            tol = cfg.guard_bins * resolution_hz + 0.005 * h.found_hz
            if np.min(np.abs(lines - h.found_hz)) <= tol:
                h = replace(h, passed=False, masked_by=f"explained by {stronger.fault}")
        kept.append(h)
    detected = kept[0].passed and any(h.passed for h in kept[1:3])
    if detected:
        return replace(weaker, harmonics=tuple(kept))
    return replace(
        weaker,
        harmonics=tuple(kept),
        detected=False,
        score_db=0.0,
        explained_by=stronger.fault if weaker.detected else weaker.explained_by,
    )


def _explain_away_joint(
    weaker: JointEvidence,
    stronger: FamilyEvidence,
    lines: np.ndarray,
    resolution_hz: float,
    cfg: DetectionConfig,
) -> FamilyEvidence:
    """The joint test of ``weaker`` without its lines that ``stronger`` explains."""
    jt = weaker.joint
    assert jt is not None
    drop = set()
    for i, ln in enumerate(jt.lines):
        if ln.at_hz is None or ln.masked or not lines.size:
            continue
        tol = cfg.guard_bins * resolution_hz + 0.005 * ln.at_hz
        if np.min(np.abs(lines - ln.at_hz)) <= tol:
            drop.add(i)
    if not drop:
        return weaker
    jt2 = jt.without(drop)
    det = jt2.passes(weaker.p_level, cfg.joint.confirm_p)
    note = f"{len(drop)} line(s) explained by {stronger.fault}"
    if det:
        return replace(
            weaker,
            joint=jt2,
            p_value=jt2.p_value,
            score_db=significance_db(jt2.log10_p),
            notes=(*weaker.notes, note),
        )
    return replace(
        weaker,
        joint=jt2,
        p_value=jt2.p_value,
        detected=False,
        score_db=0.0,
        explained_by=stronger.fault if weaker.detected else weaker.explained_by,
        notes=(*weaker.notes, note),
    )


#: A gate refusing a series (``reason``) → (its test holds for any family's lines, its test)
REFUSAL_TESTS: dict[str, tuple[bool, str]] = {
    "low carriers": (True, "the carrier veto (nothing of it rings above the band)"),
    "varying compliance": (True, "the load-zone rule (nothing above, its first lines there)"),
    "deterministic": (False, "the random-part gate (the race family's harmonics only)"),
}


def release_refused_lines(
    evs: list[FamilyEvidence],
    refused: FamilyEvidence,
    spec: FamilySpec,
    resolution_hz: float,
    cfg: DetectionConfig,
    ftf_hz: float | None,
    reason: str,
) -> list[FamilyEvidence]:
    """``evs`` with the lines of a refused series taken from the weaker families that read them.

    When a gate refuses a detected series (a healthy bearing's varying compliance, a
    deterministic series), its lines are not evidence for another family either: as between
    detected families, each weaker joint family has the coincident lines explained away
    (:func:`explain_away`), and one left undetected is marked ``explained_by=reason``.

    A family on the refused series itself (:func:`same_series`) is retested whatever its
    score where the gate's test holds for any family's lines (:data:`REFUSAL_TESTS`; the
    random-part gate tests the race families it gates only, so a true ball fault whose 2·BSF
    is within the slip window of BPFO is not refused by it): it stays detected only on what
    the refused family does not explain (:func:`family_lines`), else it is refused with it
    as undecidable (issue 14.4: indistinguishable families are "undecidable", not a call).
    """
    lines = np.array(family_lines(refused, spec, ftf_hz=ftf_hz))
    out = list(evs)
    for j, other in enumerate(out):
        if not (
            other.fault != refused.fault and other.detected and isinstance(other, JointEvidence)
        ):
            continue
        same = REFUSAL_TESTS.get(reason, (True, reason))[0] and same_series(
            other, refused, resolution_hz, cfg
        )
        if other.score_db <= refused.score_db or same:
            kept = _explain_away_joint(other, refused, lines, resolution_hz, cfg)
            if not kept.detected:
                kept = replace(kept, explained_by=reason)
                if same:
                    kept = _with_note(kept, _undecidable_note(other, refused, reason, spec))
            out[j] = kept
    return out


def same_series(
    ev: FamilyEvidence, ref: FamilyEvidence, resolution_hz: float, cfg: DetectionConfig
) -> bool:
    """True when ``ev`` found its series within the slip window of the series ``ref`` found
    (:func:`within_slip`): the two families read the same lines (the paper-train unit's
    2·BSF is 0.9 % from its BPFO, so its ball family's harmonics *are* the BPFO comb)."""
    f, f_ref = ev.found_hz, ref.found_hz
    return bool(f and f_ref) and within_slip(float(f), float(f_ref), resolution_hz, cfg)


def _undecidable_note(ev: FamilyEvidence, ref: FamilyEvidence, why: str, spec: FamilySpec) -> str:
    """Why a family on a refused series is refused with it (the gate's :data:`REFUSAL_TESTS`)."""
    return (
        f"undecidable against {ref.fault}: its series (found {spec.fmt(ev.found_hz)}) is the "
        f"{ref.fault} series (found {spec.fmt(ref.found_hz)}, within the slip window) refused "
        f"as {why} by {REFUSAL_TESTS.get(why, (True, why))[1]}, and what it has without that "
        "series' lines (harmonics, cage-rate sidebands) does not pass: refused with it"
    )


def _with_note(ev: FamilyEvidence, note: str) -> FamilyEvidence:
    return replace(ev, notes=(*ev.notes, note))


def _shaft_only(ev: FamilyEvidence) -> bool:
    """A series detected on lines the shaft comb may make at a speed the record did not
    confirm (:func:`~bearingdiag.diagnose.joint_evidence._joint_evidence`), or on the
    supply's harmonics (:func:`~bearingdiag.diagnose.families.supply_comb_check`): lines of
    the machine, not of the bearing; or on an undecidable race series' own comb
    (:func:`~bearingdiag.diagnose.race_comb.race_modulation_rule`): that race's or a ball's."""
    return ev.explained_by in (SHAFT_HARMONICS, SUPPLY_HARMONICS, RACE_COMB)


def decide(
    best: dict[str, FamilyEvidence],
    specs: list[FamilySpec],
    resolution_hz: float,
    cfg: DetectionConfig,
    ball_by_band: dict[str, FamilyEvidence] | None = None,
) -> tuple[dict, list[FamilyEvidence], FamilyEvidence | None]:
    """The verdict from each family's evidence (physics.md §4.6 rule 6).

    A family whose fundamental sits on another detected family's lines (harmonics,
    sidebands; for a ball defect also the cage lines) — while the converse does not hold — is
    explained by it. The winner is the strongest family nobody explains; FTF lines also come
    with race and ball faults (cage-rate load modulation), so the cage wins only when no race
    or rolling-element family is detected, and then (joint statistic) its FTF series is read
    as a ball defect's modulation (:func:`ball_from_cage`): the verdict is "ball", never
    "cage". The other families' harmonics that coincide with the winner's lines are then not
    counted (:func:`explain_away`).

    Parameters
    ----------
    best : dict
        Family → its evidence in its best band.
    specs : list of FamilySpec
    resolution_hz : float
        Finest SES resolution of the bands compared (Hz).
    cfg : DetectionConfig
    ball_by_band : dict, optional
        Band method → the ball family's evidence in that band: a cage series read as a ball
        defect takes the ball evidence of the cage series' own band.

    Returns
    -------
    diagnosis : dict
        ``fault`` and ``also_detected`` (the caller adds a confidence).
    evidence : list of FamilyEvidence
        In the order of ``specs``, with ``explained_by`` set where it applies.
    winner : FamilyEvidence or None
    """
    spec_of = {s.fault: s for s in specs}
    # the joint statistic's explanation also covers cage-rate sidebands of every family
    ftf = next((s.f_mod_hz for s in specs if s.fault == "ball"), None)
    ftf = ftf if cfg.statistic == "joint" else None
    detected = sorted((e for e in best.values() if e.detected), key=lambda e: -e.score_db)
    if not detected:
        return {"fault": "none", "also_detected": []}, [best[f] for f in spec_of], None
    explained_by = shared_line_verdicts(detected, spec_of, resolution_hz, cfg, ftf)
    # a series on what may be the shaft comb at an unconfirmed speed explains, is never called
    on_shaft = {e.fault for e in detected if _shaft_only(e)}
    explained_by.update({e.fault: e.explained_by for e in detected if e.fault in on_shaft})
    for b_ev in detected:
        for a_ev in detected:
            if a_ev is b_ev or explained_by.get(a_ev.fault) == b_ev.fault:
                continue
            a_spec, b_spec = spec_of[a_ev.fault], spec_of[b_ev.fault]
            if explains(a_ev, a_spec, b_ev, resolution_hz, cfg, ftf) and not explains(
                b_ev, b_spec, a_ev, resolution_hz, cfg, ftf
            ):
                explained_by.setdefault(b_ev.fault, a_ev.fault)
    # (a family explained by such a series rides on what may be the shaft comb too)
    primary = [e for e in detected if e.fault not in explained_by] or [
        e for e in detected if e.fault not in on_shaft and explained_by.get(e.fault) not in on_shaft
    ]
    if not primary:
        final_none = [
            replace(e, detected=False, score_db=0.0) if e.detected else e
            for e in (best[f] for f in spec_of)
        ]
        return {"fault": "none", "also_detected": []}, final_none, None
    primary.sort(key=lambda e: e.fault == "cage")
    winner = primary[0]
    final = {}
    for fam, ev in best.items():
        if fam != winner.fault and ev.detected:
            w_spec = spec_of[winner.fault]
            ev = explain_away(ev, winner, w_spec, resolution_hz, cfg, ftf, sideband_orders(w_spec))
            if ev.detected and fam in explained_by:
                ev = replace(ev, detected=False, score_db=0.0, explained_by=explained_by[fam])
            if ev.detected and fam == "cage" and winner.fault == "outer":
                ev = outer_cage(ev)
        final[fam] = ev
    if winner.fault == "cage" and "ball" in final and cfg.statistic == "joint":
        # the ball evidence of the band the cage series was found in, so that the winner's
        # band (drawn, and read by the severity) is the impulsive one that carries the series
        ball = (ball_by_band or {}).get(winner.band_method, final["ball"])
        unit = spec_of["cage"].unit
        winner, final["ball"], final["cage"] = ball_from_cage(ball, winner, unit=unit)
    if cfg.statistic == "joint":
        won = coincident_share(winner, specs, resolution_hz, cfg)
        won = rival_share(won, best, final, resolution_hz, cfg, spec_of=spec_of, ftf_hz=ftf)
        if won is not winner:
            final[winner.fault] = won if final.get(winner.fault) is winner else final[winner.fault]
            winner = won
    also = [f for f, e in final.items() if e.detected and f != winner.fault]
    return {"fault": winner.fault, "also_detected": also}, [final[f] for f in spec_of], winner


def shared_line_verdicts(
    detected: list[FamilyEvidence],
    spec_of: dict[str, FamilySpec],
    resolution_hz: float,
    cfg: DetectionConfig,
    ftf_hz: float | None,
) -> dict[str, str]:
    """Families explained by another because they stand only on the lines the two share.

    A line that two families both predict is not evidence for either (physics.md §4.6 rules
    5–6): each detected pair is judged on the lines the other's harmonic series does *not*
    explain (:func:`explain_away`'s tolerance; harmonics only: the ±m·FTF sideband comb of
    :func:`family_lines` is dense enough to cover any family's fundamental). When one
    family still passes on its own lines and the other does not — nothing at its
    fundamental, say, as for an inner-race series whose 2nd and 4th harmonics are an outer
    race's 3rd and 6th (BPFI/BPFO ≈ 1.5 on many bearings, so 2·BPFI ≈ 3·BPFO) — the latter
    is explained by the former, whatever their scores. When both or neither pass, the pair
    is left to :func:`explains` (strength, modulation pattern).

    Returns
    -------
    dict
        Explained family → the family that explains it.
    """

    def harmonics(ev: FamilyEvidence) -> np.ndarray:
        f = ev.found_hz if ev.found_hz else spec_of[ev.fault].f_hz
        return f * np.arange(1, 7)

    out: dict[str, str] = {}
    for i, a in enumerate(detected):
        for b in detected[i + 1 :]:
            a_own = _explain_away_lines(a, b, harmonics(b), resolution_hz, cfg).detected
            b_own = _explain_away_lines(b, a, harmonics(a), resolution_hz, cfg).detected
            if a_own and not b_own:
                out.setdefault(b.fault, a.fault)
            elif b_own and not a_own:
                out.setdefault(a.fault, b.fault)
    return out


def coincident_share(
    winner: FamilyEvidence,
    specs: list[FamilySpec],
    resolution_hz: float,
    cfg: DetectionConfig,
) -> FamilyEvidence:
    """The winner's share against another family whose kinematics put it on the same series.

    When another race or rolling-element family's predicted fundamental lies within the slip
    window of the series the winner found (rolling elements slip by 1–2 %, so a kinematic
    frequency is known to that tolerance only; Randall & Antoni 2011, §2.1), both families
    explain the same harmonic series: a railway roller bearing whose 2·BSF is within 1 % of
    its BPFO is one. Their shared lines are equally likely under either, and the lines only
    one of them predicts (±FTF sidebands) are made by both — cage-rate modulation puts them on
    any family (:func:`family_lines`) — so the verdict keeps the share 1/2 of the posterior
    (equal priors, as :func:`ball_from_cage` does against the cage), and says why. The verdict
    itself is the stronger family still.

    Parameters
    ----------
    winner : FamilyEvidence
        The verdict's family (a :class:`JointEvidence` with a found fundamental, else returned
        unchanged).
    specs : list of FamilySpec
        Every family's predicted frequency (Hz, or orders in the order domain).
    resolution_hz : float
        The SES bin width; ``guard_bins`` of it widen the slip window.
    cfg : DetectionConfig
        ``tolerance`` (the slip window) and ``guard_bins``.

    Returns
    -------
    FamilyEvidence
        ``winner`` itself, or a copy with ``share`` halved and a note naming the coincident
        family.
    """
    f_w = winner.found_hz
    if not (isinstance(winner, JointEvidence) and f_w):
        return winner
    for s in specs:
        if s.fault in (winner.fault, "cage"):
            continue
        if within_slip(f_w, s.f_hz, resolution_hz, cfg):
            note = (
                f"indistinguishable from {s.fault}: its predicted {s.fmt(s.f_hz)} lies within "
                f"the slip window of the series found at {s.fmt(f_w)}; the shared lines decide "
                "nothing: share 0.50 of the confidence"
            )
            return replace(winner, share=winner.share * 0.5, notes=(*winner.notes, note))
    return winner


def rival_share(
    winner: FamilyEvidence,
    best: dict[str, FamilyEvidence],
    final: dict[str, FamilyEvidence],
    resolution_hz: float,
    cfg: DetectionConfig,
    *,
    spec_of: dict[str, FamilySpec] | None = None,
    ftf_hz: float | None = None,
) -> FamilyEvidence:
    """The winner's share against a family it removed through its sideband comb only.

    Explaining away (:func:`explain_away`) takes from a weaker family the lines that fall on
    the winner's lines, its ±1…3 shaft- or cage-rate sidebands of harmonics 1–3 included:
    those lines must not be counted twice. But that comb is dense — 36 sidebands and 6
    harmonics, each ±0.5 % wide, cover almost any fundamental (:func:`shared_line_verdicts`
    judges pairs on harmonics only for that reason) — so a family removed by it is not
    shown to be the winner's: it stood on lines the winner's harmonic series does not
    explain. Shared lines decide nothing (physics.md §4.6 rules 5–6): the family that was
    detected in its own band and still passes against the winner's harmonics 1–6 stays a
    rival in the posterior, with its significance as its log-likelihood ratio against the
    null (equal priors, as in :func:`~bearingdiag.diagnose.detect.confidence`): the winner
    keeps the share 1/(1 + 10^((s_r − s_w)/10)) and a note names the rival. The verdict is
    not changed (the stronger family still wins, and the rival is not reported as a
    secondary call, which needs lines of its own).

    Parameters
    ----------
    winner : FamilyEvidence
        The verdict's family (a :class:`JointEvidence` with a found fundamental, else returned
        unchanged).
    best : dict
        Family → its evidence in its best band, before the verdict.
    final : dict
        Family → its evidence after the verdict (explained lines removed).
    resolution_hz : float
        Finest SES resolution of the bands compared (Hz).
    cfg : DetectionConfig

    Returns
    -------
    FamilyEvidence
        ``winner`` itself, or a copy with ``share`` multiplied by its posterior against the
        strongest rival and a note naming it.
    """
    f_w = winner.found_hz
    if not (isinstance(winner, JointEvidence) and f_w):
        return winner
    harmonics = f_w * np.arange(1, 7)
    rivals = [
        ev
        for fam, ev in best.items()
        if fam not in (winner.fault, "cage")
        and ev.detected
        and not final[fam].detected
        and _explain_away_lines(ev, winner, harmonics, resolution_hz, cfg).detected
    ]
    w_spec = (spec_of or {}).get(winner.fault)
    own = [r for r in rivals if w_spec and is_modulation(winner, w_spec, r, resolution_hz, cfg)]
    if own:  # the winner's own modulation sidebands are its evidence, not a rival's
        rivals = [r for r in rivals if r not in own]
        winner = _with_note(winner, _modulation_note(own, w_spec))
    if not rivals:
        return winner
    r = max(rivals, key=lambda e: e.score_db)
    explains_w = None
    if spec_of is not None and r.fault in spec_of:
        lines = np.array(family_lines(r, spec_of[r.fault], ftf_hz=ftf_hz))
        tol = cfg.guard_bins * resolution_hz + 0.005 * f_w
        explains_w = bool(lines.size and np.min(np.abs(lines - f_w)) <= tol)
    post = share_against(winner, r, explains_w)
    by_lines = ""
    if post < rival_posterior(r.score_db - winner.score_db) - 5e-5:  # the lines' caveat
        by_lines = (
            f"; beyond the p the null supports (1e-16) the two are tied, and the lines do not "
            f"favour this family: {line_level_db(r):.1f} dB against "
            f"{line_level_db(winner):.1f} dB over the floor"
        )
    note = (
        f"{r.fault} was detected too (log10 p {-r.score_db / 10:.1f} against "
        f"{-winner.score_db / 10:.1f}{by_lines}) and is removed only by lines of this family's "
        f"sideband comb, not by its harmonics: the shared lines decide nothing: share "
        f"{post:.4f} of the confidence"
    )
    return replace(winner, share=winner.share * post, notes=(*winner.notes, note))


def _modulation_note(own: list[FamilyEvidence], spec: FamilySpec) -> str:
    """Why the families ``own`` are no rival of the winner (:func:`is_modulation`)."""
    return (
        f"{', '.join(e.fault for e in own)} was detected too, on lines that are this family's "
        f"harmonics and its own ±m·{spec.fmt(spec.f_mod_hz)} sidebands (m ≤ "
        f"{sideband_orders(spec)}), none stronger than the harmonic it flanks: this "
        "family's modulation, not a second fault (no rival)"
    )


#: appended to "band … is not impulsive" when :func:`random_carrier` keeps the series
RANDOM_CARRIER_NOTE = (
    ", but its series is carried by the record's random part (no discrete lines make it): "
    "impacts in noise, whose kurtosis the noise dilutes: kept"
)


def random_carrier(ev: FamilyEvidence, band: Band) -> bool:
    """True when ``ev``'s series in ``band`` is carried by the record's random part.

    The impulsiveness gate (methods.md §5) refuses a family found in a band whose kurtosis is
    Gaussian, because the periodic vibrations that mimic a fault — a healthy bearing's varying
    compliance, shaft and gear lines and their beats — are periodic but not impulsive. All of
    them are *discrete* lines in the record's spectrum; a localized defect's impacts, with
    random amplitudes and slip, are not (Antoni & Randall 2002; Randall & Antoni 2011, §2.2;
    Antoni 2007, MSSP 21:597, "facts and fictions"). And kurtosis is the wrong witness for
    impacts in noise: a band's excess kurtosis is the impacts' own divided by (1 + N/S)²
    (Antoni 2006, MSSP 20:282), so at an in-band SNR below 0 dB a dense train (an outer race's,
    constant in amplitude) is not kurtotic while its SES series is highly significant. So a
    series is kept in a band that is not impulsive when its carrier is shown to be random:
    the band's spectrum holds no discrete part (no more line bins than a continuous spectrum
    has by chance, ``Band.random_amplitude`` is None), or the series survived the removal of
    the discrete lines (``JointEvidence.random_carrier``, set by
    :func:`~bearingdiag.diagnose.families.random_part_gate`). Every other rule still applies
    (the varying-compliance rule below the floor, the carrier share, the confirmations).

    Parameters
    ----------
    ev : FamilyEvidence
        A detected family in ``band``.
    band : Band
        The band it was found in (its ``random_part`` attached by the band stage).

    Returns
    -------
    bool
    """
    if getattr(ev, "random_carrier", False):
        return True
    return band.random_part is not None and band.random_amplitude is None


__all__ = [
    "ball_from_cage",
    "coincident_share",
    "decide",
    "explain_away",
    "explains",
    "family_lines",
    "random_carrier",
    "release_refused_lines",
    "rival_share",
    "same_series",
    "shared_line_verdicts",
    "within_slip",
]
