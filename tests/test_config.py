"""One analysis configuration: configs/analysis.yaml ⇄ AnalysisConfig, unknown keys are errors."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from bearingdiag.diagnose.config import AnalysisConfig, load_analysis_config
from bearingdiag.diagnose.detect import DetectionConfig
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.errors import ConfigError
from bearingdiag.io import read

REPO = Path(__file__).resolve().parents[1]
SHIPPED = REPO / "configs" / "analysis.yaml"


def _same(a, b, where="") -> None:
    if isinstance(a, dict):
        assert set(a) == set(b), where
        for k in a:
            _same(a[k], b[k], f"{where}.{k}")
    elif isinstance(a, list | tuple):
        assert len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _same(x, y, f"{where}[{i}]")
    elif isinstance(a, float) or isinstance(b, float):
        assert math.isclose(a, b, rel_tol=1e-9), (where, a, b)
    else:
        assert a == b, (where, a, b)


def test_the_shipped_yaml_holds_the_code_defaults():
    # the file documents the numbers the code uses: every key present, every value the same
    _same(load_analysis_config(SHIPPED).model_dump(), AnalysisConfig().model_dump())
    assert isinstance(load_analysis_config(SHIPPED).detection, DetectionConfig)
    # every top-level setting is in the file itself, not only filled in from the code's default
    # (review25 finding 7: mains_hz was missing, so nobody would find it)
    written = set(yaml.safe_load(SHIPPED.read_text(encoding="utf-8")))
    fields = {f.alias or name for name, f in AnalysisConfig.model_fields.items()}
    assert fields == written


def test_the_supply_frequencies_take_a_number_a_list_or_none(tmp_path):
    # a 50 Hz machine, a 16.7 Hz railway traction supply, no AC supply at all
    assert AnalysisConfig(mains_hz=50).mains_hz == (50.0,)
    assert AnalysisConfig(mains_hz=[16.7]).mains_hz == (16.7,)
    p = tmp_path / "a.yaml"
    p.write_text("mains_hz: []\n")
    assert load_analysis_config(p).mains_hz == ()
    # no AC supply runs at 5 kHz: one line that says what is accepted
    p.write_text("mains_hz: [5000]\n")
    with pytest.raises(ConfigError) as ei:
        load_analysis_config(p)
    assert "give [] for none" in str(ei.value) and "\n" not in str(ei.value)


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("drss: true\n", "drss: unknown key"),
        ("detection:\n  p_faa: 0.01\n", "detection.p_faa: unknown key"),
        ("detection:\n  joint:\n    n_harmonic: 3\n", "detection.joint.n_harmonic: unknown key"),
        ("severity:\n  classes:\n    eta_alarm_: 0.5\n", "severity.classes.eta_alarm_"),
        ("impulsive_z: -1\n", "impulsive_z"),
        ("iso_group: 3\n", "iso_group"),
        ("- a list\n", "must be a mapping"),
        # no band, or only the targeted one (which a slow, short record may not have): no
        # diagnosis could run, so it is a configuration error, not a crash mid-analysis
        ("bands: []\n", "bands: Value error"),
        ("bands: [targeted]\n", "bands: Value error"),
        # the amplitude bound's noise allowance holds for floor shapes β ≤ 2 only (methods.md §6)
        (
            "detection:\n  joint:\n    beta_max: 3.0\n    sideband_bound_amplitude: true\n",
            "needs beta_max <= 2",
        ),
    ],
)
def test_unknown_or_bad_keys_are_one_line_config_errors(tmp_path, text, needle):
    p = tmp_path / "a.yaml"
    p.write_text(text)
    with pytest.raises(ConfigError) as ei:
        load_analysis_config(p)
    assert needle in str(ei.value) and "\n" not in str(ei.value)


def test_a_call_overrides_the_configuration_and_misspelt_options_fail():
    rec = read(REPO / "sample_data" / "healthy.wav")
    res = analyze(rec, iso_group=1, keep_artifacts=False)
    assert res.iso10816.group == 1 and res.artifacts.raw is None
    with pytest.raises(ConfigError, match="keep_artifact"):
        analyze(rec, keep_artifact=False)


def test_a_configuration_file_changes_the_analysis(tmp_path):
    # min_periods 200: the 2 s sample holds 215 BPFO periods but 24 cage periods, so the cage
    # family is no longer tested (and the record still gets a verdict)
    p = tmp_path / "a.yaml"
    p.write_text("min_periods: 200\n")
    rec = read(REPO / "sample_data" / "outer.wav")
    res = analyze(rec, config=load_analysis_config(p))
    assert res.fault == "outer"
    assert "cage" not in {e.fault for e in res.evidence}
    assert "cage" in {e.fault for e in analyze(rec).evidence}


def test_cli_config_option(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("detection:\n  p_faa: 0.01\n")
    for cmd in (["analyze", str(REPO / "sample_data" / "outer.wav")], ["batch", str(tmp_path)]):
        extra = ["--out", str(tmp_path / "o")] if cmd[0] == "batch" else []
        r = subprocess.run(
            [sys.executable, "-m", "bearingdiag", *cmd, *extra, "--config", str(bad)],
            capture_output=True, text=True, timeout=120,
        )  # fmt: skip
        assert r.returncode == 2, r.stderr
        assert r.stderr.count("\n") == 1 and "detection.p_faa: unknown key" in r.stderr
