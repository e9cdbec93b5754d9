"""Scenes at the edge of float (issue 28, items 1 and 8): the Cornell box renders the unit
box's image from 1e-12 to 1e12 without a warning; where float cannot hold the geometry the
result line and `mcrt plan` say so; a stray Inf vertex or a far wall does not make the real
light's "direct light is lost"."""

import json
import subprocess
import sys

import numpy as np
from conftest import REPO_ROOT, SCENES, tiny_study
from mcrt import exr

sys.path.insert(0, str(REPO_ROOT / "scripts"))
import generate_scenes  # noqa: E402  (the scene generator is a script, not a package)


def render(renderer, tmp_path, scene, name="image") -> tuple[dict, np.ndarray]:
    job = tmp_path / f"{name}.json"
    image = tmp_path / f"{name}.exr"
    job.write_text(json.dumps({"scene": str(scene), "resolution": [16, 16], "spp": 16,
                               "seed": 3, "output": {"exr": str(image)}}))
    completed = subprocess.run([renderer, "render", job], capture_output=True, text=True,
                               timeout=120, check=False)
    assert completed.returncode == 0, completed.stderr
    return json.loads(completed.stdout.splitlines()[-1]), exr.read_rgb(image)


def test_the_scaled_boxes_render_the_unit_boxs_image_without_warnings(renderer, tmp_path):
    # Same seed, same paths: the image is the unit box's to float rounding (0.4.0: the 1e-8
    # box was 27 % darker, the 1e12 box 7 % brighter, with status ok and no warning).
    _, unit = render(renderer, tmp_path, SCENES / "cornell-box.gltf", "unit")
    for scale in ("1e-12", "1e-8", "1e8", "1e12"):
        result, image = render(renderer, tmp_path, SCENES / f"cornell-box-scale-{scale}.gltf",
                               scale)
        assert result["warnings"] == [], result["warnings"]
        assert abs(image.mean() / unit.mean() - 1) < 1e-3, scale
        assert np.sqrt(np.mean((image - unit) ** 2)) < 0.01 * unit.mean(), scale


def test_geometry_float_cannot_hold_is_warned_of_in_the_result_line_and_plan(mcrt, renderer,
                                                                              tmp_path):
    # The box at 1e-41: its coordinates are subnormal floats, rounded to a few bits.
    scene = tmp_path / "cornell-box-scale-1e-41.gltf"
    scene.write_bytes(generate_scenes.cornell_box(place_scale=1e-41).to_gltf(binary=False))
    result, _ = render(renderer, tmp_path, scene)
    assert any("under float's smallest normal" in w for w in result["warnings"]), result
    planned = mcrt.run("plan", mcrt.write_config(tiny_study(scene=str(scene))))
    assert "warning: base_job.scene:" in planned.stderr
    assert "under float's smallest normal" in planned.stderr, planned.stderr


def with_extra_triangle(document: dict, vertices: list[list[float]]) -> dict:
    """The glTF with one more white triangle at `vertices`, in a buffer of its own."""
    data = np.array(vertices, dtype="<f4").tobytes()
    uri = "data:application/octet-stream;base64," + __import__("base64").b64encode(data).decode()
    document["buffers"].append({"byteLength": len(data), "uri": uri})
    document["bufferViews"].append({"buffer": len(document["buffers"]) - 1, "byteOffset": 0,
                                    "byteLength": len(data)})
    finite = [v for v in vertices if all(np.isfinite(v))] or [[0, 0, 0]]
    document["accessors"].append({"bufferView": len(document["bufferViews"]) - 1,
                                  "componentType": 5126, "count": 3, "type": "VEC3",
                                  "min": np.min(finite, axis=0).tolist(),
                                  "max": np.max(finite, axis=0).tolist()})
    floor = document["meshes"][0]["primitives"][0]
    document["meshes"].append({"primitives": [{"attributes": {
        "POSITION": len(document["accessors"]) - 1}, "material": floor.get("material", 0)}]})
    document["nodes"].append({"mesh": len(document["meshes"]) - 1})
    document["scenes"][0]["nodes"].append(len(document["nodes"]) - 1)
    return document


def test_an_inf_vertex_or_a_far_wall_loses_no_light_and_says_none_is_lost(renderer, tmp_path):
    box = json.loads((SCENES / "cornell-box.gltf").read_text())
    _, plain = render(renderer, tmp_path, SCENES / "cornell-box.gltf", "plain")
    inf = float("inf")
    for name, vertices in (("inf", [[0, 0, 0], [inf, 0, 0], [0, 1, 0]]),
                           ("far", [[1e14, 0, 1e14], [1e14, 1e14, 1e14], [1.0001e14, 0, 1e14]])):
        document = with_extra_triangle(json.loads(json.dumps(box)), vertices)
        scene = tmp_path / f"{name}.gltf"
        scene.write_text(json.dumps(document).replace("Infinity", "1e999"))
        result, image = render(renderer, tmp_path, scene, name)
        assert not any("light is lost" in w for w in result["warnings"]), result["warnings"]
        if name == "inf":
            assert any("non-finite" in w for w in result["warnings"]), result["warnings"]
            assert np.array_equal(image, plain)
