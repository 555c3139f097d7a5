"""Gauss–Jacobi quadrature without an eigensolver (the load integral of
:mod:`bearingdiag.bearing.contact`; issue 16).

The Golub–Welsch route (the eigenvalues of the Jacobi matrix; Golub & Welsch, *Math. Comp.*
23 (1969) 221–230) needs LAPACK: ``scipy.special.roots_jacobi`` imports scipy.linalg
(0.03–0.06 s of a first outer-race analysis) and ``numpy.linalg.eigh`` wakes OpenBLAS's
thread pool, which spins a second core for 20–70 ms after the call (review27 finding 1).
Newton's iteration on the polynomial itself is elementwise numpy, ~3 ms for 64 nodes.
"""

from __future__ import annotations

import math

import numpy as np


def jacobi_p(x: np.ndarray, degree: int, alpha: float) -> tuple[np.ndarray, np.ndarray]:
    """The Jacobi polynomial P_degree^(α,0) and its derivative at ``x``.

    By the three-term recurrence (Abramowitz & Stegun 22.7.1) and its derivative, with β = 0.

    Parameters
    ----------
    x : numpy.ndarray
        Points in [−1, 1].
    degree : int
        The degree, ≥ 1.
    alpha : float
        α > −1.

    Returns
    -------
    tuple of numpy.ndarray
        P(x) and P′(x).
    """
    a, b = float(alpha), 0.0
    p0, d0 = np.ones_like(x), np.zeros_like(x)
    p1, d1 = 0.5 * ((a + b + 2.0) * x + (a - b)), np.full_like(x, 0.5 * (a + b + 2.0))
    for k in range(2, degree + 1):
        s = 2.0 * k + a + b
        c = 2.0 * k * (k + a + b) * (s - 2.0)
        slope = (s - 1.0) * s * (s - 2.0) / c
        lin = slope * x + (s - 1.0) * (a * a - b * b) / c
        back = 2.0 * (k + a - 1.0) * (k + b - 1.0) * s / c
        p2 = lin * p1 - back * p0
        d2 = lin * d1 + slope * p1 - back * d0
        p0, p1, d0, d1 = p1, p2, d1, d2
    return p1, d1


def gauss_jacobi(n_nodes: int, alpha: float) -> tuple[np.ndarray, np.ndarray]:
    """Gauss–Jacobi nodes (ascending) and weights for the weight (1 − x)^α on [−1, 1].

    The nodes are the zeros of P_N^(α,0), N = ``n_nodes``: Newton's iteration on the polynomial
    (:func:`jacobi_p`) from Szegő's asymptotic zeros θ_k = (k + α/2 − 1/4)π/(N + (α + 1)/2)
    (*Orthogonal Polynomials*, 1975, §8.9), 3–6 steps; the weights
    w_k = 2^(α+1)/((1 − x_k²)·P′_N(x_k)²) (Abramowitz & Stegun 25.4.33 with β = 0, where its
    Γ(N + α + 1)Γ(N + β + 1)/(Γ(N + α + β + 1)·N!) is 1). For N = 64 and α = 3/2, 10/9, 0
    the rule is ``scipy.special.roots_jacobi``'s to 2e-16 (nodes) and 1.3e-12 relative
    (weights) and integrates the Jacobi moments exactly to 1e-13
    (tests/test_contact_numerics.py).

    Parameters
    ----------
    n_nodes : int
        N ≥ 2.
    alpha : float
        The weight's exponent, 0 ≤ α ≤ 4 (tested range).

    Returns
    -------
    tuple of numpy.ndarray
        Nodes and weights.

    Raises
    ------
    ValueError
        When the iteration lost a node (seen for α = 5 with 64 nodes, outside the range).
    """
    k = np.arange(n_nodes, 0, -1, dtype=float)
    x = np.cos((k - 0.25 + 0.5 * alpha) * math.pi / (n_nodes + 0.5 * (alpha + 1.0)))
    for _ in range(50):
        p, d = jacobi_p(x, n_nodes, alpha)
        step = p / d
        x = x - step
        if float(np.max(np.abs(step))) <= 4e-16:
            break
    _, d = jacobi_p(x, n_nodes, alpha)
    w = 2.0 ** (alpha + 1.0) / ((1.0 - x * x) * d * d)
    # the starts are Szegő's first-order zeros: far outside the tested range two of them can
    # converge to one zero (α = 5: 63 distinct nodes, review27); refuse a rule that lost one
    # (distinct ascending nodes, weights summing to ∫(1 − x)^α dx = 2^(α+1)/(α + 1))
    if not (
        np.all(np.diff(x) > 0)
        and abs(float(np.sum(w)) * (alpha + 1.0) / 2.0 ** (alpha + 1.0) - 1.0) < 1e-10
    ):
        raise ValueError(f"Gauss-Jacobi rule for alpha = {alpha:g} did not converge")  # internal
    return x, w


__all__ = ["gauss_jacobi", "jacobi_p"]
