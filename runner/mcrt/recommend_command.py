"""`mcrt recommend`'s arguments and what the command prints (the race is recommend.py's).
Bad input is one line naming the argument or file, exit 2, before anything is rendered."""

import argparse
import json
import sys
import time
from pathlib import Path

from .paths import RENDERER_HELP

EXAMPLE = ("mcrt recommend configs/scenes/cornell-box.gltf --budget 60\n"
           "  mcrt recommend scene.gltf --budget 120 --resolution 64 64 --spp-range 16 1024 "
           "--write-config check.json")


def add_arguments(command: argparse.ArgumentParser) -> None:
    command.add_argument("scene", type=Path, metavar="SCENE", help="glTF scene (.gltf or .glb)")
    command.add_argument("--budget", type=float, default=60.0, metavar="SECONDS",
                         help="wall time of the whole command, kept within 10 %% "
                              "(default %(default)g)")
    command.add_argument("--resolution", type=int, nargs=2, metavar=("W", "H"),
                         default=[32, 32], help="the race's image size (default 32 32)")
    command.add_argument("--spp-range", type=int, nargs=2, metavar=("A", "B"), default=[16, 256],
                         help="pilots at A spp, leaders up to B in steps of 4x (default 16 256)")
    command.add_argument("--candidates", type=Path, metavar="FILE",
                         help="JSON list of {\"name\", \"sampler\", \"integrator\"} to race "
                              "instead of the default set (docs/recommend.md)")
    command.add_argument("--max-depth", type=int, help="integrator.max_depth of every "
                         "candidate (default the renderer's; -1 = unbounded, roulette ends paths)")
    command.add_argument("--metric", choices=["rmse_masked", "rmse", "rmse_display"],
                         default="rmse_masked", help="the error ranked (default %(default)s)")
    command.add_argument("--jobs", type=int, default=2, help="renders at a time, one thread "
                         "each (default %(default)s)")
    command.add_argument("--renderer", help=RENDERER_HELP)
    command.add_argument("-o", "--output", type=Path,
                         help="folder for the plot (default results/recommend/SCENE-STEM)")
    command.add_argument("--write-config", type=Path, metavar="PATH",
                         help="write a study config that checks the pick against a reference")
    command.add_argument("--format", choices=["text", "json"], default="text")
    command.add_argument("--quiet", action="store_true", help="no progress lines on stderr")


def run(args: argparse.Namespace) -> int:
    import psutil

    from .recommend import Options, RecommendError, recommend
    from .recommend_output import format_text

    options = Options(args.scene, args.budget, tuple(args.resolution), tuple(args.spp_range),
                      args.candidates, args.max_depth, args.metric, args.jobs, args.renderer,
                      args.output, args.write_config, progress=not args.quiet)
    # The budget is the command's: from this process's start, its imports included.
    began = time.monotonic() - max(0.0, time.time() - psutil.Process().create_time())
    try:
        result = recommend(options, began=began)
    except RecommendError as error:
        print(f"mcrt recommend: {error}", file=sys.stderr)
        return 2
    except (RuntimeError, OSError) as error:
        print(f"mcrt recommend: {error}", file=sys.stderr)
        return 1
    if args.format == "json":
        print(json.dumps(result.as_json(), indent=1))
    else:
        sys.stdout.write(format_text(result))
    return 0
