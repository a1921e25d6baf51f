"""Plots (matplotlib, PNG) of railwear results."""

from __future__ import annotations

import re
from pathlib import Path
from typing import TYPE_CHECKING, cast

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import numpy.typing as npt  # noqa: E402

from railwear.analysis import CARS, ranking, sensitivities, value_text  # noqa: E402
from railwear.results import PAPER  # noqa: E402

if TYPE_CHECKING:
    from collections.abc import Mapping

    from railwear.irregularities import IrregularitySpectrum
    from railwear.irregularity_records import SpectrumEstimate
    from railwear.results import CycleResult
    from railwear.sweep_store import SweepResult
    from railwear.vehicle import Car

__all__ = [
    "car_layout",
    "contact_geometry",
    "creep_force_curves",
    "cycle_figures",
    "drivetrain_response",
    "irregularity_spectra",
    "sweep_figures",
    "vehicle_runs",
]


def creep_force_curves(
    creepage: npt.NDArray[np.float64],
    curves: dict[str, npt.NDArray[np.float64]],
    mu_n: float,
    path: Path,
    *,
    title: str,
) -> Path:
    """Plot normalised creep force ``-F / (mu N)`` against creepage for several laws.

    Parameters
    ----------
    creepage
        Creepage values (x axis), dimensionless.
    curves
        Label -> force (N) at each creepage.
    mu_n
        Friction limit mu N, N, for the normalisation.
    path
        PNG file to write.
    title
        Plot title.

    Returns
    -------
    Path
        The file written.

    """
    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=120)
    for label, force in curves.items():
        ax.plot(creepage * 1e3, -np.asarray(force) / mu_n, label=label)
    ax.axhline(1.0, color="0.6", lw=0.8, ls=":")
    ax.set_xlabel("creepage (‰)")
    ax.set_ylabel("normalised creep force $-F/(\\mu N)$")
    ax.set_ylim(0.0, 1.15)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)
    return _save(fig, path)


def contact_geometry(
    y: npt.NDArray[np.float64],
    delta_r: npt.NDArray[np.float64],
    contact_angle_left: npt.NDArray[np.float64],
    wheel_y_left: npt.NDArray[np.float64],
    path: Path,
    *,
    title: str,
) -> Path:
    """Plot a contact table: rolling-radius difference, contact angle and contact position.

    Parameters
    ----------
    y
        Lateral displacements of the wheelset, m.
    delta_r
        Rolling-radius difference (left minus right), m.
    contact_angle_left
        Contact angle of the left wheel, rad.
    wheel_y_left
        Contact position on the left wheel profile, m.
    path
        PNG file to write.
    title
        Plot title.

    Returns
    -------
    Path
        The file written.

    """
    fig, axes = plt.subplots(3, 1, figsize=(7, 8), dpi=120, sharex=True)
    axes[0].plot(y * 1e3, delta_r * 1e3)
    axes[0].set_ylabel("Δr (mm)")
    axes[1].plot(y * 1e3, np.degrees(contact_angle_left))
    axes[1].set_ylabel("left contact angle (°)")
    axes[2].plot(y * 1e3, wheel_y_left * 1e3, ".", ms=2)
    axes[2].set_ylabel("left contact on wheel (mm)")
    axes[2].set_xlabel("lateral displacement y (mm)")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    axes[0].set_title(title)
    return _save(fig, path)


