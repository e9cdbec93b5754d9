"""The grader as a statistical procedure: thousands of simulated studies, no renders, each
algorithm's per-seed errors drawn as measured ones scatter (lognormal about a power law in spp,
a coefficient of variation of 1 % for the masked RMSE of a 64x64 Cornell box, 5 % on the
spheres, 20 % for the whole image's RMSE at low spp, from the 0.4.0 reports' standard errors).

Under a null (two names for one estimator, or a slope at the edge of its band) the rate of
claimed differences must be at most the stated alpha, within 3 binomial standard errors of the
simulated rate; under the chapter's effect sizes at the studies' seed counts the power must be
at least 80 %, or the grader must say more seeds are needed. Fixed seeds: every run gives the
same counts."""

import math

import numpy as np
import pytest
from mcrt.measurements import SeedResult, aggregate
from mcrt.verdict import HOLDS, NOT, NOT_SETTLED, PART, evaluate, study_verdict

ALPHA = 0.05
STUDIES = 1000
SPPS = (4, 16, 64, 256, 1024)
# The allowed excess of a simulated rate over alpha: 3 binomial standard errors.
SLACK = 3 * math.sqrt(ALPHA * (1 - ALPHA) / STUDIES)


def curves(rng, name, seeds, spread, scale=1.0, slope=-0.5, seconds_per_spp=1e-3):
    """One algorithm's per-seed errors: scale x spp^slope x a lognormal scatter per point."""
    return [SeedResult(name, {}, spp, seed,
                       {"rmse": scale * spp ** slope * math.exp(spread * rng.normal())},
                       spp * seconds_per_spp, math.nan, None)
            for seed in range(seeds) for spp in SPPS]


def outcomes(rng, expectations, algorithms, seeds, spread):
    """A simulated study: algorithm name -> (scale, slope, seconds per spp)."""
    results = []
    for name, (scale, slope, seconds) in algorithms.items():
        results += curves(rng, name, seeds, spread, scale, slope, seconds)
    return evaluate(aggregate("sim", "", results, "rmse"), expectations, ALPHA)


def claim_rate(expectations, algorithms, seeds, spread, rng_seed, claims=(HOLDS, NOT, PART)):
    """The fraction of simulated studies in which any expectation's grade is one of `claims`
    (by default any decided grade: all but "not settled")."""
    rng = np.random.default_rng(rng_seed)
    hits = sum(any(o.grade in claims for o in outcomes(rng, expectations, algorithms, seeds,
                                                       spread))
               for _ in range(STUDIES))
    return hits / STUDIES


SAME = {"a": (1.0, -0.5, 1e-3), "b": (1.0, -0.5, 1e-3)}
COMPARE = {"type": "compare", "algorithm": "a", "is": "lower", "than": "b"}
EQUAL_TIME = {"type": "equal_time", "algorithm": "a", "is": "lower", "than": "b"}


@pytest.mark.parametrize("spread", [0.01, 0.2])
@pytest.mark.parametrize("seeds", [4, 16])
def test_null_compare_claims_a_difference_at_most_alpha(seeds, spread):
    # Any point decided, on either side, is a false claim: the grade is then "holds", "does
    # not hold" or "holds only in part", anything but "not settled".
    rate = claim_rate([COMPARE], SAME, seeds, spread, 11)
    assert rate <= ALPHA + SLACK, rate


def test_null_equal_time_claims_a_difference_at_most_alpha():
    rate = claim_rate([EQUAL_TIME], SAME, 4, 0.05, 12)
    assert rate <= ALPHA + SLACK, rate


def test_null_best_of_three_claims_a_winner_at_most_alpha():
    three = dict(SAME, c=(1.0, -0.5, 1e-3))
    rate = claim_rate([{"type": "best", "algorithm": "a"}], three, 4, 0.05, 13)
    assert rate <= ALPHA + SLACK, rate


@pytest.mark.parametrize("edge", [-0.55, -0.45])
def test_a_slope_on_the_edge_of_its_band_holds_at_most_alpha(edge):
    # The null of an equivalence test: the true slope on an end of the band.
    algorithms = {"a": (1.0, edge, 1e-3)}
    e = {"type": "slope", "algorithm": "a", "within": [-0.55, -0.45]}
    assert claim_rate([e], algorithms, 16, 0.05, 14, claims=(HOLDS,)) <= ALPHA + SLACK
    assert claim_rate([e], algorithms, 16, 0.05, 15, claims=(NOT,)) <= ALPHA + SLACK


def test_a_whole_null_study_claims_anything_at_most_alpha():
    # One family: a compare, an equal-time, a best and a slope on its band's edge together.
    algorithms = {"a": (1.0, -0.55, 1e-3), "b": (1.0, -0.55, 1e-3)}
    family = [COMPARE, EQUAL_TIME, {"type": "best", "algorithm": "b"},
              {"type": "slope", "algorithm": "a", "within": [-0.55, -0.45]}]
    rng = np.random.default_rng(16)
    false = 0
    for _ in range(STUDIES):
        graded = outcomes(rng, family, algorithms, 4, 0.05)
        # The slope's null is the edge: only its "holds" is false; a compare's any decision.
        false += any(o.grade != NOT_SETTLED for o in graded[:3]) or graded[3].grade == HOLDS
    assert false / STUDIES <= ALPHA + SLACK, false / STUDIES


# The chapter's effect sizes, from the 0.4.0 reports: stratified's masked RMSE 0.76 of
# uniform's at 64 spp on the Cornell box (1 % scatter); 0.85 on the spheres (5 %); NEE's
# whole-image RMSE a third of plain path tracing's (20 %).
EFFECTS = [(0.76, 0.01), (0.85, 0.05), (0.33, 0.2)]


@pytest.mark.parametrize(("ratio", "spread"), EFFECTS)
def test_real_differences_are_found_or_more_seeds_are_asked_for(ratio, spread):
    algorithms = {"a": (ratio, -0.5, 1e-3), "b": (1.0, -0.5, 1e-3)}
    rng = np.random.default_rng(17)
    held, asked = 0, []
    for _ in range(STUDIES // 4):
        [outcome] = outcomes(rng, [COMPARE], algorithms, 4, spread)
        held += outcome.grade == HOLDS
        if outcome.grade != HOLDS:
            asked.append(outcome.seeds_needed)
    power = held / (STUDIES // 4)
    if power >= 0.8:
        return
    # Underpowered at 4 seeds: the grader must ask for more, and at the seeds it asks for most
    # often the same difference must be found with 80 % power.
    wanted = int(np.median(asked))
    assert wanted > 4, (power, wanted)
    rng = np.random.default_rng(18)
    found = sum(outcomes(rng, [COMPARE], algorithms, wanted, spread)[0].grade == HOLDS
                for _ in range(STUDIES // 4))
    assert found / (STUDIES // 4) >= 0.8 - 3 * math.sqrt(0.16 / (STUDIES // 4)), (wanted, found)


def test_a_study_of_nulls_reads_not_settled():
    rng = np.random.default_rng(19)
    graded = outcomes(rng, [COMPARE, EQUAL_TIME], SAME, 4, 0.05)
    assert study_verdict(graded) == NOT_SETTLED
