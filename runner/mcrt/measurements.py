"""The one measurement model of a study (docs/studies.md, "How the numbers are computed"): its
per-seed results, aggregated per algorithm and sample count into means and standard errors
over seeds of every metric, render time, efficiency and the signed bias of the image level;
per algorithm and metric the convergence slope, fitted per seed and summarized over seeds; and
the RMSE-vs-time lines of equal-time comparisons. Verdicts (verdict.py) and every output
(report.py, plot.py, html_report.py, study_report.py) read this and nothing else. Render studies
fill it from the store (`study_measurements`); integration studies hand `aggregate` their own
per-seed results."""

import json
import math
import re
import sqlite3
import statistics
from collections import defaultdict
from collections.abc import Collection, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import exr
from .canonical import JsonObject, get_path
from .config import DEFAULT_RANKING_METRIC, METRICS
from .references import noise_corrected_mse
from .store import Store

DEFAULT_METRIC = "rmse"
# A metric's form with the reference's noise removed, used for fits when the study has it.
NOISE_CORRECTED = {"rmse": "corrected_rmse", "rmse_masked": "corrected_rmse_masked"}
# The reference's noise is "well below" a measured MSE when it is under this fraction of it
# (a config's `reference.max_noise_fraction` overrides it).
REFERENCE_NOISE_FRACTION = 0.05
# Equal-time comparisons read each algorithm's fitted line at this many log-spaced times: the
# two ends of the common range and its middle (each is a test of the verdict's family).
EQUAL_TIME_POINTS = 3
# Bootstrap resamples of a cost's timings, for the spread of its fastest repeat.
COST_BOOTSTRAP = 2000


@dataclass(frozen=True)
class Reference:
    path: str
    noise_variance: float   # v: the reference's own per-pixel variance (from its chunks)
    pixels: int
    image_mean: float       # the reference's mean over pixels and channels (NaN: unreadable)
    noise_variance_masked: float | None = None   # v over the pixels the emitter mask keeps

    @property
    def level_variance(self) -> float:
        """The variance of the reference's mean level, about v / pixels (pixels independent;
        the three channels of a pixel counted as one, the conservative choice since they are
        correlated)."""
        return self.noise_variance / self.pixels


@dataclass
class SeedResult:
    """One job: one algorithm at one spp (N points for integrals) and one seed."""
    algorithm: str
    axes: dict[str, str]    # the algorithm label's parts: key path -> value text
    spp: int
    seed: int
    metrics: dict[str, float]
    render_s: float         # one job's time (renderer's render_s; per estimate for integrals)
    mean_error: float = math.nan     # render − reference, mean over pixels and channels
    reference: Reference | None = None


@dataclass
class Estimate:
    mean: float
    standard_error: float   # of the mean, over seeds; NaN with one seed


@dataclass
class Bias:
    mean_error: float
    standard_error: float   # the seeds' spread and the reference's own level noise together
    image_mean: float

    @property
    def percent_of_image(self) -> float:
        return 100.0 * self.mean_error / self.image_mean if self.image_mean > 0 else math.nan


@dataclass
class Cost:
    """An algorithm's cost job timed repeatedly, interleaved with the others' (cost.py)."""
    algorithm: str
    spp: int
    repeats: int
    median_s: float         # of the renderer's render_s
    low_s: float            # the fastest repeat: the cost, what equal time uses
    high_s: float
    cpu: int
    timings: tuple[float, ...] = ()   # every repeat's render_s

    def log_variance(self) -> float:
        """The variance of log(fastest repeat), by a fixed-seed bootstrap over the repeats:
        the cost's share of an equal-time or efficiency ratio's error."""
        if len(self.timings) < 2:
            return 0.0
        rng = np.random.default_rng(0)
        draws = rng.choice(np.array(self.timings), size=(COST_BOOTSTRAP, len(self.timings)))
        return float(np.var(np.log(draws.min(axis=1))))

    def at(self, spp: int) -> float:
        """A job's cost at another spp: render_s (no scene load or BVH build) grows in
        proportion to the samples. From the fastest repeat, since other processes and a slower
        machine state only ever add time: on this shared machine the speed changes by up to
        1.4x within one round of interleaving, so medians can take one algorithm's timing from
        a fast spell and another's from a slow one (docs/config.md, "Cost")."""
        return self.low_s * spp / self.spp


