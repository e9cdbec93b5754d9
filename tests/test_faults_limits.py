"""Inputs that validated but could not run, sizes nothing bounded, and tracebacks where one line
belongs (issue 28, items 2, 3, 6 and 7), each run as the attack and checked for its refusal."""

import json
import os
import resource
import sqlite3
import subprocess
from pathlib import Path

import pytest
from conftest import SCENES, Mcrt, tiny_study
from mcrt.plan_limit import DEFAULT_MAX_JOBS, job_count
from test_security_runner import cornell_with_external_buffer, one_job_study, plan


def assert_one_line(completed: subprocess.CompletedProcess, code: int, *words: str) -> None:
    assert completed.returncode == code, completed.stderr
    assert "Traceback" not in completed.stderr, completed.stderr
    for word in words:
        assert word in completed.stderr, completed.stderr


# ---- 2. bounded plans ----------------------------------------------------------------------

def test_a_plan_of_ten_million_jobs_is_refused_in_one_line_before_any_is_built(mcrt):
    config = tiny_study(axes={"spp": list(range(1, 101))}, seeds=list(range(100_000)))
    completed = plan(mcrt, config)
    assert_one_line(completed, 2, "10,000,000 jobs", "MCRT_MAX_JOBS")
    assert completed.stderr.count("\n") == 1
    # The limit is configurable: raised, a plan of 200 jobs passes; lowered, it is refused.
    small = tiny_study(seeds=list(range(40)))
    assert plan(mcrt, small, {"MCRT_MAX_JOBS": "240"}).returncode == 0
    assert_one_line(plan(mcrt, small, {"MCRT_MAX_JOBS": "239"}), 2, "240 jobs")
    assert_one_line(plan(mcrt, small, {"MCRT_MAX_JOBS": "many"}), 2, "MCRT_MAX_JOBS")


def test_every_shipped_study_is_within_the_default_limit():
    from mcrt.config import load_study

    for path in sorted((SCENES.parent / "studies").glob("*.json")):
        assert job_count(load_study(path)) <= DEFAULT_MAX_JOBS / 10, path


# ---- 3. oversized buffer files -------------------------------------------------------------

def sparse_buffer_scene(folder: Path, size: int) -> Path:
    """The Cornell box with its buffer in a file of `size` bytes (sparse: nothing is written)
    behind a byteLength of 12."""
    document = cornell_with_external_buffer(folder, "big.bin")
    with open(folder / "big.bin", "r+b") as stream:
        stream.truncate(size)
    document["buffers"][0]["byteLength"] = 12
    scene = folder / "big.gltf"
    scene.write_text(json.dumps(document))
    return scene


def test_plan_refuses_a_huge_buffer_file_without_reading_it(mcrt, tmp_path):
    scene = sparse_buffer_scene(tmp_path, 2 << 30)
    completed = plan(mcrt, one_job_study(scene))
    assert_one_line(completed, 2, "refused before reading", "byteLength")


def test_worker_refuses_a_huge_buffer_file_without_reading_it(tmp_path, renderer):
    scene = sparse_buffer_scene(tmp_path, 5 << 30)
    job = tmp_path / "job.json"
    job.write_text(json.dumps({"scene": str(scene), "resolution": [4, 4], "spp": 1}))
    completed = subprocess.run([renderer, "render", job], capture_output=True, text=True,
                               timeout=60, check=False)
    assert completed.returncode == 2, completed.stderr
    result = json.loads(completed.stdout.splitlines()[-1])
    assert result["status"] == "input_error" and "refused before reading" in result["message"]


# ---- 6. values that validate but cannot run ------------------------------------------------

def test_a_seed_base_past_the_renderers_seeds_is_refused_by_plan(mcrt):
    config = tiny_study(reference={"spp": 256, "chunks": 2, "seed_base": 2**64 - 1})
    assert_one_line(plan(mcrt, config), 2, "reference.seed_base", "2^63")
    config = tiny_study(reference={"spp": 256, "chunks": 2, "seed_base": 2**63 - 2})
    assert plan(mcrt, config).returncode == 0


