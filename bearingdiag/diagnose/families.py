"""Stage 2 of :func:`~bearingdiag.diagnose.pipeline.analyze`: candidate bands, then the
fault families in each band and the verdict.

Bands: :func:`~bearingdiag.diagnose.bands.candidate_bands` (fast kurtogram, cepstrally
pre-whitened full band), their squared envelope spectra in Hz or, when the speed varies, in
orders (:mod:`~bearingdiag.diagnose.order_domain`). Families:
:func:`~bearingdiag.diagnose.detect.evaluate_family` in every band; the best band per family
among impulsive bands; the strongest family wins and explains the others away
(physics.md §4.6; Randall & Antoni 2011; Smith & Randall 2015).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from bearingdiag.bearing.geometry import POINT_CONTACT_EXPONENT
from bearingdiag.diagnose import carrier, detect, verdict
from bearingdiag.diagnose import order_carrier as oc
from bearingdiag.diagnose import turning_zone as tz
from bearingdiag.diagnose.band_chain import BandChain, band_evidence
from bearingdiag.diagnose.band_rules import (
    _OrderSpectrum,
)
from bearingdiag.diagnose.bands import Band, candidate_bands
from bearingdiag.diagnose.config import WHITENED_METHODS, AnalysisConfig
from bearingdiag.diagnose.joint import FrequencyUnit
from bearingdiag.diagnose.joint_evidence import candidate_comb_check
from bearingdiag.diagnose.joint_shaft import SUPPLY_HARMONICS, on_supply_comb, supply_note
from bearingdiag.diagnose.significance import band_key, posterior_at_the_cap, tied_caveat
from bearingdiag.diagnose.targeted import mimicked_families
from bearingdiag.report.result import FamilyEvidence

if TYPE_CHECKING:
    from bearingdiag.diagnose.machine import SupplyLine

#: a shaft line this far over its floor is a discrete component (machine.py's criterion)
MACHINE_PROMINENT_DB = 20.0


@dataclass
class BandStage:
    """The candidate bands and what the band search found."""

    bands: dict[str, Band]
    kurtogram: Any
    #: the lowest band edge the demodulation allows (Hz)
    f_lo_hz: float
    #: every frequency / ``per``: 1 in Hz, the mean shaft frequency (Hz) in the order domain
    per: float


@dataclass
class Detection:
    """The verdict (a mapping the result assembles), the evidence, and the winning band."""

    diagnosis: dict[str, Any]
    evidence: list[FamilyEvidence]
    win_band: str | None
    #: the candidate bands, back in Hz
    bands: dict[str, Band]


def band_stage(
    x: np.ndarray,
    fs: float,
    f_max_hz: float,
    shaft_hz: float,
    opts: AnalysisConfig,
    *,
    sdec: Any = None,
    ses_average: Any = None,
    spec: np.ndarray | None = None,
    fault_hz: Any = None,
) -> BandStage:
    """The candidate bands; their SES averaged over a long record's blocks (``ses_average``),
    or turned into envelope order spectra along ``sdec.curve`` when the analysis runs in orders.
    ``spec``: ``scipy.fft.rfft(x)`` if the caller has it (only read). ``fault_hz``: the
    corrected fault frequencies (``bpfo_hz``, ``bpfi_hz``, ``bdf_hz``, ``ftf_hz``), which
    the ``targeted`` band is chosen for (not computed without them)."""
    from bearingdiag.diagnose import order_domain as _od

    in_orders = sdec is not None and sdec.order_domain
    fams = None
    if fault_hz is not None and "targeted" in opts.bands:
        # the three fault families (the cage's FTF lines lie among the shaft's)
        fams = detect.family_specs(
            bpfo_hz=float(fault_hz.bpfo_hz), bpfi_hz=float(fault_hz.bpfi_hz),
            bdf_hz=float(fault_hz.bdf_hz), ftf_hz=float(fault_hz.ftf_hz), shaft_hz=shaft_hz,
            test_cage=False,
        )  # fmt: skip
    # the targeted band gated where its SES is what is read (diagnose/bands.py, methods.md §4
    # item 6: the order-domain and block-averaged readings are not gated)
    bands, kg, f_lo, alpha_max = candidate_bands(
        x, fs, f_max_hz, shaft_hz, opts, spec=spec, families=fams,
        gate=not in_orders and ses_average is None,
    )  # fmt: skip
    if ses_average is not None and not in_orders:  # a long record: SES averaged over blocks
        # the low band keeps this block's SES: the block average is taken on the raw spectra,
        # which still hold the shaft-synchronous lines its SES must be without
        low = bands.pop("kurtogram-low", None)
        bands = ses_average(bands, fs)
        if low is not None:
            bands["kurtogram-low"] = low
    for name, b in bands.items():
        # the random-part SES is of this block in Hz: it pairs with an SES on the same bins only
        # (none in orders, where a varying speed smears the discrete lines it removes)
        if b.random_part is not None and (in_orders or not b.random_part.pairs_with(b)):
            bands[name] = replace(b, random_part=None)
    # in the order domain the same detector reads orders: every frequency / f_s, f_s = 1
    per = shaft_hz if in_orders else 1.0
    if in_orders:
        import scipy.fft as sfft

        max_order = alpha_max / shaft_hz
        if ses_average is not None and hasattr(ses_average, "orders"):  # a long record
            return BandStage(ses_average.orders(bands, fs, max_order), kg, f_lo, per)
        if spec is None:
            spec = sfft.rfft(x)
        for name in list(bands):
            white = name in WHITENED_METHODS
            bands[name] = _od.order_band(
                bands[name], spec, x.size, fs, sdec.curve, max_order, whiten=white
            )
        del spec
    return BandStage(bands, kg, f_lo, per)


def detection_stage(
    bs: BandStage,
    freqs: Any,
    span: Any,
    *,
    refined: bool,
    opts: AnalysisConfig,
    x: np.ndarray,
    fs: float,
    sdec: Any = None,
    spec: np.ndarray | None = None,
    load_exponent: float | None = None,
    shaft_candidates: tuple = (),
) -> Detection:
    """Families in every band, the verdict (orders documented when in orders), machine hints;
    the evidence and bands come back in Hz (severity and plots read Hz at the mean speed).
    ``spec``: ``scipy.fft.rfft(x)`` if the caller has it (read only; the order spectrum of the
    first-harmonics test starts from it). ``load_exponent``: the bearing's Hertz
    load–deflection exponent n (:attr:`~bearingdiag.bearing.geometry.Bearing.load_exponent`;
    None: unknown), which decides where a spall's flat comb below the floor stays detected
    (:func:`flat_comb_applies`). ``shaft_candidates``: the speed stage's
    (:attr:`~bearingdiag.diagnose.speed_resolution.SpeedResolution.shaft_candidates`; not
    read in orders)."""
    from bearingdiag.diagnose import order_domain as _od
    from bearingdiag.diagnose.machine import machine_hints, record_lines

    in_orders = sdec is not None and sdec.order_domain
    per, bands = bs.per, bs.bands
    fr = freqs.corrected
    if in_orders:
        shaft_candidates = ()
    # the shaft-order lines, read once: the rotating-load test and the machine hints share them
    # (at constant speed only: a varying speed smears the shaft orders in a plain spectrum);
    # a shaft comb the record shows at a speed the analysis did not adopt carries the same
    # rotating load (its 1x-3x lines lie 1-2 bins off the stated orders)
    # and the supplies whose lines the record shows (supply_comb_check), from the same spectrum
    combs = [c.f_hz for c in shaft_candidates]
    every, supply = (
        record_lines(x[: opts.kurtogram_max_samples], fs, (float(fr.shaft_hz), *combs),
                     opts.mains_hz)
        if not in_orders
        else ([()], ())
    )  # fmt: skip
    lines = every[0]
    force = any(rotating_load(ls, MACHINE_PROMINENT_DB) for ls in every)
    turning = any(rotating_load(ls, MACHINE_PROMINENT_DB, orders=(1.0,)) for ls in every)
    # in orders the first-harmonics test reads the record's order spectrum (the bands' random
    # part, a spectrum in Hz, is dropped there): computed only if a BPFO series asks for it
    lines_in = (
        _OrderSpectrum(x, fs, sdec.curve, float(fr.bpfo_hz) / per, spec=spec) if in_orders else None
    )
    diagnosis, evidence, win_band = detect_families(
        bands, freqs, test_cage=span.test_cage, resolved=span.resolved, short=span.short,
        refined=refined, opts=opts, per=per, unit="orders" if in_orders else "Hz",
        floor_hz=bs.f_lo_hz, shaft_force=force, turning_load=turning, record_spectrum=lines_in,
        load_exponent=load_exponent, shaft_candidates=shaft_candidates, supply_lines=supply,
    )  # fmt: skip
    if in_orders and span.resolved and not span.short:
        diagnosis["domain"] = "order"
        diagnosis["orders"] = _od.orders_doc(evidence)
        if not sdec.usable:
            diagnosis = {"fault": "unknown", "also_detected": [], "confidence": None,
                         "reason": sdec.reason, "domain": "order",
                         "orders": diagnosis["orders"]}  # fmt: skip
    if in_orders:
        evidence = [_od.to_hz(e, per) for e in evidence]
        bands = {  # severity and plots read Hz (at the mean speed)
            k: _od.replace(bd, alpha_hz=bd.alpha_hz * per, resolution_hz=bd.resolution_hz * per)
            for k, bd in bands.items()
        }
    # shaft-synchronous lines: machine hints beside the bearing verdict, never instead of it
    hints = machine_hints(lines=lines) if lines else ()
    diagnosis["machine_hints"] = hints
    return Detection(diagnosis, evidence, win_band, bands)


def detect_families(
    bands: dict[str, Band],
    freqs: Any,
    *,
    test_cage: bool,
    resolved: bool,
    short: bool,
    refined: bool,
    opts: AnalysisConfig,
    per: float = 1.0,
    unit: FrequencyUnit = "Hz",
    floor_hz: float = 0.0,
    shaft_force: bool = False,
    turning_load: bool = False,
    record_spectrum: Any = None,
    load_exponent: float | None = None,
    shaft_candidates: tuple = (),
    supply_lines: tuple[SupplyLine, ...] = (),
) -> tuple[dict[str, Any], list[FamilyEvidence], str | None]:
    """Every family in every candidate band, then the verdict (``unknown`` when ``short``).

    The per-band rule chain (random part, carrier veto, load-zone rule, first harmonics, VC
    floor, slip, multiplicity) is one ordered sequence whose order is part of the method
    (docs/methods.md §4): :func:`~bearingdiag.diagnose.band_chain.band_evidence`.

    ``per``, ``unit``: every frequency is divided by ``per`` (1 in Hz, the mean shaft
    frequency in Hz in the order domain) and counted in ``unit`` ("Hz" or "orders"; the notes
    say which).
    ``shaft_force``: the record carries a shaft-synchronous (rotating) load
    (:func:`rotating_load`), so the inner-race family is tested against the record's random
    part as the outer-race family always is (:func:`random_part_gate`).
    ``record_spectrum``: in the order domain (``unit`` "orders"), a callable returning the record's
    order spectrum as ``(rfft, n, samples per rev)`` for the first-harmonics test
    (:func:`_no_first_harmonics`); in Hz the bands' random part carries the record's spectrum.
    ``load_exponent``: the bearing's Hertz exponent n (:func:`flat_comb_applies`).
    ``shaft_candidates``: other shaft speeds the record may turn at (Hz; :func:`decide`).
    ``supply_lines``: the supply's lines the record shows (:func:`decide`)."""
    c = freqs.corrected
    specs = detect.family_specs(
        bpfo_hz=float(c.bpfo_hz) / per,
        bpfi_hz=float(c.bpfi_hz) / per,
        bdf_hz=float(c.bdf_hz) / per,
        ftf_hz=float(c.ftf_hz) / per,
        shaft_hz=float(c.shaft_hz) / per,
        test_cage=test_cage,
        unit=unit,
    )
    if unit == "Hz" and per != 1.0:
        raise ValueError(f"frequencies divided by {per} are not in Hz")
    in_orders = unit == "orders"
    cfg = opts.detection
    p_eff = cfg.p_fa / (len(specs) * len(bands))
    shaft_hz = float(c.shaft_hz) / per
    shaft_unc = shaft_hz * (0.001 if refined else 0.003)
    gated = mimicked_families(shaft_force)
    chain = BandChain(specs, cfg, p_eff, shaft_hz, shaft_unc, refined, gated, shaft_force,
                      floor_hz, in_orders, record_spectrum, unit,
                      tuple(float(c.f_hz) / per for c in shaft_candidates))  # fmt: skip
    per_band = (
        {name: band_evidence(name, band, chain) for name, band in bands.items()} if resolved else {}
    )
    if resolved:
        diagnosis, evidence, win_band = decide(
            per_band, bands, specs, opts, gated=gated, shaft_unc_hz=shaft_unc, orders=in_orders,
            load_exponent=load_exponent, shaft_candidates=shaft_candidates,
            supply_lines=supply_lines, turning_floor_hz=floor_hz if turning_load else None,
            order_spectrum=record_spectrum if in_orders else None,
        )  # fmt: skip
    else:
        diagnosis, evidence, win_band = {"fault": "none", "also_detected": []}, [], None
    if short:  # the statistics stay, for information; the verdict is withheld
        diagnosis = {
            "fault": "unknown",
            "also_detected": [],
            "confidence": None,
            "reason": f"record shorter than {opts.min_periods} periods of the slowest fault "
            "frequency",
        }
    return diagnosis, evidence, win_band


