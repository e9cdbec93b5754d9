"""The `mcrt` command: plan, run, report, plot, write-up, studies, recommend, query, bench
(each --help ends with an example; docs/config.md and docs/schema.md have more)."""

import argparse
import csv
import json
import os
import sqlite3
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, NoReturn

from . import __version__, recommend_command
from .bench.command import add_bench_command
from .canonical import canonical_json, renderer_canonicalizer
from .config import ConfigError, IntegrationStudy, Study, expectation_errors, load_study
from .executors import DEFAULT_WORKER_WAIT_S
from .output_escaping import csv_cell
from .paths import (
    DEFAULT_DB,
    RENDERER_HELP,
    ResultsFolder,
    ResultsUnwritable,
    UnreadableImage,
    find_renderer,
    renderer_version,
    report_files_unwritable,
)
from .report_tables import TABLE_NAMES
from .suites import expectation_labels, suite_plan_errors

if TYPE_CHECKING:   # imported where used: `mcrt --help` starts without them
    from .report import Report
    from .store import Store
    from .study_run import PlannedStudy

EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130   # 128 + SIGINT, as a shell reports Ctrl-C
QUERY_TIMEOUT_S = 10.0
QUERY_MAX_ROWS = 10_000
MAX_WAIT_S = 7 * 24 * 3600.0   # the longest --timeout or --worker-wait taken


def _load_plan(args: argparse.Namespace) -> "tuple[PlannedStudy, Path]":
    """Config -> validated plan, or exit 2 with every error listed and nothing run."""
    from .plan_limit import plan_size_error

    try:
        study = load_study(args.config)
        renderer = find_renderer(args.renderer)
    except ConfigError as error:
        _fail(args.config, error.errors)
    except FileNotFoundError as error:
        _fail("renderer", [str(error)])
    try:
        too_large = plan_size_error(study)
    except ValueError as error:   # a bad MCRT_MAX_JOBS
        too_large = str(error)
    if too_large:   # counted before a single job is built: one line, exit 2
        print(f"{args.config}: {too_large}", file=sys.stderr)
        sys.exit(EXIT_BAD_INPUT)
    from .job_check import check_jobs_with_renderer  # numpy and the rest: after the count
    from .study_run import plan_study

    plan = plan_study(study, renderer_version(renderer), renderer_canonicalizer(str(renderer)))
    labels = expectation_labels(
        [(planned.job, planned.variant, planned.algorithm) for planned, _, _ in plan.jobs],
        isinstance(study, Study) and "scene" in study.axes)
    errors = expectation_errors(study.raw.get("expectations"), labels)
    check = check_jobs_with_renderer(plan, str(renderer), args.jobs or os.cpu_count() or 1)
    for warning in check.warnings:   # the scene's: what the renderer ignored or repaired
        print(f"warning: base_job.scene: {warning}", file=sys.stderr)
    errors += check.errors
    if not isinstance(study, IntegrationStudy):
        errors += suite_plan_errors(study.raw, [(planned.job, planned.variant, planned.algorithm)
                                                for planned, _, _ in plan.jobs])
    if errors:
        _fail(args.config, errors)
    from .memory_estimate import memory_warnings

    for warning in memory_warnings([planned.job for planned, _, _ in plan.jobs],
                                   args.jobs or os.cpu_count() or 1):
        print(f"{args.config}: {warning}", file=sys.stderr)
    return plan, renderer


def _fail(where: object, errors: list[str]) -> NoReturn:
    for error in errors:
        print(f"{where}: {error}", file=sys.stderr)
    print(f"mcrt: {len(errors)} error(s); nothing was run", file=sys.stderr)
    sys.exit(EXIT_BAD_INPUT)


def _open_store(args: argparse.Namespace, read_only: bool = False) -> "Store":
    from .store import Store

    try:
        return Store(args.db, read_only=read_only)
    except (OSError, sqlite3.Error) as error:   # OSError: no such file, cannot make its folder
        _fail("--db", [f"{args.db}: {error}"])


