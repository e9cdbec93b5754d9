"""One scheduling interface in the concurrent.futures shape (submit, as_completed), the
`Executor` protocol, with two implementations: a local pool of threads, each driving one
mcrt-render subprocess, and a Dask cluster. The runner's loop is written once against it."""

import concurrent.futures
import os
import sys
from collections.abc import Callable, Iterable, Iterator
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

if TYPE_CHECKING:   # imported when a DaskExecutor is made: `mcrt` starts without it
    import distributed

DEFAULT_WORKER_WAIT_S = 60.0   # how long `mcrt run --executor dask` waits for a first worker


@runtime_checkable
class Executor(Protocol):
    """What study_run's loop needs of a scheduler. `function` is module level (a Dask worker
    imports it by name); futures answer `result()` as concurrent.futures.Future does."""

    workers: int   # how many tasks the loop keeps in flight

    def submit(self, function: Callable[..., Any], *args: Any) -> Any: ...

    def as_completed(self, futures: Iterable[Any]) -> Iterator[Any]: ...

    def close(self) -> None: ...


class LocalExecutor:
    """Threads, not processes: each thread only waits on its subprocess."""

    def __init__(self, workers: int):
        self.workers = workers
        self._pool = concurrent.futures.ThreadPoolExecutor(max_workers=workers)

    def submit(self, function: Callable[..., Any], *args: Any) -> concurrent.futures.Future[Any]:
        return self._pool.submit(function, *args)

    def as_completed(self, futures: Iterable[concurrent.futures.Future[Any]]
                     ) -> Iterator[concurrent.futures.Future[Any]]:
        return concurrent.futures.as_completed(futures)

    def close(self) -> None:
        self._pool.shutdown(wait=False, cancel_futures=True)


class DaskExecutor:
    """A dask.distributed cluster at `scheduler` (tcp://HOST:PORT). Tasks carry all their input
    bytes, so workers need the renderer but no shared files."""

    def __init__(self, scheduler: str, workers: int | None, wait_s: float):
        import distributed

        self._distributed = distributed
        self._client = distributed.Client(scheduler, timeout="30s")
        if not self._client.nthreads():
            # With no worker there are no cores to fill: the runner would poll forever.
            print(f"mcrt: waiting for a Dask worker at {scheduler} (up to {wait_s:g} s, "
                  f"--worker-wait)", file=sys.stderr)
            try:
                self._client.wait_for_workers(1, timeout=wait_s)
            except TimeoutError:
                self._client.close()
                raise TimeoutError(f"no Dask worker connected to {scheduler} within {wait_s:g} s;"
                                   f" start one (dask worker {scheduler}) or raise --worker-wait"
                                   ) from None
        cores = sum(self._client.nthreads().values())
        self.workers = workers or cores

    def submit(self, function: Callable[..., Any], *args: Any) -> "distributed.Future[Any]":
        # pure=False: a rerun of the same task must really run again (e.g. --retry).
        return self._client.submit(function, *args, pure=False)

    def as_completed(self, futures: Iterable["distributed.Future[Any]"]
                     ) -> Iterator["distributed.Future[Any]"]:
        return self._distributed.as_completed(futures)

    def close(self) -> None:
        self._client.close()


def make_executor(kind: str, workers: int | None, scheduler: str | None,
                  worker_wait_s: float = DEFAULT_WORKER_WAIT_S) -> Executor:
    if kind == "local":
        return LocalExecutor(workers or os.cpu_count() or 1)
    if kind == "dask":
        if not scheduler:
            raise ValueError("--executor dask needs --scheduler tcp://HOST:PORT")
        return DaskExecutor(scheduler, workers, worker_wait_s)
    raise ValueError(f"--executor: expected local or dask, got {kind!r}")
