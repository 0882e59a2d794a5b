"""`pegbt report RESULTS --out report.html|.md`: the page's sections, tables and figures (every
one an embedded PNG), links to episode plots that exist; a sweep's heat map; the Wilson interval;
and which input goes with which output."""

from __future__ import annotations

import base64
import json
from html.parser import HTMLParser
from pathlib import Path

import pytest

from pegbt.trees.cli.main import main
from pegbt.trees.results.summary import wilson

ROOT = Path(__file__).resolve().parents[2]
TREE = str(ROOT / "trees" / "round_hole_insertion.yaml")
LOGIC = str(ROOT / "examples" / "logic.yaml")
PNG = b"\x89PNG\r\n\x1a\n"


class _Page(HTMLParser):
    """What a test checks of a page: headings by id, tables, images, links."""

    def __init__(self) -> None:
        super().__init__()
        self.sections: list[str] = []
        self.images: list[str] = []
        self.links: list[str] = []
        self.tables = 0
        self.title = ""
        self._in_title = False

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        found = dict(attrs)
        if tag == "h2":
            self.sections.append(found["id"] or "")
        elif tag == "img":
            self.images.append(found["src"] or "")
        elif tag == "a" and not (found["href"] or "").startswith("#"):
            self.links.append(found["href"] or "")
        elif tag == "table":
            self.tables += 1
        self._in_title = tag == "title" and not self.title  # the page's, not an SVG element's tooltip

    def handle_data(self, data: str) -> None:
        if self._in_title:
            self.title += data


def _page(path: Path) -> _Page:
    page = _Page()
    page.feed(path.read_text(encoding="utf-8"))
    return page


def _is_png(src: str) -> bool:
    prefix = "data:image/png;base64,"
    return src.startswith(prefix) and base64.b64decode(src[len(prefix) :]).startswith(PNG)


def test_a_physics_batch_report_has_every_section_and_figure_and_links_episode_plots(tmp_path) -> None:
    results, trace, html = tmp_path / "r.json", tmp_path / "run.jsonl", tmp_path / "report.html"
    run = ["run", TREE, "--episodes", "2", "--cell-param", "time_limit=2 s", "--json", str(results)]
    assert main([*run, "--trace", str(trace), "--quiet"]) == 0
    assert main(["report", str(results), "--out", str(html)]) == 0
    page = _page(html)
    assert page.title == "pegbt report: round_hole_insertion.yaml on round_hole"
    assert page.sections == ["configuration", "success", "histograms", "tree", "stages", "failures", "episodes"]
    assert page.tables >= 4 and len(page.images) == 2 and all(map(_is_png, page.images))
    assert len(page.links) == 2  # both episodes traced, both plotted
    assert all((tmp_path / link).read_bytes().startswith(PNG) for link in page.links)
    text = html.read_text()
    assert "95 % Wilson interval" in text and "time limit 2 s reached" in text and "/insertion/Touch" in text
    md = tmp_path / "report.md"
    assert main(["report", str(results), "--out", str(md)]) == 0
    lines = md.read_text().splitlines()
    assert [line for line in lines if line.startswith("## ")] == [
        "## Configuration",
        "## Success",
        "## Time and force",
        "## Tree",
        "## Time per stage",
        "## Failures",
        "## Episodes",
    ]
    assert sum(line.startswith("![") and _is_png(line.split("](", 1)[1].rstrip(")")) for line in lines) == 2
    svg = next(line for line in lines if line.startswith("![the tree"))  # Markdown has the tree as a picture
    uri = svg.split("](", 1)[1].rstrip(")").removeprefix("data:image/svg+xml;base64,")
    assert "/insertion/SpiralSearch" in base64.b64decode(uri).decode()


def test_a_sweep_report_shows_the_success_rate_over_the_grid(tmp_path) -> None:
    results, html = tmp_path / "sweep.json", tmp_path / "sweep.html"
    grid = ["--grid", "time_limit=[0.5, 5]", "--grid", "control_period=[8 ms, 16 ms]"]
    assert main(["sweep", LOGIC, *grid, "--episodes", "2", "--json", str(results), "--quiet"]) == 0
    assert main(["report", str(results), "--out", str(html)]) == 0
    page = _page(html)
    assert "sweep" in page.sections and len(page.images) == 3 and all(map(_is_png, page.images))
    text = html.read_text()
    assert "success rate over time_limit and control_period" in text
    assert "No trace" in text and not page.links  # nothing to link without a trace
    one = tmp_path / "one.json"
    assert main(["sweep", LOGIC, "--grid", "time_limit=[0.5, 5, 50]", "--json", str(one), "--quiet"]) == 0
    assert main(["report", str(one), "--out", str(tmp_path / "one.html")]) == 0
    assert "success rate over time_limit" in (tmp_path / "one.html").read_text()


def test_a_report_of_a_batch_that_broke_off_says_so(tmp_path) -> None:
    results = tmp_path / "r.json"
    assert main(["run", LOGIC, "--episodes", "3", "--json", str(results), "--quiet"]) == 0
    whole = json.loads(results.read_text())
    lines = [{"type": "config", "config": whole["config"]}, {"type": "episode", "episode": whole["episodes"][0]}]
    Path(f"{results}.partial.jsonl").write_text("".join(json.dumps(line) + "\n" for line in lines))
    results.unlink()
    assert main(["report", f"{results}.partial.jsonl", "--out", str(tmp_path / "r.html")]) == 0
    assert "1 of 3 episodes finished" in (tmp_path / "r.html").read_text()


def test_each_input_goes_with_its_output(tmp_path, capsys) -> None:
    results, trace = tmp_path / "r.json", tmp_path / "t.jsonl"
    assert main(["run", LOGIC, "--json", str(results), "--trace", str(trace), "--quiet"]) == 0
    assert main(["report", str(results), "--out", str(tmp_path / "x.png")]) == 2
    assert "a results file: its report is --out FILE.html or FILE.md" in capsys.readouterr().err
    assert main(["report", str(trace), "--out", str(tmp_path / "x.html")]) == 2
    assert "not a results file" in capsys.readouterr().err
    (tmp_path / "d.html").mkdir()
    assert main(["report", str(results), "--out", str(tmp_path / "d.html")]) == 2
    assert "--out: is a directory" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("successes", "n", "low", "high"), [(0, 10, 0.0, 0.2775), (5, 10, 0.2366, 0.7634), (10, 10, 0.7225, 1.0)]
)
def test_the_wilson_interval(successes, n, low, high) -> None:
    assert wilson(successes, n) == pytest.approx((low, high), abs=1e-4)
