"""Integration studies go through the same planner, store and executor loop as renders: their
points are jobs with claims, timeouts and retries, and a database of schema 2 keeps its
integration rows as done jobs."""

import json
import sqlite3
import stat

from mcrt.store import MIGRATIONS, Store

INTEGRALS = {"kind": "integrate", "name": "integrals", "claim": "MC RMSE ~ N^-1/2",
             "integrands": ["disk"], "samplers": [{"type": "independent"}], "counts": [16, 64],
             "seeds": [0], "trials": 2}


def test_an_integration_job_is_killed_at_the_timeout_and_retried(mcrt, renderer, tmp_path):
    slow = tmp_path / "slow-render"   # slow for N = 64 only: the 1-point name check passes
    slow.write_text(f"""#!/bin/sh
case "$*" in *"--count 64 "*) sleep 30;; esac
exec {renderer} "$@"
""")
    slow.chmod(slow.stat().st_mode | stat.S_IEXEC)
    path = mcrt.write_config(INTEGRALS)
    timed_out = mcrt.run("run", path, "--timeout", "1", renderer=slow, check=False)
    assert timed_out.returncode == 1
    assert "failed: disk independent spp=64 seed=0: timed out after" in timed_out.stderr
    assert mcrt.rows("SELECT kind, status, attempts FROM jobs ORDER BY spp") == [
        ("integration", "done", 1), ("integration", "failed", 1)]
    assert "1 failed" in mcrt.run("plan", path).stdout
    mcrt.run("run", path, "--retry")
    assert mcrt.rows("SELECT status, attempts FROM jobs ORDER BY spp") == [("done", 1),
                                                                          ("done", 2)]


def test_schema_2_integration_rows_become_done_jobs(tmp_path):
    path = tmp_path / "old.sqlite"
    with sqlite3.connect(path) as db:
        db.execute("CREATE TABLE schema_version (version INTEGER NOT NULL)")
        db.execute("INSERT INTO schema_version VALUES (2)")
        for script in MIGRATIONS[:2]:
            db.executescript(script)
        db.execute("INSERT INTO studies (name, claim, config_json, updated_at) VALUES "
                   "('old', 'c', '{}', 0)")
        db.execute("INSERT INTO jobs (identity, kind, job_json, renderer_version, scene_digest, "
                   "spp, pixels, status, updated_at) VALUES ('r1', 'study', '{}', '0.1', 's', 4, "
                   "16, 'done', 0)")
        db.execute("INSERT INTO reference_images (identity, recipe_json, image_key_json, spp, "
                   "chunks) VALUES ('ref', '{}', '{}', 8, 2)")
        db.execute("INSERT INTO study_jobs VALUES (1, 1, 1, NULL, 'all', 4, 0)")
        db.execute("INSERT INTO integration_results (identity, integrand, dims, sampler_json, "
                   "count, trials, seed, renderer_version, mse, mse_standard_error, "
                   "mean_estimate, exact, wall_s, result_json, recorded_at) VALUES ('i1', "
                   "'disk', 2, '{\"type\": \"sobol\"}', 16, 8, 3, '0.1', 0.5, 0.1, 0.7, 0.78, "
                   "0.01, '{}', 0)")
    store = Store(path)
    [job] = store.query("SELECT id, kind, status, job_json FROM jobs WHERE identity = 'i1'")
    assert (job["kind"], job["status"]) == ("integration", "done")
    assert json.loads(job["job_json"]) == {"integrand": "disk", "sampler": {"type": "sobol"},
                                           "count": 16, "trials": 8, "seed": 3}
    assert [tuple(row) for row in store.query("SELECT job_id, mse FROM integration_results")] \
        == [(job["id"], 0.5)]
    assert len(store.query("SELECT * FROM study_jobs")) == 1
    assert store.query("PRAGMA foreign_key_check") == []