@dataclass
class Cell:
    """One algorithm at one spp, over its seeds."""
    algorithm: str
    axes: dict[str, str]
    spp: int
    seeds: int
    metrics: dict[str, Estimate]
    render_s: float
    efficiency: float       # 1 / (mean squared ranking metric x time), Veach's efficiency
    bias: Bias | None       # None without per-seed mean errors
    time_s: float = math.nan   # what equal time means: the measured cost, else render_s

    def __post_init__(self) -> None:
        if math.isnan(self.time_s):
            self.time_s = self.render_s

    def value(self, metric: str) -> float:
        """A metric's mean over seeds, or render_s / efficiency, by name."""
        if metric in self.metrics:
            return self.metrics[metric].mean
        return {"render_s": self.render_s, "efficiency": self.efficiency}[metric]


@dataclass
class Slope:
    """log metric = a + slope log spp, fitted per seed; mean and standard error over seeds."""
    algorithm: str
    metric: str
    slope: float
    standard_error: float   # NaN with one seed
    seeds: int
    spp_range: tuple[int, int]


@dataclass
class Line:
    """log y = intercept + slope log x, least squares over an algorithm's cells."""
    slope: float
    intercept: float
    x_range: tuple[float, float]

    def at(self, x: float) -> float:
        return math.exp(self.intercept + self.slope * math.log(x))


@dataclass
class Measurements:
    study: str
    claim: str
    metric: str                               # the one ranking and expectations use
    axis_keys: list[str]                      # the parts of the algorithm labels, in order
    seed_results: list[SeedResult]
    cells: list[Cell]
    slopes: dict[tuple[str, str], Slope]      # (algorithm, metric) ->
    time_lines: dict[tuple[str, str], Line]   # (algorithm, metric) -> metric vs cell.time_s
    status_counts: dict[str, int] = field(default_factory=dict)
    failures: list[JsonObject] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    costs: dict[str, Cost] = field(default_factory=dict)   # algorithm -> its measured cost

    @property
    def algorithms(self) -> list[str]:
        return sorted({cell.algorithm for cell in self.cells})

    @property
    def metric_names(self) -> list[str]:
        """The metrics present, in METRICS order."""
        present = {name for cell in self.cells for name in cell.metrics}
        return [name for name in METRICS if name in present]

    @property
    def fit_metric(self) -> str:
        """The ranking metric's noise-corrected form when measured: what slopes and equal-time
        lines of the verdict are fitted on."""
        corrected = NOISE_CORRECTED.get(self.metric)
        return corrected if corrected in self.metric_names else self.metric

    def series(self, algorithm: str) -> list[Cell]:
        return sorted((c for c in self.cells if c.algorithm == algorithm), key=lambda c: c.spp)

    def time_line_of(self, algorithm: str, metric: str, spp_filter: Collection[int] | None
                     ) -> "Line | None":
        """The fitted metric-vs-time line, or one refitted over the listed spp only."""
        if spp_filter is None:
            return self.time_lines.get((algorithm, metric))
        return time_line([c for c in self.series(algorithm) if c.spp in spp_filter], metric)

    def restricted(self, algorithms: list[str], study: str, claim: str) -> "Measurements":
        """The same measurements for some algorithms only (one integrand of an integration
        study), under another name."""
        keep = set(algorithms)
        return Measurements(
            study, claim, self.metric, self.axis_keys,
            [r for r in self.seed_results if r.algorithm in keep],
            [c for c in self.cells if c.algorithm in keep],
            {k: v for k, v in self.slopes.items() if k[0] in keep},
            {k: v for k, v in self.time_lines.items() if k[0] in keep},
            costs={k: v for k, v in self.costs.items() if k in keep})


