"""Detection rule (physics.md §4.6) on synthetic impulse trains and on noise."""

from __future__ import annotations

import math

import numpy as np
import pytest
from synth import impulse_train, noise

from bearingdiag.bearing.geometry import load_bearing
from bearingdiag.bearing.kinematics import characteristic_frequencies
from bearingdiag.diagnose import detect
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.io.recording import Recording

FS = 50_000.0
RPM = 1797.0
SNR_DB = -12.0  # measured: all three families 5/5 down to -15 dB, lost at -18..-20 dB (2 s)


@pytest.fixture(scope="module")
def b6205():
    return load_bearing("skf-6205")


@pytest.fixture(scope="module")
def f6205(b6205):
    return characteristic_frequencies(b6205, RPM)


def test_rayleigh_threshold_oracle():
    # physics.md §4.6: W_b = 20, P_fa = 1e-3 -> a/m > 3.78, i.e. +11.5 dB
    thr = detect.rayleigh_threshold(20, 1e-3)
    assert thr == pytest.approx(3.78, abs=0.005)
    assert 20 * math.log10(thr) == pytest.approx(11.5, abs=0.05)
    # the p-value at the threshold equals the false-alarm rate to first order
    assert detect.rayleigh_p_value(thr, 20) == pytest.approx(1e-3, rel=1e-3)


def test_rayleigh_null_matches_simulation():
    # max of 20 Rayleigh bins over the median exceeds the threshold at the stated rate
    rng = np.random.default_rng(1)
    x = np.abs(rng.normal(size=(200_000, 20)) + 1j * rng.normal(size=(200_000, 20)))
    med = np.median(x)
    thr = detect.rayleigh_threshold(20, 1e-2)
    rate = np.mean(np.max(x, axis=1) / med > thr)
    assert rate == pytest.approx(1e-2, rel=0.1)


@pytest.mark.parametrize(
    ("fault", "key", "mod"),
    [("outer", "bpfo", None), ("inner", "bpfi", "shaft"), ("ball", "bdf", "ftf")],
)
@pytest.mark.parametrize("seed", [0, 1])
def test_synthetic_fault_detected(b6205, f6205, fault, key, mod, seed):
    f_mod = f6205.get(mod) if mod else None
    x = impulse_train(f6205.get(key), FS, 1.0, f_mod=f_mod, snr_db=SNR_DB, seed=seed)
    res = analyze(Recording(x, FS, "m/s^2"), b6205, rpm=RPM)
    assert res.fault == fault
    ev = res.family(fault)
    assert ev.detected and ev.margin_db > ev.harmonics[0].threshold_db
    # found within ±1 bin (plus jitter) of the prediction
    assert abs(
        ev.found_hz - f6205.get(key)
    ) < 2 * res.source.fs_hz / res.source.n_samples + 0.005 * f6205.get(key)
    if fault in ("inner", "ball"):
        assert ev.sidebands_confirmed


def test_noise_alone_at_most_one_false_alarm_in_20(b6205):
    alarms = 0
    for seed in range(20):
        res = analyze(Recording(noise(FS, 1.0, 100 + seed), FS, "m/s^2"), b6205, rpm=RPM)
        alarms += res.fault != "none"
    assert alarms <= 1


def test_shaft_harmonic_is_not_a_bearing_fault(b6205):
    """The ADI ER-10K's BPFO sits 1.7 % above 3x shaft, inside the slip window: an impulse
    train at exactly 3x shaft is masked as a shaft harmonic, the true BPFO is found."""
    from bearingdiag.bearing.geometry import Bearing

    er10k = Bearing(n_elements=8, element_diameter_mm=7.9375, pitch_diameter_mm=33.5026)
    f = characteristic_frequencies(er10k, 1800)
    assert abs(f.bpfo_hz / (3 * 30.0) - 1) < 0.02  # inside the ±2 % slip window
    x = impulse_train(3 * 30.0, 20_000.0, 4.0, f_res=6000, jitter=0.0, snr_db=-5, seed=3)
    res = analyze(Recording(x, 20_000.0, "m/s^2"), er10k, rpm=1800)
    assert res.fault == "none"
    ev = res.family("outer")
    assert not ev.detected and abs(ev.found_hz - 90.0) > 1.0  # the 90 Hz line was skipped
    # the genuine BPFO, 1.7 % away, is found
    x = impulse_train(f.bpfo_hz, 20_000.0, 4.0, f_res=6000, snr_db=-5, seed=3)
    assert analyze(Recording(x, 20_000.0, "m/s^2"), er10k, rpm=1800).fault == "outer"


