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
from dataclasses import dataclass
from types import SimpleNamespace

import benchmod
import pytest
from scipy.special import gammaincc

from bearingdiag.bearing.geometry import bearing_from_sidecar
from bearingdiag.diagnose import significance as sg
from bearingdiag.diagnose.joint import LineTerm
from bearingdiag.diagnose.joint_null import rival_posterior, significance_db
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.io import Recording, read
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


def test_the_tie_beyond_the_cap_never_removes_the_scores_caveat():
    """An inner race (carriers k·BPFI, power 5000, its ±f_s sidebands 2000) and a ball reading
    whose harmonics are those sidebands plus more of them: the ball's sum is larger, so its
    p-value smaller (10^-15160 against 10^-9208, set W's W02), and the scores give the inner
    race the share 0. Both are beyond the cap, where the lines favour the inner race (its
    harmonics are the stronger); a tie may add a caveat, never remove one: the share stays
    the scores'. The reverse holds too: where the scores give the winner its share and the
    lines do not favour it, the tie's 1/2 stands."""
    inner = _family(-9208.0, [(k, 0, 5000.0) for k in (1, 2, 3, 4)]
                    + [(k, m, 2000.0) for k in (1, 2) for m in (-1, 1)])  # fmt: skip
    sidebands = [(k, m, 2000.0) for k in (1, 2) for m in (-1, 1)]
    harmonics = [(k, 0, 2000.0) for k in (1, 2, 3, 4)]
    ball = _family(-15160.0, harmonics + sidebands + [(0.5, 0, 2000.0)])
    assert rival_posterior(ball.score_db - inner.score_db) == 0.0  # the scores' reading
    assert sg.share_against(inner, ball, rival_explains=False) == 0.0
    assert sg.share_against(inner, ball) == 0.0
    strong = _family(-300.0, [(1, 0, 30.0)])
    weak_but_louder = _family(-20.0, [(1, 0, 60.0), (2, 0, 60.0)])
    assert rival_posterior(weak_but_louder.score_db - strong.score_db) == pytest.approx(1.0)
    assert sg.share_against(strong, weak_but_louder) == pytest.approx(0.5)


def test_a_real_record_at_a_wrong_stated_speed_keeps_its_rival(real_data_dir):
    """ADI's 2400-rpm inner race (``adi_2400_hir``, truth inner) with the speed stated 1 %
    low: an outer series at 10^-19.9 wins beside a ball series at 10^-98.6 that stands only on
    the outer race's sideband comb. The scores give the outer call the share 0; the cap's
    lines alone (the ball's lines miss the outer race's fundamental) gave it 1.00, a confident
    wrong call (session 26, reverted). The call's confidence stays at most even."""
    seg = benchmod.load("accuracy_segments")
    rid = "adi_2400_hir_gs_balo_wa_00lb_y"
    rec = read(real_data_dir / f"{rid}.wav")
    rec = seg.sub_recording(rec, 0, rec.n_samples, 0.99)
    bearing = bearing_from_sidecar(rec.meta["bearing"], rid)
    res = analyze(rec, bearing, keep_artifacts=False)
    if res.fault != "inner":  # the truth is inner: any other call is wrong
        assert res.diagnosis.confidence <= 0.5  # the cap's tie-break alone: 1.00


def test_a_healthy_bearings_caveat_stands_where_the_bands_are_tied(monkeypatch):
    """The wide dev sweep's healthy SKF 6206 (444 rpm, 3490 N, misalignment, 0 dB, 3 s at
    50 kHz, 5-DOF simulator; ``null_calibration.py --wide dev``): its varying compliance makes
    a BPFO series read beyond 10^-16 in more than one band. In the scores' band the carriers
    above hold nothing of it (p 1.0, share 0.50): the varying compliance's signature. The
    cap's old tie-break took the band whose share was largest (the targeted band, share 1)
    and called the healthy bearing "outer" at 1.00. A caveat found in one tied band stands:
    the wrong call stays at most even."""
    nc = benchmod.load("null_calibration")
    monkeypatch.syspath_prepend(str(benchmod.BENCH))  # wide_record imports its siblings
    case = next(c for c in nc.wide_cases("dev", 160) if c["seed"] == 24014043)
    x, fs, unit = nc.wide_record(case)
    rec = Recording(x=x, fs=fs, unit=unit, source="sim healthy skf-6206")
    res = analyze(rec, case["bearing"], rpm=case["rpm"], radial_load_n=case["load_n"],
                  clearance_um=case["clearance_um"], keep_artifacts=False)  # fmt: skip
    if res.fault not in ("none", "unknown"):  # a healthy bearing: any call is wrong
        assert res.diagnosis.confidence <= 0.5  # the session-26 tie-break: 1.00


