"""The asset-history store: an SQLAlchemy 2 Core schema with a version table and migrations.

SQLite by default (a file in the user's data directory, WAL mode), PostgreSQL by URL
(``postgresql+psycopg://user@host/db``); the same code and queries serve both, as MLflow's
tracking store does. One write is one transaction, so a killed process leaves the store as it
was before or after that write; re-storing a recording with the same content and settings
updates its row instead of adding one.
"""

from __future__ import annotations

import json
import os
import sys
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import sqlalchemy as sa
from sqlalchemy.engine import Connection, Engine

from bearingdiag.errors import ConfigError, ParameterError
from bearingdiag.history.records import (
    AnalysisRecord,
    FamilyRow,
    IndicatorValue,
    now_utc_text,
)

#: The schema version this code writes; older stores are migrated when opened.
SCHEMA_VERSION = 2
#: Environment variable naming the default store URL.
STORE_ENV = "BEARINGDIAG_STORE"
#: How long an SQLite writer waits for another writer's transaction, in seconds.
SQLITE_BUSY_TIMEOUT_S = 120.0

metadata = sa.MetaData()

schema_version = sa.Table(
    "schema_version",
    metadata,
    sa.Column("version", sa.Integer, primary_key=True, autoincrement=False),
    sa.Column("description", sa.Text, nullable=False),
    sa.Column("applied_at_utc", sa.String(32), nullable=False),
)

analyses = sa.Table(
    "analyses",
    metadata,
    sa.Column("id", sa.Integer, primary_key=True, autoincrement=True),
    sa.Column("asset", sa.String(200), nullable=False),
    sa.Column("point", sa.String(200), nullable=False),
    sa.Column("recorded_at_utc", sa.String(32), nullable=False),
    sa.Column("recorded_at_source", sa.String(16), nullable=False),
    sa.Column("file", sa.Text, nullable=False),
    sa.Column("content_sha256", sa.String(64), nullable=False),
    sa.Column("settings_sha256", sa.String(64), nullable=False),
    sa.Column("stored_at_utc", sa.String(32), nullable=False),
    sa.Column("tool_version", sa.String(40), nullable=False),
    sa.Column("rpm", sa.Double),
    sa.Column("radial_load_n", sa.Double),
    sa.Column("axial_load_n", sa.Double),
    sa.Column("verdict", sa.String(16), nullable=False),
    sa.Column("confidence", sa.Double),
    sa.Column("severity_class", sa.String(16)),
    sa.Column("severity_db", sa.Double),
    sa.Column("iso_zone", sa.String(4)),
    sa.Column("rms_m_s2", sa.Double),
    sa.Column("peak_m_s2", sa.Double),
    sa.Column("kurtosis", sa.Double),
    sa.Column("crest_factor", sa.Double),
    sa.Column("envelope_kurtosis", sa.Double),
    sa.Column("velocity_rms_mm_s", sa.Double),
    sa.Column("hints_json", sa.Text),
    sa.Column("settings_json", sa.Text, nullable=False),
    sa.Column("result_json", sa.Text, nullable=False),
    sa.UniqueConstraint("content_sha256", "settings_sha256", name="uq_analyses_content_settings"),
    sa.Index("ix_analyses_asset_point_time", "asset", "point", "recorded_at_utc"),
)

families = sa.Table(
    "families",
    metadata,
    sa.Column("analysis_id", sa.Integer, sa.ForeignKey("analyses.id"), primary_key=True),
    sa.Column("family", sa.String(8), primary_key=True),
    sa.Column("statistic", sa.Double),
    sa.Column("margin_db", sa.Double),
    sa.Column("p_value", sa.Double),
    sa.Column("detected", sa.Boolean, nullable=False),
    sa.Column("expected_hz", sa.Double),
    sa.Column("found_hz", sa.Double),
    sa.Column("line_amplitudes_json", sa.Text, nullable=False),
    sa.Column("line_unit", sa.String(32), nullable=False),
)

indicators = sa.Table(
    "indicators",
    metadata,
    sa.Column("analysis_id", sa.Integer, sa.ForeignKey("analyses.id"), primary_key=True),
    sa.Column("name", sa.String(64), primary_key=True),
    sa.Column("value", sa.Double, nullable=False),
    sa.Column("unit", sa.String(16), nullable=False),
)

