"""The kurtogram's cached filter tables in anonymous mappings made for them, without numpy's
huge-page advice (_memory.mapped_empty; issue 16, the first call): on a virtual machine whose
host backs freed memory again on first touch a 2 MiB fault took 7-20 ms, and the tables were
the only huge-page memory a first analysis kept (docs/architecture.md)."""

from __future__ import annotations

import gc
import sys

import numpy as np
import pytest

from bearingdiag import _memory

linux = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="/proc/self/smaps")


def _mappings_of(a: np.ndarray) -> list[tuple[int, int, set[str]]]:
    """(start, end, VmFlags) of every mapping overlapping ``a``'s bytes, from
    /proc/self/smaps (numpy advises only the 2 MiB-aligned interior of a block, which the
    kernel then splits off as a mapping with the ``hg`` flag)."""
    lo_a = a.__array_interface__["data"][0]
    hi_a = lo_a + a.nbytes
    out, cur = [], None
    with open("/proc/self/smaps") as f:
        for line in f:
            head = line.split()
            if head and "-" in head[0] and ":" not in head[0]:
                lo, hi = (int(v, 16) for v in head[0].split("-"))
                cur = (lo, hi) if lo < hi_a and hi > lo_a else None
            elif cur is not None and line.startswith("VmFlags:"):
                out.append((cur[0], cur[1], set(line.split()[1:])))
    return out


def test_a_mapped_array_is_an_ordinary_writeable_array():
    a = _memory.mapped_empty((3, 100_000), np.complex64)
    assert a.shape == (3, 100_000) and a.dtype == np.complex64
    assert a.flags.c_contiguous and a.flags.writeable
    a[:] = 1 + 2j
    assert np.all(a == 1 + 2j)
    small = _memory.mapped_empty((10,), np.float64)  # below MAPPED_MIN_BYTES: numpy's own
    assert small.shape == (10,) and small.flags.owndata


@linux
def test_a_mapped_array_has_no_huge_page_advice():
    """No mapping overlapping it has the ``hg`` flag (MADV_HUGEPAGE), whatever numpy's
    process-wide advice; it is page-aligned (an mmap made for it: the kernel may merge it
    with a neighbour of the same flags, so its mapping's bounds are not asserted; review28
    finding 1)."""
    n = 6 * 2**20 // 8  # above numpy's 4 MiB huge-page size
    a = _memory.mapped_empty((n,), np.float64)
    start = a.__array_interface__["data"][0]
    assert start % 4096 == 0
    maps = _mappings_of(a)
    covered = sum(min(hi, start + a.nbytes) - max(lo, start) for lo, hi, _ in maps)
    assert covered == a.nbytes  # the array's bytes, all mapped
    assert all("hg" not in flags for _, _, flags in maps)


@linux
def test_the_mapping_goes_with_the_array():
    a = _memory.mapped_empty((2**20,), np.float64)
    lo = a.__array_interface__["data"][0]
    del a
    gc.collect()
    with open("/proc/self/maps") as f:
        starts = {int(line.split("-")[0], 16) for line in f}
    assert lo not in starts


@linux
def test_the_kurtogram_tables_are_not_advised_to_huge_pages():
    """The old tables (numpy.empty of 6.2 MB: numpy's advice, where it is on) carried ``hg``;
    the values are those of the same transforms (the kurtogram tests pin them)."""
    import scipy.fft as sfft

    from bearingdiag.dsp import _kurtogram_filters as kf

    n = 259_200  # the 10 s, 50 kHz benchmark record's tree
    resp = kf._Responses(n)
    full = resp.full32()
    for table in (resp.half, full):
        assert table.nbytes > 4 * 2**20
        assert all("hg" not in flags for _, _, flags in _mappings_of(table))
    z = np.zeros(n)
    z[n - 1 :] = kf.FIR1_16[:1]
    z[:16] = kf.FIR1_16[1:]
    first = sfft.rfft(z)
    assert np.array_equal(resp.half[0], first)
    assert np.array_equal(full[0, : n // 2 + 1], first.astype(np.complex64))
