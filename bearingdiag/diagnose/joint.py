"""One detection statistic per fault family: a harmonic-sum test against a robust local null.

A localized defect makes a train of impacts, so its squared envelope spectrum (SES) holds a
*series* of lines: harmonics k·f of the fault rate and, for a modulated defect, their
sidebands. Testing each line on its own (physics.md §4.6: "h1 and one of h2–h3") throws power
away when the lines are individually weak. This module pools them into one statistic, the
classical harmonic sum / generalised likelihood ratio for a line series of unknown (slipping)
fundamental in noise of known local scale:

1. **Local null per line.** Around each line the SES floor (±10 % of its frequency, ≥ 30 bins
   a side, without the line's own search range, the other families' windows and the bins
   attributed to shaft harmonics) is fitted by a Weibull law through two robust quantiles
   (median and 90 %). Band-limited Gaussian noise gives Rayleigh SES magnitudes (Weibull shape
   β = 2); a real floor with shaft, gear and varying-compliance lines is heavier-tailed
   (β < 2). The shape is capped at 2, so the null is never lighter-tailed than Gaussian noise,
   and each bin is normalised to z = (a/λ)^β, which is Exp(1) under the fitted null.
2. **Harmonic sum.** For every candidate fundamental f_c on a grid across the slip window
   (step: half a bin at the highest line), each line contributes the normalised power of the
   two bins straddling its exact position k·f_c + m·f_mod (a line between bins keeps ≥ 81 % of
   its power in those two), and S(f_c) is their sum. All harmonics share one fundamental, so
   the gap of harmonic k to a shaft harmonic grows as k times the fundamental's — the series
   test that a shaft-locked comb fails.
3. **Null distribution.** Under H0 the 2L normalised bins of L lines are independent Exp(1),
   so S ~ Gamma(2L, 1) at one f_c; the maximum over the grid is Bonferroni-corrected by the
   number of distinct bin positions the fastest line visits. The family's p-value is therefore
   ``min(1, n_eff · Q(2L, S_max))`` with Q the regularised upper incomplete gamma function.
4. **Not one line alone.** An impact train never makes a single line, a discrete component
   often does: the family is detected only when, in addition, the sum without its strongest
   line and the series without its strongest line are significant on their own
   (``confirm_p``, at the fundamental already found). The series is the harmonics, and for
   the inner race also its ±f_s sidebands that are non-integer orders (a load-zone-modulated
   train puts its power there; :attr:`JointStatistic.p_confirm`).

The family-wise false-alarm rate ``p_fa`` is the user's knob; the pipeline divides it among the
families and candidate bands (Bonferroni), so testing more bands does not raise it. The
achieved rate is verified on simulated healthy bearings (many geometries, loads, speeds and
interference) and on the healthy real records (docs/validation.md).

References
----------
J. Antoni, P. Borghesani, "A statistical methodology for the design of condition indicators",
MSSP 114 (2019) 290–327 (indicators from likelihood ratios of the SES under a Gaussian null);
harmonic summing as the GLRT for a periodic signal of unknown fundamental: J.D. Wise,
J.R. Caprio, T.W. Parks, "Maximum likelihood pitch estimation", IEEE TASSP 24 (1976) 418–423;
W.A. Smith, R.B. Randall, MSSP 64–65 (2015) 100–131 (the benchmark's SES line series and sidebands);
R.B. Randall, J. Antoni, MSSP 25 (2011) 485–520 (slip, sidebands, SES).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal

import numpy as np

from bearingdiag.diagnose.joint_lines import _carrier_bound, _line_geometry, _line_terms
from bearingdiag.diagnose.joint_null import (  # noqa: F401  (names of this module's API)
    LN2,
    _loo,
    _median_q90,
    gamma_sf,
    log10_gamma_sf,
    significance_db,
    weibull_floor,
)
from bearingdiag.diagnose.joint_shaft import _mirrored, _off_comb, offset_pattern, resolved
from bearingdiag.report.result import INTERNAL, FamilyEvidence, clean_json, serialised_items

if TYPE_CHECKING:
    from bearingdiag.diagnose.detect import DetectionConfig, FamilySpec, SESView


#: what a family's frequencies are counted in: Hz, or orders (multiples of the shaft speed) in
#: the order domain, where every frequency of the detection is an order
FrequencyUnit = Literal["Hz", "orders"]


@dataclass(frozen=True)
class JointConfig:
    """Parameters of the joint family test (defaults documented in docs/methods.md).

    Attributes
    ----------
    n_harmonics : int
        Harmonics 1…K pooled (K = 4; fewer when they pass the top of the SES).
    sideband_harmonics : int
        Harmonics whose ±1 sidebands (±f_s inner race, ±FTF ball) are pooled too.
    confirm_p : float
        p-value the sum without its strongest line must reach (at the found fundamental).
    sideband_confirm : bool
        The inner race's ±f_s sidebands count in the series' confirmation where they are
        non-integer orders (:attr:`JointStatistic.p_confirm`); False: the harmonics alone.
    beta_max : float
        Cap on the fitted Weibull shape of the floor (2 = Rayleigh, Gaussian band noise).
    floor_fraction, min_floor_bins : float, int
        Floor region: ±10 % of the line frequency and at least 30 bins a side.
    mirror_ratio, mirror_window : float
        Mirror test (:func:`~bearingdiag.diagnose.joint_shaft._mirrored`): a line within
        ``mirror_window`` (relative) of a shaft harmonic is the shaft's when its mirror image
        holds ≥ ``mirror_ratio`` of its power (6 dB below it).
    sideband_bound : bool
        A sideband counts at most what its carrier harmonic allows: a non-negative
        modulation never makes a sideband stronger than its carrier, so a sideband's power
        is bounded by (√carrier + 2√g)², g the (1 − ``confirm_p``) quantile of a line's
        null Gamma(2, 1), the two lines' noise
        (:func:`~bearingdiag.diagnose.joint_lines._carrier_bound`). The fundamental is still
        chosen on the unbounded sum. False: sidebands count as measured.
    sideband_bound_amplitude : bool
        The bound compares the two lines' SES amplitudes, each line in its own floor, with
        the lines' noise allowed jointly and the squared envelope's slope below the carrier
        (:func:`~bearingdiag.diagnose.joint_lines.bound_sideband`; review22 finding 4: the
        default compares normalised powers, exact only for equal floors with β = 2). Off by
        default: measured, it changes one 2-s part of the real records (docs/methods.md §6).
    """

    n_harmonics: int = 4
    sideband_harmonics: int = 2
    confirm_p: float = 0.01
    sideband_confirm: bool = True
    beta_max: float = 2.0
    floor_fraction: float = 0.10
    min_floor_bins: int = 30
    mirror_ratio: float = 0.25
    mirror_window: float = 0.02
    sideband_bound: bool = True
    sideband_bound_amplitude: bool = False

    def __post_init__(self) -> None:
        # the amplitude bound's noise allowance and its power-mean cap both need β ≤ 2
        # (methods.md §6, "The bound on amplitudes"; review23 finding 5)
        if self.sideband_bound_amplitude and self.beta_max > 2.0:
            raise ValueError(
                f"sideband_bound_amplitude needs beta_max <= 2 (got {self.beta_max:g}): its "
                "noise allowance holds for floors of Weibull shape up to 2 only"
            )


@dataclass(frozen=True)
class LineTerm:
    """One line of a family in the harmonic sum.

    ``multiple`` is the harmonic (k; 0.5 for the ball-spin line), ``order`` the sideband order
    (0 = the harmonic itself), ``power`` the normalised power of its two bins at the found
    fundamental (2 on average under the null), ``beta`` the fitted floor shape. ``confirms``:
    a sideband that counts in the series' confirmation (an inner-race sideband of a harmonic
    that lies outside every shaft harmonic's slip window,
    :func:`~bearingdiag.diagnose.joint_shaft._off_comb`).
    """

    multiple: float
    order: int
    expected_hz: float
    at_hz: float | None
    power: float
    beta: float
    masked: bool
    confirms: bool = False

    def to_dict(self) -> dict:
        return {
            "multiple": self.multiple,
            "order": self.order,
            "expected_hz": self.expected_hz,
            "at_hz": self.at_hz,
            "power": self.power,
            "beta": self.beta,
            "masked": self.masked,
            "confirms": self.confirms,
        }


@dataclass(frozen=True)
class JointStatistic:
    """The family's harmonic-sum test.

    Attributes
    ----------
    statistic : float
        S at the best fundamental (sum of normalised line powers).
    dof : int
        2L: the number of Exp(1) bins summed (two per unmasked line), the Gamma shape under H0.
    n_eff : float
        Bonferroni factor of the slip-grid search.
    p_value : float
        Family p-value (with the grid correction).
    p_without_strongest : float
        p-value of the sum without its strongest line, at the found fundamental.
    p_harmonics : float
        p-value of the harmonics alone (sidebands left out) without the strongest of them, at
        the found fundamental: an impact train makes a series of harmonics, a modulated
        discrete line makes sidebands without one. For a ball family the series is read both
        with and without the ball-spin line BSF (it belongs to the series only when the defect
        strikes the two races with unequal force): the smaller p-value, times 2.
    p_confirm : float
        The series' confirmation (:meth:`passes`): ``p_harmonics``, or where sidebands count
        (``LineTerm.confirms``: the inner race's ±f_s sidebands at non-integer orders) the
        smaller of it and the p-value of the harmonics with those sidebands without the
        strongest line, times 2 (two readings of one series, Bonferroni).
    f0_hz : float or None
        Best fundamental.
    lines : tuple of LineTerm
    """

    statistic: float
    dof: int
    n_eff: float
    p_value: float
    p_without_strongest: float
    p_harmonics: float
    f0_hz: float | None
    lines: tuple[LineTerm, ...]
    log10_p: float = 0.0
    p_confirm: float = 1.0

    def to_dict(self) -> dict:
        return {
            "statistic": self.statistic,
            "dof": self.dof,
            "n_eff": self.n_eff,
            "p_value": self.p_value,
            "p_without_strongest": self.p_without_strongest,
            "p_harmonics": self.p_harmonics,
            "p_confirm": self.p_confirm,
            "log10_p": self.log10_p,
            "f0_hz": self.f0_hz,
            "lines": [ln.to_dict() for ln in self.lines],
        }

    def passes(self, p_level: float, confirm_p: float) -> bool:
        """Significant at ``p_level`` and confirmed without the strongest line and by its
        series (``p_confirm`` at ``confirm_p``)."""
        return (
            self.p_value < p_level
            and self.p_without_strongest < confirm_p
            and self.p_confirm < confirm_p
        )

    def without(self, drop: set[int]) -> JointStatistic:
        """The test re-evaluated without the lines at the given indices (explained elsewhere)."""
        keep = [ln for i, ln in enumerate(self.lines) if i not in drop]
        return _summarise(keep, self.n_eff, self.f0_hz)


@dataclass(frozen=True)
class JointEvidence(FamilyEvidence):
    """A family's evidence with its joint statistic and the level it was tested at."""

    joint: JointStatistic | None = None
    p_level: float = 0.0
    #: share of the posterior this family holds against another explanation of the same lines
    #: (1: none; the cage for a ball read from its cage-rate modulation,
    #: :func:`bearingdiag.diagnose.verdict.ball_from_cage`; a healthy bearing's varying
    #: compliance for a race series at low carriers only,
    #: :func:`bearingdiag.diagnose.carrier.carrier_share`)
    share: float = 1.0
    #: the series is carried by the record's random part: its band holds no discrete part, or
    #: the series survived the removal of the discrete lines
    #: (:func:`bearingdiag.diagnose.verdict.random_carrier`)
    random_carrier: bool = False
    #: fewer than two of the family's predicted harmonics lie off the shaft-harmonic mask: its
    #: series cannot be told from the shaft comb at this resolution ("undecidable", the note of
    #: :func:`~bearingdiag.diagnose.joint_evidence._shaft_comb_check`; read by
    #: :mod:`~bearingdiag.diagnose.race_comb`); internal, the note states it
    on_shaft_comb: bool = field(default=False, compare=False, metadata={INTERNAL: True})

    def to_dict(self) -> dict:
        d = {k: v for k, v in serialised_items(self).items() if k != "joint"}
        d["harmonics"] = [h.to_dict() for h in self.harmonics]
        d["sidebands"] = [s.to_dict() for s in self.sidebands]
        d["joint"] = self.joint.to_dict() if self.joint is not None else None
        return clean_json(d)


def freq_text(f: float | None, unit: FrequencyUnit) -> str:
    """``f`` with its unit for a note: two decimals in Hz, three in orders (multiples of the
    shaft speed: the order domain's every frequency)."""
    if f is None:
        return "–"
    return f"{f:.3f} orders" if unit == "orders" else f"{f:.2f} Hz"


def _summarise(lines: list[LineTerm], n_eff: float, f0: float | None) -> JointStatistic:
    live = [ln for ln in lines if not ln.masked]
    s = float(sum(ln.power for ln in live))
    dof = 2 * len(live)
    p = min(1.0, n_eff * gamma_sf(s, dof)) if live else 1.0
    p_loo = _loo([ln.power for ln in live])
    # the harmonics alone. A ball defect's train is periodic at 2·BSF when it strikes the two
    # races alike and at BSF when unequally (then the BSF line belongs to the series): both
    # readings are tested, Bonferroni ×2, so a weak BSF line neither dilutes a clear 2·BSF
    # series nor is a strong one thrown away
    harm = [ln for ln in live if ln.order == 0]
    p_h = _loo([ln.power for ln in harm])
    if any(not float(ln.multiple).is_integer() for ln in harm):
        p_int = _loo([ln.power for ln in harm if float(ln.multiple).is_integer()])
        p_h = min(1.0, 2.0 * min(p_h, p_int))
    # an inner-race series whose power the load zone put into its ±f_s sidebands: those of
    # them that are non-integer orders are the series' own lines, read with the harmonics
    p_c = p_h
    side = [ln for ln in live if ln.order != 0 and ln.confirms]
    if side:
        p_c = min(1.0, 2.0 * min(p_h, _loo([ln.power for ln in harm + side])))
    lp = min(0.0, math.log10(n_eff) + log10_gamma_sf(s, dof)) if live else 0.0
    return JointStatistic(
        s, dof, float(n_eff), float(p), float(p_loo), float(p_h), f0, tuple(lines), lp, float(p_c)
    )


def family_lines(fault: str, n_harm: int, n_sb_harm: int) -> list[tuple[float, int]]:
    """(multiple, sideband order) of the lines pooled for a family.

    Outer race and cage: harmonics 1…K. Inner race: also ±1 shaft-rate sidebands of the first
    harmonics (the defect rotates through the load zone). Ball: also ±1 cage-rate sidebands
    (the ball carries its defect around with the cage) and the ball-spin line BSF = BDF/2 (a
    defect striking the two races alternately with unequal force).
    """
    out: list[tuple[float, int]] = [(float(k), 0) for k in range(1, n_harm + 1)]
    if fault in ("inner", "ball"):
        out += [(float(k), sgn) for k in range(1, n_sb_harm + 1) for sgn in (-1, 1)]
    if fault == "ball":
        out.append((0.5, 0))
    return out


def joint_test(
    alpha_res_hz: float,
    amplitude: np.ndarray,
    *,
    fault: str,
    f_hz: float,
    f_mod_hz: float | None,
    tolerance: float,
    guard_bins: int,
    exclude: np.ndarray,
    shaft: np.ndarray,
    cfg: JointConfig,
    shaft_hz: float = 0.0,
    speed_refined: bool = False,
) -> JointStatistic:
    """The harmonic-sum test of one family in one SES.

    Parameters
    ----------
    alpha_res_hz : float
        SES bin spacing (Hz).
    amplitude : ndarray
        SES amplitude per bin (bin i at i·alpha_res_hz).
    fault : str
        Family name (decides the lines pooled, :func:`family_lines`).
    f_hz : float
        Predicted fundamental.
    f_mod_hz : float or None
        Sideband spacing (shaft rate for inner, FTF for ball).
    tolerance, guard_bins : float, int
        Slip window of the fundamental: f·(1 ± tolerance) ± guard bins.
    exclude : ndarray of bool
        Bins kept out of the floor (the other families' windows).
    shaft : ndarray of bool
        Bins attributed to shaft harmonics: normalised power 1 (no evidence) and out of the floor.
    cfg : JointConfig
    shaft_hz : float
        Shaft rate for the mirror test (0: no test).
    speed_refined : bool
        The record's shaft comb fixed the speed (to ~0.1 %): only then does an inner-race
        sideband near the shaft comb count as a non-integer order where the record's
        resolution puts it outside the shaft mask (:func:`~bearingdiag.diagnose.joint_shaft.
        resolved`); at an unconfirmed rpm the mask sits where the stated speed puts the comb,
        and the true comb can lie outside it.

    Returns
    -------
    JointStatistic
    """
    res = float(alpha_res_hz)
    n = amplitude.size
    f_lo = f_hz * (1 - tolerance) - guard_bins * res
    f_hi = f_hz * (1 + tolerance) + guard_bins * res
    mod = float(f_mod_hz or 0.0)
    specs = _line_specs(fault, f_lo, f_hi, mod, res, (n - 3) * res, cfg)
    if not specs:
        return JointStatistic(0.0, 0, 1.0, 1.0, 1.0, 1.0, None, ())
    k_max = max(s[0] for s in specs)
    step = res / (2.0 * k_max)
    grid = np.arange(f_lo, f_hi + step / 2, step)
    n_eff = max(1.0, max((s[3] - s[2]) / res + 1.0 for s in specs))
    # the floor is of bins where the family predicts no line: for a modulated series (inner,
    # ball) its ±1…3 sidebands at the fundamental found first are kept out of every line's
    # floor, then the sum is taken again; counted in the floor, a modulated series' own
    # sidebands fatten the tail of the fitted law and shrink the lines it normalises (the
    # guard cells of a CFAR detector)
    avoid = exclude | shaft
    geo = _line_geometry(n, res, specs, grid, mod, cfg)
    contrib, metas, lams = _line_terms(amplitude, specs, geo, avoid, shaft, cfg)
    ib = _best(contrib, metas)
    # (only where the first sum shows something: below its null median nothing is there to
    # recover, and the second pass costs as much as the first)
    if fault in ("inner", "ball") and mod > 0 and _first_p(contrib, metas, ib, n_eff) < 0.5:
        own = _own_bins(fault, float(grid[ib]), mod, res, n, cfg.n_harmonics)
        contrib, metas, lams = _line_terms(amplitude, specs, geo, avoid | own, shaft, cfg)
        ib = _best(contrib, metas)
    f0 = float(grid[ib])
    bound = (cfg.confirm_p, cfg.sideband_bound_amplitude) if cfg.sideband_bound else None
    power = _carrier_bound(contrib, metas, lams, geo, amplitude, shaft, bound, ib, f0, mod)
    lines = []
    own_at = _own_positions(fault, f0, mod, cfg.n_harmonics)
    side_conf = fault == "inner" and mod > 0 and cfg.sideband_confirm
    slip = (tolerance, guard_bins * res)
    # a fundamental inside a shaft harmonic's slip window puts every harmonic inside one (the
    # relative gap is the same at every k): there, with the speed the record fixed, the
    # record's resolution decides which of its sidebands are non-integer orders, unless the
    # lines are the shaft comb modulated at a constant offset (issue 14.3; methods.md §6)
    by_res = (
        speed_refined
        and side_conf
        and not _off_comb(f0, shaft_hz, *slip)
        and not offset_pattern(amplitude, res, f0, shaft_hz, cfg.n_harmonics)
    )

    def _confirms(f_k: float) -> bool:
        return _off_comb(f_k, shaft_hz, *slip) or (by_res and resolved(f_k, res, shaft))

    for pw, (mult, order, beta, masked) in zip(power, metas, strict=True):
        at = mult * f0 + order * mod
        if (
            not masked
            and shaft_hz > 0
            and _mirrored(amplitude, res, at, shaft_hz, pw, cfg, own_at=own_at)
        ):
            masked = True
        lines.append(
            LineTerm(
                multiple=mult,
                order=order,
                expected_hz=mult * f_hz + order * mod,
                at_hz=at,
                power=pw,
                beta=beta,
                masked=masked,
                confirms=bool(side_conf and order != 0 and _confirms(mult * f0)),
            )
        )
    return _summarise(lines, n_eff, f0)


def _line_specs(
    fault: str, f_lo: float, f_hi: float, mod: float, res: float, top: float, cfg: JointConfig
) -> list[tuple[float, int, float, float]]:
    """(multiple, sideband order, lowest Hz, highest Hz) of each of the family's lines
    (:func:`family_lines`) whose search range over the fundamental window ``f_lo``…``f_hi``
    lies above 2 bins and below ``top``."""
    specs = []
    for mult, order in family_lines(fault, cfg.n_harmonics, cfg.sideband_harmonics):
        lo_hz = mult * f_lo + order * mod
        hi_hz = mult * f_hi + order * mod
        if lo_hz > 2 * res and hi_hz < top:
            specs.append((mult, order, lo_hz, hi_hz))
    return specs


def _own_positions(fault: str, f0: float, mod: float, n_harm: int) -> np.ndarray:
    """Where the family puts its lines at fundamental ``f0``: harmonics 1…K, for inner and
    ball their ±1…3 sidebands at ``mod`` (for ball the cage rate FTF), for ball also the BSF
    line at f0/2 that alternating impacts on the two races make."""
    pos = [k * f0 for k in range(1, n_harm + 1)]
    if fault in ("inner", "ball") and mod > 0:
        pos += [k * f0 + m * mod for k in range(1, n_harm + 1) for m in (-3, -2, -1, 1, 2, 3)]
    if fault == "ball":
        pos.append(0.5 * f0)
    return np.array(pos)


def _own_bins(fault: str, f0: float, mod: float, res: float, n: int, n_harm: int) -> np.ndarray:
    """Bins of every line the family predicts at fundamental ``f0`` (:func:`_own_positions`),
    the two bins straddling each and one more a side: kept out of the floor."""
    mask = np.zeros(n, dtype=bool)
    for p in _own_positions(fault, f0, mod, n_harm):
        i0, i1 = max(math.floor(p / res) - 1, 0), min(math.floor(p / res) + 2, n - 1)
        if i0 <= i1:
            mask[i0 : i1 + 1] = True
    return mask


def _first_p(
    contrib: list[np.ndarray], metas: list[tuple[float, int, float, bool]], ib: int, n_eff: float
) -> float:
    """The family p-value of the sum at grid index ``ib`` (as :func:`_summarise` gives it)."""
    live = [c[ib] for c, m in zip(contrib, metas, strict=True) if not m[3]]
    return min(1.0, n_eff * gamma_sf(float(sum(live)), 2 * len(live))) if live else 1.0


def _best(contrib: list[np.ndarray], metas: list[tuple[float, int, float, bool]]) -> int:
    """Index of the grid fundamental with the largest sum over the unmasked lines."""
    live = [c for c, m in zip(contrib, metas, strict=True) if not m[3]]
    return int(np.argmax(np.sum(live, axis=0))) if live else 0


def family_joint_test(
    view: SESView,
    spec: FamilySpec,
    *,
    exclude: np.ndarray,
    shaft: np.ndarray,
    shaft_hz: float,
    cfg: DetectionConfig,
    speed_refined: bool = False,
) -> JointStatistic:
    """The joint statistic of ``spec``'s family in the SES ``view``
    (:func:`~bearingdiag.diagnose.joint.joint_test` with the family's frequencies and the
    detection settings).

    Parameters
    ----------
    view : SESView
        The squared envelope spectrum.
    spec : FamilySpec
        The family: fundamental and modulation frequency (Hz, or orders in the order domain).
    exclude : ndarray of bool
        Bins of the other families' windows (out of the floor).
    shaft : ndarray of bool
        The shaft-harmonic mask (:func:`bearingdiag.diagnose.detect._shaft_mask`).
    shaft_hz : float
        The shaft frequency (Hz).
    cfg : DetectionConfig
        ``tolerance``, ``guard_bins`` and the joint statistic's settings.
    speed_refined : bool
        The record's shaft comb fixed the speed (:func:`joint_test`).

    Returns
    -------
    JointStatistic
    """
    return joint_test(
        view.res,
        view.amp,
        fault=spec.fault,
        f_hz=spec.f_hz,
        f_mod_hz=spec.f_mod_hz,
        tolerance=cfg.tolerance,
        guard_bins=cfg.guard_bins,
        exclude=exclude,
        shaft=shaft,
        cfg=cfg.joint,
        shaft_hz=shaft_hz,
        speed_refined=speed_refined,
    )


__all__ = [
    "FrequencyUnit",
    "JointConfig",
    "JointEvidence",
    "JointStatistic",
    "LineTerm",
    "family_joint_test",
    "family_lines",
    "freq_text",
    "gamma_sf",
    "joint_test",
    "significance_db",
    "weibull_floor",
]
