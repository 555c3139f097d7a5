"""Constant shaft speed from the spectral comb of shaft harmonics (physics.md §4.7).

Harmonic-comb search near a nominal speed or in a plausible range, with parabolic refinement
(:func:`estimate_shaft_speed`), and the check of a given speed against it (:func:`check_speed`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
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
ACCEPT_SIGMA = 3.0  # a harmonic joins the comb within this many σ of h × the running estimate
BIAS_RMS_BINS = 0.0113  # RMS of the Hann parabolic interpolator's bias (max 0.016 bin)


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
    uncertainty_hz : float
        Standard deviation of ``f_shaft_hz`` (Hz) from the lines used: each line's
        :func:`line_sigma_bins` (Cramér–Rao bound at its prominence, interpolator bias, and
        the record's wander where a line needed it), propagated through the weighted mean of
        the f_h/h and scaled up by the lines' own scatter (Birge ratio) when they disagree more
        than that; ``inf`` when no harmonic was found.
    """

    f_shaft_hz: float
    rpm: float
    confidence: float
    method: str
    harmonics_used: tuple[int, ...]
    prominence_db: tuple[float, ...]
    search_hz: tuple[float, float]
    resolution_hz: float
    uncertainty_hz: float = float("inf")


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


def line_sigma_bins(prom_db: float) -> float:
    """Standard deviation (bins) of a spectral line's interpolated frequency.

    Two terms in quadrature: the Cramér–Rao bound of a tone in noise (Rife & Boorstyn 1974:
    var(ω̂) = 12/(ρ N²) rad²/sample² for the per-bin peak-to-noise power ratio ρ, i.e.
    σ = √3/(π√ρ) bins), with ρ = ln 2 · 10^(P/10) read from the line's prominence P over the
    running median of the log spectrum (the median of an exponential power is ln 2 × its mean;
    read on the Hann peak, which costs the window's 1.76 dB and the interpolator's efficiency:
    Monte Carlo of a Hann tone in white noise, P = 11–38 dB, gives 0.92–1.09 × this value with
    the bias term, tests/test_dsp_speed.py); and the parabolic interpolator's bias on a Hann
    peak (±0.016 bin, RMS :data:`BIAS_RMS_BINS`).

    A real shaft line is not a pure tone: the speed wanders within the record. A slow wander
    moves every harmonic's centroid by h × the mean speed, so it widens the lines (and lowers
    P, which this σ reads) but leaves f_h/h consistent; what it adds beyond that shows as the
    harmonics' scatter about the comb, which :func:`estimate_shaft_speed` carries into its
    uncertainty (Birge ratio). A line's own width is not used: on a 2-s record (0.5 Hz bins) a
    line 1 Hz from a shaft harmonic (ADI's BPFO at 3.05×) merges with it into one wide peak.

    Parameters
    ----------
    prom_db : float
        Peak over the local median of the log-magnitude spectrum (dB).

    Returns
    -------
    float
        σ of the line's frequency in bins.
    """
    rho = math.log(2.0) * 10.0 ** (max(prom_db, 0.0) / 10.0)
    return math.sqrt(3.0 / (math.pi**2 * rho) + BIAS_RMS_BINS**2)


#: σ (bins) of a pure line at the detection threshold: sets the search window of a harmonic
SIGMA_AT_DETECT = line_sigma_bins(DETECT_DB)


def _line_in(level: np.ndarray, prom: np.ndarray, lo: int, hi: int):
    """The highest local maximum of ``level`` in bins ``lo..hi`` as (bin, prominence dB), or
    None when the window holds none (a slope of a line outside it)."""
    best = None
    for k in range(max(lo, 1), min(hi, level.size - 2) + 1):
        if level[k] >= level[k - 1] and level[k] >= level[k + 1]:
            if best is None or level[k] > level[best]:
                best = k
    if best is None:
        return None
    return best, float(prom[best])


