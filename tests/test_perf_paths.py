"""The fast paths of issue 16 give the reference values.

Each shortcut taken for speed (a cached window, a lean quantile, a 1-D running median) is
checked against the plain numpy/scipy computation it replaces, on fixed inputs.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.ndimage import median_filter

from bearingdiag.diagnose.joint import _median_q90, weibull_floor
from bearingdiag.dsp._windows import hann
from bearingdiag.dsp.speed_frames import _frame_prominence


@pytest.mark.parametrize("n", [1, 2, 7, 782, 500_000])
def test_cached_hann_is_numpys_window_and_read_only(n):
    assert np.array_equal(hann(n), np.hanning(n))
    assert np.array_equal(hann(n, periodic=True), np.hanning(n + 1)[:-1])
    assert hann(n) is hann(n)  # built once
    with pytest.raises(ValueError):
        hann(n)[0] = 1.0


def test_lean_quantiles_equal_numpys_on_every_size_and_with_ties():
    rng = np.random.default_rng(7)
    for trial in range(3000):
        n = int(rng.integers(8, 2000))
        v = rng.weibull(1.3, n) * 10.0 ** rng.uniform(-8, 8)
        if trial % 3 == 1:
            v = np.round(v / v.max(), 2) + 0.01  # many ties
        elif trial % 3 == 2:
            v = rng.integers(1, 4, n).astype(float)
        m, q = np.quantile(v, [0.5, 0.9])
        assert _median_q90(v) == (m, q)


def test_weibull_floor_of_rayleigh_noise_has_shape_two():
    # |complex Gaussian| is Rayleigh: a Weibull law of shape 2 (the cap), scale σ√2
    rng = np.random.default_rng(3)
    a = np.abs(rng.standard_normal(20_000) + 1j * rng.standard_normal(20_000))
    lam, beta = weibull_floor(a)
    assert beta == pytest.approx(2.0, abs=0.1)
    assert lam == pytest.approx(np.sqrt(2.0), rel=0.03)


def test_frame_prominence_equals_the_two_dimensional_running_median():
    rng = np.random.default_rng(5)
    fs, nper, n_fr = 1562.5, 781, 20
    t = np.arange(nper * n_fr) / fs
    x = np.sin(2 * np.pi * 29.95 * t) + 0.3 * rng.standard_normal(t.size)
    pk, df = _frame_prominence(x, fs, nper, n_fr)
    fr = x.reshape(n_fr, nper)
    fr = (fr - fr.mean(axis=1, keepdims=True)) * np.hanning(nper + 1)[:-1]
    mag = np.abs(np.fft.rfft(fr, axis=1)).T
    lvl = 20 * np.log10(mag + 1e-12 * (float(mag.max()) + 1e-300))
    prom = lvl - median_filter(lvl, size=(31, 1), mode="nearest")
    ref = np.maximum(prom, np.maximum(np.roll(prom, 1, axis=0), np.roll(prom, -1, axis=0)))
    assert df == fs / nper
    # the same median samples; the spectra agree to rounding (numpy vs scipy FFT)
    np.testing.assert_allclose(pk, ref, rtol=0, atol=1e-9)


@pytest.mark.parametrize("m", [485_100, 400_950, 190_080, 2_310, 500_000, 4_096])
def test_half_length_real_ffts_equal_scipys(m):
    from scipy import fft as sfft

    from bearingdiag.dsp._fft import irfft_head, rfft_head

    rng = np.random.default_rng(m)
    x = rng.standard_normal(m)
    ref = sfft.rfft(x)
    for keep in (1, 2, 777, m // 2 + 1):
        got = rfft_head(x, keep)
        assert got.shape == (keep,)
        np.testing.assert_allclose(got, ref[:keep], rtol=0, atol=1e-13 * np.abs(ref).max())
    k = m // 50
    spec = np.zeros_like(ref)
    spec[:k] = ref[:k]
    back = sfft.irfft(spec, n=m)
    tol = 1e-13 * np.abs(back).max()
    np.testing.assert_allclose(irfft_head(ref[:k], m), back, rtol=0, atol=tol)


@pytest.mark.parametrize("dtype", [np.complex64, np.complex128])
@pytest.mark.parametrize("shape", [(1, 259_200), (3, 86_400), (32, 8_100), (5, 7)])
def test_kurtogram_rows_inverse_ffts_equal_scipys_in_their_precision(shape, dtype):
    """The trees' inverse FFTs by numpy (dsp/_fft.py: a plan cache of their own) are scipy's
    transform: the same pocketfft code, so the same values (to the last bit on the builds
    measured; here to the precision's rounding), and single precision stays single."""
    from scipy import fft as sfft

    from bearingdiag.dsp._fft import ifft_rows

    rng = np.random.default_rng(shape[1])
    a = (rng.standard_normal(shape) + 1j * rng.standard_normal(shape)).astype(dtype)
    ref = sfft.ifft(a, axis=-1)
    got = ifft_rows(a.copy(), 1, overwrite=True)
    assert got.dtype == ref.dtype == dtype
    eps = np.finfo(dtype).eps
    np.testing.assert_allclose(got, ref, rtol=0, atol=8 * eps * np.abs(ref).max())
    multi = ifft_rows(a, 2)  # more threads: scipy's own workers
    np.testing.assert_allclose(multi, ref, rtol=0, atol=8 * eps * np.abs(ref).max())


def test_speed_comb_from_the_record_spectrum_equals_its_own_fft():
    """The Hann spectrum from the shared rfft gives the same speed estimate (a 1797 rpm
    shaft comb with harmonics in noise): the same bins to rounding, so the same grid winner
    and the same interpolated speed to 1e-9 rpm."""
    from scipy import fft as sfft

    from bearingdiag.dsp.speed_comb import _hann_spectrum, estimate_shaft_speed

    rng = np.random.default_rng(11)
    fs, f0 = 20_000.0, 1797 / 60
    t = np.arange(200_000) / fs
    x = sum(np.sin(2 * np.pi * h * f0 * t + h) / h for h in range(1, 6))
    x = x + 0.5 * rng.standard_normal(t.size)
    x -= x.mean()
    spec = sfft.rfft(x)
    ref = sfft.rfft(x * np.hanning(x.size + 1)[:-1])[:3001]
    got = _hann_spectrum(x, x.size, 3000, spec)
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12 * np.abs(ref).max())
    a = estimate_shaft_speed(x, fs, rpm_nominal=1800)
    b = estimate_shaft_speed(x, fs, rpm_nominal=1800, spectrum=spec)
    assert a.rpm == pytest.approx(1797, abs=0.2)
    assert b.rpm == pytest.approx(a.rpm, abs=1e-9)
    assert b.confidence == a.confidence and b.harmonics_used == a.harmonics_used


