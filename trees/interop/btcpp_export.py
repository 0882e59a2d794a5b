"""A validated tree as BehaviorTree.CPP 4 XML, with a Groot2 project beside it (`pegbt export`).

One `<BehaviorTree>` per tree file: the main tree, then one per included file. An include of the
same file whose resolved content differs (other `with:` params, hence other leaf values) is a
different tree: when a file yields more than one, each gets the file's stem plus the first six
hex digits of a hash of its content (`stages_3fa2c1`), so an ID always names one content. Every
include is a `<SubTree>`: `remap` becomes BT.CPP port remapping (`key_in_subtree="{key_in_parent}"`)
and `share_blackboard: true` becomes `_autoremap="true"`.

pegbt `remap:` on a composite has no BT.CPP counterpart: it is applied to the leaves' ports, so
each leaf names the entry of its own tree's blackboard directly. Leaf parameters are attributes
holding SI numbers (a bare number is SI in pegbt too, so the values read back into a tree file
unchanged, and BT.CPP's `convertFromString<double>` reads them); the unit is in the port's
description in `<TreeNodesModel>`. Vectors are `;`-separated, as BT.CPP parses
`std::vector<double>`. See docs/guide/export.md for the node mapping and every approximation.
Each choice here was checked in BehaviorTree.CPP 4.10 itself: the reference runner in tools/btcpp
ticks the exports of a corpus of trees, and the goldens it made hold this module to what BT.CPP
does (docs/guide/btcpp.md).
"""

from __future__ import annotations

import hashlib
import json
import math
import re
import xml.etree.ElementTree as ET
from collections import Counter
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np

from pegbt.core.diagnostics import Diagnostic, InputError
from pegbt.core.entries import Entry
from pegbt.core.fields import Field
from pegbt.core.files import write_with
from pegbt.core.script import Assign, Binary, Compare, Conditional, Literal, Name, Statement, Unary, tokenize
from pegbt.skills.base import Skill
from pegbt.trees.engine.spec import CONDITION_MODIFIERS, FOREVER, Modifier, NodeSpec, TreeSpec

FORMAT = "4"
_CONTROLS = {
    "sequence": "Sequence",  # BT.CPP's Sequence resumes a RUNNING child, as pegbt's (memory) does
    "fallback": "Fallback",
    "reactive_sequence": "ReactiveSequence",
    "reactive_fallback": "ReactiveFallback",
    "parallel": "Parallel",
    "if_then_else": "IfThenElse",
    "while_do_else": "WhileDoElse",
}
_FLAGS = {  # modifiers that are a decorator without ports
    "keep_running_until_failure": "KeepRunningUntilFailure",
    "invert": "Inverter",
    "run_once": "RunOnce",
}
_PRECONDITIONS = {"skip_if": "_skipIf", "success_if": "_successIf", "failure_if": "_failureIf"}
SCRIPT_LEAVES = ("Script", "ScriptCondition")  # pegbt's take `code` as BT.CPP's own nodes of these names do
MAX_SWITCH_CASES = 6  # BT.CPP registers Switch2 ... Switch6
# The node IDs BT.CPP's factory registers: a <BehaviorTree> ID must be none of them
BTCPP_NODES = frozenset(
    {
        *_CONTROLS.values(),
        *_FLAGS.values(),
        *(f"Switch{n}" for n in range(2, MAX_SWITCH_CASES + 1)),
        *("AsyncFallback", "AsyncSequence", "SequenceWithMemory", "SequenceStar", "ParallelAll", "TryCatch"),
        *("RetryUntilSuccessful", "Repeat", "Timeout", "Delay", "ForceSuccess", "ForceFailure"),
        *("AlwaysSuccess", "AlwaysFailure", "Script", "ScriptCondition", "SetBlackboard", "Sleep"),
        *("UnsetBlackboard", "SubTree", "Precondition", "LoopInt", "LoopBool", "LoopDouble", "LoopString"),
        *("WasEntryUpdated", "SkipUnlessUpdated", "WaitValueUpdate"),
    }
)
# What BT.CPP refuses in a model or port name (basic_types.cpp, findForbiddenChar)
_FORBIDDEN = re.compile(r"[\s<>&\"'/\\:*?|.]")
_RESERVED_PORTS = frozenset({"name", "ID", "_autoremap", *_PRECONDITIONS.values(), "_while", "_onSuccess"})
SI_UNITS = {  # the unit of a dimension's SI value, as the port descriptions state it
    "dimensionless": "",
    "length": "m",
    "mass": "kg",
    "time": "s",
    "angle": "rad",
    "force": "N",
    "torque": "N m",
    "velocity": "m/s",
    "acceleration": "m/s^2",
    "angular_velocity": "rad/s",
    "frequency": "Hz",
    "stiffness": "N/m",
    "damping": "N s/m",
    "rotational_stiffness": "N m/rad",
    "rotational_damping": "N m s/rad",
    "inertia": "kg m^2",
}
# the BT.CPP port type of a parameter's or a blackboard entry's Python type (others: any)
_TYPES = {
    float: "double",
    int: "int",
    bool: "bool",
    str: "std::string",
    list: "std::vector<double>",
    np.ndarray: "std::vector<double>",
}
_PLAIN_NUMBER = re.compile(r"[0-9.]+(?:[eE][-+]?[0-9]+)?")  # a script's number written without a unit
ANY_TYPE = "BT::AnyTypeAllowed"  # what BT.CPP writes for a port declared without a type
# The type of a blackboard entry's port. BT.CPP creates each entry a port names when the tree
# loads, with the port's type: an AnyTypeAllowed entry makes its SetBlackboard write an empty
# value and a script read "not initialized" (BT.CPP 4.10, checked by tools/btcpp); std::string
# takes what SetBlackboard, Script and a host program write, and converts for typed reads.
ENTRY_TYPE = "std::string"
# BT.CPP's booleans are numbers (a script's `true` is 1): a switch case or a stored boolean so
BOOLEANS = {"true": "1", "false": "0"}

