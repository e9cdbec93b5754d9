"""The Executor protocol is the whole interface the runner's loop uses: the local pool satisfies
it, a class without `close` does not, and a study runs to the end through a third, minimal
executor that implements only the protocol (one task at a time, in the calling thread)."""

import concurrent.futures
from pathlib import Path

from mcrt.canonical import renderer_canonicalizer
from mcrt.config import parse_any_study
from mcrt.executors import Executor, LocalExecutor
from mcrt.paths import ResultsFolder, renderer_version
from mcrt.store import Store
from mcrt.study_run import RunOptions, StudyRunner, plan_study, write_plan
from study_configs import minimal_config


class InlineExecutor:
    """Runs each task when it is submitted: a finished future, then as_completed in order."""

    workers = 1

    def submit(self, function, *args):
        future = concurrent.futures.Future()
        future.set_result(function(*args))
        return future

    def as_completed(self, futures):
        return iter(futures)

    def close(self):
        pass


class NoClose:
    workers = 1

    def submit(self, function, *args): ...

    def as_completed(self, futures): ...


def test_the_local_pool_satisfies_the_protocol():
    local = LocalExecutor(2)
    try:
        assert isinstance(local, Executor)
    finally:
        local.close()
    assert isinstance(InlineExecutor(), Executor)
    assert not isinstance(NoClose(), Executor)


def test_a_study_runs_through_any_executor_of_the_protocol(tmp_path, renderer):
    study = parse_any_study(minimal_config(), tmp_path / "study.json")
    plan = plan_study(study, renderer_version(Path(renderer)), renderer_canonicalizer(renderer))
    store = Store(tmp_path / "results" / "mcrt.sqlite")
    write_plan(store, plan)
    StudyRunner(store, ResultsFolder(store.path), InlineExecutor(),
                RunOptions(renderer, progress=False)).run(plan)
    assert store.study_status_counts("tiny") == {"done": 4}
    assert len(store.study_result_rows("tiny")) == 4
