"""The transient gate on the squared envelope (issue 14: faults missed under random impacts;
methods.md §4 item 6, ``dsp.envelope.gate_transients``).

Poisson impacts — a rail joint, a switch, a knock — are few, large and not periodic: their
squared envelope's shot noise raises the SES floor under every fault line, in every band. A
fault's bursts recur once per fault period, so in windows shorter than that period they stand
in a large share of the windows; a window whose peak exceeds 4× the 90 % quantile of the window
peaks (twice it in amplitude) is no burst of a periodic train and is gated out."""

from __future__ import annotations

import math

import benchmod
import numpy as np
import pytest

from bearingdiag.bearing.geometry import load_bearing
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.dsp.transients import gate_transients
from bearingdiag.io import Recording


def _band_noise(rng: np.random.Generator, n: int) -> np.ndarray:
    return (rng.standard_normal(n) + 1j * rng.standard_normal(n)) / math.sqrt(2.0)


def test_gaussian_noise_is_left_as_it_is():
    """A band of Gaussian noise has an exponential squared envelope: a window's peak of w
    samples lies near ln w, its 90 % quantile ≈ ln w + 2.25, and 4× that is exceeded with
    probability ~e^-21 per sample — the gate practically never acts on a record without
    transients, so every healthy record's SES stays as it was."""
    for seed in range(20):
        e = np.abs(_band_noise(np.random.default_rng(seed), 40_000)) ** 2
        before = e.copy()
        assert gate_transients(e, 20) == 0
        np.testing.assert_array_equal(e, before)


def test_the_band_filters_burst_at_the_record_ends_is_gated_too():
    """The FFT band method filters circularly: where a record's two ends do not meet (here a
    drift of 40 noise σ over 4 s), the step between its last and first sample rings the band
    at both ends — a transient too, and no bearing's. The gate takes it (at the record's
    ends, nowhere else); the same noise whose ends meet is left as it is."""
    import scipy.fft as sfft

    import bearingdiag.dsp.transients as tr
    from bearingdiag.dsp.envelope import _analytic_band_from_rfft, _squared_envelope

    fs, n = 12_000.0, 48_000
    noise = np.random.default_rng(3).standard_normal(n)
    spans: list[tuple[int, int]] = []
    orig = tr._transient_span

    def spy(row, peak, w, level):
        spans.append(orig(row, peak, w, level))
        return spans[-1]

    for drift, expect in ((40.0, True), (0.0, False)):
        x = noise + np.linspace(0.0, drift, n)
        z, fs_z, _ = _analytic_band_from_rfft(sfft.rfft(x - x.mean()), n, fs, (3000, 4500), True)
        e = _squared_envelope(z)
        w = round(4 * fs_z / 400.0)  # α_max = 400 Hz
        spans.clear()
        tr._transient_span = spy
        try:
            gated = gate_transients(e, w)
        finally:
            tr._transient_span = orig
        assert (gated > 0) == expect
        assert all(a < w or b > e.size - w for a, b in spans), spans


def _train_with_impacts(n_impacts: int, seed: int = 0):
    """A band's complex envelope: a burst train at 97 Hz (fs_env 4 kHz, 10 s; load-zone
    modulation at 9 Hz, ±25 % random amplitudes) in noise, plus ``n_impacts`` Poisson
    impacts 3–4× a burst's amplitude that ring 8× longer (another, lightly damped mode)."""
    rng = np.random.default_rng(seed)
    fs, dur, f0 = 4000.0, 10.0, 97.0
    n = round(fs * dur)
    t = np.arange(n) / fs
    z = 0.3 * _band_noise(rng, n)
    tk = np.arange(0.0, dur, 1.0 / f0)
    q = 0.6 + 0.4 * np.cos(2 * math.pi * 9.0 * tk)
    amp = q * (1.0 + 0.25 * rng.standard_normal(tk.size))
    for tau, a, decay in [(tk, amp, 1.5e-3)] + [
        (np.array([ti]), np.array([rng.uniform(3.0, 4.0)]), 12e-3)
        for ti in rng.uniform(0.5, dur - 0.5, n_impacts)
    ]:
        for ti, ai in zip(tau, a, strict=True):
            i = int(ti * fs)
            m = min(n - i, int(8 * decay * fs))
            z[i : i + m] += ai * np.exp(-t[:m] / decay) * np.exp(1j * rng.uniform(0, 2 * math.pi))
    return np.abs(z) ** 2, fs, f0


