"""Detection accuracy of ``bearingdiag.analyze`` on an **independent** signal model, against the
baseline (issue 14: an out-of-sample check that shares nothing with the 5-DOF simulator).

Run (from the repository root)::

    python benchmarks/accuracy_model.py --quick            # 216 records, ~1-2 min on 2 cores
    python benchmarks/accuracy_model.py --quick --seed 7   # the same design, other draws
    python benchmarks/accuracy_model.py                    # 648 records
    python benchmarks/accuracy_model.py --quick --out model.json   # per-record JSON evidence
    python benchmarks/accuracy_model.py --healthy-vc       # 96 healthy loaded bearings with
                                                           # varying compliance + outer twins

The records come from ``benchmarks/_phenom.py`` (McFadden & Smith 1984; Antoni & Randall 2003;
Randall & Antoni 2011 §2; Antoni 2007; its docstring defines every part and the SNR: fault-signal
power over white-noise power, full band). Four catalog bearings — SKF 6205 deep-groove ball,
NSK 7314 B angular-contact ball, 32208 tapered roller and the FAG 807811 double-row tapered-roller
railway axlebox unit — at speeds drawn in their range, 12 or 50 kHz, 3–10 s, with one kind of
interference per record (clean, imbalance, misalignment, looseness, gear mesh, Poisson impacts)
and a slow 1–3 % speed drift in about half of them. Healthy records carry the same interference.

Each record is diagnosed twice on the same samples:

* the tool: ``analyze(recording, bearing, rpm=mean rpm)`` — the bearing and a one-number speed,
  no load, no clearance, as a user would give them (the drift is left for the tool to find);
* the baseline (``benchmarks/baseline.py``): the SES of the raw signal over the full band with
  the per-line §4.6 rule at the frequencies the tool predicts from the same inputs.

Printed: right family per SNR × fault, detection rate (any fault called on a faulty record),
false alarms on the healthy records per interference kind, the same per bearing / fs / drift,
the calibration of the tool's calls at confidence ≥ 0.9, and the tool's failures grouped by
the mechanism its own evidence names (notes, p-values, bands, speed reason).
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
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))
sys.path.insert(0, str(ROOT))  # this checkout's code, which git_commit() labels

import _phenom as ph  # noqa: E402  (benchmarks/_phenom.py)
import baseline as bl  # noqa: E402  (benchmarks/baseline.py)
from _common import evidence_doc, finite, git_commit, run_cases  # noqa: E402
from accuracy_sim import _cell, print_calibration  # noqa: E402

#: catalog bearing → shaft speed range (rpm) of its typical use
BEARINGS: dict[str, tuple[float, float]] = {
    "skf-6205": (900.0, 3000.0),
    "nsk-7314b": (600.0, 1800.0),
    "trb-32208": (600.0, 1800.0),
    "fag-807811": (300.0, 1200.0),  # railway axlebox: ≈ 50–210 km/h on 0.92 m wheels
}
FAULTS = ph.FAULTS
METHODS = ("tool", "baseline")
VERDICTS = ("none", "outer", "inner", "ball", "cage", "unknown", "error")
DESIGNS: dict[str, dict[str, Any]] = {
    # faulty: bearings × faults × SNR × reps (interference kinds cycled); healthy: bearings ×
    # interference kinds × healthy SNR × healthy seeds
    "quick": {
        "snr_db": (10.0, 0.0, -5.0, -10.0, -15.0, -20.0, -25.0),
        "reps": 2,
        "healthy_snr_db": (10.0, -10.0),
        "healthy_seeds": 1,
        "duration_s": (3.0, 10.0),
    },
    "full": {
        "snr_db": (10.0, 0.0, -5.0, -10.0, -15.0, -20.0, -25.0),
        "reps": 6,
        "healthy_snr_db": (10.0, -5.0, -20.0),
        "healthy_seeds": 2,
        "duration_s": (3.0, 10.0),
    },
}


def make_cases(design: dict[str, Any], seed: int) -> list[dict[str, Any]]:
    """The records as dicts of parameters; the drawn ones come from a stable hash of the case
    and ``seed`` (fs and drift are drawn 50/50). Interference kinds are assigned, not drawn:
    within every (fault, SNR) cell each kind occurs ⌊n/6⌋ or ⌈n/6⌉ times over its n
    (bearing, rep) slots, and within every (bearing, fault) cell likewise over SNR × reps, so
    per-SNR and per-fault cells are comparable. (Until session 16's review the assignment
    ``(3·bearing + fault + SNR + 3·rep) mod 6`` met only 2 of the 6 kinds per (fault, SNR)
    cell.) Healthy records cross every kind with every bearing and SNR."""
    cases: list[dict[str, Any]] = []
    kinds = ph.INTERFERENCE

    def add(tag: str, bearing: str, fault: str, snr: float, kind: str) -> None:
        s = zlib.crc32(f"{tag}|{seed}".encode()) & 0x7FFFFFFF
        rng = np.random.default_rng(s)
        fs = float(rng.choice((12_000.0, 50_000.0)))
        drift = bool(rng.uniform() < 0.5)
        p = ph.draw_params(
            rng,
            bearing=bearing,
            fault=fault,
            rpm_range=BEARINGS[bearing],
            fs=fs,
            snr_db=snr,
            interference=kind,
            drift=drift,
            duration_range=design["duration_s"],
            seed=s,
        )
        cases.append({"params": p})

    for (bi, b), (fi, f), (si, snr), r in itertools.product(
        enumerate(BEARINGS), enumerate(FAULTS), enumerate(design["snr_db"]), range(design["reps"])
    ):
        # consecutive (bearing, rep) slots of one (fault, SNR) cell take consecutive kinds, so
        # each cell meets every kind as evenly as its size allows (quick: 8 slots, each kind 1–2
        # times; full: 24, each 4 times); the fault and SNR shifts balance (bearing, fault) too
        kind = kinds[(bi * design["reps"] + r + fi + si) % len(kinds)]
        add(f"{b}|{f}|{snr}|{r}", b, f, snr, kind)
    for b, kind, snr, r in itertools.product(
        BEARINGS, kinds, design["healthy_snr_db"], range(design["healthy_seeds"])
    ):
        add(f"{b}|none|{kind}|{snr}|{r}", b, "none", snr, kind)
    return cases


#: the healthy-VC set (``--healthy-vc``): the VC's level (``_phenom.vc_signal``: (2π·BPFO)² ×
#: its displacement RMS), dB over the record's shaft-line level, drawn within the tier. The
#: range a machine has: the model's own quasi-static solution moves the ring by 0.4–1 % of its
#: radial deflection peak to peak, i.e. 0.05–0.25 µm at a Palmgren deflection of 10–25 µm
#: (Harris & Kotzalas 2007 ch. 6; the order Sunnersjö 1978 reports), ≈ 0.015–0.07 µm RMS; a 1×
#: displacement of 5–20 µm RMS (ISO 10816-3 zones A/B, 1.4–2.8 mm/s at 25–50 Hz) puts it
#: −62…−37 dB below the shaft line, and acceleration adds 40 log10(BPFO order) = +22 dB
#: (SKF 6205, 3.6×) … +35 dB (tapered units, 7.1–7.3×): −40…−2 dB. The tiers cover its loud
#: half, −25…−2 dB, and go 7 dB beyond (a larger clearance or load than assumed).
VC_TIERS_DB: dict[str, tuple[float, float]] = {
    "low": (-25.0, -15.0),
    "mid": (-15.0, -5.0),
    "high": (-5.0, 5.0),
}
#: the VC's load-zone parameter ε: no clearance (0.5, load zone ±90°) or a radial clearance
#: (ε drawn in 0.25–0.45, load zone ±60–84°)
VC_CLEARANCE: dict[str, tuple[float, float]] = {"none": (0.5, 0.5), "clearance": (0.25, 0.45)}
VC_SNR_DB = (10.0, -10.0)
VC_REPS = 2


def make_vc_cases(seed: int, rolloff: float = 0.5) -> list[dict[str, Any]]:
    """The healthy-VC set: healthy bearings under radial load, whose varying compliance
    (``_phenom.vc_signal``: Sunnersjö 1978; Tiwari, Gupta & Prakash 2000) puts lines at k·BPFO
    into the record, each with its faulty twin — the same record plus an outer-race spall (the
    same seed, hence the same speed, drift, modes, ball passes, interference and noise).

    Assigned, not drawn: every (VC tier, clearance, SNR) cell holds the 4 bearings × 2 reps,
    whose interference kinds cycle as in :func:`make_cases` (each kind once or twice per
    cell). Drawn from a stable hash of the case and ``seed``: fs and drift (50/50), the other
    parameters within the model's ranges, the VC level within its tier, ε within its class.
    3 tiers × 2 clearances × 2 SNR × 8 = 96 healthy records and their 96 twins. Nothing here
    changes the records of the quick/full designs. ``rolloff``: where the VC's low comb ends,
    as a fraction of the lowest mode (``--vc-rolloff``; the same draws at every value)."""
    cases: list[dict[str, Any]] = []
    kinds = ph.INTERFERENCE
    for (ti, tier), (ci, clr), (si, snr), (bi, b), r in itertools.product(
        enumerate(VC_TIERS_DB),
        enumerate(VC_CLEARANCE),
        enumerate(VC_SNR_DB),
        enumerate(BEARINGS),
        range(VC_REPS),
    ):
        kind = kinds[(bi * VC_REPS + r + ti + 2 * ci + si) % len(kinds)]
        s = zlib.crc32(f"vc|{b}|{tier}|{clr}|{snr}|{r}|{seed}".encode()) & 0x7FFFFFFF
        rng = np.random.default_rng(s)
        fs = float(rng.choice((12_000.0, 50_000.0)))
        drift = bool(rng.uniform() < 0.5)
        p = ph.draw_params(
            rng,
            bearing=b,
            fault="none",
            rpm_range=BEARINGS[b],
            fs=fs,
            snr_db=snr,
            interference=kind,
            drift=drift,
            seed=s,
        )
        p = replace(
            p,
            vc_db=float(rng.uniform(*VC_TIERS_DB[tier])),
            vc_eps=float(rng.uniform(*VC_CLEARANCE[clr])),
            vc_rolloff=float(rolloff),
        )
        for fault in ("none", "outer"):
            cases.append({"params": replace(p, fault=fault), "vc_tier": tier, "vc_clearance": clr})
    return cases


def _tool_doc(res: Any) -> dict[str, Any]:
    """What the findings read: verdict, speed check, band and its candidates, families."""
    op, band, dg = res.operating, res.band, res.diagnosis
    prof = op.speed_profile
    return {
        "verdict": dg.fault,
        "confidence": finite(dg.confidence),
        "also": list(dg.also_detected),
        "reason": dg.reason,
        "hints": [{"kind": h.kind, "reason": h.reason} for h in dg.machine_hints],
        "rpm": finite(op.rpm),
        "rpm_given": finite(op.rpm_given),
        "rpm_refined": bool(op.rpm_refined),
        "rpm_estimated": finite(op.rpm_estimated),
        "rpm_disagreement_pct": finite(op.rpm_disagreement_pct),
        "domain": getattr(prof, "domain", None) if prof is not None else None,
        "profile_reason": getattr(prof, "reason", None) if prof is not None else None,
        "band": {
            "method": band.method,
            "center_hz": finite(band.center_hz),
            "bandwidth_hz": finite(band.bandwidth_hz),
            "impulsive_z": finite(band.impulsive_z),
            "impulsive": bool(band.impulsive),
            "min_band_hz": finite(band.min_band_hz),
            "candidates": [
                {
                    "method": c.method,
                    "center_hz": finite(c.center_hz),
                    "bandwidth_hz": finite(c.bandwidth_hz),
                    "impulsive_z": finite(c.impulsive_z),
                }
                for c in band.candidates
            ],
        },
        "evidence": [{**evidence_doc(e), "p_value": finite(e.p_value)} for e in res.evidence],
        "expected_hz": {
            k: float(v) for k, v in vars(res.frequencies.corrected).items() if k.endswith("_hz")
        },
    }


def run_case(case: dict[str, Any]) -> dict[str, Any]:
    """Generate one record and diagnose it with both methods (runs in a worker process)."""
    from bearingdiag.bearing.corrected import corrected_frequencies
    from bearingdiag.bearing.geometry import load_bearing
    from bearingdiag.diagnose.pipeline import analyze
    from bearingdiag.io import Recording

    p: ph.Params = case["params"]
    doc: dict[str, Any] = {k: v for k, v in vars(p).items()}
    for k in ("vc_tier", "vc_clearance"):
        if k in case:
            doc[k] = case[k]
    t0 = time.perf_counter()
    rec = ph.generate(p, case.get("impact_level", "unit-1-4"))
    doc["gen_s"] = time.perf_counter() - t0
    doc["truth"] = {k: v for k, v in rec.truth.items() if k != "impulse_times_s"}
    rpm = rec.truth["rpm_mean"]
    bearing = load_bearing(p.bearing)
    try:
        t1 = time.perf_counter()
        res = analyze(
            Recording(x=rec.x, fs=rec.fs, unit="m/s^2", source=f"phenom seed {p.seed}"),
            bearing,
            rpm=rpm,
            keep_artifacts=False,
            **case.get("options", {}),
        )
        doc["tool"] = {**_tool_doc(res), "seconds": time.perf_counter() - t1}
    except Exception as exc:
        doc["tool"] = {"verdict": "error", "error": f"{type(exc).__name__}: {exc}",
                       "traceback": traceback.format_exc()}  # fmt: skip
    try:
        fr = corrected_frequencies(bearing, rpm).as_dict()
        co = {k: float(v) for k, v in fr["corrected"].items() if k.endswith("_hz")}
        b = bl.baseline_diagnose(rec.x, rec.fs, co)
        doc["baseline"] = {
            "verdict": b.fault,
            "evidence": [evidence_doc(e) for e in b.evidence],
        }
    except Exception as exc:
        doc["baseline"] = {"verdict": "error", "error": f"{type(exc).__name__}: {exc}",
                           "traceback": traceback.format_exc()}  # fmt: skip
    for m in METHODS:
        v = doc[m]["verdict"]
        doc[m]["correct"] = v == p.fault
        doc[m]["called"] = v not in ("none", "error", "unknown")
    return doc


# ---------------------------------------------------------------------------------- report
def _frac(sel: list[dict], m: str, key: str) -> str:
    k = sum(1 for d in sel if d[m][key])
    return f"{100 * k / len(sel):.0f} % ({k}/{len(sel)})" if sel else "–"


def _fa(sel: list[dict], m: str) -> str:
    k = sum(1 for d in sel if d[m]["called"])
    return f"{k}/{len(sel)}"


def _fa_verdicts(sel: list[dict], m: str) -> str:
    vv = {v: sum(1 for d in sel if d[m]["verdict"] == v) for v in VERDICTS if v != "none"}
    return ", ".join(f"{k} {n}" for k, n in vv.items() if n) or "–"


def print_report(docs: list[dict], design: dict[str, Any]) -> None:
    p = print
    faulty = [d for d in docs if d["fault"] != "none"]
    healthy = [d for d in docs if d["fault"] == "none"]
    p("\n## Right family per SNR (tool | baseline)\n")
    heads = [f"{f} fault" for f in FAULTS] + ["all faulty", "detection rate (any fault called)"]
    p("| SNR dB | " + " | ".join(heads) + " |")
    p("|---" * (len(heads) + 1) + "|")
    for snr in design["snr_db"]:
        at = [d for d in faulty if d["snr_db"] == snr]
        cells = [
            f"{_cell([d for d in at if d['fault'] == f], 'tool')} \\| "
            f"{_cell([d for d in at if d['fault'] == f], 'baseline')}"
            for f in FAULTS
        ]
        cells.append(f"{_cell(at, 'tool')} \\| {_cell(at, 'baseline')}")
        cells.append(f"{_frac(at, 'tool', 'called')} \\| {_frac(at, 'baseline', 'called')}")
        p(f"| {snr:g} | " + " | ".join(cells) + " |")
    cells = [
        f"{_cell([d for d in faulty if d['fault'] == f], 'tool')} \\| "
        f"{_cell([d for d in faulty if d['fault'] == f], 'baseline')}"
        for f in FAULTS
    ]
    cells.append(f"{_cell(faulty, 'tool')} \\| {_cell(faulty, 'baseline')}")
    cells.append(f"{_frac(faulty, 'tool', 'called')} \\| {_frac(faulty, 'baseline', 'called')}")
    p("| all | " + " | ".join(cells) + " |")

    p("\n## False alarms on healthy records, per interference kind (tool | baseline)\n")
    p("| interference | false alarms | tool's verdicts | baseline's verdicts |")
    p("|---|---|---|---|")
    for kind in (*ph.INTERFERENCE, "all"):
        sel = healthy if kind == "all" else [d for d in healthy if d["interference"] == kind]
        p(
            f"| {kind} | {_fa(sel, 'tool')} \\| {_fa(sel, 'baseline')} | "
            f"{_fa_verdicts(sel, 'tool')} | {_fa_verdicts(sel, 'baseline')} |"
        )

    p("\n## Per condition: right family on faulty records; false alarms (tool | baseline)\n")
    p("| factor | value | right family | detection rate | false alarms |")
    p("|---|---|---|---|---|")
    factors = (
        ("bearing", lambda d: d["bearing"]),
        ("fs", lambda d: f"{d['fs'] / 1000:g} kHz"),
        ("drift", lambda d: "1–3 %" if d["drift"] else "none"),
        ("interference", lambda d: d["interference"]),
    )
    for name, key in factors:
        for v in dict.fromkeys(key(d) for d in docs):
            f_sel = [d for d in faulty if key(d) == v]
            h_sel = [d for d in healthy if key(d) == v]
            p(
                f"| {name} | {v} | {_cell(f_sel, 'tool')} \\| {_cell(f_sel, 'baseline')} | "
                f"{_frac(f_sel, 'tool', 'called')} \\| {_frac(f_sel, 'baseline', 'called')} | "
                f"{_fa(h_sel, 'tool')} \\| {_fa(h_sel, 'baseline')} |"
            )

    p("\n## Confusion (rows: truth; columns: verdict)\n")
    p("| truth | " + " | ".join(f"tool: {v}" for v in VERDICTS) + " | | ", end="")
    p(" | ".join(f"baseline: {v}" for v in VERDICTS) + " |")
    p("|---" * (2 * len(VERDICTS) + 2) + "|")
    for f in (*FAULTS, "none"):
        sel = [d for d in docs if d["fault"] == f]
        ct = [str(sum(1 for d in sel if d["tool"]["verdict"] == v)) for v in VERDICTS]
        cb = [str(sum(1 for d in sel if d["baseline"]["verdict"] == v)) for v in VERDICTS]
        p(f"| {f} | " + " | ".join(ct) + " | | " + " | ".join(cb) + " |")
    k_t = sum(1 for d in docs if d["tool"]["correct"])
    k_b = sum(1 for d in docs if d["baseline"]["correct"])
    n = len(docs)
    p(
        f"\nAll records (faulty: right family; healthy: 'none'): tool {k_t}/{n} = {k_t / n:.2f}, "
        f"baseline {k_b}/{n} = {k_b / n:.2f}."
    )
    print_calibration(docs, "independent signal model")
    print_mechanisms(docs)


def print_vc_report(docs: list[dict]) -> None:
    """The healthy-VC set: false alarms on the healthy loaded bearings and right calls on
    their outer-spall twins, per VC tier × clearance × SNR, per interference kind and bearing;
    every tool false alarm with its evidence."""
    p = print
    healthy = [d for d in docs if d["fault"] == "none"]
    twins = [d for d in docs if d["fault"] == "outer"]

    def unk(sel: list[dict]) -> int:
        return sum(1 for d in sel if d["tool"]["verdict"] == "unknown")

    def row(label: str, key) -> None:
        h = [d for d in healthy if key(d)]
        f = [d for d in twins if key(d)]
        p(
            f"| {label} | {_fa(h, 'tool')} \\| {_fa(h, 'baseline')} | {_fa_verdicts(h, 'tool')} "
            f"| {_fa_verdicts(h, 'baseline')} | {unk(h)} | {_cell(f, 'tool')} \\| "
            f"{_cell(f, 'baseline')} |"
        )

    head = (
        "| healthy false alarms (tool \\| baseline) | tool's verdicts | baseline's verdicts "
        "| healthy 'unknown' | outer twin right (tool \\| baseline) |"
    )
    p("\n## Healthy loaded bearings with varying compliance, and their outer-spall twins\n")
    p(
        "VC tier: (2π·BPFO)² × its displacement RMS in dB over the record's shaft-line level; "
        "clearance: ε 0.5 "
        "(none) or 0.25–0.45.\n"
    )
    p("| VC tier (dB) | clearance | SNR dB " + head)
    p("|---" * 8 + "|")
    for tier, (lo, hi) in VC_TIERS_DB.items():
        for clr in VC_CLEARANCE:
            for snr in VC_SNR_DB:
                row(
                    f"{tier} ({lo:g}…{hi:g}) | {clr} | {snr:g}",
                    lambda d, t=tier, c=clr, s=snr: (
                        d["vc_tier"] == t and d["vc_clearance"] == c and d["snr_db"] == s
                    ),
                )
    row("all | | ", lambda d: True)
    for name, key in (
        ("interference", lambda d: d["interference"]),
        ("bearing", lambda d: d["bearing"]),
        ("fs", lambda d: f"{d['fs'] / 1000:g} kHz"),
        ("drift", lambda d: "1–3 %" if d["drift"] else "none"),
    ):
        p(f"\n| {name} " + head)
        p("|---" * 6 + "|")
        for v in dict.fromkeys(key(d) for d in docs):
            row(str(v), lambda d, v=v, key=key: key(d) == v)
    fas = [d for d in healthy if d["tool"]["called"]]
    p(f"\n### The tool's false alarms ({len(fas)}), with the evidence that made them\n")
    for d in fas:
        t = d["tool"]
        ev = next((e for e in t.get("evidence", []) if e["fault"] == t["verdict"]), None)
        band = t["band"]
        p(
            f"- {d['bearing']} {d['rpm_mean']:.0f} rpm {d['fs'] / 1000:g} kHz, "
            f"VC {d['vc_db']:+.1f} dB re shaft (RMS {d['truth']['vc_rms_db']:+.1f} dB re ref) "
            f"ε {d['vc_eps']:.2f}, {d['interference']}, "
            f"SNR {d['snr_db']:g} dB, drift "
            f"{100 * d['drift']:+.1f} %: {t['verdict']} ({t.get('confidence')}); band "
            f"{band['method']} {band['center_hz']:.0f} Hz ± {0.5 * band['bandwidth_hz']:.0f} Hz, "
            f"floor {band['min_band_hz']:.0f} Hz, z {band['impulsive_z']:.1f}"
            + (f"; p {ev['p_value']:.1e}; notes: {' | '.join(ev['notes'])[:300]}" if ev else "")
        )
    print_calibration(docs, "healthy-VC set")
    print_mechanisms(docs)


def mechanism(d: dict) -> str | None:
    """Why the tool's verdict on one record is not right, read from its own evidence (the
    first that applies), or None when it is right."""
    t, fault = d["tool"], d["fault"]
    v = t["verdict"]
    if t["correct"]:
        return None
    if v == "error":
        return "error"
    if v == "unknown":
        ratio = t["rpm"] / d["truth"]["rpm_mean"] if t.get("rpm") else 1.0
        tail = f", speed read at {ratio:.2f}×" if abs(ratio - 1) > 0.1 else ""
        return f"unknown: {(t.get('reason') or '').split(':')[0]}{tail}"
    if fault == "none":
        return f"false alarm: {v}"
    if v != "none":
        return f"wrong family: {v}"
    ev = next((e for e in t.get("evidence", []) if e["fault"] == fault), None)
    if ev is None:
        return "family not tested"
    notes = " ".join(ev["notes"])
    for key, label in (
        ("varying compliance makes", f"refused as varying compliance ({t.get('domain')} domain)"),
        ("deterministic", "refused by the random-part re-test"),
        ("beyond the", "refused: beyond the slip range"),
        ("not impulsive", "band not impulsive"),
        ("undecidable", "undecidable on the shaft comb"),
        ("low carriers only: its series is not", "refused: not in the carriers above its band"),
    ):
        if key in notes:
            return label
    if ev["explained_by"]:
        return f"explained by {ev['explained_by']}"
    if ev["p_value"] is not None and ev["p_value"] < 1e-4:
        return "significant, not confirmed (p < 1e-4, no note)"
    zs = [c["impulsive_z"] or 0.0 for c in t["band"]["candidates"]]
    if d["interference"] == "impacts" and zs and max(zs) > 100:
        return "no line above the null; the impacts hold the most impulsive band (z > 100)"
    return "no line above the null"


def print_mechanisms(docs: list[dict]) -> None:
    """The tool's failures grouped by :func:`mechanism`, with where they occur."""
    p = print
    p("\n## Why the tool is not right, from its own evidence (first mechanism that applies)\n")
    p("| mechanism | records | SNR dB | drift | interference | baseline right |")
    p("|---|---|---|---|---|---|")
    groups: dict[str, list[dict]] = {}
    for d in docs:
        k = mechanism(d)
        if k is not None:
            groups.setdefault(k, []).append(d)
    for k, sel in sorted(groups.items(), key=lambda kv: -len(kv[1])):
        snr = sorted({d["snr_db"] for d in sel}, reverse=True)
        n_drift = sum(1 for d in sel if d["drift"])
        kinds: dict[str, int] = {}
        for d in sel:
            kinds[d["interference"]] = kinds.get(d["interference"], 0) + 1
        kk = ", ".join(f"{a} {b}" for a, b in sorted(kinds.items(), key=lambda x: -x[1]))
        right = sum(1 for d in sel if d["baseline"]["correct"])
        p(
            f"| {k} | {len(sel)} | {', '.join(f'{x:g}' for x in snr)} | {n_drift}/{len(sel)} "
            f"| {kk} | {right} |"
        )


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="the small design (216 records)")
    ap.add_argument(
        "--healthy-vc",
        action="store_true",
        help="instead: healthy loaded bearings with varying compliance and their outer twins (192)",
    )
    ap.add_argument("--seed", type=int, default=0, help="draws of every record (default 0)")
    ap.add_argument(
        "--vc-rolloff",
        type=float,
        default=0.5,
        help="--healthy-vc: the VC comb's roll-off as a fraction of the lowest mode (0.5)",
    )
    ap.add_argument("--out", type=Path, help="write per-record results as JSON here")
    ap.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1), help="processes")
    ap.add_argument("--limit", type=int, help="only the first N records (smoke)")
    ap.add_argument("--opt", action="append", metavar="KEY=VALUE", help="analyze() option")
    ap.add_argument("--interference", choices=ph.INTERFERENCE, help="only the records of this kind")
    ap.add_argument(
        "--impact-level",
        choices=tuple(ph.IMPACT_LEVELS),
        default="unit-1-4",
        help="Poisson impacts' level: unit-1-4 (default) or the first design's train-3-10",
    )
    args = ap.parse_args(argv)
    from accuracy_sim import parse_options

    import bearingdiag

    name = "healthy-vc" if args.healthy_vc else "quick" if args.quick else "full"
    design = DESIGNS["quick" if args.healthy_vc else name]
    cases = (
        make_vc_cases(args.seed, args.vc_rolloff)
        if args.healthy_vc
        else make_cases(design, args.seed)
    )
    if args.interference is not None:
        cases = [c for c in cases if c["params"].interference == args.interference]
    if args.impact_level != "unit-1-4":
        cases = [{**c, "impact_level": args.impact_level} for c in cases]
    if args.limit is not None:
        cases = cases[:: max(len(cases) // args.limit, 1)][: args.limit]
    options = parse_options(args.opt)
    if options:
        cases = [{**c, "options": options} for c in cases]
    t0 = time.perf_counter()
    docs = run_cases(run_case, cases, args.jobs, chunksize=2, reports=10)
    elapsed = time.perf_counter() - t0
    now = _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d %H:%M UTC")
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(
        f"# bearingdiag {bearingdiag.__version__} (git {git_commit() or '?'}), {now}: "
        f"independent signal model (benchmarks/_phenom.py), {name} design, seed {args.seed}, "
        f"{len(cases)} records in {elapsed:.0f} s with {args.jobs} process(es), load {load:.1f}"
        + (f"; only {args.interference}" if args.interference else "")
        + (f"; impacts {args.impact_level}" if args.impact_level != "unit-1-4" else "")
    )
    if args.healthy_vc:
        print(
            f"bearings {', '.join(BEARINGS)}; SNR {list(VC_SNR_DB)} dB; 12/50 kHz, 3–10 s; VC "
            f"tiers {VC_TIERS_DB} dB re the shaft-line level, ε {VC_CLEARANCE}, comb rolled off "
            f"at {args.vc_rolloff:g} × the lowest mode"
        )
    else:
        print(
            f"bearings {', '.join(BEARINGS)}; SNR {list(design['snr_db'])} dB (fault-signal power "
            "over white-noise power, full band); 12/50 kHz, "
            f"{design['duration_s'][0]:g}–{design['duration_s'][1]:g} s; healthy at "
            f"{list(design['healthy_snr_db'])} dB"
        )
    print(f"baseline: {bl.NAME}")
    if args.healthy_vc:
        print_vc_report(docs)
    else:
        print_report(docs, design)
    errs = [d for d in docs if any(d[m]["verdict"] == "error" for m in METHODS)]
    if errs:
        print(f"\n{len(errs)} record(s) raised errors; see stderr and the JSON.")
    for d in errs[:5]:
        msg = d["tool"].get("error") or d["baseline"].get("error")
        tb = d["tool"].get("traceback") or d["baseline"].get("traceback")
        where = f"{d['bearing']} {d['fault']} seed {d['seed']}"
        print(f"ERROR in {where}: {msg}\n{tb}", file=sys.stderr)
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        out = {
            "schema": "bearingdiag.validation.model/1",
            "version": bearingdiag.__version__,
            "git": git_commit(),
            "date": now,
            "design": name,
            "seed": args.seed,
            "baseline": bl.NAME,
            "elapsed_s": elapsed,
            "cases": docs,
        }
        args.out.write_text(json.dumps(out, indent=1, default=float) + "\n")
        print(f"\nper-record results: {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
