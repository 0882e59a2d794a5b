"""The tree of a batch as an SVG picture for `pegbt report RESULTS --out report.html`: one row per
node, indented by depth like `pegbt show`, each node's box coloured by how its activations ended
over the batch (green succeeded, red failed, amber halted, grey never started), with a bar of
those shares and its counts and mean time beside it. Laid out here, row by row, so the report
needs no Graphviz and the picture has the node order `pegbt show --paths` prints.

The tree comes from the tree file when it is still the one the batch ran (its sha256 matches the
results' config), so nodes that never started are shown too; otherwise from the node paths the
results hold. Each node's group has the id `node_id(path)`, for links from the failures."""

from __future__ import annotations

import html
from collections import Counter
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from pegbt.trees.results.summary import StageRow

if TYPE_CHECKING:
    from pegbt.trees.engine.spec import NodeSpec

ROW = 30  # px per node
INDENT = 22  # px per level of depth
CHAR = 7.3  # px: the width of a character of the 12 px monospace font the boxes use
PAD = 8  # px inside a box, either side of its text
BAR = 90  # px: the width of the outcome bar
# the outcomes a node's activation ends with (trees/results/result.py Stage.status), as drawn
OUTCOMES = (("SUCCESS", "success", "#4daf4a"), ("FAILURE", "failure", "#e41a1c"), ("INVALID", "halted", "#ff9f1c"))
UNFINISHED = ("RUNNING", "unfinished", "#8da0cb")  # the episode ended with it running
NEVER = "#eeeeee"
SYMBOLS = {
    "sequence": "→",
    "fallback": "?",
    "reactive_sequence": "→*",
    "reactive_fallback": "?*",
    "parallel": "⇉",
    "condition": "◇",
}


@dataclass
class TreeNode:
    """A node to draw: its path, kind ('' where only the path is known) and children; a guard
    or precondition (`/a/b@guard`) hangs under the node it guards, `modifier` naming it."""

    path: str
    kind: str = ""
    modifier: str = ""
    condition: str = ""  # a guard's or precondition's node name, where the tree file gives it
    decorators: str = ""  # `[retry 3] [timeout 2 s]`, where the tree file gives them
    children: list[TreeNode] = field(default_factory=list)

    @property
    def name(self) -> str:
        if self.modifier:
            return f"@{self.modifier} {self.condition}".rstrip()
        return self.path.rsplit("/", 1)[-1]

    def walk(self, depth: int = 0) -> Iterator[tuple[TreeNode, int]]:
        yield self, depth
        for child in self.children:
            yield from child.walk(depth + 1)


def from_spec(spec: NodeSpec) -> TreeNode:
    """The drawing of a loaded tree's node, its guards and preconditions first."""
    from pegbt.trees.cli.show import modifier_label
    from pegbt.trees.engine.spec import CONDITION_MODIFIERS

    decorators = " ".join(modifier_label(m) for m in spec.modifiers if m.kind not in CONDITION_MODIFIERS)
    node = TreeNode(spec.path, spec.kind, decorators=decorators)
    for modifier in spec.modifiers:
        if modifier.kind in CONDITION_MODIFIERS:
            guard = from_spec(modifier.value)
            guard.modifier, guard.condition = modifier.kind, modifier.value.name
            node.children.append(guard)
    node.children += [from_spec(child) for child in spec.children]
    return node


def _parent(path: str) -> tuple[str, str]:
    """(parent path, modifier): `/a/b@guard` hangs under `/a/b` as its guard, `/a/b` under `/a`."""
    head, _, last = path.rpartition("/")
    if "@" in last:
        owner, _, modifier = last.partition("@")
        return f"{head}/{owner}", modifier
    return head, ""


def from_paths(paths: Sequence[str]) -> TreeNode | None:
    """A tree of the node paths alone (what results hold), in the order given; a parent that
    never appears itself (a path cut short) is made up from its children's paths."""
    nodes: dict[str, TreeNode] = {}
    roots: list[TreeNode] = []

    def node(path: str) -> TreeNode:
        if path in nodes:
            return nodes[path]
        parent, modifier = _parent(path)
        made = nodes[path] = TreeNode(path, modifier=modifier, kind="condition" if modifier else "")
        if parent:
            node(parent).children.append(made)
        else:
            roots.append(made)
        return made

    for path in paths:
        node(path)
    return roots[0] if len(roots) == 1 else None


def node_id(path: str) -> str:
    """An HTML id for a node path: ids may hold any character but spaces, and a fragment any
    but a few that are escaped here, so the path stays readable in the address bar."""
    return "node:" + "".join(c if c.isalnum() or c in "/@_-." else f"~{ord(c):x}" for c in path)


