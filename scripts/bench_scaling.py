"""How much each renderer gains from a second thread, measured pair by pair.

bench_mitsuba.py's paths/s job (256², 64 spp, independent sampler, max_depth 5, NEE + MIS, no
roulette), rendered in rounds: Mitsuba 3's llvm variant at 1 thread and at 2, then mcrt-render
at 1 and at 2 (1 thread: pinned to the last CPU). A round takes about half a minute, so its two
gains, 1-thread seconds over 2-thread seconds, compare renders made at one machine speed; a
block of 1-thread renders against a later block of 2-thread ones does not, on a machine whose
speed drifts. Mitsuba's seconds are the median of --renders renders after a warm-up, in one
process per thread count (bench_time_split.py's child). mcrt-render's CPU seconds per render,
its process's user and system time less scene load and BVH build, also give its CPU time per
path at 1 and 2 threads: the same if its two threads slow each other down in no way.

Each run appends a record to --records (results/bench/records.jsonl; docs/performance.md).

Run from the repository root with Mitsuba's venv (bench_mitsuba.py's docstring installs it):

    /tmp/mitsuba-venv/bin/python scripts/bench_scaling.py                 # 7 rounds, 4 min
    /tmp/mitsuba-venv/bin/python scripts/bench_scaling.py --scene configs/scenes/heavy-1m.glb
"""

import argparse
import resource
import statistics
from pathlib import Path

import bench_mitsuba_runs as runs
from bench_time_split import RESOLUTION, SPP, mitsuba_child_command

PATHS = RESOLUTION**2 * SPP


def children_cpu_seconds():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def mcrt_seconds(binary, scene, threads, seed):
    """(wall seconds, CPU seconds) of one mcrt-render's render."""
    job = runs.mcrt_job(scene, RESOLUTION, SPP, seed, threads, {"type": "independent"})
    before = children_cpu_seconds()
    timings = runs.mcrt_run(binary, job)["timings"]
    cpu = children_cpu_seconds() - before - timings["load_s"] - timings["bvh_s"] * threads
    return timings["render_s"], cpu


def mitsuba_seconds(scene, threads, renders):
    """The median wall seconds of a Mitsuba process's timed renders."""
    result = runs.run_quietly(mitsuba_child_command(scene, renders, threads))
    if result.returncode != 0:
        raise SystemExit(f"bench_scaling: Mitsuba failed: {result.stderr.strip()}")
    _warm_up, *timed = (float(s) for s in result.stdout.split())
    return statistics.median(timed)


def spread(values):
    """Median (range), to 3 decimals."""
    return f"{statistics.median(values):.3f} ({min(values):.3f}–{max(values):.3f})"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--mcrt", type=Path, default=Path("build/bin/mcrt-render"))
    parser.add_argument("--scene", type=Path, default=Path("configs/scenes/cornell-box.gltf"))
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument(
        "--renders", type=int, default=2, help="Mitsuba's timed renders per process"
    )
    runs.add_records_argument(parser)
    args = parser.parse_args()
    scene = args.scene.resolve()
    rounds = []
    for r in range(args.rounds):
        mitsuba = [mitsuba_seconds(scene, threads, args.renders) for threads in (1, 2)]
        (mcrt_1, cpu_1), (mcrt_2, cpu_2) = (mcrt_seconds(args.mcrt, scene, t, r) for t in (1, 2))
        rounds.append((mitsuba[0] / mitsuba[1], mcrt_1 / mcrt_2, cpu_1, cpu_2))
        print(
            f"round {r}: Mitsuba {mitsuba[0]:.2f} / {mitsuba[1]:.2f} s = {rounds[-1][0]:.2f}x, "
            f"mcrt-render {mcrt_1:.2f} / {mcrt_2:.2f} s = {rounds[-1][1]:.2f}x, "
            f"its CPU {cpu_1:.2f} / {cpu_2:.2f} s",
            flush=True,
        )
    print(f"\n{args.scene.name}, {RESOLUTION}², {SPP} spp; median (range) of {args.rounds} rounds")
    print(
        f"gain from 1 to 2 threads: Mitsuba llvm {spread([r[0] for r in rounds])}, "
        f"mcrt-render {spread([r[1] for r in rounds])}"
    )
    rows = [
        {"scene": args.scene.stem, "renderer": renderer, "gain": statistics.median(gains),
         "range": [min(gains), max(gains)]}
        for renderer, gains in (
            ("mcrt-render", [r[1] for r in rounds]),
            ("Mitsuba llvm_ad_rgb", [r[0] for r in rounds]),
        )
    ]
    settings = {"resolution": RESOLUTION, "spp": SPP, "sampler": "independent",
                "rounds": args.rounds, "renders": args.renders}
    runs.append_record(args, "scaling", rows, settings)
    per_path = [[r[i] / PATHS * 1e6 for r in rounds] for i in (2, 3)]
    print(
        f"mcrt-render CPU µs per path: 1 thread {spread(per_path[0])}, 2 threads "
        f"{spread(per_path[1])}; 2 over 1 {spread([r[3] / r[2] for r in rounds])}"
    )


if __name__ == "__main__":
    main()
