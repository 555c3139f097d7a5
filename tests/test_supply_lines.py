"""Electrical lines: a fault series on the harmonics of a supply the record shows is electrical or
undecidable, never a bearing call, whatever the stated speed (issue 14; methods.md §6,
"Electrical lines").

Truths: the ER-10K's BPFI of 4.94769 shaft orders (physics.md §1) and synthetic machines (not in
shared/) whose every line is known: an ADI-like 1200-rpm rig (2 s at 20 kHz, 0.5 Hz bins) with no
shaft line in its spectrum (the speed cannot be checked), whose drive's commutation spikes come
twice per 50 Hz supply cycle, ringing a 4 kHz mode: a comb of 100 Hz harmonics in the envelope
spectrum, where 5 × 20 Hz shaft puts the inner-race window; the supply's 50 Hz is a weak line in
its spectrum (pick-up), the evidence that the supply is there that the 100-Hz series is not.
Stated 1–2 % off, the shaft-synchronous test moves the shaft comb and not the supply's: before,
"inner". Its inner-race twin (BPFI impacts at the true speed, 98.95 Hz, ringing 6.5 kHz) is still
found, and so are an outer race on a supply harmonic in a record with no supply line and one whose
only "supply line" is its own first harmonic (review25 findings 1 and 2).
"""

from __future__ import annotations

import numpy as np
import pytest
from test_shaft_candidates import FS as RING_FS
from test_shaft_candidates import _ring  # the same damped-mode impact train

from bearingdiag.bearing.geometry import load_bearing
from bearingdiag.bearing.kinematics import characteristic_frequencies
from bearingdiag.constants import SUPPLY_DEVIATION
from bearingdiag.diagnose.config import AnalysisConfig
from bearingdiag.diagnose.joint_shaft import SUPPLY_HARMONICS, on_supply_comb
from bearingdiag.diagnose.machine import SupplyLine
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.errors import ConfigError
from bearingdiag.io.recording import Recording

FS, DUR = 20_000.0, 2.0
assert RING_FS == FS  # _ring rings at the sample rate of that module
RES = 1 / DUR
F_SHAFT = 20.0  # 1200 rpm
F_SUPPLY = 50.0
ER10K = load_bearing("er-10k")
BPFI_ORDERS = float(characteristic_frequencies(ER10K, 60.0).bpfi_hz)


def machine(fault: str | None, supply: float, seed: int = 0) -> np.ndarray:
    """Commutation spikes of height ``supply`` every half supply cycle, ringing 4 kHz, and the
    supply's 50 Hz line; ``fault`` "inner": BPFI impacts at the true 1200 rpm, load-zone
    modulated at the shaft rate, ringing 6.5 kHz; white noise. No shaft line: the speed check
    finds no comb."""
    rng = np.random.default_rng(seed)
    n = int(FS * DUR)
    tk = np.arange(0, DUR, 1 / (2 * F_SUPPLY)) + 1e-3
    x = _ring(tk, 4000.0, 0.05, np.full(tk.size, supply), n)
    x = x + 0.05 * np.sin(2 * np.pi * F_SUPPLY * np.arange(n) / FS)
    if fault == "inner":
        fi = BPFI_ORDERS * F_SHAFT
        ti = np.cumsum((1 + 0.01 * rng.standard_normal(int(DUR * fi) + 5)) / fi)
        x = x + _ring(ti, 6500.0, 0.03, 0.6 * (0.6 + 0.4 * np.cos(2 * np.pi * F_SHAFT * ti)), n)
    return x + 0.3 * rng.standard_normal(n)


def _analyze(x: np.ndarray, err: float, **opts):
    rec = Recording(x=x, fs=FS, unit="m/s^2", source="synthetic 1200-rpm machine on 50 Hz")
    return analyze(rec, ER10K, rpm=60 * F_SHAFT * (1 + err), keep_artifacts=False, **opts)


def test_the_supply_comb_and_a_bpfi_series_beside_it():
    """At 0.5 Hz bins, with the supply's 50 Hz line in the spectrum (± half a bin, within the
    supply's ±0.4 %): a series at 100.1 Hz lies on its comb at every harmonic; the ER-10K's
    BPFI at 1200 rpm (98.95 Hz) leaves it at its 1st harmonic (1.05 Hz off 100 Hz, beyond
    1 bin + 2 × 0.2 Hz) and is decided. A line at 100 Hz is no evidence for a series at
    100 Hz (it may be the series' own first harmonic), nor any line for a series at the
    supply's own frequency."""
    guard = RES
    line_50 = SupplyLine(50.0, 1, 50.0, 0.5 * RES)
    line_100 = SupplyLine(50.0, 2, 100.0, 0.5 * RES)
    assert line_50.frequency_hz() == pytest.approx((50.0, 50.0 * SUPPLY_DEVIATION))
    assert on_supply_comb(100.1, 1000.0, 4, (line_50,), guard) is not None
    assert on_supply_comb(BPFI_ORDERS * F_SHAFT, 1000.0, 4, (line_50,), guard) is None
    assert on_supply_comb(100.1, 1000.0, 4, (line_100,), guard) is None
    assert on_supply_comb(49.9, 1000.0, 4, (line_50, line_100), guard) is None
    assert on_supply_comb(100.1, 1000.0, 4, (), guard) is None


