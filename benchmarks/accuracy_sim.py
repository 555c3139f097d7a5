"""Detection accuracy of ``bearingdiag.analyze`` on simulated records, against a baseline.

Run (from the repository root)::

    python benchmarks/accuracy_sim.py --quick            # 128 + 88 cases, ~2 min on 2 cores
    python benchmarks/accuracy_sim.py                    # 546 + 432 cases, ~15-25 min
    python benchmarks/accuracy_sim.py --quick --out sim.json --jobs 2
    python benchmarks/accuracy_sim.py --quick --groups-only          # the realistic groups only
    python benchmarks/accuracy_sim.py --quick --groups               # the 6205 grid only
    python benchmarks/accuracy_sim.py --quick --groups drift geometry

Every case is simulated with the 5-DOF model (``bearingdiag.sim.run.simulate``, SKF 6205 at
1797 rpm, preset ``cwru6205``, seeded) and then diagnosed twice on the same samples:

* the tool: ``analyze(recording, "skf-6205", rpm=1797, radial_load_n=F_r, clearance_um=P_d)``
  (the operating point a user with a tachometer and the bearing's data would give), and
* the baseline (``benchmarks/baseline.py``): the SES of the raw signal over the full band with
  the same §4.6 decision rule at the same corrected frequencies.

The grid is fault type (outer, inner, ball, and healthy) × defect width × diametral clearance
× radial load × SNR (dB, against the RMS of the noise-free record) × seed. The script prints
the accuracy per SNR level and fault type for both methods, the SNR at which each fault type
falls below 90 %, false alarms on the healthy cases, the accuracy per grid factor, and the
frequency error of the correct detections against the classical and the corrected prediction.

Then the **realistic groups** (issue 14.6; models, levels and references in
``benchmarks/_sim_groups.py``): speed drift of 1–3 % within a 3 s record (both methods given only
the mean rpm; the tool's ``operating.speed_profile.domain`` says whether it moved to orders), a
gear mesh with its sidebands, random impacts, imbalance and misalignment patterns, other
bearing geometries (the catalog's railway axlebox bearings included) and 12 kHz sampling. Each
group has healthy cases with the same interference (false-alarm checks); the script prints tool
vs baseline per group, variant and SNR, and a confidence-calibration table (calls made at
confidence ≥ 0.9 / 0.7 / 0.5: fraction right) for the grid, the groups and both.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import itertools
import json
import os
import sys
import time
import traceback
import zlib
from pathlib import Path
from typing import Any, NoReturn

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))
# The checkout this script sits in, before any installed copy: the figures are labelled with
# its commit (git_commit()), so they must come from its code.
sys.path.insert(0, str(ROOT))

import _sim_groups as sg  # noqa: E402  (benchmarks/_sim_groups.py)
import baseline as bl  # noqa: E402  (benchmarks/baseline.py)
from _common import evidence_doc, finite, git_commit, run_cases  # noqa: E402

BEARING = "skf-6205"
RPM = 1797.0
FAULTS = ("outer", "inner", "ball")
VERDICTS = ("none", "outer", "inner", "ball", "cage", "error")
KEY = {"outer": "bpfo", "inner": "bpfi", "ball": "bdf", "cage": "ftf"}
METHODS = ("tool", "baseline")
TARGET = 0.90
GROUPS = tuple(sg.VARIANTS)

GRIDS: dict[str, dict[str, Any]] = {
    # A few minutes on one core: every factor at two levels, one seed, 1 s records.
    "quick": {
        "width_mm": (0.1778, 0.5334),
        "clearance_um": (5.0, 50.0),
        "load_n": (500.0, 2000.0),
        "snr_db": (0.0, -5.0, -10.0, -15.0),
        "seeds": 1,
        "healthy_seeds": 2,
        "duration_s": 1.0,
    },
    # The published grid: three widths and clearances, two loads, seven SNR levels, 2 s
    # records (the cage family is then tested); every case has its own seed.
    "full": {
        "width_mm": (0.1778, 0.3556, 0.5334),
        "clearance_um": (5.0, 20.0, 50.0),
        "load_n": (500.0, 2000.0),
        "snr_db": (10.0, 0.0, -5.0, -8.0, -10.0, -12.0, -15.0),
        "seeds": 1,
        "healthy_seeds": 4,
        "duration_s": 2.0,
    },
}


def make_cases(grid: dict[str, Any], faults=FAULTS) -> list[dict[str, Any]]:
    """The grid as a list of cases; each case's seed is a stable hash of its parameters."""
    cases = []
    for fault in (*faults, "none"):
        widths = grid["width_mm"] if fault != "none" else (None,)
        n_seeds = grid["seeds"] if fault != "none" else grid["healthy_seeds"]
        for w, c, f_r, snr, s in itertools.product(
            widths, grid["clearance_um"], grid["load_n"], grid["snr_db"], range(n_seeds)
        ):
            tag = f"{fault}|{w}|{c}|{f_r}|{snr}|{s}"
            cases.append(
                {
                    "fault": fault,
                    "width_mm": w,
                    "clearance_um": c,
                    "load_n": f_r,
                    "snr_db": snr,
                    "seed": zlib.crc32(tag.encode()) & 0x7FFFFFFF,
                    "duration_s": grid["duration_s"],
                }
            )
    return cases


