"""The targeted band (issue 14.2; methods.md §4, "Targeted band"; diagnose/targeted.py).

Non-periodic impacts, larger than a fault's, capture every kurtosis-chosen band (Antoni &
Randall 2006, §5): the fault's series is in another cell of the same tree. The targeted band is
the cell whose envelope spectrum holds a family's series, its p-values × the cells searched.
"""

from __future__ import annotations

import benchmod
import numpy as np
import pytest
from synth import impulse_train

from bearingdiag.bearing.geometry import load_bearing
from bearingdiag.bearing.kinematics import characteristic_frequencies
from bearingdiag.diagnose.config import AnalysisConfig
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.diagnose.targeted import select_cell, with_multiplicity
from bearingdiag.io import Recording

FS = 20_000.0
RPM = 1797.0
WITH = AnalysisConfig().bands  # the default bands, the targeted one among them
PLAIN = tuple(b for b in WITH if b != "targeted")


def _impacts(fs: float, duration_s: float, rate_hz: float, peak: float, f_res: float, seed: int):
    """Poisson impacts (``rate_hz`` per second, each ``peak`` × a unit impulse) ringing one
    mode at ``f_res``: transients at no fault frequency."""
    rng = np.random.default_rng(seed)
    n = round(duration_s * fs)
    t_imp = np.cumsum(rng.exponential(1.0 / rate_hz, int(4 * rate_hz * duration_s) + 4))
    t_imp = t_imp[t_imp < duration_s]
    zeta = 0.03
    length = int(8 / (zeta * 2 * np.pi * f_res) * fs) + 1
    t = np.arange(length) / fs
    kern = np.exp(-zeta * 2 * np.pi * f_res * t) * np.sin(2 * np.pi * f_res * t)
    x = np.zeros(n + length)
    np.add.at(x, np.round(t_imp * fs).astype(int), peak * rng.uniform(0.5, 1.0, t_imp.size))
    return np.convolve(x, kern)[:n]


def _ball_record(seed: int) -> tuple[np.ndarray, float, float]:
    """A ball defect's train at 2·BSF, cage-rate modulated, ringing a 4 kHz mode, in noise,
    with Poisson impacts 40× larger ringing 8 kHz. Returns (x, 2·BSF, FTF)."""
    f = characteristic_frequencies(load_bearing("skf-6205"), RPM)
    bdf = 2.0 * f.bsf_hz
    x = impulse_train(bdf, FS, 4.0, f_res=4_000.0, zeta=0.05, f_mod=f.ftf_hz, snr_db=-6, seed=seed)
    return x + _impacts(FS, 4.0, 2.0, 40.0 * np.std(x), 8_000.0, seed + 100), bdf, f.ftf_hz


@pytest.mark.parametrize("seed", [1, 2])
def test_the_targeted_band_holds_the_ball_series_the_impacts_hide(seed):
    x, bdf, _ = _ball_record(seed)
    rec = Recording(x, FS, "m/s^2")
    b = load_bearing("skf-6205")
    assert "targeted" in WITH
    plain = analyze(rec, b, rpm=RPM, keep_artifacts=False, bands=PLAIN)
    kurt = next(c for c in plain.band.candidates if c.method == "kurtogram")
    # the premise: the kurtosis-chosen band is the impacts' (8 kHz), not the fault's (4 kHz)
    assert abs(kurt.center_hz - 8_000.0) < kurt.bandwidth_hz / 2 + 500.0
    res = analyze(rec, b, rpm=RPM, keep_artifacts=False, bands=WITH)
    tb = next(c for c in res.band.candidates if c.method == "targeted")
    assert tb.center_hz - tb.bandwidth_hz / 2 <= 4_000.0 <= tb.center_hz + tb.bandwidth_hz / 2
    ball = next(e for e in res.evidence if e.fault == "ball")
    assert ball.detected and ball.band_method == "targeted"
    assert abs(ball.found_hz / bdf - 1.0) < 0.02  # the ball series at 2·BSF
    assert res.diagnosis.fault == "ball"


