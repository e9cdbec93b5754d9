"""A study's verdict, computed from its measurements: each expectation in the config's
`expectations` list (docs/studies.md) is checked against the numbers and graded `holds`,
`holds only in part`, `does not hold here` or (a bias check too weak to have seen the bias the
config forbids) `not settled`, with a sentence giving the numbers it rests on.

An expectation that compares at several points (every spp, every common time, every algorithm)
holds when all of them pass, does not hold when none does, and holds in part otherwise. A slope
holds inside its interval, holds in part when the interval is within two standard errors of it.
The study holds when every expectation holds, does not hold when none holds even in part.
"""

import fnmatch
import math
from collections.abc import Collection
from dataclasses import dataclass

import numpy as np
from scipy import optimize, stats

from .canonical import JsonObject
from .config import EXPECTATION_METRICS
from .measurements import Bias, Cell, Line, Measurements, common_times, time_line

HOLDS, PART, NOT = "holds", "holds only in part", "does not hold here"
NOT_SETTLED = "not settled"   # passed, but too weak to have seen what the config forbids
SLOPE_TOLERANCE_SE = 2.0
# Defaults of an `unbiased` expectation: the largest bias the claim tolerates, in % of the
# image mean, and the power the check must have to detect it (docs/studies.md).
DEFAULT_MAX_BIAS_PERCENT = 0.5
DEFAULT_POWER = 0.8
# metric -> whether larger is better (for "best"): efficiency alone is.
LARGER_IS_BETTER = {metric: metric == "efficiency" for metric in EXPECTATION_METRICS}



@dataclass
class Outcome:
    index: int
    kind: str
    grade: str
    detail: str      # the numbers behind the grade
    short: str       # the key number alone, for the one-line index
    why: str         # what the expectation tests, from the config


def _grade_fraction(passed: int, total: int) -> str:
    return HOLDS if total and passed == total else NOT if passed == 0 else PART


def _cells_by_spp(measurements: Measurements, algorithm: str, spp_filter: Collection[int] | None
                  ) -> dict[int, Cell]:
    return {c.spp: c for c in measurements.series(algorithm)
            if spp_filter is None or c.spp in spp_filter}


def _fit_metric(measurements: Measurements, e: JsonObject) -> str:
    """What a slope or equal-time expectation is fitted on: its own `metric`, else the study's
    (in its noise-corrected form when measured)."""
    return e.get("metric") or measurements.fit_metric


# Each check returns (grade, detail, short).
def _slope(measurements: Measurements, e: JsonObject) -> tuple[str, str, str]:
    metric = _fit_metric(measurements, e)
    fitted = measurements.slopes.get((e["algorithm"], metric))
    if fitted is None:
        if not any(metric in cell.metrics for cell in measurements.series(e["algorithm"])):
            # The one way a measured study lacks a metric: a mask that leaves no pixel.
            why = " (every pixel of the reference sees an emitter)" if "masked" in metric else ""
            return NOT, f"{e['algorithm']}: no result has {metric}{why}, no slope", "—"
        return NOT, f"{e['algorithm']}: fewer than two sample counts measured, no slope", "—"
    low, high = e["within"]
    error = fitted.standard_error if math.isfinite(fitted.standard_error) else 0.0
    distance = max(low - fitted.slope, fitted.slope - high, 0.0)
    grade = HOLDS if distance == 0 else PART if distance <= SLOPE_TOLERANCE_SE * error else NOT
    return grade, (f"{e['algorithm']}: slope of {metric} {fitted.slope:.3f} ± {error:.3f} "
                   f"(mean ± s.e. over {fitted.seeds} per-seed fits, N "
                   f"{fitted.spp_range[0]}..{fitted.spp_range[1]}), expected in [{low}, {high}]"
                   ), f"slope {fitted.slope:.2f} ± {error:.2f}"


def _passes(value: float, other: float, direction: str) -> bool:
    return value < other if direction == "lower" else value > other


def _span(values: list[float]) -> str:
    return f"{min(values):.2g}..{max(values):.2g}" if values else "—"


def _compare(measurements: Measurements, e: JsonObject) -> tuple[str, str, str]:
    mine = _cells_by_spp(measurements, e["algorithm"], e.get("spp"))
    theirs = _cells_by_spp(measurements, e["than"], e.get("spp"))
    metric = e.get("metric") or measurements.metric
    shared = sorted(spp for spp in set(mine) & set(theirs)
                    if _has(mine[spp], metric) and _has(theirs[spp], metric))
    passed = [spp for spp in shared if _passes(mine[spp].value(metric),
                                               theirs[spp].value(metric), e["is"])]
    ratios = {spp: mine[spp].value(metric) / theirs[spp].value(metric)
              for spp in shared if theirs[spp].value(metric)}
    listing = ", ".join(f"{spp}: {ratio:.3g}" for spp, ratio in ratios.items())
    return _grade_fraction(len(passed), len(shared)), (
        f"{metric} of {e['algorithm']} {e['is']} than {e['than']} at {len(passed)} of "
        f"{len(shared)} spp; ratio by spp {{{listing}}}"), (
        f"{metric} ratio {_span(list(ratios.values()))} ({len(passed)}/{len(shared)} {e['is']})")


