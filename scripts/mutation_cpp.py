#!/usr/bin/env python3
"""Mutation testing of every renderer source file (docs/testing.md).

    python3 scripts/mutation_cpp.py [--per-file 1] [--seed 1] [--budget-minutes 40]

Every non-test .cpp and .h under renderer/ is in the draw (test files, test-support headers and
fuzz harnesses are not), so a new source file is mutated without being listed here.
universalmutator (`mutate`, a regex mutator from PyPI in runner/pyproject.toml's dev extras)
writes every mutant of each file; a fixed-seed sample of them is applied one at a time in
place, the file's test targets are rebuilt in the build folder and the tests that exercise that
file are run: for the files in TARGETS only the ctest tests named there, for the others every
ctest test, and for the command line (renderer/cmd/) also the end-to-end tests that run
mcrt-render (CLI_PYTEST). A mutant the build rejects does not count and is listed; one that
fails or times out a test is killed; one that passes them all survives and its diff is printed
for review (a survivor is either a gap in the tests or an equivalent mutant). The original file
is restored after every mutant, and on Ctrl-C or SIGTERM. Sampling is per file, up to
--per-file compiling mutants each, round robin over the files in a seeded random order, and
stops starting new mutants after --budget-minutes, so a short budget still spreads over all
folders.

Most regex mutants do not compile, so each is first checked with the compiler's -fsyntax-only
on one translation unit (the file itself, or for a header a .cpp that includes it, from the
build folder's compile_commands.json): a few seconds instead of a rebuild of the test targets.
"""

import argparse
import difflib
import json
import os
import random
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# file -> (build targets, ctest regex of the tests that exercise it)
RENDER_TARGETS = ["render_test"]
SAMPLER_TARGETS = ["samplers_test", "render_test"]
TARGETS = {
    "renderer/render/path_tracer.cpp": (
        RENDER_TARGETS, r"^(WhiteFurnace|ClosedEnclosure|RussianRoulette|NextEventEstimation|"
                        r"DiskLight|MultiLight|DimensionMap)\."),
    "renderer/render/lights.cpp": (
        RENDER_TARGETS, r"^(LightSampling|MultiLight|NextEventEstimation|DiskLight|"
                        r"ClosedEnclosure)\."),
    "renderer/render/bsdf.cpp": (
        RENDER_TARGETS, r"^(BsdfSampling|LambertPdf|WhiteFurnace|ClosedEnclosure|"
                        r"NextEventEstimation)\."),
    "renderer/render/bsdf.h": (
        RENDER_TARGETS, r"^(BsdfSampling|LambertPdf|WhiteFurnace|MultiLight|"
                        r"NextEventEstimation)\."),
    "renderer/render/sampling_math.h": (
        RENDER_TARGETS, r"^(PowerHeuristic|HemisphereWarps|BsdfSampling|LightSampling|"
                        r"NextEventEstimation|MultiLight)\."),
    "renderer/render/dimensions.h": (
        RENDER_TARGETS, r"^(DimensionMap|NextEventEstimation|Determinism)\."),
    "renderer/samplers/latin_hypercube_sampler.cpp": (
        SAMPLER_TARGETS, r"^(PartialSampleSets|Unbiasedness|SamplerContract|LatinHypercube)"),
    "renderer/samplers/stratified_sampler.cpp": (
        SAMPLER_TARGETS, r"^(PartialSampleSets|Unbiasedness|SamplerContract|Stratified)"),
    "renderer/samplers/multijitter_sampler.cpp": (
        SAMPLER_TARGETS, r"^(PartialSampleSets|Unbiasedness|SamplerContract|Multijitter)"),
    "renderer/samplers/padded_sobol_sampler.cpp": (
        SAMPLER_TARGETS, r"^(PartialSampleSets|Unbiasedness|SamplerContract|PaddedSobol)"),
    "renderer/samplers/sobol_sampler.cpp": (
        SAMPLER_TARGETS, r"^(PartialSampleSets|Unbiasedness|SamplerContract|SobolSampler|"
                         r"Discrepancy)\."),
    "renderer/samplers/owen_scrambling.h": (
        SAMPLER_TARGETS, r"^(PartialSampleSets|Unbiasedness|SamplerContract|SobolSampler|"
                         r"PaddedSobol|ZSobol|Discrepancy)"),
    "renderer/samplers/halton_sampler.cpp": (
        SAMPLER_TARGETS, r"^(PartialSampleSets|Unbiasedness|SamplerContract|HaltonSampler|"
                         r"HammersleySampler|RadicalInverse|Discrepancy)\."),
    "renderer/samplers/zsobol_sampler.cpp": (
        SAMPLER_TARGETS, r"^(PartialSampleSets|Unbiasedness|SamplerContract|ZSobolSampler)\."),
    "renderer/render/ray_offset.h": (
        RENDER_TARGETS, r"^(RayOffset|Stability|WhiteFurnace|ClosedEnclosure|TinyLight|"
                        r"NextEventEstimation)\."),
    "renderer/render/shadow_batch.cpp": (
        RENDER_TARGETS, r"^(PacketsTest|WhiteFurnace|NextEventEstimation|Determinism|"
                        r"MultiLight)\."),
}

