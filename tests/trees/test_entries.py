"""Blackboard entries carry their meaning (core.entries.Entry): the loader refuses a reader whose
declaration disagrees with a writer's, at the reading leaf, and a leaf cannot write a value of
another type than it declared."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from py_trees.common import Status

from pegbt.core.diagnostics import InputError
from pegbt.core.entries import Entry
from pegbt.core.fields import Field
from pegbt.skills.base import Skill
from pegbt.skills.entries import CONTACT_HEIGHT
from pegbt.skills.registry import SkillRegistry, register
from pegbt.trees.engine.clock import ClockCell
from pegbt.trees.engine.loader import load_tree
from pegbt.trees.engine.runner import run_episode
from pegbt.trees.testing import assert_status

ROUND_HOLE = Path(__file__).parents[2] / "trees" / "round_hole_insertion.yaml"


# README, "Writing a skill": the example as it stands there
@register
class PushDown(Skill):
    """Move along -z of the tcp until the wrist feels `contact_force`."""

    params = {
        "contact_force": Field(float, "force", default=5.0, range=(0.0, 50.0), doc="force that means contact"),
        "speed": Field(float, "velocity", default=0.005, range=(1e-4, 0.1), doc="approach speed"),
    }
    # the tcp's z in world: not Touch's `contact_height` (pegbt.skills.entries, the perceived
    # hole frame), so `pegbt validate` refuses a tree whose SpiralSearch would read this one
    writes = (Entry("contact_height", float, "length", frame="world"),)
    needs = frozenset({"arm", "wrist"})
    paper = "mine, after 004 C2"

    def update(self) -> Status:
        if self.wrist.wrench()[2] >= self.args["contact_force"]:  # the surface pushes the tip up: +z of tcp
            self.write("contact_height", float(self.arm.tcp_pose().position[2]))
            return Status.SUCCESS  # stopping holds the arm: no zero command needed
        self.arm.command_twist(np.array([0, 0, -self.args["speed"], 0, 0, 0]), frame="tcp")
        return Status.RUNNING


class WritesText(Skill):
    """Test leaf: writes a string where it declared the contact height."""

    writes = (CONTACT_HEIGHT,)

    def update(self) -> Status:
        self.write(CONTACT_HEIGHT.name, "high")
        return Status.SUCCESS


def _round_hole_with(tmp_path: Path, touch: str) -> str:
    """The demo tree with its `Touch` node replaced by `touch` (YAML of one sequence item)."""
    text = ROUND_HOLE.read_text()
    start = text.index("    - skill: Touch")
    end = text.index("    - skill: SpiralSearch")
    text = text[:start] + touch + text[end:]
    text = text.replace("cell: ../sim/cells/", f"cell: {ROUND_HOLE.parents[1] / 'sim' / 'cells'}/")
    path = tmp_path / "pushed.yaml"
    path.write_text(text)
    return str(path)


def test_pushdown_in_place_of_touch_is_refused_at_the_reading_leaf(tmp_path: Path) -> None:
    path = _round_hole_with(tmp_path, "    - skill: PushDown\n")
    with pytest.raises(InputError) as refused:
        load_tree(path, registry=SkillRegistry.default().with_skills(PushDown))
    lines = str(refused.value).splitlines()
    line = next(n for n, text in enumerate(Path(path).read_text().splitlines(), 1) if "SpiralSearch" in text)
    assert lines == [
        f"{path}:{line}:7: SpiralSearch reads 'contact_height' as float, length, in the perceived hole "
        f"frame, but PushDown ({path}:{line - 1}) writes it as float, length, in the world frame"
    ]


def test_the_shipped_tree_and_a_remapped_pushdown_validate(tmp_path: Path) -> None:
    registry = SkillRegistry.default().with_skills(PushDown)
    load_tree(ROUND_HOLE, registry=registry)
    # the world z under a name of its own: nothing reads it as the hole frame's
    remapped = "    - skill: PushDown\n      remap: {contact_height: world_contact_z}\n    - skill: Touch\n"
    load_tree(_round_hole_with(tmp_path, remapped), registry=registry)


def test_a_set_blackboard_string_is_refused_where_a_height_is_read(tmp_path: Path) -> None:
    path = _round_hole_with(tmp_path, "    - skill: SetBlackboard\n      with: {key: contact_height, value: high}\n")
    with pytest.raises(InputError, match=r"SpiralSearch reads 'contact_height' as float, .* writes it as str$"):
        load_tree(path)


def test_a_value_of_another_type_than_declared_fails_the_episode(tree_file) -> None:
    tree = load_tree(tree_file("skill: WritesText"), registry=SkillRegistry.default().with_skills(WritesText))
    result = run_episode(tree, ClockCell(), 0)
    assert_status(result, "FAILURE")
    assert result.reason.endswith(
        "MistypedEntry: WritesText writes 'contact_height' as str, declared float, length, in the perceived hole frame"
    )


def test_every_shipped_leaf_says_what_its_entries_hold() -> None:
    for name, cls in SkillRegistry.default().items():
        for item in (*cls.reads, *cls.writes):
            assert isinstance(item, Entry) and item.type is not object, f"{name} declares '{item}' bare"


@pytest.mark.parametrize(
    ("writer", "reader", "conflict"),
    [
        (Entry("x", int, "dimensionless"), Entry("x", float, "dimensionless"), False),  # a count is a number
        (Entry("x", bool), Entry("x", int), True),  # a flag is not
        (Entry("x"), Entry("x", float, "length", "world"), False),  # a script's entry: undeclared
        (Entry("x", float, "length"), Entry("x", float, "angle"), True),
        (Entry("x", float, "length", "world"), Entry("x", float, "length"), False),
        (Entry("x", np.ndarray, "length", "world"), Entry("x", np.ndarray, "length", "tcp"), True),
    ],
)
def test_only_what_both_declare_is_compared(writer: Entry, reader: Entry, conflict: bool) -> None:
    assert reader.conflict(writer) is conflict and writer.conflict(reader) is conflict


def test_an_unknown_dimension_is_refused_where_the_entry_is_declared() -> None:
    with pytest.raises(ValueError, match="entry 'x': unknown dimension 'lenght'"):
        Entry("x", float, "lenght")


def test_a_leaf_overriding_the_key_names_alone_is_refused_where_it_is_defined() -> None:
    with pytest.raises(TypeError, match="Sneaky overrides `keys_read`: override `entries_read`"):

        class Sneaky(Skill):
            @classmethod
            def keys_read(cls, params: object) -> set[str]:  # type: ignore[override]
                return {"contact_height"}
