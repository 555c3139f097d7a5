"""Smoke tests of the validation scripts (benchmarks/accuracy_real.py, accuracy_sim.py,
detectability.py).

They run the scripts as a user would (a subprocess from the repository root) on a tiny subset
and check that the JSON they write is sane; the numbers themselves are what the scripts report,
not what these tests assert. The real-data part skips when ../shared/data/real is absent.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import benchmod
import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
BENCH = ROOT / "benchmarks"
# What a method may conclude; "error" (a crash the scripts record) is not a verdict.
VERDICTS = {"none", "outer", "inner", "ball", "cage"}


def _no_crash(doc: dict, where: str) -> None:
    for m in ("tool", "baseline"):
        assert doc[m]["verdict"] in VERDICTS, (
            where,
            m,
            doc[m].get("error"),
            doc[m].get("traceback"),
        )


def _run(args: list[str], timeout: float = 120) -> subprocess.CompletedProcess:
    res = subprocess.run(
        [sys.executable, *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=timeout,
    )
    assert res.returncode == 0, (
        f"exit {res.returncode}\nstdout:\n{res.stdout}\nstderr:\n{res.stderr}"
    )
    return res


def test_baseline_finds_an_outer_race_fault_and_stays_quiet_on_noise():
    bl = benchmod.load("baseline")
    fs, dur = 20000.0, 4.0
    t = np.arange(int(fs * dur)) / fs
    rng = np.random.default_rng(1)
    freqs = {"shaft_hz": 29.95, "ftf_hz": 11.93, "bpfo_hz": 107.36, "bpfi_hz": 162.19}
    freqs["bdf_hz"] = 141.17
    # impulses at BPFO exciting a 5 kHz resonance, in white noise
    x = 0.3 * rng.standard_normal(t.size)
    for t0 in np.arange(0.0, dur, 1 / freqs["bpfo_hz"]):
        i = int(t0 * fs)
        n = min(200, t.size - i)
        x[i : i + n] += np.exp(-np.arange(n) / 20) * np.sin(2 * np.pi * 5000 * np.arange(n) / fs)
    res = bl.baseline_diagnose(x, fs, freqs)
    assert res.fault == "outer"
    assert res.band_hz == (0.0, fs / 2)
    ev = res.family("outer")
    assert ev is not None and ev.found_hz == pytest.approx(107.36, rel=0.01)
    assert bl.baseline_diagnose(rng.standard_normal(t.size), fs, freqs).fault == "none"


@pytest.mark.realdata
def test_accuracy_real_on_two_files(real_data_dir, tmp_path):
    out = tmp_path / "real.json"
    res = _run(
        [
            str(BENCH / "accuracy_real.py"),
            "--data",
            str(real_data_dir),
            "--ids",
            "cwru_130_de",
            "cwru_097_de",
            "--out",
            str(out),
        ]
    )
    assert "## Summary" in res.stdout and "baseline" in res.stdout
    doc = json.loads(out.read_text())
    assert doc["schema"] == "bearingdiag.validation.real/1"
    assert {f["id"] for f in doc["files"]} == {"cwru_130_de", "cwru_097_de"}
    for f in doc["files"]:
        assert f["truth"] in {"none", "outer", "inner", "ball"}
        _no_crash(f, f["id"])
        for m in ("tool", "baseline"):
            assert f[m]["correct"] is (f[m]["verdict"] == f["truth"])
    by_id = {f["id"]: f for f in doc["files"]}
    assert by_id["cwru_130_de"]["dataset"] == "CWRU 12k DE"
    assert by_id["cwru_130_de"]["grade"] == "Y1"
    assert by_id["cwru_097_de"]["dataset"] == "CWRU 48k DE"
    # Truths: 130 is a Smith & Randall Y1 outer-race record (textbook signature: every
    # standard method diagnoses it); 097 is the CWRU healthy baseline (no alarm allowed).
    assert by_id["cwru_130_de"]["tool"]["verdict"] == "outer"
    assert by_id["cwru_097_de"]["tool"]["verdict"] == "none"
    s = doc["summary"]["all records"]["tool"]
    assert s["n"] == 2 and s["healthy"] == 1 and s["errors"] == 0
    assert s["correct"] == 2 and s["false_alarms"] == 0
    # the found BPFO lies within rolling slip (1–2 %) of the kinematic prediction
    assert s["rel_err_classical_median"] < 0.02


@pytest.mark.realdata
def test_accuracy_real_limit(real_data_dir, tmp_path):
    out = tmp_path / "real.json"
    _run(
        [
            str(BENCH / "accuracy_real.py"),
            "--data",
            str(real_data_dir),
            "--limit",
            "2",
            "--out",
            str(out),
        ]
    )
    files = json.loads(out.read_text())["files"]
    assert len(files) == 2
    for f in files:
        _no_crash(f, f["id"])


@pytest.mark.slow
def test_accuracy_sim_quick_two_cases(tmp_path):
    out = tmp_path / "sim.json"
    res = _run(
        [
            str(BENCH / "accuracy_sim.py"),
            "--quick",
            "--faults",
            "outer",
            "--limit",
            "1",
            "--snr",
            "0",
            "--duration",
            "0.5",
            "--jobs",
            "1",
            "--groups",
            "--out",
            str(out),
        ]
    )
    assert "falls below 90" in res.stdout
    doc = json.loads(out.read_text())
    assert doc["schema"] == "bearingdiag.validation.sim/1"
    assert [c["fault"] for c in doc["cases"]] == ["outer", "none"]
    for c in doc["cases"]:
        assert "sim_error" not in c, c.get("traceback")
        _no_crash(c, c["fault"])
    # the simulator's truth: an outer-race defect at 0 dB full-band SNR is found, the
    # healthy twin raises no alarm (closed loop: the tool is correct down to -10 dB)
    assert [c["tool"]["verdict"] for c in doc["cases"]] == ["outer", "none"]
    assert set(doc["summary"]["per_snr"]["tool"]["0.0"]) == {"outer", "inner", "ball", "none"}


@pytest.mark.slow
def test_accuracy_sim_gear_group(tmp_path):
    """The gear-mesh group (a 27-tooth mesh with shaft-order sidebands, 6 dB above the
    bearing signal): an outer-race defect at 0 dB is still found and its healthy twin stays
    silent (the simulator's truth)."""
    out = tmp_path / "sim.json"
    _run(
        [
            str(BENCH / "accuracy_sim.py"),
            "--quick",
            "--groups-only",
            "--groups",
            "gear",
            "--faults",
            "outer",
            "--limit",
            "1",
            "--jobs",
            "1",
            "--out",
            str(out),
        ]
    )
    doc = json.loads(out.read_text())
    cases = doc["cases"]
    assert [(c["group"], c["fault"], c["snr_db"]) for c in cases] == [
        ("gear", "outer", 0.0),
        ("gear", "none", 0.0),
    ]
    for c in cases:
        assert "sim_error" not in c, c.get("traceback")
        _no_crash(c, c["fault"])
    assert [c["tool"]["verdict"] for c in cases] == ["outer", "none"]


def _detectability():
    return benchmod.load("detectability")


def test_impact_phase_test_locks_onto_the_impact_rate_only():
    from types import SimpleNamespace

    det = _detectability()
    fs, dur, f_imp = 20000.0, 2.0, 107.36
    rng = np.random.default_rng(3)
    x = 0.05 * rng.standard_normal(int(fs * dur))
    n = np.arange(100)
    ring = np.exp(-n / 15) * np.sin(2 * np.pi * 6000 * n / fs)
    for t0 in np.arange(0.01, dur - 0.01, 1 / f_imp):
        i = int(t0 * fs)
        x[i : i + n.size] += ring
    rec = SimpleNamespace(x=x, fs=fs)
    out = det.impact_timing(rec, (5000.0, 7000.0), {"impacts": f_imp, "other": 141.17}, 10.0)
    assert out["events"] == pytest.approx(dur * f_imp, abs=3)
    _, p_imp = out["tests"]["impacts"]
    z_other, _ = out["tests"]["other"]
    assert p_imp < 1e-6 and z_other < 10


@pytest.mark.realdata
def test_band_scan_finds_a_known_outer_race_fault(real_data_dir):
    det = _detectability()
    rows = [r for r in det.read_index(real_data_dir) if r["id"] == "cwru_130_de"]
    [(_, rec, b)] = det.load(real_data_dir, rows)
    _, default = det.pfa_sweep([(rows[0], rec, b)], [1e-3])
    scan = det.band_scan(rec, default["cwru_130_de"], "outer")
    assert scan["cells"] == 126 and len(scan["passed"]) >= 10
    assert scan["margins_db"][0] > scan["threshold_db"]


def test_benchmark_options_reach_a_nested_detection_field(capsys):
    """``--opt detection.joint.FIELD=…`` sets that field of the analysis (it was refused: the
    benchmark built ``DetectionConfig(**flat)``, which has no dotted names), and a bad value is
    the library's one-line configuration error."""
    sim = benchmod.load("accuracy_sim")
    opts = sim.parse_options(
        ["detection.joint.sideband_bound_amplitude=true", "detection.p_fa=0.02", "nlevel=5"]
    )
    det = opts["detection"]
    assert det.joint.sideband_bound_amplitude is True and det.p_fa == 0.02 and opts["nlevel"] == 5
    assert det.joint.beta_max == type(det.joint)().beta_max  # unset fields keep their defaults
    for bad, needle in (
        ("detection.joint.no_such_field=1", "detection.joint.no_such_field: unknown key"),
        ("detection.p_fa", "expected KEY=VALUE"),
    ):
        with pytest.raises(SystemExit) as ei:
            sim.parse_options([bad])
        assert ei.value.code == 2  # bad input: exit code 2 ...
        err = capsys.readouterr().err
        assert needle in err and err.count("\n") == 1  # ... and one line naming the problem
