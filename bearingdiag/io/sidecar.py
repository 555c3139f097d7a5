"""Sidecar YAML beside a recording (``NAME.yaml`` next to ``NAME.wav``): find, read, normalise.

Two layouts: the real-data one of ``shared/data/real/*.yaml`` (``sample_rate_hz``, ``units``,
``shaft_speed_rpm`` …) and the flat one our simulator writes (``fs``, ``unit``, ``rpm`` …).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from bearingdiag._yaml import structure_problem
from bearingdiag.io._common import fail
from bearingdiag.io.calibration import Calibration, parse_sensitivity
from bearingdiag.io.recording import STANDARD_GRAVITY_MS2, normalize_unit

#: Largest sidecar read, in bytes: metadata, not data.
MAX_SIDECAR_BYTES = 1_000_000

#: Newtons per pound-force (avoirdupois pound 0.45359237 kg × standard gravity; NIST SP 811).
N_PER_LBF = 0.45359237 * STANDARD_GRAVITY_MS2

#: Meta keys with a fixed meaning; sidecar entries of the same name are normalised, never copied.
#: Operating fields every Recording's meta carries (None when nothing says them).
META_FIELDS = (
    "rpm",
    "bearing",
    "radial_load_n",
    "axial_load_n",
    "clearance_um",
    "sensor",
    "asset_id",
)
RESERVED_META = frozenset(
    {
        *META_FIELDS,
        "warnings",
        "provenance",
        "provenance_detail",
        "motor_load_hp",
        "truth",
    }
)

_FS_KEYS = ("fs", "fs_hz", "sample_rate_hz", "sampling_rate_hz", "sample_rate", "sampling_rate")
_UNIT_KEYS = ("unit", "units")
# Keys consumed by normalisation (not copied into meta as they are).
_CONSUMED = frozenset(
    {
        *_FS_KEYS,
        *_UNIT_KEYS,
        "rpm",
        "shaft_speed_rpm",
        "shaft_speed_rpm_from_signal",
        "bearing",
        "load",
        "radial_load_n",
        "axial_load_n",
        "radial_load_lbf",
        "axial_load_lbf",
        "motor_load_hp",
        "clearance_um",
        "sensor",
        "sensor_location",
        "asset_id",
        "truth",
        "channel",
        "channels",
        "sensitivity",
        "sensitivity_mv_per_g",
        "full_scale_v",
    }
)


@dataclass
class Sidecar:
    """A sidecar's content, normalised.

    ``meta`` holds the normalised fields (``rpm``, ``bearing``, ``radial_load_n`` …) and every
    other key of the file as found; ``detail`` says, per field, which key gave it.
    """

    path: Path
    fs: float | None = None
    unit: str | None = None
    channel: str | None = None
    channels: list[str] | None = None
    calibration: Calibration | None = None
    n_samples: int | None = None
    meta: dict[str, Any] = field(default_factory=dict)
    detail: dict[str, str] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)


def find_sidecar(path: Path) -> Path | None:
    """Return the sidecar of ``path`` (``NAME.yaml``, ``NAME.yml`` or ``NAME.EXT.yaml``), if any."""
    for cand in (path.with_suffix(".yaml"), path.with_suffix(".yml"), Path(f"{path}.yaml")):
        if cand != path and cand.is_file():
            return cand
    return None


def load_sidecar(path: Path) -> Sidecar:
    """Read and normalise the sidecar at ``path``.

    Parameters
    ----------
    path : Path
        The YAML file (read with ``yaml.safe_load``; refused above :data:`MAX_SIDECAR_BYTES`).

    Returns
    -------
    Sidecar

    Raises
    ------
    InputError
        Unreadable, too large, not YAML, not a mapping, or a value of the wrong kind.
    """
    import yaml

    try:
        size = path.stat().st_size
        if size > MAX_SIDECAR_BYTES:
            raise fail(path, f"sidecar is {size} bytes, larger than the {MAX_SIDECAR_BYTES} limit")
        raw = path.read_bytes()[: MAX_SIDECAR_BYTES + 1]
    except OSError as exc:
        raise fail(path, f"cannot read sidecar ({exc.strerror or exc})") from None
    if len(raw) > MAX_SIDECAR_BYTES:
        raise fail(path, f"sidecar is larger than the {MAX_SIDECAR_BYTES} byte limit")
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise fail(path, "sidecar is not UTF-8 text") from None
    problem = structure_problem(text)  # deep nesting / alias bombs: refused fast, one line
    if problem is not None:
        raise fail(path, f"sidecar YAML {problem}")
    try:
        doc = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        where = getattr(exc, "problem_mark", None)
        line = f" at line {where.line + 1}" if where is not None else ""
        raise fail(path, f"sidecar is not valid YAML{line}") from None
    if doc is None:
        doc = {}
    if not isinstance(doc, dict):
        raise fail(path, f"sidecar must be a YAML mapping, got {type(doc).__name__}")
    return normalise(doc, path)


def normalise(doc: dict[str, Any], path: Path) -> Sidecar:
    """Turn a parsed sidecar mapping into a :class:`Sidecar` (see :func:`load_sidecar`)."""
    sc = Sidecar(path=path)
    doc = {str(k): v for k, v in doc.items()}

    for key in _FS_KEYS:
        if doc.get(key) is not None:
            sc.fs = _positive(doc[key], key, path)
            sc.detail["fs"] = key
            break
    for key in _UNIT_KEYS:
        if doc.get(key) is not None:
            unit = normalize_unit(str(doc[key]))
            if unit is None:
                raise fail(path, f"sidecar {key} {doc[key]!r} is not g, m/s^2 or counts")
            sc.unit = unit
            sc.detail["unit"] = key
            break

    # Speed: the speed seen in the signal beats the stated one when the data set gives it.
    from_signal = doc.get("shaft_speed_rpm_from_signal")
    if from_signal is not None:
        sc.meta["rpm"] = _positive(from_signal, "shaft_speed_rpm_from_signal", path)
        stated = doc.get("shaft_speed_rpm")
        sc.detail["rpm"] = "shaft_speed_rpm_from_signal" + (
            f" (preferred over shaft_speed_rpm={stated})" if stated is not None else ""
        )
        if stated is not None:
            sc.meta["rpm_stated"] = _positive(stated, "shaft_speed_rpm", path)
    else:
        for key in ("rpm", "shaft_speed_rpm"):
            if doc.get(key) is not None:
                sc.meta["rpm"] = _positive(doc[key], key, path)
                sc.detail["rpm"] = key
                break
    if "shaft_speed_suspect" in doc:
        sc.meta["rpm_suspect"] = bool(doc["shaft_speed_suspect"])

    bearing = doc.get("bearing")
    if bearing is not None:
        if not isinstance(bearing, str | dict):
            raise fail(path, f"sidecar bearing must be a name or a mapping, got {bearing!r}")
        sc.meta["bearing"] = bearing
        sc.detail["bearing"] = "bearing"

    for key in ("radial_load_n", "axial_load_n", "clearance_um"):
        if doc.get(key) is not None:
            sc.meta[key] = _finite(doc[key], key, path)
            sc.detail[key] = key
    for key, target in (("radial_load_lbf", "radial_load_n"), ("axial_load_lbf", "axial_load_n")):
        if doc.get(key) is not None and target not in sc.meta:
            sc.meta[target] = _finite(doc[key], key, path) * N_PER_LBF
            sc.detail[target] = f"{key} (x {N_PER_LBF:.6f} N/lbf)"
    if doc.get("motor_load_hp") is not None:
        sc.meta["motor_load_hp"] = _finite(doc["motor_load_hp"], "motor_load_hp", path)
        sc.detail["motor_load_hp"] = "motor_load_hp"
    if doc.get("load") is not None:
        _load(doc["load"], sc)

    if doc.get("sensor") is not None:
        sc.meta["sensor"] = doc["sensor"]
        sc.detail["sensor"] = "sensor"
    elif doc.get("sensor_location") is not None:
        sc.meta["sensor"] = doc["sensor_location"]
        sc.detail["sensor"] = "sensor_location"
    if doc.get("asset_id") is not None:
        sc.meta["asset_id"] = str(doc["asset_id"])
        sc.detail["asset_id"] = "asset_id"
    if doc.get("truth") is not None:
        sc.meta["truth"] = doc["truth"]

    if doc.get("channel") is not None:
        if not isinstance(doc["channel"], str | int) or isinstance(doc["channel"], bool):
            raise fail(path, f"sidecar channel must be a name, got {doc['channel']!r}")
        sc.channel = str(doc["channel"])
    if doc.get("channels") is not None:
        chans = doc["channels"]
        if not isinstance(chans, list) or not all(isinstance(c, str | int) for c in chans):
            raise fail(path, "sidecar channels must be a list of names")
        sc.channels = [str(c) for c in chans]

    sens = doc.get("sensitivity")
    if sens is None and doc.get("sensitivity_mv_per_g") is not None:
        sens = {"mv_per_g": doc["sensitivity_mv_per_g"], "full_scale_v": doc.get("full_scale_v")}
    if sens is not None:
        try:
            sc.calibration = parse_sensitivity(sens)
        except ValueError as exc:
            raise fail(path, f"sidecar {exc}") from None

    n = doc.get("n_samples")
    if isinstance(n, int) and not isinstance(n, bool):
        sc.n_samples = n

    extra: dict[str, Any] = {}
    for key, value in doc.items():
        if key in _CONSUMED:
            continue
        if key in RESERVED_META:
            extra[key] = value
        else:
            sc.meta.setdefault(key, value)
    if extra:
        sc.meta["sidecar_extra"] = extra
    return sc


def _load(load: Any, sc: Sidecar) -> None:
    """Interpret ``load: {value, unit}`` (or a bare number in N)."""
    if isinstance(load, bool):
        raise fail(sc.path, f"sidecar load must be a number or {{value, unit}}, got {load!r}")
    if isinstance(load, int | float):
        if "radial_load_n" not in sc.meta:
            sc.meta["radial_load_n"] = _finite(load, "load", sc.path)
            sc.detail["radial_load_n"] = "load (no unit: taken as N)"
        return
    if not isinstance(load, dict) or "value" not in load:
        raise fail(sc.path, f"sidecar load must be a number or {{value, unit}}, got {load!r}")
    value = load.get("value")
    if value is None:
        return
    value = _finite(value, "load.value", sc.path)
    unit_text = str(load.get("unit") or "N")
    head = re.split(r"[\s(,;]", unit_text.strip(), maxsplit=1)[0].lower()
    target = "axial_load_n" if "axial" in unit_text.lower() else "radial_load_n"
    factors = {
        "n": 1.0,
        "kn": 1e3,
        "lbf": N_PER_LBF,
        "lb": N_PER_LBF,
        "lbs": N_PER_LBF,
        "kgf": STANDARD_GRAVITY_MS2,
    }
    if head in factors:
        if target not in sc.meta:
            sc.meta[target] = value * factors[head]
            conv = "" if head == "n" else f" (x {factors[head]:.6g} N/{head})"
            sc.detail[target] = f"load {value:g} {head}{conv}"
        sc.meta["load_note"] = unit_text
    elif re.fullmatch(r"hp|horsepower", head):
        sc.meta["motor_load_hp"] = value
        sc.detail["motor_load_hp"] = "load (hp: motor load, not a bearing force)"
        sc.meta["load_note"] = unit_text
    elif head in ("kw", "w"):
        sc.meta["motor_load_kw"] = value * (1e-3 if head == "w" else 1.0)
        sc.meta["load_note"] = unit_text
    else:
        sc.meta["load"] = load
        sc.warnings.append(f"sidecar load unit {unit_text!r} not understood; kept as 'load'")


def _finite(value: Any, key: str, path: Path) -> float:
    if isinstance(value, bool):
        raise fail(path, f"sidecar {key} must be a number, got {value!r}")
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise fail(path, f"sidecar {key} must be a number, got {value!r}") from None
    if not math.isfinite(out):
        raise fail(path, f"sidecar {key} must be finite, got {value!r}")
    return out


def _positive(value: Any, key: str, path: Path) -> float:
    out = _finite(value, key, path)
    if out <= 0:
        raise fail(path, f"sidecar {key} must be positive, got {value!r}")
    return out
