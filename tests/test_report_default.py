"""The report of a default analysis: every band on, as a user runs it.

``test_report.py`` and ``test_report_wording.py`` leave the targeted band out (their plots
outline a kurtogram band). With the default bands the targeted band wins the committed outer
sample (an SKF 6205 at 1797 rpm with an outer-race defect, made by the 5-DOF simulator), so
this is the output no other test reads. Each test compares what the terminal, the HTML page
and the plots say with what the library computed: the band shown is the band the diagnosed
family was found in, its edges are the library's, every band named is explained, every
number carries its unit.
"""

from __future__ import annotations

import html as html_lib
import io
import re
from pathlib import Path

import numpy as np
import pytest
from rich.console import Console

from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.io import read
from bearingdiag.report import html, plots, terminal
from bearingdiag.report.wording import BAND_METHODS, band_edges_hz, band_text

SAMPLE = Path(__file__).resolve().parents[1] / "sample_data"
#: CWRU drive-end SKF 6205 published BPFO multiple of shaft speed (the data README).
BPFO_X = 3.5848
SHAFT_HZ = 1797 / 60


@pytest.fixture(scope="module")
def outer():
    return analyze(read(SAMPLE / "outer.wav"), "skf-6205")  # the default configuration


@pytest.fixture(scope="module")
def page(outer) -> str:
    return html.render_report(outer)


def _terminal_text(result, monkeypatch) -> str:
    out = io.StringIO()
    monkeypatch.setattr(terminal, "_console", Console(file=out, width=200, highlight=False))
    terminal.render_result(result)
    return out.getvalue()


def _winner(result):
    return next(e for e in result.evidence if e.fault == result.diagnosis.fault)


def _cells(row_html: str) -> list[str]:
    return [html_lib.unescape(re.sub(r"<[^>]+>", "", c)).strip()
            for c in re.findall(r"<t[dh][^>]*>(.*?)</t[dh]>", row_html, flags=re.S)]  # fmt: skip


def _evidence_rows(page: str) -> list[list[str]]:
    table = page[page.index('<table id="evidence">') :]
    table = table[: table.index("</table>")]
    return [_cells(r) for r in re.findall(r"<tr[^>]*>(.*?)</tr>", table, flags=re.S)]


def test_the_default_analysis_finds_the_outer_fault_in_the_band_it_reports(outer):
    d = outer.to_dict()
    assert d["diagnosis"]["fault"] == "outer"  # the simulator's truth
    win = _winner(outer)
    # the band reported is the one the diagnosed family was found in, and the library's own
    # candidate of that method (not the kurtogram's maximum, not a re-derived band)
    assert d["band"]["method"] == win.band_method
    same = [
        c
        for c in d["band"]["candidates"]
        if c["method"] == d["band"]["method"]
        and c["center_hz"] == d["band"]["center_hz"]
        and c["bandwidth_hz"] == d["band"]["bandwidth_hz"]
    ]
    assert len(same) == 1
    # the premise of this file: the default output is won by the band the other tests drop
    assert d["band"]["method"] == "targeted"
    assert win.expected_hz == pytest.approx(BPFO_X * SHAFT_HZ, rel=1e-3)


def test_terminal_names_the_winning_band_with_the_librarys_edges(outer, monkeypatch):
    d = outer.to_dict()
    text = _terminal_text(outer, monkeypatch)
    lo, hi = band_edges_hz(d["band"])
    words = band_text(d["band"])
    assert f"{lo / 1e3:.2f}–{hi / 1e3:.2f} kHz" in words
    line = next(ln for ln in text.splitlines() if ln.startswith("analysis band:"))
    assert line.startswith(f"analysis band: {words} — {BAND_METHODS[d['band']['method']]}"[:150])
    row = next(ln for ln in text.splitlines() if re.match(r"^\W*outer\W", ln))
    cells = [c.strip() for c in re.split(r"[│┃|]", row) if c.strip()]
    assert cells[-2] == _winner(outer).band_method
    assert float(cells[1]) == pytest.approx(_winner(outer).expected_hz, abs=0.005)
    assert float(cells[2]) == pytest.approx(_winner(outer).found_hz, abs=0.005)


