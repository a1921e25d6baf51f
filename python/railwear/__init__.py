"""railwear: open wheel-wear prediction for high-speed trains.

Pipeline stages, one module each: ``profiles`` (wheel and rail profiles), ``geometry``
(wheelset-track contact geometry, equivalent conicity), ``contact`` (Hertz, Kalker,
FASTSIM), ``gear`` (the traction transmission: gear mesh element, motor, drive train),
``track`` (track cases: their design geometry), ``irregularities`` (track
irregularity spectra and generated series), ``line`` (a line as data: its curves and
their shares), ``measured`` (a recording car's geometry records), ``irregularity_records``
(its irregularity records and their spectra), ``vehicle`` (the cars on the track),
``wear`` (Archard with Jendel's map, T-gamma); ``config`` (what a cycle runs:
:class:`Cycle` of line, cars, :class:`Track`, :class:`WearModel`, :class:`Numerics`),
``cycle`` (running it), ``store`` (its folder: checkpoint and results file), ``results``
(:class:`CycleResult`, the NetCDF file) and ``plots`` follow; sweeps run the cycle many
times (``sweep`` with ``sweep_spec``, ``sweep_backends``, ``sweep_store``,
``sweep_report``).
"""

from railwear import contact, errors, gear, geometry, irregularities, profiles, track, vehicle
from railwear._core import __version__
from railwear.config import Cycle, Numerics, Track, WearModel

__all__ = [
    "Cycle",
    "Numerics",
    "Track",
    "WearModel",
    "__version__",
    "contact",
    "errors",
    "gear",
    "geometry",
    "irregularities",
    "profiles",
    "track",
    "vehicle",
]
