"""Load a YAML tree file into a validated TreeSpec, reporting every mistake as file:line:col.

Nothing is built or ticked here: the result is checked data. No `eval`, no code from files.
"""

from __future__ import annotations

import os
import re
from collections.abc import Mapping, Sequence
from collections.abc import Set as AbstractSet
from pathlib import Path
from typing import Any

from pegbt.core.diagnostics import Diagnostic, InputError, did_you_mean
from pegbt.core.entries import Entry
from pegbt.core.fields import Field, check_mapping
from pegbt.core.files import NOT_FOUND, unreadable
from pegbt.core.units import UnitError
from pegbt.core.yamlnodes import MAX_FILE_BYTES, Node, from_plain, load_file
from pegbt.skills.base import KeyMap
from pegbt.skills.registry import SkillRegistry
from pegbt.trees.engine.sources import sha256
from pegbt.trees.engine.spec import (
    BRANCHES,
    COMPOSITES,
    CONDITION_MODIFIERS,
    DECORATOR_ORDER,
    FOREVER,
    KINDS,
    MODIFIERS,
    Modifier,
    NodeSpec,
    TreeSpec,
)

FORMAT_VERSION = 1
# Limits (docs/guide/tree-files.md, "Validation"), checked as the tree is read, before anything heavier
MAX_NODES = 10_000  # nodes per tree, includes and guards counted
MAX_DEPTH = 64  # levels of nodes from the root, across includes
MAX_BLACKBOARD_KEYS = 1_000  # initial blackboard entries per file
MAX_TREE_BYTES = 10_000_000  # bytes read for one tree, a file included n times counted n times
SHIPPED = "pegbt:"  # `include: pegbt:exceptions/verification.yaml` names a tree shipped in pegbt.trees
SHIPPED_DIR = Path(__file__).parents[1]  # the shipped trees live in pegbt/trees, above the engine
HEADER_KEYS = ("pegbt", "name", "doc", "cell", "params", "blackboard", "root")
_PATH_MARKS = "/#@"  # characters node paths give a meaning to
_WHOLE_REF = re.compile(r"^\$\{([A-Za-z_][A-Za-z0-9_]*)\}$")
_REF = re.compile(r"\$\{([^}]*)\}")
_COUNT_RANGE = (-1_000_000, 1_000_000)
_MODIFIER_FIELDS: dict[str, Field] = {
    "timeout": Field(float, "time", range=(1e-9, float("inf"))),
    "delay": Field(float, "time", range=(0.0, float("inf"))),
    "retry": Field(int, range=(FOREVER, 1_000_000)),
    "repeat": Field(int, range=(FOREVER, 1_000_000)),
    "invert": Field(bool),
    "run_once": Field(bool),
    "keep_running_until_failure": Field(bool),
    "force": Field(str, choices=("success", "failure")),
}
_NODE_FIELDS: dict[str, Field] = {  # modifiers that set a field of the node itself
    "share_blackboard": Field(bool),
    "success_count": Field(int, range=_COUNT_RANGE),
    "failure_count": Field(int, range=_COUNT_RANGE),
}
# modifiers that apply to one kind of node only
_ONLY_ON = {
    "policy": ("parallel",),
    "success_count": ("parallel",),
    "failure_count": ("parallel",),
    "share_blackboard": ("include",),
}
_POLICIES = {"all": (-1, 1), "one": (1, 1)}  # policy -> (success_count, failure_count)
_BRANCH_NAMES = {"if_then_else": "then, else", "while_do_else": "do, else"}


