"""Does the shaft speed vary over a record? A cheap frame-wise check (issue 15): the tacholess
tracker's multi-order comb on a few short frames, followed by a ridge (physics.md §4.7).

The full tracker (:func:`bearingdiag.dsp.speed_track.track_speed`) costs seconds; this check
reads ~20 non-overlapping frames of signals the analysis already holds (the decimated record
and the low-rate squared envelope) and costs a few milliseconds, so that every constant-speed
record can afford it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.fft as sfft

from bearingdiag.dsp.speed_track import TRACK_LOST_DB, _ridge, comb_parts

#: log-frequency step of the frame-wise search (1 %: a frame's bin is several % of the speed)
FRAME_GRID_REL = 0.01
#: the ridge must beat the best single speed by this much (mean comb, dB) for the speed to vary:
#: on white noise (no line at all) the ridge's freedom alone gains up to 1.9 dB over the best
#: single speed (48 records of 1–10 s at 12 and 50 kHz), so a gain above it is a comb that moves
VARYING_GAIN_DB = 2.0
#: ... and span more than this relative range: beyond what the drift search (±5 %) reads
VARYING_SPREAD = 0.10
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
    """

    ridge_db: float
    gain_db: float
    min_rpm: float
    max_rpm: float
    n_frames: int
    frame_s: float

    @property
    def varies(self) -> bool:
        """The speed clearly varies: a comb is followed (ridge ≥ 3 dB over the median), the
        moving ridge beats every constant speed by ≥ ``VARYING_GAIN_DB`` and spans more than
        ``VARYING_SPREAD``."""
        return bool(
            self.n_frames >= MIN_FRAMES
            and self.ridge_db >= TRACK_LOST_DB
            and self.gain_db >= VARYING_GAIN_DB
            and self.max_rpm > (1.0 + VARYING_SPREAD) * self.min_rpm
        )

    def note(self) -> str:
        """One line for the speed profile's method."""
        return (
            f"frame-wise comb ({self.n_frames} frames of {self.frame_s:.2g} s): ridge "
            f"{self.min_rpm:.0f}–{self.max_rpm:.0f} rpm, {self.gain_db:.1f} dB above the best "
            "constant speed"
        )


def _frame_prominence(x: np.ndarray, fs: float, nper: int, n_fr: int) -> tuple[np.ndarray, float]:
    """Level over its running median (31 bins) of ``n_fr`` non-overlapping Hann frames, max
    over ±1 bin: (P (bins × frames), bin spacing)."""
    from scipy.ndimage import median_filter

    fr = x[: n_fr * nper].reshape(n_fr, nper)
    fr = (fr - fr.mean(axis=1, keepdims=True)) * np.hanning(nper + 1)[:-1]
    mag = np.abs(sfft.rfft(fr, axis=1)).T
    lvl = 20 * np.log10(mag + 1e-12 * (float(mag.max()) + 1e-300))
    prom = lvl - median_filter(lvl, size=(31, 1), mode="nearest")
    pk = np.maximum(prom, np.maximum(np.roll(prom, 1, axis=0), np.roll(prom, -1, axis=0)))
    return pk, fs / nper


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
    what they carry.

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
    path = _ridge(score, step, penalty=0.01)
    ridge = float(np.mean(score[path, np.arange(n_fr)]))
    const = float(np.max(np.mean(score, axis=1)))
    med = float(np.mean(np.median(score, axis=0)))
    rpm = grid[path] * 60.0
    return FrameSpeedCheck(
        ridge - med, ridge - const, float(rpm.min()), float(rpm.max()), n_fr, frame_s
    )


__all__ = ["FrameSpeedCheck", "frame_speed_check"]