def command_write_up(args: argparse.Namespace) -> None:
    from .study_report import write_index, write_study_report

    store = _open_store(args, read_only=True)
    try:
        renderer = find_renderer(args.renderer)
    except FileNotFoundError as error:
        _fail("renderer", [str(error)])
    version = renderer_version(renderer)
    for study in args.studies:
        if store.study_id(study) is None:
            _fail("STUDY", [f"no study named {study!r} in {args.db}"])
    results = args.results or ResultsFolder(args.db).root
    with report_files_unwritable(args.db, results):
        for study in args.studies:
            command = f"scripts/run-studies.sh {study}"
            print(write_study_report(store, study, results / study, version, command,
                                     renderer))
        print(write_index(results))


def command_plan(args: argparse.Namespace) -> None:
    from .settling import current_design, plan_lines
    from .study_run import format_seconds, replan, summarize_plan

    plan, _ = _load_plan(args)
    # Reads only: `mcrt plan` changes nothing on disk (`mcrt run` records the plan).
    store = _open_store(args, read_only=True) if Path(args.db).exists() else None
    plan = replan(plan, current_design(store, plan))   # the looks' seeds, the sized references
    clash = store and _name_clash(store, plan.study)
    if clash:
        print(f"note: {clash}; `mcrt run` needs --replace", file=sys.stderr)
    workers = args.jobs or os.cpu_count() or 1
    summary = summarize_plan(store, plan, workers)
    basis = "from stored timings" if summary.estimate_measured else "assumed rate, no timings yet"
    print(f"study {plan.study.name}: {summary.jobs} jobs, {summary.done} done, "
          f"{summary.failed} failed, {summary.jobs - summary.done - summary.failed} to run"
          + (f" ({plan.duplicates} duplicate jobs merged)" if plan.duplicates else ""))
    print(f"references: {len(plan.references)}, reference samples left: "
          f"{summary.reference_samples_left}")
    print(f"estimated time on {workers} workers: {format_seconds(summary.estimated_s)} ({basis})")
    for line in plan_lines(store, plan):
        print(line)


def _name_clash(store: "Store", study: "Study | IntegrationStudy") -> str | None:
    """Why the study's name is taken, or None: a stored study of that name with another config."""
    if store.study_id(study.name) is None:
        return None
    stored = store.study_config(study.name)
    if canonical_json(stored) == canonical_json(study.raw):
        return None
    return f"name: a study named {study.name!r} with a different config is in the database"


def command_studies(args: argparse.Namespace) -> None:
    from .studies import study_states

    if args.action == "remove":
        if not args.name:
            _fail("studies remove", ["expected the NAME of the study to remove"])
        store = _open_store(args)
        if store.study_id(args.name) is None:
            _fail("NAME", [f"no study named {args.name!r} in {args.db}"])
        removed = store.remove_study(args.name)
        print(f"removed study {args.name} ({removed} job links); its rendered results stay in "
              f"{args.db}, reused by any study with the same jobs")
        return
    store = _open_store(args, read_only=True)
    states = study_states(store)
    rows = [["study", "kind", "done", "failed", "verdict"]] + [
        [state.name, state.kind, f"{state.done}/{state.total}", str(state.failed), state.verdict]
        for state in states]
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    for row in rows:
        print("  ".join(value.ljust(width) for value, width in zip(row, widths, strict=True))
              .rstrip())


