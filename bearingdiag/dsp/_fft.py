"""Real FFTs by a complex FFT of half the length, and fast lengths for single precision.

pocketfft's real transform has no radix-7 or radix-11 pass (a 485 100-point rfft: 10 ms
against 5.8 ms as a half-length complex one), and on long 5-smooth lengths too it is slower
than the complex one of half the length when only the first bins are wanted (486 000
points, 8 000 bins: rfft 4.6 ms, by half 3.7 ms in double, 4.5 against 2.3 in single;
session 21; the untangling of *every* bin costs more than that saves). An even-length real
sequence x is the complex sequence z[t] = x[2t] + i·x[2t+1] of half the
length (a view, no copy); one complex FFT of z and an O(K) untangling give the first K bins
of rfft(x), and the inverse way round, a K-bin spectrum's irfft (issue 16). The values equal
scipy's to rounding (the same transform, another factorisation). Odd and short lengths go to
``scipy.fft`` unchanged. When only a few bins are wanted (or given), the half-length complex
transform itself is taken as P interleaved parts of M/P points, transformed in one batched
call (pocketfft's vector registers hold 4 rows) and summed at the wanted bins only
(:func:`_fft_ends`, :func:`_ifft_ends`; decimation in time): the pre-whitened band's
envelope spectrum (486 000 points, 7 700 bins) 4.8 → 2.8 ms, the widest trend band's
400 950-point envelope 1.8 → 1.1 ms each way (session 24).

:func:`fast_len` is the length to pad a transform to: ``scipy.fft.next_fast_len`` (11-smooth)
in double; in single precision the smallest 5-smooth length, as pocketfft's complex64 passes
of radix 7 and 11 are 1.4–2.5× slower than a 5-smooth length a few per mille longer
(485 100 = 2²·3²·5²·7²·11 points: 7.7 ms, 486 000: 5.4 ms; 108 416: 2.0 ms, 109 350:
0.8 ms; session 21).

:func:`ifft_rows` is the inverse complex FFT of the fast kurtogram's node spectra
(:mod:`bearingdiag.dsp._kurtogram_tree`) by ``numpy.fft`` where numpy computes in the input's
precision (numpy ≥ 2): the same pocketfft code as ``scipy.fft`` (the values are equal bit for
bit, tests/test_perf_paths.py), with plans of its own. scipy's pocketfft keeps the plans of
its last 16 complex64 lengths, and an analysis transforms ~25 distinct ones (13 of them the
kurtogram trees' node lengths), so each analysis rebuilt every plan: 7.6 ms of twiddles per
analysis on 25 single transforms (session 23). The trees' lengths on numpy's side leave the
other 12 within scipy's 16.

Reference: E.O. Brigham, *The Fast Fourier Transform and its Applications* (1988), §9.3
(two real transforms from one complex one; a 2N-point real transform from an N-point complex
one).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import scipy.fft as sfft


def _by_half(m: int, keep: int | None = None) -> bool:
    """Whether an ``m``-point real FFT (``keep`` of its bins wanted, None: all) is faster as
    an m/2-point complex one: on lengths with factors 7 or 11, and on any long length of
    which an eighth of the bins at most is wanted (the untangling of all bins costs more than
    the transform saves; module docstring)."""
    if m < 1024 or m % 2:
        return False
    few = keep is not None and m >= 2**16 and 8 * keep <= m
    return few or sfft.next_fast_len(m, real=True) != m


def fast_len(n: int, dtype=np.complex128) -> int:
    """The length to pad an ``n``-point complex FFT in ``dtype`` to: the smallest 5-smooth
    length ≥ n in single precision (complex64), else ``scipy.fft.next_fast_len(n)``.

    Parameters
    ----------
    n : int
        Least length, ≥ 1.
    dtype : numpy dtype
        The transform's complex type.

    Returns
    -------
    int
        A length ≥ ``n``.
    """
    n = int(n)
    if np.dtype(dtype) != np.complex64 or n <= 16:
        return sfft.next_fast_len(n)
    return sfft.next_fast_len(n, real=True)  # pocketfft's real lengths: 5-smooth


#: numpy.fft computes complex64 in single precision from numpy 2.0 on (before: in double)
_NUMPY_SINGLE = int(np.__version__.split(".")[0]) >= 2


def ifft_rows(
    a: np.ndarray, workers: int | None = None, *, overwrite: bool = False, in_place: bool = False
) -> np.ndarray:
    """``scipy.fft.ifft(a, axis=-1, workers=workers)`` of complex rows (module docstring).

    Parameters
    ----------
    a : numpy.ndarray
        Complex spectra, one per row (complex64 or complex128).
    workers : int or None
        Threads, as for :mod:`scipy.fft`; more than one goes to ``scipy.fft``.
    overwrite : bool
        ``a`` may be overwritten (``scipy.fft``'s ``overwrite_x``; numpy does not use it).
    in_place : bool
        Where numpy transforms them, into ``a`` itself (C-contiguous), returned (the same
        values); elsewhere as ``overwrite``.

    Returns
    -------
    numpy.ndarray
        The inverse transforms of the rows, in ``a``'s precision, equal to scipy's.
    """
    if _NUMPY_SINGLE and (workers is None or workers == 1) and a.dtype in _NUMPY_TYPES:
        if in_place and a.flags.c_contiguous:
            return np.fft.ifft(a, axis=-1, out=a)
        return np.fft.ifft(a, axis=-1)
    overwrite = overwrite or in_place
    return sfft.ifft(a, axis=-1, workers=workers, overwrite_x=overwrite)


_NUMPY_TYPES = (np.dtype(np.complex64), np.dtype(np.complex128))


def rfft_head(x: np.ndarray, keep: int, *, overwrite: bool = False) -> np.ndarray:
    """The first ``keep`` bins of ``scipy.fft.rfft(x)`` (x real, 1-D).

    Parameters
    ----------
    x : numpy.ndarray
        Real samples (float64, or float32: then in single precision, complex64 bins).
    keep : int
        Bins wanted, 1 <= keep <= x.size // 2 + 1.
    overwrite : bool
        ``x`` may be overwritten (the half-length transform then runs in its memory: the
        same values, no array of the record's size beside it).

    Returns
    -------
    numpy.ndarray
        Complex bins 0..keep − 1, equal to ``rfft(x)[:keep]`` to rounding.
    """
    m = x.size
    keep = min(int(keep), m // 2 + 1)
    ctype = _COMPLEX.get(x.dtype)
    if not _by_half(m, keep) or ctype is None:
        return sfft.rfft(x, overwrite_x=overwrite)[:keep]
    half = m // 2
    z = np.ascontiguousarray(x).view(ctype)  # z[t] = x[2t] + i x[2t+1]
    if 4 * keep <= half:  # the bins 0..keep − 1 and half − keep + 1..half − 1 of fft(z)
        lo, top = _fft_ends(z, keep, overwrite)
        a = lo
        b = np.conj(np.concatenate((lo[:1], top[::-1])))
    else:
        zf = sfft.fft(z, overwrite_x=overwrite)
        k = np.arange(keep)
        a = zf[k % half]
        b = np.conj(zf[(half - k) % half])
    even = 0.5 * (a + b)  # the DFT of x[0::2]
    odd = -0.5j * (a - b)  # the DFT of x[1::2]
    return even + _twiddles(m, keep, ctype, False)[0] * odd


def irfft_head(head: np.ndarray, m: int) -> np.ndarray:
    """``scipy.fft.irfft(spec, n=m)`` of the spectrum whose first bins are ``head`` and whose
    other bins are 0.

    Parameters
    ----------
    head : numpy.ndarray
        Complex bins 0..K − 1 (the rest are zero), K <= m // 4; complex64 bins give the
        samples in single precision (float32).
    m : int
        Length of the real output.

    Returns
    -------
    numpy.ndarray
        The ``m`` real samples (float64, or float32 from complex64 bins), equal to scipy's
        irfft to rounding.
    """
    kk = head.size
    ctype = np.complex64 if head.dtype == np.complex64 else np.complex128
    if not _by_half(m) or 4 * kk > m:
        spec = np.zeros(m // 2 + 1, dtype=ctype)
        spec[:kk] = head
        return sfft.irfft(spec, n=m)
    half = m // 2
    h = head.astype(ctype)  # a copy: bin 0 is set below
    h[0] = h[0].real  # irfft reads bin 0 (and the Nyquist bin) as real
    tw, twj = _twiddles(m, kk, ctype, True)  # W^-k, k < K, and W^-(M − j), 0 < j < K
    # Z[k] = E[k] + i·O[k] with E[k] = (X[k] + X*[M − k])/2, O[k] = (X[k] − X*[M − k])·W^-k/2;
    # X is zero from bin K on, so only k < K (X[k]) and k > M − K (X*[M − k]) are non-zero
    lo = 0.5 * h * (1.0 + 1j * tw)
    top = (0.5 * np.conj(h[1:]) * (1.0 - 1j * twj))[::-1]  # bins M − K + 1 .. M − 1
    z = _ifft_ends(lo, top, half)
    return z.view(np.float32 if ctype is np.complex64 else np.float64)  # x[2t] = Re z[t] …


def _split(mm: int, keep: int) -> int | None:
    """The number P of interleaved parts an ``mm``-point complex FFT whose first and last
    ``keep`` bins only are wanted is taken as (:func:`_fft_ends`): a divisor of ``mm`` from
    4 to 16 leaving each part at least 4·``keep`` points, the first of :data:`_PARTS`; None
    for short transforms or when none fits (the whole transform then)."""
    if mm < _SPLIT_MIN:
        return None
    for p in _PARTS:
        if mm % p == 0 and 4 * keep * p <= mm:
            return p
    return None


#: the parts tried by :func:`_split`, the fastest first (pocketfft transforms 4 rows at a
#: time in its vector registers; session 24's timings of 54 675 to 243 000 points)
_PARTS = (8, 9, 6, 5, 10, 12, 4, 16)
#: below this many points the whole transform is as fast
_SPLIT_MIN = 2**15


def _fft_ends(z: np.ndarray, keep: int, overwrite: bool = False):
    """Bins 0..keep − 1 and M − keep + 1..M − 1 of ``scipy.fft.fft(z)`` (M = z.size), the
    rest not computed: Z[k] = Σ_p W_M^(pk)·Y_p[k mod Q] with Y_p the Q-point FFT of the p-th
    of P interleaved parts z[p::P] (M = PQ; decimation in time, Brigham §8), the P parts in
    one batched call and the sum by Horner's rule in W_M^k — fewer passes over the data than
    the M-point transform, the same bins to rounding (a few units of the last place)."""
    mm = z.size
    p = _split(mm, keep)
    if p is None:
        zf = sfft.fft(z, overwrite_x=overwrite)
        return zf[:keep], zf[mm - keep + 1 :]
    q = mm // p
    y = sfft.fft(z.reshape(q, p).T, axis=-1)  # (P, Q): y[r] is the FFT of z[r::P]
    ends = np.concatenate((y[:, :keep], y[:, q - keep + 1 :]), axis=1)
    del y
    w = _end_twiddles(mm, keep, ends.dtype.type, False)
    acc = ends[p - 1].copy()
    for r in range(p - 2, -1, -1):
        acc *= w
        acc += ends[r]
    return acc[:keep], acc[keep:]


def _ifft_ends(lo: np.ndarray, top: np.ndarray, mm: int) -> np.ndarray:
    """``scipy.fft.ifft`` of the ``mm``-point spectrum whose bins 0..K − 1 are ``lo``,
    M − K + 1..M − 1 ``top`` (K − 1 of them) and the others 0: z[p + Pt] = (1/P)·IFFT_Q(A_p)[t]
    with A_p[k mod Q] = Z[k]·W_M^(−pk) (the inverse of :func:`_fft_ends`: P batched Q-point
    transforms and one pass to interleave them), the same samples to rounding."""
    kk = lo.size
    p = _split(mm, kk)
    if p is None:
        zf = np.zeros(mm, dtype=lo.dtype)
        zf[:kk] = lo
        zf[mm - kk + 1 :] = top
        return sfft.ifft(zf, overwrite_x=True)
    q = mm // p
    w = _end_twiddles(mm, kk, lo.dtype.type, True)
    a = np.zeros((p, q), dtype=lo.dtype)
    a[0, :kk] = lo
    a[0, q - kk + 1 :] = top
    for r in range(1, p):
        np.multiply(a[r - 1, :kk], w[:kk], out=a[r, :kk])
        np.multiply(a[r - 1, q - kk + 1 :], w[kk:], out=a[r, q - kk + 1 :])
    b = sfft.ifft(a, axis=-1, overwrite_x=True)
    del a
    z = np.empty(mm, dtype=lo.dtype)
    np.multiply(b.T, lo.real.dtype.type(1.0 / p), out=z.reshape(q, p))
    return z


def _end_twiddles(mm: int, keep: int, ctype, inverse: bool) -> np.ndarray:
    """W_M^k (W_M^(−k) with ``inverse``), W_M = e^(−2πi/M), for k = 0..keep − 1 and
    M − keep + 1..M − 1, in ``ctype``; kept as :func:`_twiddles` keeps its own."""
    if keep > _TW_KEEP_MAX:
        return _end_twiddles_of(mm, keep, ctype, inverse)
    return _end_twiddles_kept(mm, keep, ctype, inverse)


def _end_twiddles_of(mm: int, keep: int, ctype, inverse: bool) -> np.ndarray:
    k = np.concatenate((np.arange(keep), np.arange(mm - keep + 1, mm)))
    sign = 1.0 if inverse else -1.0
    out = np.exp(sign * 2j * np.pi * k / mm).astype(ctype, copy=False)
    out.setflags(write=False)
    return out


_end_twiddles_kept = lru_cache(maxsize=16)(_end_twiddles_of)


#: twiddles of at most this many bins are kept (:func:`_twiddles`: ≤ 16 × 3 MB)
_TW_KEEP_MAX = 2**17


def _twiddles(m: int, kk: int, ctype, inverse: bool) -> tuple[np.ndarray, ...]:
    """The untangling's factors, W = e^(−2πi/m), in ``ctype``: (W^k,) for k < kk, or with
    ``inverse`` (W^-k, W^-(m/2 − j)) for k < kk and 0 < j < kk. The same numbers on every
    call (a complex exponential per bin took ~1 ms of an analysis' ten half-length
    transforms; issue 16): read-only, kept for the last 16 requests up to ``_TW_KEEP_MAX``
    bins, as an analysis' lengths recur with every record of its length."""
    if kk > _TW_KEEP_MAX:
        return _twiddles_of(m, kk, ctype, inverse)
    return _twiddles_kept(m, kk, ctype, inverse)


def _twiddles_of(m: int, kk: int, ctype, inverse: bool) -> tuple[np.ndarray, ...]:
    k = np.arange(kk)
    if inverse:
        j = np.arange(1, kk)
        out = (
            np.exp(2j * np.pi * k / m).astype(ctype, copy=False),
            np.exp(2j * np.pi * (m // 2 - j) / m).astype(ctype, copy=False),
        )
    else:
        out = (np.exp(-2j * np.pi * k / m).astype(ctype, copy=False),)
    for a in out:
        a.setflags(write=False)
    return out


_twiddles_kept = lru_cache(maxsize=16)(_twiddles_of)


#: the complex type whose view of a real array pairs its samples (dsp/_fft.py's trick)
_COMPLEX = {np.dtype(np.float64): np.complex128, np.dtype(np.float32): np.complex64}


__all__ = ["fast_len", "ifft_rows", "irfft_head", "rfft_head"]