def _line_over_floor(e: np.ndarray, fs: float, f0: float) -> float:
    amp = np.abs(np.fft.rfft(e - e.mean()))
    df = fs / e.size
    k = round(f0 / df)
    floor = np.median(np.r_[amp[k - 60 : k - 3], amp[k + 4 : k + 61]])
    return float(amp[k - 2 : k + 3].max() / floor)


def test_isolated_impacts_are_gated_and_the_periodic_train_is_kept():
    """The gate removes the impacts' windows (and their ringing) and hardly any of the
    train's: the SES line at the train's rate stands higher over its floor than before, and
    a record of the train alone is not touched (its load-zone modulation and random
    amplitudes stay below twice its top decile)."""
    e, fs, f0 = _train_with_impacts(30)
    before = _line_over_floor(e, fs, f0)
    w = round(4000.0 / (1.2 * f0))  # shorter than the fault period, as 4/α_max is
    gated = gate_transients(e, w)
    assert 30 <= gated <= 30 * 6  # each impact: its window and its ringing
    after = _line_over_floor(e, fs, f0)
    assert after > 2.0 * before, (before, after)
    clean, fs, f0 = _train_with_impacts(0)
    assert gate_transients(clean, w) == 0


def _phenom_ball_with_impacts(fault: str) -> tuple[Recording, float]:
    """The independent model (``benchmarks/_phenom.py``, development seed 2 of the quick
    design, not the checked seed 0): an NSK 7314B ball fault at +10 dB, 1337 rpm, 12 kHz,
    3.9 s, with Poisson impacts (1–4× a fault impact); ``fault`` "none" is its healthy twin
    (the same speed, structure, impacts and noise)."""
    from dataclasses import replace

    ph = benchmod.load("_phenom")

    p = ph.Params(
        bearing="nsk-7314b", fault="ball", rpm_mean=1336.7952255873788, fs=12000.0,
        duration_s=3.87, snr_db=10.0, interference="impacts", drift=-0.02867570731410253,
        drift_shape="linear", mean_slip=0.006222833154757256, jitter=0.019251957513033026,
        resonances_hz=(2005.390938728626, 2034.222629604834),
        damping=(0.08599541140405356, 0.024786369698287222),
        resonance_gains=(1.0, 0.6553885243559805), load_eps=0.3549816133134574,
        amp_cv=0.26001094489266674, inner_hit_ratio=0.6345933788113801,
        interference_db=6.618976647387893, seed=1682628912,
    )  # fmt: skip
    rec = ph.generate(replace(p, fault=fault))
    return Recording(x=rec.x, fs=rec.fs, unit="m/s^2", source=f"phenom {fault}"), rec.truth[
        "rpm_mean"
    ]


def test_a_ball_fault_at_plus_10_db_under_poisson_impacts_is_found():
    """Model truth: a ball fault at +10 dB. The impacts take every kurtosis-chosen band and
    their shot noise hides the 2·BSF series in every cell of the tree; with them gated out
    the targeted band holds it (main 7c654f1: "none")."""
    rec, rpm = _phenom_ball_with_impacts("ball")
    res = analyze(rec, load_bearing("nsk-7314b"), rpm=rpm, keep_artifacts=False)
    assert res.diagnosis.fault == "ball", (res.diagnosis.fault, res.band.method)


@pytest.mark.parametrize("fault", ["none"])
def test_its_healthy_twin_stays_healthy(fault):
    """Model truth: no defect (the same record without the ball fault): the gate finds no
    periodic series under the impacts, and nothing is called."""
    rec, rpm = _phenom_ball_with_impacts(fault)
    res = analyze(rec, load_bearing("nsk-7314b"), rpm=rpm, keep_artifacts=False)
    assert res.diagnosis.fault == "none"


