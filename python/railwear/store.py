"""Where a cycle's results go: its output folder, with the checkpoint and the results file.

A :class:`Store` is a folder. Every mileage step is appended to its checkpoint (the
cycle's configuration once, then one file per step, each written once through a
temporary file and a rename: a step is never half written and the history is never
rewritten); a cycle run again with the same configuration and store resumes from the
last step and ends with the same result. At the end the store holds the results file
``cycle.nc`` (:func:`railwear.results.write`). The folder is made by the first
checkpoint: a run refused or interrupted before its first step leaves nothing behind.
"""

from __future__ import annotations

import json
import os
import zipfile
from collections.abc import Callable
from pathlib import Path

import numpy as np

from railwear import results
from railwear.config import Cycle
from railwear.errors import InvalidArgumentError
from railwear.profiles import Profile
from railwear.results import CycleResult, StepResult

__all__ = ["CHECKPOINT", "RESULTS", "Store"]

#: The checkpoint's folder inside the store.
CHECKPOINT = "checkpoint"
#: The results file inside the store.
RESULTS = "cycle.nc"


class Store:
    """A cycle's output folder.

    Parameters
    ----------
    folder
        The folder; made by the first step's checkpoint.

    Raises
    ------
    InvalidArgumentError
        ``folder`` exists and is not a folder.

    """

    def __init__(self, folder: str | os.PathLike[str]) -> None:
        self.folder = Path(folder)
        if self.folder.exists() and not self.folder.is_dir():
            raise InvalidArgumentError(
                f"{self.folder} exists and is not a folder: give a folder for the results",
                argument="out",
            )

    def __repr__(self) -> str:
        return f"Store({str(self.folder)!r})"

    @property
    def checkpoint(self) -> Path:
        """The checkpoint's folder."""
        return self.folder / CHECKPOINT

    @property
    def results_file(self) -> Path:
        """The results file (NetCDF), written at the end of a run."""
        return self.folder / RESULTS

    def steps(self) -> int:
        """Return how many mileage steps the checkpoint holds (0 if none)."""
        return sum(1 for _ in self.checkpoint.glob("step-*.npz"))

    def resume(self, result: CycleResult) -> None:
        """Load the checkpoint's steps into ``result`` if it belongs to the same cycle.

        Raises
        ------
        InvalidArgumentError
            The checkpoint belongs to another cycle, is unreadable, or lacks a step.

        """
        old = self.folder / "checkpoint.npz"
        if old.exists():
            raise InvalidArgumentError(
                f"{old} is the checkpoint of an earlier railwear version, which cannot "
                "resume here: use another --out or delete it",
                argument="out",
            )
        where = self.checkpoint
        config = where / "config.json"
        if not config.exists():
            return
        try:
            # A checkpoint written before the cycle was composed holds the flat fields.
            written = Cycle.from_written(json.loads(config.read_text()))
        except InvalidArgumentError as exc:
            raise InvalidArgumentError(
                f"{config}: {exc}: use another --out or delete the folder", argument="out"
            ) from exc
        except (OSError, ValueError, AttributeError, TypeError) as exc:
            raise InvalidArgumentError(
                f"{config} is not a readable railwear checkpoint ({type(exc).__name__}): use "
                "another --out or delete the folder",
                argument="out",
            ) from exc
        if written.resolved().to_dict() != result.config.resolved().to_dict():
            raise InvalidArgumentError(
                f"{where} belongs to another configuration: use another --out or delete it",
                argument="out",
            )
        files = sorted(where.glob("step-*.npz"))
        for k, path in enumerate(files, start=1):
            if path.name != f"step-{k:05d}.npz":
                raise InvalidArgumentError(
                    f"{where} lacks step {k} (found {path.name}): use another --out or delete it",
                    argument="out",
                )
            try:
                _load_step(path, result)
            except (OSError, ValueError, KeyError, zipfile.BadZipFile) as exc:
                raise InvalidArgumentError(
                    f"{path} is not a readable railwear checkpoint step "
                    f"({type(exc).__name__}): delete it and the steps after it to resume from "
                    "the step before, or use another --out",
                    argument="out",
                ) from exc

    def append(self, result: CycleResult) -> None:
        """Append ``result``'s last step to the checkpoint."""
        where = self.checkpoint
        where.mkdir(parents=True, exist_ok=True)
        config = where / "config.json"
        if not config.exists():
            text = json.dumps(result.config.written(), sort_keys=True)
            _atomic(config, lambda tmp: tmp.write_text(text))
        cars = result.config.cars
        k = max(len(result.steps[c]) for c in cars)
        data: dict[str, np.ndarray] = {"stopped": np.array(result.stopped)}
        for car in cars:
            if len(result.steps[car]) != k:
                continue  # a car whose profile failed in this step has no step k
            st, p = result.steps[car][-1], result.profiles[car][-1]
            data[f"{car}/mileage"] = np.array(result.mileage[car][-1])
            data[f"{car}/profile_y"], data[f"{car}/profile_z"] = np.asarray(p.y), np.asarray(p.z)
            data[f"{car}/depth"], data[f"{car}/energy"] = st.depth, st.energy
            if st.case_depth is not None:
                data[f"{car}/case_depth"] = st.case_depth
            if st.region_depth is not None:
                data[f"{car}/region_depth"] = st.region_depth
            for name, v in st.gear.items():
                data[f"{car}/gear/{name}"] = np.asarray(v)

        def save(tmp: Path) -> None:
            with open(tmp, "wb") as f:
                # numpy's stub types savez's allow_pickle keyword as bool, which any
                # **dict of arrays fails to match; the keys here are car/field names.
                np.savez(f, **data)  # type: ignore[arg-type]

        _atomic(where / f"step-{k:05d}.npz", save)

    def write(self, result: CycleResult) -> Path:
        """Write the results file and return its path."""
        self.folder.mkdir(parents=True, exist_ok=True)
        return results.write(result, self.results_file)


def _atomic(path: Path, write: Callable[[Path], object]) -> None:
    """Write ``path`` through a temporary file and a rename (never half a file)."""
    tmp = path.with_name(path.name + ".tmp")
    write(tmp)
    os.replace(tmp, path)


def _load_step(path: Path, result: CycleResult) -> None:
    new = result.profiles[result.config.cars[0]][0]
    with np.load(path, allow_pickle=False) as d:
        for car in result.config.cars:
            if f"{car}/mileage" not in d.files:
                continue
            gear_keys = [k.split("/")[-1] for k in d.files if k.startswith(f"{car}/gear/")]
            mileage = float(d[f"{car}/mileage"])
            result.steps[car].append(
                StepResult(
                    mileage,
                    d[f"{car}/depth"],
                    d[f"{car}/energy"],
                    {k: d[f"{car}/gear/{k}"] for k in gear_keys},
                    d[f"{car}/case_depth"] if f"{car}/case_depth" in d.files else None,
                    d[f"{car}/region_depth"] if f"{car}/region_depth" in d.files else None,
                )
            )
            result.mileage[car].append(mileage)
            result.profiles[car].append(
                Profile(
                    d[f"{car}/profile_y"],
                    d[f"{car}/profile_z"],
                    "wheel",
                    new.name,
                    "worn (from the checkpoint)",
                )
            )
        result.stopped = str(d["stopped"])
