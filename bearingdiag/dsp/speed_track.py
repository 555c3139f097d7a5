"""Tacholess instantaneous shaft speed from the vibration: the multi-order ridge tracker
:func:`track_speed` (STFT comb, Viterbi ridge, phase refinement; physics.md §4.7)."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from bearingdiag.dsp import _validate as V
from bearingdiag.dsp.speed_comb import CAP_DB, SUBHARMONIC_RATIO
from bearingdiag.dsp.speed_curve import SpeedCurve, SpeedSource
from bearingdiag.dsp.speed_given import band_rows, disagrees, fits_band, given_order_holds
from bearingdiag.dsp.speed_refine import high_band_envelope, refine_phase
from bearingdiag.errors import ParameterError

#: tracker constants (see :func:`track_speed`)
TRACK_GRID_REL = 1e-3  # log-frequency grid step of the ridge search (0.1 %)
TRACK_LOST_DB = 3.0  # a frame whose best comb beats its median comb by less than this is lost
TRACK_FULL_DB = 12.0  # ... and by this much or more has confidence 1


@dataclass(frozen=True)
class _Given:
    """The given mean speed (rpm) and what the order choice reads (Notes 9 of
    :func:`track_speed`): the STFT prominence (the better of record and envelope per cell),
    its bin spacing (Hz) and the comb's shaft orders."""

    rpm: float
    pk: np.ndarray
    df: float
    shaft: np.ndarray

    @classmethod
    def of(cls, rpm_given: float, ords: np.ndarray, pks: list[np.ndarray], df: float) -> _Given:
        """From the given speed (rpm, validated), the comb's orders and the prominences."""
        shaft = ords[np.isclose(ords, np.rint(ords))]
        return cls(V.positive(rpm_given, "rpm_given"), np.maximum.reduce(pks), df, shaft)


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


def _track_inputs(x, fs, orders, rpm_range):
    """Validated inputs of :func:`track_speed`: (x, fs, orders, f_lo, f_hi, f_top)."""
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
    return x, fs, ords, f_lo, f_hi, f_top


def _scored(x, fs, orders, rpm_range, frame_s, envelope):
    """Notes 1, 2 and 5 of :func:`track_speed` on its validated inputs: (orders, lowest speed
    (Hz), frame (s; default 8 cycles of the slowest speed within 0.25–0.5 s and at most 1/8
    of the record), decimated record and its rate, its envelope or None, :func:`_comb_score`)."""
    x, fs, ords, f_lo, f_hi, f_top = _track_inputs(x, fs, orders, rpm_range)
    dur = x.size / fs
    if frame_s is None:
        frame_s = min(0.5, max(0.25, 8.0 / (f_lo * float(ords.min()))), dur / 8)
    frame_s = V.positive(frame_s, "frame_s")
    xd, fsd = _decimate_for(x - np.mean(x), fs, f_top)
    ed = high_band_envelope(x, fs, xd.size, f_top) if envelope else None
    comb = _comb_score(xd, fsd, frame_s, dur, ords, f_lo, f_hi, ed)
    return ords, f_lo, frame_s, xd, fsd, ed, comb


def _comb_score(
    xd: np.ndarray,
    fsd: float,
    frame_s: float,
    dur: float,
    ords: np.ndarray,
    f_lo: float,
    f_hi: float,
    ed: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, int, list[np.ndarray], float]:
    """Notes steps 1–2 (and 5) of :func:`track_speed`: STFT prominence (per cell the better of
    the record's and, given ``ed``, its envelope's) and the multi-order comb score on the log
    grid; returns (frame times, grid, score (grid × frames), slip-free score (the integer
    orders alone, same shape), hop, the prominence of each signal, bin spacing)."""
    f_bins, t_fr, pk, hop = _prominence(xd, fsd, frame_s, dur)
    pks = [pk]
    if ed is not None:
        pks.append(_prominence(ed, fsd, frame_s, dur)[2])
        pk = np.maximum(pk, pks[1])
    df = f_bins[1] - f_bins[0]
    n_g = math.floor(math.log(f_hi / f_lo) / math.log1p(TRACK_GRID_REL)) + 1
    grid = f_lo * (1 + TRACK_GRID_REL) ** np.arange(n_g)
    score = np.sum(comb_parts(pk, df, grid, ords), axis=0) / ords.size
    # the slip-free comb: the shaft orders alone (integer orders), whose lines keep their ratio
    # to the speed; a ball-pass order slips with the cage (Notes step 6)
    shaft = ords[np.isclose(ords, np.rint(ords))]
    slip_free = np.sum(comb_parts(pk, df, grid, shaft), axis=0) / max(1, shaft.size)
    return t_fr, grid, score, slip_free, hop, pks, df


