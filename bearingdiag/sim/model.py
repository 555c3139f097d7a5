"""Right-hand side and fixed-step RK4 integrator of the 5-DOF bearing model (numba).

Equations of physics.md §3.1 (Sawalhi & Randall, *MSSP* 22 (2008) 1924) with Hertz contacts,
clearance, unbalance, gravity, an external radial load, per-ball slip and a localized defect. A
vectorised NumPy twin (:mod:`bearingdiag.sim.model_np`) exists only to check the compiled kernel
on short runs.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from bearingdiag.sim._inline import KERNEL_PIPELINE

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
ONSET_D, ONSET_A, ONSET_S = 38, 39, 40  # crowned-roller onset: δ_t (m; 0 = off), A, s
N_PAR = 41

N_STATE = 10  # x_s, y_s, x_h, y_h, y_b, then their velocities
N_OUT = 5  # acc_resonator, acc_housing_y, acc_housing_x, rel_disp_y, rel_disp_x

TWO_PI = 2.0 * math.pi
INV_TWO_PI = 1.0 / TWO_PI  # a multiplication, not a division, per ball and half-step


@njit(cache=True, error_model="numpy")
def _wrap_2pi(a: float) -> float:
    return a - TWO_PI * np.floor(a * INV_TWO_PI)


@njit(cache=True, error_model="numpy")
def _wrap_pi(a: float) -> float:
    return a - TWO_PI * np.floor((a + math.pi) * INV_TWO_PI)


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
def _onset_q(dj: float, kn: float, nexp: float, d_on: float, a_on: float, s_on: float) -> float:
    """Q of the crowned-roller onset law (equilibrium.onset_law): A δ^1.5 below δ_t, then
    K_n (δ − s)ⁿ; 0 when the contact is open."""
    if dj <= 0.0:
        return 0.0
    if dj < d_on:
        return a_on * dj * math.sqrt(dj)
    return kn * (dj - s_on) ** nexp


@njit(cache=True, error_model="numpy")
def _defect_tuple(par: np.ndarray) -> tuple:
    """The defect's parameters as a tuple (passed by value: no reference counting in loops)."""
    return (
        par[PHI_D0],
        par[DPHI_D],
        par[R_RACE],
        par[WIDTH],
        par[DMAX],
        par[KAPPA],
        par[DEPTH],
        par[R_BALL],
        par[THETA_B0],
        par[DMAX_I],
        par[KAPPA_I],
    )


@njit(cache=True, error_model="numpy")
def _depth(
    fault: int, code: int, is_ball_j: bool, phi: float, ths: float, spin: float, dp: tuple
) -> float:
    """Defect depth Δ_j (m) of one ball at angle φ_j, shaft angle θ_s and ball spin angle.

    Outer race: the defect is fixed and the ball runs over it; inner race: the defect turns
    with the shaft and overtakes the ball; ball: the defect on ball ``BALL_J`` meets the outer
    race at spin angle 0 and the inner race at π (physics.md §3.3). ``dp`` is
    :func:`_defect_tuple`.
    """
    phid0, dphid, rrace, width, dmax, kappa, depth, rball, thetab0, dmaxi, kappai = dp
    if fault == 1 or fault == 2:
        if fault == 1:
            u = _wrap_2pi(phi - phid0)
        else:
            u = _wrap_2pi(phid0 + ths + dphid - phi)
        if u <= dphid:
            return _profile(rrace * u, width, dmax, kappa, depth, rball, code)
        return 0.0
    if fault == 3 and is_ball_j:
        half = 0.5 * dphid
        th = thetab0 + spin
        so = _wrap_pi(th)
        si = _wrap_pi(th - math.pi)
        if abs(so) <= half:
            return _profile(rball * (so + half), width, dmax, kappa, depth, rball, code)
        if abs(si) <= half:
            return _profile(rball * (si + half), width, dmaxi, kappai, depth, rball, code)
    return 0.0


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


# fused multiply-add, reassociated sums (the contact loop vectorises) and x/m as x·(1/m): each
# moves a result by round-off only (the step-size test and the NumPy twin, 1e-9, bound it).
# No "nnan"/"ninf": a diverging integration must still produce NaN for the caller's check.
KERNEL_FASTMATH = {"contract", "reassoc", "nsz", "arcp"}
SEG = 64  # half-steps between direct evaluations of the ball angles' cos/sin (integrate_rk4_var)
_STAGE_ROW = (0, 1, 1, 0)  # kinematics row of each RK4 stage: t_n, t_n + dt/2 (twice), t_n+1
_CONSTANT_SPEED = np.zeros((2, 2))  # the speed table integrate_rk4 passes (unused: VAR_ON unset)