def _freq_err(verdict: str, evs: list[dict], classical: dict, corrected: dict) -> dict:
    out: dict[str, Any] = {"rel_err_classical": None, "rel_err_corrected": None}
    if verdict not in KEY:
        return out
    ev = next((e for e in evs if e["fault"] == verdict), None)
    if ev is None or ev["found_hz"] is None:
        return out
    k = KEY[verdict] + "_hz"
    out["found_hz"] = ev["found_hz"]
    out["rel_err_classical"] = ev["found_hz"] / classical[k] - 1.0
    out["rel_err_corrected"] = ev["found_hz"] / corrected[k] - 1.0
    return out


def parse_options(items: list[str] | None) -> dict[str, Any]:
    """``KEY=VALUE`` pairs (VALUE parsed as YAML) for ``analyze(**options)`` ablations.

    ``detection.FIELD=VALUE`` sets a field of the DetectionConfig and
    ``detection.joint.FIELD=VALUE`` one of its JointConfig (any depth): the dotted keys become
    the nested mapping a configuration YAML holds, validated by the library's own
    configuration (unset fields keep their defaults; a misspelt or bad one is one line).
    """
    import yaml

    from bearingdiag.diagnose.config import AnalysisConfig
    from bearingdiag.errors import ConfigError

    out: dict[str, Any] = {}
    det: dict[str, Any] = {}
    for it in items or []:
        k, sep, v = it.partition("=")
        if not sep:
            _bad_option(f"--opt {it!r}: expected KEY=VALUE")
        head, _, rest = k.strip().partition(".")
        if head != "detection" or not rest:
            out[k.strip()] = yaml.safe_load(v)
            continue
        *path, leaf = rest.split(".")
        node = det
        for part in path:
            node = node.setdefault(part, {})
        node[leaf] = yaml.safe_load(v)
    if det:
        try:
            out["detection"] = AnalysisConfig().override(detection=det).detection
        except ConfigError as exc:
            _bad_option(f"--opt: {exc}")
    return out


def _bad_option(message: str) -> NoReturn:
    """Bad input: one line on stderr and exit code 2 (the project's rule for every command)."""
    print(message, file=sys.stderr)
    raise SystemExit(2)


