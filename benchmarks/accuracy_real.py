"""Accuracy of ``bearingdiag.analyze`` on real benchmark recordings, against a baseline.

Run (from the repository root)::

    python benchmarks/accuracy_real.py                       # ../shared/data/real
    python benchmarks/accuracy_real.py --data DIR [--data DIR2 ...] --out results.json
    python benchmarks/accuracy_real.py --limit 2              # first two records only

Each ``--data`` folder is laid out like ``../shared/data/real``: ``<id>.wav`` + ``<id>.yaml``
sidecar per recording and an ``index.csv`` with one row per recording (``id``, ``dataset``,
``subset``, ``channel``, ``sample_rate_hz``, ``fault_type``, ``sr_grade``, bearing geometry
``n_balls``, ``ball_diameter_mm``, ``pitch_diameter_mm``, ``contact_angle_deg``; missing
columns are taken from the sidecar). Every record goes through

* the tool: ``bearingdiag.read`` → ``analyze(recording, Bearing(<sidecar geometry>))`` with
  its defaults (speed from the sidecar, refined from the signal when they agree), and
* the baseline (``benchmarks/baseline.py``): SES of the raw signal over the full band with
  the same §4.6 decision rule, at the stated speed,

and the script prints, per data set (CWRU 12 kHz drive end, 48 kHz drive end, fan end, MFPT,
IMS, ADI) and for the CWRU 12 kHz drive end per Smith & Randall (2015) grade (Y1, Y2, P, N):
correct/total, the confusion matrix, false alarms on healthy records, the median and 90th
percentile of the relative error between the found fault frequency and the classical and the
corrected prediction (records diagnosed correctly only), and the median apparent slip.
``--out`` writes every per-file result as JSON.
"""

from __future__ import annotations

import argparse
import csv
import datetime as _dt
import json
import os
import sys
import time
import traceback
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))
# The checkout this script sits in, before any installed copy: the figures are labelled with
# its commit (git_commit()), so they must come from its code.
sys.path.insert(0, str(ROOT))

import baseline as bl  # noqa: E402  (benchmarks/baseline.py)
from _common import evidence_doc, finite, git_commit  # noqa: E402

FAULTS = ("none", "outer", "inner", "ball")
VERDICTS = ("none", "outer", "inner", "ball", "cage", "error")
KEY = {"outer": "bpfo", "inner": "bpfi", "ball": "bdf", "cage": "ftf"}
DATASET_ORDER = ("CWRU 12k DE", "CWRU 48k DE", "CWRU FE", "MFPT", "IMS", "ADI")
GRADES = ("Y1", "Y2", "P", "N")
METHODS = ("tool", "baseline")


def rel(p: Path) -> str:
    """A path as printed in reports: relative to the repository root (no machine paths in
    docs or outputs, issue 12.8), absolute only when on another drive."""
    try:
        return os.path.relpath(Path(p).resolve(), ROOT)
    except ValueError:
        return str(p)


def default_data_dir() -> Path:
    env = os.environ.get("BEARINGDIAG_REAL_DATA")
    return Path(env) if env else ROOT.parent / "shared" / "data" / "real"


# ---------------------------------------------------------------------------------- inputs
def read_index(data_dir: Path) -> list[dict[str, str]]:
    """Rows of ``index.csv`` (or one row per ``*.wav`` when there is no index)."""
    idx = data_dir / "index.csv"
    if idx.is_file():
        with idx.open(newline="", encoding="utf-8") as fh:
            return [dict(r) for r in csv.DictReader(fh)]
    return [{"id": p.stem} for p in sorted(data_dir.glob("*.wav"))]


def read_grades(data_dir: Path) -> dict[str, str]:
    """Smith & Randall grade per CWRU record number from ``smith_randall_cwru.csv``."""
    f = data_dir / "smith_randall_cwru.csv"
    if not f.is_file():
        return {}
    with f.open(newline="", encoding="utf-8") as fh:
        return {r["record"].strip(): r["sr_grade"].strip() for r in csv.DictReader(fh)}


def _get(row: dict[str, str], meta: dict[str, Any], key: str, *meta_path: str) -> Any:
    v = row.get(key)
    if v not in (None, ""):
        return v
    cur: Any = meta
    for k in meta_path:
        if not isinstance(cur, dict):
            return None
        cur = cur.get(k)
    return cur


