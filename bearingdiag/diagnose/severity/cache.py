"""On-disk cache of simulated transmission quantities G (physics.md §5.3 (a)).

Entries are JSON files keyed by a SHA-256 of every input (bearing geometry, speed, loads,
clearance, defect, simulator preset and parameters, the simulator's model version
``bearingdiag.sim.params.MODEL_VERSION`` and the G computation's ``G_MODEL_VERSION``), each
with a checksum of its own content: a corrupt entry is detected, removed and recomputed,
never trusted. The key is semantic: editing a comment of the simulator or releasing a new
package version keeps every entry; a change of the model bumps its version.

The entries a plain analysis of the bundled sample recordings needs ship with the package
(:data:`SHIPPED_DIR`, made by ``python scripts/make_gcache.py``): they are read after the
user's folder, never written, so a fresh machine runs no simulation for them.
"""

from __future__ import annotations

import contextlib
import copy
import hashlib
import json
import math
import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

#: Environment variable naming the cache folder (default ``~/.cache/bearingdiag``).
CACHE_ENV = "BEARINGDIAG_CACHE"
#: Format tag of an entry; bump when the entry layout changes.
ENTRY_FORMAT = "bearingdiag.gcache/1"
#: Sub-folder holding the transmission-factor entries.
SUBDIR = "transmission"
#: Entries shipped with the package (read-only; ``scripts/make_gcache.py`` makes them).
SHIPPED_DIR = Path(__file__).resolve().parent / "shipped"
#: Set to ``0`` to ignore the shipped entries (``scripts/make_gcache.py``, cold-cache tests).
SHIPPED_ENV = "BEARINGDIAG_CACHE_SHIPPED"


def cache_dir() -> Path:
    """The cache folder: ``$BEARINGDIAG_CACHE`` if set, else ``~/.cache/bearingdiag``.

    ``$XDG_CACHE_HOME/bearingdiag`` is used when ``XDG_CACHE_HOME`` is set and the
    bearingdiag variable is not.
    """
    env = os.environ.get(CACHE_ENV)
    if env:
        return Path(env).expanduser()
    xdg = os.environ.get("XDG_CACHE_HOME")
    if xdg:
        return Path(xdg).expanduser() / "bearingdiag"
    return Path.home() / ".cache" / "bearingdiag"


def _canonical(obj: Any) -> str:
    """Deterministic JSON text (sorted keys, floats by repr) used for keys and checksums."""

    def fix(v: Any) -> Any:
        if isinstance(v, dict):
            return {str(k): fix(x) for k, x in v.items()}
        if isinstance(v, list | tuple):
            return [fix(x) for x in v]
        if hasattr(v, "item") and not isinstance(v, str | bytes):  # numpy scalar
            v = v.item()
        if isinstance(v, float) and not math.isfinite(v):
            return repr(v)
        return v

    return json.dumps(fix(obj), sort_keys=True, separators=(",", ":"), allow_nan=False)


def make_key(inputs: dict[str, Any]) -> str:
    """Cache key: SHA-256 of the canonical JSON of ``inputs``."""
    return hashlib.sha256(_canonical(inputs).encode()).hexdigest()


def _checksum(key: str, inputs: dict[str, Any], value: dict[str, Any]) -> str:
    body = {"format": ENTRY_FORMAT, "key": key, "inputs": inputs, "value": value}
    return hashlib.sha256(_canonical(body).encode()).hexdigest()


@dataclass
class CacheStats:
    """Counters of one process (tests and the closing note read them)."""

    hits: int = 0
    #: hits found among the shipped entries (counted in ``hits`` too)
    shipped_hits: int = 0
    misses: int = 0
    corrupt: int = 0
    writes: int = 0
    write_errors: int = 0

    def as_dict(self) -> dict[str, int]:
        """Plain mapping."""
        return dict(self.__dict__)


STATS = CacheStats()


@dataclass
class CacheCounters:
    """What one transmission-factor computation did (run facts, kept out of the result)."""

    hits: int = 0
    misses: int = 0
    corrupt: int = 0
    simulations: int = 0
    folder: str | None = None
    elapsed_s: float = 0.0

    def as_dict(self) -> dict[str, Any]:
        """Plain mapping (``runtime["cache"]`` of :func:`assess`)."""
        return dict(self.__dict__)


