"""The low band at the full rate: a fast shaft whose demodulation floor lies above fs/5
(issue 14, session 25; methods.md §4, item 5).

Truths: the 5-DOF simulator's 0.18 mm inner-race and ball spalls on the CWRU drive-end bearing
(SKF 6205) at 3600 rpm, sampled at 12 kHz with the structure's mode at 3 kHz, ring that mode;
15 × the highest fault frequency (4.9 kHz, capped at 0.4 fs = 4.8 kHz) lies above it and above
fs/5, so no raw kurtogram cell is eligible above the floor (the raw band falls back to the
whole spectrum with no impulsiveness measured) and no decimation keeps the low band's
Nyquist margin. The fault must be found there, in the low band computed at the full rate, at
the simulator's fault frequency; the healthy twin must stay "none". (Since session 26 the record
is resampled to the shortest fast length whose Nyquist frequency is 1.25 × the floor: the full
rate where the floor is capped at 0.4 fs, as here.)
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.fft as sfft

from bearingdiag.diagnose.bands import low_kurtogram_band
from bearingdiag.diagnose.config import AnalysisConfig
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.io import Recording
from bearingdiag.sim.params import get_preset
from bearingdiag.sim.run import simulate

BEARING, RPM, FS, MODE_HZ, LOAD_N, CLEARANCE_UM = "skf-6205", 3600.0, 12_000.0, 3000.0, 500.0, 20.0


def _mode(f_hz: float) -> dict[str, float]:
    """The simulator's resonator tuned to ``f_hz`` (its mass and damping ratio kept)."""
    p = get_preset("cwru6205")
    k = p.resonator_mass_kg * (2 * math.pi * f_hz) ** 2
    c = 2 * p.resonator_damping_ratio * math.sqrt(k * p.resonator_mass_kg)
    return {"resonator_stiffness_n_m": k, "resonator_damping_ns_m": c}


def _sim(fault: str, snr_db: float, seed: int = 1):
    kw = _mode(MODE_HZ)
    if fault != "none":
        kw["defect_width_mm"] = 0.1778
    sim = simulate(BEARING, RPM, fault, radial_load_n=LOAD_N, clearance_um=CLEARANCE_UM,
                   duration_s=2.0, fs=FS, seed=seed, snr_db=snr_db, **kw)  # fmt: skip
    return sim, Recording(x=sim.x, fs=sim.fs, unit=sim.unit, source=f"sim {fault}")


def _analyze(rec: Recording):
    return analyze(rec, BEARING, rpm=RPM, radial_load_n=LOAD_N, clearance_um=CLEARANCE_UM,
                   keep_artifacts=False)  # fmt: skip


@pytest.mark.parametrize(
    ("fault", "key", "snr_db"), [("inner", "bpfi", -5.0), ("ball", "bdf", 0.0)]
)
def test_a_spall_ringing_a_mode_below_a_high_floor_is_found_in_the_full_rate_low_band(
    fault, key, snr_db
):
    sim, rec = _sim(fault, snr_db)
    res = _analyze(rec)
    # main 93f05c5 said "none" here: the series stood at p < 1e-80 in the raw full band,
    # which no impulsiveness was measured for (z 0), and no low band was computed
    assert res.fault == fault, res.diagnosis
    ev = res.family(fault)
    assert ev.band_method == "kurtogram-low"
    # at the simulator's fault frequency (its kinematics; slip and load shift it < 2 %)
    assert abs(ev.found_hz / sim.truth["expected_hz"][key] - 1.0) < 0.02


def test_its_healthy_twin_stays_none():
    _, rec = _sim("none", -5.0)
    assert _analyze(rec).fault == "none"


def test_the_low_band_exists_when_the_floor_lies_above_a_fifth_of_fs():
    """No decimation by 2^m ≥ 2 keeps the Nyquist frequency ≥ 1.25 × a floor above fs/5: the
    tree runs at the full rate, its band below the floor and above the cyclic frequencies
    examined, and it is the structure's mode that the kurtogram finds impulsive there."""
    _, rec = _sim("inner", 0.0)
    x = np.asarray(rec.x, float) - np.mean(rec.x)
    res = _analyze(rec)
    c = res.frequencies.corrected
    f_max = max(c.bpfo_hz, c.bpfi_hz, c.bdf_hz)
    opts = AnalysisConfig()
    floor = min(opts.min_band_factor * f_max, 0.4 * FS)
    assert floor > FS / 5
    alpha_max = 4 * f_max + (opts.detection.n_sidebands + 1) * c.shaft_hz
    band = low_kurtogram_band(sfft.rfft(x), x.size, FS, f_max, c.shaft_hz, alpha_max, floor, opts)
    assert band is not None
    lo, hi = band.center_hz - band.bandwidth_hz / 2, band.center_hz + band.bandwidth_hz / 2
    assert alpha_max <= lo and hi <= floor + 1e-6
    assert lo <= MODE_HZ <= hi
    assert band.z >= opts.impulsive_z


