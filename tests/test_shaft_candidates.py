"""The shaft comb a record shows at a speed the analysis did not adopt (issue 14.3: a stated speed
1–2 % off must not make a healthy machine "faulty"; methods.md §2, "Other shaft speeds").

Truths: the kinematics of the ER-10K (BPFI 4.94769 shaft orders, physics.md §1) against the
integer orders of a shaft comb; a synthetic machine (not in shared/) whose true speed is known —
shaft lines 1–6 in the spectrum, a rub once per revolution ringing a 3 kHz mode (a comb of
shaft harmonics in the envelope spectrum), at a drive's mains-synchronous speed that the speed
check does not adopt — analysed at a stated speed 1–2 % off: the healthy one is never called,
its inner-race twin (BPFI impacts at the true speed) still is.
"""

from __future__ import annotations

import numpy as np
import pytest

from bearingdiag.bearing.geometry import load_bearing
from bearingdiag.bearing.kinematics import characteristic_frequencies
from bearingdiag.diagnose.config import AnalysisConfig
from bearingdiag.diagnose.joint_shaft import on_candidate_comb
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.diagnose.prepare import REFINED_SPEED_REL, shaft_candidates
from bearingdiag.dsp.speed import estimate_shaft_speed
from bearingdiag.io.recording import Recording

FS, DUR = 20_000.0, 2.0  # an ADI-like 2-s record: 0.5 Hz bins
RES = 1 / DUR
#: a 2-pole drive a hair below the synchronous speed of a 50 Hz supply
F_TRUE = 49.98
ER10K = load_bearing("er-10k")  # the ADI rig's, from the cited catalog (configs/bearings)
BPFI_ORDERS = float(characteristic_frequencies(ER10K, 60.0).bpfi_hz)  # at 1 Hz shaft


def test_er10k_bpfi_is_the_published_multiple():
    assert BPFI_ORDERS == pytest.approx(4.94769, abs=1e-4)


def test_the_true_fifth_shaft_harmonic_is_on_the_comb_and_a_bpfi_series_is_not():
    """At 0.5 Hz bins: the 5th harmonic of a comb at F (σ 0.01 %) read as a series is the
    shaft's; a BPFI series at the same speed (4.948 orders, its gap to 5k·F growing as
    0.052·k·F = 2.6k Hz) is decided; and so is a series with a candidate whose only line
    is the series' own fundamental (a fault line taken for the comb's 5th harmonic)."""
    half = 3 * 1e-4 * F_TRUE
    guard = RES
    assert on_candidate_comb(5 * F_TRUE, 1000.0, 4, F_TRUE, half, (1, 2, 3), guard)
    f_bpfi = BPFI_ORDERS * F_TRUE
    assert not on_candidate_comb(f_bpfi, 1000.0, 4, F_TRUE, half, (1, 2, 3), guard)
    assert not on_candidate_comb(f_bpfi, 1000.0, 4, f_bpfi / 5, half, (5,), guard)
    # a candidate the record knows only to ±1 % covers the BPFI series' gap at every k
    # (0.052·k·F against 1 bin + 5k·1 %·F): undecidable, not called
    assert on_candidate_comb(f_bpfi, 1000.0, 4, F_TRUE, 0.01 * F_TRUE, (), guard)


def test_candidates_come_from_the_comb_and_its_sigma():
    """The comb found and not adopted carries its own uncertainty (3 σ, no narrower than a
    refined speed's); a refined speed has no other candidate, nor has a record without a
    shaft line (no comb to mistake a series for)."""
    opts = AnalysisConfig()
    x = machine(None)
    est = estimate_shaft_speed(x, FS, rpm_nominal=60 * F_TRUE * 1.0104)
    (c,) = shaft_candidates(est, 60 * F_TRUE * 1.0104, False, opts)
    assert abs(c.f_hz - F_TRUE) < 0.01 and c.orders[:2] == (1, 2)
    assert c.half_width_hz == max(3 * est.uncertainty_hz, REFINED_SPEED_REL * c.f_hz)
    assert shaft_candidates(est, 60 * F_TRUE, True, opts) == ()
    assert shaft_candidates(None, 3000.0, False, opts) == ()


def _ring(times: np.ndarray, f_hz: float, zeta: float, amps: np.ndarray, n: int) -> np.ndarray:
    x = np.zeros(n)
    m_len = int(FS * 8 / (2 * np.pi * f_hz * zeta))
    t = np.arange(m_len) / FS
    h = np.exp(-2 * np.pi * f_hz * zeta * t) * np.sin(2 * np.pi * f_hz * t)
    for tk, a in zip(times, amps, strict=True):
        i = round(tk * FS)
        if i >= n:
            break
        m = min(m_len, n - i)
        x[i : i + m] += a * h[:m]
    return x


def machine(fault: str | None, seed: int = 0) -> np.ndarray:
    """Shaft lines 1–6 (imbalance/misalignment), a rub once per revolution ringing a 3 kHz mode
    (a shaft-synchronous impact train: harmonics of F in the envelope spectrum), white noise;
    ``fault`` "inner": BPFI impacts at the true speed, load-zone modulated at F, ringing 6.5 kHz."""
    rng = np.random.default_rng(seed)
    n = int(FS * DUR)
    t = np.arange(n) / FS
    ph = 2 * np.pi * F_TRUE * t
    x = sum(a * np.sin((h + 1) * ph + h) for h, a in enumerate((1.0, 0.5, 0.2, 0.3, 0.15, 0.1)))
    rev = np.arange(0, DUR, 1 / F_TRUE)
    rev = rev + 0.0005 * rng.standard_normal(rev.size)
    x = x + _ring(rev, 3000.0, 0.05, np.ones(rev.size), n)
    if fault == "inner":
        fi = BPFI_ORDERS * F_TRUE
        tk = np.cumsum((1 + 0.01 * rng.standard_normal(int(DUR * fi) + 5)) / fi)
        x = x + _ring(tk, 6500.0, 0.03, 0.6 + 0.4 * np.cos(2 * np.pi * F_TRUE * tk), n)
    return x + 0.3 * rng.standard_normal(n)


