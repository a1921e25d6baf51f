"""Calibration of the wear law to measured wheel wear: one wear-scale factor, or one per region.

Jendel's coefficients come from pin-on-disc tests; wear prediction practice scales them to
what a fleet's wheels lose in service. This module fits that factor openly, from

- measured maximum tread depths at mileages (per car, or for the fleet),
- measured tread wear rates (mm per 10,000 km, per car or for the fleet), or
- measured worn profiles at mileages, in any supported profile format,

against a cycle run (a :class:`~railwear.results.CycleResult` or its ``cycle.nc``). The run's
depths are used without its own ``wear_scale`` (Archard is linear in K, and the contacts do
not depend on it), so the factor is relative to the law as published. The fit is linear:
it keeps the run's contacts, which a run at the fitted factor would change a little (the
worn shape moves the contact); the calibrated run itself shows by how much.

The model is ``measured = c * simulated``; weighted least squares (weights from the stated
uncertainties, else equal; a profile counts as one observation spread over its points),
with the factor's standard error from the stated uncertainties and the scatter of the
residuals. With ``per_region``, one factor per region of the map the run reached: possible
only where the data separate the regions (enough independent observations, a design
matrix far from singular), refused otherwise. ``holdout`` fits on the earliest part of the
observations and predicts the rest, the check of a calibration that is not the fit itself.

The default cycle's factors (:data:`railwear.config.FIELD_WEAR_SCALES`, one per contact
model) are fitted to field
data that are not the paper's: the measured tread wear rates of Chinese EMUs
(:data:`railwear.wear_measurements.CHINESE_EMU_FIELD`). The observations are
:class:`~railwear.wear_measurements.Measurement` (:mod:`railwear.wear_measurements` reads them).
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, cast

import numpy as np
import numpy.typing as npt

from railwear.config import Cycle
from railwear.errors import InvalidArgumentError
from railwear.wear_measurements import Measurement

if TYPE_CHECKING:
    from railwear.results import CycleResult

__all__ = [
    "Calibration",
    "Simulated",
    "fit",
]

FloatArray = npt.NDArray[np.float64]
#: Largest slope of the new profile where a measured profile is compared (the tread; the
#: flange root and face are steeper): a radial difference there is wear, not a shift.
TREAD_SLOPE = 0.2


# -- what the cycle predicts -----------------------------------------------------------------


@dataclass(frozen=True)
class Simulated:
    """What a cycle run predicts, without its wear scale.

    Attributes
    ----------
    cars
        The cars of the run.
    mileage
        Per car, the mileage after each step, starting at 0, m.
    depth
        Per car, the accumulated wear depth after each step on the arc-length grid (shape
        (steps + 1, grid)), m, divided by the run's ``wear_scale``.
    regions
        Per car, the same per region of the map with K = 1 (shape (steps + 1, 4, grid)),
        or None (T-gamma law).
    map_k
        The run's map coefficients K1..K4 (depth = sum_r K_r regions_r), or None.
    y, profile_z
        The lateral grid of the stored profiles (m) and, per car, the profile height after
        each step on it (shape (steps + 1, y)), m.
    wear_scale
        The run's own factor (removed from ``depth``).
    source
        Where the run comes from.
    contact_model
        The run's contact model: a scale fitted on it holds for that model only.

    """

    cars: tuple[str, ...]
    mileage: dict[str, FloatArray]
    depth: dict[str, FloatArray]
    regions: dict[str, FloatArray] | None
    map_k: tuple[float, float, float, float] | None
    y: FloatArray
    profile_z: dict[str, FloatArray]
    wear_scale: float
    source: str = ""
    contact_model: str = "hertz"

    @classmethod
    def from_file(cls, path: str | os.PathLike[str]) -> Simulated:
        """Read a cycle's results file (``cycle.nc``)."""
        from railwear import results, wear

        try:
            d = results.read(path)
        except (OSError, ValueError, KeyError, TypeError) as exc:
            raise InvalidArgumentError(
                f"{path} is not a readable railwear results file ({exc})", argument="results"
            ) from exc
        raw = dict(d["configuration"])
        if "wear" not in raw:
            # Written before the cycle was composed: the flat fields, and before the
            # calibration no wear scale (the law as published).
            raw.setdefault("wear_scale", 1.0)
        cfg = Cycle.from_written(raw)
        scale = cfg.wear_scale()
        cars: tuple[str, ...] = tuple(d["cars"])
        mileage: dict[str, FloatArray] = {}
        depth: dict[str, FloatArray] = {}
        regions: dict[str, FloatArray] = {}
        prof: dict[str, FloatArray] = {}
        for i, car in enumerate(cars):
            ok = np.isfinite(d["mileage"][i])
            mileage[car] = d["mileage"][i][ok]
            depth[car] = d["wear_depth"][i][ok] / scale
            prof[car] = d["profile_z"][i][ok]
            if "region_depth" in d and np.all(np.isfinite(d["region_depth"][i][ok])):
                regions[car] = d["region_depth"][i][ok]
        archard = cfg.wear.law == "archard"
        k = getattr(wear.JendelMap, cfg.wear.coefficients)().k if archard else None
        return cls(
            cars=cars,
            mileage=mileage,
            depth=depth,
            regions=regions if archard and len(regions) == len(cars) else None,
            map_k=k,
            y=d["y"],
            profile_z=prof,
            wear_scale=scale,
            source=str(path),
            contact_model=cfg.contact_model,
        )

    @classmethod
    def from_result(cls, result: CycleResult) -> Simulated:
        """Take a :class:`~railwear.results.CycleResult` in memory."""
        from railwear import results, wear

        cfg = result.config
        scale = cfg.wear_scale()
        mileage: dict[str, FloatArray] = {}
        depth: dict[str, FloatArray] = {}
        regions: dict[str, FloatArray] = {}
        prof: dict[str, FloatArray] = {}
        for car in cfg.cars:
            total = result.total_depth(car)
            zero = np.zeros((1, total.shape[1]))
            mileage[car] = np.asarray(result.mileage[car], dtype=np.float64)
            depth[car] = np.vstack([zero, total]) / scale
            steps = result.steps[car]
            if steps and all(s.region_depth is not None for s in steps):
                cum = np.cumsum([s.region_depth for s in steps], axis=0)
                regions[car] = np.concatenate([np.zeros((1, *cum.shape[1:])), cum])
            prof[car] = np.array(
                [np.interp(results.PROFILE_Y, p.y, p.z) for p in result.profiles[car]]
            )
        archard = cfg.wear.law == "archard"
        return cls(
            cars=tuple(cfg.cars),
            mileage=mileage,
            depth=depth,
            regions=regions if archard and len(regions) == len(cfg.cars) else None,
            map_k=getattr(wear.JendelMap, cfg.wear.coefficients)().k if archard else None,
            y=results.PROFILE_Y,
            profile_z=prof,
            wear_scale=scale,
            contact_model=cfg.contact_model,
            source="a cycle in memory",
        )

    def _cars(self, car: str | None) -> tuple[str, ...]:
        if car is None:
            return self.cars
        if car not in self.cars:
            raise InvalidArgumentError(
                f"a measurement of the {car} car, which the run does not have "
                f"({', '.join(self.cars)})",
                argument="measured",
            )
        return (car,)

    def _at(self, car: str, mileage: float, what: FloatArray) -> FloatArray:
        m = self.mileage[car]
        if not 0.0 <= mileage <= m[-1] * (1 + 1e-9):
            raise InvalidArgumentError(
                f"a measurement at {mileage / 1e3:.0f} km is beyond the run "
                f"({m[-1] / 1e3:.0f} km of the {car} car): run the cycle that far",
                argument="measured",
            )
        k = int(np.clip(np.searchsorted(m, mileage), 1, m.size - 1))
        f = (mileage - m[k - 1]) / (m[k] - m[k - 1])
        return (1 - f) * what[k - 1] + f * what[k]

    def rows(self, meas: Measurement) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Return the observation rows of ``meas``: measured, simulated, regions.

        Each is an array over the measurement's points (one point for a depth or rate, the
        worn part of the tread for a profile); ``regions`` has a column per map region (the
        simulated value of each region with its K; NaN without region depths).
        """
        cars = self._cars(meas.car)
        nan4 = np.full(4, np.nan)

        def regions_at(car: str, mileage: float, index: int | None) -> FloatArray:
            if self.regions is None or self.map_k is None:
                return nan4
            r = self._at(car, mileage, self.regions[car])
            col = r[:, index] if index is not None else r.max(axis=1)
            return np.asarray(self.map_k) * col

        if meas.kind == "depth":
            sims, regs = [], []
            for car in cars:
                d = self._at(car, meas.mileage, self.depth[car])
                i = int(np.argmax(d))
                sims.append(d[i])
                regs.append(regions_at(car, meas.mileage, i))
            return np.array([meas.value]), np.array([np.mean(sims)]), np.mean(regs, axis=0)[None]
        if meas.kind == "rate":
            sims, regs = [], []
            for car in cars:
                end = float(self.mileage[car][-1])
                d = self.depth[car][-1]
                i = int(np.argmax(d))
                sims.append(d[i] / end)
                regs.append(regions_at(car, end, i) / end)
            return np.array([meas.value]), np.array([np.mean(sims)]), np.mean(regs, axis=0)[None]
        # A worn profile: the radial depth over the tread against the simulated one.
        worn = meas.profile
        assert worn is not None
        new = {c: self.profile_z[c][0] for c in cars}
        sim = np.mean([new[c] - self._at(c, meas.mileage, self.profile_z[c]) for c in cars], 0)
        y = self.y
        base = np.mean([new[c] for c in cars], axis=0)
        # The tread only, the part around the taping line flatter than TREAD_SLOPE: on the
        # flange a radial difference is a lateral shift times a steep slope, not wear.
        flat = np.abs(np.gradient(base, y)) < TREAD_SLOPE
        steep = np.flatnonzero(~flat)
        centre = int(np.argmin(np.abs(y)))
        lo = steep[steep < centre].max(initial=-1) + 1
        hi = steep[steep > centre].min(initial=y.size)
        tread = np.zeros(y.shape, dtype=bool)
        tread[lo:hi] = True
        inside = tread & np.isfinite(sim) & (y >= worn.y[0]) & (y <= worn.y[-1])
        measured = np.full(y.shape, np.nan)
        measured[inside] = base[inside] - worn.z_at(y[inside])
        top = float(np.nanmax(sim[inside], initial=0.0))
        if not top > 0:
            raise InvalidArgumentError(
                f"the run shows no wear on the tread where {meas.label} is measured",
                argument="results",
            )
        # The band the run wears (a tenth of its largest depth and more): outside it a
        # measured profile differs from the new one by its resampling and alignment more
        # than by wear.
        use = inside & (sim > 0.1 * top)
        no_regions = np.full((int(use.sum()), 4), np.nan)
        return measured[use], sim[use], no_regions


# -- the fit ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class Calibration:
    """A fitted wear scale.

    Attributes
    ----------
    wear_scale
        The factor on the wear law's coefficients (``Cycle.wear.scale``).
    uncertainty
        Its standard uncertainty (NaN where one observation without a stated uncertainty
        leaves it unknown).
    region_scale
        With ``per_region``, one factor per region K1..K4 (NaN for a region the run did not
        reach), and their standard uncertainties.
    residuals
        Measured minus fitted, per observation: m for depths, m/m for rates, the RMS over the
        points (m) for a profile.
    relative_residuals
        The residuals over the measured values (for a profile, over its largest depth).
    observations
        What was fitted (labels).
    holdout
        The check: fitted on the earliest ``fit_on`` observations, the rest predicted
        (``predicted``), with their relative errors; None with fewer than two observations.
    simulated
        Where the simulated depths come from, and the run's own scale.
    fitted_to
        A line naming the data.
    contact_model
        The contact model of the run it was fitted on (``railwear cycle --calibration``
        refuses it for a cycle with another; files without it were fitted on Hertz runs).

    """

    wear_scale: float
    uncertainty: float
    region_scale: tuple[tuple[float, ...], tuple[float, ...]] | None
    residuals: tuple[float, ...]
    relative_residuals: tuple[float, ...]
    observations: tuple[str, ...]
    holdout: dict[str, object] | None
    simulated: str
    fitted_to: str
    notes: tuple[str, ...] = field(default_factory=tuple)
    contact_model: str = "hertz"

    def to_file(self, path: str | os.PathLike[str]) -> Path:
        """Write the calibration as JSON (``railwear cycle --calibration`` reads it)."""
        path = Path(path)
        path.write_text(json.dumps(asdict(self), indent=2) + "\n")
        return path

    @classmethod
    def from_file(cls, path: str | os.PathLike[str]) -> Calibration:
        """Read a calibration written by :meth:`to_file`."""
        try:
            d = json.loads(Path(path).read_text())
            scale = float(d["wear_scale"])
        except (OSError, ValueError, KeyError, TypeError) as exc:
            raise InvalidArgumentError(
                f"{path} is not a railwear calibration file ({exc})", argument="calibration"
            ) from exc
        if not (math.isfinite(scale) and scale > 0):
            raise InvalidArgumentError(
                f"{path}: wear_scale {scale!r} must be > 0", argument="calibration"
            )
        region = d.get("region_scale")
        return cls(
            wear_scale=scale,
            uncertainty=float(d.get("uncertainty", math.nan)),
            region_scale=cast(
                tuple[tuple[float, ...], tuple[float, ...]] | None,
                tuple(tuple(x) for x in region) if region else None,
            ),
            residuals=tuple(d.get("residuals", ())),
            relative_residuals=tuple(d.get("relative_residuals", ())),
            observations=tuple(d.get("observations", ())),
            holdout=d.get("holdout"),
            simulated=str(d.get("simulated", "")),
            fitted_to=str(d.get("fitted_to", "")),
            notes=tuple(d.get("notes", ())),
            contact_model=str(d.get("contact_model", "hertz")),
        )

    def report(self) -> str:
        """Return a short text report: the factor, its uncertainty, residuals, the check."""
        lines = [f"wear scale {self.wear_scale:.4g} +- {self.uncertainty:.2g} (1 sigma)"]
        lines.append(f"fitted to: {self.fitted_to}")
        lines.append(f"against: {self.simulated}, contact model {self.contact_model}")
        if self.region_scale is not None:
            k, u = self.region_scale
            lines.append(
                "per region K1..K4: "
                + ", ".join(f"{a:.4g} +- {b:.2g}" for a, b in zip(k, u, strict=True))
            )
        for label, rel in zip(self.observations, self.relative_residuals, strict=True):
            lines.append(f"  residual {100 * rel:+.1f} %  {label}")
        if self.holdout:
            h = self.holdout
            errs = ", ".join(f"{100 * e:+.1f} %" for e in cast(list[float], h["errors"]))
            lines.append(
                f"check: fitted on the first {h['fit_on']} observations (scale "
                f"{h['wear_scale']:.4g}), the other {h['predicted']} predicted within {errs}"
            )
        lines += list(self.notes)
        return "\n".join(lines)


def _solve(
    rows: Sequence[tuple[FloatArray, FloatArray, FloatArray]],
    sigma: Sequence[float | None],
    per_region: bool,
) -> tuple[FloatArray, FloatArray, list[float]]:
    """Weighted least squares over observations; return (coefficients, std errors, chi2s)."""
    ys, xs, ws = [], [], []
    for (meas, sim, regs), s in zip(rows, sigma, strict=True):
        n = meas.size
        weight = (1.0 / n) * (1.0 / s**2 if s else 1.0)  # a profile is one observation
        ys.append(meas)
        xs.append(regs if per_region else sim[:, None])
        ws.append(np.full(n, weight))
    y, x, w = np.concatenate(ys), np.vstack(xs), np.concatenate(ws)
    sw = np.sqrt(w)
    coef, *_ = np.linalg.lstsq(x * sw[:, None], y * sw, rcond=None)
    cov = np.linalg.pinv((x * w[:, None]).T @ x)
    resid = y - x @ coef
    dof = len(rows) - x.shape[1]
    stated = all(s for s in sigma)
    chi2 = float((w * resid**2).sum())
    if stated:
        # Stated uncertainties, inflated by the scatter where the residuals exceed them.
        scale = max(1.0, chi2 / dof) if dof > 0 else 1.0
    else:
        scale = chi2 / dof if dof > 0 else math.nan
    err = np.sqrt(np.diag(cov) * scale)
    return coef, err, [chi2]


def fit(
    simulated: Simulated,
    measured: Sequence[Measurement],
    *,
    per_region: bool = False,
    holdout: float | None = 0.5,
) -> Calibration:
    """Fit the wear scale of ``simulated`` to ``measured``.

    Parameters
    ----------
    simulated
        The cycle run (:meth:`Simulated.from_file` or :meth:`Simulated.from_result`).
    measured
        The observations (:func:`railwear.wear_measurements.read_measurements`,
        :data:`railwear.wear_measurements.CHINESE_EMU_FIELD`).
    per_region
        Also fit one factor per region of the map (refused where the data do not separate
        the regions).
    holdout
        Fraction of the observations (the earliest by mileage) to fit on for the check;
        the rest are predicted. None: no check.

    Returns
    -------
    Calibration

    Raises
    ------
    InvalidArgumentError
        No observation, an observation beyond the run, data that do not separate the
        regions (with ``per_region``), a run without wear.

    """
    obs = list(measured)
    if not obs:
        raise InvalidArgumentError("no measurements to fit", argument="measured")
    rows = [simulated.rows(m) for m in obs]
    for m, (_, sim, _) in zip(obs, rows, strict=True):
        if not np.any(sim > 0):
            raise InvalidArgumentError(
                f"the run shows no wear where {m.label} is measured", argument="results"
            )
    sigma = [m.uncertainty for m in obs]
    coef, err, _ = _solve(rows, sigma, per_region=False)
    scale, unc = float(coef[0]), float(err[0])
    resid, rel = [], []
    for m, (y, x, _) in zip(obs, rows, strict=True):
        r = y - scale * x
        if m.kind == "profile":
            resid.append(float(np.sqrt(np.mean(r**2))))
            rel.append(resid[-1] / float(np.abs(y).max()))
        else:
            resid.append(float(r[0]))
            rel.append(float(r[0] / y[0]) if y[0] else math.nan)
    notes = []
    if not math.isfinite(unc):
        notes.append("the uncertainty is unknown: one observation without a stated uncertainty")
    region = None
    if per_region:
        region = _fit_regions(simulated, rows, sigma)
    check = _holdout(simulated, obs, rows, holdout) if holdout is not None else None
    if check is None and holdout is not None:
        notes.append("no held-out check: it needs at least two observations")
    if abs(scale / simulated.wear_scale - 1) > 0.2:
        notes.append(
            f"the run was made with wear scale {simulated.wear_scale:g}: the fitted "
            f"{scale:.3g} keeps its contacts; run the cycle with it (--wear-scale "
            f"{scale:.3g}) to let the worn shape follow"
        )
    labels = tuple(m.label for m in obs)
    return Calibration(
        wear_scale=scale,
        uncertainty=unc,
        region_scale=region,
        residuals=tuple(resid),
        relative_residuals=tuple(rel),
        observations=labels,
        holdout=check,
        simulated=f"{simulated.source} (its wear scale {simulated.wear_scale:g} removed)",
        fitted_to="; ".join(dict.fromkeys(labels)),
        notes=tuple(notes),
        contact_model=simulated.contact_model,
    )


def _fit_regions(
    simulated: Simulated,
    rows: Sequence[tuple[FloatArray, FloatArray, FloatArray]],
    sigma: Sequence[float | None],
) -> tuple[tuple[float, ...], tuple[float, ...]]:
    if simulated.regions is None:
        raise InvalidArgumentError(
            "the run has no region depths (T-gamma law, or an old results file): fit one factor",
            argument="per_region",
        )
    if any(not np.all(np.isfinite(r[2])) for r in rows):
        raise InvalidArgumentError(
            "profile measurements fit one factor only (the regions are not kept per profile point)",
            argument="per_region",
        )
    x = np.vstack([r[2] for r in rows])
    # A region that gives less than 1 % of some observation's depth cannot be fitted.
    share = np.abs(x) / np.abs(x).sum(axis=1, keepdims=True)
    used = np.flatnonzero(share.max(axis=0) > 0.01)
    reduced = [(r[0], r[1], r[2][:, used]) for r in rows]
    xu = x[:, used]
    cond = np.linalg.cond(xu / np.linalg.norm(xu, axis=0)) if xu.shape[0] >= used.size else np.inf
    if len(rows) <= used.size or not cond < 30.0:
        raise InvalidArgumentError(
            f"the data do not separate the map's regions: {len(rows)} observations for "
            f"{used.size} regions reached (condition {cond:.3g}); fit one factor",
            argument="per_region",
        )
    coef, err, _ = _solve(reduced, sigma, per_region=True)
    k, u = np.full(4, math.nan), np.full(4, math.nan)
    k[used], u[used] = coef, err
    return tuple(k.tolist()), tuple(u.tolist())


def _holdout(
    simulated: Simulated,
    obs: Sequence[Measurement],
    rows: Sequence[tuple[FloatArray, FloatArray, FloatArray]],
    fraction: float,
) -> dict[str, object] | None:
    if not 0.0 < fraction < 1.0:
        raise InvalidArgumentError(
            f"`holdout` must be a fraction in (0, 1), not {fraction!r}", argument="holdout"
        )
    if len(obs) < 2:
        return None
    order = sorted(range(len(obs)), key=lambda i: (np.nan_to_num(obs[i].mileage, nan=np.inf), i))
    n_fit = min(len(obs) - 1, max(1, round(fraction * len(obs))))
    first, rest = order[:n_fit], order[n_fit:]
    coef, _, _ = _solve([rows[i] for i in first], [obs[i].uncertainty for i in first], False)
    scale = float(coef[0])
    errors = []
    for i in rest:
        y, x, _ = rows[i]
        if obs[i].kind == "profile":
            errors.append(float(np.sqrt(np.mean((scale * x - y) ** 2)) / np.abs(y).max()))
        else:
            errors.append(float((scale * x[0] - y[0]) / y[0]))
    return {
        "fit_on": n_fit,
        "predicted": len(rest),
        "wear_scale": scale,
        "errors": errors,
        "observations": [obs[i].label for i in rest],
    }
