"""Antoni's fixed filters of the fast kurtogram (:mod:`bearingdiag.dsp.kurtogram`) and their
responses on the bins of every level of the tree.

J. Antoni, "Fast computation of the kurtogram for the detection of transient faults", MSSP 21
(2007) 108-124; ``Fast_kurtogram.m`` (rev. 12-2014).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import scipy.fft as sfft

from bearingdiag._memory import freed_block, mapped_empty

# Antoni's fixed prototype low-passes, MATLAB fir1(16, 0.4) and fir1(24, 2/3·0.4)
# (= scipy.signal.firwin(17, 0.4) and firwin(25, 0.8/3)). Stored, not designed at run
# time, so the analysis path never imports scipy.signal (~0.4 s of CLI start-up);
# tests/test_dsp_kurtogram.py checks them against firwin.
FIR1_16 = np.array(
    [
        -0.0018725211670902768,
        0.0030766971316153824,
        0.010843204057061974,
        -5.6798812653624764e-18,
        -0.040902339055576796,
        -0.044692984361066966,
        0.08101173706022977,
        0.29237130872031336,
        0.4003297952290272,
        0.29237130872031336,
        0.08101173706022977,
        -0.04469298436106698,
        -0.040902339055576796,
        -5.679881265362473e-18,
        0.010843204057061974,
        0.0030766971316153855,
        -0.0018725211670902768,
    ]
)
FIR1_24 = np.array(
    [
        -0.0012472363526519772,
        0.0005755751499834905,
        0.003903930270500736,
        0.007222368706360845,
        0.005016563813651874,
        -0.007785027176542693,
        -0.027243955943037204,
        -0.036333294676528564,
        -0.012738872134641848,
        0.053959755023762934,
        0.14851850968010544,
        0.23282718978692224,
        0.26664898770422957,
        0.23282718978692227,
        0.14851850968010544,
        0.053959755023762934,
        -0.012738872134641853,
        -0.036333294676528585,
        -0.027243955943037204,
        -0.007785027176542697,
        0.00501656381365188,
        0.007222368706360845,
        0.0039039302705007376,
        0.0005755751499834908,
        -0.0012472363526519772,
    ]
)


@lru_cache(maxsize=1)
def _filters() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Antoni's quasi-analytic filters h, g (binary) and h1, h2, h3 (ternary)."""
    n_h = 16
    k = np.arange(n_h + 1)
    h = FIR1_16 * np.exp(2j * np.pi * k * 0.125)  # fir1(16, .4) = firwin(17, .4)
    n = np.arange(2, n_h + 2)
    g = h[np.mod(1 - n, n_h)] * (-1.0) ** (1 - n)  # MATLAB h(1+mod(1-n,N)), 1-based
    n_t = (3 * n_h) // 2
    k = np.arange(n_t + 1)
    h1 = FIR1_24 * np.exp(2j * np.pi * k * 0.25 / 3)
    h2 = h1 * np.exp(2j * np.pi * k / 6)
    h3 = h1 * np.exp(2j * np.pi * k / 3)
    for a in (h, g, h1, h2, h3):
        a.setflags(write=False)
    return h, g, h1, h2, h3


# (prototype row, ν·24 (shift in units of n/24), constant)
_FILTER_SPEC = {
    "h": (0, 3, np.exp(2j * np.pi * 1 / 8)),
    "g": (1, 9, np.exp(1j * np.pi * 19 / 4) * np.exp(2j * np.pi * 3 / 8)),
    "h1": (2, 2, np.exp(2j * np.pi * 2 / 12)),
    "h2": (2, 6, np.exp(2j * np.pi * 2 * 3 / 12)),
    "h3": (2, 10, np.exp(2j * np.pi * 2 * 5 / 12)),
}


