"""Sensitivity of a sweep's wear depths to its varied parameters.

The statistics behind ``railwear sweep``'s ranking, table and figures: per car and
parameter, the Spearman rank correlation, the correlation ratio, standardised regression
coefficients and the elasticity of the largest wear depth (:func:`sensitivities`), and
their ranking (:func:`ranking`). Apart from the sweep's execution (:mod:`railwear.sweep`)
and its figures (:mod:`railwear.sweep_plots`), which both use it.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from railwear.sweep_store import RunRecord, SweepResult

__all__ = ["CARS", "Sensitivity", "ranking", "sensitivities", "value_text"]

#: The cars of a sweep, in the order of its tables and figures.
CARS = ("motor", "unpowered")


@dataclass(frozen=True)
class Sensitivity:
    """How the maximum wear depth of one car depends on one varied parameter.

    Attributes
    ----------
    parameter
        The parameter's key.
    car
        ``"motor"`` or ``"unpowered"``.
    numeric
        Whether the parameter is ordered numbers (else categories: names, seeds).
    spearman
        Spearman rank correlation of the depth with the parameter (numeric), else NaN.
    p_value
        Its two-sided p-value.
    correlation_ratio
        The correlation ratio eta: the root of the share of the depth's variance
        between the parameter's values (categories and listed values), else NaN.
    src
        Standardised regression coefficient in a linear fit of the depth on all
        parameters together (numeric ones; categories enter as indicators), NaN if the
        design does not allow the fit (e.g. ``mode = "zip"``).
    elasticity
        Normalised elasticity ``(dD/dx) x_mean / D_mean`` from the least-squares slope
        (numeric), else NaN.
    runs
        Completed runs it was computed on.

    """

    parameter: str
    car: str
    numeric: bool
    spearman: float
    p_value: float
    correlation_ratio: float
    src: float
    elasticity: float
    runs: int

    @property
    def score(self) -> float:
        """The ranking measure: ``|spearman|`` (numeric) or the correlation ratio."""
        v = abs(self.spearman) if self.numeric else self.correlation_ratio
        return v if math.isfinite(v) else 0.0


def sensitivities(result: SweepResult) -> list[Sensitivity]:
    """Return the sensitivity of each car's maximum depth to each varied parameter.

    Computed on the completed runs (``done``: a stopped cycle's depth is that of a
    shorter mileage). Also sets ``result.r2``.
    """
    from scipy import stats

    done = [r for r in result.records if r.status == "done"]
    cars = [c for c in CARS if any(c in r.max_depth for r in done)]
    numeric = [k for k in result.parameters if result.spec.is_numeric(k)]
    out = []
    for car in cars:
        runs = [r for r in done if car in r.max_depth]
        y = np.array([r.max_depth[car] for r in runs])
        categorical = [k for k in result.parameters if k not in numeric]
        src = _src(runs, numeric, categorical, y)
        result.r2[car] = src.pop("__r2__", math.nan)
        for key in result.parameters:
            is_num = key in numeric
            values = [r.values.get(key) for r in runs]
            rho = p = elasticity = math.nan
            if is_num and len(runs) >= 3:
                x = np.array(values, dtype=float)
                if np.ptp(x) > 0 and np.ptp(y) > 0:
                    with warnings.catch_warnings():
                        warnings.simplefilter("ignore")
                        res = stats.spearmanr(x, y)
                    rho, p = float(res.statistic), float(res.pvalue)
                    slope = float(np.polyfit(x, y, 1)[0])
                    if y.mean() != 0:
                        elasticity = slope * float(x.mean()) / float(y.mean())
            out.append(
                Sensitivity(
                    parameter=key,
                    car=car,
                    numeric=is_num,
                    spearman=rho,
                    p_value=p,
                    correlation_ratio=_correlation_ratio(values, y),
                    src=src.get(key, math.nan),
                    elasticity=elasticity,
                    runs=len(runs),
                )
            )
    return out


def _correlation_ratio(values: Sequence[object], y: np.ndarray) -> float:
    if y.size < 2:
        return math.nan
    total = float(((y - y.mean()) ** 2).sum())
    if total <= 0:
        return math.nan
    groups: dict[str, list[float]] = {}
    for v, d in zip(values, y, strict=True):
        groups.setdefault(repr(v), []).append(float(d))
    if len(groups) < 2:
        return math.nan
    between = sum(len(g) * (np.mean(g) - y.mean()) ** 2 for g in groups.values())
    return float(math.sqrt(between / total))


def _src(
    runs: Sequence[RunRecord], keys: Sequence[str], categorical: Sequence[str], y: np.ndarray
) -> dict[str, float]:
    """Standardised regression coefficients of ``y`` on the numeric parameters.

    The categorical parameters enter the linear fit as indicator columns (their first
    value the reference), so that the numeric parameters' coefficients are net of them;
    ``"__r2__"`` is the fit's R².
    """
    cols = []
    used = []
    for k in keys:
        x = np.array([r.values.get(k) for r in runs], dtype=float)
        if x.size and np.ptp(x) > 0:
            cols.append((x - x.mean()) / x.std())
            used.append(k)
    for k in categorical:
        labels = [repr(r.values.get(k)) for r in runs]
        for level in list(dict.fromkeys(labels))[1:]:
            ind = np.array([lab == level for lab in labels], dtype=float)
            cols.append(ind - ind.mean())
    n, p = y.size, len(cols)
    if not used or n < p + 2 or y.std() == 0:
        return {}
    a = np.column_stack(cols)
    if np.linalg.matrix_rank(a) < p:
        return {}
    z = (y - y.mean()) / y.std()
    coef, *_ = np.linalg.lstsq(a, z, rcond=None)
    resid = z - a @ coef
    r2 = 1.0 - float(resid @ resid) / float(z @ z)
    return {**{k: float(c) for k, c in zip(used, coef[: len(used)], strict=True)}, "__r2__": r2}


def ranking(sens: Sequence[Sensitivity]) -> list[tuple[str, dict[str, Sensitivity]]]:
    """Group ``sens`` by parameter ({car: sensitivity}), the most influential first."""
    by: dict[str, dict[str, Sensitivity]] = {}
    for s in sens:
        by.setdefault(s.parameter, {})[s.car] = s
    return sorted(by.items(), key=lambda kv: -max(s.score for s in kv[1].values()))


def value_text(v: object) -> str:
    """Return a varied parameter's value as the table and the figures print it."""
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, tuple):
        return "+".join(map(str, v))
    return "none" if v is None else str(v)
