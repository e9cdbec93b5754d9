"""Faults of the files the runner keeps: a full results folder, a read-only one, a damaged
database, truncated reference images. Each test shows what survives (every finished result,
byte for byte), the one line that is printed, and that a rerun repairs the rest.

The full folder is a real tmpfs of a few hundred KiB and the read-only folder a real read-only
bind mount (root ignores chmod), so ENOSPC and EROFS come from the kernel, not from a mock."""

import hashlib
import os
import random
import shutil
import sqlite3
import subprocess
from pathlib import Path

import pytest
from conftest import tiny_study
from mcrt.canonical import file_checksum


def _mount(*arguments) -> None:
    completed = subprocess.run(["mount", *map(str, arguments)], capture_output=True, text=True,
                               check=False)
    if completed.returncode != 0:
        pytest.skip(f"cannot mount here (needs root): {completed.stderr.strip()}")


@pytest.fixture
def mount_point(tmp_path):
    """A folder to mount on, unmounted after the test (lazily, should a runner still hold it)."""
    mounts = []

    def make(name: str) -> Path:
        folder = tmp_path / name
        folder.mkdir(parents=True, exist_ok=True)
        mounts.append(folder)
        return folder

    yield make
    for folder in reversed(mounts):
        subprocess.run(["umount", "-l", str(folder)], capture_output=True, check=False)


def finished_results(mcrt) -> dict[int, tuple]:
    """job id -> (image checksum, recorded_at) of every recorded result."""
    return {job_id: (checksum, recorded) for job_id, checksum, recorded in
            mcrt.rows("SELECT job_id, image_checksum, recorded_at FROM results")}


def assert_results_kept(mcrt, before: dict[int, tuple]) -> None:
    """Every result recorded before is still there, unchanged, and its image is intact."""
    after = finished_results(mcrt)
    assert {job_id: after.get(job_id) for job_id in before} == before
    for image, checksum in mcrt.rows("SELECT image_path, image_checksum FROM results"):
        assert file_checksum(mcrt.file(image)) == checksum, image


def assert_database_intact(mcrt) -> None:
    assert mcrt.rows("PRAGMA quick_check") == [("ok",)]


def one_line(stderr: str, needle: str) -> str:
    """The single stderr line carrying `needle`; no traceback anywhere."""
    assert "Traceback" not in stderr, stderr
    lines = [line for line in stderr.splitlines() if needle in line]
    assert len(lines) == 1, stderr
    return lines[0]


def study_jobs_done(mcrt) -> int:
    return mcrt.scalar("SELECT COUNT(*) FROM jobs WHERE kind = 'study' AND status = 'done'")


def test_full_results_folder_stops_with_one_line_and_a_rerun_finishes(mcrt, mount_point):
    mcrt.folder = mount_point("full")
    mcrt.db = mcrt.folder / "results" / "mcrt.sqlite"
    _mount("-t", "tmpfs", "-o", "size=1m", "tmpfs", mcrt.folder)
    small = mcrt.write_config(tiny_study(axes={"spp": [1]}, seeds=[0, 1]), "small.json")
    mcrt.run("run", small, "--no-plots", "--quiet")
    before = finished_results(mcrt)
    assert len(before) == 2 + 2   # two jobs, two reference chunks
    # Leave room for the plan and a few images, not for all 18 jobs of the larger study.
    free = os.statvfs(mcrt.folder)
    filler = mcrt.folder / "filler"
    filler.write_bytes(b"\0" * (free.f_bavail * free.f_frsize - 192 * 1024))
    large = mcrt.write_config(tiny_study(axes={"spp": [1, 2, 4, 8, 16, 32]}, seeds=[0, 1, 2]),
                              "large.json")
    # --replace: the larger config keeps the study's name, to reuse its results.
    stopped = mcrt.run("run", large, "--jobs", "2", "--no-plots", "--quiet", "--replace",
                       check=False)
    assert stopped.returncode == 1, stopped.stderr
    line = one_line(stopped.stderr, "mcrt: cannot write")
    assert "No space left on device" in line or "database or disk is full" in line, line
    assert "run again" in line
    assert_database_intact(mcrt)
    assert_results_kept(mcrt, before)
    done_when_full = study_jobs_done(mcrt)
    assert 2 < done_when_full < 18   # the run got some way before the disk filled
    assert f"stopped with {done_when_full} of 18 jobs" in line
    assert not list(mcrt.folder.rglob("*.tmp"))   # torn temporaries are removed, not left
    filler.unlink()
    kept = finished_results(mcrt)
    mcrt.run("run", large, "--jobs", "2", "--no-plots", "--quiet", "--replace")
    assert_results_kept(mcrt, kept)
    assert study_jobs_done(mcrt) == 18


