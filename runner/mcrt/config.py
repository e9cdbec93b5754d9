"""Study configs (docs/config.md, docs/studies.md): load and validate them, every error at once
with its key path. Two kinds: render studies and integration studies (`"kind": "integrate"`);
both share the name, claim and verdict keys checked here once.

The runner checks what it owns (the study's structure, seeds, the reference recipe, the
expectations' schema) and the few job keys it needs itself (scene, spp, resolution). Every other
job key, integrand and sampler name is the renderer's to judge: `job_check` asks it, so its
rules live in one place.
"""

import fnmatch
import json
import math
import os
import re
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

from .canonical import Json, JsonObject
from .json_depth import nesting_depth_error
from .quoting import quote
from .scene_bundle import SceneBundle, load_scene_bundle

# expectations, slope_range and reading are the verdict's (runner/mcrt/verdict.py, docs/studies.md).
STUDY_KEYS = {"name", "claim", "base_job", "axes", "variants", "seeds", "reference", "algorithm",
              "expectations", "slope_range", "reading", "metric", "allow_unlit", "baseline",
              "cost", "confidence"}
REFERENCE_KEYS = {"spp", "sampler", "chunks", "seed_base", "scene", "max_noise_fraction"}
COST_KEYS = {"spp", "repeats", "cpu"}
DEFAULT_COST_REPEATS = 5
# Job keys the runner sets on every job itself; a config may not set them.
RUNNER_OWNED = {"threads": "set by the runner (one thread per job)",
                "output": "set by the runner (renders are kept under the results folder)",
                "reference": "set by the runner from the study's `reference`",
                "seed": "set from the study's `seeds`"}
MAX_SPP = 1048576
# The most seeds a range of seeds may grow to (docs/config.md, "Seeds sized to settle").
MAX_SEEDS = 1024
DEFAULT_SEED_BASE = 1_000_000   # reference chunk seeds start here, far from study seeds
MAX_SEED = 2**63 - 1            # the renderer's largest seed (renderer/render/job.cpp)
# fullmatch, never match: `$` also matches before a trailing newline ("abc\n" would pass and
# make a folder html/abc\n/).
NAME_PATTERN = re.compile(r"^[a-z0-9][a-z0-9._-]{0,63}$")


# ---- the verdict's keys: checked here, evaluated by verdict.py ------------------------------

# Per-seed metrics a study may have, each lower-is-better; a study shows those its results hold.
METRICS = {
    "rmse": "whole-image RMSE against the reference (HDR, linear)",
    "corrected_rmse": "sqrt(max(0, RMSE² − the reference's own per-pixel variance))",
    "rmse_masked": "RMSE over the pixels whose reference does not see an emitter",
    "corrected_rmse_masked": "sqrt(max(0, masked RMSE² − the reference's variance over the "
                             "same pixels))",
    "rmse_display": "RMSE of the sRGB-encoded image clamped to [0, 1]",
    "rel_mse": "relative MSE, mean of (render − reference)² / (reference² + 0.01)",
    "mae": "mean absolute error",
}
# What a render study's config may name as its `metric`, and the default (docs/config.md, "The
# metric"): emitter-masked RMSE, since where the camera sees a light, whole-image RMSE measures
# the light's outline.
RANKING_METRICS = ("rmse", "rmse_masked", "rmse_display", "rel_mse")
DEFAULT_RANKING_METRIC = "rmse_masked"
# What an expectation may compare: the per-seed metrics and two of every cell.
EXPECTATION_METRICS = [*METRICS, "render_s", "efficiency"]
EXPECTATION_TYPES = {"slope": {"algorithm"},
                     "compare": {"algorithm", "than"},
                     "equal_time": {"algorithm", "is", "than"},
                     "best": {"algorithm"},
                     "unbiased": {"algorithms", "within_se"}}
EXPECTATION_OPTIONAL = {"why", "spp", "among", "scene"}   # scene: one scene of a suite
# A slope's claim: a band [low, high], or one bound (an upper bound on the exponent of an error
# such as Eq. 15.7's, which a faster rate must not fail).
SLOPE_BOUNDS = ("within", "at_most", "at_least")
# An expectation without `metric` is judged by the study's (its ranking metric, or that
# metric's noise-corrected form for fits).
EXPECTATION_OPTIONAL_BY_TYPE = {"slope": {"metric", *SLOPE_BOUNDS}, "equal_time": {"metric"},
                                "compare": {"metric", "is", "within"}, "best": {"metric"},
                                "unbiased": {"max_bias_percent", "power"}}


