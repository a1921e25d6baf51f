"""A line as data: the paper's Table 1, files a user writes, the cases and the line rate."""

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from railwear import config, irregularities, irregularity_records, line, measured, track
from railwear.errors import InputFileError, InvalidArgumentError
from railwear.line import Curve, Line, MeasuredSection
from railwear.line_files import read_line

EXAMPLES = Path(__file__).parent.parent / "examples"


def old_line_rate(cases, tangent, curve):
    """The cycle's former `_line_rate`, as it was written before lines were data."""
    t = np.mean([np.asarray(x) for x in tangent], axis=0)
    curves = sum(c.share * np.asarray(d) for c, d in zip(cases, curve, strict=True))
    return track.PAPER_TANGENT_SHARE * t + curves


def test_the_papers_line_makes_exactly_the_paper_cases():
    assert Line.paper().cases() == track.paper_cases()
    assert Line.paper().shares == tuple(r[1] for r in track.PAPER_TABLE_1)


@pytest.mark.parametrize("shape", [(7,), (4, 7)])
def test_the_papers_line_rate_is_the_former_formula_bit_for_bit(shape):
    rng = np.random.default_rng(5)
    tangent = [rng.random(shape) * 1e-12 for _ in range(6)]
    curve = [rng.random(shape) * 1e-11 for _ in range(6)]
    new = Line.paper().rate(tangent, curve)
    old = old_line_rate(track.paper_cases(), tangent, curve)
    assert new.shape == shape
    np.testing.assert_array_equal(new, old)


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


TWO_CURVES = """
name = "two curves"
[tangent]
share = 0.8
[[curve]]
radius = 4000.0
cant = 0.12
transition = 300.0
share = 0.15
hand = "right"
[[curve]]
radius = 6000.0
cant = 0.10
transition = 250.0
share = 0.05
"""


def test_a_toml_line_is_sized_by_the_papers_rule(tmp_path):
    ln = read_line(write(tmp_path, "l.toml", TWO_CURVES))
    a, b = ln.cases()
    lead = (0.8 * 5000 - 300 - 250) / 2  # the tangent share less the transitions, halved
    assert a.tangent_length == pytest.approx(lead) and b.tangent_length == pytest.approx(lead)
    assert a.curve_length == pytest.approx(0.15 * 5000) and b.curve_length == pytest.approx(250)
    assert (a.radius, a.superelevation, a.transition_length) == (4000, 0.12, 300)
    assert a.direction == -1 and b.direction == -1  # given; 2nd curve: right
    assert a.name == "R4000" and b.name == "R6000"
    assert sum(c.length for c in ln.cases()) == pytest.approx(5000.0, rel=1e-12)


def test_default_hands_alternate_left_first_over_the_curves_without_one(tmp_path):
    text = TWO_CURVES.replace('hand = "right"\n', "")
    a, b = read_line(write(tmp_path, "l.toml", text)).cases()
    assert (a.direction, b.direction) == (1, -1)


def test_given_lengths_replace_the_rule(tmp_path):
    text = TWO_CURVES.replace(
        "share = 0.05\n", "share = 0.05\ncurve_length = 80.0\nlead_in = 50.0\n"
    )
    a, b = read_line(write(tmp_path, "l.toml", text)).cases()
    assert b.curve_length == 80.0 and b.tangent_length == 50.0
    # The curve without a lead-in takes what the tangent share leaves.
    assert a.tangent_length == pytest.approx(0.8 * 5000 - 300 - 250 - 50)


def test_the_example_line_reads_the_same_from_toml_and_csv():
    a = read_line(EXAMPLES / "line-example.toml")
    b = read_line(EXAMPLES / "line-example.csv")
    assert a.cases() == b.cases()
    assert a.tangent_share == b.tangent_share == pytest.approx(0.78)
    assert [c.direction for c in a.cases()] == [1, -1, 1]
    assert a.cases()[2].curve_length == 200.0


@st.composite
def lines(draw):
    n = draw(st.integers(1, 5))
    # The tangent's weight at least a third of all: room for up to 500 m of transitions.
    weights = [draw(st.floats(0.5, 1.0))]
    weights += draw(st.lists(st.floats(0.01, 0.2), min_size=n, max_size=n))
    shares = [w / sum(weights) for w in weights]
    curves = tuple(
        Curve(
            radius=draw(st.floats(300.0, 20000.0)),
            cant=draw(st.floats(0.0, 0.18)),
            transition=draw(st.floats(0.0, 100.0)),
            share=s,
        )
        for s in shares[1:]
    )
    return Line(shares[0], curves, unit_length=draw(st.floats(2e4, 1e5)))


