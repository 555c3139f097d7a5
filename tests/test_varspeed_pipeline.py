"""Variable-speed analysis end to end, checked against the simulator's truth (issue 15)."""

from __future__ import annotations

import json

import benchmod
import numpy as np
import pytest

from bearingdiag.diagnose.order_domain import curve_from_meta
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.dsp.speed import SpeedCurve
from bearingdiag.io.recording import Recording
from bearingdiag.sim.run import simulate

ORDER_KEY = {"outer": "bpfo", "inner": "bpfi", "ball": "bdf"}


def _curve(truth):
    """The simulator's truth curve, read as any sidecar profile is (the tool's own reader)."""
    return curve_from_meta(truth)


@pytest.fixture(scope="module")
def runups():
    out = {}
    for fault, prof, seed in (("outer", "900:1800", 11), ("inner", "1800:900", 12),
                              ("none", "900:1800", 13)):  # fmt: skip
        out[fault] = simulate(
            "skf-6205", 1797.0, fault, duration_s=4.0, seed=seed, rpm_profile=prof, snr_db=0.0
        )
    return out


def _rec(r, **meta):
    return Recording(x=r.x, fs=r.fs, unit=r.unit, source="sim", meta=meta)


@pytest.mark.parametrize("fault", ["outer", "inner"])
def test_run_up_fault_found_in_orders(runups, fault):
    r = runups[fault]
    res = analyze(_rec(r), "skf-6205", rpm_profile=_curve(r.truth))
    assert res.diagnosis.fault == fault
    assert res.diagnosis.domain == "order"
    o = next(o for o in res.diagnosis.orders if o.fault == fault)
    # the found order within 1 % of the kinematic order (slip ≈ 1 % is inside it)
    assert o.found_order == pytest.approx(r.truth["expected_orders"][ORDER_KEY[fault]], rel=0.01)
    prof = res.operating.speed_profile
    assert prof.domain == "order" and prof.source == "profile"
    assert (prof.min_rpm, prof.max_rpm) == pytest.approx((900.0, 1800.0))


def test_healthy_run_up_gives_no_fault(runups):
    r = runups["none"]
    res = analyze(_rec(r), "skf-6205", rpm_profile=_curve(r.truth))
    assert res.diagnosis.fault == "none"
    assert res.diagnosis.domain == "order"


def test_the_same_run_up_read_at_one_speed_misses_the_fault(runups):
    # the reason for the order domain: at the mean rpm the lines are smeared over ±33 %
    r = runups["outer"]
    res = analyze(_rec(r), "skf-6205", rpm=1350.0, tacholess="off")
    assert res.diagnosis.fault != "outer"


def test_sidecar_profile_is_used(runups):
    r = runups["outer"]
    p = r.truth["rpm_profile"]
    res = analyze(_rec(r, rpm_profile={"time_s": p["time_s"], "rpm": p["rpm"]}), "skf-6205")
    assert res.diagnosis.fault == "outer"
    assert res.operating.speed_profile.method == "sidecar rpm_profile"


def test_given_rpm_is_checked_against_the_curve(runups):
    r = runups["outer"]
    res = analyze(_rec(r), "skf-6205", rpm=1797.0, rpm_profile=_curve(r.truth))
    assert any("speed check" in w and "curve" in w for w in res.warnings)


def test_constant_speed_record_unaffected():
    from pathlib import Path

    from bearingdiag.io import read

    sample = Path(__file__).resolve().parents[1] / "sample_data" / "outer.wav"
    res = analyze(read(sample), "skf-6205")
    assert res.diagnosis.fault == "outer"
    assert res.diagnosis.domain == "time"
    # a flat speed profile: one speed over the record, no curve points (no speed figures)
    prof = res.operating.speed_profile
    assert prof.domain == "time"
    assert prof.min_rpm == prof.max_rpm == prof.mean_rpm == res.operating.rpm
    assert prof.source in ("given", "constant") and prof.curve is None
    assert 0.0 <= prof.confidence <= 1.0


