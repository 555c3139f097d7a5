"""Writing a simulation to disk: the signal (WAV or CSV) and its truth sidecar YAML.

Written through the atomic writers of :mod:`bearingdiag.io.write` (one writer for the package).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from bearingdiag.errors import InputError, ParameterError
from bearingdiag.io.write import write_csv, write_sidecar, write_wav


def _wav(path: Path, x: np.ndarray, fs: float, unit: str) -> None:
    """Float32 WAV through :func:`bearingdiag.io.write.write_wav` (no PEAK chunk: the same
    samples give the same bytes)."""
    write_wav(path, x, fs, unit=unit, subtype="FLOAT")


def _csv(path: Path, x: np.ndarray, fs: float, unit: str) -> None:
    write_csv(path, x, fs, unit=unit, time_column=True, channel_names=["acc_resonator"])


def _plain(v: Any) -> Any:
    """Convert to YAML-safe builtins (no numpy scalars, no NaN)."""
    if isinstance(v, dict):
        return {str(k): _plain(u) for k, u in v.items()}
    if isinstance(v, list | tuple):
        return [_plain(u) for u in v]
    if isinstance(v, np.ndarray):
        return [_plain(u) for u in v.tolist()]
    if isinstance(v, bool | np.bool_):
        return bool(v)
    if isinstance(v, int | np.integer):
        return int(v)
    if isinstance(v, float | np.floating):
        f = float(v)
        return f if math.isfinite(f) else None
    return v


def _sidecar(path: Path, mapping: dict[str, Any]) -> None:
    write_sidecar(path, mapping)


def sidecar_mapping(result: Any, bearing_label: str) -> dict[str, Any]:
    """The sidecar contract: fs, unit, rpm (or rpm_profile: time_s, rpm lists at varying
    speed), bearing, loads, clearance, generator, truth.

    ``radial_load_n`` is the radial load the bearing carries (the static solution, F_r plus the
    shaft weight for the k_s = 0 presets), as ``analyze`` reads it; ``external_radial_load_n``
    is the external F_r given to ``simulate``.
    """
    from bearingdiag._version import __version__

    t = result.truth
    if "rpm_profile" in t:  # varying speed: the curve, not one rpm, describes the record
        speed = {"rpm_profile": {k: t["rpm_profile"][k] for k in ("time_s", "rpm")}}
    else:
        speed = {"rpm": t["rpm"]}
    return _plain(
        {
            "fs": result.fs,
            "unit": result.unit,
            **speed,
            "bearing": bearing_label,
            # the load the bearing carries (F_r + shaft weight): what analyze reads as the
            # radial load; the model's external F_r (physics.md §3.1) is kept beside it
            "radial_load_n": t["static"]["bearing_load_n"],
            "external_radial_load_n": t["radial_load_n"],
            "axial_load_n": 0.0,
            "clearance_um": t["clearance_um"],
            "generator": f"bearingdiag simulate {__version__}",
            "truth": t,
            "warnings": list(result.warnings),
        }
    )


def write_simulation(result: Any, out: str | Path, bearing_label: str) -> tuple[Path, Path]:
    """Write ``result.x`` to ``out`` (.wav float32 or .csv with a time column) and ``out.yaml``.

    Returns the signal and sidecar paths. Both are written atomically (temporary file + rename).
    """
    p = Path(out)
    ext = p.suffix.lower()
    if ext not in (".wav", ".csv"):
        raise ParameterError(f"{p}: output must end in .wav or .csv")
    if p.is_dir():
        raise InputError(f"{p}: is a directory")
    try:
        if ext == ".wav":
            _wav(p, result.x, result.fs, result.unit)
        else:
            _csv(p, result.x, result.fs, result.unit)
        side = p.with_suffix(".yaml")
        _sidecar(side, sidecar_mapping(result, bearing_label))
    except OSError as exc:
        raise InputError(f"{p}: cannot write ({exc.strerror or exc})") from None
    return p, side
