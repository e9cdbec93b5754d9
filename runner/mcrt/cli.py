"""The `mcrt` command: plan, run, report, plot, query (docs/config.md has examples)."""

import argparse
import os
import sqlite3
import sys
from pathlib import Path

from .config import ConfigError, load_study
from .executors import DEFAULT_WORKER_WAIT_S
from .integrate_study import is_integration_config
from .paths import (DEFAULT_DB, ResultsFolder, ResultsUnwritable, find_renderer, renderer_version,
                    report_files_unwritable)
from .verdict import expectation_errors

EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130   # 128 + SIGINT, as a shell reports Ctrl-C
QUERY_TIMEOUT_S = 10.0
QUERY_MAX_ROWS = 10_000


def _load_plan(args):
    """Config -> validated plan, or exit 2 with every error listed and nothing run."""
    from .job_check import check_jobs_with_renderer
    from .study_run import plan_study

    try:
        study = load_study(args.config)
        renderer = find_renderer(args.renderer)
    except ConfigError as error:
        _fail(args.config, error.errors)
    except FileNotFoundError as error:
        _fail("renderer", [str(error)])
    plan = plan_study(study, renderer_version(renderer))
    labels = sorted({planned.algorithm for planned, _, _ in plan.jobs})
    errors = expectation_errors(study.raw.get("expectations"), labels)
    errors += check_jobs_with_renderer(plan, str(renderer), args.jobs or os.cpu_count() or 1)
    if errors:
        _fail(args.config, errors)
    from .memory_estimate import memory_warnings

    for warning in memory_warnings([planned.job for planned, _, _ in plan.jobs],
                                   args.jobs or os.cpu_count() or 1):
        print(f"{args.config}: {warning}", file=sys.stderr)
    return plan, renderer


def _fail(where, errors: list[str]):
    for error in errors:
        print(f"{where}: {error}", file=sys.stderr)
    print(f"mcrt: {len(errors)} error(s); nothing was run", file=sys.stderr)
    sys.exit(EXIT_BAD_INPUT)


def _open_store(args, read_only=False):
    from .store import Store

    try:
        return Store(args.db, read_only=read_only)
    except (FileNotFoundError, sqlite3.Error) as error:
        _fail("--db", [f"{args.db}: {error}"])


def command_integrate(args, run: bool):
    """plan/run of an integration study (`"kind": "integrate"`, docs/studies.md)."""
    import json

    from .executors import make_executor
    from .integrate_study import parse_integration_study, renderer_errors, run_integration_study

    try:
        renderer = find_renderer(args.renderer)
    except FileNotFoundError as error:
        _fail("renderer", [str(error)])
    study, errors = parse_integration_study(json.loads(Path(args.config).read_text()),
                                            Path(args.config).resolve())
    errors = errors or renderer_errors(study, str(renderer))
    if errors:
        _fail(args.config, errors)
    store = _open_store(args)
    version = renderer_version(renderer)
    done = {row["identity"] for row in store.query("SELECT identity FROM integration_results")}
    left = sum(point.identity(version) not in done for point in study.points)
    print(f"study {study.name}: {len(study.points)} integrations, {left} to run")
    if not run:
        return 0
    executor = make_executor(getattr(args, "executor", "local"), args.jobs,
                             getattr(args, "scheduler", None))
    try:
        failures = run_integration_study(store, study, str(renderer), version, executor)
    finally:
        executor.close()
    for failure in failures:
        print(f"failed: {failure}", file=sys.stderr)
    return 1 if failures else 0


def command_write_up(args):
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
    with report_files_unwritable(args.db, args.results):
        for study in args.studies:
            command = f"scripts/run-studies.sh {study}"
            print(write_study_report(store, study, args.results / study, version, command,
                                     renderer))
        print(write_index(args.results))


