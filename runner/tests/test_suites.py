"""Scene suites' config: the scene axis, the `baseline`, an expectation's `scene`, and a
reference from another scene, each error naming its key path."""

import pytest
from mcrt.canonical import renderer_canonicalizer
from mcrt.config import ConfigError, load_study
from mcrt.references import plan_reference
from mcrt.study_run import plan_study
from mcrt.suites import suite_plan_errors
from study_configs import SCENES, minimal_config

SAMPLERS = [{"type": "independent"}, {"type": "stratified"}]


def suite_config(**overrides) -> dict:
    config = minimal_config(axes={"scene": [str(SCENES / "cornell-box.gltf"),
                                            str(SCENES / "cornell-box-light-unseen.gltf")],
                                  "spp": [1, 4], "sampler": SAMPLERS},
                            baseline={"sampler": {"type": "independent"}})
    del config["base_job"]["scene"]
    config.update(overrides)
    return config


def errors_of(path) -> list[str]:
    with pytest.raises(ConfigError) as caught:
        load_study(path)
    return caught.value.errors


def planned(study, renderer):
    return plan_study(study, "test", renderer_canonicalizer(renderer))


def plan_errors(path, renderer) -> list[str]:
    study = load_study(path)
    plan = planned(study, renderer)
    return suite_plan_errors(study.raw, [(p.job, p.variant, p.algorithm) for p, _, _ in plan.jobs])


def test_a_suite_has_one_reference_per_scene_and_scene_is_no_algorithm(write_config, renderer):
    study = load_study(write_config(suite_config()))
    assert study.algorithm_keys == ["sampler"]
    plan = planned(study, renderer)
    assert len(plan.jobs) == 2 * 2 * 2 * 2 and len(plan.references) == 2
    assert {p.algorithm for p, _, _ in plan.jobs} == {"sampler=independent",
                                                      "sampler=stratified"}
    assert plan_errors(write_config(suite_config()), renderer) == []


def test_suite_structure_errors_name_their_key(write_config, tmp_path):
    no_baseline = suite_config()
    del no_baseline["baseline"]
    assert errors_of(write_config(no_baseline)) == [
        'baseline: required when scene is an axis: the algorithm every scene\'s errors are '
        'divided by, such as {"sampler": {"type": "independent"}}']
    assert errors_of(write_config(suite_config(baseline={"integrator.nee": True}))) == [
        "baseline.integrator.nee: not an algorithm key of this study (one of sampler)"]
    (tmp_path / "copy").mkdir()
    twin = tmp_path / "copy" / "cornell-box.gltf"
    twin.write_bytes((SCENES / "cornell-box.gltf").read_bytes())
    same_stem = suite_config()
    same_stem["axes"]["scene"][1] = str(twin)
    errors = errors_of(write_config(same_stem))
    assert errors[0].startswith("axes.scene[1]: its file stem 'cornell-box', the scene's label "
                                "in reports, is also axes.scene[0]'s")
    both = suite_config()
    both["base_job"]["scene"] = str(SCENES / "cornell-box.gltf")
    assert errors_of(write_config(both)) == [
        "base_job.scene: also swept by axes.scene; set the scene in one place"]
    missing = suite_config()
    missing["axes"]["scene"][1] = str(SCENES / "nope.gltf")
    assert errors_of(write_config(missing))[0].startswith("axes.scene[1]: scene file ")


def test_baseline_and_expectation_scene_checked_against_the_plan(write_config, renderer):
    halton = suite_config(baseline={"sampler": {"type": "halton"}})
    assert plan_errors(write_config(halton), renderer) == [
        "baseline: matches none of the study's algorithms (sampler=independent; "
        "sampler=stratified)"]
    two = suite_config(axes=dict(suite_config()["axes"], **{"integrator.nee": [True, False]}),
                       algorithm=["sampler", "integrator.nee"])
    assert plan_errors(write_config(two), renderer)[0].startswith("baseline: matches 2 algorithms")
    unknown = suite_config(expectations=[{"type": "slope", "algorithm": "sampler=independent",
                                          "within": [-1, 0], "scene": "nope"}])
    assert plan_errors(write_config(unknown), renderer) == [
        "expectations[0].scene: no scene 'nope' in this study (its scenes, by file stem: "
        "cornell-box, cornell-box-light-unseen)"]


def test_reference_scene_replaces_the_jobs_scene_in_the_reference(write_config, renderer):
    unit = str(SCENES / "cornell-box.gltf")
    scaled = minimal_config(reference={"spp": 64, "chunks": 2, "scene": unit})
    scaled["base_job"]["scene"] = str(SCENES / "cornell-box-scale-1e4.gltf")
    study = load_study(write_config(scaled))
    [reference] = planned(study, renderer).references.values()
    assert reference.image_key["scene"] == unit and reference.chunk_job(0)["scene"] == unit
    # The same identity as the unit scene's own reference: one image, shared.
    unit_study = load_study(write_config(minimal_config(), "unit.json"))
    [unit_reference] = planned(unit_study, renderer).references.values()
    assert reference.identity == unit_reference.identity
    job = planned(study, renderer).jobs[0][0].job
    own = plan_reference(job, study.scene.digest, unit_study.reference, "test")
    assert own.identity != reference.identity
    # With a scene axis, every scene is measured against the one reference (transformed copies
    # of one scene, compared with each other: hard-offset-1e5).
    with_axis = load_study(write_config(suite_config(
        reference={"spp": 64, "chunks": 2, "scene": unit})))
    assert [r.identity for r in planned(with_axis, renderer).references.values()] == [
        reference.identity]
    missing = minimal_config(reference={"spp": 64, "chunks": 2, "scene": "nope.gltf"})
    assert errors_of(write_config(missing))[0].startswith("reference.scene: scene file ")
