"""Integration studies (`"kind": "integrate"` configs, docs/studies.md): every integrand x sampler
x point count x seed is one `mcrt-render integrate` run, whose line (the MSE over its randomized
trials against the exact value) is stored in `integration_results`. The renderer owns the
integrands, the samplers and their validation; this module plans, runs through the same executor
interface as renders, and turns the rows into Measurements and report tables.

Rows are keyed by an identity of (integrand, sampler, count, trials, seed, renderer version), so
a rerun skips what is done, and two studies sharing points share rows."""

import json
import math
import subprocess
import sys
import time
from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path

from .canonical import digest
from .config import NAME_PATTERN
from .jobs import describe_value
from .measurements import Measurements, SeedResult, aggregate, slope_range_errors
from .quoting import quote
from .store import Store
from .verdict import expectation_errors
from .worker import version_mismatch_message

KIND = "integrate"
KEYS = {"kind", "name", "claim", "integrands", "samplers", "counts", "trials", "seeds",
        "slope_range", "expectations", "reading"}
SAMPLER_KEYS = {"type", "randomize"}
MAX_COUNT = 1 << 20


def is_integration_config(path) -> bool:
    try:
        raw = json.loads(Path(path).read_text())
    except (OSError, json.JSONDecodeError, RecursionError):
        return False   # load_study reports the problem with the file (a deep one too)
    return isinstance(raw, dict) and raw.get("kind") == KIND


@dataclass(frozen=True)
class IntegrationPoint:
    integrand: str
    sampler: dict
    count: int
    trials: int
    seed: int

    @property
    def algorithm(self) -> str:
        return f"{self.integrand} {describe_value(self.sampler)}"

    def identity(self, renderer_version: str) -> str:
        return digest({"integrand": self.integrand, "sampler": self.sampler,
                       "count": self.count, "trials": self.trials, "seed": self.seed,
                       "renderer_version": renderer_version})

    def command(self, renderer: str) -> list[str]:
        flags = ["--sampler", self.sampler["type"]]
        if "randomize" in self.sampler:
            flags += ["--randomize", self.sampler["randomize"]]
        return [renderer, "integrate", "--integrand", self.integrand, *flags, "--count",
                str(self.count), "--trials", str(self.trials), "--seed", str(self.seed)]


@dataclass
class IntegrationStudy:
    name: str
    claim: str
    path: Path
    points: list[IntegrationPoint]
    slope_range: tuple[int, int] | None
    expectations: list[dict]
    raw: dict

    @property
    def algorithms(self) -> list[str]:
        return sorted({point.algorithm for point in self.points})


def _is_int(value) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _list_of(raw: dict, key: str, check, errors: list[str]) -> list:
    values = raw.get(key)
    if not (isinstance(values, list) and values):
        errors.append(f"{key}: expected a non-empty list")
        return []
    for index, value in enumerate(values):
        problem = check(value)
        if problem:
            errors.append(f"{key}[{index}]: {problem}, got {quote(value)}")
    return values


def _sampler_problem(value) -> str | None:
    if not (isinstance(value, dict) and isinstance(value.get("type"), str)):
        return "expected a sampler object with a `type` (docs/samplers.md)"
    unknown = sorted(set(value) - SAMPLER_KEYS)
    if not unknown:
        return None
    return f"unknown key {quote(unknown[0])} (integrate takes type and randomize)"


def parse_integration_study(raw: dict, path: Path) -> tuple[IntegrationStudy | None, list[str]]:
    """Checks the runner's own keys; the renderer judges integrand and sampler names later."""
    errors = [f"{key}: unknown key (expected one of {', '.join(sorted(KEYS))})"
              for key in sorted(set(raw) - KEYS)]
    name = raw.get("name")
    if not (isinstance(name, str) and NAME_PATTERN.match(name)):
        errors.append(f"name: expected a name matching {NAME_PATTERN.pattern}, got {quote(name)}")
    if not (isinstance(raw.get("claim"), str) and raw["claim"].strip()):
        errors.append("claim: expected the chapter's claim this study tests, as text")
    integrands = _list_of(raw, "integrands", lambda v: None if isinstance(v, str)
                          else "expected an integrand name (mcrt-render integrate --list)", errors)
    samplers = _list_of(raw, "samplers", _sampler_problem, errors)
    counts = _list_of(raw, "counts", lambda v: None if _is_int(v) and 1 <= v <= MAX_COUNT
                      else f"expected an integer in 1..{MAX_COUNT}", errors)
    seeds = _list_of(raw, "seeds", lambda v: None if _is_int(v) and v >= 0
                     else "expected an integer >= 0", errors)
    trials = raw.get("trials", 8)
    if not (_is_int(trials) and trials >= 2):
        errors.append(f"trials: expected an integer >= 2 (the MSE needs a spread), got "
                      f"{quote(trials)}")
    slope_range = raw.get("slope_range")
    errors += slope_range_errors(slope_range)
    if errors:
        return None, errors
    points = [IntegrationPoint(integrand, sampler, count, trials, seed)
              for integrand in integrands for sampler in samplers for count in counts
              for seed in seeds]
    study = IntegrationStudy(name, raw["claim"], path, points,
                             tuple(slope_range) if slope_range else None,
                             raw.get("expectations") or [], raw)
    return study, expectation_errors(raw.get("expectations"), study.algorithms)


