"""How far the shaft speed wanders within a record about the comb's mean: the instantaneous
frequency of the strongest shaft harmonic (methods.md §2, "The speed's wander within the
record"; Bonnardot, Randall & Guillet, MSSP 19 (2005) 766: the phase of a shaft harmonic is
the shaft's angle × its order).

The harmonic comb (:func:`bearingdiag.dsp.speed_comb.estimate_shaft_speed`) measures the mean
speed to the Cramér–Rao bound of a *stationary* tone; a speed that wanders by ±δ within the
record spreads the line of order o over o·f·(1 ± δ) while its centroid stays at o·f. The
shaft-synchronous lines the detection masks (shaft harmonics, a rub's or looseness' envelope
comb) are spread the same way, so the mask needs δ, which the mean's σ does not carry.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from bearingdiag.dsp.speed_curve import SpeedCurve, SpeedSource

#: the slowest wander period resolved (s): the instantaneous frequency is smoothed over a
#: quarter of it (a sine of this period is then read at ~0.9 of its amplitude)
WANDER_MIN_PERIOD_S = 0.5
#: the widest wander the band holds (relative): the band's ±2σ spans o·f·(1 ± this) plus the
#: wander's own rate (a wider band takes in other lines: on a CWRU ball-fault record the
#: 2·BSF line 8 Hz from the 5th harmonic moved its phase's mean speed by 0.7 %); a wider
#: change is a drift or a run-up, the drift search's and the tracker's (methods.md §2a)
WANDER_MAX_REL = 0.01
#: the narrowest band read (σ, Hz): its time response 1/(2π·σ) ≈ 0.08 s at the ends
WANDER_BAND_MIN_HZ = 2.0
#: a harmonic is read only when its line stands this far over the local median (dB): below
#: it the phase noise, not the shaft, sets the instantaneous frequency
WANDER_MIN_PROMINENCE_DB = 20.0
#: the two harmonics' mean speeds must agree to this (relative; a refined speed's σ)
MEAN_AGREEMENT_REL = 0.001
#: the two harmonics' deviations must correlate beyond this many σ of chance (1/√N)
WANDER_SIGMAS = 3.0


@dataclass(frozen=True, eq=False)  # holds arrays: compared by identity, as SES
class SpeedWander:
    """The speed's spread within the record about its mean.

    Attributes
    ----------
    half_range_rel : float
        δ: the speed lies within about f̄·(1 ± δ) over the record, 0 when the two
        harmonics read do not share a wander beyond chance.
    correlation : float
        The correlation of the two harmonics' deviations (1: one common wander).
    orders : tuple of int
        The shaft harmonics read.
    duration_s : float
        The record's length (s).
    curve_noise_rel : float
        The RMS noise of ``speed_rel`` (relative): half the RMS of the two harmonics'
        difference, the part of their deviations that is not common.
    time_s : ndarray
        Where the speed is read (s; the ends, within the band's response, excluded).
    speed_rel : ndarray
        The speed there over the comb's mean f̄, the two harmonics' mean (1 + deviation;
        its mean is the phase's own: the shaft's revolutions over the record).
    """

    half_range_rel: float
    correlation: float
    orders: tuple[int, ...]
    time_s: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)
    speed_rel: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)
    duration_s: float = 0.0
    curve_noise_rel: float = 0.0

    @property
    def agreed_rel(self) -> float:
        """The part of δ the two harmonics agree on beyond what they do not: δ less 3 × the
        curve's noise, at least 0. A speed wander moves every harmonic by the same relative
        amount; a line beside harmonic h at Δ (a fault's shaft-rate sidebands at BPFI + j
        orders keep one offset from every harmonic) moves its phase by (a_c/a_h)·Δ/h, a
        different amount per harmonic, and two such beats can still correlate (review24
        finding 4: a constant-speed inner race 0.4 % off the 5th order read δ 0.11–0.33 % at
        r 0.5–0.8, noise/δ 0.3–0.5; the true wanders of 0.3–0.7 % read noise/δ ≤ 0.06)."""
        return max(self.half_range_rel - 3.0 * self.curve_noise_rel, 0.0)

    def curve(self, f_mean_hz: float) -> SpeedCurve:
        """The speed curve the two harmonics' phases give (tacholess; confidence: their
        correlation, the share of their deviation that is common)."""
        t, rel = self.time_s, self.speed_rel
        # the ends the band's response leaves out: the straight line through the last
        # P_min/2 of the curve at each end (held flat, a wander of 0.7 % over 1.3 s moved
        # the ends' order lines by 0.7 % and made a 3.97-order series of the 4th harmonic)
        span = 0.5 * WANDER_MIN_PERIOD_S
        head, tail = t <= t[0] + span, t >= t[-1] - span
        if t[0] > 0.0:
            t0 = float(np.polyval(np.polyfit(t[head], rel[head], 1), 0.0))
            t, rel = np.concatenate([[0.0], t]), np.concatenate([[t0], rel])
            tail = np.concatenate([[False], tail])
        if t[-1] < self.duration_s:
            t1 = float(np.polyval(np.polyfit(t[tail], rel[tail], 1), self.duration_s))
            t, rel = np.concatenate([t, [self.duration_s]]), np.concatenate([rel, [t1]])
        rpm = 60.0 * f_mean_hz * rel
        conf = np.full(rpm.size, float(np.clip(self.correlation, 0.0, 1.0)))
        return SpeedCurve(
            t,
            rpm,
            SpeedSource.TACHOLESS,
            conf,
            np.zeros(rpm.size, dtype=bool),
            f"phase of shaft orders {self.orders[0]} and {self.orders[1]} (wander "
            f"±{100 * self.half_range_rel:.2f} %)",
        )


def _pick_orders(
    harmonics: tuple[int, ...], prominence_db: tuple[float, ...], f_hz: float, nyq: float
) -> list[tuple[int, float]]:
    """The two comb harmonics whose phases are read: the largest order × line-to-noise
    amplitude (the phase error in revolutions scales as 1/(order × that ratio))."""
    got = []
    for h in harmonics:
        if not 1 <= h <= len(prominence_db) or h * f_hz * (1 + 2 * WANDER_MAX_REL) >= nyq:
            continue
        p = float(prominence_db[h - 1])
        if p >= WANDER_MIN_PROMINENCE_DB:
            got.append((p + 20.0 * math.log10(h), h, p))
    got.sort(reverse=True)
    return [(h, p) for _, h, p in got[:2]]


def _band_sigma(fc: float, f_hz: float, res: float) -> float:
    """The Gaussian band's σ (Hz) about the harmonic at ``fc``: it holds the widest wander's
    spread and rate, (fc·δ_max + 1/P_min)/2, and is at least WANDER_BAND_MIN_HZ (its time
    response, 1/(2π·σ), then stays short against the record's ends, where the circular
    transform wraps), at most f/4 (clear of the neighbouring harmonics) and 2 bins."""
    sig = max(0.5 * (fc * WANDER_MAX_REL + 1.0 / WANDER_MIN_PERIOD_S), WANDER_BAND_MIN_HZ)
    return max(min(sig, 0.25 * f_hz), 2.0 * res)


def _low_band(spec: np.ndarray, n: int, fs: float, f_cut: float) -> tuple[np.ndarray, float]:
    """The record below ``f_cut`` at a low rate (4 × f_cut or more) from its rfft ``spec``."""
    res = fs / n
    k = min(math.ceil(f_cut / res), spec.size - 1)
    m = 8 * k
    xd = np.fft.irfft(spec[: k + 1], m) * (m / n)
    return xd, m * res


def _deviation(
    xd: np.ndarray, fsd: float, f_hz: float, order: int, t_grid: np.ndarray, d_s: float
) -> tuple[np.ndarray, np.ndarray]:
    """The relative instantaneous-frequency deviation of harmonic ``order`` at ``t_grid``
    (phase difference over ``d_s`` seconds, Notes of :func:`speed_wander`) and where it is
    defined (the band's analytic signal above a quarter of its median: where it fades a
    cycle may slip). ``xd``: the record low-passed at the rate ``fsd`` (:func:`_low_band`),
    zero-padded here, so that the band's response near an end reads that end only (a
    circular band mixed the two ends' phases: 0.3–0.5 % of error there)."""
    m = xd.size
    fc = order * f_hz
    sig = _band_sigma(fc, f_hz, fsd / m)
    z_f = np.fft.fft(xd, 2 * m)
    f_ax = np.fft.fftfreq(2 * m, 1.0 / fsd)
    z_f *= np.exp(-0.5 * ((f_ax - fc) / sig) ** 2) * (f_ax > 0)
    z = np.fft.ifft(z_f)[:m]
    t = np.arange(m) / fsd
    phi = np.unwrap(np.angle(z))
    amp = np.abs(z)
    low = (amp < 0.25 * np.median(amp)).astype(float)
    weak = (np.interp(t_grid, t, low) > 0) | (np.interp(t_grid + d_s, t, low) > 0)
    f_inst = (np.interp(t_grid + d_s, t, phi) - np.interp(t_grid, t, phi)) / (2 * math.pi * d_s)
    return _unband(f_inst / fc - 1.0, t_grid[1] - t_grid[0], sig), ~weak


