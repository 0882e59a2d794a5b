"""`pegbt export --format btcpp`: the XML read back by py_trees 2.6's BehaviorTree XML reader
(py_trees.parsers.behaviour_tree_xml) and compared, node by node, with the TreeSpec it came from:
structure, names, parameters, and which leaves share a blackboard entry."""

from __future__ import annotations

import subprocess
import sys
import textwrap
import types
import xml.etree.ElementTree as ET
from collections.abc import Callable
from pathlib import Path
from typing import Any

import py_trees
import pytest
from py_trees.parsers.behaviour_tree_xml import parse_behaviour_tree_xml
from py_trees.ports import PortInformation, PortsMixin

from pegbt.core.units import DIMENSIONS, parse_quantity
from pegbt.skills.registry import SkillRegistry
from pegbt.trees.cli.main import main
from pegbt.trees.engine.loader import load_tree
from pegbt.trees.engine.spec import NodeSpec, TreeSpec
from pegbt.trees.interop.btcpp_export import BOOLEANS, SI_UNITS, export_btcpp, text, write_btcpp

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = sorted((ROOT / "trees").glob("*.yaml"))
REGISTRY = SkillRegistry.default()
NAMES = {cls: name for name, cls in REGISTRY.items()}
DECORATORS = {
    "Timeout": ("timeout", "msec"),
    "Delay": ("delay", "delay_msec"),
    "RetryUntilSuccessful": ("retry", "num_attempts"),
    "Repeat": ("repeat", "num_cycles"),
    "Inverter": ("invert", None),
    "ForceSuccess": ("force", None),
    "ForceFailure": ("force", None),
    "RunOnce": ("run_once", None),
    "KeepRunningUntilFailure": ("keep_running_until_failure", None),
}
CONTROLS = {
    "sequence": "Sequence",
    "fallback": "Fallback",
    "reactive_sequence": "ReactiveSequence",
    "reactive_fallback": "ReactiveFallback",
    "parallel": "Parallel",
    "if_then_else": "IfThenElse",
    "while_do_else": "WhileDoElse",
}


# -- py_trees stand-ins for every tag of the document ---------------------------------------------


def _init_leaf(self: Any, name: str, behaviour_class_name: str, **attributes: str) -> None:
    py_trees.behaviour.Behaviour.__init__(self, name)
    self.tag, self.attributes = behaviour_class_name, attributes


def _init_composite(self: Any, name: str, behaviour_class_name: str, children: list, **attributes: str) -> None:
    py_trees.composites.Sequence.__init__(self, name=name, memory=True, children=children)
    self.tag, self.attributes = behaviour_class_name, attributes


def _init_decorator(self: Any, name: str, behaviour_class_name: str, child: Any, **attributes: str) -> None:
    py_trees.decorators.Decorator.__init__(self, name=name, child=child)
    self.tag, self.attributes = behaviour_class_name, attributes


def _stand_in(tag: str, base: type, init: Callable[..., None], inputs: set[str], outputs: set[str]) -> type:
    """A PortsMixin class for `tag` that only records what the reader gives it."""
    port = PortInformation(data_type=object, required=False)
    body = {
        "INPUT_PORTS": dict.fromkeys(sorted(inputs), port),
        "OUTPUT_PORTS": dict.fromkeys(sorted(outputs - inputs), port),
        "__init__": init,
        "update": lambda self: py_trees.common.Status.SUCCESS,
    }
    return types.new_class(tag, (PortsMixin, base), {"register": False}, lambda ns: ns.update(body))


def _node_registry(document: ET.Element) -> dict[str, type]:
    """A stand-in per tag: the attributes holding `{key}` are its ports (they must be, for the
    reader), a tag with one child is a decorator, one with more a composite."""
    tags: dict[str, tuple[set[str], bool, bool]] = {}
    for tree in document.findall("BehaviorTree"):
        for element in tree.iter():
            if element.tag in ("BehaviorTree", "SubTree"):
                continue
            ports, decorator, composite = tags.get(element.tag, (set(), False, False))
            ports |= {k for k, v in element.attrib.items() if v.startswith("{")}
            tags[element.tag] = (ports, decorator or element.tag in DECORATORS, composite or len(element) > 1)
    registry = {}
    for tag, (ports, decorator, composite) in tags.items():
        if decorator:
            base, init = py_trees.decorators.Decorator, _init_decorator
        elif composite or tag in CONTROLS.values() or tag.startswith("Switch"):
            base, init = py_trees.composites.Sequence, _init_composite
        else:
            base, init = py_trees.behaviour.Behaviour, _init_leaf
        registry[tag] = _stand_in(tag, base, init, ports, ports)
    return registry