@settings(max_examples=60, deadline=None)
@given(lines(), st.floats(0.0, 1e-9), st.floats(0.0, 1e-9))
def test_line_cases_fill_the_unit_and_the_rate_weighs_by_share(ln, a, b):
    cases = ln.cases()
    # Without given lengths the cases make up the unit exactly (tangents, transitions and
    # curves are each their share of it).
    assert sum(c.length for c in cases) == pytest.approx(ln.unit_length, rel=1e-9)
    assert len({c.name for c in cases}) == len(cases)
    # Uniform section rates: the line's is the shares' mix of them.
    n = len(cases)
    rate = ln.rate([np.full(3, a)] * n, [np.full(3, b)] * n)
    np.testing.assert_allclose(
        rate, ln.tangent_share * a + (1 - ln.tangent_share) * b, rtol=1e-9, atol=1e-300
    )


def test_a_case_length_shortens_as_the_cycle_did():
    for c, p in zip(Line.paper().cases(400.0), track.paper_cases(), strict=True):
        floor = p.transition_length + 100.0
        assert c == (p.shortened(max(400.0, floor)) if p.length > max(400.0, floor) else p)


def test_repeated_default_names_are_numbered_and_given_ones_must_differ():
    c = Curve(radius=7000.0, cant=0.1, transition=100.0, share=0.1)
    ln = Line(0.8, (c, c))
    assert [k.name for k in ln.cases()] == ["R7000", "R7000 (2)"]
    named = Curve(radius=7000.0, cant=0.1, transition=100.0, share=0.1, name="A")
    with pytest.raises(InvalidArgumentError, match="named 'A'"):
        Line(0.8, (named, named))


def geometry_csv(path, case, step=0.5):
    s = np.arange(0.0, case.length + 1e-9, step)
    g = case.sample(s)
    cant_mm = -1e3 * track.RAIL_SPACING * np.sin(g.phi)  # z_right - z_left
    np.savetxt(
        path,
        np.column_stack([s, g.kappa * 1e3, cant_mm]),
        delimiter=",",
        header="distance [m],curvature [1/km],cant [mm]",
        comments="",
    )
    return path


def test_a_measured_geometry_csv_is_a_line_of_one_record(tmp_path):
    design = track.paper_cases()[1].shortened(700.0)
    ln = read_line(geometry_csv(tmp_path / "rec.csv", design))
    (case,) = ln.cases()
    assert isinstance(case, measured.MeasuredCase)
    assert ln.tangent_share == 0 and ln.shares == (1.0,) and case.share == 1.0
    assert case.length == pytest.approx(700.0)
    rate = ln.rate([np.full(2, 9.0)], [np.array([1.0, 2.0])])
    np.testing.assert_array_equal(rate, [1.0, 2.0])  # the whole record counts, share 1


def test_a_toml_line_can_hold_a_measured_stretch(tmp_path):
    geometry_csv(tmp_path / "stretch.csv", track.paper_cases()[0].shortened(600.0))
    text = TWO_CURVES.replace("share = 0.8", "share = 0.7") + (
        '[[measured]]\nfile = "stretch.csv"\nshare = 0.1\nname = "curve 12"\n'
    )
    ln = read_line(write(tmp_path, "l.toml", text))
    cases = ln.cases()
    assert [c.name for c in cases] == ["R4000", "R6000", "curve 12"]
    assert ln.shares == (0.15, 0.05, 0.1)
    # The tangent rate is the mean over the design cases only (the record has no lead-in).
    rate = ln.rate([np.ones(1), np.ones(1), np.full(1, 50.0)], [np.zeros(1)] * 3)
    assert rate[0] == pytest.approx(0.7)


def test_a_tangent_only_line_runs_one_tangent_case():
    ln = Line(1.0, (), unit_length=1000.0)
    (case,) = ln.cases()
    assert case.radius == math.inf and case.tangent_length == 1000.0
    assert ln.rate([np.ones(1)], [np.full(1, 7.0)])[0] == 1.0


