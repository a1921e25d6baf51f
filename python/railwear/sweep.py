"""Sweeps: parameter studies, fleets and Monte Carlo runs of the re-profiling cycle.

A sweep spec (:mod:`railwear.sweep_spec`, TOML) expands into runs, each a whole
:func:`railwear.cycle.run_cycle`. :func:`run_sweep` runs them

- on Dask distributed (the optional extra ``railwear[dask]``): an embedded local cluster
  by default (one worker process per core, one thread each, and ``RAYON_NUM_THREADS``
  set to the worker's threads before its Rust pool starts, so that Dask and rayon do not
  oversubscribe the cores), or an existing cluster by its scheduler address. A task is a
  whole cycle (``tasks = "cycles"``, the default; run in the worker with an in-process
  serial executor) or one (car, case) simulation of a step (``tasks = "cases"``: the
  cycles' steps run in the client and send their simulations to the cluster through
  the executor interface of :func:`~railwear.cycle.run_cycle`; for fewer runs than
  workers). A task whose worker dies is run again elsewhere (the scheduler's
  ``allowed-failures``), one that raises an error other than a model error is retried
  ``retries`` times;
- or serially in this process (no Dask; the backend when Dask is not installed).

On a cluster whose workers do not see this machine's files, a run works in a temporary
folder and sends its results file back; the profiles go with the tasks as points, so
profile files need be readable only here.

The store, in the output folder::

    sweep.json              the spec (normalised) and its runs: index, id, values
    runs/<run_id>/cycle.nc  each run's results (railwear.results; NetCDF)
    runs/<run_id>/run.json  its parameters, status, error, maximum depths, wall time
    summary.parquet         one row per run (also summary.csv), rewritten as runs finish
    summary.md              the table, the sensitivity ranking and the figures
    depth_vs_<param>.png    maximum wear depth (motor, unpowered) against each parameter
    sensitivity.png         the ranking

A run is saved as it finishes; a sweep started again with the same output folder skips
the finished runs (found by their id, a hash of the resolved configuration: also those
of another sweep in the same folder) and resumes an interrupted run from its cycle
checkpoint. A run that raises a :class:`~railwear.errors.RailwearError` (a simulation
that derails, an invalid worn profile) is recorded as ``failed`` with its error and the
others go on; a cycle that ends early at the EN 15313 flange limits is ``stopped`` (its
depths are kept, up to the mileage reached); ``error`` is any other failure (a worker
lost for good, a bug), which a restarted sweep runs again.
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import contextlib
import csv
import json
import logging
import math
import os
import shutil
import socket
import sys
import tempfile
import time
import traceback
import uuid
from collections.abc import Callable, Iterator, Mapping, Sequence
from concurrent.futures import Executor, Future
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np

from railwear import _cli, cycle, plots, results, store
from railwear._core import __version__
from railwear.analysis import CARS, Sensitivity, ranking, sensitivities, value_text
from railwear.errors import InvalidArgumentError, MissingDependencyError, RailwearError, SpecError
from railwear.profiles import Profile
from railwear.progress import ProgressBar
from railwear.sweep_spec import (
    Run,
    SweepSpec,
    config_from_json,
    config_to_json,
    load_spec,
)

__all__ = [
    "CARS",
    "STATUSES",
    "RunRecord",
    "Sensitivity",
    "SweepResult",
    "local_cluster",
    "main",
    "run_sweep",
    "sensitivities",
    "summary_markdown",
]

#: Run statuses: completed; ended early at the flange limits; a model error; any other
#: error (run again by a restarted sweep); not run yet.
STATUSES = ("done", "stopped", "failed", "error", "pending")
#: Statuses a restarted sweep keeps (``failed`` unless asked to retry).
_KEPT = ("done", "stopped", "failed")
#: The command's name in its error lines.
PROG = "railwear sweep"
_EXTRA = "the Dask backend needs the optional extra railwear[dask]: pip install 'railwear[dask]'"


# -- records -------------------------------------------------------------------------------


@dataclass
class RunRecord:
    """What is known of one run of a sweep.

    Attributes
    ----------
    index, id, values, sample
        As in :class:`railwear.sweep_spec.Run`.
    status
        One of :data:`STATUSES`.
    message
        The error (``failed``, ``error``) or why the cycle stopped (``stopped``).
    error_type
        The exception's class name.
    max_depth
        Maximum wear depth at the end of the run, per car, m.
    max_depth_band
        The same with the wear map's lower and upper coefficients (first order), per car.
    mileage
        Mileage reached, per car, m.
    wall_time
        Time the run took, s (this execution; a resumed run counts its last part).
    started, finished
        UTC times of the execution (ISO 8601).
    host, pid
        Where it ran.
    rayon_threads
        ``RAYON_NUM_THREADS`` in the process that ran it.
    traceback
        For ``error``: the traceback.

    """

    index: int
    id: str
    values: Mapping[str, object]
    sample: int | None = None
    status: str = "pending"
    message: str = ""
    error_type: str = ""
    max_depth: dict[str, float] = field(default_factory=dict)
    max_depth_band: dict[str, tuple[float, float]] = field(default_factory=dict)
    mileage: dict[str, float] = field(default_factory=dict)
    wall_time: float = math.nan
    started: str = ""
    finished: str = ""
    host: str = ""
    pid: int = 0
    rayon_threads: str | None = None
    traceback: str = ""

    @classmethod
    def from_outcome(cls, run: Run, outcome: Mapping[str, Any]) -> RunRecord:
        """Return the record of ``run`` from a task's outcome (or a stored run.json)."""
        band = {k: (float(v[0]), float(v[1])) for k, v in outcome.get("max_depth_band", {}).items()}
        return cls(
            index=run.index,
            id=run.id,
            values=dict(run.values),
            sample=run.sample,
            status=str(outcome.get("status", "error")),
            message=str(outcome.get("message", "")),
            error_type=str(outcome.get("error_type", "")),
            max_depth={k: float(v) for k, v in outcome.get("max_depth", {}).items()},
            max_depth_band=band,
            mileage={k: float(v) for k, v in outcome.get("mileage", {}).items()},
            wall_time=float(outcome.get("wall_time", math.nan)),
            started=str(outcome.get("started", "")),
            finished=str(outcome.get("finished", "")),
            host=str(outcome.get("host", "")),
            pid=int(outcome.get("pid", 0)),
            rayon_threads=outcome.get("rayon_threads"),
            traceback=str(outcome.get("traceback", "")),
        )

    def row(self, params: Sequence[str], mc: bool) -> dict[str, object]:
        """Return the run as a row of the summary table (SI units)."""
        out: dict[str, object] = {"run": self.index, "run_id": self.id}
        for p in params:
            out[p] = _cell(self.values.get(p))
        if mc:
            out["sample"] = self.sample
        out["status"] = self.status
        for car in CARS:
            out[f"max_depth_{car}"] = self.max_depth.get(car, math.nan)
        for car in CARS:
            lo, hi = self.max_depth_band.get(car, (math.nan, math.nan))
            out[f"max_depth_lower_{car}"] = lo
            out[f"max_depth_upper_{car}"] = hi
        for car in CARS:
            out[f"mileage_{car}"] = self.mileage.get(car, math.nan)
        out["wall_time"] = self.wall_time
        out["message"] = self.message
        out["error_type"] = self.error_type
        return out


