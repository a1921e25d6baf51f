# Over 600 lines, one concept: the wear law applied to patches and accumulated on a profile.
"""Wheel wear: the wear of each contact patch and its accumulation on the wheel profile.

The kernels run in Rust (``railwear_contact::wear``), the batch in parallel without the
GIL. The model is the paper's (Wang et al., "Wheel wear analysis of motor and unpowered car
of a high-speed train", Eqs. 1, 2, 4), with the slip read from the exact 2-D solution of
each strip (``slip_model="carter"``, checked against Kalker's exact theory):

- Archard, Eq. 1: ``V_w = K N D / H``; locally, Eq. 2, the depth removed from the
  material crossing a length ``dx`` of the patch is ``dz = K p |v_s| dx / (H V)``, with
  ``|v_s|`` the slip velocity (m/s), ``V`` the rolling speed and
  ``p = 3N/(2 pi a b) sqrt(1 - x**2/a**2 - y**2/b**2)`` the Hertz pressure. ``K`` comes
  from Jendel's wear map (:class:`JendelMap`). Summed along a strip, ``dz`` is the depth
  one passage through the patch removes at the strip's lateral position. Where the
  surfaces slip the traction is ``mu p``: the wear is K times the frictional work done in
  each region of the map, over ``mu H``. The default slip model (``"carter"``) takes each
  strip's frictional work from FASTSIM's creep forces and the slip velocities at which
  it is done from the strip's exact 2-D solution; the others read FASTSIM's slip field
  (each cell's slip displacement against the pressure averaged over the part of the cell
  that slides, FASTSIM's recursion continued to the trailing edge). The pressure is
  scaled to integrate to exactly ``N`` on the grid.
- Alternatively the USFD T-gamma function (``law="t-gamma"``, :func:`usfd_wear_rate`) of
  the whole patch, spread over the strips in proportion to their frictional work.
- Contact patch energy, Eq. 4: ``E = |Fx xi| + |Fy eta| + |Mz phi|`` (N; magnitudes of
  the paper's products, which are negative with Kalker's sign convention).

On the wheel: strip ``j`` of a sample sits at
``s = s_c + lateral_sign * y_j`` on the profile; during the sample's duration ``dt`` a
tread length ``V dt`` passes the contact, the fraction ``V dt / (2 pi R)`` of the
circumference, so the circumferential mean depth grows by the passage depth times that
fraction. The increments are deposited on a uniform grid of the profile coordinate by
exact overlap of each strip's width with the grid bins.

Units: SI (m, N, Pa, m/s, s); depths in m, volumes in m**3.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, cast

import numpy as np
import numpy.typing as npt

from railwear import _core
from railwear._args import arrays as _arrays
from railwear._args import creepages as _creepages
from railwear._args import finite_array as _finite_array
from railwear._args import grid_size as _grid_size
from railwear._args import scalar as _scalar
from railwear.contact import DEFAULT_GRID, TractionBound
from railwear.errors import InvalidArgumentError
from railwear.materials import DRY_FRICTION, STEEL_POISSON, STEEL_SHEAR_MODULUS

__all__ = [
    "HARDNESS",
    "STEEL_DENSITY",
    "JendelMap",
    "PatchWear",
    "ProfileGrid",
    "WearResult",
    "accumulate",
    "patch_wear",
    "usfd_wear_rate",
    "wheel_lateral_sign",
]

ArrayLike = npt.ArrayLike
FloatArray = npt.NDArray[np.float64]
#: How the wear model reads the patch's slip (see :func:`patch_wear`).
SlipModel = Literal["carter", "rigid", "local", "rigid-sliding"]

#: Hardness of the wheel tread, Pa: 300 HB x 9.80665e6 Pa/HB = 2.94 GPa (defined once, in
#: the Rust core). Assumption, the paper gives no H: ER8/ER9-class wheel steels
#: (EN 13262) have 245 to 300 HB at the tread, 300 HB is taken for a high-speed wheel; the
#: Brinell number (kgf/mm**2) is used as the indentation hardness, the usual convention
#: for Archard's law (3 x yield stress would give about half as much for ER8). The map's
#: K1 threshold ``p > 0.8 H`` uses the same H.
HARDNESS: float = _core.WHEEL_HARDNESS
#: Density of wheel steel, kg/m**3, for the USFD function: the handbook value of carbon
#: steel (assumption).
STEEL_DENSITY: float = _core.STEEL_DENSITY


@dataclass(frozen=True)
class JendelMap:
    """Jendel's wear map: the Archard coefficient in four regions of (p, |v_s|).

    ======  ==========================================
    region  condition
    ======  ==========================================
    K1      ``p > pressure_ratio * H`` (any velocity)
    K2      ``p <= pressure_ratio * H``, ``|v_s| < v1``
    K3      ``p <= pressure_ratio * H``, ``v1 <= |v_s| <= v2``
    K4      ``p <= pressure_ratio * H``, ``|v_s| > v2``
    ======  ==========================================

    Attributes
    ----------
    k
        K1..K4, dimensionless.
    pressure_ratio
        K1 threshold as a fraction of the hardness (paper: 0.8).
    v1, v2
        Slip-velocity boundaries of K3, m/s (paper: 0.2 and 0.7).

    """

    k: tuple[float, float, float, float]
    pressure_ratio: float = 0.8
    v1: float = 0.2
    v2: float = 0.7

    @classmethod
    def _preset(cls, name: str) -> JendelMap:
        k, ratio, v1, v2 = _core.wear_map_preset(name)
        k4 = cast(tuple[float, float, float, float], tuple(float(x) for x in k))  # four K
        return cls(k=k4, pressure_ratio=ratio, v1=v1, v2=v2)

    @classmethod
    def paper(cls) -> JendelMap:
        """Return the paper's map: each region's median, K = 350, 5.5, 35, 5.5 x 1e-4."""
        return cls._preset("paper")

    @classmethod
    def lower(cls) -> JendelMap:
        """Return the lower end of the paper's ranges, K = 300, 1, 30, 1 x 1e-4."""
        return cls._preset("lower")

    @classmethod
    def upper(cls) -> JendelMap:
        """Return the upper end of the paper's ranges, K = 400, 10, 40, 10 x 1e-4."""
        return cls._preset("upper")

    @classmethod
    def constant(cls, k: float) -> JendelMap:
        """Return a map with the same coefficient ``k`` in every region (plain Archard)."""
        v = _scalar("k", k)
        return cls(k=(v, v, v, v))

    def _args(self) -> tuple[list[float], float, float, float]:
        try:
            k = [float(x) for x in self.k]
        except (TypeError, ValueError) as exc:
            raise InvalidArgumentError("`k` must be four numbers", argument="k") from exc
        if len(k) != 4:
            raise InvalidArgumentError("`k` must be four numbers (K1..K4)", argument="k")
        return (
            k,
            _scalar("pressure_ratio", self.pressure_ratio),
            _scalar("v1", self.v1),
            _scalar("v2", self.v2),
        )

    def coefficient(
        self, pressure: ArrayLike, slip_velocity: ArrayLike, hardness: float = HARDNESS
    ) -> FloatArray | float:
        """Return the wear coefficient K at ``pressure`` (Pa) and ``slip_velocity`` (m/s).

        Parameters
        ----------
        pressure
            Contact pressure, Pa.
        slip_velocity
            Slip velocity, m/s (its magnitude is used).
        hardness
            Hardness of the wheel, Pa.

        Returns
        -------
        float or numpy.ndarray
            K (dimensionless), of the broadcast shape.

        """
        shape, (p, v) = _arrays(pressure=pressure, slip_velocity=slip_velocity)
        out = _core.wear_coefficient(p, v, _scalar("hardness", hardness), *self._args())
        return float(out[0]) if shape == () else out.reshape(shape)


