"""Candidate envelope bands: the fast-kurtogram band and the cepstrally pre-whitened band.

Each candidate is a :class:`Band` with its squared envelope spectrum and its impulsiveness
against a Gaussian null; the pipeline detects fault families in each and keeps the best.
Methods: Antoni (2007); Sawalhi & Randall (2011); Borghesani et al. (2013).
"""

from __future__ import annotations

import contextlib
import contextvars
import math
import threading
from collections.abc import Iterator
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from bearingdiag.diagnose._threads import Deferred, Either, Once, fill
from bearingdiag.diagnose.band_cells import (
    _above32,
    _any_cell,
    _cell_rule,
    _fast_half,
    _raw_kurtogram_input,
    _tree_levels,
    _z_bonferroni,
)
from bearingdiag.diagnose.config import AnalysisConfig
from bearingdiag.diagnose.random_part import (  # noqa: F401 (re-exported)
    RandomPart,
    random_part_ses,
    remove_discrete_lines,
    whiten,
)
from bearingdiag.dsp.whitening import without_shaft_lines
from bearingdiag.errors import ParameterError

if TYPE_CHECKING:
    from bearingdiag.dsp.envelope import SES


@dataclass(frozen=True)
class Band:
    """One candidate SES with how it was obtained."""

    method: str
    center_hz: float
    bandwidth_hz: float
    level: float | None
    kurtosis: float  # band impulsiveness statistic (kurtogram K or excess kurtosis)
    null_sigma: float  # std of that statistic under Gaussian noise
    alpha_hz: np.ndarray
    amplitude: np.ndarray
    dc: float
    resolution_hz: float
    #: the record's random part (discrete lines removed), from which the SES of the same band
    #: is computed on first use (:attr:`random_amplitude`), or None
    random_part: RandomPart | None = None
    #: the band is the best of this many cells by its families' own evidence (the targeted
    #: band, :mod:`~bearingdiag.diagnose.targeted`): its p-values are multiplied by it
    multiplicity: int = 1
    #: the targeted band's SES has isolated transients gated out: its exact edges, where the
    #: families a healthy bearing's vibration mimics are read without (targeted.read_ungated)
    gated_cell_hz: tuple[float, float] | None = None
    readings: int = 1  #: 2 where the transient gate changed a cell (targeted.searched)

    @property
    def z(self) -> float:
        return self.kurtosis / self.null_sigma if self.null_sigma > 0 else 0.0

    @property
    def random_amplitude(self) -> np.ndarray | None:
        """SES of this band from the record's random part, or None (no random part attached,
        or the band holds no more discrete lines than a continuous spectrum shows by chance).
        Computed on first use and kept: only a family that is detected and re-tested needs it
        (:func:`~bearingdiag.diagnose.families.random_part_gate`)."""
        return None if self.random_part is None else self.random_part.ses(self)