def _cell(value: object) -> object:
    if isinstance(value, tuple):
        return "+".join(str(v) for v in value)
    return value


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
    return Profile(y, z, kind, points["name"], y_towards=points["side"])  # type: ignore[arg-type]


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


def _serial(pending: Sequence[Run], out: Path) -> Outcomes:
    for run in pending:
        try:
            outcome = _run_task(_payload(run, _run_dir(out, run), None))
        except Exception as exc:
            outcome = _error_outcome(exc)
        yield run, outcome


def _import_dask() -> Any:
    try:
        import distributed
    except ImportError as exc:
        raise MissingDependencyError(f"{_EXTRA} (or run serially: --serial)") from exc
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
    distributed = _import_dask()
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


def _rayon_plugin(threads: int | None) -> Any:
    """Return a worker plugin that sizes each worker's rayon pool (existing clusters).

    ``RAYON_NUM_THREADS`` is set, unless set already, to ``threads`` or the worker's
    Dask threads; it takes effect if the worker has not run a rayon batch yet.
    """
    distributed = _import_dask()

    class RailwearRayonThreads(distributed.WorkerPlugin):  # type: ignore[misc, name-defined]
        name = "railwear-rayon-threads"

        def __init__(self, threads: int | None) -> None:
            self.threads = threads

        def setup(self, worker: Any) -> None:
            n = self.threads or getattr(worker.state, "nthreads", None) or 1
            os.environ.setdefault("RAYON_NUM_THREADS", str(n))

    return RailwearRayonThreads(threads)


