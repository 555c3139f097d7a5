"""Stability of the verdicts on parts of the real records and under a wrong stated speed.

Run (from the repository root)::

    python benchmarks/accuracy_segments.py --jobs 2                    # halves of every record
    python benchmarks/accuracy_segments.py --segment-s 2 --datasets CWRU MFPT
    python benchmarks/accuracy_segments.py --rpm-error 1 --rpm-error -1 --out rpm1.json

Why: the tool's rules were developed while looking at the records of ``../shared/data/real``
for many sessions; it is graded on several hundred recordings that are not there. A verdict
that holds for a physical reason holds on any long-enough part of a stationary record, and
under the speed error an honest nameplate or a drifting drive gives (±1–2 %): a rule that
only holds on the whole record as we have it (its length, its exact stated speed) is fitted to
it. This benchmark measures that, for the tool and for the baseline, without fitting anything.

What it does, per record (loaded by ``accuracy_real.load_record``: the same file, sidecar
speed and geometry as ``accuracy_real.py``, and the same calls through
``accuracy_real.run_methods``: ``analyze(recording, Bearing(<sidecar geometry>))`` and
``benchmarks/baseline.py``):

* **segments** (default): the whole record and its non-overlapping segments, halves by default
  or ``--segment-s S`` seconds each (S ≥ 1; the remainder after the last full segment is
  dropped; a record shorter than 2 × S adds no segment: it is left out of the segment rows and
  named under "Used whole"). Each segment is a
  :class:`bearingdiag.io.Recording` of the same metadata (stated speed, geometry, loads).
* **stated-speed error** (``--rpm-error PCT``, repeatable): the whole record with the stated
  speed multiplied by ``1 + PCT/100``, given to the tool and to the baseline alike.

Printed per group (the data sets and grades of ``accuracy_real.py``) and per variant (whole,
segments, each speed error): correct / total, faults found on faulty units, false alarms on
healthy units, and the tool's calls at confidence ≥ 0.9 (right / made), tool | baseline; then
the records whose segments disagree with each other or with the whole record (or, with
``--rpm-error``, whose verdict changes with the speed error), with the tool's evidence.
``--out F.json`` writes every unit's result.
"""

from __future__ import annotations

import argparse
import copy
import datetime as _dt
import json
import os
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))
sys.path.insert(0, str(ROOT))  # this checkout's code, which git_commit() labels

import accuracy_real as ar  # noqa: E402  (benchmarks/accuracy_real.py: loading and calls)
from _common import git_commit, run_cases  # noqa: E402

METHODS = ar.METHODS
NO_CALL = ("none", "error", "unknown")
HIGH_CONFIDENCE = 0.9