def run_case(case: dict[str, Any]) -> dict[str, Any]:
    """Simulate one case and diagnose it with both methods (runs in a worker process)."""
    from bearingdiag.bearing.corrected import corrected_frequencies
    from bearingdiag.bearing.geometry import load_bearing
    from bearingdiag.diagnose.pipeline import analyze
    from bearingdiag.io import Recording
    from bearingdiag.sim.run import simulate

    doc: dict[str, Any] = {**case}
    bearing_name = case.get("bearing", BEARING)
    rpm = case.get("rpm", RPM)
    t0 = time.perf_counter()
    try:
        if "group" in case:
            import _sim_groups as sg

            sim = simulate(**sg.sim_kwargs(case))
            x, rpm = sg.make_signal(case, sim)
        else:
            kw: dict[str, Any] = {}
            if case["width_mm"] is not None:
                kw["defect_width_mm"] = case["width_mm"]
            sim = simulate(
                bearing=BEARING,
                rpm=RPM,
                fault=case["fault"],
                clearance_um=case["clearance_um"],
                radial_load_n=case["load_n"],
                duration_s=case["duration_s"],
                snr_db=case["snr_db"],
                seed=case["seed"],
                **kw,
            )
            x = sim.x
    except Exception as exc:
        doc["sim_error"] = f"{type(exc).__name__}: {exc}"
        doc["traceback"] = traceback.format_exc()
        for m in METHODS:
            doc[m] = {"verdict": "error", "correct": False}
        return doc
    doc["sim_s"] = time.perf_counter() - t0
    rec = Recording(x=x, fs=sim.fs, unit=sim.unit, source=f"sim seed {case['seed']}")
    bearing = load_bearing(bearing_name)
    fr = corrected_frequencies(
        bearing, rpm, radial_load_n=case["load_n"], clearance_um=case["clearance_um"]
    ).as_dict()
    cl = {k: float(v) for k, v in fr["classical"].items() if k.endswith("_hz")}
    co = {k: float(v) for k, v in fr["corrected"].items() if k.endswith("_hz")}
    try:
        t1 = time.perf_counter()
        res = analyze(
            rec,
            bearing,
            rpm=rpm,
            radial_load_n=case["load_n"],
            clearance_um=case["clearance_um"],
            keep_artifacts=False,
            **case.get("options", {}),
        )
        evs = [evidence_doc(e) for e in res.evidence]
        tcl = {k: float(v) for k, v in vars(res.frequencies.classical).items() if k.endswith("_hz")}
        tco = {k: float(v) for k, v in vars(res.frequencies.corrected).items() if k.endswith("_hz")}
        prof = res.operating.speed_profile
        doc["tool"] = {
            "verdict": res.diagnosis.fault,
            "confidence": finite(res.diagnosis.confidence),
            "rpm": finite(res.operating.rpm),
            "domain": getattr(prof, "domain", None) if prof is not None else None,
            "band": res.band.method,
            "impulsive_z": finite(res.band.impulsive_z),
            "evidence": evs,
            **_freq_err(res.diagnosis.fault, evs, tcl, tco),
            "seconds": time.perf_counter() - t1,
        }
    except Exception as exc:
        doc["tool"] = {
            "verdict": "error",
            "error": f"{type(exc).__name__}: {exc}",
            "traceback": traceback.format_exc(),
        }
    try:
        t2 = time.perf_counter()
        b = bl.baseline_diagnose(x, sim.fs, co)
        evs = [evidence_doc(e) for e in b.evidence]
        doc["baseline"] = {
            "verdict": b.fault,
            "evidence": evs,
            **_freq_err(b.fault, evs, cl, co),
            "seconds": time.perf_counter() - t2,
        }
    except Exception as exc:
        doc["baseline"] = {
            "verdict": "error",
            "error": f"{type(exc).__name__}: {exc}",
            "traceback": traceback.format_exc(),
        }
    for m in METHODS:
        doc[m]["correct"] = doc[m]["verdict"] == case["fault"]
    return doc


# ---------------------------------------------------------------------------------- summary
def _acc(sel: list[dict], m: str) -> tuple[int, int]:
    return sum(1 for d in sel if d[m]["correct"]), len(sel)


def _cell(sel: list[dict], m: str) -> str:
    k, n = _acc(sel, m)
    return f"{100 * k / n:.0f} % ({k}/{n})" if n else "–"


def falls_below(docs: list[dict], fault: str, m: str, snrs: list[float]) -> dict[str, Any]:
    """The highest SNR at which accuracy drops below 90 %, and the lowest one still above."""
    last_ok = None
    for snr in sorted(snrs, reverse=True):
        k, n = _acc([d for d in docs if d["fault"] == fault and d["snr_db"] == snr], m)
        if n and k / n < TARGET:
            return {"below_at_db": snr, "last_at_or_above_db": last_ok}
        last_ok = snr
    return {"below_at_db": None, "last_at_or_above_db": last_ok}


