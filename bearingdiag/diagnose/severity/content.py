"""Raw severity: SES harmonic-and-sideband content H_{K,M} and gE-like envelope trend bands.

Method: physics.md §5.2 (envelope severity in practice: SES content, ICS2-type cyclic content,
gE-like bands as trend values only).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from bearingdiag.diagnose.clearance import line_amplitude, local_floor, net_amplitude, noise_std
from bearingdiag.dsp._fft import irfft_head, rfft_head
from bearingdiag.errors import ParameterError
from bearingdiag.report.result_severity import EnvelopeBand, EnvelopeTrend, FamilyContent, SesLine

#: Status of the gE-like bands.
TREND_STATUS = "trend values, not vendor-equivalent gE (SKF: trending only)"


def family_content(
    alpha_hz: np.ndarray,
    amplitude: np.ndarray,
    dc: float,
    fault: str,
    f0_hz: float,
    f_mod_hz: float | None,
    *,
    harmonics: int = 3,
    sidebands: int = 3,
    search_bins: int = 1,
    line_p_fa: float = 0.01,
) -> FamilyContent:
    """H_{K,M} of one family in one SES (physics.md §5.2).

    Parameters
    ----------
    alpha_hz, amplitude : ndarray
        The one-sided SES (Hz; (m/s²)² or any squared unit).
    dc : float
        The SES DC (mean of the squared envelope), same unit.
    fault : str
        ``outer``, ``inner``, ``ball`` or ``cage``.
    f0_hz : float
        Fundamental (found, else expected) of the family.
    f_mod_hz : float or None
        Sideband spacing: f_s for inner, FTF for ball, ``None`` for outer and cage.
    harmonics, sidebands : int
        K and M (3 and 3).
    search_bins : int
        Each line is the largest bin within ± this many bins.
    line_p_fa : float
        Per-line false-alarm probability for counting a line in ``h_net``.

    Returns
    -------
    FamilyContent

    References
    ----------
    Randall & Antoni, MSSP 25 (2011) 485 (SES lines and sidebands); Raad, Antoni & Sidahmed,
    MSSP 22 (2008) 574 (ICS2, the cyclic content Σ|SES(kα)|²/|SES(0)|²).
    """
    from bearingdiag.diagnose.detect import rayleigh_threshold

    alpha_hz = np.asarray(alpha_hz, float)
    amplitude = np.asarray(amplitude, float)
    if alpha_hz.ndim != 1 or alpha_hz.size != amplitude.size or alpha_hz.size < 16:
        raise ParameterError("SES arrays must be 1-D, of equal length and at least 16 bins")
    if not (math.isfinite(f0_hz) and f0_hz > 0):
        raise ParameterError(f"fault frequency must be > 0 Hz, got {f0_hz}")
    m_max = sidebands if f_mod_hz else 0
    fm = f_mod_hz or 0.0
    thr = rayleigh_threshold(2 * search_bins + 1, line_p_fa)
    all_f = [k * f0_hz + m * fm for k in range(1, harmonics + 1) for m in range(-m_max, m_max + 1)]
    lines: list[SesLine] = []
    var = 0.0
    for k in range(1, harmonics + 1):
        fam_k = [k * f0_hz + m * fm for m in range(-m_max, m_max + 1)]
        for m in range(-m_max, m_max + 1):
            f = k * f0_hz + m * fm
            if f <= 0 or f >= alpha_hz[-1]:
                continue
            a, f_at = line_amplitude(alpha_hz, amplitude, f, search_bins)
            fl = local_floor(alpha_hz, amplitude, f, all_f if m_max else fam_k)
            sig = bool(fl > 0 and a / fl > thr)
            var += noise_std(fl) ** 2 if fl > 0 else 0.0
            net = net_amplitude(a, fl) if sig else 0.0
            lines.append(SesLine(k, m, f, f_at, a, fl, net, sig))
    carriers = [ln.net for ln in lines if ln.m == 0]
    return FamilyContent(
        fault=fault,
        f0_hz=float(f0_hz),
        f_mod_hz=f_mod_hz,
        k=harmonics,
        m=m_max,
        lines=tuple(lines),
        h_gross=sum(ln.amplitude for ln in lines),
        h_net=sum(ln.net for ln in lines),
        carrier_net=next((ln.net for ln in lines if ln.m == 0 and ln.k == 1), 0.0),
        carrier_sum_net=sum(carriers),
        sigma=math.sqrt(var),
        ics2=sum((c / dc) ** 2 for c in carriers) if dc > 0 else 0.0,
        dc=float(dc),
    )


def envelope_trend_bands(
    x: np.ndarray,
    fs: float,
    bands_hz: Mapping[str, tuple[float, float]],
    spec: np.ndarray | None = None,
) -> EnvelopeTrend:
    """Envelope scalars in gE-like bands (in g), **trend values only**.

    For each band (ENV1 5–100 Hz, ENV2 50–1000 Hz, ENV3 0.5–10 kHz, ENV4 5–40 kHz, the SKF
    enveloping bands) the band-limited analytic signal's envelope |x_a| is low-passed (ideal,
    at min(bandwidth/2, 1 kHz)) and reported as peak-to-peak and RMS in g. SKF states that gE
    values "can only be used for trending" (SKF enveloping slides, physics.md §5.2): these
    follow the same idea but are **not** vendor-equivalent gE numbers. A band above Nyquist is
    skipped; one cut by Nyquist is computed on what is left and flagged.

    Parameters
    ----------
    x : ndarray
        Acceleration in m/s².
    fs : float
        Sampling rate (Hz).
    bands_hz : mapping
        Name → (f_lo, f_hi) in Hz.
    spec : ndarray, optional
        ``scipy.fft.rfft`` of ``x`` with its mean removed, when the caller has it (the
        pipeline's record spectrum, :attr:`~bearingdiag.diagnose.prepare.Prepared.spectrum`;
        only read).

    Returns
    -------
    EnvelopeTrend
    """
    import scipy.fft as sfft

    from bearingdiag.sim.params import GRAVITY_M_S2

    x = np.asarray(x, float)
    n = x.size
    if spec is None:
        spec = sfft.rfft(x - x.mean())
    elif spec.shape != (n // 2 + 1,):
        raise ParameterError(f"spec has {spec.size} bins; an {n}-sample record has {n // 2 + 1}")
    df = fs / n
    out: list[EnvelopeBand] = []
    for name, (lo, hi) in bands_hz.items():
        if lo >= 0.5 * fs:
            out.append(EnvelopeBand(name, (lo, hi), skipped="band above Nyquist"))
            continue
        top = min(hi, 0.5 * fs)
        # the band's analytic signal, shifted to baseband and decimated (FFT band method):
        # its envelope is unchanged and needs only 2x the band's bins. In single precision
        # (complex64, float32 envelope; issue 16: the widest band cost ~6 rffts of the record in
        # double): a trend value's relative rounding is then ~1e-7, the mean and the peak-to-peak
        # are taken in double
        k1, k2 = max(1, math.ceil(lo / df)), min(n // 2, math.floor(top / df))
        nb = max(k2 - k1 + 1, 1)
        m = min(sfft.next_fast_len(2 * nb + 4), n)
        full = np.zeros(m, dtype=np.complex64)
        np.multiply(spec[k1 : k2 + 1], 2.0, out=full[:nb], casting="same_kind")
        env = np.abs(sfft.ifft(full, overwrite_x=True))
        del full
        env *= np.float32(m / n / GRAVITY_M_S2)
        lp = min(0.5 * (top - lo), 1000.0)
        mu = float(np.mean(env, dtype=np.float64))
        env -= np.float32(mu)
        # the envelope's spectrum up to the low-pass edge and back (a length with factors 7
        # or 11 by a complex FFT of half the length: dsp/_fft.py, equal to rounding)
        es = rfft_head(env, _first_bin_above(lp, fs * m / n, m, m // 2 + 1))
        del env
        env_f = irfft_head(es, m)
        del es
        env_f += np.float32(mu)
        pk_pk = float(env_f.max()) - float(env_f.min())
        np.square(env_f, out=env_f)
        out.append(
            EnvelopeBand(
                name,
                (lo, top),
                truncated_by_nyquist=top < hi,
                envelope_lowpass_hz=lp,
                pk_pk_g=pk_pk,
                rms_g=float(np.sqrt(np.mean(env_f, dtype=np.float64))),
            )
        )
    return EnvelopeTrend(TREND_STATUS, tuple(out))


def _first_bin_above(f_hz: float, fs_hz: float, m: int, size: int) -> int:
    """The first bin i < ``size`` of an ``m``-point spectrum at rate ``fs_hz`` with
    i·fs_hz/m > ``f_hz`` (``size`` if none), evaluated as the mask ``arange(size)·fs_hz/m >
    f_hz`` would be, without building it."""
    j = min(max(math.floor(f_hz * m / fs_hz), 0), size)
    while j > 0 and (j - 1) * fs_hz / m > f_hz:
        j -= 1
    while j < size and not j * fs_hz / m > f_hz:
        j += 1
    return j


__all__ = ["TREND_STATUS", "envelope_trend_bands", "family_content"]
