"""Removal of discrete (deterministic) components before envelope analysis.

Cepstral pre-whitening (Sawalhi & Randall 2011; Borghesani et al. 2013), frequency-domain
discrete/random separation (Antoni & Randall 2004), and the discrete lines of a spectrum and
its shaft-synchronous ones (the synchronous average's subtraction, Braun 1975).
"""

from __future__ import annotations

import math

import numpy as np
import scipy.fft as sfft

from bearingdiag.dsp import _validate as V
from bearingdiag.errors import ParameterError


def cepstral_prewhitening(x, *, scale: str = "unit") -> np.ndarray:
    """Cepstral pre-whitening: x_cpw = IFFT(X/|X|).

    Parameters
    ----------
    x : array_like, shape (N,)
        Real signal.
    scale : {"unit", "cepstrum"}
        ``"unit"``: exactly IFFT(X/|X|) (|FFT(x_cpw)| = 1 in every bin). ``"cepstrum"``: keep the
        quefrency-0 cepstral coefficient, i.e. multiply by the geometric mean of |X| (this is
        "set the real cepstrum to zero except at quefrency 0 and keep the phase"); the spectrum
        is flat at that level, so the output stays near the input's magnitude.

    Returns
    -------
    ndarray, shape (N,)
        Whitened signal (real). Bins with |X| = 0 stay 0.

    Notes
    -----
    Removing the whole real cepstrum but its zero quefrency flattens the magnitude spectrum and
    keeps the phase, so discrete components and the resonance colouring go in one step while
    impulses (whose phase is aligned across frequency) stand out; follow with a full-band SES.

    References
    ----------
    N. Sawalhi, R.B. Randall, "Signal pre-whitening using cepstrum editing (liftering) to enhance
    fault detection in rolling element bearings", COMADEM 2011; P. Borghesani, P. Pennacchi,
    R.B. Randall, N. Sawalhi, R. Ricci, "Application of cepstrum pre-whitening for the diagnosis
    of bearing faults under variable speed conditions", MSSP 36 (2013) 370-384.

    Examples
    --------
    >>> import numpy as np
    >>> y = cepstral_prewhitening(np.random.default_rng(0).standard_normal(1000))
    >>> bool(np.allclose(np.abs(np.fft.fft(y)), 1.0))
    True
    """
    x = V.signal(x, min_len=4)
    scale = V.choice(scale, "scale", ("unit", "cepstrum"))
    n = x.size
    spec = sfft.rfft(x)
    mag = np.abs(spec)
    nz = mag > 0
    out = np.zeros_like(spec)
    out[nz] = spec[nz] / mag[nz]
    if scale == "cepstrum" and np.any(nz):
        # c0 = mean of log|X| over the full (two-sided) spectrum
        w = np.full(mag.size, 2.0)
        w[0] = 1.0
        if n % 2 == 0:
            w[-1] = 1.0
        logm = np.log(mag[nz])
        out *= np.exp(np.sum(w[nz] * logm) / np.sum(w[nz]))
    return sfft.irfft(out, n)


def line_bins(spec: np.ndarray, p_line: float, block_bins: int = 64) -> np.ndarray:
    """The discrete lines of a spectrum: bins above log2(1/``p_line``) × the local median.

    A bin of a continuous spectrum has |X|² exponentially distributed about its local mean,
    so it exceeds T × the local median with probability 2^(−T); T = log2(1/``p_line``) takes a
    share ``p_line`` of a continuous spectrum's bins for lines (Randall & Antoni 2011, §2.2;
    the discrete lines of :func:`~bearingdiag.diagnose.bands.remove_discrete_lines`).

    Parameters
    ----------
    spec : numpy.ndarray
        rfft of a record.
    p_line : float
        Per-bin false rate of the line test; 0 finds no line.
    block_bins : int
        Bins per block of the local median (interpolated between block centres).

    Returns
    -------
    numpy.ndarray of bool
        True at the line bins (their leakage neighbours not included).
    """
    m = spec.size
    nb = m // block_bins
    if not p_line > 0 or nb < 2:
        return np.zeros(m, dtype=bool)
    p2 = spec.real**2 + spec.imag**2
    med = np.median(p2[: nb * block_bins].reshape(nb, block_bins), axis=1)
    floor = np.interp(np.arange(m), (np.arange(nb) + 0.5) * block_bins, med)
    return p2 > (math.log2(1.0 / p_line) * floor)


