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
    assert msg.startswith("4 problem(s)")


def test_valid_sheets_load(tmp_path):
    p, t = write(tmp_path, "P01\tt1\ta.c3d\tperturbation\tleft\tsmall\ttrue\t\n")
    people, trials = load_sheets(p, t)
    assert trials["include"].tolist() == [True]
    assert people["height_m"].tolist() == [1.70]
