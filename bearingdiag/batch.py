"""Batch analysis: input discovery, manifests, one task per recording, local and Dask backends.

Every recording becomes one :class:`Task`; :func:`analyze_one` turns it into one :class:`Row`
(never raising for a bad file) in a local process pool or on a Dask cluster; the parent writes
the per-recording outputs atomically as rows arrive and sorts rows by input path, so the outputs
are byte-identical whatever the number of workers or the order they finish in.

Where each operating value comes from, highest first:

1. the command line (``--bearing``, ``--rpm``, ``--radial-load``, ...);
2. the manifest (``--manifest FILE.csv|yaml``): matching entries apply in file order, a later
   entry overriding the fields an earlier one set;
3. the recording's sidecar ``NAME.yaml``;
4. the recording file itself (e.g. a CWRU ``X###RPM`` variable, a WAV's sample rate).
"""

from __future__ import annotations

import csv
import glob
import io
import os
import re
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any

from bearingdiag.errors import (
    AnalysisError,
    BearingDiagError,
    ConfigError,
    InputError,
    ParameterError,
)

#: Records longer than this switch their worker to bounded heap growth (21 s at 50 kHz).
LONG_RECORD_SAMPLES = 1 << 20

#: Suffixes a folder is searched for (case-insensitive).
KNOWN_SUFFIXES = (".wav", ".flac", ".csv", ".txt", ".mat", ".tdms")
#: The analysis function a task calls unless told otherwise (``module:function``).
DEFAULT_ANALYZER = "bearingdiag.diagnose.pipeline:analyze"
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
_GLOB_CHARS = re.compile(r"[*?\[]")
#: Temporary files left by an atomic write that was killed (``.NAME.XXXXXXXX.tmp``).
_STALE_TMP = re.compile(r"^\..+\.[A-Za-z0-9_]{8}\.tmp$")
MAX_MANIFEST_BYTES = 20_000_000


# --------------------------------------------------------------------------------------------
# parameters and manifests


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


# --------------------------------------------------------------------------------------------
# input discovery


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
        E.g. a glob that matched nothing.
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

    def add(f: str) -> None:
        real = os.path.realpath(f)
        if real not in seen:
            seen.add(real)
            files.append(os.path.normpath(f))

    for raw in paths:
        s = os.fspath(raw)
        if os.path.isfile(s):
            add(s)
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


# --------------------------------------------------------------------------------------------
# tasks and rows


@dataclass(frozen=True)
class Task:
    """Everything a worker needs to analyse one recording (small and picklable).

    Attributes
    ----------
    file : str
        The recording, as discovered (the ``file`` column and the sort key).
    stem : str
        Output name relative to ``--out`` (POSIX, e.g. ``"line2/axle12.wav"``); the outputs are
        ``STEM.json`` and ``STEM.html``.
    params : Params
        Command-line values over manifest values (sidecar and file fill the rest in the worker).
    sources : dict
        Field → ``"command line"`` or the manifest entry that set it.
    html : bool
        Render the HTML report.
    analyzer : str
        ``"module:function"`` with the signature of :func:`bearingdiag.diagnose.pipeline.analyze`.
    options : tuple of (str, object)
        Keyword options for the analyzer.
    missing : bool
        The path did not exist at planning time (the row is an error without reading).
    """

    file: str
    stem: str
    params: Params = field(default_factory=Params)
    sources: dict[str, str] = field(default_factory=dict)
    html: bool = True
    analyzer: str = DEFAULT_ANALYZER
    options: tuple[tuple[str, Any], ...] = ()
    missing: bool = False