# ----------------------------------------------------------------------------------- units
def segment_bounds(n: int, fs: float, segment_s: float | None) -> tuple[list[tuple[int, int]], str]:
    """Sample bounds ``[(a, b), ...]`` of the non-overlapping segments of an ``n``-sample record
    and a note: halves when ``segment_s`` is None, else full ``segment_s``-second segments
    (the remainder dropped); one whole-record segment when the record is shorter than
    2 × ``segment_s``."""
    if segment_s is None:
        h = n // 2
        return [(0, h), (h, 2 * h)], "halves"
    m = round(segment_s * fs)
    if n < 2 * m:
        return [(0, n)], f"used whole: {n / fs:.2f} s < 2 × {segment_s:g} s"
    return [(i * m, (i + 1) * m) for i in range(n // m)], f"{n // m} × {segment_s:g} s"


def sub_recording(rec: Any, a: int, b: int, rpm_factor: float = 1.0) -> Any:
    """Samples ``a:b`` of ``rec`` as a Recording of the same metadata, its stated speed
    multiplied by ``rpm_factor``."""
    from bearingdiag.io import Recording

    meta = copy.deepcopy(rec.meta)
    if rpm_factor != 1.0 and meta.get("rpm") is not None:
        meta["rpm"] = float(meta["rpm"]) * rpm_factor
    return Recording(
        x=rec.x[a:b], fs=rec.fs, unit=rec.unit, channel=rec.channel, source=rec.source, meta=meta
    )


def _slim(r: dict[str, Any]) -> dict[str, Any]:
    """A method's result without its traceback and band candidates (the JSON stays small)."""
    return {k: v for k, v in r.items() if k not in ("band_candidates", "traceback")}


def run_case(case: tuple) -> dict[str, Any]:
    """One record: its whole-record result and each unit's (segments or speed errors)."""
    data_dir, row, grades, segment_s, rpm_errors, options = case
    ar.OPTIONS.clear()  # a worker process does not see the parent's --opt: it comes with the case
    ar.OPTIONS.update(options)
    doc, rec, bearing = ar.load_record(data_dir, row, grades)
    doc["units"] = []
    if rec is None or bearing is None:
        return doc
    truth = doc["truth"]

    def unit(label: str, a: int, b: int, pct: float = 0.0) -> dict[str, Any]:
        res = ar.run_methods(sub_recording(rec, a, b, 1.0 + pct / 100.0), bearing, truth)
        u = {"label": label, "start_s": a / rec.fs, "stop_s": b / rec.fs, "rpm_error_pct": pct}
        return u | {m: _slim(res[m]) for m in METHODS}

    n = rec.n_samples
    doc["whole"] = unit("whole", 0, n)
    if rpm_errors:
        doc["variant_note"] = "whole record, stated rpm off"
        doc["units"] = [unit(f"rpm {p:+g} %", 0, n, p) for p in rpm_errors]
    else:
        bounds, note = segment_bounds(n, rec.fs, segment_s)
        doc["variant_note"] = note
        if len(bounds) > 1:
            doc["units"] = [unit(f"{a / rec.fs:.2f}–{b / rec.fs:.2f} s", a, b) for a, b in bounds]
    return doc


# --------------------------------------------------------------------------------- summary
def tally(units: list[tuple[str, dict]], method: str) -> dict[str, Any]:
    """Correct / faults found / false alarms / confident calls over ``(truth, unit)`` pairs."""
    res = [(t, u[method]) for t, u in units]
    faulty = [(t, r) for t, r in res if t != "none"]
    healthy = [r for t, r in res if t == "none"]
    conf = [
        (t, r)
        for t, r in res
        if r["verdict"] not in NO_CALL and (r.get("confidence") or 0.0) >= HIGH_CONFIDENCE
    ]
    return {
        "n": len(res),
        "correct": sum(r["verdict"] == t for t, r in res),
        "faulty": len(faulty),
        "found": sum(r["verdict"] == t for t, r in faulty),
        "healthy": len(healthy),
        "false_alarms": sum(r["verdict"] not in NO_CALL for r in healthy),
        "errors": sum(r["verdict"] == "error" for _, r in res),
        "confident_calls": len(conf),
        "confident_right": sum(r["verdict"] == t for t, r in conf),
    }


def variants(docs: list[dict]) -> list[str]:
    labels = ["whole"]
    for d in docs:
        for u in d.get("units", []):
            lab = u["label"] if u["label"].startswith("rpm") else "segments"
            if lab not in labels:
                labels.append(lab)
    return labels


def units_of(d: dict, variant: str) -> list[dict]:
    if "whole" not in d:
        return []
    if variant == "whole":
        return [d["whole"]]
    if variant == "segments":
        return [u for u in d.get("units", []) if not u["label"].startswith("rpm")]
    return [u for u in d.get("units", []) if u["label"] == variant]


def summarise(docs: list[dict]) -> dict[str, dict[str, dict[str, Any]]]:
    out: dict[str, dict[str, dict[str, Any]]] = {}
    for g, sel in ar.groups(docs):
        out[g] = {}
        for v in variants(docs):
            us = [(d["truth"], u) for d in sel for u in units_of(d, v)]
            if us:
                out[g][v] = {m: tally(us, m) for m in METHODS}
    return out


def unstable(docs: list[dict], method: str) -> list[dict]:
    """Records whose units' verdicts differ from each other or from the whole record's."""
    out = []
    for d in docs:
        if "whole" not in d or not d.get("units"):
            continue
        w = d["whole"][method]["verdict"]
        vs = [u[method]["verdict"] for u in d["units"]]
        if any(v != w for v in vs):
            out.append(d)
    return out


def _cell(s: dict[str, Any], with_conf: bool) -> str:
    err = f" ({s['errors']} err.)" if s["errors"] else ""
    txt = f"{s['correct']}/{s['n']}{err} | {s['found']}/{s['faulty']} | "
    txt += f"{s['false_alarms']}/{s['healthy']}"
    if with_conf:
        txt += f" | {s['confident_right']}/{s['confident_calls']}"
    return txt


def _evidence_text(r: dict[str, Any], fam: str) -> str:
    ev = next((e for e in r.get("evidence", []) if e["fault"] == fam), None)
    if ev is None:
        return f"{fam} not tested"
    ms = "/".join("–" if m is None else f"{m:.1f}" for m in ev["harmonic_margins_db"])
    found = "–" if ev["found_hz"] is None else f"{ev['found_hz']:.2f}"
    txt = f"{fam} found {found}/exp. {ev['expected_hz']:.2f} Hz, margins {ms} dB"
    txt += ", detected" if ev["detected"] else ""
    if ev.get("explained_by"):
        txt += f", explained by {ev['explained_by']}"
    if ev.get("notes"):
        txt += "; " + "; ".join(ev["notes"])[:300]
    return txt


def _unit_text(u: dict[str, Any], truth: str, method: str) -> str:
    r = u[method]
    conf = r.get("confidence")
    txt = f"{u['label']}: {r['verdict']}" + (f" ({conf:.2f})" if conf is not None else "")
    if method == "tool":
        txt += f", rpm {r.get('rpm') or 0:.1f} ({r.get('rpm_source')})"
        fams = [f for f in (truth, r["verdict"]) if f in ar.KEY]
        for f in dict.fromkeys(fams):
            txt += "; " + _evidence_text(r, f)
    return txt


def print_report(docs: list[dict], summary: dict) -> None:
    p = print
    vs = variants(docs)
    p("\n## Per group (tool | baseline)\n")
    p(
        "Units: whole records, segments or speed-error variants; a call at confidence ≥ 0.9"
        " is right when it names the true family (a call on a healthy unit is wrong).\n"
    )
    p(
        "| group | variant | tool correct | tool faults found | tool false alarms"
        " | tool calls ≥ 0.9 right | baseline correct | baseline faults found"
        " | baseline false alarms |"
    )
    p("|---" * 9 + "|")
    for g, _ in ar.groups(docs):
        for v in vs:
            if v not in summary[g]:
                continue
            s = summary[g][v]
            p(f"| {g} | {v} | {_cell(s['tool'], True)} | {_cell(s['baseline'], False)} |")
    whole_only = [d["id"] for d in docs if d.get("variant_note", "").startswith("used whole")]
    if whole_only:
        p(f"\nUsed whole (shorter than 2 segments): {', '.join(whole_only)}.")
    cut = [d for d in docs if d.get("units")]
    if cut:
        stable = {m: len(cut) - len(unstable(docs, m)) for m in METHODS}
        p(
            f"\nRecords whose every unit gives the whole record's verdict: tool {stable['tool']}"
            f"/{len(cut)}, baseline {stable['baseline']}/{len(cut)}."
        )
    for m in METHODS:
        dis = unstable(docs, m)
        p(f"\n## {m}: records whose units disagree with each other or with the whole record\n")
        if not dis:
            p("None.")
        for d in dis:
            w = d["whole"][m]
            mark = "" if w["verdict"] == d["truth"] else " ✗"
            p(f"- **{d['id']}** ({d['dataset']}, truth {d['truth']}, {d['duration_s']:.2f} s):")
            p(f"  - {_unit_text(d['whole'], d['truth'], m)}{mark}")
            for u in d["units"]:
                mark = "" if u[m]["verdict"] == d["truth"] else " ✗"
                p(f"  - {_unit_text(u, d['truth'], m)}{mark}")
    errs = [(d["id"], u["label"], m, u[m]) for d in docs for u in [d.get("whole"), *d["units"]]
            if u for m in METHODS if u[m]["verdict"] == "error"]  # fmt: skip
    for rid, lab, m, r in errs:
        print(f"ERROR {rid} {lab} ({m}): {r.get('error')}", file=sys.stderr)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--data", action="append", type=Path, help="folder like ../shared/data/real")
    ap.add_argument("--segment-s", type=float, help="segment length in s (≥ 1; default halves)")
    ap.add_argument(
        "--rpm-error",
        type=float,
        action="append",
        metavar="PCT",
        help="whole records with the stated rpm off by PCT %% (repeatable)",
    )
    ap.add_argument("--datasets", nargs="*", help="only groups whose name contains one of these")
    ap.add_argument("--ids", nargs="*", help="only these record ids")
    ap.add_argument("--limit", type=int, help="only the first N records")
    ap.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1), help="processes")
    ap.add_argument("--out", type=Path, help="write every unit's result as JSON here")
    ap.add_argument(
        "--opt", action="append", metavar="KEY=VALUE", help="analyze() option (ablations)"
    )
    args = ap.parse_args(argv)
    if args.segment_s is not None and args.segment_s < 1.0:
        ap.error("--segment-s must be at least 1 s")
    if args.segment_s is not None and args.rpm_error:
        ap.error("--segment-s and --rpm-error are two runs: give one of them")
    if any(not -100.0 < e < 100.0 for e in args.rpm_error or ()):
        ap.error("--rpm-error PCT must lie between -100 and 100 (exclusive)")
    import bearingdiag
    from bearingdiag.io import read

    dirs = args.data or [ar.default_data_dir()]
    todo = []
    for d in dirs:
        if not d.is_dir():
            ap.error(f"--data {d}: not a folder")
        grades = ar.read_grades(d)
        todo += [(d, r, grades) for r in ar.read_index(d)]
    if args.ids:
        todo = [t for t in todo if t[1]["id"] in set(args.ids)]
    if args.datasets:
        keys = [k.lower() for k in args.datasets]

        def group(t: tuple) -> str:
            row = t[1]
            fs = float(row.get("sample_rate_hz") or read(t[0] / f"{row['id']}.wav").fs)
            return ar.dataset_of(row, {}, fs).lower()

        todo = [t for t in todo if any(k in group(t) for k in keys)]
    if args.limit is not None:
        todo = todo[: args.limit]
    from accuracy_sim import parse_options

    options = parse_options(args.opt)
    cases = [(d, r, g, args.segment_s, tuple(args.rpm_error or ()), options) for d, r, g in todo]
    t0 = time.perf_counter()
    docs = run_cases(run_case, cases, args.jobs, chunksize=1, reports=10)
    elapsed = time.perf_counter() - t0
    summary = summarise(docs)
    now = _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d %H:%M UTC")
    load = os.getloadavg()[0]
    what = (
        f"stated rpm off by {', '.join(f'{p:+g} %' for p in args.rpm_error)}"
        if args.rpm_error
        else ("halves" if args.segment_s is None else f"{args.segment_s:g}-s segments")
    )
    if args.opt:
        what += f"; options {', '.join(args.opt)}"
    print(
        f"# bearingdiag {bearingdiag.__version__} (git {git_commit() or '?'}), {now}: "
        f"{len(docs)} recordings from {', '.join(ar.rel(d) for d in dirs)}, {what}, "
        f"in {elapsed:.0f} s with {args.jobs} process(es), load {load:.1f}"
    )
    print_report(docs, summary)
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        out = {
            "schema": "bearingdiag.validation.segments/1",
            "version": bearingdiag.__version__,
            "git": git_commit(),
            "date": now,
            "data": [ar.rel(d) for d in dirs],
            "variant": what,
            "elapsed_s": elapsed,
            "summary": summary,
            "files": docs,
        }
        args.out.write_text(json.dumps(out, indent=1, default=ar._json_default) + "\n")
        print(f"\nper-unit results: {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
