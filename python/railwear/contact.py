"""Wheel-rail contact mechanics: Hertz normal contact, Kalker's coefficients, FASTSIM.

All functions accept scalars or arrays (broadcast against each other) and hand the arrays
to the Rust core in bulk. Conventions are Kalker's:

- ``x`` is the rolling direction, ``y`` lateral, ``z`` the inward normal of the wheel;
  material passes the patch from the leading edge ``x = +a`` to ``x = -a``.
- Creepages ``xi`` (longitudinal) and ``eta`` (lateral) are dimensionless, the spin
  creepage ``phi`` is in rad/m.
- Forces act on the wheel. In the linear limit ``Fx = -G a b C11 xi`` and
  ``Fy = -G a b C22 eta - G (ab)**1.5 C23 phi``; ``Mz`` is the spin moment about ``z``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
import numpy.typing as npt

from railwear import _core
from railwear._args import arrays as _arrays
from railwear._args import creepages as _creepages
from railwear._args import grid_size as _grid_size
from railwear._args import scalar as _scalar
from railwear._args import shaped as _out
from railwear.errors import InvalidArgumentError
from railwear.materials import DRY_FRICTION, STEEL_POISSON, STEEL_SHEAR_MODULUS, STEEL_YOUNG

__all__ = [
    "DEFAULT_GRID",
    "FAST_LAW_TOLERANCE",
    "CreepForces",
    "FastsimResult",
    "HertzResult",
    "HertzShape",
    "KalkerCoefficients",
    "creep_forces_fast",
    "fastsim",
    "fastsim_batch",
    "hertz",
    "hertz_shape",
    "kalker_coefficients",
]

ArrayLike = npt.ArrayLike
FloatArray = npt.NDArray[np.float64]
TractionBound = Literal["parabolic", "elliptic"]

#: Default FASTSIM grid per direction. 20 x 20 is the grid of the issue's performance
#: target; tests/test_fastsim.py finds it within 1.5 % of mu N of a 320 x 320 grid
#: (the moving stick/slip boundary makes the error first order in 1/n).
DEFAULT_GRID = 20

#: Stated accuracy of :func:`creep_forces_fast`: the largest ``|F_fast - F_fastsim| / (mu N)``
#: against FASTSIM on the same 25 x 25 grid, for every input (measured by the tests; see
#: BENCHMARKS.md).
FAST_LAW_TOLERANCE: float = _core.creep_table_tolerance()


@dataclass(frozen=True)
class HertzResult:
    """Hertz contact: semi-axes, peak pressure, approach and contact stiffness.

    Attributes
    ----------
    a, b
        Semi-axes along the rolling direction and laterally, m.
    p0
        Maximum contact pressure, Pa.
    approach
        Mutual approach of distant points, m.
    stiffness
        Contact stiffness dN/d(approach) at this load, N/m.

    """

    a: FloatArray | float
    b: FloatArray | float
    p0: FloatArray | float
    approach: FloatArray | float
    stiffness: FloatArray | float


def hertz(
    A: ArrayLike,
    B: ArrayLike,
    normal_force: ArrayLike,
    *,
    young: float = STEEL_YOUNG,
    poisson: float = STEEL_POISSON,
) -> HertzResult:
    """Hertz contact for the gap ``z = A x**2 + B y**2``.

    Exact solution through complete elliptic integrals (Carlson's symmetric forms), valid
    for any ratio A/B, including A > B and A = B.

    Parameters
    ----------
    A, B
        Relative curvatures along x (rolling) and y (lateral), 1/m; positive.
    normal_force
        Normal force, N; positive.
    young, poisson
        Elastic constants of both bodies (the same steel).

    Returns
    -------
    HertzResult
        Scalars for scalar input, arrays of the broadcast shape otherwise.

    """
    shape, (a_c, b_c, n) = _arrays(A=A, B=B, normal_force=normal_force)
    out = _core.hertz(a_c, b_c, n, _scalar("young", young), _scalar("poisson", poisson))
    return HertzResult(*(_out(shape, o) for o in out))


@dataclass(frozen=True)
class HertzShape:
    """The load-independent shape of a Hertz contact, for elastic contact in the dynamics.

    ``a = a_coef N**(1/3)``, ``b = b_coef N**(1/3)``, ``approach = approach_coef N**(2/3)``
    and ``N = force_coef approach**1.5``.
    """

    a_coef: FloatArray | float
    b_coef: FloatArray | float
    approach_coef: FloatArray | float
    force_coef: FloatArray | float

    def normal_force(self, approach: ArrayLike) -> FloatArray | float:
        """Return the normal force, N, at the given approach (m); zero out of contact."""
        f = self.force_coef * _approach(approach) ** 1.5
        return float(f) if np.ndim(f) == 0 else f

    def stiffness(self, approach: ArrayLike) -> FloatArray | float:
        """Return the contact stiffness dN/d(approach), N/m; zero out of contact."""
        k = 1.5 * self.force_coef * np.sqrt(_approach(approach))
        return float(k) if np.ndim(k) == 0 else k


def _approach(approach: ArrayLike) -> FloatArray:
    """Validate an approach (m) and clip it to contact (>= 0)."""
    d = np.asarray(approach, dtype=np.float64)
    if not np.all(np.isfinite(d)):
        raise InvalidArgumentError("`approach` must be finite", argument="approach")
    return np.clip(d, 0.0, None)


def hertz_shape(
    A: ArrayLike, B: ArrayLike, *, young: float = STEEL_YOUNG, poisson: float = STEEL_POISSON
) -> HertzShape:
    """Hertz shape coefficients for curvatures ``A``, ``B`` (1/m), independent of load."""
    shape, (a_c, b_c) = _arrays(A=A, B=B)
    out = _core.hertz_shape(a_c, b_c, _scalar("young", young), _scalar("poisson", poisson))
    return HertzShape(*(_out(shape, o) for o in out))


@dataclass(frozen=True)
class KalkerCoefficients:
    """Kalker's linear creepage coefficients C11, C22, C23."""

    c11: FloatArray | float
    c22: FloatArray | float
    c23: FloatArray | float


def kalker_coefficients(
    a: ArrayLike, b: ArrayLike, poisson: float = STEEL_POISSON
) -> KalkerCoefficients:
    """Kalker's coefficients for semi-axes ``a`` (rolling) and ``b`` (lateral).

    Kalker (1990), Table E.3, interpolated linearly in the axis ratio; other Poisson's
    ratios by a parabola in 1/C through the columns nu = 0, 0.25, 0.5; outside the table
    (ratio below 0.1) Kalker's asymptotes, joined continuously to the table.
    """
    shape, (av, bv) = _arrays(a=a, b=b)
    out = _core.kalker(av, bv, _scalar("poisson", poisson))
    return KalkerCoefficients(*(_out(shape, o) for o in out))


@dataclass(frozen=True)
class FastsimResult:
    """FASTSIM solution of one contact: totals and per-cell fields.

    Fields are 2-D arrays of shape ``(ny, nx)``: row ``j`` is the strip at lateral
    position ``y[j, :]`` (from -b to +b), column ``i`` runs from the leading edge to the
    trailing edge.

    Attributes
    ----------
    fx, fy
        Creep forces on the wheel, N.
    mz
        Spin moment, N m.
    px, py
        Tangential tractions on the wheel, Pa.
    sx, sy
        Slip: dimensionless (slip velocity over rolling speed), or slip velocity in m/s
        when ``speed`` was given.
    slip
        True where the cell slides.
    x, y
        Cell-centre coordinates, m.
    area
        Cell areas, m**2.

    """

    fx: float
    fy: float
    mz: float
    px: FloatArray
    py: FloatArray
    sx: FloatArray
    sy: FloatArray
    slip: npt.NDArray[np.bool_]
    x: FloatArray
    y: FloatArray
    area: FloatArray


def fastsim(
    a: float,
    b: float,
    normal_force: float,
    creepages: tuple[float, float, float] = (0.0, 0.0, 0.0),
    *,
    friction: float = DRY_FRICTION,
    shear_modulus: float = STEEL_SHEAR_MODULUS,
    poisson: float = STEEL_POISSON,
    nx: int = DEFAULT_GRID,
    ny: int = DEFAULT_GRID,
    traction_bound: TractionBound = "parabolic",
    speed: float | None = None,
) -> FastsimResult:
    """Kalker's FASTSIM for one elliptic contact, with the per-cell fields.

    Three flexibilities ``L1 = 8a/(3 C11 G)``, ``L2 = 8a/(3 C22 G)``,
    ``L3 = pi a sqrt(a/b)/(4 C23 G)`` reproduce Kalker's linear theory in the all-stick
    limit. The discrete traction bound integrates to exactly ``mu N``.

    Parameters
    ----------
    a, b
        Semi-axes along the rolling direction and laterally, m.
    normal_force
        Normal force, N.
    creepages
        ``(xi, eta, phi)``: longitudinal, lateral (dimensionless) and spin (rad/m).
    friction
        Coefficient of friction.
    shear_modulus, poisson
        Combined elastic constants of wheel and rail.
    nx, ny
        Cells along the rolling direction per strip, and strips.
    traction_bound
        ``"parabolic"`` (Kalker's FASTSIM) or ``"elliptic"`` (the Hertz pressure).
    speed
        Rolling speed, m/s. When given, ``sx``, ``sy`` are slip velocities in m/s.

    Returns
    -------
    FastsimResult

    """
    xi, eta, phi = _creepages(creepages)
    fx, fy, mz, f = _core.fastsim(
        _scalar("a", a),
        _scalar("b", b),
        _scalar("normal_force", normal_force),
        xi,
        eta,
        phi,
        _scalar("friction", friction),
        _scalar("shear_modulus", shear_modulus),
        _scalar("poisson", poisson),
        _grid_size("nx", nx),
        _grid_size("ny", ny),
        traction_bound,
    )
    sx, sy = f["sx"], f["sy"]
    if speed is not None:
        v = _scalar("speed", speed)
        if not np.isfinite(v) or v <= 0.0:
            raise InvalidArgumentError(
                f"`speed` must be positive and finite, not {speed!r}", argument="speed", value=v
            )
        sx, sy = sx * v, sy * v
    return FastsimResult(
        fx=fx,
        fy=fy,
        mz=mz,
        px=f["px"],
        py=f["py"],
        sx=sx,
        sy=sy,
        slip=f["slip"],
        x=f["x"],
        y=f["y"],
        area=f["area"],
    )


@dataclass(frozen=True)
class CreepForces:
    """Creep forces (N) and spin moment (N m) on the wheel, per contact."""

    fx: FloatArray | float
    fy: FloatArray | float
    mz: FloatArray | float


def fastsim_batch(
    a: ArrayLike,
    b: ArrayLike,
    normal_force: ArrayLike,
    xi: ArrayLike,
    eta: ArrayLike,
    phi: ArrayLike,
    *,
    friction: ArrayLike = DRY_FRICTION,
    shear_modulus: float = STEEL_SHEAR_MODULUS,
    poisson: float = STEEL_POISSON,
    nx: int = DEFAULT_GRID,
    ny: int = DEFAULT_GRID,
    traction_bound: TractionBound = "parabolic",
) -> CreepForces:
    """FASTSIM for many contacts at once, in parallel and without the GIL.

    The inputs broadcast against each other; the result has the broadcast shape. Every
    entry is checked first: the error names the argument and the index of the first bad
    entry (in the flattened broadcast arrays).
    """
    shape, arrs = _arrays(
        a=a, b=b, normal_force=normal_force, xi=xi, eta=eta, phi=phi, friction=friction
    )
    out = _core.fastsim_many(
        *_batch(arrs),
        _scalar("shear_modulus", shear_modulus),
        _scalar("poisson", poisson),
        _grid_size("nx", nx),
        _grid_size("ny", ny),
        traction_bound,
    )
    return CreepForces(*(_out(shape, o) for o in out))


def _batch(
    arrs: list[FloatArray],
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """Return the seven arrays of a contact batch (a, b, N, xi, eta, phi, mu) as a tuple."""
    a, b, normal_force, xi, eta, phi, friction = arrs
    return a, b, normal_force, xi, eta, phi, friction


def creep_forces_fast(
    a: ArrayLike,
    b: ArrayLike,
    normal_force: ArrayLike,
    xi: ArrayLike,
    eta: ArrayLike,
    phi: ArrayLike,
    *,
    friction: ArrayLike = DRY_FRICTION,
    shear_modulus: float = STEEL_SHEAR_MODULUS,
    poisson: float = STEEL_POISSON,
) -> CreepForces:
    """Fast creep-force law for time integration: an interpolated normalised FASTSIM table.

    FASTSIM's ``F / (mu N)`` depends only on the creepages normalised by Kalker's
    coefficients and on ``b/a``; a table over those four numbers (25 x 25 FASTSIM,
    parabolic bound) is built once per process (about a second) and interpolated
    multilinearly. The table answers partial slip (normalised creepages
    ``G a b C11 xi / (3 mu N)`` and the like up to 3) and ``b/a`` in [0.1, 10]; deeper
    sliding and other ratios run FASTSIM itself. Agrees with :func:`fastsim` on a 25 x 25
    grid within :data:`FAST_LAW_TOLERANCE` of ``mu N``.
    """
    shape, arrs = _arrays(
        a=a, b=b, normal_force=normal_force, xi=xi, eta=eta, phi=phi, friction=friction
    )
    out = _core.creep_table_many(
        *_batch(arrs), _scalar("shear_modulus", shear_modulus), _scalar("poisson", poisson)
    )
    return CreepForces(*(_out(shape, o) for o in out))
