"""Reading a shaft-speed profile file: a CSV table of time (s) and speed (rpm).

Used by ``analyze --rpm-profile FILE`` and ``simulate --rpm-profile FILE``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from bearingdiag.errors import InputError, ParameterError


def read_rpm_profile(path: str | Path):
    """Read a speed profile CSV: two numeric columns ``time_s, rpm`` (a header row is optional).

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    SpeedCurve
        Source ``profile``, confidence 1.

    Raises
    ------
    InputError
        Missing or unreadable file, fewer than 2 rows, non-numeric values, times not strictly
        increasing, or a speed <= 0.
    """
    import pandas as pd

    from bearingdiag.dsp.speed import SpeedCurve, SpeedSource

    p = Path(path)
    if not p.is_file():
        raise InputError(f"{p}: speed profile not found")
    try:
        df = pd.read_csv(p, header=None, sep=None, engine="python", comment="#")
    except (OSError, ValueError, UnicodeDecodeError, pd.errors.ParserError) as exc:
        raise InputError(f"{p}: cannot read the speed profile ({exc})") from None
    if df.shape[1] < 2:
        raise InputError(f"{p}: a speed profile needs two columns, time_s and rpm")
    vals = df.iloc[:, :2].apply(pd.to_numeric, errors="coerce")
    if vals.iloc[0].isna().any():  # a header row
        vals = vals.iloc[1:]
    if vals.isna().to_numpy().any():
        raise InputError(f"{p}: non-numeric values in the time_s/rpm columns")
    t = vals.iloc[:, 0].to_numpy(dtype=float)
    r = vals.iloc[:, 1].to_numpy(dtype=float)
    if t.size < 2:
        raise InputError(f"{p}: a speed profile needs at least 2 rows")
    if not all(math.isfinite(v) for v in np.concatenate([t, r])):
        raise InputError(f"{p}: the speed profile holds NaN or Inf")
    try:
        return SpeedCurve(t, r, SpeedSource.PROFILE, 1.0, False, f"profile {p.name}")
    except ParameterError as exc:
        raise InputError(f"{p}: {exc}") from None


def speed_profile_from_option(text: str, duration_s: float):
    """``--rpm-profile`` value: an existing file (CSV), else ``START:END`` or ``sine:…`` text."""
    from bearingdiag.dsp.speed import parse_rpm_spec

    p = Path(text)
    if p.suffix.lower() in (".csv", ".txt", ".tsv") or p.is_file():
        return read_rpm_profile(p)
    return parse_rpm_spec(text, duration_s)


__all__ = ["read_rpm_profile", "speed_profile_from_option"]
