"""Issue 14's sensor-rate study: the inclined_lock cell's F/T sensor rate
(`sensors.force_torque.rate`) against window accuracy held out by seed (Table 2's protocol (b))
and the lock tree's success.

Per rate: windows of both data protocols generated at that rate, a 1DCNN-GRU trained on them
(both protocols, the shipped recipe at a smaller budget) and scored on the held-out windows of
each; the shipped model (trained at the cell's 1000 Hz) scored on the same held-out windows; and
the rate's own model deciding the torques of the lock tree on some Table 5 cases, dev seeds 0..,
at that rate. The leaves read the sensor once per control period (8 ms, 125 Hz): at a rate above
it every tick sees one fresh sample, below it a tick may see the last one again; the JSON says
for each rate whether its windows are the very same as the first rate's.

    python -m benchmarks.contact_state_rate [--rates 1000,500,250,125,62.5] [--episodes 100]
                                            [--fig3-episodes 120] [--test-episodes 30] [--epochs 15]
                                            [--tree-cases case2,case4] [--tree-episodes 25] [--workers 2]
                                            [--out FILE]

Writes benchmarks/results/contact_state_rate.json and docs/contact_state_rate.md (not with
`--out`)."""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks._common import write_result
from benchmarks._contact_state_study import one_thread, pooled, protocol_windows, train_and_score, tree_success
from pegbt.skills.contact_state.classifier import DEFAULT_MODEL, load
from pegbt.trees.learning.contact_state.data import PROTOCOLS
from pegbt.trees.learning.contact_state.train import TrainSettings

RATE = "sensors.force_torque.rate"


def markdown(summary: dict[str, Any]) -> str:
    s = summary["settings"]
    cases = [case for case in s["tree_cases"].split(",") if case]
    lines = [
        f"1DCNN-GRU per rate: {s['episodes']} `tree` + {s['fig3_episodes']} `fig3` training episodes, "
        f"{s['epochs']} epochs; held out: {s['test_episodes']} episodes per protocol (seeds 1,000,000 on); "
        f"the tree: the rate's own model, dev seeds 0-{s['tree_episodes'] - 1}",
        "",
        "| F/T rate (Hz) | windows as at the first rate | held out `fig3` | held out `tree` "
        "| shipped model: `fig3` | shipped model: `tree` | "
        + " | ".join(f"{case}: success | mean time (s)" for case in cases)
        + " |",
        "|---|---|---|---|---|---|" + "---|---|" * len(cases),
    ]
    for rate, r in summary["rates"].items():
        m, shipped = r["model"], r["shipped_model"]
        row = [rate, "same" if r["same_windows_as_first"] else "different"]
        row += [f"{m[p]['accuracy'] * 100:.2f} %" for p in ("fig3", "tree")]
        row += [f"{shipped[p] * 100:.2f} %" for p in ("fig3", "tree")]
        for case in cases:
            row += [f"{r['tree'][case]['success_rate'] * 100:.0f} %", str(r["tree"][case]["mean_time_s"])]
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rates", default="1000,500,250,125,62.5", help="comma-separated F/T rates, Hz")
    parser.add_argument("--episodes", type=int, default=100, help="training episodes, tree")
    parser.add_argument("--fig3-episodes", type=int, default=120, help="training episodes, fig3")
    parser.add_argument("--test-episodes", type=int, default=30, help="held-out episodes per protocol")
    parser.add_argument("--epochs", type=int, default=15)
    parser.add_argument("--tree-cases", default="case2,case4", help="Table 5 cases the tree runs (empty: none)")
    parser.add_argument("--tree-episodes", type=int, default=25, help="dev seeds 0.. per case")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", default=None)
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
    first: dict[str, np.ndarray] | None = None
    with tempfile.TemporaryDirectory() as models:
        for rate in rates:
            cell_params = {RATE: f"{rate} Hz"}
            started = time.perf_counter()
            train, held_out = protocol_windows(load_cell("inclined_lock", cell_params), settings)
            generation_s = round(time.perf_counter() - started, 1)
            windows = {p: np.concatenate([train[p][0], held_out[p][0]]) for p in PROTOCOLS}
            first = first or windows
            same = all(first[p].shape == windows[p].shape and np.array_equal(first[p], windows[p]) for p in PROTOCOLS)
            model = Path(models) / f"rate_{rate:g}.pt"
            row = train_and_score(pooled(train, PROTOCOLS, 6), held_out, settings, model)
            results[f"{rate:g}"] = {
                "generation_s": generation_s,
                "same_windows_as_first": same,
                "model": row,
                "shipped_model": {p: float((shipped.predict_batch(x) == y).mean()) for p, (x, y) in held_out.items()},
                "tree": tree_success(model, cases, args.tree_episodes, args.workers, cell_params),
            }
            print(f"{rate:g} Hz", results[f"{rate:g}"], flush=True)
    summary = {"settings": vars(args), "load_average_at_end": list(os.getloadavg()), "rates": results}
    path = write_result("contact_state_rate", summary, args.out)
    if args.out is None:
        table = Path(__file__).resolve().parents[1] / "docs" / "contact_state_rate.md"
        table.write_text(markdown(summary))
        print(f"wrote {table}")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