def test_tied_bands_keep_the_smallest_share_and_the_scores_band():
    """Three readings of one series, two beyond the cap (shares 1 and 0.5) and one below it
    (share 0.25, which the p-values still order below the others): the winner keeps 0.5 of its
    confidence with a note naming the tied band; its band stays its own."""

    @dataclass(frozen=True)
    class Ev:
        band_method: str
        score_db: float
        own_share: float
        share: float = 1.0
        detected: bool = True
        explained_by: str | None = None
        notes: tuple[str, ...] = ()

    def ev(band, log10_p, share):
        return Ev(band, significance_db(log10_p), share)

    own, tied, below = ev("raw", -300.0, 1.0), ev("low", -40.0, 0.5), ev("cpw", -10.0, 0.25)
    got = sg.tied_caveat(own, [own, tied, below], lambda e: (e.own_share, "why"))
    assert got.share == pytest.approx(0.5)
    assert got.band_method == "raw" and "'low'" in got.notes[-1]
    assert sg.tied_caveat(own, [own, below], lambda e: (e.own_share, None)) is own


def _wide_spall(*, clearance_um: float, radial_load_n: float, seed: int):
    """The quick grid's 0.53 mm outer spall on an SKF 6205 at 1797 rpm, 0 dB, 1 s (5-DOF
    simulator), analysed with its stated clearance and load."""
    sim = simulate("skf-6205", 1797.0, "outer", clearance_um=clearance_um,
                   radial_load_n=radial_load_n, duration_s=1.0, snr_db=0.0, seed=seed,
                   defect_width_mm=0.5334)  # fmt: skip
    rec = Recording(x=sim.x, fs=sim.fs, unit=sim.unit, source="sim outer")
    return analyze(rec, "skf-6205", rpm=1797.0, radial_load_n=radial_load_n,
                   clearance_um=clearance_um, keep_artifacts=False)  # fmt: skip


def test_a_wide_spall_keeps_the_scores_band_and_verdict():
    """The quick grid's 0.53 mm outer spall (SKF 6205, 1797 rpm, 50 µm, 2000 N, 0 dB, 1 s): its
    series stands beyond 10^-16 in four bands (10^-258 in the raw kurtogram band, 10^-204 below
    the floor, 10^-87 whitened). The cap's old tie-break read it in the band whose carrier
    share was whole (0.50 -> 1.00), the same rule that raised healthy alarms to 1.00; the
    band and the verdict are now the scores' at any significance, and the call is right."""
    res = _wide_spall(clearance_um=50.0, radial_load_n=2000.0, seed=583799288)
    assert res.fault == "outer"


def test_a_tied_band_beyond_the_modes_is_no_caveat_where_the_series_rang_above_its_own():
    """The quick grid's 0.53 mm outer spall at 0 dB with 5 µm clearance and 500 N (5-DOF
    simulator, seed 1794872454): read at 10^-214 below the floor, whose carrier test finds the
    series in the whitened carriers above the band (impacts ring them; a varying compliance
    does not), and beyond the cap in the kurtogram band too, whose carriers above (4167-25000
    Hz) lie beyond the mode the spall rings and hold nothing of it (p 1.0). That silence is no
    caveat: the spall keeps its confidence (review27 finding 2; 0.50 when every tied band's
    carrier share counted)."""
    res = _wide_spall(clearance_um=5.0, radial_load_n=500.0, seed=1794872454)
    assert res.fault == "outer"
    assert res.diagnosis.confidence >= 0.9
