"""The bias check's statistics (verdict.t_band, verdict.detectable_shift) against published
tables and against a simulation of the test they describe."""

import math

import numpy as np
import pytest
from mcrt.verdict import detectable_shift, t_band
from scipy import stats


@pytest.mark.parametrize("dof, quantile_975", [(1, 12.706205), (2, 4.302653), (3, 3.182446),
                                               (7, 2.364624), (10, 2.228139), (30, 2.042272)])
def test_critical_values_match_the_published_table(dof, quantile_975):
    # Two-sided 95 % points of Student's t (any statistics table); 1.96 normal sigma.
    assert t_band(1.959963985, dof) == pytest.approx(quantile_975, abs=1e-5)


def test_many_degrees_of_freedom_approach_the_normal():
    assert t_band(4.0, 2000) == pytest.approx(4.0, abs=0.02)
    # Normal limit of the detectable shift: z(band) + z(power) = 4 + 0.8416.
    assert detectable_shift(4.0, 100_000, 0.8) == pytest.approx(4.0 + 0.8416, abs=0.01)


def test_few_seeds_need_a_much_wider_band_than_four_sigma():
    # The same false-alarm rate as 4 normal sigma (6.3e-5) with 4 seeds (3 dof): 32.6.
    band = t_band(4.0, 3)
    assert 2 * stats.t.sf(band, 3) == pytest.approx(math.erfc(4.0 / math.sqrt(2.0)), rel=1e-6)
    assert band == pytest.approx(32.616, abs=1e-3)


def test_a_bias_of_the_detectable_shift_is_found_with_the_stated_power():
    # 16 seeds of unit-variance noise around a bias of `shift` standard errors of the mean:
    # the t-test at the 4-sigma band rejects in 80 % of 40000 simulated studies (fixed seed),
    # within 4 binomial standard errors (0.8 x 0.2 / 40000)^1/2 = 0.002.
    seeds, trials = 16, 40_000
    band = t_band(4.0, seeds - 1)
    shift = detectable_shift(band, seeds - 1, 0.8)
    draws = np.random.default_rng(5).normal(shift / math.sqrt(seeds), 1.0, (trials, seeds))
    t = draws.mean(axis=1) / (draws.std(axis=1, ddof=1) / math.sqrt(seeds))
    power = np.mean(np.abs(t) > band)
    assert abs(power - 0.8) < 4 * math.sqrt(0.8 * 0.2 / trials), power
