"""The inner race's ±f_s sidebands confirm its series where they are non-integer orders
(issue 14; docs/methods.md §6, "Not one line, not sidebands alone").

A defect on the inner race turns with the shaft through the load zone: its impacts are
amplitude-modulated at f_s by the Stribeck load distribution q(θ) = (1 − (1 − cos θ)/2ε)^1.5
(Randall & Antoni 2011, MSSP 25, §2.1), so the squared envelope spectrum (SES) holds the lines
k·BPFI + m·f_s with amplitudes ∝ the Fourier coefficients Q_m of q² — a narrow load zone
(ε = 0.3, impacts over ±66° only) puts as much power into m = ±1 as into m = 0. Cumulative slip
jitter σ (Antoni & Randall 2003) spreads harmonic k over a width ∝ k²σ²·BPFI, so in a record of
T seconds the line's peak bin keeps ≈ 1/(1 + π k² σ² BPFI T) of its power: the harmonics above
the first sink into the floor long before the first harmonic's own sidebands do.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from bearingdiag.diagnose.config import AnalysisConfig
from bearingdiag.diagnose.detect import DetectionConfig, SESView, _shaft_mask
from bearingdiag.diagnose.joint import JointConfig, joint_test
from bearingdiag.diagnose.joint_shaft import resolved

RES = 0.1  # Hz: a 10 s record
N_BINS = 12_000  # SES up to 1200 Hz
CFG = DetectionConfig()
#: the level detect_families tests a family at: p_fa over four families × the default bands
#: (five since the targeted band, whose own level is lower still by its cell count)
P_LEVEL = CFG.p_fa / (4 * len(AnalysisConfig().bands))


def _loadzone_q2(eps: float = 0.3, m_max: int = 3) -> np.ndarray:
    """|Q_m| / Q_0 of the squared Stribeck load distribution, m = 0…m_max."""
    th = np.linspace(-np.pi, np.pi, 4096, endpoint=False)
    q = np.clip(1 - (1 - np.cos(th)) / (2 * eps), 0, None) ** 1.5
    c = np.abs(np.fft.rfft(q**2))[: m_max + 1]
    return c / c[0]


def _ses(lines: dict[float, float], seed: int) -> np.ndarray:
    """|Gaussian noise (unit Rayleigh scale) + lines| per bin: line amplitudes at their
    frequencies (Hz), on the nearest bin."""
    rng = np.random.default_rng(seed)
    z = (rng.normal(size=N_BINS) + 1j * rng.normal(size=N_BINS)) / math.sqrt(2)
    for f, a in lines.items():
        i = round(f / RES)
        if 0 < i < N_BINS:
            z[i] += a * np.exp(2j * np.pi * rng.random())
    return np.abs(z)


def _inner(
    f_s: float, bpfi: float, cfg: JointConfig, amp: np.ndarray, *, refined: bool = True,
    rel_unc: float = 0.001,
):  # fmt: skip
    """The inner family's joint test at shaft rate ``f_s``; by default with the speed the
    record's shaft comb fixed (``refined``, to 0.1 %, the pipeline's mask uncertainty then)."""
    view = SESView(np.arange(N_BINS) * RES, amp, RES)
    return joint_test(
        RES, amp, fault="inner", f_hz=bpfi, f_mod_hz=f_s, tolerance=CFG.tolerance,
        guard_bins=CFG.guard_bins, exclude=np.zeros(N_BINS, dtype=bool),
        shaft=_shaft_mask(view, f_s, rel_unc * f_s, CFG), cfg=cfg, shaft_hz=f_s,
        speed_refined=refined,
    )  # fmt: skip


def _inner_train_lines(f_s: float, bpfi: float, a1: float, sigma: float = 0.015):
    qm = _loadzone_q2()
    keep = [1 / (1 + math.pi * k * k * sigma**2 * bpfi * RES**-1) for k in range(1, 5)]
    return {
        k * bpfi + m * f_s: a1 * math.sqrt(keep[k - 1] / keep[0]) * qm[abs(m)]
        for k in range(1, 5)
        for m in range(-3, 4)
    }


def test_loadzone_inner_train_is_found_by_its_sidebands_where_the_harmonics_alone_fail():
    """SKF 6205 at 1770 rpm (BPFI = 5.415 f_s: its lines lie between the shaft harmonics), a
    narrow load zone and 2 % cumulative jitter, in 20 noise draws: the harmonics without the
    first reach p < 0.01 in fewer than half; the family's lines without the strongest, the
    first harmonics' ±f_s sidebands included, in nearly all. Every record holds the fault."""
    f_s = 29.5
    bpfi = 5.415 * f_s
    old = new = 0
    for seed in range(20):
        amp = _ses(_inner_train_lines(f_s, bpfi, a1=3.5, sigma=0.02), seed)
        jt = _inner(f_s, bpfi, JointConfig(), amp)
        # 1·BPFI = 5.415 f_s lies off the comb; 2·BPFI = 10.83 f_s within 2 % of 11 f_s
        conf = {ln.multiple for ln in jt.lines if ln.confirms}
        assert conf == {1.0}, conf
        new += jt.passes(P_LEVEL, 0.01)
        old += _inner(f_s, bpfi, JointConfig(sideband_confirm=False), amp).passes(P_LEVEL, 0.01)
    assert old <= 10 and new >= 17, (old, new)