@pytest.mark.parametrize("seed", [3, 4, 5])
def test_healthy_noise_with_impacts_is_no_fault_with_the_targeted_band(seed):
    rng = np.random.default_rng(seed)
    x = rng.normal(0.0, 1.0, round(4.0 * FS)) + _impacts(FS, 4.0, 3.0, 40.0, 6_000.0, seed)
    res = analyze(Recording(x, FS, "m/s^2"), load_bearing("skf-6205"), rpm=RPM, bands=WITH,
                  keep_artifacts=False)  # fmt: skip
    assert res.diagnosis.fault == "none"
    assert any(c.method == "targeted" for c in res.band.candidates)


def test_the_choice_over_m_cells_keeps_the_false_alarm_rate(multiplicity_spy):
    """On Gaussian noise the family p-values of the chosen band (× M, Bonferroni over the
    cells) hold the null: P(min over 3 families < α) ≤ 3α. Slow bearing speed, so the tree
    holds many cells (M ≥ 15)."""
    fs, rpm, alpha = 12_000.0, 600.0, 0.05
    b = load_bearing("skf-6205")
    low, ms = 0, []
    n_rec = 30
    for seed in range(n_rec):
        x = np.random.default_rng(1000 + seed).normal(0.0, 1.0, round(3.0 * fs))
        got = multiplicity_spy
        got.clear()  # this run's evidence only
        res = analyze(Recording(x, fs, "m/s^2"), b, rpm=rpm, bands=("targeted", "kurtogram"),
                      keep_artifacts=False)  # fmt: skip
        assert res.diagnosis.fault == "none"
        assert "targeted" in [c.method for c in res.band.candidates]
        ps = [e.p_value for e in got if e.fault in ("outer", "inner", "ball")]
        ms.append(_cells(x, fs, rpm))
        low += min(ps) < alpha
    assert min(ms) >= 15
    # the bound methods.md states, 3α = 15 % of the records (Bonferroni over the three
    # families; the seeds are fixed: 2 of 30 measured with main c224e8d, the bound 4.5)
    assert low <= 3 * alpha * n_rec


def test_the_targeted_bands_p_values_carry_the_cells_searched():
    """The family's p-value in the targeted band is M × 2 × its joint test's: the statistic's
    Bonferroni factor is the slip grid's (the bin positions its 4th harmonic visits) × the
    (cell, reading) pairs its reading is one of — M cells, each read as the record is and with
    the isolated transients gated out, since the record's impacts (40× the train) are gated
    and the ball is read through the gate (``targeted.searched``; review27 finding 4)."""
    x, bdf, _ = _ball_record(1)
    res = analyze(Recording(x, FS, "m/s^2"), load_bearing("skf-6205"), rpm=RPM, bands=WITH,
                  keep_artifacts=False)  # fmt: skip
    ev = next(e for e in res.evidence if e.fault == "ball")
    assert ev.band_method == "targeted"
    cfg = AnalysisConfig().detection
    res_hz = FS / x.size
    grid = 4 * (2 * cfg.tolerance * bdf + 2 * cfg.guard_bins * res_hz) / res_hz + 1
    m = _cells(x, FS, RPM)
    assert m >= 2
    assert ev.joint.n_eff == pytest.approx(grid * m * 2, rel=1e-6)


def _cells(x: np.ndarray, fs: float, rpm: float) -> int:
    import scipy.fft as sfft

    from bearingdiag.bearing.corrected import corrected_frequencies
    from bearingdiag.diagnose import detect

    c = corrected_frequencies(load_bearing("skf-6205"), rpm).corrected
    f_max = max(c.bpfo_hz, c.bpfi_hz, c.bdf_hz)
    specs = detect.family_specs(bpfo_hz=c.bpfo_hz, bpfi_hz=c.bpfi_hz, bdf_hz=c.bdf_hz,
                                ftf_hz=c.ftf_hz, shaft_hz=c.shaft_hz, test_cage=False)  # fmt: skip
    opts = AnalysisConfig()
    pick = select_cell(
        sfft.rfft(x - x.mean()), x.size, fs, specs, f_lo_hz=opts.min_band_factor * f_max,
        alpha_max_hz=4 * f_max + (opts.detection.n_sidebands + 1) * c.shaft_hz,
        shaft_hz=c.shaft_hz, shaft_unc_hz=0.003 * c.shaft_hz, cfg=opts.detection,
    )  # fmt: skip
    return pick[1]


