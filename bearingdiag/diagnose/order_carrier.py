"""The carrier share in the order domain (issue 14; session 29, docs/methods.md §7, "Carrier
share: a race series at low carriers only").

Below the demodulation floor an outer-race series without the first harmonics of a varying
compliance (``band_rules._no_first_harmonics``: a spall's flat comb) is explained by a spall
and also by a healthy loaded bearing's load-zone entry (validation.md, "Sensitivity below the
floor": the FAG 807811 at 1800 rpm). In Hz the carrier share
(:func:`~bearingdiag.diagnose.carrier.carrier_share`) weighs the two: a sharp-edged spall's
impacts are broadband, a displacement step at each roll-over (physics.md §3.2–3.3), so they
ring every structural mode above the band and the whitened record above it carries the same
series; a healthy bearing's varying compliance is a C¹ contact force whose spectrum falls off
steeply and stays at low carriers. With p_u the series' joint p-value in the carriers above,
the winner keeps the share 1/(1 + p_u).

That test reads the record's spectrum in Hz (``Band.random_part``), which a band in orders
does not carry; until session 29 the series kept the untested share 1/2 there. The order
domain has its own reading of the same carriers: the envelope *order* spectrum of the
pre-whitened record (``band_rules._OrderSpectrum.carriers_ses``; the targeted band's carrier
veto reads it since session 18), resampled to shaft angle along the speed curve. Read from the
band's edge, as in Hz, it reads the band's own mode's flank, which a healthy roller's entry
shock fills as a spall does (the FAG 807811 at 1800 rpm ±1 %, seed 955: p 2·10⁻⁴ there, share
1.00). So :func:`order_carrier_share` reads the carriers above in a near and a far half and
takes the series as the impacts' evidence only where the far half holds it more than the near
half, which the band's own mode cannot do; elsewhere the untested 1/2 stays
(:func:`untested_share`).

References
----------
N. Sawalhi, R.B. Randall, MSSP 22 (2008) 1924–1951 (varying compliance, defect entry/exit);
P. Borghesani, P. Pennacchi, R.B. Randall, N. Sawalhi, R. Ricci, MSSP 36 (2013) 370–384
(cepstral pre-whitening); K.R. Fyfe, E.D.S. Munck, MSSP 11 (1997) 187–205 (computed order
tracking).
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import TYPE_CHECKING

from bearingdiag.diagnose import carrier
from bearingdiag.diagnose.significance import more_significant

if TYPE_CHECKING:
    from bearingdiag.diagnose.band_rules import _OrderSpectrum
    from bearingdiag.diagnose.bands import Band
    from bearingdiag.diagnose.detect import DetectionConfig, FamilySpec
    from bearingdiag.diagnose.joint import JointStatistic
    from bearingdiag.report.result import FamilyEvidence

#: the carrier share of a series with nothing in the carriers above it (p_u = 1)
UNTESTED_SHARE = 0.5


def untested_share(winner: FamilyEvidence, why: str | None = None) -> FamilyEvidence:
    """In orders, an outer-race series kept below the floor (``band_rules._no_first_harmonics``)
    whose carriers above do not tell (:func:`order_carrier_share`) keeps the share 0.5 of its
    confidence that the same series gets in Hz when the carriers above its band hold nothing.

    A series below the floor without first harmonics is what a spall's flat comb makes and
    also what a healthy loaded bearing's load-zone entry makes (validation.md, "Sensitivity
    below the floor": the FAG 807811 at 1800 rpm, outer at 1.0 in orders before this, 0.5 in
    Hz); untold, it keeps the share of the case where the test finds nothing (equal priors,
    likelihood ratio 1). ``why``: what the note says the carriers above could not show. The
    verdict stands."""
    if winner.fault != "outer" or not winner.no_first_harmonics:
        return winner
    note = (
        f"in orders {why or 'the carriers above the band were not tested'}: share "
        f"{UNTESTED_SHARE:.2f} of the confidence, as a series below the floor with nothing "
        "above it gets in Hz"
    )
    share = float(getattr(winner, "share", 1.0)) * UNTESTED_SHARE
    return replace(winner, share=share, notes=(*winner.notes, note))


def far_carriers(band: Band, fs: float, alpha_hz: float) -> tuple[tuple[float, float], ...]:
    """The carriers above ``band`` (its upper edge → fs/2, Hz) as a near and a far half of
    equal width, or () when a half is narrower than ``alpha_hz``, the highest cyclic
    frequency the band's envelope spectrum holds (Hz, at the fastest speed; every family's
    lines lie below it): the squared envelope of carriers B wide holds no cyclic frequency
    above B."""
    top = band.center_hz + band.bandwidth_hz / 2
    half = (fs / 2 - top) / 2
    if not (top > 0 and half >= alpha_hz):
        return ()
    return (top, top + half), (top + half, fs / 2)


def order_carrier_share(
    winner: FamilyEvidence,
    band: Band,
    specs: list[FamilySpec],
    order_spectrum: _OrderSpectrum | None,
    *,
    shaft_hz: float,
    shaft_unc_hz: float,
    cfg: DetectionConfig,
) -> FamilyEvidence:
    """The carrier share of an outer-race winner kept below the floor in orders: the series
    in the carriers beyond its band's own mode.

    A band is chosen on a structural mode, and that mode's response fills the carriers just
    above the band whatever excites it — a spall's impacts or a healthy roller's load-zone
    entry (``carrier.upper_band_hz``, the ``gap`` option: the band's own mode's flank). Above
    its mode a single mode's accelerance r²|H(r)| falls monotonically to the flat mass line
    (r = f/f_n > 1), and the excitation's spectrum does not rise with frequency (a force step's
    falls as 1/f, a varying compliance's faster): so whatever the band's own mode alone
    carries into the carriers above stands over the (flat) noise no better in their far half
    than in their near half. A series **more significant in the far half than in the near
    half, and passing there** (p_far < ``confirm_p``, p_far < p_near) rang a further mode above
    the band: what a spall's broadband impacts do (physics.md §3.2–3.3; methods.md §7), and
    the winner keeps the share 1/(1 + p_far) as the carrier share gives in Hz
    (:func:`~bearingdiag.diagnose.carrier.with_upper_p`). Otherwise — the series only in the
    near half (the band's mode's flank: the FAG 807811's healthy load-zone entry at 1800 rpm,
    ``tests/test_bands_vc_shape.py``), in neither, or halves narrower than the cyclic
    frequencies read — the carriers do not tell, and the series keeps the untested share 1/2
    (:func:`untested_share`).

    Parameters
    ----------
    winner : FamilyEvidence
        The winning family's evidence in its band (an order band: frequencies in orders).
    band : Band
        Its band (``alpha_hz`` in orders, edges in Hz).
    specs : list of FamilySpec
        The families (in orders).
    order_spectrum : ``band_rules._OrderSpectrum`` or None
        The record's order-domain spectra (``fs``, ``carriers_ses``, ``max_shaft_hz``). None: no
        test (the untested share).
    shaft_hz, shaft_unc_hz : float
        The shaft order (1) and its uncertainty (orders).
    cfg : DetectionConfig

    Returns
    -------
    FamilyEvidence
        ``winner`` unchanged unless it is an outer-race series below the floor without first
        harmonics (``no_first_harmonics``); then with the share 1/(1 + p_far) or 1/2.
    """
    if winner.fault != "outer" or not winner.no_first_harmonics:
        return winner
    spec = next((s for s in specs if s.fault == winner.fault), None)
    if order_spectrum is None or spec is None or band.alpha_hz.size == 0:
        return untested_share(winner)
    fs = order_spectrum.fs
    alpha_hz = float(band.alpha_hz[-1]) * order_spectrum.max_shaft_hz()
    halves = far_carriers(band, fs, alpha_hz)
    if not halves:
        return untested_share(winner, "the carriers above the band are too narrow to test")
    lg = []
    for lo, hi in halves:
        ses = order_spectrum.carriers_ses(band, lo, hi)
        got = carrier.joint_above(((lo, hi), ses), spec, specs, shaft_hz=shaft_hz,
                                  shaft_unc_hz=shaft_unc_hz, cfg=cfg)  # fmt: skip
        lg.append(_log10_p(got[2]))
    (near, far), (lg_near, lg_far) = halves, lg
    said = (
        f"the far half of the carriers above the band ({far[0]:.0f}–{far[1]:.0f} Hz, log10 p "
        f"{lg_far:.1f}) against the near half ({near[0]:.0f}–{near[1]:.0f} Hz, {lg_near:.1f}), "
        "which the band's own mode fills"
    )
    if lg_far < math.log10(cfg.joint.confirm_p) and more_significant(lg_far, lg_near):
        p_far = 10.0**lg_far
        out = carrier.with_upper_p(winner, far, p_far, " in orders")
        if out is winner:  # the share is whole: say which test made it so
            note = f"in orders the series rang a further mode, {said}: share kept"
            out = replace(winner, notes=(*winner.notes, note))
        return out
    return untested_share(winner, f"the series is no more significant in {said}")


def _log10_p(jt: JointStatistic) -> float:
    """A joint statistic's log10 p (its ``log10_p`` where the p-value underflows to 0)."""
    p = float(jt.p_value)
    return math.log10(p) if p > 0.0 else float(jt.log10_p)


__all__ = ["UNTESTED_SHARE", "far_carriers", "order_carrier_share", "untested_share"]