baselines = sa.Table(
    "baselines",
    metadata,
    sa.Column("id", sa.Integer, primary_key=True, autoincrement=True),
    sa.Column("asset", sa.String(200), nullable=False),
    sa.Column("point", sa.String(200), nullable=False),  # "" = every point of the asset
    sa.Column("method", sa.String(16), nullable=False),  # first_n | window
    sa.Column("first_n", sa.Integer),
    sa.Column("from_utc", sa.String(32)),
    sa.Column("to_utc", sa.String(32)),
    sa.Column("marked_at_utc", sa.String(32), nullable=False),
    sa.UniqueConstraint("asset", "point", name="uq_baselines_asset_point"),
)

# schema 2: trend alarms are remembered, so a batch can tell a new alarm from a known one
alarms = sa.Table(
    "alarms",
    metadata,
    sa.Column("id", sa.Integer, primary_key=True, autoincrement=True),
    sa.Column("asset", sa.String(200), nullable=False),
    sa.Column("point", sa.String(200), nullable=False),
    sa.Column("indicator", sa.String(64), nullable=False),
    sa.Column("analysis_id", sa.Integer, sa.ForeignKey("analyses.id"), nullable=False),
    sa.Column("recorded_at_utc", sa.String(32), nullable=False),
    sa.Column("value", sa.Double),
    sa.Column("level", sa.Double),
    sa.Column("raised_at_utc", sa.String(32), nullable=False),
    sa.UniqueConstraint("asset", "point", "indicator", "analysis_id", name="uq_alarms"),
)


def _migrate_1(conn: Connection) -> None:
    for t in (analyses, families, indicators, baselines):
        t.create(conn)


def _migrate_2(conn: Connection) -> None:
    alarms.create(conn)


#: version → (description, function); each runs in the transaction that records it.
MIGRATIONS: dict[int, tuple[str, Callable[[Connection], None]]] = {
    1: ("analyses, families, indicators, baselines", _migrate_1),
    2: ("alarms (remembered trend alarms)", _migrate_2),
}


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


@dataclass(frozen=True)
class WriteOutcome:
    """What one :meth:`HistoryStore.write` did."""

    analysis_id: int
    created: bool


@dataclass(frozen=True)
class StoredAnalysis:
    """One analysis as read back (the trended scalars; the result JSON stays in the store)."""

    id: int
    asset: str
    point: str
    recorded_at_utc: str
    recorded_at_source: str
    file: str
    tool_version: str
    rpm: float | None
    radial_load_n: float | None
    verdict: str
    confidence: float | None
    severity_class: str | None
    severity_db: float | None
    iso_zone: str | None
    rms_m_s2: float | None
    peak_m_s2: float | None
    kurtosis: float | None
    crest_factor: float | None
    envelope_kurtosis: float | None
    velocity_rms_mm_s: float | None


@dataclass(frozen=True)
class StoredFamily:
    """One family row as read back."""

    analysis_id: int
    family: str
    statistic: float | None
    margin_db: float | None
    detected: bool


@dataclass(frozen=True)
class BaselineMark:
    """A marked baseline: the first N healthy analyses, or a time window (UTC text)."""

    asset: str
    point: str  # "" = every point of the asset
    method: str
    first_n: int | None
    from_utc: str | None
    to_utc: str | None
    marked_at_utc: str


@dataclass(frozen=True)
class AlarmRow:
    """A remembered trend alarm: the indicator and the analysis at which it was raised."""

    asset: str
    point: str
    indicator: str
    analysis_id: int
    recorded_at_utc: str
    value: float | None
    level: float | None
    raised_at_utc: str


@dataclass(frozen=True)
class AssetSummary:
    """One asset in ``history list``."""

    asset: str
    points: tuple[str, ...]
    n_analyses: int
    first_utc: str
    last_utc: str
    last_verdict: str
    last_severity_class: str | None
    last_alarm_utc: str | None
    last_alarm_indicator: str | None


_ANALYSIS_COLS = [analyses.c[f] for f in StoredAnalysis.__dataclass_fields__]


