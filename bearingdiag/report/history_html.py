"""The trend page of one asset (``history report ASSET --html``): self-contained HTML.

One panel per trended quantity — severity, envelope kurtosis, RMS, velocity RMS, each family's
margin — with one line per measurement point, the baseline span, the statistical alarm level,
the ×2/×4 factor levels, the change point, the first trend alarm and the forecast. Draws what
:mod:`bearingdiag.history.trend` computed.
"""

from __future__ import annotations

import io
import math
import os
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

#: Panels in page order: (indicator key or "severity", title).
PANELS = (
    ("severity", "severity class and compensated content (dB)"),
    ("envelope_kurtosis", "envelope kurtosis"),
    ("rms_m_s2", "RMS (m/s²)"),
    ("velocity_rms_mm_s", "velocity RMS, ISO 10816 band (mm/s)"),
    ("margin_db:outer", "outer-race margin (dB)"),
    ("margin_db:inner", "inner-race margin (dB)"),
    ("margin_db:ball", "ball margin (dB)"),
    ("margin_db:cage", "cage margin (dB)"),
)
_CLASSES = ("good", "watch", "warning", "alarm")
#: Above this many analyses per line, a line is drawn through per-pixel min/max pairs.
_DRAW_MAX = 1500


def _dt(text: str) -> datetime:
    return datetime.strptime(text, "%Y-%m-%dT%H:%M:%S.%fZ").replace(tzinfo=UTC)


def _thin(x: list[Any], y: list[float | None]) -> tuple[list[Any], list[float]]:
    """Points to draw: all of them, or per-slice min and max (peaks kept) above _DRAW_MAX."""
    pts = [(a, b) for a, b in zip(x, y, strict=True) if b is not None and math.isfinite(b)]
    if len(pts) <= _DRAW_MAX:
        return [p[0] for p in pts], [p[1] for p in pts]
    step = len(pts) / (_DRAW_MAX / 2)
    xs: list[Any] = []
    ys: list[float] = []
    for j in range(int(_DRAW_MAX / 2)):
        part = pts[int(j * step) : int((j + 1) * step)]
        if not part:
            continue
        lo = min(part, key=lambda p: p[1])
        hi = max(part, key=lambda p: p[1])
        for p in sorted((lo, hi), key=lambda p: p[0]):
            xs.append(p[0])
            ys.append(p[1])
    return xs, ys


