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

This module runs a sweep (:func:`run_sweep`, and the command ``railwear sweep``); the
parts it puts together are modules of their own: :mod:`railwear.sweep_spec` (the spec and
its runs), :mod:`railwear.sweep_backends` (where the runs execute: serially, on Dask),
:mod:`railwear.sweep_store` (the records of the runs, the result and their files),
:mod:`railwear.sweep_report` (``summary.md``), :mod:`railwear.analysis` (the sensitivities)
and :func:`railwear.sweep_plots.sweep_figures` (the figures).
"""

from __future__ import annotations

import argparse
import contextlib
import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from railwear import _cli, sweep_plots
from railwear.analysis import CARS, Sensitivity, ranking, sensitivities, value_text
from railwear.errors import InvalidArgumentError, RailwearError, SpecError
from railwear.progress import ProgressBar
from railwear.sweep_backends import (
    Outcomes,
    dask_available,
    dask_client,
    import_dask,
    local_cluster,
    rayon_plugin,
    run_cases_on_dask,
    run_cycles_on_dask,
    run_serially,
)
from railwear.sweep_parameters import Run
from railwear.sweep_report import summary_markdown
from railwear.sweep_spec import SweepSpec, load_spec
from railwear.sweep_store import (
    DASK_EXTRA,
    KEPT_STATUSES,
    STATUSES,
    RunRecord,
    SweepResult,
    load_record,
    save_record,
    write_spec,
    write_table,
    write_text_atomic,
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

#: The command's name in its error lines.
PROG = "railwear sweep"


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
        backend = "dask" if wants or dask_available() else "serial"
    if backend == "dask":
        import_dask()
    runs = spec.runs()
    folder = Path(out)
    (folder / "runs").mkdir(parents=True, exist_ok=True)
    write_spec(folder, spec, runs)
    records: list[RunRecord] = []
    pending: list[Run] = []
    for run in runs:
        rec = load_record(folder, run)
        if (
            rec is not None
            and rec.status in KEPT_STATUSES
            and not (retry_failed and rec.status == "failed")
        ):
            records.append(rec)
        else:
            records.append(RunRecord(run.index, run.id, dict(run.values), run.sample))
            pending.append(run)
    result = SweepResult(spec, folder, records, skipped=len(runs) - len(pending))
    write_table(folder, result)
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
                outcomes = run_serially(pending, folder)
            else:
                c, local = stack.enter_context(
                    dask_client(client, scheduler, workers, threads_per_worker)
                )
                if client is not None or scheduler is not None:
                    c.register_plugin(rayon_plugin(threads_per_worker))
                shared = local if shared_storage is None else shared_storage
                if spec.tasks == "cases":
                    outcomes = run_cases_on_dask(c, pending, folder, spec)
                else:
                    outcomes = run_cycles_on_dask(
                        c, pending, folder, spec, shared, threads_per_worker
                    )
            stack.callback(getattr(outcomes, "close", lambda: None))
            for run, outcome in outcomes:
                rec = RunRecord.from_outcome(run, outcome)
                save_record(folder, run, rec)
                records[run.index] = rec
                result.executed += 1
                write_table(folder, result)
                mm = ", ".join(
                    f"{car[0].upper()} {d * 1e3:.3f}" for car, d in rec.max_depth.items()
                )
                bar.update(ended(), _failed_note(failed(), f"last: {rec.status} {mm}".rstrip()))
                if callback is not None:
                    callback(rec, ended(), len(runs))
    except BaseException:
        bar.close()
        with contextlib.suppress(Exception):
            write_text_atomic(folder / "summary.md", summary_markdown(result, figures=()))
        raise
    figs = sweep_plots.sweep_figures(result) if figures else []
    write_text_atomic(folder / "summary.md", summary_markdown(result, figures=figs))
    return result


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
            rec = load_record(out, r)
            status = rec.status if rec is not None else "pending"
            values = ", ".join(f"{k} = {value_text(v)}" for k, v in r.values.items())
            print(f"  {r.index:4d} {r.id} {status:8s} {values}")
        return 0
    if args.serial and (args.scheduler or args.workers):
        return _cli.fail(PROG, "--serial runs here: --scheduler and --workers need Dask")
    backend = "serial" if args.serial else None
    if backend is None and not dask_available():
        if args.scheduler or args.workers:
            return _cli.fail(PROG, DASK_EXTRA)
        print(f"railwear: Dask is not installed ({DASK_EXTRA}): running the sweep serially")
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