def dataset_of(row: dict[str, str], meta: dict[str, Any], fs: float) -> str:
    ds = str(_get(row, meta, "dataset", "dataset") or "").lower()
    sub = str(_get(row, meta, "subset", "dataset_subset") or "").lower()
    ch = str(_get(row, meta, "channel", "channel") or "").upper()
    if ds.startswith("cwru") or "case western" in ds:
        if ch == "FE" or "fan end" in sub:
            return "CWRU FE"
        return "CWRU 48k DE" if fs > 30000 else "CWRU 12k DE"
    if ds.startswith("mfpt") or "machinery failure" in ds:
        return "MFPT"
    if ds.startswith("ims") or "nasa" in ds:
        return "IMS"
    if ds.startswith("adi") or "analog devices" in ds:
        return "ADI"
    return ds.upper() or "other"


def grade_class(grade: str | None) -> str | None:
    if not grade:
        return None
    g = grade.strip().upper()
    if g.startswith("Y"):
        return g[:2] if g[:2] in ("Y1", "Y2") else "Y"
    if g.startswith("P"):
        return "P"
    if g.startswith("N"):
        return "N"
    return None


def bearing_of(row: dict[str, str], meta: dict[str, Any]):
    from bearingdiag.bearing.geometry import Bearing

    g = meta.get("bearing") if isinstance(meta.get("bearing"), dict) else {}

    def num(col: str, key: str) -> float:
        v = row.get(col)
        if v in (None, ""):
            v = g.get(key)
        if v in (None, ""):
            raise ValueError(f"bearing geometry: {col} missing in index.csv and sidecar")
        return float(v)

    return Bearing(
        name=str(g.get("designation") or row.get("bearing") or "sidecar geometry"),
        n_elements=int(num("n_balls", "n_balls")),
        element_diameter_mm=num("ball_diameter_mm", "ball_diameter_mm"),
        pitch_diameter_mm=num("pitch_diameter_mm", "pitch_diameter_mm"),
        contact_angle_deg=num("contact_angle_deg", "contact_angle_deg"),
    )


# ------------------------------------------------------------------------------- one record
def _freq_errors(verdict: str, evidence: list[dict], classical: dict, corrected: dict) -> dict:
    """Relative error of the winning family's found fundamental vs both predictions."""
    out: dict[str, Any] = {"found_hz": None, "rel_err_classical": None, "rel_err_corrected": None}
    if verdict not in KEY:
        return out
    ev = next((e for e in evidence if e["fault"] == verdict), None)
    if ev is None or ev["found_hz"] is None:
        return out
    k = KEY[verdict] + "_hz"
    found = ev["found_hz"]
    out["found_hz"] = found
    out["apparent_slip"] = ev["apparent_slip"]
    if classical.get(k):
        out["rel_err_classical"] = found / classical[k] - 1.0
    if corrected.get(k):
        out["rel_err_corrected"] = found / corrected[k] - 1.0
    return out


OPTIONS: dict[str, Any] = {}  # analyze() options from --opt (ablations)


def run_tool(rec, bearing) -> dict[str, Any]:
    from bearingdiag.diagnose.pipeline import analyze

    t0 = time.perf_counter()
    res = analyze(rec, bearing, keep_artifacts=False, **OPTIONS)
    dt = time.perf_counter() - t0
    ev = [evidence_doc(e) for e in res.evidence]
    cl = {k: finite(v) for k, v in vars(res.frequencies.classical).items() if k.endswith("_hz")}
    co = {k: finite(v) for k, v in vars(res.frequencies.corrected).items() if k.endswith("_hz")}
    verdict = res.diagnosis.fault
    return {
        "verdict": verdict,
        "confidence": finite(res.diagnosis.confidence),
        "also_detected": list(res.diagnosis.also_detected),
        "rpm": finite(res.operating.rpm),
        "rpm_source": res.operating.rpm_source,
        "rpm_estimated": finite(res.operating.rpm_estimated),
        "band": {
            k: getattr(res.band, k)
            for k in ("method", "center_hz", "bandwidth_hz", "level", "impulsive_z", "impulsive")
        },
        "band_candidates": res.band.candidates,
        "classical": cl,
        "corrected": co,
        "evidence": ev,
        **_freq_errors(verdict, ev, cl, co),
        "warnings": list(res.warnings),
        "seconds": dt,
        "version": res.version,
    }


