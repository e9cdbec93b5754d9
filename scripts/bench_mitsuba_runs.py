"""Renders, timings, error metrics and tables for scripts/bench_mitsuba.py (see its docstring)."""

import contextlib
import datetime
import json
import math
import os
import platform
import shlex
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import drjit as dr
import mitsuba as mi
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "runner"))
from mcrt.bench import records  # noqa: E402  (standard library only: this venv has it)

# Our max_depth 5 counts bounces after the camera ray; Mitsuba's max_depth counts the camera
# segment too (1 = emitters seen directly), so 6 is the same path length.
MCRT_INTEGRATOR = {"max_depth": 5, "nee": True, "mis": True, "roulette": {"mode": "off"}}
MITSUBA_MAX_DEPTH = 6
REFERENCE_SEED = 1 << 20  # apart from the test renders' seeds 0, 1, 2, ...


def run_quietly(command, stdin=None):
    return subprocess.run(command, input=stdin, capture_output=True, text=True)


def timed(function, *args, **kwargs):
    start = time.perf_counter()
    value = function(*args, **kwargs)
    return value, time.perf_counter() - start


# ---------------------------------------------------------------- renders
def read_exr(path):
    """Every channel of an EXR by name, as (height, width) float64 arrays (Mitsuba reads EXR)."""
    # Mitsuba 3.9.1's EXR reader hangs when Dr.Jit's pool has a single thread.
    threads = dr.thread_count()
    dr.set_thread_count(max(threads, 2))
    bitmap = mi.Bitmap(str(path))
    dr.set_thread_count(threads)
    pixels = np.array(bitmap, dtype=np.float64).reshape(bitmap.height(), bitmap.width(), -1)
    return {field.name: pixels[..., i] for i, field in enumerate(bitmap.struct_())}


def rgb(channels):
    return np.stack([channels[c] for c in "RGB"], axis=-1)


def pinning(threads):
    """The command prefix that runs a 1-thread mcrt-render on the last CPU only ([] otherwise)."""
    return ["taskset", "-c", str(max(os.sched_getaffinity(0)))] if threads == 1 else []


def mcrt_job(scene_path, resolution, spp, seed, threads, sampler):
    """The job of an mcrt-render in these comparisons: MCRT_INTEGRATOR, a square image."""
    return {
        "scene": str(scene_path),
        "resolution": [resolution] * 2,
        "spp": spp,
        "seed": seed,
        "threads": threads,
        "sampler": sampler,
        "integrator": MCRT_INTEGRATOR,
    }


def mcrt_run(binary, job):
    """Runs one job; returns its result line, or exits with mcrt-render's own message."""
    result = run_quietly(
        [*pinning(job.get("threads", 0)), str(binary), "render", "-"], json.dumps(job)
    )
    lines = result.stdout.strip().splitlines()
    line = json.loads(lines[-1]) if lines else {}
    if result.returncode != 0 or line.get("status") != "ok":
        raise SystemExit(
            f"bench_mitsuba: mcrt-render failed (exit {result.returncode}): "
            f"{line.get('message') or result.stderr.strip()}"
        )
    return line


def mcrt_render(binary, job):
    """(render seconds as mcrt-render reports them, scene load and BVH build excluded; RGB)."""
    with tempfile.TemporaryDirectory() as directory:
        exr = Path(directory) / "mcrt.exr"
        line = mcrt_run(binary, {**job, "output": {"exr": str(exr)}})
        return line["timings"]["render_s"], rgb(read_exr(exr))


def mitsuba_render(scene, spp, seed):
    """(seconds of mi.render up to the evaluated image; RGB image)."""
    start = time.perf_counter()
    image = mi.render(scene, spp=spp, seed=seed)
    dr.eval(image)  # JIT variants are lazy: the kernels run here
    dr.sync_thread()
    seconds = time.perf_counter() - start
    return seconds, np.array(image, dtype=np.float64)[..., :3]


