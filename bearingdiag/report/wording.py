"""Words the reports use for what the analysis computed: one definition for terminal, HTML, plots.

Nothing is computed here: these functions only phrase fields of a result's JSON document
(``band``, ``evidence``) so that the terminal, the HTML page and the plot titles describe the
analysis band and the evidence columns the same way. The methods are explained in
``docs/methods.md`` (§4 bands, §5 impulsiveness, §6 family test).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any

#: Where the method behind each column and band is written up.
METHODS_DOC = "docs/methods.md"

#: What each band method means, for a reader who has not read the code.
BAND_METHODS = {
    "kurtogram": "most impulsive band of the fast kurtogram (Antoni 2007)",
    "kurtogram-low": "most impulsive band of the fast kurtogram below the demodulation floor,"
    " shaft-synchronous lines removed (Antoni 2007)",
    "targeted": "cell of the fast kurtogram's tree whose envelope spectrum holds the strongest"
    " fault series (Smith et al. 2019), p-values times the cells searched",
    "cpw": "cepstrally pre-whitened signal, whole band above the high-pass"
    " (Borghesani et al. 2013)",
    "drs": "after discrete/random separation (Antoni & Randall 2004)",
    "full": "whole band",
}

#: What the evidence columns that need it mean (terminal footnote, HTML table caption).
COLUMN_NOTES = {
    "margin dB": "the family's fundamental line above the local noise floor of the envelope "
    "spectrum",
    "H2/H3 dB": "the same for its 2nd and 3rd harmonics (–: no line found)",
}

#: Each band method in a few words, for the evidence table's ``band`` column.
BAND_SHORT = {
    "kurtogram": "the most impulsive band (Antoni 2007)",
    "kurtogram-low": "the most impulsive band below the demodulation floor (Antoni 2007)",
    "targeted": "the kurtogram-tree cell whose envelope spectrum holds the strongest fault"
    " series (Smith et al. 2019)",
    "cpw": "the cepstrally pre-whitened signal, whole band (Borghesani et al. 2013)",
    "drs": "after discrete/random separation (Antoni & Randall 2004)",
    "full": "the whole band",
}


def band_column_note(methods: Iterable[str]) -> str:
    """The ``band`` column's note: every band method the evidence table names, explained.

    Parameters
    ----------
    methods : iterable of str
        The table's ``band`` column (the evidence's ``band_method``), in row order.

    Returns
    -------
    str
        Starts in lower case; each method once, in the order the table first names it.

    >>> band_column_note(["full", "full"])
    'where the envelope was taken: full = the whole band'
    """
    named = dict.fromkeys(str(m) for m in methods)
    parts = [f"{m} = {BAND_SHORT.get(m, f'see {METHODS_DOC} §4')}" for m in named]
    return "where the envelope was taken: " + ", ".join(parts)


def _finite(v: Any) -> float | None:
    try:
        f = float(v)
    except (TypeError, ValueError):
        return None
    return f if math.isfinite(f) else None


def band_edges_hz(band: dict[str, Any]) -> tuple[float, float] | None:
    """(low, high) edges of the analysis band in Hz, from its centre and width; None if unknown."""
    fc, bw = _finite(band.get("center_hz")), _finite(band.get("bandwidth_hz"))
    if fc is None or bw is None:
        return None
    return max(fc - bw / 2, 0.0), fc + bw / 2


def level_text(level: Any) -> str | None:
    """A kurtogram level rounded as the tree defines it (0, 1, 1.6, 2, 2.6, …), or None.

    >>> level_text(3.584962500721156), level_text(0.0), level_text(None)
    ('3.6', '0', None)
    """
    lv = _finite(level)
    if lv is None:
        return None
    return f"{lv:.0f}" if abs(lv - round(lv)) < 1e-9 else f"{lv:.1f}"


def band_text(band: dict[str, Any]) -> str:
    """The analysis band in one phrase, the same in the terminal, the HTML and every plot.

    >>> band_text({"method": "kurtogram", "center_hz": 13716.0, "bandwidth_hz": 22568.0,
    ...            "level": 0.0})
    'kurtogram band 2.43–25.00 kHz (level 0)'
    >>> band_text({"method": "cpw", "center_hz": 4215.5, "bandwidth_hz": 3569.0, "level": None})
    'cpw band 2.43–6.00 kHz'
    """
    method = str(band.get("method") or "?")
    edges = band_edges_hz(band)
    where = f" {edges[0] / 1e3:.2f}–{edges[1] / 1e3:.2f} kHz" if edges else ""
    lv = level_text(band.get("level"))
    return f"{method} band{where}" + (f" (level {lv})" if lv is not None else "")


def impulsiveness_text(band: dict[str, Any], threshold: float = 3.0) -> str:
    """The band's kurtosis and impulsiveness z with what z means.

    >>> text = impulsiveness_text({"kurtosis": 4.7434, "impulsive_z": 525.88})
    >>> text.startswith("band kurtosis 4.74; impulsiveness z = 526 ("), text.endswith("z ≥ 3)")
    (True, True)
    """
    k, z = _finite(band.get("kurtosis")), _finite(band.get("impulsive_z"))
    parts = []
    if k is not None:
        parts.append(f"band kurtosis {k:.2f}")
    if z is not None:
        zt = f"{z:.0f}" if abs(z) >= 100 else f"{z:.1f}"
        parts.append(
            f"impulsiveness z = {zt} (kurtosis over its Gaussian-noise spread; "
            f"impulsive when z ≥ {threshold:g})"
        )
    return "; ".join(parts)


__all__ = [
    "BAND_METHODS",
    "BAND_SHORT",
    "COLUMN_NOTES",
    "METHODS_DOC",
    "band_column_note",
    "band_edges_hz",
    "band_text",
    "impulsiveness_text",
    "level_text",
]
