"""Config validation: every error at once, each naming its key path."""

import json

import pytest
from mcrt.config import ConfigError, load_study
from study_configs import SCENES, minimal_config


def errors_of(path) -> list[str]:
    with pytest.raises(ConfigError) as caught:
        load_study(path)
    return caught.value.errors


def test_minimal_config_loads(write_config):
    study = load_study(write_config(minimal_config()))
    assert study.name == "tiny"
    assert study.algorithm_keys == []
    assert study.reference.chunks == 2
    assert study.metric == "rmse_masked"


@pytest.mark.parametrize("metric", ["rmse", "rmse_masked", "rmse_display", "rel_mse"])
def test_metric_names_a_recorded_error(write_config, metric):
    assert load_study(write_config(minimal_config(metric=metric))).metric == metric


@pytest.mark.parametrize(("metric", "shown"), [("mse", "'mse'"), ("", "''"),
                                               (["rmse"], '["rmse"]'), (1, "1")])
def test_unknown_metric_is_refused_naming_the_choices(write_config, metric, shown):
    assert errors_of(write_config(minimal_config(metric=metric))) == [
        f"metric: expected one of rmse, rmse_masked, rmse_display, rel_mse, got {shown}"]


def test_all_errors_reported_at_once_with_key_paths(write_config):
    config = minimal_config(
        bogus=1,
        axes={"spp": [1, 4, -3], "integrator.nee": [], "seed": [1]},
        seeds=[0, "one", 0],
        reference={"spp": 1, "chunks": 4, "colour": "red"},
    )
    config["base_job"]["threads"] = 2
    errors = errors_of(write_config(config))
    expected = [
        "bogus: unknown key",
        "axes.spp[2]: expected an integer in 1..1048576, got -3",
        "axes.integrator.nee: expected a non-empty list",
        "axes.seed: set from the study's `seeds`",
        "seeds[1]: expected an integer",
        "seeds: values repeat",
        "reference.colour: unknown key",
        "reference.chunks: 4 chunks need reference.spp >= 4",
        "base_job.threads: set by the runner",
    ]
    for prefix in expected:
        assert any(error.startswith(prefix) for error in errors), (prefix, errors)
    assert len(errors) == len(expected), errors


def test_missing_scene_named(write_config, tmp_path):
    config = minimal_config()
    config["base_job"]["scene"] = "no-such-scene.gltf"
    errors = errors_of(write_config(config))
    assert len(errors) == 1
    assert errors[0].startswith("base_job.scene: scene file ")
    assert str(tmp_path / "no-such-scene.gltf") in errors[0]


def test_scene_relative_to_config_file(write_config, tmp_path):
    (tmp_path / "scenes").mkdir()
    (tmp_path / "scenes" / "box.gltf").write_bytes((SCENES / "cornell-box.gltf").read_bytes())
    config = minimal_config()
    config["base_job"]["scene"] = "scenes/box.gltf"
    assert load_study(write_config(config)).scene.main_name == "box.gltf"


def test_gltf_with_missing_buffer_file(write_config, tmp_path):
    scene = tmp_path / "split.gltf"
    scene.write_text(json.dumps({"asset": {"version": "2.0"},
                                 "buffers": [{"uri": "geometry.bin", "byteLength": 4}]}))
    config = minimal_config()
    config["base_job"]["scene"] = str(scene)
    errors = errors_of(write_config(config))
    assert errors == [f"base_job.scene: scene file {scene}: buffers[0].uri 'geometry.bin': "
                      f"does not exist"]


def test_variant_may_not_set_a_swept_key(write_config):
    config = minimal_config(variants=[{"name": "a", "spp": 4}, {"name": "a"}])
    errors = errors_of(write_config(config))
    assert any(e.startswith("variants[0].spp: also swept by axes.spp") for e in errors), errors
    assert any(e.startswith("variants[1].name: 'a' is used twice") for e in errors), errors


def test_algorithm_must_name_a_varying_key(write_config):
    config = minimal_config(algorithm=["sampler"])
    assert errors_of(write_config(config)) == [
        "algorithm[0]: 'sampler' is not a varying key (one of none; spp, seed and scene never are)"]


def test_not_json_reports_position(tmp_path):
    path = tmp_path / "broken.json"
    path.write_text('{"name": ')
    [error] = errors_of(path)
    assert error.startswith(f"{path}: not JSON (line 1, column")


def test_default_config_is_valid():
    from study_configs import REPO_ROOT

    study = load_study(REPO_ROOT / "configs" / "default.json")
    assert study.algorithm_keys == ["sampler", "integrator.nee"]