@dataclass(frozen=True)
class Row:
    """The outcome of one task: the summary fields, an error, and the rendered outputs.

    Attributes
    ----------
    file, stem : str
        As in :class:`Task`.
    asset : str or None
        Manifest asset, else the sidecar's ``asset_id``.
    fault : str or None
        ``none`` / ``outer`` / ``inner`` / ``ball`` / ``cage`` (None when not analysed).
    confidence : float or None
    severity_class : str or None
        ``good`` / ``watch`` / ``warning`` / ``alarm``; None when the result has none.
    iso_zone : str or None
        ISO 10816 zone (A–D).
    margin_db : float or None
        Margin over the SES floor of the diagnosed family (None for ``none``).
    rpm : float or None
        Speed used.
    rpm_source : str or None
        Where it came from (given, manifest, sidecar, file, estimated ...).
    error : str or None
        One line when the recording could not be analysed.
    error_kind : str or None
        ``input`` (unreadable), ``config``, ``parameter``, ``analysis``, ``internal``,
        ``interrupted``.
    json_text, html_text : str or None
        The rendered outputs (dropped by the parent once written).
    json_path, html_path : str or None
        Where they were written, relative to ``--out`` (POSIX).
    report_error : str or None
        The HTML report failed (the analysis and JSON are still good).
    elapsed_s : float
        Wall time of the task in the worker.
    worker_pid : int
        Process that ran it.
    peak_rss_mb : float or None
        That process's peak resident memory so far.
    """

    file: str
    stem: str
    asset: str | None = None
    fault: str | None = None
    confidence: float | None = None
    severity_class: str | None = None
    iso_zone: str | None = None
    margin_db: float | None = None
    rpm: float | None = None
    rpm_source: str | None = None
    error: str | None = None
    error_kind: str | None = None
    json_text: str | None = field(default=None, repr=False)
    html_text: str | None = field(default=None, repr=False)
    json_path: str | None = None
    html_path: str | None = None
    report_error: str | None = None
    elapsed_s: float = 0.0
    worker_pid: int = 0
    peak_rss_mb: float | None = None

    @property
    def ok(self) -> bool:
        """True when the recording was analysed."""
        return self.error is None


_ERROR_KINDS: tuple[tuple[type[BaseException], str], ...] = (
    (InputError, "input"),
    (ConfigError, "config"),
    (ParameterError, "parameter"),
    (AnalysisError, "analysis"),
    (BearingDiagError, "analysis"),
)


def _one_line(text: str) -> str:
    return " ".join(str(text).split()) or "error"


def _resolve(spec: str) -> Callable[..., Any]:
    import importlib

    module, _, name = spec.partition(":")
    try:
        return getattr(importlib.import_module(module), name)
    except (ImportError, AttributeError) as exc:
        raise ConfigError(f"analyzer {spec!r} cannot be loaded ({exc})") from None


def _peak_rss_mb() -> float | None:
    try:
        import resource
    except ImportError:  # Windows
        return None
    kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return kb / 1024.0 if os.uname().sysname != "Darwin" else kb / 2**20


def analyze_one(task: Task) -> Row:
    """Analyse one recording; any failure of the recording becomes the row's error.

    The one task function of both backends. Reads the file (manifest ``fs``/``channel``/``unit``
    win over the sidecar), picks the bearing (command line > manifest > sidecar), passes the
    speed and loads, renders the JSON document and (if asked) the HTML report.

    Parameters
    ----------
    task : Task

    Returns
    -------
    Row
        With ``json_text`` / ``html_text`` for the parent to write; never raises for a bad
        recording, a bad configuration or an analysis error (``KeyboardInterrupt`` and
        ``SystemExit`` pass through).
    """
    t0 = time.perf_counter()
    p = task.params
    base: dict[str, Any] = {"file": task.file, "stem": task.stem, "asset": p.asset}
    try:
        if task.missing and not os.path.exists(task.file):
            raise InputError(f"{task.file}: no such file")
        row = _analyze(task, base)
    except MemoryError:
        row = Row(**base, error=f"{task.file}: out of memory", error_kind="analysis")
    except Exception as exc:
        kind = next((k for t, k in _ERROR_KINDS if isinstance(exc, t)), "internal")
        msg = _one_line(str(exc))
        if kind == "internal":
            msg = f"internal error ({type(exc).__name__}: {msg}); this is a bug, please report it"
        if task.file not in msg and kind != "input":
            msg = f"{task.file}: {msg}"
        row = Row(**base, error=msg, error_kind=kind)
    return replace(
        row,
        elapsed_s=time.perf_counter() - t0,
        worker_pid=os.getpid(),
        peak_rss_mb=_peak_rss_mb(),
    )


