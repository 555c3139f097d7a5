"""The ``bearing`` and ``frequencies`` blocks of the result: typed, frozen, units in the names.

Both are built from what the ``bearing`` layer produced (:meth:`Bearing.summary`,
:meth:`CorrectedFrequencies.as_dict`) by :func:`from_mapping`, which checks every key against
the types: an unknown key or a missing required one is an error, so the JSON keys and the
types cannot drift apart. ``to_dict()`` gives back the same JSON (schema
``bearingdiag.result/2``; unchanged keys).
"""

from __future__ import annotations

import dataclasses
import functools
import types
import typing
from collections.abc import Mapping
from dataclasses import dataclass
from enum import StrEnum
from typing import Any

from bearingdiag.report.jsonsafe import clean_json


class Block:
    """Mixin of the result blocks: ``to_dict()`` (keys = field names, JSON-safe values).

    A block with ``OMIT_NONE`` leaves out its optional fields that are None (the bearing
    summary lists only what the catalogue states).
    """

    OMIT_NONE: typing.ClassVar[bool] = False

    def to_dict(self) -> dict[str, Any]:
        """The block's JSON mapping (keys = field names, JSON-safe values)."""
        d = {f.name: clean_json(getattr(self, f.name)) for f in dataclasses.fields(self)}  # type: ignore[arg-type]
        if self.OMIT_NONE:
            d = {k: v for k, v in d.items() if v is not None}
        return d


def from_mapping(cls: type, data: Mapping[str, Any], where: str = "") -> Any:
    """The typed block ``cls`` from its JSON-shaped mapping (nested blocks, tuples, mappings).

    Raises
    ------
    TypeError
        On a key that is not a field of ``cls``, or a missing field without a default.
    """
    hints, names = _fields_of(cls)
    extra = set(data) - names
    if extra:
        raise TypeError(f"{cls.__name__}{where}: unknown keys {sorted(extra)}")
    kw = {k: _convert(hints[k], v, f"{where}.{k}") for k, v in data.items()}
    return cls(**kw)


@functools.cache
def _fields_of(cls: type) -> tuple[dict[str, Any], frozenset[str]]:
    """The resolved type hints and the field names of the dataclass ``cls``, once per class
    (``typing.get_type_hints`` evaluates every string annotation again on each call: ~0.4 ms
    per block, 16 blocks per analysis; issue 16)."""
    return typing.get_type_hints(cls), frozenset(f.name for f in dataclasses.fields(cls))


def _convert(tp: Any, v: Any, where: str) -> Any:
    if v is None:
        return None
    origin, args = typing.get_origin(tp), typing.get_args(tp)
    if origin in (typing.Union, types.UnionType):
        subs = [a for a in args if a is not type(None)]
        return _convert(subs[0], v, where) if len(subs) == 1 else v
    if origin is tuple:
        item = args[0] if args and (len(args) == 2 and args[1] is Ellipsis) else None
        if item is not None:
            return tuple(_convert(item, x, where) for x in v)
        return tuple(_convert(a, x, where) for a, x in zip(args, v, strict=True))
    if origin in (Mapping, dict, typing.Mapping):
        return types.MappingProxyType(
            {str(k): _convert(args[1], x, f"{where}.{k}") for k, x in v.items()}
        )
    if isinstance(tp, type) and dataclasses.is_dataclass(tp):
        return v if isinstance(v, tp) else from_mapping(tp, v, where)
    if isinstance(tp, type) and issubclass(tp, StrEnum):
        return tp(v)
    if tp is float:
        return float(v)
    return v


# ---- bearing ------------------------------------------------------------------------------


@dataclass(frozen=True)
class ClearanceRangeInfo(Block):
    """A radial internal clearance class as a range (µm; ISO 5753-1)."""

    min_um: float
    max_um: float


