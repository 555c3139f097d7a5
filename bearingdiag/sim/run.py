"""Public entry point of the simulator: :func:`simulate` and its :class:`SimulationResult`.

Validates the inputs, solves the static equilibrium, checks the RK4 step against the linearised
system, integrates the 5-DOF model (numba), decimates with a flat zero-phase FIR and adds noise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from bearingdiag.bearing.geometry import Bearing, load_bearing
from bearingdiag.errors import ParameterError
from bearingdiag.sim import model as _m
from bearingdiag.sim.defects import FAULT_CODE, PROFILE_CODE, DefectSpec, make_defect
from bearingdiag.sim.equilibrium import (
    ContactModel,
    Linearisation,
    StaticState,
    linearise,
    solve_static,
)
from bearingdiag.sim.params import DEFAULT_NOISE_RMS_M_S2, GRAVITY_M_S2, SimParams, get_preset

LOAD_LINE_RAD = -math.pi / 2
DEFAULT_STEP_S = 5e-6
REFERENCE_STEP_S = 1e-6
UNITS = {"m/s^2": 1.0, "g": GRAVITY_M_S2}
SIGNALS = (
    "acc_resonator",
    "acc_housing_y",
    "acc_housing_x",
    "rel_disp_y",
    "rel_disp_x",
    "ball_loads",
)
_COLUMN = {
    "acc_resonator": 0,
    "acc_housing_y": 1,
    "acc_housing_x": 2,
    "rel_disp_y": 3,
    "rel_disp_x": 4,
}
_CHUNK_STEPS = 1 << 18
#: Anti-alias FIR: passband to 0.40·fs, stopband from 0.50·fs, Kaiser window, 100 dB (ripple
#: ≈ 1e-5, i.e. ≪ 0.1 %; physics.md §3.6).
_FIR_PASS, _FIR_STOP, _FIR_ATTEN_DB = 0.40, 0.50, 100.0


@dataclass(frozen=True)
class SimulationResult:
    """Output of :func:`simulate`.

    Attributes
    ----------
    x : ndarray
        The sensor signal: resonator acceleration ÿ_b in ``unit``, with measurement noise.
    fs : float
        Output sampling rate (Hz).
    unit : str
        ``"m/s^2"`` or ``"g"``.
    signals : dict of str to ndarray
        Noise-free decimated signals in SI (m/s², m, N for ``ball_loads`` of shape (n, Z)).
    truth : dict
        Every parameter and derived value (plain Python types, YAML-safe).
    static : tuple of StaticState
        Static equilibria with a ball on the load line and with balls straddling it.
    warnings : list of str
        Conditions worth knowing (e.g. the shaft spring carries most of the load).
    """

    x: np.ndarray
    fs: float
    unit: str
    signals: dict[str, np.ndarray]
    truth: dict[str, Any]
    static: tuple[StaticState, StaticState]
    warnings: list[str] = field(default_factory=list)

    @property
    def duration_s(self) -> float:
        """Length of the record (s)."""
        return self.x.size / self.fs

    @property
    def t(self) -> np.ndarray:
        """Sample times (s) from the start of the record (after the discarded transient)."""
        return np.arange(self.x.size) / self.fs


@dataclass(frozen=True)
class _Setup:
    bearing: Bearing
    params: SimParams
    defect: DefectSpec
    cm: ContactModel
    rpm: float
    omega_s: float
    omega_c: float
    omega_b: float
    static: tuple[StaticState, StaticState]
    initial: StaticState
    lin: Linearisation


def _prepare(
    bearing: str | Path | Bearing,
    rpm: float,
    fault: str,
    *,
    params: SimParams,
    defect_width_mm: float | None,
    defect_depth_mm: float | None,
    defect_angle_deg: float,
    profile: str,
    cage_phase_deg: float,
) -> _Setup:
    from bearingdiag.bearing.contact import hertz_constants

    b = load_bearing(bearing)
    if not (isinstance(rpm, int | float) and math.isfinite(rpm) and rpm > 0):
        raise ParameterError(f"rpm must be a positive number, got {rpm}")
    params.validate()
    defect = make_defect(
        b,
        fault,
        width_mm=defect_width_mm,
        depth_mm=defect_depth_mm,
        angle_deg=defect_angle_deg,
        profile=profile,
    )
    k_n = params.contact_constant_n_m15 or hertz_constants(b).k_total
    cm = ContactModel(b.n_elements, float(k_n), b.load_exponent, params.clearance_um * 0.5e-6)
    gamma = b.element_diameter_m / b.pitch_diameter_m * math.cos(b.contact_angle_rad)
    omega_s = 2 * math.pi * rpm / 60.0
    omega_c = 0.5 * omega_s * (1 - gamma) * (1 - params.mean_slip)
    omega_b = omega_s * b.pitch_diameter_m / (2 * b.element_diameter_m) * (1 - gamma**2)
    phase = math.radians(cage_phase_deg)
    s_on = solve_static(params, cm, 0.0, LOAD_LINE_RAD)
    s_off = solve_static(params, cm, math.pi / b.n_elements, LOAD_LINE_RAD)
    initial = solve_static(params, cm, phase, LOAD_LINE_RAD)
    lin = linearise(params, initial)
    return _Setup(
        b, params, defect, cm, float(rpm), omega_s, omega_c, omega_b, (s_on, s_off), initial, lin
    )


def step_limit_s(
    bearing: str | Path | Bearing = "skf-6205",
    preset: str | SimParams = "cwru6205",
    **overrides: Any,
) -> float:
    """RK4 stability limit 2.78/ω_max of the linearised system (s), physics.md §3.6.

    Examples
    --------
    >>> round(step_limit_s() * 1e6, 1)
    27.5
    """
    p = get_preset(preset).with_(**overrides) if overrides else get_preset(preset)
    s = _prepare(
        bearing,
        1797.0,
        "none",
        params=p,
        defect_width_mm=None,
        defect_depth_mm=None,
        defect_angle_deg=0.0,
        profile="ballpath",
        cage_phase_deg=0.0,
    )
    return s.lin.rk4_step_limit_s()


def _slip_schedule(
    p: SimParams, z: int, omega_c: float, t_end: float, rng: np.random.Generator
) -> tuple[np.ndarray, float, bool]:
    """Knots of ζ_j(t): per-ball uniform jitter per cage revolution, or a common cage walk."""
    if (
        p.slip_model == "none"
        or (p.slip_model == "jitter" and p.slip_jitter_rad == 0)
        or (p.slip_model == "walk" and p.slip_walk_std == 0)
    ):
        return np.zeros((2, z)), 1.0, False
    if p.slip_model == "jitter":
        if p.slip_jitter_rad >= math.pi / z:
            raise ParameterError(
                f"slip jitter {p.slip_jitter_rad} rad would let balls reorder (must be < π/Z = "
                f"{math.pi / z:.4f} rad)"
            )
        dt_k = 2 * math.pi / omega_c
        n = math.ceil(t_end / dt_k) + 3
        return rng.uniform(-p.slip_jitter_rad, p.slip_jitter_rad, size=(n, z)), dt_k, True
    dt_k = 2 * math.pi / (z * omega_c)  # one ball passage
    n = math.ceil(t_end / dt_k) + 3
    steps = rng.normal(0.0, p.slip_walk_std * 2 * math.pi / z, size=n)
    steps[0] = 0.0
    walk = np.cumsum(steps)
    return np.repeat(walk[:, None], z, axis=1), dt_k, True


def _par_vector(s: _Setup, slip_dt: float, slip_on: bool, cage_phase_deg: float) -> np.ndarray:
    p, d, b = s.params, s.defect, s.bearing
    par = np.zeros(_m.N_PAR)
    par[_m.M_S], par[_m.C_S], par[_m.K_S] = (
        p.shaft_mass_kg,
        p.shaft_damping_ns_m,
        p.shaft_stiffness_n_m,
    )
    par[_m.M_H], par[_m.C_H], par[_m.K_H] = (
        p.housing_mass_kg,
        p.housing_damping_ns_m,
        p.housing_stiffness_n_m,
    )
    par[_m.M_R], par[_m.C_R], par[_m.K_R] = (
        p.resonator_mass_kg,
        p.resonator_damping_ns_m,
        p.resonator_stiffness_n_m,
    )
    par[_m.K_N], par[_m.N_EXP], par[_m.GAP] = s.cm.k_n, s.cm.exponent, s.cm.gap_m
    par[_m.F_R], par[_m.GRAV] = p.radial_load_n, p.gravity_m_s2
    par[_m.F_U] = p.unbalance_kg_m * s.omega_s**2
    par[_m.OMEGA_S], par[_m.OMEGA_C] = s.omega_s, s.omega_c
    par[_m.PHI0] = LOAD_LINE_RAD + math.radians(cage_phase_deg)
    par[_m.FAULT] = FAULT_CODE[d.fault]
    par[_m.PROFILE] = PROFILE_CODE[d.profile]
    r = b.element_diameter_m / 2
    par[_m.R_BALL], par[_m.WIDTH], par[_m.DEPTH] = r, d.width_m, d.depth_m
    par[_m.R_RACE], par[_m.DPHI_D] = d.race_radius_m, d.angular_extent_rad
    par[_m.PHI_D0] = LOAD_LINE_RAD + math.radians(d.angle_from_load_line_deg)
    if d.fault != "none":
        f_half = r - math.sqrt(r * r - (d.width_m / 2) ** 2)
        par[_m.DMAX], par[_m.KAPPA] = d.delta_max_m, d.delta_max_geom_m / f_half
        par[_m.DMAX_I], par[_m.KAPPA_I] = d.delta_max_inner_m, d.delta_max_geom_inner_m / f_half
    par[_m.OMEGA_B] = s.omega_b
    par[_m.THETA_B0] = math.radians(d.angle_from_load_line_deg) if d.fault == "ball" else 0.0
    par[_m.BALL_J] = 0
    par[_m.N_BALLS] = b.n_elements
    par[_m.SLIP_DT], par[_m.SLIP_ON] = slip_dt, 1.0 if slip_on else 0.0
    return par


def _kaiser_fir(q: int) -> np.ndarray:
    """Odd-length, unit-DC-gain Kaiser low-pass for decimation by q (flat to 0.4·fs_out)."""
    from scipy.signal import firwin, kaiserord

    nyq_in = 0.5 * q  # in units of the output rate
    numtaps, beta = kaiserord(_FIR_ATTEN_DB, (_FIR_STOP - _FIR_PASS) / nyq_in)
    numtaps |= 1
    h = firwin(numtaps, 0.5 * (_FIR_PASS + _FIR_STOP), window=("kaiser", beta), fs=float(q))
    return h / h.sum()


def decimate_flat(x: np.ndarray, q: int) -> np.ndarray:
    """Zero-phase decimation by an integer q with a flat-passband Kaiser FIR (physics.md §3.6).

    Output sample k is the filtered input at index k·q; passband ripple ≈ 1e-5 up to 0.4 of the
    output rate, ≥ 100 dB rejection above 0.5 of it.
    """
    if q == 1:
        return np.array(x, dtype=float, copy=True)
    from scipy.signal import resample_poly

    return resample_poly(x, 1, q, axis=0, window=_kaiser_fir(q))


class _StreamDecimator:
    """Chunk-wise :func:`decimate_flat` that keeps only the output samples [k_first, k_stop).

    Output k is Σ_i h[i]·x[k·q + c − i] (zero-phase, c = (len(h) − 1)/2, zeros before x[0]),
    the same sums as :func:`scipy.signal.resample_poly`, computed by ``upfirdn`` on each new
    stretch of raw samples, so memory stays bounded by one chunk plus the record.
    """

    def __init__(self, q: int, n_cols: int, k_first: int, k_stop: int) -> None:
        self.q = q
        self.h = _kaiser_fir(q) if q > 1 else np.ones(1)
        self.c = (self.h.size - 1) // 2
        self.lag = -(-2 * self.c // q)  # L = ceil(2c/q)
        self.k_first, self.k_stop = k_first, k_stop
        self.next_k = k_first
        self.g0 = -self.c - self.lag * q  # global raw index of pending[0] (zeros before 0)
        self.pending = np.zeros((-self.g0, n_cols))
        self.out = np.empty((k_stop - k_first, n_cols))

    def push(self, x: np.ndarray) -> None:
        from scipy.signal import upfirdn

        self.pending = np.concatenate([self.pending, x])
        g_end = self.g0 + self.pending.shape[0]
        q, c, lag = self.q, self.c, self.lag
        k_max = min((g_end - 1 - c) // q, self.k_stop - 1)
        k_lo = self.next_k
        if k_max >= k_lo:
            a = k_lo * q + c - lag * q  # start of the stretch, aligned so output k_lo is at lag
            seg = self.pending[a - self.g0 : k_max * q + c + 1 - self.g0]
            y = upfirdn(self.h, seg, 1, q, axis=0)
            n = k_max - k_lo + 1
            self.out[k_lo - self.k_first : k_max - self.k_first + 1] = y[lag : lag + n]
            self.next_k = k_max + 1
        keep_from = self.next_k * q + c - lag * q
        if keep_from > self.g0:
            drop = min(keep_from - self.g0, self.pending.shape[0])
            self.pending = self.pending[drop:]
            self.g0 += drop

    def finish(self) -> np.ndarray:
        """Flush with trailing zeros (as resample_poly pads) and return the kept outputs."""
        if self.next_k < self.k_stop:
            need = (self.k_stop - 1) * self.q + self.c + 1 - (self.g0 + self.pending.shape[0])
            self.push(np.zeros((max(need, 0), self.pending.shape[1])))
        return self.out


def _resolve_step(
    step_us: float | None, reference: bool, fs: float, limit_s: float
) -> tuple[float, int, list[str]]:
    warn: list[str] = []
    if reference and step_us is not None:
        raise ParameterError("give either --step-us or --reference, not both")
    want = REFERENCE_STEP_S if reference else DEFAULT_STEP_S if step_us is None else step_us * 1e-6
    if not (math.isfinite(want) and want > 0):
        raise ParameterError(f"integration step must be > 0 µs, got {step_us}")
    if want > limit_s:
        raise ParameterError(
            f"RK4 step {want * 1e6:.3g} µs exceeds the stability limit {limit_s * 1e6:.1f} µs "
            "(2.78/ω_max of the linearised model)"
        )
    if want > 1.0 / fs * (1 + 1e-9):
        raise ParameterError(
            f"integration step {want * 1e6:.3g} µs exceeds the output sample period "
            f"{1e6 / fs:.3g} µs; lower the step or the sampling rate"
        )
    q = max(1, math.ceil(1.0 / (fs * want) - 1e-9))
    dt = 1.0 / (q * fs)
    if step_us is not None and abs(dt - want) > 1e-9 * want:
        warn.append(
            f"step {want * 1e6:.4g} µs changed to {dt * 1e6:.4g} µs, a whole fraction "
            f"(1/{q}) of the output sample period"
        )
    return dt, q, warn


@dataclass(frozen=True)
class Problem:
    """A validated simulation set-up: initial state, parameter vector, slip schedule, step.

    ``integrate_rk4(y0, par, zeta, dt, n_steps, ...)`` of :mod:`bearingdiag.sim.model` runs it;
    the output samples ``n_tr … n_tr + n_rec`` (at ``fs``) form the record.
    """

    setup: _Setup
    params: SimParams
    y0: np.ndarray
    par: np.ndarray
    zeta: np.ndarray
    dt: float
    q: int
    fs: float
    n_tr: int
    n_rec: int
    n_steps: int
    transient_s: float
    step_limit_s: float
    decay_rate: float
    traversal_s: float
    slip_on: bool
    warnings: list[str]
    spd: np.ndarray | None = None  # speed table of model.shaft_angle (varying speed only)
    speed_curve: Any = None  # the record's SpeedCurve (record time), varying speed only


#: knot spacing of the varying-speed table (s): ω piecewise linear, θ its exact integral
SPEED_KNOT_S = 1e-3


def _speed_table(curve: Any, t_record0_s: float, t_end_s: float) -> tuple[np.ndarray, float]:
    """Knots (ω rad/s, θ rad) every SPEED_KNOT_S from kernel time 0 to ``t_end_s``; the record
    starts at kernel time ``t_record0_s`` (before it the speed holds the curve's first value)."""
    h = SPEED_KNOT_S
    k = np.arange(math.ceil(t_end_s / h) + 3)
    w = 2 * math.pi / 60.0 * curve.rpm_at(k * h - t_record0_s)
    theta = np.concatenate([[0.0], np.cumsum(0.5 * h * (w[1:] + w[:-1]))])
    return np.column_stack([w, theta]), h


def build_problem(
    bearing: str | Path | Bearing = "skf-6205",
    rpm: float = 1797.0,
    fault: str = "none",
    *,
    defect_width_mm: float | None = None,
    defect_depth_mm: float | None = None,
    defect_angle_deg: float = 0.0,
    profile: str = "ballpath",
    clearance_um: float | None = None,
    radial_load_n: float | None = None,
    duration_s: float = 1.0,
    fs: float = 50_000.0,
    seed: int = 0,
    preset: str | SimParams = "cwru6205",
    step_us: float | None = None,
    reference: bool = False,
    slip: str | None = None,
    transient_s: float | None = None,
    cage_phase_deg: float = 0.0,
    rpm_profile: Any = None,
    **param_overrides: Any,
) -> Problem:
    """Validate the inputs of :func:`simulate` and set up the integration (no integration).

    Same parameters as :func:`simulate`; raises :class:`ParameterError` on bad values.
    """
    warns: list[str] = []
    p = get_preset(preset)
    changes: dict[str, Any] = dict(param_overrides)
    if clearance_um is not None:
        changes["clearance_um"] = float(clearance_um)
    if radial_load_n is not None:
        changes["radial_load_n"] = float(radial_load_n)
    if slip is not None:
        changes["slip_model"] = str(slip).strip().lower()
    bad = set(changes) - set(SimParams.__dataclass_fields__)
    if bad:
        raise ParameterError(f"unknown simulator parameter(s): {', '.join(sorted(bad))}")
    if changes:
        p = p.with_(**changes)
    p.validate()
    if not (isinstance(fs, int | float) and math.isfinite(fs) and fs > 0):
        raise ParameterError(f"fs must be > 0 Hz, got {fs}")
    fs = float(fs)
    if not (isinstance(duration_s, int | float) and math.isfinite(duration_s) and duration_s > 0):
        raise ParameterError(f"duration must be > 0 s, got {duration_s}")
    if duration_s * fs < 16:
        raise ParameterError(f"duration {duration_s} s gives fewer than 16 samples at {fs:g} Hz")
    if duration_s > 600:
        raise ParameterError(f"duration must be <= 600 s, got {duration_s}")
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ParameterError(f"seed must be a non-negative integer, got {seed!r}")
    f_r = p.resonator_frequency_hz
    if f_r > 0.45 * fs:
        raise ParameterError(
            f"fs {fs:g} Hz is too low for the {f_r:.0f} Hz resonator (need fs > "
            f"{f_r / 0.45:.0f} Hz so the resonance lies in the anti-alias passband)"
        )
    if f_r > _FIR_PASS * fs:
        warns.append(
            f"resonator {f_r:.0f} Hz lies above 0.4·fs = {_FIR_PASS * fs:.0f} Hz, in the "
            "anti-alias transition band; its amplitude is attenuated"
        )

    curve = None
    if rpm_profile is not None:
        from bearingdiag.dsp.speed import SpeedCurve, parse_rpm_spec

        curve = rpm_profile
        if isinstance(curve, str):
            curve = parse_rpm_spec(curve, duration_s)
        if not isinstance(curve, SpeedCurve):
            raise ParameterError("rpm_profile must be a SpeedCurve or a START:END / sine: text")
        st = curve.stats(duration_s)
        rpm = st["mean_rpm"]  # the kinematic ratios do not depend on it; slip knots do
        if curve.time_s[-1] < duration_s * (1 - 1e-9) or curve.time_s[0] > 0:
            warns.append(
                f"the speed profile covers {curve.time_s[0]:g}–{curve.time_s[-1]:g} s of the "
                f"{duration_s:g} s record; its end values are held outside"
            )
    s = _prepare(
        bearing,
        rpm,
        fault,
        params=p,
        defect_width_mm=defect_width_mm,
        defect_depth_mm=defect_depth_mm,
        defect_angle_deg=defect_angle_deg,
        profile=profile,
        cage_phase_deg=cage_phase_deg,
    )
    limit = s.lin.rk4_step_limit_s()
    if s.bearing.contact_angle_deg > 0 or s.bearing.n_rows > 1:
        warns.append(
            f"the 5-DOF model is planar and single-row: {s.bearing.name} has "
            f"{s.bearing.n_rows} row(s) and α = {s.bearing.contact_angle_deg:g}°; α enters only "
            "the cage speed and one row of elements is modelled"
        )
    dt, q, w_step = _resolve_step(step_us, reference, fs, limit)
    warns += w_step

    applied = p.radial_load_n + p.shaft_mass_kg * p.gravity_m_s2
    f_b = 0.5 * (s.static[0].bearing_load_n + s.static[1].bearing_load_n)
    if f_b < 0.5 * applied:
        warns.append(
            f"the bearing carries only {f_b:.0f} N of the {applied:.0f} N applied (F_r + m_s g): "
            "the shaft spring k_s takes the rest (a load-path pitfall of the 5-DOF model)"
        )
    traversal_s = float("nan")
    if s.defect.fault in ("outer", "inner"):
        traversal_s = s.defect.width_m / (
            (s.bearing.pitch_diameter_m + s.bearing.element_diameter_m) / 2 * s.omega_c
        )
    elif s.defect.fault == "ball":
        traversal_s = s.defect.angular_extent_rad / s.omega_b
    if s.defect.profile == "rect" and s.defect.fault != "none" and traversal_s / dt < 20:
        warns.append(
            f"rect profile: the defect traversal ({traversal_s * 1e6:.0f} µs) spans only "
            f"{traversal_s / dt:.1f} steps (< 20); reduce the step"
        )
    decay = s.lin.slowest_decay_rate()
    if transient_s is None:
        t_tr = max(0.1, 5.0 / decay) if decay > 0 else 1.0
        if t_tr > 1.0:
            warns.append(f"slowest mode decays in {t_tr:.2f} s; transient capped at 1 s")
            t_tr = 1.0
    else:
        if not (math.isfinite(transient_s) and transient_s >= 0):
            raise ParameterError(f"transient must be >= 0 s, got {transient_s}")
        t_tr = float(transient_s)

    n_tr = math.ceil(t_tr * fs)
    n_rec = round(duration_s * fs)
    n_tail = max(32, math.ceil(0.002 * fs))
    n_out_total = n_tr + n_rec + n_tail
    n_steps = n_out_total * q
    ss = np.random.SeedSequence(int(seed))
    rng_slip = np.random.default_rng(ss.spawn(2)[0])
    zeta, slip_dt, slip_on = _slip_schedule(
        p, s.bearing.n_elements, s.omega_c, n_steps * dt, rng_slip
    )
    par = _par_vector(s, slip_dt, slip_on, cage_phase_deg)
    y0 = np.concatenate([s.initial.x_m, np.zeros(5)])
    spd = None
    if curve is not None:
        spd, h = _speed_table(curve, n_tr / fs, n_steps * dt)
        par[_m.VAR_ON], par[_m.SPD_DT] = 1.0, h

    return Problem(
        s,
        p,
        y0,
        par,
        zeta,
        dt,
        q,
        fs,
        n_tr,
        n_rec,
        n_steps,
        t_tr,
        limit,
        decay,
        traversal_s,
        slip_on,
        warns,
        spd,
        curve,
    )


def simulate(
    bearing: str | Path | Bearing = "skf-6205",
    rpm: float = 1797.0,
    fault: str = "none",
    *,
    defect_width_mm: float | None = None,
    defect_depth_mm: float | None = None,
    defect_angle_deg: float = 0.0,
    profile: str = "ballpath",
    clearance_um: float | None = None,
    radial_load_n: float | None = None,
    duration_s: float = 1.0,
    fs: float = 50_000.0,
    snr_db: float | None = None,
    noise_rms: float | None = None,
    seed: int = 0,
    preset: str | SimParams = "cwru6205",
    unit: str = "m/s^2",
    step_us: float | None = None,
    reference: bool = False,
    slip: str | None = None,
    outputs: tuple[str, ...] = ("acc_resonator",),
    transient_s: float | None = None,
    cage_phase_deg: float = 0.0,
    rpm_profile: Any = None,
    **param_overrides: Any,
) -> SimulationResult:
    """Simulate a rolling-element bearing with the 5-DOF nonlinear model.

    Shaft (x_s, y_s), housing (x_h, y_h) and a resonator (y_b) coupled by Hertz contacts with
    clearance (Sawalhi & Randall, *MSSP* 22 (2008) 1924–1951; physics.md §3), integrated by
    fixed-step RK4 from the static equilibrium; the output is the resonator acceleration,
    decimated with a zero-phase flat FIR, plus measurement noise.

    Parameters
    ----------
    bearing : str, Path or Bearing
        Catalog name (``"skf-6205"``) or YAML path; geometry (Z, D, d_m, α, conformities).
    rpm : float
        Shaft (inner-ring) speed; the outer ring is stationary.
    fault : {"none", "outer", "inner", "ball"}
        Localized defect.
    defect_width_mm, defect_depth_mm : float, optional
        Width W along the rolling direction (default 0.1778 mm) and depth H (default 0.2794 mm);
        the drop Δ is curvature-corrected and capped at H (physics.md §3.3).
    defect_angle_deg : float
        ψ_d, the defect's entry edge in degrees from the load line (inner race: at t = 0; ball:
        the defect's initial spin angle from the outer-race contact).
    profile : {"ballpath", "halfsine", "rect"}
        Entry/exit profile (Moazen-Ahmadi et al. 2015; Patil et al. 2010; Sawalhi & Randall 2008).
    clearance_um, radial_load_n : float, optional
        Diametral clearance P_d (µm) and external radial load F_r (N); default from the preset.
    duration_s : float
        Length of the returned record (s, at most 600), after the discarded transient.
    fs : float
        Output sampling rate (Hz); must place the resonance below 0.45·fs.
    snr_db, noise_rms : float, optional
        Measurement noise as a target SNR (dB, against the RMS of the clean record) or as an
        absolute RMS in ``unit``. Default: 0.01 m/s² (≈1 mg) RMS white, a realistic
        industrial-accelerometer-plus-DAQ floor; ``noise_rms=0`` gives a clean signal.
    seed : int
        Seeds the slip schedule and the noise (same seed, same samples).
    preset : {"cwru6205", "sawalhi", "paper"} or SimParams
        Lumped parameters (:mod:`bearingdiag.sim.params`).
    unit : {"m/s^2", "g"}
        Unit of ``x``.
    step_us : float, optional
        RK4 step (µs); default 5 µs (adjusted to a whole fraction of 1/fs); refused above the
        stability limit 2.78/ω_max.
    reference : bool
        Use the 1 µs reference step.
    slip : {"jitter", "walk", "none"}, optional
        Slip model (default from the preset: per-ball jitter of ±0.01 rad).
    outputs : tuple of str
        Extra noise-free signals to return in ``signals`` (see ``SIGNALS``).
    transient_s : float, optional
        Discarded start-up time; default max(0.1 s, 5/σ_min) with σ_min the slowest modal decay.
    cage_phase_deg : float
        Cage position at t = 0 (ball 0 from the load line).
    rpm_profile : SpeedCurve or str, optional
        Varying shaft speed over the record (t = 0 at the record's first sample): a
        :class:`~bearingdiag.dsp.speed.SpeedCurve`, ``"600:2400"`` (linear ramp over the
        record) or ``"sine:MEAN:AMPLITUDE:PERIOD_S"``; ``rpm`` is then ignored. The shaft,
        cage and ball-spin angles integrate the instantaneous speed (tabulated every 1 ms,
        exact integral of the piecewise-linear speed), so defect impacts follow it; the
        unbalance force scales with ω²; slip stays random. The speed is held at its first
        value during the discarded transient. The truth stores the curve (``rpm_profile``).
    **param_overrides
        Any :class:`~bearingdiag.sim.params.SimParams` field (e.g. ``shaft_stiffness_n_m``).

    Returns
    -------
    SimulationResult

    Raises
    ------
    ParameterError
        Bad values: unknown fault/profile/preset/unit, negative clearance, non-positive duration,
        a step above the stability limit, fs too low for the resonator, a defect wider than the
        ball spacing.

    Examples
    --------
    >>> r = simulate("skf-6205", 1797, "outer", duration_s=0.1, seed=1)
    >>> r.fs, r.x.size
    (50000.0, 5000)
    """
    if unit not in UNITS:
        raise ParameterError(f"unit must be one of {', '.join(UNITS)}, got {unit!r}")
    if snr_db is not None and noise_rms is not None:
        raise ParameterError("give either an SNR or a noise RMS, not both")
    if snr_db is not None and not math.isfinite(snr_db):
        raise ParameterError(f"SNR must be a finite number of dB, got {snr_db}")
    if noise_rms is not None and not (math.isfinite(noise_rms) and noise_rms >= 0):
        raise ParameterError(f"noise RMS must be >= 0, got {noise_rms}")
    for o in outputs:
        if o not in SIGNALS:
            raise ParameterError(f"unknown output {o!r}; choose from {', '.join(SIGNALS)}")
    pb = build_problem(
        bearing,
        rpm,
        fault,
        defect_width_mm=defect_width_mm,
        defect_depth_mm=defect_depth_mm,
        defect_angle_deg=defect_angle_deg,
        profile=profile,
        clearance_um=clearance_um,
        radial_load_n=radial_load_n,
        duration_s=duration_s,
        fs=fs,
        seed=seed,
        preset=preset,
        step_us=step_us,
        reference=reference,
        slip=slip,
        transient_s=transient_s,
        cage_phase_deg=cage_phase_deg,
        rpm_profile=rpm_profile,
        **param_overrides,
    )
    s, p, par, zeta, dt, q = pb.setup, pb.params, pb.par, pb.zeta, pb.dt, pb.q
    n_steps, n_tr, n_rec, fs = pb.n_steps, pb.n_tr, pb.n_rec, pb.fs
    warns = list(pb.warnings)
    rng_noise = np.random.default_rng(np.random.SeedSequence(int(seed)).spawn(2)[1])
    y0 = pb.y0
    wanted = ["acc_resonator", *[o for o in outputs if o != "acc_resonator"]]
    cols = [_COLUMN[o] for o in wanted if o in _COLUMN]
    store_q = "ball_loads" in wanted
    z = s.bearing.n_elements
    names = [next(k for k, v in _COLUMN.items() if v == c) for c in cols]
    dec = _StreamDecimator(q, len(cols), n_tr, n_tr + n_rec)
    dec_q = _StreamDecimator(q, z, n_tr, n_tr + n_rec) if store_q else None
    y = y0
    chunk = min(_CHUNK_STEPS, n_steps)
    buf = np.empty((chunk, _m.N_OUT))
    bufq = np.empty((chunk if store_q else 1, z))
    for start in range(0, n_steps, chunk):
        n = min(chunk, n_steps - start)
        if pb.spd is None:
            y = _m.integrate_rk4(y, par, zeta, dt, n, buf, bufq, store_q, start)
        else:
            y = _m.integrate_rk4_var(y, par, zeta, pb.spd, dt, n, buf, bufq, store_q, start)
        if not np.all(np.isfinite(y)):
            raise ParameterError(
                "the integration diverged; reduce the step or check the parameters"
            )
        dec.push(buf[:n, cols])
        if dec_q is not None:
            dec_q.push(bufq[:n])
    out = dec.finish()
    signals: dict[str, np.ndarray] = {name: out[:, i] for i, name in enumerate(names)}
    if dec_q is not None:
        signals["ball_loads"] = dec_q.finish()
    scale = UNITS[unit]
    clean = signals["acc_resonator"] / scale
    if snr_db is not None:
        sig_rms = float(np.sqrt(np.mean((clean - clean.mean()) ** 2)))
        n_rms = sig_rms / 10 ** (snr_db / 20)
    elif noise_rms is not None:
        n_rms = float(noise_rms)
    else:
        n_rms = DEFAULT_NOISE_RMS_M_S2 / scale
    x = clean + rng_noise.normal(0.0, 1.0, clean.size) * n_rms if n_rms > 0 else clean.copy()
    if "acc_resonator" not in outputs:
        signals = {k: v for k, v in signals.items() if k in outputs}

    truth = _truth(
        s,
        p,
        dt,
        q,
        fs,
        unit,
        seed,
        snr_db,
        n_rms,
        pb.transient_s,
        pb.step_limit_s,
        pb.decay_rate,
        pb.traversal_s,
        pb.slip_on,
        duration_s,
        bearing,
    )
    if pb.speed_curve is not None:
        truth.update(_profile_truth(pb.speed_curve, duration_s, truth["expected_hz"]))
    return SimulationResult(x, fs, unit, signals, truth, s.static, warns)


def _truth(
    s: _Setup,
    p: SimParams,
    dt: float,
    q: int,
    fs: float,
    unit: str,
    seed: int,
    snr_db: float | None,
    n_rms: float,
    t_tr: float,
    limit: float,
    decay: float,
    traversal_s: float,
    slip_on: bool,
    duration_s: float,
    bearing: Any,
) -> dict[str, Any]:
    from bearingdiag.bearing.kinematics import characteristic_frequencies

    fr = characteristic_frequencies(s.bearing, s.rpm)
    d = s.defect
    s_on, s_off = s.static
    applied = p.radial_load_n + p.shaft_mass_kg * p.gravity_m_s2

    def fl(v: float) -> float | None:
        v = float(v)
        return v if math.isfinite(v) else None

    return {
        "fault": d.fault,
        "defect_width_mm": fl(d.width_m * 1e3),
        "defect_depth_mm": fl(d.depth_m * 1e3),
        "defect_angle_deg": fl(d.angle_from_load_line_deg),
        "defect_angle_reference": "degrees from the load line (-y, gravity and F_r)",
        "profile": d.profile,
        "defect_drop_um": fl(d.delta_max_m * 1e6),
        "defect_drop_geometric_um": fl(d.delta_max_geom_m * 1e6),
        "defect_drop_inner_um": fl(d.delta_max_inner_m * 1e6) if d.fault == "ball" else None,
        "defect_drop_flat_um": fl(d.flat_depth_m * 1e6),
        "defect_angular_extent_mrad": fl(d.angular_extent_rad * 1e3),
        "defect_traversal_us": fl(traversal_s * 1e6),
        "preset": p.name,
        "seed": int(seed),
        "step_us": dt * 1e6,
        "internal_rate_hz": q * fs,
        "step_limit_us": limit * 1e6,
        "natural_frequencies_hz": [float(v) for v in s.lin.natural_frequencies_hz()],
        "transient_discarded_s": t_tr,
        "slowest_decay_rate_1_s": decay,
        "duration_s": float(duration_s),
        "snr_db": None if snr_db is None else float(snr_db),
        "noise_rms": float(n_rms),
        "noise_unit": unit,
        "slip_model": p.slip_model if slip_on else "none",
        "rpm": s.rpm,
        "bearing": str(bearing) if not isinstance(bearing, Bearing) else bearing.name,
        "expected_hz": {
            "shaft": float(fr.shaft_hz),
            "ftf": float(fr.ftf_hz),
            "bpfo": float(fr.bpfo_hz),
            "bpfi": float(fr.bpfi_hz),
            "bsf": float(fr.bsf_hz),
            "bdf": float(fr.bdf_hz),
        },
        "contact_constant_n_m15": s.cm.k_n,
        "load_exponent": s.cm.exponent,
        "clearance_um": p.clearance_um,
        "radial_load_n": p.radial_load_n,
        "static": {
            "applied_load_n": applied,
            "bearing_load_n": 0.5 * (s_on.bearing_load_n + s_off.bearing_load_n),
            "bearing_load_fraction": 0.5 * (s_on.bearing_load_n + s_off.bearing_load_n) / applied
            if applied > 0
            else None,
            "rel_disp_y_um": 0.5e6 * (s_on.rel_y_m + s_off.rel_y_m),
            "rel_disp_x_um": 0.5e6 * (s_on.rel_x_m + s_off.rel_x_m),
            "vc_peak_to_peak_um": abs(s_on.rel_y_m - s_off.rel_y_m) * 1e6,
            "ball_on_load_line": _state_dict(s_on),
            "balls_straddling": _state_dict(s_off),
        },
        "params": p.as_dict(),
    }


def _profile_truth(curve: Any, duration_s: float, expected_hz: dict) -> dict[str, Any]:
    """The speed curve of the record (every 10 ms, 201–2001 points), its
    statistics, and the fault frequencies as orders (multiples of the shaft speed)."""
    n = min(2001, max(201, math.ceil(duration_s / 0.01) + 1))  # keeps the sidecar < 1 MB
    t = np.linspace(0.0, duration_s, n)
    st = curve.stats(duration_s)
    shaft = expected_hz["shaft"]
    return {
        "rpm_profile": {
            "time_s": [round(float(v), 9) for v in t],
            "rpm": [float(v) for v in curve.rpm_at(t)],
            "method": curve.method,
            **st,
        },
        "expected_orders": {k: float(v) / shaft for k, v in expected_hz.items()},
        "expected_hz_note": "expected_hz at the mean speed; the orders hold at every speed",
    }


def _state_dict(st: StaticState) -> dict[str, Any]:
    names = ("x_s", "y_s", "x_h", "y_h", "y_b")
    return {
        "cage_phase_deg": math.degrees(st.cage_phase_rad),
        **{f"{n}_um": float(v) * 1e6 for n, v in zip(names, st.x_m, strict=True)},
        "bearing_load_n": st.bearing_load_n,
        "max_ball_load_n": float(np.max(st.ball_loads_n)),
        "loaded_balls": int(np.count_nonzero(st.ball_loads_n > 0)),
    }


__all__ = [
    "SIGNALS",
    "Problem",
    "SimulationResult",
    "build_problem",
    "decimate_flat",
    "simulate",
    "step_limit_s",
]
