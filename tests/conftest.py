"""End-to-end fixtures: the real mcrt-render, the real `mcrt` command in a subprocess, real
SQLite files in tmp_path."""

import contextlib
import json
import os
import sqlite3
import subprocess
import sys
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[1]   # the checkout the tests run in

SCENES = REPO_ROOT / "configs" / "scenes"


def _find_renderer() -> Path | None:
    candidates = [os.environ.get("MCRT_RENDER"), REPO_ROOT / "build/bin/mcrt-render",
                  REPO_ROOT / "build-runner/bin/mcrt-render"]
    for candidate in candidates:
        if candidate and Path(candidate).is_file() and os.access(candidate, os.X_OK):
            return Path(candidate)
    return None


@pytest.fixture(scope="session")
def renderer() -> Path:
    found = _find_renderer()
    if found is None:
        pytest.skip("no mcrt-render built (set MCRT_RENDER or build build/bin/mcrt-render)")
    return found


def tiny_study(name="tiny", scene="cornell-box.gltf", **overrides) -> dict:
    """A study small enough to run in seconds: 16x16 pixels, a few spp."""
    config = {
        "name": name,
        "claim": "RMSE falls as spp^-1/2",
        "base_job": {"scene": str(SCENES / scene), "resolution": [16, 16]},
        "axes": {"spp": [1, 4, 16],
                 "sampler": [{"type": "independent"}, {"type": "sobol", "randomize": "owen"}]},
        "seeds": [0, 1],
        "reference": {"spp": 256, "chunks": 2},
    }
    config.update(overrides)
    return config


class Mcrt:
    """Runs `mcrt` commands against one database in tmp_path."""

    def __init__(self, folder: Path, renderer: Path):
        self.folder, self.renderer = folder, renderer
        self.db = folder / "results" / "mcrt.sqlite"

    def write_config(self, config: dict, name="study.json") -> Path:
        path = self.folder / name
        path.write_text(json.dumps(config))
        return path

    def command(self, *args) -> list[str]:
        return [sys.executable, "-m", "mcrt.cli", *map(str, args), "--db", str(self.db)]

    def environment(self, renderer=None) -> dict:
        return dict(os.environ, MCRT_RENDER=str(renderer or self.renderer))

    def run(self, *args, renderer=None, check=True, timeout=240) -> subprocess.CompletedProcess:
        completed = subprocess.run(self.command(*args), capture_output=True, text=True,
                                   env=self.environment(renderer), timeout=timeout, check=False)
        if check and completed.returncode != 0:
            raise AssertionError(f"mcrt {args} exited {completed.returncode}:\n"
                                 f"{completed.stdout}\n{completed.stderr}")
        return completed

    def start(self, *args) -> subprocess.Popen:
        return subprocess.Popen(self.command(*args), stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True, env=self.environment())

    def rows(self, sql: str, parameters=()) -> list[tuple]:
        # closing(): a connection's own `with` only commits, and one left to the garbage
        # collector keeps the WAL and its -shm index beside the database until it runs.
        with contextlib.closing(sqlite3.connect(self.db)) as db:
            return db.execute(sql, parameters).fetchall()

    def file(self, stored: str) -> str:
        """An image path as the database stores it (relative to the results folder), as a
        path to open."""
        return str(self.db.parent / stored)

    def scalar(self, sql: str, parameters=()):
        return self.rows(sql, parameters)[0][0]


@pytest.fixture
def mcrt(tmp_path, renderer) -> Mcrt:
    return Mcrt(tmp_path, renderer)
