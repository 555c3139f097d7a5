"""The analysis result: frozen dataclasses and their versioned JSON form.

``Result.to_dict()`` is the ``analyze --json`` document (schema ``bearingdiag.result/1``).
Keys read by other tools — ``diagnosis.fault``, ``diagnosis.confidence``, ``evidence[]``
(``fault``, ``expected_hz``, ``found_hz``, ``margin_db``, ``detected``), ``operating.rpm``,
``operating.rpm_source``, ``frequencies.classical.*``, ``frequencies.corrected.*``,
``band.*``, ``indicators.*``, ``severity``, ``warnings[]`` — do not change without a schema bump.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

SCHEMA = "bearingdiag.result/1"
#: Verdicts: a fault family, "none", or "unknown" (a record too short for a verdict).
FAULTS = ("none", "outer", "inner", "ball", "cage", "unknown")


def _clean(v: Any) -> Any:
    """JSON-safe copy: numpy scalars to Python, NaN/Inf to None, tuples to lists."""
    if isinstance(v, dict):
        return {str(k): _clean(x) for k, x in v.items()}
    if isinstance(v, list | tuple):
        return [_clean(x) for x in v]
    if isinstance(v, np.ndarray):
        return _clean(v.tolist())
    if isinstance(v, np.generic):
        v = v.item()
    if isinstance(v, float):
        if not math.isfinite(v):
            return None
        return float(round(v, 10)) if abs(v) >= 1e-300 else 0.0
    return v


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
        return _clean(self.__dict__)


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

    def to_dict(self) -> dict[str, Any]:
        d = {k: v for k, v in self.__dict__.items() if k not in ("harmonics", "sidebands")}
        d["harmonics"] = [h.to_dict() for h in self.harmonics]
        d["sidebands"] = [s.to_dict() for s in self.sidebands]
        return _clean(d)


@dataclass(frozen=True)
class Artifacts:
    """Arrays kept for plots and reports (not serialised to JSON)."""

    ses_alpha_hz: np.ndarray | None = None
    ses_amplitude: np.ndarray | None = None
    ses_dc: float | None = None
    kurtogram: Any = None
    filtered: np.ndarray | None = None
    filtered_fs: float | None = None
    raw: np.ndarray | None = None
    raw_fs: float | None = None


@dataclass(frozen=True)
class Result:
    """Everything one analysis found; :meth:`to_dict` is the JSON document."""

    source: dict[str, Any]
    bearing: dict[str, Any]
    operating: dict[str, Any]
    frequencies: dict[str, Any]
    band: dict[str, Any]
    diagnosis: dict[str, Any]
    evidence: tuple[FamilyEvidence, ...]
    indicators: dict[str, Any]
    iso10816: dict[str, Any]
    severity: dict[str, Any]
    warnings: tuple[str, ...]
    timings_s: dict[str, float] = field(default_factory=dict)
    version: str = ""
    artifacts: Artifacts = field(default_factory=Artifacts, compare=False, repr=False)

    @property
    def fault(self) -> str:
        """The verdict: one of 'none', 'outer', 'inner', 'ball', 'cage', 'unknown'."""
        return self.diagnosis["fault"]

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
            "evidence": [e.to_dict() for e in self.evidence],
            "indicators": self.indicators,
            "iso10816": self.iso10816,
            "severity": self.severity,
            "warnings": list(self.warnings),
        }
        if timings:
            d["timings_s"] = self.timings_s
        return _clean(d)

    def to_json(self, *, timings: bool = False) -> str:
        """JSON text (sorted nowhere: key order is the schema's)."""
        return json.dumps(self.to_dict(timings=timings), indent=2, allow_nan=False) + "\n"