def _unband(dev: np.ndarray, dt: float, sig: float) -> np.ndarray:
    """``dev`` with the band's attenuation of its modulation undone: a wander at the rate
    f_m puts sidebands at ±f_m about the line, which the Gaussian band of σ passes at
    exp(−f_m²/2σ²) (a 1.3-s wander through a 2-Hz band: 0.93; a 0.5-s one: 0.61), so the
    phase read follows the wander that much too little, and an order spectrum resampled on
    it kept the rest as sidebands at ±f_m about every strong shaft order. Rates above
    1/P_min, which the wander is not, are left as they are (the gain is at most e^(1/2σ²P²))."""
    n = dev.size
    if n < 4:
        return dev
    f = np.fft.rfftfreq(n, dt)
    gain = np.exp(0.5 * (np.minimum(f, 1.0 / WANDER_MIN_PERIOD_S) / sig) ** 2)
    mean = float(dev.mean())
    return np.fft.irfft(np.fft.rfft(dev - mean) * gain, n) + mean


def speed_wander(
    spec: np.ndarray,
    n: int,
    fs: float,
    f_shaft_hz: float,
    harmonics: tuple[int, ...],
    prominence_db: tuple[float, ...],
) -> SpeedWander | None:
    """The speed's half-range within the record from the strongest shaft harmonic.

    Parameters
    ----------
    spec : ndarray
        ``scipy.fft.rfft`` of the record (``n`` samples at ``fs``).
    n : int
        The record's length (samples).
    fs : float
        Its sampling rate (Hz).
    f_shaft_hz : float
        The comb's mean shaft frequency (Hz).
    harmonics, prominence_db : tuple
        The comb's harmonics used and the prominence (dB) of harmonics 1…H
        (:class:`~bearingdiag.dsp.speed_comb.SpeedEstimate`).

    Returns
    -------
    SpeedWander or None
        None when fewer than two harmonics stand ≥ ``WANDER_MIN_PROMINENCE_DB`` over their
        floor or the record is shorter than one slowest wander period.

    Notes
    -----
    Each of the two strongest harmonics o (by order × line-to-noise amplitude) is isolated by
    a Gaussian band about o·f̄ (σ = (o·f̄·δ_max + 1/P_min)/2, at most f̄/4: clear of the
    neighbouring harmonics), shifted to baseband and transformed back at a low rate; its
    unwrapped phase is o × the shaft angle. Its instantaneous frequency is the phase
    difference over D = P_min/4 divided by 2π·o·D, a relative deviation from f̄. A speed
    wander moves every harmonic by the same relative amount; the phase noise of each line,
    and a second line inside one band (whose beat swings the instantaneous frequency), are
    not common to the two. So the wander is read from their covariance: its RMS is
    √cov(dev₁, dev₂), at most the smaller deviation's RMS (a common relative wander moves
    both alike), and δ = 1.6 × that (between a sine's √2 and a ramp's √3 × the RMS). The two
    harmonics' mean speeds must agree to ``MEAN_AGREEMENT_REL`` (one shaft).
    It counts only when the two deviations correlate beyond chance (r > 3/√N for N = T/D
    independent differences); δ is 0 otherwise. The ends (the band's response, 1/(π·σ)
    seconds) are dropped.
    """
    if f_shaft_hz <= 0 or n < 16:
        return None
    picks = _pick_orders(tuple(harmonics), tuple(prominence_db), f_shaft_hz, fs / 2)
    T = n / fs
    d_s = WANDER_MIN_PERIOD_S / 4.0
    if len(picks) < 2 or T < 2 * WANDER_MIN_PERIOD_S:
        return None
    (h1, _), (h2, _) = picks
    f_cut = max(h1, h2) * f_shaft_hz + 4 * _band_sigma(max(h1, h2) * f_shaft_hz, f_shaft_hz, 0)
    xd, fsd = _low_band(spec, n, fs, min(f_cut, 0.45 * fs))
    # the band's response reaches half its weight within σ_t = 1/(2π·σ) of an end: the ends
    # of the curve are the straight line through its first and last P_min/2
    edge = 0.5 / (2 * math.pi * min(_band_sigma(h * f_shaft_hz, f_shaft_hz, 0) for h in (h1, h2)))
    t_grid = np.arange(edge, T - edge - d_s, d_s / 4.0)
    if t_grid.size < 8:
        return None
    d1, ok1 = _deviation(xd, fsd, f_shaft_hz, h1, t_grid, d_s)
    d2, ok2 = _deviation(xd, fsd, f_shaft_hz, h2, t_grid, d_s)
    ok = ok1 & ok2
    if ok.sum() < 8:
        return None
    # one shaft, one mean speed: two harmonics whose phases disagree on it beyond a refined
    # speed's precision read another line too (or slipped a cycle)
    if abs(float(d1[ok].mean()) - float(d2[ok].mean())) > MEAN_AGREEMENT_REL:
        return None
    t_ok = t_grid[ok] + d_s / 2
    rel = 1.0 + 0.5 * (d1[ok] + d2[ok])
    d1, d2 = d1[ok] - d1[ok].mean(), d2[ok] - d2[ok].mean()
    cov = float(np.mean(d1 * d2))
    s1, s2 = float(np.std(d1)), float(np.std(d2))
    r = cov / (s1 * s2) if s1 > 0 and s2 > 0 else 0.0
    n_ind = max((t_grid[-1] - t_grid[0]) / d_s, 1.0)
    # a common relative wander moves both by the same amount: its RMS is at most the
    # smaller deviation's (a line beside one harmonic that follows the shaft's phase
    # correlates too, at another amplitude: CWRU 258, harmonics 3 and 4 at 0.05 and 0.24 %)
    common = min(math.sqrt(cov), s1, s2) if cov > 0 else 0.0
    half = 1.6 * common if r > WANDER_SIGMAS / math.sqrt(n_ind) else 0.0
    # the curve's own noise: half the RMS of the two deviations' difference (not common)
    noise = 0.5 * float(np.std(d1 - d2))
    return SpeedWander(half, float(r), (int(h1), int(h2)), t_ok, rel, T, noise)


__all__ = ["SpeedWander", "speed_wander"]