def test_record_only_stages_on_a_second_thread_give_the_inline_result(monkeypatch):
    """Indicators, ISO zone and envelope trend bands computed alongside the speed and band
    stages, the pre-whitened bands alongside the raw ones and the plots' band-passed signal
    alongside the severity (pipeline._Side, a diagnose._threads.SideThread), give the very
    result of computing them in turn, as a pool worker does (an SKF 6205 inner-race fault
    simulated by tests/synth.py)."""
    from synth import impulse_train

    from bearingdiag.bearing.geometry import load_bearing
    from bearingdiag.bearing.kinematics import characteristic_frequencies
    from bearingdiag.diagnose import pipeline
    from bearingdiag.io.recording import Recording

    b = load_bearing("skf-6205")
    f = characteristic_frequencies(b, 1797)
    x = impulse_train(f.bpfi_hz, 20_000.0, 2.0, f_mod=f.shaft_hz, snr_db=-5, seed=4)
    rec = Recording(x, 20_000.0, "m/s^2")
    sides = []
    real_init = pipeline._Side.__init__

    def init(self, *a):
        real_init(self, *a)
        sides.append(self._thread is not None or self._future is not None)

    monkeypatch.setattr(pipeline._Side, "__init__", init)
    res_t = pipeline.analyze(rec, b, rpm=1797)
    with pipeline.inline_side_stages():  # as a serial batch runs it
        res_i = pipeline.analyze(rec, b, rpm=1797)
    # the main thread's analysis took the second thread ten times (the indicators, the
    # spectrum of the plots' band-passed signal, the ISO zone, the speed's drift search, the
    # four side bands, each queued there and run by the first free thread, the widest trend
    # bands and that signal), the serial batch's none (its drift search and side bands are
    # no pieces: they run in turn)
    assert sides == [True] * 10 + [False] * 5
    np.testing.assert_array_equal(res_t.artifacts.filtered, res_i.artifacts.filtered)
    assert res_t.artifacts.filtered_band_hz == res_i.artifacts.filtered_band_hz
    threaded, inline = res_t.to_dict(), res_i.to_dict()
    threaded.pop("timings_s", None), inline.pop("timings_s", None)
    assert threaded["diagnosis"]["fault"] == "inner"
    assert threaded == inline


def test_an_error_on_the_second_thread_is_raised_by_analyze(monkeypatch):
    from bearingdiag.diagnose import assemble, pipeline
    from bearingdiag.io.recording import Recording

    def broken(*args, **kwargs):
        raise RuntimeError("side stage failed")

    monkeypatch.setattr(assemble, "side_stages", broken)
    rng = np.random.default_rng(2)
    rec = Recording(rng.standard_normal(40_000), 20_000.0, "m/s^2")
    with pytest.raises(RuntimeError, match="side stage failed"):
        pipeline.analyze(rec, "skf-6205", rpm=1797)


