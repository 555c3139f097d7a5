"""`bearingdiag analyze`: JSON contract and one-line errors with exit code 2."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import soundfile as sf
from synth import impulse_train

REPO = Path(__file__).resolve().parents[1]
SAMPLE = REPO / "sample_data"


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "bearingdiag", *args],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=REPO,
    )


def _wav(path: Path, x: np.ndarray, fs: float) -> Path:
    sf.write(path, x.astype(np.float32), int(fs), subtype="FLOAT")
    return path


def test_json_is_one_document_with_the_schema_keys():
    r = run("analyze", str(SAMPLE / "outer.wav"), "--json")
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert d["schema"] == "bearingdiag.result/2"
    assert d["diagnosis"]["fault"] == "outer"
    assert 0 <= d["diagnosis"]["confidence"] <= 1
    assert d["operating"]["rpm"] == pytest.approx(1797, rel=0.01)
    assert d["operating"]["rpm_source"].startswith("sidecar")
    for k in ("ftf_hz", "bpfo_hz", "bpfi_hz", "bsf_hz", "bdf_hz"):
        assert k in d["frequencies"]["classical"] and k in d["frequencies"]["corrected"]
    for k in ("center_hz", "bandwidth_hz", "level", "kurtosis"):
        assert k in d["band"]
    ev = {e["fault"]: e for e in d["evidence"]}
    assert set(ev) >= {"outer", "inner", "ball"}
    for e in ev.values():
        assert {"fault", "expected_hz", "found_hz", "margin_db", "detected"} <= set(e)
    assert ev["outer"]["detected"] and not ev["inner"]["detected"]
    assert isinstance(d["indicators"]["kurtosis"], float)
    assert isinstance(d["severity"], dict) and isinstance(d["warnings"], list)


def test_json_is_deterministic():
    a = run("analyze", str(SAMPLE / "inner.wav"), "--json").stdout
    b = run("analyze", str(SAMPLE / "inner.wav"), "--json").stdout
    assert a == b and json.loads(a)["diagnosis"]["fault"] == "inner"


def test_healthy_sample_is_none_and_table_renders():
    r = run("analyze", str(SAMPLE / "healthy.wav"))
    assert r.returncode == 0, r.stderr
    assert "no bearing fault" in r.stdout


def _fault_wav(tmp_path: Path, fs: float = 50_000.0, duration_s: float = 1.0) -> Path:
    x = impulse_train(107.36, fs, duration_s, f_res=min(12_000.0, 0.3 * fs), snr_db=0, seed=1)
    return _wav(tmp_path / "rec.wav", x, fs)


@pytest.mark.parametrize(
    ("case", "args", "needle"),
    [
        ("missing file", ["analyze", "{tmp}/nope.wav", "-b", "skf-6205"], "nope.wav"),
        ("unknown bearing", ["analyze", "{rec}", "-b", "no-such"], "unknown bearing"),
        ("rpm zero", ["analyze", "{rec}", "-b", "skf-6205", "--rpm", "0"], "rpm"),
        ("rpm negative", ["analyze", "{rec}", "-b", "skf-6205", "--rpm", "-5"], "rpm"),
        ("rpm absurd", ["analyze", "{rec}", "-b", "skf-6205", "--rpm", "1e7"], "rpm"),
        ("no bearing", ["analyze", "{rec}", "--rpm", "1797"], "bearing"),
        ("corrupt wav", ["analyze", "{corrupt}", "-b", "skf-6205", "--rpm", "1797"], "corrupt.wav"),
        ("fs too low", ["analyze", "{low}", "-b", "skf-6205", "--rpm", "1797"], "fs"),
        ("too short", ["analyze", "{short}", "-b", "skf-6205", "--rpm", "1797"], "too short"),
        ("rpm text", ["analyze", "{rec}", "-b", "skf-6205", "--rpm", "abc"], "--rpm"),
        ("unknown option", ["analyze", "{rec}", "--no-such-option"], "--no-such-option"),
        ("plot format", ["analyze", "{rec}", "--plot", "{tmp}/out.xyz"], "xyz"),
        ("plot folder", ["analyze", "{rec}", "--plot", "{tmp}/nodir/p.png"], "nodir"),
        ("html folder", ["analyze", "{rec}", "--html", "{tmp}/nodir/r.html"], "nodir"),
    ],
)  # fmt: skip
def test_bad_input_one_line_exit_2(tmp_path, case, args, needle):
    rec = _fault_wav(tmp_path)
    corrupt = tmp_path / "corrupt.wav"
    corrupt.write_bytes(rec.read_bytes()[:30])
    low_dir = tmp_path / "low"
    low_dir.mkdir()
    low = _wav(low_dir / "low.wav", np.random.default_rng(0).normal(size=4000), 1000.0)
    short_dir = tmp_path / "short"
    short_dir.mkdir()
    short = _wav(short_dir / "short.wav", np.random.default_rng(0).normal(size=4000), 50_000.0)
    fmt = {"tmp": tmp_path, "rec": rec, "corrupt": corrupt, "low": low, "short": short}
    r = run(*[a.format(**fmt) for a in args])
    assert r.returncode == 2, (case, r.stdout, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, lines
    assert needle in lines[0]
    assert "Traceback" not in r.stderr and r.stdout == ""
    assert "internal error" not in r.stderr and "╭" not in r.stderr  # no typer box, no "bug"


def test_speed_is_estimated_when_absent(tmp_path):
    # an impulse train has no shaft line: add 1x-5x shaft harmonics (unbalance and
    # misalignment, as on a real machine) so the tacholess estimate has a comb to find
    fs = 50_000.0
    t = np.arange(int(fs)) / fs
    shaft = sum(0.4 / h * np.sin(2 * np.pi * h * 30.0 * t + h) for h in range(1, 6))
    x = impulse_train(107.36 * 1800 / 1797, fs, 1.0, snr_db=0, seed=2) + shaft
    p = _wav(tmp_path / "x.wav", x, fs)
    r = run("analyze", str(p), "-b", "skf-6205", "--unit", "m/s^2", "--json")
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert d["operating"]["rpm_source"] == "estimated"
    assert d["operating"]["rpm_confidence"] >= 0.3  # only a confident estimate is used
    assert d["operating"]["rpm"] == pytest.approx(1800, rel=0.005)
    assert d["diagnosis"]["fault"] == "outer"


def test_simulate_default_duration_lets_analyze_test_the_cage(tmp_path):
    # 20 cage periods at 1797 rpm: FTF = 0.398 x 29.95 Hz = 11.93 Hz -> 1.68 s
    out = tmp_path / "sim.wav"
    s = run("simulate", "--fault", "outer", "--out", str(out))
    assert s.returncode == 0, s.stderr
    r = run("analyze", str(out), "--json")
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert d["source"]["duration_s"] >= 20 / 11.93
    assert not any("cage periods" in w for w in d["warnings"]), d["warnings"]
    assert "cage" in {e["fault"] for e in d["evidence"]}