def test_analysis_yaml_documents_the_detection_defaults():
    """configs/analysis.yaml mirrors DetectionConfig for users; keep the two in step."""
    import dataclasses

    import yaml
    from conftest import REPO_ROOT

    doc = yaml.safe_load((REPO_ROOT / "configs" / "analysis.yaml").read_text())["detection"]
    assert doc == dataclasses.asdict(detect.DetectionConfig())


def test_impulsiveness_gate_rejects_white_noise(b6205):
    """On Gaussian noise the kurtogram band must not count as impulsive (physics.md §4.3:
    the kurtogram of noise stays small); an impulse train's band must."""
    zs = []
    for seed in range(10):
        res = analyze(Recording(noise(FS, 2.0, 300 + seed), FS, "m/s^2"), b6205, rpm=RPM)
        zs.append(res.band.candidates[0].impulsive_z)
    assert max(zs) < 3.0, zs
    x = impulse_train(107.36, FS, 2.0, snr_db=-10, seed=5)
    res = analyze(Recording(x, FS, "m/s^2"), b6205, rpm=RPM)
    assert res.band.candidates[0].impulsive_z > 3.0


# --------------------------------------------------------------------- joint family test
def _rayleigh_ses(rng, n_bins, res):
    """SES magnitudes of Gaussian band noise: Rayleigh with median 1."""
    return rng.rayleigh(1.0 / np.sqrt(2 * np.log(2)), n_bins)


def _joint(amp, res, f, fault="outer", f_mod=None):
    from bearingdiag.diagnose.joint import JointConfig, joint_test

    n = amp.size
    return joint_test(
        res,
        amp,
        fault=fault,
        f_hz=f,
        f_mod_hz=f_mod,
        tolerance=0.02,
        guard_bins=2,
        exclude=np.zeros(n, bool),
        shaft=np.zeros(n, bool),
        cfg=JointConfig(),
    )


def test_joint_null_holds_on_gaussian_noise():
    """Under the Gaussian null (Rayleigh SES bins) the family p-value is not anti-conservative:
    at most its nominal share of noise records falls below 0.05 (Antoni & Borghesani 2019:
    the SES of Gaussian noise is the null every indicator is calibrated on)."""
    rng = np.random.default_rng(11)
    res = 0.5
    ps = np.array([_joint(_rayleigh_ses(rng, 2400, res), res, 107.0).p_value for _ in range(300)])
    assert np.mean(ps < 0.05) <= 0.05 + 2 * np.sqrt(0.05 * 0.95 / 300)
    assert np.mean(ps < 0.5) > 0.05  # and it is not a test that never fires


def test_joint_pools_lines_too_weak_for_the_per_line_rule():
    """Four harmonics each 10.5 dB over the floor (the per-line Rayleigh threshold ~12 dB)
    are found by the harmonic sum; one line of 30 dB alone is not a family."""
    rng = np.random.default_rng(5)
    res, f = 0.5, 107.0
    amp = _rayleigh_ses(rng, 2400, res)
    for k in range(1, 5):
        amp[round(k * f / res)] = 10 ** (10.5 / 20)
    j = _joint(amp, res, f)
    assert j.p_value < 1e-5 and j.passes(1e-4, 0.01)
    assert detect.rayleigh_threshold(9, 1e-4) > 10 ** (10.5 / 20)  # each line fails alone
    amp = _rayleigh_ses(rng, 2400, res)
    amp[round(f / res)] = 10 ** (30 / 20)
    j = _joint(amp, res, f)
    assert j.p_value < 1e-10 and not j.passes(1e-4, 0.01)  # confirmed by nothing else


def test_machine_hints_from_shaft_orders():
    """A dominant 1x line is an imbalance hint, a strong 2x a misalignment hint, noise gives
    none (classical shaft-order rules, Randall 2011 §1.3)."""
    from bearingdiag.diagnose.machine import machine_hints

    fs, fsh = 20_000.0, 29.5
    t = np.arange(int(fs * 4)) / fs
    rng = np.random.default_rng(2)
    nz = 0.05 * rng.standard_normal(t.size)
    imb = np.sin(2 * np.pi * fsh * t) * (2 * np.pi * fsh) + nz * 50
    kinds = {h.kind for h in machine_hints(imb, fs, fsh)}
    assert "imbalance" in kinds and "misalignment" not in kinds
    mis = imb + 1.2 * (2 * np.pi * 2 * fsh) * np.sin(2 * np.pi * 2 * fsh * t)
    assert "misalignment" in {h.kind for h in machine_hints(mis, fs, fsh)}
    assert machine_hints(nz, fs, fsh) == ()


