"""The study report: its measurements (measurements.py) and verdict (verdict.py) as tables, and
those tables as Markdown, CSV and JSON. The study page (html_report.py) and the write-up
(study_report.py) show the same tables, so every output says the same numbers."""

import csv
import io
import json
import math
from dataclasses import asdict, dataclass, field

from .measurements import Measurements, common_times, study_measurements
from .store import Store
from .verdict import DEFAULT_POWER, Outcome, check_bias, evaluate, study_verdict

# The bias table without an `unbiased` expectation to take them from (4 sigma, 80 % power).
DEFAULT_BIAS_SIGMAS = 4.0


@dataclass
class Column:
    heading: str            # for people: Markdown and the page
    key: str                # for programs: CSV and JSON
    digits: int | None = 4  # significant digits of a float; None: as it is


@dataclass
class Table:
    id: str
    title: str
    note: str               # how the numbers are computed, one or two sentences
    columns: list[Column]
    rows: list[list]


@dataclass
class Report:
    measurements: Measurements
    expectations: list[dict] = field(default_factory=list)
    outcomes: list[Outcome] = field(default_factory=list)
    verdict: str | None = None   # None: the config has no expectations

    @property
    def study(self) -> str:
        return self.measurements.study


def judged(measurements: Measurements, expectations: list[dict] | None) -> Report:
    """The measurements with their verdict, when the config has expectations."""
    if not expectations:
        return Report(measurements)
    outcomes = evaluate(measurements, expectations)
    return Report(measurements, expectations, outcomes, study_verdict(outcomes))


def build_report(store: Store, study: str) -> Report:
    return judged(study_measurements(store, study), store.study_config(study).get("expectations"))


def comparison_table(m: Measurements, axes: bool = False) -> Table:
    """One row per algorithm and spp; with `axes`, one column per part of the label too."""
    columns = [Column("algorithm", "algorithm")]
    columns += [Column(key, key) for key in m.axis_keys] if axes else []
    columns += [Column("spp", "spp"), Column("seeds", "seeds")]
    for name in m.metric_names:
        columns += [Column(name, f"{name}_mean"), Column("± s.e.", f"{name}_standard_error", 2)]
    columns += [Column("render s", "render_s", 3),
                Column(f"efficiency 1/({m.metric}²·s)", "efficiency", 3)]
    rows = []
    for cell in m.cells:
        row = [cell.algorithm] + ([cell.axes.get(key, "") for key in m.axis_keys] if axes else [])
        row += [cell.spp, cell.seeds]
        for name in m.metric_names:
            estimate = cell.metrics.get(name)
            row += [estimate.mean, estimate.standard_error] if estimate else [None, None]
        rows.append(row + [cell.render_s, cell.efficiency])
    return Table("comparison", "Comparison", "Means over seeds, ± their standard error; "
                 f"ranked and judged by {m.metric}.", columns, rows)


