"""The insertion task's verdict: the tree's SUCCESS counts only when the peg is truly in; the
task keeps out of the reason of a tree that did not succeed."""

from __future__ import annotations

import math
import re

from pegbt.core.verdict import Verdict


def test_a_tree_claiming_success_above_the_hole_is_overruled(round_cell):
    ep = round_cell.episode(0)
    task = ep.task
    assert not task.inserted()
    verdict = task.judge("SUCCESS")
    assert not verdict.success
    success = f"{ep.config.success.depth * 1e3:g}"
    pattern = rf"task: not inserted \(true depth (-?[\d.]+) mm of {success} mm, axes ([\d.]+) deg apart\)"
    match = re.fullmatch(pattern, verdict.reason)
    assert match, verdict.reason
    assert float(match[1]) == round(task.insertion_depth() * 1e3, 2) < 0
    assert float(match[2]) == round(math.degrees(task.axis_angle()), 1) > 10  # started 20-50 deg tilted
    assert task.metrics() == {"depth": task.insertion_depth(), "axis_angle": task.axis_angle()}


def test_a_tree_that_did_not_succeed_keeps_its_own_reason(round_cell):
    task = round_cell.episode(0).task
    assert task.judge("FAILURE") == Verdict(False, "")
    assert task.judge("RUNNING") == Verdict(False, "")
    assert task.should_terminate_episode() is None
