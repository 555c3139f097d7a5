"""The order-domain branch of the analysis: which speed curve, whether the speed varies enough to
need it, and the squared envelope order spectra the detector then reads with orders for Hz.

The detector (:mod:`bearingdiag.diagnose.detect`) is axis-agnostic: given a spectrum whose axis is
in orders and a shaft frequency of 1 order, it applies the same statistic as at constant speed.
Method: physics.md §4.7 (Fyfe & Munck 1997; Borghesani et al. 2013; Randall & Antoni 2011).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from bearingdiag.diagnose.speed_limits import (
    MAX_LOST_FRACTION,
    MIN_REVOLUTIONS,
    MIN_TRACK_CONFIDENCE,
    SMEAR_BINS,
)
from bearingdiag.dsp.speed import SpeedCurve, SpeedSource
from bearingdiag.errors import ParameterError

if TYPE_CHECKING:
    from bearingdiag.diagnose.config import AnalysisConfig
    from bearingdiag.diagnose.speed_resolution import SpeedResolution

#: the speed may not change by more than this fraction within one revolution: the fault
#: impulses' spacing would then change within a period and no order line forms
MAX_CHANGE_PER_REV = 0.05


@dataclass(frozen=True)
class SpeedOptions:
    """The speed inputs of one analysis (``analyze(rpm_profile=, tacho_ppr=, tacholess=)``)
    beside the analysis configuration they run under.

    The settings the speed stage shares with the rest of the analysis (the speed tolerance,
    the segment length, the demodulation floor ``min_band_factor``) are read from ``config``,
    never copied: one configuration object (issue 13), so ``--config`` reaches the drift check
    as it reaches the bands.
    """

    config: AnalysisConfig
    rpm_profile: SpeedCurve | None = None
    tacho_ppr: int = 1
    tacholess: str = "auto"

    @property
    def speed_tolerance(self) -> float:
        """A given speed and the signal's may differ by this share before a warning."""
        return self.config.speed_tolerance

    @property
    def segment_max_samples(self) -> int:
        """The longest stretch of the record the spectral stages read (samples)."""
        return self.config.segment_max_samples

    @property
    def min_band_factor(self) -> float:
        """Demodulation floor: this multiple of the highest fault frequency."""
        return self.config.min_band_factor


@dataclass(frozen=True)
class SpeedDecision:
    """The speed curve the analysis uses, whether it runs in orders, and why.

    Attributes
    ----------
    curve : SpeedCurve
    order_domain : bool
    reason : str
    stats : dict
        min/max/mean rpm, confidence, lost fraction over the record.
    usable : bool
        False when the speed curve cannot support a diagnosis (verdict "unknown").
    """

    curve: SpeedCurve
    order_domain: bool
    reason: str
    stats: dict[str, float]
    usable: bool = True

    def profile(self) -> Any:
        """``operating.speed_profile`` of the result."""
        from bearingdiag.report.result import SpeedCurvePoints, SpeedProfile

        c = curve_doc(self.curve, self.stats.get("duration_s"))
        return SpeedProfile(
            min_rpm=self.stats["min_rpm"],
            max_rpm=self.stats["max_rpm"],
            mean_rpm=self.stats["mean_rpm"],
            source=self.curve.source.value,
            method=self.curve.method,
            confidence=self.stats["confidence"],
            lost_fraction=self.stats["lost_fraction"],
            domain="order" if self.order_domain else "time",
            reason=self.reason,
            curve=SpeedCurvePoints(**{k: tuple(v) for k, v in c.items()}),
        )


def curve_doc(curve: SpeedCurve, duration_s: float | None = None, n_max: int = 400) -> dict:
    """The speed curve for the JSON result and the figures (at most ``n_max`` points)."""
    t = curve.time_s
    if duration_s is not None:
        t = t[(t >= 0) & (t <= duration_s)] if np.any((t >= 0) & (t <= duration_s)) else t
    if t.size > n_max:
        t = np.linspace(t[0], t[-1], n_max)
    return {
        "time_s": [round(float(v), 6) for v in t],
        "rpm": [round(float(v), 4) for v in curve.rpm_at(t)],
        "confidence": [round(float(v), 3) for v in np.interp(t, curve.time_s, curve.confidence)],
        "lost": [bool(v > 0.5) for v in np.interp(t, curve.time_s, curve.lost.astype(float))],
    }


