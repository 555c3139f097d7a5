"""Shaft speed: constant-speed comb estimate, and speed curves over time (physics.md §4.7).

Harmonic-comb search near a nominal speed or in a plausible range with parabolic refinement;
:class:`SpeedCurve` (given, profile, tacho, tacholess or constant) with a confidence and a
lost flag per step, and the tacholess multi-order ridge tracker :func:`track_speed`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum

import numpy as np
import scipy.fft as sfft

from bearingdiag.dsp import _validate as V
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


def estimate_shaft_speed(
    x,
    fs: float,
    *,
    rpm_nominal: float | None = None,
    rpm_range: tuple[float, float] = (120.0, 6000.0),
    tolerance: float = 0.1,
    n_harmonics: int = 5,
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
    hann = np.hanning(n + 1)[:-1]  # periodic Hann (= scipy.signal.get_window("hann", n))
    spec = sfft.rfft((x - np.mean(x)) * hann, nfft)[: kmax + 1]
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
    # competitor: best score outside ±3 % of the estimate (and its 1/2, 2x relatives excluded)
    rel = grid / f0
    far = np.ones(grid.size, dtype=bool)
    for r in (0.5, 1.0, 2.0):
        far &= np.abs(rel - r) > 0.03 * r
    margin = 1.0
    if np.any(far) and score[ib] > 0:
        margin = float(np.clip((score[ib] - score[far].max()) / score[ib] * 2, 0.0, 1.0))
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


class SpeedSource(StrEnum):
    """Where a speed curve came from."""

    GIVEN = "given"  # one constant speed given by the user / sidecar
    PROFILE = "profile"  # a time_s, rpm table or a linear/sine specification
    TACHO = "tacho"  # pulse times of a tacho channel
    TACHOLESS = "tacholess"  # tracked from the vibration itself
    CONSTANT = "constant"  # a constant-speed estimate from the vibration


@dataclass(frozen=True)
class SpeedCurve:
    """Shaft speed over the record.

    Attributes
    ----------
    time_s : ndarray, shape (K,)
        Increasing times (s) from the start of the record.
    rpm : ndarray, shape (K,)
        Shaft speed at ``time_s`` (rev/min); linear in between, constant beyond the ends.
    source : SpeedSource
    confidence : ndarray, shape (K,)
        0–1 per step (1 for a given speed or profile; tracker or pulse quality otherwise).
    lost : ndarray of bool, shape (K,)
        Steps where the speed could not be measured (interpolated from their neighbours).
    method : str
        How it was obtained (e.g. ``"tacho, 1 pulse/rev, 0 outlier pulses"``).
    """

    time_s: np.ndarray
    rpm: np.ndarray
    source: SpeedSource
    confidence: np.ndarray
    lost: np.ndarray
    method: str = ""

    def __post_init__(self) -> None:
        t = np.asarray(self.time_s, dtype=float)
        r = np.asarray(self.rpm, dtype=float)
        if t.ndim != 1 or t.size < 1 or r.shape != t.shape:
            raise ParameterError("a speed curve needs matching 1-D time_s and rpm arrays")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(r))):
            raise ParameterError("a speed curve must be finite (no NaN/Inf in time_s or rpm)")
        if t.size > 1 and not np.all(np.diff(t) > 0):
            raise ParameterError("speed curve times must be strictly increasing")
        if not np.all(r > 0):
            raise ParameterError(
                f"speed curve rpm must be > 0 everywhere (min {float(r.min()):g} rpm)"
            )
        object.__setattr__(self, "time_s", t)
        object.__setattr__(self, "rpm", r)
        c = np.broadcast_to(np.asarray(self.confidence, dtype=float), t.shape).copy()
        lo = np.broadcast_to(np.asarray(self.lost, dtype=bool), t.shape).copy()
        object.__setattr__(self, "confidence", c)
        object.__setattr__(self, "lost", lo)
        object.__setattr__(self, "source", SpeedSource(self.source))

    @classmethod
    def constant(
        cls,
        rpm: float,
        duration_s: float,
        source: SpeedSource | str = SpeedSource.GIVEN,
        confidence: float = 1.0,
        method: str = "",
    ) -> SpeedCurve:
        """A flat curve over [0, duration_s]."""
        rpm = V.positive(rpm, "rpm")
        d = V.positive(duration_s, "duration_s")
        return cls(np.array([0.0, d]), np.array([rpm, rpm]), source, confidence, False, method)

    def rpm_at(self, t_s) -> np.ndarray:
        """Speed (rpm) at the times ``t_s`` (linear interpolation, constant beyond the ends)."""
        return np.interp(np.asarray(t_s, dtype=float), self.time_s, self.rpm)

    def shaft_angle_rev(self, t_s) -> np.ndarray:
        """Shaft angle in revolutions since t = 0, the exact integral of the piecewise-linear
        curve (held constant before the first and after the last knot)."""
        t = np.asarray(t_s, dtype=float)
        tk, fk = self.time_s, self.rpm / 60.0
        # knot angles from t = 0: the speed before tk[0] is fk[0]
        ck = np.concatenate([[0.0], np.cumsum(0.5 * (fk[1:] + fk[:-1]) * np.diff(tk))])
        ck = ck + fk[0] * tk[0]
        k = np.clip(np.searchsorted(tk, t, side="right") - 1, 0, tk.size - 1)
        tau = t - tk[k]
        out = np.empty_like(t)
        before = t < tk[0]
        after = k >= tk.size - 1
        mid = ~(before | after)
        out[before] = fk[0] * t[before]
        out[after] = ck[-1] + fk[-1] * tau[after]
        km = k[mid]
        if km.size:
            slope = (fk[km + 1] - fk[km]) / (tk[km + 1] - tk[km])
            out[mid] = ck[km] + fk[km] * tau[mid] + 0.5 * slope * tau[mid] ** 2
        return out

    def stats(self, t_end_s: float | None = None) -> dict[str, float]:
        """min/max/mean rpm over [0, t_end_s] (mean = revolutions / time) and the mean
        confidence; used by the analysis report (``operating.speed_profile``)."""
        t_end = float(self.time_s[-1]) if t_end_s is None else float(t_end_s)
        grid = np.linspace(0.0, t_end, 2001) if t_end > 0 else np.array([0.0])
        r = self.rpm_at(grid)
        if t_end > 0:
            mean = float(self.shaft_angle_rev(np.array([t_end]))[0] * 60.0 / t_end)
        else:
            mean = float(r[0])
        inside = (self.time_s >= 0) & (self.time_s <= t_end)
        conf = self.confidence[inside] if np.any(inside) else self.confidence
        lost = self.lost[inside] if np.any(inside) else self.lost
        return {
            "min_rpm": float(r.min()),
            "max_rpm": float(r.max()),
            "mean_rpm": mean,
            "confidence": float(np.mean(conf)),
            "lost_fraction": float(np.mean(lost)),
        }

    @property
    def is_constant(self) -> bool:
        """True when every knot has the same speed."""
        return bool(np.all(self.rpm == self.rpm[0]))


def parse_rpm_spec(spec: str, duration_s: float) -> SpeedCurve:
    """A speed curve from a short text: ``"600:2400"`` (linear from 600 to 2400 rpm over the
    record) or ``"sine:MEAN:AMPLITUDE:PERIOD_S"`` (rpm, rpm, s).

    Parameters
    ----------
    spec : str
    duration_s : float
        Record length (s) the linear ramp spans.

    Returns
    -------
    SpeedCurve
        Source ``profile``; the sine is tabulated at 1 ms (or 1/200 of its period).
    """
    d = V.positive(duration_s, "duration_s")
    txt = str(spec).strip().lower()
    parts = txt.split(":")
    try:
        if parts[0] == "sine" and len(parts) == 4:
            mean, amp, period = (float(v) for v in parts[1:])
            if not (mean > 0 and 0 <= amp < mean and period > 0):
                raise ValueError
            h = min(1e-3, period / 200)
            t = np.linspace(0.0, d, max(2, math.ceil(d / h) + 1))
            r = mean + amp * np.sin(2 * math.pi * t / period)
            return SpeedCurve(t, r, SpeedSource.PROFILE, 1.0, False, f"sine {txt[5:]}")
        if len(parts) == 2:
            a, b = float(parts[0]), float(parts[1])
            if not (a > 0 and b > 0 and math.isfinite(a) and math.isfinite(b)):
                raise ValueError
            return SpeedCurve(
                np.array([0.0, d]),
                np.array([a, b]),
                SpeedSource.PROFILE,
                1.0,
                False,
                f"linear {a:g} to {b:g} rpm",
            )
    except ValueError:
        pass
    raise ParameterError(
        f"speed profile {spec!r}: expected START:END rpm (e.g. 600:2400) or "
        "sine:MEAN:AMPLITUDE:PERIOD_S with 0 <= amplitude < mean"
    )


#: tracker constants (see :func:`track_speed`)
TRACK_GRID_REL = 1e-3  # log-frequency grid step of the ridge search (0.1 %)
TRACK_LOST_DB = 3.0  # a frame whose best comb beats its median comb by less than this is lost
TRACK_FULL_DB = 12.0  # ... and by this much or more has confidence 1


def _decimate_for(x: np.ndarray, fs: float, f_top: float) -> tuple[np.ndarray, float]:
    """Low-pass and decimate so that ``f_top`` stays below 0.2 of the new rate (so that the
    angle-domain resampling's linear interpolation stays accurate)."""
    q = int(max(1, math.floor(fs / (5.0 * f_top))))
    if q == 1:
        return x, fs
    from scipy.signal import resample_poly

    return resample_poly(x, 1, q), fs / q


def _ridge(score: np.ndarray, max_step: int, penalty: float) -> np.ndarray:
    """Viterbi path through ``score`` (grid x frames) with |Δi| <= max_step per frame and a
    cost of ``penalty`` per grid step moved."""
    n_g, n_t = score.shape
    acc = score[:, 0].copy()
    back = np.zeros((n_g, n_t), dtype=np.int32)
    idx = np.arange(n_g)
    for t in range(1, n_t):
        best = np.full(n_g, -np.inf)
        arg = np.zeros(n_g, dtype=np.int32)
        for d in range(-max_step, max_step + 1):
            src = idx - d
            ok = (src >= 0) & (src < n_g)
            cand = np.full(n_g, -np.inf)
            cand[ok] = acc[src[ok]] - penalty * abs(d)
            better = cand > best
            best[better] = cand[better]
            arg[better] = src[better]
        acc = best + score[:, t]
        back[:, t] = arg
    path = np.empty(n_t, dtype=np.int64)
    path[-1] = int(np.argmax(acc))
    for t in range(n_t - 1, 0, -1):
        path[t - 1] = back[path[t], t]
    return path


def track_speed(
    x,
    fs: float,
    *,
    orders: tuple[float, ...] = (1.0, 2.0, 3.0, 4.0, 5.0),
    rpm_range: tuple[float, float] = (120.0, 6000.0),
    frame_s: float | None = None,
    max_rate_per_s: float = 1.0,
    refine: bool = True,
) -> SpeedCurve:
    """Tacholess instantaneous shaft speed from the vibration (multi-order ridge tracking).

    Parameters
    ----------
    x : array_like, shape (N,)
        Vibration signal.
    fs : float
        Sampling rate (Hz).
    orders : tuple of float
        Orders (multiples of the shaft speed) whose lines form the comb: shaft harmonics, and
        any other line locked to the shaft (a gear mesh, a ball-pass order) the caller knows.
    rpm_range : (float, float)
        Speeds searched (rpm).
    frame_s : float, optional
        STFT frame (s); default: 8 cycles of the slowest searched shaft speed, within
        0.25–0.5 s and at most 1/8 of the record.
    max_rate_per_s : float
        Largest relative speed change per second the ridge may follow (1.0 = 100 %/s).
    refine : bool
        Refine the ridge by phase demodulation of the strongest order in the angle domain.

    Returns
    -------
    SpeedCurve
        Source ``tacholess``; ``confidence`` per step from the comb's prominence over the
        frame's median comb (0 below 3 dB, 1 from 12 dB), ``lost`` where below 3 dB (speed
        interpolated from the found neighbours there).

    Notes
    -----
    1. The record is decimated so that the highest comb line stays below 0.2 of the rate; an
       STFT (Hann frames, 75 % overlap, 4× zero padding) gives the log-magnitude L(f, t) and
       its prominence P = L − running median over frequency (31 bins).
    2. Every candidate shaft frequency f on a log grid (0.1 % steps) scores the mean over the
       orders o of min(P(o·f, t), 30 dB): a multi-order comb, so that one missing or
       disturbed order does not lose the speed (Leclère, André & Antoni 2016 use the same
       multi-order idea in a probabilistic tracker).
    3. The ridge is the Viterbi path that maximises the summed score with at most
       ``max_rate_per_s`` relative change per second and a small cost per step moved
       (Urbanek, Barszcz & Antoni 2013 track an STFT ridge the same way).
    4. Refinement (Bonnardot, Randall & Guillet 2005): resample to the ridge's shaft angle,
       band-pass the strongest order in the angle domain, and read the true angle from the
       unwrapped phase of its analytic signal; the speed is the derivative of that angle over
       ±2 revolutions. Two passes. The ends (where the band-pass rings) keep the ridge values.

    Limitations: the comb must be present (shaft harmonics of unbalance/misalignment, or a
    line the caller adds to ``orders``); a comb at twice the speed scores well at 2f when the
    odd orders are absent: give a narrow ``rpm_range`` when the speed is roughly known.

    References
    ----------
    J. Urbanek, T. Barszcz, J. Antoni, Measurement 46 (2013) 1454-1463; Q. Leclère, H. André,
    J. Antoni, MSSP 81 (2016) 375-386; F. Bonnardot, R.B. Randall, F. Guillet, MSSP 19 (2005)
    766-785; physics.md §4.7.
    """
    from scipy.ndimage import median_filter
    from scipy.signal import stft

    fs = V.positive(fs, "fs")
    x = V.signal(x, min_len=256)
    try:
        r_lo, r_hi = (float(v) for v in rpm_range)
    except (TypeError, ValueError) as exc:
        raise ParameterError(f"rpm_range must be (low, high) in rpm, got {rpm_range!r}") from exc
    if not (0 < r_lo < r_hi and math.isfinite(r_hi)):
        raise ParameterError(f"rpm_range must satisfy 0 < low < high, got {rpm_range!r}")
    ords = np.array([float(o) for o in orders])
    if ords.size < 1 or not np.all(ords > 0):
        raise ParameterError(f"orders must be positive numbers, got {orders!r}")
    f_lo, f_hi = r_lo / 60.0, r_hi / 60.0
    f_top = float(ords.max()) * f_hi * 1.05
    if f_top >= fs / 2:
        raise ParameterError(
            f"order {ords.max():g} at {r_hi:g} rpm lies above fs/2 = {fs / 2:g} Hz"
        )
    dur = x.size / fs
    if frame_s is None:
        frame_s = min(0.5, max(0.25, 8.0 / (f_lo * float(ords.min()))), dur / 8)
    frame_s = V.positive(frame_s, "frame_s")
    xd, fsd = _decimate_for(x - np.mean(x), fs, f_top)
    nper = max(16, round(frame_s * fsd))
    if nper * 2 > xd.size:
        raise ParameterError(f"record too short ({dur:.3g} s) for {frame_s:.3g} s frames")
    hop = max(1, nper // 4)
    nfft = 4 * nper
    f_bins, t_fr, z = stft(
        xd,
        fsd,
        window="hann",
        nperseg=nper,
        noverlap=nper - hop,
        nfft=nfft,
        boundary=None,
        padded=False,
    )
    lvl = 20 * np.log10(np.abs(z) + 1e-12 * (np.abs(z).max() + 1e-300))
    prom = lvl - median_filter(lvl, size=(31 * 4, 1), mode="nearest")
    pk = np.maximum(prom, np.maximum(np.roll(prom, 1, axis=0), np.roll(prom, -1, axis=0)))
    df = f_bins[1] - f_bins[0]
    n_g = math.floor(math.log(f_hi / f_lo) / math.log1p(TRACK_GRID_REL)) + 1
    grid = f_lo * (1 + TRACK_GRID_REL) ** np.arange(n_g)
    score = np.zeros((n_g, t_fr.size))
    for o in ords:
        k = np.clip(np.rint(o * grid / df).astype(int), 0, f_bins.size - 1)
        score += np.clip(pk[k, :], 0.0, CAP_DB)
    score /= ords.size
    dt_fr = hop / fsd
    max_step = max(1, math.ceil(math.log1p(max_rate_per_s * dt_fr) / math.log1p(TRACK_GRID_REL)))
    path = _ridge(score, max_step, penalty=0.01)
    f_r = grid[path]
    best = score[path, np.arange(t_fr.size)]
    gain = best - np.median(score, axis=0)
    conf = np.clip((gain - TRACK_LOST_DB) / (TRACK_FULL_DB - TRACK_LOST_DB), 0.0, 1.0)
    lost = gain < TRACK_LOST_DB
    if lost.all():
        return SpeedCurve(
            t_fr,
            f_r * 60.0,
            SpeedSource.TACHOLESS,
            0.0,
            True,
            "tacholess ridge: no shaft-order comb found (lost)",
        )
    # sub-grid refinement of each frame on the comb score (parabola through 3 grid points)
    off = np.zeros(t_fr.size)
    inner = (path > 0) & (path < n_g - 1)
    cols = np.flatnonzero(inner)
    a = score[path[cols] - 1, cols]
    b = score[path[cols], cols]
    c = score[path[cols] + 1, cols]
    den = a - 2 * b + c
    ok = den < 0
    off[cols[ok]] = np.clip(0.5 * (a[ok] - c[ok]) / den[ok], -0.5, 0.5)
    f_r = f_lo * (1 + TRACK_GRID_REL) ** (path + off)
    if lost.any():
        f_r[lost] = np.interp(t_fr[lost], t_fr[~lost], f_r[~lost])
    curve = SpeedCurve(
        t_fr,
        f_r * 60.0,
        SpeedSource.TACHOLESS,
        conf,
        lost,
        f"tacholess ridge, orders {', '.join(f'{o:g}' for o in ords)}, {frame_s:.3g} s frames",
    )
    if refine:
        for _ in range(2):
            curve = _refine_phase(xd, fsd, curve, ords) or curve
    return curve


def _refine_phase(
    xd: np.ndarray, fsd: float, curve: SpeedCurve, ords: np.ndarray
) -> SpeedCurve | None:
    """Bonnardot-style refinement: phase of the strongest order in the angle domain."""
    t = np.arange(xd.size) / fsd
    theta = curve.shaft_angle_rev(t)
    n_rev = float(theta[-1] - theta[0])
    if n_rev < 8:
        return None
    o_max = float(ords.max())
    n_r = 2 ** math.ceil(math.log2(4 * o_max))  # samples/rev: the comb below n_r/4
    grid = np.arange(theta[0], theta[-1], 1.0 / n_r)
    xa = np.interp(grid, theta, xd)
    spec = np.fft.rfft(xa * np.hanning(xa.size))
    o_ax = np.fft.rfftfreq(xa.size, 1.0 / n_r)
    mag = np.abs(spec)
    best_o, best_p = None, 0.0
    for o in ords:
        m = np.abs(o_ax - o) <= 0.02 * o + 2.0 / n_rev
        ref = (np.abs(o_ax - o) <= 0.1 * o + 20.0 / n_rev) & ~m
        if not m.any() or ref.sum() < 5:
            continue
        p = 20 * np.log10(mag[m].max() / (np.median(mag[ref]) + 1e-300))
        # the phase error in revolutions scales as 1/(order × line-to-noise ratio)
        if p >= DETECT_DB and p + 20 * math.log10(o) > best_p:
            best_o, best_p = float(o), p + 20 * math.log10(o)
    if best_o is None:
        return None
    # band-pass ± w orders around the chosen order (no neighbouring comb order inside)
    others = ords[np.abs(ords - best_o) > 1e-9]
    gap = float(np.min(np.abs(others - best_o))) if others.size else best_o
    w = min(0.05 * best_o, 0.4 * gap, 0.5)
    full = np.fft.fft(xa)
    o_full = np.fft.fftfreq(xa.size, 1.0 / n_r)
    full[np.abs(o_full - best_o) > w] = 0.0
    zc = np.fft.ifft(full)
    psi = np.unwrap(np.angle(zc)) / (2 * math.pi * best_o)  # revolutions
    ang = psi + np.mean(grid - psi)
    t_a = np.interp(grid, theta, t)
    k = 2 * n_r  # ±2 revolutions
    i = np.arange(k, grid.size - k, max(1, n_r // 4))
    if i.size < 4:
        return None
    rpm = 60.0 * (ang[i + k] - ang[i - k]) / (t_a[i + k] - t_a[i - k])
    # the ends ring (circular band-pass of width w: ~1/w revolutions); keep the ridge there
    edge = 2.0 / w
    keep = (grid[i] - grid[0] > edge) & (grid[-1] - grid[i] > edge) & (rpm > 0)
    if keep.sum() < 4:
        return None
    tt, rr = t_a[i][keep], rpm[keep]
    conf = np.interp(tt, curve.time_s, curve.confidence)
    lost = np.interp(tt, curve.time_s, curve.lost.astype(float)) > 0.5
    head = curve.time_s < tt[0]
    tail = curve.time_s > tt[-1]
    return SpeedCurve(
        np.concatenate([curve.time_s[head], tt, curve.time_s[tail]]),
        np.concatenate([curve.rpm[head], rr, curve.rpm[tail]]),
        SpeedSource.TACHOLESS,
        np.concatenate([curve.confidence[head], conf, curve.confidence[tail]]),
        np.concatenate([curve.lost[head], lost, curve.lost[tail]]),
        curve.method.split("; ")[0] + f"; phase-refined on order {best_o:g}",
    )


__all__ = [
    "SpeedCheck",
    "SpeedCurve",
    "SpeedEstimate",
    "SpeedSource",
    "check_speed",
    "estimate_shaft_speed",
    "parse_rpm_spec",
    "track_speed",
]