def _top_scope_keys(trees: dict[str, ET.Element], tree_id: str) -> set[str]:
    """The entries a <BehaviorTree> names in its own scope, through its shared subtrees too."""
    keys = set()
    for element in trees[tree_id].iter():
        keys |= {v[1:-1] for k, v in element.attrib.items() if v.startswith("{")}
        if element.tag == "SubTree" and element.get("_autoremap") == "true":
            keys |= _top_scope_keys(trees, element.get("ID", ""))
    return keys


def _read_back(path: Path) -> Any:
    """The document through py_trees' reader. Three normalisations, for what the reader does not
    do as BT.CPP does: BT.CPP scopes a subtree's blackboard by the SubTree's path, the reader by
    its name alone, so each SubTree is named by a unique number here; the reader has no
    `_autoremap`, so it is spelt out as BT.CPP means it (every entry the subtree names, under
    the same name outside); and BT.CPP's SetBlackboard names its entry in `output_key` (a name,
    not `{name}`), which becomes a port here."""
    tree = ET.parse(path)
    for element in tree.getroot().iter("SetBlackboard"):
        element.set("output_key", "{" + element.get("output_key", "") + "}")
    trees = {element.get("ID", ""): element for element in tree.getroot().findall("BehaviorTree")}
    for index, element in enumerate(tree.getroot().iter("SubTree")):
        element.set("name", f"subtree{index}")
        if element.attrib.pop("_autoremap", None) == "true":
            for key in sorted(_top_scope_keys(trees, element.get("ID", "")) - set(element.attrib)):
                element.set(key, "{" + key + "}")
    normalised = path.with_name("normalised.xml")
    tree.write(normalised)
    return parse_behaviour_tree_xml(str(normalised), node_registry=_node_registry(tree.getroot()))


# -- the TreeSpec against what was read back ------------------------------------------------------


def _key(node: Any, port: str) -> str:
    return node._get_blackboard_key(port)


