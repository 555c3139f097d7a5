"""The analysis result: frozen, typed dataclasses and their versioned JSON form.

``Result.to_dict()`` is the ``analyze --json`` document, schema :data:`SCHEMA`
(``bearingdiag.result/2``); :func:`json_schema` generates its JSON Schema from these types.
Every block is a frozen dataclass whose field names carry their units (``fs_hz``, ``rpm``,
``rms_m_s2``, ``v_rms_mm_s``); the JSON keys are the field names. Changes from ``/1``
(README, "JSON result"): indicator keys carry units (``rms_m_s2``, ``peak_m_s2``,
``mean_m_s2``; ``n`` → ``n_samples``; ``amplitude_unit``), ``operating.rpm_source`` is one of
:class:`ValueSource` (``refined from signal`` is ``operating.rpm_refined``), a speed estimate
below its confidence threshold is ``null`` with ``rpm_confidence`` and ``rpm_estimate_note``,
loads carry their source, ``source.point``, and the verdict may be ``unknown`` (a record too
short for one).

Blocks are read by attribute (``res.operating.rpm``); ``bearing`` and ``frequencies`` are
typed too (:mod:`bearingdiag.report.result_bearing`), with the same JSON keys as before.
"""

from __future__ import annotations

import dataclasses
import json
import types
import typing
from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

import numpy as np

from bearingdiag.report.jsonsafe import clean_json
from bearingdiag.report.result_bearing import BearingInfo, Block, Frequencies, from_mapping
from bearingdiag.report.result_severity import Severity

SCHEMA = "bearingdiag.result/2"
#: Verdicts: a fault family, "none", or "unknown" (a record too short for a verdict).
FAULTS = ("none", "outer", "inner", "ball", "cage", "unknown")


class ValueSource(StrEnum):
    """Where a value of the analysis came from (precedence: :mod:`bearingdiag.diagnose.context`)."""

    GIVEN = "given"
    MANIFEST = "manifest"
    SIDECAR = "sidecar"
    FILE = "file"
    ESTIMATED = "estimated"
    DEFAULT = "default"


@dataclass(frozen=True)
class Source(Block):
    """The recording analysed.

    ``unit`` is the unit of the recording's samples as read (``g``, ``m/s^2`` or ``counts``);
    the analysis itself works in m/s².
    """

    file: str
    channel: str
    fs_hz: float
    unit: str
    n_samples: int
    duration_s: float
    asset_id: str | None = None
    point: str | None = None


@dataclass(frozen=True)
class SpeedCurvePoints(Block):
    """A speed curve sampled for the report (at most 400 points; issue 15)."""

    time_s: tuple[float, ...]
    rpm: tuple[float, ...]
    confidence: tuple[float, ...]
    lost: tuple[bool, ...]


@dataclass(frozen=True)
class SpeedProfile(Block):
    """The speed over the record and the domain it was analysed in (issue 15).

    ``source`` is ``tacho``, ``profile`` or ``tacholess``; ``domain`` is ``order`` when the
    speed spread would smear the envelope lines (``reason`` says by how much) and ``time``
    otherwise; ``confidence`` is the mean per-step confidence (0–1).
    """

    min_rpm: float
    max_rpm: float
    mean_rpm: float
    source: str
    method: str
    confidence: float
    lost_fraction: float
    domain: str
    reason: str
    curve: SpeedCurvePoints | None = None


@dataclass(frozen=True)
class FamilyOrder(Block):
    """A family read in the order domain: expected and found order (× shaft speed)."""

    fault: str
    expected_order: float
    found_order: float | None
    detected: bool


@dataclass(frozen=True)
class Operating(Block):
    """The operating point used: speed with its source and check, loads, clearance.

    ``rpm_estimated`` is the signal's shaft speed when the estimate is confident
    (``rpm_confidence`` ≥ 0.3), else ``None`` with ``rpm_estimate_note`` saying why;
    ``rpm_refined`` says the given speed was replaced by the agreeing, confident estimate.
    ``clearance_source`` is a :class:`ValueSource` or the bearing-class rule used.
    """

    rpm: float
    rpm_source: ValueSource
    shaft_hz: float
    rpm_given: float | None = None
    rpm_refined: bool = False
    rpm_estimated: float | None = None
    rpm_confidence: float | None = None
    rpm_estimate_note: str | None = None
    rpm_disagreement_pct: float | None = None
    radial_load_n: float | None = None
    radial_load_source: ValueSource | None = None
    axial_load_n: float | None = None
    axial_load_source: ValueSource | None = None
    clearance_um: float | None = None
    clearance_source: str | None = None
    speed_profile: SpeedProfile | None = None  # varying speed (tacho, profile, tacholess)