def load_tree(
    file: str | Path,
    params: Mapping[str, Any] | None = None,
    blackboard: Mapping[str, Any] | None = None,
    registry: SkillRegistry | None = None,
    include_path: Sequence[str | Path] = (),
) -> TreeSpec:
    """Load and validate `file`. `params` override the tree's params (values as a user would
    write them in YAML); `blackboard` names keys the caller initialises; `registry` holds the
    names `skill:` and `condition:` may use (default `SkillRegistry.default()`: this project's
    leaves and the `pegbt.skills` entry points). Includes resolve only inside the tree's own
    folder, the shipped trees (`pegbt:...`) and the `include_path` folders, so that a tree
    cannot read (and echo in diagnostics) any other file. Raises InputError."""
    shown = str(file)  # as the user wrote it, in every diagnostic
    if shown.startswith(SHIPPED):  # `pegbt:lock_insertion.yaml`: a tree shipped in pegbt.trees
        file = SHIPPED_DIR / shown.removeprefix(SHIPPED)
    problem = unreadable(file, MAX_FILE_BYTES)  # before resolving: a symlink loop cannot resolve
    if problem is not None:
        raise InputError([Diagnostic(shown, 1, 1, problem)])
    # realpath, not Path.resolve: a folder that is a symlink loop is then a folder with no files
    folders = (Path(file).resolve().parent, *(Path(os.path.realpath(d)) for d in include_path))
    loader = _Loader(registry if registry is not None else SkillRegistry.default(), folders)
    loader.overrides = dict(params or {})
    override_site = Node(None, "--param", 0, 0)
    overrides = {name: from_plain(value, Node(None, f"--param {name}", 0, 0)) for name, value in (params or {}).items()}
    tree = loader.load_file(Path(file), shown, overrides, override_site, (), 0)
    if tree is not None:
        _assign_paths(tree.root, "", KeyMap())
        tree.blackboard = initial_blackboard(tree)
        loader.diagnostics.extend(blackboard_problems(tree, set(blackboard or {})))
        loader.diagnostics.extend(entry_conflicts(tree))
        tree.warnings = reactive_warnings(tree) + scope_warnings(tree)
        tree.sources = loader.sources
    if loader.diagnostics or tree is None:
        raise InputError(loader.reported())
    return tree


