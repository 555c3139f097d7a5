"""bearingdiag: rolling-element bearing diagnostics from accelerometer recordings.

Public API: :func:`read`, :func:`bearing`, :func:`characteristic_frequencies`,
:func:`analyze`, :func:`simulate`. Everything else is importable but not advertised.
Heavy modules load on first use, so ``import bearingdiag`` is cheap.
"""

from __future__ import annotations

from typing import Any

from bearingdiag._version import __version__

_LAZY = {
    "read": ("bearingdiag.io", "read"),
    "characteristic_frequencies": ("bearingdiag.bearing.kinematics", "characteristic_frequencies"),
    "analyze": ("bearingdiag.diagnose.pipeline", "analyze"),
    "simulate": ("bearingdiag.sim.run", "simulate"),
}

__all__ = ["__version__", "bearing", *_LAZY]


def __dir__() -> list[str]:
    return sorted(__all__)


def __getattr__(name: str) -> Any:
    if name == "bearing":  # the callable subpackage: bearingdiag.bearing("skf-6205")
        import importlib

        return importlib.import_module("bearingdiag.bearing")
    if name in _LAZY:
        import importlib

        module, attr = _LAZY[name]
        return getattr(importlib.import_module(module), attr)
    raise AttributeError(f"module 'bearingdiag' has no attribute {name!r}")
