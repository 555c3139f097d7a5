"""A BPFO series below the floor without the first harmonics a varying compliance makes
(issue 14.2; methods.md §4, item 5; ``families._no_first_harmonics``).

Truths: the 5-DOF simulator's wide (0.53 mm) outer spall makes one short force pulse per ball
pass (a comb flat up to k ≈ 25), whose first BPFO harmonics the structure's acceleration
response leaves under the noise while its series fills the low band; a healthy loaded
bearing's varying compliance falls steeply with harmonic order, so its first harmonics are its
strongest lines. The spall must be found at the simulator's BPFO; the healthy bearings, whose
low band shows the varying compliance's BPFO series, must not be called faulty.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.fft as sfft

from bearingdiag.diagnose import band_rules, families
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.dsp.whitening import comb_lines_present
from bearingdiag.io import Recording
from bearingdiag.sim.run import simulate


def _run(fault: str, *, bearing: str, rpm: float, load_n: float, cl_um: float, snr_db: float,
         seed: int, **kw):  # fmt: skip
    sim = simulate(bearing=bearing, rpm=rpm, fault=fault, clearance_um=cl_um,
                   radial_load_n=load_n, duration_s=1.0, snr_db=snr_db, seed=seed,
                   **kw)  # fmt: skip
    rec = Recording(x=sim.x, fs=sim.fs, unit=sim.unit, source=f"sim {fault} {seed}")
    res = analyze(rec, bearing, rpm=rpm, radial_load_n=load_n, clearance_um=cl_um,
                  keep_artifacts=False)  # fmt: skip
    return sim, res


@pytest.mark.parametrize(("cl_um", "load_n"), [(5.0, 500.0), (50.0, 2000.0)])
def test_a_wide_outer_spall_at_minus_5_db_is_found_below_the_floor(cl_um, load_n):
    sim, res = _run("outer", bearing="skf-6205", rpm=1797.0, load_n=load_n, cl_um=cl_um,
                    snr_db=-5.0, seed=23, defect_width_mm=0.5334)  # fmt: skip
    assert res.fault == "outer", res.diagnosis
    ev = res.family("outer")
    # at the simulator's BPFO (its kinematics; slip and load shift it < 2 %)
    assert abs(ev.found_hz / sim.truth["expected_hz"]["bpfo"] - 1.0) < 0.02
    # and its first harmonics are not in the spectrum: the spall's comb, not a compliance's
    x = sim.x - sim.x.mean()
    assert not comb_lines_present(sfft.rfft(x), x.size, sim.fs, ev.found_hz, (1, 2, 3))


@pytest.mark.parametrize(
    ("bearing", "rpm", "load_n", "cl_um", "snr_db"),
    [
        ("skf-6205", 1797.0, 500.0, 50.0, 10.0),  # the grid's bearing: impulsive low band
        ("nsk-7314b", 1800.0, 500.0, 5.0, 10.0),  # another geometry, the same
        ("skf-6205", 1797.0, 2000.0, 5.0, -10.0),  # at −10 dB
    ],
)
def test_a_healthy_bearings_vc_series_below_the_floor_keeps_its_first_harmonics(
    bearing, rpm, load_n, cl_um, snr_db, monkeypatch
):
    seen: dict = {}
    decide = families.decide

    def capture(per_band, bands, *a, **kw):  # the families of every band, before the verdict
        seen.update(per_band)
        return decide(per_band, bands, *a, **kw)

    monkeypatch.setattr(families, "decide", capture)
    sim, res = _run("none", bearing=bearing, rpm=rpm, load_n=load_n, cl_um=cl_um,
                    snr_db=snr_db, seed=7)  # fmt: skip
    assert res.fault == "none", res.diagnosis
    # its low band shows the varying compliance's BPFO series, refused there as one (by the
    # rule below the floor or by the random-part re-test), its first harmonics being present
    low = next(e for e in seen["kurtogram-low"] if e.fault == "outer")
    assert not low.detected
    assert any("varying compliance" in n for n in low.notes), low.notes
    # the varying compliance's first harmonics are lines in the record's spectrum
    c = res.frequencies.corrected
    x = sim.x - sim.x.mean()
    assert comb_lines_present(sfft.rfft(x), x.size, sim.fs, float(c.bpfo_hz), (1, 2, 3))


def test_comb_lines_present_finds_a_line_and_keeps_its_false_rate_on_noise():
    rng = np.random.default_rng(3)
    fs, n, f0 = 10_000.0, 10_000, 107.3
    t = np.arange(n) / fs
    hits = 0
    for _ in range(200):
        spec = sfft.rfft(rng.standard_normal(n))
        hits += comb_lines_present(spec, n, fs, f0, (1, 2, 3))
    # three harmonics at 1 % each: about 3 % of noise records show "a line"
    assert hits <= 14
    # a line at 2·f0, 20 dB over the mean bin
    x = rng.standard_normal(n) + 0.2 * np.cos(2 * np.pi * 2 * f0 * t)
    assert comb_lines_present(sfft.rfft(x), n, fs, f0, (1, 2, 3))
    assert not comb_lines_present(sfft.rfft(x), n, fs, f0, (1, 3))
    # no harmonic testable (beyond Nyquist): nothing shows the lines absent
    assert comb_lines_present(sfft.rfft(x), n, fs, 6_000.0, (1, 2, 3))


# the same test in the order domain (a drifting speed, given as a profile): the varying
# compliance is locked to the cage, so its first harmonics are lines at k·f₀ orders in the
# record's order spectrum (families._OrderSpectrum), which a plain spectrum smears
_R, _DRIFT = 1797.0, 0.02
_PROFILE = f"{_R * (1 - _DRIFT / 2):.4f}:{_R * (1 + _DRIFT / 2):.4f}"


def _run_orders(fault: str, *, load_n: float, cl_um: float, snr_db: float, seed: int, **kw):
    from bearingdiag.dsp.speed_curve import parse_rpm_spec

    sim = simulate(bearing="skf-6205", rpm=_R, fault=fault, clearance_um=cl_um,
                   radial_load_n=load_n, duration_s=3.0, snr_db=snr_db, seed=seed,
                   rpm_profile=_PROFILE, **kw)  # fmt: skip
    rec = Recording(x=sim.x, fs=sim.fs, unit=sim.unit, source=f"sim {fault} {seed}")
    res = analyze(rec, "skf-6205", rpm_profile=parse_rpm_spec(_PROFILE, 3.0),
                  radial_load_n=load_n, clearance_um=cl_um, keep_artifacts=False)  # fmt: skip
    assert res.operating.speed_profile.domain == "order"
    return sim, res


def test_a_wide_outer_spall_with_drift_is_found_below_the_floor_in_orders():
    sim, res = _run_orders("outer", load_n=2000.0, cl_um=5.0, snr_db=-10.0, seed=11,
                           defect_width_mm=0.5334)  # fmt: skip
    assert res.fault == "outer", res.diagnosis
    ev = res.family("outer")
    assert abs(ev.found_hz / sim.truth["expected_hz"]["bpfo"] - 1.0) < 0.02
    assert ev.no_first_harmonics and band_rules._NOT_VC in ev.notes, ev.notes


@pytest.mark.parametrize(("cl_um", "load_n", "snr_db"), [(5.0, 2000.0, -10.0), (50.0, 500.0, 10.0)])
def test_a_healthy_bearings_vc_series_in_orders_keeps_its_first_harmonics(
    cl_um, load_n, snr_db, monkeypatch
):
    seen: dict = {}
    decide = families.decide

    def capture(per_band, bands, *a, **kw):
        seen.update(per_band)
        return decide(per_band, bands, *a, **kw)

    monkeypatch.setattr(families, "decide", capture)
    sim, res = _run_orders("none", load_n=load_n, cl_um=cl_um, snr_db=snr_db, seed=7)
    assert res.fault == "none", res.diagnosis
    low = next(e for e in seen["kurtogram-low"] if e.fault == "outer")
    assert not low.detected
    assert any("varying compliance" in n for n in low.notes), low.notes
    # the compliance's first harmonics are lines in the record's order spectrum
    from bearingdiag.dsp.speed_curve import parse_rpm_spec

    c = res.frequencies.corrected
    f0 = float(c.bpfo_hz / c.shaft_hz)  # orders
    order = families._OrderSpectrum(sim.x, sim.fs, parse_rpm_spec(_PROFILE, 3.0), f0)
    spec, n, per_rev = order()
    assert comb_lines_present(spec, n, per_rev, f0, (1, 2, 3))


def test_a_healthy_tapered_roller_series_in_orders_gets_the_confidence_it_gets_in_hz():
    # FAG 807811, 1800 rpm +2 %, 500 N, 40 µm, −5 dB (first_harmonics_null.py --orders, seed
    # 955): healthy, its rollers' load-zone entry an impact train without first harmonics. In
    # Hz the carrier share gives such a series 0.5 (nothing in the carriers above); in orders
    # that share is not measured, and before it went through at confidence 1.0
    from bearingdiag.dsp.speed_curve import parse_rpm_spec

    prof = f"{1800.0 * 0.99:.4f}:{1800.0 * 1.01:.4f}"
    sim = simulate(bearing="fag-807811", rpm=1800.0, fault="none", clearance_um=40.0,
                   radial_load_n=500.0, duration_s=3.0, snr_db=-5.0, seed=955,
                   rpm_profile=prof)  # fmt: skip
    rec = Recording(x=sim.x, fs=sim.fs, unit=sim.unit, source="sim healthy fag 955")
    res = analyze(rec, "fag-807811", rpm_profile=parse_rpm_spec(prof, 3.0), radial_load_n=500.0,
                  clearance_um=40.0, keep_artifacts=False)  # fmt: skip
    assert res.operating.speed_profile.domain == "order"
    if res.fault != "none":
        assert res.diagnosis.confidence <= 0.5, res.diagnosis