def curve_from_doc(doc: dict[str, Any]) -> SpeedCurve:
    """The inverse of :func:`curve_doc` (for the figures)."""
    c = doc["curve"]
    return SpeedCurve(
        np.asarray(c["time_s"]), np.asarray(c["rpm"]), SpeedSource(doc["source"]),
        np.asarray(c["confidence"]), np.asarray(c["lost"], dtype=bool), doc.get("method", ""),
    )  # fmt: skip


@dataclass(frozen=True)
class OrderMap:
    """Squared-envelope spectrogram re-read on an order axis, frame by frame.

    Attributes
    ----------
    time_s, rpm : ndarray, shape (F,)
        Frame centres and the shaft speed there.
    order : ndarray, shape (O,)
    level_db : ndarray, shape (F, O)
        Squared envelope spectrum level (dB re its median) at o·f_shaft(t).
    """

    time_s: np.ndarray
    rpm: np.ndarray
    order: np.ndarray
    level_db: np.ndarray


def order_map(
    x: np.ndarray,
    fs: float,
    curve: SpeedCurve,
    band_hz: tuple[float, float],
    max_order: float,
    frame_s: float = 0.5,
) -> OrderMap:
    """rpm–order map: STFT of the band's squared envelope, each frame read at o·f_s(t)
    (the MATLAB ``rpmordermap`` idea; fault orders appear as vertical lines)."""
    from scipy.signal import stft

    from bearingdiag.dsp.envelope import _analytic_band_from_rfft

    n = x.size
    spec = np.fft.rfft(x - np.mean(x))
    z, fs_z, _ = _analytic_band_from_rfft(spec, n, fs, band_hz, True)
    e = z.real**2 + z.imag**2
    nper = max(64, min(e.size // 4, round(frame_s * fs_z)))
    f, t, zz = stft(e - e.mean(), fs_z, nperseg=nper, noverlap=nper * 3 // 4, nfft=4 * nper)
    mag = np.abs(zz)
    rpm = curve.rpm_at(t)
    orders = np.linspace(0.0, max_order, 600)
    lvl = np.empty((t.size, orders.size))
    for i in range(t.size):
        lvl[i] = np.interp(orders * rpm[i] / 60.0, f, mag[:, i])
    ref = np.median(lvl[:, orders > 0.5]) if np.any(orders > 0.5) else 1.0
    return OrderMap(t, rpm, orders, 20 * np.log10(lvl / max(ref, 1e-300) + 1e-12))


def curve_from_meta(meta: dict[str, Any]) -> SpeedCurve | None:
    """A speed profile a sidecar gives (``rpm_profile: {time_s: [...], rpm: [...]}``)."""
    prof = meta.get("rpm_profile")
    if prof is None:
        return None
    if isinstance(prof, SpeedCurve):
        return prof
    try:
        t = np.asarray(prof["time_s"], dtype=float)
        r = np.asarray(prof["rpm"], dtype=float)
        return SpeedCurve(t, r, SpeedSource.PROFILE, 1.0, False, "sidecar rpm_profile")
    except (KeyError, TypeError, ValueError) as exc:
        raise ParameterError(
            f"sidecar rpm_profile must hold time_s and rpm lists ({exc})"
        ) from None


def decide_speed(
    curve: SpeedCurve,
    duration_s: float,
    highest_line_order: float,
    slowest_race_order: float,
) -> SpeedDecision:
    """Order domain when the speed varies by more than the SES line width allows.

    Parameters
    ----------
    curve : SpeedCurve
    duration_s : float
        Record length T (s); the SES bin is 1/T.
    highest_line_order : float
        Order of the highest line the detector reads (3 × the highest fault order).
    slowest_race_order : float
        The slowest race/ball fault order (the rule needs 20 of its periods).

    Notes
    -----
    At constant speed the line of order o sits at o·f̄; a speed spread Δf over the record
    smears it over o·Δf·T bins. Above ``SMEAR_BINS`` (2) bins at the highest harmonic read the
    time-domain SES loses its lines and the analysis moves to orders.
    """
    st = curve.stats(duration_s)
    mean_hz = st["mean_rpm"] / 60.0
    spread_hz = (st["max_rpm"] - st["min_rpm"]) / 60.0
    smear = highest_line_order * spread_hz * duration_s
    n_rev = mean_hz * duration_s
    usable, reason = True, ""
    if smear <= SMEAR_BINS:
        return SpeedDecision(
            curve, False, f"speed spread smears the highest line over {smear:.2f} bins", st
        )
    reason = (
        f"speed {st['min_rpm']:.0f}–{st['max_rpm']:.0f} rpm smears the highest line over "
        f"{smear:.0f} bins: order domain"
    )
    if curve.source in (SpeedSource.TACHOLESS, SpeedSource.TACHO):
        if st["lost_fraction"] > MAX_LOST_FRACTION:
            usable = False
            reason = (
                f"speed not trackable: {100 * st['lost_fraction']:.0f} % of the record lost "
                f"({curve.source.value})"
            )
        elif curve.source == SpeedSource.TACHOLESS and st["confidence"] < MIN_TRACK_CONFIDENCE:
            usable = False
            reason = f"speed not trackable: tracker confidence {st['confidence']:.2f}"
    if usable and n_rev * slowest_race_order < MIN_REVOLUTIONS:
        usable = False
        reason = (
            f"too few shaft revolutions ({n_rev:.1f}) for {MIN_REVOLUTIONS:.0f} periods of the "
            f"slowest fault order ({slowest_race_order:.2f})"
        )
    if usable:
        rate = _max_change_per_rev(curve, duration_s)
        if rate > MAX_CHANGE_PER_REV:
            usable = False
            reason = (
                f"speed varies too fast: {100 * rate:.1f} % within one revolution "
                f"(> {100 * MAX_CHANGE_PER_REV:.0f} %)"
            )
    return SpeedDecision(curve, True, reason, st, usable)


def _max_change_per_rev(curve: SpeedCurve, duration_s: float) -> float:
    """The largest Δf/f within one revolution (1/f seconds) where the speed is known: a lost
    stretch's speed, or one measured with less confidence than a tracked curve needs
    (``MIN_TRACK_CONFIDENCE``), is a guess (their share of the record has its own limits),
    and the seam between a guess and a measured speed is no speed change of the shaft."""
    t = np.linspace(0.0, duration_s, 4001)
    f = curve.rpm_at(t) / 60.0
    # the change over the next revolution itself (not the slope at a point: a tracked curve's
    # sub-percent steps between estimates are no change within a revolution)
    rate = np.abs(curve.rpm_at(t + 1.0 / f) / 60.0 - f) / f
    guess = (np.interp(t, curve.time_s, curve.lost.astype(float)) > 0.0) | (
        np.interp(t, curve.time_s, curve.confidence) < MIN_TRACK_CONFIDENCE
    )
    if guess.any():
        guess[1:] |= guess[:-1]
        guess[:-1] |= guess[1:]
        rate = rate[~guess]
    return float(np.max(rate)) if rate.size else 0.0


def order_band(
    band: Any,
    spec: np.ndarray,
    n: int,
    fs: float,
    curve: SpeedCurve,
    max_order: float,
    whiten: bool,
) -> Any:
    """A candidate band re-expressed as a squared envelope **order** spectrum.

    The band (Hz, fixed resonance) is demodulated from the record's rfft ``spec`` exactly as
    the constant-speed SES is, its squared envelope resampled to uniform shaft angle, and
    transformed: the returned Band's ``alpha_hz``/``resolution_hz`` hold orders / the order
    resolution 1/n_rev (so the detector, given shaft frequency 1, reads orders).

    ``whiten`` demodulates the cepstrally pre-whitened spectrum; the callers
    (``families.band_stage``, ``streaming``) pass it for the ``cpw`` band only, so the
    ``kurtogram-cpw`` band, chosen on the whitened spectrum and read whitened at constant speed,
    is read raw in orders. Session 17 kept that because whitened, a slow 3 % parabolic drift's
    ball fault was called "outer" in 2 of 2 seeds against 1 of 2 raw (in session 23 both
    readings find it in 2 of 2, every drift table identical). Session 23 found what
    the raw reading costs (docs/methods.md §2a, "Which spectrum a band is read from"): below
    the demodulation floor a healthy loaded bearing's varying-compliance lines dominate the raw
    band, and the order spectrum of review 22's healthy 2 % ramp holds an FTF series there that
    is called "ball" (read whitened: "none"; ``tests/test_order_domain_healthy_drift.py``, a
    strict xfail until the callers pass ``whiten=True`` for it too).
    """
    from bearingdiag.dsp.envelope import _analytic_band_from_rfft
    from bearingdiag.dsp.order import squared_envelope_order_spectrum

    lo = max(band.center_hz - band.bandwidth_hz / 2, 0.0)
    hi = min(band.center_hz + band.bandwidth_hz / 2, fs / 2)
    sp = spec
    if whiten:
        from bearingdiag.diagnose.bands import whiten as _whiten

        sp = _whiten(spec)
    z, fs_z, _ = _analytic_band_from_rfft(sp, n, fs, (lo, hi), True, dtype=np.complex64)
    del sp
    t = np.arange(z.size) / fs_z
    ang = curve.shaft_angle_rev(t)
    os_ = squared_envelope_order_spectrum(z, fs_z, ang, max_order=max_order)
    return replace(
        band,
        alpha_hz=os_.order,
        amplitude=os_.amplitude,
        dc=os_.dc,
        resolution_hz=os_.resolution_order,
    )


def to_hz(ev: Any, shaft_hz: float) -> Any:
    """Evidence read in orders, expressed in Hz at the mean shaft speed (the JSON's ``_hz``
    fields); the orders themselves go to ``diagnosis.order_domain``."""

    def h(v):
        return None if v is None else v * shaft_hz

    def ht(t):
        return replace(t, expected_hz=h(t.expected_hz), found_hz=h(t.found_hz))

    return replace(
        ev,
        expected_hz=h(ev.expected_hz),
        found_hz=h(ev.found_hz),
        harmonics=tuple(ht(t) for t in ev.harmonics),
        sidebands=tuple(ht(t) for t in ev.sidebands),
    )


def orders_doc(evidence: list[Any]) -> tuple[Any, ...]:
    """Per family: expected and found order (multiples of the shaft speed)."""
    from bearingdiag.report.result import FamilyOrder

    return tuple(FamilyOrder(e.fault, e.expected_hz, e.found_hz, e.detected) for e in evidence)


@dataclass(frozen=True)
class FaultOrders:
    """A bearing's kinematic fault frequencies as orders (multiples of the shaft speed), the
    unit of the speed path's searches (physics.md §2.1, at zero slip)."""

    bpfo_orders: float
    bpfi_orders: float
    #: ball defect frequency 2·BSF
    bdf_orders: float
    ftf_orders: float

    @property
    def fastest_orders(self) -> float:
        """The highest of the race and ball families' fundamentals (BPFO, BPFI, BDF)."""
        return max(self.bpfo_orders, self.bpfi_orders, self.bdf_orders)

    @property
    def slowest_orders(self) -> float:
        """The lowest of the race and ball families' fundamentals (BPFO, BPFI, BDF)."""
        return min(self.bpfo_orders, self.bpfi_orders, self.bdf_orders)


def _bearing_orders(bearing: Any) -> FaultOrders:
    from bearingdiag.bearing.kinematics import characteristic_frequencies

    fr = characteristic_frequencies(bearing, 60.0)  # 1 rev/s: frequencies are orders
    return FaultOrders(
        bpfo_orders=float(fr.bpfo_hz),
        bpfi_orders=float(fr.bpfi_hz),
        bdf_orders=float(fr.bdf_hz),
        ftf_orders=float(fr.ftf_hz),
    )


def _wander_curve(speed: SpeedResolution, opts: SpeedOptions) -> SpeedCurve | None:
    """The speed curve of the record's wander (:attr:`SpeedResolution.wander`, the phase of
    two shaft harmonics; methods.md §2a), or None: the curve of a speed the record shows
    wandering beyond a refined speed's 0.1 % about its comb's mean, where the speed is left
    to the vibration (``tacholess`` "auto"). The tracker's 0.5-s frames resolve a 30 Hz shaft
    to 7 %, a wander of 0.3–0.7 % not at all (on a 2-s record it followed a constant 1765
    rpm for a shaft wandering ±0.3 % about 1799 rpm), while the shaft lines' phase follows it
    to ~0.05 %. :func:`decide_speed` then says whether it smears the lines read."""
    # the speed stage sets ``wander`` only where the harmonics agree on one beyond 0.1 % and
    # its curve agrees with the stated speed (prepare.record_wander, prepare._curve_agrees)
    w = speed.wander
    if w is None or opts.tacholess != "auto" or speed.rpm_estimated is None:
        return None
    return w.curve(float(speed.rpm_estimated) / 60.0)


def resolve(
    recording: Any,
    x: np.ndarray,
    fs: float,
    rpm: float | None,
    meta: dict[str, Any],
    bearing: Any,
    opts: SpeedOptions,
    warnings: list[str],
    constant: Any,
    *,
    spec: np.ndarray | None = None,
) -> tuple[SpeedResolution, SpeedDecision | None]:
    """The speed of the analysis: a tacho channel, a given profile (option or sidecar), or the
    constant-speed resolution (``constant()``, the pipeline's) followed by a check that the speed
    did not vary — tracked from the vibration when it did. ``spec``: ``scipy.fft.rfft(x)`` if
    the caller has it (only read).

    Returns the speed part of ``operating`` (with ``speed_profile``) and the decision
    (None when the record is analysed at one constant speed as before).
    """
    from bearingdiag.diagnose.speed_resolution import SpeedResolution
    from bearingdiag.dsp.tacho import tacho_speed_curve

    dur = x.size / fs
    orders = _bearing_orders(bearing)
    hi_order = 3 * orders.fastest_orders
    slow_order = orders.slowest_orders
    curve: SpeedCurve | None = None
    tacho = getattr(recording, "tacho", None)
    if tacho is not None:
        curve = tacho_speed_curve(tacho, fs, ppr=opts.tacho_ppr)
    elif opts.rpm_profile is not None:
        curve = opts.rpm_profile
    else:
        curve = curve_from_meta(meta)
    if curve is not None:
        st = curve.stats(dur)
        from bearingdiag.report.result import ValueSource

        # the mean speed's source: a tacho channel is the file, an option given, a sidecar's
        src = (
            ValueSource.FILE
            if curve.source == SpeedSource.TACHO
            else ValueSource.GIVEN
            if opts.rpm_profile is not None
            else ValueSource.SIDECAR
        )
        speed = SpeedResolution(
            st["mean_rpm"], src, rpm_given=rpm,
            rpm_estimate_note=f"mean of the {curve.source.value} speed curve",
        )  # fmt: skip
        if rpm is not None:
            dis = rpm / st["mean_rpm"] - 1.0
            speed = replace(speed, rpm_disagreement_pct=100 * dis)
            if abs(dis) > opts.speed_tolerance:
                warnings.append(
                    f"speed check: given rpm {rpm:g} but the {curve.source.value} speed curve "
                    f"averages {st['mean_rpm']:.1f} rpm ({st['min_rpm']:.0f}–"
                    f"{st['max_rpm']:.0f}); the curve is used"
                )
    else:
        from bearingdiag.diagnose.speed_vibration import from_vibration

        speed = constant()
        curve = _wander_curve(speed, opts)
        if curve is None:
            speed, curve = from_vibration(
                x, fs, speed, orders, dur, hi_order, opts, warnings, spec=spec
            )
        else:
            from bearingdiag.report.result import ValueSource

            # as a tracked curve's: the mean alone was refined, the lines read along the curve
            # are only as sharp as the curve (its ends extrapolated), so no line counts as a
            # non-integer order by the refined mask's 0.1 % (K_adi1800w5s2: "inner" from the
            # shaft orders' smear at the ends; "none" unrefined, and with the true curve)
            speed = replace(
                speed,
                rpm=curve.stats(dur)["mean_rpm"],
                rpm_source=ValueSource.ESTIMATED,
                rpm_refined=False,
                rpm_estimate_note="mean of the speed curve from the shaft harmonics' phase",
            )
        if curve is None:
            return speed, None
    dec = decide_speed(curve, dur, hi_order, slow_order)
    dec.stats["duration_s"] = dur
    if dec.order_domain and not dec.usable:
        warnings.append(f"{dec.reason}: verdict unknown")
    elif dec.order_domain:
        warnings.append(
            f"speed varies ({dec.stats['min_rpm']:.0f}–{dec.stats['max_rpm']:.0f} rpm, "
            f"{curve.source.value}): analysed in the order domain"
        )
    return replace(speed, speed_profile=dec.profile()), dec


__all__ = [
    "OrderMap",
    "SpeedDecision",
    "SpeedOptions",
    "curve_doc",
    "curve_from_doc",
    "curve_from_meta",
    "decide_speed",
    "order_band",
    "order_map",
    "orders_doc",
    "resolve",
    "to_hz",
]
