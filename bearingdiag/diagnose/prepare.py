"""Stage 1 of :func:`~bearingdiag.diagnose.pipeline.analyze`: the recording made ready.

The samples in m/s² (or relative counts), their checks (length, finite), the constant shaft
speed checked against (or, absent, estimated from) the signal, and the record's span: whether
its length and sample rate carry the fault frequencies. Method: physics.md §4.5, §4.7.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from bearingdiag.bearing.geometry import Bearing
from bearingdiag.constants import MAX_POLE_PAIRS, SUPPLY_DEVIATION
from bearingdiag.diagnose.config import AnalysisConfig
from bearingdiag.diagnose.context import Context, Source
from bearingdiag.diagnose.speed_resolution import ShaftCandidate, SpeedResolution
from bearingdiag.errors import AnalysisError, ParameterError

if TYPE_CHECKING:
    from bearingdiag.dsp.speed_wander import SpeedWander


@dataclass
class Prepared:
    """The recording's samples ready for analysis (mean removed) and the warnings so far."""

    x: np.ndarray
    fs: float
    meta: dict[str, Any]
    warnings: list[str]
    #: why amplitudes are relative (unit unknown), or None for m/s²
    unit_warn: str | None
    src: str
    _spectrum: np.ndarray | None = field(default=None, repr=False, compare=False)

    @property
    def spectrum(self) -> np.ndarray:
        """``scipy.fft.rfft`` of :attr:`x`, computed once and shared by every stage that reads
        the whole record's spectrum (speed check, drift check, bands, band velocity; issue 16).
        Read-only: a stage that needs a modified spectrum copies it."""
        if self._spectrum is None:
            import scipy.fft as sfft

            spec = sfft.rfft(self.x)
            spec.flags.writeable = False
            self._spectrum = spec
        return self._spectrum

    @property
    def relative(self) -> bool:
        """True when the physical unit of the samples is unknown."""
        return self.unit_warn is not None

    @property
    def duration_s(self) -> float:
        """Length of the record (s)."""
        return self.x.size / self.fs


@dataclass(frozen=True)
class RecordSpan:
    """What the record's length and rate allow: the verdict, per-family statistics, the cage."""

    f_max_hz: float
    f_min_race_hz: float
    duration_s: float
    #: shorter than ``min_periods`` of the slowest race frequency: no verdict
    short: bool
    #: at least ``min_resolved_periods``: the SES resolves the fault lines
    resolved: bool
    test_cage: bool


def src(rec: Any) -> str:
    """The recording's name for messages."""
    return getattr(rec, "source", "") or "recording"


def to_ms2(rec: Any) -> tuple[np.ndarray, str | None]:
    """The samples in m/s², and a note when their physical unit is unknown (counts)."""
    from bearingdiag.io.recording import g_to_ms2

    unit = getattr(rec, "unit", "m/s^2")
    x = np.asarray(rec.x, dtype=np.float64)
    if unit == "g":
        return g_to_ms2(x), None
    if unit == "m/s^2":
        return x, None
    note = "samples are in counts (physical unit unknown): amplitudes, ISO zone and severity"
    return x, note + " are relative"


