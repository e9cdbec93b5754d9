"""A study's verdict: each expectation in the config's `expectations` list (docs/studies.md) is a
statistical test of its claim, decided from intervals at a stated confidence, family-wise over
the study (intervals.py).

Each expectation becomes one or more points (every spp of a `compare`, every common time of an
`equal_time`, ...), and each point one or more tests (a `best` tests its algorithm against each
rival). Every test of a study but the `unbiased` checks enters one Holm procedure at the
study's family-wise alpha (1 - `confidence`, default 5 %; divided by the number of looks when
the seeds are added in rounds). A test decides for its claim (holds), against it (does not hold
here), or neither (not settled), and prints the interval at the level it was decided at:

- `compare`: the ratio of the metric (mine / theirs), from per-seed log ratios where the seeds
  are shared, else from the two means; the claim is its side of 1.
- `equal_time`: the same ratio of each algorithm's fitted error-vs-time lines, fitted per seed,
  at common times, its standard error carrying the measured cost's spread too.
- `best`: at each point, the algorithm against every rival, each a `compare` of the metric.
- `slope`: the per-seed slope's interval inside `within` (holds), wholly outside (does not),
  or straddling an end (not settled); `at_most` or `at_least` makes it one-sided.
- `unbiased` (not in the family: it claims an absence): |mean error| / s.e. against a Student-t
  band at the false-alarm rate of `within_se` normal sigma, and "not settled" where the check
  could not have seen the bias the config tolerates (`max_bias_percent`) with `power`.

A point holds when all its tests hold, does not hold when one is contrary, else is not settled.
An expectation holds when all its points hold, does not hold when none holds and one is
contrary, is not settled when none is decided, and holds only in part otherwise.
"""

import fnmatch
import math
from collections.abc import Collection
from dataclasses import dataclass, field

import numpy as np
from scipy import optimize, stats

from .canonical import JsonObject
from .config import EXPECTATION_METRICS, seed_looks
from .intervals import (
    CLAIMED,
    CONTRARY,
    DEFAULT_CONFIDENCE,
    BandTest,
    LogRatio,
    holm_levels,
    log_ratio,
)
from .measurements import (
    Bias,
    Cell,
    Measurements,
    common_times,
    log_time_variance,
    seed_logs_at_times,
    seed_values,
)

# The grading method's name and version, part of a study's pre-registration (study_design.py):
# raise it whenever the same results could be graded differently.
METHOD = "holm-intervals-1"
HOLDS, PART, NOT = "holds", "holds only in part", "does not hold here"
NOT_SETTLED = "not settled"
# Defaults of an `unbiased` expectation: the largest bias the claim tolerates, in % of the
# image mean, and the power the check must have to detect it (docs/studies.md).
DEFAULT_MAX_BIAS_PERCENT = 0.5
DEFAULT_POWER = 0.8
# metric -> whether larger is better (for "best"): efficiency alone is.
LARGER_IS_BETTER = {metric: metric == "efficiency" for metric in EXPECTATION_METRICS}
# The power `seeds_needed` predicts for: the chance that the seeds it names settle a test.
PLANNING_POWER = 0.8


@dataclass
class Test:
    """One hypothesis of the study's family: a log ratio against 1, or a value against a band."""
    statistic: LogRatio | BandTest
    claimed_lower: bool = True   # a ratio's claim: below 1 (or above)
    level: float = math.nan      # what Holm decides it at
    log_scale: bool = False      # a band test of a log ratio: shown as ratios

    def value(self) -> float:
        s = self.statistic
        estimate = s.ratio if isinstance(s, LogRatio) else s.estimate
        return math.exp(estimate) if self.log_scale else estimate

    def interval(self) -> tuple[float, float]:
        low, high = self.statistic.interval(self.level)
        return (math.exp(low), math.exp(high)) if self.log_scale else (low, high)

    def side(self) -> str:
        if isinstance(self.statistic, BandTest):
            return self.statistic.side(self.level)
        return self.statistic.side(self.level, self.claimed_lower)

    @property
    def seeds(self) -> int:
        s = self.statistic
        return s.seeds if isinstance(s, LogRatio) else int(round(s.dof)) + 1

    def interval_text(self) -> str:
        low, high = self.interval()
        confidence = f"{100 * (1 - self.level):.4g} %"
        if isinstance(self.statistic, BandTest) and not self.log_scale:
            return f"{self.value():.3f} [{low:.3f}, {high:.3f}] ({confidence})"
        return f"{self.value():.4g} [{low:.4g}, {high:.4g}] ({confidence})"

    def seeds_needed(self) -> float:
        """The seeds that would decide this test with PLANNING_POWER at its level, if its
        estimate were the truth and its per-seed spread stayed: ((q + z) sigma / margin)^2."""
        s = self.statistic
        n = self.seeds
        sigma = s.standard_error * math.sqrt(n)
        if isinstance(s, BandTest):
            margin = min(abs(s.estimate - s.low), abs(s.high - s.estimate))
        else:
            margin = abs(s.estimate)
        if not margin > 0:
            return math.inf
        q = float(stats.norm.isf(self.level / 2)) + float(stats.norm.ppf(PLANNING_POWER))
        return max(float(math.ceil((q * sigma / margin) ** 2)), float(n))


