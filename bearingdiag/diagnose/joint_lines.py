"""Where a family's lines sit on the SES and their normalised power over the fundamental
grid: the per-line terms of the joint family test (:func:`bearingdiag.diagnose.joint.
joint_test`, step 2 of its method: each line's two bins straddling k·f_c + m·f_mod, normalised
by the Weibull floor around the line, :func:`~bearingdiag.diagnose.joint_null.weibull_floor`).
Wise, Caprio & Parks, IEEE TASSP 24 (1976) 418 (harmonic sum); Antoni & Borghesani, MSSP 114
(2019) 290 (normalised SES bins).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from bearingdiag.diagnose.joint_null import gamma_isf, weibull_floor

if TYPE_CHECKING:
    from bearingdiag.diagnose.joint import JointConfig


@dataclass(frozen=True)
class _Lines:
    """Where a family's lines sit on the SES (:func:`_line_geometry`): per line its search
    range ``i_lo``…``i_hi`` + 1 (the bins read), its floor region ``r_lo``…``r_hi``, and
    ``j``, shape (lines, grid): the first of the two bins straddling its position at every
    grid fundamental, counted from ``i_lo``. The same for both passes of :func:`joint_test`
    (only the floor's excluded bins differ)."""

    i_lo: tuple[int, ...]
    i_hi: tuple[int, ...]
    r_lo: tuple[int, ...]
    r_hi: tuple[int, ...]
    j: np.ndarray
    #: offset of each line's bins in the concatenation of all lines' bins
    offset: np.ndarray


def _line_geometry(
    n: int,
    res: float,
    specs: list[tuple[float, int, float, float]],
    grid: np.ndarray,
    mod: float,
    cfg: JointConfig,
) -> _Lines:
    """:class:`_Lines` of the lines ``specs`` on an SES of ``n`` bins.

    Every line must read at least 2 bins (``i_lo`` to ``min(i_hi + 2, n)``): the combined
    gather of :func:`_line_terms` reads bins ``j`` and ``j + 1`` of each line laid end to end,
    and a 1-bin line would read its neighbour's. ``joint.py`` drops the lines that end within
    3 bins of the spectrum's top before they come here; a narrower line raises ``ValueError``.
    """
    i_lo, i_hi, r_lo, r_hi = [], [], [], []
    for _, _, lo_hz, hi_hz in specs:
        lo = max(math.floor(lo_hz / res) - 1, 1)
        hi = min(math.ceil(hi_hz / res) + 2, n - 1)
        centre = 0.5 * (lo_hz + hi_hz)
        half = max(cfg.floor_fraction * centre, 0.0)
        i_lo.append(lo)
        i_hi.append(hi)
        r_lo.append(max(1, min(int((centre - half) / res), lo - cfg.min_floor_bins)))
        r_hi.append(min(n - 1, max(int((centre + half) / res), hi + cfg.min_floor_bins)))
    lo_a = np.array(i_lo)[:, None]
    size = np.minimum(np.array(i_hi) + 2, n) - np.array(i_lo)  # bins read per line
    if size.size and size.min() < 2:
        raise ValueError(f"a line reads {int(size.min())} bin(s) of {n}: at least 2 needed")
    # every line's position at every grid fundamental (the float operations of one line at a
    # time: mult·f + order·mod, over res); np.clip's definition, minimum(maximum(a, lo), hi),
    # without its per-call overhead
    mult = np.array([float(s[0]) for s in specs])[:, None]
    shift = np.array([s[1] * mod for s in specs])[:, None]
    pos = (mult * grid[None, :] + shift) / res
    j = np.minimum(np.maximum(np.floor(pos).astype(int) - lo_a, 0), size[:, None] - 2)
    offset = np.concatenate(([0], np.cumsum(size)[:-1]))
    return _Lines(tuple(i_lo), tuple(i_hi), tuple(r_lo), tuple(r_hi), j, offset)


def _line_terms(
    amplitude: np.ndarray,
    specs: list[tuple[float, int, float, float]],
    geo: _Lines,
    avoid: np.ndarray,
    shaft: np.ndarray,
    cfg: JointConfig,
) -> tuple[list[np.ndarray], list[tuple[float, int, float, bool]], list[float]]:
    """Each line's normalised power over the fundamental grid, (multiple, order, floor shape
    β, all masked) per line, and each line's floor scale λ (NaN: no floor): the floor around
    the line without the ``avoid`` bins is fitted by :func:`weibull_floor`, shaft bins count
    z = 1. The two bins of every line at every grid fundamental are read at once from the
    lines' normalised bins laid end to end (issue 16: one gather instead of a dozen small
    array operations per line). λ and β are what :func:`_carrier_bound` needs to compare two
    lines in amplitude."""
    zs, zms, betas, lams = [], [], [], []
    for k in range(len(specs)):
        i_lo, i_hi, r_lo, r_hi = geo.i_lo[k], geo.i_hi[k], geo.r_lo[k], geo.r_hi[k]
        # the floor region without the line's own search range and the avoided bins (slices:
        # O(region), not O(n))
        region = amplitude[r_lo : r_hi + 1]
        keep = ~avoid[r_lo : r_hi + 1]
        own = slice(max(i_lo - r_lo, 0), max(i_hi + 1 - r_lo, 0))
        keep[own] = False
        floor_vals = region[keep]
        if floor_vals.size < 16:
            sel = np.ones(region.size, dtype=bool)
            sel[own] = False
            floor_vals = region[sel]
        lam, beta = weibull_floor(floor_vals, cfg.beta_max)
        seg = amplitude[i_lo : i_hi + 2]
        z = np.ones(seg.size) if not (lam > 0) else (seg / lam) ** beta
        zm = shaft[i_lo : i_hi + 2]
        zs.append(np.where(zm, 1.0, z))
        zms.append(zm)
        betas.append(beta)
        lams.append(lam if lam > 0 else float("nan"))
    at = geo.j + geo.offset[:, None]
    all_masked = np.concatenate(zms)[at].all(axis=1)
    metas = [(s[0], s[1], b, bool(m)) for s, b, m in zip(specs, betas, all_masked, strict=True)]
    if len({z.dtype for z in zs}) == 1:
        z_all = np.concatenate(zs)
        return list(z_all[at] + z_all[at + 1]), metas, lams
    # lines of different precision (a float32 SES, a line without a floor): each its own
    return [z[j] + z[j + 1] for z, j in zip(zs, geo.j, strict=True)], metas, lams


def _carrier_bound(
    contrib: list[np.ndarray],
    metas: list[tuple[float, int, float, bool]],
    lams: list[float],
    geo: _Lines,
    amplitude: np.ndarray,
    shaft: np.ndarray,
    noise_p: float | None,
    ib: int,
    grid_f0: float = 0.0,
    mod: float = 0.0,
) -> list[float]:
    """Each line's normalised power at grid fundamental ``ib``, a sideband's bounded by its
    carrier's (``noise_p`` None: no bound; :func:`bound_lines`). Read at ``ib`` only: the
    fundamental is chosen on the unbounded sum, so the bound changes no other grid point's
    use."""
    out = np.array([float(c[ib]) for c in contrib])
    if noise_p is None or not out.size:  # JointConfig.sideband_bound off: as measured
        return [float(v) for v in out]
    at = (np.array(geo.i_lo) + geo.j[:, ib])[:, None] + (0, 1)  # (lines, 2)
    lines = [(m, o) for m, o, _, _ in metas]
    beta = np.array([m[2] for m in metas], dtype=float)
    f0 = float(grid_f0)
    got = bound_lines(out, lines, amplitude[at], ~shaft[at], np.array(lams), beta, f0, mod, noise_p)
    return [float(v) for v in got]


def bound_lines(
    power: np.ndarray,
    lines: list[tuple[float, int]],
    a2: np.ndarray,
    live2: np.ndarray,
    lams: np.ndarray,
    betas: np.ndarray,
    f0: np.ndarray | float,
    mod: float,
    noise_p: float,
) -> np.ndarray:
    """A family's line powers with every sideband bounded by its carrier harmonic: the one
    rule of the joint test (:func:`_carrier_bound`) and of the targeted band's rating
    (:func:`bearingdiag.diagnose.targeted._rate`), on arrays of any shape (L, ...).

    Parameters
    ----------
    power : ndarray (L, ...)
        The L lines' normalised powers at the fundamental ``f0`` (one per cell in the rating).
    lines : list of (multiple, order)
        The L lines (:func:`~bearingdiag.diagnose.joint.family_lines`).
    a2, live2 : ndarray (L, ..., 2)
        Each line's two SES bins: amplitudes, and not shaft bins.
    lams, betas : ndarray (L, ...)
        Each line's Weibull floor.
    f0 : float or ndarray (...)
        The fundamental the lines are read at.
    mod : float
        The sideband spacing.
    noise_p : float
        Probability that a line's noise amplitude exceeds its allowance √g, g the
        (1 − ``noise_p``) quantile of Gamma(2, 1).

    Returns
    -------
    ndarray (L, ...)

    Notes
    -----
    A defect's impact train p(t) (lines P_k at k·f) is amplitude-modulated by a periodic,
    **non-negative** weight q(t) — the load zone, the transmission path; the squared envelope
    is an energy — so the SES line at k·f + m·f_mod is P_k·Q_m, and |Q_m| ≤ Q_0 for any
    q ≥ 0 (|∫q·e^(−iωt)dt| ≤ ∫q dt): a sideband is never stronger than its own carrier
    harmonic (Randall & Antoni, MSSP 25 (2011) 485, §2.1–2.2: the load-zone modulation of an
    inner race and of a rolling element; McFadden & Smith, JSV 96 (1984) 69). Jitter smears
    a carrier and its sidebands alike (the line at k·f + m·f_mod carries harmonic k's phase).
    Measured, each of the two amplitudes carries the floor's noise: √z_sb ≤ √z_c + |n_c| +
    |n_sb|, and a line's noise amplitude over its two bins exceeds √g with probability
    ``noise_p``. So a sideband counts at most (√z_c + 2√g)²: power beyond it is another
    line, not the family's — in CWRU outer-race records the rotating-load comb k·BPFO ±
    m·f_s, one of whose members lies on a ball family's 2·BSF ± FTF. The bound is
    min(z_sb, ·), stochastically smaller than z_sb, so the Gamma null of the sum stays
    conservative. Where the carrier's bins are shaft bins (z = 1, no evidence) or the carrier
    is not read (beyond the SES), its power is unknown and the sideband is kept as it is.
    (The comparison is of normalised powers z = (a/λ)^β, each line in its own floor: exact
    only for equal floors with β = 2; review22 finding 4, docs/methods.md §6.)
    """
    out = np.array(power, dtype=float)
    index = {ln: i for i, ln in enumerate(lines)}
    pairs = [(i, index[(m, 0)]) for i, (m, o) in enumerate(lines) if o and (m, 0) in index]
    if not pairs:
        return out
    sb, car = (np.array(v) for v in zip(*pairs, strict=True))
    cap = (np.sqrt(out[car]) + 2.0 * math.sqrt(gamma_isf(noise_p, 2))) ** 2
    known = live2[car].all(axis=-1)  # the carrier's bins are evidence (not shaft bins)
    out[sb] = np.where(known, np.minimum(out[sb], cap), out[sb])
    return out