@pytest.fixture(scope="module")
def drifting():
    """3 s at 0 dB whose speed drifts linearly 1780 → 1815 rpm (+2 %; mean 1797.5 rpm), and the
    same records at constant speed (issue 15: slow drift, no profile given)."""
    out = {}
    for fault in ("ball", "none"):
        out[fault] = simulate("skf-6205", 1797.5, fault, duration_s=3.0, seed=200,
                              rpm_profile="1780:1815", snr_db=0.0)  # fmt: skip
    out["ball-constant"] = simulate("skf-6205", 1797.5, "ball", duration_s=3.0, seed=200,
                                    snr_db=0.0)  # fmt: skip
    return out


def test_slow_drift_seen_in_the_envelope_moves_to_orders(drifting):
    # read at its mean speed, the 2xBSF line of a 2 % drift smears over ~9 bins (the tool
    # used to call it "cage"); the envelope lines show the drift, the order domain finds it
    res = analyze(_rec(drifting["ball"]), "skf-6205", rpm=1797.5)
    assert res.diagnosis.fault == "ball"
    prof = res.operating.speed_profile
    assert prof.domain == "order" and prof.source == "tacholess"
    assert "linear drift" in prof.method
    # the drift found against the simulator's truth (1780 -> 1815 rpm)
    assert prof.min_rpm == pytest.approx(1780.0, abs=0.15 * 35)
    assert prof.max_rpm == pytest.approx(1815.0, abs=0.15 * 35)
    assert any("order domain" in w for w in res.warnings)


def test_the_drift_check_reads_the_demodulation_floor_of_the_configuration(drifting):
    # the drift is read in the envelope of the band above min_band_factor x the highest fault
    # frequency, the same floor the bands use: with the floor at 100 x BPFI (16 kHz) no band
    # of 1.5:1 is left below 0.45 fs, so there is no envelope to see the drift in and the
    # record stays in the time domain (the check used a fixed 15 before)
    r = drifting["ball"]
    res = analyze(_rec(r), "skf-6205", rpm=1797.5, min_band_factor=100.0)
    prof = res.operating.speed_profile
    assert prof.domain == "time" and "linear drift" not in prof.method
    res = analyze(_rec(r), "skf-6205", rpm=1797.5, min_band_factor=15.0)
    assert res.operating.speed_profile.domain == "order"


def test_slow_drift_healthy_and_constant_twin(drifting):
    # a healthy drifting bearing raises no alarm; the constant-speed twin stays in time
    res = analyze(_rec(drifting["none"]), "skf-6205", rpm=1797.5)
    assert res.diagnosis.fault == "none"
    res = analyze(_rec(drifting["ball-constant"]), "skf-6205", rpm=1797.5)
    assert res.diagnosis.fault == "ball"
    assert res.operating.speed_profile.domain == "time"


def test_speed_too_fast_gives_unknown():
    # ±47 % within 0.2 s: the speed changes by ~2x its own value per revolution
    r = simulate("skf-6205", 1797.0, "outer", duration_s=2.0, seed=3,
                 rpm_profile="sine:1500:700:0.2", snr_db=0.0)  # fmt: skip
    res = analyze(_rec(r), "skf-6205", rpm_profile=_curve(r.truth))
    assert res.diagnosis.fault == "unknown"
    assert any("too fast" in w for w in res.warnings)


def _tacho(r, ppr=1):
    th = _curve(r.truth).shaft_angle_rev(np.arange(r.x.size) / r.fs)
    ph = (th * ppr) % 1
    return np.clip(np.minimum(ph, 0.3 - ph) * 4 / 0.3, 0, 1) * 5.0 * (ph < 0.3)


def _cli(args):
    from typer.testing import CliRunner

    from bearingdiag.cli import app

    res = CliRunner().invoke(app, args)
    assert res.exit_code == 0, res.output
    return json.loads(res.stdout)