@dataclass(frozen=True)
class BandCandidate(Block):
    """One candidate envelope band (kurtogram, targeted or cepstrally pre-whitened full band).

    ``cells_searched`` is the number of cells the band was chosen among for its families'
    series (the targeted band, methods.md §4 item 6): every family p-value found in it is
    multiplied by it (Bonferroni over the cells), and by 2 more for a family read through the
    transient gate where the gate changed a cell (one of the cells × two readings; its
    evidence note says so: ``targeted.searched``). 1 for the bands not chosen by a series.
    """

    method: str
    center_hz: float
    bandwidth_hz: float
    level: float | None
    kurtosis: float
    impulsive_z: float
    cells_searched: int = 1


@dataclass(frozen=True)
class Band(Block):
    """The band the diagnosis used (or, with no fault, the most impulsive candidate).

    The band-passed signal of this band, for plots, travels in :attr:`Result.artifacts`
    (``Artifacts.filtered``): the report draws it and does not filter.
    """

    method: str
    center_hz: float
    bandwidth_hz: float
    level: float | None
    kurtosis: float
    impulsive_z: float
    impulsive: bool
    min_band_hz: float
    candidates: tuple[BandCandidate, ...] = ()
    cells_searched: int = 1  # as in BandCandidate: the p-values' Bonferroni factor


@dataclass(frozen=True)
class ShaftLine(Block):
    """A shaft-order line: order, frequency, level over its local floor (dB) and velocity
    amplitude relative to the 1x line (:mod:`bearingdiag.diagnose.machine`)."""

    order: float
    frequency_hz: float
    prominence_db: float
    velocity_rel_1x: float


@dataclass(frozen=True)
class MachineHint(Block):
    """A machine condition (imbalance, misalignment, looseness) suggested by shaft-synchronous
    lines, reported beside the bearing verdict and never instead of it."""

    kind: str
    reason: str
    lines: tuple[ShaftLine, ...] = ()


@dataclass(frozen=True)
class Diagnosis(Block):
    """The verdict: a fault family, ``none`` or ``unknown`` (``reason`` says why)."""

    fault: str
    confidence: float | None
    also_detected: tuple[str, ...] = ()
    reason: str | None = None
    machine_hints: tuple[MachineHint, ...] = ()
    domain: str = "time"  # "order" when read in a squared envelope order spectrum
    orders: tuple[FamilyOrder, ...] = ()


@dataclass(frozen=True)
class Indicators(Block):
    """Statistical indicators of the acceleration (mean removed).

    Dimensional ones are in m/s² (``None`` when the recording's unit is unknown, counts);
    ratios are dimensionless; definitions in :func:`bearingdiag.dsp.indicators.indicators`.
    """

    rms_m_s2: float | None
    peak_m_s2: float | None
    mean_m_s2: float | None
    crest_factor: float
    kurtosis: float
    excess_kurtosis: float
    skewness: float
    impulse_factor: float
    shape_factor: float
    clearance_factor: float
    zero_crossing_rate_hz: float
    n_samples: int
    amplitude_unit: str = "m/s^2"


@dataclass(frozen=True)
class IsoZone(Block):
    """ISO 10816-3 evaluation of the band velocity (``None`` values when the unit is unknown)."""

    v_rms_mm_s: float | None
    zone: str | None
    group: int | None = None
    support: str | None = None
    band_hz: tuple[float, float] | None = None
    edition: str | None = None
    note: str | None = None