def run_baseline(rec, bearing, band_hz=None) -> dict[str, Any]:
    from bearingdiag.bearing.corrected import corrected_frequencies

    t0 = time.perf_counter()
    meta = rec.meta
    rpm = float(meta["rpm"])
    fr = corrected_frequencies(
        bearing,
        rpm,
        radial_load_n=meta.get("radial_load_n"),
        axial_load_n=meta.get("axial_load_n"),
        clearance_um=meta.get("clearance_um"),
    ).as_dict()
    cl = {k: finite(v) for k, v in fr["classical"].items() if k.endswith("_hz")}
    co = {k: finite(v) for k, v in fr["corrected"].items() if k.endswith("_hz")}
    res = bl.baseline_diagnose(rec.x, rec.fs, co, band_hz=band_hz)
    ev = [evidence_doc(e) for e in res.evidence]
    return {
        "verdict": res.fault,
        "rpm": rpm,
        "band_hz": list(res.band_hz),
        "classical": cl,
        "corrected": co,
        "evidence": ev,
        **_freq_errors(res.fault, ev, cl, co),
        "seconds": time.perf_counter() - t0,
    }


def load_record(data_dir: Path, row: dict[str, str], grades: dict[str, str]):
    """One record as the benchmarks load it: ``(doc, recording, bearing)``.

    ``doc`` carries the id, file, data set, truth, grade, duration and stated speed; when the
    file or its geometry cannot be read, ``recording`` / ``bearing`` are None and ``doc`` says
    why (``error``) with an "error" verdict for every method. Shared with
    ``accuracy_segments.py`` (the same records, cut into segments)."""
    from bearingdiag.io import read

    rid = row["id"]
    wav = data_dir / f"{rid}.wav"
    doc: dict[str, Any] = {"id": rid, "file": rel(wav)}
    try:
        rec = read(wav)
    except Exception as exc:
        doc.update(error=f"read: {type(exc).__name__}: {exc}", traceback=traceback.format_exc())
        doc.update(dataset="?", truth=row.get("fault_type") or "?", grade=None, grade_class=None)
        for m in METHODS:
            doc[m] = {"verdict": "error"}
        return doc, None, None
    meta = rec.meta
    truth = str(_get(row, meta, "fault_type", "fault", "type") or "none").strip().lower()
    record = str(_get(row, meta, "record", "record") or "")
    grade = row.get("sr_grade") or ((meta.get("smith_randall_2015") or {}).get("grade"))
    ds = dataset_of(row, meta, rec.fs)
    if not grade and ds == "CWRU 12k DE":
        grade = grades.get(record)
    doc.update(
        dataset=ds,
        record=record,
        truth=truth,
        grade=grade or None,
        grade_class=grade_class(grade) if ds == "CWRU 12k DE" else None,
        fs_hz=rec.fs,
        duration_s=rec.duration_s,
        rpm_stated=finite(meta.get("rpm")),
        rpm_source=meta.get("provenance_detail", {}).get("rpm") or meta.get("rpm_source"),
    )
    try:
        bearing = bearing_of(row, meta)
    except Exception as exc:
        doc.update(error=f"bearing: {exc}")
        for m in METHODS:
            doc[m] = {"verdict": "error"}
        return doc, rec, None
    return doc, rec, bearing


def run_methods(rec, bearing, truth: str, band_hz=None) -> dict[str, dict[str, Any]]:
    """The tool's and the baseline's result on one recording, each with ``correct``."""
    out: dict[str, dict[str, Any]] = {}
    for name, fn in (("tool", run_tool), ("baseline", run_baseline)):
        try:
            out[name] = fn(rec, bearing) if name == "tool" else fn(rec, bearing, band_hz)
        except Exception as exc:
            out[name] = {
                "verdict": "error",
                "error": f"{type(exc).__name__}: {exc}",
                "traceback": traceback.format_exc(),
            }
        out[name]["correct"] = out[name]["verdict"] == truth
    return out


