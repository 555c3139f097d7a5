"""dsp/_fft.py keeps the untangling's twiddle factors between calls (issue 16): a call that
finds them kept gives the bins of a call that computes them, bit for bit, and the bins are
the DFT's (a record whose every sample is one cosine has its line, and only it, there)."""

from __future__ import annotations

import numpy as np
import pytest

from bearingdiag.dsp import _fft


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_kept_twiddles_give_the_bins_of_fresh_ones(dtype):
    m, keep, line = 485_100, 5_000, 1_234  # 7- and 11-smooth: the half-length path
    t = np.arange(m)
    x = np.cos(2 * np.pi * line * t / m).astype(dtype)
    _fft._twiddles_kept.cache_clear()
    first = _fft.rfft_head(x, keep)  # computes the factors
    again = _fft.rfft_head(x, keep)  # finds them kept
    assert np.array_equal(first, again)
    # physics of the DFT: a cosine of `line` cycles is m/2 at bin `line`, ~0 elsewhere
    tol = 1e-6 * m if dtype == np.float32 else 1e-9 * m
    assert abs(first[line] - m / 2) < tol
    first[line] = 0.0
    assert np.abs(first).max() < tol
    # and back: the head's inverse is the cosine again (the inverse factors kept too)
    head = _fft.rfft_head(x, keep)
    back1, back2 = _fft.irfft_head(head, m), _fft.irfft_head(head, m)
    assert np.array_equal(back1, back2)
    np.testing.assert_allclose(back1, x, rtol=0, atol=1e-4 if dtype == np.float32 else 1e-9)


def test_kept_twiddles_are_read_only_and_bounded():
    _fft._twiddles_kept.cache_clear()
    (fwd,) = _fft._twiddles(2_310, 100, np.complex128, False)
    assert not fwd.flags.writeable
    assert fwd is _fft._twiddles(2_310, 100, np.complex128, False)[0]  # kept
    big = _fft._TW_KEEP_MAX + 1
    a = _fft._twiddles(4 * big, big, np.complex64, True)
    assert a[0] is not _fft._twiddles(4 * big, big, np.complex64, True)[0]  # not kept
    assert _fft._twiddles_kept.cache_info().currsize == 1


@pytest.mark.parametrize("mm,keep", [(243_000, 7_700), (200_475, 2_000), (54_675, 1_000)])
@pytest.mark.parametrize("ctype", [np.complex128, np.complex64])
def test_the_ends_of_a_transform_by_interleaved_parts_are_the_fft_bins(mm, keep, ctype):
    """dsp/_fft.py's _fft_ends (P interleaved parts, Horner's rule in W^k) gives the first
    and last bins of the M-point FFT, and _ifft_ends the inverse of a spectrum holding only
    those bins, to the transform's rounding (the split is taken on these lengths)."""
    import scipy.fft as sfft

    assert _fft._split(mm, keep) is not None
    rng = np.random.default_rng(mm)
    z = (rng.standard_normal(mm) + 1j * rng.standard_normal(mm)).astype(ctype)
    ref = sfft.fft(z.astype(np.complex128))
    lo, top = _fft._fft_ends(z, keep)
    tol = (1e-6 if ctype is np.complex64 else 1e-13) * np.abs(ref).max()
    assert lo.dtype == ctype and lo.shape == (keep,) and top.shape == (keep - 1,)
    np.testing.assert_allclose(lo, ref[:keep], rtol=0, atol=tol)
    np.testing.assert_allclose(top, ref[mm - keep + 1 :], rtol=0, atol=tol)
    spec = np.zeros(mm, dtype=np.complex128)
    spec[:keep], spec[mm - keep + 1 :] = ref[:keep], ref[mm - keep + 1 :]
    want = sfft.ifft(spec)
    back = _fft._ifft_ends(lo, top, mm)
    assert back.dtype == ctype
    eps = 2e-6 if ctype is np.complex64 else 1e-13  # the precision's rounding, a few ulp
    np.testing.assert_allclose(back, want, rtol=0, atol=eps * np.abs(want).max())
