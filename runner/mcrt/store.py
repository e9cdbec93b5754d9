"""The SQLite store (docs/schema.md): studies, jobs, references, results. It knows nothing of
the command line; every write is one short transaction, so a SIGKILL loses at most the job in
hand, and UNIQUE keys plus INSERT OR IGNORE let two runners share a database without duplicates."""

import contextlib
import json
import os
import signal
import socket
import sqlite3
import sys
import time
import uuid
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path, PurePosixPath

from .canonical import JsonObject

BUSY_TIMEOUT_MS = 60_000


def _results_relative(path: str) -> str:
    """An absolute image path of the results folder's layout (paths.ResultsFolder: renders/xx/ID,
    refs/ID, refs/chunks/ID/N) as the part below the folder; any other path as it is."""
    parts = PurePosixPath(path).parts
    for count, head in ((4, ("refs", "chunks")), (3, ("renders",)), (2, ("refs",))):
        if len(parts) > count and parts[-count:-count + len(head)] == head:
            return str(PurePosixPath(*parts[-count:]))
    return path


def _relative_image_paths(db: sqlite3.Connection) -> None:
    """2 -> 3: image paths relative to the results folder, so the folder can move."""
    db.create_function("results_relative", 1, _results_relative, deterministic=True)
    db.execute("UPDATE results SET image_path = results_relative(image_path)")
    db.execute("UPDATE reference_images SET path = results_relative(path) "
               "WHERE path IS NOT NULL")


def _masked_and_display_errors(db: sqlite3.Connection) -> None:
    """4 -> 5: the renderer's emitter-masked and display-referred errors (docs/job.md#metrics),
    NULL in rows recorded before, and the reference's own variance over the unmarked pixels,
    which rmse_masked's noise correction needs. Adds only the columns a table lacks, so a
    database whose version was set back runs it again harmlessly."""
    for table, column, kind in (("results", "rmse_masked", "REAL"),
                                ("results", "rmse_masked_pixels", "INTEGER"),
                                ("results", "rmse_display", "REAL"),
                                ("reference_images", "noise_variance_masked", "REAL")):
        if column not in {row[1] for row in db.execute(f"PRAGMA table_info({table})")}:
            db.execute(f"ALTER TABLE {table} ADD COLUMN {column} {kind}")


