"""Trend analysis truths: the prediction-bound false-alarm rate, CUSUM onset of a known step,
the exponential forecast of a known growth, operating-condition bins, marked baselines."""

from __future__ import annotations

import math
from datetime import UTC, datetime, timedelta

import numpy as np
import pytest

from bearingdiag.history.records import utc_text
from bearingdiag.history.store import BaselineMark, StoredAnalysis, StoredFamily
from bearingdiag.history.trend import (
    TrendConfig,
    condition_bins,
    cusum_change_point,
    exponential_forecast,
    trend_point,
)

T0 = datetime(2026, 1, 1, tzinfo=UTC)


def _rows(rms: np.ndarray, *, rpm=None, verdicts=None, margins=None):
    rows, fams = [], []
    for i, v in enumerate(rms):
        r = 1500.0 if rpm is None else float(rpm[i])
        rows.append(
            StoredAnalysis(
                id=i + 1,
                asset="a",
                point="p",
                recorded_at_utc=utc_text(T0 + timedelta(days=i)),
                recorded_at_source="sidecar",
                file=f"{i}.wav",
                tool_version="t",
                rpm=r,
                radial_load_n=1000.0,
                verdict="none" if verdicts is None else verdicts[i],
                confidence=None,
                severity_class=None,
                severity_db=None,
                iso_zone=None,
                rms_m_s2=float(v),
                peak_m_s2=None,
                kurtosis=None,
                crest_factor=None,
                envelope_kurtosis=None,
                velocity_rms_mm_s=None,
            )
        )
        if margins is not None:
            fams.append(StoredFamily(i + 1, "outer", None, float(margins[i]), False))
    return rows, fams


def test_alarm_level_is_a_prediction_bound_healthy_exceedance_rate_is_alpha() -> None:
    # for Gaussian (log) data, P(new > mean + t_{n-1,1-a} s sqrt(1 + 1/n)) = a exactly
    cfg = TrendConfig(first_n=8, alpha=0.05, persistence=1)
    rng = np.random.default_rng(3)
    n_tests = n_exceed = 0
    for _ in range(300):
        rows, fams = _rows(np.exp(0.2 * rng.standard_normal(28)))
        t = trend_point(rows, fams, config=cfg).indicator("rms_m_s2")
        judged = [z for z in t.z if z is not None]
        n_tests += len(judged)
        n_exceed += sum(t.exceed)
    rate = n_exceed / n_tests
    sigma = math.sqrt(0.05 * 0.95 / n_tests) * 3  # baselines shared by 20 tests: widen
    assert n_tests == 300 * 20
    assert abs(rate - 0.05) < 3 * sigma, rate


def test_healthy_series_with_varying_speed_raises_no_alarm() -> None:
    rng = np.random.default_rng(11)
    rpm = np.where(np.arange(60) % 3 == 0, 1200.0, 1800.0) * (1 + 0.02 * rng.standard_normal(60))
    rms = (rpm / 1500) ** 1.5 * np.exp(0.15 * rng.standard_normal(60))  # speed-dependent level
    rows, fams = _rows(rms, rpm=rpm, margins=5 + rng.standard_normal(60))
    pt = trend_point(rows, fams)
    assert set(pt.bins) == {0, 1}
    assert pt.first_alarm is None and pt.alarms == ()


def test_a_step_is_alarmed_at_once_and_its_cusum_onset_is_the_step() -> None:
    rng = np.random.default_rng(5)
    x = np.exp(0.1 * rng.standard_normal(50))
    x[30:] *= math.exp(1.5)  # +15 baseline standard deviations from analysis 30 on
    rows, fams = _rows(x)
    pt = trend_point(rows, fams)
    assert pt.first_alarm is not None and pt.first_alarm.index == 32  # 3 in a row: 30-32
    assert pt.change_point is not None and pt.change_point.index == 30


def test_cusum_onset_of_a_known_mean_shift() -> None:
    rng = np.random.default_rng(2)
    z = list(rng.standard_normal(40))
    z[25:] = [v + 2.0 for v in z[25:]]
    found = cusum_change_point(z, k=0.5, h=5.0)
    assert found is not None
    onset, detected = found
    assert abs(onset - 25) <= 2 and detected > onset
    assert cusum_change_point(list(rng.standard_normal(40) * 0.3), 0.5, 5.0) is None


def test_exponential_forecast_of_a_noise_free_growth_is_exact() -> None:
    t = np.arange(10) * 86400.0
    y = np.log(0.2) + 0.1 / 86400.0 * t  # x = 0.2 e^{0.1/day}
    target = math.log(1.0)
    eta, lo, hi, _slope, reached = exponential_forecast(t, y, target, confidence=0.9)
    exact = math.log(1.0 / 0.2) / 0.1 * 86400.0  # ln(5)/0.1 days
    assert not reached
    assert eta == pytest.approx(exact, rel=1e-9)
    assert lo == pytest.approx(exact, rel=1e-6) and hi == pytest.approx(exact, rel=1e-6)
    noisy = y + np.random.default_rng(0).normal(0, 0.05, 10)
    eta2, lo2, hi2, _, _ = exponential_forecast(t, noisy, target, confidence=0.9)
    assert lo2 < eta2 < hi2


def test_condition_bins_group_by_relative_speed_and_load() -> None:
    bins, leaders = condition_bins(
        [1500, 1560, 1800, 1490, None, 1820],
        [1000, 1100, 1000, 1400, 1000, 990],
        speed_tolerance=0.10,
        load_tolerance=0.25,
    )
    assert bins == [0, 0, 1, 2, 3, 1]
    assert leaders[1] == (1800, 1000)


def test_marked_window_is_the_baseline_and_faulty_analyses_never_enter_first_n() -> None:
    x = np.ones(30)
    x[:10] = 2.0  # a run-in: high, then settles
    verdicts = ["outer"] * 3 + ["none"] * 27
    rows, fams = _rows(x * np.exp(0.01 * np.arange(30) % 0.03), verdicts=verdicts)
    pt = trend_point(rows, fams)
    members = pt.indicator("rms_m_s2").baselines[0].member_ids
    assert members == tuple(range(4, 12))  # ids of the first 8 healthy analyses
    mark = BaselineMark(
        "a", "", "window", None, rows[12].recorded_at_utc, rows[20].recorded_at_utc, ""
    )
    pt = trend_point(rows, fams, mark)
    b = pt.indicator("rms_m_s2").baselines[0]
    assert b.member_ids == tuple(range(13, 22)) and b.method == "window"
    assert b.mean == pytest.approx(1.0, rel=0.05)