def supply_comb_check(
    ev: FamilyEvidence, band: Band, supply_lines: tuple[SupplyLine, ...], opts: AnalysisConfig
) -> FamilyEvidence:
    """A detected series on the harmonics of a supply the record shows by a line that is not
    the series' own (``supply_lines``, of ``opts.mains_hz``: :func:`~bearingdiag.diagnose.
    machine.supply_seen`) at the SES resolution of ``band``: ``explained_by`` "supply
    harmonics" with the reason (never called, :func:`bearingdiag.diagnose.verdict.decide`);
    any other series unchanged. One decision for every record, whatever its speed, stated or refined
    (:func:`~bearingdiag.diagnose.joint_shaft.on_supply_comb`; methods.md §6, "Electrical
    lines"). In Hz only: a varying speed's order spectrum smears the supply's fixed lines."""
    jt = getattr(ev, "joint", None)
    f0 = None if jt is None else jt.f0_hz
    if not ev.detected or ev.explained_by is not None or f0 is None:
        return ev
    res = float(band.resolution_hz)
    cfg = opts.detection
    guard = cfg.shaft_guard_bins * res
    top = float(band.alpha_hz[-1])
    f_sup = on_supply_comb(f0, top, cfg.joint.n_harmonics, supply_lines, guard)
    if f_sup is None:
        return ev
    note = supply_note(f0, f_sup, res)
    return replace(ev, explained_by=SUPPLY_HARMONICS, notes=(*ev.notes, note))