# MIGRATIONS[i] brings the schema from version i to i + 1: an SQL script, or a function of the
# connection for what SQL cannot say. Append, never edit.
# A migration is a script of statements, or a function for what SQL alone cannot say.
MIGRATIONS: list[str | Callable[[sqlite3.Connection], None]] = [
    """
    CREATE TABLE studies (
      id INTEGER PRIMARY KEY,
      name TEXT NOT NULL UNIQUE,
      claim TEXT NOT NULL,
      config_json TEXT NOT NULL,
      config_path TEXT,
      updated_at REAL NOT NULL);
    CREATE TABLE jobs (
      id INTEGER PRIMARY KEY,
      identity TEXT NOT NULL UNIQUE,
      kind TEXT NOT NULL CHECK (kind IN ('study', 'reference_chunk')),
      job_json TEXT NOT NULL,
      renderer_version TEXT NOT NULL,
      scene_digest TEXT NOT NULL,
      spp INTEGER NOT NULL,
      pixels INTEGER NOT NULL,
      status TEXT NOT NULL DEFAULT 'pending'
        CHECK (status IN ('pending', 'running', 'done', 'failed')),
      claimed_by TEXT,
      lease_until REAL,
      attempts INTEGER NOT NULL DEFAULT 0,
      exit_code INTEGER,
      error TEXT,
      stderr TEXT,
      updated_at REAL NOT NULL);
    CREATE TABLE reference_images (
      id INTEGER PRIMARY KEY,
      identity TEXT NOT NULL UNIQUE,
      recipe_json TEXT NOT NULL,
      image_key_json TEXT NOT NULL,
      spp INTEGER NOT NULL,
      chunks INTEGER NOT NULL,
      path TEXT,
      checksum TEXT,
      noise_variance REAL,
      render_s REAL,
      merged_at REAL);
    CREATE TABLE reference_chunks (
      reference_id INTEGER NOT NULL REFERENCES reference_images(id),
      chunk_index INTEGER NOT NULL,
      job_id INTEGER NOT NULL UNIQUE REFERENCES jobs(id),
      spp INTEGER NOT NULL,
      PRIMARY KEY (reference_id, chunk_index));
    CREATE TABLE study_jobs (
      study_id INTEGER NOT NULL REFERENCES studies(id),
      job_id INTEGER NOT NULL REFERENCES jobs(id),
      reference_id INTEGER NOT NULL REFERENCES reference_images(id),
      variant TEXT,
      algorithm TEXT NOT NULL,
      spp INTEGER NOT NULL,
      seed INTEGER NOT NULL,
      PRIMARY KEY (study_id, job_id));
    CREATE TABLE results (
      job_id INTEGER PRIMARY KEY REFERENCES jobs(id),
      rmse REAL,
      rel_mse REAL,
      mae REAL,
      corrected_mse REAL,
      load_s REAL,
      bvh_s REAL,
      render_s REAL,
      total_s REAL,
      wall_s REAL NOT NULL,
      camera_paths INTEGER,
      camera_rays INTEGER,
      bounce_rays INTEGER,
      shadow_rays INTEGER,
      mrays_per_s REAL,
      paths_per_s REAL,
      image_path TEXT NOT NULL,
      image_checksum TEXT NOT NULL,
      result_json TEXT NOT NULL,
      recorded_at REAL NOT NULL);
    CREATE INDEX jobs_status ON jobs(status);
    """,
    # 1 -> 2: integration studies (runner/mcrt/integrate_study.py): one row per
    # `mcrt-render integrate` run, the MSE over its randomized trials against the exact value.
    """
    CREATE TABLE integration_results (
      id INTEGER PRIMARY KEY,
      identity TEXT NOT NULL UNIQUE,
      integrand TEXT NOT NULL,
      dims INTEGER NOT NULL,
      sampler_json TEXT NOT NULL,
      count INTEGER NOT NULL,
      trials INTEGER NOT NULL,
      seed INTEGER NOT NULL,
      renderer_version TEXT NOT NULL,
      mse REAL NOT NULL,
      mse_standard_error REAL NOT NULL,
      mean_estimate REAL NOT NULL,
      exact REAL NOT NULL,
      wall_s REAL NOT NULL,
      result_json TEXT NOT NULL,
      recorded_at REAL NOT NULL);
    """,
    _relative_image_paths,
    # 3 -> 4: one pipeline. An integration point is a job of kind 'integration' (claims,
    # timeouts, retries, the version check), linked to its study without a reference; its
    # result row is keyed by the job. Rows of the old integration_results become done jobs.
    """
    CREATE TABLE jobs_new (
      id INTEGER PRIMARY KEY,
      identity TEXT NOT NULL UNIQUE,
      kind TEXT NOT NULL CHECK (kind IN ('study', 'reference_chunk', 'integration')),
      job_json TEXT NOT NULL,
      renderer_version TEXT NOT NULL,
      scene_digest TEXT NOT NULL,
      spp INTEGER NOT NULL,
      pixels INTEGER NOT NULL,
      status TEXT NOT NULL DEFAULT 'pending'
        CHECK (status IN ('pending', 'running', 'done', 'failed')),
      claimed_by TEXT,
      lease_until REAL,
      attempts INTEGER NOT NULL DEFAULT 0,
      exit_code INTEGER,
      error TEXT,
      stderr TEXT,
      updated_at REAL NOT NULL);
    INSERT INTO jobs_new SELECT * FROM jobs;
    DROP TABLE jobs;
    ALTER TABLE jobs_new RENAME TO jobs;
    CREATE INDEX jobs_status ON jobs(status);
    INSERT INTO jobs (identity, kind, job_json, renderer_version, scene_digest, spp, pixels,
                      status, attempts, exit_code, updated_at)
      SELECT identity, 'integration', json_object('integrand', integrand, 'sampler',
             json(sampler_json), 'count', count, 'trials', trials, 'seed', seed),
             renderer_version, '', count, trials, 'done', 1, 0, recorded_at
      FROM integration_results;
    CREATE TABLE integration_results_new (
      job_id INTEGER PRIMARY KEY REFERENCES jobs(id),
      dims INTEGER NOT NULL,
      mse REAL NOT NULL,
      mse_standard_error REAL NOT NULL,
      mean_estimate REAL NOT NULL,
      exact REAL NOT NULL,
      wall_s REAL NOT NULL,
      result_json TEXT NOT NULL,
      recorded_at REAL NOT NULL);
    INSERT INTO integration_results_new
      SELECT j.id, i.dims, i.mse, i.mse_standard_error, i.mean_estimate, i.exact, i.wall_s,
             i.result_json, i.recorded_at
      FROM integration_results i JOIN jobs j ON j.identity = i.identity;
    DROP TABLE integration_results;
    ALTER TABLE integration_results_new RENAME TO integration_results;
    CREATE TABLE study_jobs_new (
      study_id INTEGER NOT NULL REFERENCES studies(id),
      job_id INTEGER NOT NULL REFERENCES jobs(id),
      reference_id INTEGER REFERENCES reference_images(id),
      variant TEXT,
      algorithm TEXT NOT NULL,
      spp INTEGER NOT NULL,
      seed INTEGER NOT NULL,
      PRIMARY KEY (study_id, job_id));
    INSERT INTO study_jobs_new SELECT * FROM study_jobs;
    DROP TABLE study_jobs;
    ALTER TABLE study_jobs_new RENAME TO study_jobs;
    """,
    _masked_and_display_errors,
    # 5 -> 6: the view for the common questions (docs/schema.md): one row per finished render
    # of a study, one column per job key a study can sweep (jobs are canonical: every key set).
    """
    CREATE VIEW study_results AS SELECT
      t.name AS study,
      COALESCE(json_extract(t.config_json, '$.base_job.scene'), json_extract(j.job_json, '$.scene'))
        AS scene,
      json_extract(j.job_json, '$.sampler.type') AS sampler,
      json_extract(j.job_json, '$.sampler.randomize') AS sampler_randomize,
      json_extract(j.job_json, '$.integrator.max_depth') AS max_depth,
      json_extract(j.job_json, '$.integrator.nee') AS nee,
      json_extract(j.job_json, '$.integrator.mis') AS mis,
      json_extract(j.job_json, '$.integrator.hemisphere') AS hemisphere,
      json_extract(j.job_json, '$.integrator.branching') AS branching,
      json_extract(j.job_json, '$.integrator.roulette.mode') AS roulette_mode,
      json_extract(j.job_json, '$.integrator.roulette.p') AS roulette_p,
      json_extract(j.job_json, '$.integrator.roulette.start_depth') AS roulette_start_depth,
      json_extract(j.job_json, '$.adaptive') AS adaptive,
      json_extract(j.job_json, '$.camera') AS camera,
      json_extract(j.job_json, '$.resolution') AS resolution,
      json_extract(j.job_json, '$.background') AS background,
      s.variant, s.algorithm, s.spp, s.seed,
      r.rmse, r.rmse_masked, r.rmse_masked_pixels, r.rmse_display, r.rel_mse, r.mae,
      json_extract(r.result_json, '$.metrics.mean_error') AS mean_error,
      r.corrected_mse, r.render_s, r.wall_s, r.paths_per_s, r.mrays_per_s,
      f.path AS reference, f.noise_variance AS reference_noise_variance,
      f.noise_variance_masked AS reference_noise_variance_masked,
      r.image_path AS image, j.identity
    FROM study_jobs s JOIN studies t ON t.id = s.study_id JOIN jobs j ON j.id = s.job_id
      JOIN results r ON r.job_id = j.id JOIN reference_images f ON f.id = s.reference_id
    WHERE j.status = 'done';
    """,
    # 6 -> 7: cost for equal-time comparisons (runner/mcrt/cost.py): each timed render of one
    # algorithm's cost job, in the order they ran (interleaved with the other algorithms').
    """
    CREATE TABLE cost_timings (
      id INTEGER PRIMARY KEY,
      study_id INTEGER NOT NULL REFERENCES studies(id),
      scene TEXT NOT NULL,
      algorithm TEXT NOT NULL,
      job_identity TEXT NOT NULL,
      spp INTEGER NOT NULL,
      repeat INTEGER NOT NULL,
      cpu INTEGER NOT NULL,
      render_s REAL NOT NULL,
      wall_s REAL NOT NULL,
      started_at REAL NOT NULL,
      UNIQUE (study_id, job_identity, repeat));
    """,
    # 7 -> 8: a study's design as it was fixed (docs/studies.md): its registered expectations,
    # the looks at its seeds, the reference sizes its pilot chose. Keyed by the study's name,
    # so a replaced or removed study keeps its history; `design` is the digest of what the
    # looks and sizes were decided for (study_design.design_key). A reference grown from a
    # smaller one shares its first chunks, so a chunk job may belong to several references.
    """
    CREATE TABLE study_registrations (
      id INTEGER PRIMARY KEY,
      study TEXT NOT NULL,
      digest TEXT NOT NULL,
      registration_json TEXT NOT NULL,
      results_before INTEGER NOT NULL,
      recorded_at REAL NOT NULL);
    CREATE TABLE seed_looks (
      study TEXT NOT NULL,
      design TEXT NOT NULL,
      look INTEGER NOT NULL,
      seeds INTEGER NOT NULL,
      undecided INTEGER NOT NULL,
      added INTEGER NOT NULL,
      decided_at REAL NOT NULL,
      PRIMARY KEY (study, design, look));
    CREATE TABLE seed_look_cells (
      study TEXT NOT NULL,
      design TEXT NOT NULL,
      look INTEGER NOT NULL,
      scene TEXT NOT NULL,
      algorithm TEXT NOT NULL,
      spp INTEGER NOT NULL,
      seeds INTEGER NOT NULL,
      PRIMARY KEY (study, design, look, scene, algorithm, spp));
    CREATE TABLE reference_sizes (
      study TEXT NOT NULL,
      design TEXT NOT NULL,
      smallest TEXT NOT NULL,
      spp INTEGER NOT NULL,
      chunks INTEGER NOT NULL,
      noise REAL,
      smallest_mse REAL,
      predicted_spp REAL,
      capped INTEGER NOT NULL,
      decided_at REAL NOT NULL,
      PRIMARY KEY (study, design, smallest));
    CREATE TABLE reference_chunks_new (
      reference_id INTEGER NOT NULL REFERENCES reference_images(id),
      chunk_index INTEGER NOT NULL,
      job_id INTEGER NOT NULL REFERENCES jobs(id),
      spp INTEGER NOT NULL,
      PRIMARY KEY (reference_id, chunk_index));
    INSERT INTO reference_chunks_new SELECT * FROM reference_chunks;
    DROP TABLE reference_chunks;
    ALTER TABLE reference_chunks_new RENAME TO reference_chunks;
    """,
]
SCHEMA_VERSION = len(MIGRATIONS)


