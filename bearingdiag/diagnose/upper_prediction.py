"""What the carriers above a band could show of a series found in it: the prediction the
load-zone rule (:func:`~bearingdiag.diagnose.band_rules.load_zone_rule`) reads before the
series' absence above counts (split from :mod:`~bearingdiag.diagnose.band_rules`, issue 13's
size rule; behaviour unchanged). References: Randall & Antoni, MSSP 25 (2011) 485 (SES of an
impact train); Antoni & Borghesani, MSSP 114 (2019) 290 (the joint statistic's null).
"""

from __future__ import annotations

import math

import numpy as np

from bearingdiag.diagnose.bands import Band


def _line_windows(amplitude: np.ndarray, res: float, f0: float, k_max: int) -> list:
    """The series' SES line windows k·f₀ (k = 1…``k_max``): per k, ``(peak, floor median)``
    — the peak within ±(2 bins + 1 %) of the harmonic and the median of the 30 bins beyond
    either side — or None where the harmonic and its floor leave the SES."""
    out: list[tuple[float, float] | None] = []
    for k in range(1, k_max + 1):
        i = round(k * f0 / res)
        w = int(2 + 0.01 * k * f0 / res)
        if i - w - 30 < 1 or i + w + 31 > amplitude.size:
            out.append(None)
            continue
        fl = np.concatenate((amplitude[i - w - 30 : i - w], amplitude[i + w + 1 : i + w + 31]))
        out.append((float(amplitude[i - w : i + w + 1].max()), float(np.median(fl))))
    return out


def _depths(amplitude: np.ndarray, res: float, dc: float, f0: float, k_max: int) -> list:
    """The series' SES lines k·f₀ (k = 1…``k_max``) over the SES's ``dc``: the window's peak
    less its floor's median (:func:`_line_windows`; None where unread). The peak of a window
    of several noise bins exceeds their median, so on noise alone a depth is > 0: biased up,
    as the prediction of :func:`expected_upper_p` is (its limits)."""
    if not dc > 0:
        return [None] * k_max
    return [
        None if w is None else max(w[0] - w[1], 0.0) / dc
        for w in _line_windows(amplitude, res, f0, k_max)
    ]


def _floor_scales(amplitude: np.ndarray, res: float, f0: float, k_max: int) -> list:
    """The Rayleigh scale λ of an SES's floor at k·f₀ (k = 1…``k_max``): the floor's median
    (:func:`_line_windows`) over √ln 2 (a Rayleigh law's median is λ·√ln 2; the joint test
    normalises each bin to (a/λ)², Exp(1) under that null)."""
    r = math.sqrt(math.log(2.0))
    return [None if w is None else w[1] / r for w in _line_windows(amplitude, res, f0, k_max)]


