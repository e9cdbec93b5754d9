"""`mcrt recommend SCENE --budget SECONDS`: which sampling settings give the least error per
second on the user's own scene, found by a race within the budget (docs/recommend.md). The
candidates are candidates.py's, their error seed_variance.py's (no reference: the variance over
seeds), the scheduling within the budget race.py's, the printed and written outputs
recommend_output.py's.

The race: every candidate gets a pilot of 2 pairs of renders at the lowest spp; after each pass
the candidates whose efficiency is settled below the leader's are dropped (Holm over the look's
tests at ALPHA / MAX_LOOKS, so that all looks together drop a candidate that is in fact as good
with probability at most ALPHA), and the survivors' pairs double in the next pass. Each spp
level (x4 from the lowest to the highest) gets an equal share of the time left; at its end the
top half goes on to the next level, with the baseline always raced as the reference. After the
first level the combination of each setting's settled winner joins. The last level takes the
rest of the budget. The ranking reports each candidate against the baseline at the highest
level both reached, Holm-corrected over all candidates at family-wise ALPHA."""

import io
import json
import math
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from .candidates import (
    BASELINE,
    SETTINGS,
    Candidate,
    CandidateError,
    combined,
    default_candidates,
    file_candidates,
)
from .canonical import Canonicalizer, JsonObject, renderer_canonicalizer
from .executors import Executor, LocalExecutor
from .intervals import CLAIMED, CONTRARY, DEFAULT_CONFIDENCE, LogRatio, holm_levels
from .job_check import NO_EMITTER
from .paths import find_renderer, renderer_version
from .quoting import short
from .race import BudgetClock, CostModel, JobRequest, run_within_budget, task_maker
from .recommend_output import draw_figure, plot_error_vs_time, scene_stem, study_config
from .scene_bundle import SceneBundle, load_scene_bundle
from .seed_variance import (
    METRICS,
    PILOT_PAIRS,
    Measurements,
    efficiency_ratio,
    log_efficiency,
)
from .worker import MESSAGE_LIMIT, RenderTask, run_render_task

ALPHA = 1.0 - DEFAULT_CONFIDENCE
MAX_LOOKS = 24          # the elimination's looks share ALPHA; later looks drop nothing
SPP_STEP = 4
DEFAULT_RESOLUTION = (32, 32)
DEFAULT_SPP_RANGE = (16, 256)
DEFAULT_WORKERS = 2
# The budget kept for what follows the last render (the analysis, the plot, the config): at
# least a second and 3 % of the budget, and twice what a small figure took to draw just before
# the race, which is what a loaded machine stretches (a quiet one draws it in about 0.2 s).
# At most a quarter of the budget, whatever the load.
RESERVE_SHARE, RESERVE_MIN_S, RESERVE_FIGURES, RESERVE_MAX_SHARE = 0.03, 1.0, 2.0, 0.25


class RecommendError(Exception):
    """Bad input: `where` (an argument or a file) and what is wrong, for one line."""

    def __init__(self, where: str, message: str):
        super().__init__(f"{where}: {message}")
        self.where, self.message = where, message


@dataclass
class Options:
    scene: Path
    budget_s: float
    resolution: tuple[int, int] = DEFAULT_RESOLUTION
    spp_range: tuple[int, int] = DEFAULT_SPP_RANGE
    candidates_file: Path | None = None
    max_depth: int | None = None
    metric: str = "rmse_masked"
    workers: int = DEFAULT_WORKERS
    renderer: str | None = None
    output: Path | None = None          # the plot's folder (default results/recommend/STEM)
    write_config: Path | None = None
    progress: bool = False


def spp_levels(low: int, high: int) -> list[int]:
    levels = [low]
    while levels[-1] * SPP_STEP < high:
        levels.append(levels[-1] * SPP_STEP)
    return levels + ([high] if levels[-1] != high else [])




