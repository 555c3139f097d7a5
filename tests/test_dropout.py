"""Dropouts (bearingdiag.io.dropout): the longest run of one value, whole or block by block."""

from __future__ import annotations

import numpy as np
import pytest

from bearingdiag.io.dropout import RunTracker, dropout_warnings, min_dropout_samples

FS = 10_000.0


def _longest_run(x: np.ndarray) -> tuple[int, int]:
    """(start, length) of the first longest run of equal samples, by a plain loop."""
    best, start = (0, 1), 0
    for i in range(1, x.size + 1):
        if i == x.size or x[i] != x[i - 1]:
            if i - start > best[1]:
                best = (start, i - start)
            start = i
    return best


@pytest.mark.parametrize("block", [1, 7, 999, 1000, 1500, 4096, 50_000])
def test_a_run_across_block_edges_is_one_run(block):
    x = np.random.default_rng(5).normal(size=30_000)
    x[900:2300] = 0.25  # 1400 samples, across several edges of the smaller blocks
    x[10_000:11_100] = -1.0  # 1100: a shorter one
    runs = RunTracker(FS)
    for start in range(0, x.size, block):
        runs.add(start, x[start : start + block])
    (said,) = runs.warnings(FS)
    assert (runs.best_start, runs.best_len) == _longest_run(x) == (900, 1400)
    assert said == dropout_warnings(x, FS)[0] and "from 0.09 s" in said


def test_a_run_that_ends_the_record_counts():
    x = np.random.default_rng(6).normal(size=20_000)
    x[-1200:] = 0.0
    runs = RunTracker(FS)
    for start in range(0, x.size, 512):
        runs.add(start, x[start : start + 512])
    assert runs.warnings(FS) and (runs.best_start, runs.best_len) == (18_800, 1200)


def test_noise_and_short_holds_are_not_dropouts():
    x = np.random.default_rng(7).normal(size=20_000)
    x[3000 : 3000 + min_dropout_samples(FS) - 1] = 2.0  # one sample short of a dropout
    assert dropout_warnings(x, FS) == []
    assert min_dropout_samples(FS) == 1000 and min_dropout_samples(50_000.0) == 5000