def test_csv_with_a_tacho_column_end_to_end(runups, tmp_path):
    r = runups["outer"]
    t = np.arange(r.x.size) / r.fs
    f = tmp_path / "runup.csv"
    np.savetxt(f, np.column_stack([t, r.x, _tacho(r)]), delimiter=",", fmt="%.9g",
               header="time,acc,tacho", comments="")  # fmt: skip
    doc = _cli(["analyze", str(f), "--bearing", "skf-6205", "--channel", "acc", "--unit",
                "m/s^2", "--tacho", "tacho", "--json"])  # fmt: skip
    assert doc["diagnosis"]["fault"] == "outer"
    assert doc["operating"]["speed_profile"]["source"] == "tacho"
    assert doc["operating"]["speed_profile"]["mean_rpm"] == pytest.approx(1350.0, rel=1e-3)


def test_two_channel_wav_end_to_end(runups, tmp_path):
    import soundfile as sf

    r = runups["inner"]
    f = tmp_path / "runup.wav"
    sf.write(f, np.column_stack([r.x, _tacho(r, ppr=2) / 5]).astype(np.float32), int(r.fs),
             subtype="FLOAT")  # fmt: skip
    doc = _cli(["analyze", str(f), "--bearing", "skf-6205", "--channel", "0", "--unit",
                "m/s^2", "--tacho", "1", "--ppr", "2", "--json"])  # fmt: skip
    assert doc["diagnosis"]["fault"] == "inner"
    assert doc["operating"]["speed_profile"]["source"] == "tacho"


def test_mat_tacho_variable_end_to_end(runups, tmp_path):
    import scipy.io as sio

    r = runups["outer"]
    f = tmp_path / "runup.mat"
    sio.savemat(f, {"acc": r.x[:, None], "tach": _tacho(r)[:, None], "fs": float(r.fs)})
    doc = _cli(["analyze", str(f), "--bearing", "skf-6205", "--channel", "acc", "--unit",
                "m/s^2", "--tacho", "tach", "--json"])  # fmt: skip
    assert doc["diagnosis"]["fault"] == "outer"
    prof = doc["operating"]["speed_profile"]
    assert prof["source"] == "tacho" and prof["domain"] == "order"
    # the simulator's truth: a linear 900 -> 1800 rpm run-up over 4 s (225 rpm/s), mean 1350
    # rpm; a 1-pulse/rev tacho knows the speed once a revolution, so the ends may lag by the
    # ramp over one revolution (225 rpm/s x 1/15 s = 15 rpm at 900 rpm)
    assert prof["mean_rpm"] == pytest.approx(1350.0, rel=1e-3)
    assert prof["min_rpm"] == pytest.approx(900.0, abs=15.0)
    assert prof["max_rpm"] == pytest.approx(1800.0, abs=15.0)


def test_order_result_validates_and_renders(runups):
    import jsonschema

    from bearingdiag.report import result as rr
    from bearingdiag.report.html import render_report
    from bearingdiag.report.order_plots import plot_orders

    r = runups["inner"]
    res = analyze(_rec(r), "skf-6205", rpm_profile=_curve(r.truth))
    doc = res.to_dict()
    jsonschema.validate(doc, rr.json_schema())
    prof = doc["operating"]["speed_profile"]
    assert len(prof["curve"]["time_s"]) == len(prof["curve"]["rpm"]) >= 2
    assert plot_orders(res)[:4] == b"\x89PNG"
    assert 'id="orders"' in render_report(res)


def test_streamed_long_record_with_a_speed_profile(tmp_path):
    # a long record (streamed in blocks) with a speed profile: every block is read along its
    # own stretch of the profile and the order spectra averaged (before: the middle block only,
    # and at the profile's first seconds' speeds)
    from bearingdiag.diagnose.streaming import StreamConfig, analyze_blocks, open_long
    from bearingdiag.io import write_wav

    cfg = StreamConfig(above_samples=2**18, block_samples=2**17)
    r = simulate("skf-6205", 1797.0, "outer", duration_s=6.0, seed=21, rpm_profile="900:1800",
                 snr_db=-5.0)  # fmt: skip
    p = write_wav(tmp_path / "runup.wav", r.x, r.fs, unit="m/s^2")
    src = open_long(p, stream=cfg)
    assert src is not None  # 300 000 samples > 2^18: streamed
    res = analyze_blocks(src, "skf-6205", rpm_profile=_curve(r.truth), stream=cfg)
    assert res.diagnosis.fault == "outer"
    assert res.diagnosis.domain == "order"
    found = next(o.found_order for o in res.diagnosis.orders if o.fault == "outer")
    assert found == pytest.approx(r.truth["expected_orders"]["bpfo"], rel=0.01)
    assert len(res.indicators.blocks) == 3


