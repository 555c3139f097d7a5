"""The carriers above a band read an octave above it (``detection.carrier_gap_octave``, an
option; docs/methods.md §7, docs/validation.md "Load-zone entry of the railway units").

Simulator truths (the 5-DOF model, physics.md §3): a healthy railway axlebox unit (FAG 807811,
17 tapered rollers, line contact) at 600 rpm under 5000 N with 60 µm clearance carries its load
on 2–3 rollers, and each roller entering the load zone is a BPFO-periodic shock. It rings the
structure's low modes — the band the selector picks sits on one of them, the mode's flank just
above the band — and little above; an outer-race spall at the load line rings the modes an
octave and more above the band. With the test an octave above the band and the test as a veto
the healthy unit is "none" and its outer spall stays "outer"."""

from __future__ import annotations

import pytest

from bearingdiag.diagnose.carrier import upper_band_hz
from bearingdiag.diagnose.detect import DetectionConfig
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.io.recording import Recording

#: the axlebox unit's operating point (the railway units of accuracy_sim.py's geometry group;
#: other seeds and a longer record here)
_CASE = {"rpm": 600.0, "radial_load_n": 5000.0, "clearance_um": 60.0}
_ON = DetectionConfig(carrier_gap_octave=True, carrier_gate=True)


def _rec(fault: str, seed: int) -> Recording:
    from bearingdiag.sim.run import simulate

    kw = {"defect_width_mm": 0.1778} if fault != "none" else {}
    sim = simulate("fag-807811", fault=fault, duration_s=1.5, snr_db=0.0, seed=seed, **_CASE, **kw)
    return Recording(x=sim.x, fs=sim.fs, unit=sim.unit, source=f"sim {fault}")


def _analyze(rec: Recording, det: DetectionConfig | None = None):
    kw = {} if det is None else {"detection": det}
    return analyze(rec, "fag-807811", keep_artifacts=False, **_CASE, **kw)


def test_the_gap_starts_an_octave_above_the_band_and_needs_an_octave_above_it():
    """The carriers above a band at 3.6-4.2 kHz: at 50 kHz from its top edge, or with the gap
    from twice it; at 20 kHz the gap would leave less than an octave (8.3 → 10 kHz), so the
    carriers start at the edge as without it; at 12 kHz nothing is an octave wide: none."""
    from types import SimpleNamespace

    band = SimpleNamespace(center_hz=3906.0, bandwidth_hz=520.0)
    top = 3906.0 + 260.0
    assert upper_band_hz(band, 50_000.0) == (top, 25_000.0)
    assert upper_band_hz(band, 50_000.0, gap=True) == (2 * top, 25_000.0)
    assert upper_band_hz(band, 20_000.0, gap=True) == (top, 10_000.0)
    assert upper_band_hz(band, 12_000.0, gap=True) is None
    assert upper_band_hz(band, 12_000.0) is None
    # the full-band CPW (0 → fs/2) has nothing above; with the gap its top octave is tested
    full = SimpleNamespace(center_hz=12_500.0, bandwidth_hz=25_000.0)
    assert upper_band_hz(full, 50_000.0) is None
    assert upper_band_hz(full, 50_000.0, gap=True) == (12_500.0, 25_000.0)


@pytest.mark.parametrize("seed", [21, 22, 23])
def test_healthy_axlebox_unit_at_600_rpm_is_none(seed):
    """Simulator truth: no defect. By default its load-zone entry shocks are an outer-race
    call; with the carriers read an octave above the band (beyond the band's own mode) and the
    test as a veto they are not in the carriers a defect rings: "none"."""
    rec = _rec("none", seed)
    res = _analyze(rec, _ON)
    assert res.fault == "none", (res.diagnosis, res.family("outer").notes)
    assert any("low carriers only" in n for n in res.family("outer").notes), res.family(
        "outer"
    ).notes


@pytest.mark.parametrize("seed", [21, 22])
def test_the_same_unit_with_an_outer_spall_stays_outer(seed):
    """Simulator truth: a 0.18 mm outer-race spall at the load line of the same unit, load and
    clearance. Its impacts ring the modes an octave above the band: "outer"."""
    res = _analyze(_rec("outer", seed), _ON)
    assert res.fault == "outer", res.diagnosis
