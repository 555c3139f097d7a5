"""Computed order tracking: resampling to uniform shaft angle and (squared envelope) order spectra.

Arrays, Hz and orders only (physics.md §4.7; Fyfe & Munck 1997; Borghesani et al. 2013).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.fft as sfft

from bearingdiag.dsp import _validate as V
from bearingdiag.errors import ParameterError


@dataclass(frozen=True)
class OrderSpectrum:
    """A one-sided amplitude spectrum over shaft orders.

    Attributes
    ----------
    order : ndarray
        Order axis (multiples of the shaft speed), spacing 1/``n_rev``.
    amplitude : ndarray
        Amplitude per order bin (signal unit; squared for a squared envelope).
    dc : float
        Mean of the angle-domain signal.
    resolution_order : float
        Bin spacing 1/``n_rev`` (orders).
    n_rev : float
        Shaft revolutions analysed.
    samples_per_rev : int
        Angular sampling N_r.
    envelope_kurtosis : float
        E|z|⁴/(E|z|²)² − 2 of the band's complex envelope (time domain), or NaN.
    """

    order: np.ndarray
    amplitude: np.ndarray
    dc: float
    resolution_order: float
    n_rev: float
    samples_per_rev: int
    envelope_kurtosis: float = float("nan")


def angular_resample(
    x, fs: float, angle_rev, samples_per_rev: int, *, anti_alias: bool = True
) -> tuple[np.ndarray, np.ndarray]:
    """Resample ``x`` onto uniform shaft-angle steps (computed order tracking).

    Parameters
    ----------
    x : array_like, shape (N,)
        Signal sampled at ``fs``.
    fs : float
        Sampling rate (Hz).
    angle_rev : array_like, shape (N,)
        Shaft angle (revolutions) at each sample, increasing (from a tacho or a speed curve).
    samples_per_rev : int
        N_r, angular samples per revolution.
    anti_alias : bool
        Low-pass ``x`` before resampling at 0.45·N_r·f_min (f_min: the slowest instantaneous
        shaft frequency), so no order above N_r/2 folds into the angle-domain spectrum at any
        speed; orders below 0.45·N_r·f_min/f_max pass untouched everywhere.

    Returns
    -------
    x_theta : ndarray
        Samples at angles ``theta_rev``.
    theta_rev : ndarray
        The uniform angle grid (rev), from the first to the last whole step inside the record.

    Notes
    -----
    Fyfe & Munck (1997): angle known at every sample (monotone interpolation of tacho times or
    the integral of a speed curve), then interpolation onto the uniform angle grid; a cubic
    (PCHIP-free, C² spline) interpolation of the band-limited signal keeps the interpolation
    error far below the linear one.

    References
    ----------
    K.R. Fyfe, E.D.S. Munck, MSSP 11 (1997) 187-205; physics.md §4.7.
    """
    from scipy.interpolate import CubicSpline

    fs = V.positive(fs, "fs")
    x = V.signal(x, min_len=16)
    th = np.asarray(angle_rev, dtype=float)
    if th.shape != x.shape:
        raise ParameterError("angle_rev must have one value per sample of x")
    d = np.diff(th)
    if not np.all(d > 0):
        raise ParameterError("shaft angle must increase strictly (speed > 0 everywhere)")
    if isinstance(samples_per_rev, bool) or int(samples_per_rev) < 4:
        raise ParameterError(f"samples_per_rev must be an integer >= 4, got {samples_per_rev!r}")
    n_r = int(samples_per_rev)
    f_inst = d * fs  # rev/s between samples
    f_min = float(f_inst.min())
    if anti_alias:
        fc = 0.45 * n_r * f_min
        if fc < 0.5 * fs:
            from scipy.signal import butter, sosfiltfilt

            sos = butter(8, fc, btype="low", fs=fs, output="sos")
            x = sosfiltfilt(sos, x)
    grid = np.arange(math.ceil(th[0] * n_r), math.floor(th[-1] * n_r) + 1) / n_r
    if grid.size < 16:
        raise ParameterError("fewer than 16 angular samples: record too short or too slow")
    return CubicSpline(th, x)(grid), grid


def order_spectrum(x_theta, samples_per_rev: int) -> OrderSpectrum:
    """One-sided amplitude spectrum of an angle-domain signal (rectangular window)."""
    y = V.signal(x_theta, "x_theta", min_len=16)
    n = y.size
    dc = float(np.mean(y))
    spec = sfft.rfft(y - dc)
    amp = np.abs(spec) / n
    amp[1 : (n + 1) // 2] *= 2.0
    n_rev = n / float(samples_per_rev)
    order = np.arange(amp.size) / n_rev
    return OrderSpectrum(order, amp, dc, 1.0 / n_rev, n_rev, int(samples_per_rev))


def squared_envelope_order_spectrum(
    z_band,
    fs_band: float,
    angle_rev,
    *,
    max_order: float,
    samples_per_rev: int | None = None,
) -> OrderSpectrum:
    """Squared envelope order spectrum of a (complex) demodulated band signal.

    The resonance is fixed in Hz, so the band is demodulated in time (``z_band`` is its
    analytic or baseband complex signal); only the squared envelope |z|² is resampled to
    uniform angle, after an anti-alias low-pass, and Fourier-transformed (Borghesani et al.
    2013). Its lines sit at the fault orders whatever the speed did.

    Parameters
    ----------
    z_band : array_like of complex (or real), shape (M,)
        Band signal sampled at ``fs_band``.
    fs_band : float
        Its sampling rate (Hz).
    angle_rev : array_like, shape (M,)
        Shaft angle (rev) at each sample.
    max_order : float
        Highest order wanted; N_r is chosen so it lies below 0.45·N_r·f_min/f_max.
    samples_per_rev : int, optional
        Override N_r.

    Returns
    -------
    OrderSpectrum
        Amplitudes up to ``max_order`` (plus a margin), in the squared unit.

    References
    ----------
    P. Borghesani, R. Ricci, S. Chatterton, P. Pennacchi, MSSP 38 (2013) 23-35; Randall &
    Antoni, MSSP 25 (2011) 485, §4 and App. B.
    """
    fs_band = V.positive(fs_band, "fs_band")
    max_order = V.positive(max_order, "max_order")
    z = np.asarray(z_band)
    e = (z.real**2 + z.imag**2).astype(np.float64) if np.iscomplexobj(z) else z.astype(float) ** 2
    th = np.asarray(angle_rev, dtype=float)
    f_inst = np.diff(th) * fs_band
    if f_inst.size == 0 or not np.all(f_inst > 0):
        raise ParameterError("shaft angle must increase strictly (speed > 0 everywhere)")
    ratio = float(f_inst.max() / f_inst.min())
    if samples_per_rev is None:
        n_r = 2 ** math.ceil(math.log2(max(8.0, max_order * ratio / 0.4)))
    else:
        n_r = int(samples_per_rev)
    # the envelope's sampling rate must stay above the angle-domain rate N_r·f_max (no
    # information is made up by upsampling, but the cubic interpolation needs ~2 samples
    # per angular step at most speeds); decimate the envelope to what N_r needs
    f_max_inst = float(f_inst.max())
    want = 2.5 * n_r * f_max_inst
    q = max(1, math.floor(fs_band / want))
    dc0 = float(np.mean(e))
    k_env = float(np.mean(e * e) / (dc0 * dc0) - 2.0) if dc0 > 0 else float("nan")
    if q > 1:
        from scipy.signal import resample_poly

        e = resample_poly(e - dc0, 1, q) + dc0
        th = th[::q][: e.size]
        e = e[: th.size]
        fs_e = fs_band / q
    else:
        fs_e = fs_band
    xt, _ = angular_resample(e, fs_e, th, n_r, anti_alias=True)
    os_ = order_spectrum(xt, n_r)
    keep = min(os_.amplitude.size, math.ceil(1.1 * max_order / os_.resolution_order) + 2)
    return OrderSpectrum(
        os_.order[:keep],
        os_.amplitude[:keep],
        os_.dc,
        os_.resolution_order,
        os_.n_rev,
        n_r,
        k_env,
    )


__all__ = [
    "OrderSpectrum",
    "angular_resample",
    "order_spectrum",
    "squared_envelope_order_spectrum",
]
