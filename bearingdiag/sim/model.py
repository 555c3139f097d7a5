"""Right-hand side and fixed-step RK4 integrator of the 5-DOF bearing model (numba).

Equations of physics.md §3.1 (Sawalhi & Randall, *MSSP* 22 (2008) 1924) with Hertz contacts,
clearance, unbalance, gravity, an external radial load, per-ball slip and a localized defect. A
vectorised NumPy twin exists only to check the compiled kernel on short runs.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

# ---- layout of the parameter vector ``par`` ----------------------------------------------
M_S, C_S, K_S = 0, 1, 2
M_H, C_H, K_H = 3, 4, 5
M_R, C_R, K_R = 6, 7, 8
K_N, N_EXP, GAP = 9, 10, 11
F_R, GRAV, F_U = 12, 13, 14
OMEGA_S, OMEGA_C, PHI0 = 15, 16, 17
FAULT, PROFILE, PHI_D0, DPHI_D, R_RACE = 18, 19, 20, 21, 22
WIDTH, DMAX, KAPPA, DEPTH, R_BALL = 23, 24, 25, 26, 27
OMEGA_B, THETA_B0, BALL_J, DMAX_I, KAPPA_I = 28, 29, 30, 31, 32
N_BALLS, SLIP_DT, SLIP_ON = 33, 34, 35
VAR_ON, SPD_DT = 36, 37  # varying speed: on/off, knot spacing (s) of the speed table ``spd``
N_PAR = 38

N_STATE = 10  # x_s, y_s, x_h, y_h, y_b, then their velocities
N_OUT = 5  # acc_resonator, acc_housing_y, acc_housing_x, rel_disp_y, rel_disp_x

TWO_PI = 2.0 * math.pi


@njit(cache=True, error_model="numpy")
def _wrap_2pi(a: float) -> float:
    return a - TWO_PI * math.floor(a / TWO_PI)


@njit(cache=True, error_model="numpy")
def _wrap_pi(a: float) -> float:
    return a - TWO_PI * math.floor((a + math.pi) / TWO_PI)


@njit(cache=True, error_model="numpy")
def _profile(x: float, w: float, dmax: float, kappa: float, h: float, r: float, code: int) -> float:
    """Δ(x) for x in [0, W]: 0 rect, 1 halfsine, 2 ballpath (physics.md §3.3)."""
    if x < 0.0 or x > w:
        return 0.0
    if code == 0:
        return dmax
    if code == 1:
        return dmax * math.sin(math.pi * x / w)
    u = min(x, w - x)
    v = kappa * (r - math.sqrt(r * r - u * u))
    return v if v < h else h


@njit(cache=True, error_model="numpy")
def shaft_angle(t: float, par: np.ndarray, spd: np.ndarray, shaft: np.ndarray) -> None:
    """Shaft angle θ_s(t) (rad) and speed ω_s(t) (rad/s) into ``shaft[0:2]``.

    Constant speed: θ_s = ω_s t. Varying speed: ω_s is piecewise linear between the knots
    ``spd[k, 0]`` (rad/s) at t_k = k·h, and θ_s its exact integral, ``spd[k, 1]`` = θ_s(t_k) plus
    ω_k τ + ½ (ω_{k+1} − ω_k) τ²/h; past the last knot the speed stays at its last value.
    """
    if par[VAR_ON] < 0.5:
        shaft[0] = par[OMEGA_S] * t
        shaft[1] = par[OMEGA_S]
        return
    h = par[SPD_DT]
    last = spd.shape[0] - 1
    k = int(math.floor(t / h))  # noqa: RUF046 (explicit int for numba typing)
    if k < 0:
        shaft[0] = spd[0, 1] + spd[0, 0] * t
        shaft[1] = spd[0, 0]
        return
    if k >= last:
        shaft[0] = spd[last, 1] + spd[last, 0] * (t - last * h)
        shaft[1] = spd[last, 0]
        return
    tau = t - k * h
    w0 = spd[k, 0]
    dw = spd[k + 1, 0] - w0
    shaft[0] = spd[k, 1] + w0 * tau + 0.5 * dw * tau * tau / h
    shaft[1] = w0 + dw * tau / h


@njit(cache=True, error_model="numpy")
def ball_kinematics(
    t: float,
    par: np.ndarray,
    zeta: np.ndarray,
    cphi: np.ndarray,
    sphi: np.ndarray,
    delta: np.ndarray,
) -> None:
    """Ball angles φ_j(t) (as cos/sin) and defect depths Δ_j(t) at constant speed."""
    spd = np.zeros((2, 2))
    shaft = np.empty(2)
    ball_kinematics_var(t, par, zeta, spd, cphi, sphi, delta, shaft)


@njit(cache=True, error_model="numpy")
def ball_kinematics_var(
    t: float,
    par: np.ndarray,
    zeta: np.ndarray,
    spd: np.ndarray,
    cphi: np.ndarray,
    sphi: np.ndarray,
    delta: np.ndarray,
    shaft: np.ndarray,
) -> None:
    """Ball angles φ_j(t) (as cos/sin) and defect depths Δ_j(t): everything that is not state.

    φ_j = φ₀ + 2π j/Z + θ_c(t) + ζ_j(t); Δ_j from the outer (stationary), inner (rotating with
    the shaft) or ball (spin angle in the cage frame) defect. The cage angle θ_c and the ball
    spin angle are fixed ratios of the shaft angle θ_s (rolling kinematics), so at a varying
    speed they integrate the instantaneous speed; at constant speed θ_c = ω_c t exactly as
    before. ``shaft`` receives θ_s and ω_s (for the unbalance force).
    """
    z = int(par[N_BALLS])
    fault = int(par[FAULT])
    code = int(par[PROFILE])
    shaft_angle(t, par, spd, shaft)
    ths = shaft[0]
    if par[VAR_ON] < 0.5:
        cage = par[OMEGA_C] * t
        spin = par[OMEGA_B] * t
    else:
        cage = par[OMEGA_C] / par[OMEGA_S] * ths
        spin = par[OMEGA_B] / par[OMEGA_S] * ths
    base = par[PHI0] + cage
    slip_on = par[SLIP_ON] > 0.5
    # knot index and fraction of the slip schedule, shared by all balls
    last = zeta.shape[0] - 1
    sk = t / par[SLIP_DT]
    k = int(math.floor(sk))  # noqa: RUF046 (explicit int for numba typing)
    fr = sk - k
    if k >= last:
        k, fr = last - 1, 1.0
    elif k < 0:
        k, fr = 0, 0.0
    for j in range(z):
        phi = base + TWO_PI * j / z
        if slip_on:
            phi += zeta[k, j] * (1.0 - fr) + zeta[k + 1, j] * fr
        cphi[j] = math.cos(phi)
        sphi[j] = math.sin(phi)
        d = 0.0
        if fault == 1 or fault == 2:
            if fault == 1:  # outer race: the defect is fixed, the ball runs over it
                u = _wrap_2pi(phi - par[PHI_D0])
            else:  # inner race: the defect turns with the shaft and overtakes the ball
                u = _wrap_2pi(par[PHI_D0] + ths + par[DPHI_D] - phi)
            if u <= par[DPHI_D]:
                d = _profile(
                    par[R_RACE] * u,
                    par[WIDTH],
                    par[DMAX],
                    par[KAPPA],
                    par[DEPTH],
                    par[R_BALL],
                    code,
                )
        elif fault == 3 and j == int(par[BALL_J]):
            half = 0.5 * par[DPHI_D]
            th = par[THETA_B0] + spin
            so = _wrap_pi(th)
            si = _wrap_pi(th - math.pi)
            # the defect meets the outer race at spin angle 0, the inner race at π
            hit, s, dmax, kappa = False, 0.0, 0.0, 0.0
            if abs(so) <= half:
                hit, s, dmax, kappa = True, so, par[DMAX], par[KAPPA]
            elif abs(si) <= half:
                hit, s, dmax, kappa = True, si, par[DMAX_I], par[KAPPA_I]
            if hit:
                d = _profile(
                    par[R_BALL] * (s + half),
                    par[WIDTH],
                    dmax,
                    kappa,
                    par[DEPTH],
                    par[R_BALL],
                    code,
                )
        delta[j] = d


@njit(cache=True, error_model="numpy")
def rhs(
    t: float,
    y: np.ndarray,
    par: np.ndarray,
    cphi: np.ndarray,
    sphi: np.ndarray,
    delta: np.ndarray,
    dy: np.ndarray,
    q: np.ndarray,
) -> None:
    """dy/dt of the 5-DOF model at constant speed (see :func:`rhs_var`)."""
    rhs_var(y, par, cphi, sphi, delta, dy, q, par[OMEGA_S] * t, par[F_U])


@njit(cache=True, error_model="numpy")
def rhs_var(
    y: np.ndarray,
    par: np.ndarray,
    cphi: np.ndarray,
    sphi: np.ndarray,
    delta: np.ndarray,
    dy: np.ndarray,
    q: np.ndarray,
    th: float,
    fu: float,
) -> None:
    """dy/dt of the 5-DOF model for given ball angles and defect depths (physics.md §3.1).

    ``th`` is the shaft angle (rad) and ``fu`` the unbalance force (N), m e ω_s(t)².

    Contact resultants F_x = ΣQ_j cos φ_j, F_y = ΣQ_j sin φ_j act on the housing, their negatives
    on the shaft; Q_j = K_n max(δ_j, 0)^n with δ_j = (x_s−x_h)cos φ_j + (y_s−y_h)sin φ_j − c − Δ_j.
    """
    z = int(par[N_BALLS])
    kn = par[K_N]
    nexp = par[N_EXP]
    gap = par[GAP]
    rx = y[0] - y[2]
    ry = y[1] - y[3]
    fx = 0.0
    fy = 0.0
    for j in range(z):
        dj = rx * cphi[j] + ry * sphi[j] - gap - delta[j]
        if dj > 0.0:
            if nexp == 1.5:
                qj = kn * dj * math.sqrt(dj)
            else:
                qj = kn * dj**nexp
            fx += qj * cphi[j]
            fy += qj * sphi[j]
        else:
            qj = 0.0
        q[j] = qj
    g = par[GRAV]
    ms, mh, mr = par[M_S], par[M_H], par[M_R]
    dy[0] = y[5]
    dy[1] = y[6]
    dy[2] = y[7]
    dy[3] = y[8]
    dy[4] = y[9]
    dy[5] = (fu * math.cos(th) - par[C_S] * y[5] - par[K_S] * y[0] - fx) / ms
    dy[6] = (fu * math.sin(th) - ms * g - par[F_R] - par[C_S] * y[6] - par[K_S] * y[1] - fy) / ms
    dy[7] = (fx - par[C_H] * y[7] - par[K_H] * y[2]) / mh
    fres = par[C_R] * (y[8] - y[9]) + par[K_R] * (y[3] - y[4])
    dy[8] = (fy - mh * g - par[C_H] * y[8] - par[K_H] * y[3] - fres) / mh
    dy[9] = (fres - mr * g) / mr


@njit(cache=True, error_model="numpy")
def integrate_rk4(
    y0: np.ndarray,
    par: np.ndarray,
    zeta: np.ndarray,
    dt: float,
    n_steps: int,
    out: np.ndarray,
    out_q: np.ndarray,
    store_q: bool,
    n0: int = 0,
) -> np.ndarray:
    """Fixed-step classical RK4 from t = n0·dt at constant speed; see :func:`integrate_rk4_var`."""
    return integrate_rk4_var(y0, par, zeta, np.zeros((2, 2)), dt, n_steps, out, out_q, store_q, n0)


@njit(cache=True, error_model="numpy")
def integrate_rk4_var(
    y0: np.ndarray,
    par: np.ndarray,
    zeta: np.ndarray,
    spd: np.ndarray,
    dt: float,
    n_steps: int,
    out: np.ndarray,
    out_q: np.ndarray,
    store_q: bool,
    n0: int = 0,
) -> np.ndarray:
    """Fixed-step classical RK4 from t = n0·dt; returns the final state.

    ``out[n]`` holds, at t = (n0 + n)·dt (n = 0 … n_steps−1), the resonator acceleration ÿ_b, the
    housing accelerations ÿ_h and ẍ_h, and the relative displacements y_s−y_h and x_s−x_h;
    ``out_q[n]`` the ball loads when ``store_q``. The ball angles are evaluated once per distinct
    time (t_n, t_n+dt/2), since RK4's two midpoint stages share their time. ``spd`` is the speed
    table of :func:`shaft_angle` (used when ``par[VAR_ON]`` is set).
    """
    z = int(par[N_BALLS])
    y = y0.copy()
    k1 = np.empty(N_STATE)
    k2 = np.empty(N_STATE)
    k3 = np.empty(N_STATE)
    k4 = np.empty(N_STATE)
    yt = np.empty(N_STATE)
    q = np.empty(z)
    c0 = np.empty(z)
    s0 = np.empty(z)
    d0 = np.empty(z)
    ch = np.empty(z)
    sh = np.empty(z)
    dh = np.empty(z)
    sf0 = np.empty(2)
    sfh = np.empty(2)
    var = par[VAR_ON] > 0.5
    fu0 = par[F_U]
    om0 = par[OMEGA_S]
    ball_kinematics_var(n0 * dt, par, zeta, spd, c0, s0, d0, sf0)
    half = 0.5 * dt
    for n in range(n_steps):
        t = (n0 + n) * dt
        f0 = fu0 * (sf0[1] / om0) ** 2 if var else fu0
        rhs_var(y, par, c0, s0, d0, k1, q, sf0[0], f0)
        out[n, 0] = k1[9]
        out[n, 1] = k1[8]
        out[n, 2] = k1[7]
        out[n, 3] = y[1] - y[3]
        out[n, 4] = y[0] - y[2]
        if store_q:
            for j in range(z):
                out_q[n, j] = q[j]
        ball_kinematics_var(t + half, par, zeta, spd, ch, sh, dh, sfh)
        fh = fu0 * (sfh[1] / om0) ** 2 if var else fu0
        for i in range(N_STATE):
            yt[i] = y[i] + half * k1[i]
        rhs_var(yt, par, ch, sh, dh, k2, q, sfh[0], fh)
        for i in range(N_STATE):
            yt[i] = y[i] + half * k2[i]
        rhs_var(yt, par, ch, sh, dh, k3, q, sfh[0], fh)
        t1 = (n0 + n + 1) * dt
        ball_kinematics_var(t1, par, zeta, spd, c0, s0, d0, sf0)
        f1 = fu0 * (sf0[1] / om0) ** 2 if var else fu0
        for i in range(N_STATE):
            yt[i] = y[i] + dt * k3[i]
        rhs_var(yt, par, c0, s0, d0, k4, q, sf0[0], f1)
        for i in range(N_STATE):
            y[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
    return y


@njit(cache=True, error_model="numpy")
def rhs_full(t: float, y: np.ndarray, par: np.ndarray, zeta: np.ndarray) -> np.ndarray:
    """dy/dt as a function of (t, y) alone, for adaptive solvers (benchmark baseline)."""
    z = int(par[N_BALLS])
    c = np.empty(z)
    s = np.empty(z)
    d = np.empty(z)
    q = np.empty(z)
    dy = np.empty(N_STATE)
    ball_kinematics(t, par, zeta, c, s, d)
    rhs(t, y, par, c, s, d, dy, q)
    return dy


# ---- NumPy twin (tests only) -------------------------------------------------------------


def _profile_np(x: np.ndarray, par: np.ndarray, dmax: float, kappa: float) -> np.ndarray:
    w, h, r = par[WIDTH], par[DEPTH], par[R_BALL]
    code = int(par[PROFILE])
    inside = (x >= 0.0) & (x <= w)
    if code == 0:
        v = np.full_like(x, dmax)
    elif code == 1:
        v = dmax * np.sin(np.pi * x / w)
    else:
        u = np.clip(np.minimum(x, w - x), 0.0, None)
        v = np.minimum(kappa * (r - np.sqrt(r * r - u * u)), h)
    return np.where(inside, v, 0.0)


def ball_kinematics_np(
    t: float, par: np.ndarray, zeta: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Vectorised twin of :func:`ball_kinematics` (returns cos φ, sin φ, Δ)."""
    z = int(par[N_BALLS])
    j = np.arange(z)
    phi = par[PHI0] + par[OMEGA_C] * t + TWO_PI * j / z
    if par[SLIP_ON] > 0.5:
        s = t / par[SLIP_DT]
        k = math.floor(s)
        last = zeta.shape[0] - 1
        if k >= last:
            phi = phi + zeta[last]
        else:
            fr = s - k
            phi = phi + (zeta[k] * (1.0 - fr) + zeta[k + 1] * fr)
    delta = np.zeros(z)
    fault = int(par[FAULT])
    if fault == 1:
        u = np.mod(phi - par[PHI_D0], TWO_PI)
        delta = np.where(
            u <= par[DPHI_D], _profile_np(par[R_RACE] * u, par, par[DMAX], par[KAPPA]), 0.0
        )
    elif fault == 2:
        u = np.mod(par[PHI_D0] + par[OMEGA_S] * t + par[DPHI_D] - phi, TWO_PI)
        delta = np.where(
            u <= par[DPHI_D], _profile_np(par[R_RACE] * u, par, par[DMAX], par[KAPPA]), 0.0
        )
    elif fault == 3:
        half = 0.5 * par[DPHI_D]
        th = par[THETA_B0] + par[OMEGA_B] * t
        so = (th + np.pi) % TWO_PI - np.pi
        si = (th - np.pi + np.pi) % TWO_PI - np.pi
        bj = int(par[BALL_J])
        if abs(so) <= half:
            delta[bj] = _profile_np(
                np.array([par[R_BALL] * (so + half)]), par, par[DMAX], par[KAPPA]
            )[0]
        elif abs(si) <= half:
            delta[bj] = _profile_np(
                np.array([par[R_BALL] * (si + half)]), par, par[DMAX_I], par[KAPPA_I]
            )[0]
    return np.cos(phi), np.sin(phi), delta


