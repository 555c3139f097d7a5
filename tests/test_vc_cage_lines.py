"""A BPFO series refused below the floor takes its cage-rate lines with it (session 25;
methods.md §4 item 3, detect.varying_compliance_rule).

Truths: the 5-DOF simulator's 0.18 mm outer-race spall at a speed whose demodulation floor lies
above the structure's mode. Its impact train repeats once per cage turn (BPFO = Z·FTF: elements
of unequal load make lines at every k·FTF), so where the band's BPFO series is refused as a
healthy bearing's varying compliance, the FTF series in the same band is that series' own and
not a rolling-element defect's modulation: the record is an outer race, never "ball".
"""

from __future__ import annotations

import math

import pytest

from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.io import Recording
from bearingdiag.sim.params import get_preset
from bearingdiag.sim.run import simulate


def _mode(f_hz: float) -> dict[str, float]:
    """The simulator's resonator tuned to ``f_hz`` (its mass and damping ratio kept)."""
    p = get_preset("cwru6205")
    k = p.resonator_mass_kg * (2 * math.pi * f_hz) ** 2
    c = 2 * p.resonator_damping_ratio * math.sqrt(k * p.resonator_mass_kg)
    return {"resonator_stiffness_n_m": k, "resonator_damping_ns_m": c}


# (bearing, rpm, radial load N, clearance µm, fs, mode Hz, duration s, SNR dB or None, seed):
# the review's set W record W02 (er-10k, the simulator's default sensor noise) and the wide
# sweep's dev twin 126 (nsk-7314b, +10 dB); on main 93f05c5 the second was "ball" at 0.99, on
# the full-rate low band before this rule the first was "ball" at 1.00
CASES = [
    ("er-10k", 3749.2, 540.0, 31.5, 12_000.0, 2460.0, 3.0, None, 25025006),
    ("nsk-7314b", 2113.8, 1070.0, 27.7, 12_000.0, 2370.0, 10.0, 10.0, 24014126),
]


@pytest.mark.parametrize("case", CASES, ids=["er-10k-3749rpm", "nsk-7314b-2114rpm"])
def test_an_outer_spalls_cage_rate_lines_are_not_read_as_a_ball_defect(case):
    bearing, rpm, load, cl, fs, mode, dur, snr, seed = case
    sim = simulate(bearing, rpm, "outer", radial_load_n=load, clearance_um=cl, duration_s=dur,
                   fs=fs, seed=seed, snr_db=snr, defect_width_mm=0.1778, **_mode(mode))  # fmt: skip
    res = analyze(Recording(x=sim.x, fs=sim.fs, unit=sim.unit, source="sim outer"), bearing,
                  rpm=rpm, radial_load_n=load, clearance_um=cl, keep_artifacts=False)  # fmt: skip
    assert res.fault in ("outer", "none"), res.diagnosis
    assert "ball" not in res.diagnosis.also_detected
