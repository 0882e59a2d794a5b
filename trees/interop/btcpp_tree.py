"""The tree BehaviorTree.CPP 4.10 builds from a `pegbt export`, as Groot2 sees it: the node UIDs,
full paths and subtrees its XMLParser assigns (xml_parsing.cpp, `createNodeFromXML`,
`recursivelyCreateSubtree`), the XML its `WriteTreeToXML(tree, true, true)` writes (what a
Groot2Publisher sends and a FileLogger2 puts at the head of a .btlog), and the status of every
BT.CPP node while a pegbt episode runs (`StatusMirror`). Checked against BT.CPP itself by the
golden files of tools/btcpp/groot (docs/guide/groot.md, "How it is checked").

Which pegbt node a BT.CPP node shows: an element with a `name` is the pegbt node of that path
(the export names every element after the last component of its pegbt path); an element the
export adds around a node (a decorator, a guard's ReactiveSequence, a precondition's IfThenElse:
the node is always the last child) shows that node, and so does the root of an included tree
and the decorators above it (the include's path); the outcome leaves the export adds
(AlwaysSuccess/AlwaysFailure) show nothing and stay IDLE.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from functools import cache
from importlib.resources import files
from typing import Any

from pegbt.trees.engine.spec import TreeSpec
from pegbt.trees.interop.btcpp_export import export_btcpp

# BT.CPP's NodeStatus (basic_types.h)
IDLE, RUNNING, SUCCESS, FAILURE = range(4)
PEGBT_STATUS = {"INVALID": IDLE, "RUNNING": RUNNING, "SUCCESS": SUCCESS, "FAILURE": FAILURE}
# attributes BT.CPP keeps as pre/post conditions, written after the ports (std::map by enum order)
_PRE_CONDITIONS = ("_failureIf", "_successIf", "_skipIf", "_while")
_POST_CONDITIONS = ("_onHalted", "_onFailure", "_onSuccess", "_post")
# a <TreeNodesModel> port type as BT.CPP's demangle() writes the C++ type back
_DEMANGLED = {"std::vector<double>": "std::vector<double, std::allocator<double> >"}
# BT.CPP's findForbiddenChar, for port names (besides the ASCII control characters)
_FORBIDDEN = frozenset(" \t\n\r<>&\"'/\\:*?|.")


@dataclass(frozen=True)
class Port:
    direction: str  # input_port, output_port, inout_port
    type: str | None
    default: str | None
    description: str


@dataclass(frozen=True)
class Model:
    """One <TreeNodesModel> entry as BT.CPP's factory holds it (a TreeNodeManifest)."""

    kind: str  # Action, Condition, Control, Decorator, SubTree
    ports: Mapping[str, Port]


@dataclass(eq=False)
class BtNode:
    uid: int
    tag: str  # the registration name: the element's tag
    name: str  # the instance name
    path: str  # BT.CPP's fullPath()
    attributes: dict[str, str]  # what WriteTreeToXML writes after name/ID, _fullpath, _uid
    subtree_id: str | None = None  # a <SubTree>'s tree
    children: list[BtNode] = field(default_factory=list)
    pegbt_path: str | None = None  # the pegbt node it shows


@dataclass(eq=False)
class BtSubtree:
    tree_id: str
    instance_name: str  # "" for the main tree
    pegbt_scope: str  # the prefix of its blackboard's keys in pegbt's one dict
    nodes: list[BtNode] = field(default_factory=list)
    parent: BtSubtree | None = None
    remap: dict[str, str] = field(default_factory=dict)  # key in this tree -> key in the parent
    autoremap: bool = False
    entries: list[str] = field(default_factory=list)  # the entries BT.CPP creates in it at load

    @property
    def shown_name(self) -> str:
        """The name Groot2 asks for its blackboard by (the main tree's ID, else its path)."""
        return self.instance_name or self.tree_id

    def owner(self, key: str) -> tuple[BtSubtree, str]:
        """The subtree whose blackboard holds `key` as this one names it, and its name there."""
        if key in self.remap and self.parent is not None:
            return self.parent.owner(self.remap[key])
        if self.autoremap and self.parent is not None and not key.startswith("_"):
            return self.parent.owner(key)
        return self, key