def _refine_harmonics(
    level: np.ndarray,
    prom: np.ndarray,
    f0: float,
    df: float,
    harm: np.ndarray,
    kmax: int,
    wander: Callable[[float], float] | None = None,
) -> tuple[float, tuple[int, ...], float, float, list[float], float]:
    """Notes step 4 of :func:`estimate_shaft_speed`: refine each harmonic near h·(running
    estimate) and grow the estimate from the lowest; returns (f_est, harmonics used, found
    share, agreeing share, prominence per harmonic, σ of f_est in Hz). ``wander(f)``: the
    speed's relative wander within the record (:func:`_halves_wander`), asked for only when a
    line lies beyond its noise tolerance."""
    used: list[tuple[int, float, float, float]] = []  # (h, f_h Hz, σ_h bins, capped P dB)
    cand_w: list[float] = []  # capped prominence of every line found (agreeing or not)
    agree_w = 0.0
    prom_h: list[float] = []
    cur, s_cur = f0, 0.0  # running estimate (Hz) and its σ (bins of the fundamental)
    rel_wander: float | None = None
    for h in (int(v) for v in harm):
        # the window: ±1.5 bins around h·f0 until a harmonic is found (the grid's own error),
        # then h·cur ± (the tolerance of a pure line at DETECT_DB + half a bin: a line's peak
        # bin lies within ±0.5 bin of it)
        half = 1.5 if not used else ACCEPT_SIGMA * math.hypot(SIGMA_AT_DETECT, h * s_cur) + 0.5
        c = h * cur / df
        lo, hi = max(1, math.floor(c - half)), min(kmax - 1, math.ceil(c + half))
        line = _line_in(level, prom, lo, hi)
        prom_h.append(round(float(prom[lo + int(np.argmax(level[lo : hi + 1]))]), 2))
        if line is None or line[1] < DETECT_DB:
            continue
        k, p = line
        fh = (k + _parabolic(level, k)) * df
        sig = line_sigma_bins(p)
        cand_w.append(min(p, CAP_DB))
        # consistent with h × the running estimate within ACCEPT_SIGMA of both uncertainties
        # and of the speed's wander within the record (measured only when needed)
        dev = abs(fh - h * cur) / df
        if used and dev > ACCEPT_SIGMA * math.hypot(sig, h * s_cur):
            if rel_wander is None:
                rel_wander = wander(cur) if wander is not None else 0.0
            sig = math.hypot(sig, 0.5 * h * cur * rel_wander / df)
            if dev > ACCEPT_SIGMA * math.hypot(sig, h * s_cur):
                continue
        agree_w += min(p, CAP_DB)
        used.append((h, fh, sig, min(p, CAP_DB)))
        # the mean of f_h/h weighted by h·min(P, 30 dB) (robust: a real line's error has a
        # floor the Cramér–Rao bound does not see, so its 1/σ² would over-weight the strongest
        # line), and the σ of that weighted mean (σ of f_h/h is σ_h/h bins)
        wts = [u[0] * u[3] for u in used]
        cur = sum(w * u[1] / u[0] for w, u in zip(wts, used, strict=True)) / sum(wts)
        s_cur = math.sqrt(sum((w * u[2] / u[0]) ** 2 for w, u in zip(wts, used, strict=True)))
        s_cur /= sum(wts)
    if not used:
        return f0, (), 0.0, 0.0, prom_h, float("inf")
    used_t = tuple(u[0] for u in used)
    found = sum(1.0 / h for h in used_t) / sum(1.0 / h for h in harm)
    agree = agree_w / sum(cand_w)
    # the record's own scatter: when the harmonics disagree by more than their σ say
    # (Birge ratio > 1), the estimate's σ grows by it
    if len(used) > 1:
        chi2 = sum(((fh - h * cur) / df / sig) ** 2 for h, fh, sig, _ in used)
        s_cur *= math.sqrt(max(1.0, chi2 / (len(used) - 1)))
    return cur, used_t, found, agree, prom_h, s_cur * df


