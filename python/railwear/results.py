"""A cycle's results: per car and mileage step, in memory and as one NetCDF file.

:class:`CycleResult` holds what a run produced (profiles, wear and indices per step, per
car, each step a :class:`StepResult`); :func:`write` puts it in a self-describing file.

Written with :mod:`scipy.io` (NetCDF 3, classic format; opens in xarray, ncdump, Panoply,
MATLAB) after the CF conventions where they apply: every dimension has its coordinate
variable, ``car`` (``motor``, ``unpowered``), ``step`` (0 for the new wheel, then the end
of every mileage step; the mileage itself is the auxiliary coordinate ``mileage``), ``s``
(the wear grid along the wheel profile's arc length), ``y`` (a fixed lateral grid for the
profiles), ``case`` (``tangent``, ``R3000``, ...), ``bound`` (``lower``, ``upper``) and
``region`` (``K1`` to ``K4``); names are character arrays marked UTF-8, so that xarray
decodes them to strings and ``ds.sel(car="motor", case="R3000")`` works. Every variable
has ``units`` and ``long_name`` (CF has no standard names for wheel wear). The full
configuration (JSON), every car parameter as run and the software versions are global
attributes.
"""

from __future__ import annotations

import json
import math
import os
import platform
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypedDict, cast

import numpy as np
import numpy.typing as npt
from scipy.io import netcdf_file

from railwear import car_model, wear
from railwear._core import __version__
from railwear.config import FIELD_WEAR_SCALES, Cycle
from railwear.errors import InvalidArgumentError
from railwear.profiles import Profile

if TYPE_CHECKING:
    from collections.abc import Mapping

__all__ = [
    "GEAR_INDICES",
    "PAPER",
    "PROFILE_Y",
    "CycleResult",
    "StepResult",
    "read",
    "summary_markdown",
    "write",
]

#: Lateral grid of the profiles in the file, m: from the built-in wheels' flange back
#: (-70 mm) to 60 mm field-side of the taping line, every 0.25 mm.
PROFILE_Y = np.round(np.arange(-0.070, 0.060 + 1e-9, 2.5e-4), 10)
#: Gear indices stored per step and case (motor car).
GEAR_INDICES = ("mesh_force_std", "dte_std", "stress_std", "stress_max")

FloatArray = npt.NDArray[np.float64]


class _PaperResults(TypedDict):
    max_depth_210k_motor: float
    max_depth_210k_unpowered: float
    motor_deeper_percent: float
    mean_creep_force_motor: float
    gear_increase_percent: dict[str, float]


#: The paper's results (Wang et al., "Wheel wear analysis of motor and unpowered car of a
#: high-speed train", Sec. 3: maximum depths after 210,000 km, Figs. 7 and 12; the gear
#: indices' change over the cycle, Fig. 9).
PAPER: _PaperResults = {
    "max_depth_210k_motor": 0.85e-3,
    "max_depth_210k_unpowered": 0.67e-3,
    "motor_deeper_percent": 26.9,
    "mean_creep_force_motor": 3.3e3,
    "gear_increase_percent": {
        "mesh_force_std": 39.8,
        "dte_std": 31.6,
        "stress_std": 39.0,
        "stress_max": 10.1,
    },
}