def alternate(renderers, spp, threads, repeats, first_seed=1):
    """{label: [(seconds, image)] for seeds first_seed, first_seed + 1, ... (repeats of them)}: one
    untimed warm-up render each (seed 0), then the renderers in turn, A B C A B C ..., so load
    drifting over the run hits all alike. Both renderers' images depend on the seed alone, not on
    the thread count: renders meant as independent samples of the image need seeds of their own."""
    for _, render in renderers:
        render(spp, 0, threads)
    samples = {label: [] for label, _ in renderers}
    for seed in range(first_seed, first_seed + repeats):
        for label, render in renderers:
            samples[label].append(render(spp, seed, threads))
    return samples


@contextlib.contextmanager
def pinned_if_single(threads):
    """With 1 thread, every thread of this process (Dr.Jit's pool too) runs on the last CPU only."""
    if threads != 1:
        yield
        return
    cpus = os.sched_getaffinity(0)
    tasks = [int(task) for task in os.listdir("/proc/self/task")]
    for task in tasks:
        os.sched_setaffinity(task, {max(cpus)})
    try:
        yield
    finally:
        for task in os.listdir("/proc/self/task"):
            os.sched_setaffinity(int(task), cpus)


# ---------------------------------------------------------------- the reference and the errors
def write_exr(path, image):
    """An RGB image as a float32 EXR (R, G, B), for `mcrt bench errors`."""
    threads = dr.thread_count()  # Mitsuba 3.9.1's EXR code hangs with a 1-thread pool (read_exr)
    dr.set_thread_count(max(threads, 2))
    bitmap = mi.Bitmap(np.ascontiguousarray(image, dtype=np.float32), mi.Bitmap.PixelFormat.RGB)
    bitmap.write(str(path))
    dr.set_thread_count(threads)


def run_bench(args, *arguments, stdin=None):
    """`mcrt bench ARGUMENTS` of the project's venv (the runner's measurement model, which this
    venv does not have): its standard output's JSON lines."""
    result = run_quietly([str(args.mcrt_runner), "bench", *arguments, "--renderer",
                          str(args.mcrt)], stdin)
    if result.returncode != 0:
        raise SystemExit(f"bench_mitsuba: mcrt bench {arguments[0]} failed "
                         f"(exit {result.returncode}): {result.stderr.strip()}")
    return [json.loads(line) for line in result.stdout.splitlines() if line.strip()]


def reference_image(args, scene_path):
    """The scene's converged reference as a study's is made (`mcrt bench reference`: chunks of
    Owen-scrambled Sobol merged, their spread its own noise, cached in args.reference_dir under
    its identity); its JSON (path, spp, noise_variance, noise_variance_masked) and the path of
    that JSON for `mcrt bench errors`."""
    job = {"scene": str(scene_path), "resolution": [args.resolution] * 2,
           "integrator": MCRT_INTEGRATOR}
    print(f"reference: {args.reference_spp} spp, cached in {args.reference_dir}", file=sys.stderr)
    (reference,) = run_bench(args, "reference", "-", "--spp", str(args.reference_spp),
                             "--chunks", str(args.reference_chunks), "--seed-base",
                             str(REFERENCE_SEED), "--threads", str(max(args.error_threads)),
                             "--folder", str(args.reference_dir), stdin=json.dumps(job))
    return reference


def errors(args, results, reference):
    """Each render's MSE over all pixels and over those the emitter mask leaves, both less the
    reference's own noise, from `mcrt bench errors` (mcrt-render compare's mask, the runner's
    noise correction); their seed means and standard errors, and the seconds of each render in
    render order."""
    with tempfile.TemporaryDirectory() as directory:
        paths = []
        for index, (_, image) in enumerate(results):
            paths.append(Path(directory) / f"render{index}.exr")
            write_exr(paths[-1], image)
        sidecar = Path(reference["path"]).with_suffix(".json")
        measured = run_bench(args, "errors", str(sidecar), *map(str, paths))
    whole = [line["corrected_mse"] for line in measured]
    masked = [line["corrected_mse_masked"] for line in measured]
    count = len(results)
    return {
        "mse": np.mean(whole),
        "mse_se": np.std(whole, ddof=1) / math.sqrt(count) if count > 1 else math.nan,
        "masked": np.mean(masked),
        "masked_se": np.std(masked, ddof=1) / math.sqrt(count) if count > 1 else math.nan,
        "seconds": [s for s, _ in results],
    }


