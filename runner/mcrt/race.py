"""Renders within a time budget, through the runner's one scheduling interface (executors.py)
and worker (worker.py): one single-threaded mcrt-render per job, `workers` jobs at a time.

The budget is kept by the runner's own accounting, not by hope: a job is started only when its
predicted wall time, from the same candidate's earlier renders, ends before the deadline; every
job carries a timeout at the hard deadline, so a job that would overrun it (a candidate far
slower than predicted) is killed and discarded instead of stretching the race. Every start is
logged with its prediction (`BudgetClock.starts`), which the tests check."""

import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass, field

from .canonical import JsonObject
from .executors import Executor
from .scene_bundle import SceneBundle
from .worker import RenderOutcome, RenderTask, run_render_task

UNKNOWN_COST_MARGIN = 1.5   # a candidate's first job: the slowest one seen so far, times this


@dataclass
class BudgetClock:
    """Seconds since the race began, on the monotonic clock; `work_s` is when the last job may
    end (the rest of the budget is the analysis and the plot's), `hard_s` where jobs are killed."""

    budget_s: float
    work_s: float
    hard_s: float
    began: float = field(default_factory=time.monotonic)
    monotonic: Callable[[], float] = time.monotonic   # a test's simulated clock
    # (started at, predicted wall s) of every job started, for the accounting's tests
    starts: list[tuple[float, float]] = field(default_factory=list)
    stopped_at: float | None = None   # when a job was first refused for want of time

    def now(self) -> float:
        return self.monotonic() - self.began

    def fits(self, predicted_s: float) -> bool:
        return self.now() + predicted_s <= self.work_s

    def timeout(self) -> float:
        return max(0.05, self.hard_s - self.now())


@dataclass(frozen=True)
class JobRequest:
    candidate: int        # index into the race's candidates
    spp: int
    seed: int
    pair: int             # two requests with the same pair are the two halves of one estimate


@dataclass
class CostModel:
    """Predicts a job's wall time: the fixed part (process, scene load, BVH, image) from every
    job so far, the sampling part per sample from the candidate's own renders."""

    fixed_s: list[float] = field(default_factory=list)
    per_sample_s: dict[int, list[float]] = field(default_factory=dict)

    def record(self, candidate: int, spp: int, wall_s: float, render_s: float) -> None:
        self.fixed_s.append(max(0.0, wall_s - render_s))
        self.per_sample_s.setdefault(candidate, []).append(render_s / spp)

    def predict(self, candidate: int, spp: int) -> float | None:
        """None before any job has finished."""
        if not self.fixed_s:
            return None
        own = self.per_sample_s.get(candidate)
        if own:
            per_sample = statistics.median(own)
        else:
            per_sample = UNKNOWN_COST_MARGIN * max(max(v) for v in self.per_sample_s.values())
        return statistics.median(self.fixed_s) + per_sample * spp


def run_within_budget(requests: list[JobRequest], clock: BudgetClock, executor: Executor,
                      make_task: Callable[[JobRequest, float], RenderTask], costs: CostModel,
                      render: Callable[[RenderTask], RenderOutcome] = run_render_task,
                      until_s: float | None = None
                      ) -> list[tuple[JobRequest, RenderOutcome]]:
    """Runs the requests in order, `executor.workers` at a time, each only if it is predicted
    to end before `clock.work_s`; returns (request, outcome) of every job that ran. Once one
    does not fit, nothing later in the list is started (they are interleaved by the caller, so
    the cut falls on all candidates alike), then or later: the budget is spent. `until_s`, a
    time before the budget's end, cuts this list alike but leaves the budget open."""
    done: list[tuple[JobRequest, RenderOutcome]] = []
    in_flight: dict[object, JobRequest] = {}
    queue = list(requests)
    while queue or in_flight:
        while queue and len(in_flight) < executor.workers and clock.stopped_at is None:
            request = queue[0]
            predicted = costs.predict(request.candidate, request.spp) or 0.0
            if not clock.fits(predicted):
                clock.stopped_at = clock.now()
                break
            if until_s is not None and clock.now() + predicted > until_s:
                queue.clear()
                break
            queue.pop(0)
            clock.starts.append((clock.now(), predicted or 0.0))
            future = executor.submit(render, make_task(request, clock.timeout()))
            in_flight[future] = request
        if clock.stopped_at is not None:
            queue.clear()
        if not in_flight:
            break
        finished = next(iter(executor.as_completed(list(in_flight))))
        request = in_flight.pop(finished)
        outcome: RenderOutcome = finished.result()
        if outcome.succeeded and outcome.result is not None:
            costs.record(request.candidate, request.spp, outcome.wall_s,
                         float(outcome.result["timings"]["render_s"]))
        done.append((request, outcome))
    return done


def task_maker(job_of: Callable[[int], JsonObject], bundle: SceneBundle, renderer: str,
               resolution: list[int], renderer_version: str | None
               ) -> Callable[[JobRequest, float], RenderTask]:
    """A request -> the worker's task: its candidate's job (`job_of`, the candidate's index)
    at the request's resolution, spp and seed, one thread (worker.py sets it)."""
    def make(request: JobRequest, timeout_s: float) -> RenderTask:
        job = {k: v for k, v in job_of(request.candidate).items() if k != "scene"}
        job.update(resolution=resolution, spp=request.spp, seed=request.seed)
        return RenderTask(request.pair, job, bundle, None, renderer, timeout_s, renderer_version)
    return make