def slope_table(m: Measurements) -> Table:
    columns = [Column("algorithm", "algorithm")]
    for name in m.metric_names:
        columns += [Column(f"{name} ∝ N^slope", f"{name}_slope", 3),
                    Column("± s.e.", f"{name}_slope_standard_error", 2)]
    columns += [Column("seeds", "seeds"), Column("N range", "spp_range")]
    rows = []
    for algorithm in m.algorithms:
        slopes = [m.slopes.get((algorithm, name)) for name in m.metric_names]
        fitted = [s for s in slopes if s]
        if not fitted:
            continue
        row = [algorithm]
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
    rows = [[a, *(line.at(t) for t in times), line.slope]
            for a, line in sorted(lines.items(), key=lambda item: item[1].at(middle))]
    note = (" The measured time ranges do not all overlap, so some values extrapolate the "
            "fitted lines." if extrapolated else "")
    return Table("equal-time", "At equal time",
                 f"{metric} read off each algorithm's least-squares line log {metric} = a + b "
                 "log(render time) over its spp at common times (one job, one thread), best "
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
    rows = []
    for cell in cells:
        check = check_bias(cell, sigmas, power)
        rows.append([cell.algorithm, cell.spp, cell.seeds, cell.bias.mean_error,
                     cell.bias.standard_error, cell.bias.percent_of_image, check.score,
                     check.band, check.detectable])
    return Table("bias", "Bias of the image level",
                 "Mean error (render − reference, over all pixels and channels), mean over "
                 "seeds; the standard error combines the spread over seeds with the "
                 "reference's own level noise. The band is Student's t with seeds − 1 degrees "
                 f"of freedom at the false-alarm rate of {sigmas:g} normal sigma; 'detectable' "
                 "is the smallest bias that test finds with the stated power (noncentral t), "
                 "in % of the reference's mean.", columns, rows)


def expectation_table(report: Report) -> Table:
    columns = [Column("#", "index"), Column("expectation", "expectation"),
               Column("grade", "grade"), Column("the numbers", "detail")]
    return Table("expectations", "Expectations",
                 "Each of the config's expectations graded by runner/mcrt/verdict.py, with "
                 "the numbers it rests on.", columns,
                 [[o.index, o.why or o.kind, o.grade, o.detail] for o in report.outcomes])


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
    m = report.measurements
    tables = [expectation_table(report)] if report.outcomes else []
    tables += [comparison_table(m), slope_table(m)]
    return tables + [t for t in (equal_time_table(m), bias_table(report)) if t is not None]


def shown(value, digits: int | None) -> str:
    """A cell as text: — for a missing or NaN number."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "—"
    if isinstance(value, float) and digits is not None:
        return f"{value:.{digits}g}"
    return str(value)


def _markdown_cell(text: str) -> str:
    return text.replace("|", "\\|")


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
    return [f"{level} {table.title}", "", table.note, "", *markdown_table(table), ""]


def job_notes(m: Measurements) -> list[str]:
    """Job counts, failures and warnings, one line each."""
    counts = ", ".join(f"{n} {status}" for status, n in sorted(m.status_counts.items()))
    return ([f"Jobs: {counts or 'none'}."]
            + [f"failed: {f['algorithm']} spp={f['spp']} seed={f['seed']} "
               f"exit={f['exit_code']}: {f['error']}" for f in m.failures]
            + [f"warning: {warning}" for warning in m.warnings])


def format_markdown(report: Report, per_seed: bool = False) -> str:
    m = report.measurements
    lines = [f"# Study `{m.study}`", "", f"Claim: {m.claim}", ""]
    if report.verdict:
        lines += [f"**Verdict: {report.verdict}.**", ""]
    tables = [per_seed_table(m)] if per_seed else report_tables(report)
    for table in tables:
        lines += markdown_section(table)
    notes = job_notes(m)
    lines += [notes[0], *[f"- {note}" for note in notes[1:]]]
    return "\n".join(lines) + "\n"


def _csv_value(value):
    return "" if value is None or (isinstance(value, float) and math.isnan(value)) else value


def format_csv(report: Report, per_seed: bool = False) -> str:
    """The comparison table, one column per axis (or the per-seed rows); then, after a blank
    line each, the slopes, equal-time and bias tables and the expectations with the verdict as
    their last row."""
    m = report.measurements
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    if per_seed:
        tables = [per_seed_table(m)]
    else:
        tables = [t for t in (comparison_table(m, axes=True), slope_table(m),
                              equal_time_table(m), bias_table(report)) if t]
        tables += [expectation_table(report)] if report.outcomes else []
    for index, table in enumerate(tables):
        if index:
            writer.writerow([])
        writer.writerow([column.key for column in table.columns])
        writer.writerows([[_csv_value(v) for v in row] for row in table.rows])
        if table.id == "expectations":
            writer.writerow(["verdict", "", report.verdict, ""])
    return buffer.getvalue()


def _finite(value):
    """JSON has no NaN/Infinity: they become null."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_finite(v) for v in value]
    return value


def _records(table: Table) -> list[dict]:
    return [{c.key: v for c, v in zip(table.columns, row, strict=True)} for row in table.rows]


def format_json(report: Report, per_seed: bool = False) -> str:
    m = report.measurements
    document = {"study": m.study, "claim": m.claim, "metric": m.metric,
                "fit_metric": m.fit_metric, "axis_keys": m.axis_keys,
                "verdict": report.verdict,
                "expectations": [asdict(o) for o in report.outcomes],
                "status_counts": m.status_counts, "failures": m.failures,
                "warnings": m.warnings}
    if per_seed:
        document["per_seed"] = _records(per_seed_table(m))
    else:
        document["rows"] = _records(comparison_table(m, axes=True))
        document["slopes"] = [asdict(slope) for _, slope in sorted(m.slopes.items())]
        for table in (equal_time_table(m), bias_table(report)):
            if table:
                document[table.id.replace("-", "_")] = _records(table)
    return json.dumps(_finite(document), indent=2) + "\n"




def format_verdict(report: Report) -> str:
    """The lines `mcrt run` ends with: the verdict, then each expectation's grade and numbers."""
    if not report.verdict:
        return "verdict: none (the config has no expectations)\n"
    return "\n".join([f"verdict: {report.verdict}"] + [
        f"  [{o.index}] {o.grade}: {o.why or o.kind} — {o.detail}" for o in report.outcomes]
    ) + "\n"


FORMATS = {"md": format_markdown, "csv": format_csv, "json": format_json}
