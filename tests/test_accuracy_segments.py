"""benchmarks/accuracy_segments.py: the cut of a record into segments and a run as a user makes
it (a subprocess from the repository root) on one real record; the real-data part skips when
../shared/data/real is absent."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import benchmod
import pytest

ROOT = Path(__file__).resolve().parents[1]
BENCH = ROOT / "benchmarks"


def _segments():
    return benchmod.load("accuracy_segments")


def test_segment_bounds_halves_fixed_lengths_and_short_records():
    seg = _segments()
    b, note = seg.segment_bounds(10_001, 1000.0, None)
    assert b == [(0, 5000), (5000, 10000)] and note == "halves"
    # 10.1 s in 2-s segments: five full ones, non-overlapping, the remainder dropped
    b, _ = seg.segment_bounds(10_100, 1000.0, 2.0)
    assert b == [(i * 2000, (i + 1) * 2000) for i in range(5)]
    # a 3-s record is shorter than two 2-s segments: used whole, and said so
    b, note = seg.segment_bounds(3000, 1000.0, 2.0)
    assert b == [(0, 3000)] and note.startswith("used whole")


def test_sub_recording_keeps_the_metadata_and_offsets_the_stated_speed():
    import numpy as np

    from bearingdiag.io import Recording

    seg = _segments()
    rec = Recording(x=np.arange(100.0), fs=10.0, unit="g", meta={"rpm": 1800.0})
    sub = seg.sub_recording(rec, 20, 60, 1.02)
    assert sub.n_samples == 40 and sub.x[0] == 20.0 and sub.unit == "g"
    assert sub.meta["rpm"] == pytest.approx(1836.0)
    assert rec.meta["rpm"] == 1800.0  # the original is untouched


@pytest.mark.realdata
def test_accuracy_segments_halves_of_a_textbook_outer_race_record(real_data_dir, tmp_path):
    out = tmp_path / "seg.json"
    cmd = [str(BENCH / "accuracy_segments.py"), "--data", str(real_data_dir)]
    cmd += ["--ids", "cwru_130_de", "--jobs", "1", "--out", str(out)]
    res = subprocess.run(
        [sys.executable, *cmd], cwd=ROOT, capture_output=True, text=True, timeout=120
    )
    assert res.returncode == 0, res.stderr
    doc = json.loads(out.read_text())
    (f,) = doc["files"]
    assert [u["label"] for u in f["units"]] == ["0.00–5.08 s", "5.08–10.17 s"]
    # CWRU 130 is a Smith & Randall Y1 outer-race record: each 5-s half still holds ~540
    # BPFO periods of a textbook signature, so each half is called outer like the whole.
    for u in [f["whole"], *f["units"]]:
        assert u["tool"]["verdict"] == "outer", u["label"]
    s = doc["summary"]["all records"]["segments"]["tool"]
    assert s["n"] == 2 and s["found"] == 2 and s["false_alarms"] == 0
    assert "records whose units disagree" in res.stdout
    assert "every unit gives the whole record's verdict: tool 1/1" in res.stdout