def command_plan(args):
    from .study_run import format_seconds, summarize_plan, write_plan

    if is_integration_config(args.config):
        return command_integrate(args, run=False)
    plan, _ = _load_plan(args)
    store = _open_store(args)
    write_plan(store, plan)
    workers = args.jobs or os.cpu_count() or 1
    summary = summarize_plan(store, plan, workers)
    basis = "from stored timings" if summary.estimate_measured else "assumed rate, no timings yet"
    print(f"study {plan.study.name}: {summary.jobs} jobs, {summary.done} done, "
          f"{summary.failed} failed, {summary.jobs - summary.done - summary.failed} to run"
          + (f" ({plan.duplicates} duplicate jobs merged)" if plan.duplicates else ""))
    print(f"references: {len(plan.references)}, reference samples left: "
          f"{summary.reference_samples_left}")
    print(f"estimated time on {workers} workers: {format_seconds(summary.estimated_s)} ({basis})")


def command_run(args):
    from .executors import make_executor
    from .report import FORMATS, build_report, format_verdict
    from .study_run import RunOptions, StudyRunner, write_plan

    if is_integration_config(args.config):
        return command_integrate(args, run=True)
    plan, renderer = _load_plan(args)
    store = _open_store(args)
    write_plan(store, plan)
    try:
        executor = make_executor(args.executor, args.jobs, args.scheduler, args.worker_wait)
    except (ValueError, OSError) as error:
        _fail("--executor", [str(error)])
    options = RunOptions(str(renderer), args.retry, args.timeout, progress=not args.quiet)
    try:
        StudyRunner(store, ResultsFolder(args.db), executor, options).run(plan)
    finally:
        executor.close()
    report = build_report(store, plan.study.name)
    print(FORMATS["md"](report))
    with report_files_unwritable(args.db, ResultsFolder(args.db).root):
        _write_run_outputs(args, store, report)
    print(format_verdict(report), end="")
    counts = store.study_status_counts(plan.study.name)
    return 0 if set(counts) == {"done"} else 1


def _write_run_outputs(args, store, report) -> None:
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


def command_report(args):
    from .report import FORMATS, build_report

    store = _open_store(args, read_only=True)
    if store.study_id(args.study) is None:
        _fail("STUDY", [f"no study named {args.study!r} in {args.db}"])
    report = build_report(store, args.study)
    if not args.html:
        sys.stdout.write(FORMATS[args.format](report, per_seed=args.per_seed))
        return
    from .html_report import write_html_report
    from .plot import plot_study

    # The page embeds the plots; the PNGs stay beside it as files too.
    folder = Path(args.output) if args.output else ResultsFolder(args.db).inside("html", args.study)
    with report_files_unwritable(args.db, folder):
        print(write_html_report(store, report, folder / "index.html",
                                plot_study(store, report.measurements, folder),
                                all_seeds=args.all_seeds))


def command_plot(args):
    from .measurements import study_measurements
    from .plot import plot_study

    store = _open_store(args, read_only=True)
    if store.study_id(args.study) is None:
        _fail("STUDY", [f"no study named {args.study!r} in {args.db}"])
    with report_files_unwritable(args.db, Path(args.output)):
        for path in plot_study(store, study_measurements(store, args.study), Path(args.output)):
            print(path)


def command_query(args):
    from .store import QueryStopped

    store = _open_store(args, read_only=True)
    try:
        with store.limited(args.timeout):
            cursor = store.cursor(args.sql, args.parameters)
            fetched = cursor.fetchmany(args.max_rows + 1)
    except QueryStopped as stop:
        print(f"mcrt query: {stop}; no rows shown", file=sys.stderr)
        return EXIT_INTERRUPTED if stop.interrupted else 1
    except sqlite3.Error as error:
        _fail("SQL", [str(error)])
    header = [column[0] for column in cursor.description or []]
    rows = [["" if value is None else str(value) for value in row]
            for row in fetched[:args.max_rows]]
    widths = [max([len(name)] + [len(row[i]) for row in rows]) for i, name in enumerate(header)]
    print("  ".join(name.ljust(width) for name, width in zip(header, widths, strict=True)))
    for row in rows:
        print("  ".join(value.ljust(width) for value, width in zip(row, widths, strict=True)))
    if len(fetched) > args.max_rows:
        print(f"mcrt query: output truncated to the first {args.max_rows} rows (--max-rows)",
              file=sys.stderr)