class _Compare:
    """Walks a NodeSpec and the py_trees node read back together; collects, per leaf port, the
    entry pegbt's KeyMap names and the one the reader resolved."""

    def __init__(self) -> None:
        self.entries: list[tuple[str, str]] = []  # (pegbt's name, the reader's absolute key)

    def node(self, spec: NodeSpec, node: Any, parent_kind: str = "") -> None:
        modifiers = list(spec.modifiers)
        while modifiers:
            modifier = modifiers.pop()  # outermost first
            kind = modifier.kind
            if kind == "guard":
                assert node.tag == "WhileDoElse" and len(node.children) == 2  # no else: FAILURE
                self.node(modifier.value, node.children[0])
                node = node.children[1]
            elif kind in ("skip_if", "success_if", "failure_if"):
                attribute = {"skip_if": "_skipIf", "success_if": "_successIf", "failure_if": "_failureIf"}[kind]
                if NAMES[modifier.value.leaf] == "ScriptCondition":
                    assert node.attributes[attribute] == modifier.value.written["code"]
                    continue
                assert node.tag == "IfThenElse" and len(node.children) == 3
                self.node(modifier.value, node.children[0])
                outcome = node.children[1]
                assert outcome.tag == ("AlwaysFailure" if kind == "failure_if" else "AlwaysSuccess")
                assert (outcome.attributes.get("_skipIf") == "true") == (kind == "skip_if")
                node = node.children[2]
            else:
                expected = {"invert": "Inverter", "run_once": "RunOnce", "delay": "Delay", "timeout": "Timeout"}
                expected |= {"retry": "RetryUntilSuccessful", "repeat": "Repeat"}
                expected |= {"keep_running_until_failure": "KeepRunningUntilFailure"}
                expected |= {"force": "ForceSuccess" if modifier.value == "success" else "ForceFailure"}
                assert node.tag == expected[kind], (spec.path, kind, node.tag)
                port = DECORATORS[node.tag][1]
                if kind in ("timeout", "delay"):
                    assert int(node.attributes[port]) == round(modifier.value * 1000)
                elif port is not None:
                    assert int(node.attributes[port]) == modifier.value
                node = node.decorated
        self.core(spec, node)

    def core(self, spec: NodeSpec, node: Any) -> None:
        if spec.kind in ("skill", "condition"):
            self.leaf(spec, node)
            return
        if spec.kind == "switch":
            self.switch(spec, node, list(spec.cases), list(spec.children))
            return
        assert node.tag == CONTROLS[spec.kind], (spec.path, node.tag)
        if spec.include is None:  # an included root is named by its SubTree
            assert node.name.rsplit(".", 1)[-1] == spec.path.rsplit("/", 1)[-1]
        if spec.kind == "parallel":
            assert int(node.attributes["success_count"]) == spec.success_count
            assert int(node.attributes["failure_count"]) == spec.failure_count
        assert len(node.children) == len(spec.children), spec.path
        for child_spec, child in zip(spec.children, node.children, strict=True):
            self.node(child_spec, child)

    def switch(self, spec: NodeSpec, node: Any, cases: list[str], children: list[NodeSpec]) -> None:
        head = cases[:6]
        assert node.tag == f"Switch{max(len(head), 2)}"
        self.entries.append((spec.key_map.name(spec.switch_key), _key(node, "variable")))
        for index, case in enumerate(head, 1):
            assert node.attributes[f"case_{index}"] == BOOLEANS.get(case, case)
        for child_spec, child in zip(children[: len(head)], node.children, strict=False):
            self.node(child_spec, child)
        if len(head) == 1:  # a lone case is given twice, the second never taken
            assert node.attributes["case_2"] == node.attributes["case_1"] and node.children[1].tag == "AlwaysFailure"
        default = node.children[-1]
        if len(cases) > 6:
            self.switch(spec, default, cases[6:], children[6:])
        elif len(children) > len(cases):
            self.node(children[-1], default)
        else:
            assert default.tag == "AlwaysFailure"

    def leaf(self, spec: NodeSpec, node: Any) -> None:
        assert spec.leaf is not None
        leaf_id = NAMES[spec.leaf]
        if leaf_id == "SetBlackboard" and node.tag == "Script":  # a value a script writes as it is
            entry, value = node.attributes["code"].split(" := ", 1)
            written = spec.params["value"]
            assert value == (f"'{written}'" if isinstance(written, str) else text(written))
            # the key as its own tree names it: renamed by a remap inside the file, or by none
            assert entry in (spec.params["key"], spec.key_map.name(spec.params["key"]).rsplit("/", 1)[-1])
            return
        assert node.tag == leaf_id
        assert node.name.rsplit(".", 1)[-1] == spec.path.rsplit("/", 1)[-1]
        read, written = spec.leaf.keys_read(spec.params), spec.leaf.keys_written(spec.params)
        if leaf_id in ("Script", "ScriptCondition"):
            assert node.attributes["code"]
            return
        if leaf_id == "SetBlackboard":
            assert node.attributes["value"] == text(spec.params["value"])
            self.entries.append((spec.key_map.name(spec.params["key"]), _key(node, "output_key")))
            return
        for param, value in spec.params.items():
            if param in spec.written and value is not None:
                assert _value(node.attributes[param], value), (spec.path, param, node.attributes[param], value)
        for key in read | written:
            self.entries.append((spec.key_map.name(key), _key(node, key)))


def _value(attribute: str, value: Any) -> bool:
    """Whether an exported attribute reads back as the SI value (to 15 digits)."""
    if isinstance(value, bool) or not isinstance(value, int | float | list):
        return attribute == text(value)
    numbers = [float(x) for x in attribute.split(";")]
    expected = value if isinstance(value, list) else [value]
    return numbers == pytest.approx([float(x) for x in expected], rel=1e-14)


def round_trip(tree: TreeSpec, tmp_path: Path) -> ET.Element:
    """Export `tree`, read it back with py_trees and compare; returns the document."""
    xml_path, project_path = write_btcpp(tree, tmp_path / "out.xml", REGISTRY.items())
    document = ET.parse(xml_path).getroot()
    compare = _Compare()
    compare.node(tree.root, _read_back(xml_path))
    # the entries partition alike: two ports share a BT.CPP entry exactly when they share a pegbt one
    ours = {name: {key for n, key in compare.entries if n == name} for name, _ in compare.entries}
    theirs = {key: {n for n, k in compare.entries if k == key} for _, key in compare.entries}
    assert all(len(keys) == 1 for keys in ours.values()), ours
    assert all(len(names) == 1 for names in theirs.values()), theirs
    for name, keys in ours.items():  # the main tree's entries keep their names
        if "/" not in name:
            assert keys == {"/" + name}
    project = ET.parse(project_path).getroot()
    assert project.get("BTCPP_format") == "4" and project.find("include").get("path") == "out.xml"
    assert ET.tostring(project.find("TreeNodesModel")) == ET.tostring(document.find("TreeNodesModel"))
    _check_models(document)
    return document


