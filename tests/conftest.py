"""Shared fixtures: where the real benchmark recordings live, temporary folders."""

from __future__ import annotations

import atexit
import os
import shutil
import tempfile
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[1]

# Simulated transmission factors are cached on disk: the test session always works in a cache
# of its own (subprocess CLI tests inherit the variable), never in the user's or a shared one
# named by an inherited $BEARINGDIAG_CACHE, which a test that clears or corrupts entries would
# otherwise empty for the next real run.
os.environ["BEARINGDIAG_CACHE"] = tempfile.mkdtemp(prefix="bearingdiag-test-cache-")
atexit.register(shutil.rmtree, os.environ["BEARINGDIAG_CACHE"], ignore_errors=True)


def _real_data_dir() -> Path:
    env = os.environ.get("BEARINGDIAG_REAL_DATA")
    if env:
        return Path(env)
    return REPO_ROOT.parent / "shared" / "data" / "real"


REAL_DATA = _real_data_dir()


@pytest.fixture(scope="session")
def real_data_dir() -> Path:
    """The folder of real recordings (../shared/data/real); skips the test when absent."""
    if not (REAL_DATA / "index.csv").is_file():
        pytest.skip(f"real recordings not found at {REAL_DATA} (set BEARINGDIAG_REAL_DATA)")
    return REAL_DATA


@pytest.fixture
def kernel_vs_twin():
    """Run the numba RK4 kernel and its vectorised NumPy twin from a problem's static state
    and assert they agree (final state to 1e-9 relative, outputs to 1e-9 of their largest
    value): ``check(pb, n_steps)`` returns the kernel's (final state, outputs, contact loads).
    One copy of the comparison the simulator's tests make (physics.md §6: the twin is the
    reference the kernel is held to)."""
    import numpy as np

    from bearingdiag.sim import model, model_np

    def check(pb, n_steps: int):
        out = np.empty((n_steps, model.N_OUT))
        outq = np.empty((n_steps, int(pb.par[model.N_BALLS])))
        y_nb = model.integrate_rk4(pb.y0, pb.par, pb.zeta, pb.dt, n_steps, out, outq, True, 0)
        y_np, out_np = model_np.integrate_rk4_np(pb.y0, pb.par, pb.zeta, pb.dt, n_steps)
        np.testing.assert_allclose(y_nb, y_np, rtol=1e-9, atol=1e-18)
        scale = np.abs(out_np).max(axis=0)
        np.testing.assert_allclose(out, out_np, rtol=0, atol=1e-9 * scale.max())
        return y_nb, out, outq

    return check


@pytest.fixture
def multiplicity_spy(monkeypatch):
    """Record what ``band_chain.with_multiplicity`` returns (the last step of a band's family
    rule chain) while the test runs: yields the list the spy appends each result to."""
    from bearingdiag.diagnose import band_chain

    got: list = []
    orig = band_chain.with_multiplicity

    def spy(ev, *a, **kw):
        out = orig(ev, *a, **kw)
        got.append(out)
        return out

    monkeypatch.setattr(band_chain, "with_multiplicity", spy)
    return got
