"""Running a study: plan its jobs and references into the store, render the missing reference
chunks and merge them, then render the study's jobs against their references. An integration
study's jobs (integrate_study.py) have no reference and run `mcrt-render integrate`. Every job
of either kind goes through one executor (executors.py) and one scheduling loop (`_drive`),
with its claim, timeout, retry and version check."""

import contextlib
import sqlite3
import sys
import time
from collections import deque
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
from tqdm import tqdm

from . import exr
from .canonical import Canonicalizer, JsonObject, file_checksum
from .config import IntegrationStudy, ReferenceRecipe, Study
from .executors import Executor
from .integrate_study import IntegrationTask, expand_points, run_integration_task
from .jobs import PlannedJob, expand_jobs, job_identity
from .measurements import scene_label
from .paths import ResultsFolder, ResultsUnwritable, publish_bytes
from .references import ReferencePlan, merge_reference, noise_corrected_mse, plan_reference
from .store import Store, runner_token
from .worker import RenderOutcome, RenderTask, run_render_task

DEFAULT_LEASE_S = 3600.0   # how long a claim holds without a timeout, should its runner vanish
# Before any job is stored: (seconds per job, seconds per pixel sample) of single-threaded jobs,
# fitted on configs/default.json (Cornell box, 64x64) on this 2-core machine.
ASSUMED_JOB_TIME = (0.1, 1.2e-5)


def _fit_job_time(timings: list[tuple[int, float]]) -> tuple[float, float]:
    """Least squares wall = overhead + rate x samples over stored jobs, both clamped >= 0."""
    rate, overhead = np.polyfit([s for s, _ in timings], [w for _, w in timings], 1)
    return max(float(overhead), 0.0), max(float(rate), 0.0)


@dataclass
class Design:
    """What the store decided for a study's jobs beyond its config (study_design.py, settling.py):
    the spp of each sized reference, by the identity of its smallest form (reference.spp.min),
    and the seeds of each cell the looks grew, by (scene file stem, algorithm, spp)."""
    reference_spp: dict[str, int] = field(default_factory=dict)
    seed_counts: dict[tuple[str, str, int], int] = field(default_factory=dict)


@dataclass
class PlannedStudy:
    study: Study | IntegrationStudy
    renderer_version: str
    # (job, identity, its reference; None for an integration job)
    jobs: list[tuple[PlannedJob, str, ReferencePlan | None]]
    references: dict[str, ReferencePlan]
    duplicates: int = 0
    job_ids: dict[str, int] = field(default_factory=dict)        # identity -> jobs.id
    reference_ids: dict[str, int] = field(default_factory=dict)  # identity -> reference_images.id
    # The first look's canonical jobs and the canonical recipe, which `replan` builds from.
    expanded: list[PlannedJob] = field(default_factory=list)
    recipe: ReferenceRecipe | None = None
    design: Design = field(default_factory=Design)
    # identity of each planned reference -> the identity of its smallest form
    smallest: dict[str, str] = field(default_factory=dict)

    @property
    def scene_digest(self) -> str:
        """The first scene's digest, whose stored timings estimate the plan's time."""
        return self.study.scene.digest if isinstance(self.study, Study) else ""

    def scene_digest_of(self, job: JsonObject) -> str:
        """The digest of the job's scene; "" for an integration job, which has none."""
        return self.study.scene_of(job).digest if isinstance(self.study, Study) else ""


def _canonical_recipe(study: Study, canonicalize: Canonicalizer) -> ReferenceRecipe:
    """The reference recipe with its sampler canonical, so its spelling is no part of the
    reference's identity either."""
    probe = {"scene": next(iter(study.scenes)),
             "sampler": study.reference.sampler}
    canonical = canonicalize([probe])[0]
    return replace(study.reference, sampler=canonical["sampler"]) if canonical else study.reference


def plan_study(study: Study | IntegrationStudy, renderer_version: str,
               canonicalize: Canonicalizer, design: Design | None = None) -> PlannedStudy:
    if isinstance(study, IntegrationStudy):
        return _plan_integration(study, renderer_version)
    return _planned(study, renderer_version, expand_jobs(study, canonicalize),
                    _canonical_recipe(study, canonicalize), design or Design())


