"""The blackboard script language: parsing, precedence, units, keys, errors with their offsets,
and the interpreter's semantics and type rules (docs/guide/tree-files.md, "Scripts")."""

from __future__ import annotations

import builtins
from pathlib import Path
from typing import Any

import pytest

from pegbt.core import script as script_module
from pegbt.core.script import (
    MAX_DEPTH,
    MAX_NESTING,
    MAX_STRING,
    ScriptRuntimeError,
    ScriptSyntaxError,
    parse_condition,
    parse_script,
    run,
)


def execute(code: str, **blackboard: Any) -> dict[str, Any]:
    """Run `code` on a blackboard holding `blackboard`; the blackboard afterwards."""
    run(parse_script(code), blackboard.__getitem__, blackboard.__setitem__)
    return blackboard


def value(expression: str, **blackboard: Any) -> Any:
    return execute(f"result := {expression}", **blackboard)["result"]


def runtime_error(code: str, **blackboard: Any) -> str:
    with pytest.raises(ScriptRuntimeError) as caught:
        execute(code, **blackboard)
    return caught.value.message


# -- syntax and precedence ---------------------------------------------------------------------


@pytest.mark.parametrize(
    ("expression", "expected"),
    [
        ("1 + 2 * 3", 7),
        ("(1 + 2) * 3", 9),
        ("10 - 4 - 3", 3),  # left-associative
        ("12 / 3 / 2", 2.0),
        ("-2 * 3", -6),
        ("- -2", 2),
        ("2 * -3", -6),
        ("1 + 2 == 3", True),
        ("1 < 2 < 3", True),  # a chain, as BT.CPP's comparison lists
        ("3 > 2 > 2", False),
        ("1 < 2 == 2 < 3", True),
        ("true || false && false", True),  # && binds tighter than || (C, not BT.CPP)
        ("!false && true", True),
        ("!(1 < 2)", False),
        ("1 < 2 ? 'yes' : 'no'", "yes"),
        ("false ? 1 : true ? 2 : 3", 2),  # the else branch nests to the right
        ("1 + 1 == 2 ? 10 : 20", 10),
    ],
)
def test_precedence_and_associativity(expression: str, expected: Any) -> None:
    assert value(expression) == expected


def test_statements_run_in_order_and_a_trailing_semicolon_is_allowed() -> None:
    assert execute("a := 1; b := a + 1; a := b * 10;") == {"a": 20, "b": 2}


def test_newlines_are_blanks_so_block_scalars_hold_scripts() -> None:
    assert execute("a := 1;\nb := a +\n  2;\n") == {"a": 1, "b": 3}


@pytest.mark.parametrize(
    ("literal", "expected"),
    [
        ("0.5 mm", 0.0005),
        ("0.5mm", 0.0005),
        ("10 N", 10.0),
        ("250 ms", 0.25),
        ("25 deg", 0.4363323129985824),
        ("5 mm/s", 0.005),
        ("2 N m", 2.0),
        ("1e3 N s/m", 1000.0),
        ("9.81 m/s^2", 9.81),
        ("3 µm", 3e-06),
        ("50 %", 0.5),
        ("1.5", 1.5),
        (".5", 0.5),
        ("1e-3", 0.001),
        ("42", 42),
    ],
)
def test_numbers_and_quantities_become_si(literal: str, expected: float) -> None:
    assert value(literal) == pytest.approx(expected)


def test_quantities_compare_in_si_with_what_leaves_write() -> None:
    assert value("force > 10 N", force=12.0) is True
    assert execute("travel += 0.5 mm", travel=0.002)["travel"] == pytest.approx(0.0025)
    assert value("depth >= 24 mm && depth < 2.5 cm", depth=0.0245) is True


def test_a_slash_with_blanks_divides_by_a_key_even_one_named_like_a_unit() -> None:
    assert value("10 mm / s", s=2) == pytest.approx(0.005)
    assert value("10 mm/s", s=2) == pytest.approx(0.01)  # no blanks: the unit mm/s


def test_a_name_after_a_unit_is_not_swallowed_into_it() -> None:
    with pytest.raises(ScriptSyntaxError) as caught:
        parse_script("x := 3 m_x")
    assert (caught.value.offset, caught.value.message) == (7, "expected ';' between statements, got 'm_x'")


def test_strings_and_booleans() -> None:
    assert value("'peg' + '-' + 'hole'") == "peg-hole"
    assert value("'abc' < 'abd'") is True
    assert value("name == 'spiral'", name="spiral") is True
    assert value("true == !false") is True
    assert value("''") == ""


