"""A family removed only by the winner's sideband comb stays a rival in the confidence.

The winner's explanation (±1…3 shaft- and cage-rate sidebands of harmonics 1–3, ±0.5 % each)
covers almost any frequency, so lines it explains are shared, and shared lines decide nothing
(physics.md §4.6 rules 5–6): a family detected on lines the winner's *harmonics* do not explain
keeps its weight in the posterior (``verdict.rival_share``). A family whose lines are the
winner's harmonics is the winner's and weighs nothing.
"""

from __future__ import annotations

import pytest

from bearingdiag.bearing.geometry import bearing_from_sidecar
from bearingdiag.diagnose.detect import DetectionConfig, family_specs
from bearingdiag.diagnose.joint import JointEvidence
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.diagnose.verdict import rival_share
from bearingdiag.io import read
from bearingdiag.report.result import HarmonicTest


def _ev(fault: str, f0: float, score_db: float, detected: bool = True) -> JointEvidence:
    hs = tuple(HarmonicTest(k, 0, k * f0, k * f0, 10.0, 1.0, 20.0, 12.0, True) for k in (1, 2, 3))
    return JointEvidence(
        fault=fault, expected_hz=f0, found_hz=f0, apparent_slip=0.0, margin_db=20.0,
        p_value=10 ** (-score_db / 10), detected=detected, score_db=score_db,
        band_method="kurtogram", harmonics=hs,
    )  # fmt: skip


def test_a_rival_on_its_own_lines_halves_the_winner_of_equal_strength():
    """SKF 6203 at 1734 rpm (CWRU fan end): an inner series at 142.8 Hz wins over an outer one
    at 88.3 Hz of nearly the same significance, whose lines 2·88.3 and 3·88.3 fall on the
    inner race's BPFI + 3·FTF and 2·BPFI − 2·FTF (cage-rate sidebands): the outer series is
    not the inner race's harmonics, so the verdict cannot be sure which it is."""
    cfg = DetectionConfig()
    winner = _ev("inner", 142.8, 54.0)
    outer = _ev("outer", 88.3, 52.0)
    best = {"inner": winner, "outer": outer}
    final = {"inner": winner, "outer": _ev("outer", 88.3, 0.0, detected=False)}
    won = rival_share(winner, best, final, 0.1, cfg)
    assert won.share == pytest.approx(1 / (1 + 10 ** (-0.2)))
    assert any(n.startswith("outer was detected too") for n in won.notes)


def test_a_series_on_the_winners_harmonics_is_no_rival():
    """A series at twice the winner's fundamental has every line on the winner's harmonics:
    it is the winner's own series, not another fault."""
    cfg = DetectionConfig()
    winner = _ev("outer", 100.0, 54.0)
    double = _ev("inner", 200.0, 54.0)
    best = {"outer": winner, "inner": double}
    final = {"outer": winner, "inner": _ev("inner", 200.0, 0.0, detected=False)}
    assert rival_share(winner, best, final, 0.1, cfg).share == 1.0
    # and a family the verdict keeps detected is a secondary call, not a rival
    final = {"outer": winner, "inner": _ev("inner", 171.0, 40.0)}
    assert rival_share(winner, {"outer": winner, "inner": final["inner"]}, final, 0.1, cfg) is (
        winner
    )


def test_specs_of_the_fan_end_bearing_put_the_outer_lines_on_the_inner_comb():
    """The coincidence the first test uses, from the bearing's own kinematics (CWRU FE SKF
    6203 at 1734 rpm: multiples of the shaft rate BPFO 3.053, BPFI 4.947, FTF 0.3817)."""
    f_s = 1734 / 60
    fams = family_specs(
        bpfo_hz=3.053 * f_s, bpfi_hz=4.947 * f_s, bdf_hz=3.987 * f_s, ftf_hz=0.3817 * f_s,
        shaft_hz=f_s,
    )  # fmt: skip
    specs = {s.fault: s for s in fams}
    bpfo, bpfi, ftf = specs["outer"].f_hz, specs["inner"].f_hz, specs["ball"].f_mod_hz
    assert abs(2 * bpfo - (bpfi + 3 * ftf)) < 0.01 * 2 * bpfo
    assert abs(3 * bpfo - (2 * bpfi - 2 * ftf)) < 0.01 * 3 * bpfo


@pytest.mark.realdata
def test_ball_record_called_inner_is_not_a_confident_call(real_data_dir):
    """``cwru_293_fe`` is a ball fault (0.021 in, EDM). Whatever family the tool names, a
    call other than "ball" must not carry confidence ≥ 0.9: a confident wrong call is the
    worst output. Its inner-race series (log10 p −5.4) stands beside an outer-race series of
    the same strength (−5.2) that only the inner race's cage-rate sidebands remove."""
    rid = "cwru_293_fe"
    rec = read(real_data_dir / f"{rid}.wav")
    res = analyze(rec, bearing_from_sidecar(rec.meta["bearing"], rid))
    assert res.fault == "ball" or res.diagnosis.confidence < 0.9, res.diagnosis


@pytest.mark.realdata
@pytest.mark.parametrize("rid", ["cwru_105_de", "cwru_278_fe", "mfpt_inner_vload_1"])
def test_right_inner_calls_stay_confident(real_data_dir, rid):
    """Real inner-race faults whose series is far stronger than anything beside it keep
    confidence ≥ 0.9."""
    rec = read(real_data_dir / f"{rid}.wav")
    res = analyze(rec, bearing_from_sidecar(rec.meta["bearing"], rid))
    assert res.fault == "inner" and res.diagnosis.confidence >= 0.9, res.diagnosis


@pytest.mark.realdata
def test_a_cage_rate_series_beside_a_race_call_does_not_doubt_it(real_data_dir):
    """``cwru_258_de`` is an outer-race fault whose record also holds a strong FTF series
    (cage-rate load modulation comes with race faults). The cage is never the verdict beside
    a race family, so it takes no share of the outer call's confidence (it was 0.0)."""
    rid = "cwru_258_de"
    rec = read(real_data_dir / f"{rid}.wav")
    res = analyze(rec, bearing_from_sidecar(rec.meta["bearing"], rid))
    assert res.fault == "outer" and res.diagnosis.confidence >= 0.9, res.diagnosis
