"""Shared fixtures of the unit tests."""

import json
from pathlib import Path

import pytest


@pytest.fixture
def write_config(tmp_path):
    """write_config(dict) -> path of a config file in tmp_path; scenes are given absolute."""

    def write(config: dict, name: str = "study.json") -> Path:
        path = tmp_path / name
        path.write_text(json.dumps(config))
        return path

    return write


@pytest.fixture(scope="session")
def renderer() -> str:
    """The built mcrt-render ($MCRT_RENDER or build/bin): the runner asks it for every default."""
    from mcrt.paths import find_renderer

    try:
        return str(find_renderer(None))
    except FileNotFoundError as error:
        pytest.skip(str(error))