def test_a_healthy_loaded_bearing_behind_impacts_stays_healthy():
    """Review26 finding 5: a healthy loaded bearing's varying compliance (VC) makes a BPFO comb,
    and Poisson impacts hide it as they hide a spall's. Gating them out of the targeted band
    unmasks it there, at 12 kHz in a cell whose carriers above span less than an octave
    (nothing for the carrier veto or the load-zone rule to test): the gate on every family
    called this record "outer" at 1.00. The outer race — the family a healthy bearing's
    vibration mimics on any record (``targeted.mimicked_families``) — is rated and read as the
    record is, and tested on that same reading, so the record stays "none". The independent
    model (``benchmarks/_phenom.py``): an NSK 7314B, healthy, VC at −5.7 dB re the shaft line
    with clearance (ε 0.35), 1641 rpm, 12 kHz, 4 s, +10 dB, impacts 2.3 dB — the configuration
    of finding 5's record with draws of its own (seed 1, not the healthy-VC design's)."""
    ph = benchmod.load("_phenom")

    p = ph.Params(
        bearing="nsk-7314b", fault="none", rpm_mean=1641.493557906218, fs=12000.0,
        duration_s=4.0, snr_db=10.0, interference="impacts", drift=0.0, drift_shape="cosine",
        mean_slip=0.006345984446230152, jitter=0.01911848874151283,
        resonances_hz=(3450.6482583893676,), damping=(0.07661638566909691,),
        resonance_gains=(1.0,), load_eps=0.3234362520718954, amp_cv=0.17626561255842704,
        inner_hit_ratio=0.5986929896569833, interference_db=2.3325070729398147, seed=1,
        vc_db=-5.724620432023649, vc_eps=0.3529015089774373, vc_rolloff=0.5,
    )  # fmt: skip
    rec = ph.generate(p)
    res = analyze(
        Recording(x=rec.x, fs=rec.fs, unit="m/s^2", source="x"),
        load_bearing(p.bearing),
        rpm=rec.truth["rpm_mean"],
    )
    assert res.diagnosis.fault == "none", (res.diagnosis, res.band.method)


def test_the_families_read_without_the_gate_are_the_mimicked_ones_and_their_twins():
    """The one decision of which families are read without the gate
    (``targeted.read_ungated``): the outer race (a healthy bearing's VC repeats at BPFO under
    any fixed load), the inner race too under a rotating load, and any family whose predicted
    frequency lies within the slip window of theirs (it reads the same lines); the ball (no
    healthy mechanism repeats at 2·BSF) and the inner race otherwise through the gate."""
    from bearingdiag.diagnose.config import AnalysisConfig
    from bearingdiag.diagnose.detect import family_specs
    from bearingdiag.diagnose.targeted import mimicked_families, read_ungated

    cfg = AnalysisConfig().detection
    far = family_specs(bpfo_hz=107.4, bpfi_hz=162.2, bdf_hz=141.2, ftf_hz=11.9, shaft_hz=29.95)
    assert read_ungated(far, False, 0.1, cfg) == ("outer",)
    assert set(read_ungated(far, True, 0.1, cfg)) == {"outer", "inner"}
    # a paper-train unit: BDF 0.9 % below BPFO (review27 finding 6)
    near = family_specs(bpfo_hz=29.46, bpfi_hz=41.3, bdf_hz=29.20, ftf_hz=2.1, shaft_hz=5.06)
    assert set(read_ungated(near, False, 0.2, cfg)) == {"outer", "ball"}
    assert mimicked_families(False) == ("outer",)


def test_an_outer_spall_whose_ball_twin_coincides_stays_outer(monkeypatch):
    """Review27 finding 6: a paper-train unit's BDF (29.20 Hz) lies 0.9 % from its BPFO
    (29.46 Hz). With the ball read through the gate and the outer race without it, the gated
    rating gave the cell to the ball and the ball's cleaner reading of the outer spall's own
    lines won ("ball" 0.50). A family indistinguishable from a mimicked one is read with it,
    so the call is main's: outer (at 0.50, the coincidence's share). The reviewer's set-X
    configuration (5-DOF simulator, ``null_calibration.wide_record``; generator seed of its
    own, not the dev or held-out sweep's): 303.7 rpm, 1630 N, 36.5 µm, 25.6 kHz, 5 s,
    misalignment, a 0.18 mm outer spall."""
    nc = benchmod.load("null_calibration")
    monkeypatch.syspath_prepend(str(benchmod.BENCH))  # wide_record imports its siblings

    case = {
        "bearing": "paper-train", "rpm": 303.7, "load_n": 1630.0, "clearance_um": 36.5,
        "fs": 25600.0, "resonance_hz": 8710.0, "duration_s": 5.0, "snr_db": None,
        "interference": "misalignment", "seed": 27027032,
    }  # fmt: skip
    x, fs, unit = nc.wide_record(case, "outer")
    res = analyze(
        Recording(x=x, fs=fs, unit=unit, source="x"), case["bearing"], rpm=case["rpm"],
        radial_load_n=case["load_n"], clearance_um=case["clearance_um"],
    )  # fmt: skip
    assert res.diagnosis.fault == "outer", (res.diagnosis, res.band.method)


