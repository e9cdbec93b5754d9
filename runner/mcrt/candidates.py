"""The settings `mcrt recommend` races (docs/recommend.md): every one estimates the same image
as the baseline, so its error can be measured as its variance over seeds, without a reference.

The default set varies one setting at a time from the baseline (the renderer's defaults: the
independent sampler, area light sampling, roulette by throughput, NEE on, branching 1): every
randomized sampler, solid-angle light sampling, roulette off and by albedo, NEE off, branching
2. The race later adds the combination of each setting's settled winner (recommend.py).
Unrandomized QMC is left out (every seed gives the same image: no variance to measure), and so
is every key that changes the converged image (references.converged_image_key): max_depth,
hide_emitters, the scene, ... stay the user's."""

import json
from dataclasses import dataclass
from pathlib import Path

from .canonical import (
    Canonicalizer,
    Json,
    JsonObject,
    canonical_json,
    deep_merge,
    get_path,
    set_path,
)
from .jobs import describe_value
from .references import converged_image_key

# Each setting: the job key it sets and the values raced, the renderer's default among them
# (that one is the baseline's, found by canonical form, so no default is restated here).
SETTINGS: dict[str, tuple[str, list[Json]]] = {
    "sampler": ("sampler", [
        {"type": "independent"}, {"type": "stratified"}, {"type": "latin-hypercube"},
        {"type": "sobol", "randomize": "owen"}, {"type": "padded-sobol"}, {"type": "zsobol"},
        {"type": "halton", "randomize": "owen"}, {"type": "multijitter"}]),
    "light_sampling": ("integrator.light_sampling", ["area", "solid_angle"]),
    "roulette": ("integrator.roulette.mode", ["off", "albedo", "throughput"]),
    "nee": ("integrator.nee", [True, False]),
    "branching": ("integrator.branching", [1, 2]),
}
# What a candidate may set: how the samples are drawn and weighted, never what they estimate.
# (spp and seed are the race's; adaptive sampling is biased at small budgets, docs/job.md.)
CANDIDATE_KEYS = ("sampler", "integrator")
BASELINE = "baseline"


@dataclass(frozen=True)
class Candidate:
    name: str                  # "baseline", "sampler=sobol(randomize=owen)", a file's name
    setting: str | None        # the one setting it varies from the baseline (SETTINGS), if any
    job: JsonObject            # the canonical job without spp and seed (scene: absolute path)

    def snippet(self) -> JsonObject:
        """The keys a user pastes into a job: the sampler and the integrator's raced keys."""
        integrator = self.job.get("integrator", {})
        picked: JsonObject = {"sampler": self.job["sampler"], "integrator": {}}
        for key in ("nee", "light_sampling", "branching"):
            if key in integrator:
                picked["integrator"][key] = integrator[key]
        if "roulette" in integrator:
            picked["integrator"]["roulette"] = {"mode": integrator["roulette"]["mode"]}
        if "max_depth" in integrator:
            picked["integrator"]["max_depth"] = integrator["max_depth"]
        return picked


class CandidateError(ValueError):
    """A candidate the race cannot measure; the message names the file and the entry."""


def _canonical(jobs: list[JsonObject], canonicalize: Canonicalizer, where: list[str]
               ) -> list[JsonObject]:
    canonical = canonicalize(jobs)
    for job, place in zip(canonical, where, strict=True):
        if job is None:
            raise CandidateError(f"{place}: the renderer refuses this job (mcrt-render "
                                 f"canonical names the key)")
    return [{k: v for k, v in job.items() if k not in ("spp", "seed")}
            for job in canonical if job is not None]


def _unrandomized(job: JsonObject) -> bool:
    return bool(get_path(job, "sampler.randomize") == "none")


