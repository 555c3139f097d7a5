"""A series further from its family's prediction than a ±2 % cage slip moves it (plus the
speed's uncertainty and the guard bins at the highest harmonic pooled) is not that family's,
for every family, not only the inner race (joint_evidence._joint_evidence; methods.md §6
"Where the kinematics allow it"; physics.md §2.6: the slip moves BPFO, 2·BSF and FTF by −s).

The case that showed it: on a short part of an outer-race record, the outer race's shaft
sideband BPFO + f_r (4.585 shaft orders for the SKF 6205) lies 2.7 % below 2·BSF (4.7135):
outside the slip, but inside the ±2 % + 2 guard bins window of a 2-s record (0.5 Hz bins),
and never inside that of the 10-s record (0.1 Hz bins). The window's width in bins depends
on the record length; the slip a rolling element can show does not.
"""

from __future__ import annotations

import pytest

from bearingdiag.bearing.geometry import bearing_from_sidecar
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.io import Recording, read


def _segment(rec: Recording, t0_s: float, t1_s: float) -> Recording:
    a, b = int(t0_s * rec.fs), int(t1_s * rec.fs)
    return Recording(x=rec.x[a:b], fs=rec.fs, unit=rec.unit, channel=rec.channel,
                     source=rec.source, meta=dict(rec.meta))  # fmt: skip


@pytest.mark.realdata
def test_outer_race_sideband_is_not_a_ball_series_on_a_two_second_segment(real_data_dir):
    # CWRU 258: 0.021" outer-race fault at 12:00, Smith & Randall Y2 (the whole record is
    # "outer" at 1.00). Its first 2 s were called "ball" at 1.00 from a series at 137.5 Hz =
    # BPFO (107.5) + f_r (29.9), 2.6 % below 2·BSF (141.1 Hz), at a speed the shaft comb fixed.
    wav = real_data_dir / "cwru_258_de.wav"
    rec = read(wav)
    res = analyze(_segment(rec, 0.0, 2.0), bearing_from_sidecar(rec.meta["bearing"], "cwru_258"))
    assert res.operating.rpm_refined
    assert res.diagnosis.fault == "outer"
    ball = next(e for e in res.evidence if e.fault == "ball")
    bpfo = next(e for e in res.evidence if e.fault == "outer").found_hz
    shaft = res.operating.rpm / 60.0
    # the line the ball window catches is the outer race's shaft sideband, and is refused
    assert ball.found_hz == pytest.approx(bpfo + shaft, abs=1.0)
    assert not ball.detected
    assert any("cage slip" in n and "moves this family" in n for n in ball.notes)


@pytest.mark.realdata
def test_whole_outer_race_record_is_unchanged(real_data_dir):
    # the 10-s record's 0.1 Hz bins never let BPFO + f_r into the ball window
    wav = real_data_dir / "cwru_258_de.wav"
    rec = read(wav)
    res = analyze(rec, bearing_from_sidecar(rec.meta["bearing"], "cwru_258"))
    assert res.diagnosis.fault == "outer" and res.diagnosis.confidence >= 0.9
