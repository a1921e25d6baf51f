"""Where a sweep's runs execute: one run in a process, and the serial and Dask backends.

A run's task (:func:`_run_task`: its configuration and profiles as plain data in, its
outcome as plain data out, so that it can go to another process or machine) runs one
whole :func:`railwear.cycle.run_cycle`; the backends yield the runs' outcomes as they
finish: :func:`run_serially` in this process, :func:`run_cycles_on_dask` (a task per cycle) and
:func:`run_cases_on_dask` (the cycles' (car, case) simulations as tasks) on a Dask cluster
(:func:`local_cluster`, or an existing one by its scheduler's address or client).
Separate from :mod:`railwear.sweep`, which decides which runs to execute and stores their
outcomes (:mod:`railwear.sweep_store`), because it holds all that depends on how and where
a run executes (Dask is imported here, and only when a Dask backend is asked for:
``railwear[dask]`` is optional).
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import logging
import os
import shutil
import socket
import tempfile
import time
import traceback
import uuid
from collections.abc import Callable, Iterator, Mapping, Sequence
from concurrent.futures import Executor, Future
from datetime import UTC, datetime
from pathlib import Path
from typing import Any, cast

import numpy as np

from railwear import cycle, results, store
from railwear.errors import InvalidArgumentError, MissingDependencyError, RailwearError
from railwear.profiles import Profile
from railwear.profiles.profile import Kind
from railwear.sweep_parameters import Run, config_from_json, config_to_json
from railwear.sweep_spec import SweepSpec
from railwear.sweep_store import DASK_EXTRA, run_folder, write_bytes_atomic

__all__ = ["local_cluster"]


# -- execution of one run ------------------------------------------------------------------


class _InlineExecutor(Executor):
    """A :class:`concurrent.futures.Executor` that runs each call at once, in this thread.

    The cycle's (car, case) simulations inside a Dask task: no processes spawned from a
    Dask worker, and one compute thread (rayon batches aside) per task.
    """

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Future[Any]:
        fut: Future[Any] = Future()
        try:
            fut.set_result(fn(*args, **kwargs))
        except Exception as exc:  # the caller reads it from the future, as from a pool
            fut.set_exception(exc)
        return fut


def _points(p: Profile | None) -> dict[str, Any] | None:
    if p is None:
        return None
    return {"y": np.asarray(p.y), "z": np.asarray(p.z), "name": p.name, "side": p.y_towards}


def _profile(points: Mapping[str, Any] | None, kind: str) -> Profile | None:
    if points is None:
        return None
    y, z = np.asarray(points["y"]), np.asarray(points["z"])
    return Profile(y, z, cast(Kind, kind), points["name"], y_towards=points["side"])


def _payload(run: Run, folder: Path | None, rayon_threads: int | None) -> dict[str, Any]:
    return {
        "run_id": run.id,
        "config": config_to_json(run.config),
        # The profiles' points, so that a worker needs no access to a profile file.
        "wheel": _points(run.wheel_profile),
        "rail": _points(run.rail_profile),
        "folder": None if folder is None else str(folder),
        "rayon_threads": rayon_threads,
    }


def _run_task(payload: Mapping[str, Any]) -> dict[str, Any]:
    """Run one cycle in this process (a Dask task, or the serial backend).

    A model error (:class:`RailwearError`) is the run's outcome, returned; anything else
    raises, so that Dask can retry it.
    """
    threads = payload.get("rayon_threads")
    if threads:
        # Only effective before this process's first rayon batch (the worker's env, set
        # by the cluster, comes first).
        os.environ.setdefault("RAYON_NUM_THREADS", str(threads))
    return _execute(payload, _InlineExecutor())


def _execute(payload: Mapping[str, Any], executor: Executor) -> dict[str, Any]:
    started = _now()
    t0 = time.perf_counter()
    cfg = config_from_json(payload["config"])
    wheel, rail = (_profile(payload.get(kind), kind) for kind in ("wheel", "rail"))
    scratch = None
    if payload["folder"] is None:
        scratch = tempfile.mkdtemp(prefix=f"railwear-run-{payload['run_id']}-")
        work = Path(scratch)
    else:
        work = Path(payload["folder"])
        work.mkdir(parents=True, exist_ok=True)
    out: dict[str, Any] = {}
    try:
        try:
            result = cycle.run_cycle(
                cfg, work, wheel=wheel, rail=rail, executor=executor, progress=False
            )
        except RailwearError as exc:
            out.update(status="failed", message=str(exc), error_type=type(exc).__name__)
        else:
            out.update(_outcome(result))
            if scratch is not None:
                out["netcdf"] = (work / "cycle.nc").read_bytes()
            # The results file holds every step; the checkpoint was for resuming.
            shutil.rmtree(work / store.CHECKPOINT, ignore_errors=True)
    finally:
        if scratch is not None:
            shutil.rmtree(scratch, ignore_errors=True)
    out.update(
        wall_time=time.perf_counter() - t0,
        started=started,
        finished=_now(),
        host=socket.gethostname(),
        pid=os.getpid(),
        rayon_threads=os.environ.get("RAYON_NUM_THREADS"),
    )
    return out


def _outcome(result: results.CycleResult) -> dict[str, Any]:
    depth, band, mileage = {}, {}, {}
    for car in result.config.cars:
        total = result.total_depth(car)
        depth[car] = float(total[-1].max()) if total.shape[0] else 0.0
        b = result.total_band(car)
        if b.shape[0]:
            band[car] = [float(b[-1, 0].max()), float(b[-1, 1].max())]
        mileage[car] = float(result.mileage[car][-1])
    return {
        "status": "stopped" if result.stopped else "done",
        "message": result.stopped,
        "max_depth": depth,
        "max_depth_band": band,
        "mileage": mileage,
    }


def _error_outcome(exc: BaseException, tb: str | None = None) -> dict[str, Any]:
    text = tb if tb is not None else "".join(traceback.format_exception(exc))
    return {
        "status": "error",
        "message": str(exc) or type(exc).__name__,
        "error_type": type(exc).__name__,
        "traceback": text,
        "finished": _now(),
    }


def _now() -> str:
    return datetime.now(UTC).isoformat(timespec="milliseconds")


# -- backends ------------------------------------------------------------------------------

Outcomes = Iterator[tuple[Run, dict[str, Any]]]


def run_serially(pending: Sequence[Run], out: Path) -> Outcomes:
    """Run ``pending`` one after the other in this process; yield each run's outcome.

    Parameters
    ----------
    pending
        The runs to do.
    out
        The sweep's folder.

    Yields
    ------
    tuple of (Run, outcome)
        A run that raised yields its error's outcome; the others go on.

    """
    for run in pending:
        try:
            outcome = _run_task(_payload(run, run_folder(out, run), None))
        except Exception as exc:
            outcome = _error_outcome(exc)
        yield run, outcome


def import_dask() -> Any:
    """Return the module ``distributed``, or raise naming the extra to install.

    Returns
    -------
    module

    Raises
    ------
    MissingDependencyError
        Dask distributed is not installed (:data:`railwear.sweep_store.DASK_EXTRA`).

    """
    try:
        import distributed
    except ImportError as exc:
        raise MissingDependencyError(f"{DASK_EXTRA} (or run serially: --serial)") from exc
    return distributed


def local_cluster(workers: int | None = None, threads_per_worker: int = 1, **kwargs: Any) -> Any:
    """Start an embedded Dask cluster of worker processes on this machine.

    Parameters
    ----------
    workers
        Worker processes (default: the cores divided by ``threads_per_worker``).
    threads_per_worker
        Dask threads per worker, and the size of each worker's rayon pool
        (``RAYON_NUM_THREADS``, set in the worker's environment before it starts).
    **kwargs
        Passed to :class:`distributed.LocalCluster`.

    Returns
    -------
    distributed.LocalCluster
        Close it when done (it is a context manager). Its workers are spawned processes:
        a script that starts one must guard its entry point with
        ``if __name__ == "__main__":``.

    """
    distributed = import_dask()
    if threads_per_worker < 1:
        raise InvalidArgumentError(
            f"`threads_per_worker` must be >= 1, got {threads_per_worker}",
            argument="threads_per_worker",
        )
    if workers is not None and workers < 1:
        raise InvalidArgumentError(f"`workers` must be >= 1, got {workers}", argument="workers")
    n = workers or max(1, (os.cpu_count() or 1) // threads_per_worker)
    env = {"RAYON_NUM_THREADS": str(threads_per_worker), **kwargs.pop("env", {})}
    # Quiet: a worker killed on shutdown or interruption is logged at WARNING.
    options: dict[str, Any] = {
        "dashboard_address": ":0",  # a free port: no clash with another cluster
        "processes": True,
        "silence_logs": logging.ERROR,
    }
    options.update(kwargs)
    return distributed.LocalCluster(
        n_workers=n, threads_per_worker=threads_per_worker, env=env, **options
    )


def rayon_plugin(threads: int | None) -> Any:
    """Return a worker plugin that sizes each worker's rayon pool (existing clusters).

    ``RAYON_NUM_THREADS`` is set, unless set already, to ``threads`` or the worker's
    Dask threads; it takes effect if the worker has not run a rayon batch yet.

    Parameters
    ----------
    threads
        rayon threads per worker; None: the worker's Dask threads.

    Returns
    -------
    distributed.WorkerPlugin

    """
    distributed = import_dask()
    # A base class found at run time (Dask is optional): Any to the type checker.
    worker_plugin: Any = distributed.WorkerPlugin

    class RailwearRayonThreads(worker_plugin):
        name = "railwear-rayon-threads"

        def __init__(self, threads: int | None) -> None:
            self.threads = threads

        def setup(self, worker: Any) -> None:
            n = self.threads or getattr(worker.state, "nthreads", None) or 1
            os.environ.setdefault("RAYON_NUM_THREADS", str(n))

    return RailwearRayonThreads(threads)


@contextlib.contextmanager
def dask_client(
    client: Any, scheduler: str | None, workers: int | None, threads: int | None
) -> Iterator[tuple[Any, bool]]:
    """Yield a Dask client and whether its workers share this machine's files.

    Parameters
    ----------
    client
        A client to use; None: one to the scheduler at ``scheduler``, or to an embedded
        local cluster (:func:`local_cluster`) closed afterwards.
    scheduler
        A scheduler's address.
    workers, threads
        The local cluster's workers and threads per worker.

    Yields
    ------
    tuple of (distributed.Client, bool)

    """
    distributed = import_dask()
    if client is not None:
        yield client, _is_local(client)
        return
    if scheduler is not None:
        with distributed.Client(scheduler) as c:
            yield c, _is_local(c)
        return
    with (
        local_cluster(workers, threads or 1) as cluster,
        distributed.Client(cluster) as c,
    ):
        yield c, True


def _is_local(client: Any) -> bool:
    """Whether every worker of ``client`` runs on this host (and so sees its files)."""
    host = socket.gethostname()
    try:
        hosts = client.run(socket.gethostname)
    except Exception:
        return False
    return bool(hosts) and all(h == host for h in hosts.values())


def run_cycles_on_dask(
    client: Any,
    pending: Sequence[Run],
    out: Path,
    spec: SweepSpec,
    shared: bool,
    threads: int | None,
) -> Outcomes:
    """Run each of ``pending`` as one Dask task (a whole cycle); yield the outcomes.

    Parameters
    ----------
    client
        The Dask client.
    pending
        The runs to do.
    out
        The sweep's folder.
    spec
        The spec (its retries).
    shared
        Whether the workers share this machine's files (else the results come back).
    threads
        rayon threads per worker.

    Yields
    ------
    tuple of (Run, outcome)

    """
    distributed = import_dask()
    token = uuid.uuid4().hex[:8]
    futures = {}
    for run in pending:
        folder = run_folder(out, run) if shared else None
        fut = client.submit(
            _run_task,
            _payload(run, folder, threads),
            key=f"railwear-run-{run.id}-{token}",
            retries=spec.retries,
            pure=False,
        )
        futures[fut.key] = (fut, run)
    try:
        for fut in distributed.as_completed([f for f, _ in futures.values()]):
            _, run = futures.pop(fut.key)
            try:
                outcome = fut.result()
            except Exception as exc:
                try:
                    tb = "".join(traceback.format_tb(fut.traceback())) + repr(exc)
                except Exception:
                    tb = repr(exc)
                outcome = _error_outcome(exc, tb)
            fut.release()
            if "netcdf" in outcome:
                folder = run_folder(out, run)
                folder.mkdir(parents=True, exist_ok=True)
                write_bytes_atomic(folder / "cycle.nc", outcome.pop("netcdf"))
            yield run, outcome
    finally:
        for f, _ in futures.values():
            f.cancel()


def run_cases_on_dask(client: Any, pending: Sequence[Run], out: Path, spec: SweepSpec) -> Outcomes:
    """Run ``pending`` here with their track-case runs as Dask tasks; yield the outcomes.

    Parameters
    ----------
    client
        The Dask client.
    pending
        The runs to do.
    out
        The sweep's folder.
    spec
        The spec (its retries).

    Yields
    ------
    tuple of (Run, outcome)

    """
    executor = client.get_executor(retries=spec.retries, pure=False)
    threads = sum(client.nthreads().values()) or 1
    concurrency = max(1, min(len(pending), max(2, threads)))
    pool = cf.ThreadPoolExecutor(concurrency, thread_name_prefix="railwear-sweep-run")
    futs = {
        pool.submit(_execute, _payload(run, run_folder(out, run), None), executor): run
        for run in pending
    }
    try:
        for f in cf.as_completed(futs):
            run = futs.pop(f)
            try:
                outcome = f.result()
            except Exception as exc:
                outcome = _error_outcome(exc)
            yield run, outcome
    finally:
        pool.shutdown(wait=False, cancel_futures=True)
        executor.shutdown(wait=False)


def dask_available() -> bool:
    """Return whether Dask distributed can be imported.

    Returns
    -------
    bool

    """
    try:
        import distributed  # noqa: F401
    except ImportError:
        return False
    return True