@dataclass(frozen=True, kw_only=True)
class BearingInfo(Block):
    """The bearing analysed: geometry (mm, deg), clearance classes (µm) and provenance.

    ``source`` says where each number comes from, ``assumed`` which values are defaults
    (e.g. the groove conformities), ``conformity_assumed`` whether the 0.52 default is used.
    """

    OMIT_NONE: typing.ClassVar[bool] = True

    name: str
    designation: str | None = None
    manufacturer: str | None = None
    type: str
    n_elements: int
    n_rows: int
    element_diameter_mm: float
    pitch_diameter_mm: float
    contact_angle_deg: float
    inner_conformity: float | None = None
    outer_conformity: float | None = None
    roller_length_mm: float | None = None
    bore_mm: float | None = None
    outer_diameter_mm: float | None = None
    width_mm: float | None = None
    clearance_class: str | None = None
    clearance_classes: Mapping[str, ClearanceRangeInfo]
    reference_clearance_um: float | None = None
    source: Mapping[str, str]
    assumed: tuple[str, ...]
    notes: tuple[str, ...]
    conformity_assumed: bool

    @property
    def label(self) -> str:
        """The designation, else the catalogue name."""
        return self.designation or self.name


# ---- frequencies --------------------------------------------------------------------------


@dataclass(frozen=True)
class FaultFrequenciesInfo(Block):
    """Characteristic frequencies (Hz) at one contact angle."""

    ftf_hz: float
    bpfo_hz: float
    bpfi_hz: float
    bsf_hz: float
    bdf_hz: float
    shaft_hz: float
    contact_angle_deg: float


@dataclass(frozen=True)
class FamilyPercent(Block):
    """One correction per characteristic frequency, in % of the classical value."""

    ftf: float
    bpfo: float
    bpfi: float
    bsf: float
    bdf: float


#: The characteristic frequencies, in the order every table lists them.
FAULT_KEYS = tuple(f.name for f in dataclasses.fields(FamilyPercent))


@dataclass(frozen=True)
class CorrectionsPct(Block):
    """The corrections (%): from the operating contact angle, contact deformation, total."""

    contact_angle: FamilyPercent
    deformation: FamilyPercent
    total: FamilyPercent


@dataclass(frozen=True)
class CorrectedFrequenciesInfo(FaultFrequenciesInfo):
    """Corrected frequencies (Hz) at the operating contact angle, with the corrections."""

    contact_angle_source: str = ""
    mean_deflection_um: float | None = None
    corrections_pct: CorrectionsPct | None = None


@dataclass(frozen=True)
class SlipWindow(Block):
    """Each frequency's range (Hz) over the cage slip range ``slip_min``–``slip_max``."""

    slip_min: float
    slip_max: float
    ftf_hz: tuple[float, float]
    bpfo_hz: tuple[float, float]
    bpfi_hz: tuple[float, float]
    bsf_hz: tuple[float, float]
    bdf_hz: tuple[float, float]


@dataclass(frozen=True)
class LoadZoneInfo(Block):
    """The radial load zone (Harris & Kotzalas Ch. 7): ε, half angle (deg), Q_max (N)."""

    model: str
    radial_load_n: float
    clearance_um: float
    epsilon: float
    half_angle_deg: float
    q_max_n: float
    q_max_z_over_fr: float
    delta_r_um: float
    n_loaded: int | None


@dataclass(frozen=True)
class RingModesHz(Block):
    """Ring bending mode frequencies (Hz) by mode number (``"2"`` …) of each ring."""

    outer: Mapping[str, float]
    inner: Mapping[str, float]


@dataclass(frozen=True)
class FrequencyOperating(Block):
    """The operating point the frequencies were computed at."""

    rpm: float
    radial_load_n: float | None
    axial_load_n: float | None
    clearance_um: float | None
    clearance_source: str


@dataclass(frozen=True)
class Frequencies(Block):
    """Classical and corrected fault frequencies with the slip window, load zone, ring modes."""

    classical: FaultFrequenciesInfo
    corrected: CorrectedFrequenciesInfo
    slip_window: SlipWindow
    load_zone: LoadZoneInfo | None
    ring_modes_hz: RingModesHz | None
    operating: FrequencyOperating
    notes: tuple[str, ...] = ()
