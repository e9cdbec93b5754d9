"""The measurement model's arithmetic on data whose answer is known: log-log fits, per-seed
slopes, means and standard errors per cell, efficiency, and the bias standard error with the
reference's own noise in it."""

import math
import statistics

import numpy as np
from mcrt.measurements import Reference, SeedResult, aggregate, label_keys, log_log_fit


def seed_result(algorithm, spp, seed, rmse, render_s=1.0, mean_error=math.nan, reference=None):
    return SeedResult(algorithm, {}, spp, seed, {"rmse": rmse}, render_s, mean_error, reference)


def test_exact_power_law_has_its_slope():
    spp = [1, 4, 16, 64]
    slope, intercept = log_log_fit(spp, [0.3 * s ** -0.5 for s in spp])
    assert math.isclose(slope, -0.5, abs_tol=1e-12)
    assert math.isclose(intercept, math.log(0.3), abs_tol=1e-12)


def test_fit_matches_numpy_polyfit_and_needs_two_sample_counts():
    rng = np.random.default_rng(7)
    spp = np.repeat([1, 2, 4, 8, 16, 32], 3)
    rmse = 0.2 * spp ** -0.5 * np.exp(rng.normal(0, 0.05, spp.size))
    slope, intercept = log_log_fit(list(spp), list(rmse))
    coefficients = np.polyfit(np.log(spp), np.log(rmse), 1)
    assert math.isclose(slope, coefficients[0], rel_tol=1e-9)
    assert math.isclose(intercept, coefficients[1], rel_tol=1e-9)
    assert log_log_fit([4, 4], [1.0, 0.5]) is None
    assert log_log_fit([1, 4, 16], [1.0, 0.0, -1.0]) is None   # one positive value left


def test_slope_is_fitted_per_seed_and_summarized_over_seeds():
    rng = np.random.default_rng(11)
    spps = [1, 4, 16, 64]
    per_seed = {seed: 0.5 * np.array(spps) ** -0.5 * np.exp(rng.normal(0, 0.1, len(spps)))
                for seed in range(5)}
    results = [seed_result("mc", spp, seed, float(value)) for seed, values in per_seed.items()
               for spp, value in zip(spps, values, strict=True)]
    slope = aggregate("t", "", results).slopes[("mc", "rmse")]
    expected = [np.polyfit(np.log(spps), np.log(values), 1)[0] for values in per_seed.values()]
    assert math.isclose(slope.slope, statistics.fmean(expected), rel_tol=1e-9)
    assert math.isclose(slope.standard_error, statistics.stdev(expected) / math.sqrt(5),
                        rel_tol=1e-9)
    assert (slope.seeds, slope.spp_range) == (5, (1, 64))


def test_slope_range_limits_the_per_seed_fits():
    results = [seed_result("a", spp, seed, spp ** -0.5 if spp <= 16 else 1.0)
               for seed in (0, 1) for spp in (1, 4, 16, 64)]
    measurements = aggregate("t", "", results, slope_range=(1, 16))
    slope = measurements.slopes[("a", "rmse")]
    assert math.isclose(slope.slope, -0.5) and slope.spp_range == (1, 16)


def test_cells_hold_means_standard_errors_and_efficiency():
    results = [seed_result("a", 4, seed, rmse, render_s)
               for seed, (rmse, render_s) in enumerate([(0.2, 1.0), (0.4, 3.0)])]
    [cell] = aggregate("t", "", results).cells
    assert cell.seeds == 2 and math.isclose(cell.metrics["rmse"].mean, 0.3)
    assert math.isclose(cell.metrics["rmse"].standard_error, statistics.stdev([0.2, 0.4]) / 2 ** .5)
    assert math.isclose(cell.render_s, 2.0)
    assert math.isclose(cell.efficiency, 1.0 / ((0.04 + 0.16) / 2 * 2.0))   # 1/(mean MSE x s)


def test_bias_standard_error_adds_the_reference_level_noise():
    # Per-pixel reference variance 0.32 over 100 pixels: its level has variance 0.0032, common
    # to every seed, added to the seeds' own variance of the mean, variance(errors) / 4.
    reference = Reference("ref.exr", noise_variance=0.32, pixels=100, image_mean=2.0)
    errors = [0.05, -0.02, 0.03, 0.0]
    results = [seed_result("a", 16, seed, 0.1, mean_error=error, reference=reference)
               for seed, error in enumerate(errors)]
    [cell] = aggregate("t", "", results).cells
    expected = math.sqrt(statistics.variance(errors) / 4 + 0.32 / 100)
    assert math.isclose(cell.bias.standard_error, expected, rel_tol=1e-12)
    assert math.isclose(cell.bias.mean_error, statistics.fmean(errors), rel_tol=1e-12)
    assert math.isclose(cell.bias.percent_of_image, 100 * 0.015 / 2.0, rel_tol=1e-12)
    # Without the reference's term the error would be less than half of it: a real difference.
    assert math.sqrt(statistics.variance(errors) / 4) < 0.5 * expected


def test_label_keys_are_the_keys_jobs_algorithm_label_writes():
    assert label_keys("sampler=sobol(randomize=owen) integrator.nee=true") == [
        "sampler", "integrator.nee"]
    assert label_keys("variant=fixed-0.5") == ["variant"]
    assert label_keys("all") == []
