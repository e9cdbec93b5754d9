"""The runner installs as a wheel, not only from the source tree: built from runner/, installed
into a fresh venv (offline: its dependencies come from the shared venv), it runs a tiny study
end to end in a folder of its own, study page included (html_assets are package data)."""

import json
import os
import shutil
import subprocess
import sys
import sysconfig

from conftest import REPO_ROOT, tiny_study

# Without the PYTHONPATH the tests run under, which points at the source tree's package.
ENVIRONMENT = {key: value for key, value in os.environ.items() if key != "PYTHONPATH"}


def _run(*command, **options) -> subprocess.CompletedProcess:
    completed = subprocess.run([str(part) for part in command], capture_output=True, text=True,
                               timeout=300, check=False, env=ENVIRONMENT, **options)
    assert completed.returncode == 0, (command, completed.stdout, completed.stderr)
    return completed


def test_a_wheel_in_a_fresh_venv_runs_a_study(tmp_path, renderer):
    source = tmp_path / "source"   # a copy: building writes build/ and egg-info beside it
    shutil.copytree(REPO_ROOT / "runner", source, ignore=shutil.ignore_patterns(
        "tests", "__pycache__", "*.egg-info", "build"))
    _run(sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "--no-index",
         source, "-w", tmp_path / "dist")
    [wheel] = (tmp_path / "dist").glob("mcrt-*.whl")

    venv = tmp_path / "venv"
    _run(sys.executable, "-m", "venv", "--without-pip", venv)
    python = venv / "bin" / "python"
    _run(sys.executable, "-m", "pip", "--python", python, "install", "--no-deps", "--no-index",
         wheel)
    own = _run(python, "-c", "import sysconfig; print(sysconfig.get_path('purelib'))").stdout
    # numpy, matplotlib, ... from the shared venv, after the venv's own packages.
    (tmp_path / own.strip() / "shared.pth").write_text(sysconfig.get_path("purelib") + "\n")
    where = _run(python, "-c", "import mcrt; print(mcrt.__file__)").stdout
    assert where.startswith(str(venv)), where

    work = tmp_path / "work"   # no checkout here: every default comes from this folder
    work.mkdir()
    (work / "study.json").write_text(json.dumps(tiny_study(axes={"spp": [1, 4]}, seeds=[0])))
    mcrt = venv / "bin" / "mcrt"
    version = _run(mcrt, "--version", "--renderer", renderer, cwd=work)
    assert version.stdout.startswith("mcrt ")
    _run(mcrt, "run", "study.json", "--renderer", renderer, "--no-plots", cwd=work)
    assert (work / "results" / "mcrt.sqlite").is_file()
    page = (work / "results" / "html" / "tiny" / "index.html").read_text()
    assert "<style>" in page and "sortable" in page.lower()
    rows = _run(mcrt, "query", "SELECT COUNT(*) AS n FROM study_results", "--format", "csv",
                cwd=work).stdout
    assert rows.splitlines() == ["n", "2"]
