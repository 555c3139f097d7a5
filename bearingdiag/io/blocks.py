"""Block-wise reading of long recordings (bounded memory; issue 16).

A :class:`BlockSource` reads one channel of a recording a block at a time, with exactly the
scaling, units, sidecar and provenance that :func:`bearingdiag.io.read` gives the whole file:
the head of the file is passed through the reader's own assembly step, so the sidecar,
calibration and unit rules are the reader's, not a second copy of them. Every format the
reader knows is streamed:

- WAV/FLAC (libsndfile): seek and read;
- CSV/TXT: parsed once in chunks with the reader's own sniffed layout, the channel (and a time
  column) spilled to an unlinked temporary file of float64 and read back in slices
  (:mod:`bearingdiag.io.csv_blocks`);
- MAT v7.3/HDF5: slices of the dataset (h5py); MAT v5 uncompressed: slices at the variable's
  byte offset; TDMS: ``TdmsChannel.read_data`` slices (:mod:`bearingdiag.io.slices`).

A MAT v5 *compressed* variable (MATLAB's default ``-v7``) is one zlib stream and is read whole
by :func:`bearingdiag.io.read` (save it with ``-v7.3`` or ``-v6`` to stream it).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from bearingdiag.errors import BearingDiagError, InputError
from bearingdiag.io._common import (
    Opened,
    RawChannel,
    ReadContext,
    cell_of,
    fail,
    no_close,
    select_channel,
)
from bearingdiag.io.recording import Recording

#: Magic bytes of the containers that libsndfile streams.
_SOUNDFILE_MAGIC = (b"RIFF", b"RIFX", b"RF64", b"BW64", b"fLaC")


@dataclass
class BlockSource:
    """One channel of a long recording, read block by block.

    Attributes
    ----------
    path : Path
        The file.
    frames : int
        Samples in the channel.
    head : Recording
        The first ``head_samples`` samples as :func:`bearingdiag.io.read` would return them
        (fs, unit, sidecar meta, provenance, warnings).
    scale : float
        Factor from the file's values (float values, or integer codes) to ``head.unit``.
    fetch : callable
        The format's slice reader (see :class:`Opened`).
    """

    path: Path
    frames: int
    head: Recording
    scale: float
    fetch: Callable[[int, int], np.ndarray]
    closer: Callable[[], None] = field(default=no_close, repr=False)

    @property
    def fs(self) -> float:
        """Sampling rate in Hz (the reader's: argument > sidecar > file)."""
        return float(self.head.fs)

    @property
    def duration_s(self) -> float:
        """Length of the recording in seconds."""
        return self.frames / self.fs

    def close(self) -> None:
        """Release the file and any temporary copy (also done when the object is freed)."""
        self.closer()

    def __enter__(self) -> BlockSource:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def read(self, start: int, n: int) -> np.ndarray:
        """Samples ``start .. start + n`` of the channel, float64, in ``head.unit``.

        Raises
        ------
        InputError
            The data are unreadable there, contain NaN/Inf or values beyond any accelerometer's
            range (:data:`bearingdiag.io.reader.MAX_ABS_SAMPLE`).
        """
        from bearingdiag.io.reader import MAX_ABS_SAMPLE

        try:
            x = self.fetch(start, n)
        except BearingDiagError:
            raise
        except MemoryError:
            raise fail(self.path, "out of memory while reading a block") from None
        except Exception as exc:
            text = " ".join(str(exc).split())[:200]
            raise fail(self.path, f"data unreadable ({type(exc).__name__}: {text})") from None
        if x.shape[0] < n:
            raise fail(self.path, f"truncated data: {x.shape[0]} of {n} samples at {start}")
        if self.scale != 1.0:
            x *= self.scale
        if not np.all(np.isfinite(x)):
            bad = int(np.argmin(np.isfinite(x)))
            where = cell_of(self.head.meta.get("format"), self.head.channel, start + bad)
            raise fail(self.path, f"non-finite sample (NaN or Inf) at sample {start + bad}{where}")
        limit = MAX_ABS_SAMPLE.get(self.head.unit, MAX_ABS_SAMPLE["counts"])
        k = int(np.argmax(np.abs(x)))
        if abs(x[k]) > limit:
            raise fail(
                self.path,
                f"sample {start + k} is {x[k]:.3g} {self.head.unit}, beyond ±{limit:.3g}: more "
                "than any accelerometer measures; check the unit and scale",
            )
        return x

    def blocks(self, block: int) -> Iterator[tuple[int, np.ndarray]]:
        """``(start, samples)`` of consecutive blocks of ``block`` samples covering the record;
        the last block ends at the record's end (it overlaps its predecessor when the length is
        not a multiple of ``block``)."""
        starts = list(range(0, max(self.frames - block, 0) + 1, block))
        if starts[-1] + block < self.frames:
            starts.append(self.frames - block)
        for s in starts:
            yield s, self.read(s, block)


def frames_of(path: str | os.PathLike[str]) -> int | None:
    """Number of frames of a libsndfile recording from its header, None for other formats or
    unreadable files (those go through :func:`bearingdiag.io.read`, which names the problem)."""
    p = Path(os.fspath(path))
    try:
        with open(p, "rb") as fh:
            magic = fh.read(4)
    except OSError:
        return None
    if magic not in _SOUNDFILE_MAGIC:
        return None
    import soundfile as sf

    try:
        return int(sf.info(str(p)).frames)
    except Exception:  # the reader reports a corrupt header in its own words
        return None


def open_blocks(
    path: str | os.PathLike[str],
    *,
    head_samples: int,
    fs: float | None = None,
    channel: str | int | None = None,
    unit: str | None = None,
    sensitivity: Any = None,
    above_samples: int = 0,
) -> BlockSource | None:
    """Open a recording of any format :func:`bearingdiag.io.read` knows for block-wise reading.

    Parameters
    ----------
    path : str or os.PathLike
        The recording.
    head_samples : int
        Samples of the head :class:`~bearingdiag.io.recording.Recording`.
    fs, channel, unit, sensitivity
        As :func:`bearingdiag.io.read`.
    above_samples : int
        Only a channel longer than this is opened; None is returned for a shorter one.

    Returns
    -------
    BlockSource or None
        None when the channel has at most ``above_samples`` samples, when the file is not there
        or not recognised (:func:`bearingdiag.io.read` then names the problem), and for a
        compressed MAT v5 variable or an MFPT struct field, which cannot be sliced.

    Raises
    ------
    InputError, ParameterError
        As :func:`bearingdiag.io.read` for the same file: one line naming the file.
    """
    from bearingdiag.io import reader as R
    from bearingdiag.io.registry import HEAD_BYTES, detect
    from bearingdiag.io.sidecar import Sidecar, find_sidecar, load_sidecar

    # read()'s own argument checks, so a bad argument fails the same way on both paths
    p, fs_given, channel_given, unit_given, cal_given = R.check_args(
        path, fs, channel, unit, sensitivity
    )
    try:
        if not p.is_file() or p.stat().st_size == 0:
            return None
        with open(p, "rb") as fh:
            head_bytes = fh.read(HEAD_BYTES)
    except OSError:
        return None
    fmt = detect(p, head_bytes)
    opener = _opener(fmt.name) if fmt is not None else None
    if opener is None or p.suffix.lower() in (".yaml", ".yml"):
        return None
    sc_path = find_sidecar(p)
    try:
        sc = load_sidecar(sc_path) if sc_path is not None else Sidecar(path=Path())
    except InputError as exc:
        raise fail(p, f"{exc}") from None
    labels = sc.channels or ([sc.channel] if sc.channel else None)
    ctx = ReadContext(path=p, channel=channel_given, soft_channel=sc.channel, labels=labels)
    opened: Opened | None = None
    try:
        opened = opener(ctx, head_samples, above_samples)
        if opened is None:
            return None
        raw = opened.raw
        codes = raw.x.copy()
        head = R._assemble(
            p, fmt.name, raw, sc if sc_path else None, fs_given, channel_given, unit_given,
            cal_given,
        )  # fmt: skip
    except BearingDiagError:
        if opened is not None:
            opened.close()
        raise
    except MemoryError:
        if opened is not None:
            opened.close()
        raise fail(p, "out of memory while reading (file too large or corrupt sizes)") from None
    except Exception as exc:  # a parser failed in a way it does not document: still one line
        if opened is not None:
            opened.close()
        text = " ".join(str(exc).split())[:200]
        raise fail(p, f"cannot read ({type(exc).__name__}: {text or 'no detail'})") from None
    i = int(np.argmax(np.abs(codes))) if codes.size else 0
    scale = float(head.x[i] / codes[i]) if codes.size and codes[i] != 0 else 1.0
    return BlockSource(
        path=p,
        frames=opened.frames,
        head=head,
        scale=scale,
        fetch=opened.fetch,
        closer=opened.close,
    )


def _opener(fmt_name: str) -> Callable[[ReadContext, int, int], Opened | None] | None:
    """The block opener of a format: ``opener(ctx, head_samples, above_samples)``."""
    if fmt_name in ("wav", "flac"):
        return open_soundfile
    if fmt_name == "csv":
        from bearingdiag.io.csv_blocks import open_csv

        return open_csv
    if fmt_name in ("mat73", "hdf5"):
        from bearingdiag.io.slices import open_v73

        return open_v73
    if fmt_name == "mat":
        from bearingdiag.io.slices import open_v5

        return open_v5
    if fmt_name == "tdms":
        from bearingdiag.io.slices import open_tdms

        return open_tdms
    return None


def open_soundfile(ctx: ReadContext, head_samples: int, above_samples: int) -> Opened | None:
    """Block opener of a libsndfile recording (WAV, FLAC): seek and read."""
    import soundfile as sf

    from bearingdiag.io import wav
    from bearingdiag.io.recording import normalize_unit

    p = ctx.path
    with open(p, "rb") as fh:
        magic = fh.read(4)
    if magic not in _SOUNDFILE_MAGIC:
        return None
    if magic in (b"RIFF", b"RIFX", b"RF64", b"BW64"):
        wav.check_riff(p)
    try:
        info = sf.info(str(p))
    except Exception:  # read() reports a corrupt header in its own words
        return None
    n_ch, frames, subtype = int(info.channels), int(info.frames), str(info.subtype)
    if frames <= above_samples:
        return None
    labels = ctx.labels
    names = list(labels) if labels and len(labels) == n_ch else [str(i) for i in range(n_ch)]
    idx = select_channel(ctx, names)
    with sf.SoundFile(str(p)) as f:
        comment = ""
        try:
            comment = f.comment or ""
        except Exception:  # metadata strings are optional
            comment = ""
        x = f.read(min(head_samples, frames), dtype="float64", always_2d=True)[:, idx].copy()
    raw = RawChannel(x=x, channel=names[idx], fs=float(info.samplerate), channel_names=names)
    raw.meta["audio_subtype"] = subtype
    int_full: float | None = None
    if subtype in wav._FLOAT:
        m = wav._UNIT_RE.search(comment)
        if m:
            raw.unit = normalize_unit(m.group(1))
    elif subtype in wav._INT_BITS:
        int_full = float(2 ** (wav._INT_BITS[subtype] - 1))
        raw.x = raw.x * int_full
        raw.int_full_scale = int_full
    else:
        raise fail(p, f"audio subtype {subtype} is not streamed; convert to PCM or float WAV")

    def fetch(start: int, n: int) -> np.ndarray:
        try:
            with sf.SoundFile(str(p)) as f:
                f.seek(start)
                x = f.read(n, dtype="float64", always_2d=True)
        except (sf.LibsndfileError, RuntimeError) as exc:
            raise fail(p, f"audio data unreadable ({' '.join(str(exc).split())})") from None
        x = np.ascontiguousarray(x[:, idx])
        if int_full is not None:
            x *= int_full
        return x

    return Opened(raw=raw, frames=frames, fetch=fetch)