class _Loader:
    def __init__(self, registry: SkillRegistry, folders: tuple[Path, ...]) -> None:
        self.diagnostics: list[Diagnostic] = []
        self.registry = registry
        self.folders = folders  # the tree's folder, then the --include-path ones
        self.nodes = 0  # nodes read so far, against MAX_NODES
        self.bytes = 0  # bytes of the included files read so far, against MAX_TREE_BYTES
        self.sources: dict[str, str] = {}  # every file read, absolute path -> sha256 (`TreeSpec.sources`)
        self.overrides: dict[str, Any] = {}  # --param name -> its value, as given
        self.override_uses: dict[tuple[str, int, int], str] = {}  # where a `${name}` took an override's value

    def error(self, node: Node, message: str) -> None:
        self.diagnostics.append(node.diag(message))

    def reported(self) -> list[Diagnostic]:
        """The diagnostics, less those that only follow from an undefined `${param}`; a bad
        `--param` value is one line naming the option, with the places that read it, however
        many leaves use it."""
        unresolved = {(d.path, d.line, d.col) for d in self.diagnostics if d.message.startswith("undefined param")}
        kept: list[Diagnostic] = []
        by_override: dict[str, list[Diagnostic]] = {}
        for d in self.diagnostics:
            if (d.path, d.line, d.col) in unresolved and not d.message.startswith("undefined param"):
                continue
            name = self.override_uses.get((d.path, d.line, d.col))
            if name is None:
                kept.append(d)
            else:
                by_override.setdefault(name, []).append(d)
        for name, uses in by_override.items():
            places = ", ".join(f"{d.path}:{d.line}:{d.col}" for d in uses)
            option = f"--param {name}={self.overrides.get(name)}"
            kept.append(Diagnostic(option, 0, 0, f"{uses[0].message} (read at {places})"))
        return kept

    # -- files -----------------------------------------------------------------------------

    def load_file(
        self, file: Path, shown: str, overrides: dict[str, Node], site: Node, stack: tuple[Path, ...], depth: int
    ) -> TreeSpec | None:
        try:
            doc = load_file(file, shown)
        except InputError as exc:
            self.diagnostics.extend(exc.diagnostics)
            return None
        self.sources[str(file.resolve())] = sha256(file)
        if not doc.is_mapping:
            self.error(doc, "a tree file is a mapping with keys pegbt, name and root")
            return None
        header = doc.value
        for key in header:
            if key not in HEADER_KEYS:
                self.error(doc.keys[key], f"unknown top-level key '{key}'{did_you_mean(key, HEADER_KEYS)}")
        for key in ("pegbt", "name", "root"):
            if key not in header:
                self.error(doc, f"missing required key '{key}'")
        version = header["pegbt"].value if "pegbt" in header else FORMAT_VERSION
        if type(version) is not int or version != FORMAT_VERSION:  # not True, not 1.0
            self.error(header["pegbt"], f"unsupported format version {header['pegbt'].value!r} (this pegbt reads 1)")
        name = self.string(header.get("name"), "name") or file.stem
        doc_text = self.string(header.get("doc"), "doc") or ""
        cell = self.string(header.get("cell"), "cell")
        params = self.params(header.get("params"), overrides, name, site)
        board = header.get("blackboard")
        if board is not None and board.is_mapping and len(board.value) > MAX_BLACKBOARD_KEYS:
            self.error(board, f"more than {MAX_BLACKBOARD_KEYS:,} blackboard keys ({len(board.value):,})")
            return None
        initial = self.mapping(board, "blackboard")
        if "root" not in header:
            return None
        root_node = self.substitute(header["root"], params)
        root = self.node(root_node, file, shown, (*stack, file.resolve()), depth)
        if root is None:
            return None
        if not root.explicit_name:
            root.name = name
        if cell is not None and (cell.endswith((".yaml", ".yml")) or "/" in cell):
            # a cell file is relative to the tree file; a bare name (`clock`, `round_hole`) stays a name
            # (a shipped tree's, beside the file itself: `pegbt:` names no folder)
            folder = str(file.parent) if shown.startswith(SHIPPED) else os.path.dirname(shown)
            cell = os.path.normpath(os.path.join(folder, cell))
        return TreeSpec(name, doc_text, shown, root, {k: v.plain() for k, v in params.items()}, initial, cell)

    def string(self, node: Node | None, key: str) -> str | None:
        if node is None:
            return None
        if not isinstance(node.value, str):
            self.error(node, f"'{key}' must be a string, got {node.value!r}")
            return None
        return node.value

    def mapping(self, node: Node | None, key: str) -> dict[str, Any]:
        if node is None or node.value is None:
            return {}
        if not node.is_mapping:
            self.error(node, f"'{key}' must be a mapping, got {node.value!r}")
            return {}
        return node.plain()

    def params(self, node: Node | None, overrides: dict[str, Node], tree: str, site: Node) -> dict[str, Node]:
        declared: dict[str, Node] = {}
        if node is not None and node.value is not None:
            if node.is_mapping:
                declared = dict(node.value)
            else:
                self.error(node, f"'params' must be a mapping, got {node.value!r}")
        for name, value in declared.items():
            if "${" in str(value.plain()):
                self.error(value, f"param '{name}' refers to a param; params take plain values")
        for name, value in overrides.items():
            if name not in declared:
                where = site.keys.get(name, value)
                self.error(where, f"tree '{tree}' has no param '{name}'{did_you_mean(name, declared)}")
            else:
                declared[name] = value
        return declared

    # -- ${name} ---------------------------------------------------------------------------

    def substitute(self, node: Node, params: dict[str, Node]) -> Node:
        """Replace `${name}` by the tree param: a whole value keeps the param's type."""
        value = node.value
        if isinstance(value, dict):
            return Node(
                {k: self.substitute(v, params) for k, v in value.items()}, node.path, node.line, node.col, node.keys
            )
        if isinstance(value, list):
            return node.with_value([self.substitute(v, params) for v in value])
        if not isinstance(value, str) or "${" not in value:
            return node
        whole = _WHOLE_REF.match(value)
        if whole:
            name = whole.group(1)
            if name in params:
                if params[name].path.startswith("--param "):  # its problems are the option's: reported once
                    self.override_uses[(node.path, node.line, node.col)] = name
                return from_plain(params[name].plain(), node)
            self.error(node, f"undefined param '${{{name}}}'{did_you_mean(name, params)}")
            return node

        def text(match: re.Match[str]) -> str:
            name = match.group(1)
            if name not in params:
                self.error(node, f"undefined param '${{{name}}}'{did_you_mean(name, params)}")
                return match.group(0)
            param = params[name].plain()
            if isinstance(param, dict | list):
                self.error(node, f"param '{name}' is not a single value and cannot sit inside a string")
            return str(param)

        return node.with_value(_REF.sub(text, value))

    # -- nodes -----------------------------------------------------------------------------

    def node(self, node: Node, file: Path, shown: str, stack: tuple[Path, ...], depth: int) -> NodeSpec | None:
        """The spec of `node`, `depth` levels below the root (includes continue the count)."""
        if self.nodes > MAX_NODES:
            return None  # reported once, at the node that passed the limit
        self.nodes += 1
        if self.nodes > MAX_NODES:
            self.error(node, f"the tree has more than {MAX_NODES:,} nodes")
            return None
        if depth >= MAX_DEPTH:
            self.error(node, f"nodes nested deeper than {MAX_DEPTH} levels")
            return None
        if not node.is_mapping:
            self.error(node, f"expected a node (a mapping with one of {', '.join(KINDS)}), got {node.value!r}")
            return None
        keys = node.value
        kinds = [k for k in keys if k in KINDS]
        for key in keys:
            if key not in KINDS and key not in MODIFIERS:
                self.error(node.keys[key], f"unknown key '{key}'{did_you_mean(key, (*KINDS, *MODIFIERS))}")
        if not kinds:
            if all(k in KINDS or k in MODIFIERS for k in keys):
                self.error(node, f"a node needs one kind key: {', '.join(KINDS)}")
            return None
        if len(kinds) > 1:
            self.error(node.keys[kinds[1]], f"a node has exactly one kind, this one has '{kinds[0]}' and '{kinds[1]}'")
            return None
        kind = kinds[0]
        if "with" in keys and kind in COMPOSITES:
            self.error(node.keys["with"], f"'with' sets parameters of skill, condition and include nodes, not {kind}")
        for modifier, kinds_allowed in _ONLY_ON.items():
            if modifier in keys and kind not in kinds_allowed:
                self.error(node.keys[modifier], f"'{modifier}' applies to {' and '.join(kinds_allowed)} nodes only")

        if kind in COMPOSITES:
            spec = self.composite(node, kind, file, shown, stack, depth)
        elif kind == "include":
            spec = self.include(node, file, shown, stack, depth)
        else:
            spec = self.leaf(node, kind)
        if spec is None:
            return None
        self.modifiers(node, spec, file, shown, stack, depth)
        return spec

    def composite(
        self, node: Node, kind: str, file: Path, shown: str, stack: tuple[Path, ...], depth: int
    ) -> NodeSpec | None:
        body = node.value[kind]
        spec = NodeSpec(kind, kind, shown, node.line, node.col)
        if kind == "switch":
            self.switch(body, spec, file, shown, stack, depth)
            return spec
        if not body.is_sequence:
            self.error(body, f"'{kind}' takes a list of child nodes, got {body.value!r}")
            return spec
        if not body.value:
            self.error(body, f"empty {kind}: it needs at least one child")
        if kind in BRANCHES and body.value and len(body.value) not in (2, 3):
            self.error(
                body, f"'{kind}' takes 2 or 3 children (condition, {_BRANCH_NAMES[kind]}), got {len(body.value)}"
            )
        for child in body.value:
            child_spec = self.node(child, file, shown, stack, depth + 1)
            if child_spec is not None:
                spec.children.append(child_spec)
        if kind == "parallel":
            self.parallel_counts(node, spec)
        return spec

    def switch(self, body: Node, spec: NodeSpec, file: Path, shown: str, stack: tuple[Path, ...], depth: int) -> None:
        """`switch: {key: K, cases: {value: node, ...}, default: node}`: the cases become the
        children in order, the default (optional) the last child."""
        if not body.is_mapping:
            self.error(body, f"'switch' takes a mapping with key, cases and default, got {body.value!r}")
            return
        for key in body.value:
            if key not in ("key", "cases", "default"):
                self.error(
                    body.keys[key], f"unknown switch key '{key}'{did_you_mean(key, ('key', 'cases', 'default'))}"
                )
        key = body.value.get("key")
        if key is None or not isinstance(key.value, str) or not key.value:
            self.error(key or body, "a switch needs 'key': the blackboard key its cases are compared with")
        else:
            spec.switch_key = key.value
        cases = body.value.get("cases")
        if cases is None or not cases.is_mapping or not cases.value:
            self.error(cases or body, "a switch needs 'cases': a mapping of values to nodes")
            return
        for value, case in cases.value.items():
            child = self.node(case, file, shown, stack, depth + 1)
            if child is not None:
                spec.cases.append(str(value))
                spec.children.append(child)
        default = body.value.get("default")
        if default is not None:
            child = self.node(default, file, shown, stack, depth + 1)
            if child is not None:
                spec.children.append(child)

    def parallel_counts(self, node: Node, spec: NodeSpec) -> None:
        """`policy: all | one` is shorthand for the counts; `success_count`/`failure_count`
        override it (BT.CPP's ParallelNode thresholds)."""
        policy = node.value.get("policy")
        if policy is not None:
            if policy.value in _POLICIES:
                spec.success_count, spec.failure_count = _POLICIES[policy.value]
            else:
                hint = did_you_mean(str(policy.value), tuple(_POLICIES))
                self.error(policy, f"parallel policy must be 'all' or 'one', got {policy.value!r}{hint}")
        children = len(spec.children)
        for name in ("success_count", "failure_count"):
            count = self.node_field(node, name)
            if count is None:
                continue
            if count == 0 or abs(count) > children + (1 if count < 0 else 0):
                self.error(node.value[name], f"{name} {count} does not fit a parallel of {children} children")
            else:
                setattr(spec, name, count)

    def node_field(self, node: Node, name: str) -> Any:
        """The checked value of modifier `name` on `node`, None when absent or wrong (reported)."""
        if name not in node.value:
            return None
        field = _MODIFIER_FIELDS.get(name) or _NODE_FIELDS[name]
        try:
            return field.coerce(node.value[name].value)
        except UnitError as exc:
            self.error(node.value[name], f"{name}: {exc}")
            return None

    def leaf(self, node: Node, kind: str) -> NodeSpec | None:
        name_node = node.value[kind]
        name = name_node.value
        spec = NodeSpec(kind, str(name), node.path, node.line, node.col)
        if not isinstance(name, str):
            self.error(name_node, f"'{kind}' takes the name of a registered {kind}, got {name!r}")
            return None
        cls = self.registry.get(name)
        if cls is None:
            same_kind = [n for n, c in self.registry.items() if c.kind == kind]
            hint = did_you_mean(name, same_kind)
            if self.registry.broken:  # the leaf may be one of theirs
                hint += "; not loaded: " + "; ".join(f"plug-in {p}: {why}" for p, why in self.registry.broken.items())
            self.error(name_node, f"unknown {kind} '{name}'{hint}")
            return None
        if cls.kind != kind:
            self.error(name_node, f"'{name}' is a {cls.kind}: write '{cls.kind}: {name}'")
            return None
        spec.leaf = cls
        args = node.value.get("with", Node({}, name_node.path, name_node.line, name_node.col))
        before = len(self.diagnostics)
        spec.params = check_mapping(args, cls.params, self.diagnostics, "parameter", name)
        for param, field in cls.params.items():  # the files parameters name are sources of the tree too
            value = spec.params.get(param)
            if field.file is not None and isinstance(value, str) and value and (found := field.file(value)).is_file():
                self.sources[str(found.resolve())] = sha256(found)
        spec.written = args.plain() if args.is_mapping else {}
        if len(self.diagnostics) > before:
            spec.leaf = None  # not checkable further: its blackboard keys may depend on parameters
        return spec

    def resolve_include(self, target: str, file: Path, shown: str) -> tuple[Path, str, bool]:
        """The file an `include:` names, how errors show it, and whether it may be read: only
        inside the tree's folder, an --include-path folder or the shipped trees, symlinks
        followed first, so that no other file of the machine is read or echoed. A relative
        name is looked up beside the including file, then in each --include-path folder."""
        if target.startswith(SHIPPED):
            relative = target.removeprefix(SHIPPED)
            path = (SHIPPED_DIR / relative).resolve()
            return path, os.path.normpath(SHIPPED + relative), path.is_relative_to(SHIPPED_DIR.resolve())
        path = (file.parent / target).resolve()
        shown_target = os.path.normpath(os.path.join(os.path.dirname(shown), target))
        if not path.exists():
            found = [p for p in ((folder / target).resolve() for folder in self.folders[1:]) if p.exists()]
            if found:
                path, shown_target = found[0], str(found[0])
        inside = any(path.is_relative_to(folder) for folder in (*self.folders, SHIPPED_DIR.resolve()))
        return path, shown_target, inside

    def include(self, node: Node, file: Path, shown: str, stack: tuple[Path, ...], depth: int) -> NodeSpec | None:
        target = node.value["include"]
        if not isinstance(target.value, str):
            self.error(target, f"'include' takes a file path, got {target.value!r}")
            return None
        path, shown_target, inside = self.resolve_include(target.value, file, shown)
        if not inside:
            self.error(
                target,
                f"include '{target.value}' is outside the folders a tree may include from "
                "(its own folder, pegbt: shipped trees, --include-path)",
            )
            return None
        if path in stack:
            names = " -> ".join(p.name for p in (*stack[stack.index(path) :], path))
            self.error(target, f"include cycle: {names}")
            return None
        problem = unreadable(path, MAX_FILE_BYTES)
        if problem == NOT_FOUND:
            self.error(target, f"include file not found: {shown_target}")
            return None
        if problem is not None:
            self.error(target, f"include {shown_target}: {problem}")
            return None
        if self.bytes > MAX_TREE_BYTES:
            return None  # reported once, at the include that passed the limit
        self.bytes += path.stat().st_size  # many includes of one big file must not add up unbounded
        if self.bytes > MAX_TREE_BYTES:
            self.error(target, f"the includes of this tree read more than {MAX_TREE_BYTES:,} bytes")
            return None
        args = node.value.get("with")
        overrides: dict[str, Node] = {}
        site = Node({}, node.path, node.line, node.col)
        if args is not None:
            if args.is_mapping:
                overrides, site = dict(args.value), args
            else:
                self.error(args, f"'with' must be a mapping of params, got {args.value!r}")
        tree = self.load_file(path, shown_target, overrides, site, stack, depth)
        if tree is None:
            return None
        root = tree.root
        if root.include is not None:
            self.error(target, f"the root of {shown_target} is itself an include: include {root.include} directly")
            return None
        root.include = shown_target
        root.include_blackboard = tree.blackboard
        return root

    def modifiers(
        self, node: Node, spec: NodeSpec, file: Path, shown: str, stack: tuple[Path, ...], depth: int
    ) -> None:
        keys = node.value
        if "name" in keys:
            name = keys["name"].value
            # '/' parts paths, '#' marks a same-named sibling (`Wait#2`), '@' a guard (`x@guard`):
            # a name holding one could give two nodes one path
            if isinstance(name, str) and name and not set(name) & set(_PATH_MARKS):
                spec.name, spec.explicit_name = name, True
            else:
                self.error(keys["name"], f"'name' must be a non-empty string without '/', '#' or '@', got {name!r}")
        if "remap" in keys:
            remap = keys["remap"]
            if remap.is_mapping and all(isinstance(v.value, str) for v in remap.value.values()):
                renaming = {k: v.value for k, v in remap.value.items()}
                # an include's remap is its scope's boundary, above the included root's own remap
                if "include" in keys:
                    spec.include_remap = renaming
                else:
                    spec.remap = renaming
            else:
                self.error(remap, "'remap' must map blackboard key names to new names")
        if "include" in keys and self.node_field(node, "share_blackboard"):
            spec.share_blackboard = True
        for kind in DECORATOR_ORDER:
            if kind not in keys:
                continue
            if kind in CONDITION_MODIFIERS:
                condition = self.node(keys[kind], file, shown, stack, depth + 1)
                if condition is not None and condition.kind != "condition":
                    self.error(keys[kind], f"a {kind} is a condition node (condition: NAME)")
                elif condition is not None:
                    spec.modifiers.append(Modifier(kind, condition, outside_scope="include" in keys))
                continue
            value = self.node_field(node, kind)
            if kind in ("retry", "repeat") and value == 0:
                self.error(keys[kind], f"{kind}: 0 is not a count: write 1 or more, or -1 for forever")
            elif value is not None and value is not False:
                spec.modifiers.append(Modifier(kind, value))