def candidate_bands(
    x: np.ndarray,
    fs: float,
    f_max: float,
    shaft_hz: float,
    opts: AnalysisConfig,
    *,
    spec: np.ndarray | None = None,
    families: list[Any] | None = None,
    gate: bool = False,
) -> tuple[dict[str, Band], Any, float, float]:
    """The candidate envelope bands of a record and their squared envelope spectra.

    Parameters
    ----------
    x : numpy.ndarray
        The record in m/s², mean removed.
    fs : float
        Sampling rate in Hz.
    f_max, shaft_hz : float
        Highest fault frequency and shaft frequency in Hz.
    opts : AnalysisConfig
    spec : numpy.ndarray, optional
        ``scipy.fft.rfft(x)`` when the caller has it already (the pipeline computes the
        record's spectrum once, :attr:`~bearingdiag.diagnose.prepare.Prepared.spectrum`); it
        is only read.
    families : list of FamilySpec, optional
        The fault families the ``targeted`` band is chosen for
        (:func:`~bearingdiag.diagnose.detect.family_specs`); without them it is not computed.
    gate : bool
        Gate transients out of the ``targeted`` band (:mod:`bearingdiag.dsp.transients`).

    Returns
    -------
    bands : dict
        Method (``kurtogram``, ``kurtogram-low``, ``kurtogram-cpw``, ``cpw``, ``targeted``) →
        :class:`Band`.
    kurtogram : Kurtogram or None
    f_lo_hz, alpha_max_hz : float
        Lower edge of the demodulation region and the highest cyclic frequency examined.

    References
    ----------
    Antoni, MSSP 21 (2007) 108 (fast kurtogram); Borghesani et al., MSSP 36 (2013) 370
    (cepstral pre-whitening); Randall & Antoni, MSSP 25 (2011) 485; Smith et al., MSSP 134
    (2019) 106302 (targeted band selection).
    """
    import scipy.fft as sfft

    f_lo = min(opts.min_band_factor * f_max, 0.4 * fs)
    alpha_max = 4.0 * f_max + (opts.detection.n_sidebands + 1) * shaft_hz
    n = x.size
    if spec is None:
        spec = sfft.rfft(x)
    # The pre-whitened band has no discrete part left to beat (every line is flattened to the
    # noise level), so it may start right above the cyclic frequencies the rule examines.
    f_lo_cpw = min(alpha_max, f_lo) if opts.cpw_low_band else f_lo
    unknown = [nm for nm in opts.bands if nm not in _BAND_METHODS]
    if unknown:
        raise ParameterError(
            f"unknown band method {unknown[0]!r} (kurtogram, kurtogram-low, kurtogram-cpw, cpw, "
            "targeted)"
        )
    # the pre-whitened, targeted and low bands queued on the second core while the raw
    # kurtogram band is computed here; this thread, done with it, takes the side pieces not
    # started yet, the last queued first (diagnose/_threads.py's Either). The same code on the
    # same inputs wherever a piece runs, so the same values (issue 16)
    side_args = (spec, n, fs, f_max, shaft_hz, alpha_max, f_lo, f_lo_cpw, opts, families, gate)
    white = _shared_white(spec) if {"kurtogram-cpw", "cpw"} & set(opts.bands) else None
    w_input = (Once(lambda: _whitened_input(white.get(), n, fs, f_lo_cpw, opts))
               if "kurtogram-cpw" in opts.bands else None)  # fmt: skip
    side = [
        (nm, Either(_side_band, nm, white, *side_args, w_input))
        for nm in _SIDE_ORDER
        if nm in opts.bands and (nm != "targeted" or families)
    ]
    raw: dict[str, Band] = {}
    kg_raw = kg_w = None
    try:
        if w_input is not None:  # here: the second thread reaches its piece last (the low
            w_input.get()  # tree is a side piece since session 24, so either thread may take it)
        if "kurtogram" in opts.bands:
            n_k = min(n, opts.kurtogram_max_samples)
            levels = None if opts.keep_artifacts else _tree_levels(n_k, fs, opts.nlevel, f_max)
            # a fast shaft's floor (capped at 0.4 fs) may leave the tree no eligible cell: then
            # neither its input nor its map is computed (the band is the same: the whole
            # spectrum, no impulsiveness measured); the map is kept for the plots
            xk = (
                np.empty(n_k, dtype=np.float32)
                if levels is not None and not _any_cell(levels, _cell_rule(fs, f_lo, None))
                else _raw_kurtogram_input(spec, n, fs, f_lo, opts)
            )
            raw["kurtogram"], kg_raw = _kurtogram_band(
                xk, spec, n, fs, f_max, alpha_max, opts, f_lo, skip_empty=not opts.keep_artifacts
            )
            del xk
        fill()  # the caller's deferred pieces, if any are left, before the side pieces
        side_bands: dict[str, Band] = {}
        for nm, piece in reversed(side):  # the last queued first: the lane works from the front
            band, kg = piece.result()
            if band is not None:
                side_bands[nm] = band
            if kg is not None:
                kg_w = kg
    finally:
        for _, piece in side:
            piece.join(run=False)
    both = {**raw, **side_bands}
    bands = {nm: both[nm] for nm in opts.bands if nm in both}
    if opts.detection.line_p > 0:
        bands = random_part_ses(
            bands, spec, n, fs, alpha_max, opts.detection.line_p, opts.detection.joint.confirm_p
        )
    del spec
    return bands, (kg_raw if kg_raw is not None else kg_w), f_lo, alpha_max


_BAND_METHODS = ("kurtogram", "kurtogram-low", "kurtogram-cpw", "cpw", "targeted")


#: the side pieces in the order they are queued on the second thread (diagnose/_threads.py):
#: the low band last, taken by the first thread free (the calling thread's raw kurtogram
#: outlasted the second thread's three pieces by ~12 ms of CPU; session 24's timeline)
_SIDE_ORDER = ("cpw", "targeted", "kurtogram-cpw", "kurtogram-low")


