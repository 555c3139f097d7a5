"""The speed path on records of the independent signal model (benchmarks/_phenom.py; issues
14/15): drifting records under looseness or imbalance given only their mean rpm, and a steady
record, must be diagnosed rather than left "unknown" by the speed path (its truth: the
model's fault and speed)."""

from __future__ import annotations

import benchmod
import pytest

from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.io import Recording

ph = benchmod.load("_phenom")

_RECORDS = {  # drawn by the model (accuracy_model.py --quick --seed 0: records 17, 105, 36)
    "skf-inner-looseness-drift": dict(
        bearing="skf-6205", fault="inner", rpm_mean=1256.475608917162, fs=50000.0,
        duration_s=3.39, snr_db=0.0, interference="looseness", drift=-0.026455679258177142,
        drift_shape="cosine", mean_slip=0.004450239847128569, jitter=0.013536202787851292,
        resonances_hz=(5256.676689466543, 7104.245138066574),
        damping=(0.024048972741587862, 0.07224738900630717),
        resonance_gains=(1.0, 0.6956644134181725), load_eps=0.492042642881673,
        amp_cv=0.2513276297206979, inner_hit_ratio=0.5240615596626519,
        interference_db=6.2289134864678335, seed=1861945831),
    "trb-inner-looseness-drift": dict(
        bearing="trb-32208", fault="inner", rpm_mean=742.40751994141, fs=12000.0,
        duration_s=4.55, snr_db=-10.0, interference="looseness", drift=-0.02233368173663626,
        drift_shape="cosine", mean_slip=0.007529438955025819, jitter=0.01257794551730503,
        resonances_hz=(2732.2155346777517,), damping=(0.0910168850612935,),
        resonance_gains=(1.0,), load_eps=0.4290856026746543, amp_cv=0.28712711660541024,
        inner_hit_ratio=0.393465410715342, interference_db=2.8359351606938166,
        seed=2145158493),
    "skf-ball-clean-steady": dict(
        bearing="skf-6205", fault="ball", rpm_mean=2414.4317208252633, fs=12000.0,
        duration_s=5.99, snr_db=-15.0, interference="clean", drift=0.0, drift_shape="linear",
        mean_slip=0.00144774088347163, jitter=0.016072938570608458,
        resonances_hz=(3017.1905760778836,), damping=(0.07209753275897347,),
        resonance_gains=(1.0,), load_eps=0.49233563512841716, amp_cv=0.2085009447853841,
        inner_hit_ratio=0.6021018694037822, interference_db=8.177879502222313,
        seed=261853939),
}  # fmt: skip


def _analyze(name):
    p = ph.Params(**_RECORDS[name])
    rec = ph.generate(p)
    res = analyze(
        Recording(x=rec.x, fs=rec.fs, unit="m/s^2", source="phenom"),
        p.bearing,
        rpm=rec.truth["rpm_mean"],
    )
    return p, rec, res


@pytest.mark.parametrize("name", ["skf-inner-looseness-drift", "trb-inner-looseness-drift"])
def test_a_drifting_record_with_looseness_given_its_mean_rpm_is_diagnosed(name):
    # looseness (harmonics 1-10 and half orders) and a 2.2-2.6 % drift, only the mean rpm
    # given. The tracker's comb at half the speed holds every line: it followed 1/2 x or was
    # "ambiguous", or its per-frame comb stayed too weak under the dense lines at 742 rpm, and
    # the verdict was "unknown". The given rpm chooses the order (the half orders are weaker
    # than the harmonics), or the halves' own shaft combs give the ramp: the fault, in orders
    p, rec, res = _analyze(name)
    prof = res.operating.speed_profile
    assert prof.domain == "order"
    assert abs(prof.mean_rpm / rec.truth["rpm_mean"] - 1) < 0.01
    # the tracked curve spans the drift (not a flat profile), within twice it
    assert 0.5 * abs(p.drift) < (prof.max_rpm - prof.min_rpm) / prof.mean_rpm < 2 * abs(p.drift)
    assert res.diagnosis.fault == p.fault


def test_a_steady_record_whose_frame_ridge_is_rarely_found_stays_at_its_speed():
    # a steady ball fault at -15 dB (12 kHz, no interference): the frame-wise ridge gained
    # 2.01 dB over the best constant speed wandering over 3084-6376 rpm about 2414 rpm, but
    # was found in only 5 of 11 frames. It was taken for a speed change and the tracker lost
    # the whole record ("unknown"); at its given speed the ball fault is found
    _, _, res = _analyze("skf-ball-clean-steady")
    assert res.operating.speed_profile.domain == "time"
    assert not any(w.startswith("speed varies over the record") for w in res.warnings)
    assert res.diagnosis.fault == "ball"
