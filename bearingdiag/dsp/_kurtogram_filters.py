"""Antoni's fixed filters of the fast kurtogram (:mod:`bearingdiag.dsp.kurtogram`).

J. Antoni, "Fast computation of the kurtogram for the detection of transient faults", MSSP 21
(2007) 108-124; ``Fast_kurtogram.m`` (rev. 12-2014).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

# Antoni's fixed prototype low-passes, MATLAB fir1(16, 0.4) and fir1(24, 2/3·0.4)
# (= scipy.signal.firwin(17, 0.4) and firwin(25, 0.8/3)). Stored, not designed at run
# time, so the analysis path never imports scipy.signal (~0.4 s of CLI start-up);
# tests/test_dsp_kurtogram.py checks them against firwin.
FIR1_16 = np.array(
    [
        -0.0018725211670902768,
        0.0030766971316153824,
        0.010843204057061974,
        -5.6798812653624764e-18,
        -0.040902339055576796,
        -0.044692984361066966,
        0.08101173706022977,
        0.29237130872031336,
        0.4003297952290272,
        0.29237130872031336,
        0.08101173706022977,
        -0.04469298436106698,
        -0.040902339055576796,
        -5.679881265362473e-18,
        0.010843204057061974,
        0.0030766971316153855,
        -0.0018725211670902768,
    ]
)
FIR1_24 = np.array(
    [
        -0.0012472363526519772,
        0.0005755751499834905,
        0.003903930270500736,
        0.007222368706360845,
        0.005016563813651874,
        -0.007785027176542693,
        -0.027243955943037204,
        -0.036333294676528564,
        -0.012738872134641848,
        0.053959755023762934,
        0.14851850968010544,
        0.23282718978692224,
        0.26664898770422957,
        0.23282718978692227,
        0.14851850968010544,
        0.053959755023762934,
        -0.012738872134641853,
        -0.036333294676528585,
        -0.027243955943037204,
        -0.007785027176542697,
        0.00501656381365188,
        0.007222368706360845,
        0.0039039302705007376,
        0.0005755751499834908,
        -0.0012472363526519772,
    ]
)


@lru_cache(maxsize=1)
def _filters() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Antoni's quasi-analytic filters h, g (binary) and h1, h2, h3 (ternary)."""
    n_h = 16
    k = np.arange(n_h + 1)
    h = FIR1_16 * np.exp(2j * np.pi * k * 0.125)  # fir1(16, .4) = firwin(17, .4)
    n = np.arange(2, n_h + 2)
    g = h[np.mod(1 - n, n_h)] * (-1.0) ** (1 - n)  # MATLAB h(1+mod(1-n,N)), 1-based
    n_t = (3 * n_h) // 2
    k = np.arange(n_t + 1)
    h1 = FIR1_24 * np.exp(2j * np.pi * k * 0.25 / 3)
    h2 = h1 * np.exp(2j * np.pi * k / 6)
    h3 = h1 * np.exp(2j * np.pi * k / 3)
    for a in (h, g, h1, h2, h3):
        a.setflags(write=False)
    return h, g, h1, h2, h3


__all__ = ["FIR1_16", "FIR1_24"]