def test_terminal_explains_every_band_its_evidence_table_names(outer, monkeypatch):
    text = _terminal_text(outer, monkeypatch)
    note = next(ln for ln in text.splitlines() if ln.startswith("band:"))
    # the footnote may wrap onto the next line
    i = text.splitlines().index(note)
    note = " ".join(text.splitlines()[i : i + 3])
    for method in sorted({e.band_method for e in outer.evidence}):
        assert re.search(rf"\b{re.escape(method)} = ", note), (method, note)


def test_terminal_numbers_carry_their_units(outer, monkeypatch):
    text = _terminal_text(outer, monkeypatch)
    ind = outer.to_dict()["indicators"]
    assert f"rms {ind['rms_m_s2']:.3g} m/s²" in text
    assert f"peak {ind['peak_m_s2']:.3g} m/s²" in text
    assert "1797.0 rpm" in text and "expected Hz" in text and "found Hz" in text
    assert "margin dB" in text and re.search(r"v_rms \d+\.\d+ mm/s", text)
    assert re.search(r"confidence \d+ %", text)


def test_html_names_the_winning_band_in_its_verdict_and_caption(outer, page):
    d = outer.to_dict()
    words = band_text(d["band"])
    verdict = page[page.index('<table class="kv" id="verdict">') :]
    verdict = verdict[: verdict.index("</table>")]
    [band_row] = [r for r in re.findall(r"<tr>(.*?)</tr>", verdict, flags=re.S) if "band" in r]
    cells = _cells(band_row)
    assert cells[0] == "analysis band" and cells[1].startswith(words)
    assert BAND_METHODS[d["band"]["method"]] in cells[1]
    assert f"Spectrum of the {words}." in page  # the SES image's caption


def test_html_evidence_shows_where_each_family_was_found_and_explains_it(outer, page):
    rows = _evidence_rows(page)
    header = rows[0]
    assert "band" in header, header
    col = header.index("band")
    by_family = {r[0]: r for r in rows[1:]}
    for e in outer.evidence:
        assert by_family[e.fault][col] == e.band_method
        assert float(by_family[e.fault][header.index("expected Hz")]) == pytest.approx(
            e.expected_hz, abs=0.005
        )
    notes = html_lib.unescape(re.sub(r"<[^>]+>", "", page[page.index('id="evidence-notes"') :]))
    notes = notes[: notes.index("Method:")]
    for method in sorted({e.band_method for e in outer.evidence}):
        assert re.search(rf"\b{re.escape(method)} = ", notes), (method, notes)
    assert "(Antoni 2007)" in notes  # a citation keeps its capitals


def test_html_numbers_carry_their_units(page):
    verdict = page[page.index('<table class="kv" id="verdict">') :]
    verdict = html_lib.unescape(re.sub(r"<[^>]+>", " ", verdict[: verdict.index("</table>")]))
    for pattern in (r"\d+\.\d{2} rpm", r"radial \d+ N", r"\d+\.\d µm", r"\d+\.\d+ mm/s",
                    r"\d+\.\d\d–\d+\.\d\d kHz", r"\d+ Hz, \d+\.\d\d s"):  # fmt: skip
        assert re.search(pattern, verdict), (pattern, verdict)
    rows = _evidence_rows(page)
    assert {"expected Hz", "found Hz", "margin dB"} <= set(rows[0])


def test_plots_show_the_winning_band_and_outline_no_other(outer):
    d = outer.to_dict()
    words = band_text(d["band"])
    ax = plots._figure(11.0, 4.0).add_subplot()
    plots.draw_ses(ax, outer)
    assert words in ax.get_title(loc="left")
    ax = plots._figure(11.0, 4.0).add_subplot()
    plots.draw_kurtogram(ax, outer)
    assert words in ax.get_title(loc="left")
    # the kurtogram's maximum was not used: no cell of the map may be outlined as if it were
    assert not [p for p in ax.patches if p.get_label() == "analysis band"]
    # the band-passed waveform shown is the winning band's signal
    y, fs, _ = plots.band_filtered(outer)
    lo, hi = band_edges_hz(d["band"])
    f = np.fft.rfftfreq(y.size, 1 / fs)
    p = np.abs(np.fft.rfft(y)) ** 2
    margin = 0.25 * (hi - lo)  # the band filter's skirts
    inside = (f > lo - margin) & (f < hi + margin)
    assert p[inside].sum() > 0.99 * p.sum()