def usfd_wear_rate(t_gamma_per_area: ArrayLike) -> FloatArray | float:
    """Return the USFD wear rate, ug/(m mm**2), at ``T gamma / A`` in N/mm**2.

    ``5.3 x`` below 10.4, 55.0 from 10.4 to 77.2, ``61.9 x - 4778.7`` above (Lewis &
    Dwyer-Joyce 2004; Braghin et al. 2006); discontinuous at 77.2 as published.
    """
    x = _finite_array("t_gamma_per_area", t_gamma_per_area)
    out = _core.usfd_wear_rate(np.ascontiguousarray(x.ravel()))
    return float(out[0]) if x.ndim == 0 else out.reshape(x.shape)


Law = JendelMap | Literal["t-gamma"]


def _law(law: Law | None) -> tuple[str, list[float], float, float, float]:
    if law is None:
        law = JendelMap.paper()
    if isinstance(law, JendelMap):
        return ("archard", *law._args())
    if law == "t-gamma":
        return ("t-gamma", [0.0] * 4, 0.8, 0.2, 0.7)
    raise InvalidArgumentError(
        f"`law` must be a JendelMap or 't-gamma', not {law!r}", argument="law"
    )


@dataclass(frozen=True)
class PatchWear:
    """Wear of one contact patch.

    Attributes
    ----------
    y
        Lateral strip centres in the contact frame, m (``-b`` to ``b``).
    depth
        Depth one passage through the patch removes, per strip, m.
    volume
        Wear volume of one passage (the wheel rolling the patch length ``2a``), m**3.
    volume_rate
        Wear volume per metre rolled, m**3/m (``sum(depth) * dy``).
    energy
        Contact patch energy, Eq. 4 (magnitudes), N.
    fx, fy, mz
        FASTSIM's creep forces (N) and spin moment (N m) on the wheel.

    """

    y: FloatArray
    depth: FloatArray
    volume: float
    volume_rate: float
    energy: float
    fx: float
    fy: float
    mz: float


