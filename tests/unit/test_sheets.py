import re

import jsonschema
import pytest

from stabmargin.io import sheets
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


# --- the schema (schemas/sheets.schema.yaml) and the code agree ------------------------------

# The hand-written checks the schema replaced, as they were (io.sheets before issue 15).
OLD_PLAUSIBLE = {"height_m": (0.5, 2.5), "mass_kg": (10.0, 300.0),
                 "trochanteric_height_m": (0.3, 1.5)}
OLD_ENUMS = {("trial", "condition"): {"static", "quiet", "perturbation", "gait"},
             ("trial", "direction"): {"forward", "backward", "left", "right"},
             ("trial", "magnitude"): {"small", "large"},
             ("participant", "sex"): {"F", "M", ""}}
OLD_COLUMNS = {"participant": ["participant", "sex", "age_y", "height_m", "mass_kg"],
               "trial": ["participant", "trial", "file", "condition", "direction", "magnitude",
                         "include"]}
OLD_ID = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]{0,63}")
RULES = {"enum", "pattern", "minimum", "maximum", "exclusiveMinimum", "minLength", "not"}


def _subschemas(node):
    """Every subschema whose failure is reported (not those under ``not`` or ``if``)."""
    if isinstance(node, dict):
        yield node
        for key, value in node.items():
            if key not in ("not", "if"):
                yield from _subschemas(value)
    elif isinstance(node, list):
        for value in node:
            yield from _subschemas(value)


def test_schema_is_valid_and_every_rule_has_its_message():
    jsonschema.Draft202012Validator.check_schema(sheets.SCHEMA)
    for sub in _subschemas(sheets.SCHEMA):
        if RULES & set(sub) or sub.get("type") in ("number", "boolean"):
            assert "x-message" in sub, sub


def test_schema_holds_the_bounds_enumerations_and_columns_of_the_code_it_replaced():
    rows = sheets.SCHEMA["$defs"]
    bounds = {col: (spec["allOf"][0]["minimum"], spec["allOf"][0]["maximum"])
              for col, spec in rows["participant"]["properties"].items()
              if spec.get("type") == "number"}
    # the old columns keep their bounds (the subject measurements of issue 18/19 are new)
    assert {col: bounds[col] for col in OLD_PLAUSIBLE} == OLD_PLAUSIBLE
    for col in bounds:
        assert rows["participant"]["properties"][col]["exclusiveMinimum"] == 0
    enums = {(kind, col): set(spec["enum"])
             for kind in ("participant", "trial")
             for part in (rows[kind], rows[kind].get("then", {}))
             for col, spec in part.get("properties", {}).items() if "enum" in spec}
    assert enums == OLD_ENUMS
    assert rows["trial"]["if"]["properties"]["condition"] == {"const": "perturbation"}
    assert {k: rows[k]["required"] for k in OLD_COLUMNS} == OLD_COLUMNS
    assert sheets.PARTICIPANT_COLUMNS == OLD_COLUMNS["participant"]
    assert sheets.TRIAL_COLUMNS == OLD_COLUMNS["trial"]
    ids = jsonschema.Draft202012Validator({"$defs": rows, "$ref": "#/$defs/id"})
    for text in ["P01", "p.1-a_b", "a" * 64, "a" * 65, "", " P01", "P01 ", "../x", "a..b",
                 ".hidden", "_x", "a/b", "é", "a b"]:
        old = bool(OLD_ID.fullmatch(text)) and ".." not in text
        assert ids.is_valid(text) == old, text


GOOD_PERSON = {"participant": "P01", "sex": "F", "age_y": "22", "height_m": "1.70",
               "mass_kg": "65", "trochanteric_height_m": "0.90", "notes": ""}
GOOD_TRIAL = {"participant": "P01", "trial": "t1", "file": "a.c3d", "condition": "perturbation",
              "direction": "left", "magnitude": "small", "include": "true", "reason": ""}
# one bad cell of each kind: sheet, column, bad value, what the message says of it
BAD_CELL = [
    ("participant", "participant", "", "empty participant id"),
    ("participant", "participant", "P01 ", "'P01 ' has leading or trailing spaces"),
    ("participant", "participant", "P/01", "'P/01' may hold only"),
    ("participant", "sex", "female", "sex 'female' is not F or M"),
    ("participant", "height_m", "tall", "height_m 'tall' is not a positive number"),
    ("participant", "height_m", "-1.7", "height_m '-1.7' is not a positive number"),
    ("participant", "height_m", "170", "height_m 170 is outside the plausible range [0.5, 2.5]"),
    ("participant", "mass_kg", "nan", "mass_kg 'nan' is not a positive number"),
    ("participant", "mass_kg", "65000", "mass_kg 65000 is outside the plausible range [10, 300]"),
    ("participant", "trochanteric_height_m", "0.1",
     "trochanteric_height_m 0.1 is outside the plausible range [0.3, 1.5]"),
    ("trial", "trial", "", "empty trial id"),
    ("trial", "trial", "t1\u00a0", "has leading or trailing spaces"),
    ("trial", "trial", "..", "trial id '..' may hold only"),
    ("trial", "condition", "walk", "condition 'walk' not in"),
    ("trial", "direction", "up", "direction 'up' not in ['backward', 'forward', 'left', 'right']"),
    ("trial", "magnitude", "huge", "magnitude 'huge' not in ['large', 'small']"),
    ("trial", "include", "maybe", "include 'maybe' is not true or false"),
]


@pytest.mark.parametrize("kind, column, value, says", BAD_CELL)
def test_a_bad_cell_gives_one_message_naming_file_row_column_and_value(tmp_path, kind, column,
                                                                       value, says):
    person, trial = dict(GOOD_PERSON), dict(GOOD_TRIAL)
    (person if kind == "participant" else trial)[column] = value
    if column == "participant":
        trial["participant"] = value  # the trial stays its participant's
    for name, row in (("p.tsv", person), ("t.tsv", trial)):
        (tmp_path / name).write_text("\t".join(row) + "\n" + "\t".join(row.values()) + "\n")
    (tmp_path / "a.c3d").write_bytes(b"")
    with pytest.raises(SheetError) as err:
        load_sheets(tmp_path / "p.tsv", tmp_path / "t.tsv")
    problems = str(err.value).splitlines()[1:]
    assert len(problems) == 1, problems
    sheet = tmp_path / ("p.tsv" if kind == "participant" else "t.tsv")
    row = (f"participant '{person['participant']}'" if kind == "participant"
           else f"trial '{trial['participant']}/{trial['trial']}'")
    assert problems[0].strip().startswith(f"{sheet} row 2 ({row}): ")
    assert column in problems[0] and says in problems[0]


def test_cells_are_read_by_their_column_type():
    schema = sheets.SCHEMA["$defs"]["trial"]
    typed = sheets._typed({**GOOD_TRIAL, "include": " YES ", "reason": ""}, schema)
    assert typed["include"] is True and "reason" not in typed  # optional and empty: absent
    people = sheets.SCHEMA["$defs"]["participant"]
    typed = sheets._typed({**GOOD_PERSON, "height_m": "inf", "trochanteric_height_m": ""}, people)
    assert typed["height_m"] == "inf" and typed["mass_kg"] == 65.0
    assert "trochanteric_height_m" not in typed