def label_with_spp(label, scene, spp):
    """The label, with the sample count a Mitsuba sampler really took where it rounded `spp`
    (orthogonal: the square of a prime; its time and error are of that count)."""
    taken = scene.sensors()[0].sampler().sample_count() if scene is not None else spp
    return label if taken == spp else f"{label} (took {taken} spp)"


# ---------------------------------------------------------------- tables
def print_table(headers, rows):
    print("| " + " | ".join(headers) + " |")
    print("| --- | " + " | ".join("---:" for _ in headers[1:]) + " |")
    for row in rows:
        print("| " + " | ".join(str(cell) for cell in row) + " |")


def rate(paths_per_s):
    return f"{paths_per_s / 1e6:.2f} M"


def speed_rows(scene, threads, rates, base):
    """One row per renderer: median and range of paths/s, and the base (mcrt) median over it."""
    medians = {label: statistics.median(values) for label, values in rates.items()}
    return [
        [
            scene,
            threads,
            label,
            rate(medians[label]),
            f"{rate(min(values))}–{rate(max(values))}",
            "—" if label == base else f"{medians[base] / medians[label]:.2f}×",
        ]
        for label, values in rates.items()
    ]


def mean_check(scene, means, base, tolerance_se, tolerance_rel):
    """Rows comparing every renderer's mean pixel with the base's, and whether all agree."""

    def mean_and_se(values):
        return statistics.mean(values), statistics.stdev(values) / math.sqrt(len(values))

    base_mean, base_se = mean_and_se(means[base])
    rows, agreed = [[scene, base, f"{base_mean:.5f}", f"{base_se:.1e}", "—", "—", "—"]], True
    for label, values in means.items():
        if label == base:
            continue
        mean, se = mean_and_se(values)
        relative = mean / base_mean - 1
        deviations = (mean - base_mean) / math.hypot(se, base_se)
        # The relative limit binds only where the renders resolve it (4 s.e. below it).
        resolved = tolerance_se * math.hypot(se, base_se) < tolerance_rel * base_mean
        ok = abs(deviations) <= tolerance_se and (abs(relative) <= tolerance_rel or not resolved)
        agreed &= ok
        verdict = (
            ("ok" if resolved else f"ok ({100 * tolerance_rel:g} % unresolved)")
            if ok
            else "**FAILED**"
        )
        rows.append(
            [
                scene,
                label,
                f"{mean:.5f}",
                f"{se:.1e}",
                f"{100 * relative:+.3f} %",
                f"{deviations:+.1f}",
                verdict,
            ]
        )
    return rows, agreed


def efficiency(error, key, seconds):
    return 1.0 / (error[key] * seconds) if error[key] > 0 else math.inf


def median_efficiency(error, key):
    return efficiency(error, key, statistics.median(error["seconds"]))


def over_best(error, best, key):
    """Efficiency over `best`'s: the ratio of the medians, and its range over the renders paired
    in turn (the k-th of each; alternate() made them side by side), so that a ratio shows how
    far the machine's drift moves it."""
    paired = [
        efficiency(error, key, mine) / efficiency(best, key, theirs)
        for mine, theirs in zip(error["seconds"], best["seconds"], strict=True)
    ]
    return median_efficiency(error, key) / median_efficiency(best, key), min(paired), max(paired)


def best_of(errors_by_label, key, prefix):
    """The label and errors of the most efficient renderer whose label starts with `prefix`."""
    return max(
        ((label, error) for label, error in errors_by_label.items() if label.startswith(prefix)),
        key=lambda item: median_efficiency(item[1], key),
    )