def test_discrete_lines_removed_continuous_spectrum_kept():
    """remove_discrete_lines: a bin of a continuous (Gaussian) spectrum is taken for a line
    with probability line_p (×3 with its two neighbours); a sinusoid's bins always are."""
    from bearingdiag.diagnose.bands import remove_discrete_lines

    rng = np.random.default_rng(3)
    fs, n = 20_000.0, 40_000
    t = np.arange(n) / fs
    x = rng.standard_normal(n)
    spec = np.fft.rfft(x)
    removed = np.mean(remove_discrete_lines(spec, 0.01) == 0)
    assert 0.01 < removed < 0.045  # 3 × 1 % expected, minus overlaps
    tone = np.fft.rfft(x + 0.5 * np.sin(2 * np.pi * 3141.5 * t))
    out = remove_discrete_lines(tone, 0.01)
    k = round(3141.5 * n / fs)
    assert np.all(out[k - 1 : k + 2] == 0)
    assert remove_discrete_lines(spec, 0.0) is spec


def test_deterministic_comb_leaves_the_random_part_an_impact_comb_stays():
    """The SES comb of discrete lines 120 Hz apart (a deterministic signal) is gone from the
    random part; the comb of random-carrier bursts at 120 Hz (a defect's impacts with random
    slip) stays (Antoni & Randall 2002; methods.md §4)."""
    from bearingdiag.diagnose.bands import remove_discrete_lines
    from bearingdiag.dsp.envelope import ses_from_rfft

    rng = np.random.default_rng(7)
    fs, n, f0 = 20_000.0, 40_000, 120.0
    t = np.arange(n) / fs
    noise_ = rng.standard_normal(n)
    lines = sum(np.cos(2 * np.pi * (4000 + k * f0) * t + rng.uniform(0, 6.3)) for k in range(8))
    bursts = np.zeros(n)
    for t0 in np.arange(0.002, n / fs - 0.01, 1 / f0):
        t_hit = t0 + rng.normal(0, 0.01 / f0)  # 1 % random slip
        i = int(t_hit * fs)
        m = np.arange(60)
        phase = rng.uniform(0, 6.3)
        bursts[i : i + 60] += np.exp(-m / 12) * np.cos(2 * np.pi * 4400 * m / fs + phase)

    def comb(sig):
        full = ses_from_rfft(np.fft.rfft(sig), n, fs, (3500, 5500))
        rnd = ses_from_rfft(remove_discrete_lines(np.fft.rfft(sig), 0.01), n, fs, (3500, 5500))
        out = []
        for s in (full, rnd):
            k = round(f0 / s.resolution_hz)
            out.append(s.amplitude[k] / np.median(s.amplitude[k - 60 : k + 60]))
        return out

    det_full, det_rnd = comb(0.3 * noise_ + lines)
    imp_full, imp_rnd = comb(0.3 * noise_ + 3 * bursts)
    assert det_full > 20 and det_rnd < 0.2 * det_full
    assert imp_full > 20 and imp_rnd > 0.5 * imp_full


def test_joint_more_of_the_familys_own_lines_is_not_less_evidence():
    """An inner-race series modulated by the shaft (lines k·BPFI ± m·f_s; physics.md §4.6) in
    Gaussian band noise. Adding the ±2 and ±3 sidebands the same modulation makes cannot weaken
    the family's evidence: the floor of each line must be the noise (Rayleigh, β = 2), not the
    family's own sidebands, which would fatten the fitted law's tail and shrink the lines it
    normalises (the floor keeps them out, as a CFAR detector's guard cells do)."""
    res, f, fs_hz = 1.0, 97.06, 10.0
    for seed in (3, 4, 5):
        rng = np.random.default_rng(seed)
        base = _rayleigh_ses(rng, 1000, res)
        p = {}
        for m_max in (1, 3):
            amp = base.copy()
            for k in range(1, 5):
                for m in range(-m_max, m_max + 1):
                    amp[round((k * f + m * fs_hz) / res)] = 10 ** (14 / 20)
            p[m_max] = _joint(amp, res, f, fault="inner", f_mod=fs_hz).log10_p
        assert p[3] <= p[1] + 1.0, p  # within a factor 10
        assert p[1] < -8


