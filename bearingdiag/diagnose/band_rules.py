"""Rules a family's evidence in one candidate band must pass before the verdict (split from
:mod:`~bearingdiag.diagnose.families`, issue 13's size rule; behaviour unchanged): the
random-part re-test of the race families, the varying-compliance exception for a series without
first harmonics (in Hz and in orders), the slip range below the demodulation floor, and the
load-zone rule at any carrier (:func:`load_zone_rule`: low carriers only *and* first lines;
the prediction it reads, :func:`~bearingdiag.diagnose.upper_prediction.expected_upper_p`, is in
its own module).
References: Antoni & Randall, MSSP 16 (2002) 423; Randall & Antoni, MSSP 25 (2011) 485;
Sunnersjö, J. Sound Vib. 58 (1978) 363; Fyfe & Munck, MSSP 11 (1997) 187.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from bearingdiag.diagnose import carrier, detect, verdict
from bearingdiag.diagnose.bands import Band
from bearingdiag.diagnose.joint import FrequencyUnit
from bearingdiag.diagnose.upper_prediction import expected_upper_p
from bearingdiag.dsp.envelope import EnvelopeShape, envelope_shape
from bearingdiag.report.result import FamilyEvidence, UpperCarrierTest


def _with_note(ev: FamilyEvidence, note: str) -> FamilyEvidence:
    return replace(ev, notes=(*ev.notes, note))


def random_part_gate(
    evs: list[FamilyEvidence],
    band: Band,
    specs: list[detect.FamilySpec],
    *,
    gated: tuple[str, ...],
    shaft_hz: float,
    shaft_unc_hz: float,
    p_fa: float,
    cfg: detect.DetectionConfig,
    speed_refined: bool = False,
    other_shaft_hz: tuple[float, ...] = (),
) -> list[FamilyEvidence]:
    """A race family is a fault only if its series is also in the record's random part.

    A healthy bearing's deterministic vibration mimics the race families: under the fixed load
    (gravity at least) its varying compliance repeats at BPFO; under a load that turns with
    the shaft (residual unbalance, a bent shaft, misalignment) its load zone turns with the
    inner ring and the same vibration repeats at BPFI with ±f_s sidebands. Both are discrete
    lines in the record's spectrum, and the beats between lines make the series in any
    envelope spectrum; a localized defect's impacts carry random slip, so their series
    survives the removal of the discrete lines (Antoni & Randall 2002; Randall & Antoni 2011,
    §2.2). A family of ``gated`` detected in ``band`` is therefore re-tested in the SES of the
    band's random part (``Band.random_amplitude``): its harmonics without the strongest of them
    must still reach ``confirm_p`` there (the confirmation the family already passed in the
    full SES; what a deterministic comb leaves in the random part is at most a few sidebands).
    If they do not, the family is not detected, and the lines it explains are no evidence of a
    weaker family (as
    :func:`~bearingdiag.diagnose.detect.varying_compliance_rule` does below the floor).

    ``other_shaft_hz``: the shaft combs the record shows at speeds the analysis did not adopt
    (:attr:`~bearingdiag.diagnose.speed_resolution.SpeedResolution.shaft_candidates`). The
    re-test masks a line near a shaft harmonic that carries a modulation's mirror
    (:func:`~bearingdiag.diagnose.joint_shaft.shaft_mirror`), and which harmonics those are
    depends on the speed: a comb the record shows is as much the record's discrete part at its
    own speed as at the analysed one, so the series must survive the re-test at every speed the
    record may turn at (the largest p). Session 24: with the stated speed 1 % high, a healthy
    ADI record's line series at 247.7 Hz (0.9 % below the true 5th shaft harmonic, whose mirror
    masks it at the true speed) survived the re-test at the stated speed only and became
    "inner" (review 23, finding 6).
    """
    view = detect.SESView(band.alpha_hz, band.random_amplitude, band.resolution_hz)
    spec_of = {s.fault: s for s in specs}
    ftf = next((s.f_mod_hz for s in specs if s.fault == "ball"), None)
    out = list(evs)
    for i, ev in enumerate(evs):
        s = spec_of[ev.fault]
        if not (ev.detected and ev.fault in gated):
            continue
        p_h = 0.0
        others = detect.other_windows(view, specs, s.fault, cfg)  # the same at every speed
        for f_s in (shaft_hz, *other_shaft_hz):
            again = detect.evaluate_family(
                view,
                s,
                other_windows=others,
                shaft_hz=f_s,
                shaft_unc_hz=shaft_unc_hz * f_s / shaft_hz,
                p_fa=p_fa,
                band_method=ev.band_method,
                cfg=cfg,
                speed_refined=speed_refined,
            )
            jt = getattr(again, "joint", None)
            p_h = max(p_h, jt.p_harmonics if jt is not None else (0.0 if again.detected else 1.0))
            if p_h >= cfg.joint.confirm_p:
                break
        if p_h < cfg.joint.confirm_p:
            if isinstance(ev, detect.JointEvidence):  # a random carrier (verdict.random_carrier)
                out[i] = replace(out[i], random_carrier=True)
            continue
        out[i] = _with_note(
            replace(ev, detected=False, score_db=0.0),
            f"deterministic: its harmonic series is gone from the record's random part "
            f"(harmonics p {p_h:.1e} once the spectrum's discrete lines are removed), as a "
            "healthy bearing's varying compliance is",
        )
        out = verdict.release_refused_lines(
            out, ev, s, band.resolution_hz, cfg, ftf, "deterministic"
        )
    return out


def _has_bpfo_series(evs: list[FamilyEvidence]) -> bool:
    """True when the outer-race family is detected in the band.

    The varying-compliance rule (:func:`~bearingdiag.diagnose.detect.varying_compliance_rule`)
    refuses a BPFO series below the floor and takes the lines that series explains from the
    other families. Both presuppose the series: a loaded bearing's varying compliance is a
    whole comb k·BPFO (Sawalhi & Randall 2008), so where the band shows none, a line of another
    family that happens to sit near some k·BPFO (on the SKF 6205, 3·BPFO ≈ 2·BPFI) is not
    explained by it, as lines are explained only by a family that is found elsewhere in the
    verdict (physics.md §4.6). Before this, one such coincidence removed a wide inner or ball
    spall's whole series at −10 dB."""
    return any(ev.fault == "outer" and ev.detected for ev in evs)