def _within(outer: KeyMap, remap: Mapping[str, str]) -> KeyMap:
    """`remap` applied first, then everything `outer` does: a remap in one scope."""
    if not remap:
        return outer
    return KeyMap({**outer.renamed, **{k: outer.name(v) for k, v in remap.items()}}, outer.scope)


def _key_map(spec: NodeSpec, outer: KeyMap) -> KeyMap:
    """The KeyMap of `spec` below a parent with `outer`. The root of an included tree opens a
    scope of its own (keys named `<include path>/<key>`) that only its include's remap crosses,
    unless the include shares the blackboard (docs/design.md, "Blackboard scopes")."""
    if spec.include is not None:
        if spec.share_blackboard:
            outer = _within(outer, spec.include_remap)
        else:
            outer = KeyMap({k: outer.name(v) for k, v in spec.include_remap.items()}, spec.path + "/")
    return _within(outer, spec.remap)


def _assign_paths(spec: NodeSpec, parent: str, outer: KeyMap) -> None:
    """Give every node a unique path and a KeyMap: its ancestors' renamings and its scope."""
    spec.path = f"{parent}/{spec.name}"
    spec.key_map = _key_map(spec, outer)
    seen: dict[str, int] = {}
    for modifier in spec.modifiers:
        if modifier.kind in CONDITION_MODIFIERS:
            condition: NodeSpec = modifier.value
            count = seen[modifier.kind] = seen.get(modifier.kind, 0) + 1
            condition.path = f"{spec.path}@{modifier.kind}" + (f"#{count}" if count > 1 else "")
            # a condition the including file wrote on the include reads the including scope
            condition.key_map = outer if modifier.outside_scope else spec.key_map
    seen = {}
    for child in spec.children:
        count = seen.get(child.name, 0) + 1
        seen[child.name] = count
        if count > 1:
            child.name = f"{child.name}#{count}"
        _assign_paths(child, spec.path, spec.key_map)


