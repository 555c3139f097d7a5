"""Result documents for the history tests, shaped like ``Result.to_dict()``, with known values."""

from __future__ import annotations

import hashlib
from typing import Any

from bearingdiag.history.records import AnalysisRecord, record_from_result


def result_doc(
    *,
    rms_m_s2: float = 0.5,
    env_kurtosis: float = 3.0,
    margins_db: dict[str, float] | None = None,
    fault: str = "none",
    rpm: float = 1500.0,
    load_n: float = 1000.0,
    severity_class: str = "good",
) -> dict[str, Any]:
    """A minimal result document (the recording in g; amplitudes in m/s², as the pipeline
    computes them)."""
    m = {"outer": 5.0, "inner": 5.0, "ball": 5.0, "cage": 5.0, **(margins_db or {})}
    return {
        "schema": "bearingdiag.result/1",
        "version": "0.1.0",
        "source": {"file": "x.wav", "unit": "g", "fs_hz": 25600.0, "asset_id": None},
        "operating": {"rpm": rpm, "radial_load_n": load_n, "axial_load_n": 0.0},
        "band": {"kurtosis": env_kurtosis},
        "diagnosis": {"fault": fault, "confidence": 0.9},
        "evidence": [
            {
                "fault": f,
                "expected_hz": 100.0,
                "found_hz": None,
                "margin_db": v,
                "p_value": 0.5,
                "detected": f == fault,
                "score_db": 0.0,
                "harmonics": [{"amplitude": 1e-3}, {"amplitude": 2e-3}],
            }
            for f, v in m.items()
        ],
        "indicators": {"rms": rms_m_s2, "peak": 4 * rms_m_s2, "kurtosis": 3.0, "crest_factor": 4.0},
        "iso10816": {"v_rms_mm_s": 10 * rms_m_s2, "zone": "A"},
        "severity": {"class": severity_class, "compensated": None},
        "warnings": [],
    }


def record(
    i: int, *, asset: str = "axle-1", point: str = "left", day0: int = 0, **kw: Any
) -> AnalysisRecord:
    """Record ``i`` of a series: one per hour from 2026-01-01 (+ ``day0`` days)."""
    from datetime import UTC, datetime, timedelta

    from bearingdiag.history.records import utc_text

    t = datetime(2026, 1, 1, tzinfo=UTC) + timedelta(days=day0, hours=i)
    return record_from_result(
        result_doc(**kw),
        asset=asset,
        point=point,
        recorded_at_utc=utc_text(t),
        recorded_at_source="sidecar",
        file=f"{asset}/{point}/{i}.wav",
        content_sha256=hashlib.sha256(f"{asset}/{point}/{i}/{day0}".encode()).hexdigest(),
        settings={"bearing": "skf-6205"},
    )
