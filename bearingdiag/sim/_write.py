"""Writing a simulation to disk: the signal (WAV or CSV) and its truth sidecar YAML.

Uses the writers of :mod:`bearingdiag.io` when they exist, else a small atomic fallback here.
"""

from __future__ import annotations

import math
import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from bearingdiag.errors import InputError, ParameterError

_SFC_SET_ADD_PEAK_CHUNK = 0x1050


def _atomic_write(path: Path, write: Any, suffix: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=suffix, dir=path.parent)
    os.close(fd)
    try:
        write(Path(tmp))
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _wav(path: Path, x: np.ndarray, fs: float, unit: str) -> None:
    """Float32 WAV via :func:`bearingdiag.io.write_wav` (fallback: soundfile, no PEAK chunk).

    libsndfile adds a PEAK chunk holding a wall-clock timestamp to float WAVs; both writers
    switch it off so the same samples give the same bytes.
    """
    try:
        from bearingdiag.io.write import write_wav
    except ImportError:
        import soundfile as sf

        if abs(fs - round(fs)) > 1e-9:
            raise ParameterError(f"WAV needs an integer sampling rate, got {fs}") from None

        def w(p: Path) -> None:
            with sf.SoundFile(str(p), "w", round(fs), 1, subtype="FLOAT", format="WAV") as f:
                sf._snd.sf_command(f._file, _SFC_SET_ADD_PEAK_CHUNK, sf._ffi.NULL, 0)
                f.comment = f"bearingdiag unit={unit}"
                f.write(np.asarray(x, dtype=np.float32))

        _atomic_write(path, w, ".wav")
        return
    write_wav(path, x, fs, unit=unit, subtype="FLOAT")


def _csv(path: Path, x: np.ndarray, fs: float, unit: str) -> None:
    try:
        from bearingdiag.io.write import write_csv
    except ImportError:

        def w(p: Path) -> None:
            t = np.arange(x.size) / fs
            with open(p, "w", encoding="utf-8", newline="\n") as fh:
                fh.write(f"time [s],acc_resonator [{unit}]\n")
                for ti, xi in zip(t, x, strict=True):
                    fh.write(f"{ti:.9g},{xi:.9g}\n")

        _atomic_write(path, w, ".csv")
        return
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
    try:
        from bearingdiag.io.write import write_sidecar
    except ImportError:
        import yaml

        def w(p: Path) -> None:
            with open(p, "w", encoding="utf-8", newline="\n") as fh:
                yaml.safe_dump(mapping, fh, sort_keys=False, allow_unicode=True, width=100)

        _atomic_write(path, w, ".yaml")
        return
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
