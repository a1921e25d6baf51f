"""Plots (matplotlib, PNG) of railwear results."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import numpy.typing as npt  # noqa: E402

__all__ = ["creep_force_curves"]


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
    ax.set_ylabel("-F / (μN)")
    ax.set_ylim(0.0, 1.15)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)
    return _save(fig, path)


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
    return _save(fig, path)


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
    return _save(fig, path)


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
        ax.legend(fontsize=8, loc="upper right")
    axes[0].set_title(title)
    return _save(fig, path)


def _save(fig: plt.Figure, path: Path) -> Path:
    """Lay out, write the PNG (creating its folder) and close the figure."""
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return path