def test_full_disk_under_plots_and_pages_prints_one_line_and_keeps_every_result(mcrt, mount_point):
    config = mcrt.write_config(tiny_study(axes={"spp": [1, 4]}, seeds=[0]))
    mcrt.run("run", config, "--no-plots", "--no-html", "--quiet")
    before = finished_results(mcrt)
    full = mount_point("full-plots")
    _mount("-t", "tmpfs", "-o", "size=64k", "tmpfs", full)
    free = os.statvfs(full)
    (full / "filler").write_bytes(b"\0" * (free.f_bavail * free.f_frsize))
    for command in (["plot", "tiny", "-o", full / "plots"],
                    ["report", "tiny", "--html", "-o", full / "page"]):
        stopped = mcrt.run(*command, check=False)
        assert stopped.returncode == 1, stopped.stderr
        line = one_line(stopped.stderr, "mcrt: cannot write")
        assert "No space left on device" in line and "every result is recorded" in line, line
        assert str(full) in line, line
    assert_results_kept(mcrt, before)
    assert_database_intact(mcrt)


def test_read_only_results_folder_loses_nothing_and_a_rerun_finishes(mcrt, mount_point):
    config = mcrt.write_config(tiny_study(axes={"spp": [1, 4]}))
    # (1) The renders folder read-only, the database writable: the references are built, the
    # first study image fails, the run stops; nothing recorded points at a missing image.
    renders = mount_point("results/renders")
    _mount("--bind", renders, renders)
    _mount("-o", "remount,bind,ro", renders)
    stopped = mcrt.run("run", config, "--no-plots", "--quiet", check=False)
    assert stopped.returncode == 1
    line = one_line(stopped.stderr, "mcrt: cannot write")
    assert "Read-only file system" in line and str(renders) in line, line
    assert study_jobs_done(mcrt) == 0
    assert mcrt.scalar("SELECT COUNT(*) FROM reference_images WHERE checksum IS NOT NULL") == 1
    assert_database_intact(mcrt)
    subprocess.run(["umount", renders], check=True)
    references = finished_results(mcrt)
    mcrt.run("run", config, "--no-plots", "--quiet")
    assert_results_kept(mcrt, references)
    assert study_jobs_done(mcrt) == 4
    # (2) The whole results folder read-only, in both states SQLite may find it in: no WAL index
    # beside the file (every connection closed), or one an earlier reader left behind. The run
    # refuses before rendering and names the folder; the report still reads the database.
    before, database = finished_results(mcrt), mcrt.db.read_bytes()
    larger = mcrt.write_config(tiny_study(axes={"spp": [1, 4, 16]}))
    wal_index = mcrt.db.with_name(mcrt.db.name + "-shm")
    mount_point("results")
    for index_left_behind in (False, True):
        reader = sqlite3.connect(mcrt.db)
        reader.execute("SELECT COUNT(*) FROM results").fetchall()
        if not index_left_behind:
            reader.close()   # the last connection: SQLite checkpoints and removes -wal, -shm
        assert wal_index.exists() == index_left_behind
        _mount("--bind", mcrt.db.parent, mcrt.db.parent)
        _mount("-o", "remount,bind,ro", mcrt.db.parent)
        reader.close()   # on the read-only mount it cannot remove them
        assert wal_index.exists() == index_left_behind
        refused = mcrt.run("run", larger, "--no-plots", "--quiet", "--replace", check=False)
        assert refused.returncode == 2, refused.stderr
        line = one_line(refused.stderr, "is read-only")
        assert line.startswith(f"--db: {mcrt.db}: {mcrt.db.parent} is read-only"), line
        assert mcrt.db.read_bytes() == database
        assert "| algorithm | spp |" in mcrt.run("report", "tiny").stdout
        subprocess.run(["umount", mcrt.db.parent], check=True)
    mcrt.run("run", larger, "--no-plots", "--quiet", "--replace")
    assert_results_kept(mcrt, before)
    assert study_jobs_done(mcrt) == 6


