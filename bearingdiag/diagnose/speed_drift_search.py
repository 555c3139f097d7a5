"""The drift search of the speed stage (issue 15) and where it runs (issue 16).

:func:`drift_envelope` and :func:`drift_curve`: does the record's speed drift, read from the
envelope lines' sharpening; :func:`frame_check`: short frames' shaft comb for a speed that
varies beyond the drift search's reach. :func:`drift_search` queues the drift search on the
analysis' second thread (diagnose/_threads.py) as soon as its inputs exist, and
:func:`drift_and_frames` runs the frame check beside it. Called by
:func:`bearingdiag.diagnose.speed_vibration.from_vibration`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from bearingdiag.diagnose.speed_limits import MIN_REVOLUTIONS, SMEAR_BINS
from bearingdiag.dsp.speed import SpeedCurve, SpeedSource
from bearingdiag.errors import ParameterError

if TYPE_CHECKING:
    from bearingdiag.diagnose._threads import Either
    from bearingdiag.diagnose.order_domain import FaultOrders, SpeedOptions
    from bearingdiag.dsp.speed_frames import FrameSpeedCheck

#: a drift found in the envelope must concentrate its strongest line's neighbourhood by more
#: than a line's sub-bin position alone changes it (Hann window: Σp²/(Σp)² of a line falls from
#: 0.50 on a bin to 0.43 between two, 0.66 dB)
DRIFT_GAIN_DB = 1.0
#: the drift search reads at most this many samples (5.2 s at 50 kHz; a longer record's ramp
#: is the segment's, extended): its cost stays a few FFTs of the record
DRIFT_MAX_SAMPLES = 2**18


def tracker_orders(bpfo_order: float) -> tuple[float, ...]:
    """Comb for the tacholess tracker: shaft harmonics 1–3 and the ball-pass (varying
    compliance) orders 1–2 × BPFO/f_s, which a loaded rolling bearing shows even when healthy
    (physics.md §3.8)."""
    return (1.0, 2.0, 3.0, bpfo_order, 2 * bpfo_order)


@dataclass(frozen=True)
class DriftEnvelope:
    """The low-rate squared envelope the drift search reads (the record's first
    ``n_samples``) and the highest frequency it keeps (Hz)."""

    e: np.ndarray
    fs_hz: float
    f_keep_hz: float
    n_samples: int
    whole: bool


def _line_orders(orders: FaultOrders) -> tuple[float, ...]:
    """The envelope lines the drift search sharpens (fault families, their 2nd harmonics)."""
    o = orders
    return (
        o.bpfo_orders, o.bpfi_orders, o.bdf_orders / 2, o.bdf_orders,
        2 * o.bpfo_orders, 2 * o.bpfi_orders,
    )  # fmt: skip


def drift_envelope(
    x: np.ndarray,
    fs: float,
    rpm: float,
    orders: FaultOrders,
    dur: float,
    opts: SpeedOptions,
    *,
    spec: np.ndarray | None = None,
) -> DriftEnvelope | None:
    """The squared envelope :func:`drift_curve` reads: the raw record's above the analysis's
    demodulation floor (``min_band_factor`` × the highest fault frequency) up to 0.45·fs, at
    most ``DRIFT_MAX_SAMPLES``, low-passed above the lines searched; None when there is no
    band or too few revolutions.

    Parameters
    ----------
    x : ndarray
        The record.
    fs : float
        Its sampling rate (Hz).
    rpm : float
        The mean speed (rpm).
    orders : FaultOrders
        The fault orders (frequency / shaft frequency).
    dur : float
        The record's duration (s).
    opts : SpeedOptions
        ``min_band_factor``, the analysis's demodulation floor.
    spec : ndarray, optional
        ``scipy.fft.rfft(x)``, if already computed.

    Returns
    -------
    DriftEnvelope or None
        Zhao et al., Sensors 13 (2013) 10856: the envelope whose order spectrum the drift
        search sharpens.
    """
    from bearingdiag.dsp.speed_drift import MAX_DRIFT, squared_envelope_lowrate

    f0 = rpm / 60.0
    slip = 0.03
    f_top = max(_line_orders(orders)) * (1 + slip) * (1 + MAX_DRIFT) * f0
    lo = opts.min_band_factor * orders.fastest_orders * f0
    hi = 0.45 * fs
    if hi <= 1.5 * lo or dur * f0 < MIN_REVOLUTIONS:
        return None
    seg = x[: min(opts.segment_max_samples, DRIFT_MAX_SAMPLES)]
    # a bend is read only over the whole record (a segment's bend says nothing of the rest)
    whole = seg.size == x.size
    try:
        e, fs_e = squared_envelope_lowrate(
            seg, fs, (lo, hi), 1.25 * f_top, spec=spec if whole else None
        )
    except ParameterError:
        return None
    return DriftEnvelope(e, fs_e, 1.25 * f_top, seg.size, whole)


def drift_curve(
    x: np.ndarray,
    fs: float,
    rpm: float,
    orders: FaultOrders,
    dur: float,
    opts: SpeedOptions,
    *,
    spec: np.ndarray | None = None,
    env: DriftEnvelope | None = None,
) -> SpeedCurve | None:
    """A slow speed drift seen in the squared envelope, or None.

    The bearing's envelope lines (fault families, ball-pass varying compliance) sit at fixed
    orders; :func:`bearingdiag.dsp.speed_drift.estimate_drift` finds the speed ramp and its
    bend (second order: a drift that speeds up, slows or turns back; mean ``rpm`` kept) that
    make them sharpest. A record longer than the segment read gets the segment's ramp,
    extended, without a bend. The drift is taken only when (i) the
    sharpest line is above the family-wise noise threshold (p_fa = 10⁻³ over every bin and
    ramp searched), (ii) read at constant speed it would smear over more than
    ``SMEAR_BINS`` bins (the same rule as :func:`decide_speed`), (iii) the ramp concentrates
    that line's neighbourhood by more than its sub-bin position alone would (``DRIFT_GAIN_DB``;
    at a constant speed a ramp found in noise blurs the real line, which then loses instead)
    and (iv) the drift lies inside the searched ±5 %, not at its edge.

    The envelope is the raw record's squared envelope above the analysis's demodulation floor
    (``min_band_factor`` × the highest fault frequency) up to 0.45·fs (:func:`drift_envelope`;
    ``env`` if the caller has it). ``spec``: ``scipy.fft.rfft(x)`` if the caller has it (used
    when the search reads the whole record).
    """
    from bearingdiag.dsp.speed_drift import MAX_DRIFT, estimate_drift, relative_speed

    if env is None:
        env = drift_envelope(x, fs, rpm, orders, dur, opts, spec=spec)
    if env is None:
        return None
    f0 = rpm / 60.0
    try:
        est = estimate_drift(
            env.e, env.fs_hz, f0, _line_orders(orders), slip=0.03, max_drift=MAX_DRIFT,
            curved=env.whole,
        )  # fmt: skip
    except ParameterError:
        return None
    # the segment's drift per second, extended over the record (a linear ramp)
    stretch = dur / (env.n_samples / fs)
    if not (
        est.significant
        and est.smear_bins * stretch > SMEAR_BINS
        and est.gain_db >= DRIFT_GAIN_DB
        and abs(est.drift) < 0.98 * MAX_DRIFT
        and abs(est.curvature) < 0.98 * 4 * MAX_DRIFT
    ):
        return None
    conf = float(np.clip(0.5 + (est.peak_db - est.threshold_db) / 12.0, 0.5, 1.0))
    u = np.linspace(0.0, 1.0, 41 if est.curvature else 2)
    rel = relative_speed(u, est.drift * stretch, est.curvature)
    bend = f" and bend {100 * est.curvature:+.2f} %" if est.curvature else ""
    return SpeedCurve(
        u * dur,
        rpm * rel,
        SpeedSource.TACHOLESS,
        conf,
        False,
        f"linear drift {100 * est.drift * stretch:+.2f} %{bend} from the envelope lines (order "
        f"{est.line_order:.2f} {est.peak_db:.1f} dB over its floor, threshold "
        f"{est.threshold_db:.1f} dB, {est.gain_db:.1f} dB sharper than at constant speed)",
    )


def frame_check(
    x: np.ndarray,
    fs: float,
    dec: tuple[np.ndarray, float],
    orders: FaultOrders,
    rpm_range: tuple[float, float],
    *,
    spec: np.ndarray | None = None,
) -> FrameSpeedCheck | None:
    """The frame-wise comb check (:func:`bearingdiag.dsp.speed_frames.frame_speed_check`) over
    the whole record: on the decimated record ``dec`` (the halves check's) and on the tracker's
    high-band squared envelope at the same rate (from the shared ``spec``, ``rfft(x)``).
    None when the range is empty.

    Parameters
    ----------
    x : ndarray
        The record.
    fs : float
        Its sampling rate (Hz).
    dec : (ndarray, float)
        The decimated record and its rate (Hz), from :func:`decimated_for_comb`.
    orders : FaultOrders
        The fault orders (frequency / shaft frequency); the comb uses BPFO's.
    rpm_range : (float, float)
        The speeds searched (rpm).
    spec : ndarray, optional
        ``scipy.fft.rfft(x)``, if already computed.

    Returns
    -------
    FrameSpeedCheck or None
        The ridge's score, its gain over the best single speed and its rpm range.
    """
    from bearingdiag.dsp.speed_frames import frame_speed_check, squared_envelope_at

    if not rpm_range[0] < rpm_range[1]:
        return None
    xd, fsd = dec
    ords = tracker_orders(orders.bpfo_orders)
    signals = [(xd, fsd, 0.45 * fsd)]
    if xd.size < x.size:  # the envelope at the decimated rate (at full rate it is not cheap)
        import scipy.fft as sfft

        # the tracker's band (:func:`bearingdiag.dsp.speed_track.high_band_envelope`)
        f_top = max(ords) * rpm_range[1] / 60.0 * 1.05
        band = (max(10.0 * f_top, fs / 8.0), 0.45 * fs)
        if band[1] >= 1.5 * band[0]:
            spec = sfft.rfft(x) if spec is None else spec
            ed = squared_envelope_at(spec, x.size, fs, band, xd.size)
            if ed is not None:
                signals.append((ed, fsd, 0.45 * fsd))
    return frame_speed_check(signals, ords, rpm_range)


def drift_search(
    x: np.ndarray,
    fs: float,
    rpm: float,
    orders: FaultOrders,
    dur: float,
    opts: SpeedOptions,
    spec: np.ndarray | None,
) -> Either | None:
    """The drift search (:func:`drift_curve` on :func:`drift_envelope`) queued on the
    analysis' second thread as an :class:`~bearingdiag.diagnose._threads.Either` (the
    calling thread takes it if it gets there first), or None where the analysis runs inline
    or outside a lane (:func:`drift_and_frames` then decides where it runs)."""
    from bearingdiag.diagnose._threads import Either, on_lane

    if not on_lane():
        return None

    def drift_of() -> SpeedCurve | None:
        env = drift_envelope(x, fs, rpm, orders, dur, opts, spec=spec)
        return drift_curve(x, fs, rpm, orders, dur, opts, spec=spec, env=env)

    return Either(drift_of)


def drop_search(job: Either | None) -> None:
    """Drop the queued drift search ``job`` if no thread has started it, else wait for it."""
    if job is not None:
        job.join(run=False)


def drift_and_frames(
    x: np.ndarray,
    fs: float,
    rpm: float,
    orders: FaultOrders,
    dur: float,
    opts: SpeedOptions,
    dec: tuple[np.ndarray, float],
    rpm_range: tuple[float, float],
    spec: np.ndarray | None,
    early: Either | None = None,
) -> tuple[SpeedCurve | None, FrameSpeedCheck | None]:
    """:func:`drift_curve` and, when it finds no drift, :func:`frame_check` (None otherwise).

    The drift search runs on the analysis' second thread while the frame check runs here
    (diagnose/_threads.py: the same code on the same inputs, so the same values; issue 16);
    where the analysis runs inline, the frame check is computed only when no drift was found,
    as it is read only then. The caller's :class:`~bearingdiag.diagnose._threads.Deferred`
    pieces run here too, before the wait for the drift search. ``early``: the drift search
    already queued (:func:`drift_search`)."""
    from bearingdiag.diagnose._threads import SideThread, fill, run_inline

    def drift_of() -> SpeedCurve | None:
        env = drift_envelope(x, fs, rpm, orders, dur, opts, spec=spec)
        return drift_curve(x, fs, rpm, orders, dur, opts, spec=spec, env=env)

    if run_inline():
        drift = drift_of()
        return drift, None if drift is not None else frame_check(
            x, fs, dec, orders, rpm_range, spec=spec
        )
    job = early if early is not None else SideThread(drift_of)
    try:
        check = frame_check(x, fs, dec, orders, rpm_range, spec=spec)
        fill()  # the caller's deferred pieces, while the drift search runs on
    except Exception:
        # read only when no drift is found: raised only then, as when it ran after the drift
        if job.result() is not None:
            return job.result(), None
        raise
    except BaseException:
        job.join()
        raise
    drift = job.result()
    return drift, None if drift is not None else check


__all__ = [
    "DRIFT_GAIN_DB",
    "DRIFT_MAX_SAMPLES",
    "DriftEnvelope",
    "drift_and_frames",
    "drift_curve",
    "drift_envelope",
    "drift_search",
    "drop_search",
    "frame_check",
    "tracker_orders",
]
