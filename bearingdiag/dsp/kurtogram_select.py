"""The fast kurtogram's map in single precision and its most impulsive eligible cell.

:func:`kurtogram_select` computes Antoni's fast kurtogram (:mod:`bearingdiag.dsp.kurtogram`) in
complex64 (trees of 2^14 to 2^20 samples; the record's samples and rfft in single precision
too) and picks the most impulsive eligible cell of that map. Its K differs from the
double-precision map's by float32 rounding: at most 3e-5 of |K| + 2 on any cell of the raw
kurtograms of ten real records (the input of diagnose/bands.py, session 21; most of it on
cells holding a millionth of the power or less: 3.8e-7 above that in session 20's
measurement), far below any physical difference between bands (a Gaussian cell's K has a
null σ of 2√(2/N_node), ~1e-2 on the trees of an analysis). Until session 20 the cells
within that error of the maximum were recomputed in double, so that the cell and its K were
the double map's bit for bit; session 21 dropped that (~7 % of an analysis' CPU) with every
verdict of the accuracy benchmarks unchanged (methods.md §4). J. Antoni, MSSP 21 (2007)
108-124.
"""

from __future__ import annotations

from collections.abc import Callable

from bearingdiag.dsp.kurtogram import Kurtogram, _kurtogram


def kurtogram_select(
    x,
    fs: float,
    nlevel: int | None = None,
    *,
    eligible: Callable[[float, int, int], bool],
    max_fault_hz: float | None = None,
    opt: str = "kurt2",
    workers: int | None = 1,
) -> tuple[Kurtogram, tuple[float, int, float] | None]:
    """The fast kurtogram and its most impulsive *eligible* cell, the map in single precision.

    The map is computed as :func:`fast_kurtogram` does, in single precision (complex64;
    trees of 2^14 to 2^20 samples, else in double; module docstring for its error). The cell
    selected is the first of equal maxima of the eligible cells in level-then-frequency
    order; ``best_level``/``best_fc_hz``/``best_kurtosis`` are the map's maximum over every
    cell.

    Parameters
    ----------
    x, fs, nlevel, max_fault_hz, opt, workers
        As for :func:`fast_kurtogram`.
    eligible : callable
        ``eligible(level, i, n_bands)``: may cell ``i`` of the ``n_bands`` cells at ``level``
        be selected.

    Returns
    -------
    (Kurtogram, (level, i, K) or None)
        None when no cell is eligible.

    References
    ----------
    J. Antoni, MSSP 21 (2007) 108-124 (the fast kurtogram).
    """
    kg = _kurtogram(x, fs, nlevel, max_fault_hz, opt, workers, single=True)
    ncol = kg.kwav.shape[1]
    best: tuple[float, int, float] | None = None
    for r, lv in enumerate(kg.levels):
        nb = round(2.0**lv)
        st = ncol // nb
        for i in range(nb):
            if eligible(float(lv), i, nb):
                k = float(kg.kwav[r, i * st])
                if best is None or k > best[2]:
                    best = (float(lv), i, k)
    return kg, best


__all__ = ["kurtogram_select"]