@pytest.mark.parametrize("err", [0.01, -0.01, 0.02, -0.02])
def test_a_healthy_machine_with_supply_lines_is_not_faulty_at_a_stated_speed_off(err):
    res = _analyze(machine(None, supply=1.0), err)
    assert res.operating.rpm_estimated is None  # not checked: the signal has no shaft comb
    assert res.diagnosis.fault == "none", res.diagnosis
    inner = next(e for e in res.evidence if e.fault == "inner")
    assert inner.explained_by == SUPPLY_HARMONICS
    assert any("supply" in n for n in inner.notes)


def test_the_user_can_rule_the_supply_out():
    """``mains_hz=()`` (no AC supply): the same comb is then a series like any other, and at
    +1 % the stated shaft comb no longer covers it: it is called, as before the rule."""
    res = _analyze(machine(None, supply=1.0), 0.01, mains_hz=())
    assert res.diagnosis.fault == "inner"
    with pytest.raises(ConfigError):
        AnalysisConfig().override(mains_hz=(0.0,))


@pytest.mark.parametrize(("err", "supply"), [(0.0, 1.0), (0.0, 0.4), (0.01, 0.4), (0.02, 0.4)])
def test_an_inner_race_beside_supply_lines_is_still_found(err, supply):
    res = _analyze(machine("inner", supply=supply), err)
    assert res.diagnosis.fault == "inner", res.diagnosis


def _outer_machine(bpfo_hz: float, seed: int = 0) -> tuple[np.ndarray, float]:
    """An ER-10K outer race whose BPFO lies at ``bpfo_hz``: impacts ringing 5 kHz with 1 %
    jitter, a 1× shaft line, white noise, and nothing electrical. Returns (x, rpm)."""
    rng = np.random.default_rng(seed)
    n = int(FS * DUR)
    bpfo_orders = float(characteristic_frequencies(ER10K, 60.0).bpfo_hz)
    f_shaft = bpfo_hz / bpfo_orders
    to = np.cumsum((1 + 0.01 * rng.standard_normal(int(DUR * bpfo_hz) + 5)) / bpfo_hz)
    x = _ring(to, 5000.0, 0.03, np.full(to.size, 0.8), n)
    x = x + 0.2 * np.sin(2 * np.pi * f_shaft * np.arange(n) / FS + 0.3)
    return x + 0.3 * rng.standard_normal(n), 60.0 * f_shaft


@pytest.mark.parametrize("bpfo_hz", [100.2, 119.8])
def test_an_outer_race_on_a_supply_harmonic_without_a_supply_line_is_found(bpfo_hz):
    """BPFO within 0.2–0.3 % of 100 Hz (2 × 50) or 120 Hz (2 × 60), stated speed right, no
    electrical line anywhere: nothing says the series is the supply's, and it is the bearing's.
    Without the presence condition (the rule on 50/60 Hz harmonics alone) it was "none"
    ("electrical or undecidable")."""
    x, rpm = _outer_machine(bpfo_hz)
    rec = Recording(x=x, fs=FS, unit="m/s^2", source="synthetic outer race, no supply")
    res = analyze(rec, ER10K, rpm=rpm, keep_artifacts=False)
    assert res.diagnosis.fault == "outer", res.diagnosis
    outer = next(e for e in res.evidence if e.fault == "outer")
    assert outer.explained_by is None


def test_a_simulated_outer_race_whose_own_lines_sit_on_supply_harmonics_is_found():
    """The 5-DOF simulator's SKF 6205 outer race with BPFO 0.3 % above 100 Hz (2 × 50), speed
    stated right, no electrical line: its own first harmonics are lines of the raw spectrum at
    100.5 and 200.5 Hz, inside the 50 Hz supply's 2nd and 4th harmonic windows; a series near
    2 × 50 Hz has a harmonic at every even multiple, so those lines are no evidence of a supply
    and the series is the bearing's (review25 finding 2: "none 0.00", "electrical or
    undecidable", when any supply line counted)."""
    import warnings

    from bearingdiag.sim.run import simulate

    skf = load_bearing("skf-6205")
    bpfo_orders = float(characteristic_frequencies(skf, 60.0).bpfo_hz)
    rpm = 60.0 * 100.0 * 1.003 / bpfo_orders
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = simulate("skf-6205", rpm, "outer", duration_s=2.0, fs=40_000.0, seed=1)
    rec = Recording(x=np.asarray(r.x, float), fs=r.fs, unit="m/s^2", source="simulated outer race")
    res = analyze(rec, skf, rpm=rpm, keep_artifacts=False)
    assert res.diagnosis.fault == "outer", res.diagnosis


@pytest.mark.realdata
def test_a_healthy_adi_record_whose_series_lies_on_its_supply_line_is_not_faulty(real_data_dir):
    """ADI 3000 rpm `gob_bs` (a good bearing, bent shaft; 2 s at 20 kHz), stated +2 %: its
    shaft comb (confidence 0.91) sits at the 50 Hz synchronous speed and is not adopted, and
    the "ball" series at 200.9 Hz called at 1.00 before lies on the harmonics of the 50 Hz line
    the record shows (n = 4, the line at m = 1): none."""
    from bearingdiag.bearing.geometry import bearing_from_sidecar
    from bearingdiag.io import read

    rid = "adi_3000_gob_bs_balo_wa_00lb_y"
    rec = read(real_data_dir / f"{rid}.wav")
    rec.meta["rpm"] = float(rec.meta["rpm"]) * 1.02
    res = analyze(rec, bearing_from_sidecar(rec.meta["bearing"], rid), keep_artifacts=False)
    assert res.diagnosis.fault == "none", res.diagnosis
    ball = next(e for e in res.evidence if e.fault == "ball")
    assert ball.explained_by == SUPPLY_HARMONICS
