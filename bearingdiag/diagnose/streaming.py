"""Long recordings in bounded memory: block-wise analysis with averaged spectra (issue 16).

A recording longer than :attr:`StreamConfig.above_samples` is not read whole. One block of
:attr:`StreamConfig.block_samples` samples from the middle of the record (the representative
block) goes through :func:`bearingdiag.diagnose.pipeline.analyze` exactly as a short record does:
speed, corrected frequencies, band selection (kurtogram, pre-whitening floor), ISO zone. The
squared envelope spectra of the bands it chose are then averaged over every block of the record
(Welch-style averaging of the SES magnitude over non-overlapping segments, Randall & Antoni 2011
§3.3; the spectral resolution is that of one block) and the detection and severity run on those
averages. Time-domain indicators are accumulated block by block (pooled moments over the whole
record) and reported per block as a trend within the recording. Peak memory depends on the block
length, not on the record's.

A record at or below the threshold takes the in-memory path unchanged.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from bearingdiag.diagnose.config import WHITENED_METHODS, AnalysisConfig, StreamConfig
from bearingdiag.io.blocks import BlockSource, open_blocks
from bearingdiag.io.dropout import RunTracker
from bearingdiag.report import result as rr
from bearingdiag.report.result import Result


@dataclass(frozen=True)
class BlockIndicators(rr.Block):
    """Indicators of one block of a long recording (a trend within the recording)."""

    start_s: float
    rms_m_s2: float | None
    peak_m_s2: float | None
    crest_factor: float
    kurtosis: float


@dataclass(frozen=True)
class StreamedIndicators(rr.Indicators):
    """The indicators of a streamed recording: pooled over all blocks, plus each block's.

    The JSON ``indicators`` block then carries ``blocks`` beyond result schema /1.
    """

    blocks: tuple[BlockIndicators, ...] = ()


def open_long(
    path: Any,
    *,
    fs: float | None = None,
    channel: str | int | None = None,
    unit: str | None = None,
    sensitivity: Any = None,
    stream: StreamConfig | None = None,
) -> BlockSource | None:
    """The recording as a :class:`~bearingdiag.io.blocks.BlockSource` when it is long enough
    to be streamed (a channel above ``stream.above_samples`` samples, any format but a
    compressed MAT v5 variable), else None.

    Parameters
    ----------
    path : str or os.PathLike
        The recording.
    fs, channel, unit, sensitivity
        As :func:`bearingdiag.io.read`.
    stream : StreamConfig, optional
        When to stream and the block length.

    Returns
    -------
    BlockSource or None
    """
    cfg = stream or StreamConfig()
    return open_blocks(
        path,
        head_samples=cfg.block_samples,
        fs=fs,
        channel=channel,
        unit=unit,
        sensitivity=sensitivity,
        above_samples=cfg.above_samples,
    )


class _Pooled:
    """Sums over the whole record for the pooled time-domain indicators."""

    def __init__(self) -> None:
        self.n = 0
        self.s1 = self.s2 = self.s3 = self.s4 = self.s_abs = self.s_sqrt = 0.0
        self.hi, self.lo = -math.inf, math.inf
        self.crossings = 0

    def add(self, x: np.ndarray) -> None:
        ax = np.abs(x)
        x2 = x * x
        self.n += x.size
        self.s1 += float(np.sum(x))
        self.s2 += float(np.sum(x2))
        # einsum, not BLAS's threaded dot (dsp/indicators.py says why)
        self.s3 += float(np.einsum("i,i->", x2, x))
        self.s4 += float(np.einsum("i,i->", x2, x2))
        self.s_abs += float(np.sum(ax))
        self.s_sqrt += float(np.sum(np.sqrt(ax)))
        self.hi, self.lo = max(self.hi, float(np.max(x))), min(self.lo, float(np.min(x)))
        self.crossings += int(np.count_nonzero(np.signbit(x[1:]) != np.signbit(x[:-1])))

    def as_dict(self, fs: float) -> dict[str, float]:
        n = self.n
        mu = self.s1 / n
        m2 = self.s2 / n - mu * mu
        m3 = self.s3 / n - 3 * mu * self.s2 / n + 2 * mu**3
        m4 = self.s4 / n - 4 * mu * self.s3 / n + 6 * mu * mu * self.s2 / n - 3 * mu**4
        rms = math.sqrt(max(m2, 0.0))
        peak = max(self.hi - mu, mu - self.lo)
        # |x| sums are of the block-wise mean-removed samples (their overall mean is ~0)
        mean_abs, sqrt_mean = self.s_abs / n, self.s_sqrt / n
        kurt = m4 / m2**2 if m2 > 0 else float("nan")

        def ratio(a: float, b: float) -> float:
            return a / b if b > 0 else float("nan")

        return {
            "rms": rms,
            "peak": peak,
            "crest_factor": ratio(peak, rms),
            "kurtosis": kurt,
            "excess_kurtosis": kurt - 3.0,
            "skewness": m3 / m2**1.5 if m2 > 0 else float("nan"),
            "impulse_factor": ratio(peak, mean_abs),
            "shape_factor": ratio(rms, mean_abs),
            "clearance_factor": ratio(peak, sqrt_mean**2),
            "zero_crossing_rate_hz": self.crossings * fs / n,
            "mean": mu,
            "n": n,
        }


class _Averager:
    """The pipeline's band hook: the chosen bands' SES averaged over every block."""

    def __init__(self, src: BlockSource, block: int, to_ms2: float) -> None:
        self.src, self.block, self.to_ms2 = src, block, to_ms2
        self.trend: list[dict[str, float]] = []
        self.pooled = _Pooled()
        self.runs = RunTracker(src.fs)  # a dropout anywhere in the record (io.dropout)
        self.n_blocks = 0

    curve: Any = None  # the record's speed profile (t = 0 at the record's start), if given

    def _blocks(self, fs: float):
        """Every block (m/s², mean removed) with its rfft; pools the indicators on the way."""
        import scipy.fft as sfft

        from bearingdiag.dsp.indicators import indicators

        n = self.block
        covered = 0
        for start, x in self.src.blocks(n):
            skip = covered - start if start < covered else 0  # the last block overlaps
            self.runs.add(start + skip, x[skip:])  # as read: a run spans the block edges
            if self.to_ms2 != 1.0:
                x *= self.to_ms2
            x -= x.mean()
            new = x[covered - start :] if start < covered else x  # the last block overlaps
            self.pooled.add(new)
            covered = start + n
            ind = indicators(x, fs)
            self.trend.append(
                {
                    "start_s": start / fs,
                    "rms": ind.rms,
                    "peak": ind.peak,
                    "crest_factor": ind.crest_factor,
                    "kurtosis": ind.kurtosis,
                }
            )
            spec = sfft.rfft(x)
            del x
            yield start, spec
            self.n_blocks += 1

    def __call__(self, bands: dict[str, Any], fs: float) -> dict[str, Any]:
        from bearingdiag.diagnose.bands import whiten
        from bearingdiag.dsp.envelope import ses_from_rfft

        n = self.block
        sums = {k: np.zeros_like(b.amplitude, dtype=np.float64) for k, b in bands.items()}
        dcs = dict.fromkeys(bands, 0.0)
        kurt = dict.fromkeys(bands, 0.0)
        for _start, spec in self._blocks(fs):
            wanted = any(b.method in WHITENED_METHODS for b in bands.values())
            white = whiten(spec) if wanted else None
            for name, b in bands.items():
                lo, hi = b.center_hz - b.bandwidth_hz / 2, b.center_hz + b.bandwidth_hz / 2
                # each band's SES from the spectrum it was chosen on, as on a single record:
                # the pre-whitened one for "cpw" and "kurtogram-cpw" (bands.py)
                if b.method == "cpw":
                    ses = ses_from_rfft(white, n, fs, (lo, fs / 2), dtype=np.complex64)
                elif b.method == "kurtogram-cpw":
                    ses = ses_from_rfft(white, n, fs, (lo, hi))
                else:
                    ses = ses_from_rfft(spec, n, fs, (lo, hi))
                k = sums[name].size
                sums[name] += ses.amplitude[:k]
                dcs[name] += ses.dc
                kurt[name] += ses.envelope_kurtosis
        m = max(self.n_blocks, 1)
        out = {}
        for name, b in bands.items():
            upd: dict[str, Any] = {"amplitude": sums[name] / m, "dc": dcs[name] / m}
            if b.method == "cpw":  # its impulsiveness is the envelope kurtosis: averaged too
                upd["kurtosis"] = kurt[name] / m
            out[name] = replace(b, **upd)
        return out

    def orders(self, bands: dict[str, Any], fs: float, max_order: float) -> dict[str, Any]:
        """The pipeline's order-domain hook (a speed profile given): each block's squared
        envelope order spectrum along its own stretch of the profile, averaged over every block
        on the first block's order axis (the lines sit at the same orders in every block)."""
        from bearingdiag.diagnose.order_domain import order_band

        n = self.block
        out: dict[str, Any] = {}
        sums: dict[str, np.ndarray] = {}
        for start, spec in self._blocks(fs):
            curve = shift_curve(self.curve, start / fs)
            for name, b in bands.items():
                ob = order_band(b, spec, n, fs, curve, max_order, whiten=name in WHITENED_METHODS)
                if name not in out:
                    out[name] = ob
                    sums[name] = np.zeros(ob.alpha_hz.size)
                ref = out[name].alpha_hz
                sums[name] += np.interp(ref, ob.alpha_hz, ob.amplitude, right=0.0)
        m = max(self.n_blocks, 1)
        return {k: replace(b, amplitude=sums[k] / m) for k, b in out.items()}