@dataclass
class Race:
    candidates: list[Candidate]
    measurements: Measurements
    clock: BudgetClock
    dropped: dict[int, str] = field(default_factory=dict)   # candidate -> why it left the race
    looks: int = 0
    next_seed: int = 1
    next_pair: int = 0
    reached: int | None = None   # the highest spp the race rendered pairs at

    def requests(self, racing: list[int], spp: int, target_pairs: int) -> list[JobRequest]:
        """Pairs topping each racing candidate up to `target_pairs`: first each one's pilot,
        candidate by candidate (so that where few jobs fit, as on a heavy scene, the first
        candidates get whole pilots rather than every candidate half of one), then the rest
        interleaved A B C A B C, so that a slow spell of the machine falls on all alike (as
        the cost phase does)."""
        have = {c: self.measurements.pairs(c, spp) for c in racing}
        order = [c for c in racing for _ in range(max(0, PILOT_PAIRS - have[c]))]
        extra = {c: max(0, target_pairs - max(have[c], PILOT_PAIRS)) for c in racing}
        order += [c for round_index in range(max(extra.values(), default=0)) for c in racing
                  if round_index < extra[c]]
        requests = []
        for candidate in order:
            for _ in range(2):
                requests.append(JobRequest(candidate, spp, self.next_seed, self.next_pair))
                self.next_seed += 1
            self.next_pair += 1
        return requests

    def eliminate(self, active: list[int], spp: int) -> list[int]:
        """One look: drop every active candidate settled below the leader's efficiency."""
        kept = self.measurements.kept_pixels()
        measured = [c for c in active if self.measurements.pairs(c, spp) >= PILOT_PAIRS]
        if len(measured) < 2 or self.looks >= MAX_LOOKS:
            return active
        self.looks += 1
        cells = self.measurements.cells
        leader = max(measured, key=lambda c: log_efficiency(cells[(c, spp)], kept))
        tests = [(c, efficiency_ratio(cells[(leader, spp)], cells[(c, spp)], kept))
                 for c in measured if c != leader]
        testable = [(c, t) for c, t in tests if t is not None]
        levels = holm_levels([t.p for _, t in testable], ALPHA / MAX_LOOKS)
        for (candidate, test), level in zip(testable, levels, strict=True):
            if test.side(level, claimed_lower=False) == CLAIMED:
                low, high = test.interval(level)
                self.dropped[candidate] = (
                    f"dropped at {spp} spp: the leader's efficiency is {test.ratio:.2f}x "
                    f"[{low:.2f}, {high:.2f}] its own")
        return [c for c in active if c not in self.dropped]

    def promote(self, active: list[int], spp: int) -> list[int]:
        """The top half (at least 2) goes on; the rest leave, not settled."""
        kept = self.measurements.kept_pixels()
        cells = self.measurements.cells
        ranked = sorted(active, key=lambda c: -log_efficiency(cells[(c, spp)], kept)
                        if (c, spp) in cells else math.inf)
        keep = ranked[:max(2, math.ceil(len(ranked) / 2))]
        for candidate in ranked[len(keep):]:
            if candidate != 0:   # the baseline is raced on as every efficiency's reference
                self.dropped[candidate] = (f"not promoted at {spp} spp: below the top half by "
                                           f"its estimate")
        return keep


def _progress(options: Options, text: str) -> None:
    if options.progress:
        print(f"mcrt recommend: {text}", file=sys.stderr)


def run_race(race: Race, executor: Executor, make_task: Callable[[JobRequest, float], RenderTask],
             options: Options, canonicalize: Canonicalizer) -> None:
    measurements, clock, costs = race.measurements, race.clock, CostModel()
    levels = measurements.levels
    active = list(range(len(race.candidates)))
    for index, spp in enumerate(levels):
        last = index == len(levels) - 1
        level_began = clock.now()
        share = (clock.work_s - level_began) / (len(levels) - index)
        target = PILOT_PAIRS
        while True:
            racing = sorted(set(active) | {0})
            requests = race.requests(racing, spp, target)
            # A level's passes end with its share, except the pilot's and the last level's.
            until = None if last or target == PILOT_PAIRS else level_began + share
            finished = run_within_budget(requests, clock, executor, make_task, costs,
                                         until_s=until)
            for request, outcome in finished:
                measurements.add(request, outcome, race.candidates[request.candidate].name)
            if any(measurements.pairs(c, spp) >= PILOT_PAIRS for c in racing):
                race.reached = spp
            _progress(options, f"{spp} spp: {len(active)} racing, {clock.now():.1f} s")
            if clock.stopped_at is not None:
                return
            active = race.eliminate(active, spp)
            if index == 0 and len(levels) == 1 and target == PILOT_PAIRS:
                active = _add_combination(race, active, spp, canonicalize)
            if not last and (len(active) <= 1 or clock.now() >= level_began + share
                             or until is not None and len(requests) > len(finished)):
                break
            target *= 2
        if index == 0:
            active = _add_combination(race, active, spp, canonicalize)
        active = race.promote(active, spp)