def _levels(spec: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Notes step 1 of :func:`estimate_shaft_speed`: the log-magnitude spectrum L (dB) and its
    prominence over the running median of :data:`FLOOR_BINS` bins."""
    from scipy.ndimage import median_filter

    mag = np.abs(spec)
    tiny = max(float(mag.max()), 1e-300) * 1e-15
    level = 20 * np.log10(mag + tiny)
    return level, level - median_filter(level, size=FLOOR_BINS, mode="nearest")


def _halves_wander(x: np.ndarray, fs: float, f_hz: float, nh: int) -> float:
    """The shaft speed's relative change between the record's two halves, beyond what the
    lines' noise explains (0 when no harmonic is found in both halves).

    Each half's Hann spectrum (bins twice as wide) is searched at h·``f_hz`` ± 1.5 of its bins
    for h = 1…``nh``; for every harmonic with a line of ≥ :data:`DETECT_DB` in both halves,
    d_h = (f_a − f_b)/(h·f), and its noise part (the two lines' :func:`line_sigma_bins`) is
    taken out in quadrature; the median over the harmonics is returned. A speed that drifts by
    δ over the record puts harmonic h's full-record line between h·f·(1 ± δ/2): its peak is
    h·f·δ/2 from the mean speed's h-th multiple, which the tolerance of the comb must allow.
    """
    half = x.size // 2
    nfft = sfft.next_fast_len(half, real=True)  # zero-padded as the whole record's (speed)
    dfh = fs / nfft
    kmax = min(nfft // 2, math.ceil(nh * f_hz * 1.1 / dfh) + FLOOR_BINS + 2)
    found: list[list[tuple[float, float]]] = []
    for seg in (x[:half], x[half : 2 * half]):
        level, prom = _levels(_hann_spectrum(seg, nfft, kmax, None))
        lines = []
        for h in range(1, nh + 1):
            c = h * f_hz / dfh
            ln = _line_in(
                level, prom, max(1, math.floor(c - 1.5)), min(kmax - 1, math.ceil(c + 1.5))
            )
            if ln is None or ln[1] < DETECT_DB:
                lines.append((math.nan, math.nan))
            else:
                lines.append(((ln[0] + _parabolic(level, ln[0])) * dfh, line_sigma_bins(ln[1])))
        found.append(lines)
    rel = []
    for h, ((fa, sa), (fb, sb)) in enumerate(zip(*found, strict=True), start=1):
        if math.isfinite(fa) and math.isfinite(fb):
            d = (fa - fb) / (h * f_hz)
            noise = math.hypot(sa, sb) * dfh / (h * f_hz)
            rel.append(math.sqrt(max(d * d - noise * noise, 0.0)))
    return float(np.median(rel)) if rel else 0.0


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


def _comb_grid(
    prom: np.ndarray, f_lo: float, f_hi: float, df: float, nh: int, kmax: int, *, free: bool
) -> tuple[np.ndarray, np.ndarray, int]:
    """Notes steps 2–3 of :func:`estimate_shaft_speed`: the candidate grid, its comb scores and
    the index of the comb centre (the octave check only in a ``free`` search)."""
    # local max over ±1 bin, then sample at h·f on the candidate grid
    pk = np.maximum(prom, np.maximum(np.roll(prom, 1), np.roll(prom, -1)))
    grid = np.arange(f_lo, f_hi + df / nh / 2, df / nh)
    harm = np.arange(1, nh + 1)
    idx = np.clip(np.rint(np.outer(grid, harm) / df).astype(int), 1, kmax - 1)
    score = np.clip(pk[idx], 0.0, CAP_DB).mean(axis=1)
    ib = int(np.argmax(score))
    if free:
        # octave check: with the true speed at f/2 or f/3, the comb at f only holds every 2nd
        # or 3rd harmonic; prefer the sub-multiple when it explains the comb nearly as well
        for div in (3, 2):
            j = int(np.argmin(np.abs(grid - grid[ib] / div)))
            if (
                abs(grid[j] * div / grid[ib] - 1) < 0.01
                and score[j] >= SUBHARMONIC_RATIO * score[ib]
            ):
                return grid, score, j
    return grid, score, ib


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
    4. The harmonics are grown from the lowest: harmonic h is the highest local maximum of L
       near h × the *running* estimate (±1.5 bins around h·f0 until one is found, then the
       tolerance below plus half a bin), refined by parabolic interpolation of L (a Hann
       peak's log-magnitude is nearly parabolic); it counts when P >= 12 dB and joins when
       |f_h − h·f̂| <= 3·√(σ_h² + h²σ_f̂²), with σ_h its :func:`line_sigma_bins` (Cramér–Rao
       bound at its prominence and the interpolator's bias) and σ_f̂ the running estimate's;
       when a line lies beyond that, the speed's wander within the record
       (:func:`_halves_wander`: the two halves' combs) widens σ_h by h·f̂·δ/2. A line beyond
       it is another source (a mains or varying-compliance line near a harmonic). The
       estimate is the mean of the f_h/h weighted by h·min(P, 30 dB) (not 1/σ²: real lines
       scatter 2–5 × their Cramér–Rao σ, ADI and CWRU alike, so the strongest line would
       decide alone); its σ (``uncertainty_hz``) is that mean's, scaled by the Birge ratio
       when the lines scatter beyond their σ. Centring the windows on the running estimate
       rather than on the grid's comb centre matters on short records: on a 2-s ADI record
       (0.5 Hz bins) the grid's centre sat at 40.26 Hz, pulled by a 122-Hz line (3.05×) and a
       201.8-Hz line, while the shaft's lines were at 40.03, 79.97, 160.06 and 199.98 Hz:
       h·40.26 put the 3rd and 5th windows on the other lines.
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
    level, prom = _levels(_hann_spectrum(x, nfft, kmax, spectrum))

    grid, score, ib = _comb_grid(prom, f_lo, f_hi, df, nh, kmax, free=rpm_nominal is None)
    f0 = float(grid[ib])
    harm = np.arange(1, nh + 1)

    def wander(f_hz: float) -> float:
        return _halves_wander(x, fs, f_hz, nh) if n >= 512 else 0.0

    f_est, used_t, found, agree, prom_h, unc = _refine_harmonics(
        level, prom, f0, df, harm, kmax, wander
    )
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
        uncertainty_hz=float(unc),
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