class _SharedWhite:
    """:func:`whiten` of the record's spectrum, computed once by the first of the pieces that
    asks (on either thread) and only read then (in double: the streamed analysis,
    diagnose/streaming.py, demodulates the same whitened spectrum)."""

    def __init__(self, spec: np.ndarray) -> None:
        self._spec: np.ndarray | None = spec
        self._white: np.ndarray | None = None
        self._lock = threading.Lock()

    def get(self) -> np.ndarray:
        with self._lock:
            if self._white is None:
                self._white = whiten(self._spec)
                self._white.flags.writeable = False
                self._spec = None
            return self._white


#: the whitened spectrum started ahead by :func:`whitened_ahead`: (its spectrum, the shared
#: computation)
_AHEAD: contextvars.ContextVar[tuple[np.ndarray, _SharedWhite] | None] = contextvars.ContextVar(
    "bearingdiag_white_ahead", default=None
)


@contextlib.contextmanager
def whitened_ahead(spec: np.ndarray) -> Iterator[None]:
    """Within this block (one analysis) :func:`whiten` of the record's spectrum ``spec`` is
    a :class:`~bearingdiag.diagnose._threads.Deferred` piece of the calling thread: it runs at
    the first fill point, where that thread waits for the speed stage's drift search on the
    second one, and :func:`candidate_bands` of that same array reads it (the same
    computation, only earlier: the same values). Where no fill point runs it, the band stage
    computes it when first asked, as before."""
    shared = _SharedWhite(spec)
    Deferred(shared.get)  # registered for the lane's fill points (nothing outside a lane)
    token = _AHEAD.set((spec, shared))
    try:
        yield
    finally:
        _AHEAD.reset(token)


def _shared_white(spec: np.ndarray) -> _SharedWhite:
    """The whitened spectrum of ``spec`` started ahead (:func:`whitened_ahead`), if it was
    for this very array, else a new one."""
    ahead = _AHEAD.get()
    return ahead[1] if ahead is not None and ahead[0] is spec else _SharedWhite(spec)


def _side_band(
    name: str,
    white: _SharedWhite | None,
    spec: np.ndarray,
    n: int,
    fs: float,
    f_max: float,
    shaft_hz: float,
    alpha_max: float,
    f_lo: float,
    f_lo_cpw: float,
    opts: AnalysisConfig,
    families: list[Any] | None = None,
    gate: bool = False,
    w_input: Once | None = None,
) -> tuple[Band | None, Any]:
    """A band of :func:`candidate_bands` but the raw one (``kurtogram-cpw``, ``cpw``,
    ``targeted``, ``kurtogram-low``), and the whitened kurtogram for ``kurtogram-cpw`` (else
    None); ``white``, ``w_input``: the shared whitened spectrum and kurtogram input."""
    if name == "kurtogram-cpw":
        # the kurtogram of the pre-whitened signal (discrete part removed): every band
        # above the cyclic frequencies examined is eligible (issue 14.2, methods.md §4)
        return whitened_kurtogram_band(spec, n, fs, f_max, alpha_max, f_lo_cpw, opts,
                                       white=white.get(), xk=w_input and w_input.get())  # fmt: skip
    if name == "cpw":
        return _cpw_band(spec, n, fs, f_lo_cpw, alpha_max, white=white.get()), None
    if name == "targeted" and families:
        return targeted_band(spec, n, fs, families, f_lo, alpha_max, shaft_hz, opts, gate), None
    if name == "kurtogram-low":
        return low_kurtogram_band(spec, n, fs, f_max, shaft_hz, alpha_max, f_lo, opts), None
    return None, None


def targeted_band(
    spec: np.ndarray,
    n: int,
    fs: float,
    families: list[Any],
    f_lo: float,
    alpha_max_hz: float,
    shaft_hz: float,
    opts: AnalysisConfig,
    gate: bool = False,
) -> Band | None:
    """:func:`~bearingdiag.diagnose.targeted.targeted_cell` as a band: ``multiplicity`` M, its
    kurtosis against one band's null (not chosen for it), ``gated_cell_hz`` if gated."""
    from bearingdiag.diagnose.targeted import targeted_cell

    got = targeted_cell(spec, n, fs, families, f_lo, alpha_max_hz, shaft_hz, opts.detection, gate)
    if got is None:
        return None
    (lo, hi), m, ses, readings = got
    band = replace(_band_of_ses("targeted", ses, lo, hi, n, fs, multiplicity=m), readings=readings)
    return replace(band, gated_cell_hz=(lo, hi)) if ses.gated_windows else band