def rotating_load(lines, prominent_db: float, orders: tuple[float, ...] = (1.0, 2.0, 3.0)) -> bool:
    """True when the record carries a shaft-synchronous force: one of the ``orders`` (1–3: the
    imbalance, bent-shaft and misalignment orders, ISO 13373-3) stands ``prominent_db`` over
    its floor (``lines``: :func:`~bearingdiag.diagnose.machine.shaft_lines`). With ``orders``
    (1,): a force turning with the shaft (:mod:`~bearingdiag.diagnose.turning_zone`)."""
    return any(ln.prominence_db >= prominent_db for ln in lines if ln.order in orders)


def decide(
    per_band: dict[str, list[FamilyEvidence]],
    bands: dict[str, Band],
    specs: list[detect.FamilySpec],
    opts: AnalysisConfig,
    *,
    gated: tuple[str, ...] = ("outer",),
    shaft_unc_hz: float = 0.0,
    orders: bool = False,
    load_exponent: float | None = None,
    shaft_candidates: tuple = (),
    supply_lines: tuple[SupplyLine, ...] = (),
    turning_floor_hz: float | None = None,
    order_spectrum: _OrderSpectrum | None = None,
) -> tuple[dict[str, Any], list[FamilyEvidence], str | None]:
    """Best band per family among impulsive bands; strongest family wins; explain away; the
    winner's share against a healthy bearing's varying compliance (``gated`` families,
    :func:`~bearingdiag.diagnose.carrier.carrier_share`) enters its confidence. ``orders``:
    the bands are in orders, where ``order_spectrum`` (``band_rules._OrderSpectrum``) tests
    the carriers above (:func:`~bearingdiag.diagnose.order_carrier.order_carrier_share`).
    ``load_exponent``: the bearing's Hertz exponent n; an outer-race flat comb below the floor
    stays detected in a band that is not impulsive where :func:`flat_comb_applies`.
    ``shaft_candidates``: at a speed the record did not confirm, the other shaft speeds it may
    turn at; a series on one's harmonics is never called (:func:`~bearingdiag.diagnose.
    joint_evidence.candidate_comb_check`). ``supply_lines``: the supply's lines the record
    shows (:func:`~bearingdiag.diagnose.machine.supply_seen`); a series on the harmonics of
    one that is not its own is never called either, at any speed (:func:`supply_comb_check`).
    ``turning_floor_hz``: the demodulation floor when the record shows a force turning with
    the shaft (None otherwise: :func:`~bearingdiag.diagnose.turning_zone.turning_zone_caveat`)."""
    spec_of = {s.fault: s for s in specs}
    flat_on = flat_comb_applies(opts.detection.flat_comb_ungated, load_exponent)
    flat_note = _FLAT_NOTE_POINT if is_point_contact(load_exponent) else _FLAT_NOTE
    best: dict[str, FamilyEvidence] = {}
    cands_of: dict[str, list[FamilyEvidence]] = {}  # family → its bands in order
    flat_kept: set[tuple[str, str]] = set()  # (family, band) kept by flat_comb_ungated
    for fam in spec_of:
        cands = []
        for name, evs in per_band.items():
            ev = next(e for e in evs if e.fault == fam)
            if shaft_candidates and ev.detected:
                ev = candidate_comb_check(
                    ev, shaft_candidates, resolution_hz=bands[name].resolution_hz,
                    top_hz=float(bands[name].alpha_hz[-1]), cfg=opts.detection,
                )  # fmt: skip
            if supply_lines and ev.detected and not orders:
                ev = supply_comb_check(ev, bands[name], supply_lines, opts)
            if ev.detected and not bands[name].z >= opts.impulsive_z:
                z = f"band '{name}' is not impulsive (z = {bands[name].z:.1f})"
                keep = opts.detection.random_carrier and verdict.random_carrier(ev, bands[name])
                flat = flat_on and fam == "outer" and ev.no_first_harmonics
                if keep:  # impacts in noise (an option, off by default)
                    ev = _with_note(ev, z + verdict.RANDOM_CARRIER_NOTE)
                elif flat:  # a spall's flat comb below the floor (point contacts by default)
                    ev = _with_note(ev, z + flat_note)
                    flat_kept.add((fam, ev.band_method))
                else:
                    ev = _with_note(replace(ev, detected=False, score_db=0.0), z)
            cands.append(ev)
        # a series refused as the load zone's varying compliance is the one shown (its note);
        # the supply's comb is no evidence of the family: another band's series comes first
        cands.sort(key=band_key, reverse=True)
        best[fam], cands_of[fam] = cands[0], cands
    ball_by_band = {name: e for name, evs in per_band.items() for e in evs if e.fault == "ball"}
    res_hz = _resolution(bands, best)
    diag, final, winner = verdict.decide(
        best, specs, res_hz, opts.detection, ball_by_band=ball_by_band
    )
    if winner is None:
        diag["confidence"] = none_confidence(best)
        return diag, final, None
    shaft = next((s.f_mod_hz for s in specs if s.fault == "inner"), None) or 0.0

    tested: dict[int, FamilyEvidence] = {}  # each evidence's carrier test, made once

    def share_of(ev: FamilyEvidence) -> FamilyEvidence:
        if id(ev) not in tested:
            tested[id(ev)] = carrier.carrier_share(
                ev, bands[ev.band_method], specs, families=gated, shaft_hz=shaft,
                shaft_unc_hz=shaft_unc_hz, cfg=opts.detection,
            )  # fmt: skip
        return tested[id(ev)]

    others = [e for e in final if e.fault in diag["also_detected"]]
    if isinstance(winner, detect.JointEvidence):
        won = share_of(winner)
        if orders:  # the carrier test in orders (order_carrier), untested: 1/2
            won = oc.order_carrier_share(won, bands[won.band_method], specs, order_spectrum,
                                         shaft_hz=shaft, shaft_unc_hz=shaft_unc_hz,
                                         cfg=opts.detection)  # fmt: skip
        own_ev = next((c for c in cands_of[won.fault] if c.band_method == won.band_method), None)
        above: list[bool] = []  # the own band's carrier test found the series (only if tied)

        def band_share(e: FamilyEvidence) -> tuple[float, str | None]:
            if e is not own_ev and not above:
                above.append(
                    own_ev is not None and won.fault in gated and not orders
                    and _found_above(own_ev, bands[own_ev.band_method], share_of, opts)
                )  # fmt: skip
            return _band_share(e, share_of, carriers=e is own_ev or not above[0])

        # beyond the p the null supports, the caveat of every tied band's test
        won = tied_caveat(won, cands_of[won.fault], band_share)
        if turning_floor_hz is not None:
            won = tz.turning_zone_caveat(won, bands, cands_of["inner"], turning_floor_hz,
                                         load_exponent)  # fmt: skip
        final = [won if e is winner else e for e in final]
        winner = won
        diag["confidence"] = posterior_at_the_cap(winner, others, detect.confidence)
    else:
        diag["confidence"] = confidence(winner, others)
        if orders and winner.no_first_harmonics:
            diag["confidence"] = float(round(diag["confidence"] * oc.UNTESTED_SHARE, 4))
        if turning_floor_hz is not None and winner.fault == "inner":
            share = tz.turning_zone_share(winner, bands, cands_of["inner"], load_exponent)
            diag["confidence"] = float(round(diag["confidence"] * share, 4))
    if (winner.fault, winner.band_method) in flat_kept:
        diag["confidence"] = min(diag["confidence"], _FLAT_CAP)
    return diag, final, winner.band_method


