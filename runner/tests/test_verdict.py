"""Verdicts: each expectation type graded from measurements whose answer is known, the slope fit
checked on simulated Monte Carlo data, and bad expectations named by key path."""

import math

import numpy as np
import pytest
from mcrt.config import expectation_errors
from mcrt.measurements import Bias, Cell, Cost, Estimate, Reference, SeedResult, aggregate
from mcrt.plot import plot_study
from mcrt.store import Store
from mcrt.verdict import HOLDS, NOT, NOT_SETTLED, PART, evaluate, study_verdict, t_band


def seed_result(algorithm, spp, rmse, seconds=None, seed=0, mean_error=math.nan, reference=None):
    seconds = spp * 1e-3 if seconds is None else seconds
    return SeedResult(algorithm, {}, spp, seed, {"rmse": rmse, "corrected_rmse": rmse}, seconds,
                      mean_error, reference)


def power_law(algorithm, slope, scale=1.0, spps=(1, 4, 16, 64, 256), seconds_per_spp=1e-3,
              seeds=4, spread=0.02, rng_seed=0):
    """Per-seed RMSE scale x spp^slope, each seed's curve scattered by a lognormal factor of
    `spread` (about its coefficient of variation) per point, fixed seed."""
    rng = np.random.default_rng(rng_seed)
    return [seed_result(algorithm, spp, scale * spp ** slope * math.exp(spread * rng.normal()),
                        spp * seconds_per_spp, seed)
            for seed in range(seeds) for spp in spps]


def grades(results, *expectations):
    measurements = aggregate("test", "", results)
    return [outcome.grade for outcome in evaluate(measurements, list(expectations))]


def test_slope_inside_outside_and_across_its_band():
    # 16 seeds of slope -1/2 with a 2 % scatter: the slope is known to about +-0.01, inside
    # [-0.55, -0.45] and wholly outside [-0.45, -0.4]; with a 30 % scatter and 4 seeds its
    # interval crosses both ends of the band: not settled.
    precise = power_law("mc", -0.5, seeds=16)
    noisy = power_law("noisy", -0.5, seeds=4, spread=0.3, rng_seed=1)
    assert grades(precise + noisy,
                  {"type": "slope", "algorithm": "mc", "within": [-0.55, -0.45]},
                  {"type": "slope", "algorithm": "mc", "within": [-0.45, -0.4]},
                  {"type": "slope", "algorithm": "noisy", "within": [-0.55, -0.45]},
                  ) == [HOLDS, NOT, NOT_SETTLED]


def test_a_one_sided_slope_bound_passes_a_faster_rate():
    # Eq. 15.7 bounds QMC's error from above: N^-0.7 is at least as fast as N^-0.55. A band
    # [-0.8, -0.55] would fail a rate of -0.9; `at_most` holds it, and fails -0.4.
    results = power_law("fast", -0.9, seeds=16) + power_law("slow", -0.4, seeds=16, rng_seed=2)
    assert grades(results, {"type": "slope", "algorithm": "fast", "at_most": -0.55},
                  {"type": "slope", "algorithm": "fast", "within": [-0.8, -0.55]},
                  {"type": "slope", "algorithm": "slow", "at_most": -0.55},
                  {"type": "slope", "algorithm": "slow", "at_least": -0.55}) == [
        HOLDS, NOT, NOT, HOLDS]


def test_compare_decides_each_spp_from_its_interval():
    # "a" has 0.6 of "b"'s error at 4 and 16 spp and the same at 1 spp; 8 seeds, 2 % scatter.
    a = power_law("a", -0.5, scale=0.6, spps=(4, 16), seeds=8) + power_law(
        "a", -0.5, spps=(1,), seeds=8, rng_seed=3)
    b = power_law("b", -0.5, spps=(1, 4, 16), seeds=8, rng_seed=4)
    e = {"type": "compare", "metric": "rmse", "algorithm": "a", "is": "lower", "than": "b"}
    assert grades(a + b, e, dict(e, spp=[4, 16]), dict(e, spp=[1]),
                  dict(e, spp=[4], **{"is": "higher"})) == [
        PART, HOLDS, NOT_SETTLED, NOT]


def test_compare_prints_each_interval_and_its_seeds():
    a = power_law("a", -0.5, scale=0.6, spps=(4,), seeds=8)
    b = power_law("b", -0.5, spps=(4,), seeds=8, rng_seed=4)
    [outcome] = evaluate(aggregate("t", "", a + b), [
        {"type": "compare", "metric": "rmse", "algorithm": "a", "is": "lower", "than": "b"}])
    [interval] = outcome.intervals
    assert interval["low"] < 0.6 < interval["high"] < 1.0, interval
    assert interval["confidence"] == pytest.approx(0.95) and interval["seeds"] == 8
    assert "8 seeds paired" in outcome.detail and "(95 %)" in outcome.detail, outcome.detail
    assert "Holm over the study's 1 tests at family-wise error 0.05" in outcome.criterion