def runner_token() -> str:
    """host:pid:random — who holds a claim; the pid lets a rerun on the same host see at once
    that a SIGKILLed runner's claims are dead."""
    return f"{socket.gethostname()}:{os.getpid()}:{uuid.uuid4().hex[:8]}"


def _claim_is_stale(claimed_by: str | None, lease_until: float | None, now: float) -> bool:
    if claimed_by is None or lease_until is None or lease_until < now:
        return True
    host, pid, _ = claimed_by.split(":", 2)
    if host != socket.gethostname():
        return False
    try:
        os.kill(int(pid), 0)
    except ProcessLookupError:
        return True
    except PermissionError:
        return False
    return False


def _mark_done(db: sqlite3.Connection, job_id: int) -> None:
    db.execute("UPDATE jobs SET status = 'done', exit_code = 0, error = NULL, stderr = NULL, "
               "claimed_by = NULL, lease_until = NULL, updated_at = ? WHERE id = ?",
               (time.time(), job_id))


class DamagedDatabase(sqlite3.DatabaseError):
    """The file is not an intact SQLite database. It is left exactly as it is."""


class ReadOnlyDatabase(sqlite3.DatabaseError):
    """A Store that writes was asked for on a database in a read-only folder or file."""


def _read_only_part(path: Path) -> Path | None:
    """The database's folder or file, when a write there would fail (a read-only mount, or
    permissions), else None. Asked before SQLite is: in WAL mode it needs its -shm index beside
    the file, and in a read-only folder says only "unable to open database file", or "attempt
    to write a readonly database" when an earlier reader left the index behind."""
    for part in (path.parent, path):
        if part.exists() and not os.access(part, os.W_OK):
            return part
    return None


# What a read-only Store runs: SELECT (with CTEs), the reads and the allowed functions in it,
# and the PRAGMAs that describe the schema. Everything else is refused when the statement is
# prepared; mode=ro alone would still let ATTACH create files and VACUUM INTO write a copy
# anywhere. Denying every other PRAGMA also denies writable_schema, which is most of what
# SQLite's defensive mode (SQLITE_DBCONFIG_DEFENSIVE) guards; Python 3.11 cannot set that flag
# (Connection.setconfig is 3.12's), so Store sets it where it can. (Not trusted_schema=OFF:
# SQLite 3.40 then refuses json_extract in the study_results view as "unsafe".)
READ_ONLY_ACTIONS = {sqlite3.SQLITE_SELECT, sqlite3.SQLITE_READ, sqlite3.SQLITE_RECURSIVE}
SCHEMA_PRAGMAS = {"table_info", "table_xinfo", "table_list", "index_list", "index_info",
                  "index_xinfo", "foreign_key_list"}