def _found_above(ev, band: Band, share_of, opts: AnalysisConfig) -> bool:
    """Whether the carrier test of ``ev``'s band was made and found its series in the whitened
    carriers above the band (share kept whole, :func:`~bearingdiag.diagnose.carrier.
    carrier_share`): impacts ring them, a varying compliance does not. Then another tied
    band's carriers above, higher up, that hold nothing of the series are no caveat: they lie
    beyond the modes the impacts ring (:func:`~bearingdiag.diagnose.significance.tied_caveat`;
    review27 finding 2: the quick grid's wide 0.53 mm spalls at 0 dB, 1.00 -> 0.50 on the
    kurtogram band's carriers 4167-25000 Hz, above the mode)."""
    if not isinstance(ev, detect.JointEvidence) or ev.load_zone == "kept":
        return False
    part = band.random_part
    if ev.carriers_above is None and (
        part is None
        or carrier.upper_band_hz(band, part.record_spectrum()[2], opts.detection.carrier_gap_octave)
        is None
    ):
        return False
    return float(share_of(ev).share) >= 0.99 * float(ev.share)


def _band_share(ev: FamilyEvidence, share_of, carriers: bool = True) -> tuple[float, str | None]:
    """A band's share of the confidence by the tests made there (:func:`~bearingdiag.diagnose.
    significance.tied_caveat`), with the note of the test that cut it: its own ``share`` (the
    load-zone rule's 1/2 where it found the varying compliance's first lines, the slip window's
    1/2) times the carrier share (``share_of``, :func:`~bearingdiag.diagnose.carrier.
    carrier_share`: the series absent from the carriers above the band). A share that stands
    for a test not made — a flat comb kept in a band that is not impulsive, the order domain's
    untested carriers (:func:`~bearingdiag.diagnose.order_carrier.untested_share`), carriers
    above less than an octave — is the band's own reading and no evidence about the record:
    it does not count here. ``carriers``
    False: the carrier share is left out (the winner's own band found the series above it,
    :func:`_found_above`)."""
    known = float(getattr(ev, "share", 1.0)) if ev.explained_by is None else 0.0
    why = next((n for n in reversed(ev.notes) if "share" in n), None) if known < 1.0 else None
    if not isinstance(ev, detect.JointEvidence) or not carriers:
        return known, why
    tested = share_of(ev)
    factor = min(float(tested.share) / max(float(ev.share), 1e-12), 1.0)
    if factor < 1.0 and len(tested.notes) > len(ev.notes):
        why = tested.notes[-1]
    return known * factor, why


