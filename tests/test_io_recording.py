"""Recording dataclass, unit helpers, lazy import of bearingdiag.io."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from bearingdiag.errors import ParameterError
from bearingdiag.io import STANDARD_GRAVITY_MS2, Recording, g_to_ms2, ms2_to_g, normalize_unit


def test_one_standard_gravity_for_every_layer():
    # One constant (3rd CGPM 1901: g_n = 9.80665 m/s² exactly), defined in one low module and
    # used by io, dsp, sim: a 1 g record must mean the same acceleration in every layer.
    from bearingdiag.constants import STANDARD_GRAVITY_M_S2 as G
    from bearingdiag.dsp import velocity
    from bearingdiag.sim import params, run

    assert STANDARD_GRAVITY_MS2 is G and params.GRAVITY_M_S2 is G
    assert velocity.UNITS["g"] is G and run.UNITS["g"] is G
    assert params.get_preset("cwru6205").gravity_m_s2 is G
    # nowhere else is the number written down (a second copy can drift: 9.81, 9.807 …)
    pkg = Path(__file__).resolve().parents[1] / "bearingdiag"
    copies = [
        f"{p.relative_to(pkg)}:{i}"
        for p in sorted(pkg.rglob("*.py"))
        if p.name != "constants.py"
        for i, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1)
        if re.search(r"(?<![\d.])9\.8(0665|1|07?)(?!\d)", line.split("#")[0])
    ]
    assert copies == []


def test_g_ms2_round_trip_and_known_value():
    assert g_to_ms2(1.0) == pytest.approx(9.80665, rel=0, abs=0)
    assert ms2_to_g(9.80665) == pytest.approx(1.0, rel=1e-15)
    x = np.linspace(-50, 50, 101)
    np.testing.assert_allclose(ms2_to_g(g_to_ms2(x)), x, rtol=1e-15, atol=1e-14)


@pytest.mark.parametrize(
    ("text", "unit"),
    [
        ("g", "g"),
        ("G", "g"),
        ("m/s^2", "m/s^2"),
        ("m/s²", "m/s^2"),
        ("m/s2", "m/s^2"),
        ("m s-2", "m/s^2"),
        ("counts", "counts"),
        ("g (acceleration)", "g"),
        ("V", None),
        ("", None),
        ("mm/s", None),
    ],
)
def test_normalize_unit(text, unit):
    assert normalize_unit(text) == unit


def test_recording_is_frozen_readonly_and_float64():
    rec = Recording(x=np.arange(2048, dtype=np.float32), fs=1000, unit="g", channel=3)
    assert rec.x.dtype == np.float64 and rec.x.ndim == 1
    assert rec.channel == "3" and rec.fs == 1000.0
    assert rec.n_samples == 2048 and rec.duration_s == pytest.approx(2.048)
    with pytest.raises(ValueError):
        rec.x[0] = 1.0
    with pytest.raises(AttributeError):
        rec.fs = 2.0  # type: ignore[misc]
    assert rec.meta["warnings"] == [] and rec.meta["provenance"] == {}


def test_recording_does_not_freeze_the_callers_array():
    a = np.zeros(10)
    Recording(x=a, fs=10.0, unit="g")
    a[0] = 1.0  # still writeable


@pytest.mark.parametrize("fs", [0, -1.0, float("nan"), float("inf"), "fast"])
def test_recording_rejects_bad_fs(fs):
    with pytest.raises(ParameterError):
        Recording(x=np.zeros(10), fs=fs, unit="g")


def test_recording_rejects_2d_and_unknown_unit():
    with pytest.raises(ParameterError):
        Recording(x=np.zeros((10, 2)), fs=10.0)
    with pytest.raises(ParameterError):
        Recording(x=np.zeros(10), fs=10.0, unit="V")


def test_to_unit_converts_and_keeps_metadata():
    rec = Recording(x=np.array([1.0, -2.0]), fs=10.0, unit="g", meta={"rpm": 1797.0})
    ms2 = rec.to_unit("m/s^2")
    assert ms2 is not rec and ms2.unit == "m/s^2"
    np.testing.assert_allclose(ms2.x, [9.80665, -19.6133])
    assert ms2.meta["rpm"] == 1797.0 and ms2.meta["unit_converted_from"] == "g"
    back = ms2.to_unit("g")
    np.testing.assert_allclose(back.x, rec.x, rtol=1e-15)
    assert rec.to_unit("g") is rec
    assert "unit_converted_from" not in rec.meta


def test_to_unit_refuses_counts():
    rec = Recording(x=np.zeros(4), fs=10.0, unit="counts")
    with pytest.raises(ParameterError, match="counts"):
        rec.to_unit("g")
    with pytest.raises(ParameterError):
        Recording(x=np.zeros(4), fs=10.0, unit="g").to_unit("mm/s")


def test_import_bearingdiag_io_is_cheap():
    code = (
        "import sys, bearingdiag.io as io; "
        "heavy = [m for m in ('pandas', 'soundfile', 'scipy.io', 'h5py', 'nptdms', 'pyarrow', "
        "'yaml') if m in sys.modules]; print(','.join(heavy))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""