def patch_wear(
    a: float,
    b: float,
    normal_force: float,
    creepages: tuple[float, float, float],
    speed: float,
    *,
    law: Law | None = None,
    hardness: float = HARDNESS,
    friction: float = DRY_FRICTION,
    shear_modulus: float = STEEL_SHEAR_MODULUS,
    poisson: float = STEEL_POISSON,
    nx: int = DEFAULT_GRID,
    ny: int = DEFAULT_GRID,
    traction_bound: TractionBound = "parabolic",
    slip_model: SlipModel = "carter",
) -> PatchWear:
    """Wear of one contact patch from FASTSIM's cell fields.

    Parameters
    ----------
    a, b
        Semi-axes along the rolling direction and laterally, m.
    normal_force
        Normal force, N (> 0).
    creepages
        ``(xi, eta, phi)``: longitudinal, lateral (dimensionless), spin (rad/m).
    speed
        Rolling speed, m/s.
    law
        A :class:`JendelMap` (Archard; default :meth:`JendelMap.paper`) or ``"t-gamma"``.
    hardness
        Hardness of the wheel, Pa (default :data:`HARDNESS`, an assumption).
    friction, shear_modulus, poisson
        Friction coefficient and combined elastic constants (defaults of
        :mod:`railwear.materials`).
    nx, ny
        FASTSIM grid: cells per strip and strips.
    slip_model
        How the slip is read, for the map's region and the sliding distance:

        ``"carter"`` (the default)
            Each strip's frictional work from FASTSIM's creep forces (the frictional power
            of steady rolling, ``-(Fx xi + Fy eta + Mz phi) V``, strip by strip), done at
            the slip velocities of the strip's exact 2-D (Carter) solution, scaled by
            ``(a_j / a) ** 0.5`` for the 3-D patch (fitted: see
            ``railwear_contact::wear::CARTER_LATERAL_EXPONENT``). Within 25 % of Kalker's
            exact theory for creepages from 1e-4 to 1e-2, pure and combined
            (VALIDATION.md).
        ``"rigid"``
            FASTSIM's slip for the sliding distance, the rigid slip velocity
            ``V |(xi - phi y, eta + phi x)|`` for the region.
        ``"local"``
            FASTSIM's local slip velocity ``V |s|`` for both (in the slip zone it includes
            FASTSIM's release slip, about 0.4 m/s at 300 km/h whatever the creepage).
        ``"rigid-sliding"``
            The rigid slip for both, over the cells FASTSIM finds sliding.

        The last three are kept for comparison: against the exact theory they wear 0.03
        to 30 times as much (VALIDATION.md).
    traction_bound
        FASTSIM's traction bound (the wear uses the Hertz pressure either way).

    Returns
    -------
    PatchWear

    """
    xi, eta, phi = _creepages(creepages)
    y, depth, volume, rate, energy, fx, fy, mz = _core.wear_patch(
        _scalar("a", a),
        _scalar("b", b),
        _scalar("normal_force", normal_force),
        xi,
        eta,
        phi,
        _scalar("speed", speed),
        _scalar("friction", friction),
        _scalar("shear_modulus", shear_modulus),
        _scalar("poisson", poisson),
        _grid_size("nx", nx),
        _grid_size("ny", ny),
        traction_bound,
        _scalar("hardness", hardness),
        slip_model,
        *_law(law),
    )
    return PatchWear(y, depth, volume, rate, energy, fx, fy, mz)