def is_point_contact(load_exponent: float | None) -> bool:
    """True when the bearing's Hertz load–deflection exponent is a point contact's,
    :data:`~bearingdiag.bearing.geometry.POINT_CONTACT_EXPONENT` (balls, n = 3/2; Harris &
    Kotzalas Ch. 6); False for a line contact (n = 10/9) or an unknown one."""
    return load_exponent is not None and abs(load_exponent - POINT_CONTACT_EXPONENT) < 1e-9


def flat_comb_applies(option: bool | None, load_exponent: float | None) -> bool:
    """Whether an outer-race series below the demodulation floor without a varying
    compliance's first harmonics (a spall's flat comb, :func:`_no_first_harmonics`) stays
    detected in a band that is not impulsive: the one place this is decided.

    ``option`` is ``detection.flat_comb_ungated``: True on every bearing, False never, None
    (the default) where the contact is a point contact (``load_exponent`` n = 3/2,
    :func:`is_point_contact`). The alternative explanation of such a comb is a healthy
    bearing's load-zone entry, an impact train at BPFO. Its impulsiveness is the contact
    law's: the entering element's stiffness dQ/dδ = nKδ^(n−1) is ∝ δ^(1/9) for a line
    contact, almost a step at the onset, and ∝ δ^(1/2) → 0 for a point contact, a smooth
    onset. In the 5-DOF simulator, noise-free, the healthy bearing's content above 2 kHz is
    about 49 dB below its own 0.18 mm outer-spall twin's for the two ball bearings
    (SKF 6205, NSK 6203) and 28 to 1 dB below it for the three roller units
    (``benchmarks/sim_entry_shock.py --versus-twin``; docs/validation.md "Sensitivity below
    the floor", session 20): a ball bearing's entry makes no impulsive
    BPFO comb at the carriers, a roller unit's does (FAG 807811's three healthy alarms under
    the option, ``benchmarks/first_harmonics_null.py``). An unknown contact keeps the rule
    off."""
    if option is not None:
        return bool(option)
    return is_point_contact(load_exponent)