@dataclass
class Point:
    where: str                       # "64 spp", "0.31 s", ...
    tests: list[Test]
    labels: list[str] = field(default_factory=list)   # per test, e.g. the rival's name
    cells: set[tuple[str, int]] = field(default_factory=set)   # (algorithm, spp) it rests on
    note: str = ""                   # why there is no test

    def grade(self) -> str:
        if not self.tests:
            return NOT_SETTLED
        sides = [test.side() for test in self.tests]
        if all(side == CLAIMED for side in sides):
            return HOLDS
        return NOT if CONTRARY in sides else NOT_SETTLED

    def text(self) -> str:
        if not self.tests:
            return f"{self.where}: {self.note}"
        parts = [(f"{label} " if label else "") + test.interval_text()
                 for test, label in zip(self.tests, self.labels or [""] * len(self.tests),
                                        strict=True)]
        return f"{self.where}: {'; '.join(parts)} {self.grade()}"


@dataclass
class Claim:
    """An expectation before grading: its points, or (an `unbiased` check) its own grade."""
    index: int
    kind: str
    why: str
    criterion: str
    points: list[Point] = field(default_factory=list)
    subject: str = ""                # what the points measure, for the detail line
    fixed: tuple[str, str, str] | None = None   # (grade, detail, short) graded outside Holm


@dataclass
class Outcome:
    index: int
    kind: str
    grade: str
    detail: str      # the numbers behind the grade: every point's interval
    short: str       # the key number alone, for the one-line index
    why: str         # what the expectation claims, from the config
    criterion: str = ""   # what is graded, generated from the expectation
    seeds: str = ""       # the seeds the grade rests on
    intervals: list[JsonObject] = field(default_factory=list)   # per test, for csv and json
    undecided_cells: list[tuple[str, int]] = field(default_factory=list)
    seeds_needed: float = math.nan   # predicted, to settle every undecided point


def _grade_of_points(grades: list[str]) -> str:
    if grades and all(g == HOLDS for g in grades):
        return HOLDS
    if HOLDS not in grades and NOT in grades:
        return NOT
    if all(g == NOT_SETTLED for g in grades):
        return NOT_SETTLED
    return PART


def _fit_metric(measurements: Measurements, e: JsonObject) -> str:
    """What a slope or equal-time expectation is fitted on: its own `metric`, else the study's
    (in its noise-corrected form when measured)."""
    return e.get("metric") or measurements.fit_metric


def _cells_by_spp(measurements: Measurements, algorithm: str, spp_filter: Collection[int] | None
                  ) -> dict[int, Cell]:
    return {c.spp: c for c in measurements.series(algorithm)
            if spp_filter is None or c.spp in spp_filter}


def _ratio_of(measurements: Measurements, algorithm: str, other: str, spp: int, metric: str
              ) -> LogRatio | None:
    """The per-seed log ratio of a metric at one spp; efficiency also carries both costs'
    spread (its time is shared by every seed of a cell)."""
    ratio = log_ratio(seed_values(measurements, algorithm, spp, metric),
                      seed_values(measurements, other, spp, metric))
    if ratio is not None and metric == "efficiency":
        ratio = ratio.with_extra_variance(log_time_variance(measurements, algorithm)
                                          + log_time_variance(measurements, other))
    return ratio


