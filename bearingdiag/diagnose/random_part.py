"""The record's random part for the candidate bands (:mod:`bearingdiag.diagnose.bands`): its
spectrum without the discrete lines, and each band's SES of it, computed on first use; and the
cepstral pre-whitening X/|X| both the whitened bands and their random part use.

Methods: Antoni & Randall, *J. Vib. Acoust.* 124 (2002) 165; Randall & Antoni, MSSP 25
(2011) 485, §2.2.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from bearingdiag.dsp.whitening import line_bins

if TYPE_CHECKING:
    from bearingdiag.diagnose.bands import Band


def random_part_ses(
    bands: dict[str, Band],
    spec: np.ndarray,
    n: int,
    fs: float,
    alpha_max_hz: float,
    p_line: float,
    p_confirm: float = 0.01,
) -> dict[str, Band]:
    """Each band with the record's random part attached (``Band.random_part``), whose SES in
    the band (``Band.random_amplitude``) is computed on first use: the spectrum without its
    discrete lines (:func:`remove_discrete_lines`), pre-whitened for the whitened bands. A band
    that holds no more line bins than a continuous spectrum would by chance (binomial with rate
    ``p_line``, at ``p_confirm``) has no discrete part: its ``random_amplitude`` is None."""
    part = RandomPart(spec, n, fs, alpha_max_hz, p_line, p_confirm, bands)
    return {name: replace(b, random_part=part) for name, b in bands.items()}


class RandomPart:
    """The record's random part for :func:`random_part_ses`, computed lazily and kept.

    The discrete-line mask, the line-free spectrum, its whitened copy and each band's SES are
    computed the first time a band asks (most analyses re-test no family, and then pay
    nothing). The SES is cut or padded to the band's amplitude size *at attachment*; a band
    whose SES was since replaced by one of another size (block averaging, orders) must drop
    the part (:meth:`pairs_with`)."""

    def __init__(
        self,
        spec: np.ndarray,
        n: int,
        fs: float,
        alpha_max_hz: float,
        p_line: float,
        p_confirm: float,
        bands: dict[str, Band],
    ) -> None:
        self._spec, self._n, self._fs = spec, n, fs
        self._alpha_max_hz, self._p_line, self._p_confirm = alpha_max_hz, p_line, p_confirm
        self._size = {name: b.amplitude.size for name, b in bands.items()}
        self._rnd: np.ndarray | None = None
        self._core: np.ndarray | None = None
        self._white: np.ndarray | None = None
        self._ses: dict[str, np.ndarray | None] = {}

    def record_spectrum(self) -> tuple[np.ndarray, int, float, float]:
        """The record's rfft, its length, fs and the SES's top cyclic frequency (Hz), for
        tests that demodulate other bands of the same record
        (:func:`~bearingdiag.diagnose.carrier.carrier_breadth_gate`)."""
        return self._spec, self._n, self._fs, self._alpha_max_hz

    def pairs_with(self, band: Band) -> bool:
        """True when ``band``'s SES is on the bins the random part's SES was cut to."""
        return self._size.get(band.method) == band.amplitude.size

    def ses(self, band: Band) -> np.ndarray | None:
        """The random part's SES in ``band`` (see :func:`random_part_ses`)."""
        name = band.method
        if name not in self._ses:
            self._ses[name] = self._compute(band)
        return self._ses[name]

    def _compute(self, b: Band) -> np.ndarray | None:
        from scipy.special import bdtrc  # binom.sf without importing scipy.stats (~0.4 s)

        from bearingdiag.dsp.envelope import ses_from_rfft

        spec, n, fs = self._spec, self._n, self._fs
        if self._core is None:
            self._core = line_bins(spec, self._p_line)
        lo, hi = b.center_hz - b.bandwidth_hz / 2, b.center_hz + b.bandwidth_hz / 2
        i0, i1 = max(int(lo * n / fs), 0), min(math.ceil(hi * n / fs), spec.size)
        k, n_bins = int(np.count_nonzero(self._core[i0:i1])), max(i1 - i0, 1)
        if bdtrc(k - 1, n_bins, self._p_line) >= self._p_confirm:  # P(K ≥ k)
            # no more lines than a continuous spectrum shows by chance: no discrete part to
            # remove, the band's SES is its random part already
            return None
        if self._rnd is None:
            self._rnd = remove_discrete_lines(spec, self._p_line)
        sp = self._rnd
        if b.method in ("kurtogram-cpw", "cpw"):
            if self._white is None:
                self._white = whiten(self._rnd)
            sp = self._white
        ses = ses_from_rfft(
            sp, n, fs, (lo, hi), alpha_max_hz=self._alpha_max_hz, dtype=np.complex64
        )
        size = self._size[b.method]
        amp = ses.amplitude[:size]
        if amp.size < size:
            amp = np.pad(amp, (0, size - amp.size))
        return amp


def remove_discrete_lines(spec: np.ndarray, p_line: float, block_bins: int = 64) -> np.ndarray:
    """The record's spectrum with its discrete lines removed (the bins set to 0).

    A localized defect's impacts carry random slip, so above the first few harmonics their
    carrier has a random phase from impact to impact: their spectrum is *continuous* and the
    fault lives in the second-order (envelope) periodicity (Antoni & Randall 2002, *J. Vib.
    Acoust.* 124:165; Randall & Antoni 2011, §2.2). Deterministic components — shaft and gear
    harmonics, and a healthy bearing's varying compliance, which under a rotating load
    (imbalance, a bent shaft) repeats at the inner-race ball-pass rate with shaft-rate
    sidebands — are discrete lines, and the beats between lines spaced f apart make a line
    series at f in any envelope spectrum. Removing them before the envelope (the aim of DRS,
    Antoni & Randall 2004, done here on the spectrum of the whole record) leaves a fault's
    envelope lines and takes the deterministic ones away.

    A bin of a continuous spectrum is |X|² = Exp-distributed around its local mean, so it
    exceeds ``T`` × the local median with probability 2^(−T); a bin above ``T = log2(1/p_line)``
    × the median of its block of ``block_bins`` bins (interpolated between block centres) is a
    line, and it and its two neighbours (the leakage of a line between bins) are removed.
    ``p_line`` = 0 keeps the spectrum.

    Parameters
    ----------
    spec : numpy.ndarray
        rfft of the record.
    p_line : float
        Share of a continuous spectrum's bins taken for lines (the test's per-bin false rate).
    block_bins : int
        Bins per block of the local median.

    Returns
    -------
    numpy.ndarray
        A copy of ``spec`` with the line bins at 0 (``spec`` itself when ``p_line`` is 0).
    """
    if not p_line > 0 or spec.size // block_bins < 2:
        return spec
    line = line_bins(spec, p_line, block_bins)
    # a line's two neighbours hold its leakage between bins
    line[1:] |= line[:-1].copy()
    line[:-1] |= line[1:].copy()
    out = spec.copy()
    out[line] = 0.0
    return out


def whiten(spec: np.ndarray) -> np.ndarray:
    """X/|X| (bins with |X| = 0 stay 0): cepstral pre-whitening in the frequency domain
    (Sawalhi & Randall 2011; Borghesani et al. 2013)."""
    mag = np.abs(spec)
    return np.divide(spec, mag, out=np.zeros_like(spec), where=mag > 0)


__all__ = ["RandomPart", "random_part_ses", "remove_discrete_lines", "whiten"]
