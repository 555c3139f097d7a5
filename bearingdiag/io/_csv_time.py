"""The time column and the sampling rate of a CSV / TXT recording.

Moved out of :mod:`bearingdiag.io.csv` (issue 13's size rule): which column is time, its unit,
the ``# fs_hz`` comment, and the uniformity check of a time column from which fs is derived.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import numpy.typing as npt

from bearingdiag.errors import InputError
from bearingdiag.io._common import fail, short
from bearingdiag.io._csv_sniff import SNIFF_LINES, _Layout, _split

#: Largest accepted deviation of one time step from the mean step (fraction of the mean step).
#: Printed timestamps are rounded (50 kHz with 6 decimals: steps of 19/20/21 µs, ±5 %); any
#: missing, repeated or reordered sample moves a step by 100 % or more.
TIME_STEP_TOLERANCE = 0.25
#: Largest accepted drift of any timestamp from the uniform grid, in sampling intervals.
TIME_DRIFT_TOLERANCE = 0.5
#: fs derived from a time column is snapped to the nearest integer Hz within this relative distance.
FS_SNAP_REL = 1e-6

_UNIT_IN_NAME = re.compile(r"^(?P<base>.*?)\s*[\[(]\s*(?P<unit>[^\])]+?)\s*[\])]\s*$")
_TIME_NAMES = {
    "t",
    "time",
    "times",
    "timestamp",
    "seconds",
    "sec",
    "secs",
    "zeit",
    "tiempo",
    "temps",
    "x_time",
    "time_s",
    "t_s",
    "time_sec",
    "time_ms",
    "t_ms",
    "time_us",
}
_INDEX_NAMES = {"index", "idx", "i", "n", "sample", "samples", "sample_index", "unnamed: 0", ""}
_TIME_SCALE = {
    "s": 1.0,
    "sec": 1.0,
    "secs": 1.0,
    "seconds": 1.0,
    "ms": 1e-3,
    "msec": 1e-3,
    "us": 1e-6,
    "µs": 1e-6,
    "μs": 1e-6,
    "usec": 1e-6,
    "ns": 1e-9,
}
_META_FS_KEYS = (
    "fs_hz",
    "fs",
    "sample_rate_hz",
    "sample_rate",
    "sampling_rate_hz",
    "sampling_rate",
    "sampling_frequency",
    "samplerate",
    "rate_hz",
)


def _split_unit(name: str) -> tuple[str, str | None]:
    m = _UNIT_IN_NAME.match(name)
    if m:
        return m.group("base"), m.group("unit")
    low = name.lower()
    for suffix, unit in (("_ms2", "m/s^2"), ("_mps2", "m/s^2"), ("_m/s^2", "m/s^2"), ("_g", "g")):
        if low.endswith(suffix) and len(low) > len(suffix):
            return name[: -len(suffix)], unit
    return name, None


def _find_time_column(
    lay: _Layout, base_names: list[str], names: list[str]
) -> tuple[int | None, float, int | None]:
    """Return (time column, its scale to seconds, headerless sample-index column)."""
    if len(names) < 2 and not lay.header:
        return None, 1.0, None
    if lay.header:
        for i, (base, full) in enumerate(zip(base_names, names, strict=True)):
            low = base.strip().lower()
            if low in _TIME_NAMES or low.startswith("time"):
                unit = _split_unit(full)[1]
                scale = 1.0
                if unit:
                    scale = _TIME_SCALE.get(unit.strip().lower(), 1.0)
                elif low.endswith("_ms"):
                    scale = 1e-3
                elif low.endswith("_us"):
                    scale = 1e-6
                return i, scale, None
        return None, 1.0, None
    # No header: a strictly increasing, evenly stepped first column is time (checked again on
    # the whole column); consecutive integers are a sample index.
    values = []
    for line in lay.sample[:SNIFF_LINES]:
        parts = _split(line, lay.sep)
        try:
            values.append(float(parts[0].strip().strip('"').replace(lay.decimal, ".")))
        except (ValueError, IndexError):
            return None, 1.0, None
    if len(values) < 3:
        return None, 1.0, None
    v = np.asarray(values)
    steps = np.diff(v)
    if not np.all(steps > 0):
        return None, 1.0, None
    mean = (v[-1] - v[0]) / (len(v) - 1)
    if np.max(np.abs(steps - mean)) > TIME_STEP_TOLERANCE * mean:
        return None, 1.0, None
    if np.all(steps == 1.0) and v[0] in (0.0, 1.0):
        return None, 1.0, 0
    return 0, 1.0, None


def _comment_fs(path: Path, comments: dict[str, str]) -> float | None:
    for key in _META_FS_KEYS:
        if key in comments:
            text = comments[key].strip()
            m = re.match(r"^([+-]?[\d.,eE+-]+)\s*(k?hz)?", text, re.IGNORECASE)
            try:
                value = float(m.group(1).replace(",", ".")) if m else float("nan")
            except ValueError:
                value = float("nan")
            if m and m.group(2) and m.group(2).lower() == "khz":
                value *= 1e3
            if not (math.isfinite(value) and value > 0):
                raise fail(path, f"header comment {key}: {short(text)} is not a positive rate")
            return value
    return None


def _not_finite(
    path: Path, name: str, t: npt.NDArray[np.float64], rows_before: int = 0
) -> InputError:
    """The refusal of a time column with an empty, NaN or Inf cell, naming its first data row
    (``rows_before``: data rows of the file before ``t[0]``)."""
    k = int(np.argmin(np.isfinite(t)))
    return fail(
        path,
        f"time column {name!r} has missing or non-finite values (first at data row "
        f"{rows_before + k + 1})",
    )


def _fs_from_time(
    path: Path, t: npt.NDArray[np.float64], scale: float, name: str
) -> tuple[float | None, float]:
    """fs from a time column, after checking its spacing is uniform (see :func:`read`)."""
    n = t.shape[0]
    if n < 2:
        return None, 0.0
    if not (np.isfinite(t[0]) and np.isfinite(t[-1])):
        raise _not_finite(path, name, t)
    span = float(t[-1] - t[0])
    if not span > 0:
        raise fail(path, f"time column {name!r} does not increase ({t[0]:g} to {t[-1]:g})")
    dt = span / (n - 1)
    steps = np.diff(t)
    steps -= dt  # deviations from the mean step, in place: one n-sized buffer in all
    hi, lo = int(np.argmax(steps)), int(np.argmin(steps))
    worst = hi if abs(steps[hi]) >= abs(steps[lo]) else lo
    worst_dev = abs(float(steps[worst]))
    if not math.isfinite(worst_dev):
        raise _not_finite(path, name, t)
    check_step(path, name, worst, float(steps[worst]), dt)
    np.cumsum(steps, out=steps)
    drift = max(float(steps.max()), -float(steps.min()))
    del steps
    return uniform_fs(path, name, dt, drift, scale), worst_dev * scale


def check_step(path: Path, name: str, worst: int, worst_dev: float, dt: float) -> None:
    """Refuse a time column whose step ``worst`` (0-based) deviates from the mean step ``dt``
    by ``worst_dev`` (same unit) beyond ``TIME_STEP_TOLERANCE`` of it."""
    if abs(worst_dev) > TIME_STEP_TOLERANCE * dt:
        raise fail(
            path,
            f"non-uniform time column {name!r}: step {worst + 1} is {worst_dev + dt:.6g} "
            f"against a mean of {dt:.6g} (tolerance ±{TIME_STEP_TOLERANCE:.0%})",
        )


def uniform_fs(path: Path, name: str, dt: float, drift: float, scale: float) -> float:
    """The sampling rate (Hz) of a time column of mean step ``dt`` (in the column's unit,
    ``scale`` s each) whose timestamps stray at most ``drift`` from the uniform grid; refused
    beyond ``TIME_DRIFT_TOLERANCE`` steps; snapped to an integer rate within ``FS_SNAP_REL``."""
    if drift > TIME_DRIFT_TOLERANCE * dt:
        raise fail(
            path,
            f"non-uniform time column {name!r}: timestamps drift {drift / dt:.2f} steps from a "
            f"uniform grid (tolerance {TIME_DRIFT_TOLERANCE} steps)",
        )
    fs = 1.0 / (dt * scale)
    r = round(fs)
    if r > 0 and abs(fs - r) <= FS_SNAP_REL * fs:
        fs = float(r)
    return fs