def ranking_metric(config: JsonObject) -> str:
    """The metric a study ranks and judges by: the config's `metric`, else the default."""
    return config.get("metric") or DEFAULT_RANKING_METRIC


def standard_error(values: Sequence[float]) -> float:
    """The standard error of the mean of `values` (NaN for fewer than two)."""
    if len(values) < 2:
        return math.nan
    return float(np.std(values, ddof=1)) / math.sqrt(len(values))


def log_log_fit(xs: Sequence[float], ys: Sequence[float]) -> tuple[float, float] | None:
    """(slope, intercept) of least squares log y on log x over the positive pairs; None below
    two distinct x."""
    pairs = [(x, y) for x, y in zip(xs, ys, strict=True) if x > 0 and y > 0]
    if len({x for x, _ in pairs}) < 2:
        return None
    x, y = np.log(np.array(pairs, dtype=float)).T
    # Least squares in closed form: scipy's linregress gives the same line, at 50x the cost
    # (the grader's simulated studies fit hundreds of thousands of lines).
    dx = x - x.mean()
    slope = float(np.dot(dx, y - y.mean()) / np.dot(dx, dx))
    return slope, float(y.mean() - slope * x.mean())


def _bias(members: list[SeedResult]) -> Bias | None:
    """Mean of the seeds' level errors, and its standard error: the spread over seeds plus the
    reference's own level noise, which every job shares (each is compared with the same
    reference), so it does not average out over seeds."""
    errors = [r.mean_error for r in members if math.isfinite(r.mean_error)]
    reference = members[0].reference
    if len(errors) < 2 or reference is None:
        return None
    seed_variance = float(np.var(errors, ddof=1)) / len(errors)
    return Bias(statistics.fmean(errors), math.sqrt(seed_variance + reference.level_variance),
                reference.image_mean)


def _cell(members: list[SeedResult], metric: str, cost: Cost | None) -> Cell:
    first = members[0]
    names = [name for name in METRICS if all(
        r.metrics.get(name) is not None for r in members)]
    metrics = {}
    for name in names:
        values = [r.metrics[name] for r in members]
        metrics[name] = Estimate(statistics.fmean(values), standard_error(values))
    render_s = statistics.fmean(r.render_s for r in members)
    time_s = cost.at(first.spp) if cost else render_s
    squared = statistics.fmean(r.metrics[metric] ** 2 for r in members) if metric in metrics \
        else math.nan
    if not (squared >= 0 and time_s > 0):   # the metric was not measured, or no time
        efficiency = math.nan
    else:
        efficiency = 1.0 / (squared * time_s) if squared > 0 else math.inf
    return Cell(first.algorithm, first.axes, first.spp, len(members), metrics, render_s,
                efficiency, _bias(members), time_s)


def _per_seed_slopes(results: list[SeedResult], metric: str,
                     slope_range: tuple[int, int] | None) -> Slope | None:
    """One fit per seed over its spp (a seed's samples are nested across spp, so its errors at
    different spp are correlated; seeds are independent of each other), summarized by the mean
    and standard error over seeds."""
    low, high = slope_range or (0, math.inf)
    by_seed = defaultdict(list)
    for r in results:
        if low <= r.spp <= high and r.metrics.get(metric) is not None:
            by_seed[r.seed].append(r)
    slopes: list[float] = []
    spps: set[int] = set()
    for members in by_seed.values():
        fit = log_log_fit([r.spp for r in members], [r.metrics[metric] for r in members])
        if fit:
            slopes.append(fit[0])
            spps.update(r.spp for r in members)
    if not slopes:
        return None
    return Slope(results[0].algorithm, metric, statistics.fmean(slopes), standard_error(slopes),
                 len(slopes), (min(spps), max(spps)))


