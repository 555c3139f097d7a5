"""Pieces shared by the format readers: what a reader returns, channel selection, errors.

Readers know one file format; :mod:`bearingdiag.io.reader` applies sidecars, precedence and checks.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from bearingdiag.errors import InputError, ParameterError
from bearingdiag.errors import one_line as _one_line


@dataclass
class ReadContext:
    """What a reader is asked for.

    Parameters
    ----------
    path : Path
        File to read.
    channel : str, int or None
        Explicit channel selection (name or 0-based position); None for the default.
    soft_channel : str or None
        A channel name suggested by the sidecar: used when it exists in the file, else ignored.
    labels : list of str or None
        Names for the file's channels when the file itself has none (WAV, headerless CSV).
    also : str, int or None
        A second channel to read in the same pass (the tacho of ``read(..., tacho=)``), selected
        like ``channel``. A reader that can returns it as :attr:`RawChannel.also`; one that
        cannot, or when the selection is not a channel of the file, leaves that None and the
        caller reads the channel on its own (which then names the problem).
    """

    path: Path
    channel: str | int | None = None
    soft_channel: str | None = None
    labels: list[str] | None = None
    also: str | int | None = None


@dataclass
class RawChannel:
    """What a format reader found: one channel plus what the file said about it.

    ``fs`` and ``unit`` are None when the file does not say; ``meta`` holds file-level facts
    (``rpm``, ``radial_load_n`` ...) that the sidecar and explicit arguments may override.
    ``int_full_scale`` is the magnitude of digital full scale in counts for integer PCM data
    (``x`` is then in counts), None for physical (float) data. ``also`` is the channel
    :attr:`ReadContext.also` asked for, read in the same pass, exactly as a read of that
    channel alone would return it.
    """

    x: npt.NDArray[np.float64]
    channel: str
    fs: float | None = None
    unit: str | None = None
    channel_names: list[str] = field(default_factory=list)
    meta: dict[str, Any] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)
    int_full_scale: float | None = None
    also: RawChannel | None = None


def fail(path: Path | str, problem: str) -> InputError:
    """Build an :class:`InputError` whose one-line message names the file and the problem."""
    return InputError(_one_line(f"{path}: {problem}"))


def bad_param(path: Path | str, problem: str) -> ParameterError:
    """Build a :class:`ParameterError` whose one-line message names the file and the problem."""
    return ParameterError(_one_line(f"{path}: {problem}"))


def cell_of(fmt_name: str | None, channel: str, sample: int) -> str:
    """Where sample ``sample`` of ``channel`` sits in the file, for a message: a CSV's column
    and data row (sample k is data row k + 1, as the parse errors count; an empty cell reads as
    NaN), nothing for the other formats, whose samples are not rows of text."""
    if fmt_name != "csv":
        return ""
    return f" (column {channel!r}, data row {sample + 1}: an empty, NaN or Inf cell)"


def short(value: Any, limit: int = 40) -> str:
    """``repr`` of a value cut to ``limit`` characters (for messages about garbage input)."""
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def select_channel(
    ctx: ReadContext,
    names: Sequence[str],
    *,
    default: int = 0,
    excluded: Sequence[int] = (),
    what: str = "channel",
) -> int:
    """Pick the position of the wanted channel among ``names``.

    Parameters
    ----------
    ctx : ReadContext
        Carries the explicit selection (name, 0-based position, or a digit string read as a
        position when no channel has that name) and the sidecar's suggestion.
    names : sequence of str
        Channel names in file order.
    default : int
        Position taken when nothing is asked for (or the sidecar's name is absent).
    excluded : sequence of int
        Positions that cannot be selected (e.g. the time column of a CSV).
    what : str
        Word used in messages ("column", "variable", ...).

    Returns
    -------
    int
        Position in ``names``.

    Raises
    ------
    ParameterError
        If the explicit selection does not exist or is excluded.
    """
    names = [str(n) for n in names]
    listing = ", ".join(repr(n) for n in names[:20]) + (" ..." if len(names) > 20 else "")
    sel = ctx.channel
    if sel is not None:
        index: int | None = None
        if isinstance(sel, str):
            if sel in names:
                index = names.index(sel)
            else:
                lowered = [n.lower() for n in names]
                if lowered.count(sel.lower()) == 1:
                    index = lowered.index(sel.lower())
                elif sel.strip().isdigit():
                    index = int(sel.strip())
        else:
            index = int(sel)
        if index is None or not 0 <= index < len(names):
            raise bad_param(ctx.path, f"no {what} {sel!r} (available: {listing})")
        if index in excluded:
            raise bad_param(
                ctx.path, f"{what} {sel!r} is the time column, not a signal (available: {listing})"
            )
        return index
    if ctx.soft_channel is not None and ctx.soft_channel in names:
        index = names.index(ctx.soft_channel)
        if index not in excluded:
            return index
    return default


def select_also(ctx: ReadContext, names: Sequence[str], **kwargs: Any) -> int | None:
    """Position of :attr:`ReadContext.also` among ``names`` (as :func:`select_channel` picks an
    explicit channel), or None when none is asked for or it is not a channel of the file: the
    caller then reads it on its own, and that read gives the one-line message."""
    if ctx.also is None:
        return None
    try:
        return select_channel(replace(ctx, channel=ctx.also, also=None), names, **kwargs)
    except ParameterError:
        return None


def no_close() -> None:
    """A ``close`` that has nothing to release."""
    return None


@dataclass
class Opened:
    """What a format's block opener found.

    Attributes
    ----------
    raw : RawChannel
        The head samples (file values) and what the file says about the channel.
    frames : int
        Samples in the channel.
    fetch : callable
        ``fetch(start, n)``: samples ``start .. start + n`` as a new float64 array of file
        values (integer PCM in counts), fewer when the file ends early.
    close : callable
        Releases the file (and any temporary copy).
    """

    raw: RawChannel
    frames: int
    fetch: Callable[[int, int], np.ndarray]
    close: Callable[[], None] = no_close