def initial_blackboard(tree: TreeSpec) -> dict[str, Any]:
    """The tree's initial blackboard: its file's values, then each included file's in its
    scope, an including file's value winning over an included one's."""
    board = dict(tree.blackboard)
    for node in tree.root.walk():
        for key, value in node.include_blackboard.items():
            board.setdefault(node.key_map.name(key), value)
    return board


def reactive_warnings(tree: TreeSpec) -> list[Diagnostic]:
    """A reactive sequence or fallback with more than one child that can stay RUNNING: each
    tick, one of them halts the other. BehaviorTree.CPP 4.10 runs it so too (it throws only with
    `ReactiveSequence::EnableException(true)`: `throw_if_multiple_running` is false by default)."""
    warnings = []
    for node in tree.root.walk():
        if node.kind in ("reactive_sequence", "reactive_fallback"):
            running = [child.path for child in node.children if child.can_stay_running()]
            if len(running) > 1:
                message = (
                    f"warning: {node.kind} {node.path} has {len(running)} children that can stay RUNNING "
                    f"({', '.join(running)}); each tick one halts the other"
                )
                warnings.append(Diagnostic(node.file, node.line, node.col, message))
    return warnings


def scope_warnings(tree: TreeSpec) -> list[Diagnostic]:
    """A leaf that reads a key with its default while only leaves in another blackboard scope
    write a key of that name: most likely a tree written for one shared blackboard, whose
    include needs a `remap` for the key to cross."""
    written: dict[str, set[str]] = {}  # declared key -> the entries leaves write it as
    for node in tree.root.walk():
        if node.leaf is not None:
            for key in node.leaf.keys_written(node.params):
                written.setdefault(key, set()).add(node.key_map.name(key))
    warnings = []
    for node in tree.root.walk():
        if node.leaf is None:
            continue
        for key in sorted(node.leaf.keys_read(node.params) & set(node.leaf.defaults)):
            entries = written.get(key, set())
            if entries and node.key_map.name(key) not in entries:
                others = ", ".join(sorted(entries))
                message = (
                    f"warning: {node.name} reads '{key}' with its default, but only other blackboard scopes "
                    f"write it ({others}); a `remap: {{{key}: {key}}}` on their include lets it cross"
                )
                warnings.append(Diagnostic(node.file, node.line, node.col, message))
    return warnings


