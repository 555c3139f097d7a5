"""The load-zone entry of a healthy roller unit in the 5-DOF model, and the crowned-roller
onset law (``simulate(..., crowned_onset_um=δ_t)``, off by default).

What the railway units of the geometry group show (``benchmarks/sim_entry_shock.py``): the
shock each roller makes entering the load zone converges with the RK4 step (it is the model's
physics, not a contact opening inside a step), and it is larger than the exit's by the ratio of
the approach rates to the power n, because the shaft, swaying sideways while two rollers carry
it, lands on the entering roller.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import signal

from bearingdiag.errors import ParameterError
from bearingdiag.sim import model, model_np, simulate
from bearingdiag.sim.equilibrium import ContactModel, contact_load, onset_law
from bearingdiag.sim.problem import build_problem

FAG = {"bearing": "fag-807811", "rpm": 600.0, "radial_load_n": 5000.0, "clearance_um": 60.0}
N_LINE = 10 / 9


@pytest.mark.parametrize("onset_um", [0.25, 1.0, 4.0])
def test_onset_law_is_continuous_in_load_and_stiffness(onset_um):
    cm = ContactModel(17, 2.0e9, N_LINE, 30e-6, onset_um * 1e-6)
    d_t = cm.onset_m
    eps = 1e-6 * d_t
    q, k = contact_load(np.array([d_t - eps, d_t + eps]), cm)
    assert q[1] == pytest.approx(q[0], rel=1e-5)
    assert k[1] == pytest.approx(k[0], rel=1e-5)
    # below δ_t a point contact: Q ∝ δ^1.5; far above, the line law K(δ − s)^n → K δ^n
    q_lo, _ = contact_load(np.array([0.1 * d_t, 0.2 * d_t]), cm)
    assert q_lo[1] / q_lo[0] == pytest.approx(2**1.5, rel=1e-12)
    big = 1e3 * d_t
    q_hi, _ = contact_load(np.array([big]), cm)
    assert q_hi[0] / (cm.k_n * big**N_LINE) == pytest.approx(1.0, abs=1e-3)
    # the stiffness is dQ/dδ of the load, on both sides
    for x in (0.5 * d_t, 2.0 * d_t):
        h = 1e-7 * x
        qp, kk = contact_load(np.array([x - h, x, x + h]), cm)
        assert kk[1] == pytest.approx((qp[2] - qp[0]) / (2 * h), rel=1e-6)


def test_onset_law_off_is_the_power_law():
    assert onset_law(2e9, N_LINE, 0.0) == (2e9, 0.0)
    assert onset_law(9.28e9, 1.5, 1e-6) == (9.28e9, 0.0)  # a ball is a point contact already
    d = np.array([-1e-6, 0.0, 1e-9, 3e-6])
    q0, k0 = contact_load(d, ContactModel(9, 2e9, N_LINE, 0.0))
    np.testing.assert_array_equal(q0, 2e9 * np.maximum(d, 0) ** N_LINE)
    assert k0[0] == 0 and k0[1] == 0


def test_kernel_equals_numpy_twin_with_the_onset_law(kernel_vs_twin):
    # 12 ms from a roller on the load line: one roller leaves and one enters the load zone
    pb = build_problem(**FAG, duration_s=0.02, seed=1, crowned_onset_um=1.0)
    assert pb.par[model.ONSET_D] == pytest.approx(1e-6)
    _, _, outq = kernel_vs_twin(pb, 2400)
    a_on = pb.par[model.ONSET_A]
    q_t = a_on * 1e-6**1.5  # the load at δ_t
    assert np.any((outq > 0) & (outq < 0.5 * q_t))  # the point-contact branch was used
    assert np.any(outq > 5 * q_t)  # and the line-contact branch (Q_max ≈ 7 Q(δ_t))


def test_onset_law_static_oracle_and_load_path():
    # physics.md §3.5: the dynamic mean of y_s − y_h is the static solution's (the mean of the
    # two cage phases; the VC is 0.24 µm peak to peak), with the law the statics use; the crown
    # costs every loaded roller its extra approach s (0.26 µm at δ_t = 1 µm)
    r0 = simulate(**FAG, duration_s=0.3, noise_rms=0, seed=2, outputs=("rel_disp_y",))
    r1 = simulate(
        **FAG, duration_s=0.3, noise_rms=0, seed=2, outputs=("rel_disp_y",), crowned_onset_um=1.0
    )
    for r in (r0, r1):
        assert r.signals["rel_disp_y"].mean() * 1e6 == pytest.approx(
            r.truth["static"]["rel_disp_y_um"], abs=0.05
        )
        assert r.truth["static"]["bearing_load_fraction"] == pytest.approx(1.0, abs=1e-3)
    _, s_on = onset_law(r0.truth["contact_constant_n_m15"], N_LINE, 1e-6)
    shift = r0.truth["static"]["rel_disp_y_um"] - r1.truth["static"]["rel_disp_y_um"]
    assert 0.5 * s_on * 1e6 < shift < 1.5 * s_on * 1e6
    assert "crowned_onset_um" not in r0.truth and r1.truth["crowned_onset_um"] == 1.0


def test_onset_on_a_ball_bearing_is_ignored_with_a_warning():
    a = simulate("skf-6205", 1797, duration_s=0.05, noise_rms=0, seed=1)
    b = simulate("skf-6205", 1797, duration_s=0.05, noise_rms=0, seed=1, crowned_onset_um=1.0)
    np.testing.assert_array_equal(a.x, b.x)
    assert any("onset ignored" in w for w in b.warnings)


def test_reference_rhs_takes_both_branches_of_the_onset_law():
    """The kernel's own contact forces and equations of motion (through ``rhs_full``, the
    solve_ivp baseline's right-hand side) equal the NumPy twin's with the onset law on, at
    states where the loaded rollers are in the point-contact branch (δ < δ_t), in the
    line-contact branch, or in both; and differ from the plain line law there (the branch is
    really taken)."""
    pb = build_problem(**FAG, duration_s=0.02, seed=1, crowned_onset_um=1.0)
    par, d_t = pb.par, pb.par[model.ONSET_D]
    off = par.copy()
    off[model.ONSET_D] = 0.0
    branches = set()
    for t in (0.0, 1.3e-3, 4.1e-3):
        kin = model_np.ball_kinematics_np(t, par, pb.zeta)
        for shift_um in (-1.5, -0.9, 0.0, 2.0):  # the shaft moved down into the load zone
            y = pb.y0.copy()
            y[1] -= shift_um * 1e-6
            dj = (y[0] - y[2]) * kin[0] + (y[1] - y[3]) * kin[1] - par[model.GAP] - kin[2]
            branches |= {"point" if 0 < d < d_t else "line" for d in dj if d > 0}
            want = model_np.rhs_np(t, y, par, kin)
            got = model.rhs_full(t, y, par, pb.zeta)
            np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12 * np.abs(want).max())
            plain = model.rhs_full(t, y, off, pb.zeta)
            assert np.abs(plain[5:] - got[5:]).max() > 1e-6 * np.abs(got[5:]).max()
    assert branches == {"point", "line"}


@pytest.mark.parametrize("ok", [1, 1.0, np.float32(1.0), np.int64(1), np.float64(0.0)])
def test_onset_accepts_any_real_number(ok):
    pb = build_problem(**FAG, duration_s=0.05, crowned_onset_um=ok)
    assert pb.par[model.ONSET_D] == pytest.approx(float(ok) * 1e-6)


@pytest.mark.parametrize(
    ("bad", "why"),
    [
        (-1.0, "finite deflection >= 0 µm"),
        (np.float32(-0.5), "finite deflection >= 0 µm"),
        (math.nan, "finite deflection >= 0 µm"),
        (np.inf, "finite deflection >= 0 µm"),
        ("1", "real number"),
        (True, "real number"),
        (np.bool_(True), "real number"),
        (1 + 0j, "real number"),
    ],
)
def test_bad_onset_raises(bad, why):
    with pytest.raises(ParameterError, match=f"crowned_onset_um must be a .*{why}"):
        build_problem(**FAG, duration_s=0.05, crowned_onset_um=bad)


def _entry_exit(step_us: float) -> tuple[float, float, float, float]:
    """Median 6–12 kHz envelope peak after roller entries and exits (m/s²), and the approach
    rates dδ/dt at the contact's zero crossing (m/s), of the healthy FAG unit, noise-free."""
    kw = {**FAG, "duration_s": 0.3, "seed": 1, "step_us": step_us}
    r = simulate(**kw, noise_rms=0, outputs=("acc_resonator", "rel_disp_x", "rel_disp_y"))
    pb = build_problem(**kw)
    fs, x = r.fs, r.signals["acc_resonator"]
    rx, ry = r.signals["rel_disp_x"], r.signals["rel_disp_y"]
    env = np.abs(
        signal.hilbert(
            signal.sosfiltfilt(signal.butter(4, [6e3, 12e3], "bandpass", fs=fs, output="sos"), x)
        )
    )
    c, s, d = (np.empty(17) for _ in range(3))
    dj = np.empty((x.size, 17))
    for i in range(x.size):
        model.ball_kinematics((pb.n_tr + i) / fs, pb.par, pb.zeta, c, s, d)
        dj[i] = rx[i] * c + ry[i] * s - pb.par[model.GAP] - d
    peaks: dict[bool, list[float]] = {True: [], False: []}
    rates: dict[bool, list[float]] = {True: [], False: []}
    w0, w1 = 5, 20  # 0.1 ms before, 0.4 ms after
    for j in range(17):
        for i in np.nonzero(np.diff(np.sign(dj[:, j])) != 0)[0]:
            if w0 <= i < x.size - w1:
                entry = bool(dj[i + 1, j] > dj[i, j])
                peaks[entry].append(env[i + 1 - w0 : i + 1 + w1].max())
                rates[entry].append(abs(dj[i + 1, j] - dj[i, j]) * fs)
    return (
        float(np.median(peaks[True])),
        float(np.median(peaks[False])),
        float(np.median(rates[True])),
        float(np.median(rates[False])),
    )


def test_roller_entry_shock_converges_and_scales_with_the_approach_rate():
    e5, x5, v_in, v_out = _entry_exit(5.0)
    e25, x25, _, _ = _entry_exit(2.5)
    # not a numerical artefact: halving the step moves the shock by round-off, not by 2^p
    assert e25 == pytest.approx(e5, rel=0.01)
    assert x25 == pytest.approx(x5, rel=0.01)
    # the kink Q = K (v t)^n puts K v^n Γ(n+1)/ω^(n+1) into the band: entry over exit is the
    # ratio of the approach rates to the power n (the shaft's sideways sway lands on the roller)
    assert v_in > 3 * v_out
    assert e5 / x5 == pytest.approx((v_in / v_out) ** N_LINE, rel=0.25)
