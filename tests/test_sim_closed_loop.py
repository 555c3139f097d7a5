"""Closed loop: what `simulate` puts in, `analyze` finds (issue 5 acceptance), incl. sample_data."""

from __future__ import annotations

from pathlib import Path

import pytest

# Our own pipeline: an import error must fail this module, never skip it.
from bearingdiag.diagnose import pipeline
from bearingdiag.io import read
from bearingdiag.io.recording import Recording
from bearingdiag.sim.run import simulate

SAMPLES = Path(__file__).resolve().parents[1] / "sample_data"


@pytest.mark.parametrize(
    ("name", "fault"),
    [("healthy", "none"), ("outer", "outer"), ("inner", "inner"), ("ball", "ball")],
)
def test_sample_recordings_are_diagnosed(name, fault):
    path = SAMPLES / f"{name}.wav"
    assert path.exists(), f"{path.name} is part of the repository (scripts/make_sample_data.py)"
    rec = read(path)
    assert rec.meta["rpm"] == 1797.0  # from the sidecar
    assert pipeline.analyze(rec, "skf-6205").fault == fault


@pytest.mark.parametrize("fault", ["outer", "inner", "ball"])
def test_fault_found_at_minus_10_db_snr(fault):
    # measured (benchmarks/bench_simulate.py --closed-loop, 2 s records, 3 seeds): OR correct
    # down to −10 dB full-band SNR, IR and ball down to −12 dB; here 1 s at −10 dB.
    r = simulate("skf-6205", 1797, fault, duration_s=1.0, seed=11, snr_db=-10.0)
    rec = Recording(r.x, r.fs, unit=r.unit, source=f"sim-{fault}")
    assert pipeline.analyze(rec, "skf-6205", rpm=1797.0).fault == fault