def _shown(key: str, name: str) -> str:
    if name == key:
        return f"'{key}'"
    if name.endswith("/" + key):
        return f"'{key}' (in the blackboard scope of {name[: -len(key) - 1]})"
    return f"'{name}' (remapped from '{key}')"


def entry_conflicts(tree: TreeSpec) -> list[Diagnostic]:
    """Every leaf that reads an entry as something other than what a leaf writing it declares
    (core.entries.Entry: type, dimension, frame), at the reading leaf, naming both declarations."""
    writers: dict[str, list[tuple[NodeSpec, Entry]]] = {}  # entry -> its writers' declarations
    for node in tree.root.walk():
        if node.leaf is not None:
            for key, entry in node.leaf.entries_written(node.params).items():
                writers.setdefault(node.key_map.name(key), []).append((node, entry))
    problems = []
    for node in tree.root.walk():
        if node.leaf is None:
            continue
        for key, entry in sorted(node.leaf.entries_read(node.params).items()):
            name = node.key_map.name(key)
            for writer, written in writers.get(name, []):
                if writer is not node and entry.conflict(written):
                    message = (
                        f"{node.name} reads {_shown(key, name)} as {entry.meaning()}, but {writer.name} "
                        f"({writer.file}:{writer.line}) writes it as {written.meaning()}"
                    )
                    problems.append(Diagnostic(node.file, node.line, node.col, message))
                    break
    return problems


