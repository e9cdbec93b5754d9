"""A light too small for float at its coordinates (issue 11, item 6): the renderer's result line
warns that its light is lost, and the runner shows that warning before anything runs."""

import json
import subprocess
import sys

from conftest import REPO_ROOT, tiny_study

sys.path.insert(0, str(REPO_ROOT / "scripts"))
import generate_scenes  # noqa: E402  (the scene generator is a script, not a package)


def tiny_light_scene(folder, half_size):
    """The Cornell box with its light shrunk to `half_size` of its size, same power."""
    path = folder / f"cornell-light-{half_size}.gltf"
    scene = generate_scenes.cornell_box(light_area_scale=(2 * half_size) ** 2)
    path.write_bytes(scene.to_gltf(binary=False))
    return path


def test_a_light_below_float_precision_warns_in_the_result_line_and_in_mcrt_plan(mcrt, tmp_path,
                                                                                 renderer):
    # Half-size 0.5e-10 at x ~ 278 mm: 1e-8 mm across, under float's step of 3e-5 there.
    scene = tiny_light_scene(tmp_path, 0.5e-10)
    job = tmp_path / "job.json"
    job.write_text(json.dumps({"scene": str(scene), "resolution": [4, 4], "spp": 1}))
    completed = subprocess.run([renderer, "render", job], capture_output=True, text=True,
                               timeout=60)
    assert completed.returncode == 0, completed.stderr
    warnings = json.loads(completed.stdout.splitlines()[-1])["warnings"]
    assert any("emissive, their light lost" in warning for warning in warnings), warnings

    # Its only light lost, the scene has no emitter: allowed here, refused otherwise.
    plan = mcrt.run("plan", mcrt.write_config(tiny_study(scene=str(scene), allow_unlit=True)))
    assert "warning: base_job.scene: 2 of them emissive, their light lost" in plan.stderr, \
        plan.stderr


def test_a_small_light_float_can_hold_renders_without_a_warning(mcrt, tmp_path, renderer):
    scene = tiny_light_scene(tmp_path, 1e-3)
    # Its only light lost, the scene has no emitter: allowed here, refused otherwise.
    plan = mcrt.run("plan", mcrt.write_config(tiny_study(scene=str(scene), allow_unlit=True)))
    assert "warning" not in plan.stderr, plan.stderr