@dataclass(frozen=True)
class StepResult:
    """What one mileage step produced for one car.

    Attributes
    ----------
    mileage
        Mileage at the end of the step, m.
    depth
        Wear depth of the step over the arc-length grid, m (smoothed, as applied).
    energy
        Mean contact patch energy per wheel of the leading wheelset, per case, N (Eq. 4),
        over the samples in contact.
    gear
        Motor car: per-case gear statistics averaged over the drives (mesh force std,
        DTE std, contact-stress std, max contact stress); empty for the unpowered car.
    case_depth
        Wear depth per metre of running on each case's transition and curve (shape
        (cases, grid)), m/m, before weighting and smoothing.
    region_depth
        Archard: the step's wear depth per region of the map (K1 to K4) with K = 1 and
        without the wear scale (shape (4, grid)), m, on the same contacts as ``depth``:
        any map with the same boundaries, and any scale, follows from it linearly (the
        band of the coefficients, the calibration per region). None for T-gamma.

    """

    mileage: float
    depth: FloatArray
    energy: FloatArray
    gear: dict[str, FloatArray] = field(default_factory=dict)
    case_depth: FloatArray | None = None
    region_depth: FloatArray | None = None

    def depth_with(self, law: wear.JendelMap, scale: float = 1.0) -> FloatArray:
        """Return the step's depth on the same contacts with the map ``law``, times ``scale``.

        Raises
        ------
        InvalidArgumentError
            The step has no region depths (T-gamma law).

        """
        if self.region_depth is None:
            raise InvalidArgumentError("the T-gamma law has no wear-map regions", argument="law")
        k, _, _, _ = law._args()
        return scale * (np.asarray(k) @ self.region_depth)


@dataclass
class CycleResult:
    """A cycle's results: profiles, wear and indices per step, per car."""

    config: Cycle
    grid: FloatArray
    cases: tuple[str, ...]
    mileage: dict[str, list[float]]
    profiles: dict[str, list[Profile]]
    steps: dict[str, list[StepResult]]
    stopped: str = ""

    @property
    def status(self) -> str:
        """Return how the cycle ended: why it stopped, ``"completed"``, or how far it got."""
        if self.stopped:
            return self.stopped
        reached = min(self.mileage[c][-1] for c in self.config.cars)
        total = self.config.total_distance
        if reached >= total - 1e-6:
            return "completed"
        return (
            f"incomplete: {reached / 1e3:.0f} of {total / 1e3:.0f} km (run again with the "
            "same configuration and folder to go on)"
        )

    def total_depth(self, car: str) -> FloatArray:
        """Accumulated wear depth of ``car`` after each step (shape (steps, grid)), m."""
        d = np.array([s.depth for s in self.steps[car]])
        return np.cumsum(d, axis=0) if d.size else np.zeros((0, self.grid.size))

    def total_band(self, car: str) -> FloatArray:
        """Return the band of :meth:`total_depth` (shape (steps, 2, grid): lower, upper), m.

        Each step's lower and upper depth comes from the contacts of the profile worn with
        the median coefficients: a first-order band, which leaves out how a shallower or
        deeper wear would have changed the contact on later steps.
        """
        steps = self.steps[car]
        if not steps or any(s.region_depth is None for s in steps):
            return np.zeros((0, 2, self.grid.size))
        bounds = (wear.JendelMap.lower(), wear.JendelMap.upper())
        scale = self.config.wear_scale()
        band = [[s.depth_with(m, scale) for m in bounds] for s in steps]
        return np.cumsum(np.array(band), axis=0)


