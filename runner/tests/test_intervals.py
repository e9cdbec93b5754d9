"""The verdict's statistics by value: log-ratio intervals, the band test, Holm's levels."""

import math

import pytest
from mcrt.intervals import CLAIMED, CONTRARY, UNDECIDED, BandTest, holm_levels, log_ratio
from scipy import stats


def test_paired_log_ratio_is_the_mean_of_per_seed_log_ratios():
    mine = {0: 1.0, 1: 2.0, 2: 4.0}
    theirs = {0: 2.0, 1: 2.0, 2: 2.0}
    ratio = log_ratio(mine, theirs)
    logs = [math.log(0.5), 0.0, math.log(2.0)]
    assert ratio.paired and ratio.seeds == 3 and ratio.dof == 2
    assert ratio.estimate == pytest.approx(0.0)
    assert ratio.standard_error == pytest.approx(stats.sem(logs))


def test_unpaired_log_ratio_uses_the_delta_method_and_welch():
    mine = {0: 1.0, 1: 3.0}            # mean 2, s.e. 1: relative 0.5
    theirs = {5: 4.0, 6: 4.0, 7: 4.0}  # mean 4, no spread
    ratio = log_ratio(mine, theirs)
    assert not ratio.paired and ratio.seeds == 2
    assert ratio.estimate == pytest.approx(math.log(0.5))
    assert ratio.standard_error == pytest.approx(0.5)
    assert ratio.dof == pytest.approx(1.0)   # all the variance from the 2-seed side


def test_no_ratio_without_two_positive_seeds_a_side():
    assert log_ratio({0: 1.0}, {0: 1.0}) is None
    assert log_ratio({0: 1.0, 1: 0.0}, {0: 1.0, 1: 1.0}) is None
    assert log_ratio({0: 1.0, 1: math.nan}, {0: 1.0, 1: 1.0}) is None


def test_the_interval_excludes_one_exactly_when_p_is_below_the_level():
    ratio = log_ratio({0: 0.5, 1: 0.6, 2: 0.55}, {0: 1.0, 1: 1.0, 2: 1.0})
    p = ratio.p
    for level in (p * 0.99, p * 1.01):
        low, high = ratio.interval(level)
        assert (high < 1.0) == (level > p), (level, p, low, high)
        assert ratio.side(level, claimed_lower=True) == (CLAIMED if level > p else UNDECIDED)
    assert ratio.side(p * 1.01, claimed_lower=False) == CONTRARY


def test_band_test_inside_outside_and_across():
    inside = BandTest(-0.5, 0.01, 15, -0.55, -0.45)
    outside = BandTest(-0.3, 0.01, 15, -0.55, -0.45)
    across = BandTest(-0.46, 0.01, 15, -0.55, -0.45)
    one_sided = BandTest(-0.9, 0.01, 15, -math.inf, -0.55)
    assert [t.side(0.05) for t in (inside, outside, across, one_sided)] == [
        CLAIMED, CONTRARY, UNDECIDED, CLAIMED]
    # At the level of its p, the interval touches the nearer end of the band.
    low, high = inside.interval(inside.p)
    assert high == pytest.approx(-0.45) and low == pytest.approx(-0.55)


def test_holm_levels_step_down_and_stop_at_the_first_failure():
    # In p order: 0.001 passes 0.05/4, 0.01 passes 0.05/3, 0.03 fails 0.05/2, and 0.04, after
    # the first failure, keeps that level (which it exceeds too).
    levels = holm_levels([0.04, 0.001, 0.03, 0.01], 0.05)
    assert levels == pytest.approx([0.025, 0.0125, 0.025, 0.05 / 3])
    decided = [p <= level for p, level in zip([0.04, 0.001, 0.03, 0.01], levels, strict=True)]
    assert decided == [False, True, False, True]


def test_holm_with_one_test_is_the_plain_test():
    assert holm_levels([0.2], 0.05) == [0.05]
    assert holm_levels([], 0.05) == []
