# Over 600 lines, one concept: the irregularity spectra and the series generated from them.
"""Track irregularities: their spectra, and random series drawn from them.

:class:`IrregularitySpectrum` (German high-speed spectra, the Chinese ballastless
spectrum) gives one-sided PSDs in angular wavenumber; :func:`generate_irregularities`
draws reproducible stationary series from one by the random-phase (inverse FFT)
method; :class:`Irregularities` holds them and the rail-by-rail irregularities.

PSD convention (every spectrum here): **one-sided** in angular wavenumber
``Omega = 2 pi / wavelength`` (rad/m), ``S`` in m^2/(rad/m), so that the variance of
a component over a band is ``integral S(Omega) dOmega`` over positive ``Omega`` only.
The German formulas are read as one-sided (assumption, the usual reading; it gives the
stated "about 2 mm" rms vertical for low interference over 1 to 80 m: 2.07 mm, where
a two-sided reading would give 2.93 mm).

Components: ``vertical`` and ``alignment`` are the vertical and lateral position of the
track centre (mean of the two rails); ``cross_level`` is the rail **height
difference** ``z_left - z_right``, m (not an angle; the angle is
``cross_level / RAIL_SPACING``, :attr:`Irregularities.cross_level_angle`); ``gauge``
is the gauge deviation ``y_left - y_right``, m, **positive when wider**. Hence::

    z_left  = vertical + cross_level / 2     y_left  = alignment + gauge / 2
    z_right = vertical - cross_level / 2     y_right = alignment - gauge / 2

``y_left``/``y_right`` are the lateral irregularities of the rails in the track frame
(y positive to the left), so a positive gauge deviation moves the left rail left and
the right rail right.

Frames and signs are those of :mod:`railwear.track` (``s`` along the track, ``y`` positive
to the left, ``z`` up). Separate from the track cases' design geometry
(:mod:`railwear.track`) because the two are laid on each other only by a run
(:func:`railwear.vehicle.simulate`): a case runs on generated irregularities, on a
measured record (:mod:`railwear.irregularity_records`) or on none.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field
from typing import Literal, cast

import numpy as np
import numpy.typing as npt
from scipy.integrate import quad

from railwear._args import check_entries, finite_array, number, scalar, shaped
from railwear.errors import InvalidArgumentError
from railwear.track import RAIL_SPACING

__all__ = [
    "COMPONENTS",
    "DEFAULT_DX",
    "DEFAULT_WAVELENGTH_RANGE",
    "Irregularities",
    "IrregularitySpectrum",
    "china_ballastless",
    "generate_irregularities",
    "german_high_speed",
]

FloatArray = npt.NDArray[np.float64]

# ---------------------------------------------------------------------------------------
# Constants
# ---------------------------------------------------------------------------------------

#: Irregularity components, in the order their random phases are drawn.
COMPONENTS: tuple[str, ...] = ("vertical", "alignment", "cross_level", "gauge")
#: Default grid step of generated irregularities, m. Assumption: 4 points per 1 m, the
#: shortest wavelength of the default band (sampling needs 2; linear interpolation
#: between the points attenuates a 1 m wave by up to about 30 %, use dx <= 0.125 where
#: that matters).
DEFAULT_DX = 0.25
#: Default wavelength band, m: the range the German high-speed spectra are given for
#: (the German high-speed spectra as published for vehicle-dynamics studies).
DEFAULT_WAVELENGTH_RANGE = (1.0, 80.0)

# German high-speed spectra, low and high interference (as published for vehicle-dynamics
# studies; transcribed for the project, grade B: an independent transcription confirmed by
# a cross-check):
# A_v, A_a, A_g in m^2 rad/m per interference level; cut-off wavenumbers in rad/m.
_GERMAN_A: dict[str, tuple[float, float, float]] = {
    "low": (4.032e-7, 2.119e-7, 5.32e-8),
    "high": (1.080e-6, 6.125e-7, 1.032e-7),
}
_GERMAN_WC = 0.8246
_GERMAN_WR = 0.0206
_GERMAN_WS = 0.4380
#: Half the distance between the rolling circles in the German cross-level formula, m
#: (same source).
_GERMAN_B = 0.75

# China high-speed ballastless spectrum, attributed to TB/T 3352-2014
# (as transcribed for the project, grade B): per component the breakpoints f (1/m), and per
# segment A and n of S(f) = A / f^n, f in 1/m, S in mm^2/(1/m); valid 0.005 to 0.5 1/m.
_CHINA: dict[str, tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]]] = {
    "vertical": (
        (0.0187, 0.0474, 0.1533),
        (1.0544e-5, 3.5588e-3, 1.9784e-2, 3.9488e-4),
        (3.3891, 1.9271, 1.3643, 3.4516),
    ),
    "alignment": (
        (0.0450, 0.1234),
        (3.9513e-3, 1.1047e-2, 7.5633e-4),
        (1.8670, 1.5354, 2.8171),
    ),
    "cross_level": (
        (0.0258, 0.1163),
        (3.6148e-3, 4.3685e-2, 4.5867e-3),
        (1.7278, 1.0461, 2.0939),
    ),
    "gauge": (
        (0.1090, 0.2938),
        (5.4978e-2, 5.0701e-3, 1.8778e-4),
        (0.8282, 1.9037, 4.5948),
    ),
}
_CHINA_VALID_F = (0.005, 0.5)

#: Largest number of grid points :func:`generate_irregularities` will allocate
#: (assumption: 2e7 points, 160 MB per array, far beyond any track case).
_MAX_POINTS = 20_000_000

# ---------------------------------------------------------------------------------------
# Argument checks
# ---------------------------------------------------------------------------------------


def _wavelength_band(wavelength_range: object) -> tuple[float, float]:
    """Validate a (shortest, longest) wavelength pair, m."""
    name = "wavelength_range"
    try:
        # Anything but a pair raises the TypeError or ValueError below.
        lo_raw, hi_raw = cast(tuple[object, object], wavelength_range)
    except (TypeError, ValueError) as exc:
        raise InvalidArgumentError(
            f"`{name}` must be a pair (shortest, longest) in m, not {wavelength_range!r}",
            argument=name,
        ) from exc
    lo = scalar(name, lo_raw)
    hi = scalar(name, hi_raw)
    if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 < lo < hi):
        raise InvalidArgumentError(
            f"`{name}` = ({lo}, {hi}) must be finite wavelengths with 0 < shortest < longest",
            argument=name,
        )
    return lo, hi


# ---------------------------------------------------------------------------------------
# Spectra
# ---------------------------------------------------------------------------------------


@dataclass(frozen=True)
class _GermanComponent:
    """``a Wc^2 / ((W^2 + Wr^2)(W^2 + Wc^2))`` [``* W^2 / (W^2 + Ws^2)``], m^2/(rad/m)."""

    a: float
    highpass: bool

    def __call__(self, w: FloatArray) -> FloatArray:
        w2 = w * w
        s = self.a * _GERMAN_WC**2 / ((w2 + _GERMAN_WR**2) * (w2 + _GERMAN_WC**2))
        if self.highpass:
            s = s * w2 / (w2 + _GERMAN_WS**2)
        return s

    @property
    def points(self) -> tuple[float, ...]:
        return (_GERMAN_WR, _GERMAN_WS, _GERMAN_WC)


@dataclass(frozen=True)
class _PowerLawComponent:
    """Piecewise ``A / f^n`` in mm^2/(1/m) over f in 1/m, evaluated in SI per rad/m."""

    breakpoints: tuple[float, ...]
    a: tuple[float, ...]
    n: tuple[float, ...]

    def __call__(self, w: FloatArray) -> FloatArray:
        f = w / (2.0 * math.pi)  # 1/m
        seg = np.searchsorted(np.asarray(self.breakpoints), f, side="right")
        s_mm = np.asarray(self.a)[seg] * f ** (-np.asarray(self.n)[seg])  # mm^2/(1/m)
        # S_Omega dOmega = S_f df with Omega = 2 pi f; 1 mm^2 = 1e-6 m^2.
        return s_mm * 1e-6 / (2.0 * math.pi)

    @property
    def points(self) -> tuple[float, ...]:
        return tuple(2.0 * math.pi * f for f in self.breakpoints)


@dataclass(frozen=True)
class IrregularitySpectrum:
    """Power spectral densities of the four track irregularity components.

    Build with :func:`german_high_speed` or :func:`china_ballastless`. Convention (see the
    module notes): one-sided in angular wavenumber, ``S`` in m^2/(rad/m), cross-level as
    the rail height difference.

    Attributes
    ----------
    name
        Label.
    source
        Where the coefficients come from.
    wavelength_range
        Wavelengths the spectrum is stated for, m (shortest, longest); :meth:`psd`
        extends the formulas beyond it.

    """

    name: str
    source: str
    wavelength_range: tuple[float, float]
    _components: tuple[tuple[str, _GermanComponent | _PowerLawComponent], ...] = field(repr=False)

    def _component(self, component: str) -> _GermanComponent | _PowerLawComponent:
        for name, comp in self._components:
            if name == component:
                return comp
        raise InvalidArgumentError(
            f"`component` must be one of {', '.join(COMPONENTS)}, not {component!r}",
            argument="component",
        )

    def psd(self, component: str, wavenumber: npt.ArrayLike) -> FloatArray | float:
        """One-sided PSD of ``component`` at angular wavenumbers, m^2/(rad/m).

        Parameters
        ----------
        component
            ``"vertical"``, ``"alignment"``, ``"cross_level"`` (rail height difference)
            or ``"gauge"``.
        wavenumber
            Angular wavenumber ``Omega = 2 pi / wavelength``, rad/m, positive; any shape.

        Returns
        -------
        float or ndarray
            The shape of ``wavenumber`` (a float for a scalar).

        """
        comp = self._component(component)
        w = finite_array("wavenumber", wavenumber)
        flat = w.ravel()
        check_entries("wavenumber", flat, flat > 0.0, "> 0 rad/m")
        return shaped(w.shape, np.ascontiguousarray(comp(flat), dtype=np.float64))

    def variance(
        self,
        component: str,
        wavelength_range: tuple[float, float] = DEFAULT_WAVELENGTH_RANGE,
    ) -> float:
        """Variance of ``component`` over a wavelength band, m^2 (integral of :meth:`psd`).

        Parameters
        ----------
        component
            As for :meth:`psd`.
        wavelength_range
            (shortest, longest) wavelength, m.

        Returns
        -------
        float

        """
        comp = self._component(component)
        lo, hi = _wavelength_band(wavelength_range)
        w_lo, w_hi = 2.0 * math.pi / hi, 2.0 * math.pi / lo
        pts = [p for p in comp.points if w_lo < p < w_hi]
        val, _err = quad(
            lambda x: float(comp(np.array([x]))[0]),
            w_lo,
            w_hi,
            points=pts or None,
            limit=200,
            epsrel=1e-10,
        )
        return float(val)

    def rms(
        self,
        component: str,
        wavelength_range: tuple[float, float] = DEFAULT_WAVELENGTH_RANGE,
    ) -> float:
        """Root mean square of ``component`` over a wavelength band, m.

        Parameters
        ----------
        component
            As for :meth:`psd`.
        wavelength_range
            (shortest, longest) wavelength, m.

        Returns
        -------
        float

        """
        return math.sqrt(self.variance(component, wavelength_range))


def german_high_speed(level: Literal["low", "high"] = "low") -> IrregularitySpectrum:
    """German high-speed track irregularity spectra (low or high interference).

    With Omega in rad/m:
    ``Sv = Av Wc^2 / ((W^2 + Wr^2)(W^2 + Wc^2))``, ``Sa`` the same with ``Aa``,
    ``Sg = Ag Wc^2 W^2 / ((W^2 + Wr^2)(W^2 + Wc^2)(W^2 + Ws^2))``. The published
    cross-level ``Sc = (Av / b^2) Wc^2 W^2 / (...)`` is the PSD of the cross-level
    **angle** (rad^2/(rad/m)), the rail height difference over ``2b`` (b = 0.75 m, half
    the rolling-circle distance); it is returned here as the height difference,
    ``(2b)^2 Sc = 4 Av Wc^2 W^2 / (...)`` in m^2/(rad/m). All one-sided (assumption, see
    the module notes).

    Parameters
    ----------
    level
        ``"low"`` or ``"high"`` interference. Default ``"low"`` (assumption: the level
        usually taken for high-speed lines).

    Returns
    -------
    IrregularitySpectrum

    """
    if level not in _GERMAN_A:
        raise InvalidArgumentError(
            f"`level` must be 'low' or 'high', not {level!r}", argument="level"
        )
    av, aa, ag = _GERMAN_A[level]
    b = _GERMAN_B
    comps = (
        ("vertical", _GermanComponent(av, highpass=False)),
        ("alignment", _GermanComponent(aa, highpass=False)),
        ("cross_level", _GermanComponent((2.0 * b) ** 2 * (av / b**2), highpass=True)),
        ("gauge", _GermanComponent(ag, highpass=True)),
    )
    return IrregularitySpectrum(
        name=f"German high-speed, {level} interference",
        source="German high-speed track spectra, low and high interference (transcription, "
        "grade B)",
        wavelength_range=DEFAULT_WAVELENGTH_RANGE,
        _components=comps,
    )


def china_ballastless() -> IrregularitySpectrum:
    """Chinese high-speed ballastless track spectrum (TB/T 3352-2014).

    ``S(f) = A / f^n`` piecewise, f in 1/m, S in mm^2/(1/m), stated for f from 0.005 to
    0.5 1/m (wavelengths 2 to 200 m; a transcription, grade B). Converted to
    this module's convention: ``S_Omega(Omega) = 1e-6 * S(Omega / 2 pi) / (2 pi)``
    m^2/(rad/m). Read as one-sided in f (assumption). Cross-level is the rail height
    difference, as tabulated. Beyond the stated range the end segments are extended.
    Adjacent segments meet to within 0.5 %.

    Returns
    -------
    IrregularitySpectrum

    """
    comps = tuple((name, _PowerLawComponent(bp, a, n)) for name, (bp, a, n) in _CHINA.items())
    return IrregularitySpectrum(
        name="China high-speed ballastless (TB/T 3352-2014)",
        source="TB/T 3352-2014, ballastless track spectrum (transcription, grade B)",
        wavelength_range=(1.0 / _CHINA_VALID_F[1], 1.0 / _CHINA_VALID_F[0]),
        _components=comps,
    )


# ---------------------------------------------------------------------------------------
# Irregularity series
# ---------------------------------------------------------------------------------------


def _frozen(name: str, value: npt.ArrayLike) -> FloatArray:
    """Return a read-only contiguous float64 copy of a finite array."""
    arr = np.array(finite_array(name, value), dtype=np.float64, order="C", copy=True)
    arr.flags.writeable = False
    return arr


@dataclass(frozen=True, eq=False)
class Irregularities:
    """Track irregularities at arc lengths ``s``: read-only contiguous float64 arrays, m.

    Construct from the four components; the rail-by-rail arrays are derived (see the
    module notes for the sign conventions).

    Attributes
    ----------
    s
        Arc lengths, m.
    vertical, alignment
        Vertical (z up) and lateral (y left) position of the track centre, m.
    cross_level
        Rail height difference ``z_left - z_right``, m.
    gauge
        Gauge deviation ``y_left - y_right``, m, positive when wider.
    period
        If set, the series repeats with this period, m, and :meth:`at` wraps around
        (generated series are exactly periodic over their grid); otherwise :meth:`at`
        refuses positions outside ``s``.
    left_vertical, right_vertical
        ``vertical +- cross_level / 2``, m.
    left_lateral, right_lateral
        ``alignment +- gauge / 2``, m.

    """

    s: FloatArray
    vertical: FloatArray
    alignment: FloatArray
    cross_level: FloatArray
    gauge: FloatArray
    period: float | None = None
    left_vertical: FloatArray = field(init=False, repr=False)
    right_vertical: FloatArray = field(init=False, repr=False)
    left_lateral: FloatArray = field(init=False, repr=False)
    right_lateral: FloatArray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        s = _frozen("s", self.s)
        set_(self, "s", s)
        for name in COMPONENTS:
            arr = _frozen(name, getattr(self, name))
            if arr.shape != s.shape:
                raise InvalidArgumentError(
                    f"`{name}` has shape {arr.shape}, `s` has {s.shape}", argument=name
                )
            set_(self, name, arr)
        if self.period is not None:
            p = number("period", self.period, minimum=0.0, strict=True)
            set_(self, "period", p)
            if s.ndim != 1 or s.size < 2 or not np.all(np.diff(s) > 0) or s[-1] - s[0] >= p:
                raise InvalidArgumentError(
                    "a periodic series needs `s` increasing and spanning less than `period`",
                    argument="period",
                    value=p,
                )
        half_c = 0.5 * self.cross_level
        half_g = 0.5 * self.gauge
        for name, arr in (
            ("left_vertical", self.vertical + half_c),
            ("right_vertical", self.vertical - half_c),
            ("left_lateral", self.alignment + half_g),
            ("right_lateral", self.alignment - half_g),
        ):
            arr.flags.writeable = False
            set_(self, name, arr)

    @classmethod
    def zero(cls, length: float, dx: float = DEFAULT_DX) -> Irregularities:
        """Return a perfect track (all irregularities zero) on the grid of a generated one.

        Parameters
        ----------
        length
            Length of the grid, m.
        dx
            Grid step, m (default :data:`DEFAULT_DX`).

        Returns
        -------
        Irregularities

        """
        n = _grid(length, dx)
        dx = float(dx)
        z = np.zeros(n)
        s = cast(FloatArray, np.arange(n) * dx)
        return cls(s, z, z, z, z, period=n * dx)

    def scaled(self, factor: float) -> Irregularities:
        """Return the irregularities with every component multiplied by ``factor``.

        The PSD of the result is ``factor**2`` times that of the original: the way to
        set a line's irregularity level against a measured quantity.

        Parameters
        ----------
        factor
            Amplitude factor, >= 0.

        Returns
        -------
        Irregularities

        """
        f = number("factor", factor, minimum=0.0)
        vertical, alignment, cross_level, gauge = (getattr(self, c) * f for c in COMPONENTS)
        return Irregularities(self.s, vertical, alignment, cross_level, gauge, period=self.period)

    @property
    def cross_level_angle(self) -> FloatArray:
        """Cross-level as an angle, rad: ``cross_level / RAIL_SPACING`` (left up positive)."""
        return self.cross_level / RAIL_SPACING

    def at(self, s_query: npt.ArrayLike) -> Irregularities:
        """Interpolate (linearly) to arbitrary arc lengths.

        Parameters
        ----------
        s_query
            Arc lengths, m, any shape. With :attr:`period` set they wrap around; otherwise
            they must lie within ``s``.

        Returns
        -------
        Irregularities
            At ``s_query`` (its shape), without a period.

        """
        s = self.s
        if s.ndim != 1 or s.size < 2 or not np.all(np.diff(s) > 0):
            raise InvalidArgumentError(
                "interpolation needs `s` 1-D and strictly increasing", argument="s"
            )
        q = finite_array("s_query", s_query)
        if self.period is None:
            flat = q.ravel()
            check_entries(
                "s_query", flat, (flat >= s[0]) & (flat <= s[-1]), f"within [{s[0]}, {s[-1]}] m"
            )
        vals = [np.interp(q, s, getattr(self, c), period=self.period) for c in COMPONENTS]
        return Irregularities(q, *vals)


def _grid(length: object, dx: object) -> int:
    """Validate a grid length and step; return the number of points ``floor(L/dx) + 1``."""
    step = number("dx", dx, minimum=0.0, strict=True)
    ell = number("length", length, minimum=0.0, strict=True)
    if ell < step:
        raise InvalidArgumentError(
            f"`length` = {ell} m is shorter than the grid step `dx` = {step} m",
            argument="length",
            value=ell,
        )
    ratio = ell / step
    if ratio + 1 > _MAX_POINTS:
        raise InvalidArgumentError(
            f"`length` / `dx` = {ratio:.3g} points exceed the limit {_MAX_POINTS}",
            argument="length",
            value=ell,
        )
    return int(math.floor(ratio * (1.0 + 1e-12))) + 1


def generate_irregularities(
    spectrum: IrregularitySpectrum,
    length: float,
    dx: float = DEFAULT_DX,
    *,
    seed: int | np.random.SeedSequence,
    wavelength_range: tuple[float, float] = DEFAULT_WAVELENGTH_RANGE,
) -> Irregularities:
    """Draw stationary random irregularities from ``spectrum`` (random-phase method).

    On the grid ``s = k dx``, ``k = 0 .. N - 1`` with ``N = floor(length / dx) + 1``, each
    component is ``x(s) = sum_j a_j cos(Omega_j s + theta_j)`` over the FFT wavenumbers
    ``Omega_j = 2 pi j / (N dx)`` that lie in the band (excluding 0 and the Nyquist
    wavenumber), summed by an inverse real FFT. The amplitudes are deterministic,
    ``a_j^2 / 2 = S(c_j) dOmega_j``: the band is cut into one cell per such bin (half the
    bin spacing either side, the outermost cells stretched or cut to the band edges),
    ``dOmega_j`` is the cell's width and ``c_j`` its centre. The phases ``theta_j`` are
    independent and uniform on ``[0, 2 pi)``, drawn from ``numpy.random.default_rng(seed)``
    for every bin, component by component in the order of :data:`COMPONENTS`. So the
    series has zero mean, its variance over the grid equals the band integral of the PSD
    (to the midpoint rule over the cells), it holds no energy at wavenumbers outside the
    band, it is close to
    Gaussian (a sum of many independent phases) and it is exactly periodic with period
    ``N dx`` (the result's :attr:`Irregularities.period`). The four components are
    independent.

    Parameters
    ----------
    spectrum
        The spectrum to draw from.
    length
        Length of the grid, m (at least the longest wavelength of the band).
    dx
        Grid step, m; at most half the shortest wavelength.
    seed
        Seed of the random generator (a non-negative int or a ``SeedSequence``); the same
        seed, length, step and spectrum give the same series.
    wavelength_range
        (shortest, longest) wavelength kept, m (default 1 to 80 m, the German spectra's
        range). Outside a spectrum's stated range its formulas are extended.

    Returns
    -------
    Irregularities

    """
    if not isinstance(spectrum, IrregularitySpectrum):
        raise InvalidArgumentError(
            f"`spectrum` must be an IrregularitySpectrum, not {type(spectrum).__name__}",
            argument="spectrum",
        )
    if isinstance(seed, bool) or not (
        isinstance(seed, np.random.SeedSequence)
        or (isinstance(seed, numbers.Integral) and int(seed) >= 0)
    ):
        raise InvalidArgumentError(
            f"`seed` must be a non-negative integer or a SeedSequence, not {seed!r}",
            argument="seed",
        )
    n = _grid(length, dx)
    step = float(dx)
    lam_lo, lam_hi = _wavelength_band(wavelength_range)
    if lam_lo < 2.0 * step:
        raise InvalidArgumentError(
            f"`dx` = {step} m cannot resolve the shortest wavelength {lam_lo} m of "
            "`wavelength_range` (needs dx <= shortest / 2)",
            argument="dx",
            value=step,
        )
    period = n * step
    if period < lam_hi:
        raise InvalidArgumentError(
            f"`length` = {float(length)} m is shorter than the longest wavelength {lam_hi} m "
            "of `wavelength_range`",
            argument="length",
            value=float(length),
        )
    d_omega = 2.0 * math.pi / period
    omega = np.arange(n // 2 + 1) * d_omega
    w_lo, w_hi = 2.0 * math.pi / lam_hi, 2.0 * math.pi / lam_lo
    band = (omega >= w_lo) & (omega <= w_hi)
    band[0] = False  # no mean
    if n % 2 == 0:
        band[-1] = False  # the Nyquist bin cannot carry a random phase
    idx = np.flatnonzero(band)
    if idx.size == 0:
        raise InvalidArgumentError(
            f"`wavelength_range` = ({lam_lo}, {lam_hi}) m holds no wavenumber of the "
            f"{period} m grid (spacing {d_omega:.3g} rad/m): widen it or lengthen the series",
            argument="wavelength_range",
        )
    # Cells: each bin's half-spacing either side; the outermost cells reach the band edges.
    left = omega[idx] - 0.5 * d_omega
    right = omega[idx] + 0.5 * d_omega
    left[0], right[-1] = w_lo, w_hi
    width = right - left
    centre = 0.5 * (left + right)

    rng = np.random.default_rng(seed)
    series = []
    for comp_name in COMPONENTS:
        theta = rng.uniform(0.0, 2.0 * math.pi, size=omega.size)
        amp = np.zeros(omega.size)
        amp[idx] = np.sqrt(2.0 * spectrum._component(comp_name)(centre) * width)
        # irfft: x_k = (2/N) Re(sum X_j e^{2 pi i j k / N}) for 0 < j < N/2.
        coeffs = 0.5 * n * amp * np.exp(1j * theta)
        series.append(np.fft.irfft(coeffs, n=n))
    vertical, alignment, cross_level, gauge = series
    s = cast(FloatArray, np.arange(n) * step)
    return Irregularities(s, vertical, alignment, cross_level, gauge, period=period)