def time_line(cells: list[Cell], metric: str) -> Line | None:
    """The metric's mean over seeds against each cell's time (its measured cost, else its mean
    render time), fitted in log-log over cells."""
    cells = [c for c in cells if metric in c.metrics]
    fit = log_log_fit([c.time_s for c in cells], [c.metrics[metric].mean for c in cells])
    if fit is None:
        return None
    times = [c.time_s for c in cells]
    return Line(fit[0], fit[1], (min(times), max(times)))


def aggregate(study: str, claim: str, seed_results: list[SeedResult], metric: str = DEFAULT_METRIC,
              slope_range: tuple[int, int] | None = None, axis_keys: list[str] | None = None,
              costs: dict[str, Cost] | None = None) -> Measurements:
    """Per-seed results -> the study's cells, slopes and time lines; with `costs`, equal time
    is read off the measured costs instead of the renders' own times."""
    costs = costs or {}
    groups = defaultdict(list)
    for result in seed_results:
        groups[(result.algorithm, result.spp)].append(result)
    cells = [_cell(members, metric, costs.get(algorithm))
             for (algorithm, _), members in sorted(groups.items())]
    measurements = Measurements(study, claim, metric, axis_keys or [], seed_results, cells, {},
                                {}, costs=costs)
    for algorithm in measurements.algorithms:
        mine = [r for r in seed_results if r.algorithm == algorithm]
        for name in measurements.metric_names:
            slope = _per_seed_slopes(mine, name, slope_range)
            line = time_line(measurements.series(algorithm), name)
            if slope:
                measurements.slopes[(algorithm, name)] = slope
            if line:
                measurements.time_lines[(algorithm, name)] = line
    return measurements


def seed_values(m: Measurements, algorithm: str, spp: int, metric: str) -> dict[int, float]:
    """seed -> one algorithm's metric at one spp; render_s is the job's time, efficiency
    1 / (ranking metric² x the cell's time), the per-seed form of the cell's efficiency."""
    cell = next((c for c in m.cells if c.algorithm == algorithm and c.spp == spp), None)
    values = {}
    for r in m.seed_results:
        if r.algorithm != algorithm or r.spp != spp:
            continue
        if metric == "render_s":
            values[r.seed] = r.render_s
        elif metric == "efficiency":
            error = r.metrics.get(m.metric)
            if error is not None and error > 0 and cell is not None and cell.time_s > 0:
                values[r.seed] = 1.0 / (error * error * cell.time_s)
        elif r.metrics.get(metric) is not None:
            values[r.seed] = r.metrics[metric]
    return values


def seed_logs_at_times(m: Measurements, algorithm: str, metric: str, times: Sequence[float],
                       spp_filter: Collection[int] | None) -> dict[int, list[float]]:
    """seed -> log of the metric at each time, from that seed's own line (log metric on log of
    the cells' times, over its spp): a seed's errors are nested across spp, the seeds are
    independent, so the spread of these logs over seeds is an honest error of the line's."""
    time_of = {c.spp: c.time_s for c in m.series(algorithm)}
    by_seed = defaultdict(list)
    for r in m.seed_results:
        if (r.algorithm == algorithm and r.metrics.get(metric) is not None and r.spp in time_of
                and (spp_filter is None or r.spp in spp_filter)):
            by_seed[r.seed].append((time_of[r.spp], r.metrics[metric]))
    logs = {}
    for seed, pairs in by_seed.items():
        fit = log_log_fit([t for t, _ in pairs], [y for _, y in pairs])
        if fit:
            logs[seed] = [fit[1] + fit[0] * math.log(t) for t in times]
    return logs


