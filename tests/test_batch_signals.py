"""Batch: a stop signal at any moment ends the run (never a hang).

Two ways a SIGTERM or Ctrl-C used to hang ``batch -j N`` for good, each forced here at the
exact moment that needs luck in a real run: the signal's ``KeyboardInterrupt`` raised inside
:func:`concurrent.futures.wait` while it holds some futures' locks, and a worker terminated
while it writes its result (the executor's manager thread then waits for the rest of the
message forever). Each probe runs in its own process group with a generous deadline: a hang
fails the test, the deadline is no timing claim. Also here: a worker that dies (no signal
anywhere) while it holds the result pipe's write lock, a terminal's Ctrl-C to the whole
process group while the workers start, and a second signal during the stop. POSIX only
(process groups, SIGKILL).
"""

from __future__ import annotations

import contextlib
import csv
import os
import shutil
import signal
import subprocess
import sys
import textwrap
import time
from collections.abc import Callable
from pathlib import Path

import pytest

pytestmark = pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals and groups")

REPO = Path(__file__).resolve().parents[1]
SAMPLES = REPO / "sample_data"

#: Far above a batch's stop (< 1 s here): reaching it means the process hung.
HANG_S = 90

_HEADER = """
import os, signal, struct, sys, time
from bearingdiag import batch as bt

def on_term(signum, frame):  # what the CLI's SIGTERM handler does
    raise KeyboardInterrupt
"""

# concurrent.futures.wait() takes each future's lock in a Python loop (_AcquireFutures) and
# releases them only if that loop completes; the signal arrives halfway through it.
_SIGNAL_INSIDE_WAIT = """
import concurrent.futures._base as cfb

calls = [0]

def enter(self):
    calls[0] += 1
    for k, fut in enumerate(self.futures):
        fut._condition.acquire()
        if calls[0] == 2 and k == len(self.futures) // 2:
            signal.raise_signal(signal.SIGTERM)  # its handler runs here, between two bytecodes

cfb._AcquireFutures.__enter__ = enter

if __name__ == "__main__":
    signal.signal(signal.SIGTERM, on_term)
    outcome = bt.run(bt.plan(sys.argv[1:], html=False), None, jobs=2)
    print("interrupted" if outcome.interrupted else "finished",
          sum(r.error_kind == "interrupted" for r in outcome.rows))
"""

# The worker writes the start of a result message (a rendered report spans several pipe
# buffers), asks the parent to stop, and is terminated before it writes the rest.
_WORKER_STOPPED_MID_RESULT = """
def half_sent(recording, **kw):
    f = sys._getframe()
    while f is not None and "result_queue" not in f.f_locals:
        f = f.f_back
    if f is None:  # the executor's worker loop no longer has this local
        os._exit(97)
    os.write(f.f_locals["result_queue"]._writer.fileno(), struct.pack("!i", 1 << 20) + bytes(64))
    os.kill(os.getppid(), signal.SIGTERM)
    time.sleep(HANG_S)

if __name__ == "__main__":
    signal.signal(signal.SIGTERM, on_term)
    outcome = bt.run(bt.plan(sys.argv[1:], html=False, analyzer=half_sent), None, jobs=2)
    print("interrupted" if outcome.interrupted else "finished",
          sum(r.error_kind == "interrupted" for r in outcome.rows))
"""


# One file's worker dies while it sends its result: it holds the write lock of the result
# queue, as SimpleQueue.put does, has written the start of a message, and is killed (an
# out-of-memory kill). No signal reaches the parent. The other files fail in the ordinary way.
_WORKER_DIES_MID_RESULT = """
def dies_mid_result(recording, **kw):
    import pathlib
    if pathlib.Path(str(getattr(recording, "source", recording))).name != "r01.wav":
        time.sleep(0.2)
        raise ValueError("an ordinary failure")
    f = sys._getframe()
    while f is not None and "result_queue" not in f.f_locals:
        f = f.f_back
    if f is None:  # the executor's worker loop no longer has this local
        os._exit(97)
    q = f.f_locals["result_queue"]
    q._wlock.acquire()
    os.write(q._writer.fileno(), struct.pack("!i", 300000) + bytes(65536))
    os._exit(9)

if __name__ == "__main__":
    outcome = bt.run(bt.plan(sys.argv[1:], html=False, analyzer=dies_mid_result), None, jobs=2)
    for r in outcome.rows:
        print(os.path.basename(r.file), r.error_kind, "|", r.error)
"""

