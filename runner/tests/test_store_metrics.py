"""The results table keeps the renderer's emitter-masked and display errors; a database made
before they existed gains their columns when a runner opens it, its rows kept."""

import json
import sqlite3

from mcrt.store import MIGRATIONS, SCHEMA_VERSION, Store, _masked_and_display_errors

RESULT = {"status": "ok", "metrics": {"rmse": 0.5, "rel_mse": 0.25, "mae": 0.125,
                                      "rmse_display": 0.0625, "rmse_masked": 0.03125,
                                      "rmse_masked_pixels": 4000}}


def _add_job(store: Store) -> int:
    with store.transaction() as db:
        return store.add_job(db, "identity-1", "study", {"spp": 4}, "0.3.0", "digest", 4, 16)


def test_result_row_keeps_the_masked_and_display_errors(tmp_path):
    store = Store(tmp_path / "mcrt.sqlite")
    job_id = _add_job(store)
    store.record_success(job_id, RESULT, 1.0, "render.exr", "checksum", None)
    row = store.query("SELECT rmse, rmse_masked, rmse_masked_pixels, rmse_display FROM results")[0]
    assert tuple(row) == (0.5, 0.03125, 4000, 0.0625)


def test_result_without_a_mask_leaves_the_masked_error_null(tmp_path):
    store = Store(tmp_path / "mcrt.sqlite")
    job_id = _add_job(store)
    unmasked = {"status": "ok", "metrics": dict(RESULT["metrics"], rmse_masked=None,
                                                rmse_masked_pixels=None)}
    store.record_success(job_id, unmasked, 1.0, "render.exr", "checksum", None)
    row = store.query("SELECT rmse_masked, rmse_masked_pixels, rmse_display FROM results")[0]
    assert tuple(row) == (None, None, 0.0625)


# The migration that added the columns; a database one version older has not run it.
ADDED_AT = MIGRATIONS.index(_masked_and_display_errors)


def test_an_older_database_gains_the_columns_and_keeps_its_rows(tmp_path):
    path = tmp_path / "old.sqlite"
    db = sqlite3.connect(path)
    for script in MIGRATIONS[:ADDED_AT]:
        if callable(script):
            script(db)
        else:
            db.executescript(script)
    db.execute("CREATE TABLE schema_version (version INTEGER NOT NULL)")
    db.execute("INSERT INTO schema_version VALUES (?)", (ADDED_AT,))
    db.execute("INSERT INTO jobs (identity, kind, job_json, renderer_version, scene_digest, spp,"
               " pixels, status, updated_at) VALUES ('old', 'study', '{}', '0.2.0', 'd', 4, 16,"
               " 'done', 0)")
    db.execute("INSERT INTO results (job_id, rmse, wall_s, image_path, image_checksum, "
               "result_json, recorded_at) VALUES (1, 0.75, 1.0, 'a.exr', 'c', ?, 0)",
               (json.dumps({"status": "ok"}),))
    db.commit()
    db.close()
    store = Store(path)
    assert store.query("SELECT version FROM schema_version")[0]["version"] == SCHEMA_VERSION
    row = store.query("SELECT rmse, rmse_masked, rmse_display FROM results")[0]
    assert tuple(row) == (0.75, None, None)
