"""The history store: schema and migrations, upsert by content + settings, SQLite/PostgreSQL
parity, consistency after kill -9, concurrent writers."""

from __future__ import annotations

import dataclasses
import os
import signal
import subprocess
import sys
import textwrap
import time
import uuid
from pathlib import Path

import numpy as np
import pytest
import sqlalchemy as sa

from bearingdiag.errors import ConfigError, ParameterError
from bearingdiag.history import store as hs
from bearingdiag.history.records import record_from_result
from bearingdiag.history.store import HistoryStore, resolve_url
from bearingdiag.history.trend import trend_asset

sys.path.insert(0, str(Path(__file__).parent))
from history_docs import record, result_doc
from pg_server import PostgresUnavailable, throwaway_postgres


@pytest.fixture(scope="module")
def pg_server():
    try:
        with throwaway_postgres() as url:
            yield url
    except PostgresUnavailable as exc:
        pytest.skip(f"no PostgreSQL server for the parity tests: {exc}")


def _fresh_pg_db(server_url: str) -> str:
    name = "t_" + uuid.uuid4().hex[:12]
    eng = sa.create_engine(server_url, isolation_level="AUTOCOMMIT")
    with eng.connect() as c:
        c.execute(sa.text(f"CREATE DATABASE {name}"))
    eng.dispose()
    return server_url.rsplit("/", 1)[0] + "/" + name


@pytest.fixture(params=["sqlite", "postgresql"])
def store_url(request, tmp_path: Path) -> str:
    if request.param == "sqlite":
        return f"sqlite:///{tmp_path / 'h.db'}"
    return _fresh_pg_db(request.getfixturevalue("pg_server"))


def _record_of(doc: dict, i: int, letter: str):
    """The stored record of a hand-made result document, at point "left" of axle-1."""
    return record_from_result(
        doc,
        asset="axle-1",
        point="left",
        recorded_at_utc=record(i).recorded_at_utc,
        recorded_at_source="sidecar",
        file=f"{letter}.wav",
        content_sha256=letter * 64,
        settings={},
    )


def test_same_recording_and_settings_update_never_duplicate(store_url: str) -> None:
    with HistoryStore(store_url) as st:
        first = st.write(record(0, rms_m_s2=0.5))
        again = st.write(record(0, rms_m_s2=0.7))  # same content hash and settings
        assert first.created and not again.created
        assert again.analysis_id == first.analysis_id
        rows = st.analyses("axle-1")
        assert len(rows) == 1
        assert rows[0].rms_m_s2 == pytest.approx(0.7)  # the result's m/s², kept in SI
        doc2 = result_doc(rms_m_s2=0.9)  # schema 2 names the unit in the key
        doc2["indicators"] = {"rms_m_s2": 0.9, "peak_m_s2": 3.6, "kurtosis": 3.0}
        rec2 = _record_of(doc2, 1, "b")
        assert rec2.rms_m_s2 == 0.9 and rec2.peak_m_s2 == 3.6
        assert len(st.families("axle-1")) == 4  # replaced, not appended
        other = dataclasses.replace(record(0), settings_sha256="0" * 64)
        assert st.write(other).created  # other settings: another analysis
        assert st.count("axle-1") == 2
        assert st.check() == []


def test_a_document_with_both_the_legacy_and_the_unit_named_key_is_stored_once(
    tmp_path: Path,
) -> None:
    # a result/2 document that also carries a result/1 "rms": one indicator row, the named one
    doc = result_doc(rms_m_s2=0.9)
    doc["indicators"] = {"rms_m_s2": 0.9, "rms": 0.4, "peak_m_s2": 3.6, "kurtosis": 3.0}
    rec = _record_of(doc, 0, "a")
    names = [i.name for i in rec.indicators]
    assert names.count("rms_m_s2") == 1 and rec.rms_m_s2 == 0.9
    with HistoryStore(f"sqlite:///{tmp_path / 'h.db'}") as st:
        aid = st.write(rec).analysis_id
        assert [i.value for i in st.indicators(aid) if i.name == "rms_m_s2"] == [0.9]