@contextlib.contextmanager
def _dask_client(
    client: Any, scheduler: str | None, workers: int | None, threads: int | None
) -> Iterator[tuple[Any, bool]]:
    """Yield a Dask client and whether its workers share this machine's files."""
    distributed = _import_dask()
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


def _dask_cycles(
    client: Any,
    pending: Sequence[Run],
    out: Path,
    spec: SweepSpec,
    shared: bool,
    threads: int | None,
) -> Outcomes:
    distributed = _import_dask()
    token = uuid.uuid4().hex[:8]
    futures = {}
    for run in pending:
        folder = _run_dir(out, run) if shared else None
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
                folder = _run_dir(out, run)
                folder.mkdir(parents=True, exist_ok=True)
                _atomic_bytes(folder / "cycle.nc", outcome.pop("netcdf"))
            yield run, outcome
    finally:
        for f, _ in futures.values():
            f.cancel()


def _dask_cases(client: Any, pending: Sequence[Run], out: Path, spec: SweepSpec) -> Outcomes:
    executor = client.get_executor(retries=spec.retries, pure=False)
    threads = sum(client.nthreads().values()) or 1
    concurrency = max(1, min(len(pending), max(2, threads)))
    pool = cf.ThreadPoolExecutor(concurrency, thread_name_prefix="railwear-sweep-run")
    futs = {
        pool.submit(_execute, _payload(run, _run_dir(out, run), None), executor): run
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


# -- the store -----------------------------------------------------------------------------


def _run_dir(out: Path, run: Run) -> Path:
    return out / "runs" / run.id


def _atomic_bytes(path: Path, data: bytes) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_bytes(data)
    os.replace(tmp, path)


def _atomic_text(path: Path, text: str) -> None:
    _atomic_bytes(path, text.encode())


def _load_record(out: Path, run: Run) -> RunRecord | None:
    """Return the stored record of ``run`` if it has one for the same configuration."""
    path = _run_dir(out, run) / "run.json"
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    if data.get("identity", data.get("config")) != json.loads(json.dumps(run.identity)):
        return None
    return RunRecord.from_outcome(run, data)


def _save_record(out: Path, run: Run, record: RunRecord) -> None:
    folder = _run_dir(out, run)
    folder.mkdir(parents=True, exist_ok=True)
    data = {
        "run_id": run.id,
        "index": run.index,
        "values": {k: _cell(v) for k, v in run.values.items()},
        "sample": run.sample,
        "config": config_to_json(run.config),
        "identity": run.identity,
        "status": record.status,
        "message": record.message,
        "error_type": record.error_type,
        "max_depth": record.max_depth,
        "max_depth_band": record.max_depth_band,
        "mileage": record.mileage,
        "wall_time": record.wall_time,
        "started": record.started,
        "finished": record.finished,
        "host": record.host,
        "pid": record.pid,
        "rayon_threads": record.rayon_threads,
        "traceback": record.traceback,
        "railwear": __version__,
    }
    _atomic_text(folder / "run.json", json.dumps(data, indent=1, allow_nan=True) + "\n")


def _write_spec(out: Path, spec: SweepSpec, runs: Sequence[Run]) -> None:
    data = {
        "name": spec.name,
        "description": spec.description,
        "source": None if spec.source is None else str(spec.source),
        "spec": spec.source.read_text() if spec.source is not None else None,
        "base": config_to_json(spec.base),
        "varied": spec.describe(),
        "mode": spec.mode,
        "tasks": spec.tasks,
        "runs": [
            {
                "index": r.index,
                "run_id": r.id,
                "values": {k: _cell(v) for k, v in r.values.items()},
                "sample": r.sample,
            }
            for r in runs
        ],
        "railwear": __version__,
    }
    _atomic_text(out / "sweep.json", json.dumps(data, indent=1) + "\n")


def _write_table(out: Path, result: SweepResult) -> None:
    """Write summary.csv and (with pyarrow) summary.parquet, atomically."""
    rows = result.rows()
    columns = list(rows[0]) if rows else []
    # A parameter column whose values mix numbers and text (e.g. "none") is text.
    for key in result.parameters:
        values = [r[key] for r in rows if r[key] is not None]
        if not all(isinstance(v, int | float) and not isinstance(v, bool) for v in values):
            for r in rows:
                if r[key] is not None:
                    r[key] = str(r[key])
    tmp = out / "summary.csv.tmp"
    with tmp.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns)
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, out / "summary.csv")
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return
    table = pa.Table.from_pylist(rows)
    table = table.replace_schema_metadata(
        {"railwear": __version__, "units": "depths and mileages in m, wall_time in s"}
    )
    tmp = out / "summary.parquet.tmp"
    pq.write_table(table, tmp)
    os.replace(tmp, out / "summary.parquet")


