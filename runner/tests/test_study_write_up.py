"""Studies end to end with the real mcrt-render and real SQLite files: an integration study
(kind integrate) and a tiny render study are run by `mcrt run`, written up by `mcrt write-up`,
and bad configs are refused with the key that is wrong and nothing run."""

import json
import os
import sqlite3
import subprocess
import sys

import pytest
from mcrt.paths import find_renderer
from mcrt.study_report import _git_commit
from study_configs import SCENES


@pytest.fixture(scope="module")
def renderer():
    try:
        return find_renderer(None)
    except FileNotFoundError as error:
        pytest.skip(str(error))


def mcrt(tmp_path, renderer, *args):
    return subprocess.run([sys.executable, "-m", "mcrt.cli", *args, "--db",
                           str(tmp_path / "results" / "mcrt.sqlite")],
                          capture_output=True, text=True, timeout=300, check=False,
                          env=dict(os.environ, MCRT_RENDER=str(renderer)))


def write(tmp_path, config) -> str:
    path = tmp_path / f"{config['name']}.json"
    path.write_text(json.dumps(config))
    return str(path)


INTEGRATE = {
    "kind": "integrate", "name": "integrals", "claim": "MC RMSE ~ N^-1/2",
    "integrands": ["gaussian", "ball4"],
    "samplers": [{"type": "independent"}, {"type": "sobol", "randomize": "owen"}],
    "counts": [16, 64, 256, 1024, 4096], "trials": 64, "seeds": [0, 1, 2, 3],
    "expectations": [
        {"type": "slope", "algorithm": "gaussian independent", "within": [-0.6, -0.4],
         "why": "MC rate"},
        {"type": "compare", "metric": "rmse", "algorithm": "gaussian sobol(randomize=owen)",
         "is": "lower", "than": "gaussian independent", "why": "RQMC wins in 2D"}]}


def test_integration_study_runs_resumes_and_writes_up(tmp_path, renderer):
    config = write(tmp_path, INTEGRATE)
    first = mcrt(tmp_path, renderer, "run", config, "--jobs", "2")
    assert first.returncode == 0, first.stderr
    assert "80 of 80 integrations done" in first.stdout
    database = tmp_path / "results" / "mcrt.sqlite"
    with sqlite3.connect(database) as db:
        assert db.execute("SELECT version FROM schema_version").fetchone()[0] >= 3
        rows = db.execute("SELECT j.kind, j.pixels, i.mse FROM integration_results i "
                          "JOIN jobs j ON j.id = i.job_id").fetchall()
        attempts = db.execute("SELECT SUM(attempts) FROM jobs").fetchone()[0]
    assert len(rows) == 80 == attempts
    assert all(kind == "integration" and trials == 64 and mse >= 0 for kind, trials, mse in rows)
    assert "80 jobs, 80 done, 0 failed, 0 to run" in mcrt(tmp_path, renderer, "plan",
                                                          config).stdout
    again = mcrt(tmp_path, renderer, "run", config, "--jobs", "2")
    assert "80 of 80 integrations done" in again.stdout, again.stdout
    with sqlite3.connect(database) as db:   # nothing ran twice
        assert db.execute("SELECT SUM(attempts) FROM jobs").fetchone()[0] == 80

    results = tmp_path / "write-up"
    written = mcrt(tmp_path, renderer, "write-up", "integrals", "--results", str(results))
    assert written.returncode == 0, written.stderr
    report = (results / "integrals" / "report.md").read_text()
    summary = json.loads((results / "integrals" / "summary.json").read_text())
    # The slope of MC on the smooth 2D integrand, 4 seeds x 64 trials per point: -1/2 known to
    # about +-0.02, so its interval (Student t, 3 dof, Holm over 6 tests) is inside the band.
    assert summary["outcomes"][0]["grade"] == "holds", summary
    assert summary["verdict"] in report
    for png in ("integrals-gaussian-rmse-vs-n.png", "integrals-ball4-rmse-vs-n.png"):
        assert (results / "integrals" / png).stat().st_size > 0
        assert f"]({png})" in report
    assert "| integrals |" in (results / "README.md").read_text()


def test_integration_config_errors_name_the_key(tmp_path, renderer):
    bad = dict(INTEGRATE, integrands=["gaussian", "nope"], trials=1, expectations=[],
               samplers=[{"type": "sobol", "randomize": "sideways"}])
    result = mcrt(tmp_path, renderer, "run", write(tmp_path, bad))
    assert result.returncode == 2
    assert "trials: expected an integer >= 2" in result.stderr
    fixed_trials = mcrt(tmp_path, renderer, "run", write(tmp_path, dict(bad, trials=8)))
    assert fixed_trials.returncode == 2
    assert "integrands[1]: " in fixed_trials.stderr, fixed_trials.stderr
    assert "samplers[0]: " in fixed_trials.stderr and "randomize" in fixed_trials.stderr
    assert not (tmp_path / "results" / "mcrt.sqlite").exists()   # nothing opened, nothing run