def prepare(recording: Any) -> Prepared:
    """The samples in m/s², checked (≥ 1024, finite, not constant) and with their mean removed."""
    meta = dict(getattr(recording, "meta", {}) or {})
    warnings: list[str] = list(meta.get("warnings", []))
    fs = float(recording.fs)
    x, unit_warn = to_ms2(recording)
    if unit_warn:
        warnings.append(unit_warn)
    if x.ndim != 1 or x.size < 1024:
        raise AnalysisError(f"{src(recording)}: recording too short ({x.size} samples)")
    # a finite sum has no NaN or Inf among its terms, and over n it is numpy's mean (the
    # same steps: one pass instead of two; issue 16); the exact test only when it is not
    with np.errstate(over="ignore", invalid="ignore"):
        total = np.add.reduce(x)
    if np.isfinite(total):
        mean = x.dtype.type(total / x.size)
    elif not np.all(np.isfinite(x)):
        raise AnalysisError(f"{src(recording)}: recording contains NaN or Inf")
    else:  # finite samples whose sum overflows
        mean = x.mean()
    if not np.any(x != x[0]):
        # a dead channel or a disconnected sensor: "no fault" would be a verdict on nothing
        unit = "counts" if unit_warn else "m/s²"
        raise AnalysisError(
            f"{src(recording)}: constant signal (every sample is {float(x[0]):g} {unit}): no "
            "vibration was recorded; check the sensor, its cable and the channel"
        )
    x = x - mean
    return Prepared(x, fs, meta, warnings, unit_warn, src(recording))


def rpm_search_min(fs: float, n: int) -> float:
    """The slowest speed a record can resolve: its 1x line ≥ 3 bins above DC (≥ 120 rpm)."""
    return max(120.0, 1.01 * 180.0 * fs / n)


def check_fs_for_any_speed(b: Bearing, fs: float, n: int, src: str, fs_per_fault: float) -> None:
    """With no speed given, refuse a sample rate too low for the bearing's fault frequencies
    at every speed the tacholess search could find (e.g. a time column in ms read as s)."""
    from bearingdiag.bearing.kinematics import characteristic_frequencies

    rpm_lo = rpm_search_min(fs, n)
    f = characteristic_frequencies(b, rpm_lo)
    f_max = max(float(f.bpfi_hz), float(f.bdf_hz), float(f.bpfo_hz))
    if fs < fs_per_fault * f_max:
        raise AnalysisError(
            f"{src}: sample rate too low: fs = {fs:g} Hz cannot carry {b.name}'s fault "
            f"frequencies at any speed from {rpm_lo:.0f} rpm (highest {f_max:.1f} Hz there; "
            f"needs fs ≥ {fs_per_fault * f_max:.0f} Hz); check the time column's unit or "
            "pass --fs"
        )


def _supply_comb(f_shaft_hz: float, orders: tuple[int, ...], mains_hz: tuple[float, ...]) -> bool:
    """Whether a comb at ``f_shaft_hz`` with lines at ``orders`` could be the mains' own: at the
    synchronous speed f/p of a p = 1…MAX_POLE_PAIRS pole-pair machine on a supply of
    ``mains_hz`` (``AnalysisConfig.mains_hz``, 50 and 60 Hz by default; within the supply's
    deviation), every found order a multiple of p (the supply's harmonics
    lie at k·f = k·p × f/p). A loaded induction motor runs below that speed by its slip, so such
    a comb that disagrees with the given speed by more than the tolerance is not taken for the
    shaft's; an order that is not a multiple of p (a 4-pole machine's 1× line) is the shaft's."""
    return any(
        abs(f_shaft_hz * p / f_line - 1.0) <= SUPPLY_DEVIATION and all(h % p == 0 for h in orders)
        for f_line in mains_hz
        for p in range(1, MAX_POLE_PAIRS + 1)
    )


#: a comb's harmonic h joins it within this many σ of h × the estimate
#: (:mod:`bearingdiag.dsp.speed_comb`): where the shaft frequency may lie about the estimate
CANDIDATE_SIGMAS = 3.0

#: the relative uncertainty (σ) a refined speed must have: what the analysis at a refined
#: speed assumes of it (the shaft-harmonic mask's n × 0.1 % and the slip bound's "speed fixed
#: by the comb", :func:`bearingdiag.diagnose.families.detect_families`,
#: :func:`bearingdiag.diagnose.joint_evidence._joint_evidence`; issue 14.3: "a speed refined
#: from the shaft comb to ~0.05 %"). A comb whose own lines (SpeedEstimate.uncertainty_hz)
#: leave the speed less certain does not replace the given one.
REFINED_SPEED_REL = 0.001