# -- results -------------------------------------------------------------------------------


@dataclass
class SweepResult:
    """A sweep's runs and where they are stored.

    Attributes
    ----------
    spec
        The spec.
    out
        The output folder.
    records
        One per run, in the spec's order.
    executed
        Runs executed by this call.
    skipped
        Runs found finished in ``out`` and not run again.
    r2
        Per car, the R² of the linear fit behind the SRCs (NaN if none).

    """

    spec: SweepSpec
    out: Path
    records: list[RunRecord]
    executed: int = 0
    skipped: int = 0
    r2: dict[str, float] = field(default_factory=dict)

    @property
    def parameters(self) -> tuple[str, ...]:
        """Keys of the varied parameters (table columns)."""
        return tuple(p.key for p in self.spec.parameters)

    def count(self, status: str) -> int:
        """Return the number of runs with ``status``."""
        return sum(r.status == status for r in self.records)

    @property
    def complete(self) -> bool:
        """Whether no run is pending or lost (``error``)."""
        return all(r.status in _KEPT for r in self.records)

    def rows(self) -> list[dict[str, object]]:
        """Return the summary table, one dict per run (SI units)."""
        mc = self.spec.monte_carlo is not None
        return [r.row(self.parameters, mc) for r in self.records]

    def dataframe(self) -> Any:
        """Return the summary table as a pandas DataFrame (needs pandas)."""
        try:
            import pandas as pd
        except ImportError as exc:
            raise MissingDependencyError(f"dataframe() needs pandas ({_EXTRA})") from exc
        return pd.DataFrame(self.rows())

    def run_dir(self, index: int) -> Path:
        """Folder of run ``index`` (its ``cycle.nc`` and ``run.json``)."""
        return self.out / "runs" / self.records[index].id


# -- running a sweep -----------------------------------------------------------------------


def _failed_note(failed: int, note: str = "") -> str:
    return (f"{failed} failed; " if failed else "") + note


