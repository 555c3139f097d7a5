"""Constant shaft speed from the spectral comb of shaft harmonics (physics.md §4.7).

Harmonic-comb search near a nominal speed or in a plausible range, with parabolic refinement
(:func:`estimate_shaft_speed`), and the check of a given speed against it (:func:`check_speed`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.fft as sfft

from bearingdiag.dsp import _validate as V
from bearingdiag.dsp._windows import hann as _hann
from bearingdiag.errors import ParameterError

DETECT_DB = 12.0  # prominence of a harmonic over the local median to count it (see Notes)
CAP_DB = 30.0  # a single very strong line must not outvote the comb
FLOOR_BINS = 31  # running-median width of the local floor (bins)
SUBHARMONIC_RATIO = 0.8  # free search: f/2 or f/3 wins if it scores this share of f
ACCEPT_BINS = 0.1  # harmonic consistency (Hann parabolic bias <= 0.016 bin, so ~6x that)


@dataclass(frozen=True)
class SpeedEstimate:
    """Shaft speed estimated from the signal.

    Attributes
    ----------
    f_shaft_hz : float
        Shaft frequency (Hz).
    rpm : float
        Same in rev/min.
    confidence : float
        0-1: the share (weighted 1/h) of the harmonics 1..H found above the local floor, times
        the share of those agreeing with the estimate, times how clearly the comb beats the best
        competitor in the search range (0 when no harmonic is found).
    method : str
        ``"harmonic-comb"``.
    harmonics_used : tuple of int
        Harmonic numbers whose refined peaks entered the estimate.
    prominence_db : tuple of float
        Peak over local median (dB) of harmonics 1..H at the estimate.
    search_hz : tuple of float
        Range of shaft frequencies searched (Hz).
    resolution_hz : float
        Spectral bin spacing fs/N (Hz); the estimate is refined well below it.
    """

    f_shaft_hz: float
    rpm: float
    confidence: float
    method: str
    harmonics_used: tuple[int, ...]
    prominence_db: tuple[float, ...]
    search_hz: tuple[float, float]
    resolution_hz: float


@dataclass(frozen=True)
class SpeedCheck:
    """A given speed checked against the signal.

    Attributes
    ----------
    rpm_given : float
    rpm_signal : float
        The signal's estimate searched near ``rpm_given``.
    rel_diff : float
        (rpm_signal − rpm_given)/rpm_given.
    agrees : bool
        |rel_diff| <= tolerance, or the estimate is not confident enough to contradict.
    tolerance : float
    estimate : SpeedEstimate
    """

    rpm_given: float
    rpm_signal: float
    rel_diff: float
    agrees: bool
    tolerance: float
    estimate: SpeedEstimate


def _parabolic(y: np.ndarray, k: int) -> float:
    """Vertex offset (bins) of the parabola through y[k-1], y[k], y[k+1]."""
    if k <= 0 or k >= y.size - 1:
        return 0.0
    a, b, c = y[k - 1], y[k], y[k + 1]
    den = a - 2 * b + c
    if den >= 0:
        return 0.0
    return float(np.clip(0.5 * (a - c) / den, -0.5, 0.5))


def _search_range(n_harmonics, rpm_nominal, tolerance, rpm_range) -> tuple[int, float, float]:
    """Validated harmonic count and the shaft frequencies searched (Hz)."""
    if isinstance(n_harmonics, bool) or int(n_harmonics) != n_harmonics:
        raise ParameterError(f"n_harmonics must be an integer in [1, 20], got {n_harmonics!r}")
    nh = int(n_harmonics)
    if not 1 <= nh <= 20:
        raise ParameterError(f"n_harmonics must be an integer in [1, 20], got {n_harmonics!r}")
    if rpm_nominal is not None:
        rpm0 = V.positive(rpm_nominal, "rpm_nominal")
        tol = V.positive(tolerance, "tolerance")
        if not tol < 0.5:
            raise ParameterError(f"tolerance must lie in (0, 0.5), got {tolerance!r}")
        f_lo, f_hi = rpm0 / 60 * (1 - tol), rpm0 / 60 * (1 + tol)
    else:
        try:
            r_lo, r_hi = (float(v) for v in rpm_range)
        except (TypeError, ValueError) as exc:
            raise ParameterError(
                f"rpm_range must be (low, high) in rpm, got {rpm_range!r}"
            ) from exc
        if not (0 < r_lo < r_hi and math.isfinite(r_hi)):
            raise ParameterError(f"rpm_range must satisfy 0 < low < high, got {rpm_range!r}")
        f_lo, f_hi = r_lo / 60, r_hi / 60
    return nh, f_lo, f_hi


def _refine_harmonics(
    level: np.ndarray, prom: np.ndarray, f0: float, df: float, harm: np.ndarray, kmax: int
) -> tuple[float, tuple[int, ...], float, float, list[float]]:
    """Notes step 4 of :func:`estimate_shaft_speed`: refine each harmonic near h·f0 and grow the
    estimate from the lowest; returns (f_est, harmonics used, found share, agreeing share,
    prominence per harmonic)."""
    # refine each harmonic on the highest bin near h·f0 (parabolic interpolation of L)
    cand = []
    prom_h = []
    for h in harm:
        c = h * f0 / df
        lo = max(1, math.floor(c - 1.5))
        hi = min(kmax - 1, math.ceil(c + 1.5))
        k = lo + int(np.argmax(level[lo : hi + 1]))
        p = float(prom[k])
        prom_h.append(round(p, 2))
        if p >= DETECT_DB:
            cand.append((int(h), (k + _parabolic(level, k)) * df, min(p, CAP_DB)))
    # grow the estimate from the lowest found harmonic: a harmonic joins when its peak lies
    # within 0.1 bin (plus the current estimate's own uncertainty scaled by h) of h·f
    used: list[tuple[int, float, float]] = []
    for h, fh, p in cand:
        if used:
            cur = sum(u[1] / u[0] * u[0] * u[2] for u in used) / sum(u[0] * u[2] for u in used)
            h_ref = max(u[0] for u in used)
            if abs(fh - h * cur) > ACCEPT_BINS * df * (1 + h / h_ref):
                continue
        used.append((h, fh, p))
    if used:
        f_est = sum(fh / h * h * p for h, fh, p in used) / sum(h * p for h, _, p in used)
        used_t = tuple(u[0] for u in used)
        found = sum(1.0 / h for h in used_t) / sum(1.0 / h for h in harm)
        agree = sum(u[2] for u in used) / sum(c[2] for c in cand)
    else:
        f_est, used_t, found, agree = f0, (), 0.0, 0.0
    return f_est, used_t, found, agree, prom_h


def _margin(grid: np.ndarray, score: np.ndarray, ib: int, f0: float) -> float:
    """How clearly the comb at ``f0`` beats the best competitor in the search range (0–1)."""
    # competitor: best score outside ±3 % of the estimate (and its 1/2, 2x relatives excluded)
    rel = grid / f0
    far = np.ones(grid.size, dtype=bool)
    for r in (0.5, 1.0, 2.0):
        far &= np.abs(rel - r) > 0.03 * r
    margin = 1.0
    if np.any(far) and score[ib] > 0:
        margin = float(np.clip((score[ib] - score[far].max()) / score[ib] * 2, 0.0, 1.0))
    return margin


def _hann_spectrum(x: np.ndarray, nfft: int, kmax: int, spectrum: np.ndarray | None):
    """Bins 0..``kmax`` of ``rfft((x − x̄)·w, nfft)`` with w the periodic Hann window of
    ``x.size`` samples; from ``spectrum`` = ``rfft(x)`` when it fits (no zero padding): the
    window's DFT is [−1/4, 1/2, −1/4], so X_w[k] = X[k]/2 − (X[k−1] + X[k+1])/4, with the
    mean's bin 0 taken out first and X[−1] = conj(X[1]) (x real)."""
    n = x.size
    if spectrum is None or nfft != n or spectrum.shape != (n // 2 + 1,) or kmax + 1 > n // 2:
        hann = _hann(n, periodic=True)  # = scipy.signal.get_window("hann", n), cached
        return sfft.rfft((x - np.mean(x)) * hann, nfft)[: kmax + 1]
    s = np.array(spectrum[: kmax + 2])
    s[0] -= n * np.mean(x)  # the spectrum of x − x̄
    out = 0.5 * s[: kmax + 1]
    out[1:] -= 0.25 * (s[:kmax] + s[2 : kmax + 2])
    out[0] -= 0.25 * (np.conj(s[1]) + s[1])
    return out


def estimate_shaft_speed(
    x,
    fs: float,
    *,
    rpm_nominal: float | None = None,
    rpm_range: tuple[float, float] = (120.0, 6000.0),
    tolerance: float = 0.1,
    n_harmonics: int = 5,
    spectrum: np.ndarray | None = None,
) -> SpeedEstimate:
    """Constant shaft speed from the spectral comb of shaft harmonics.

    (About 120 lines: most are this docstring and the argument checks; the search is short.)

    Parameters
    ----------
    x : array_like, shape (N,)
        Vibration signal (any unit).
    fs : float
        Sampling rate in Hz.
    rpm_nominal : float, optional
        Nominal speed; the search is then rpm_nominal·(1 ± tolerance).
    rpm_range : (float, float)
        Plausible range searched when no nominal is given (rev/min).
    tolerance : float
        Relative half-width of the search around the nominal, 0 < tolerance < 0.5.
    n_harmonics : int
        Harmonics H used (1..H), 1 <= H <= 20; fewer if H·f exceeds fs/2.
    spectrum : ndarray, optional
        ``scipy.fft.rfft(x)`` when the caller has it (the pipeline's record spectrum; only
        read): the Hann-windowed spectrum is then its three-tap combination (the periodic
        Hann's DFT is [−1/4, 1/2, −1/4]) instead of a new FFT, equal to rounding.

    Returns
    -------
    SpeedEstimate

    Notes
    -----
    1. L(f) = 20 log10 |FFT(w·(x − x̄))| with a Hann window w; the local floor is a running
       median of L over 31 bins; prominence P(f) = L − floor.
    2. Every candidate f on a grid of step (bin spacing)/H scores the mean over h = 1..H of
       min(max P around h·f (±1 bin), 30 dB); the best candidate is the comb centre.
    3. Without a nominal speed, f/2 or f/3 replaces f when it scores >= 0.8 of it (octave
       check: a comb of every 2nd harmonic of the true speed scores well at 2f).
    4. Near each h·f the highest bin is refined by parabolic interpolation of L (a Hann peak's
       log-magnitude is nearly parabolic); harmonics with P >= 12 dB are taken from the lowest
       up while each lies within 0.1·(1 + h/h_max) bin of h times the running estimate
       (which rejects a mains or other line near a higher harmonic); the estimate is the mean
       of their f_h/h weighted by h·min(P, 30 dB).
    A Rayleigh-distributed noise bin exceeds its median by 12 dB with probability ~0.4 %, so
    about 1 % of noise-only harmonics (3 bins each) count as found.

    Limitations: a sub- or super-harmonic of the true speed can score as high as the speed
    itself when the odd harmonics are weak; give ``rpm_nominal`` (or a narrow ``rpm_range``)
    whenever it is known. Constant speed only (no order tracking).

    References
    ----------
    R.B. Randall, J. Antoni, MSSP 25 (2011) 485-520, App. B; physics.md §4.7.
    """
    fs = V.positive(fs, "fs")
    x = V.signal(x, min_len=256)
    nh, f_lo, f_hi = _search_range(n_harmonics, rpm_nominal, tolerance, rpm_range)
    n = x.size
    df = fs / n
    if f_hi >= fs / 2:
        raise ParameterError(
            f"search up to {f_hi * 60:g} rpm needs fs > {2 * f_hi:g} Hz (fs = {fs:g} Hz)"
        )
    if f_lo < 3 * df:
        raise ParameterError(
            f"record too short for {f_lo * 60:g} rpm: resolution {df:g} Hz, need "
            f"{3 * df:g} Hz or less below the shaft frequency (N >= {math.ceil(3 * fs / f_lo)})"
        )
    nh = max(1, min(nh, int((fs / 2 - 2 * df) // f_hi)))

    # zero-pad to a fast FFT length (a record of prime length would take ~10x longer); the
    # bins get slightly finer, which the search and the interpolation simply use
    nfft = sfft.next_fast_len(n, real=True)
    df = fs / nfft
    kmax = min(nfft // 2, math.ceil(nh * f_hi * 1.1 / df) + FLOOR_BINS + 2)
    spec = _hann_spectrum(x, nfft, kmax, spectrum)
    mag = np.abs(spec)
    tiny = max(float(mag.max()), 1e-300) * 1e-15
    level = 20 * np.log10(mag + tiny)
    from scipy.ndimage import median_filter

    prom = level - median_filter(level, size=FLOOR_BINS, mode="nearest")

    # local max over ±1 bin, then sample at h·f on the candidate grid
    pk = np.maximum(prom, np.maximum(np.roll(prom, 1), np.roll(prom, -1)))
    grid = np.arange(f_lo, f_hi + df / nh / 2, df / nh)
    harm = np.arange(1, nh + 1)
    idx = np.rint(np.outer(grid, harm) / df).astype(int)
    idx = np.clip(idx, 1, kmax - 1)
    sc = np.clip(pk[idx], 0.0, CAP_DB)
    score = sc.mean(axis=1)
    ib = int(np.argmax(score))
    if rpm_nominal is None:
        # octave check: with the true speed at f/2 or f/3, the comb at f only holds every 2nd
        # or 3rd harmonic; prefer the sub-multiple when it explains the comb nearly as well
        for div in (3, 2):
            j = int(np.argmin(np.abs(grid - grid[ib] / div)))
            if (
                abs(grid[j] * div / grid[ib] - 1) < 0.01
                and score[j] >= SUBHARMONIC_RATIO * score[ib]
            ):
                ib = j
                break
    f0 = float(grid[ib])

    f_est, used_t, found, agree, prom_h = _refine_harmonics(level, prom, f0, df, harm, kmax)
    margin = _margin(grid, score, ib, f0)
    conf = float(np.clip(found * agree * margin, 0.0, 1.0))
    return SpeedEstimate(
        f_shaft_hz=f_est,
        rpm=f_est * 60,
        confidence=round(conf, 3),
        method="harmonic-comb",
        harmonics_used=used_t,
        prominence_db=tuple(prom_h),
        search_hz=(float(f_lo), float(f_hi)),
        resolution_hz=df,
    )


def check_speed(
    x,
    fs: float,
    rpm_given: float,
    *,
    tolerance: float = 0.01,
    search: float = 0.1,
    min_confidence: float = 0.3,
    n_harmonics: int = 5,
) -> SpeedCheck:
    """Check a given speed against the signal's own estimate (searched ±``search`` around it).

    Parameters
    ----------
    x, fs
        Signal and sampling rate (Hz).
    rpm_given : float
        Speed to check (rpm).
    tolerance : float
        Relative disagreement accepted (1 % by default, the analysis warns above it).
    search : float
        Relative half-width of the search around ``rpm_given``.
    min_confidence : float
        Below this estimate confidence the signal cannot contradict the given speed.
    n_harmonics : int

    Returns
    -------
    SpeedCheck
    """
    rpm_given = V.positive(rpm_given, "rpm_given")
    tol = V.positive(tolerance, "tolerance")
    est = estimate_shaft_speed(
        x, fs, rpm_nominal=rpm_given, tolerance=search, n_harmonics=n_harmonics
    )
    rel = (est.rpm - rpm_given) / rpm_given
    agrees = bool(abs(rel) <= tol or est.confidence < min_confidence)
    return SpeedCheck(
        rpm_given=rpm_given,
        rpm_signal=est.rpm,
        rel_diff=float(rel),
        agrees=agrees,
        tolerance=tol,
        estimate=est,
    )


__all__ = ["SpeedCheck", "SpeedEstimate", "check_speed", "estimate_shaft_speed"]