#: why a series in a band that is not impulsive stays detected, on a line (roller) contact
#: (option ``flat_comb_ungated`` true)
_FLAT_NOTE = (
    "; kept (option flat_comb_ungated): a BPFO series below the floor without the first "
    "harmonics of a varying compliance; possibly a healthy roller's load-zone entry, which "
    "the record cannot tell from a spall there: confidence at most 0.5"
)

#: the same on a point (ball) contact, where the rule is on by default
_FLAT_NOTE_POINT = (
    "; kept (a point contact, flat_comb_ungated): a BPFO series below the floor without the "
    "first harmonics of a varying compliance, the flat comb of a wide spall; a ball's Hertz "
    "contact (n = 3/2, Harris & Kotzalas Ch. 6) stiffens from zero as it enters the load "
    "zone, so a healthy ball bearing's entry is smooth and rings no BPFO comb at the carriers "
    "(simulated: about 49 dB below a spall above 2 kHz, docs/validation.md); the "
    "band is not impulsive: confidence at most 0.5"
)

#: detection.flat_comb_ungated: the confidence of a series the rule keeps is at most even
#: odds. Such a series is an impact train at BPFO below the floor in a band that is not
#: impulsive, without first harmonics, at low carriers. On a line contact a wide spall and a
#: healthy bearing's load-zone entry both make it, and nothing measured in the record
#: separates the two (the two-edge pattern of the load zone, the envelope's harmonic decay, a
#: healthy twin's modulation depth: ``benchmarks/load_zone_edges.py``, validation.md). On a
#: point contact that alternative is absent (:func:`flat_comb_applies`), but what is left is
#: the same evidence: one series in a band the impulsiveness test refused, with nothing in
#: the carriers above it to confirm impacts (the carrier share's untested case, also 0.5),
#: so the cap stays: the kept series is a detection, its confidence no more than even.
_FLAT_CAP = 0.5


