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


#: The largest ratio of the amplitudes two lines of equal power show over their two straddling
#: bins: with the SES's rectangular window a line on a bin keeps all its power there, one
#: midway between two bins 2·sinc²(1/2) = 8/π² of it (the Hann window's ratio, √(1.44/1.25),
#: is smaller). A carrier midway between bins and its sideband on one differ by this much.
SCALLOP_AMPLITUDE = math.pi / (2.0 * math.sqrt(2.0))


#: fractions u of the two lines' joint noise budget given to the carrier (the allowance's
#: maximum over u is bounded on 64 intervals, :func:`noise_allowance`)
_U = np.linspace(0.0, 1.0, 65)


def noise_allowance(
    floor_c: tuple[np.ndarray, np.ndarray],
    floor_sb: tuple[np.ndarray, np.ndarray],
    noise_p: float,
    carrier_gain: np.ndarray | float = SCALLOP_AMPLITUDE,
) -> np.ndarray:
    """The amplitude ``carrier_gain``·N_c + N_sb that the noise of a carrier and of its
    sideband (N: the norm of a line's two noise bins, SES units) exceed together with
    probability at most ``noise_p``, under each line's own Weibull floor (λ, β ≤ 2).

    Under the fitted floor a bin's magnitude is λ·e^(1/β), e ~ Exp(1)
    (:func:`~bearingdiag.diagnose.joint_null.weibull_floor`), so a line's noise over its two
    bins has N = λ·(e₁^(2/β) + e₂^(2/β))^(1/2) ≤ λ·G^(1/β), G = e₁ + e₂ (x^q superadditive
    for q = 2/β ≥ 1; equality for β = 2). The two lines' four bins are independent, so
    G_c + G_sb ~ Gamma(4, 1), below its (1 − ``noise_p``) quantile g₄ but with probability
    ``noise_p``; there G_c ≤ u·g₄ and G_sb ≤ (1 − u)·g₄ for some u in [0, 1], and the
    allowance is the maximum over u of ``carrier_gain``·λ_c·(u·g₄)^(1/β_c) +
    λ_sb·((1 − u)·g₄)^(1/β_sb). Both terms are monotone in u, so on each of 64 intervals
    [u_i, u_i+1] the maximum is at most the carrier's term at u_i+1 plus the sideband's at
    u_i: the value returned bounds the maximum from above. Gaussian band noise and equal
    floors (β = 2, λ_c = λ_sb = λ): λ·√(g₄·(1 + ``carrier_gain``²)) = 4.74 λ at 1 %.

    Parameters
    ----------
    floor_c, floor_sb : (λ, β), arrays broadcastable to one shape (...)
    noise_p : float
    carrier_gain : float or ndarray (...)
        The factor on the carrier's amplitude (``SCALLOP_AMPLITUDE`` times the ``gain`` of
        :func:`bound_sideband`).

    Returns
    -------
    ndarray (...)
    """
    g4 = gamma_isf(noise_p, 4)
    (lam_c, beta_c), (lam_sb, beta_sb) = (
        tuple(np.asarray(v, dtype=float)[..., None] for v in f) for f in (floor_c, floor_sb)
    )
    with np.errstate(invalid="ignore", divide="ignore"):
        gain = np.asarray(carrier_gain, dtype=float)[..., None]
        n_c = gain * lam_c * (_U[1:] * g4) ** (1.0 / beta_c)
        n_sb = lam_sb * ((1.0 - _U[:-1]) * g4) ** (1.0 / beta_sb)
    return np.max(n_c + n_sb, axis=-1)


