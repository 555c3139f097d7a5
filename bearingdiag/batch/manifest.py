"""Batch manifests (CSV or YAML): which bearing, speed, loads and asset each recording has.

Matching entries apply in file order, a later entry overriding the fields an earlier one set.
The manifest is one level of the context precedence documented once in
:mod:`bearingdiag.diagnose.context` (given > manifest > sidecar > file > estimated).
"""

from __future__ import annotations

import csv
import glob
import io
import os
from dataclasses import dataclass, fields, replace
from pathlib import Path
from typing import Any

from bearingdiag.batch.discover import _GLOB_CHARS, KNOWN_SUFFIXES, _abs, _glob_regex
from bearingdiag.errors import ConfigError

#: Manifest columns / keys (``path`` names the recording or a glob pattern).
MANIFEST_KEYS = (
    "path",
    "bearing",
    "rpm",
    "radial_load_n",
    "axial_load_n",
    "clearance_um",
    "asset",
    "fs",
    "channel",
    "unit",
)
_KEY_ALIASES = {"file": "path", "pattern": "path", "asset_id": "asset"}
_NUMERIC = ("rpm", "radial_load_n", "axial_load_n", "clearance_um", "fs")
MAX_MANIFEST_BYTES = 20_000_000


@dataclass(frozen=True)
class Params:
    """Operating values for one recording; ``None`` means "not given at this level".

    Attributes
    ----------
    bearing : str or None
        Catalog name or YAML path.
    rpm : float or None
        Shaft speed in rpm.
    radial_load_n, axial_load_n : float or None
        Loads in N.
    clearance_um : float or None
        Diametral radial clearance in µm.
    asset : str or None
        Asset identifier (machine, axle, position).
    fs : float or None
        Sampling rate in Hz (for files that do not state it).
    channel : str or None
        Channel name or 0-based index (as text).
    unit : str or None
        ``"g"``, ``"m/s^2"`` or ``"counts"``.
    """

    bearing: str | None = None
    rpm: float | None = None
    radial_load_n: float | None = None
    axial_load_n: float | None = None
    clearance_um: float | None = None
    asset: str | None = None
    fs: float | None = None
    channel: str | None = None
    unit: str | None = None

    def given(self) -> dict[str, Any]:
        """The fields that are set."""
        return {
            f.name: getattr(self, f.name) for f in fields(self) if getattr(self, f.name) is not None
        }

    def over(self, lower: Params) -> Params:
        """Field-wise merge: this object's values win, ``lower`` fills the rest."""
        return replace(lower, **self.given())


@dataclass(frozen=True)
class ManifestEntry:
    """One manifest line: a recording path or glob pattern and the values it sets.

    Attributes
    ----------
    pattern : str
        Absolute, normalised path or glob (relative entries are taken from the manifest's
        folder).
    params : Params
        The values the entry sets.
    where : str
        ``"FILE line N"`` (CSV) or ``"FILE entry N"`` (YAML), for messages and provenance.
    """

    pattern: str
    params: Params
    where: str

    @property
    def is_glob(self) -> bool:
        """True when the pattern holds glob characters (``*``, ``?``, ``[``)."""
        return bool(_GLOB_CHARS.search(self.pattern))

    def matches(self, path: str) -> bool:
        """True when ``path`` (any form; it is made absolute) is this entry's recording."""
        p = _abs(path)
        if not self.is_glob:
            return p == self.pattern
        return _glob_regex(self.pattern).match(p) is not None