def _fb_text(fb: dict[str, Any]) -> str:
    if fb["below_at_db"] is None:
        return f"never (≥ 90 % down to {fb['last_at_or_above_db']:g} dB)"
    ok = fb["last_at_or_above_db"]
    tail = f"; ≥ 90 % at {ok:g} dB" if ok is not None else "; below at every SNR"
    return f"{fb['below_at_db']:g} dB{tail}"


def summarise(docs: list[dict], snrs: list[float]) -> dict[str, Any]:
    out: dict[str, Any] = {"per_snr": {}, "falls_below_90": {}, "false_alarms": {}, "freq": {}}
    for m in METHODS:
        out["per_snr"][m] = {
            str(snr): {
                f: _acc([d for d in docs if d["fault"] == f and d["snr_db"] == snr], m)
                for f in (*FAULTS, "none")
            }
            for snr in snrs
        }
        out["falls_below_90"][m] = {f: falls_below(docs, f, m, snrs) for f in FAULTS}
        healthy = [d for d in docs if d["fault"] == "none"]
        out["false_alarms"][m] = {
            "alarms": sum(1 for d in healthy if d[m]["verdict"] not in ("none", "error")),
            "healthy": len(healthy),
            "verdicts": {
                v: sum(1 for d in healthy if d[m]["verdict"] == v) for v in VERDICTS if v != "none"
            },
        }
        hits = [d for d in docs if d["fault"] != "none" and d[m]["correct"]]
        fq = {}
        for key in ("rel_err_classical", "rel_err_corrected"):
            v = [abs(d[m][key]) for d in hits if d[m].get(key) is not None]
            fq[key] = (float(np.median(v)), float(np.percentile(v, 90))) if v else (None, None)
        out["freq"][m] = fq
    return out


def _pct(v: float | None) -> str:
    return "–" if v is None else f"{100 * v:.2f} %"


