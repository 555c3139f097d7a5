"""Parsing of the speed options of ``analyze``: ``--rpm`` (a number or START:END) and
``--rpm-profile FILE``."""

from __future__ import annotations

import math
from typing import Any

from bearingdiag.errors import ParameterError


def speed_options(
    rpm: str | None, rpm_profile: str | None, duration_s: float
) -> tuple[float | None, Any]:
    """``(rpm, SpeedCurve or None)`` from the command-line text."""
    curve = None
    value = None
    if rpm is not None and rpm_profile is not None:
        raise ParameterError("give either --rpm or --rpm-profile, not both")
    if rpm is not None:
        txt = rpm.strip()
        if ":" in txt:
            from bearingdiag.dsp.speed import parse_rpm_spec

            curve = parse_rpm_spec(txt, duration_s)
        else:
            try:
                value = float(txt)
            except ValueError:
                raise ParameterError(
                    f"--rpm must be a number or START:END in rpm, got {rpm!r}"
                ) from None
            if not math.isfinite(value):
                raise ParameterError(f"--rpm must be finite, got {rpm!r}")
    if rpm_profile is not None:
        from bearingdiag.io.rpm_profile import read_rpm_profile

        curve = read_rpm_profile(rpm_profile)
    return value, curve