def run_sweep(
    spec: SweepSpec | str | os.PathLike[str],
    out: str | os.PathLike[str],
    *,
    backend: str | None = None,
    scheduler: str | None = None,
    client: Any = None,
    workers: int | None = None,
    threads_per_worker: int | None = None,
    shared_storage: bool | None = None,
    retry_failed: bool = False,
    progress: bool | Callable[[RunRecord, int, int], None] = True,
    figures: bool = True,
) -> SweepResult:
    """Run a sweep, saving each run as it finishes; skip the runs already in ``out``.

    Parameters
    ----------
    spec
        The spec, or its TOML file.
    out
        Output folder (the store; see the module docstring).
    backend
        ``"dask"``, ``"serial"`` (in this process, one run after the other) or None: Dask
        if it is installed (or ``scheduler`` or ``client`` is given), else serial.
    scheduler
        Address of an existing Dask scheduler (``tcp://host:8786``); an embedded local
        cluster when None.
    client
        An existing :class:`distributed.Client` to use instead.
    workers
        Worker processes of the local cluster (default: one per core).
    threads_per_worker
        Dask threads per worker of the local cluster (default 1), which is also the
        size of each worker's rayon pool; on an existing cluster, the rayon pool size to
        set (default: each worker's Dask threads).
    shared_storage
        Whether the workers see ``out`` at the same path (then a run writes its results
        and checkpoints there, and a run whose worker died resumes from its checkpoint);
        else a run works in a temporary folder and its results file is sent back. Default:
        whether every worker runs on this host.
    retry_failed
        Run again the runs recorded as ``failed`` (model errors).
    progress
        Show the runs done on stderr; or a function called with each new record, the
        number of runs ended (kept ones included) and the total.
    figures
        Write the figures (and their links in summary.md).

    Returns
    -------
    SweepResult

    Raises
    ------
    SpecError
        A bad spec (named field).
    MissingDependencyError
        The Dask backend asked for without ``railwear[dask]`` installed.

    """
    spec = load_spec(spec)
    if backend not in (None, "dask", "serial"):
        raise InvalidArgumentError(
            f"`backend` must be dask or serial, not {backend!r}", argument="backend"
        )
    if backend == "serial" and (scheduler is not None or client is not None):
        raise InvalidArgumentError(
            "`scheduler` and `client` need the dask backend", argument="backend"
        )
    if backend is None:
        wants = scheduler is not None or client is not None or workers is not None
        backend = "dask" if wants or _dask_available() else "serial"
    if backend == "dask":
        _import_dask()
    runs = spec.runs()
    folder = Path(out)
    (folder / "runs").mkdir(parents=True, exist_ok=True)
    _write_spec(folder, spec, runs)
    records: list[RunRecord] = []
    pending: list[Run] = []
    for run in runs:
        rec = _load_record(folder, run)
        if (
            rec is not None
            and rec.status in _KEPT
            and not (retry_failed and rec.status == "failed")
        ):
            records.append(rec)
        else:
            records.append(RunRecord(run.index, run.id, dict(run.values), run.sample))
            pending.append(run)
    result = SweepResult(spec, folder, records, skipped=len(runs) - len(pending))
    _write_table(folder, result)
    bar = ProgressBar(
        len(runs), "railwear sweep (runs)", progress is True, done=len(runs) - len(pending)
    )
    callback = progress if callable(progress) else None

    def ended() -> int:
        return sum(r.status != "pending" for r in records)

    def failed() -> int:
        return sum(r.status in ("failed", "error") for r in records)

    bar.update(ended(), _failed_note(failed()))
    try:
        with contextlib.ExitStack() as stack:
            if not pending:
                outcomes: Outcomes = iter(())
            elif backend == "serial":
                outcomes = _serial(pending, folder)
            else:
                c, local = stack.enter_context(
                    _dask_client(client, scheduler, workers, threads_per_worker)
                )
                if client is not None or scheduler is not None:
                    c.register_plugin(_rayon_plugin(threads_per_worker))
                shared = local if shared_storage is None else shared_storage
                if spec.tasks == "cases":
                    outcomes = _dask_cases(c, pending, folder, spec)
                else:
                    outcomes = _dask_cycles(c, pending, folder, spec, shared, threads_per_worker)
            stack.callback(getattr(outcomes, "close", lambda: None))
            for run, outcome in outcomes:
                rec = RunRecord.from_outcome(run, outcome)
                _save_record(folder, run, rec)
                records[run.index] = rec
                result.executed += 1
                _write_table(folder, result)
                mm = ", ".join(
                    f"{car[0].upper()} {d * 1e3:.3f}" for car, d in rec.max_depth.items()
                )
                bar.update(ended(), _failed_note(failed(), f"last: {rec.status} {mm}".rstrip()))
                if callback is not None:
                    callback(rec, ended(), len(runs))
    except BaseException:
        bar.close()
        with contextlib.suppress(Exception):
            _atomic_text(folder / "summary.md", summary_markdown(result, figures=()))
        raise
    figs = plots.sweep_figures(result) if figures else []
    _atomic_text(folder / "summary.md", summary_markdown(result, figures=figs))
    return result