@dataclass(frozen=True)
class ProfileGrid:
    """Uniform grid of the wheel-profile lateral coordinate: ``s0 + i ds``, ``i < n``.

    Each point is the centre of a bin of width ``ds``; the deposited depth is the bin's
    wear (depth x width) divided by ``ds``.

    Attributes
    ----------
    s0
        First point, m (the same coordinate as the contact positions ``profile_position``).
    ds
        Spacing, m.
    n
        Number of points.

    """

    s0: float
    ds: float
    n: int

    @classmethod
    def spanning(cls, lo: float, hi: float, ds: float) -> ProfileGrid:
        """Return the grid of spacing ``ds`` (m) from ``lo`` to at least ``hi`` (m)."""
        lo, hi, ds = _scalar("lo", lo), _scalar("hi", hi), _scalar("ds", ds)
        if not (np.isfinite(ds) and ds > 0):
            raise InvalidArgumentError("`ds` must be > 0", argument="ds", value=ds)
        if not (np.isfinite(lo) and np.isfinite(hi) and hi >= lo):
            raise InvalidArgumentError("need finite lo <= hi", argument="hi", value=hi)
        return cls(lo, ds, int(np.ceil((hi - lo) / ds - 1e-9)) + 1)

    @property
    def s(self) -> FloatArray:
        """Grid points, m."""
        return cast(FloatArray, self.s0 + self.ds * np.arange(self.n))


@dataclass(frozen=True)
class WearResult:
    """Wear accumulated over many samples.

    Attributes
    ----------
    depth
        Circumferentially averaged wear depth at each grid point, m.
    volume
        Total wear volume, m**3 (including any part that fell off the grid).
    energy
        Total frictional work of the patches, J: ``sum(E V dt)`` (Eq. 4's E, in N, is
        the frictional power per unit rolling speed).
    s
        The grid points, m.
    mean_energy
        Time-weighted mean contact patch energy over the samples in contact, N (the
        quantity of the paper's Fig. 8); 0 without contact.
    contact_time
        Time in contact, s (sum of ``dt`` over samples with ``normal_force > 0``).
    off_grid_volume
        Wear volume that fell outside the grid, m**3 (not in ``depth``).
    contacts
        Number of samples in contact.
    region_depth
        Archard: the depth per region of the map (K1 to K4) with K = 1, shape (4, n), m;
        shape (0, n) for the T-gamma law.
    law
        The law the wear was accumulated with.

    """

    depth: FloatArray
    volume: float
    energy: float
    s: FloatArray
    mean_energy: float
    contact_time: float
    off_grid_volume: float
    contacts: int
    region_depth: FloatArray
    law: Law

    def depth_with(self, law: JendelMap) -> FloatArray:
        """Return the depth the same contacts wear with another map's coefficients.

        Archard's depth is linear in K and the contact fields do not depend on it, so
        ``sum_r K_r region_depth_r`` is exact for any map with the same region boundaries
        (the paper's, lower and upper maps share them).

        Parameters
        ----------
        law
            A map with the boundaries of :attr:`law`.

        Returns
        -------
        numpy.ndarray
            Depth at each grid point, m.

        Raises
        ------
        InvalidArgumentError
            The wear was accumulated with the T-gamma law, or the boundaries differ.

        """
        if not isinstance(self.law, JendelMap) or self.region_depth.shape[0] != 4:
            raise InvalidArgumentError("the T-gamma law has no wear-map regions", argument="law")
        own, other = self.law, law
        if (own.pressure_ratio, own.v1, own.v2) != (other.pressure_ratio, other.v1, other.v2):
            raise InvalidArgumentError(
                "the map's region boundaries differ from those the wear was accumulated with",
                argument="law",
            )
        k, _, _, _ = other._args()
        return np.asarray(k) @ self.region_depth