# The SQL functions a query may call (lower case, as SQLite names them to the authorizer):
# SQLite's core scalar, aggregate, window, date, math and JSON functions, and mcrt_located.
# Not fts3_tokenizer (returns a heap pointer, registers code), load_extension, or the
# sqlite_* introspection; zeroblob and randomblob are out too (a 2 GB blob in one call).
ALLOWED_FUNCTIONS = frozenset("""
    abs changes char coalesce concat concat_ws format glob hex ifnull iif instr
    last_insert_rowid length like likelihood likely lower ltrim max min nullif octet_length
    printf quote random replace round rtrim sign soundex substr substring total_changes trim
    typeof unhex unicode unlikely upper
    avg count group_concat string_agg sum total
    row_number rank dense_rank percent_rank cume_dist ntile lag lead first_value last_value
    nth_value
    date time datetime julianday unixepoch strftime timediff
    acos acosh asin asinh atan atan2 atanh ceil ceiling cos cosh degrees exp floor ln log
    log10 log2 mod pi pow power radians sin sinh sqrt tan tanh trunc
    json json_array json_array_length json_error_position json_extract json_insert
    json_object json_patch json_quote json_remove json_replace json_set json_type json_valid
    json_group_array json_group_object
    mcrt_located
""".split())
# The largest string or blob a read-only query may build (SQLite's default is 1e9 bytes): a
# query such as printf('%.*c', 2e9, 'x') stops with "string or blob too big", not out of memory.
QUERY_MAX_LENGTH = 100_000_000


def _read_only_authorizer(action: int, argument: str | None, argument2: str | None,
                          _database: str | None, _trigger: str | None) -> int:
    if action in READ_ONLY_ACTIONS or (action == sqlite3.SQLITE_PRAGMA
                                       and argument in SCHEMA_PRAGMAS):
        return sqlite3.SQLITE_OK
    if action == sqlite3.SQLITE_FUNCTION and (argument2 or "").lower() in ALLOWED_FUNCTIONS:
        return sqlite3.SQLITE_OK
    return sqlite3.SQLITE_DENY


class NewerSchema(sqlite3.DatabaseError):
    """A database written by a newer runner: its schema version is above this runner's."""


class QueryStopped(Exception):
    """A query interrupted by Ctrl-C or by its time limit (Store.limited)."""

    def __init__(self, reason: str, interrupted: bool):
        super().__init__(reason)
        self.interrupted = interrupted