def write(result: CycleResult, path: str | Path) -> Path:
    """Write ``result`` to ``path`` (NetCDF 3) and return the path."""
    path = Path(path)
    cfg = result.config
    cars = list(cfg.cars)
    n_step = max(len(result.mileage[c]) for c in cars)
    n_case = len(result.cases)
    nan = np.nan
    mileage = np.full((len(cars), n_step), nan)
    depth = np.full((len(cars), n_step, result.grid.size), nan)
    prof = np.full((len(cars), n_step, PROFILE_Y.size), nan)
    energy = np.full((len(cars), n_step, n_case), nan)
    max_band = np.full((len(cars), n_step, 2), nan)
    regions = np.full((len(cars), n_step, 4, result.grid.size), nan)
    gear = {k: np.full((n_step, n_case), nan) for k in GEAR_INDICES}
    for i, car in enumerate(cars):
        m = result.mileage[car]
        mileage[i, : len(m)] = m
        total = result.total_depth(car)
        depth[i, 0] = 0.0
        depth[i, 1 : 1 + total.shape[0]] = total
        band = result.total_band(car)
        if band.size:
            max_band[i, 0] = 0.0
            max_band[i, 1 : 1 + band.shape[0]] = band.max(axis=2)
        steps = result.steps[car]
        if steps and all(st.region_depth is not None for st in steps):
            regions[i, 0] = 0.0
            regions[i, 1 : 1 + len(steps)] = np.cumsum([st.region_depth for st in steps], axis=0)
        for k, p in enumerate(result.profiles[car]):
            inside = (PROFILE_Y >= p.y[0]) & (PROFILE_Y <= p.y[-1])
            prof[i, k, inside] = p.z_at(PROFILE_Y[inside])
        for k, st in enumerate(result.steps[car]):
            energy[i, k + 1] = st.energy
            for name in GEAR_INDICES:
                if name in st.gear:
                    gear[name][k + 1] = st.gear[name]
    with netcdf_file(path, "w", version=2) as f:
        f.Conventions = "CF-1.8"
        f.title = "railwear re-profiling cycle"
        f.source = f"railwear {__version__}, Python {platform.python_version()}"
        f.software = f.source
        f.references = (
            "Wang et al., Wheel wear analysis of motor and unpowered car of a high-speed train"
        )
        f.cars = ",".join(cars)
        f.cases = ",".join(result.cases)
        f.configuration = json.dumps(cfg.written())
        # Every number of each car's preset as run (defaults and the cycle's overrides).
        f.car_parameters = json.dumps(
            {c: car_model.Car.load(c, cfg.car_parameters.get(c)).parameters() for c in cars}
        )
        f.stopped = result.status
        f.createDimension("step", n_step)
        f.createDimension("s", result.grid.size)
        f.createDimension("y", PROFILE_Y.size)

        def names(dim: str, values: list[str], long: str) -> None:
            """Write a dimension and its coordinate variable of names (UTF-8 characters)."""
            f.createDimension(dim, len(values))
            width = max(len(v.encode()) for v in values)
            f.createDimension(f"{dim}_strlen", width)
            v = f.createVariable(dim, "c", (dim, f"{dim}_strlen"))
            v[:] = np.array([np.frombuffer(n.encode().ljust(width, b"\0"), "S1") for n in values])
            v.long_name = long
            v._Encoding = "utf-8"

        names("car", cars, "car of the train")
        names("case", list(result.cases), "track case of the line")
        names("bound", ["lower", "upper"], "bound of the wear map's coefficients")
        names("region", ["K1", "K2", "K3", "K4"], "region of Jendel's wear map")

        def var(
            name: str, dims: tuple[str, ...], data: FloatArray, units: str, long: str, **attrs: str
        ) -> None:
            v = f.createVariable(name, "d", dims)
            v[:] = data
            v.units = units
            v.long_name = long
            for key, value in attrs.items():
                setattr(v, key, value)
            v._FillValue = nan

        st = f.createVariable("step", "i", ("step",))
        st[:] = np.arange(n_step, dtype=np.int32)
        st.long_name = "mileage step (0: the new wheel; k: the end of the k-th step)"
        st.units = "1"
        var("s", ("s",), result.grid, "m", "arc length along the new wheel profile")
        var("y", ("y",), PROFILE_Y, "m", "wheel profile lateral coordinate from the taping line")
        on_steps = {"coordinates": "mileage"}
        var("mileage", ("car", "step"), mileage, "m", "mileage at the end of each step")
        var("wear_depth", ("car", "step", "s"), depth, "m", "accumulated wear depth", **on_steps)
        var(
            "max_depth",
            ("car", "step"),
            np.nanmax(depth, axis=2),
            "m",
            "largest accumulated wear depth over the profile",
            **on_steps,
        )
        var(
            "max_depth_band",
            ("car", "step", "bound"),
            max_band,
            "m",
            "largest wear depth with the wear map's lower and upper coefficients (first order: "
            "the median run's contacts)",
            **on_steps,
        )
        var(
            "region_depth",
            ("car", "step", "region", "s"),
            regions,
            "m",
            "accumulated wear depth per region of the wear map with K = 1 and no wear scale",
            **on_steps,
        )
        var(
            "profile_z",
            ("car", "step", "y"),
            prof,
            "m",
            "wheel profile height above the taping line",
            **on_steps,
        )
        var(
            "contact_energy",
            ("car", "step", "case"),
            energy,
            "J m-1",
            "mean contact patch energy per wheel of the leading wheelset "
            "(|Fx xi| + |Fy eta| + |Mz phi|)",
            **on_steps,
        )
        gear_long = {
            "mesh_force_std": ("N", "standard deviation of the gear mesh force"),
            "dte_std": ("m", "standard deviation of the dynamic transmission error"),
            "stress_std": ("Pa", "standard deviation of the Hertzian tooth contact stress"),
            "stress_max": ("Pa", "largest Hertzian tooth contact stress"),
        }
        for name in GEAR_INDICES:
            unit, long = gear_long[name]
            var(
                f"gear_{name}",
                ("step", "case"),
                gear[name],
                unit,
                f"{long} (motor car, {'largest' if name == 'stress_max' else 'mean'} over "
                "its drives)",
            )
    return path


