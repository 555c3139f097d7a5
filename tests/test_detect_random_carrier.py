"""An option (``DetectionConfig.random_carrier``, off by default): a series carried by the
record's random part counts in a band that is not impulsive.

Kurtosis is the wrong witness for impacts in noise: a band's excess kurtosis is the impacts'
own divided by (1 + N/S)² (Antoni 2006), so at a low in-band SNR a fault's train is not
kurtotic while its envelope-spectrum series is highly significant. What the impulsiveness gate
guards against — periodic vibrations that are not impacts (varying compliance, shaft and gear
lines) — are discrete lines in the spectrum; a defect's impacts with random slip are not
(``verdict.random_carrier``).
"""

from __future__ import annotations

import numpy as np
import pytest
from synth import impulse_train

from bearingdiag.bearing.geometry import load_bearing
from bearingdiag.diagnose.detect import DetectionConfig
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.diagnose.verdict import RANDOM_CARRIER_NOTE
from bearingdiag.io.recording import Recording

FS = 50_000.0
RPM = 1797.0
BPFO = 107.36  # SKF 6205 at 1797 rpm (CWRU)
ON = DetectionConfig(random_carrier=True)


@pytest.fixture(scope="module")
def b6205():
    return load_bearing("skf-6205")


@pytest.mark.parametrize("seed", [0, 1])
def test_outer_train_in_noise_found_in_a_band_that_is_not_impulsive(b6205, seed):
    """An outer-race impact train (1 % jitter) ringing a 4 kHz mode at −20 dB (full band): the
    band carrying it is not impulsive (z < 3), its BPFO series is, and the spectrum holds no
    discrete line that could make it: with the option the tool names the outer race; by
    default the impulsiveness gate refuses the series."""
    x = impulse_train(BPFO, FS, 2.0, f_res=4000.0, snr_db=-20.0, seed=seed)
    res = analyze(Recording(x, FS, "m/s^2"), b6205, rpm=RPM, detection=ON)
    ev = res.family("outer")
    assert res.fault == "outer", res.diagnosis
    assert any(RANDOM_CARRIER_NOTE in n for n in ev.notes), ev.notes
    assert res.band.impulsive_z < 3.0
    default = analyze(Recording(x, FS, "m/s^2"), b6205, rpm=RPM)
    assert default.fault == "none", default.diagnosis


@pytest.mark.parametrize("snr_db", [-5.0, -10.0])
def test_deterministic_modulation_at_bpfo_stays_none(b6205, snr_db):
    """A 4 kHz carrier amplitude-modulated at BPFO by a smooth periodic law (exp(cos): every
    harmonic of BPFO in its envelope) is periodic but makes no impacts: its lines are discrete,
    so its series is gone from the record's random part and the band's Gaussian kurtosis
    keeps it out, with the option too. The verdict is "none"."""
    t = np.arange(int(2 * FS)) / FS
    x = np.exp(np.cos(2 * np.pi * BPFO * t)) * np.sin(2 * np.pi * 4000.0 * t)
    x /= np.sqrt(np.mean(x**2))
    x = x + np.random.default_rng(3).normal(0.0, 10 ** (-snr_db / 20), t.size)
    res = analyze(Recording(x, FS, "m/s^2"), b6205, rpm=RPM, detection=ON)
    assert res.fault == "none", res.diagnosis
