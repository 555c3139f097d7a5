"""The resolved shaft speed, typed, as it passes from the speed stage to the result (issue 13,
issue 15): the speed the analysis uses and how it was reached."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from bearingdiag.report.result import SpeedProfile, ValueSource

if TYPE_CHECKING:
    from bearingdiag.dsp.speed_wander import SpeedWander


@dataclass(frozen=True)
class ShaftCandidate:
    """A shaft speed the record may turn at besides the one the analysis uses, and how well
    the record knows it (issue 14.3; :func:`bearingdiag.diagnose.prepare.shaft_candidates`).
    Carried to the detection stage on :attr:`SpeedResolution.shaft_candidates`, the one field
    of the speed decision that is not shown in the result's ``operating`` block.

    Attributes
    ----------
    f_hz : float
        The candidate shaft frequency (Hz).
    half_width_hz : float
        Where the shaft frequency may lie about ``f_hz`` (± Hz): 3 σ of the comb's estimate
        (``SpeedEstimate.uncertainty_hz``, the comb's own consistency rule), no narrower than
        a refined speed's σ.
    sigma_hz : float
        The comb's σ (Hz), for the report.
    orders : tuple of int
        The shaft orders whose lines the comb was measured from.
    """

    f_hz: float
    half_width_hz: float
    sigma_hz: float
    orders: tuple[int, ...] = ()


@dataclass(frozen=True)
class SpeedResolution:
    """The speed part of ``operating``, made by the speed stage
    (:func:`bearingdiag.diagnose.prepare.resolve_speed`,
    :func:`bearingdiag.diagnose.order_domain.resolve`) and read by
    :func:`bearingdiag.diagnose.assemble.operating_block`.

    Attributes
    ----------
    rpm : float
        The (mean) shaft speed the analysis uses (rpm).
    rpm_source : ValueSource
    rpm_given : float or None
        The speed given by the caller, a sidecar or the file (rpm).
    rpm_refined : bool
        The given speed was replaced by the agreeing, confident estimate from the signal.
    rpm_estimated : float or None
        The signal's estimate when confident (rpm).
    rpm_confidence : float or None
        Confidence of the signal's estimate (0–1).
    rpm_estimate_note : str or None
        Why there is no estimate, or where the speed came from.
    rpm_disagreement_pct : float or None
        (estimate or curve mean) against the given speed (%).
    speed_profile : SpeedProfile or None
        The speed over the record (flat at constant speed).
    shaft_candidates : tuple of ShaftCandidate
        At a speed the record did not confirm, the other shaft speeds it may turn at
        (:func:`bearingdiag.diagnose.prepare.shaft_candidates`), read by the detection stage;
        not a field of ``operating`` (``metadata={"operating": False}``).
    wander : SpeedWander or None
        The speed's wander within the record about the comb's mean, where the two harmonics
        agree on one beyond a refined speed's 0.1 %
        (:func:`bearingdiag.diagnose.prepare.record_wander`) and its curve agrees with the
        stated speed (``prepare._curve_agrees``), read by the speed stage
        (:func:`bearingdiag.diagnose.order_domain.resolve`); not a field of ``operating``.
    """

    rpm: float
    rpm_source: ValueSource
    rpm_given: float | None = None
    rpm_refined: bool = False
    rpm_estimated: float | None = None
    rpm_confidence: float | None = None
    rpm_estimate_note: str | None = None
    rpm_disagreement_pct: float | None = None
    speed_profile: SpeedProfile | None = None
    shaft_candidates: tuple[ShaftCandidate, ...] = field(default=(), metadata={"operating": False})
    wander: SpeedWander | None = field(default=None, metadata={"operating": False})


__all__ = ["ShaftCandidate", "SpeedResolution"]
