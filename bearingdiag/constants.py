"""Physical constants used across bearingdiag, defined once.

This module imports nothing from the package, so every layer (io, dsp, sim, diagnose) can use it.
"""

from __future__ import annotations

#: Standard acceleration of gravity, m/s² per g: 9.80665 exactly by definition (3rd CGPM, 1901;
#: BIPM SI Brochure, 9th ed.). Used for g ↔ m/s² conversion, shaft weight and kgf/lbf loads.
STANDARD_GRAVITY_M_S2: float = 9.80665

__all__ = ["STANDARD_GRAVITY_M_S2"]
