"""Broadband RMS velocity from acceleration and its ISO 10816-3:2009 evaluation zone.

The zone table is data (``configs/iso10816.yaml``), tagged with its edition, group and support.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np
import scipy.fft as sfft

from bearingdiag.constants import STANDARD_GRAVITY_M_S2
from bearingdiag.dsp import _validate as V
from bearingdiag.errors import ConfigError, ParameterError

UNITS = {"m/s^2": 1.0, "m/s2": 1.0, "g": STANDARD_GRAVITY_M_S2, "mm/s^2": 1e-3, "mm/s2": 1e-3}
TABLE_NAME = "iso10816.yaml"


@dataclass(frozen=True)
class VelocityResult:
    """Broadband velocity and its ISO 10816-3 zone.

    Attributes
    ----------
    v_rms_mm_s : float
        RMS velocity in the band (mm/s).
    zone : str
        "A", "B", "C" or "D".
    band_hz : tuple of float
        Integration band (Hz).
    boundaries_mm_s : tuple of float
        (A/B, B/C, C/D) boundaries used (mm/s), inclusive upper.
    group : int
        Machine group (1 or 2).
    support : str
        "rigid" or "flexible".
    edition : str
        Standard edition the table comes from, e.g. "10816-3:2009".
    """

    v_rms_mm_s: float
    zone: str
    band_hz: tuple[float, float]
    boundaries_mm_s: tuple[float, float, float]
    group: int
    support: str
    edition: str

    def as_dict(self) -> dict[str, Any]:
        return {
            "v_rms_mm_s": self.v_rms_mm_s,
            "zone": self.zone,
            "band_hz": list(self.band_hz),
            "boundaries_mm_s": list(self.boundaries_mm_s),
            "group": self.group,
            "support": self.support,
            "edition": self.edition,
        }


def band_velocity(
    x,
    fs: float,
    *,
    band_hz: tuple[float, float] = (10.0, 1000.0),
    unit: str = "m/s^2",
    spec: np.ndarray | None = None,
) -> float:
    """RMS velocity (mm/s) of an acceleration record in ``band_hz``, integrated in frequency.

    Parameters
    ----------
    x : array_like, shape (N,)
        Acceleration samples.
    fs : float
        Sampling rate in Hz.
    band_hz : (float, float)
        Band (f1, f2) with 0 < f1 < f2 <= fs/2; ISO 10816-3 uses 10-1000 Hz above 600 rpm and
        2-1000 Hz for 120-600 rpm.
    unit : {"m/s^2", "g", "mm/s^2"}
        Unit of ``x``.
    spec : numpy.ndarray, optional
        ``scipy.fft.rfft(x)`` when the caller has it already (only read; issue 16).

    Returns
    -------
    float
        v_rms in mm/s.

    Notes
    -----
    V(f) = A(f)/(j2πf) on the band, 0 elsewhere; v_rms = √(Σ_band 2|V_k|²)/N (one-sided
    Parseval, rectangular window, whole record). A 100 Hz sine of 1 m/s² peak gives
    1/(2π·100·√2) m/s = 1.1254 mm/s. Integrating in frequency needs no drift high-pass.

    References
    ----------
    ISO 10816-3:2009, §5 and Annex A.

    Examples
    --------
    >>> import numpy as np
    >>> fs = 10000.0; t = np.arange(10000) / fs
    >>> round(band_velocity(np.sin(2 * np.pi * 100 * t), fs), 4)
    1.1254
    """
    fs = V.positive(fs, "fs")
    x = V.signal(x, min_len=16)
    if unit not in UNITS:
        raise ParameterError(f"unit must be one of {', '.join(map(repr, UNITS))}; got {unit!r}")
    f1, f2 = V.band(band_hz, fs)
    if f1 <= 0:
        raise ParameterError(
            f"band_hz lower edge must be > 0 Hz (got {f1:g}); DC cannot be integrated"
        )
    n = x.size
    scale = UNITS[unit]
    if spec is None:
        spec = sfft.rfft(x * scale)
    elif spec.shape != (n // 2 + 1,):
        raise ParameterError(f"spec has {spec.size} bins; an {n}-sample record has {n // 2 + 1}")
    elif scale != 1.0:
        spec = spec * scale
    f = np.arange(spec.size) * fs / n
    sel = (f >= f1) & (f <= f2)
    if n % 2 == 0:
        sel[-1] = False  # the Nyquist bin has no mirror; the band stops below it
    if not np.any(sel):
        raise ParameterError(
            f"band_hz = ({f1:g}, {f2:g}) Hz holds no frequency bin at resolution {fs / n:g} Hz"
        )
    v = spec[sel] / (2j * np.pi * f[sel])
    v_rms = math.sqrt(2.0 * float(np.sum(v.real**2 + v.imag**2))) / n
    return v_rms * 1e3


def _table_paths() -> list[Path]:
    pkg = Path(__file__).resolve().parents[1]  # .../bearingdiag
    return [pkg / "_configs" / TABLE_NAME, pkg.parent / "configs" / TABLE_NAME]


def _parse(path: Path) -> Any:
    """The table file's YAML document (an unchanged shipped table from its parsed copy)."""
    from bearingdiag._yaml import NOT_SHIPPED, shipped_doc

    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise ConfigError(f"cannot read ISO 10816 table {path}: {exc}") from exc
    data = shipped_doc(path, raw)
    if data is not NOT_SHIPPED:
        return data
    import yaml

    try:
        return yaml.load(raw.decode("utf-8"), Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
    except (UnicodeDecodeError, yaml.YAMLError) as exc:
        raise ConfigError(f"cannot read ISO 10816 table {path}: {exc}") from exc


@lru_cache(maxsize=4)
def _load(path: str | None) -> dict[str, Any]:
    if path is None:
        for p in _table_paths():
            if p.is_file():
                path = str(p)
                break
        else:
            raise ConfigError(
                "ISO 10816 table not found (looked in "
                + ", ".join(str(p) for p in _table_paths())
                + ")"
            )
    data = _parse(Path(path))
    if not isinstance(data, dict) or not isinstance(data.get("editions"), dict):
        raise ConfigError(f"ISO 10816 table {path}: missing 'editions' mapping")
    for ed, body in data["editions"].items():
        zones = body.get("zones") if isinstance(body, dict) else None
        if not isinstance(zones, list) or not zones:
            raise ConfigError(f"ISO 10816 table {path}: edition {ed!r} has no 'zones' list")
        for z in zones:
            try:
                ab, bc, cd = float(z["ab"]), float(z["bc"]), float(z["cd"])
                int(z["group"]), str(z["support"])
            except (KeyError, TypeError, ValueError) as exc:
                raise ConfigError(f"ISO 10816 table {path}: bad zone row {z!r}") from exc
            if not 0 < ab < bc < cd:
                raise ConfigError(f"ISO 10816 table {path}: boundaries not increasing in {z!r}")
    return data


def load_iso10816_table(path: str | Path | None = None) -> dict[str, Any]:
    """The ISO 10816 zone table (parsed YAML).

    Looks for ``bearingdiag/_configs/iso10816.yaml`` (installed wheel) and then
    ``<repo>/configs/iso10816.yaml`` (source checkout) unless ``path`` is given.

    Raises
    ------
    bearingdiag.errors.ConfigError
        If the file is missing or malformed.
    """
    return _load(None if path is None else str(path))


def iso10816_boundaries(
    group: int = 2, support: str = "rigid", edition: str = "10816-3:2009", *, table=None
) -> tuple[float, float, float]:
    """(A/B, B/C, C/D) boundaries in mm/s for a machine group, support and edition."""
    data = load_iso10816_table() if table is None else table
    eds = data["editions"]
    if edition not in eds:
        raise ParameterError(f"edition must be one of {', '.join(map(repr, eds))}; got {edition!r}")
    rows = eds[edition]["zones"]
    groups = sorted({int(r["group"]) for r in rows})
    supports = sorted({str(r["support"]) for r in rows})
    if group not in groups:
        raise ParameterError(f"group must be one of {groups} for ISO {edition}; got {group!r}")
    if support not in supports:
        raise ParameterError(
            f"support must be one of {', '.join(map(repr, supports))}; got {support!r}"
        )
    for r in rows:
        if int(r["group"]) == group and str(r["support"]) == support:
            return float(r["ab"]), float(r["bc"]), float(r["cd"])
    raise ParameterError(f"no ISO {edition} row for group {group}, support {support!r}")


def iso10816_zone(
    v_rms_mm_s: float,
    group: int = 2,
    support: str = "rigid",
    edition: str = "10816-3:2009",
) -> str:
    """ISO 10816-3 evaluation zone of an RMS velocity: "A", "B", "C" or "D".

    A value equal to a boundary belongs to the lower zone (inclusive upper boundary).

    Parameters
    ----------
    v_rms_mm_s : float
        Broadband RMS velocity (mm/s), >= 0.
    group : {1, 2}
        Machine group (1: 300 kW-50 MW; 2: 15-300 kW).
    support : {"rigid", "flexible"}
    edition : str
        Table edition; "10816-3:2009" is the only one shipped.

    Returns
    -------
    str

    References
    ----------
    ISO 10816-3:2009, Annex A, Tables A.1/A.2.

    Examples
    --------
    >>> iso10816_zone(1.4), iso10816_zone(1.41), iso10816_zone(5.0, group=1)
    ('A', 'B', 'C')
    """
    try:
        v = float(v_rms_mm_s)
    except (TypeError, ValueError) as exc:
        raise ParameterError(f"v_rms_mm_s must be a number >= 0, got {v_rms_mm_s!r}") from exc
    if not math.isfinite(v) or v < 0:
        raise ParameterError(f"v_rms_mm_s must be a finite number >= 0, got {v_rms_mm_s!r}")
    ab, bc, cd = iso10816_boundaries(group, support, edition)
    if v <= ab:
        return "A"
    if v <= bc:
        return "B"
    if v <= cd:
        return "C"
    return "D"


def iso_band_hz(rpm: float | None = None, edition: str = "10816-3:2009") -> tuple[float, float]:
    """Integration band of the edition: 10-1000 Hz above 600 rpm, 2-1000 Hz for 120-600 rpm."""
    data = load_iso10816_table()
    if edition not in data["editions"]:
        raise ParameterError(f"edition {edition!r} not in the ISO 10816 table")
    bands = data["editions"][edition]["band_hz"]
    if rpm is not None and V.positive(rpm, "rpm") <= 600:
        lo, hi = bands["from_120_to_600_rpm"]
    else:
        lo, hi = bands["above_600_rpm"]
    return float(lo), float(hi)


def iso_velocity(
    x,
    fs: float,
    *,
    unit: str = "m/s^2",
    rpm: float | None = None,
    group: int = 2,
    support: str = "rigid",
    edition: str = "10816-3:2009",
    band_hz: tuple[float, float] | None = None,
) -> VelocityResult:
    """Band velocity of an acceleration record and its ISO 10816-3 zone in one call.

    The band defaults to the edition's (from ``rpm``); when fs/2 is below its upper edge the
    band is cut at fs/2 (the result then under-reads, which the caller should report).
    """
    fs = V.positive(fs, "fs")
    band = iso_band_hz(rpm, edition) if band_hz is None else V.band(band_hz, fs)
    band = (band[0], min(band[1], fs / 2))
    v = band_velocity(x, fs, band_hz=band, unit=unit)
    b = iso10816_boundaries(group, support, edition)
    return VelocityResult(
        v_rms_mm_s=v,
        zone=iso10816_zone(v, group, support, edition),
        band_hz=band,
        boundaries_mm_s=b,
        group=int(group),
        support=support,
        edition=edition,
    )


__all__ = [
    "VelocityResult",
    "band_velocity",
    "iso10816_boundaries",
    "iso10816_zone",
    "iso_band_hz",
    "iso_velocity",
    "load_iso10816_table",
]
