"""WAV, FLAC (and other libsndfile formats) reader, via soundfile.

Float samples are physical values, never clipped or rescaled; integer PCM comes back in ADC counts
for :func:`bearingdiag.io.read` to scale with a sensitivity.
"""

from __future__ import annotations

import re
import struct
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from bearingdiag.io._common import RawChannel, ReadContext, fail, select_also, select_channel
from bearingdiag.io.recording import normalize_unit

#: Frames per block when one channel is pulled out of a multi-channel file (bounds memory to
#: ``BLOCK_FRAMES × channels × 4`` bytes, 8 for 32-bit PCM and DOUBLE, beyond the output).
BLOCK_FRAMES = 65536

_INT_BITS = {
    "PCM_S8": 8,
    "PCM_U8": 8,
    "PCM_16": 16,
    "PCM_24": 24,
    "PCM_32": 32,
    "ULAW": 16,
    "ALAW": 16,
    "DPCM_8": 8,
    "DPCM_16": 16,
    "ALAC_16": 16,
    "ALAC_20": 20,
    "ALAC_24": 24,
    "ALAC_32": 32,
    "DWVW_12": 12,
    "DWVW_16": 16,
    "DWVW_24": 24,
}
_FLOAT = {"FLOAT", "DOUBLE"}
_UNIT_RE = re.compile(r"\bunit\s*[=:]\s*(\S+)", re.IGNORECASE)


def check_riff(path: Path) -> None:
    """Check the RIFF/WAVE chunk sizes against the file length (before libsndfile sees it).

    libsndfile quietly reads what is there when a header claims more bytes than the file has; a
    truncated recording must be refused instead. Streaming writers' placeholder sizes (0 and
    0xFFFFFFFF) and RF64/BW64 (sizes in ``ds64``) are let through.

    Raises
    ------
    InputError
        Header or chunk sizes larger than the file, or no ``data`` chunk.
    """
    size = path.stat().st_size
    with open(path, "rb") as fh:
        head = fh.read(12)
        if len(head) < 12:
            raise fail(path, f"truncated WAV header ({len(head)} of 12 bytes)")
        if head[:4] in (b"RF64", b"BW64"):
            return
        endian = ">" if head[:4] == b"RIFX" else "<"
        (riff_size,) = struct.unpack(endian + "I", head[4:8])
        if riff_size not in (0, 0xFFFFFFFF) and riff_size + 8 > size + 1:
            raise fail(
                path,
                f"WAV header declares {riff_size + 8} bytes but the file has {size} (truncated?)",
            )
        offset = 12
        seen_fmt = False
        for _ in range(100_000):
            fh.seek(offset)
            chunk = fh.read(8)
            if len(chunk) < 8:
                break
            cid = chunk[:4]
            (csize,) = struct.unpack(endian + "I", chunk[4:8])
            remaining = size - offset - 8
            if cid == b"fmt ":
                seen_fmt = True
                if csize < 16 or csize > remaining:
                    raise fail(path, f"corrupt WAV header: fmt chunk of {csize} bytes")
            if cid == b"data":
                if not seen_fmt:
                    raise fail(path, "corrupt WAV header: data chunk before any fmt chunk")
                if csize in (0xFFFFFFFF,) or (csize == 0 and remaining > 0):
                    return
                if csize > remaining:
                    raise fail(
                        path,
                        f"WAV data chunk declares {csize} bytes but only {max(remaining, 0)} "
                        "follow (truncated file?)",
                    )
                return
            if csize > remaining:
                raise fail(
                    path,
                    f"WAV chunk {cid!r} declares {csize} bytes but only {max(remaining, 0)} follow",
                )
            offset += 8 + csize + (csize & 1)
        raise fail(path, "corrupt WAV: no data chunk" + ("" if seen_fmt else " and no fmt chunk"))


