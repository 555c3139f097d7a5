"""Antoni's fast kurtogram (1/3-binary filter-bank tree): its map and best cell; the levels of
the tree are computed in :mod:`bearingdiag.dsp._kurtogram_tree`, filtering along its selected
path in :mod:`bearingdiag.dsp.kurtogram_path`.

J. Antoni, "Fast computation of the kurtogram for the detection of transient faults", MSSP 21
(2007) 108-124; algorithm of Antoni's ``Fast_kurtogram.m`` (rev. 12-2014).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np
import scipy.fft as sfft

from bearingdiag.dsp import _kurtogram_tree as _tree
from bearingdiag.dsp import _validate as V
from bearingdiag.dsp._kurtogram_filters import (  # noqa: F401 (re-exported)
    FIR1_16,
    FIR1_24,
    _filters,
    _Responses,
    _responses,
)
from bearingdiag.dsp._kurtogram_tree import (
    _binary_level,
    _full_from_half,
    _kurt_rows,
    _LevelFilters,
    _ternary_level,
)
from bearingdiag.errors import ParameterError

LOG2_3_M1 = math.log2(3.0) - 1.0  # 0.585: offset of the ternary levels
MAX_DEFAULT_NLEVEL = 8
KURT_OPTIONS = ("kurt2", "kurt1")


@dataclass(frozen=True, eq=False)
class Kurtogram:
    """Fast-kurtogram map and its maximum.

    Attributes
    ----------
    kwav : ndarray, shape (2*nlevel, 3*2**nlevel)
        Kurtosis of the complex envelope of every band (negative values set to 0); row i is level
        ``levels[i]``, each band repeated over the columns it spans.
    levels : ndarray, shape (2*nlevel,)
        Level labels [0, 1, 1.585, 2, 2.585, ..., nlevel].
    freq_hz : ndarray, shape (3*2**nlevel,)
        Centre frequencies of the columns, fs*((0:3*2^L-1)/(3*2^(L+1)) + 1/(3*2^(L+2))).
    best_level, best_fc_hz, best_bw_hz, best_kurtosis : float
        The argmax: level λ, centre fc = (i + ½)·B_w and bandwidth B_w = fs·2^-(λ+1), and K there.
    nlevel : int
        Decomposition depth L.
    fs : float
        Sampling rate of the analysed signal (Hz).
    n_used : int
        Samples used: the record is cut at the end to 3·2^max(L,3)·m with m the largest
        11-smooth integer that fits, so that every node of the tree has an exact, FFT-friendly
        length (typically < 1 % of the record is dropped, at most 5 % for very short ones).
    """

    kwav: np.ndarray
    levels: np.ndarray
    freq_hz: np.ndarray
    best_level: float
    best_fc_hz: float
    best_bw_hz: float
    best_kurtosis: float
    nlevel: int
    fs: float
    n_used: int

    @property
    def best_band_hz(self) -> tuple[float, float]:
        """(fc − B_w/2, fc + B_w/2) of the selected band."""
        return (self.best_fc_hz - self.best_bw_hz / 2, self.best_fc_hz + self.best_bw_hz / 2)

    def level_row(self, level: float) -> np.ndarray:
        """Kurtosis per band at ``level`` (each band once, in frequency order)."""
        i = int(np.argmin(np.abs(self.levels - level)))
        nb = round(2.0 ** self.levels[i])
        return self.kwav[i, :: self.kwav.shape[1] // nb].copy()


def tree_length(n: int, nlevel: int) -> int:
    """The samples of an ``n``-sample record a kurtogram of depth ``nlevel`` reads: the largest
    multiple of its block (3·2^max(nlevel, 3), so that every node of the 1/3-binary tree
    divides it) whose count of blocks is 11-smooth (:func:`_smooth_below`); the length its
    filter tables are built for (Antoni, *MSSP* 21 (2007) 108–124, the tree's decimation)."""
    block = 3 * 2 ** max(int(nlevel), 3)
    return _smooth_below(n // block) * block


@lru_cache(maxsize=64)
def _smooth_below(m: int) -> int:
    """Largest 11-smooth integer <= m: every node length of the tree is then FFT-friendly.

    (A prime factor in the node length sends pocketfft to Bluestein's algorithm, ~10x slower.)
    The loss is below 2 % for m >= 1000 and 0.4 % on average. Cached: the search is a Python
    loop over every 11-smooth integer up to m (~0.5 ms for m ~ 10⁴, per tree), and an
    analysis' three trees recur with every record of the same length.
    """
    best = 1
    stack = [(1, 0)]
    primes = (2, 3, 5, 7, 11)
    while stack:
        v, i = stack.pop()
        best = max(best, v)
        for j in range(i, len(primes)):
            w = v * primes[j]
            if w <= m:
                stack.append((w, j))
    return best


def default_nlevel(n: int, fs: float, max_fault_hz: float | None = None) -> int:
    """Default kurtogram depth: min(floor(log2 N) − 7, level with B_w ≈ 3·max_fault_hz, 8).

    The level with B_w ≈ 3·f_max is the deepest integer λ with fs·2^-(λ+1) >= 3·f_max, so the
    finest band still holds the fault frequency with sidebands; never below 1.
    """
    lmax = math.floor(math.log2(n)) - 7
    if lmax < 1:
        raise ParameterError(
            f"x is too short for a kurtogram: {n} samples, need at least 256 "
            "(nlevel <= log2(N) − 7)"
        )
    lev = min(lmax, MAX_DEFAULT_NLEVEL)
    if max_fault_hz is not None:
        f = V.positive(max_fault_hz, "max_fault_hz")
        by_fault = math.floor(math.log2(fs / (3.0 * f)) - 1.0 + 1e-9)
        lev = min(lev, max(1, by_fault))
    return lev


def fast_kurtogram(
    x,
    fs: float,
    nlevel: int | None = None,
    *,
    max_fault_hz: float | None = None,
    opt: str = "kurt2",
    workers: int | None = 1,
) -> Kurtogram:
    """Antoni's fast kurtogram of ``x`` up to ``nlevel``.

    Parameters
    ----------
    x : array_like, shape (N,)
        Real signal.
    fs : float
        Sampling rate in Hz.
    nlevel : int, optional
        Depth L, 1 <= L <= log2(N) − 7 (Antoni's limit). Default :func:`default_nlevel`.
    max_fault_hz : float, optional
        Highest fault frequency of interest; limits the default depth so that B_w >= 3·f_max.
    opt : {"kurt2", "kurt1"}
        Antoni's kurtosis: 'kurt2' = E|c|⁴/(E|c|²)² − 2 (default), 'kurt1' the robust
        E|c|²/(E|c|)² − 1.27 variant.
    workers : int or None
        Threads for the batched inverse FFTs, as in :mod:`scipy.fft` (−1: all cores). Default 1:
        on two cores shared with other work the gain measured under 10 %, and batch runs
        parallelise over files instead. The result does not depend on it.

    Returns
    -------
    Kurtogram

    Notes
    -----
    Filters: h = fir1(16, 0.4)·e^{j2πn/8}, g its quasi-analytic high-pass mirror, h1 = fir1(24,
    0.267)·e^{j2πn/12}, h2, h3 = h1 shifted by fs/6 and fs/3. Binary split: filter with h or g,
    keep MATLAB samples 2, 4, ..., the detail multiplied by (−1)^n; ternary split: h1/h2/h3 and
    every third sample. Kurtosis after dropping the first 16 samples (15 on detail nodes).

    A node whose mean power is below eps times the record's is given K = 0 (Antoni's code uses
    an absolute eps, which would depend on the unit of x).

    This implementation evaluates the tree in the frequency domain: each node's spectrum is the
    parent's spectrum times the filter's DFT, folded for the decimation. That is circular rather
    than linear filtering, which differs from Antoni's ``filter`` only in the first 15 samples
    of each node (provably, for these filter lengths), exactly the ones his code discards; so the
    map equals the time-domain tree to rounding (tested), at a few FFTs' cost.

    References
    ----------
    J. Antoni, "Fast computation of the kurtogram for the detection of transient faults", MSSP
    21 (2007) 108-124; J. Antoni, R.B. Randall, MSSP 20 (2006) 308-331.
    """
    return _kurtogram(x, fs, nlevel, max_fault_hz, opt, workers, single=False)


def _kurtogram(x, fs, nlevel, max_fault_hz, opt, workers, *, single: bool) -> Kurtogram:
    """:func:`fast_kurtogram`, in single precision when ``single`` and the tree's size
    suits it (:data:`_tree._SINGLE_MIN` to :data:`_tree._STACK_MAX` samples): the record's
    rfft and every level in complex64, level 0's K in double (relative error of a cell's K
    below 1e-6 on cells holding more than a millionth of the record's power;
    dsp/kurtogram_select.py)."""
    fs = V.positive(fs, "fs")
    x = V.signal(x, min_len=256)
    opt = V.choice(opt, "opt", KURT_OPTIONS)
    n = x.size
    lmax = math.log2(n) - 7
    if nlevel is None:
        nlevel = default_nlevel(n, fs, max_fault_hz)
    else:
        if isinstance(nlevel, bool) or int(nlevel) != nlevel:
            raise ParameterError(f"nlevel must be an integer, got {nlevel!r}")
        nlevel = int(nlevel)
        if nlevel < 1 or nlevel > lmax:
            raise ParameterError(
                f"nlevel = {nlevel} out of range: need 1 <= nlevel <= log2(N) − 7 = {lmax:.2f} "
                f"for N = {n} samples"
            )
    big_l = nlevel
    n_used = tree_length(n, big_l)
    xs = x[:n_used] - np.mean(x[:n_used])
    p_rec = max(float(np.mean(xs * xs)), np.finfo(float).tiny)
    single = single and _tree._SINGLE_MIN <= n_used <= _tree._STACK_MAX
    resp = _responses(n_used, single)
    floor = np.finfo(float).eps * p_rec

    kd = [_kurt_rows(xs[None, :], opt, floor)]  # level 0: the raw (real) signal
    kq = []
    # (nodes, length): the full spectrum from the rfft, in single precision from the samples
    # rounded to float32 (a real transform in single precision takes half the time)
    half = sfft.rfft(xs.astype(np.float32) if single else xs, n_used, axis=-1)
    del xs
    spec = _full_from_half(half, n_used, np.complex64 if single else np.complex128)[None, :]
    del half
    lf = _LevelFilters(resp, spec.dtype)
    for k in range(big_l):
        if k <= big_l - 2:  # ternary split of the level-k nodes -> level k + 1.585
            kq.append(_ternary_level(spec, resp, k, opt, floor, workers, lf=lf))
        spec, kk = _binary_level(spec, resp, k, opt, floor, workers, lf=lf)
        kd.append(kk)
    del spec, lf

    ncol = 3 * 2**big_l
    kwav = np.zeros((2 * big_l, ncol))
    _fill_rows(kwav, kd, kq, big_l)
    kwav = np.where(np.isfinite(kwav) & (kwav > 0), kwav, 0.0)

    levels = np.empty(2 * big_l)
    levels[0] = 0.0
    lw = np.ravel(np.column_stack([np.arange(1, big_l + 1), np.arange(1, big_l + 1) + LOG2_3_M1]))
    levels[1:] = lw[: 2 * big_l - 1]
    freq = fs * (np.arange(ncol) / (3 * 2 ** (big_l + 1)) + 1.0 / (3 * 2 ** (big_l + 2)))
    kg = Kurtogram(
        kwav=kwav,
        levels=levels,
        freq_hz=freq,
        best_level=0.0,
        best_fc_hz=0.0,
        best_bw_hz=0.0,
        best_kurtosis=0.0,
        nlevel=big_l,
        fs=fs,
        n_used=n_used,
    )
    return _with_best(kg)


def _fill_rows(out: np.ndarray, kd: list, kq: list, big_l: int) -> None:
    """The map's rows from the binary (kd) and ternary (kq) levels, each cell repeated over
    the columns it spans."""
    ncol = out.shape[1]
    out[0] = kd[0][0]
    for i in range(1, big_l):
        out[2 * i - 1] = np.repeat(kd[i], ncol // kd[i].size)
        out[2 * i] = np.repeat(kq[i - 1], ncol // kq[i - 1].size)
    out[2 * big_l - 1] = np.repeat(kd[big_l], ncol // kd[big_l].size)


def _with_best(kg: Kurtogram) -> Kurtogram:
    """``kg`` with its best cell: MATLAB max_IJ, the first column holding the global maximum,
    then its first row."""
    kwav, big_l, fs = kg.kwav, kg.nlevel, kg.fs
    j = int(np.argmax(kwav.max(axis=0)))
    i = int(np.argmax(kwav[:, j]))
    lev = float(kg.levels[i])
    fi = j / 3 / 2 ** (big_l + 1) + 2.0 ** (-2 - lev)
    return replace(
        kg,
        best_level=lev,
        best_fc_hz=float(fs * fi),
        best_bw_hz=float(fs * 2.0 ** -(lev + 1)),
        best_kurtosis=float(kwav[i, j]),
    )


__all__ = [
    "Kurtogram",
    "default_nlevel",
    "fast_kurtogram",
    "tree_length",
]
