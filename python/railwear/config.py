"""What a re-profiling cycle runs: the line, the cars, the track, the wear model, the numerics.

A :class:`Cycle` composes four parts, each a frozen dataclass a user builds on its own
(as PyBaMM keeps model, parameters, solver and experiment apart):

- the **line** (a line file or the paper's Table 1, :mod:`railwear.line`) and the **cars**
  (preset names or car files, :mod:`railwear.vehicle`), with the wheels they run on;
- the **track** (:class:`Track`): rail profile and inclination, friction, irregularities;
- the **wear model** (:class:`WearModel`): the law, its coefficients and scale, the
  hardness, how the patch's slip is read;
- the **numerics** (:class:`Numerics`): mileage steps, case length, sampling, drive step,
  wear grid and smoothing.

Running one is :func:`railwear.cycle.run_cycle`, its results go into a
:class:`railwear.store.Store`. A field is addressed by its dotted path (``"speed"``,
``"wear.scale"``, ``"numerics.step_distance"``) in :meth:`Cycle.updated`, the sweep
specs and error messages. The former flat ``CycleConfig`` fields map to these paths
(:data:`FLAT_FIELDS`, :meth:`Cycle.from_flat`), which reads checkpoints written before.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import typing
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, cast

from railwear import car_model, geometry, irregularity_records, vehicle, wear
from railwear.errors import InvalidArgumentError
from railwear.irregularities import (
    Irregularities,
    IrregularitySpectrum,
    china_ballastless,
    generate_irregularities,
    german_high_speed,
)
from railwear.line import Case, Line
from railwear.line_files import read_line

__all__ = [
    "FIELD_WEAR_SCALES",
    "FLAT_FIELDS",
    "GROUPS",
    "SPECTRA",
    "Cycle",
    "Numerics",
    "Track",
    "WearModel",
]

#: The cycle's wear scale (:attr:`WearModel.scale`) for each contact model: FITTED to
#: :data:`railwear.wear_measurements.CHINESE_EMU_FIELD` (the mean tread wear rate of the cycle's
#: two cars over 210,000 km equal to the field's 0.0325 mm per 10,000 km), not a check of
#: anything. Each was found by running the default cycle with that contact model and
#: fitting again until the run reproduces the rate (the profile's evolution makes the depth
#: grow less than in proportion to the scale; VALIDATION.md, "Calibration"). Hertz: 0.01255
#: (from the first step of the run with Jendel's coefficients as published) gave 0.0128 mm
#: per 10,000 km, 0.0319 gave 0.0264, and 0.0417 (a power law through the two) gave 0.0328.
#: Kik–Piotrowski (the default model): 0.0417 (Hertz's) gave 0.0212 mm per 10,000 km, and
#: 0.0726 (through it with the exponent of Hertz's two runs, 0.77) gave 0.0320, whose refit,
#: 0.0737, is 1.5 % away, a fifth of its 1-sigma uncertainty (0.0057): 0.0726 stands.
FIELD_WEAR_SCALES: dict[str, float] = {"kik-piotrowski": 0.0726, "hertz": 0.0417}
#: The key :meth:`Cycle.written` adds for a non-Hertzian run whose wear ran on each patch.
WEAR_ON_PATCH = "wear_on_patch"
#: Irregularity spectra by name.
SPECTRA: dict[str, Callable[[], IrregularitySpectrum]] = {
    "german-low": lambda: german_high_speed("low"),
    "german-high": lambda: german_high_speed("high"),
    "china": china_ballastless,
}


@dataclass(frozen=True)
class Track:
    """The rails of the line and their irregularities.

    Attributes
    ----------
    rail_profile
        The rail profile: a built-in name or a profile file
        (:func:`railwear.profiles.resolve`). Default 60E1, which stands in for the paper's
        CHN60 rail (no published definition of CHN60 was found; 60E1's head is 72 mm wide
        against 73, the inclination the same).
    rail_inclination
        Rail inclination, rad (default 1:40, the paper's).
    friction
        Wheel-rail coefficient of friction, for the dynamics and the wear model (default
        :data:`railwear.vehicle.FRICTION`).
    spectrum
        Irregularity spectrum: ``"china"`` (the default: the Chinese ballastless spectrum,
        TB/T 3352, for the paper's Chinese high-speed main line; with it the tangent
        track's largest longitudinal creep forces are 7.5 kN (motor car) and 3.5 kN
        (unpowered car) against the paper's 13.2 and 9.2 kN, with the German
        low-interference spectrum 17.1 and 15.8 kN), ``"german-low"`` or
        ``"german-high"``.
    irregularity_scale
        Amplitude factor on the irregularities drawn from ``spectrum`` (PSD times its
        square). FITTED, not from a source: the paper's line is "a typical Chinese
        high-speed main line" with measured irregularities it does not give; it states
        the largest longitudinal creep forces on tangent track at 300 km/h, 13.2 kN
        (motor car) and 9.2 kN (unpowered car). With TB/T 3352 and LMA wheels on 60E1 the
        largest force on any wheel of the unpowered car over 2 km of tangent (seed 1) is
        3.5 kN as published and 9.2 kN at 2.07 times its amplitude, the value fitted; the
        motor car's on the same statistic is then 14.0 kN, a check (+6 %; VALIDATION.md).
    seed
        Seed of the irregularities. Every case draws its series with this seed, but the
        series' lengths differ with the cases', so the realisations differ from case to
        case (the paper ran one measured set); every step repeats the same ones.
    irregularity_record
        A measured irregularity record (CSV,
        :func:`railwear.irregularity_records.read_irregularities`) to run instead of the
        irregularities drawn from ``spectrum``: every case runs on it from its start, as
        measured (``spectrum``, ``seed`` and ``irregularity_scale`` then do not apply; the
        scale must stay at its default). It must span the longest case and 25 m more. Each
        run reads it (once per process): a pool on other machines needs the path there.

    """

    rail_profile: str = "60E1"
    rail_inclination: float = geometry.INCLINATION_1_40
    friction: float = vehicle.FRICTION
    spectrum: str = "china"
    irregularity_scale: float = 2.07
    seed: int = 1
    irregularity_record: str | None = None

    def irregularities(self, length: float) -> Irregularities:
        """Return the irregularities a run over a case of ``length`` m meets.

        Drawn from the spectrum over the case's length and 200 m more, or the measured
        record from the case's start.
        """
        if self.irregularity_record is None:
            spectrum = SPECTRA[self.spectrum]()
            irr = generate_irregularities(spectrum, length + 200.0, seed=self.seed)
            return irr.scaled(self.irregularity_scale)
        record = irregularity_records.load_record(self.irregularity_record)
        return irregularity_records.covering(record, length, source=self.irregularity_record)


@dataclass(frozen=True)
class WearModel:
    """The wear law and how it reads the contact.

    Attributes
    ----------
    law
        ``"archard"`` (the paper's: Archard with Jendel's map) or ``"t-gamma"`` (the USFD
        wear function of the contact patch energy per area; no band).
    coefficients
        Jendel's coefficients: ``"paper"`` (the medians), ``"lower"`` or ``"upper"``.
    scale
        Factor on the wear law's coefficients (on every region of the map, or on the
        T-gamma rate): the calibration of laboratory coefficients to a fleet's measured
        wear (:mod:`railwear.calibrate`; ``railwear calibrate``). 1 is the law as
        published. Default None: the field scale of the cycle's contact model
        (:data:`FIELD_WEAR_SCALES`, :meth:`Cycle.wear_scale`), FITTED to the tread wear
        rate of Chinese EMUs (Hou, Liu, Hu 2022), not to the paper.
    hardness
        Hardness of the wheel, Pa, for Archard's law and the map's K1 threshold
        ``p > 0.8 H`` (default :data:`railwear.wear.HARDNESS`, 300 HB, an assumption; the
        depth scales as 1/H where no contact reaches K1).
    slip_model
        How the wear model reads the patch's slip (:func:`railwear.wear.patch_wear`):
        ``"carter"`` (the default: each strip's frictional work from the creep forces, at
        the slip velocities of its exact 2-D solution; within 25 % of Kalker's exact
        theory, VALIDATION.md), or for comparison ``"rigid"``, ``"local"`` or
        ``"rigid-sliding"`` (FASTSIM's slip field read three ways).

    """

    law: str = "archard"
    coefficients: str = "paper"
    scale: float | None = None
    hardness: float = wear.HARDNESS
    slip_model: str = "carter"

    def wear_law(self) -> wear.Law:
        """Return the law :func:`railwear.wear.accumulate` takes (K as published, unscaled)."""
        if self.law == "t-gamma":
            return "t-gamma"
        return typing.cast(wear.JendelMap, getattr(wear.JendelMap, self.coefficients)())


@dataclass(frozen=True)
class Numerics:
    """How finely the cycle is computed.

    Attributes
    ----------
    step_distance
        Mileage between profile updates, m (paper: 1500 km; the update is first order in
        it: 750 km deepens the default cycle's final depths by 1 to 2 %, VALIDATION.md).
    max_step_depth
        If set, a step is shortened so that no point of either car's profile wears deeper
        than this, m (both cars take the same, the faster-wearing car's, distance). Not
        the default: at 40 um (half the steps) the final profiles are 4.3 % off the 1500-km
        steps' in L2 (VALIDATION.md, "Mileage step and sampling rate").
    case_length
        If set, each track case is shortened to this length, m (for quick runs); the
        line's shares are kept.
    output_rate
        Contact samples per second for the wear model, Hz (250: a sample every 0.33 m at
        300 km/h, against the 1 m shortest wavelength of the generated irregularities).
    drive_step
        The motor car's drive step, s (10 steps per mesh period at 300 km/h, the low end
        of the 10 to 20 a time-varying mesh stiffness needs: against the single-rate
        solution at 1e-5 s the mesh-force std agrees to 1.3 %, the DTE std to 3.1 %, the
        contact-stress std to 4.9 %, against 0.7, 2.6 and 4.3 % at 2e-5 s, and the motor
        car runs 27 % faster).
    grid_step
        Spacing of the wear-depth grid along the wheel profile's arc length, m.
    smoothing
        Cut-off wavelength of the Gaussian filter applied to each step's wear depth, m
        (assumption: a few millimetres removes the sampling noise of the contact
        positions without flattening the wear band).

    """

    step_distance: float = 1500e3
    max_step_depth: float | None = None
    case_length: float | None = None
    output_rate: float = 250.0
    drive_step: float = 4e-5
    grid_step: float = 2.5e-4
    smoothing: float = 0.004


#: The parts of a :class:`Cycle` and their types, by field name.
GROUPS: dict[str, type[Track] | type[WearModel] | type[Numerics]] = {
    "track": Track,
    "wear": WearModel,
    "numerics": Numerics,
}


@dataclass(frozen=True)
class Cycle:
    """A re-profiling cycle: the line, the cars and their wheels, track, wear and numerics.

    Attributes
    ----------
    line
        The line: None or ``"paper"`` for the paper's Table 1 (:meth:`Line.paper`), or a
        line file, TOML or CSV, or a measured geometry record (:func:`read_line`; the
        format in :mod:`railwear.line_files`).
    cars
        Cars to wear: preset names (``"motor"``, ``"unpowered"``) or car file paths
        (``.toml``, :meth:`railwear.car_model.Car.from_file`); each is the car's key in the
        results.
    car_parameters
        Per car, parameters of its car file changed from their values there, e.g.
        ``{"motor": {"yaw_damper_c1": 1.2e6}}`` (names, units and sources:
        :meth:`railwear.car_model.Car.parameter_table`).
    wheel_profile
        The new wheel profile: a built-in name or a profile file. Default: the paper's
        LMA wheel; ``"S1002"`` is the European alternative (designed for 1360 mm flange
        back: see ``flange_back``).
    flange_back
        Flange-back spacing of the wheelsets, m (default
        :data:`railwear.geometry.FLANGE_BACK_CRH380A`, the car's 1353 mm;
        :data:`railwear.geometry.FLANGE_BACK_S1002`, 1360 mm, is the mounting S1002 is
        designed for, with which the preset hunts: VALIDATION.md).
    contact_model
        The wheel-rail normal contact of the dynamics and the wear: ``"kik-piotrowski"``
        (the default: the non-Hertzian patches of the profiles' overlap,
        :mod:`railwear.nonhertzian`, each sample wearing on its own patch,
        :class:`railwear.vehicle.PatchShapes`, with the ``"carter"`` slip model) or
        ``"hertz"`` (the paper's: a Hertz ellipse at each rigid contact point). The
        default is chosen by a measurement: on the cycle's worn wheels, where the cars
        run, the non-Hertzian patches put the load where CONTACT's exact solution does
        (an eighth to a seventh of it misplaced, by Hertz's ellipses about half;
        VALIDATION.md).
    speed
        Running speed, m/s (paper: 300 km/h).
    total_distance
        Re-profiling mileage, m (paper: about 210,000 km).
    track, wear, numerics
        :class:`Track`, :class:`WearModel`, :class:`Numerics`.

    """

    line: str | None = None
    cars: tuple[str, ...] = ("motor", "unpowered")
    car_parameters: dict[str, dict[str, float]] = field(default_factory=dict)
    wheel_profile: str = "LMA"
    flange_back: float = geometry.FLANGE_BACK_CRH380A
    contact_model: str = "kik-piotrowski"
    speed: float = 300 / 3.6
    total_distance: float = 210_000e3
    track: Track = field(default_factory=Track)
    wear: WearModel = field(default_factory=WearModel)
    numerics: Numerics = field(default_factory=Numerics)

    @classmethod
    def paper(cls) -> Cycle:
        """Return the paper's cycle: both cars, 210,000 km in steps of 1500 km, 300 km/h."""
        return cls()

    @classmethod
    def quick(cls) -> Cycle:
        """Return a smoke test: three steps of 1500 km on cases shortened to 400 m."""
        return cls(total_distance=3 * 1500e3, numerics=Numerics(case_length=400.0))

    @staticmethod
    def fields() -> dict[str, Any]:
        """Return every field's dotted path and type hint (``"wear.hardness": float``)."""
        return dict(_field_table())

    def value(self, path: str) -> Any:
        """Return the field at the dotted ``path`` (``"wear.scale"``)."""
        if path not in _field_table():
            raise InvalidArgumentError(_unknown(path), argument=path)
        head, _, rest = path.partition(".")
        obj = getattr(self, head)
        return getattr(obj, rest) if rest else obj

    def updated(self, values: Mapping[str, object]) -> Cycle:
        """Return a copy with the fields at the dotted paths of ``values`` replaced.

        Raises
        ------
        InvalidArgumentError
            An unknown path (with the new path of a former flat field).

        """
        known = _field_table()
        top: dict[str, Any] = {}  # the values are checked by validate
        parts: dict[str, dict[str, object]] = {}
        for path, v in values.items():
            if path not in known:
                raise InvalidArgumentError(_unknown(path), argument=path)
            head, _, rest = path.partition(".")
            if rest:
                parts.setdefault(head, {})[rest] = v
            else:
                top[path] = v
        for head, changes in parts.items():
            top[head] = dataclasses.replace(getattr(self, head), **changes)
        return dataclasses.replace(self, **top)

    def wear_scale(self) -> float:
        """Return the wear scale the cycle applies.

        ``wear.scale``, or by default the field scale of its contact model
        (:data:`FIELD_WEAR_SCALES`).
        """
        if self.wear.scale is not None:
            return self.wear.scale
        if self.contact_model not in FIELD_WEAR_SCALES:
            raise InvalidArgumentError(
                f"`contact_model` {self.contact_model!r} has no field wear scale: one of "
                f"{', '.join(FIELD_WEAR_SCALES)}, or set `wear.scale`",
                argument="contact_model",
            )
        return FIELD_WEAR_SCALES[self.contact_model]

    def resolved(self) -> Cycle:
        """Return the same cycle with the wear scale it applies written out.

        Two cycles that run alike compare equal resolved (a default scale and the value
        it stands for); results files and run identities hold the resolved cycle.
        """
        wear = dataclasses.replace(self.wear, scale=self.wear_scale())
        return dataclasses.replace(self, wear=wear)

    def to_dict(self) -> dict[str, Any]:
        """Return the cycle as plain data (nested by part; JSON-ready)."""
        d = dataclasses.asdict(self)
        d["cars"] = list(self.cars)
        return d

    def written(self) -> dict[str, Any]:
        """Return the data a run writes of its cycle (checkpoint, results file, run id).

        The resolved cycle (:meth:`resolved`), and with a non-Hertzian contact the mark
        that its wear ran on each patch (:data:`WEAR_ON_PATCH`), which runs before that
        (the wear on the table's equivalent ellipse) lack.
        """
        d = self.resolved().to_dict()
        if self.contact_model != "hertz":
            d[WEAR_ON_PATCH] = True
        return d

    @classmethod
    def from_written(cls, data: Mapping[str, Any]) -> Cycle:
        """Return the cycle of a configuration an earlier run wrote (:meth:`written`).

        As :meth:`from_dict`, but a field it lacks takes the value of the version that
        wrote it, not today's default: a configuration without ``contact_model`` was run
        with Hertz contact (the only model before it was a choice).

        Raises
        ------
        InvalidArgumentError
            A non-Hertzian run without :data:`WEAR_ON_PATCH`: written by a version whose
            non-Hertzian wear ran on the equivalent ellipse, results this version does not
            reproduce.

        """
        d = dict(data)
        on_patch = bool(d.pop(WEAR_ON_PATCH, False))
        d.setdefault("contact_model", "hertz")
        cfg = cls.from_dict(d)
        if cfg.contact_model != "hertz" and not on_patch:
            raise InvalidArgumentError(
                f"a {cfg.contact_model} run written by an earlier railwear, whose wear ran "
                "on the contact table's equivalent ellipse rather than on each patch: its "
                "results are not this version's (run it again)",
                argument="contact_model",
            )
        return cfg

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Cycle:
        """Return the cycle of :meth:`to_dict`'s data, or of a former flat ``CycleConfig``'s.

        Raises
        ------
        InvalidArgumentError
            An unknown field.

        """
        if not any(isinstance(data.get(g), Mapping) for g in GROUPS):
            return cls.from_flat(data)
        flat: dict[str, object] = {}
        for key, v in data.items():
            if key in GROUPS and isinstance(v, Mapping):
                flat.update({f"{key}.{k}": w for k, w in v.items()})
            else:
                flat[key] = v
        return cls().updated(_tupled(flat))

    @classmethod
    def from_flat(cls, data: Mapping[str, Any]) -> Cycle:
        """Return the cycle of a former flat ``CycleConfig``'s fields (:data:`FLAT_FIELDS`).

        Raises
        ------
        InvalidArgumentError
            A field that was never a ``CycleConfig`` field.

        """
        values: dict[str, object] = {}
        for key, v in data.items():
            path = FLAT_FIELDS.get(key, key)
            values[path] = v
        return cls().updated(_tupled(values))

    def step_rule(self) -> str:
        """Say in words how the mileage steps are chosen (for summaries)."""
        n = self.numerics
        km = f"{n.step_distance / 1e3:.0f} km"
        if n.max_step_depth is None:
            return f"steps of {km}"
        return (
            f"steps of up to {km}, each cut so that the faster-wearing car's deepest point "
            f"wears {n.max_step_depth * 1e6:g} um"
        )

    def line_data(self) -> Line:
        """Return the line (the paper's Table 1 for None or ``"paper"``)."""
        return Line.paper() if self.line in (None, "paper") else read_line(self.line)

    def cases(self) -> tuple[Case, ...]:
        """Return the line's cases, shortened to ``numerics.case_length`` when set.

        A design case is never shortened below its transitions plus 100 m of curve
        (:meth:`Line.cases`).
        """
        return self.line_data().cases(self.numerics.case_length)

    def validate(self) -> None:
        """Raise :class:`InvalidArgumentError` naming the first bad field by its path."""
        for part, cls in GROUPS.items():
            if not isinstance(getattr(self, part), cls):
                raise InvalidArgumentError(
                    f"`{part}` must be a {cls.__name__}, got {type(getattr(self, part)).__name__}",
                    argument=part,
                )
        tr, wm, nu = self.track, self.wear, self.numerics
        for path, v in (
            ("total_distance", self.total_distance),
            ("speed", self.speed),
            ("flange_back", self.flange_back),
            ("track.friction", tr.friction),
            ("wear.scale", self.wear_scale()),
            ("wear.hardness", wm.hardness),
            ("numerics.step_distance", nu.step_distance),
            ("numerics.smoothing", nu.smoothing),
            ("numerics.output_rate", nu.output_rate),
            ("numerics.drive_step", nu.drive_step),
            ("numerics.grid_step", nu.grid_step),
        ):
            if not (_is_number(v) and math.isfinite(v) and v > 0):
                raise InvalidArgumentError(f"`{path}` must be > 0, got {v!r}", argument=path)
        # Wheelsets of standard gauge have flange backs of 1.353 to 1.360 m; a value in
        # the thousands is one in millimetres.
        fb = self.flange_back
        if 1200.0 <= fb <= 1500.0:
            raise InvalidArgumentError(
                f"`flange_back` = {fb:g} looks like millimetres: give it in metres, e.g. "
                f"{fb / 1e3:g}",
                argument="flange_back",
            )
        if not 1.2 <= fb <= 1.5:
            raise InvalidArgumentError(
                f"`flange_back` must be a standard-gauge flange-back spacing in metres, "
                f"1.2 to 1.5 m (the car's 1.353), got {fb:g}",
                argument="flange_back",
            )
        hb = wm.hardness
        if not 1e8 <= hb <= 2e10:
            brinell = " (looks like Brinell)" if 100.0 <= hb <= 800.0 else ""
            raise InvalidArgumentError(
                f"`wear.hardness` = {hb:g}{brinell} must be in Pa, 1e8 to 2e10 (300 HB is 2.94e9)",
                argument="wear.hardness",
            )
        tilt = tr.rail_inclination
        if not (_is_number(tilt) and 0 <= tilt < 0.2):
            raise InvalidArgumentError(
                f"`track.rail_inclination` must be in [0, 0.2) rad, got {tilt!r}",
                argument="track.rail_inclination",
            )
        for path, name in (
            ("wheel_profile", self.wheel_profile),
            ("track.rail_profile", tr.rail_profile),
        ):
            if not isinstance(name, str):
                raise InvalidArgumentError(
                    f"`{path}` must be a profile name or file path (a string)", argument=path
                )
        scale = tr.irregularity_scale
        if not (_is_number(scale) and math.isfinite(scale) and scale >= 0):
            raise InvalidArgumentError(
                f"`track.irregularity_scale` must be >= 0, got {scale!r}",
                argument="track.irregularity_scale",
            )
        if isinstance(tr.seed, bool) or not isinstance(tr.seed, int):
            raise InvalidArgumentError(
                f"`track.seed` must be a whole number, got {tr.seed!r}", argument="track.seed"
            )
        self._validate_cars()
        _choice("contact_model", self.contact_model, vehicle.CONTACT_MODELS)
        _choice("track.spectrum", tr.spectrum, tuple(sorted(SPECTRA)))
        _choice("wear.slip_model", wm.slip_model, ("carter", "rigid", "local", "rigid-sliding"))
        if self.contact_model != "hertz" and wm.slip_model != "carter":
            raise InvalidArgumentError(
                f"`wear.slip_model` {wm.slip_model!r} reads FASTSIM's cells on a Hertz "
                f"ellipse; with `contact_model` {self.contact_model!r} the wear runs on each "
                'non-elliptic patch and takes "carter"',
                argument="wear.slip_model",
            )
        _choice("wear.law", wm.law, ("archard", "t-gamma"))
        _choice("wear.coefficients", wm.coefficients, ("paper", "lower", "upper"))
        msd = nu.max_step_depth
        if msd is not None and not (_is_number(msd) and math.isfinite(msd) and 0 < msd < 1e-3):
            raise InvalidArgumentError(
                "`numerics.max_step_depth` must be a depth in metres above 0 and below 1 mm, "
                f"or None, got {msd!r}",
                argument="numerics.max_step_depth",
            )
        cl = nu.case_length
        if cl is not None and not (_is_number(cl) and cl > 100.0):
            raise InvalidArgumentError(
                "`numerics.case_length` must be > 100 m", argument="numerics.case_length"
            )
        for path, file in (
            ("line", self.line),
            ("track.irregularity_record", tr.irregularity_record),
        ):
            if not isinstance(file, str | None):
                raise InvalidArgumentError(f"`{path}` must be a file path or None", argument=path)
        cases = self.cases()  # reads the line: a bad file is named with its row and key
        record = tr.irregularity_record
        if record is not None:
            if tr.irregularity_scale != Track.irregularity_scale:
                raise InvalidArgumentError(
                    "`track.irregularity_scale` scales the generated irregularities; a "
                    "measured `track.irregularity_record` runs as measured (scale it in its "
                    "file)",
                    argument="track.irregularity_scale",
                )
            longest = max(cases, key=lambda c: c.length)
            try:
                irregularity_records.covering(
                    irregularity_records.load_record(record), longest.length, source=record
                )
            except InvalidArgumentError as exc:
                if exc.argument != "irregularity_record":
                    raise  # a file error, named with its row and column
                raise InvalidArgumentError(
                    f"`track.irregularity_record`: {exc}", argument="track.irregularity_record"
                ) from exc

    def _validate_cars(self) -> None:
        if not self.cars or len(set(self.cars)) != len(self.cars):
            raise InvalidArgumentError(
                f"`cars` must name one car or more, each once: {self.cars!r}", argument="cars"
            )
        for c in self.cars:
            try:
                car_model.Car.load(c)
            except InvalidArgumentError as exc:
                raise InvalidArgumentError(f"`cars`: {exc}", argument="cars") from exc
        if not isinstance(self.car_parameters, Mapping):
            raise InvalidArgumentError(
                "`car_parameters` must map car names to {parameter: value}",
                argument="car_parameters",
            )
        for car, overrides in self.car_parameters.items():
            if not isinstance(overrides, Mapping):
                raise InvalidArgumentError(
                    f"`car_parameters` of the {car} car must be a {{parameter: value}} map",
                    argument="car_parameters",
                )
            if car not in self.cars:
                raise InvalidArgumentError(
                    f"`car_parameters` names the car {car!r}, which is not in `cars`",
                    argument="car_parameters",
                )
            try:
                car_model.Car.load(car, overrides)
            except InvalidArgumentError as exc:
                raise InvalidArgumentError(
                    f"`car_parameters` of the {car} car: {exc}", argument="car_parameters"
                ) from exc


@functools.cache
def _field_table() -> dict[str, Any]:
    # Computed once: typing.get_type_hints costs about 1 ms, and sweeps call updated()
    # and value() several times per run.
    hints = typing.get_type_hints(Cycle)
    out: dict[str, Any] = {}
    for f in dataclasses.fields(Cycle):
        if f.name in GROUPS:
            part = typing.get_type_hints(GROUPS[f.name])
            out.update(
                {f"{f.name}.{g.name}": part[g.name] for g in dataclasses.fields(GROUPS[f.name])}
            )
        else:
            out[f.name] = hints[f.name]
    return out


#: The former flat ``CycleConfig`` fields whose path changed, and their paths.
FLAT_FIELDS = {
    "spectrum": "track.spectrum",
    "irregularity_scale": "track.irregularity_scale",
    "seed": "track.seed",
    "irregularity_record": "track.irregularity_record",
    "friction": "track.friction",
    "rail_profile": "track.rail_profile",
    "rail_inclination": "track.rail_inclination",
    "wear_law": "wear.law",
    "wear_map": "wear.coefficients",
    "wear_scale": "wear.scale",
    "hardness": "wear.hardness",
    "slip_model": "wear.slip_model",
    "step_distance": "numerics.step_distance",
    "max_step_depth": "numerics.max_step_depth",
    "case_length": "numerics.case_length",
    "output_rate": "numerics.output_rate",
    "drive_step": "numerics.drive_step",
    "grid_step": "numerics.grid_step",
    "smoothing": "numerics.smoothing",
}


def _unknown(path: str) -> str:
    if path in FLAT_FIELDS:
        return f"`{path}` is now `{FLAT_FIELDS[path]}` (the cycle's fields are grouped)"
    return f"`{path}` is not a field of the cycle (its fields: {', '.join(Cycle.fields())})"


def _tupled(values: dict[str, object]) -> dict[str, object]:
    if isinstance(values.get("cars"), list):
        values["cars"] = tuple(cast(list[str], values["cars"]))
    return values


def _is_number(v: object) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)


def _choice(path: str, value: object, choices: tuple[str, ...]) -> None:
    if value not in choices:
        listed = ", ".join(choices[:-1]) + f" or {choices[-1]}"
        raise InvalidArgumentError(f"`{path}` must be {listed}, got {value!r}", argument=path)