def _mirror_joint(amp, res, f, fault, f_mod, shaft_hz):
    from bearingdiag.diagnose.joint import JointConfig, joint_test

    n = amp.size
    return joint_test(
        res, amp, fault=fault, f_hz=f, f_mod_hz=f_mod, tolerance=0.02, guard_bins=2,
        exclude=np.zeros(n, bool), shaft=np.zeros(n, bool), cfg=JointConfig(), shaft_hz=shaft_hz,
    )  # fmt: skip


def test_mirror_partner_that_is_the_familys_own_sideband_does_not_mask():
    """A line 1.8 Hz below the 7th shaft harmonic (70 Hz) whose mirror image (71.8 Hz) holds
    power is the shaft's modulation (methods.md §6, mirror test) — unless the mirror image is
    one of the family's own lines: a ball defect at 2·BSF = 68.17 Hz with its +FTF sideband
    there (FTF 3.66 Hz). The outer-race family (no sidebands) reading the same spectrum still
    masks it."""
    rng = np.random.default_rng(8)
    res, bdf, shaft = 0.5, 68.17, 10.0
    ftf = 2 * 7 * shaft - 2 * bdf  # the +FTF sideband sits on the mirror image, 71.83 Hz
    amp = _rayleigh_ses(rng, 2000, res)
    for k in range(1, 5):
        for m in (-1, 0, 1):
            amp[round((k * bdf + m * ftf) / res)] = 10 ** (20 / 20)
    ball = _mirror_joint(amp, res, bdf, "ball", ftf, shaft)
    h1 = next(ln for ln in ball.lines if ln.multiple == 1.0 and ln.order == 0)
    assert not h1.masked
    outer = _mirror_joint(amp, res, bdf, "outer", None, shaft)
    assert next(ln for ln in outer.lines if ln.multiple == 1.0).masked


def test_inner_series_beyond_what_cage_slip_moves_bpfi_is_not_the_inner_race():
    """A cage lag s moves BPFO by −s but BPFI by only s·FTF/(f_s − FTF) (physics.md §2.6): with
    the ±2 % slip of Randall & Antoni (2011, §2.1), BPFI moves ≤ 1.3 % (CWRU 6205 geometry).
    The same inner-race comb (harmonics and ±f_s sidebands) found 0.5 % above BPFI is the inner
    race's; found 2.2 % above it, inside the ±2 % ± 2 bins search window, it needs a slip no
    rolling element has — where the record fixed the speed (a shaft comb, 0.1 %); at a speed
    the record did not confirm, a given rpm's own error moves every family alike and the
    family keeps its full window."""
    res, f_s, bpfi, ftf = 0.25, 29.95, 162.19, 11.93
    spec = detect.FamilySpec("inner", bpfi, f_s, ftf / (f_s - ftf))
    cfg = detect.DetectionConfig()
    got = {}
    for dev, refined in ((0.005, True), (0.022, True), (0.022, False)):
        amp = _rayleigh_ses(np.random.default_rng(2), 8000, res)
        for k in range(1, 5):
            for m in (-1, 0, 1):
                amp[round((k * bpfi * (1 + dev) + m * f_s) / res)] = 10 ** (18 / 20)
        view = detect.SESView(np.arange(amp.size) * res, amp, res)
        got[dev, refined] = detect.evaluate_family(
            view, spec, other_windows=np.zeros(amp.size, bool), shaft_hz=f_s,
            shaft_unc_hz=(0.001 if refined else 0.003) * f_s, p_fa=1e-4, band_method="test",
            cfg=cfg, speed_refined=refined,
        )  # fmt: skip
    assert got[0.005, True].detected
    assert got[0.022, True].p_value < 1e-10 and not got[0.022, True].detected
    assert any("cage slip" in n for n in got[0.022, True].notes)
    assert got[0.022, False].detected


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_floor_median_is_numpys_median(dtype):
    """The floor's fast median (detect._median, issue 16) is the sample median np.median
    defines: the middle order statistic, or the mean of the two middle ones for an even count,
    in the array's own precision; NaN when any value is NaN. Odd and even lengths 1–400, with
    ties (values rounded to a coarse grid) and without."""
    rng = np.random.default_rng(20261217)
    for n in range(1, 401):
        x = rng.exponential(1.0, n).astype(dtype)
        for vals in (x, np.round(x * 4) / 4):  # continuous, and many ties
            vals = vals.astype(dtype)
            assert detect._median(vals) == float(np.median(vals)), (n, dtype)
        with_nan = x.copy()
        with_nan[rng.integers(n)] = np.nan
        assert math.isnan(detect._median(with_nan)), (n, dtype)
        assert math.isnan(float(np.median(with_nan)))