def drivetrain_response(
    time: npt.NDArray[np.float64],
    mesh_force: npt.NDArray[np.float64],
    dte: npt.NDArray[np.float64],
    stress_hertz: npt.NDArray[np.float64],
    mesh_frequency: float,
    path: Path,
    *,
    title: str,
) -> Path:
    """Plot a drive-train run: its time series and the mesh-force spectrum.

    Mesh force, DTE and contact stress over the last eight mesh periods, and the amplitude
    spectrum of the mesh force over the second half of the run with the mesh harmonics
    marked.

    Parameters
    ----------
    time
        Uniform sample times, s.
    mesh_force, dte, stress_hertz
        Mesh force (N), dynamic transmission error (m), Hertzian contact stress (Pa).
    mesh_frequency
        Mesh frequency, Hz (marked with its harmonics).
    path
        PNG file to write.
    title
        Plot title.

    Returns
    -------
    Path
        The file written.

    """
    fig, axes = plt.subplots(4, 1, figsize=(7, 9), dpi=120)
    window = time >= time[-1] - 8.0 / mesh_frequency
    t_ms = (time[window] - time[window][0]) * 1e3
    axes[0].plot(t_ms, mesh_force[window] / 1e3)
    axes[0].set_ylabel("mesh force (kN)")
    axes[1].plot(t_ms, dte[window] * 1e6)
    axes[1].set_ylabel("DTE (um)")
    axes[2].plot(t_ms, stress_hertz[window] / 1e6)
    axes[2].set_ylabel("contact stress (MPa)")
    axes[2].set_xlabel("time over the last 8 mesh periods (ms)")
    half = time >= time[0] + 0.5 * (time[-1] - time[0])
    f = mesh_force[half] - mesh_force[half].mean()
    spec = 2.0 * np.abs(np.fft.rfft(f)) / f.size
    freq = np.fft.rfftfreq(f.size, time[1] - time[0])
    axes[3].semilogy(freq / 1e3, np.maximum(spec, 1e-3))
    for k in range(1, 4):
        axes[3].axvline(k * mesh_frequency / 1e3, color="0.6", ls=":", lw=1)
    axes[3].set_xlim(0, min(freq[-1], 4.5 * mesh_frequency) / 1e3)
    axes[3].set_xlabel("frequency (kHz); dotted: mesh frequency and harmonics")
    axes[3].set_ylabel("mesh force amplitude (N)")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    axes[0].set_title(title)
    return _save(fig, path)


def vehicle_runs(
    runs: dict[
        str,
        tuple[
            npt.NDArray[np.float64],
            npt.NDArray[np.float64],
            npt.NDArray[np.float64],
            npt.NDArray[np.float64],
        ],
    ],
    path: Path,
    *,
    title: str,
) -> Path:
    """Plot car runs along the track.

    The leading wheelset's lateral displacement, and the leading outer wheel's vertical
    load and longitudinal creep force.

    Parameters
    ----------
    runs
        Per label: (position m, lateral displacement m, wheel load N, creep force N).
    path
        PNG file to write.
    title
        Plot title.

    Returns
    -------
    Path
        The file written.

    """
    fig, axes = plt.subplots(3, 1, figsize=(7, 8), dpi=120, sharex=True)
    for label, (s, y, q, fx) in runs.items():
        axes[0].plot(s, y * 1e3, label=label, lw=0.8)
        axes[1].plot(s, q / 1e3, label=label, lw=0.6)
        axes[2].plot(s, fx / 1e3, label=label, lw=0.6)
    axes[0].set_ylabel("wheelset 1 lateral (mm)")
    axes[1].set_ylabel("wheel load (kN)")
    axes[2].set_ylabel("longitudinal creep force (kN)")
    axes[2].set_xlabel("position of the car centre (m)")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    _legend_right(axes[0], fontsize=8)
    axes[0].set_title(title)
    return _save(fig, path)


#: Marker and colour of each body kind, colour of each element type in the car sketch.
BODY_STYLE = {
    "rigid": ("s", "tab:blue"),
    "wheelset": ("o", "black"),
    "axle_box": ("D", "tab:gray"),
    "spin": ("*", "tab:purple"),
}
ELEMENT_COLOR = {"spring": "tab:green", "damper": "tab:orange", "bump_stop": "tab:red"}


