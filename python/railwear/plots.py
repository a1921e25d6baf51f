"""Plots (matplotlib, PNG) of the pipeline's stages, and what every railwear figure shares.

The figures of single stages (creep laws, contact geometry, the drive train, vehicle runs,
a car's layout, irregularity spectra) are here, with the styles and the writer
(:func:`save`) that the figures of a cycle (:mod:`railwear.cycle_plots`) use too; a
sweep's figures are in :mod:`railwear.sweep_plots`.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import numpy.typing as npt  # noqa: E402

if TYPE_CHECKING:
    from collections.abc import Mapping

    from railwear.car_model import Car
    from railwear.irregularities import IrregularitySpectrum
    from railwear.irregularity_records import SpectrumEstimate

__all__ = [
    "car_layout",
    "car_style",
    "case_color",
    "contact_geometry",
    "creep_force_curves",
    "drivetrain_response",
    "irregularity_spectra",
    "legend_right",
    "save",
    "vehicle_runs",
]


def creep_force_curves(
    creepage: npt.NDArray[np.float64],
    curves: dict[str, npt.NDArray[np.float64]],
    mu_n: float,
    path: Path,
    *,
    title: str,
) -> Path:
    """Plot normalised creep force ``-F / (mu N)`` against creepage for several laws.

    Parameters
    ----------
    creepage
        Creepage values (x axis), dimensionless.
    curves
        Label -> force (N) at each creepage.
    mu_n
        Friction limit mu N, N, for the normalisation.
    path
        PNG file to write.
    title
        Plot title.

    Returns
    -------
    Path
        The file written.

    """
    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=120)
    for label, force in curves.items():
        ax.plot(creepage * 1e3, -np.asarray(force) / mu_n, label=label)
    ax.axhline(1.0, color="0.6", lw=0.8, ls=":")
    ax.set_xlabel("creepage (‰)")
    ax.set_ylabel("normalised creep force $-F/(\\mu N)$")
    ax.set_ylim(0.0, 1.15)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)
    return save(fig, path)


def contact_geometry(
    y: npt.NDArray[np.float64],
    delta_r: npt.NDArray[np.float64],
    contact_angle_left: npt.NDArray[np.float64],
    wheel_y_left: npt.NDArray[np.float64],
    path: Path,
    *,
    title: str,
) -> Path:
    """Plot a contact table: rolling-radius difference, contact angle and contact position.

    Parameters
    ----------
    y
        Lateral displacements of the wheelset, m.
    delta_r
        Rolling-radius difference (left minus right), m.
    contact_angle_left
        Contact angle of the left wheel, rad.
    wheel_y_left
        Contact position on the left wheel profile, m.
    path
        PNG file to write.
    title
        Plot title.

    Returns
    -------
    Path
        The file written.

    """
    fig, axes = plt.subplots(3, 1, figsize=(7, 8), dpi=120, sharex=True)
    axes[0].plot(y * 1e3, delta_r * 1e3)
    axes[0].set_ylabel("Δr (mm)")
    axes[1].plot(y * 1e3, np.degrees(contact_angle_left))
    axes[1].set_ylabel("left contact angle (°)")
    axes[2].plot(y * 1e3, wheel_y_left * 1e3, ".", ms=2)
    axes[2].set_ylabel("left contact on wheel (mm)")
    axes[2].set_xlabel("lateral displacement y (mm)")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    axes[0].set_title(title)
    return save(fig, path)


def drivetrain_response(
    time: npt.NDArray[np.float64],
    mesh_force: npt.NDArray[np.float64],
    dte: npt.NDArray[np.float64],
    stress_hertz: npt.NDArray[np.float64],
    mesh_frequency: float,
    path: Path,
    *,
    title: str,
) -> Path:
    """Plot a drive-train run: its time series and the mesh-force spectrum.

    Mesh force, DTE and contact stress over the last eight mesh periods, and the amplitude
    spectrum of the mesh force over the second half of the run with the mesh harmonics
    marked.

    Parameters
    ----------
    time
        Uniform sample times, s.
    mesh_force, dte, stress_hertz
        Mesh force (N), dynamic transmission error (m), Hertzian contact stress (Pa).
    mesh_frequency
        Mesh frequency, Hz (marked with its harmonics).
    path
        PNG file to write.
    title
        Plot title.

    Returns
    -------
    Path
        The file written.

    """
    fig, axes = plt.subplots(4, 1, figsize=(7, 9), dpi=120)
    window = time >= time[-1] - 8.0 / mesh_frequency
    t_ms = (time[window] - time[window][0]) * 1e3
    axes[0].plot(t_ms, mesh_force[window] / 1e3)
    axes[0].set_ylabel("mesh force (kN)")
    axes[1].plot(t_ms, dte[window] * 1e6)
    axes[1].set_ylabel("DTE (um)")
    axes[2].plot(t_ms, stress_hertz[window] / 1e6)
    axes[2].set_ylabel("contact stress (MPa)")
    axes[2].set_xlabel("time over the last 8 mesh periods (ms)")
    half = time >= time[0] + 0.5 * (time[-1] - time[0])
    f = mesh_force[half] - mesh_force[half].mean()
    spec = 2.0 * np.abs(np.fft.rfft(f)) / f.size
    freq = np.fft.rfftfreq(f.size, time[1] - time[0])
    axes[3].semilogy(freq / 1e3, np.maximum(spec, 1e-3))
    for k in range(1, 4):
        axes[3].axvline(k * mesh_frequency / 1e3, color="0.6", ls=":", lw=1)
    axes[3].set_xlim(0, min(freq[-1], 4.5 * mesh_frequency) / 1e3)
    axes[3].set_xlabel("frequency (kHz); dotted: mesh frequency and harmonics")
    axes[3].set_ylabel("mesh force amplitude (N)")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    axes[0].set_title(title)
    return save(fig, path)


def vehicle_runs(
    runs: dict[
        str,
        tuple[
            npt.NDArray[np.float64],
            npt.NDArray[np.float64],
            npt.NDArray[np.float64],
            npt.NDArray[np.float64],
        ],
    ],
    path: Path,
    *,
    title: str,
) -> Path:
    """Plot car runs along the track.

    The leading wheelset's lateral displacement, and the leading outer wheel's vertical
    load and longitudinal creep force.

    Parameters
    ----------
    runs
        Per label: (position m, lateral displacement m, wheel load N, creep force N).
    path
        PNG file to write.
    title
        Plot title.

    Returns
    -------
    Path
        The file written.

    """
    fig, axes = plt.subplots(3, 1, figsize=(7, 8), dpi=120, sharex=True)
    for label, (s, y, q, fx) in runs.items():
        axes[0].plot(s, y * 1e3, label=label, lw=0.8)
        axes[1].plot(s, q / 1e3, label=label, lw=0.6)
        axes[2].plot(s, fx / 1e3, label=label, lw=0.6)
    axes[0].set_ylabel("wheelset 1 lateral (mm)")
    axes[1].set_ylabel("wheel load (kN)")
    axes[2].set_ylabel("longitudinal creep force (kN)")
    axes[2].set_xlabel("position of the car centre (m)")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    legend_right(axes[0], fontsize=8)
    axes[0].set_title(title)
    return save(fig, path)


#: Marker and colour of each body kind, colour of each element type in the car sketch.
BODY_STYLE = {
    "rigid": ("s", "tab:blue"),
    "wheelset": ("o", "black"),
    "axle_box": ("D", "tab:gray"),
    "spin": ("*", "tab:purple"),
}
ELEMENT_COLOR = {"spring": "tab:green", "damper": "tab:orange", "bump_stop": "tab:red"}


def car_layout(car: Car, path: Path) -> Path:
    """Sketch a car's topology: side view and plan view of its bodies and elements.

    Bodies are drawn at their centres (marker by kind, size by mass), each element at
    its place with thin lines to the centres of the two bodies it connects; wheels are
    drawn to scale in the side view.

    Parameters
    ----------
    car
        The car (:class:`railwear.car_model.Car`).
    path
        PNG file to write.

    Returns
    -------
    Path
        The file written.

    """
    lay = car.layout()
    pos = lay.body_positions
    fig, axes = plt.subplots(
        2, 1, figsize=(10, 6.5), dpi=120, sharex=True, gridspec_kw={"height_ratios": [1, 1.4]}
    )
    heaviest = max(lay.body_masses) or 1.0
    for ax, k in ((axes[0], 2), (axes[1], 1)):
        for (ia, ib), ty, ends in zip(
            lay.element_bodies, lay.element_types, lay.element_ends, strict=True
        ):
            p = ends[0]
            color = ELEMENT_COLOR.get(ty, "k")
            for body in (ia, ib):
                ax.plot([pos[body, 0], p[0]], [pos[body, k], p[k]], color=color, lw=0.5, alpha=0.6)
            ax.plot(p[0], p[k], "|" if ty == "damper" else ".", color=color, ms=6)
        for i, (kind, m) in enumerate(zip(lay.body_kinds, lay.body_masses, strict=True)):
            marker, color = BODY_STYLE.get(kind, ("x", "k"))
            size = 4 + 14 * (m / heaviest) ** 0.5
            ax.plot(pos[i, 0], pos[i, k], marker, color=color, ms=size, mfc="none", mew=1.2)
        ax.grid(True, alpha=0.3)
    top = float(pos[:, 2].max())
    for i, kind in enumerate(lay.body_kinds):
        if kind == "wheelset":
            d = 2 * car.wheel_radius
            axes[0].add_patch(
                matplotlib.patches.Ellipse(
                    (pos[i, 0], pos[i, 2]), d, d, fill=False, lw=0.8, color="k"
                )
            )
        if kind in ("rigid", "wheelset") and "housing" not in lay.bodies[i]:
            axes[0].annotate(
                lay.bodies[i],
                (pos[i, 0], pos[i, 2]),
                fontsize=6,
                rotation=60,
                xytext=(3, 6),
                textcoords="offset points",
            )
    axes[0].axhline(0.0, color="k", lw=0.8)
    axes[0].set_ylim(-0.2, top + 1.2)
    axes[0].set_ylabel("height above rail (m)")
    axes[1].set_ylabel("lateral, left + (m)")
    axes[1].set_xlabel("forward of the car centre (m)")
    handles = [
        plt.Line2D([], [], color=c, marker=mk, ls="none", mfc="none", label=kind)
        for kind, (mk, c) in BODY_STYLE.items()
        if kind in lay.body_kinds
    ] + [
        plt.Line2D([], [], color=c, lw=1.0, label=ty)
        for ty, c in ELEMENT_COLOR.items()
        if ty in lay.element_types
    ]
    axes[0].legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    axes[0].set_title(
        f"{car.name}: {len(lay.bodies)} bodies, {car.dof} DOF, {len(lay.elements)} elements"
        + (f", {car.drives} drives" if car.drives else "")
    )
    return save(fig, path)


#: Line style per car, colour per track case: the cars differ by style, the cases by
#: colour (tab10, fixed order), in every figure of a cycle (and
#: the case colours in the irregularity spectra).
CAR_STYLE = {"motor": "-", "unpowered": "--"}
CAR_COLOR = {"motor": "tab:red", "unpowered": "tab:blue"}
CASE_COLORS = ("tab:gray", "tab:red", "tab:orange", "tab:olive", "tab:green", "tab:blue")


def car_style(car: str) -> str:
    """Return the line style of ``car`` in the cycle figures (dotted for a car not listed).

    Parameters
    ----------
    car
        The car's label.

    Returns
    -------
    str
        A matplotlib line style.

    """
    return CAR_STYLE.get(car, ":")


def case_color(j: int) -> str:
    """Return the colour of the ``j``-th track case (cycling through :data:`CASE_COLORS`).

    Parameters
    ----------
    j
        The case's index.

    Returns
    -------
    str
        A matplotlib colour.

    """
    return CASE_COLORS[j % len(CASE_COLORS)]


def legend_right(ax: plt.Axes, **kw: object) -> None:
    """Put the legend beside the axes, outside the data.

    Parameters
    ----------
    ax
        The axes.
    **kw
        More arguments of :meth:`matplotlib.axes.Axes.legend`.

    """
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, **kw)


def irregularity_spectra(
    estimate: SpectrumEstimate,
    spectra: Mapping[str, IrregularitySpectrum],
    path: Path,
    *,
    title: str | None = None,
) -> Path:
    """Plot a record's estimated PSDs against built-in spectra, one panel per component.

    Log-log PSD (mm^2/(rad/m), one-sided in angular wavenumber) against wavelength; the
    wavelengths outside the estimate's valid band are shaded.

    Parameters
    ----------
    estimate
        From :func:`railwear.irregularity_records.estimate_spectra`.
    spectra
        Label -> spectrum to compare with (e.g. ``{"TB/T 3352": china_ballastless()}``).
    path
        PNG file to write.
    title
        Figure title (default: the estimate's source).

    Returns
    -------
    Path
        The file written.

    """
    from railwear.irregularities import COMPONENTS

    names = {
        "vertical": "longitudinal level",
        "alignment": "alignment",
        "cross_level": "cross level",
        "gauge": "gauge",
    }
    w = estimate.wavenumber
    lam = 2.0 * np.pi / w
    lo, hi = estimate.wavelength_range
    fig, axes = plt.subplots(2, 2, figsize=(10, 7.5), dpi=120, sharex=True)
    valid = (lam >= lo) & (lam <= hi)
    for ax, comp in zip(axes.ravel(), COMPONENTS, strict=True):
        est = estimate.psd[comp] * 1e6
        ax.loglog(lam, est, color="k", lw=0.8, label="record (Welch)")
        shown = [est[valid]]
        for j, (label, spectrum) in enumerate(spectra.items()):
            ref = np.asarray(spectrum.psd(comp, w)) * 1e6
            shown.append(ref[valid])
            ax.loglog(
                lam,
                ref,
                color=case_color(j + 1),
                ls=("--", "-.", ":")[j % 3],
                lw=1.4,
                label=label,
            )
        ax.axvspan(lam.min(), lo, color="0.85", zorder=0)
        ax.axvspan(hi, lam.max(), color="0.85", zorder=0)
        ax.set_xlim(lam.min(), lam.max())
        # The valid band's values set the scale: the top from all, the bottom from the
        # spectra (a record's PSD falls to rounding noise beyond the band it holds).
        top = np.concatenate(shown)
        low = np.concatenate(shown[1:]) if len(shown) > 1 else np.percentile(shown[0], 5)
        top, low = top[top > 0], np.atleast_1d(low)[np.atleast_1d(low) > 0]
        if top.size and low.size:
            ax.set_ylim(low.min() / 30.0, top.max() * 10.0)
        ax.invert_xaxis()
        ax.set_title(names[comp])
        ax.set_ylabel("PSD (mm²/(rad/m))")
        ax.grid(True, which="both", alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("wavelength (m); shaded: outside the estimate's band")
    axes[0, 0].legend(loc="lower left", fontsize=8)
    fig.suptitle(title or f"Irregularity spectra of {estimate.source or 'a record'}")
    return save(fig, path)


def save(fig: plt.Figure, path: Path) -> Path:
    """Lay out, write the PNG (creating its folder) and close the figure.

    Every figure of railwear is written by this.

    Parameters
    ----------
    fig
        The figure.
    path
        The PNG file to write.

    Returns
    -------
    Path
        ``path``.

    """
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return path
