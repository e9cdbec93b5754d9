"""The statistics of a verdict: log ratios of a metric between two algorithms with their
Student-t intervals, a band test for a fitted slope, and Holm's step-down procedure, which
decides which of a study's tests may claim a difference while keeping the chance of any false
claim (the family-wise error rate) at most alpha.

Every test here is two-sided and has a p-value with one property the grader relies on: the
test decides (claims a side) at level a exactly when p <= a, and its interval at confidence
1 - a then lies wholly on that side. So a report can print, for every test, the interval at
the level Holm tested it at, and the interval agrees with the grade."""

import functools
import math
import statistics
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from scipy import stats

DEFAULT_CONFIDENCE = 0.95

# The sides a test can decide for, and its third answer.
CLAIMED, CONTRARY, UNDECIDED = "claimed", "contrary", "undecided"


def standard_error(values: Sequence[float]) -> float:
    """The standard error of the mean of two or more values."""
    return float(np.std(values, ddof=1)) / math.sqrt(len(values))


@functools.lru_cache(maxsize=4096)
def _t_quantile(level: float, dof: float) -> float:
    """The two-sided critical value at level `level`: P(|T| > q) = level."""
    return float(stats.t.isf(level / 2.0, dof))


@dataclass(frozen=True)
class LogRatio:
    """log(mine / theirs) of a positive metric, estimated over seeds.

    Paired (the two algorithms share their seeds): the mean of the per-seed log ratios, its
    standard error over seeds, n - 1 degrees of freedom. Unpaired: the log of the ratio of the
    two means, its standard error by the delta method (s.e. / mean on each side), Welch's
    degrees of freedom. `extra_variance` is variance every seed shares, such as a measured
    cost's (equal time), added to the standard error's square."""

    estimate: float
    standard_error: float
    dof: float
    seeds: int            # the seeds it rests on: the fewer of the two sides'
    paired: bool

    @property
    def ratio(self) -> float:
        return math.exp(self.estimate)

    @functools.cached_property
    def p(self) -> float:
        """Two-sided p of the null 'ratio = 1'."""
        if not self.standard_error > 0:
            return 0.0 if self.estimate != 0 else 1.0
        return float(2.0 * stats.t.sf(abs(self.estimate) / self.standard_error, self.dof))

    def interval(self, level: float) -> tuple[float, float]:
        """The ratio's interval at confidence 1 - level."""
        half = _t_quantile(level, self.dof) * self.standard_error
        return math.exp(self.estimate - half), math.exp(self.estimate + half)

    def side(self, level: float, claimed_lower: bool) -> str:
        """CLAIMED when the interval at 1 - level lies wholly on the claimed side of 1,
        CONTRARY when wholly on the other side, else UNDECIDED."""
        if self.p > level:
            return UNDECIDED
        return CLAIMED if (self.estimate < 0) == claimed_lower else CONTRARY

    def with_extra_variance(self, variance: float) -> "LogRatio":
        return LogRatio(self.estimate, math.sqrt(self.standard_error ** 2 + variance), self.dof,
                        self.seeds, self.paired)


def log_ratio(mine: Mapping[int, float], theirs: Mapping[int, float], log_space: bool = False
              ) -> LogRatio | None:
    """The log ratio of two algorithms' metric, from seed -> value on each side (`log_space`:
    the values are logs already, such as a fitted line's); None when a side has fewer than two
    seeds, or a value that is not positive (no log) or not finite."""
    values = list(mine.values()) + list(theirs.values())
    if len(mine) < 2 or len(theirs) < 2 or not all(
            math.isfinite(v) and (log_space or v > 0) for v in values):
        return None
    if set(mine) == set(theirs):
        logs = [mine[seed] - theirs[seed] if log_space else math.log(mine[seed] / theirs[seed])
                for seed in sorted(mine)]
        return LogRatio(statistics.fmean(logs), standard_error(logs), len(logs) - 1,
                        len(logs), True)
    # Unpaired: the two means' log ratio by the delta method (log_ratio_of_means); for logs,
    # the difference of their means, its variance theirs, directly.
    sides = [(statistics.fmean(side.values()), standard_error(list(side.values())) ** 2,
              len(side) - 1) for side in (mine, theirs)]
    seeds = min(len(mine), len(theirs))
    if not log_space:
        return log_ratio_of_means(sides[0], sides[1], seeds)
    (log_a, var_a, dof_a), (log_b, var_b, dof_b) = sides
    return LogRatio(log_a - log_b, math.sqrt(var_a + var_b),
                    _welch_dof(var_a, dof_a, var_b, dof_b), seeds, False)