def _analyze(task: Task, base: dict[str, Any]) -> Row:
    from bearingdiag.bearing.geometry import load_bearing
    from bearingdiag.io import read

    p = task.params
    channel: str | int | None = p.channel
    if isinstance(channel, str) and channel.isdigit():
        channel = int(channel)
    rec = read(task.file, fs=p.fs, channel=channel, unit=p.unit)
    if rec.n_samples > LONG_RECORD_SAMPLES:
        from bearingdiag._memory import limit_heap_growth

        # a long record's arrays would otherwise fragment the heap (~1.5x peak RSS); short
        # ones keep glibc's default, whose heap reuse is what lets two workers scale
        limit_heap_growth()
    meta = dict(rec.meta)
    prov = dict(meta.get("provenance") or {})
    bearing_name = p.bearing or meta.get("bearing")
    if not bearing_name:
        raise ConfigError(
            f"{task.file}: no bearing given (use --bearing, a manifest 'bearing' column, or a "
            "sidecar 'bearing' key)"
        )
    bearing = load_bearing(bearing_name)
    rpm_arg = None
    changed = False
    if p.rpm is not None:
        if task.sources.get("rpm") == "command line":
            rpm_arg = p.rpm
        else:  # from the manifest: say so in the result's rpm_source
            meta["rpm"] = p.rpm
            prov["rpm"] = "manifest"
            meta["rpm_source"] = "manifest"
            changed = True
    if p.asset is not None:
        meta["asset_id"] = p.asset
        prov["asset_id"] = "manifest"
        changed = True
    if changed:
        meta["provenance"] = prov
        rec = replace(rec, meta=meta)
    analyze = _resolve(task.analyzer)
    result = analyze(
        rec,
        bearing,
        rpm=rpm_arg,
        radial_load_n=p.radial_load_n,
        axial_load_n=p.axial_load_n,
        clearance_um=p.clearance_um,
        **dict(task.options),
    )
    json_text = result.to_json()
    doc = result.to_dict()
    html_text = None
    report_error = None
    if task.html:
        try:
            from bearingdiag.report.html import render_report

            up = "../" * task.stem.count("/")
            html_text = render_report(result, title=task.file, index_href=f"{up}index.html")
        except Exception as exc:  # the analysis stands; the report is what failed
            report_error = f"HTML report failed ({type(exc).__name__}: {_one_line(str(exc))})"
    return Row(
        **{**base, "asset": _asset(doc, meta)},
        **summary_fields(doc),
        json_text=json_text,
        html_text=html_text,
        report_error=report_error,
    )


def _asset(doc: dict[str, Any], meta: dict[str, Any]) -> str | None:
    a = (doc.get("source") or {}).get("asset_id") or meta.get("asset_id")
    return None if a is None else str(a)


def summary_fields(doc: dict[str, Any]) -> dict[str, Any]:
    """The summary columns of a ``bearingdiag.result/1`` document (missing keys → None).

    Parameters
    ----------
    doc : dict
        ``Result.to_dict()``.

    Returns
    -------
    dict
        ``fault``, ``confidence``, ``severity_class``, ``iso_zone``, ``margin_db``, ``rpm``,
        ``rpm_source``.
    """
    diag = doc.get("diagnosis") or {}
    sev = doc.get("severity") or {}
    iso = doc.get("iso10816") or {}
    op = doc.get("operating") or {}
    fault = diag.get("fault")
    margin = None
    if fault and fault != "none":
        margin = sev.get("margin_db")
        if margin is None:
            for e in doc.get("evidence") or []:
                if e.get("fault") == fault:
                    margin = e.get("margin_db")
    cls = sev.get("class")
    return {
        "fault": fault,
        "confidence": diag.get("confidence"),
        "severity_class": str(cls) if cls is not None else None,
        "iso_zone": None if iso.get("zone") is None else str(iso.get("zone")),
        "margin_db": margin,
        "rpm": op.get("rpm"),
        "rpm_source": op.get("rpm_source"),
    }


# --------------------------------------------------------------------------------------------
# planning