# What BT.CPP 4.10 does otherwise than pegbt and the export cannot translate: a comment at the
# top of the export lists each one the tree meets, with the nodes (docs/guide/btcpp.md)
NOTES = {
    "forever": "retry: -1 / repeat: -1 of a child that finishes in its first tick: BT.CPP starts "
    "every cycle within one tick, pegbt one cycle per tick",
    "script": "Script / ScriptCondition: a run-time error (a type error, a key not set) throws out of "
    "BT.CPP's tick where pegbt's leaf fails, and a BT.CPP entry keeps the type of its first value",
    "text": "SetBlackboard of a list, a mapping or a string holding a quote: BT.CPP stores it as text",
    "clock": "timeout / delay: BT.CPP's Timeout and Delay run on wall-clock timers, which race the "
    "tick of a fixed-rate loop; pegbt's deadline falls on the first tick at or after it",
    "switch": "switch cases true / false are written 1 / 0, as BT.CPP's scripts store booleans, so "
    "a text value 'true' does not match them",
    "blackboard": "the initial blackboard values are not exported: BT.CPP's host program sets them",
}

Chain = tuple[dict[str, str], ...]  # the `remap`s from a tree file's root down to a node


def text(value: Any) -> str:
    """A parameter value as a BT.CPP attribute: SI numbers, `true`/`false`, vectors `;`-separated;
    a mapping or a list of other things as JSON behind BT.CPP's `json:` prefix."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        # 15 digits drop the noise of the unit conversion ("26 mm" is 0.026, not 0.026000000000000002)
        return repr(float(f"{value:.15g}"))
    if isinstance(value, int | str):
        return str(value)
    if isinstance(value, list) and all(isinstance(v, int | float) and not isinstance(v, bool) for v in value):
        return ";".join(text(float(v)) for v in value)
    return "json:" + json.dumps(value)


def msec(seconds: float) -> str:
    """BT.CPP's Timeout and Delay take whole milliseconds: pegbt's seconds, rounded."""
    return str(round(seconds * 1000.0))


def model_name(name: str) -> str:
    """`name` as a BT.CPP model name (a <BehaviorTree> ID): forbidden characters become `_`."""
    cleaned = _FORBIDDEN.sub("_", name) or "tree"
    return f"{cleaned}_tree" if cleaned in ("Root", "root") else cleaned


def _local(key: str, chain: Chain) -> str:
    """The name of a leaf's declared `key` on its own tree's blackboard: a node's own remap first,
    its ancestors' after it (as the loader composes them), up to the root of its tree file."""
    for remap in reversed(chain):
        key = remap.get(key, key)
    return key


