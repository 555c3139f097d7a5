"""Electrical lines: a fault series on the supply's harmonics is electrical or undecidable, never
a bearing call, whatever the stated speed (issue 14; methods.md §6, "Electrical lines").

Truths: the ER-10K's BPFI of 4.94769 shaft orders (physics.md §1) and a synthetic machine (not in
shared/) whose every line is known: an ADI-like 600-rpm rig (2 s at 20 kHz, 0.5 Hz bins) with no
shaft line in its spectrum (the speed cannot be checked), whose drive's commutation spikes come
twice per 50 Hz supply cycle (the two half-cycles unequal), ringing a 4 kHz mode: a comb of
50 Hz harmonics in the envelope spectrum, where 5 × 10 Hz shaft puts the inner-race window;
the motor's magnetic pull at 100 Hz is a weak line in its spectrum (the supply is seen).
Stated 1–2 % off, the shaft-synchronous test moves the shaft comb and not the supply's: before,
"inner" at 1.00 (+1 %, +2 %). Its inner-race twin (BPFI impacts at the true speed, 49.48 Hz,
ringing 6.5 kHz) is still found with the speed stated right, and at +1 % where it is the
stronger series.
"""

from __future__ import annotations

import numpy as np
import pytest

from bearingdiag.bearing.geometry import load_bearing
from bearingdiag.bearing.kinematics import characteristic_frequencies
from bearingdiag.constants import SUPPLY_DEVIATION
from bearingdiag.diagnose.config import AnalysisConfig
from bearingdiag.diagnose.joint_shaft import SUPPLY_HARMONICS, on_supply_comb
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.errors import ConfigError
from bearingdiag.io.recording import Recording

FS, DUR = 20_000.0, 2.0
RES = 1 / DUR
F_SHAFT = 10.0  # 600 rpm
F_SUPPLY = 50.0
ER10K = load_bearing("er-10k")
BPFI_ORDERS = float(characteristic_frequencies(ER10K, 60.0).bpfi_hz)


def _ring(times: np.ndarray, f_hz: float, zeta: float, amps: np.ndarray, n: int) -> np.ndarray:
    x = np.zeros(n)
    m_len = int(FS * 8 / (2 * np.pi * f_hz * zeta))
    t = np.arange(m_len) / FS
    h = np.exp(-2 * np.pi * f_hz * zeta * t) * np.sin(2 * np.pi * f_hz * t)
    for tk, a in zip(times, amps, strict=False):
        i = round(tk * FS)
        if i >= n:
            break
        m = min(m_len, n - i)
        x[i : i + m] += a * h[:m]
    return x


def machine(fault: str | None, supply: float, seed: int = 0) -> np.ndarray:
    """Commutation spikes of height ``supply`` (and 0.6 of it) every half supply cycle, ringing
    4 kHz; ``fault`` "inner": BPFI impacts at the true 600 rpm, load-zone modulated at the shaft
    rate, ringing 6.5 kHz; white noise. No shaft line: the speed check finds no comb."""
    rng = np.random.default_rng(seed)
    n = int(FS * DUR)
    tk = np.arange(0, DUR, 1 / (2 * F_SUPPLY)) + 1e-3
    x = _ring(tk, 4000.0, 0.05, supply * np.where(np.arange(tk.size) % 2 == 0, 1.0, 0.6), n)
    # the magnetic pull at twice the supply frequency, a weak line in the spectrum
    x = x + 0.05 * np.sin(2 * np.pi * 2 * F_SUPPLY * np.arange(n) / FS)
    if fault == "inner":
        fi = BPFI_ORDERS * F_SHAFT
        ti = np.cumsum((1 + 0.01 * rng.standard_normal(int(DUR * fi) + 5)) / fi)
        x = x + _ring(ti, 6500.0, 0.03, 0.6 * (0.6 + 0.4 * np.cos(2 * np.pi * F_SHAFT * ti)), n)
    return x + 0.3 * rng.standard_normal(n)


def _analyze(x: np.ndarray, err: float, **opts):
    rec = Recording(x=x, fs=FS, unit="m/s^2", source="synthetic 600-rpm machine on 50 Hz")
    return analyze(rec, ER10K, rpm=60 * F_SHAFT * (1 + err), keep_artifacts=False, **opts)


def test_the_supply_comb_and_a_bpfi_series_beside_it():
    """At 0.5 Hz bins: a series at 49.9 Hz (the supply at −0.2 %) lies on the 50 Hz comb at
    every harmonic; the ER-10K's BPFI at 600 rpm (49.48 Hz) leaves it by its 2nd harmonic
    (1.04 Hz off 100 Hz, beyond 1 bin + 2 × 0.4 % × 50 Hz) and is decided; nothing is on a
    supply the user ruled out."""
    guard = RES
    assert on_supply_comb(49.9, 1000.0, 4, (50.0, 60.0), SUPPLY_DEVIATION, guard) == 50.0
    assert on_supply_comb(119.8, 1000.0, 4, (50.0, 60.0), SUPPLY_DEVIATION, guard) == 60.0
    f_bpfi = BPFI_ORDERS * F_SHAFT
    assert on_supply_comb(f_bpfi, 1000.0, 4, (50.0, 60.0), SUPPLY_DEVIATION, guard) is None
    assert on_supply_comb(49.9, 1000.0, 4, (60.0,), SUPPLY_DEVIATION, guard) is None
    assert on_supply_comb(49.9, 1000.0, 4, (), SUPPLY_DEVIATION, guard) is None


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
