"""Import a script of ``benchmarks/`` by name in a test (the folder is not a package)."""

from __future__ import annotations

import importlib
import sys
from pathlib import Path
from types import ModuleType

BENCH = Path(__file__).resolve().parents[1] / "benchmarks"


def load(name: str) -> ModuleType:
    """The module ``benchmarks/<name>.py`` (its folder on ``sys.path`` only while importing,
    so its sibling imports such as ``_common`` resolve)."""
    sys.path.insert(0, str(BENCH))
    try:
        return importlib.import_module(name)
    finally:
        sys.path.remove(str(BENCH))