def shaft_candidates(
    est: Any,
    rpm_given: float | None,
    refined: bool,
    opts: AnalysisConfig,
    wander_rel: float = 0.0,
) -> tuple[ShaftCandidate, ...]:
    """The shaft speeds other than the analysed one that the record may turn at, each with
    how well the record knows it: the one decision of what the shaft comb may be at a speed
    the record did not confirm (issue 14.3; methods.md §2).

    None where the record fixed the speed (``refined``) or no speed was given (the comb's
    estimate is then the analysed speed). Otherwise the comb the speed check found and did not
    adopt — too imprecise to replace the stated speed (σ > :data:`REFINED_SPEED_REL`), too
    weak, too far off or at a mains synchronous speed — is still a discrete comb of the shaft
    (or of the supply): ``est.f_shaft_hz`` within 3 σ (``est.uncertainty_hz``, the Cramér–Rao
    σ of its lines, Birge-scaled; no narrower than a refined speed's), with the orders it was
    measured from. It is a candidate when

    - it is a comb: its 1× line or at least two harmonics (one line at h ≥ 2 is a line whose
      order is only assumed: on a simulated SKF 6205 inner fault the loaded bearing's BPFO
      line at 107.5 Hz, read as the 4th harmonic of 26.9 Hz, made the inner series at 6.03 of
      its orders undecidable);
    - it differs from the stated speed by more than its 3 σ (within them it is the stated
      speed's comb, already masked);
    - it places its harmonics better than the stated speed is trusted, 3 σ ≤
      ``speed_tolerance`` (1 %): a comb known to ±6 % covers every order from the 3rd on
      (review23 finding 1: right calls lost with the stated speed exact).

    With no comb line at all there is no shaft comb for a series to be mistaken for, and no
    candidate: the stated speed at ±``speed_tolerance`` made every family within 1 % of an
    integer order undecidable on records without a shaft line (the simulated NSK 6203 at
    1797 rpm, BPFI 4.947 and 2·BSF 3.988 orders: four right calls of the quick grid lost;
    validation.md).

    ``wander_rel``: the speed's half-range δ within the record about the comb's mean
    (:func:`bearingdiag.dsp.speed_wander.speed_wander`). A speed that wanders by ±δ spreads
    the shaft-synchronous lines of order n over n·f·(1 ± δ) (a rub's or looseness' envelope
    comb as much as the shaft harmonics), while the mean's σ is that of a stationary tone and
    the shaft mask assumes n × 0.1 % (refined) or n × 0.3 %. Beyond the refined speed's
    0.1 %, the comb is a candidate of half-width max(3 σ, δ·f) even where it is the analysed
    speed (refined, or estimated with no speed given) or the stated one: a series the wander's
    spread covers is as undecidable as one on an unconfirmed comb (issue 14.3/14.4; methods.md
    §2, "The speed's wander within the record")."""
    used = tuple(est.harmonics_used) if est is not None else ()
    # a comb is its 1x line or at least two of its harmonics: one line at h >= 2 is a line
    # whose order is only assumed (a loaded bearing's BPFO line read as a 4th shaft harmonic)
    if not (
        est is not None
        and est.f_shaft_hz > 0
        and (1 in used or len(used) >= 2)
        and np.isfinite(est.uncertainty_hz)
    ):
        return ()
    f_hz, sigma = float(est.f_shaft_hz), float(est.uncertainty_hz)
    orders = tuple(int(h) for h in used)
    wanders = wander_rel > REFINED_SPEED_REL
    # the comb's lines join within 3 σ (methods.md §2), and no speed is known better than a
    # refined one; a wander spreads its lines wider than that
    placed = max(CANDIDATE_SIGMAS * sigma, REFINED_SPEED_REL * f_hz)
    half = max(placed, wander_rel * f_hz)
    if refined or rpm_given is None:
        # the analysed speed is the comb's: a candidate only for the width its wander adds
        return (ShaftCandidate(f_hz, half, sigma, orders),) if wanders else ()
    differs = abs(f_hz - float(rpm_given) / 60.0) > half
    # a comb that places its harmonics no better than the stated speed is trusted
    # (±speed_tolerance) says nothing about which lines are integer orders
    informative = placed <= opts.speed_tolerance * f_hz
    if (differs or wanders) and informative:
        return (ShaftCandidate(f_hz, half, sigma, orders),)
    return ()