def _resolution(bands: dict[str, Band], best: dict[str, FamilyEvidence]) -> float:
    return min(bands[e.band_method].resolution_hz for e in best.values())


def _with_note(ev: FamilyEvidence, note: str) -> FamilyEvidence:
    return replace(ev, notes=(*ev.notes, note))


def confidence(winner: FamilyEvidence, others: list[FamilyEvidence]) -> float:
    """1 − p of the weakest passing harmonic, shrunk by the runner-up's share of the score."""
    passing = [h for h in winner.harmonics if h.passed]
    ratios = [10 ** (h.margin_db / 20) for h in passing]
    worst = min(ratios) if ratios else 1.0
    p = detect.rayleigh_p_value(worst, 50)
    conf = 1.0 - p
    if winner.sidebands_confirmed:
        conf = 1.0 - (1.0 - conf) * 0.5
    if others:
        s2 = max(o.score_db for o in others)
        conf *= winner.score_db / (winner.score_db + s2)
    return float(round(min(max(conf, 0.0), 1.0), 4))


def none_confidence(best: dict[str, FamilyEvidence]) -> float:
    """Confidence in 'none': how far the strongest family is below its threshold."""
    gaps = []
    for e in best.values():
        h = e.harmonics[0] if e.harmonics else None
        if h is not None and math.isfinite(h.margin_db):
            gaps.append(h.threshold_db - h.margin_db)
    if not gaps:
        return 0.5
    g = min(gaps)
    return float(round(1.0 / (1.0 + math.exp(-g / 2.0)), 4))