def comb_parts(
    pk: np.ndarray, df: float, grid: np.ndarray, ords: np.ndarray, f_top: float | None = None
) -> list[np.ndarray]:
    """Per order o, the prominence ``pk`` (bins × frames, bin spacing ``df``) at o × every
    shaft frequency of ``grid``, capped at ``CAP_DB``, with **one spectral line counted once**
    (Notes step 2 of :func:`track_speed`); an order above ``f_top`` (Hz, the signal's usable
    band) scores 0."""
    n_bins = pk.shape[0]
    peak_id = _peak_regions(pk)
    parts, ids = [], []
    for o in ords:
        k = np.clip(np.rint(o * grid / df).astype(int), 0, n_bins - 1)
        part = np.clip(pk[k, :], 0.0, CAP_DB)
        if f_top is not None:
            part[o * grid > f_top, :] = 0.0
        parts.append(part)
        ids.append(peak_id[k, :])
    # one spectral line counts once: of two orders whose bins fall on the same peak (a strong
    # line's main lobe spans several bins) only the larger share is kept
    for i in range(len(parts)):
        for j in range(i + 1, len(parts)):
            same = ids[i] == ids[j]
            if same.any():
                lower_i = same & (parts[i] < parts[j])
                lower_j = same & ~lower_i
                parts[i] = np.where(lower_i, 0.0, parts[i])
                parts[j] = np.where(lower_j, 0.0, parts[j])
    return parts


#: ratios of the speed whose comb can mimic the true one's (sub- and super-multiples, and the
#: 3/2 of BPFI/BPFO ≈ 1.5 for common geometries)
RELATIVES = (1 / 3, 1 / 2, 2 / 3, 3 / 2, 2.0, 3.0)


