"""`mcrt recommend` end to end with the real renderer, on scenes whose answer is known, at tiny
resolutions and budgets of a few seconds: the pick is right, the budget's accounting holds,
and bad input is refused in one line with exit 2 before anything renders."""

import json
import math
import subprocess
import sys
import time

import pytest
from conftest import REPO_ROOT, SCENES
from mcrt.recommend import Options
from mcrt.recommend import recommend as recommend_call

sys.path.insert(0, str(REPO_ROOT / "scripts"))
import generate_scenes  # noqa: E402  (the scene generator is a script, not a package)


def recommend(renderer, tmp_path, scene, *args, check=True, timeout=240):
    command = [sys.executable, "-m", "mcrt.cli", "recommend", str(scene), "--format", "json",
               "--quiet", "-o", str(tmp_path / "plots"), *map(str, args)]
    completed = subprocess.run(command, capture_output=True, text=True, timeout=timeout,
                               env={"MCRT_RENDER": str(renderer), "PATH": "/usr/bin:/bin",
                                    "PYTHONPATH": str(REPO_ROOT / "runner")}, check=False)
    assert "Traceback" not in completed.stderr, completed.stderr
    if check:
        assert completed.returncode == 0, completed.stderr
        return json.loads(completed.stdout)
    return completed


def race(renderer, tmp_path, scene, budget, resolution, spp_range, **options):
    """The library call, the clock started at the call (the command's starts at its process's
    start, imports included, which a loaded machine would charge to these small budgets)."""
    result = recommend_call(Options(scene, budget, resolution, spp_range, renderer=str(renderer),
                                    output=tmp_path / "plots", **options))
    return result.as_json()


def candidates_file(tmp_path, entries):
    path = tmp_path / "candidates.json"
    path.write_text(json.dumps(entries))
    return path


def row(result, name):
    return next(r for r in result["rows"] if r["candidate"] == name)


def nearby_light_scene(folder):
    """A small light near a floor: a thin strip (1 m x 1 cm) 5 cm above it, facing down, seen
    from above. From a floor point near the strip the distance to its points varies twentyfold,
    so area sampling (uniform along the strip: pdf per solid angle p r^2 / (A cos)) puts most
    samples where they contribute little, while BSDF sampling rarely hits so thin a light;
    solid-angle sampling follows the integrand (its irradiance variance is ~14x lower here at
    16x16, 16 spp, MIS on)."""
    scene = generate_scenes.Scene()
    floor = scene.mesh("floor", scene.material(generate_scenes.lambertian("floor", (0.5,) * 3)))
    floor.add_rectangle_y(-2.0, 2.0, -2.0, 2.0, 0.0, (0.0, 1.0, 0.0))
    light = scene.mesh("light", scene.material(
        generate_scenes.lambertian("light", (0.0, 0.0, 0.0), (40.0, 40.0, 40.0))))
    light.add_rectangle_y(-0.5, 0.5, -0.005, 0.005, 0.05, (0.0, -1.0, 0.0))
    scene.cameras.append(generate_scenes.Camera("camera", (0.0, 0.6, 0.6), (0.0, 0.0, 0.0),
                                                math.radians(40.0), 0.01))
    path = folder / "nearby-light.gltf"
    path.write_bytes(scene.to_gltf(binary=False))
    return path


def test_a_small_nearby_light_is_sampled_by_solid_angle(renderer, tmp_path):
    scene = nearby_light_scene(tmp_path)
    entries = [{"name": "solid-angle", "integrator": {"light_sampling": "solid_angle"}},
               {"name": "branching-2", "integrator": {"branching": 2}}]
    result = race(renderer, tmp_path, scene, 12, (16, 16), (4, 16),
                  candidates_file=candidates_file(tmp_path, entries))
    assert result["pick"]["candidate"] == "solid-angle", result["rows"]
    assert result["pick"]["decision"] == "better"
    assert result["pick"]["snippet"]["integrator"]["light_sampling"] == "solid_angle"