def without_shaft_lines(
    spec: np.ndarray,
    n: int,
    fs: float,
    shaft_hz: float,
    f_hi_hz: float,
    p_line: float,
    rel_unc: float = 0.001,
    p_comb: float = 0.01,
) -> np.ndarray:
    """``spec`` with its shaft-synchronous discrete lines set to 0 up to ``f_hi_hz``.

    The subtraction of the synchronous average, done on the spectrum of the whole record:
    the lines that repeat every shaft turn — unbalance, misalignment, a bent shaft, looseness,
    a gear on the shaft — go, and with them their beats, which make shaft-order combs in any
    envelope spectrum (Braun 1975, *Acustica* 32:69; Randall & Antoni 2011, §2.2). A bin goes
    when it is a discrete line (:func:`line_bins`) within ±(1 bin + k·f_s·``rel_unc``) of a
    shaft harmonic k·f_s (``rel_unc``: the refined speed's uncertainty), with its two
    neighbours (its leakage). Only a record that *has* a shaft comb is edited: the line bins
    must be denser inside the harmonics' windows than outside them (binomial tail below
    ``p_comb``). Otherwise the lines near shaft harmonics are other lines — a bearing's are
    not integer orders — that fall there by chance, and the spectrum is returned unchanged.

    Parameters
    ----------
    spec : numpy.ndarray
        rfft of an ``n``-sample record sampled at ``fs`` (Hz).
    n, fs : int, float
    shaft_hz : float
        Shaft frequency (Hz); 0 returns ``spec``.
    f_hi_hz : float
        Lines are removed up to this frequency (Hz).
    p_line : float
        Per-bin false rate of the line test (:func:`line_bins`); 0 returns ``spec``.
    rel_unc : float
        Relative uncertainty of ``shaft_hz``.
    p_comb : float
        Level of the test that the record has a shaft comb at all.

    Returns
    -------
    numpy.ndarray
        A copy of ``spec`` with the shaft lines at 0, or ``spec`` itself when none is removed.
    """
    from scipy.special import bdtrc

    if not (shaft_hz > 0 and p_line > 0):
        return spec
    df = fs / n
    i_hi = min(spec.size, math.ceil(f_hi_hz / df) + 2)
    line = line_bins(spec[: i_hi + 64], p_line)[:i_hi]
    k = np.arange(1, int(f_hi_hz / shaft_hz) + 2)
    centre = k * shaft_hz / df
    half = 1.0 + k * shaft_hz * rel_unc / df
    near = np.zeros(i_hi, dtype=bool)
    for c, h in zip(centre, half, strict=True):
        a, b = max(math.floor(c - h), 0), min(math.ceil(c + h) + 1, i_hi)
        if a < b:
            near[a:b] = True
    n_in, n_out = int(near.sum()), int((~near).sum())
    k_in, k_out = int(np.count_nonzero(line & near)), int(np.count_nonzero(line & ~near))
    if n_in == 0 or k_in == 0 or n_out == 0:
        return spec
    rate_out = min(max(k_out / n_out, p_line), 1.0)
    if bdtrc(k_in - 1, n_in, rate_out) >= p_comb:  # P(K ≥ k_in) at the outside density
        return spec
    cut = line & near
    cut[1:] |= cut[:-1].copy()
    cut[:-1] |= cut[1:].copy()
    out = spec.copy()
    out[:i_hi][cut] = 0.0
    return out


