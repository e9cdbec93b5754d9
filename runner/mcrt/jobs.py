"""A study expanded into jobs: base_job, then one variant, then one value per axis, then a seed.

Every job is canonicalized by the renderer (`mcrt-render canonical`, which owns the defaults)
before anything is derived from it, so two spellings of one render are one job. Job identity
(docs/config.md#identity) is the digest of that canonical JSON with the scene path replaced by
the scene's content digest, plus the renderer version and the reference it is measured against.
Algorithm labels name the canonical values, showing only what differs from the defaults.
"""

import copy
import itertools
import json
from collections.abc import Iterator
from dataclasses import dataclass

from .canonical import (
    Canonicalizer,
    Json,
    JsonObject,
    deep_merge,
    digest,
    flatten,
    get_path,
    set_path,
)
from .config import Study, resolve_scene


@dataclass(frozen=True)
class PlannedJob:
    job: JsonObject               # the job without runner-owned keys; scene is an absolute path
    variant: str | None
    algorithm: str                # label of the algorithm in reports
    spp: int
    seed: int
    provenance: dict[str, str]    # job key path -> the config key path it came from
    kind: str = "study"           # the jobs table's kind: 'study' (a render) or 'integration'


def job_identity(job: JsonObject, scene_digest: str, renderer_version: str,
                 reference_identity: str | None) -> str:
    # An integration job has no scene (scene_digest "").
    content = dict(job, scene=f"sha256:{scene_digest}") if scene_digest else job
    return digest({"job": content, "renderer_version": renderer_version,
                   "reference": reference_identity})


def describe_value(value: Json, default: Json = None) -> str:
    """Short text for a value in an algorithm label: {"type": "sobol", "randomize": "none"}
    -> sobol(randomize=none). With `default` (the same object with only the defaults), keys
    equal to the default are left out: {"type": "sobol", "randomize": "owen"} -> sobol."""
    if isinstance(value, dict):
        default = default if isinstance(default, dict) else {}
        rest = ",".join(f"{k}={describe_value(v)}" for k, v in sorted(value.items())
                        if k != "type" and (k not in default or default[k] != v))
        head = str(value.get("type", ""))
        return f"{head}({rest})" if head and rest else head or f"({rest})"
    if isinstance(value, str):
        return value
    return json.dumps(value)


def _default_probe(job: JsonObject, key: str) -> JsonObject:
    """The job with the object at `key` reduced to its type: canonicalized, it shows the
    defaults the object's other keys are compared with in its label."""
    value = get_path(job, key)
    probe = copy.deepcopy(job)
    set_path(probe, key, {"type": value["type"]} if "type" in value else {})
    return probe


def _label(study: Study, job: JsonObject, defaults: JsonObject, variant: str | None) -> str:
    parts = []
    for key in study.algorithm_keys:
        if key == "variant":
            parts.append(f"variant={variant}")
        else:
            value = get_path(job, key, "default")
            parts.append(f"{key}={describe_value(value, defaults.get(key))}")
    return " ".join(parts) or "all"


def _composed_jobs(study: Study) -> Iterator[tuple[JsonObject, str | None, dict[str, str]]]:
    """(job without seed, variant name, provenance) for every variant x axis choice."""
    axis_paths = list(study.axes)
    for variant_index, variant in enumerate(study.variants or [None]):
        fragment = {k: v for k, v in (variant or {}).items() if k != "name"}
        base = deep_merge(study.base_job, fragment)
        base_provenance = {path: f"variants[{variant_index}].{path}" for path in flatten(fragment)}
        for choice in itertools.product(*(enumerate(study.axes[p]) for p in axis_paths)):
            job = copy.deepcopy(base)
            provenance = dict(base_provenance)
            for path, (index, value) in zip(axis_paths, choice, strict=True):
                set_path(job, path, copy.deepcopy(value))
                provenance[path] = f"axes.{path}[{index}]"
            job["scene"] = str(resolve_scene(study.path, job["scene"]).resolve())
            yield job, variant["name"] if variant else None, provenance


def expand_jobs(study: Study, canonicalize: Canonicalizer) -> list[PlannedJob]:
    """Every job of the study, canonical, in a stable order (variant, axes in config order,
    seed). A job the renderer finds invalid stays as composed (the job check then names the
    config key). One canonicalize call for all jobs and label defaults."""
    composed = list(_composed_jobs(study))
    object_keys = [key for key in study.algorithm_keys if key != "variant"]
    probes = [(index, key, _default_probe(job, key)) for index, (job, _, _) in enumerate(composed)
              for key in object_keys if isinstance(get_path(job, key), dict)]
    canonical = canonicalize([job for job, _, _ in composed] + [probe for _, _, probe in probes])
    defaults: list[JsonObject] = [{} for _ in composed]
    for (index, key, _), probe in zip(probes, canonical[len(composed):], strict=True):
        if probe is not None:
            defaults[index][key] = get_path(probe, key)
    planned = []
    for (job, variant, provenance), canonical_job, job_defaults in zip(
            composed, canonical[:len(composed)], defaults, strict=True):
        job = canonical_job or job
        label = _label(study, job, job_defaults, variant)
        for seed in study.seeds:
            planned.append(PlannedJob(dict(job, seed=seed), variant, label, job["spp"], seed,
                                      provenance))
    return planned


def config_key_path(provenance: dict[str, str], where: str) -> str:
    """Maps a renderer's error location (a job key path) back to where the config set it:
    the longest provenance entry that is `where` or a parent of it, else base_job."""
    for path in sorted(provenance, key=len, reverse=True):
        if where == path or where.startswith(path + "."):
            return provenance[path] + where[len(path):]
    return f"base_job.{where}" if where else "base_job"