def run_record(data_dir: Path, row: dict[str, str], grades: dict[str, str], band_hz=None):
    doc, rec, bearing = load_record(data_dir, row, grades)
    if rec is not None and bearing is not None:
        doc.update(run_methods(rec, bearing, doc["truth"], band_hz))
    return doc


# ---------------------------------------------------------------------------------- summary
def _pct(v: float | None, digits: int = 2) -> str:
    return "–" if v is None else f"{100 * v:.{digits}f} %"


def _stats(vals: list[float]) -> tuple[float | None, float | None]:
    vals = [abs(v) for v in vals if v is not None]
    if not vals:
        return None, None
    return float(np.median(vals)), float(np.percentile(vals, 90))


def summarise(docs: list[dict], method: str) -> dict[str, Any]:
    n = len(docs)
    correct = sum(1 for d in docs if d[method]["verdict"] == d["truth"])
    healthy = [d for d in docs if d["truth"] == "none"]
    fa = sum(1 for d in healthy if d[method]["verdict"] not in ("none", "error"))
    faulty = [d for d in docs if d["truth"] != "none"]
    hits = [d for d in faulty if d[method]["verdict"] == d["truth"]]
    cl = [d[method].get("rel_err_classical") for d in hits]
    co = [d[method].get("rel_err_corrected") for d in hits]
    slip = [d[method].get("apparent_slip") for d in hits]
    slip = [s for s in slip if s is not None]
    conf = {t: dict.fromkeys(VERDICTS, 0) for t in FAULTS}
    for d in docs:
        t = d["truth"] if d["truth"] in conf else "none"
        v = d[method]["verdict"] if d[method]["verdict"] in VERDICTS else "error"
        conf[t][v] += 1
    med_cl, p90_cl = _stats(cl)
    med_co, p90_co = _stats(co)
    return {
        "n": n,
        "correct": correct,
        "faulty": len(faulty),
        "faulty_correct": len(hits),
        "healthy": len(healthy),
        "false_alarms": fa,
        "errors": sum(1 for d in docs if d[method]["verdict"] == "error"),
        "rel_err_classical_median": med_cl,
        "rel_err_classical_p90": p90_cl,
        "rel_err_corrected_median": med_co,
        "rel_err_corrected_p90": p90_co,
        "apparent_slip_median": float(np.median(slip)) if slip else None,
        "confusion": conf,
    }


def groups(docs: list[dict]) -> list[tuple[str, list[dict]]]:
    out = []
    names = [g for g in DATASET_ORDER if any(d["dataset"] == g for d in docs)]
    names += sorted({d["dataset"] for d in docs} - set(DATASET_ORDER))
    for g in names:
        out.append((g, [d for d in docs if d["dataset"] == g]))
    cw = [d for d in docs if d["dataset"] == "CWRU 12k DE"]
    for gr in GRADES:
        sel = [d for d in cw if d.get("grade_class") == gr]
        if sel:
            out.append((f"CWRU 12k DE, grade {gr}", sel))
    y = [d for d in cw if d.get("grade_class") in ("Y1", "Y2")]
    if y:
        out.append(("CWRU 12k DE, Y1+Y2", y))
    out.append(("all records", docs))
    return out


