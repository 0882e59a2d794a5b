"""The tree in the batch report (`trees/results/tree_svg.py`): every node of the tree file drawn with its
outcomes, one that never started too; a failure's node linked both ways; the fallback branches;
the tree made from the results' paths when the file changed; integer episode axes and stage
names short enough to read."""

from __future__ import annotations

import re
from collections import Counter
from html.parser import HTMLParser
from pathlib import Path

from pegbt.trees.cli.main import main
from pegbt.trees.results.batch_report import histogram_figure, short_names
from pegbt.trees.results.result import EpisodeResult
from pegbt.trees.results.summary import StageRow
from pegbt.trees.results.tree_svg import NEVER, OUTCOMES, from_paths, node_id, render_svg

GIVE_UP = (Path(__file__).parent / "reports" / "give_up.yaml").read_text()
ROOT_PATH = "/give_up_demo"
GIVE_UP_PATH = f"{ROOT_PATH}/wait_or_give_up/give_up"
COLOUR = {key: colour for key, _, colour in OUTCOMES}


class _Tree(HTMLParser):
    """The SVG nodes of a page (id -> box fill, dashed or not, text), its links and row ids."""

    def __init__(self) -> None:
        super().__init__()
        self.svgs = 0
        self.nodes: dict[str, dict[str, str]] = {}
        self.links: dict[str, list[str]] = {}  # href -> ids of the SVG node or table row it is in
        self.rows: list[str] = []
        self._node = ""
        self._row = ""

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        found = {k: v or "" for k, v in attrs}
        if tag == "svg":
            self.svgs += 1
        elif tag == "g" and found.get("class") == "node":
            self._node = found["id"]
            self.nodes[self._node] = {"text": ""}
        elif tag == "rect" and found.get("class") == "box":
            self.nodes[self._node].update(fill=found["fill"], dashed=str("stroke-dasharray" in found))
        elif tag == "tr":
            self._row = found.get("id", "")
            if self._row:
                self.rows.append(self._row)
        elif tag == "a" and found["href"].startswith(("#node:", "#failure")):
            self.links.setdefault(found["href"], []).append(self._node or self._row)

    def handle_endtag(self, tag: str) -> None:
        if tag == "g":
            self._node = ""
        elif tag == "tr":
            self._row = ""

    def handle_data(self, data: str) -> None:
        if self._node:
            self.nodes[self._node]["text"] += data


def _run(tmp_path: Path) -> tuple[Path, Path]:
    tree = tmp_path / "give_up.yaml"
    tree.write_text(GIVE_UP)
    results = tmp_path / "r.json"
    assert main(["run", str(tree), "--episodes", "2", "--json", str(results), "--quiet"]) == 0
    return tree, results


def _tree_of(page: Path) -> _Tree:
    parsed = _Tree()
    parsed.feed(page.read_text(encoding="utf-8"))
    return parsed


def test_the_report_draws_every_node_with_its_outcomes_and_links_failures_to_their_node(tmp_path) -> None:
    _, results = _run(tmp_path)
    page = tmp_path / "r.html"
    assert main(["report", str(results), "--out", str(page)]) == 0
    tree = _tree_of(page)
    assert tree.svgs == 1
    names = ["", "/first", "/wait_or_give_up", "/wait_or_give_up/slow", "/wait_or_give_up/give_up", "/never"]
    assert list(tree.nodes) == [node_id(ROOT_PATH + name) for name in names]  # in the tree file's order
    first, give_up, never = (
        tree.nodes[node_id(ROOT_PATH + n)] for n in ("/first", "/wait_or_give_up/give_up", "/never")
    )
    assert first["fill"].startswith(COLOUR["SUCCESS"]) and "success 2" in first["text"] and "2 ep." in first["text"]
    assert give_up["fill"].startswith(COLOUR["FAILURE"]) and "failure 2" in give_up["text"]
    assert "slow [timeout 0.2 s]" in tree.nodes[node_id(f"{ROOT_PATH}/wait_or_give_up/slow")]["text"]
    assert never["fill"] == NEVER and never["dashed"] == "True" and "never started" in never["text"]
    # the failures table names the node and links to its box; the box links back to the row
    assert tree.rows == ["failure-0"]
    assert tree.links[f"#{node_id(GIVE_UP_PATH)}"] == ["", "failure-0"]  # the fallbacks table, the failure
    assert tree.links["#failure-0"] == [node_id(GIVE_UP_PATH)]
    text = page.read_text()
    assert '<h2 id="fallbacks">Fallback branches entered</h2>' in text and "gave up after the timeout" in text


def test_a_tree_file_changed_since_the_run_is_drawn_from_the_results_paths(tmp_path) -> None:
    tree_file, results = _run(tmp_path)
    tree_file.write_text(GIVE_UP.replace("name: never", "name: renamed"))
    page = tmp_path / "r.html"
    assert main(["report", str(results), "--out", str(page)]) == 0
    tree = _tree_of(page)
    assert node_id(f"{ROOT_PATH}/never") not in tree.nodes and node_id(f"{ROOT_PATH}/renamed") not in tree.nodes
    assert node_id(GIVE_UP_PATH) in tree.nodes
    assert "the tree file is not the one the batch ran" in page.read_text()


def test_paths_alone_make_a_tree_with_guards_under_their_node() -> None:
    root = from_paths(["/a", "/a@guard", "/a/b/c", "/a/d"])
    assert root is not None
    walked = [(node.path, node.name, depth) for node, depth in root.walk()]
    assert walked == [("/a", "a", 0), ("/a@guard", "@guard", 1), ("/a/b", "b", 1), ("/a/b/c", "c", 2), ("/a/d", "d", 1)]
    assert from_paths(["/a", "/b"]) is None  # two roots: not one tree
    halted = StageRow("/a/d", 3, 0.5, Counter({"INVALID": 2, "SUCCESS": 1}))
    svg = render_svg(root, {"/a/d": halted})
    assert "success 1 · halted 2 · 0.500 s · 3 ep." in svg
    assert len(re.findall(r'stroke-dasharray="3 2"', svg)) == 1  # the guard's edge, dashed


def test_episode_axes_count_in_whole_episodes_and_stage_names_are_short() -> None:
    episodes = [EpisodeResult(seed, "SUCCESS", "", 1.0 + 0.3 * seed, 0.1, peak_force_n=5.0 + seed) for seed in range(3)]
    fig = histogram_figure(episodes)
    for ax in fig.axes:
        ticks = ax.get_yticks()
        assert len(ticks) >= 2 and all(float(t).is_integer() for t in ticks)
    names = short_names(["/t", "/t@guard", "/t/x/Align", "/t/y/Align", "/t/x/Fit"])
    assert names == {
        "/t": "t",
        "/t@guard": "t@guard",
        "/t/x/Align": "x/Align",
        "/t/y/Align": "y/Align",
        "/t/x/Fit": "Fit",
    }
