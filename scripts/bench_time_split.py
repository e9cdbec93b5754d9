"""Where each renderer's time goes, side by side: Embree's traversal against its own code.

bench_mitsuba.py's paths/s job (256², 64 spp, independent sampler, max_depth 5, NEE + MIS, no
roulette), at --threads threads (1: pinned to the last CPU), rendered by mcrt-render and by
Mitsuba 3's llvm variant in turn, --rounds times, each process under `perf record -e
cpu-clock` (a software clock, so it also samples in a VM without hardware counters). A
process's CPU seconds are split by shared object: Embree (the system's libembree3 for
mcrt-render, the one Mitsuba ships for Mitsuba) against the renderer's own code (mcrt-render
and libm; Mitsuba's JIT-compiled kernels). What is not rendering is taken out: mcrt-render's
BVH build (its result line's bvh_s, inside Embree, on every thread) and scene load (load_s,
its own code); Mitsuba's Embree counts only its traversal symbols (intersect, occluded), and
its renders include one warm-up render.

Per path, each share times the render's CPU seconds (wall seconds times threads) over the
paths rendered. Those compare across the two renderers only while the machine keeps one
speed: the ranges of the render times say whether it did. The ratio of own code to Embree
within one process does not depend on that; the last line says what it gives where both
renderers spend the same Embree time per path.

Each run appends a record to --records (results/bench/records.jsonl; docs/performance.md).

Run from the repository root with Mitsuba's venv (bench_mitsuba.py's docstring installs it);
needs `perf` on PATH:

    /tmp/mitsuba-venv/bin/python scripts/bench_time_split.py --mcrt build/bin/mcrt-render
    /tmp/mitsuba-venv/bin/python scripts/bench_time_split.py --scene configs/scenes/heavy-1m.glb
    /tmp/mitsuba-venv/bin/python scripts/bench_time_split.py --threads 2
"""

import argparse
import json
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import bench_mitsuba_runs as runs

RESOLUTION, SPP = 256, 64


def perf_record(data, command):
    """Runs `command` under the sampling clock into `data`; returns its standard output."""
    result = subprocess.run(
        ["perf", "record", "-q", "-e", "cpu-clock", "-F", "999", "-o", str(data), "--", *command],
        capture_output=True,
        text=True,
    )
    if result.returncode != 0:
        raise SystemExit(
            f"bench_time_split: {command[0]} failed under perf: {result.stderr.strip()}"
        )
    return result.stdout