def test_speed_limits_read_the_record_not_the_knots():
    from bearingdiag.diagnose.order_domain import decide_speed

    # a tracked run-up 600 -> 2400 rpm over 10 s: the first 3 s lost on 4 knots, the rest
    # measured on 700 knots (a tracker's or tacho's knots crowd where the shaft turns fast)
    t = np.concatenate([np.linspace(0.0, 3.0, 4, endpoint=False), np.linspace(3.0, 10.0, 700)])
    rpm = 600.0 + 180.0 * t
    lost = t < 3.0
    cur = SpeedCurve(t, rpm, "tacholess", np.where(lost, 0.0, 0.9), lost)
    dec = decide_speed(cur, 10.0, 16.3, 3.58)
    # 26-30 % of the record's time is lost (the last lost knot is at 2.25 s; 0.6 % of the
    # knots): not trackable
    assert 0.25 <= dec.stats["lost_fraction"] <= 0.3
    assert not dec.usable and "lost" in dec.reason
    # a 1 % step between two estimates is no change of 5 % within a revolution (the true
    # run-up changes by 3 %/rev at 600 rpm); the sine of test_speed_too_fast_gives_unknown is
    rpm2 = rpm * np.where(t > 6.0, 1.01, 1.0)
    dec = decide_speed(SpeedCurve(t, rpm2, "profile", 1.0, False), 10.0, 16.3, 3.58)
    assert dec.usable and dec.order_domain


def test_a_tracked_speed_far_from_the_given_rpm_leaves_the_verdict_unknown():
    # an inner-race-like run-up: lines at BPFI/f_s and 2 BPFI/f_s, a weak 1x, noise. The
    # tracker's comb (orders 1-3 and BPFO/f_s) explains it as well at 1.5x the speed (BPFO/f_s
    # x 1.5 = 5.38, BPFI/f_s = 5.42): a wrong curve, and an outer race read along it. The given
    # mean rpm (the truth's) disagrees by 50 %: the speed, and so the verdict, are unknown
    from bearingdiag.dsp.speed import parse_rpm_spec

    fs, dur = 5000.0, 10.0
    c = parse_rpm_spec("600:2400", dur)
    t = np.arange(round(dur * fs)) / fs
    th = c.shaft_angle_rev(t)
    bpfi = 5.4152  # SKF 6205
    x = 0.3 * np.cos(2 * np.pi * th) + np.cos(2 * np.pi * bpfi * th)
    x = x + 0.7 * np.cos(4 * np.pi * bpfi * th) + np.random.default_rng(6).standard_normal(t.size)
    rec = Recording(x=x, fs=fs, unit="g", source="synthetic")
    res = analyze(rec, "skf-6205", rpm=1500.0, tacholess="force")
    prof = res.operating.speed_profile
    assert res.diagnosis.fault == "unknown"
    assert prof.source == "tacholess" and "disagrees with the given rpm" in prof.method
    assert "not trackable" in prof.reason


def test_a_run_up_given_only_its_mean_rpm_is_not_read_at_one_speed():
    # issue 15 auto mode: 600 -> 2400 rpm in 10 s (simulator's truth), outer race, 0 dB, only
    # the mean rpm given (no tacho, no profile). Each half's shaft comb is smeared and the
    # ±5 % drift search cannot reach it, so it was analysed at 1500 rpm and called "none".
    # The frame-wise comb sees the speed move: the record goes to the tracker and the order
    # domain, and the verdict is the fault or "unknown", never a fault-free bearing
    r = simulate("skf-6205", 1797.0, "outer", duration_s=10.0, seed=100, rpm_profile="600:2400",
                 snr_db=0.0, defect_width_mm=0.1778)  # fmt: skip
    res = analyze(_rec(r), "skf-6205", rpm=1500.0, severity={"transmission": "none"})
    prof = res.operating.speed_profile
    assert prof.domain == "order" and prof.source == "tacholess"
    assert "frame-wise comb" in prof.method
    assert any(w.startswith("speed varies over the record") for w in res.warnings)
    assert res.diagnosis.fault in ("outer", "unknown")


