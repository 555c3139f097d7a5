"""The tacholess tracker's second comb (Notes 7 of
:func:`bearingdiag.dsp.speed_track.track_speed`): the orders whose lines the record and its
envelope actually show along the first, phase-refined curve (physics.md §4.7).

A fixed comb carries orders a record may not show. On an inner-race fault at low speed the
comb's ball-pass orders (BPFO/f_s, 2·BPFO/f_s) carry nothing at the speed, but at 3/2 of it they
land on the fault's BPFI lines (BPFI/BPFO ≈ 1.51 on the SKF 6205), so a frame's comb can prefer
3/2 × the speed. Resampled to the refined curve's shaft angle over the stretch where it is
confidently found, a line of the comb stands out coherently over tens of revolutions, far
above what a 0.5 s STFT frame shows; an order (per signal) without a line there is dropped from
the comb, and the ridge is followed again on the lines the record shows.
"""

from __future__ import annotations

import math

import numpy as np

from bearingdiag.dsp.speed_comb import DETECT_DB
from bearingdiag.dsp.speed_curve import SpeedCurve

#: a stretch read for the comb's lines must hold at least this many shaft revolutions (the
#: prominence's reference band spans ±20 bins of 1/n_rev orders around each order)
MIN_STRETCH_REV = 32.0
#: the stretch is where the curve is found (not lost) with at least this confidence (the
#: analysis's trust level for a tracked curve, ``order_domain.MIN_TRACK_CONFIDENCE``)
MIN_STRETCH_CONFIDENCE = 0.3


def _longest_stretch(curve: SpeedCurve) -> tuple[float, float] | None:
    """Start and end (s) of the longest run of the curve's steps found with confidence."""
    ok = (~curve.lost) & (curve.confidence >= MIN_STRETCH_CONFIDENCE)
    best, start, out = 0, None, None
    for i, v in enumerate(np.append(ok, False)):
        if v and start is None:
            start = i
        elif not v and start is not None:
            if i - start > best:
                best, out = i - start, (float(curve.time_s[start]), float(curve.time_s[i - 1]))
            start = None
    return out


def samples_per_rev(fsd: float, curve: SpeedCurve, ords: np.ndarray) -> int:
    """Angle-domain samples per revolution: a power of 2 holding the comb (4 × its highest
    order) and at least the signal's own rate at the curve's slowest speed, so that the
    resampling folds no noise from above the angle domain's Nyquist order into it (linear
    interpolation to a coarser grid has no anti-aliasing filter; at 600 rpm a 32-per-rev grid
    folded a 1.9 kHz record's noise ~6 times onto its lines)."""
    f_min = float(np.min(curve.rpm)) / 60.0
    return int(2 ** math.ceil(math.log2(max(4 * float(ords.max()), fsd / f_min))))


def line_prominence_db(mag: np.ndarray, o_ax: np.ndarray, order: float, n_rev: float) -> float:
    """Prominence (dB) of the line at ``order`` in an order spectrum ``mag`` (axis ``o_ax``)
    of ``n_rev`` revolutions: its largest bin within ±(2 % + 2 bins) over the median of the
    bins out to ±(10 % + 20 bins) (the refinement's own measure)."""
    m = np.abs(o_ax - order) <= 0.02 * order + 2.0 / n_rev
    ref = (np.abs(o_ax - order) <= 0.1 * order + 20.0 / n_rev) & ~m
    if not m.any() or ref.sum() < 5:
        return 0.0
    return float(20 * np.log10(mag[m].max() / (np.median(mag[ref]) + 1e-300) + 1e-300))