def test_with_multiplicity_multiplies_the_p_value_and_keeps_the_decision():
    x, _, _ = _ball_record(1)
    res = analyze(Recording(x, FS, "m/s^2"), load_bearing("skf-6205"), rpm=RPM, bands=WITH,
                  keep_artifacts=False)  # fmt: skip
    ev = next(e for e in res.evidence if e.band_method == "targeted" and e.detected)
    m = 7
    again = with_multiplicity(ev, m, 1e-3)
    assert again.p_value == pytest.approx(min(1.0, ev.p_value * m))
    assert again.score_db == pytest.approx(ev.score_db - 10 * np.log10(m))
    # the re-test of a weaker family (verdict.py) reads the joint statistic: the factor stays
    assert again.joint.without(set()).p_value == pytest.approx(again.p_value, rel=1e-9)


def test_a_healthy_loaded_bearings_load_zone_train_in_the_targeted_band_is_no_fault(
    multiplicity_spy,
):
    """A slow healthy ER-10K with clearance under load: its rollers' load-zone entry is an
    impact train at BPFO in low carriers (just above the floor), which the targeted band is
    chosen for as readily as a defect's. There its outer series must also be in the whitened
    carriers above, where a defect's impacts ring and this train does not: no fault (the
    simulator's truth; benchmarks/first_harmonics_null.py's record 83)."""
    from bearingdiag.sim.run import simulate

    sim = simulate("er-10k", 600.0, "none", radial_load_n=3000.0, clearance_um=40.0,
                   duration_s=1.0, snr_db=-10.0, seed=7083)  # fmt: skip
    res = analyze(Recording(sim.x, sim.fs, sim.unit), "er-10k", rpm=600.0, radial_load_n=3000.0,
                  clearance_um=40.0, keep_artifacts=False, bands=WITH)  # fmt: skip
    assert res.diagnosis.fault == "none"
    # the targeted band alone: its outer series is found, and refused for want of carriers
    got = multiplicity_spy
    got.clear()  # this run's evidence only
    analyze(Recording(sim.x, sim.fs, sim.unit), "er-10k", rpm=600.0, radial_load_n=3000.0,
            clearance_um=40.0, keep_artifacts=False,
            bands=("targeted", "kurtogram"))  # fmt: skip
    outer = next(e for e in got if e.fault == "outer")
    assert outer.p_value < 1e-6 and not outer.detected
    assert any("low carriers only" in n for n in outer.notes)


def _drifting_vc_record(fault: str) -> tuple[Recording, float]:
    """An independent model's (``benchmarks/_phenom.py``) healthy TRB 32208 under radial load
    with clearance (its varying compliance: lines at k·BPFO, Sunnersjö 1978), 1147 rpm drifting
    by −1.2 % over the record, 50 kHz, +10 dB: analysed in orders. ``fault`` "outer" adds a
    spall to the same record (the same seed: speed, drift, mode, noise)."""
    from dataclasses import replace

    ph = benchmod.load("_phenom")

    p = ph.Params(
        bearing="trb-32208", fault=fault, rpm_mean=1147.0804935558235, fs=50_000.0,
        duration_s=4.88, snr_db=10.0, interference="imbalance", drift=-0.01192006376411472,
        drift_shape="cosine", mean_slip=0.0009855701884493096, jitter=0.018650418381095997,
        resonances_hz=(4666.593190475121,), damping=(0.02402334611553486,),
        resonance_gains=(1.0,), load_eps=0.3678968648283689, amp_cv=0.254754375937421,
        inner_hit_ratio=0.31368223996814737, interference_db=7.374684243741311,
        seed=1896789826,
    )  # fmt: skip
    p = replace(p, vc_db=-8.638197008510815, vc_eps=0.2816684708949726, vc_rolloff=0.5)
    rec = ph.generate(p, "unit-1-4")
    src = f"phenom {fault}"
    return Recording(x=rec.x, fs=rec.fs, unit="m/s^2", source=src), rec.truth["rpm_mean"]


