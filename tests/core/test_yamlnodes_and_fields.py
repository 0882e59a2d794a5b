import pytest

from pegbt.core.diagnostics import Diagnostic, InputError
from pegbt.core.fields import Field, Section, apply_override, check_mapping, parse_assignment
from pegbt.core.yamlnodes import load_file, load_text


def test_nodes_know_where_they_were_written() -> None:
    root = load_text("a:\n  b: [1, 2]\n  c: x\n", "f.yaml")
    b = root.value["a"].value["b"]
    assert (b.line, b.col) == (2, 6)
    assert (root.value["a"].keys["c"].line, root.value["a"].keys["c"].col) == (3, 3)
    assert root.plain() == {"a": {"b": [1, 2], "c": "x"}}


def test_empty_and_missing_files_are_input_errors(tmp_path) -> None:
    with pytest.raises(InputError, match=r"f\.yaml:1:1: the file is empty"):
        load_text("", "f.yaml")
    with pytest.raises(InputError, match=r"nope\.yaml:1:1: file not found"):
        load_file(tmp_path / "nope.yaml", "nope.yaml")


SCHEMA = {
    "depth": Field(float, "length", default=0.02, range=(0.0, 0.1), doc="insertion depth"),
    "mode": Field(str, default="push", choices=("push", "spiral")),
    "gains": Field(list, "stiffness", default=[1.0, 1.0, 1.0], length=3),
    "count": Field(int),
    "mount": Section({"kind": Field(str, default="rigid", choices=("rigid", "compliant"))}),
}


def test_check_mapping_coerces_and_defaults() -> None:
    node = load_text("depth: 22 mm\ncount: 3\ngains: [1 N/m, 2, '3 N/mm']\n", "c.yaml")
    diagnostics: list[Diagnostic] = []
    values = check_mapping(node, SCHEMA, diagnostics)
    assert diagnostics == []
    assert values["depth"] == pytest.approx(0.022)
    assert values["gains"] == pytest.approx([1.0, 2.0, 3000.0])
    assert values["mode"] == "push"
    assert values["mount"] == {"kind": "rigid"}


def test_check_mapping_reports_every_problem_where_it_is() -> None:
    node = load_text("depth: 2 m\nmod: push\ncount: 1.5\nmount: {kind: bolted}\n", "c.yaml")
    diagnostics: list[Diagnostic] = []
    check_mapping(node, SCHEMA, diagnostics, owner="Insert")
    text = sorted(str(d) for d in diagnostics)
    assert text == [
        "c.yaml:1:8: Insert: depth: 2 m is out of range [0 mm, 100 mm]",
        "c.yaml:2:1: Insert: unknown parameter 'mod' (did you mean 'mode'?)",
        "c.yaml:3:8: Insert: count: expected an integer, got 1.5",
        "c.yaml:4:15: Insert.mount: kind: 'bolted' is not one of rigid, compliant",
    ]


def test_overrides_set_dotted_paths_and_name_the_option() -> None:
    node = load_text("mount: {kind: rigid}\n", "c.yaml")
    name, value = parse_assignment("mount.kind=compliant", "--cell-param")
    apply_override(node, name, value, "--cell-param")
    apply_override(node, "depth", "5 kg", "--cell-param")
    diagnostics: list[Diagnostic] = []
    values = check_mapping(node, {**SCHEMA, "count": Field(int, default=1)}, diagnostics)
    assert values["mount"]["kind"] == "compliant"
    assert [str(d) for d in diagnostics] == [
        "--cell-param depth: depth: '5 kg' is a mass, expected a length like '0.3 mm'"
    ]
    with pytest.raises(InputError, match="expected NAME=VALUE"):
        parse_assignment("depth", "--param")


def test_a_six_vector_takes_a_unit_per_component() -> None:
    from pegbt.core.fields import WRENCH

    wrench = Field(list, WRENCH, length=6)
    assert wrench.coerce(["0 N", "0 N", "10 N", "0 N m", "0 N m", "20 N mm"]) == pytest.approx([0, 0, 10.0, 0, 0, 0.02])
    assert wrench.coerce([0, 0, 10, 0, 0, 0]) == [0, 0, 10, 0, 0, 0]  # bare numbers are SI
    assert wrench.describe_type() == "list[6] (force, torque)"
    with pytest.raises(ValueError, match=r"component 4: '1 N' is a force, expected a torque"):
        wrench.coerce(["0 N", "0 N", "10 N", "1 N", "0 N m", "0 N m"])
    with pytest.raises(ValueError, match="per-component dimensions"):
        Field(list, WRENCH, length=3)