def wheel_lateral_sign(wheels: int) -> FloatArray:
    """Return the orientation of the contact frame's y axis on each wheel's profile.

    For :func:`railwear.vehicle.simulate` output (wheel ``2 w`` left, ``2 w + 1`` right;
    profile coordinate ``wheel_y`` positive to the field side): the contact frame's
    lateral axis is ``n x t``, which points to the left of the track, i.e. to the field
    side on a left wheel (+1) and to the flange side on a right wheel (-1). Shape
    ``(wheels, 1)``, broadcasting against the ``(n, wheels, 2)`` contact arrays.
    """
    w = _grid_size("wheels", wheels)
    return np.where(np.arange(w) % 2 == 0, 1.0, -1.0).reshape(w, 1)


def accumulate(
    normal_force: ArrayLike,
    a: ArrayLike,
    b: ArrayLike,
    xi: ArrayLike,
    eta: ArrayLike,
    phi: ArrayLike,
    profile_position: ArrayLike,
    radius: ArrayLike,
    speed: ArrayLike,
    *,
    dt: ArrayLike,
    grid: ProfileGrid | tuple[float, float, int],
    lateral_sign: ArrayLike = 1.0,
    law: Law | None = None,
    hardness: float = HARDNESS,
    friction: float = DRY_FRICTION,
    shear_modulus: float = STEEL_SHEAR_MODULUS,
    poisson: float = STEEL_POISSON,
    nx: int = DEFAULT_GRID,
    ny: int = DEFAULT_GRID,
    traction_bound: TractionBound = "parabolic",
    slip_model: SlipModel = "carter",
    shapes: ArrayLike | None = None,
    shape_index: ArrayLike | None = None,
) -> WearResult:
    """Accumulate the wear of many contact samples on the wheel profile.

    The arrays are those :func:`railwear.vehicle.simulate` records (any shape, e.g.
    ``(samples, wheels, 2)``; they broadcast against each other and are flattened).
    Samples with ``normal_force == 0`` (no contact) contribute nothing.

    Parameters
    ----------
    normal_force
        Normal forces, N (>= 0).
    a, b
        Contact semi-axes along and across the rolling direction, m.
    xi, eta, phi
        Creepages: longitudinal, lateral (dimensionless), spin (rad/m).
    profile_position
        Contact position on the wheel profile in the coordinate of ``grid`` (the cycle
        uses the arc length along the profile), m.
    radius
        Rolling radius, m.
    speed
        Rolling speed, m/s (a scalar for a run at constant speed).
    dt
        Duration each sample represents, s (the output interval of the run).
    grid
        The profile grid: a :class:`ProfileGrid` or ``(s0, ds, n)``.
    lateral_sign
        +1 or -1: orientation of the contact frame's y along the profile coordinate
        (strip ``j`` at ``profile_position + lateral_sign * y_j``);
        :func:`wheel_lateral_sign` gives it for vehicle output.
    law
        A :class:`JendelMap` (default :meth:`JendelMap.paper`) or ``"t-gamma"``.
    hardness, friction, shear_modulus, poisson, nx, ny, traction_bound, slip_model
        As for :func:`patch_wear`.
    shapes, shape_index
        Non-elliptic patches (:attr:`railwear.vehicle.PatchShapes.table` and
        :meth:`~railwear.vehicle.PatchShapes.index`): a sample whose index is a row of
        ``shapes`` (not -1) wears on that patch, scaled to its normal force, in ``ny``
        strips across it (its pressure centre at ``profile_position``; ``a`` and ``b``
        are then only checked). Such samples take the ``"carter"`` slip model; along
        each strip FASTSIM's bound has the shape of ``traction_bound`` and carries
        ``friction`` times the strip's load (for ``"elliptic"`` it is ``friction`` times
        the pressure). A bad row of ``shapes`` is named by its row, a bad
        ``shape_index`` by its sample.

    Returns
    -------
    WearResult

    Raises
    ------
    InvalidArgumentError
        A bad entry, naming the argument and the index of the first bad entry in the
        flattened broadcast arrays.

    """
    g = _profile_grid(grid)
    _, arrs = _arrays(
        normal_force=normal_force,
        a=a,
        b=b,
        xi=xi,
        eta=eta,
        phi=phi,
        speed=speed,
        profile_position=profile_position,
        radius=radius,
        dt=dt,
        lateral_sign=lateral_sign,
        **({} if shape_index is None else {"shape_index": shape_index}),
    )
    table, index = _shapes(shapes, arrs[11:])
    try:
        depth, totals = _core.wear_accumulate(
            *_eleven(arrs[:11]),
            _scalar("friction", friction),
            _scalar("shear_modulus", shear_modulus),
            _scalar("poisson", poisson),
            _grid_size("nx", nx),
            _grid_size("ny", ny),
            traction_bound,
            _scalar("hardness", hardness),
            slip_model,
            *_law(law),
            _scalar("s0", g.s0),
            _scalar("ds", g.ds),
            _profile_points(g.n),
            table,
            index,
        )
    except InvalidArgumentError as exc:
        raise _renamed(exc) from None
    t = totals["contact_time"]
    regions = np.asarray(totals["region_depth"]).reshape(-1, len(depth))
    return WearResult(
        depth=depth,
        volume=totals["volume"],
        energy=totals["work"],
        s=ProfileGrid(g.s0, g.ds, len(depth)).s,
        mean_energy=totals["energy_time"] / t if t > 0 else 0.0,
        contact_time=t,
        off_grid_volume=totals["off_grid_volume"],
        contacts=int(totals["contacts"]),
        region_depth=regions,
        law=JendelMap.paper() if law is None else law,
    )


