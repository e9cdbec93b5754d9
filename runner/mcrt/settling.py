"""Running a study until its design is settled (docs/studies.md, "Seeds sized to settle" and
"References sized by what they must resolve"). Two decisions the config leaves to its results,
each recorded in the store (study_design.py) before anything is rendered for it, so a rerun,
`mcrt plan`, `mcrt report` and a resume after Ctrl-C see the same jobs:

- A reference whose `spp` is a range is sized first, since every job's identity holds its
  reference's: the smallest reference is rendered, then a pilot (one seed of each algorithm
  at the study's top spp, measured against it; stored as jobs, not linked to the study), and
  the reference is planned at the smallest power-of-two multiple of its spp whose noise on
  the ranking metric, falling as 1/spp, is predicted below `max_noise_fraction` of the
  smallest MSE, capped at the range's max.
- Seeds given as a range are added in looks fixed by the config (config.seed_looks): after each
  look the study's report is built, and every cell an undecided expectation rests on gets the
  next look's seeds, until every expectation is decided or the maximum is reached. The grader
  splits its error rate evenly over the looks (verdict.family_alpha), which keeps the stated
  rate whichever look the study stops at.
"""

import math
import sys
from dataclasses import dataclass

from .config import Study
from .measurements import (
    REFERENCE_NOISE_FRACTION,
    Reference,
    SeedResult,
    noise_fractions,
    ranking_metric,
    scene_label,
)
from .report import Report, build_report
from .store import Store
from .study_design import (
    CellKey,
    design_key,
    look_lines,
    look_state,
    looks_of,
    reference_sizes,
)
from .study_run import Design, PlannedStudy, StudyRunner, replan, write_plan
from .verdict import HOLDS, NOT, NOT_SETTLED, PART, Outcome, family_alpha

PILOT_METRICS = ("rmse", "rmse_masked", "rmse_display", "rel_mse", "mae")


def current_design(store: Store | None, plan: PlannedStudy) -> Design:
    """The reference sizes and grown cells the store holds for this plan's design."""
    if store is None or not isinstance(plan.study, Study):
        return Design()
    key = design_key(plan.study.raw, plan.renderer_version)
    sizes = reference_sizes(store, plan.study.name, key)
    state = look_state(store, plan.study.name, plan.study.raw, key)
    return Design({smallest: size.spp for smallest, size in sizes.items()},
                  dict(state.seed_counts))


def run_study(store: Store, runner: StudyRunner, plan: PlannedStudy) -> PlannedStudy:
    """Sizes the references (once), renders the plan, then takes the looks at its seeds;
    returns the plan as last rendered."""
    if _unsized(store, plan):
        size_references(store, runner, plan)
        plan = replan(plan, current_design(store, plan))
        write_plan(store, plan)
    runner.run(plan)
    return settle_seeds(store, runner, plan)


# ---- references ----------------------------------------------------------------------------

def _unsized(store: Store, plan: PlannedStudy) -> list[str]:
    """The smallest references of the plan that no pilot has sized yet."""
    if not (isinstance(plan.study, Study) and plan.study.reference.spp_range):
        return []
    sized = reference_sizes(store, plan.study.name,
                            design_key(plan.study.raw, plan.renderer_version))
    return sorted(set(plan.smallest.values()) - set(sized))


def _pilot_plan(plan: PlannedStudy, references: list[str]) -> PlannedStudy:
    """One seed (the first) of each algorithm at its top spp, against each smallest
    reference of `references`."""
    base = replan(plan, Design())
    jobs = []
    for identity in references:
        mine = [job for job in base.jobs if job[2] is not None and job[2].identity == identity]
        top = max(planned.spp for planned, _, _ in mine)
        first_seed = min(planned.seed for planned, _, _ in mine)
        jobs += [job for job in mine if job[0].spp == top and job[0].seed == first_seed]
    return PlannedStudy(plan.study, plan.renderer_version, jobs,
                        {identity: base.references[identity] for identity in references})


@dataclass
class Sizing:
    spp: int
    noise: float | None
    smallest_mse: float | None
    predicted_spp: float | None
    capped: bool


