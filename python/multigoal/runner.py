"""Run many independent tasks, in process, on this machine's cores, or on a Dask cluster.

:func:`run_tasks` calls ``fn(task)`` for every task and yields ``(index, result)`` as the runs
finish (not in order). ``fn`` and the tasks must be picklable (``fn`` a top-level function) for
every scheduler but ``none``. Schedulers (:data:`SCHEDULERS`):

* ``none``: in this process, one after the other (tests, debugging);
* ``local``: a pool of processes, one per core;
* ``dask-local``: a Dask ``LocalCluster`` started for the call (one single-threaded worker
  process per core);

In the processes of ``local`` and ``dask-local`` the core's thread pool (``RAYON_NUM_THREADS``)
gets the cores shared out among the workers, one each with a worker per core: the searches of
``order best`` (``best_runs``) and the queries of ``find_paths`` would otherwise run on every
core in every worker at once, and a run with a time budget would get a fraction of a core. A
``RAYON_NUM_THREADS`` the caller set is kept.
* ``tcp://HOST:PORT``: a running Dask scheduler (``dask scheduler``) and its workers.

The Dask schedulers need the ``cluster`` extra (``pip install 'multigoal[cluster]'``). On Dask
every run is a task: a worker that dies loses only the run it was running, which the scheduler
gives to another worker (up to ``retries`` times; Dask's ``allowed-failures``), and a run whose
``fn`` raises is retried ``retries`` times before its error is raised here.
"""

from __future__ import annotations

import multiprocessing
import os
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from .exceptions import InvalidParameterError, MissingDependencyError

__all__ = ["DEFAULT_RETRIES", "SCHEDULERS", "check_scheduler", "run_tasks"]

#: The schedulers by name; a Dask scheduler's address ``tcp://HOST:PORT`` is the fifth kind.
SCHEDULERS = ("none", "local", "dask-local")
#: How often a run is tried again after its worker died (or, on Dask, after it raised).
DEFAULT_RETRIES = 2

#: ``progress(done, total)`` after each finished run (and once with ``done = 0`` at the start).
Progress = Callable[[int, int], None]


def check_scheduler(scheduler: str) -> str:
    """``scheduler`` if it names a scheduler (:data:`SCHEDULERS` or ``tcp://HOST:PORT``).

    :raises InvalidParameterError: naming the choices.
    """
    if scheduler in SCHEDULERS or _is_address(scheduler):
        return scheduler
    raise InvalidParameterError(f"unknown scheduler {scheduler!r} (choose from {', '.join(SCHEDULERS)} or "
                                "tcp://HOST:PORT of a running Dask scheduler)", name="scheduler", value=scheduler)


def _is_address(text: str) -> bool:
    host, _, port = text.removeprefix("tcp://").rpartition(":")
    return text.startswith("tcp://") and bool(host) and port.isdigit()


def run_tasks(fn: Callable[[Any], Any], tasks: Sequence[Any], *, scheduler: str = "local",
              progress: Progress | None = None, retries: int = DEFAULT_RETRIES,
              workers: int | None = None) -> Iterator[tuple[int, Any]]:
    """Yield ``(index, fn(tasks[index]))`` for every task, as the runs finish.

    :param scheduler: one of :data:`SCHEDULERS` or ``tcp://HOST:PORT`` (module docs).
    :param progress: called with ``(done, total)`` after each run.
    :param retries: how often a run lost with its worker is run again elsewhere.
    :param workers: processes of ``local`` and ``dask-local`` (default: one per core).
    :raises MissingDependencyError: for a Dask scheduler without the ``cluster`` extra.
    """
    check_scheduler(scheduler)
    if isinstance(retries, bool) or not isinstance(retries, int) or retries < 0:
        raise InvalidParameterError(f"retries must be an integer >= 0, got {retries!r}", name="retries",
                                    value=retries)
    if progress is not None:
        progress(0, len(tasks))
    if scheduler == "none":
        runs: Iterator[tuple[int, Any]] = ((i, fn(t)) for i, t in enumerate(tasks))
    elif scheduler == "local":
        runs = _local(fn, tasks, retries, workers or os.cpu_count() or 1)
    else:
        runs = _dask(fn, tasks, scheduler, retries, workers)
    for done, (index, result) in enumerate(runs, start=1):
        if progress is not None:
            progress(done, len(tasks))
        yield index, result


