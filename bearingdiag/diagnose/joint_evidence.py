"""A family's evidence from its joint statistic (:mod:`bearingdiag.diagnose.joint`), with the
kinematic checks the series must pass: the slip an inner-race series may show, and a series whose
harmonics all sit on the shaft comb (undecidable, or a ball read from its ±FTF sidebands).
References: Randall & Antoni, MSSP 25 (2011) 485, §2.1 (slip) and §5.5 (sidebands).
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from bearingdiag.diagnose import joint
from bearingdiag.diagnose.joint import JointEvidence, significance_db
from bearingdiag.diagnose.joint_shaft import on_candidate_comb
from bearingdiag.report.result import FamilyEvidence, HarmonicTest

if TYPE_CHECKING:
    from bearingdiag.diagnose.detect import DetectionConfig, FamilySpec, SESView
    from bearingdiag.diagnose.speed_resolution import ShaftCandidate


#: the note of a ball series read from its cage-rate sidebands (:func:`_sidebands_confirm`)
SIDEBAND_NOTE = (
    "read from its ±FTF sidebands: they lie between the shaft harmonics (non-integer orders), "
    "which a shaft-synchronous comb does not make; a shaft harmonic modulated at the cage rate "
    "would: share 0.50 of the confidence"
)


#: ``explained_by`` of a series detected on lines the shaft comb may make at a speed the record
#: did not confirm: it explains what rides on its lines but is never called (verdict.decide)
SHAFT_HARMONICS = "shaft harmonics"

#: the note of such a series (:func:`_joint_evidence`)
UNCONFIRMED_NOTE = (
    "not called: at a speed the record's shaft comb does not confirm, the lines found off the "
    "stated shaft harmonics may be the true ones (a stated speed 1 % high puts the true n-th "
    "shaft harmonic n % of a shaft order below n × the stated rate)"
)


def _sidebands_confirm(jt: joint.JointStatistic, p_level: float, cfg: joint.JointConfig) -> bool:
    """A ball series whose harmonics all lie on the shaft comb, confirmed by its ±FTF sidebands
    (k·2·BSF ± FTF, non-integer orders; Randall 2011 §5.5): the whole sum at ``p_level``, the
    sum without its strongest line and the sidebands without their strongest at ``confirm_p``
    (methods.md §6, "Undecidable")."""
    side = [ln.power for ln in jt.lines if ln.order != 0 and not ln.masked]
    return (
        jt.p_value < p_level
        and jt.p_without_strongest < cfg.confirm_p
        and joint._loo(side) < cfg.confirm_p
    )


def shaft_comb_harmonics(
    view: SESView, spec: FamilySpec, shaft: np.ndarray, cfg: DetectionConfig
) -> tuple[int, ...] | None:
    """The predicted harmonics 1…K of ``spec`` that lie on the shaft-harmonic mask ``shaft``
    where fewer than two of them (at least two in the SES) lie off it — the series cannot be
    told from the shaft comb at this record's resolution (issue 14.4; :func:`_shaft_comb_check`'s
    "undecidable", ``JointEvidence.on_shaft_comb``) — else None."""
    k_pred = [k for k in range(1, cfg.joint.n_harmonics + 1) if k * spec.f_hz < view.alpha[-1]]
    on_shaft = tuple(k for k in k_pred if shaft[min(view.idx(k * spec.f_hz), view.n - 1)])
    return on_shaft if len(k_pred) >= 2 and len(k_pred) - len(on_shaft) < 2 else None


def _shaft_comb_check(
    view: SESView,
    spec: FamilySpec,
    jt: joint.JointStatistic,
    det: bool,
    share: float,
    notes: tuple[str, ...],
    *,
    on_shaft: tuple[int, ...] | None,
    p_fa: float,
    cfg: DetectionConfig,
    speed_refined: bool,
) -> tuple[bool, float, tuple[str, ...], bool]:
    """:func:`_joint_evidence`'s test of a series whose predicted harmonics ``on_shaft`` sit on
    the shaft-harmonic mask (:func:`shaft_comb_harmonics`; None: they do not): (detected,
    share, notes, shaft_only). Such a series cannot be
    told from the shaft comb at this record's resolution (issue 14.4: ADI's 2xBSF = 3.98x at
    10 Hz, 0.5 Hz bins): its note says so; at an unconfirmed speed a detected one is
    ``shaft_only`` (never called, methods.md §2) unless it is a ball series its ±FTF sidebands
    confirm; a ball series they confirm is called at half the confidence, whether or not the
    joint test passed as well (one ambiguity, one share)."""
    shaft_only = False
    if on_shaft is not None:
        notes = (
            *notes,
            f"undecidable: harmonics {', '.join(map(str, on_shaft))} of {spec.fmt(spec.f_hz)} lie "
            f"on shaft harmonics at this record's resolution (bins of {spec.fmt(view.res)})",
        )
        by_sidebands = spec.fault == "ball" and _sidebands_confirm(jt, p_fa, cfg.joint)
        if det and not speed_refined and not by_sidebands:
            # issue 14.4: the series' lines lie off the stated comb, but at a speed the record
            # did not confirm the true shaft harmonics lie off it too (a stated speed 1 % high
            # puts the 4th shaft harmonic 1 % below 4 × the stated shaft rate, i.e. in this
            # family's window off the mask): nothing here tells the two apart. The series stays
            # detected (its lines explain what rides on them, e.g. cage-rate sidebands) but is
            # never called (verdict.decide: explained by the shaft harmonics)
            shaft_only = True
            notes = (*notes, UNCONFIRMED_NOTE)
        elif by_sidebands:
            # the ball series read from its ±FTF sidebands (non-integer orders at any speed
            # within a motor's slip: ±0.38 orders from 4×); a shaft comb modulated at the cage
            # rate makes the same lines around these harmonics: share 0.5 (equal priors). The
            # same share whether or not the joint test passed too: on the mask the harmonics
            # count z = 1, so what the joint test adds is the same sidebands (and the equally
            # masked BSF), not evidence against that alternative (review22 finding 10)
            det, share = True, share * 0.5
            notes = (*notes, SIDEBAND_NOTE)
    return det, share, notes, shaft_only


def _joint_evidence(
    view: SESView,
    spec: FamilySpec,
    h1: HarmonicTest,
    harmonics: list[HarmonicTest],
    sidebands: list[HarmonicTest],
    confirmed: bool,
    notes: tuple[str, ...],
    *,
    other_windows: np.ndarray,
    shaft: np.ndarray,
    shaft_hz: float,
    p_fa: float,
    band_method: str,
    cfg: DetectionConfig,
    speed_unc_rel: float = 0.0,
    speed_refined: bool = False,
) -> JointEvidence:
    """The family's evidence from the joint test (:func:`~bearingdiag.diagnose.joint.joint_test`),
    with the per-line tests of :func:`evaluate_family` kept for the report.

    The search window is ±``tolerance`` of the frequency for every family; a cage lag s moves
    BPFO, BDF and FTF by −s but BPFI by only s·FTF/(f_s − FTF) (≈ 0.6 s; ``slip_gain``,
    physics.md §2.6), so a series found further from its prediction than ``tolerance`` ×
    its slip gain (plus the speed's uncertainty ``speed_unc_rel`` and the guard bins at the
    highest harmonic pooled, which bound the fundamental's error) needs
    a slip no rolling element has, and is not the family's (Randall & Antoni 2011, §2.1).
    For the gain-1 families the bound is the window's ±``tolerance`` without the per-line
    guard bins, which widen it in Hz on a short record (0.5 Hz bins at 2 s: the outer race's
    BPFO + f_r sideband, 2.7 % below 2·BSF for an SKF 6205, falls in the ball window).
    This holds only where the record itself fixed the speed (``speed_refined``: the shaft comb
    to ~0.1 %). A given rpm's own error moves every family alike and is bounded by nothing
    narrower than the family window ``tolerance`` (physics.md §2.6: real fault frequencies
    deviate 1–2 % from the calculated ones): at an unconfirmed rpm such a series stays
    detected and keeps half the confidence (``share`` 0.5: the rpm is off by that much, or the
    series is not the inner race's, with nothing in the record to choose). Refused outright,
    an inner fault analysed at an rpm 1.8 % off was called "none".
    """
    jt = joint.family_joint_test(
        view, spec, exclude=other_windows, shaft=shaft, shaft_hz=shaft_hz, cfg=cfg,
        speed_refined=speed_refined,
    )  # fmt: skip
    det = jt.passes(p_fa, cfg.joint.confirm_p)
    gain = abs(spec.slip_gain)
    share = 1.0
    if det and jt.f0_hz is not None and 0 < gain <= 1:
        # f0 comes from harmonics up to K: the guard bins at the K-th harmonic bound its error
        k_max = max((ln.multiple for ln in jt.lines), default=1.0)
        allowed = (
            cfg.tolerance * gain + speed_unc_rel + cfg.guard_bins * view.res / (k_max * spec.f_hz)
        )
        dev = jt.f0_hz / spec.f_hz - 1.0
        where = (
            f"its series at {spec.fmt(jt.f0_hz)} lies {100 * dev:+.1f} % from "
            f"{spec.fmt(spec.f_hz)}:"
            f" beyond the ±{100 * allowed:.1f} % a ±{100 * cfg.tolerance:.0f} % cage slip "
        )
        if abs(dev) > allowed and speed_refined:
            det = False
            notes = (*notes, where + "(and the speed's uncertainty) moves this family")
        elif abs(dev) > allowed:
            # two explanations, nothing in the record to choose: the rpm is off by about dev,
            # or the series is not the family's; equal priors
            share = 0.5
            notes = (
                *notes,
                where + "moves this family, or the rpm (not confirmed by a shaft comb) is off "
                "by that much: a call on it would share 0.50 of the confidence",
            )
    on_shaft = shaft_comb_harmonics(view, spec, shaft, cfg)
    det, share, notes, shaft_only = _shaft_comb_check(
        view, spec, jt, det, share, notes, on_shaft=on_shaft, p_fa=p_fa, cfg=cfg,
        speed_refined=speed_refined,
    )  # fmt: skip
    found = h1.found_hz
    if jt.f0_hz is not None and (found is None or abs(found - jt.f0_hz) > 2 * view.res):
        found = jt.f0_hz
    slip = None
    if found is not None and spec.slip_gain != 0:
        slip = (found / spec.f_hz - 1.0) / spec.slip_gain
    return JointEvidence(
        fault=spec.fault,
        expected_hz=spec.f_hz,
        found_hz=found,
        apparent_slip=slip,
        margin_db=h1.margin_db,
        p_value=jt.p_value,
        detected=bool(det),
        score_db=significance_db(jt.log10_p) if det else 0.0,
        band_method=band_method,
        harmonics=tuple(harmonics),
        sidebands=tuple(sidebands),
        sidebands_confirmed=confirmed,
        explained_by=SHAFT_HARMONICS if shaft_only else None,
        notes=notes,
        joint=jt,
        p_level=p_fa,
        share=share,
        on_shaft_comb=on_shaft is not None,
    )


def candidate_comb_check(
    ev: FamilyEvidence,
    candidates: tuple[ShaftCandidate, ...],
    *,
    resolution_hz: float,
    top_hz: float,
    cfg: DetectionConfig,
) -> FamilyEvidence:
    """A detected series, at a speed the record did not confirm, that is the comb of a shaft
    speed the record may turn at (``candidates``, :func:`bearingdiag.diagnose.prepare.
    shaft_candidates`; :func:`~bearingdiag.diagnose.joint_shaft.on_candidate_comb`):
    ``explained_by`` "shaft harmonics" (never called, verdict.decide), with the reason. Each
    candidate's harmonics are where shaft lines may be within the width the record gives it
    (issue 14.3), the shaft-harmonic mask's guard bins at the SES resolution
    ``resolution_hz`` included. A series off every candidate is decided as before."""
    jt = ev.joint if isinstance(ev, JointEvidence) else None
    if not ev.detected or ev.explained_by is not None or jt is None or jt.f0_hz is None:
        return ev
    guard = cfg.shaft_guard_bins * resolution_hz
    for c in candidates:
        if not on_candidate_comb(
            jt.f0_hz, top_hz, cfg.joint.n_harmonics, c.f_hz, c.half_width_hz, c.orders, guard
        ):
            continue
        what = (
            f"the shaft comb the record shows at {c.f_hz:.3f} Hz (σ {c.sigma_hz:.3f} Hz, from "
            f"orders {', '.join(map(str, c.orders))}) and the analysis did not adopt"
        )
        note = (
            f"undecidable: its series at {jt.f0_hz:.2f} Hz lies on {what}, at this record's "
            f"resolution (bins of {resolution_hz:.2f} Hz): not called"
        )
        return replace(ev, explained_by=SHAFT_HARMONICS, notes=(*ev.notes, note))
    return ev
