"""JUnit XML for ``batch --store … --fail-on trend-alarm``: one test case per asset.

An asset with a *new* trend alarm (one the store had not seen before this batch) is a failure;
known alarms are listed in the case's output. Recordings that could not be analysed form one
error case, so none is silently dropped.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from pathlib import Path
from typing import Any


def render_trend_junit(
    trends: Sequence[Any],
    new_alarms: Sequence[Any],
    errors: Sequence[str] = (),
    *,
    suite: str = "bearingdiag history",
) -> str:
    """The JUnit document.

    Parameters
    ----------
    trends : sequence of AssetTrend
    new_alarms : sequence of AlarmRow
    errors : sequence of str
        One line per recording that could not be analysed.
    """
    new_by_asset: dict[str, list[Any]] = {}
    for a in new_alarms:
        new_by_asset.setdefault(a.asset, []).append(a)
    root = ET.Element("testsuites")
    n_fail = sum(1 for t in trends if t.asset in new_by_asset)
    ts = ET.SubElement(
        root,
        "testsuite",
        name=suite,
        tests=str(len(trends) + (1 if errors else 0)),
        failures=str(n_fail),
        errors=str(1 if errors else 0),
        skipped="0",
    )
    for t in sorted(trends, key=lambda t: t.asset):
        case = ET.SubElement(ts, "testcase", classname="bearingdiag.history", name=t.asset)
        lines = []
        for p in t.points:
            line = f"point {p.point}: {len(p.analysis_ids)} analyses"
            if p.first_alarm is not None:
                a = p.first_alarm
                line += f"; trend alarm {a.indicator} at {a.recorded_at_utc}"
            if p.change_point is not None:
                line += f"; change point {p.change_point.recorded_at_utc}"
            if p.forecast is not None and p.forecast.eta_utc and not p.forecast.reached:
                line += f"; {p.forecast_indicator} reaches its {p.forecast.target} at "
                line += p.forecast.eta_utc
            lines.append(line)
        new = new_by_asset.get(t.asset)
        if new:
            msg = "; ".join(
                f"{a.point}: {a.indicator} {a.value:.4g} > {a.level:.4g} at {a.recorded_at_utc}"
                for a in new
            )
            fail = ET.SubElement(
                case, "failure", message=f"new trend alarm: {msg}", type="TrendAlarm"
            )
            fail.text = msg
        ET.SubElement(case, "system-out").text = "\n".join(lines)
    if errors:
        case = ET.SubElement(
            ts, "testcase", classname="bearingdiag.history", name="recordings not analysed"
        )
        e = ET.SubElement(
            case, "error", message=f"{len(errors)} recordings not analysed", type="InputError"
        )
        e.text = "\n".join(errors)
    ET.indent(root)
    return '<?xml version="1.0" encoding="utf-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def write_trend_junit(
    path: str | os.PathLike[str],
    trends: Sequence[Any],
    new_alarms: Sequence[Any],
    errors: Sequence[str] = (),
) -> Path:
    """Write :func:`render_trend_junit` atomically."""
    from bearingdiag.io.write import atomic_path

    target = Path(os.fspath(path))
    text = render_trend_junit(trends, new_alarms, errors)
    with atomic_path(target) as tmp:
        tmp.write_text(text, encoding="utf-8", newline="\n")
    return target
