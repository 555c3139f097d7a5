"""Machine hints from the shaft-synchronous lines: imbalance, misalignment, looseness.

A bearing tool must stay silent about the bearing when what it sees is the shaft: strong
lines at integer (and half) orders of the shaft speed are the classical signatures of the
machine faults a bearing is mounted in. They are reported *beside* the bearing verdict, which
they never change:

* **imbalance** — a dominant 1× line (radial), the 2× well below it;
* **misalignment** — a strong 2× (and often 3×) relative to 1× (Piotrowski, *Shaft Alignment
  Handbook*, 3rd ed. 2006; axial direction strongest, which a single channel cannot confirm);
* **mechanical looseness** — many harmonics of the shaft speed and/or half-order lines
  (0.5×, 1.5×, 2.5×: rubbing / a loose foot makes the response non-linear).

Line levels are read in the velocity spectrum (acceleration / 2πf), as the classical rules
are stated (ISO 13373-3:2015 Annex; Randall, *Vibration-based Condition Monitoring*, Wiley
2011, §1.3 and §3.6): a line counts when it stands ``prominent_db`` (20 dB) above the local
median of its own neighbourhood, i.e. it is a discrete component, not noise.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from bearingdiag.constants import SUPPLY_DEVIATION
from bearingdiag.dsp._fft import rfft_head
from bearingdiag.dsp._windows import hann
from bearingdiag.report.result import MachineHint, ShaftLine


def shaft_lines(
    x: np.ndarray, fs: float, shaft_hz: float, max_order: float = 10.0
) -> list[ShaftLine]:
    """Levels of the lines at orders 0.5, 1, 1.5, …, ``max_order`` of ``shaft_hz``.

    Hann-windowed amplitude spectrum; each line is the highest bin within ±1 bin (plus 0.3 %
    of its frequency, the speed uncertainty) of order·f_s, its prominence the ratio to the
    median of ±30 bins around it without ±4 bins (dB). Velocity amplitude = acceleration
    amplitude / (2π f), relative to the 1× line's.
    """
    return shaft_lines_at(x, fs, (shaft_hz,), max_order)[0]


def shaft_lines_at(
    x: np.ndarray, fs: float, speeds_hz: Sequence[float], max_order: float = 10.0
) -> list[list[ShaftLine]]:
    """:func:`shaft_lines` at each of ``speeds_hz`` (Hz), from one spectrum of ``x``: the
    analysed speed and the other shaft speeds the record may turn at
    (:func:`bearingdiag.diagnose.prepare.shaft_candidates`)."""
    return record_lines(x, fs, speeds_hz, (), max_order)[0]


#: the supply's lines looked for in the record's spectrum (:func:`supply_seen`): its own
#: frequency f (pick-up, the current's unbalance) and 2f (the magnetic pull, which goes with the
#: square of the current); higher harmonics are where a fault's own lines and the shaft's
#: crowd, and a drive's ripple that makes them also makes 2f
SUPPLY_HARMONICS_READ = 2
#: family-wise probability that noise alone shows a supply line (:func:`supply_seen`)
SUPPLY_LINE_P = 0.01


def record_lines(
    x: np.ndarray,
    fs: float,
    speeds_hz: Sequence[float],
    mains_hz: Sequence[float],
    max_order: float = 10.0,
) -> tuple[list[list[ShaftLine]], tuple[SupplyLine, ...]]:
    """:func:`shaft_lines` at each of ``speeds_hz`` and the lines of the supplies
    ``mains_hz`` that the record shows (:func:`supply_seen`), from one Hann spectrum of ``x``."""
    n = x.size
    shafts = bool(speeds_hz) and max(speeds_hz, default=0.0) > 0
    if n < 64 or not (shafts or mains_hz):
        return [[] for _ in speeds_hz], ()
    w = hann(n)  # numpy.hanning(n), built once per length
    xw = (x - x.mean()).astype(np.result_type(x.dtype, w.dtype), copy=False)
    xw *= w  # (x − mean)·w, in place
    df = fs / n
    # the magnitudes of the bins the lines and their floors read (orders below
    # max_order + 1/2, ±(1 bin + 0.3 %) and 31 bins a side; the supply's harmonics read,
    # ± its deviation and 31 bins a side), not of the whole spectrum
    f_top = max(
        (max_order + 0.25) * max(speeds_hz, default=0.0) * 1.003,
        SUPPLY_HARMONICS_READ * max(mains_hz, default=0.0) * (1 + SUPPLY_DEVIATION),
    )
    # the few low bins by the half-length transform in parts (rfft_head: rfft's values to
    # rounding); xw is this function's own temporary
    spec = np.abs(rfft_head(xw, math.ceil(f_top / df) + 40, overwrite=True))
    del xw
    lines = [_lines_of(spec, df, fs, f_s, max_order) if shafts else [] for f_s in speeds_hz]
    return lines, supply_seen(spec, df, mains_hz)


@dataclass(frozen=True)
class SupplyLine:
    """A line of the supply the record shows (:func:`supply_seen`).

    Attributes
    ----------
    supply_hz : float
        The nominal supply frequency (one of ``AnalysisConfig.mains_hz``).
    harmonic : int
        Which harmonic m of it the line is.
    line_hz : float
        The line's frequency: its spectrum's peak bin (Hz).
    half_width_hz : float
        Where the line may lie about ``line_hz`` (± half a bin, Hz).
    """

    supply_hz: float
    harmonic: int
    line_hz: float
    half_width_hz: float

    def frequency_hz(self) -> tuple[float, float]:
        """The supply frequency this line measures and its half-width (Hz): ``line_hz`` / m
        ± ``half_width_hz`` / m, within the nominal ± its steady-state deviation
        (:data:`~bearingdiag.constants.SUPPLY_DEVIATION`)."""
        m, deviation = self.harmonic, SUPPLY_DEVIATION
        lo = max(self.line_hz / m - self.half_width_hz / m, self.supply_hz * (1 - deviation))
        hi = min(self.line_hz / m + self.half_width_hz / m, self.supply_hz * (1 + deviation))
        return 0.5 * (lo + hi), 0.5 * max(hi - lo, 0.0)


def supply_seen(spec: np.ndarray, df: float, mains_hz: Sequence[float]) -> tuple[SupplyLine, ...]:
    """The lines of the supplies ``mains_hz`` that the record shows: each of harmonics
    1…:data:`SUPPLY_HARMONICS_READ` of f whose highest bin within m·f·(1 ± its deviation,
    :data:`~bearingdiag.constants.SUPPLY_DEVIATION`)
    stands out of its floor beyond what noise gives with probability :data:`SUPPLY_LINE_P`
    over every bin, harmonic and supply searched (``spec``: Hann amplitude spectrum, bins of
    ``df`` Hz).

    An electrical line needs an electrical source: an AC machine's supply shows in its
    vibration at f and 2f (the magnetic pull), at the harmonics a drive's rectifier adds, or
    as pick-up on the sensor's cable (Randall, *Vibration-based Condition Monitoring*, Wiley
    2011, §3.6). Its power over the floor's mean (the median of ±30 bins without ±4, over
    ln 2: an exponential floor) is tested against ln(W·H·S/p), W the window's bins, H the
    harmonics and S the supplies: the p-level of the largest of W·H·S exponential bins. Which
    of them may speak for a series is the caller's to decide: a fault's own first harmonics
    are lines of the raw spectrum too (:func:`~bearingdiag.diagnose.joint_shaft.
    on_supply_comb`)."""
    seen = []
    deviation = SUPPLY_DEVIATION
    n_tests = SUPPLY_HARMONICS_READ * max(len(mains_hz), 1)
    for f in mains_hz:
        for m in range(1, SUPPLY_HARMONICS_READ + 1):
            lo = max(1, math.floor(m * f * (1 - deviation) / df))
            hi = math.ceil(m * f * (1 + deviation) / df)
            if hi + 31 >= spec.size:
                break
            k, nb = _peak_and_neighbours(spec, lo, hi)
            mean = float(np.median(nb.astype(float) ** 2)) / math.log(2) if nb.size else 0.0
            level = math.log((hi - lo + 1) * n_tests / SUPPLY_LINE_P)
            # the peak bin's own span (± half a bin) must reach the supply's window: the
            # window's edge bins are read whole, and a line centred beyond it is not the supply's
            near = abs(k * df - m * f) <= m * f * deviation + 0.5 * df
            if near and mean > 0 and float(spec[k]) ** 2 / mean >= level:
                seen.append(SupplyLine(float(f), m, k * df, 0.5 * df))
    return tuple(seen)


def _peak_and_neighbours(spec: np.ndarray, lo: int, hi: int) -> tuple[int, np.ndarray]:
    """The highest bin k of ``spec[lo..hi]`` and the bins its floor is read from: ±30 bins
    around it without ±4 (the line's own leakage; shaft and supply lines alike)."""
    k = lo + int(np.argmax(spec[lo : hi + 1]))
    return k, np.r_[spec[max(1, k - 30) : max(1, k - 4)], spec[k + 5 : k + 31]]


def _lines_of(
    spec: np.ndarray, df: float, fs: float, shaft_hz: float, max_order: float
) -> list[ShaftLine]:
    """:func:`shaft_lines` read from the amplitude spectrum ``spec`` (bins of ``df`` Hz)."""
    if shaft_hz <= 0:
        return []
    out = []
    v1 = None
    for order in np.arange(0.5, max_order + 0.25, 0.5):
        f = order * shaft_hz
        if f + 40 * df >= fs / 2:
            break
        half = 1 + 0.003 * f / df
        lo, hi = max(1, math.floor(f / df - half)), math.ceil(f / df + half)
        k, nb = _peak_and_neighbours(spec, lo, hi)
        floor = float(np.median(nb)) if nb.size else 0.0
        prom = 20 * math.log10(spec[k] / floor) if floor > 0 and spec[k] > 0 else 0.0
        vel = spec[k] / (2 * math.pi * max(k * df, df))
        if order == 1.0:
            v1 = vel
        out.append((float(order), k * df, prom, vel))
    if not v1:
        return []
    return [ShaftLine(o, f, round(p, 2), float(v / v1)) for o, f, p, v in out]


def machine_hints(
    x: np.ndarray | None = None,
    fs: float = 0.0,
    shaft_hz: float = 0.0,
    *,
    prominent_db: float = 20.0,
    lines: Sequence[ShaftLine] | None = None,
) -> tuple[MachineHint, ...]:
    """Imbalance / misalignment / looseness hints from :func:`shaft_lines` of ``x`` (or from
    ``lines`` already read, as the pipeline passes them).

    Rules (velocity amplitudes, lines ``prominent_db`` over their floor):
    imbalance — 1× prominent, the largest of 1×–5×, 2× < 0.5·1×;
    misalignment — 2× prominent and ≥ 0.5·1× (or 3× prominent and ≥ 0.4·1×);
    looseness — ≥ 5 prominent integer orders in 1×–10×, or ≥ 2 prominent half orders.
    """
    if lines is None:
        lines = shaft_lines(x, fs, shaft_hz) if x is not None else []
    if not lines:
        return ()
    by = {ln.order: ln for ln in lines}
    prom = {o: ln for o, ln in by.items() if ln.prominence_db >= prominent_db}
    hints = []
    l1, l2, l3 = by.get(1.0), by.get(2.0), by.get(3.0)
    if l1 and 1.0 in prom:
        top = max(by[o].velocity_rel_1x for o in (1.0, 2.0, 3.0, 4.0, 5.0) if o in by)
        if top <= 1.0 and (l2 is None or l2.velocity_rel_1x < 0.5):
            hints.append(
                MachineHint("imbalance", "dominant 1x line (radial), 2x below half of it", (l1,))
            )
    mis = []
    if l2 and 2.0 in prom and l2.velocity_rel_1x >= 0.5:
        mis.append(l2)
    if l3 and 3.0 in prom and l3.velocity_rel_1x >= 0.4:
        mis.append(l3)
    if mis:
        hints.append(
            MachineHint(
                "misalignment",
                "strong 2x/3x lines relative to 1x (axial direction not measured)",
                tuple(x for x in (l1, *mis) if x is not None),
            )
        )
    ints = [ln for o, ln in prom.items() if o == int(o) and 1.0 <= o <= 10.0]
    halves = [ln for o, ln in prom.items() if o != int(o)]
    if len(ints) >= 5 or len(halves) >= 2:
        hints.append(
            MachineHint(
                "looseness",
                f"{len(ints)} prominent shaft harmonics and {len(halves)} half-order lines",
                tuple(sorted((*ints, *halves), key=lambda ln: ln.order)),
            )
        )
    return tuple(hints)


__all__ = [
    "MachineHint",
    "ShaftLine",
    "SupplyLine",
    "machine_hints",
    "record_lines",
    "shaft_lines",
    "shaft_lines_at",
    "supply_seen",
]
