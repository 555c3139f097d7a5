"""Batch analysis: many recordings → per-file JSON/HTML, summary.csv, JUnit XML, index.html.

Rooms: :mod:`~bearingdiag.batch.discover` (files, folders, globs → recordings),
:mod:`~bearingdiag.batch.manifest` (CSV/YAML manifests), :mod:`~bearingdiag.batch.task` (one
task per recording; the worker function), :mod:`~bearingdiag.batch.backends` (in-process,
local process pool, Dask), :mod:`~bearingdiag.batch.outputs` (atomic per-file outputs and the
summary files) and :mod:`~bearingdiag.batch.exitcodes`.

Where each operating value comes from is decided by one function for ``analyze`` and
``batch`` alike, :func:`bearingdiag.diagnose.context.resolve_context`; highest first: the
command line, the manifest, the recording's sidecar, the file itself, the signal (speed).
"""

from __future__ import annotations

from bearingdiag.batch.backends import Outcome, ProgressCallback, run
from bearingdiag.batch.discover import KNOWN_SUFFIXES, Discovery, discover, is_recording
from bearingdiag.batch.exitcodes import exit_code
from bearingdiag.batch.manifest import (
    MANIFEST_KEYS,
    Manifest,
    ManifestEntry,
    Params,
    load_manifest,
)
from bearingdiag.batch.outputs import remove_stale_temporaries, write_reports, write_row_outputs
from bearingdiag.batch.task import (
    LONG_RECORD_SAMPLES,
    Row,
    Task,
    analyze_one,
    plan,
    summary_fields,
)

__all__ = [
    "KNOWN_SUFFIXES",
    "LONG_RECORD_SAMPLES",
    "MANIFEST_KEYS",
    "Discovery",
    "Manifest",
    "ManifestEntry",
    "Outcome",
    "Params",
    "ProgressCallback",
    "Row",
    "Task",
    "analyze_one",
    "discover",
    "exit_code",
    "is_recording",
    "load_manifest",
    "plan",
    "remove_stale_temporaries",
    "run",
    "summary_fields",
    "write_reports",
    "write_row_outputs",
]