@njit(cache=True, error_model="numpy")
def ball_kinematics(
    t: float,
    par: np.ndarray,
    zeta: np.ndarray,
    cphi: np.ndarray,
    sphi: np.ndarray,
    delta: np.ndarray,
) -> None:
    """Ball angles φ_j(t) (as cos/sin) and defect depths Δ_j(t) at constant speed: everything
    that is not state (physics.md §3.2, §3.3; the reference form of what
    :func:`_half_step_kinematics` computes in the kernel).

    φ_j = φ₀ + 2π j/Z + ω_c t + ζ_j(t); Δ_j from the outer (stationary), inner (rotating with
    the shaft) or ball (spin angle in the cage frame) defect.
    """
    z = int(par[N_BALLS])
    fault = int(par[FAULT])
    code = int(par[PROFILE])
    ths = par[OMEGA_S] * t
    spin = par[OMEGA_B] * t
    base = par[PHI0] + par[OMEGA_C] * t
    slip_on = par[SLIP_ON] > 0.5
    dp = _defect_tuple(par)
    ballj = int(par[BALL_J])
    k, fr = _slip_knot(t / par[SLIP_DT], zeta.shape[0] - 1)  # shared by all balls
    for j in range(z):
        phi = base + TWO_PI * j / z
        if slip_on:
            phi += zeta[k, j] * (1.0 - fr) + zeta[k + 1, j] * fr
        cphi[j] = math.cos(phi)
        sphi[j] = math.sin(phi)
        delta[j] = _depth(fault, code, j == ballj, phi, ths, spin, dp)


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
    """Fixed-step classical RK4 from t = n0·dt at constant speed; see :func:`integrate_rk4_var`.

    A plain Python call of the compiled :func:`integrate_rk4_var`, not a compiled wrapper: a
    compiled non-fastmath wrapper loaded from numba's cache ran different machine code from
    the same wrapper freshly compiled (results ~1e-10 apart), so a simulation did not repeat
    bit for bit between a first and a later process. The kernel called directly does.
    """
    return integrate_rk4_var(y0, par, zeta, _CONSTANT_SPEED, dt, n_steps, out, out_q, store_q, n0)