def test_two_names_for_one_estimator_are_not_settled():
    # The same distribution under two names: no difference may be claimed.
    a = power_law("a", -0.5, seeds=4, spread=0.05, rng_seed=5)
    b = power_law("b", -0.5, seeds=4, spread=0.05, rng_seed=6)
    e = {"type": "compare", "metric": "rmse", "algorithm": "a", "is": "lower", "than": "b"}
    assert grades(a + b, e, {"type": "equal_time", "algorithm": "a", "is": "lower",
                             "than": "b"}, {"type": "best", "algorithm": "a"}) == [
        NOT_SETTLED, NOT_SETTLED, NOT_SETTLED]


def test_compare_and_best_without_a_metric_use_the_studys():
    # Whole-image RMSE ranks "edge" first, the masked RMSE "estimator": an expectation that
    # names no metric must be judged by the study's ranking metric, whichever that is.
    rng = np.random.default_rng(9)

    def result(algorithm, spp, seed, rmse, rmse_masked):
        jitter = math.exp(0.01 * rng.normal())
        return SeedResult(algorithm, {}, spp, seed, {"rmse": rmse * jitter,
                                                     "rmse_masked": rmse_masked * jitter},
                          spp * 1e-3, math.nan, None)
    results = [result("edge", spp, seed, 0.1, 0.3) for spp in (1, 4) for seed in range(4)] + [
        result("estimator", spp, seed, 0.2, 0.1) for spp in (1, 4) for seed in range(4)]
    compare = {"type": "compare", "algorithm": "estimator", "is": "lower", "than": "edge"}
    best = {"type": "best", "algorithm": "estimator"}
    for metric, expected in (("rmse_masked", HOLDS), ("rmse", NOT)):
        measurements = aggregate("t", "", results, metric)
        assert [o.grade for o in evaluate(measurements, [compare, best])] == [expected, expected]


def test_a_metric_no_result_has_is_named_and_leaves_efficiency_undefined(tmp_path):
    # Every wall of a closed box emits: rmse_masked has no pixel, so no result has it. The
    # slope check must say that, efficiency must not be "infinite", and the plots must skip.
    results = [SeedResult("mc", {}, spp, 0, {"rmse": spp ** -0.5}, spp * 1e-3, math.nan, None)
               for spp in (1, 4, 16)]
    measurements = aggregate("t", "", results, "rmse_masked")
    [outcome] = evaluate(measurements, [{"type": "slope", "algorithm": "mc",
                                         "within": [-0.55, -0.45]}])
    assert outcome.grade == NOT and "no result has rmse_masked" in outcome.detail
    assert all(math.isnan(cell.efficiency) for cell in measurements.cells)
    assert plot_study(Store(tmp_path / "mcrt.sqlite"), measurements, tmp_path) == []


def test_equal_time_reads_per_seed_lines_at_common_times():
    # Same error per spp, but "slow" takes 4x the time: at equal time it is 2x worse (slope
    # -1/2), at each of the three common times.
    fast = power_law("fast", -0.5, seeds=8)
    slow = power_law("slow", -0.5, seconds_per_spp=4e-3, seeds=8, rng_seed=1)
    measurements = aggregate("t", "", fast + slow)
    [outcome] = evaluate(measurements, [{"type": "equal_time", "algorithm": "fast", "is": "lower",
                                         "than": "slow"}])
    assert outcome.grade == HOLDS, outcome.detail
    assert [round(i["estimate"], 1) for i in outcome.intervals] == [0.5, 0.5, 0.5]


def test_equal_time_carries_the_costs_spread():
    # The same two lines; a cost timed with a 50 % spread over its repeats widens the interval
    # until the factor of 2 is no longer settled.
    fast = power_law("fast", -0.5, seeds=8)
    slow = power_law("slow", -0.5, seconds_per_spp=4e-3, seeds=8, rng_seed=1)
    steady = {name: Cost(name, 1, 5, 1.0, 1.0, 1.0, 0, (1.0, 1.0, 1.0, 1.0, 1.0))
              for name in ("fast", "slow")}
    wild = {"fast": Cost("fast", 1, 5, 1.0, 0.25, 4.0, 0, (0.25, 4.0, 0.5, 2.0, 1.0)),
            "slow": Cost("slow", 1, 5, 4.0, 4.0, 4.0, 0, (4.0,) * 5)}
    e = {"type": "equal_time", "algorithm": "fast", "is": "lower", "than": "slow"}
    [steady_outcome] = evaluate(aggregate("t", "", fast + slow, costs=steady), [e])
    [wild_outcome] = evaluate(aggregate("t", "", fast + slow, costs=wild), [e])
    width = [i["high"] / i["low"] for i in steady_outcome.intervals]
    wide = [i["high"] / i["low"] for i in wild_outcome.intervals]
    assert all(w > 2 * v for v, w in zip(width, wide, strict=True)), (width, wide)


