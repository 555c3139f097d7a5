"""A ball series whose harmonics lie on the shaft comb, read from its ±FTF sidebands (issue 14.4;
methods.md §6, "Undecidable").

On an SKF 6203 at 1200 rpm, 2·BSF = 80.05 Hz = 4.0025 shaft orders: in 1 Hz bins every
harmonic of the ball family sits on the shaft-harmonic mask, so the harmonics-only confirmation
cannot pass, whatever the defect. Its cage-rate sidebands k·2·BSF ± FTF (FTF ≈ 0.38·f_s) lie
between the shaft harmonics. The simulator's truth is the oracle (5-DOF model, Sawalhi &
Randall 2008).
"""

from __future__ import annotations

from bearingdiag.diagnose.detect import SIDEBAND_NOTE
from bearingdiag.diagnose.detect import _sidebands_confirm as sidebands_confirm
from bearingdiag.diagnose.joint import JointConfig, LineTerm, _summarise
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.io.recording import Recording
from bearingdiag.sim.run import simulate

BEARING, RPM, LOAD_N, CLEARANCE_UM = "skf-6203", 1200.0, 2000.0, 20.0


def _analyse(fault: str, seed: int):
    kw = {"defect_width_mm": 0.2} if fault != "none" else {}
    sim = simulate(BEARING, RPM, fault, radial_load_n=LOAD_N, clearance_um=CLEARANCE_UM,
                   duration_s=1.0, snr_db=0.0, seed=seed, **kw)  # fmt: skip
    rec = Recording(x=sim.x, fs=sim.fs, unit=sim.unit, source="sim")
    return analyze(rec, BEARING, rpm=RPM, radial_load_n=LOAD_N, clearance_um=CLEARANCE_UM,
                   keep_artifacts=False)  # fmt: skip


def test_ball_spall_whose_harmonics_lie_on_shaft_harmonics_is_found_by_its_sidebands():
    """Called "none" (confidence 0.03) before: the harmonics were masked, the sidebands
    unused for the confirmation."""
    res = _analyse("ball", 5)
    assert res.fault == "ball"
    ball = next(e for e in res.evidence if e.fault == "ball")
    assert any(n.startswith("undecidable") for n in ball.notes)
    assert SIDEBAND_NOTE in ball.notes
    # a shaft harmonic modulated at the cage rate makes the same sidebands: not a sure call
    assert res.diagnosis.confidence <= 0.5


def test_healthy_bearing_at_the_same_operating_point_stays_none():
    assert _analyse("none", 5).fault == "none"


def _line(mult: float, order: int, power: float, masked: bool = False) -> LineTerm:
    return LineTerm(mult, order, 80.0 * mult, 80.0 * mult, power, 2.0, masked)


def test_sidebands_confirm_needs_more_than_one_sideband():
    """The "not one line" guard of the harmonics holds for the sidebands: one strong sideband
    (a discrete component) does not confirm the series, two do."""
    cfg = JointConfig()
    masked = [_line(k, 0, 2.0, masked=True) for k in (1, 2, 3, 4)]
    one = [_line(1, -1, 80.0), _line(1, 1, 2.0), _line(2, -1, 2.0), _line(2, 1, 2.0)]
    two = [_line(1, -1, 40.0), _line(1, 1, 40.0), _line(2, -1, 2.0), _line(2, 1, 2.0)]
    jt_one = _summarise(masked + one, 10.0, 80.0)
    jt_two = _summarise(masked + two, 10.0, 80.0)
    assert not sidebands_confirm(jt_one, 1e-4, cfg)
    assert sidebands_confirm(jt_two, 1e-4, cfg)


def test_one_share_for_one_ambiguity_on_the_shaft_mask():
    """A ball series on the shaft mask confirmed by its ±FTF sidebands has one alternative — a
    shaft comb modulated at the cage rate makes the same lines — whether or not the joint test
    passed too (on the mask its harmonics count z = 1: what that test adds is the same
    sidebands): the same share 0.5 both ways, at a refined and at an unconfirmed speed.
    Before: 1.0 when the joint test passed, 0.5 when only the sideband test did (review22
    finding 10)."""
    import numpy as np

    from bearingdiag.diagnose.detect import DetectionConfig, FamilySpec, SESView
    from bearingdiag.diagnose.joint_evidence import _shaft_comb_check, shaft_comb_harmonics

    cfg = DetectionConfig()
    view = SESView(np.arange(600.0), np.ones(600), 1.0)
    spec = FamilySpec("ball", 80.05, 8.0, -1.0)
    masked = [_line(k, 0, 2.0, masked=True) for k in (1, 2, 3, 4)]
    two = [_line(1, -1, 40.0), _line(1, 1, 40.0), _line(2, -1, 2.0), _line(2, 1, 2.0)]
    jt = _summarise(masked + two, 10.0, 80.0)
    assert sidebands_confirm(jt, 1e-4, cfg.joint)
    shaft = np.ones(600, dtype=bool)  # every predicted harmonic on the mask
    on_shaft = shaft_comb_harmonics(view, spec, shaft, cfg)
    for refined in (False, True):
        got = [
            _shaft_comb_check(view, spec, jt, det, 1.0, (), on_shaft=on_shaft, p_fa=1e-4,
                              cfg=cfg, speed_refined=refined)
            for det in (True, False)
        ]  # fmt: skip
        assert all(g[0] and not g[3] for g in got)  # detected, called (not shaft-only)
        assert [g[1] for g in got] == [0.5, 0.5]
        assert all(SIDEBAND_NOTE in g[2] for g in got)
