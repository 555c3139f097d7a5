"""Isolated transients gated out of squared envelopes (issue 14: faults missed under random
impacts; docs/methods.md §4 item 6).

Non-periodic transients — Poisson impacts, a rail joint or a switch under a bogie, a knock —
are few, large and not periodic. Their squared envelope is shot noise with a continuous
spectrum, which raises the squared envelope spectrum's floor under a fault's lines in every
band; a localized defect's bursts recur once per fault period. :func:`gate_transients` tells
them apart by that and sets the transients' samples to the mean of the others before the
spectrum is taken.
"""

from __future__ import annotations

import numpy as np

#: the transient gate (:func:`gate_transients`): a window is a transient when its peak exceeds
#: GATE_FACTOR × the GATE_QUANTILE of the record's window peaks — twice, in amplitude, the top
#: decile of bursts (a fault train's load-zone modulation and ±30 % random amplitudes stay
#: below it)
GATE_QUANTILE = 0.9
GATE_FACTOR = 4.0
#: gate windows per highest cyclic frequency examined: 4/α_max = 1/(f_max + f_s) with
#: α_max = 4 f_max + 4 f_s, shorter than the shortest fault period (one burst at most)
GATE_WINDOW_CYCLES = 4.0
#: fewer windows than this: no quantile to speak of, nothing gated
GATE_MIN_WINDOWS = 50


def gate_transients(
    e: np.ndarray,
    window: int,
    *,
    quantile: float = GATE_QUANTILE,
    factor: float = GATE_FACTOR,
) -> int:
    """Gate isolated transients out of squared envelopes ``e`` (1-D, or rows of 2-D), in place.

    A localized defect strikes once per fault period, so in windows of ``window`` samples,
    shorter than the shortest fault period, its bursts stand in a large share of the windows
    (≥ ~15 %: the load zone's share of the turn × fault rate × window length), and the
    ``quantile`` (0.9) of the window peaks is the level of its own stronger bursts (or, without
    a fault above the noise, of the noise's peaks). Non-periodic transients — Poisson impacts,
    a rail joint, a knock — are few and larger. A window whose peak exceeds ``factor`` × that
    level (twice it in amplitude) is no burst of a periodic train: the transient — from its
    peak back and on until the envelope stays below the level for a window (its onset and
    its ringing), at the record's own sample times — is set to the mean of the other
    samples. The transients' shot noise, which raises the squared envelope spectrum's floor
    under every line, goes; a periodic train loses the gated share of its windows.
    Gaussian noise's squared envelope (exponential) practically never reaches 4× its 90 %
    window-peak level, so stationary noise is left as it is. The gate also takes the burst
    the FFT band method makes at a record's two ends where they do not meet (the band filter
    is circular: the step from the last sample to the first rings the band at both ends), in
    most real records — a transient too, and no bearing's.

    Parameters
    ----------
    e : ndarray of float, shape (N,) or (R, N)
        Squared envelopes (each row one band's), overwritten.
    window : int
        Window length in samples.
    quantile, factor : float
        The reference quantile of the window peaks and the gate's factor over it (in |z|²).

    Returns
    -------
    int
        The number of windows gated (all rows).

    References
    ----------
    Antoni & Randall 2006, MSSP 20:308, §5 (non-periodic transients capture kurtosis-based
    band selection); Huber 1981, *Robust Statistics* (winsorising the few outliers of a
    sample); Hebda-Sobkowicz, Nowicki, Zimroz & Wyłomańska 2021, Electronics 10:1863 (with
    impulsive noise a fault is told by its periodicity, not by its impulsiveness).
    """
    rows = e.reshape(-1, e.shape[-1])
    w = int(window)
    got = _hits(rows, w, quantile, factor)
    return 0 if got is None else _gate(rows, w, *got)


def gated_rows(
    e: np.ndarray, window: int, *, quantile: float = GATE_QUANTILE, factor: float = GATE_FACTOR
) -> tuple[np.ndarray, np.ndarray]:
    """The rows of ``e`` (2-D) that :func:`gate_transients` changes, and those rows gated (a
    copy; ``e`` is not modified): the same values as ``gate_transients(e[rows], window)``, from
    one pass of window peaks (each row's test reads that row alone)."""
    w = int(window)
    got = _hits(e, w, quantile, factor)
    if got is None:
        return np.zeros(0, dtype=np.intp), e[:0].copy()
    ref, hit = got
    moved = np.flatnonzero(hit.any(axis=1))
    eg = e[moved]  # a copy
    _gate(eg, w, ref[moved], hit[moved])
    return moved, eg


def _gate(rows: np.ndarray, w: int, ref: np.ndarray, hit: np.ndarray) -> int:
    """:func:`gate_transients` on ``rows`` (2-D, in place) given their reference levels and hit
    windows (:func:`_hits`); the number of windows gated."""
    gated = 0
    for r in np.flatnonzero(hit.any(axis=1)):
        row, lvl = rows[r], float(ref[r])
        spans = [_transient_span(row, i * w + int(np.argmax(row[i * w : (i + 1) * w])), w, lvl)
                 for i in np.flatnonzero(hit[r])]  # fmt: skip
        mask = np.zeros(row.size, dtype=bool)
        for a, b in spans:
            mask[a:b] = True
        row[mask] = float(np.mean(row[~mask], dtype=np.float64))
        gated += len(spans)
    return gated


def _hits(
    rows: np.ndarray, w: int, quantile: float, factor: float
) -> tuple[np.ndarray, np.ndarray] | None:
    """Each row's reference level (the ``quantile`` of its window peaks) and which windows
    exceed ``factor`` × it; None when a row holds fewer than GATE_MIN_WINDOWS windows."""
    nw = rows.shape[1] // w if w >= 1 else 0
    if nw < GATE_MIN_WINDOWS:
        return None
    # each window's peak: w passes of a strided maximum (the same values as a reshape's max
    # over its short last axis, which numpy reduces several times slower)
    whole = rows[:, : nw * w]
    pk = whole[:, 0::w].copy()
    for k in range(1, w):
        np.maximum(pk, whole[:, k::w], out=pk)
    ref = np.quantile(pk, quantile, axis=1)
    return ref, pk > factor * ref[:, None]


def _transient_span(row: np.ndarray, peak: int, w: int, level: float) -> tuple[int, int]:
    """The samples [a, b) of the transient peaking at ``peak``: from the last sample before it
    to the first after it from which ``w`` samples on (back) stay below ``level`` — at the
    record's own sample times, not on the windows' grid (a gate edged on a fixed grid would
    put lines at its multiples of fs/w, which lie among the fault frequencies)."""
    from scipy.ndimage import maximum_filter1d

    ends = []
    for step in (1, -1):
        reach = 16 * w
        while True:
            if step > 0:
                lo, hi = peak, min(peak + reach, row.size)
                seg = row[lo:hi]
            else:
                lo, hi = max(peak - reach, 0), peak + 1
                seg = row[lo:hi][::-1]
            # nxt[j] = max(seg[j : j + w]): the envelope from sample j on (back) for one window
            nxt = maximum_filter1d(seg, size=w, origin=-(w // 2), mode="nearest")
            below = np.flatnonzero(nxt < level)
            if below.size or hi - lo < reach:
                j = int(below[0]) if below.size else seg.size
                break
            reach *= 4
        ends.append(peak + j if step > 0 else peak - j + 1)
    return ends[1], ends[0]


__all__ = [
    "GATE_FACTOR",
    "GATE_QUANTILE",
    "GATE_WINDOW_CYCLES",
    "gate_transients",
    "gated_rows",
]