# header -> a translation unit that includes it, for the syntax check (the others are found by
# their #include lines)
INCLUDED_BY = {
    "renderer/render/bsdf.h": "renderer/render/bsdf.cpp",
    "renderer/render/sampling_math.h": "renderer/render/lights.cpp",
    "renderer/render/dimensions.h": "renderer/render/path_tracer.cpp",
    "renderer/samplers/owen_scrambling.h": "renderer/samplers/sobol_sampler.cpp",
    "renderer/render/ray_offset.h": "renderer/render/path_tracer.cpp",
}

# The suites every mutant of the estimator's and the samplers' files meets besides its own: the
# configuration matrix renders every job key, the distribution tests every randomized sampler.
EXTRA_SUITES = {"render_test": "ConfigurationMatrix", "samplers_test": "SamplerDistribution"}

# The end-to-end tests that run mcrt-render itself, for mutants of the command line
# (test_docs_commands.py is left out: it runs whole studies, minutes per mutant).
CLI_PYTEST = ["tests/test_canonical_jobs.py", "tests/test_security_worker.py",
              "tests/test_versions_and_help.py", "tests/test_faults_processes.py",
              "tests/test_bench.py"]

# folder -> the test targets that link its library (every ctest test is run for them)
FOLDER_TARGETS = {
    "render": ["render_test"],
    "samplers": ["samplers_test", "render_test"],
    "image": ["film_test", "image_io_test", "metrics_test", "compare_command_test", "render_test"],
    "scene": ["gltf_loader_test", "scene_folder_test", "render_test"],
    "util": ["util_test", "samplers_test", "render_test"],
    "cmd": ["mcrt-render", "compare_command_test"],
}

NOT_SOURCES = ("_test.cpp", "_test_support.h", "_test_util.h")


def source_files():
    """Every renderer source file: .cpp and .h under renderer/, without tests and fuzzers."""
    return [str(path.relative_to(ROOT)) for path in sorted((ROOT / "renderer").rglob("*"))
            if path.suffix in (".cpp", ".h") and not path.name.endswith(NOT_SOURCES)
            and not path.name.startswith("fuzz_")]


def plan(relative):
    """(build targets, ctest regex or None for all, pytest files) of a file."""
    if relative in TARGETS:
        targets, regex = TARGETS[relative]
        extra = "|".join(EXTRA_SUITES[t] for t in targets if t in EXTRA_SUITES)
        return targets, f"({regex})|^({extra})", []
    folder = relative.split("/")[1]
    return FOLDER_TARGETS[folder], None, CLI_PYTEST if folder == "cmd" else []


def run(command, timeout):
    """(exit code, output) of a command from the repository root; a timeout counts as failure."""
    try:
        done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=timeout)
        return done.returncode, done.stdout + done.stderr
    except subprocess.TimeoutExpired:
        return -1, f"timed out after {timeout} s"