def _add_combination(race: Race, active: list[int], spp: int, canonicalize: Canonicalizer
                     ) -> list[int]:
    """Each setting's best candidate that is settled above the baseline (Holm at ALPHA over
    this level's tests), applied together: the one candidate that tests an interaction."""
    kept = race.measurements.kept_pixels()
    cells = race.measurements.cells
    base = cells.get((0, spp))
    tests = [(c, efficiency_ratio(cells[(c, spp)], base, kept))
             for c in range(1, len(race.candidates))
             if base is not None and race.candidates[c].setting and (c, spp) in cells]
    testable = [(c, t) for c, t in tests if t is not None]
    levels = holm_levels([t.p for _, t in testable], ALPHA)
    winners: dict[str, Candidate] = {}
    best: dict[str, float] = {}
    for (candidate, test), level in zip(testable, levels, strict=True):
        setting = race.candidates[candidate].setting
        if setting and test.side(level, claimed_lower=False) == CLAIMED and \
                test.estimate > best.get(setting, -math.inf):
            winners[setting], best[setting] = race.candidates[candidate], test.estimate
    combination = combined(race.candidates, winners, canonicalize)
    if combination is None:
        return active
    race.candidates.append(combination)
    return active + [len(race.candidates) - 1]


# ---- the ranking ----------------------------------------------------------------------------

@dataclass
class Row:
    candidate: Candidate
    spp: int | None             # the level its interval is at (None: never measured)
    pairs: int
    mse: float | None
    render_s: float | None      # geometric mean over its renders at that level
    ratio: float | None         # efficiency / the baseline's, same level
    interval: tuple[float, float] | None   # at the level Holm decided it at
    decision: str               # "better", "worse", "not settled", "baseline", "not measured"
    race: str                   # how far it got

    def as_json(self) -> JsonObject:
        return {"candidate": self.candidate.name, "setting": self.candidate.setting,
                "spp": self.spp, "pairs": self.pairs, "mse": self.mse,
                "render_s": self.render_s, "efficiency_ratio": self.ratio,
                "interval": list(self.interval) if self.interval else None,
                "decision": self.decision, "race": self.race,
                "snippet": self.candidate.snippet()}


@dataclass
class Recommendation:
    scene: str
    options: JsonObject
    rows: list[Row]
    pick: Row
    no_difference: list[str]            # settings with no measurable difference, as lines
    budget_s: float
    used_s: float                       # by the race's clock, the end of the output included
    renders: int
    kept_pixels: int | None             # None: the whole image
    pixels: int
    failures: list[str]
    plot: Path | None = None
    config: Path | None = None
    notes: list[str] = field(default_factory=list)
    starts: list[tuple[float, float]] = field(default_factory=list)
    work_s: float = 0.0

    def as_json(self) -> JsonObject:
        return {"scene": self.scene, "options": self.options, "budget_s": self.budget_s,
                "used_s": self.used_s, "work_deadline_s": self.work_s, "renders": self.renders,
                "kept_pixels": self.kept_pixels, "pixels": self.pixels,
                "rows": [row.as_json() for row in self.rows], "pick": self.pick.as_json(),
                "no_measurable_difference": self.no_difference, "failures": self.failures,
                "notes": self.notes, "plot": str(self.plot) if self.plot else None,
                "config": str(self.config) if self.config else None,
                "starts": [list(s) for s in self.starts]}


def _final_level(measurements: Measurements, candidate: int) -> int | None:
    for spp in reversed(measurements.levels):
        if measurements.pairs(candidate, spp) >= PILOT_PAIRS and \
                measurements.pairs(0, spp) >= PILOT_PAIRS:
            return spp
    return None


