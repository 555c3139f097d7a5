"""Decimation of the simulator's internal-rate output: a flat, zero-phase Kaiser FIR.

Passband to 0.40·fs_out, stopband from 0.50·fs_out, 100 dB (ripple ≈ 1e-5; physics.md §3.6).
The streaming path (what :func:`~bearingdiag.sim.run.simulate` uses) needs neither
``scipy.signal`` nor its import (≈ 0.4 s of every ``bearingdiag simulate`` run): the window
design is Kaiser's closed form and the polyphase sums a small compiled loop.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

#: Anti-alias FIR: passband to 0.40·fs, stopband from 0.50·fs, Kaiser window, 100 dB (ripple
#: ≈ 1e-5, i.e. ≪ 0.1 %; physics.md §3.6).
_FIR_PASS, _FIR_STOP, _FIR_ATTEN_DB = 0.40, 0.50, 100.0


def _kaiser_fir(q: int) -> np.ndarray:
    """Odd-length, unit-DC-gain Kaiser low-pass for decimation by q (flat to 0.4·fs_out).

    What ``scipy.signal.kaiserord`` and ``firwin`` give (Kaiser 1974; Oppenheim & Schafer,
    *Discrete-Time Signal Processing*, §7.5.3): β = 0.1102 (A − 8.7) for A > 50 dB, length
    ⌈(A − 7.95)/(2.285 π Δ) + 1⌉ made odd (Δ: transition width over the input Nyquist), and the
    Kaiser-windowed sinc at the mid-transition cutoff, normalised to unit DC gain.
    """
    nyq_in = 0.5 * q  # in units of the output rate
    a = _FIR_ATTEN_DB
    width = (_FIR_STOP - _FIR_PASS) / nyq_in
    beta = 0.1102 * (a - 8.7)  # Kaiser's β for A > 50 dB
    numtaps = math.ceil((a - 7.95) / 2.285 / (math.pi * width) + 1) | 1
    cutoff = 0.5 * (_FIR_PASS + _FIR_STOP) / nyq_in
    m = np.arange(numtaps) - 0.5 * (numtaps - 1)
    h = cutoff * np.sinc(cutoff * m) * np.kaiser(numtaps, beta)
    return h / h.sum()


@njit(cache=True, error_model="numpy", fastmath={"contract", "reassoc"}, nogil=True)
def _fir_down(hr: np.ndarray, seg: np.ndarray, q: int, first: int, out: np.ndarray) -> None:
    """out[c, j] = Σ_i h[i]·seg[c, first + j·q − i], with ``hr`` = h reversed (contiguous)."""
    nt = hr.size
    for c in range(seg.shape[0]):
        for j in range(out.shape[1]):
            b = first + j * q - nt + 1
            acc = 0.0
            for i in range(nt):
                acc += hr[i] * seg[c, b + i]
            out[c, j] = acc


def decimate_flat(x: np.ndarray, q: int) -> np.ndarray:
    """Zero-phase decimation by an integer q with a flat-passband Kaiser FIR (physics.md §3.6).

    Output sample k is the filtered input at index k·q; passband ripple ≈ 1e-5 up to 0.4 of the
    output rate, ≥ 100 dB rejection above 0.5 of it.
    """
    if q == 1:
        return np.array(x, dtype=float, copy=True)
    from scipy.signal import resample_poly

    return resample_poly(x, 1, q, axis=0, window=_kaiser_fir(q))


class _StreamDecimator:
    """Chunk-wise :func:`decimate_flat` that keeps only the output samples [k_first, k_stop).

    Output k is Σ_i h[i]·x[k·q + c − i] (zero-phase, c = (len(h) − 1)/2, zeros before x[0]),
    the same sums as :func:`scipy.signal.resample_poly`, computed by :func:`_fir_down` on each
    new stretch of raw samples, so memory stays bounded by one chunk plus the record.
    """

    def __init__(self, q: int, n_cols: int, k_first: int, k_stop: int) -> None:
        self.q = q
        self.h = _kaiser_fir(q) if q > 1 else np.ones(1)
        self.hr = np.ascontiguousarray(self.h[::-1])
        self.c = (self.h.size - 1) // 2
        self.lag = -(-2 * self.c // q)  # L = ceil(2c/q)
        self.k_first, self.k_stop = k_first, k_stop
        self.next_k = k_first
        self.g0 = -self.c - self.lag * q  # global raw index of pending[0] (zeros before 0)
        self.pending = np.zeros((-self.g0, n_cols))
        self.out = np.empty((k_stop - k_first, n_cols))

    def push(self, x: np.ndarray) -> None:
        """Take the next raw samples (rows) and filter every output they complete."""
        self.pending = np.concatenate([self.pending, x])
        g_end = self.g0 + self.pending.shape[0]
        q, c, lag = self.q, self.c, self.lag
        k_max = min((g_end - 1 - c) // q, self.k_stop - 1)
        k_lo = self.next_k
        if k_max >= k_lo:
            a = k_lo * q + c - lag * q  # start of the stretch, aligned so output k_lo is at lag
            seg = self.pending[a - self.g0 : k_max * q + c + 1 - self.g0]
            n = k_max - k_lo + 1
            y = np.empty((seg.shape[1], n))
            _fir_down(self.hr, np.ascontiguousarray(seg.T), q, lag * q, y)
            self.out[k_lo - self.k_first : k_max - self.k_first + 1] = y.T
            self.next_k = k_max + 1
        keep_from = self.next_k * q + c - lag * q
        if keep_from > self.g0:
            drop = min(keep_from - self.g0, self.pending.shape[0])
            self.pending = self.pending[drop:]
            self.g0 += drop

    def finish(self) -> np.ndarray:
        """Flush with trailing zeros (as resample_poly pads) and return the kept outputs."""
        if self.next_k < self.k_stop:
            need = (self.k_stop - 1) * self.q + self.c + 1 - (self.g0 + self.pending.shape[0])
            self.push(np.zeros((max(need, 0), self.pending.shape[1])))
        return self.out
