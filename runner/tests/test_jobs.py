"""Expanding a study into jobs: order, seeds, variants, provenance and algorithm labels."""

import pytest
from mcrt.config import load_study
from mcrt.jobs import config_key_path, describe_value, expand_jobs
from study_configs import minimal_config


@pytest.fixture
def scene(tmp_path):
    """A scene file of its own: planning reads only its bytes (and the mutation run copies the
    runner away from the repository's scenes)."""
    path = tmp_path / "scene.gltf"
    path.write_text('{"asset": {"version": "2.0"}}')
    return path


def as_composed(jobs: list[dict]) -> list[dict]:
    """A canonicalizer that keeps each job as composed: these tests are about expansion (order,
    seeds, provenance); filling in the renderer's defaults is tests/test_canonical_jobs.py's."""
    return jobs


def study_config(scene, **overrides):
    """The minimal study on `scene`, named relative to the config (written beside it)."""
    config = minimal_config(**overrides)
    config["base_job"]["scene"] = scene.name
    return config


def test_jobs_come_in_variant_axis_seed_order_with_their_provenance(write_config, scene):
    config = study_config(scene,
        axes={"spp": [1, 4], "integrator.max_depth": [2, 3]},
        variants=[{"name": "plain"},
                  {"name": "sobol", "background": [1, 1, 1], "sampler": {"type": "sobol"}}],
        algorithm=["variant", "integrator.max_depth"])
    config["base_job"]["integrator"] = {"nee": True}
    jobs = expand_jobs(load_study(write_config(config)), as_composed)
    assert [(j.variant, j.spp, j.job["integrator"]["max_depth"], j.seed) for j in jobs] == [
        (variant, spp, depth, seed) for variant in ["plain", "sobol"] for spp in [1, 4]
        for depth in [2, 3] for seed in [0, 1]]
    first, last = jobs[0], jobs[-1]
    assert first.job == {"scene": str(scene.resolve()), "resolution": [8, 8],
                         "spp": 1, "integrator": {"nee": True, "max_depth": 2}, "seed": 0}
    assert last.job["integrator"] == {"nee": True, "max_depth": 3}
    assert last.job["background"] == [1, 1, 1]
    assert last.job["sampler"] == {"type": "sobol"} and last.job["seed"] == 1
    assert first.provenance == {"spp": "axes.spp[0]",
                                "integrator.max_depth": "axes.integrator.max_depth[0]"}
    assert last.provenance == {"background": "variants[1].background",
                               "sampler.type": "variants[1].sampler.type", "spp": "axes.spp[1]",
                               "integrator.max_depth": "axes.integrator.max_depth[1]"}
    assert first.algorithm == "variant=plain integrator.max_depth=2"
    assert last.algorithm == "variant=sobol integrator.max_depth=3"
    # Each axis point is its own copy of the base job (its seeds share it).
    first.job["integrator"]["max_depth"] = 99
    assert jobs[4].job["integrator"] == {"nee": True, "max_depth": 2}


def test_without_variants_or_algorithm_keys_every_job_is_one_algorithm(write_config, scene):
    study = load_study(write_config(study_config(scene, axes={"spp": [4]})))
    jobs = expand_jobs(study, as_composed)
    assert [(j.variant, j.algorithm, j.seed) for j in jobs] == [(None, "all", 0),
                                                                (None, "all", 1)]
    labelled = load_study(write_config(study_config(scene,
        axes={"spp": [4],
              "sampler": [{"type": "halton", "randomize": "owen"}, {"type": "independent"}]},
        algorithm=["sampler"])))
    assert [j.algorithm for j in expand_jobs(labelled, as_composed)][::2] == [
        "sampler=halton(randomize=owen)", "sampler=independent"]


def test_describe_value_joins_every_option_and_names_a_missing_type():
    assert describe_value({"type": "halton", "randomize": "owen", "scale": 2}) == \
        "halton(randomize=owen,scale=2)"
    assert describe_value({"randomize": "owen"}) == "(randomize=owen)"
    assert describe_value({}) == "()"
    assert describe_value([1, "a"]) == '[1, "a"]'


def test_config_key_path_prefers_the_most_specific_entry():
    provenance = {"sampler": "axes.sampler[1]",
                  "sampler.randomize": "variants[0].sampler.randomize"}
    assert config_key_path(provenance, "sampler.randomize") == "variants[0].sampler.randomize"
    assert config_key_path(provenance, "sampler.type") == "axes.sampler[1].type"
    assert config_key_path(provenance, "") == "base_job"
    assert config_key_path({}, "spp") == "base_job.spp"


def test_axis_values_are_copied_into_each_job(write_config, scene):
    nested = {"type": "sobol", "tuning": {"level": 1}}  # the planner does not read job values
    study = load_study(write_config(study_config(scene, axes={"spp": [1, 4], "sampler": [nested]})))
    jobs = expand_jobs(study, as_composed)
    jobs[0].job["sampler"]["tuning"]["level"] = 2
    assert [j.job["sampler"] for j in jobs[2:]] == [nested, nested]