def replan(plan: PlannedStudy, design: Design) -> PlannedStudy:
    """The same study with another design (grown references, more seeds), without asking the
    renderer again."""
    if not isinstance(plan.study, Study) or plan.recipe is None:
        return plan
    return _planned(plan.study, plan.renderer_version, plan.expanded, plan.recipe, design)


def grown_recipe(recipe: ReferenceRecipe, spp: int) -> ReferenceRecipe:
    """The recipe at `spp` (a power-of-two multiple of its own): more chunks of the same spp,
    so chunk i is the same job, and the smaller reference's chunks are reused."""
    return replace(recipe, spp=spp, chunks=recipe.chunks * spp // recipe.spp)


def _with_more_seeds(study: Study, expanded: list[PlannedJob],
                     counts: dict[tuple[str, str, int], int]) -> list[PlannedJob]:
    """The first look's jobs, and after each cell's last seed the seeds its looks added."""
    if not counts or study.seed_range is None:
        return expanded
    first = len(study.seeds)
    jobs = []
    for planned in expanded:
        jobs.append(planned)
        if planned.seed == study.seeds[-1]:
            wanted = counts.get((scene_label(planned.job), planned.algorithm, planned.spp), first)
            jobs += [replace(planned, job=dict(planned.job, seed=seed), seed=seed)
                     for seed in range(first, wanted)]
    return jobs


def _planned(study: Study, renderer_version: str, expanded: list[PlannedJob],
             recipe: ReferenceRecipe, design: Design) -> PlannedStudy:
    jobs: list[tuple[PlannedJob, str, ReferencePlan | None]] = []
    references: dict[str, ReferencePlan] = {}
    smallest: dict[str, str] = {}
    seen: set[str] = set()
    every = _with_more_seeds(study, expanded, design.seed_counts)
    for planned in every:
        scene_digest = study.scene_of(planned.job).digest
        reference_digest = study.scenes[recipe.scene].digest if recipe.scene else scene_digest
        reference = plan_reference(planned.job, reference_digest, recipe, renderer_version)
        first_identity = reference.identity
        sized = design.reference_spp.get(first_identity, recipe.spp)
        if sized != recipe.spp:
            reference = plan_reference(planned.job, reference_digest,
                                       grown_recipe(recipe, sized), renderer_version)
        references.setdefault(reference.identity, reference)
        smallest[reference.identity] = first_identity
        identity = job_identity(planned.job, scene_digest, renderer_version, reference.identity)
        if identity not in seen:
            seen.add(identity)
            jobs.append((planned, identity, reference))
    return PlannedStudy(study, renderer_version, jobs, references, len(every) - len(jobs),
                        expanded=expanded, recipe=recipe, design=design, smallest=smallest)


def _plan_integration(study: IntegrationStudy, renderer_version: str) -> PlannedStudy:
    jobs: list[tuple[PlannedJob, str, ReferencePlan | None]] = []
    seen: set[str] = set()
    expanded = expand_points(study)
    for planned in expanded:
        identity = job_identity(planned.job, "", renderer_version, None)
        if identity not in seen:
            seen.add(identity)
            jobs.append((planned, identity, None))
    return PlannedStudy(study, renderer_version, jobs, {}, len(expanded) - len(jobs))


def _pixels_of(job: JsonObject) -> int:
    """Pixels of a render; an integration job's trials play that part (count x trials points)."""
    if "integrand" in job:
        return int(job["trials"])
    width, height = job.get("resolution", [256, 256])   # docs/job.md default
    return int(width) * int(height)


@contextlib.contextmanager
def stop_if_unwritable(store: Store, study_name: str) -> Iterator[None]:
    """Turns a failed image or database write into ResultsUnwritable: one line naming the file,
    the reason, what is kept and what to do."""
    try:
        yield
    except (OSError, sqlite3.OperationalError) as error:
        if isinstance(error, OSError) and error.filename:
            where, reason = error.filename, error.strerror
        else:
            where, reason = store.path, str(error)
        counts = store.study_status_counts(study_name)
        raise ResultsUnwritable(
            f"cannot write {where}: {reason}; stopped with {counts.get('done', 0)} of "
            f"{sum(counts.values())} jobs of study {study_name} done, every one kept. Free space "
            f"or make {store.path.parent} writable, then run again to render the rest") from error


def _chunk_identity(plan: PlannedStudy, reference: ReferencePlan, chunk_index: int) -> str:
    chunk = reference.chunk_job(chunk_index)
    return job_identity(chunk, plan.scene_digest_of(chunk), plan.renderer_version, None)


def write_plan(store: Store, plan: PlannedStudy, link: bool = True) -> int | None:
    """Records the study, its jobs, references and chunks (idempotent); returns the study id.
    Without `link` (a reference pilot, settling.py) the jobs and references only: the study's
    own row and its jobs stay as they are."""
    with stop_if_unwritable(store, plan.study.name):
        return _write_plan(store, plan, link)


def _write_plan(store: Store, plan: PlannedStudy, link: bool) -> int | None:
    study = plan.study
    study_id = (store.upsert_study(study.name, study.claim, study.raw, str(study.path))
                if link else None)
    with store.transaction() as db:
        for identity, reference in plan.references.items():
            reference_id = store.add_reference(db, identity, reference.recipe.as_json(),
                                               reference.image_key)
            plan.reference_ids[identity] = reference_id
            for chunk_index in range(reference.recipe.chunks):
                chunk = reference.chunk_job(chunk_index)
                chunk_identity = _chunk_identity(plan, reference, chunk_index)
                chunk_id = store.add_job(db, chunk_identity, "reference_chunk", chunk,
                                         plan.renderer_version, plan.scene_digest_of(chunk),
                                         chunk["spp"],
                                         _pixels_of(chunk))
                store.add_reference_chunk(db, reference_id, chunk_index, chunk_id, chunk["spp"])
        links: list[tuple[int, int | None, str | None, str, int, int]] = []
        for planned, identity, job_reference in plan.jobs:
            job_id = store.add_job(db, identity, planned.kind, planned.job, plan.renderer_version,
                                   plan.scene_digest_of(planned.job), planned.spp,
                                   _pixels_of(planned.job))
            plan.job_ids[identity] = job_id
            linked_reference = (None if job_reference is None
                                else plan.reference_ids[job_reference.identity])
            links.append((job_id, linked_reference,
                          planned.variant, planned.algorithm, planned.spp, planned.seed))
        if study_id is not None:
            store.replace_study_links(db, study_id, links)
    return study_id


@dataclass
class PlanSummary:
    jobs: int
    done: int
    failed: int
    reference_samples_left: int
    estimated_s: float
    estimate_measured: bool    # from stored timings, or from ASSUMED_JOB_TIME


def summarize_plan(store: Store | None, plan: PlannedStudy, workers: int) -> PlanSummary:
    """Counts and an estimated time: samples left x seconds per sample of stored similar jobs,
    spread over the workers. Reads the store only (None: no database yet, nothing done)."""
    chunks = [(reference.chunk_job(index), _chunk_identity(plan, reference, index))
              for reference in plan.references.values() for index in range(reference.recipe.chunks)]
    identities = [identity for _, identity, _ in plan.jobs] + [identity for _, identity in chunks]
    known = store.statuses_by_identity(identities) if store else {}
    # A render whose image is gone, truncated or overwritten is not done: `run` renders it again.
    images = store.result_images_by_identity(identities) if store else {}
    for identity, row in images.items():
        if known.get(identity) == "done" and not _file_intact(row["image_path"],
                                                               row["image_checksum"]):
            known[identity] = "pending"
    statuses = [known.get(identity, "pending") for _, identity, _ in plan.jobs]
    left_samples = sum(planned.spp * _pixels_of(planned.job)
                       for (planned, _, _), status in zip(plan.jobs, statuses, strict=True)
                       if status != "done")
    chunks_left = [job for job, identity in chunks if known.get(identity) != "done"]
    reference_left = sum(job["spp"] * _pixels_of(job) for job in chunks_left)
    timings = store.timings(plan.scene_digest) if store else []
    measured = len({samples for samples, _ in timings}) >= 2
    overhead, rate = _fit_job_time(timings) if measured else ASSUMED_JOB_TIME
    jobs_left = sum(status != "done" for status in statuses) + len(chunks_left)
    estimate = (jobs_left * overhead + (left_samples + reference_left) * rate) / workers
    return PlanSummary(len(statuses), statuses.count("done"), statuses.count("failed"),
                       reference_left, estimate, measured)


@dataclass
class RunOptions:
    renderer: str
    retry: bool = False
    timeout_s: float | None = None
    progress: bool = True


@dataclass
class _Work:
    job_id: int
    # run_render_task or run_integration_task, module level for Dask
    function: Callable[[RenderTask], RenderOutcome] | Callable[[IntegrationTask], RenderOutcome]
    task: RenderTask | IntegrationTask
    allow_failed: bool
    publish: Callable[[RenderOutcome], None]   # records the success


class StudyRunner:
    def __init__(self, store: Store, folder: ResultsFolder, executor: Executor,
                 options: RunOptions):
        self.store, self.folder, self.executor, self.options = store, folder, executor, options
        self.runner = runner_token()
        self.lease_s = (options.timeout_s or DEFAULT_LEASE_S) + 60.0
        self.failures = 0

    def run(self, plan: PlannedStudy) -> None:
        with stop_if_unwritable(self.store, plan.study.name):
            self._run(plan)

    def _run(self, plan: PlannedStudy) -> None:
        ready = self._build_references(plan)
        reference_rows = {identity: self.store.reference(plan.reference_ids[identity])
                          for identity in ready}
        reference_bytes = {identity: Path(row["path"]).read_bytes()
                           for identity, row in reference_rows.items()}
        work = []
        for planned, identity, reference in plan.jobs:
            if reference is None:
                work.append(self._integration_work(plan.job_ids[identity], planned.job,
                                                   plan.renderer_version))
            elif reference.identity in ready:
                self._render_again_if_lost(plan.job_ids[identity])
                work.append(self._work(plan, plan.job_ids[identity], planned.job,
                                       reference_bytes[reference.identity],
                                       self.folder.render_path(identity),
                                       reference_rows[reference.identity]["noise_variance"]))
        self._drive(work, f"{plan.study.name}: jobs")

    def _render_again_if_lost(self, job_id: int) -> None:
        """A finished job whose image is gone or changed is pending again."""
        row = self.store.result_image(job_id)
        if row is None or _file_intact(row["image_path"], row["image_checksum"]):
            return
        print(f"mcrt: render {row['image_path']} is missing or fails its checksum; rendering it "
              f"again", file=sys.stderr)
        self.store.reset_job(job_id)

    # ---- references ------------------------------------------------------------------------

    def _build_references(self, plan: PlannedStudy) -> set[str]:
        """Checks each reference against its checksum; renders missing chunks; merges."""
        ready, work = set(), []
        for identity, reference in plan.references.items():
            reference_id = plan.reference_ids[identity]
            if self._reference_intact(reference_id):
                ready.add(identity)
                continue
            for row in self.store.chunk_rows(reference_id):
                if row["status"] == "done":
                    if _file_intact(row["image_path"], row["image_checksum"]):
                        continue
                    self.store.reset_job(row["job_id"])
                work.append(self._chunk_work(plan, reference, row))
        self._drive(work, f"{plan.study.name}: reference chunks")
        for identity in set(plan.references) - ready:
            if self._merge_reference(identity, plan.reference_ids[identity]):
                ready.add(identity)
        return ready

    def _reference_intact(self, reference_id: int) -> bool:
        row = self.store.reference(reference_id)
        if row["checksum"] is None:
            return False
        if _file_intact(row["path"], row["checksum"]):
            return True
        print(f"mcrt: reference {row['identity']} is missing or fails its checksum "
              f"({row['path']}); rendering it again", file=sys.stderr)
        self.store.forget_reference_image(reference_id)
        return False

    def _merge_reference(self, identity: str, reference_id: int) -> bool:
        rows = self.store.chunk_rows(reference_id)
        if any(row["status"] != "done" for row in rows):
            print(f"mcrt: reference {identity} is incomplete (failed chunks); its jobs wait",
                  file=sys.stderr)
            return False
        merged = merge_reference(
            [exr.read_rgb(row["image_path"]) for row in rows],
            [exr.read_channel(row["image_path"], "emitter_fraction") for row in rows],
            [row["spp"] for row in rows])
        extra = {} if merged.emitter_fraction is None else {
            "emitter_fraction": merged.emitter_fraction}
        path = self.folder.reference_path(identity)
        publish_bytes(exr.encode_rgb(merged.image, extra), path)
        self.store.record_reference(reference_id, str(path), file_checksum(path),
                                    merged.noise_variance,
                                    sum(row["render_s"] or 0.0 for row in rows),
                                    merged.noise_variance_masked)
        return True

    def _chunk_work(self, plan: PlannedStudy, reference: ReferencePlan, row: sqlite3.Row
                    ) -> _Work:
        job = reference.chunk_job(row["chunk_index"])
        path = self.folder.chunk_path(reference.identity, row["chunk_index"])
        return self._work(plan, row["job_id"], job, None, path, None)

    def _work(self, plan: PlannedStudy, job_id: int, job: JsonObject, reference_bytes: bytes | None,
              image_path: Path, reference_noise: float | None) -> _Work:
        runner_job = {key: value for key, value in job.items() if key != "scene"}
        assert isinstance(plan.study, Study)   # renders and reference chunks: a render study's
        task = RenderTask(job_id, runner_job, plan.study.scene_of(job), reference_bytes,
                          self.options.renderer, self.options.timeout_s, plan.renderer_version)

        def publish(outcome: RenderOutcome) -> None:
            # Called on a succeeded outcome only: it has its result line and its image.
            assert outcome.result is not None and outcome.exr is not None
            # The image first, atomically; then the row. A SIGKILL in between costs one rerender.
            publish_bytes(outcome.exr, image_path)
            rmse = (outcome.result.get("metrics") or {}).get("rmse")
            corrected = None if rmse is None else noise_corrected_mse(rmse * rmse,
                                                                       reference_noise)
            self.store.record_success(job_id, outcome.result, outcome.wall_s, str(image_path),
                                      file_checksum(image_path), corrected)

        return _Work(job_id, run_render_task, task, self._allow_failed(job_id), publish)

    def _integration_work(self, job_id: int, job: JsonObject, renderer_version: str) -> _Work:
        task = IntegrationTask(job_id, job, self.options.renderer, self.options.timeout_s,
                               renderer_version)

        def publish(outcome: RenderOutcome) -> None:
            assert outcome.result is not None   # called on a succeeded outcome only
            self.store.record_integration(job_id, outcome.result, outcome.wall_s)

        return _Work(job_id, run_integration_task, task, self._allow_failed(job_id), publish)

    def _allow_failed(self, job_id: int) -> bool:
        return self.options.retry and self.store.job_status(job_id) == "failed"

    # ---- the one scheduling loop -----------------------------------------------------------

    def _drive(self, work: list[_Work], description: str) -> None:
        """Claims and submits up to `workers` jobs at a time, records each as it completes.
        A job another live runner holds is revisited until that runner finishes it."""
        waiting = deque(work)
        in_flight: dict[Any, _Work] = {}   # the executor's future -> its work
        bar = tqdm(total=len(work), desc=description, unit="job", disable=not self.options.progress
                   or not work, file=sys.stderr, dynamic_ncols=True)
        with bar:
            while waiting or in_flight:
                held_elsewhere = []
                while waiting and len(in_flight) < self.executor.workers:
                    item = waiting.popleft()
                    verdict = self.store.try_claim(item.job_id, self.runner, self.lease_s,
                                                   item.allow_failed)
                    if verdict == "claimed":
                        in_flight[self.executor.submit(item.function, item.task)] = item
                    elif verdict == "busy":
                        held_elsewhere.append(item)
                    else:
                        bar.update(1)
                if in_flight:
                    future = next(iter(self.executor.as_completed(list(in_flight))))
                    self._record(in_flight.pop(future), future)
                    bar.set_postfix(failed=self.failures)
                    bar.update(1)
                elif held_elsewhere:
                    time.sleep(0.5)
                waiting.extend(held_elsewhere)

    def _record(self, item: _Work, future: Any) -> None:
        try:
            outcome = future.result()
        except Exception as error:  # the executor itself failed (a lost Dask worker, ...)
            self.failures += 1
            self.store.record_failure(item.job_id, None, f"executor: {error!r}", "")
            return
        if outcome.succeeded:
            item.publish(outcome)
        else:
            self.failures += 1
            self.store.record_failure(item.job_id, outcome.exit_code, outcome.failure_message(),
                                      outcome.stderr)


def _file_intact(path: str | None, checksum: str | None) -> bool:
    if not (path and checksum):
        return False
    return Path(path).is_file() and file_checksum(path) == checksum


def format_seconds(seconds: float) -> str:
    return f"{seconds:.0f} s" if seconds < 120 else f"{seconds / 60:.1f} min"
