"""The Markdown report of a sweep (``summary.md``): runs, depths, sensitivity ranking.

:func:`summary_markdown` writes the sweep's result (:class:`railwear.sweep_store.SweepResult`)
as text: the base configuration and what is varied, the sensitivity ranking
(:mod:`railwear.analysis`), the spread over irregularity seeds, the mean depth per listed
value, the table of the runs and the failed ones, and links to the figures. Separate
from the store and the backends because it only reads a result: no file, no execution.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from railwear.analysis import CARS, ranking, sensitivities, value_text
from railwear.sweep_store import STATUSES, SweepResult

__all__ = ["summary_markdown"]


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