def _dask_available() -> bool:
    try:
        import distributed  # noqa: F401
    except ImportError:
        return False
    return True


# -- summary --------------------------------------------------------------------------------


def _mm(v: float) -> str:
    return f"{v * 1e3:.4f}" if math.isfinite(v) else "-"


def _num(v: float, fmt: str = "+.2f") -> str:
    return format(v, fmt) if math.isfinite(v) else "-"


def summary_markdown(result: SweepResult, figures: Sequence[Path] = ()) -> str:
    """Return the Markdown summary of a sweep: runs, depths, sensitivity ranking."""
    spec = result.spec
    n = len(result.records)
    counts = ", ".join(f"{result.count(s)} {s}" for s in STATUSES if result.count(s))
    lines = [f"# railwear sweep: {spec.name}", ""]
    if spec.description:
        lines += [spec.description, ""]
    base = spec.base
    lines += [
        f"{n} runs ({counts}); this call ran {result.executed} and kept {result.skipped} "
        f"finished before. Base: cars {', '.join(base.cars)}, "
        f"{base.total_distance / 1e3:.0f} km in {base.step_rule()}, at "
        f"{base.speed * 3.6:.0f} km/h, {base.track.spectrum} irregularities x "
        f"{base.track.irregularity_scale:g}, wear map {base.wear.coefficients}, "
        f"wheel profile {base.wheel_profile}, rail profile {base.track.rail_profile}"
        + (f", cases cut to {base.numerics.case_length:g} m" if base.numerics.case_length else "")
        + ".",
        "",
    ]
    if spec.parameters:
        mode = " (side by side)" if spec.mode == "zip" and len(spec.vary) > 1 else ""
        lines += [f"Varied{mode}:", ""] + [f"- {d}" for d in spec.describe()] + [""]
    cars = [c for c in CARS if any(c in r.max_depth for r in result.records)]
    sens = sensitivities(result)
    if sens:
        lines += [
            "## Sensitivity ranking",
            "",
            "Maximum wear depth at the end of the completed runs against each parameter, "
            "ranked by |Spearman rho| (numbers) or the correlation ratio eta (categories, "
            "seeds), the larger of the cars. SRC: standardised regression coefficient of a "
            "linear fit on all parameters together (categories as indicators"
            + "".join(
                f"; R² {result.r2[c]:.2f} {c}"
                for c in cars
                if math.isfinite(result.r2.get(c, math.nan))
            )
            + "); elasticity: (dD/dx) x/D at the means.",
            "",
        ]
        head = "| rank | parameter | measure |"
        rule = "|---|---|---|"
        for col in ("rho or eta", "SRC", "elasticity"):
            for c in cars:
                head += f" {col} {c} |"
                rule += "---|"
        lines += [head, rule]
        for rank, (key, per_car) in enumerate(ranking(sens), start=1):
            numeric = next(iter(per_car.values())).numeric
            row = f"| {rank} | {key} | {'Spearman rho' if numeric else 'eta'} |"
            for c in cars:
                s = per_car.get(c)
                v = math.nan if s is None else (s.spearman if numeric else s.correlation_ratio)
                row += f" {_num(v)} |"
            for c in cars:
                row += f" {_num(per_car[c].src) if c in per_car else '-'} |"
            for c in cars:
                row += f" {_num(per_car[c].elasticity) if c in per_car else '-'} |"
            lines.append(row)
        lines.append("")
        spread = _seed_spread(result, cars)
        if spread:
            lines += [
                "Irregularity seeds: the maximum depth varies across seeds by "
                + ", ".join(f"{v * 100:.1f} % ({c})" for c, v in spread.items())
                + " (coefficient of variation within each combination, mean): parameter "
                "effects smaller than this are within the noise of the realisation.",
                "",
            ]
        levels = _level_table(result, cars)
        if levels:
            lines += ["## Mean depth per listed value", ""] + levels + [""]
    lines += ["## Runs", ""]
    params = list(result.parameters)
    head = "| run | id | " + " | ".join(params) + (" | sample" if spec.monte_carlo else "")
    head += " | status | " + " | ".join(f"max depth {c} (mm)" for c in cars)
    head += " | mileage (km) | time (s) |"
    lines += [head, "|" + "---|" * (head.count("|") - 1)]
    limit = 200
    for r in result.records[:limit]:
        cells = [str(r.index), r.id] + [value_text(r.values.get(k)) for k in params]
        if spec.monte_carlo:
            cells.append(str(r.sample))
        cells.append(r.status)
        cells += [_mm(r.max_depth.get(c, math.nan)) for c in cars]
        km = min(r.mileage.values()) / 1e3 if r.mileage else math.nan
        cells.append(f"{km:.0f}" if math.isfinite(km) else "-")
        cells.append(f"{r.wall_time:.1f}" if math.isfinite(r.wall_time) else "-")
        lines.append("| " + " | ".join(cells) + " |")
    if n > limit:
        lines.append(f"\n({n - limit} more runs in summary.parquet and summary.csv.)")
    bad = [r for r in result.records if r.status in ("failed", "error", "stopped")]
    if bad:
        lines += ["", "## Failed and stopped runs", "", "| run | id | status | error | message |"]
        lines.append("|---|---|---|---|---|")
        for r in bad:
            msg = r.message.replace("|", "/").replace("\n", " ")
            lines.append(f"| {r.index} | {r.id} | {r.status} | {r.error_type or '-'} | {msg} |")
    if figures:
        lines += ["", "## Figures", ""] + [f"![{p.stem}]({p.name})" for p in figures]
    return "\n".join(lines) + "\n"


