"""Fault-family detection in a squared envelope spectrum (physics.md §4.6, normative).

For each family (outer: BPFO, inner: BPFI, ball: BDF = 2·BSF, cage: FTF) the SES is searched in
slip windows around the first harmonics; each peak is compared with the local median floor under
a Rayleigh null, the harmonic rule decides, sidebands confirm, and lines that coincide with shaft
harmonics or with a stronger family's lines are not counted twice. References: Randall & Antoni,
MSSP 25 (2011) 485 (SES, slip, sidebands); Smith & Randall, MSSP 64–65 (2015) 100 (benchmark).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from bearingdiag.diagnose.joint import FrequencyUnit, JointConfig, JointEvidence, freq_text
from bearingdiag.diagnose.joint_evidence import (  # noqa: F401  (names of this module's API)
    SIDEBAND_NOTE,
    _joint_evidence,
    _sidebands_confirm,
)
from bearingdiag.diagnose.joint_null import rival_posterior
from bearingdiag.report.result import FamilyEvidence, HarmonicTest

LN2 = math.log(2.0)


@dataclass(frozen=True)
class DetectionConfig:
    """Documented defaults of the decision rule (``configs/analysis.yaml`` mirrors them).

    Attributes
    ----------
    p_fa : float
        Family-wise false-alarm probability per recording, shared (Bonferroni) among the
        families and candidate bands tested.
    tolerance : float
        Relative half-width of the slip window (±2 %, Randall & Antoni 2011).
    guard_bins : int
        Bins added to each side of a window (±2, physics.md §4.6).
    floor_fraction : float
        Half-width of the floor region around k·f (±10 %).
    min_floor_bins : int
        At least this many bins on each side of the window form the floor, so low
        frequencies (FTF) get a stable median.
    n_harmonics : int
        Harmonics tested (the rule uses 1 and 2–3).
    n_sidebands : int
        Sideband orders reported for inner/ball (confirmation uses ±1).
    shaft_guard_bins : float
        Half-width (bins, plus the speed uncertainty) of the zone around each shaft harmonic
        n·f_s in which a line is attributed to the shaft, not to a bearing fault.
    harmonic_consistency : float
        Harmonic k must lie within ``guard_bins + k·harmonic_consistency·f`` of k × the
        found fundamental (one slip for all harmonics).
    statistic : {"joint", "rule"}
        ``"joint"`` (default): one harmonic-sum test per family against a robust local null
        (:mod:`bearingdiag.diagnose.joint`); ``"rule"``: the per-line Rayleigh rule of
        physics.md §4.6 ("h1 and one of h2–h3"), kept for the baseline and comparisons.
    joint : JointConfig
        Parameters of the joint test.
    carrier_gate : bool
        Off by default (an ablation, docs/validation.md): a race family found in a band with an
        octave of carriers above it must also be in the whitened record above the band
        (:func:`bearingdiag.diagnose.carrier.carrier_breadth_gate`). It removes the simulator's
        low-speed varying-compliance false alarms and costs its wide (0.53 mm) defects, whose
        smooth profile rings no high carrier either.
    load_zone_rule : bool
        A BPFO series absent from the whitened carriers above its band and whose first lines
        (k = 1–3) are in the record's spectrum is a healthy loaded bearing's varying compliance
        at any carrier (:func:`bearingdiag.diagnose.band_rules.load_zone_rule`). Off by
        default (an option, docs/validation.md): it removes most simulated healthy load-zone
        alarms and costs the quick grid's wide (0.53 mm) outer spalls with 50 µm clearance at
        0 dB, whose record holds the bearing's own varying compliance beside a spall that rings
        no carrier above.
    line_p : float
        Discrete lines are removed from the record's spectrum before any envelope
        (:func:`bearingdiag.diagnose.bands.remove_discrete_lines`): a bin above
        log2(1/line_p) × its local median is a line (a continuous spectrum's bin is one with
        probability ``line_p``); 0 keeps every line.
    random_carrier : bool
        Off by default (an option, docs/validation.md): a family found in a band that is not
        impulsive stays detected when its series is carried by the record's random part
        (:func:`bearingdiag.diagnose.verdict.random_carrier`). It finds impact trains in noise
        whose kurtosis the noise dilutes, and the simulator's healthy tapered-roller units'
        load-zone entry, an impact train as well, with them.
    flat_comb_ungated : bool or None
        An outer-race series kept below the demodulation floor for want of a varying
        compliance's first harmonics (a spall's flat comb, methods.md §4 item 5) stays
        detected in a band that is not impulsive (methods.md §5), its confidence at most 0.5.
        None (the default): on a point-contact (ball) bearing, Hertz exponent n = 3/2, whose
        healthy load-zone entry is smooth and makes no impulsive BPFO comb (dQ/dδ ∝ δ^½ → 0;
        Harris & Kotzalas Ch. 6; in the simulator about 49 dB below a spall's content above
        2 kHz, against 1–28 dB on roller units, docs/validation.md), off on a line-contact
        (roller) bearing, whose
        entry does, and where the contact is not known
        (:func:`bearingdiag.diagnose.families.flat_comb_applies`; docs/validation.md
        "Sensitivity below the floor"). True: every bearing; False: never.
    carrier_gap_octave : bool
        Off by default (an option, docs/validation.md "Load-zone entry"): every test of a
        series in the carriers above its band (the carrier share, the veto, the load-zone
        rule) reads them from an octave above the band's upper edge instead of from the edge,
        so that the band's own resonance, whose flank lies above it, is not taken for the
        other modes a defect rings (:func:`bearingdiag.diagnose.carrier.upper_band_hz`).
    """

    p_fa: float = 1e-3
    tolerance: float = 0.02
    guard_bins: int = 2
    floor_fraction: float = 0.10
    min_floor_bins: int = 30
    n_harmonics: int = 3
    n_sidebands: int = 3
    shaft_guard_bins: float = 1.0
    harmonic_consistency: float = 0.005
    statistic: str = "joint"
    joint: JointConfig = field(default_factory=JointConfig)
    line_p: float = 0.01
    carrier_gate: bool = False
    load_zone_rule: bool = False
    random_carrier: bool = False
    flat_comb_ungated: bool | None = None
    carrier_gap_octave: bool = False


def rayleigh_threshold(n_bins: int, p_fa: float) -> float:
    """Peak/median ratio a/m exceeded with probability ``p_fa`` by the max of ``n_bins`` bins.

    Under Gaussian band noise SES magnitudes are ≈ Rayleigh, P(|S| > a) = exp(−ln2·(a/m)²), so
    the family-wise threshold is ``√(ln(W_b/P_fa)/ln 2)`` (physics.md §4.6: 3.78 for W_b = 20,
    P_fa = 1e-3).
    """
    n_bins = max(int(n_bins), 1)
    return math.sqrt(math.log(n_bins / p_fa) / LN2)


def rayleigh_p_value(ratio: float, n_bins: int) -> float:
    """Probability that the max of ``n_bins`` Rayleigh bins exceeds ``ratio`` × median."""
    if not math.isfinite(ratio) or ratio <= 0:
        return 1.0
    p1 = math.exp(-LN2 * ratio * ratio)
    return float(-math.expm1(n_bins * math.log1p(-p1))) if p1 < 1 else 1.0


@dataclass(frozen=True)
class FamilySpec:
    """What to search for one family."""

    fault: str
    f_hz: float  # predicted (corrected) fundamental
    f_mod_hz: float | None  # sideband spacing (inner: f_s, ball: FTF)
    slip_gain: float  # d f / d slip / f: −1 for BPFO/FTF/BDF, +FTF/(f_s−FTF) for BPFI
    #: what ``f_hz`` and ``f_mod_hz`` are counted in: "Hz", or "orders" (multiples of the shaft
    #: speed) in the order domain, where every frequency of the detection is an order
    unit: FrequencyUnit = "Hz"

    def fmt(self, f: float | None) -> str:
        """A frequency of this family's domain with its unit, for a note ("148.43 Hz",
        "4.948 orders")."""
        return freq_text(f, self.unit)


class SESView:
    """An SES with the helpers the rule needs (bin arithmetic, masks)."""

    def __init__(self, alpha_hz: np.ndarray, amplitude: np.ndarray, resolution_hz: float):
        self.alpha = alpha_hz
        self.amp = amplitude
        self.res = float(resolution_hz)
        self.n = amplitude.size

    def idx(self, f: float) -> int:
        return round(f / self.res)

    def span(self, lo_hz: float, hi_hz: float) -> tuple[int, int]:
        lo = max(math.floor(lo_hz / self.res), 1)
        hi = min(math.ceil(hi_hz / self.res), self.n - 1)
        return lo, hi

    def refine(self, i: int) -> float:
        """Peak frequency by parabolic interpolation on the magnitude."""
        if 0 < i < self.n - 1:
            a, b, c = self.amp[i - 1], self.amp[i], self.amp[i + 1]
            den = a - 2 * b + c
            if den < 0:
                return (i + 0.5 * (a - c) / den) * self.res
        return i * self.res


#: shaft masks made (:func:`_shaft_mask`), by SES grid and speed: an analysis asks for the same
#: mask once per family and per rule that re-tests a band (~20 times; issue 16). Read-only
#: arrays, shared by threads (a dict get/set is atomic under the GIL); emptied when full.
_SHAFT_MASKS: dict[tuple[int, float, int, float, float, float], np.ndarray] = {}
_SHAFT_MASKS_MAX = 64


def _shaft_mask(view: SESView, shaft_hz: float, shaft_unc_hz: float, cfg: DetectionConfig):
    """Boolean mask of bins attributed to shaft harmonics n·f_s (n ≥ 1), read-only.

    The bins whose centre lies within ±(``shaft_guard_bins`` bins + n × ``shaft_unc_hz``) of
    n·f_s, rounded inwards (a bin two away from a shaft line may hold a bearing line, e.g. the
    ADI BPFO at 3.05x). Made once per SES grid and speed (:data:`_SHAFT_MASKS`): every
    family of a band, and every rule that tests the band again, reads the same mask."""
    if shaft_hz <= 0:
        return np.zeros(view.n, dtype=bool)
    n_max = int(view.alpha[-1] / shaft_hz) + 1
    key = (view.n, view.res, n_max, float(shaft_hz), float(shaft_unc_hz),
           float(cfg.shaft_guard_bins))  # fmt: skip
    mask = _SHAFT_MASKS.get(key)
    if mask is None:
        mask = _shaft_mask_of(*key)
        mask.setflags(write=False)
        if len(_SHAFT_MASKS) >= _SHAFT_MASKS_MAX:
            _SHAFT_MASKS.clear()
        _SHAFT_MASKS[key] = mask
    return mask


def _shaft_mask_of(
    n_bins: int, res: float, n_max: int, shaft_hz: float, unc_hz: float, guard: float
) -> np.ndarray:
    """:func:`_shaft_mask` computed for harmonics 1…``n_max``."""
    mask = np.zeros(n_bins, dtype=bool)
    for n in range(1, n_max + 1):
        half = guard * res + n * unc_hz
        lo = max(math.ceil((n * shaft_hz - half) / res - 1e-9), 1)
        hi = min(math.floor((n * shaft_hz + half) / res + 1e-9), n_bins - 1)
        mask[lo : hi + 1] = True
    return mask


def _window_bounds(f: float, view: SESView, cfg: DetectionConfig) -> tuple[int, int]:
    g = cfg.guard_bins * view.res
    return view.span(f * (1 - cfg.tolerance) - g, f * (1 + cfg.tolerance) + g)


def _floor(
    view: SESView, centre: float, w: tuple[int, int], excl: np.ndarray, cfg: DetectionConfig
):
    lo, hi = view.span(centre * (1 - cfg.floor_fraction), centre * (1 + cfg.floor_fraction))
    lo = max(1, min(lo, w[0] - cfg.min_floor_bins))
    hi = min(view.n - 1, max(hi, w[1] + cfg.min_floor_bins))
    # the region lo…hi without the window, as slices of it (O(region), not O(n); issue 16)
    region = view.amp[lo : hi + 1]
    window = slice(max(w[0] - lo, 0), max(w[1] + 1 - lo, 0))
    keep = ~excl[lo : hi + 1]
    keep[window] = False
    vals = region[keep]
    if vals.size < 8:  # everything excluded: fall back to the whole region without the window
        out = np.ones(region.size, dtype=bool)
        out[window] = False
        vals = region[out]
    m = _median(vals) if vals.size else 0.0
    return m if m > 0 else float(np.finfo(float).tiny)


def _median(vals: np.ndarray) -> float:
    """``float(np.median(vals))`` of a non-empty 1-D array (numpy's own steps: a partition at
    the middle order statistics and the last one, their mean, NaN when the last is NaN),
    without the generic machinery that costs ~10x as much on these short arrays (issue 16)."""
    n = vals.size
    h = n // 2
    kth = (h, n - 1) if n % 2 else (h - 1, h, n - 1)
    s = np.partition(vals, sorted(set(kth)))
    if np.isnan(s[-1]):
        return float("nan")
    return float(s[h]) if n % 2 else float((s[h - 1] + s[h]) / 2)


def _test_line(
    view: SESView,
    expected: float,
    bounds: tuple[int, int],
    floor_centre: float,
    excl_floor: np.ndarray,
    shaft: np.ndarray,
    p_fa: float,
    cfg: DetectionConfig,
    k: int,
    order: int = 0,
    shaft_hz: float = 0.0,
) -> HarmonicTest:
    lo, hi = bounds
    if hi < lo or lo >= view.n:
        return HarmonicTest(k, order, expected, None, 0.0, 0.0, -math.inf, 0.0, False, "beyond SES")
    n_cand = hi + 1 - lo
    free = ~shaft[lo : hi + 1]
    usable = lo + np.flatnonzero(free)
    floor = _floor(view, floor_centre, (lo, hi), excl_floor, cfg)
    thr = rayleigh_threshold(n_cand, p_fa)
    thr_db = 20 * math.log10(thr)
    # A window whose expected line itself sits on a shaft harmonic cannot tell them apart.
    e_idx = view.idx(expected)
    if usable.size == 0 or (0 <= e_idx < view.n and shaft[e_idx] and usable.size < n_cand / 2):
        n = round(expected / shaft_hz) if shaft_hz > 0 else 0
        return HarmonicTest(
            k, order, expected, None, 0.0, floor, -math.inf, thr_db, False, f"shaft harmonic {n}x"
        )
    # A line is a local maximum of the spectrum; the slope of a stronger line just outside
    # the window (or of a masked shaft harmonic) is not a line of its own.
    amp = view.amp
    peaks = usable[_local_max(amp, lo, hi)[free]]
    if peaks.size == 0:
        return HarmonicTest(
            k, order, expected, None, 0.0, floor, -math.inf, thr_db, False, "no peak"
        )
    i = int(peaks[np.argmax(amp[peaks])])
    a = float(amp[i])
    ratio = a / floor
    margin_db = 20 * math.log10(ratio) if ratio > 0 else -math.inf
    return HarmonicTest(
        k, order, expected, view.refine(i), a, floor, margin_db, thr_db, bool(ratio > thr), None
    )


def _local_max(amp: np.ndarray, lo: int, hi: int) -> np.ndarray:
    """Per bin lo…hi: not below either neighbour (the edge bins' missing neighbour is the bin
    itself), from three overlapping slices."""
    n = amp.size
    mid = amp[lo : hi + 1]
    left = amp[lo - 1 : hi] if lo >= 1 else np.concatenate((amp[:1], amp[:hi]))
    right = amp[lo + 1 : hi + 2] if hi + 1 < n else np.concatenate((amp[lo + 1 :], amp[n - 1 :]))
    return (mid >= left) & (mid >= right)


def evaluate_family(
    view: SESView,
    spec: FamilySpec,
    *,
    other_windows: np.ndarray,
    shaft_hz: float,
    shaft_unc_hz: float,
    p_fa: float,
    band_method: str,
    cfg: DetectionConfig,
    speed_refined: bool = False,
) -> FamilyEvidence:
    """Apply the §4.6 rule for one family in one SES.

    Parameters
    ----------
    view : SESView
    spec : FamilySpec
    other_windows : ndarray of bool
        Bins of the other families' windows (excluded from this family's floor).
    shaft_hz, shaft_unc_hz : float
        Shaft speed and its uncertainty (Hz) for the shaft-harmonic mask.
    p_fa : float
        Per-window false-alarm probability (already divided among families and bands).
    band_method : str
        Label of the SES ("kurtogram", "cpw", ...).
    cfg : DetectionConfig
    speed_refined : bool
        The record's shaft comb fixed the speed: only then is an inner-race series refused for
        lying beyond the BPFI shift a cage slip allows (:func:`_joint_evidence`).
    """
    shaft = _shaft_mask(view, shaft_hz, shaft_unc_hz, cfg)
    # The cage family's own lines sit in the shaft region: its mask is only the exact lines.
    harmonics: list[HarmonicTest] = []
    f1_found: float | None = None
    for k in range(1, cfg.n_harmonics + 1):
        exp = k * spec.f_hz
        if f1_found is not None and k > 1:
            half = cfg.guard_bins * view.res + k * cfg.harmonic_consistency * spec.f_hz
            bounds = view.span(k * f1_found - half, k * f1_found + half)
            # stay inside the physical slip window of this harmonic
            wlo, whi = _window_bounds(exp, view, cfg)
            bounds = (max(bounds[0], wlo), min(bounds[1], whi))
        else:
            bounds = _window_bounds(exp, view, cfg)
        h = _test_line(view, exp, bounds, exp, other_windows, shaft, p_fa, cfg, k, 0, shaft_hz)
        if k == 1 and h.found_hz is not None and h.passed:
            f1_found = h.found_hz
        harmonics.append(h)
    h1 = harmonics[0]
    detected = h1.passed and any(h.passed for h in harmonics[1:3])
    sidebands: list[HarmonicTest] = []
    confirmed = False
    if spec.f_mod_hz and spec.f_mod_hz > 0:
        centre = f1_found if f1_found is not None else spec.f_hz
        no_shaft = np.zeros(view.n, bool)  # a sideband's window masks no shaft harmonic
        for m in range(1, cfg.n_sidebands + 1):
            for sgn in (-1, 1):
                f_sb = centre + sgn * m * spec.f_mod_hz
                if f_sb <= view.res:
                    continue
                half = (cfg.guard_bins + 0.5) * view.res
                b = view.span(f_sb - half, f_sb + half)
                sb = _test_line(
                    view,
                    f_sb,
                    b,
                    centre,
                    other_windows,
                    no_shaft,
                    p_fa,
                    cfg,
                    1,
                    sgn * m,
                    shaft_hz,
                )
                sidebands.append(sb)
        confirmed = any(s.passed for s in sidebands if abs(s.order) == 1)
    slip = None
    if h1.found_hz is not None and spec.slip_gain != 0:
        slip = (h1.found_hz / spec.f_hz - 1.0) / spec.slip_gain
    # Score: the fundamental's margin plus the best of harmonics 2–3, i.e. the two lines the
    # harmonic rule needs. Higher harmonics and sidebands overlap other families' lines more
    # often (wider windows in Hz), so they confirm but do not rank.
    score = h1.margin_db + max((h.margin_db for h in harmonics[1:3] if h.passed), default=0.0)
    n_win = max(
        (_window_bounds(spec.f_hz, view, cfg)[1] - _window_bounds(spec.f_hz, view, cfg)[0] + 1), 1
    )
    ratio1 = 10 ** (h1.margin_db / 20) if math.isfinite(h1.margin_db) else 0.0
    notes = tuple(f"harmonic {h.k}: {h.masked_by}" for h in harmonics if h.masked_by)
    if cfg.statistic == "joint":
        return _joint_evidence(
            view, spec, h1, harmonics, sidebands, confirmed, notes,
            other_windows=other_windows, shaft=shaft, shaft_hz=shaft_hz, p_fa=p_fa,
            band_method=band_method, cfg=cfg,
            speed_unc_rel=shaft_unc_hz / shaft_hz if shaft_hz > 0 else 0.0,
            speed_refined=speed_refined,
        )  # fmt: skip
    return FamilyEvidence(
        fault=spec.fault,
        expected_hz=spec.f_hz,
        found_hz=h1.found_hz,
        apparent_slip=slip,
        margin_db=h1.margin_db,
        p_value=rayleigh_p_value(ratio1, n_win),
        detected=bool(detected),
        score_db=float(score) if detected else 0.0,
        band_method=band_method,
        harmonics=tuple(harmonics),
        sidebands=tuple(sidebands),
        sidebands_confirmed=confirmed,
        notes=notes,
    )


_VC_CAGE_NOTE = (
    "the cage-rate series is the BPFO series' own (BPFO = Z·FTF), which this band refuses as a "
    "varying compliance: no rolling-element defect's modulation"
)


def varying_compliance_rule(
    evidence: list[FamilyEvidence],
    band_lo_hz: float,
    floor_hz: float,
    resolution_hz: float = 0.0,
    cfg: DetectionConfig | None = None,
) -> list[FamilyEvidence]:
    """The outer-race family is not evidence in a band below the demodulation floor.

    A loaded healthy bearing's varying-compliance vibration repeats at the outer-race ball
    pass rate (Z·FTF = BPFO) and, with clearance, is sharp enough to look impulsive in the low
    bands that the pre-whitened kurtogram may choose; it produces no BPFI or BDF periodicity,
    and its cage-rate lines (elements of unequal load or size, BPFO = Z·FTF) are its own. Below
    ``floor_hz`` (``min_band_factor`` × the highest fault frequency) a BPFO series is therefore
    not a fault (Sawalhi & Randall 2008, §3 of physics.md), nor its cage-rate series a rolling
    element's modulation, while the other families keep the evidence it does not explain.
    """
    if band_lo_hz >= floor_hz * (1 - 1e-9):
        return evidence
    cfg = cfg or DetectionConfig()
    outer = next((e for e in evidence if e.fault == "outer"), None)
    vc_lines = np.array(
        [k * (outer.found_hz or outer.expected_hz) for k in range(1, 9)] if outer else []
    )
    out = []
    for ev in evidence:
        if ev.fault == "cage" and ev.detected and outer is not None and outer.detected:
            # the BPFO series' own cage-rate lines: its Z elements pass the load zone in turn
            # and the train repeats once per cage turn (BPFO = Z·FTF), so elements of unequal
            # load or size put lines at every k·FTF (verdict_cage.outer_cage's reason); refused
            # with the series, they are no rolling-element defect's modulation either
            ev = replace(ev, detected=False, score_db=0.0, explained_by="varying compliance",
                         notes=(*ev.notes, _VC_CAGE_NOTE))  # fmt: skip
        elif ev.fault != "outer" and ev.detected and outer is not None:
            # the other families' lines that the BPFO series explains are not their evidence
            if isinstance(ev, JointEvidence) and ev.joint is not None:
                from bearingdiag.diagnose.verdict import _explain_away_joint

                ev = _explain_away_joint(ev, outer, vc_lines, resolution_hz, cfg)
                if not ev.detected:
                    ev = replace(ev, explained_by="varying compliance")
        if ev.fault == "outer" and ev.detected:
            ev = replace(
                ev,
                detected=False,
                score_db=0.0,
                notes=(
                    *ev.notes,
                    f"band starts at {band_lo_hz:.0f} Hz, below {floor_hz:.0f} Hz: a "
                    "BPFO series there is what a healthy loaded bearing's varying compliance "
                    "makes",
                ),
            )
        out.append(ev)
    return out


def confidence(winner: FamilyEvidence, others: list[FamilyEvidence]) -> float:
    """Confidence of a fault verdict from the joint statistics.

    ``(1 − p)`` of the winner times its posterior share against the strongest other detected
    family that could be the verdict (not the cage beside a race or ball winner), taking each
    family's significance −log10 p as its log-likelihood ratio against the null (equal
    priors): ``1 / (1 + 10^((s₂ − s₁)/10))`` with s in dB (:func:`significance_db`).
    The calibration is checked on the simulated grid (``benchmarks/accuracy_sim.py``: of the
    calls at ≥ 0.9, the share that is right).
    A winner whose lines another family explains as well (``JointEvidence.share`` < 1: a ball
    verdict read from the cage-rate modulation alone, which a cage fault would also make)
    keeps only its share of the posterior.
    """
    conf = 1.0 - min(max(winner.p_value, 0.0), 1.0)
    conf *= min(max(float(getattr(winner, "share", 1.0)), 0.0), 1.0)
    if winner.fault != "cage":
        # cage-rate (FTF) lines come with race and ball faults (load modulation), and the cage
        # is never the verdict beside a race or rolling-element family (verdict.decide): it is
        # no alternative to the winner, whose posterior is shared with possible verdicts only
        others = [o for o in others if o.fault != "cage"]
    if others:
        s2 = max(o.score_db for o in others)
        conf *= rival_posterior(s2 - winner.score_db)
    return float(round(min(max(conf, 0.0), 1.0), 4))


def family_specs(
    *,
    bpfo_hz: float,
    bpfi_hz: float,
    bdf_hz: float,
    ftf_hz: float,
    shaft_hz: float,
    test_cage: bool = True,
    unit: FrequencyUnit = "Hz",
) -> list[FamilySpec]:
    """The families searched: outer (BPFO), inner (BPFI, ±f_s sidebands), ball (BDF = 2·BSF,
    ±FTF sidebands) and, when the record holds enough cage periods, cage (FTF).

    Slip gains (d f/f per unit cage lag s, physics.md §2.6): −1 for BPFO, BDF and FTF,
    +FTF/(f_s − FTF) for BPFI. ``unit``: "Hz", or "orders" when every frequency given is an
    order (the order domain); the notes say which.
    """
    gain_i = ftf_hz / (shaft_hz - ftf_hz) if shaft_hz > ftf_hz else 0.0
    specs = [
        FamilySpec("outer", bpfo_hz, None, -1.0, unit),
        FamilySpec("inner", bpfi_hz, shaft_hz, gain_i, unit),
        FamilySpec("ball", bdf_hz, ftf_hz, -1.0, unit),
    ]
    if test_cage:
        specs.append(FamilySpec("cage", ftf_hz, None, -1.0, unit))
    return specs


def other_windows(
    view: SESView, specs: list[FamilySpec], me: str, cfg: DetectionConfig
) -> np.ndarray:
    """Bins of the other families' harmonic windows (kept out of ``me``'s floor)."""
    mask = np.zeros(view.n, dtype=bool)
    for s in specs:
        if s.fault == me:
            continue
        for k in range(1, cfg.n_harmonics + 1):
            lo, hi = _window_bounds(k * s.f_hz, view, cfg)
            mask[lo : hi + 1] = True
    return mask


_MOVED = ("decide", "explain_away", "explains", "family_lines", "_explain_away_joint")


def __getattr__(name: str):
    """The family verdict moved to :mod:`bearingdiag.diagnose.verdict` (issue 13's size rule);
    its names stay reachable here."""
    if name in _MOVED:
        from bearingdiag.diagnose import verdict

        return getattr(verdict, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