# Every worker ignores SIGTERM (terminate() does nothing) and sleeps; once all are running the
# parent gets SIGTERM, then, while it waits for them to exit, a second SIGTERM.
_SECOND_SIGNAL_DURING_THE_STOP = """
def stubborn(recording, **kw):
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    open(os.path.basename(str(getattr(recording, "source", recording))) + ".running", "w").close()
    time.sleep(HANG_S)

if __name__ == "__main__":
    import bearingdiag.batch.backends as backends

    backends._TERM_GRACE_S = 2 * HANG_S  # only the second signal can end the wait in time
    signal.signal(signal.SIGTERM, on_term)
    outcome = bt.run(bt.plan(sys.argv[1:], html=False, analyzer=stubborn), None, jobs=2)
    print("interrupted" if outcome.interrupted else "finished",
          sum(r.error_kind == "interrupted" for r in outcome.rows))
"""


def _recordings(folder: Path, n: int) -> list[str]:
    folder.mkdir(parents=True, exist_ok=True)
    files = []
    for i in range(n):
        name = ("outer", "inner", "ball", "healthy")[i % 4]
        dest = folder / f"r{i:02d}.wav"
        shutil.copyfile(SAMPLES / f"{name}.wav", dest)
        shutil.copyfile(SAMPLES / f"{name}.yaml", dest.with_suffix(".yaml"))
        files.append(str(dest))
    return files


def _run_probe(
    tmp_path: Path,
    body: str,
    files: list[str],
    during: Callable[[subprocess.Popen[str]], None] | None = None,
) -> subprocess.CompletedProcess[str]:
    script = tmp_path / "probe.py"
    script.write_text(_HEADER + f"HANG_S = {HANG_S}\n" + textwrap.dedent(body))
    proc = subprocess.Popen(
        [sys.executable, str(script), *files],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=tmp_path,
        start_new_session=True,  # its own group: the workers are reachable if it hangs
    )
    try:
        if during is not None:
            during(proc)
        out, errs = proc.communicate(timeout=HANG_S)
    except subprocess.TimeoutExpired:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        pytest.fail(f"the batch did not end within {HANG_S} s (a hang)")
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)  # the group this test created, nothing else
    return subprocess.CompletedProcess(proc.args, proc.returncode, out, errs)


def test_a_signal_inside_the_executors_wait_stops_the_batch(tmp_path: Path) -> None:
    files = _recordings(tmp_path / "in", 6)
    res = _run_probe(tmp_path, _SIGNAL_INSIDE_WAIT, files)
    assert res.returncode == 0, res.stderr
    verdict, n_left = res.stdout.split()
    assert verdict == "interrupted" and int(n_left) >= 1, res.stdout


def test_a_worker_stopped_while_writing_its_result_does_not_hang_the_stop(
    tmp_path: Path,
) -> None:
    files = _recordings(tmp_path / "in", 4)
    res = _run_probe(tmp_path, _WORKER_STOPPED_MID_RESULT, files)
    assert res.returncode == 0, res.stderr
    verdict, n_left = res.stdout.split()
    assert verdict == "interrupted" and int(n_left) == 4, res.stdout