def _seed_spread(result: SweepResult, cars: Sequence[str]) -> dict[str, float]:
    if "track.seed" not in result.parameters:
        return {}
    others = [k for k in result.parameters if k != "track.seed"]
    out = {}
    for car in cars:
        groups: dict[tuple[str, ...], list[float]] = {}
        for r in result.records:
            if r.status == "done" and car in r.max_depth:
                key = tuple(repr(r.values.get(k)) for k in others)
                groups.setdefault(key, []).append(r.max_depth[car])
        cvs = [np.std(g) / np.mean(g) for g in groups.values() if len(g) > 1 and np.mean(g) > 0]
        if cvs:
            out[car] = float(np.mean(cvs))
    return out


def _level_table(result: SweepResult, cars: Sequence[str]) -> list[str]:
    lines = []
    done = [r for r in result.records if r.status == "done"]
    for p, values in result.spec.vary.items():
        lines += [
            f"| {p.key} | " + " | ".join(f"mean max depth {c} (mm)" for c in cars) + " | runs |",
            "|---|" + "---|" * (len(cars) + 1),
        ]
        for v in values:
            sel = [r for r in done if r.values.get(p.key) == v]
            means = [
                _mm(float(np.mean(d)))
                if (d := [r.max_depth[c] for r in sel if c in r.max_depth])
                else "-"
                for c in cars
            ]
            lines.append(f"| {value_text(v)} | " + " | ".join(means) + f" | {len(sel)} |")
        lines.append("")
    return lines[:-1]


