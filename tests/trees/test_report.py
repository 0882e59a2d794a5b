"""`pegbt report`: a trace turned into a plot, and clear errors for traces it cannot plot."""

from __future__ import annotations

import itertools
from pathlib import Path

import matplotlib.image
import numpy as np

from pegbt.trees.cli import main
from pegbt.trees.report import read_trace, stage_spans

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


def test_traces_it_cannot_plot_are_input_errors(tmp_path, capsys) -> None:
    assert main(["report", str(tmp_path / "missing.jsonl"), "--out", str(tmp_path / "x.png")]) == 2
    assert "cannot read the trace" in capsys.readouterr().err
    logic = tmp_path / "logic.jsonl"
    assert main(["run", str(ROOT / "examples" / "logic.yaml"), "--quiet", "--trace", str(logic)]) == 0
    assert main(["report", str(logic), "--out", str(tmp_path / "x.png")]) == 2
    assert "no sensor samples" in capsys.readouterr().err
