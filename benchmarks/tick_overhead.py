"""Per-tick cost of a 30-node tree loaded from YAML vs the same tree built by hand with py_trees.

    python benchmarks/tick_overhead.py [--ticks 20000] [--out FILE]

Target (issue 2): ratio <= 1.10 for the bare tick. Also reported: the runner's full tick loop
(status tracking by the TickWatcher feeding the stage and trace observers) against the bare
hand-built tick.
"""

from __future__ import annotations

import argparse
import gc
import statistics
import tempfile
import time
from pathlib import Path

import py_trees
from py_trees.behaviour import Behaviour

from benchmarks._common import write_result
from pegbt.skills.base import Context
from pegbt.skills.leaves.builtin import CheckBlackboard, Fail, Succeed, Wait
from pegbt.trees.engine.build import build
from pegbt.trees.engine.clock import TickClock
from pegbt.trees.engine.loader import load_tree
from pegbt.trees.engine.observers import StageRecorder, TickWatcher, TraceRecorder

BRANCH = """
    - reactive_sequence:
        - condition: CheckBlackboard
          with: {key: go, equals: true}
        - skill: Succeed
        - fallback:
            - skill: Fail
            - skill: Wait
              with: {duration: "1000 s"}
"""
LAST = """
    - reactive_sequence:
        - condition: CheckBlackboard
          with: {key: go, equals: true}
        - fallback:
            - skill: Fail
            - skill: Wait
              with: {duration: "1000 s"}
"""
TREE = "pegbt: 1\nname: bench\nblackboard: {go: true}\nroot:\n  parallel:" + BRANCH * 4 + LAST + "  policy: all\n"


def by_hand(ctx: Context) -> Behaviour:
    def leaf(cls: type, params: dict, name: str) -> Behaviour:
        return cls(name, params, ctx, name, {})

    def branch(with_succeed: bool) -> Behaviour:
        children = [leaf(CheckBlackboard, {"key": "go", "equals": True}, "CheckBlackboard")]
        if with_succeed:
            children.append(leaf(Succeed, {}, "Succeed"))
        recovery = [leaf(Fail, {"reason": "x"}, "Fail"), leaf(Wait, {"duration": 1000.0}, "Wait")]
        fallback = py_trees.composites.Selector("fallback", memory=True, children=recovery)
        return py_trees.composites.Sequence("reactive_sequence", memory=False, children=[*children, fallback])

    policy = py_trees.common.ParallelPolicy.SuccessOnAll(synchronise=True)
    return py_trees.composites.Parallel("bench", policy=policy, children=[branch(i < 4) for i in range(5)])


def count(root: Behaviour) -> int:
    return 1 + sum(count(c) for c in root.children)


def time_ticks(root: Behaviour, clock: TickClock, ticks: int, watcher: TickWatcher | None) -> float:
    gc.collect()
    gc.disable()  # as timeit does: collections would land on whichever variant runs when they fall due
    start = time.perf_counter()
    for _ in range(ticks):
        now = clock.time
        if watcher is None:
            for _node in root.tick():
                pass
        else:
            for node in root.tick():
                path = node.pegbt_path  # type: ignore[attr-defined]  # as the runner reads it: build._mark sets it
                if path is not None:
                    watcher.visit(node, path, now)
            watcher.end_tick(now)
        clock.ticks += 1
    elapsed = time.perf_counter() - start
    gc.enable()
    return elapsed / ticks


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ticks", type=int, default=20000)
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--out")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        file = Path(folder) / "bench.yaml"
        file.write_text(TREE)
        spec = load_tree(file)

    samples: dict[str, list[float]] = {"hand": [], "yaml": [], "yaml_with_runner_tracking": []}
    nodes = {}
    for _ in range(args.repeats):
        for variant in samples:
            clock = TickClock(0.008)
            ctx = Context(clock, {}, {"go": True})
            root = by_hand(ctx) if variant == "hand" else build(spec.root, ctx)
            nodes[variant] = count(root)
            watcher = (
                TickWatcher(ctx, [StageRecorder(), TraceRecorder()]) if variant == "yaml_with_runner_tracking" else None
            )
            samples[variant].append(time_ticks(root, clock, args.ticks, watcher))
    best = {k: min(v) for k, v in samples.items()}
    result = {
        "nodes": nodes,
        "ticks": args.ticks,
        "per_tick_us": {k: v * 1e6 for k, v in best.items()},
        "per_tick_us_median": {k: statistics.median(v) * 1e6 for k, v in samples.items()},
        "ratio_yaml_vs_hand": best["yaml"] / best["hand"],
        "ratio_runner_vs_hand": best["yaml_with_runner_tracking"] / best["hand"],
        "target_ratio": 1.10,
    }
    path = write_result("tick_overhead", result, args.out)
    print(f"{path}: {result['per_tick_us']} ratio {result['ratio_yaml_vs_hand']:.3f}")


if __name__ == "__main__":
    main()
