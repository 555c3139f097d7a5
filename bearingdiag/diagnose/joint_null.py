"""The null of the joint family test (:mod:`bearingdiag.diagnose.joint`): the robust Weibull
floor a line is normalised by and the Gamma tail of a sum of normalised line powers.

Under Gaussian band noise the SES magnitudes are Rayleigh (Weibull shape 2); a real floor with
shaft, gear and varying-compliance lines is heavier-tailed, so the shape is fitted through two
robust quantiles and capped at 2. A normalised bin (a/λ)^β is Exp(1) under the fitted law and
a sum of ``dof`` of them is Gamma(dof, 1) (Antoni & Borghesani, MSSP 114 (2019) 290; Wise,
Caprio & Parks, IEEE TASSP 24 (1976) 418).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.special import gammaincc, gammainccinv

LN2 = math.log(2.0)
#: ln(ln 10 / ln 2): the Weibull shape is this over ln(q90/median)
_LOGRATIO = math.log(math.log(10.0) / LN2)


def significance_db(log10_p: float) -> float:
    """−10·log10(p): a family's significance on a dB-like scale (p = 1e-6 → 60 dB)."""
    return float(-10.0 * log10_p)


def rival_posterior(delta_db: float) -> float:
    """The winner's posterior share against one rival whose significance is ``delta_db``
    higher: 1 / (1 + 10^(Δ/10)) with the scores of :func:`significance_db` as log-odds
    (methods.md §7), computed without overflow — a strong series' score reaches 10⁵ dB, so
    10^(Δ/10) can exceed a float.

    Parameters
    ----------
    delta_db : float
        The rival's significance minus the winner's, in dB.

    Returns
    -------
    float
        The share in [0, 1]; 0.5 for equal scores.
    """
    x = float(delta_db) / 10.0
    return 0.0 if x > 300.0 else 1.0 / (1.0 + 10.0**x)


def log10_gamma_sf(s: float, dof: int) -> float:
    """log10 of :func:`gamma_sf`, finite where the tail underflows (asymptotic series
    Q(a, s) ≈ s^(a−1)·e^(−s)/Γ(a)·(1 + (a−1)/s), Abramowitz & Stegun 6.5.32)."""
    q = gamma_sf(s, dof)
    if q > 1e-280:
        return math.log10(q)
    a = float(dof)
    ln_q = (a - 1) * math.log(s) - s - math.lgamma(a) + math.log1p((a - 1) / s)
    return ln_q / math.log(10.0)


def gamma_sf(s: float, dof: int) -> float:
    """P(Gamma(dof, 1) > s): the upper tail of a sum of ``dof`` independent Exp(1) variables."""
    if dof <= 0:
        return 1.0
    return float(gammaincc(dof, max(s, 0.0)))


def gamma_isf(p: float, dof: int) -> float:
    """The s with P(Gamma(dof, 1) > s) = p: the inverse of :func:`gamma_sf`."""
    return float(gammainccinv(dof, p))


def _loo(powers: list[float]) -> float:
    """p-value of a sum of 2-bin line powers without its strongest line."""
    if len(powers) < 2:
        return 1.0
    return gamma_sf(sum(powers) - max(powers), 2 * (len(powers) - 1))


def _median_q90(vals: np.ndarray) -> tuple[float, float]:
    """``np.quantile(vals, [0.5, 0.9])`` (its default linear method, the same floats) for a
    1-D array without NaN, at a tenth of its cost (one partition, no generic machinery): the
    family tests fit a floor per line, some 150 times per analysis (issue 16)."""
    n = vals.size  # ≥ 2 (weibull_floor asks 8), so (n − 1)·q < n − 1 for q ≤ 0.9
    pos = []
    for q in (0.5, 0.9):
        vi = (n - 1) * q  # numpy's virtual index
        lo = math.floor(vi)
        pos.append((vi, lo, lo + 1))
    s = np.partition(vals, sorted({k for _, lo, hi in pos for k in (lo, hi)}))
    out = []
    for vi, lo, hi in pos:
        a, b = float(s[lo]), float(s[hi])
        t = vi - lo  # numpy's gamma
        d = b - a
        out.append(b - d * (1 - t) if t >= 0.5 else a + d * t)  # numpy's _lerp
    return out[0], out[1]


