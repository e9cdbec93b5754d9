"""Reference plans: the identity a reference is stored under and the chunk jobs it runs."""

from mcrt.config import ReferenceRecipe
from mcrt.references import plan_reference

JOB = {"spp": 16, "integrator": {"max_depth": 5}, "resolution": [64, 64], "seed": 3,
       "scene": "/x/s.gltf"}
RECIPE = ReferenceRecipe(spp=1024, sampler={"type": "sobol", "randomize": "owen"}, chunks=4,
                         seed_base=1000000)


def test_committed_reference_identity_is_stable():
    # Computed once and committed: a change here silently orphans every cached reference.
    identity = plan_reference(JOB, "abc", RECIPE, "0.1.0").identity
    assert identity == "02e4b756302f58963aa465fbe666a073"


def test_reference_identity_depends_on_scene_recipe_and_renderer():
    base = plan_reference(JOB, "abc", RECIPE, "0.1.0").identity
    other_recipe = ReferenceRecipe(2048, RECIPE.sampler, RECIPE.chunks, RECIPE.seed_base)
    assert len({base, plan_reference(JOB, "abd", RECIPE, "0.1.0").identity,
                plan_reference(JOB, "abc", other_recipe, "0.1.0").identity,
                plan_reference(JOB, "abc", RECIPE, "0.1.1").identity}) == 4


def test_chunk_jobs_render_with_the_recipes_sampler():
    chunk = plan_reference(JOB, "abc", RECIPE, "0.1.0").chunk_job(0)
    assert chunk == {"integrator": {"max_depth": 5}, "resolution": [64, 64], "scene": "/x/s.gltf",
                     "sampler": {"type": "sobol", "randomize": "owen"}, "spp": 256, "seed": 1000000}
