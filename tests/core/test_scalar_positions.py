"""A character of a YAML string value is found where the file wrote it, in every scalar style,
and a field's parser reports its errors there (Field.parse, TextError)."""

from __future__ import annotations

import pytest

from pegbt.core.diagnostics import Diagnostic
from pegbt.core.fields import Field, TextError, check_mapping
from pegbt.core.scalar_positions import position
from pegbt.core.yamlnodes import Node, load_text


def found(yaml_text: str) -> tuple[int, int]:
    """Where position() finds the first '@' of the value of `v` in `yaml_text`."""
    node = load_text(yaml_text, "f.yaml").value["v"]
    return position(node, node.value.index("@"))


def line_col(yaml_text: str, needle: str) -> tuple[int, int]:
    """The 1-based line and column of the first `needle` in the raw text."""
    index = yaml_text.index(needle)
    line = yaml_text.count("\n", 0, index) + 1
    return line, index - (yaml_text.rfind("\n", 0, index) + 1) + 1


@pytest.mark.parametrize(
    "text",
    [
        "v: a + b @ c\n",  # plain
        "w: 1\nv: 'it''s a @ here'\n",  # single quotes, '' stands for one
        'v: "say \\"hi\\" @"\n',  # double quotes with escapes
        'v: "\\x41\\u00e9 @"\n',  # hexadecimal escapes
        "{w: 1, v: 'x := ''a'' @'}\n",  # inside a flow mapping
        "v: |\n  line one\n  two @ here\n",  # literal block
        "v: |\n  a\n\n    indented @\n",  # a blank line, a more indented line
        "v: >\n  folded\n  text @ here\n",  # folded block
        "v: plain\n  continued @\n",  # a plain scalar over two lines
        "v: 'quoted\n   continued @'\n",
        'v: "escaped \\\n   break @"\n',
    ],
)
def test_a_character_is_found_where_it_was_written(text: str) -> None:
    assert found(text) == line_col(text, "@")


def test_the_end_of_the_value_is_just_after_its_last_character() -> None:
    text = "v: 'abc'\n"
    node = load_text(text, "f.yaml").value["v"]
    assert position(node, 3) == line_col(text, "'\n")  # the closing quote


def test_a_value_without_its_text_gives_its_own_position() -> None:
    node = Node("pasted ${x}", "f.yaml", 4, 9)  # a substituted or command-line value
    assert position(node, 5) == (4, 9)


def _refuse_at(code: str) -> str:
    if "!" in code:
        raise TextError("no '!' here", code.index("!"))
    return code.upper()


def test_a_fields_parser_reports_at_the_character_and_gives_the_leaf_its_result() -> None:
    text = "good: {code: abc}\nbad: {code: 'ab!c'}\n"
    doc = load_text(text, "f.yaml")
    schema = {"code": Field(str, parse=_refuse_at)}
    diagnostics: list[Diagnostic] = []
    assert check_mapping(doc.value["good"], schema, diagnostics) == {"code": "ABC"}
    assert check_mapping(doc.value["bad"], schema, diagnostics, owner="Leaf") == {}
    assert diagnostics == [Diagnostic("f.yaml", *line_col(text, "!"), "Leaf: code: no '!' here")]