def build(build_dir, targets):
    target_args = ["--target", *targets] if targets else []
    return run(["cmake", "--build", str(build_dir), *target_args], timeout=1800)[0] == 0


def tests_pass(build_dir, regex, pytest_files, timeout):
    regex_args = ["-R", regex] if regex else []
    code, _ = run(["ctest", "--test-dir", str(build_dir), "-j2", *regex_args,
                   "--timeout", str(timeout)], timeout=timeout * 20)
    if code != 0 or not pytest_files:
        return code == 0
    # The end-to-end tests find the mutated renderer through MCRT_RENDER (tests/conftest.py).
    os.environ["MCRT_RENDER"] = str((build_dir / "bin" / "mcrt-render").resolve())
    code, _ = run([sys.executable, "-m", "pytest", "-q", "-x", "-n", "2", "-p", "no:cacheprovider",
                   *pytest_files], timeout=timeout * 20)
    return code == 0


def including_unit(relative, commands):
    """A translation unit of compile_commands.json that includes the header `relative`, directly
    or through other headers: a renderer source first, else a test."""
    headers, seen = [relative], {relative}
    sources = sorted((ROOT / "renderer").rglob("*.h"))
    units = sorted(commands, key=lambda unit: (unit.name.endswith("_test.cpp"), str(unit)))
    while headers:
        header = headers.pop(0)
        include = f'#include "{Path(header).relative_to("renderer")}"'
        for unit in units:
            if unit.is_file() and include in unit.read_text(errors="replace"):
                return unit
        for other in sources:
            name = str(other.relative_to(ROOT))
            if name not in seen and include in other.read_text(errors="replace"):
                seen.add(name)
                headers.append(name)
    return None


def syntax_checks(build_dir, files):
    """file -> the argv that syntax-checks it: its translation unit's compile command from
    compile_commands.json with -fsyntax-only (gcc then writes no object file)."""
    database = build_dir / "compile_commands.json"
    if not database.is_file():
        sys.exit(f"mutation_cpp: {database} is missing: configure the build folder with CMake "
                 "(the top-level CMakeLists.txt exports compile commands)")
    commands = {Path(entry["file"]).resolve(): entry for entry in json.loads(database.read_text())}
    checks = {}
    for relative in files:
        unit = (ROOT / INCLUDED_BY.get(relative, relative)).resolve()
        if unit not in commands and relative.endswith(".h"):
            unit = including_unit(relative, commands)
        if unit not in commands:
            sys.exit(f"mutation_cpp: no translation unit for {relative} in {database}")
        entry = commands[unit]
        argv = entry["arguments"] if "arguments" in entry else shlex.split(entry["command"])
        checks[relative] = ([*argv, "-fsyntax-only"], entry["directory"])
    return checks


def compiles(check):
    argv, directory = check
    try:
        return subprocess.run(argv, cwd=directory, capture_output=True, timeout=300).returncode == 0
    except subprocess.TimeoutExpired:
        return False


def generate_mutants(source, folder):
    """Every mutant universalmutator writes for `source`, as file paths, in a stable order."""
    subprocess.run([os.environ.get("MUTATE", "mutate"), str(source), "cpp", "--noCheck",
                    "--mutantDir", str(folder)], cwd=folder, check=True, capture_output=True)
    def number(path):
        return int(path.name.split(".mutant.")[1].split(".")[0])
    return sorted(folder.glob(f"{source.stem}.mutant.*{source.suffix}"), key=number)