def test_cases_go_to_a_worker_as_plain_data_and_back(tmp_path):
    m = read_line(geometry_csv(tmp_path / "rec.csv", track.paper_cases()[2])).cases()[0]
    for case in (track.paper_cases()[0], m):
        back = line.case_from_data(line.case_data(case))
        g1, g2 = case.sample(np.linspace(-5, case.length + 5, 301)), None
        g2 = back.sample(np.linspace(-5, case.length + 5, 301))
        assert back.name == case.name and back.length == case.length
        np.testing.assert_array_equal(g1.kappa, g2.kappa)
        np.testing.assert_array_equal(g1.phi, g2.phi)


# -- bad files ------------------------------------------------------------------------

CURVE = "[[curve]]\nradius = 4000.0\ncant = 0.15\ntransition = 300.0\nshare = 0.25\n"


@pytest.mark.parametrize(
    ("text", "key", "words"),
    [
        ("[tangent]\nshare = 0.75\ncolour = 1\n" + CURVE, "tangent.colour", "unknown key"),
        ("speed = 1\n[tangent]\nshare = 0.75\n" + CURVE, "speed", "unknown key"),
        ("[tangent]\nshare = 0.75\n" + CURVE + "radiuss = 1.0\n", "curve[1].radiuss", "unknown"),
        (
            "[tangent]\nshare = 0.75\n" + CURVE.replace("cant = 0.15", "cant = 150"),
            "curve[1].cant",
            "150 mm is 0.15",
        ),
        (
            "[tangent]\nshare = 0.75\n" + CURVE.replace("4000.0", "-4000.0"),
            "curve[1].radius",
            "> 0",
        ),
        (
            "[tangent]\nshare = 0.75\n" + CURVE.replace("transition = 300.0\n", ""),
            "curve[1].transition",
            "missing",
        ),
        ("[tangent]\nshare = 0.75\n" + CURVE + 'hand = "up"\n', "curve[1].hand", "left or right"),
        (
            "[tangent]\nshare = 0.75\n" + CURVE.replace("4000.0", '"big"'),
            "curve[1].radius",
            "number",
        ),
        ("[tangent]\nshare = 1.2\n" + CURVE, "tangent.share", "must be"),
        ("[tangent]\nshare = 0.7\n" + CURVE, None, "sum to 0.95"),
        ("unit_length = 300.0\n[tangent]\nshare = 0.75\n" + CURVE, "unit_length", "no lead-in"),
        ("[tangent]\nshare = 0.75\n" + CURVE.replace("[[curve]]", "[curve]"), "curve", "array"),
        ("[tangent\nshare = 0.75\n", None, "not valid TOML"),
    ],
)
def test_a_bad_toml_line_is_refused_naming_the_file_and_key(tmp_path, text, key, words):
    p = write(tmp_path, "bad.toml", text)
    with pytest.raises(InputFileError, match=words) as e:
        read_line(p)
    assert e.value.path == str(p) and e.value.column == key
    assert str(e.value).startswith(str(p) + (f", key {key}:" if key else ":"))


HEAD = "name,radius [m],cant [mm],transition [m],share [%],hand\n"
ROWS = "tangent,inf,,,75,\nR4000,4000,120,300,15,right\n,6000,100,250,10,\n"


@pytest.mark.parametrize(
    ("text", "row", "column", "words"),
    [
        (HEAD.replace("cant [mm]", "cant [cm]") + ROWS, 1, "cant [cm]", "unknown unit"),
        (HEAD.replace("radius [m]", "radius") + ROWS, 1, "radius", "needs its unit"),
        (HEAD.replace("hand", "hand [m]") + ROWS, 1, "hand [m]", "takes no unit"),
        (HEAD.replace("hand", "speed [m]") + ROWS, 1, "speed [m]", "unknown column"),
        (HEAD.replace(",hand", ",share [-]") + ROWS, 1, "share [-]", "repeats"),
        (HEAD + ROWS.replace("100,250,10,", "100,250,1x,"), 4, "share [%]", "not a number"),
        (HEAD + ROWS.replace("100,250,10,", "nan,250,10,"), 4, "cant [mm]", "not a finite"),
        (HEAD + ROWS.replace("100,250,10,", ",250,10,"), 4, "cant [mm]", "empty"),
        (HEAD + ROWS.replace(",6000,", ",-6000,"), 4, "radius [m]", "out of range"),
        (
            HEAD + ROWS.replace("120,300,15,right", "1600,300,15,right"),
            3,
            "cant [mm]",
            "rail spacing",
        ),
        (HEAD + ROWS.replace("15,right", "15,up"), 3, "hand", "left or right"),
        (HEAD + ROWS.replace("15,right", "15"), 3, None, "has 5 cells"),
        (HEAD + ROWS.replace("tangent,inf", "tangent,9000"), None, None, "no tangent row"),
        (HEAD + ROWS + "t2,inf,,,0,\n", 5, "radius [m]", "second tangent"),
        (HEAD + ROWS.replace("inf,,,75", "inf,5,,75"), 2, "cant [mm]", "tangent row"),
        (HEAD + ROWS.replace("100,250,10,", "100,250,11,"), None, "share [%]", "sum to 1.01"),
    ],
)
def test_a_bad_csv_line_is_refused_naming_the_file_row_and_column(
    tmp_path, text, row, column, words
):
    p = write(tmp_path, "bad.csv", "# a comment line\n" + text)
    with pytest.raises(InputFileError, match=words) as e:
        read_line(p)
    err = e.value
    assert err.path == str(p)
    # Rows are lines of the file: the comment is line 1, the header line 2.
    assert err.row == (None if row is None else row + 1)
    assert err.column == column
    if row is not None:
        assert f"row {row + 1}" in str(err)
    if column is not None:
        assert f'column "{column}"' in str(err)


