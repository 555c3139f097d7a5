"""Comparisons of significances on the scale the null supports (issue 14; methods.md §6, "What
the null supports", and §7; ``bearingdiag/diagnose/significance.py``).

Truths: the cap's own derivation (the deepest statistic whose bins lie within what a 60-bin
floor shows of its law); a sideband is bounded by its carrier (methods.md §6), so a rival read
from a winner's sidebands explains less of the series' power whatever its p-value; and the
5-DOF simulator's wide (0.53 mm) outer spall of the quick grid, which the old comparison read in
the band whose carrier test cut its confidence to one half.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import pytest
from scipy.special import gammaincc

from bearingdiag.diagnose import significance as sg
from bearingdiag.diagnose.joint import LineTerm
from bearingdiag.diagnose.joint_null import rival_posterior, significance_db
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.io import Recording
from bearingdiag.sim.run import simulate


def test_the_supported_p_is_the_deepest_a_floor_shows_the_law_for():
    """18 bins (the ball family: harmonics 1-4, ±1 sidebands of 1-2, BSF) each at the
    expected largest of 60 floor bins (H_60 under Exp(1)), times the slip search's ≤ 10^2.5
    positions: the constant is that number to within a factor 10."""
    h60 = sum(1.0 / k for k in range(1, 61))
    p = float(gammaincc(18, 18 * h60)) * 10**2.5
    assert 0.1 < p / sg.P_SUPPORTED < 10.0
    assert sg.SUPPORTED_DB == pytest.approx(significance_db(math.log10(sg.P_SUPPORTED)))


def _family(log10_p: float, lines: list[tuple[float, int, float]]) -> SimpleNamespace:
    terms = tuple(
        LineTerm(multiple=k, order=m, expected_hz=0.0, at_hz=0.0, power=z, beta=2.0, masked=False)
        for k, m, z in lines
    )
    return SimpleNamespace(score_db=significance_db(log10_p), joint=SimpleNamespace(lines=terms))


def test_below_the_cap_the_share_is_the_p_values():
    w, r = _family(-12.0, [(1, 0, 30.0)]), _family(-10.0, [(1, 0, 40.0)])
    assert sg.share_against(w, r) == pytest.approx(rival_posterior(r.score_db - w.score_db))
    assert sg.strength(w) == (significance_db(-12.0), significance_db(-12.0))


def test_a_rival_on_the_winners_sidebands_never_takes_its_share_beyond_the_cap():
    """An inner race (carriers k·BPFI, power 5000, its ±f_s sidebands 2000) and a ball reading
    whose harmonics are those sidebands (each ≤ its carrier) plus more of them: the ball's sum
    is larger, so its p-value smaller (10^-15160 against 10^-9208, set W's W02), and the old
    share 1/(1 + 10^(Δ/10)) gave the inner race 0. Beyond the cap the series' power decides."""
    inner = _family(-9208.0, [(k, 0, 5000.0) for k in (1, 2, 3, 4)]
                    + [(k, m, 2000.0) for k in (1, 2) for m in (-1, 1)])  # fmt: skip
    sidebands = [(k, m, 2000.0) for k in (1, 2) for m in (-1, 1)]
    harmonics = [(k, 0, 2000.0) for k in (1, 2, 3, 4)]
    ball = _family(-15160.0, harmonics + sidebands + [(0.5, 0, 2000.0)])
    assert rival_posterior(ball.score_db - inner.score_db) == 0.0  # the old comparison
    assert sg.share_against(inner, ball) == 1.0


def test_a_wide_spall_is_read_in_the_band_whose_carrier_share_is_whole():
    """The quick grid's 0.53 mm outer spall (SKF 6205, 1797 rpm, 50 µm, 2000 N, 0 dB, 1 s): its
    series stands beyond 10^-16 in four bands (10^-258 in the raw kurtogram band, 10^-204 below
    the floor, 10^-87 whitened). The old comparison read it in the raw band, above whose edge
    (4.2 kHz) a wide smooth spall rings nothing: the carrier share gave 0.50. The p-values
    cannot choose among those bands; the carrier share of each can."""
    sim = simulate("skf-6205", 1797.0, "outer", clearance_um=50.0, radial_load_n=2000.0,
                   duration_s=1.0, snr_db=0.0, seed=583799288, defect_width_mm=0.5334)  # fmt: skip
    rec = Recording(x=sim.x, fs=sim.fs, unit=sim.unit, source="sim outer")
    res = analyze(rec, "skf-6205", rpm=1797.0, radial_load_n=2000.0, clearance_um=50.0,
                  keep_artifacts=False)  # fmt: skip
    assert res.fault == "outer"
    assert res.diagnosis.confidence >= 0.9  # main 7c654f1: 0.5038