def command_run(args: argparse.Namespace) -> int:
    from .cost import measure_costs
    from .executors import make_executor
    from .report import FORMATS, build_report, format_verdict
    from .settling import current_design, run_study
    from .study_design import register
    from .study_run import RunOptions, StudyRunner, replan, write_plan
    from .worker import stop_running_renders

    plan, renderer = _load_plan(args)
    store = _open_store(args)
    clash = _name_clash(store, plan.study)
    if clash and not args.replace:
        _fail(args.config, [clash + "; pass --replace to replace it (its rendered results stay "
                            "and are reused), or give this config another name"])
    # Before anything renders: the expectations are on record before their results.
    register(store, plan.study.name, plan.study.raw)
    plan = replan(plan, current_design(store, plan))
    write_plan(store, plan)
    try:
        executor = make_executor(args.executor, args.jobs, args.scheduler, args.worker_wait)
    except (ValueError, OSError) as error:
        _fail("--executor", [str(error)])
    options = RunOptions(str(renderer), args.retry, args.timeout, progress=not args.quiet)
    try:
        plan = run_study(store, StudyRunner(store, ResultsFolder(args.db), executor, options),
                         plan)
    except KeyboardInterrupt:
        # Every finished job is recorded; the ones in hand are claimed by a process that is
        # gone, so the rerun takes them at once.
        stop_running_renders()
        counts = store.study_status_counts(plan.study.name)
        print(f"\ninterrupted: {counts.get('done', 0)} of {sum(counts.values())} done; rerun to "
              f"resume", file=sys.stderr)
        return EXIT_INTERRUPTED
    finally:
        executor.close()
    cost_failures = []
    if not isinstance(plan.study, IntegrationStudy) and plan.study.cost:
        cost_failures = measure_costs(store, plan, str(renderer), args.timeout)
    for failure in cost_failures:
        print(f"mcrt: {failure}", file=sys.stderr)
    counts = store.study_status_counts(plan.study.name)
    if isinstance(plan.study, IntegrationStudy):   # its tables and plots are `mcrt write-up`'s
        print(f"study {plan.study.name}: {counts.get('done', 0)} of {sum(counts.values())} "
              f"integrations done")
    else:
        report = build_report(store, plan.study.name)
        print(FORMATS["md"](report))
        with report_files_unwritable(args.db, ResultsFolder(args.db).root):
            _write_run_outputs(args, store, report)
        print(format_verdict(report), end="")
    return _print_failures(store, plan.study.name) or (1 if cost_failures else 0)


def _print_failures(store: "Store", study: str) -> int:
    """Last, where the user looks: each failed job and reference chunk with its reason, and
    how to try them again. Returns the exit code of the run."""
    failures = [f"{row['algorithm']} spp={row['spp']} seed={row['seed']}: {row['error']}"
                for row in store.study_failures(study)]
    failures += [f"reference {row['identity']} chunk {row['chunk_index']}: {row['error']} "
                 f"(its {row['waiting']} jobs wait for it)" for row in store.failed_chunks(study)]
    for failure in failures:
        print(f"failed: {failure}", file=sys.stderr)
    if failures:
        print(f"mcrt: {len(failures)} failed; fix the cause, then `mcrt run CONFIG --retry` tries "
              f"them again (details: mcrt query \"SELECT identity, error, stderr FROM jobs WHERE "
              f"status = 'failed'\")", file=sys.stderr)
    counts = store.study_status_counts(study)
    return 0 if set(counts) == {"done"} else 1


def _write_run_outputs(args: argparse.Namespace, store: "Store", report: "Report") -> None:
    """The plots and the study page `mcrt run` leaves beside the database."""
    plot_paths = []
    if not args.no_plots:
        from .plot import plot_study

        folder = ResultsFolder(args.db).inside("plots", report.study)
        plot_paths = plot_study(store, report.measurements, folder)
        for path in plot_paths:
            print(f"plot: {path}")
    if not args.no_html:
        from .html_report import write_html_report

        page = ResultsFolder(args.db).inside("html", report.study, "index.html")
        print(f"page: {write_html_report(store, report, page, plot_paths)}")