def test_parse_condition_takes_one_expression() -> None:
    program = parse_condition("attempts >= 3 && !done")
    assert run(program, {"attempts": 3, "done": False}.__getitem__) is True
    assert run(program, {"attempts": 2, "done": False}.__getitem__) is False
    assert str(program) == "attempts >= 3 && !done"


# -- keys ------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("code", "reads", "writes"),
    [
        ("attempts += 1; done = attempts >= 3", ("attempts", "done"), ("attempts", "done")),
        ("x := 1; y := x + 1", (), ("x", "y")),  # x is the script's own before it is read
        ("y := x + 1; x := 2", ("x",), ("y", "x")),  # read before it is assigned
        ("x := x + 1", ("x",), ("x",)),
        ("x := 0; x += 1", (), ("x",)),
        ("ok := a > b ? c : d", ("a", "b", "c", "d"), ("ok",)),
        ("a && b", ("a", "b"), ()),
    ],
)
def test_keys_read_and_written_come_from_the_code(code: str, reads: tuple[str, ...], writes: tuple[str, ...]) -> None:
    program = parse_script(code)
    assert (program.reads, program.writes) == (reads, writes)


# -- syntax errors, with the offset of the offending character -----------------------------------


@pytest.mark.parametrize(
    ("code", "offset", "message"),
    [
        ("x := ", 4, "expected a value, got the end of the code"),
        ("x := (1 + 2", 11, "expected ')' to close the '(' at character 6, got the end of the code"),
        ("x := 1 +* 2", 8, "expected a value, got '*'"),
        ("x := 'abc", 5, "unterminated string: a closing ' is missing"),
        ('x := "abc"', 5, "strings are written in single quotes: 'text'"),
        ("a & b", 2, "'&' is not an operator (did you mean '&&'?)"),
        ("a | b", 2, "'|' is not an operator (did you mean '||'?)"),
        ("x := 3 sec", 7, "unknown unit 'sec' in '3 sec' (did you mean 's'?)"),
        ("x := 1 y := 2", 7, "expected ';' between statements, got 'y'"),
        ("x := 1; 3 = x", 10, "only a blackboard key can be assigned with '='"),
        ("x := a ? 1", 10, "expected ':' for the '?' at character 8, got the end of the code"),
        ("x := 1e999", 5, "'1e999' is not a finite number"),
        ("x := 2 # 3", 7, "unexpected character '#'"),
        ("  ;  ", 0, "the script is empty"),
        ("", 0, "the script is empty"),
    ],
)
def test_syntax_errors_point_at_the_character(code: str, offset: int, message: str) -> None:
    with pytest.raises(ScriptSyntaxError) as caught:
        parse_script(code)
    assert (caught.value.offset, caught.value.message) == (offset, message)


@pytest.mark.parametrize(
    ("code", "offset", "message"),
    [
        ("attempts = 3", 9, "'=' assigns: a condition only compares (did you mean '=='?)"),
        ("x += 1", 2, "'+=' assigns: a condition only reads (assign in a Script)"),
        ("a; b", 1, "a condition is one expression, without ';'"),
        ("a b", 2, "expected an operator, got 'b'"),
        ("attempts + 1", 0, "a condition gives true or false, this gives a number or a string"),
        ("'yes'", 0, "a condition gives true or false, this gives a string"),
        ("-x", 0, "a condition gives true or false, this gives a number"),
    ],
)
def test_a_condition_only_tests(code: str, offset: int, message: str) -> None:
    with pytest.raises(ScriptSyntaxError) as caught:
        parse_condition(code)
    assert (caught.value.offset, caught.value.message) == (offset, message)


def test_nesting_and_depth_are_bounded_before_anything_recurses_far() -> None:
    with pytest.raises(ScriptSyntaxError, match=f"nested deeper than {MAX_NESTING} levels"):
        parse_script("x := " + "(" * 1000 + "1" + ")" * 1000)
    with pytest.raises(ScriptSyntaxError, match=f"nested deeper than {MAX_DEPTH} levels"):
        parse_script("x := " + " + ".join(["1"] * 10_000))
    parse_script("x := " + " + ".join(["1"] * (MAX_DEPTH - 1)))  # within the bound


# -- run time ----------------------------------------------------------------------------------


def test_assignment_creates_with_colon_equals_and_changes_with_equals() -> None:
    assert execute("x := 1") == {"x": 1}
    assert execute("x = 2", x=1) == {"x": 2}
    assert runtime_error("x = 2") == (
        "blackboard key 'x' is not set ('=' assigns a key that exists, ':=' creates one) in `x = 2`"
    )


