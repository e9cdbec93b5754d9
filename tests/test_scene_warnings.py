"""The scene's warnings (what the renderer ignored or repaired) reach `mcrt plan` and `mcrt run`;
a scene without an emitter under a black background is refused unless the config allows it."""

import json

from conftest import SCENES, tiny_study


def _unlit_cornell_box(folder):
    """The Cornell box with its light's emission switched off: no emitter at all."""
    document = json.loads((SCENES / "cornell-box.gltf").read_text())
    for material in document["materials"]:
        material.pop("emissiveFactor", None)
    path = folder / "unlit.gltf"
    path.write_text(json.dumps(document))
    return path


def test_scene_warnings_reach_plan_and_run(mcrt):
    config = mcrt.write_config(tiny_study(scene="broken-geometry.gltf", axes={"spp": [1]},
                                          seeds=[0], allow_unlit=True))
    for command in (("plan", config), ("run", config, "--no-plots", "--no-html")):
        stderr = mcrt.run(*command).stderr
        assert "warning: base_job.scene: 1 textures ignored" in stderr, stderr
        assert "warning: base_job.scene: no emitter: no triangle has an emissive material" \
            in stderr
        assert "triangles dropped" in stderr


def test_no_emitter_and_a_black_background_is_refused_unless_allowed(mcrt, tmp_path):
    base_job = {"scene": str(_unlit_cornell_box(tmp_path)), "resolution": [16, 16]}
    refused = mcrt.run("plan", mcrt.write_config(tiny_study(base_job=base_job)), check=False)
    assert refused.returncode == 2
    assert "base_job.background: the scene has no emitter and the background is black" \
        in refused.stderr
    assert not mcrt.db.exists()
    lit_by_the_background = tiny_study(base_job=dict(base_job, background=[0.5, 0.5, 0.5]))
    mcrt.run("plan", mcrt.write_config(lit_by_the_background))
    mcrt.run("plan", mcrt.write_config(tiny_study(base_job=base_job, allow_unlit=True)))
    wrong_type = mcrt.run("plan", mcrt.write_config(tiny_study(allow_unlit="yes")), check=False)
    assert wrong_type.returncode == 2 and "allow_unlit: expected true or false" in \
        wrong_type.stderr
