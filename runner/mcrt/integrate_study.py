"""Integration studies (`"kind": "integrate"` configs, docs/studies.md): every integrand x sampler
x point count x seed is one job of kind 'integration', one `mcrt-render integrate` run whose
line (the MSE over its randomized trials against the exact value) is stored in
`integration_results`. The renderer owns the integrands, the samplers and their validation;
config.py checks the config, and the jobs go through the same planner, store and executor loop
as renders (study_run.py). This module turns points into jobs and rows into Measurements."""

import math
from dataclasses import dataclass

from .canonical import JsonObject
from .config import IntegrationStudy
from .jobs import PlannedJob, describe_value
from .measurements import Measurements, SeedResult, aggregate
from .store import Store
from .worker import STDERR_LIMIT, RenderOutcome, last_json_line, run_command

KIND = "integration"   # the jobs table's kind


def integration_command(job: JsonObject, renderer: str) -> list[str]:
    """The `mcrt-render integrate` command line of one integration job."""
    sampler = job["sampler"]
    flags = ["--sampler", sampler["type"]]
    if "randomize" in sampler:
        flags += ["--randomize", sampler["randomize"]]
    return [renderer, "integrate", "--integrand", job["integrand"], *flags, "--count",
            str(job["count"]), "--trials", str(job["trials"]), "--seed", str(job["seed"])]


def algorithm_of(integrand: str, sampler: JsonObject) -> str:
    return f"{integrand} {describe_value(sampler)}"


def expand_points(study: IntegrationStudy) -> list[PlannedJob]:
    """Every point as a job, in a stable order (integrand, sampler, count, seed); spp is N."""
    planned = []
    for i, integrand in enumerate(study.integrands):
        for j, sampler in enumerate(study.samplers):
            provenance = {"integrand": f"integrands[{i}]", "sampler": f"samplers[{j}]"}
            for count in study.counts:
                for seed in study.seeds:
                    job = {"integrand": integrand, "sampler": sampler, "count": count,
                           "trials": study.trials, "seed": seed}
                    planned.append(PlannedJob(job, None, algorithm_of(integrand, sampler), count,
                                              seed, provenance, KIND))
    return planned


@dataclass
class IntegrationTask:
    job_id: int
    job: JsonObject
    renderer: str
    timeout_s: float | None
    renderer_version: str | None = None   # as RenderTask's: None = not checked


def run_integration_task(task: IntegrationTask) -> RenderOutcome:
    """One `mcrt-render integrate` run (module level, so a Dask worker can run it)."""
    exit_code, stdout, stderr, wall_s = run_command(
        integration_command(task.job, task.renderer), None, task.timeout_s)
    return RenderOutcome(task.job_id, exit_code, last_json_line(stdout),
                         stderr[-STDERR_LIMIT:], None, wall_s,
                         task.renderer_version, task.timeout_s, needs_image=False)


def integration_measurements(store: Store, study: IntegrationStudy) -> Measurements:
    """Per run (one algorithm, N and seed): RMSE = sqrt(MSE over its trials) against the exact
    value (no reference noise, so nothing to correct), time per estimate (wall / trials);
    measurements.aggregate does the rest, as for renders."""
    results = [SeedResult(row["algorithm"], {}, row["count"], row["seed"],
                          {"rmse": math.sqrt(row["mse"])}, row["wall_s"] / row["trials"])
               for row in store.integration_rows(study.name)]
    return aggregate(study.name, study.claim, results, slope_range=study.slope_range)


def for_integrand(measurements: Measurements, study: IntegrationStudy,
                  integrand: str) -> Measurements:
    """One integrand's algorithms, for its own convergence plot."""
    return measurements.restricted(
        [a for a in measurements.algorithms if a.split(" ", 1)[0] == integrand],
        f"{study.name}-{integrand}", f"{study.claim} ({integrand})")