def orders_shown(
    signals: list[np.ndarray], fsd: float, curve: SpeedCurve, ords: np.ndarray
) -> tuple[tuple[float, ...], ...] | None:
    """Per signal, the comb orders whose line stands ≥ ``DETECT_DB`` over its neighbourhood in
    the signal's order spectrum along ``curve`` over its longest confidently found stretch;
    None when that stretch is too short, when every order shows in every signal (the comb
    stays), or when fewer than two orders show at all.

    Parameters
    ----------
    signals : list of ndarray
        The decimated record and its envelope (same rate ``fsd``, Hz).
    fsd : float
        Their sampling rate (Hz).
    curve : SpeedCurve
        The phase-refined speed curve.
    ords : ndarray
        The comb's orders.

    Returns
    -------
    tuple of tuple of float, or None
        The orders kept for each signal.

    Notes
    -----
    Computed order tracking over the stretch (Fyfe & Munck 1997) with a Hann window; the
    orders read are chosen from the record (Peeters et al., MSSP 129 (2019) 407: the harmonics
    a tacholess estimate follows should be the ones the signal carries; Leclère, André &
    Antoni, MSSP 81 (2016) 375 weight each order by its own evidence).
    """
    span = _longest_stretch(curve)
    if span is None:
        return None
    t = np.arange(signals[0].size) / fsd
    sel = (t >= span[0]) & (t <= span[1])
    if sel.sum() < 64:
        return None
    theta = curve.shaft_angle_rev(t[sel])
    n_rev = float(theta[-1] - theta[0])
    if n_rev < MIN_STRETCH_REV:
        return None
    n_r = samples_per_rev(fsd, curve, ords)
    grid = np.arange(theta[0], theta[-1], 1.0 / n_r)
    o_ax = np.fft.rfftfreq(grid.size, 1.0 / n_r)
    win = np.hanning(grid.size)
    kept = []
    for sig in signals:
        xs = np.interp(grid, theta, sig[sel])
        mag = np.abs(np.fft.rfft((xs - xs.mean()) * win))
        kept.append(
            tuple(float(o) for o in ords if line_prominence_db(mag, o_ax, o, n_rev) >= DETECT_DB)
        )
    distinct = {o for k in kept for o in k}
    if len(distinct) < 2 or all(len(k) == ords.size for k in kept):
        return None
    return tuple(kept)


#: the coherence window of :func:`unconfirmed_steps` (shaft revolutions; hop half of it)
CONFIRM_WINDOW_REV = 16.0


def unconfirmed_steps(
    signals: list[np.ndarray],
    fsd: float,
    curve: SpeedCurve,
    ords: np.ndarray,
    kept: tuple[tuple[float, ...], ...] | None = None,
) -> np.ndarray:
    """Steps of ``curve`` that no window of ``CONFIRM_WINDOW_REV`` revolutions along it
    confirms: resampled to the curve's shaft angle, no comb line (the orders ``kept`` per
    signal, else every order of ``ords`` in every signal) stands ≥ ``DETECT_DB`` over its
    neighbourhood in the window's order spectrum.

    A correct speed curve makes the comb's lines coherent in the angle domain (Fyfe & Munck
    1997): over 16 revolutions a line ≥ 12 dB over its neighbourhood; a ridge that follows
    noise (a frame's comb "found" at 3–5 dB by chance, where the record holds no line at the
    true speed) leaves the window without one (noise makes a bin 12 dB over the median with
    a probability of ~1e-5). Steps outside every window (a record under 16 revolutions) are
    not judged.

    Returns
    -------
    ndarray of bool, shape (K,)
        True where the curve's speed is not confirmed by the record (Peeters et al., MSSP 129
        (2019) 407: the order spectrum's coherence as the check of a tacholess estimate).
    """
    t = np.arange(signals[0].size) / fsd
    theta = curve.shaft_angle_rev(t)
    n_r = samples_per_rev(fsd, curve, ords)
    grid = np.arange(theta[0], theta[-1], 1.0 / n_r)
    out = np.zeros(curve.time_s.size, dtype=bool)
    nw = int(CONFIRM_WINDOW_REV * n_r)
    if grid.size < nw:
        return out
    tg = np.interp(grid, theta, t)
    sigs = [np.interp(grid, theta, s) for s in signals]
    if kept is None:
        kept = tuple(tuple(float(o) for o in ords) for _ in signals)
    win = np.hanning(nw)
    o_ax = np.fft.rfftfreq(nw, 1.0 / n_r)
    covered = np.zeros(out.size, dtype=bool)
    confirmed = np.zeros(out.size, dtype=bool)
    starts = list(range(0, grid.size - nw + 1, nw // 2))
    if starts[-1] != grid.size - nw:  # the last window ends with the record
        starts.append(grid.size - nw)
    for i in starts:
        ok = False
        for xs, os_ in zip(sigs, kept, strict=True):
            seg = xs[i : i + nw]
            mag = np.abs(np.fft.rfft((seg - seg.mean()) * win))
            if any(line_prominence_db(mag, o_ax, o, CONFIRM_WINDOW_REV) >= DETECT_DB for o in os_):
                ok = True
                break
        lo = -np.inf if i == 0 else tg[i]  # the first and last windows hold the ends
        hi = np.inf if i == starts[-1] else tg[i + nw - 1]
        inside = (curve.time_s >= lo) & (curve.time_s <= hi)
        covered |= inside
        if ok:
            confirmed |= inside
    return covered & ~confirmed


__all__ = [
    "line_prominence_db",
    "orders_shown",
    "samples_per_rev",
    "unconfirmed_steps",
]