def test_best_by_efficiency_at_equal_time_and_by_error():
    points = (power_law("one", -0.5, seeds=8) + power_law(
        "two", -0.5, scale=0.8, seconds_per_spp=2e-3, seeds=8, rng_seed=1)
              + power_law("three", -0.5, scale=0.9, seeds=8, rng_seed=2))
    assert grades(points, {"type": "best", "metric": "efficiency", "algorithm": "three"},
                  {"type": "best", "metric": "equal_time_rmse", "algorithm": "three"},
                  {"type": "best", "metric": "rmse", "algorithm": "two"},
                  {"type": "best", "metric": "rmse", "algorithm": "one"}) == [
        HOLDS, HOLDS, HOLDS, NOT]


def bias_cell(algorithm, spp, mean_error, standard_error, seeds=4, image_mean=1000.0):
    """A cell with a given bias; the image mean of 1000 makes any bias here detectable."""
    return Cell(algorithm, {}, spp, seeds, {"rmse": Estimate(1.0, 0.01)}, 1.0, 1.0,
                Bias(mean_error, standard_error, image_mean))


def bias_grades(cells, *expectations):
    measurements = aggregate("test", "", [])
    measurements.cells = cells
    return [outcome.grade for outcome in evaluate(measurements, list(expectations))]


def test_unbiased_counts_points_within_their_standard_errors():
    # 4 seeds: the 2-sigma band widens to Student's t with 3 dof, 4.30; 3 sigma to 9.22.
    cells = [bias_cell("p=0.1", 16, 1.0, 0.2), bias_cell("p=0.5", 16, 0.1, 0.2),
             bias_cell("p=0.5", 64, -0.1, 0.2)]
    e = {"type": "unbiased", "algorithms": "p=*", "within_se": 2}
    assert bias_grades(cells, e, dict(e, algorithms="p=0.5"), dict(e, within_se=3)) == [
        PART, HOLDS, HOLDS]


def test_unbiased_band_follows_the_number_of_seeds():
    # 5 standard errors: noise with 4 seeds (t, 3 dof: band 32.6 at 4 sigma), a bias with 1000.
    # With 4 seeds the test could detect only 0.2 x 40.6 = 8.1 of the mean level of 1000:
    # 0.81 % > the 0.5 % allowed by default, so passing the band settles nothing.
    e = {"type": "unbiased", "algorithms": "p=*", "within_se": 4}
    few = bias_cell("p=0.5", 16, 1.0, 0.2, seeds=4)
    many = bias_cell("p=0.5", 16, 1.0, 0.2, seeds=1000)
    assert bias_grades([few], e) == [NOT_SETTLED]
    assert bias_grades([few], dict(e, max_bias_percent=1.0)) == [HOLDS]
    assert bias_grades([many], e) == [NOT]


def test_a_black_or_unreadable_reference_leaves_the_bias_unsettled():
    e = {"type": "unbiased", "algorithms": "*", "within_se": 4}
    for image_mean in (0.0, math.nan):
        cell = bias_cell("p", 16, 0.0, 1e-6, seeds=16, image_mean=image_mean)
        assert bias_grades([cell], e) == [NOT_SETTLED]


def planted_bias_results(seeds: int, bias_percent: float) -> list[SeedResult]:
    """Per-seed level errors of a 64x64-like render whose image mean is 0.4: a planted bias of
    bias_percent of the mean plus seed noise of 0.2 % of the mean (fixed seed), measured
    against a reference whose own level noise is 0.05 % of the mean."""
    image_mean, pixels = 0.4, 4096
    reference = Reference("ref.exr", (0.0005 * image_mean) ** 2 * pixels, pixels, image_mean)
    noise = np.random.default_rng(2024).normal(0.0, 0.002 * image_mean, seeds)
    return [seed_result("p", 16, 0.1, seed=seed, reference=reference,
                        mean_error=bias_percent / 100 * image_mean + float(noise[seed]))
            for seed in range(seeds)]


