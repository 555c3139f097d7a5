"""A ball series that is an undecidable race series' own comb (issue 14 item 4; methods.md §7,
"A race's own comb where the race is undecidable").

Truths: on the MAFAULDA rig's bearing (Z = 8, 2·D/d = 7.98) 2·BSF = 3.741 f_s lies 0.2 % from
BPFO + 2·FTF = 3.747 f_s, and BPFO = 2.998 f_s lies on the 3rd shaft harmonic. The 5-DOF
simulator's 0.18 mm outer spall at 4900 rpm (25.6 kHz, its mode at 5.9 kHz, 10 dB) makes its
BPFO series on 3, 6, 9, 12 f_s (~400 times the floor) with every k·FTF line between, 4–40 times
the floor; the ball family read those lines and was called "ball" 1.00 — the wrong family,
where the record shows an outer-race series that the shaft comb hides. Its ball twin (the same
configuration, a 0.18 mm ball spall) makes 2·BSF ± FTF at ~2300–3300 times the floor, over
the line at BPFO (~900): its own carriers, so it stays "ball".
"""

from __future__ import annotations

import numpy as np
import pytest

from bearingdiag.diagnose.detect import DetectionConfig
from bearingdiag.diagnose.joint import JointEvidence, JointStatistic, LineTerm
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.diagnose.race_comb import RACE_COMB, race_modulation_lines, race_offsets
from bearingdiag.io import Recording

#: the configuration (a ``null_calibration.wide_record`` case; its own seed, not the sweeps')
CASE = {"bearing": "mafaulda", "rpm": 4900.0, "load_n": 4700.0, "clearance_um": 15.0,
        "fs": 25_600.0, "resonance_hz": 5880.0, "duration_s": 2.0, "snr_db": 10.0,
        "interference": "", "seed": 29_000_007}  # fmt: skip


def _analyze(fault: str):
    from benchmod import load

    nc = load("null_calibration")
    load("_sim_groups")  # imported by wide_record when it runs
    x, fs, unit = nc.wide_record(CASE, fault)
    return analyze(Recording(x=x, fs=fs, unit=unit, source=f"sim {fault}"), CASE["bearing"],
                   rpm=CASE["rpm"], radial_load_n=CASE["load_n"],
                   clearance_um=CASE["clearance_um"], keep_artifacts=False)  # fmt: skip


def test_an_outer_spall_on_the_mafaulda_bearing_at_a_fast_shaft_is_not_called_ball():
    """The outer spall's k·FTF comb is its own (the elements' pattern, BPFO = 8·FTF), no line
    of it over the BPFO harmonics it flanks: not a ball defect (main: "ball" 1.00)."""
    res = _analyze("outer")
    assert res.fault != "ball"
    ball = next(e for e in res.evidence if e.fault == "ball")
    assert ball.explained_by == RACE_COMB  # never called; it stays a rival of another winner
    assert any("undecidable against outer" in n for n in ball.notes)


def test_a_ball_spall_on_the_same_bearing_stays_ball():
    """The ball spall's 2·BSF ± FTF lines stand over the line at BPFO: its own carriers."""
    res = _analyze("ball")
    assert res.fault == "ball"
    assert res.diagnosis.confidence >= 0.9


def _ball(lines: list[tuple[float, int, float, float]]) -> JointEvidence:
    """A detected ball family with the given (multiple, order, at, power) lines."""
    terms = tuple(LineTerm(m, o, at, at, p, 2.0, False) for m, o, at, p in lines)
    jt = JointStatistic(0.0, 0, 1.0, 1e-12, 1e-12, 1e-12, lines[0][2], terms)
    return JointEvidence(fault="ball", expected_hz=lines[0][2], found_hz=lines[0][2],
                         apparent_slip=0.0, margin_db=0.0, p_value=1e-12, detected=True,
                         score_db=120.0, band_method="kurtogram-low", harmonics=(),
                         sidebands=(), sidebands_confirmed=False, joint=jt,
                         p_level=1e-4)  # fmt: skip


@pytest.mark.parametrize(("carrier", "dropped"), [(400.0, 2), (20.0, 1)])
def test_a_line_on_the_comb_is_the_races_only_below_its_carrier(carrier, dropped):
    """MAFAULDA in orders (FTF 0.3747, BPFO = 8 FTF): 2·BSF at BPFO + 2·FTF and its lower
    sideband at BPFO + FTF lie on the outer race's comb. Each is the race's when no stronger
    than the BPFO carrier it flanks; a 30-over-floor line over a carrier of 20 is not (a
    sideband of a non-negative modulation is bounded by its mean)."""
    ftf, bpfo = 0.3747, 8 * 0.3747
    ball = _ball([(1.0, 0, bpfo + 2 * ftf, 10.0), (1.0, -1, bpfo + ftf, 30.0)])
    offsets = race_offsets("outer", 8, 1.0, ftf)
    got = race_modulation_lines(ball, bpfo, {1: carrier}, offsets, 0.001, DetectionConfig())
    assert len(got) == dropped


def test_a_line_off_the_comb_is_not_the_races():
    """A line half an FTF off the outer race's k·FTF comb is no line of its pattern."""
    ftf, bpfo = 0.3747, 8 * 0.3747
    ball = _ball([(1.0, 0, bpfo + 2.5 * ftf, 10.0)])
    offsets = race_offsets("outer", 8, 1.0, ftf)
    assert not race_modulation_lines(ball, bpfo, {1: 400.0}, offsets, 0.001, DetectionConfig())


def test_the_inner_races_comb_holds_its_load_zone_and_element_orders():
    """BPFI = Z·(f_s − FTF): the inner race's pattern puts lines at p·f_s + j·(f_s − FTF)
    from each harmonic; on MAFAULDA 2·BSF = BPFI − 2·(f_s − FTF) within 0.3 %."""
    ftf, z = 0.3747, 8
    bpfi = z * (1 - ftf)
    off = race_offsets("inner", z, 1.0, ftf)
    assert np.min(np.abs(bpfi + off - 3.741)) / 3.741 < 0.003
    assert np.min(np.abs(off - 1.0)) < 1e-12  # the load zone's f_s
