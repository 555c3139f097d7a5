"""The independent signal model (benchmarks/_phenom.py) against its own stated truth: the
envelope of its impulse train has its line at the stated fault frequency, and the impulse times
carry the stated speed drift. The model shares no code with bearingdiag, so these checks use
numpy only."""

from __future__ import annotations

import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
import _phenom as ph


def _params(**kw) -> ph.Params:
    base = ph.Params(
        bearing="fag-807811",
        fault="outer",
        rpm_mean=900.0,
        fs=12_000.0,
        duration_s=4.0,
        snr_db=30.0,
        interference="clean",
        drift=0.0,
        drift_shape="linear",
        mean_slip=0.005,
        jitter=0.015,
        resonances_hz=(3000.0,),
        damping=(0.05,),
        resonance_gains=(1.0,),
        load_eps=0.4,
        amp_cv=0.2,
        inner_hit_ratio=0.5,
        interference_db=0.0,
        seed=11,
    )
    return replace(base, **kw)


def test_catalog_orders_match_the_published_ones():
    """The railway unit's kinematic orders as its catalog entry states them (BPFO 7.29,
    BPFI 9.71, FTF 0.429 × shaft speed)."""
    o = ph.load_geometry("fag-807811").orders()
    assert o["bpfo"] == pytest.approx(7.29, abs=0.01)
    assert o["bpfi"] == pytest.approx(9.71, abs=0.01)
    assert o["ftf"] == pytest.approx(0.429, abs=0.001)


@pytest.mark.parametrize("fault", ["outer", "inner", "ball"])
def test_envelope_line_at_the_stated_fault_frequency(fault):
    """Squared envelope spectrum of the noise-free record: the strongest line within ±5 % of
    the stated fault frequency sits on it (within one bin) and stands clear of its window."""
    rec = ph.generate(_params(fault=fault))
    f0 = rec.truth["fault_hz"]
    x = rec.x - rec.x.mean()
    n = x.size
    spec = np.fft.fft(x)
    h = np.zeros(n)
    h[0] = 1.0
    h[1 : (n + 1) // 2] = 2.0
    if n % 2 == 0:
        h[n // 2] = 1.0
    env2 = np.abs(np.fft.ifft(spec * h)) ** 2
    ses = np.abs(np.fft.rfft(env2 - env2.mean()))
    alpha = np.fft.rfftfreq(n, 1.0 / rec.fs)
    win = (alpha > 0.95 * f0) & (alpha < 1.05 * f0)
    i = np.argmax(np.where(win, ses, 0.0))
    assert abs(alpha[i] - f0) <= 1.5 / rec.params.duration_s
    assert ses[i] > 10 * np.median(ses[win])


@pytest.mark.parametrize("drift", [0.02, -0.03])
def test_impulse_times_carry_the_stated_drift(drift):
    """A linear speed drift d makes the impulse count a quadratic in time whose rate moves by
    d × the mean rate over the record (the impulses integrate the instantaneous speed)."""
    p = _params(fault="inner", drift=drift, duration_s=6.0, jitter=0.01, fs=12_000.0)
    rec = ph.generate(p)
    t = rec.truth["impulse_times_s"]
    k = np.arange(t.size)
    c2, c1, _ = np.polyfit(t, k, 2)
    rate0, rate1 = c1, c1 + 2 * c2 * p.duration_s
    measured = (rate1 - rate0) / (0.5 * (rate0 + rate1))
    assert measured == pytest.approx(drift, rel=0.15)
    assert rec.truth["drift_measured"] == pytest.approx(abs(drift), rel=1e-3)
    assert rec.truth["rpm_mean"] == pytest.approx(p.rpm_mean, rel=1e-4)
    assert 0.5 * (rate0 + rate1) == pytest.approx(rec.truth["fault_hz"], rel=0.01)
