#!/usr/bin/env python3
"""mcrt-render against Mitsuba 3, side by side in one run: paths per second and error per second.

Prints markdown tables to stdout, headed by the machine, the date, the versions and the command:

1. **Paths per second** on the Cornell box and the 1M-triangle heavy scene, at 1 and 2 threads,
   equal work for both: 256², 64 spp, max_depth 5 (= Mitsuba's 6), NEE + MIS, no roulette,
   independent sampler, box filter; paths = pixels × spp. The renderers alternate (mcrt, Mitsuba,
   mcrt, ...) for --repeats renders each after one untimed warm-up render each (Mitsuba's llvm
   variant JIT-compiles its kernels in it). Timed is what a user waits for, scene load and BVH
   build excluded for both: mcrt-render's own `timings.render_s` from its result line; for
   Mitsuba `mi.render` up to the evaluated image (`dr.eval` + `dr.sync_thread`), after
   `mi.load_dict`. 1-thread renders are pinned to the last CPU (both renderers), so a pool that
   also works on its calling thread cannot use a second core. The same renders check that both
   renderers estimate the same image: the image means must agree within 4 standard errors, and
   within 0.5 % where the renders resolve that, else the script ends with exit 1 (after printing
   everything). --scalar adds Mitsuba's scalar_rgb to these tables.
2. **Error per second** on each scene of --error-scenes (the Cornell box) at 64 and 256 spp, at
   2 and 1 threads: each renderer's images against one converged reference per scene, measured
   by the runner's model, not here: `mcrt bench reference` renders the reference as a study's
   is (--reference-chunks independent chunks merged, their spread its own noise) and `mcrt bench
   errors` gives each image's MSE over all pixels and channels and over the pixels the emitter
   mask leaves (mcrt-render compare; docs/job.md: a pixel is marked when the reference's
   `emitter_fraction` of it or of a neighbour is above 0), both less the reference's noise.
   mcrt uses every sampler of --mcrt-samplers, Mitsuba every sampler of --mitsuba-samplers, all
   printed, Mitsuba's best by each metric the yardstick (orthogonal rounds spp up to the square
   of a prime: its row says so, and its time and error are of what it took). MSEs are averaged
   over --seeds seeds rendered at the first of --error-threads; efficiency = 1 / (MSE × s), s
   the median render time as in 1. At each further thread count the same renderers are timed
   again (--timing-repeats renders each, alternating, after a warm-up) and the MSE is the first
   count's: an image does not depend on the thread count (mcrt-render's is bit-identical), its
   time does. Beside each efficiency over Mitsuba's best stands its range over the renders
   paired in turn (the k-th render of each, made side by side), the spread that the machine's
   drifting speed gives one ratio.

Each part appends a record (machine, ISA, versions, command, date, the numbers) to --records,
results/bench/records.jsonl; `.venv/bin/mcrt bench tables` then rewrites docs/performance.md's
tables and README.md's speed lines from them (docs/performance.md, "How to reproduce").

Mitsuba is a benchmark-only dependency, not in the project's venv. Install it into a venv of its
own (Python 3.11), build mcrt-render as shipped (Release, profile-guided), and run from the
repository root:

    python3 -m venv /tmp/mitsuba-venv && /tmp/mitsuba-venv/bin/pip install mitsuba numpy
    bash scripts/setup.sh      # the project's venv (.venv/bin/mcrt) and the profile-guided build
    /tmp/mitsuba-venv/bin/python scripts/bench_mitsuba.py            # ~30 min on 2 idle cores
    /tmp/mitsuba-venv/bin/python scripts/bench_mitsuba.py --quick    # a minute: checks the script

Each scene's reference is cached in --reference-dir under its identity (the runner's: the job's
converged-image keys, the recipe and the renderer's version), rendered there when missing. The
llvm variant JIT-compiles through the system's libLLVM, found at run time. Dr.Jit 1.5 emits
`llvm.minimum`, which the x86 backend of LLVM 14 and 15 (Debian 12's default) cannot select
("LLVM ERROR: Cannot select ... fminimum"); the script probes for that in a subprocess and stops
with a message. Point Dr.Jit at LLVM 19 without installing anything system-wide:

    apt-get download libllvm19 && dpkg -x libllvm19_*.deb /tmp/llvm19
    export DRJIT_LIBLLVM_PATH=/tmp/llvm19/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1
"""

import argparse
import os
import statistics
import sys
from pathlib import Path

try:
    import bench_mitsuba_runs as runs
    import drjit as dr
    import mitsuba as mi
    import numpy as np
    from bench_mitsuba_scene import make_scene, read_scene
except ImportError as error:
    print(
        f"bench_mitsuba: cannot import mitsuba or numpy ({error}); install them with "
        "`pip install mitsuba numpy` "
        "in a separate venv, see this script's docstring",
        file=sys.stderr,
    )
    sys.exit(2)

