"""Failures are recorded while the rest go on; a SIGKILLed runner loses nothing; a damaged
reference is rendered again; two runners share one database."""

import os
import signal
import sqlite3
import stat
import time

from conftest import tiny_study


def test_crashing_job_recorded_and_retried(mcrt, renderer, tmp_path):
    # The real renderer behind a wrapper that dies like a segfault (exit 139) on seed 1.
    wrapper = tmp_path / "crashy-render"
    wrapper.write_text(f"""#!/bin/sh
if [ -f job.json ] && grep -q '"seed": 1[,}}]' job.json; then
  echo "simulated crash on seed 1" >&2
  exit 139
fi
exec {renderer} "$@"
""")
    wrapper.chmod(wrapper.stat().st_mode | stat.S_IEXEC)
    config = mcrt.write_config(tiny_study())
    crashed = mcrt.run("run", config, "--no-plots", renderer=wrapper, check=False)
    assert crashed.returncode == 1
    failures = mcrt.rows("SELECT exit_code, error, stderr FROM jobs WHERE status = 'failed'")
    assert len(failures) == 6   # every seed-1 job; the 6 seed-0 jobs finished
    assert all(code == 139 and "exit code 139" in error and "simulated crash" in stderr
               for code, error, stderr in failures)
    assert mcrt.scalar("SELECT COUNT(*) FROM jobs WHERE kind='study' AND status='done'") == 6
    assert "6 failed" in crashed.stdout
    # Without --retry failures stay; with it they are rendered by the real renderer.
    mcrt.run("run", config, "--no-plots", check=False)
    assert mcrt.scalar("SELECT COUNT(*) FROM jobs WHERE status = 'failed'") == 6
    mcrt.run("run", config, "--no-plots", "--retry")
    assert mcrt.scalar("SELECT COUNT(*) FROM jobs WHERE status != 'done'") == 0


def test_timeout_recorded(mcrt):
    # Reference chunks of 1 spp finish well inside the timeout; a 4096-spp job cannot.
    config = mcrt.write_config(tiny_study(axes={"spp": [4096]}, seeds=[0],
                                          reference={"spp": 2, "chunks": 2},
                                          base_job=dict(tiny_study()["base_job"],
                                                        resolution=[128, 128])))
    completed = mcrt.run("run", config, "--no-plots", "--timeout", "1", check=False)
    assert completed.returncode == 1
    [(exit_code, error)] = mcrt.rows("SELECT exit_code, error FROM jobs WHERE kind = 'study'")
    assert exit_code is None and error.startswith("timed out after")


def _wait_for_results(mcrt, at_least: int, process, limit_s=120):
    deadline = time.monotonic() + limit_s
    while time.monotonic() < deadline:
        if mcrt.db.exists() and process.poll() is None:
            try:
                done = mcrt.scalar("SELECT COUNT(*) FROM results r JOIN jobs j ON j.id = "
                                   "r.job_id WHERE j.kind = 'study'")
            except sqlite3.OperationalError:   # the schema may not exist yet
                done = 0
            if done >= at_least:
                return done
        assert process.poll() is None, process.communicate()
        time.sleep(0.05)
    raise AssertionError("no results appeared")


def test_sigkill_mid_study_loses_and_duplicates_nothing(mcrt):
    config = tiny_study(axes={"spp": [16, 32, 64]}, seeds=[0, 1, 2, 3])
    config["base_job"]["resolution"] = [32, 32]
    path = mcrt.write_config(config)
    process = mcrt.start("run", path, "--jobs", "2", "--no-plots", "--quiet")
    recorded = _wait_for_results(mcrt, 3, process)
    os.kill(process.pid, signal.SIGKILL)
    process.wait()   # reaped, so its pid is gone and its claims are stale at once
    total = 3 * 4
    assert recorded < total, "the study finished before the kill; make it larger"
    mcrt.run("run", path, "--jobs", "2", "--no-plots")
    rows = mcrt.rows("SELECT j.id, r.image_path FROM jobs j JOIN results r ON r.job_id = j.id "
                     "WHERE j.kind = 'study'")
    assert len(rows) == total == len({job_id for job_id, _ in rows})
    assert all(os.path.isfile(mcrt.file(image)) for _, image in rows)
    assert mcrt.scalar("SELECT COUNT(*) FROM jobs WHERE status != 'done'") == 0
    leftovers = list((mcrt.db.parent).rglob("*.tmp"))
    assert len(leftovers) <= 2   # at most the images in flight at the kill, never published


def test_damaged_reference_and_lost_chunk_are_rendered_again(mcrt):
    path = mcrt.write_config(tiny_study())
    mcrt.run("run", path, "--no-plots")
    [(reference, checksum)] = mcrt.rows("SELECT path, checksum FROM reference_images")
    reference = mcrt.file(reference)
    chunk_attempts = mcrt.rows("SELECT j.attempts FROM reference_chunks c JOIN jobs j "
                               "ON j.id = c.job_id ORDER BY c.chunk_index")
    with open(reference, "r+b") as stream:
        stream.seek(200)
        stream.write(b"garbage")
    [(chunk_image,)] = mcrt.rows("SELECT r.image_path FROM reference_chunks c JOIN results r "
                                 "ON r.job_id = c.job_id WHERE c.chunk_index = 1")
    os.remove(mcrt.file(chunk_image))
    rerun = mcrt.run("run", path, "--no-plots")
    assert "fails its checksum" in rerun.stderr
    assert mcrt.rows("SELECT j.attempts FROM reference_chunks c JOIN jobs j ON j.id = c.job_id "
                     "ORDER BY c.chunk_index") == [chunk_attempts[0], (chunk_attempts[1][0] + 1,)]
    from mcrt.canonical import file_checksum

    # The renderer is deterministic: the same chunks merge into the same reference.
    assert file_checksum(reference) == checksum == mcrt.scalar(
        "SELECT checksum FROM reference_images")
    assert mcrt.scalar("SELECT COUNT(*) FROM results") == 12 + 2


def test_two_concurrent_runners_share_one_database(mcrt):
    config = tiny_study(axes={"spp": [4, 16, 64]}, seeds=[0, 1, 2, 3])
    path = mcrt.write_config(config)
    runners = [mcrt.start("run", path, "--jobs", "1", "--no-plots", "--quiet") for _ in range(2)]
    for runner in runners:
        _stdout, stderr = runner.communicate(timeout=240)
        assert runner.returncode == 0, stderr
    assert mcrt.scalar("SELECT COUNT(*) FROM jobs WHERE kind = 'study' AND status = 'done'") == 12
    assert mcrt.scalar("SELECT COUNT(*) FROM results") == 12 + 2
    # Claims split the work: no job was rendered by both.
    assert mcrt.scalar("SELECT MAX(attempts) FROM jobs") == 1