def test_compound_assignments() -> None:
    assert execute("a += 2; b -= 2; c *= 2; d /= 2", a=1, b=1, c=3, d=3) == {"a": 3, "b": -1, "c": 6, "d": 1.5}
    assert execute("s += 'b'", s="a") == {"s": "ab"}
    assert runtime_error("n += 1") == "blackboard key 'n' is not set in `n += 1`"


def test_integers_stay_integers_and_division_is_true_division() -> None:
    counted = execute("attempts += 1", attempts=0)["attempts"]
    assert counted == 1 and isinstance(counted, int)
    assert value("7 / 2") == 3.5


def test_number_equality_forgives_rounding() -> None:
    assert value("0.1 + 0.2 == 0.3") is True
    assert value("0.1 + 0.2 - 0.3 == 0") is True
    assert value("0.5 mm == 0.0005") is True
    assert value("1 mm == 1.001 mm") is False  # a micrometre is a difference, not rounding


@pytest.mark.parametrize(
    ("code", "message"),
    [
        ("x := s + n", "'+' needs two numbers or two strings, got 'a' (a string) and 3 (a number) in `s + n`"),
        ("x := n - s", "'-' needs two numbers, got 3 (a number) and 'a' (a string) in `n - s`"),
        ("x := b + 1", "'+' needs two numbers or two strings, got true (a boolean) and 1 (a number) in `b + 1`"),
        ("x := n / 0", "division by zero in `n / 0`"),
        ("x := n / (1 - 1)", "division by zero in `n / (1 - 1)`"),
        ("n /= 0", "division by zero in `n /= 0`"),
        ("x := b == n", "cannot compare true (a boolean) with 3 (a number) in `b == n`"),
        ("x := s < n", "cannot compare 'a' (a string) with 3 (a number) in `s < n`"),
        ("x := b < true", "'<' orders numbers or strings, got true (a boolean) and true (a boolean) in `b < true`"),
        ("x := missing + 1", "blackboard key 'missing' is not set in `missing`"),
        ("x := !n", "'!' needs true or false, got 3 (a number) in `n`"),
        ("x := n && b", "'&&' needs true or false, got 3 (a number) in `n`"),
        ("x := n ? 1 : 2", "'?' needs true or false, got 3 (a number) in `n`"),
        ("x := -s", "'-' needs a number, got 'a' (a string) in `-s`"),
        ("x := none + 1", "'+' needs two numbers or two strings, got null (a null) and 1 (a number) in `none + 1`"),
        ("x := 1e300 * 1e300", "'*' overflows: the result is not a finite number in `1e300 * 1e300`"),
        ("s -= 'a'", "'-' needs two numbers, got 'a' (a string) and 'a' (a string) in `s -= 'a'`"),
    ],
)
def test_type_errors_name_the_values_and_the_expression(code: str, message: str) -> None:
    assert runtime_error(code, s="a", n=3, b=True, none=None) == message


def test_and_or_and_the_conditional_evaluate_only_what_they_need() -> None:
    assert value("false && missing") is False
    assert value("true || missing") is True
    assert value("true ? 1 : missing") == 1
    assert value("n > 0 && 10 / n > 1", n=0) is False  # the division is never reached


def test_a_failing_statement_leaves_the_earlier_ones_done() -> None:
    blackboard: dict[str, Any] = {}
    with pytest.raises(ScriptRuntimeError):
        run(parse_script("a := 1; b := a + 'x'; c := 3"), blackboard.__getitem__, blackboard.__setitem__)
    assert blackboard == {"a": 1}


def test_growth_is_bounded() -> None:
    assert runtime_error("s += s", s="x" * (MAX_STRING // 2 + 1)) == (
        f"the string would be longer than {MAX_STRING:,} characters in `s += s`"
    )
    squared = execute("n *= n; n *= n", n=2**40)["n"]  # an integer past 2**53 becomes a float
    assert isinstance(squared, float) and squared == pytest.approx(2.0**160)


def test_no_python_evaluation_of_the_code(monkeypatch: pytest.MonkeyPatch) -> None:
    def refused(*args: object, **kwargs: object) -> None:
        raise AssertionError("the script language must not run Python")

    for name in ("eval", "exec", "compile"):
        monkeypatch.setattr(builtins, name, refused)
    assert execute("x := __import__; y := x", __import__=1) == {"__import__": 1, "x": 1, "y": 1}
    source = Path(script_module.__file__).read_text(encoding="utf-8")
    assert "eval(" not in source and "exec(" not in source and "import ast" not in source
