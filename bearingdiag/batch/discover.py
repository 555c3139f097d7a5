"""Input discovery: files, folders and glob patterns → the recordings a batch analyses."""

from __future__ import annotations

import glob
import os
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

#: Suffixes a folder is searched for (case-insensitive).
KNOWN_SUFFIXES = (".wav", ".flac", ".csv", ".txt", ".mat", ".tdms")
_GLOB_CHARS = re.compile(r"[*?\[]")


@dataclass(frozen=True)
class Discovery:
    """What :func:`discover` found.

    Attributes
    ----------
    files : list of str
        Recordings, normalised, in the order found, without duplicates (same real path).
    missing : list of str
        Literal paths that do not exist (each becomes an error row).
    notes : list of str
        E.g. a glob that matched nothing, a table skipped because it describes recordings.
    """

    files: list[str]
    missing: list[str]
    notes: list[str]


def discover(paths: Iterable[str | os.PathLike[str]], *, exclude: Sequence[str] = ()) -> Discovery:
    """Expand files, folders (recursive, by :data:`KNOWN_SUFFIXES`) and globs into recordings.

    Parameters
    ----------
    paths : iterable of str or os.PathLike
        A file is taken whatever its suffix; a folder is walked recursively (hidden files and
        folders skipped) for files with a known suffix; a pattern with ``*``, ``?`` or ``[``
        (``**`` recursive) is expanded, keeping files with a known suffix and walking folders.
    exclude : sequence of str
        Folders never entered (the output folder, so a rerun does not read its own CSV).

    Returns
    -------
    Discovery
    """
    excl = {os.path.realpath(e) for e in exclude}
    files: list[str] = []
    missing: list[str] = []
    notes: list[str] = []
    seen: set[str] = set()

    def add(f: str, walked: bool = True) -> None:
        real = os.path.realpath(f)
        if real in seen:
            return
        seen.add(real)
        if walked and not is_recording(f):
            notes.append(
                f"{os.path.normpath(f)}: skipped, a table describing data (text columns), "
                "not a recording"
            )
            return
        files.append(os.path.normpath(f))

    for raw in paths:
        s = os.fspath(raw)
        if os.path.isfile(s):
            add(s, walked=False)
        elif os.path.isdir(s):
            for f in _walk(s, excl):
                add(f)
        elif _GLOB_CHARS.search(s):
            matches = sorted(glob.glob(s, recursive=True))
            n0 = len(files)
            for m in matches:
                if os.path.isdir(m):
                    for f in _walk(m, excl):
                        add(f)
                elif m.lower().endswith(KNOWN_SUFFIXES) and not _inside(m, excl):
                    add(m)
            if len(files) == n0:
                notes.append(f"{s}: pattern matched no recordings")
        else:
            norm = os.path.normpath(s)
            if norm not in missing:
                missing.append(norm)
    return Discovery(files=files, missing=missing, notes=notes)


def _walk(top: str, excl: set[str]) -> list[str]:
    found: list[str] = []
    for root, dirs, names in os.walk(top):
        dirs[:] = sorted(
            d
            for d in dirs
            if not d.startswith(".") and os.path.realpath(os.path.join(root, d)) not in excl
        )
        if os.path.realpath(root) in excl:
            continue
        found.extend(
            os.path.join(root, n)
            for n in sorted(names)
            if not n.startswith(".") and n.lower().endswith(KNOWN_SUFFIXES)
        )
    return found


def _inside(path: str, excl: set[str]) -> bool:
    real = os.path.realpath(path)
    return any(real == e or real.startswith(e + os.sep) for e in excl)


def _glob_regex(pattern: str) -> re.Pattern[str]:
    """Compile a glob pattern to a regex with :mod:`glob` semantics.

    ``*`` and ``?`` stay within a folder, ``**/`` spans any number of folders, ``[...]`` is a
    character class (``[!...]`` negated).
    """
    sep = re.escape(os.sep)
    i, n, out = 0, len(pattern), []
    while i < n:
        c = pattern[i]
        if pattern.startswith("**", i):
            i += 2
            if i < n and pattern[i] == os.sep:
                i += 1
                out.append(f"(?:.*{sep})?")
            else:
                out.append(".*")
            continue
        if c == "*":
            out.append(f"[^{sep}]*")
        elif c == "?":
            out.append(f"[^{sep}]")
        elif c == "[":
            j = pattern.find("]", i + 2 if pattern[i + 1 : i + 2] in ("!", "]") else i + 1)
            if j < 0:
                out.append(re.escape(c))
            else:
                body = pattern[i + 1 : j]
                if body.startswith("!"):
                    body = "^" + body[1:]
                out.append("[" + body.replace("\\", "\\\\") + "]")
                i = j
        else:
            out.append(re.escape(c))
        i += 1
    return re.compile("".join(out) + r"\Z")


def _abs(path: str) -> str:
    return os.path.normpath(os.path.abspath(path))


def is_recording(path: str) -> bool:
    """Whether a file found in a folder or by a pattern is a recording, judged by its content.

    A text table (``.csv`` / ``.txt``) is a recording when it holds numeric sample columns
    (:func:`bearingdiag.io.csv.holds_samples`); an ``index.csv`` describing a data set is not.
    Binary formats are left to their readers.
    """
    if not path.lower().endswith((".csv", ".txt")):
        return True
    from bearingdiag.io.csv import holds_samples

    return holds_samples(path)