def bound_sideband(
    z_sb: np.ndarray,
    live_sb: np.ndarray,
    floor_sb: tuple[np.ndarray, np.ndarray],
    a_c: np.ndarray,
    floor_c: tuple[np.ndarray, np.ndarray],
    carrier_ok: np.ndarray,
    noise_p: float,
    gain: np.ndarray | float = 1.0,
) -> np.ndarray:
    """Sidebands' normalised powers bounded by their carriers', compared in amplitude: the one
    rule of the joint test (:func:`_carrier_bound`) and of the targeted band's rating
    (:func:`bearingdiag.diagnose.targeted._rate`), on arrays of any leading shape (...).

    Parameters
    ----------
    z_sb : ndarray (...)
        The sidebands' normalised powers (two bins, shaft bins counting 1 each).
    a_c : ndarray (..., 2)
        The SES amplitudes of the two bins each sideband's carrier is read at.
    live_sb : ndarray of bool (..., 2)
        The sideband's bins that are not shaft bins (a shaft bin counts 1 and is not bounded).
    floor_sb, floor_c : (λ, β), each broadcastable to (...)
        The Weibull floors the two lines are normalised by (λ NaN: no floor, no bound).
    carrier_ok : ndarray of bool (...)
        The carrier is evidence (neither of its bins a shaft bin).
    noise_p : float
        Probability that the two lines' noise exceeds its allowance (:func:`noise_allowance`).
    gain : float or ndarray (...)
        The largest ratio of the sideband's signal amplitude to the reference line's that the
        physics allows (1 for a sideband above its carrier; :func:`bound_lines`).

    Returns
    -------
    ndarray (...)
        min(z_sb, z_cap): z_cap the largest normalised power a line of the bound's amplitude
        has in the sideband's own floor.

    Notes
    -----
    |Q_m| ≤ Q_0 (:func:`_carrier_bound`) is on the lines' complex amplitudes L. A line's two
    bins hold between 8/π² and all of its power, so their amplitude R (the root of the two
    bins' summed squared magnitudes) satisfies R_sb,signal ≤ |L_sb| ≤ |L_c| ≤
    ``SCALLOP_AMPLITUDE``·R_c,signal. Measured, each is the signal's plus the floor's noise
    vector, R_c,signal ≤ R_c + N_c and R_sb ≤ R_sb,signal + N_sb (the triangle inequality),
    so R_sb ≤ cap = ``SCALLOP_AMPLITUDE``·R_c + (``SCALLOP_AMPLITUDE``·N_c + N_sb), the
    bracket below :func:`noise_allowance` but with probability ``noise_p``: a true modulated
    train's sideband is clipped with probability ≤ ``noise_p``, and then only by its noise's
    excess. In the sideband's floor (λ, β) an amplitude R over n live bins has normalised
    power Σ(a_i/λ)^β ≤ n^(1−β/2)·(R/λ)^β (equal bins; the power mean, β ≤ 2), so the
    sideband counts at most that at R = cap, plus 1 for each shaft bin. Each floor
    normalises its own line only, so the comparison is in the SES's units, whatever λ and β
    the two floors have; for equal Rayleigh floors (β = 2) it reads
    √z_sb ≤ 1.11·√z_c + 4.74 at ``noise_p`` = 0.01.
    """
    lam_sb, beta_sb = (np.asarray(v, dtype=float) for v in floor_sb)
    a_c = np.asarray(a_c, dtype=float)
    r_c = np.sqrt(np.sum(a_c * a_c, axis=-1))
    k = SCALLOP_AMPLITUDE * np.asarray(gain, dtype=float)
    cap = k * r_c + noise_allowance(floor_c, floor_sb, noise_p, carrier_gain=k)
    n_live = np.sum(live_sb, axis=-1)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        z_cap = (live_sb.shape[-1] - n_live) + n_live ** (1.0 - beta_sb / 2.0) * (
            cap / lam_sb
        ) ** beta_sb
        clip = carrier_ok & (n_live > 0) & (z_sb > z_cap)  # (NaN floors compare False)
    return np.where(clip, z_cap, z_sb)


