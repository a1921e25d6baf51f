"""Figures (PNG) of a sweep: the maximum wear depth against each parameter, the ranking."""

from __future__ import annotations

import re
from pathlib import Path
from typing import TYPE_CHECKING, cast

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from railwear.analysis import CARS, ranking, sensitivities, value_text  # noqa: E402

if TYPE_CHECKING:
    from railwear.sweep_store import SweepResult

__all__ = ["sweep_figures"]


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
