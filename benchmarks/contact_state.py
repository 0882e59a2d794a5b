"""004 Table 2 on windows the inclined_lock cell generates: 1DCNN-GRU against GRU, LSTM, 1DCNN,
1DCNN-LSTM and a linear SVM, all trained on the same windows, measured two ways (issue 14):

- `random`, 004's own protocol (sec. 4.1): the windows of the `fig3` recordings pooled and split
  at random, 70 % to train on and 30 % to test on, so that windows of one episode, taken every
  4 ticks and so sharing 21 of their 25 readings with the next, fall on both sides;
- `seed`, held out by episode seed: trained on every window of the training seeds, tested on the
  windows of seeds 1,000,000 on that no training ever sees, under both data protocols.

By default they train on `fig3`, 004's own data protocol (the one its Table 2 reports);
`--protocol tree` trains on what the tree's states meet, and `--protocol both` on both, as the
shipped model does (these two with `--split seed` only). Each method trains alone in this
process, one after another, so its train time is its own (other processes on the machine still
share the cores: the JSON records the load).

    python -m benchmarks.contact_state [--protocol fig3|tree|both] [--split random|seed|both]
                                       [--fig3-episodes 240] [--epochs 15] [--methods 1dcnn-gru,svm]
                                       [--out FILE]
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks._common import write_result
from pegbt.skills.contact_state.networks import ARCHITECTURES
from pegbt.trees.learning.contact_state.command import PROTOCOL_CHOICES
from pegbt.trees.learning.contact_state.train import TrainSettings, dataset, evaluate, fit

TRAIN_SHARE = 0.7  # 004 sec. 4.1: 70 % of the recordings to train on, 30 % to test on
SPLITS = {"random": ("random",), "seed": ("seed",), "both": ("random", "seed")}


def random_split(x: np.ndarray, y: np.ndarray, seed: int) -> tuple[tuple[np.ndarray, np.ndarray], ...]:
    """004's split: windows drawn at random, 70 % for training and the rest for testing."""
    order = np.random.default_rng([seed, 70]).permutation(len(y))
    cut = round(TRAIN_SHARE * len(y))
    train, test = order[:cut], order[cut:]
    return (x[train], y[train]), (x[test], y[test])


def train_and_test(
    x: np.ndarray,
    y: np.ndarray,
    tests: dict[str, tuple[np.ndarray, np.ndarray]],
    settings: TrainSettings,
    methods: tuple[str, ...] = tuple(ARCHITECTURES),
) -> dict[str, dict[str, Any]]:
    """The methods of Table 2 trained on (x, y), one at a time, and tested on each test set."""
    rows: dict[str, dict[str, Any]] = {}
    for arch in methods:
        started = time.perf_counter()
        net, mean, std, train_loss = fit(arch, x, y, settings)
        rows[arch] = {"train_loss": train_loss, "train_s": round(time.perf_counter() - started, 1)}
        for name, windows in tests.items():
            metrics = evaluate(net, mean, std, *windows)
            metrics.pop("confusion")
            rows[arch][name] = metrics
        print(arch, rows[arch], flush=True)
    return rows


def markdown(protocol: str, results: dict[str, dict[str, Any]]) -> str:
    """Table 2 with one column group per split."""
    head = ["method"]
    if "random" in results:
        n = results["random"]
        head += [f"random 70/30 of `fig3` ({n['train_windows']} / {n['test_windows']} windows)", "train time (s)"]
    if "seed" in results:
        n = results["seed"]
        head += [
            f"held out by seed: `fig3` ({n['test_windows']['fig3']} windows)",
            f"`tree` ({n['test_windows']['tree']})",
            "`tree` within one class",
            "train time (s)",
        ]
    lines = [
        f"trained on `{protocol}`; `random`: 004's protocol, `seed`: tested on seeds never trained on",
        "",
        "| " + " | ".join(head) + " |",
        "|" + "---|" * len(head),
    ]
    for arch in next(iter(results.values()))["methods"]:
        row = [arch]
        if "random" in results:
            r = results["random"]["methods"][arch]
            row += [f"{r['random']['accuracy'] * 100:.2f} %", str(r["train_s"])]
        if "seed" in results:
            r = results["seed"]["methods"][arch]
            row += [
                f"{r['fig3']['accuracy'] * 100:.2f} %",
                f"{r['tree']['accuracy'] * 100:.2f} %",
                f"{r['tree']['within_one_class'] * 100:.2f} %",
                str(r["train_s"]),
            ]
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"


def main() -> None:
    defaults = TrainSettings()
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--protocol", choices=list(PROTOCOL_CHOICES), default="fig3", help="training data")
    parser.add_argument("--split", choices=list(SPLITS), default="both", help="random: 004's 70/30; seed: held out")
    parser.add_argument("--episodes", type=int, default=defaults.train_episodes, help="training episodes, tree")
    parser.add_argument("--fig3-episodes", type=int, default=240, help="training episodes, fig3")
    parser.add_argument("--test-episodes", type=int, default=60, help="held-out episodes per protocol")
    parser.add_argument("--epochs", type=int, default=15)
    parser.add_argument(
        "--methods", default=",".join(ARCHITECTURES), help="comma-separated methods of Table 2 (default: all)"
    )
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    methods = tuple(args.methods.split(","))
    unknown = set(methods) - set(ARCHITECTURES)
    if unknown:
        parser.error(f"unknown method(s) {sorted(unknown)}: {', '.join(ARCHITECTURES)}")
    if args.protocol != "fig3" and args.split != "seed":
        parser.error("004's random 70/30 split is of the fig3 recordings: use --protocol fig3 or --split seed")
    from pegbt.sim import load_cell

    settings = TrainSettings(
        protocols=PROTOCOL_CHOICES[args.protocol],
        train_episodes=args.episodes,
        fig3_episodes=args.fig3_episodes,
        test_episodes=args.test_episodes,
        epochs=args.epochs,
    )
    started = time.perf_counter()
    (x, y), held_out = dataset(load_cell("inclined_lock"), settings)
    generated_s = round(time.perf_counter() - started, 1)
    results: dict[str, dict[str, Any]] = {}
    for split in SPLITS[args.split]:
        if split == "random":
            (x_train, y_train), test = random_split(x, y, settings.seed)
            rows = train_and_test(x_train, y_train, {"random": test}, settings, methods)
            results[split] = {"train_windows": len(y_train), "test_windows": len(test[1]), "methods": rows}
        else:
            rows = train_and_test(x, y, held_out, settings, methods)
            tests = {name: len(windows[1]) for name, windows in held_out.items()}
            results[split] = {"train_windows": len(y), "test_windows": tests, "methods": rows}
    path = write_result(
        f"contact_state_{args.protocol}",
        {
            "settings": vars(args),
            "generation_s": generated_s,
            "load_average_at_end": list(os.getloadavg()),
            "splits": results,
        },
        args.out,
    )
    subset = "" if set(methods) == set(ARCHITECTURES) else "_" + "_".join(methods)  # beside the full table
    table = Path(__file__).resolve().parents[1] / "docs" / f"contact_state_table2_{args.protocol}{subset}.md"
    if args.out is None:
        table.write_text(markdown(args.protocol, results))
    print(f"wrote {path}" + ("" if args.out else f" and {table}"))


if __name__ == "__main__":
    main()