def shift_curve(curve: Any, t0_s: float) -> Any:
    """A speed curve whose t = 0 is the record's ``t0_s`` (a block starting there)."""
    from bearingdiag.dsp.speed import SpeedCurve

    return SpeedCurve(
        curve.time_s - t0_s, curve.rpm, curve.source, curve.confidence, curve.lost, curve.method
    )


def _representative_block(src: BlockSource, n: int) -> tuple[int, np.ndarray]:
    """The block the speed and bands are chosen on: the middle one, or where it holds one value
    (a dropout), the nearest block that carries vibration; the middle one again when none does
    (then the record is dead and the analysis refuses it as a constant signal)."""
    mid = max((src.frames - n) // 2, 0)
    x = src.read(mid, n)
    if x.size == 0 or np.any(x != x[0]):
        return mid, x
    for k in range(1, src.frames // max(n, 1) + 1):
        for start in (mid - k * n, mid + k * n):
            start = min(max(start, 0), max(src.frames - n, 0))
            y = src.read(start, n)
            if y.size and np.any(y != y[0]):
                return start, y
    return mid, x


def analyze_blocks(
    src: BlockSource,
    bearing: Any = None,
    rpm: float | None = None,
    *,
    stream: StreamConfig | None = None,
    config: AnalysisConfig | None = None,
    **kwargs: Any,
) -> Result:
    """Diagnose a long recording block by block, in memory independent of its length.

    Parameters
    ----------
    src : BlockSource
        From :func:`open_long`.
    bearing, rpm
        As :func:`bearingdiag.diagnose.pipeline.analyze`.
    stream : StreamConfig, optional
        When to stream and the block length.
    **kwargs
        Further arguments of :func:`bearingdiag.diagnose.pipeline.analyze` (loads, clearance,
        analysis options).

    Returns
    -------
    Result
        As for a short record, with ``source`` describing the whole recording, ``indicators``
        pooled over it plus ``indicators["blocks"]`` (per-block rms, peak, crest factor,
        kurtosis: the trend within the recording) and a warning saying how it was analysed.

    References
    ----------
    Randall & Antoni, MSSP 25 (2011) 485 (SES averaging); Welch, IEEE Trans. AU-15 (1967) 70.
    """
    from bearingdiag.diagnose.pipeline import analyze

    cfg = stream or (config.stream if config is not None else StreamConfig())
    n = min(cfg.block_samples, src.frames)
    mid, x_rep = _representative_block(src, n)
    rep = replace(src.head, x=x_rep)
    to_ms2 = 1.0
    if src.head.unit == "g":
        from bearingdiag.io.recording import STANDARD_GRAVITY_MS2

        to_ms2 = STANDARD_GRAVITY_MS2
    avg = _Averager(src, n, to_ms2)
    if kwargs.get("rpm_profile") is not None:  # the block is analysed at its own speeds
        avg.curve = kwargs["rpm_profile"]
        kwargs = {**kwargs, "rpm_profile": shift_curve(avg.curve, mid / src.fs)}
    res = analyze(rep, bearing, rpm=rpm, ses_average=avg, config=config, **kwargs)
    fs = src.fs
    pooled = avg.pooled.as_dict(fs)
    dims = res.indicators.rms_m_s2 is not None  # None: unit unknown (counts)
    trend = tuple(
        BlockIndicators(
            start_s=t["start_s"],
            rms_m_s2=t["rms"] if dims else None,
            peak_m_s2=t["peak"] if dims else None,
            crest_factor=t["crest_factor"],
            kurtosis=t["kurtosis"],
        )
        for t in avg.trend
    )
    ind = StreamedIndicators(
        rms_m_s2=pooled["rms"] if dims else None,
        peak_m_s2=pooled["peak"] if dims else None,
        mean_m_s2=pooled["mean"] if dims else None,
        crest_factor=pooled["crest_factor"],
        kurtosis=pooled["kurtosis"],
        excess_kurtosis=pooled["excess_kurtosis"],
        skewness=pooled["skewness"],
        impulse_factor=pooled["impulse_factor"],
        shape_factor=pooled["shape_factor"],
        clearance_factor=pooled["clearance_factor"],
        zero_crossing_rate_hz=pooled["zero_crossing_rate_hz"],
        n_samples=int(pooled["n"]),
        amplitude_unit=res.indicators.amplitude_unit,
        blocks=trend,
    )
    source = replace(res.source, n_samples=int(src.frames), duration_s=src.frames / fs)
    operating = _whole_record_speed(res.operating, avg.curve, src.frames / fs, mid / fs)
    note = (
        f"long record ({src.frames / fs:.1f} s): analysed in {avg.n_blocks} blocks of "
        f"{n / fs:.2f} s; speed and bands from the block at {mid / fs:.1f} s, spectra averaged "
        "over all blocks, indicators pooled (per-block trend in indicators.blocks)"
    )
    # the representative block's own dropout check is superseded by the whole record's
    warnings = tuple(w for w in res.warnings if not w.startswith(("sidecar n_samples", "dropout:")))
    warnings = (*warnings, *avg.runs.warnings(fs))
    return replace(
        res, source=source, indicators=ind, operating=operating, warnings=(*warnings, note)
    )


def _whole_record_speed(operating: Any, curve: Any, duration_s: float, block_s: float) -> Any:
    """``operating`` with the speed profile of the whole record, not the analysed block's.

    A given speed curve (tacho-free profile, t = 0 at the record's start) is summarised over
    the whole record; a profile tracked from the vibration exists for the analysed block
    only, and its reason says so."""
    prof = getattr(operating, "speed_profile", None)
    if prof is None:
        return operating
    if curve is None:
        if prof.source in ("constant", "given"):
            return operating  # one speed: the block's is the record's
        reason = f"{prof.reason}; tracked on the block at {block_s:.1f} s only"
        return replace(operating, speed_profile=replace(prof, reason=reason))
    from bearingdiag.diagnose.order_domain import curve_doc
    from bearingdiag.report.result import SpeedCurvePoints

    st = curve.stats(duration_s)
    points = SpeedCurvePoints(**{k: tuple(v) for k, v in curve_doc(curve, duration_s).items()})
    whole = replace(
        prof,
        min_rpm=st["min_rpm"],
        max_rpm=st["max_rpm"],
        mean_rpm=st["mean_rpm"],
        confidence=st["confidence"],
        lost_fraction=st["lost_fraction"],
        curve=points,
        reason=f"{prof.reason}; speeds over the whole {duration_s:.1f} s record",
    )
    return replace(operating, speed_profile=whole)