def test_an_error_in_the_side_bands_thread_is_raised_by_analyze(monkeypatch):
    from bearingdiag.diagnose import bands, pipeline
    from bearingdiag.io.recording import Recording

    def broken(*args, **kwargs):
        raise RuntimeError("side bands failed")

    monkeypatch.setattr(bands, "_side_band", broken)
    rng = np.random.default_rng(2)
    rec = Recording(rng.standard_normal(40_000), 20_000.0, "m/s^2")
    with pytest.raises(RuntimeError, match="side bands failed"):
        pipeline.analyze(rec, "skf-6205", rpm=1797)


def test_the_half_length_real_fft_in_single_precision_equals_scipys():
    """dsp/_fft.py's rfft_head / irfft_head on float32 samples (complex64 bins): the same bins
    and samples as scipy's real transforms in double, to single-precision rounding (a length
    with factors 7 and 11, taken by the half-length complex FFT, and an odd one)."""
    import scipy.fft as sfft

    from bearingdiag.dsp._fft import irfft_head, rfft_head

    rng = np.random.default_rng(3)
    for m in (400_950, 95_040, 177_147):
        x = rng.standard_normal(m)
        ref = sfft.rfft(x)[:2000]
        got = rfft_head(x.astype(np.float32), 2000)
        assert got.dtype == np.complex64
        assert np.max(np.abs(got - ref)) < 1e-6 * np.max(np.abs(ref))
        spec = np.zeros(m // 2 + 1, dtype=complex)
        spec[:2000] = ref
        back = irfft_head(ref.astype(np.complex64), m)
        assert back.dtype == np.float32
        want = sfft.irfft(spec, n=m)
        assert np.max(np.abs(back - want)) < 1e-6 * np.max(np.abs(want))


def test_the_trend_bands_in_single_precision_equal_the_double_precision_ones():
    """The severity's envelope trend bands are computed in single precision (issue 16): their
    values equal the same method in double (the band's analytic signal at ~2x its bandwidth,
    |x_a|, ideal low-pass) to 1e-5 relative, far below any trend a user reads."""
    import math

    import scipy.fft as sfft
    from synth import impulse_train

    from bearingdiag.diagnose.severity.content import envelope_trend_bands
    from bearingdiag.sim.params import GRAVITY_M_S2

    fs = 50_000.0
    x = impulse_train(160.0, fs, 4.0, f_mod=30.0, snr_db=-5, seed=2)
    bands = {"ENV3": (500.0, 10_000.0), "ENV4": (5_000.0, 40_000.0)}
    got = envelope_trend_bands(x, fs, bands)
    n = x.size
    spec = sfft.rfft(x - x.mean())
    for eb, (lo, hi) in zip(got.bands, bands.values(), strict=True):
        top = min(hi, fs / 2)
        k1, k2 = math.ceil(lo * n / fs), min(n // 2, math.floor(top * n / fs))
        nb = k2 - k1 + 1
        m = min(sfft.next_fast_len(2 * nb + 4), n)
        full = np.zeros(m, dtype=complex)
        full[:nb] = 2 * spec[k1 : k2 + 1]
        env = np.abs(sfft.ifft(full)) * (m / n) / GRAVITY_M_S2
        es = sfft.rfft(env - env.mean())
        es[np.arange(es.size) * (fs / n) > eb.envelope_lowpass_hz] = 0.0
        env_f = sfft.irfft(es, m) + env.mean()
        assert math.isclose(eb.rms_g, float(np.sqrt(np.mean(env_f**2))), rel_tol=1e-5)
        assert math.isclose(eb.pk_pk_g, float(env_f.max() - env_f.min()), rel_tol=1e-5)


def test_the_drift_envelope_at_its_lowest_alias_free_rate_is_the_full_rate_one():
    """squared_envelope_lowrate forms the band signal at nb + L samples for the L lags of its
    squared envelope it keeps (no lag kept aliases there), not 2·nb: the low-passed squared
    envelope equals the one from the band signal at twice its bandwidth, to single-precision
    rounding (dsp/envelope.py's n_lags)."""
    import scipy.fft as sfft

    from bearingdiag.dsp.envelope import _analytic_band_from_rfft
    from bearingdiag.dsp.speed_drift import squared_envelope_lowrate

    rng = np.random.default_rng(5)
    fs, n = 50_000.0, 2**17
    x = rng.standard_normal(n)
    band, f_keep = (2_400.0, 22_500.0), 450.0
    e, fs_e = squared_envelope_lowrate(x, fs, band, f_keep)
    spec = sfft.rfft(x)
    z, fs_z, _ = _analytic_band_from_rfft(spec, n, fs, band, True)  # 2·nb, double
    full = np.abs(z) ** 2
    m = e.size
    ref = sfft.irfft(sfft.rfft(full - full.mean())[: m // 2 + 1], m) * (m / full.size)
    assert fs_e == fs_z * m / full.size
    assert np.max(np.abs(e - ref)) < 1e-5 * np.max(np.abs(ref))
