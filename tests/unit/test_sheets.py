import pytest

from stabmargin.io.sheets import SheetError, load_sheets

PEOPLE = "participant\tsex\tage_y\theight_m\tmass_kg\ttrochanteric_height_m\tnotes\nP01\tF\t22\t1.70\t65\t\t\n"
HEADER = "participant\ttrial\tfile\tcondition\tdirection\tmagnitude\tinclude\treason\n"


def write(tmp_path, trials):
    (tmp_path / "p.tsv").write_text(PEOPLE)
    (tmp_path / "t.tsv").write_text(HEADER + trials)
    (tmp_path / "a.c3d").write_bytes(b"")
    return tmp_path / "p.tsv", tmp_path / "t.tsv"


def test_every_bad_row_is_reported_at_once(tmp_path):
    p, t = write(tmp_path, "P01\tt1\tmissing.c3d\tquiet\t\t\ttrue\t\n"
                           "P99\tt2\ta.c3d\tperturbation\tleft\tsmall\ttrue\t\n"
                           "P01\tt3\ta.c3d\tperturbation\tup\tsmall\tmaybe\t\n")
    with pytest.raises(SheetError) as err:
        load_sheets(p, t)
    msg = str(err.value)
    assert "row 2" in msg and "missing.c3d" in msg
    assert "row 3" in msg and "unknown participant 'P99'" in msg
    assert "direction 'up'" in msg and "include 'maybe'" in msg
    assert "a.c3d' is listed under 2 trials: 'P99/t2' (row 3), 'P01/t3' (row 4)" in msg
    assert msg.startswith("5 problem(s)")


def test_valid_sheets_load(tmp_path):
    p, t = write(tmp_path, "P01\tt1\ta.c3d\tperturbation\tleft\tsmall\ttrue\t\n")
    people, trials = load_sheets(p, t)
    assert trials["include"].tolist() == [True]
    assert people["height_m"].tolist() == [1.70]


def _people(row):
    return "participant\tsex\tage_y\theight_m\tmass_kg\ttrochanteric_height_m\tnotes\n" + row


OK_TRIAL = "P01\tt1\ta.c3d\tquiet\t\t\ttrue\t\n"
BAD_INPUT = {
    "participant id with a trailing space": (
        _people("P01 \tF\t22\t1.70\t65\t\t\n"), OK_TRIAL.replace("P01", "P01 "),
        "participant id 'P01 ' has leading or trailing spaces"),
    "participant id climbing out of the results": (
        _people("../evil\tF\t22\t1.70\t65\t\t\n"), OK_TRIAL.replace("P01", "../evil"),
        "participant id '../evil' may hold only"),
    "trial id climbing out of the output folder": (
        PEOPLE, "P01\t../../../evil\ta.c3d\tquiet\t\t\ttrue\t\n", "trial id '../../../evil'"),
    "relative file path outside the data folder": (
        PEOPLE, "P01\tt1\t../outside.c3d\tquiet\t\t\ttrue\t\n", "is outside the data folder"),
    "absolute file path outside the data folder": (
        PEOPLE, "P01\tt1\t{outside}\tquiet\t\t\ttrue\t\n", "is outside the data folder"),
    "symbolic link out of the data folder": (
        PEOPLE, "P01\tt1\tlink.c3d\tquiet\t\t\ttrue\t\n", "is outside the data folder"),
    "mass nan": (_people("P01\tF\t22\t1.70\tnan\t\t\n"), OK_TRIAL, "mass_kg 'nan' is not a positive"),
    "mass inf": (_people("P01\tF\t22\t1.70\tinf\t\t\n"), OK_TRIAL, "mass_kg 'inf' is not a positive"),
    "height in centimetres": (_people("P01\tF\t22\t170\t65\t\t\n"), OK_TRIAL,
                              "height_m 170 is outside the plausible range"),
    "trochanteric height in centimetres": (_people("P01\tF\t22\t1.70\t65\t90\t\n"), OK_TRIAL,
                                           "trochanteric_height_m 90 is outside"),
    "one file under two trial names": (
        PEOPLE, OK_TRIAL + "P01\tt2\ta.c3d\tquiet\t\t\ttrue\t\n", "is listed under 2 trials"),
}


@pytest.mark.parametrize("case", sorted(BAD_INPUT))
def test_bad_sheet_rows_are_errors_naming_the_row(tmp_path, case):
    people, trials, message = BAD_INPUT[case]
    data = tmp_path / "data"
    data.mkdir()
    (data / "a.c3d").write_bytes(b"")
    (tmp_path / "outside.c3d").write_bytes(b"")
    (data / "link.c3d").symlink_to(tmp_path / "outside.c3d")
    (tmp_path / "p.tsv").write_text(people)
    (tmp_path / "t.tsv").write_text(HEADER + trials.format(outside=tmp_path / "outside.c3d"))
    before = sorted(tmp_path.rglob("*"))
    with pytest.raises(SheetError) as err:
        load_sheets(tmp_path / "p.tsv", tmp_path / "t.tsv", data)
    assert message in str(err.value)
    assert "row 2" in str(err.value) or "listed under" in str(err.value)
    assert sorted(tmp_path.rglob("*")) == before  # nothing written