def plan(
    files: Sequence[str],
    *,
    missing: Sequence[str] = (),
    manifest: Manifest | None = None,
    given: Params | None = None,
    html: bool = True,
    analyzer: str = DEFAULT_ANALYZER,
    options: dict[str, Any] | None = None,
) -> list[Task]:
    """One :class:`Task` per recording, sorted by path, with command line over manifest.

    Parameters
    ----------
    files : sequence of str
        Recordings (from :func:`discover` and/or :meth:`Manifest.inputs`); duplicates dropped.
    missing : sequence of str
        Paths that do not exist (they become error rows).
    manifest : Manifest, optional
    given : Params, optional
        Command-line values.
    html : bool
        Render an HTML report per recording.
    analyzer : str
        ``"module:function"`` (default :data:`DEFAULT_ANALYZER`).
    options : dict, optional
        Keyword options for the analyzer.

    Returns
    -------
    list of Task
        Sorted by ``file``; ``stem`` is the path relative to the common folder of all inputs.
    """
    given = given or Params()
    entries: dict[str, bool] = {}
    seen_real: set[str] = set()
    for f in files:
        real = os.path.realpath(f)
        if real in seen_real:
            continue
        seen_real.add(real)
        entries.setdefault(os.path.normpath(f), False)
    for m in missing:
        entries.setdefault(os.path.normpath(m), True)
    if not entries:
        return []
    root = os.path.commonpath([os.path.dirname(_abs(f)) for f in entries])
    tasks = []
    opts = tuple(sorted((options or {}).items()))
    for f in sorted(entries):
        params, where = manifest.lookup(f) if manifest is not None else (Params(), {})
        sources = dict(where)
        sources.update(dict.fromkeys(given.given(), "command line"))
        stem = Path(os.path.relpath(_abs(f), root)).as_posix()
        tasks.append(
            Task(
                file=f,
                stem=stem,
                params=given.over(params),
                sources=sources,
                html=html,
                analyzer=analyzer,
                options=opts,
                missing=entries[f],
            )
        )
    return tasks


# --------------------------------------------------------------------------------------------
# execution


@dataclass
class Outcome:
    """The rows of a run, sorted by file, and whether it was interrupted.

    Attributes
    ----------
    rows : list of Row
        One per task (unfinished tasks of an interrupted run have ``error_kind="interrupted"``).
    interrupted : bool
    backend : str
        ``"in-process"``, ``"processes:N"`` or ``"dask:ADDRESS"``.
    wall_s : float
    """

    rows: list[Row]
    interrupted: bool = False
    backend: str = ""
    wall_s: float = 0.0


ProgressCallback = Callable[[Row, int, int], None]


def run(
    tasks: Sequence[Task],
    out_dir: str | os.PathLike[str] | None,
    *,
    jobs: int | None = None,
    scheduler: str | None = None,
    on_row: ProgressCallback | None = None,
    scheduler_timeout_s: float = 20.0,
    sink: Callable[[Row], None] | None = None,
) -> Outcome:
    """Run the tasks and write each recording's outputs to ``out_dir`` as it finishes.

    Parameters
    ----------
    tasks : sequence of Task
    out_dir : path or None
        Where ``STEM.json`` / ``STEM.html`` go (written atomically); None writes nothing.
    jobs : int, optional
        Local worker processes (default ``os.cpu_count()``); 1 runs in this process.
    scheduler : str, optional
        Address of a Dask ``distributed`` scheduler (``tcp://host:8786``); the workers need
        bearingdiag installed and the recordings at the same paths.
    on_row : callable, optional
        ``on_row(row, n_done, n_total)`` after each row (for progress display).
    scheduler_timeout_s : float
        How long to try to reach the scheduler.
    sink : callable, optional
        ``sink(row)`` in this process with the row's JSON text, after its outputs are written
        (the history store's one writer).

    Returns
    -------
    Outcome
        Rows sorted by file. On ``KeyboardInterrupt`` the workers are stopped, the finished
        outputs are kept and the unfinished tasks become ``interrupted`` rows.

    Raises
    ------
    ParameterError
        ``jobs`` < 1.
    ConfigError
        Dask is not installed, or the scheduler cannot be reached.
    """
    t0 = time.perf_counter()
    out = Path(out_dir) if out_dir is not None else None
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        remove_stale_temporaries(out)
    done: dict[int, Row] = {}
    total = len(tasks)

    def finish(i: int, row: Row) -> None:
        if out is not None:
            row = write_row_outputs(row, out)
        if sink is not None:
            sink(row)
        row = replace(row, json_text=None, html_text=None)
        done[i] = row
        if on_row is not None:
            on_row(row, len(done), total)

    interrupted = False
    if scheduler:
        backend = f"dask:{scheduler}"
        runner: Callable[..., None] = _run_dask
        arg: Any = (scheduler, scheduler_timeout_s)
    else:
        n = (os.cpu_count() or 1) if jobs is None else int(jobs)
        if n < 1:
            raise ParameterError(f"--jobs must be at least 1, got {jobs}")
        n = min(n, max(total, 1))
        backend = "in-process" if n == 1 else f"processes:{n}"
        runner = _run_serial if n == 1 else _run_pool
        arg = n
    try:
        runner(tasks, arg, finish)
    except KeyboardInterrupt:
        interrupted = True
    rows = [
        done.get(i)
        or Row(
            file=t.file,
            stem=t.stem,
            asset=t.params.asset,
            error=f"{t.file}: not analysed (batch interrupted)",
            error_kind="interrupted",
        )
        for i, t in enumerate(tasks)
    ]
    rows.sort(key=lambda r: r.file)
    return Outcome(
        rows=rows, interrupted=interrupted, backend=backend, wall_s=time.perf_counter() - t0
    )