RENDER = {
    "name": "tiny-render", "claim": "RMSE ~ spp^-1/2",
    "base_job": {"scene": str(SCENES / "cornell-box.gltf"), "resolution": [16, 16],
                 "integrator": {"max_depth": 3}},
    "axes": {"spp": [1, 4, 16], "integrator.nee": [True, False]},
    "seeds": [0, 1, 2, 3],
    "reference": {"spp": 1024, "sampler": {"type": "sobol", "randomize": "owen"}, "chunks": 4},
    "expectations": [
        {"type": "unbiased", "algorithms": "*", "within_se": 4, "why": "no bias"},
        {"type": "compare", "metric": "rmse", "algorithm": "integrator.nee=true", "is": "lower",
         "than": "integrator.nee=false", "spp": [4, 16], "why": "NEE helps"}]}


def test_render_study_write_up_has_verdict_bias_and_plots(tmp_path, renderer):
    run = mcrt(tmp_path, renderer, "run", write(tmp_path, RENDER), "--jobs", "2", "--quiet",
               "--no-html")
    assert run.returncode == 0, run.stderr
    # `mcrt run` ends with the verdict and each expectation's grade and numbers. 4 seeds cannot
    # detect 0.5 % of the image mean (the band alone is 32.6 s.e.), so the bias is not settled.
    ending = run.stdout.rstrip().splitlines()[-3:]
    assert ending[0] == "verdict: not settled", run.stdout
    assert ending[1].startswith("  [0] not settled: no bias — ") and "% of the image mean" in \
        ending[1]
    assert ending[2].startswith("  [1] holds: NEE helps — rmse of integrator.nee=true / "
                                "integrator.nee=false, 4 seeds paired: 4 spp: "), ending[2]
    csv_blocks = mcrt(tmp_path, renderer, "report", "tiny-render", "--format", "csv").stdout
    header, first = csv_blocks.splitlines()[:2]
    assert header.startswith("algorithm,integrator.nee,spp,seeds,rmse_mean,")
    assert first.startswith("integrator.nee=false,false,1,4,")
    # One table per csv output: the verdict ends the expectations table.
    expectations = mcrt(tmp_path, renderer, "report", "tiny-render", "--format", "csv",
                        "--table", "expectations").stdout
    assert expectations.rstrip().endswith("verdict,,,not settled,")
    per_seed = mcrt(tmp_path, renderer, "report", "tiny-render", "--per-seed", "--format",
                    "json").stdout
    assert len(json.loads(per_seed)["per_seed"]) == 3 * 2 * 4
    page = mcrt(tmp_path, renderer, "report", "tiny-render", "--html", "-o",
                str(tmp_path / "page")).stdout.strip()
    text = open(page, encoding="utf-8").read()
    assert "Verdict: <strong>not settled</strong>" in text and "NEE helps" in text
    assert '<table id="equal-time"' in text and '<table id="bias"' in text
    results = tmp_path / "write-up"
    written = mcrt(tmp_path, renderer, "write-up", "tiny-render", "--results", str(results))
    assert written.returncode == 0, written.stderr
    report = (results / "tiny-render" / "report.md").read_text()
    summary = json.loads((results / "tiny-render" / "summary.json").read_text())
    for section in ("**Claim.**", "## Expectations", "## Convergence slopes", "## At equal time",
                    "## Bias of the image level", "## Comparison", "## Plots", "## Reproduce",
                    "## Config", "git commit", "cores"):
        assert section in report, section
    assert [o["grade"] for o in summary["outcomes"]] == ["not settled", "holds"]
    assert (results / "tiny-render" / "tiny-render-rmse-vs-spp.png").is_file()


def test_expectation_naming_an_unknown_algorithm_is_refused_before_running(tmp_path, renderer):
    bad = dict(RENDER, expectations=[{"type": "slope", "algorithm": "integrator.nee=maybe",
                                      "within": [-0.6, -0.4]}])
    result = mcrt(tmp_path, renderer, "run", write(tmp_path, bad))
    assert result.returncode == 2
    assert "expectations[0].algorithm: no algorithm 'integrator.nee=maybe'" in result.stderr
    assert "nothing was run" in result.stderr


def test_the_commit_is_flagged_for_changed_inputs_not_for_its_own_write_ups(tmp_path,
                                                                              monkeypatch):
    def git(*args):
        subprocess.run(["git", "-c", "user.name=t", "-c", "user.email=t@t", *args],
                       cwd=tmp_path, check=True, capture_output=True)
    (tmp_path / "results").mkdir()
    for name in ("config.json", "results/report.md"):
        (tmp_path / name).write_text("1")
    git("init", "-q")
    git("add", ".")
    git("commit", "-qm", "first")
    monkeypatch.chdir(tmp_path)
    (tmp_path / "results" / "report.md").write_text("written up again")
    assert not _git_commit(tmp_path / "results").endswith("(with uncommitted changes)")
    (tmp_path / "config.json").write_text("edited")
    assert _git_commit(tmp_path / "results").endswith("(with uncommitted changes)")
