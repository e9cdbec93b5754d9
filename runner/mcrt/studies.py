"""The studies a database holds: each one's measurements whatever its kind, and its state (jobs
done of total, failed, its verdict on what is done so far) for `mcrt studies`."""

from dataclasses import dataclass
from pathlib import Path

from .canonical import JsonObject
from .config import INTEGRATE_KIND, IntegrationStudy, parse_integration_study
from .integrate_study import integration_measurements
from .measurements import Measurements, study_measurements
from .report import build_report, judged
from .store import Store
from .verdict import family_alpha


def measurements_of(store: Store, name: str, config: JsonObject) -> Measurements:
    """A render study's or an integration study's measurements, from the store."""
    if config.get("kind") == INTEGRATE_KIND:
        return integration_measurements(store, integration_study(name, config))
    return study_measurements(store, name)


def integration_study(name: str, config: JsonObject) -> IntegrationStudy:
    return parse_integration_study(config, Path(name))


@dataclass
class StudyState:
    name: str
    kind: str            # render or integrate
    done: int
    total: int
    failed: int
    verdict: str         # on the jobs done so far; "—" without expectations or results


def _verdict(store: Store, name: str, config: JsonObject) -> str:
    measurements = measurements_of(store, name, config)
    if not config.get("expectations") or not measurements.cells:
        return "—"
    if config.get("kind") != INTEGRATE_KIND:   # a scene suite is judged scene by scene
        return build_report(store, name).verdict or "—"
    return judged(measurements, config["expectations"], family_alpha(config)).verdict or "—"


def study_states(store: Store) -> list[StudyState]:
    states = []
    for name in store.study_names():
        counts = store.study_status_counts(name)
        config = store.study_config(name)
        states.append(StudyState(name, config.get("kind", "render"), counts.get("done", 0),
                                 sum(counts.values()), counts.get("failed", 0),
                                 _verdict(store, name, config)))
    return states