def test_sideband_confirmation_on_noise_stays_near_its_level():
    """On 300 SES of Gaussian noise the confirmation (at p < 0.01, two readings with the
    Bonferroni factor 2) passes in about 1–2 % of them, with or without the sidebands (the
    fundamental is the one that maximises the whole sum, hence slightly above 1 %)."""
    f_s = 29.5
    bpfi = 5.415 * f_s
    n = sum(_inner(f_s, bpfi, JointConfig(), _ses({}, 1000 + s)).p_confirm < 0.01
            for s in range(300))  # fmt: skip
    assert n <= 9, n


@pytest.mark.parametrize("seed", range(6))
def test_one_discrete_line_near_bpfi_is_not_a_series(seed):
    """One strong line at BPFI with nothing else is significant but not a series: the sum
    without its strongest line fails."""
    f_s = 29.5
    bpfi = 5.415 * f_s
    jt = _inner(f_s, bpfi, JointConfig(), _ses({bpfi: 8.0}, seed))
    assert jt.p_value < P_LEVEL and not jt.passes(P_LEVEL, 0.01)


@pytest.mark.parametrize("seed", range(6))
def test_modulated_shaft_lines_near_bpfi_and_its_sidebands_are_not_a_series(seed):
    """A healthy machine at BPFI = 4.95 f_s (the ADI rig): shaft harmonics 4×, 5×, 6×, 10× with
    lower sidebands at −0.05 f_s (a modulation whose upper partner is weak) lie exactly where
    the inner family puts BPFI and BPFI ± f_s; nothing is at 2·BPFI = 9.9 f_s. Those lines are
    within the slip window of the shaft harmonics, so they are not shown to be non-integer
    orders and do not confirm: the confirmation is the harmonics' alone, as before."""
    f_s = 30.0
    bpfi = 4.95 * f_s
    lines = {}
    for n in (4, 5, 6, 10):
        lines[n * f_s] = 12.0
        lines[n * f_s - 0.05 * f_s] = 5.0  # the same modulation frequency at every harmonic
        lines[n * f_s + 0.05 * f_s] = 1.0  # its mirror at 1/25 of the power
    amp = _ses(lines, seed)
    jt = _inner(f_s, bpfi, JointConfig(), amp)
    assert not any(ln.confirms for ln in jt.lines)
    assert jt.p_confirm == jt.p_harmonics
    assert jt.p_value < P_LEVEL  # the lines are there and strong


#: the 32208 tapered-roller bearing's BPFI in shaft orders (catalog geometry, physics.md §2.1
#: at zero slip): 9.875, 1.3 % below the 10th shaft harmonic, inside its ±2 % slip window
BPFI_32208 = 9.8746


def _near_comb_inner(f_s: float, seed: int, a1: float, sigma: float = 0.02):
    bpfi = BPFI_32208 * f_s
    return bpfi, _ses(_inner_train_lines(f_s, bpfi, a1=a1, sigma=sigma), seed)


def test_near_comb_inner_train_counts_the_sidebands_the_resolution_separates():
    """An inner-race train whose BPFI lies inside the 10th shaft harmonic's slip window (the
    32208 at 1590 rpm, f_s = 26.5 Hz): every harmonic k·BPFI lies within 1.3 % of 10k·f_s, so
    the slip window never shows one of its sidebands to be a non-integer order. At 0.1 Hz bins
    the gap k·0.125 f_s = 3.3k Hz is 33k bins, far outside the shaft lines' mask (±1 bin ± n ×
    0.1 % of f_s), and the sidebands of harmonics 1 and 2 count: in 20 noise draws at a level
    where cumulative slip has sunk the harmonics above the first, the harmonics alone confirm
    the series in 5, the reading with the resolved sidebands in 15. Every record holds the
    fault."""
    f_s = 26.5
    old = new = 0
    for seed in range(20):
        bpfi, amp = _near_comb_inner(f_s, seed, a1=3.5)
        jt = _inner(f_s, bpfi, JointConfig(), amp)
        assert {ln.multiple for ln in jt.lines if ln.confirms} == {1.0, 2.0}
        new += jt.passes(P_LEVEL, 0.01)
        old += _inner(f_s, bpfi, JointConfig(sideband_confirm=False), amp).passes(P_LEVEL, 0.01)
    assert old <= 8 and new >= 13 and new >= old + 6, (old, new)


