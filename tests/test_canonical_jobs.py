"""One identity per render: the renderer fills in every default (`mcrt-render canonical`), the
runner plans from that canonical job, so two spellings of one render are one job, one image and
one short label."""

import json
import subprocess

from conftest import SCENES, tiny_study

SCENE = str(SCENES / "cornell-box.gltf")
SOBOL = {"type": "sobol"}
SOBOL_OWEN = {"type": "sobol", "randomize": "owen"}


def _canonical(renderer, jobs) -> subprocess.CompletedProcess:
    return subprocess.run([str(renderer), "canonical", "-"], input=json.dumps(jobs),
                          capture_output=True, text=True, timeout=30, check=False)


def test_renderer_prints_one_canonical_job_for_two_spellings(renderer, tmp_path):
    jobs = [{"scene": SCENE, "sampler": SOBOL}, {"scene": SCENE, "sampler": SOBOL_OWEN},
            {"scene": SCENE, "sampler": {"type": "sobol", "randomize": "none"}}]
    completed = _canonical(renderer, jobs)
    assert completed.returncode == 0, completed.stderr
    first, second, third = json.loads(completed.stdout)
    assert first == second != third
    assert first["sampler"] == SOBOL_OWEN and first["integrator"]["roulette"]["p"] == 0.8
    # The canonical job renders the same job_hash as either spelling.
    hashes = set()
    for job in [jobs[0], jobs[1], first]:
        line = subprocess.run([str(renderer), "render", "-"], input=json.dumps(
            dict(job, resolution=[4, 4], spp=1, threads=1)), capture_output=True, text=True,
            cwd=tmp_path, timeout=30, check=True).stdout
        hashes.add(json.loads(line)["job_hash"])
    assert len(hashes) == 1


def test_renderer_marks_an_invalid_job_of_an_array(renderer):
    completed = _canonical(renderer, [{"scene": SCENE}, {"scene": SCENE, "sampler": {
        "type": "sobol", "randomize": "bad"}}])
    assert completed.returncode == 2
    valid, invalid = json.loads(completed.stdout)
    assert valid["sampler"] == {"type": "independent"} and invalid is None
    assert "[1].sampler.randomize" in completed.stderr


def test_two_spellings_of_a_sampler_are_one_job_with_a_short_label(mcrt):
    config = mcrt.write_config(tiny_study(axes={"spp": [4], "sampler": [SOBOL, SOBOL_OWEN]}))
    plan = mcrt.run("plan", config)
    assert "2 jobs" in plan.stdout and "(2 duplicate jobs merged)" in plan.stdout
    mcrt.run("run", config, "--no-plots", "--no-html")
    assert mcrt.rows("SELECT DISTINCT algorithm FROM study_jobs") == [("sampler=sobol",)]
    stored = [json.loads(text) for (text,) in mcrt.rows(
        "SELECT job_json FROM jobs WHERE kind = 'study'")]
    assert len(stored) == 2 and all(job["sampler"] == SOBOL_OWEN for job in stored)
    # A non-default value is named in the label.
    config = mcrt.write_config(tiny_study(name="none", axes={"spp": [4], "sampler": [
        {"type": "sobol", "randomize": "none"}]}))
    mcrt.run("run", config, "--no-plots", "--no-html")
    assert ("sampler=sobol(randomize=none)",) in mcrt.rows("SELECT DISTINCT algorithm FROM "
                                                           "study_jobs")
