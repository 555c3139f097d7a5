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

__all__ = ["MAX_RPM", "MIN_CAGE_PERIODS", "STANDARD_GRAVITY_M_S2"]
