"""A recording's context: the bearing, speed, loads, clearance, unit and asset of its analysis.

The one place that decides where each operating value comes from. Highest first:

1. **given** — an argument of :func:`bearingdiag.analyze` (the command line's ``--bearing``,
   ``--rpm``, ``--radial-load``, ``--axial-load``, ``--clearance``);
2. **manifest** — a batch manifest's matching entries (``bearingdiag batch --manifest``);
3. **sidecar** — the recording's ``NAME.yaml`` (a bearing name, a path — relative paths are
   taken from the sidecar's folder — or an inline ``bearing:`` mapping);
4. **file** — the recording itself (e.g. a CWRU ``X###RPM`` variable);
5. **estimated** (speed only) — the shaft line of the signal, decided later by the pipeline.

The unit and sampling rate are decided when the file is read (:func:`bearingdiag.io.read`:
argument > sidecar > file) and only reported here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from bearingdiag.bearing.geometry import Bearing, bearing_from_sidecar, load_bearing
from bearingdiag.errors import ConfigError, ParameterError
from bearingdiag.report.result import ValueSource

#: Largest shaft speed accepted, in rpm (a 200 000 rpm spindle is already exotic).
RPM_MAX = 200_000.0


#: Where a value of the context came from (see the module docstring for the order).
Source = ValueSource


@dataclass(frozen=True)
class Overrides:
    """Values one level of the precedence sets; ``None`` means "not said at this level".

    Attributes
    ----------
    bearing : Bearing, str, Path or None
        A :class:`~bearingdiag.bearing.geometry.Bearing`, a catalog name or a YAML path.
    rpm : float or None
        Shaft speed in rpm.
    radial_load_n, axial_load_n : float or None
        Loads on the bearing in N.
    clearance_um : float or None
        Diametral radial clearance in µm.
    asset_id : str or None
        Machine / axle / position identifier.
    """

    bearing: Bearing | str | Path | None = None
    rpm: float | None = None
    radial_load_n: float | None = None
    axial_load_n: float | None = None
    clearance_um: float | None = None
    asset_id: str | None = None


@dataclass(frozen=True)
class Context:
    """A recording's resolved context, each value with its :class:`Source`.

    Attributes
    ----------
    bearing : Bearing
    bearing_source : Source
    rpm : float or None
        Nominal shaft speed in rpm; ``None`` when nothing gave it (the pipeline estimates it).
    rpm_source : Source or None
    radial_load_n, axial_load_n : float or None
        Loads the bearing carries in N, shaft weight included (``None``: unknown).
    radial_load_source, axial_load_source : Source or None
    clearance_um : float or None
        Diametral clearance in µm (``None``: the bearing's clearance-class middle is used).
    clearance_source : Source or None
    asset_id : str or None
    asset_source : Source or None
    point : str or None
        Measurement point on the asset (a sidecar's ``point``: "horizontal", "DE" …).
    unit : str
        Unit of the samples (``"g"``, ``"m/s^2"`` or ``"counts"``), as read.
    unit_source : str
        ``given`` / ``sidecar`` / ``file`` / ``default`` (from the reader).
    """

    bearing: Bearing
    bearing_source: Source
    rpm: float | None = None
    rpm_source: Source | None = None
    radial_load_n: float | None = None
    radial_load_source: Source | None = None
    axial_load_n: float | None = None
    axial_load_source: Source | None = None
    clearance_um: float | None = None
    clearance_source: Source | None = None
    asset_id: str | None = None
    asset_source: Source | None = None
    point: str | None = None
    unit: str = "counts"
    unit_source: str = "default"

    @property
    def shaft_hz(self) -> float | None:
        """The nominal shaft frequency in Hz (rpm / 60), ``None`` when the speed is unknown."""
        return None if self.rpm is None else self.rpm / 60.0


def rpm_to_hz(rpm: float) -> float:
    """Shaft frequency in Hz of a speed in rpm (the one rpm → Hz conversion)."""
    return float(rpm) / 60.0


def check_rpm(rpm: float, fs: float | None = None, *, what: str = "rpm") -> float:
    """Validate a shaft speed (the one range check).

    Parameters
    ----------
    rpm : float
        Shaft speed in rpm.
    fs : float, optional
        Sampling rate in Hz: 3× the shaft frequency must lie below Nyquist.
    what : str
        How the value is named in the message.

    Returns
    -------
    float

    Raises
    ------
    ParameterError
        Not a finite number in (0, :data:`RPM_MAX`], or absurd for ``fs``.
    """
    try:
        value = float(rpm)
    except (TypeError, ValueError):
        raise ParameterError(f"{what} must be a number, got {rpm!r}") from None
    if not math.isfinite(value) or value <= 0 or value > RPM_MAX:
        raise ParameterError(f"{what} must be in (0, {RPM_MAX:.0f}], got {rpm}")
    if fs is not None and 3 * rpm_to_hz(value) > fs / 2:
        raise ParameterError(
            f"{what} {value:g} is absurd for fs = {fs:g} Hz (3x shaft above Nyquist)"
        )
    return value


def _pick(
    given: Any, manifest: Any, meta_value: Any, meta_source: str | None
) -> tuple[Any, Source | None]:
    if given is not None:
        return given, Source.GIVEN
    if manifest is not None:
        return manifest, Source.MANIFEST
    if meta_value is not None:
        # the reader says whether the file or its sidecar gave the value
        return meta_value, Source.FILE if meta_source == "file" else Source.SIDECAR
    return None, None


def _sidecar_bearing(value: Any, meta: dict[str, Any], where: str) -> Bearing:
    if isinstance(value, str) and meta.get("sidecar"):
        rel = Path(value)
        beside = Path(str(meta["sidecar"])).parent / rel
        if not rel.is_absolute() and beside.is_file():
            return load_bearing(beside)
    return bearing_from_sidecar(value, where)


def _number(value: Any, what: str) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{what} must be a number, got {value!r}") from None
    if not math.isfinite(v):
        raise ParameterError(f"{what} must be finite, got {value!r}")
    return v


def resolve_context(
    recording: Any,
    given: Overrides | None = None,
    manifest: Overrides | None = None,
) -> Context:
    """Resolve a recording's context from the arguments, a manifest, its sidecar and its file.

    Parameters
    ----------
    recording : Recording
        As read by :func:`bearingdiag.io.read` (its ``meta`` holds what the sidecar and the
        file said and ``meta["provenance"]`` which of the two said it).
    given : Overrides, optional
        Arguments / command-line values (highest precedence).
    manifest : Overrides, optional
        A batch manifest's values for this recording.

    Returns
    -------
    Context

    Raises
    ------
    ConfigError
        No bearing anywhere, or a bearing that cannot be loaded.
    ParameterError
        A speed, load or clearance that is not a valid number.

    Examples
    --------
    >>> import numpy as np
    >>> from bearingdiag.io.recording import Recording
    >>> rec = Recording(x=np.zeros(4096), fs=12000.0, unit="g", meta={"rpm": 1797.0})
    >>> ctx = resolve_context(rec, Overrides(bearing="skf-6205"))
    >>> ctx.rpm, str(ctx.rpm_source), str(ctx.bearing_source)
    (1797.0, 'sidecar', 'given')
    """
    g = given or Overrides()
    m = manifest or Overrides()
    meta: dict[str, Any] = dict(getattr(recording, "meta", None) or {})
    prov: dict[str, Any] = dict(meta.get("provenance") or {})
    src = getattr(recording, "source", "") or "recording"
    fs = float(recording.fs)

    if g.bearing is not None:
        bearing, b_src = load_bearing(g.bearing), Source.GIVEN
    elif m.bearing is not None:
        bearing, b_src = load_bearing(m.bearing), Source.MANIFEST
    elif meta.get("bearing") is not None:
        bearing = _sidecar_bearing(meta["bearing"], meta, f"{src} (sidecar)")
        b_src = Source.SIDECAR
    else:
        raise ConfigError(
            f"{src}: no bearing given (use --bearing NAME|PATH, a manifest 'bearing' column, "
            "or a sidecar 'bearing' key)"
        )

    rpm, rpm_src = _pick(g.rpm, m.rpm, meta.get("rpm"), prov.get("rpm"))
    if rpm is not None:
        what = "rpm" if rpm_src is Source.GIVEN else f"{src}: {rpm_src} rpm"
        rpm = check_rpm(rpm, fs, what=what)

    values: dict[str, Any] = {}
    for key in ("radial_load_n", "axial_load_n", "clearance_um"):
        v, s = _pick(getattr(g, key), getattr(m, key), meta.get(key), prov.get(key))
        if v is not None:
            v = _number(v, key)
        values[key], values[key + "_src"] = v, s

    # a data set's sidecar may say 'asset' (run-to-failure series) rather than 'asset_id'
    asset_meta = meta.get("asset_id") if meta.get("asset_id") is not None else meta.get("asset")
    asset, a_src = _pick(g.asset_id, m.asset_id, asset_meta, prov.get("asset_id"))
    point = meta.get("point")
    return Context(
        bearing=bearing,
        bearing_source=b_src,
        rpm=rpm,
        rpm_source=rpm_src,
        radial_load_n=values["radial_load_n"],
        radial_load_source=values["radial_load_n_src"],
        axial_load_n=values["axial_load_n"],
        axial_load_source=values["axial_load_n_src"],
        clearance_um=values["clearance_um"],
        clearance_source=values["clearance_um_src"],
        asset_id=None if asset is None else str(asset),
        asset_source=a_src,
        point=None if point is None or isinstance(point, dict | list) else str(point),
        unit=str(getattr(recording, "unit", "counts")),
        unit_source=str(prov.get("unit", "default")),
    )


__all__ = ["RPM_MAX", "Context", "Overrides", "Source", "check_rpm", "resolve_context", "rpm_to_hz"]
