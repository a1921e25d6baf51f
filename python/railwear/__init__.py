"""railwear: open wheel-wear prediction for high-speed trains.

Pipeline stages, one module each: ``profiles`` (wheel and rail profiles), ``geometry``
(wheelset-track contact geometry, equivalent conicity), ``contact`` (Hertz, Kalker,
FASTSIM), ``gear`` (the traction transmission: gear mesh element, motor, drive train),
``track`` (track cases: their design geometry), ``irregularities`` (track
irregularity spectra and generated series), ``line`` (a line as data: its curves and
their shares) with ``line_files`` (its TOML and CSV files), ``measured`` (a recording
car's geometry records), ``irregularity_records`` (its irregularity records and their
spectra), ``car_model`` (the cars: car files, presets, parameters), ``vehicle`` (a car
run on the track), ``wear`` (Archard with Jendel's map, T-gamma); ``config`` (what a
cycle runs: :class:`Cycle` of line, cars, :class:`Track`, :class:`WearModel`,
:class:`Numerics`), ``cycle`` (running it), ``store`` (its folder: checkpoint and results
file), ``results`` (:class:`CycleResult`, the NetCDF file), ``plots`` (single stages'
figures) and ``cycle_plots`` follow; ``calibrate`` fits the wear scale to
``wear_measurements``; sweeps run the cycle many times (``sweep`` with ``sweep_spec``,
``sweep_parameters``, ``sweep_checks``, ``sweep_backends``, ``sweep_store``, ``sweep_report``,
``sweep_plots``).
"""

from railwear import (
    car_model,
    contact,
    errors,
    gear,
    geometry,
    irregularities,
    profiles,
    track,
    vehicle,
)
from railwear._core import __version__
from railwear.config import Cycle, Numerics, Track, WearModel

__all__ = [
    "Cycle",
    "Numerics",
    "Track",
    "WearModel",
    "__version__",
    "car_model",
    "contact",
    "errors",
    "gear",
    "geometry",
    "irregularities",
    "profiles",
    "track",
    "vehicle",
]