def size_for(noise: float, mse: float, spp_range: tuple[int, int], fraction: float) -> Sizing:
    """The smallest power-of-two multiple of the min spp whose predicted noise (noise x min /
    spp: a mean of spp samples) is at most `fraction` of the error it must resolve, the
    measured MSE less the reference's share of it; the max when none in range is enough."""
    low, high = spp_range
    resolved = mse - noise
    predicted = low * noise / (fraction * resolved) if resolved > 0 else math.inf
    needed = predicted * (1 - 1e-9)   # a prediction of exactly a power of two is met by it
    spp = low
    while spp < needed and spp * 2 <= high:
        spp *= 2
    return Sizing(spp, noise, mse, predicted, spp < needed)


def size_references(store: Store, runner: StudyRunner, plan: PlannedStudy) -> None:
    """Renders the smallest references and the pilot, then records each reference's size."""
    study = plan.study
    assert isinstance(study, Study) and study.reference.spp_range is not None
    pending = _unsized(store, plan)
    pilot = _pilot_plan(plan, pending)
    write_plan(store, pilot, link=False)
    runner.run(pilot)
    metric = ranking_metric(study.raw)
    fraction = (study.raw.get("reference") or {}).get("max_noise_fraction",
                                                      REFERENCE_NOISE_FRACTION)
    rows = {row["job_id"]: row for row in store.job_results(list(pilot.job_ids.values()))}
    key = design_key(study.raw, plan.renderer_version)
    for identity in pending:
        stored = store.reference(pilot.reference_ids[identity])
        if stored["checksum"] is None:
            print(f"mcrt: reference {identity[:12]}: its smallest form did not render; not "
                  f"sized, its jobs use reference.spp.min", file=sys.stderr)
            continue
        reference = Reference(stored["path"], stored["noise_variance"] or 0.0, 1, math.nan,
                              stored["noise_variance_masked"])
        results = [SeedResult(planned.algorithm, {}, planned.spp, planned.seed,
                              {name: row[name] for name in PILOT_METRICS
                               if row[name] is not None}, row["render_s"] or 0.0,
                              reference=reference)
                   for planned, job_identity, job_reference in pilot.jobs
                   if job_reference is not None and job_reference.identity == identity
                   and (row := rows.get(pilot.job_ids[job_identity])) is not None]
        if not results:
            print(f"mcrt: reference {identity[:12]}: no pilot render finished; not sized, its "
                  f"jobs use reference.spp.min", file=sys.stderr)
            continue
        found = noise_fractions(results, metric).get(reference)
        low = study.reference.spp_range[0]
        sizing = (size_for(*found, study.reference.spp_range, fraction) if found
                  else Sizing(low, None, None, None, False))
        chunks = study.reference.chunks * sizing.spp // study.reference.spp
        store.record_reference_size(study.name, key, identity, sizing.spp, chunks, sizing.noise,
                                    sizing.smallest_mse, sizing.predicted_spp, sizing.capped)
        if sizing.capped:
            print(f"mcrt: warning: reference {identity[:12]}: {sizing.spp} spp "
                  f"(reference.spp.max) leaves its noise on {metric} predicted above "
                  f"{fraction:.0%} of the smallest MSE ({sizing.smallest_mse:.3g}); it "
                  f"needs about {sizing.predicted_spp:.3g} spp", file=sys.stderr)


# ---- seeds ---------------------------------------------------------------------------------

UNDECIDED_GRADES = (NOT_SETTLED, PART)


def undecided_cells(report: Report, scene: str) -> tuple[set[CellKey], int]:
    """The (scene, algorithm, spp) cells of the outcomes not settled or holding only in part,
    and how many such outcomes. A suite's outcomes are read scene by scene (its whole-study
    labels are scene-qualified); `scene` is a single-scene study's."""
    pairs = ([(name, outcome) for name, sub in report.scenes.items() for outcome in sub.outcomes]
             if report.scenes else [(scene, outcome) for outcome in report.outcomes])
    undecided = [(name, outcome) for name, outcome in pairs if outcome.grade in UNDECIDED_GRADES]
    return ({(name, algorithm, spp) for name, outcome in undecided
             for algorithm, spp in outcome.undecided_cells}, len(undecided))


