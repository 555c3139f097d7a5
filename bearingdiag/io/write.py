"""Writers for WAV/FLAC, CSV and sidecar YAML, each atomic (temp file in the same folder, then
``os.replace``), so a reader never sees a half-written file.
"""

from __future__ import annotations

import contextlib
import math
import os
import tempfile
from collections.abc import Callable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import IO, Any

import numpy as np
import numpy.typing as npt

from bearingdiag.errors import ParameterError
from bearingdiag.io.recording import normalize_unit

_WAV_SUBTYPES = ("FLOAT", "DOUBLE", "PCM_16", "PCM_24", "PCM_32")
_FLAC_SUBTYPES = ("PCM_16", "PCM_24", "PCM_S8")


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; on success it replaces ``path`` atomically.

    On any exception the temporary file is removed and ``path`` is left as it was.
    """
    target = Path(os.fspath(path))
    folder = target.parent if str(target.parent) else Path(".")
    fd, tmp_name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=folder)
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        yield tmp
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o644 & ~_umask())
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _samples(x: Any, *, allow_2d: bool) -> npt.NDArray[np.float64]:
    arr = np.asarray(x, dtype=np.float64)
    if arr.ndim == 2 and allow_2d:
        if arr.shape[1] == 0 or arr.shape[0] == 0:
            raise ParameterError(f"x must hold samples, got shape {arr.shape}")
    elif arr.ndim != 1:
        raise ParameterError(f"x must be 1-D (or frames × channels), got shape {arr.shape}")
    if arr.size == 0:
        raise ParameterError("x is empty")
    if not np.isfinite(arr).all():
        raise ParameterError("x holds NaN or Inf; refusing to write it")
    return arr


def _check_fs(fs: Any) -> float:
    try:
        value = float(fs)
    except (TypeError, ValueError):
        raise ParameterError(f"fs must be a number in Hz, got {fs!r}") from None
    if isinstance(fs, bool) or not math.isfinite(value) or value <= 0:
        raise ParameterError(f"fs must be a positive finite number of Hz, got {fs!r}")
    return value


def _check_unit(unit: str) -> str:
    norm = normalize_unit(unit) if isinstance(unit, str) else None
    if norm is None:
        raise ParameterError(f"unit {unit!r} is not one of 'g', 'm/s^2', 'counts'")
    return norm


def write_wav(
    path: str | os.PathLike[str],
    x: Any,
    fs: float,
    *,
    unit: str = "m/s^2",
    subtype: str = "FLOAT",
) -> Path:
    """Write samples to a WAV (or FLAC, by suffix) file atomically.

    Parameters
    ----------
    path : str or os.PathLike
        Target; ``.flac`` writes FLAC (integer subtypes only), anything else WAV.
    x : array_like
        Samples, 1-D or (frames, channels). Float subtypes store the values as they are
        (physical units, never clipped); integer subtypes need values in [-1, 1] (full scale).
    fs : float
        Sampling rate in Hz; WAV and FLAC store an integer rate, so it must be a whole number.
    unit : {"m/s^2", "g", "counts"}
        Unit of the samples, stored in the file's comment (``bearingdiag unit=…``) and read back
        by :func:`bearingdiag.io.read` for float data.
    subtype : str
        ``"FLOAT"`` (float32, default), ``"DOUBLE"``, ``"PCM_16"``, ``"PCM_24"``, ``"PCM_32"``.

    Returns
    -------
    Path
        The written file.

    Raises
    ------
    ParameterError
        Bad fs, unit, subtype, shape, non-finite values or integer data outside [-1, 1].
    """
    import soundfile as sf

    arr = _samples(x, allow_2d=True)
    fs_hz = _check_fs(fs)
    if fs_hz != round(fs_hz) or fs_hz > 2**31 - 1:
        raise ParameterError(f"WAV/FLAC store a whole number of Hz; fs={fs!r} is not one")
    unit_norm = _check_unit(unit)
    target = Path(os.fspath(path))
    fmt = "FLAC" if target.suffix.lower() == ".flac" else "WAV"
    subtype = str(subtype).upper()
    allowed = _FLAC_SUBTYPES if fmt == "FLAC" else _WAV_SUBTYPES
    if subtype not in allowed:
        raise ParameterError(f"subtype {subtype!r} not available for {fmt}; use one of {allowed}")
    if subtype.startswith("PCM") and np.max(np.abs(arr)) > 1.0:
        raise ParameterError(
            f"integer subtype {subtype} stores values in [-1, 1] (full scale); scale x first "
            "or write FLOAT"
        )
    if subtype == "FLOAT":
        peak = float(np.max(np.abs(arr)))
        if peak > float(np.finfo(np.float32).max):
            raise ParameterError("x exceeds the float32 range; write subtype='DOUBLE'")
    channels = 1 if arr.ndim == 1 else arr.shape[1]
    with atomic_path(target) as tmp:
        with sf.SoundFile(
            str(tmp), "w", samplerate=int(fs_hz), channels=channels, subtype=subtype, format=fmt
        ) as f:
            _no_peak_chunk(sf, f)
            with contextlib.suppress(RuntimeError, sf.LibsndfileError):
                f.comment = f"bearingdiag unit={unit_norm}"
            f.write(arr)
    return target


#: libsndfile command that switches off the PEAK chunk of float WAVs (sndfile.h).
_SFC_SET_ADD_PEAK_CHUNK = 0x1050


def _no_peak_chunk(sf: Any, f: Any) -> None:
    """Drop libsndfile's PEAK chunk: it holds a wall-clock time, so identical samples would give
    different bytes on each run. Uses soundfile's cffi handle; skipped if that is unavailable."""
    with contextlib.suppress(Exception):
        sf._snd.sf_command(f._file, _SFC_SET_ADD_PEAK_CHUNK, sf._ffi.NULL, 0)


