"""Where a history store is and how to connect to it: the default SQLite file, store URLs,
and the engines (SQLite in WAL mode with queued writers, PostgreSQL through psycopg 3).
"""

from __future__ import annotations

import os
import sqlite3
import sys
import time
from pathlib import Path
from typing import Any

import sqlalchemy as sa
from sqlalchemy.engine import Connection, Engine

from bearingdiag.errors import ConfigError, ParameterError

#: Environment variable naming the default store URL.
STORE_ENV = "BEARINGDIAG_STORE"
#: How long an SQLite writer waits for another writer's transaction, in seconds.
SQLITE_BUSY_TIMEOUT_S = 120.0


def default_store_path() -> Path:
    """The default SQLite file: ``history.db`` in the user's data directory for bearingdiag.

    ``$XDG_DATA_HOME/bearingdiag`` (default ``~/.local/share/bearingdiag``) on Linux,
    ``~/Library/Application Support/bearingdiag`` on macOS, ``%LOCALAPPDATA%\\bearingdiag``
    on Windows (the freedesktop.org base-directory and platform conventions).
    """
    if sys.platform == "win32":
        base = Path(os.environ.get("LOCALAPPDATA") or Path.home() / "AppData" / "Local")
    elif sys.platform == "darwin":
        base = Path.home() / "Library" / "Application Support"
    else:
        base = Path(os.environ.get("XDG_DATA_HOME") or Path.home() / ".local" / "share")
    return base / "bearingdiag" / "history.db"


def resolve_url(url: str | None) -> str:
    """The store URL to open.

    ``None`` or ``"default"``: ``$BEARINGDIAG_STORE`` if set, else the SQLite file of
    :func:`default_store_path`. A path ending ``.db``/``.sqlite``/``.sqlite3`` is an SQLite
    file. Anything else must be an SQLAlchemy URL (``sqlite:///x.db``,
    ``postgresql+psycopg://user@host/db``).
    """
    if url is None or url == "default":
        env = os.environ.get(STORE_ENV)
        if env:
            return resolve_url(env)
        return f"sqlite:///{default_store_path()}"
    if "://" not in url:
        if url.endswith((".db", ".sqlite", ".sqlite3")):
            return f"sqlite:///{Path(url)}"
        raise ParameterError(
            f"--store {url!r}: give an SQLAlchemy URL (sqlite:///path.db, "
            "postgresql+psycopg://user@host/db) or a .db file"
        )
    return url


def _redact(url: str) -> str:
    try:
        return sa.make_url(url).render_as_string(hide_password=True)
    except Exception:
        return url


def _dialect_insert(name: str) -> Any:
    if name == "sqlite":
        from sqlalchemy.dialects.sqlite import insert
    elif name == "postgresql":
        from sqlalchemy.dialects.postgresql import insert
    else:
        raise ConfigError(f"history store: database {name!r} is not supported (sqlite, postgresql)")
    return insert


def _first_line(exc: BaseException) -> str:
    orig = getattr(exc, "orig", None) or exc
    text = " ".join(str(orig).split())
    return text[:300] or type(exc).__name__


def _wal(cur: Any) -> None:
    """Put an SQLite file in WAL mode, waiting for other processes doing the same.

    The conversion needs exclusive access and SQLite does not run the busy handler for it
    (``PRAGMA journal_mode``, https://sqlite.org/pragma.html#pragma_journal_mode): two
    processes opening one new store at once made one fail with "database is locked". WAL
    is a property of the file, so once any process has converted it there is nothing to do;
    until then a conversion refused as busy or locked is retried for up to
    ``SQLITE_BUSY_TIMEOUT_S``. A connection that cannot use WAL keeps the mode SQLite gives it.
    """
    deadline = time.monotonic() + SQLITE_BUSY_TIMEOUT_S
    pause_s = 0.005
    while True:
        try:
            mode = cur.execute("PRAGMA journal_mode").fetchone()[0]
            if str(mode).lower() == "wal":
                return
            # answered without an error, the mode is final: WAL, or what a connection that
            # cannot use WAL keeps (an in-memory database, ``nolock=1``, the unix-none VFS)
            cur.execute("PRAGMA journal_mode=WAL")
            return
        except sqlite3.OperationalError as exc:
            if "locked" not in str(exc) and "busy" not in str(exc):
                raise
        if time.monotonic() > deadline:
            raise sqlite3.OperationalError("database is locked (WAL conversion)")
        time.sleep(pause_s)
        pause_s = min(2 * pause_s, 0.1)


def _engine(url: str) -> Engine:
    try:
        u = sa.make_url(url)
    except sa.exc.ArgumentError:
        raise ParameterError(f"--store {url!r} is not a database URL") from None
    backend = u.get_backend_name()
    if backend == "sqlite":
        db = u.database or ""
        if db and db != ":memory:":
            folder = Path(db).expanduser().parent
            try:
                folder.mkdir(parents=True, exist_ok=True)
            except OSError as exc:
                raise ConfigError(
                    f"history store {db}: cannot create its folder ({exc.strerror or exc})"
                ) from None
        engine = sa.create_engine(u, connect_args={"timeout": SQLITE_BUSY_TIMEOUT_S})

        @sa.event.listens_for(engine, "connect")
        def _on_connect(dbapi_conn: Any, _rec: Any) -> None:
            # SQLAlchemy issues BEGIN itself (below); pysqlite must not start its own
            dbapi_conn.isolation_level = None
            cur = dbapi_conn.cursor()
            cur.execute(f"PRAGMA busy_timeout={int(SQLITE_BUSY_TIMEOUT_S * 1000)}")
            _wal(cur)  # readers never block the one writer
            cur.execute("PRAGMA synchronous=NORMAL")  # WAL: durable against a killed process
            cur.execute("PRAGMA foreign_keys=ON")
            cur.close()

        @sa.event.listens_for(engine, "begin")
        def _on_begin(conn: Connection) -> None:
            # a writer takes the lock up front, so two writers queue instead of deadlocking
            write = conn.get_execution_options().get("bd_write", False)
            conn.exec_driver_sql("BEGIN IMMEDIATE" if write else "BEGIN")

        return engine
    if backend == "postgresql":
        if u.drivername == "postgresql":  # SQLAlchemy's default driver is psycopg2; we ship 3
            u = u.set(drivername="postgresql+psycopg")
        elif u.get_driver_name() != "psycopg":
            raise ParameterError(f"--store: use postgresql+psycopg://, got {u.drivername}")
        try:
            return sa.create_engine(u, pool_pre_ping=True)
        except ImportError as exc:
            raise ConfigError(f"history store: PostgreSQL driver missing ({exc})") from None
    raise ParameterError(
        f"--store {_redact(url)}: database {backend!r} is not supported (sqlite, postgresql)"
    )