def _named_algorithms(expectation: JsonObject) -> list[tuple[str, str]]:
    named: list[tuple[str, str]] = [(key, expectation[key]) for key in ("algorithm", "than")
                                    if key in expectation]
    named += [(f"among[{i}]", name) for i, name in enumerate(expectation.get("among") or [])]
    return named


def expectation_errors(expectations: Json, labels: list[str] | None) -> list[str]:
    """Every problem of a config's `expectations`, as "expectations[i].key: message". With
    labels (the study's algorithm labels), names that match none of them are errors too."""
    if expectations is None:
        return []
    if not isinstance(expectations, list):
        return ["expectations: expected a list of objects (docs/studies.md)"]
    errors = []
    for index, expectation in enumerate(expectations):
        where = f"expectations[{index}]"
        kind = expectation.get("type") if isinstance(expectation, dict) else None
        if kind not in EXPECTATION_TYPES:
            errors.append(f"{where}.type: expected one of {', '.join(EXPECTATION_TYPES)}, "
                          f"got {quote(kind)}")
            continue
        required = EXPECTATION_TYPES[kind]
        for key in sorted(required - set(expectation)):
            errors.append(f"{where}.{key}: required for type {quote(kind)}")
        allowed = (required | EXPECTATION_OPTIONAL
                   | EXPECTATION_OPTIONAL_BY_TYPE.get(kind, set()) | {"type"})
        for key in sorted(set(expectation) - allowed):
            errors.append(f"{where}.{key}: unknown key for type {quote(kind)}")
        if kind == "slope":
            errors += _slope_bound_errors(expectation, where)
        if kind == "compare":
            errors += _compare_claim_errors(expectation, where)
        if "metric" in expectation and expectation["metric"] not in [
                *EXPECTATION_METRICS, "equal_time_rmse"]:
            errors.append(f"{where}.metric: expected one of {', '.join(EXPECTATION_METRICS)}"
                          f"{', equal_time_rmse' if kind == 'best' else ''}, got "
                          f"{quote(expectation['metric'])}")
        if kind != "best" and expectation.get("metric") == "equal_time_rmse":
            errors.append(f"{where}.metric: equal_time_rmse is for type 'best' (use type "
                          f"'equal_time' to compare two algorithms)")
        if "is" in expectation and expectation["is"] not in ("lower", "higher"):
            errors.append(f"{where}.is: expected 'lower' or 'higher', got "
                          f"{quote(expectation['is'])}")
        if kind == "unbiased" and not (isinstance(expectation.get("within_se"), int | float)
                                       and expectation["within_se"] > 0):
            errors.append(f"{where}.within_se: expected a number of standard errors > 0")
        if not _is_number_in(expectation.get("max_bias_percent", 1.0), 0.0, math.inf):
            errors.append(f"{where}.max_bias_percent: expected a percentage > 0, got "
                          f"{quote(expectation['max_bias_percent'])}")
        if not _is_number_in(expectation.get("power", 0.5), 0.0, 1.0):
            errors.append(f"{where}.power: expected a probability between 0 and 1, got "
                          f"{quote(expectation['power'])}")
        if labels is not None:
            for key, name in _named_algorithms(expectation):
                if name not in labels:
                    errors.append(f"{where}.{key}: no algorithm {quote(name)} in this study (its "
                                  f"algorithms: {'; '.join(labels)})")
            pattern = expectation.get("algorithms")
            if isinstance(pattern, str) and not fnmatch.filter(labels, pattern):
                errors.append(f"{where}.algorithms: {quote(pattern)} matches no algorithm")
    return errors


def _slope_bound_errors(expectation: JsonObject, where: str) -> list[str]:
    bounds = [key for key in SLOPE_BOUNDS if key in expectation]
    if len(bounds) != 1:
        return [f"{where}: expected exactly one of within, at_most, at_least, got "
                f"{', '.join(bounds) or 'none'}"]
    value = expectation[bounds[0]]
    if bounds[0] != "within":
        return [] if _is_number_in(value, -math.inf, math.inf) else [
            f"{where}.{bounds[0]}: expected a number, got {quote(value)}"]
    if not (isinstance(value, list) and len(value) == 2 and all(
            isinstance(v, int | float) for v in value) and value[0] < value[1]):
        return [f"{where}.within: expected [low, high] with low < high, got {quote(value)}"]
    return []


