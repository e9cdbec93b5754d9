"""`mcrt plan` only reads: no database, folder or file appears, and an existing results folder
keeps every byte; `mcrt run` is what records the plan. (A reader of a WAL database, `mcrt
report` alike, may leave SQLite's empty -wal and -shm side files: no content.)"""

import hashlib

from conftest import tiny_study


def _snapshot(folder) -> dict:
    for side_file in folder.rglob("*.sqlite-wal"):
        assert side_file.stat().st_size == 0, "a reader wrote to the WAL"
    return {path.relative_to(folder): hashlib.sha256(path.read_bytes()).hexdigest()
            for path in sorted(folder.rglob("*")) if path.is_file()
            and not path.name.endswith(("-wal", "-shm"))}


def test_plan_writes_nothing_before_or_after_a_run(mcrt, tmp_path):
    config = mcrt.write_config(tiny_study())
    before = _snapshot(tmp_path)
    first = mcrt.run("plan", config)
    assert "12 jobs, 0 done, 0 failed, 12 to run" in first.stdout
    assert _snapshot(tmp_path) == before and not mcrt.db.parent.exists()

    mcrt.run("run", config, "--no-plots", "--no-html")
    after_run = _snapshot(tmp_path)
    second = mcrt.run("plan", config)
    assert "12 jobs, 12 done, 0 failed, 0 to run" in second.stdout
    assert "reference samples left: 0" in second.stdout
    assert _snapshot(tmp_path) == after_run

    # A changed config is planned against the store without recording it.
    bigger = mcrt.write_config(tiny_study(axes={"spp": [1, 4, 16, 32], "sampler": [
        {"type": "independent"}]}))
    after_run = _snapshot(tmp_path)
    third = mcrt.run("plan", bigger)
    assert "8 jobs, 6 done, 0 failed, 2 to run" in third.stdout
    assert _snapshot(tmp_path) == after_run
    assert mcrt.scalar("SELECT COUNT(*) FROM study_jobs") == 12