def settle_seeds(store: Store, runner: StudyRunner, plan: PlannedStudy) -> PlannedStudy:
    """Takes the looks that are due: each needs every job of the plan done (a failed job waits
    for --retry), records its decision, then renders the seeds it added."""
    study = plan.study
    if not isinstance(study, Study) or len(looks_of(study.raw)) < 2 or not plan.jobs:
        return plan
    key = design_key(study.raw, plan.renderer_version)
    while True:
        state = look_state(store, study.name, study.raw, key)
        counts = store.study_status_counts(study.name)
        if state.finished or state.next_look >= len(state.looks) or set(counts) != {"done"}:
            return plan
        look = state.next_look
        cells, undecided = undecided_cells(build_report(store, study.name),
                                           scene_label(plan.jobs[0][0].job))
        grow: list[tuple[str, str, int, int]] = []
        if look + 1 < len(state.looks):
            seeds = state.looks[look + 1]
            grow = [(*cell, seeds) for cell in sorted(cells)
                    if state.seed_counts.get(cell, state.looks[0]) < seeds]
        store.record_look(study.name, key, look, state.looks[look], undecided, grow)
        if not grow:
            return plan
        print(f"mcrt: look {look + 1} of {len(state.looks)}: {undecided} expectation(s) "
              f"undecided; {len(grow)} cell(s) get {grow[0][3]} seeds", file=sys.stderr)
        plan = replan(plan, current_design(store, plan))
        write_plan(store, plan)
        runner.run(plan)


# ---- what `mcrt plan` says -----------------------------------------------------------------

def _outcome_line(outcome: Outcome, looks: list[int]) -> str:
    head = f"  [{outcome.index}] {outcome.why or outcome.kind}: {outcome.grade} ({outcome.seeds})"
    if outcome.grade in (HOLDS, NOT):
        return head
    needed = outcome.seeds_needed
    if not math.isfinite(needed):
        return f"{head}; the seeds it needs cannot be predicted from these results"
    has = max((int(interval["seeds"]) for interval in outcome.intervals), default=0)
    if needed <= has:
        # The prediction's normal quantiles are narrower than the t interval at few seeds.
        return f"{head}; needs more than its {has} seeds, how many these cannot predict"
    look = next((count for count in looks if count >= needed), None)
    where = (f"more than the {looks[0]} listed" if len(looks) == 1 and look is None
             else f"the look at {look}" if look is not None
             else f"more than the maximum, {looks[-1]}")
    return f"{head}; predicted to need {needed:.0f} seeds ({where})"


def plan_lines(store: Store | None, plan: PlannedStudy) -> list[str]:
    """The design part of `mcrt plan`: each reference's size, the looks, and per expectation
    the seeds it is predicted to need."""
    study = plan.study
    if not isinstance(study, Study):
        return []
    key = design_key(study.raw, plan.renderer_version)
    lines = []
    if study.reference.spp_range:
        low, high = study.reference.spp_range
        sizes = reference_sizes(store, study.name, key)
        metric = ranking_metric(study.raw)
        fraction = (study.raw.get("reference") or {}).get("max_noise_fraction",
                                                          REFERENCE_NOISE_FRACTION)
        for smallest in sorted(set(plan.smallest.values())):
            size = sizes.get(smallest)
            lines.append(size.line(fraction, metric) if size else (
                f"reference {smallest[:12]}: {low}..{high} spp, sized by a pilot at the first "
                f"run (the smallest reference, then one seed of each algorithm at the top "
                f"spp): unknown until then"))
    looks = looks_of(study.raw)
    state = look_state(store, study.name, study.raw, key)
    lines += look_lines(state, family_alpha(study.raw)) or [
        f"Seeds: one look, at the {looks[0]} seeds listed (a range of seeds would add more "
        f"where an expectation is undecided)"]
    expectations = study.raw.get("expectations") or []
    report = None
    if store is not None and store.study_id(study.name) is not None and \
            design_key(store.study_config(study.name), plan.renderer_version) == key:
        report = build_report(store, study.name)
    if report is None or not report.outcomes:
        lines += [f"  [{index}] {e.get('why') or e.get('type')}: unknown until the first look"
                  for index, e in enumerate(expectations)]
        return lines
    lines += [_outcome_line(outcome, looks) for outcome in report.outcomes]
    return lines
