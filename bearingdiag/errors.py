"""Exception hierarchy of bearingdiag.

One root (:class:`BearingDiagError`) so callers can catch everything the library raises on
purpose; anything else escaping the library is a bug. The CLI turns these into one line on
stderr and exit code 2.
"""

from __future__ import annotations


class BearingDiagError(Exception):
    """Root of every error bearingdiag raises deliberately."""


class InputError(BearingDiagError):
    """A file could not be read or holds unusable data (names the file and the problem)."""


class ConfigError(BearingDiagError):
    """A configuration (bearing YAML, manifest, analysis YAML) is malformed or invalid."""


class ParameterError(BearingDiagError, ValueError):
    """A numeric or option value is out of its allowed range."""


class AnalysisError(BearingDiagError):
    """A recording cannot be analysed as asked (too short, fs too low for the band, ...)."""


def one_line(text: object) -> str:
    """An error message on one line: whitespace runs (newlines too) become one space."""
    return " ".join(str(text).split()) or "error"


__all__ = [
    "AnalysisError",
    "BearingDiagError",
    "ConfigError",
    "InputError",
    "ParameterError",
    "one_line",
]