def low_kurtogram_band(
    spec: np.ndarray,
    n: int,
    fs: float,
    f_max: float,
    shaft_hz: float,
    alpha_max_hz: float,
    floor_hz: float,
    opts: AnalysisConfig,
) -> Band | None:
    """The most impulsive band below the demodulation floor, and its SES with the
    shaft-synchronous lines removed (issue 14.2; methods.md §4, item 4).

    A slow, wide defect (a ball takes ~0.3 ms to cross a 0.5 mm spall at 1800 rpm) rings
    only the low structural modes, below ``floor_hz`` (``min_band_factor`` × the highest fault
    frequency), where the deterministic part of the record lives too. That part is not
    impulsive: shaft harmonics and a healthy bearing's varying compliance are sums of lines,
    whose complex envelope has a kurtosis at or below the Gaussian 0, so it cannot make a band
    win the kurtogram or pass the impulsiveness gate (§5 of methods.md) — impacts can. What it
    can do is put its beats into the chosen band's envelope spectrum; so

    * the SES is taken after the shaft-synchronous lines are removed
      (:func:`without_shaft_lines`: the subtraction of the synchronous average),
    * an outer-race series there is a healthy bearing's varying compliance and no evidence
      (:func:`~bearingdiag.diagnose.detect.varying_compliance_rule`), and under a rotating
      load every family must survive the random-part re-test
      (:func:`~bearingdiag.diagnose.families.random_part_gate`).

    The band is chosen by Antoni's fast kurtogram of the record band-limited to
    [``alpha_max_hz``, ``floor_hz``] (ideal FFT filter) and decimated by the Fourier method by
    the largest 2^m that keeps the Nyquist frequency ≥ 1.25 × ``floor_hz`` (so its cells are
    those of the full-rate tree's low branch): the band above the floor keeps its own kurtogram
    unchanged, and this one costs a fraction of it; above fs/5 (a fast shaft) no 2^m ≥ 2 does,
    and the record is resampled to the shortest fast length whose Nyquist frequency is
    ≥ 1.25 × ``floor_hz`` (the full rate where the floor is capped at 0.4 fs). Eligible cells
    lie at least half in [``alpha_max_hz``, ``floor_hz``) and touch neither 0 nor the Nyquist
    frequency; no fault line examined lies
    inside them. The cell's impulsiveness is judged against the Bonferroni z over the tree's
    own M cells, as the kurtogram band's is. None if the region is empty or has no eligible cell.

    References
    ----------
    Antoni, MSSP 21 (2007) 108; Randall & Antoni, MSSP 25 (2011) 485, §2.2 and §3.2;
    Sawalhi & Randall, MSSP 22 (2008) 1924 (varying compliance; slow impacts of wide spalls).
    """
    import scipy.fft as sfft

    if not alpha_max_hz < floor_hz:
        return None
    df = fs / n
    # decimate by 2^m, the largest that keeps the Nyquist frequency ≥ 1.25 × the floor (the
    # full-rate tree's low branch); above fs/5 no 2^m ≥ 2 does, and the record is resampled
    # to the shortest fast even length that does (at most the full rate): the modes no other
    # raw band reaches, at the cost of the band they lie in
    m = math.floor(math.log2(fs / 2 / (1.25 * floor_hz)))
    if m >= 1:
        i_nyq = round(n / 2 ** (m + 1))
        if i_nyq >= spec.size - 1:
            return None
    else:
        i_nyq = min(_fast_half(math.ceil(1.25 * floor_hz / df)), spec.size - 1)
    n_d = 2 * i_nyq  # the decimated record: same duration, Nyquist at bin i_nyq
    fs_d = n_d * df
    lp = np.zeros(i_nyq + 1, dtype=spec.dtype)
    i0, i1 = math.ceil(alpha_max_hz / df), min(math.floor(floor_hz / df), i_nyq)
    lp[i0 : i1 + 1] = spec[i0 : i1 + 1]
    n_k = max(math.ceil(min(n, opts.kurtogram_max_samples) * n_d / n), 256)
    xd = sfft.irfft(lp, n=n_d)[:n_k]
    del lp
    band, _ = _kurtogram_band(
        xd, spec, n, fs, f_max, alpha_max_hz, opts, alpha_max_hz, f_hi=floor_hz,
        method="kurtogram-low", fs_tree=fs_d, nlevel=None,
        ses_spec=lambda hi: without_shaft_lines(spec, n, fs, shaft_hz, hi, opts.detection.line_p),
    )  # fmt: skip
    return band