def log_time_variance(m: Measurements, algorithm: str) -> float:
    """The variance of the log of an algorithm's time, which every seed shares: its measured
    cost's (bootstrap of the fastest repeat), else the mean over its cells of the squared
    relative standard error of their render times."""
    cost = m.costs.get(algorithm)
    if cost is not None:
        return cost.log_variance()
    relative = []
    for cell in m.series(algorithm):
        times = [r.render_s for r in m.seed_results
                 if r.algorithm == algorithm and r.spp == cell.spp]
        if len(times) > 1 and statistics.fmean(times) > 0:
            relative.append(float(np.var(times, ddof=1)) / len(times)
                            / statistics.fmean(times) ** 2)
    return statistics.fmean(relative) if relative else 0.0


def common_times(lines: list[Line]) -> tuple[list[float], bool]:
    """Log-spaced times inside every line's measured time range; when the ranges do not
    overlap, across their union instead (then the comparison extrapolates: flagged True)."""
    low, high = max(line.x_range[0] for line in lines), min(line.x_range[1] for line in lines)
    extrapolated = low >= high
    if extrapolated:
        low, high = min(line.x_range[0] for line in lines), max(line.x_range[1] for line in lines)
    step = (math.log(high) - math.log(low)) / (EQUAL_TIME_POINTS - 1)
    return [math.exp(math.log(low) + i * step) for i in range(EQUAL_TIME_POINTS)], extrapolated


def label_keys(label: str) -> list[str]:
    """The key paths of an algorithm label built by jobs.algorithm_label ("sampler=sobol(
    randomize=owen) integrator.nee=true" -> sampler, integrator.nee): a key starts the label or
    follows a space; a value's own "k=v" follows "(" or ","."""
    return re.findall(r"(?:^| )([\w.\[\]-]+)=", label)


def scene_label(job: JsonObject) -> str:
    """A scene's name in reports: its file's stem (config.check_scenes keeps them distinct)."""
    return Path(job["scene"]).stem


def _axis_values(keys: list[str], job: JsonObject, variant: str | None) -> dict[str, str]:
    """The values of the label's keys, read from the stored job as jobs.algorithm_label does."""
    from .jobs import describe_value  # here: jobs imports config, which imports this module

    return {key: (variant or "") if key == "variant" else scene_label(job) if key == "scene"
            else describe_value(get_path(job, key, "default")) for key in keys}


def _references(rows: Iterable[sqlite3.Row]) -> dict[str, Reference]:
    references: dict[str, Reference] = {}
    for row in rows:
        path = row["reference_path"]
        if path in references:
            continue
        try:
            image_mean = float(np.mean(exr.read_rgb(path)))
        except (OSError, ValueError):
            image_mean = math.nan   # a missing reference file: the bias cannot be scaled
        references[path] = Reference(path, row["reference_noise_variance"] or 0.0,
                                     row["pixels"], image_mean,
                                     row["reference_noise_variance_masked"])
    return references


def noise_fractions(results: list[SeedResult], metric: str) -> dict[Reference, tuple[float, float]]:
    """reference -> (its own noise on the ranking metric, the smallest MSE of that metric
    measured against it): the masked noise for a masked metric, the whole image's else."""
    base = metric.removeprefix("corrected_")
    smallest: dict[Reference, float] = {}
    for r in results:
        if r.reference is not None and r.metrics.get(base) is not None:
            smallest[r.reference] = min(smallest.get(r.reference, math.inf), r.metrics[base] ** 2)
    found = {}
    for reference, mse in smallest.items():
        noise = (reference.noise_variance_masked if base.endswith("_masked")
                 else reference.noise_variance)
        if noise is not None:
            found[reference] = (noise, mse)
    return found


