"""Candidate demodulation bands beyond the pipeline's own (issue 14.2).

The fast kurtogram of the raw signal must stay above a fixed floor (15 × the highest fault
frequency): below it the discrete, non-impulsive part — shaft harmonics and the
varying-compliance vibration of a loaded healthy bearing — beats in any envelope and shows the
fault frequencies. Removing that part first lets every band compete: cepstral pre-whitening
(X/|X|; Sawalhi & Randall 2011, Borghesani et al. 2013) flattens each discrete line to the
level of one noise bin, after which a band is chosen for its impulsiveness alone (Antoni 2007)
and may lie anywhere above the cyclic frequencies the detection examines. A wide, slow defect
whose impacts excite only the low structural modes is then seen.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np


def whiten(spec: np.ndarray) -> np.ndarray:
    """X/|X| (bins with |X| = 0 stay 0): cepstral pre-whitening in the frequency domain."""
    mag = np.abs(spec)
    return np.divide(spec, mag, out=np.zeros_like(spec), where=mag > 0)


def whitened_kurtogram_band(
    spec: np.ndarray,
    n: int,
    fs: float,
    f_max: float,
    alpha_max_hz: float,
    f_lo: float,
    opts: Any,
    kurtogram_band: Any,
) -> tuple[Any, Any]:
    """The fast-kurtogram band of the cepstrally pre-whitened record and its SES.

    Parameters
    ----------
    spec : ndarray
        rfft of the (mean-removed) record, length n // 2 + 1.
    n, fs : int, float
        Record length (samples) and sampling rate (Hz).
    f_max, alpha_max_hz : float
        Highest fault frequency and highest cyclic frequency examined (Hz).
    f_lo : float
        Lowest eligible band edge (Hz): above every cyclic frequency examined.
    opts : AnalysisOptions
    kurtogram_band : callable
        The pipeline's band picker (``_kurtogram_band``), applied to the whitened record.

    Returns
    -------
    (Band, Kurtogram)
        The band is labelled ``"kurtogram-cpw"``; its SES is that of the whitened spectrum.
    """
    import scipy.fft as sfft

    white = whiten(spec)
    white[: math.ceil(f_lo * n / fs)] = 0.0
    # band *selection* on a quarter of the raw kurtogram's samples (1.3 s at 50 kHz): the whitened
    # record has no strong lines to resolve, and the SES still uses the whole record
    n_k = min(n, opts.kurtogram_max_samples // 4)
    xk = sfft.irfft(white, n=n)[:n_k]
    band, kg = kurtogram_band(xk, white, n, fs, f_max, alpha_max_hz, opts, f_lo)
    return replace(band, method="kurtogram-cpw"), kg


__all__ = ["whiten", "whitened_kurtogram_band"]
