"""The speed from the vibration when no tacho and no profile is given (issue 15): does the
constant-speed record's speed vary? The shaft comb of the record's halves
(:func:`speed_varies`), then the drift of the envelope lines (:func:`drift_curve`); the
tacholess ridge tracker when the halves disagree; otherwise a flat ``speed_profile``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from bearingdiag.diagnose.speed_limits import (
    MAX_LOST_FRACTION,
    MIN_REVOLUTIONS,
    MIN_TRACK_CONFIDENCE,
    SMEAR_BINS,
)
from bearingdiag.dsp.speed import SpeedCurve, SpeedSource
from bearingdiag.dsp.speed_given import GIVEN_BAND
from bearingdiag.errors import ParameterError

if TYPE_CHECKING:
    from bearingdiag.diagnose._threads import Either
    from bearingdiag.diagnose.order_domain import FaultOrders, SpeedOptions
    from bearingdiag.diagnose.speed_resolution import SpeedResolution
    from bearingdiag.dsp.speed_comb import SpeedEstimate
    from bearingdiag.dsp.speed_frames import FrameSpeedCheck

#: a drift found in the envelope must concentrate its strongest line's neighbourhood by more
#: than a line's sub-bin position alone changes it (Hann window: Σp²/(Σp)² of a line falls from
#: 0.50 on a bin to 0.43 between two, 0.66 dB)
DRIFT_GAIN_DB = 1.0
#: a tracked curve whose mean differs from the given rpm by more than this is not used
#: (halfway, in ratio, between the same speed and its nearest harmonic relative 3/2 or 2/3;
#: the band the tracker confines a disagreeing ridge to, given the rpm)
HARMONIC_DISAGREEMENT = GIVEN_BAND
#: both halves' comb estimates must reach this confidence for their difference to count (the
#: level at which ``check_speed`` trusts an estimate)
HALVES_CONFIDENCE = 0.3
#: the drift search reads at most this many samples (5.2 s at 50 kHz; a longer record's ramp
#: is the segment's, extended): its cost stays a few FFTs of the record
DRIFT_MAX_SAMPLES = 2**18


def tracker_orders(bpfo_order: float) -> tuple[float, ...]:
    """Comb for the tacholess tracker: shaft harmonics 1–3 and the ball-pass (varying
    compliance) orders 1–2 × BPFO/f_s, which a loaded rolling bearing shows even when healthy
    (physics.md §3.8)."""
    return (1.0, 2.0, 3.0, bpfo_order, 2 * bpfo_order)


def decimated_for_comb(
    x: np.ndarray, fs: float, rpm: float, *, spec: np.ndarray | None = None
) -> tuple[np.ndarray, float]:
    """The record decimated for the shaft-comb searches near ``rpm`` (harmonics 1–5 within
    ±30 % kept: a rate of 8× the 5th harmonic at 1.3 × the speed), by the Fourier method (the
    band below the new Nyquist kept exactly, as scipy.signal.resample does): scipy.fft only,
    so the analysis path never imports scipy.signal (~0.4-0.9 s of every CLI run's first
    analysis). ``spec``: ``scipy.fft.rfft(x)`` if the caller has it (only read).

    Parameters
    ----------
    x : ndarray
        The record.
    fs : float
        Its sampling rate (Hz).
    rpm : float
        The speed around which the comb is searched (rpm).
    spec : ndarray, optional
        ``scipy.fft.rfft(x)``, if already computed.

    Returns
    -------
    (ndarray, float)
        The decimated record and its sampling rate (Hz); ``(x, fs)`` when the rate cannot
        be halved.
    """
    q = int(fs // (8 * 5 * 1.3 * rpm / 60.0))
    if q < 2:
        return x, fs
    import scipy.fft as sfft

    n, m = x.size, x.size // q
    spec = sfft.rfft(x) if spec is None else spec
    return sfft.irfft(spec[: m // 2 + 1], n=m) * (m / n), fs * m / n  # the same duration


def halves_speeds(
    x: np.ndarray,
    fs: float,
    rpm: float,
    *,
    spec: np.ndarray | None = None,
    decimated: tuple[np.ndarray, float] | None = None,
) -> tuple[SpeedEstimate, SpeedEstimate] | None:
    """The shaft-comb estimate (near ``rpm``, ±30 %) of each half of the record, or None when
    either cannot be made. ``spec``: ``scipy.fft.rfft(x)`` if the caller has it (only read);
    ``decimated``: the caller's :func:`decimated_for_comb` of the record."""
    from bearingdiag.dsp.speed import estimate_shaft_speed

    x, fs = decimated if decimated is not None else decimated_for_comb(x, fs, rpm, spec=spec)
    h = x.size // 2
    try:
        a = estimate_shaft_speed(x[:h], fs, rpm_nominal=rpm, tolerance=0.3)
        b = estimate_shaft_speed(x[h:], fs, rpm_nominal=rpm, tolerance=0.3)
    except ParameterError:
        return None
    return a, b