@dataclass(frozen=True)
class SeverityNotAssessed(Block):
    """The severity block when none is computed (a record too short for a verdict)."""

    status: str
    fault: str
    iso10816_zone: str | None
    summary: str
    notes: tuple[str, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        """JSON mapping, with ``class: null`` like a graded severity's ``class`` key."""
        d = super().to_dict()
        d["class"] = None
        return d


@dataclass(frozen=True)
class HarmonicTest:
    """One harmonic (or sideband) of a fault family tested against the local SES floor."""

    k: int
    order: int  # sideband order m (0 = the harmonic itself)
    expected_hz: float
    found_hz: float | None
    amplitude: float
    floor: float
    margin_db: float
    threshold_db: float
    passed: bool
    masked_by: str | None = None  # e.g. "shaft harmonic 3x" when the window is unusable

    def to_dict(self) -> dict[str, Any]:
        return clean_json(self.__dict__)


@dataclass(frozen=True)
class UpperCarrierTest:
    """A family's joint test in the whitened carriers above the diagnosis band
    (:func:`~bearingdiag.diagnose.carrier.upper_band_test`): the carriers tested and the
    p-value found there."""

    lo_hz: float
    hi_hz: float
    p_value: float


#: ``field`` metadata of a result field that is internal to the analysis (a cache one rule
#: hands to a later one): left out of :meth:`FamilyEvidence.to_dict` and of the schema
INTERNAL = "internal"


def serialised_items(block: Any) -> dict[str, Any]:
    """The fields of the dataclass ``block`` that its JSON carries, by name (those not marked
    :data:`INTERNAL`)."""
    return {
        f.name: getattr(block, f.name)
        for f in dataclasses.fields(block)
        if not f.metadata.get(INTERNAL, False)
    }


@dataclass(frozen=True)
class FamilyEvidence:
    """Evidence for one fault family (outer, inner, ball, cage) in one SES."""

    fault: str
    expected_hz: float
    found_hz: float | None
    apparent_slip: float | None
    margin_db: float
    p_value: float
    detected: bool
    score_db: float
    band_method: str
    harmonics: tuple[HarmonicTest, ...] = ()
    sidebands: tuple[HarmonicTest, ...] = ()
    sidebands_confirmed: bool = False
    explained_by: str | None = None
    notes: tuple[str, ...] = ()
    #: an outer-race series below the demodulation floor kept because the record holds none of
    #: its first harmonics 1–3 (a varying compliance's strongest lines): the later rules key on
    #: it; the document states it in ``notes`` (so it is not serialised a second time)
    no_first_harmonics: bool = False
    #: what the load-zone rule (``band_rules.load_zone_rule``) made of a BPFO series: "refused"
    #: as a healthy loaded bearing's varying compliance, "kept" at the share 1/2 because
    #: nothing tells it from one, None where it did not apply; the later rules key on it, the
    #: document states it in ``notes``
    load_zone: typing.Literal["refused", "kept"] | None = None
    #: the carrier test above the band the load-zone rule made, which the carrier share reuses
    #: instead of repeating it; internal: not serialised, not in the schema, not compared (the
    #: carrier share's note states it)
    carriers_above: UpperCarrierTest | None = field(
        default=None, compare=False, repr=False, metadata={INTERNAL: True}
    )

    def to_dict(self) -> dict[str, Any]:
        skip = ("harmonics", "sidebands", "no_first_harmonics", "load_zone")
        d = {k: v for k, v in serialised_items(self).items() if k not in skip}
        d["harmonics"] = [h.to_dict() for h in self.harmonics]
        d["sidebands"] = [s.to_dict() for s in self.sidebands]
        return clean_json(d)


@dataclass(frozen=True)
class Artifacts:
    """Arrays kept for plots and reports (not serialised to JSON).

    ``filtered`` is the start of the record band-passed in the diagnosis band
    (``filtered_band_hz``; pre-whitened for the ``cpw`` band), computed by the pipeline with
    the same spectral mask as the SES, so a plot shows the band the diagnosis used.
    """

    ses_alpha_hz: np.ndarray | None = None
    ses_amplitude: np.ndarray | None = None
    ses_dc: float | None = None
    kurtogram: Any = None
    filtered: np.ndarray | None = None
    filtered_fs: float | None = None
    raw: np.ndarray | None = None
    raw_fs: float | None = None
    filtered_band_hz: tuple[float, float] | None = None


@dataclass(frozen=True)
class Result:
    """Everything one analysis found; :meth:`to_dict` is the JSON document.

    ``bearing`` is the bearing's summary (geometry, clearance classes, provenance) and
    ``frequencies`` the classical and corrected fault frequencies with the slip window, load
    zone and ring modes; either may be given as the ``bearing`` layer's mapping
    (:meth:`Bearing.summary`, :meth:`CorrectedFrequencies.as_dict`), which is checked key by
    key into its typed block (:func:`~bearingdiag.report.result_bearing.from_mapping`);
    ``severity`` is a :class:`~bearingdiag.report.result_severity.Severity` or
    :class:`SeverityNotAssessed`.
    """

    source: Source
    bearing: BearingInfo
    operating: Operating
    frequencies: Frequencies
    band: Band
    diagnosis: Diagnosis
    evidence: tuple[FamilyEvidence, ...]
    indicators: Indicators
    iso10816: IsoZone
    severity: Severity | SeverityNotAssessed
    warnings: tuple[str, ...]
    timings_s: Mapping[str, float] = field(default_factory=dict)
    version: str = ""
    artifacts: Artifacts = field(default_factory=Artifacts, compare=False, repr=False)

    def __post_init__(self) -> None:
        if isinstance(self.bearing, Mapping):
            object.__setattr__(self, "bearing", from_mapping(BearingInfo, self.bearing))
        if isinstance(self.frequencies, Mapping):
            object.__setattr__(self, "frequencies", from_mapping(Frequencies, self.frequencies))

    @property
    def fault(self) -> str:
        """The verdict: one of 'none', 'outer', 'inner', 'ball', 'cage', 'unknown'."""
        return self.diagnosis.fault

    def family(self, fault: str) -> FamilyEvidence | None:
        """The evidence for one family."""
        for e in self.evidence:
            if e.fault == fault:
                return e
        return None

    def to_dict(self, *, timings: bool = False) -> dict[str, Any]:
        """The versioned JSON document (deterministic: no timings unless asked)."""
        d: dict[str, Any] = {
            "schema": SCHEMA,
            "version": self.version,
            "source": self.source,
            "bearing": self.bearing,
            "operating": self.operating,
            "frequencies": self.frequencies,
            "band": self.band,
            "diagnosis": self.diagnosis,
            "evidence": list(self.evidence),
            "indicators": self.indicators,
            "iso10816": self.iso10816,
            "severity": self.severity,
            "warnings": list(self.warnings),
        }
        if timings:
            d["timings_s"] = self.timings_s
        return clean_json(d)

    def to_json(self, *, timings: bool = False) -> str:
        """JSON text (sorted nowhere: key order is the schema's)."""
        return json.dumps(self.to_dict(timings=timings), indent=2, allow_nan=False) + "\n"


# ---- the JSON Schema, generated from the types ---------------------------------------------

#: Blocks whose JSON is produced by another layer: described as open objects.
_OPEN_BLOCKS = ("severity", "timings_s")


def _schema_of(tp: Any, defs: dict[str, Any]) -> dict[str, Any]:
    origin = typing.get_origin(tp)
    args = typing.get_args(tp)
    if origin in (typing.Union, types.UnionType):
        subs = [_schema_of(a, defs) for a in args if a is not type(None)]
        one = subs[0] if len(subs) == 1 else {"anyOf": subs}
        return {"anyOf": [one, {"type": "null"}]} if type(None) in args else one
    if origin is tuple:
        if len(args) == 2 and args[1] is Ellipsis:
            return {"type": "array", "items": _schema_of(args[0], defs)}
        return {"type": "array", "prefixItems": [_schema_of(a, defs) for a in args]}
    if origin is Mapping:
        return {"type": "object", "additionalProperties": _schema_of(args[1], defs)}
    if isinstance(tp, type) and issubclass(tp, StrEnum):
        return {"type": "string", "enum": [m.value for m in tp]}
    if tp is bool:
        return {"type": "boolean"}
    if tp is int:
        return {"type": "integer"}
    if tp is float:  # NaN / Inf are written as null
        return {"type": ["number", "null"]}
    if tp is str:
        return {"type": "string"}
    if isinstance(tp, type) and dataclasses.is_dataclass(tp):
        name = tp.__name__
        if name not in defs:
            defs[name] = {}  # placeholder against recursion
            defs[name] = _object_schema(tp, defs)
        return {"$ref": f"#/$defs/{name}"}
    return {}


def _object_schema(cls: type, defs: dict[str, Any]) -> dict[str, Any]:
    hints = typing.get_type_hints(cls)
    fields = [f for f in dataclasses.fields(cls) if not f.metadata.get(INTERNAL, False)]
    props = {f.name: _schema_of(hints[f.name], defs) for f in fields}
    required = sorted(props)
    if getattr(cls, "OMIT_NONE", False):  # optional fields are left out when None
        required = sorted(f.name for f in fields if f.default is not None)
    if cls is SeverityNotAssessed:
        props["class"] = {"type": "null"}
        required = sorted(props)
    return {
        "type": "object",
        "properties": props,
        "required": required,
        # a detection statistic may extend a family's evidence (diagnose.detect.JointEvidence)
        "additionalProperties": cls is FamilyEvidence,
    }


def json_schema() -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of :meth:`Result.to_dict`, generated from the types.

    Returns
    -------
    dict
        Every typed block is a closed object (all keys required, no others; the bearing's
        optional fields are left out when unknown); ``severity`` and ``timings_s`` are objects
        produced by other layers.
    """
    defs: dict[str, Any] = {}
    hints = typing.get_type_hints(Result)
    props: dict[str, Any] = {
        "schema": {"const": SCHEMA},
        "version": {"type": "string"},
    }
    for f in dataclasses.fields(Result):
        if f.name == "artifacts":
            continue
        props[f.name] = (
            {"type": "object"} if f.name in _OPEN_BLOCKS else _schema_of(hints[f.name], defs)
        )
    props["warnings"] = {"type": "array", "items": {"type": "string"}}
    props["severity"] = {"type": "object", "required": ["class", "summary"]}
    required = sorted(k for k in props if k != "timings_s")
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": SCHEMA,
        "title": "bearingdiag analysis result",
        "type": "object",
        "properties": props,
        "required": required,
        "additionalProperties": False,
        "$defs": defs,
    }
