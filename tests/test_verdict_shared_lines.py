"""Lines two families share are evidence for neither (physics.md §4.6 rules 5–6).

On the SKF 6205 BPFI/BPFO = 1.511, so 2·BPFI lies 0.7 % from 3·BPFO: an inner-race series
anchored at 1.5·BPFO reads the outer race's 3rd and 6th harmonics as its own 2nd and 4th,
with nothing at its fundamental. Each family is judged on the lines the other's harmonics do
not explain (docs/methods.md §7).
"""

from __future__ import annotations

import numpy as np

from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.dsp.speed import SpeedCurve
from bearingdiag.io.recording import Recording
from bearingdiag.sim.run import simulate

BEARING = "skf-6205"


def test_outer_run_up_whose_harmonics_sit_on_two_bpfi_is_outer():
    """The simulator's outer-race fault, 600→2400 rpm run-up at the sensor floor, analysed
    tacholess: its 3rd/6th harmonics sit on 2·/4·BPFI, and the verdict is the truth, outer."""
    r = simulate(BEARING, 1797.0, "outer", duration_s=10.0, seed=7, rpm_profile="600:2400",
                 snr_db=None, unbalance_kg_m=1e-3)  # fmt: skip
    p = r.truth["rpm_profile"]
    truth = SpeedCurve(np.asarray(p["time_s"]), np.asarray(p["rpm"]), "profile", 1.0, False)
    rec = Recording(x=r.x, fs=r.fs, unit=r.unit, source="sim")
    res = analyze(rec, BEARING, rpm=float(truth.stats(10.0)["mean_rpm"]), tacholess="force",
                  severity={"transmission": "none"})  # fmt: skip
    assert res.diagnosis.fault == "outer", res.diagnosis
    inner = res.family("inner")
    assert not inner.detected


def test_inner_fault_with_a_bpfo_coincident_harmonic_stays_inner():
    """The simulator's inner-race fault at constant speed: its 2nd harmonic lies 0.7 % from
    3·BPFO, but its own fundamental and ±f_s sidebands stand on lines no outer series
    explains: the verdict stays inner."""
    r = simulate(BEARING, 1797.0, "inner", duration_s=2.0, seed=11)
    rec = Recording(x=r.x, fs=r.fs, unit=r.unit, source="sim")
    res = analyze(rec, BEARING, rpm=1797.0, severity={"transmission": "none"})
    assert res.diagnosis.fault == "inner", res.diagnosis