def _spy_factors(monkeypatch) -> tuple[dict[str, int], list]:
    """Record each family's Bonferroni factor (``band_chain.with_multiplicity``) and the
    targeted band (``families.band_evidence``) of the next analysis."""
    from bearingdiag.diagnose import band_chain, families

    got: dict[str, int] = {}
    bands: list = []
    orig_m, orig_b = band_chain.with_multiplicity, band_chain.band_evidence

    def spy_m(ev, m, *a, **kw):
        got[ev.fault] = m
        return orig_m(ev, m, *a, **kw)

    def spy_b(name, band, ch):
        if name == "targeted":
            bands.append(band)
        return orig_b(name, band, ch)

    monkeypatch.setattr(band_chain, "with_multiplicity", spy_m)
    monkeypatch.setattr(families, "band_evidence", spy_b)
    return got, bands


def test_a_family_read_through_the_gate_counts_both_readings_in_its_factor(monkeypatch):
    """Review27 finding 4: Bonferroni's bound P(p ≤ α/K) ≤ α holds for a p-value chosen by any
    rule among K candidates, so K must count every reading the reported p-value can come
    from. Where the gate changes a cell of the tree (this record's impacts), the ball — read
    through the gate — is read on the chosen cell's gated SES or, where the outer race chose
    the cell, on its ungated one: one of M cells × 2 readings, factor 2M (main: M). The
    outer race is read on the record's own SES whichever cell is chosen: one of M, factor M."""
    got, bands = _spy_factors(monkeypatch)
    rec, rpm = _phenom_ball_with_impacts("ball")
    res = analyze(rec, load_bearing("nsk-7314b"), rpm=rpm, keep_artifacts=False)
    assert res.diagnosis.fault == "ball"
    (band,) = bands
    assert band.gated_cell_hz is not None and band.multiplicity >= 2
    m = band.multiplicity
    assert got["ball"] == 2 * m
    assert got["inner"] == 2 * m  # no rotating load: read through the gate too
    assert got["outer"] == m


def test_the_tree_s_gated_rows_are_the_gate_s_own():
    """``gated_rows`` (the tree's rating: which cells the gate changes, and those cells gated,
    from one pass of window peaks) gives exactly what ``gate_transients`` does to the same
    rows, and leaves its input as it was."""
    from bearingdiag.dsp.transients import gated_rows

    e = np.stack([_train_with_impacts(k, seed=k)[0] for k in (0, 30, 0, 5)]).astype(np.float32)
    before = e.copy()
    w = round(4000.0 / (1.2 * 97.0))
    moved, eg = gated_rows(e, w)
    np.testing.assert_array_equal(e, before)
    assert list(moved) == [1, 3]  # the rows with impacts
    want = e[moved]
    gate_transients(want, w)
    np.testing.assert_array_equal(eg, want)


def test_in_orders_the_targeted_band_is_read_as_the_record_is_and_carries_m(monkeypatch):
    """Review28 finding 2 asked whether a record read in orders keeps the factor 2M on a reading
    that is not gated. It cannot: the gate acts only where the targeted band's SES is what is
    read (``families.band_stage``: not in orders, nor on a long record's block average), so
    there the cells are rated on one reading and every family's p-value is one of M. The
    independent model (``benchmarks/_phenom.py``, development seed 2 of the quick impacts
    design, record 16): a TRB 32208 inner race, 1101 rpm with a −1.1 % drift (read in orders),
    12 kHz, 7.2 s, Poisson impacts."""
    ph = benchmod.load("_phenom")

    p = ph.Params(
        bearing="trb-32208", fault="inner", rpm_mean=1100.6229123804087, fs=12000.0,
        duration_s=7.22, snr_db=10.0, interference="impacts", drift=-0.011277164323220503,
        drift_shape="cosine", mean_slip=0.0008447306577963099, jitter=0.012812749696853516,
        resonances_hz=(3534.1334114212996, 3893.0341919353345),
        damping=(0.05334495428633221, 0.05386459210182794),
        resonance_gains=(1.0, 0.6125668879951226), load_eps=0.3634648719383493,
        amp_cv=0.2086331487255692, inner_hit_ratio=0.5835284665729641,
        interference_db=9.156475938290425, seed=779894140,
    )  # fmt: skip
    got, bands = _spy_factors(monkeypatch)
    rec = ph.generate(p)
    res = analyze(
        Recording(x=rec.x, fs=rec.fs, unit="m/s^2", source="x"),
        load_bearing(p.bearing),
        rpm=rec.truth["rpm_mean"],
        keep_artifacts=False,
    )
    assert res.operating.speed_profile.domain == "order" and res.diagnosis.fault == "inner"
    (band,) = bands
    assert band.readings == 1 and band.gated_cell_hz is None
    assert got["inner"] == got["ball"] == got["outer"] == band.multiplicity >= 2
