"""Cost for equal-time comparisons (docs/config.md, "Cost"). The study's own renders are spread
over a long run on a shared machine, so their times say more about what else ran than about the
algorithm (the same 16-spp job took 0.258 s in one study and 0.071 s in another). Here each
algorithm's cost job (its job at `cost.spp`, the first seed) is rendered `cost.repeats` times,
one render at a time, interleaved A B C A B C … with the other algorithms' so that a slow spell
falls on all of them alike, pinned to one CPU (this machine's CPUs differ by 10-15 %). Every
timing is stored; measurements.py takes the fastest as the cost (and shows median and spread),
and the equal-time lines and verdicts use it."""

import contextlib
import os
import sys
import time
from collections.abc import Iterator
from dataclasses import dataclass

from .canonical import JsonObject
from .config import CostRecipe, Study
from .jobs import job_identity
from .measurements import scene_label
from .scene_bundle import SceneBundle
from .store import Store
from .study_run import PlannedStudy
from .worker import RenderTask, run_render_task


@dataclass(frozen=True)
class CostJob:
    scene: str          # file stem
    algorithm: str
    identity: str
    job: JsonObject     # without the scene path (the bundle carries it)
    bundle: SceneBundle


def _timed(plan: PlannedStudy) -> tuple[Study, CostRecipe]:
    """The plan's study and its cost recipe: only a render study with `cost` is timed."""
    study = plan.study
    assert isinstance(study, Study) and study.cost is not None
    return study, study.cost


def cost_jobs(plan: PlannedStudy) -> list[CostJob]:
    """One per scene and algorithm: its first planned job at cost.spp and the first seed."""
    study, recipe = _timed(plan)
    chosen: dict[tuple[str, str], CostJob] = {}   # (scene, algorithm) -> its cost job
    for planned, _, _ in plan.jobs:
        key = (scene_label(planned.job), planned.algorithm)
        if key in chosen:
            continue
        job = dict(planned.job, spp=recipe.spp, seed=study.seeds[0])
        bundle = study.scene_of(job)
        identity = job_identity(job, bundle.digest, plan.renderer_version, None)
        chosen[key] = CostJob(*key, identity, {k: v for k, v in job.items() if k != "scene"},
                              bundle)
    return list(chosen.values())


@contextlib.contextmanager
def pinned(cpu: int) -> Iterator[None]:
    """Runs the block, and every process it starts, on one CPU. sched_setaffinity(0) sets the
    calling thread's mask, which a child started from it inherits."""
    before = os.sched_getaffinity(0)
    os.sched_setaffinity(0, {cpu})
    try:
        yield
    finally:
        os.sched_setaffinity(0, before)


def measure_costs(store: Store, plan: PlannedStudy, renderer: str, timeout_s: float | None
                  ) -> list[str]:
    """Times the cost jobs unless the store holds exactly this set already; returns failures.
    A partial or stale set is measured again whole: interleaving needs every algorithm."""
    study, recipe = _timed(plan)
    jobs = cost_jobs(plan)
    study_id = store.study_id(study.name)
    assert study_id is not None   # the plan is recorded before its costs are measured
    if store.costs_complete(study_id, [job.identity for job in jobs], recipe.repeats):
        return []
    store.forget_costs(study_id)
    cpu = recipe.cpu if recipe.cpu is not None else max(os.sched_getaffinity(0))
    print(f"mcrt: cost: {len(jobs)} jobs at {recipe.spp} spp, {recipe.repeats} times each, "
          f"interleaved, on CPU {cpu}", file=sys.stderr)
    with pinned(cpu):
        for repeat in range(recipe.repeats):
            for job in jobs:
                started = time.time()
                outcome = run_render_task(RenderTask(0, job.job, job.bundle, None, renderer,
                                                     timeout_s, plan.renderer_version))
                if not outcome.succeeded:
                    store.forget_costs(study_id)
                    return [f"cost job {job.scene} {job.algorithm}: "
                            f"{outcome.failure_message()}; no cost stored, equal-time tables "
                            f"use the study's render times"]
                assert outcome.result is not None   # a succeeded outcome has its result line
                store.record_cost(study_id, job.scene, job.algorithm, job.identity, recipe.spp,
                                  repeat, cpu, outcome.result["timings"]["render_s"],
                                  outcome.wall_s, started)
    return []
