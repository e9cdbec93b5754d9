"""A study's design on record (docs/studies.md): expectations registered at the first render and
every change reported; seeds added in looks fixed in advance until the expectations settle;
references sized by a pilot. Small real studies (8x8 pixels) against the real renderer."""

import json
import signal
import stat
import subprocess
import time
from pathlib import Path

import pytest
from conftest import REPO_ROOT, tiny_study
from mcrt.config import ConfigError, parse_study, seed_looks
from mcrt.settling import size_for

CONFIG_PATH = REPO_ROOT / "configs" / "x.json"


def _errors(**overrides) -> list[str]:
    try:
        parse_study(tiny_study(**overrides), CONFIG_PATH)
    except ConfigError as error:
        return error.errors
    return []


def test_ranges_are_validated_with_one_line_naming_the_key():
    assert _errors(seeds={"min": 4, "max": 64}) == []
    assert _errors(seeds={"min": 1, "max": 8}) == [
        "seeds.min: expected an integer in 2..1024 (two seeds at least: an interval needs a "
        "spread), got 1"]
    assert [e.split(":")[0] for e in _errors(seeds={"min": 8, "max": 4})] == ["seeds.max"]
    assert [e.split(":")[0] for e in _errors(seeds={"min": 4, "max": 4096})] == ["seeds.max"]
    assert [e.split(":")[0] for e in _errors(seeds={"min": 4, "max": 8, "step": 2})] == [
        "seeds.step"]
    assert _errors(reference={"spp": {"min": 256, "max": 4096}, "chunks": 2}) == []
    assert [e.split(":")[0] for e in _errors(reference={"spp": {"min": 256, "max": 128},
                                                         "chunks": 2})] == ["reference.spp.max"]
    assert [e.split(":")[0] for e in _errors(reference={"spp": {"min": 255, "max": 1024},
                                                         "chunks": 2})] == ["reference.spp.min"]


def test_looks_double_from_min_to_max_and_a_list_is_one_look():
    assert seed_looks({"min": 4, "max": 64}) == [4, 8, 16, 32, 64]
    assert seed_looks({"min": 4, "max": 50}) == [4, 8, 16, 32, 50]
    assert seed_looks({"min": 4, "max": 4}) == [4]
    assert seed_looks([0, 1, 2]) == [3]


def test_reference_size_is_the_power_of_two_its_noise_needs_capped_at_max():
    # Noise 1e-3 at 256 spp against an error of 1.1e-2 (1e-2 resolved): 5 % needs 512 spp.
    assert size_for(1e-3, 1.1e-2, (256, 4096), 0.05).spp == 512
    enough = size_for(1e-5, 1e-2, (256, 4096), 0.05)
    assert enough.spp == 256 and not enough.capped
    capped = size_for(1e-3, 1.1e-3, (256, 1024), 0.05)
    assert capped.spp == 1024 and capped.capped and capped.predicted_spp > 1024


def _study(name: str, seeds, sampler_axis: list, expectation: dict, **overrides) -> dict:
    config = tiny_study(name=name, seeds=seeds, axes={"spp": [4], **sampler_axis},
                        reference={"spp": 256, "chunks": 2}, expectations=[expectation])
    config["base_job"]["resolution"] = [8, 8]
    config.update(overrides)
    return config


# The same estimator under two names: at 1 spp one stratum is one uniform sample, so
# stratified is independent sampling with other random numbers, and a difference stays
# unresolved however many seeds.
NULL_AXES = {"spp": [1], "sampler": [{"type": "independent"}, {"type": "stratified"}]}
NULL_EXPECTATION = {"type": "compare", "algorithm": "sampler=stratified", "is": "lower",
                    "than": "sampler=independent", "why": "the same estimator"}
# NEE against none in the Cornell box: an order of magnitude, decided at once.
NEE_AXES = {"integrator.nee": [True, False]}
NEE_EXPECTATION = {"type": "compare", "algorithm": "integrator.nee=true", "is": "lower",
                   "than": "integrator.nee=false", "why": "NEE lowers the error"}


def _null_study(name="null") -> dict:
    config = _study(name, {"min": 4, "max": 8}, {}, NULL_EXPECTATION)
    config["axes"] = dict(NULL_AXES)
    return config


def _seeds_by_cell(mcrt, study: str) -> dict:
    return dict(mcrt.rows("SELECT s.algorithm, COUNT(*) FROM study_jobs s JOIN studies t ON "
                          "t.id = s.study_id WHERE t.name = ? GROUP BY 1", (study,)))