def write_csv(
    path: str | os.PathLike[str],
    x: Any,
    fs: float,
    *,
    unit: str = "m/s^2",
    time_column: bool = True,
    channel_names: Sequence[str] | None = None,
    float_format: str | None = None,
) -> Path:
    """Write samples to a CSV file atomically, readable back by :func:`bearingdiag.io.read`.

    The file starts with comment lines ``# fs_hz: …`` and ``# unit: …``, then a header
    (``time_s,<name> [<unit>]``…) and one row per sample, comma-separated, decimal point.

    Parameters
    ----------
    path : str or os.PathLike
        Target file.
    x : array_like
        Samples, 1-D or (frames, channels).
    fs : float
        Sampling rate in Hz.
    unit : {"m/s^2", "g", "counts"}
        Unit of the samples (in the comment and every column name).
    time_column : bool
        Write a first column ``time_s`` = i / fs.
    channel_names : sequence of str, optional
        Column names (default ``x`` for one channel, ``ch0``, ``ch1`` … for several).
    float_format : str, optional
        printf-style format; default writes the shortest text that reads back to the same float64.

    Returns
    -------
    Path
        The written file.
    """
    import pandas as pd

    arr = _samples(x, allow_2d=True)
    fs_hz = _check_fs(fs)
    unit_norm = _check_unit(unit)
    data = arr.reshape(arr.shape[0], -1)
    n_ch = data.shape[1]
    if channel_names is None:
        channel_names = ["x"] if n_ch == 1 else [f"ch{i}" for i in range(n_ch)]
    names = [str(n) for n in channel_names]
    if len(names) != n_ch or len(set(names)) != n_ch:
        raise ParameterError(f"channel_names must be {n_ch} distinct names, got {names!r}")
    if any(c in n for n in names for c in ',"\n\r#'):
        raise ParameterError("channel names must not contain commas, quotes, '#' or newlines")
    columns: dict[str, Any] = {}
    if time_column:
        columns["time_s"] = np.arange(data.shape[0], dtype=np.float64) / fs_hz
    for k, name in enumerate(names):
        columns[f"{name} [{unit_norm}]"] = data[:, k]
    frame = pd.DataFrame(columns, copy=False)
    target = Path(os.fspath(path))

    def body(fh: IO[str]) -> None:
        fh.write(f"# fs_hz: {fs_hz!r}\n# unit: {unit_norm}\n")
        frame.to_csv(fh, index=False, float_format=float_format, lineterminator="\n")

    _write_text(target, body)
    return target


def write_sidecar(path: str | os.PathLike[str], mapping: Mapping[str, Any]) -> Path:
    """Write a sidecar YAML atomically (``yaml.safe_dump``, keys in the given order).

    Parameters
    ----------
    path : str or os.PathLike
        The sidecar itself (``.yaml``/``.yml``) or the recording it describes (then
        ``NAME.yaml`` beside it).
    mapping : mapping
        Content; numpy scalars and arrays, tuples and paths are turned into plain YAML types.

    Returns
    -------
    Path
        The written sidecar.
    """
    import yaml

    if not isinstance(mapping, Mapping):
        raise ParameterError(f"sidecar content must be a mapping, got {type(mapping).__name__}")
    target = Path(os.fspath(path))
    if target.suffix.lower() not in (".yaml", ".yml"):
        target = target.with_suffix(".yaml")
    doc = _plain(mapping)
    # libyaml's emitter when present: the same text as yaml.safe_dump's (test), ~7x faster
    dumper = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
    text = yaml.dump(
        doc, Dumper=dumper, sort_keys=False, allow_unicode=True, default_flow_style=False
    )
    _write_text(target, lambda fh: fh.write(text))
    return target


def _plain(value: Any) -> Any:
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    return value


def _write_text(target: Path, body: Callable[[IO[str]], Any]) -> None:
    with atomic_path(target) as tmp, open(tmp, "w", encoding="utf-8", newline="") as fh:
        body(fh)
