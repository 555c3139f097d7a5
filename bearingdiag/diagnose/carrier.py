"""Is a race family's series carried by impacts? The carrier-breadth test (issue 14.1–14.2).

A sharp-edged localized defect makes a *displacement step* at each roll-over (the defect
profile is the only discontinuity of the contact, physics.md §3.2–3.3), so each impact is
broadband: it rings every structural mode above the band in which the series was found, and
the whitened record above that band carries the same cyclic series. A healthy loaded
bearing's varying compliance is a C¹ contact force (Q = K·max(δ, 0)^{3/2}: dQ/dδ → 0 at
contact onset, physics.md §3.2): its spectrum falls off steeply with frequency, so its BPFO
series (or, under a load that turns with the shaft, its BPFI series) is confined to low
carriers. Where the ball positions jitter (cage-pocket clearance, slip), its high harmonics
are not discrete lines and the record's random part keeps it
(:func:`~bearingdiag.diagnose.families.random_part_gate` cannot remove it), but it is absent
from the carriers above.

So a race family detected in a band whose upper edge leaves at least an octave below fs/2
can be tested again in the squared envelope spectrum of the **pre-whitened record above that
band** (upper edge → fs/2; whitening flattens the resonances so every carrier counts alike,
Borghesani et al. 2013) with the same joint statistic. A band at the top of the record's range
cannot be tested this way.

**Default: the test sets the confidence** (:func:`carrier_share`). A series absent from the
carriers above is explained as well by the varying compliance as by a defect, so the winner
keeps the share 1/(1 + p_u) of its confidence (p_u: its p-value above the band), and the
verdict stands. Measured on the simulator this moves the healthy-bearing false alarms of
``benchmarks/null_calibration.py`` that it explains (SKF 6205/6203, ER-10K at 600 rpm:
an outer-race series at 1.2–2 kHz, p_u 0.3–1, while the seeded 0.18 mm defects of the same
bearings give p_u 10⁻⁶⁶–10⁻⁶) below confidence 0.9.

**Ablation: the test as a veto** (``DetectionConfig.carrier_gate``,
:func:`carrier_breadth_gate`; ``--opt detection.carrier_gate=true`` in the benchmarks): a
series not there (p_u ≥ ``confirm_p``) is not detected. It removes 5 of those 6 false alarms
and turns the real record ``cwru_118_de`` (ball, Smith & Randall N1) from "outer" to "ball",
but the simulator's *wide* (0.53 mm) defects at 1797 rpm ring no carrier above 2.4–4.2 kHz
either — their smooth profile is as C¹ as the varying compliance — and their detections in the
quick grid are lost, below the baseline at 0 and −5 dB (docs/validation.md). It stays off
until a rule separates the two.

References
----------
N. Sawalhi, R.B. Randall, MSSP 22 (2008) 1924–1951 (varying compliance, defect entry/exit);
P. Borghesani, P. Pennacchi, R.B. Randall, N. Sawalhi, R. Ricci, MSSP 36 (2013) 370–384
(cepstral pre-whitening); R.B. Randall, J. Antoni, MSSP 25 (2011) 485–520 (SES, impacts ring
the structure's resonances).
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING, Any

import numpy as np

from bearingdiag.diagnose import verdict
from bearingdiag.diagnose.joint import JointEvidence, JointStatistic, family_joint_test

if TYPE_CHECKING:
    from bearingdiag.diagnose.bands import Band
    from bearingdiag.diagnose.detect import DetectionConfig, FamilySpec
    from bearingdiag.report.result import FamilyEvidence

#: families whose series a healthy bearing's varying compliance mimics
RACE_FAMILIES = ("outer", "inner")


def upper_band_hz(band: Band, fs: float, gap: bool = False) -> tuple[float, float] | None:
    """The carriers above ``band`` (its upper edge → fs/2), or None when they span less than
    an octave (the band is at the top of the record's range: nothing above to test).

    ``gap`` (``DetectionConfig.carrier_gap_octave``): they start an octave above the band's
    upper edge instead (2·f_top → fs/2, still an octave wide at least). A selected band is
    narrower than the resonance it sits on and often lies on its lower flank (the kurtogram's
    1/3–1/24-octave cells); that mode's response to *any* BPFO-periodic excitation — a
    defect's or a loaded bearing's load-zone entry — fills the carriers just above the band,
    so there the test reads the band's own mode's flank. The gap leaves that flank out, not
    the mode: what is recorded and demodulated is acceleration, and a single mode's
    accelerance r²|H(r)| (r = f/f_n) tends above the mode to the flat mass line, ~1/(2ζ)
    under its peak — at ζ = 0.05 17.5 dB under it at 2·f_n, 19.9 dB at 10·f_n, 20 dB far
    above. The band's own mode thus fills every carrier above at about −20 dB: a series found
    an octave above rang other modes *or* is strong enough in the band to stand over the
    noise 20 dB down, so the option separates by S/N, not by which modes rang (review 3,
    finding 14; methods.md §7: the healthy railway unit at +10 dB still rings above). Where
    the gap would leave less than an octave above it, the carriers start at the band's edge
    as without it (a band in the record's top octaves: the test as it was, not none). A band
    that spans the record's low carriers and its top octave (from below fs/16 to fs/2:
    the full-band CPW) has nothing above it; with ``gap`` its top octave (fs/4 → fs/2), inside
    the band itself, is the carriers tested, four octaves and more above its low modes."""
    top = band.center_hz + band.bandwidth_hz / 2
    if gap and 2 * top > fs / 2 and band.center_hz - band.bandwidth_hz / 2 <= fs / 16:
        return fs / 4, fs / 2
    if not top > 0 or 2 * top > fs / 2:
        return None
    start = 2 * top if gap and 4 * top <= fs / 2 else top
    return start, fs / 2


def upper_band_test(
    band: Band,
    spec: FamilySpec,
    specs: list[FamilySpec],
    *,
    spectrum: tuple[np.ndarray, int, float, float],
    shaft_hz: float,
    shaft_unc_hz: float,
    cfg: DetectionConfig,
) -> tuple[tuple[float, float], JointStatistic] | None:
    """The joint test of family ``spec`` in the SES of the whitened record above ``band``.

    Returns the carriers tested (Hz) and the statistic, or None when less than an octave of
    carriers lies above the band (:func:`upper_band_hz`).
    """
    got = joint_above(upper_band_ses(band, spectrum, gap=cfg.carrier_gap_octave), spec, specs,
                      shaft_hz=shaft_hz, shaft_unc_hz=shaft_unc_hz, cfg=cfg)  # fmt: skip
    return None if got is None else (got[0], got[2])


def joint_above(
    got: tuple[tuple[float, float], Any] | None,
    spec: FamilySpec,
    specs: list[FamilySpec],
    *,
    shaft_hz: float,
    shaft_unc_hz: float,
    cfg: DetectionConfig,
) -> tuple[tuple[float, float], Any, JointStatistic] | None:
    """Family ``spec``'s joint test in the SES of the carriers above a band, as
    :func:`upper_band_ses` (Hz) or ``families._OrderSpectrum.upper_ses`` (orders) returned
    it: the carriers, that SES and the statistic; None when ``got`` is None (less than an
    octave above). One place for the carrier test of :func:`upper_band_test`, its order-domain
    twin and the load-zone rule."""
    if got is None:
        return None
    from bearingdiag.diagnose import detect

    upper, ses = got
    view = detect.SESView(ses.alpha_hz, ses.amplitude, ses.resolution_hz)
    jt = joint_in_view(view, spec, specs, shaft_hz=shaft_hz, shaft_unc_hz=shaft_unc_hz, cfg=cfg)
    return upper, ses, jt


def upper_band_ses(
    band: Band, spectrum: tuple[np.ndarray, int, float, float], gap: bool = False
) -> tuple[tuple[float, float], Any] | None:
    """The SES of the pre-whitened record above ``band`` (its upper edge → fs/2; with
    ``gap`` from an octave above it) and those carriers (Hz), or None when they span less than
    an octave (:func:`upper_band_hz`); ``spectrum``: ``(rfft, n, fs, alpha_max_hz)`` of the
    record."""
    spec_rfft, n, fs, alpha_max = spectrum
    upper = upper_band_hz(band, fs, gap)
    if upper is None:
        return None
    from bearingdiag.diagnose.bands import whiten
    from bearingdiag.dsp.envelope import ses_from_rfft

    ses = ses_from_rfft(whiten(spec_rfft), n, fs, upper, alpha_max_hz=alpha_max, dtype=np.complex64)
    return upper, ses


def joint_in_view(
    view: Any,
    spec: FamilySpec,
    specs: list[FamilySpec],
    *,
    shaft_hz: float,
    shaft_unc_hz: float,
    cfg: DetectionConfig,
) -> JointStatistic:
    """The joint test of family ``spec`` in an SES view (Hz or orders) of carriers above a band
    (:func:`upper_band_test`; in orders, ``families._OrderSpectrum.upper_test``)."""
    from bearingdiag.diagnose import detect

    return family_joint_test(
        view,
        spec,
        exclude=detect.other_windows(view, specs, spec.fault, cfg),
        shaft=detect._shaft_mask(view, shaft_hz, shaft_unc_hz, cfg),
        shaft_hz=shaft_hz,
        cfg=cfg,
    )


def carrier_share(
    winner: FamilyEvidence,
    band: Band,
    specs: list[FamilySpec],
    *,
    families: tuple[str, ...],
    shaft_hz: float,
    shaft_unc_hz: float,
    cfg: DetectionConfig,
) -> FamilyEvidence:
    """The winner's share of the posterior against a healthy bearing's varying compliance.

    A race family's series confined to low carriers is explained as well by the varying
    compliance of a healthy loaded bearing (or by a defect with a smooth profile) as by a
    defect; what tells them apart is the series in the whitened carriers above the band, which
    only impacts ring. With p_u the family's joint p-value there, the likelihood ratio of the
    defect over the varying compliance is at most 1/p_u, so the defect keeps the share
    1 / (1 + p_u) (one half when nothing is there; as :func:`verdict.ball_from_cage` does
    for the ball against the cage). The verdict is unchanged; its confidence carries the
    doubt (:func:`bearingdiag.diagnose.detect.confidence`). Race families only (the inner
    race only under a rotating load: ``families``), in Hz, with a record spectrum attached.
    """
    part = band.random_part
    if not (winner.fault in families and isinstance(winner, JointEvidence) and part is not None):
        return winner
    if winner.load_zone == "kept":  # the load-zone rule's doubt, the same, already shared
        return winner
    if winner.carriers_above is not None:  # the load-zone rule tested them already
        above = winner.carriers_above
        lo, hi, p_u = above.lo_hz, above.hi_hz, above.p_value
    else:
        spec = next(s for s in specs if s.fault == winner.fault)
        got = upper_band_test(
            band, spec, specs, spectrum=part.record_spectrum(), shaft_hz=shaft_hz,
            shaft_unc_hz=shaft_unc_hz, cfg=cfg,
        )  # fmt: skip
        if got is None:
            return winner
        (lo, hi), jt = got
        p_u = jt.p_value
    return with_upper_p(winner, (lo, hi), p_u)


def with_upper_p(
    winner: FamilyEvidence, upper_hz: tuple[float, float], p_u: float, domain: str = ""
) -> FamilyEvidence:
    """``winner`` with the carrier share 1/(1 + p_u) of its confidence (:func:`carrier_share`)
    for its joint p-value ``p_u`` in the whitened carriers ``upper_hz`` above its band (Hz),
    and the note that says so (``domain``: how they were read, e.g. " in orders"); unchanged
    where the share exceeds 0.99 (the series is there)."""
    lo, hi = upper_hz
    share = 1.0 / (1.0 + min(max(p_u, 0.0), 1.0))
    if share > 0.99:
        return winner
    note = (
        f"carriers above the band ({lo:.0f}–{hi:.0f} Hz, whitened{domain}): p {p_u:.1e}; a "
        "series at low carriers only is what a healthy loaded bearing's varying compliance also "
        f"makes: share {share:.2f} of the confidence"
    )
    return replace(winner, share=winner.share * share, notes=(*winner.notes, note))


def carrier_breadth_gate(
    evs: list[FamilyEvidence],
    band: Band,
    specs: list[FamilySpec],
    *,
    spectrum: tuple[np.ndarray, int, float, float] | None,
    families: tuple[str, ...] = RACE_FAMILIES,
    shaft_hz: float,
    shaft_unc_hz: float,
    cfg: DetectionConfig,
    upper_test: Any = None,
) -> list[FamilyEvidence]:
    """Race families detected in ``band`` must also be in the whitened record above it.

    Parameters
    ----------
    evs : list of FamilyEvidence
        The families' evidence in ``band`` (in the order of ``specs``).
    band : Band
    specs : list of FamilySpec
    spectrum : (rfft, n, fs, alpha_max_hz) or None
        The record's spectrum (``RandomPart.record_spectrum``); None: no test (orders, blocks).
    families : tuple of str
        The families tested: the outer race always, the inner race under a rotating load (as
        :func:`~bearingdiag.diagnose.families.random_part_gate` does).
    shaft_hz, shaft_unc_hz : float
        Shaft rate and its uncertainty (Hz), for the shaft-harmonic mask.
    cfg : DetectionConfig
    upper_test : callable or None
        In the order domain, the test above the band in the envelope *order* spectrum
        (``band_rules._OrderSpectrum.upper_test``, same signature and return as
        :func:`upper_band_test` without ``spectrum``); used instead of ``spectrum``, so the
        same evidence gets the same decision in both domains.

    Returns
    -------
    list of FamilyEvidence
        ``evs`` with the race families that fail the test not detected (a note says why).
    """
    if upper_test is None and spectrum is not None:

        def upper_test(b: Band, s: FamilySpec, sp: list[FamilySpec], **kw: Any) -> Any:
            return upper_band_test(b, s, sp, spectrum=spectrum, **kw)

    if cfg.carrier_gap_octave:
        families = (*families, *_on_race_series(evs, specs, families, band.resolution_hz, cfg))
    if upper_test is None or not any(e.detected and e.fault in families for e in evs):
        return evs
    spec_of = {s.fault: s for s in specs}
    ftf = next((s.f_mod_hz for s in specs if s.fault == "ball"), None)
    out = list(evs)
    for i, ev in enumerate(evs):
        if not (ev.detected and ev.fault in families):
            continue
        s = spec_of[ev.fault]
        got = upper_test(band, s, specs, shaft_hz=shaft_hz, shaft_unc_hz=shaft_unc_hz, cfg=cfg)
        if got is None:
            return evs
        upper, jt = got
        if jt.p_value < cfg.joint.confirm_p:
            continue
        out[i] = replace(
            ev,
            detected=False,
            score_db=0.0,
            notes=(
                *ev.notes,
                f"low carriers only: its series is not in the whitened record above the band "
                f"({upper[0]:.0f}–{upper[1]:.0f} Hz, p {jt.p_value:.1e}), where a defect's "
                "impacts ring; a healthy loaded bearing's varying compliance stays below",
            ),
        )
        out = verdict.release_refused_lines(
            out, ev, s, band.resolution_hz, cfg, ftf, "low carriers"
        )
    return out


def _on_race_series(
    evs: list[FamilyEvidence],
    specs: list[FamilySpec],
    families: tuple[str, ...],
    resolution_hz: float,
    cfg: DetectionConfig,
) -> tuple[str, ...]:
    """The other families (not the cage) whose found series lies within the slip window of a
    gated race family's kinematic frequency (:func:`~bearingdiag.diagnose.verdict.within_slip`,
    the test :func:`~bearingdiag.diagnose.verdict.coincident_share` reads): their series is the
    race family's, which a loaded bearing's load zone mimics as well, so the veto tests them
    too (the paper-train unit: 2·BSF 57.70 Hz, BPFO 58.21 Hz). Only with
    ``cfg.carrier_gap_octave``."""
    race = [s for s in specs if s.fault in families]
    out = []
    for e in evs:
        f = e.found_hz
        if e.fault in families or e.fault == "cage" or not (e.detected and f):
            continue
        if any(verdict.within_slip(f, s.f_hz, resolution_hz, cfg) for s in race):
            out.append(e.fault)
    return tuple(out)


__all__ = [
    "RACE_FAMILIES",
    "carrier_breadth_gate",
    "carrier_share",
    "joint_in_view",
    "upper_band_hz",
    "upper_band_ses",
    "upper_band_test",
    "with_upper_p",
]
