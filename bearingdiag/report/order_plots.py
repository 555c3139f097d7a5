"""Figures of a variable-speed analysis: the speed curve with its confidence, the rpm–order map
with the fault orders marked, and the squared envelope order spectrum with family markers.
"""

from __future__ import annotations

import os
from typing import IO, Any

import numpy as np

from bearingdiag.report.plots import _LABELS, _doc, _figure, _save

_COLORS = {"outer": "tab:red", "inner": "tab:blue", "ball": "tab:green", "cage": "tab:purple"}


def has_orders(result: Any) -> bool:
    """True when the analysis carries a speed profile (tacho, profile or tracked)."""
    prof = (_doc(result).get("operating") or {}).get("speed_profile")
    return bool(prof and prof.get("curve"))


def _fault_orders(doc: dict[str, Any]) -> dict[str, float]:
    orders = (doc.get("diagnosis") or {}).get("orders") or []
    if orders:
        return {o["fault"]: float(o["expected_order"]) for o in orders}
    shaft = float((doc.get("operating") or {}).get("shaft_hz") or 0.0)
    out = {}
    for ev in doc.get("evidence") or []:
        if shaft > 0 and ev.get("expected_hz"):
            out[ev["fault"]] = float(ev["expected_hz"]) / shaft
    return out


def draw_speed(ax: Any, doc: dict[str, Any]) -> None:
    """Speed curve (rpm) over time, coloured by confidence; lost steps shaded."""
    prof = doc["operating"]["speed_profile"]
    c = prof["curve"]
    t = np.asarray(c["time_s"])
    r = np.asarray(c["rpm"])
    conf = np.asarray(c["confidence"])
    lost = np.asarray(c["lost"], dtype=bool)
    ax.plot(t, r, color="0.3", lw=1.0)
    sc = ax.scatter(t, r, c=conf, cmap="viridis", vmin=0, vmax=1, s=6, zorder=3)
    if lost.any():
        ax.fill_between(t, r.min(), r.max(), where=lost, color="tab:red", alpha=0.15, lw=0)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("shaft speed [rpm]")
    ax.set_title(
        f"speed ({prof['source']}, {prof['domain']} domain): {prof['min_rpm']:.0f}–"
        f"{prof['max_rpm']:.0f} rpm, mean {prof['mean_rpm']:.0f} rpm; colour = confidence "
        "(0–1), red = lost",
        fontsize=8,
    )
    ax.figure.colorbar(sc, ax=ax, pad=0.01, fraction=0.03)


def draw_order_map(ax: Any, omap: Any, fault_orders: dict[str, float]) -> None:
    """rpm–order map (squared envelope level, dB re median) with fault orders 1–3× marked."""
    lv = np.clip(omap.level_db, 0.0, None)
    ax.pcolormesh(omap.order, omap.rpm, lv, shading="nearest", cmap="magma", rasterized=True)
    for fam, o in fault_orders.items():
        for k in (1, 2, 3):
            if k * o <= omap.order[-1]:
                ax.axvline(k * o, color=_COLORS.get(fam, "w"), ls="--", lw=0.7)
    ax.set_xlabel("order [× shaft speed]")
    ax.set_ylabel("shaft speed [rpm]")
    ax.set_title("rpm–order map of the squared envelope (dB re median); dashed: fault orders "
                 "1–3×", fontsize=8)  # fmt: skip


def draw_order_spectrum(ax: Any, doc: dict[str, Any], result: Any) -> None:
    """Squared envelope order spectrum of the analysed band with k·order markers per family."""
    art = getattr(result, "artifacts", None)
    shaft = float(doc["operating"].get("shaft_hz") or 0.0)
    fo = _fault_orders(doc)
    if art is None or art.ses_alpha_hz is None or shaft <= 0:
        ax.text(0.5, 0.5, "no envelope spectrum kept", ha="center", transform=ax.transAxes)
        return
    o = np.asarray(art.ses_alpha_hz) / shaft
    a = np.asarray(art.ses_amplitude)
    top = 3.5 * max(fo.values()) if fo else o[-1]
    m = (o > 0) & (o <= top)
    ax.plot(o[m], a[m], color="0.2", lw=0.6)
    for fam, fv in fo.items():
        for k in (1, 2, 3):
            label = f"{_LABELS.get(fam, fam)}/f_s = {fv:.3f}" if k == 1 else None
            ax.axvline(k * fv, color=_COLORS.get(fam, "k"), ls="--", lw=0.7, label=label)
    domain = doc["operating"]["speed_profile"]["domain"]
    ax.set_xlabel("order [× shaft speed]" if domain == "order" else
                  "order [× mean shaft speed] (time-domain SES)")  # fmt: skip
    unit = doc.get("source", {}).get("unit", "")
    ax.set_ylabel(f"SES amplitude [({unit})²]" if unit else "SES amplitude")
    ax.legend(fontsize=7, loc="upper right")
    diag = doc.get("diagnosis") or {}
    ax.set_title(f"squared envelope order spectrum; verdict: {diag.get('fault')}", fontsize=8)


def plot_orders(
    result: Any,
    out: str | os.PathLike[str] | IO[bytes] | None = None,
    *,
    fmt: str | None = None,
) -> bytes | None:
    """The variable-speed figure: speed curve, rpm–order map, envelope order spectrum.

    Parameters
    ----------
    result : Result
        An analysis with ``operating.speed_profile`` (and artifacts for the map and spectrum).
    out : path, binary file or None
        Where to write (format from the suffix); None returns PNG bytes.
    fmt : str, optional

    Returns
    -------
    bytes or None
    """
    from bearingdiag.diagnose.order_domain import curve_from_doc, order_map

    doc = _doc(result)
    fig = _figure(9.0, 9.0, hspace=0.45, top=0.95, bottom=0.06, right=0.95)
    axes = fig.subplots(3, 1)
    if not has_orders(result):
        axes[0].text(0.5, 0.5, "constant speed: no speed profile", ha="center")
        return _save(fig, out, fmt)
    draw_speed(axes[0], doc)
    fo = _fault_orders(doc)
    art = getattr(result, "artifacts", None)
    band = doc.get("band") or {}
    if art is not None and art.raw is not None and band.get("bandwidth_hz"):
        fs = float(art.raw_fs)
        lo = max(float(band["center_hz"]) - float(band["bandwidth_hz"]) / 2, 0.0)
        hi = min(float(band["center_hz"]) + float(band["bandwidth_hz"]) / 2, fs / 2)
        curve = curve_from_doc(doc["operating"]["speed_profile"])
        top = 3.5 * max(fo.values()) if fo else 20.0
        omap = order_map(np.asarray(art.raw), fs, curve, (lo, hi), top)
        draw_order_map(axes[1], omap, fo)
    else:
        axes[1].text(0.5, 0.5, "no raw signal kept", ha="center", transform=axes[1].transAxes)
    draw_order_spectrum(axes[2], doc, result)
    return _save(fig, out, fmt)


__all__ = ["draw_order_map", "draw_order_spectrum", "draw_speed", "has_orders", "plot_orders"]