# mcrt's candidates for best per sample (docs/samplers.md); "sobol" is Owen-scrambled by default.
MCRT_SAMPLERS = ["sobol", "padded-sobol"]
MITSUBA_SAMPLERS = ["independent", "stratified", "multijitter", "orthogonal", "ldsampler"]
MEAN_TOLERANCE_SE, MEAN_TOLERANCE_REL = 4.0, 0.005
ERROR_HEADERS = [
    "renderer and sampler",
    "spp",
    "MSE",
    "MSE masked",
    "seconds (range)",
    "1/(MSE·s)",
    "vs Mitsuba best (paired range)",
    "1/(MSE masked·s)",
    "vs Mitsuba best (paired range)",
]


def parse_args():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument(
        "--mcrt", default="build/bin/mcrt-render", type=Path, help="the mcrt-render to time"
    )
    parser.add_argument(
        "--scenes",
        nargs="+",
        type=Path,
        default=[Path("configs/scenes/cornell-box.gltf"), Path("configs/scenes/heavy-1m.glb")],
        help="scenes of the paths/s tables",
    )
    parser.add_argument(
        "--error-scenes",
        nargs="+",
        type=Path,
        default=[Path("configs/scenes/cornell-box.gltf")],
        help="scenes of the error tables (each needs a converged reference: minutes per scene)",
    )
    parser.add_argument("--resolution", type=int, default=256)
    parser.add_argument(
        "--spp", type=int, default=64, help="samples per pixel of the paths/s renders"
    )
    parser.add_argument(
        "--repeats", type=int, default=5, help="timed renders per renderer and configuration"
    )
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    parser.add_argument(
        "--scalar", action="store_true", help="also time Mitsuba's scalar_rgb (slow)"
    )
    parser.add_argument("--error-spp", type=int, nargs="+", default=[64, 256])
    parser.add_argument(
        "--error-threads",
        type=int,
        nargs="+",
        default=[2, 1],
        help="thread counts of the error tables; the first renders the seeds, the others re-time",
    )
    parser.add_argument(
        "--timing-repeats",
        type=int,
        default=2,
        help="renders per renderer that time the error tables' further thread counts",
    )
    parser.add_argument("--mcrt-samplers", nargs="+", default=MCRT_SAMPLERS)
    parser.add_argument(
        "--seeds", type=int, default=4, help="seeds the error table's MSE is averaged over"
    )
    parser.add_argument("--mitsuba-samplers", nargs="+", default=MITSUBA_SAMPLERS)
    parser.add_argument("--reference-spp", type=int, default=4096)
    parser.add_argument(
        "--reference-chunks",
        type=int,
        default=16,
        help="independent renders the reference is merged from; their spread is its noise",
    )
    parser.add_argument(
        "--mcrt-runner",
        type=Path,
        default=Path(".venv/bin/mcrt"),
        help="the project's `mcrt`, whose `mcrt bench reference` and `mcrt bench errors` make "
        "the reference and measure every error (the runner's model; this venv lacks it)",
    )
    runs.add_records_argument(parser)
    parser.add_argument(
        "--reference-dir",
        type=Path,
        default=Path("build/bench_mitsuba"),
        help="where the converged references are, SCENE-IDENTITY.exr with a .json beside it: "
        "one of the same identity (job, recipe, renderer version) is used, else rendered there",
    )
    parser.add_argument("--only", choices=["speed", "error"], help="run only one of the two parts")
    parser.add_argument(
        "--quick",
        action="store_true",
        help="64², 2 repeats, small spp and reference: "
        "checks the script end to end in about a minute; the numbers mean nothing",
    )
    args = parser.parse_args()
    if args.quick:
        args.resolution, args.spp, args.repeats, args.error_spp = 64, 8, 2, [4, 16]
        args.seeds, args.reference_spp, args.timing_repeats = 2, 256, 1
        args.reference_chunks, args.records = 4, None
    return args


def check_llvm_variant():
    """The llvm variant, or an exit with the reason: an unsupported libLLVM aborts the process,
    so a kernel with a float minimum (as the path integrator emits) is compiled in a subprocess."""
    variant = "llvm_ad_rgb"
    if variant not in mi.variants():
        raise SystemExit(f"bench_mitsuba: this Mitsuba build has no {variant}")
    probe = (
        f"import drjit as dr, mitsuba as mi; mi.set_variant('{variant}'); "
        "print(dr.minimum(mi.Float(1, 2) * 2, 0.95))"
    )
    result = runs.run_quietly([sys.executable, "-c", probe])
    if result.returncode != 0:
        raise SystemExit(
            f"bench_mitsuba: {variant}'s kernels do not compile with this libLLVM "
            f"({result.stderr.strip().splitlines()[-1:]}); set DRJIT_LIBLLVM_PATH to LLVM 19, "
            "see this script's docstring"
        )
    return variant