def _carrier_bound(
    contrib: list[np.ndarray],
    metas: list[tuple[float, int, float, bool]],
    lams: list[float],
    geo: _Lines,
    amplitude: np.ndarray,
    shaft: np.ndarray,
    bound: tuple[float, bool] | None,
    ib: int,
    grid_f0: float = 0.0,
    mod: float = 0.0,
) -> list[float]:
    """Each line's normalised power at grid fundamental ``ib``, a sideband's bounded by its
    carrier's (:func:`bound_lines`; ``bound``: its noise probability and whether in
    amplitude, None: no bound). Read at ``ib`` only: the fundamental is chosen on the
    unbounded sum, so the bound changes no other grid point's use."""
    out = np.array([float(c[ib]) for c in contrib])
    if bound is None or not out.size:  # JointConfig.sideband_bound off: as measured
        return [float(v) for v in out]
    noise_p, by_amplitude = bound
    at = (np.array(geo.i_lo) + geo.j[:, ib])[:, None] + (0, 1)  # (lines, 2)
    lines = [(m, o) for m, o, _, _ in metas]
    beta = np.array([m[2] for m in metas], dtype=float)
    f0 = float(grid_f0)
    got = bound_lines(
        out, lines, amplitude[at], ~shaft[at], np.array(lams), beta, f0, mod, noise_p, by_amplitude
    )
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
    amplitude: bool = False,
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
        Probability that the noise of a sideband and its carrier exceeds their allowance.
    amplitude : bool
        ``JointConfig.sideband_bound_amplitude``: compare the two lines' amplitudes, each in
        its own floor (:func:`bound_sideband`); False: their normalised powers.

    Returns
    -------
    ndarray (L, ...)

    Notes
    -----
    **Default** (``amplitude`` False): a sideband counts at most (√z_c + 2√g)², z_c its
    carrier's normalised power and g the (1 − ``noise_p``) quantile of a line's null
    Gamma(2, 1) — each of the two lines' noise amplitude exceeds √g with probability
    ``noise_p``. This compares normalised powers z = (a/λ)^β, each line in its own floor: it
    is the physics below only where the two floors are equal and β = 2 (review22 finding 4:
    where the rule clips, the carrier's amplitude in the sideband's own normalisation is
    0.65–3.12 × the z_c it uses, 5–95 %). **Amplitude** (``amplitude`` True), the physics:
    The squared envelope of a train of impacts j at t_j, each of weight q(t_j) ≥ 0 (the load
    zone, the transmission path; q periodic at f_mod) and each ringing the structure with the
    same squared-envelope response h(t), is e(t) = [Σ_j q(t_j)·δ(t − t_j)] ∗ h(t): its SES line
    at α = k·f + m·f_mod is H(α)·P_k·Q_m, and |Q_m| ≤ Q_0 for any q ≥ 0
    (|∫q·e^(−iωt)dt| ≤ ∫q dt; Randall & Antoni, MSSP 25 (2011) 485, §2.1–2.2: the load-zone
    modulation of an inner race and of a rolling element; McFadden & Smith, JSV 96 (1984) 69).
    h is a sum of decaying exponentials (a mode's squared envelope e^(−2σt)), whose spectrum
    1/(2σ + 2πiα) falls with α, and no faster than 1/α: a sideband above its carrier is at
    most the carrier, one below it at most k·f/(k·f − |m|·f_mod) times the carrier (the
    ``gain`` of :func:`bound_sideband`). Jitter smears a carrier and its sidebands alike (the
    line at k·f + m·f_mod carries harmonic k's phase). The comparison is of the two lines'
    amplitudes in the SES's units, each line with its own floor and the two lines' noise
    allowed (:func:`bound_sideband`, :func:`noise_allowance`): normalised powers z = (a/λ)^β
    of two floors are not comparable (review22 finding 4). Power beyond the bound is another
    line, not the family's — in CWRU outer-race records the rotating-load comb k·BPFO ±
    m·f_s, one of whose members lies on a ball family's 2·BSF ± FTF. The bound only lowers a
    line's power, so the Gamma null of the sum stays conservative. Where the carrier's bins
    are shaft bins (z = 1, no evidence) or the carrier is not read (beyond the SES), its power
    is unknown and the sideband is kept as it is.
    """
    out = np.array(power, dtype=float)
    index = {ln: i for i, ln in enumerate(lines)}
    pairs = [(i, index[(m, 0)]) for i, (m, o) in enumerate(lines) if o and (m, 0) in index]
    if not pairs:
        return out
    sb, car = (np.array(v) for v in zip(*pairs, strict=True))
    if not amplitude:
        cap = (np.sqrt(out[car]) + 2.0 * math.sqrt(gamma_isf(noise_p, 2))) ** 2
        known = live2[car].all(axis=-1)  # the carrier's bins are evidence (not shaft bins)
        out[sb] = np.where(known, np.minimum(out[sb], cap), out[sb])
        return out
    mult = np.array([lines[i][0] for i in sb], dtype=float).reshape((-1,) + (1,) * np.ndim(f0))
    order = np.array([lines[i][1] for i in sb], dtype=float).reshape(mult.shape)
    carrier_hz = mult * np.asarray(f0, dtype=float)
    # below its carrier the squared envelope's response may lift a sideband by α_c/α_sb
    gain = np.where(order < 0, carrier_hz / np.maximum(carrier_hz + order * mod, 1e-300), 1.0)
    out[sb] = bound_sideband(
        out[sb], live2[sb], (lams[sb], betas[sb]), a2[car], (lams[car], betas[car]),
        live2[car].all(axis=-1), noise_p, gain,
    )  # fmt: skip
    return out
