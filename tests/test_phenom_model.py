"""The independent signal model (benchmarks/_phenom.py) against its own stated truth: the
envelope of its impulse train has its line at the stated fault frequency, and the impulse times
carry the stated speed drift. The model shares no code with bearingdiag, so these checks use
numpy only."""

from __future__ import annotations

from dataclasses import replace

import benchmod
import numpy as np
import pytest

ph = benchmod.load("_phenom")


def _params(**kw) -> ph.Params:
    base = ph.Params(
        bearing="fag-807811",
        fault="outer",
        rpm_mean=900.0,
        fs=12_000.0,
        duration_s=4.0,
        snr_db=30.0,
        interference="clean",
        drift=0.0,
        drift_shape="linear",
        mean_slip=0.005,
        jitter=0.015,
        resonances_hz=(3000.0,),
        damping=(0.05,),
        resonance_gains=(1.0,),
        load_eps=0.4,
        amp_cv=0.2,
        inner_hit_ratio=0.5,
        interference_db=0.0,
        seed=11,
    )
    return replace(base, **kw)


def test_catalog_orders_match_the_published_ones():
    """The railway unit's kinematic orders as its catalog entry states them (BPFO 7.29,
    BPFI 9.71, FTF 0.429 × shaft speed)."""
    o = ph.load_geometry("fag-807811").orders()
    assert o["bpfo"] == pytest.approx(7.29, abs=0.01)
    assert o["bpfi"] == pytest.approx(9.71, abs=0.01)
    assert o["ftf"] == pytest.approx(0.429, abs=0.001)