def test_a_planted_one_percent_bias_is_caught_at_16_seeds_and_unsettled_at_4():
    # At 16 seeds the standard error is sqrt(0.2²/16 + 0.05²) = 0.071 % of the mean, so the
    # smallest bias detected with 80 % power at 4 sigma (6.57 s.e., noncentral t, 15 dof) is
    # 0.47 % <= 0.5 %: an unbiased render is settled, and 1 % (14 s.e., band 5.48) is caught.
    e = {"type": "unbiased", "algorithms": "*", "within_se": 4, "power": 0.8,
         "max_bias_percent": 0.5}
    assert grades(planted_bias_results(16, 1.0), e) == [NOT]
    assert grades(planted_bias_results(16, 0.0), e) == [HOLDS]
    # At 4 seeds the band is 32.6 s.e.: the 1 % bias passes it, but the check could only have
    # seen ~4 % of the mean, so it says so instead of "holds".
    assert grades(planted_bias_results(4, 1.0), e) == [NOT_SETTLED]
    assert grades(planted_bias_results(4, 0.0), e) == [NOT_SETTLED]


def test_detectable_bias_is_stated_in_percent_of_the_image_mean():
    measurements = aggregate("t", "", planted_bias_results(16, 0.0))
    [outcome] = evaluate(measurements, [{"type": "unbiased", "algorithms": "*", "within_se": 4}])
    assert "80% power: 0.47..0.47 % of the image mean" in outcome.detail, outcome.detail
    assert "tolerates 0.5 %: settled at 1 of 1" in outcome.detail


def test_study_verdict_combines_grades():
    assert study_verdict([_outcome(HOLDS), _outcome(HOLDS)]) == HOLDS
    assert study_verdict([_outcome(HOLDS), _outcome(NOT)]) == PART
    assert study_verdict([_outcome(PART)]) == PART
    assert study_verdict([_outcome(NOT), _outcome(NOT)]) == NOT
    assert study_verdict([_outcome(HOLDS), _outcome(NOT_SETTLED)]) == NOT_SETTLED
    assert study_verdict([_outcome(NOT_SETTLED), _outcome(NOT)]) == NOT
    assert study_verdict([_outcome(NOT_SETTLED), _outcome(NOT), _outcome(HOLDS)]) == PART
    with pytest.raises(ValueError):
        study_verdict([])


def _outcome(grade):
    from mcrt.verdict import Outcome

    return Outcome(0, "slope", grade, "", "", "")


def test_slope_fit_on_simulated_monte_carlo_is_minus_one_half():
    """Per seed, RMSE over 100 replicates of the mean of N uniform numbers, N = 4..4096, the
    N-sample means nested like a render's samples (fixed seed); 16 seeds: the mean of the
    per-seed slopes is within the 3-sigma-equivalent Student's t band (15 dof: 3.9) of its
    standard errors of -1/2."""
    rng = np.random.default_rng(7)
    counts = [4, 16, 64, 256, 1024, 4096]
    results = []
    for seed in range(16):
        draws = rng.random((100, counts[-1]))
        rmse = [math.sqrt(np.mean((draws[:, :n].mean(axis=1) - 0.5) ** 2)) for n in counts]
        results += [seed_result("mc", n, value, seed=seed)
                    for n, value in zip(counts, rmse, strict=True)]
    slope = aggregate("t", "", results).slopes[("mc", "corrected_rmse")]
    assert abs(slope.slope + 0.5) < t_band(3, 15) * slope.standard_error, slope
    assert slope.standard_error < 0.05


def test_bad_expectations_are_named_by_key_path():
    labels = ["sampler=independent", "sampler=stratified"]
    errors = expectation_errors([
        {"type": "slope", "algorithm": "sampler=sobol", "within": [-0.4, -0.6]},
        {"type": "compare", "metric": "speed", "algorithm": "sampler=independent", "is": "less",
         "than": "sampler=stratified", "colour": 1},
        {"type": "best"},
        {"type": "unbiased", "algorithms": "variant=*", "within_se": 0, "power": 1.5,
         "max_bias_percent": -1},
        {"type": "magic"},
        {"type": "slope", "algorithm": "sampler=stratified", "within": [-1, 0], "at_most": 0},
    ], labels)
    expected = ["expectations[0].within: expected [low, high] with low < high",
                "expectations[5]: expected exactly one of within, at_most, at_least",
                "expectations[0].algorithm: no algorithm 'sampler=sobol' in this study",
                "expectations[1].colour: unknown key",
                "expectations[1].metric: expected one of",
                "expectations[1].is: expected 'lower' or 'higher'",
                "expectations[2].algorithm: required",
                "expectations[3].within_se: expected a number",
                "expectations[3].max_bias_percent: expected a percentage > 0",
                "expectations[3].power: expected a probability between 0 and 1",
                "expectations[3].algorithms: 'variant=*' matches no algorithm",
                "expectations[4].type: expected one of"]
    for prefix in expected:
        assert any(error.startswith(prefix) for error in errors), (prefix, errors)
    assert len(errors) == len(expected), errors