def car_layout(car: Car, path: Path) -> Path:
    """Sketch a car's topology: side view and plan view of its bodies and elements.

    Bodies are drawn at their centres (marker by kind, size by mass), each element at
    its place with thin lines to the centres of the two bodies it connects; wheels are
    drawn to scale in the side view.

    Parameters
    ----------
    car
        The car (:class:`railwear.vehicle.Car`).
    path
        PNG file to write.

    Returns
    -------
    Path
        The file written.

    """
    lay = car.layout()
    pos = lay.body_positions
    fig, axes = plt.subplots(
        2, 1, figsize=(10, 6.5), dpi=120, sharex=True, gridspec_kw={"height_ratios": [1, 1.4]}
    )
    heaviest = max(lay.body_masses) or 1.0
    for ax, k in ((axes[0], 2), (axes[1], 1)):
        for (ia, ib), ty, ends in zip(
            lay.element_bodies, lay.element_types, lay.element_ends, strict=True
        ):
            p = ends[0]
            color = ELEMENT_COLOR.get(ty, "k")
            for body in (ia, ib):
                ax.plot([pos[body, 0], p[0]], [pos[body, k], p[k]], color=color, lw=0.5, alpha=0.6)
            ax.plot(p[0], p[k], "|" if ty == "damper" else ".", color=color, ms=6)
        for i, (kind, m) in enumerate(zip(lay.body_kinds, lay.body_masses, strict=True)):
            marker, color = BODY_STYLE.get(kind, ("x", "k"))
            size = 4 + 14 * (m / heaviest) ** 0.5
            ax.plot(pos[i, 0], pos[i, k], marker, color=color, ms=size, mfc="none", mew=1.2)
        ax.grid(True, alpha=0.3)
    top = float(pos[:, 2].max())
    for i, kind in enumerate(lay.body_kinds):
        if kind == "wheelset":
            d = 2 * car.wheel_radius
            axes[0].add_patch(
                matplotlib.patches.Ellipse(
                    (pos[i, 0], pos[i, 2]), d, d, fill=False, lw=0.8, color="k"
                )
            )
        if kind in ("rigid", "wheelset") and "housing" not in lay.bodies[i]:
            axes[0].annotate(
                lay.bodies[i],
                (pos[i, 0], pos[i, 2]),
                fontsize=6,
                rotation=60,
                xytext=(3, 6),
                textcoords="offset points",
            )
    axes[0].axhline(0.0, color="k", lw=0.8)
    axes[0].set_ylim(-0.2, top + 1.2)
    axes[0].set_ylabel("height above rail (m)")
    axes[1].set_ylabel("lateral, left + (m)")
    axes[1].set_xlabel("forward of the car centre (m)")
    handles = [
        plt.Line2D([], [], color=c, marker=mk, ls="none", mfc="none", label=kind)
        for kind, (mk, c) in BODY_STYLE.items()
        if kind in lay.body_kinds
    ] + [
        plt.Line2D([], [], color=c, lw=1.0, label=ty)
        for ty, c in ELEMENT_COLOR.items()
        if ty in lay.element_types
    ]
    axes[0].legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    axes[0].set_title(
        f"{car.name}: {len(lay.bodies)} bodies, {car.dof} DOF, {len(lay.elements)} elements"
        + (f", {car.drives} drives" if car.drives else "")
    )
    return _save(fig, path)


#: Line style per car, colour per track case: the cars differ by style, the cases by
#: colour (tab10, fixed order), in every cycle figure.
CAR_STYLE = {"motor": "-", "unpowered": "--"}
CAR_COLOR = {"motor": "tab:red", "unpowered": "tab:blue"}
CASE_COLORS = ("tab:gray", "tab:red", "tab:orange", "tab:olive", "tab:green", "tab:blue")
#: The gear indices: (scale to the plotted unit, unit, title).
GEAR_PLOT = {
    "mesh_force_std": (1e-3, "kN", "mesh force, standard deviation"),
    "dte_std": (1e6, "µm", "transmission error, standard deviation"),
    "stress_std": (1e-6, "MPa", "tooth contact stress, standard deviation"),
    "stress_max": (1e-6, "MPa", "tooth contact stress, largest"),
}


def _style(car: str) -> str:
    return CAR_STYLE.get(car, ":")


def _case_color(j: int) -> str:
    return CASE_COLORS[j % len(CASE_COLORS)]


