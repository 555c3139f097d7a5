"""The shortcuts the detection and the first analysis of a process take (issue 16) give the
values of the computation they replace.

Each is checked against the plain computation: the shaft-harmonic mask against one harmonic at
a time, the shipped load-zone tables against :func:`model_ratios`, and the analysis' own
modules are all imported with the pipeline (none at the first call).
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from bearingdiag.diagnose import clearance
from bearingdiag.diagnose.config import default_config
from bearingdiag.diagnose.detect import DetectionConfig, SESView, _shaft_mask

REPO = Path(__file__).resolve().parents[1]


def _mask_one_harmonic_at_a_time(view, shaft_hz, unc_hz, cfg):
    mask = np.zeros(view.n, dtype=bool)
    if shaft_hz <= 0:
        return mask
    for n in range(1, int(view.alpha[-1] / shaft_hz) + 2):
        half = cfg.shaft_guard_bins * view.res + n * unc_hz
        lo = max(math.ceil((n * shaft_hz - half) / view.res - 1e-9), 1)
        hi = min(math.floor((n * shaft_hz + half) / view.res + 1e-9), view.n - 1)
        mask[lo : hi + 1] = True
    return mask


def test_shaft_mask_is_the_union_of_every_harmonics_bins_and_made_once():
    rng = np.random.default_rng(16)
    for trial in range(400):
        n = int(rng.integers(50, 30_000))
        res = float(10 ** rng.uniform(-2.5, 0.5))
        dtype = np.float32 if trial % 3 == 0 else float  # order-domain SES are float32
        view = SESView((np.arange(n) * res).astype(dtype), np.ones(n), res)
        f_s = float(10 ** rng.uniform(-0.5, 2.5))
        unc = f_s * float(rng.choice([0.0, 0.001, 0.003, 0.02]))
        cfg = DetectionConfig(shaft_guard_bins=float(rng.choice([0.0, 1.0, 2.5])))
        got = _shaft_mask(view, f_s, unc, cfg)
        assert np.array_equal(got, _mask_one_harmonic_at_a_time(view, f_s, unc, cfg))
        # every family of the band reads the same mask: made once, and nobody may change it
        assert _shaft_mask(SESView(view.alpha, view.amp, res), f_s, unc, cfg) is got
        assert not got.flags.writeable
    view = SESView(np.arange(100) * 0.5, np.ones(100), 0.5)
    assert not _shaft_mask(view, 0.0, 0.0, DetectionConfig()).any()


def _shipped_doc():
    return json.loads(clearance.SHIPPED_TABLES.read_text(encoding="utf-8"))


def test_shipped_load_zone_tables_are_model_ratios_of_the_shipped_configuration():
    """The tables are :func:`model_ratios` on the current grid (to BLAS rounding), for the
    configuration shipped (balls and rollers); a changed setting or grid needs
    ``python scripts/make_load_zone_tables.py``."""
    lz = default_config().severity.load_zone
    doc = _shipped_doc()
    assert (doc["grid_sha256"], doc["psi_sha256"]) == clearance._grids_sha256(), (
        "remake: python scripts/make_load_zone_tables.py"
    )
    for n in (1.5, 10.0 / 9.0):
        got = clearance._shipped_table(float(lz.m_e), n, float(lz.sensor_angle_deg), 3)
        assert got is not None, "remake: python scripts/make_load_zone_tables.py"
        want = clearance.model_ratios(
            clearance._GRID_DEG, m_e=lz.m_e, load_exponent=n, sensor_angle_deg=lz.sensor_angle_deg
        )
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-15)
        # the physics the table holds: a wider load zone, weaker sidebands (physics.md §5.4)
        assert np.all(np.diff(got[:, 0]) < 0)


def test_model_table_reads_the_shipped_table_only_for_its_exact_parameters(monkeypatch):
    lz = default_config().severity.load_zone
    m_e, s = float(lz.m_e), float(lz.sensor_angle_deg)
    monkeypatch.setattr(clearance, "_TABLES", {})
    calls = []
    real = clearance.model_ratios

    def counted(*a, **k):
        calls.append(k)
        return real(*a, **k)

    monkeypatch.setattr(clearance, "model_ratios", counted)
    shipped = clearance._model_table(m_e, 1.5, s, 3)
    assert calls == []
    assert np.array_equal(shipped, clearance._shipped_table(m_e, 1.5, s, 3))
    other = clearance._model_table(m_e * 1.01, 1.5, s, 3)  # not shipped: computed
    assert len(calls) == 1 and other.shape == shipped.shape
    assert clearance._shipped_table(m_e, 1.5, s + 10.0, 3) is None
    assert clearance._shipped_table(m_e, 1.5, s, 2) is None


def test_a_corrupt_or_absent_table_file_is_computed_instead(monkeypatch, tmp_path):
    lz = default_config().severity.load_zone
    for text in (None, "{not json", json.dumps({**_shipped_doc(), "grid_sha256": "0" * 64})):
        p = tmp_path / "tables.json"
        if text is None:
            p.unlink(missing_ok=True)
        else:
            p.write_text(text, encoding="utf-8")
        monkeypatch.setattr(clearance, "SHIPPED_TABLES", p)
        assert clearance._shipped_table(float(lz.m_e), 1.5, float(lz.sensor_angle_deg), 3) is None


FIRST_CALL = """\
import sys
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.io import read
rec = read(sys.argv[1])
before = set(sys.modules)
res = analyze(rec)
print(res.diagnosis.fault)
print(sorted(m for m in set(sys.modules) - before if m.startswith("bearingdiag")))
"""


@pytest.mark.slow
def test_the_first_analysis_of_a_process_imports_none_of_its_own_modules():
    """The pipeline's import brings every module a plain constant-speed analysis runs
    (speed check, kurtogram selection, shaft lines, severity): README's main command on the
    simulated inner-race fault pays no import at its first call (issue 16; the CLI imports
    the pipeline only for a command that analyses; the severity's entries are shipped)."""
    out = subprocess.run(
        [sys.executable, "-c", FIRST_CALL, str(REPO / "sample_data" / "inner.wav")],
        check=True, capture_output=True, text=True, cwd=REPO,
    )  # fmt: skip
    fault, imported = out.stdout.strip().splitlines()[-2:]
    assert fault == "inner"  # the simulated fault, found
    assert imported == "[]", imported


def _line_terms_one_line_at_a_time(amplitude, res, specs, grid, mod, avoid, shaft, cfg):
    """joint._line_terms as it was before issue 16's vectorisation: one line at a time."""
    from bearingdiag.diagnose.joint_null import weibull_floor

    n = amplitude.size
    contrib, metas = [], []
    for mult, order, lo_hz, hi_hz in specs:
        i_lo = max(math.floor(lo_hz / res) - 1, 1)
        i_hi = min(math.ceil(hi_hz / res) + 2, n - 1)
        centre = 0.5 * (lo_hz + hi_hz)
        half = max(cfg.floor_fraction * centre, 0.0)
        r_lo = max(1, min(int((centre - half) / res), i_lo - cfg.min_floor_bins))
        r_hi = min(n - 1, max(int((centre + half) / res), i_hi + cfg.min_floor_bins))
        sel = np.ones(r_hi + 1 - r_lo, dtype=bool)
        sel[max(i_lo - r_lo, 0) : max(i_hi + 1 - r_lo, 0)] = False
        region = amplitude[r_lo : r_hi + 1]
        floor_vals = region[sel & ~avoid[r_lo : r_hi + 1]]
        if floor_vals.size < 16:
            floor_vals = region[sel]
        vals = floor_vals[np.isfinite(floor_vals) & (floor_vals > 0)]
        lam, beta = weibull_floor(vals, cfg.beta_max)
        seg = amplitude[i_lo : i_hi + 2]
        z = np.ones(seg.size) if not (lam > 0) else (seg / lam) ** beta
        zm = shaft[i_lo : i_hi + 2]
        z = np.where(zm, 1.0, z)
        pos = (mult * grid + order * mod) / res
        j = np.clip(np.floor(pos).astype(int) - i_lo, 0, seg.size - 2)
        contrib.append(z[j] + z[j + 1])
        metas.append((mult, order, beta, bool(np.all(zm[np.clip(j, 0, seg.size - 1)]))))
    return contrib, metas


def test_line_terms_read_every_line_at_once_as_one_at_a_time():
    """The joint test's normalised line powers over the fundamental grid (all lines of a
    family gathered at once) equal the per-line computation, bit for bit, on SES with lines,
    masked shaft harmonics, avoided bins, zeros and NaN in the floor."""
    from bearingdiag.diagnose import joint, joint_lines

    rng = np.random.default_rng(14)
    cfg = joint.JointConfig()
    for trial in range(200):
        n = int(rng.integers(2_000, 20_000))
        res = float(rng.choice([0.1, 0.05, 0.5]))
        amp = rng.rayleigh(1.0, n)
        if trial % 5 == 0:
            amp[rng.integers(0, n, 40)] = 0.0
        if trial % 7 == 0:
            amp[rng.integers(0, n, 5)] = np.nan
        if trial % 11 == 0:
            amp[: n // 3] = 0.0  # lines without a floor (λ NaN: z = 1) beside lines with one
        if trial % 3 == 0:
            amp = amp.astype(np.float32)
        f = float(rng.uniform(5, 0.15 * n * res))
        mod = float(rng.uniform(0.5, 0.2 * f))
        lo, hi = f * 0.98 - 2 * res, f * 1.02 + 2 * res
        specs = [
            (m, o, m * lo + o * mod, m * hi + o * mod)
            for m, o in joint.family_lines("ball", 4, 2)
            if m * lo + o * mod > 2 * res and m * hi + o * mod < (n - 3) * res
        ]
        if not specs:
            continue
        k_max = max(s[0] for s in specs)
        step = res / (2.0 * k_max)
        grid = np.arange(lo, hi + step / 2, step)
        shaft = SESView(np.arange(n) * res, amp, res)
        shaft = _shaft_mask(shaft, f / 3.1, 0.003 * f, DetectionConfig())
        avoid = rng.random(n) < 0.05
        want = _line_terms_one_line_at_a_time(amp, res, specs, grid, mod, avoid, shaft, cfg)
        geo = joint_lines._line_geometry(n, res, specs, grid, mod, cfg)
        got = joint_lines._line_terms(amp, specs, geo, avoid, shaft, cfg)[:2]
        same_nan = [(m, o, -1.0 if math.isnan(b) else b, a) for m, o, b, a in want[1]]
        assert [(m, o, -1.0 if math.isnan(b) else b, a) for m, o, b, a in got[1]] == same_nan
        for a, b in zip(got[0], want[0], strict=True):
            assert a.dtype == b.dtype and np.array_equal(a, b, equal_nan=True)


def test_line_geometry_refuses_a_line_of_fewer_than_two_bins():
    """The combined gather reads bins j and j + 1 of every line laid end to end: a line that
    reads 1 bin (one ending at the spectrum's top, which joint_test drops) would read its
    neighbour's bin, so the geometry refuses it; the narrowest line joint_test keeps reads 2+."""
    from bearingdiag.diagnose import joint, joint_lines

    cfg, n, res = joint.JointConfig(), 1000, 0.5
    grid = np.array([100.0])
    ok = [(1, 0, 99.0, 101.0), (4, 0, (n - 3.01) * res - 2.0, (n - 3.01) * res)]
    geo = joint_lines._line_geometry(n, res, ok, grid, 0.0, cfg)
    assert np.diff(geo.offset).min() >= 2
    narrow = [(1, 0, 99.0, 101.0), (9, 0, n * res, (n + 2.0) * res)]  # i_lo = n - 1
    with pytest.raises(ValueError, match="at least 2"):
        joint_lines._line_geometry(n, res, narrow, grid, 0.0, cfg)


def test_weibull_floor_leaves_out_what_is_not_finite_and_positive():
    """The floor fit reads only the finite, positive values (whether or not any other is
    there: the no-copy path and the filtered one give the same law), and its law is the one
    through numpy's median and 90 % quantile."""
    from bearingdiag.diagnose.joint_null import LN2, weibull_floor

    rng = np.random.default_rng(2)
    for _ in range(500):
        v = rng.weibull(float(rng.uniform(0.6, 3.0)), int(rng.integers(8, 600)))
        bad = v.copy()
        k = int(rng.integers(0, 4))
        bad[rng.integers(0, v.size, k)] = rng.choice([0.0, np.nan, np.inf, -1.0], k)
        good = bad[np.isfinite(bad) & (bad > 0)]
        if good.size < 8:
            assert math.isnan(weibull_floor(bad)[0])
            continue
        m, q = np.quantile(good, [0.5, 0.9])
        beta = min(2.0, max(0.5, math.log(math.log(10.0) / LN2) / math.log(q / m)))
        assert weibull_floor(bad) == weibull_floor(good) == (m / LN2 ** (1.0 / beta), beta)


def _floor_before(view, centre, w, excl, cfg):
    from bearingdiag.diagnose.detect import _median

    lo, hi = view.span(centre * (1 - cfg.floor_fraction), centre * (1 + cfg.floor_fraction))
    lo = max(1, min(lo, w[0] - cfg.min_floor_bins))
    hi = min(view.n - 1, max(hi, w[1] + cfg.min_floor_bins))
    region = view.amp[lo : hi + 1]
    out = np.ones(region.size, dtype=bool)
    out[max(w[0] - lo, 0) : max(w[1] + 1 - lo, 0)] = False
    vals = region[out & ~excl[lo : hi + 1]]
    if vals.size < 8:
        vals = region[out]
    m = _median(vals) if vals.size else 0.0
    return m if m > 0 else float(np.finfo(float).tiny)


def _test_line_before(view, expected, bounds, floor_centre, excl, shaft, p_fa, cfg, k):
    """detect._test_line's line search as it was before issue 16 (index arrays)."""
    from bearingdiag.diagnose.detect import rayleigh_threshold

    lo, hi = bounds
    cand = np.arange(lo, hi + 1)
    usable = cand[~shaft[cand]]
    floor = _floor_before(view, floor_centre, (lo, hi), excl, cfg)
    thr = rayleigh_threshold(cand.size, p_fa)
    e_idx = view.idx(expected)
    if usable.size == 0 or (0 <= e_idx < view.n and shaft[e_idx] and usable.size < cand.size / 2):
        return ("shaft", floor, thr)
    amp = view.amp
    left = amp[np.maximum(usable - 1, 0)]
    right = amp[np.minimum(usable + 1, view.n - 1)]
    peaks = usable[(amp[usable] >= left) & (amp[usable] >= right)]
    if peaks.size == 0:
        return ("no peak", floor, thr)
    i = int(peaks[np.argmax(amp[peaks])])
    return (view.refine(i), float(amp[i]), floor, thr)


def test_line_test_finds_the_same_peak_and_floor_as_index_arrays_did():
    from bearingdiag.diagnose.detect import _test_line

    rng = np.random.default_rng(6)
    cfg = DetectionConfig()
    for trial in range(1500):
        n = int(rng.integers(200, 5_000))
        res = 0.1
        amp = rng.rayleigh(1.0, n)
        amp[rng.integers(0, n, 20)] = amp[rng.integers(0, n, 20)]  # ties between neighbours
        if trial % 2:
            amp = amp.astype(np.float32)
        view = SESView(np.arange(n) * res, amp, res)
        lo = int(rng.integers(1, n - 1))
        hi = min(n - 1, lo + int(rng.integers(0, 60)))
        if trial % 10 == 0:
            hi = n - 1  # the last bin: its right neighbour is itself
        expected = (lo + hi) / 2 * res
        shaft = rng.random(n) < float(rng.choice([0.0, 0.2, 0.7]))
        excl = rng.random(n) < 0.3
        h = _test_line(view, expected, (lo, hi), expected, excl, shaft, 1e-4, cfg, 1)
        want = _test_line_before(view, expected, (lo, hi), expected, excl, shaft, 1e-4, cfg, 1)
        if want[0] in ("shaft", "no peak"):
            assert h.found_hz is None and h.floor == want[1], (trial, h, want)
        else:
            assert (h.found_hz, h.amplitude, h.floor) == want[:3], (trial, h, want)


def _shaft_lines_before(x, fs, shaft_hz, max_order=10.0):
    """machine.shaft_lines as it was before issue 16: the whole spectrum's magnitudes."""
    from bearingdiag.report.result import ShaftLine

    n = x.size
    spec = np.abs(np.fft.rfft((x - x.mean()) * np.hanning(n)))
    df = fs / n
    out, v1 = [], None
    for order in np.arange(0.5, max_order + 0.25, 0.5):
        f = order * shaft_hz
        if f + 40 * df >= fs / 2:
            break
        half = 1 + 0.003 * f / df
        lo, hi = max(1, math.floor(f / df - half)), math.ceil(f / df + half)
        k = lo + int(np.argmax(spec[lo : hi + 1]))
        nb = np.r_[spec[max(1, k - 30) : max(1, k - 4)], spec[k + 5 : k + 31]]
        floor = float(np.median(nb)) if nb.size else 0.0
        prom = 20 * math.log10(spec[k] / floor) if floor > 0 and spec[k] > 0 else 0.0
        vel = spec[k] / (2 * math.pi * max(k * df, df))
        if order == 1.0:
            v1 = vel
        out.append((float(order), k * df, prom, vel))
    return [ShaftLine(o, f, round(p, 2), float(v / v1)) for o, f, p, v in out] if v1 else []


def test_shaft_lines_read_from_the_spectrum_head_are_the_whole_spectrums():
    """A shaft comb (1x, 2x, 3x) in noise: the same lines, levels and prominences from the
    magnitudes of the bins they read (``rfft_head``'s transform in parts: the whole
    spectrum's values to rounding, not bit for bit) as from the whole spectrum's, at any
    speed, record length, precision and highest order."""
    from bearingdiag.diagnose.machine import shaft_lines

    rng = np.random.default_rng(1)
    for trial in range(150):
        n, fs = int(rng.integers(64, 40_000)), float(rng.choice([1_000.0, 12_000.0, 50_000.0]))
        f_s = float(10 ** rng.uniform(-0.5, 2.7))
        t = np.arange(n) / fs
        x = rng.standard_normal(n) + sum(np.sin(2 * np.pi * h * f_s * t) / h for h in (1, 2, 3))
        if trial % 4 == 0:
            x = x.astype(np.float32)
        top = float(rng.choice([10.0, 10.3, 4.0, 20.1]))
        want = _shaft_lines_before(x, fs, f_s, top)
        got = shaft_lines(x, fs, f_s, top)
        assert [(g.order, g.frequency_hz) for g in got] == [(w.order, w.frequency_hz) for w in want]
        for g, w in zip(got, want, strict=True):
            # prominence is shown to 0.01 dB: a value on a rounding edge may land either side
            assert abs(g.prominence_db - w.prominence_db) <= 0.01 + 1e-9
            assert g.velocity_rel_1x == pytest.approx(w.velocity_rel_1x, rel=1e-9)
        if want and fs / n < 0.1 * f_s:  # resolved: the 1x line is found at the shaft rate
            one = next(ln for ln in want if ln.order == 1.0)
            assert abs(one.frequency_hz - f_s) <= 2 * fs / n + 0.003 * f_s
