"""An outer-race fault's cage-rate lines are its own, not a second "cage" fault (issue 14.4–5).

A spall on the fixed outer ring is struck by the Z rolling elements in turn; the train repeats
once per cage revolution (BPFO = Z·FTF), so elements of unequal load or size put lines at every
k·FTF (physics.md §1.1). A cage series beside an
outer-race winner stands on lines the winner explains: it is no "also" call.
"""

from __future__ import annotations

import pytest

from bearingdiag.bearing.geometry import bearing_from_sidecar
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.io import read
from bearingdiag.report.result import FamilyEvidence

FTF_HZ = 11.9


def _ev(fault: str, f_hz: float, score_db: float) -> FamilyEvidence:
    return FamilyEvidence(fault=fault, expected_hz=f_hz, found_hz=f_hz, apparent_slip=0.0,
                          margin_db=score_db, p_value=1e-6, detected=True, score_db=score_db,
                          band_method="kurtogram")  # fmt: skip


def test_a_cage_series_beside_an_outer_race_winner_is_explained_by_it():
    from bearingdiag.diagnose.verdict_cage import outer_cage

    cage = outer_cage(_ev("cage", FTF_HZ, 30.0))
    assert not cage.detected and cage.explained_by == "outer"
    assert any("BPFO = Z·FTF" in n for n in cage.notes)


@pytest.mark.realdata
def test_cwru_258_outer_race_has_no_cage_call_beside_it(real_data_dir):
    # CWRU 258: 0.021" outer race at 12:00 (Smith & Randall Y2). Its unequal balls put lines at
    # k·FTF; on 4ca8cf6 the whole record was "outer, also: cage"
    rec = read(real_data_dir / "cwru_258_de.wav")
    res = analyze(rec, bearing_from_sidecar(rec.meta["bearing"], "cwru_258_de"))
    assert res.diagnosis.fault == "outer"
    assert "cage" not in res.diagnosis.also_detected