def read(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Read a results file into a dict of numpy arrays and its attributes."""
    with netcdf_file(path, "r", mmap=False) as f:
        out: dict[str, Any] = {}
        for k, v in f.variables.items():
            data = np.array(v[:])
            # Name coordinates (car, case, bound, region) as lists of strings.
            out[k] = (
                [b"".join(row).decode().rstrip("\0") for row in data]
                if data.dtype.kind == "S"
                else data
            )
        for key in ("cars", "cases", "configuration", "car_parameters", "software", "stopped"):
            raw = getattr(f, key)
            out[key] = raw.decode() if isinstance(raw, bytes) else raw
    out["cars"] = str(out["cars"]).split(",")
    out["cases"] = str(out["cases"]).split(",")
    out["configuration"] = json.loads(str(out["configuration"]))
    out["car_parameters"] = json.loads(str(out["car_parameters"]))
    return out


def _scale_line(scale: float, contact_model: str) -> str:
    """Say what the wear scale is and where it comes from."""
    if scale == FIELD_WEAR_SCALES.get(contact_model):
        return (
            f"Wear scale {scale:.4g}: FITTED (with the {contact_model} contact) to the tread "
            "wear rate of Chinese EMUs on lines "
            "of the paper's kind, 0.0325 mm per 10,000 km, the mean of the cars (Hou, Liu, "
            "Hu, Railway Sciences 2022, doi 10.1108/RS-04-2022-0019; `railwear calibrate "
            "field`); not fitted to the paper, whose depths stay checks."
        )
    if scale == 1.0:
        return "Wear scale 1: Jendel's coefficients as published (uncalibrated)."
    return f"Wear scale {scale:.4g}: as configured (not the field calibration)."


def summary_markdown(result: CycleResult, bounds: Mapping[str, CycleResult] | None = None) -> str:
    """Return a Markdown summary of a cycle beside the paper's numbers.

    ``bounds``, the runs with the map's lower and upper coefficients
    (:func:`railwear.cycle.run_bounds`), add their depths.
    """
    cfg = result.config
    line = "the paper's Table 1" if cfg.line in (None, "paper") else cfg.line
    tr = cfg.track
    irregularities = (
        f"{tr.spectrum} irregularities x {tr.irregularity_scale:g} (seed {tr.seed})"
        if tr.irregularity_record is None
        else f"measured irregularities {tr.irregularity_record}"
    )
    lines = [
        "# railwear cycle summary",
        "",
        f"Cars: {', '.join(cfg.cars)}; {cfg.step_rule()} up to "
        f"{cfg.total_distance / 1e3:.0f} km; line: {line} "
        f"({', '.join(result.cases)}); {irregularities}; {cfg.wheel_profile} wheels on "
        f"{cfg.track.rail_profile} rails "
        + (
            f"at 1:{1 / math.tan(cfg.track.rail_inclination):.0f}"
            if cfg.track.rail_inclination
            else "upright"
        )
        + ", flange back "
        f"{cfg.flange_back * 1e3:.1f} mm; {cfg.contact_model} contact; slip model "
        f"{cfg.wear.slip_model}; wear map: {cfg.wear.coefficients}."
        + "".join(
            f" {car} car parameters changed: "
            + ", ".join(f"{k} = {v:g}" for k, v in sorted(ov.items()))
            + "."
            for car, ov in cfg.car_parameters.items()
            if ov
        ),
        "",
        _scale_line(cfg.wear_scale(), cfg.contact_model),
        "",
        f"Ended: {result.status}.",
        "",
        "| car | mileage (km) | max wear depth (mm) "
        "| first-order band: map's lower to upper K (mm) | uncalibrated (mm) "
        "| mean rate (mm per 10,000 km) | paper after 210,000 km (mm) |",
        "|---|---|---|---|---|---|---|",
    ]
    depth = {}
    for car in cfg.cars:
        total = result.total_depth(car)
        d = float(total[-1].max()) if total.size else 0.0
        depth[car] = d
        band = result.total_band(car)
        lo, hi = (float(band[-1, i].max()) * 1e3 for i in (0, 1)) if band.size else (d, d)
        # The keys max_depth_210k_<car> hold floats (None for a car the paper lacks).
        paper = cast(float | None, PAPER.get(f"max_depth_210k_{car}"))
        ref = f"{paper * 1e3:.2f}" if paper else "-"
        runs = [
            float(bounds[n].total_depth(car)[-1].max()) * 1e3
            for n in ("lower", "upper")
            if bounds and n in bounds and bounds[n].steps.get(car)
        ]
        full = f"; runs {runs[0]:.3f} to {runs[1]:.3f}" if len(runs) == 2 else ""
        km = result.mileage[car][-1] / 1e3
        rate = d * 1e3 / km * 1e4 if km > 0 else float("nan")
        lines.append(
            f"| {car} | {km:.0f} | {d * 1e3:.3f} | {lo:.3f} to {hi:.3f}{full} "
            f"| {d * 1e3 / cfg.wear_scale():.3g} | {rate:.4f} | {ref} |"
        )
    lines += [
        "",
        "First-order band: the same contacts worn with every region of Jendel's map at its "
        "lower and its upper coefficient (`railwear cycle --band` adds runs whose profiles "
        "evolve with them: 'runs'). "
        "Uncalibrated: the same contacts worn with Jendel's coefficients as published (the "
        "depth over the wear scale, first order: the profile would have worn otherwise). "
        "Field: Chinese EMUs wear their treads 0.03 to 0.035 mm per 10,000 km on lines of "
        "the paper's kind (Hou, Liu, Hu 2022); the paper measured 0.28 to 0.79 mm.",
    ]
    if "motor" in depth and "unpowered" in depth and depth["unpowered"] > 0:
        ratio = 100 * (depth["motor"] / depth["unpowered"] - 1)
        lines += [
            "",
            f"Motor car deeper than unpowered car by {ratio:.1f} % "
            f"(paper: {PAPER['motor_deeper_percent']} %; not fitted).",
        ]
    steps = result.steps.get("motor", [])
    if len(steps) >= 2 and steps[0].gear:
        lines += ["", "| gear index (motor car) | first step | last step | change | paper |"]
        lines.append("|---|---|---|---|---|")
        for k in GEAR_INDICES:
            a, b = float(np.mean(steps[0].gear[k])), float(np.mean(steps[-1].gear[k]))
            change = 100 * (b / a - 1) if a else float("nan")
            paper = PAPER["gear_increase_percent"][k]
            lines.append(f"| {k} | {a:.4g} | {b:.4g} | {change:+.1f} % | +{paper} % |")
    return "\n".join(lines) + "\n"