def test_an_inner_race_at_3749_rpm_keeps_its_confidence_against_its_own_sidebands():
    """The review's set-W record W02 (er-10k 3749.2 rpm, 540 N, 31.5 µm, 12 kHz, mode 2.46 kHz,
    3 s, the simulator's default sensor noise): inner 1.00 on main, inner 0.00 with the band
    and session 27's cap. In the low band a ball series stands at 10^-15097 beside the inner
    race's 10^-10717, its harmonics k·(BPFI − f_s) = k·BPFI − k·f_s (k = 1…4): the inner
    race's own ±f_s sidebands, each weaker than the harmonic it flanks, the modulation of a
    spall turning through the load zone (McFadden & Smith 1984), so not a rival
    (verdict_lines.is_modulation). Fails without the rule (confidence 0.0000)."""
    sim = simulate("er-10k", 3749.2, "inner", radial_load_n=540.0, clearance_um=31.5,
                   duration_s=3.0, fs=12_000.0, seed=25025006, defect_width_mm=0.1778,
                   **_mode(2460.0))  # fmt: skip
    rec = Recording(x=sim.x, fs=sim.fs, unit=sim.unit, source="sim inner")
    res = analyze(rec, "er-10k", rpm=3749.2, radial_load_n=540.0, clearance_um=31.5,
                  keep_artifacts=False)  # fmt: skip
    assert res.fault == "inner"
    assert res.diagnosis.confidence >= 0.5
    inner = res.family("inner")
    assert any("modulation, not a second fault" in n for n in inner.notes), inner.notes
    assert res.diagnosis.also_detected == ()


def test_an_outer_race_keeps_the_band_without_caveat_where_both_are_beyond_the_null():
    """The independent model's record 4 of the quick design, seed 0 (SKF 6205 outer race,
    2472 rpm, 12 kHz, −5 dB, misalignment; its modes at 2.51 and 5.03 kHz; analysed in
    orders): the low band at the full rate (2100–3151 Hz, on the first mode) holds its series
    at p = 0.0 (log10 p −376), below the floor, kept by the first-harmonics test. Until
    session 29 the carriers above were not tested in orders: the untested share 1/2
    (confidence 0.50, a strict xfail). In orders the series is now tested in the near and far
    halves of the carriers above the band (3151–4575, 4575–6000 Hz): p 10^-4 next to the band,
    where its own mode's flank lies, 10^-180 in the far half, where the second mode rang —
    what a spall's broadband impacts do and a mode's monotone flank cannot
    (order_carrier.order_carrier_share, methods.md §7)."""
    from benchmod import load

    am = load("accuracy_model")
    case = am.make_cases(am.DESIGNS["quick"], 0)[4]
    doc = am.run_case(case)
    assert (doc["bearing"], doc["fault"], doc["fs"]) == ("skf-6205", "outer", 12_000.0)
    assert doc["tool"]["verdict"] == "outer"
    assert doc["tool"]["confidence"] >= 0.9  # 0.50 untested in orders (main a02a133)
    outer = next(e for e in doc["tool"]["evidence"] if e["fault"] == "outer")
    assert not any("share 0.50" in n for n in outer["notes"]), outer["notes"]
    assert any("rang a further mode" in n for n in outer["notes"]), outer["notes"]


@pytest.mark.xfail(
    strict=True,
    reason="the carrier share's doubt stays (0.72): a line contact (n = 10/9), whose healthy "
    "rollers' load-zone entry rings one low mode and nothing above as a spall does there; no "
    "record-based test separates them (validation.md, session 29, share29)",
)
def test_an_outer_twin_at_a_low_mode_keeps_its_carrier_share():
    """The wide sweep's dev outer twin 58 (DIRG B1, 1730 rpm, 4500 N, 12 kHz, its mode at
    1.73 kHz, 0 dB): 10^-1440 in the low band, 10^-163 in the whitened kurtogram band. In the
    low band the carriers above its edge (2.6 kHz) hold nothing of the series (share 0.62);
    above the whitened band's edge (2.25 kHz) the mode's flank does (share 1)."""
    from benchmod import load

    nc = load("null_calibration")
    load("_sim_groups")  # imported by wide_record when it runs
    c = nc.wide_cases("dev", 59)[58]
    x, fs, unit = nc.wide_record(c, "outer")
    res = analyze(Recording(x=x, fs=fs, unit=unit, source="sim outer"), c["bearing"], rpm=c["rpm"],
                  radial_load_n=c["load_n"], clearance_um=c["clearance_um"],
                  keep_artifacts=False)  # fmt: skip
    assert res.fault == "outer"
    assert res.diagnosis.confidence >= 0.9  # 0.62 with the low band and the old comparison
