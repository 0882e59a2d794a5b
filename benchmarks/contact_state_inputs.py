"""Issue 14's input study: 004 Table 1's 25 x 6 F/T window against F/T and tcp twist (25 x 12),
the 1DCNN-GRU at one fixed budget, held out by seed (Table 2's protocol (b)), on the windows of
both data protocols, and what each input's model does in the lock tree.

One generation records every channel (F/T, then the twist in tcp); each input's models take the
leading channels of it, so both see the very same episodes and labels. Per input, three models:
trained on `fig3` windows, on `tree` windows, and on both (the shipped recipe); each is scored
on the held-out windows of both protocols. The `both` model then decides the torques of the lock
tree on some Table 5 cases, dev seeds 0.. (`--tree-cases`, `--tree-episodes`).

    python -m benchmarks.contact_state_inputs [--inputs ft,ft_twist] [--episodes 200] [--fig3-episodes 240]
                                              [--test-episodes 60] [--epochs 15] [--tree-cases case2,case4]
                                              [--tree-episodes 50] [--workers 2] [--out FILE]

Writes benchmarks/results/contact_state_inputs.json and benchmarks/results/history/contact_state_inputs.md (not with
`--out`)."""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path
from typing import Any

from benchmarks._common import HISTORY, write_result
from benchmarks._contact_state_study import (
    add_budget_arguments,
    one_thread,
    pooled,
    protocol_windows,
    train_and_score,
    tree_success,
)
from pegbt.skills.contact_state.window import INPUTS
from pegbt.trees.learning.contact_state.train import TrainSettings

TRAINED_ON = {"fig3": ("fig3",), "tree": ("tree",), "both": ("tree", "fig3")}


def markdown(summary: dict[str, Any]) -> str:
    s = summary["settings"]
    lines = [
        f"1DCNN-GRU, {s['episodes']} `tree` + {s['fig3_episodes']} `fig3` training episodes, {s['epochs']} epochs, "
        f"held out: {s['test_episodes']} episodes per protocol (seeds 1,000,000 on)",
        "",
        "| input | trained on | training windows | held out `fig3` | held out `tree` | `tree` within one class "
        "| train time (s) |",
        "|---|---|---|---|---|---|---|",
    ]
    for name, rows in summary["inputs"].items():
        for trained_on, r in rows["models"].items():
            lines.append(
                f"| {name} | {trained_on} | {r['train_windows']} | {r['fig3']['accuracy'] * 100:.2f} % "
                f"| {r['tree']['accuracy'] * 100:.2f} % | {r['tree']['within_one_class'] * 100:.2f} % "
                f"| {r['train_s']} |"
            )
    cases = s["tree_cases"].split(",")
    head = [f"{case}, dev 0-{s['tree_episodes'] - 1}: success | mean time (s)" for case in cases]
    lines += ["", "The lock tree with each input's `both` model:", "", f"| input | {' | '.join(head)} |"]
    lines.append("|---|" + "---|---|" * len(cases))
    for name, rows in summary["inputs"].items():
        cells = [f"{rows['tree'][c]['success_rate'] * 100:.0f} % | {rows['tree'][c]['mean_time_s']}" for c in cases]
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--inputs", default="ft,ft_twist", help=f"comma-separated, of {', '.join(INPUTS)}")
    add_budget_arguments(parser, episodes=200, fig3_episodes=240, test_episodes=60, tree_episodes=50)
    args = parser.parse_args()
    inputs = args.inputs.split(",")
    unknown = set(inputs) - set(INPUTS)
    if unknown:
        parser.error(f"unknown input(s) {sorted(unknown)}: {', '.join(INPUTS)}")
    one_thread()
    from pegbt.sim import load_cell

    widest = max(inputs, key=INPUTS.__getitem__)
    base = TrainSettings(
        train_episodes=args.episodes,
        fig3_episodes=args.fig3_episodes,
        test_episodes=args.test_episodes,
        epochs=args.epochs,
        inputs=widest,
    )
    started = time.perf_counter()
    train, held_out = protocol_windows(load_cell("inclined_lock"), base)
    generation_s = round(time.perf_counter() - started, 1)
    print(f"generated in {generation_s} s: " + ", ".join(f"{p} {len(w[1])}" for p, w in train.items()), flush=True)
    cases = [case for case in args.tree_cases.split(",") if case]
    results: dict[str, Any] = {}
    with tempfile.TemporaryDirectory() as models:
        for name in inputs:
            settings = TrainSettings(**{**base.__dict__, "inputs": name})
            rows = {}
            for trained_on, protocols in TRAINED_ON.items():
                out = Path(models) / f"{name}.npz" if trained_on == "both" else None
                rows[trained_on] = train_and_score(pooled(train, protocols, INPUTS[name]), held_out, settings, out)
                print(name, trained_on, rows[trained_on], flush=True)
            results[name] = {
                "models": rows,
                "tree": tree_success(Path(models) / f"{name}.npz", cases, args.tree_episodes, args.workers),
            }
    summary = {
        "settings": vars(args),
        "generation_s": generation_s,
        "load_average_at_end": list(os.getloadavg()),
        "inputs": results,
    }
    path = write_result("contact_state_inputs", summary, args.out)
    if args.out is None and cases:
        table = HISTORY / "contact_state_inputs.md"
        table.write_text(markdown(summary))
        print(f"wrote {table}")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