def _has(cell: Cell, metric: str) -> bool:
    return metric in cell.metrics or metric in ("render_s", "efficiency")


def _time_line(measurements: Measurements, algorithm: str, metric: str,
               spp_filter: Collection[int] | None) -> Line | None:
    """The study's fitted metric-vs-time line, or one refitted over the listed spp only."""
    if spp_filter is None:
        return measurements.time_lines.get((algorithm, metric))
    return time_line(list(_cells_by_spp(measurements, algorithm, spp_filter).values()), metric)


def _equal_time(measurements: Measurements, e: JsonObject) -> tuple[str, str, str]:
    metric = _fit_metric(measurements, e)
    lines = [_time_line(measurements, e[key], metric, e.get("spp")) for key in ("algorithm",
                                                                               "than")]
    fitted = [line for line in lines if line is not None]
    if len(fitted) < len(lines):
        return NOT, "an algorithm has fewer than two measured times", "—"
    times, extrapolated = common_times(fitted)
    ratios = [fitted[0].at(t) / fitted[1].at(t) for t in times]
    passed = sum(_passes(r, 1.0, e["is"]) for r in ratios)
    return _grade_fraction(passed, len(times)), (
        f"fitted {metric} of {e['algorithm']} / {e['than']} at {len(times)} common times "
        f"{times[0]:.3g}..{times[-1]:.3g} s: " + ", ".join(f"{r:.3g}" for r in ratios)
        + f"; {e['is']} at {passed} of {len(times)}"
        + (" (time ranges do not overlap: extrapolated)" if extrapolated else "")), (
        f"equal-time {metric} ratio {_span(ratios)} ({passed}/{len(times)} {e['is']})")


def _lowest_at(lines: dict[str, Line], time_s: float) -> str:
    """The algorithm whose fitted line is lowest at `time_s`."""
    return min(lines, key=lambda algorithm: lines[algorithm].at(time_s))


def _best(measurements: Measurements, e: JsonObject) -> tuple[str, str, str]:
    among = e.get("among") or measurements.algorithms
    named = e.get("metric") or measurements.metric
    if named == "equal_time_rmse":
        metric = measurements.fit_metric
        lines = {a: measurements.time_lines[(a, metric)] for a in among
                 if (a, metric) in measurements.time_lines}
        times, extrapolated = common_times(list(lines.values()))
        winners = [_lowest_at(lines, t) for t in times]
        where = [f"{t:.3g} s" for t in times]
        note = " (time ranges do not overlap: extrapolated)" if extrapolated else ""
    else:
        by_spp = {a: _cells_by_spp(measurements, a, e.get("spp")) for a in among}
        shared = sorted(set.intersection(*(set(cells) for cells in by_spp.values())))
        pick = max if LARGER_IS_BETTER[named] else min
        winners = [pick(among, key=lambda a, s=s: by_spp[a][s].value(named))
                   for s in shared]
        where, note = [f"{s} spp" for s in shared], ""
    passed = sum(winner == e["algorithm"] for winner in winners)
    listing = "; ".join(f"{w}: {winner}" for w, winner in zip(where, winners, strict=True))
    return _grade_fraction(passed, len(winners)), (
        f"best {named} is {e['algorithm']} at {passed} of {len(winners)} points; "
        f"winners: {listing}{note}"), f"best at {passed}/{len(winners)}" + (
        "" if passed == len(winners) else
        f" (else {', '.join(sorted(set(winners) - {e['algorithm']}))})")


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


def _unbiased(measurements: Measurements, e: JsonObject) -> tuple[str, str, str]:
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
    grade = _grade_fraction(len(clean), len(checks))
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
    return grade, (
        f"|mean error| / s.e. below {bands or '—'} (Student's t with seeds - 1 degrees of "
        f"freedom at the two-sided probability of {e['within_se']} normal sigma) at "
        f"{len(clean)} of {len(checks)} points{worst_text}{power_text}"), (
        f"bias ≤ {worst.score if worst else math.nan:.1f} s.e. ({len(clean)}/{len(checks)} "
        f"within t-band {bands or '—'}); detects ≥ "
        f"{weakest.detectable if weakest else math.nan:.2g} % of the mean, needs ≤ "
        f"{tolerance:g} %")


CHECKS = {"slope": _slope, "compare": _compare, "equal_time": _equal_time, "best": _best,
          "unbiased": _unbiased}


def evaluate(measurements: Measurements, expectations: list[JsonObject]) -> list[Outcome]:
    outcomes = []
    for index, expectation in enumerate(expectations):
        grade, detail, short = CHECKS[expectation["type"]](measurements, expectation)
        outcomes.append(Outcome(index, expectation["type"], grade, detail, short,
                                expectation.get("why", "")))
    return outcomes


def study_verdict(outcomes: list[Outcome]) -> str:
    """holds when every expectation holds; not settled when the rest hold and some are not
    settled; does not hold when none holds even in part; else holds only in part."""
    if not outcomes:
        raise ValueError("no expectations: a verdict needs at least one")
    grades = {outcome.grade for outcome in outcomes}
    if grades == {HOLDS}:
        return HOLDS
    if grades <= {HOLDS, NOT_SETTLED}:
        return NOT_SETTLED
    return NOT if grades == {NOT} else PART