class Store:
    def __init__(self, path: str | os.PathLike[str], read_only: bool = False):
        self.path = Path(path)
        self.read_only = read_only
        # Image paths are stored relative to this folder (the results folder) and read back
        # absolute through the SQL function mcrt_located.
        self.root = self.path.resolve().parent
        if read_only:
            if not self.path.is_file():
                raise FileNotFoundError(f"{self.path}: no database here")
            # In a read-only folder with no WAL beside the file, nothing can write the file
            # through it and the file holds every commit; SQLite reads such a WAL database
            # only when told it is immutable (without, it cannot create the -shm index).
            immutable = (_read_only_part(self.path) is not None
                         and not self.path.with_name(self.path.name + "-wal").exists())
            self._db = sqlite3.connect(
                f"{self.path.resolve().as_uri()}?mode=ro{'&immutable=1' if immutable else ''}",
                uri=True, isolation_level=None, timeout=BUSY_TIMEOUT_MS / 1000)
        else:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            unwritable = _read_only_part(self.path)
            if unwritable is not None:
                raise ReadOnlyDatabase(
                    f"{unwritable} is read-only, and a run records its results there; "
                    f"`mcrt report` and `mcrt query` still read it")
            self._db = sqlite3.connect(self.path, isolation_level=None,
                                       timeout=BUSY_TIMEOUT_MS / 1000)
        self._check_intact()
        if not read_only:
            self._db.execute("PRAGMA journal_mode=WAL")
        self._db.row_factory = sqlite3.Row
        root = self.root   # not self: a cycle would keep the connection (and its WAL) open
        self._db.create_function("mcrt_located", 1, lambda stored: None if stored is None
                                 else str(root / stored), deterministic=True)
        self._db.execute(f"PRAGMA busy_timeout={BUSY_TIMEOUT_MS}")
        if not read_only:
            self._migrate()   # before foreign keys go on: a migration may rebuild a table
        self._db.execute("PRAGMA foreign_keys=ON")
        if sys.version_info >= (3, 12):   # Python 3.12 on: SQLite's defensive mode itself
            self._db.setconfig(sqlite3.SQLITE_DBCONFIG_DEFENSIVE, True)
        if read_only:
            self._check_schema_version()
            self._db.setlimit(sqlite3.SQLITE_LIMIT_LENGTH, QUERY_MAX_LENGTH)
            self._db.execute("PRAGMA query_only=ON")
            self._db.set_authorizer(_read_only_authorizer)

    def _check_schema_version(self) -> None:
        """A read-only Store refuses a newer runner's database, as a migrating one does."""
        try:
            row = self._db.execute("SELECT version FROM schema_version").fetchone()
        except sqlite3.OperationalError:
            return   # no such table: an empty file, which every query then finds empty
        version = row["version"] if row else 0
        if not isinstance(version, int) or version > SCHEMA_VERSION:
            self._db.close()
            raise NewerSchema(f"schema version {version!r} is not one this runner knows (it "
                              f"knows 1..{SCHEMA_VERSION}): written by a newer mcrt? Use that "
                              f"version, or another --db")

    def _check_intact(self) -> None:
        """Refuses a damaged file before anything writes to it (even the WAL switch writes the
        header). quick_check reads every page once: milliseconds for a study database, and the
        only way to learn of a torn page before a write half-way through a run trips on it."""
        try:
            verdict = [row[0] for row in self._db.execute("PRAGMA quick_check").fetchall()]
        except sqlite3.DatabaseError as error:
            if error.sqlite_errorname not in ("SQLITE_CORRUPT", "SQLITE_NOTADB"):
                raise   # cannot open or read it (permissions, a read-only folder): not damage
            verdict = [str(error)]
        if verdict != ["ok"]:
            self._db.close()
            first = verdict[0].splitlines()[0]   # quick_check may say more, line by line
            raise DamagedDatabase(
                f"not an intact SQLite database ({first}); the file was left untouched: "
                f"restore it from a backup, or move it aside and run again to start a new one "
                f"(its jobs are then rendered again)")

    def close(self) -> None:
        self._db.close()

    @contextlib.contextmanager
    def transaction(self) -> Iterator[sqlite3.Connection]:
        """BEGIN IMMEDIATE takes the write lock up front, so two runners serialize instead of
        failing half-way with SQLITE_BUSY."""
        self._db.execute("BEGIN IMMEDIATE")
        try:
            yield self._db
        except BaseException:
            self._db.execute("ROLLBACK")
            raise
        self._db.execute("COMMIT")

    def _migrate(self) -> None:
        with self.transaction() as db:
            db.execute("CREATE TABLE IF NOT EXISTS schema_version (version INTEGER NOT NULL)")
            row = db.execute("SELECT version FROM schema_version").fetchone()
            version = row["version"] if row else 0
            if not isinstance(version, int) or version > SCHEMA_VERSION:
                raise NewerSchema(f"schema version {version!r} is not one this runner knows "
                                  f"(it knows 1..{SCHEMA_VERSION}): written by a newer mcrt? "
                                  f"Use that version, or another --db")
            for script in MIGRATIONS[version:]:
                if callable(script):
                    script(db)
                    continue
                for statement in filter(str.strip, script.split(";")):
                    db.execute(statement)
            if version < SCHEMA_VERSION and db.execute("PRAGMA foreign_key_check").fetchall():
                raise RuntimeError(f"{self.path}: migration to schema {SCHEMA_VERSION} broke a "
                                   f"reference; nothing was changed")
            if row is None:
                db.execute("INSERT INTO schema_version VALUES (?)", (SCHEMA_VERSION,))
            else:
                db.execute("UPDATE schema_version SET version = ?", (SCHEMA_VERSION,))

    def cursor(self, sql: str, parameters: Sequence[object] = ()) -> sqlite3.Cursor:
        try:
            return self._db.execute(sql, parameters)
        except sqlite3.DatabaseError as error:
            if self.read_only and ("not authorized" in str(error)
                                   or "authorization denied" in str(error)):
                statement = sql.split(maxsplit=1)[0].upper() if sql.strip() else "?"
                raise sqlite3.DatabaseError(
                    f"{statement} refused: {self.path} is opened readonly and only SELECT "
                    f"statements (and schema PRAGMAs such as table_info) run") from error
            raise

    def query(self, sql: str, parameters: Sequence[object] = ()) -> list[sqlite3.Row]:
        return self.cursor(sql, parameters).fetchall()

    @contextlib.contextmanager
    def limited(self, timeout_s: float) -> Iterator[None]:
        """Statements run inside stop at Ctrl-C or after `timeout_s` seconds, raising
        QueryStopped: sqlite's progress handler asks every few thousand steps. Ctrl-C is caught
        as a flag, since KeyboardInterrupt cannot reach Python while sqlite runs."""
        deadline = time.monotonic() + timeout_s
        interrupted: list[bool] = []   # a list, so the signal handler can set it
        previous = signal.signal(signal.SIGINT, lambda *_: interrupted.append(True))
        self._db.set_progress_handler(
            lambda: 1 if interrupted or time.monotonic() > deadline else 0, 10_000)
        try:
            yield
        except sqlite3.OperationalError as error:
            if "interrupted" not in str(error):
                raise
            reason = "interrupted" if interrupted else f"stopped after the {timeout_s:g} s limit"
            raise QueryStopped(reason, bool(interrupted)) from None
        finally:
            self._db.set_progress_handler(None, 0)
            signal.signal(signal.SIGINT, previous)

    # ---- paths -----------------------------------------------------------------------------

    def _stored(self, path: str) -> str:
        """An image path as stored: relative to the results folder when it is inside it."""
        absolute = Path(path).resolve()
        return absolute.relative_to(self.root).as_posix() if absolute.is_relative_to(
            self.root) else str(absolute)

    # ---- writing the plan ------------------------------------------------------------------

    def upsert_study(self, name: str, claim: str, config: JsonObject, config_path: str) -> int:
        with self.transaction() as db:
            db.execute("INSERT INTO studies (name, claim, config_json, config_path, updated_at) "
                       "VALUES (?, ?, ?, ?, ?) ON CONFLICT(name) DO UPDATE SET "
                       "claim = excluded.claim, config_json = excluded.config_json, "
                       "config_path = excluded.config_path, updated_at = excluded.updated_at",
                       (name, claim, json.dumps(config), config_path, time.time()))
            return int(db.execute("SELECT id FROM studies WHERE name = ?",
                                  (name,)).fetchone()["id"])

    def add_job(self, db: sqlite3.Connection, identity: str, kind: str, job: JsonObject,
                renderer_version: str, scene_digest: str, spp: int, pixels: int) -> int:
        db.execute("INSERT OR IGNORE INTO jobs (identity, kind, job_json, renderer_version, "
                   "scene_digest, spp, pixels, updated_at) VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                   (identity, kind, json.dumps(job, sort_keys=True), renderer_version,
                    scene_digest, spp, pixels, time.time()))
        return int(db.execute("SELECT id FROM jobs WHERE identity = ?",
                              (identity,)).fetchone()["id"])

    def add_reference(self, db: sqlite3.Connection, identity: str, recipe: JsonObject,
                      image_key: JsonObject) -> int:
        db.execute("INSERT OR IGNORE INTO reference_images (identity, recipe_json, image_key_json,"
                   " spp, chunks) VALUES (?, ?, ?, ?, ?)",
                   (identity, json.dumps(recipe), json.dumps(image_key, sort_keys=True),
                    recipe["spp"], recipe["chunks"]))
        return int(db.execute("SELECT id FROM reference_images WHERE identity = ?",
                              (identity,)).fetchone()["id"])

    def replace_study_links(self, db: sqlite3.Connection, study_id: int,
                            links: list[tuple[int, int | None, str | None, str, int, int]]
                            ) -> None:
        """The study's jobs are exactly the current config's: (job_id, reference_id, variant,
        algorithm, spp, seed) rows. Jobs and results of dropped links stay for other studies."""
        db.execute("DELETE FROM study_jobs WHERE study_id = ?", (study_id,))
        db.executemany("INSERT INTO study_jobs (study_id, job_id, reference_id, variant, "
                       "algorithm, spp, seed) VALUES (?, ?, ?, ?, ?, ?, ?)",
                       [(study_id, *link) for link in links])

    def add_reference_chunk(self, db: sqlite3.Connection, reference_id: int, chunk_index: int,
                            job_id: int, spp: int) -> None:
        db.execute("INSERT OR IGNORE INTO reference_chunks (reference_id, chunk_index, job_id, "
                   "spp) VALUES (?, ?, ?, ?)", (reference_id, chunk_index, job_id, spp))

    # ---- claiming and recording ------------------------------------------------------------

    def try_claim(self, job_id: int, runner: str, lease_s: float, allow_failed: bool) -> str:
        """Claims a job for this runner. Returns 'claimed', or the status that prevented it:
        'done', 'failed' (and not allowed), or 'busy' (a live runner holds it)."""
        now = time.time()
        with self.transaction() as db:
            row = db.execute("SELECT status, claimed_by, lease_until FROM jobs WHERE id = ?",
                             (job_id,)).fetchone()
            status: str = row["status"]
            if status == "done" or (status == "failed" and not allow_failed):
                return status
            if status == "running" and not _claim_is_stale(row["claimed_by"],
                                                           row["lease_until"], now):
                return "busy"
            db.execute("UPDATE jobs SET status = 'running', claimed_by = ?, lease_until = ?, "
                       "attempts = attempts + 1, updated_at = ? WHERE id = ?",
                       (runner, now + lease_s, now, job_id))
            return "claimed"

    def record_success(self, job_id: int, result: JsonObject, wall_s: float, image_path: str,
                       image_checksum: str, corrected_mse: float | None) -> None:
        metrics = result.get("metrics") or {}
        timings = result.get("timings") or {}
        counts = result.get("counts") or {}
        with self.transaction() as db:
            db.execute(
                "INSERT OR IGNORE INTO results (job_id, rmse, rel_mse, mae, corrected_mse, load_s,"
                " bvh_s, render_s, total_s, wall_s, camera_paths, camera_rays, bounce_rays, "
                "shadow_rays, mrays_per_s, paths_per_s, image_path, image_checksum, result_json, "
                "recorded_at, rmse_masked, rmse_masked_pixels, rmse_display) "
                "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                (job_id, metrics.get("rmse"), metrics.get("rel_mse"), metrics.get("mae"),
                 corrected_mse, timings.get("load_s"), timings.get("bvh_s"),
                 timings.get("render_s"), timings.get("total_s"), wall_s,
                 counts.get("camera_paths"), counts.get("camera_rays"), counts.get("bounce_rays"),
                 counts.get("shadow_rays"), result.get("mrays_per_s"), result.get("paths_per_s"),
                 self._stored(image_path), image_checksum, json.dumps(result), time.time(),
                 metrics.get("rmse_masked"), metrics.get("rmse_masked_pixels"),
                 metrics.get("rmse_display")))
            _mark_done(db, job_id)

    def record_integration(self, job_id: int, result: JsonObject, wall_s: float) -> None:
        """An integration job's line: the MSE over its trials against the exact value."""
        with self.transaction() as db:
            db.execute(
                "INSERT OR IGNORE INTO integration_results (job_id, dims, mse, "
                "mse_standard_error, mean_estimate, exact, wall_s, result_json, recorded_at) "
                "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)",
                (job_id, result["dims"], result["mse"], result["mse_standard_error"],
                 result["mean_estimate"], result["exact"], wall_s, json.dumps(result),
                 time.time()))
            _mark_done(db, job_id)

    def record_failure(self, job_id: int, exit_code: int | None, error: str, stderr: str) -> None:
        with self.transaction() as db:
            db.execute("UPDATE jobs SET status = 'failed', exit_code = ?, error = ?, stderr = ?, "
                       "claimed_by = NULL, lease_until = NULL, updated_at = ? "
                       "WHERE id = ? AND status != 'done'",
                       (exit_code, error, stderr, time.time(), job_id))

    def reset_job(self, job_id: int) -> None:
        """Back to pending with its result forgotten: for a chunk whose image is lost."""
        with self.transaction() as db:
            db.execute("DELETE FROM results WHERE job_id = ?", (job_id,))
            db.execute("UPDATE jobs SET status = 'pending', claimed_by = NULL, lease_until = NULL,"
                       " updated_at = ? WHERE id = ?", (time.time(), job_id))

    def record_reference(self, reference_id: int, path: str, checksum: str,
                         noise_variance: float, render_s: float,
                         noise_variance_masked: float | None = None) -> None:
        with self.transaction() as db:
            db.execute("UPDATE reference_images SET path = ?, checksum = ?, noise_variance = ?, "
                       "render_s = ?, merged_at = ?, noise_variance_masked = ? WHERE id = ?",
                       (self._stored(path), checksum, noise_variance, render_s, time.time(),
                        noise_variance_masked, reference_id))

    def forget_reference_image(self, reference_id: int) -> None:
        with self.transaction() as db:
            db.execute("UPDATE reference_images SET checksum = NULL, merged_at = NULL "
                       "WHERE id = ?", (reference_id,))

    # ---- reading ---------------------------------------------------------------------------

    def statuses_by_identity(self, identities: list[str]) -> dict[str, str]:
        """identity -> status of the jobs among `identities` the store has."""
        found: dict[str, str] = {}
        for start in range(0, len(identities), 500):   # SQLite's bound-parameter limit
            batch = identities[start:start + 500]
            found.update((row["identity"], row["status"]) for row in self.query(
                f"SELECT identity, status FROM jobs WHERE identity IN "
                f"({', '.join('?' * len(batch))})", batch))
        return found

    def result_images_by_identity(self, identities: list[str]) -> dict[str, sqlite3.Row]:
        """identity -> (image_path, image_checksum) of the finished jobs among `identities`."""
        found: dict[str, sqlite3.Row] = {}
        for start in range(0, len(identities), 500):   # SQLite's bound-parameter limit
            batch = identities[start:start + 500]
            found.update((row["identity"], row) for row in self.query(
                f"SELECT j.identity, mcrt_located(r.image_path) AS image_path, r.image_checksum "
                f"FROM jobs j JOIN results r ON r.job_id = j.id WHERE j.identity IN "
                f"({', '.join('?' * len(batch))})", batch))
        return found

    def job_status(self, job_id: int) -> str:
        return str(self.query("SELECT status FROM jobs WHERE id = ?", (job_id,))[0]["status"])

    def reference(self, reference_id: int) -> sqlite3.Row:
        return self.query("SELECT id, identity, recipe_json, image_key_json, spp, chunks, "
                          "mcrt_located(path) AS path, checksum, noise_variance, render_s, "
                          "merged_at, noise_variance_masked FROM reference_images "
                          "WHERE id = ?", (reference_id,))[0]

    def result_image(self, job_id: int) -> sqlite3.Row | None:
        rows = self.query("SELECT mcrt_located(image_path) AS image_path, image_checksum "
                          "FROM results WHERE job_id = ?", (job_id,))
        return rows[0] if rows else None

    def chunk_rows(self, reference_id: int) -> list[sqlite3.Row]:
        return self.query(
            "SELECT c.chunk_index, c.spp, j.id AS job_id, j.status, "
            "mcrt_located(r.image_path) AS image_path, "
            "r.image_checksum, r.render_s FROM reference_chunks c JOIN jobs j ON j.id = c.job_id "
            "LEFT JOIN results r ON r.job_id = j.id WHERE c.reference_id = ? "
            "ORDER BY c.chunk_index", (reference_id,))

    def timings(self, scene_digest: str) -> list[tuple[int, float]]:
        """(pixel samples, wall seconds) of finished jobs of this scene, else of any scene."""
        for clause, parameters in (("WHERE j.scene_digest = ?", (scene_digest,)), ("", ())):
            rows = self.query(f"SELECT j.spp * j.pixels AS samples, r.wall_s FROM results r "
                              f"JOIN jobs j ON j.id = r.job_id {clause}", parameters)
            if rows:
                return [(row["samples"], row["wall_s"]) for row in rows]
        return []

    def study_config(self, name: str) -> JsonObject:
        """The study's config as last planned (its claim included)."""
        rows = self.query("SELECT config_json FROM studies WHERE name = ?", (name,))
        config: JsonObject = json.loads(rows[0]["config_json"])
        return config

    def study_names(self) -> list[str]:
        return [row["name"] for row in self.query("SELECT name FROM studies ORDER BY name")]

    def remove_study(self, name: str) -> int:
        """Forgets a study: its row and its links to jobs. Jobs, images and results stay, shared
        by identity with any study (and any rerun) that has the same jobs. Returns the links
        removed."""
        with self.transaction() as db:
            row = db.execute("SELECT id FROM studies WHERE name = ?", (name,)).fetchone()
            removed = db.execute("DELETE FROM study_jobs WHERE study_id = ?",
                                 (row["id"],)).rowcount
            db.execute("DELETE FROM studies WHERE id = ?", (row["id"],))
            return removed

    def study_id(self, name: str) -> int | None:
        rows = self.query("SELECT id FROM studies WHERE name = ?", (name,))
        return rows[0]["id"] if rows else None

    def study_result_rows(self, name: str) -> list[sqlite3.Row]:
        """One row per finished job of the study, joined with its result and reference."""
        return self.query(
            "SELECT s.algorithm, s.variant, s.spp, s.seed, j.identity, r.rmse, r.rel_mse, r.mae, "
            "r.corrected_mse, r.rmse_masked, r.rmse_masked_pixels, r.rmse_display, "
            "r.render_s, r.wall_s, r.paths_per_s, "
            "mcrt_located(r.image_path) AS image_path, "
            "json_extract(r.result_json, '$.metrics.mean_error') AS mean_error, j.job_json, "
            "j.pixels, mcrt_located(f.path) AS reference_path, "
            "f.noise_variance AS reference_noise_variance, "
            "f.noise_variance_masked AS reference_noise_variance_masked "
            "FROM study_jobs s JOIN studies t ON t.id = s.study_id "
            "JOIN jobs j ON j.id = s.job_id JOIN results r ON r.job_id = j.id "
            "JOIN reference_images f ON f.id = s.reference_id "
            "WHERE t.name = ? AND j.status = 'done' ORDER BY s.algorithm, s.spp, s.seed", (name,))

    def integration_rows(self, name: str) -> list[sqlite3.Row]:
        """One row per finished integration job of the study: its label, N, seed and MSE."""
        return self.query(
            "SELECT s.algorithm, s.spp AS count, s.seed, j.pixels AS trials, i.mse, i.wall_s "
            "FROM study_jobs s JOIN studies t ON t.id = s.study_id "
            "JOIN jobs j ON j.id = s.job_id JOIN integration_results i ON i.job_id = j.id "
            "WHERE t.name = ? AND j.status = 'done' ORDER BY s.algorithm, s.spp, s.seed", (name,))

    def job_results(self, job_ids: list[int]) -> list[sqlite3.Row]:
        """The errors of finished jobs by id (a reference pilot's, study_design.py)."""
        rows: list[sqlite3.Row] = []
        for start in range(0, len(job_ids), 500):   # SQLite's bound-parameter limit
            batch = job_ids[start:start + 500]
            rows += self.query(f"SELECT job_id, rmse, rmse_masked, rmse_display, rel_mse, mae, "
                               f"render_s FROM results WHERE job_id IN "
                               f"({', '.join('?' * len(batch))})", batch)
        return rows

    # ---- a study's design: registration, seed looks, reference sizes (study_design.py) ------

    def study_renderer_versions(self, study: str) -> list[str]:
        """The renderer versions of the study's linked jobs (one, unless mid-change)."""
        return [row["renderer_version"] for row in self.query(
            "SELECT DISTINCT j.renderer_version FROM study_jobs s JOIN studies t ON "
            "t.id = s.study_id JOIN jobs j ON j.id = s.job_id WHERE t.name = ? ORDER BY 1",
            (study,))]

    def registrations(self, study: str) -> list[sqlite3.Row]:
        """The study's registered expectations, oldest first: one row per distinct change."""
        return self.query("SELECT digest, registration_json, results_before, recorded_at "
                          "FROM study_registrations WHERE study = ? ORDER BY id", (study,))

    def register(self, study: str, digest: str, registration_json: str) -> bool:
        """Records the registration unless it is the study's latest already; with it how many
        of the study's jobs were done then. True when a row was added."""
        with self.transaction() as db:
            latest = db.execute("SELECT digest FROM study_registrations WHERE study = ? "
                                "ORDER BY id DESC LIMIT 1", (study,)).fetchone()
            if latest is not None and latest["digest"] == digest:
                return False
            done = db.execute("SELECT COUNT(*) AS n FROM study_jobs s JOIN studies t ON "
                              "t.id = s.study_id JOIN jobs j ON j.id = s.job_id WHERE "
                              "t.name = ? AND j.status = 'done'", (study,)).fetchone()["n"]
            db.execute("INSERT INTO study_registrations (study, digest, registration_json, "
                       "results_before, recorded_at) VALUES (?, ?, ?, ?, ?)",
                       (study, digest, registration_json, done, time.time()))
            return True

    def seed_looks(self, study: str, design: str) -> list[sqlite3.Row]:
        return self.query("SELECT look, seeds, undecided, added, decided_at FROM seed_looks "
                          "WHERE study = ? AND design = ? ORDER BY look", (study, design))

    def seed_look_cells(self, study: str, design: str) -> list[sqlite3.Row]:
        return self.query("SELECT look, scene, algorithm, spp, seeds FROM seed_look_cells "
                          "WHERE study = ? AND design = ? ORDER BY look, scene, algorithm, spp",
                          (study, design))

    def record_look(self, study: str, design: str, look: int, seeds: int, undecided: int,
                    cells: list[tuple[str, str, int, int]]) -> None:
        """One look's decision: the (scene, algorithm, spp, seeds from now on) cells it grew.
        INSERT OR IGNORE: two runners deciding the same look keep the first decision."""
        with self.transaction() as db:
            if db.execute("SELECT 1 FROM seed_looks WHERE study = ? AND design = ? AND look = ?",
                          (study, design, look)).fetchone():
                return
            db.execute("INSERT INTO seed_looks (study, design, look, seeds, undecided, added, "
                       "decided_at) VALUES (?, ?, ?, ?, ?, ?, ?)",
                       (study, design, look, seeds, undecided, len(cells), time.time()))
            db.executemany("INSERT OR IGNORE INTO seed_look_cells (study, design, look, scene, "
                           "algorithm, spp, seeds) VALUES (?, ?, ?, ?, ?, ?, ?)",
                           [(study, design, look, *cell) for cell in cells])

    def reference_sizes(self, study: str, design: str) -> list[sqlite3.Row]:
        return self.query("SELECT smallest, spp, chunks, noise, smallest_mse, predicted_spp, "
                          "capped, decided_at FROM reference_sizes WHERE study = ? AND "
                          "design = ? ORDER BY smallest", (study, design))

    def record_reference_size(self, study: str, design: str, smallest: str, spp: int,
                              chunks: int, noise: float | None, smallest_mse: float | None,
                              predicted_spp: float | None, capped: bool) -> None:
        """The spp a pilot chose for the reference whose smallest form has identity
        `smallest`; the first decision stays (INSERT OR IGNORE)."""
        with self.transaction() as db:
            db.execute("INSERT OR IGNORE INTO reference_sizes (study, design, smallest, spp, "
                       "chunks, noise, smallest_mse, predicted_spp, capped, decided_at) "
                       "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                       (study, design, smallest, spp, chunks, noise, smallest_mse,
                        predicted_spp, int(capped), time.time()))

    # ---- cost timings (runner/mcrt/cost.py) -------------------------------------------------

    def costs_complete(self, study_id: int, identities: list[str], repeats: int) -> bool:
        """Whether the study's stored timings are exactly `repeats` of each of these jobs."""
        rows = self.query("SELECT job_identity, COUNT(*) AS n FROM cost_timings "
                          "WHERE study_id = ? GROUP BY job_identity", (study_id,))
        return {row["job_identity"]: row["n"] for row in rows} == dict.fromkeys(identities,
                                                                                  repeats)

    def forget_costs(self, study_id: int) -> None:
        with self.transaction() as db:
            db.execute("DELETE FROM cost_timings WHERE study_id = ?", (study_id,))

    def record_cost(self, study_id: int, scene: str, algorithm: str, job_identity: str,
                    spp: int, repeat: int, cpu: int, render_s: float, wall_s: float,
                    started_at: float) -> None:
        with self.transaction() as db:
            db.execute("INSERT INTO cost_timings (study_id, scene, algorithm, job_identity, spp, "
                       "repeat, cpu, render_s, wall_s, started_at) "
                       "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                       (study_id, scene, algorithm, job_identity, spp, repeat, cpu, render_s,
                        wall_s, started_at))

    def study_cost_rows(self, name: str) -> list[sqlite3.Row]:
        """The study's timed cost renders, in the order they ran."""
        return self.query("SELECT c.scene, c.algorithm, c.spp, c.repeat, c.cpu, c.render_s, "
                          "c.wall_s, c.started_at FROM cost_timings c JOIN studies t ON "
                          "t.id = c.study_id WHERE t.name = ? ORDER BY c.started_at", (name,))

    def study_status_counts(self, name: str) -> dict[str, int]:
        rows = self.query("SELECT j.status, COUNT(*) AS n FROM study_jobs s "
                          "JOIN studies t ON t.id = s.study_id JOIN jobs j ON j.id = s.job_id "
                          "WHERE t.name = ? GROUP BY j.status", (name,))
        return {row["status"]: row["n"] for row in rows}

    def failed_chunks(self, name: str) -> list[sqlite3.Row]:
        """Failed chunks of the study's references, with how many of its jobs each holds up."""
        return self.query(
            "SELECT f.identity, c.chunk_index, j.error, (SELECT COUNT(*) FROM study_jobs w "
            "WHERE w.study_id = t.id AND w.reference_id = f.id) AS waiting "
            "FROM studies t JOIN reference_images f ON f.id IN (SELECT reference_id FROM "
            "study_jobs WHERE study_id = t.id) JOIN reference_chunks c ON c.reference_id = f.id "
            "JOIN jobs j ON j.id = c.job_id WHERE t.name = ? AND j.status = 'failed' "
            "ORDER BY f.identity, c.chunk_index", (name,))

    def study_failures(self, name: str) -> list[sqlite3.Row]:
        return self.query("SELECT s.algorithm, s.spp, s.seed, j.exit_code, j.error FROM study_jobs"
                          " s JOIN studies t ON t.id = s.study_id JOIN jobs j ON j.id = s.job_id "
                          "WHERE t.name = ? AND j.status = 'failed' ORDER BY s.algorithm, s.spp",
                          (name,))
