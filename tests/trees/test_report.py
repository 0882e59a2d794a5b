"""`pegbt report`: a trace turned into a plot, and clear errors for traces it cannot plot."""

from __future__ import annotations

import itertools
import json
from pathlib import Path

import matplotlib.image
import numpy as np

from pegbt.trees.cli.main import main
from pegbt.trees.results.trace_plot import read_episode, read_trace, span_labels, stage_spans

ROOT = Path(__file__).resolve().parents[2]
TREE = str(ROOT / "trees" / "round_hole_insertion.yaml")


def test_a_physics_trace_plots_with_the_stages_shaded(tmp_path) -> None:
    trace, png = tmp_path / "run.jsonl", tmp_path / "run.png"
    args = ["run", TREE, "--seed", "1", "--quiet", "--trace", str(trace), "--cell-param", "time_limit=2.5 s"]
    assert main(args) == 0  # ends on the time limit half-way: enough stages to shade
    statuses, samples = read_trace(trace)
    assert samples and {"t", "wrench", "tcp", "depth"} <= set(samples[0])
    spans = stage_spans(statuses)
    assert [s.path for s in spans][:2] == ["/insertion/ApproachHole", "/insertion/Touch"]
    assert all(a.end <= b.start + 1e-9 for a, b in itertools.pairwise(spans))  # in sequence
    assert main(["report", str(trace), "--out", str(png)]) == 0
    pixels = matplotlib.image.imread(png)
    assert pixels.shape[0] > 300 and np.ptp(pixels[..., :3]) > 0.2
    holes = read_episode(trace).holes  # the true hole and the perceived one, from the first sample on
    assert holes[0]["t"] == 0.0 and {"true", "perceived"} <= set(holes[0])
    offset = np.subtract(holes[0]["perceived"], holes[0]["true"])
    assert 0 < np.linalg.norm(offset[:2]) < 0.01  # round_hole's perception error: a few mm, never none


def test_tracing_changes_no_episode(tmp_path) -> None:
    """The trace's records (hole records too) only read the episode: results are the same with it."""
    runs = []
    for traced in (False, True):
        out = tmp_path / f"r{traced}.json"
        args = ["run", TREE, "--seed", "3", "--quiet", "--json", str(out), "--cell-param", "time_limit=1.5 s"]
        assert main(args + (["--trace", str(tmp_path / "t.jsonl")] if traced else [])) == 0
        (episode,) = json.loads(out.read_text())["episodes"]
        episode.pop("wall_time_s")
        runs.append(episode)
    assert runs[0] == runs[1]


def test_traces_it_cannot_plot_are_input_errors(tmp_path, capsys) -> None:
    assert main(["report", str(tmp_path / "missing.jsonl"), "--out", str(tmp_path / "x.png")]) == 2
    assert "missing.jsonl: file not found" in capsys.readouterr().err
    logic = tmp_path / "logic.jsonl"
    assert main(["run", str(ROOT / "examples" / "logic.yaml"), "--quiet", "--trace", str(logic)]) == 0
    assert main(["report", str(logic), "--out", str(tmp_path / "x.png")]) == 2
    assert "no sensor samples" in capsys.readouterr().err


def _write_retried_trace(path: Path) -> Path:
    """A search tried twice, 0.5 s each, a hole record at the start and one when the search
    looked again and its perceived hole moved 1 mm."""
    records: list[dict] = [{"type": "run", "tree": "trees/t.yaml", "cell": "round_hole"}]
    hole = {"type": "hole", "seed": 4, "true": [0.5, 0.0, 0.1]}
    records.append({**hole, "t": 0.0, "perceived": [0.502, 0.0, 0.1]})
    for visit, start in enumerate((0.0, 0.5)):
        records.append(
            {"type": "status", "seed": 4, "t": start, "path": "/t/Search", "old": "INVALID", "new": "RUNNING"}
        )
        records += [
            {
                "type": "sample",
                "seed": 4,
                "t": start + k * 0.01,
                "wrench": [0] * 6,
                "depth": 0.0,
                "tcp": [0.5 + 0.001 * np.cos(k / 8), 0.001 * np.sin(k / 8) + 0.001 * visit, 0.1],
            }
            for k in range(50)
        ]
        records.append(
            {"type": "status", "seed": 4, "t": start + 0.5, "path": "/t/Search", "old": "RUNNING", "new": "FAILURE"}
        )
    records.insert(-52, {**hole, "t": 0.5, "perceived": [0.501, 0.0, 0.1]})
    path.write_text("".join(json.dumps(r) + "\n" for r in records))
    return path


