"""Scene suites against the real renderer: `scene` as an axis, a reference per scene, per-scene
tables and the ranking over scenes (geometric mean of MSE ratios to the baseline) recomputed
from the stored rows; and a transformed scene measured against the untransformed reference."""

import json
import math
import statistics
from pathlib import Path

from conftest import SCENES, tiny_study

BASELINE = {"sampler": {"type": "independent"}}


def suite_study(**overrides) -> dict:
    config = tiny_study("suite", axes={
        "scene": [str(SCENES / "cornell-box.gltf"), str(SCENES / "cornell-spheres.gltf")],
        "spp": [1, 4], "sampler": [{"type": "independent"}, {"type": "stratified"}]},
        baseline=BASELINE)
    del config["base_job"]["scene"]
    config.update(overrides)
    return config


def test_suite_reports_per_scene_and_the_geometric_mean_over_scenes(mcrt):
    mcrt.run("run", mcrt.write_config(suite_study()), "--jobs", "2", "--no-plots")
    # One reference per scene, each rendering its own scene.
    references = mcrt.rows("SELECT image_key_json FROM reference_images")
    assert sorted(Path(json.loads(key)["scene"]).stem for (key,) in references) == [
        "cornell-box", "cornell-spheres"]
    # The ranking metric: by default the emitter-masked RMSE (docs/config.md, "The metric").
    raw = mcrt.rows("SELECT j.job_json, s.algorithm, s.spp, r.rmse_masked FROM study_jobs s "
                    "JOIN jobs j ON j.id = s.job_id JOIN results r ON r.job_id = s.job_id")
    assert len(raw) == 2 * 2 * 2 * 2   # scenes x spp x samplers x seeds

    def mse(scene, algorithm, spp):
        return statistics.fmean(rmse ** 2 for job, a, s, rmse in raw if a == algorithm
                                and s == spp and Path(json.loads(job)["scene"]).stem == scene)

    report = json.loads(mcrt.run("report", "suite", "--format", "json").stdout)
    assert len(report["suite"]) == 4   # samplers x spp
    for row in report["suite"]:
        ratios = [mse(scene, row["algorithm"], row["spp"])
                  / mse(scene, "sampler=independent", row["spp"])
                  for scene in ("cornell-box", "cornell-spheres")]
        assert math.isclose(row["ratio_cornell-box"], ratios[0], rel_tol=1e-9)
        assert math.isclose(row["geometric_mean"], math.sqrt(ratios[0] * ratios[1]),
                            rel_tol=1e-9)
    assert {row["geometric_mean"] for row in report["suite"]
            if row["algorithm"] == "sampler=independent"} == {1.0}
    # The whole-study rows name their scene; no two scenes are averaged together.
    assert {(row["scene"], row["seeds"]) for row in report["rows"]} == {
        ("cornell-box", 2), ("cornell-spheres", 2)}
    markdown = mcrt.run("report", "suite").stdout
    assert "## Over all scenes" in markdown
    assert "## Scene `cornell-box`: Comparison" in markdown
    assert "## Scene `cornell-spheres`: Comparison" in markdown
    page = (mcrt.db.parent / "html" / "suite" / "index.html").read_text()
    assert '<table id="suite"' in page


def test_transformed_scene_is_measured_against_the_unit_scene_reference(mcrt):
    unit = tiny_study("unit", axes={"spp": [1]})
    scaled = tiny_study("scaled", scene="cornell-box-scale-1e4.gltf", axes={"spp": [1]},
                        reference=dict(unit["reference"], scene=str(SCENES / "cornell-box.gltf")))
    mcrt.run("run", mcrt.write_config(unit, "unit.json"), "--no-plots", "--no-html")
    mcrt.run("run", mcrt.write_config(scaled, "scaled.json"), "--no-plots", "--no-html")
    # Both studies use the one reference, rendered once, from the unit scene.
    [(key,)] = mcrt.rows("SELECT image_key_json FROM reference_images")
    assert Path(json.loads(key)["scene"]).name == "cornell-box.gltf"
    assert mcrt.scalar("SELECT COUNT(DISTINCT reference_id) FROM study_jobs") == 1
    chunk_scenes = {Path(json.loads(job)["scene"]).name for (job,) in mcrt.rows(
        "SELECT job_json FROM jobs WHERE kind = 'reference_chunk'")}
    assert chunk_scenes == {"cornell-box.gltf"}
    study_scenes = {Path(json.loads(job)["scene"]).name for (job,) in mcrt.rows(
        "SELECT j.job_json FROM jobs j JOIN study_jobs s ON s.job_id = j.id "
        "JOIN studies t ON t.id = s.study_id WHERE t.name = 'scaled'")}
    assert study_scenes == {"cornell-box-scale-1e4.gltf"}