def _kurtogram_band(
    xk: np.ndarray,
    spec: np.ndarray,
    n: int,
    fs: float,
    f_max: float,
    alpha_max_hz: float,
    opts: AnalysisConfig,
    f_lo: float = 0.0,
    *,
    f_hi: float | None = None,
    method: str = "kurtogram",
    ses_spec: Any = None,
    fs_tree: float | None = None,
    nlevel: int | str | None = "opts",
    skip_empty: bool = False,
) -> tuple[Any, Any]:
    """The fast-kurtogram band (Antoni 2007) and its SES, with the band's impulsiveness.

    The kurtogram is computed on ``xk`` (the high-passed record, at most
    ``kurtogram_max_samples`` long: band *selection* needs seconds, not minutes, of data);
    the SES of the chosen band uses the whole record's spectrum ``spec``.
    Under Gaussian noise K = E|c|⁴/(E|c|²)² − 2 of a node of N_node complex samples has a
    standard deviation of about 2/√N_node; the tree's nodes are oversampled by about 2, so
    σ = 2√(2/N_node) is used, and the maximum over M cells is judged against the Bonferroni
    z over M (α = 1 %): ``Band.z`` ≥ ``impulsive_z`` means "more impulsive than the largest
    of M Gaussian cells".

    ``f_hi`` bounds the eligible region from above as ``f_lo`` does from below (None when no
    cell is eligible then); ``fs_tree`` is the sampling rate of ``xk`` when it was decimated
    (default ``fs``), ``nlevel`` the tree depth (default ``opts.nlevel``), ``ses_spec(hi)``
    the spectrum to demodulate instead of ``spec``. ``skip_empty``: where no cell of the
    tree is eligible the map is not computed (the Kurtogram returned is None; the band is the
    whole spectrum with no impulsiveness measured, as with the map).
    """
    from bearingdiag.dsp.envelope import ses_from_rfft
    from bearingdiag.dsp.kurtogram_select import kurtogram_select

    fs_k = fs if fs_tree is None else fs_tree
    depth = opts.nlevel if nlevel == "opts" else nlevel
    eligible = _cell_rule(fs_k, f_lo, f_hi)
    levels = _tree_levels(xk.size, fs_k, depth, f_max) if skip_empty else None
    if levels is not None and not _any_cell(levels, eligible):
        # no cell can be chosen (a fast shaft's floor at 0.4 fs): the map is not computed
        kg, best = None, None
    else:
        # the map in single precision, the most impulsive eligible cell and its K in double
        # (identical to the double-precision map's choice: dsp/kurtogram_select.py)
        kg, best = kurtogram_select(xk, fs_k, depth, max_fault_hz=f_max, eligible=eligible)
        levels = kg.levels
    best_k, best_lv, lo, hi = -1.0, 0.0, 0.0, fs_k / 2
    if best is not None:
        best_lv, i, best_k = best
        bw = fs_k / 2 / round(2.0**best_lv)
        lo, hi = max(i * bw, f_lo), (i + 1) * bw
    n_node = max(xk.size / 2.0**best_lv, 16.0)
    if f_hi is not None:
        if best_k < 0:
            return None, kg  # no eligible cell in [f_lo, f_hi)
        # the band stops at f_hi too, and its kurtosis has the null of the part of the cell
        # that holds signal (the record was band-limited to [f_lo, f_hi])
        cell = fs_k / 2 / round(2.0**best_lv)
        hi = min(hi, f_hi)
        n_node = max(n_node * (hi - lo) / cell, 16.0)
    if ses_spec is not None:
        spec = ses_spec(hi)
    ses = ses_from_rfft(spec, n, fs, (lo, hi), alpha_max_hz=alpha_max_hz)
    n_cells = int(sum(round(2.0**lv) for lv in levels))
    sigma = 2.0 * math.sqrt(2.0 / n_node)
    band = Band(
        method=method,
        center_hz=(lo + hi) / 2,
        bandwidth_hz=hi - lo,
        level=best_lv,
        kurtosis=max(best_k, 0.0),
        null_sigma=sigma * _z_bonferroni(n_cells) / opts.impulsive_z,
        alpha_hz=ses.alpha_hz,
        amplitude=ses.amplitude,
        dc=ses.dc,
        resolution_hz=fs / n,
    )
    return band, kg


