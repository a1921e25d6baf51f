"""Measured track: geometry and irregularity records, and their spectra."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from railwear import irregularities, irregularity_records, measured, track, vehicle
from railwear.errors import InputFileError, InvalidArgumentError
from railwear.measured import MeasuredCase
from railwear.track import TrackCase


def test_the_geometry_step_is_the_runs_track_step():
    assert measured.GEOMETRY_STEP == vehicle.TRACK_DS


def design_record(case, step=0.5):
    s = np.arange(0.0, case.length + 1e-9, step)
    g = case.sample(s)
    return s, g.kappa, -track.RAIL_SPACING * np.sin(g.phi)  # cant = z_right - z_left


@settings(max_examples=40, deadline=None)
@given(
    radius=st.floats(500.0, 20000.0),
    cant=st.floats(0.0, 0.18),
    lengths=st.tuples(st.floats(1.0, 200.0), st.floats(1.0, 300.0), st.floats(1.0, 200.0)),
    direction=st.sampled_from([1, -1]),
)
def test_a_design_case_recorded_and_read_unfiltered_is_the_design(radius, cant, lengths, direction):
    design = TrackCase("d", radius, cant, lengths[1], lengths[2], lengths[0], direction=direction)
    m = MeasuredCase.from_record("m", *design_record(design), cutoff=0.0)
    s = np.arange(-30.0, design.length + 30.0, 0.5)
    a, b = design.sample(s), m.sample(s)
    # On the run's 0.5 m grid the same curvature and cant (the vehicle sees the same track).
    np.testing.assert_allclose(b.kappa, a.kappa, rtol=0, atol=1e-15)
    np.testing.assert_allclose(b.phi, a.phi, rtol=0, atol=1e-15)
    np.testing.assert_allclose(b.superelevation, a.superelevation, rtol=0, atol=1e-15)
    # The heading: the trapezoid of a piecewise-linear kappa is exact except in the two
    # grid cells holding a kink of the design (the transition's ends), each off by at
    # most |jump of dkappa/ds| ds^2 / 8 = (k / transition) 0.5^2 / 8.
    k = abs(design.curvature)
    kinks = 2 * k / lengths[1] * 0.5**2 / 8
    np.testing.assert_allclose(b.psi, a.psi, rtol=0, atol=kinks + 1e-12)


def test_the_heading_is_the_integral_of_the_curvature():
    design = track.paper_cases()[0]
    m = MeasuredCase.from_record("m", *design_record(design))  # with the default low-pass
    s = np.linspace(-10.0, design.length + 10.0, 20001)
    g = m.sample(s)
    psi_fd = np.gradient(g.psi, s)
    np.testing.assert_allclose(psi_fd[1:-1], g.kappa[1:-1], rtol=0, atol=2e-8)
    dk_fd = np.gradient(g.kappa, s)
    inner = (s > 5) & (s < design.length - 5)
    np.testing.assert_allclose(dk_fd[inner], g.dkappa_ds[inner], rtol=0, atol=1e-8 / 0.5)
    # Beyond the ends the end values hold and the gradients vanish.
    assert np.all(g.dkappa_ds[s < 0] == 0) and np.all(g.dphi_ds[s > design.length] == 0)


def test_the_low_pass_keeps_the_curve_and_heading_and_passes_what_its_docs_say():
    design = track.paper_cases()[1]  # R 7000 m: transition 540 m, curve 335 m
    m = MeasuredCase.from_record("m", *design_record(design))
    mid = design.tangent_length + design.transition_length + design.curve_length / 2
    assert m.sample([mid]).kappa[0] == pytest.approx(design.curvature, rel=1e-12)
    assert m.sample([design.length]).psi[0] == pytest.approx(
        design.sample([design.length]).psi[0], rel=2e-4
    )
    # A sinusoidal curvature of 80 m and 20 m wavelength: 84 % and 6 % pass (ISO
    # 16610-21: exp(-pi (alpha lc / lambda)^2), alpha = sqrt(ln 2 / pi)).
    s = np.arange(0.0, 2000.0, 0.5)
    alpha = math.sqrt(math.log(2) / math.pi)
    for lam in (80.0, 20.0):
        wave = 1e-4 * np.sin(2 * math.pi * s / lam)
        out = MeasuredCase.from_record("w", s, wave, np.zeros_like(s)).kappa
        mid_part = slice(400, -400)
        gain = np.abs(out[mid_part]).max() / 1e-4
        assert gain == pytest.approx(math.exp(-math.pi * (alpha * 40.0 / lam) ** 2), abs=2e-3)
    assert math.exp(-math.pi * (alpha * 40.0 / 80.0) ** 2) == pytest.approx(0.84, abs=0.005)


def test_a_record_finer_than_the_step_is_low_passed_before_it_is_thinned():
    # A 0.6 m wave on a 0.1 m record would alias onto the 0.5 m grid as a 3 m wave.
    s = np.arange(0.0, 1000.0, 0.1)
    wave = 1e-4 * np.sin(2 * math.pi * s / 0.6)
    out = MeasuredCase.from_record("w", s, wave, np.zeros_like(s)).kappa
    assert out.size == 2000
    # Away from the ends (where the end values are held, 2 cut-offs) nothing is left.
    assert np.abs(out[160:-160]).max() < 1e-9


def geometry_csv(path, s, kappa, cant, *, header="distance [m],curvature [1/m],cant [m]"):
    np.savetxt(path, np.column_stack([s, kappa, cant]), delimiter=",", header=header, comments="")
    return path


def test_signs_and_units_of_a_geometry_record(tmp_path):
    # A left curve of R 5000 m with 120 mm on its outer, right rail.
    s = np.arange(0.0, 200.0, 0.25)
    p1 = geometry_csv(
        tmp_path / "a.csv",
        s,
        np.full_like(s, 0.2),
        np.full_like(s, 120.0),
        header="distance [m],curvature [1/km],cant [mm]",
    )
    p2 = geometry_csv(
        tmp_path / "b.csv",
        s / 1e3,
        np.full_like(s, 5000.0),
        np.full_like(s, 0.12),
        header="distance [km],radius [m],cant [m]",
    )
    for p in (p1, p2):
        g = measured.read_geometry(p).sample([100.0])
        assert g.kappa[0] == pytest.approx(1 / 5000, rel=1e-12)
        assert g.phi[0] < 0  # left curve: the left rail is lower
        assert g.superelevation[0] == pytest.approx(0.12, rel=1e-12)
    assert measured.read_geometry(p1).name == "a"
    # A combined export: the irregularity columns are skipped.
    text = p1.read_text().splitlines()
    rows = [text[0] + ",level [mm]"] + [r + ",0.5" for r in text[1:]]
    (tmp_path / "c.csv").write_text("\n".join(rows) + "\n")
    assert measured.read_geometry(tmp_path / "c.csv").length == pytest.approx(199.5)


def irregularity_csv(
    path, rows, head="distance [m],level [mm],alignment [mm],cross level [mm],gauge [mm]"
):
    path.write_text(head + "\n" + "\n".join(",".join(str(v) for v in r) for r in rows) + "\n")
    return path


def test_rail_by_rail_conversion_of_a_record(tmp_path):
    # Level 1, alignment 2, cross level 4 (left rail higher), gauge 6 (wider), in mm.
    rows = [(d, 1.0, 2.0, 4.0, 6.0) for d in np.arange(0.0, 10.0, 0.5)]
    irr = irregularity_records.read_irregularities(irregularity_csv(tmp_path / "r.csv", rows))
    np.testing.assert_allclose(irr.left_vertical, 1e-3 * (1 + 2), rtol=1e-12)
    np.testing.assert_allclose(irr.right_vertical, 1e-3 * (1 - 2), rtol=1e-12)
    np.testing.assert_allclose(irr.left_lateral, 1e-3 * (2 + 3), rtol=1e-12)  # left rail left
    np.testing.assert_allclose(irr.right_lateral, 1e-3 * (2 - 3), rtol=1e-12)  # right rail right
    np.testing.assert_allclose(irr.cross_level_angle, 4e-3 / 1.5, rtol=1e-12)
    assert irr.period is None and irr.s[0] == 0 and irr.s[1] == irregularities.DEFAULT_DX


def test_a_record_is_resampled_to_the_step_and_its_units_read(tmp_path):
    d = np.arange(100.0, 150.0, 0.5)  # starts at 100 m: s = 0 there
    rows = [(x, 0.1 * x, -0.2 * x, 0.0, 0.05 * x) for x in d]
    mm = irregularity_records.read_irregularities(irregularity_csv(tmp_path / "mm.csv", rows))
    rows_m = [(x / 1e3, 1e-4 * x, -2e-4 * x, 0.0, 5e-5 * x) for x in d]
    head = "Distance [km],Longitudinal_level [m],alignment [m],cross-level [m],gauge [m]"
    m = irregularity_records.read_irregularities(irregularity_csv(tmp_path / "m.csv", rows_m, head))
    s = np.arange(0.0, 49.5 + 1e-9, 0.25)
    np.testing.assert_allclose(mm.s, s)
    np.testing.assert_allclose(mm.vertical, 1e-4 * (s + 100), rtol=1e-12)  # linear: exact
    np.testing.assert_allclose(m.vertical, mm.vertical, rtol=1e-9)
    np.testing.assert_allclose(m.gauge, mm.gauge, rtol=1e-9)


HEAD = "distance [m],level [mm],alignment [mm],cross level [mm],gauge [mm]"
GOOD = [(0.0, 1, 1, 1, 1), (0.5, 1, 1, 1, 1), (1.0, 1, 1, 1, 1), (1.5, 1, 1, 1, 1)]


@pytest.mark.parametrize(
    ("head", "rows", "row", "column", "words"),
    [
        (HEAD.replace("gauge [mm]", "gauge [in]"), GOOD, 1, "gauge [in]", "unknown unit"),
        (
            HEAD.replace(",gauge [mm]", ""),
            [r[:4] for r in GOOD],
            1,
            None,
            'lacks the column "gauge',
        ),
        (HEAD.replace("level [mm]", "level"), GOOD, 1, "level", "needs its unit"),
        (HEAD, [*GOOD[:2], (0.4, 1, 1, 1, 1), GOOD[3]], 4, "distance [m]", "does not increase"),
        (HEAD, [*GOOD, (40.0, 1, 1, 1, 1)], 6, "distance [m]", "gap"),
        (HEAD, [*GOOD[:2], (1.0, 1, 1, 150, 1), GOOD[3]], 4, "cross level [mm]", "design cant"),
        (HEAD, [*GOOD[:2], (1.0, 1, 1, 1, 1435), GOOD[3]], 4, "gauge [mm]", "nominal gauge"),
        (HEAD, [*GOOD[:2], (1.0, 1, "a", 1, 1), GOOD[3]], 4, "alignment [mm]", "not a number"),
        (HEAD, [*GOOD[:2], (1.0, 1, "", 1, 1), GOOD[3]], 4, "alignment [mm]", "empty"),
        (HEAD, [*GOOD[:2], (1.0, "inf", 1, 1, 1), GOOD[3]], 4, "level [mm]", "not a finite"),
        (HEAD, [*GOOD[:2], (1.0, 1, 1, 1), GOOD[3]], 4, None, "has 4 cells"),
    ],
)
def test_a_bad_record_is_refused_naming_the_file_row_and_column(
    tmp_path, head, rows, row, column, words
):
    p = irregularity_csv(tmp_path / "bad.csv", rows, head)
    with pytest.raises(InputFileError, match=words) as e:
        irregularity_records.read_irregularities(p)
    assert e.value.path == str(p) and e.value.row == row and e.value.column == column
    assert str(e.value).startswith(str(p) + (f", row {row}" if row else ""))


def test_a_bad_geometry_record_is_refused_naming_the_file_row_and_column(tmp_path):
    s = np.arange(0.0, 10.0, 0.5)
    p = geometry_csv(
        tmp_path / "g.csv",
        s,
        np.zeros_like(s),
        np.zeros_like(s),
        header="distance [m],radius [m],cant [m]",
    )
    with pytest.raises(InputFileError, match="non-zero") as e:
        measured.read_geometry(p)
    assert e.value.row == 2 and e.value.column == "radius [m]"
    p = geometry_csv(
        tmp_path / "h.csv",
        s,
        np.zeros_like(s),
        np.full_like(s, 1600.0),
        header="distance [m],curvature [1/m],cant [mm]",
    )
    with pytest.raises(InputFileError, match="rail spacing") as e:
        measured.read_geometry(p)
    assert e.value.row == 2 and e.value.column == "cant [mm]"
    both = "distance [m],curvature [1/m],radius [m],cant [m]\n0,0,inf,0\n1,0,inf,0\n"
    (tmp_path / "both.csv").write_text(both)
    with pytest.raises(InputFileError, match="not both"):
        measured.read_geometry(tmp_path / "both.csv")


def test_a_record_covers_a_run_from_its_start_or_is_refused():
    rec = irregularities.generate_irregularities(irregularities.german_high_speed(), 400.0, seed=2)
    rec = irregularities.Irregularities(
        rec.s, rec.vertical, rec.alignment, rec.cross_level, rec.gauge
    )
    laid = irregularity_records.covering(rec, 300.0)
    s = np.linspace(0.0, rec.s[-1], 777)
    np.testing.assert_allclose(laid.at(s).vertical, rec.at(s).vertical, rtol=0, atol=1e-15)
    # The run samples 22 m before its start and after its end: the end values hold there.
    assert laid.at([-22.0]).gauge[0] == rec.gauge[0]
    assert laid.at([rec.s[-1] + 22.0]).alignment[0] == rec.alignment[-1]
    assert laid.s[1] - laid.s[0] == pytest.approx(rec.s[1] - rec.s[0])
    with pytest.raises(InvalidArgumentError, match="needs 405 m"):
        irregularity_records.covering(rec, 380.0, source="rec.csv")


# -- spectra ---------------------------------------------------------------------------


def octave_edges(shortest, longest):
    lams = [longest / 2**k for k in range(30) if longest / 2**k >= shortest * (1 - 1e-9)]
    return np.sort(2 * math.pi / np.array(lams))


def test_the_spectra_of_a_record_written_and_read_back_match_its_spectrum(tmp_path):
    spectrum = irregularities.german_high_speed("low")
    irr = irregularities.generate_irregularities(spectrum, 8192.0, seed=11)
    path = irregularity_records.write_irregularities(tmp_path / "record.csv", irr)
    est = irregularity_records.estimate_spectra(
        irregularity_records.read_irregularities(path), source=str(path)
    )
    assert est.segment_length == pytest.approx(1000.0) and est.segments == 15
    assert est.wavelength_range == (1.0, 250.0)
    # Octave bands from 2 to 40 m: inside the estimate's band and a factor 2 inside the
    # generated 1 to 80 m (at the band's edges the generated PSD steps to zero, which a
    # window smears). Each band mean averages 25 to 400 bins of 15 segments; over 20
    # seeds the worst band of the four components was 2.6 to 7.6 % off: 12 % here.
    edges = octave_edges(2.0, 40.0)
    which = np.searchsorted(edges, est.wavenumber, side="right") - 1
    for c in irregularities.COMPONENTS:
        _, means = est.band_means(c, edges)
        ref = [spectrum.psd(c, est.wavenumber[which == b]).mean() for b in range(edges.size - 1)]
        np.testing.assert_allclose(means, ref, rtol=0.12, err_msg=c)
        # And independently of the bins: the band's variance, integral of the estimate.
        band = (est.wavenumber >= edges[0]) & (est.wavenumber < edges[-1])
        var = est.psd[c][band].sum() * (est.wavenumber[1] - est.wavenumber[0])
        assert var == pytest.approx(spectrum.variance(c, (2.0, 40.0)), rel=0.06), c


def test_the_estimate_refuses_what_it_cannot_use():
    irr = irregularities.generate_irregularities(irregularities.german_high_speed(), 200.0, seed=1)
    bent = irregularities.Irregularities(
        irr.s**1.01, irr.vertical, irr.alignment, irr.cross_level, irr.gauge
    )
    with pytest.raises(InvalidArgumentError, match="uniform"):
        irregularity_records.estimate_spectra(bent)
    with pytest.raises(InvalidArgumentError, match="segment_length"):
        irregularity_records.estimate_spectra(irr, segment_length=1.0)
    est = irregularity_records.estimate_spectra(irr)
    with pytest.raises(InvalidArgumentError, match="component"):
        est.band_means("twist", [0.1, 1.0])


def test_the_spectra_figure_is_written(tmp_path):
    from railwear import plots

    irr = irregularities.generate_irregularities(
        irregularities.china_ballastless(), 4096.0, seed=3, wavelength_range=(2.0, 200.0)
    )
    est = irregularity_records.estimate_spectra(irr, source="generated")
    path = plots.irregularity_spectra(
        est,
        {
            "TB/T 3352": irregularities.china_ballastless(),
            "German low": irregularities.german_high_speed(),
        },
        tmp_path / "spectra.png",
    )
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
