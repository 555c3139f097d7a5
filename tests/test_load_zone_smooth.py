"""A series the load-zone rule would refuse is refused when its band's envelope is no impact
train (``band_rules._smooth_envelope``; docs/methods.md §7, the load-zone rule, session 24).

Truths: the kurtosis of a complex envelope c = s + n is K = ρ + ν − (S/(S + N))², ρ what the
squared envelope spectrum's lines measure (Antoni 2006, MSSP 20:282; methods.md §5): a smooth
periodic modulation gives K ≤ 0, an impact train of small duty K ≈ ρ. And the simulator's
truth: the reviewer's healthy SKF 6205 at 1200 rpm (review 23, ``h1.py``: "outer" 0.50, the
load-zone rule's two conditions met, its point contact's C¹ varying compliance) is sound; its
twin with a 0.18 mm outer-race spall is not.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from bearingdiag.diagnose.band_rules import _smooth_envelope
from bearingdiag.diagnose.bands import Band
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.diagnose.random_part import RandomPart
from bearingdiag.io import Recording
from bearingdiag.sim.run import simulate

FS, DUR, F0 = 20_000.0, 4.0, 37.0


def _band(x: np.ndarray, lo: float, hi: float) -> Band:
    spec = np.fft.rfft(x)
    b = Band(method="kurtogram", center_hz=(lo + hi) / 2, bandwidth_hz=hi - lo, level=None,
             kurtosis=0.0, null_sigma=1.0, alpha_hz=np.zeros(4), amplitude=np.zeros(4), dc=1.0,
             resolution_hz=1 / DUR)  # fmt: skip
    return replace(b, random_part=RandomPart(spec, x.size, FS, 500.0, 0.01, 0.01, {"kurtogram": b}))


def test_a_smooth_modulation_reads_smooth_and_an_impact_train_does_not():
    rng = np.random.default_rng(4)
    t = np.arange(int(FS * DUR)) / FS
    carrier = np.cos(2 * np.pi * 3000 * t)
    smooth = (1 + 0.8 * np.cos(2 * np.pi * F0 * t)) * carrier + 0.3 * rng.standard_normal(t.size)
    assert _smooth_envelope(_band(smooth, 2500.0, 3500.0), F0) is not None
    hits = np.zeros(t.size)
    hits[(np.arange(0, DUR, 1 / F0) * FS).astype(int)] = 1.0
    ring = np.exp(-2 * np.pi * 3000 * 0.03 * t[:400]) * np.sin(2 * np.pi * 3000 * t[:400])
    train = 20 * np.convolve(hits, ring)[: t.size] + 0.3 * rng.standard_normal(t.size)
    assert _smooth_envelope(_band(train, 2500.0, 3500.0), F0) is None


def _h1(fault: str):
    sim = simulate("skf-6205", 1200.0, fault, duration_s=10.0, fs=40_000.0, seed=3)
    rec = Recording(x=sim.x, fs=sim.fs, unit="m/s^2", source="sim")
    return analyze(rec, "skf-6205", rpm=1200.0, keep_artifacts=False)


def test_the_reviewers_healthy_6205_at_1200_rpm_is_none():
    res = _h1("none")  # before: outer 0.50
    assert res.diagnosis.fault == "none", res.diagnosis
    outer = next(e for e in res.evidence if e.fault == "outer")
    assert any("no impact train" in n for n in outer.notes)


@pytest.mark.parametrize("fault", ["outer"])
def test_its_spalled_twin_is_found(fault):
    assert _h1(fault).diagnosis.fault == fault