def whitened_kurtogram_band(
    spec: np.ndarray,
    n: int,
    fs: float,
    f_max: float,
    alpha_max_hz: float,
    f_lo: float,
    opts: AnalysisConfig,
    *,
    white: np.ndarray | None = None,
    xk: np.ndarray | None = None,
) -> tuple[Band, Any]:
    """The fast-kurtogram band of the cepstrally pre-whitened record and its SES.

    The raw record's kurtogram must stay above a fixed floor (15 × the highest fault
    frequency): below it the discrete part — shaft harmonics, a loaded healthy bearing's
    varying-compliance vibration — beats in any envelope. Pre-whitening flattens each discrete
    line to the level of one noise bin, so a band is then chosen for its impulsiveness alone
    (Antoni 2007) anywhere above the cyclic frequencies the detection examines.

    Parameters
    ----------
    spec : numpy.ndarray
        rfft of the (mean-removed) record, length ``n // 2 + 1``.
    n, fs : int, float
        Record length (samples) and sampling rate (Hz).
    f_max, alpha_max_hz : float
        Highest fault frequency and highest cyclic frequency examined (Hz).
    f_lo : float
        Lowest eligible band edge (Hz).
    opts : AnalysisConfig
    white : numpy.ndarray, optional
        :func:`whiten` of ``spec`` when the caller has it already (only read).
    xk : numpy.ndarray, optional
        :func:`_whitened_input` of ``white`` when the caller has it already (only read).

    Returns
    -------
    (Band, Kurtogram)
        The band is labelled ``"kurtogram-cpw"``; its SES is that of the whitened spectrum.
    """
    white = whiten(spec) if white is None else white
    xk = _whitened_input(white, n, fs, f_lo, opts) if xk is None else xk
    band, kg = _kurtogram_band(xk, white, n, fs, f_max, alpha_max_hz, opts, f_lo)
    return replace(band, method="kurtogram-cpw"), kg


def _whitened_input(
    white: np.ndarray, n: int, fs: float, f_lo: float, opts: AnalysisConfig
) -> np.ndarray:
    """The whitened record above ``f_lo``, its start: the whitened kurtogram's input, in
    single precision as its map (a complex64 irfft takes half the time), ``white`` only read
    (the pre-whitened band may read it at once). Band *selection* on a quarter of the raw
    kurtogram's samples: the whitened record has no strong lines to resolve."""
    import scipy.fft as sfft

    i_lo = math.ceil(f_lo * n / fs)
    n_k = min(n, opts.kurtogram_max_samples // 4)
    xk = sfft.irfft(_above32(white, i_lo), n=n, overwrite_x=True)
    if n_k < n:  # the start only: the rest is not kept while the kurtogram runs
        xk = xk[:n_k].copy()
    return xk


def _cpw_band(
    spec: np.ndarray,
    n: int,
    fs: float,
    f_lo: float,
    alpha_max_hz: float,
    *,
    white: np.ndarray | None = None,
) -> Band:
    """Cepstral pre-whitening (X/|X|, Sawalhi & Randall 2011; Borghesani et al. 2013) and
    the SES of everything above ``f_lo``. Its impulsiveness is the complex-envelope kurtosis,
    whose Gaussian null has σ ≈ 2/√N_band (N_band independent complex samples). ``white``:
    :func:`whiten` of ``spec`` when the caller has it already."""
    from bearingdiag.dsp.envelope import ses_from_rfft

    if white is None:
        white = whiten(spec)
    ses = ses_from_rfft(white, n, fs, (f_lo, fs / 2), alpha_max_hz=alpha_max_hz, dtype=np.complex64)
    return _band_of_ses("cpw", ses, f_lo, fs / 2, n, fs)


def _band_of_ses(
    method: str, ses: SES, lo: float, hi: float, n: int, fs: float, *, multiplicity: int = 1
) -> Band:
    """A band [lo, hi] Hz not chosen for its kurtosis, from its SES: its impulsiveness is the
    complex-envelope kurtosis against one band's Gaussian null, σ = 2/√N with N = the band's
    independent complex samples (bandwidth × duration, at least 16)."""
    n_band = max((hi - lo) * n / fs, 16.0)
    return Band(
        method=method,
        center_hz=(lo + hi) / 2,
        bandwidth_hz=hi - lo,
        level=None,
        kurtosis=ses.envelope_kurtosis,
        null_sigma=2.0 / math.sqrt(n_band),
        alpha_hz=ses.alpha_hz,
        amplitude=ses.amplitude,
        dc=ses.dc,
        resolution_hz=fs / n,
        multiplicity=multiplicity,
    )


def _most_impulsive(bands: dict[str, Band]) -> Band:
    return max(bands.values(), key=lambda b: b.z)