def test_range_errors_echo_the_value_as_written_and_the_range_in_display_units() -> None:
    clearance = Field(float, "length", range=(1e-3, 1.0))
    with pytest.raises(ValueError) as caught:
        clearance.coerce("-25.3 mm")
    assert str(caught.value) == "-25.3 mm is out of range [1 mm, 1 m]"
    tilt = Field(float, "angle", range=(0.0, 0.5))
    with pytest.raises(ValueError) as caught:
        tilt.coerce("40 deg")
    assert str(caught.value) == "40 deg is out of range [0 rad, 0.5 rad]"  # the bound as declared, 0.5 (rad)
    timeout = Field(float, "time", range=(1e-3, float("inf")))
    with pytest.raises(ValueError, match=r"^-1 s is out of range \(at least 1 ms\)$"):
        timeout.coerce("-1 s")
    retries = Field(int, range=(1, 10))
    with pytest.raises(ValueError, match=r"^0 is out of range \[1, 10\]$"):
        retries.coerce(0)


def test_a_bare_number_out_of_range_says_how_it_was_read() -> None:
    clearance = Field(float, "length", range=(0.0, 0.01))
    with pytest.raises(ValueError) as caught:
        clearance.coerce(0.3)
    assert str(caught.value) == (
        '0.3 is out of range [0 mm, 10 mm]; 0.3 is read as 0.3 m; write "0.3 mm" if you meant millimetres'
    )
    with pytest.raises(ValueError, match=r'25 is read as 25 rad; write "25 deg" if you meant degrees'):
        Field(float, "angle", range=(0.0, 1.0)).coerce(25)
    with pytest.raises(ValueError, match=r"^0.3 is out of range \[0 mm, 10 mm\]; 0.3 is read as 0.3 m;"):
        clearance.coerce("0.3")  # a number in quotes is as bare
    with pytest.raises(ValueError) as caught:  # a force's SI unit is what people write: no hint
        Field(float, "force", range=(0.0, 100.0)).coerce(200)
    assert str(caught.value) == "200 is out of range [0 N, 100 N]"
    assert clearance.coerce(0.003) == pytest.approx(0.003)  # in range: SI, as documented, no complaint


def test_each_component_of_a_vector_is_checked_in_its_own_unit() -> None:
    from pegbt.core.fields import WRENCH

    wrench = Field(list, WRENCH, default=[0.0] * 6, range=(-50.0, 50.0), length=6)
    with pytest.raises(ValueError) as caught:
        wrench.coerce(["0 N", "0 N", "10 N", "0 N m", "60 N m", "0 N m"])
    assert str(caught.value) == "component 5: 60 N m is out of range [-50 N m, 50 N m]"
    assert wrench.describe_ranges() == "[-50 N, 50 N], [-50 N m, 50 N m]"


def test_values_are_displayed_in_the_units_a_tree_file_uses() -> None:
    assert Field(float, "length", default=0.0003).display(0.0003) == "0.3 mm"
    assert Field(float, "time").display(0.25) == "250 ms"
    assert Field(list, "stiffness", length=2).display([500.0, 2e4]) == "[500 N/m, 20000 N/m]"
    assert Field(str, default="push").display("push") == "push"
    assert Field(bool).display(False) == "false"
    assert Field(float, "length").display(Field(float, "length").default) == "required"


def test_the_json_schema_offers_defaults_as_a_tree_file_writes_them() -> None:
    assert Field(float, "length", default=0.0003).json_schema()["default"] == "0.3 mm"
    assert Field(list, "length", default=[0.0, 0.003], length=2).json_schema()["default"] == ["0 mm", "3 mm"]
    assert Field(float, default=0.5).json_schema()["default"] == 0.5  # no unit to write
    assert Field(int, default=3).json_schema()["default"] == 3
