"""The inputs and cells of the band stage's kurtogram trees (:mod:`~bearingdiag.diagnose.bands`):
the raw tree's input, which cells may be chosen, the tree's levels without computing it, the
Bonferroni z of its cells' maximum, and the length a band below the floor is resampled to."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from bearingdiag.diagnose.config import AnalysisConfig


def _above32(spec: np.ndarray, i_lo: int) -> np.ndarray:
    """``spec`` in single precision with its bins below ``i_lo`` zeroed, in one pass (a new
    array: ``spec`` is only read) — a kurtogram's input, whose map is single precision."""
    out = np.empty(spec.shape, dtype=np.complex64)
    out[:i_lo] = 0.0
    out[i_lo:] = spec[i_lo:]
    return out


def _raw_kurtogram_input(
    spec: np.ndarray, n: int, fs: float, f_hp: float, opts: AnalysisConfig
) -> np.ndarray:
    """The raw kurtogram's input: the record high-passed at ``f_hp`` (ideal FFT filter), at
    most ``kurtogram_max_samples`` long, after DRS when ``opts.drs``."""
    import scipy.fft as sfft

    n_k = min(n, opts.kurtogram_max_samples)
    i_hp = math.ceil(f_hp * n / fs)
    # the bins from i_hp on copied, the others zeroed: one pass, in single precision (the
    # kurtogram's map is computed in single precision, dsp/kurtogram_select.py: the input's
    # rounding, ~1e-7 of its rms, is below the map's own; a full-length irfft in complex64
    # takes half the time of one in complex128)
    xk = sfft.irfft(_above32(spec, i_hp), n=n, overwrite_x=True)
    if n_k < n:  # the start only: the rest is not kept while the kurtogram runs
        xk = xk[:n_k].copy()
    if opts.drs:
        from bearingdiag.dsp.whitening import discrete_random_separation

        xk = discrete_random_separation(xk, fs)
    return xk


def _cell_rule(fs_k: float, f_lo: float, f_hi: float | None) -> Any:
    """Which cells of a tree at ``fs_k`` may be chosen: ``eligible(level, i, n_bands)``.

    The record was high-passed at ``f_lo``: only cells at least half above it are eligible
    (below it there is nothing but rounding noise), and the part below it is cut off (above
    ``f_hi`` too, where given). Cells touching 0 or fs/2 (but the full band) are not eligible
    either: Antoni's filters are only quasi-analytic, a band at either edge of the spectrum
    mixes in its mirror image, its coefficients are partly real and its kurtosis is biased
    (+0.07–0.2 on white noise, 4–8 of its null σ), so it would win the kurtogram on noise
    alone."""
    top = fs_k / 2 if f_hi is None else f_hi

    def eligible(lv: float, i: int, nb: int) -> bool:
        bw = fs_k / 2 / nb
        if (nb > 1 or f_hi is not None) and i in (0, nb - 1):
            return False
        return min((i + 1) * bw, top) - max(i * bw, f_lo) >= 0.5 * bw

    return eligible


def _any_cell(levels: Any, eligible: Any) -> bool:
    """Whether a tree with these ``levels`` has a cell ``eligible`` (:func:`_cell_rule`)."""
    nbs = [(float(lv), round(2.0**lv)) for lv in levels]
    return any(eligible(lv, i, nb) for lv, nb in nbs for i in range(nb))


def _tree_levels(n_k: int, fs_k: float, depth: int | None, f_max: float) -> np.ndarray | None:
    """The levels of the fast kurtogram's tree of ``n_k`` samples (:func:`~bearingdiag.dsp.
    kurtogram.fast_kurtogram`: 0, 1, 1.585, 2, …, L with L the given ``depth`` or its default
    for the highest fault frequency ``f_max``), without computing it; None where the tree
    would refuse the record (too short)."""
    from bearingdiag.dsp.kurtogram import LOG2_3_M1, default_nlevel

    if n_k < 256:
        return None
    big_l = int(depth) if depth is not None else default_nlevel(n_k, fs_k, f_max)
    if not 1 <= big_l <= math.log2(n_k) - 7:
        return None
    lw = np.ravel(np.column_stack([np.arange(1, big_l + 1), np.arange(1, big_l + 1) + LOG2_3_M1]))
    return np.concatenate([[0.0], lw[: 2 * big_l - 1]])


def _z_bonferroni(m: int, alpha: float = 0.01) -> float:
    from scipy.special import ndtri

    return float(-ndtri(alpha / max(m, 1)))


def _fast_half(k: int) -> int:
    """The smallest i ≥ ``k`` whose 2·i is a fast FFT length (scipy's 5-smooth lengths): the
    Nyquist bin of a record resampled by the Fourier method at little cost."""
    import scipy.fft as sfft

    m = sfft.next_fast_len(2 * k, real=True)
    while m % 2:
        m = sfft.next_fast_len(m + 1, real=True)
    return m // 2
