"""The study report: its measurements (measurements.py) and verdict (verdict.py) as tables, and
those tables as Markdown, CSV and JSON. The study page (html_report.py) and the write-up
(study_report.py) show the same tables, so every output says the same numbers."""

import csv
import io
import json
import math
from dataclasses import asdict, dataclass, field

from .canonical import Json, JsonObject
from .measurements import Measurements, common_times, study_measurements, study_scenes
from .output_escaping import csv_cell, markdown_cell, markdown_text
from .store import Store
from .study_design import StudyDesign, study_design
from .suites import SuiteRow, baseline_algorithms, suite_ranking
from .verdict import (
    DEFAULT_POWER,
    Claim,
    Outcome,
    check_bias,
    claims,
    family_alpha,
    grade,
    study_verdict,
)

# The bias table without an `unbiased` expectation to take them from (4 sigma, 80 % power).
DEFAULT_BIAS_SIGMAS = 4.0


@dataclass
class Column:
    heading: str            # for people: Markdown and the page
    key: str                # for programs: CSV and JSON
    digits: int | None = 4  # significant digits of a float; None: as it is


# A table cell before it is shown: None (and NaN) for a missing number.
TableValue = str | int | float | None


@dataclass
class Table:
    id: str
    title: str
    note: str               # how the numbers are computed, one or two sentences
    columns: list[Column]
    rows: list[list[TableValue]]


@dataclass
class Report:
    measurements: Measurements
    expectations: list[JsonObject] = field(default_factory=list)
    outcomes: list[Outcome] = field(default_factory=list)
    verdict: str | None = None   # None: the config has no expectations
    # A scene suite: each scene's own report, and the ranking over scenes against the baseline.
    scenes: dict[str, "Report"] = field(default_factory=dict)
    baseline: str | None = None
    ranking: list[SuiteRow] = field(default_factory=list)
    # Its registration, looks and reference sizes (study_design.py); None: not from a store.
    design: StudyDesign | None = None

    @property
    def study(self) -> str:
        return self.measurements.study


def judged(measurements: Measurements, expectations: list[JsonObject] | None,
           alpha: float) -> Report:
    """The measurements with their verdict at family-wise error `alpha`, when the config has
    expectations."""
    if not expectations:
        return Report(measurements)
    outcomes = grade(claims(measurements, expectations), alpha)
    return Report(measurements, expectations, outcomes, study_verdict(outcomes))


def build_report(store: Store, study: str) -> Report:
    config = store.study_config(study)
    scenes = study_scenes(store, study)
    alpha = family_alpha(config)
    if len(scenes) < 2:
        report = judged(study_measurements(store, study), config.get("expectations"), alpha)
    else:
        report = _suite_report(store, study, config, scenes, alpha)
    report.design = study_design(store, study, config, alpha)
    return report


def _suite_report(store: Store, study: str, config: JsonObject, scenes: list[str],
                  alpha: float) -> Report:
    """Each expectation is judged on each scene (or on the one its `scene` names); one that
    names scene-qualified algorithms ("scene=cornell-box sampler=...") compares across scenes,
    on the whole study's measurements. Every test is one family: the study's verdict is over
    all those outcomes."""
    expectations = config.get("expectations") or []
    across = [(index, e) for index, e in enumerate(expectations) if across_scenes(e)]
    whole = study_measurements(store, study)
    made_across = claims(whole, [e for _, e in across])
    for claim, (index, _) in zip(made_across, across, strict=True):
        claim.index = index
    per_scene, made_by_scene = {}, {}
    for scene in scenes:
        chosen = [(index, e) for index, e in enumerate(expectations)
                  if not across_scenes(e) and e.get("scene", scene) == scene]
        measurements = study_measurements(store, study, scene)
        made: list[Claim] = claims(measurements, [e for _, e in chosen])
        for claim, (index, _) in zip(made, chosen, strict=True):
            claim.index = index
            claim.why = f"{scene}: {claim.why or claim.kind}"
        per_scene[scene] = Report(measurements, [e for _, e in chosen])
        made_by_scene[scene] = made
    outcomes = grade([claim for made in made_by_scene.values() for claim in made]
                     + made_across, alpha)
    start = 0
    for scene, made in made_by_scene.items():
        sub = per_scene[scene]
        sub.outcomes = outcomes[start:start + len(made)]
        sub.verdict = study_verdict(sub.outcomes) if sub.outcomes else None
        start += len(made)
    rows = store.study_result_rows(study)
    found = baseline_algorithms(config["baseline"], [
        (json.loads(row["job_json"]), row["variant"], row["algorithm"]) for row in rows])
    baseline = found[0] if len(found) == 1 else None
    ranking = suite_ranking({s: r.measurements for s, r in per_scene.items()}, baseline) \
        if baseline else []
    return Report(whole, expectations, outcomes,
                  study_verdict(outcomes) if outcomes else None, per_scene, baseline, ranking)


