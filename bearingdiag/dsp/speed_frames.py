"""Does the shaft speed vary over a record? A cheap frame-wise check (issue 15): the tacholess
tracker's multi-order comb on a few short frames, followed by a ridge (physics.md §4.7).

The full tracker (:func:`bearingdiag.dsp.speed_track.track_speed`) costs seconds; this check
reads ~20 non-overlapping frames of the decimated record (the halves check's) and of the
high-band squared envelope at the same low rate (:func:`squared_envelope_at`, from the
record's shared spectrum), about one rfft of the record in all, so that every constant-speed
record can afford it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
import scipy.fft as sfft

from bearingdiag.dsp.speed_track import TRACK_LOST_DB, comb_parts

#: log-frequency step of the frame-wise search (1 %: a frame's bin is several % of the speed)
FRAME_GRID_REL = 0.01
#: the ridge must beat the best single speed by this much (mean comb, dB) for the speed to vary.
#: At a constant speed the best single row already holds every frame's lines, and the ridge
#: gains only what its freedom fits to the noise frames: ≤ 1.4 dB on simulated 3 s records
#: drifting by ≤ 3 %. On white noise (no line) the freedom alone gains up to 2.2 dB (96 records,
#: 1–10 s, 12–50 kHz) and its ridge is now and then "found" (up to 3.13 dB over the median; 18
#: of 400 2 s records ≥ 3 dB in a review's 960 white-noise records at the pipeline's decimated
#: rate): neither gate protects alone, but no noise record passed both and the spread gate
VARYING_GAIN_DB = 2.0
#: ... and span more than this relative range: beyond what the drift search (±5 %) reads
VARYING_SPREAD = 0.10
#: In either branch the comb is followed through most of the record — found (≥ 3 dB over the
#: frame's median comb, the tracker's lost level) in more than this share of the frames; noise
#: alone makes a frame's comb "found" now and then (≤ 0.2 of the frames on white noise). Below
#: that gain, it must also be found in at least ``UNEXPLAINED_SHARE`` of the frames where the
#: best constant speed's is not, and the ridge follows one monotone trend (``TREND_P``). The
#: run-ups and coast-downs of 600 ↔ 2400 rpm in 10 s (accuracy_varspeed, 0 dB) are found in
#: 68–95 % of their frames; a weak comb moving with a run-up (a ball fault's cage lines, a
#: coast-down: 1.7 dB of gain) in ~3/4 of them, a third beyond every constant speed. At a
#: constant speed that share is *not* 0: the ridge is a per-frame maximum over ±50 % of the
#: grid, the constant speed one fixed row at the same 3 dB level, so the ridge is "found"
#: where the row is not by multiple testing alone (a steady 1× line, looseness' ½ orders: the
#: ridge zig-zags over 891–1367 rpm about a steady 1060 rpm, or sits on 0.45× of it)
FOUND_SHARE = 0.5
#: see ``FOUND_SHARE``: above the ≤ 0.2 at which noise alone makes a frame's comb found, and
#: in at least ``MIN_FRAMES`` frames (on a 2 s record's 4-5 frames one chance frame is a share)
UNEXPLAINED_SHARE = 0.25
#: see ``FOUND_SHARE``: the weak branch's ridge must follow a monotone trend — Kendall's τ of
#: its speed against the frames' times significant at this level, and the Theil–Sen trend
#: spanning more than ``VARYING_SPREAD``. A machine's inertia makes a run-up or coast-down a
#: smooth trend over the record; the max-over-grid ridge of a steady comb jumps frame to frame.
#: The level is strict because the ridge's steps are bounded (±50 % per frame): it moves like a
#: random walk, whose neighbouring frames are dependent and whose τ is significant far more
#: often than the nominal level says (a steady 916 rpm record's ridge drifted 330 → 755 rpm
#: over 9 frames at p = 0.009). Reached by ~8 frames in order of a 9-frame record, 8e-6 on the
#: 2400 → 600 rpm coast-down's 19 frames
TREND_P = 0.001
#: the ridge may follow at most this relative speed change per second (the tracker's default)
MAX_RATE_PER_S = 1.0
#: fewer frames than this cannot tell a moving comb from one frame's noise
MIN_FRAMES = 4


@dataclass(frozen=True)
class FrameSpeedCheck:
    """The frame-wise speed check of a record.

    Attributes
    ----------
    ridge_db : float
        Mean comb score along the ridge over the frames' median comb (dB); below the tracker's
        lost level (3 dB) no comb is followed at all.
    gain_db : float
        Mean comb score along the ridge over that of the best single speed (dB).
    min_rpm, max_rpm : float
        Range of the ridge (rpm).
    n_frames : int
    frame_s : float
        Frame length (s).
    found_share : float
        Share of the frames whose ridge comb is found (≥ 3 dB over the frame's median comb).
    unexplained_share : float
        Share of the frames whose ridge comb is found while the best constant speed's is not.
    trend_p : float
        Two-sided p-value of Kendall's τ between the frames' times and the ridge's speed.
    trend_spread : float
        Relative speed change of the ridge's Theil–Sen trend over the frames.
    trend_tested : bool
        Whether the trend was computed (only where it decides, :attr:`trend_decides`);
        otherwise ``trend_p`` is 1 and ``trend_spread`` 0.
    """

    ridge_db: float
    gain_db: float
    min_rpm: float
    max_rpm: float
    n_frames: int
    frame_s: float
    found_share: float = 0.0
    unexplained_share: float = 0.0
    trend_p: float = 1.0
    trend_spread: float = 0.0
    trend_tested: bool = False

    @property
    def trend_decides(self) -> bool:
        """Whether the monotone-trend test can change :attr:`varies`: the weak branch's other
        conditions hold and the strong branch (``VARYING_GAIN_DB``) does not. Only then is the
        trend computed: its ``scipy.stats`` import costs a plain constant-speed ``analyze``
        ~0.6 s and ~45 MB on its first call (issue 16; bench_startup, 2026-12-17)."""
        n_unexplained = round(self.unexplained_share * self.n_frames)
        return bool(
            self.n_frames >= MIN_FRAMES
            and self.ridge_db >= TRACK_LOST_DB
            and self.gain_db < VARYING_GAIN_DB
            and self.found_share > FOUND_SHARE
            and self.unexplained_share >= UNEXPLAINED_SHARE
            and n_unexplained >= MIN_FRAMES
            and self.max_rpm > (1.0 + VARYING_SPREAD) * self.min_rpm
        )

    @property
    def varies(self) -> bool:
        """The speed clearly varies: a comb is followed (ridge ≥ 3 dB over the median), the
        ridge spans more than ``VARYING_SPREAD``, is found in most frames (``FOUND_SHARE``)
        and either beats every constant speed by ≥ ``VARYING_GAIN_DB`` or is found in
        ≥ ``UNEXPLAINED_SHARE`` of the frames (and ≥ ``MIN_FRAMES``) where no constant speed
        is, along a monotone trend (``TREND_P``). A comb that gains because it moves is there
        to be followed: a ridge found in at most half the frames gains what its freedom fits
        to the others (a steady clean record at −15 dB, 12 kHz: 2.01 dB, found in 5 of 11
        frames over 3084–6376 rpm about 2414 rpm, the tracker then lost all of it)."""
        n_unexplained = round(self.unexplained_share * self.n_frames)
        moving = (self.gain_db >= VARYING_GAIN_DB and self.found_share > FOUND_SHARE) or (
            self.found_share > FOUND_SHARE
            and self.unexplained_share >= UNEXPLAINED_SHARE
            and n_unexplained >= MIN_FRAMES
            and self.trend_p <= TREND_P
            and self.trend_spread > VARYING_SPREAD
        )
        return bool(
            self.n_frames >= MIN_FRAMES
            and self.ridge_db >= TRACK_LOST_DB
            and moving
            and self.max_rpm > (1.0 + VARYING_SPREAD) * self.min_rpm
        )

    def note(self) -> str:
        """One line for the speed profile's method."""
        return (
            f"frame-wise comb ({self.n_frames} frames of {self.frame_s:.2g} s): ridge "
            f"{self.min_rpm:.0f}–{self.max_rpm:.0f} rpm, {self.gain_db:.1f} dB above the best "
            f"constant speed, found in {100 * self.found_share:.0f} % of the frames, "
            f"{100 * self.unexplained_share:.0f} % where no constant speed is, "
            + (
                f"trend {100 * self.trend_spread:.0f} % (Kendall p {self.trend_p:.2g})"
                if self.trend_tested
                else "trend not needed"
            )
        )


def _frame_prominence(x: np.ndarray, fs: float, nper: int, n_fr: int) -> tuple[np.ndarray, float]:
    """Level over its running median (31 bins) of ``n_fr`` non-overlapping Hann frames, max
    over ±1 bin: (P (bins × frames), bin spacing)."""
    from scipy.ndimage import median_filter

    fr = x[: n_fr * nper].reshape(n_fr, nper)
    fr = (fr - fr.mean(axis=1, keepdims=True)) * np.hanning(nper + 1)[:-1]
    mag = np.abs(sfft.rfft(fr, axis=1)).T
    lvl = 20 * np.log10(mag + 1e-12 * (float(mag.max()) + 1e-300))
    # every frame's running median (mode "nearest") in one call of scipy's 1-D running
    # median, ~10x faster than the (31, 1) footprint on the 2-D array and without a call per
    # frame: the frames end to end, each padded with 15 copies of its edge bins, so that
    # every window of 31 stays within its own frame and sees what "nearest" gives it (a
    # median picks the same sample either way)
    h = 15
    nb, nf = lvl.shape
    pad = np.concatenate([np.repeat(lvl[:1], h, axis=0), lvl, np.repeat(lvl[-1:], h, axis=0)])
    flat = median_filter(np.ascontiguousarray(pad.T).reshape(-1), size=2 * h + 1, mode="nearest")
    med = flat.reshape(nf, nb + 2 * h)[:, h : h + nb].T
    prom = lvl - med
    pk = np.maximum(prom, np.maximum(np.roll(prom, 1, axis=0), np.roll(prom, -1, axis=0)))
    return pk, fs / nper


def _max_ridge(score: np.ndarray, step: int) -> np.ndarray:
    """The path through ``score`` (grid × frames) with |Δi| <= ``step`` per frame that
    maximises its sum (Viterbi with a running maximum per frame, no cost per step)."""
    from scipy.ndimage import maximum_filter1d

    n_t = score.shape[1]
    acc = np.empty_like(score)
    acc[:, 0] = score[:, 0]
    for t in range(1, n_t):
        acc[:, t] = maximum_filter1d(acc[:, t - 1], 2 * step + 1, mode="nearest") + score[:, t]
    path = np.empty(n_t, dtype=np.int64)
    path[-1] = int(np.argmax(acc[:, -1]))
    for t in range(n_t - 1, 0, -1):
        lo = max(0, path[t] - step)
        w = acc[lo : path[t] + step + 1, t - 1]
        # of equal sums (a frame's bins span several grid steps) the one nearest the next step
        ties = np.flatnonzero(w >= w.max())
        path[t - 1] = lo + int(ties[np.argmin(np.abs(lo + ties - path[t]))])
    return path


def squared_envelope_at(
    spec: np.ndarray, n: int, fs: float, band_hz: tuple[float, float], n_out: int
) -> np.ndarray | None:
    """Squared envelope of the band ``band_hz`` of an ``n``-sample record whose rfft is
    ``spec``, at ``n_out`` samples over the record (ideal low-pass), or None when the band
    holds too few bins or ``n_out`` exceeds its rate.

    The band's analytic signal is formed at about its critical rate (1.125 × the bandwidth)
    instead of twice it: the squared envelope's spectrum is the band's self-convolution, a
    triangle that vanishes at ± the bandwidth, so what folds onto the kept low frequencies f
    is its tail at (bandwidth − f), about f/bandwidth of its level (−15 dB for the speed
    lines under 600 Hz of a 16 kHz band): noise for the comb, at half the cost.

    Parameters
    ----------
    spec : ndarray
        ``rfft`` of the record.
    n : int
        The record's length (samples).
    fs : float
        Its sampling rate (Hz).
    band_hz : (float, float)
        The band demodulated (Hz).
    n_out : int
        Samples of the squared envelope over the whole record.

    Returns
    -------
    ndarray or None
        The squared envelope at ``n_out · fs / n`` Hz (Randall & Antoni 2011, §3.2: the
        squared envelope from the analytic signal of the band).
    """
    df = fs / n
    k1 = max(1, math.ceil(band_hz[0] / df))
    k2 = min(n // 2, math.floor(band_hz[1] / df))
    nb = k2 - k1 + 1
    if nb < 16:
        return None
    m = sfft.next_fast_len(nb + nb // 8)
    if n_out // 2 + 1 > m // 2 + 1:
        return None
    full = np.zeros(m, dtype=np.complex64)
    full[:nb] = spec[k1 : k2 + 1]
    z = sfft.ifft(full, overwrite_x=True)
    e = z.real * z.real + z.imag * z.imag
    del z
    es = sfft.rfft(e - e.mean())
    return sfft.irfft(es[: n_out // 2 + 1], n_out).astype(np.float64)


def frame_speed_check(
    signals: Sequence[tuple[np.ndarray, float, float]],
    orders: Sequence[float],
    rpm_range: tuple[float, float],
    *,
    frame_s: float = 0.5,
) -> FrameSpeedCheck:
    """Frame-wise comb and ridge: does the speed vary over the record?

    Parameters
    ----------
    signals : sequence of (ndarray, float, float)
        Signals, their rates (Hz) and the highest frequency each carries (Hz), covering the
        same start of the record (e.g. the decimated record and its low-rate squared envelope);
        each cell keeps the better of their comb parts, as the tracker does.
    orders : sequence of float
        Comb orders (shaft harmonics, ball-pass orders).
    rpm_range : (float, float)
        Speeds searched (rpm).
    frame_s : float
        Frame length (s); at most a fifth of the shortest signal.

    Returns
    -------
    FrameSpeedCheck

    Notes
    -----
    The comb of :func:`bearingdiag.dsp.speed_track.track_speed` (Notes 1–2: prominence over
    the running median, mean over the orders, one spectral line counted once) on
    non-overlapping frames without zero padding, on a 1 % log grid; the Viterbi ridge with at
    most 100 %/s of relative change (Urbanek, Barszcz & Antoni 2013). At a constant speed the
    best single grid row collects the comb in every frame, and the ridge gains only what its
    freedom fits to noise; when the speed moves, the lines leave every row and the ridge gains
    what they carry. A ridge that gains less counts only along a monotone trend (Kendall's τ,
    the Theil–Sen slope): the per-frame maximum over the grid is found where one fixed row is
    not by multiple testing alone.

    References
    ----------
    J. Urbanek, T. Barszcz, J. Antoni, Measurement 46 (2013) 1454-1463; physics.md §4.7.
    """
    ords = np.asarray([float(o) for o in orders])
    dur = min(x.size / fs for x, fs, _ in signals)
    frame_s = min(frame_s, dur / (MIN_FRAMES + 1))
    usable = [(x, fs, f_top) for x, fs, f_top in signals if round(frame_s * fs) >= 16]
    n_fr = min((x.size // round(frame_s * fs) for x, fs, _ in usable), default=0)
    f_lo, f_hi = rpm_range[0] / 60.0, rpm_range[1] / 60.0
    n_g = math.floor(math.log(f_hi / f_lo) / math.log1p(FRAME_GRID_REL)) + 1
    grid = f_lo * (1 + FRAME_GRID_REL) ** np.arange(n_g)
    best: list[np.ndarray] | None = None
    for x, fs, f_top in usable if n_fr >= MIN_FRAMES else ():
        nper = round(frame_s * fs)
        pk, df = _frame_prominence(np.asarray(x, dtype=np.float64), fs, nper, n_fr)
        parts = comb_parts(pk, df, grid, ords, f_top=min(f_top, 0.45 * fs))
        if best is not None:
            parts = [np.maximum(a, b) for a, b in zip(best, parts, strict=True)]
        best = parts
    if best is None or n_fr < MIN_FRAMES:
        return FrameSpeedCheck(0.0, 0.0, rpm_range[0], rpm_range[0], n_fr, frame_s)
    score = np.sum(best, axis=0) / ords.size
    step = max(1, math.ceil(math.log1p(MAX_RATE_PER_S * frame_s) / math.log1p(FRAME_GRID_REL)))
    path = _max_ridge(score, step)
    on_ridge = score[path, np.arange(n_fr)]
    i_const = int(np.argmax(np.mean(score, axis=1)))
    med_fr = np.median(score, axis=0)
    ridge_found = on_ridge - med_fr >= TRACK_LOST_DB
    const_found = score[i_const] - med_fr >= TRACK_LOST_DB
    ridge = float(np.mean(on_ridge))
    const = float(np.mean(score[i_const]))
    med = float(np.mean(med_fr))
    rpm = grid[path] * 60.0
    check = FrameSpeedCheck(
        ridge - med, ridge - const, float(rpm.min()), float(rpm.max()), n_fr, frame_s,
        float(np.mean(ridge_found)), float(np.mean(ridge_found & ~const_found)),
    )  # fmt: skip
    if not check.trend_decides:
        return check
    trend_p, trend_spread = _trend(path, FRAME_GRID_REL)
    return replace(check, trend_p=trend_p, trend_spread=trend_spread, trend_tested=True)


def _trend(path: np.ndarray, grid_rel: float) -> tuple[float, float]:
    """Kendall's τ p-value of a ridge's grid rows against the frame index, and the relative
    speed change of its Theil–Sen line over the frames (rows on a ``grid_rel`` log grid);
    (1, 0) for a ridge that never moves (Sen 1968, J. Am. Stat. Assoc. 63, 1379-1389)."""
    from scipy.stats import kendalltau, theilslopes

    if np.ptp(path) == 0:
        return 1.0, 0.0
    t = np.arange(path.size, dtype=np.float64)
    p = float(kendalltau(t, path).pvalue)
    slope = float(theilslopes(path.astype(np.float64), t).slope)
    return (p if math.isfinite(p) else 1.0), math.expm1(abs(slope) * t[-1] * math.log1p(grid_rel))


__all__ = ["FrameSpeedCheck", "frame_speed_check", "squared_envelope_at"]