def _spp_points(measurements: Measurements, algorithm: str, rivals: list[str], metric: str,
                spp_filter: Collection[int] | None, claimed_lower: bool,
                within: list[float] | None = None) -> list[Point]:
    """A ratio test per spp and rival; with `within`, an equivalence test of the ratio in
    [low, high] instead of a side of 1."""
    mine = _cells_by_spp(measurements, algorithm, spp_filter)
    theirs = [_cells_by_spp(measurements, rival, spp_filter) for rival in rivals]
    points = []
    for spp in sorted(set(mine).intersection(*theirs) if theirs else set()):
        ratios = [_ratio_of(measurements, algorithm, rival, spp, metric) for rival in rivals]
        cells = {(algorithm, spp)} | {(rival, spp) for rival in rivals}
        if any(r is None for r in ratios):
            points.append(Point(f"{spp} spp", [], cells=cells,
                                note=f"no {metric} on two or more seeds of each side, or one "
                                     f"that is not positive"))
            continue
        tests = [Test(r, claimed_lower) if within is None else Test(
            BandTest(r.estimate, r.standard_error, r.dof, math.log(within[0]),
                     math.log(within[1])), log_scale=True) for r in ratios if r]
        points.append(Point(f"{spp} spp", tests, rivals if len(rivals) > 1 else [], cells))
    return points


def _compare(measurements: Measurements, e: JsonObject) -> Claim:
    metric = e.get("metric") or measurements.metric
    claim = Claim(0, "compare", "", "")
    claim.subject = f"{metric} of {e['algorithm']} / {e['than']}"
    within = e.get("within")
    claim.points = _spp_points(measurements, e["algorithm"], [e["than"]], metric, e.get("spp"),
                               e.get("is") == "lower", within)
    ratio = (f"at each spp, the interval of the ratio of {metric} (mean of per-seed log ratios "
             f"where seeds are shared)")
    if within:
        claim.criterion = (f"{ratio} inside [{within[0]:g}, {within[1]:g}] holds, wholly "
                           f"outside does not hold, across an end is not settled")
    else:
        lower = e["is"] == "lower"
        claim.criterion = (f"{ratio} below 1 {'holds' if lower else 'does not hold'}, above 1 "
                           f"{'does not hold' if lower else 'holds'}, containing 1 is not "
                           f"settled")
    return claim


def _equal_time_points(measurements: Measurements, algorithm: str, rivals: list[str],
                       metric: str, spp_filter: Collection[int] | None) -> list[Point]:
    """At common times of the algorithms' mean error-vs-time lines: per-seed lines' log
    ratios, paired by seed, with both costs' spread added (a cost shifts every seed's line)."""
    names = [algorithm, *rivals]
    lines = [measurements.time_line_of(name, metric, spp_filter) for name in names]
    cells = {(name, c.spp) for name in names
             for c in _cells_by_spp(measurements, name, spp_filter).values()}
    if any(line is None for line in lines):
        return [Point("equal time", [], cells=cells,
                      note="an algorithm has fewer than two measured times")]
    times, extrapolated = common_times([line for line in lines if line])
    logs = {name: seed_logs_at_times(measurements, name, metric, times, spp_filter)
            for name in names}
    points = []
    for i, time_s in enumerate(times):
        tests = []
        for rival in rivals:
            ratio = log_ratio({seed: values[i] for seed, values in logs[algorithm].items()},
                              {seed: values[i] for seed, values in logs[rival].items()},
                              log_space=True)
            if ratio is None:
                continue
            # A line's slope turns a shift of its log time into a shift of its log error.
            cost_variance = sum(line.slope ** 2 * log_time_variance(measurements, name)
                                for name, line in zip(names, lines, strict=True)
                                if line and name in (algorithm, rival))
            tests.append(Test(ratio.with_extra_variance(cost_variance), True))
        where = f"{time_s:.3g} s" + (" (extrapolated)" if extrapolated else "")
        if len(tests) < len(rivals):
            points.append(Point(where, [], cells=cells, note="fewer than two seeds fitted"))
        else:
            points.append(Point(where, tests, rivals if len(rivals) > 1 else [], cells))
    return points


def _equal_time(measurements: Measurements, e: JsonObject) -> Claim:
    metric = _fit_metric(measurements, e)
    points = _equal_time_points(measurements, e["algorithm"], [e["than"]], metric, e.get("spp"))
    if e["is"] == "higher":
        for point in points:
            for test in point.tests:
                test.claimed_lower = False
    side = "below" if e["is"] == "lower" else "above"
    return Claim(0, "equal_time", "", (
        f"at each of {len(points)} common times, the interval of the ratio of the per-seed "
        f"fitted {metric}-vs-time lines (cost spread included) {side} 1 holds, on the other "
        f"side does not hold, containing 1 is not settled"), points,
        f"equal-time {metric} of {e['algorithm']} / {e['than']}")


