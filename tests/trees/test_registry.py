"""The skill registry is an object handed to the loader: registries do not share leaves, and a
third-party package's leaves arrive through the `pegbt.skills` entry point group."""

from __future__ import annotations

from importlib.metadata import EntryPoint

import pytest

from pegbt.core.diagnostics import InputError
from pegbt.skills import registry as registry_module
from pegbt.skills.registry import ENTRY_POINT_GROUP, SkillRegistry
from pegbt.trees.engine.clock import ClockCell
from pegbt.trees.engine.loader import load_tree
from pegbt.trees.engine.runner import run_episode
from pegbt.trees.engine.schema import tree_schema
from pegbt.trees.testing import assert_status

PLUGIN = '''
from py_trees.common import Status

from pegbt.skills.base import Skill
from pegbt.skills.registry import register


@register
class ThirdPartyLeaf(Skill):
    """A leaf from another distribution."""

    def update(self) -> Status:
        return Status.SUCCESS


class Unmarked(Skill):
    """Added by install(), not by @register."""

    def update(self) -> Status:
        return Status.SUCCESS


def install(registry):
    registry.add(Unmarked)
'''


def _schema_names(schema: dict) -> set[str]:
    return {v["properties"].get("skill", {}).get("const") for v in schema["$defs"]["node"]["oneOf"]}


def test_registries_are_independent(registry, tree_file) -> None:
    probe = registry.get("Probe")  # tests/conftest.py's test leaf
    assert probe is not None
    plain = SkillRegistry.default()
    assert "Probe" in registry and "Probe" not in plain and "Probe" not in SkillRegistry.default()
    assert plain.get("Wait") is registry.get("Wait")
    wider = registry.with_skills(type("Extra", (probe,), {}))
    assert "Extra" in wider and "Extra" not in registry  # with_skills leaves its source as it was
    path = tree_file("skill: Probe\nwith: {ticks: 0}")
    with pytest.raises(InputError, match="unknown skill 'Probe'"):
        load_tree(path, registry=plain)
    assert_status(run_episode(load_tree(path, registry=registry), ClockCell(), 0), "SUCCESS")
    assert "Probe" in _schema_names(tree_schema(registry)) and "Probe" not in _schema_names(tree_schema())
    with pytest.raises(ValueError, match="registered twice"):
        registry.add(type("Probe", (probe,), {}))


def test_a_third_party_module_named_by_an_entry_point_registers(tmp_path, monkeypatch, tree_file) -> None:
    (tmp_path / "pegbt_test_skills.py").write_text(PLUGIN)
    monkeypatch.syspath_prepend(str(tmp_path))
    entries = [
        EntryPoint("mine", "pegbt_test_skills", ENTRY_POINT_GROUP),  # a module: its @register'ed leaves
        EntryPoint("install", "pegbt_test_skills:install", ENTRY_POINT_GROUP),  # a function given the registry
        EntryPoint("broken", "pegbt_no_such_skills", ENTRY_POINT_GROUP),
    ]
    monkeypatch.setattr(registry_module, "entry_points", lambda group: entries if group == ENTRY_POINT_GROUP else [])
    with pytest.warns(
        UserWarning, match=r"skill plug-in broken \(pegbt_no_such_skills\) not loaded: ModuleNotFoundError"
    ):
        default = SkillRegistry.default()
    assert {"ThirdPartyLeaf", "Unmarked", "Wait"} <= set(default)
    tree = load_tree(tree_file("sequence:\n  - skill: ThirdPartyLeaf\n  - skill: Unmarked"), registry=default)
    assert_status(run_episode(tree, ClockCell(), 0), "SUCCESS")
    with pytest.raises(InputError, match=r"'ZigZagSearch' .*; not loaded: plug-in broken \(pegbt_no_such"):
        load_tree(tree_file("skill: ZigZagSearch", name="z"), registry=default)  # the error points back to it
    monkeypatch.undo()
    assert "ThirdPartyLeaf" not in SkillRegistry.default()  # nothing stayed behind in a global table


def test_a_leaf_needing_a_capability_that_does_not_exist_is_refused_at_registration() -> None:
    from pegbt.core.capability_names import Capability
    from pegbt.skills.base import Skill

    class NeedsAnArn(Skill):
        needs = frozenset({"arn"})

    with pytest.raises(ValueError, match=r"skill 'NeedsAnArn': no capability 'arn'; one of arm, wrist"):
        SkillRegistry().add(NeedsAnArn)
    assert Capability.ARM == "arm" and frozenset({Capability.ARM}) == frozenset({"arm"})  # members are their names
