"""The carrier share in orders (session 29; ``diagnose/order_carrier.py``, methods.md §7).

Truth: the 5-DOF simulator's healthy FAG 807811 tapered-roller unit at 1800 rpm ±1 %, 500 N,
40 µm, −5 dB (``first_harmonics_null.py --orders``, seed 955) makes below the floor a BPFO
series without first harmonics: its rollers' load-zone entry, an impact train that rings the
band's own mode (validation.md, "Sensitivity below the floor"). It is healthy, so the outer
call the series makes must not reach the confidence of a spall: the carriers above must not
be read as the impacts' evidence where only the band's own mode's flank holds the series.
"""

from __future__ import annotations

import pytest

from bearingdiag.diagnose import families
from bearingdiag.diagnose import order_carrier as oc
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.dsp.speed_curve import parse_rpm_spec
from bearingdiag.io import Recording
from bearingdiag.sim.run import simulate

_PROFILE = f"{1800.0 * 0.99:.4f}:{1800.0 * 1.01:.4f}"


@pytest.fixture(scope="module")
def healthy_roller(request):
    seen: list = []
    mp = pytest.MonkeyPatch()
    real = oc.order_carrier_share

    def capture(winner, band, specs, order_spectrum, **kw):
        out = real(winner, band, specs, order_spectrum, **kw)
        seen.append((winner, band, specs, order_spectrum, kw, out))
        return out

    mp.setattr(families.oc, "order_carrier_share", capture)
    try:
        sim = simulate(bearing="fag-807811", rpm=1800.0, fault="none", clearance_um=40.0,
                       radial_load_n=500.0, duration_s=3.0, snr_db=-5.0, seed=955,
                       rpm_profile=_PROFILE)  # fmt: skip
        rec = Recording(x=sim.x, fs=sim.fs, unit=sim.unit, source="sim healthy fag 955")
        res = analyze(rec, "fag-807811", rpm_profile=parse_rpm_spec(_PROFILE, 3.0),
                      radial_load_n=500.0, clearance_um=40.0, keep_artifacts=False)  # fmt: skip
    finally:
        mp.undo()
    return res, seen


def test_a_healthy_rollers_entry_in_orders_keeps_the_untested_share(healthy_roller):
    """Fails if the caveat is dropped (confidence 1.0) or if the carriers above are read from
    the band's edge as in Hz (1.0: next test)."""
    res, seen = healthy_roller
    assert res.operating.speed_profile.domain == "order"
    assert res.fault in ("none", "outer")
    if res.fault == "outer":
        assert res.diagnosis.confidence <= 0.5, res.diagnosis
    assert seen, "an outer-race series kept below the floor in orders"
    winner, *_, out = seen[-1]
    assert winner.no_first_harmonics
    assert any("no more significant in the far half" in n for n in out.notes), out.notes


def test_its_series_rings_the_carriers_next_to_the_band_only(healthy_roller):
    """Why the carriers are read in two halves: next to the band the band's own mode carries
    the entry shock's series (a test from the band's edge, as in Hz, finds it below
    ``confirm_p`` and would give the share 1.00), beyond it nothing."""
    _, seen = healthy_roller
    _, band, specs, order_spectrum, kw, _ = seen[-1]
    spec = next(s for s in specs if s.fault == "outer")
    cfg = kw["cfg"]
    _, edge = order_spectrum.upper_test(band, spec, specs, **kw)
    assert edge.p_value < cfg.joint.confirm_p
    fs = float(order_spectrum.raw_spectrum()[2])
    alpha_hz = float(band.alpha_hz[-1]) * order_spectrum.max_shaft_hz()
    near, far = oc.far_carriers(band, fs, alpha_hz)
    from bearingdiag.diagnose import carrier

    def p_of(lo_hi):
        ses = order_spectrum.carriers_ses(band, *lo_hi)
        return carrier.joint_above((lo_hi, ses), spec, specs, **kw)[2].p_value

    p_near, p_far = p_of(near), p_of(far)
    assert p_near < cfg.joint.confirm_p <= p_far


def test_the_far_half_must_hold_the_cyclic_frequencies_read():
    """The squared envelope of carriers B wide holds no cyclic frequency above B: halves
    narrower than the highest cyclic frequency read are no test."""
    from dataclasses import dataclass

    @dataclass
    class _B:
        center_hz: float
        bandwidth_hz: float

    near, far = oc.far_carriers(_B(2625.0, 1050.0), 12_000.0, 1170.0)
    assert near == (3150.0, 4575.0) and far == (4575.0, 6000.0)
    assert oc.far_carriers(_B(2625.0, 1050.0), 12_000.0, 1500.0) == ()


def test_two_halves_beyond_the_cap_are_tied_and_lift_nothing():
    """The independent model's seed 0 record 130 (FAG 807811 outer race, 892 rpm, 12 kHz,
    −5 dB, misalignment; modes 2.05 and 4.66 kHz; in orders, below the floor): near half
    10^-40, far half 10^-128, both beyond P_SUPPORTED = 10^-16, where the p-values cannot say
    which reading is the stronger (methods.md §6, "What the null supports"); a line contact,
    whose healthy entry shock may ring a second mode at such a significance. The untested 1/2
    stays (review29 finding 4: da10f65 lifted it to 1.00 by the two p-values' order)."""
    from benchmod import load

    from bearingdiag.diagnose.significance import more_significant

    assert not more_significant(-128.5, -40.4)
    assert more_significant(-179.9, -3.8)
    am = load("accuracy_model")
    case = am.make_cases(am.DESIGNS["quick"], 0)[130]
    doc = am.run_case(case)
    assert (doc["bearing"], doc["fault"], doc["fs"]) == ("fag-807811", "outer", 12_000.0)
    assert doc["tool"]["verdict"] == "outer"
    assert doc["tool"]["confidence"] <= 0.5
    outer = next(e for e in doc["tool"]["evidence"] if e["fault"] == "outer")
    assert any("no more significant in the far half" in n for n in outer["notes"]), outer["notes"]