def _roulette_race(renderer, tmp_path, scene):
    # Unbounded depth: without roulette every path runs to the 1024-bounce safety cap.
    entries = [{"name": "roulette-off", "integrator": {"roulette": {"mode": "off"}}}]
    result = race(renderer, tmp_path, SCENES / scene, 15, (16, 16), (1, 4), max_depth=-1,
                  candidates_file=candidates_file(tmp_path, entries))
    # Every pixel of a closed enclosure sees an emitter: the error is the whole image's.
    assert result["kept_pixels"] is None and any("whole image" in n for n in result["notes"])
    return row(result, "roulette-off"), result


def test_a_closed_enclosure_of_albedo_half_wants_roulette_by_throughput_not_none(renderer,
                                                                                  tmp_path):
    # Past 20 bounces a path carries 0.5^20 of its weight: without roulette the other 1000
    # bounces are cost for nothing, far more than roulette's added variance.
    off, result = _roulette_race(renderer, tmp_path, "closed-sphere-albedo-0.5.gltf")
    assert off["decision"] == "worse", result["rows"]
    assert result["pick"]["snippet"]["integrator"]["roulette"]["mode"] == "throughput"


def test_the_closed_box_of_albedo_0_99_is_the_one_where_no_roulette_wins(renderer, tmp_path):
    # Measured, against the expectation: the box's radiance is 1 in every direction,
    # so a path without roulette sums the same series every time (its variance is ~1e-4 of
    # roulette's, whose random path length K makes the estimate ~0.01 K); that outweighs its
    # ~10x cost per path (docs/recommend.md, "What it found").
    off, result = _roulette_race(renderer, tmp_path, "closed-box-albedo-0.99.gltf")
    assert off["decision"] == "better", result["rows"]
    assert result["pick"]["candidate"] == "roulette-off"


def test_a_diffuse_scene_puts_owen_sobol_ahead_of_independent(renderer, tmp_path):
    entries = [{"name": "owen-sobol", "sampler": {"type": "sobol", "randomize": "owen"}}]
    result = race(renderer, tmp_path, SCENES / "cornell-box-light-unseen.gltf", 12, (16, 16),
                  (16, 256), candidates_file=candidates_file(tmp_path, entries))
    sobol = row(result, "owen-sobol")
    assert result["pick"]["candidate"] == "owen-sobol", result["rows"]
    assert sobol["efficiency_ratio"] > 1 and sobol["decision"] != "worse"


def test_the_budget_is_kept_by_the_races_own_accounting(renderer, tmp_path):
    # A 4x4-pixel scene: each render is milliseconds, so the race is many short jobs and the
    # budget, not the work, ends it. The command's output names the plot, with the default
    # candidates and the combination of their winners.
    budget = 8.0
    result = race(renderer, tmp_path, SCENES / "cornell-box.gltf", budget, (4, 4), (4, 16))
    starts, work_deadline = result["starts"], result["work_deadline_s"]
    assert work_deadline < budget
    for started, predicted in starts[1:]:
        assert started + predicted <= work_deadline + 1e-6
    # The race ran until its budget was spent, not out of work: its last job started within
    # the longest prediction of the deadline.
    longest = max(predicted for _, predicted in starts)
    assert starts[-1][0] >= work_deadline - 2 * longest - 0.5
    assert result["used_s"] >= 0.9 * budget - 2 * longest
    assert (tmp_path / "plots" / "error-vs-time.png").is_file()
    names = {r["candidate"] for r in result["rows"]}
    assert {"baseline", "sampler=sobol(randomize=owen)", "light_sampling=solid_angle",
            "roulette=off", "nee=false", "branching=2"} <= names


def test_write_config_writes_a_study_that_plans(renderer, tmp_path):
    config = tmp_path / "check.json"
    entries = [{"name": "owen-sobol", "sampler": {"type": "sobol", "randomize": "owen"}}]
    recommend(renderer, tmp_path, SCENES / "cornell-box.gltf", "--budget", 15, "--resolution",
              8, 8, "--spp-range", 4, 16, "--candidates", candidates_file(tmp_path, entries),
              "--write-config", config)
    study = json.loads(config.read_text())
    assert [v["name"] for v in study["variants"]] == ["baseline", "recommended"]
    assert study["expectations"][0]["type"] == "equal_time"
    planned = subprocess.run([sys.executable, "-m", "mcrt.cli", "plan", str(config), "--db",
                              str(tmp_path / "db.sqlite")], capture_output=True, text=True,
                             env={"MCRT_RENDER": str(renderer), "PATH": "/usr/bin:/bin",
                                  "PYTHONPATH": str(REPO_ROOT / "runner")}, timeout=120)
    assert planned.returncode == 0, planned.stderr
    assert "jobs" in planned.stdout


