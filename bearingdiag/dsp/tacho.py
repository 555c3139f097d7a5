"""Tacho pulses to a shaft-speed curve: edge times with sub-sample interpolation, outlier pulses
rejected (physics.md §4.7, computed order tracking step 1).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bearingdiag.dsp import _validate as V
from bearingdiag.dsp.speed import SpeedCurve, SpeedSource
from bearingdiag.errors import ParameterError

#: An interval this much shorter than its neighbours' median is a spurious pulse (noise spike,
#: double trigger); this much longer, a missed pulse. A real shaft cannot change its speed by
#: a factor 0.6 or 1.6 within one pulse spacing, which is what these bounds would imply.
SHORT_RATIO, LONG_RATIO = 0.6, 1.6
MEDIAN_PULSES = 9


@dataclass(frozen=True)
class TachoPulses:
    """Pulse edge times found in a tacho channel.

    Attributes
    ----------
    times_s : ndarray
        Rising-edge times (s), linearly interpolated between the two samples around the
        threshold crossing; outliers removed.
    n_rejected : int
        Spurious pulses removed (interval < 0.6 × the local median interval).
    n_missing : int
        Gaps holding one or more missed pulses (interval > 1.6 × the local median).
    threshold : float
        Crossing level (mid-way between the 2nd and 98th percentiles of the channel).
    gap_after : ndarray of bool
        True where the interval after a pulse spans missed pulses.
    """

    times_s: np.ndarray
    n_rejected: int
    n_missing: int
    threshold: float
    gap_after: np.ndarray


def pulse_times(tacho, fs: float) -> TachoPulses:
    """Rising-edge times of a pulse train with sub-sample interpolation and outlier rejection.

    Parameters
    ----------
    tacho : array_like, shape (N,)
        The tacho channel (any unit; pulses up or down: a train of negative pulses is flipped).
    fs : float
        Sampling rate (Hz).

    Returns
    -------
    TachoPulses

    Notes
    -----
    The threshold sits mid-way between the 2nd and 98th percentiles, with a hysteresis of
    ±10 % of that span (a crossing counts after the signal has been below the lower level).
    The crossing time is the linear interpolation between the samples on either side, which
    removes the ±½-sample quantisation of a plain sample index (Fyfe & Munck 1997). Intervals
    shorter than 0.6× the running median (9 pulses) mark a spurious pulse, which is dropped;
    intervals longer than 1.6× mark missed pulses (kept as a gap, flagged).

    References
    ----------
    K.R. Fyfe, E.D.S. Munck, MSSP 11 (1997) 187-205; R.B. Randall, J. Antoni, MSSP 25 (2011)
    485, App. B.
    """
    fs = V.positive(fs, "fs")
    y = V.signal(tacho, "tacho", min_len=8)
    lo, hi = np.percentile(y, [2.0, 98.0])
    if not hi > lo:
        raise ParameterError("tacho channel is flat: no pulses")
    # pulses are the rare excursion: if the signal spends most time high, flip it
    if np.median(y) > 0.5 * (lo + hi):
        y = -y
        lo, hi = -hi, -lo
    thr = 0.5 * (lo + hi)
    hyst = 0.1 * (hi - lo)
    above = y > thr + hyst
    below = y < thr - hyst
    # state machine vectorised: the last "below" before each index arms the next rising edge
    idx_up = np.flatnonzero(above[1:] & ~above[:-1]) + 1
    last_below = np.maximum.accumulate(np.where(below, np.arange(y.size), -1))
    edges: list[int] = []
    armed_after = -1
    for i in idx_up:
        if last_below[i] > armed_after:
            edges.append(int(i))
            armed_after = i
    if len(edges) < 3:
        raise ParameterError(f"tacho channel holds {len(edges)} pulses; need at least 3")
    e = np.asarray(edges)
    # the crossing of the mid level lies between the last sample <= thr and the next one
    j = e.copy()
    for _ in range(8):  # walk back to the sample just at/below the threshold (steep edges: 0)
        back = (j > 0) & (y[j - 1] > thr)
        if not back.any():
            break
        j = j - back
    j = np.maximum(j, 1)
    y0, y1 = y[j - 1], y[j]
    frac = np.where(y1 != y0, (thr - y0) / (y1 - y0), 0.5)
    t = (j - 1 + np.clip(frac, 0.0, 1.0)) / fs
    t, n_rej = _reject_short(t)
    d = np.diff(t)
    med = _running_median(d)
    gap = d > LONG_RATIO * med
    return TachoPulses(t, n_rej, int(gap.sum()), float(thr), np.append(gap, False))


def _running_median(d: np.ndarray) -> np.ndarray:
    from scipy.ndimage import median_filter

    return median_filter(d, size=min(MEDIAN_PULSES, max(1, d.size)), mode="nearest")


def _reject_short(t: np.ndarray) -> tuple[np.ndarray, int]:
    """Drop pulses that split an interval (spurious triggers), repeatedly."""
    n_rej = 0
    for _ in range(5):
        d = np.diff(t)
        if d.size < 3:
            break
        med = _running_median(d)
        short = np.flatnonzero(d < SHORT_RATIO * med)
        if short.size == 0:
            break
        # of the two pulses bounding a short interval drop the one whose removal leaves the
        # interval closest to the median
        drop = set()
        for i in short:
            a = t[i + 1] - t[i - 1] if i > 0 else np.inf
            b = t[i + 2] - t[i] if i + 2 < t.size else np.inf
            drop.add(int(i) if abs(a - med[i]) <= abs(b - med[i]) else int(i + 1))
        keep = np.ones(t.size, dtype=bool)
        keep[list(drop)] = False
        n_rej += len(drop)
        t = t[keep]
    return t, n_rej


def tacho_speed_curve(tacho, fs: float, ppr: int = 1) -> SpeedCurve:
    """Shaft speed curve from a tacho channel.

    Parameters
    ----------
    tacho : array_like, shape (N,)
        The tacho channel, sampled with the vibration.
    fs : float
        Sampling rate (Hz).
    ppr : int
        Pulses per shaft revolution (≥ 1).

    Returns
    -------
    SpeedCurve
        Source ``tacho``; the speed between consecutive pulses, 60/(ppr·Δt) rpm, placed at the
        interval's middle (exact for a linear run-up); confidence 1, except 0 and ``lost`` on
        intervals that span missed pulses (their speed is interpolated from the neighbours).

    References
    ----------
    Fyfe & Munck, MSSP 11 (1997) 187; physics.md §4.7.
    """
    if isinstance(ppr, bool) or int(ppr) != ppr or int(ppr) < 1:
        raise ParameterError(f"ppr (pulses per revolution) must be an integer >= 1, got {ppr!r}")
    p = pulse_times(tacho, fs)
    t = p.times_s
    d = np.diff(t)
    mid = 0.5 * (t[1:] + t[:-1])
    rpm = 60.0 / (int(ppr) * d)
    lost = p.gap_after[:-1].copy()
    if lost.all():
        raise ParameterError("tacho channel: every pulse interval spans missed pulses")
    if lost.any():
        rpm[lost] = np.interp(mid[lost], mid[~lost], rpm[~lost])
    conf = np.where(lost, 0.0, 1.0)
    method = (
        f"tacho, {int(ppr)} pulse(s)/rev, {t.size} pulses, {p.n_rejected} spurious rejected, "
        f"{p.n_missing} gap(s) of missed pulses"
    )
    return SpeedCurve(mid, rpm, SpeedSource.TACHO, conf, lost, method)


def tacho_angle_rev(tacho_times_s: np.ndarray, ppr: int, t_s: np.ndarray) -> np.ndarray:
    """Shaft angle (rev) at ``t_s`` from pulse times: 1/ppr rev per pulse, monotone cubic
    (PCHIP) between pulses (physics.md §4.7 step 2), extrapolated linearly outside."""
    from scipy.interpolate import PchipInterpolator

    tk = np.asarray(tacho_times_s, dtype=float)
    ang = np.arange(tk.size) / float(ppr)
    return PchipInterpolator(tk, ang, extrapolate=True)(np.asarray(t_s, dtype=float))


__all__ = ["TachoPulses", "pulse_times", "tacho_angle_rev", "tacho_speed_curve"]
