"""Public entry point of the simulator: :func:`simulate` and its :class:`SimulationResult`.

Validates the inputs, solves the static equilibrium, checks the RK4 step against the linearised
system (:mod:`bearingdiag.sim.problem`), integrates the 5-DOF model (numba,
:mod:`bearingdiag.sim.model`), decimates with a flat zero-phase FIR
(:mod:`bearingdiag.sim.decimate`) and adds noise; the truth sidecar comes from
:mod:`bearingdiag.sim.truth`.
"""

from __future__ import annotations

import inspect
import math
import threading
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from bearingdiag.bearing.geometry import Bearing
from bearingdiag.errors import ParameterError
from bearingdiag.sim import model as _m
from bearingdiag.sim.decimate import _StreamDecimator, decimate_flat
from bearingdiag.sim.equilibrium import StaticState
from bearingdiag.sim.params import DEFAULT_NOISE_RMS_M_S2, GRAVITY_M_S2, SimParams
from bearingdiag.sim.problem import Problem, build_problem, step_limit_s
from bearingdiag.sim.truth import _profile_truth, _truth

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
    crowned_onset_um: float = 0.0,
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
        cage and ball-spin angles integrate it (:func:`~bearingdiag.sim.model.shaft_angle`), so
        defect impacts follow it; the unbalance force scales with ω²; slip stays random. The
        speed is held at its first value during the discarded transient. The truth stores the
        curve (``rpm_profile``).
    crowned_onset_um : float
        Roller bearings only: the transition deflection δ_t (µm) of a crowned roller's contact,
        Q = A·δ^1.5 below it, K_n·(δ − s)^(10/9) above, C¹ at δ_t (physics.md §3.2,
        :func:`~bearingdiag.sim.equilibrium.onset_law`); 0 (default): K_n·δ^(10/9) from δ = 0.
    **param_overrides
        Any :class:`~bearingdiag.sim.params.SimParams` field (e.g. ``shaft_stiffness_n_m``).

    Returns
    -------
    SimulationResult

    Raises
    ------
    ParameterError
        Bad values: unknown fault/profile/preset/unit, negative clearance, non-positive duration,
        a step above the stability limit, fs too low for the resonator, a defect too wide for
        the ball spacing.

    Examples
    --------
    >>> r = simulate("skf-6205", 1797, "outer", duration_s=0.1, seed=1)
    >>> r.fs, r.x.size
    (50000.0, 5000)
    """
    args = locals()  # the parameters: the output options and the problem's (_PROBLEM_ARGS)
    _check_output_options(unit, snr_db, noise_rms, outputs)
    pb = build_problem(**{k: args[k] for k in _PROBLEM_ARGS}, **param_overrides)
    signals = _integrate(pb, ["acc_resonator", *[o for o in outputs if o != "acc_resonator"]])
    x, n_rms = _measured(signals["acc_resonator"], unit, snr_db, noise_rms, seed)
    truth = _record_truth(pb, unit, seed, snr_db, n_rms, duration_s, bearing)
    signals = {k: v for k, v in signals.items() if k in outputs}  # the resonator's only if asked
    return SimulationResult(x, pb.fs, unit, signals, truth, pb.setup.static, list(pb.warnings))


# simulate's parameters that define the problem: build_problem's own (all but the output
# options unit, snr_db, noise_rms and outputs; tests/test_sim_inline.py holds the two signatures
# to each other)
_PROBLEM_ARGS = tuple(
    name
    for name, par in inspect.signature(build_problem).parameters.items()
    if par.kind is not inspect.Parameter.VAR_KEYWORD
)


def _check_output_options(
    unit: str, snr_db: float | None, noise_rms: float | None, outputs: tuple[str, ...]
) -> None:
    """Refuse bad output options of :func:`simulate` before any work (:class:`ParameterError`
    naming the option and the allowed values)."""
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


def _measured(
    acc_m_s2: np.ndarray, unit: str, snr_db: float | None, noise_rms: float | None, seed: int
) -> tuple[np.ndarray, float]:
    """The sensor signal: the resonator acceleration in ``unit`` plus white Gaussian
    measurement noise (physics.md §3.6 "Output", step 3), and the noise RMS in ``unit``.

    The noise comes from the second child of ``seed``'s SeedSequence (the first seeds the slip
    schedule), so the same seed gives the same samples; no noise, no draw.
    """
    rng_noise = np.random.default_rng(np.random.SeedSequence(int(seed)).spawn(2)[1])
    scale = UNITS[unit]
    clean = acc_m_s2 / scale
    n_rms = _noise_rms(clean, snr_db, noise_rms, scale)
    x = clean + rng_noise.normal(0.0, 1.0, clean.size) * n_rms if n_rms > 0 else clean.copy()
    return x, n_rms


def _record_truth(
    pb: Problem,
    unit: str,
    seed: int,
    snr_db: float | None,
    n_rms: float,
    duration_s: float,
    bearing: str | Path | Bearing,
) -> dict[str, Any]:
    """The truth sidecar of a simulation of ``pb`` (:func:`~bearingdiag.sim.truth._truth`):
    every parameter and derived value, the speed curve when the speed varies, the crowned
    onset only when set (so the default sidecar stays as it was)."""
    s = pb.setup
    truth = _truth(
        s,
        pb.params,
        pb.dt,
        pb.q,
        pb.fs,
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
    if s.cm.onset_m > 0:
        truth["crowned_onset_um"] = s.cm.onset_m * 1e6
    return truth


def _integrate(pb: Problem, wanted: list[str]) -> dict[str, np.ndarray]:
    """Integrate ``pb`` in chunks and decimate the wanted signals as they come (SI units)."""
    n_steps, n_tr, n_rec = pb.n_steps, pb.n_tr, pb.n_rec
    cols = [_COLUMN[o] for o in wanted if o in _COLUMN]
    store_q = "ball_loads" in wanted
    z = pb.setup.bearing.n_elements
    names = [next(k for k, v in _COLUMN.items() if v == c) for c in cols]
    dec = _StreamDecimator(pb.q, len(cols), n_tr, n_tr + n_rec)
    dec_q = _StreamDecimator(pb.q, z, n_tr, n_tr + n_rec) if store_q else None
    y = pb.y0
    chunk = min(_CHUNK_STEPS, n_steps)
    buf = np.empty((chunk, _m.N_OUT))
    bufq = np.empty((chunk if store_q else 1, z))
    # chunk i is decimated in a thread while the kernel (nogil) integrates chunk i + 1: the same
    # sums in the same order, on two cores (issue 16)
    pending: _Decimation | None = None
    try:
        for start in range(0, n_steps, chunk):
            n = min(chunk, n_steps - start)
            if pb.spd is None:
                y = _m.integrate_rk4(y, pb.par, pb.zeta, pb.dt, n, buf, bufq, store_q, start)
            else:
                y = _m.integrate_rk4_var(
                    y, pb.par, pb.zeta, pb.spd, pb.dt, n, buf, bufq, store_q, start
                )
            if not np.all(np.isfinite(y)):
                raise ParameterError(
                    "the integration diverged; reduce the step or check the parameters"
                )
            if pending is not None:
                pending.join()
            pending = _Decimation(
                dec, buf[:n, cols], dec_q, bufq[:n].copy() if dec_q is not None else None
            )
    finally:
        if pending is not None:
            pending.join()
    out = dec.finish()
    signals: dict[str, np.ndarray] = {name: out[:, i] for i, name in enumerate(names)}
    if dec_q is not None:
        signals["ball_loads"] = dec_q.finish()
    return signals


class _Decimation(threading.Thread):
    """Push one chunk's samples (copies) into the decimators, in a thread; :meth:`join`
    re-raises what the push raised."""

    def __init__(
        self,
        dec: _StreamDecimator,
        x: np.ndarray,
        dec_q: _StreamDecimator | None,
        xq: np.ndarray | None,
    ) -> None:
        super().__init__(daemon=True)
        self.dec, self.x, self.dec_q, self.xq = dec, x, dec_q, xq
        self.error: BaseException | None = None
        self.start()

    def run(self) -> None:
        try:
            self.dec.push(self.x)
            if self.dec_q is not None and self.xq is not None:
                self.dec_q.push(self.xq)
        except BaseException as exc:  # re-raised in the caller's thread by join()
            self.error = exc

    def join(self, timeout: float | None = None) -> None:
        super().join(timeout)
        if self.error is not None:
            err, self.error = self.error, None
            raise err


def _noise_rms(
    clean: np.ndarray, snr_db: float | None, noise_rms: float | None, scale: float
) -> float:
    """Noise RMS in the output unit: from the SNR, the caller's RMS, or the sensor floor."""
    if snr_db is not None:
        sig_rms = float(np.sqrt(np.mean((clean - clean.mean()) ** 2)))
        return sig_rms / 10 ** (snr_db / 20)
    if noise_rms is not None:
        return float(noise_rms)
    return DEFAULT_NOISE_RMS_M_S2 / scale


__all__ = [
    "SIGNALS",
    "Problem",
    "SimulationResult",
    "build_problem",
    "decimate_flat",
    "simulate",
    "step_limit_s",
]
