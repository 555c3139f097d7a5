"""Self-contained HTML reports: one page per recording, and the batch index.

Pages are rendered from jinja2 templates (``report/templates``) with the plots embedded as
base64 PNG, inline CSS and no scripts or external resources, so a page can be mailed or archived
on its own. The page of a recording holds the verdict and evidence tables, the squared envelope
spectrum with fault markers, the kurtogram with the chosen band, the raw and band-passed
waveform, the indicators and the warnings.
"""

from __future__ import annotations

import base64
import math
import os
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from bearingdiag.report.wording import (
    BAND_METHODS,
    COLUMN_NOTES,
    METHODS_DOC,
    band_column_note,
    band_text,
    impulsiveness_text,
)

_TEMPLATES = Path(__file__).with_name("templates")
_env: Any = None


def _environment() -> Any:
    global _env
    if _env is None:
        import jinja2

        _env = jinja2.Environment(
            loader=jinja2.FileSystemLoader(str(_TEMPLATES)),
            autoescape=jinja2.select_autoescape(["html", "j2"], default=True),
            undefined=jinja2.StrictUndefined,
            trim_blocks=True,
            lstrip_blocks=True,
            keep_trailing_newline=True,
        )
        _env.filters["num"] = _num
    return _env


def _num(value: Any, digits: int = 2, unit: str = "") -> str:
    """Format a number for a table cell ('—' when unknown)."""
    if value is None or isinstance(value, bool):
        return "—" if value is None else str(value)
    if isinstance(value, int):
        return f"{value} {unit}".rstrip()
    if isinstance(value, float):
        v = value
        if not math.isfinite(v):
            return "—"
        text = f"{v:.{digits}f}"
        return f"{text} {unit}".rstrip()
    return str(value)


def _png_uri(png: bytes | None) -> str:
    return "data:image/png;base64," + base64.b64encode(png or b"").decode("ascii")


_FAULT_NAMES = {
    "none": "no bearing fault",
    "outer": "outer-race fault",
    "inner": "inner-race fault",
    "ball": "rolling-element fault",
    "cage": "cage fault",
}


def _get(d: Any, *path: str) -> Any:
    for key in path:
        if not isinstance(d, dict):
            return None
        d = d.get(key)
    return d


def _fmt(value: Any, digits: int = 3, unit: str = "") -> str | None:
    """A number with its unit for the severity table; None when absent (the row is left out)."""
    if value is None or isinstance(value, dict | list):
        return None
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int):
        return f"{value} {unit}".rstrip()
    if isinstance(value, float):
        if not math.isfinite(value):
            return None
        big_or_tiny = abs(value) >= 1e4 or 0 < abs(value) < 1e-3
        text = f"{value:.{digits}g}" if big_or_tiny else f"{value:.{digits}f}"
        return f"{text} {unit}".rstrip()
    return str(value)


