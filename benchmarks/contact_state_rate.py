"""Issue 14's sensor-rate study: the inclined_lock cell's F/T sensor rate
(`sensors.force_torque.rate`) against window accuracy held out by seed (Table 2's protocol (b))
and the lock tree's success.

Per rate: windows of both data protocols generated at that rate, a 1DCNN-GRU trained on them
(both protocols, the shipped recipe at a smaller budget) and scored on the held-out windows of
each; the shipped model (trained at the cell's 1000 Hz) scored on the same held-out windows; and
the rate's own model deciding the torques of the lock tree on some Table 5 cases, dev seeds 0..,
at that rate. The leaves read the sensor once per control period (8 ms, 125 Hz): at a rate above
it every tick sees one fresh sample, below it a tick may see the last one again. Each rate's
held-out windows are generated first; where they are the same bit for bit as an earlier rate's
(every reading of every window alike, so the sensor gave the tree the same stream), the training
windows, the model (same seed) and the tree's episodes would be too, and the rate takes that
rate's results, named in `same_as` in the JSON, instead of running them again.

    python -m benchmarks.contact_state_rate [--rates 1000,500,250,125,62.5] [--episodes 100]
                                            [--fig3-episodes 120] [--test-episodes 30] [--epochs 15]
                                            [--tree-cases case2,case4] [--tree-episodes 25] [--workers 2]
                                            [--out FILE]

Writes benchmarks/results/contact_state_rate.json and benchmarks/results/history/contact_state_rate.md (not with
`--out`)."""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks._common import HISTORY, write_result
from benchmarks._contact_state_study import (
    Windows,
    add_budget_arguments,
    held_out_windows,
    one_thread,
    pooled,
    train_and_score,
    training_windows,
    tree_success,
)
from pegbt.skills.contact_state.classifier import DEFAULT_MODEL, load
from pegbt.trees.learning.contact_state.data import PROTOCOLS
from pegbt.trees.learning.contact_state.train import TrainSettings

RATE = "sensors.force_torque.rate"


def same_windows(a: dict[str, Windows], b: dict[str, Windows]) -> bool:
    """Every window and label of every protocol alike, bit for bit."""
    return all(
        a[p][0].shape == b[p][0].shape and np.array_equal(a[p][0], b[p][0]) and np.array_equal(a[p][1], b[p][1])
        for p in PROTOCOLS
    )


def markdown(summary: dict[str, Any]) -> str:
    s = summary["settings"]
    cases = [case for case in s["tree_cases"].split(",") if case]
    lines = [
        f"1DCNN-GRU per rate: {s['episodes']} `tree` + {s['fig3_episodes']} `fig3` training episodes, "
        f"{s['epochs']} epochs; held out: {s['test_episodes']} episodes per protocol (seeds 1,000,000 on); "
        f"the tree: the rate's own model, dev seeds 0-{s['tree_episodes'] - 1}",
        "",
        "| F/T rate (Hz) | model and tree | held out `fig3` | held out `tree` "
        "| shipped model: `fig3` | shipped model: `tree` | "
        + " | ".join(f"{case}: success | mean time (s)" for case in cases)
        + " |",
        "|---|---|---|---|---|---|" + "---|---|" * len(cases),
    ]
    for rate, r in summary["rates"].items():
        m, shipped = r["model"], r["shipped_model"]
        row = [rate, f"as at {r['same_as']} Hz" if "same_as" in r else "measured"]
        row += [f"{m[p]['accuracy'] * 100:.2f} %" for p in ("fig3", "tree")]
        row += [f"{shipped[p] * 100:.2f} %" for p in ("fig3", "tree")]
        for case in cases:
            row += [f"{r['tree'][case]['success_rate'] * 100:.0f} %", str(r["tree"][case]["mean_time_s"])]
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rates", default="1000,500,250,125,62.5", help="comma-separated F/T rates, Hz")
    add_budget_arguments(parser, episodes=100, fig3_episodes=120, test_episodes=30, tree_episodes=25)
    args = parser.parse_args()
    rates = [float(rate) for rate in args.rates.split(",")]
    one_thread()
    from pegbt.sim import load_cell

    settings = TrainSettings(
        train_episodes=args.episodes,
        fig3_episodes=args.fig3_episodes,
        test_episodes=args.test_episodes,
        epochs=args.epochs,
    )
    shipped = load(DEFAULT_MODEL)
    cases = [case for case in args.tree_cases.split(",") if case]
    results: dict[str, Any] = {}
    measured: dict[str, dict[str, Windows]] = {}  # held-out windows of the rates run in full
    with tempfile.TemporaryDirectory() as models:
        for rate in rates:
            name, cell_params = f"{rate:g}", {RATE: f"{rate} Hz"}
            cell = load_cell("inclined_lock", cell_params)
            started = time.perf_counter()
            held_out = held_out_windows(cell, settings)
            same_as = next((r for r, w in measured.items() if same_windows(w, held_out)), None)
            row: dict[str, Any] = {
                "shipped_model": {p: float((shipped.predict_batch(x) == y).mean()) for p, (x, y) in held_out.items()},
                "held_out_windows": {p: len(y) for p, (_, y) in held_out.items()},
            }
            if same_as is not None:
                row.update({k: results[same_as][k] for k in ("model", "tree")}, same_as=same_as)
                row["generation_s"] = round(time.perf_counter() - started, 1)
            else:
                train = training_windows(cell, settings)
                row["generation_s"] = round(time.perf_counter() - started, 1)
                model = Path(models) / f"rate_{name}.npz"
                row["model"] = train_and_score(pooled(train, PROTOCOLS, 6), held_out, settings, model)
                row["tree"] = tree_success(model, cases, args.tree_episodes, args.workers, cell_params)
                measured[name] = held_out
            results[name] = row
            print(f"{name} Hz", row, flush=True)
    summary = {"settings": vars(args), "load_average_at_end": list(os.getloadavg()), "rates": results}
    path = write_result("contact_state_rate", summary, args.out)
    if args.out is None:
        table = HISTORY / "contact_state_rate.md"
        table.write_text(markdown(summary))
        print(f"wrote {table}")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
