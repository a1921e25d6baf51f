"""Figures (PNG) of a cycle's results, after the paper's Figs. 5, 7, 8, 9 and 12."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# plots.save by its module, as the tests catch the figures there.
from railwear import plots  # noqa: E402
from railwear.plots import CAR_COLOR, car_style, case_color, legend_right  # noqa: E402
from railwear.results import PAPER  # noqa: E402

if TYPE_CHECKING:
    from collections.abc import Mapping

    from railwear.results import CycleResult

__all__ = ["GEAR_PLOT", "cycle_figures"]


#: The gear indices: (scale to the plotted unit, unit, title).
GEAR_PLOT = {
    "mesh_force_std": (1e-3, "kN", "mesh force, standard deviation"),
    "dte_std": (1e6, "µm", "transmission error, standard deviation"),
    "stress_std": (1e-6, "MPa", "tooth contact stress, standard deviation"),
    "stress_max": (1e-6, "MPa", "tooth contact stress, largest"),
}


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
                ax.plot(s_mm, np.where(um > 0, um, np.nan), color=case_color(j), label=name)
        ax.set_yscale("log")
        if top > 0:
            ax.set_ylim(top * 1e-3, top * 2.0)
        # The padding leaves room for the flange-side mark between the axes and the title.
        ax.set_title(f"{car} car: wear per track case in the first step", fontsize=10, pad=14)
        ax.set_ylabel("depth (µm per 1000 km, log)")
        ax.set_xlabel("arc length along the wheel profile from the flange back (mm)")
        _mark_flange_side(ax, s_taping)
        ax.grid(True, which="both", alpha=0.25)
        legend_right(ax, fontsize=8, title="case")
    paths.append(plots.save(fig, out / "wear_per_case.png"))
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
                ls=car_style(car),
                label=f"{miles[pick] / 1e3:,.0f} km",
            )
        ax.set_title(f"{car} car: wear depth across the tread", fontsize=10, pad=14)
        ax.set_ylabel("wear depth (mm)")
        ax.set_xlabel("arc length along the wheel profile from the flange back (mm)")
        _mark_flange_side(ax, s_taping)
        ax.grid(True, alpha=0.3)
        legend_right(ax, fontsize=8, title="mileage")
    paths.append(plots.save(fig, out / "tread_wear.png"))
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
            ls=car_style(car),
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
    legend_right(ax, fontsize=8)
    paths.append(plots.save(fig, out / "max_depth.png"))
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
                color=case_color(j),
                ls=car_style(car),
                label=f"{car} car, {name}",
            )
    ax.set_title("Contact patch energy of the leading wheelset", fontsize=10)
    ax.set_xlabel("mileage (1000 km)")
    ax.set_ylabel("mean contact patch energy per wheel (J/m)")
    ax.set_ylim(bottom=0.0)
    ax.grid(True, alpha=0.3)
    legend_right(ax, fontsize=7, ncol=1)
    paths.append(plots.save(fig, out / "contact_energy.png"))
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
        paths.append(plots.save(fig, out / "gear_indices.png"))
    return paths