def mitsuba_renderer(variant, scene, label=None):
    def render(spp, seed, threads):
        mi.set_variant(variant)
        dr.set_thread_count(threads)
        with runs.pinned_if_single(threads):
            return runs.mitsuba_render(scene, spp, seed)

    return label or f"Mitsuba {variant}", render


def mcrt_renderer(args, scene_path, sampler, label="mcrt-render"):
    def render(spp, seed, threads):
        job = runs.mcrt_job(scene_path, args.resolution, spp, seed, threads, sampler)
        return runs.mcrt_render(args.mcrt, job)

    return label, render


# ---------------------------------------------------------------- 1. paths per second
def speed_part(args, variants):
    """Paths/s rows and the mean check's rows for every scene; returns whether the check passed."""
    speed_rows, mean_rows, agreed, record_rows = [], [], True, []
    for scene_index, scene_path in enumerate(args.scenes):
        primitives, camera = read_scene(scene_path)
        renderers = [mcrt_renderer(args, scene_path, {"type": "independent"})]
        for variant in variants:
            mi.set_variant(variant)
            scene, load_s = runs.timed(
                make_scene,
                primitives,
                camera,
                resolution=args.resolution,
                max_depth=runs.MITSUBA_MAX_DEPTH,
                sampler="independent",
                spp=args.spp,
            )
            print(
                f"{scene_path.name}: {sum(len(p['faces']) for p in primitives):,} triangles; "
                f"Mitsuba {variant} load_dict {load_s:.2f} s (not timed)",
                file=sys.stderr,
            )
            renderers.append(mitsuba_renderer(variant, scene))
        means = {label: [] for label, _ in renderers}
        for thread_index, threads in enumerate(args.threads):
            # Fresh seeds for every scene and thread count: the same seed gives the same image at
            # any thread count, and the mean check below counts every render as independent.
            first_seed = 1 + (scene_index * len(args.threads) + thread_index) * args.repeats
            samples = runs.alternate(renderers, args.spp, threads, args.repeats, first_seed)
            paths = args.resolution**2 * args.spp
            rates = {label: [paths / s for s, _ in results] for label, results in samples.items()}
            for label, results in samples.items():
                means[label] += [float(image.mean()) for _, image in results]
            speed_rows += runs.speed_rows(scene_path.name, threads, rates, renderers[0][0])
            record_rows += speed_record_rows(scene_path, threads, rates, renderers[0][0])
        rows, ok = runs.mean_check(
            scene_path.name, means, renderers[0][0], MEAN_TOLERANCE_SE, MEAN_TOLERANCE_REL
        )
        mean_rows += rows
        agreed &= ok
    print(
        f"\n### Paths per second ({args.resolution}², {args.spp} spp, max_depth 5, NEE + MIS, "
        f"no roulette, independent sampler, box filter; median and range of {args.repeats} "
        "alternating renders after a "
        "warm-up that includes JIT compilation; scene load and BVH build excluded for both)\n"
    )
    runs.print_table(
        ["scene", "threads", "renderer", "paths/s (median)", "range", "mcrt / this"], speed_rows
    )
    print(
        f"\n### Check: the same image (mean pixel over every render above; fail beyond "
        f"{MEAN_TOLERANCE_SE:g} standard errors or {100 * MEAN_TOLERANCE_REL:g} %)\n"
    )
    runs.print_table(
        ["scene", "renderer", "mean pixel", "± s.e.", "against mcrt", "standard errors", "check"],
        mean_rows,
    )
    settings = {"resolution": args.resolution, "spp": args.spp, "max_depth": 5, "nee": True,
                "mis": True, "roulette": "off", "sampler": "independent",
                "repeats": args.repeats, "means_agree": agreed}
    runs.append_record(args, "paths_per_second", record_rows, settings)
    return agreed


def speed_record_rows(scene_path, threads, rates, base):
    """The record's rows (records.KINDS["paths_per_second"]): mcrt over Mitsuba llvm."""
    medians = {label: statistics.median(values) for label, values in rates.items()}
    return [
        {"scene": scene_path.stem, "threads": threads, "renderer": label,
         "ratio": round(medians[base] / medians[label], 4),
         "mcrt_paths_per_s": medians[base], "mcrt_range": [min(rates[base]), max(rates[base])],
         "other_paths_per_s": medians[label], "other_range": [min(values), max(values)]}
        for label, values in rates.items() if label != base and label.endswith("llvm_ad_rgb")
    ]


# ---------------------------------------------------------------- 2. error per second
def error_part(args, variant):
    for scene_path in args.error_scenes:
        error_tables(args, variant, scene_path)


