"""Study configs for tests: the repository's scenes and a minimal valid study."""

from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[2]   # the checkout the tests run in

SCENES = REPO_ROOT / "configs" / "scenes"


def minimal_config(**overrides) -> dict:
    config = {
        "name": "tiny",
        "claim": "RMSE falls as spp^-1/2",
        "base_job": {"scene": str(SCENES / "cornell-box.gltf"), "resolution": [8, 8]},
        "axes": {"spp": [1, 4]},
        "seeds": [0, 1],
        "reference": {"spp": 64, "chunks": 2},
    }
    config.update(overrides)
    return config
