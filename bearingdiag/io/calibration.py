"""Sensitivity of an integer-PCM recording: how digital full scale maps to acceleration.

Accepted forms are parsed here once, for the ``sensitivity=`` argument and for sidecars alike.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from bearingdiag.constants import STANDARD_GRAVITY_M_S2

_NUM = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"
_SENS_RE = re.compile(
    rf"^\s*(?P<s>{_NUM})\s*(?P<su>mv|v)\s*/\s*\(?\s*(?P<au>g|m/s\^?2|m/s²)\s*\)?\s*"
    rf"(?:@|,|;|\bfs\b|\bat\b|\bfull[- ]?scale\b)\s*(?:=\s*)?(?P<v>{_NUM})\s*v\s*(?:fs)?\s*$",
    re.IGNORECASE,
)
_FS_RE = re.compile(
    rf"^\s*(?:fs\s*=?\s*)?(?P<v>{_NUM})\s*(?P<au>g|m/s\^?2|m/s²)\s*"
    r"(?:/\s*)?(?:fs|full[- ]?scale)?\s*$",
    re.IGNORECASE,
)


@dataclass(frozen=True)
class Calibration:
    """Physical acceleration at digital full scale.

    Parameters
    ----------
    full_scale : float
        Acceleration (in ``unit``) that corresponds to digital full scale (±1.0 after dividing
        the integer code by ``2**(bits-1)``).
    unit : {"g", "m/s^2"}
        Unit of ``full_scale``.
    text : str
        How it was given, for the record.
    """

    full_scale: float
    unit: str
    text: str


def parse_sensitivity(value: Any) -> Calibration:
    """Parse a sensitivity given as text, a pair or a mapping.

    Parameters
    ----------
    value : str, tuple or mapping
        - ``"100 mV/g @ 5 V"``: sensor sensitivity (mV/g, V/g, mV/(m/s^2) or V/(m/s^2)) and the
          ADC's full-scale voltage (the input voltage that reads as digital full scale). Full scale
          in g is then 5 V / 0.1 V/g = 50 g.
        - ``"50 g FS"`` or ``"490 m/s^2 FS"``: the acceleration at digital full scale directly.
        - ``(100.0, 5.0)``: the pair (mV/g, full-scale volts).
        - a mapping with ``mv_per_g`` (or ``sensitivity_mv_per_g``, ``v_per_g``,
          ``mv_per_ms2``) and ``full_scale_v``; or ``full_scale_g`` / ``full_scale_ms2``.

    Returns
    -------
    Calibration

    Raises
    ------
    ValueError
        If the form is not understood or a number is not positive and finite (callers turn this
        into ParameterError or InputError naming the file).
    """
    if isinstance(value, Calibration):
        return value
    if isinstance(value, str):
        m = _SENS_RE.match(value)
        if m:
            sens = float(m["s"]) * (1e-3 if m["su"].lower() == "mv" else 1.0)
            unit = "g" if m["au"].lower() == "g" else "m/s^2"
            return _from_volts(sens, unit, float(m["v"]), value.strip())
        m = _FS_RE.match(value)
        if m:
            unit = "g" if m["au"].lower() == "g" else "m/s^2"
            return _checked(float(m["v"]), unit, value.strip())
        raise ValueError(
            f"sensitivity {value!r} not understood; use e.g. '100 mV/g @ 5 V' or '50 g FS'"
        )
    if isinstance(value, Mapping):
        keys = {str(k).lower(): v for k, v in value.items()}
        fs_v = keys.get("full_scale_v")
        for key, scale, unit in (
            ("mv_per_g", 1e-3, "g"),
            ("sensitivity_mv_per_g", 1e-3, "g"),
            ("v_per_g", 1.0, "g"),
            ("sensitivity_v_per_g", 1.0, "g"),
            ("mv_per_ms2", 1e-3, "m/s^2"),
            ("sensitivity_mv_per_ms2", 1e-3, "m/s^2"),
        ):
            if key in keys:
                if fs_v is None:
                    raise ValueError(f"sensitivity {key} needs full_scale_v (ADC full-scale volts)")
                return _from_volts(
                    _num(keys[key], key) * scale,
                    unit,
                    _num(fs_v, "full_scale_v"),
                    f"{keys[key]} {key} @ {fs_v} V",
                )
        if "full_scale_g" in keys:
            return _checked(_num(keys["full_scale_g"], "full_scale_g"), "g", "full_scale_g")
        if "full_scale_ms2" in keys:
            return _checked(
                _num(keys["full_scale_ms2"], "full_scale_ms2"), "m/s^2", "full_scale_ms2"
            )
        raise ValueError(f"sensitivity mapping {dict(keys)!r} has no mv_per_g/full_scale_v")
    if isinstance(value, tuple | list) and len(value) == 2:
        mv_per_g = _num(value[0], "mV/g")
        return _from_volts(
            mv_per_g * 1e-3,
            "g",
            _num(value[1], "full-scale volts"),
            f"{value[0]} mV/g @ {value[1]} V",
        )
    raise ValueError(
        f"sensitivity {value!r} not understood; give '100 mV/g @ 5 V', '50 g FS' or "
        "(mV_per_g, full_scale_V)"
    )


def _num(value: Any, name: str) -> float:
    if isinstance(value, bool):
        raise ValueError(f"{name} must be a number, got {value!r}")
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    return out


def _from_volts(sens_v_per_unit: float, unit: str, full_scale_v: float, text: str) -> Calibration:
    if not (math.isfinite(sens_v_per_unit) and sens_v_per_unit > 0):
        raise ValueError(f"sensitivity must be positive, got {text!r}")
    if not (math.isfinite(full_scale_v) and full_scale_v > 0):
        raise ValueError(f"full-scale voltage must be positive, got {text!r}")
    return _checked(full_scale_v / sens_v_per_unit, unit, text)


def _checked(full_scale: float, unit: str, text: str) -> Calibration:
    if not (math.isfinite(full_scale) and full_scale > 0):
        raise ValueError(f"full scale must be a positive acceleration, got {text!r}")
    return Calibration(full_scale=full_scale, unit=unit, text=text)


def full_scale_in(cal: Calibration, unit: str) -> float:
    """Full scale of ``cal`` expressed in ``unit`` ("g" or "m/s^2")."""
    if unit == cal.unit:
        return cal.full_scale
    if unit == "m/s^2":
        return cal.full_scale * STANDARD_GRAVITY_M_S2
    return cal.full_scale / STANDARD_GRAVITY_M_S2