def _noise_warnings(results: list[SeedResult], metric: str, fraction: float) -> list[str]:
    warnings = []
    found = noise_fractions(results, metric)
    for reference in sorted(found, key=lambda reference: reference.path):
        noise, mse = found[reference]
        if noise > fraction * mse:
            warnings.append(f"reference {reference.path}: its own variance on "
                            f"{metric.removeprefix('corrected_')} {noise:.3g} is "
                            f"{noise / mse:.1%} of the smallest MSE measured against it "
                            f"({mse:.3g}), above the {fraction:.0%} allowed; raise "
                            f"reference.spp")
    return warnings


def _seed_result(row: sqlite3.Row, algorithm: str, keys: list[str], reference: Reference
                 ) -> SeedResult:
    metrics = {name: row[name] for name in METRICS
               if name in row.keys() and row[name] is not None}
    # The one noise correction (references.noise_corrected_mse), on the whole image and on the
    # pixels the emitter mask keeps, each with the reference's noise over the same pixels.
    for name, noise in (("rmse", "reference_noise_variance"),
                        ("rmse_masked", "reference_noise_variance_masked")):
        corrected = None if row[name] is None else noise_corrected_mse(row[name] ** 2, row[noise])
        if corrected is not None:
            metrics[NOISE_CORRECTED[name]] = math.sqrt(max(corrected, 0.0))
    mean_error = row["mean_error"]
    job = json.loads(row["job_json"])
    return SeedResult(algorithm, _axis_values(keys, job, row["variant"]),
                      row["spp"], row["seed"], metrics, row["render_s"],
                      math.nan if mean_error is None else mean_error, reference)


def _costs(rows: Iterable[sqlite3.Row], scene: str | None, qualified: bool) -> dict[str, Cost]:
    """The stored cost timings of one scene (or, qualified, of all) -> a Cost per algorithm."""
    timings = defaultdict(list)
    for row in rows:
        if scene is None or row["scene"] == scene:
            label = f"scene={row['scene']} {row['algorithm']}" if qualified else row["algorithm"]
            timings[label].append(row)
    return {label: Cost(label, group[0]["spp"], len(group),
                        statistics.median(r["render_s"] for r in group),
                        min(r["render_s"] for r in group), max(r["render_s"] for r in group),
                        group[0]["cpu"], tuple(r["render_s"] for r in group))
            for label, group in timings.items()}


def study_scenes(store: Store, study: str) -> list[str]:
    """The scenes of a study's finished jobs, by file stem."""
    return sorted({scene_label(json.loads(row["job_json"]))
                   for row in store.study_result_rows(study)})


def study_measurements(store: Store, study: str, scene: str | None = None) -> Measurements:
    """A render study's measurements from the store's rows of its finished jobs: of one scene,
    or of all; a suite's whole-study view labels each algorithm with its scene too
    ("scene=cornell-box sampler=..."), so no two scenes' results are averaged together."""
    config = store.study_config(study)
    rows = [row for row in store.study_result_rows(study) if row["rmse"] is not None]
    scenes = {scene_label(json.loads(row["job_json"])) for row in rows}
    if scene is not None:
        rows = [row for row in rows if scene_label(json.loads(row["job_json"])) == scene]
    qualified = scene is None and len(scenes) > 1
    labels = [(f"scene={scene_label(json.loads(row['job_json']))} " if qualified else "")
              + row["algorithm"] for row in rows]
    keys = label_keys(labels[0]) if rows else []
    references = _references(rows)
    results = [_seed_result(row, label, keys, references[row["reference_path"]])
               for row, label in zip(rows, labels, strict=True)]
    slope_range = config.get("slope_range")
    measurements = aggregate(study, config["claim"], results, ranking_metric(config),
                             tuple(slope_range) if slope_range else None, keys,
                             _costs(store.study_cost_rows(study), scene, qualified))
    measurements.status_counts = store.study_status_counts(study)
    measurements.failures = [dict(row) for row in store.study_failures(study)]
    measurements.warnings = _noise_warnings(
        results, measurements.metric,
        (config.get("reference") or {}).get("max_noise_fraction", REFERENCE_NOISE_FRACTION))
    return measurements