def test_an_undecided_expectation_gets_the_next_looks_seeds(mcrt):
    config = mcrt.write_config(_null_study())
    before = mcrt.run("plan", config).stdout
    assert "looks at 4, 8 seeds" in before and "unknown until the first look" in before
    mcrt.run("run", config, "--no-plots", "--no-html")
    assert _seeds_by_cell(mcrt, "null") == {"sampler=independent": 8, "sampler=stratified": 8}
    looks = mcrt.rows("SELECT look, seeds, added FROM seed_looks WHERE study = 'null' "
                      "ORDER BY look")
    assert looks == [(0, 4, 2), (1, 8, 0)]
    assert mcrt.rows("SELECT DISTINCT seeds FROM seed_look_cells WHERE study = 'null'") == [(8,)]
    # The report rests on the 8 seeds and grades at 5 % split over the two looks.
    report = json.loads(mcrt.run("report", "null", "--format", "json").stdout)
    assert report["expectations"][0]["grade"] == "not settled"
    assert "8 seeds" in report["expectations"][0]["seeds"]
    assert any("looks at 4, 8 seeds" in line for line in report["design"]["looks"])
    # A rerun and `mcrt plan` see the same 16 jobs; nothing is rendered again.
    attempts = mcrt.scalar("SELECT SUM(attempts) FROM jobs")
    after = mcrt.run("plan", config).stdout
    assert "16 jobs, 16 done, 0 failed, 0 to run" in after
    assert "[0] the same estimator: not settled" in after
    mcrt.run("run", config, "--no-plots", "--no-html")
    assert mcrt.scalar("SELECT SUM(attempts) FROM jobs") == attempts


def test_a_decided_expectation_stops_at_the_first_look(mcrt):
    config = _study("nee", {"min": 4, "max": 16}, NEE_AXES, NEE_EXPECTATION)
    mcrt.run("run", mcrt.write_config(config), "--no-plots", "--no-html")
    assert _seeds_by_cell(mcrt, "nee") == {"integrator.nee=true": 4,
                                           "integrator.nee=false": 4}
    assert mcrt.rows("SELECT look, seeds, undecided, added FROM seed_looks") == [(0, 4, 0, 0)]
    plan = mcrt.run("plan", mcrt.write_config(config)).stdout
    assert "[0] NEE lowers the error: holds (4 seeds paired)" in plan


def _sigint_default() -> None:
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def test_ctrl_c_during_a_look_resumes_with_the_same_jobs(mcrt, renderer, tmp_path):
    # The second look's seeds (4..7) hang, deaf to SIGINT, so the run is interrupted after
    # the first look's decision was recorded and before its seeds rendered.
    wrapper = tmp_path / "hang-after-look-1"
    wrapper.write_text(f"#!/bin/sh\nif [ -f job.json ] && grep -q '\"seed\": [4-7][,}}]' "
                       f"job.json; then trap '' INT; exec sleep 600; fi\n"
                       f"exec {renderer} \"$@\"\n")
    wrapper.chmod(wrapper.stat().st_mode | stat.S_IEXEC)
    config = mcrt.write_config(_null_study())
    process = subprocess.Popen(mcrt.command("run", config, "--jobs", "2", "--no-plots",
                                            "--no-html", "--quiet"),
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               env=mcrt.environment(wrapper), start_new_session=True,
                               preexec_fn=_sigint_default)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        if mcrt.db.exists() and _looks(mcrt) and _running(mcrt) == 2:
            break
        time.sleep(0.2)
    else:
        process.kill()
        pytest.fail("the run never reached the second look")
    process.send_signal(signal.SIGINT)
    process.communicate(timeout=60)
    assert process.returncode == 130
    assert mcrt.rows("SELECT look, added FROM seed_looks") == [(0, 2)]
    # Between the two: `mcrt plan` already counts the second look's seeds.
    assert "16 jobs, 8 done" in mcrt.run("plan", config).stdout
    mcrt.run("run", config, "--no-plots", "--no-html")
    assert _seeds_by_cell(mcrt, "null") == {"sampler=independent": 8, "sampler=stratified": 8}
    assert mcrt.rows("SELECT look, added FROM seed_looks ORDER BY look") == [(0, 2), (1, 0)]


def _looks(mcrt) -> list:
    try:
        return mcrt.rows("SELECT look FROM seed_looks")
    except Exception:   # the schema is not made yet
        return []


def _running(mcrt) -> int:
    return mcrt.scalar("SELECT COUNT(*) FROM jobs WHERE status = 'running'")


def test_expectations_registered_at_the_first_render_and_changes_reported(mcrt):
    config = _study("registered", [0, 1], NEE_AXES, NEE_EXPECTATION)
    path = mcrt.write_config(config)
    mcrt.run("run", path, "--no-plots", "--no-html")
    markdown = mcrt.run("report", "registered").stdout
    assert "Expectations unchanged since the first render (" in markdown
    [(digest, registered)] = mcrt.rows("SELECT digest, registration_json FROM "
                                       "study_registrations")
    assert len(digest) == 64 and json.loads(registered)["method"] == "holm-intervals-1"
    # A rerun of the same config records nothing new; editing the reading changes nothing.
    config["reading"] = "read after the run"
    mcrt.run("run", mcrt.write_config(config), "--no-plots", "--no-html", "--replace")
    assert mcrt.scalar("SELECT COUNT(*) FROM study_registrations") == 1
    # Changing an expectation after the results, through --replace, is on record.
    config["expectations"][0]["is"] = "higher"
    mcrt.run("run", mcrt.write_config(config), "--no-plots", "--no-html", "--replace")
    report = json.loads(mcrt.run("report", "registered", "--format", "json").stdout)
    registration = report["design"]["preregistration"]
    assert registration["changed_after_results"] and not registration["unchanged"]
    [change] = registration["changes"]
    assert change["results_before"] == 4
    assert '"is":"lower"' in change["changes"][0] and '"is":"higher"' in change["changes"][0]
    assert "changed since the first render" in mcrt.run("report", "registered").stdout
    page = mcrt.run("report", "registered", "--html", "-o", mcrt.folder / "page").stdout
    assert "changed since the first render" in Path(page.strip()).read_text()


