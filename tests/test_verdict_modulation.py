"""A family whose lines are the winner's own modulation sidebands is no second fault
(verdict_lines.is_modulation; methods.md §6, "The winner's own modulation").

Truths: an inner-race spall turning through the load zone is amplitude-modulated at the shaft
rate, so its envelope spectrum holds sidebands k·BPFI ± m·f_s round every harmonic (McFadden &
Smith, JSV 96 (1984) 69; Randall & Antoni, MSSP 25 (2011) 485, §2), and a sideband of an
amplitude modulation is bounded by its carrier. A series at BPFI − f_s has its k-th harmonic at
k·BPFI − k·f_s: on that comb. Raised above the carrier it flanks, or with a present line off
the comb, it is not the modulation and stays a rival. Set W's W02 record (the full-rate band,
tests/test_bands_low_full_rate.py) is the recording this was seen on.
"""

from __future__ import annotations

from dataclasses import replace

from bearingdiag.diagnose.detect import DetectionConfig, FamilySpec
from bearingdiag.diagnose.joint import JointEvidence, LineTerm, _summarise
from bearingdiag.diagnose.verdict import explains, rival_share
from bearingdiag.diagnose.verdict_lines import is_modulation

BPFI, FS_HZ, RES = 309.17, 62.49, 0.33  # W02's: ER-10K at 3749 rpm, its SES bin (Hz)
INNER = FamilySpec("inner", BPFI, FS_HZ, 0.6)
BALL = FamilySpec("ball", 248.9, 24.4, -1.0)


def _family(fault: str, f0: float, lines: list[tuple[float, int, float, float]], score_db: float):
    """A joint family at ``f0``: lines (harmonic, sideband order, Hz, normalised power)."""
    terms = [LineTerm(k, o, hz, hz, z, 2.0, False) for k, o, hz, z in lines]
    jt = _summarise(terms, 10.0, f0)
    return JointEvidence(
        fault=fault, expected_hz=f0, found_hz=f0, apparent_slip=0.0, margin_db=20.0,
        p_value=0.0, detected=True, score_db=score_db, band_method="kurtogram-low",
        joint=jt, p_level=1e-3,
    )  # fmt: skip


def _inner(carrier_z: float = 3000.0):
    lines = [(k, 0, k * BPFI, carrier_z) for k in (1, 2, 3, 4)]
    lines += [(k, o, k * BPFI + o * FS_HZ, 0.4 * carrier_z) for k in (1, 2) for o in (-1, 1)]
    return _family("inner", BPFI, lines, 1000.0)


def _ball(z: float = 1000.0, fourth_hz: float | None = None):
    f = BPFI - FS_HZ
    lines = [(k, 0, k * f, z) for k in (1, 2, 3)]
    lines += [(4, 0, fourth_hz or 4 * f, z)]
    lines += [(k, o, k * f + o * BALL.f_mod_hz, 1.0) for k in (1, 2) for o in (-1, 1)]
    return _family("ball", f, lines, 2000.0)


def test_a_series_on_the_inner_races_own_sidebands_is_its_modulation():
    cfg = DetectionConfig()
    inner, ball = _inner(), _ball()
    assert is_modulation(inner, INNER, ball, RES, cfg)
    # whatever the scores (the ball's is the larger): the inner race explains it
    assert explains(inner, INNER, ball, RES, cfg)
    # and is not halved by it in the confidence
    best = {"inner": inner, "ball": ball}
    final = {"inner": inner, "ball": replace(ball, detected=False, score_db=0.0)}
    won = rival_share(inner, best, final, RES, cfg, spec_of={"inner": INNER, "ball": BALL})
    assert won.share == 1.0
    assert any("modulation, not a second fault" in n for n in won.notes)


def test_lines_stronger_than_their_carriers_are_not_its_modulation():
    """The sideband bound: the same comb standing ten times over the inner race's harmonics is
    not made by their modulation."""
    cfg = DetectionConfig()
    inner, ball = _inner(carrier_z=100.0), _ball(z=1000.0)
    assert not is_modulation(inner, INNER, ball, RES, cfg)
    assert not explains(inner, INNER, ball, RES, cfg)  # the weaker family explains nothing
    best = {"inner": inner, "ball": ball}
    final = {"inner": inner, "ball": replace(ball, detected=False, score_db=0.0)}
    won = rival_share(inner, best, final, RES, cfg, spec_of={"inner": INNER, "ball": BALL})
    assert won.share < 1e-6


def test_a_present_line_off_the_comb_keeps_the_family_its_own():
    """A 4th harmonic 1.6 % off k·BPFI − 4·f_s (and off every other sideband of order ≤ 6)
    is a line the inner race's modulation does not make."""
    cfg = DetectionConfig()
    f = BPFI - FS_HZ
    assert not is_modulation(_inner(), INNER, _ball(fourth_hz=4 * f * 1.016), RES, cfg)


def test_an_outer_race_has_no_modulation_of_its_own():
    """The outer race is fixed: no rotating modulation (FamilySpec.f_mod_hz None)."""
    cfg = DetectionConfig()
    outer = replace(_inner(), fault="outer")
    assert not is_modulation(outer, FamilySpec("outer", BPFI, None, -1.0), _ball(), RES, cfg)


def test_an_inner_race_beside_a_ball_defect_stays_a_secondary_call():
    """Both faults at once (the independent signal model, benchmarks/_phenom.py: an inner-race
    train and a ball train of equal RMS on one NSK 6203ZZ at 1404 rpm, 12 kHz, 0 dB, under
    imbalance; the reviewer's set H record H08, generator seed 28030): both are the truth.
    The ball wins; the inner race's 2nd harmonic lies on 3·2BSF − 5·FTF and BPFI + f_s near
    2·2BSF − 5·FTF, so a ±6·FTF comb took it ("also" lost, review28 finding 3); a ball's
    cage-rate comb explains ±1…3 orders only (verdict_lines.sideband_orders)."""
    import numpy as np
    from benchmod import load

    from bearingdiag.diagnose.pipeline import analyze
    from bearingdiag.io import Recording

    ph = load("_phenom")
    rng = np.random.default_rng(28030)
    bearings = ["er-10k", "skf-6203", "nsk-6203zz", "paderborn-6203", "trb-32208", "fag-807811"]
    for i in range(9):  # the set's draws in order; the 9th is H08
        fs = float(rng.choice([12000.0, 50000.0]))
        p = ph.draw_params(rng, bearing=bearings[i % 6], fault="inner", rpm_range=(900.0, 4000.0),
                           fs=fs, snr_db=float(rng.choice([10.0, 0.0, -5.0])),
                           interference=str(rng.choice(["clean", "clean", "imbalance",
                                                        "misalignment"])),
                           drift=False, duration_range=(2.0, 6.0), seed=28030000 + i)  # fmt: skip
    assert (p.bearing, fs, p.interference) == ("nsk-6203zz", 12000.0, "imbalance")
    x_inner, _ = ph.fault_signal(p, np.random.default_rng([p.seed, 11]))
    x_ball, _ = ph.fault_signal(replace(p, fault="ball"), np.random.default_rng([p.seed, 12]))
    x = ph.generate(replace(p, fault="none")).x + x_inner + x_ball
    res = analyze(Recording(x=x, fs=fs, unit="m/s^2", source="inner+ball"), p.bearing,
                  rpm=p.rpm_mean, keep_artifacts=False)  # fmt: skip
    assert {res.fault, *res.diagnosis.also_detected} == {"ball", "inner"}, res.diagnosis