def _verdict(x: np.ndarray, err: float):
    rec = Recording(x=x, fs=FS, unit="m/s^2", source="synthetic ADI-like machine")
    return analyze(rec, ER10K, rpm=60 * F_TRUE * (1 + err), keep_artifacts=False)


@pytest.mark.parametrize("err", [0.0104, -0.0104, 0.02, -0.02])
def test_a_healthy_machine_is_not_faulty_at_a_stated_speed_off_by_err(err):
    """The comb (confidence 1, σ ≈ 0.002 %) sits at a mains-synchronous speed, so the stated
    speed is kept (methods.md §2); the rub's envelope harmonics 4×, 5× lie in the ball and inner
    windows off the stated comb. Before: "ball" at 1.00 at +1.04 %, +2 % and −1.04 %."""
    res = _verdict(machine(None), err)
    assert not res.operating.rpm_refined
    assert res.diagnosis.fault == "none", res.diagnosis


@pytest.mark.parametrize("err", [0.0, 0.0104, 0.02, -0.02])
def test_an_inner_race_fault_off_the_shaft_orders_is_still_found_at_err(err):
    """The same machine with a BPFI impact train at the true speed: its series' gap to the
    candidate comb's harmonics grows as 2.6·k Hz, beyond the comb's uncertainty: inner."""
    res = _verdict(machine("inner"), err)
    assert res.diagnosis.fault == "inner", res.diagnosis


@pytest.mark.realdata
@pytest.mark.parametrize(
    ("rid", "err"),
    [
        ("adi_3000_gob_gs_vhil_wa_00lb_y", 0.01),  # before: outer 0.50
        ("adi_3000_gob_gs_vhil_wa_00lb_y", 0.02),  # before: ball 1.00
        ("adi_3000_gob_gs_vhil_wa_00lb_y", -0.02),  # before: outer 1.00
        ("adi_3000_gob_gs_vlil_wa_11lb_y", 0.02),  # before: ball 1.00
    ],
)
def test_a_healthy_adi_machine_at_a_stated_speed_off_by_err_is_not_faulty(real_data_dir, rid, err):
    """Healthy ADI records (a good bearing on a rig with a bent shaft or misalignment, 2 s at
    20 kHz) at a stated speed 1–2 % high or low, like a nameplate value: their comb (confidence
    1.0, σ 0.01–0.03 %) sits at the 50 Hz synchronous speed and is not adopted, and the lines
    called before were its harmonics (4×, 5×, 3×): "none"."""
    from bearingdiag.bearing.geometry import bearing_from_sidecar
    from bearingdiag.io import read

    rec = read(real_data_dir / f"{rid}.wav")
    rec.meta["rpm"] = float(rec.meta["rpm"]) * (1 + err)
    res = analyze(rec, bearing_from_sidecar(rec.meta["bearing"], rid), keep_artifacts=False)
    assert res.diagnosis.fault == "none", res.diagnosis


def _wandering_machine(rpm: float, wander: float, fault: str, dur: float, seed: int) -> np.ndarray:
    """The reviewer's ADI-like record (review23 finding 1): shaft harmonics 1–8 whose speed
    wanders sinusoidally by ±``wander`` (the comb then cannot fix the speed: σ of several %),
    a loaded bearing's BPFO line, noise, and an outer-race impact train at 3.05231 × the
    instantaneous shaft phase (ER-10K), ringing 4.2 kHz."""
    rng = np.random.default_rng(seed)
    n = int(FS * dur)
    t = np.arange(n) / FS
    rel = wander * np.sin(2 * np.pi * t / (0.9 * dur) + rng.uniform(0, 6.3))
    cyc = rpm / 60 * np.cumsum(1 + rel) / FS
    phase = 2 * np.pi * cyc
    amps = (1.0, 0.6, 0.4, 0.5, 0.3, 0.25, 0.2, 0.15)
    x = sum(a * np.cos(k * phase + rng.uniform(0, 6.3)) for k, a in enumerate(amps, 1))
    x = x + 0.15 * np.cos(3.05231 * phase) + 0.3 * rng.standard_normal(n)
    if fault == "outer":
        f_cyc = 3.05231 * cyc
        hits = np.nonzero(np.diff(np.floor(f_cyc)) > 0)[0]
        pulses = np.zeros(n)
        pulses[hits] = 1.5
        t_h = np.arange(200) / FS
        x = x + np.convolve(pulses, np.exp(-2 * np.pi * 4200 * 0.04 * t_h)
                            * np.sin(2 * np.pi * 4200 * t_h))[:n]  # fmt: skip
    return x


def test_an_imprecise_comb_is_no_candidate_an_outer_fault_at_the_exact_speed_is_found():
    """Stated speed exact (3000 rpm), speed wandering ±1 % over 5 s: the comb's σ is a few %
    of the speed, so it cannot say which line is an integer order and is no candidate; the
    outer race at 3.05 orders is called. Before (the first candidate rule, any σ): "none"
    ("undecidable: … lies on the shaft comb … σ 3.2 Hz")."""
    x = _wandering_machine(3000.0, 0.010, "outer", 5.0, 3000 + 7 * 5 + 5)
    rec = Recording(x=x, fs=FS, unit="m/s^2", source="synthetic wandering ADI-like machine")
    res = analyze(rec, ER10K, rpm=3000.0, keep_artifacts=False)
    assert res.diagnosis.fault == "outer", res.diagnosis