@dataclass(frozen=True)
class Manifest:
    """A parsed manifest: entries in file order.

    Attributes
    ----------
    path : str
        The manifest file.
    entries : tuple of ManifestEntry
    """

    path: str
    entries: tuple[ManifestEntry, ...]

    def lookup(self, path: str) -> tuple[Params, dict[str, str]]:
        """Merged values of every entry matching ``path`` (later entries win).

        Returns
        -------
        params : Params
        where : dict
            Field name → the entry that set it (``"fleet.csv line 4"``).
        """
        merged = Params()
        where: dict[str, str] = {}
        for e in self.entries:
            if e.matches(path):
                merged = e.params.over(merged)
                where.update(dict.fromkeys(e.params.given(), e.where))
        return merged, where

    def inputs(self) -> list[str]:
        """The recordings the manifest names: literal paths, and glob matches by known suffix."""
        out: list[str] = []
        for e in self.entries:
            if e.is_glob:
                out.extend(
                    m
                    for m in sorted(glob.glob(e.pattern, recursive=True))
                    if os.path.isfile(m) and m.lower().endswith(KNOWN_SUFFIXES)
                )
            else:
                out.append(e.pattern)
        return out


def load_manifest(path: str | os.PathLike[str]) -> Manifest:
    """Read a manifest (CSV with a header row, or YAML).

    Parameters
    ----------
    path : str or os.PathLike
        ``.csv`` / ``.tsv`` / ``.txt``: a header naming the columns (``path`` required; any of
        ``bearing, rpm, radial_load_n, axial_load_n, clearance_um, asset, fs, channel, unit``;
        ``file``/``pattern`` and ``asset_id`` are accepted spellings); empty cells are "not
        given". ``.yaml`` / ``.yml``: a list of mappings with the same keys, or a mapping
        ``{defaults: {...}, recordings: [...]}`` whose defaults apply below every entry.
        Relative paths and patterns (and a bearing given as a relative YAML path) are taken
        from the manifest's folder.

    Returns
    -------
    Manifest

    Raises
    ------
    ConfigError
        Unreadable file, unknown column, a number that is not one, an entry without a path.
        (An unknown bearing is not checked here: it becomes that recording's error.)

    Examples
    --------
    >>> m = load_manifest("fleet.csv")  # doctest: +SKIP
    >>> m.lookup("recordings/axle12.wav")[0].bearing  # doctest: +SKIP
    'skf-6205'
    """
    p = Path(os.fspath(path))
    try:
        size = p.stat().st_size
    except FileNotFoundError:
        raise ConfigError(f"{p}: manifest not found") from None
    except OSError as exc:
        raise ConfigError(f"{p}: cannot read manifest ({exc.strerror or exc})") from None
    if p.is_dir():
        raise ConfigError(f"{p}: manifest is a directory, not a file")
    if size > MAX_MANIFEST_BYTES:
        raise ConfigError(f"{p}: manifest is {size} bytes, larger than the 20 MB limit")
    try:
        raw = p.read_bytes()
    except OSError as exc:
        raise ConfigError(f"{p}: cannot read manifest ({exc.strerror or exc})") from None
    if b"\x00" in raw:
        raise ConfigError(f"{p}: manifest is a binary file, not CSV or YAML")
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise ConfigError(f"{p}: manifest is not UTF-8 text") from None
    base = p.parent
    if p.suffix.lower() in (".yaml", ".yml"):
        records = _yaml_records(text, p)
    else:
        records = _csv_records(text, p)
    entries = tuple(_entry(rec, where, base, p) for rec, where in records)
    if not entries:
        raise ConfigError(f"{p}: manifest has no entries")
    return Manifest(path=str(p), entries=entries)


def _csv_records(text: str, p: Path) -> list[tuple[dict[str, Any], str]]:
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        raise ConfigError(f"{p}: manifest is empty")
    try:
        dialect = csv.Sniffer().sniff(lines[0], delimiters=",;\t")
        delim = dialect.delimiter
    except csv.Error:
        delim = ","
    reader = csv.reader(io.StringIO(text), delimiter=delim)
    header: list[str] | None = None
    out: list[tuple[dict[str, Any], str]] = []
    for lineno, cells in enumerate(reader, start=1):
        if not cells or not any(c.strip() for c in cells) or cells[0].lstrip().startswith("#"):
            continue
        if header is None:
            header = [_key(c, p, f"{p.name} line {lineno}") for c in cells]
            if "path" not in header:
                raise ConfigError(f"{p}: manifest header has no 'path' column (got {cells})")
            dup = {k for k in header if header.count(k) > 1}
            if dup:
                raise ConfigError(f"{p}: manifest column {sorted(dup)[0]!r} appears twice")
            continue
        if len(cells) > len(header):
            raise ConfigError(
                f"{p} line {lineno}: {len(cells)} cells but the header has {len(header)}"
            )
        rec = {k: (c.strip() or None) for k, c in zip(header, cells, strict=False)}
        out.append((rec, f"{p.name} line {lineno}"))
    return out