def blackboard_problems(
    tree: TreeSpec, initialised: AbstractSet[str], written_by: Mapping[str, AbstractSet[str]] | None = None
) -> list[Diagnostic]:
    """Every leaf (and switch) that reads a blackboard key nothing writes or initialises.
    `written_by` (node path -> declared keys it writes) stands in for the nodes of those
    paths and everything below them, as a test substitution does."""
    replaced = dict(written_by or {})

    def stood_in(node: NodeSpec) -> bool:
        return any(node.path == p or node.path.startswith((p + "/", p + "@")) for p in replaced)

    nodes = [n for n in tree.root.walk() if not stood_in(n)]
    known = set(initialised) | set(tree.blackboard)
    for node in tree.root.walk():
        if node.path in replaced:
            known |= {node.key_map.name(k) for k in replaced[node.path]}
    writers: dict[str, set[str]] = {}  # entry -> paths of the leaves that write it
    for node in nodes:
        if node.leaf is not None:
            for key in node.leaf.keys_written(node.params):
                writers.setdefault(node.key_map.name(key), set()).add(node.path)
    problems = []
    for node in nodes:
        reads = set(node.leaf.keys_read(node.params) - set(node.leaf.defaults)) if node.leaf is not None else set()
        if node.kind == "switch" and node.switch_key:
            reads.add(node.switch_key)
        for key in sorted(reads):
            name = node.key_map.name(key)
            # a leaf that reads what only it writes (`attempts += 1`) reads nothing the first time
            if name not in known and not writers.get(name, set()) - {node.path}:
                message = f"{node.name} reads blackboard key {_shown(key, name)}, but nothing writes or initialises it"
                problems.append(Diagnostic(node.file, node.line, node.col, message))
    return problems
