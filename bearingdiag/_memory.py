"""Keep the process's resident memory close to what the arrays actually need.

glibc raises its mmap threshold dynamically after large blocks are freed, so later
multi-megabyte arrays come from the heap, which fragments and is not returned to the
system: a 60 s, 50 kHz analysis then peaks at ~2× its live arrays. Fixing the threshold at
1 MiB (``mallopt(M_MMAP_THRESHOLD)``, see mallopt(3)) makes every large array its own
mapping, released as soon as it is freed. The price is a page fault per fresh array, which
costs throughput when several workers share the cores (a two-worker batch of 10 s records
fell from 1.6x to 1.2x), so batch workers switch only for long records and, for short ones,
keep what an analysis frees for the next (:func:`keep_freed_memory`). Applications (the
CLI, batch workers) call these; the library never changes process-wide state on its own.
"""

from __future__ import annotations

import ctypes
import mmap
import os
import sys
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import numpy as np

#: glibc's mallopt parameters (malloc.h)
M_TRIM_THRESHOLD, M_MMAP_THRESHOLD = -1, -3
#: the mmap threshold :func:`limit_heap_growth` fixes
THRESHOLD_BYTES = 1 << 20
#: records longer than this (samples; 21 s at 50 kHz) are analysed under
#: :func:`limit_heap_growth` by the applications (the CLI's ``analyze``, a batch worker)
LONG_RECORD_SAMPLES = 1 << 20
#: the thresholds :func:`keep_freed_memory` sets
MMAP_THRESHOLD_BYTES = 32 * 2**20
TRIM_THRESHOLD_BYTES = 64 * 2**20
#: a user's own malloc settings, which :func:`keep_freed_memory` then leaves alone
_MALLOC_ENV = ("MALLOC_MMAP_THRESHOLD_", "MALLOC_TRIM_THRESHOLD_", "MALLOC_TOP_PAD_",
               "MALLOC_MMAP_MAX_", "GLIBC_TUNABLES")  # fmt: skip
_ALLOCATOR_SET = False


#: arrays :func:`mapped_empty` maps by themselves: numpy's threshold for its huge-page advice
#: (``numpy/_core/src/multiarray/alloc.c``: 4 MiB); smaller ones are ``numpy.empty``'s, as before
MAPPED_MIN_BYTES = 1 << 22


def mapped_empty(shape: tuple[int, ...], dtype: Any) -> np.ndarray:
    """An uninitialised, writeable array in an anonymous private ``mmap`` (made for it, not
    from the C heap) without numpy's huge-page advice: for a large array made once and kept
    (a cache's table).

    numpy advises the kernel to back every allocation of 4 MiB or more with transparent huge
    pages (``madvise(MADV_HUGEPAGE)``, ``NUMPY_MADVISE_HUGEPAGE``); where THP is ``madvise``
    the first touch of such an array then takes 2 MiB pages, and on a virtual machine whose
    host backs freed memory again on first touch (free page reporting) one such fault took
    7-20 ms against ~1 µs per 4 KiB page (a fresh process's 64 MiB ``numpy.ones``: 0.24-0.62 s
    with the advice, 31-48 ms without; issue 16, docs/architecture.md). The mapping here takes
    the kernel's own default for anonymous memory (4 KiB pages where THP is ``madvise``), and
    this array alone: numpy's process-wide switch (``_set_madvise_hugepage``) is not touched,
    nor the C allocator (glibc would have mapped a block this size by itself, outside its
    heaps, so its thresholds see the same; in a fresh process's first analysis it did, for
    the kurtogram's 6.2 MB tables). The kernel may merge the mapping with an adjacent one of
    the same flags (it never adds the advice to it); it is unmapped with the array. Arrays smaller
    than :data:`MAPPED_MIN_BYTES` (which numpy does not advise) and systems without
    ``MAP_PRIVATE`` (Windows) get ``numpy.empty``, and the C heap sees them as before.

    Parameters
    ----------
    shape : tuple of int
        The array's shape.
    dtype : numpy dtype
        Its element type.

    Returns
    -------
    numpy.ndarray
        C-contiguous, page-aligned, writeable; its contents are zero (a fresh mapping) but
        callers treat it as uninitialised.
    """
    import numpy as np  # here: the CLI imports this module before it needs numpy

    dt = np.dtype(dtype)
    nbytes = int(np.prod(shape, dtype=np.int64)) * dt.itemsize
    if nbytes < MAPPED_MIN_BYTES or not hasattr(mmap, "MAP_PRIVATE"):
        return np.empty(shape, dtype=dt)
    buf = mmap.mmap(-1, nbytes, flags=mmap.MAP_PRIVATE | mmap.MAP_ANONYMOUS)
    return np.frombuffer(buf, dtype=dt).reshape(shape)


