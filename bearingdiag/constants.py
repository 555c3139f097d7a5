"""Physical constants used across bearingdiag, defined once.

This module imports nothing from the package, so every layer (io, dsp, sim, diagnose) can use it.
"""

from __future__ import annotations

#: Standard acceleration of gravity, m/s² per g: 9.80665 exactly by definition (3rd CGPM, 1901;
#: BIPM SI Brochure, 9th ed.). Used for g ↔ m/s² conversion, shaft weight and kgf/lbf loads.
STANDARD_GRAVITY_M_S2: float = 9.80665

#: Fastest accepted shaft speed, rpm: above the fastest rolling-bearing spindles (dental and
#: machining spindles reach ~1e5 rpm with hybrid bearings).
MAX_RPM: float = 200_000.0

#: Fewest cage (FTF) periods a record must hold for ``analyze`` to test every family: the
#: analysis configuration's default ``min_periods`` (``diagnose.config``), here so that
#: ``simulate`` sizes its default record without importing the analysis.
MIN_CAGE_PERIODS: int = 20

#: Mains frequencies, Hz, and the largest steady-state deviation from them (ENTSO-E's maximum
#: steady-state frequency deviation, ±200 mHz at 50 Hz): an AC machine's electrical lines sit
#: at their harmonics, and a p-pole-pair machine's synchronous shaft frequency is f / p.
SUPPLY_FREQUENCIES_HZ: tuple[float, ...] = (50.0, 60.0)
SUPPLY_DEVIATION: float = 0.004
#: Pole pairs of the machines whose synchronous speeds are checked (2- to 8-pole motors).
MAX_POLE_PAIRS: int = 4

__all__ = [
    "MAX_POLE_PAIRS",
    "MAX_RPM",
    "MIN_CAGE_PERIODS",
    "STANDARD_GRAVITY_M_S2",
    "SUPPLY_DEVIATION",
    "SUPPLY_FREQUENCIES_HZ",
]
