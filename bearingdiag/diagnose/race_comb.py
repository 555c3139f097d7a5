"""A ball or cage series on an undecidable race series' own comb (issue 14 item 4; methods.md §7,
"A race's own comb where the race is undecidable").

A race spall is struck by the Z elements in turn. Elements of unequal size, load or pocket
clearance make the train periodic at the rate one element returns to the spall, not at the
element-pass rate: FTF for the fixed outer ring (BPFO = Z·FTF), f_s − FTF for the inner ring
(BPFI = Z·(f_s − FTF)), whose spall is also carried through the load zone at f_s. Its squared
envelope holds lines at every k·BPFO + m·FTF (outer), k·BPFI + p·f_s + j·(f_s − FTF) (inner),
each a Fourier coefficient of a non-negative periodic pattern, so none stronger than the series'
mean, its carrier k·BPF (the argument of :func:`~bearingdiag.diagnose.verdict_cage.outer_cage`;
the inner race's load zone: McFadden & Smith, JSV 96 (1984) 69; Randall & Antoni, MSSP 25
(2011) 485, §2). Where 2·D/d lies near an integer N the ball family's lines fall
on that comb (2·BSF = (N + 2)·FTF = (N − 2)·(f_s − FTF)): on the MAFAULDA rig (2D/d = 7.98,
Z = 8) 2·BSF lies 0.2 % from BPFO + 2·FTF. Where the race's own harmonics lie on the shaft comb
(MAFAULDA: BPFO = 2.998 f_s, BPFI = 5.002 f_s) the race family is undecidable and never wins,
and the ball family, reading the race's sidebands, won ("ball" 1.00 on an outer spall). A true
ball defect makes the same frequencies, and its carriers are usually its own harmonics k·2·BSF,
standing over the line at BPFO. So the lines' levels decide, as for the winner's own modulation
(:func:`~bearingdiag.diagnose.verdict_lines.is_modulation`). Not always: a ball defect whose own
k·FTF comb peaks at 8·FTF = BPFO (review29's M3_027_ball, MAFAULDA at 4011 rpm) has every line
under that "carrier" and is made undecidable with the outer spalls (methods.md §7).
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from bearingdiag.diagnose import joint
from bearingdiag.diagnose.significance import line_over_floor
from bearingdiag.diagnose.verdict_lines import present_lines, rests_on

if TYPE_CHECKING:
    from bearingdiag.diagnose.detect import DetectionConfig, FamilySpec, SESView
    from bearingdiag.report.result import FamilyEvidence

#: ``explained_by`` of a ball or cage series on an undecidable race's own comb: like a series on
#: the shaft comb at an unconfirmed speed, it stays detected (it explains what rides on its
#: lines and stays a rival of another winner) but is never called (:func:`~bearingdiag.diagnose.
#: verdict.decide`)
RACE_COMB = "an undecidable race series' own comb"

#: the load zone's orders p of an inner race's ±p·f_s sidebands (as the winner's own,
#: :data:`~bearingdiag.diagnose.verdict_lines.SECONDARY_SIDEBAND_ORDERS`)
INNER_LOAD_ORDERS = 6


def undecidable_on_shaft(ev: FamilyEvidence) -> bool:
    """True when ``ev``'s series is undecidable in its band: fewer than two of its predicted
    harmonics lie off the shaft-harmonic mask (the evidence's own reading,
    :func:`~bearingdiag.diagnose.joint_evidence.shaft_comb_harmonics`; the found lines may lie off
    the mask where the predicted ones do not — review29 note 1: a MAFAULDA outer series found
    0.65 % below 3·f_s)."""
    return bool(getattr(ev, "on_shaft_comb", False))


def race_offsets(fault: str, z: int, shaft_hz: float, ftf_hz: float) -> np.ndarray:
    """The offsets from a race harmonic k·BPF at which that race's own pattern puts lines:
    m·FTF, |m| ≤ Z (outer: every multiple of FTF), or p·f_s + j·(f_s − FTF), |p| ≤
    :data:`INNER_LOAD_ORDERS`, |j| ≤ Z (inner). Same unit as the frequencies."""
    half = max(z, 1)
    if fault == "outer":
        return np.array([m * ftf_hz for m in range(-half, half + 1)])
    p = np.arange(-INNER_LOAD_ORDERS, INNER_LOAD_ORDERS + 1)
    j = np.arange(-half, half + 1)
    return (p[:, None] * shaft_hz + j[None, :] * (shaft_hz - ftf_hz)).ravel()


def race_carriers(
    view: SESView, spec: FamilySpec, top_hz: float, cfg: DetectionConfig
) -> tuple[float | None, dict[int, float]]:
    """The race series' carriers k·BPF in ``view`` read without the shaft mask — there they are
    the shaft line and the race line at once, so each level is an upper bound of the race's —
    up to ``top_hz``: (the fundamental found, {k: level over the floor}), the levels as the
    joint test reads a line (:func:`~bearingdiag.diagnose.significance.line_over_floor`)."""
    k_max = max(int(top_hz / spec.f_hz) + 1, 1)
    jcfg = replace(cfg.joint, n_harmonics=max(k_max, cfg.joint.n_harmonics))
    none = np.zeros(view.n, dtype=bool)
    jt = joint.joint_test(
        view.res, view.amp, fault="outer", f_hz=spec.f_hz, f_mod_hz=None,
        tolerance=cfg.tolerance, guard_bins=cfg.guard_bins, exclude=none, shaft=none, cfg=jcfg,
    )  # fmt: skip
    levels = {int(ln.multiple): line_over_floor(ln) for ln in jt.lines if ln.order == 0}
    return jt.f0_hz, levels


def race_modulation_lines(
    ball: FamilyEvidence,
    f_race: float,
    carriers: dict[int, float],
    offsets: np.ndarray,
    resolution_hz: float,
    cfg: DetectionConfig,
) -> frozenset[int]:
    """The present lines of ``ball``'s joint test that lie on the race comb k·``f_race`` +
    ``offsets`` round their nearest carrier k ≥ 1, within the tolerance "explains" uses
    (``guard_bins`` bins + 0.5 %), and are no stronger over their floor than that carrier
    (``carriers``)."""
    out = set()
    for i in present_lines(ball):
        ln = ball.joint.lines[i]
        k = max(round(ln.at_hz / f_race), 1)
        if k not in carriers:
            continue
        tol = cfg.guard_bins * resolution_hz + 0.005 * ln.at_hz
        on = np.min(np.abs(ln.at_hz - k * f_race - offsets)) <= tol
        if on and line_over_floor(ln) <= carriers[k]:
            out.add(i)
    return frozenset(out)


def race_modulation_rule(
    evs: list[FamilyEvidence],
    view: SESView,
    specs: list[FamilySpec],
    top_hz: float,
    cfg: DetectionConfig,
) -> list[FamilyEvidence]:
    """``evs`` (one band's families) with a detected ball or cage series that is an undecidable
    race series' own modulation marked never to be called (``explained_by`` :data:`RACE_COMB`),
    and the reason (issue 14 item 4: report undecidable evidence with the reason rather than
    guessing).

    The rule applies where a race family (outer, inner) is not detected in the band and is
    undecidable there (:func:`undecidable_on_shaft`). Its carriers are read without the shaft
    mask (:func:`race_carriers`: an upper bound of the race's own); a ball or cage family is
    that race's modulation when every line of its joint test that is present (normalised
    power over :data:`~bearingdiag.diagnose.significance.LINE_PRESENT`) lies on the race's own
    comb (:func:`race_offsets`) no stronger than the carrier it flanks, and its test no longer
    passes without them (:func:`race_modulation_lines`). The record then cannot tell a ball
    defect from that race's spall: the series is never called (the note says why; a cage
    series so marked is not read as a ball's cage-rate modulation either, :func:`~bearingdiag.
    diagnose.verdict_cage.ball_from_cage`), but it stays detected, as a series on the shaft
    comb at an unconfirmed speed does: it explains what rides on its lines and stays a rival
    of another winner (the real ``adi_2400_hir`` at a speed stated 1 % low: an outer call
    beside such a ball series keeps the share 0 it has on main). A series another reason
    already keeps from the verdict is left as it is. The race stays undecidable, as it was. A
    true ball defect whose own carriers k·2·BSF, or cage-rate lines, stand over the line at
    k·BPF keeps its call; one whose comb peaks at BPFO does not (the module's docstring).

    Parameters
    ----------
    evs : list of FamilyEvidence
        The band's families, in the order of ``specs``.
    view : SESView
        The band's squared envelope spectrum.
    specs : list of FamilySpec
        The families' predicted frequencies (Hz, or orders in the order domain).
    top_hz : float
        The highest frequency the band's SES reads.
    cfg : DetectionConfig

    Returns
    -------
    list of FamilyEvidence
    """
    by = {e.fault: e for e in evs}
    sp = {s.fault: s for s in specs}
    ftf = (sp["ball"].f_mod_hz or 0.0) if "ball" in sp else 0.0
    shaft = (sp["inner"].f_mod_hz or 0.0) if "inner" in sp else 0.0
    if ftf <= 0 or shaft <= ftf or "outer" not in sp:
        return evs
    z = round(sp["outer"].f_hz / ftf)
    races = [r for r in ("outer", "inner") if r in by and not by[r].detected
             and undecidable_on_shaft(by[r])]  # fmt: skip
    read: dict[str, tuple[float | None, dict[int, float]]] = {}
    out = list(evs)
    for j, ev in enumerate(out):
        if ev.fault not in ("ball", "cage") or not ev.detected or ev.explained_by:
            continue  # (a series another reason already keeps from the verdict keeps it)
        if getattr(ev, "joint", None) is None or not present_lines(ev):
            continue
        for race in races:
            if race not in read:
                read[race] = race_carriers(view, sp[race], top_hz, cfg)
            f_race, carriers = read[race]
            if not f_race:
                continue
            offsets = race_offsets(race, z, shaft, ftf)
            drop = race_modulation_lines(ev, f_race, carriers, offsets, view.res, cfg)
            if not rests_on(ev, drop, cfg):
                continue
            note = _note(ev.fault, race, sp[race], f_race, len(drop))
            out[j] = replace(ev, explained_by=RACE_COMB, notes=(*ev.notes, note))
            break
    return out


def _note(fault: str, race: str, spec: FamilySpec, f_race: float, n: int) -> str:
    pattern = "±m·FTF" if race == "outer" else "±p·f_s ± j·(f_s − FTF)"
    what = "a ball defect" if fault == "ball" else "a ball defect's cage-rate modulation"
    return (
        f"undecidable against {race}: its {n} present line(s) lie on the {race} series' own "
        f"comb (harmonics of {spec.fmt(f_race)} {pattern}, its elements' pattern and load zone), "
        f"none stronger than the {race} harmonic it flanks, and that series lies on the shaft "
        f"harmonics (its own lines are no evidence): {what} or that race's modulation, "
        "which the record does not tell apart: not called"
    )


__all__ = [
    "INNER_LOAD_ORDERS",
    "RACE_COMB",
    "race_carriers",
    "race_modulation_lines",
    "race_modulation_rule",
    "race_offsets",
    "undecidable_on_shaft",
]