def _yaml_records(text: str, p: Path) -> list[tuple[dict[str, Any], str]]:
    import yaml

    from bearingdiag._yaml import structure_problem

    problem = structure_problem(text)  # deep nesting / alias bombs: refused fast, one line
    if problem is not None:
        raise ConfigError(f"{p}: {problem}")
    try:
        doc = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        at = f" line {mark.line + 1}" if mark is not None else ""
        raise ConfigError(f"{p}{at}: not valid YAML ({getattr(exc, 'problem', exc)})") from None
    defaults: dict[str, Any] = {}
    if isinstance(doc, dict):
        unknown = set(doc) - {"defaults", "recordings"}
        if unknown:
            raise ConfigError(
                f"{p}: unknown top-level key {sorted(map(str, unknown))[0]!r} "
                "(expected 'defaults' and 'recordings')"
            )
        defaults = doc.get("defaults") or {}
        if not isinstance(defaults, dict):
            raise ConfigError(f"{p}: 'defaults' must be a mapping")
        if "path" in defaults or "file" in defaults:
            raise ConfigError(f"{p}: 'defaults' cannot hold a path")
        doc = doc.get("recordings")
    if doc is None:
        raise ConfigError(f"{p}: manifest has no recordings")
    if not isinstance(doc, list):
        raise ConfigError(f"{p}: manifest must be a list of recordings (or have 'recordings:')")
    out = []
    for i, item in enumerate(doc, start=1):
        if isinstance(item, str):
            item = {"path": item}
        if not isinstance(item, dict):
            raise ConfigError(f"{p} entry {i}: expected a mapping with 'path', got {item!r}")
        out.append(({**defaults, **item}, f"{p.name} entry {i}"))
    return out


def _key(name: Any, p: Path, where: str) -> str:
    k = str(name).strip().lower()
    k = _KEY_ALIASES.get(k, k)
    if k not in MANIFEST_KEYS:
        raise ConfigError(
            f"{where}: unknown manifest column {str(name)!r} (known: {', '.join(MANIFEST_KEYS)})"
        )
    return k


def _entry(rec: dict[str, Any], where: str, base: Path, p: Path) -> ManifestEntry:
    values: dict[str, Any] = {}
    for raw_key, v in rec.items():
        k = _key(raw_key, p, where)
        if v is None or (isinstance(v, str) and not v.strip()):
            continue
        if k in _NUMERIC:
            if isinstance(v, bool):
                raise ConfigError(f"{where}: {k} must be a number, got {v!r}")
            try:
                values[k] = float(str(v).strip().replace(",", ".") if isinstance(v, str) else v)
            except (TypeError, ValueError):
                raise ConfigError(f"{where}: {k} must be a number, got {v!r}") from None
        else:
            if isinstance(v, dict | list):
                raise ConfigError(f"{where}: {k} must be a single value, got {v!r}")
            values[k] = str(v).strip()
    path = values.pop("path", None)
    if path is None:
        raise ConfigError(f"{where}: entry has no path")
    b = values.get("bearing")
    if b and (b.lower().endswith((".yaml", ".yml")) or "/" in b) and not os.path.isabs(b):
        values["bearing"] = os.path.normpath(os.path.join(base, b))  # beside the manifest
    full = path if os.path.isabs(path) else os.path.join(base, path)
    pattern = os.path.normpath(os.path.abspath(os.path.expanduser(full)))
    return ManifestEntry(pattern=pattern, params=Params(**values), where=where)