@dataclass
class BtTree:
    main_id: str
    subtrees: list[BtSubtree]
    models: dict[str, Model]  # every model the factory holds, BT.CPP's built-in ones included

    def nodes(self) -> Iterator[BtNode]:
        for subtree in self.subtrees:
            yield from subtree.nodes

    @property
    def root(self) -> BtNode:
        return self.subtrees[0].nodes[0]

    def xml(self) -> str:
        """WriteTreeToXML(tree, add_metadata=true, add_builtin_models=true), byte for byte but
        for the order of each element's port attributes and of each model's ports (BT.CPP takes
        those from unordered maps)."""
        lines = ['<root BTCPP_format="4">']
        for subtree in self.subtrees:
            lines.append(f'    <BehaviorTree ID="{_attr(subtree.tree_id)}" _fullpath="{_attr(subtree.instance_name)}">')
            _write_node(subtree.nodes[0], 2, lines)
            lines.append("    </BehaviorTree>")
        lines.append("    <TreeNodesModel>")
        for model_id, model in sorted(self.models.items()):
            if not model.ports:
                lines.append(f'        <{model.kind} ID="{_attr(model_id)}"/>')
                continue
            lines.append(f'        <{model.kind} ID="{_attr(model_id)}">')
            for name, port in model.ports.items():
                attrs = f' name="{_attr(name)}"'
                if port.type is not None:
                    attrs += f' type="{_attr(port.type)}"'
                if port.default:
                    attrs += f' default="{_attr(port.default)}"'
                if port.description:
                    lines.append(f"            <{port.direction}{attrs}>{_text(port.description)}</{port.direction}>")
                else:
                    lines.append(f"            <{port.direction}{attrs}/>")
            lines.append(f"        </{model.kind}>")
        lines.append("    </TreeNodesModel>")
        lines.append("</root>")
        return "\n".join(lines) + "\n"


def _attr(value: str) -> str:
    """An attribute value as tinyxml2 prints it (its full entity set)."""
    return (
        value.replace("&", "&amp;")
        .replace("<", "&lt;")
        .replace(">", "&gt;")
        .replace('"', "&quot;")
        .replace("'", "&apos;")
    )


def _text(value: str) -> str:
    """Element text as tinyxml2 prints it (the restricted entity set)."""
    return value.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def _write_node(node: BtNode, depth: int, lines: list[str]) -> None:
    indent = "    " * depth
    if node.subtree_id is not None:
        head = f'<{node.tag} ID="{_attr(node.subtree_id)}" _fullpath="{_attr(node.path)}"'
    else:
        head = f'<{node.tag} name="{_attr(node.name)}"'
    head += f' _uid="{node.uid}"' + "".join(f' {k}="{_attr(v)}"' for k, v in node.attributes.items())
    if not node.children or node.subtree_id is not None:
        lines.append(f"{indent}{head}/>")
        return
    lines.append(f"{indent}{head}>")
    for child in node.children:
        _write_node(child, depth + 1, lines)
    lines.append(f"{indent}</{node.tag}>")


def _models(root: ET.Element) -> dict[str, Model]:
    models = {}
    for entry in root.iter("TreeNodesModel"):
        for model in entry:
            ports = {
                port.get("name", ""): Port(
                    port.tag,
                    _DEMANGLED.get(port.get("type", ""), port.get("type")),
                    port.get("default"),
                    port.text or "",
                )
                for port in model
                if port.tag in ("input_port", "output_port", "inout_port")
            }
            models[model.get("ID", "")] = Model(model.tag, ports)
    return models


@cache
def builtin_models() -> dict[str, Model]:
    """The models of a bare BT.CPP 4.10 factory: `writeTreeNodesModelXML(factory, true)` as the
    harness of tools/btcpp/groot wrote it (trees/interop/btcpp_models.xml, regenerated with it)."""
    text = files("pegbt.trees.interop").joinpath("btcpp_models.xml").read_text(encoding="utf-8")
    return _models(ET.fromstring(text))


