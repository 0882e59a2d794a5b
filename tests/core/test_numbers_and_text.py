"""Numbers and text at the edges (issue 26, section 4): integers of any size, YAML 1.1's
exponent quirk and non-ASCII digits are one positioned line each, never a Python error."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from pegbt.core.diagnostics import InputError
from pegbt.core.script import ScriptSyntaxError, tokenize
from pegbt.core.yamlnodes import load_text, load_value

PEGBT = [sys.executable, "-m", "pegbt.trees.cli.main"]


@pytest.mark.parametrize(("text", "value"), [("1e3", 1000.0), ("1.0e300", 1e300), ("-2E-3", -0.002), ("'1e3'", "1e3")])
def test_exponents_are_numbers_as_in_yaml_1_2(text: str, value: object) -> None:
    assert load_text(f"a: {text}", "f.yaml").plain() == {"a": value}
    assert load_value(text, "--param a") == value


@pytest.mark.parametrize("digits", [19, 4301, 100_000])
def test_an_integer_of_any_length_is_refused_where_it_is_written(digits: int) -> None:
    with pytest.raises(InputError, match=rf"f.yaml:2:7: YAML limit: an integer of {digits:,} digits, more than 18"):
        load_text("x: 1\nlong: " + "7" * digits, "f.yaml")
    with pytest.raises(InputError, match=r"--param n: YAML limit: an integer of"):
        load_value("7" * digits, "--param n")


def test_huge_numbers_on_the_command_line_are_one_line(tmp_path: Path) -> None:
    logic = str(Path(__file__).resolve().parents[2] / "examples" / "logic.yaml")
    for option in ("--param", "--cell-param"):
        name = "time_limit" if option == "--cell-param" else "pause"
        done = subprocess.run(
            [*PEGBT, "run", logic, option, f"{name}={'9' * 5000}"], capture_output=True, text=True, timeout=60
        )
        assert done.returncode == 2 and "Traceback" not in done.stderr, done.stderr
        assert "an integer of 5,000 digits" in done.stderr and len(done.stderr.splitlines()) == 1


@pytest.mark.parametrize(("code", "column"), [("x = 2²", 5), ("x = ٣ + 1", 4), ("x = 1 + ¹", 8)])
def test_a_non_ascii_digit_is_refused_at_its_column(code: str, column: int) -> None:
    with pytest.raises(ScriptSyntaxError, match="unexpected character") as info:
        tokenize(code)
    assert info.value.offset == column


def test_a_long_number_in_a_script_is_quoted_short() -> None:
    with pytest.raises(ScriptSyntaxError, match=r"is not a finite number") as info:
        tokenize("x = " + "1" * 5000)
    assert "(5000 characters)" in str(info.value) and len(str(info.value)) < 200
