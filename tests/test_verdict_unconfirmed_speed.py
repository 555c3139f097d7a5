"""A series on what may be the shaft comb at a speed the record did not confirm is never called
(issue 14.4: a family indistinguishable from shaft harmonics is "undecidable", not a call), yet
it still explains the lines riding on it (a ball defect's cage-rate lines are not reported as
"cage")."""

from __future__ import annotations

from dataclasses import replace

from bearingdiag.diagnose.detect import DetectionConfig, family_specs
from bearingdiag.diagnose.joint import JointEvidence
from bearingdiag.diagnose.joint_evidence import SHAFT_HARMONICS
from bearingdiag.diagnose.verdict import decide
from bearingdiag.report.result import HarmonicTest

# the ADI rig's ER-10K at a stated 606 rpm (+1 %): 2·BSF = 3.984 shaft orders = 40.24 Hz, the
# true 4th shaft harmonic at 40.00 Hz (600 rpm) lies 0.5 bin below the mask around 40.4 Hz
SPECS = family_specs(bpfo_hz=30.83, bpfi_hz=49.97, bdf_hz=40.24, ftf_hz=3.85, shaft_hz=10.1)


def _ev(fault, found, score, **kw):
    harm = tuple(
        HarmonicTest(k=k, order=0, expected_hz=k * found, found_hz=k * found, amplitude=10.0,
                     floor=1.0, margin_db=20.0, threshold_db=12.0, passed=True)
        for k in (1, 2, 3)
    )  # fmt: skip
    return JointEvidence(
        fault=fault, expected_hz=found, found_hz=found, apparent_slip=0.0, margin_db=20.0,
        p_value=10 ** (-score / 10), detected=True, score_db=score, band_method="kurtogram",
        harmonics=harm, **kw,
    )  # fmt: skip


def _best(**detected):
    """Every family's evidence: the ``detected`` ones, the others found nothing."""
    out = {}
    for s in SPECS:
        ev = detected.get(s.fault)
        if ev is None:
            ev = _ev(s.fault, s.f_hz, 0.0)
            ev = replace(ev, detected=False, p_value=1.0)
        out[s.fault] = ev
    return out


def test_a_shaft_only_series_is_not_called_and_its_cage_lines_are_not_a_cage_fault():
    ball = _ev("ball", 40.0, 120.0, explained_by=SHAFT_HARMONICS)
    cage = _ev("cage", 3.85, 150.0)
    diag, final, winner = decide(_best(ball=ball, cage=cage), SPECS, 0.5, DetectionConfig())
    assert diag["fault"] == "none" and winner is None and diag["also_detected"] == []
    assert not any(e.detected for e in final)


def test_a_shaft_only_series_beside_a_race_series_leaves_the_race_the_call():
    ball = _ev("ball", 40.0, 300.0, explained_by=SHAFT_HARMONICS)
    outer = _ev("outer", 30.83, 200.0)
    diag, final, _ = decide(_best(outer=outer, ball=ball), SPECS, 0.5, DetectionConfig())
    assert diag["fault"] == "outer" and diag["also_detected"] == []
    by = {e.fault: e for e in final}
    assert not by["ball"].detected and by["ball"].explained_by == SHAFT_HARMONICS
