"""Hostile input through the CLI: one line naming the file and the problem, exit 2, no warning.

Every case runs ``python -W error::RuntimeWarning -m bearingdiag`` as a user would: a numpy
overflow/invalid warning anywhere on the path would become an internal error (exit 70) and fail
the test. The subprocess timeout is only a hang guard (the defects these tests pin made the CLI
hang for more than 15 s or crash with a RecursionError).
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import scipy.io
import soundfile as sf

from bearingdiag.errors import ConfigError, InputError
from bearingdiag.io import read

REPO = Path(__file__).resolve().parents[1]
SAMPLE = REPO / "sample_data"
HANG_GUARD_S = 300.0  # generous: CI machines are shared; the hangs pinned were unbounded
FS = 20_000.0


def _cli(cwd: Path, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-W", "error::RuntimeWarning", "-m", "bearingdiag", *args],
        capture_output=True,
        text=True,
        timeout=HANG_GUARD_S,
        cwd=cwd,
    )


def _refused(r: subprocess.CompletedProcess, name: str, *words: str) -> str:
    line = r.stderr.strip()
    assert r.returncode == 2, (r.returncode, r.stderr[-2000:])
    assert "\n" not in line and line.startswith("bearingdiag: "), line[:2000]
    assert name in line, line
    for w in words:
        assert w in line, line
    assert "Warning" not in r.stderr and "Traceback" not in r.stderr
    assert len(line) < 400, line  # one readable line, not the offending data
    return line


def _column(n: int = 40_000) -> np.ndarray:
    return np.random.default_rng(0).normal(size=n)


def _csv(path: Path, rows: list[str], header: str = "acc_g") -> Path:
    path.write_text(header + "\n" + "\n".join(rows) + "\n", encoding="utf-8")
    return path


def _analyze(tmp_path: Path, target: Path, *extra: str) -> subprocess.CompletedProcess:
    return _cli(
        tmp_path, "analyze", target.name, "--fs", f"{FS:g}", "--rpm", "1797", "--bearing",
        "skf-6205", *extra,
    )  # fmt: skip


# ---- 12.10: a 1,000,000-character line in the middle of a column ----------------------------


@pytest.mark.parametrize(
    "filler",
    ["1" * 1_000_000, ",".join(["1"] * 500_001)[:1_000_000]],
    ids=["digits", "cells"],
)
def test_csv_with_a_megabyte_line_mid_column_is_refused(tmp_path, filler):
    # digits: one number of 1e6 digits (was: "non-finite sample", the wrong reason);
    # cells: 500 000 cells (was: pandas' C parser stalled for minutes; a subprocess, so the
    # hang guard can stop it)
    rows = [f"{v:.6f}" for v in _column()]
    rows[20_000] = filler
    path = _csv(tmp_path / "long.csv", rows)
    line = _refused(_analyze(tmp_path, path), "long.csv", "line 20002", "characters long")
    assert "1000000 characters" in line


@pytest.mark.filterwarnings("error::RuntimeWarning")
@pytest.mark.parametrize(
    "filler",
    ["a" * 1_000_000, " " * 1_000_000, '"' + "1" * 999_999],
    ids=["letters", "blanks", "quote"],
)
def test_every_kind_of_megabyte_line_is_refused_before_parsing(tmp_path, filler):
    # blanks were skipped silently; a quote swallowed the rest of the file
    rows = [f"{v:.6f}" for v in _column()]
    rows[20_000] = filler[:1_000_000]
    path = _csv(tmp_path / "long.csv", rows)
    with pytest.raises(InputError, match=r"long\.csv: line 20002 is 1000000 characters long"):
        read(path, fs=FS)


def test_long_lines_are_refused_by_the_reader_not_parsed(tmp_path):
    from bearingdiag.io import csv as csv_reader

    ok = ",".join(["0.5"] * 8)
    rows = [ok] * 2000
    path = _csv(tmp_path / "wide.csv", rows, header=",".join(f"c{i}" for i in range(8)))
    assert read(path, fs=FS).n_samples == 2000  # ordinary rows pass the check
    n = csv_reader.MAX_LINE_CHARS
    for length, refused in ((n, False), (n + 1, True)):
        rows[1000] = "1" * length
        _csv(path, rows, header=",".join(f"c{i}" for i in range(8)))
        if refused:
            with pytest.raises(InputError, match=f"line 1002 is {n + 1} characters long"):
                read(path, fs=FS)
        else:
            # a long but legal line: the check lets the parser judge it (a huge number here)
            with pytest.raises(InputError, match=r"non-finite|beyond"):
                read(path, fs=FS)


# ---- 12.10: a bearing YAML whose value is a 5000-deep nested list ---------------------------

DEEP = "[" * 5000 + "9" + "]" * 5000


def test_bearing_yaml_nested_5000_deep_is_refused(tmp_path):
    _csv(tmp_path / "ok.csv", [f"{v:.6f}" for v in _column()])
    (tmp_path / "deep.yaml").write_text(f"name: deep\nn_elements: {DEEP}\n", encoding="utf-8")
    r = _cli(tmp_path, "analyze", "ok.csv", "--fs", "20000", "--rpm", "1797", "--bearing",
             "deep.yaml")  # fmt: skip
    _refused(r, "deep.yaml", "nested deeper than 32 levels")


def test_sidecar_with_a_5000_deep_bearing_value_is_refused(tmp_path):
    _csv(tmp_path / "rec.csv", [f"{v:.6f}" for v in _column()])
    (tmp_path / "rec.yaml").write_text(f"fs: 20000\nbearing: {DEEP}\n", encoding="utf-8")
    r = _cli(tmp_path, "analyze", "rec.csv", "--rpm", "1797")
    _refused(r, "rec.yaml", "nested deeper than 32 levels")


def test_batch_manifest_nested_5000_deep_is_refused(tmp_path):
    from bearingdiag.batch.manifest import load_manifest

    p = tmp_path / "fleet.yaml"
    p.write_text(f"recordings:\n  - file: a.wav\n    rpm: {DEEP}\n", encoding="utf-8")
    with pytest.raises(ConfigError, match=r"fleet\.yaml: nested deeper than 32 levels"):
        load_manifest(p)


@pytest.mark.parametrize(
    "text",
    [
        "n_elements: " + "[" * 40 + "9" + "]" * 40,  # flow
        "n_elements:\n" + "".join("  " * i + "-\n" for i in range(1, 40)) + "  " * 40 + "9\n",
        "n_elements:\n  " + "- " * 5000 + "9\n",  # compact block sequences on one line
        "n_elements: " + "{a: " * 5000 + "9" + "}" * 5000,
    ],
    ids=["flow", "block", "compact", "mappings"],
)
def test_yaml_loader_refuses_deep_nesting_of_every_kind(tmp_path, text):
    from bearingdiag.bearing.geometry import safe_load_yaml

    p = tmp_path / "b.yaml"
    p.write_text(text, encoding="utf-8")
    with pytest.raises(ConfigError, match=r"b\.yaml: nested deeper than 32 levels"):
        safe_load_yaml(p)
    # and a legal document nested a few levels still loads
    p.write_text("a: {b: {c: [1, [2, [3]]]}}\n", encoding="utf-8")
    assert safe_load_yaml(p) == {"a": {"b": {"c": [1, [2, [3]]]}}}


# ---- 12.12: 1e300, inf and nan in any reader ------------------------------------------------


def _with(value: float) -> np.ndarray:
    x = 0.1 * _column()
    x[12_345] = value
    return x


def _write(tmp_path: Path, fmt: str, x: np.ndarray) -> Path:
    if fmt == "csv":
        return _csv(tmp_path / "v.csv", [repr(float(v)) for v in x])
    path = tmp_path / f"v.{fmt}"
    if fmt == "wav":
        sf.write(path, x, int(FS), subtype="DOUBLE")
    else:
        scipy.io.savemat(path, {"acc_g": x[:, None], "fs": FS})
    return path


def test_huge_sample_is_one_line_on_the_cli(tmp_path):
    # was: a page of numpy overflow warnings, then an unrelated v_rms error
    r = _analyze(tmp_path, _write(tmp_path, "csv", _with(1e300)), "--unit", "g")
    _refused(r, "v.csv", "beyond ±1e+06 g", "at sample 12345")


@pytest.mark.filterwarnings("error::RuntimeWarning")
@pytest.mark.parametrize("value", [1e300, -1e300, np.inf, np.nan], ids=str)
@pytest.mark.parametrize("fmt", ["csv", "wav", "mat"])
def test_huge_or_non_finite_samples_are_refused_on_read(tmp_path, fmt, value):
    path = _write(tmp_path, fmt, _with(value))
    want = r"beyond ±1e\+06 g.* at sample 12345" if np.isfinite(value) else "non-finite.* 12345"
    with pytest.raises(InputError, match=rf"v\.{fmt}: .*{want}"):
        read(path, fs=FS, unit="g")
    if np.isfinite(value):  # the same limit in m/s² (1e6 g), and for unscaled counts (2**53)
        with pytest.raises(InputError, match=r"beyond ±9.81e\+06 m/s\^2"):
            read(path, fs=FS, unit="m/s^2")
        with pytest.raises(InputError, match=r"beyond ±9.01e\+15 counts"):
            read(path, fs=FS, unit="counts")


def test_largest_physical_accelerations_still_read(tmp_path):
    # a pyroshock record of 2e5 g is real data, not garbage: only beyond 1e6 g is refused
    x = _with(2e5)
    path = _csv(tmp_path / "shock.csv", [repr(float(v)) for v in x])
    rec = read(path, fs=FS, unit="g")
    assert float(np.max(np.abs(rec.x))) == 2e5


@pytest.mark.parametrize(
    ("sidecar", "words"),
    [
        ("fs: 1.0e+300", ("sample rate 1e+300 Hz (sidecar)", "above 1e+07 Hz")),
        ("fs: 20000\nrpm: 1.0e+300", ("rpm = 1e+300 (sidecar)", "outside (0, 200000] rpm")),
        ("fs: 20000\nradial_load_n: 1.0e+300", ("radial_load_n = 1e+300 (sidecar)",)),
        ("fs: 20000\nclearance_um: 1.0e+300", ("clearance_um = 1e+300 (sidecar)",)),
        ("fs: 20000\nclearance_um: .inf", ("clearance_um",)),
        ("fs: .nan", ("fs",)),
    ],
    ids=["fs", "rpm", "load", "clearance", "clearance-inf", "fs-nan"],
)
@pytest.mark.filterwarnings("error::RuntimeWarning")
def test_huge_numbers_in_a_sidecar_are_refused_on_read(tmp_path, sidecar, words):
    _csv(tmp_path / "rec.csv", [f"{v:.6f}" for v in _column()])
    (tmp_path / "rec.yaml").write_text(sidecar + "\n", encoding="utf-8")
    with pytest.raises(InputError) as err:
        read(tmp_path / "rec.csv")
    for w in words:
        assert w in str(err.value)


def test_huge_sidecar_number_is_one_line_on_the_cli(tmp_path):
    # was: accepted (clearance) or refused without naming the file (rpm)
    _csv(tmp_path / "rec.csv", [f"{v:.6f}" for v in _column()])
    (tmp_path / "rec.yaml").write_text("fs: 20000\nclearance_um: 1.0e+300\n", encoding="utf-8")
    r = _cli(tmp_path, "analyze", "rec.csv", "--bearing", "skf-6205", "--rpm", "1797")
    _refused(r, "rec.csv", "clearance_um = 1e+300 (sidecar) is outside [0, 10000] µm")


@pytest.mark.filterwarnings("error::RuntimeWarning")
def test_huge_sample_rate_argument_and_time_column_are_refused(tmp_path):
    x = _column()
    path = _csv(tmp_path / "ok.csv", [f"{v:.6f}" for v in x])
    with pytest.raises(InputError, match=r"ok.csv: sample rate 1e\+300 Hz \(given\)"):
        read(path, fs=1e300)
    # a time column in units of 50 fs under a seconds header: 2e13 Hz
    t = np.arange(x.size) * 5e-14
    rows = [f"{a!r},{b:.6f}" for a, b in zip(t.tolist(), x.tolist(), strict=True)]
    path = _csv(tmp_path / "t.csv", rows, header="time_s,acc_g")
    with pytest.raises(InputError, match=r"t.csv: sample rate 2e\+13 Hz \(file\)"):
        read(path)


@pytest.mark.parametrize(
    ("key", "value"),
    [("element_diameter_mm", "1.0e+300"), ("pitch_diameter_mm", "1.0e+300"),
     ("element_diameter_mm", ".inf"), ("element_diameter_mm", "1.0e-300")],
)  # fmt: skip
@pytest.mark.filterwarnings("error::RuntimeWarning")
def test_huge_numbers_in_a_bearing_yaml_are_refused(tmp_path, key, value):
    from bearingdiag.bearing.geometry import load_bearing

    doc = {"n_elements": "9", "element_diameter_mm": "7.94", "pitch_diameter_mm": "39.04"}
    doc[key] = value
    (tmp_path / "b.yaml").write_text(
        "name: b\n" + "".join(f"{k}: {v}\n" for k, v in doc.items()), encoding="utf-8"
    )
    with pytest.raises(ConfigError, match=f"b.yaml: .*{key}"):
        load_bearing(tmp_path / "b.yaml")


def test_huge_bearing_number_is_one_line_on_the_cli(tmp_path):
    # was: 1e300 mm balls gave a frequency table (freqs) and an internal error (analyze)
    text = "name: b\nn_elements: 9\nelement_diameter_mm: 1.0e+300\npitch_diameter_mm: 5.0e+300\n"
    (tmp_path / "b.yaml").write_text(text, encoding="utf-8")
    r = _cli(tmp_path, "freqs", "--bearing", "b.yaml", "--rpm", "1797")
    _refused(r, "b.yaml", "element_diameter_mm", "20000")


# ---- 12.12: no RuntimeWarning reaches the user on the ordinary paths -----------------------


@pytest.mark.slow
def test_cli_paths_raise_no_runtime_warning(tmp_path):
    cases = [
        ("analyze", str(SAMPLE / "outer.wav"), "--plot", "p.png", "--html", "r.html"),
        ("analyze", str(SAMPLE / "healthy.wav"), "--json"),
        ("freqs", "--bearing", "skf-6205", "--rpm", "1797"),
        ("simulate", "--fault", "inner", "--duration", "0.3", "--out", "s.wav"),
        ("analyze", "s.wav"),
    ]
    for args in cases:
        r = _cli(tmp_path, *args)
        assert r.returncode == 0, (args, r.stderr[-2000:])
        assert "RuntimeWarning" not in r.stderr and "Traceback" not in r.stderr, args