# -- command line --------------------------------------------------------------------------


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``railwear sweep`` arguments to ``parser``."""
    parser.add_argument("spec", type=Path, help="sweep spec (TOML)")
    parser.add_argument("--scheduler", help="address of a running Dask scheduler")
    parser.add_argument(
        "--workers", type=_cli.positive_int, help="local cluster: worker processes (cores)"
    )
    parser.add_argument(
        "--threads",
        type=_cli.positive_int,
        help="threads per worker, and its rayon pool (local: 1)",
    )
    parser.add_argument("--serial", action="store_true", help="run here, one run at a time")
    parser.add_argument(
        "--shared-storage",
        action="store_true",
        default=None,
        help="the cluster's workers see --out at the same path (checkpoints there)",
    )
    parser.add_argument("--retry-failed", action="store_true", help="run failed runs again")
    parser.add_argument("--dry-run", action="store_true", help="check the spec, list its runs")
    parser.add_argument("--no-figures", action="store_true", help="no PNG figures")
    parser.add_argument("--out", type=Path, help="output folder (default: <spec name>-out)")


def main(args: argparse.Namespace) -> int:
    """Run ``railwear sweep`` with parsed arguments; return the exit code."""
    try:
        spec = SweepSpec.read(args.spec)
    except SpecError as exc:
        where = "" if str(exc).startswith(str(args.spec)) else f"{args.spec}: "
        return _cli.fail(PROG, f"{where}{exc}")
    out = args.out or Path(f"{args.spec.stem}-out")
    runs = spec.runs()
    if args.dry_run:
        print(f"{spec.name}: {len(runs)} runs")
        for line in spec.describe():
            print(f"  {line}")
        for r in runs:
            rec = _load_record(out, r)
            status = rec.status if rec is not None else "pending"
            values = ", ".join(f"{k} = {value_text(v)}" for k, v in r.values.items())
            print(f"  {r.index:4d} {r.id} {status:8s} {values}")
        return 0
    if args.serial and (args.scheduler or args.workers):
        return _cli.fail(PROG, "--serial runs here: --scheduler and --workers need Dask")
    backend = "serial" if args.serial else None
    if backend is None and not _dask_available():
        if args.scheduler or args.workers:
            return _cli.fail(PROG, _EXTRA)
        print(f"railwear: Dask is not installed ({_EXTRA}): running the sweep serially")
        backend = "serial"
    where = (
        "serially"
        if backend == "serial"
        else (
            f"on the Dask cluster at {args.scheduler}"
            if args.scheduler
            else "on a local Dask cluster"
        )
    )
    print(f"railwear sweep {spec.name}: {len(runs)} runs {where}, results in {out}")
    try:
        result = run_sweep(
            spec,
            out,
            backend=backend,
            scheduler=args.scheduler,
            workers=args.workers,
            threads_per_worker=args.threads,
            shared_storage=args.shared_storage,
            retry_failed=args.retry_failed,
            figures=not args.no_figures,
        )
    except RailwearError as exc:
        return _cli.fail(PROG, _cli.error_line(exc, {"out": "--out", "workers": "--workers"}))
    except KeyboardInterrupt:
        print(
            f"\nrailwear: interrupted; the finished runs are saved in {out / 'runs'}: the same "
            "command resumes (and skips them)",
            file=sys.stderr,
        )
        return 130
    counts = ", ".join(f"{result.count(s)} {s}" for s in STATUSES if result.count(s))
    print(f"{len(result.records)} runs: {counts} ({result.skipped} kept from before)")
    for key, per_car in ranking(sensitivities(result))[:10]:
        print(f"  {key:32s} " + "  ".join(f"{c}: {s.score:.2f}" for c, s in per_car.items()))
    print(f"wrote {out / 'summary.parquet'}, {out / 'summary.md'} and {out / 'runs'}")
    return 0 if result.complete else 1
