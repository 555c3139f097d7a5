"""The analysis configuration: every knob of detection, bands, severity and reporting, in one model.

:class:`AnalysisConfig` (pydantic, unknown keys are errors) is loaded from
``configs/analysis.yaml`` (installed as ``bearingdiag/_configs/analysis.yaml``), which documents
each number and where it comes from; the defaults below are the same numbers. A call overrides
any field (``analyze(rec, drs=True)``, ``analyze(rec, config=load_analysis_config(path))``);
the CLI and batch pass it (``--config FILE``). Nothing reads a plain dict with ``.get`` defaults.

The detection section is :class:`bearingdiag.diagnose.detect.DetectionConfig` (with its
``joint`` test parameters), validated as a sub-model; the severity section is
:class:`bearingdiag.diagnose.severity.config.SeverityConfig`.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from bearingdiag.constants import MIN_CAGE_PERIODS, SUPPLY_FREQUENCIES_HZ
from bearingdiag.diagnose.detect import DetectionConfig
from bearingdiag.diagnose.severity.config import SeverityConfig, config_path
from bearingdiag.errors import ConfigError

#: The ``schema`` key of an analysis YAML.
CONFIG_SCHEMA = "bearingdiag.analysis/1"

#: the band methods chosen on the pre-whitened spectrum (discrete part removed): their squared
#: envelope is read from that spectrum wherever it is read, in Hz or in orders (methods.md §2a,
#: "Which spectrum a band is read from in orders"): a band's impulsiveness and its lines must be
#: measured on the same signal
WHITENED_METHODS = ("cpw", "kurtogram-cpw")


@dataclass(frozen=True)
class StreamConfig:
    """When and how a recording is analysed block-wise.

    Attributes
    ----------
    above_samples : int
        Records longer than this are streamed (2²¹: 42 s at 50 kHz, where the in-memory path
        peaks near 330 MB).
    block_samples : int
        Samples per block (2¹⁹: 10.5 s at 50 kHz, the segment the in-memory path already uses
        for the speed estimate; SES resolution fs / block_samples).
    """

    above_samples: int = 2**21
    block_samples: int = 2**19


#: the supply frequencies ``mains_hz`` accepts (Hz), a margin around those that exist: 16.7 Hz
#: railway traction … 400 Hz aircraft and ship supplies
MAINS_RANGE_HZ = (10.0, 1000.0)


class AnalysisConfig(BaseModel):
    """Every parameter of :func:`bearingdiag.diagnose.pipeline.analyze`.

    Attributes
    ----------
    bands : tuple of {"kurtogram", "kurtogram-low", "kurtogram-cpw", "cpw", "targeted"}
        Candidate envelope bands: the fast-kurtogram band above ``min_band_factor`` (Antoni
        2007), the same kurtogram's most impulsive band below it, demodulated with the
        shaft-synchronous lines removed (:func:`bearingdiag.diagnose.bands.low_kurtogram_band`,
        issue 14.2), the kurtogram of the cepstrally pre-whitened record over every band above the
        examined cyclic frequencies (:mod:`bearingdiag.diagnose.bands`, issue 14.2) and the
        cepstrally pre-whitened full band (Borghesani et al. 2013), and ``targeted``, the cell
        of the kurtogram's tree where a fault family's own series is strongest, its p-values ×
        the cells searched (:mod:`bearingdiag.diagnose.targeted`, issue 14.2; methods.md §4,
        item 6).
    nlevel : int or None
        Kurtogram depth (default from record length and fault frequencies).
    drs : bool
        Remove discrete components (DRS) before the kurtogram (Antoni & Randall 2004).
    impulsive_z : float
        One-sided z a band's kurtosis must exceed over its Gaussian null for its families to
        count (a healthy bearing's varying-compliance vibration is not impulsive).
    min_band_factor : float
        Demodulation bands start above this multiple of the highest fault frequency (15):
        below it lie the direct, non-modulated responses to the kinematic forcing — the
        varying-compliance ball-pass vibration of a healthy bearing and the low shaft
        harmonics — whose beating would show the fault frequencies in any envelope
        (Randall & Antoni 2011). On the simulated healthy bearing a factor of 10 still lets
        the VC harmonics (15–22 × BPFO) into the kurtogram band; 15 keeps them out.
    cpw_low_band : bool
        The cepstrally pre-whitened band starts above the highest cyclic frequency examined
        (4 × the highest fault frequency + 4 f_s) instead of at ``min_band_factor``: whitening
        has already removed the discrete part (issue 14, docs/methods.md).
    kurtogram_max_samples, segment_max_samples : int
        Samples the kurtogram (band selection) and the speed estimate / trend bands see.
    speed_tolerance : float
        Relative disagreement between the given and a confident estimated speed that warns.
    speed_confidence_min, speed_confidence_refine : float
        Comb confidence from which a speed estimate is trusted (checked, or used when no speed
        is given) and from which an agreeing estimate refines the given speed.
    speed_refine_max : float
        Largest relative disagreement up to which a comb of confidence ≥
        ``speed_confidence_refine`` replaces the given speed (with a warning beyond
        ``speed_tolerance``): a nameplate or set-point speed is off by an induction motor's
        load-dependent slip, 1–5 % at full load (Chapman, *Electric Machinery Fundamentals*,
        ch. 6), so a confident comb that close measures the speed the given value only names.
        Beyond it the given speed is kept (a comb that far off is more likely another shaft or
        a ratio of this one).
    speed_search_max_rpm : float
        Highest speed the tacholess search considers.
    mains_hz : tuple of float
        The supply frequencies the machine may run on (Hz): a fault series on their harmonics
        (within the supply's steady-state deviation, :data:`~bearingdiag.constants.
        SUPPLY_DEVIATION`, and the record's resolution) is electrical or undecidable, never a
        bearing call, and a shaft comb at one's synchronous speed may be the supply's lines
        (methods.md §2, §6, "Electrical lines"). Default both 50 and 60 Hz (the supply is
        rarely known with the recording); ``[50.0]`` or ``[60.0]`` (or ``16.7`` for railway
        traction) where it is, ``[]`` for a machine with no AC supply near it (battery, DC,
        hydraulic drive). A single number is a list of one; each within
        :data:`MAINS_RANGE_HZ`.
    min_periods : int
        Periods of the slowest race fault frequency a verdict needs (and of the cage frequency
        for the cage family to be tested).
    min_resolved_periods : int
        Below this many, the per-family statistics are not computed (the fundamental lies
        fewer than this many SES bins above DC).
    fs_per_fault : float
        The sample rate must be this multiple of the highest fault frequency (3 harmonics and
        ±3 shaft sidebands below Nyquist).
    iso_group, iso_support, iso_band_hz
        ISO 10816-3 machine group, support and velocity band (Hz).
    keep_artifacts : bool
        Keep the arrays the plots and reports draw (SES, kurtogram, raw and band signal).
    filtered_max_samples : int
        Length of the band-passed start of the record kept for plots.
    detection : DetectionConfig
        The family detection (docs/methods.md).
    severity : SeverityConfig
        Severity content, transmission factor, classes (physics.md §5.2–5.4).
    stream : StreamConfig
        When a long recording is analysed block-wise and the block length
        (:mod:`bearingdiag.diagnose.streaming`).
    """

    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True)

    config_schema: Literal["bearingdiag.analysis/1"] = Field(CONFIG_SCHEMA, alias="schema")
    bands: tuple[Literal["kurtogram", "kurtogram-low", "kurtogram-cpw", "cpw", "targeted"], ...] = (
        "kurtogram",
        "kurtogram-low",
        "kurtogram-cpw",
        "cpw",
        "targeted",
    )
    nlevel: int | None = Field(None, ge=1)
    drs: bool = False
    impulsive_z: float = Field(3.0, gt=0.0)
    min_band_factor: float = Field(15.0, gt=0.0)
    cpw_low_band: bool = True
    kurtogram_max_samples: int = Field(2**18, ge=1024)
    segment_max_samples: int = Field(2**19, ge=1024)
    speed_tolerance: float = Field(0.01, gt=0.0, lt=0.5)
    speed_confidence_min: float = Field(0.3, ge=0.0, le=1.0)
    speed_confidence_refine: float = Field(0.5, ge=0.0, le=1.0)
    speed_refine_max: float = Field(0.05, gt=0.0, lt=0.5)
    speed_search_max_rpm: float = Field(6000.0, gt=0.0)
    mains_hz: tuple[float, ...] = SUPPLY_FREQUENCIES_HZ
    min_periods: int = Field(MIN_CAGE_PERIODS, ge=1)
    min_resolved_periods: int = Field(5, ge=1)
    fs_per_fault: float = Field(12.0, gt=2.0)
    iso_group: Literal[1, 2] = 2
    iso_support: Literal["rigid", "flexible"] = "rigid"
    iso_band_hz: tuple[float, float] = (10.0, 1000.0)
    keep_artifacts: bool = True
    filtered_max_samples: int = Field(2**17, ge=1024)
    detection: DetectionConfig = Field(default_factory=DetectionConfig)
    severity: SeverityConfig = Field(default_factory=SeverityConfig)
    stream: StreamConfig = Field(default_factory=StreamConfig)

    @field_validator("bands")
    @classmethod
    def _a_band_always_exists(cls, v: tuple[str, ...]) -> tuple[str, ...]:
        # the targeted band may find no eligible cell (a slow, short record): another band
        # must always be there for the diagnosis to have one
        if not set(v) - {"targeted"}:
            raise ValueError("needs at least one of kurtogram, kurtogram-low, kurtogram-cpw, cpw")
        return v

    @field_validator("mains_hz", mode="before")
    @classmethod
    def _one_supply_is_a_list_of_one(cls, v: Any) -> Any:
        # `mains_hz: 50` in a YAML file (or --opt mains_hz=50) means the 50 Hz supply alone
        return (v,) if isinstance(v, int | float) and not isinstance(v, bool) else v

    @field_validator("mains_hz")
    @classmethod
    def _supply_frequencies_exist(cls, v: tuple[float, ...]) -> tuple[float, ...]:
        # AC supplies run from 16.7 Hz (railway traction) to 400 Hz (aircraft, ships)
        if any(not MAINS_RANGE_HZ[0] <= f <= MAINS_RANGE_HZ[1] for f in v):
            raise ValueError(
                f"supply frequencies must lie within {MAINS_RANGE_HZ[0]:g}-{MAINS_RANGE_HZ[1]:g} "
                "Hz (give [] for none)"
            )
        return v

    def override(self, **changes: Any) -> AnalysisConfig:
        """A copy with ``changes`` applied and validated (unknown names are errors)."""
        if not changes:
            return self
        return _validate({**self.model_dump(by_alias=True), **changes}, "options")


def _validate(data: dict[str, Any], where: str) -> AnalysisConfig:
    try:
        return AnalysisConfig.model_validate(data)
    except ValidationError as exc:
        first = exc.errors()[0]
        loc = ".".join(str(x) for x in first["loc"])
        msg = first["msg"]
        if first["type"] in ("extra_forbidden", "unexpected_keyword_argument"):
            msg = "unknown key"
        raise ConfigError(f"{where}: {loc}: {msg}") from None


def load_analysis_config(path: str | Path | None = None) -> AnalysisConfig:
    """Load and validate an analysis YAML (default: the shipped ``configs/analysis.yaml``).

    Parameters
    ----------
    path : str or Path, optional

    Returns
    -------
    AnalysisConfig

    Raises
    ------
    ConfigError
        Unreadable or malformed file, an unknown key (at any depth), a value out of range.
    """
    p = Path(path) if path is not None else config_path()
    if p is None:
        return AnalysisConfig()
    try:  # a file edited since it was read is read again (the cache knows it by these)
        st = p.stat()
        stamp = (st.st_mtime_ns, st.st_size)
    except OSError:
        stamp = (0, -1)  # _load reports the unreadable file
    return _load(str(p.resolve()), *stamp)


@lru_cache(maxsize=8)
def _load(path: str, mtime_ns: int = 0, size: int = -1) -> AnalysisConfig:
    """The configuration in ``path``, parsed once per version of the file (``mtime_ns``,
    ``size``: its stamp, which keys the cache only)."""
    from bearingdiag.bearing.geometry import safe_load_yaml

    doc = safe_load_yaml(path)
    if doc is None:
        doc = {}
    if not isinstance(doc, dict):
        raise ConfigError(f"{path}: an analysis configuration must be a mapping")
    return _validate(doc, path)


def default_config() -> AnalysisConfig:
    """The shipped configuration (loaded once)."""
    return load_analysis_config()


__all__ = ["CONFIG_SCHEMA", "AnalysisConfig", "default_config", "load_analysis_config"]
