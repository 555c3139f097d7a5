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
    severity_rows = []
    for k, v in sev.items():  # scalars, and one level of nested groups (compensated, T, ...)
        if k in ("class", "summary", "class_reasons", "notes", "thresholds"):
            continue
        if isinstance(v, dict):
            severity_rows.extend(
                {"name": f"{k}.{k2}", "value": v2}
                for k2, v2 in v.items()
                if not isinstance(v2, dict | list)
            )
        elif not isinstance(v, list):
            severity_rows.append({"name": k, "value": v})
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
        "half_bw_hz": (
            float(band["bandwidth_hz"]) / 2 if band.get("bandwidth_hz") is not None else None
        ),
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
    rows: Iterable[Any], *, fail_on: str = "alarm", interrupted: bool = False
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
    return {"rows": items, "counts": counts, "fail_on": fail_on, "interrupted": interrupted}


def render_index(rows: Iterable[Any], *, fail_on: str = "alarm", interrupted: bool = False) -> str:
    """The batch ``index.html``: one line per recording, worst severity first, linking its page.

    Parameters
    ----------
    rows : iterable of Row-like
        :class:`bearingdiag.batch.Row` (``html_path`` relative to the index's folder).
    fail_on : str
        Threshold shown and used to flag rows.
    interrupted : bool
        Say that the run was stopped before the end.

    Returns
    -------
    str
    """
    ctx = index_context(rows, fail_on=fail_on, interrupted=interrupted)
    return _environment().get_template("index.html.j2").render(**ctx)


def write_index(
    rows: Iterable[Any],
    path: str | os.PathLike[str],
    *,
    fail_on: str = "alarm",
    interrupted: bool = False,
) -> Path:
    """Write the batch index atomically.

    Returns
    -------
    Path
        The file written.
    """
    from bearingdiag.io.write import atomic_path

    target = Path(os.fspath(path))
    text = render_index(rows, fail_on=fail_on, interrupted=interrupted)
    with atomic_path(target) as tmp:
        tmp.write_text(text, encoding="utf-8", newline="\n")
    return target


def _unit_of(key: str) -> str:
    """The unit a result key names (``rms_m_s2`` → m/s², ``zero_crossing_rate_hz`` → Hz)."""
    for suffix, unit in (("_m_s2", "m/s²"), ("_hz", "Hz"), ("_mm_s", "mm/s"), ("_db", "dB")):
        if key.endswith(suffix):
            return unit
    return ""
