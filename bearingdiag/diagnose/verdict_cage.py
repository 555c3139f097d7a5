"""A cage-rate series alone read as a rolling-element defect's modulation (issue 14.4): the
verdict is "ball", never "cage" (:func:`ball_from_cage`); a cage-rate series beside an
outer-race winner is that fault's own (:func:`outer_cage`). Moved out of
:mod:`bearingdiag.diagnose.verdict` (size rule), which still exposes the name.
References: Randall, *Vibration-based Condition Monitoring* (2011) §5.5; Smith & Randall,
MSSP 64–65 (2015) 100.
"""

from __future__ import annotations

from dataclasses import replace

from bearingdiag.diagnose.joint import FrequencyUnit, JointEvidence, freq_text
from bearingdiag.report.result import FamilyEvidence


def ball_from_cage(
    ball: FamilyEvidence, cage: FamilyEvidence, *, unit: FrequencyUnit = "Hz"
) -> tuple[FamilyEvidence, FamilyEvidence, FamilyEvidence]:
    """A cage-rate series alone is read as a rolling-element defect's modulation (issue 14.4).

    A ball (roller) defect rides the cage: it passes through the load zone once per cage
    revolution, so its impacts are amplitude-modulated at FTF, and when the spin axis wanders
    the 2·BSF series itself is smeared while the FTF series stays — the envelope spectrum then
    shows FTF and its harmonics only (Randall, *Vibration-based Condition Monitoring*, 2011,
    §5.5; Smith & Randall, MSSP 64–65 (2015) 100, the CWRU ball records graded "P"). An FTF
    series in an impulsive band with no race or ball series is therefore reported as a ball
    fault, never as "cage". A cage fault makes the same lines, so the ball verdict keeps only
    its share of the posterior against it: with both hypotheses explaining the FTF series
    equally, the ball family's own lines (p-value p_b, likelihood ratio ≤ 1/p_b) decide, share
    = 1 / (1 + p_b) — one half when the ball lines show nothing (the confidence says so).

    Returns
    -------
    winner, ball, cage : FamilyEvidence
        The ball evidence carrying the cage series' significance (the winner), the same
        object, and the cage evidence marked as explained by the ball.
    """
    p_b = min(max(float(ball.p_value), 0.0), 1.0)
    note = (
        f"detected by its cage-rate modulation: an FTF series (p {cage.p_value:.1e}, found "
        f"{freq_text(cage.found_hz or cage.expected_hz, unit)}) in an impulsive band and no 2xBSF "
        "series, as a rolling-element defect riding the cage in and out of the load zone "
        "makes; a cage fault gives the same lines and is not excluded"
    )
    won = replace(
        ball,
        detected=True,
        p_value=float(cage.p_value),
        score_db=float(cage.score_db),
        explained_by=None,
        notes=(*ball.notes, note),
    )
    if isinstance(won, JointEvidence):
        won = replace(won, share=1.0 / (1.0 + p_b))
    cage_out = replace(
        cage,
        detected=False,
        score_db=0.0,
        explained_by="ball",
        notes=(*cage.notes, "the cage-rate series is read as the ball defect's modulation"),
    )
    return won, won, cage_out


def outer_cage(cage: FamilyEvidence) -> FamilyEvidence:
    """A cage series beside an outer-race winner is that fault's own: the fixed ring's spall
    is struck by the Z rolling elements in turn and the train repeats once per cage revolution
    (BPFO = Z·FTF, physics.md §1.1), so elements of unequal load or size make its lines at every
    k·FTF (issue 14.4–5: no "also" call on lines another family explains). Not for an inner
    race, whose defect meets the elements at f_s − FTF."""
    note = "the cage-rate series is the outer-race fault's own (BPFO = Z·FTF): not a cage fault"
    return replace(cage, detected=False, score_db=0.0, explained_by="outer",
                   notes=(*cage.notes, note))  # fmt: skip


__all__ = ["ball_from_cage", "outer_cage"]