def _best(measurements: Measurements, e: JsonObject) -> Claim:
    among = e.get("among") or measurements.algorithms
    rivals = [a for a in among if a != e["algorithm"]]
    named = e.get("metric") or measurements.metric
    if named == "equal_time_rmse":
        metric = measurements.fit_metric
        points = _equal_time_points(measurements, e["algorithm"], rivals, metric, e.get("spp"))
        where = f"equal-time {metric}"
    else:
        larger = LARGER_IS_BETTER[named]
        points = _spp_points(measurements, e["algorithm"], rivals, named, e.get("spp"),
                             not larger)
        where = named
    return Claim(0, "best", "", (
        f"at each point, {e['algorithm']} against each of {len(rivals)} rivals: every ratio's "
        f"interval on the better side of 1 holds, any on the worse side does not hold, else "
        f"not settled"), points, f"{where}: {e['algorithm']} against each rival")


def _slope(measurements: Measurements, e: JsonObject) -> Claim:
    metric = _fit_metric(measurements, e)
    low, high = e.get("within") or [e.get("at_least", -math.inf), e.get("at_most", math.inf)]
    band = (f"[{low}, {high}]" if math.isfinite(low) and math.isfinite(high)
            else f"<= {high}" if math.isfinite(high) else f">= {low}")
    claim = Claim(0, "slope", "", (
        f"the interval of the slope of log {metric} on log spp (mean of per-seed fits, "
        f"Student t) inside {band} holds, wholly outside does not hold, across an end is not "
        f"settled"), subject=f"{e['algorithm']}: slope of {metric}, expected {band}")
    algorithm = e["algorithm"]
    cells = {(algorithm, c.spp) for c in measurements.series(algorithm)}
    fitted = measurements.slopes.get((algorithm, metric))
    if fitted is None:
        if not any(metric in cell.metrics for cell in measurements.series(algorithm)):
            # The one way a measured study lacks a metric: a mask that leaves no pixel.
            why = " (every pixel of the reference sees an emitter)" if "masked" in metric else ""
            note = f"no result has {metric}{why}, no slope"
        else:
            note = "fewer than two sample counts measured, no slope"
        claim.fixed = (NOT, f"{algorithm}: {note}", "—")
        return claim
    where = f"N {fitted.spp_range[0]}..{fitted.spp_range[1]}"
    if fitted.seeds < 2:
        claim.points = [Point(where, [], cells=cells, note="fewer than two seeds fitted")]
        return claim
    # Seeds whose slopes do not differ (a deterministic sampler: every seed the same points)
    # give the slope exactly: a standard error of 0 decides by the estimate alone.
    claim.points = [Point(where, [Test(BandTest(fitted.slope, fitted.standard_error,
                                                fitted.seeds - 1, low, high))], cells=cells)]
    return claim


def t_band(normal_sigmas: float, dof: int) -> float:
    """The |t| beyond which Student's t with `dof` degrees of freedom lies with the same
    two-sided probability as a normal variable beyond `normal_sigmas`: with n seeds the
    standard error is itself estimated from n values, so mean / s.e. follows t with n - 1
    degrees of freedom (at 4 seeds |t| > 4 happens 2.8 % of the time, not 0.006 %)."""
    return float(stats.t.isf(stats.norm.sf(normal_sigmas), dof))


def detectable_shift(band: float, dof: int, power: float) -> float:
    """The smallest true bias, in standard errors, that the two-sided t-test with this band
    detects with probability `power`: the noncentrality delta where P(|T'| > band) = power
    for T' noncentral t (dof, delta)."""
    def shortfall(delta: float) -> float:
        # The far tail underflows to NaN for large delta, where it is 0 to double precision.
        far_tail = float(np.nan_to_num(stats.nct.cdf(-band, dof, delta)))
        return float(stats.nct.sf(band, dof, delta)) + far_tail - power

    high = band + 1.0
    while shortfall(high) < 0:
        high *= 2.0
    return float(optimize.brentq(shortfall, 0.0, high, xtol=1e-9))


@dataclass
class BiasCheck:
    cell: Cell
    bias: Bias            # the cell's
    score: float          # |mean error| / s.e.
    band: float           # the t band at within_se's false-alarm rate
    detectable: float     # smallest bias detected at the configured power, % of the image mean

    @property
    def biased(self) -> bool:
        return self.score >= self.band