def _script(spec: NodeSpec, chain: Chain) -> str:
    """A Script's or ScriptCondition's code for BT.CPP, whose scripts know no units and no
    remap: each quantity written with a unit becomes its SI number, each remapped key its name.
    BT.CPP 4.10 evaluates both sides of `&&` and `||`: code that has them is written out again
    with each as a conditional, which evaluates only the side it takes, as pegbt's do."""
    program = spec.params["code"]
    renamed = {k: _local(k, chain) for k in (*program.reads, *program.writes)}
    if any(_short_circuits(statement) for statement in program.statements):
        return "; ".join(_statement(statement, renamed) for statement in program.statements)
    source, pieces, end = program.source, [], 0
    for token in tokenize(source):
        if token.kind == "number" and not _PLAIN_NUMBER.fullmatch(token.text):
            replacement = text(float(token.value))
        elif token.kind == "name" and renamed.get(token.text, token.text) != token.text:
            replacement = renamed[token.text]
        else:
            continue
        pieces += [source[end : token.start], replacement]
        end = token.end
    return "".join([*pieces, source[end:]])


def _short_circuits(node: Statement) -> bool:
    match node:
        case Binary(op=op, left=left, right=right):
            return op in ("&&", "||") or _short_circuits(left) or _short_circuits(right)
        case Unary(operand=operand):
            return _short_circuits(operand)
        case Compare(operands=operands):
            return any(_short_circuits(o) for o in operands)
        case Conditional(test=test, then=then, otherwise=otherwise):
            return any(_short_circuits(n) for n in (test, then, otherwise))
        case Assign(value=value):
            return _short_circuits(value)
    return False


def _statement(node: Statement, renamed: dict[str, str]) -> str:
    """`node` in BT.CPP's script syntax, every operation in parentheses."""
    match node:
        case Assign(key=key, op=op, value=value):
            return f"{renamed.get(key, key)} {op} {_statement(value, renamed)}"
        case Literal(value=value):
            return _literal(value)
        case Name(key=key):
            return renamed.get(key, key)
        case Unary(op=op, operand=operand):
            return f"{op}({_statement(operand, renamed)})"
        case Binary(op="&&", left=left, right=right):
            return f"({_statement(left, renamed)} ? {_statement(right, renamed)} : false)"
        case Binary(op="||", left=left, right=right):
            return f"({_statement(left, renamed)} ? true : {_statement(right, renamed)})"
        case Binary(op=op, left=left, right=right):
            return f"({_statement(left, renamed)} {op} {_statement(right, renamed)})"
        case Compare(ops=ops, operands=operands):
            parts = [_statement(operands[0], renamed)]
            for op, operand in zip(ops, operands[1:], strict=True):
                parts += [op, _statement(operand, renamed)]
            return "(" + " ".join(parts) + ")"
        case Conditional(test=test, then=then, otherwise=otherwise):
            return f"({_statement(test, renamed)} ? {_statement(then, renamed)} : {_statement(otherwise, renamed)})"
    raise AssertionError(f"unknown script node {node!r}")


def _instance_name(spec: NodeSpec) -> str:
    """The last component of the node's path: its pegbt name (`Wait#2` for a second `Wait`), and
    `<node>@guard` for a guard's condition, so that every name is unique among its siblings."""
    return spec.path.rsplit("/", 1)[-1] if spec.path else spec.name


def _scriptable(value: Any) -> bool:
    """A SetBlackboard value a BT.CPP script can write as a literal: a number, a boolean, a string
    without a quote (BT.CPP's strings have no escapes)."""
    if isinstance(value, str):
        return "'" not in value
    return isinstance(value, bool | int) or (isinstance(value, float) and math.isfinite(value))


def _literal(value: Any) -> str:
    return f"'{value}'" if isinstance(value, str) else text(value)


def _refuse(spec: NodeSpec, message: str) -> InputError:
    return InputError([Diagnostic(spec.file, spec.line, spec.col, f"cannot export to BehaviorTree.CPP: {message}")])