def test_a_drifting_healthy_loaded_bearing_in_orders_has_no_targeted_outer_call(multiplicity_spy):
    """Model truth: no defect. Its load-zone comb is chosen by the targeted band in orders as
    readily as in Hz; it does not ring the whitened carriers above the band, so in orders too
    the carrier veto (``_OrderSpectrum.upper_test``) refuses it there, as it does in Hz."""
    rec, rpm = _drifting_vc_record("none")
    # the targeted band's own evidence, whatever band wins (the evidence shown is the winning
    # band's: without the veto in orders the targeted band won with an outer-race series at
    # confidence 1.0)
    got = multiplicity_spy
    got.clear()  # this run's evidence only
    res = analyze(rec, load_bearing("trb-32208"), rpm=rpm, keep_artifacts=False)
    assert res.operating.speed_profile.domain == "order"
    tgt = [e for e in got if e.fault == "outer"]
    assert tgt, "the targeted band was not searched"
    assert not any(e.detected for e in tgt), [e.notes for e in tgt]
    assert any("low carriers only" in n for e in tgt for n in e.notes), [e.notes for e in tgt]
    assert not (res.band.method == "targeted" and res.diagnosis.fault == "outer")


@pytest.mark.xfail(
    strict=True,
    reason="open (validation.md, 'Healthy loaded bearings: varying compliance'): the model's "
    "healthy load-zone comb wins in the kurtogram band: 'outer' at confidence 1.0, which the "
    "load-zone rule does not reach (no note), like the --healthy-vc set's alarms left at 1.0",
)
def test_a_drifting_healthy_loaded_bearing_in_orders_is_not_called_faulty():
    """Model truth: no defect (the record of the test above), whatever band wins."""
    rec, rpm = _drifting_vc_record("none")
    res = analyze(rec, load_bearing("trb-32208"), rpm=rpm, keep_artifacts=False)
    assert res.diagnosis.fault == "none"


def test_a_targeted_band_without_an_octave_above_says_its_veto_had_nothing_to_test(
    multiplicity_spy,
):
    """At 12 kHz every cell above the floor ends within an octave of fs/2, so the carrier veto
    cannot ask whether a race series rings the carriers above (methods.md §4 item 6): the
    series stands, unvetoed and at its confidence, and its evidence says the veto had nothing
    to test. An outer spall ringing 3.5 kHz under Poisson impacts that take the
    kurtosis-chosen bands, found at BPFO in the targeted band."""
    fs = 12_000.0
    f = characteristic_frequencies(load_bearing("skf-6205"), RPM)
    x = impulse_train(f.bpfo_hz, fs, 4.0, f_res=3_500.0, zeta=0.05, snr_db=-6, seed=1)
    x = x + _impacts(fs, 4.0, 2.0, 40.0 * np.std(x), 5_000.0, 101)
    got = multiplicity_spy
    got.clear()  # this run's evidence only
    res = analyze(Recording(x, fs, "m/s^2"), load_bearing("skf-6205"), rpm=RPM,
                  keep_artifacts=False, bands=WITH)  # fmt: skip
    tb = next(c for c in res.band.candidates if c.method == "targeted")
    assert 2 * (tb.center_hz + tb.bandwidth_hz / 2) > fs / 2  # the premise
    outer = next(e for e in got if e.fault == "outer")
    assert outer.detected and abs(outer.found_hz / f.bpfo_hz - 1.0) < 0.02
    assert any("nothing to test" in n for n in outer.notes)
    assert outer.share == 1.0
    assert res.diagnosis.fault == "outer"


