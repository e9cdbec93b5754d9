"""Job keys checked by the one place that owns them: the renderer. Each distinct job of a study
(seeds aside) and each reference recipe is rendered once at 1x1 pixel; the renderer's input
errors name a job key path, which is mapped back to the config key that set it. An integration
study runs one tiny `integrate` per integrand and per sampler. This costs a few milliseconds per
job and means the runner never restates the renderer's rules."""

import concurrent.futures
import json
from collections.abc import Iterator
from dataclasses import dataclass

from .canonical import Json, JsonObject
from .config import IntegrationStudy
from .integrate_study import IntegrationTask, run_integration_task
from .jobs import config_key_path
from .quoting import short
from .scene_bundle import SceneBundle
from .study_run import PlannedStudy
from .worker import MESSAGE_LIMIT, RenderTask, run_render_task

CHECK_RESOLUTION = [1, 1]


def _probe_jobs(plan: PlannedStudy) -> Iterator[tuple[JsonObject, dict[str, str]]]:
    """(job, provenance) pairs: one per distinct job without its seed, one per reference."""
    first_seed = plan.study.seeds[0]
    for planned, _, _ in plan.jobs:
        if planned.seed == first_seed:
            yield planned.job, planned.provenance
    reference_provenance = {"sampler": "reference.sampler", "spp": "reference.spp",
                            "seed": "reference.seed_base"}
    for reference in plan.references.values():
        yield reference.chunk_job(0), reference_provenance


MAX_ERRORS_PER_JOB = 16


def _without(job: JsonObject, dotted: str) -> JsonObject | None:
    """A copy of the job with the key at `dotted` removed (the renderer's default then
    applies), or None when the job has no such key."""
    copy: JsonObject = json.loads(json.dumps(job))
    *parents, leaf = dotted.split(".")
    node: Json = copy
    for part in parents:
        node = node.get(part) if isinstance(node, dict) else None
    if not isinstance(node, dict) or leaf not in node or dotted in ("scene", "spp"):
        return None
    del node[leaf]
    return copy


def _probe(job: JsonObject, provenance: dict[str, str], scene: SceneBundle, renderer: str
           ) -> tuple[list[str], list[str]]:
    """(errors, the scene's warnings). The renderer stops at a job's first bad key; to list them
    all, the bad key is dropped and the job tried again until it passes or the error is not a
    droppable key."""
    errors: list[str] = []
    probe = {key: value for key, value in job.items() if key != "scene"}
    probe["resolution"] = CHECK_RESOLUTION
    for _ in range(MAX_ERRORS_PER_JOB):
        outcome = run_render_task(RenderTask(0, probe, scene, None, renderer, 60))
        if outcome.exit_code == 0:
            return errors, list((outcome.result or {}).get("warnings") or [])
        result = outcome.result or {}
        where = result.get("where", "")
        message = short(str(result.get("message") or outcome.failure_message()), MESSAGE_LIMIT)
        message = message.removeprefix(f"{where}: ") if where else message
        if result.get("status") != "input_error":
            errors.append(f"base_job: a 1x1 test render failed: {message}")
            break
        if "/" in where or where.endswith((".gltf", ".glb", ".bin")):
            errors.append(f"base_job.scene: {message}")   # a file inside the scene
            break
        errors.append(f"{config_key_path(provenance, where)}: {message}")
        without = _without(probe, where)
        if without is None:
            break
        probe = without
    return errors, []


NO_EMITTER = "no emitter"   # how the renderer's warning starts (renderer/cmd/render_command.cpp)


def _unlit_errors(plan: PlannedStudy, warnings: list[str]) -> list[str]:
    """A scene without an emitter under a black background renders black images only: refused
    unless the config says `"allow_unlit": true`."""
    if plan.study.raw.get("allow_unlit") or not any(w.startswith(NO_EMITTER) for w in warnings):
        return []
    for planned, _, _ in plan.jobs:
        if not any(planned.job.get("background") or [0]):
            where = config_key_path(planned.provenance, "background")
            return [f"{where}: the scene has no emitter and the background is black, so every "
                    f"image would be black; set a background, add an emissive material, or set "
                    f"\"allow_unlit\": true in the config"]
    return []


@dataclass
class JobCheck:
    errors: list[str]     # "config.key.path: message", each once, in the order of the jobs
    warnings: list[str]   # the scene's, from the renderer, each once


def _integration_errors(study: IntegrationStudy, renderer: str) -> list[str]:
    """One run of 1 point and 2 trials per integrand and per sampler: the renderer's own message
    on a bad name, mapped to the config key that named it."""
    first = {"integrand": study.integrands[0], "sampler": study.samplers[0], "count": 1,
             "trials": 2, "seed": 0}
    probes = [(f"integrands[{i}]", dict(first, integrand=name))
              for i, name in enumerate(study.integrands)]
    probes += [(f"samplers[{i}]", dict(first, sampler=sampler))
               for i, sampler in enumerate(study.samplers)]
    errors = []
    for where, job in probes:
        outcome = run_integration_task(IntegrationTask(0, job, renderer, 60))
        if outcome.exit_code != 0:
            message = outcome.stderr.strip().splitlines()[-1:] or [outcome.failure_message()]
            errors.append(f"{where}: {message[0].removeprefix('mcrt-render: ')}")
    return errors


def check_jobs_with_renderer(plan: PlannedStudy, renderer: str, workers: int) -> JobCheck:
    study = plan.study
    if isinstance(study, IntegrationStudy):
        return JobCheck(_integration_errors(study, renderer), [])
    probes = list(_probe_jobs(plan))
    with concurrent.futures.ThreadPoolExecutor(max_workers=workers) as pool:
        found = list(pool.map(lambda probe: _probe(probe[0], probe[1], study.scene_of(probe[0]),
                                                      renderer), probes))
    errors = list(dict.fromkeys(error for errors, _ in found for error in errors))
    warnings = list(dict.fromkeys(warning for _, warnings in found for warning in warnings))
    return JobCheck(errors + _unlit_errors(plan, warnings), warnings)