@njit(cache=True, error_model="numpy")
def _t_half(m: int, dt: float) -> float:
    """Time of half-step ``m``: t_n = n·dt for m = 2n, t_n + dt/2 for m = 2n + 1."""
    t = (m // 2) * dt
    return t + 0.5 * dt if m % 2 == 1 else t


# ---- the kernel's pieces: set-up, kinematics, contact forces, equations of motion, RK4 stage,
# outputs. numba copies them into the kernel before type inference (inline="always": one
# function, the kernel's flags) and the kernel's pipeline (bearingdiag.sim._inline) forwards the
# copies of their arguments: no call and no reference counting in the inner loop.
_piece = njit(cache=True, error_model="numpy", fastmath=KERNEL_FASTMATH, inline="always")


@_piece
def _kernel_constants(par: np.ndarray) -> tuple:
    """Set-up: the model's constants, read once from the parameter vector ``par`` (layout
    ``M_S`` … ``ONSET_S`` above; physics.md §3.1–§3.4).

    Returns
    -------
    law : tuple
        Contact law: K_n, n, c, the onset's δ_t, A and s, onset on, Hertz point contact.
    body : tuple
        m_s, c_s, k_s, m_h, c_h, k_h, m_r, c_r, k_r, g, F_r (SI).
    kin : tuple
        ω_s, ω_c, ω_b (rad/s), φ₀ (rad), F_u (N), fault, profile and defect-ball codes, slip
        on, slip knot spacing (s), varying speed on.
    """
    d_on = par[ONSET_D]
    onset = d_on > 0.0
    nexp = par[N_EXP]
    hertz_ball = nexp == 1.5 and not onset
    law = (par[K_N], nexp, par[GAP], d_on, par[ONSET_A], par[ONSET_S], onset, hertz_ball)
    body = (
        par[M_S], par[C_S], par[K_S], par[M_H], par[C_H], par[K_H], par[M_R], par[C_R], par[K_R],
        par[GRAV], par[F_R],
    )  # fmt: skip
    kin = (
        par[OMEGA_S], par[OMEGA_C], par[OMEGA_B], par[PHI0], par[F_U], int(par[FAULT]),
        int(par[PROFILE]), int(par[BALL_J]), par[SLIP_ON] > 0.5, par[SLIP_DT], par[VAR_ON] > 0.5,
    )  # fmt: skip
    return law, body, kin


@_piece
def _slip_knot(sk: float, last: int) -> tuple[int, float]:
    """Interval k (0 ≤ k < ``last``) and fraction (0 … 1) of the slip schedule ζ_j at
    ``sk`` = t / knot spacing, clamped to its ends (physics.md §3.2: ζ_j linear between knots)."""
    k = int(math.floor(sk))  # noqa: RUF046 (explicit int for numba typing)
    fr = sk - k
    if k >= last:
        k, fr = last - 1, 1.0
    elif k < 0:
        k, fr = 0, 0.0
    return k, fr


@_piece
def _segment_rotation(
    m: int, dt: float, sk: float, kin: tuple, zeta: np.ndarray, rc: np.ndarray, rs: np.ndarray
) -> bool:
    """Kinematics: at a segment's start (half-step ``m``, t = ``sk`` × knot spacing), the
    rotations by ω_j dt/2 of the ball angles and of the shaft angle into ``rc``, ``rs`` (cos,
    sin; index Z: the shaft), from ``kin`` (:func:`_kernel_constants`) and the slip schedule
    ``zeta`` (knots × Z, rad).

    φ_j = φ₀ + 2πj/Z + ω_c t + ζ_j(t) (physics.md §3.2) is linear in t between two knots of the
    slip schedule, so cos φ_j and sin φ_j advance by one complex multiplication per half-step.
    Returns whether the segment does: not when it crosses a knot or leaves the schedule (every
    half-step is then evaluated directly).
    """
    om_s, om_c, slip_on, slip_dt = kin[0], kin[1], kin[8], kin[9]
    z = rc.shape[0] - 1
    k_end = int(math.floor(_t_half(m + SEG - 1, dt) / slip_dt))  # noqa: RUF046
    raw = int(math.floor(sk))  # noqa: RUF046
    seg_ok = not slip_on or (raw == k_end and 0 <= raw < zeta.shape[0] - 1)
    if seg_ok:
        for j in range(z):
            w = om_c
            if slip_on:
                w += (zeta[raw + 1, j] - zeta[raw, j]) / slip_dt
            rc[j] = math.cos(w * 0.5 * dt)
            rs[j] = math.sin(w * 0.5 * dt)
        rc[z] = math.cos(om_s * 0.5 * dt)
        rs[z] = math.sin(om_s * 0.5 * dt)
    return seg_ok


@_piece
def _half_step_kinematics(
    m: int, dt: float, seg_ok: bool, kin: tuple, dp: tuple,
    par: np.ndarray, zeta: np.ndarray, spd: np.ndarray,
    off: np.ndarray, cph: np.ndarray, sph: np.ndarray, dlt: np.ndarray, fu: np.ndarray,
    rc: np.ndarray, rs: np.ndarray, shaft: np.ndarray,
) -> bool:  # fmt: skip
    """Kinematics at half-step ``m`` into row m % 2: cos φ_j, sin φ_j, Δ_j and the unbalance
    F_u and its direction θ_s (physics.md §3.1–§3.3; :func:`ball_kinematics`, with the shaft
    angle of :func:`shaft_angle` at a varying speed).

    Parameters
    ----------
    m, dt : int, float
        Half-step, at t = :func:`_t_half` (m, dt); RK4 step (s).
    seg_ok : bool
        Whether the current segment advances by rotation (:func:`_segment_rotation`).
    kin, dp : tuple
        Kinematic constants of :func:`_kernel_constants`; the defect of :func:`_defect_tuple`.
    par, zeta, spd : ndarray
        Parameter vector, slip schedule, speed table of :func:`shaft_angle`.
    off, cph, sph, dlt, fu : ndarray
        Ball offsets 2πj/Z; the two latest half-steps' cos φ_j, sin φ_j (2, Z + 1; column Z:
        θ_s), Δ_j (2, Z; m) and F_u (2; N).
    rc, rs, shaft : ndarray
        The segment's rotation (:func:`_segment_rotation`); θ_s and ω_s at a varying speed.

    Returns
    -------
    bool
        ``seg_ok``, renewed at a segment's start.
    """
    om_s, om_c, om_b, phi0, fu0, fault, code, ballj, slip_on, slip_dt, var = kin
    z = off.shape[0]
    r = m % 2
    rp = 1 - r
    rot = not var
    t = _t_half(m, dt)
    if var:
        shaft_angle(t, par, spd, shaft)
        ths = shaft[0]
        cage = om_c / om_s * ths
        spin = om_b / om_s * ths
        fu[r] = fu0 * (shaft[1] / om_s) ** 2
    else:
        ths = om_s * t
        cage = om_c * t
        spin = om_b * t
        fu[r] = fu0
    sk = t / slip_dt
    k, fr = _slip_knot(sk, zeta.shape[0] - 1)
    if rot and m % SEG == 0:  # a new segment: its rotation, unless it crosses a knot
        seg_ok = _segment_rotation(m, dt, sk, kin, zeta, rc, rs)
        direct = True
    else:
        direct = not (rot and seg_ok)
    base = phi0 + cage
    for j in range(z):
        phi = base + off[j]
        if slip_on:
            phi += zeta[k, j] * (1.0 - fr) + zeta[k + 1, j] * fr
        if direct:
            cph[r, j] = math.cos(phi)
            sph[r, j] = math.sin(phi)
        else:
            cph[r, j] = cph[rp, j] * rc[j] - sph[rp, j] * rs[j]
            sph[r, j] = sph[rp, j] * rc[j] + cph[rp, j] * rs[j]
        dlt[r, j] = _depth(fault, code, j == ballj, phi, ths, spin, dp)
    if direct:
        cph[r, z] = math.cos(ths)
        sph[r, z] = math.sin(ths)
    else:
        cph[r, z] = cph[rp, z] * rc[z] - sph[rp, z] * rs[z]
        sph[r, z] = sph[rp, z] * rc[z] + cph[rp, z] * rs[z]
    return seg_ok


@_piece
def _contact_forces(
    yt: np.ndarray, cph: np.ndarray, sph: np.ndarray, dlt: np.ndarray, row: int, law: tuple,
    q: np.ndarray,
) -> tuple[float, float]:  # fmt: skip
    """Contact forces: the loads Q_j into ``q`` (Z) and their resultants on the housing
    (physics.md §3.1, §3.2; Hertz contacts with clearance, Sawalhi & Randall 2008).

    δ_j = (x_s − x_h) cos φ_j + (y_s − y_h) sin φ_j − c − Δ_j from the state ``yt`` and row
    ``row`` of ``cph``, ``sph``, ``dlt``; Q_j = K_n max(δ_j, 0)ⁿ, or the crowned-roller onset
    law (:func:`~bearingdiag.sim.equilibrium.onset_law`), as ``law`` (:func:`_kernel_constants`)
    says.

    Returns
    -------
    fx, fy : float
        F_x = Σ Q_j cos φ_j and F_y = Σ Q_j sin φ_j (N).
    """
    kn, nexp, gap, d_on, a_on, s_on, onset, hertz_ball = law
    z = q.shape[0]
    rx = yt[0] - yt[2]
    ry = yt[1] - yt[3]
    fx = 0.0
    fy = 0.0
    if hertz_ball:  # branch-free, so that the loop vectorises
        for j in range(z):
            dj = max(rx * cph[row, j] + ry * sph[row, j] - gap - dlt[row, j], 0.0)
            qj = kn * dj * math.sqrt(dj)
            fx += qj * cph[row, j]
            fy += qj * sph[row, j]
            q[j] = qj
    elif onset:
        for j in range(z):
            dj = rx * cph[row, j] + ry * sph[row, j] - gap - dlt[row, j]
            qj = _onset_q(dj, kn, nexp, d_on, a_on, s_on)
            fx += qj * cph[row, j]
            fy += qj * sph[row, j]
            q[j] = qj
    else:
        for j in range(z):
            dj = rx * cph[row, j] + ry * sph[row, j] - gap - dlt[row, j]
            qj = kn * dj**nexp if dj > 0.0 else 0.0
            fx += qj * cph[row, j]
            fy += qj * sph[row, j]
            q[j] = qj
    return fx, fy


@_piece
def _equations_of_motion(
    yt: np.ndarray, fx: float, fy: float, fuc: float, fus: float, body: tuple,
    kk: np.ndarray, st: int,
) -> None:  # fmt: skip
    """Equations of motion: dy/dt of the five masses into row ``st`` of ``kk`` (physics.md
    §3.1; Sawalhi & Randall 2008, Part I).

    Parameters
    ----------
    yt : ndarray, shape (10,)
        State x_s, y_s, x_h, y_h, y_b and their velocities.
    fx, fy, fuc, fus : float
        Contact resultants on the housing (:func:`_contact_forces`); the unbalance F_u cos θ_s
        and F_u sin θ_s (N).
    body : tuple
        Masses, dampings, stiffnesses, g and F_r of :func:`_kernel_constants`.
    kk, st : ndarray, int
        The derivatives (stages × 10) and the row to fill.
    """
    ms, cs, ks, mh, chd, kh, mr, crd, kr, g, f_r = body
    kk[st, 0] = yt[5]
    kk[st, 1] = yt[6]
    kk[st, 2] = yt[7]
    kk[st, 3] = yt[8]
    kk[st, 4] = yt[9]
    kk[st, 5] = (fuc - cs * yt[5] - ks * yt[0] - fx) / ms
    kk[st, 6] = (fus - ms * g - f_r - cs * yt[6] - ks * yt[1] - fy) / ms
    kk[st, 7] = (fx - chd * yt[7] - kh * yt[2]) / mh
    fres = crd * (yt[8] - yt[9]) + kr * (yt[3] - yt[4])
    kk[st, 8] = (fy - mh * g - chd * yt[8] - kh * yt[3] - fres) / mh
    kk[st, 9] = (fres - mr * g) / mr


@_piece
def _stage_state(st: int, y: np.ndarray, kk: np.ndarray, dt: float, yt: np.ndarray) -> None:
    """RK4 stage: the state at which classical RK4 evaluates stage ``st`` into ``yt``: y,
    y + dt/2·k₁, y + dt/2·k₂, y + dt·k₃ (physics.md §3.6), with k = ``kk``'s rows."""
    if st == 0:
        for i in range(N_STATE):
            yt[i] = y[i]
    else:
        a = dt if st == 3 else 0.5 * dt
        for i in range(N_STATE):
            yt[i] = y[i] + a * kk[st - 1, i]


@_piece
def _store_outputs(
    n: int, y: np.ndarray, kk: np.ndarray, q: np.ndarray,
    out: np.ndarray, out_q: np.ndarray, store_q: bool,
) -> None:  # fmt: skip
    """Outputs: row ``n`` of ``out`` at a step's start, ÿ_b, ÿ_h and ẍ_h from the first stage's
    derivative ``kk[0]``, y_s − y_h and x_s − x_h from ``y``, and the loads ``q`` into
    ``out_q`` when ``store_q`` (physics.md §3.6 "Output", §3.7)."""
    out[n, 0] = kk[0, 9]
    out[n, 1] = kk[0, 8]
    out[n, 2] = kk[0, 7]
    out[n, 3] = y[1] - y[3]
    out[n, 4] = y[0] - y[2]
    if store_q:
        for j in range(q.shape[0]):
            out_q[n, j] = q[j]


@njit(
    cache=True, error_model="numpy", fastmath=KERNEL_FASTMATH, nogil=True,
    **KERNEL_PIPELINE,
)  # fmt: skip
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
    """Fixed-step classical RK4 of the 5-DOF model from t = n0·dt; returns the final state
    (physics.md §3.1–§3.3, §3.6; Sawalhi & Randall, *MSSP* 22 (2008) 1924).

    ``out[n]`` holds, at t = (n0 + n)·dt (n = 0 … n_steps−1), the resonator acceleration ÿ_b, the
    housing accelerations ÿ_h and ẍ_h, and the relative displacements y_s−y_h and x_s−x_h;
    ``out_q[n]`` the ball loads when ``store_q``. ``spd`` is the speed table of
    :func:`shaft_angle` (used when ``par[VAR_ON]`` is set).

    The loop runs over half-steps: the kinematics once per half-step
    (:func:`_half_step_kinematics`; RK4's two midpoint stages share their time), then at each
    RK4 stage's state (:func:`_stage_state`) the contact forces (:func:`_contact_forces`) and
    the equations of motion (:func:`_equations_of_motion`); the outputs at a step's first stage
    (:func:`_store_outputs`). The pieces are inlined: numba reference-counts every array
    argument of a call, with atomic instructions, which were half the run time. At constant
    speed φ_j(t) and θ_s(t) are linear in t between two knots of the slip schedule, so their
    cosines and sines advance by one complex multiplication per half-step instead of two libm
    calls (:func:`_segment_rotation`). A segment of :data:`SEG` half-steps starts from a direct
    evaluation on a grid fixed in absolute time, so restarts and chunked runs give the same bits
    and the recurrence drifts by at most ~SEG·2⁻⁵² rad.
    """
    law, body, kin = _kernel_constants(par)
    dp = _defect_tuple(par)
    z = int(par[N_BALLS])
    y = y0.copy()
    kk = np.empty((4, N_STATE))
    yt = np.empty(N_STATE)
    q = np.empty(z)
    off = np.empty(z)
    for j in range(z):
        off[j] = TWO_PI * j / z
    # rows 0 and 1: the two latest half-steps; column z: the shaft angle (unbalance direction)
    cph = np.empty((2, z + 1))
    sph = np.empty((2, z + 1))
    dlt = np.zeros((2, z))
    fu = np.empty(2)
    rc = np.empty(z + 1)  # cos, sin of the half-step rotation of the current segment
    rs = np.empty(z + 1)
    shaft = np.empty(2)
    seg_ok = False
    m_first = 2 * n0
    m_seg = m_first - m_first % SEG
    for m in range(m_seg, 2 * (n0 + n_steps) + 1):
        seg_ok = _half_step_kinematics(
            m, dt, seg_ok, kin, dp, par, zeta, spd, off, cph, sph, dlt, fu, rc, rs, shaft
        )
        if m <= m_first:
            continue  # catching up from the segment's start to t = n0·dt
        # RK4 stages 0, 1, 2 once the midpoint is known (m odd), 3 at t_n+1 (m even)
        n = (m - 1) // 2 - n0
        s_lo, s_hi = (0, 3) if m % 2 == 1 else (3, 4)
        for st in range(s_lo, s_hi):
            row = _STAGE_ROW[st]
            _stage_state(st, y, kk, dt, yt)
            fx, fy = _contact_forces(yt, cph, sph, dlt, row, law, q)
            fuc = fu[row] * cph[row, z]
            fus = fu[row] * sph[row, z]
            _equations_of_motion(yt, fx, fy, fuc, fus, body, kk, st)
            if st == 0:
                _store_outputs(n, y, kk, q, out, out_q, store_q)
        if m % 2 == 0:  # the step's end: y_n+1 = y_n + dt/6 (k₁ + 2k₂ + 2k₃ + k₄)
            for i in range(N_STATE):
                y[i] += dt / 6.0 * (kk[0, i] + 2.0 * kk[1, i] + 2.0 * kk[2, i] + kk[3, i])
    return y


@njit(cache=True, error_model="numpy")
def rhs_full(t: float, y: np.ndarray, par: np.ndarray, zeta: np.ndarray) -> np.ndarray:
    """dy/dt of the 5-DOF model at constant speed as a function of (t, y) alone, for adaptive
    solvers (the benchmark baseline): the kernel's :func:`_contact_forces` and
    :func:`_equations_of_motion` at the angles and depths of :func:`ball_kinematics`
    (physics.md §3.1, §3.2; the unbalance turns with the shaft angle ω_s t).
    """
    z = int(par[N_BALLS])
    c = np.empty((1, z))
    s = np.empty((1, z))
    d = np.empty((1, z))
    q = np.empty(z)
    dy = np.empty((1, N_STATE))
    ball_kinematics(t, par, zeta, c[0], s[0], d[0])
    law, body, _ = _kernel_constants(par)
    fx, fy = _contact_forces(y, c, s, d, 0, law, q)
    th = par[OMEGA_S] * t
    fu = par[F_U]
    _equations_of_motion(y, fx, fy, fu * math.cos(th), fu * math.sin(th), body, dy, 0)
    return dy[0]
