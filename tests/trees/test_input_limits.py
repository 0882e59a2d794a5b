"""Hostile or broken input, through `pegbt` as a user runs it: every case is one
`file:line:col: message` line and exit code 2, in bounded time and memory, never a traceback."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path
from typing import Any, ClassVar

import pytest

from pegbt.core.fields import Field
from pegbt.skills import registry as registry_module
from pegbt.skills.base import Skill
from pegbt.skills.registry import SkillRegistry
from pegbt.trees.cli.main import main
from pegbt.trees.engine import loader as loader_module

ROOT = Path(__file__).resolve().parents[2]
HEADER = "pegbt: 1\nname: t\n"


def _refused(capsys: pytest.CaptureFixture[str], args: list[str], in_process: bool = False) -> str:
    """The one diagnostic line of a command that must fail with exit code 2, run as a user runs
    it: `pegbt` in a process of its own (`in_process` for a test that patches a limit)."""
    if in_process:
        assert main(args) == 2
        err = capsys.readouterr().err
    else:
        done = subprocess.run(
            [sys.executable, "-m", "pegbt.trees.cli.main", *args], cwd=ROOT, capture_output=True, text=True, timeout=60
        )
        assert done.returncode == 2, done.stderr
        err = done.stderr
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    return lines[0]


def _tree(tmp_path: Path, text: str, name: str = "tree.yaml") -> str:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return str(path)


def _nested(levels: int) -> str:
    """A tree of `levels` nested sequences around one leaf, in block style: level i on line i + 4."""
    lines = ["root:"] + [f"{'  ' * i}  - sequence:" if i else "  sequence:" for i in range(levels)]
    lines.append(f"{'  ' * levels}  - skill: Succeed")
    return HEADER + "\n".join(lines) + "\n"


# 1 -----------------------------------------------------------------------------------------


def test_nested_aliases_are_refused_at_the_alias(tmp_path, capsys) -> None:
    laughs = ["blackboard:", '  a: &a ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    for level, name in enumerate("bcdefghi"):
        prev = "abcdefghi"[level]
        laughs.append(f"  {name}: &{name} [{', '.join([f'*{prev}'] * 10)}]")
    text = HEADER + "\n".join(laughs) + "\nroot: {skill: Succeed}\n"
    line = _refused(capsys, ["validate", _tree(tmp_path, text)])  # expanded, it would be 1e9 values
    assert line.endswith("tree.yaml:8:38: YAML limit: alias expands past 100,000 values")


def test_an_alias_inside_its_own_anchor_is_refused(tmp_path, capsys) -> None:
    line = _refused(
        capsys, ["validate", _tree(tmp_path, HEADER + "blackboard: {a: &x [1, *x]}\nroot: {skill: Succeed}\n")]
    )
    assert line.endswith("tree.yaml:3:24: YAML limit: alias '*x' is used inside its own anchor")


def test_a_few_aliases_still_work(tmp_path, capsys) -> None:
    text = HEADER + "params: {p: &p '1 s'}\nroot:\n  sequence:\n    - {skill: Wait, with: {duration: *p}}\n"
    assert main(["validate", _tree(tmp_path, text)]) == 0


# 2 -----------------------------------------------------------------------------------------


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
def test_a_fifo_as_tree_is_refused_without_blocking(tmp_path) -> None:
    fifo = tmp_path / "tree.yaml"
    os.mkfifo(fifo)
    done = subprocess.run(
        [sys.executable, "-m", "pegbt.trees.cli.main", "validate", str(fifo)],
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert done.stderr.strip() == f"{fifo}:1:1: not a regular file (a FIFO)"


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
def test_a_fifo_as_include_or_cell_is_refused(tmp_path, capsys) -> None:
    os.mkfifo(tmp_path / "part.yaml")
    tree = _tree(tmp_path, HEADER + "root:\n  sequence:\n    - include: part.yaml\n")
    line = _refused(capsys, ["validate", tree])
    assert line == f"{tree}:5:16: include {tmp_path / 'part.yaml'}: not a regular file (a FIFO)"
    os.mkfifo(tmp_path / "cell.yaml")
    line = _refused(capsys, ["cell", "validate", str(tmp_path / "cell.yaml")])
    assert line == f"{tmp_path / 'cell.yaml'}:1:1: not a regular file (a FIFO)"


def test_a_directory_as_tree_is_refused(tmp_path, capsys) -> None:
    (tmp_path / "dir.yaml").mkdir()
    assert _refused(capsys, ["validate", str(tmp_path / "dir.yaml")]).endswith(
        "dir.yaml:1:1: not a regular file (a directory)"
    )


# 3 -----------------------------------------------------------------------------------------


def test_nodes_deeper_than_the_limit_are_refused_at_the_node_past_it(tmp_path, capsys) -> None:
    line = _refused(capsys, ["validate", _tree(tmp_path, _nested(70))])
    assert line.endswith("tree.yaml:68:133: nodes nested deeper than 64 levels")


def test_yaml_nested_300_deep_is_refused_not_a_recursion_error(tmp_path, capsys) -> None:
    line = _refused(capsys, ["validate", _tree(tmp_path, _nested(300))])
    assert "YAML limit: nested deeper than 200 levels" in line


def test_64_levels_are_fine(tmp_path, capsys) -> None:
    assert main(["validate", _tree(tmp_path, _nested(63))]) == 0


# 4 -----------------------------------------------------------------------------------------


@pytest.mark.parametrize("character", ["\x00", "\x07", "\x1b"])
def test_control_characters_are_a_diagnostic_at_their_position(tmp_path, capsys, character) -> None:
    text = HEADER + f'doc: "a{character}b"\nroot: {{skill: Succeed}}\n'
    line = _refused(capsys, ["validate", _tree(tmp_path, text)])
    assert line.endswith(f"tree.yaml:3:8: YAML: special characters are not allowed (character #x{ord(character):04x})")


# 5 -----------------------------------------------------------------------------------------


def test_a_huge_file_is_refused_before_it_is_read(tmp_path, capsys, monkeypatch) -> None:
    keys = "".join(f"  k{i}: {i}\n" for i in range(350_000))
    path = _tree(tmp_path, HEADER + "blackboard:\n" + keys + "root: {skill: Succeed}\n")
    assert os.path.getsize(path) > 6_000_000
    line = _refused(capsys, ["validate", path])
    assert line == f"{path}:1:1: file is {os.path.getsize(path):,} bytes, more than the limit of 1,000,000"
    # refused from its size alone: the file is never opened
    real_open = os.open

    def guarded_open(file: str | os.PathLike[str], *args: Any, **kwargs: Any) -> int:
        assert os.fspath(file) != path, "the huge file was opened"
        return real_open(file, *args, **kwargs)

    monkeypatch.setattr(os, "open", guarded_open)
    assert _refused(capsys, ["validate", path], in_process=True) == line


def test_nested_aliases_in_a_param_override_are_refused(capsys) -> None:
    laughs = (
        "["
        + ", ".join(f"&{c} [{', '.join([f'*{p}'] * 10)}]" for p, c in zip("abcdefgh", "bcdefghi", strict=True))
        + "]"
    )
    value = "[&a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1], " + laughs[1:]
    line = _refused(capsys, ["validate", str(ROOT / "examples/logic.yaml"), "--param", f"pause={value}"])
    assert line.startswith("--param pause=") and line.endswith("YAML limit: alias expands past 100,000 values")


def test_too_many_blackboard_keys(tmp_path, capsys) -> None:
    keys = "".join(f"  k{i}: {i}\n" for i in range(1001))
    line = _refused(capsys, ["validate", _tree(tmp_path, HEADER + "blackboard:\n" + keys + "root: {skill: Succeed}\n")])
    assert line.endswith("tree.yaml:4:3: more than 1,000 blackboard keys (1,001)")


def test_too_many_nodes(tmp_path, capsys) -> None:
    children = "    - skill: Succeed\n" * 10_000
    line = _refused(capsys, ["validate", _tree(tmp_path, HEADER + "root:\n  sequence:\n" + children)])
    assert line.endswith("tree.yaml:10004:7: the tree has more than 10,000 nodes")


def test_many_includes_of_one_file_add_up_to_a_limit(tmp_path, capsys, monkeypatch) -> None:
    monkeypatch.setattr(loader_module, "MAX_TREE_BYTES", 1000)
    (tmp_path / "part.yaml").write_text("pegbt: 1\nname: part\ndoc: " + "x" * 300 + "\nroot: {skill: Succeed}\n")
    tree = _tree(tmp_path, HEADER + "root:\n  sequence:\n" + "    - include: part.yaml\n" * 5)
    line = _refused(capsys, ["validate", tree], in_process=True)  # the limit is patched low
    assert line == f"{tree}:7:16: the includes of this tree read more than 1,000 bytes"


# 6-8 ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("version", ["true", "1.0"])
def test_the_version_is_the_integer_1(tmp_path, capsys, version) -> None:
    line = _refused(capsys, ["validate", _tree(tmp_path, f"pegbt: {version}\nname: t\nroot: {{skill: Succeed}}\n")])
    shown = "True" if version == "true" else "1.0"
    assert line.endswith(f"tree.yaml:1:8: unsupported format version {shown} (this pegbt reads 1)")


@pytest.mark.parametrize(
    ("node", "message"),
    [
        ("{skill: Wait, with: {duration: .inf}}", "5:36: numbers must be finite, got .inf"),
        ("{skill: Wait, with: {duration: 1}, timeout: .nan}", "5:49: numbers must be finite, got .nan"),
        ("{skill: Wait, with: {duration: '1e999 s'}}", "5:36: Wait: duration: expected a finite number, got '1e999 s'"),
        ("{skill: Wait, with: {duration: 1}, timeout: '1e999 s'}", "5:49: timeout: expected a finite number"),
    ],
)
def test_numbers_are_finite(tmp_path, capsys, node, message) -> None:
    line = _refused(capsys, ["validate", _tree(tmp_path, HEADER + "root:\n  sequence:\n  - " + node + "\n")])
    assert f"tree.yaml:{message}" in line


def test_a_finite_param_override_is_checked_too(capsys) -> None:
    """Refused once, at the option, before any leaf reads it."""
    line = _refused(capsys, ["validate", str(ROOT / "examples/logic.yaml"), "--param", "pause=.inf"])
    assert line == "--param pause=.inf: numbers must be finite, got .inf"


def test_unknown_tags_are_refused_at_their_line(tmp_path, capsys) -> None:
    line = _refused(
        capsys, ["validate", _tree(tmp_path, HEADER + "root:\n  skill: Wait\n  with: !foo {duration: 1}\n")]
    )
    assert line.endswith("tree.yaml:5:9: unknown YAML tag '!foo'")


# 9 -----------------------------------------------------------------------------------------


class BadDefault(Skill):
    """A plug-in whose default lies outside its own range."""

    kind = "skill"
    params: ClassVar[dict[str, Field]] = {"gain": Field(float, default=5.0, range=(0.0, 1.0))}


def test_a_default_outside_its_own_range_is_refused() -> None:
    with pytest.raises(ValueError, match=r"skill 'BadDefault': parameter 'gain': default 5\.0: 5 is out of range"):
        SkillRegistry().add(BadDefault)


def test_a_plugin_with_a_bad_default_only_warns(monkeypatch) -> None:
    class Entry:
        name, attr, value = "bad", "install", "bad_plugin:install"

        def load(self):
            return lambda registry: registry.add(BadDefault)

    monkeypatch.setattr(registry_module, "entry_points", lambda group: [Entry()])
    with pytest.warns(
        UserWarning, match=r"plug-in .* \(bad_plugin:install\) not loaded: ValueError: skill 'BadDefault'"
    ):
        registry = SkillRegistry.default()
    assert "BadDefault" not in registry and "Wait" in registry


# 10-11 -------------------------------------------------------------------------------------


def test_a_negative_seed_is_refused(capsys) -> None:
    with pytest.raises(SystemExit) as exited:
        main(["run", str(ROOT / "examples/logic.yaml"), "--seed", "-1", "--quiet"])
    assert exited.value.code == 2
    err = capsys.readouterr().err
    assert err.strip() == "pegbt run: error: argument --seed: a seed is at least 0, got -1"


def test_a_name_with_a_path_mark_is_refused(tmp_path, capsys) -> None:
    text = (
        HEADER
        + "root:\n  sequence:\n    - skill: Succeed\n    - skill: Succeed\n    - {skill: Fail, name: 'Succeed#2'}\n"
    )
    line = _refused(capsys, ["validate", _tree(tmp_path, text)])
    assert line.endswith("tree.yaml:7:27: 'name' must be a non-empty string without '/', '#' or '@', got 'Succeed#2'")


# 12 ----------------------------------------------------------------------------------------


@pytest.mark.parametrize("target", ["/etc/passwd", "../../../../../../etc/passwd", "../outside.yaml"])
def test_includes_outside_the_allowed_folders_are_refused(tmp_path, capsys, target) -> None:
    (tmp_path / "outside.yaml").write_text(HEADER + "root: {skill: Succeed}\nsecret: 42\n")
    (tmp_path / "tree").mkdir()
    tree = _tree(tmp_path / "tree", HEADER + f"root:\n  include: '{target}'\n")
    line = _refused(capsys, ["validate", tree])
    assert line.endswith(
        f"tree.yaml:4:12: include '{target}' is outside the folders a tree may include from "
        "(its own folder, pegbt: shipped trees, --include-path)"
    )


def test_a_symlink_out_of_the_folder_is_refused(tmp_path, capsys) -> None:
    (tmp_path / "outside.yaml").write_text(HEADER + "root: {skill: Succeed}\n")
    (tmp_path / "tree").mkdir()
    (tmp_path / "tree" / "link.yaml").symlink_to(tmp_path / "outside.yaml")
    line = _refused(capsys, ["validate", _tree(tmp_path / "tree", HEADER + "root: {include: link.yaml}\n")])
    assert "include 'link.yaml' is outside the folders" in line


def test_shipped_trees_and_include_path_folders_may_be_included(tmp_path, capsys) -> None:
    shipped = _tree(tmp_path, HEADER + "root: {include: 'pegbt:exceptions/verification.yaml'}\n", "shipped.yaml")
    assert main(["validate", shipped]) == 0
    (tmp_path / "lib").mkdir()
    (tmp_path / "lib" / "part.yaml").write_text("pegbt: 1\nname: part\nroot: {skill: Succeed}\n")
    (tmp_path / "tree").mkdir()
    tree = _tree(tmp_path / "tree", HEADER + "root:\n  sequence:\n    - include: part.yaml\n")
    assert "include file not found" in _refused(capsys, ["validate", tree])
    lib = str(tmp_path / "lib")
    assert main(["validate", tree, "--include-path", lib]) == 0
    assert main(["show", tree, "--include-path", lib]) == 0
    assert main(["run", tree, "--include-path", lib, "--quiet"]) == 0