def _compare_claim_errors(expectation: JsonObject, where: str) -> list[str]:
    """A compare claims a side (`is`: lower or higher) or an equivalence (`within`: the ratio
    mine / theirs in [low, high], 0 < low < 1 < high)."""
    claims = [key for key in ("is", "within") if key in expectation]
    if len(claims) != 1:
        return [f"{where}: expected exactly one of is, within, got {', '.join(claims) or 'none'}"]
    within = expectation.get("within")
    if claims == ["within"] and not (
            isinstance(within, list) and len(within) == 2
            and all(_is_number_in(v, 0.0, math.inf) for v in within) and within[0] < 1 < within[1]):
        return [f"{where}.within: expected a ratio band [low, high] with 0 < low < 1 < high, "
                f"got {quote(within)}"]
    return []


def seed_looks(seeds: Json) -> list[int]:
    """How many seeds each look at a study's results has: a list of seeds is one look; a range
    {"min": a, "max": b} looks at a, 2a, 4a, ... and b (docs/studies.md, "Seeds sized to
    settle"). The verdict's error rate is split evenly over the looks."""
    if isinstance(seeds, dict) and _is_int(seeds.get("min")) and _is_int(seeds.get("max")):
        counts, count = [], max(int(seeds["min"]), 2)
        while count < seeds["max"]:
            counts.append(count)
            count *= 2
        return counts + [int(seeds["max"])]
    return [len(seeds) if isinstance(seeds, list) else 0]


def confidence_errors(value: Json) -> list[str]:
    if value is None or _is_number_in(value, 0.5, 1.0):
        return []
    return [f"confidence: expected a probability between 0.5 and 1, such as 0.95, got "
            f"{quote(value)}"]


def _is_number_in(value: Json, low: float, high: float) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and low < value < high


def slope_range_errors(slope_range: Json) -> list[str]:
    """A config's optional `slope_range`: [lowest N, highest N] of the slope fit."""
    if slope_range is None or (isinstance(slope_range, list) and len(slope_range) == 2 and all(
            isinstance(v, int) and not isinstance(v, bool) for v in slope_range)
            and 0 < slope_range[0] < slope_range[1]):
        return []
    return [f"slope_range: expected [lowest N, highest N], integers, got {quote(slope_range)}"]



class ConfigError(Exception):
    """All problems of a config, each as "key.path: message"."""

    def __init__(self, errors: list[str]):
        super().__init__("\n".join(errors))
        self.errors = errors


@dataclass
class ReferenceRecipe:
    spp: int
    sampler: JsonObject
    chunks: int
    seed_base: int
    scene: str | None = None   # absolute path of the scene it renders, when not the job's
    # reference.spp as a range (min, max): `spp` is then the min, which a pilot may grow by
    # powers of two, chunks with it (docs/config.md, "References sized by what they must
    # resolve"). Not in as_json: a grown recipe is another spp and chunk count.
    spp_range: tuple[int, int] | None = None

    def as_json(self) -> JsonObject:
        """The recipe as identities and the store see it; `scene` is not in it: the reference's
        identity holds that scene's content digest instead (references.plan_reference)."""
        return {"spp": self.spp, "sampler": self.sampler, "chunks": self.chunks,
                "seed_base": self.seed_base}


@dataclass(frozen=True)
class CostRecipe:
    """How each algorithm's cost is timed (runner/mcrt/cost.py)."""
    spp: int
    repeats: int
    cpu: int | None        # the CPU the timed renders are pinned to; None: the last allowed one


@dataclass
class Study:
    name: str
    claim: str
    path: Path
    base_job: JsonObject
    axes: dict[str, list[Json]]
    variants: list[JsonObject]
    seeds: list[int]
    reference: ReferenceRecipe
    algorithm_keys: list[str]
    scenes: dict[str, SceneBundle]   # absolute path -> bundle: every job's and reference's scene
    raw: JsonObject = field(repr=False)
    cost: CostRecipe | None = None
    metric: str = DEFAULT_RANKING_METRIC
    # (min, max) of a range of seeds: `seeds` is then the first look's, 0..min-1.
    seed_range: tuple[int, int] | None = None

    @property
    def scene(self) -> SceneBundle:
        """The first scene (the only one unless `scene` is an axis)."""
        return next(iter(self.scenes.values()))

    def scene_of(self, job: JsonObject) -> SceneBundle:
        return self.scenes[job["scene"]]


def _is_int(value: Json) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _describe(value: Json) -> str:
    return quote(value)


def _check_spp(where: str, value: Json, errors: list[str]) -> None:
    if not (_is_int(value) and 1 <= value <= MAX_SPP):
        errors.append(f"{where}: expected an integer in 1..{MAX_SPP}, got {_describe(value)}")