class GCache:
    """A folder of checksummed JSON entries.

    Parameters
    ----------
    root : path, optional
        Cache folder; default :func:`cache_dir`.
    enabled : bool
        ``False`` turns every lookup into a miss and writes nothing.
    shipped : bool, optional
        Look an entry absent from ``root`` up among the package's shipped entries
        (:data:`SHIPPED_DIR`); default True unless ``$BEARINGDIAG_CACHE_SHIPPED`` is ``0``.
    """

    def __init__(
        self,
        root: str | Path | None = None,
        *,
        enabled: bool = True,
        shipped: bool | None = None,
    ) -> None:
        self.root = Path(root) if root is not None else cache_dir()
        self.enabled = enabled
        if shipped is None:
            shipped = os.environ.get(SHIPPED_ENV, "1").strip() != "0"
        self.shipped = shipped

    @property
    def folder(self) -> Path:
        """Where the transmission entries live."""
        return self.root / SUBDIR

    def path(self, key: str) -> Path:
        """The file of one entry."""
        return self.folder / f"{key}.json"

    def get(self, key: str, inputs: dict[str, Any]) -> tuple[dict[str, Any] | None, str]:
        """Look an entry up.

        Returns
        -------
        value : dict or None
            The stored value, or ``None`` on a miss or a corrupt entry.
        status : {"hit", "miss", "corrupt", "disabled"}
            A corrupt entry (unparsable, wrong checksum, key or inputs) is deleted.
        """
        if not self.enabled:
            return None, "disabled"
        p = self.path(key)
        try:
            value = _load(p, key, inputs)
        except OSError:  # absent or unreadable: a shipped entry, else a miss
            value = self._shipped(key, inputs)
            if value is None:
                STATS.misses += 1
                return None, "miss"
            STATS.hits += 1
            STATS.shipped_hits += 1
            return value, "hit"
        if value is None:
            STATS.corrupt += 1
            with contextlib.suppress(OSError):
                p.unlink()
            return None, "corrupt"
        STATS.hits += 1
        return value, "hit"

    def _shipped(self, key: str, inputs: dict[str, Any]) -> dict[str, Any] | None:
        """The shipped entry of ``key`` if there is a valid one (never deleted or written)."""
        if not self.shipped:
            return None
        try:
            return _load(SHIPPED_DIR / f"{key}.json", key, inputs)
        except OSError:
            return None

    def put(self, key: str, inputs: dict[str, Any], value: dict[str, Any]) -> bool:
        """Store an entry atomically (``io.write.atomic_path``); ``False`` if it could not."""
        if not self.enabled:
            return False
        doc = {
            "format": ENTRY_FORMAT,
            "key": key,
            "inputs": json.loads(_canonical(inputs)),
            "value": json.loads(_canonical(value)),
        }
        doc["checksum"] = _checksum(key, doc["inputs"], doc["value"])
        from bearingdiag.io.write import atomic_path

        try:
            self.folder.mkdir(parents=True, exist_ok=True)
            with atomic_path(self.path(key)) as tmp, open(tmp, "w", encoding="utf-8") as fh:
                json.dump(doc, fh, indent=1, sort_keys=True)
        except OSError:
            STATS.write_errors += 1
            return False
        STATS.writes += 1
        return True

    def entries(self) -> list[Path]:
        """The entry files present."""
        if not self.folder.is_dir():
            return []
        return sorted(self.folder.glob("*.json"))


#: entries this process has verified: file → ((mtime in ns, size, inode), value). Process-wide
#: and shared by threads without a lock: under the GIL each dict get/set/clear is atomic, and the
#: race it leaves is two threads verifying the same file and storing the same value. Bounded by
#: emptying it when full (a forgotten entry is only verified again from its file).
_VERIFIED: dict[str, tuple[tuple[int, int, int], dict[str, Any]]] = {}
_VERIFIED_MAX = 1024
#: an entry is remembered as verified only when its file is older than this (ns): a later
#: write then gives it a later modification time, whatever the clock's granularity
_SETTLED_NS = 2_000_000_000


def _load(p: Path, key: str, inputs: dict[str, Any]) -> dict[str, Any] | None:
    """The value of the entry file ``p`` (a copy), or None when it is corrupt
    (:func:`_valid_value`); OSError when it cannot be read.

    A file this process verified before and that has not changed since (same modification
    time, size and inode) is not parsed and checked again: ~1 ms of JSON and SHA-256 per
    lookup, three lookups per analysis (issue 16)."""
    st = os.stat(p)
    sig = (st.st_mtime_ns, st.st_size, st.st_ino)
    seen = _VERIFIED.get(str(p))
    if seen is not None and seen[0] == sig:
        return copy.deepcopy(seen[1])
    value = _valid_value(p.read_bytes(), key, inputs)
    if value is not None and time.time_ns() - st.st_mtime_ns > _SETTLED_NS:
        if len(_VERIFIED) >= _VERIFIED_MAX:
            _VERIFIED.clear()
        _VERIFIED[str(p)] = (sig, copy.deepcopy(value))
    return value


def _valid_value(data: bytes, key: str, inputs: dict[str, Any]) -> dict[str, Any] | None:
    """The value of an entry's bytes, or None when the entry is corrupt (unparsable, wrong
    format, key, inputs or checksum)."""
    try:
        doc = json.loads(data.decode("utf-8"))
        ok = (
            isinstance(doc, dict)
            and doc.get("format") == ENTRY_FORMAT
            and doc.get("key") == key
            and isinstance(doc.get("value"), dict)
            and _canonical(doc.get("inputs")) == _canonical(inputs)
            and doc.get("checksum") == _checksum(key, doc["inputs"], doc["value"])
        )
    except (ValueError, TypeError, KeyError, UnicodeDecodeError):
        ok = False
    return doc["value"] if ok else None


def clear_cache(root: str | Path | None = None) -> int:
    """Delete every cached transmission entry; returns how many files were removed.

    Parameters
    ----------
    root : path, optional
        Cache folder; default :func:`cache_dir` (``$BEARINGDIAG_CACHE`` or
        ``~/.cache/bearingdiag``).
    """
    c = GCache(root)
    n = 0
    if not c.folder.is_dir():
        return 0
    # entries, and temporaries a killed writer left (io.write.atomic_path: ".<name>.*.tmp")
    for p in list(c.folder.glob("*.json")) + list(c.folder.glob(".*.tmp")):
        try:
            p.unlink()
            n += 1
        except OSError:
            pass
    return n


__all__ = [
    "CACHE_ENV",
    "SHIPPED_DIR",
    "SHIPPED_ENV",
    "STATS",
    "CacheCounters",
    "CacheStats",
    "GCache",
    "cache_dir",
    "clear_cache",
    "make_key",
]
