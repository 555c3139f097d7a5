"""Is a recording's labelled fault detectable at all? Four checks beyond the tool's verdict.

Run (from the repository root)::

    python benchmarks/detectability.py          # the tool's misses in ../shared/data/real
    python benchmarks/detectability.py --ids adi_1800_hbf_gs_balo_wa_00lb_y
    python benchmarks/detectability.py --data DIR --pfa 1e-3 1e-2 0.1 0.3
    python benchmarks/detectability.py --wide dev --twin outer --rpm-min 2000   # wide twins

For a miss the question is whether the rule is too strict or the recording does not carry the
fault's signature. The script answers it with the tool's own pieces:

1. **False-alarm sweep.** ``analyze`` on every record at several family-wise false-alarm rates
   ``p_fa`` (default 1e-3): correct/total, false alarms on healthy records, misses. If a miss
   is only recovered at a ``p_fa`` at which a healthy record already alarms, no threshold of
   the rule separates them.
2. **Band scan.** The squared envelope spectrum (FFT band method) of every dyadic cell of
   levels 1–6 (fs/4 … fs/128 wide, *including* the low cells the tool excludes as below the
   demodulation floor, and without any multiplicity correction for the choice of cell) is
   searched for the true family with the §4.6 rule at the tool's per-window false-alarm rate.
   The number of cells where the family passes and the best cell's margins are printed, and,
   in case the geometry is off, the best 3-harmonic comb of any fundamental within ±30 % of
   the predicted one (and off the shaft harmonics) over all cells, next to the same search on
   the healthy records of the same data set (the null: a maximum over 10⁴–10⁶ trials,
   cells × fundamentals).
3. **Impact timing.** Envelope events (local maxima over ``--event-factor`` × the median
   squared envelope, ≥ 3 ms apart) in the band the tool chose; for each fault frequency f the
   Rayleigh test of their phases 2πf·t_k (Z = n·|mean e^{2πi f t_k}|², p ≈ e^{−Z}; Mardia &
   Jupp 2000, §6.3.1): periodic impacts at f give a small p, sporadic ones do not.
4. **Raw spectrum.** Hann-windowed amplitude spectrum at the family's fundamental and its
   ±1 modulation sidebands (ball: ±FTF, inner: ±f_s), as the peak over ±1 bin against the
   median of ±40 bins, next to the nearest shaft harmonic.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))
# The checkout this script sits in, before any installed copy: the figures are labelled with
# its commit (git_commit()), so they must come from its code.
sys.path.insert(0, str(ROOT))

import baseline as bl  # noqa: E402  (benchmarks/baseline.py)
from _common import git_commit  # noqa: E402
from accuracy_real import bearing_of, default_data_dir, read_index  # noqa: E402

KEY = {"outer": "bpfo", "inner": "bpfi", "ball": "bdf", "cage": "ftf"}


def load(data_dir: Path, rows: list[dict[str, str]]) -> list[tuple[dict, Any, Any]]:
    from bearingdiag.io import read

    out = []
    for row in rows:
        rec = read(data_dir / f"{row['id']}.wav")
        out.append((row, rec, bearing_of(row, rec.meta)))
    return out


def pfa_sweep(records, pfas: list[float]) -> tuple[dict[float, dict[str, str]], dict[str, Any]]:
    """Verdict of every record at each family-wise false-alarm rate, and the default results."""
    from bearingdiag.diagnose.detect import DetectionConfig
    from bearingdiag.diagnose.pipeline import analyze

    verdicts: dict[float, dict[str, str]] = {}
    default: dict[str, Any] = {}
    for p in pfas:
        cfg = DetectionConfig(p_fa=p)
        verdicts[p] = {}
        for row, rec, b in records:
            res = analyze(rec, b, detection=cfg, keep_artifacts=False)
            verdicts[p][row["id"]] = res.fault
            if p == DetectionConfig().p_fa:
                default[row["id"]] = res
    return verdicts, default


def band_scan(rec, res, fault: str, levels: int = 6) -> dict[str, Any]:
    """The §4.6 rule for ``fault`` in the SES of every dyadic cell of levels 1..``levels``.

    ``res`` is the tool's default result for ``rec`` (speed, corrected frequencies, band).
    """
    import scipy.fft as sfft

    from bearingdiag.diagnose import detect
    from bearingdiag.dsp.envelope import ses_from_rfft

    fc = vars(res.frequencies.corrected)
    shaft_hz = float(fc["shaft_hz"])
    specs = bl.family_specs(fc, test_cage=True)
    spec_of = {s.fault: s for s in specs}
    cfg = detect.DetectionConfig()
    p_eff = cfg.p_fa / (len(specs) * 2)  # the tool's split: families × its two bands
    x = np.asarray(rec.x, dtype=float)
    x = x - x.mean()
    fs, n = float(rec.fs), x.size
    spec = sfft.rfft(x)
    f_max = max(float(fc["bpfo_hz"]), float(fc["bpfi_hz"]), float(fc["bdf_hz"]))
    alpha_max = 4.0 * f_max + (cfg.n_sidebands + 1) * shaft_hz
    cells, passed, best, best_comb = 0, [], None, None
    for lv in range(1, levels + 1):
        width = fs / 2 / 2**lv
        for i in range(2**lv):
            lo, hi = max(i * width, fs / n), (i + 1) * width
            ses = ses_from_rfft(spec, n, fs, (lo, hi), alpha_max_hz=alpha_max)
            view = detect.SESView(ses.alpha_hz, ses.amplitude, fs / n)
            ev = detect.evaluate_family(
                view,
                spec_of[fault],
                other_windows=detect.other_windows(view, specs, fault, cfg),
                shaft_hz=shaft_hz,
                shaft_unc_hz=0.003 * shaft_hz,
                p_fa=p_eff,
                band_method=f"{lo:.0f}-{hi:.0f} Hz",
                cfg=cfg,
            )
            comb = _comb(ses.amplitude, fs / n, spec_of[fault].f_hz, shaft_hz)
            if best_comb is None or comb[0] > best_comb[0]:
                best_comb = (*comb, f"{lo:.0f}-{hi:.0f} Hz")
            cells += 1
            if ev.detected:
                passed.append(ev.band_method)
            key = (ev.detected, ev.margin_db + max(h.margin_db for h in ev.harmonics[1:3]))
            if best is None or key > best[0]:
                best = (key, ev)
    ev = best[1]
    return {
        "cells": cells,
        "passed": passed,
        "best_band": ev.band_method,
        "margins_db": [h.margin_db for h in ev.harmonics],
        "threshold_db": ev.harmonics[0].threshold_db,
        "sideband_db": max((s.margin_db for s in ev.sidebands if abs(s.order) == 1), default=None),
        "comb": {"hz": best_comb[1], "margins_db": best_comb[2], "band": best_comb[3]},
        "chosen_band": (float(res.band.center_hz), float(res.band.bandwidth_hz)),
        "frequencies": {k: float(fc[f"{v}_hz"]) for k, v in KEY.items()} | {"shaft": shaft_hz},
    }


def _comb(amp: np.ndarray, res_hz: float, f_pred: float, shaft_hz: float, span: float = 0.3):
    """Best 3-harmonic comb with fundamental in (1 ± ``span``)·``f_pred``, off the shaft.

    Each harmonic's line is the peak over ±1 bin against the running median over a width of
    ±10 % of ``f_pred`` (the rule's floor width at the fundamental); the comb's score is the
    sum of the three log-ratios. Fundamentals within 2 bins or 0.5 % of a shaft harmonic are
    skipped (their combs are the shaft's; the rule itself has already tested the predicted
    window). Returns (score, f, margins in dB).
    """
    from scipy.ndimage import median_filter

    width = max(int(0.2 * f_pred / res_hz) | 1, 31)
    ratio = amp / np.maximum(median_filter(amp, size=width, mode="nearest"), 1e-300)
    peak = np.maximum(np.maximum(ratio, np.roll(ratio, 1)), np.roll(ratio, -1))
    f = np.arange((1 - span) * f_pred, (1 + span) * f_pred, res_hz / 4)
    off = np.abs(f - shaft_hz * np.rint(f / shaft_hz))
    f = f[off > np.maximum(2 * res_hz, 0.005 * f)]
    idx = np.rint(np.outer(f, [1, 2, 3]) / res_hz).astype(int)
    idx = np.clip(idx, 1, amp.size - 2)
    logs = np.log(np.maximum(peak[idx], 1e-300))
    j = int(np.argmax(logs.sum(axis=1)))
    return float(logs[j].sum()), float(f[j]), [float(20 * v / np.log(10)) for v in logs[j]]


def impact_timing(rec, band: tuple[float, float], freqs: dict[str, float], factor: float):
    """Rayleigh test of envelope-event phases at each fault frequency."""
    from scipy.signal import find_peaks

    from bearingdiag.dsp.envelope import bandpass_envelope

    x = np.asarray(rec.x, dtype=float)
    c, fs_c = bandpass_envelope(x - x.mean(), float(rec.fs), band[0], band[1])
    e = np.abs(c) ** 2
    pk, _ = find_peaks(e, height=factor * float(np.median(e)), distance=max(int(3e-3 * fs_c), 1))
    t = pk / fs_c
    out = {"events": int(t.size), "tests": {}, "largest": None}
    if t.size:
        j = int(np.argmax(e[pk]))
        out["largest"] = (float(t[j]), float(e[pk[j]] / np.median(e)))
    for name, f in freqs.items():
        if t.size < 2:
            continue
        z = t.size * abs(np.exp(2j * np.pi * f * t).mean()) ** 2
        out["tests"][name] = (z, math.exp(-z))
    return out


def raw_lines(rec, f_hz: float, f_mod_hz: float | None, shaft_hz: float) -> dict[str, float]:
    """Peak over ±1 bin / median over ±40 bins (dB) of the Hann amplitude spectrum."""
    x = np.asarray(rec.x, dtype=float)
    x = x - x.mean()
    amp = np.abs(np.fft.rfft(x * np.hanning(x.size)))
    res = float(rec.fs) / x.size

    def db(f: float) -> float:
        i = round(f / res)
        return 20 * math.log10(amp[i - 1 : i + 2].max() / np.median(amp[max(i - 40, 1) : i + 41]))

    lines = {"f": f_hz}
    if f_mod_hz:
        lines |= {"f-mod": f_hz - f_mod_hz, "f+mod": f_hz + f_mod_hz}
    n_sh = max(round(f_hz / shaft_hz), 1)
    lines[f"{n_sh}x shaft"] = n_sh * shaft_hz
    return {k: db(v) for k, v in lines.items()}


def _miss_class(tool: str, fault: str, notes: str, base_found: bool, cells: int) -> str:
    """The class of a missed twin (validation.md, "Spalls missed beyond the grid at high
    speed"), read from the tool's notes on the family, the baseline and the band scan."""
    rules = (("varying compliance", "(c) VC rule below the floor"),
             ("not impulsive (z = 0.0)", "(c) raw full band, z 0 by default"),
             ("not impulsive", "(c) impulsiveness gate"), ("deterministic", "(c) random part"),
             ("undecidable", "(c) undecidable"))  # fmt: skip
    if tool not in ("none", "unknown"):
        return f"(d) called {tool}"
    for key, cls in rules:
        if key in notes:
            return cls
    if not base_found:
        return "(a) absent / below any method" if cells <= 2 else f"(a?) {cells} cells pass"
    return "(b) tool miss"


def wide_misses(which: str, fault: str, rpm_min: float) -> list[str]:
    """One markdown row per twin of the wide sweep (``null_calibration.py --wide``) at
    ``rpm_min`` and above that the tool misses: the tool's verdict, its family's p, band and
    notes, the baseline (same record, the tool's corrected frequencies at the stated speed)
    and the band scan's passing cells (:func:`band_scan`, no multiplicity)."""
    import null_calibration as nc

    from bearingdiag.diagnose.pipeline import analyze
    from bearingdiag.io import Recording

    rows = []
    for i, c in enumerate(nc.wide_cases(which, 160)):
        if c["rpm"] < rpm_min:
            continue
        x, fs, unit = nc.wide_record(c, fault)
        rec = Recording(x=x, fs=fs, unit=unit, source=f"sim {c['bearing']}")
        res = analyze(rec, c["bearing"], rpm=c["rpm"], radial_load_n=c["load_n"],
                      clearance_um=c["clearance_um"], keep_artifacts=False)  # fmt: skip
        if res.fault == fault:
            continue
        fc = vars(res.frequencies.corrected)
        freqs = {k: float(fc[k]) for k in ("shaft_hz", "ftf_hz", "bpfo_hz", "bpfi_hz", "bdf_hz")}
        b = bl.baseline_diagnose(x, fs, freqs)
        be = b.family(fault)
        scan = band_scan(rec, res, fault)
        ev = res.family(fault)
        notes = () if ev is None else ev.notes
        found = bool(be and be.detected)
        cls = _miss_class(res.fault, fault, " ".join(notes), found, len(scan["passed"]))
        p_band = "–" if ev is None else f"{ev.p_value:.0e} ({ev.band_method})"
        rows.append(
            f"| {fault} {i} | {nc.wide_label(c)} | {res.fault} {res.diagnosis.confidence:.2f} | "
            f"{p_band} | {'finds' if found else 'misses'}"
            f"{'' if b.fault == fault else f' (calls {b.fault})'} | {len(scan['passed'])} | "
            f"{cls} | {'; '.join(n[:90] for n in notes) or '–'} |"
        )
    return rows


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--data", type=Path, help="folder laid out like ../shared/data/real")
    ap.add_argument("--ids", nargs="*", help="records to examine (default: the tool's misses)")
    ap.add_argument("--pfa", nargs="+", type=float, default=[1e-3, 1e-2, 3e-2, 0.1, 0.3])
    ap.add_argument("--event-factor", type=float, default=10.0)
    ap.add_argument("--wide", choices=("dev",), help="the wide sweep's missed twins instead")
    ap.add_argument("--twin", choices=("outer", "inner", "ball"), default="outer")
    ap.add_argument("--rpm-min", type=float, default=2000.0)
    args = ap.parse_args(argv)
    if args.wide:
        print(f"# git {git_commit()}: {args.wide} {args.twin} twins at >= {args.rpm_min:g} rpm "
              "missed by the tool\n")  # fmt: skip
        print("| twin | record | tool | family p (band) | baseline | cells | class | notes |")
        print("|---|---|---|---|---|---|---|---|")
        for row in wide_misses(args.wide, args.twin, args.rpm_min):
            print(row, flush=True)
        return 0
    data = args.data or default_data_dir()
    if not (data / "index.csv").is_file():
        ap.error(f"--data {data}: no index.csv")
    rows = read_index(data)
    records = load(data, rows)
    truth = {r["id"]: r["fault_type"] for r in rows}
    pfas = sorted(set(args.pfa) | {1e-3})
    sweep, default = pfa_sweep(records, pfas)
    import bearingdiag

    print(
        f"# bearingdiag {bearingdiag.__version__} (git {git_commit()}): {len(records)} "
        f"recordings from {data}\n"
    )
    print("## 1. False-alarm sweep (analyze with DetectionConfig(p_fa=...))\n")
    print("| p_fa | correct | false alarms on healthy | misses |")
    print("|---|---|---|---|")
    for p, verdicts in sweep.items():
        ok = sum(v == truth[i] for i, v in verdicts.items())
        fa = [f"{i} → {v}" for i, v in verdicts.items() if truth[i] == "none" and v != "none"]
        miss = [f"{i} → {v}" for i, v in verdicts.items() if truth[i] != "none" and v != truth[i]]
        print(f"| {p:g} | {ok}/{len(verdicts)} | {', '.join(fa) or '–'} | {', '.join(miss)} |")
    ids = args.ids or [i for i, v in sweep[1e-3].items() if v != truth[i] and truth[i] != "none"]
    by_id = {row["id"]: (row, rec, b) for row, rec, b in records}
    ref_combs: dict[tuple[str, str], dict[str, Any]] = {}
    for rid in ids:
        if rid not in by_id:
            ap.error(f"--ids {rid}: not in {data / 'index.csv'}")
        row, rec, _ = by_id[rid]
        fault = truth[rid]
        if fault not in KEY:
            print(f"\n## {rid}: healthy record, nothing to scan")
            continue
        scan = band_scan(rec, default[rid], fault)
        fc, bw = scan["chosen_band"]
        print(f"\n## {rid} (truth {fault}, tool at p_fa 1e-3: {sweep[1e-3][rid]})\n")
        m = "/".join(f"{v:.1f}" for v in scan["margins_db"])
        sb = scan["sideband_db"]
        print(
            f"2. Band scan: {fault} passes the rule in {len(scan['passed'])} of {scan['cells']} "
            f"dyadic cells{(' (' + ', '.join(scan['passed']) + ')') if scan['passed'] else ''}; "
            f"best cell {scan['best_band']}: harmonics 1/2/3 {m} dB over the floor, threshold "
            f"{scan['threshold_db']:.1f} dB, ±FTF/±f_s sideband "
            + (f"{sb:.1f} dB" if sb is not None else "–")
        )
        cb = scan["comb"]
        fr = scan["frequencies"]
        ref = []
        for r_row, r_rec, _ in records:
            if r_row["fault_type"] == "none" and r_row.get("dataset") == row.get("dataset"):
                key = (r_row["id"], fault)
                if key not in ref_combs:
                    ref_combs[key] = band_scan(r_rec, default[r_row["id"]], fault)["comb"]
                ref.append(ref_combs[key])
        ref_txt = (
            f"; on the healthy record{'s' if len(ref) > 1 else ''} of the same data set "
            f"({len(ref)}) the best comb{'s' if len(ref) > 1 else ''} reach"
            f"{'' if len(ref) > 1 else 'es'} "
            + ", ".join("/".join(f"{v:.1f}" for v in r["margins_db"]) for r in ref)
            if ref
            else ""
        )
        print(
            f"   Comb search, fundamental within ±30 % of {fr[fault]:.2f} Hz and off the shaft "
            f"harmonics, all cells: best {cb['hz']:.2f} Hz ({cb['hz'] / fr[fault]:.3f}× "
            f"predicted, {cb['hz'] / fr['shaft']:.3f}× shaft) in {cb['band']}, harmonics 1/2/3 "
            + "/".join(f"{v:.1f}" for v in cb["margins_db"])
            + f" dB over the local median{ref_txt}"
        )
        tim = impact_timing(rec, (fc - bw / 2, fc + bw / 2), scan["frequencies"], args.event_factor)
        big = tim["largest"]
        tests = ", ".join(f"{k} Z {z:.1f} (p {p:.2f})" for k, (z, p) in tim["tests"].items())
        print(
            f"3. Impact timing in the tool's band {fc - bw / 2:.0f}–{fc + bw / 2:.0f} Hz: "
            f"{tim['events']} envelope events > {args.event_factor:g}× median"
            + (f" (largest {big[1]:.0f}× at t = {big[0]:.4f} s)" if big else "")
            + f"; Rayleigh phase test: {tests}"
        )
        mod = {"ball": fr["cage"], "inner": fr["shaft"]}.get(fault)
        raw = raw_lines(rec, fr[fault], mod, fr["shaft"])
        print(
            "4. Raw spectrum, peak over local median: "
            + ", ".join(f"{k} {v:.1f} dB" for k, v in raw.items())
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