def print_report(docs: list[dict], summary: dict, band_label: str) -> None:
    p = print
    p("\n## Summary (tool = bearingdiag.analyze; baseline = " + band_label + ")\n")
    p(
        "| group | method | correct | false alarms (healthy) | freq. err. classical median / p90"
        " | freq. err. corrected median / p90 | median apparent slip |"
    )
    p("|---|---|---|---|---|---|---|")
    for g, _ in groups(docs):
        for m in METHODS:
            s = summary[g][m]
            err = f" ({s['errors']} errors)" if s["errors"] else ""
            p(
                f"| {g} | {m} | {s['correct']}/{s['n']}{err} | {s['false_alarms']}/{s['healthy']}"
                f" | {_pct(s['rel_err_classical_median'])} / {_pct(s['rel_err_classical_p90'])}"
                f" | {_pct(s['rel_err_corrected_median'])} / {_pct(s['rel_err_corrected_p90'])}"
                f" | {_pct(s['apparent_slip_median'])} |"
            )
    p(
        "\nFrequency error: |found fundamental / predicted − 1| over the records each method "
        "diagnosed correctly; apparent slip is relative to the corrected prediction."
    )
    p("\n## Confusion matrices (rows: truth; columns: verdict)\n")
    for g, sel in groups(docs):
        if g.startswith("all"):
            continue
        p(f"**{g}** ({len(sel)} records)\n")
        p("| truth | " + " | ".join(f"tool: {v}" for v in VERDICTS[:5]) + " | | ", end="")
        p(" | ".join(f"baseline: {v}" for v in VERDICTS[:5]) + " |")
        p("|---" * 12 + "|")
        for t in FAULTS:
            ct, cb = summary[g]["tool"]["confusion"][t], summary[g]["baseline"]["confusion"][t]
            if sum(ct.values()) == 0:
                continue
            row = [str(ct[v]) for v in VERDICTS[:5]]
            rowb = [str(cb[v]) for v in VERDICTS[:5]]
            if ct["error"] or cb["error"]:
                rowb.append(f"(errors: tool {ct['error']}, baseline {cb['error']})")
            p(f"| {t} | " + " | ".join(row) + " | | " + " | ".join(rowb) + " |")
        p("")
    p("## Per record\n")
    p(
        "| id | data set | grade | truth | tool | baseline | tool band | tool found / expected Hz"
        " | tool margin dB | baseline margin dB |"
    )
    p("|---|---|---|---|---|---|---|---|---|---|")
    for d in docs:
        t, b = d["tool"], d["baseline"]
        fam = t["verdict"] if t["verdict"] in KEY else d["truth"]
        ev = next((e for e in t.get("evidence", []) if e["fault"] == fam), None)
        evb = next((e for e in b.get("evidence", []) if e["fault"] == fam), None)
        fx = (
            f"{ev['found_hz']:.2f} / {ev['expected_hz']:.2f} ({fam})"
            if ev and ev["found_hz"] is not None
            else "–"
        )
        band = t.get("band", {}) or {}
        bandtxt = "–"
        if band.get("method"):
            c, hw = band.get("center_hz") or 0.0, (band.get("bandwidth_hz") or 0.0) / 2
            bandtxt = f"{band['method']} {c:.0f}±{hw:.0f} Hz"
        mt = f"{ev['margin_db']:.1f}" if ev and ev["margin_db"] is not None else "–"
        mb = f"{evb['margin_db']:.1f}" if evb and evb["margin_db"] is not None else "–"
        mark = lambda r: r["verdict"] + ("" if r.get("correct") else " ✗")  # noqa: E731
        p(
            f"| {d['id']} | {d['dataset']} | {d.get('grade') or ''} | {d['truth']} | {mark(t)}"
            f" | {mark(b)} | {bandtxt} | {fx} | {mt} | {mb} |"
        )
    print_disagreements(docs)
    errs = [(d["id"], m, d[m]) for d in docs for m in METHODS if d[m]["verdict"] == "error"]
    for rid, m, r in errs:
        print(f"\nERROR {rid} ({m}): {r.get('error')}\n{r.get('traceback', '')}", file=sys.stderr)


def _family_text(r: dict, fam: str) -> str:
    ev = next((e for e in r.get("evidence", []) if e["fault"] == fam), None)
    if ev is None:
        return "not tested"
    ms = "/".join("–" if m is None else f"{m:.1f}" for m in ev["harmonic_margins_db"])
    thr = ev.get("threshold_db")
    found = "–" if ev["found_hz"] is None else f"{ev['found_hz']:.2f} Hz"
    txt = (
        f"{fam}: found {found} (expected {ev['expected_hz']:.2f}), harmonics 1/2/3 "
        f"{ms} dB over the floor (threshold {thr:.1f} dB)"
        if thr is not None
        else f"{fam}: found {found}"
    )
    txt += ", detected" if ev["detected"] else ", not detected"
    if ev.get("band_method"):
        txt += f" in the {ev['band_method']} band"
    if ev.get("explained_by"):
        txt += f", explained by {ev['explained_by']}"
    if ev.get("notes"):
        txt += "; " + "; ".join(ev["notes"])
    return txt