def _halves_differ(halves: tuple[SpeedEstimate, SpeedEstimate] | None, tolerance: float) -> bool:
    """:func:`speed_varies` on the halves' estimates."""
    if halves is None:
        return False
    a, b = halves
    # both halves confidently estimated (0.3, the level at which check_speed trusts an
    # estimate): a lone strong line is not enough — on the real 2 s records tried that way
    # the tracker then followed machine lines and invented speed changes
    if min(a.confidence, b.confidence) < HALVES_CONFIDENCE:
        return False
    # and apart by more than their own noise: 3 σ of the difference, each half's σ from its
    # lines (SpeedEstimate.uncertainty_hz: Cramér–Rao bound, interpolator bias, scatter)
    noise = 3.0 * math.hypot(a.uncertainty_hz / a.f_shaft_hz, b.uncertainty_hz / b.f_shaft_hz)
    return abs(a.rpm / b.rpm - 1.0) > max(tolerance, noise)


def speed_varies(
    x: np.ndarray,
    fs: float,
    rpm: float,
    tolerance: float,
    *,
    spec: np.ndarray | None = None,
    decimated: tuple[np.ndarray, float] | None = None,
) -> bool:
    """Cheap check for a varying speed: the comb estimate of each half of the record (near
    ``rpm``) differs by more than ``tolerance`` with both halves confidently estimated.
    ``spec``: ``scipy.fft.rfft(x)`` if the caller has it (only read); ``decimated``: the
    caller's :func:`decimated_for_comb` of the record."""
    halves = halves_speeds(x, fs, rpm, spec=spec, decimated=decimated)
    return _halves_differ(halves, tolerance)


def halves_ramp(
    halves: tuple[SpeedEstimate, SpeedEstimate], dur: float, why: str
) -> SpeedCurve | None:
    """The linear speed ramp through the two halves' comb estimates (each the mean speed of
    its half, read at its middle, T/4 and 3T/4), over the record; None when the drift it
    implies over the record is beyond the drift search's range (``MAX_DRIFT``: a slow drift,
    not a run-up, whose linear model is the drift search's own).

    For f = f̄·(1 + δ·(u − ½)) the halves' means differ by δ/2 (they are T/2 apart), so the
    ramp's drift over the record is 2·ln(b/a) and it is used for |2·ln(b/a)| ≤ ``MAX_DRIFT``:
    halves at most 2.5 % apart. A larger change is a run-up or a speed step, for which two
    points say nothing of the curve's shape; it is the tracker's, or unknown.

    When the tracker cannot follow a record whose halves are both confidently estimated (a
    slow shaft under a dense line spectrum, looseness' harmonics and half orders: 0.5 s frames
    do not resolve them, the per-frame comb stays weak), the halves are themselves a
    measurement of the speed: each is the harmonic-comb estimate of a constant speed over
    its half (Randall & Antoni 2011, App. B), and for a drift linear over the record the line
    through them is exact. Its confidence is the weaker half's.
    """
    from bearingdiag.dsp.speed_drift import MAX_DRIFT

    a, b = halves
    if abs(2.0 * math.log(b.rpm / a.rpm)) > MAX_DRIFT:  # drift over the record, not halves
        return None
    slope = (b.rpm - a.rpm) / (dur / 2)  # rpm per s
    t = np.array([0.0, dur])
    rpm = a.rpm + slope * (t - dur / 4)
    return SpeedCurve(
        t,
        rpm,
        SpeedSource.TACHOLESS,
        float(min(a.confidence, b.confidence)),
        False,
        f"linear ramp through the halves' shaft combs ({a.rpm:.1f} → {b.rpm:.1f} rpm at "
        f"{dur / 4:.3g} and {3 * dur / 4:.3g} s, confidence {a.confidence:.2f} / "
        f"{b.confidence:.2f}): {why}",
    )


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