def _allowed_port(name: str) -> bool:
    """BT.CPP's IsAllowedPortName: an attribute that is a port, not name/ID/_reserved."""
    if not name or not (name[0].isascii() and name[0].isalpha()) or name in ("name", "ID"):
        return False
    return not _FORBIDDEN.intersection(name) and all(31 < ord(c) != 127 for c in name)


def _blackboard_key(value: str) -> str | None:
    return value[1:-1] if len(value) >= 3 and value[0] == "{" and value[-1] == "}" else None


class _Builder:
    def __init__(self, document: ET.Element) -> None:
        self.trees = {body.get("ID", ""): body for body in document.iter("BehaviorTree")}
        self.models = {**builtin_models(), **_models(document)}
        self.subtrees: list[BtSubtree] = []
        self.uid = 0
        self.shown: dict[int, str] = {}  # element -> the include it shows (an included root)

    def subtree(self, subtree: BtSubtree, context: str) -> BtSubtree:
        """Create the nodes of `subtree` as BT.CPP's recursivelyCreateSubtree does; `context` is
        the pegbt path of its include ("" for the main tree)."""
        tree_id, parent = subtree.tree_id, subtree.parent
        self.subtrees.append(subtree)
        root = next(iter(self.trees[tree_id]))
        element: ET.Element | None = root
        while parent is not None and element is not None and element.get("name") is None:
            # the included tree's root and the include's decorators above it show the include
            self.shown[id(element)] = context
            decorator = self.kind(element.tag) == "Decorator" and len(element) == 1
            element = element[0] if decorator else None
        self.node(root, subtree, context)
        return subtree

    def kind(self, tag: str) -> str | None:
        model = self.models.get(tag)
        return model.kind if model is not None else None

    def node(self, element: ET.Element, subtree: BtSubtree, context: str) -> BtNode:
        """Create `element` and its children as BT.CPP does, in its order; `context` is the
        pegbt path of the nearest named ancestor."""
        self.uid += 1
        tag = element.tag
        subtree_id = element.get("ID") if tag == "SubTree" else None
        type_id = subtree_id if subtree_id is not None else tag
        given = element.get("name")
        name = given if given is not None else type_id
        prefix = subtree.instance_name + "/" if subtree.instance_name else ""
        path = prefix + name + (f"::{self.uid}" if name == type_id else "")
        pegbt_path = f"{context}/{given}" if given is not None else self.shown.pop(id(element), None)
        node = BtNode(self.uid, tag, name, path, {}, subtree_id, pegbt_path=pegbt_path)
        subtree.nodes.append(node)
        ports = {k: v for k, v in element.attrib.items() if _allowed_port(k)}
        if subtree_id is not None:
            node.attributes = ports
            self.open_subtree(element, node, subtree, ports, context)
            return node
        node.attributes = self.port_attributes(type_id, ports, subtree)
        node.attributes.update(
            (k, element.attrib[k]) for k in (*_PRE_CONDITIONS, *_POST_CONDITIONS) if k in element.attrib
        )
        inner = pegbt_path if pegbt_path is not None else context
        node.children = [self.node(child, subtree, inner) for child in element]
        if node.pegbt_path is None and node.children:
            node.pegbt_path = node.children[-1].pegbt_path  # a wrapper shows the node it wraps
        return node

    def port_attributes(self, type_id: str, ports: dict[str, str], subtree: BtSubtree) -> dict[str, str]:
        """A node's config.input_ports and output_ports as WriteTreeToXML writes them: the
        XML's ports, then the manifest's defaults of those missing; and the entries its
        blackboard ports create at load."""
        model = self.models.get(type_id)
        written = dict(ports)
        if model is None:
            return written
        for key, value in ports.items():
            entry = _blackboard_key(value)
            if key in model.ports and entry is not None and entry != "=":
                owner, local = subtree.owner(entry)
                if local not in owner.entries:
                    owner.entries.append(local)
        for key, port in model.ports.items():
            # inputs take their default; outputs only one naming an entry
            if (
                port.default
                and key not in written
                and (port.direction != "output_port" or _blackboard_key(port.default))
            ):
                written[key] = port.default
        return written

    def open_subtree(
        self, element: ET.Element, node: BtNode, parent: BtSubtree, ports: dict[str, str], context: str
    ) -> None:
        given = element.get("name")
        instance = (parent.instance_name + "/" if parent.instance_name else "") + (
            given if given is not None else f"{node.subtree_id}::{node.uid}"
        )
        node.pegbt_path = f"{context}/{given}" if given is not None else context
        child = BtSubtree(node.subtree_id or "", instance, node.pegbt_path + "/", parent=parent)
        child.autoremap = element.get("_autoremap") == "true"
        for key, value in ports.items():
            target = _blackboard_key(value)
            if target is not None:
                child.remap[key] = key if target == "=" else target
        self.subtree(child, node.pegbt_path)
        node.children.append(child.nodes[0])


