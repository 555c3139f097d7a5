"""What a band's kurtosis says at the S/N its envelope spectrum measures (methods.md §5).

Truths:

* in additive Gaussian noise a band's complex-envelope kurtosis is K = ρ + ν − (S/(S+N))²,
  ρ the power of the squared envelope's periodic part (its SES lines) over SES(0)², ν ≥ 0 the
  source's random power fluctuation (0 for a deterministic source) — Antoni 2006, *MSSP*
  20:282, K = K_s/(1 + N/S)², written with the SES's own measurement. So an impact train gives
  K ≈ ρ and a smooth modulation K ≤ 0, at every S/N;
* a healthy loaded tapered-roller unit with clearance (the 5-DOF simulator's FAG 807811 at
  1800 rpm, 3000 N, 40 µm) shows below the floor a BPFO series without the first harmonics of
  a varying compliance, in a band §5 finds not impulsive: it must not be called faulty. Its
  rollers' load-zone entry is an impact train (``benchmarks/kurtosis_sn.py``: its band's
  kurtosis refutes a smooth source), as the wide outer spall at −10 dB is, whose kurtosis there
  cannot decide (validation.md, "Sensitivity below the floor"): the gate stays.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.fft as sfft

from bearingdiag.diagnose import band_rules, families
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.dsp.envelope import ses_from_rfft
from bearingdiag.io import Recording
from bearingdiag.sim.run import simulate

FS, T, F0 = 50_000.0, 2.0, 107.5  # k·F0 on the SES's bins (1/T = 0.5 Hz)
BAND = (1500.0, 2500.0)


def _source(kind: str) -> np.ndarray:
    t = np.arange(int(FS * T)) / FS
    if kind == "impacts":  # one decaying 2 kHz ring per period (τ = 0.5 ms): a spall's impacts
        tl = (t * F0 % 1.0) / F0
        return np.exp(-tl / 0.5e-3) * np.sin(2 * np.pi * 2000.0 * tl)
    # a smooth periodic modulation of the same carrier (a varying compliance's envelope)
    return (1.0 + 0.5 * np.cos(2 * np.pi * F0 * t)) * np.cos(2 * np.pi * 2000.0 * t)


def _band(x: np.ndarray):
    return ses_from_rfft(sfft.rfft(x), x.size, FS, BAND)


def _rho(ses) -> float:
    """The SES lines' power at k·F0 over the whole envelope bandwidth, less each bin's noise
    mean (the median of its neighbours / ln 2), over SES(0)²."""
    p = ses.amplitude**2
    out = 0.0
    for k in range(1, int((BAND[1] - BAND[0]) / F0) + 1):
        i = round(k * F0 * T)
        floor = np.median(np.r_[p[i - 40 : i - 2], p[i + 3 : i + 41]]) / math.log(2.0)
        out += (p[i] - floor) / 2.0
    return out / ses.dc**2


@pytest.mark.parametrize("kind", ["impacts", "smooth"])
@pytest.mark.parametrize("snr_db", [6.0, 0.0, -6.0])
def test_band_kurtosis_is_the_ses_line_fraction_less_the_source_share(kind, snr_db):
    s = _source(kind)
    noise = np.random.default_rng(3).standard_normal(s.size)
    big_s, n0 = _band(s).dc, _band(noise).dc  # the source's and the noise's power in the band
    noise *= math.sqrt(big_s / n0 * 10 ** (-snr_db / 10))
    big_n = big_s * 10 ** (-snr_db / 10)
    ses = _band(s + noise)
    k, rho = ses.envelope_kurtosis, _rho(ses)
    sigma_k = 2.0 / math.sqrt((BAND[1] - BAND[0]) * T)  # B·T independent complex samples
    share = (big_s / (big_s + big_n)) ** 2
    # K = ρ + ν − (S/(S+N))², ν = 0 for a deterministic source
    assert abs(k - (rho - share)) < 3 * sigma_k, (k, rho, share)
    if kind == "impacts":  # an impact train: K ≈ ρ (less its duty's share, τ/P ≈ 5 %)
        assert k > 2.33 * sigma_k and 0.8 < k / rho < 1.05
    elif snr_db > 0:  # a smooth source: K ≤ 0 although its SES lines are strong
        assert k < 0 and rho > 5 * sigma_k


def test_a_healthy_tapered_roller_units_low_band_series_is_refused_by_the_gate(monkeypatch):
    seen: dict = {}
    decide = families.decide

    def capture(per_band, bands, *a, **kw):  # the families of every band, before the gate
        seen["per_band"], seen["bands"] = per_band, bands
        return decide(per_band, bands, *a, **kw)

    monkeypatch.setattr(families, "decide", capture)
    # benchmarks/first_harmonics_null.py's record 166 (its seed 7000 + 166)
    sim = simulate("fag-807811", 1800.0, "none", radial_load_n=3000.0, clearance_um=40.0,
                   duration_s=1.0, snr_db=-5.0, seed=7166)  # fmt: skip
    rec = Recording(x=sim.x, fs=sim.fs, unit=sim.unit, source="sim healthy fag-807811")
    res = analyze(rec, "fag-807811", rpm=1800.0, radial_load_n=3000.0, clearance_um=40.0,
                  keep_artifacts=False)  # fmt: skip
    assert res.fault == "none", res.diagnosis
    # below the floor its BPFO series passes every band rule (no first harmonics: not a
    # varying compliance; in the random part; within the slip range) ...
    low = next(e for e in seen["per_band"]["kurtogram-low"] if e.fault == "outer")
    assert low.detected and low.no_first_harmonics and band_rules._NOT_VC in low.notes, low.notes
    # ... and only §5 refuses it: the band is not impulsive against its M cells' null
    assert seen["bands"]["kurtogram-low"].z < 3.0
    out = next(e for e in res.evidence if e.fault == "outer")
    assert not out.detected