def read(ctx: ReadContext) -> RawChannel:
    """Read the selected channel of a libsndfile-readable file (WAV, FLAC, OGG, AIFF …).

    Parameters
    ----------
    ctx : ReadContext
        Path and channel selection; channels are named by ``ctx.labels`` (from a sidecar) when
        there is one label per channel, else by their 0-based position ("0", "1", …).

    Returns
    -------
    RawChannel
        ``fs`` from the header; float subtypes as stored (physical values, never rescaled, unit
        from a ``unit=`` comment written by :func:`bearingdiag.io.write_wav` if present); integer
        subtypes in counts (integer ADC codes) with ``int_full_scale = 2**(bits-1)``.

    Notes
    -----
    Only the selected channel (and ``ctx.also``, the tacho, from the same blocks) is kept: a
    multi-channel file is streamed in blocks of :data:`BLOCK_FRAMES` frames. Uses soundfile
    (libsndfile, E. de Castro Lopo).
    """
    import soundfile as sf

    path = ctx.path
    with open(path, "rb") as fh:
        magic = fh.read(4)
    if magic in (b"RIFF", b"RIFX", b"RF64", b"BW64"):
        check_riff(path)
    try:
        f = sf.SoundFile(str(path))
    except (sf.LibsndfileError, RuntimeError, TypeError, ValueError) as exc:
        msg = re.sub(r"Error opening .*?: ", "", " ".join(str(exc).split()), count=1)
        msg = msg.replace(str(path), "").strip(" :")
        raise fail(path, f"not a readable audio file ({msg or 'corrupt header'})") from None
    with f:
        n_ch, frames, fs, subtype = f.channels, f.frames, float(f.samplerate), f.subtype
        try:
            comment = f.comment or ""
        except Exception:  # metadata strings are optional
            comment = ""
        if n_ch < 1:
            raise fail(path, "audio file declares no channels")
        if frames <= 0:
            raise fail(path, "audio file holds no samples (header only)")
        if fs <= 0:
            raise fail(path, f"audio header gives sample rate {fs:g} Hz")
        labels = ctx.labels if ctx.labels and len(ctx.labels) == n_ch else None
        names = list(labels) if labels else [str(i) for i in range(n_ch)]
        idx = select_channel(ctx, names)
        idx_also = select_also(ctx, names)  # the tacho, from the same blocks (issue 16)
        t = None
        try:
            if n_ch == 1:
                x = f.read(dtype="float64", always_2d=False)
            else:
                # float32 holds FLOAT and ≤24-bit PCM exactly (24-bit significand): half the
                # block memory; one reused block buffer, no per-block copies.
                exact32 = subtype in ("FLOAT", "PCM_16", "PCM_24", "PCM_S8", "PCM_U8")
                blk_dtype = "float32" if exact32 else "float64"
                buf = np.empty((min(BLOCK_FRAMES, frames), n_ch), dtype=blk_dtype)
                x = np.empty(frames, dtype=np.float64)
                t = np.empty(frames, dtype=np.float64) if idx_also is not None else None
                pos = 0
                while pos < frames:
                    want = min(buf.shape[0], frames - pos)
                    got = f.read(want, dtype=blk_dtype, always_2d=True, out=buf[:want])
                    k = got.shape[0]
                    if k == 0:
                        break
                    x[pos : pos + k] = got[:, idx]
                    if t is not None:
                        t[pos : pos + k] = got[:, idx_also]
                    pos += k
                del buf
                x = x[:pos]
                t = t[:pos] if t is not None else None
        except (sf.LibsndfileError, RuntimeError) as exc:
            raise fail(path, f"audio data unreadable ({' '.join(str(exc).split())})") from None
    x = np.ascontiguousarray(x, dtype=np.float64).reshape(-1)
    if x.shape[0] < frames:
        raise fail(path, f"truncated audio: header says {frames} frames, {x.shape[0]} readable")
    if n_ch == 1 and idx_also is not None:
        t = x.copy()  # the one channel asked for twice: the caller refuses or keeps it
    head = _Head(names, fs, subtype, comment)
    raw = head.channel(x, idx, asked=ctx.channel is not None)
    if t is not None and idx_also is not None:
        raw.also = head.channel(t, idx_also, asked=True)
    return raw


@dataclass(frozen=True)
class _Head:
    """What the header says, shared by every channel read from it."""

    names: list[str]
    fs: float
    subtype: str
    comment: str

    def channel(self, x: np.ndarray, idx: int, *, asked: bool) -> RawChannel:
        """The :class:`RawChannel` of channel ``idx`` from its samples (integer PCM scaled to
        counts in place)."""
        names, subtype, comment = self.names, self.subtype, self.comment
        raw = RawChannel(x=x, channel=names[idx], fs=self.fs, channel_names=names)
        raw.meta["audio_subtype"] = subtype
        if len(names) > 1:
            raw.meta["channel_choice"] = f"channel {names[idx]!r} of {len(names)}" + (
                " (asked for)" if asked else " (default: the first)"
            )
        if subtype in _FLOAT:
            m = _UNIT_RE.search(comment)
            if m:
                raw.unit = normalize_unit(m.group(1))
        elif subtype in _INT_BITS:
            full = float(2 ** (_INT_BITS[subtype] - 1))
            x *= full
            raw.int_full_scale = full
        else:
            raw.int_full_scale = 1.0
            raw.warnings.append(f"audio subtype {subtype} is compressed or companded (lossy?)")
        if comment:
            raw.meta["audio_comment"] = comment
        return raw