def print_report(docs: list[dict], summary: dict, grid_name: str, grid: dict) -> None:
    p = print
    snrs = list(grid["snr_db"])
    p("\n## Accuracy per SNR (tool | baseline)\n")
    heads = [f"{f} fault" for f in FAULTS] + ["healthy (correct 'none')", "all faulty"]
    p("| SNR dB | " + " | ".join(heads) + " |")
    p("|---" * (len(heads) + 1) + "|")
    for snr in snrs:
        at = [d for d in docs if d["snr_db"] == snr]
        cells = []
        for f in (*FAULTS, "none"):
            sel = [d for d in at if d["fault"] == f]
            cells.append(f"{_cell(sel, 'tool')} \\| {_cell(sel, 'baseline')}")
        sel = [d for d in at if d["fault"] != "none"]
        cells.append(f"{_cell(sel, 'tool')} \\| {_cell(sel, 'baseline')}")
        p(f"| {snr:g} | " + " | ".join(cells) + " |")
    p("\n## SNR at which each fault type falls below 90 % (highest SNR below; scanned downwards)\n")
    p("| fault | tool | baseline |")
    p("|---|---|---|")
    for f in FAULTS:
        t = _fb_text(summary["falls_below_90"]["tool"][f])
        b = _fb_text(summary["falls_below_90"]["baseline"][f])
        p(f"| {f} | {t} | {b} |")
    widths = sorted({d["width_mm"] for d in docs if d["width_mm"] is not None})
    if len(widths) > 1:
        p("\n## The same, per defect width (tool | baseline)\n")
        p("| fault | " + " | ".join(f"{w:g} mm" for w in widths) + " |")
        p("|---" * (len(widths) + 1) + "|")
        for f in FAULTS:
            cells = []
            for w in widths:
                sel = [d for d in docs if d["width_mm"] == w]
                t = _fb_text(falls_below(sel, f, "tool", snrs))
                b = _fb_text(falls_below(sel, f, "baseline", snrs))
                cells.append(f"{t} \\| {b}")
            p(f"| {f} | " + " | ".join(cells) + " |")
    p("\n## False alarms on healthy cases\n")
    p(
        "Healthy records carry noise at the stated SNR against their own RMS, i.e. against the "
        "varying-compliance vibration of the loaded healthy bearing, which has lines at BPFO: "
        "a hard negative.\n"
    )
    p("| method | false alarms | verdicts |")
    p("|---|---|---|")
    for m in METHODS:
        fa = summary["false_alarms"][m]
        vv = ", ".join(f"{k} {v}" for k, v in fa["verdicts"].items() if v) or "–"
        p(f"| {m} | {fa['alarms']}/{fa['healthy']} | {vv} |")
    p("\n## Accuracy per grid factor, faulty cases, all SNR levels (tool | baseline)\n")
    faulty = [d for d in docs if d["fault"] != "none"]
    for key, label in (
        ("width_mm", "defect width mm"),
        ("clearance_um", "clearance µm"),
        ("load_n", "radial load N"),
    ):
        vals = sorted({d[key] for d in faulty})
        p(f"| {label} | " + " | ".join(f"{v:g}" for v in vals) + " |")
        p("|---" * (len(vals) + 1) + "|")
        for f in FAULTS:
            cells = []
            for v in vals:
                sel = [d for d in faulty if d["fault"] == f and d[key] == v]
                cells.append(f"{_cell(sel, 'tool')} \\| {_cell(sel, 'baseline')}")
            p(f"| {f} | " + " | ".join(cells) + " |")
        p("")
    p("## Confusion (rows: truth; columns: verdict), all SNR levels\n")
    p("| truth | " + " | ".join(f"tool: {v}" for v in VERDICTS) + " | | ", end="")
    p(" | ".join(f"baseline: {v}" for v in VERDICTS) + " |")
    p("|---" * (2 * len(VERDICTS) + 2) + "|")
    for f in (*FAULTS, "none"):
        sel = [d for d in docs if d["fault"] == f]
        ct = [str(sum(1 for d in sel if d["tool"]["verdict"] == v)) for v in VERDICTS]
        cb = [str(sum(1 for d in sel if d["baseline"]["verdict"] == v)) for v in VERDICTS]
        p(f"| {f} | " + " | ".join(ct) + " | | " + " | ".join(cb) + " |")
    p("\n## Confidence calibration of the tool's fault calls (issue 14.5)\n")
    p("| confidence | calls | right | share right |")
    p("|---|---|---|---|")
    calls = [d for d in docs if d["tool"]["verdict"] not in ("none", "error", "unknown")]
    for lo, hi in ((0.0, 0.5), (0.5, 0.9), (0.9, 1.01)):
        sel = [d for d in calls if lo <= (d["tool"].get("confidence") or 0.0) < hi]
        k = sum(1 for d in sel if d["tool"]["correct"])
        share = f"{100 * k / len(sel):.0f} %" if sel else "–"
        p(f"| {lo:g}–{min(hi, 1.0):g} | {len(sel)} | {k} | {share} |")
    p("\n## Frequency error of the correct detections (|found / predicted − 1|, median / p90)\n")
    p("| method | vs classical | vs corrected |")
    p("|---|---|---|")
    for m in METHODS:
        fq = summary["freq"][m]
        cl, co = fq["rel_err_classical"], fq["rel_err_corrected"]
        p(f"| {m} | {_pct(cl[0])} / {_pct(cl[1])} | {_pct(co[0])} / {_pct(co[1])} |")
    errs = [d for d in docs if any(d[m]["verdict"] == "error" for m in METHODS)]
    if errs:
        p(f"\n{len(errs)} case(s) raised errors; see stderr and the JSON.")
    for d in errs[:5]:
        msg = d.get("sim_error") or d["tool"].get("error") or d["baseline"].get("error")
        tb = d.get("traceback") or d["tool"].get("traceback") or d["baseline"].get("traceback")
        print(f"ERROR in case {d}: {msg}\n{tb}", file=sys.stderr)