def test_a_coast_down_whose_comb_gains_little_is_not_called_healthy():
    # issue 15 item 5 ("unknown rather than a wrong diagnosis"): a ball fault coasting down
    # 2400 -> 600 rpm in 10 s at 0 dB (simulator's truth), only the mean rpm given. Its comb
    # (no unbalance: no shaft lines; the cage lines of the ball fault) gains 1.7 dB over the
    # best constant speed, under the 2 dB that white noise's ridge can gain, so the speed was
    # taken as constant, the given rpm unchecked, and the bearing called "none". The comb is
    # followed in ~3/4 of the frames, a third of them where no constant speed's is: the
    # speed varies, the record goes to the tracker, and a curve it cannot follow is "unknown"
    r = simulate("skf-6205", 1797.0, "ball", duration_s=10.0, seed=101, rpm_profile="2400:600",
                 snr_db=0.0, defect_width_mm=0.1778)  # fmt: skip
    res = analyze(_rec(r), "skf-6205", rpm=1500.0, severity={"transmission": "none"})
    prof = res.operating.speed_profile
    assert "frame-wise comb" in prof.method
    assert res.diagnosis.fault in ("ball", "unknown")


_STEADY = {  # drawn by the independent signal model (benchmarks/_phenom.py), seed 101, drift 0
    "looseness": dict(bearing="fag-807811", rpm_mean=783.894457633495, fs=12000.0,
                      duration_s=9.22, snr_db=-10.0, interference_db=2.0136598603958333,
                      mean_slip=0.0098298551636673, jitter=0.014290103416890673,
                      resonances_hz=(4657.081441422784,), damping=(0.029964765905681468,),
                      load_eps=0.33312437017561647, amp_cv=0.2885560985578154,
                      inner_hit_ratio=0.38930474660633785, seed=531974723),
    "imbalance": dict(bearing="fag-807811", rpm_mean=916.0841845672181, fs=50000.0,
                      duration_s=4.94, snr_db=-15.0, interference_db=9.61948709193006,
                      mean_slip=0.0035430374948811727, jitter=0.011349010238365587,
                      resonances_hz=(6677.313531953316,), damping=(0.09728006377067963,),
                      load_eps=0.40715340541074396, amp_cv=0.2799673088084813,
                      inner_hit_ratio=0.47740756838726883, seed=1749165756),
}  # fmt: skip


@pytest.mark.parametrize("kind", sorted(_STEADY))
def test_a_steady_record_with_shaft_lines_is_analysed_at_its_given_speed(kind):
    # issue 15 (review of 161a34d): an outer-race fault at a constant speed (the model's
    # truth: drift 0) under a strong 1x line (imbalance) or looseness' harmonics and 1/2
    # orders, given its true rpm. The frame-wise ridge, a per-frame maximum over the grid,
    # is "found" where the constant speed's row is not by multiple testing alone and
    # zig-zags (494-854 rpm about 784 rpm) or drifts like a random walk (330 -> 755 rpm
    # about 916 rpm): it was taken for a speed change, tracked, and the fault lost to
    # "unknown". No monotone trend carries it: the record stays in the time domain

    ph = benchmod.load("_phenom")

    p = ph.Params(fault="outer", interference=kind, drift=0.0, drift_shape="linear",
                  resonance_gains=(1.0,), **_STEADY[kind])  # fmt: skip
    rec = ph.generate(p)
    res = analyze(
        Recording(x=rec.x, fs=rec.fs, unit="m/s^2", source="phenom"),
        p.bearing,
        rpm=rec.truth["rpm_mean"],
    )
    assert res.operating.speed_profile.domain == "time"
    assert not any(w.startswith("speed varies over the record") for w in res.warnings)
    assert res.diagnosis.fault == "outer"