class _Exporter:
    def __init__(self, names: dict[type[Skill], str]) -> None:
        self.names = names  # leaf class -> the name tree files use for it
        self.bodies: dict[str, ET.Element] = {}  # placeholder ID -> <BehaviorTree> of an included tree
        self.files: dict[str, tuple[str, str]] = {}  # placeholder ID -> the included file, its content hash
        # leaf ID -> (class, kind, {declared key: directions}): the <TreeNodesModel> entries
        self.models: dict[str, tuple[type[Skill], str, dict[str, set[str]]]] = {}
        # (leaf ID, declared key) -> what its nodes declare the entry holds: the port's type
        self.entries: dict[tuple[str, str], set[Entry]] = {}
        self.notes: dict[str, list[str]] = {}  # NOTES key -> the paths of the nodes it concerns

    def note(self, kind: str, spec: NodeSpec) -> None:
        paths = self.notes.setdefault(kind, [])
        if spec.path not in paths:
            paths.append(spec.path)

    def leaf_id(self, cls: type[Skill]) -> str:
        return self.names.get(cls, cls.__name__)

    # -- nodes -----------------------------------------------------------------------------

    def node(self, spec: NodeSpec, chain: Chain) -> tuple[ET.Element, set[str]]:
        """The element of `spec` with its decorators, and the blackboard entries of the current
        tree file that it and its descendants use (a shared subtree's must be remapped)."""
        for modifier in spec.modifiers:
            if modifier.kind in ("retry", "repeat") and modifier.value == FOREVER:
                self.note("forever", spec)
            elif modifier.kind in ("timeout", "delay"):
                self.note("clock", spec)
        if spec.include is None:
            inside = (*chain, spec.remap)
            element, keys = self.core(spec, inside)
            return self.decorate(element, keys, spec.modifiers, inside)
        # The included file's own modifiers come first (innermost), then the include's. A
        # condition the included file wrote reads its scope: those and all before them go inside
        # the <BehaviorTree>; the rest wrap the <SubTree>, as its conditions read the including
        # scope (a decorator without a condition means the same on either side).
        own = [i + 1 for i, m in enumerate(spec.modifiers) if m.kind in CONDITION_MODIFIERS and not m.outside_scope]
        split = max(own, default=0)
        element, keys = self.subtree(spec, chain, spec.modifiers[:split])
        return self.decorate(element, keys, spec.modifiers[split:], chain)

    def core(self, spec: NodeSpec, chain: Chain) -> tuple[ET.Element, set[str]]:
        """The node itself, without its decorators; `chain` ends with its own remap."""
        if spec.kind in ("skill", "condition"):
            return self.leaf(spec, chain)
        keys: set[str] = set()
        children = []
        for child in spec.children:
            element, used = self.node(child, chain)
            children.append(element)
            keys |= used
        if spec.kind == "switch":
            if set(spec.cases) & set(BOOLEANS):
                self.note("switch", spec)
            variable = _local(spec.switch_key, chain)
            keys.add(variable)
            default = children[len(spec.cases)] if len(children) > len(spec.cases) else ET.Element("AlwaysFailure")
            element = self.switch(spec, variable, spec.cases, children[: len(spec.cases)], default)
        else:
            element = ET.Element(_CONTROLS[spec.kind], name=_instance_name(spec))
            if spec.kind == "parallel":
                element.set("success_count", str(spec.success_count))
                element.set("failure_count", str(spec.failure_count))
            element.extend(children)
        return element, keys

    def switch(
        self, spec: NodeSpec, variable: str, cases: list[str], children: list[ET.Element], default: ET.Element
    ) -> ET.Element:
        """BT.CPP's SwitchN for N = 2 ... 6: more cases chain a further switch in the default
        place, and a lone case is given twice (the first match is taken, so the second, and the
        AlwaysFailure under it, never run)."""
        head, kids = cases[:MAX_SWITCH_CASES], children[:MAX_SWITCH_CASES]
        rest = cases[MAX_SWITCH_CASES:]
        tail = self.switch(spec, variable, rest, children[MAX_SWITCH_CASES:], default) if rest else default
        if rest:
            tail.attrib.pop("name")  # a continuation is part of this switch, not a node of its own
        if len(head) == 1:
            head, kids = head * 2, [*kids, ET.Element("AlwaysFailure")]
        element = ET.Element(f"Switch{len(head)}", name=_instance_name(spec), variable=f"{{{variable}}}")
        for index, case in enumerate(head, 1):
            element.set(f"case_{index}", BOOLEANS.get(case, case))
        element.extend([*kids, tail])
        return element

    def leaf(self, spec: NodeSpec, chain: Chain) -> tuple[ET.Element, set[str]]:
        cls = spec.leaf
        if cls is None:  # the loader refuses the tree before: a spec without its class never gets here
            raise _refuse(spec, f"{spec.kind} '{spec.name}' has no leaf class")
        leaf_id = self.leaf_id(cls)
        element = ET.Element(leaf_id, name=_instance_name(spec))
        read, written = cls.keys_read(spec.params), cls.keys_written(spec.params)
        keys = {_local(k, chain) for k in read | written}
        if leaf_id in SCRIPT_LEAVES:
            self.note("script", spec)
            element.set("code", _script(spec, chain))
            return element, keys
        if leaf_id == "SetBlackboard" and cls.__module__ == "pegbt.skills.leaves.builtin":
            value, entry = spec.params["value"], _local(spec.params["key"], chain)
            if _scriptable(value):
                # BT.CPP's SetBlackboard stores its value as text; a Script stores it as the
                # number, boolean or string it is, as pegbt's SetBlackboard does
                script = ET.Element("Script", name=_instance_name(spec))
                script.set("code", f"{entry} := {_literal(value)}")
                return script, keys
            # BT.CPP's own SetBlackboard (a tree may not define another): the entry by its name
            self.note("text", spec)
            element.set("value", text(value))
            element.set("output_key", entry)
            return element, keys
        if leaf_id in BTCPP_NODES:
            raise _refuse(spec, f"'{leaf_id}' is the name of a BehaviorTree.CPP node")
        for param in spec.written:
            if param in cls.params and spec.params.get(param) is not None:
                element.set(param, text(spec.params[param]))
        _, _, ports = self.models.setdefault(leaf_id, (cls, cls.kind, {}))
        declared = {**cls.entries_read(spec.params), **cls.entries_written(spec.params)}
        for key in sorted(read | written):
            if _FORBIDDEN.search(key) or key in _RESERVED_PORTS or key in cls.params or not key[:1].isalpha():
                raise _refuse(spec, f"blackboard key '{key}' cannot be the name of a port of {leaf_id}")
            element.set(key, f"{{{_local(key, chain)}}}")
            directions = ports.setdefault(key, set())
            directions.update(d for d, keys in (("in", read), ("out", written)) if key in keys)
            self.entries.setdefault((leaf_id, key), set()).add(declared[key])
        return element, keys

    def subtree(self, spec: NodeSpec, chain: Chain, modifiers: list[Modifier]) -> tuple[ET.Element, set[str]]:
        """The included tree, with `modifiers` on its root, as a <BehaviorTree> of its own scope,
        and the <SubTree> here."""
        assert spec.include is not None
        scope = (spec.remap,)  # the included root's own remap is inside its scope
        core, inner = self.core(spec, scope)
        # the <SubTree> bears the include's name; without it here, every include of the same
        # content shares one <BehaviorTree>
        core.attrib.pop("name", None)
        root, inner = self.decorate(core, inner, modifiers, scope)
        body = ET.Element("BehaviorTree")
        body.append(root)
        digest = hashlib.sha1(ET.tostring(body, encoding="unicode").encode()).hexdigest()
        placeholder = f"{spec.include}\0{digest}"
        if placeholder not in self.bodies:
            self.bodies[placeholder], self.files[placeholder] = body, (spec.include, digest)
        element = ET.Element("SubTree", ID=placeholder, name=_instance_name(spec))
        keys: set[str] = set()
        remapped = dict(spec.include_remap)
        if spec.share_blackboard:
            element.set("_autoremap", "true")
            # autoremap finds each entry under its own name in the including tree: where the
            # including tree's remaps rename it, the port is remapped explicitly
            for key in sorted(inner - set(remapped)):
                keys.add(_local(key, chain))
                if _local(key, chain) != key:
                    remapped[key] = key
        for key_in_subtree, key_in_parent in remapped.items():
            parent = _local(key_in_parent, chain)
            element.set(key_in_subtree, f"{{{parent}}}")
            keys.add(parent)
        return element, keys

    def decorate(
        self, element: ET.Element, keys: set[str], modifiers: list[Modifier], chain: Chain
    ) -> tuple[ET.Element, set[str]]:
        """Wrap `element` in `modifiers`, innermost first."""
        for modifier in modifiers:
            kind, value = modifier.kind, modifier.value
            inner = element
            if kind == "guard":
                # pegbt's guard ticks its condition every tick, fails the node when it turns
                # false and passes a skipped node on as skipped (py_trees' EternalGuard). BT.CPP's
                # `_while` would skip the node and a ReactiveSequence would turn SKIPPED into
                # SUCCESS; a WhileDoElse without else does as pegbt (while_do_else_node.cpp)
                condition, used = self.node(value, chain)
                keys |= used
                element = ET.Element("WhileDoElse")
                element.extend([condition, inner])
            elif kind in _PRECONDITIONS:
                if value.leaf is not None and self.leaf_id(value.leaf) == "ScriptCondition":
                    element.set(_PRECONDITIONS[kind], _script(value, chain))
                    keys |= {_local(k, chain) for k in value.leaf.keys_read(value.params)}
                    continue
                # any other condition: IfThenElse ticks it once, when the node starts, as pegbt
                # checks a precondition, and returns what the branch it picked returns
                condition, used = self.node(value, chain)
                keys |= used
                outcome = ET.Element("AlwaysFailure" if kind == "failure_if" else "AlwaysSuccess")
                if kind == "skip_if":
                    outcome.set("_skipIf", "true")  # a node that returns SKIPPED, which IfThenElse passes on
                element = ET.Element("IfThenElse")
                element.extend([condition, outcome, inner])
            else:
                element = ET.Element(*self.decorator(kind, value))
                element.append(inner)
        return element, keys

    @staticmethod
    def decorator(kind: str, value: Any) -> tuple[str, dict[str, str]]:
        if kind == "timeout":
            return "Timeout", {"msec": msec(value)}
        if kind == "delay":
            return "Delay", {"delay_msec": msec(value)}
        if kind == "retry":
            return "RetryUntilSuccessful", {"num_attempts": str(value)}  # -1: forever, in both
        if kind == "repeat":
            return "Repeat", {"num_cycles": str(value)}
        if kind == "force":
            return ("ForceSuccess" if value == "success" else "ForceFailure"), {}
        return _FLAGS[kind], {}

    # -- the document ----------------------------------------------------------------------

    def subtree_ids(self, taken: set[str]) -> dict[str, str]:
        """The final ID of every included tree: its file's stem, with a content hash where that
        stem names more than one tree or is taken."""
        stems = {placeholder: model_name(Path(file).stem) for placeholder, (file, _) in self.files.items()}
        counts = Counter(stems.values())
        return {
            placeholder: stem if counts[stem] == 1 and stem not in taken else f"{stem}_{self.files[placeholder][1][:6]}"
            for placeholder, stem in stems.items()
        }

    def nodes_model(self) -> ET.Element:
        model = ET.Element("TreeNodesModel")
        for leaf_id, (cls, kind, keys) in sorted(self.models.items()):
            entry = ET.SubElement(model, "Action" if kind == "skill" else "Condition", ID=leaf_id)
            for param, field in cls.params.items():
                port = ET.SubElement(entry, "input_port", name=param, type=_port_type(field))
                if not field.required and field.default is not None:
                    port.set("default", text(field.coerce(field.default)))
                port.text = _describe(field)
            for key, directions in sorted(keys.items()):
                tag = "inout_port" if len(directions) == 2 else ("input_port" if "in" in directions else "output_port")
                meanings = self.entries[leaf_id, key]  # nodes whose params name the entry may differ
                meaning = next(iter(meanings)) if len(meanings) == 1 else Entry(key)
                port = ET.SubElement(entry, tag, name=key, type=_TYPES.get(meaning.type, ENTRY_TYPE))
                unset = f" (read as {text(cls.defaults[key])} while unset)" if key in cls.defaults else ""
                port.text = _describe_entry(meaning) + unset
        return model