def resolve_speed(
    x: np.ndarray,
    fs: float,
    ctx: Context,
    opts: AnalysisConfig,
    warnings: list[str],
    spec: np.ndarray | None = None,
) -> SpeedResolution:
    """The nominal speed of the context, checked against (or, if absent, taken from) the signal.

    A nominal speed within ``speed_refine_max`` of a shaft-line comb of confidence ≥
    ``speed_confidence_refine`` is refined to it (physics.md §4.5, §4.7; a warning beyond
    ``speed_tolerance``); a weak comb is never shown as a speed. ``spec``:
    ``scipy.fft.rfft(x)`` if the caller has it (only read; used when the whole record is
    searched).
    """
    from bearingdiag.dsp.speed import estimate_shaft_speed

    rpm, source = ctx.rpm, ctx.rpm_source
    est = None
    # A constant speed is resolved to ~0.01 % by 2^19 samples (10 s at 50 kHz) with peak
    # interpolation; longer records only cost memory.
    if x.size > opts.segment_max_samples:
        x, spec = x[: opts.segment_max_samples], None
    # the slowest speed a record can resolve: its 1x line ≥ 3 bins above DC
    rpm_min = rpm_search_min(fs, x.size)
    try:
        if rpm is not None:
            est = estimate_shaft_speed(x, fs, rpm_nominal=rpm, spectrum=spec)
        elif rpm_min < opts.speed_search_max_rpm:
            rng = (rpm_min, opts.speed_search_max_rpm)
            est = estimate_shaft_speed(x, fs, rpm_range=rng, spectrum=spec)
    except ParameterError:
        est = None
    conf = None if est is None else float(est.confidence)
    note = None
    c_min = opts.speed_confidence_min
    confident = est is not None and est.f_shaft_hz > 0 and est.confidence >= c_min
    if est is None or not est.f_shaft_hz > 0:
        note = "no shaft line found in the signal"
    elif not confident:
        # a weak comb's peak is anywhere: never shown as a speed that means something
        note = f"shaft-line comb too weak: confidence {est.confidence:.2f} < {c_min}"
    if rpm is None:
        if not confident:
            raise AnalysisError(
                f"no shaft speed given and could not estimate the speed from the signal ({note}): "
                "pass --rpm"
            )
        warnings.append(
            f"shaft speed estimated from the signal: {est.rpm:.1f} rpm "
            f"(confidence {est.confidence:.2f}); pass --rpm to override"
        )
        out = SpeedResolution(est.rpm, Source.ESTIMATED, rpm_estimated=est.rpm, rpm_confidence=conf)
        return _with_candidates(out, est, opts, record_wander(x, fs, est, spec, warnings))
    out = SpeedResolution(
        float(rpm), source, rpm_given=rpm, rpm_confidence=conf, rpm_estimate_note=note
    )
    if not confident:
        warnings.append(
            f"speed check: could not estimate the speed from the signal "
            f"({note}); the {source} {rpm:g} rpm is not checked"
        )
        return _with_candidates(out, est, opts)
    dis = est.rpm / rpm - 1.0
    out = replace(out, rpm_estimated=est.rpm, rpm_disagreement_pct=100 * dis)
    # a comb at a mains synchronous speed beyond the tolerance is ambiguous: the supply's lines
    # beside an induction motor turning at its slip below it (the given speed right), or a
    # drive set to it (the given speed wrong). Nothing in the comb tells them apart, and a
    # drive's set-point is rarely stated 1-5 % off while a motor's nameplate often is: the
    # given speed is kept (review22 finding 3: a 2-pole 60 Hz motor at 3540 rpm with the
    # supply's lines and no shaft comb lost its right inner call when refined to 3600 rpm)
    supply = abs(dis) > opts.speed_tolerance and _supply_comb(
        est.f_shaft_hz, est.harmonics_used, opts.mains_hz
    )
    # the refined speed is one the record fixes to the precision the analysis then assumes
    precise = est.uncertainty_hz <= REFINED_SPEED_REL * est.f_shaft_hz
    refine = (
        est.confidence >= opts.speed_confidence_refine
        and precise
        and (abs(dis) <= opts.speed_tolerance or (abs(dis) <= opts.speed_refine_max and not supply))
    )
    if abs(dis) > opts.speed_tolerance:
        said = "analysed at the signal's speed" if refine else f"analysed at the {source} speed"
        if not precise and est.confidence >= opts.speed_confidence_refine:
            rel = 100 * est.uncertainty_hz / est.f_shaft_hz
            said += (
                f" (its lines fix the speed only to ±{rel:.2f} %, σ; a refined speed must be "
                f"known to {100 * REFINED_SPEED_REL:.1f} %)"
            )
        if not refine and supply:
            said += " (the comb sits at a mains synchronous speed: it may be the supply's lines)"
        warnings.append(
            f"speed check: {source} rpm {rpm:g} but the signal's shaft line says "
            f"{est.rpm:.1f} rpm ({100 * dis:+.2f} %, confidence {est.confidence:.2f}); {said}"
        )
    if refine:
        # the nominal value refined with the signal's line (physics.md §4.5, §4.7): within a
        # motor's slip of the given value, a confident comb measures what the given one names
        out = replace(out, rpm=est.rpm, rpm_refined=True)
    wander = record_wander(x, fs, est, spec, warnings)
    return _with_candidates(out, est, opts, wander, curve=_curve_agrees(wander, est, rpm, opts))


