"""The RK4 kernel's compiler pipeline (bearingdiag.sim._inline): inlined pieces that take
arrays cost no reference counting, and the forwarding changes no result.

numba inlines an ``inline="always"`` function by assigning each argument to a parameter
variable; an array assigned that way is incref'd and later decref'd (atomic instructions) each
time the inlined body runs, which made the split kernel 3.5x slower. The pipeline forwards such
copies, so the function compiles as if the pieces were written out in it.
"""

from __future__ import annotations

import inspect

import numpy as np
import pytest
from numba import njit

from bearingdiag.sim import model
from bearingdiag.sim._inline import KERNEL_PIPELINE
from bearingdiag.sim.problem import build_problem
from bearingdiag.sim.run import simulate


@njit(inline="always")
def _accumulate(a: np.ndarray, b: np.ndarray, k: int) -> float:
    s = 0.0
    for j in range(a.shape[0]):
        b[j] += a[j] * k
        s += b[j]
    k = k + 1  # a parameter assigned again is not forwarded (two definitions)
    return s * k


def _caller(a: np.ndarray, b: np.ndarray, n: int) -> float:
    t = 0.0
    for i in range(n):
        t += _accumulate(a, b, i)
    return t


def _written_out(a: np.ndarray, b: np.ndarray, n: int) -> float:
    t = 0.0
    for i in range(n):
        s = 0.0
        for j in range(a.shape[0]):
            b[j] += a[j] * i
            s += b[j]
        t += s * (i + 1)
    return t


def _increfs(fn, *args) -> int:
    fn(*args)
    return fn.inspect_llvm(fn.signatures[0]).count("call void @NRT_incref")


#: the pipeline's own tests need numba's compiler-pipeline API (sim/_inline.py falls back
#: to the default pipeline without it; every other test runs either way)
needs_pipeline = pytest.mark.skipif(
    not KERNEL_PIPELINE, reason="numba without the compiler-pipeline API: default pipeline"
)


@needs_pipeline
def test_forwarding_changes_no_result():
    from bearingdiag.sim._inline import InlinedKernelCompiler

    a = np.linspace(0.0, 1.0, 7)
    want = _written_out(a, np.zeros(7), 50)  # pure Python
    assert njit(pipeline_class=InlinedKernelCompiler)(_caller)(a, np.zeros(7), 50) == want
    assert njit(_caller)(a, np.zeros(7), 50) == want


@pytest.mark.slow
@needs_pipeline
def test_the_kernel_counts_references_only_of_its_array_arguments():
    """Compiled afresh (no cache) with its pipeline, the kernel increfs its six array
    arguments once at entry and nothing else; numba's plain inlining increfs the pieces'
    array arguments as well, inside the loop."""
    from bearingdiag.sim._inline import InlinedKernelCompiler

    pb = build_problem("skf-6205", 1797, "outer", duration_s=0.001, seed=1)
    out = np.empty((20, model.N_OUT))
    oq = np.empty((20, 9))
    args = (pb.y0, pb.par, pb.zeta, model._CONSTANT_SPEED, pb.dt, 20, out, oq, True, 0)
    flags = {"error_model": "numpy", "fastmath": model.KERNEL_FASTMATH, "nogil": True}
    kernel = model.integrate_rk4_var.py_func
    forwarded = njit(**flags, pipeline_class=InlinedKernelCompiler)(kernel)
    assert _increfs(forwarded, *args) == 6
    assert _increfs(njit(**flags)(kernel), *args) > 6
    cached = model.integrate_rk4_var(*args[:6], np.empty_like(out), np.empty_like(oq), True, 0)
    assert np.array_equal(forwarded(*args), cached)


def test_simulate_passes_every_problem_parameter_to_build_problem():
    """simulate forwards its parameters to build_problem by name (its body reads them from
    locals()): both signatures must list the same problem parameters, with the same defaults
    and kinds, or a new parameter would be dropped or refused."""
    sim = inspect.signature(simulate).parameters
    prob = inspect.signature(build_problem).parameters
    output_options = {"unit", "snr_db", "noise_rms", "outputs"}
    assert [n for n in sim if n not in output_options] == list(prob)
    for name, par in prob.items():
        assert (sim[name].kind, sim[name].default) == (par.kind, par.default), name


def test_simulate_forwards_the_problem_parameters_it_is_given():
    """A non-default value of every kind of problem parameter reaches the problem (truth)."""
    r = simulate(
        "skf-6205",
        1500.0,
        "inner",
        clearance_um=12.0,
        radial_load_n=800.0,
        duration_s=0.05,
        seed=5,
        cage_phase_deg=7.0,
        noise_rms=0.0,
        shaft_damping_ns_m=1234.0,
    )
    t = r.truth
    assert t["rpm"] == 1500.0 and t["fault"] == "inner" and t["seed"] == 5
    assert t["clearance_um"] == 12.0 and t["radial_load_n"] == 800.0
    assert t["params"]["shaft_damping_ns_m"] == 1234.0
