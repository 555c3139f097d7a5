"""The single-precision kurtogram map and its winner (dsp/kurtogram_select.py) against the
double-precision fast kurtogram (issue 16: the band chosen must not change)."""

from __future__ import annotations

import numpy as np
import pytest
from test_dsp_kurtogram import FS, impulses_through_resonance

from bearingdiag.dsp import kurtogram as K
from bearingdiag.dsp.kurtogram import fast_kurtogram
from bearingdiag.dsp.kurtogram_select import kurtogram_select


def _above(f_lo: float):
    """The analysis' rule (diagnose/bands.py): at least half of the cell above f_lo, no edge
    cell."""

    def eligible(lv: float, i: int, nb: int) -> bool:
        bw = FS / 2 / nb
        if nb > 1 and i in (0, nb - 1):
            return False
        return min((i + 1) * bw, FS / 2) - max(i * bw, f_lo) >= 0.5 * bw

    return eligible


def _double_choice(kg, eligible):
    best = None
    for lv in kg.levels:
        row = kg.level_row(float(lv))
        for i, k in enumerate(row):
            if eligible(float(lv), i, row.size) and (best is None or k > best[2]):
                best = (float(lv), i, float(k))
    return best


@pytest.mark.parametrize("seed", [0, 1])
def test_single_map_within_float32_error_and_same_choice(seed):
    # 2^17 samples: the tree is computed in single precision (2^14 <= n <= 2^20)
    x = impulses_through_resonance(2**17, seed=seed, sigma=2.0)
    elig = _above(2400.0)
    kg, best = kurtogram_select(x, FS, 5, eligible=elig)
    ref = fast_kurtogram(x, FS, 5)
    # the single-precision map: float32 rounding (~1e-7 relative), far below any physical
    # difference between bands (a Gaussian cell's K has a null sigma of ~1e-2 here)
    np.testing.assert_allclose(kg.kwav, ref.kwav, rtol=1e-5, atol=1e-5)
    assert not np.array_equal(kg.kwav, ref.kwav)  # it really was single precision
    lv, i, k = best
    lv_r, i_r, k_r = _double_choice(ref, elig)
    assert (lv, i) == (lv_r, i_r)
    # the single-precision K (session 21: no longer recomputed in double): float32 rounding
    assert k == pytest.approx(k_r, rel=1e-5, abs=0) and k != k_r
    assert kg.best_level == ref.best_level and kg.best_fc_hz == ref.best_fc_hz
    assert kg.best_kurtosis == pytest.approx(ref.best_kurtosis, rel=1e-5, abs=0)
    # physics: the impacts ring the 12 kHz resonance, and the chosen band holds it
    bw = FS / 2 / round(2.0**lv)
    assert i * bw <= 12000.0 <= (i + 1) * bw


@pytest.mark.parametrize("cut_hz", [6000.0, 15000.0])
def test_single_map_of_a_band_limited_record_follows_the_double_one_in_every_cell(cut_hz):
    """A record band-limited above ``cut_hz`` (as the raw kurtogram's input is, above its
    floor): the cells below hold only the filters' leakage, down to ~1e-16 of the power on
    the deepest levels, where the float32 rounding of the samples (~1e-14 of it) is of the
    same order. Their single-precision K still follows the double map's (within 2e-3 of
    |K| + 2; the filters' leakage dominates), and every cell above the cut within float32
    error."""
    import scipy.fft as sfft

    x = impulses_through_resonance(2**17, seed=5, sigma=0.5)
    spec = sfft.rfft(x)
    spec[: round(cut_hz * x.size / FS)] = 0.0
    xb = sfft.irfft(spec, n=x.size)
    kg, best = kurtogram_select(xb, FS, 5, eligible=_above(cut_hz))
    ref = fast_kurtogram(xb, FS, 5)
    err = np.abs(kg.kwav - ref.kwav) / (np.abs(ref.kwav) + 2.0)
    assert err.max() < 2e-3
    above = ref.freq_hz > cut_hz + 1000.0
    assert err[:, above].max() < 1e-4
    assert best[:2] == _double_choice(ref, _above(cut_hz))[:2]