def renderer_errors(study: IntegrationStudy, renderer: str) -> list[str]:
    """One tiny run per integrand and per sampler: the renderer's own message on bad names,
    mapped to the config key that named them."""
    errors = []
    first = study.points[0]
    probes = [(f"integrands[{i}]", IntegrationPoint(name, first.sampler, 1, 2, 0))
              for i, name in enumerate(dict.fromkeys(p.integrand for p in study.points))]
    probes += [(f"samplers[{i}]", IntegrationPoint(first.integrand, sampler, 1, 2, 0))
               for i, sampler in enumerate(study.raw["samplers"])]
    for where, probe in probes:
        completed = subprocess.run(probe.command(renderer), capture_output=True, text=True,
                                   timeout=60, check=False)
        if completed.returncode != 0:
            message = completed.stderr.strip().splitlines()[-1:] or [f"exit {completed.returncode}"]
            errors.append(f"{where}: {message[0]}")
    return errors


def run_integration(command: list[str]) -> tuple[int, str, str, float]:
    """One `mcrt-render integrate` run (module level, so a Dask worker can run it)."""
    start = time.monotonic()
    completed = subprocess.run(command, capture_output=True, text=True, check=False)
    return completed.returncode, completed.stdout, completed.stderr, time.monotonic() - start


def _done_identities(store: Store) -> set[str]:
    return {row["identity"] for row in store.query("SELECT identity FROM integration_results")}


def _record(store: Store, point: IntegrationPoint, identity: str, renderer_version: str,
            result: dict, wall_s: float) -> None:
    with store.transaction() as db:
        db.execute(
            "INSERT OR IGNORE INTO integration_results (identity, integrand, dims, sampler_json, "
            "count, trials, seed, renderer_version, mse, mse_standard_error, mean_estimate, exact,"
            " wall_s, result_json, recorded_at) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?,"
            " ?)",
            (identity, point.integrand, result["dims"], json.dumps(point.sampler, sort_keys=True),
             point.count, point.trials, point.seed, renderer_version, result["mse"],
             result["mse_standard_error"], result["mean_estimate"], result["exact"], wall_s,
             json.dumps(result), time.time()))


def run_integration_study(store: Store, study: IntegrationStudy, renderer: str,
                          renderer_version: str, executor) -> list[str]:
    """Runs every point not yet stored; returns the failures (one line each). Each finished
    run is stored as it completes, so an interrupted study resumes where it stopped."""
    store.upsert_study(study.name, study.claim, study.raw, str(study.path))
    done = _done_identities(store)
    waiting = [(p, p.identity(renderer_version)) for p in study.points]
    waiting = [(p, identity) for p, identity in waiting if identity not in done]
    futures = {executor.submit(run_integration, p.command(renderer)): (p, identity)
               for p, identity in waiting}
    failures = []
    for finished, future in enumerate(executor.as_completed(list(futures)), 1):
        point, identity = futures[future]
        code, stdout, stderr, wall_s = future.result()
        result = json.loads(stdout) if code == 0 else {}
        if code == 0 and result.get("renderer_version") != renderer_version:
            # A Dask worker runs its own mcrt-render: its numbers must not be filed under an
            # identity that promises another version's.
            failures.append(f"{point.algorithm} N={point.count} seed={point.seed}: "
                            + version_mismatch_message(result.get("renderer_version"),
                                                       renderer_version))
        elif code == 0:
            _record(store, point, identity, renderer_version, result, wall_s)
        else:
            failures.append(f"{point.algorithm} N={point.count} seed={point.seed}: exit {code}: "
                            f"{stderr.strip()[-300:]}")
        if finished % 100 == 0 or finished == len(futures):
            print(f"{study.name}: {finished}/{len(futures)} integrations", file=sys.stderr)
    return failures


def _stored_rows(store: Store, study: IntegrationStudy, renderer_version: str) -> dict:
    wanted = {p.identity(renderer_version): p for p in study.points}
    rows = defaultdict(list)
    for row in store.query("SELECT identity, seed, mse, wall_s, trials FROM integration_results "
                           "WHERE renderer_version = ?", (renderer_version,)):
        point = wanted.get(row["identity"])
        if point:
            rows[(point.algorithm, point.count)].append(dict(row))
    return rows


def integration_measurements(store: Store, study: IntegrationStudy,
                             renderer_version: str) -> Measurements:
    """Per run (one algorithm, N and seed): RMSE = sqrt(MSE over its trials) against the exact
    value (no reference noise, so nothing to correct), time per estimate (wall / trials);
    measurements.aggregate does the rest, as for renders."""
    results = [SeedResult(algorithm, {}, count, row["seed"],
                          {"rmse": math.sqrt(row["mse"])},
                          row["wall_s"] / row["trials"])
               for (algorithm, count), rows in sorted(_stored_rows(store, study,
                                                                   renderer_version).items())
               for row in rows]
    return aggregate(study.name, study.claim, results, slope_range=study.slope_range)


def for_integrand(measurements: Measurements, study: IntegrationStudy,
                  integrand: str) -> Measurements:
    """One integrand's algorithms, for its own convergence plot."""
    return measurements.restricted(
        [a for a in measurements.algorithms if a.split(" ", 1)[0] == integrand],
        f"{study.name}-{integrand}", f"{study.claim} ({integrand})")