def _check_models(document: ET.Element) -> None:
    """Every leaf of the document has its model, with every parameter as a typed port, its unit
    in the description, and every blackboard port its instances use."""
    models = {entry.get("ID"): entry for entry in document.find("TreeNodesModel")}
    for tree in document.findall("BehaviorTree"):
        for element in tree.iter():
            cls = REGISTRY.get(element.tag)
            if cls is None or element.tag in ("SetBlackboard", "Script", "ScriptCondition"):
                assert element.tag not in models
                continue
            model = models[element.tag]
            assert model.tag == ("Condition" if cls.kind == "condition" else "Action")
            ports = {port.get("name"): port for port in model}
            assert set(element.attrib) - {"name"} <= set(ports), element.tag
            for param, field in cls.params.items():
                port = ports[param]
                assert port.tag == "input_port" and port.get("type")
                if isinstance(field.dimension, str) and field.dimension != "dimensionless":
                    assert f"[{SI_UNITS[field.dimension]}]" in port.text


# -- tests ----------------------------------------------------------------------------------------


def test_si_units_are_the_si_units_of_their_dimensions() -> None:
    assert set(SI_UNITS) == set(DIMENSIONS)
    for dimension, unit in SI_UNITS.items():
        if unit:
            assert parse_quantity(f"1 {unit}", dimension) == 1.0


@pytest.mark.parametrize("file", SHIPPED, ids=lambda p: p.name)
def test_shipped_trees_round_trip(file: Path, tmp_path: Path) -> None:
    round_trip(load_tree(file, registry=REGISTRY), tmp_path)


def test_the_models_carry_units_types_and_defaults() -> None:
    document = export_btcpp(load_tree(ROOT / "trees/round_hole_insertion.yaml", registry=REGISTRY)).getroot()
    touch = document.find("TreeNodesModel/Action[@ID='Touch']")
    speed = touch.find("input_port[@name='speed']")
    default = REGISTRY.get("Touch").params["speed"].default
    assert speed.get("type") == "double" and float(speed.get("default")) == default and "[m/s]" in speed.text
    height = touch.find("output_port[@name='contact_height']")
    assert height.get("type") == "double" and "[m] in the perceived hole frame" in height.text
    read = document.find("TreeNodesModel/Action[@ID='SpiralSearch']/input_port[@name='contact_height']")
    assert read.get("type") == "double"  # the reader's port is typed by its own declaration, the same
    spiral = document.find(".//SpiralSearch")
    assert spiral.get("search_pitch") == "0.0006"  # "0.6 mm", in SI
    assert spiral.get("contact_height") == "{contact_height}"
    insert = document.find("TreeNodesModel/Action[@ID='Insert']/input_port[@name='stiffness']")
    assert insert.get("type") == "std::vector<double>" and "[N/m;N/m;N/m;N m/rad;N m/rad;N m/rad]" in insert.text


def _tree(tmp_path: Path, name: str, source: str) -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(source))
    return path


PART = """
    pegbt: 1
    name: part
    params: {pause: "1 s"}
    root:
      sequence:
        - skill: Wait
          with: {duration: "${pause}"}
        - skill: SetBlackboard
          with: {key: done, value: true}
"""


def test_an_include_with_other_params_is_another_behavior_tree(tmp_path: Path) -> None:
    _tree(tmp_path, "part.yaml", PART)
    main_file = _tree(
        tmp_path,
        "main.yaml",
        """
        pegbt: 1
        name: main
        root:
          sequence:
            - include: part.yaml
              with: {pause: "0.2 s"}
              remap: {done: first}
            - include: part.yaml
              with: {pause: "0.2 s"}
              name: same_again
            - include: part.yaml
              with: {pause: "0.3 s"}
              share_blackboard: true
    """,
    )
    document = round_trip(load_tree(main_file, registry=REGISTRY), tmp_path / "out")
    ids = [tree.get("ID") for tree in document.findall("BehaviorTree")]
    assert ids[0] == "main" and len(ids) == 3 and all(i.startswith("part_") and len(i) == 11 for i in ids[1:])
    first, again, shared = document.findall(".//SubTree")
    assert first.get("ID") == again.get("ID") != shared.get("ID")
    assert first.get("done") == "{first}" and "done" not in again.attrib
    assert shared.get("_autoremap") == "true"
    durations = {t.get("ID"): t.find(".//Wait").get("duration") for t in document.findall("BehaviorTree")[1:]}
    assert durations == {first.get("ID"): "0.2", shared.get("ID"): "0.3"}