def _check_resolution(where: str, value: Json, errors: list[str]) -> None:
    if not (isinstance(value, list) and len(value) == 2
            and all(_is_int(v) and 1 <= v <= 16384 for v in value)):
        errors.append(f"{where}: expected [width, height], integers 1..16384, got "
                      f"{_describe(value)}")


# The job keys the runner itself relies on (planning, estimates, reports), checked here.
RUNNER_CHECKED: dict[str, Callable[[str, Json, list[str]], None]] = {
    "spp": _check_spp, "resolution": _check_resolution}


def _check_job_fragment(where: str, fragment: JsonObject, errors: list[str]) -> None:
    """Runner-owned keys and the keys in RUNNER_CHECKED, in a partial job."""
    for key, value in fragment.items():
        if key in RUNNER_OWNED:
            errors.append(f"{where}.{key}: {RUNNER_OWNED[key]}")
        elif key in RUNNER_CHECKED:
            RUNNER_CHECKED[key](f"{where}.{key}", value, errors)


def _check_axes(axes: Json, errors: list[str]) -> dict[str, list[Json]]:
    if axes is None:
        return {}
    if not isinstance(axes, dict):
        errors.append(f"axes: expected an object of job key path -> list of values, got "
                      f"{_describe(axes)}")
        return {}
    valid: dict[str, list[Json]] = {}
    for path, values in axes.items():
        where = f"axes.{path}"
        parts = path.split(".")
        if not all(re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", part) for part in parts):
            errors.append(f"{where}: expected a dotted job key path such as integrator.nee")
            continue
        if parts[0] in RUNNER_OWNED:
            errors.append(f"{where}: {RUNNER_OWNED[parts[0]]}")
            continue
        if not isinstance(values, list) or not values:
            errors.append(f"{where}: expected a non-empty list of values, got {_describe(values)}")
            continue
        if len({json.dumps(v, sort_keys=True) for v in values}) != len(values):
            errors.append(f"{where}: values repeat")
        if path in RUNNER_CHECKED:
            for index, value in enumerate(values):
                RUNNER_CHECKED[path](f"{where}[{index}]", value, errors)
        valid[path] = values
    for path in valid:
        for other in valid:
            if other != path and other.startswith(path + "."):
                errors.append(f"axes.{other}: overlaps axes.{path}; sweep one of them")
    return valid


def _check_variants(variants: Json, axes: dict[str, list[Json]], errors: list[str]
                    ) -> list[JsonObject]:
    if variants is None:
        return []
    if not isinstance(variants, list) or not variants:
        errors.append(f"variants: expected a non-empty list of objects, got "
                      f"{_describe(variants)}")
        return []
    names: set[Json] = set()   # a bad name too: each is reported once
    for index, variant in enumerate(variants):
        where = f"variants[{index}]"
        if not isinstance(variant, dict):
            errors.append(f"{where}: expected an object with a `name`, got {_describe(variant)}")
            continue
        name = variant.get("name")
        if not (isinstance(name, str) and NAME_PATTERN.fullmatch(name)):
            errors.append(f"{where}.name: expected a name matching {NAME_PATTERN.pattern}, got "
                          f"{_describe(name)}")
        elif name in names:
            errors.append(f"{where}.name: {quote(name)} is used twice")
        names.add(name)
        fragment = {k: v for k, v in variant.items() if k != "name"}
        _check_job_fragment(where, fragment, errors)
        if "scene" in fragment:
            errors.append(f"{where}.scene: a variant keeps the study's scenes (make scene an "
                          f"axis to run on several)")
        for path in _fragment_paths(fragment):
            for axis in axes:
                if path == axis or path.startswith(axis + ".") or axis.startswith(path + "."):
                    errors.append(f"{where}.{path}: also swept by axes.{axis}; a variant must "
                                  f"set keys the axes leave alone")
    return variants


def _fragment_paths(fragment: JsonObject, prefix: str = "") -> Iterator[str]:
    for key, value in fragment.items():
        if isinstance(value, dict) and value:
            yield from _fragment_paths(value, f"{prefix}{key}.")
        yield f"{prefix}{key}"


def _check_seed_range(seeds: JsonObject, seed_base: int, errors: list[str]) -> list[int]:
    """{"min": a, "max": b}: seeds 0..a-1 at the first look, up to 0..b-1 at the last."""
    for key in sorted(set(seeds) - {"min", "max"}):
        errors.append(f"seeds.{key}: unknown key (a range of seeds has min and max)")
    low: Json = seeds.get("min")
    high: Json = seeds.get("max")
    limit = min(MAX_SEEDS, seed_base)
    if not (_is_int(low) and 2 <= low <= limit):
        errors.append(f"seeds.min: expected an integer in 2..{limit} (two seeds at least: an "
                      f"interval needs a spread), got {_describe(low)}")
        return []
    if not (_is_int(high) and low <= high <= limit):
        errors.append(f"seeds.max: expected an integer in seeds.min..{limit} ({MAX_SEEDS} at "
                      f"most, and below reference.seed_base), got {_describe(high)}")
        return []
    return list(range(low))


def _check_seeds(seeds: Json, seed_base: int, errors: list[str]) -> list[int]:
    if isinstance(seeds, dict):
        return _check_seed_range(seeds, seed_base, errors)
    if not (isinstance(seeds, list) and seeds):
        errors.append(f"seeds: expected a non-empty list of integers >= 0, got {_describe(seeds)}")
        return []
    for index, seed in enumerate(seeds):
        if not (_is_int(seed) and 0 <= seed < seed_base):
            errors.append(f"seeds[{index}]: expected an integer in 0..{seed_base - 1} (reference "
                          f"chunks use seeds from reference.seed_base on), got {_describe(seed)}")
    if len(set(map(str, seeds))) != len(seeds):
        errors.append("seeds: values repeat")
    return seeds


def _check_reference(reference: Json, config_path: Path, scenes: dict[str, SceneBundle],
                     errors: list[str]) -> ReferenceRecipe | None:
    if not isinstance(reference, dict):
        errors.append(f"reference: expected an object {{spp, sampler, chunks}}, got "
                      f"{_describe(reference)}")
        return None
    for key in sorted(set(reference) - REFERENCE_KEYS):
        errors.append(f"reference.{key}: unknown key (expected one of "
                      f"{', '.join(sorted(REFERENCE_KEYS))})")
    # Json until checked: a bad value is reported, and the recipe is then never used
    spp: Json = reference.get("spp")
    chunks = reference.get("chunks", 2)
    sampler = reference.get("sampler", {"type": "independent"})
    seed_base = reference.get("seed_base", DEFAULT_SEED_BASE)
    spp_range = None
    if isinstance(spp, dict):
        spp_range = _check_reference_spp_range(spp, chunks, errors)
        spp = spp_range[0] if spp_range else None
    else:
        _check_spp("reference.spp", spp, errors)
    # Two chunks at least: the reference's own noise is estimated from their spread.
    if not (_is_int(chunks) and 2 <= chunks <= 1024):
        errors.append(f"reference.chunks: expected an integer in 2..1024, got {_describe(chunks)}")
    elif _is_int(spp) and spp < chunks:
        errors.append(f"reference.chunks: {chunks} chunks need reference.spp >= {chunks}")
    if not isinstance(sampler, dict):
        errors.append(f"reference.sampler: expected a sampler object, got {_describe(sampler)}")
    # Chunk i renders with seed seed_base + i, and the renderer takes seeds up to 2^63 - 1.
    highest = MAX_SEED - (chunks - 1 if _is_int(chunks) and 2 <= chunks <= 1024 else 1023)
    if not (_is_int(seed_base) and 1 <= seed_base <= highest):
        errors.append(f"reference.seed_base: expected an integer in 1..{highest} (chunk seeds "
                      f"seed_base + chunk index must stay below 2^63), got {_describe(seed_base)}")
        seed_base = DEFAULT_SEED_BASE
    if not _is_number_in(reference.get("max_noise_fraction", 0.5), 0.0, 1.0):
        errors.append(f"reference.max_noise_fraction: expected a fraction between 0 and 1 of "
                      f"the smallest MSE, got {_describe(reference['max_noise_fraction'])}")
    scene = reference.get("scene")
    if scene is not None:
        bundles = check_scenes([("reference.scene", scene)], config_path, errors)
        scenes.update(bundles)
        scene = next(iter(bundles), None)
    return ReferenceRecipe(spp, sampler, chunks, seed_base, scene, spp_range)


def _check_reference_spp_range(spp: JsonObject, chunks: Json, errors: list[str]
                               ) -> tuple[int, int] | None:
    """{"min": a, "max": b}: the reference starts at a spp and grows, chunks with it, so a must
    split evenly into the chunks (a grown reference reuses the smaller one's chunks)."""
    for key in sorted(set(spp) - {"min", "max"}):
        errors.append(f"reference.spp.{key}: unknown key (a range of spp has min and max)")
    low: Json = spp.get("min")
    high: Json = spp.get("max")
    count = len(errors)
    _check_spp("reference.spp.min", low, errors)
    if len(errors) == count and not (_is_int(high) and low <= high <= MAX_SPP):
        errors.append(f"reference.spp.max: expected an integer in reference.spp.min.."
                      f"{MAX_SPP}, got {_describe(high)}")
    if len(errors) == count and _is_int(chunks) and chunks >= 1 and low % chunks:
        errors.append(f"reference.spp.min: {low} does not split evenly into {chunks} chunks "
                      f"(reference.chunks); a grown reference keeps the chunks' spp")
    return (low, high) if len(errors) == count else None


def _baseline_errors(baseline: Json, algorithm_keys: list[str], suite: bool) -> list[str]:
    """A config's `baseline`: {algorithm key: value}, e.g. {"sampler": {"type": "independent"}}
    or {"variant": "adaptive"}; the keys are the study's algorithm keys. Whether it picks out
    exactly one algorithm is checked against the planned jobs (suites.baseline_job_errors)."""
    if baseline is None:
        return ['baseline: required when scene is an axis: the algorithm every scene\'s errors '
                'are divided by, such as {"sampler": {"type": "independent"}}'] if suite else []
    if not (isinstance(baseline, dict) and baseline):
        return [f"baseline: expected an object of algorithm key -> value, such as "
                f'{{"sampler": {{"type": "independent"}}}}, got {quote(baseline)}']
    return [f"baseline.{key}: not an algorithm key of this study (one of "
            f"{', '.join(algorithm_keys) or 'none'})" for key in baseline
            if key not in algorithm_keys]


def _check_cost(cost: Json, errors: list[str]) -> CostRecipe | None:
    if cost is None:
        return None
    if not isinstance(cost, dict):
        errors.append(f"cost: expected an object {{spp, repeats, cpu}}, got {_describe(cost)}")
        return None
    for key in sorted(set(cost) - COST_KEYS):
        errors.append(f"cost.{key}: unknown key (expected one of {', '.join(sorted(COST_KEYS))})")
    # Json until checked: a bad value is reported, and the recipe is then never used
    spp: Json = cost.get("spp")
    repeats, cpu = cost.get("repeats", DEFAULT_COST_REPEATS), cost.get("cpu")
    _check_spp("cost.spp", spp, errors)
    # Three at least: a median of two is their mean, as sensitive to one slow render as any.
    if not (_is_int(repeats) and 3 <= repeats <= 1000):
        errors.append(f"cost.repeats: expected an integer in 3..1000, got {_describe(repeats)}")
    allowed = sorted(os.sched_getaffinity(0))
    if cpu is not None and not (_is_int(cpu) and cpu in allowed):
        errors.append(f"cost.cpu: expected one of the CPUs this process may run on "
                      f"({', '.join(map(str, allowed))}), got {_describe(cpu)}")
    return CostRecipe(spp, repeats, cpu)


def _check_algorithm(algorithm: Json, axes: dict[str, list[Json]], variants: list[JsonObject],
                     errors: list[str]) -> list[str]:
    # The scene is what a suite ranks algorithms across, never part of one.
    varying = [path for path in axes if path not in ("spp", "scene")] + (
        ["variant"] if variants else [])
    if algorithm is None:
        return varying
    if not (isinstance(algorithm, list) and all(isinstance(k, str) for k in algorithm)):
        errors.append(f"algorithm: expected a list of axis key paths, got {_describe(algorithm)}")
        return varying
    for index, key in enumerate(algorithm):
        if key not in varying:
            errors.append(f"algorithm[{index}]: {quote(key)} is not a varying key (one of "
                          f"{', '.join(varying) or 'none'}; spp, seed and scene never are)")
    return algorithm


def check_scenes(entries: list[tuple[str, Json]], config_path: Path, errors: list[str]
                 ) -> dict[str, SceneBundle]:
    """(config key path, scene value) pairs -> {absolute path: bundle}. Reports name scenes by
    their file stem, so two scenes of a study may not share one."""
    bundles: dict[str, SceneBundle] = {}
    stems: dict[str, str] = {}   # file stem -> the config key that named it
    for where, value in entries:
        if not isinstance(value, str):
            errors.append(f"{where}: expected the path of a .gltf/.glb file, got "
                          f"{_describe(value)}")
            continue
        try:
            path = resolve_scene(config_path, value).resolve()
        except OSError as error:   # e.g. a 5000-character name: one line, the path quoted short
            errors.append(f"{where}: {quote(value)} cannot be opened: {error.strerror or error}")
            continue
        if path.stem in stems:
            errors.append(f"{where}: its file stem {quote(path.stem)}, the scene's label in "
                          f"reports, is also {stems[path.stem]}'s")
            continue
        try:
            bundles[str(path)] = load_scene_bundle(path)
            stems[path.stem] = where
        except ValueError as error:
            errors.append(f"{where}: {error}")
    return bundles


def _check_metric(metric: Json, errors: list[str]) -> str:
    if metric is None:
        return DEFAULT_RANKING_METRIC
    if metric not in RANKING_METRICS:
        errors.append(f"metric: expected one of {', '.join(RANKING_METRICS)}, got "
                      f"{_describe(metric)}")
    return str(metric)


def resolve_scene(config_path: Path, scene: str) -> Path:
    """A relative `scene` is taken from the config file's folder (like an include path), so a
    config and its scenes can move together."""
    path = Path(scene)
    return path if path.is_absolute() else (config_path.parent / path)


def _check_common(raw: JsonObject, keys: set[str], errors: list[str]) -> None:
    """What every kind of study has: known keys, a name, a claim, the verdict's keys."""
    for key in sorted(set(raw) - keys):
        errors.append(f"{key}: unknown key (expected one of {', '.join(sorted(keys))})")
    name = raw.get("name")
    if not (isinstance(name, str) and NAME_PATTERN.fullmatch(name)):
        errors.append(f"name: expected a name matching {NAME_PATTERN.pattern}, got "
                      f"{_describe(name)}")
    claim = raw.get("claim")
    if not (isinstance(claim, str) and claim.strip()):
        errors.append("claim: expected the chapter's claim this study tests, as text")
    errors += expectation_errors(raw.get("expectations"), None) + slope_range_errors(
        raw.get("slope_range")) + confidence_errors(raw.get("confidence"))


def parse_study(raw: JsonObject, config_path: Path) -> Study:
    """Validates a parsed render-study config; raises ConfigError listing every problem."""
    errors: list[str] = []
    _check_common(raw, STUDY_KEYS, errors)
    base_job = raw.get("base_job")
    if not isinstance(base_job, dict):
        errors.append(f"base_job: expected an object of job keys (docs/job.md), got "
                      f"{_describe(base_job)}")
        base_job = {}
    else:
        _check_job_fragment("base_job", base_job, errors)
    axes = _check_axes(raw.get("axes"), errors)
    scenes = _check_study_scenes(base_job, axes, config_path, errors)
    variants = _check_variants(raw.get("variants"), axes, errors)
    reference = _check_reference(raw.get("reference"), config_path, scenes, errors)
    seed_base = reference.seed_base if reference else DEFAULT_SEED_BASE
    seeds = _check_seeds(raw.get("seeds"), seed_base, errors)
    algorithm_keys = _check_algorithm(raw.get("algorithm"), axes, variants, errors)
    metric = _check_metric(raw.get("metric"), errors)
    if not isinstance(raw.get("allow_unlit", False), bool):
        errors.append(f"allow_unlit: expected true or false, got {_describe(raw['allow_unlit'])}")
    errors += _baseline_errors(raw.get("baseline"), algorithm_keys, "scene" in axes)
    cost = _check_cost(raw.get("cost"), errors)
    if "spp" not in axes and "spp" not in base_job and not (
            variants and all(isinstance(v, dict) and "spp" in v for v in variants)):
        errors.append("base_job.spp: set spp in base_job, axes or every variant (the report is "
                      "per spp)")
    if errors:
        raise ConfigError(errors)
    assert reference is not None   # else _check_reference reported it
    seed_range = ((raw["seeds"]["min"], raw["seeds"]["max"]) if isinstance(raw["seeds"], dict)
                  else None)
    return Study(raw["name"], raw["claim"], config_path, base_job, axes, variants, seeds, reference,
                 algorithm_keys, scenes, raw, cost, metric, seed_range)


def _check_study_scenes(base_job: JsonObject, axes: dict[str, list[Json]], config_path: Path,
                        errors: list[str]) -> dict[str, SceneBundle]:
    """The jobs' scenes: base_job.scene, or the values of axes.scene (a suite), not both."""
    if "scene" in axes:
        if "scene" in base_job:
            errors.append("base_job.scene: also swept by axes.scene; set the scene in one place")
        return check_scenes([(f"axes.scene[{index}]", value)
                             for index, value in enumerate(axes["scene"])], config_path, errors)
    if not isinstance(base_job.get("scene"), str):
        errors.append(f"base_job.scene: expected the path of a .gltf/.glb file, got "
                      f"{_describe(base_job.get('scene'))}")
        return {}
    return check_scenes([("base_job.scene", base_job["scene"])], config_path, errors)


INTEGRATE_KIND = "integrate"
INTEGRATION_KEYS = {"kind", "name", "claim", "integrands", "samplers", "counts", "trials",
                    "seeds", "slope_range", "expectations", "reading"}
INTEGRATION_SAMPLER_KEYS = {"type", "randomize"}
MAX_COUNT = 1 << 20


@dataclass
class IntegrationStudy:
    """Every integrand x sampler x point count x seed is one `mcrt-render integrate` job."""
    name: str
    claim: str
    path: Path
    integrands: list[str]
    samplers: list[JsonObject]
    counts: list[int]
    trials: int
    seeds: list[int]
    slope_range: tuple[int, int] | None
    raw: JsonObject = field(repr=False)


def _list_of(raw: JsonObject, key: str, check: Callable[[Json], str | None], errors: list[str]
             ) -> list[Json]:
    values = raw.get(key)
    if not (isinstance(values, list) and values):
        errors.append(f"{key}: expected a non-empty list")
        return []
    for index, value in enumerate(values):
        problem = check(value)
        if problem:
            errors.append(f"{key}[{index}]: {problem}, got {quote(value)}")
    return values


def _integration_sampler_problem(value: Json) -> str | None:
    if not (isinstance(value, dict) and isinstance(value.get("type"), str)):
        return "expected a sampler object with a `type` (docs/samplers.md)"
    unknown = sorted(set(value) - INTEGRATION_SAMPLER_KEYS)
    if not unknown:
        return None
    return f"unknown key {quote(unknown[0])} (integrate takes type and randomize)"


def parse_integration_study(raw: JsonObject, config_path: Path) -> IntegrationStudy:
    """Validates an integration-study config; the renderer judges integrand and sampler names
    (job_check). Raises ConfigError listing every problem."""
    errors: list[str] = []
    _check_common(raw, INTEGRATION_KEYS, errors)
    integrands = _list_of(raw, "integrands", lambda v: None if isinstance(v, str)
                          else "expected an integrand name (mcrt-render integrate --list)", errors)
    samplers = _list_of(raw, "samplers", _integration_sampler_problem, errors)
    counts = _list_of(raw, "counts", lambda v: None if _is_int(v) and 1 <= v <= MAX_COUNT
                      else f"expected an integer in 1..{MAX_COUNT}", errors)
    seeds = _list_of(raw, "seeds", lambda v: None if _is_int(v) and v >= 0
                     else "expected an integer >= 0", errors)
    trials = raw.get("trials", 8)
    if not (_is_int(trials) and trials >= 2):
        errors.append(f"trials: expected an integer >= 2 (the MSE needs a spread), got "
                      f"{quote(trials)}")
    if errors:
        raise ConfigError(errors)
    slope_range = raw.get("slope_range")
    return IntegrationStudy(raw["name"], raw["claim"], config_path, integrands, samplers, counts,
                            trials, seeds, tuple(slope_range) if slope_range else None, raw)


def parse_any_study(raw: Json, config_path: Path) -> "Study | IntegrationStudy":
    if not isinstance(raw, dict):
        raise ConfigError([f"{config_path}: expected a JSON object at the top level"])
    if raw.get("kind", "render") == INTEGRATE_KIND:
        return parse_integration_study(raw, config_path)
    if "kind" in raw:
        raise ConfigError([f"kind: expected {quote(INTEGRATE_KIND)} or no kind (a render study), "
                           f"got {_describe(raw['kind'])}"])
    return parse_study(raw, config_path)


def load_study(config_path: str | os.PathLike[str]) -> "Study | IntegrationStudy":
    path = Path(config_path).resolve()
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise ConfigError([f"{path}: config file does not exist"]) from None
    depth_problem = nesting_depth_error(text)
    if depth_problem:
        raise ConfigError([f"{path}: {depth_problem}"])
    try:
        raw = json.loads(text)
    except json.JSONDecodeError as error:
        raise ConfigError([f"{path}: not JSON (line {error.lineno}, column "
                           f"{error.colno}: {error.msg})"]) from None
    return parse_any_study(raw, path)