def discrete_random_separation(
    x,
    fs: float,
    n: int = 16384,
    delay: int = 500,
    *,
    hop: int | None = None,
    return_deterministic: bool = False,
):
    """Discrete/random separation (DRS): remove the discrete-frequency part of ``x``.

    Parameters
    ----------
    x : array_like, shape (N,)
        Real signal.
    fs : float
        Sampling rate in Hz (checked only; the method works in samples).
    n : int
        Length of the spectral-estimation window and of the separation filter (openConMo and
        Smith & Randall 2015 use 16384); 64 <= n and 2·n + delay <= N.
    delay : int
        Delay Δ in samples, longer than the correlation length of the random part (the
        bearing impulse responses and noise) but short against the coherence of the discrete
        part; 1 <= delay < n.
    hop : int, optional
        Hop between estimation windows; default n // 4.
    return_deterministic : bool
        Also return the deterministic (discrete) part.

    Returns
    -------
    random : ndarray, shape (N,)
        x minus its estimated discrete part (the first and last n/2 samples carry the filter's
        edge transient).
    deterministic : ndarray, only if ``return_deterministic``

    Notes
    -----
    Antoni & Randall's frequency-domain algorithm: the Wiener filter that predicts x(t) from
    x(t − D) keeps only what stays coherent over D, i.e. the discrete components. Welch
    averages over Parzen-windowed segment pairs of n samples whose starts are D = n + Δ apart
    give H(f) = S_{x,x_D}(f)/S_xx(f) on n bins: near-unit gain with phase e^{j2πf₀D} at each
    discrete frequency f₀, ≈ 0 on the random part (the two windows do not overlap and the
    random part decorrelates within Δ). The deterministic part is x(t − D) filtered by the
    centred n-tap impulse response of H; the first 3n/2 + Δ samples, which have no such past,
    use the backward predictor (from x(t + D), conjugate filter).

    References
    ----------
    J. Antoni, R.B. Randall, "Unsupervised noise cancellation for vibration signals: part II - a
    novel frequency-domain algorithm", MSSP 18 (2004) 103-117; W.A. Smith, R.B. Randall, MSSP
    64-65 (2015) 100-131 (benchmark method 3).
    """
    V.positive(fs, "fs")
    x = V.signal(x, min_len=64)
    for name, v in (("n", n), ("delay", delay)):
        if isinstance(v, bool) or int(v) != v:
            raise ParameterError(f"{name} must be an integer, got {v!r}")
    n, delay = int(n), int(delay)
    if n < 64:
        raise ParameterError(f"n = {n} must be >= 64 samples")
    if not 1 <= delay < n:
        raise ParameterError(f"delay = {delay} must lie in [1, n − 1 = {n - 1}] samples")
    if 2 * n + delay > x.size:
        raise ParameterError(
            f"x too short for DRS with n = {n}, delay = {delay}: {x.size} samples, need "
            f"2·n + delay = {2 * n + delay}; reduce n to <= {(x.size - delay) // 2}"
        )
    hop = n // 4 if hop is None else int(hop)
    if hop < 1:
        raise ParameterError(f"hop must be >= 1, got {hop}")
    d = n + delay  # offset between the two windows: longer than a window, so the random
    # parts of the two segments are uncorrelated while discrete components stay coherent
    import scipy.signal as ssig

    w = ssig.windows.parzen(n)
    starts = np.arange(0, x.size - n - d + 1, hop)
    s_cd = np.zeros(n // 2 + 1, dtype=np.complex128)
    s_pow = np.zeros(n // 2 + 1)
    frames = np.lib.stride_tricks.sliding_window_view(x, n)
    for i in range(0, starts.size, 64):  # chunks bound the memory for long records
        st = starts[i : i + 64]
        xd = sfft.rfft(frames[st] * w, axis=-1)
        xc = sfft.rfft(frames[st + d] * w, axis=-1)
        s_cd += np.sum(xc * np.conj(xd), axis=0)
        s_pow += np.sum(xc.real**2 + xc.imag**2 + xd.real**2 + xd.imag**2, axis=0) / 2
    with np.errstate(divide="ignore", invalid="ignore"):
        h_fwd = np.where(s_pow > 0, s_cd / s_pow, 0.0)
    # forward: x(t) from x(t − d); backward: x(t) from x(t + d) (conjugate filter) for the
    # first samples, which have no past
    kf = sfft.fftshift(sfft.irfft(h_fwd, n))
    kb = sfft.fftshift(sfft.irfft(np.conj(h_fwd), n))
    cf = ssig.oaconvolve(x, kf, mode="full")
    cb = ssig.oaconvolve(x, kb, mode="full")
    t = np.arange(x.size)
    uf = t - d + n // 2
    ub = t + d + n // 2
    det = np.empty_like(x)
    fwd_ok = uf >= n - 1  # the kernel fully inside the record
    bwd_ok = ub <= x.size - 1
    use_b = ~fwd_ok & bwd_ok
    use_f = ~use_b
    det[use_f] = cf[np.clip(uf[use_f], 0, cf.size - 1)] * (uf[use_f] >= 0)
    det[use_b] = cb[ub[use_b]]
    rnd = x - det
    if return_deterministic:
        return rnd, det
    return rnd


def comb_lines_present(
    spec: np.ndarray,
    n: int,
    fs: float,
    f0_hz: float,
    multiples: tuple[int, ...],
    *,
    p_line: float = 0.01,
    rel_window: float = 0.002,
    floor_bins: int = 60,
) -> bool:
    """True when the spectrum holds a discrete line at one of ``multiples`` × ``f0_hz``.

    Each harmonic k·f₀ is searched in ±(2 bins + k·f₀·``rel_window``) (W bins: the error of a
    fundamental read from an envelope spectrum, and a line's spread by slip); the floor is
    the median |X|² of ±``floor_bins`` bins around it without the window. A bin of a
    continuous spectrum has |X|² ~ Exp with mean median/ln 2, so the largest of W exceeds
    ln(W/``p_line``) × that mean with probability ≈ ``p_line``: a bin above is a line. The
    median of the floor is itself noisy, so on white noise the rate measured is 1–2 % per
    harmonic at ``p_line`` = 0.01 (3000 records). That rate bounds a false "line"; a missed
    line is not bounded by ``p_line``. Where no harmonic can be tested (window or floor off
    the spectrum) the answer is True: nothing shows the lines absent.

    Parameters
    ----------
    spec : numpy.ndarray
        rfft of an ``n``-sample record sampled at ``fs`` (Hz).
    n, fs : int, float
    f0_hz : float
        Fundamental (Hz).
    multiples : tuple of int
        Harmonics searched.
    p_line : float
        Nominal per-harmonic false rate of the line test (measured 1–2 % at 0.01, above).
    rel_window : float
        Relative half-width of the search window beyond its 2 bins.
    floor_bins : int
        Half-width of the floor region (bins).

    Returns
    -------
    bool

    References
    ----------
    Randall & Antoni, MSSP 25 (2011) 485, §2.2 (discrete lines against a continuous spectrum).
    """
    df = fs / n
    tested = 0
    for k in multiples:
        c = k * f0_hz / df
        w = 2 + math.ceil(k * f0_hz * rel_window / df)
        i0, i1 = math.floor(c) - w, math.ceil(c) + w + 1
        if i0 < 1 or i1 >= spec.size:
            continue
        seg = spec[i0:i1]
        peak = float(np.max(seg.real**2 + seg.imag**2))
        lo, hi = max(i0 - floor_bins, 1), min(i1 + floor_bins, spec.size)
        fl = np.concatenate((spec[lo:i0], spec[i1:hi]))
        if fl.size < 16:
            continue
        tested += 1
        mean = float(np.median(fl.real**2 + fl.imag**2)) / math.log(2.0)
        if mean > 0 and peak > math.log((i1 - i0) / p_line) * mean:
            return True
    return tested == 0


__all__ = [
    "cepstral_prewhitening",
    "comb_lines_present",
    "discrete_random_separation",
    "line_bins",
    "without_shaft_lines",
]
