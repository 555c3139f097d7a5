"""Slow speed drift seen in the squared envelope: the linear speed ramp that makes the bearing's
envelope lines sharpest (issue 15: a 1–3 % drift within a record, no tacho, no profile).

Every line a rolling bearing puts into its squared envelope — the fault families, the
varying-compliance ball-pass lines of a healthy loaded bearing, the shaft and cage modulation —
sits at a fixed **order** of the shaft speed. When the speed drifts by a relative amount δ over
a record of T seconds, the line of order o smears over o·f̄·δ·T bins of the envelope spectrum;
resampled to the shaft angle of the right speed ramp it is one bin wide again. Which family
the line belongs to does not matter: the drift is common to all of them, so the search does not
choose the fault (the detector still does, on the order spectrum at the given mean speed).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.fft as sfft

from bearingdiag.dsp import _validate as V
from bearingdiag.dsp._fft import rfft_head
from bearingdiag.dsp._windows import hann as _hann
from bearingdiag.errors import ParameterError

#: the largest relative drift over the record searched (beyond it: a tacho, a profile or the
#: ridge tracker; the issue's slow drift is 1-3 %)
MAX_DRIFT = 0.05
#: search step: the highest order searched moves by this share of a bin per step
STEP_BINS = 0.5
#: coarse search: every COARSE-th step first (a line of the highest order then moves by two
#: bins per coarse step; the concentration of the lower orders still peaks near the truth)
COARSE = 4
#: floor of a line: median power within ±FLOOR_REL of its order (at least FLOOR_MIN_BINS)
FLOOR_REL = 0.15
FLOOR_MIN_BINS = 25
#: the largest phase (in periods per unit of γ and T) the bend u² − u + ⅙ gives a line,
#: max |u³/3 − u²/2 + u/6| at u = (1 − 1/√3)/2
BEND_PHASE = 0.016038
#: a bend must sharpen the decisive line's neighbourhood by this much over the straight ramp
#: (Hann window: a line's Σp²/(Σp)² changes by 0.66 dB with its sub-bin position alone)
BEND_GAIN_DB = 1.0


@dataclass(frozen=True)
class DriftEstimate:
    """The linear speed ramp that sharpens the envelope lines most.

    Attributes
    ----------
    drift : float
        Linear part δ of the speed change over the record (0: constant speed).
    curvature : float
        Quadratic part γ (0: a straight ramp); the speed model is
        f(t) = f̄·(1 + δ·(u − ½) + γ·(u² − u + ⅙)), u = t/T (the shifted Legendre
        polynomials: mean 0, orthogonal).
    line_order : float
        Order (multiple of the mean shaft speed) of the line that decided it.
    peak_db : float
        That line over its local median at the best drift (dB, power).
    threshold_db : float
        Level a noise-only bin exceeds with probability ``p_fa`` over every bin and drift
        searched (Bonferroni).
    gain_db : float
        Concentration Σp²/(Σp)² around that line at the drift over that at constant speed (dB).
    smear_bins : float
        How many bins that line smears over at constant speed, o·f̄·|δ|·T.
    n_steps : int
        Drift hypotheses searched.
    """

    drift: float
    line_order: float
    peak_db: float
    threshold_db: float
    gain_db: float
    smear_bins: float
    n_steps: int
    curvature: float = 0.0

    def rel_speed(self, u) -> np.ndarray:
        """f(t)/f̄ at the record fractions u = t/T."""
        return relative_speed(u, self.drift, self.curvature)

    @property
    def spread(self) -> float:
        """(max − min)/f̄ of the speed over the record."""
        r = self.rel_speed(np.linspace(0.0, 1.0, 201))
        return float(r.max() - r.min())

    @property
    def significant(self) -> bool:
        """The sharpest line is not noise (above the family-wise threshold)."""
        return self.peak_db >= self.threshold_db


def squared_envelope_lowrate(
    x: np.ndarray,
    fs: float,
    band_hz: tuple[float, float],
    f_keep_hz: float,
    *,
    spec: np.ndarray | None = None,
) -> tuple[np.ndarray, float]:
    """Squared envelope of ``x`` in ``band_hz``, low-passed and decimated to keep
    0–``f_keep_hz`` (Randall & Antoni 2011: analytic band signal from the one-sided spectrum).
    ``spec``: ``scipy.fft.rfft(x)`` if the caller has it (only read)."""
    from bearingdiag.dsp.envelope import _analytic_band_from_rfft

    n = x.size
    if spec is None:
        spec = sfft.rfft(x)
    # ideal low-pass and decimation in the frequency domain: keep 0–f_keep_hz, at a rate of
    # at least 2.5·f_keep_hz (a fast FFT length); the band signal at the lowest rate that holds
    # those lags of its squared envelope free of aliases (dsp/envelope.py; issue 16)
    m = sfft.next_fast_len(max(16, math.ceil(2.5 * f_keep_hz * n / fs)), real=True)
    z, fs_z, _ = _analytic_band_from_rfft(
        spec, n, fs, band_hz, True, dtype=np.complex64, n_lags=m // 2 + 1
    )
    n_e = z.size
    if m >= n_e:  # no decimation: the whole squared envelope, every lag
        z, fs_z, _ = _analytic_band_from_rfft(spec, n, fs, band_hz, True, dtype=np.complex64)
        n_e = z.size
    del spec
    e = z.real.astype(np.float64) ** 2 + z.imag.astype(np.float64) ** 2
    del z
    if m < n_e:
        ee = rfft_head(e - e.mean(), m // 2 + 1)  # the bins kept (dsp/_fft.py)
        e = sfft.irfft(ee, m) * (m / n_e)
        fs_z = fs_z * m / n_e
    return e, fs_z


def estimate_drift(
    e,
    fs: float,
    shaft_hz: float,
    orders: tuple[float, ...],
    *,
    slip: float = 0.03,
    max_drift: float = MAX_DRIFT,
    p_fa: float = 1e-3,
    curved: bool = True,
) -> DriftEstimate:
    """Slow speed drift (a ramp, and a bend of it) from the sharpness of the envelope's
    shaft-locked lines.

    The function is long for its documentation (this docstring is ~65 of its lines); the
    reading along a speed curve is :class:`_AngleReader`, the evidence :func:`_evidence`, the
    bend :func:`_bend`.

    Parameters
    ----------
    e : array_like, shape (N,)
        Squared envelope (any unit), sampled at ``fs``.
    fs : float
        Its sampling rate (Hz).
    shaft_hz : float
        Mean shaft speed over the record (Hz), as given or estimated.
    orders : tuple of float
        Orders whose lines are searched (the bearing's fault orders, ball-pass, shaft), each
        within ±``slip``.
    slip : float
        Relative half-width of each order window (rolling elements slip; 1–2 % typically).
    max_drift : float
        Largest |δ| searched.
    p_fa : float
        False-alarm probability of :attr:`DriftEstimate.significant` on a noise-only envelope.
    curved : bool
        Also search the quadratic part γ (a drift that speeds up, slows down or turns back
        within the record: a sine's half period, a parabola), |γ| ≤ 4·``max_drift`` (a bend
        γ spans γ/4 of the mean speed).

    Returns
    -------
    DriftEstimate

    Notes
    -----
    Speed model f(t) = f̄·(1 + δ·(u − ½) + γ·(u² − u + ⅙)), u = t/T (shifted Legendre
    polynomials 1 and 2: the mean stays f̄ and the two shapes are orthogonal over the record),
    shaft angle θ(t) = f̄·T·(u + δ·(u²/2 − u/2) + γ·(u³/3 − u²/2 + u/6)): any slow drift to
    second order. For every hypothesis on a grid (the highest order moves by half a bin per
    step of either shape) the envelope is resampled to uniform θ (computed order
    tracking, Fyfe & Munck 1997; the envelope is already low-passed below half the angular
    rate) and its Hann power spectrum p over orders taken. The drift is the hypothesis whose
    spectrum is most concentrated, max Σp²/(Σp)² over the orders 0.3 … highest searched (a
    line spread over m bins loses a factor m of its Σp²; no window edges, every line counts by
    its power), refined by a parabola through its neighbours: δ first (γ = 0), then γ at that
    δ, then δ again near it at that γ (coordinate ascent; the shapes are orthogonal, so one
    round suffices). The false-alarm threshold counts every (δ, γ) pair of the grid.
    The evidence: every local maximum inside an order window
    (±``slip``) is divided by the median of the bins within ±15 % of the window's order; under
    noise that ratio times ln 2 is ≈ Exp(1), so the family-wise threshold over M window bins
    and K drifts is ln(M·K/p_fa)/ln 2. ``gain_db`` compares the concentration around the
    sharpest window's line (its ±15 % floor region) at the drift with that at constant speed.
    Tacholess envelope order analysis of the same kind: Zhao, Lin, Xu & Lei, Sensors 13 (2013)
    10856; drift smearing the envelope lines: Kuzio, Zimroz & Wyłomańska, arXiv:2409.15492
    (2024).
    """
    fs = V.positive(fs, "fs")
    f0 = V.positive(shaft_hz, "shaft_hz")
    e = np.asarray(e, dtype=float)
    if e.ndim != 1 or e.size < 64:
        raise ParameterError("the envelope needs at least 64 samples")
    ords = np.asarray(sorted(float(o) for o in orders), dtype=float)
    if ords.size < 1 or not np.all(ords > 0):
        raise ParameterError(f"orders must be positive, got {orders!r}")
    n = e.size
    T = n / fs
    o_top = float(ords.max()) * (1 + slip)
    n_r = 2 ** math.ceil(math.log2(max(8.0, 2.5 * o_top * (1 + max_drift))))
    step = STEP_BINS / (float(ords.max()) * f0 * T)
    k_half = max(1, math.ceil(max_drift / step))
    # θ(T) = f̄·T for every δ (the ramp keeps the mean): one angle grid for all hypotheses
    grid = np.arange(0.0, f0 * T, 1.0 / n_r)
    m = grid.size
    o_ax = np.fft.rfftfreq(m, 1.0 / n_r)
    wins, floors = _windows(o_ax, ords, slip)
    n_bins = int(sum(w.size for w in wins))
    hann = _hann(m)  # numpy.hanning(m), built once per length
    ec = e - e.mean()
    band = (o_ax >= 0.3) & (o_ax <= o_top)

    rd = _AngleReader(ec, fs, f0, grid, hann, band, step)
    spectra, concentration = rd.spectra, rd.concentration

    k_d = _best_drift(concentration, k_half)
    n_steps = int(2 * k_half + 1)
    p0 = spectra(np.array([0.0]))
    # the evidence at the drift and at constant speed: each window's sharpest local maximum
    best, o_line, gain = _evidence(spectra(np.array([k_d])), p0, o_ax, wins, floors)
    g_hat = 0.0
    if curved:
        n_steps, bent = _bend(
            rd, k_d, k_half, step, max_drift, n_steps, gain, (p0, o_ax, wins, floors)
        )
        if bent is not None:
            k_d, g_hat, (best, o_line, gain) = bent
    d_hat = k_d * step
    thr = math.log(max(n_bins, 1) * n_steps / p_fa) / math.log(2.0)
    return DriftEstimate(
        drift=d_hat,
        line_order=o_line,
        peak_db=10 * math.log10(max(best, 1e-300)),
        threshold_db=10 * math.log10(thr),
        gain_db=10 * math.log10(max(gain, 1e-300)),
        smear_bins=o_line * f0 * T * _spread(d_hat, g_hat),
        n_steps=n_steps,
        curvature=g_hat,
    )


def _bend(
    rd: _AngleReader, k_d: float, k_half: int, step: float, max_drift: float, n_steps: int,
    gain: float, ev_args: tuple,
) -> tuple[int, tuple[float, float, tuple[float, float, float]] | None]:  # fmt: skip
    """:func:`estimate_drift`'s bend: γ at the drift ``k_d`` (steps of ``step``), then δ
    again near it at that γ; the number of hypotheses with the γ grid counted, and
    ``(k_d, γ, evidence)`` when the bend sharpens the line by ``BEND_GAIN_DB`` over
    ``gain`` (the straight ramp's), else None. ``ev_args``: :func:`_evidence`'s other
    arguments (the constant-speed spectrum, the order axis, the windows and floors)."""
    concentration = rd.concentration
    # γ at that δ; a unit of γ moves a line's phase by at most 0.0160 T of the order's
    # periods, a unit of δ by T/8: the step in γ is larger by their ratio
    step_g = step * 0.125 / BEND_PHASE
    kg_half = max(1, math.ceil(4 * max_drift / step_g))
    k_g = _best_drift(lambda kg: _conc_gamma(concentration, k_d, kg * step_g), kg_half)
    # δ again at that γ, searched finely around the first δ
    k_d2 = _best_drift(
        lambda kd: concentration(kd, k_g * step_g), COARSE, center=round(k_d),
        lo=-k_half, hi=k_half,
    )  # fmt: skip
    n_steps = int(n_steps * (2 * kg_half + 1))
    ev = _evidence(rd.spectra(np.array([k_d2]), k_g * step_g), *ev_args)
    # the bend is kept only when it sharpens the line beyond what the sub-bin position
    # of a line alone changes (BEND_GAIN_DB): a straight ramp stays straight
    if 10 * math.log10(max(ev[2], 1e-300) / max(gain, 1e-300)) >= BEND_GAIN_DB:
        return n_steps, (k_d2, k_g * step_g, ev)
    return n_steps, None


class _AngleReader:
    """The envelope ``ec`` (sampled at ``fs``) read along hypothesised speed curves: power
    spectra over orders (Hann window ``hann`` on the angle ``grid``) and their concentration
    Σp²/(Σp)² over the ``band`` of orders (the Notes of :func:`estimate_drift`)."""

    def __init__(self, ec, fs, f0, grid, hann, band, step) -> None:
        self.ec, self.fs, self.f0, self.grid = ec, fs, f0, grid
        self.hann, self.band, self.step = hann, band, step
        # the band of orders as a slice when it is one run of bins (o_ax is increasing, so
        # it always is): a view of the spectra instead of a masked copy, the same values
        on = np.flatnonzero(band)
        if on.size and on[-1] - on[0] + 1 == on.size:
            self.band = slice(int(on[0]), int(on[-1]) + 1)
        self.n = ec.size
        self.T = self.n / fs
        self.t_s = np.arange(self.n) / fs

    def spectra(
        self, ks: np.ndarray, gam=0.0, cols: np.ndarray | slice | None = None
    ) -> np.ndarray:
        """Power spectra over orders of the envelope read along δ = ks·step and γ = gam
        (one per row; gam a number or one per row); only the orders ``cols`` (a mask,
        indices or a slice) if given."""
        f0, T, grid, n = self.f0, self.T, self.grid, self.n
        d = np.asarray(ks, dtype=float) * self.step
        g = np.broadcast_to(np.asarray(gam, dtype=float), d.shape)
        if not g.any():
            # the time of each angle step: f̄(t + δ(t²/2T − t/2)) = θ, solved for t, i.e.
            # (−b1 + √(b1² + 4·a2·θ)) / (2·a2), and θ/b1 where a2 = 0 (in place: the same
            # operations, one array)
            a2 = (f0 * d / (2 * T))[:, None]
            b1 = (f0 * (1 - d / 2))[:, None]
            safe = np.where(a2 == 0, 1.0, a2)
            tq = (4 * a2) * grid
            tq += b1 * b1
            np.sqrt(tq, out=tq)
            tq -= b1
            tq /= 2 * safe
            flat = np.flatnonzero(a2[:, 0] == 0)
            if flat.size:
                tq[flat] = grid / b1[flat]
        else:
            t_s = self.t_s
            u = t_s / T
            lin, bend = u * u / 2 - u / 2, u**3 / 3 - u * u / 2 + u / 6
            tq = np.array(
                [
                    np.interp(grid, f0 * T * (u + dk * lin + gk * bend), t_s)
                    for dk, gk in zip(d, g, strict=True)
                ]
            )
        # linear interpolation ec[i]·(1 − fr) + ec[i + 1]·fr (u ≤ n − 1.000001: i + 1 < n),
        # in place
        u = tq
        u *= self.fs
        np.clip(u, 0.0, n - 1.000001, out=u)
        i = u.astype(np.int64)
        fr = u
        fr -= i
        ec = self.ec
        ea = ec[i + 1]
        ea *= fr
        np.subtract(1, fr, out=fr)
        lo = ec[i]
        lo *= fr
        ea += lo
        del lo, fr, i
        ea *= self.hann
        sp = sfft.rfft(ea, axis=1)
        return np.abs(sp if cols is None else sp[:, cols]) ** 2

    def concentration(self, ks: np.ndarray, gam=0.0) -> np.ndarray:
        """Σp²/(Σp)² over the band for each hypothesis (32 spectra at a time)."""
        ks = np.asarray(ks, dtype=float)
        g = np.broadcast_to(np.asarray(gam, dtype=float), ks.shape)
        out = np.empty(ks.size)
        for c0 in range(0, ks.size, 32):
            pb = self.spectra(ks[c0 : c0 + 32], g[c0 : c0 + 32], cols=self.band)
            out[c0 : c0 + 32] = np.sum(pb * pb, axis=1) / np.maximum(pb.sum(axis=1), 1e-300) ** 2
        return out


def _evidence(p_hyp, p0, o_ax, wins, floors) -> tuple[float, float, float]:
    """(sharpest window's peak over its floor, its order, the concentration of its floor
    region in ``p_hyp`` over that in the constant-speed ``p0``)."""
    p2 = np.vstack([p_hyp, p0])
    ratio, where = _window_peaks(p2, o_ax, wins, floors)
    kbest = int(np.argmax(ratio[0]))
    # how much the ramp sharpened that line: the concentration of its neighbourhood (the
    # window's floor region) at the drift over that at constant speed
    fl = floors[kbest]
    c2 = np.sum(p2[:, fl] ** 2, axis=1) / np.maximum(p2[:, fl].sum(axis=1), 1e-300) ** 2
    return float(ratio[0, kbest]), float(where[0, kbest]), float(c2[0] / max(c2[1], 1e-300))


def relative_speed(u, drift: float, curvature: float = 0.0) -> np.ndarray:
    """f(t)/f̄ = 1 + δ·(u − ½) + γ·(u² − u + ⅙) at the record fractions u = t/T: the drift
    model, a ramp plus a bend, each of zero mean over the record (so f̄ is the mean speed)."""
    u = np.asarray(u, dtype=float)
    return 1.0 + drift * (u - 0.5) + curvature * (u * u - u + 1.0 / 6.0)


def _spread(d: float, g: float) -> float:
    """(max − min)/f̄ of :func:`relative_speed` over u in [0, 1]."""
    r = relative_speed(np.linspace(0.0, 1.0, 201), d, g)
    return float(r.max() - r.min())


def _conc_gamma(concentration, k_d: float, gammas: np.ndarray) -> np.ndarray:
    """Concentration at the fixed δ step ``k_d`` for each γ of ``gammas``."""
    gammas = np.asarray(gammas, dtype=float)
    return concentration(np.full(gammas.size, k_d), gammas)


def _best_drift(
    concentration, k_half: int, *, center: int | None = None, lo: int = 0, hi: int = 0
) -> float:
    """The step (fractional, in fine steps) of the highest concentration: every COARSE-th
    step first (or, given ``center``, only the fine steps within ±``k_half`` of it inside
    [lo, hi]), then the fine steps around its best, refined by a parabola."""
    if center is None:
        lo, hi = -k_half, k_half
        coarse = np.arange(-k_half, k_half + 1, COARSE)
        cc = concentration(coarse)
        kc = int(coarse[int(np.argmax(cc))])
    else:
        kc = center
    fine = np.arange(max(lo, kc - COARSE), min(hi, kc + COARSE) + 1)
    score = np.log(np.maximum(concentration(fine), 1e-300))
    j0 = int(np.argmax(score))
    k_hat = float(fine[j0])
    if 0 < j0 < fine.size - 1:
        a, b, c = score[j0 - 1 : j0 + 2]
        den = a - 2 * b + c
        if den < 0:
            k_hat += float(np.clip(0.5 * (a - c) / den, -0.5, 0.5))
    return k_hat


def _windows(o_ax: np.ndarray, ords: np.ndarray, slip: float) -> tuple[list, list]:
    """Bin indices of each order window (±slip) and of its floor (±15 %, ≥ 25 bins)."""
    do = float(o_ax[1])
    wins, floors = [], []
    for o in ords:
        w = np.flatnonzero((o_ax >= o * (1 - slip)) & (o_ax <= o * (1 + slip)))
        half = max(FLOOR_REL * o, FLOOR_MIN_BINS * do)
        fl = np.flatnonzero((o_ax >= o - half) & (o_ax <= o + half))
        if w.size and fl.size >= 5:
            wins.append(w)
            floors.append(fl)
    if not wins:
        raise ParameterError("record too short: no order window holds a bin")
    return wins, floors


def _window_peaks(p: np.ndarray, o_ax: np.ndarray, wins: list, floors: list):
    """Per spectrum (row of ``p``) and window: the sharpest local maximum over the window's
    floor median, and its order (local maxima only: the skirt of a line just outside a
    window is no line in it)."""
    peak = np.zeros_like(p, dtype=bool)
    peak[:, 1:-1] = (p[:, 1:-1] >= p[:, :-2]) & (p[:, 1:-1] >= p[:, 2:])
    ratio = np.empty((p.shape[0], len(wins)))
    where = np.empty((p.shape[0], len(wins)))
    rows = np.arange(p.shape[0])
    for k, (w, fl) in enumerate(zip(wins, floors, strict=True)):
        r = p[:, w] / np.maximum(np.median(p[:, fl], axis=1, keepdims=True), 1e-300)
        r = np.where(peak[:, w], r, 0.0)
        j = np.argmax(r, axis=1)
        ratio[:, k] = r[rows, j]
        where[:, k] = o_ax[w][j]
    return ratio, where


__all__ = ["DriftEstimate", "estimate_drift", "squared_envelope_lowrate"]