def from_vibration(
    x: np.ndarray,
    fs: float,
    speed: SpeedResolution,
    orders: FaultOrders,
    dur: float,
    hi_order: float,
    opts: SpeedOptions,
    warnings: list[str],
    *,
    spec: np.ndarray | None = None,
) -> tuple[SpeedResolution, SpeedCurve | None]:
    """No tacho and no profile: ``speed`` is the constant-speed resolution; check from the
    vibration whether the speed varied (the halves' shaft comb, then the envelope lines'
    drift, :func:`drift_curve`) and track it when it did. Returns the speed block and the
    curve (None: constant speed, the block then carries a flat ``speed_profile``).
    ``spec``: ``scipy.fft.rfft(x)`` if the caller has it (only read)."""
    from bearingdiag.dsp.speed import track_speed

    mode = opts.tacholess
    if mode == "off":
        return flat_profile(speed, dur, "speed tracking off (tacholess='off')"), None
    # the halves of a linear drift differ by half its spread: flag what would smear the
    # highest line over SMEAR_BINS, but not below 0.2 % (the halves' own estimation noise)
    tol = max(0.5 * SMEAR_BINS / (hi_order * float(speed.rpm) / 60.0 * dur), 0.002)
    r0 = float(speed.rpm)
    lo = max(60.0, r0 / 3.0)
    hi = min(r0 * 3.0, fs / 2 / (2.1 * orders.bpfo_orders) * 60.0)
    frames_note = ""
    halves = None
    early = None
    if mode != "force":
        # queued before the halves are read, so the second thread starts it ~2-3 ms sooner
        # (it bounds the speed phase; issue 16); dropped or left to end when they differ
        early = _drift_search(x, fs, r0, orders, dur, opts, spec)
        try:
            dec = decimated_for_comb(x, fs, r0, spec=spec)
            halves = halves_speeds(x, fs, r0, decimated=dec)
        except BaseException:
            _drop(early)
            raise
        if not _halves_differ(halves, tol):
            drift, check = _drift_and_frames(
                x, fs, r0, orders, dur, opts, dec, (lo, hi), spec, early
            )
            if drift is not None:
                return speed, drift
            if check is None or not check.varies:
                why = "the speed does not vary beyond the line width"
                return flat_profile(speed, dur, why), None
            # a speed far beyond the drift search (a run-up given its mean rpm): tracked
            frames_note = "; speed varies by the " + check.note()
            warnings.append(
                f"speed varies over the record ({check.note()}): tracked from the vibration"
            )
    try:
        curve = track_speed(
            x[: opts.segment_max_samples * 4],
            fs,
            orders=tracker_orders(orders.bpfo_orders),
            rpm_range=(lo, hi),
            rpm_given=None if speed.rpm_given is None else float(speed.rpm_given),
        )
    except ParameterError as exc:
        warnings.append(f"speed seems to vary but cannot be tracked: {exc}")
        return flat_profile(speed, dur, f"speed seems to vary but cannot be tracked: {exc}"), None
    finally:
        _drop(early)  # the halves differ: its value is not read (a no-op once it was read)
    if frames_note:
        curve = replace(curve, method=curve.method + frames_note)
    curve = _or_halves_ramp(curve, halves, tol, speed, dur, warnings)
    st = curve.stats(dur)
    if speed.rpm_given is not None:
        dis = float(speed.rpm_given) / st["mean_rpm"] - 1.0
        if abs(dis) > HARMONIC_DISAGREEMENT:
            # the tracker's comb can lock on a ratio of the speed (3/2: the ball-pass order
            # then lands on BPFI/f_s; 1/2, 2): two speed sources this far apart leave the
            # speed unknown, and so the verdict
            curve = replace(
                curve,
                confidence=np.zeros_like(curve.confidence),
                method=curve.method + f"; its mean disagrees with the given rpm by "
                f"{100 * dis:+.0f} %",
            )
            st = curve.stats(dur)
        if abs(dis) > opts.speed_tolerance:
            warnings.append(
                f"speed check: rpm {speed.rpm_given:g} but the speed tracked from the "
                f"signal averages {st['mean_rpm']:.1f} rpm ({st['min_rpm']:.0f}–"
                f"{st['max_rpm']:.0f})"
            )
    from bearingdiag.report.result import ValueSource

    speed = replace(
        speed,
        rpm=st["mean_rpm"],
        rpm_source=ValueSource.ESTIMATED,
        rpm_refined=False,
        rpm_estimate_note="mean of the speed curve tracked from the signal",
    )
    return speed, curve


