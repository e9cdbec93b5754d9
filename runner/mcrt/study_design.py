"""A study's design as the store keeps it (docs/studies.md, "Pre-registration", "Seeds sized to
settle", "References sized by what they must resolve"): the expectations and method registered
at its first render and every later change; the looks at its seeds and the seeds each cell has
been given; the spp its pilot chose for each reference. This module reads and records; the
run that decides looks and sizes is settling.py. Reports read `study_design` and print its
lines."""

import hashlib
import json
import math
import time
from dataclasses import dataclass, field

from .canonical import Json, JsonObject, canonical_json, digest
from .config import seed_looks
from .intervals import DEFAULT_CONFIDENCE
from .store import Store
from .verdict import METHOD

# Config keys that decide no job and no grade: editing them keeps the looks and sizes.
UNDECIDING_KEYS = ("name", "claim", "reading")

# A cell of a study, as the looks grow it: (scene file stem, algorithm label, spp).
CellKey = tuple[str, str, int]


# ---- pre-registration ----------------------------------------------------------------------

def registration(config: JsonObject) -> JsonObject:
    """What a study commits to before its results: its expectations, confidence, seeds and
    the grader's method version. An omitted confidence is the default's."""
    return {"expectations": config.get("expectations") or [],
            "confidence": config.get("confidence", DEFAULT_CONFIDENCE),
            "seeds": config.get("seeds"), "method": METHOD}


def registration_digest(config: JsonObject) -> str:
    """SHA-256 of the registration's canonical JSON."""
    return hashlib.sha256(canonical_json(registration(config)).encode()).hexdigest()


def register(store: Store, study: str, config: JsonObject) -> bool:
    """Records the config's registration when it is not the study's latest (its first render,
    or a changed config); `mcrt run` calls it before rendering anything."""
    return store.register(study, registration_digest(config),
                          canonical_json(registration(config)))


def _when(unix_time: float) -> str:
    return time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime(unix_time))


def _short(value: Json) -> str:
    return canonical_json(value)


def registration_changes(old: JsonObject, new: JsonObject) -> list[str]:
    """What differs between two registrations, one line per key (per expectation)."""
    lines = []
    before, after = old.get("expectations") or [], new.get("expectations") or []
    for index in range(max(len(before), len(after))):
        was = before[index] if index < len(before) else None
        now = after[index] if index < len(after) else None
        if was != now:
            lines.append(f"expectations[{index}]: was {_short(was) if was else '(none)'}, "
                         f"now {_short(now) if now else '(removed)'}")
    for key in ("confidence", "seeds", "method"):
        if old.get(key) != new.get(key):
            lines.append(f"{key}: was {_short(old.get(key))}, now {_short(new.get(key))}")
    return lines


@dataclass
class Change:
    recorded_at: float
    results_before: int
    lines: list[str]


@dataclass
class Preregistration:
    """The first registration and what changed since, up to the current config."""
    registered_at: float | None      # None: no registration recorded (a store before them)
    results_before: int              # the study's finished jobs when it was first recorded
    changes: list[Change] = field(default_factory=list)

    @property
    def changed_after_results(self) -> bool:
        return any(change.results_before > 0 for change in self.changes)

    def headline(self) -> str:
        if self.registered_at is None:
            return ("Expectations: no registration recorded (rendered before the store kept "
                    "them); nothing shows whether they changed after the results")
        when = _when(self.registered_at)
        if self.results_before > 0:
            return (f"Expectations recorded on {when}, when {self.results_before} results "
                    f"already existed (the store predates pre-registration): not a "
                    f"pre-registration" + (f"; changed {len(self.changes)} time(s) since"
                                           if self.changes else "; unchanged since"))
        if not self.changes:
            return f"Expectations unchanged since the first render ({when})"
        after = sum(change.results_before > 0 for change in self.changes)
        return (f"Expectations changed since the first render ({when}): {len(self.changes)} "
                f"time(s), {after} of them after results existed")

    def lines(self) -> list[str]:
        """The headline, then each change with what it changed."""
        out = [self.headline() + "."]
        for change in self.changes:
            state = (f"with {change.results_before} results recorded" if change.results_before
                     else "before any result")
            out += [f"changed on {_when(change.recorded_at)} ({state}): {line}"
                    for line in change.lines]
        return out

    def as_json(self) -> JsonObject:
        return {"registered_at": self.registered_at, "results_before": self.results_before,
                "unchanged": not self.changes, "changed_after_results": self.changed_after_results,
                "changes": [{"recorded_at": c.recorded_at, "results_before": c.results_before,
                             "changes": c.lines} for c in self.changes],
                "text": self.lines()}


def preregistration(store: Store, study: str) -> Preregistration:
    rows = store.registrations(study)
    if not rows:
        return Preregistration(None, 0)
    first = rows[0]
    changes = []
    for previous, row in zip(rows, rows[1:], strict=False):
        changes.append(Change(row["recorded_at"], row["results_before"], registration_changes(
            json.loads(previous["registration_json"]), json.loads(row["registration_json"]))))
    return Preregistration(first["recorded_at"], first["results_before"], changes)


# ---- what looks and sizes were decided for --------------------------------------------------