def print_disagreements(docs: list[dict]) -> None:
    """Records where exactly one method is right, with the evidence that decided it."""
    dis = [d for d in docs if bool(d["tool"].get("correct")) != bool(d["baseline"].get("correct"))]
    print("\n## Where the tool and the baseline disagree on correctness\n")
    if not dis:
        print("None: on every record both are right or both are wrong.")
        return
    for d in dis:
        t, b = d["tool"], d["baseline"]
        who = "tool right, baseline wrong" if t.get("correct") else "BASELINE right, tool wrong"
        print(f"- **{d['id']}** ({d['dataset']}, truth {d['truth']}): {who}.")
        for name, r in (("tool", t), ("baseline", b)):
            fams = [d["truth"]] if d["truth"] != "none" else []
            if r["verdict"] not in ("none", "error", d["truth"]):
                fams.append(r["verdict"])
            extra = ""
            if name == "tool" and r.get("band"):
                bd = r["band"]
                z = bd.get("impulsive_z")
                extra = f" [shown band {bd.get('method')}, impulsive z {z:.1f}]" if z else ""
            parts = "; ".join(_family_text(r, f) for f in fams) or "no family detected"
            print(f"  - {name} says {r['verdict']}{extra}: {parts}")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument(
        "--data",
        action="append",
        type=Path,
        help="folder laid out like ../shared/data/real (repeatable; default that folder)",
    )
    ap.add_argument("--out", type=Path, help="write per-file results as JSON here")
    ap.add_argument("--limit", type=int, help="only the first N records (smoke tests)")
    ap.add_argument("--ids", nargs="*", help="only these record ids")
    ap.add_argument(
        "--baseline-band",
        nargs=2,
        type=float,
        metavar=("F1", "F2"),
        help="fixed demodulation band of the baseline (Hz); default the full band 0–fs/2",
    )
    ap.add_argument(
        "--opt", action="append", metavar="KEY=VALUE", help="analyze() option (ablations)"
    )
    args = ap.parse_args(argv)
    from accuracy_sim import parse_options

    import bearingdiag

    OPTIONS.update(parse_options(args.opt))
    dirs = args.data or [default_data_dir()]
    todo = []
    for d in dirs:
        if not d.is_dir():
            ap.error(f"--data {d}: not a folder")
        grades = read_grades(d)
        todo += [(d, r, grades) for r in read_index(d)]
    if args.ids:
        todo = [t for t in todo if t[1]["id"] in set(args.ids)]
    if args.limit is not None:
        todo = todo[: args.limit]
    band = tuple(args.baseline_band) if args.baseline_band else None
    band_label = (
        f"SES of the raw signal in the fixed band {band[0]:g}–{band[1]:g} Hz, same §4.6 rule"
        if band
        else bl.NAME
    )
    t0 = time.perf_counter()
    docs = []
    for i, (d, row, grades) in enumerate(todo, 1):
        doc = run_record(d, row, grades, band)
        docs.append(doc)
        tt = doc["tool"].get("seconds")
        print(
            f"[{i}/{len(todo)}] {doc['id']}: truth {doc['truth']}, tool {doc['tool']['verdict']}, "
            f"baseline {doc['baseline']['verdict']}" + (f" ({tt:.2f} s)" if tt else ""),
            file=sys.stderr,
        )
    elapsed = time.perf_counter() - t0
    summary = {g: {m: summarise(sel, m) for m in METHODS} for g, sel in groups(docs)}
    now = _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d %H:%M UTC")
    print(
        f"# bearingdiag {bearingdiag.__version__} (git {git_commit() or '?'}), {now}: "
        f"{len(docs)} recordings from {', '.join(rel(d) for d in dirs)} in {elapsed:.1f} s"
    )
    print_report(docs, summary, band_label)
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        out = {
            "schema": "bearingdiag.validation.real/1",
            "version": bearingdiag.__version__,
            "git": git_commit(),
            "date": now,
            "data": [rel(d) for d in dirs],
            "baseline": band_label,
            "elapsed_s": elapsed,
            "summary": summary,
            "files": docs,
        }
        args.out.write_text(json.dumps(out, indent=1, default=_json_default) + "\n")
        print(f"\nper-file results: {args.out}")
    return 0


def _json_default(o: Any) -> Any:
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    return str(o)


if __name__ == "__main__":
    sys.exit(main())
