"""Where the joint family test (:mod:`bearingdiag.diagnose.joint`) meets the shaft comb: which
of a family's lines are non-integer orders (:func:`_off_comb`) and which are a modulated shaft
line's sidebands (:func:`_mirrored`, the mirror test). Issue 14.3: a bearing line near a shaft
harmonic is told from the shaft's own by its gap (a non-integer order) and by the absence of a
symmetric partner (methods.md §6).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from bearingdiag.diagnose.machine import SupplyLine

LN2 = math.log(2.0)


def _off_comb(f_hz: float, shaft_hz: float, tolerance: float, guard_hz: float) -> bool:
    """True when ``f_hz`` lies outside the slip window (± ``tolerance``, ± ``guard_hz``) of every
    shaft harmonic n·f_s: a line there cannot be a shaft line moved by slip or by the rpm's
    error, so it is a non-integer order. A modulation sideband k·f ± m·f_s has the same gap to
    the shaft comb as its harmonic k·f, so it is a non-integer order exactly when that is
    (issue 14.3)."""
    if shaft_hz <= 0:
        return False
    n = round(f_hz / shaft_hz)
    return n < 1 or abs(f_hz - n * shaft_hz) > tolerance * f_hz + guard_hz


def _mirrored(
    amplitude: np.ndarray,
    res: float,
    at_hz: float,
    shaft_hz: float,
    power: float,
    cfg,
    own_at: np.ndarray | None = None,
) -> bool:
    """True when a line near a shaft harmonic n·f_s has a mirror partner at 2n·f_s − f.

    Amplitude or phase modulation of a shaft line (speed fluctuation, electrical pole-pass
    modulation of a motor) puts *symmetric* sidebands around n·f_s; a bearing line near a
    shaft harmonic has no partner on the other side. A line within the slip window of a shaft
    harmonic whose mirror holds at least ``mirror_ratio`` of its power is therefore the
    shaft's, not evidence for the family — unless the mirror image is itself one of the
    family's own lines (``own_at``, e.g. a ball defect's cage-rate sideband), which the family
    predicts and a shaft modulation does not explain better. The mirror need not stand above
    the noise itself: a modulation's sidebands are often unequal (amplitude and phase
    modulation together), and asking the weaker one to be a line of its own (p < 0.01) called
    4 of the 17 healthy ADI records "inner" (session 17, docs/validation.md). The price: a
    bearing line near a shaft harmonic at 3× the floor's mean power (normalised 6.7) is masked
    by a noise mirror about half the time (two Exp(1) bins exceed 1.7 with probability 0.49).
    """
    n_ord = round(at_hz / shaft_hz)
    if n_ord < 1:
        return False
    gap = at_hz - n_ord * shaft_hz
    if abs(gap) < 1.5 * res or abs(gap) > cfg.mirror_window * at_hz + 2 * res:
        return False
    m = n_ord * shaft_hz - gap
    if own_at is not None and own_at.size:
        d = np.abs(own_at - m)
        if np.any((d <= 1.5 * res) & (np.abs(own_at - at_hz) > 1.5 * res)):
            return False
    i = math.floor(m / res)
    j = math.floor(at_hz / res)
    if i < 1 or i + 1 >= amplitude.size or j + 1 >= amplitude.size:
        return False
    # the mirror's power on the line's own floor scale: the ratio of the two bin pairs
    a_line = float(amplitude[j] ** 2 + amplitude[j + 1] ** 2)
    a_mir = float(amplitude[i] ** 2 + amplitude[i + 1] ** 2)
    return a_line > 0 and a_mir >= cfg.mirror_ratio * a_line and power > 0


#: a constant-offset line counts as a line when its two bins' power over the local floor mean
#: exceeds this: the p = 0.01 level of two Exp(1) bins (e^-x·(1 + x) = 0.01)
OFFSET_LINE_Z = 6.64
#: the local floor of :func:`offset_pattern`: ± this many bins around the position
OFFSET_FLOOR_BINS = 30


def resolved(f_hz: float, res: float, shaft: np.ndarray) -> bool:
    """True when a line at ``f_hz`` is resolved from the shaft comb at the record's resolution:
    the two bins straddling it and one more a side lie outside the shaft-harmonic mask
    ``shaft`` (±1 bin plus n × the speed's uncertainty around n·f_s,
    :func:`bearingdiag.diagnose.detect._shaft_mask`): with the speed the record fixed, a shaft
    line cannot be there, so the line is a non-integer order. The caller checks that the speed
    was fixed (:func:`~bearingdiag.diagnose.joint.joint_test`, ``speed_refined``): at a given
    rpm the mask is centred on the stated comb, and the true one can lie outside it."""
    i = math.floor(f_hz / res)
    lo, hi = max(i - 1, 0), min(i + 2, shaft.size - 1)
    return lo <= hi and not bool(np.any(shaft[lo : hi + 1]))


def offset_pattern(
    amplitude: np.ndarray, res: float, f0: float, shaft_hz: float, n_harm: int
) -> bool:
    """True when the lines near the shaft harmonics are the shaft comb modulated at a constant
    offset rather than a series at ``f0``.

    A series whose fundamental f0 = n·f_s + g lies near a shaft harmonic puts its harmonic k at
    k·n·f_s + k·g: its gap to the shaft comb grows with k (issue 14.3). A modulation of the
    shaft comb at the rate g (a speed fluctuation, a motor's pole pass) puts its lines at
    m·f_s ± g, the same offset at every harmonic. At k = 1 the two coincide; at k ≥ 2 the
    modulation's line sits at k·n·f_s + g, the series' at k·n·f_s + k·g. The pattern is the
    modulation's when, at some k = 2…``n_harm``, the modulation's position holds a line (its
    two bins above the p = 0.01 level of noise over the local floor mean, the median power
    of ±30 bins over ln 2) stronger than the series' own position. Under noise alone that
    happens in ~1 % of records per harmonic, so a low-S/N series whose higher harmonics are in
    the floor keeps its sidebands.
    """
    if shaft_hz <= 0:
        return False
    n = round(f0 / shaft_hz)
    g = f0 - n * shaft_hz
    if n < 1 or abs(g) < 2 * res:
        return False
    a = amplitude
    w = OFFSET_FLOOR_BINS

    def pair(f: float) -> float:
        i = math.floor(f / res)
        return float(a[i] ** 2 + a[i + 1] ** 2) if 1 <= i < a.size - 1 else 0.0

    for k in range(2, n_harm + 1):
        f_mod, f_ser = k * n * shaft_hz + g, k * f0
        i = math.floor(f_mod / res)
        if i + w >= a.size or i - w < 1 or math.floor(f_ser / res) + 1 >= a.size:
            break
        # the local floor's mean power: the median of the powers over ln 2 (exponential)
        mean = float(np.median(a[i - w : i + w + 1].astype(float) ** 2)) / LN2
        if mean > 0 and pair(f_mod) > OFFSET_LINE_Z * mean and pair(f_mod) > pair(f_ser):
            return True
    return False


def on_candidate_comb(
    f0_hz: float,
    top_hz: float,
    n_harm: int,
    cand_hz: float,
    half_width_hz: float,
    cand_orders: tuple[int, ...],
    guard_hz: float,
) -> bool:
    """True when a series at ``f0_hz`` (harmonics 1…``n_harm`` below ``top_hz``) is, as far
    as the record can tell, the comb of a shaft turning at ``cand_hz`` ± ``half_width_hz``:
    its fundamental near the n-th shaft harmonic, its k-th harmonic lies k·|f0 − n·f_c| from
    the (k·n)-th, and the shaft's (k·n)-th harmonic may lie anywhere within ±(``guard_hz`` +
    k·n·``half_width_hz``) of k·n·f_c. The series is the shaft's when fewer than two of its
    harmonics lie beyond that (the rule of the undecidable series, methods.md §6): a bearing
    series' gap to the shaft comb grows with k as k·|f0 − n·f_c| and leaves the comb unless
    the candidate's own uncertainty grows as fast.

    A candidate measured only from lines of this series (each of its ``cand_orders`` h at
    h·f_c within ±(``guard_hz`` + h·``half_width_hz``) of one of the series' harmonics: a
    fault line read as a shaft harmonic, e.g. a BPFI of 5.4 orders as the 5th harmonic of a
    speed 8 % high) is the series itself, not another explanation of it: False."""
    if f0_hz <= 0 or cand_hz <= 0:
        return False
    n = round(f0_hz / cand_hz)
    ks = [k for k in range(1, n_harm + 1) if k * f0_hz < top_hz]
    if n < 1 or len(ks) < 2:
        return False
    own = [k * f0_hz for k in ks]
    if cand_orders and all(
        any(abs(h * cand_hz - f) <= guard_hz + h * half_width_hz for f in own) for h in cand_orders
    ):
        return False
    off = sum(abs(k * (f0_hz - n * cand_hz)) > guard_hz + k * n * half_width_hz for k in ks)
    return off < 2


#: ``explained_by`` of a series on the supply's harmonics (:func:`on_supply_comb`): electrical
#: lines, never a bearing call (verdict.decide treats it as the shaft comb's)
SUPPLY_HARMONICS = "supply harmonics"


def on_supply_comb(
    f0_hz: float,
    top_hz: float,
    n_harm: int,
    lines: tuple[SupplyLine, ...],
    guard_hz: float,
) -> tuple[float, float] | None:
    """The supply frequency (Hz) and its half-width on whose harmonics a series at ``f0_hz``
    lies as far as the record can tell, measured from a supply line the record shows that is
    not the series' own, or None (issue 14.2; methods.md §6, "Electrical lines"). ``lines``:
    :class:`~bearingdiag.diagnose.machine.SupplyLine` of :func:`~bearingdiag.diagnose.
    machine.supply_seen`.

    An AC machine's electrical forces — the magnetic pull at twice the line frequency, a
    drive's or a rectifier's ripple, a cable's pick-up — put lines at harmonics m·f of the
    supply f, and an envelope spectrum demodulates them as it does a bearing's impacts. They do
    not move with the shaft: at a stated speed 1 % off, the shaft-synchronous test moves the
    shaft comb and leaves them, and a series on them is then read as a non-integer order.

    The evidence that a supply is there must not be the series itself: a fault's first
    harmonics are lines of the raw spectrum too (a spall's entry is a step in the contact's
    deflection; review25 finding 2: a simulated SKF 6205 outer race at BPFO 100.4 Hz "showed"
    a 50 Hz supply by its own line). For a series near the n-th harmonic of f (n =
    round(f0/f)), a supply line at harmonic m speaks only where m is not a multiple of n:
    there the series has no harmonic. A series at the supply's own frequency (n = 1) thus
    never has independent evidence and is decided as any other.

    The line measures the supply: f = line / m ± half a bin / m, within the nominal ± its
    deviation (:meth:`~bearingdiag.diagnose.machine.SupplyLine.frequency_hz`). The series is
    the supply's comb by the rule of the undecidable series (:func:`on_candidate_comb`, no
    orders of its own): fewer than two of its harmonics 1…``n_harm`` below ``top_hz`` lie
    beyond ±(``guard_hz`` + k·n·half-width) of k·n·f."""
    for ln in lines:
        f_sup, half = ln.frequency_hz()
        n = round(f0_hz / f_sup) if f_sup > 0 else 0
        if n < 1 or ln.harmonic % n == 0:
            continue
        if on_candidate_comb(f0_hz, top_hz, n_harm, f_sup, half, (), guard_hz):
            return f_sup, half
    return None


def supply_note(f0_hz: float, supply: tuple[float, float], resolution_hz: float) -> str:
    """The reason a series on the supply's harmonics is not called (:func:`on_supply_comb`)."""
    return (
        f"electrical or undecidable: its series at {f0_hz:.2f} Hz lies on the harmonics of the "
        f"supply the record shows at {supply[0]:.2f} ± {supply[1]:.2f} Hz, at this record's "
        f"resolution (bins of {resolution_hz:.2f} Hz): an AC machine's electrical lines, which "
        "do not move with the shaft speed; not called"
    )