def test_single_precision_spectrum_is_the_rounded_double_one():
    """_full_from_half in complex64 gives the complex128 spectrum's astype, bit for bit (the
    tree's input, built without the double copy beside it)."""
    rng = np.random.default_rng(2)
    for n in (259200, 64801):
        half = np.fft.rfft(rng.standard_normal(n))[None, :]
        ref = K._full_from_half(half, n).astype(np.complex64)
        assert np.array_equal(K._full_from_half(half, n, np.complex64), ref)


def test_small_tree_in_double_and_no_eligible_cell():
    x = impulses_through_resonance(2**14, seed=0)
    elig = _above(2400.0)
    kg, best = kurtogram_select(x, FS, 4, eligible=elig)
    ref = fast_kurtogram(x, FS, 4)
    np.testing.assert_array_equal(kg.kwav, ref.kwav)  # below 2^14 samples: double
    assert best == _double_choice(ref, elig)
    assert kurtogram_select(x, FS, 4, eligible=lambda lv, i, nb: False)[1] is None


@pytest.mark.parametrize("n", [259200, 64800, 42240])
@pytest.mark.parametrize("dtype", [np.complex64, np.complex128])
def test_level_responses_are_the_responses_on_each_levels_bins(n, dtype):
    """_LevelFilters derives level k + 1's filter responses from level k's every other bin;
    they are the responses on that level's bins (_Responses.get), the same numbers."""
    resp = K._responses(n)
    lf = K._LevelFilters(resp, dtype)
    for kind, names, scale in (("binary", ("h", "g"), 0.5), ("ternary", ("h1", "h2", "h3"), 1 / 3)):
        for k in range(6):
            if n % 2**k or (n // 2**k) % 3:
                break
            got = lf.get(kind, k)
            for b, name in enumerate(names):
                ref = resp.get(name, k, scale, out=np.empty(n // 2**k, dtype=dtype))
                assert np.array_equal(got[b], ref), (kind, k, name)


def test_inverse_transforms_by_halves_are_the_even_and_odd_samples():
    """_by_halves (decimation in frequency): the inverse transforms of its rows 2i and 2i + 1
    are the even and the odd samples, ×2, of row i's inverse transform; in place too."""
    from bearingdiag.dsp import _kurtogram_tree as T

    rng = np.random.default_rng(3)
    rows = (rng.standard_normal((3, 8640)) + 1j * rng.standard_normal((3, 8640))).astype(
        np.complex64
    )
    ref = np.fft.ifft(rows.astype(np.complex128), axis=-1)
    for out in (None, rows.copy()):
        got = np.fft.ifft(T._by_halves(rows, out=out).astype(np.complex128), axis=-1)
        for i in range(3):
            scale = np.abs(ref[i]).max()
            np.testing.assert_allclose(got[2 * i], 2 * ref[i, 0::2], atol=1e-6 * scale)
            np.testing.assert_allclose(got[2 * i + 1], 2 * ref[i, 1::2], atol=1e-6 * scale)


def test_level_zero_by_halves_gives_the_direct_kurtosis(monkeypatch):
    """The single tree's level 0 (its binary split's 2 nodes, its ternary split's 3) taken by
    halves gives every cell's K within float32 rounding of the direct transforms' (the same
    samples in another order, the same first ones dropped), and the same winner; a cell with
    no power (below the floor) stays 0."""
    from bearingdiag.dsp import _kurtogram_tree as T

    x = impulses_through_resonance(2**17, seed=4, sigma=1.0)
    x[:: 2**14] += 30.0  # impacts among the first samples a node drops weigh on K
    halves = K._kurtogram(x, FS, 5, None, "kurt2", 1, single=True)
    monkeypatch.setattr(T, "_HALVES_BELOW", 0)
    direct = K._kurtogram(x, FS, 5, None, "kurt2", 1, single=True)
    np.testing.assert_allclose(halves.kwav[:3], direct.kwav[:3], rtol=2e-6, atol=2e-6)
    assert not np.array_equal(halves.kwav[1:3], direct.kwav[1:3])  # it did go by halves
    np.testing.assert_array_equal(halves.kwav[3:] == 0, direct.kwav[3:] == 0)
    assert (halves.best_level, halves.best_fc_hz) == (direct.best_level, direct.best_fc_hz)
    for opt in ("kurt2", "kurt1"):  # a node with no power: 0 by halves as directly
        z = np.zeros((2, 4096), dtype=np.complex64)
        assert np.array_equal(T._kurt_halves(z[0:1], z[1:2], opt, 1e-20), [0.0])