class _Responses:
    """DFTs of Antoni's filters, times their decimation phase, on the bins of any tree level.

    Each complex filter is a real prototype p modulated by e^{j2πνn} (times a constant C): h =
    lp·e^{j2πn/8}; g[i] = h[15 − i]·(−1)^(i+1) = e^{jπ·19/4}·lp[15 − i]·e^{j2π(3/8)i}; h1, h2,
    h3 = lp1·e^{j2πνn} with ν = 1/12, 3/12, 5/12. Keeping MATLAB sample s+1 of every q
    (s = q − 1) multiplies the spectrum by e^{j2πsl/n}, i.e. advances p by s samples. So on n
    bins F[l]·e^{j2πsl/n} = C·e^{j2πsν}·P_s[l − νn], and on the n/2^k bins of level k it is the
    same sequence taken every 2^k-th bin. Only the three prototypes' spectra P_s are stored:
    their half-spectra in double precision, or for a single-precision tree their full n bins
    in single precision (:meth:`full32`).
    """

    def __init__(self, n: int, single: bool = False):
        if n % 24:
            raise ValueError("n must be a multiple of 24")  # internal invariant
        self.n = n
        self._half: np.ndarray | None = None
        self._half32: np.ndarray | None = None
        self._full32: np.ndarray | None = None
        self._freed = False
        # the tables are kept (cached): in anonymous mappings made for them, without numpy's
        # huge-page advice, whose 2 MiB first-touch faults cost a first analysis up to ~20 ms
        # of system time per table on a virtual machine (_memory.mapped_empty; issue 16). A
        # single-precision tree (``single``) reads only :meth:`full32`, made here from the
        # transforms themselves: the complex128 half-spectra (6.2 MB on the 10 s, 50 kHz
        # record; ~1 500 first-touch faults) are made only if a caller asks for them (session
        # 29: the same tables bit for bit)
        if single:
            full = mapped_empty((3, n), np.complex64)
            self._each_row(lambda i, row: self._fill_full(full[i], row))
            full.setflags(write=False)
            self._full32 = full
        else:
            self._half = self._make_half()

    def _each_row(self, put) -> None:
        """``put(i, P_i)`` for the three prototypes' half-spectra P_s (complex128), each its
        own transform, dropped as ``put`` returns: the C heap sees the same arrays in the
        same order whichever table they fill."""
        lp, lp1, n = FIR1_16, FIR1_24, self.n
        z = np.zeros(n)
        for i, (taps, adv) in enumerate(((lp, 1), (lp[15::-1], 1), (lp1, 2))):
            z[:] = 0.0
            z[n - adv :] = taps[:adv]  # the taps advanced by ``adv`` samples (circularly)
            z[: taps.size - adv] = taps[adv:]
            put(i, sfft.rfft(z))

    def _make_half(self) -> np.ndarray:
        half = mapped_empty((3, self.n // 2 + 1), np.complex128)
        self._each_row(half.__setitem__)
        # shared by the threads of an analysis (and cached across analyses): only read
        half.setflags(write=False)
        return half

    def _fill_full(self, out: np.ndarray, row: np.ndarray) -> None:
        """One row of :meth:`full32` from its half-spectrum ``row``: bins 0..n/2 rounded to
        single precision, the rest the mirrored half's conjugate (P[n − j] = conj P[j]),
        rounded, then conjugated in place: no temporary, and no cast inside a ufunc (whose
        buffers the C heap would see)."""
        nh = self.n // 2
        out[: nh + 1] = row
        mirror = out[nh + 1 :]
        mirror[:] = row[1 : self.n - nh][::-1]
        np.conjugate(mirror, out=mirror)  # (rounding and conjugation commute)

    @property
    def half(self) -> np.ndarray:
        """The three prototypes' half-spectra P_s (complex128, rows (3, n/2 + 1)), made once
        and only read."""
        if self._half is None:
            self._half = self._make_half()
        return self._half

    def full32(self) -> np.ndarray:
        """The three prototypes' full n-bin spectra P_s in single precision (complex64, rows
        as :attr:`half`; P[n − j] = conj P[j]), made once and only read: the single-precision
        tree multiplies by views of them
        (:class:`~bearingdiag.dsp._kurtogram_tree._LevelFilters`)."""
        if self._full32 is None:
            full = mapped_empty((3, self.n), np.complex64)
            for i in range(3):
                self._fill_full(full[i], self.half[i])
            full.setflags(write=False)
            self._full32 = full
        if not self._freed:
            # until session 29 the mirrored half's conjugate went through a temporary of the
            # half-spectra's size (6.2 MB on the 10 s, 50 kHz record) here, whose free raises
            # glibc's adaptive mmap and trim thresholds before the band stage: that free is
            # what keeps later warm analyses fault-free (docs/architecture.md). The C heap
            # sees a block of that size allocated and freed here still, none of its pages
            # touched (~1 500 on that record; _memory.freed_block)
            self._freed = True
            freed_block(3 * (self.n - self.n // 2 - 1) * np.dtype(np.complex128).itemsize)
        return self._full32

    def _halves(self, dtype) -> np.ndarray:
        """The half-spectra in ``dtype`` (complex64: a copy, made once)."""
        if dtype == np.complex128:
            return self.half
        if self._half32 is None:
            half32 = self.half.astype(np.complex64)
            half32.setflags(write=False)
            self._half32 = half32
        return self._half32

    def _take(
        self, row: int, start: int, stop: int, step: int, out: np.ndarray, c: complex
    ) -> None:
        """out[:] = c·P_row[start:stop:step] with P the full (Hermitian) spectrum, stop <= n."""
        n = self.n
        hh = self._halves(out.dtype)[row]
        nh = n // 2  # bins 0..nh come straight from the half spectrum
        cnt_lo = 0 if start > nh else (min(stop, nh + 1) - start + step - 1) // step
        cnt_lo = min(cnt_lo, out.size)
        if cnt_lo > 0:
            np.multiply(hh[start : start + step * cnt_lo : step], c, out=out[:cnt_lo])
        j = start + step * cnt_lo
        rest = out.size - cnt_lo
        if rest > 0:
            # P[j] = conj(P[n − j]) for j > n/2, and c·conj(p) = conj(conj(c)·p)
            idx0 = n - j
            seg = hh[idx0 : idx0 - step * rest if idx0 - step * rest >= 0 else None : -step]
            dst = out[cnt_lo:]
            np.multiply(seg[:rest], np.conj(c), out=dst)
            np.conjugate(dst, out=dst)

    def unit(self, name: str) -> tuple[int, int, complex]:
        """Filter ``name``'s prototype row, the shift of its bins (bin l of level k sits at
        P[2^k·l − shift], modulo n) and its constant C (|C| = 1)."""
        row, nu24, const = _FILTER_SPEC[name]
        return row, nu24 * self.n // 24, complex(const)

    def get(
        self,
        name: str,
        k: int,
        scale: float = 1.0,
        l0: int = 0,
        count: int | None = None,
        out: np.ndarray | None = None,
    ) -> np.ndarray:
        """Response of filter ``name`` on bins l0 .. l0 + count − 1 of the n/2^k bins of level
        k (decimation phase included), times ``scale`` (written into ``out`` if given)."""
        row, nu24, const = _FILTER_SPEC[name]
        n = self.n
        step = 2**k
        if count is None:
            count = n // step - l0
        shift = nu24 * n // 24
        if out is None:
            out = np.empty(count, dtype=np.complex128)
        # bin l sits at P[step·l − shift], wrapping to n + step·l − shift below 0
        l_wrap = -(-shift // step)
        na = max(0, min(l_wrap, l0 + count) - l0)
        cs = complex(const * scale)
        if na > 0:
            self._take(row, n - shift + step * l0, n, step, out[:na], cs)
        if na < count:
            self._take(row, step * max(l0, l_wrap) - shift, n, step, out[na:], cs)
        return out


@lru_cache(maxsize=4)
def _responses_cached(n: int, single: bool) -> _Responses:
    return _Responses(n, single)


def _responses(n: int, single: bool = False) -> _Responses:
    """Filter responses for length n, cached for the last four lengths up to 2^20 samples
    (≤ 25 MB each); ``single``: made for a single-precision tree (its :meth:`full32` made at
    once, the complex128 half-spectra only if asked for).

    An analysis takes up to three kurtograms of three lengths (the raw record, the whitened
    one, the decimated low band: :mod:`bearingdiag.diagnose.bands`); with room for only two
    lengths each of them rebuilt its responses on every call."""
    return _responses_cached(n, bool(single)) if n <= 2**20 else _Responses(n, single)


__all__ = ["FIR1_16", "FIR1_24"]
