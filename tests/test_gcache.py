"""The severity cache's key is semantic and the entries a plain analysis of the sample
recordings needs ship with the package (issue 16.5).

The key holds the simulator's model version and every parameter, not a hash of the source
text: a changed model version misses every entry, and the shipped entries are exactly what a
fresh simulation gives.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

import bearingdiag.sim.params as sim_params
from bearingdiag.bearing.geometry import load_bearing
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.diagnose.severity import cache as gcache
from bearingdiag.diagnose.severity import transmission as tr
from bearingdiag.diagnose.severity.cache import CacheCounters, GCache
from bearingdiag.io import read

REPO = Path(__file__).resolve().parents[1]
SAMPLES = REPO / "sample_data"
B = load_bearing("skf-6205")


def _shipped() -> list[Path]:
    return sorted(gcache.SHIPPED_DIR.glob("*.json"))


def _factor(store: GCache) -> CacheCounters:
    c = CacheCounters()
    tr.transmission_factor(
        B, 1797.0, "outer", 30.0, bearing_load_n=1032.0, spread=False, cache=store, counters=c
    )
    return c


def test_a_changed_model_version_misses_every_entry(tmp_path, monkeypatch):
    store = GCache(tmp_path, shipped=False)
    first = _factor(store)
    assert first.simulations == 2
    assert _factor(store).simulations == 0  # the same model: every entry hit
    monkeypatch.setattr(sim_params, "MODEL_VERSION", sim_params.MODEL_VERSION + "-changed")
    again = _factor(store)
    assert again.simulations == 2 and again.hits == 0


def test_an_entry_verified_before_is_checked_again_once_it_changes(tmp_path):
    """A lookup does not re-parse an entry file this process verified and that has not changed
    since (issue 16); a file changed afterwards is checked again, and a corrupt one is caught
    even when its new modification time is as old as the one verified."""
    store = GCache(tmp_path, shipped=False)
    assert _factor(store).simulations == 2
    files = store.entries()
    old = 1_000_000_000  # 2001: long settled
    for p in files:
        os.utime(p, ns=(old, old))
    assert _factor(store).hits == 2  # verified (and remembered)
    key = files[0].stem
    inputs = json.loads(files[0].read_text(encoding="utf-8"))["inputs"]
    v1, _ = store.get(key, inputs)
    v1["g"] = -1.0  # a caller's copy: the remembered value is not changed by it
    assert store.get(key, inputs)[0]["g"] != -1.0
    doc = json.loads(files[0].read_text(encoding="utf-8"))
    doc["value"]["g"] *= 2.0  # well-formed, wrong: the checksum must catch it
    files[0].write_text(json.dumps(doc), encoding="utf-8")
    os.utime(files[0], ns=(old + 1, old + 1))
    again = _factor(store)
    assert (again.corrupt, again.simulations) == (1, 1)


def test_the_verified_entries_stay_bounded_and_still_hit(tmp_path, monkeypatch):
    """The process-wide memory of verified entries is bounded (emptied when full): a batch over
    many records does not grow it without limit, and a forgotten entry is verified again from
    its file (a hit, not a simulation)."""
    monkeypatch.setattr(gcache, "_VERIFIED", {})
    monkeypatch.setattr(gcache, "_VERIFIED_MAX", 1)
    store = GCache(tmp_path, shipped=False)
    assert _factor(store).simulations == 2
    old = 1_000_000_000  # 2001: long settled, so remembered as verified
    for p in store.entries():
        os.utime(p, ns=(old, old))
    for _ in range(3):
        c = _factor(store)
        assert (c.hits, c.simulations, c.corrupt) == (2, 0, 0)
        assert len(gcache._VERIFIED) <= 1


def test_the_shipped_entries_are_valid_and_of_the_current_model():
    files = _shipped()
    assert files, "no shipped entries: run python scripts/make_gcache.py"
    for p in files:
        doc = json.loads(p.read_text(encoding="utf-8"))
        key, inputs = doc["key"], doc["inputs"]
        assert p.name == f"{key}.json" and key == gcache.make_key(inputs)
        assert gcache._valid_value(p.read_bytes(), key, inputs) == doc["value"]
        assert inputs["sim_model"] == sim_params.MODEL_VERSION, "remake: scripts/make_gcache.py"
        assert inputs["g_model"] == tr.G_MODEL_VERSION, "remake: scripts/make_gcache.py"


def test_a_shipped_entry_equals_a_fresh_simulation():
    doc = json.loads(_shipped()[0].read_text(encoding="utf-8"))
    inputs = doc["inputs"]
    geometry = B.model_dump(
        mode="json", exclude={"name", "designation", "manufacturer", "source", "notes"}
    )
    assert json.loads(gcache._canonical(geometry)) == inputs["bearing"]
    fresh = tr._simulate_g(inputs, B)
    for name in ("g", "g_carrier", "g_normalised", "dc", "bearing_load_n"):
        assert fresh[name] == pytest.approx(doc["value"][name], rel=1e-9), name


def test_a_plain_analysis_of_every_sample_runs_no_simulation(tmp_path, monkeypatch):
    """Every key the current model computes for the samples is shipped, and every shipped
    entry is one of them: a stale entry (a preset, the clearance model or the severity
    configuration changed the inputs without a model-version bump) fails here."""
    monkeypatch.setenv(gcache.CACHE_ENV, str(tmp_path))
    monkeypatch.delenv(gcache.SHIPPED_ENV, raising=False)
    asked: set[str] = set()
    get = GCache.get

    def recording_get(self, key, inputs):
        assert key == gcache.make_key(inputs)
        asked.add(key)
        return get(self, key, inputs)

    monkeypatch.setattr(GCache, "get", recording_get)
    for wav in sorted(SAMPLES.glob("*.wav")):
        res = analyze(read(wav))
        assert res.timings_s.get("severity_simulations", 0.0) == 0.0, wav.name
    assert not list(tmp_path.rglob("*.json"))
    shipped = {p.stem for p in _shipped()}
    assert asked, "the samples' analyses asked the cache for nothing"
    assert asked <= shipped, f"not shipped: {sorted(asked - shipped)}"
    assert shipped <= asked, (
        f"shipped but not what the current model asks for: {sorted(shipped - asked)}; "
        "remake: scripts/make_gcache.py"
    )


def test_readmes_main_command_on_a_fresh_machine_writes_no_cache_entry(tmp_path):
    env = {k: v for k, v in os.environ.items() if k != gcache.SHIPPED_ENV}
    env[gcache.CACHE_ENV] = str(tmp_path)
    cmd = [sys.executable, "-m", "bearingdiag", "analyze", str(SAMPLES / "outer.wav"), "--json"]
    r = subprocess.run(cmd, env=env, cwd=REPO, capture_output=True, text=True, check=False)
    assert r.returncode == 0, r.stderr
    sev = json.loads(r.stdout)["severity"]
    assert sev["transmission_factor"]["method"] == "simulator"
    assert not list(tmp_path.rglob("*.json"))  # every G came from the shipped entries
    # and with them ignored, the same command simulates and fills the cache
    env[gcache.SHIPPED_ENV] = "0"
    r2 = subprocess.run(cmd, env=env, cwd=REPO, capture_output=True, text=True, check=False)
    assert r2.returncode == 0, r2.stderr
    _assert_same(json.loads(r2.stdout)["severity"], sev)
    assert list(tmp_path.rglob("*.json"))


def _assert_same(a, b, where="severity"):
    """Equal JSON, numbers to 1e-8: a simulated G repeats bit for bit on one machine, but the
    shipped entries may come from another CPU, whose vectorised fastmath kernel rounds
    differently (~1e-11)."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and a.keys() == b.keys(), where
        for k in a:
            _assert_same(a[k], b[k], f"{where}.{k}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), where
        for i, (u, v) in enumerate(zip(a, b, strict=True)):
            _assert_same(u, v, f"{where}[{i}]")
    elif isinstance(a, float) and not isinstance(a, bool):
        assert b == pytest.approx(a, rel=1e-8, abs=1e-12), where
    else:
        assert a == b, where