def print_groups(docs: list[dict]) -> None:
    """Per group, variant and SNR: tool vs baseline on the faulty and the healthy cases."""
    p = print
    p("\n## What real machines add (issue 14.6): per group and SNR (tool | baseline)\n")
    p(
        "Models and references: `benchmarks/_sim_groups.py`. SNR against the RMS of the "
        "noise-free bearing record; healthy cases carry the same interference (false-alarm "
        "checks). `order` counts the tool's analyses that ran in the order domain.\n"
    )
    p("| group | variant | SNR dB | faults right | false alarms on healthy | order domain |")
    p("|---|---|---|---|---|---|")
    keys = []
    for d in docs:
        k = (d["group"], d["variant"], d["snr_db"])
        if k not in keys:
            keys.append(k)
    for g, v, snr in keys:
        sel = [d for d in docs if (d["group"], d["variant"], d["snr_db"]) == (g, v, snr)]
        faulty = [d for d in sel if d["fault"] != "none"]
        healthy = [d for d in sel if d["fault"] == "none"]
        fa = [
            f"{sum(1 for d in healthy if d[m]['verdict'] not in ('none', 'error'))}/{len(healthy)}"
            for m in METHODS
        ]
        od = sum(1 for d in sel if d["tool"].get("domain") == "order")
        p(
            f"| {g} | {v} | {snr:g} | {_cell(faulty, 'tool')} \\| {_cell(faulty, 'baseline')} "
            f"| {fa[0]} \\| {fa[1]} | {od}/{len(sel)} |"
        )
    p("\n### Per group, all SNR levels (tool | baseline)\n")
    p("| group | outer | inner | ball | all faults | false alarms |")
    p("|---|---|---|---|---|---|")
    for g in dict.fromkeys(d["group"] for d in docs):
        sel = [d for d in docs if d["group"] == g]
        cells = [
            f"{_cell([d for d in sel if d['fault'] == f], 'tool')} \\| "
            f"{_cell([d for d in sel if d['fault'] == f], 'baseline')}"
            for f in FAULTS
        ]
        faulty = [d for d in sel if d["fault"] != "none"]
        healthy = [d for d in sel if d["fault"] == "none"]
        fa = [sum(1 for d in healthy if d[m]["verdict"] not in ("none", "error")) for m in METHODS]
        p(
            f"| {g} | " + " | ".join(cells) + f" | {_cell(faulty, 'tool')} \\| "
            f"{_cell(faulty, 'baseline')} | {fa[0]}/{len(healthy)} \\| {fa[1]}/{len(healthy)} |"
        )


def print_calibration(docs: list[dict], title: str) -> None:
    """Calls made at confidence >= 0.9 / 0.7 / 0.5 / any: how many were right (issue 14.5)."""
    p = print
    p(f"\n## Confidence calibration of the tool's fault calls: {title}\n")
    p(
        "A call is a verdict other than none/unknown/error; right = the simulated fault "
        "(a call on a healthy case is wrong). Target: ≥ 90 % right at confidence ≥ 0.9.\n"
    )
    p("| confidence | calls | right | fraction right |")
    p("|---|---|---|---|")
    calls = [d for d in docs if d["tool"]["verdict"] not in ("none", "error", "unknown")]
    for lo in (0.9, 0.7, 0.5, 0.0):
        sel = [d for d in calls if (d["tool"].get("confidence") or 0.0) >= lo]
        k = sum(1 for d in sel if d["tool"]["correct"])
        share = f"{k / len(sel):.2f}" if sel else "–"
        p(f"| ≥ {lo:g} | {len(sel)} | {k} | {share} |")