def _signal_batch_once_started(
    src: Path, out: Path, send: Callable[[subprocess.Popen[str]], None], what: str
) -> tuple[int, str]:
    """Start ``batch -j 2`` on ``src`` in its own process group, call ``send`` once its output
    folder exists (the run makes it after its handlers are installed), and return its exit
    code and stderr; a run that does not stop within HANG_S fails the test (a hang)."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "bearingdiag", "batch", str(src), "--out", str(out), "-j", "2"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        # a shell's background job inherits SIGINT ignored; the tests want Ctrl-C semantics
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
        start_new_session=True,
    )
    try:
        deadline = time.monotonic() + HANG_S
        while not out.exists() and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.005)
        assert proc.poll() is None, proc.communicate()[1]
        send(proc)
        try:
            _, stderr = proc.communicate(timeout=HANG_S)
        except subprocess.TimeoutExpired:
            pytest.fail(f"batch did not stop within {HANG_S} s of {what} (a hang)")
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    return proc.returncode, stderr


def test_sigterm_during_the_pools_start_up_stops_cleanly(tmp_path: Path) -> None:
    """The signal while the workers are still importing the analysis (none has a result)."""
    src = tmp_path / "in"
    _recordings(src, 8)
    out = tmp_path / "out"
    rc, stderr = _signal_batch_once_started(
        src, out, lambda proc: proc.send_signal(signal.SIGTERM), "SIGTERM"
    )
    assert rc == 143, stderr
    assert "Traceback" not in stderr
    assert sum("interrupted" in line for line in stderr.splitlines()) == 1, stderr
    with open(out / "summary.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 8
    assert all(r["error"] == "" or "interrupted" in r["error"] for r in rows)
    assert not [p for p in out.rglob(".*") if p.is_file()]


def test_a_worker_dying_while_it_holds_the_result_pipe_is_named_and_the_batch_ends(
    tmp_path: Path,
) -> None:
    """The dead worker's lock is never released: the pool must be ended, not waited for."""
    files = _recordings(tmp_path / "in", 4)
    res = _run_probe(tmp_path, _WORKER_DIES_MID_RESULT, files)
    assert res.returncode == 0, res.stderr
    rows = dict(line.split(" ", 1) for line in res.stdout.splitlines())
    assert sorted(rows) == [f"r{i:02d}.wav" for i in range(4)], res.stdout
    assert rows["r01.wav"].startswith("internal |") and "died" in rows["r01.wav"], res.stdout
    others = [v for k, v in rows.items() if k != "r01.wav"]
    assert all("an ordinary failure" in v for v in others), res.stdout


def test_a_second_sigterm_during_the_stop_kills_the_stubborn_workers(tmp_path: Path) -> None:
    """Workers that ignore terminate(): the second signal cuts the wait for them short (the
    probe sets that wait beyond the hang bound), and the run still returns interrupted."""
    files = _recordings(tmp_path / "in", 4)

    def signal_twice(proc: subprocess.Popen[str]) -> None:
        deadline = time.monotonic() + HANG_S
        while len(list(tmp_path.glob("*.running"))) < 2 and time.monotonic() < deadline:
            if proc.poll() is not None:
                return
            time.sleep(0.05)
        proc.send_signal(signal.SIGTERM)
        time.sleep(0.5)  # the stop is waiting for the workers to exit (they never do)
        proc.send_signal(signal.SIGTERM)

    res = _run_probe(tmp_path, _SECOND_SIGNAL_DURING_THE_STOP, files, during=signal_twice)
    assert res.returncode == 0, res.stderr
    assert res.stdout.split() == ["interrupted", "4"], res.stdout + res.stderr


@pytest.mark.parametrize("delay_s", [0.1, 0.4])
def test_ctrl_c_to_the_process_group_while_workers_start_is_one_line(
    tmp_path: Path, delay_s: float
) -> None:
    """A terminal's Ctrl-C reaches every process of the group, the spawning workers too:
    exit 130 and no traceback from any of them."""
    src = tmp_path / "in"
    _recordings(src, 6)
    out = tmp_path / "out"

    def ctrl_c(proc: subprocess.Popen[str]) -> None:
        time.sleep(delay_s)  # the workers are being spawned or importing the analysis
        os.killpg(proc.pid, signal.SIGINT)

    rc, stderr = _signal_batch_once_started(src, out, ctrl_c, "Ctrl-C")
    assert "Traceback" not in stderr, stderr
    assert rc == 130, stderr


_SECOND_SIGTERM_WHILE_THE_SUMMARY_IS_WRITTEN = """
import bearingdiag.batch

def write_reports(*args, **kwargs):  # the impatient second signal arrives just now
    signal.raise_signal(signal.SIGTERM)

bearingdiag.batch.write_reports = write_reports

if __name__ == "__main__":
    from bearingdiag.cli import main

    sys.argv = ["bearingdiag", "batch", *sys.argv[1:]]
    main()
"""


def test_sigterm_while_the_summary_is_written_exits_143(tmp_path: Path) -> None:
    """SIGTERM's exit code is 143 wherever it lands, not the 130 of a Ctrl-C."""
    _recordings(tmp_path / "in", 1)
    out = tmp_path / "out"
    res = _run_probe(
        tmp_path,
        _SECOND_SIGTERM_WHILE_THE_SUMMARY_IS_WRITTEN,
        [str(tmp_path / "in"), "--out", str(out), "-j", "1"],
    )
    assert res.returncode == 143, res.stderr
    assert "Traceback" not in res.stderr
    assert res.stderr.strip().splitlines()[-1].startswith("bearingdiag: interrupted"), res.stderr
