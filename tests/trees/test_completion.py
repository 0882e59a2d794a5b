"""Shell completion (trees/cli/completion.py): asked the way bash and zsh ask, through argcomplete's
environment protocol in a subprocess of the installed `pegbt`, it completes commands, options,
tree files, cell names and skill names; `pegbt completion bash|zsh` prints the shell's hook."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from pegbt.trees.cli.main import main

pytest.importorskip("argcomplete")
ROOT = Path(__file__).resolve().parents[2]
PEGBT = Path(sys.executable).with_name("pegbt")


def complete(line: str, tmp_path: Path, shell: str = "bash") -> list[str]:
    """What the shell hook gets for the command line `line`, the cursor at its end."""
    out = tmp_path / "completions"
    env = {
        **os.environ,
        "_ARGCOMPLETE": "1",
        "_ARGCOMPLETE_SHELL": shell,
        "COMP_LINE": line,
        "COMP_POINT": str(len(line)),
        "_ARGCOMPLETE_STDOUT_FILENAME": str(out),
    }
    run = subprocess.run([str(PEGBT)], env=env, cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    words = out.read_text().split("\013")
    if shell == "zsh":  # zsh gets "word:description" pairs
        words = [word.split(":", 1)[0] for word in words]
    return [word.strip() for word in words if word.strip()]


def test_commands_and_options(tmp_path: Path) -> None:
    assert set(complete("pegbt r", tmp_path)) == {"run", "report", "render"}
    assert set(complete("pegbt run --ce", tmp_path)) == {"--cell", "--cell-param"}
    assert "completion" in complete("pegbt ", tmp_path)


def test_tree_files_cells_and_skills(tmp_path: Path) -> None:
    assert complete("pegbt validate examples/first_", tmp_path) == ["examples/first_insertion.yaml"]
    assert "examples/parts/" in complete("pegbt show examples/p", tmp_path)
    assert set(complete("pegbt run --cell roun", tmp_path)) >= {"round_hole", "round_hole_soft"}
    assert complete("pegbt run --cell cl", tmp_path) == ["clock"]
    assert complete("pegbt cell show inclined", tmp_path) == ["inclined_lock"]
    assert complete("pegbt skills SpiralS", tmp_path) == ["SpiralSearch"]
    assert complete("pegbt skills SpiralS", tmp_path, shell="zsh") == ["SpiralSearch"]


def test_the_hook_for_each_shell(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["completion", "bash"]) == 0
    assert "complete " in capsys.readouterr().out
    assert main(["completion", "zsh"]) == 0
    assert capsys.readouterr().out.startswith("#compdef pegbt")


def test_without_argcomplete_one_line_says_how_to_get_it(monkeypatch, capsys) -> None:
    monkeypatch.setitem(sys.modules, "argcomplete", None)  # as if the extra were not installed
    assert main(["completion", "bash"]) == 2
    assert capsys.readouterr().err == "pegbt completion: needs argcomplete: pip install 'pegbt[completion]'\n"