def _legend_right(ax: plt.Axes, **kw: object) -> None:
    """Put the legend beside the axes, outside the data."""
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, **kw)


def _mark_flange_side(ax: plt.Axes, s_taping_mm: float) -> None:
    """Mark the taping line and which end of the arc length is the flange."""
    ax.axvline(s_taping_mm, color="0.5", lw=0.8, ls=":")
    ax.annotate(
        "← flange   taping line   field side →",
        xy=(s_taping_mm, 1.0),
        xycoords=("data", "axes fraction"),
        ha="center",
        va="bottom",
        fontsize=7,
        color="0.35",
    )


def cycle_figures(
    result: CycleResult, out: Path, bounds: Mapping[str, CycleResult] | None = None
) -> list[Path]:
    """Write the figures of a cycle in the manner of the paper's Figs. 5, 7, 8, 9 and 12.

    Every figure has a title and its units; the cars differ by line style (motor solid,
    unpowered dashed), the track cases by colour; legends sit beside the data.

    Parameters
    ----------
    result
        The cycle (:func:`railwear.cycle.run_cycle`).
    out
        Folder for the PNG files.
    bounds
        Runs with the map's lower and upper coefficients (:func:`railwear.cycle.run_bounds`),
        drawn as dashed lines on the maximum depth.

    Returns
    -------
    list of Path
        The files written.

    """
    cfg = result.config
    s_mm = result.grid * 1e3
    new = result.profiles[cfg.cars[0]][0]
    # The arc length runs from the flange back (first point) to the field side.
    s_taping = float(np.interp(0.0, new.y, new.arc_length)) * 1e3
    paths = []
    # Fig. 5: wear per distance run on each case after the first step, on a log scale so
    # that the sharp curve (far the deepest) does not flatten the others.
    n = len(cfg.cars)
    fig, axes = plt.subplots(n, 1, figsize=(8.5, 3.3 * n), dpi=120, squeeze=False)
    for ax, car in zip(axes[:, 0], cfg.cars, strict=True):
        st = result.steps[car]
        top = 0.0
        if st and st[0].case_depth is not None:
            for j, (name, d) in enumerate(zip(result.cases, st[0].case_depth, strict=True)):
                um = np.asarray(d) * 1e9 * 1e3  # m per m -> um per 1000 km
                top = max(top, float(um.max()))
                ax.plot(s_mm, np.where(um > 0, um, np.nan), color=_case_color(j), label=name)
        ax.set_yscale("log")
        if top > 0:
            ax.set_ylim(top * 1e-3, top * 2.0)
        # The padding leaves room for the flange-side mark between the axes and the title.
        ax.set_title(f"{car} car: wear per track case in the first step", fontsize=10, pad=14)
        ax.set_ylabel("depth (µm per 1000 km, log)")
        ax.set_xlabel("arc length along the wheel profile from the flange back (mm)")
        _mark_flange_side(ax, s_taping)
        ax.grid(True, which="both", alpha=0.25)
        _legend_right(ax, fontsize=8, title="case")
    paths.append(_save(fig, out / "wear_per_case.png"))
    # Fig. 7: accumulated wear across the tread at marked mileages, per car.
    fig, axes = plt.subplots(n, 1, figsize=(8.5, 3.3 * n), dpi=120, squeeze=False)
    for ax, car in zip(axes[:, 0], cfg.cars, strict=True):
        total = result.total_depth(car)
        miles = np.array(result.mileage[car][1:])
        marks = [m for m in (3e7, 6e7, 9e7, 15e7, 18e7, 21e7) if miles.size and m <= miles[-1]]
        picks = sorted({int(np.argmin(np.abs(miles - m))) for m in marks}) or list(
            range(len(miles))
        )
        colors = plt.get_cmap("viridis")(np.linspace(0.0, 0.9, max(len(picks), 1)))
        for c, pick in zip(colors, picks, strict=False):
            ax.plot(
                s_mm,
                total[pick] * 1e3,
                color=c,
                ls=_style(car),
                label=f"{miles[pick] / 1e3:,.0f} km",
            )
        ax.set_title(f"{car} car: wear depth across the tread", fontsize=10, pad=14)
        ax.set_ylabel("wear depth (mm)")
        ax.set_xlabel("arc length along the wheel profile from the flange back (mm)")
        _mark_flange_side(ax, s_taping)
        ax.grid(True, alpha=0.3)
        _legend_right(ax, fontsize=8, title="mileage")
    paths.append(_save(fig, out / "tread_wear.png"))
    # Fig. 12: maximum depth against mileage, with the band of the map's lower and upper
    # coefficients.
    fig, ax = plt.subplots(figsize=(9.5, 4.4), dpi=120)
    for car in cfg.cars:
        total = result.total_depth(car)
        miles = np.array(result.mileage[car]) / 1e6
        color = CAR_COLOR.get(car)
        ax.plot(
            miles,
            np.concatenate([[0.0], total.max(axis=1) if total.size else []]) * 1e3,
            "o",
            ls=_style(car),
            ms=2.5,
            color=color,
            label=f"{car} car",
        )
        band = result.total_band(car)
        if band.size:
            lo, hi = (np.concatenate([[0.0], band[:, i].max(axis=1)]) * 1e3 for i in (0, 1))
            ax.fill_between(
                miles,
                lo,
                hi,
                color=color,
                alpha=0.18,
                lw=0,
                label=f"{car} car, band: map's lower to upper K",
            )
        for name, run in (bounds or {}).items():
            if car in run.steps and run.steps[car]:
                depth = np.concatenate([[0.0], run.total_depth(car).max(axis=1)])
                ax.plot(np.array(run.mileage[car]) / 1e6, depth * 1e3, ":", lw=1.2,
                        color=color, label=f"{car} car, run with the {name} K")  # fmt: skip
        paper = PAPER.get(f"max_depth_210k_{car}")
        # The paper's end points, where the run comes near them (not on quick runs).
        if isinstance(paper, float) and miles[-1] > 100.0:
            ax.plot([210.0], [paper * 1e3], "*", ms=11, color=color, label=f"paper, {car} car")
    ax.set_title(
        "Largest wear depth against mileage (band: the same contacts worn with the map's "
        "lower and upper K)",
        fontsize=9,
    )
    ax.set_xlabel("mileage (1000 km)")
    ax.set_ylabel("largest wear depth (mm)")
    ax.set_xlim(left=0.0)
    ax.set_ylim(bottom=0.0)
    ax.grid(True, alpha=0.3)
    _legend_right(ax, fontsize=8)
    paths.append(_save(fig, out / "max_depth.png"))
    # Fig. 8: contact patch energy per case against mileage: a colour per case, a line
    # style per car.
    fig, ax = plt.subplots(figsize=(8.5, 4.6), dpi=120)
    for car in cfg.cars:
        st = result.steps[car]
        if not st:
            continue
        e = np.array([x.energy for x in st])
        for j, name in enumerate(result.cases):
            ax.plot(
                np.array(result.mileage[car][1:]) / 1e6,
                e[:, j],
                color=_case_color(j),
                ls=_style(car),
                label=f"{car} car, {name}",
            )
    ax.set_title("Contact patch energy of the leading wheelset", fontsize=10)
    ax.set_xlabel("mileage (1000 km)")
    ax.set_ylabel("mean contact patch energy per wheel (J/m)")
    ax.set_ylim(bottom=0.0)
    ax.grid(True, alpha=0.3)
    _legend_right(ax, fontsize=7, ncol=1)
    paths.append(_save(fig, out / "contact_energy.png"))
    # Fig. 9: the gear indices' change from the first step (motor car), on an axis that
    # holds the paper's change, so that a change of a few tenths of a per cent does not
    # read as a trend.
    st = result.steps.get("motor", [])
    if st and st[0].gear:
        fig, axes = plt.subplots(2, 2, figsize=(9, 6.2), dpi=120)
        miles = np.array(result.mileage["motor"][1:]) / 1e6
        for ax, (k, (scale, unit, title)) in zip(axes.ravel(), GEAR_PLOT.items(), strict=True):
            values = np.array([np.mean(x.gear[k]) for x in st])
            change = 100.0 * (values / values[0] - 1.0)
            ax.plot(miles, change, "o-", ms=2.5, color=CAR_COLOR["motor"], label="railwear")
            paper = PAPER["gear_increase_percent"][k]
            ax.plot([210.0], [paper], "*", ms=11, color="k", label="paper, 21e4 km")
            lim = max(abs(paper), float(np.abs(change).max())) * 1.15
            ax.set_ylim(-lim, lim)
            ax.axhline(0.0, color="0.5", lw=0.8)
            ax.set_title(f"{title}\nfirst step {values[0] * scale:.4g} {unit}", fontsize=9)
            ax.set_ylabel("change from the first step (%)")
            ax.set_xlabel("mileage (1000 km)")
            ax.grid(True, alpha=0.3)
        axes[0, 0].legend(fontsize=8, loc="lower left")
        fig.suptitle("Gear transmission of the motor car as the wheels wear", fontsize=10)
        paths.append(_save(fig, out / "gear_indices.png"))
    return paths