def instantiate(document: ET.Element) -> BtTree:
    """The tree BT.CPP builds from an exported document: its main tree, else its first (as in
    the XML WriteTreeToXML writes)."""
    first = document.find("BehaviorTree")
    main_id = document.get("main_tree_to_execute") or (first.get("ID", "") if first is not None else "")
    builder = _Builder(document)
    builder.subtree(BtSubtree(main_id, "", ""), "")
    return BtTree(main_id, builder.subtrees, builder.models)


def bt_tree(tree: TreeSpec, names: Any = ()) -> BtTree:
    """The BT.CPP tree of a pegbt tree, through its export."""
    return instantiate(export_btcpp(tree, names).getroot())


class StatusMirror:
    """The status of every BT.CPP node while a pegbt episode runs: each pegbt status change
    becomes the BT.CPP transitions it stands for, as (uid, previous, new). Where BT.CPP would
    move nodes back to IDLE and pegbt has no event, they are added as BT.CPP does: a node that
    finishes resets its children first (a control's resetChildren, a decorator's resetChild),
    a halted node its running descendants, and the root goes IDLE once it has finished
    (Tree::tickRoot)."""

    def __init__(self, tree: BtTree) -> None:
        self.tree = tree
        self.status = {node.uid: IDLE for node in tree.nodes()}
        self._by_path: dict[str, list[BtNode]] = {}
        for node in tree.nodes():  # outermost first: the creation order
            if node.pegbt_path is not None:
                self._by_path.setdefault(node.pegbt_path, []).append(node)

    def reset(self) -> None:
        """A new episode: every node IDLE again (no transitions: BT.CPP builds a new tree)."""
        self.status = dict.fromkeys(self.status, IDLE)

    def knows(self, path: str) -> bool:
        return path in self._by_path

    def change(self, path: str, new: str) -> list[tuple[int, int, int]]:
        """The transitions of the pegbt node at `path` taking status `new` (a py_trees name)."""
        nodes = self._by_path.get(path)
        if not nodes:
            return []
        status = PEGBT_STATUS[new]
        out: list[tuple[int, int, int]] = []
        if status == RUNNING:
            for node in nodes:  # a parent runs before its child
                self._set(node, RUNNING, out)
            return out
        for node in reversed(nodes):  # a child finishes, or is halted, before its parent
            self._reset_children(node, out)
            self._set(node, status, out)
        if nodes[0] is self.tree.root and status != IDLE:
            self._set(nodes[0], IDLE, out)
        return out

    def _set(self, node: BtNode, status: int, out: list[tuple[int, int, int]]) -> None:
        previous = self.status[node.uid]
        if previous != status:
            self.status[node.uid] = status
            out.append((node.uid, previous, status))

    def _reset_children(self, node: BtNode, out: list[tuple[int, int, int]]) -> None:
        for child in node.children:
            if self.status[child.uid] == RUNNING:
                self._reset_children(child, out)
            self._set(child, IDLE, out)
