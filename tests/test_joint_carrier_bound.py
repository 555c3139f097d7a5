"""A sideband is never stronger than its own carrier harmonic (joint_lines._carrier_bound;
docs/methods.md §6, "A sideband is bounded by its carrier").

A defect's impact train (lines P_k at k·f) is amplitude-modulated by a periodic weight
q(t) ≥ 0 — the load zone the defect passes through, the transmission path; the squared
envelope is an energy — so its SES holds P_k·Q_m at k·f + m·f_mod, and |Q_m| ≤ Q_0 for any
non-negative q (Randall & Antoni, MSSP 25 (2011) 485, §2.1–2.2). A line at a sideband's
position far stronger than the carrier is therefore another component, not the family's: on
2-s parts of the CWRU outer-race records 144 and 258 (the 258's defect at 12:00, opposite the
load zone, where the shaft's rotating load modulates the impacts) a line ~30 times the power
of the ball family's 2·BSF sat on 2·BSF + FTF and made the ball family the verdict.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from bearingdiag.bearing.geometry import bearing_from_sidecar
from bearingdiag.diagnose.config import AnalysisConfig, default_config
from bearingdiag.diagnose.detect import DetectionConfig
from bearingdiag.diagnose.joint import JointConfig, joint_test
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.io import Recording, read

RES = 0.5  # Hz: a 2-s record
N_BINS = 2400  # SES up to 1200 Hz
CFG = DetectionConfig()
P_LEVEL = CFG.p_fa / (4 * len(AnalysisConfig().bands))
# SKF 6205 at 1796 rpm (the CWRU drive-end bearing): 2·BSF and FTF
BDF, FTF = 141.09, 11.92


def _ses(lines: dict[float, float], seed: int) -> np.ndarray:
    """|Gaussian noise (unit Rayleigh scale) + lines| per bin, each line on its nearest bin."""
    rng = np.random.default_rng(seed)
    z = (rng.normal(size=N_BINS) + 1j * rng.normal(size=N_BINS)) / math.sqrt(2)
    for f, a in lines.items():
        z[round(f / RES)] += a * np.exp(2j * np.pi * rng.random())
    return np.abs(z)


def _ball(amp: np.ndarray, cfg: JointConfig = JointConfig()):
    none = np.zeros(N_BINS, dtype=bool)
    return joint_test(
        RES, amp, fault="ball", f_hz=BDF, f_mod_hz=FTF, tolerance=CFG.tolerance,
        guard_bins=CFG.guard_bins, exclude=none, shaft=none, cfg=cfg,
    )  # fmt: skip


@pytest.mark.parametrize("seed", range(6))
def test_a_line_no_carrier_can_make_adds_nothing_beyond_the_bound(seed):
    """One discrete line at 2·BSF + FTF with only noise at 2·BSF: however strong the line, the
    ball family's evidence stops growing where the carrier's power (plus the two lines' noise)
    bounds it — a line 10 or 30 times the floor's amplitude gives the same statistic (log10 p
    −8 to −16 in these draws, and the family is not detected: one line is not a series).
    Without the bound the family's significance grew with the line without limit: log10 p
    −11 to −35 at 10, −78 to −391 at 30."""
    weak, strong = (_ball(_ses({BDF + FTF: a}, seed)) for a in (10.0, 30.0))
    assert strong.f0_hz == pytest.approx(weak.f0_hz)
    assert strong.log10_p == pytest.approx(weak.log10_p, abs=1e-9)
    assert not strong.passes(P_LEVEL, CFG.joint.confirm_p)
    off = JointConfig(sideband_bound=False)
    unbounded = _ball(_ses({BDF + FTF: 30.0}, seed), off)
    assert unbounded.log10_p < strong.log10_p - 50  # what the bound removes


def _modulated_ball(seed: int, a1: float) -> np.ndarray:
    """A ball train riding the cage through a narrow load zone: q(θ) ≥ 0 over ±66° of the cage
    turn, whose first Fourier coefficients are ~0.9 of the mean (the sidebands about as strong
    as their carriers: the bound's hardest true case)."""
    th = np.linspace(-np.pi, np.pi, 4096, endpoint=False)
    q = np.clip(1 - (1 - np.cos(th)) / 0.6, 0, None) ** 1.5
    c = np.abs(np.fft.rfft(q**2))[:2]
    qm = c / c[0]
    lines = {k * BDF + m * FTF: a1 * qm[abs(m)] for k in (1, 2, 3, 4) for m in (-1, 0, 1)}
    return _ses(lines, seed)


def test_a_load_zone_modulated_ball_train_keeps_its_sidebands():
    """A true ball train whose ±FTF sidebands are as strong as its harmonics (a narrow load
    zone) is found as often with the bound as without it, in 30 noise draws at a level where
    it is found in about half: the bound is on the lines' amplitudes, and the allowance for
    the two lines' noise keeps a true sideband that noise lifts above its carrier."""
    on = off = 0
    for seed in range(30):
        amp = _modulated_ball(100 + seed, a1=2.2)
        on += _ball(amp).passes(P_LEVEL, CFG.joint.confirm_p)
        off += _ball(amp, JointConfig(sideband_bound=False)).passes(P_LEVEL, CFG.joint.confirm_p)
    assert 5 <= off <= 25, off  # the level is where the decision is made
    assert on >= off - 1, (on, off)


def _two_floors(seed: int, a1: float, q: float = 0.8) -> np.ndarray:
    """A ball train (harmonics 1–4 of 2·BSF at amplitude ``a1``, their ±FTF sidebands at
    ``q``·``a1``: a non-negative modulation, |Q_1| ≤ Q_0) over two floors: below 134 Hz an
    impulsive floor (Weibull magnitudes of shape 0.7, the unit Rayleigh floor's median), above
    it Gaussian noise. The carrier 2·BSF = 141.09 Hz is normalised by a floor that reaches into
    the impulsive part (a fitted shape β ≈ 0.9), its upper sideband 153.0 Hz by a Rayleigh
    floor (β = 2): the two lines' normalised powers (a/λ)^β are on different scales."""
    rng = np.random.default_rng(seed)
    f = np.arange(N_BINS) * RES
    z = (rng.normal(size=N_BINS) + 1j * rng.normal(size=N_BINS)) / math.sqrt(2)
    low = f < 134.0
    mag = rng.weibull(0.7, low.sum()) * math.log(2) ** (0.5 - 1 / 0.7)
    z[low] = mag * np.exp(2j * np.pi * rng.random(low.sum()))
    for k in (1, 2, 3, 4):
        for m in (-1, 0, 1):
            z[round((k * BDF + m * FTF) / RES)] += (
                a1 * (1.0 if m == 0 else q) * np.exp(2j * np.pi * rng.random())
            )
    return np.abs(z)


def test_a_modulated_train_keeps_its_sidebands_whatever_the_floors_under_its_lines():
    """The bound on amplitudes (JointConfig.sideband_bound_amplitude; |Q_1| ≤ Q_0 is on the
    lines' amplitudes, and each line is normalised by its own floor): a sideband at 0.8 of its
    carrier's amplitude is within the bound wherever it sits, so in 30 noise draws no sideband
    of a strong true ball train loses power (the allowance for the two lines' noise fails with
    probability 1 % a pair). The default rule compares normalised powers — the carrier's
    compressed by its heavy-tailed floor (z = (a/λ)^β with β < 1), the sideband's not — and
    removes true sideband power in most draws (23 of 30; review22 finding 4: the carrier in
    the sideband's normalisation was 0.65–3.12 × the z_c the rule uses)."""
    off = JointConfig(sideband_bound=False)
    exact = JointConfig(sideband_bound_amplitude=True)
    cut = {"amplitude": 0, "normalised": 0}
    for seed in range(30):
        amp = _two_floors(200 + seed, a1=20.0)
        raw = _ball(amp, off)
        for name, st in (("amplitude", _ball(amp, exact)), ("normalised", _ball(amp))):
            assert st.passes(P_LEVEL, CFG.joint.confirm_p)
            pairs = zip(st.lines, raw.lines, strict=True)
            cut[name] += any(a.power < b.power * (1 - 1e-12) for a, b in pairs)
    assert cut["amplitude"] <= 1, cut
    assert cut["normalised"] >= 15, cut  # what the exact form changes


def test_the_bound_in_amplitude_is_the_rule_for_equal_gaussian_floors():
    """Equal Rayleigh floors (β = 2, λ_c = λ_sb = λ: z = a²/λ²): the bound reads
    √z_sb ≤ 1.11·√z_c + 4.74 at ``confirm_p`` = 0.01 — the carrier's amplitude over its two
    bins times π/(2√2) (one line midway between bins keeps 8/π² of its power there, one on a
    bin all of it), plus the two lines' joint noise λ·√(g₄·(1 + 1.11²)), g₄ the 99 % point of
    Gamma(4, 1) (their four noise bins)."""
    from bearingdiag.diagnose.joint_lines import SCALLOP_AMPLITUDE, bound_sideband
    from bearingdiag.diagnose.joint_null import gamma_isf

    lam = 1.7
    a_c = np.array([[3.0 * lam, 4.0 * lam]])  # √z_c = 5
    floor = (np.array([lam]), np.array([2.0]))
    live = np.ones((1, 2), dtype=bool)
    allow = math.sqrt(gamma_isf(0.01, 4) * (1 + SCALLOP_AMPLITUDE**2))
    assert allow == pytest.approx(4.74, abs=0.01)
    want = (SCALLOP_AMPLITUDE * 5.0 + allow) ** 2
    got = bound_sideband(np.array([1e4]), live, floor, a_c, floor, np.array([True]), 0.01)
    assert got[0] == pytest.approx(want, rel=0.01)  # (the allowance's maximum bounded above)
    assert got[0] >= want
    kept = bound_sideband(np.array([0.9 * want]), live, floor, a_c, floor, np.array([True]), 0.01)
    assert kept[0] == 0.9 * want
    # a carrier on shaft bins is no evidence: the sideband is kept as measured
    free = bound_sideband(np.array([1e4]), live, floor, a_c, floor, np.array([False]), 0.01)
    assert free[0] == 1e4


def _segment(rec: Recording, t0_s: float, t1_s: float) -> Recording:
    a, b = int(t0_s * rec.fs), int(t1_s * rec.fs)
    return Recording(x=rec.x[a:b], fs=rec.fs, unit=rec.unit, channel=rec.channel,
                     source=rec.source, meta=dict(rec.meta))  # fmt: skip


@pytest.mark.realdata
@pytest.mark.parametrize(
    ("rid", "t0_s", "amplitude"),
    [
        ("cwru_258_de", 6.0, False),
        ("cwru_144_de", 4.0, False),
        ("cwru_144_de", 4.0, True),
        pytest.param(
            "cwru_258_de",
            6.0,
            True,
            marks=pytest.mark.xfail(
                strict=True,
                reason="validation.md, session 23: with the bound on amplitudes the ball "
                "family's 2·BSF + FTF line keeps 160 of its 223 (its carrier's heavy-tailed "
                "floor allows that much noise); its series at 12·FTF = (12/Z)·BPFO is where the "
                "true CWRU ball series are found too, and the verdict does not tell them apart",
            ),
        ),
    ],
)
def test_outer_race_part_is_not_a_ball_fault_from_a_foreign_sideband(
    real_data_dir, rid, t0_s, amplitude
):
    # CWRU 258 (0.021" outer race at 12:00) and 144 (0.007" at 3:00), Smith & Randall Y2: the
    # whole records are "outer" at 1.00. These 2-s parts were called "ball" (1.00 and 0.50):
    # the ball family's strongest line was a sideband (2·BSF + FTF, 2·2·BSF − FTF) with ~30
    # and ~4 times the power of its own carrier harmonic, which no modulation of a ball
    # train makes
    rec = read(real_data_dir / f"{rid}.wav")
    bearing = bearing_from_sidecar(rec.meta["bearing"], rid)
    cfg = None
    if amplitude:  # the shipped configuration with the bound on amplitudes
        cfg = default_config()
        joint = replace(cfg.detection.joint, sideband_bound_amplitude=True)
        cfg = cfg.model_copy(update={"detection": replace(cfg.detection, joint=joint)})
    res = analyze(_segment(rec, t0_s, t0_s + 2.0), bearing, config=cfg)
    assert res.diagnosis.fault == "outer"
