"""Loaded bearings at low speed (issue 14): spalls found; the healthy bearing's load-zone series
(varying compliance, roller entry) the open false alarm (docs/validation.md, null calibration).

The CRH380B's FAG 807811 double-row tapered-roller unit at 600 rpm (≈ 105 km/h on 0.92 m wheels),
5000 N, 60 µm clearance, and an SKF 6205 at 600 rpm, 3000 N, 5 µm, simulated with the 5-DOF
model (Sawalhi & Randall 2008); the simulator's truth is the oracle.
"""

from __future__ import annotations

import pytest

from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.io.recording import Recording
from bearingdiag.sim.run import simulate

BEARING, RPM, LOAD_N, CLEARANCE_UM = "fag-807811", 600.0, 5000.0, 60.0


def _verdict(fault: str, seed: int) -> str:
    kw = {"defect_width_mm": 0.1778} if fault != "none" else {}
    sim = simulate(BEARING, RPM, fault, radial_load_n=LOAD_N, clearance_um=CLEARANCE_UM,
                   duration_s=1.0, snr_db=0.0, seed=seed, **kw)  # fmt: skip
    rec = Recording(x=sim.x, fs=sim.fs, unit=sim.unit, source="sim")
    res = analyze(rec, BEARING, rpm=RPM, radial_load_n=LOAD_N, clearance_um=CLEARANCE_UM,
                  keep_artifacts=False)  # fmt: skip
    return res.fault


@pytest.mark.parametrize("fault", ["outer", "inner", "ball"])
def test_spall_on_a_loaded_railway_bearing_is_found(fault):
    """Outer-race, inner-race and roller spalls of 0.18 mm at 0 dB. The inner and roller spalls'
    shaft-rate and cage-rate sidebands used to sit in their own lines' floor and normalise them
    away (p ≈ 0.02 where the per-line rule saw 24 dB; methods.md §6, the floor), and a roller's
    +FTF sideband on the mirror image of a line near 7·f_s masked it. The outer-race spall makes
    the same BPFO series as the healthy unit's load-zone entry (below): any rule that silenced
    the healthy unit by refusing that series would fail here."""
    assert _verdict(fault, 404) == fault


@pytest.mark.xfail(
    strict=True,
    reason="open (docs/validation.md, null calibration): the healthy unit's rollers entering the "
    "load zone make BPFO-periodic impacts that ring the carriers above the band and jitter with "
    "the rollers' slip as a spall's do; no test here tells them from an outer-race spall",
)
def test_healthy_railway_bearing_is_not_called_faulty():
    assert _verdict("none", 404) == "none"


def _verdict_6205(fault: str, seed: int) -> str:
    kw = {"defect_width_mm": 0.2} if fault != "none" else {}
    sim = simulate("skf-6205", 600.0, fault, radial_load_n=3000.0, clearance_um=5.0,
                   duration_s=1.0, snr_db=0.0, seed=seed, **kw)  # fmt: skip
    rec = Recording(x=sim.x, fs=sim.fs, unit=sim.unit, source="sim")
    res = analyze(rec, "skf-6205", rpm=600.0, radial_load_n=3000.0, clearance_um=5.0,
                  keep_artifacts=False)  # fmt: skip
    return res.fault


def test_outer_spall_on_a_loaded_600_rpm_bearing_is_found():
    assert _verdict_6205("outer", 15) == "outer"


@pytest.mark.xfail(
    strict=True,
    reason="open (docs/validation.md, null calibration): at 600 rpm the healthy bearing's varying "
    "compliance makes a BPFO series in a band above the demodulation floor (1.2 kHz here), which "
    "the random-part test keeps (the balls' slip jitters it); its confidence is 0.5 (no series in "
    "the carriers above), the verdict still 'outer'",
)
def test_healthy_loaded_600_rpm_bearing_is_not_called_faulty():
    assert _verdict_6205("none", 16) == "none"


@pytest.mark.parametrize("rpm_error", [-0.018, 0.018])
def test_inner_fault_at_an_rpm_off_by_two_percent_is_still_inner(rpm_error):
    # physics.md §2.6: real fault frequencies deviate 1–2 % from the calculated ones, and the
    # family window is ±2 %. A given rpm 1.8 % off moves every family by 1.8 %; the narrower
    # inner-race slip range (a cage lag moves BPFI by only 0.66·s) holds only where the record
    # fixed the speed. Before, −1.8 % refused the inner series ("none").
    sim = simulate(bearing="skf-6205", rpm=1797, fault="inner", duration_s=3.0, snr_db=0.0, seed=1)
    rec = Recording(x=sim.x, fs=sim.fs, unit=sim.unit, source="sim inner")
    res = analyze(rec, "skf-6205", rpm=1797 * (1 + rpm_error), keep_artifacts=False)
    assert res.fault == "inner", res.diagnosis