class HistoryStore:
    """An open asset-history store (one engine; close it, or use it as a context manager).

    Parameters
    ----------
    url : str, optional
        See :func:`resolve_url`. The schema is created or migrated on open.

    Raises
    ------
    ConfigError
        The database cannot be opened, or its schema is newer than this bearingdiag.
    """

    def __init__(self, url: str | None = None) -> None:
        self.url = resolve_url(url)
        self.engine = _engine(self.url)
        try:
            self._migrate()
        except ConfigError:
            self.engine.dispose()
            raise
        except sa.exc.SQLAlchemyError as exc:
            self.engine.dispose()
            raise ConfigError(
                f"history store {_redact(self.url)}: cannot open ({_first_line(exc)})"
            ) from None

    # -- lifecycle --------------------------------------------------------------------------

    def close(self) -> None:
        """Release the connections."""
        self.engine.dispose()

    def __enter__(self) -> HistoryStore:
        return self

    def __exit__(self, *_exc: object) -> None:
        self.close()

    @property
    def dialect(self) -> str:
        """``sqlite`` or ``postgresql``."""
        return self.engine.dialect.name

    def _write_conn(self) -> Connection:
        return self.engine.connect().execution_options(bd_write=True)

    def _migrate(self) -> None:
        with self._write_conn() as conn, conn.begin():
            if self.dialect == "postgresql":  # serialise concurrent first opens
                conn.execute(sa.text("SELECT pg_advisory_xact_lock(4242017)"))
            schema_version.create(conn, checkfirst=True)
            have = conn.execute(sa.select(sa.func.max(schema_version.c.version))).scalar() or 0
            if have > SCHEMA_VERSION:
                raise ConfigError(
                    f"history store {_redact(self.url)} has schema version {have}, newer than "
                    f"this bearingdiag understands ({SCHEMA_VERSION}): upgrade bearingdiag"
                )
            for v in range(have + 1, SCHEMA_VERSION + 1):
                desc, fn = MIGRATIONS[v]
                fn(conn)
                conn.execute(
                    schema_version.insert().values(
                        version=v, description=desc, applied_at_utc=now_utc_text()
                    )
                )

    def schema_version(self) -> int:
        """The store's schema version."""
        with self.engine.connect() as conn:
            return int(conn.execute(sa.select(sa.func.max(schema_version.c.version))).scalar())

    # -- writing ----------------------------------------------------------------------------

    def write(self, rec: AnalysisRecord) -> WriteOutcome:
        """Store one analysis in one transaction; the same content + settings update it.

        Parameters
        ----------
        rec : AnalysisRecord

        Returns
        -------
        WriteOutcome
            The analysis id (kept on update) and whether a new row was created.
        """
        values = {
            k: getattr(rec, k)
            for k in analyses.c.keys()
            if k not in ("id", "stored_at_utc") and hasattr(rec, k)
        }
        values["stored_at_utc"] = now_utc_text()
        with self._write_conn() as conn, conn.begin():
            key = sa.and_(
                analyses.c.content_sha256 == rec.content_sha256,
                analyses.c.settings_sha256 == rec.settings_sha256,
            )
            existing = conn.execute(sa.select(analyses.c.id).where(key)).scalar()
            ins = _dialect_insert(self.dialect)(analyses).values(**values)
            upd = {k: ins.excluded[k] for k in values if k not in ("content_sha256",)}
            stmt = ins.on_conflict_do_update(
                index_elements=["content_sha256", "settings_sha256"], set_=upd
            ).returning(analyses.c.id)
            aid = int(conn.execute(stmt).scalar_one())
            conn.execute(families.delete().where(families.c.analysis_id == aid))
            conn.execute(indicators.delete().where(indicators.c.analysis_id == aid))
            if rec.families:
                conn.execute(families.insert(), [_family_values(aid, f) for f in rec.families])
            if rec.indicators:
                conn.execute(
                    indicators.insert(), [_indicator_values(aid, i) for i in rec.indicators]
                )
        return WriteOutcome(analysis_id=aid, created=existing is None)

    def write_many(self, recs: Iterable[AnalysisRecord]) -> list[WriteOutcome]:
        """:meth:`write` each record (each its own transaction)."""
        return [self.write(r) for r in recs]

    def mark_baseline(
        self,
        asset: str,
        *,
        point: str = "",
        first_n: int | None = None,
        from_utc: str | None = None,
        to_utc: str | None = None,
    ) -> BaselineMark:
        """Mark an asset's (or one point's) baseline: its first N healthy analyses or a window.

        Raises
        ------
        ParameterError
            Neither or both forms, N < 2, or an empty window.
        """
        window = from_utc is not None or to_utc is not None
        if (first_n is None) == (not window):
            raise ParameterError("give either --first N or --from/--to for the baseline")
        if first_n is not None and first_n < 2:
            raise ParameterError(f"--first must be at least 2, got {first_n}")
        if from_utc is not None and to_utc is not None and to_utc < from_utc:
            raise ParameterError(f"baseline window ends ({to_utc}) before it starts ({from_utc})")
        mark = BaselineMark(
            asset=asset,
            point=point,
            method="first_n" if first_n is not None else "window",
            first_n=first_n,
            from_utc=from_utc,
            to_utc=to_utc,
            marked_at_utc=now_utc_text(),
        )
        with self._write_conn() as conn, conn.begin():
            conn.execute(
                baselines.delete().where(
                    sa.and_(baselines.c.asset == asset, baselines.c.point == point)
                )
            )
            conn.execute(baselines.insert().values(**mark.__dict__))
        return mark

    def remember_alarms(self, found: Sequence[AlarmRow]) -> list[AlarmRow]:
        """Record trend alarms; return those not known before (the *new* ones)."""
        if not found:
            return []
        new: list[AlarmRow] = []
        with self._write_conn() as conn, conn.begin():
            for a in found:
                known = conn.execute(
                    sa.select(alarms.c.id).where(
                        sa.and_(
                            alarms.c.asset == a.asset,
                            alarms.c.point == a.point,
                            alarms.c.indicator == a.indicator,
                            alarms.c.analysis_id == a.analysis_id,
                        )
                    )
                ).scalar()
                if known is None:
                    conn.execute(alarms.insert().values(**a.__dict__))
                    new.append(a)
        return new

    # -- reading ----------------------------------------------------------------------------

    def analyses(self, asset: str, point: str | None = None) -> list[StoredAnalysis]:
        """An asset's analyses, ordered by point, recording time and id."""
        q = sa.select(*_ANALYSIS_COLS).where(analyses.c.asset == asset)
        if point is not None:
            q = q.where(analyses.c.point == point)
        q = q.order_by(analyses.c.point, analyses.c.recorded_at_utc, analyses.c.id)
        with self.engine.connect() as conn:
            return [StoredAnalysis(*r) for r in conn.execute(q).all()]

    def families(self, asset: str) -> list[StoredFamily]:
        """The family rows of an asset's analyses, ordered by analysis id and family."""
        q = (
            sa.select(
                families.c.analysis_id,
                families.c.family,
                families.c.statistic,
                families.c.margin_db,
                families.c.detected,
            )
            .join(analyses, analyses.c.id == families.c.analysis_id)
            .where(analyses.c.asset == asset)
            .order_by(families.c.analysis_id, families.c.family)
        )
        with self.engine.connect() as conn:
            return [StoredFamily(r[0], r[1], r[2], r[3], bool(r[4])) for r in conn.execute(q)]

    def margins(self, asset: str) -> list[tuple[int, dict[str, float | None]]]:
        """Each analysis's family margins (dB) in one row: ``(analysis_id, {family: margin})``.

        One pivoting query (conditional aggregation, the same SQL on SQLite and PostgreSQL)
        instead of one row per family: what the trend reads.
        """
        fams = ("outer", "inner", "ball", "cage")
        cols = [
            sa.func.max(sa.case((families.c.family == f, families.c.margin_db))).label(f)
            for f in fams
        ]
        q = (
            sa.select(families.c.analysis_id, *cols)
            .join(analyses, analyses.c.id == families.c.analysis_id)
            .where(analyses.c.asset == asset)
            .group_by(families.c.analysis_id)
            .order_by(families.c.analysis_id)
        )
        with self.engine.connect() as conn:
            return [(r[0], dict(zip(fams, r[1:], strict=True))) for r in conn.execute(q).all()]

    def indicators(self, analysis_id: int) -> list[IndicatorValue]:
        """All scalar indicators of one analysis."""
        q = (
            sa.select(indicators.c.name, indicators.c.value, indicators.c.unit)
            .where(indicators.c.analysis_id == analysis_id)
            .order_by(indicators.c.name)
        )
        with self.engine.connect() as conn:
            return [IndicatorValue(*r) for r in conn.execute(q)]

    def result_document(self, analysis_id: int) -> dict[str, Any]:
        """The full result JSON of one analysis."""
        with self.engine.connect() as conn:
            text = conn.execute(
                sa.select(analyses.c.result_json).where(analyses.c.id == analysis_id)
            ).scalar()
        if text is None:
            raise ParameterError(f"no analysis with id {analysis_id}")
        return json.loads(text)

    def count(self, asset: str | None = None) -> int:
        """Number of stored analyses (of one asset)."""
        q = sa.select(sa.func.count()).select_from(analyses)
        if asset is not None:
            q = q.where(analyses.c.asset == asset)
        with self.engine.connect() as conn:
            return int(conn.execute(q).scalar_one())

    def has_asset(self, asset: str) -> bool:
        """Whether any analysis of ``asset`` is stored."""
        q = sa.select(analyses.c.id).where(analyses.c.asset == asset).limit(1)
        with self.engine.connect() as conn:
            return conn.execute(q).first() is not None

    def baseline_marks(self, asset: str) -> list[BaselineMark]:
        """The marked baselines of an asset (point ``""`` = all its points)."""
        cols = [baselines.c[f] for f in BaselineMark.__dataclass_fields__]
        q = sa.select(*cols).where(baselines.c.asset == asset).order_by(baselines.c.point)
        with self.engine.connect() as conn:
            return [BaselineMark(*r) for r in conn.execute(q)]

    def alarms(self, asset: str | None = None) -> list[AlarmRow]:
        """Remembered trend alarms, ordered by asset, recording time, point and indicator."""
        cols = [alarms.c[f] for f in AlarmRow.__dataclass_fields__]
        q = sa.select(*cols)
        if asset is not None:
            q = q.where(alarms.c.asset == asset)
        q = q.order_by(alarms.c.asset, alarms.c.recorded_at_utc, alarms.c.point, alarms.c.indicator)
        with self.engine.connect() as conn:
            return [AlarmRow(*r) for r in conn.execute(q)]

    def assets(self) -> list[AssetSummary]:
        """Every asset with its count, time span, last verdict and last remembered alarm."""
        a = analyses
        agg = (
            sa.select(
                a.c.asset,
                sa.func.count().label("n"),
                sa.func.min(a.c.recorded_at_utc).label("first"),
                sa.func.max(a.c.recorded_at_utc).label("last"),
            )
            .group_by(a.c.asset)
            .order_by(a.c.asset)
        )
        pts = sa.select(a.c.asset, a.c.point).distinct().order_by(a.c.asset, a.c.point)
        with self.engine.connect() as conn:
            rows = conn.execute(agg).all()
            points: dict[str, list[str]] = {}
            for asset, point in conn.execute(pts):
                points.setdefault(asset, []).append(point)
            out = []
            for asset, n, first, last in rows:
                lastrow = conn.execute(
                    sa.select(a.c.verdict, a.c.severity_class)
                    .where(sa.and_(a.c.asset == asset, a.c.recorded_at_utc == last))
                    .order_by(a.c.id.desc())
                    .limit(1)
                ).first()
                al = conn.execute(
                    sa.select(alarms.c.recorded_at_utc, alarms.c.indicator)
                    .where(alarms.c.asset == asset)
                    .order_by(alarms.c.recorded_at_utc.desc(), alarms.c.indicator)
                    .limit(1)
                ).first()
                out.append(
                    AssetSummary(
                        asset=asset,
                        points=tuple(points.get(asset, ())),
                        n_analyses=int(n),
                        first_utc=first,
                        last_utc=last,
                        last_verdict=lastrow[0],
                        last_severity_class=lastrow[1],
                        last_alarm_utc=None if al is None else al[0],
                        last_alarm_indicator=None if al is None else al[1],
                    )
                )
        return out

    def check(self) -> list[str]:
        """Consistency problems (rows pointing at missing analyses, duplicate keys); [] if none."""
        problems = []
        with self.engine.connect() as conn:
            for t in (families, indicators, alarms):
                n = conn.execute(
                    sa.select(sa.func.count())
                    .select_from(t)
                    .where(~t.c.analysis_id.in_(sa.select(analyses.c.id)))
                ).scalar_one()
                if n:
                    problems.append(f"{n} {t.name} rows without their analysis")
            dup = conn.execute(
                sa.select(sa.func.count()).select_from(
                    sa.select(analyses.c.content_sha256)
                    .group_by(analyses.c.content_sha256, analyses.c.settings_sha256)
                    .having(sa.func.count() > 1)
                    .subquery()
                )
            ).scalar_one()
            if dup:
                problems.append(f"{dup} duplicated (content, settings) keys")
            if conn.dialect.name == "sqlite":
                ok = conn.execute(sa.text("PRAGMA integrity_check")).scalar()
                if ok != "ok":
                    problems.append(f"sqlite integrity_check: {ok}")
        return problems


def _family_values(aid: int, f: FamilyRow) -> dict[str, Any]:
    return {
        "analysis_id": aid,
        "family": f.family,
        "statistic": f.statistic,
        "margin_db": f.margin_db,
        "p_value": f.p_value,
        "detected": f.detected,
        "expected_hz": f.expected_hz,
        "found_hz": f.found_hz,
        "line_amplitudes_json": json.dumps(list(f.line_amplitudes)),
        "line_unit": f.line_unit,
    }


def _indicator_values(aid: int, i: IndicatorValue) -> dict[str, Any]:
    return {"analysis_id": aid, "name": i.name, "value": i.value, "unit": i.unit}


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
            cur.execute("PRAGMA journal_mode=WAL")  # readers never block the one writer
            cur.execute("PRAGMA synchronous=NORMAL")  # WAL: durable against a killed process
            cur.execute("PRAGMA foreign_keys=ON")
            cur.execute(f"PRAGMA busy_timeout={int(SQLITE_BUSY_TIMEOUT_S * 1000)}")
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