def test_a_retry_is_told_apart_and_the_tip_path_marks_both_holes(tmp_path) -> None:
    from pegbt.trees.results.trace_plot import report_figure

    trace = _write_retried_trace(tmp_path / "t.jsonl")
    spans = stage_spans(read_episode(trace).statuses, "/t/*")
    assert [(s.visit, s.start) for s in spans] == [(1, 0.0), (2, 0.5)]
    assert span_labels(spans) == ["Search #1", "Search #2"]
    fig = report_figure(trace, stages="/t/*")
    force, _, _, path = fig.axes
    assert [t.get_text() for t in force.texts] == ["Search #1", "Search #2"]
    styles = {line.get_linestyle() for line in path.get_lines() if len(line.get_xdata()) > 10}
    assert {"-", "--"} <= styles  # the first visit solid, the retry dashed
    assert [t.get_text() for t in path.texts] == ["#2"]  # where the retry began
    legend = [t.get_text() for t in path.get_legend().get_texts()]
    assert legend == ["start", "end", "true hole", "perceived hole", "perceived 1.00 mm off"]  # the last look's
    perceived = next(line for line in path.get_lines() if line.get_label() == "perceived hole")
    assert list(perceived.get_xdata()) == [501.0]  # where the episode ended, in mm


def _write_trace(path: Path, with_episode_record: bool = True) -> Path:
    """A small trace of a search: /t/Touch lasts no time at all, /t/Search spirals for 1 s."""
    records: list[dict] = [{"type": "run", "tree": "trees/t.yaml", "cell": "round_hole"}]

    def status(t: float, node: str, old: str, new: str, reason: str = "") -> None:
        records.append({"type": "status", "seed": 4, "t": t, "path": node, "old": old, "new": new, "reason": reason})

    status(0.0, "/t", "INVALID", "RUNNING")
    status(0.0, "/t/Touch", "INVALID", "RUNNING")
    status(0.0, "/t/Touch", "RUNNING", "SUCCESS")
    status(0.0, "/t/Search", "INVALID", "RUNNING")
    for k in range(126):
        t = k * 0.008
        angle, radius = 12 * t, 0.002 * t
        tcp = [0.5 + radius * np.cos(angle), radius * np.sin(angle), 0.1]
        records.append({"type": "sample", "seed": 4, "t": t, "wrench": [0, 0, 5, 0, 0, 0], "tcp": tcp, "depth": 0.0})
    status(1.0, "/t/Search", "RUNNING", "FAILURE", "no hole within 2 mm of the perceived one")
    status(1.0, "/t", "RUNNING", "FAILURE", "no hole within 2 mm of the perceived one")
    if with_episode_record:
        reason = "/t/Search: no hole within 2 mm of the perceived one"
        records.append({"type": "episode", "seed": 4, "status": "FAILURE", "reason": reason, "tree_status": "FAILURE"})
    path.write_text("".join(json.dumps(r) + "\n" for r in records))
    return path


def test_the_report_names_the_episode_and_shows_zero_length_stages_and_the_tip_path(tmp_path) -> None:
    from matplotlib.colors import to_rgba

    from pegbt.trees.results.trace_plot import report_figure

    fig = report_figure(_write_trace(tmp_path / "t.jsonl"))
    assert fig._suptitle.get_text() == (
        "t.yaml on round_hole, seed 4: FAILURE\n/t/Search: no hole within 2 mm of the perceived one"
    )
    force, _, _, path = fig.axes
    touch = [line for line in force.get_lines() if list(line.get_xdata()) == [0.0, 0.0]]
    assert len(touch) == 1  # the zero-length stage is a line at its time, in its own colour
    label = next(text for text in force.texts if text.get_text() == "Touch")
    assert to_rgba(touch[0].get_color()) == to_rgba(label.get_color())
    assert path.get_xlabel() == "tip x (mm, world)"
    xs = np.concatenate([line.get_xdata() for line in path.get_lines()])
    assert np.ptp(xs) > 2.5  # the spiral, in mm: 2 mm out and back across
    # a trace written without episode records: the tree's own word
    fig = report_figure(_write_trace(tmp_path / "old.jsonl", with_episode_record=False))
    assert fig._suptitle.get_text().startswith("t.yaml on round_hole, seed 4: tree FAILURE\nno hole within 2 mm")


