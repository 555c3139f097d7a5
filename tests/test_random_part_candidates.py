"""The random-part test reads the shaft combs the record shows at every speed it may turn at
(``band_rules.random_part_gate``, ``other_shaft_hz``; docs/methods.md §4 item 4, session 24).

A line near a shaft harmonic whose modulation mirror stands on the other side is the shaft's
(``joint_shaft.shaft_mirror``), and which harmonic a line is near depends on the shaft speed. A
stated speed 1 % high moves the stated comb's 5th harmonic 5 % of an order up, so a healthy
machine's line series 0.9 % below the *true* 5th harmonic — refused as deterministic at the true
speed — survived the re-test at the stated one and was called "inner" (review 23, finding 6:
``adi_3000_gob_gs_vlil_wa_11lb_y`` at +1 %, "inner" at confidence 0.00). Truths: the records'
known condition (a good bearing on the ADI rig; the rig's seeded inner- and outer-race faults at
the same stated-speed error are still found).
"""

from __future__ import annotations

import pytest

from bearingdiag.diagnose.pipeline import analyze


def _at(real_data_dir, rid: str, err: float):
    from bearingdiag.bearing.geometry import bearing_from_sidecar
    from bearingdiag.io import read

    rec = read(real_data_dir / f"{rid}.wav")
    rec.meta["rpm"] = float(rec.meta["rpm"]) * (1 + err)
    return analyze(rec, bearing_from_sidecar(rec.meta["bearing"], rid), keep_artifacts=False)


@pytest.mark.realdata
@pytest.mark.parametrize(
    "rid",
    [
        "adi_3000_gob_gs_vlil_wa_11lb_y",  # before: inner 0.00
        "adi_3000_gob_gs_balo_ma_11lb_y",  # before: inner 1.00
    ],
)
def test_a_healthy_adi_machine_at_a_stated_speed_one_percent_high_is_not_inner(real_data_dir, rid):
    res = _at(real_data_dir, rid, 0.01)
    assert res.diagnosis.fault == "none", res.diagnosis
    inner = next(e for e in res.evidence if e.fault == "inner")
    assert not inner.detected


@pytest.mark.realdata
@pytest.mark.parametrize(
    ("rid", "fault"),
    [("adi_2400_hir_gs_balo_wa_00lb_y", "inner"), ("adi_3000_hor_gs_balo_wa_11lb_y", "outer")],
)
def test_the_rigs_seeded_faults_at_the_same_speed_error_are_still_found(real_data_dir, rid, fault):
    assert _at(real_data_dir, rid, 0.01).diagnosis.fault == fault
