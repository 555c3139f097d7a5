"""Squared envelope spectrum (SES) by the FFT band method, and band-limited complex envelopes.

Randall & Antoni (2011) "Rolling element bearing diagnostics - a tutorial", MSSP 25:485-520, §4.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.fft as sfft

from bearingdiag.dsp import _validate as V
from bearingdiag.dsp._fft import fast_len, rfft_head
from bearingdiag.dsp._windows import hann
from bearingdiag.dsp.transients import GATE_WINDOW_CYCLES, gate_transients
from bearingdiag.errors import ParameterError

WINDOWS = ("rect", "hann")


@dataclass(frozen=True, eq=False)
class SES:
    """A one-sided squared envelope spectrum.

    Attributes
    ----------
    alpha_hz : ndarray
        Cyclic frequencies, ``k / T`` for k = 0, 1, ... (Hz).
    amplitude : ndarray
        One-sided absolute SES amplitude in (input unit)², same length as ``alpha_hz``; the bin at
        0 is the residual after mean removal (zero to rounding).
    dc : float
        Mean of the squared envelope before its removal ("SES DC"), in (input unit)².
    band_hz : tuple of float or None
        Demodulation band (f1, f2) in Hz; ``None`` when the envelope was supplied directly.
    resolution_hz : float
        Bin spacing 1/T in Hz.
    window : str
        ``"rect"`` or ``"hann"`` (coherent-gain corrected).
    fs_env : float
        Sampling rate of the squared envelope the SES was taken from (Hz).
    envelope_kurtosis : float
        E|z|⁴/(E|z|²)² − 2 of the band's complex envelope (:func:`ses_from_rfft` only).
    gated_windows : int
        Transients gated out of the squared envelope before its spectrum (:func:`ses_from_rfft`
        with ``gate``; 0: the SES is the band's as it is).
    """

    alpha_hz: np.ndarray
    amplitude: np.ndarray
    dc: float
    band_hz: tuple[float, float] | None
    resolution_hz: float
    window: str = "rect"
    fs_env: float = field(default=float("nan"))
    envelope_kurtosis: float = field(default=float("nan"))
    gated_windows: int = 0

    @property
    def normalised(self) -> np.ndarray:
        """SES divided by its DC: dimensionless and independent of the sensor gain."""
        if self.dc <= 0:
            return np.zeros_like(self.amplitude)
        return self.amplitude / self.dc

    def at(self, alpha_hz: float) -> float:
        """Amplitude of the bin nearest to ``alpha_hz``."""
        k = round(float(alpha_hz) / self.resolution_hz)
        k = min(max(k, 0), self.amplitude.size - 1)
        return float(self.amplitude[k])


def _spectrum_of_envelope(
    e: np.ndarray,
    n_orig: int,
    fs_env: float,
    window: str,
    *,
    keep: int | None = None,
    own: bool = False,
    dc: float | None = None,
    by_half: bool = False,
):
    """One-sided amplitude spectrum of a squared envelope ``e`` sampled at ``fs_env``.

    ``n_orig`` is the length of the original record, so that the bin spacing is fs/n_orig = 1/T
    even when ``e`` is decimated (len(e) * fs / n_orig == fs_env). ``keep``: only the first
    ``keep`` bins are returned (the same values); ``own``: ``e`` may be overwritten; ``dc``:
    ``float(np.mean(e))`` when the caller has it; ``by_half``: those bins of a length with
    factors 7 or 11 by a complex FFT of half the length (:mod:`bearingdiag.dsp._fft`, equal
    to rounding). ``e`` in single precision (float32) gives its spectrum in single precision
    too (the amplitudes in double).
    """
    if dc is None:
        dc = float(np.mean(e, dtype=np.float64))
    if own:
        e -= dc
    else:
        e = e - dc
    m = e.size
    n_bins = m // 2 + 1
    head = by_half and keep is not None and keep < n_bins
    if window == "hann":
        w = hann(m, periodic=True)  # its DFT is exactly [1/2, -1/4, -1/4]
        spec = rfft_head(e * w, keep) if head else sfft.rfft(e * w)
        scale = float(np.sum(w))
    else:
        spec = rfft_head(e, keep, overwrite=own) if head else sfft.rfft(e, overwrite_x=own)
        scale = float(m)
    if keep is not None and keep < spec.size:
        spec = spec[:keep]
    amp = np.abs(spec)
    del spec
    if amp.dtype != np.float64:
        amp = amp.astype(np.float64)
    amp /= scale
    if m % 2 == 0 and amp.size == n_bins:
        amp[1:-1] *= 2.0  # the Nyquist bin is its own mirror image
    else:
        amp[1:] *= 2.0
    alpha = np.arange(amp.size) * (fs_env / m)
    return alpha, amp, dc


def _analytic_band(x: np.ndarray, fs: float, band_hz, decimate: bool, pad_factor: float = 2.0):
    """Complex analytic band signal of ``x`` by the FFT band method.

    Returns ``(z, fs_z, (f1, f2))``. With ``decimate`` the band is shifted to baseband and the
    spectrum truncated to a length that still holds every lag of ``|z|**2`` (so the SES bins equal
    the full-rate ones), and ``z`` is rescaled so that ``|z|**2`` keeps the input's units.
    """
    spec = sfft.rfft(x - np.mean(x))
    return _analytic_band_from_rfft(spec, x.size, fs, band_hz, decimate, pad_factor)


def _analytic_band_from_rfft(
    spec: np.ndarray,
    n: int,
    fs: float,
    band_hz,
    decimate: bool,
    pad_factor: float = 2.0,
    dtype: type = np.complex128,
    n_lags: int | None = None,
):
    """:func:`_analytic_band` from the rfft ``spec`` of an ``n``-sample record.

    ``n_lags`` (with ``decimate``): only the lags 0 … n_lags − 1 of ``|z|**2`` will be read
    (its spectrum's first bins: a low-passed squared envelope). The band signal is then formed
    at the lowest length that holds them free of aliases, nb + n_lags samples for nb bins (the
    lag j − j' of two bins aliases onto a kept one only when m < nb + n_lags), instead of
    2·nb: those bins are the same to rounding; the others, and the kurtosis, are not.
    """
    df = fs / n
    if band_hz is None:
        f1, f2 = 0.0, fs / 2
    else:
        f1, f2 = V.band(band_hz, fs)
    k1 = max(1, math.ceil(f1 / df - 1e-9))
    k2 = min(n // 2, math.floor(f2 / df + 1e-9))
    if k2 - k1 < 1:
        raise ParameterError(
            f"band_hz = ({f1:g}, {f2:g}) Hz holds fewer than 2 frequency bins at resolution "
            f"{df:g} Hz; widen the band or use a longer record"
        )
    nb = k2 + 1 - k1
    if decimate:
        # 2·nb + 4 keeps every lag of |z|² (and the Hann window's ±1-bin spread) below Nyquist;
        # any longer length keeps them too, with the same SES bins and envelope kurtosis to
        # rounding (|z|⁴'s lags reach 2·nb − 2 < m: its mean over m samples is exact), so the
        # length is the fastest one for the precision (dsp/_fft.py: 5-smooth in single)
        m = fast_len(max(math.ceil(pad_factor * nb), 2 * nb + 4, 16), dtype)
        if n_lags is not None:
            m = min(m, fast_len(max(nb + int(n_lags), 16), dtype))
        if m >= n:
            m, offset = n, k1
        else:
            offset = 0
    else:
        m, offset = n, k1
    full = np.zeros(m, dtype=dtype)
    # 2·X in the band, written straight into the band signal's spectrum (no band-sized copy
    # in double beside it: the same products, ×2 and ×½ being exact)
    xa = full[offset : offset + nb]
    np.multiply(spec[k1 : k2 + 1], 2.0, out=xa, casting="same_kind")
    if n % 2 == 0 and k2 == n // 2:
        xa[-1] *= 0.5  # the Nyquist bin is its own mirror image
    del xa
    z = sfft.ifft(full, overwrite_x=True)
    z *= m / n
    return z, fs * m / n, (f1, f2)


def _squared_envelope(z: np.ndarray) -> np.ndarray:
    """|z|² in double, ``z`` (a band signal the caller drops) overwritten: Re² + Im², the
    squares in z's precision and their sum in double. In double precision the same numbers
    as ``z.real**2 + z.imag**2``; from complex64 each square is rounded to float32 and their
    sum is exact (a float32 rounding of it before session 23). The spectrum is taken in
    double: the bins kept then equal a full rfft's to double rounding, as the streamed
    analysis (diagnose/streaming.py) takes it without ``alpha_max_hz``."""
    e = np.empty(z.shape, dtype=np.float64)
    np.square(z.real, out=e)
    im = z.imag
    np.square(im, out=im)
    e += im
    return e


def ses_from_rfft(
    spec: np.ndarray,
    n: int,
    fs: float,
    band_hz: tuple[float, float] | None = None,
    *,
    alpha_max_hz: float | None = None,
    window: str = "rect",
    dtype: type = np.complex128,
    gate: bool = False,
) -> SES:
    """Squared envelope spectrum of a band from a record's precomputed rfft.

    The same FFT band method as :func:`squared_envelope_spectrum` (with decimation), for
    callers that demodulate several bands of one record and so share one forward FFT.

    Parameters
    ----------
    spec : ndarray of complex
        ``scipy.fft.rfft`` of the (mean-removed) record.
    n : int
        Length of the record.
    fs : float
        Sampling rate in Hz.
    band_hz : (float, float) or None
        Demodulation band; ``None`` is the full band.
    alpha_max_hz : float, optional
        Keep cyclic frequencies up to this value only (saves memory on long records).
    window : {"rect", "hann"}
    dtype : {numpy.complex128, numpy.complex64}
        Precision of the band signal; complex64 halves the memory of very wide bands
        (relative error ~1e-7).
    gate : bool
        With ``alpha_max_hz``: gate isolated transients out of the squared envelope before its
        spectrum (:func:`bearingdiag.dsp.transients.gate_transients`, windows of
        4/``alpha_max_hz``). The kurtosis is the ungated envelope's (the band's
        impulsiveness is the record's).

    Returns
    -------
    SES
        With ``envelope_kurtosis`` = E|z|⁴/(E|z|²)² − 2 of the band's complex envelope
        (0 for Gaussian noise; Antoni 2007's kurtogram statistic).

    References
    ----------
    R.B. Randall, J. Antoni, MSSP 25 (2011) 485-520.
    """
    fs = V.positive(fs, "fs")
    window = V.choice(window, "window", WINDOWS)
    z, fs_z, bnd = _analytic_band_from_rfft(spec, int(n), fs, band_hz, True, dtype=dtype)
    e = _squared_envelope(z)
    del z
    dc0 = float(np.mean(e))
    # Σe² by einsum: one pass, no product array beside e (and no BLAS: diagnose/_threads.py)
    k_env = float(np.einsum("i,i->", e, e) / e.size / (dc0 * dc0) - 2.0) if dc0 > 0 else 0.0
    gated = 0
    if gate and alpha_max_hz is not None:
        gated = gate_transients(e, round(GATE_WINDOW_CYCLES * fs_z / alpha_max_hz))
        if gated:
            dc0 = float(np.mean(e))
    keep = None
    if alpha_max_hz is not None:
        keep = min(e.size // 2 + 1, int(alpha_max_hz * n / fs) + 2)
    # the bins kept by the half-length complex FFT where it is faster (dsp/_fft.py), equal to
    # rounding
    alpha, amp, dc = _spectrum_of_envelope(
        e, int(n), fs_z, window, keep=keep, own=True, dc=dc0, by_half=True
    )
    return SES(
        alpha_hz=alpha,
        amplitude=amp,
        dc=dc,
        band_hz=bnd,
        resolution_hz=fs / n,
        window=window,
        fs_env=fs_z,
        envelope_kurtosis=k_env,
        gated_windows=gated,
    )


def squared_envelope_spectrum(
    x,
    fs: float,
    band_hz: tuple[float, float] | None = None,
    *,
    window: str = "rect",
    decimate: bool = True,
) -> SES:
    """Squared envelope spectrum of ``x`` demodulated in ``band_hz`` (FFT band method).

    Parameters
    ----------
    x : array_like, shape (N,)
        Real signal, any unit (the SES is in that unit squared).
    fs : float
        Sampling rate in Hz.
    band_hz : (float, float) or None
        Demodulation band (f1, f2) with 0 <= f1 < f2 <= fs/2; ``None`` is the full band.
    window : {"rect", "hann"}
        Window applied to the squared envelope. Rectangular is exact for an integer number of
        cycles; Hann is coherent-gain corrected (divided by the window sum).
    decimate : bool
        Shift the band to baseband and truncate the spectrum (much faster for narrow bands). The
        cyclic resolution stays 1/T and the bins equal the non-decimated ones to rounding; the
        non-decimated SES is zero (to rounding) above the bandwidth, where the decimated one ends.

    Returns
    -------
    SES
        ``alpha_hz``, ``amplitude`` (one-sided, absolute), ``normalised`` (amplitude / dc), ``dc``,
        ``band_hz``, ``resolution_hz``.

    Notes
    -----
    1. X = FFT(x − mean); 2. X_a = 2X on [f1, f2], 0 elsewhere; 3. x_a = IFFT(X_a);
    4. e = |x_a|², dc = mean(e), e ← e − dc; 5. SES = |FFT(e·w)|/Σw, doubled for α > 0.
    For x = (1 + m cos 2πf_m t) cos 2πf_c t the SES is 2m at f_m and m²/2 at 2f_m, with
    dc = 1 + m²/2.

    References
    ----------
    R.B. Randall, J. Antoni, "Rolling element bearing diagnostics - a tutorial", MSSP 25 (2011)
    485-520; R.B. Randall, "Vibration-based Condition Monitoring", Wiley 2011, §5.5.

    Examples
    --------
    >>> import numpy as np
    >>> fs = 10000.0; t = np.arange(10000) / fs
    >>> x = (1 + 0.5 * np.cos(2 * np.pi * 50 * t)) * np.cos(2 * np.pi * 2000 * t)
    >>> s = squared_envelope_spectrum(x, fs, (1500.0, 2500.0))
    >>> round(s.at(50.0), 6), round(s.at(100.0), 6), round(s.dc, 6)
    (1.0, 0.125, 1.125)
    """
    fs = V.positive(fs, "fs")
    x = V.signal(x, min_len=16)
    window = V.choice(window, "window", WINDOWS)
    z, fs_z, bnd = _analytic_band(x, fs, band_hz, decimate)
    e = z.real**2 + z.imag**2
    alpha, amp, dc = _spectrum_of_envelope(e, x.size, fs_z, window)
    return SES(
        alpha_hz=alpha,
        amplitude=amp,
        dc=dc,
        band_hz=bnd,
        resolution_hz=fs / x.size,
        window=window,
        fs_env=fs_z,
    )


def ses_from_envelope(
    env,
    fs_env: float,
    *,
    window: str = "rect",
    band_hz: tuple[float, float] | None = None,
) -> SES:
    """SES of an already computed squared envelope ``env`` (e.g. ``|c|**2`` from a kurtogram band).

    Parameters
    ----------
    env : array_like, shape (M,)
        Squared envelope (real, >= 0 normally), in (unit)².
    fs_env : float
        Its sampling rate in Hz; the resolution is fs_env / M.
    window : {"rect", "hann"}
        As in :func:`squared_envelope_spectrum`.
    band_hz : (float, float) or None
        The band the envelope came from, stored for the record only.

    Returns
    -------
    SES

    References
    ----------
    Randall & Antoni, MSSP 25 (2011) 485-520.
    """
    fs_env = V.positive(fs_env, "fs_env")
    env = V.signal(env, "env", min_len=4)
    window = V.choice(window, "window", WINDOWS)
    alpha, amp, dc = _spectrum_of_envelope(env, env.size, fs_env, window)
    return SES(
        alpha_hz=alpha,
        amplitude=amp,
        dc=dc,
        band_hz=None if band_hz is None else (float(band_hz[0]), float(band_hz[1])),
        resolution_hz=fs_env / env.size,
        window=window,
        fs_env=fs_env,
    )


def bandpass_envelope(x, fs: float, fc_hz: float, bw_hz: float) -> tuple[np.ndarray, float]:
    """Complex envelope of ``x`` in the band fc ± bw/2 by the FFT band method, decimated.

    An ideal (brick-wall) alternative to :func:`bearingdiag.dsp.kurtogram_envelope`.

    Parameters
    ----------
    x : array_like, shape (N,)
        Real signal.
    fs : float
        Sampling rate in Hz.
    fc_hz, bw_hz : float
        Band centre and width in Hz; the band is clipped to (0, fs/2].

    Returns
    -------
    c : ndarray of complex128
        Complex envelope; ``abs(c)**2`` is the squared envelope in (unit)².
    fs_c : float
        Sampling rate of ``c`` in Hz (the record duration is kept: len(c) / fs_c = N / fs).

    References
    ----------
    Randall & Antoni, MSSP 25 (2011) 485-520, "Hilbert" band method.
    """
    fs = V.positive(fs, "fs")
    fc = V.positive(fc_hz, "fc_hz")
    bw = V.positive(bw_hz, "bw_hz")
    if fc >= fs / 2:
        raise ParameterError(f"fc_hz = {fc:g} must lie in (0, fs/2 = {fs / 2:g}) Hz")
    x = V.signal(x, min_len=16)
    band = (max(0.0, fc - bw / 2), min(fs / 2, fc + bw / 2))
    z, fs_z, _ = _analytic_band(x, fs, band, True)
    return z, fs_z


@dataclass(frozen=True)
class EnvelopeShape:
    """The shape of a band's complex envelope against the lines its SES holds.

    Attributes
    ----------
    kurtosis : float
        K = E|c|⁴/(E|c|²)² − 2 of the complex envelope c (0 for circular Gaussian noise).
    kurtosis_sigma : float
        σ_K = 2/√m, the null spread of K over m independent complex samples.
    line_power_rel : float
        ρ: the power of the squared envelope's lines at k·f₀ (each ±1 bin, less its local
        floor) over the squared envelope's mean squared — what the SES measures.
    samples : int
        m, the band's bins (the envelope's independent samples).
    """

    kurtosis: float
    kurtosis_sigma: float
    line_power_rel: float
    samples: int


def envelope_shape(
    spec: np.ndarray, n: int, fs: float, band_hz: tuple[float, float], f0_hz: float
) -> EnvelopeShape | None:
    """K, σ_K and ρ of the complex envelope of the band ``band_hz`` of a record's rfft.

    Parameters
    ----------
    spec : ndarray
        rfft of the record (``n`` samples at ``fs`` Hz; whitened for a whitened band).
    n : int
    fs : float
        Sampling rate (Hz).
    band_hz : (float, float)
        The band (Hz).
    f0_hz : float
        The series' fundamental (Hz): ρ sums its harmonics inside the envelope's bandwidth.

    Returns
    -------
    EnvelopeShape or None
        None when the band holds no power.

    Notes
    -----
    The base-band envelope is the band's bins transformed back over the record, oversampled
    by 2 so that |c|² (bandwidth B) is not aliased (the FFT band method, Randall & Antoni
    2011). With c = s + n, n circular Gaussian noise, K = ρ + ν − (S/(S + N))², ν ≥ 0 (Antoni
    2006, *MSSP* 20:282; methods.md §5): an impact train of small duty d gives K ≥ ρ(1 − 2d)
    at every S/N, a smooth modulation K ≤ 0. Each line's floor is the median of the 76 bins
    beside it (±3–40 bins), an exponential bin's mean from its median (÷ ln 2).
    """
    lo, hi = band_hz
    df = fs / n
    i0, i1 = max(math.ceil(lo / df), 1), min(math.floor(hi / df), spec.size - 1)
    m = i1 - i0 + 1
    if m < 2:
        return None
    e = np.abs(np.fft.ifft(spec[i0 : i1 + 1], n=2 * m)) ** 2
    dc = float(e.mean())
    if not dc > 0:
        return None
    k_env = float(np.mean(e * e) / dc**2 - 2.0)
    p = (2.0 * np.abs(np.fft.rfft(e - dc)) / e.size) ** 2  # one-sided SES power, bins of df
    rho, k = 0.0, 1
    while k * f0_hz < hi - lo and round(k * f0_hz / df) + 40 < p.size:
        c = round(k * f0_hz / df)
        fl = np.concatenate((p[max(c - 40, 1) : c - 2], p[c + 3 : c + 41]))
        noise = float(np.median(fl)) / math.log(2.0)
        rho += max(float(p[c - 1 : c + 2].max()) - noise, 0.0) / 2.0
        k += 1
    return EnvelopeShape(k_env, 2.0 / math.sqrt(m), rho / dc**2, m)


__all__ = [
    "SES",
    "EnvelopeShape",
    "bandpass_envelope",
    "envelope_shape",
    "ses_from_envelope",
    "squared_envelope_spectrum",
]
