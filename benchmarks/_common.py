"""Shared by the benchmark scripts: which code produced the figures, JSON-safe evidence, and
the per-stage wall time of a child process."""

from __future__ import annotations

import ast
import math
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]


def git_commit() -> str | None:
    """Commit of the checkout, with "+dirty" when bearingdiag/ has uncommitted changes."""
    try:

        def run(*a: str) -> str:
            return subprocess.run(
                ["git", "-C", str(ROOT), *a], capture_output=True, text=True, timeout=10
            ).stdout.strip()

        head = run("rev-parse", "--short", "HEAD")
        if not head:
            return None
        return head + ("+dirty" if run("status", "--porcelain", "--", "bearingdiag") else "")
    except Exception:
        return None


def finite(v: Any) -> float | None:
    """A float for JSON: None for missing, NaN or infinite values."""
    if v is None:
        return None
    v = float(v)
    return v if math.isfinite(v) else None


def evidence_doc(ev: Any) -> dict[str, Any]:
    """One fault family's evidence (a FamilyEvidence) as a JSON-ready dict."""
    return {
        "fault": ev.fault,
        "expected_hz": finite(ev.expected_hz),
        "found_hz": finite(ev.found_hz),
        "apparent_slip": finite(ev.apparent_slip),
        "margin_db": finite(ev.margin_db),
        "threshold_db": finite(ev.harmonics[0].threshold_db) if ev.harmonics else None,
        "harmonic_margins_db": [finite(h.margin_db) for h in ev.harmonics],
        "harmonics_passed": [bool(h.passed) for h in ev.harmonics],
        "detected": bool(ev.detected),
        "score_db": finite(ev.score_db),
        "band_method": ev.band_method,
        "sidebands_confirmed": bool(ev.sidebands_confirmed),
        "explained_by": ev.explained_by,
        "notes": list(ev.notes),
    }


def run_cases(
    run_case: Callable[[Any], dict], cases: list, jobs: int, *, chunksize: int, reports: int
) -> list[dict]:
    """Each case's document from ``run_case``, in order: on ``jobs`` processes when more than
    one, else in this process; about ``reports`` progress lines on stderr."""
    t0 = time.perf_counter()
    n = len(cases)
    step = max(n // reports, 1)
    docs: list[dict] = []
    if jobs > 1 and n > 1:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(max_workers=jobs) as ex:
            it = ex.map(run_case, cases, chunksize=chunksize)
            for i, d in enumerate(it, 1):
                docs.append(d)
                if i % step == 0 or i == n:
                    print(f"[{i}/{n}] {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    else:
        for i, c in enumerate(cases, 1):
            docs.append(run_case(c))
            if i % step == 0 or i == n:
                print(f"[{i}/{n}] {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    return docs


def stage_split(
    code: str, args: list[str], stages: tuple[str, ...], env: dict[str, str] | None = None
) -> dict[str, float]:
    """Seconds per stage of one ``python -c code *args`` child that prints, as the last line
    of its stderr, a dict of ``time.time()`` stamps keyed by ``stages`` (the first, "start",
    taken as its first statement): interpreter start-up (to "start"), each later stage, and
    exit (the last stamp to the child's end, the interpreter's shutdown)."""
    t0 = time.time()
    r = subprocess.run([sys.executable, "-c", code, *args], env=env, check=True,
                       capture_output=True, text=True)  # fmt: skip
    t1 = time.time()
    st = ast.literal_eval(r.stderr.strip().splitlines()[-1])
    marks = [t0, *(st[k] for k in stages), t1]
    names = ("interpreter", *stages[1:], "exit")
    return {n: b - a for n, a, b in zip(names, marks[:-1], marks[1:], strict=True)}


def varspeed_summary(section: str, rows: list[tuple[Any, ...]]) -> str:
    """The closing line of a varying-speed section of ``accuracy_varspeed.py``: rows hold
    (…, truth, verdict, constant-speed twin's verdict) at indices 2–4 (the twin "–" where the
    record was not re-run). A false alarm the constant-speed twin also raises is not the
    varying speed's."""
    quiet = ("none", "unknown")
    healthy = [r for r in rows if r[2] == "none"]
    fa = sum(r[3] not in quiet for r in healthy)
    fa_var = sum(r[3] not in quiet and r[4] in quiet for r in healthy)
    faulty = [r for r in rows if r[2] != "none"]
    found = sum(r[3] == r[2] for r in faulty)
    wrong = sum(r[3] not in (r[2], *quiet) for r in faulty)
    unknown = sum(r[3] == "unknown" for r in rows)
    return (
        f"{section}: false alarms on healthy {fa} of {len(healthy)}, {fa_var} of them where the "
        f"constant-speed twin says none (target 0; {fa - fa_var} the twin raises too); faults "
        f"found {found} of {len(faulty)}, wrong family {wrong}, unknown {unknown} of {len(rows)}"
    )
