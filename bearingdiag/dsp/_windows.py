"""Hann windows built once per length and shared (read-only) by every stage that uses them.

``numpy.hanning`` evaluates a cosine per sample (about 5 ms for a 10 s, 50 kHz record); the
speed comb, the drift search and the shaft-line spectrum each asked for the same windows on
every analysis (issue 16). The arrays returned are exactly ``numpy.hanning``'s.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np


@lru_cache(maxsize=8)
def _hann(n: int, periodic: bool) -> np.ndarray:
    w = np.hanning(n + 1)[:-1].copy() if periodic else np.hanning(n)
    w.flags.writeable = False
    return w


def hann(n: int, *, periodic: bool = False) -> np.ndarray:
    """Hann window of ``n`` samples, read-only and cached for the last eight lengths.

    Parameters
    ----------
    n : int
        Window length (samples).
    periodic : bool
        ``numpy.hanning(n + 1)[:-1]`` (periodic, = ``scipy.signal.get_window("hann", n)``)
        instead of the symmetric ``numpy.hanning(n)``.

    Returns
    -------
    numpy.ndarray
        The window, bit for bit ``numpy.hanning``'s; not writeable (copy it to modify).

    References
    ----------
    F.J. Harris, Proc. IEEE 66 (1978) 51 (the Hann window).
    """
    return _hann(int(n), bool(periodic))


__all__ = ["hann"]