def rank(race: Race) -> list[Row]:
    m = race.measurements
    kept = m.kept_pixels()
    rows: list[Row] = []
    tests: list[tuple[int, int, LogRatio]] = []
    for index, candidate in enumerate(race.candidates):
        spp = _final_level(m, index)
        if spp is None:
            rows.append(Row(candidate, None, m.pairs(index, m.levels[0]), None, None, None,
                            None, "not measured", "its pilot did not finish within the budget"))
            continue
        cell = m.cells[(index, spp)]
        estimate = cell.mse(kept)
        mse = estimate[0] if estimate else None
        how = f"raced to {spp} spp, every ratio's reference" if index == 0 else \
            race.dropped.get(index, f"raced to {spp} spp")
        row = Row(candidate, spp, len(cell.pair_maps), mse, math.exp(cell.log_cost()[0]),
                  1.0 if index == 0 else None, None, "baseline" if index == 0 else
                  "not settled", how)
        if index:
            test = efficiency_ratio(cell, m.cells[(0, spp)], kept)
            if test is not None:
                row.ratio = test.ratio
                tests.append((len(rows), index, test))
            else:
                row.decision = "not measured"
                row.race += "; no variance between its seeds"
        rows.append(row)
    levels = holm_levels([t.p for _, _, t in tests], ALPHA)
    for (position, _, test), level in zip(tests, levels, strict=True):
        side = test.side(level, claimed_lower=False)
        rows[position].interval = test.interval(level)
        rows[position].decision = {CLAIMED: "better", CONTRARY: "worse"}.get(side,
                                                                              "not settled")
    return sorted(rows, key=lambda r: (-(r.spp or 0), -(math.log(r.ratio) if r.ratio else
                                                         -math.inf)))


def no_difference_lines(rows: list[Row]) -> list[str]:
    """Per setting: every value measured and none settled apart from the baseline."""
    lines = []
    for setting in SETTINGS:
        mine = [row for row in rows if row.candidate.setting == setting]
        if mine and all(row.decision == "not settled" for row in mine):
            best = max((row for row in mine if row.ratio and row.interval),
                       key=lambda row: row.ratio or 0.0, default=None)
            shown = f"; best {best.candidate.name} {best.ratio:.2f}x [{best.interval[0]:.2f}, " \
                f"{best.interval[1]:.2f}] at {best.spp} spp" if best and best.ratio and \
                best.interval else ""
            lines.append(f"{setting}: {len(mine)} value(s), none settled apart from the "
                         f"baseline{shown}")
    return lines


# ---- the library call -----------------------------------------------------------------------

def _check_options(options: Options) -> None:
    if not (math.isfinite(options.budget_s) and options.budget_s > 0):
        raise RecommendError("--budget", f"expected seconds > 0, got {options.budget_s:g}")
    width, height = options.resolution
    if not (1 <= width <= 16384 and 1 <= height <= 16384):
        raise RecommendError("--resolution", f"expected W H in 1..16384, got {width} {height}")
    low, high = options.spp_range
    if not (1 <= low <= high <= 1048576):
        raise RecommendError("--spp-range", f"expected A B with 1 <= A <= B <= 1048576, got "
                                            f"{low} {high}")
    if options.metric not in METRICS:
        raise RecommendError("--metric", f"expected one of {', '.join(METRICS)}, got "
                                         f"{options.metric!r}")
    if options.workers < 1:
        raise RecommendError("--jobs", f"expected an integer >= 1, got {options.workers}")


def _probe_scene(options: Options, base_job: JsonObject, renderer: str
                 ) -> tuple[SceneBundle, list[str]]:
    """A 1x1 render of the baseline: the renderer judges the scene and the job; returns the
    scene's bundle and the renderer's warnings. A scene without an emitter is refused: its
    images are black, there is nothing to race."""
    try:
        bundle = load_scene_bundle(options.scene)
    except ValueError as error:
        raise RecommendError("SCENE", str(error)) from error
    probe = {k: v for k, v in base_job.items() if k != "scene"}
    probe.update(resolution=[1, 1], spp=1)
    outcome = run_render_task(RenderTask(0, probe, bundle, None, renderer, 60))
    result = outcome.result or {}
    if outcome.exit_code != 0:
        where = str(result.get("where") or "")
        message = short(str(result.get("message") or outcome.failure_message()), MESSAGE_LIMIT)
        message = message.removeprefix(f"{where}: ") if where else message
        argument = "--max-depth" if where.startswith("integrator.max_depth") else \
            f"{options.scene}"
        raise RecommendError(argument, message)
    warnings = [str(w) for w in result.get("warnings") or []]
    if any(w.startswith(NO_EMITTER) for w in warnings):
        raise RecommendError(f"{options.scene}", "the scene has no emitter, so every image is "
                             "black and there is no error to compare; add an emissive material"
                             + (f" (the renderer also says: {'; '.join(warnings[:-1])})"
                                if len(warnings) > 1 else ""))
    return bundle, warnings


