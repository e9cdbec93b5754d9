"""A job's result is written once: a second record of the same job (a second runner that
finished it too, a replayed completion) leaves the first one exactly as it was. With INSERT OR
REPLACE the second would silently replace it (issue 15, bug 7)."""

from mcrt.store import Store


def _job(store: Store, identity: str, kind: str) -> int:
    with store.transaction() as db:
        return store.add_job(db, identity, kind, {"spp": 1}, "0.2.0", "scene", 1, 4)


def test_a_second_record_of_a_render_keeps_the_first(tmp_path):
    store = Store(tmp_path / "mcrt.sqlite")
    job_id = _job(store, "render", "study")
    first = {"status": "ok", "metrics": {"rmse": 0.25}, "timings": {"render_s": 1.0}}
    store.record_success(job_id, first, 1.5, "first.exr", "c1", 0.06)
    store.record_success(job_id, {"status": "ok", "metrics": {"rmse": 0.75}}, 9.0, "second.exr",
                         "c2", 0.5)
    rows = store.query("SELECT rmse, render_s, wall_s, image_checksum, corrected_mse, "
                       "image_path FROM results WHERE job_id = ?", (job_id,))
    assert [tuple(row)[:5] for row in rows] == [(0.25, 1.0, 1.5, "c1", 0.06)]
    assert rows[0]["image_path"].endswith("first.exr")
    assert store.job_status(job_id) == "done"


def test_a_second_record_of_an_integration_keeps_the_first(tmp_path):
    store = Store(tmp_path / "mcrt.sqlite")
    job_id = _job(store, "integral", "integration")
    line = {"dims": 2, "mse": 0.01, "mse_standard_error": 0.001, "mean_estimate": 0.78,
            "exact": 0.785}
    store.record_integration(job_id, line, 0.5)
    store.record_integration(job_id, dict(line, mse=0.09), 7.0)
    rows = store.query("SELECT mse, wall_s FROM integration_results WHERE job_id = ?", (job_id,))
    assert [tuple(row) for row in rows] == [(0.01, 0.5)]