def expected_upper_p(
    raw: tuple[np.ndarray, int, float],
    band: Band,
    upper: tuple[float, float],
    f0: float,
    inside: tuple[np.ndarray, float, float],
    above: tuple[np.ndarray, float, float],
    *,
    n_harmonics: int,
    n_eff: float,
) -> float:
    """A rough prediction of the joint test's p-value above ``band`` had the impacts that make
    the series in the band rung the carriers above it with an f⁻² skirt from the band's top.

    **What it is not** (review of session 18, finding 1): it is not a bound. The f⁻² skirt is
    a single mode's step response far above its resonance, but the band's top quarter sits on
    the mode's flank, which falls faster than f⁻² before the mass line, and a step is the
    *largest* response (physics.md §3.3: the continuous ``halfsine``/``ballpath`` profiles
    fall faster still); it returns p at the *expected* statistic, not a quantile of p. So it
    over-predicts what the carriers above show: on one 3 kHz mode (ζ = 0.05) under a force-step
    train it says "would be seen" (p ≪ ``confirm_p``) where the test above finds nothing
    (white noise 3–7× the signal's rms; ``tests/test_load_zone_rule.py``, a strict xfail). It is
    right at high S/N (both found) and where the band's series is near its threshold (both
    absent). What it does: with the rule on, a series predicted unseen is kept (never refused
    by the prediction where it was refused before); a series predicted seen is refused as
    before the prediction existed, even where the noise explains its absence above.

    The intent: absence above counts only where the carriers above could have shown the
    series; at a low S/N the noise there hides what the impacts put above the band. Under
    "the same impacts ring above" (with the limits above):

    * the impacts' share of the band's power, ρ_b, from the series' depth in the band's raw
      SES: an impact train's squared envelope has lines 2·m_k·P_imp at k·f₀ over its mean
      P_imp (m_k ≤ 1; ``SES`` doubles the one-sided lines), so ρ_b ≥ max_k d_k / 2 with d_k
      the k-th line over the SES's dc (``inside``: amplitude, resolution, dc);
    * above the band the impacts' power density falls no faster than a single mode's
      response to a force step does above its resonance, (f_top/f)² (the mass line times
      the step's 1/f; every other mode of the structure adds to it, physics.md §3.2–3.3),
      from ρ_b times the record's power density in the band's top quarter;
    * so each carrier above is the impacts' by ρ(f) = min(1, that density / the record's
      density at f), and whitening (which weighs every carrier alike, Borghesani et al. 2013)
      gives the band above the mean share ρ_u; the series' lines there are d_k·ρ_u/ρ_b of the
      whitened SES's dc (``above``), each over that SES's floor scale λ_k at k·f₀:
      z_k = (d_k·ρ_u/ρ_b·dc_u / λ_k)² (the joint test's normalised power, Exp(1) per bin
      under the null), and the expected statistic Σ (2 + z_k) over the harmonics (two bins
      per line) gives the p-value, times the grid search's ``n_eff``.

    ``raw``: the record's rfft, its length and fs (Hz). Returns 1 when nothing can be read.
    References: Randall & Antoni, MSSP 25 (2011) 485 (SES of an impact train);
    Antoni & Borghesani, MSSP 114 (2019) 290 (the joint statistic's null)."""
    from bearingdiag.diagnose.joint_null import gamma_sf

    spec, n, fs = raw
    d = _depths(*inside, f0, n_harmonics)
    known = [x for x in d if x is not None]
    if not known or max(known) <= 0:
        return 1.0
    rho_b = min(1.0, max(known) / 2.0)
    lo_b = band.center_hz - band.bandwidth_hz / 2
    top = band.center_hz + band.bandwidth_hz / 2
    df = fs / n
    p = np.abs(spec) ** 2
    i_lo, i_top = max(int(lo_b / df), 1), min(int(top / df), p.size - 1)
    # the record's power density in the band's top quarter, the carriers above in blocks
    q = max(int((i_top - i_lo) / 4), 1)
    s4 = float(np.mean(p[i_top - q : i_top]))
    f4 = (i_top - 0.5 * q) * df
    i_hi = min(int(upper[1] / df), p.size - 1)
    n_blk = (i_hi - i_top) // max(q, 8)
    if n_blk < 1 or not s4 > 0:
        return 1.0
    blk = max(q, 8)
    dens = p[i_top : i_top + n_blk * blk].reshape(n_blk, blk).mean(axis=1)
    f_blk = (i_top + (np.arange(n_blk) + 0.5) * blk) * df
    # above the band the impacts' density falls as a mode's response to a force step falls
    # far above its resonance: f^-2 (the mass line times the step's 1/f)
    imp = rho_b * s4 * (f4 / f_blk) ** 2
    rho_u = float(np.mean(np.minimum(1.0, imp / np.maximum(dens, 1e-300))))
    amp_u, res_u, dc_u = above
    lam = _floor_scales(amp_u, res_u, f0, n_harmonics)
    stat, dof = 0.0, 0
    for dk, lk in zip(d, lam, strict=True):
        if dk is None or lk is None or not lk > 0:
            continue
        stat += 2.0 + (dk * rho_u / rho_b * dc_u / lk) ** 2
        dof += 2
    if dof == 0:
        return 1.0
    return min(1.0, n_eff * gamma_sf(stat, dof))


__all__ = ["expected_upper_p"]
