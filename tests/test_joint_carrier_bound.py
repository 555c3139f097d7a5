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

import numpy as np
import pytest

from bearingdiag.bearing.geometry import bearing_from_sidecar
from bearingdiag.diagnose.config import AnalysisConfig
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


def _segment(rec: Recording, t0_s: float, t1_s: float) -> Recording:
    a, b = int(t0_s * rec.fs), int(t1_s * rec.fs)
    return Recording(x=rec.x[a:b], fs=rec.fs, unit=rec.unit, channel=rec.channel,
                     source=rec.source, meta=dict(rec.meta))  # fmt: skip


@pytest.mark.realdata
@pytest.mark.parametrize(("rid", "t0_s"), [("cwru_258_de", 6.0), ("cwru_144_de", 4.0)])
def test_outer_race_part_is_not_a_ball_fault_from_a_foreign_sideband(real_data_dir, rid, t0_s):
    # CWRU 258 (0.021" outer race at 12:00) and 144 (0.007" at 3:00), Smith & Randall Y2: the
    # whole records are "outer" at 1.00. These 2-s parts were called "ball" (1.00 and 0.50):
    # the ball family's strongest line was a sideband (2·BSF + FTF, 2·2·BSF − FTF) with ~30
    # and ~4 times the power of its own carrier harmonic, which no modulation of a ball
    # train makes
    rec = read(real_data_dir / f"{rid}.wav")
    bearing = bearing_from_sidecar(rec.meta["bearing"], rid)
    res = analyze(_segment(rec, t0_s, t0_s + 2.0), bearing)
    assert res.diagnosis.fault == "outer"
    ball = next(e for e in res.evidence if e.fault == "ball")
    for ln in ball.joint.lines:
        if ln.order != 0 and not ln.masked:
            carrier = [c for c in ball.joint.lines if c.order == 0 and c.multiple == ln.multiple]
            if carrier and not carrier[0].masked:  # (lines another family explains are gone)
                bound = (math.sqrt(carrier[0].power) + 2 * math.sqrt(6.64)) ** 2
                assert ln.power <= bound * (1 + 1e-9)