@pytest.mark.parametrize("fault", ["outer", "inner", "ball"])
def test_envelope_line_at_the_stated_fault_frequency(fault):
    """Squared envelope spectrum of the noise-free record: the strongest line within ±5 % of
    the stated fault frequency sits on it (within one bin) and stands clear of its window."""
    rec = ph.generate(_params(fault=fault))
    f0 = rec.truth["fault_hz"]
    x = rec.x - rec.x.mean()
    n = x.size
    spec = np.fft.fft(x)
    h = np.zeros(n)
    h[0] = 1.0
    h[1 : (n + 1) // 2] = 2.0
    if n % 2 == 0:
        h[n // 2] = 1.0
    env2 = np.abs(np.fft.ifft(spec * h)) ** 2
    ses = np.abs(np.fft.rfft(env2 - env2.mean()))
    alpha = np.fft.rfftfreq(n, 1.0 / rec.fs)
    win = (alpha > 0.95 * f0) & (alpha < 1.05 * f0)
    i = np.argmax(np.where(win, ses, 0.0))
    assert abs(alpha[i] - f0) <= 1.5 / rec.params.duration_s
    assert ses[i] > 10 * np.median(ses[win])


@pytest.mark.parametrize("drift", [0.02, -0.03])
def test_impulse_times_carry_the_stated_drift(drift):
    """A linear speed drift d makes the impulse count a quadratic in time whose rate moves by
    d × the mean rate over the record (the impulses integrate the instantaneous speed)."""
    p = _params(fault="inner", drift=drift, duration_s=6.0, jitter=0.01, fs=12_000.0)
    rec = ph.generate(p)
    t = rec.truth["impulse_times_s"]
    k = np.arange(t.size)
    c2, c1, _ = np.polyfit(t, k, 2)
    rate0, rate1 = c1, c1 + 2 * c2 * p.duration_s
    measured = (rate1 - rate0) / (0.5 * (rate0 + rate1))
    assert measured == pytest.approx(drift, rel=0.15)
    assert rec.truth["drift_measured"] == pytest.approx(abs(drift), rel=1e-3)
    assert rec.truth["rpm_mean"] == pytest.approx(p.rpm_mean, rel=1e-4)
    assert 0.5 * (rate0 + rate1) == pytest.approx(rec.truth["fault_hz"], rel=0.01)


@pytest.mark.parametrize("design", ["quick", "full"])
def test_every_interference_kind_meets_every_fault_and_snr_cell(design):
    """The design, not a draw: in every (fault, SNR) cell of faulty records each interference
    kind occurs ⌊n/6⌋ or ⌈n/6⌉ times over the cell's n records (and likewise per (bearing,
    fault)), so per-SNR and per-fault rates compare like with like; healthy records cross every
    kind with every bearing and healthy SNR."""
    am = benchmod.load("accuracy_model")

    d = am.DESIGNS[design]
    params = [c["params"] for c in am.make_cases(d, seed=3)]
    faulty = [p for p in params if p.fault != "none"]
    kinds = ph.INTERFERENCE
    for key in (("fault", "snr_db"), ("bearing", "fault")):
        cells: dict[tuple, list[str]] = {}
        for p in faulty:
            cells.setdefault(tuple(getattr(p, k) for k in key), []).append(p.interference)
        for cell, got in cells.items():
            counts = [got.count(k) for k in kinds]
            lo, hi = len(got) // len(kinds), -(-len(got) // len(kinds))
            assert min(counts) >= lo and max(counts) <= hi, (key, cell, counts)
    healthy = {(p.bearing, p.interference, p.snr_db) for p in params if p.fault == "none"}
    assert len(healthy) == len(am.BEARINGS) * len(kinds) * len(d["healthy_snr_db"])


def test_impact_level_changes_only_the_impacts():
    """The first design's impact level (train-3-10) redraws nothing: the record differs from
    the default one only by the impacts, which are larger."""
    p = _params(interference="impacts", duration_s=3.0, seed=5)
    a, b = ph.generate(p), ph.generate(p, "train-3-10")
    c = ph.generate(_params(interference="clean", duration_s=3.0, seed=5))
    ia, ib = a.x - c.x, b.x - c.x
    assert np.max(np.abs(ia)) > 0
    k = np.max(np.abs(ib)) / np.max(np.abs(ia))
    assert 1.5 < k < 15
    assert np.corrcoef(ia, ib)[0, 1] > 0.99


@pytest.mark.parametrize(
    ("bearing", "eps", "extra"),
    [("skf-6205", 0.3, 1.0), ("fag-807811", 0.3, 1.0), ("skf-6205", 0.5, 2.0)],
)
def test_varying_compliance_harmonics_fall_as_the_load_zone_edges_give(bearing, eps, extra):
    """The healthy bearing's quasi-static displacement under radial load (Stribeck load shares
    at the elements' positions) has its lines at multiples of the ball-pass rate only, falling
    with order m as m^−(n+1) with clearance — each element's entry into the load zone is a
    (·)₊ⁿ singularity (n = 3/2 ball, 10/9 roller) — and as m^−(n+2) without, where the zone's
    edge lies at cos φ = 0 (Fourier asymptotics of an algebraic singularity, Lighthill 1958)."""
    g = ph.load_geometry(bearing)
    d, k_b = ph.vc_displacement(g.n_elements, g.stribeck_n, eps)
    c = np.abs(np.fft.rfft(d)) / d.size
    octaves = [(2**i, 2 ** (i + 1)) for i in range(3, 10)]  # orders 8…1024
    peaks = [c[a:b].max() for a, b in octaves]
    slope = np.polyfit(np.log([a for a, _ in octaves]), np.log(peaks), 1)[0]
    assert slope == pytest.approx(-(g.stribeck_n + extra), abs=0.3)
    assert 1e-4 < np.ptp(d) < 0.05  # a fraction of a percent of the deflection
    # the radial stiffness in element loads per deflection: n·Σ Q_j cos²φ_j/(δ_r − c_r) over
    # Q_max, between n (one element) and n·Z/2 (all at full load)
    assert g.stribeck_n < k_b < g.stribeck_n * g.n_elements / 2


def test_varying_compliance_line_at_bpfo_and_its_twin():
    """A healthy clean record with VC: its lines below 1 kHz lie at multiples of the ball-pass
    rate the catalog's BPFO order gives at the mean speed and slip (within one bin), its lines 1–3
    have the levels the harmonic law and the modes' transmissibility state (±1.5 dB), and the
    outer-spall twin differs from it by the unit-RMS fault signal only."""
    p = _params(fault="none", vc_db=0.0, vc_eps=0.35, snr_db=80.0, duration_s=4.0,
                resonances_hz=(3000.0,), jitter=0.0, drift=0.0)  # fmt: skip
    rec = ph.generate(p)
    fb = ph.load_geometry(p.bearing).orders()["bpfo"] * (1 - p.mean_slip) * p.rpm_mean / 60
    assert rec.truth["vc_bpfo_hz"] == pytest.approx(fb, rel=1e-3)
    n = rec.x.size
    win = np.hanning(n)
    spec = np.abs(np.fft.rfft(rec.x * win)) * 2 / win.sum()
    f = np.fft.rfftfreq(n, 1 / p.fs)
    near = (f > 0.8 * fb) & (f < 1.2 * fb)
    i = np.argmax(np.where(near, spec, 0))
    assert abs(f[i] - fb) <= 1.0 / p.duration_s
    low = (f > 0.5 * fb) & (f < 1000.0)
    off = low & (np.abs(f / fb - np.round(f / fb)) * fb > 6.0 / p.duration_s)
    assert spec[off].max() < 1e-2 * spec[low].max()  # lines at k·BPFO only (Hann leakage)
    for k in (1, 2, 3):
        j = np.argmin(np.abs(f - k * fb))
        got = 20 * np.log10(spec[j - 2 : j + 3].max() / np.sqrt(2))
        assert got == pytest.approx(rec.truth["vc_line_db"][k - 1], abs=1.5), k
    twin = ph.generate(replace(p, fault="outer"))
    assert float(np.sqrt(np.mean((twin.x - rec.x) ** 2))) == pytest.approx(1.0, rel=1e-9)


def test_healthy_vc_set_is_assigned_and_paired():
    """The healthy-VC set: every (tier, clearance, SNR) cell holds the 4 bearings × 2 reps with
    each interference kind once or twice; every healthy record has an outer twin with the same
    parameters; no VC record is a record of the quick design."""
    am = benchmod.load("accuracy_model")

    cases = am.make_vc_cases(seed=3)
    healthy = [c for c in cases if c["params"].fault == "none"]
    twins = {replace(c["params"], fault="none") for c in cases if c["params"].fault == "outer"}
    assert {c["params"] for c in healthy} == twins
    cells: dict[tuple, list[str]] = {}
    for c in healthy:
        cells.setdefault((c["vc_tier"], c["vc_clearance"], c["params"].snr_db), []).append(
            c["params"].interference
        )
    assert len(cells) == len(am.VC_TIERS_DB) * len(am.VC_CLEARANCE) * len(am.VC_SNR_DB)
    for got in cells.values():
        assert len(got) == 8 and all(1 <= got.count(k) <= 2 for k in ph.INTERFERENCE)
    for c in healthy:
        lo, hi = am.VC_TIERS_DB[c["vc_tier"]]
        assert lo <= c["params"].vc_db <= hi
    assert all(c["params"].vc_db is None for c in am.make_cases(am.DESIGNS["quick"], seed=3))