def default_candidates(base_job: JsonObject, canonicalize: Canonicalizer) -> list[Candidate]:
    """The baseline first, then one candidate per non-default value of each setting."""
    varied: list[tuple[str, str, JsonObject]] = []
    for setting, (key, values) in SETTINGS.items():
        for value in values:
            job = json.loads(json.dumps(base_job))
            set_path(job, key, value)
            varied.append((setting, f"{setting}={describe_value(value)}", job))
    canonical = _canonical([base_job] + [job for _, _, job in varied], canonicalize,
                           ["base job"] + [name for _, name, _ in varied])
    baseline = Candidate(BASELINE, None, canonical[0])
    candidates, seen = [baseline], {canonical_json(baseline.job)}
    for (setting, name, _), job in zip(varied, canonical[1:], strict=True):
        if canonical_json(job) not in seen:   # the default value: the baseline itself
            seen.add(canonical_json(job))
            candidates.append(Candidate(name, setting, job))
    return candidates


def file_candidates(path: Path, base_job: JsonObject, canonicalize: Canonicalizer
                    ) -> list[Candidate]:
    """`--candidates FILE`: a JSON list of {"name": ..., "sampler": ..., "integrator": ...};
    the baseline is always raced too (every efficiency is relative to it)."""
    try:
        entries = json.loads(Path(path).read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as error:
        raise CandidateError(f"{path}: cannot read a JSON list: {error}") from error
    if not isinstance(entries, list) or not entries:
        raise CandidateError(f"{path}: expected a non-empty JSON list of candidate objects")
    names: list[str] = []
    jobs: list[JsonObject] = []
    for index, entry in enumerate(entries):
        where = f"{path}: [{index}]"
        if not isinstance(entry, dict) or not isinstance(entry.get("name"), str) \
                or not entry["name"] or entry["name"] in names + [BASELINE]:
            raise CandidateError(f"{where}: expected an object with a unique, non-empty string "
                                 f"`name` (not {BASELINE!r}, which the race adds itself)")
        fragment = {k: v for k, v in entry.items() if k != "name"}
        unknown = sorted(set(fragment) - set(CANDIDATE_KEYS))
        if unknown:
            raise CandidateError(f"{where}.{unknown[0]}: a candidate sets only "
                                 f"{' and '.join(CANDIDATE_KEYS)} (spp, seed and the image's "
                                 f"keys are the race's and the user's)")
        changes = converged_image_key(fragment)
        changes.pop("integrator", None)   # an empty integrator object sets nothing
        if changes:
            raise CandidateError(f"{where}.{next(iter(changes))}: changes the converged image, "
                                 f"so its error is not its variance; set it in the base job")
        names.append(entry["name"])
        jobs.append(deep_merge(base_job, fragment))
    canonical = _canonical([base_job, *jobs], canonicalize,
                           ["base job"] + [f"{path}: [{i}]" for i in range(len(jobs))])
    candidates = [Candidate(BASELINE, None, canonical[0])]
    for index, (name, job) in enumerate(zip(names, canonical[1:], strict=True)):
        if _unrandomized(job):
            raise CandidateError(f"{path}: [{index}].sampler.randomize: unrandomized QMC gives "
                                 f"every seed the same image, so its error cannot be measured "
                                 f"without a reference")
        candidates.append(Candidate(name, None, job))
    return candidates


def combined(candidates: list[Candidate], winners: dict[str, Candidate],
             canonicalize: Canonicalizer) -> Candidate | None:
    """The baseline with each setting's winner applied (two or more settings), or None. Light
    sampling is moot without NEE, so it is left out when NEE off is among the winners."""
    if len(winners) < 2:
        return None
    job = json.loads(json.dumps(candidates[0].job))
    names = []
    for setting, winner in winners.items():
        key, _ = SETTINGS[setting]
        if setting == "light_sampling" and "nee" in winners:
            continue
        set_path(job, key, get_path(winner.job, key))
        names.append(winner.name)
    job = _canonical([job], canonicalize, ["combination"])[0]
    if len(names) < 2 or any(canonical_json(job) == canonical_json(c.job) for c in candidates):
        return None
    return Candidate(" + ".join(names), None, job)