def mutant_diff(relative, original, mutant):
    return "".join(difflib.unified_diff(
        original.decode().splitlines(True), mutant.read_text().splitlines(True),
        relative, f"{relative} ({mutant.name})", n=0))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--per-file", type=int, default=1, help="compiling mutants per file")
    parser.add_argument("--seed", type=int, default=1, help="of the sample of mutants")
    parser.add_argument("--budget-minutes", type=float, default=40.0)
    parser.add_argument("--test-timeout", type=int, default=120, help="seconds per ctest test")
    parser.add_argument("--build-dir", type=Path, default=ROOT / "build")
    parser.add_argument("--only", action="append", help="a repository path (repeatable)")
    args = parser.parse_args()
    if not shutil.which(os.environ.get("MUTATE", "mutate")):
        sys.exit("mutation_cpp: universalmutator's `mutate` is not on PATH "
                 "(pip install the dev extras of runner/pyproject.toml)")
    every_file = source_files()
    for relative in args.only or []:
        if relative not in every_file:
            sys.exit(f"mutation_cpp: {relative} is not a renderer source file")
    rng = random.Random(args.seed)
    # A seeded random order, so that a budget too short for every file still samples all folders.
    files = list(args.only or every_file)
    rng.shuffle(files)
    plans = {relative: plan(relative) for relative in files}
    # SIGTERM unwinds like Ctrl-C, so the finally below restores the file being mutated.
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))
    deadline = time.monotonic() + 60.0 * args.budget_minutes
    tally = {"killed": 0, "survived": 0, "uncompilable": 0}
    survivors, uncompilable = [], []
    checks = syntax_checks(args.build_dir, files)
    # The unmutated tests must pass: every ctest test covers each plan's subset.
    pytest_files = sorted({f for _, _, files_of_plan in plans.values() for f in files_of_plan})
    if not (build(args.build_dir, None)
            and tests_pass(args.build_dir, None, pytest_files, args.test_timeout)):
        sys.exit("mutation_cpp: the unmutated build or tests fail")
    print(f"mutation_cpp: {len(files)} files, order: {' '.join(files)}", flush=True)
    with tempfile.TemporaryDirectory() as folder:
        queues = {}
        for relative in files:
            mutant_folder = Path(folder) / relative.replace("/", "_")
            mutant_folder.mkdir()
            queues[relative] = generate_mutants(ROOT / relative, mutant_folder)
            rng.shuffle(queues[relative])
        drawn = sum(len(queue) for queue in queues.values())
        print(f"mutation_cpp: {drawn} mutants written over {len(files)} files", flush=True)
        # Round robin over the files, so that the time budget cuts every file's sample alike.
        tested = dict.fromkeys(files, 0)
        while time.monotonic() < deadline and any(
                tested[f] < args.per_file and queues[f] for f in files):
            for relative in files:
                targets, regex, pytest_files = plans[relative]
                if (tested[relative] >= args.per_file or not queues[relative]
                        or time.monotonic() > deadline):
                    continue
                mutant = queues[relative].pop()
                source = ROOT / relative
                original = source.read_bytes()
                try:
                    source.write_bytes(mutant.read_bytes())
                    if not (compiles(checks[relative]) and build(args.build_dir, targets)):
                        tally["uncompilable"] += 1
                        uncompilable.append(f"{relative} {mutant.name}")
                        continue
                    tested[relative] += 1
                    killed = not tests_pass(args.build_dir, regex, pytest_files, args.test_timeout)
                finally:
                    source.write_bytes(original)
                tally["killed" if killed else "survived"] += 1
                verdict = "killed  " if killed else "SURVIVED"
                print(f"{verdict} {relative} {mutant.name}", flush=True)
                if not killed:
                    survivors.append(mutant_diff(relative, original, mutant))
    # Leave the build matching the restored sources.
    build(args.build_dir, None)
    print(f"mutation_cpp: did not compile ({len(uncompilable)}): {', '.join(uncompilable)}")
    untested = [f for f in files if not tested[f]]
    print(f"mutation_cpp: files with no compiling mutant tested ({len(untested)}): "
          f"{' '.join(untested)}")
    for diff in survivors:
        print(diff)
    counted = tally["killed"] + tally["survived"]
    print(f"mutation_cpp: {tally['killed']} of {counted} compiling mutants killed "
          f"({100.0 * tally['killed'] / max(counted, 1):.0f} %), {tally['survived']} survived, "
          f"{tally['uncompilable']} did not compile (not counted), "
          f"{sum(1 for f in files if tested[f])} of {len(files)} files tested")


if __name__ == "__main__":
    main()