def test_a_near_comb_line_is_resolved_only_where_the_speed_is_fixed():
    """The 32208's BPFI lies 3.3 Hz below 10·f_s (f_s = 26.5 Hz) and its second harmonic 6.6 Hz
    below 20·f_s. With the speed fixed to 0.1 % (the shaft comb's refinement) the masks around
    those harmonics span ±0.37 and ±0.63 Hz, and both lines are resolved from the comb; with
    an rpm known to 1.5 % only they span ±4.1 and ±8.0 Hz, and neither is: no shaft line can be
    excluded there. (The pipeline's mask at an rpm the record did not confirm is 0.3 % wide,
    under which both would still read as resolved although a stated rpm can be off by more:
    so :func:`joint_test` counts them only with ``speed_refined``, the test at the end.)"""
    f_s = 26.5
    view = SESView(np.arange(N_BINS) * RES, np.ones(N_BINS), RES)
    for unc, want in ((0.001, True), (0.015, False)):
        mask = _shaft_mask(view, f_s, unc * f_s, CFG)
        for k in (1, 2):
            assert resolved(k * BPFI_32208 * f_s, RES, mask) is want, (unc, k)


def test_near_comb_one_line_is_rarely_a_series():
    """One strong line at the near-comb BPFI (10·f_s − 3.3 Hz, a shaft line's one-sided
    sideband, say) in 300 noise draws: the guards "without its strongest line" and the
    confirmation pass in 20 with the resolved sidebands counted, 12 with the harmonics alone
    (measured; between the shaft harmonics, at 5.415 f_s, 8 and 6). The sidebands' reading
    raises this rate by under 3 points; the family-wise level itself is the sum's (noise alone
    reaches it in none of the 300)."""
    f_s = 26.5
    bpfi = BPFI_32208 * f_s
    one = noise = 0
    for s in range(300):
        one += _inner(f_s, bpfi, JointConfig(), _ses({bpfi: 8.0}, 3000 + s)).passes(P_LEVEL, 0.01)
        noise += _inner(f_s, bpfi, JointConfig(), _ses({}, 2000 + s)).passes(P_LEVEL, 0.01)
    assert noise == 0 and one <= 24, (noise, one)


@pytest.mark.parametrize("seed", range(6))
def test_near_comb_modulated_shaft_comb_is_not_a_series(seed):
    """A healthy machine at the 32208's BPFI: shaft harmonics 9×, 10×, 11×, 20×, 21× modulated
    at a constant offset g = −0.125 f_s (their upper partners at 1/25 of the power, so the
    mirror test passes them) put lines exactly at BPFI and BPFI ± f_s. At 2·BPFI the series
    predicts 20·f_s + 2g, the modulation 20·f_s + g: a line there and none at 2·BPFI is the
    comb's pattern (:func:`~bearingdiag.diagnose.joint_shaft.offset_pattern`), so the
    resolution does not make the sidebands count, and the confirmation is the harmonics'
    alone, as before."""
    f_s = 26.5
    bpfi = BPFI_32208 * f_s
    g = bpfi - 10 * f_s
    lines = {}
    for n in (9, 10, 11, 20, 21):
        lines[n * f_s] = 12.0
        lines[n * f_s + g] = 5.0
        lines[n * f_s - g] = 1.0
    jt = _inner(f_s, bpfi, JointConfig(), _ses(lines, seed))
    assert jt.p_value < P_LEVEL  # the lines are there and strong
    assert not any(ln.confirms for ln in jt.lines)
    assert jt.p_confirm == jt.p_harmonics


def test_a_true_shaft_comb_at_an_unconfirmed_rpm_1_3_percent_off_is_not_resolved():
    """A healthy machine's shaft comb at 600 rpm (f_s = 10 Hz, harmonics 1–12×) analysed at a
    stated rpm 1.3 % high (607.8 rpm, f_s = 10.13 Hz) that the record did not confirm (the
    pipeline's mask uncertainty is then 0.3 %). The 32208's predicted BPFI, 9.8746 × 10.13 =
    100.03 Hz, lies on the true 10th shaft harmonic, and the true 9× and 11× lie where the
    family puts BPFI ∓ f_s to 0.13 Hz (about a bin). The mask sits around the stated comb
    (10 × 10.13 = 101.3 Hz ± 0.4 Hz), so the true lines are outside it: read as resolved, they
    count as non-integer orders and the comb passes as an inner series in every draw. With
    the speed unconfirmed no sideband counts; the confirmation is the harmonics' alone, and
    the comb, which ends at 12×, puts nothing at 2·BPFI and above: it passes only where noise
    lifts one of those harmonics (2 of the 20 draws, measured)."""
    f_true = 10.0
    f_s = 1.013 * f_true
    bpfi = BPFI_32208 * f_s
    comb = {n * f_true: 6.0 for n in range(1, 13)}
    kept = read_as_resolved = 0
    for seed in range(20):
        amp = _ses(comb, seed)
        jt = _inner(f_s, bpfi, JointConfig(), amp, refined=False, rel_unc=0.003)
        assert abs(jt.f0_hz - 10 * f_true) < 0.2, jt.f0_hz  # the series is the true comb
        assert not any(ln.confirms for ln in jt.lines)
        assert jt.p_confirm == jt.p_harmonics
        kept += jt.passes(P_LEVEL, 0.01)
        old = _inner(f_s, bpfi, JointConfig(), amp, refined=True, rel_unc=0.003)
        assert any(ln.confirms for ln in old.lines)
        read_as_resolved += old.passes(P_LEVEL, 0.01)
    assert read_as_resolved >= 18 and kept <= 4, (read_as_resolved, kept)
