"""The levels of Antoni's fast kurtogram tree (:mod:`bearingdiag.dsp.kurtogram`) in the
frequency domain: each node's spectrum is its parent's times a filter's response, folded for
the decimation, and its kurtosis that of the node's inverse FFT.

J. Antoni, "Fast computation of the kurtogram for the detection of transient faults", MSSP 21
(2007) 108-124; algorithm of Antoni's ``Fast_kurtogram.m`` (rev. 12-2014).
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from bearingdiag.dsp._fft import ifft_rows
from bearingdiag.dsp._kurtogram_filters import _Responses


def _kurt_rows(c: np.ndarray, opt: str, floor: float, *, inplace: bool = False) -> np.ndarray:
    """Antoni's ``kurt`` of each row of ``c`` (complex: −2, real: −3; 'kurt1': −1.27/−1.57).

    With ``inplace`` the rows of ``c`` (a view the caller owns) are mean-removed in place. Rows
    in single precision (complex64) have their moments summed in double. A row whose mean
    power (E|c|², 'kurt2'; E|c|, 'kurt1') is not above ``floor`` is given 0.
    """
    mu = np.mean(c, axis=-1, keepdims=True)
    if inplace:
        c -= mu
    else:
        c = c - mu
    if c.dtype == np.complex64:  # single precision: pairwise float32 sums (error ~1e-7)
        return _kurt_of_moduli(np.abs(c), opt, floor)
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
    else:
        e = np.sum(np.sqrt(p), axis=-1) / n
        m = np.sum(p, axis=-1) / n
        off = off1
    with np.errstate(divide="ignore", invalid="ignore"):
        k = m / (e * e) - off
    return np.where(e > floor, k, 0.0)


#: below this many rows an inverse transform of single-precision node spectra is taken by
#: halves (:func:`_by_halves`): pocketfft transforms 4 rows at once in its vector registers,
#: so 2 rows of 129 600 points took 2.8 ms and 4 rows of 64 800 1.5 ms (session 25; the tree's
#: level 0: its binary split's 2 rows and its ternary split's 3)
_HALVES_BELOW = 4


def _halves_apply(rows: np.ndarray) -> bool:
    """Whether the inverse transforms of ``rows`` are taken by halves (:func:`_by_halves`)."""
    return (
        rows.dtype == np.complex64
        and rows.shape[0] < _HALVES_BELOW
        and rows.shape[-1] % 2 == 0
        and rows.shape[-1] >= 2**12
    )


#: the twiddles of :func:`_half_twiddles` are products of two tables of this many entries
_TWIDDLE_B = 256


def _half_twiddles(m: int) -> np.ndarray:
    """e^{2πik/m} for k < m/2 in single precision, as the products e^{2πi·aB/m}·e^{2πi·b/m}
    (k = aB + b, B = :data:`_TWIDDLE_B`) of two short tables in double (~0.1 ms for m/2 of
    6·10⁴, against 1.5 ms for one exponential per k; equal after the rounding to complex64 but
    for ~1e-16 on the components nearest 0). Computed per call: kept beside the tree (an
    lru_cache), these arrays split the heap where its temporaries went, and each analysis
    then touched ~3 000 pages afresh (docs/architecture.md)."""
    h = m // 2
    a = -(-h // _TWIDDLE_B)
    coarse = np.exp(2j * np.pi * (np.arange(a) * _TWIDDLE_B) / m)
    fine = np.exp(2j * np.pi * np.arange(_TWIDDLE_B) / m)
    return np.multiply.outer(coarse, fine).astype(np.complex64).ravel()[:h]


def _by_halves(rows: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
    """The spectra whose inverse transforms are the even and the odd samples of those of
    ``rows`` (m points each, m even): row i's become rows 2i (samples 0, 2, 4, …) and 2i + 1
    (samples 1, 3, …) of m/2 points, both ×2 (decimation in frequency, Brigham 1988 §8.2:
    X[k] + X[k + m/2] and (X[k] − X[k + m/2])·e^{2πik/m}). ``out``: an array of ``rows``'
    size to write them in (``rows`` itself: in place), else a new one."""
    n_rows, m = rows.shape
    h = m // 2
    b = np.empty((2 * n_rows, h), dtype=rows.dtype) if out is None else out.reshape(2 * n_rows, h)
    w = _half_twiddles(m)
    tmp = np.empty(h, dtype=rows.dtype)
    for i in range(n_rows):
        lo, hi = rows[i, :h], rows[i, h:]
        np.subtract(lo, hi, out=tmp)
        np.add(lo, hi, out=b[2 * i])  # in place: b[2i] is lo, read before it is written
        np.multiply(tmp, w, out=b[2 * i + 1])
    return b


def _kurt_halves(ev: np.ndarray, od: np.ndarray, opt: str, floor: float) -> np.ndarray:
    """Antoni's ``kurt`` (complex, as :func:`_kurt_rows`) of each node whose samples, ×2, are
    the rows of ``ev`` and ``od`` together (:func:`_by_halves`; its first samples already
    dropped from both); the rows are mean-removed in place. The moments are those of the
    node's samples in another order: the same statistic, summed in another order (float32
    rounding). Its temporaries are those of :func:`_kurt_rows` on the node's samples (their
    sizes and order decide which pages an analysis touches afresh: docs/architecture.md)."""
    le = ev.shape[-1]
    n = le + od.shape[-1]
    mu = (np.sum(ev, axis=-1).astype(np.complex128) + np.sum(od, axis=-1)) / n
    mu = mu.astype(ev.dtype)[:, None]
    ev -= mu
    od -= mu
    a = np.empty((ev.shape[0], n), dtype=np.float32)
    np.abs(ev, out=a[:, :le])
    np.abs(od, out=a[:, le:])
    # the samples are ×2: their mean power (kurt2) ×4, their mean modulus (kurt1) ×2
    return _kurt_of_moduli(a, opt, floor * (4.0 if opt == "kurt2" else 2.0))


def _kurt_of_moduli(a: np.ndarray, opt: str, floor: float) -> np.ndarray:
    """Antoni's complex ``kurt`` of each row from its samples' moduli ``a`` (float32, the mean
    removed; overwritten): pairwise float32 sums, divided in double; 0 where the mean power
    (kurt2: E|c|²; kurt1: E|c|) is not above ``floor``."""
    p = a * a
    n = p.shape[-1]
    if opt == "kurt2":
        e = np.sum(p, axis=-1).astype(np.float64) / n
        np.multiply(p, p, out=a)
        m = np.sum(a, axis=-1).astype(np.float64) / n
    else:
        e = np.sum(a, axis=-1).astype(np.float64) / n
        m = np.sum(p, axis=-1).astype(np.float64) / n
    off = 2.0 if opt == "kurt2" else 1.27
    with np.errstate(divide="ignore", invalid="ignore"):
        k = m / (e * e) - off
    return np.where(e > floor, k, 0.0)


def _full_from_half(half: np.ndarray, n: int, dtype=np.complex128) -> np.ndarray:
    """Full DFT (length n, last axis) of real rows from their rfft ``half``, in ``dtype``
    (complex64: each bin rounded as ``astype`` rounds it; the conjugate of a rounded bin is
    the rounded conjugate)."""
    full = np.empty((*half.shape[:-1], n), dtype=dtype)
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
    level's arrays are kept, from level ``_LF_FROM`` on.

    In single precision (complex64, :attr:`unit`) :meth:`rows` gives the responses without
    their constant factor C·scale (|C| = 1, scale ½ for the binary split and ⅓ for the
    ternary one): the kurtosis of a node is that of any multiple of its signal, so the tree
    carries its spectra without those factors and compares the node's power with the floor
    scaled by them (:func:`_unit_floor`). Level 0's responses are then views of the
    prototypes' spectra (:meth:`_Responses.full32`) and no level's are multiplied out: the
    products with C·scale were 4.4 ms of the raw kurtogram's 37 (session 23); the map moves
    by float32 rounding."""

    _KINDS: ClassVar[dict[str, tuple[tuple[str, ...], float]]] = {
        "binary": (("h", "g"), 0.5),
        "ternary": (("h1", "h2", "h3"), 1 / 3),
    }

    def __init__(self, resp: _Responses, dtype) -> None:
        self._resp, self._dtype = resp, dtype
        self._cur: dict[str, tuple[int, np.ndarray]] = {}
        self._ucur: dict[str, tuple[int, list[np.ndarray]]] = {}
        #: the responses of :meth:`rows` are without their factor C·scale
        self.unit = np.dtype(dtype) == np.complex64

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
        """Level k's responses as q parts of n/2^k/q bins per filter, for :func:`_fold`: with
        :attr:`unit` without their factor C·scale (:meth:`_unit_rows`), else views of
        :meth:`get`."""
        names, _ = self._KINDS[kind]
        if self.unit:
            return self._unit_rows(kind, names, k, q)
        r = self.get(kind, k)
        return r.reshape(len(names), q, r.shape[1] // q)

    def _unit_rows(self, kind: str, names: tuple[str, ...], k: int, q: int) -> list:
        """Per filter its q parts of level k's responses without C·scale: at level 0 views of
        the prototypes' spectra (a part that wraps past bin n − 1 copied), from level 1 on
        one contiguous array per filter, level k + 1's every other bin of level k's."""
        full = self._resp.full32()
        n = self._resp.n
        if k == 0:
            m = n // q
            out = []
            for name in names:
                row, shift, _ = self._resp.unit(name)
                p_row = full[row]
                parts = []
                for p in range(q):
                    a = (p * m - shift) % n
                    wraps = a + m > n
                    parts.append(np.concatenate((p_row[a:], p_row[: a + m - n])) if wraps
                                 else p_row[a : a + m])  # fmt: skip
                out.append(parts)
            return out
        cur = self._ucur.pop(kind, None)
        if cur is None or cur[0] > k:
            arrs = [self._unit_level(full[self._resp.unit(nm)[0]], nm, k) for nm in names]
        else:
            kk, arrs = cur
            while kk < k:
                arrs = [np.ascontiguousarray(a[::2]) for a in arrs]
                kk += 1
        self._ucur[kind] = (k, arrs)
        return [a.reshape(q, a.size // q) for a in arrs]

    def _unit_level(self, p_row: np.ndarray, name: str, k: int) -> np.ndarray:
        """P_row[(2^k·l − shift) mod n] for the n/2^k bins l of level k (two strided runs)."""
        _, shift, _ = self._resp.unit(name)
        n, step = self._resp.n, 2**k
        cnt = n // step
        l_wrap = min(-(-shift // step), cnt)
        out = np.empty(cnt, dtype=np.complex64)
        out[:l_wrap] = p_row[n - shift :: step][:l_wrap]
        out[l_wrap:] = p_row[step * l_wrap - shift :: step][: cnt - l_wrap]
        return out


def _unit_floor(floor: float, opt: str, lf: _LevelFilters | None, mag: float) -> float:
    """The floor of a node's mean power (kurt2: E|c|²; kurt1: E|c|) for spectra carried
    without the factors of magnitude ``mag`` (:class:`_LevelFilters`'s :attr:`unit`), or
    ``floor`` itself."""
    if lf is None or not lf.unit:
        return floor
    return floor / (mag * mag) if opt == "kurt2" else floor / mag


_STACK_MAX = 2**20  # above this many samples per level, the memory-lean (chunked) path
_CHUNK = 2**18  # complex elements per chunk in the memory-lean path
#: single precision (:func:`bearingdiag.dsp.kurtogram_select.kurtogram_select`) only for trees
#: of at least this many samples and at most ``_STACK_MAX``: below 2^14 the gain is small
#: (from 2^14 on ~30 %: 16 896 samples 5.1 → 3.5 ms, 32 256 samples 9.0 → 6.6 ms; session
#: 23, when the low band's tree of 32 400 samples went single)
_SINGLE_MIN = 2**14


def _kurt_spectra(rows: np.ndarray, drop: int, opt: str, floor: float, workers) -> np.ndarray:
    """Kurtosis of the time signals of the spectra ``rows``, a few rows per inverse FFT."""
    n_rows, m = rows.shape
    per = max(1, (2 * _CHUNK) // m)
    out = np.empty(n_rows)
    for i in range(0, n_rows, per):
        c = ifft_rows(rows[i : i + per], workers)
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
    multiply-adds, about twice as fast, one filter at a time (``r[f][p]``: filter f's part p,
    :meth:`_LevelFilters.rows`)."""
    if s3.dtype == np.complex128:
        return np.einsum("ipm,fpm->ifm", s3, r)
    nodes, q, m = s3.shape
    out = np.empty((nodes, len(r), m), dtype=s3.dtype)
    tmp = np.empty((nodes, m), dtype=s3.dtype)
    for f in range(len(r)):
        rf = r[f]  # (q, m), or q arrays of m
        np.multiply(s3[:, 0], rf[0], out=out[:, f])
        for p in range(1, q):
            np.multiply(s3[:, p], rf[p], out=tmp)
            out[:, f] += tmp
        del rf
    return out


def _detail_phase(d: np.ndarray) -> None:
    """The detail's (−1)^(m+1) on the spectra ``d`` (rows, in place): a circular shift by half
    the band, ⌊m/2⌋ bins, and a sign flip, through a copy of the ⌈m/2⌉ bins moved up (the
    other ⌊m/2⌋ move down into the space they leave: source and target do not overlap)."""
    m = d.shape[-1]
    h2 = m // 2
    up = d[:, : m - h2].copy()
    np.negative(d[:, m - h2 :], out=d[:, :h2])
    np.negative(up, out=d[:, h2:])


def _binary_level(
    spec,
    resp: _Responses,
    k: int,
    opt: str,
    floor: float,
    workers,
    lf: _LevelFilters | None = None,
):
    """Split every node of level k in two: children spectra and their kurtosis; ``lf``: the
    level responses of the tree being computed (:class:`_LevelFilters`)."""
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
    per = max(1, _CHUNK // m)
    for i in range(0, nodes, per):
        _detail_phase(ad[i : i + per, 1, :])
    spec_next = ad.reshape(2 * nodes, m)
    if not lean:
        floor = _unit_floor(floor, opt, lf, 0.5 ** (k + 1))
        if _halves_apply(spec_next) and workers in (None, 1):
            # level 0's two nodes by halves (four rows; the spectra are kept for level 1):
            # each node's first 16 (approximation) or 15 (detail) samples are its first 8
            # even ones and 8 or 7 odd ones
            # (transformed in place: no array beside them that the direct way had not)
            c = ifft_rows(_by_halves(spec_next), workers, in_place=True)
            c = c.reshape(nodes, 2, 2, m // 2)
            ka = _kurt_halves(c[:, 0, 0, 8:], c[:, 0, 1, 8:], opt, floor)
            kd = _kurt_halves(c[:, 1, 0, 8:], c[:, 1, 1, 7:], opt, floor)
        else:
            c = ifft_rows(spec_next, workers)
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
    lf: _LevelFilters | None = None,
):
    """Kurtosis of the ternary split (level k + 1.585) of every node of level k; ``lf`` as
    for :func:`_binary_level`."""
    nodes, nk = spec.shape
    m = nk // 3
    s3 = spec.reshape(nodes, 3, m)
    if nk * nodes <= _STACK_MAX:
        if lf is not None:
            r = lf.rows("ternary", k, 3)
        else:
            r = np.empty((3, nk), dtype=spec.dtype)
            for b, f in enumerate(("h1", "h2", "h3")):
                resp.get(f, k, 1 / 3, out=r[b])
        t = _fold(s3, r if lf is not None else r.reshape(3, 3, m))
        del r
        t = t.reshape(3 * nodes, m)
        floor = _unit_floor(floor, opt, lf, 0.5**k / 3)
        if _halves_apply(t) and workers in (None, 1):  # level 0's three nodes by halves
            c = ifft_rows(_by_halves(t, out=t), workers, overwrite=True)
            return _kurt_halves(c[0::2, 8:], c[1::2, 8:], opt, floor)
        c = ifft_rows(t, workers, overwrite=True)
        return _kurt_rows(c[:, 16:], opt, floor, inplace=True)
    kq = np.empty((nodes, 3))
    t = np.empty((nodes, m), dtype=np.complex128)
    for b, name in enumerate(("h1", "h2", "h3")):
        _fold_chunked(s3, resp, name, k, 1 / 3, t)
        kq[:, b] = _kurt_spectra(t, 16, opt, floor, workers)
    return kq.reshape(-1)
