"""The single-precision kurtogram tree's filter table made without the complex128
half-spectra beside it, and the one freed block that stands for its former temporary
(issue 16, the first call; docs/architecture.md, session 29)."""

from __future__ import annotations

import resource
import subprocess
import sys

import numpy as np
import pytest

from bearingdiag import _memory
from bearingdiag.dsp import _kurtogram_filters as kf

glibc = pytest.mark.skipif(
    not sys.platform.startswith("linux"), reason="glibc's malloc and its mallinfo2"
)


def _dtft(taps: np.ndarray, adv: int, n: int) -> np.ndarray:
    """P[l] = Σ_j taps[j]·e^{−2πi(j − adv)l/n}, l = 0 … n − 1: the prototype advanced by
    ``adv`` samples, by its definition (no FFT)."""
    j = np.arange(taps.size) - adv
    return np.exp(-2j * np.pi * np.outer(np.arange(n), j) / n) @ taps


@pytest.mark.parametrize("n", [2400, 4800])
def test_a_single_precision_table_is_the_prototypes_dtft_without_the_half_spectra(n):
    """The table a single-precision tree reads is the three prototypes' DTFT on n bins
    (Antoni 2007's fir1 low-passes, advanced by 1, 1 and 2 samples) rounded to complex64, bit
    for bit the table made from the complex128 half-spectra, and no complex128 half-spectra
    are kept beside it until a caller asks for them (the double-precision tree)."""
    single = kf._Responses(n, single=True)
    assert single._half is None
    full = single.full32()
    assert full.dtype == np.complex64 and full.shape == (3, n)
    assert not full.flags.writeable
    protos = ((kf.FIR1_16, 1), (kf.FIR1_16[15::-1], 1), (kf.FIR1_24, 2))
    for row, (taps, adv) in enumerate(protos):
        ref = _dtft(taps, adv, n)
        assert np.max(np.abs(full[row] - ref)) <= 4e-7 * np.max(np.abs(ref))
    assert single._half is None  # made without them
    double = kf._Responses(n)
    assert np.array_equal(double.full32().view(np.uint64), full.view(np.uint64))
    assert np.array_equal(single.half, double.half)  # made when asked, the same numbers


def test_a_freed_block_touches_none_of_its_pages():
    """64 MiB allocated and freed by :func:`_memory.freed_block` fault a few pages at most;
    the same size written as a temporary (a bytearray, zero-filled) faults every one."""
    nbytes = 64 * 2**20

    def faults(fn) -> int:
        f0 = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
        fn()
        return resource.getrusage(resource.RUSAGE_SELF).ru_minflt - f0

    assert faults(lambda: _memory.freed_block(nbytes)) < 64
    if sys.platform.startswith("linux"):  # the contrast where pages are 4 KiB and counted
        assert faults(lambda: bytearray(nbytes)) > nbytes // 4096 // 2


_PROBE = """
import ctypes, sys
sys.path[:0] = [sys.argv[1]]
FIELDS = "arena ordblks smblks hblks hblkhd usmblks fsmblks uordblks fordblks keepcost"
class Info(ctypes.Structure):
    _fields_ = [(f, ctypes.c_size_t) for f in FIELDS.split()]
libc = ctypes.CDLL(None)
libc.mallinfo2.restype = Info
libc.malloc.restype, libc.malloc.argtypes = ctypes.c_void_p, [ctypes.c_size_t]
libc.free.argtypes = [ctypes.c_void_p]
from bearingdiag import _memory
import numpy as np
if sys.argv[2] == "freed":
    _memory.freed_block(16 * 2**20)
elif sys.argv[2] == "temporary":  # what the tables wrote before: a temporary of the size
    t = bytearray(16 * 2**20)
    del t
before = libc.mallinfo2().hblks
p = libc.malloc(12 * 2**20)
print(libc.mallinfo2().hblks - before)
libc.free(p)
"""


@glibc
def test_a_freed_block_raises_glibcs_mmap_threshold_as_a_temporary_would():
    """mallopt(3): glibc's mmap threshold rises to the size of a freed mapped block. A fresh
    process's next 12 MiB block is mapped on its own or comes from the heap after a 16 MiB
    ``freed_block`` exactly as after a 16 MiB temporary written and freed (what keeps warm
    analyses fault-free, docs/architecture.md); where nothing was freed before it, it is
    mapped on its own and after either, it comes from the heap."""
    import os
    from pathlib import Path

    root = str(Path(kf.__file__).resolve().parents[2])
    env = {k: v for k, v in os.environ.items() if not k.startswith("MALLOC_")}
    env.pop("GLIBC_TUNABLES", None)

    def mapped_blocks(mode: str) -> int:
        out = subprocess.run(
            [sys.executable, "-c", _PROBE, root, mode],
            capture_output=True,
            text=True,
            check=True,
            env=env,
            cwd=root,
        )
        return int(out.stdout.strip().splitlines()[-1])

    seen = {m: mapped_blocks(m) for m in ("none", "temporary", "freed")}
    assert seen["freed"] == seen["temporary"], seen
    if seen["none"] == 1:  # the threshold below 12 MiB in a fresh process, as by default
        assert seen["temporary"] == 0 and seen["freed"] == 0, seen