def _port_type(field: Field) -> str:
    return ANY_TYPE if field.type is object else _TYPES[field.type]


def _unit(dimension: str | tuple[str, ...] | None) -> list[str]:
    """The SI unit of a dimension, per component for a vector, as `[N;N;N;N m;N m;N m]`; none
    for a dimensionless or undeclared one."""
    dimensions = dimension if isinstance(dimension, tuple) else (dimension,)
    units = [SI_UNITS[d] for d in dimensions if d is not None]
    if not any(units):
        return []
    return [f"[{';'.join(units)}]" if len(units) > 1 else f"[{units[0]}]"]


def _describe(field: Field) -> str:
    """The port's doc with its SI unit (per component for a vector), choices and range."""
    parts = [field.doc] if field.doc else []
    parts += _unit(field.dimension)
    if field.choices:
        parts.append("one of " + ", ".join(field.choices))
    if field.range is not None and all(math.isfinite(v) for v in field.range):
        parts.append(f"range {text(float(field.range[0]))} to {text(float(field.range[1]))}")
    return " ".join(parts)


def _describe_entry(entry: Entry) -> str:
    """An entry port's doc: what the entry holds, its SI unit and frame."""
    parts = [entry.doc or "blackboard entry", *_unit(entry.dimension)]
    if entry.frame is not None:
        parts.append(f"in the {entry.frame} frame")
    return " ".join(parts)


