"""The speed from the vibration when no tacho and no profile is given (issue 15): does the
constant-speed record's speed vary? The shaft comb of the record's halves
(:func:`speed_varies`), then the drift of the envelope lines (:func:`drift_curve`); the
tacholess ridge tracker when the halves disagree; otherwise a flat ``speed_profile``.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from bearingdiag.diagnose.speed_drift_search import (
    DRIFT_GAIN_DB,
    DriftEnvelope,
    drift_and_frames,
    drift_curve,
    drift_envelope,
    drift_search,
    drop_search,
    frame_check,
    tracker_orders,
)
from bearingdiag.diagnose.speed_limits import (
    MAX_LOST_FRACTION,
    MIN_TRACK_CONFIDENCE,
    SMEAR_BINS,
)
from bearingdiag.dsp.speed import SpeedCurve, SpeedSource
from bearingdiag.dsp.speed_given import GIVEN_BAND
from bearingdiag.errors import ParameterError

if TYPE_CHECKING:
    from bearingdiag.diagnose.order_domain import FaultOrders, SpeedOptions
    from bearingdiag.diagnose.speed_resolution import SpeedResolution
    from bearingdiag.dsp.speed_comb import SpeedEstimate

#: a tracked curve whose mean differs from the given rpm by more than this is not used
#: (halfway, in ratio, between the same speed and its nearest harmonic relative 3/2 or 2/3;
#: the band the tracker confines a disagreeing ridge to, given the rpm)
HARMONIC_DISAGREEMENT = GIVEN_BAND
#: both halves' comb estimates must reach this confidence for their difference to count (the
#: level at which ``check_speed`` trusts an estimate)
HALVES_CONFIDENCE = 0.3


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
        early = drift_search(x, fs, r0, orders, dur, opts, spec)
        try:
            dec = decimated_for_comb(x, fs, r0, spec=spec)
            halves = halves_speeds(x, fs, r0, decimated=dec)
        except BaseException:
            drop_search(early)
            raise
        if not _halves_differ(halves, tol):
            drift, check = drift_and_frames(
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
        drop_search(early)  # the halves differ: its value is not read (a no-op once it was read)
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
    "DRIFT_GAIN_DB",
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