def seconds_by(data, sort, **filters):
    """{dso or symbol: CPU seconds} of a profile (cpu-clock counts nanoseconds)."""
    report = subprocess.run(
        ["perf", "report", "-i", str(data), "--sort", sort, "--stdio"]
        + [f"--{key}={value}" for key, value in filters.items()],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    total = float(re.search(r"Event count \(approx\.\): (\d+)", report).group(1)) / 1e9
    seconds = {}
    for line in report.splitlines():
        match = re.match(r"\s*([\d.]+)%\s+(?:\[\.\] )?(.+?)\s*$", line)
        if match:
            seconds[match.group(2)] = float(match.group(1)) / 100 * total
    return seconds


def own_code(dso):
    """Whether a shared object is the renderer's own code: not Embree, the kernel or Python."""
    return dso.startswith(("mcrt-render", "libm.so", "[JIT]"))


def mcrt_process(args, directory, name):
    """(render seconds, Embree seconds in them, own-code seconds in them, [timed render
    seconds], renders) of one mcrt-render of the job in directory/job.json."""
    job_file = directory / "job.json"
    data = directory / f"{name}.data"
    out = perf_record(data, [*runs.pinning(args.threads), str(args.mcrt), "render", str(job_file)])
    timings = json.loads(out.strip().splitlines()[-1])["timings"]
    by_dso = seconds_by(data, "dso")
    embree = sum(s for dso, s in by_dso.items() if dso.startswith("libembree3"))
    own = sum(s for dso, s in by_dso.items() if own_code(dso))
    render = timings["render_s"]
    build = timings["bvh_s"] * args.threads
    return render, embree - build, own - timings["load_s"], [render], 1


def mitsuba_process(args, directory, name):
    """The same for one Mitsuba process: the split over all its renders, the warm-up included;
    the timed renders' seconds alone in the list."""
    data = directory / f"{name}.data"
    out = perf_record(data, mitsuba_child_command(args.scene, args.renders, args.threads))
    by_dso = seconds_by(data, "dso")
    embree_symbols = seconds_by(data, "sym", dsos="libembree3.so")
    traversal = sum(s for sym, s in embree_symbols.items() if re.search("ntersect|ccluded", sym))
    own = sum(s for dso, s in by_dso.items() if own_code(dso))
    warm_up, *timed = (float(s) for s in out.split())
    return warm_up + sum(timed), traversal, own, timed, len(timed) + 1


def mitsuba_child_command(scene, renders, threads):
    """The command of a Mitsuba process that prints the seconds of a warm-up render and of
    `renders` more (mitsuba_child), pinned to one CPU at 1 thread."""
    command = [sys.executable, __file__, "--mitsuba-child", "--scene", str(scene)]
    command += ["--renders", str(renders), "--threads", str(threads)]
    return [*runs.pinning(threads), *command]


def mitsuba_child(args):
    """Prints the seconds of a warm-up render and --renders more, in the profiled process."""
    import drjit as dr
    import mitsuba as mi
    from bench_mitsuba_scene import make_scene, read_scene

    mi.set_variant("llvm_ad_rgb")
    dr.set_thread_count(args.threads)
    primitives, camera = read_scene(args.scene)
    scene = make_scene(
        primitives,
        camera,
        resolution=RESOLUTION,
        max_depth=runs.MITSUBA_MAX_DEPTH,
        sampler="independent",
        spp=SPP,
    )
    for seed in range(args.renders + 1):
        print(runs.mitsuba_render(scene, SPP, seed)[0])


def table_row(label, processes, threads):
    """One renderer's row: seconds per timed render, and the split of all render CPU time."""
    renders = [seconds for *_, timed, _ in processes for seconds in timed]
    render_total = sum(p[0] for p in processes) * threads
    embree = sum(p[1] for p in processes) / render_total
    own = sum(p[2] for p in processes) / render_total
    microseconds_per_path = (
        render_total / sum(p[4] for p in processes) / (RESOLUTION**2 * SPP) * 1e6
    )
    cells = [
        label,
        f"{statistics.median(renders):.2f} ({min(renders):.2f}–{max(renders):.2f})",
        f"{embree:.1%}",
        f"{own:.1%}",
        f"{own / embree:.2f}",
        f"{embree * microseconds_per_path:.2f}",
        f"{own * microseconds_per_path:.2f}",
    ]
    per_path = (embree * microseconds_per_path, own * microseconds_per_path)
    return "| " + " | ".join(cells) + " |", own / embree, per_path


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--mcrt", type=Path, default=Path("build/bin/mcrt-render"))
    parser.add_argument("--scene", type=Path, default=Path("configs/scenes/cornell-box.gltf"))
    parser.add_argument("--rounds", type=int, default=3, help="alternations of the two renderers")
    parser.add_argument(
        "--renders", type=int, default=3, help="timed renders per renderer and round"
    )
    parser.add_argument("--threads", type=int, default=1, choices=[1, 2])
    runs.add_records_argument(parser)
    parser.add_argument("--mitsuba-child", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.mitsuba_child:
        return mitsuba_child(args)
    start = time.time()
    mcrt, mitsuba = [], []
    with tempfile.TemporaryDirectory() as name:
        directory = Path(name)
        job = runs.mcrt_job(args.scene, RESOLUTION, SPP, 0, args.threads, {"type": "independent"})
        (directory / "job.json").write_text(json.dumps(job))
        for r in range(args.rounds):
            mcrt += [mcrt_process(args, directory, f"mcrt-{r}-{i}") for i in range(args.renders)]
            mitsuba.append(mitsuba_process(args, directory, f"mitsuba-{r}"))
    print(
        f"\n{args.scene.name}, {RESOLUTION}², {SPP} spp, {args.threads} thread(s); "
        f"{args.rounds} rounds of {args.renders} renders each ({time.time() - start:.0f} s); "
        "shares of render CPU time (wall seconds times threads)"
    )
    print(
        "| renderer | s per render, median (range) | Embree | own code | own / Embree "
        "| CPU µs per path: Embree | own code |"
    )
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: |")
    mcrt_row, mcrt_ratio, (mcrt_embree, mcrt_own) = table_row("mcrt-render", mcrt, args.threads)
    mitsuba_row, mitsuba_ratio, (mitsuba_embree, mitsuba_own) = table_row(
        "Mitsuba llvm_ad_rgb", mitsuba, args.threads
    )
    print(mcrt_row)
    print(mitsuba_row)
    print(
        f"\nPer path Mitsuba spends {mitsuba_embree / mcrt_embree:.2f}x our time in Embree and "
        f"{mitsuba_own / mcrt_own:.2f}x in its own code (while the machine kept one speed)."
    )
    print(
        f"At equal Embree time per path, whatever the speed: Mitsuba's own code costs "
        f"{mitsuba_ratio / mcrt_ratio:.2f}x ours, and the two parts together make mcrt-render "
        f"{(1 + mitsuba_ratio) / (1 + mcrt_ratio):.2f}x as fast."
    )
    rows = [
        {"scene": args.scene.stem, "threads": args.threads, "renderer": renderer,
         "embree_us_per_path": embree, "own_us_per_path": own}
        for renderer, embree, own in (
            ("mcrt-render", mcrt_embree, mcrt_own),
            ("Mitsuba llvm_ad_rgb", mitsuba_embree, mitsuba_own),
        )
    ]
    settings = {"resolution": RESOLUTION, "spp": SPP, "sampler": "independent",
                "counter": "perf cpu-clock", "rounds": args.rounds, "renders": args.renders}
    runs.append_record(args, "time_split", rows, settings)


if __name__ == "__main__":
    main()