def error_tables(args, variant, scene_path):
    """The error-per-second table of one scene at each of --error-threads, and its noise table."""
    reference = runs.reference_image(args, scene_path)
    first_threads, *other_threads = args.error_threads
    print(
        f"\n### Error per second ({scene_path.name}, {args.resolution}², MSE averaged over "
        f"{args.seeds} seeds rendered at {first_threads} threads, seconds = median render time; "
        f"reference: mcrt-render {reference['spp']} spp in {args.reference_chunks} chunks, its "
        "noise from their spread subtracted (`mcrt bench errors`); masked: the pixels the "
        "emitter mask of docs/job.md leaves)"
    )
    primitives, camera = read_scene(scene_path)
    mi.set_variant(variant)
    rows = {threads: [] for threads in args.error_threads}
    noise_rows, record_rows = [], []
    for spp in args.error_spp:
        renderers = [
            mcrt_renderer(args, scene_path, {"type": sampler}, f"mcrt-render {sampler}")
            for sampler in args.mcrt_samplers
        ]
        scenes = [None] * len(renderers)
        for sampler in args.mitsuba_samplers:
            scene = make_scene(
                primitives,
                camera,
                resolution=args.resolution,
                max_depth=runs.MITSUBA_MAX_DEPTH,
                sampler=sampler,
                spp=spp,
            )
            scenes.append(scene)
            renderers.append(mitsuba_renderer(variant, scene, f"Mitsuba {variant} {sampler}"))
        shown = [
            runs.label_with_spp(label, scene, spp)
            for (label, _), scene in zip(renderers, scenes, strict=True)
        ]
        samples = runs.alternate(renderers, spp, first_threads, args.seeds)
        errors = {
            name: runs.errors(args, samples[label], reference)
            for name, (label, _) in zip(shown, renderers, strict=True)
        }
        rows[first_threads] += runs.error_rows(spp, errors)
        record_rows += runs.error_record_rows(scene_path, spp, first_threads, errors)
        noise_rows.append(runs.reference_noise_row(spp, reference, errors))
        for threads in other_threads:
            timings = runs.alternate(renderers, spp, threads, args.timing_repeats)
            retimed = {
                name: {**errors[name], "seconds": [s for s, _ in timings[label]]}
                for name, (label, _) in zip(shown, renderers, strict=True)
            }
            rows[threads] += runs.error_rows(spp, retimed)
            record_rows += runs.error_record_rows(scene_path, spp, threads, retimed)
    for threads, thread_rows in rows.items():
        retimed_note = (
            ""
            if threads == first_threads
            else f"; MSE as at {first_threads}, seconds the median of {args.timing_repeats} renders"
        )
        print(f"\n{threads} thread(s){retimed_note}:\n")
        runs.print_table(ERROR_HEADERS, thread_rows)
    print(
        "\nThe reference's own noise (the variance of its merged chunks, mean over pixels), "
        "subtracted above; shown against the smallest MSE at each spp:\n"
    )
    runs.print_table(
        ["spp", "reference variance", "of smallest MSE", "masked", "of smallest masked MSE"],
        noise_rows,
    )
    settings = {"resolution": args.resolution, "seeds": args.seeds,
                "timing_repeats": args.timing_repeats, "mcrt_samplers": args.mcrt_samplers,
                "mitsuba_samplers": args.mitsuba_samplers,
                "reference": {"spp": reference["spp"], "chunks": args.reference_chunks,
                              "identity": reference["identity"]}}
    runs.append_record(args, "error_per_second", record_rows, settings)


def main():
    args = parse_args()
    if not os.access(args.mcrt, os.X_OK):
        raise SystemExit(
            f"bench_mitsuba: --mcrt {args.mcrt} is not an executable mcrt-render; build it "
            "(see this script's docstring) or point --mcrt at one"
        )
    if args.only != "speed" and not os.access(args.mcrt_runner, os.X_OK):
        raise SystemExit(
            f"bench_mitsuba: --mcrt-runner {args.mcrt_runner} is not the project's mcrt; "
            "run `bash scripts/setup.sh` or point --mcrt-runner at one"
        )
    variant = check_llvm_variant()
    mi.set_log_level(
        mi.LogLevel.Error
    )  # its warnings would land in the markdown; see label_with_spp
    runs.print_header(args.mcrt)
    variants = [variant] + (["scalar_rgb"] if args.scalar else [])
    agreed = True
    if args.only != "error":
        agreed = speed_part(args, variants)
    if args.only != "speed":
        error_part(args, variant)
    if not agreed:
        print(
            "bench_mitsuba: the renderers' mean images disagree (see the check table): the scenes "
            "they render are not the same, so the comparison above is void",
            file=sys.stderr,
        )
        sys.exit(1)


if __name__ == "__main__":
    np.seterr(all="raise")
    main()