def _write_report(args: argparse.Namespace, report: "Report") -> None:
    """md: one document. csv and json: one table per output (a csv reader takes one table per
    file): `--table NAME` (csv default: cells), or with -o DIR every table as DIR/NAME.csv."""
    from .report import FORMATS, format_csv, format_json, output_tables

    if args.format == "md":
        if args.table:
            _fail("--table", ["for --format csv or json (md holds every table)"])
        sys.stdout.write(FORMATS["md"](report, per_seed=args.per_seed))
        return
    tables = output_tables(report, args.per_seed)
    if args.table and args.table not in tables:
        _fail("--table", [f"study {args.study} has no {args.table} table; it has "
                          f"{', '.join(tables)}"])

    def formatted(table: str | None) -> str:
        if args.format == "json":
            return format_json(report, args.per_seed, table)
        return format_csv(report, args.per_seed, table or "cells")

    if not args.output:
        sys.stdout.write(formatted(args.table))
        if args.format == "csv" and not args.table and len(tables) > 1:
            print(f"mcrt report: the cells table; the others with --table "
                  f"({', '.join(list(tables)[1:])}) or all with -o DIR", file=sys.stderr)
        return
    folder = Path(args.output)
    with report_files_unwritable(args.db, folder):
        folder.mkdir(parents=True, exist_ok=True)
        for table in [args.table] if args.table else list(tables):
            path = folder / f"{table}.{args.format}"
            path.write_text(formatted(table))
            print(path)


def command_report(args: argparse.Namespace) -> None:
    from .report import build_report

    store = _open_store(args, read_only=True)
    if store.study_id(args.study) is None:
        _fail("STUDY", [f"no study named {args.study!r} in {args.db}"])
    report = build_report(store, args.study)
    if not args.html:
        _write_report(args, report)
        return
    from .html_report import write_html_report
    from .plot import plot_study

    # The page embeds the plots; the PNGs stay beside it as files too.
    folder = Path(args.output) if args.output else ResultsFolder(args.db).inside("html", args.study)
    with report_files_unwritable(args.db, folder):
        print(write_html_report(store, report, folder / "index.html",
                                plot_study(store, report.measurements, folder),
                                all_seeds=args.all_seeds))


def command_plot(args: argparse.Namespace) -> None:
    from .measurements import study_measurements
    from .plot import plot_study

    store = _open_store(args, read_only=True)
    if store.study_id(args.study) is None:
        _fail("STUDY", [f"no study named {args.study!r} in {args.db}"])
    # As `report --html` and `run`: beside the database unless -o says where.
    folder = Path(args.output) if args.output else ResultsFolder(args.db).inside("plots",
                                                                               args.study)
    with report_files_unwritable(args.db, folder):
        for path in plot_study(store, study_measurements(store, args.study), folder):
            print(path)


def command_query(args: argparse.Namespace) -> int:
    from .store import QueryStopped

    store = _open_store(args, read_only=True)
    try:
        with store.limited(args.timeout):
            cursor = store.cursor(args.sql, args.parameters)
            header = [column[0] for column in cursor.description or []]
            fetched = cursor.fetchmany(args.max_rows + 1)
    except QueryStopped as stop:
        print(f"mcrt query: {stop}; no rows shown", file=sys.stderr)
        return EXIT_INTERRUPTED if stop.interrupted else 1
    except MemoryError:   # rows or values past this machine's memory (--max-rows bounds rows)
        print("mcrt query: out of memory; no rows shown (fewer --max-rows, or smaller values)",
              file=sys.stderr)
        return 1
    except sqlite3.Error as error:
        _fail("SQL", [str(error)])
    rows = fetched[:args.max_rows]
    if args.format == "json":
        for row in rows:
            print(json.dumps(dict(zip(header, row, strict=True))))
    elif args.format == "csv":
        writer = csv.writer(sys.stdout, lineterminator="\n")
        writer.writerow([csv_cell(name) for name in header])
        writer.writerows([[csv_cell(value) for value in row] for row in rows])
    else:
        texts = [["" if value is None else str(value) for value in row] for row in rows]
        widths = [max([len(name)] + [len(row[i]) for row in texts])
                  for i, name in enumerate(header)]
        for line in [header, *texts]:
            print("  ".join(value.ljust(width) for value, width in zip(line, widths, strict=True)))
    if len(fetched) > args.max_rows:
        sys.stdout.flush()
        print(f"mcrt query: output truncated to the first {args.max_rows} rows (--max-rows)",
              file=sys.stderr)
    return 0


