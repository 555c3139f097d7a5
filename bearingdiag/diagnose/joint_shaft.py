"""Where the joint family test (:mod:`bearingdiag.diagnose.joint`) meets the shaft comb: which
of a family's lines are non-integer orders (:func:`_off_comb`) and which are a modulated shaft
line's sidebands (:func:`_mirrored`, the mirror test). Issue 14.3: a bearing line near a shaft
harmonic is told from the shaft's own by its gap (a non-integer order) and by the absence of a
symmetric partner (methods.md §6).
"""

from __future__ import annotations

import math

import numpy as np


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