def freed_block(nbytes: int) -> None:
    """Allocate a block of ``nbytes`` from the C heap and free it at once, none of its pages
    touched: the C allocator's adaptive thresholds see the block (glibc raises its mmap
    threshold to the size of a freed mapped block and its trim threshold to twice that,
    mallopt(3)) as they would see a temporary of this size, without the first-touch fault
    of every page that writing one costs (docs/architecture.md, session 29).

    ``numpy.empty`` is ``malloc`` without initialisation (numpy's advice of huge pages for
    a block this size only marks the mapping); no C library is opened and no allocator
    setting changed (the library leaves the process's allocator alone, review22 finding 6).

    Parameters
    ----------
    nbytes : int
        The block's size in bytes.
    """
    import numpy as np  # here: the CLI imports this module before it needs numpy

    block = np.empty(int(nbytes) + 1, dtype=np.uint8)  # + 1: a bytearray's terminator
    del block


def _libc() -> Any:
    """The process's own C library with ``mallopt`` typed (Linux only), or None."""
    if not sys.platform.startswith("linux"):
        return None
    try:
        libc = ctypes.CDLL(None)
        libc.mallopt.argtypes = [ctypes.c_int, ctypes.c_int]
        libc.mallopt.restype = ctypes.c_int
    except (OSError, AttributeError):
        return None
    return libc


def limit_heap_growth() -> bool:
    """Fix glibc's mmap threshold at 1 MiB; returns True when applied (Linux/glibc only).

    It replaces what :func:`keep_freed_memory` set, which a later call sets again: in a batch
    worker the record in hand decides, not the order of the records before it."""
    global _ALLOCATOR_SET
    libc = _libc()
    if libc is None:
        return False
    _ALLOCATOR_SET = False
    return bool(libc.mallopt(M_MMAP_THRESHOLD, THRESHOLD_BYTES))


def limit_heap_growth_for(n_samples: int | None) -> bool:
    """:func:`limit_heap_growth` for a process about to analyse one record of ``n_samples``
    samples (None: streamed block-wise) — the CLI's ``analyze``; returns True when applied.

    Applied to a streamed record and to one longer than :data:`LONG_RECORD_SAMPLES`, whose
    arrays would fragment the heap under glibc's adaptive thresholds (a 60 s, 50 kHz record
    peaked at ~2× its live arrays); a shorter one keeps the adaptive thresholds. On the 10 s,
    50 kHz record the 1 MiB limit cost a CLI ``analyze --json`` ~101 000 page faults and
    0.17–0.22 s of system time against ~40 000 and 0.09–0.11 s, for a peak RSS of 1.06× the
    floor process against 1.12× (target ≤ 1.2×; session 27, 3 alternating runs at load 3–4).
    """
    if n_samples is not None and n_samples <= LONG_RECORD_SAMPLES:
        return False
    return limit_heap_growth()


def keep_freed_memory() -> bool:
    """Let the C allocator keep the memory an analysis frees for the next one (glibc only;
    once per process): arrays below 32 MB from the heap, and up to 64 MB of free heap kept
    rather than returned to the system.

    An analysis allocates and frees ~60 MB of temporaries (spectra, band signals, the
    kurtogram's levels). With glibc's default, adaptive thresholds much of it goes back to
    the system at a free and comes back as fresh pages at the next allocation: ~14 000 page
    faults per analysis of a 10 s, 50 kHz record, 16 ms of system time beside ~200 ms of
    user time on two threads, and as many for every block of a streamed record (issue 16).
    The values computed do not change. This is process-wide state, so (like
    :func:`limit_heap_growth`) only an application calls it, for a process that analyses many
    short records — a batch worker; the library never does on its own (review22 finding 6).
    The price is memory kept: a program that analysed the 10 s record a few times and then
    allocated and freed 20 × 10 MB of its own held 233 MB against 159 MB with the defaults
    (reviewer's measurement), and a streamed 1 h record peaked at 200 MB against 166 MB
    (while taking 37 % less CPU). Nothing is done where the environment sets glibc's malloc
    parameters itself (``MALLOC_*_``, ``GLIBC_TUNABLES``), on other C libraries, or when
    ``mallopt`` cannot be called.

    Returns
    -------
    bool
        Whether the parameters were set by this call.
    """
    global _ALLOCATOR_SET
    if _ALLOCATOR_SET:
        return False
    _ALLOCATOR_SET = True
    if any(k in os.environ for k in _MALLOC_ENV):
        return False
    libc = _libc()
    if libc is None or not hasattr(libc, "gnu_get_libc_version"):  # glibc's codes only
        return False
    ok = libc.mallopt(M_MMAP_THRESHOLD, MMAP_THRESHOLD_BYTES) == 1
    return bool(ok and libc.mallopt(M_TRIM_THRESHOLD, TRIM_THRESHOLD_BYTES) == 1)
