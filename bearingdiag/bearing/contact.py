"""Hertz contact mechanics: load–deflection constant K, load distribution with clearance,
and the contact angle under combined radial and axial load.

Sources: Harris & Kotzalas, *Rolling Bearing Analysis*, 5th ed. (Ch. 6 Hertz contact, Ch. 7
load distribution); Hamrock & Brewe (1983) / Brewe & Hamrock (1977) for the elliptic-integral
approximations.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np

from bearingdiag.bearing._gauss_jacobi import gauss_jacobi
from bearingdiag.bearing.geometry import Bearing
from bearingdiag.errors import ParameterError

STEEL_E_PA = 207.5e9
STEEL_NU = 0.3
HARRIS_LINE_COEFF = 3.84e-5  # δ[mm] = 3.84e-5 Q[N]^0.9 / l[mm]^0.8, steel line contact


@dataclass(frozen=True)
class ContactStiffness:
    """Hertz load–deflection constants Q = K·δⁿ in SI (N/mⁿ)."""

    k_inner: float
    k_outer: float
    k_total: float
    exponent: float
    ellipticity_inner: float | None = None
    ellipticity_outer: float | None = None
    method: str = "exact"


def complete_elliptic(m: float) -> tuple[float, float]:
    """Complete elliptic integrals of the first and second kind, K(m) and E(m), 0 ≤ m < 1.

    By the arithmetic-geometric mean: K = π / (2 AGM(1, √(1−m))) and
    E = K (1 − Σ 2ⁿ⁻¹ cₙ²) with c₀² = m (DLMF 19.8.1, 19.8.6; Abramowitz & Stegun 17.6),
    quadratically convergent (≤ 1.2e-15 relative from scipy.special.ellipk/ellipe over
    0 ≤ m ≤ 1 − 1e-12, measured). Used instead of scipy.special, with :func:`bisect_root`
    instead of scipy.optimize.brentq, so that the Hertz constants, which every ``simulate``
    run needs, import neither (their import was 0.34 s of CPU of the whole
    ``bearingdiag simulate --duration 4`` run, 1.62 → 1.28 s, measured under load with
    ``benchmarks/bench_simulate.py --cli-only``; issue 16).
    """
    if not 0.0 <= m < 1.0:
        raise ParameterError(f"elliptic parameter m must be in [0, 1), got {m}")
    a, b, c = 1.0, math.sqrt(1.0 - m), math.sqrt(m)
    total, power = 0.5 * m, 0.5  # Σ 2ⁿ⁻¹ cₙ² from n = 0
    while c > 1e-17 * a:
        a_next = 0.5 * (a + b)
        c = c * c / (4.0 * a_next)  # cₙ₊₁ = (aₙ − bₙ)/2 without the cancellation
        a, b = a_next, math.sqrt(a * b)
        power *= 2.0
        total += power * c * c
    k = math.pi / (2.0 * a)
    return k, k * (1.0 - total)


def bisect_root(
    f: Any, lo: float, hi: float, *, xtol: float, rtol: float, maxiter: int = 400
) -> float:
    """A root of ``f`` in the bracket ``[lo, hi]`` (signs of f(lo), f(hi) differ) by
    bisection, to |hi − lo| ≤ xtol + rtol·|x|.

    The contact solutions bracket one root of a monotonic residual; bisection halves the
    bracket each step (≤ 60 steps here, < 1 ms) and avoids importing scipy.optimize, which
    pulls in scipy.linalg, scipy.sparse and scipy.fft (see :func:`complete_elliptic`).
    Raises ParameterError when the bracket holds no sign change.

    References
    ----------
    Press et al., *Numerical Recipes*, 3rd ed. (2007), §9.1 (bisection).
    """
    f_lo, f_hi = f(lo), f(hi)
    if f_lo == 0.0:
        return lo
    if f_hi == 0.0:
        return hi
    if (f_lo < 0.0) == (f_hi < 0.0):
        raise ParameterError("contact solution: the residual does not change sign")
    for _ in range(maxiter):
        mid = 0.5 * (lo + hi)
        if hi - lo <= xtol + rtol * abs(mid):
            return mid
        f_mid = f(mid)
        if f_mid == 0.0:
            return mid
        if (f_mid < 0.0) == (f_lo < 0.0):
            lo, f_lo = mid, f_mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def _elliptic_params(alpha_r: float) -> tuple[float, float, float]:
    """Ellipticity k and complete elliptic integrals 𝓕, ℰ for curvature ratio α_r (exact)."""
    if alpha_r <= 1.0:
        return 1.0, math.pi / 2, math.pi / 2

    def g(k: float) -> float:
        fk, ek = complete_elliptic(1.0 - 1.0 / (k * k))
        return (k * k * ek - fk) / (fk - ek) - alpha_r

    k = bisect_root(g, 1.0 + 1e-9, 50.0, xtol=1e-13, rtol=1e-13)
    fk, ek = complete_elliptic(1.0 - 1.0 / (k * k))
    return k, fk, ek


def _brewe_hamrock(alpha_r: float) -> tuple[float, float, float]:
    k = 1.0339 * alpha_r**0.636
    e = 1.0003 + 0.5968 / alpha_r
    f = 1.5277 + 0.6023 * math.log(alpha_r)
    return k, f, e


def point_contact_constant(
    r_x: float,
    r_y: float,
    e_pa: float = STEEL_E_PA,
    nu: float = STEEL_NU,
    *,
    method: str = "exact",
) -> tuple[float, float]:
    """Hertz constant K (N/m^1.5) of one elliptical point contact, and its ellipticity.

    Parameters
    ----------
    r_x, r_y : float
        Effective radii of curvature (m) in the rolling and transverse directions.
    e_pa, nu : float
        Young's modulus and Poisson's ratio of both bodies (same material).
    method : {"exact", "brewe-hamrock"}
        Exact elliptic integrals (scipy.special.ellipk/ellipe) or the Brewe & Hamrock (1977)
        curve fits.

    Returns
    -------
    K, k : float
        ``K = π k E' √(2ℰR/9) 𝓕^{−3/2}`` with 1/R = 1/R_x + 1/R_y, and ellipticity k = a/b.
    """
    if r_x <= 0 or r_y <= 0:
        raise ParameterError("contact radii must be positive (check conformity > 0.5 and D < d_m)")
    alpha_r = r_y / r_x
    r = 1.0 / (1.0 / r_x + 1.0 / r_y)
    e_prime = e_pa / (1.0 - nu * nu)  # 2/[(1-ν²)/E + (1-ν²)/E]
    if method == "exact":
        k, f, e = _elliptic_params(alpha_r)
    elif method == "brewe-hamrock":
        k, f, e = _brewe_hamrock(alpha_r)
    else:
        raise ParameterError(f"unknown Hertz method {method!r}")
    kk = math.pi * k * e_prime * math.sqrt(2.0 * e * r / 9.0) * f**-1.5
    return kk, k


def series_constant(k_inner: float, k_outer: float, n: float) -> float:
    """Combined constant of two contacts in series: K = [(1/K_i)^{1/n} + (1/K_o)^{1/n}]^{−n}."""
    return ((1.0 / k_inner) ** (1.0 / n) + (1.0 / k_outer) ** (1.0 / n)) ** (-n)


def hertz_constants(
    bearing: Bearing,
    *,
    e_pa: float = STEEL_E_PA,
    nu: float = STEEL_NU,
    method: str = "exact",
    contact_angle_deg: float | None = None,
) -> ContactStiffness:
    """Load–deflection constants of a bearing's inner, outer and combined contacts.

    Ball bearings use the exact elliptical Hertz solution (or Brewe–Hamrock, ``method``);
    roller bearings use Harris's line-contact relation δ = 3.84×10⁻⁵ Q^0.9 / l^0.8
    (mm, N), i.e. exponent n = 10/9 (Harris & Kotzalas Ch. 6).

    Examples
    --------
    >>> from bearingdiag.bearing.geometry import load_bearing
    >>> f"{hertz_constants(load_bearing('skf-6205')).k_total:.3e}"
    '9.282e+09'
    """
    if bearing.is_roller:
        length_mm = bearing.roller_length_mm or bearing.element_diameter_mm
        # δ_mm = c Q^0.9 / l^0.8  ⇒  Q = (l^0.8/c)^{10/9} δ_mm^{10/9}; δ_mm = 1e3 δ_m
        k_mm = (length_mm**0.8 / HARRIS_LINE_COEFF) ** (10.0 / 9.0)
        k_si = k_mm * (1e3) ** (10.0 / 9.0)
        n = 10.0 / 9.0
        return ContactStiffness(k_si, k_si, series_constant(k_si, k_si, n), n, method="harris-line")
    d = bearing.element_diameter_m
    dm = bearing.pitch_diameter_m
    a = math.radians(bearing.contact_angle_deg if contact_angle_deg is None else contact_angle_deg)
    fi, fo = bearing.f_inner, bearing.f_outer
    rx_i = d * (dm - d * math.cos(a)) / (2 * dm)
    ry_i = fi * d / (2 * fi - 1)
    rx_o = d * (dm + d * math.cos(a)) / (2 * dm)
    ry_o = fo * d / (2 * fo - 1)
    ki, ei = point_contact_constant(rx_i, ry_i, e_pa, nu, method=method)
    ko, eo = point_contact_constant(rx_o, ry_o, e_pa, nu, method=method)
    return ContactStiffness(ki, ko, series_constant(ki, ko, 1.5), 1.5, ei, eo, method)


# ---- radial load distribution (Harris Ch. 7) ---------------------------------------------


#: Nodes of the load integral's Gauss–Jacobi rule: ≤ 2e-12 relative from a 300-node rule over
#: 1e-8 ≤ ε ≤ 3 for n = 3/2 and 10/9 (measured; scipy's adaptive quad agrees to 1e-12 for ε > 1e-4).
_JR_NODES = 64


@lru_cache(maxsize=4)
def _jacobi_rule(n: float) -> tuple[np.ndarray, np.ndarray]:
    """The load integral's rule: :func:`~bearingdiag.bearing._gauss_jacobi.gauss_jacobi` with
    ``_JR_NODES`` nodes for the weight (1 − x)ⁿ (n = 0: Gauss–Legendre)."""
    return gauss_jacobi(_JR_NODES, n)


@lru_cache(maxsize=256)
def load_integral_jr(eps: float, n: float = 1.5) -> float:
    """Radial load integral J_r(ε) = (1/2π)∫[1 − (1−cos ψ)/(2ε)]ⁿ cos ψ dψ over the load zone.

    J_r(0.5) = 0.22883 for balls (Harris & Kotzalas Ch. 7). Inside the load zone the bracket
    is (cos ψ − cos ψ_l)/(2ε) = sin((ψ_l+ψ)/2)·sin((ψ_l−ψ)/2)/ε, which vanishes like
    (ψ_l − ψ)ⁿ at the zone's edge: a Gauss–Jacobi rule with the weight (1 − x)ⁿ on
    ψ = ψ_l(1 + x)/2 integrates the rest, which is smooth, to rounding (the rule by Newton's
    iteration on the Jacobi polynomial, :func:`_jacobi_rule`). The product
    form and ψ_l = 2·asin(√ε) keep small load zones free of the cancellation in 1 − cos ψ. A
    whole ring in contact (ε ≥ 1) has a smooth integrand over [0, π]: Gauss–Legendre. No
    adaptive quadrature: scipy.integrate and scipy.optimize are not imported by an analysis.
    """
    if eps <= 0:
        return 0.0
    if eps >= 1.0:
        x, w = _jacobi_rule(0.0)  # Gauss–Legendre
        psi = 0.5 * math.pi * (1.0 + x)
        v = (np.cos(psi) - (1.0 - 2.0 * eps)) / (2.0 * eps)
        return 0.5 * float(np.dot(w, v**n * np.cos(psi)))
    psi_l = 2.0 * math.asin(math.sqrt(eps))
    x, w = _jacobi_rule(n)
    psi = 0.5 * psi_l * (1.0 + x)
    s = 0.25 * psi_l * (1.0 - x)  # (ψ_l − ψ)/2; sin(s)/(1 − x) = sinc·ψ_l/4
    g = (np.sin(0.5 * (psi_l + psi)) * np.sinc(s / math.pi) * (0.25 * psi_l) / eps) ** n
    return 0.5 * psi_l * float(np.dot(w, g * np.cos(psi))) / math.pi


@dataclass(frozen=True)
class LoadZone:
    """Radial load distribution of a bearing (SI; angles in degrees for reporting)."""

    radial_load_n: float
    clearance_um: float
    delta_r_um: float
    epsilon: float
    half_angle_deg: float
    q_max_n: float
    q_max_ratio: float  # Q_max·Z/F_r
    n_loaded: int | None
    model: str

    def as_dict(self) -> dict[str, float | int | str | None]:
        """JSON-ready mapping."""
        return {
            "model": self.model,
            "radial_load_n": self.radial_load_n,
            "clearance_um": self.clearance_um,
            "epsilon": self.epsilon,
            "half_angle_deg": self.half_angle_deg,
            "q_max_n": self.q_max_n,
            "q_max_z_over_fr": self.q_max_ratio,
            "delta_r_um": self.delta_r_um,
            "n_loaded": self.n_loaded,
        }


def _check_load_inputs(radial_load_n: float, clearance_um: float, k_n: float) -> None:
    if not (math.isfinite(radial_load_n) and radial_load_n > 0):
        raise ParameterError(
            f"radial load must be a positive number of newtons, got {radial_load_n}"
        )
    if not math.isfinite(clearance_um) or clearance_um < -1000:
        raise ParameterError(f"clearance must be a finite number of µm, got {clearance_um}")
    if k_n <= 0:
        raise ParameterError("contact constant K must be positive")


def radial_load_distribution(
    n_elements: int,
    k_n: float,
    radial_load_n: float,
    clearance_um: float,
    n: float = 1.5,
) -> LoadZone:
    """Continuous radial load distribution with diametral clearance P_d (Harris Ch. 7).

    Solves ``F_r = Z·K·(δ_r − P_d/2)ⁿ·J_r(ε)`` for the ring approach δ_r, with
    ``ε = ½(1 − P_d/(2δ_r))`` and load-zone half angle ``ψ_l = arccos(P_d/(2δ_r))``.

    Parameters
    ----------
    n_elements : int
        Z.
    k_n : float
        Combined contact constant (N/mⁿ).
    radial_load_n : float
        F_r (N), > 0.
    clearance_um : float
        Diametral clearance P_d (µm); negative means preload.
    n : float
        Load-deflection exponent.

    Returns
    -------
    LoadZone
    """
    _check_load_inputs(radial_load_n, clearance_um, k_n)
    half = clearance_um * 1e-6 / 2.0

    def eps_of(dr: float) -> float:
        return 0.5 * (1.0 - half / dr)

    def resid(dr: float) -> float:
        return n_elements * k_n * (dr - half) ** n * load_integral_jr(eps_of(dr), n) - radial_load_n

    lo = max(half, 0.0) + 1e-15
    if half < 0:  # preload: δ_r may be small; any δ_r>0 with δ_r−half>0
        lo = 1e-12
    hi = max(2 * abs(half), 1e-6)
    while resid(hi) < 0:
        hi *= 2.0
        if hi > 1.0:
            raise ParameterError("load distribution did not converge (load too large)")
    dr = bisect_root(resid, lo, hi, xtol=1e-16, rtol=1e-13)
    eps = eps_of(dr)
    jr = load_integral_jr(eps, n)
    q_max = k_n * (dr - half) ** n
    c = half / dr
    psi_l = 180.0 if c <= -1 else math.degrees(math.acos(min(1.0, c)))
    return LoadZone(
        radial_load_n=radial_load_n,
        clearance_um=clearance_um,
        delta_r_um=dr * 1e6,
        epsilon=eps,
        half_angle_deg=psi_l,
        q_max_n=q_max,
        q_max_ratio=q_max * n_elements / radial_load_n if jr > 0 else float("nan"),
        n_loaded=None,
        model="continuous",
    )


def discrete_ball_loads(
    n_elements: int,
    k_n: float,
    delta_r_m: float,
    clearance_um: float,
    cage_phase_rad: float = 0.0,
    n: float = 1.5,
) -> tuple[np.ndarray, np.ndarray]:
    """Element angles ψ_j (from the load line) and loads Q_j for a ring approach δ_r."""
    psi = cage_phase_rad + 2 * np.pi * np.arange(n_elements) / n_elements
    defl = delta_r_m * np.cos(psi) - clearance_um * 1e-6 / 2
    q = k_n * np.maximum(defl, 0.0) ** n
    return psi, q


def radial_load_distribution_discrete(
    n_elements: int,
    k_n: float,
    radial_load_n: float,
    clearance_um: float,
    cage_phase_rad: float = 0.0,
    n: float = 1.5,
) -> LoadZone:
    """Discrete ball-sum load distribution ``F_r = Σ Q(ψ_j) cos ψ_j`` at a fixed cage phase.

    ``cage_phase_rad = 0`` puts a ball on the load line; ``π/Z`` straddles it. Averaging the
    two brackets the cage-phase dependence (Harris & Kotzalas Ch. 7).
    """
    _check_load_inputs(radial_load_n, clearance_um, k_n)
    half = clearance_um * 1e-6 / 2

    def resid(dr: float) -> float:
        psi, q = discrete_ball_loads(n_elements, k_n, dr, clearance_um, cage_phase_rad, n)
        return float(np.sum(q * np.cos(psi))) - radial_load_n

    hi = max(4 * abs(half), 1e-6)
    while resid(hi) < 0:
        hi *= 2
        if hi > 1.0:
            raise ParameterError("load distribution did not converge (load too large)")
    lo = 1e-15 if half <= 0 else half
    # residual is -F_r until the first ball touches; the bracket holds a sign change.
    dr = bisect_root(resid, lo, hi, xtol=1e-16, rtol=1e-13)
    _psi, q = discrete_ball_loads(n_elements, k_n, dr, clearance_um, cage_phase_rad, n)
    c = half / dr
    return LoadZone(
        radial_load_n=radial_load_n,
        clearance_um=clearance_um,
        delta_r_um=dr * 1e6,
        epsilon=0.5 * (1 - c),
        half_angle_deg=180.0 if c <= -1 else math.degrees(math.acos(min(1.0, c))),
        q_max_n=float(q.max()),
        q_max_ratio=float(q.max()) * n_elements / radial_load_n,
        n_loaded=int(np.count_nonzero(q > 0)),
        model=f"discrete (cage phase {math.degrees(cage_phase_rad):.2f} deg)",
    )


# ---- contact angle under clearance and axial load ----------------------------------------


def groove_centre_distance_m(bearing: Bearing) -> float:
    """A = B·D with B = f_i + f_o − 1 (distance between groove curvature centres)."""
    return (bearing.f_inner + bearing.f_outer - 1.0) * bearing.element_diameter_m


def free_contact_angle_deg(bearing: Bearing, clearance_um: float) -> tuple[float, float]:
    """Free contact angle α₀ (deg) and free end-play P_e (µm) of a deep-groove bearing.

    ``cos α₀ = 1 − P_d/(2A)``, ``P_e = 2A sin α₀`` (Harris & Kotzalas Ch. 2).
    """
    a = groove_centre_distance_m(bearing)
    pd = clearance_um * 1e-6
    if pd < 0:
        raise ParameterError(
            f"clearance must be >= 0 µm for the free contact angle, got {clearance_um}"
        )
    c = 1.0 - pd / (2 * a)
    if c <= 0:
        raise ParameterError(
            f"clearance {clearance_um} µm is too large for this groove geometry (P_d ≥ 2A)"
        )
    alpha0 = math.acos(c)
    return math.degrees(alpha0), 2 * a * math.sin(alpha0) * 1e6


def axial_contact_angle_deg(
    bearing: Bearing, axial_load_n: float, clearance_um: float, k_n: float | None = None
) -> float:
    """Contact angle under pure axial load (closed form, Harris & Kotzalas Ch. 7).

    Solves ``F_a/(Z K A^{1.5}) = sin α (cos α₀/cos α − 1)^{1.5}`` for α > α₀.
    """
    from scipy.optimize import brentq

    if axial_load_n < 0 or not math.isfinite(axial_load_n):
        raise ParameterError(f"axial load must be >= 0 N, got {axial_load_n}")
    alpha0 = math.radians(free_contact_angle_deg(bearing, clearance_um)[0])
    if axial_load_n == 0:
        return math.degrees(alpha0)
    k = k_n if k_n is not None else hertz_constants(bearing).k_total
    a = groove_centre_distance_m(bearing)
    lhs = axial_load_n / (bearing.n_elements * k * a**1.5)

    def g(al: float) -> float:
        return math.sin(al) * (math.cos(alpha0) / math.cos(al) - 1.0) ** 1.5 - lhs

    return math.degrees(brentq(g, alpha0 + 1e-12, math.pi / 2 - 1e-9, xtol=1e-14))


@dataclass(frozen=True)
class CombinedLoadSolution:
    """Ring displacements and element contact state under combined radial + axial load."""

    delta_r_um: float
    delta_a_um: float
    alpha_eff_deg: float
    alpha_j_deg: np.ndarray
    q_j_n: np.ndarray
    psi_j_deg: np.ndarray
    n_loaded: int
    residual_n: float


def combined_load(
    bearing: Bearing,
    radial_load_n: float,
    axial_load_n: float,
    clearance_um: float,
    *,
    cage_phase_rad: float = 0.0,
    k_n: float | None = None,
) -> CombinedLoadSolution:
    """Two-DOF ring displacement (δ_r, δ_a) under combined F_r and F_a (ball bearings).

    For the element at ψ_j: ``s_r = s_r0 + δ_r cos ψ_j``, ``s_a = s_a0 + δ_a``,
    ``δ_j = max(√(s_r²+s_a²) − A, 0)``, ``α_j = atan2(s_a, s_r)``, ``Q_j = K δ_j^{1.5}``;
    solve ``Σ Q_j cos α_j cos ψ_j = F_r`` and ``Σ Q_j sin α_j = F_a`` by scaled least squares.
    Deep-groove bearings start from ``s_r0 = A − P_d/2, s_a0 = 0``; angular-contact ones from
    the nominal angle, ``s_r0 = A cos α_n, s_a0 = A sin α_n``.

    Returns the load-weighted ``α_eff = arccos(ΣQ_j cos α_j / ΣQ_j)`` (Harris & Kotzalas Ch. 7).
    """
    from scipy.optimize import least_squares

    if bearing.is_roller:
        raise ParameterError("combined radial/axial contact-angle solve applies to ball bearings")
    for name, v in (("radial", radial_load_n), ("axial", axial_load_n)):
        if not math.isfinite(v) or v < 0:
            raise ParameterError(f"{name} load must be >= 0 N, got {v}")
    if radial_load_n == 0 and axial_load_n == 0:
        raise ParameterError("need a radial or axial load > 0")
    k = k_n if k_n is not None else hertz_constants(bearing).k_total
    a = groove_centre_distance_m(bearing)
    z = bearing.n_elements
    psi = cage_phase_rad + 2 * np.pi * np.arange(z) / z
    if bearing.contact_angle_deg > 0:
        an = bearing.contact_angle_rad
        sr0, sa0 = a * math.cos(an), a * math.sin(an)
    else:
        free_contact_angle_deg(bearing, clearance_um)  # validates P_d < 2A
        sr0, sa0 = a - clearance_um * 1e-6 / 2, 0.0
    scale_f = max(radial_load_n, axial_load_n)
    scale_d = 1e-5

    def state(p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        dr, da = p * scale_d
        sr = sr0 + dr * np.cos(psi)
        sa = sa0 + da
        aj = np.hypot(sr, sa)
        dj = np.maximum(aj - a, 0.0)
        return k * dj**1.5, np.arctan2(sa, sr)

    def resid(p: np.ndarray) -> np.ndarray:
        q, al = state(p)
        return np.array(
            [
                (np.sum(q * np.cos(al) * np.cos(psi)) - radial_load_n) / scale_f,
                (np.sum(q * np.sin(al)) - axial_load_n) / scale_f,
            ]
        )

    # starting guesses: radial Harris solution and pure-axial closed form
    guesses = []
    dr0 = 0.0
    if radial_load_n > 0:
        dr0 = radial_load_distribution(z, k, radial_load_n, clearance_um).delta_r_um * 1e-6
    da0 = 0.0
    if axial_load_n > 0 and bearing.contact_angle_deg == 0:
        al = math.radians(axial_contact_angle_deg(bearing, axial_load_n, clearance_um, k))
        da0 = sr0 * math.tan(al)
    elif axial_load_n > 0:
        da0 = 1e-5
    guesses = [(dr0, da0), (dr0, 0.5 * da0), (0.5 * dr0, da0), (dr0 * 1.5, da0 * 1.2 + 1e-6)]
    best = None
    for g in guesses:
        sol = least_squares(
            resid,
            np.array(g) / scale_d,
            method="lm",
            xtol=1e-15,
            ftol=1e-15,
            gtol=1e-15,
            max_nfev=2000,
        )
        if best is None or sol.cost < best.cost:
            best = sol
        if sol.cost < 1e-20:
            break
    assert best is not None
    q, al = state(best.x)
    res = float(np.max(np.abs(resid(best.x)))) * scale_f
    if res > 1e-3 * scale_f:
        raise ParameterError(
            f"combined-load solve did not converge (residual {res:.3g} N); "
            "check loads and clearance"
        )
    qs = float(np.sum(q))
    alpha_eff = math.degrees(math.acos(min(1.0, float(np.sum(q * np.cos(al))) / qs))) if qs else 0.0
    return CombinedLoadSolution(
        delta_r_um=float(best.x[0] * scale_d * 1e6),
        delta_a_um=float(best.x[1] * scale_d * 1e6),
        alpha_eff_deg=alpha_eff,
        alpha_j_deg=np.degrees(al),
        q_j_n=q,
        psi_j_deg=np.degrees(psi),
        n_loaded=int(np.count_nonzero(q > 0)),
        residual_n=res,
    )