def error_rows(spp, errors_by_label):
    """Rows of MSE, seconds and efficiency 1/(MSE·s), s the median render time; each efficiency
    also over Mitsuba's best at this spp (over_best)."""
    best = {key: best_of(errors_by_label, key, "Mitsuba")[1] for key in ("mse", "masked")}
    rows = []
    for label, error in errors_by_label.items():
        cells = [label, spp]
        for key in ("mse", "masked"):
            cells.append(f"{error[key]:.3e} ± {100 * error[key + '_se'] / error[key]:.0f} %")
        seconds = error["seconds"]
        cells.append(f"{statistics.median(seconds):.3f} ({min(seconds):.3f}–{max(seconds):.3f})")
        for key in ("mse", "masked"):
            ratio, low, high = over_best(error, best[key], key)
            efficiency_cell = f"{median_efficiency(error, key):.4g}"
            cells += [efficiency_cell, f"{ratio:.2f}× ({low:.2f}–{high:.2f})"]
        rows.append(cells)
    return rows


def error_record_rows(scene, spp, threads, errors_by_label):
    """The record's rows (records.KINDS["error_per_second"]): mcrt's best sampler over
    Mitsuba's best, by whole-image and by masked MSE."""
    rows = []
    for key, metric in (("mse", "mse"), ("masked", "mse_masked")):
        mcrt_label, mcrt = best_of(errors_by_label, key, "mcrt")
        mitsuba_label, mitsuba = best_of(errors_by_label, key, "Mitsuba")
        ratio, low, high = over_best(mcrt, mitsuba, key)
        rows.append({
            "scene": Path(scene).stem, "spp": spp, "threads": threads, "metric": metric,
            "ratio": round(ratio, 4), "paired_range": [round(low, 4), round(high, 4)],
            "mcrt": mcrt_label, "mitsuba": mitsuba_label,
            "mcrt_noise_corrected_mse": mcrt[key], "mitsuba_noise_corrected_mse": mitsuba[key],
            "mcrt_seconds": statistics.median(mcrt["seconds"]),
            "mitsuba_seconds": statistics.median(mitsuba["seconds"]),
        })
    return rows


def reference_noise_row(spp, reference, errors_by_label):
    whole, masked = reference["noise_variance"], reference["noise_variance_masked"]
    smallest = min(error["mse"] for error in errors_by_label.values())
    smallest_masked = min(error["masked"] for error in errors_by_label.values())
    return [
        spp,
        f"{whole:.2e}",
        f"{100 * whole / smallest:.1f} %",
        "—" if masked is None else f"{masked:.2e}",
        "—" if masked is None else f"{100 * masked / smallest_masked:.1f} %",
    ]


def print_header(mcrt):
    machine = records.machine()
    version = run_quietly([str(mcrt), "--version"]).stdout.strip()
    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    print("## mcrt-render against Mitsuba 3\n")
    print(f"- date: {datetime.datetime.now(datetime.UTC):%Y-%m-%d %H:%M UTC}")
    print(
        f"- machine: {machine['cpu']}, {machine['isa']}, {os.cpu_count()} logical CPUs "
        f"({len(os.sched_getaffinity(0))} usable), "
        f"{platform.system()} {platform.release()}; load average at start {load}"
    )
    print(f"- mcrt-render: {version} ({mcrt})")
    print(
        f"- Mitsuba {mi.__version__}, Dr.Jit {dr.__version__}, Python {platform.python_version()}; "
        f"libLLVM {os.environ.get('DRJIT_LIBLLVM_PATH', '(system default)')}"
    )
    print(f"- command: `{shlex.join([sys.executable, *sys.argv])}`")


def versions(mcrt):
    """The versions a record of this bench names."""
    return records.versions(
        mcrt,
        mitsuba=f"{mi.__version__} llvm_ad_rgb",
        drjit=dr.__version__,
        libllvm=os.environ.get("DRJIT_LIBLLVM_PATH", "(system default)"),
    )


def add_records_argument(parser):
    parser.add_argument(
        "--records",
        type=Path,
        default=records.DEFAULT_PATH,
        help=f"the JSON-lines file its records are appended to (default {records.DEFAULT_PATH})",
    )


def append_record(args, kind, rows, settings):
    """Appends this run's record of `kind` to args.records (none with --quick: its numbers
    mean nothing) and says where."""
    if args.records is None:
        return
    record = records.make_record(kind, rows, versions=versions(args.mcrt), settings=settings)
    print(f"record: {kind} appended to {records.append(record, args.records)}", file=sys.stderr)