def _severity_tables(sev: dict[str, Any]) -> tuple[list[dict[str, str]], list[dict[str, str]]]:
    """The severity block as a readable table (label, value with unit, what it means) and the
    envelope-band trend values as a second table. Only what the assessment computed is shown;
    rows whose value is absent are left out."""
    raw = sev.get("raw") or {}
    tf = sev.get("transmission_factor")
    tf = tf if isinstance(tf, dict) else {"value": tf} if tf is not None else {}
    comp = sev.get("compensated") or {}
    thr = sev.get("thresholds") or {}
    cf = sev.get("cyclic_fraction") or {}
    unit = str(raw.get("unit") or comp.get("unit") or "")
    unit = unit.replace("(m/s^2)^2", "(m/s²)²").replace("m/s^2", "m/s²")
    clear = _fmt(sev.get("clearance_um"), 1, "µm")
    if clear and sev.get("clearance_source"):
        clear += f" ({sev['clearance_source']})"
    warn, alarm = thr.get("eta_warning"), thr.get("eta_alarm")
    rows = [
        ("class", sev.get("class"), "good / watch / warning / alarm, from η and the detection"),
        ("fault family assessed", sev.get("fault"), ""),
        (
            "cyclic fraction η",
            _fmt(cf.get("eta"), 2),
            str(cf.get("meaning") or "share of the band's envelope power in the fault's impacts"),
        ),
        ("η at the operating clearance", _fmt(cf.get("eta_operating"), 2), ""),
        (
            "class thresholds on η",
            f"watch/warning ≥ {warn:g}, alarm ≥ {alarm:g}"
            if isinstance(warn, int | float) and isinstance(alarm, int | float)
            else None,
            "",
        ),
        (
            "envelope content H of the family",
            _fmt(raw.get("h_km"), 3, unit),
            f"sum of its {raw.get('k')} harmonic line(s) above the floor"
            + (f" and {raw['m']} sideband order(s)" if raw.get("m") else ""),
        ),
        ("H / envelope DC", _fmt(raw.get("h_km_normalised"), 3), "content relative to the mean"),
        ("lines above the noise", _fmt(raw.get("lines_significant"), 0), ""),
        ("strongest line margin", _fmt(raw.get("margin_db"), 1, "dB"), "above the local floor"),
        ("clearance", clear, "diametral internal clearance used for the compensation"),
        (
            "transmission factor T",
            _fmt(tf.get("value"), 3),
            "clearance compensation from the simulator (experimental, no published method)",
        ),
        ("compensated H", _fmt(comp.get("h_km"), 3, unit), "H divided by T"),
        (
            "compensation significant",
            _fmt(sev.get("significant")),
            "|T − 1| above the uncertainty",
        ),
        ("uncertainty", _fmt(sev.get("uncertainty_db"), 2, "dB"), "of H (measurement and model)"),
        ("ISO 10816-3 zone", sev.get("iso10816_zone"), "broadband velocity 10–1000 Hz"),
        ("load zone", _fmt(sev.get("load_zone")), "experimental estimate"),
        ("status", sev.get("status"), ""),
    ]
    table = [
        {"name": n, "value": str(v), "meaning": m} for n, v, m in rows if v is not None and v != ""
    ]
    bands = _get(raw, "envelope_bands", "bands") or {}
    env = []
    for name, b in bands.items() if isinstance(bands, dict) else ():
        lo_hi = b.get("band_hz") or [None, None]
        env.append(
            {
                "name": str(name),
                "band": f"{lo_hi[0]:g}–{lo_hi[1]:g} Hz" if None not in lo_hi else "—",
                "pk_pk": _fmt(b.get("pk_pk_g"), 3, "g") or "—",
                "rms": _fmt(b.get("rms_g"), 3, "g") or "—",
                "note": "cut at the Nyquist frequency" if b.get("truncated_by_nyquist") else "",
            }
        )
    return table, env


