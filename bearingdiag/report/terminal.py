"""Rich terminal rendering of bearings, frequencies and results (no computation here)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from rich.console import Console
from rich.table import Table

from bearingdiag.report.result_bearing import FAULT_KEYS, BearingInfo, Frequencies
from bearingdiag.report.wording import (
    BAND_METHODS,
    COLUMN_NOTES,
    METHODS_DOC,
    band_column_note,
    band_text,
    impulsiveness_text,
)

if TYPE_CHECKING:
    from bearingdiag.report.result import Result

_console: Console | None = None


def console() -> Console:
    """The shared stdout console."""
    global _console
    if _console is None:
        import sys

        # pipes and CI logs get a readable fixed width instead of rich's 80 columns
        _console = Console(highlight=False, width=None if sys.stdout.isatty() else 120)
    return _console


def render_catalog(bearings: list[Any]) -> None:
    """Table of catalog bearings."""
    t = Table(title="bearingdiag catalog")
    for col in ("name", "designation", "type", "Z", "D mm", "d_m mm", "α°"):
        t.add_column(col)
    for b in bearings:
        t.add_row(
            b.name,
            b.designation or "",
            b.type.value,
            f"{b.n_elements}" + (f"×{b.n_rows}" if b.n_rows > 1 else ""),
            f"{b.element_diameter_mm:g}",
            f"{b.pitch_diameter_mm:g}",
            f"{b.contact_angle_deg:g}",
        )
    console().print(t)


def render_bearing(b: Any) -> None:
    """Key/value table of one bearing with provenance."""
    t = Table(title=b.designation or b.name, show_header=True)
    t.add_column("field")
    t.add_column("value")
    t.add_column("source")
    for k, v in b.summary().items():
        if k in ("source", "notes", "assumed"):
            continue
        src = b.source.get(k, "")
        if k in b.assumed or (k.endswith("conformity") and b.conformity_assumed):
            src = ("assumed; " + src).strip("; ")
        if k == "clearance_classes":
            v = ", ".join(f"{c} {r['min_um']:g}–{r['max_um']:g}" for c, r in v.items()) + " µm"
        t.add_row(k, str(v), src)
    if b.conformity_assumed:
        t.add_row(
            "conformity",
            "0.52 / 0.52",
            "assumed default (deep-groove ball bearings 0.515–0.53; Harris & Kotzalas 2007)",
        )
    console().print(t)
    for n in b.notes:
        console().print(f"note: {n}")


def render_frequencies(b: BearingInfo, fr: Frequencies) -> None:
    """Classical vs corrected frequencies, slip window, load zone, ring modes.

    ``b`` and ``fr`` are the result's typed blocks (:mod:`bearingdiag.report.result_bearing`):
    everything shown was computed by the ``bearing`` layer.
    """
    c = console()
    rpm = fr.operating.rpm
    cl, co, win = fr.classical, fr.corrected, fr.slip_window
    t = Table(title=f"{b.label} at {rpm:g} rpm ({rpm / 60:.3f} Hz)")
    for col in ("", "classical Hz", "× shaft", "corrected Hz", "diff %", "slip window Hz"):
        t.add_column(col, justify="right")
    for k in FAULT_KEYS:
        lo, hi = getattr(win, f"{k}_hz")
        f_cl, f_co = getattr(cl, f"{k}_hz"), getattr(co, f"{k}_hz")
        t.add_row(
            k.upper(),
            f"{f_cl:.3f}",
            f"{f_cl / cl.shaft_hz:.5f}",
            f"{f_co:.3f}",
            f"{getattr(co.corrections_pct.total, k):+.3f}",
            f"{lo:.2f} – {hi:.2f}",
        )
    c.print(t)
    c.print(
        f"contact angle: {co.contact_angle_deg:.2f}° ({co.contact_angle_source}); "
        f"clearance: {_fmt(fr.operating.clearance_um, 'µm')} ({fr.operating.clearance_source}); "
        f"slip (cage lag) {100 * win.slip_min:g}–{100 * win.slip_max:g} %"
    )
    if co.mean_deflection_um is not None:
        dfm = co.corrections_pct.deformation
        c.print(
            f"deformation term: mean element deflection {co.mean_deflection_um:.2f} µm → "
            f"BPFO {dfm.bpfo:+.3f} %, "
            f"BPFI {dfm.bpfi:+.3f} % (negligible below ~0.1 %)"
        )
    if fr.load_zone is not None:
        lz = fr.load_zone
        c.print(
            f"load zone: ±{lz.half_angle_deg:.1f}° (ε = {lz.epsilon:.3f}), "
            f"Q_max = {lz.q_max_n:.0f} N "
            f"(Q_max·Z/F_r = {lz.q_max_z_over_fr:.3f}), ring approach δ_r = {lz.delta_r_um:.2f} µm"
        )
    if fr.ring_modes_hz:
        for ring in ("outer", "inner"):
            modes = getattr(fr.ring_modes_hz, ring)
            c.print(
                f"{ring}-ring bending modes: "
                + ", ".join(f"n={n}: {f / 1000:.2f} kHz" for n, f in modes.items())
            )
    for n in fr.notes:
        c.print(f"[yellow]note:[/] {n}")


def _fmt(v: float | None, unit: str) -> str:
    return "unknown" if v is None else f"{v:g} {unit}"


_FAULT_NAMES = {
    "none": "no bearing fault",
    "outer": "outer race",
    "inner": "inner race",
    "ball": "rolling element",
    "cage": "cage",
    "unknown": "unknown (no verdict)",
}
_CLASS_STYLE = {"good": "green", "watch": "yellow", "warning": "dark_orange", "alarm": "bold red"}


def render_result(res: Result, *, timings: bool = False) -> None:
    """Verdict table, evidence, band, indicators and severity of one analysis."""
    c = console()
    d = res.diagnosis
    fault = d.fault
    style = {"none": "green", "unknown": "yellow"}.get(fault, "bold red")
    src = res.source.file or "recording"
    op = res.operating
    c.print(f"[bold]{src}[/]  {res.bearing.label}  {op.rpm:.1f} rpm ({op.rpm_source})")
    c.print(
        f"verdict: [{style}]{_FAULT_NAMES.get(fault, fault)}[/]  "
        + (f"confidence {100 * d.confidence:.0f} %" if d.confidence is not None else "")
        + (f"  (also: {', '.join(d.also_detected)})" if d.also_detected else "")
    )
    c.print(_evidence_table(res))
    for col, note in COLUMN_NOTES.items():
        c.print(f"[dim]{col}: {note}[/]")
    c.print(f"[dim]band: {band_column_note(e.band_method for e in res.evidence)}[/]")
    c.print(f"[dim](method: {METHODS_DOC} §4–7)[/]")
    b = res.band.to_dict()
    what = BAND_METHODS.get(str(b.get("method")))
    c.print(f"analysis band: {band_text(b)}" + (f" — {what}" if what else ""))
    imp = impulsiveness_text(b)
    if imp:
        c.print(f"  {imp}")
    ind = res.indicators
    shown = (
        ("rms", "rms_m_s2", " m/s²"),
        ("peak", "peak_m_s2", " m/s²"),
        ("crest factor", "crest_factor", ""),
        ("kurtosis", "kurtosis", ""),
        ("skewness", "skewness", ""),
    )
    values = [(name, getattr(ind, k), unit) for name, k, unit in shown]
    c.print(
        "indicators: "
        + ", ".join(f"{name} {v:.3g}{unit}" for name, v, unit in values if v is not None)
        + (" (amplitudes unknown: unit counts)" if ind.rms_m_s2 is None else "")
    )
    iso = res.iso10816
    if iso.v_rms_mm_s is not None:
        c.print(
            f"ISO 10816-3: v_rms {iso.v_rms_mm_s:.3f} mm/s (10–1000 Hz) → zone "
            f"{iso.zone} (group {iso.group}, {iso.support})"
        )
    sev = res.severity.to_dict()  # the JSON block: Severity or SeverityNotAssessed
    if sev.get("class"):
        st = _CLASS_STYLE.get(sev["class"], "")
        c.print(
            f"severity: [{st}]{sev['class']}[/]"
            + (f"  {sev['summary']}" if sev.get("summary") else "")
        )
    if timings and res.timings_s:
        c.print("timings: " + ", ".join(f"{k} {1e3 * v:.0f} ms" for k, v in res.timings_s.items()))


def _evidence_table(res: Result) -> Table:
    """One row per fault family: where its lines were found and how far over the floor."""
    t = Table(title="evidence per fault family (squared envelope spectrum)")
    for col in (
        "family",
        "expected Hz",
        "found Hz",
        "slip %",
        "margin dB",
        "H2/H3 dB",
        "sidebands",
        "band",
        "detected",
    ):
        t.add_column(col, justify="right")
    for e in res.evidence:
        h23 = "/".join(
            f"{h.margin_db:.0f}" if h.margin_db > -1e9 else "–" for h in e.harmonics[1:3]
        )
        slip = "" if e.apparent_slip is None or not e.detected else f"{100 * e.apparent_slip:+.2f}"
        sb = ("yes" if e.sidebands_confirmed else "no") if e.sidebands and e.detected else "–"
        det = (
            "[bold red]YES[/]"
            if e.detected
            else (f"no ({e.explained_by})" if e.explained_by else "no")
        )
        t.add_row(
            e.fault,
            f"{e.expected_hz:.2f}",
            "" if e.found_hz is None else f"{e.found_hz:.2f}",
            slip,
            f"{e.margin_db:.1f}" if e.margin_db > -1e9 else "–",
            h23,
            sb,
            e.band_method,
            det,
        )
    return t
