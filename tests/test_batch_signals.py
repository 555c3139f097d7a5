"""Batch: a stop signal at any moment ends the run (never a hang).

Two ways a SIGTERM or Ctrl-C used to hang ``batch -j N`` for good, each forced here at the
exact moment that needs luck in a real run: the signal's ``KeyboardInterrupt`` raised inside
:func:`concurrent.futures.wait` while it holds some futures' locks, and a worker terminated
while it writes its result (the executor's manager thread then waits for the rest of the
message forever). Each probe runs in its own process group with a generous deadline: a hang
fails the test, the deadline is no timing claim.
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
from pathlib import Path

import pytest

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


def _run_probe(tmp_path: Path, body: str, files: list[str]) -> subprocess.CompletedProcess[str]:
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
        out, errs = proc.communicate(timeout=HANG_S)
    except subprocess.TimeoutExpired:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        pytest.fail(f"the batch did not stop within {HANG_S} s of the signal (a hang)")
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


def test_sigterm_during_the_pools_start_up_stops_cleanly(tmp_path: Path) -> None:
    """The signal while the workers are still importing the analysis (none has a result)."""
    src = tmp_path / "in"
    _recordings(src, 8)
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, "-m", "bearingdiag", "batch", str(src), "--out", str(out), "-j", "2"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    try:
        deadline = time.monotonic() + HANG_S
        while not out.exists() and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.005)  # the folder is made by the run, after the handler is installed
        assert proc.poll() is None, proc.communicate()[1]
        t_sig = time.monotonic()
        proc.send_signal(signal.SIGTERM)
        try:
            _, stderr = proc.communicate(timeout=HANG_S)
        except subprocess.TimeoutExpired:
            pytest.fail(f"batch did not stop within {HANG_S} s of SIGTERM (a hang)")
        stop_s = time.monotonic() - t_sig
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    assert proc.returncode == 143, stderr
    assert "Traceback" not in stderr
    assert sum("interrupted" in line for line in stderr.splitlines()) == 1, stderr
    assert stop_s < 15, f"stopping took {stop_s:.1f} s"
    with open(out / "summary.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 8
    assert all(r["error"] == "" or "interrupted" in r["error"] for r in rows)
    assert not [p for p in out.rglob(".*") if p.is_file()]
