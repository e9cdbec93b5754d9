"""What `mcrt recommend` prints and writes (docs/recommend.md): the ranked table, the pick as a
job snippet, the settings without a measurable difference, the error-vs-time plot of the
leaders, and a study config that checks the pick against a reference."""

import io
import json
import math
import os
import re
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .candidates import BASELINE
from .canonical import JsonObject

if TYPE_CHECKING:
    from .recommend import Race, Recommendation, Row

LEADERS_PLOTTED = 3


def scene_stem(scene: Path) -> str:
    stem = re.sub(r"[^a-z0-9._-]+", "-", scene.stem.lower()).strip("-._") or "scene"
    return stem[:48]


def plot_error_vs_time(race: "Race", rows: "list[Row]", path: Path) -> Path:
    """MSE against render time for the leaders and the baseline, one point per spp level,
    one standard error as bars."""
    m = race.measurements
    kept = m.kept_pixels()
    shown = [row for row in rows if row.candidate.name != BASELINE and row.ratio][
        :LEADERS_PLOTTED]
    shown.append(next(row for row in rows if row.candidate.name == BASELINE))

    def draw(axes: Any) -> None:
        for row in shown:
            index = race.candidates.index(row.candidate)
            points = []
            for spp in m.levels:
                cell = m.cells.get((index, spp))
                estimate = cell.mse(kept) if cell is not None else None
                if cell is None or estimate is None:
                    continue
                points.append((math.exp(cell.log_cost()[0]), estimate[0],
                               math.sqrt(estimate[1])))
            if points:
                xs, ys, errors = zip(*points, strict=True)
                axes.errorbar(xs, ys, yerr=errors, marker="o", capsize=3,
                              label=row.candidate.name)
        metric = {"rmse_masked": "masked MSE" if kept is not None else "MSE",
                  "rmse": "MSE", "rmse_display": "display MSE"}[m.metric]
        scene = Path(race.candidates[0].job["scene"]).name
        axes.set(xlabel="render time (s, one thread)", ylabel=f"{metric} (variance over seeds)",
                 title=f"mcrt recommend: error vs time, {scene}")
        axes.legend(fontsize=7)

    path.parent.mkdir(parents=True, exist_ok=True)
    draw_figure(draw, path)
    return path


def draw_figure(draw: Callable[[Any], None], target: Path | io.BytesIO) -> None:
    """A log-log figure: `draw` fills its axes; saved as PNG to a file or a buffer."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(figsize=(7, 5))
    draw(axes)
    axes.set(xscale="log", yscale="log")
    axes.grid(True, which="both", alpha=0.3)
    figure.tight_layout()
    figure.savefig(target, dpi=110, format="png")
    plt.close(figure)


def study_config(recommendation: "Recommendation", scene: Path, config_path: Path,
                 levels: list[int], max_depth: int | None, metric: str) -> JsonObject:
    """A study that checks the pick against the baseline at full resolution, against a
    reference, at equal time (docs/config.md)."""
    pick = recommendation.pick
    if pick.candidate.name == BASELINE:   # then check the runner-up, whose gain is unsettled
        pick = next((r for r in recommendation.rows if r.candidate.name != BASELINE), pick)
    baseline = next(r for r in recommendation.rows if r.candidate.name == BASELINE)
    relative = os.path.relpath(scene.resolve(), config_path.resolve().parent)
    base_job: JsonObject = {"scene": relative, "resolution": [256, 256]}
    if max_depth is not None:
        base_job["integrator"] = {"max_depth": max_depth}
    interval = (f"{pick.ratio:.2f}x the baseline's efficiency [{pick.interval[0]:.2f}, "
                f"{pick.interval[1]:.2f}] at {recommendation.options['resolution'][0]}x"
                f"{recommendation.options['resolution'][1]}, {pick.spp} spp"
                if pick.ratio and pick.interval else "not measured")
    return {
        "name": f"recommend-{scene_stem(scene)}",
        "claim": (f"mcrt recommend's pick for {scene.name}, {pick.candidate.name}, has a lower "
                  f"error than the baseline at equal time (the race measured {interval})"),
        "base_job": base_job,
        "axes": {"spp": levels},
        "variants": [{"name": "baseline", **baseline.candidate.snippet()},
                     {"name": "recommended", **pick.candidate.snippet()}],
        "seeds": [0, 1, 2, 3],
        "reference": {"spp": min(1048576, 16 * levels[-1]),
                      "sampler": {"type": "sobol", "randomize": "owen"}, "chunks": 16},
        "cost": {"spp": levels[0], "repeats": 5},
        "metric": metric if metric != "rmse_masked" or recommendation.kept_pixels else "rmse",
        "expectations": [{"type": "equal_time", "algorithm": "variant=recommended", "is": "lower",
                          "than": "variant=baseline",
                          "why": "the race's pick beats the baseline at equal time at full "
                                 "resolution, against a reference"}],
    }


def format_text(r: "Recommendation") -> str:
    pixels = (f"{r.kept_pixels} of {r.pixels} pixels, the emitter mask's"
              if r.kept_pixels is not None else f"all {r.pixels} pixels")
    lines = [f"mcrt recommend {r.scene}: {r.options['resolution'][0]}x"
             f"{r.options['resolution'][1]}, {r.options['spp_range'][0]}-"
             f"{r.options['spp_range'][1]} spp, budget {r.budget_s:g} s, {r.renders} renders; "
             f"error {r.options['metric']} over {pixels}",
             "efficiency 1/(MSE x s) relative to the baseline at the same spp, MSE the variance "
             "over seeds; intervals at the level Holm decided each at (family-wise 95 %)", ""]
    table = [["rank", "candidate", "spp", "seeds", "efficiency", "interval", "vs baseline",
              "race"]]
    for position, row in enumerate(r.rows, start=1):
        table.append([str(position), row.candidate.name, str(row.spp or "-"),
                      str(2 * row.pairs), f"{row.ratio:.2f}x" if row.ratio else "-",
                      f"[{row.interval[0]:.2f}, {row.interval[1]:.2f}]" if row.interval else "-",
                      row.decision, row.race])
    widths = [max(len(line[i]) for line in table) for i in range(len(table[0]))]
    lines += ["  ".join(v.ljust(w) for v, w in zip(line, widths, strict=True)).rstrip()
              for line in table]
    pick = r.pick
    lines.append("")
    if pick.candidate.name == BASELINE:
        lines.append("recommendation: the baseline; no candidate's efficiency is settled above "
                     "it on this scene within the budget")
    elif pick.decision == "better" and pick.interval:
        lines.append(f"recommendation: {pick.candidate.name}, {pick.ratio:.2f}x the baseline's "
                     f"efficiency [{pick.interval[0]:.2f}, {pick.interval[1]:.2f}] at {pick.spp} "
                     f"spp (settled)")
    else:
        lines.append(f"recommendation: {pick.candidate.name}, the leader, but its gain over the "
                     f"baseline is not settled ({pick.ratio or 0:.2f}x); a longer budget may "
                     f"settle it")
    lines.append("job snippet: " + json.dumps(pick.candidate.snippet()))
    lines += [f"no measurable difference: {line}" for line in r.no_difference]
    lines += [f"note: {note}" for note in r.notes]
    lines += [f"failed: {failure}" for failure in r.failures[:5]]
    if r.plot:
        lines.append(f"plot: {r.plot}")
    if r.config:
        lines.append(f"config: {r.config} (mcrt run {r.config} checks the pick against a "
                     f"reference)")
    lines.append(f"time: {r.used_s:.1f} s of the {r.budget_s:g} s budget")
    return "\n".join(lines) + "\n"
