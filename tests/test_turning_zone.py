"""A load zone that turns with the inner ring (issue 14; methods.md §4, item 4;
``diagnose/turning_zone.py``).

Truths: the 5-DOF simulator's healthy bearings of the wide sweep (``null_calibration.py --wide
dev``). A force turning with the shaft that outweighs the static load carries the load zone
round with the inner ring, and the rolling elements enter it at BPFI: for a line contact each
entry is an impact (stiffness ∝ δ^(1/9) switches on almost as a step), which the band below
the demodulation floor, read for its impulsiveness, finds. The healthy TRB 32208 at 3724 rpm
(270 N static, an unbalance of 760 N) was called "inner" at 1.00 there. A real inner spall under
the same imbalance makes the same series, and the record does not say which it is, so the
series is a caveat (share 1/2), not a refusal (session 28: a refusal cost the independent
model's TRB 32208 inner race at 1207 rpm its right call); a ball bearing's inner spall under
imbalance (its entry is smooth) keeps its whole confidence.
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


def test_a_healthy_roller_bearing_whose_load_zone_turns_is_an_inner_race_at_even_odds_at_most():
    case, res = _run(139, "none")
    assert (case["bearing"], case["interference"]) == ("trb-32208", "imbalance")
    # the full-rate low band finds its rollers' entry at BPFI (p 3e-196): called inner at 1.00
    # without the caveat; the record cannot tell it from a spall, so even odds at most
    assert res.fault in ("none", "inner"), res.diagnosis
    if res.fault == "inner":
        assert res.diagnosis.confidence <= 0.5
        assert any("turning load zone" in n for n in res.family("inner").notes)


def test_an_inner_spall_of_a_ball_bearing_under_imbalance_is_still_found():
    case, res = _run(74, "inner")
    assert (case["bearing"], case["interference"]) == ("paderborn-61806", "imbalance")
    assert res.fault == "inner", res.diagnosis
    assert res.diagnosis.confidence >= 0.9


def _set_w(seed: int, fault: str, interference: str | None, monkeypatch):
    """A configuration of review26's sets W/Wi: the wide sweep's draw with generator seed
    25025 (a set no rule was developed on), analysed as the reviewer did (the stated speed)."""
    monkeypatch.setitem(NC.WIDE_SEEDS, "w", 25_025)
    case = next(c for c in NC.wide_cases("w", 400) if c["seed"] == seed)
    if interference is not None:
        case = dict(case, interference=interference)
    x, fs, unit = NC.wide_record(case, fault)
    rec = Recording(x=x, fs=fs, unit=unit, source=f"sim {case['bearing']}")
    return case, analyze(rec, case["bearing"], rpm=case["rpm"], keep_artifacts=False)


def test_the_turning_zones_lines_are_no_ball_fault(monkeypatch):
    """Set Wi's FAG 807811 (4342 rpm, 270 N, 50 kHz, 3 s, 0 dB, a turning load): the BPFI
    series (702.45 Hz, ±f_s sidebands) explains the ball family read on 485.33 Hz =
    BPFI − 3·f_s (review26 finding 7: "ball 1.00" before); the inner series itself is the
    turning zone's caveat (at most even odds)."""
    case, res = _set_w(25_025_033, "none", "imbalance", monkeypatch)
    assert case["bearing"] == "fag-807811"
    assert res.fault != "ball", res.diagnosis
    assert res.fault == "none" or res.diagnosis.confidence <= 0.5, res.diagnosis


def test_a_high_order_shaft_sideband_is_no_secondary_ball(monkeypatch):
    """Set W's TRB 32208 inner race (5988 rpm, 400 N, 50 kHz, 3 s, 0 dB): a line contact at a
    fast shaft, a narrow load zone, sidebands of high order; the ball family read on 586.4 Hz
    = BPFI − 4·f_s is the inner race's modulation, not an "also: ball" (review26 finding 4)."""
    case, res = _set_w(25_025_079, "inner", None, monkeypatch)
    assert case["bearing"] == "trb-32208"
    assert res.fault == "inner", res.diagnosis
    assert "ball" not in res.diagnosis.also_detected


def test_an_inner_race_read_above_the_floor_too_keeps_its_whole_confidence():
    """A TRB 32208 inner race at 2162 rpm, 12 kHz, under imbalance (the independent signal
    model, benchmarks/_phenom.py; the reviewer's set J record J20, generator seed 28032): its
    series passes in ``kurtogram-low`` (below the floor, the turning zone's band) and in
    ``kurtogram-cpw``, a band above it where the carrier share weighs the same alternative;
    main called it inner 1.00 there. The low band's larger score picks it, and the caveat
    halved the call (review28 finding 7); the caveat is the low band's prior only where no
    other band reads the series."""
    from dataclasses import replace

    import numpy as np

    ph = load("_phenom")
    rng = np.random.default_rng(28032)
    bearings = ["trb-32208", "fag-807811", "uos-nj204", "fag-nu2205"]
    for i in range(21):  # the set's draws in order; the 21st is J20
        fs = float(rng.choice([12000.0, 25600.0, 50000.0]))
        p = ph.draw_params(rng, bearing=bearings[i % 4], fault="inner", rpm_range=(700.0, 2500.0),
                           fs=fs, snr_db=float(rng.choice([10.0, 0.0, -5.0])),
                           interference=str(rng.choice(["imbalance", "imbalance", "misalignment"])),
                           drift=bool(i % 4 != 3), duration_range=(3.0, 9.0),
                           seed=28032000 + i)  # fmt: skip
    assert (p.bearing, fs, p.interference) == ("trb-32208", 12000.0, "imbalance")
    rec = ph.generate(replace(p, fault="inner"))
    res = analyze(Recording(x=rec.x, fs=fs, unit="m/s^2", source="J20"), p.bearing,
                  rpm=rec.truth["rpm_mean"], keep_artifacts=False)  # fmt: skip
    assert res.fault == "inner", res.diagnosis
    assert res.diagnosis.confidence >= 0.9
