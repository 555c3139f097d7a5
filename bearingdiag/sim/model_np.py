"""Vectorised NumPy twin of the compiled 5-DOF model (tests only): the same equations, slow.

It checks :func:`bearingdiag.sim.model.integrate_rk4` on short runs (physics.md §3.1).
"""

from __future__ import annotations

import math

import numpy as np

from bearingdiag.sim.model import (
    BALL_J,
    C_H,
    C_R,
    C_S,
    DEPTH,
    DMAX,
    DMAX_I,
    DPHI_D,
    F_R,
    F_U,
    FAULT,
    GAP,
    GRAV,
    K_H,
    K_N,
    K_R,
    K_S,
    KAPPA,
    KAPPA_I,
    M_H,
    M_R,
    M_S,
    N_BALLS,
    N_EXP,
    N_OUT,
    OMEGA_B,
    OMEGA_C,
    OMEGA_S,
    ONSET_A,
    ONSET_D,
    ONSET_S,
    PHI0,
    PHI_D0,
    PROFILE,
    R_BALL,
    R_RACE,
    SLIP_DT,
    SLIP_ON,
    THETA_B0,
    TWO_PI,
    WIDTH,
)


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
    """Vectorised twin of the equations of :func:`~bearingdiag.sim.model.rhs_full`."""
    c, s, d = kin
    dj = (y[0] - y[2]) * c + (y[1] - y[3]) * s - par[GAP] - d
    if par[ONSET_D] > 0.0:  # the crowned-roller onset law (equilibrium.onset_law)
        pos = np.maximum(dj, 0.0)
        q = np.where(
            pos < par[ONSET_D],
            par[ONSET_A] * pos**1.5,
            par[K_N] * np.maximum(pos - par[ONSET_S], 0.0) ** par[N_EXP],
        )
    else:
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