def _welch_dof(var_a: float, dof_a: float, var_b: float, dof_b: float) -> float:
    """Welch-Satterthwaite's degrees of freedom of a sum of two variance estimates."""
    total = var_a + var_b
    return total ** 2 / (var_a ** 2 / dof_a + var_b ** 2 / dof_b) if total > 0 else dof_a + dof_b


@dataclass(frozen=True)
class BandTest:
    """A fitted value (a slope) against a band [low, high]; an open end (-inf or inf) makes it
    one-sided. CLAIMED when the interval lies inside the band, CONTRARY when wholly outside,
    UNDECIDED when it straddles an end: an equivalence test, not a test of a point."""

    estimate: float
    standard_error: float
    dof: float
    low: float
    high: float

    def _margin(self) -> float:
        """The distance from the estimate to the nearest end, in the direction that decides:
        inside the band, to the nearer end; outside, to the band."""
        inside = min(self.estimate - self.low, self.high - self.estimate)
        return inside if inside >= 0 else -inside

    @functools.cached_property
    def p(self) -> float:
        """The smallest level at which the test decides."""
        if not self.standard_error > 0:
            return 0.0 if self._margin() > 0 else 1.0
        return float(2.0 * stats.t.sf(self._margin() / self.standard_error, self.dof))

    def interval(self, level: float) -> tuple[float, float]:
        half = _t_quantile(level, self.dof) * self.standard_error
        return self.estimate - half, self.estimate + half

    def side(self, level: float) -> str:
        if self.p > level:
            return UNDECIDED
        return CLAIMED if self.low <= self.estimate <= self.high else CONTRARY


def holm_levels(p_values: list[float], alpha: float) -> list[float]:
    """Holm's step-down procedure: the level each test is decided at. The k-th smallest p is
    compared with alpha / (m - k + 1) while every smaller one passed its own; a test past the
    first that fails keeps the failing step's level, which its p exceeds too (its p is at least
    the failing one's). So a test decides exactly when p <= its level, and the family-wise error
    rate is at most alpha under any dependence between the tests."""
    m = len(p_values)
    order = sorted(range(m), key=lambda i: p_values[i])
    levels = [0.0] * m
    stopped: float | None = None
    for rank, index in enumerate(order):
        level = alpha / (m - rank)
        if stopped is None and p_values[index] > level:
            stopped = level
        levels[index] = level if stopped is None else stopped
    return levels


def log_ratio_of_means(mine: tuple[float, float, float], theirs: tuple[float, float, float],
                       seeds: int) -> LogRatio | None:
    """log(mine / theirs) of two independent estimates, each (mean, variance of that mean,
    the variance's degrees of freedom): log_ratio's unpaired form for an estimate whose
    variance is not the spread of per-seed values (e.g. summed over independent pixel blocks).
    None when a mean is not positive or a dof is below 1."""
    parts = []
    for mean, variance, dof in (mine, theirs):
        if not (math.isfinite(mean) and mean > 0 and math.isfinite(variance) and dof >= 1):
            return None
        parts.append((math.log(mean), variance / mean ** 2, dof))
    (log_a, var_a, dof_a), (log_b, var_b, dof_b) = parts
    return LogRatio(log_a - log_b, math.sqrt(var_a + var_b),
                    _welch_dof(var_a, dof_a, var_b, dof_b), seeds, False)
