"""`mcrt bench`: the benchmarks' measurement model and records as commands (docs/performance.md).

    mcrt bench tables            # docs/performance.md's tables, README.md's speed lines
    mcrt bench tables --check    # exit 1 if either differs from results/bench/records.jsonl
    mcrt bench reference JOB.json --folder build/bench_mitsuba   # a cached converged reference
    mcrt bench errors build/bench_mitsuba/REF.json A.exr B.exr   # their errors against it

The scripts that drive Mitsuba (scripts/bench_mitsuba.py) run in Mitsuba's own venv and call the
last two, so every error they report is the runner's."""

import argparse
import json
import sys
from dataclasses import asdict
from pathlib import Path

from ..paths import find_renderer
from . import records, tables

DEFAULT_DOC = Path("docs/performance.md")
DEFAULT_README = Path("README.md")
EXAMPLE = ("mcrt bench tables --check\n  mcrt bench reference job.json --spp 4096 --folder "
           "build/bench_mitsuba\n  mcrt bench errors build/bench_mitsuba/REF.json render.exr")


def command_tables(args: argparse.Namespace) -> int:
    try:
        found = records.read(args.records)
        files = {path: path.read_text(encoding="utf-8") for path in (args.doc, args.readme)}
        updated = {args.doc: tables.with_tables(files[args.doc], found),
                   args.readme: tables.with_readme_speed_lines(files[args.readme], found)}
    except (OSError, ValueError) as error:
        print(f"mcrt bench: {error}", file=sys.stderr)
        return 2
    stale = [path for path in files if updated[path] != files[path]]
    if args.check:
        for path in stale:
            print(f"mcrt bench: {path} differs from {args.records}'s records; run "
                  f"`mcrt bench tables`", file=sys.stderr)
        return 1 if stale else 0
    for path in stale:
        path.write_text(updated[path], encoding="utf-8")
    print(f"{', '.join(map(str, files))}: tables from {len(found)} records of {args.records}"
          f" ({', '.join(map(str, stale)) or 'nothing'} rewritten)")
    return 0


def command_reference(args: argparse.Namespace) -> int:
    from ..config import ReferenceRecipe
    from .errors import reference

    job = json.loads(Path(args.job).read_text() if args.job != "-" else sys.stdin.read())
    recipe = ReferenceRecipe(args.spp, json.loads(args.sampler), args.chunks, args.seed_base)
    made = reference(find_renderer(args.renderer), job, recipe, args.folder, args.threads)
    print(json.dumps(asdict(made)))
    return 0


def command_errors(args: argparse.Namespace) -> int:
    from .errors import BenchReference, image_errors

    bench_reference = BenchReference(**json.loads(args.reference.read_text()))
    renderer = find_renderer(args.renderer)
    for image in args.images:
        print(json.dumps(image_errors(renderer, image, bench_reference)))
    return 0


def add_bench_command(commands: "argparse._SubParsersAction[argparse.ArgumentParser]") -> None:
    """Registers `mcrt bench` and its subcommands on the main parser's subcommands."""
    bench = commands.add_parser("bench", help="benchmark records, tables, references and errors",
                                description=__doc__,
                                epilog=f"example:\n  {EXAMPLE}",
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    actions = bench.add_subparsers(dest="bench_command", required=True)
    tables_parser = actions.add_parser("tables", help="docs/performance.md's tables from the "
                                       "records")
    tables_parser.add_argument("--records", type=Path, default=records.DEFAULT_PATH)
    tables_parser.add_argument("--doc", type=Path, default=DEFAULT_DOC)
    tables_parser.add_argument("--readme", type=Path, default=DEFAULT_README)
    tables_parser.add_argument("--check", action="store_true",
                               help="write nothing; exit 1 if the doc or README is not current")
    tables_parser.set_defaults(handler=command_tables)
    reference_parser = actions.add_parser(
        "reference", help="a converged reference of a job, rendered and merged as a study's is "
        "(cached); prints its JSON, also written beside it")
    reference_parser.add_argument("job", help="job JSON file ('-': stdin); its scene a path")
    reference_parser.add_argument("--spp", type=int, default=4096)
    reference_parser.add_argument("--sampler", default='{"type": "sobol", "randomize": "owen"}',
                                  help="sampler object of the chunks (JSON)")
    reference_parser.add_argument("--chunks", type=int, default=16)
    reference_parser.add_argument("--seed-base", type=int, default=1 << 20,
                                  help="the first chunk's seed, apart from the renders' own")
    reference_parser.add_argument("--threads", type=int, default=0)
    reference_parser.add_argument("--folder", type=Path, default=Path("build/bench_mitsuba"))
    reference_parser.add_argument("--renderer")
    reference_parser.set_defaults(handler=command_reference)
    errors_parser = actions.add_parser(
        "errors", help="each image's MSE, emitter-masked MSE and both noise-corrected, against "
        "a reference of `mcrt bench reference`; one JSON line per image")
    errors_parser.add_argument("reference", type=Path, help="the reference's .json")
    errors_parser.add_argument("images", nargs="+", type=Path)
    errors_parser.add_argument("--renderer")
    errors_parser.set_defaults(handler=command_errors)