def _worker_threads(workers: int) -> str:
    """The ``RAYON_NUM_THREADS`` of each of ``workers`` processes on this machine."""
    return os.environ.get("RAYON_NUM_THREADS") or str(max(1, (os.cpu_count() or 1) // max(1, workers)))


def _set_threads(threads: str) -> None:
    """A pool worker's initializer: before its first run builds the core's thread pool."""
    os.environ["RAYON_NUM_THREADS"] = threads


def _pool_context() -> Any:
    """forkserver where there is one (Linux, macOS): children fork from a clean single-threaded
    server, so a caller's threads cannot leave locks held in them, and start faster than spawn."""
    methods = multiprocessing.get_all_start_methods()
    return multiprocessing.get_context("forkserver" if "forkserver" in methods else "spawn")


def _local(fn: Callable[[Any], Any], tasks: Sequence[Any], retries: int, workers: int) -> Iterator[tuple[int, Any]]:
    """A process pool. A worker that dies breaks the whole pool (and every run in it), so the
    unfinished runs go to a new pool, each at most ``retries`` more times."""
    pending = list(range(len(tasks)))
    attempts = dict.fromkeys(pending, 0)
    while pending:
        pool = ProcessPoolExecutor(max_workers=min(workers, len(pending)), mp_context=_pool_context(),
                                   initializer=_set_threads, initargs=(_worker_threads(workers),))
        futures: dict[Future[Any], int] = {pool.submit(fn, tasks[i]): i for i in pending}
        broken: BrokenProcessPool | None = None
        try:
            while futures and broken is None:
                finished, _ = wait(futures, return_when=FIRST_COMPLETED)
                for future in finished:
                    try:
                        result = future.result()
                    except BrokenProcessPool as exc:
                        broken = exc  # the run stays in futures: to do again
                        continue
                    yield futures.pop(future), result
        finally:
            pool.shutdown(wait=True, cancel_futures=True)
        pending = sorted(futures.values())
        for index in pending:
            attempts[index] += 1
            if attempts[index] > retries and broken is not None:
                raise broken


def _client(scheduler: str, workers: int | None, retries: int) -> Any:
    """A Dask client of the named scheduler (for ``dask-local``, of a new local cluster)."""
    try:
        import dask
        from distributed import Client, LocalCluster
    except ImportError:
        raise MissingDependencyError(f"the {scheduler} scheduler needs the optional library dask.distributed: "
                                     "pip install 'multigoal[cluster]'", module="distributed",
                                     extra="cluster") from None
    if scheduler != "dask-local":
        return Client(scheduler, timeout="20s")
    # the local scheduler's allowed-failures is ours to set (a remote scheduler has its own); its
    # dashboard takes a free port: two sweeps started at once must not race for Dask's 8787
    with dask.config.set({"distributed.scheduler.allowed-failures": retries}):
        n = workers or os.cpu_count() or 1
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address="127.0.0.1:0",
                               env={"RAYON_NUM_THREADS": _worker_threads(n)})
    return Client(cluster)


def _dask(fn: Callable[[Any], Any], tasks: Sequence[Any], scheduler: str, retries: int,
          workers: int | None) -> Iterator[tuple[int, Any]]:
    """Each task a Dask future; results as they complete; the client (and a local cluster)
    closed however the iteration ends."""
    client = _client(scheduler, workers, retries)  # first: it says which extra is missing
    from distributed import as_completed

    futures: list[Any] = []
    try:
        # pure=False: equal tasks are still separate runs (timings differ)
        futures = [client.submit(fn, task, pure=False, retries=retries) for task in tasks]
        index = {f.key: i for i, f in enumerate(futures)}
        for future in as_completed(futures):
            result = future.result()
            yield index[future.key], result
            future.release()
    finally:
        if futures:
            client.cancel(futures)
        cluster = client.cluster
        client.close()
        if cluster is not None:
            cluster.close()