def weibull_floor_rows(
    vals: np.ndarray, beta_max: float = 2.0, *, interpolate: bool = True, sorted_rows: bool = False
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`weibull_floor` of each row of a 2-D array at once: the same shape law through the
    median and the 90 % quantile (numpy's :func:`numpy.quantile`, ``method`` "linear" or
    "lower"), the same caps; a row's values that are not finite and positive are left out, as
    :func:`weibull_floor` leaves them out, and its quantiles taken the same way as the other
    rows'. The targeted band rates every cell of the kurtogram's tree by the families' own
    statistic with it (:mod:`~bearingdiag.diagnose.targeted`).

    Parameters
    ----------
    vals : ndarray, 2-D
        One floor region per row.
    beta_max : float
        Cap on the shape (2: the Rayleigh law of Gaussian band noise).
    interpolate : bool
        The quantiles as :func:`weibull_floor` takes them (numpy's linear method, so a row
        gives what :func:`weibull_floor` gives for it); False: the order statistics at or
        below them (ranks ⌊(n−1)·q⌋, numpy's "lower" method), which the targeted band's
        rating uses (methods.md §4 item 6).
    sorted_rows : bool
        Every row is sorted ascending (the rating sorts them, NaN last): with ``interpolate``
        False the order statistics of a clean row are read off at ranks ⌊(n−1)·q⌋, numpy's
        "lower" quantiles without a second partition (the same values; issue 16).

    Returns
    -------
    (lam, beta) : arrays, one value per row
    """
    vals = np.asarray(vals)
    rows, n = vals.shape
    lam, beta = np.full(rows, np.nan), np.full(rows, np.nan)
    if rows == 0 or n < 8:
        return lam, beta
    method = "linear" if interpolate else "lower"
    m, q = np.full(rows, np.nan), np.full(rows, np.nan)
    # every value finite and positive (a NaN makes the minimum NaN and the maximum not finite)
    if sorted_rows and not interpolate:  # ascending, NaN last: the ends decide
        clean = (vals[:, 0] > 0) & np.isfinite(vals[:, -1])
    else:
        clean = (vals.min(axis=1) > 0) & np.isfinite(vals.max(axis=1))
    if sorted_rows and not interpolate and np.any(clean):
        ranks = [math.floor((n - 1) * q_) for q_ in (0.5, 0.9)]
        v = vals if clean.all() else vals[clean]
        m[clean], q[clean] = v[:, ranks[0]].astype(float), v[:, ranks[1]].astype(float)
    elif np.any(clean):
        v = vals if clean.all() else vals[clean]
        # numpy's quantile; the order statistics are exact in the input's precision (float32
        # SES), the interpolation runs in float64 as weibull_floor's does
        mq = np.quantile(v.astype(float) if interpolate else v, (0.5, 0.9), axis=1, method=method)
        m[clean], q[clean] = mq.astype(float)
    for r in np.flatnonzero(~clean):  # left out: the values that are not finite and positive
        v = vals[r][np.isfinite(vals[r]) & (vals[r] > 0)].astype(float)
        if v.size >= 8:
            m[r], q[r] = np.quantile(v, (0.5, 0.9), method=method)
    fit = np.isfinite(m)
    m, q = m[fit], q[fit]
    ok = (m > 0) & (q > m)
    with np.errstate(divide="ignore", invalid="ignore"):
        b_fit = np.clip(_LOGRATIO / np.log(np.where(ok, q / m, 2.0)), 0.5, beta_max)
    b_c = np.where(ok, b_fit, beta_max)
    beta[fit] = b_c
    lam[fit] = m / LN2 ** (1.0 / b_c)
    return lam, beta


def weibull_floor(vals: np.ndarray, beta_max: float = 2.0) -> tuple[float, float]:
    """Scale λ and shape β of a Weibull law through the median and 90 % quantile of ``vals``.

    P(A > a) = exp(−(a/λ)^β): the median m gives (m/λ)^β = ln 2, the 90 % quantile q gives
    (q/λ)^β = ln 10, so β = ln(ln10/ln2)/ln(q/m). The shape is capped at ``beta_max`` (2, the
    Rayleigh law of Gaussian band noise) and floored at 0.5.
    """
    # only the finite, positive values (no copy when that is all of them: the minimum is NaN
    # where one is NaN, the maximum infinite where one is infinite)
    if not (vals.size and vals.min() > 0 and np.isfinite(vals.max())):
        vals = vals[np.isfinite(vals) & (vals > 0)]
    if vals.size < 8:
        return float("nan"), float("nan")
    m, q = _median_q90(vals)
    if not (m > 0 and q > m):
        beta = beta_max
    else:
        beta = min(beta_max, max(0.5, _LOGRATIO / math.log(q / m)))
    lam = float(m) / LN2 ** (1.0 / beta)
    return lam, float(beta)