def _json_default(o: Any) -> Any:
    """``--opt detection.FIELD=…`` puts a DetectionConfig into the cases: write its fields."""
    import dataclasses

    if dataclasses.is_dataclass(o) and not isinstance(o, type):
        return dataclasses.asdict(o)
    raise TypeError(f"Object of type {type(o).__name__} is not JSON serializable")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--quick", action="store_true", help="the small grid (a few minutes)")
    g.add_argument("--full", action="store_true", help="the full grid (the default)")
    ap.add_argument("--out", type=Path, help="write per-case results as JSON here")
    ap.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1), help="processes")
    ap.add_argument("--limit", type=int, help="only the first N cases per fault type (smoke)")
    ap.add_argument("--duration", type=float, help="override the record length (s)")
    ap.add_argument("--snr", type=float, nargs="+", help="override the SNR levels (dB)")
    ap.add_argument("--faults", nargs="+", choices=FAULTS, help="fault types (default all)")
    ap.add_argument(
        "--opt", action="append", metavar="KEY=VALUE", help="analyze() option (ablations)"
    )
    ap.add_argument(
        "--groups",
        nargs="*",
        choices=GROUPS,
        help="realistic groups to add (default all; give none to run the SKF 6205 grid only)",
    )
    ap.add_argument(
        "--groups-only", action="store_true", help="only the realistic groups, not the grid"
    )
    args = ap.parse_args(argv)
    import bearingdiag

    name = "quick" if args.quick else "full"
    grid = dict(GRIDS[name])
    if args.duration:
        grid["duration_s"] = args.duration
    if args.snr:
        grid["snr_db"] = tuple(args.snr)
    faults = tuple(args.faults) if args.faults else FAULTS
    cases = [] if args.groups_only else make_cases(grid, faults)
    groups = GROUPS if args.groups is None else tuple(args.groups)
    cases += sg.group_cases(name, faults, groups)
    if args.limit is not None:
        by: dict[tuple, list] = {}
        for c in cases:
            by.setdefault((c.get("group"), c["fault"]), []).append(c)
        cases = [c for v in by.values() for c in v[: args.limit]]
    options = parse_options(args.opt)
    if options:
        cases = [{**c, "options": options} for c in cases]
    t0 = time.perf_counter()
    docs = run_cases(run_case, cases, args.jobs, chunksize=4, reports=20)
    n = len(cases)
    elapsed = time.perf_counter() - t0
    snrs = list(grid["snr_db"])
    grid_docs = [d for d in docs if "group" not in d]
    group_docs = [d for d in docs if "group" in d]
    summary = summarise(grid_docs, snrs) if grid_docs else {}
    now = _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d %H:%M UTC")
    print(
        f"# bearingdiag {bearingdiag.__version__} (git {git_commit() or '?'}), {now}: "
        f"{name} grid, {n} simulated cases ({BEARING}, {RPM:g} rpm, {grid['duration_s']:g} s "
        f"at 50 kHz) in {elapsed:.0f} s with {args.jobs} process(es)"
    )
    print(
        f"grid: widths {list(grid['width_mm'])} mm, clearances {list(grid['clearance_um'])} µm, "
        f"loads {list(grid['load_n'])} N, SNR {snrs} dB, {grid['seeds']} seed(s) per faulty "
        f"case, {grid['healthy_seeds']} per healthy case"
    )
    print(f"baseline: {bl.NAME}")
    if grid_docs:
        print_report(grid_docs, summary, name, grid)
    if group_docs:
        gg = sg.GROUP_GRID[name]
        print(
            f"\ngroups: {', '.join(groups)}; SNR {list(gg['snr_db'])} dB, {gg['seeds']} seed(s) "
            f"per faulty case, {gg['healthy_seeds']} per healthy case, {gg['duration_s']:g} s "
            "records (drift: 3 s), defect width 0.1778 mm, 1000 N, 20 µm unless stated"
        )
        print_groups(group_docs)
    if grid_docs:
        print_calibration(grid_docs, "SKF 6205 grid")
    if group_docs:
        print_calibration(group_docs, "realistic groups")
        print_calibration(docs, "everything above")
    errs = [d for d in group_docs if any(d[m]["verdict"] == "error" for m in METHODS)]
    if errs:
        print(f"\n{len(errs)} group case(s) raised errors; see stderr and the JSON.")
    for d in errs[:5]:
        msg = d.get("sim_error") or d["tool"].get("error") or d["baseline"].get("error")
        tb = d.get("traceback") or d["tool"].get("traceback") or d["baseline"].get("traceback")
        print(f"ERROR in case {d.get('group')} {d['fault']}: {msg}\n{tb}", file=sys.stderr)
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        out = {
            "schema": "bearingdiag.validation.sim/1",
            "version": bearingdiag.__version__,
            "git": git_commit(),
            "date": now,
            "grid_name": name,
            "grid": {k: list(v) if isinstance(v, tuple) else v for k, v in grid.items()},
            "bearing": BEARING,
            "rpm": RPM,
            "baseline": bl.NAME,
            "elapsed_s": elapsed,
            "summary": summary,
            "cases": docs,
        }
        args.out.write_text(json.dumps(out, indent=1, default=_json_default) + "\n")
        print(f"\nper-case results: {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