def _slug(key: str) -> str:
    return re.sub(r"[^A-Za-z0-9]+", "_", key).strip("_")


def sweep_figures(result: SweepResult) -> list[Path]:
    """Write a sweep's depth-against-parameter figures and its sensitivity ranking (PNG).

    One figure per varied parameter, maximum wear depth of both cars against it (runs
    stopped early hollow; the mean per listed value joined), and ``sensitivity.png``.
    Returns the paths written, in ``result.out``.
    """
    shown = [r for r in result.records if r.status in ("done", "stopped") and r.max_depth]
    if not shown:
        return []
    cars = [c for c in CARS if any(c in r.max_depth for r in shown)]
    style = {"motor": ("o", "C0"), "unpowered": ("s", "C1")}
    paths = []
    for p in result.spec.parameters:
        key = p.key
        numeric = result.spec.is_numeric(key)
        fig, ax = plt.subplots(figsize=(6.4, 4.0), dpi=110)
        if numeric:

            def pos(v: object) -> float:
                return float(cast(float, v))  # a numeric parameter's value
        else:
            cats = list(dict.fromkeys(value_text(r.values.get(key)) for r in shown))

            def pos_category(v: object, cats: list[str] = cats) -> float:
                return float(cats.index(value_text(v)))

            pos = pos_category

            ax.set_xticks(range(len(cats)), cats, rotation=30 if len(cats) > 4 else 0)
        for car in cars:
            marker, color = style[car]
            for status, fill in (("done", color), ("stopped", "none")):
                pts = [
                    (pos(r.values.get(key)), r.max_depth[car] * 1e3)
                    for r in shown
                    if r.status == status and car in r.max_depth
                ]
                if pts:
                    x, y = np.array(pts).T
                    label = f"{car} car" + (" (stopped early)" if status == "stopped" else "")
                    ax.plot(x, y, marker, ls="", color=color, mfc=fill, alpha=0.75, label=label)
            levels = result.spec.vary.get(p) if p in result.spec.vary else None
            if levels is not None or key == "track.seed":
                groups: dict[float, list[float]] = {}
                for r in shown:
                    if r.status == "done" and car in r.max_depth:
                        groups.setdefault(pos(r.values.get(key)), []).append(r.max_depth[car])
                if len(groups) > 1:
                    xs = sorted(groups)
                    ax.plot(xs, [np.mean(groups[x]) * 1e3 for x in xs], "-", color=color, lw=1)
        ax.set_xlabel(key)
        ax.set_ylabel("maximum wear depth (mm)")
        ax.set_title(f"{result.spec.name}: maximum wear depth against {key}", fontsize=9)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        path = result.out / f"depth_vs_{_slug(key)}.png"
        fig.savefig(path)
        plt.close(fig)
        paths.append(path)
    ranked = ranking(sensitivities(result))
    if ranked:
        fig, ax = plt.subplots(figsize=(6.4, 1.2 + 0.45 * len(ranked)), dpi=110)
        h = 0.8 / max(len(cars), 1)
        for i, car in enumerate(cars):
            ys = np.arange(len(ranked)) + (i - (len(cars) - 1) / 2) * h
            scores = [per[car].score if car in per else 0.0 for _, per in ranked]
            ax.barh(ys, scores, height=h, color=style[car][1], label=f"{car} car")
        ax.set_yticks(range(len(ranked)), [k for k, _ in ranked])
        ax.invert_yaxis()
        ax.set_xlim(0, 1)
        ax.set_xlabel("|Spearman rho| (numbers) or correlation ratio (categories)")
        ax.set_title(f"{result.spec.name}: sensitivity of the maximum wear depth", fontsize=9)
        ax.grid(True, axis="x", alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        path = result.out / "sensitivity.png"
        fig.savefig(path)
        plt.close(fig)
        paths.append(path)
    return paths


def irregularity_spectra(
    estimate: SpectrumEstimate,
    spectra: Mapping[str, IrregularitySpectrum],
    path: Path,
    *,
    title: str | None = None,
) -> Path:
    """Plot a record's estimated PSDs against built-in spectra, one panel per component.

    Log-log PSD (mm^2/(rad/m), one-sided in angular wavenumber) against wavelength; the
    wavelengths outside the estimate's valid band are shaded.

    Parameters
    ----------
    estimate
        From :func:`railwear.irregularity_records.estimate_spectra`.
    spectra
        Label -> spectrum to compare with (e.g. ``{"TB/T 3352": china_ballastless()}``).
    path
        PNG file to write.
    title
        Figure title (default: the estimate's source).

    Returns
    -------
    Path
        The file written.

    """
    from railwear.irregularities import COMPONENTS

    names = {
        "vertical": "longitudinal level",
        "alignment": "alignment",
        "cross_level": "cross level",
        "gauge": "gauge",
    }
    w = estimate.wavenumber
    lam = 2.0 * np.pi / w
    lo, hi = estimate.wavelength_range
    fig, axes = plt.subplots(2, 2, figsize=(10, 7.5), dpi=120, sharex=True)
    valid = (lam >= lo) & (lam <= hi)
    for ax, comp in zip(axes.ravel(), COMPONENTS, strict=True):
        est = estimate.psd[comp] * 1e6
        ax.loglog(lam, est, color="k", lw=0.8, label="record (Welch)")
        shown = [est[valid]]
        for j, (label, spectrum) in enumerate(spectra.items()):
            ref = np.asarray(spectrum.psd(comp, w)) * 1e6
            shown.append(ref[valid])
            ax.loglog(
                lam,
                ref,
                color=_case_color(j + 1),
                ls=("--", "-.", ":")[j % 3],
                lw=1.4,
                label=label,
            )
        ax.axvspan(lam.min(), lo, color="0.85", zorder=0)
        ax.axvspan(hi, lam.max(), color="0.85", zorder=0)
        ax.set_xlim(lam.min(), lam.max())
        # The valid band's values set the scale: the top from all, the bottom from the
        # spectra (a record's PSD falls to rounding noise beyond the band it holds).
        top = np.concatenate(shown)
        low = np.concatenate(shown[1:]) if len(shown) > 1 else np.percentile(shown[0], 5)
        top, low = top[top > 0], np.atleast_1d(low)[np.atleast_1d(low) > 0]
        if top.size and low.size:
            ax.set_ylim(low.min() / 30.0, top.max() * 10.0)
        ax.invert_xaxis()
        ax.set_title(names[comp])
        ax.set_ylabel("PSD (mm²/(rad/m))")
        ax.grid(True, which="both", alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("wavelength (m); shaded: outside the estimate's band")
    axes[0, 0].legend(loc="lower left", fontsize=8)
    fig.suptitle(title or f"Irregularity spectra of {estimate.source or 'a record'}")
    return _save(fig, path)


def _save(fig: plt.Figure, path: Path) -> Path:
    """Lay out, write the PNG (creating its folder) and close the figure."""
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return path