def _curve_agrees(wander: SpeedWander | None, est: Any, rpm: float, opts: AnalysisConfig) -> bool:
    """Whether the wander's phase curve may carry an analysis at the stated ``rpm``: its own
    mean (the shaft's revolutions over the record) within ``speed_tolerance`` of it. The curve
    is decided on the curve, not on the comb's peak: a wander smears the comb, lowering its
    confidence and moving its peak (review24 finding 9: a ±0.7 % wander about 3000 rpm put
    the peak at 2990.9, 1.09 % from a stated 3024, and a ±0.8 % one dropped a comb to
    confidence 0.48, while their harmonics agreed on the wander at r 1.00 — the curve's
    confidence, ``SpeedWander.agreed_rel``). A curve farther off is a speed the record does
    not confirm at the stated one, and only widens the candidate's mask (finding 8: a stated
    1761 rpm and a curve about 1797)."""
    if wander is None or wander.speed_rel.size == 0:
        return False
    curve_rpm = float(est.rpm) * float(np.mean(wander.speed_rel))
    return abs(curve_rpm / float(rpm) - 1.0) <= opts.speed_tolerance


def _with_candidates(
    out: SpeedResolution,
    est: Any,
    opts: AnalysisConfig,
    wander: SpeedWander | None = None,
    *,
    curve: bool = True,
) -> SpeedResolution:
    """``out`` with its :func:`shaft_candidates` for the detection stage and the record's
    ``wander`` (:func:`record_wander`), which widens the candidate comb's mask in any case and
    goes to the speed stage (whose curve it may become) only where ``curve``
    (:func:`_curve_agrees`): a curve far from the stated speed would adopt an unconfirmed speed
    by the back door (review24 finding 8: a stated 1761 rpm analysed on a 1797-rpm curve)."""
    rel = 0.0 if wander is None else float(wander.agreed_rel)
    cands = shaft_candidates(est, out.rpm_given, out.rpm_refined, opts, rel)
    return replace(out, shaft_candidates=cands, wander=wander if curve else None)