DAMAGES = {
    # The file's bytes replaced by noise of the same length (fixed seed).
    "garbage": lambda data: random.Random(1).randbytes(len(data)),
    "truncated to half": lambda data: data[: len(data) // 2],
    # One page in the middle overwritten: the b-tree no longer parses.
    "one page overwritten": lambda data: (data[:4096 * 4] + random.Random(2).randbytes(4096)
                                          + data[4096 * 5:]),
}


def test_damaged_database_is_refused_untouched(mcrt):
    config = mcrt.write_config(tiny_study(axes={"spp": [1, 4]}))
    mcrt.run("run", config, "--no-plots", "--quiet")
    attempts = mcrt.scalar("SELECT SUM(attempts) FROM jobs")
    intact = mcrt.db.parent / "intact.sqlite"
    shutil.copyfile(mcrt.db, intact)
    assert len(intact.read_bytes()) >= 4096 * 6
    for damage, make in DAMAGES.items():
        mcrt.db.write_bytes(make(intact.read_bytes()))
        damaged = hashlib.sha256(mcrt.db.read_bytes()).hexdigest()
        for command in (("run", config, "--no-plots"), ("report", "tiny"),
                        ("query", "SELECT COUNT(*) FROM results")):
            refused = mcrt.run(*command, check=False)
            assert refused.returncode == 2, (damage, command, refused.stderr)
            line = one_line(refused.stderr, "not an intact SQLite database")
            assert line.startswith(f"--db: {mcrt.db}: ") and "left untouched" in line, line
            assert hashlib.sha256(mcrt.db.read_bytes()).hexdigest() == damaged, damage
    # Repair 1: the backup restored, a rerun renders nothing.
    shutil.copyfile(intact, mcrt.db)
    mcrt.run("run", config, "--no-plots", "--quiet")
    assert mcrt.scalar("SELECT SUM(attempts) FROM jobs") == attempts
    # Repair 2: the damaged file moved aside, a rerun renders everything again, the same images.
    images = dict(mcrt.rows("SELECT j.identity, r.image_checksum FROM jobs j JOIN results r "
                            "ON r.job_id = j.id"))
    mcrt.db.rename(mcrt.db.with_name("damaged.sqlite"))
    mcrt.run("run", config, "--no-plots", "--quiet")
    assert dict(mcrt.rows("SELECT j.identity, r.image_checksum FROM jobs j JOIN results r "
                          "ON r.job_id = j.id")) == images


def test_truncated_reference_and_chunk_are_detected_and_rendered_again(mcrt):
    config = mcrt.write_config(tiny_study(axes={"spp": [1, 4]}))
    mcrt.run("run", config, "--no-plots", "--quiet")
    [(reference, checksum)] = mcrt.rows("SELECT path, checksum FROM reference_images")
    reference = mcrt.file(reference)
    study_attempts = mcrt.rows("SELECT id, attempts FROM jobs WHERE kind = 'study' ORDER BY id")
    chunks = mcrt.rows("SELECT c.chunk_index, j.attempts, r.image_path FROM reference_chunks c "
                       "JOIN jobs j ON j.id = c.job_id JOIN results r ON r.job_id = j.id "
                       "ORDER BY c.chunk_index")
    os.truncate(reference, os.path.getsize(reference) // 2)
    os.truncate(mcrt.file(chunks[0][2]), 10)
    rerun = mcrt.run("run", config, "--no-plots", "--quiet")
    assert reference in one_line(rerun.stderr, "fails its checksum")
    # The truncated chunk alone is rendered again; the merge is byte-identical (deterministic).
    assert mcrt.rows("SELECT j.attempts FROM reference_chunks c JOIN jobs j ON j.id = c.job_id "
                     "ORDER BY c.chunk_index") == [(chunks[0][1] + 1,), (chunks[1][1],)]
    assert file_checksum(reference) == checksum
    assert mcrt.rows("SELECT id, attempts FROM jobs WHERE kind = 'study' ORDER BY id") \
        == study_attempts