#: The core's names of the arrays of :func:`accumulate` that this API names differently.
_ACCUMULATE_NAMES = {"position": "profile_position", "duration": "dt", "shape": "shape_index"}


def _renamed(exc: InvalidArgumentError) -> InvalidArgumentError:
    """Return ``exc`` with the core's argument name replaced by this API's name."""
    name = _ACCUMULATE_NAMES.get(exc.argument or "")
    if name is None:
        return exc
    message = str(exc).replace(f"`{exc.argument}`", f"`{name}`")
    return InvalidArgumentError(message, argument=name, index=exc.index, value=exc.value)


def _shapes(
    shapes: ArrayLike | None, index: list[FloatArray]
) -> tuple[FloatArray | None, npt.NDArray[np.int64] | None]:
    """Return the shape table flattened and the samples' rows as int64 (both or neither)."""
    if (shapes is None) != (not index):
        raise InvalidArgumentError("`shapes` and `shape_index` go together", argument="shape_index")
    if shapes is None:
        return None, None
    table = np.ascontiguousarray(np.asarray(shapes, dtype=np.float64))
    row = 4 + 2 * _core.SHAPE_NODES
    if table.ndim != 2 or table.shape[1] != row:
        raise InvalidArgumentError(
            f"`shapes` must have shape (rows, {row}), not {table.shape}", argument="shapes"
        )
    rows = index[0]
    if not np.all(np.isfinite(rows) & (rows == np.rint(rows))):
        raise InvalidArgumentError("`shape_index` must hold integers", argument="shape_index")
    return table.ravel(), np.ascontiguousarray(rows.astype(np.int64))


def _profile_grid(grid: object) -> ProfileGrid:
    if isinstance(grid, ProfileGrid):
        return grid
    try:
        # Anything but three values raises below; the values are checked where used.
        s0, ds, n = cast(tuple[float, float, int], grid)
    except (TypeError, ValueError) as exc:
        raise InvalidArgumentError(
            "`grid` must be a ProfileGrid or a tuple (s0, ds, n)", argument="grid"
        ) from exc
    return ProfileGrid(s0, ds, n)


_Eleven = tuple[
    FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray,
    FloatArray, FloatArray, FloatArray, FloatArray, FloatArray,
]  # fmt: skip


def _eleven(arrs: list[FloatArray]) -> _Eleven:
    """Return the eleven sample arrays of :func:`accumulate` as a typed tuple."""
    (a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10) = arrs
    return (a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10)


def _profile_points(n: object) -> int:
    if isinstance(n, bool) or not isinstance(n, int | np.integer):
        raise InvalidArgumentError(f"grid `n` must be an integer, not {n!r}", argument="n")
    return int(n)