def _relative_ratios(score: np.ndarray, path: np.ndarray, best: np.ndarray) -> dict[float, float]:
    """How well the best comb within ±1 % of r × the ridge scores, summed over the frames,
    against the ridge's own sum, for each r of :data:`RELATIVES` (frames where r × the ridge
    leaves the grid count for neither; an r for which too few frames remain is left out)."""
    n_g, n_t = score.shape
    w = round(0.01 / TRACK_GRID_REL)
    cols = np.arange(n_t)
    # the best score within ±w grid steps of every grid point (a running maximum)
    from scipy.ndimage import maximum_filter1d

    near = maximum_filter1d(score, size=2 * w + 1, axis=0, mode="nearest")
    out: dict[float, float] = {}
    for r in RELATIVES:
        j = path + round(math.log(r) / math.log1p(TRACK_GRID_REL))
        inside = (j >= 0) & (j < n_g)
        den = float(np.sum(best[inside]))
        if inside.sum() < max(2, n_t // 2) or den <= 0:
            continue
        out[r] = float(np.sum(near[j[inside], cols[inside]])) / den
    return out


def _relative_ambiguity(
    ratios: dict[float, float], skip: tuple[float, ...] = ()
) -> tuple[float, float]:
    """The largest of :func:`_relative_ratios` over the r not in ``skip``, and its r ((0, 1)
    when none)."""
    out, r_out = 0.0, 1.0
    for r, ratio in ratios.items():
        if r not in skip and ratio > out:
            out, r_out = ratio, r
    return out, r_out


#: ratio a frame's ridge is checked against on the slip-free (shaft-order) comb: at 3/2 of the
#: speed the comb's ball-pass orders land on BPFI/f_s ≈ 1.51 · BPFO/f_s and 2·BPFI/f_s (SKF
#: 6205: an inner fault's lines), so a ridge at 3/2 · f can win; its 2/3 is checked. The
#: reverse (a ridge at 2/3 · f) has no such mechanism (its ball-pass orders land on no
#: bearing line) and is not checked. An integer comb cannot tell f from f/2 or 2f (its lines
#: are each other's harmonics), but it tells f from 3/2 · f: of orders 1-3 one line is shared
SLIP_FREE_RATIOS = (2 / 3,)
#: the slip-free comb at the candidate must beat the ridge's by the tracker's "found" margin
SLIP_FREE_MARGIN_DB = TRACK_LOST_DB


def _resolve_three_halves(
    slip_free: np.ndarray, path: np.ndarray, allowed: np.ndarray | None = None
) -> tuple[np.ndarray, int]:
    """Per frame, move the ridge to r × itself (r in :data:`SLIP_FREE_RATIOS`, the best grid
    point within ±1 %) where the slip-free comb there beats the ridge's own by at least
    :data:`SLIP_FREE_MARGIN_DB` (the tracker's "found" margin); returns (path, frames moved).
    ``allowed``: the grid rows a move may land on (the given speed's band), else any.

    The multi-order comb mixes slip-free shaft orders with ball-pass orders, which slip and
    which at 3/2 of the speed land on another fault's lines (BPFI/BPFO ≈ 1.5): a frame's
    comb can prefer 3/2 × the speed. The shaft orders alone decide (the harmonic-ambiguity
    check of tacholess IFE: Peeters et al., MSSP 129 (2019) 407; Schmidt, Heyns & de
    Villiers, MSSP 100 (2018) 630: the ridge's candidates judged on more evidence).
    """
    n_g, n_t = slip_free.shape
    w = round(0.01 / TRACK_GRID_REL)
    cols = np.arange(n_t)
    own = slip_free[path, cols]
    out, gain = path.copy(), np.full(n_t, SLIP_FREE_MARGIN_DB)
    for r in SLIP_FREE_RATIOS:
        c = path + round(math.log(r) / math.log1p(TRACK_GRID_REL))
        for t in np.flatnonzero((c - w >= 0) & (c + w < n_g)):
            seg = slip_free[c[t] - w : c[t] + w + 1, t]
            k = int(np.argmax(seg))
            if allowed is not None and not allowed[c[t] - w + k]:
                continue
            if seg[k] - own[t] >= gain[t]:
                out[t], gain[t] = c[t] - w + k, seg[k] - own[t]
    return out, int(np.sum(out != path))


def _peak_regions(p: np.ndarray) -> np.ndarray:
    """Label of the spectral peak each bin belongs to, per frame (axis 0 is frequency): the
    bins between two consecutive local minima of ``p`` form one peak (a line's main lobe and
    flanks share a label; noise bins change label every few bins)."""
    dip = np.zeros(p.shape, dtype=np.int32)
    dip[1:-1] = (p[1:-1] < p[:-2]) & (p[1:-1] <= p[2:])
    return np.cumsum(dip, axis=0, dtype=np.int32)


def _prominence(
    xd: np.ndarray, fsd: float, frame_s: float, dur: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """STFT level over its running median (31 bins), max over ±1 bin: (f, t, P, hop)."""
    from scipy.ndimage import median_filter
    from scipy.signal import stft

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
    return f_bins, t_fr, pk, hop


def track_speed(
    x,
    fs: float,
    *,
    orders: tuple[float, ...] = (1.0, 2.0, 3.0, 4.0, 5.0),
    rpm_range: tuple[float, float] = (120.0, 6000.0),
    frame_s: float | None = None,
    max_rate_per_s: float = 1.0,
    refine: bool = True,
    envelope: bool = True,
    rpm_given: float | None = None,
) -> SpeedCurve:
    """Tacholess instantaneous shaft speed from the vibration (multi-order ridge tracking).

    The function is long for its documentation (this docstring is ~75 of its lines); the steps
    of the Notes are the helpers above it.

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
    envelope : bool
        Also score the comb on the squared envelope of the band above the comb (from
        max(10 × its highest line, fs/8) to 0.45·fs), where the bearing's impacts carry the
        shaft and ball-pass orders far above the broadband noise (see Notes 5).
    rpm_given : float, optional
        The mean speed the user gives (rpm): which order is the shaft when the comb cannot
        tell (Notes 9).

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
       band-pass the strongest shaft harmonic (an integer order of ``orders``) of the record
       or of its envelope in the angle domain (a Gaussian band of σ = 3 % of the order, at most
       0.2 × the gap to the nearest other comb order and 0.25 orders; the record
       zero-padded), and read the true angle from the unwrapped phase of its analytic
       signal; the speed is the derivative of that angle over ±2 revolutions. Two passes. The
       ends (2σ_θ = 1/(π·σ) revolutions, where the band's response is cut) keep the ridge
       values. A ball-pass order is never read: its phase is the cage's angle × Z, which slips
       against the shaft's in a real bearing. An inner-race fault's envelope carries the
       shaft orders itself (the load zone modulates its impacts at the shaft rate).
    5. With ``envelope``, the same comb is scored on the squared envelope of the band above it
       (resampled to the decimated record's rate, same frames): each time-frequency cell keeps
       the better of the two prominences before the comb sums its orders (the shaft lines may
       come from the record, the ball-pass ones from the envelope). In white noise over the
       full band the raw shaft lines drown at 0 dB, while the impacts' envelope carries the
       shaft and ball-pass orders (tacholess envelope order analysis: Zhao, Lin, Xu & Lei,
       Sensors 13 (2013) 10856). The refinement reads the envelope's shaft harmonic when it
       stands out more than the record's.
    6. Harmonic-ambiguity check per frame (after 3): where the comb of the integer (shaft)
       orders alone, whose lines keep their ratio to the speed, scores ≥ 3 dB more at 2/3 of
       the ridge than at the ridge, the frame moves there (the ball-pass orders of a ridge at
       3/2 of the speed land on BPFI lines; Peeters et al. 2019, Schmidt et al. 2018).
    7. Second comb (:mod:`bearingdiag.dsp.speed_select`): each comb order of the record and of
       the envelope is kept only if its line stands ≥ 12 dB along the refined curve over its
       longest confidently found stretch; the ridge (steps 3 and 6) is followed again on the
       kept orders, its confidence and lost flags still read on the full comb, and refined.
    8. Coherent confirmation: a step that no 16-revolution window along the final curve
       confirms (no comb line ≥ 12 dB in the window's order spectrum) is flagged lost.
    9. With ``rpm_given`` (:mod:`bearingdiag.dsp.speed_given`): a ridge (steps 3, 7) whose
       mean lies beyond ±20 % of it, and whose own range would fit in that band, is followed
       again within the band (the given order; a run-up's wider ridge is left as it is); and
       for a ridge inside the band, a harmonic relative (½, ⅓, 2, … × it) no longer makes the
       speed ambiguous when the lines only the relative's comb holds (half orders for ½) are
       weaker on average than the ridge's own shaft harmonics: a sub-multiple comb holds
       every line of the comb at the speed, so only those lines could overturn the given
       order.

    References
    ----------
    J. Urbanek, T. Barszcz, J. Antoni, Measurement 46 (2013) 1454-1463; Q. Leclère, H. André,
    J. Antoni, MSSP 81 (2016) 375-386; F. Bonnardot, R.B. Randall, F. Guillet, MSSP 19 (2005)
    766-785; M. Zhao, J. Lin, X. Xu, Y. Lei, Sensors 13 (2013) 10856-10875; C. Peeters,
    Q. Leclère, J. Antoni et al., MSSP 129 (2019) 407-436 (review of tacholess IFE);
    S. Schmidt, P.S. Heyns, J.P. de Villiers, MSSP 100 (2018) 630-646; physics.md §4.7.
    """
    ords, f_lo, frame_s, xd, fsd, ed, comb = _scored(x, fs, orders, rpm_range, frame_s, envelope)
    t_fr, grid, score, slip_free, hop, pks, df = comb
    given = None if rpm_given is None else _Given.of(rpm_given, ords, pks, df)
    curve = _ridge_curve(t_fr, grid, score, slip_free, hop / fsd, max_rate_per_s, f_lo, given=given)
    note = f"tacholess ridge, orders {', '.join(f'{o:g}' for o in ords)}, {frame_s:.3g} s frames"
    curve = replace(curve, method=note + curve.method)
    if curve.lost.all() or not refine:
        return curve
    signals = [xd] if ed is None else [xd, ed]
    ridge = (t_fr, grid, score, hop / fsd, max_rate_per_s, f_lo, given)
    return _refine_and_confirm(signals, fsd, curve, ords, (pks, df), ridge, note)


def _refine_and_confirm(signals, fsd, curve, ords, peaks, ridge, note) -> SpeedCurve:
    """Notes 4, 7 and 8 of :func:`track_speed`: the ridge's ``curve`` refined by phase (two
    passes), followed again on the comb of the lines the record shows along it (``peaks``:
    the frames' peak prominences and their bin width; ``ridge``: the first ridge's frame
    times, speed grid, score, step, rate limit, lowest speed and given speed) and refined
    again, then confirmed by coherent windows; ``note`` begins the curve's method."""
    t_fr, grid, score, dt, max_rate_per_s, f_lo, given = ridge
    for _ in range(2):
        curve = refine_phase(signals, fsd, curve, ords) or curve
    # Notes 7: the comb of the lines the record shows along the refined curve
    from bearingdiag.dsp.speed_select import orders_shown

    kept = orders_shown(signals, fsd, curve, ords)
    if kept is not None:
        score2, slip2 = selected_score(*peaks, grid, kept)
        second = _ridge_curve(
            t_fr, grid, score2, slip2, dt, max_rate_per_s, f_lo, judge=score, given=given
        )
        if not second.lost.all():
            shown = "; ".join(
                f"{'envelope' if i else 'record'} {', '.join(f'{o:g}' for o in os_)}"
                for i, os_ in enumerate(kept) if os_
            )  # fmt: skip
            curve = replace(
                second, method=note + f"; comb of the lines shown ({shown})" + second.method
            )
            for _ in range(2):
                curve = refine_phase(signals, fsd, curve, ords) or curve
        else:
            kept = None
    return _confirm(signals, fsd, curve, ords, kept)


def _confirm(signals, fsd, curve, ords, kept) -> SpeedCurve:
    """Notes 8 of :func:`track_speed`: steps no coherent window along the curve confirms are
    flagged lost (confidence 0), their speed kept."""
    from bearingdiag.dsp.speed_select import unconfirmed_steps

    bad = unconfirmed_steps(signals, fsd, curve, ords, kept) & ~curve.lost
    if not bad.any():
        return curve
    return replace(
        curve,
        lost=curve.lost | bad,
        confidence=np.where(bad, 0.0, curve.confidence),
        method=curve.method + f"; {int(bad.sum())} step(s) unconfirmed by the angle-domain "
        "lines (lost)",
    )


def _ridge_curve(
    t_fr: np.ndarray,
    grid: np.ndarray,
    score: np.ndarray,
    slip_free: np.ndarray,
    dt_fr: float,
    max_rate_per_s: float,
    f_lo: float,
    judge: np.ndarray | None = None,
    given: _Given | None = None,
) -> SpeedCurve:
    """Notes 3 and 6 of :func:`track_speed`: the Viterbi ridge through ``score``, the
    harmonic-ambiguity check on ``slip_free``, lost flags (the path's own comb not found),
    confidence (from ``judge``, the full comb's score, when given: the second comb measures
    the path, the confidence keeps its meaning), sub-grid offsets; the curve's method holds
    only the ridge's notes ("; ambiguous …", "; … moved …"). ``given``: Notes 9 of
    :func:`track_speed`."""
    n_g = grid.size
    max_step = max(1, math.ceil(math.log1p(max_rate_per_s * dt_fr) / math.log1p(TRACK_GRID_REL)))
    path = _ridge(score, max_step, penalty=0.01)
    rows, given_note = None, ""
    if given is not None:
        rows = band_rows(grid, given.rpm)
        if disagrees(grid[path], given.rpm) and rows.any() and fits_band(grid[path]):
            m_free = float(np.mean(grid[path])) * 60.0
            path = _ridge(np.where(rows[:, None], score, -1e9), max_step, penalty=0.01)
            given_note = f"; ridge at {m_free:.0f} rpm followed again within ±20 % of the given"
    path, n_moved = _resolve_three_halves(slip_free, path, rows)
    f_r = grid[path]
    ref = score if judge is None else judge
    cols_all = np.arange(t_fr.size)
    best = ref[path, cols_all]
    gain = best - np.median(ref, axis=0)
    conf = np.clip((gain - TRACK_LOST_DB) / (TRACK_FULL_DB - TRACK_LOST_DB), 0.0, 1.0)
    # lost where the path's own comb is not found (its speed is then interpolated)
    lost = score[path, cols_all] - np.median(score, axis=0) < TRACK_LOST_DB
    skip: tuple[float, ...] = ()
    # the given mean names the shaft's order only for a ridge that stays in its band (where no
    # relative of the speed can be mistaken for it); a run-up's ridge passes through them
    if given is not None and rows is not None and bool(rows[path].all()):
        f_path = grid[path]
        skip = tuple(
            r for r in RELATIVES if given_order_holds(given.pk, given.df, f_path, given.shaft, r)
        )
    ratios = _relative_ratios(ref, path, best)
    amb, r_amb = _relative_ambiguity(ratios, skip)
    amb_note = given_note
    kept_over = [r for r in skip if ratios.get(r, 0.0) > SUBHARMONIC_RATIO]
    if kept_over:
        amb_note += (
            "; the given rpm's order kept over "
            + ", ".join(f"{r:.3g}" for r in kept_over)
            + " x the ridge (no stronger lines of their own)"
        )
    if amb > SUBHARMONIC_RATIO:
        # the ridge scaled by a small ratio explains the comb nearly as well (e.g. 3/2: the
        # ball-pass order then lands on BPFI/f_s = 1.51 BPFO/f_s): the speed is ambiguous
        # amb may exceed 1 (each frame's best within ±1 % of the scaled ridge): no confidence
        conf = np.clip(conf * (1.0 - amb) / (1.0 - SUBHARMONIC_RATIO), 0.0, 1.0)
        amb_note += f"; ambiguous: {r_amb:.3g} x the ridge scores {amb:.2f} of it"
    if n_moved:
        amb_note += f"; {n_moved} frame(s) moved to 2/3 of the ridge on the shaft orders' evidence"
    if lost.all():
        return SpeedCurve(
            t_fr, f_r * 60.0, SpeedSource.TACHOLESS, 0.0, True,
            ": no shaft-order comb found (lost)",
        )  # fmt: skip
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
    return SpeedCurve(t_fr, f_r * 60.0, SpeedSource.TACHOLESS, conf, lost, amb_note)


def selected_score(
    pks: list[np.ndarray], df: float, grid: np.ndarray, kept: tuple[tuple[float, ...], ...]
) -> tuple[np.ndarray, np.ndarray]:
    """The comb score (grid × frames) of the orders ``kept`` per signal (their STFT
    prominences ``pks``, bin spacing ``df``): per order the better of the signals that show
    it, the mean over the distinct orders; and the same for its integer (slip-free) orders."""
    per_order: dict[float, np.ndarray] = {}
    for pk, os_ in zip(pks, kept, strict=True):
        if not os_:
            continue
        for o, part in zip(os_, comb_parts(pk, df, grid, np.asarray(os_)), strict=True):
            per_order[o] = part if o not in per_order else np.maximum(per_order[o], part)
    score = sum(per_order.values()) / len(per_order)
    shaft = [p for o, p in per_order.items() if abs(o - round(o)) < 1e-9]
    slip_free = sum(shaft) / len(shaft) if shaft else np.zeros_like(score)
    return score, slip_free


__all__ = ["comb_parts", "high_band_envelope", "selected_score", "track_speed"]