def test_a_reference_range_is_sized_by_a_pilot_before_the_jobs(mcrt):
    config = _study("sized", [0, 1], NEE_AXES, NEE_EXPECTATION,
                    reference={"spp": {"min": 16, "max": 256}, "chunks": 2})
    path = mcrt.write_config(config)
    assert "sized by a pilot at the first run" in mcrt.run("plan", path).stdout
    mcrt.run("run", path, "--no-plots", "--no-html")
    [(spp, chunks, noise, mse, capped)] = mcrt.rows(
        "SELECT spp, chunks, noise, smallest_mse, capped FROM reference_sizes")
    assert chunks == 2 * spp // 16 and noise > 0 and mse > 0
    # A 16-spp reference is far too noisy for 4-spp NEE renders at 5 %: it grows.
    assert spp > 16
    # The study's jobs are measured against the grown reference; its first chunks are the
    # smallest reference's, rendered once.
    [(study_reference_spp,)] = mcrt.rows(
        "SELECT DISTINCT f.spp FROM study_jobs s JOIN reference_images f ON f.id = "
        "s.reference_id")
    assert study_reference_spp == spp
    assert mcrt.scalar("SELECT COUNT(*) FROM jobs WHERE kind = 'reference_chunk'") == chunks
    plan = mcrt.run("plan", path).stdout
    assert f"{spp} spp in {chunks} chunks" in plan and "4 jobs, 4 done" in plan
    attempts = mcrt.scalar("SELECT SUM(attempts) FROM jobs")
    mcrt.run("run", path, "--no-plots", "--no-html")
    assert mcrt.scalar("SELECT SUM(attempts) FROM jobs") == attempts
    assert "reference" in "\n".join(json.loads(mcrt.run(
        "report", "sized", "--format", "json").stdout)["design"]["references"])


def test_a_version_7_database_gains_the_design_tables_and_keeps_its_chunks(tmp_path):
    import sqlite3

    from mcrt.store import MIGRATIONS, Store

    path = tmp_path / "old.sqlite"
    db = sqlite3.connect(path)
    for script in MIGRATIONS[:7]:
        if callable(script):
            script(db)
        else:
            db.executescript(script)
    db.execute("CREATE TABLE schema_version (version INTEGER NOT NULL)")
    db.execute("INSERT INTO schema_version VALUES (7)")
    db.execute("INSERT INTO jobs (identity, kind, job_json, renderer_version, scene_digest, spp,"
               " pixels, updated_at) VALUES ('chunk', 'reference_chunk', '{}', 'v', 'd', 8, 4, 0)")
    for identity, spp, chunks in (("small", 16, 2), ("grown", 32, 4)):
        db.execute("INSERT INTO reference_images (identity, recipe_json, image_key_json, spp, "
                   "chunks) VALUES (?, '{}', '{}', ?, ?)", (identity, spp, chunks))
    db.execute("INSERT INTO reference_chunks VALUES (1, 0, 1, 8)")
    db.commit()
    db.close()
    store = Store(path)
    # The grown reference's first chunk is the small one's job.
    with store.transaction() as connection:
        store.add_reference_chunk(connection, 2, 0, 1, 8)
    assert [tuple(row) for row in store.query("SELECT * FROM reference_chunks")] == [
        (1, 0, 1, 8), (2, 0, 1, 8)]
    assert store.register("s", "a" * 64, "{}") and not store.register("s", "a" * 64, "{}")
    assert store.seed_looks("s", "design") == []


def test_a_suites_undecided_cells_are_taken_scene_by_scene():
    from mcrt.report import Report
    from mcrt.settling import undecided_cells
    from mcrt.verdict import HOLDS, NOT_SETTLED, PART, Outcome

    def outcome(grade, cells):
        return Outcome(0, "compare", grade, "", "", "", undecided_cells=cells)

    box = Report(None, outcomes=[outcome(HOLDS, []), outcome(PART, [("a", 4)])])
    spheres = Report(None, outcomes=[outcome(NOT_SETTLED, [("a", 4), ("b", 4)]),
                                     outcome(HOLDS, [])])
    suite = Report(None, outcomes=box.outcomes + spheres.outcomes,
                   scenes={"box": box, "spheres": spheres})
    assert undecided_cells(suite, "unused") == (
        {("box", "a", 4), ("spheres", "a", 4), ("spheres", "b", 4)}, 2)
    assert undecided_cells(box, "box") == ({("box", "a", 4)}, 1)
