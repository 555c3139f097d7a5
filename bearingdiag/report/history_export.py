"""CSV export of an asset's history: one row per analysis with its trend values and levels."""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Sequence
from typing import Any


def _cell(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return "" if not math.isfinite(v) else repr(v)
    return str(v)


def render_csv(trend: Any, rows: Sequence[Any]) -> str:
    """The CSV text of ``history export`` (units in the column names).

    Parameters
    ----------
    trend : AssetTrend
    rows : sequence of StoredAnalysis
        The same asset's analyses (for file and time source).
    """
    by_id = {r.id: r for r in rows}
    keys: list[str] = []
    for p in trend.points:
        for t in p.indicators:
            if t.key not in keys:
                keys.append(t.key)
    head = [
        "asset",
        "point",
        "analysis_id",
        "recorded_at_utc",
        "recorded_at_source",
        "file",
        "rpm",
        "radial_load_n",
        "condition_bin",
        "verdict",
        "severity_class",
        "severity_db",
    ]
    for k in keys:
        # margin_db:outer -> outer_margin_db; the other keys already carry their unit
        name = f"{k.split(':')[1]}_margin_db" if k.startswith("margin_db:") else k
        head += [name, f"{name}_alarm_level", f"{name}_above"]
    head += ["trend_alarm", "change_point"]
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(head)
    for p in trend.points:
        alarm_at: dict[int, list[str]] = {}
        for a in p.alarms:
            alarm_at.setdefault(a.index, []).append(a.indicator)
        cps = {t.change_point.index for t in p.indicators if t.change_point is not None}
        for i, aid in enumerate(p.analysis_ids):
            r = by_id.get(aid)
            line = [
                trend.asset,
                p.point,
                aid,
                p.times_utc[i],
                r.recorded_at_source if r else "",
                r.file if r else "",
                p.rpm[i],
                p.radial_load_n[i],
                p.bins[i],
                p.verdicts[i],
                p.severity_class[i],
                p.severity_db[i],
            ]
            have = {t.key: t for t in p.indicators}
            for k in keys:
                t = have.get(k)
                if t is None:
                    line += [None, None, None]
                    continue
                b = next(x for x in t.baselines if x.bin == p.bins[i])
                line += [t.values[i], b.alarm_level if b.established else None, t.exceed[i]]
            line += [" ".join(alarm_at.get(i, [])), i in cps]
            w.writerow([_cell(v) for v in line])
    return buf.getvalue()