def _weibull_through(m: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The Weibull law P(A > a) = exp(−(a/λ)^β) through a median m and a 90 % quantile q:
    (m/λ)^β = ln 2, (q/λ)^β = ln 10; β in [0.5, 2] (physics.md: Rayleigh band noise)."""
    beta = np.clip(np.log(np.log(10) / np.log(2)) / np.log(q / m), 0.5, 2.0)
    return m / np.log(2) ** (1 / beta), beta


def test_the_ratings_floor_is_the_weibull_law_through_the_lower_order_statistics():
    """The rating's mode (interpolate=False): per row, the Weibull law through numpy's "lower"
    quantiles (ranks ⌊(n−1)·q⌋) at 0.5 and 0.9, float32 rows as the SES gives them; a row
    holding a zero is fitted on its positive values by the same ranks; and in the default
    mode a row gives the families' own weibull_floor."""
    from bearingdiag.diagnose.joint_null import weibull_floor, weibull_floor_rows

    rng = np.random.default_rng(0)
    for n in (9, 16, 51, 61, 199, 400):
        vals = (rng.weibull(rng.uniform(0.4, 3.0, (12, 1)), (12, n)) * 3.0).astype(np.float32)
        vals[2, 1] = 0.0
        lam, beta = weibull_floor_rows(vals, 2.0, interpolate=False)
        for r in range(vals.shape[0]):
            v = vals[r][vals[r] > 0].astype(float)
            s = np.sort(v)  # order statistics of rank floor((n - 1) q)
            m, q = s[(v.size - 1) // 2], s[int((v.size - 1) * 0.9)]
            want = _weibull_through(np.array(m), np.array(q))
            assert lam[r] == pytest.approx(want[0], rel=1e-12)
            assert beta[r] == pytest.approx(want[1], rel=1e-12)
        lam_i, beta_i = weibull_floor_rows(vals, 2.0)
        for r in range(vals.shape[0]):
            assert (lam_i[r], beta_i[r]) == pytest.approx(weibull_floor(vals[r], 2.0), rel=1e-12)
    # Rayleigh noise (|complex Gaussian|, σ = 1 a part): shape 2 (the cap), scale √2
    a = np.abs(rng.standard_normal((4, 4000)) + 1j * rng.standard_normal((4, 4000)))
    lam, beta = weibull_floor_rows(a.astype(np.float32), 2.0, interpolate=False)
    assert np.all(beta > 1.85) and lam == pytest.approx(np.full(4, np.sqrt(2.0)), rel=0.05)


def _inner_cells(sideband_confirm: bool):
    """The inner family's rating of 8 cells of Rayleigh noise SES, cell 5 holding a
    load-zone-modulated inner train: its power in the ±f_s sidebands of its first two
    harmonics (non-integer orders on the 6205), its harmonics at the floor."""
    from dataclasses import replace as dc_replace

    from bearingdiag.diagnose import detect
    from bearingdiag.diagnose.targeted import _rate

    f = characteristic_frequencies(load_bearing("skf-6205"), RPM)
    specs = detect.family_specs(bpfo_hz=f.bpfo_hz, bpfi_hz=f.bpfi_hz, bdf_hz=2 * f.bsf_hz,
                                ftf_hz=f.ftf_hz, shaft_hz=f.shaft_hz, test_cage=False)  # fmt: skip
    inner = next(s for s in specs if s.fault == "inner")
    res, n_a = 0.25, 3200
    amp = np.random.default_rng(3).rayleigh(1.0, (8, n_a))
    for k in (1, 2):
        for m in (-1, 1):
            i = round((k * f.bpfi_hz + m * f.shaft_hz) / res)
            amp[5, i] = amp[5, i + 1] = 9.0
    cfg = AnalysisConfig().detection
    cfg = dc_replace(cfg, joint=dc_replace(cfg.joint, sideband_confirm=sideband_confirm))
    none = np.zeros(n_a, dtype=bool)
    return _rate(amp, res, inner, cfg, none, none, f.shaft_hz)[:2]


def test_the_rating_confirms_an_inner_series_by_its_sidebands_as_the_families_do():
    """methods.md §6: the inner race's ±f_s sidebands at non-integer orders confirm its
    series (a load-zone-modulated train puts its power there); the rating counts them as
    the test does, and without that rule the same cell is not confirmed."""
    row, lp = _inner_cells(True)
    assert row == 5 and lp < -6
    row, lp = _inner_cells(False)  # nothing confirmed: no cell rated (log p 0)
    assert lp == 0.0 and row != 5


def test_the_rating_fits_sorted_rows_and_their_fit_is_the_unsorted_rows_fit(monkeypatch):
    """The rating sorts each floor region before its Weibull fit (issue 16: numpy's
    vectorised sort leaves the quantiles' partition a sorted row). Every region the rating
    fits is sorted row by row, and its fit is, bit for bit, the partition-based fit of the
    same rows in their spectral order, on the rating's own rows (8 cells, 3200 bins), with
    ties and the zeros, NaN and inf the fit leaves out. Without the sort the regions are not
    sorted; with a wrong sort (a reordering of the values across rows) the fits differ."""
    from bearingdiag.diagnose import joint_null

    orig = joint_null.weibull_floor_rows
    seen: list[int] = []
    rng = np.random.default_rng(11)

    def spy(region, beta_max, **kw):
        assert np.array_equal(region, np.sort(region, axis=1), equal_nan=True), "unsorted"
        shuffled = rng.permuted(region, axis=1)  # the rows in some spectral order
        got = orig(region, beta_max, **kw)
        unsorted = {k: v for k, v in kw.items() if k != "sorted_rows"}
        for a, b in zip(got, orig(shuffled, beta_max, **unsorted), strict=True):
            assert np.array_equal(a, b, equal_nan=True)
        seen.append(region.shape[1])
        return got

    monkeypatch.setattr(joint_null, "weibull_floor_rows", spy)
    amp = np.round(np.random.default_rng(3).rayleigh(1.0, (8, 3200)), 1)  # ties
    amp[2, ::7] = 0.0
    amp[6, ::53], amp[6, 5::97] = np.nan, np.inf
    f = characteristic_frequencies(load_bearing("skf-6205"), RPM)
    from bearingdiag.diagnose import detect
    from bearingdiag.diagnose.targeted import _rate

    specs = detect.family_specs(bpfo_hz=f.bpfo_hz, bpfi_hz=f.bpfi_hz, bdf_hz=2 * f.bsf_hz,
                                ftf_hz=f.ftf_hz, shaft_hz=f.shaft_hz, test_cage=False)  # fmt: skip
    none = np.zeros(amp.shape[1], dtype=bool)
    for spec in specs:
        _rate(amp, 0.25, spec, AnalysisConfig().detection, none, none, f.shaft_hz)
    assert len(seen) >= 10 and min(seen) >= 16  # every family's lines were fitted
    # the shape of a clean row's law is found (Rayleigh: β = 2)
    _, beta = orig(np.sort(amp[:1, :400], axis=1), 4.0, interpolate=False)
    assert beta[0] == pytest.approx(2.0, abs=0.3)


@pytest.mark.parametrize("amplitude", [False, True])
def test_a_sideband_no_carrier_makes_does_not_choose_the_band(amplitude):
    """review22 finding 5: the rating bounds each sideband by its carrier harmonic as the joint
    test does (joint_lines.bound_sideband; a non-negative modulation never makes a sideband
    stronger than its carrier). Of 8 noise cells, cell 2 holds weak 2·BSF harmonics and a
    line 13 times their amplitude at 2·BSF + FTF, which no modulation of that train makes;
    cell 5 a ball train with its ±FTF sidebands below its harmonics. With the bound the
    rating picks cell 5 in every draw; compared as measured (the rating before), the foreign
    line chose cell 2 in every draw. Both forms of the bound (normalised powers, the default;
    amplitudes, ``sideband_bound_amplitude``)."""
    from dataclasses import replace as dc_replace

    from bearingdiag.diagnose import detect
    from bearingdiag.diagnose.targeted import _rate

    f = characteristic_frequencies(load_bearing("skf-6205"), RPM)
    specs = detect.family_specs(bpfo_hz=f.bpfo_hz, bpfi_hz=f.bpfi_hz, bdf_hz=2 * f.bsf_hz,
                                ftf_hz=f.ftf_hz, shaft_hz=f.shaft_hz, test_cage=False)  # fmt: skip
    ball = next(s for s in specs if s.fault == "ball")
    res, n_a = 0.25, 3200
    cfg = AnalysisConfig().detection
    off = dc_replace(cfg, joint=dc_replace(cfg.joint, sideband_bound=False))
    cfg = dc_replace(cfg, joint=dc_replace(cfg.joint, sideband_bound_amplitude=amplitude))
    none = np.zeros(n_a, dtype=bool)
    for seed in range(8):
        amp = np.random.default_rng(seed).rayleigh(1.0 / np.sqrt(2.0), (8, n_a))  # λ = 1
        for k in (1, 2, 3, 4):
            amp[2, round(k * ball.f_hz / res)] = 3.0
            amp[5, round(k * ball.f_hz / res)] = 4.5
            for m in (-1, 1):
                if k <= 2:
                    amp[5, round((k * ball.f_hz + m * ball.f_mod_hz) / res)] = 4.0
        amp[2, round((ball.f_hz + ball.f_mod_hz) / res)] = 40.0
        assert _rate(amp, res, ball, cfg, none, none, f.shaft_hz)[0] == 5
        assert _rate(amp, res, ball, off, none, none, f.shaft_hz)[0] == 2