def test_a_line_file_of_another_kind_or_missing_is_refused(tmp_path):
    with pytest.raises(InputFileError, match=r"\.toml or \.csv"):
        read_line(write(tmp_path, "l.json", "{}"))
    with pytest.raises(InputFileError, match="cannot be read") as e:
        read_line(tmp_path / "none.toml")
    assert e.value.path == str(tmp_path / "none.toml")


def test_units_in_the_header_convert_to_si(tmp_path):
    a = read_line(write(tmp_path, "a.csv", HEAD + ROWS))
    km = "name,radius [km],cant [m],transition [km],share [-],hand\n"
    rows = "tangent,inf,,,0.75,\nR4000,4,0.12,0.3,0.15,right\n,6,0.1,0.25,0.1,\n"
    b = read_line(write(tmp_path, "b.csv", km + rows))
    assert a.cases() == b.cases()


def test_a_line_in_code_checks_its_parts():
    c = Curve(radius=4000.0, cant=0.1, transition=100.0, share=0.2)
    with pytest.raises(InvalidArgumentError, match="sum to"):
        Line(0.7, (c,))
    with pytest.raises(InvalidArgumentError, match="radius"):
        Curve(radius=0.0, cant=0.1, transition=100.0, share=0.2)
    with pytest.raises(InvalidArgumentError, match="direction"):
        Curve(radius=4000.0, cant=0.1, transition=100.0, share=0.2, direction=2)
    with pytest.raises(InvalidArgumentError, match="sections"):
        Line(0.8, ("curve",))  # type: ignore[arg-type]
    with pytest.raises(InvalidArgumentError, match="lead-in"):
        Line(0.8, (Curve(radius=4000.0, cant=0.1, transition=100.0, share=0.2, lead_in=0.0),))
    with pytest.raises(InvalidArgumentError, match="MeasuredCase"):
        MeasuredSection("x", 1.0)  # type: ignore[arg-type]


def test_the_example_record_runs_with_the_example_line_and_the_papers():

    record = EXAMPLES / "irregularity-record-example.csv"
    irr = irregularity_records.read_irregularities(record)
    assert irr.s[-1] == pytest.approx(1300.0) and irr.s[1] == irregularities.DEFAULT_DX
    for ln in (None, str(EXAMPLES / "line-example.toml")):
        config.Cycle(line=ln, track=config.Track(irregularity_record=str(record))).validate()


@pytest.mark.parametrize("doc", ["README.md", "docs/line-files.md"])
def test_the_docs_worked_example_reads_as_a_line(tmp_path, doc):
    doc = (Path(__file__).parent.parent / doc).read_text()
    block = next(b for b in doc.split("```toml\n")[1:] if "[tangent]" in b).split("```", 1)[0]
    ln = read_line(write(tmp_path, "doc.toml", block))
    assert [c.name for c in ln.cases()] == ["R5500", "R8000", "R11000"]
    csv_block = doc.split("```\nname,radius", 1)[1].split("```", 1)[0]
    example = (EXAMPLES / "line-example.csv").read_text()
    assert "name,radius" + csv_block in example


def test_a_file_error_is_an_invalid_argument_of_the_one_hierarchy():
    from railwear.errors import RailwearError

    assert issubclass(InputFileError, InvalidArgumentError)
    assert issubclass(InputFileError, RailwearError) and issubclass(InputFileError, ValueError)
