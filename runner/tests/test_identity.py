"""Job identity and reference keys: stable, order-free, and sensitive to what matters only."""

import copy

from mcrt.config import ReferenceRecipe
from mcrt.jobs import config_key_path, describe_value, job_identity
from mcrt.references import plan_reference
from mcrt.scene_bundle import SceneBundle

SCENE = SceneBundle("s.gltf", {"s.gltf": b'{"asset":{"version":"2.0"}}'})
JOB = {"spp": 16, "sampler": {"type": "sobol", "randomize": "owen"},
       "integrator": {"nee": False, "max_depth": 5}, "resolution": [64, 64], "seed": 3,
       "scene": "/x/s.gltf"}
RECIPE = ReferenceRecipe(spp=1024, sampler={"type": "independent"}, chunks=4, seed_base=1000000)


def test_committed_identity_is_stable():
    # Computed once and committed: a change here silently invalidates every stored result.
    # (Changed once, on purpose, when the scene file's own name left the digest: issue 11.)
    assert SCENE.digest == "f05969a8bdc2798580bf503f84259a63"
    assert job_identity(JOB, SCENE.digest, "0.1.0", "ref123") == "2f2c952009d6fb9ba6747d5f27f09698"


def test_scene_digest_is_content_not_the_scene_file_name():
    renamed = SceneBundle("renamed.glb", {"renamed.glb": SCENE.files["s.gltf"]})
    assert renamed.digest == SCENE.digest
    with_buffer = SceneBundle("s.gltf", {**SCENE.files, "b.bin": b"\0"})
    other_buffer = SceneBundle("s.gltf", {**SCENE.files, "b.bin": b"\1"})
    assert len({SCENE.digest, with_buffer.digest, other_buffer.digest}) == 3


def test_identity_ignores_key_order_and_scene_location():
    reordered = {key: JOB[key] for key in reversed(list(JOB))}
    reordered["integrator"] = {"max_depth": 5, "nee": False}
    moved = dict(reordered, scene="/elsewhere/renamed.gltf")
    expected = job_identity(JOB, SCENE.digest, "0.1.0", "ref123")
    assert job_identity(moved, SCENE.digest, "0.1.0", "ref123") == expected


def test_identity_changes_with_job_renderer_scene_and_reference():
    base = job_identity(JOB, SCENE.digest, "0.1.0", "ref123")
    other_seed = dict(JOB, seed=4)
    other_scene = SceneBundle("s.gltf", {"s.gltf": b'{"asset":{"version":"2.0"} }'})
    assert len({base, job_identity(other_seed, SCENE.digest, "0.1.0", "ref123"),
                job_identity(JOB, SCENE.digest, "0.1.1", "ref123"),
                job_identity(JOB, other_scene.digest, "0.1.0", "ref123"),
                job_identity(JOB, SCENE.digest, "0.1.0", "ref124")}) == 5


def _reference_identity(job):
    return plan_reference(job, SCENE.digest, RECIPE, "0.1.0").identity


def test_reference_shared_by_estimators_of_the_same_image():
    base = _reference_identity(JOB)
    for key, value in [("sampler", {"type": "independent"}), ("spp", 1), ("seed", 9),
                       ("adaptive", {"pilot_spp": 4})]:
        assert _reference_identity(dict(JOB, **{key: value})) == base, key
    for key, value in [("nee", True), ("hemisphere", "uniform"), ("branching", 4),
                       ("roulette", {"mode": "fixed", "p": 0.5})]:
        job = copy.deepcopy(JOB)
        job["integrator"][key] = value
        assert _reference_identity(job) == base, key


def test_reference_differs_when_the_converged_image_does():
    base = _reference_identity(JOB)
    deeper = copy.deepcopy(JOB)
    deeper["integrator"]["max_depth"] = 6
    for job in [deeper, dict(JOB, resolution=[32, 32]), dict(JOB, background=[1, 1, 1]),
                dict(JOB, camera=1)]:
        assert _reference_identity(job) != base, job


def test_reference_chunks_split_spp_and_use_their_own_seeds():
    plan = plan_reference(JOB, SCENE.digest, ReferenceRecipe(10, {"type": "independent"}, 4, 7),
                          "0.1.0")
    chunks = [plan.chunk_job(i) for i in range(4)]
    assert [c["spp"] for c in chunks] == [3, 3, 2, 2]
    assert [c["seed"] for c in chunks] == [7, 8, 9, 10]
    assert all(c["integrator"] == {"max_depth": 5} and "adaptive" not in c for c in chunks)


def test_config_key_path_maps_renderer_errors_back():
    provenance = {"sampler": "axes.sampler[1]", "integrator.nee": "axes.integrator.nee[0]"}
    assert config_key_path(provenance, "sampler.randomize") == "axes.sampler[1].randomize"
    assert config_key_path(provenance, "integrator.roulette.p") == "base_job.integrator.roulette.p"


def test_describe_value():
    assert describe_value({"type": "sobol", "randomize": "owen"}) == "sobol(randomize=owen)"
    # Keys equal to the defaults are left out, so a label names only what was chosen.
    owen = {"type": "sobol", "randomize": "owen"}
    assert describe_value(owen, owen) == "sobol"
    assert describe_value({"type": "sobol", "randomize": "none"}, owen) == "sobol(randomize=none)"
    roulette = {"mode": "throughput", "p": 0.8, "start_depth": 3}
    assert describe_value(dict(roulette, mode="fixed", p=0.5), roulette) == "(mode=fixed,p=0.5)"
    assert describe_value({"type": "independent"}) == "independent"
    assert describe_value(False) == "false"
