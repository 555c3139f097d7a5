"""Batch: discovery, manifests and precedence, per-file errors, exit codes, JUnit, determinism,
the Dask backend, and interruption without partial files."""

from __future__ import annotations

import contextlib
import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from bearingdiag import batch as bt
from bearingdiag.batch import backends
from bearingdiag.errors import ConfigError

REPO = Path(__file__).resolve().parents[1]
SAMPLES = REPO / "sample_data"
FAULTY = ("outer", "inner", "ball")


def _copy_sample(name: str, dest: Path) -> Path:
    """Copy sample_data/NAME.wav + its sidecar to ``dest`` (a path ending in .wav)."""
    dest.parent.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(SAMPLES / f"{name}.wav", dest)
    shutil.copyfile(SAMPLES / f"{name}.yaml", dest.with_suffix(".yaml"))
    return dest


@pytest.fixture(scope="module")
def fleet(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Four good recordings in two folders, plus planted bad files and a manifest."""
    root = tmp_path_factory.mktemp("fleet")
    _copy_sample("healthy", root / "line1" / "healthy.wav")
    _copy_sample("outer", root / "line1" / "outer.wav")
    _copy_sample("inner", root / "line2" / "inner.wav")
    _copy_sample("ball", root / "line2" / "ball.wav")
    bad = root / "bad"
    bad.mkdir()
    # a WAV header followed by garbage, and one cut short in its data chunk
    (bad / "corrupt.wav").write_bytes(b"RIFF\x24\x00\x00\x00WAVEfmt " + os.urandom(64))
    (bad / "empty.csv").write_bytes(b"")
    # a good signal that the manifest maps to a bearing nobody has
    _copy_sample("outer", bad / "mystery.wav")
    (root / "line1" / "notes.md").write_text("not a recording\n")
    (root / "line1" / ".hidden.wav").write_bytes(b"hidden files are skipped")
    (root / "fleet.csv").write_text(
        "path,bearing,rpm,asset\n"
        "line1/*.wav,,,line-1\n"
        "line1/outer.wav,,1797,axle-12\n"
        "bad/mystery.wav,no-such-bearing,,axle-99\n"
    )
    return root


def _cli(*args: str, cwd: Path, timeout: float = 120) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "bearingdiag", "batch", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=timeout,
    )


def _summary(path: Path) -> list[dict[str, str]]:
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


# ---------------------------------------------------------------------------------------------
# discovery, manifest, planning


def test_discover_walks_folders_by_suffix_and_skips_hidden_and_out(fleet: Path) -> None:
    out = fleet / "line1" / "reports"
    out.mkdir(exist_ok=True)
    (out / "old.csv").write_text("a,b\n1,2\n")  # a previous run's summary must not be an input
    found = bt.discover(
        [fleet / "line1", fleet / "line2" / "*.wav", fleet / "nope.wav"], exclude=[str(out)]
    )
    names = sorted(Path(f).name for f in found.files)
    assert names == ["ball.wav", "healthy.wav", "inner.wav", "outer.wav"]
    assert found.missing == [str(fleet / "nope.wav")]
    # the same file twice (folder and explicit path) is analysed once
    again = bt.discover([fleet / "line1", fleet / "line1" / "outer.wav"])
    assert sum(Path(f).name == "outer.wav" for f in again.files) == 1
    empty = bt.discover([str(fleet / "line1" / "*.flac")])
    assert empty.files == [] and "matched no recordings" in empty.notes[0]
    shutil.rmtree(out)


def test_recursive_glob(fleet: Path) -> None:
    found = bt.discover([str(fleet / "**" / "*.wav")])
    names = sorted(Path(f).name for f in found.files)
    # hidden files stay out, as with the shell
    assert names == [
        "ball.wav",
        "corrupt.wav",
        "healthy.wav",
        "inner.wav",
        "mystery.wav",
        "outer.wav",
    ]


def test_manifest_csv_later_lines_override_and_paths_are_relative_to_it(fleet: Path) -> None:
    m = bt.load_manifest(fleet / "fleet.csv")
    p, where = m.lookup(str(fleet / "line1" / "outer.wav"))
    assert (p.asset, p.rpm, p.bearing) == ("axle-12", 1797.0, None)
    assert where["asset"] == "fleet.csv line 3" and where["rpm"] == "fleet.csv line 3"
    p, where = m.lookup(str(fleet / "line1" / "healthy.wav"))
    assert (p.asset, p.rpm) == ("line-1", None)
    assert where == {"asset": "fleet.csv line 2"}
    assert m.lookup(str(fleet / "line2" / "inner.wav"))[0] == bt.Params()
    # a glob does not cross folders with a single star
    assert not m.entries[0].matches(str(fleet / "line1" / "sub" / "x.wav"))


def test_manifest_yaml_defaults_and_entries(tmp_path: Path) -> None:
    (tmp_path / "m.yaml").write_text(
        "defaults: {bearing: skf-6205, rpm: 1500}\n"
        "recordings:\n"
        "  - {path: 'a/*.wav', asset: A}\n"
        "  - {file: a/x.wav, rpm: 1797, radial_load_n: 1000}\n"
        "  - b/y.csv\n"
    )
    m = bt.load_manifest(tmp_path / "m.yaml")
    p, _ = m.lookup(str(tmp_path / "a" / "x.wav"))
    assert p == bt.Params(bearing="skf-6205", rpm=1797.0, radial_load_n=1000.0, asset="A")
    p, _ = m.lookup(str(tmp_path / "b" / "y.csv"))
    assert p == bt.Params(bearing="skf-6205", rpm=1500.0)  # defaults apply to every entry
    assert m.inputs()[-1] == str(tmp_path / "b" / "y.csv")


@pytest.mark.parametrize(
    ("text", "suffix", "message"),
    [
        ("path,bearnig\nx.wav,skf-6205\n", ".csv", "unknown manifest column 'bearnig'"),
        ("path,rpm\nx.wav,fast\n", ".csv", "rpm must be a number"),
        ("bearing\nskf-6205\n", ".csv", "no 'path' column"),
        ("path,rpm\nx.wav,1,2\n", ".csv", "3 cells but the header has 2"),
        ("- {bearing: skf-6205}\n", ".yaml", "entry has no path"),
        ("recordings: [x.wav]\nextra: 1\n", ".yaml", "unknown top-level key 'extra'"),
        ("[unclosed\n", ".yaml", "not valid YAML"),
        ("", ".csv", "manifest is empty"),
    ],
)
def test_manifest_errors_are_one_line_config_errors(
    tmp_path: Path, text: str, suffix: str, message: str
) -> None:
    f = tmp_path / f"m{suffix}"
    f.write_text(text)
    with pytest.raises(ConfigError, match=message) as ei:
        bt.load_manifest(f)
    assert "\n" not in str(ei.value)


def test_plan_command_line_beats_manifest_and_stems_mirror_folders(fleet: Path) -> None:
    m = bt.load_manifest(fleet / "fleet.csv")
    files = bt.discover([fleet / "line1", fleet / "line2"]).files
    tasks = bt.plan(files, manifest=m, given=bt.Params(rpm=1800.0))
    assert [t.file for t in tasks] == sorted(t.file for t in tasks)
    outer = next(t for t in tasks if t.file.endswith("outer.wav"))
    assert outer.params.rpm == 1800.0 and outer.sources["rpm"] == "command line"
    assert outer.params.asset == "axle-12" and outer.sources["asset"] == "fleet.csv line 3"
    assert {t.stem for t in tasks} == {
        "line1/healthy.wav",
        "line1/outer.wav",
        "line2/inner.wav",
        "line2/ball.wav",
    }


# ---------------------------------------------------------------------------------------------
# one task


def test_analyze_one_turns_every_bad_file_into_a_row(fleet: Path) -> None:
    m = bt.load_manifest(fleet / "fleet.csv")
    bad = [fleet / "bad" / n for n in ("corrupt.wav", "empty.csv", "mystery.wav")]
    tasks = bt.plan(
        [str(b) for b in bad], missing=[str(fleet / "gone.wav")], manifest=m, html=False
    )
    rows = {Path(t.file).name: bt.analyze_one(t) for t in tasks}
    assert all(r.error and "\n" not in r.error for r in rows.values())
    assert rows["corrupt.wav"].error_kind == "input"
    assert rows["empty.csv"].error_kind == "input" and "empty" in rows["empty.csv"].error
    assert rows["mystery.wav"].error_kind == "config"
    assert "no-such-bearing" in rows["mystery.wav"].error
    assert rows["mystery.wav"].asset == "axle-99"
    assert rows["gone.wav"].error_kind == "input" and "no such file" in rows["gone.wav"].error
    for r in rows.values():
        assert r.fault is None and r.json_text is None


def test_analyze_one_manifest_speed_is_reported_as_manifest(fleet: Path) -> None:
    m = bt.load_manifest(fleet / "fleet.csv")
    (task,) = bt.plan([str(fleet / "line1" / "outer.wav")], manifest=m, html=False)
    row = bt.analyze_one(task)
    assert row.error is None, row.error
    doc = json.loads(row.json_text)
    assert doc["schema"] == "bearingdiag.result/2"
    assert doc["operating"]["rpm_source"].startswith("manifest")
    assert doc["source"]["asset_id"] == "axle-12" and row.asset == "axle-12"
    assert row.fault == doc["diagnosis"]["fault"] == "outer"
    assert row.margin_db == pytest.approx(
        next(e["margin_db"] for e in doc["evidence"] if e["fault"] == "outer")
    )


# ---------------------------------------------------------------------------------------------
# the command, end to end


def test_batch_good_and_bad_files_exit_codes_and_junit(fleet: Path, tmp_path: Path) -> None:
    from junitparser import Error, Failure, JUnitXml

    out = tmp_path / "out"
    junit = tmp_path / "ci" / "results.xml"
    res = _cli(
        "line1",
        "line2",
        "bad",
        "gone.wav",
        "--manifest",
        "fleet.csv",
        "--out",
        str(out),
        "--junit",
        str(junit),
        "--fail-on",
        "fault",
        "--jobs",
        "2",
        cwd=fleet,
    )
    assert res.returncode == 1, res.stderr  # three faulty bearings cross --fail-on fault
    assert "Traceback" not in res.stderr
    rows = _summary(out / "summary.csv")
    assert list(rows[0]) == [
        "file",
        "asset",
        "fault",
        "confidence",
        "severity_class",
        "iso_zone",
        "margin_db",
        "expected_hz",
        "found_hz",
        "also_detected",
        "rpm",
        "rpm_source",
        "error",
    ]
    by_file = {r["file"]: r for r in rows}
    assert sorted(by_file) == [
        "bad/corrupt.wav",
        "bad/empty.csv",
        "bad/mystery.wav",
        "gone.wav",
        "line1/healthy.wav",
        "line1/outer.wav",
        "line2/ball.wav",
        "line2/inner.wav",
    ]
    assert [r["file"] for r in rows] == sorted(by_file)
    for name, fault in (
        ("healthy", "none"),
        ("outer", "outer"),
        ("inner", "inner"),
        ("ball", "ball"),
    ):
        r = next(v for k, v in by_file.items() if k.endswith(f"/{name}.wav"))
        assert r["fault"] == fault and r["error"] == ""
        assert (out / f"{r['file']}.json").is_file() and (out / f"{r['file']}.html").is_file()
    assert by_file["line1/outer.wav"]["asset"] == "axle-12"
    # the simulated outer-race fault's line: BPFO of the 6205 at 1797 rpm, 3.5848 x 29.95 Hz,
    # within the ±2 % slip window
    outer = by_file["line1/outer.wav"]
    assert float(outer["found_hz"]) == pytest.approx(3.5848 * 1797 / 60, rel=0.02)
    assert float(outer["margin_db"]) > 0 and float(outer["expected_hz"]) > 0
    assert by_file["line1/healthy.wav"]["found_hz"] == ""
    assert by_file["line1/healthy.wav"]["asset"] == "line-1"
    assert by_file["line1/outer.wav"]["rpm_source"].startswith("manifest")
    assert by_file["line2/inner.wav"]["rpm_source"].startswith("sidecar")
    bad = {"bad/corrupt.wav", "bad/empty.csv", "bad/mystery.wav", "gone.wav"}
    for f in bad:
        assert by_file[f]["error"] and by_file[f]["fault"] == ""
        assert f in res.stderr  # every bad file is listed with its error
        assert not (out / f"{f}.json").exists()
    assert "no-such-bearing" in by_file["bad/mystery.wav"]["error"]
    # JUnit: one case per recording; 3 failures (faults), 4 errors (not analysed)
    xml = JUnitXml.fromfile(str(junit))
    cases = [c for suite in xml for c in suite]
    assert len(cases) == 8
    failed = {c.name for c in cases if any(isinstance(r, Failure) for r in c.result)}
    errored = {c.name for c in cases if any(isinstance(r, Error) for r in c.result)}
    assert failed == {"line1/outer.wav", "line2/inner.wav", "line2/ball.wav"}
    assert errored == bad
    suite = next(iter(xml))
    assert (suite.tests, suite.failures, suite.errors) == (8, 3, 4)
    index = (out / "index.html").read_text()
    assert index.index("line1/outer.wav") < index.index("line1/healthy.wav")  # worst first
    assert 'href="line1/outer.wav.html"' in index
    page = (out / "line1" / "outer.wav.html").read_text()
    assert '<a href="../index.html">' in page  # and back


def test_batch_exit_3_when_only_unanalysable_files_fail(fleet: Path, tmp_path: Path) -> None:
    res = _cli(
        "line1/healthy.wav",
        "bad/corrupt.wav",
        "--out",
        str(tmp_path / "o"),
        "--fail-on",
        "fault",
        "--jobs",
        "1",
        "--no-html",
        cwd=fleet,
    )
    assert res.returncode == 3, res.stderr
    assert not (tmp_path / "o" / "index.html").exists()
    ok = _cli("line1/healthy.wav", "--out", str(tmp_path / "p"), "-j", "1", "--no-html", cwd=fleet)
    assert ok.returncode == 0, ok.stderr


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["line1", "--fail-on", "danger"], "--fail-on must be one of"),
        (["line1", "--bearing", "no-such-bearing"], "no-such-bearing"),
        (["line1", "--manifest", "missing.csv"], "manifest not found"),
        (["nothing-here"], "no recordings found"),
        ([], "no inputs"),
    ],
)
def test_batch_usage_errors_exit_2(
    fleet: Path, tmp_path: Path, args: list[str], message: str
) -> None:
    res = _cli(*args, "--out", str(tmp_path / "o"), cwd=fleet, timeout=60)
    assert res.returncode == 2, res.stderr
    assert message in res.stderr and "Traceback" not in res.stderr


@pytest.mark.parametrize(
    "args",
    [
        ["line1", "--jobs", "0"],
        ["line1", "--rpm", "abc"],
        ["line1", "--bogus-option"],
    ],
)
def test_batch_bad_option_values_are_one_line_exit_2(
    fleet: Path, tmp_path: Path, args: list[str]
) -> None:
    res = _cli(*args, "--out", str(tmp_path / "o"), cwd=fleet, timeout=60)
    assert res.returncode == 2, res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("bearingdiag: "), res.stderr
    assert "╭" not in res.stderr and "internal error" not in res.stderr


#: One recording of each data set whose sidecar describes its bearing inline (``bearing:``).
REAL_SUBSET = (
    "cwru_130_de",
    "mfpt_outer_vload_1",
    "ims_t1_20031022-120624_b3x",
    "adi_1800_hor_gs_balo_wa_00lb_y",
)


def test_batch_on_sidecars_with_a_bearing_mapping(real_data_dir: Path, tmp_path: Path) -> None:
    """A folder laid out like shared/data/real: sidecars with inline ``bearing:`` mappings, a
    data-description index.csv and a README. Every recording is analysed with no option
    (as ``analyze`` does), the index is skipped with a note, each error is printed once."""
    src = tmp_path / "real"
    src.mkdir()
    picked = [s for s in REAL_SUBSET if (real_data_dir / f"{s}.wav").is_file()]
    assert len(picked) >= 3, picked
    for stem in picked:
        for ext in (".wav", ".yaml"):
            shutil.copyfile(real_data_dir / f"{stem}{ext}", src / f"{stem}{ext}")
        assert isinstance(yaml.safe_load((src / f"{stem}.yaml").read_text())["bearing"], dict)
    for name in ("index.csv", "README.md"):
        shutil.copyfile(real_data_dir / name, src / name)
    out = tmp_path / "out"
    res = _cli(str(src), "--out", str(out), "--jobs", "1", "--no-html", cwd=tmp_path, timeout=600)
    assert res.returncode in (0, 1), res.stderr  # 1: a fault crossed the alarm line
    rows = {Path(r["file"]).stem: r for r in _summary(out / "summary.csv")}
    assert set(rows) == set(picked), res.stderr
    for stem, r in rows.items():
        assert r["error"] == "", (stem, r["error"])
        assert r["rpm_source"].startswith(("sidecar", "file")), r
    assert "index.csv: skipped" in res.stderr
    # CWRU 130: the 0.007" outer-race defect at 6 o'clock, a Smith & Randall (2015) Y1 record
    if "cwru_130_de" in rows:
        assert rows["cwru_130_de"]["fault"] == "outer"


def test_each_batch_error_is_printed_once(fleet: Path, tmp_path: Path) -> None:
    res = _cli("bad/corrupt.wav", "line1/healthy.wav", "--out", str(tmp_path / "o"), "-j", "1",
               "--no-html", cwd=fleet)  # fmt: skip
    assert res.returncode == 3, res.stderr
    assert res.stderr.count("corrupt.wav:") == 1, res.stderr


def test_same_outputs_whatever_the_worker_count(fleet: Path, tmp_path: Path) -> None:
    files = bt.discover([fleet / "line1", fleet / "line2", fleet / "bad"]).files
    tasks = bt.plan(files, manifest=bt.load_manifest(fleet / "fleet.csv"), html=False)
    outs = {}
    for jobs in (1, 2):
        out = tmp_path / f"j{jobs}"
        outcome = bt.run(tasks, out, jobs=jobs)
        bt.write_reports(outcome, out, html=False)
        outs[jobs] = out
        assert outcome.backend == ("in-process" if jobs == 1 else "processes:2")
        assert [r.file for r in outcome.rows] == sorted(t.file for t in tasks)
    names1 = sorted(p.relative_to(outs[1]).as_posix() for p in outs[1].rglob("*") if p.is_file())
    names2 = sorted(p.relative_to(outs[2]).as_posix() for p in outs[2].rglob("*") if p.is_file())
    assert names1 == names2 and "summary.csv" in names1
    assert sum(n.endswith(".json") for n in names1) == 4
    for n in names1:
        assert (outs[1] / n).read_bytes() == (outs[2] / n).read_bytes(), n


def test_dask_local_cluster_gives_the_same_summary(fleet: Path, tmp_path: Path) -> None:
    distributed = pytest.importorskip("distributed")
    inputs = [str(fleet / d) for d in ("line1", "line2", "bad")]
    manifest = str(fleet / "fleet.csv")
    tasks = bt.plan(bt.discover(inputs).files, manifest=bt.load_manifest(manifest), html=False)
    local = bt.run(tasks, tmp_path / "local", jobs=2)
    bt.write_reports(local, tmp_path / "local", html=False)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        res = _cli(
            *inputs,
            "--manifest",
            manifest,
            "--out",
            str(tmp_path / "dask"),
            "--scheduler",
            cluster.scheduler_address,
            "--no-html",
            cwd=tmp_path,
        )
    assert res.returncode in (1, 3), res.stderr  # bad files (3), or faults at alarm (1)
    assert f"Dask scheduler {cluster.scheduler_address}" in res.stderr
    assert "on dask:" in res.stderr
    a = (tmp_path / "local" / "summary.csv").read_bytes()
    b = (tmp_path / "dask" / "summary.csv").read_bytes()
    assert a == b
    assert a.count(b"\n") == 1 + len(tasks)
    for r in local.rows:
        if r.ok:
            assert (tmp_path / "local" / r.json_path).read_bytes() == (
                tmp_path / "dask" / r.json_path
            ).read_bytes()


def test_unreachable_scheduler_is_a_usage_error(fleet: Path, tmp_path: Path) -> None:
    pytest.importorskip("distributed")
    (task,) = bt.plan([str(fleet / "line1" / "healthy.wav")], html=False)
    with pytest.raises(ConfigError, match="cannot reach the Dask scheduler"):
        bt.run([task], tmp_path / "o", scheduler="tcp://127.0.0.1:9", scheduler_timeout_s=1.0)


# ---------------------------------------------------------------------------------------------
# interruption


def _no_partial_files(out: Path) -> None:
    for p in out.rglob("*"):
        if p.is_dir():
            continue
        assert not p.name.startswith("."), f"temporary file left: {p}"
        if p.suffix == ".json":
            json.loads(p.read_text())  # complete documents only
        if p.suffix == ".html":
            assert p.read_text().rstrip().endswith("</html>"), p


def _start_and_signal(tmp_path: Path, sig: int, n: int = 24) -> tuple[Path, int, str]:
    """Start a batch of ``n`` recordings, send ``sig`` once two reports exist, wait for it."""
    src = tmp_path / "in"
    for i in range(n):
        _copy_sample(("outer", "inner", "ball", "healthy")[i % 4], src / f"r{i:02d}.wav")
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, "-m", "bearingdiag", "batch", str(src), "--out", str(out), "-j", "2"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        # a shell's background job inherits SIGINT ignored; the test wants Ctrl-C semantics
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
        start_new_session=True,  # its own process group, so cleanup can reach the workers
    )
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and len(list(out.glob("*.html"))) < 2:
            if proc.poll() is not None:
                break
            time.sleep(0.05)
        assert proc.poll() is None, "the batch finished before it could be interrupted"
        proc.send_signal(sig)
        _, stderr = proc.communicate(timeout=60)
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)  # the group this test created, nothing else
        proc.wait()
    return out, proc.returncode, stderr


@pytest.mark.parametrize(("sig", "code"), [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_interrupt_keeps_finished_outputs_and_leaves_no_partial_file(
    tmp_path: Path, sig: signal.Signals, code: int
) -> None:
    out, rc, stderr = _start_and_signal(tmp_path, sig)
    assert rc == code, stderr  # a hang fails _start_and_signal's timeout
    assert "Traceback" not in stderr and "interrupted" in stderr
    _no_partial_files(out)
    rows = _summary(out / "summary.csv")
    assert len(rows) == 24
    done = [r for r in rows if not r["error"]]
    stopped = [r for r in rows if "interrupted" in r["error"]]
    assert len(done) >= 2 and stopped and len(done) + len(stopped) == 24
    for r in done:
        assert (out / (Path(r["file"]).name + ".json")).is_file()
    for r in stopped:
        assert not (out / (Path(r["file"]).name + ".json")).exists()


def test_sigkill_leaves_only_hidden_temporaries_which_the_next_run_removes(
    tmp_path: Path,
) -> None:
    out, rc, _ = _start_and_signal(tmp_path, signal.SIGKILL, n=12)
    assert rc == -signal.SIGKILL
    visible = [p for p in out.rglob("*") if p.is_file() and not p.name.startswith(".")]
    assert visible
    for p in visible:  # whatever has its real name is complete
        if p.suffix == ".json":
            json.loads(p.read_text())
        if p.suffix == ".html":
            assert p.read_text().rstrip().endswith("</html>")
    hidden = [p for p in out.rglob(".*") if p.is_file()]
    assert all(p.name.endswith(".tmp") for p in hidden)
    rerun = _cli(str(tmp_path / "in" / "r00.wav"), "--out", str(out), "-j", "1", cwd=tmp_path)
    assert rerun.returncode in (0, 1), rerun.stderr
    assert not [p for p in out.rglob(".*") if p.is_file()]


def test_stale_temporaries_of_a_killed_run_are_removed(tmp_path: Path) -> None:
    out = tmp_path / "out"
    (out / "sub").mkdir(parents=True)
    stale = out / "sub" / ".x.wav.json.abcd_123.tmp"
    stale.write_text("{")
    keep = out / "notes.tmp"
    keep.write_text("user file")
    removed = bt.remove_stale_temporaries(out)
    assert removed == [stale] and not stale.exists() and keep.exists()


def test_exit_code_rules() -> None:
    ok = bt.Row(file="a", stem="a", fault="none", confidence=0.9)
    fault = bt.Row(file="b", stem="b", fault="outer", confidence=0.99, severity_class="watch")
    alarm = bt.Row(file="c", stem="c", fault="inner", confidence=0.99, severity_class="alarm")
    broken = bt.Row(file="d", stem="d", error="d: empty file", error_kind="input")
    assert bt.exit_code([ok], "alarm") == 0
    assert bt.exit_code([ok, fault], "alarm") == 0
    assert bt.exit_code([ok, fault], "watch") == 1
    assert bt.exit_code([ok, fault, broken], "alarm") == 3
    assert bt.exit_code([ok, alarm, broken], "alarm") == 1
    assert bt.exit_code([ok, fault], "fault") == 1


def crashing_analyzer(recording: object, **kw: object) -> object:
    """An analyzer whose worker process dies on any file named crash*: a segfault stand-in."""
    if Path(recording.source).name.startswith("crash"):
        os._exit(3)
    from bearingdiag.diagnose.pipeline import analyze

    return analyze(recording, **kw)


def test_a_worker_that_dies_costs_only_its_own_recording(fleet: Path, tmp_path: Path) -> None:
    src = tmp_path / "in"
    names = ["a_outer", "b_inner", "crash", "d_ball", "e_healthy", "f_outer"]
    for name, sample in zip(
        names, ("outer", "inner", "healthy", "ball", "healthy", "outer"), strict=True
    ):
        _copy_sample(sample, src / f"{name}.wav")
    tasks = bt.plan(bt.discover([src]).files, html=False, analyzer=crashing_analyzer)
    outcome = bt.run(tasks, tmp_path / "out", jobs=2)
    by_name = {Path(r.file).stem: r for r in outcome.rows}
    assert by_name["crash"].error_kind == "internal" and "died" in by_name["crash"].error
    for name in names:
        if name != "crash":
            assert by_name[name].error is None, by_name[name].error
            assert by_name[name].fault == name.split("_")[1].replace("healthy", "none")


def _long_copy(sample: str, dest: Path, repeat: int) -> Path:
    """The sample recording ``repeat`` times over (a longer record of the same machine)."""
    import soundfile as sf

    x, fs = sf.read(SAMPLES / f"{sample}.wav", dtype="float32")
    dest.parent.mkdir(parents=True, exist_ok=True)
    sf.write(dest, np.tile(x, repeat), fs, subtype="FLOAT")
    shutil.copyfile(SAMPLES / f"{sample}.yaml", dest.with_suffix(".yaml"))
    return dest


def test_the_largest_recordings_are_submitted_first(tmp_path: Path) -> None:
    # longest processing time first: the last tasks to start are the short ones, so no
    # worker is left analysing a long record alone at the end (Graham 1969)
    src = tmp_path / "in"
    for name, repeat in (("a", 3), ("b", 1), ("c", 5), ("d", 1), ("e", 3)):
        _long_copy("outer", src / f"{name}.wav", repeat)
    tasks = bt.plan(bt.discover([src]).files, html=False)
    order = [Path(tasks[i].file).stem for i in backends._largest_first(tasks)]
    assert order == ["c", "a", "e", "b", "d"]  # ties keep the path order


def test_a_worker_that_dies_on_the_largest_file_costs_only_that_file(tmp_path: Path) -> None:
    # the crash is submitted first (largest); the survivors' reruns keep submission order
    src = tmp_path / "in"
    _long_copy("healthy", src / "crash.wav", 4)
    names = ["a_outer", "b_inner", "d_ball", "e_healthy"]
    for name, sample in zip(names, ("outer", "inner", "ball", "healthy"), strict=True):
        _copy_sample(sample, src / f"{name}.wav")
    tasks = bt.plan(bt.discover([src]).files, html=False, analyzer=crashing_analyzer)
    assert Path(tasks[backends._largest_first(tasks)[0]].file).stem == "crash"
    outcome = bt.run(tasks, tmp_path / "out", jobs=2)
    by_name = {Path(r.file).stem: r for r in outcome.rows}
    assert by_name["crash"].error_kind == "internal" and "died" in by_name["crash"].error
    for name in names:
        assert by_name[name].error is None, by_name[name].error
        assert by_name[name].fault == name.split("_")[1].replace("healthy", "none")


def test_help_documents_exit_codes_and_imports_stay_light() -> None:
    res = subprocess.run(
        [sys.executable, "-m", "bearingdiag", "batch", "--help"],
        capture_output=True,
        text=True,
        timeout=60,
        env={**os.environ, "COLUMNS": "200"},
    )
    assert res.returncode == 0
    text = " ".join(res.stdout.replace("│", " ").split())  # rich draws boxes
    for code in ("0 all analysed", "1 threshold crossed", "2 usage error", "3 some files"):
        assert code in text
    probe = (
        "import sys, bearingdiag.batch, bearingdiag.report.summary, bearingdiag.report.junit, "
        "bearingdiag.report.html; print(sorted(m for m in ('numpy', 'matplotlib', 'distributed', "
        "'dask', 'jinja2', 'scipy') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=60)
    assert out.stdout.strip() == "[]", out.stdout + out.stderr


def test_manifest_bearing_yaml_path_is_relative_to_the_manifest(tmp_path: Path) -> None:
    (tmp_path / "cfg").mkdir()
    (tmp_path / "cfg" / "m.csv").write_text(
        "path,bearing\n../a.wav,bearings/axle.yaml\n../b.wav,skf-6205\n"
    )
    m = bt.load_manifest(tmp_path / "cfg" / "m.csv")
    assert m.lookup(str(tmp_path / "a.wav"))[0].bearing == str(
        tmp_path / "cfg" / "bearings" / "axle.yaml"
    )
    assert m.lookup(str(tmp_path / "b.wav"))[0].bearing == "skf-6205"