def check_bias(cell: Cell, within_se: float, power: float) -> BiasCheck:
    bias = cell.bias
    if bias is None:
        raise ValueError(f"{cell.algorithm} at {cell.spp} spp has no mean errors to check")
    band = t_band(within_se, cell.seeds - 1)
    score = abs(bias.mean_error) / bias.standard_error if bias.standard_error > 0 else math.inf
    shift = detectable_shift(band, cell.seeds - 1, power) * bias.standard_error
    # A black or unreadable reference has no mean to scale by: nothing can be settled.
    detectable = 100.0 * shift / bias.image_mean if bias.image_mean > 0 else math.inf
    return BiasCheck(cell, bias, score, band, detectable)


def _span(values: list[float]) -> str:
    return f"{min(values):.2g}..{max(values):.2g}" if values else "—"


def _unbiased(measurements: Measurements, e: JsonObject) -> Claim:
    """|mean error| against a Student's t band at the false-alarm rate of `within_se` normal
    sigma; a point that passes is settled only if the check could have seen the largest bias
    the claim tolerates (`max_bias_percent` of the image mean) with the configured power."""
    tolerance = e.get("max_bias_percent", DEFAULT_MAX_BIAS_PERCENT)
    power = e.get("power", DEFAULT_POWER)
    checks = [check_bias(c, e["within_se"], power) for c in measurements.cells
              if fnmatch.fnmatch(c.algorithm, e["algorithms"])
              and (e.get("spp") is None or c.spp in e["spp"])
              and c.bias is not None and c.seeds >= 2]
    clean = [check for check in checks if not check.biased]
    unsettled = [check for check in clean if not check.detectable <= tolerance]
    grade = (HOLDS if checks and len(clean) == len(checks) else NOT if not clean else PART)
    if grade == HOLDS and unsettled:
        grade = NOT_SETTLED
    worst = max(checks, key=lambda c: c.score / c.band, default=None)
    weakest = max(checks, key=lambda c: c.detectable, default=None)
    bands = " or ".join(f"{b:g}" for b in sorted({round(c.band, 1) for c in checks}))
    worst_text = (f"; largest |mean error| / s.e. = {worst.score:.2f} against {worst.band:.1f} "
                  f"({worst.cell.algorithm}, {worst.cell.spp} spp: "
                  f"{worst.bias.mean_error:.3g} ± {worst.bias.standard_error:.3g})"
                  if worst else "")
    power_text = (f"; smallest bias detectable with {power:.0%} power: "
                  f"{_span([c.detectable for c in checks])} % of the image mean (worst "
                  f"{weakest.cell.algorithm}, {weakest.cell.spp} spp, {weakest.cell.seeds} seeds)"
                  f", the config tolerates {tolerance:g} %: settled at "
                  f"{len(clean) - len(unsettled)} of {len(checks)}"
                  if weakest else "")
    criterion = (f"at each point, |mean error| / s.e. below Student's t band at the two-sided "
                 f"false-alarm rate of {e['within_se']} normal sigma (seeds - 1 degrees of "
                 f"freedom); passing settles only where a bias of {tolerance:g} % of the image "
                 f"mean would be detected with {power:.0%} power")
    claim = Claim(0, "unbiased", "", criterion)
    claim.fixed = (grade, (
        f"|mean error| / s.e. below {bands or '—'} at {len(clean)} of {len(checks)} points"
        f"{worst_text}{power_text}"), (
        f"bias ≤ {worst.score if worst else math.nan:.1f} s.e. ({len(clean)}/{len(checks)} "
        f"within t-band {bands or '—'}); detects ≥ "
        f"{weakest.detectable if weakest else math.nan:.2g} % of the mean, needs ≤ "
        f"{tolerance:g} %"))
    seeds = sorted({check.cell.seeds for check in checks})
    claim.subject = f"{len(checks)} points, {'/'.join(map(str, seeds)) or '—'} seeds"
    return claim


CHECKS = {"slope": _slope, "compare": _compare, "equal_time": _equal_time, "best": _best,
          "unbiased": _unbiased}


def claims(measurements: Measurements, expectations: list[JsonObject]) -> list[Claim]:
    """Each expectation's points and tests, not yet decided: a scene suite gathers every
    scene's claims before `grade` decides them as one family."""
    made = []
    for index, expectation in enumerate(expectations):
        claim = CHECKS[expectation["type"]](measurements, expectation)
        claim.index, claim.kind, claim.why = index, expectation["type"], expectation.get("why", "")
        made.append(claim)
    return made


