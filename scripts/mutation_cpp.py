#!/usr/bin/env python3
"""Mutation testing of the renderer's estimator, lights, BSDFs and samplers (docs/testing.md).

    python3 scripts/mutation_cpp.py [--per-file 8] [--seed 1] [--budget-minutes 40]

universalmutator (`mutate`, a regex mutator from PyPI in runner/pyproject.toml's dev extras)
writes every mutant of each file below; a fixed-seed sample of them is applied one at a time in
place, the file's test targets are rebuilt in the build folder and only the ctest tests that
exercise that file are run. A mutant the build rejects does not count; one that fails or
times out a test is killed; one that passes them all survives and its diff is printed for
review (a survivor is either a gap in the tests or an equivalent mutant). The original file is
restored after every mutant, and on Ctrl-C or SIGTERM. Sampling is per file, up to
--per-file compiling mutants each, and stops starting new mutants after --budget-minutes.

Most regex mutants do not compile, so each is first checked with the compiler's -fsyntax-only
on one translation unit (the file itself, or for a header one .cpp that includes it, from the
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

# header -> a translation unit that includes it, for the syntax check
INCLUDED_BY = {
    "renderer/render/bsdf.h": "renderer/render/bsdf.cpp",
    "renderer/render/sampling_math.h": "renderer/render/lights.cpp",
    "renderer/render/dimensions.h": "renderer/render/path_tracer.cpp",
    "renderer/samplers/owen_scrambling.h": "renderer/samplers/sobol_sampler.cpp",
    "renderer/render/ray_offset.h": "renderer/render/path_tracer.cpp",
}


def run(command, timeout):
    """(exit code, output) of a command from the repository root; a timeout counts as failure."""
    try:
        done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=timeout)
        return done.returncode, done.stdout + done.stderr
    except subprocess.TimeoutExpired:
        return -1, f"timed out after {timeout} s"


def build(build_dir, targets):
    return run(["cmake", "--build", str(build_dir), "--target", *targets], timeout=1200)[0] == 0


def tests_pass(build_dir, regex, timeout):
    code, _ = run(["ctest", "--test-dir", str(build_dir), "-j2", "-R", regex,
                   "--timeout", str(timeout)], timeout=timeout * 20)
    return code == 0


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
        if unit not in commands:
            sys.exit(f"mutation_cpp: no compile command for {unit} in {database}")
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


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--per-file", type=int, default=6, help="compiling mutants per file")
    parser.add_argument("--seed", type=int, default=1, help="of the sample of mutants")
    parser.add_argument("--budget-minutes", type=float, default=40.0)
    parser.add_argument("--test-timeout", type=int, default=120, help="seconds per ctest test")
    parser.add_argument("--build-dir", type=Path, default=ROOT / "build")
    parser.add_argument("--only", help="one file of the list (repository path)")
    args = parser.parse_args()
    if not shutil.which(os.environ.get("MUTATE", "mutate")):
        sys.exit("mutation_cpp: universalmutator's `mutate` is not on PATH "
                 "(pip install the dev extras of runner/pyproject.toml)")
    files = {args.only: TARGETS[args.only]} if args.only else TARGETS
    # SIGTERM unwinds like Ctrl-C, so the finally below restores the file being mutated.
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))
    deadline = time.monotonic() + 60.0 * args.budget_minutes
    rng = random.Random(args.seed)
    tally = {"killed": 0, "survived": 0, "uncompilable": 0}
    survivors = []
    checks = syntax_checks(args.build_dir, files)
    with tempfile.TemporaryDirectory() as folder:
        queues = {}
        for relative, (targets, regex) in files.items():
            if not (build(args.build_dir, targets)
                    and tests_pass(args.build_dir, regex, args.test_timeout)):
                sys.exit(f"mutation_cpp: the unmutated build or tests fail for {relative}")
            mutant_folder = Path(folder) / relative.replace("/", "_")
            mutant_folder.mkdir()
            queues[relative] = generate_mutants(ROOT / relative, mutant_folder)
            rng.shuffle(queues[relative])
        # Round robin over the files, so that the time budget cuts every file's sample alike.
        tested = dict.fromkeys(files, 0)
        while time.monotonic() < deadline and any(
                tested[f] < args.per_file and queues[f] for f in files):
            for relative, (targets, regex) in files.items():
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
                        continue
                    tested[relative] += 1
                    killed = not tests_pass(args.build_dir, regex, args.test_timeout)
                finally:
                    source.write_bytes(original)
                tally["killed" if killed else "survived"] += 1
                verdict = "killed  " if killed else "SURVIVED"
                print(f"{verdict} {relative} {mutant.name}", flush=True)
                if not killed:
                    survivors.append("".join(difflib.unified_diff(
                        original.decode().splitlines(True), mutant.read_text().splitlines(True),
                        relative, f"{relative} ({mutant.name})", n=0)))
    # Leave the build matching the restored sources.
    build(args.build_dir, sorted({t for targets, _ in files.values() for t in targets}))
    for diff in survivors:
        print(diff)
    counted = tally["killed"] + tally["survived"]
    print(f"mutation_cpp: {tally['killed']} of {counted} compiling mutants killed "
          f"({100.0 * tally['killed'] / max(counted, 1):.0f} %), {tally['survived']} survived, "
          f"{tally['uncompilable']} did not compile (not counted)")


if __name__ == "__main__":
    main()