def _run_serial(tasks: Sequence[Task], _n: int, finish: Callable[[int, Row], None]) -> None:
    for i, t in enumerate(tasks):
        finish(i, analyze_one(t))


def _worker_init() -> None:
    """Worker start-up: leave Ctrl-C to the parent; one thread per worker process."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
        os.environ.setdefault(var, "1")
    _exit_with_parent()


def _exit_with_parent() -> None:
    """End this worker when the parent dies (SIGKILL, OOM killer): a pool worker holds both
    ends of its task queue, so it would otherwise wait for work forever."""
    import multiprocessing
    import threading

    parent = multiprocessing.parent_process()
    if parent is None:
        return

    def watch() -> None:
        parent.join()
        os._exit(1)

    threading.Thread(target=watch, name="bearingdiag-parent-watch", daemon=True).start()


def _run_pool(tasks: Sequence[Task], n: int, finish: Callable[[int, Row], None]) -> None:
    """Run on ``n`` worker processes, surviving workers that die.

    A worker that dies (segfault, out-of-memory kill) breaks the whole pool: every unfinished
    task fails with ``BrokenProcessPool``. Tasks start in submission order, so the culprit is
    among the first ``n + 1`` unfinished ones; those are rerun one at a time on a single
    worker (each crash there names its task exactly), and the rest go back to ``n`` workers.
    """
    queue = list(range(len(tasks)))
    while queue:
        broken = _pool_round(tasks, queue, n, finish)
        suspects, queue = broken[: n + 1], broken[n + 1 :]
        while suspects:
            left = _pool_round(tasks, suspects, 1, finish)
            if left:
                crash = RuntimeError("the worker process died analysing it")
                finish(left[0], _crash_row(tasks[left[0]], crash))
            suspects = left[1:]


def _pool_round(
    tasks: Sequence[Task], indices: Sequence[int], n: int, finish: Callable[[int, Row], None]
) -> list[int]:
    """Run ``indices`` on a fresh pool; return those left unfinished by a broken pool, in order."""
    import multiprocessing as mp
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
    from concurrent.futures.process import BrokenProcessPool

    # spawn: workers start clean (no inherited threads or locks) on every platform
    ex = ProcessPoolExecutor(
        max_workers=max(1, min(n, len(indices))),
        mp_context=mp.get_context("spawn"),
        initializer=_worker_init,
    )
    broken: list[int] = []
    try:
        futs = {ex.submit(analyze_one, tasks[i]): i for i in indices}
        todo = set(futs)
        while todo:
            ready, todo = wait(todo, return_when=FIRST_COMPLETED)
            for f in sorted(ready, key=lambda f: futs[f]):
                i = futs.pop(f)  # drop the future: it holds the rendered report
                try:
                    row = f.result()
                except BrokenProcessPool:
                    broken.append(i)
                    continue
                except Exception as exc:  # pickling or worker-side failure outside the task
                    row = _crash_row(tasks[i], exc)
                finish(i, row)
    except BaseException:
        _stop_pool(ex)
        raise
    ex.shutdown(wait=True)
    return sorted(broken)


def _stop_pool(ex: Any) -> None:
    """Cancel queued tasks and terminate the workers now (do not wait for running ones)."""
    import contextlib

    # take the worker handles first: shutdown() forgets them
    procs = list((getattr(ex, "_processes", None) or {}).values())
    for proc in procs:
        with contextlib.suppress(Exception):
            proc.terminate()
    for proc in procs:
        with contextlib.suppress(Exception):
            proc.join(timeout=5)
    ex.shutdown(wait=True, cancel_futures=True)


def _crash_row(task: Task, exc: BaseException) -> Row:
    return Row(
        file=task.file,
        stem=task.stem,
        asset=task.params.asset,
        error=f"{task.file}: {_one_line(f'{type(exc).__name__}: {exc}')}",
        error_kind="internal",
    )


def _run_dask(
    tasks: Sequence[Task], target: tuple[str, float], finish: Callable[[int, Row], None]
) -> None:
    address, timeout_s = target
    try:
        from distributed import Client, as_completed
    except ImportError:
        raise ConfigError(
            "--scheduler needs Dask distributed: pip install 'bearingdiag[cluster]'"
        ) from None
    try:
        client = Client(address, timeout=timeout_s, set_as_default=False)
    except (OSError, TimeoutError) as exc:
        raise ConfigError(f"cannot reach the Dask scheduler at {address} ({exc})") from None
    futs: list[Any] = []
    try:
        futs = client.map(analyze_one, list(tasks), pure=False)
        index = {f.key: i for i, f in enumerate(futs)}
        for f in as_completed(futs, loop=client.loop):
            i = index[f.key]
            try:
                row = f.result()
            except Exception as exc:  # the worker died (KilledWorker) or the task could not run
                row = _crash_row(tasks[i], exc)
            finish(i, row)
            f.release()
    except BaseException:
        import contextlib

        with contextlib.suppress(Exception):
            client.cancel(futs)
        raise
    finally:
        import contextlib

        with contextlib.suppress(Exception):
            client.close(timeout=10)


# --------------------------------------------------------------------------------------------
# outputs


def write_row_outputs(row: Row, out_dir: str | os.PathLike[str]) -> Row:
    """Write a row's JSON and HTML (atomically) under ``out_dir``; return it with their paths.

    Parameters
    ----------
    row : Row
    out_dir : path

    Returns
    -------
    Row
        With ``json_path`` / ``html_path`` set (relative POSIX paths) for what was written.
    """
    from bearingdiag.io.write import atomic_path

    out = Path(out_dir)
    updates: dict[str, Any] = {}
    for attr, suffix in (("json_text", ".json"), ("html_text", ".html")):
        text = getattr(row, attr)
        if text is None:
            continue
        rel = row.stem + suffix
        target = out / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        with atomic_path(target) as tmp:
            tmp.write_text(text, encoding="utf-8", newline="\n")
        updates[attr.replace("_text", "_path")] = rel
    return replace(row, **updates) if updates else row


def remove_stale_temporaries(out_dir: str | os.PathLike[str]) -> list[Path]:
    """Delete temporary files a killed atomic write left in ``out_dir`` (``.NAME.XXXX.tmp``).

    Returns
    -------
    list of Path
        What was removed.
    """
    removed = []
    for root, _dirs, names in os.walk(out_dir):
        for n in names:
            if _STALE_TMP.match(n):
                p = Path(root) / n
                try:
                    p.unlink()
                    removed.append(p)
                except OSError:
                    pass
    return removed


def write_reports(
    outcome: Outcome,
    out_dir: str | os.PathLike[str],
    *,
    fail_on: str = "alarm",
    junit: str | os.PathLike[str] | None = None,
    html: bool = True,
) -> dict[str, Path]:
    """Write ``summary.csv``, ``index.html`` (if ``html``) and the JUnit file (if asked).

    Parameters
    ----------
    outcome : Outcome
    out_dir : path
    fail_on : {"watch", "warning", "alarm", "fault"}
    junit : path, optional
        A relative path is taken as given (from the current folder), like any other option.
    html : bool

    Returns
    -------
    dict
        ``"summary"``, ``"index"``, ``"junit"`` → the files written.
    """
    from bearingdiag.report.junit import write_junit
    from bearingdiag.report.summary import write_summary

    out = Path(out_dir)
    written = {"summary": write_summary(outcome.rows, out / "summary.csv")}
    if html:
        from bearingdiag.report.html import write_index

        written["index"] = write_index(
            outcome.rows, out / "index.html", fail_on=fail_on, interrupted=outcome.interrupted
        )
    if junit is not None:
        written["junit"] = write_junit(outcome.rows, junit, fail_on=fail_on)
    return written


def exit_code(rows: Sequence[Row], fail_on: str, interrupted: bool = False) -> int:
    """The batch's exit status.

    Returns
    -------
    int
        1 when any recording is at or above ``fail_on``; else 3 when any could not be analysed;
        else 0. (An interrupted run is reported by the caller, 130.)
    """
    from bearingdiag.report.summary import crosses

    if any(crosses(r, fail_on) for r in rows):
        return 1
    if any(r.error is not None and r.error_kind != "interrupted" for r in rows):
        return 3
    return 0