def _drift_search(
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
    or outside a lane (:func:`_drift_and_frames` then decides where it runs)."""
    from bearingdiag.diagnose._threads import Either, on_lane

    if not on_lane():
        return None

    def drift_of() -> SpeedCurve | None:
        env = drift_envelope(x, fs, rpm, orders, dur, opts, spec=spec)
        return drift_curve(x, fs, rpm, orders, dur, opts, spec=spec, env=env)

    return Either(drift_of)


def _drop(job: Either | None) -> None:
    """Drop the queued drift search ``job`` if no thread has started it, else wait for it."""
    if job is not None:
        job.join(run=False)


def _drift_and_frames(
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
    already queued (:func:`_drift_search`)."""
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


def _or_halves_ramp(
    curve: SpeedCurve,
    halves: tuple[SpeedEstimate, SpeedEstimate] | None,
    tol: float,
    speed: SpeedResolution,
    dur: float,
    warnings: list[str],
) -> SpeedCurve:
    """The tracked ``curve``, or, when the analysis could not use it (more than
    ``MAX_LOST_FRACTION`` lost, mean confidence under ``MIN_TRACK_CONFIDENCE``, or a mean
    beyond ``HARMONIC_DISAGREEMENT`` of the given rpm) while the record's halves were both
    confidently estimated and differ, the halves' linear ramp (:func:`halves_ramp`)."""
    if not _halves_differ(halves, tol):
        return curve
    st = curve.stats(dur)
    given = speed.rpm_given
    why = ""
    if st["lost_fraction"] > MAX_LOST_FRACTION:
        why = f"the tracker lost {100 * st['lost_fraction']:.0f} % of the record"
    elif st["confidence"] < MIN_TRACK_CONFIDENCE:
        why = f"the tracker's confidence is {st['confidence']:.2f}"
    elif given is not None and abs(float(given) / st["mean_rpm"] - 1.0) > HARMONIC_DISAGREEMENT:
        why = f"the tracker's mean {st['mean_rpm']:.0f} rpm disagrees with the given rpm"
    if not why or halves is None:
        return curve
    ramp = halves_ramp(halves, dur, why)
    if ramp is None:
        return curve
    warnings.append(f"speed from the halves of the record ({why}): {ramp.method.split(':')[0]}")
    return ramp


def flat_profile(speed: SpeedResolution, dur: float, reason: str) -> SpeedResolution:
    """``speed`` with a flat ``speed_profile``: one speed over the record (no curve points)."""
    from bearingdiag.report.result import SpeedProfile, ValueSource

    rpm = float(speed.rpm)
    estimated = speed.rpm_source == ValueSource.ESTIMATED
    conf = speed.rpm_confidence if estimated else 1.0
    profile = SpeedProfile(
        min_rpm=rpm,
        max_rpm=rpm,
        mean_rpm=rpm,
        source=(SpeedSource.CONSTANT if estimated else SpeedSource.GIVEN).value,
        method=str(speed.rpm_estimate_note or "constant speed"),
        confidence=float(conf) if conf is not None else 0.0,
        lost_fraction=0.0,
        domain="time",
        reason=f"constant speed over {dur:.3g} s: {reason}",
        curve=None,
    )
    return replace(speed, speed_profile=profile)


__all__ = [
    "DriftEnvelope",
    "decimated_for_comb",
    "drift_curve",
    "drift_envelope",
    "flat_profile",
    "frame_check",
    "from_vibration",
    "halves_ramp",
    "halves_speeds",
    "speed_varies",
    "tracker_orders",
]