def rhs_np(t: float, y: np.ndarray, par: np.ndarray, kin: tuple) -> np.ndarray:
    """Vectorised twin of :func:`rhs`."""
    c, s, d = kin
    dj = (y[0] - y[2]) * c + (y[1] - y[3]) * s - par[GAP] - d
    q = par[K_N] * np.maximum(dj, 0.0) ** par[N_EXP]
    fx, fy = float(np.sum(q * c)), float(np.sum(q * s))
    th = par[OMEGA_S] * t
    ms, mh, mr, g = par[M_S], par[M_H], par[M_R], par[GRAV]
    fres = par[C_R] * (y[8] - y[9]) + par[K_R] * (y[3] - y[4])
    return np.array(
        [
            y[5],
            y[6],
            y[7],
            y[8],
            y[9],
            (par[F_U] * math.cos(th) - par[C_S] * y[5] - par[K_S] * y[0] - fx) / ms,
            (par[F_U] * math.sin(th) - ms * g - par[F_R] - par[C_S] * y[6] - par[K_S] * y[1] - fy)
            / ms,
            (fx - par[C_H] * y[7] - par[K_H] * y[2]) / mh,
            (fy - mh * g - par[C_H] * y[8] - par[K_H] * y[3] - fres) / mh,
            (fres - mr * g) / mr,
        ]
    )


def integrate_rk4_np(
    y0: np.ndarray, par: np.ndarray, zeta: np.ndarray, dt: float, n_steps: int
) -> tuple[np.ndarray, np.ndarray]:
    """Pure-NumPy RK4 with the same outputs as :func:`integrate_rk4` (slow; tests only)."""
    y = y0.astype(float).copy()
    out = np.empty((n_steps, N_OUT))
    for n in range(n_steps):
        t = n * dt
        k1 = rhs_np(t, y, par, ball_kinematics_np(t, par, zeta))
        out[n] = (k1[9], k1[8], k1[7], y[1] - y[3], y[0] - y[2])
        kin_h = ball_kinematics_np(t + 0.5 * dt, par, zeta)
        k2 = rhs_np(t + 0.5 * dt, y + 0.5 * dt * k1, par, kin_h)
        k3 = rhs_np(t + 0.5 * dt, y + 0.5 * dt * k2, par, kin_h)
        t1 = (n + 1) * dt
        k4 = rhs_np(t1, y + dt * k3, par, ball_kinematics_np(t1, par, zeta))
        y = y + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    return y, out