def test_sqlite_is_in_wal_mode_and_default_store_lives_in_the_data_dir(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path / "xdg"))
    monkeypatch.delenv(hs.STORE_ENV, raising=False)
    assert resolve_url(None) == f"sqlite:///{tmp_path / 'xdg' / 'bearingdiag' / 'history.db'}"
    monkeypatch.setenv(hs.STORE_ENV, str(tmp_path / "env.db"))
    assert resolve_url("default") == f"sqlite:///{tmp_path / 'env.db'}"
    with HistoryStore(str(tmp_path / "w.db")) as st:
        with st.engine.connect() as c:
            assert c.exec_driver_sql("PRAGMA journal_mode").scalar() == "wal"
    with pytest.raises(ParameterError):
        resolve_url("not a url")
    with pytest.raises(ParameterError):
        HistoryStore("mysql://x@y/z")


def test_a_v1_store_is_migrated_and_keeps_its_data(tmp_path: Path) -> None:
    url = f"sqlite:///{tmp_path / 'old.db'}"
    eng = sa.create_engine(url)
    with eng.begin() as c:  # what schema version 1 wrote
        hs.schema_version.create(c)
        hs.MIGRATIONS[1][1](c)
        c.execute(
            hs.schema_version.insert().values(version=1, description="v1", applied_at_utc="x")
        )
    eng.dispose()
    assert not sa.inspect(sa.create_engine(url)).has_table("alarms")
    rec = record(3)  # written the v1 way, straight into its tables
    with sa.create_engine(url).begin() as c:
        vals = {k: getattr(rec, k) for k in hs.analyses.c.keys() if hasattr(rec, k) and k != "id"}
        c.execute(hs.analyses.insert().values(**vals, stored_at_utc="2026-01-01T00:00:00.000000Z"))
    with HistoryStore(url) as st:
        assert st.schema_version() == hs.SCHEMA_VERSION == 2
        assert st.count() == 1 and st.analyses("axle-1")[0].recorded_at_utc == rec.recorded_at_utc
        assert sa.inspect(st.engine).has_table("alarms")
        with st.engine.connect() as c:
            versions = c.execute(sa.select(hs.schema_version.c.version)).scalars().all()
        assert sorted(versions) == [1, 2]


def test_a_store_from_a_newer_bearingdiag_is_refused(tmp_path: Path) -> None:
    url = f"sqlite:///{tmp_path / 'new.db'}"
    HistoryStore(url).close()
    with sa.create_engine(url).begin() as c:
        c.execute(
            hs.schema_version.insert().values(version=99, description="future", applied_at_utc="x")
        )
    with pytest.raises(ConfigError, match="schema version 99"):
        HistoryStore(url)


def _series(st: HistoryStore) -> None:
    rng = np.random.default_rng(7)
    for i in range(40):
        grow = 1.0 if i < 25 else float(np.exp(0.25 * (i - 25)))
        for point in ("left", "right"):
            st.write(
                record(
                    i,
                    point=point,
                    rms_m_s2=float(0.5 * np.exp(0.05 * rng.standard_normal()) * grow),
                    env_kurtosis=float(3 * np.exp(0.05 * rng.standard_normal())),
                    margins_db={"outer": float(5 + rng.standard_normal() + (i > 25) * (i - 25))},
                    rpm=[1200.0, 1800.0][i % 2],
                )
            )
    st.mark_baseline("axle-1", point="right", first_n=6)


def test_the_same_queries_give_the_same_answers_on_sqlite_and_postgresql(
    tmp_path: Path, pg_server: str
) -> None:
    answers = []
    for url in (f"sqlite:///{tmp_path / 'p.db'}", _fresh_pg_db(pg_server)):
        with HistoryStore(url) as st:
            _series(st)
            trend = trend_asset(st, "axle-1")
            answers.append(
                (
                    st.analyses("axle-1"),
                    st.analyses("axle-1", "right"),
                    st.families("axle-1"),
                    st.assets(),
                    [dataclasses.replace(m, marked_at_utc="") for m in st.baseline_marks("axle-1")],
                    trend.to_dict() | {"baseline_source": ""},
                    st.indicators(1),
                    st.result_document(5),
                )
            )
    assert answers[0][0] and answers[0][5]["points"][0]["first_alarm"] is not None
    for a, b in zip(answers[0], answers[1], strict=True):
        assert a == b