def _parser():
    parser = argparse.ArgumentParser(prog="mcrt", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True)

    def with_db(command):
        command.add_argument("--db", type=Path, default=DEFAULT_DB,
                             help=f"SQLite database (default {DEFAULT_DB})")
        return command

    def with_config(command):
        command.add_argument("config", help="study config (JSON, docs/config.md)")
        command.add_argument("--renderer", help="mcrt-render (default $MCRT_RENDER, then "
                                                "build/bin/mcrt-render)")
        command.add_argument("--jobs", type=int, help="parallel jobs (default: all cores)")
        return with_db(command)

    plan = with_config(commands.add_parser("plan", help="job count, done count, time estimate"))
    plan.set_defaults(handler=command_plan)
    run = with_config(commands.add_parser("run", help="render what is not done yet"))
    run.add_argument("--retry", action="store_true", help="rerun failed jobs too")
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
    report = with_db(commands.add_parser("report", help="the study's table from the store"))
    report.add_argument("study")
    report.add_argument("--format", choices=["md", "csv", "json"], default="md")
    report.add_argument("--per-seed", action="store_true", help="one row per finished job")
    report.add_argument("--html", action="store_true",
                        help="write the self-contained study page (docs/html-report.md)")
    report.add_argument("-o", "--output", help="folder for --html (default "
                                               "results/html/STUDY beside the database)")
    report.add_argument("--all-seeds", action="store_true",
                        help="with --html: every seed in the viewer, not only the lowest")
    report.set_defaults(handler=command_report)
    plot = with_db(commands.add_parser("plot", help="PNG figures of a study"))
    plot.add_argument("study")
    plot.add_argument("-o", "--output", required=True, help="folder for the PNGs")
    plot.set_defaults(handler=command_plot)
    write_up = with_db(commands.add_parser(
        "write-up", help="results/STUDY/report.md with verdict and plots, and results/README.md"))
    write_up.add_argument("studies", nargs="+", metavar="STUDY")
    write_up.add_argument("--results", type=Path, default=DEFAULT_DB.parent,
                          help="folder of the write-ups (default: the repository's results/)")
    write_up.add_argument("--renderer", help="mcrt-render whose version the write-up names")
    write_up.set_defaults(handler=command_write_up)
    query = with_db(commands.add_parser("query", help="read-only SQL, parameters bound"))
    query.add_argument("sql")
    query.add_argument("parameters", nargs="*", help="values for the ? placeholders")
    query.add_argument("--timeout", type=float, default=QUERY_TIMEOUT_S,
                       help="seconds before the query is stopped (default %(default)g)")
    query.add_argument("--max-rows", type=int, default=QUERY_MAX_ROWS,
                       help="rows shown at most (default %(default)d)")
    query.set_defaults(handler=command_query)
    return parser


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    if getattr(args, "jobs", None) is not None and args.jobs < 1:
        _fail("--jobs", [f"expected an integer >= 1, got {args.jobs}"])
    if getattr(args, "timeout", None) is not None and args.timeout <= 0:
        _fail("--timeout", [f"expected seconds > 0, got {args.timeout}"])
    if getattr(args, "max_rows", 1) < 1:
        _fail("--max-rows", [f"expected an integer >= 1, got {args.max_rows}"])
    try:
        return args.handler(args) or 0
    except ResultsUnwritable as error:   # a full or read-only results folder: nothing is lost
        print(f"mcrt: {error}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
