"""A load zone that turns with the inner ring (issue 14; methods.md §4, item 4;
``diagnose/turning_zone.py``).

Truths: the 5-DOF simulator's healthy bearings of the wide sweep (``null_calibration.py --wide
dev``). A force turning with the shaft that outweighs the static load carries the load zone
round with the inner ring, and the rolling elements enter it at BPFI: for a line contact each
entry is an impact (stiffness ∝ δ^(1/9) switches on almost as a step), which the band below
the demodulation floor, read for its impulsiveness, finds. The healthy TRB 32208 at 3724 rpm
(270 N static, an unbalance of 760 N) was called "inner" at 1.00 there; a ball bearing's inner
spall under imbalance (its entry is smooth) must still be found.
"""

from __future__ import annotations

from benchmod import load

from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.io import Recording

NC = load("null_calibration")
load("_sim_groups")  # imported by wide_record when it runs


def _run(index: int, fault: str):
    case = NC.wide_cases("dev", index + 1)[index]
    x, fs, unit = NC.wide_record(case, fault)
    rec = Recording(x=x, fs=fs, unit=unit, source=f"sim {case['bearing']}")
    return case, analyze(rec, case["bearing"], rpm=case["rpm"], radial_load_n=case["load_n"],
                         clearance_um=case["clearance_um"], keep_artifacts=False)  # fmt: skip


def test_a_healthy_roller_bearing_whose_load_zone_turns_is_not_an_inner_race():
    case, res = _run(139, "none")
    assert (case["bearing"], case["interference"]) == ("trb-32208", "imbalance")
    # the full-rate low band found its rollers' entry at BPFI (p 3e-196) and called it inner
    assert res.fault == "none", res.diagnosis
    assert not res.family("inner").detected


def test_an_inner_spall_of_a_ball_bearing_under_imbalance_is_still_found():
    case, res = _run(74, "inner")
    assert (case["bearing"], case["interference"]) == ("paderborn-61806", "imbalance")
    assert res.fault == "inner", res.diagnosis
    assert res.diagnosis.confidence >= 0.9
