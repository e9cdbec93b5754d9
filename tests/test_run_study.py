"""A whole study against the real renderer: run, rerun (nothing rendered twice), report numbers
recomputed from the raw rows, plots, plan, query."""

import json
import math
import statistics

import numpy as np
from conftest import tiny_study

STUDY_JOBS = 3 * 2 * 2   # spp x sampler x seeds of tiny_study


def test_run_records_every_job_and_a_rerun_renders_nothing(mcrt):
    config = mcrt.write_config(tiny_study())
    first = mcrt.run("run", config, "--jobs", "2", "--no-plots")
    assert "| algorithm | spp |" in first.stdout
    assert mcrt.scalar("SELECT COUNT(*) FROM jobs WHERE kind = 'study' AND status = 'done'") \
        == STUDY_JOBS
    assert mcrt.scalar("SELECT COUNT(*) FROM results") == STUDY_JOBS + 2   # + 2 chunks
    [(path, checksum, noise)] = mcrt.rows(
        "SELECT path, checksum, noise_variance FROM reference_images")
    # Stored relative to the results folder, so the folder can move.
    assert path.endswith(".exr") and path.startswith("refs/") and checksum and noise > 0
    attempts = mcrt.scalar("SELECT SUM(attempts) FROM jobs")
    mcrt.run("run", config, "--jobs", "2", "--no-plots")
    assert mcrt.scalar("SELECT SUM(attempts) FROM jobs") == attempts
    assert mcrt.scalar("SELECT COUNT(*) FROM results") == STUDY_JOBS + 2


def test_report_numbers_recomputed_from_raw_rows(mcrt):
    mcrt.run("run", mcrt.write_config(tiny_study()), "--no-plots")
    report = json.loads(mcrt.run("report", "tiny", "--format", "json").stdout)
    raw = mcrt.rows("SELECT s.algorithm, s.spp, r.rmse, r.corrected_mse, r.render_s, s.seed, "
                    "r.rmse_masked FROM study_jobs s JOIN results r ON r.job_id = s.job_id")
    assert len(report["rows"]) == 6
    for row in report["rows"]:
        members = [r for r in raw if r[0] == row["algorithm"] and r[1] == row["spp"]]
        rmse = [m[2] for m in members]
        assert row["seeds"] == len(members) == 2
        assert math.isclose(row["rmse_mean"], statistics.fmean(rmse), rel_tol=1e-12)
        assert math.isclose(row["rmse_standard_error"],
                            statistics.stdev(rmse) / math.sqrt(2), rel_tol=1e-9)
        # Efficiency from the ranking metric, the default rmse_masked (docs/config.md).
        mse = statistics.fmean(m[6] * m[6] for m in members)
        time_s = statistics.fmean(m[4] for m in members)
        assert math.isclose(row["efficiency"], 1 / (mse * time_s), rel_tol=1e-9)
        corrected = statistics.fmean(math.sqrt(max(m[3], 0)) for m in members)
        assert math.isclose(row["corrected_rmse_mean"], corrected, rel_tol=1e-9)
    noise = mcrt.scalar("SELECT noise_variance FROM reference_images")
    for rmse, corrected in [(m[2], m[3]) for m in raw]:
        assert math.isclose(corrected, rmse * rmse - noise, rel_tol=1e-9, abs_tol=1e-15)
    # The slope: fitted per seed over its spp, then the mean and standard error over seeds.
    for slope in [s for s in report["slopes"] if s["metric"] == "rmse"]:
        per_seed = []
        for seed in (0, 1):
            points = [(m[1], m[2]) for m in raw if m[0] == slope["algorithm"] and m[5] == seed]
            x, y = np.log([p[0] for p in points]), np.log([p[1] for p in points])
            per_seed.append(np.polyfit(x, y, 1)[0])
        assert math.isclose(slope["slope"], statistics.fmean(per_seed), rel_tol=1e-9)
        assert math.isclose(slope["standard_error"], statistics.stdev(per_seed) / math.sqrt(2),
                            rel_tol=1e-9)
        assert slope["seeds"] == 2
    csv_lines = mcrt.run("report", "tiny", "--format", "csv").stdout.split("\n\n")[0].splitlines()
    assert len(csv_lines) == 7 and csv_lines[0].startswith("algorithm,sampler,spp,seeds,rmse_mean")


def test_independent_sampling_converges_at_the_monte_carlo_rate(mcrt):
    # Plain Monte Carlo: RMSE ~ spp^-1/2 (Ch. 15.1). Fixed seeds; tolerance 4 standard errors
    # of the fitted slope plus 0.05 for the reference's residual noise at 16x16 pixels.
    config = tiny_study(axes={"spp": [1, 4, 16, 64]}, seeds=[0, 1, 2],
                        reference={"spp": 2048, "chunks": 4})
    mcrt.run("run", mcrt.write_config(config), "--no-plots")
    slopes = json.loads(mcrt.run("report", "tiny", "--format", "json").stdout)["slopes"]
    [slope] = [s for s in slopes if s["metric"] == "corrected_rmse"]
    assert abs(slope["slope"] + 0.5) < 4 * slope["standard_error"] + 0.05, slope


def test_plot_writes_three_pngs(mcrt, tmp_path):
    mcrt.run("run", mcrt.write_config(tiny_study()), "--no-plots")
    printed = mcrt.run("plot", "tiny", "-o", tmp_path / "plots").stdout.split()
    assert len(printed) == 3
    for path in printed:
        with open(path, "rb") as stream:
            assert stream.read(8) == b"\x89PNG\r\n\x1a\n"


def test_plan_counts_and_estimates(mcrt):
    config = mcrt.write_config(tiny_study())
    before = mcrt.run("plan", config).stdout
    assert f"{STUDY_JOBS} jobs, 0 done" in before and "assumed rate" in before
    mcrt.run("run", config, "--no-plots")
    after = mcrt.run("plan", config).stdout
    assert f"{STUDY_JOBS} jobs, {STUDY_JOBS} done, 0 failed, 0 to run" in after
    assert "from stored timings" in after


def test_query_is_read_only_and_binds_parameters(mcrt):
    mcrt.run("run", mcrt.write_config(tiny_study()), "--no-plots")
    output = mcrt.run("query", "SELECT COUNT(*) AS n FROM study_jobs WHERE spp = ?", "4").stdout
    assert output.split() == ["n", "4"]
    refused = mcrt.run("query", "DELETE FROM results", check=False)
    assert refused.returncode == 2 and "readonly" in refused.stderr
    assert mcrt.scalar("SELECT COUNT(*) FROM results") == STUDY_JOBS + 2
