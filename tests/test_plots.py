"""The cycle's figures can be read: titles, axis labels with units, series told apart by
colour and line style, legends off the data, the flange side marked."""

import re
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
from matplotlib.colors import to_hex

from railwear import config, cycle, cycle_plots, plots

# Both cars (the motor car brings the gear indices), two short steps.
TWO_CARS = config.Cycle(total_distance=2 * 1500e3, numerics=config.Numerics(case_length=200.0))
UNIT = re.compile(r"\([^()]*?(?:(?:mm|µm|m|kN|N|MPa|J/m|1000 km)\b|%)")


@pytest.fixture(scope="module")
def figures(tmp_path_factory):
    out = tmp_path_factory.mktemp("figs")
    with ThreadPoolExecutor(2) as pool:
        r = cycle.run_cycle(TWO_CARS, None, executor=pool, progress=False)
    kept = {}
    save = plots.save

    def keep(fig, path):
        kept[path.name] = fig
        fig.tight_layout()
        fig.canvas.draw()
        return path

    plots.save = keep
    try:
        cycle_plots.cycle_figures(r, out)
    finally:
        plots.save = save
    return kept


def test_every_cycle_figure_is_drawn(figures):
    assert set(figures) == {
        "wear_per_case.png",
        "tread_wear.png",
        "max_depth.png",
        "contact_energy.png",
        "gear_indices.png",
    }


def test_every_axes_has_a_title_and_labels_with_units(figures):
    for name, fig in figures.items():
        for ax in fig.axes:
            assert ax.get_title() or fig._suptitle is not None, name
            for label in (ax.get_xlabel(), ax.get_ylabel()):
                assert UNIT.search(label), (name, label)


def _labelled_lines(ax):
    return [ln for ln in ax.get_lines() if not ln.get_label().startswith("_")]


def test_series_differ_by_colour_and_style_cars_by_style(figures):
    for name, fig in figures.items():
        for ax in fig.axes:
            lines = _labelled_lines(ax)
            looks = [(to_hex(ln.get_color()), ln.get_linestyle(), ln.get_marker()) for ln in lines]
            assert len(set(looks)) == len(looks), (name, looks)
    energy = figures["contact_energy.png"].axes[0]
    by_car = {}
    for ln in _labelled_lines(energy):
        car = ln.get_label().split(" car")[0]
        by_car.setdefault(car, set()).add(ln.get_linestyle())
    assert len(by_car) == 2 and all(len(v) == 1 for v in by_car.values())
    assert by_car["motor"] != by_car["unpowered"]


def test_legends_do_not_cover_the_data(figures):
    for name, fig in figures.items():
        for ax in fig.axes:
            legend = ax.get_legend()
            if legend is None:
                continue
            box = legend.get_window_extent()
            for ln in ax.get_lines():
                xy = ax.transData.transform(np.asarray(ln.get_xydata(), dtype=float))
                xy = xy[np.isfinite(xy).all(axis=1)]
                inside = (
                    (xy[:, 0] > box.x0)
                    & (xy[:, 0] < box.x1)
                    & (xy[:, 1] > box.y0)
                    & (xy[:, 1] < box.y1)
                )
                assert not inside.any(), (name, ln.get_label())


def test_the_band_is_in_the_legend_and_the_flange_side_marked(figures):
    depth = figures["max_depth.png"].axes[0]
    texts = [t.get_text() for t in depth.get_legend().get_texts()]
    assert any("band" in t for t in texts)
    for name in ("wear_per_case.png", "tread_wear.png"):
        for ax in figures[name].axes:
            assert any("flange" in t.get_text() for t in ax.texts), name
    assert figures["wear_per_case.png"].axes[0].get_yscale() == "log"


def test_gear_axes_hold_the_papers_change(figures):
    for ax in figures["gear_indices.png"].axes:
        lo, hi = ax.get_ylim()
        assert "%" in ax.get_ylabel()
        assert hi >= 10.0 and lo <= -10.0