def record_wander(
    x: np.ndarray, fs: float, est: Any, spec: np.ndarray | None, warnings: list[str]
) -> SpeedWander | None:
    """The speed's wander within the record about the confident comb ``est``
    (:class:`~bearingdiag.dsp.speed_wander.SpeedWander`), or None when not measured or not
    beyond a refined speed's :data:`REFINED_SPEED_REL` (a warning then says it). ``spec``:
    ``scipy.fft.rfft(x)`` if the caller has it (only read)."""
    import scipy.fft as sfft

    from bearingdiag.dsp.speed_wander import speed_wander

    if est is None or not est.f_shaft_hz > 0:
        return None
    spec = sfft.rfft(x) if spec is None else spec
    w = speed_wander(spec, x.size, fs, est.f_shaft_hz, est.harmonics_used, est.prominence_db)
    # only what the two harmonics agree on counts (SpeedWander.agreed_rel): a fault's own
    # sidebands beside the harmonics correlate their phases at a constant speed too
    if w is None or w.agreed_rel <= REFINED_SPEED_REL:
        return None
    warnings.append(
        f"speed wanders by ±{100 * w.agreed_rel:.2f} % within the record about "
        f"{est.rpm:.1f} rpm (shaft orders {w.orders[0]} and {w.orders[1]}, correlation "
        f"{w.correlation:.2f}): a series within that spread of the shaft harmonics is "
        "undecidable"
    )
    return w


def record_span(prep: Prepared, fr: Any, sdec: Any, opts: AnalysisConfig) -> RecordSpan:
    """Refuse a rate too low for the fault frequencies; say what the record's length allows.

    ``fr`` holds the corrected frequencies (``bpfo_hz`` …); ``sdec`` the order-domain speed
    decision or None. A snapshot too short for a verdict still gets its indicators, ISO zone,
    kurtosis and, if the SES resolves the fault lines, the per-family statistics.
    """
    warnings = prep.warnings
    f_max = max(float(fr.bpfi_hz), float(fr.bdf_hz), float(fr.bpfo_hz))
    if sdec is not None and sdec.order_domain:  # bands and rate checks at the highest speed
        f_max *= sdec.stats["max_rpm"] / sdec.stats["mean_rpm"]
    f_min_race = min(float(fr.bpfo_hz), float(fr.bpfi_hz), float(fr.bdf_hz))
    need_fs = opts.fs_per_fault * f_max
    if prep.fs < need_fs:
        raise AnalysisError(
            f"{prep.src}: sample rate too low: fs = {prep.fs:g} Hz is below the "
            f"{need_fs:.0f} Hz the fault frequencies need (3 harmonics and ±3 sidebands of "
            f"{f_max:.1f} Hz, twice)"
        )
    dur = prep.duration_s
    min_periods = opts.min_periods
    short = dur < min_periods / f_min_race
    resolved = dur >= opts.min_resolved_periods / f_min_race
    if short:
        warnings.append(
            f"short record: {dur:.3g} s is shorter than {min_periods} periods of the slowest "
            f"fault frequency ({f_min_race:.1f} Hz → {min_periods / f_min_race:.2f} s): no "
            "verdict (fault 'unknown'); indicators, ISO zone and kurtosis are given"
            + (
                ", and the per-family statistics for information only"
                if resolved
                else f"; fewer than {opts.min_resolved_periods} periods: no per-family statistics"
            )
        )
    test_cage = dur >= min_periods / float(fr.ftf_hz)
    if not test_cage and not short:
        warnings.append(
            f"record ({dur:.2f} s) shorter than {min_periods} cage periods: cage family not tested"
        )
    return RecordSpan(f_max, f_min_race, dur, short, resolved, test_cage)
