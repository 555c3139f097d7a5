"""The Hertz contact's own numerics (issue 16: no scipy.optimize / scipy.special on the
simulator's path): complete elliptic integrals by the AGM against tabulated values and
scipy.special, the bracketing root finder, the contact constant against the scipy-based
solution, and a ``simulate`` run that imports neither."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from bearingdiag.bearing.contact import (
    bisect_root,
    complete_elliptic,
    hertz_constants,
    load_integral_jr,
    radial_load_distribution,
)
from bearingdiag.bearing.geometry import load_bearing
from bearingdiag.errors import ParameterError


def test_complete_elliptic_integrals_match_the_tables_and_scipy():
    from scipy.special import ellipe, ellipk

    assert complete_elliptic(0.0) == (math.pi / 2, math.pi / 2)
    k, e = complete_elliptic(0.5)  # Abramowitz & Stegun table 17.1: K(1/2), E(1/2)
    assert k == pytest.approx(1.854074677301372, rel=1e-15)
    assert e == pytest.approx(1.350643881047675, rel=1e-15)
    for m in np.r_[np.linspace(0.0, 0.9999, 997), 1 - 1e-9]:
        k, e = complete_elliptic(float(m))
        assert k == pytest.approx(ellipk(m), rel=2e-15) and e == pytest.approx(ellipe(m), rel=2e-15)
    with pytest.raises(ParameterError):
        complete_elliptic(1.0)


def test_bisect_root_finds_the_bracketed_root_and_refuses_no_sign_change():
    root = bisect_root(lambda x: x**3 - 2.0, 1.0, 2.0, xtol=1e-15, rtol=1e-15)
    assert root == pytest.approx(2.0 ** (1 / 3), rel=1e-14)
    with pytest.raises(ParameterError, match="does not change sign"):
        bisect_root(lambda x: x * x + 1.0, -1.0, 1.0, xtol=1e-12, rtol=1e-12)


def test_the_contact_constant_is_the_scipy_solution():
    """The 6205's contact ellipticities solve the Hertz ellipticity equation
    k² ℰ − 𝓕 = α_r (𝓕 − ℰ) written with scipy's ellipk/ellipe and solved by scipy's brentq."""
    from scipy.optimize import brentq
    from scipy.special import ellipe, ellipk

    from bearingdiag.bearing.contact import _elliptic_params

    b = load_bearing("skf-6205")
    h = hertz_constants(b)
    for alpha_r in (4.0, 8.45, 16.0, 30.0):

        def g(k, a=alpha_r):
            mm = 1.0 - 1.0 / (k * k)
            return (k * k * ellipe(mm) - ellipk(mm)) / (ellipk(mm) - ellipe(mm)) - a

        k_scipy = brentq(g, 1.0 + 1e-9, 50.0, xtol=1e-13, rtol=1e-13)
        k, f, e = _elliptic_params(alpha_r)
        assert k == pytest.approx(k_scipy, rel=1e-12)
        m = 1.0 - 1.0 / k_scipy**2
        assert f == pytest.approx(ellipk(m), rel=1e-12) and e == pytest.approx(ellipe(m), rel=1e-12)
    assert 1.0 < h.ellipticity_outer < h.ellipticity_inner < 50.0


@pytest.mark.parametrize("n", [1.5, 10.0 / 9.0])
def test_the_load_integral_is_the_adaptive_quadrature_of_its_definition(n):
    """J_r(ε) by the Gauss–Jacobi rule against scipy's adaptive quad of the definition
    (Harris & Kotzalas Ch. 7), from a narrow load zone through the half ring to a whole ring
    in contact (preload), for ball (3/2) and line (10/9) contacts; and J_r(0.5) = 0.22883."""
    from scipy.integrate import quad

    def by_quad(eps: float) -> float:
        c = 1.0 - 2.0 * eps
        psi_l = math.pi if c <= -1.0 else math.acos(c)

        def f(psi: float) -> float:
            return max(1.0 - (1.0 - math.cos(psi)) / (2.0 * eps), 0.0) ** n * math.cos(psi)

        return quad(f, 0.0, psi_l, epsabs=1e-15, epsrel=1e-12, limit=400)[0] / math.pi

    for eps in (1e-3, 0.05, 0.2, 0.5, 0.8, 0.99, 0.9999, 1.0, 1.2, 3.0):
        assert load_integral_jr(eps, n) == pytest.approx(by_quad(eps), rel=1e-10), eps
    assert load_integral_jr(0.0, n) == 0.0
    if n == 1.5:
        assert load_integral_jr(0.5) == pytest.approx(0.22883, rel=2e-5)


@pytest.mark.parametrize("n", [1.5, 10.0 / 9.0, 0.0])
def test_the_load_integrals_rule_is_the_gauss_jacobi_rule(n):
    """The load integral's rule (Newton on P_64^(n,0)) against scipy.special.roots_jacobi
    (weight (1 − x)ⁿ, 64 nodes; n = 0 also against numpy's Gauss–Legendre) to 1e-12, and
    exact, as a 64-node Gauss rule is up to degree 127, on the moments
    ∫(1 − x)ⁿ(1 + x)ᵐ dx = 2ⁿ⁺ᵐ⁺¹·B(n + 1, m + 1)."""
    from scipy.special import beta, roots_jacobi

    from bearingdiag.bearing.contact import _JR_NODES, _jacobi_rule

    x, w = _jacobi_rule(n)
    refs = [roots_jacobi(_JR_NODES, n, 0.0)]
    if n == 0.0:
        refs.append(np.polynomial.legendre.leggauss(_JR_NODES))
    for xr, wr in refs:
        assert np.max(np.abs(x - xr)) < 1e-12
        assert np.max(np.abs(w - wr)) < 1e-12
        assert np.allclose(w, wr, rtol=5e-12, atol=0.0)
    for m in (0, 1, 2, 7, 30, 63, 100, 127):
        exact = 2.0 ** (n + m + 1) * beta(n + 1, m + 1)
        assert float(np.dot(w, (1.0 + x) ** m)) == pytest.approx(exact, rel=1e-13), m


def test_a_gauss_jacobi_rule_that_lost_a_node_is_refused():
    """Szegő's starts hold for the exponents used (0, 10/9, 3/2; every α ≤ 4 here) but at
    α = 5 two of them converge to one zero (review27): refused, not a silent wrong J_r."""
    from bearingdiag.bearing._gauss_jacobi import gauss_jacobi

    for alpha in (0.0, 0.5, 2.0, 3.0, 4.0):
        x, w = gauss_jacobi(64, alpha)
        assert np.unique(x).size == 64
        assert float(np.sum(w)) == pytest.approx(2.0 ** (alpha + 1) / (alpha + 1), rel=1e-12)
    with pytest.raises(ValueError, match="did not converge"):
        gauss_jacobi(64, 5.0)


def test_the_load_integral_calls_no_lapack(monkeypatch):
    """No eigensolver (nor any numpy.linalg routine) on the load integral's path: a LAPACK
    call wakes OpenBLAS's thread pool, which spins a second core for 20–70 ms after it
    (review27 finding 1; fails on the Golub–Welsch rule by numpy.linalg.eigh and on
    numpy's leggauss, which calls eigvalsh)."""
    from bearingdiag.bearing import contact

    def refuse(*args, **kwargs):
        raise AssertionError("numpy.linalg called")

    for name in ("eig", "eigh", "eigvals", "eigvalsh", "solve", "lstsq", "svd", "inv"):
        monkeypatch.setattr(np.linalg, name, refuse)
    contact._jacobi_rule.cache_clear()
    contact.load_integral_jr.cache_clear()
    try:
        for n in (1.5, 10.0 / 9.0):
            for eps in (0.05, 0.5, 1.2):
                assert 0.0 < contact.load_integral_jr(eps, n) < 1.0
    finally:
        contact._jacobi_rule.cache_clear()
        contact.load_integral_jr.cache_clear()


def test_the_load_distribution_does_not_import_scipy_linalg():
    """Issue 16: an outer-race severity reads the load distribution; in a fresh interpreter that
    imported the analysis (which loads scipy.special but not scipy.linalg), the load zones of a
    ball and a line contact import no scipy module (scipy.special.roots_jacobi imported
    scipy.linalg for the rule until session 27: 0.03–0.06 s of a first outer-race analysis)."""
    code = (
        "import sys\n"
        "import bearingdiag.diagnose.pipeline\n"
        "from bearingdiag.bearing.contact import radial_load_distribution\n"
        "before = set(sys.modules)\n"
        "lz = [radial_load_distribution(9, 9.28e9, 1000.0, 20.0, n=n) for n in (1.5, 10 / 9)]\n"
        "assert all(0.0 < z.epsilon < 1.0 for z in lz), lz\n"
        "print(sorted(m for m in set(sys.modules) - before if m.startswith('scipy')))\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip().splitlines()[-1] == "[]"


def test_the_load_zone_solution_balances_the_radial_load():
    """F_r = Z·K·(δ_r − P_d/2)ⁿ·J_r(ε) at the bisected δ_r (Harris Ch. 7), to the root's
    tolerance, with clearance and with preload."""
    for pd_um, fr in ((20.0, 1000.0), (0.0, 500.0), (-10.0, 2000.0)):
        lz = radial_load_distribution(9, 9.28e9, fr, pd_um)
        dr, half = lz.delta_r_um * 1e-6, pd_um * 1e-6 / 2
        back = 9 * 9.28e9 * (dr - half) ** 1.5 * load_integral_jr(lz.epsilon, 1.5)
        assert back == pytest.approx(fr, rel=1e-9)


def test_simulate_imports_neither_scipy_optimize_nor_scipy_special(tmp_path):
    code = (
        "import sys\n"
        "from bearingdiag.cli import main\n"
        f"sys.argv = ['bearingdiag', 'simulate', '--fault', 'outer', '--duration', '0.2', "
        f"'--out', {str(tmp_path / 's.wav')!r}]\n"
        "try:\n    main()\nexcept SystemExit:\n    pass\n"
        "print(sorted(m for m in ('scipy.optimize', 'scipy.special') if m in sys.modules))\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip().splitlines()[-1] == "[]"
    assert (tmp_path / "s.wav").exists()
