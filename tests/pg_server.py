"""A throwaway PostgreSQL server for the history tests (initdb in a temporary folder).

Root cannot run postgres, so as root the server runs as an unprivileged system user
(``bearingdiag-pg``, created when missing). Anything that stops the server from starting becomes
a skip reason, never a failure: the tests that need it say why they did not run.
"""

from __future__ import annotations

import contextlib
import glob
import os
import shutil
import socket
import subprocess
import tempfile
from collections.abc import Iterator

PG_USER = "bearingdiag-pg"


class PostgresUnavailable(RuntimeError):
    """Why no server could be started."""


def _bin(name: str) -> str:
    found = shutil.which(name)
    if found:
        return found
    cands = sorted(glob.glob(f"/usr/lib/postgresql/*/bin/{name}"))
    if cands:
        return cands[-1]
    raise PostgresUnavailable(f"{name} not found (install the postgresql package)")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _as_user(cmd: list[str]) -> list[str]:
    if os.geteuid() != 0:
        return cmd
    if subprocess.run(["id", "-u", PG_USER], capture_output=True).returncode != 0:
        r = subprocess.run(
            ["useradd", "--system", "--no-create-home", "--shell", "/usr/sbin/nologin", PG_USER],
            capture_output=True,
            text=True,
        )
        if r.returncode != 0:
            raise PostgresUnavailable(f"cannot create user {PG_USER}: {r.stderr.strip()}")
    runner = shutil.which("runuser") or shutil.which("setpriv")
    if runner is None:
        raise PostgresUnavailable("running as root without runuser/setpriv")
    if runner.endswith("runuser"):
        return [runner, "-u", PG_USER, "--", *cmd]
    uid = subprocess.run(["id", "-u", PG_USER], capture_output=True, text=True).stdout.strip()
    return [runner, f"--reuid={uid}", f"--regid={uid}", "--clear-groups", *cmd]


@contextlib.contextmanager
def throwaway_postgres() -> Iterator[str]:
    """Start a server on a free loopback port; yield its ``postgresql+psycopg://`` URL."""
    initdb, pg_ctl = _bin("initdb"), _bin("pg_ctl")
    try:
        import psycopg  # noqa: F401
    except ImportError as exc:
        raise PostgresUnavailable(f"psycopg missing ({exc})") from None
    top = tempfile.mkdtemp(prefix="bd-pg-")
    data = os.path.join(top, "data")
    os.chmod(top, 0o755)
    if os.geteuid() == 0:
        _as_user(["true"])  # creates the user
        shutil.chown(top, PG_USER, PG_USER)
    port = _free_port()
    started = False
    try:
        r = subprocess.run(
            _as_user([initdb, "-D", data, "-A", "trust", "-U", "postgres", "-E", "UTF8"]),
            capture_output=True,
            text=True,
            timeout=120,
        )
        if r.returncode != 0:
            raise PostgresUnavailable(f"initdb failed: {r.stderr.strip()[-300:]}")
        opts = f"-p {port} -k {top} -c listen_addresses=127.0.0.1 -c fsync=off"
        r = subprocess.run(
            _as_user(
                [
                    pg_ctl,
                    "-D",
                    data,
                    "-o",
                    opts,
                    "-l",
                    os.path.join(top, "log"),
                    "-w",
                    "-t",
                    "60",
                    "start",
                ]
            ),
            capture_output=True,
            text=True,
            timeout=90,
        )
        if r.returncode != 0:
            raise PostgresUnavailable(f"pg_ctl start failed: {r.stderr.strip()[-300:]}")
        started = True
        yield f"postgresql+psycopg://postgres@127.0.0.1:{port}/postgres"
    except subprocess.TimeoutExpired as exc:
        raise PostgresUnavailable(f"postgres timed out ({exc.cmd[0]})") from None
    finally:
        if started:
            subprocess.run(
                _as_user([pg_ctl, "-D", data, "-m", "immediate", "-w", "stop"]),
                capture_output=True,
                timeout=60,
            )
        shutil.rmtree(top, ignore_errors=True)
