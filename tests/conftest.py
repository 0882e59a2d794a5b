"""Test-only leaves and the registry that holds them.

The leaves are not `@register`ed: no global table learns of them. A test that loads a tree using
them takes the `registry` fixture (a fresh `SkillRegistry.default()` with TEST_LEAVES added) and
passes it on: `load_tree(file, registry=registry)`, `main([...], registry=registry)`,
`run_batch(request, seeds, registry=registry)`, `pegbt_run(tree, registry=registry)`. A test
with leaves of its own extends it: `registry.with_skills(MyLeaf)`."""

from __future__ import annotations

import os
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")  # headless rendering; must precede the first mujoco import

import pytest
from py_trees.common import Status

from pegbt.core.fields import Field
from pegbt.skills.base import Skill
from pegbt.skills.registry import SkillRegistry

pytest_plugins = ["pytester"]  # tests of the pegbt plug-in run pytest on files of their own

TERMINATED: list[tuple[str, str]] = []  # (path, status) of every Probe.terminate call


class Probe(Skill):
    """Test leaf: RUNNING for `ticks` ticks, then `result`; records every terminate()."""

    params = {
        "ticks": Field(int, default=1_000_000, range=(0, 10**9)),
        "result": Field(str, default="SUCCESS", choices=("SUCCESS", "FAILURE")),
        "interrupt_at": Field(int, default=-1, doc="raise KeyboardInterrupt at this tick, as Ctrl-C would"),
    }

    def initialise(self) -> None:
        self.count = 0

    def update(self) -> Status:
        self.count += 1
        if self.count == self.args["interrupt_at"]:
            raise KeyboardInterrupt
        if self.count <= self.args["ticks"]:
            return Status.RUNNING
        return Status.SUCCESS if self.args["result"] == "SUCCESS" else self.fail("probe told to fail")

    def terminate(self, new_status: Status) -> None:
        TERMINATED.append((self.path, new_status.name))
        super().terminate(new_status)


TEST_LEAVES: tuple[type[Skill], ...] = (Probe,)


@pytest.fixture
def registry() -> SkillRegistry:
    """This project's leaves and the test leaves, in a registry of this test's own."""
    return SkillRegistry.default().with_skills(*TEST_LEAVES)


@pytest.fixture
def terminated() -> list[tuple[str, str]]:
    TERMINATED.clear()
    return TERMINATED


@pytest.fixture
def tree_file(tmp_path: Path):
    """Write a tree file from its `root:` YAML (and optional extra header lines)."""

    def write(root: str, header: str = "", name: str = "t") -> str:
        path = tmp_path / f"{name}.yaml"
        indented = "\n".join("  " + line for line in root.strip("\n").splitlines())
        path.write_text(f"pegbt: 1\nname: {name}\n{header}root:\n{indented}\n")
        return str(path)

    return write
