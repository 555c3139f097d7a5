"""``read()``: one entry point for every recording format, with sidecars and validation.

Dispatches to the registered reader, applies "argument > sidecar > file" precedence, checks the
samples and records where each value came from (``meta["provenance"]``).
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from bearingdiag.constants import MAX_RPM, STANDARD_GRAVITY_M_S2
from bearingdiag.errors import BearingDiagError, InputError, ParameterError
from bearingdiag.io._common import RawChannel, ReadContext, cell_of, fail
from bearingdiag.io.calibration import Calibration, full_scale_in, parse_sensitivity
from bearingdiag.io.dropout import dropout_warnings
from bearingdiag.io.recording import STANDARD_GRAVITY_MS2, Recording, normalize_unit
from bearingdiag.io.registry import HEAD_BYTES, detect
from bearingdiag.io.sidecar import META_FIELDS, RESERVED_META, Sidecar, find_sidecar, load_sidecar

#: Shortest accepted recording: this many samples, and at least :data:`MIN_DURATION_S`.
MIN_SAMPLES = 1024
#: Shortest accepted recording duration in seconds.
MIN_DURATION_S = 0.1
#: Fastest accepted sampling rate, Hz. No accelerometer responds above ~1 MHz (the mounted
#: resonance of shock sensors); 10 MHz leaves a decade and keeps every duration in range.
MAX_FS_HZ = 10e6
#: Largest accepted |sample| per unit. Shock accelerometers, the widest-range kind made, measure
#: up to ~2e5 g; 1e6 g is five times that. ADC counts: float64 holds integers exactly up to
#: 2**53 and no converter has more than 32 bits. Larger values are a wrong unit or scale, or
#: garbage, and would overflow the squares of every RMS and spectrum downstream.
MAX_ABS_SAMPLE = {"g": 1e6, "m/s^2": 1e6 * STANDARD_GRAVITY_M_S2, "counts": 2.0**53}
#: Physical range of the numbers a file or sidecar gives beside the samples: (low, high, unit).
#: Loads: 1e8 N is twice the static capacity of the largest slewing bearings; clearance: 10 mm
#: is 1 % of a 1 m bore, far above any bearing's internal clearance.
META_RANGES: dict[str, tuple[float, float, str]] = {
    "rpm": (0.0, MAX_RPM, "rpm"),
    "radial_load_n": (0.0, 1e8, "N"),
    "axial_load_n": (-1e8, 1e8, "N"),
    "clearance_um": (0.0, 1e4, "µm"),
}
#: A float signal is reported as clipped when at least this many pairs of consecutive samples sit
#: exactly on its maximum or minimum (flat tops); an integer one when this many samples sit on the
#: converter's rails.
CLIP_MIN_COUNT = 3

_TRACKED = (
    "rpm",
    "bearing",
    "radial_load_n",
    "axial_load_n",
    "clearance_um",
    "sensor",
    "asset_id",
    "motor_load_hp",
)


def check_args(
    path: Any, fs: Any, channel: Any, unit: Any, sensitivity: Any
) -> tuple[Path, float | None, Any, str | None, Any]:
    """:func:`read`'s argument checks, shared with the block reader (``io.blocks``):
    ``(path, fs, channel, unit, calibration)`` parsed, or one-line :class:`ParameterError`."""
    try:
        p = Path(os.fspath(path))
    except TypeError:
        raise ParameterError(f"path must be a file path, got {type(path).__name__}") from None
    fs_given = _check_fs(fs, p)
    channel_given = _check_channel(channel, p)
    unit_given = None
    if unit is not None:
        unit_given = normalize_unit(unit) if isinstance(unit, str) else None
        if unit_given is None:
            raise ParameterError(f"{p}: unit {unit!r} is not one of 'g', 'm/s^2', 'counts'")
    cal_given = None
    if sensitivity is not None:
        try:
            cal_given = parse_sensitivity(sensitivity)
        except ValueError as exc:
            raise ParameterError(" ".join(f"{p}: {exc}".split())) from None
    return p, fs_given, channel_given, unit_given, cal_given


def read(
    path: str | os.PathLike[str],
    *,
    fs: float | None = None,
    channel: str | int | None = None,
    unit: str | None = None,
    sensitivity: Any = None,
    tacho: str | int | None = None,
) -> Recording:
    """Read one channel of an accelerometer recording.

    The format is recognised from the file's first bytes, then its suffix: CSV/TXT (any text),
    WAV/FLAC (and other libsndfile formats), MATLAB ``.mat`` v5 and v7.3, TDMS. A sidecar
    ``NAME.yaml`` beside the file may give fs, unit, rpm, bearing, load, clearance, sensitivity.

    Parameters
    ----------
    path : str or os.PathLike
        The recording.
    fs : float, optional
        Sampling rate in Hz; wins over the sidecar and the file.
    channel : str or int, optional
        Channel name, or 0-based position in the file (for CSV every column counts, the time
        column too; a digit string is a position unless a channel has that name). Default: the
        sidecar's ``channel`` if the file has it, else the first signal channel (for CSV the first
        non-time column); ``meta["channel_choice"]`` says which.
    unit : {"g", "m/s^2", "counts"}, optional
        Unit the samples are in; wins over sidecar and file. For integer PCM with a sensitivity the
        result is converted to this unit.
    sensitivity : str, tuple or mapping, optional
        Integer PCM only: ``"100 mV/g @ 5 V"`` (sensor mV/g and ADC full-scale volts),
        ``"50 g FS"``, ``(100.0, 5.0)``; see :func:`bearingdiag.io.calibration.parse_sensitivity`.
        Without it (or a sidecar's), integer PCM stays in ADC counts (unit ``"counts"``).
    tacho : str or int, optional
        A tacho (pulse) channel of the same file — CSV column, WAV channel, MAT variable —
        by name or 0-based position like ``channel``; it is carried as ``Recording.tacho``
        (same length and rate as ``x``, raw values). WAV and CSV files are read once for
        both channels.

    Returns
    -------
    Recording
        ``x`` float64, ``fs`` Hz, ``unit``, ``channel``, ``source`` and ``meta`` with ``rpm``,
        ``bearing``, ``radial_load_n``, ``axial_load_n``, ``clearance_um``,
        ``sensor``, ``asset_id``, ``warnings`` and ``provenance`` (field → "given" / "sidecar" /
        "file" / "default"), plus whatever else the sidecar holds.

    Raises
    ------
    ParameterError
        An argument is invalid (fs ≤ 0, unknown unit, unknown channel, bad sensitivity).
    InputError
        The file (or its sidecar) is missing, unreadable, malformed, too short, has non-finite
        values or no sample rate. Every message is one line naming the file and the problem; no
        other exception escapes.

    Notes
    -----
    Warnings (not errors) go to ``meta["warnings"]``: unknown unit, constant signal, clipping
    (flat tops at the extremes), sidecar values that disagree with the file.

    Examples
    --------
    A CSV of acceleration in g without a time column; the rate is given on the call:

    >>> import pathlib, tempfile
    >>> import numpy as np
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "axle12.csv"
    >>> np.savetxt(path, 0.1 * np.sin(np.arange(5120.0)), header="acc_g", comments="")
    >>> rec = read(path, fs=25600)
    >>> rec.fs, rec.unit, rec.n_samples, rec.meta["provenance"]["fs"]
    (25600.0, 'g', 5120, 'given')
    """
    p, fs_given, channel_given, unit_given, cal_given = check_args(
        path, fs, channel, unit, sensitivity
    )
    try:
        if tacho is None:
            return _read(p, fs_given, channel_given, unit_given, cal_given)
        try:
            also = _check_channel(tacho, p)
        except ParameterError:
            also = None  # refused by _with_tacho, after the vibration channel's own checks
        fmt_name, raw, sc = _raw(p, channel_given, also)
        rec = _assemble(p, fmt_name, raw, sc, fs_given, channel_given, unit_given, cal_given)
        pre = (fmt_name, raw.also, sc) if raw.also is not None else None
        return _with_tacho(rec, p, fs_given, _check_channel(tacho, p), pre)
    except BearingDiagError:
        raise
    except MemoryError:
        raise fail(p, "out of memory while reading (file too large or corrupt sizes)") from None
    except RecursionError:
        raise fail(p, "structure nested too deeply to read") from None
    except Exception as exc:  # a parser failed in a way it does not document: still one line
        text = " ".join(str(exc).split())[:200]
        raise fail(p, f"cannot read ({type(exc).__name__}: {text or 'no detail'})") from None


def _with_tacho(
    rec: Recording,
    p: Path,
    fs_given: float | None,
    tacho: Any,
    pre: tuple[str, RawChannel, Sidecar | None] | None = None,
) -> Recording:
    """``rec`` with the file's tacho channel attached (read as raw counts, no calibration).

    ``pre`` is the tacho channel as the reader found it in the vibration channel's pass
    (WAV, CSV: the file is read once); without it the channel is read on its own (MAT, TDMS
    load one variable or channel at a time anyway).
    """
    import dataclasses

    if str(tacho) == str(rec.channel):
        raise ParameterError(f"{p}: the tacho channel {tacho!r} is the vibration channel")
    if pre is not None:
        fmt_name, raw, sc = pre
        t = _assemble(p, fmt_name, raw, sc, fs_given, tacho, "counts", None)
    else:
        t = _read(p, fs_given, tacho, "counts", None)
    if t.x.size != rec.x.size or abs(t.fs - rec.fs) > 1e-9 * rec.fs:
        raise fail(p, f"tacho channel {tacho!r} does not match the vibration channel's length")
    meta = {**rec.meta, "tacho_channel": t.channel}
    return dataclasses.replace(rec, tacho=np.array(t.x), meta=meta)


def _check_fs(fs: Any, p: Path) -> float | None:
    if fs is None:
        return None
    if isinstance(fs, bool):
        raise ParameterError(f"{p}: fs must be a number in Hz, got {fs!r}")
    try:
        value = float(fs)
    except (TypeError, ValueError):
        raise ParameterError(f"{p}: fs must be a number in Hz, got {fs!r}") from None
    if not math.isfinite(value) or value <= 0:
        raise ParameterError(f"{p}: fs must be a positive finite number of Hz, got {fs!r}")
    return value


def _check_channel(channel: Any, p: Path) -> str | int | None:
    if channel is None:
        return None
    if isinstance(channel, bool) or not isinstance(channel, str | int | np.integer):
        raise ParameterError(f"{p}: channel must be a name or a 0-based index, got {channel!r}")
    if isinstance(channel, int | np.integer):
        if channel < 0:
            raise ParameterError(f"{p}: channel index must be >= 0, got {channel}")
        return int(channel)
    if not channel.strip():
        raise ParameterError(f"{p}: channel name is empty")
    return channel


def _read(
    p: Path,
    fs_given: float | None,
    channel_given: str | int | None,
    unit_given: str | None,
    cal_given: Calibration | None,
) -> Recording:
    fmt_name, raw, sc = _raw(p, channel_given)
    return _assemble(p, fmt_name, raw, sc, fs_given, channel_given, unit_given, cal_given)


def _raw(
    p: Path, channel_given: str | int | None, also: str | int | None = None
) -> tuple[str, RawChannel, Sidecar | None]:
    """The format's name, its reader's raw channel (with ``also`` when the reader could read it
    in the same pass) and the sidecar beside the file, if any."""
    try:
        st = p.stat()
    except FileNotFoundError:
        raise fail(p, "no such file") from None
    except OSError as exc:
        raise fail(p, f"cannot access ({exc.strerror or exc})") from None
    if p.is_dir():
        raise fail(p, "is a directory, not a recording")
    if st.st_size == 0:
        raise fail(p, "empty file (0 bytes)")
    if p.suffix.lower() in (".yaml", ".yml"):
        raise fail(p, "is a YAML sidecar, not a recording; read the recording beside it")
    try:
        with open(p, "rb") as fh:
            head = fh.read(HEAD_BYTES)
    except OSError as exc:
        raise fail(p, f"cannot open ({exc.strerror or exc})") from None

    sc_path = find_sidecar(p)
    try:
        sc = load_sidecar(sc_path) if sc_path is not None else Sidecar(path=Path())
    except InputError as exc:
        raise fail(p, f"{exc}") from None  # "rec.wav: rec.yaml: sidecar ...": both files named

    fmt = detect(p, head)
    if fmt is None:
        raise fail(p, "unrecognised format (not CSV/TXT text, WAV/FLAC, MAT or TDMS)")
    labels = sc.channels or ([sc.channel] if sc.channel else None)
    ctx = ReadContext(
        path=p, channel=channel_given, soft_channel=sc.channel, labels=labels, also=also
    )
    return fmt.name, fmt.reader()(ctx), sc if sc_path else None


def _assemble(
    p: Path,
    fmt_name: str,
    raw: RawChannel,
    sc: Sidecar | None,
    fs_given: float | None,
    channel_given: str | int | None,
    unit_given: str | None,
    cal_given: Calibration | None,
) -> Recording:
    """The :class:`Recording` from a reader's raw channel, the sidecar and the arguments:
    argument > sidecar > file for every value, each value's provenance recorded."""
    warnings = list(raw.warnings)
    prov: dict[str, str] = {}
    detail: dict[str, str] = {}
    meta = _merge_meta(fmt_name, raw, sc, prov, detail, warnings)
    fs = _sample_rate(p, raw, sc, fs_given, meta, prov, detail, warnings)
    x, unit, signal_warnings = _unit_and_scale(raw, sc, unit_given, cal_given, meta, prov, warnings)
    prov["channel"] = _channel_source(raw, sc, channel_given)
    meta["channels"] = raw.channel_names
    meta["n_channels"] = len(raw.channel_names)
    if prov["channel"] == "default":
        # the other channels are not analysed: say which one is, so nothing is dropped unseen
        choice = meta.get("channel_choice") or f"channel {raw.channel!r}"
        warnings.append(
            f"{len(raw.channel_names)} channels in the file; analysing {choice}; "
            "choose another with channel= (CLI: --channel)"
        )

    if not fs <= MAX_FS_HZ:
        raise fail(
            p,
            f"sample rate {fs:.4g} Hz ({prov['fs']}) is above {MAX_FS_HZ:.0e} Hz, faster than "
            "any accelerometer responds; check the rate or the time column's unit",
        )
    _check_meta_ranges(p, meta, prov)
    x = _validate(p, x, fs, unit, lambda k: cell_of(fmt_name, raw.channel, k))
    n = x.shape[0]
    if sc is not None and sc.n_samples is not None and sc.n_samples != n:
        warnings.append(f"sidecar n_samples {sc.n_samples} differs from the file's {n}")
    if signal_warnings is None:
        signal_warnings = _signal_warnings(x, raw.int_full_scale)
    warnings.extend(signal_warnings)
    if not any(w.startswith("constant signal") for w in signal_warnings):
        warnings.extend(dropout_warnings(x, fs))

    meta["warnings"] = warnings
    meta["provenance"] = prov
    meta["provenance_detail"] = detail
    for key in RESERVED_META:
        meta.setdefault(key, None)
    return Recording(x=x, fs=fs, unit=unit, channel=raw.channel, source=str(p), meta=meta)


def _merge_meta(
    fmt_name: str,
    raw: RawChannel,
    sc: Sidecar | None,
    prov: dict[str, str],
    detail: dict[str, str],
    warnings: list[str],
) -> dict[str, Any]:
    """The file's facts first, then the sidecar over them (argument > sidecar > file)."""
    meta: dict[str, Any] = {k: None for k in META_FIELDS}
    meta["format"] = fmt_name
    meta["sidecar"] = str(sc.path) if sc is not None else None
    for key, value in raw.meta.items():
        meta[key] = value
        if key in _TRACKED and value is not None:
            prov[key] = "file"
    if sc is not None:
        warnings.extend(sc.warnings)
        for key, value in sc.meta.items():
            if key in _TRACKED:
                prov[key] = "sidecar"
                if key in sc.detail:
                    detail[key] = f"sidecar key {sc.detail[key]}"
            meta[key] = value
    return meta


def _sample_rate(
    p: Path,
    raw: RawChannel,
    sc: Sidecar | None,
    fs_given: float | None,
    meta: dict[str, Any],
    prov: dict[str, str],
    detail: dict[str, str],
    warnings: list[str],
) -> float:
    """The sample rate: given, else the sidecar's, else the file's (a difference is warned)."""
    fs_file = raw.fs
    fs_sc = sc.fs if sc is not None else None
    if fs_given is not None:
        fs, prov["fs"] = fs_given, "given"
    elif fs_sc is not None:
        fs, prov["fs"] = fs_sc, "sidecar"
        detail["fs"] = f"sidecar key {sc.detail.get('fs', 'fs')}"  # type: ignore[union-attr]
    elif fs_file is not None:
        fs, prov["fs"] = fs_file, "file"
    else:
        raise fail(p, "no sample rate: the file gives none; pass fs= or put fs in a sidecar")
    if fs_file is not None and fs != fs_file and not math.isclose(fs, fs_file, rel_tol=1e-9):
        warnings.append(f"fs {fs:g} Hz ({prov['fs']}) differs from the file's {fs_file:g} Hz")
    if fs_file is not None:
        meta["fs_file_hz"] = fs_file
    return fs


def _unit_and_scale(
    raw: RawChannel,
    sc: Sidecar | None,
    unit_given: str | None,
    cal_given: Calibration | None,
    meta: dict[str, Any],
    prov: dict[str, str],
    warnings: list[str],
) -> tuple[np.ndarray, str, list[str] | None]:
    """The samples in their physical unit (integer PCM scaled by a sensitivity, if any), the
    unit, and the clipping warnings when judged on the integer codes (else None)."""
    x = raw.x
    signal_warnings: list[str] | None = None
    if raw.int_full_scale is not None:
        cal = cal_given or (sc.calibration if sc is not None else None)
        meta["adc_full_scale_counts"] = raw.int_full_scale
        if cal is not None:
            target = unit_given if unit_given in ("g", "m/s^2") else cal.unit
            scale = full_scale_in(cal, target) / raw.int_full_scale
            # Clipping is judged on the integer codes, before scaling.
            signal_warnings = _signal_warnings(x, raw.int_full_scale)
            if x.flags.writeable and x.dtype == np.float64:
                x *= scale  # the reader's own buffer: scale in place, no second copy
            else:
                x = x * scale
            unit = target
            prov["unit"] = "given" if cal is cal_given else "sidecar"
            prov["sensitivity"] = prov["unit"]
            meta["sensitivity"] = cal.text
            meta["full_scale"] = f"{full_scale_in(cal, target):g} {target}"
        else:
            unit = "counts"
            prov["unit"] = "default"
            declared = unit_given or (sc.unit if sc is not None else None) or raw.unit
            ignored = ""
            if declared not in (None, "counts"):
                ignored = f" ({declared} declared but no scale)"
            warnings.append(
                "unknown unit: integer PCM without a sensitivity, samples are ADC counts"
                f"{ignored}; pass sensitivity='100 mV/g @ 5 V' or give it in a sidecar"
            )
        return x, unit, signal_warnings
    if cal_given is not None:
        warnings.append("sensitivity ignored: floating-point samples are physical values")
    if unit_given is not None:
        unit, prov["unit"] = unit_given, "given"
    elif sc is not None and sc.unit is not None:
        unit, prov["unit"] = sc.unit, "sidecar"
    elif raw.unit is not None:
        unit, prov["unit"] = raw.unit, "file"
    else:
        unit, prov["unit"] = "counts", "default"
        warnings.append(
            "unknown unit: the file does not say; samples kept as they are "
            "(unit 'counts'); pass unit='g' or 'm/s^2' or give it in a sidecar"
        )
    if (
        sc is not None
        and sc.unit is not None
        and raw.unit is not None
        and sc.unit != raw.unit
        and unit_given is None
    ):
        warnings.append(f"sidecar unit {sc.unit} differs from the file's {raw.unit}")
    return x, unit, signal_warnings


def _channel_source(raw: RawChannel, sc: Sidecar | None, channel_given: str | int | None) -> str:
    """Where the channel choice came from."""
    if channel_given is not None:
        return "given"
    if sc is not None and sc.channel is not None and raw.channel == sc.channel:
        return "sidecar"
    if len(raw.channel_names) > 1:
        return "default"
    return "file"


def _check_meta_ranges(p: Path, meta: dict[str, Any], prov: dict[str, str]) -> None:
    """Refuse a non-finite or out-of-range speed, load or clearance from the file or sidecar."""
    for key, (low, high, unit) in META_RANGES.items():
        value = meta.get(key)
        if value is None or isinstance(value, bool) or not isinstance(value, int | float):
            continue
        ok = math.isfinite(value) and low <= value <= high and (key != "rpm" or value > 0)
        if not ok:
            span = f"{'(' if key == 'rpm' else '['}{low:g}, {high:g}] {unit}"
            raise fail(p, f"{key} = {value:.4g} ({prov.get(key, 'file')}) is outside {span}")


def _validate(
    p: Path, x: npt.NDArray[Any], fs: float, unit: str, cell: Callable[[int], str]
) -> npt.NDArray[np.float64]:
    """The samples as float64, or a one-line refusal: none, non-finite (``cell(k)`` says where
    sample k sits in the file), beyond any accelerometer's range, too short."""
    x = np.ascontiguousarray(x, dtype=np.float64).reshape(-1)
    n = x.shape[0]
    if n == 0:
        raise fail(p, "no samples")
    finite = np.isfinite(x)
    if not finite.all():
        bad = int(n - np.count_nonzero(finite))
        first = int(np.argmin(finite))
        raise fail(
            p, f"{bad} non-finite sample(s) (NaN or Inf), first at sample {first}{cell(first)}"
        )
    del finite
    limit = MAX_ABS_SAMPLE.get(unit, MAX_ABS_SAMPLE["counts"])
    k = int(np.argmax(np.abs(x)))
    if abs(x[k]) > limit:
        n_over = int(np.count_nonzero(np.abs(x) > limit))
        raise fail(
            p,
            f"{n_over} sample(s) beyond ±{limit:.3g} {unit}, the largest {x[k]:.3g} at sample {k}: "
            "more than any accelerometer measures; check the unit and scale",
        )
    need = max(MIN_SAMPLES, math.ceil(MIN_DURATION_S * fs - 1e-9))
    if n < need:
        raise fail(
            p,
            f"too short: {n} samples ({n / fs:.4g} s at {fs:g} Hz); at least {need} needed "
            f"(max({MIN_SAMPLES} samples, {MIN_DURATION_S} s))",
        )
    return x


def _signal_warnings(x: npt.NDArray[Any], int_full_scale: float | None) -> list[str]:
    """Constant and clipped signals are reported, not refused."""
    if x.size == 0:
        return []
    xmin, xmax = float(x.min()), float(x.max())
    if xmin == xmax:
        return [f"constant signal: every sample is {xmax:g}"]
    if int_full_scale is not None:
        n_rail = int(np.count_nonzero(x >= int_full_scale - 1)) + int(
            np.count_nonzero(x <= -int_full_scale)
        )
        if n_rail >= CLIP_MIN_COUNT:
            return [f"clipped: {n_rail} sample(s) at the converter's full scale"]
    n_flat = 0
    for v in (xmax, xmin):
        at = x == v
        n_flat += int(np.count_nonzero(at[1:] & at[:-1]))
    if n_flat >= CLIP_MIN_COUNT:
        return [f"clipped: {n_flat} flat-top sample pair(s) at the extremes ({xmin:g}, {xmax:g})"]
    return []


__all__ = ["MIN_DURATION_S", "MIN_SAMPLES", "STANDARD_GRAVITY_MS2", "read"]