def test_every_kind_and_modifier_round_trips(tmp_path: Path) -> None:
    _tree(tmp_path, "part.yaml", PART)
    main_file = _tree(
        tmp_path,
        "kinds.yaml",
        """
        pegbt: 1
        name: kinds
        blackboard: {mode: a, attempts: 0, travel: 0.0, distance: 0.0}
        root:
          sequence:
            - reactive_sequence:
                - condition: CheckBlackboard
                  with: {key: mode, equals: a}
                - skill: Wait
                  with: {duration: "10 ms"}
            - reactive_fallback:
                - skill: Fail
                - skill: Succeed
            - parallel: [{skill: Succeed}, {skill: Wait, with: {duration: "1 s"}}]
              success_count: 1
              failure_count: -1
            - if_then_else:
                - condition: ScriptCondition
                  with: {code: "attempts < 3"}
                - skill: Script
                  with: {code: "attempts += 1; travel += 0.5 mm"}
                - skill: Fail
            - while_do_else:
                - condition: ScriptCondition
                  with: {code: "attempts < 2"}
                - skill: Succeed
            - switch:
                key: mode
                cases: {a: {skill: Succeed}, b: {skill: Fail}}
                default: {skill: Fail}
            - switch:
                key: mode
                cases: {a: {skill: Succeed}}
            - switch:
                key: mode
                cases: {c1: {skill: Fail}, c2: {skill: Fail}, c3: {skill: Fail}, c4: {skill: Fail},
                        c5: {skill: Fail}, c6: {skill: Fail}, a: {skill: Succeed}}
            - skill: Wait
              with: {duration: "0.1 s"}
              timeout: "1 s"
              retry: -1
              repeat: 2
              keep_running_until_failure: true
              invert: true
              force: success
              delay: "250 ms"
              run_once: true
            - skill: Succeed
              guard: {condition: CheckBlackboard, with: {key: mode, equals: a}}
              skip_if: {condition: ScriptCondition, with: {code: "attempts > 9"}}
              success_if: {condition: CheckBlackboard, with: {key: mode, equals: z}}
              failure_if: {condition: CheckBlackboard, with: {key: mode, equals: y}}
            - skill: Succeed
              name: skipped_by_a_condition
              skip_if: {condition: CheckBlackboard, with: {key: mode, equals: x}}
              force: failure
            - include: part.yaml
              remap: {done: finished}
              timeout: "2 s"
            - sequence:  # remaps compose: a -> b here, b -> c at the root
                - skill: SetBlackboard
                  with: {key: a, value: 1}
              remap: {a: b}
          remap: {travel: distance, b: c}
    """,
    )
    document = round_trip(load_tree(main_file, registry=REGISTRY), tmp_path / "out")
    script = document.find(".//Script")
    # BT.CPP scripts know no units and no remap: SI numbers, the renamed entry
    assert script.get("code") == "attempts += 1; distance += 0.0005"
    assert document.find(".//Script[@code='c := 1']") is not None  # a number stays a number
    assert document.find(".//*[@_skipIf='attempts > 9']") is not None
    assert document.find(".//Switch2[@case_1='a'][@case_2='a']") is not None  # a lone case


def test_pegbt_export_writes_the_xml_and_the_project_without_torch(tmp_path: Path) -> None:
    out, tree = tmp_path / "lock.xml", str(ROOT / "trees/lock_insertion.yaml")
    code = (
        "import sys; from pegbt.trees.cli.main import main; "
        f"code = main(['export', {tree!r}, '--format', 'btcpp', '-o', {str(out)!r}]); "
        "assert 'torch' not in sys.modules; sys.exit(code)"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert result.returncode == 0, result.stderr
    assert f"wrote {out}" in result.stdout and out.with_suffix(".btproj").exists()
    assert ET.parse(out).getroot().get("main_tree_to_execute") == "lock_insertion"


def test_pegbt_export_refuses_a_directory(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["export", str(ROOT / "examples/logic.yaml"), "-o", str(tmp_path)]) == 2
    assert "-o: is a directory" in capsys.readouterr().err