def recommend(options: Options, executor: Executor | None = None, began: float | None = None
              ) -> Recommendation:
    """Races the candidates on the scene within options.budget_s seconds from `began` (a
    time.monotonic() value; default now: the command passes its process's start) and ranks
    them. Raises RecommendError on bad input, before any race; RuntimeError when not even
    the baseline's and one other candidate's pilots fit in the budget."""
    began = time.monotonic() if began is None else began
    _check_options(options)

    try:
        renderer = str(find_renderer(options.renderer))
    except FileNotFoundError as error:
        raise RecommendError("--renderer", str(error)) from error
    version = renderer_version(Path(renderer))
    base_job: JsonObject = {"scene": str(Path(options.scene).resolve())}
    if options.max_depth is not None:
        base_job["integrator"] = {"max_depth": options.max_depth}
    bundle, warnings = _probe_scene(options, base_job, renderer)
    for warning in warnings:
        print(f"warning: {options.scene}: {warning}", file=sys.stderr)
    canonicalize = renderer_canonicalizer(renderer)
    try:
        candidates = (file_candidates(options.candidates_file, base_job, canonicalize)
                      if options.candidates_file else default_candidates(base_job, canonicalize))
    except CandidateError as error:
        raise RecommendError("--candidates", str(error)) from error
    for _ in range(2):   # the first also imports matplotlib and loads its fonts
        drawn = time.monotonic()
        draw_figure(lambda axes: axes.errorbar([1, 2], [1, 2], yerr=[0.1, 0.1]), io.BytesIO())
    reserve = min(RESERVE_MAX_SHARE * options.budget_s,
                  max(RESERVE_MIN_S, RESERVE_SHARE * options.budget_s,
                      RESERVE_FIGURES * (time.monotonic() - drawn)))
    clock = BudgetClock(options.budget_s, options.budget_s - reserve,
                        options.budget_s - reserve / 2, began=began)
    levels = spp_levels(*options.spp_range)
    race_began = clock.now()
    _progress(options, f"{len(candidates)} candidates; the race begins at {race_began:.1f} s, "
                       f"its last job ends by {clock.work_s:.1f} s")
    race = Race(candidates, Measurements(options.metric, levels), clock)
    own_executor = executor is None
    executor = executor or LocalExecutor(options.workers)
    # By index into the race's list, which the combination may extend.
    make_task = task_maker(lambda index: race.candidates[index].job, bundle, renderer,
                           list(options.resolution), version)
    try:
        run_race(race, executor, make_task, options, canonicalize)
    finally:
        if own_executor:
            executor.close()
    rows = rank(race)
    measured = [row for row in rows
                if row.ratio is not None and row.candidate.name != BASELINE]
    if not measured:
        failures = [f for f in race.measurements.failures if "timed out" not in f]
        raise RuntimeError(
            "no candidate was measured within the budget: " + (failures[0] if failures else
            f"the race began {race_began:.1f} s into the {options.budget_s:g} s (starting, "
            f"checking the scene and the candidates) and the pilots of the baseline and one "
            f"other candidate did not finish by its end; raise --budget or lower "
            f"--resolution or --spp-range"))
    kept = race.measurements.kept_pixels()
    width, height = options.resolution
    result = Recommendation(
        str(options.scene), {"resolution": list(options.resolution),
                             "spp_range": list(options.spp_range), "metric": options.metric,
                             "max_depth": options.max_depth, "workers": options.workers},
        rows, rows[0], no_difference_lines(rows), options.budget_s, 0.0,
        race.measurements.renders, int(kept.sum()) if kept is not None else None,
        width * height, race.measurements.failures, starts=list(clock.starts),
        work_s=clock.work_s)
    if options.metric == "rmse_masked" and kept is None:
        result.notes.append("every pixel sees an emitter (or none was recorded): the error is "
                            "over the whole image")
    if race.reached is not None and race.reached < levels[-1]:
        result.notes.append(f"the budget reached {race.reached} spp of the {levels[-1]} asked "
                            f"for")
    folder = options.output or Path("results") / "recommend" / scene_stem(options.scene)
    result.plot = plot_error_vs_time(race, rows, Path(folder) / "error-vs-time.png")
    if options.write_config:
        config = study_config(result, Path(options.scene), Path(options.write_config), levels,
                              options.max_depth, options.metric)
        Path(options.write_config).write_text(json.dumps(config, indent=2) + "\n")
        result.config = Path(options.write_config)
    result.used_s = clock.now()
    return result
