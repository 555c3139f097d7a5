"""A healthy bearing whose speed drifts 2 % must stay healthy in the order domain (session 23,
review 22's false alarm; docs/validation.md, variable speed, "machine").

The record: the 5-DOF simulator's healthy SKF 6205, 4 s at 50 kHz, its speed a linear ramp
1779 → 1815 rpm (seed 5, the sensor floor only). It is analysed with the simulator's own speed
curve, so no tracking error enters: what is read is what the order-domain analysis makes of the
record. Its outer- and inner-race twins (same seed and ramp, 0 dB) must be found at their orders.
"""

from __future__ import annotations

import pytest

from bearingdiag.diagnose.order_domain import curve_from_meta
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.io.recording import Recording
from bearingdiag.sim.run import simulate

ORDER_KEY = {"outer": "bpfo", "inner": "bpfi"}


def _analyse(fault: str):
    r = simulate(
        "skf-6205", 1797.0, fault, duration_s=4.0, fs=50_000.0, seed=5,
        snr_db=None if fault == "none" else 0.0, rpm_profile="1779:1815",
    )  # fmt: skip
    rec = Recording(x=r.x, fs=r.fs, unit=r.unit, source="sim")
    return r, analyze(rec, "skf-6205", rpm_profile=curve_from_meta(r.truth))


def test_healthy_two_percent_ramp_is_none_in_orders():
    _, res = _analyse("none")
    assert res.diagnosis.domain == "order"
    assert res.diagnosis.fault == "none"


@pytest.mark.parametrize("fault", ["outer", "inner"])
def test_faulty_twins_of_the_ramp_found_at_their_order(fault):
    r, res = _analyse(fault)
    assert res.diagnosis.domain == "order"
    assert res.diagnosis.fault == fault
    o = next(o for o in res.diagnosis.orders if o.fault == fault)
    assert o.found_order == pytest.approx(r.truth["expected_orders"][ORDER_KEY[fault]], rel=0.01)