def export_btcpp(tree: TreeSpec, names: Iterable[tuple[str, type[Skill]]] = ()) -> ET.ElementTree[ET.Element]:
    """The BT.CPP 4 document of `tree`. `names` are the (name, class) pairs of the registry the
    tree was loaded with (a leaf registered under another name than its class's); without them
    a leaf is named by its class."""
    exporter = _Exporter({cls: name for name, cls in names})
    root, _ = exporter.node(tree.root, ())
    main_id = model_name(tree.name)
    leaf_ids = set(exporter.models)
    if main_id in BTCPP_NODES or main_id in leaf_ids:
        main_id += "_tree"
    ids = exporter.subtree_ids({main_id, *BTCPP_NODES, *leaf_ids})
    document = ET.Element("root", BTCPP_format=FORMAT, main_tree_to_execute=main_id)
    if tree.blackboard:
        exporter.note("blackboard", tree.root)
    if exporter.notes:
        lines = [f"- {NOTES[kind]}: {', '.join(paths)}" for kind, paths in exporter.notes.items()]
        # a comment may not hold "--" (XML 1.0, 2.5)
        notes = "\n".join(["pegbt export notes (BehaviorTree.CPP 4.10, docs/guide/btcpp.md):", *lines])
        document.append(ET.Comment(" " + notes.replace("--", "- -") + "\n"))
    ET.SubElement(document, "BehaviorTree", ID=main_id).append(root)
    for placeholder, body in exporter.bodies.items():
        body.set("ID", ids[placeholder])
        document.append(body)
    for element in document.iter("SubTree"):
        element.set("ID", ids[element.get("ID", "")])
    for body in document.iter("BehaviorTree"):
        _unique_subtree_names(body, main=body.get("ID") == main_id)
    document.append(exporter.nodes_model())
    ET.indent(document)
    return ET.ElementTree(document)