def design_key(config: JsonObject, renderer_version: str) -> str:
    """The digest the looks and reference sizes are recorded under: the config but its
    undeciding keys, and the renderer (other images are other results)."""
    return digest({"config": {k: v for k, v in config.items() if k not in UNDECIDING_KEYS},
                   "renderer_version": renderer_version})


def looks_of(config: JsonObject) -> list[int]:
    """The seed counts of the study's looks (config.seed_looks); one look for a list."""
    return seed_looks(config.get("seeds"))


@dataclass
class LookState:
    """The looks taken so far and the seeds each grown cell has from them on."""
    looks: list[int]                               # seeds at each look, fixed by the config
    taken: list[JsonObject]                        # per look taken: seeds, undecided, added
    seed_counts: dict[CellKey, int] = field(default_factory=dict)   # grown cells only

    @property
    def finished(self) -> bool:
        """The last look added no seeds (all decided, nothing left to add, or the maximum)."""
        return bool(self.taken) and self.taken[-1]["added"] == 0

    @property
    def next_look(self) -> int:
        return len(self.taken)


def look_state(store: Store | None, study: str, config: JsonObject, design: str) -> LookState:
    looks = looks_of(config)
    if store is None:
        return LookState(looks, [])
    taken = [dict(row) for row in store.seed_looks(study, design)]
    counts: dict[CellKey, int] = {}
    for row in store.seed_look_cells(study, design):
        key = (row["scene"], row["algorithm"], row["spp"])
        counts[key] = max(counts.get(key, 0), row["seeds"])
    return LookState(looks, taken, counts)


def look_lines(state: LookState, alpha: float) -> list[str]:
    """The looks for a report: their seed counts and error split, which were taken, and how
    many cells have more than the first look's seeds."""
    if len(state.looks) < 2:
        return []
    lines = [f"Seeds: looks at {', '.join(map(str, state.looks))} seeds, fixed in advance; "
             f"each graded at family-wise error {alpha:.3g} (the confidence's error split "
             f"over {len(state.looks)} looks, Bonferroni)."]
    for row in state.taken:
        lines.append(f"look {row['look'] + 1} ({row['seeds']} seeds): {row['undecided']} "
                     f"expectation(s) undecided, {row['added']} cell(s) given more seeds"
                     + (" (the maximum)" if row["look"] == len(state.looks) - 1 else ""))
    if not state.taken:
        lines.append("no look taken yet")
    elif state.finished:
        lines.append("the looks are finished")
    return lines


# ---- reference sizes -----------------------------------------------------------------------

@dataclass
class ReferenceSize:
    smallest: str              # identity of the reference at reference.spp.min
    spp: int
    chunks: int
    noise: float | None        # the smallest reference's own variance on the ranking metric
    smallest_mse: float | None  # the smallest MSE of a pilot render against it
    predicted_spp: float | None
    capped: bool

    def line(self, fraction: float, metric: str) -> str:
        if self.noise is None or self.smallest_mse is None:
            basis = "no pilot error to size it by"
        else:
            predicted = ("any spp (the pilot's error is its noise)"
                         if self.predicted_spp is None or not math.isfinite(self.predicted_spp)
                         else f"{self.predicted_spp:.0f} spp")
            basis = (f"its noise on {metric} at the smallest size {self.noise:.3g} against the "
                     f"pilot's smallest MSE {self.smallest_mse:.3g}: {fraction:.0%} needs "
                     f"{predicted}")
        return (f"reference {self.smallest[:12]}: {self.spp} spp in {self.chunks} chunks "
                f"({basis})" + ("; capped at reference.spp.max, not enough" if self.capped
                                else ""))


def reference_sizes(store: Store | None, study: str, design: str) -> dict[str, ReferenceSize]:
    if store is None:
        return {}
    return {row["smallest"]: ReferenceSize(row["smallest"], row["spp"], row["chunks"],
                                           row["noise"], row["smallest_mse"],
                                           row["predicted_spp"], bool(row["capped"]))
            for row in store.reference_sizes(study, design)}


# ---- the whole design, for reports ---------------------------------------------------------

@dataclass
class StudyDesign:
    preregistration: Preregistration
    looks: list[str]          # look_lines
    references: list[str]     # ReferenceSize.line per sized reference

    def lines(self) -> list[str]:
        return self.preregistration.lines() + self.looks + self.references

    def as_json(self) -> JsonObject:
        return {"preregistration": self.preregistration.as_json(), "looks": self.looks,
                "references": self.references}


def study_design(store: Store, study: str, config: JsonObject, alpha: float) -> StudyDesign:
    """What a report says of the study's design, read from the store."""
    from .measurements import REFERENCE_NOISE_FRACTION, ranking_metric

    versions = store.study_renderer_versions(study)
    design = design_key(config, versions[0]) if len(versions) == 1 else ""
    fraction = (config.get("reference") or {}).get("max_noise_fraction",
                                                   REFERENCE_NOISE_FRACTION)
    sizes = reference_sizes(store, study, design)
    return StudyDesign(preregistration(store, study),
                       look_lines(look_state(store, study, config, design), alpha),
                       [size.line(fraction, ranking_metric(config)) for size in sizes.values()])
