"""The per-band rule chain of :func:`bearingdiag.diagnose.families.detect_families`: every
family in one candidate band, then the rules that re-read the band in their order (random part,
carrier veto, load-zone rule, first harmonics, varying-compliance floor, slip, multiplicity;
docs/methods.md §4). The order is part of the method; each step is a function in
``band_rules``/``carrier``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

from bearingdiag.diagnose import carrier, detect
from bearingdiag.diagnose.band_rules import (
    _NOT_VC,
    _has_bpfo_series,
    _no_first_harmonics,
    _within_slip,
    load_zone_rule,
    random_part_gate,
)
from bearingdiag.diagnose.bands import Band
from bearingdiag.diagnose.race_comb import race_modulation_rule
from bearingdiag.diagnose.targeted import read_ungated, searched, with_multiplicity
from bearingdiag.report.result import FamilyEvidence


@dataclass(frozen=True)
class BandChain:
    """What the rule chain reads besides the band (:func:`band_evidence`).

    Attributes
    ----------
    specs : list of FamilySpec
    cfg : DetectionConfig
    p_eff : float
        The per-family, per-band false-alarm level (before the band's multiplicity).
    shaft_hz, shaft_unc_hz : float
        The analysed shaft frequency and its uncertainty (the frequency unit's).
    refined : bool
        The record's comb fixed the speed.
    gated : tuple of str
        The families the random-part and carrier tests gate.
    shaft_force : bool
        The record carries a rotating load (:func:`~bearingdiag.diagnose.families.rotating_load`).
    floor_hz : float
        The demodulation floor.
    in_orders : bool
    record_spectrum : Any
        In orders, the record's order spectrum for the first-harmonics test, else None.
    unit : str
    shaft_candidates_hz : tuple of float
        Shaft combs the record shows at speeds the analysis did not adopt (the frequency
        unit's), read by the random-part test.
    """

    specs: list
    cfg: Any
    p_eff: float
    shaft_hz: float
    shaft_unc_hz: float
    refined: bool
    gated: tuple[str, ...]
    shaft_force: bool
    floor_hz: float
    in_orders: bool
    record_spectrum: Any
    unit: str
    shaft_candidates_hz: tuple[float, ...] = ()


def band_evidence(name: str, band: Band, ch: BandChain) -> list[FamilyEvidence]:
    """Every family's evidence in the band ``name``, through the rule chain in its order.

    In a band whose SES has isolated transients gated out (``Band.gated_cell_hz``: the
    targeted band chosen for a family read through the gate, methods.md §4 item 6), the
    families the tests against a healthy bearing's own vibration gate (``ch.gated``:
    :func:`~bearingdiag.diagnose.targeted.mimicked_families`), and those indistinguishable
    from them (:func:`~bearingdiag.diagnose.targeted.read_ungated`), are read, and tested, on
    the same cell's SES without the gate: the gate takes out what hid a varying compliance
    as well as what hid a spall, so those tests and the series they test must read one
    record (review26 finding 5)."""
    evs = _chain(name, band, ch)
    if band.gated_cell_hz is None or band.random_part is None:
        return evs
    plain_of = read_ungated(ch.specs, ch.shaft_force, band.resolution_hz, ch.cfg)
    from bearingdiag.dsp.envelope import ses_from_rfft

    spec, n, fs, alpha_max = band.random_part.record_spectrum()
    lo, hi = band.gated_cell_hz
    ses = ses_from_rfft(spec, n, fs, (lo, hi), alpha_max_hz=alpha_max)
    plain = replace(
        band, amplitude=ses.amplitude, dc=ses.dc, alpha_hz=ses.alpha_hz, gated_cell_hz=None
    )
    again = {ev.fault: ev for ev in _chain(name, plain, ch)}
    return [again[ev.fault] if ev.fault in plain_of else ev for ev in evs]


def _chain(name: str, band: Band, ch: BandChain) -> list[FamilyEvidence]:
    """:func:`band_evidence` on one reading of the band."""
    specs, cfg, p_eff, shaft_hz = ch.specs, ch.cfg, ch.p_eff, ch.shaft_hz
    shaft_unc, refined, gated, shaft_force = ch.shaft_unc_hz, ch.refined, ch.gated, ch.shaft_force
    floor_hz, in_orders, record_spectrum, unit = (
        ch.floor_hz,
        ch.in_orders,
        ch.record_spectrum,
        ch.unit,
    )
    # a band chosen as the best of M cells by these families' evidence is tested at
    # p/M (Bonferroni over the cells; its p-values carry the factor, with_multiplicity), a
    # family read through the transient gate where it changed a cell at p/2M (searched)
    mult = searched(band, specs, shaft_force, cfg)
    view = detect.SESView(band.alpha_hz, band.amplitude, band.resolution_hz)
    evs = [
        detect.evaluate_family(
            view,
            s,
            other_windows=detect.other_windows(view, specs, s.fault, cfg),
            shaft_hz=shaft_hz,
            shaft_unc_hz=shaft_unc,
            p_fa=p_eff / mult[s.fault],
            band_method=name,
            cfg=cfg,
            speed_refined=refined,
        )
        for s in specs
    ]
    # below the floor a rotating load's varying compliance makes a dense deterministic
    # comb (k·BPFO ± m·f_s, k·BPFI ± m·f_s) that lands in every family's windows
    low = band.center_hz - band.bandwidth_hz / 2 < floor_hz * (1 - 1e-9)
    gated_b = tuple(s.fault for s in specs) if (shaft_force and low) else gated
    retest = any(ev.detected and ev.fault in gated_b for ev in evs)
    # the re-test's level: the largest factor of the families it re-tests (in the targeted
    # band they are read as the record is, factor M)
    p_band = p_eff / max((mult[f] for f in gated_b if f in mult), default=band.multiplicity)
    if retest and band.random_amplitude is not None:  # computed only when needed
        evs = random_part_gate(
            evs, band, specs, gated=gated_b, shaft_hz=shaft_hz,
            shaft_unc_hz=shaft_unc, p_fa=p_band, cfg=cfg, speed_refined=refined,
            other_shaft_hz=ch.shaft_candidates_hz,
        )  # fmt: skip
    # a defect's impacts ring the carriers above the band; varying compliance does not.
    # The targeted band is chosen *for* a family's series, so a healthy loaded bearing's
    # load-zone vibration (a BPFO series at low carriers) is chosen there as readily as a
    # defect's: in it the race families must show that property (a veto), elsewhere it
    # enters the confidence (carrier.carrier_share)
    part = band.random_part
    veto = cfg.carrier_gate or band.method == "targeted"
    # (in orders the same test in the envelope order spectrum above the band)
    orders_test = getattr(record_spectrum, "upper_test", None) if in_orders else None
    if veto and ((part is not None and not in_orders) or orders_test is not None):
        untested: list[str] = []  # less than an octave of carriers above: no test
        evs = carrier.carrier_breadth_gate(
            evs, band, specs, families=gated, shaft_hz=shaft_hz,
            shaft_unc_hz=shaft_unc, cfg=cfg, spectrum=None,
            upper_test=_recording_untested(
                orders_test, None if orders_test else part.record_spectrum(), untested),
        )  # fmt: skip
        if untested:
            evs = [_untested_above(ev, band) if ev.detected and ev.fault in gated
                              else ev for ev in evs]  # fmt: skip
    # at any carrier: a BPFO series at low carriers only with its first lines in the
    # record's spectrum is a loaded bearing's varying compliance (load_zone_rule; off:
    # the series keeps the share 1/2 of its confidence)
    if not low and _has_bpfo_series(evs):
        evs = load_zone_rule(
            evs, band, specs, record_spectrum=record_spectrum if in_orders
            else None, shaft_hz=shaft_hz, shaft_unc_hz=shaft_unc, cfg=cfg, unit=unit,
        )  # fmt: skip
    # below the demodulation floor a BPFO series is a loaded bearing's varying compliance;
    # where the band shows no BPFO series there is none to refuse or to explain lines with
    # unless the series lacks the first harmonics that are a varying compliance's strongest
    # lines (a spall's flat comb: _no_first_harmonics)
    refuse = _has_bpfo_series(evs)
    own = record_spectrum if in_orders else None
    if (
        refuse
        and low
        and (not in_orders or own is not None)
        and (
            _no_first_harmonics(evs, band, own)
            if own is not None
            else _no_first_harmonics(evs, band)
        )
    ):
        refuse = False
        evs = [
            replace(_with_note(ev, _NOT_VC), no_first_harmonics=True)
            if ev.fault == "outer" else ev
            for ev in evs
        ]  # fmt: skip
    if refuse:
        evs = detect.varying_compliance_rule(
            evs,
            band.center_hz - band.bandwidth_hz / 2,
            floor_hz,
            band.resolution_hz,
            cfg,
        )
    if low:
        evs = [_within_slip(ev, cfg.tolerance) for ev in evs]
    # a ball series on an undecidable race series' own comb, no stronger than its carriers,
    # is that race's modulation as much as a ball defect: not called (methods.md §7)
    evs = race_modulation_rule(evs, view, specs, float(band.alpha_hz[-1]), cfg)
    if band.multiplicity > 1:
        evs = [with_multiplicity(ev, mult[ev.fault], p_eff, band.multiplicity) for ev in evs]
    return evs


def _with_note(ev: FamilyEvidence, note: str) -> FamilyEvidence:
    return replace(ev, notes=(*ev.notes, note))


def _recording_untested(orders_test: Any, spectrum: Any, untested: list[str]) -> Any:
    """The carrier veto's test above a band (in orders ``orders_test``, else
    :func:`~bearingdiag.diagnose.carrier.upper_band_test` on the record's ``spectrum``), noting
    in ``untested`` the families it could not test (less than an octave above the band)."""

    def test(b: Band, s: detect.FamilySpec, sp: list[detect.FamilySpec], **kw: Any) -> Any:
        got = (
            orders_test(b, s, sp, **kw)
            if orders_test is not None
            else carrier.upper_band_test(b, s, sp, spectrum=spectrum, **kw)
        )
        if got is None:
            untested.append(s.fault)
        return got

    return test


def _untested_above(ev: FamilyEvidence, band: Band) -> FamilyEvidence:
    """A race series in a vetoed band (the targeted band) with less than an octave of carriers
    above it (every cell above the floor of a 12 kHz record; the top cells at 50 kHz): the
    veto has nothing to test, so it neither refuses nor clears the series, and the evidence
    says so. The detection and its confidence stand (the carrier share has nothing to test
    either): refusing it would lose every race fault such a band holds, and halving its
    confidence (the share 0.5 of a series with nothing above it) moved 13 right calls of the
    quick grid from 1.0 to 0.5 — sharp 0.18 mm outer spalls whose best cell is the top one at
    50 kHz, far above the low carriers a healthy bearing's load-zone vibration reaches — and
    removed no false alarm (validation.md, "The targeted band")."""
    top = band.center_hz + band.bandwidth_hz / 2
    note = (
        f"the carriers above the band (from {top:.0f} Hz) span less than an octave below fs/2: "
        "the carrier veto has nothing to test there"
    )
    return replace(ev, notes=(*ev.notes, note))