# --------------------------------------------------------------------------------------------
# crash safety and concurrency (separate processes: what a batch or two batches do)

_WRITER = textwrap.dedent(
    """
    import sys, time
    sys.path.insert(0, {tests!r})
    from history_docs import record
    from bearingdiag.history.store import HistoryStore
    st = HistoryStore({url!r})
    for i in range({start}, {stop}):
        st.write(record(i, point={point!r}))
        if {pause}:
            time.sleep({pause})
    """
)


def _writer(url: str, start: int, stop: int, point: str = "left", pause: float = 0.0):
    code = _WRITER.format(
        tests=str(Path(__file__).parent), url=url, start=start, stop=stop, point=point, pause=pause
    )
    return subprocess.Popen([sys.executable, "-c", code], start_new_session=True)


def test_kill_9_mid_writing_leaves_a_consistent_store_and_a_rerun_completes_it(
    tmp_path: Path,
) -> None:
    url = f"sqlite:///{tmp_path / 'k.db'}"
    HistoryStore(url).close()
    proc = _writer(url, 0, 400)
    try:
        deadline = time.monotonic() + 60
        with HistoryStore(url) as st:
            while st.count() < 30 and time.monotonic() < deadline and proc.poll() is None:
                time.sleep(0.02)
        assert proc.poll() is None, "the writer finished before it could be killed"
        os.killpg(proc.pid, signal.SIGKILL)
    finally:
        proc.wait()
    with HistoryStore(url) as st:
        n = st.count()
        assert 30 <= n < 400
        assert st.check() == []
        assert len(st.families("axle-1")) == 4 * n  # no analysis without its families
    rerun = _writer(url, 0, 400)
    assert rerun.wait(timeout=180) == 0
    with HistoryStore(url) as st:
        assert st.count() == 400 and st.check() == []


def test_two_writers_on_one_sqlite_file_both_finish_with_every_record(tmp_path: Path) -> None:
    url = f"sqlite:///{tmp_path / 'c.db'}"
    HistoryStore(url).close()
    procs = [_writer(url, 0, 150, point="left"), _writer(url, 0, 150, point="right")]
    assert [p.wait(timeout=180) for p in procs] == [0, 0]
    with HistoryStore(url) as st:
        assert len(st.analyses("axle-1", "left")) == 150
        assert len(st.analyses("axle-1", "right")) == 150
        assert st.check() == []


def test_opening_a_new_sqlite_store_waits_for_another_process_holding_the_file(
    tmp_path: Path,
) -> None:
    # SQLite converts a file to WAL only with exclusive access and does not run the busy
    # handler for it: a store opened while another process was writing to the new file failed
    # at once with "database is locked" (two batches starting together on one new store; the
    # flaky test_two_batches_on_one_sqlite_store_at_once_both_finish). It must wait like every
    # other write does.
    import sqlite3
    import threading

    path = tmp_path / "new.db"
    holder = sqlite3.connect(path, isolation_level=None, check_same_thread=False)
    holder.execute("CREATE TABLE first_writer(x)")  # a new file, still in rollback mode
    holder.execute("BEGIN")
    holder.execute("INSERT INTO first_writer VALUES (1)")  # a writer mid-transaction
    release = threading.Timer(0.5, holder.execute, args=("COMMIT",))
    release.start()
    try:
        with HistoryStore(f"sqlite:///{path}") as st:
            assert st.count() == 0
            with st.engine.connect() as conn:
                assert conn.exec_driver_sql("PRAGMA journal_mode").scalar() == "wal"
    finally:
        release.join()
        holder.close()


def test_a_store_that_cannot_use_wal_opens_in_the_mode_sqlite_gives_it(tmp_path: Path) -> None:
    # nolock=1 cannot use WAL: SQLite answers the unchanged mode without an error. That is
    # final, not a lock to wait for (review22 finding 2: the open spun for the busy timeout).
    url = f"sqlite:///file:{tmp_path / 'nolock.db'}?nolock=1&uri=true"
    with HistoryStore(url) as st:
        assert st.count() == 0
        with st.engine.connect() as conn:
            assert conn.exec_driver_sql("PRAGMA journal_mode").scalar() != "wal"
