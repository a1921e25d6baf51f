"""The store of a sweep: what is known of each run, the sweep's result, and their files.

A :class:`RunRecord` per run and the :class:`SweepResult` that holds them, and how they
are kept in the output folder (the layout is in :mod:`railwear.sweep`): ``sweep.json``,
each run's ``runs/<run_id>/run.json`` (read back by a restarted sweep, which keeps the
finished runs of the same configuration), and the summary table ``summary.csv`` and
``summary.parquet``, each written atomically (a temporary file, then a rename) so that an
interrupted sweep leaves no half-written file. Separate from the backends
(:mod:`railwear.sweep_backends`) because the store does not depend on where a run
executes, and from the report (:mod:`railwear.sweep_report`), which only reads it.
"""

from __future__ import annotations

import csv
import json
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from railwear._core import __version__
from railwear.analysis import CARS
from railwear.errors import MissingDependencyError
from railwear.sweep_parameters import Run, config_to_json
from railwear.sweep_spec import SweepSpec

__all__ = ["STATUSES", "RunRecord", "SweepResult"]

#: Run statuses: completed; ended early at the flange limits; a model error; any other
#: error (run again by a restarted sweep); not run yet.
STATUSES = ("done", "stopped", "failed", "error", "pending")
#: Statuses a restarted sweep keeps (``failed`` unless asked to retry).
KEPT_STATUSES = ("done", "stopped", "failed")
#: What to install for the Dask backend: the message when Dask distributed is missing.
DASK_EXTRA = (
    "the Dask backend needs the optional extra railwear[dask]: pip install 'railwear[dask]'"
)


# -- records -------------------------------------------------------------------------------


@dataclass
class RunRecord:
    """What is known of one run of a sweep.

    Attributes
    ----------
    index, id, values, sample
        As in :class:`railwear.sweep_parameters.Run`.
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


# -- the store -----------------------------------------------------------------------------


def run_folder(out: Path, run: Run) -> Path:
    """Return the folder of ``run``'s files in the sweep's folder ``out``.

    Parameters
    ----------
    out
        The sweep's folder.
    run
        The run.

    Returns
    -------
    Path
        ``out/runs/<run id>``.

    """
    return out / "runs" / run.id


def write_bytes_atomic(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` atomically: a temporary file beside it, then renamed.

    A reader sees the old file or the new one, never a part.

    Parameters
    ----------
    path
        The file.
    data
        Its bytes.

    """
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_bytes(data)
    os.replace(tmp, path)


def write_text_atomic(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` atomically (:func:`write_bytes_atomic`).

    Parameters
    ----------
    path
        The file.
    text
        Its text (UTF-8).

    """
    write_bytes_atomic(path, text.encode())


def load_record(out: Path, run: Run) -> RunRecord | None:
    """Return the stored record of ``run`` if it has one for the same configuration.

    Parameters
    ----------
    out
        The sweep's folder.
    run
        The run.

    Returns
    -------
    RunRecord or None
        None when there is no record, it cannot be read, or it is of another
        configuration.

    """
    path = run_folder(out, run) / "run.json"
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    if data.get("identity", data.get("config")) != json.loads(json.dumps(run.identity)):
        return None
    return RunRecord.from_outcome(run, data)


def save_record(out: Path, run: Run, record: RunRecord) -> None:
    """Write ``record`` as ``run``'s ``run.json`` (atomically), creating its folder.

    Parameters
    ----------
    out
        The sweep's folder.
    run
        The run.
    record
        Its record.

    """
    folder = run_folder(out, run)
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
    write_text_atomic(folder / "run.json", json.dumps(data, indent=1, allow_nan=True) + "\n")


def write_spec(out: Path, spec: SweepSpec, runs: Sequence[Run]) -> None:
    """Write the sweep's spec and its runs to ``out/sweep.json`` (atomically).

    Parameters
    ----------
    out
        The sweep's folder.
    spec
        The spec.
    runs
        Its runs.

    """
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
    write_text_atomic(out / "sweep.json", json.dumps(data, indent=1) + "\n")


def write_table(out: Path, result: SweepResult) -> None:
    """Write summary.csv and (with pyarrow) summary.parquet, atomically.

    Parameters
    ----------
    out
        The sweep's folder.
    result
        The sweep's result (its rows).

    """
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
        return all(r.status in KEPT_STATUSES for r in self.records)

    def rows(self) -> list[dict[str, object]]:
        """Return the summary table, one dict per run (SI units)."""
        mc = self.spec.monte_carlo is not None
        return [r.row(self.parameters, mc) for r in self.records]

    def dataframe(self) -> Any:
        """Return the summary table as a pandas DataFrame (needs pandas)."""
        try:
            import pandas as pd
        except ImportError as exc:
            raise MissingDependencyError(f"dataframe() needs pandas ({DASK_EXTRA})") from exc
        return pd.DataFrame(self.rows())

    def run_dir(self, index: int) -> Path:
        """Folder of run ``index`` (its ``cycle.nc`` and ``run.json``)."""
        return self.out / "runs" / self.records[index].id