@pytest.mark.parametrize("arguments, where", [
    (["--budget", 0], "--budget: expected seconds > 0, got 0"),
    (["--budget", -3], "--budget: expected seconds > 0"),
    (["--spp-range", 64, 16], "--spp-range: expected A B with 1 <= A <= B"),
    (["--resolution", 0, 16], "--resolution: expected W H in 1..16384"),
    (["--max-depth", -7], "--max-depth: "),
])
def test_bad_arguments_are_refused_in_one_line(renderer, tmp_path, arguments, where):
    completed = recommend(renderer, tmp_path, SCENES / "cornell-box.gltf", *arguments,
                          check=False)
    assert completed.returncode == 2
    lines = completed.stderr.strip().splitlines()
    assert len(lines) == 1 and where in lines[0], completed.stderr


def test_scenes_without_light_or_broken_are_refused_in_one_line(renderer, tmp_path):
    garbage = tmp_path / "garbage.gltf"
    garbage.write_text("{not json")
    for scene, says in [(SCENES / "furnace.gltf", "no emitter"),
                        (SCENES / "broken-geometry.gltf", "no emitter"),
                        (garbage, "is not glTF"),
                        (tmp_path / "missing.gltf", "does not exist")]:
        completed = recommend(renderer, tmp_path, scene, "--budget", 5, check=False)
        errors = [line for line in completed.stderr.splitlines() if not
                  line.startswith("warning:")]
        assert completed.returncode == 2, completed.stderr
        assert len(errors) == 1 and says in errors[0] and str(scene) in errors[0], errors
    assert not (tmp_path / "plots").exists()


def test_bad_candidate_files_name_the_entry(renderer, tmp_path):
    for entries, says in [
            ([{"name": "deep", "integrator": {"max_depth": 3}}],
             "[0].integrator.max_depth: changes the converged image"),
            ([{"name": "qmc", "sampler": {"type": "sobol", "randomize": "none"}}],
             "[0].sampler.randomize: unrandomized QMC"),
            ([{"name": "spp", "spp": 4}], "[0].spp: a candidate sets only"),
            ([{"sampler": {"type": "sobol"}}], "[0]: expected an object with a unique"),
            ({"name": "x"}, "expected a non-empty JSON list")]:
        completed = recommend(renderer, tmp_path, SCENES / "cornell-box.gltf", "--candidates",
                              candidates_file(tmp_path, entries), check=False)
        assert completed.returncode == 2
        lines = completed.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("mcrt recommend: --candidates: ") \
            and says in lines[0], completed.stderr


def test_the_budget_is_kept_on_the_heavy_scene(renderer, tmp_path):
    # 1 M triangles: each job's BVH build is most of its time (about 1.5 s on a quiet 2-core
    # machine, 12 s on a loaded one), so few jobs fit and the predictions rest on few renders.
    scene = SCENES / "heavy-1m.glb"
    if not scene.is_file():
        pytest.skip("heavy-1m.glb is generated by scripts/setup.sh")
    budget = 30.0
    entries = [{"name": "owen-sobol", "sampler": {"type": "sobol", "randomize": "owen"}}]
    began = time.monotonic()
    try:
        result = race(renderer, tmp_path, scene, budget, (16, 16), (4, 16),
                      candidates_file=candidates_file(tmp_path, entries))
    except RuntimeError as error:   # a loaded machine: not even two pilots fitted
        assert "did not finish by its end" in str(error)
        assert time.monotonic() - began <= 1.1 * budget
        return
    for started, predicted in result["starts"][1:]:
        assert started + predicted <= result["work_deadline_s"] + 1e-6
    assert result["renders"] >= 8
