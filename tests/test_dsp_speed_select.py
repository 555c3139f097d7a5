"""The tacholess tracker's second comb and its coherent check (issue 15; Notes 7-8 of
``track_speed``), against known speed curves."""

from __future__ import annotations

import numpy as np

from bearingdiag.dsp.speed import SpeedCurve, parse_rpm_spec, track_speed
from bearingdiag.dsp.speed_select import orders_shown, unconfirmed_steps

BP = 3.5847755367599223  # SKF 6205 BPFO order
FS = 2000.0


def _signal(spec: str, lines, dur=10.0, noise=1.0, seed=0):
    c = parse_rpm_spec(spec, dur)
    t = np.arange(round(dur * FS)) / FS
    th = c.shaft_angle_rev(t)
    x = sum(a * np.cos(2 * np.pi * o * th + o) for o, a in lines)
    return c, x + noise * np.random.default_rng(seed).standard_normal(t.size)


def test_the_second_comb_keeps_only_the_orders_the_record_shows():
    # shaft lines 1-3, no ball-pass line: along the true curve the comb's BPFO orders show
    # nothing (a 12 dB line over its neighbourhood), so they leave the comb
    c, x = _signal("900:1800", ((1.0, 0.6), (2.0, 0.4), (3.0, 0.3)))
    kept = orders_shown([x], FS, c, np.array([1.0, 2.0, 3.0, BP, 2 * BP]))
    assert kept == ((1.0, 2.0, 3.0),)
    # every order showing: the comb stays (None)
    c, x = _signal("900:1800", ((1.0, 0.6), (2.0, 0.4), (3.0, 0.3), (BP, 0.5), (2 * BP, 0.4)))
    assert orders_shown([x], FS, c, np.array([1.0, 2.0, 3.0, BP, 2 * BP])) is None


def test_a_curve_off_the_speed_is_unconfirmed_and_the_true_one_is_not():
    # the true curve makes the shaft lines coherent in every 16-revolution window; a curve
    # 30 % fast over the second half (a ridge following noise there) does not
    c, x = _signal("900:1800", ((1.0, 0.6), (2.0, 0.4), (3.0, 0.3)))
    ords = np.array([1.0, 2.0, 3.0])
    assert not unconfirmed_steps([x], FS, c, ords).any()
    t = np.linspace(0.0, 10.0, 201)
    wrong = SpeedCurve(t, c.rpm_at(t) * np.where(t > 5.0, 1.3, 1.0), "tacholess", 1.0, False)
    bad = unconfirmed_steps([x], FS, wrong, ords)
    assert bad[t > 6.5].all() and not bad[t < 4.0].any()


def test_tacholess_held_out_inner_coast_down_states_no_wrong_speed():
    # issue 15, held-out seed 8 (never used to choose the tracker): an inner-race coast-down
    # 2400 -> 600 rpm at 0 dB. Below ~1100 rpm the comb's BPFO orders at 3/2 of the speed sat
    # on the fault's BPFI lines and the ridge left the speed (1.5-3x) unflagged over 20 % of
    # the record (median error 0.585 %). The second comb (the lines shown along the refined
    # curve: envelope 1-3x, record 1x and BPFO) follows the speed further, and what no
    # 16-revolution window confirms is flagged lost: the median error is <= 0.5 % and the
    # time stated as known while >= 10 % off the simulator's truth is at most half of what
    # it was (what stays, ~7 %, is a stretch locked at 1.2-1.5 x on the 3x line, whose lines
    # are coherent too: docs/validation.md, "Not solved")
    from bearingdiag.sim.run import simulate

    r = simulate("skf-6205", 1797.0, "inner", duration_s=10.0, seed=8, rpm_profile="2400:600",
                 snr_db=0.0, unbalance_kg_m=1e-3)  # fmt: skip
    p = r.truth["rpm_profile"]
    truth = SpeedCurve(np.asarray(p["time_s"]), np.asarray(p["rpm"]), "profile", 1.0, False)
    bp = r.truth["expected_orders"]["bpfo"]
    cur = track_speed(r.x, r.fs, orders=(1.0, 2.0, 3.0, bp, 2 * bp), rpm_range=(300, 3000))
    tt = np.linspace(0.0, 10.0, 2001)
    err = np.abs(cur.rpm_at(tt) / truth.rpm_at(tt) - 1)
    found = np.interp(tt, cur.time_s, cur.lost.astype(float)) <= 0.5
    assert np.median(err) <= 0.005
    assert np.mean(found & (err >= 0.10)) <= 0.10
    assert "comb of the lines shown" in cur.method