def test_a_stages_glob_that_matches_nothing_is_exit_2(tmp_path, capsys) -> None:
    trace = _write_trace(tmp_path / "t.jsonl")
    assert main(["report", str(trace), "--out", str(tmp_path / "x.png"), "--stages", "*/S[0-9]_*"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{trace}: --stages '*/S[0-9]_*' matches no node of episode seed 4; its nodes: /t, ")
    assert not (tmp_path / "x.png").exists()
    assert main(["report", str(trace), "--out", str(tmp_path / "x.png"), "--stages", "*/Sea*"]) == 0


def test_pegbt_run_ends_each_episode_of_a_trace_with_its_verdict(tmp_path) -> None:
    trace = tmp_path / "run.jsonl"
    logic = str(ROOT / "examples" / "logic.yaml")
    assert (
        main(["run", logic, "--episodes", "2", "--quiet", "--trace", str(trace), "--cell-param", "time_limit=1"]) == 0
    )
    ends = [r for r in map(json.loads, trace.read_text().splitlines()) if r["type"] == "episode"]
    assert ends == [
        {
            "type": "episode",
            "seed": s,
            "status": "FAILURE",
            "reason": "time limit 1 s reached",
            "tree_status": "RUNNING",
            "sim_time_s": 1.0,
        }
        for s in (0, 1)
    ]


LOGIC = str(ROOT / "examples" / "logic.yaml")


def test_a_sweeps_trace_is_reported_one_combination_at_a_time(tmp_path, capsys) -> None:
    trace = tmp_path / "sweep.jsonl"
    grid = ["--grid", "time_limit=[0.5, 5]", "--grid", "control_period=[8 ms, 16 ms]"]
    assert main(["sweep", LOGIC, "--cell", "round_hole", *grid, "--trace", str(trace), "--quiet"]) == 0
    capsys.readouterr()
    for out in ("x.btlog", "x.png"):
        assert main(["report", str(trace), "--out", str(tmp_path / out)]) == 2
        (line,) = capsys.readouterr().err.splitlines()
        assert "a sweep's trace: --point 0 to 3 names the combination" in line
        assert main(["report", str(trace), "--out", str(tmp_path / out), "--point", "4"]) == 2
        assert "(got 4)" in capsys.readouterr().err
        assert main(["report", str(trace), "--out", str(tmp_path / out), "--point", "3"]) == 0
    episode = read_episode(trace, point=1)
    times = [r["t"] for r in episode.statuses]
    assert times == sorted(times) and {r.get("point") for r in episode.statuses} == {1}
    assert main(["render", str(trace), "-o", str(tmp_path / "x.gif"), "--point", "9"]) == 2
    assert "(got 9)" in capsys.readouterr().err


def test_a_point_is_a_place_in_the_grid(tmp_path, capsys) -> None:
    for command in (["report", "t.jsonl", "--out", "x.png"], ["render", "t.jsonl", "-o", "x.gif"]):
        try:
            main([*command, "--point", "-1"])
        except SystemExit as exit:
            assert exit.code == 2
        assert "a place in the grid is at least 0" in capsys.readouterr().err


def test_a_results_file_for_a_btlog_is_told_where_its_report_goes(tmp_path, capsys) -> None:
    results = tmp_path / "r.json"
    assert main(["run", LOGIC, "--quiet", "--json", str(results)]) == 0
    capsys.readouterr()
    assert main(["report", str(results), "--out", str(tmp_path / "x.btlog")]) == 2
    (line,) = capsys.readouterr().err.splitlines()
    assert "a results file: its report is --out FILE.html or FILE.md" in line


def test_a_run_trace_reports_every_way(tmp_path, capsys) -> None:
    """The round trip through the CLI: a trace (either form) of `pegbt run` reads back as a
    plot, a .btlog and a recording."""
    for name in ("t.jsonl", "t.jsonl.gz"):
        trace = tmp_path / name
        # on a cell with sensors: the plot has samples to show
        assert main(["run", LOGIC, "--cell", "round_hole", "--quiet", "--episodes", "2", "--trace", str(trace)]) == 0
        assert main(["report", str(trace), "--out", str(tmp_path / f"{name}.png")]) == 0
        assert main(["report", str(trace), "--out", str(tmp_path / f"{name}.btlog")]) == 0
        try:
            import rerun  # noqa: F401 - the rerun extra
        except ImportError:
            continue
        assert main(["report", str(trace), "--rerun", str(tmp_path / f"{name}.rrd")]) == 0
        assert "wrote 2 episodes" in capsys.readouterr().out