def _colour(outcomes: Counter[str]) -> str:
    """The box colour: the outcome most activations had; grey when it never started."""
    if not outcomes:
        return NEVER
    common = max((*OUTCOMES, UNFINISHED), key=lambda o: outcomes.get(o[0], 0))
    return common[2] + "55"  # translucent: the text on it stays black


def render_svg(root: TreeNode, rows: Mapping[str, StageRow], failures: Mapping[str, str] | None = None) -> str:
    """The tree `root` as an SVG element, with each node's StageRow (`rows`, by path; a node
    absent there never started); `failures` maps a node path to the anchor of its row in the
    failures table, linked from its box."""
    drawn = list(root.walk())
    failures = failures or {}
    name_width = max(depth * INDENT + PAD * 2 + CHAR * len(_label(node)) for node, depth in drawn)
    stats_x = name_width + 16
    width = int(stats_x + BAR + 16 + CHAR * 44)
    height = ROW * len(drawn) + 8
    parts = [
        f'<svg xmlns="http://www.w3.org/2000/svg" class="tree" width="{width}" height="{height}" '
        f'viewBox="0 0 {width} {height}" role="img" aria-label="the behaviour tree, with its outcomes">',
    ]
    place: dict[str, tuple[float, float]] = {}  # path -> (x of the box, y of the row's middle)
    for index, (node, depth) in enumerate(drawn):
        place[node.path] = (depth * INDENT + 4, index * ROW + ROW / 2 + 4)
    for node, _depth in drawn:  # elbows from a parent down to each child, under the boxes
        x0, y0 = place[node.path]
        for child in node.children:
            x1, y1 = place[child.path]
            dash = ' stroke-dasharray="3 2"' if child.modifier else ""
            parts.append(f'<path d="M{x0 + 8:.0f},{y0 + 9:.0f} V{y1:.0f} H{x1:.0f}" fill="none" stroke="#999"{dash}/>')
    for node, _depth in drawn:
        parts.append(_node(node, place[node.path], rows.get(node.path), stats_x, failures.get(node.path)))
    parts.append("</svg>")
    return "\n".join(parts)


def _label(node: TreeNode) -> str:
    symbol = SYMBOLS.get(node.kind, "")
    return " ".join(filter(None, (symbol, node.name, node.decorators)))


def _node(node: TreeNode, at: tuple[float, float], row: StageRow | None, stats_x: float, failure: str | None) -> str:
    e = html.escape
    x, y = at
    label = _label(node)
    outcomes = row.outcomes if row is not None else Counter()
    box = PAD * 2 + CHAR * len(label)
    dash = "" if row is not None else ' stroke-dasharray="4 3"'
    tip = [node.path]
    if row is None:
        tip.append("never started in this batch")
        stats = "never started"
    else:
        counts = ", ".join(f"{word} {outcomes.get(key, 0)}" for key, word, _ in (*OUTCOMES, UNFINISHED))
        tip.append(f"started in {row.episodes} episode(s); activations: {counts}; mean {row.mean_s:.3f} s")
        shown = [f"{word} {outcomes[key]}" for key, word, _ in (*OUTCOMES, UNFINISHED) if outcomes.get(key)]
        stats = f"{' · '.join(shown)} · {row.mean_s:.3f} s · {row.episodes} ep."
    parts = [
        f'<g id="{e(node_id(node.path))}" class="node">',
        f"<title>{e(chr(10).join(tip))}</title>",
        f'<rect class="box" x="{x:.0f}" y="{y - 10:.0f}" width="{box:.0f}" height="20" rx="4" '
        f'fill="{_colour(outcomes)}" stroke="#555"{dash}/>',
        f'<text x="{x + PAD:.0f}" y="{y + 4:.0f}">{e(label)}</text>',
    ]
    total = sum(outcomes.values())
    left = stats_x
    for key, word, colour in (*OUTCOMES, UNFINISHED):  # the bar: each outcome's share of activations
        if outcomes.get(key):
            share = BAR * outcomes[key] / total
            parts.append(
                f'<rect x="{left:.1f}" y="{y - 6:.0f}" width="{share:.1f}" height="12" fill="{colour}">'
                f"<title>{word} {outcomes[key]}</title></rect>"
            )
            left += share
    parts.append(f'<rect x="{stats_x}" y="{y - 6:.0f}" width="{BAR}" height="12" fill="none" stroke="#bbb"/>')
    if failure:  # the node a failure reason names: to its row of the failures table
        stats += " · failures ↓"
    text = f'<text class="stats" x="{stats_x + BAR + 8}" y="{y + 4:.0f}">{e(stats)}</text>'
    parts += [f'<a href="#{e(failure)}">{text}</a>' if failure else text, "</g>"]
    return "\n".join(parts)
