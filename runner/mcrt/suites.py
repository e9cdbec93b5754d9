"""Scene suites (docs/config.md, "Scene suites"): a study whose `scene` is an axis is measured
per scene, each against its own reference, and ranked over all scenes by the geometric mean of
each algorithm's MSE ratio to the config's `baseline` algorithm. The geometric mean is the one
average of ratios that does not depend on which algorithm is the baseline (ratios between any
two algorithms' means are the ratios of their geometric means), and no scene's error level
outweighs another's."""

import math
import statistics
from collections.abc import Sequence
from dataclasses import dataclass

from scipy import stats

from .canonical import Json, JsonObject, get_path
from .measurements import Measurements, scene_label
from .quoting import quote


def _contains(value: Json, wanted: Json) -> bool:
    """Whether `value` has what `wanted` names: for objects, each of its keys (jobs are
    canonical, so a sampler object holds its defaults too); else equality."""
    if isinstance(wanted, dict):
        return isinstance(value, dict) and all(
            _contains(value.get(key), part) for key, part in wanted.items())
    return bool(value == wanted)


# A planned job as the baseline checks see it: (job, variant, algorithm label).
LabelledJob = tuple[JsonObject, str | None, str]


def is_baseline(baseline: JsonObject, job: JsonObject, variant: str | None) -> bool:
    return all(_contains(variant if key == "variant" else get_path(job, key), value)
               for key, value in baseline.items())


def baseline_algorithms(baseline: JsonObject, jobs: Sequence[LabelledJob]) -> list[str]:
    """The algorithm labels of the (job, variant, label) triples the baseline selects."""
    return sorted({label for job, variant, label in jobs if is_baseline(baseline, job, variant)})


def baseline_job_errors(baseline: Json, jobs: Sequence[LabelledJob]) -> list[str]:
    """The baseline must select exactly one of the study's algorithms."""
    if baseline is None:
        return []
    found = baseline_algorithms(baseline, jobs)
    if len(found) == 1:
        return []
    labels = sorted({label for _, _, label in jobs})
    if not found:
        return [f"baseline: matches none of the study's algorithms ({'; '.join(labels)})"]
    return [f"baseline: matches {len(found)} algorithms ({'; '.join(found)}); name more keys "
            f"so it picks one"]


def expectation_labels(jobs: Sequence[LabelledJob], suite: bool) -> list[str]:
    """The names an expectation may give an algorithm: its labels, and in a scene suite also
    the scene-qualified ones ("scene=cornell-box sampler=...") that compare across scenes."""
    labels = sorted({label for _, _, label in jobs})
    if suite:
        labels += sorted({f"scene={scene_label(job)} {label}" for job, _, label in jobs})
    return labels


def suite_plan_errors(config: JsonObject, jobs: Sequence[LabelledJob]) -> list[str]:
    """Checks against the planned (job, variant, label) triples: the baseline picks one
    algorithm, and an expectation's `scene` names a scene of the study."""
    errors = baseline_job_errors(config.get("baseline"), jobs)
    scenes = sorted({scene_label(job) for job, _, _ in jobs})
    for index, expectation in enumerate(config.get("expectations") or []):
        scene = expectation.get("scene") if isinstance(expectation, dict) else None
        if scene is not None and scene not in scenes:
            errors.append(f"expectations[{index}].scene: no scene {quote(scene)} in this study "
                          f"(its scenes, by file stem: {', '.join(scenes)})")
    return errors


@dataclass
class SuiteRow:
    algorithm: str
    spp: int
    ratios: dict[str, float]   # scene -> the algorithm's MSE / the baseline's, at this spp
    geometric_mean: float      # over scenes; NaN when a scene lacks this algorithm or spp


def mean_squared(m: Measurements, algorithm: str, spp: int) -> float:
    """The mean over seeds of the ranking metric squared (for an RMSE, the MSE)."""
    values = [r.metrics[m.metric] ** 2 for r in m.seed_results
              if r.algorithm == algorithm and r.spp == spp and m.metric in r.metrics]
    return statistics.fmean(values) if values else math.nan


def suite_ranking(per_scene: dict[str, Measurements], baseline: str) -> list[SuiteRow]:
    """One row per algorithm and spp, best (lowest geometric mean) first within each spp."""
    keys = sorted({(c.algorithm, c.spp) for m in per_scene.values() for c in m.cells},
                  key=lambda key: (key[1], key[0]))
    rows = []
    for algorithm, spp in keys:
        ratios = {scene: mean_squared(m, algorithm, spp) / mean_squared(m, baseline, spp)
                  for scene, m in per_scene.items()}
        usable = all(math.isfinite(r) and r > 0 for r in ratios.values())
        rows.append(SuiteRow(algorithm, spp, ratios,
                             float(stats.gmean(list(ratios.values()))) if usable else math.nan))
    return sorted(rows, key=lambda row: (row.spp, math.isnan(row.geometric_mean),
                                         row.geometric_mean))