def report_context(
    result: Any, *, title: str | None = None, index_href: str | None = None
) -> dict[str, Any]:
    """Everything the recording page shows, as plain values (plots as data URIs)."""
    from bearingdiag.report import plots

    doc = result.to_dict()
    diag = doc.get("diagnosis") or {}
    sev = doc.get("severity") or {}
    iso = doc.get("iso10816") or {}
    op = doc.get("operating") or {}
    src = doc.get("source") or {}
    corr = (doc.get("frequencies") or {}).get("corrected") or {}
    clas = (doc.get("frequencies") or {}).get("classical") or {}
    fault = diag.get("fault") or "none"
    families = []
    for ev in doc.get("evidence") or []:
        hs = ev.get("harmonics") or []
        sb = ev.get("sidebands") or []
        families.append(
            {
                "fault": ev.get("fault"),
                "expected_hz": ev.get("expected_hz"),
                "found_hz": ev.get("found_hz"),
                "margin_db": ev.get("margin_db"),
                "detected": bool(ev.get("detected")),
                "harmonics": f"{sum(1 for h in hs if h.get('passed'))}/{len(hs)}",
                "sidebands": f"{sum(1 for s in sb if s.get('passed'))}/{len(sb)}" if sb else "—",
                "sidebands_confirmed": bool(ev.get("sidebands_confirmed")),
                "band_method": ev.get("band_method") or "",
                "explained_by": ev.get("explained_by"),
                "p_value": ev.get("p_value"),
                "winner": ev.get("fault") == fault,
                "notes": list(ev.get("notes") or []),
            }
        )
    freq_rows = []
    for key, label in (
        ("ftf_hz", "FTF (cage)"),
        ("bpfo_hz", "BPFO (outer race)"),
        ("bpfi_hz", "BPFI (inner race)"),
        ("bsf_hz", "BSF (ball spin)"),
        ("bdf_hz", "BDF (ball defect, 2×BSF)"),
        ("shaft_hz", "shaft"),
    ):
        if key in corr or key in clas:
            freq_rows.append(
                {"name": label, "classical": clas.get(key), "corrected": corr.get(key)}
            )
    indicators = [
        {"name": k, "value": v, "unit": _unit_of(k)}
        for k, v in (doc.get("indicators") or {}).items()
        if isinstance(v, int | float) and not isinstance(v, bool)
    ]
    severity_rows, envelope_rows = _severity_tables(sev)
    band = doc.get("band") or {}
    bearing = doc.get("bearing") or {}
    return {
        "title": title or os.path.basename(str(src.get("file") or "recording")),
        "index_href": index_href,
        "file": src.get("file") or "",
        "schema": doc.get("schema"),
        "version": doc.get("version"),
        "fault": fault,
        "fault_name": _FAULT_NAMES.get(fault, fault),
        "confidence": diag.get("confidence"),
        "also_detected": list(diag.get("also_detected") or []),
        "severity_class": sev.get("class"),
        "severity_rows": severity_rows,
        "envelope_rows": envelope_rows,
        "severity_summary": sev.get("summary"),
        "severity_reasons": [str(x) for x in sev.get("class_reasons") or []],
        "severity_notes": [str(x) for x in sev.get("notes") or []],
        "iso_zone": iso.get("zone"),
        "v_rms_mm_s": iso.get("v_rms_mm_s"),
        "rpm": op.get("rpm"),
        "rpm_source": op.get("rpm_source"),
        "shaft_hz": op.get("shaft_hz"),
        "radial_load_n": op.get("radial_load_n"),
        "axial_load_n": op.get("axial_load_n"),
        "clearance_um": op.get("clearance_um"),
        "clearance_source": op.get("clearance_source"),
        "bearing_name": bearing.get("designation") or bearing.get("name") or "",
        "asset": src.get("asset_id"),
        "fs_hz": src.get("fs_hz"),
        "duration_s": src.get("duration_s"),
        "unit": src.get("unit"),
        "band": band,
        "band_text": band_text(band),
        "band_method_text": BAND_METHODS.get(str(band.get("method")), ""),
        "impulsiveness_text": impulsiveness_text(band),
        "column_notes": COLUMN_NOTES,
        "band_note": band_column_note(f["band_method"] for f in families),
        "methods_doc": METHODS_DOC,
        "families": families,
        "freq_rows": freq_rows,
        "indicators": indicators,
        "warnings": list(doc.get("warnings") or []),
        "img_ses": _png_uri(plots.plot_ses(result)),
        "img_kurtogram": _png_uri(plots.plot_kurtogram(result)),
        "img_waveform": _png_uri(plots.plot_waveform(result)),
        "img_orders": _orders_png(result),  # variable speed (report/order_plots.py)
    }


def _orders_png(result: Any) -> str | None:
    from bearingdiag.report import order_plots

    return _png_uri(order_plots.plot_orders(result)) if order_plots.has_orders(result) else None


def render_report(result: Any, *, title: str | None = None, index_href: str | None = None) -> str:
    """The HTML page of one recording.

    Parameters
    ----------
    result : Result
        From :func:`bearingdiag.diagnose.pipeline.analyze` (with its artifacts).
    title : str, optional
        Page title (default: the recording's file name).
    index_href : str, optional
        Relative link to the batch index, shown at the top of the page.

    Returns
    -------
    str
        A self-contained HTML5 document (plots as base64 PNG, no external resources).
    """
    ctx = report_context(result, title=title, index_href=index_href)
    return _environment().get_template("report.html.j2").render(**ctx)