def across_scenes(expectation: JsonObject) -> bool:
    """Whether an expectation of a scene suite names scene-qualified algorithms."""
    return str(expectation.get("algorithm", "")).startswith("scene=")


def comparison_table(m: Measurements, axes: bool = False) -> Table:
    """One row per algorithm and spp; with `axes`, one column per part of the label too."""
    columns = [Column("algorithm", "algorithm")]
    columns += [Column(key, key) for key in m.axis_keys] if axes else []
    columns += [Column("spp", "spp"), Column("seeds", "seeds")]
    for name in m.metric_names:
        columns += [Column(name, f"{name}_mean"), Column("± s.e.", f"{name}_standard_error", 2)]
    columns += [Column("render s", "render_s", 3)]
    columns += [Column("cost s", "cost_s", 3)] if m.costs else []
    columns += [Column(f"efficiency 1/({m.metric}²·s)", "efficiency", 3)]
    rows: list[list[TableValue]] = []
    for cell in m.cells:
        row: list[TableValue] = [cell.algorithm]
        row += [cell.axes.get(key, "") for key in m.axis_keys] if axes else []
        row += [cell.spp, cell.seeds]
        for name in m.metric_names:
            estimate = cell.metrics.get(name)
            row += [estimate.mean, estimate.standard_error] if estimate else [None, None]
        rows.append(row + [cell.render_s] + ([cell.time_s] if m.costs else [])
                    + [cell.efficiency])
    cost = " Cost: the fastest of the algorithm's interleaved, pinned timings (Cost table), " \
        "scaled to the spp; efficiency uses it." if m.costs else ""
    return Table("comparison", "Comparison", "Means over seeds, ± their standard error; "
                 f"ranked and judged by {m.metric}.{cost}", columns, rows)


def cost_table(m: Measurements) -> Table | None:
    if not m.costs:
        return None
    columns = [Column("algorithm", "algorithm"), Column("spp", "spp"),
               Column("repeats", "repeats"), Column("median render s", "median_s", 4),
               Column("min s", "low_s", 4), Column("max s", "high_s", 4),
               Column("spread %", "spread_percent", 2), Column("CPU", "cpu")]
    rows: list[list[TableValue]] = [
        [c.algorithm, c.spp, c.repeats, c.median_s, c.low_s, c.high_s,
         100.0 * (c.high_s - c.low_s) / c.median_s if c.median_s > 0 else math.nan, c.cpu]
        for _, c in sorted(m.costs.items())]
    return Table("cost", "Cost", "Each algorithm's cost job (its job at this spp, the first "
                 "seed) rendered `repeats` times, interleaved A B C A B C … with the other "
                 "algorithms', one at a time on one pinned CPU; spread = (max − min) / median. "
                 "Equal-time tables and verdicts use the min (other work only adds time), "
                 "scaled to each spp.",
                 columns, rows)


def slope_table(m: Measurements) -> Table:
    columns = [Column("algorithm", "algorithm")]
    for name in m.metric_names:
        columns += [Column(f"{name} ∝ N^slope", f"{name}_slope", 3),
                    Column("± s.e.", f"{name}_slope_standard_error", 2)]
    columns += [Column("seeds", "seeds"), Column("N range", "spp_range")]
    rows: list[list[TableValue]] = []
    for algorithm in m.algorithms:
        slopes = [m.slopes.get((algorithm, name)) for name in m.metric_names]
        fitted = [s for s in slopes if s]
        if not fitted:
            continue
        row: list[TableValue] = [algorithm]
        for slope in slopes:
            row += [slope.slope, slope.standard_error] if slope else [None, None]
        low, high = fitted[0].spp_range
        rows.append(row + [fitted[0].seeds, f"{low}..{high}"])
    return Table("slopes", "Convergence slopes",
                 "Least squares of log(metric) on log N (N = spp, or points for integrals) for "
                 "each seed over its N, then the mean and standard error of the seeds' slopes: "
                 "a seed's samples are nested across N, so only seeds are independent "
                 "(docs/studies.md). Plain Monte Carlo: −1/2.", columns, rows)


