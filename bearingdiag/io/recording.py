"""The :class:`Recording` that every reader returns, and acceleration-unit helpers.

A recording is one channel of samples with its sampling rate, unit and the metadata found beside it.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from bearingdiag.constants import STANDARD_GRAVITY_M_S2
from bearingdiag.errors import ParameterError

#: Standard acceleration of gravity in m/s² (the one :data:`bearingdiag.constants` value; this
#: name is kept for callers of ``bearingdiag.io``).
STANDARD_GRAVITY_MS2 = STANDARD_GRAVITY_M_S2

#: Canonical unit names a :class:`Recording` may carry.
UNITS = ("g", "m/s^2", "counts")

_UNIT_ALIASES = {
    "g": "g",
    "gn": "g",
    "g0": "g",
    "m/s^2": "m/s^2",
    "m/s2": "m/s^2",
    "m/s²": "m/s^2",
    "m/s/s": "m/s^2",
    "m*s^-2": "m/s^2",
    "ms^-2": "m/s^2",
    "ms-2": "m/s^2",
    "m s^-2": "m/s^2",
    "m s-2": "m/s^2",
    "m.s^-2": "m/s^2",
    "m.s-2": "m/s^2",
    "ms2": "m/s^2",
    "mps2": "m/s^2",
    "counts": "counts",
    "count": "counts",
    "adc": "counts",
}


def normalize_unit(text: str) -> str | None:
    """Return the canonical unit name ("g", "m/s^2", "counts") for ``text``, or None if unknown.

    Case is ignored except that ``"G"`` is read as g (not giga); surrounding spaces and a leading
    descriptive word in parentheses are ignored (``"g (acceleration)"`` → ``"g"``).
    """
    if not isinstance(text, str):
        return None
    s = text.strip()
    if "(" in s and not s.startswith("("):
        s = s.split("(", 1)[0].strip()
    s = s.lower().replace("\u00a0", " ")
    if s in _UNIT_ALIASES:
        return _UNIT_ALIASES[s]
    return _UNIT_ALIASES.get(s.replace(" ", ""))


def g_to_ms2(x: Any) -> Any:
    """Convert acceleration from g to m/s² (times :data:`STANDARD_GRAVITY_MS2`).

    Parameters
    ----------
    x : float or array_like
        Acceleration in g.

    Returns
    -------
    float or numpy.ndarray
        Acceleration in m/s².
    """
    if np.isscalar(x):
        return float(x) * STANDARD_GRAVITY_MS2
    return np.asarray(x, dtype=np.float64) * STANDARD_GRAVITY_MS2


def ms2_to_g(x: Any) -> Any:
    """Convert acceleration from m/s² to g (divided by :data:`STANDARD_GRAVITY_MS2`).

    Parameters
    ----------
    x : float or array_like
        Acceleration in m/s².

    Returns
    -------
    float or numpy.ndarray
        Acceleration in g.
    """
    if np.isscalar(x):
        return float(x) / STANDARD_GRAVITY_MS2
    return np.asarray(x, dtype=np.float64) / STANDARD_GRAVITY_MS2


def _empty_meta() -> dict[str, Any]:
    return {"warnings": [], "provenance": {}}


@dataclass(frozen=True, eq=False)
class Recording:
    """One channel of an accelerometer recording with its metadata.

    Parameters
    ----------
    x : numpy.ndarray
        Samples, 1-D float64 (read-only view).
    fs : float
        Sampling rate in Hz.
    unit : str
        ``"g"``, ``"m/s^2"`` or ``"counts"`` (physical unit unknown).
    channel : str
        Name of the channel within its file (its 0-based position as text when the file gives
        none).
    source : str
        Path of the file it was read from (empty when built in memory).
    meta : dict
        What the file or its sidecar said: ``rpm``, ``bearing``, ``radial_load_n``,
        ``axial_load_n``, ``clearance_um``, ``sensor``, ``asset_id``, ``warnings`` (list of str),
        ``provenance`` (field → "given" / "sidecar" / "file" / "default") and anything else found
        (``truth`` for a simulator sidecar).
    tacho : numpy.ndarray, optional
        A tacho channel of the same file, same length and rate (variable-speed analysis).

    Notes
    -----
    Like an ObsPy ``Trace`` (samples plus ``stats``), the metadata travels with the data it
    describes. Equality is identity (``eq=False``): compare ``x`` with numpy instead.
    """

    x: npt.NDArray[np.float64]
    fs: float
    unit: str = "counts"
    channel: str = "0"
    source: str = ""
    meta: dict[str, Any] = field(default_factory=_empty_meta)
    #: tacho channel sampled with ``x`` (pulses; any unit), when read with ``tacho=``
    tacho: npt.NDArray[np.float64] | None = None

    def __post_init__(self) -> None:
        x = np.asarray(self.x, dtype=np.float64)
        if x.ndim != 1:
            raise ParameterError(f"Recording.x must be 1-D, got shape {x.shape}")
        if not x.flags.c_contiguous:
            x = np.ascontiguousarray(x)
        if x.flags.writeable:
            # A read-only view: the Recording cannot change the samples, and the caller's own
            # array (when it was already float64) stays writeable.
            x = x.view()
            x.flags.writeable = False
        object.__setattr__(self, "x", x)
        try:
            fs_hz = float(self.fs)
        except (TypeError, ValueError):
            raise ParameterError(f"Recording.fs must be a number in Hz, got {self.fs!r}") from None
        if not np.isfinite(fs_hz) or fs_hz <= 0:
            raise ParameterError(f"Recording.fs must be a positive finite number, got {self.fs!r}")
        object.__setattr__(self, "fs", fs_hz)
        unit = normalize_unit(self.unit)
        if unit is None:
            raise ParameterError(f"Recording.unit must be one of {UNITS}, got {self.unit!r}")
        object.__setattr__(self, "unit", unit)
        object.__setattr__(self, "channel", str(self.channel))
        object.__setattr__(self, "source", str(self.source))
        meta = dict(self.meta) if self.meta is not None else {}
        meta.setdefault("warnings", [])
        meta.setdefault("provenance", {})
        object.__setattr__(self, "meta", meta)

    @property
    def n_samples(self) -> int:
        """Number of samples."""
        return int(self.x.shape[0])

    @property
    def duration_s(self) -> float:
        """Duration in seconds (``n_samples / fs``)."""
        return self.n_samples / self.fs

    def to_unit(self, unit: str) -> Recording:
        """Return a new Recording with the samples expressed in ``unit``.

        Parameters
        ----------
        unit : {"g", "m/s^2"}
            Target unit (aliases such as ``"m/s2"`` are accepted).

        Returns
        -------
        Recording
            A new recording (the same object when the unit already matches).

        Raises
        ------
        ParameterError
            If the unit is unknown or the recording is in counts (no physical scale known).
        """
        target = normalize_unit(unit)
        if target is None or target == "counts":
            raise ParameterError(f"cannot convert to unit {unit!r}; use 'g' or 'm/s^2'")
        if target == self.unit:
            return self
        if self.unit == "counts":
            raise ParameterError(
                f"{self.source or 'recording'}: samples are in counts (physical unit unknown); "
                "cannot convert to " + target + " without a sensitivity"
            )
        x = g_to_ms2(self.x) if target == "m/s^2" else ms2_to_g(self.x)
        meta = copy.deepcopy(self.meta)
        meta["unit_converted_from"] = self.unit
        return Recording(
            x=x, fs=self.fs, unit=target, channel=self.channel, source=self.source, meta=meta
        )

    def __repr__(self) -> str:
        return (
            f"Recording(channel={self.channel!r}, fs={self.fs:g} Hz, n_samples={self.n_samples}, "
            f"duration_s={self.duration_s:.6g}, unit={self.unit!r}, source={self.source!r})"
        )
