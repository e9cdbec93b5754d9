"""Canonical JSON and the hashes built on it: one place owns how a job becomes an identity,
starting from the renderer's canonical form of the job."""

import hashlib
import json
import os
import subprocess
from collections.abc import Callable
from typing import Any

# A parsed JSON value and a JSON object (a job, a config, a renderer's result). Any is the honest
# type of what json.loads returns; the renderer and the config checks own the shapes inside.
Json = Any
JsonObject = dict[str, Any]


def canonical_json(value: Json) -> str:
    """Sorted keys, no whitespace, UTF-8 text: equal values give equal strings."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), ensure_ascii=False)


def digest(value: Json) -> str:
    """128-bit SHA-256 prefix (hex) of a value's canonical JSON: short enough for file names,
    far too long to collide among the jobs of any study."""
    return hashlib.sha256(canonical_json(value).encode()).hexdigest()[:32]


def file_checksum(path: str | os.PathLike[str]) -> str:
    """Full SHA-256 of a file's bytes, as stored beside every image the runner keeps."""
    sha = hashlib.sha256()
    with open(path, "rb") as stream:
        for block in iter(lambda: stream.read(1 << 20), b""):
            sha.update(block)
    return sha.hexdigest()


def get_path(tree: JsonObject, dotted: str, default: Json = None) -> Json:
    """tree["a"]["b"] for "a.b", or default when any step is missing."""
    node = tree
    for part in dotted.split("."):
        if not isinstance(node, dict) or part not in node:
            return default
        node = node[part]
    return node


def set_path(tree: JsonObject, dotted: str, value: Json) -> None:
    """tree["a"]["b"] = value for "a.b", creating the objects on the way."""
    *parents, leaf = dotted.split(".")
    node = tree
    for part in parents:
        node = node.setdefault(part, {})
    node[leaf] = value


def flatten(tree: JsonObject, prefix: str = "") -> JsonObject:
    """{"a": {"b": 1}} -> {"a.b": 1}; objects become dotted paths, everything else is a leaf."""
    flat: JsonObject = {}
    for key, value in tree.items():
        path = f"{prefix}{key}"
        if isinstance(value, dict) and value:
            flat.update(flatten(value, path + "."))
        else:
            flat[path] = value
    return flat


def deep_merge(base: JsonObject, overlay: JsonObject) -> JsonObject:
    """A copy of base with overlay's keys applied; nested objects merge, other values replace."""
    merged: JsonObject = json.loads(json.dumps(base))
    for key, value in overlay.items():
        if isinstance(value, dict) and isinstance(merged.get(key), dict):
            merged[key] = deep_merge(merged[key], value)
        else:
            merged[key] = json.loads(json.dumps(value))
    return merged


# Keys of a canonical job that do not change the image (the renderer's job_hash leaves them out
# too); the runner sets them per render, so they are no part of a job's identity.
RENDER_ONLY_KEYS = ("threads", "output", "reference")


# jobs -> their canonical forms (None for an invalid job)
Canonicalizer = Callable[[list[JsonObject]], list[JsonObject | None]]


def renderer_canonicalizer(renderer: str) -> Canonicalizer:
    """jobs -> `mcrt-render canonical` of each (None for an invalid one), in one process: the
    renderer owns every default, so the runner never restates them."""

    def canonicalize(jobs: list[JsonObject]) -> list[JsonObject | None]:
        if not jobs:
            return []
        completed = subprocess.run([renderer, "canonical", "-"], input=json.dumps(jobs),
                                   capture_output=True, text=True, timeout=120, check=False)
        try:
            canonical = json.loads(completed.stdout.strip().splitlines()[-1])
        except (IndexError, json.JSONDecodeError):
            canonical = None
        if completed.returncode not in (0, 2) or not isinstance(canonical, list) or len(
                canonical) != len(jobs):
            raise RuntimeError(f"{renderer} canonical failed (exit {completed.returncode}): "
                               f"{completed.stderr.strip()[-300:]}")
        return [None if job is None else {key: value for key, value in job.items()
                                          if key not in RENDER_ONLY_KEYS} for job in canonical]

    return canonicalize