#: the family-wise false-line rate of the first-lines tests (k = 1, 2, 3 together; the
#: documented rate, methods.md §4 item 5 and §7): each harmonic is tested at a third of it
#: (Bonferroni: a false line at any of the three stays ≤ this, where 0.01 per harmonic gave
#: up to ~3× it)
P_FIRST_LINES = 0.01
_P_LINE_EACH = P_FIRST_LINES / 3


_NOT_VC = (
    "below the demodulation floor, but the record's spectrum holds none of the series' first "
    "harmonics 1-3, which are a healthy bearing's varying compliance's strongest lines: kept"
)


def _no_first_harmonics(evs: list[FamilyEvidence], band: Band, record_spectrum: Any = None) -> bool:
    """True when the BPFO series found in ``band`` (below the floor) has none of its first
    three harmonics k·f₀ in the record's spectrum: the series is then not a varying compliance.

    A healthy loaded bearing's varying compliance is a quasi-static stiffness variation: its
    forcing harmonics fall steeply with order (Sunnersjö 1978, *J. Sound Vib.* 58:363), so
    wherever its comb reaches the carriers of a band between the cyclic frequencies examined
    and the floor (k ≈ 8–22 on the SKF 6205), its first harmonics 1–3 are its strongest lines
    in the spectrum. A localized spall of width W makes one short force pulse per ball pass,
    a comb flat up to k ≈ ball spacing / W (≈ 25 at 0.53 mm), whose first harmonics the
    structure's acceleration response (∝ ω² below its modes) leaves tens of dB under its
    in-band lines. So a BPFO series whose spectrum holds no line at k·f₀, k = 1, 2, 3
    (:func:`~bearingdiag.dsp.whitening.comb_lines_present`, family-wise
    :data:`P_FIRST_LINES` over the three) is kept below the floor: what
    the varying compliance makes is refused as before. Any line there — a varying
    compliance, a shaft harmonic near k·BPFO (ADI: BPFO ≈ 3.05 f_s) — keeps the refusal.
    Needs the record's spectrum (``Band.random_part``); without it the rule stays.

    In the order domain (a varying speed) the same statement holds in orders: the varying
    compliance is locked to the cage, so its first harmonics are lines at k·f₀ *orders* in the
    record's order spectrum, where a plain spectrum smears them over the speed's range.
    ``record_spectrum`` then returns that spectrum (:class:`_OrderSpectrum`) and ``found_hz``
    is in orders."""
    from bearingdiag.dsp.whitening import comb_lines_present

    ev = next((e for e in evs if e.fault == "outer" and e.detected), None)
    if ev is None or not ev.found_hz:
        return False
    rs = _spectrum_of(band, record_spectrum)
    if rs is None:
        return False
    return not comb_lines_present(*rs, float(ev.found_hz), (1, 2, 3), p_line=_P_LINE_EACH)