@pytest.mark.parametrize("value", ["nan", "inf", "1e300", "-1", "0"])
def test_timeouts_that_no_clock_keeps_are_refused(mcrt, value):
    config = mcrt.write_config(tiny_study())
    for command in (("run", config), ("query", "SELECT 1")):
        completed = mcrt.run(*command, "--timeout", value, check=False)
        assert_one_line(completed, 2, "--timeout")


def test_a_study_name_with_a_trailing_newline_is_refused(mcrt):
    assert_one_line(plan(mcrt, tiny_study(name="abc\n")), 2, "name: expected a name")


# ---- 7. one line instead of a traceback ----------------------------------------------------

@pytest.fixture
def finished(mcrt) -> Mcrt:
    mcrt.run("run", mcrt.write_config(tiny_study(axes={"spp": [1, 4]}, seeds=[0])), "--jobs",
             "2", "--no-plots", "--no-html", "--quiet")
    return mcrt


@pytest.mark.parametrize("damage", ["truncate", "garbage"])
def test_a_damaged_render_is_one_line_in_report_html_and_not_done_in_plan(finished, damage):
    mcrt = finished
    image = Path(mcrt.file(mcrt.scalar(
        "SELECT image_path FROM results WHERE image_path LIKE 'renders/%' LIMIT 1")))
    data = image.read_bytes()
    image.write_bytes(data[:len(data) // 2] if damage == "truncate" else os.urandom(len(data)))
    report = mcrt.run("report", "tiny", "--html", "--all-seeds", check=False)
    assert_one_line(report, 1, "not a readable EXR", str(image))
    planned = mcrt.run("plan", mcrt.folder / "study.json")
    assert "1 done" in planned.stdout and "1 to run" in planned.stdout, planned.stdout


def test_a_database_of_a_newer_schema_is_one_line_for_every_command(finished):
    mcrt = finished
    mcrt.rows("SELECT 1")
    with sqlite3.connect(mcrt.db) as db:
        db.execute("UPDATE schema_version SET version = 99")
    db.close()
    for command in (("report", "tiny"), ("query", "SELECT 1"), ("studies",),
                    ("run", mcrt.folder / "study.json")):
        assert_one_line(mcrt.run(*command, check=False), 2, "schema version 99")


def test_a_symlinked_results_subfolder_is_one_line(mcrt, tmp_path):
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    mcrt.db.parent.mkdir(parents=True)
    (mcrt.db.parent / "renders").symlink_to(elsewhere)
    completed = mcrt.run("run", mcrt.write_config(tiny_study(axes={"spp": [1]}, seeds=[0])),
                         "--no-plots", "--no-html", "--quiet", check=False)
    assert_one_line(completed, 1, "symbolic link", "renders")
    assert not any(elsewhere.iterdir())


def test_a_5000_character_scene_path_is_one_line(mcrt):
    completed = plan(mcrt, tiny_study(base_job={"scene": "x" * 5000 + ".gltf"}))
    assert_one_line(completed, 2, "base_job.scene")
    assert len(completed.stderr) < 1000


def test_a_query_that_exhausts_memory_is_one_line(finished):
    # Twenty rows of 90 MB under a 1.5 GB address-space limit (so that the attack cannot reach
    # the machine's memory): a MemoryError traceback before, one line now.
    sql = ("WITH RECURSIVE n(i) AS (SELECT 1 UNION ALL SELECT i + 1 FROM n WHERE i < 20) "
           "SELECT printf('%.*c', 90000000, 'x') FROM n")

    def limit_memory() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (1500 << 20, 1500 << 20))

    completed = subprocess.run(finished.command("query", sql, "--timeout", "60"),
                               capture_output=True, text=True, env=finished.environment(),
                               timeout=120, check=False, preexec_fn=limit_memory)
    assert completed.returncode in (1, 2), completed.stderr[-2000:]
    assert "Traceback" not in completed.stderr and "memory" in completed.stderr
    assert completed.stdout == ""
