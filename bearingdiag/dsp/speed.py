"""Shaft speed (physics.md §4.7): one import point for the speed modules.

- :mod:`bearingdiag.dsp.speed_comb`: constant speed from the comb of shaft harmonics
  (:func:`estimate_shaft_speed`, :func:`check_speed`);
- :mod:`bearingdiag.dsp.speed_curve`: the speed over a record (:class:`SpeedCurve`,
  :class:`SpeedSource`, :func:`parse_rpm_spec`);
- :mod:`bearingdiag.dsp.speed_track`: the tacholess multi-order ridge tracker
  (:func:`track_speed`; its phase refinement in :mod:`bearingdiag.dsp.speed_refine`).
"""

from __future__ import annotations

from bearingdiag.dsp.speed_comb import (
    ACCEPT_SIGMA,
    CAP_DB,
    DETECT_DB,
    FLOOR_BINS,
    SUBHARMONIC_RATIO,
    SpeedCheck,
    SpeedEstimate,
    check_speed,
    estimate_shaft_speed,
)
from bearingdiag.dsp.speed_curve import SpeedCurve, SpeedSource, parse_rpm_spec
from bearingdiag.dsp.speed_track import (
    TRACK_FULL_DB,
    TRACK_GRID_REL,
    TRACK_LOST_DB,
    track_speed,
)

__all__ = [
    "ACCEPT_SIGMA",
    "CAP_DB",
    "DETECT_DB",
    "FLOOR_BINS",
    "SUBHARMONIC_RATIO",
    "TRACK_FULL_DB",
    "TRACK_GRID_REL",
    "TRACK_LOST_DB",
    "SpeedCheck",
    "SpeedCurve",
    "SpeedEstimate",
    "SpeedSource",
    "check_speed",
    "estimate_shaft_speed",
    "parse_rpm_spec",
    "track_speed",
]