def _spectrum_of(band: Band, record_spectrum: Any) -> tuple[np.ndarray, int, float] | None:
    """The spectrum the first-lines tests read, ``(spectrum, n, fs)``: the record's order
    spectrum in the order domain (``record_spectrum``, an :class:`_OrderSpectrum`), else the
    record's own (``Band.random_part``); None when neither is there."""
    if record_spectrum is not None:
        return record_spectrum()
    if band.random_part is not None:
        spec, n, fs, _ = band.random_part.record_spectrum()
        return spec, n, fs
    return None


class _OrderSpectrum:
    """The record's order spectrum up to its BPFO's third harmonic and the floor around it,
    computed on first call and kept (the first-harmonics test in orders).

    The record is band-limited to those orders at the fastest speed (ideal FFT filter) and
    decimated by the Fourier method, then resampled to uniform shaft angle along ``curve``
    (computed order tracking, Fyfe & Munck 1997, :func:`~bearingdiag.dsp.order.angular_resample`)
    at 2^m samples per revolution, enough that nothing folds. Returns ``(rfft, n,
    samples per rev)``: bins of 1/n_rev orders, read by
    :func:`~bearingdiag.dsp.whitening.comb_lines_present` with orders for Hz.

    Cost: the record's full-length rfft (``spec``, the prepared record's spectrum that the
    bands already computed, is reused when given; only its bins up to the band's top are
    read), an inverse FFT of ~4·i_hi samples and the angular resampling of those."""

    def __init__(
        self,
        x: np.ndarray,
        fs: float,
        curve: Any,
        bpfo_order: float,
        spec: np.ndarray | None = None,
    ) -> None:
        self._x, self._fs, self._curve, self._f0 = x, fs, curve, bpfo_order
        self._spec = spec if spec is not None and spec.size == x.size // 2 + 1 else None
        self._out: tuple[np.ndarray, int, float] | None = None

    def __call__(self) -> tuple[np.ndarray, int, float]:
        if self._out is None:
            self._out = self._compute()
        return self._out

    @property
    def fs(self) -> float:
        """The record's sampling rate (Hz)."""
        return self._fs

    def raw_spectrum(self) -> tuple[np.ndarray, int, float]:
        """The record's rfft (Hz; computed once where the bands' was not given), its length
        and fs."""
        import scipy.fft as sfft

        if self._spec is None:
            self._spec = sfft.rfft(self._x)
        return self._spec, self._x.size, self._fs

    def upper_ses(self, band: Band, gap: bool = False) -> tuple[tuple[float, float], Band] | None:
        """The envelope *order* spectrum of the pre-whitened record above ``band`` (its upper
        edge → fs/2, Hz; ``gap``: from an octave above it) and those carriers, as an order
        band; None when less than an octave lies above
        (:func:`~bearingdiag.diagnose.carrier.upper_band_hz`)."""
        upper = carrier.upper_band_hz(band, self._fs, gap)
        if upper is None or band.alpha_hz.size == 0:
            return None
        return upper, self.carriers_ses(band, *upper)

    def carriers_ses(self, band: Band, lo_hz: float, hi_hz: float) -> Band:
        """The envelope order spectrum of the pre-whitened record in the carriers
        ``lo_hz``–``hi_hz``, up to ``band``'s highest order (an order band)."""
        from bearingdiag.diagnose.order_domain import order_band

        full, n, fs = self.raw_spectrum()
        span = replace(band, center_hz=(lo_hz + hi_hz) / 2, bandwidth_hz=hi_hz - lo_hz,
                       random_part=None)  # fmt: skip
        return order_band(span, full, n, fs, self._curve, float(band.alpha_hz[-1]), True)

    def max_shaft_hz(self) -> float:
        """The fastest shaft frequency of the speed curve over the record (Hz)."""
        return float(self._curve.stats(self._x.size / self._fs)["max_rpm"]) / 60.0

    def in_band_ses(self, band: Band, max_order: float) -> Band:
        """``band``'s squared envelope order spectrum of the raw (not whitened) record."""
        from bearingdiag.diagnose.order_domain import order_band

        full, n, fs = self.raw_spectrum()
        return order_band(band, full, n, fs, self._curve, max_order, False)

    def upper_test(
        self,
        band: Band,
        spec: detect.FamilySpec,
        specs: list[detect.FamilySpec],
        *,
        shaft_hz: float,
        shaft_unc_hz: float,
        cfg: detect.DetectionConfig,
    ) -> tuple[tuple[float, float], Any] | None:
        """The carrier test in orders: family ``spec``'s joint test in the envelope *order*
        spectrum of the pre-whitened record above ``band`` (:meth:`upper_ses`), as
        :func:`~bearingdiag.diagnose.carrier.upper_band_test` does in Hz; None when less
        than an octave lies above. ``band`` is an order band (``alpha_hz`` in orders)."""
        got = carrier.joint_above(
            self.upper_ses(band, cfg.carrier_gap_octave), spec, specs, shaft_hz=shaft_hz,
            shaft_unc_hz=shaft_unc_hz,
            cfg=cfg,
        )  # fmt: skip
        return None if got is None else (got[0], got[2])

    def _compute(self) -> tuple[np.ndarray, int, float]:
        import scipy.fft as sfft

        from bearingdiag.dsp.order import angular_resample

        x, fs = self._x, self._fs
        n = x.size
        t_s = n / fs
        st = self._curve.stats(t_s)
        f_min, f_max = st["min_rpm"] / 60.0, st["max_rpm"] / 60.0
        n_rev = max(float(self._curve.shaft_angle_rev(np.array([t_s]))[0]), 1.0)
        # the third harmonic (+ 2 % slip), its search window and its 60-bin floor, in orders
        top = 3.06 * self._f0 + 70.0 / n_rev + 1.0
        f_hi = top * f_max * 1.02
        df = fs / n
        i_hi = min(math.ceil(f_hi / df), n // 2)
        # the mean removed: bin 0 of the record's rfft set to zero (a copy: spec is read-only)
        full = self._spec if self._spec is not None else sfft.rfft(x)
        lp = np.array(full[: i_hi + 1])
        lp[0] = 0.0
        # twice the Nyquist rate the band needs: the cubic interpolation of the resampling
        # stays exact to well under the line test's resolution
        n_d = 4 * i_hi
        xd = sfft.irfft(lp, n=n_d)
        ang = self._curve.shaft_angle_rev(np.arange(n_d) * (t_s / n_d))
        # orders up to f_hi / f_min fill the angle domain; its Nyquist must lie above them
        n_r = 2 ** math.ceil(math.log2(max(2.2 * f_hi / f_min, 8.0)))
        x_th, _ = angular_resample(xd, n_d / t_s, ang, n_r, anti_alias=False)
        return sfft.rfft(x_th - x_th.mean()), x_th.size, float(n_r)


def _within_slip(ev: FamilyEvidence, tolerance: float) -> FamilyEvidence:
    """Below the demodulation floor a family counts only where the kinematics put it.

    The band below the floor holds the machine's own lines (shaft, electrical, structural)
    and their beats as well as a fault's; a rolling-element fault's series sits within its
    slip range of the kinematic frequency (1–2 %, Randall & Antoni 2011, §2.1; the ±
    ``tolerance`` window), so a series found further away — a common slip fitted to lines of
    other sources — is not that fault's evidence there."""
    s = ev.apparent_slip
    if not ev.detected or s is None or abs(s) <= tolerance:
        return ev
    return _with_note(
        replace(ev, detected=False, score_db=0.0),
        f"below the demodulation floor its series sits at an apparent slip of {100 * s:.1f} %,"
        f" outside the ±{100 * tolerance:.0f} % a rolling-element fault's slip allows",
    )


#: the start of the note of a series refused by :func:`load_zone_rule`
#: (``FamilyEvidence.load_zone`` "refused")
_LZ_NOTE = "a healthy loaded bearing's varying compliance at any carrier"
#: the start of the note of a series :func:`load_zone_rule` cannot tell from a varying
#: compliance (absent above where the carriers above could not have shown it); the winner
#: keeps the share :data:`_LZ_UNTOLD_SHARE` of its confidence (equal priors, likelihood
#: ratio 1), which replaces the carrier share (the same doubt, carrier.carrier_share)
_LZ_UNTOLD = "as well a healthy loaded bearing's varying compliance"
_LZ_UNTOLD_SHARE = 0.5


@dataclass(frozen=True)
class _LoadZoneEvidence:
    """What :func:`load_zone_rule` reads: the carriers above (Hz) and the series' joint
    p-value there, its first lines k (k·f₀ in the record's spectrum) and the p-value the
    test above is expected to give had the series' impacts rung those carriers (None when
    not computed: with the rule off it would change only the note)."""

    upper_hz: tuple[float, float]
    p_upper: float
    firsts: tuple[int, ...]
    p_expected: float | None


def _load_zone_evidence(
    ev: FamilyEvidence,
    band: Band,
    s: detect.FamilySpec,
    specs: list[detect.FamilySpec],
    record_spectrum: Any,
    *,
    shaft_hz: float,
    shaft_unc_hz: float,
    cfg: detect.DetectionConfig,
    carriers_above: list[UpperCarrierTest] | None = None,
) -> _LoadZoneEvidence | None:
    """Conditions (a) and (b) of :func:`load_zone_rule` and the visibility of (a)
    (:func:`expected_upper_p`); None when either fails or cannot be read.

    The visibility is computed only with the rule on (``cfg.load_zone_rule``): off, the
    series keeps the share 1/2 whatever it says, so it would change the note only (one raw
    SES of the band saved). ``carriers_above``, when given, receives the carrier test above
    the band in Hz (an :class:`~bearingdiag.report.result.UpperCarrierTest`), for the carrier
    share to reuse (:func:`~bearingdiag.diagnose.carrier.carrier_share`)."""
    from bearingdiag.dsp.whitening import comb_lines_present

    f0 = float(ev.found_hz)
    rs = _spectrum_of(band, record_spectrum)
    if rs is None:
        return None
    # each k at a third of the family-wise rate (Bonferroni; P_FIRST_LINES)
    firsts = tuple(k for k in (1, 2, 3) if comb_lines_present(*rs, f0, (k,), p_line=_P_LINE_EACH))
    if not firsts:  # (b) fails: no varying compliance's own lines
        return None
    if record_spectrum is not None:
        got = record_spectrum.upper_ses(band, cfg.carrier_gap_octave)
        raw = record_spectrum.raw_spectrum()
    else:
        spectrum = band.random_part.record_spectrum()
        got = carrier.upper_band_ses(band, spectrum, gap=cfg.carrier_gap_octave)
        raw = spectrum[:3]
    tested = carrier.joint_above(
        got, s, specs, shaft_hz=shaft_hz, shaft_unc_hz=shaft_unc_hz, cfg=cfg
    )
    if tested is None:
        return None
    upper, up, jt = tested
    if carriers_above is not None and record_spectrum is None:
        carriers_above.append(UpperCarrierTest(float(upper[0]), float(upper[1]), float(jt.p_value)))
    if jt.p_value < cfg.joint.confirm_p:  # (a) fails: the series rings the modes above
        return None
    if not cfg.load_zone_rule:  # the prediction would change the note only
        return _LoadZoneEvidence(upper, float(jt.p_value), firsts, None)
    k_max = cfg.joint.n_harmonics
    top = (k_max + 0.5) * f0 + 40.0 * band.resolution_hz
    if record_spectrum is not None:
        ib = record_spectrum.in_band_ses(band, top)
        inside = (ib.amplitude, ib.resolution_hz, ib.dc)
    else:
        from bearingdiag.dsp.envelope import ses_from_rfft

        edges = (band.center_hz - band.bandwidth_hz / 2, band.center_hz + band.bandwidth_hz / 2)
        ses = ses_from_rfft(*raw, edges, alpha_max_hz=top)
        inside = (ses.amplitude, ses.resolution_hz, ses.dc)
    p_exp = expected_upper_p(
        raw, band, upper, f0, inside, (up.amplitude, up.resolution_hz, up.dc),
        n_harmonics=k_max, n_eff=jt.n_eff,
    )  # fmt: skip
    return _LoadZoneEvidence(upper, float(jt.p_value), firsts, float(p_exp))


def load_zone_rule(
    evs: list[FamilyEvidence],
    band: Band,
    specs: list[detect.FamilySpec],
    *,
    record_spectrum: Any = None,
    shaft_hz: float,
    shaft_unc_hz: float,
    cfg: detect.DetectionConfig,
    unit: FrequencyUnit = "Hz",
) -> list[FamilyEvidence]:
    """A BPFO series that lives at low carriers only **and** whose first lines k·f₀ (k = 1–3)
    are in the record's spectrum is a healthy loaded bearing's varying compliance, at any
    carrier frequency: not a fault (a note names the VC and the lines), and the lines it
    explains are no other family's evidence — where the carriers above could have shown the
    series. Where they could not, or with ``cfg.load_zone_rule`` False (the default), the
    series is kept and keeps the share 1/2 of its confidence: a varying
    compliance explains the same evidence as well.

    A loaded bearing's load zone moves the ring as a rigid body each time an element enters
    and leaves it (Sunnersjö 1978; Tiwari et al. 2000 with clearance): a quasi-static
    displacement whose lines fall as m^−(n+1), i.e. acceleration lines ∝ m^(1−n), nearly flat
    for rollers, so the comb does not end at the demodulation floor (15 × f_max) and the band
    rule below it (:func:`~bearingdiag.diagnose.detect.varying_compliance_rule`) misses the
    band just above. Two properties of the record separate it from a spall whatever the band:
    (a) being below the structure's modes it does not reach the whitened carriers *above* the
    band, where a spall's impacts ring every mode (:func:`~bearingdiag.diagnose.carrier.
    upper_band_test`: p ≥ ``confirm_p`` there); (b) being a deterministic displacement its own
    first lines are in the raw spectrum (:func:`~bearingdiag.dsp.whitening.comb_lines_present`),
    where a spall's zero-mean impact response leaves them under the noise (physics.md §3.3).
    Either alone changes nothing: a spall under a VC comb rings the modes above (a fails), a
    wide smooth spall rings none but makes no first lines (b fails). (a) counts only where the
    test above is expected to find the series had its impacts rung those carriers
    (:func:`expected_upper_p` < ``confirm_p``): absence that the noise there explains is no
    sign of a varying compliance — a prediction that over-predicts between high S/N and the
    band's threshold (:func:`expected_upper_p`, its limits). Needs the record's spectrum (Hz:
    ``Band.random_part``; orders, ``unit`` "orders", the declared unit of ``found_hz``:
    ``record_spectrum``, an :class:`_OrderSpectrum`) and an octave of carriers above the band;
    otherwise as before. The share 1/2 applies to a joint-test winner
    (:class:`~bearingdiag.diagnose.detect.JointEvidence`); the rule statistic has no share, and
    its note says so.
    """
    i = next((j for j, e in enumerate(evs) if e.fault == "outer" and e.detected), None)
    if i is None or not evs[i].found_hz:
        return evs
    if unit == "orders" and record_spectrum is None:  # no spectrum in orders to read
        return evs
    ev = evs[i]
    s = next(sp for sp in specs if sp.fault == "outer")
    above: list[UpperCarrierTest] = []
    lz = _load_zone_evidence(
        ev, band, s, specs, record_spectrum, shaft_hz=shaft_hz, shaft_unc_hz=shaft_unc_hz,
        cfg=cfg, carriers_above=above,
    )  # fmt: skip
    if lz is None:
        if above:  # the carrier share reads this test instead of repeating it
            out = list(evs)
            out[i] = replace(ev, carriers_above=above[0])
            return out
        return evs
    f0 = float(ev.found_hz)
    lo, hi = lz.upper_hz
    ks = ", ".join(f"{k}×{f0:.3g}" for k in lz.firsts)
    seen = lz.p_expected is not None and lz.p_expected < cfg.joint.confirm_p
    by_rule = cfg.load_zone_rule and seen
    # the band's own envelope refuting the impacts refuses it too, option or not
    smooth = None if by_rule else _smooth_envelope(band, f0)
    if not by_rule and smooth is None:
        # kept; a varying compliance explains the same evidence as well (its first lines are
        # there, and nothing above tells them apart): the verdict keeps the share 1/2. With
        # the rule off the prediction is not computed (it would change this note only)
        why = (
            "the load-zone rule, which refuses it, is off"
            if lz.p_expected is None
            else f"those carriers could not have shown it: expected p {lz.p_expected:.1e} had "
            "its impacts rung them"
        )
        out = list(evs)
        halve = isinstance(ev, detect.JointEvidence)  # the rule statistic has no share
        kept = _with_note(
            ev,
            f"{_LZ_UNTOLD}: absent from the whitened carriers above the band ({lo:.0f}–{hi:.0f} "
            f"Hz, p {lz.p_upper:.1e}) and the record's spectrum holds its first lines ({ks} "
            f"{unit}); {why}: kept"
            + (f", share {_LZ_UNTOLD_SHARE:.2f} of the confidence" if halve else ""),
        )
        if halve:
            kept = replace(kept, share=kept.share * _LZ_UNTOLD_SHARE)
        out[i] = replace(kept, load_zone="kept")
        return out
    out = list(evs)
    why = (
        f"expected p {lz.p_expected:.1e} had its impacts rung them"
        if smooth is None
        else f"and the band's envelope is no impact train: kurtosis {smooth.kurtosis:.2g} ≤ "
        f"{_SMOOTH_Z} σ ({smooth.kurtosis_sigma:.2g}) and below the "
        f"{smooth.line_power_rel:.2g} its SES lines imply"
    )
    out[i] = _with_note(
        replace(ev, detected=False, score_db=0.0, load_zone="refused"),
        f"{_LZ_NOTE}: its series is absent from the whitened "
        f"carriers above the band ({lo:.0f}–{hi:.0f} Hz, p {lz.p_upper:.1e}; {why}) and the "
        f"record's spectrum holds its first lines ({ks} {unit}), which a spall's impacts do "
        "not make",
    )
    ftf = next((sp.f_mod_hz for sp in specs if sp.fault == "ball"), None)
    return verdict.release_refused_lines(
        out, ev, s, band.resolution_hz, cfg, ftf, "varying compliance"
    )


#: one-sided 1 % of the envelope kurtosis' Gaussian null (methods.md §5, "What the kurtosis can
#: decide"; ``benchmarks/kurtosis_sn.py``)
_SMOOTH_Z = 2.33


def _smooth_envelope(band: Band, f0_hz: float) -> EnvelopeShape | None:
    """The band's envelope shape (:func:`~bearingdiag.dsp.envelope.envelope_shape`) when it
    reads as a **smooth** periodic source, else None (also when the record's spectrum is not
    at hand).

    An impact train of small duty d gives K ≥ ρ(1 − 2d) at every S/N, a smooth modulation (a
    point contact's C¹ varying compliance, Hertz Q ∝ δ^{3/2}) K ≤ 0 (Antoni 2006, *MSSP*
    20:282; methods.md §5). The envelope is smooth when its kurtosis refutes the impact train
    its SES measures (K < ρ − z σ_K) and does not refute a smooth source (K ≤ z σ_K), z the
    one-sided 1 % of the null spread σ_K = 2/√m of m ≥ 64 independent complex samples. Read
    in the band's own spectrum (the record's; whitened for the whitened bands), the FFT band,
    not the kurtogram's selected cell.
    """
    part = band.random_part
    if part is None or not f0_hz or not math.isfinite(f0_hz):
        return None
    from bearingdiag.diagnose.random_part import whiten

    spec, n, fs, _ = part.record_spectrum()
    if band.method in ("kurtogram-cpw", "cpw"):
        spec = whiten(spec)
    elif band.method == "kurtogram-low":  # its spectrum is the record's without shaft lines
        return None
    half = band.bandwidth_hz / 2
    sh = envelope_shape(spec, n, fs, (band.center_hz - half, band.center_hz + half), f0_hz)
    if sh is None or sh.samples < 64:
        return None
    z_sig = _SMOOTH_Z * sh.kurtosis_sigma
    if sh.kurtosis <= z_sig and sh.kurtosis < sh.line_power_rel - z_sig:
        return sh
    return None