def trend_figure_png(trend: Any) -> bytes:
    """The panels as one PNG."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    from matplotlib.figure import Figure

    panels = [
        (k, title)
        for k, title in PANELS
        if k == "severity" or any(k in {t.key for t in p.indicators} for p in trend.points)
    ]
    fig = Figure(figsize=(11, 2.1 * len(panels)), dpi=90, layout="constrained")
    axes = fig.subplots(len(panels), 1, sharex=True, squeeze=False)[:, 0]
    colors = ["#0550ae", "#bc4c00", "#1a7f37", "#8250df", "#9a6700", "#cf222e"]
    for ax, (key, title) in zip(axes, panels, strict=True):
        ax.set_title(title, loc="left", fontsize=10)
        ax.grid(True, alpha=0.3)
        twin = None
        for j, p in enumerate(trend.points):
            c = colors[j % len(colors)]
            times = [_dt(t) for t in p.times_utc]
            if key == "severity":
                cls = [_CLASSES.index(s) if s in _CLASSES else None for s in p.severity_class]
                xs, ys = _thin(times, cls)
                ax.step(xs, ys, where="post", color=c, lw=1.2, label=f"{p.point}: class")
                ax.set_yticks(range(4), _CLASSES)
                ax.set_ylim(-0.3, 3.3)
                if any(v is not None for v in p.severity_db):
                    twin = twin or ax.twinx()
                    xs, ys = _thin(times, list(p.severity_db))
                    twin.plot(xs, ys, "o", ms=2.5, color=c, alpha=0.6)
                    twin.set_ylabel("compensated content, dB", fontsize=8)
                continue
            keys = {t.key for t in p.indicators}
            if key not in keys:
                continue
            t = p.indicator(key)
            xs, ys = _thin(times, list(t.values))
            ax.plot(
                xs,
                ys,
                "-",
                color=c,
                lw=1.0,
                marker="." if len(xs) < 200 else None,
                ms=3,
                label=p.point,
            )
            # baseline span and levels: each analysis carries its bin's levels
            by_bin = {b.bin: b for b in t.baselines}
            for attr, style, name in (
                ("alarm_level", "--", "alarm level (mean + k·σ)"),
                ("alert_factor_level", ":", "×2 factor level"),
                ("danger_factor_level", "-.", "×4 factor level"),
            ):
                lv = [getattr(by_bin[b], attr) if by_bin[b].established else None for b in p.bins]
                lx, ly = _thin(times, lv)
                if lx:
                    ax.step(
                        lx,
                        ly,
                        where="post",
                        ls=style,
                        color=c,
                        lw=0.8,
                        alpha=0.8,
                        label=name if j == 0 else None,
                    )
            members = sorted(i for b in t.baselines for i in b.member_ids)
            if members:
                idx = {a: i for i, a in enumerate(p.analysis_ids)}
                first, last = idx[members[0]], idx[members[-1]]
                ax.axvspan(
                    times[first],
                    times[last],
                    color=c,
                    alpha=0.08,
                    label="baseline" if j == 0 else None,
                )
            if t.change_point is not None:
                ax.axvline(times[t.change_point.index], color=c, lw=1.0, ls="--", alpha=0.7)
            if t.alarm_index is not None and t.values[t.alarm_index] is not None:
                ax.plot(
                    [times[t.alarm_index]],
                    [t.values[t.alarm_index]],
                    "v",
                    color="#cf222e",
                    ms=8,
                    label="trend alarm" if j == 0 else None,
                )
            f = t.forecast
            if f is not None and not f.reached and f.eta_utc:
                eta = _dt(f.eta_utc)
                ax.plot(
                    [times[-1], eta],
                    [t.values[-1] or f.target_value, f.target_value],
                    ":",
                    color="#cf222e",
                    lw=1.2,
                    label="forecast" if j == 0 else None,
                )
                lo = _dt(f.eta_low_utc) if f.eta_low_utc else eta
                hi = _dt(f.eta_high_utc) if f.eta_high_utc else eta
                ax.plot(
                    [lo, hi],
                    [f.target_value, f.target_value],
                    "-",
                    color="#cf222e",
                    lw=4,
                    alpha=0.35,
                )
        if any(p.indicators for p in trend.points) and key != "severity":
            spec_log = key in ("rms_m_s2", "velocity_rms_mm_s", "envelope_kurtosis")
            if spec_log:
                ax.set_yscale("log")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7, loc="upper left", ncols=4)
    axes[-1].set_xlabel("recording time (UTC)")
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    return buf.getvalue()


def _context(trend: Any, png: bytes, title: str | None) -> dict[str, Any]:
    import base64

    from bearingdiag import __version__

    pts = []
    for p in trend.points:
        pts.append(
            {
                "point": p.point,
                "n": len(p.analysis_ids),
                "first": p.times_utc[0],
                "last": p.times_utc[-1],
                "baseline": p.indicators[0].baselines[0].method if p.indicators else "—",
                "bins": len(p.indicators[0].baselines) if p.indicators else 0,
                "alarm": p.first_alarm,
                "alarms": p.alarms,
                "change": p.change_point,
                "forecast": p.forecast,
                "forecast_indicator": p.forecast_indicator,
                "last_verdict": p.verdicts[-1],
            }
        )
    return {
        "version": __version__,
        "title": title or f"asset {trend.asset}",
        "asset": trend.asset,
        "points": pts,
        "config": trend.config,
        "baseline_source": trend.baseline_source,
        "png": "data:image/png;base64," + base64.b64encode(png).decode("ascii"),
    }


def render_trend_page(
    trend: Any, *, title: str | None = None, index_href: str | None = None
) -> str:
    """The trend page's HTML text (plots embedded as PNG)."""
    from bearingdiag.report.html import _environment

    ctx = _context(trend, trend_figure_png(trend), title)
    ctx["index_href"] = index_href
    return _environment().get_template("history.html.j2").render(**ctx)


def write_trend_page(
    trend: Any,
    path: str | os.PathLike[str],
    *,
    title: str | None = None,
    index_href: str | None = None,
) -> Path:
    """Write the trend page atomically; return its path."""
    from bearingdiag.io.write import atomic_path

    target = Path(os.fspath(path))
    target.parent.mkdir(parents=True, exist_ok=True)
    text = render_trend_page(trend, title=title, index_href=index_href)
    with atomic_path(target) as tmp:
        tmp.write_text(text, encoding="utf-8", newline="\n")
    return target