def _seeds_text(tests: list[Test]) -> str:
    seeds = sorted({test.seeds for test in tests})
    paired = {isinstance(t.statistic, LogRatio) and t.statistic.paired for t in tests}
    kind = " paired" if paired == {True} else ""
    return f"{'/'.join(map(str, seeds))} seeds{kind}" if seeds else "—"


def grade(made: list[Claim], alpha: float) -> list[Outcome]:
    """Holm over every test of the claims at family-wise `alpha`, then each claim's grade."""
    tests = [test for claim in made for point in claim.points for test in point.tests]
    for test, level in zip(tests, holm_levels([t.statistic.p for t in tests], alpha), strict=True):
        test.level = level
    outcomes = []
    for claim in made:
        criterion = (f"{claim.criterion}; Holm over the study's {len(tests)} tests at "
                     f"family-wise error {alpha:.3g}") if claim.fixed is None else claim.criterion
        if claim.fixed is not None:
            grade_, detail, short = claim.fixed
            outcomes.append(Outcome(claim.index, claim.kind, grade_, detail, short, claim.why,
                                    criterion, claim.subject))
            continue
        own = [test for point in claim.points for test in point.tests]
        grades = [point.grade() for point in claim.points]
        undecided = [point for point in claim.points if point.grade() != HOLDS
                     and point.grade() != NOT]
        needed = max((test.seeds_needed() for point in undecided for test in point.tests
                      if test.side() not in (CLAIMED, CONTRARY)), default=math.nan)
        counts = {g: grades.count(g) for g in (HOLDS, NOT, NOT_SETTLED)}
        tally = ", ".join(f"{name} at {count}" for name, count in
                          (("holds", counts[HOLDS]), ("contrary", counts[NOT]),
                           ("not settled", counts[NOT_SETTLED])) if count)
        detail = (f"{claim.subject}, {_seeds_text(own)}: "
                  + "; ".join(point.text() for point in claim.points)
                  + f" — {tally or 'no points'} of {len(claim.points)}")
        estimates = [t.value() for t in own]
        bounds = [bound for t in own for bound in t.interval()]
        noun = "slope" if claim.kind == "slope" else "ratio"
        # The estimates' span and the span of their intervals: every interval lies inside it.
        within = f", intervals in [{min(bounds):.3g}, {max(bounds):.3g}]" if bounds else ""
        short = (f"{noun} {_span(estimates)}{within} ({counts[HOLDS]}/{len(claim.points)} "
                 f"hold, {counts[NOT_SETTLED]} not settled)")
        intervals: list[JsonObject] = []
        for point in claim.points:
            for i, test in enumerate(point.tests):
                low, high = test.interval()
                intervals.append({"where": point.where,
                                  "against": point.labels[i] if point.labels else "",
                                  "estimate": test.value(), "low": low, "high": high,
                                  "confidence": 1 - test.level, "seeds": test.seeds,
                                  "decision": test.side()})
        outcomes.append(Outcome(
            claim.index, claim.kind, _grade_of_points(grades), detail, short, claim.why,
            criterion, _seeds_text(own), intervals,
            sorted({cell for point in undecided for cell in point.cells}), needed))
    return outcomes


def family_alpha(config: JsonObject) -> float:
    """The study's family-wise error rate, split evenly over the looks at its seeds (a fixed
    number, set by the config before any result: Bonferroni over the looks keeps the rate
    whichever look the study stops at)."""
    confidence = float(config.get("confidence", DEFAULT_CONFIDENCE))
    return (1.0 - confidence) / len(seed_looks(config.get("seeds")))


def evaluate(measurements: Measurements, expectations: list[JsonObject],
             alpha: float = 1.0 - DEFAULT_CONFIDENCE) -> list[Outcome]:
    return grade(claims(measurements, expectations), alpha)


def study_verdict(outcomes: list[Outcome]) -> str:
    """holds when every expectation holds; does not hold when none holds even in part and one
    does not hold; not settled when the rest hold and some are not settled; else holds only in
    part."""
    if not outcomes:
        raise ValueError("no expectations: a verdict needs at least one")
    grades = {outcome.grade for outcome in outcomes}
    if grades == {HOLDS}:
        return HOLDS
    if grades <= {HOLDS, NOT_SETTLED}:
        return NOT_SETTLED
    if NOT in grades and not grades & {HOLDS, PART}:
        return NOT
    return PART
