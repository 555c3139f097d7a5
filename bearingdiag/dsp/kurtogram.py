"""Antoni's fast kurtogram (1/3-binary filter-bank tree); filtering along its selected path is in
:mod:`bearingdiag.dsp.kurtogram_path`.

J. Antoni, "Fast computation of the kurtogram for the detection of transient faults", MSSP 21
(2007) 108-124; algorithm of Antoni's ``Fast_kurtogram.m`` (rev. 12-2014).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import lru_cache
from typing import ClassVar

import numpy as np
import scipy.fft as sfft

from bearingdiag.dsp import _validate as V
from bearingdiag.dsp._kurtogram_filters import (  # noqa: F401 (re-exported)
    FIR1_16,
    FIR1_24,
    _filters,
    _Responses,
    _responses,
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


def _kurt_rows(
    c: np.ndarray, opt: str, floor: float, *, inplace: bool = False, power: bool = False
):
    """Antoni's ``kurt`` of each row of ``c`` (complex: −2, real: −3; 'kurt1': −1.27/−1.57).

    With ``inplace`` the rows of ``c`` (a view the caller owns) are mean-removed in place. Rows
    in single precision (complex64) have their moments summed in double. With
    ``power`` the rows' mean power E|c|² is returned too, as ``(k, e)``.
    """
    mu = np.mean(c, axis=-1, keepdims=True)
    if inplace:
        c -= mu
    else:
        c = c - mu
    if c.dtype == np.complex64:  # single precision: pairwise float32 sums (error ~1e-7)
        a = np.abs(c)
        p = a * a
        n = p.shape[-1]
        if opt == "kurt2":
            e = np.sum(p, axis=-1).astype(np.float64) / n
            np.multiply(p, p, out=a)
            m = np.sum(a, axis=-1).astype(np.float64) / n
            pw = e
        else:
            e = np.sum(a, axis=-1).astype(np.float64) / n
            m = pw = np.sum(p, axis=-1).astype(np.float64) / n
        off = 2.0 if opt == "kurt2" else 1.27
        with np.errstate(divide="ignore", invalid="ignore"):
            k = m / (e * e) - off
        k = np.where(e > floor, k, 0.0)
        return (k, pw) if power else k
    if np.iscomplexobj(c):
        v = c.view(np.float64) if c.flags.c_contiguous or c.strides[-1] == 16 else None
        if v is None:  # pragma: no cover - rows of our arrays are always unit-stride
            v = np.ascontiguousarray(c).view(np.float64)
        p = v[..., 0::2] ** 2
        p += v[..., 1::2] ** 2
        off2, off1 = 2.0, 1.27
    else:
        p = c * c
        off2, off1 = 3.0, 1.57
    n = p.shape[-1]
    if opt == "kurt2":
        e = np.sum(p, axis=-1) / n
        m = np.einsum("ij,ij->i", p, p) / n
        off = off2
        pw = e
    else:
        e = np.sum(np.sqrt(p), axis=-1) / n
        m = np.sum(p, axis=-1) / n
        off = off1
        pw = m
    with np.errstate(divide="ignore", invalid="ignore"):
        k = m / (e * e) - off
    k = np.where(e > floor, k, 0.0)
    return (k, pw) if power else k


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


def _full_spectrum_of_real(r: np.ndarray, n: int) -> np.ndarray:
    """Full DFT (length n, last axis) of real rows from their rfft."""
    return _full_from_half(sfft.rfft(r, n, axis=-1), n)


class _DoubleSpectrum:
    """The level-0 spectrum in double for the cells recomputed in double
    (:func:`bearingdiag.dsp.kurtogram_select._exact_cell`): kept as the rfft while the tree
    runs in single precision, the full (1, n) spectrum built on the first call and kept (the
    same numbers as :func:`_full_spectrum_of_real`; 2 bytes per sample less during the tree)."""

    def __init__(self, half: np.ndarray, n: int) -> None:
        self._half, self._n = half, n
        self._full: np.ndarray | None = None

    def __call__(self) -> np.ndarray:
        if self._full is None:
            self._full = _full_from_half(self._half, self._n)[None, :]
        return self._full


def _full_from_half(half: np.ndarray, n: int) -> np.ndarray:
    """Full DFT (length n, last axis) of real rows from their rfft ``half``."""
    full = np.empty((*half.shape[:-1], n), dtype=np.complex128)
    full[..., : half.shape[-1]] = half
    m = n - half.shape[-1]
    full[..., half.shape[-1] :] = np.conj(half[..., 1 : m + 1][..., ::-1])
    return full


#: the first level whose responses :class:`_LevelFilters` keeps (to derive the next one's)
_LF_FROM = 2


class _LevelFilters:
    """The filters' responses on the bins of each level of the tree, level after level.

    Bin l of level k sits at P[2^k·l − shift] (:meth:`_Responses.get`), so level k + 1's
    responses are level k's every other bin: each level's is a contiguous copy of a stride-2
    slice of the level before, rather than a gather with stride 2^k from the full spectrum
    (the same products, bit for bit, fetched in cache order; issue 16). Only the current
    level's arrays are kept, from level ``_LF_FROM`` on."""

    _KINDS: ClassVar[dict[str, tuple[tuple[str, ...], float]]] = {
        "binary": (("h", "g"), 0.5),
        "ternary": (("h1", "h2", "h3"), 1 / 3),
    }

    def __init__(self, resp: _Responses, dtype) -> None:
        self._resp, self._dtype = resp, dtype
        self._cur: dict[str, tuple[int, np.ndarray]] = {}

    def get(self, kind: str, k: int) -> np.ndarray:
        """The responses (rows: h, g or h1, h2, h3) on the n/2^k bins of level k."""
        names, scale = self._KINDS[kind]
        cur = self._cur.pop(kind, None)
        if cur is None or cur[0] > k or k <= _LF_FROM:
            # the first levels (strides 1 to 4) straight from the spectrum: the largest
            # arrays are not kept beside the tree's own
            r = np.empty((len(names), self._resp.n // 2**k), dtype=self._dtype)
            for b, name in enumerate(names):
                self._resp.get(name, k, scale, out=r[b])
        else:
            kk, r = cur
            while kk < k:
                r = np.ascontiguousarray(r[:, ::2])
                kk += 1
        if k >= _LF_FROM:
            self._cur[kind] = (k, r)
        return r

    def rows(self, kind: str, k: int, q: int):
        """Level k's responses as one (q, n/2^k/q) array per filter, for :func:`_fold`: at
        level 0 in single precision built one filter at a time (:class:`_LazyRows`: the
        largest responses are not all held at once), else views of :meth:`get`."""
        names, scale = self._KINDS[kind]
        if k == 0 and self._dtype == np.complex64:
            return _LazyRows(self._resp, names, scale, q, self._dtype)
        r = self.get(kind, k)
        return r.reshape(len(names), q, r.shape[1] // q)


class _LazyRows:
    """Level 0's response of each filter, as a (q, n/q) array built when indexed."""

    def __init__(self, resp: _Responses, names, scale: float, q: int, dtype) -> None:
        self._resp, self._names, self._scale, self._q, self._dtype = resp, names, scale, q, dtype

    def __len__(self) -> int:
        return len(self._names)

    def __getitem__(self, f: int) -> np.ndarray:
        n = self._resp.n
        row = self._resp.get(self._names[f], 0, self._scale, out=np.empty(n, self._dtype))
        return row.reshape(self._q, n // self._q)


_STACK_MAX = 2**20  # above this many samples per level, the memory-lean (chunked) path
_CHUNK = 2**18  # complex elements per chunk in the memory-lean path
#: single precision (:func:`bearingdiag.dsp.kurtogram_select.kurtogram_select`) only for trees
#: of at least this many samples (below, the gain is small) and at most ``_STACK_MAX``
_SINGLE_MIN = 2**15


def _kurt_spectra(rows: np.ndarray, drop: int, opt: str, floor: float, workers) -> np.ndarray:
    """Kurtosis of the time signals of the spectra ``rows``, a few rows per inverse FFT."""
    n_rows, m = rows.shape
    per = max(1, (2 * _CHUNK) // m)
    out = np.empty(n_rows)
    for i in range(0, n_rows, per):
        c = sfft.ifft(rows[i : i + per], axis=-1, workers=workers)
        out[i : i + per] = _kurt_rows(c[:, drop:], opt, floor, inplace=True)
    return out


def _fold_chunked(s3: np.ndarray, resp: _Responses, name: str, k: int, scale: float, out):
    """out = Σ_p s3[:, p, :]·R[p·m + l] (one filter's fold), responses built chunk by chunk."""
    nodes, q, m = s3.shape
    per = max(1, _CHUNK // nodes)
    for l0 in range(0, m, per):
        cnt = min(per, m - l0)
        dst = out[:, l0 : l0 + cnt]
        np.multiply(s3[:, 0, l0 : l0 + cnt], resp.get(name, k, scale, l0, cnt), out=dst)
        for p in range(1, q):
            dst += s3[:, p, l0 : l0 + cnt] * resp.get(name, k, scale, p * m + l0, cnt)


def _fold(s3: np.ndarray, r) -> np.ndarray:
    """out[i, f] = Σ_p s3[i, p]·r[f, p]: each filter's response times the parent spectrum,
    folded for the decimation. In double by ``einsum`` (the reference values); in single by
    multiply-adds, about twice as fast, one filter at a time (``r`` may then be
    :class:`_LazyRows`)."""
    if s3.dtype == np.complex128:
        return np.einsum("ipm,fpm->ifm", s3, r)
    nodes, q, m = s3.shape
    out = np.empty((nodes, len(r), m), dtype=s3.dtype)
    tmp = np.empty((nodes, m), dtype=s3.dtype)
    for f in range(len(r)):
        rf = r[f]  # (q, m); built here when ``r`` is a :class:`_LazyRows`
        np.multiply(s3[:, 0], rf[0], out=out[:, f])
        for p in range(1, q):
            np.multiply(s3[:, p], rf[p], out=tmp)
            out[:, f] += tmp
        del rf
    return out


def _binary_level(
    spec,
    resp: _Responses,
    k: int,
    opt: str,
    floor: float,
    workers,
    power: bool = False,
    lf: _LevelFilters | None = None,
):
    """Split every node of level k in two: children spectra and their kurtosis (and with
    ``power`` the children's mean power: only on the stacked path, in single precision);
    ``lf``: the level responses of the tree being computed (:class:`_LevelFilters`)."""
    nodes, nk = spec.shape
    m = nk // 2
    s3 = spec.reshape(nodes, 2, m)
    lean = nk * nodes > _STACK_MAX
    if not lean:
        if lf is not None:
            r = lf.rows("binary", k, 2)
        else:
            r = np.empty((2, nk), dtype=spec.dtype)
            resp.get("h", k, 0.5, out=r[0])
            resp.get("g", k, 0.5, out=r[1])
        ad = _fold(s3, r if lf is not None else r.reshape(2, 2, m))
        del r
    else:
        ad = np.empty((nodes, 2, m), dtype=np.complex128)
        for b, name in enumerate(("h", "g")):
            _fold_chunked(s3, resp, name, k, 0.5, ad[:, b, :])
    # detail · (−1)^(m+1): a shift by half its band and a sign flip
    h2 = m // 2
    per = max(1, _CHUNK // m)
    for i in range(0, nodes, per):
        dd = ad[i : i + per, 1, :].copy()
        np.negative(dd[:, m - h2 :], out=ad[i : i + per, 1, :h2])
        np.negative(dd[:, : m - h2], out=ad[i : i + per, 1, h2:])
    del dd
    spec_next = ad.reshape(2 * nodes, m)
    if power:
        c = sfft.ifft(spec_next, axis=-1, workers=workers)
        ka, ea = _kurt_rows(c[0::2, 16:], opt, floor, inplace=True, power=True)
        kd, ed = _kurt_rows(c[1::2, 15:], opt, floor, inplace=True, power=True)
        del c
        k_out = np.stack([ka, kd], axis=1).reshape(-1)
        return spec_next, k_out, np.stack([ea, ed], axis=1).reshape(-1)
    if not lean:
        c = sfft.ifft(spec_next, axis=-1, workers=workers)
        ka = _kurt_rows(c[0::2, 16:], opt, floor, inplace=True)
        kd = _kurt_rows(c[1::2, 15:], opt, floor, inplace=True)
        del c
    else:
        ka = _kurt_spectra(spec_next[0::2], 16, opt, floor, workers)
        kd = _kurt_spectra(spec_next[1::2], 15, opt, floor, workers)
    return spec_next, np.stack([ka, kd], axis=1).reshape(-1)


def _ternary_level(
    spec,
    resp: _Responses,
    k: int,
    opt: str,
    floor: float,
    workers,
    power: bool = False,
    lf: _LevelFilters | None = None,
):
    """Kurtosis of the ternary split (level k + 1.585) of every node of level k (and with
    ``power`` their mean power: only on the stacked path, in single precision); ``lf`` as
    for :func:`_binary_level`."""
    nodes, nk = spec.shape
    m = nk // 3
    s3 = spec.reshape(nodes, 3, m)
    if nk * nodes <= _STACK_MAX or power:
        if lf is not None:
            r = lf.rows("ternary", k, 3)
        else:
            r = np.empty((3, nk), dtype=spec.dtype)
            for b, f in enumerate(("h1", "h2", "h3")):
                resp.get(f, k, 1 / 3, out=r[b])
        t = _fold(s3, r if lf is not None else r.reshape(3, 3, m))
        del r
        c = sfft.ifft(t.reshape(3 * nodes, m), axis=-1, workers=workers, overwrite_x=True)
        return _kurt_rows(c[:, 16:], opt, floor, inplace=True, power=power)
    kq = np.empty((nodes, 3))
    t = np.empty((nodes, m), dtype=np.complex128)
    for b, name in enumerate(("h1", "h2", "h3")):
        _fold_chunked(s3, resp, name, k, 1 / 3, t)
        kq[:, b] = _kurt_spectra(t, 16, opt, floor, workers)
    return kq.reshape(-1)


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
    kg, _ = _kurtogram(x, fs, nlevel, max_fault_hz, opt, workers, single=False)
    return kg


def _kurtogram(x, fs, nlevel, max_fault_hz, opt, workers, *, single: bool):
    """:func:`fast_kurtogram`, in single precision when ``single`` and the tree's size
    suits it. Returns ``(kg, None)`` in double; in single ``(kg, (k_raw, power, ctx))``: the
    map without its best cell yet, the unclamped K and the power of every cell relative to
    the record's, and what :func:`bearingdiag.dsp.kurtogram_select._exact_cell` needs."""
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
    block = 3 * 2 ** max(big_l, 3)
    n_used = _smooth_below(n // block) * block
    xs = x[:n_used] - np.mean(x[:n_used])
    p_rec = max(float(np.mean(xs * xs)), np.finfo(float).tiny)
    floor = np.finfo(float).eps * p_rec
    resp = _responses(n_used)
    single = single and _SINGLE_MIN <= n_used <= _STACK_MAX

    kd = [_kurt_rows(xs[None, :], opt, floor)]  # level 0: the raw (real) signal
    kq = []
    half = sfft.rfft(xs, n_used, axis=-1)
    del xs
    spec = _full_from_half(half, n_used)[None, :]  # (nodes, length)
    ctx = None
    if single:
        ctx = (_DoubleSpectrum(half, n_used), resp, opt, floor, workers)
        spec = spec.astype(np.complex64)
        pd, pq = [np.ones(1)], []  # power of each cell relative to the record's
    lf = _LevelFilters(resp, spec.dtype)
    for k in range(big_l):
        if k <= big_l - 2:  # ternary split of the level-k nodes -> level k + 1.585
            kt = _ternary_level(spec, resp, k, opt, floor, workers, power=single, lf=lf)
            if single:
                kt, et = kt
                pq.append(et / p_rec)
            kq.append(kt)
        spec, kk, *ek = _binary_level(spec, resp, k, opt, floor, workers, power=single, lf=lf)
        if single:
            pd.append(ek[0] / p_rec)
        kd.append(kk)
    del spec, lf, half

    ncol = 3 * 2**big_l
    kwav = np.zeros((2 * big_l, ncol))
    _fill_rows(kwav, kd, kq, big_l)
    kwav = np.where(np.isfinite(kwav) & (kwav > 0), kwav, 0.0)
    extra = None
    if single:
        praw = np.zeros((2 * big_l, ncol))
        _fill_rows(praw, pd, pq, big_l)
        kraw = np.zeros((2 * big_l, ncol))
        _fill_rows(kraw, kd, kq, big_l)  # unclamped, for the error bounds
        extra = (kraw, praw, ctx)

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
    if not single:
        return _with_best(kg), None
    return kg, extra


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
]