def _version(renderer_option: str | None) -> str:
    """This runner's version and the renderer's, which every job records: they are released
    together (CMakeLists.txt's project() and mcrt/__init__.py), so a mismatch is named."""
    try:
        renderer = find_renderer(renderer_option)
        found = renderer_version(renderer)
    except (FileNotFoundError, RuntimeError) as error:
        return f"mcrt {__version__}; no renderer: {error}"
    note = "" if found == __version__ else f" (differs from mcrt {__version__}: rebuild one)"
    return f"mcrt {__version__}; mcrt-render {found} at {renderer}{note}"


class _VersionAction(argparse.Action):
    def __init__(self, option_strings: Sequence[str], dest: str, **kwargs: object) -> None:
        super().__init__(option_strings, dest, nargs=0, help="print the versions and exit")

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace,
                 values: object, option_string: str | None = None) -> None:
        print(_version(None))
        parser.exit()


# Each command's example, shown at the end of its --help.
EXAMPLES = {
    "plan": "mcrt plan configs/default.json          # jobs, what is done, estimated time",
    "run": "mcrt run configs/default.json --jobs 2 --timeout 600",
    "report": "mcrt report default --format csv > default.csv\n  mcrt report default --html",
    "plot": "mcrt plot default                       # results/plots/default/*.png",
    "write-up": "mcrt write-up default --results results",
    "studies": "mcrt studies\n  mcrt studies remove old-try",
    "recommend": recommend_command.EXAMPLE,
    "query": "mcrt query \"SELECT algorithm, spp, AVG(rmse) FROM study_results WHERE study = ? "
             "GROUP BY 1, 2\" default --format csv",
}


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="mcrt", description=__doc__)
    parser.add_argument("--version", action=_VersionAction)
    commands = parser.add_subparsers(dest="command", required=True)

    def command(name: str, help_text: str) -> argparse.ArgumentParser:
        return commands.add_parser(name, help=help_text, description=help_text,
                                   epilog=f"example:\n  {EXAMPLES[name]}",
                                   formatter_class=argparse.RawDescriptionHelpFormatter)

    def with_db(command: argparse.ArgumentParser) -> argparse.ArgumentParser:
        command.add_argument("--db", type=Path, default=DEFAULT_DB,
                             help=f"SQLite database (default {DEFAULT_DB}, in the working folder)")
        return command

    def with_config(command: argparse.ArgumentParser) -> argparse.ArgumentParser:
        command.add_argument("config", help="study config (JSON, docs/config.md)")
        command.add_argument("--renderer", help=RENDERER_HELP)
        command.add_argument("--jobs", type=int, help="parallel jobs (default: all cores)")
        return with_db(command)

    plan = with_config(command("plan", "job count, done count, time estimate; writes nothing"))
    plan.set_defaults(handler=command_plan)
    run = with_config(command("run", "render what is not done yet"))
    run.add_argument("--retry", action="store_true", help="rerun failed jobs too")
    run.add_argument("--replace", action="store_true",
                     help="replace a stored study of the same name that has another config")
    run.add_argument("--timeout", type=float, help="seconds per job before it is killed")
    run.add_argument("--executor", choices=["local", "dask"], default="local")
    run.add_argument("--scheduler", help="Dask scheduler address, tcp://HOST:PORT")
    run.add_argument("--worker-wait", type=float, default=DEFAULT_WORKER_WAIT_S,
                     help="seconds to wait for a first Dask worker (default %(default)g)")
    run.add_argument("--no-plots", action="store_true", help="skip the plots at the end")
    run.add_argument("--no-html", action="store_true",
                     help="skip the study page (results/html/STUDY/index.html)")
    run.add_argument("--quiet", action="store_true", help="no progress bar")
    run.set_defaults(handler=command_run)
    report = with_db(command("report", "the study's table from the store"))
    report.add_argument("study")
    report.add_argument("--format", choices=["md", "csv", "json"], default="md")
    report.add_argument("--per-seed", action="store_true", help="one row per finished job")
    report.add_argument("--html", action="store_true",
                        help="write the self-contained study page (docs/html-report.md)")
    report.add_argument("--table", choices=TABLE_NAMES,
                        help="with csv or json: the one table to print (csv default: cells)")
    report.add_argument("-o", "--output", help="folder for --html (default html/STUDY beside "
                                               "the database); with csv or json: one file per "
                                               "table there, NAME.csv or NAME.json")
    report.add_argument("--all-seeds", action="store_true",
                        help="with --html: every seed in the viewer, not only the lowest")
    report.set_defaults(handler=command_report)
    plot = with_db(command("plot", "PNG figures of a study"))
    plot.add_argument("study")
    plot.add_argument("-o", "--output",
                      help="folder for the PNGs (default plots/STUDY beside the database)")
    plot.set_defaults(handler=command_plot)
    write_up = with_db(command(
        "write-up", "results/STUDY/report.md with verdict and plots, and results/README.md"))
    write_up.add_argument("studies", nargs="+", metavar="STUDY")
    write_up.add_argument("--results", type=Path,
                          help="folder of the write-ups (default: the database's folder)")
    write_up.add_argument("--renderer", help="mcrt-render whose version the write-up names")
    write_up.set_defaults(handler=command_write_up)
    studies = with_db(command(
        "studies", "the studies in the database: jobs done, failed, verdict; or remove one"))
    studies.add_argument("action", nargs="?", choices=["list", "remove"], default="list")
    studies.add_argument("name", nargs="?", help="with remove: the study to remove")
    studies.set_defaults(handler=command_studies)
    recommend = command("recommend", "race sampling settings on a scene within a time budget; "
                                     "rank them by error per second (docs/recommend.md)")
    recommend_command.add_arguments(recommend)
    recommend.set_defaults(handler=recommend_command.run)
    query = with_db(command("query", "read-only SQL, parameters bound (docs/schema.md)"))
    query.add_argument("sql")
    query.add_argument("--format", choices=["table", "csv", "json"], default="table",
                       help="aligned columns, CSV with a header, or one JSON object per row")
    query.add_argument("parameters", nargs="*", help="values for the ? placeholders")
    query.add_argument("--timeout", type=float, default=QUERY_TIMEOUT_S,
                       help="seconds before the query is stopped (default %(default)g)")
    query.add_argument("--max-rows", type=int, default=QUERY_MAX_ROWS,
                       help="rows shown at most (default %(default)d)")
    query.set_defaults(handler=command_query)
    add_bench_command(commands)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    if getattr(args, "jobs", None) is not None and args.jobs < 1:
        _fail("--jobs", [f"expected an integer >= 1, got {args.jobs}"])
    # Written so that nan fails too; inf and 1e300 are no timeout a clock or a kill can keep.
    for option in ("timeout", "worker_wait"):
        seconds = getattr(args, option, None)
        if seconds is not None and not 0 < seconds <= MAX_WAIT_S:
            _fail(f"--{option.replace('_', '-')}",
                  [f"expected seconds in (0, {MAX_WAIT_S:g}] (a week), got {seconds}"])
    if getattr(args, "max_rows", 1) < 1:
        _fail("--max-rows", [f"expected an integer >= 1, got {args.max_rows}"])
    try:
        code = args.handler(args) or 0
        sys.stdout.flush()   # here, so a closed pipe is caught below and not at exit
        return code
    except UnreadableImage as error:   # a truncated or overwritten EXR among the results
        print(f"mcrt: {error}; `mcrt run` of the study's config renders it again (a render whose "
              f"file fails its checksum is redone)", file=sys.stderr)
        return 1
    except ResultsUnwritable as error:   # a full or read-only results folder: nothing is lost
        print(f"mcrt: {error}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:   # Ctrl-C outside a run's loop (planning, checking, costs, a report)
        from .worker import stop_running_renders
        stop_running_renders()
        print("\nmcrt: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        # `mcrt query ... | head`: the reader has what it wanted. Python would print a traceback
        # flushing stdout at exit; point stdout at /dev/null instead (Python docs, SIGPIPE).
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1


if __name__ == "__main__":
    sys.exit(main())