def _unique_subtree_names(body: ET.Element, main: bool) -> None:
    """BT.CPP names a SubTree instance by the enclosing SubTree's path and its own name, not by
    its parent node, and refuses a tree where two come out alike ("Duplicate SubTree path"):
    includes of one <BehaviorTree> named alike under different parents are named by their path
    from the tree's root instead (`first/stage`), whose last component stays pegbt's name."""
    parents = {child: parent for parent in body.iter() for child in parent}
    subtrees = list(body.iter("SubTree"))
    counts = Counter(element.get("name") for element in subtrees)
    for element in subtrees:
        if counts[element.get("name")] < 2:
            continue
        names, node = [], element
        while node is not body:
            if node.get("name") is not None:
                names.append(node.get("name", ""))
            node = parents[node]
        # the main tree's root is named (an included tree's is not): it is in every path
        element.set("name", "/".join(reversed(names[:-1] if main else names)))


def project_file(document: ET.ElementTree[ET.Element], xml_name: str) -> ET.ElementTree[ET.Element]:
    """The Groot2 project (`.btproj`) that opens the exported file `xml_name` (beside it) with
    the node models, which Groot2 reads from the project."""
    main = document.getroot().get("main_tree_to_execute", "")
    project = ET.Element("root", BTCPP_format=FORMAT, project_name=main)
    ET.SubElement(project, "include", path=xml_name)
    models = document.getroot().find("TreeNodesModel")
    if models is not None:
        project.append(models)
    ET.indent(project)
    return ET.ElementTree(project)


def write_btcpp(tree: TreeSpec, out: str | Path, names: Iterable[tuple[str, type[Skill]]] = ()) -> tuple[Path, Path]:
    """Write `out` (the XML) and the Groot2 project beside it (`out` with `.btproj`); returns both."""
    xml_path = Path(out)
    project_path = xml_path.with_suffix(".btproj")
    document = export_btcpp(tree, names)
    project = project_file(document, xml_path.name)
    write_with(xml_path, lambda temporary: document.write(temporary, encoding="UTF-8", xml_declaration=True))
    write_with(project_path, lambda temporary: project.write(temporary, encoding="UTF-8", xml_declaration=True))
    return xml_path, project_path