def equal_time_table(m: Measurements) -> Table | None:
    metric = m.fit_metric
    lines = {a: m.time_lines[(a, metric)] for a in m.algorithms if (a, metric) in m.time_lines}
    if len(lines) < 2:
        return None
    times, extrapolated = common_times(list(lines.values()))
    columns = ([Column("algorithm", "algorithm")]
               + [Column(f"{t:.3g} s", f"at_{t:.3g}_s") for t in times]
               + [Column(f"{metric} ∝ time^slope", "time_slope", 3)])
    middle = times[len(times) // 2]
    rows: list[list[TableValue]] = [[a, *(line.at(t) for t in times), line.slope]
            for a, line in sorted(lines.items(), key=lambda item: item[1].at(middle))]
    note = (" The measured time ranges do not all overlap, so some values extrapolate the "
            "fitted lines." if extrapolated else "")
    time = ("cost (the fastest of its interleaved, pinned timings, scaled to the spp)"
            if m.costs else "render time")
    return Table("equal-time", "At equal time",
                 f"{metric} read off each algorithm's least-squares line log {metric} = a + b "
                 f"log({time}) over its spp at common times (one job, one thread), best "
                 f"first at the middle time.{note}", columns, rows)


def bias_table(report: Report) -> Table | None:
    m = report.measurements
    cells = [c for c in m.cells if c.bias is not None and c.seeds >= 2]
    if not cells:
        return None
    unbiased = next((e for e in report.expectations if e["type"] == "unbiased"), {})
    sigmas = unbiased.get("within_se", DEFAULT_BIAS_SIGMAS)
    power = unbiased.get("power", DEFAULT_POWER)
    columns = [Column("algorithm", "algorithm"), Column("spp", "spp"), Column("seeds", "seeds"),
               Column("mean error", "mean_error", 3),
               Column("± s.e.", "mean_error_standard_error", 2),
               Column("% of image mean", "mean_error_percent", 2),
               Column("|mean error| / s.e.", "score", 3), Column("t band", "t_band", 3),
               Column(f"detectable at {power:.0%} power, %", "detectable_percent", 2)]
    rows: list[list[TableValue]] = []
    for cell in cells:
        check = check_bias(cell, sigmas, power)
        rows.append([cell.algorithm, cell.spp, cell.seeds, check.bias.mean_error,
                     check.bias.standard_error, check.bias.percent_of_image, check.score,
                     check.band, check.detectable])
    return Table("bias", "Bias of the image level",
                 "Mean error (render − reference, over all pixels and channels), mean over "
                 "seeds; the standard error combines the spread over seeds with the "
                 "reference's own level noise. The band is Student's t with seeds − 1 degrees "
                 f"of freedom at the false-alarm rate of {sigmas:g} normal sigma; 'detectable' "
                 "is the smallest bias that test finds with the stated power (noncentral t), "
                 "in % of the reference's mean.", columns, rows)


def suite_table(report: Report) -> Table | None:
    """Per algorithm and spp: its MSE over the baseline's on each scene, and their geometric
    mean over scenes."""
    if not report.ranking:
        return None
    scenes = list(report.scenes)
    metric = report.measurements.metric
    columns = ([Column("algorithm", "algorithm"), Column("spp", "spp")]
               + [Column(scene, f"ratio_{scene}") for scene in scenes]
               + [Column("geometric mean", "geometric_mean")])
    rows: list[list[TableValue]] = [
        [row.algorithm, row.spp, *(row.ratios[s] for s in scenes), row.geometric_mean]
            for row in report.ranking]
    return Table("suite", "Over all scenes",
                 f"Each algorithm's mean over seeds of {metric}² divided by the baseline's "
                 f"({report.baseline}) at the same spp, per scene, and the geometric mean of "
                 "those ratios over the scenes; below 1 beats the baseline. Best first per spp.",
                 columns, rows)


def _for_scene(table: Table, scene: str) -> Table:
    return Table(f"{scene}/{table.id}", f"Scene `{scene}`: {table.title}", table.note,
                 table.columns, table.rows)


def measured_tables(report: Report, with_equal_time: bool = True) -> list[Table]:
    """The tables of the numbers (no expectations): comparison, slopes, equal time, bias; for a
    suite, the ranking over scenes, then each scene's tables under its name."""
    if report.scenes:
        return [t for t in [suite_table(report)] if t] + [
            _for_scene(t, scene) for scene, sub in report.scenes.items()
            for t in measured_tables(sub, with_equal_time)]
    m = report.measurements
    tables = [comparison_table(m), slope_table(m), cost_table(m),
              equal_time_table(m) if with_equal_time else None, bias_table(report)]
    return [t for t in tables if t is not None]


def expectation_table(report: Report) -> Table:
    columns = [Column("#", "index"), Column("expectation", "expectation"),
               Column("graded", "criterion"), Column("grade", "grade"),
               Column("the numbers: each interval at the level it was decided at", "detail")]
    return Table("expectations", "Expectations",
                 "Each of the config's expectations is a statistical test (runner/mcrt/verdict."
                 "py, docs/studies.md): 'graded' says what decides it, the numbers give every "
                 "point's estimate, its interval and the seeds it rests on. Holds: the interval "
                 "is on the claimed side; does not hold: on the other; not settled: the data "
                 "cannot decide.", columns,
                 [[o.index, o.why or o.kind, o.criterion, o.grade, o.detail]
                  for o in report.outcomes])


def interval_table(report: Report) -> Table:
    """One row per test of the verdict: the expectation, the point, the estimate and its
    interval at the confidence Holm decided it at, the seeds, and the test's decision."""
    keys = ["where", "against", "estimate", "low", "high", "confidence", "seeds", "decision"]
    return Table("intervals", "Intervals", "Every test of every expectation: the estimate "
                 "(a ratio mine / theirs, or a slope), its interval at the confidence it was "
                 "decided at (family-wise over the study, Holm), the seeds it rests on, and "
                 "whether it decided for the claim, against it, or neither.",
                 [Column("#", "index")] + [Column(key, key) for key in keys],
                 [[o.index, *[i[key] for key in keys]] for o in report.outcomes
                  for i in o.intervals])


def per_seed_table(m: Measurements) -> Table:
    names = [name for name in m.metric_names]
    columns = ([Column("algorithm", "algorithm")] + [Column(k, k) for k in m.axis_keys]
               + [Column("spp", "spp"), Column("seed", "seed")]
               + [Column(name, name, 6) for name in names]
               + [Column("render s", "render_s", 4), Column("mean error", "mean_error", 4)])
    rows = [[r.algorithm, *(r.axes.get(k, "") for k in m.axis_keys), r.spp, r.seed,
             *(r.metrics.get(name) for name in names), r.render_s, r.mean_error]
            for r in sorted(m.seed_results, key=lambda r: (r.algorithm, r.spp, r.seed))]
    return Table("per-seed", "Per seed", "One row per finished job.", columns, rows)


def report_tables(report: Report) -> list[Table]:
    """The report's tables in reading order (the verdict's first, when there is one)."""
    tables = [expectation_table(report)] if report.outcomes else []
    return tables + measured_tables(report)


def shown(value: TableValue, digits: int | None) -> str:
    """A cell as text: — for a missing or NaN number."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "—"
    if isinstance(value, float) and digits is not None:
        return f"{value:.{digits}g}"
    return str(value)


def _markdown_cell(text: str) -> str:
    return markdown_cell(text)


def markdown_table(table: Table) -> list[str]:
    align = ["---:" if isinstance(table.rows[0][i], int | float) and not isinstance(
        table.rows[0][i], bool) else "---" for i in range(len(table.columns))] if table.rows \
        else ["---"] * len(table.columns)
    lines = ["| " + " | ".join(_markdown_cell(c.heading) for c in table.columns) + " |",
             "| " + " | ".join(align) + " |"]
    for row in table.rows:
        lines.append("| " + " | ".join(_markdown_cell(shown(value, column.digits))
                                       for value, column in zip(row, table.columns, strict=True))
                     + " |")
    return lines


def markdown_section(table: Table, level: str = "##") -> list[str]:
    # The title may hold a scene stem: one line, no raw HTML.
    return [f"{level} {markdown_cell(table.title)}", "", markdown_text(table.note), "",
            *markdown_table(table), ""]


def job_notes(m: Measurements) -> list[str]:
    """Job counts, failures and warnings, one line each."""
    counts = ", ".join(f"{n} {status}" for status, n in sorted(m.status_counts.items()))
    return ([f"Jobs: {counts or 'none'}."]
            + [f"failed: {f['algorithm']} spp={f['spp']} seed={f['seed']} "
               f"exit={f['exit_code']}: {f['error']}" for f in m.failures]
            + [f"warning: {warning}" for warning in m.warnings])


def format_markdown(report: Report, per_seed: bool = False) -> str:
    m = report.measurements
    lines = [f"# Study `{m.study}`", "", f"Claim: {markdown_text(m.claim)}", ""]
    if report.verdict:
        lines += [f"**Verdict: {report.verdict}.**", ""]
    if report.design:
        lines += [*report.design.lines(), ""]
    tables = [per_seed_table(m)] if per_seed else report_tables(report)
    for table in tables:
        lines += markdown_section(table)
    notes = [markdown_text(note) for note in job_notes(m)]
    lines += [notes[0], *[f"- {note}" for note in notes[1:]]]
    return "\n".join(lines) + "\n"


def _csv_value(value: TableValue) -> TableValue:
    return "" if value is None or (isinstance(value, float) and math.isnan(value)) \
        else csv_cell(value)


def output_tables(report: Report, per_seed: bool = False) -> dict[str, Table]:
    """The tables csv and json output one at a time, by their `--table` names in reading order:
    `cells` is the comparison table with one column per axis (or, per seed, one row per job),
    then suite, slopes, cost, equal-time, bias, intervals and expectations where the study
    has them
    (report_tables.TABLE_NAMES)."""
    m = report.measurements
    if per_seed:
        return {"cells": per_seed_table(m)}
    # A suite's rows carry their scene (a column and a part of each label).
    tables = {"cells": comparison_table(m, axes=True)}
    for table in (suite_table(report), slope_table(m), cost_table(m), equal_time_table(m),
                  bias_table(report)):
        if table:
            tables[table.id] = table
    if report.outcomes:
        tables["intervals"] = interval_table(report)
        tables["expectations"] = expectation_table(report)
    return tables


def format_csv(report: Report, per_seed: bool = False, table: str = "cells") -> str:
    """One table of output_tables() as one csv file (a spreadsheet or csv reader takes only
    one); the expectations end with the verdict as their last row."""
    chosen = output_tables(report, per_seed)[table]
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow([csv_cell(column.key) for column in chosen.columns])
    writer.writerows([[_csv_value(v) for v in row] for row in chosen.rows])
    if chosen.id == "expectations":
        writer.writerow(["verdict", "", "", report.verdict, ""])
    return buffer.getvalue()


def _finite(value: Json) -> Json:
    """JSON has no NaN/Infinity: they become null."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_finite(v) for v in value]
    return value


def _records(table: Table) -> list[JsonObject]:
    return [{c.key: v for c, v in zip(table.columns, row, strict=True)} for row in table.rows]


def format_json(report: Report, per_seed: bool = False, table: str | None = None) -> str:
    """The whole report as one document, or with `table` that table's rows alone."""
    m = report.measurements
    if table is not None:
        return json.dumps(_finite(_records(output_tables(report, per_seed)[table])),
                          indent=2) + "\n"
    document = {"study": m.study, "claim": m.claim, "metric": m.metric,
                "fit_metric": m.fit_metric, "axis_keys": m.axis_keys,
                "verdict": report.verdict,
                "expectations": [asdict(o) for o in report.outcomes],
                "status_counts": m.status_counts, "failures": m.failures,
                "warnings": m.warnings}
    if report.design:
        document["design"] = report.design.as_json()
    if per_seed:
        document["per_seed"] = _records(per_seed_table(m))
    else:
        document["rows"] = _records(comparison_table(m, axes=True))
        document["slopes"] = [asdict(slope) for _, slope in sorted(m.slopes.items())]
        for extra in (suite_table(report), cost_table(m), equal_time_table(m),
                      bias_table(report)):
            if extra:
                document[extra.id.replace("-", "_")] = _records(extra)
    return json.dumps(_finite(document), indent=2) + "\n"




def format_verdict(report: Report) -> str:
    """The lines `mcrt run` ends with: the verdict, then each expectation's grade and numbers."""
    if not report.verdict:
        return "verdict: none (the config has no expectations)\n"
    return "\n".join([f"verdict: {report.verdict}"] + [
        f"  [{o.index}] {o.grade}: {o.why or o.kind} — {o.detail}" for o in report.outcomes]
    ) + "\n"


FORMATS = {"md": format_markdown, "csv": format_csv, "json": format_json}