def write_report(result: Any, path: str | os.PathLike[str], *, title: str | None = None) -> Path:
    """Write the HTML page of one recording atomically (what ``analyze --html FILE`` writes).

    Returns
    -------
    Path
        The file written.
    """
    from bearingdiag.io.write import atomic_path

    target = Path(os.fspath(path))
    text = render_report(result, title=title)
    with atomic_path(target) as tmp:
        tmp.write_text(text, encoding="utf-8", newline="\n")
    return target


def index_context(
    rows: Iterable[Any],
    *,
    fail_on: str = "alarm",
    interrupted: bool = False,
    asset_pages: dict[str, str] | None = None,
) -> dict[str, Any]:
    """The batch index's rows, worst first, and its counts."""
    from bearingdiag.report.summary import crosses, effective_class, severity_sort_key

    rows = sorted(rows, key=severity_sort_key)
    items = []
    counts = {"total": len(rows), "analysed": 0, "errors": 0, "crossed": 0, "faults": 0}
    for r in rows:
        err = getattr(r, "error", None)
        crossed = crosses(r, fail_on)
        if err is None:
            counts["analysed"] += 1
            counts["faults"] += int(getattr(r, "fault", "none") != "none")
        elif getattr(r, "error_kind", None) != "interrupted":
            counts["errors"] += 1
        counts["crossed"] += int(crossed)
        cls = effective_class(r) if err is None else None
        items.append(
            {
                "file": r.file,
                "href": getattr(r, "html_path", None),
                "json": getattr(r, "json_path", None),
                "asset": getattr(r, "asset", None),
                "fault": getattr(r, "fault", None),
                "confidence": getattr(r, "confidence", None),
                "severity": cls if cls else ("unknown" if err is None else ""),
                "iso_zone": getattr(r, "iso_zone", None),
                "margin_db": getattr(r, "margin_db", None),
                "rpm": getattr(r, "rpm", None),
                "rpm_source": getattr(r, "rpm_source", None),
                "error": err,
                "crossed": crossed,
                "report_error": getattr(r, "report_error", None),
            }
        )
    pages = dict(sorted((asset_pages or {}).items()))
    for it in items:
        it["asset_href"] = pages.get(it["asset"]) if it["asset"] else None
    return {
        "rows": items,
        "counts": counts,
        "fail_on": fail_on,
        "interrupted": interrupted,
        "asset_pages": pages,
    }


def render_index(
    rows: Iterable[Any],
    *,
    fail_on: str = "alarm",
    interrupted: bool = False,
    asset_pages: dict[str, str] | None = None,
) -> str:
    """The batch ``index.html``: one line per recording, worst severity first, linking its page.

    Parameters
    ----------
    rows : iterable of Row-like
        :class:`bearingdiag.batch.Row` (``html_path`` relative to the index's folder).
    fail_on : str
        Threshold shown and used to flag rows.
    interrupted : bool
        Say that the run was stopped before the end.
    asset_pages : dict, optional
        Asset id → its trend page (``batch --store``), linked from the asset column.

    Returns
    -------
    str
    """
    ctx = index_context(rows, fail_on=fail_on, interrupted=interrupted, asset_pages=asset_pages)
    return _environment().get_template("index.html.j2").render(**ctx)


def write_index(
    rows: Iterable[Any],
    path: str | os.PathLike[str],
    *,
    fail_on: str = "alarm",
    interrupted: bool = False,
    asset_pages: dict[str, str] | None = None,
) -> Path:
    """Write the batch index atomically.

    Returns
    -------
    Path
        The file written.
    """
    from bearingdiag.io.write import atomic_path

    target = Path(os.fspath(path))
    text = render_index(rows, fail_on=fail_on, interrupted=interrupted, asset_pages=asset_pages)
    with atomic_path(target) as tmp:
        tmp.write_text(text, encoding="utf-8", newline="\n")
    return target


def _unit_of(key: str) -> str:
    """The unit a result key names (``rms_m_s2`` → m/s², ``zero_crossing_rate_hz`` → Hz)."""
    for suffix, unit in (("_m_s2", "m/s²"), ("_hz", "Hz"), ("_mm_s", "mm/s"), ("_db", "dB")):
        if key.endswith(suffix):
            return unit
    return ""
