"""004 Table 2 on windows the inclined_lock cell generates: 1DCNN-GRU against GRU, LSTM, 1DCNN,
1DCNN-LSTM and a linear SVM, all trained on the same windows and tested on held-out seeds never
trained on, under both data protocols. By default they train on `fig3`, 004's own protocol (the
one its Table 2 reports); `--protocol tree` trains on what the tree's states meet, and
`--protocol both` on both, as the shipped model does.

    python -m benchmarks.contact_state [--protocol fig3|tree|both] [--epochs 30] [--out FILE]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from benchmarks._common import write_result
from pegbt.skills.contact_state.networks import ARCHITECTURES
from pegbt.trees.learning.contact_state.command import PROTOCOL_CHOICES
from pegbt.trees.learning.contact_state.train import TrainSettings, dataset, evaluate, fit


def main() -> None:
    defaults = TrainSettings()
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--protocol", choices=list(PROTOCOL_CHOICES), default="fig3", help="training data")
    parser.add_argument("--episodes", type=int, default=defaults.train_episodes, help="training episodes, tree")
    parser.add_argument("--fig3-episodes", type=int, default=defaults.fig3_episodes, help="training episodes, fig3")
    parser.add_argument("--test-episodes", type=int, default=defaults.test_episodes, help="per protocol")
    parser.add_argument("--epochs", type=int, default=defaults.epochs)
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    from pegbt.sim import load_cell

    base = TrainSettings(
        protocols=PROTOCOL_CHOICES[args.protocol],
        train_episodes=args.episodes,
        fig3_episodes=args.fig3_episodes,
        test_episodes=args.test_episodes,
        epochs=args.epochs,
    )
    (x, y), held_out = dataset(load_cell("inclined_lock"), base)
    rows = {}
    for arch in ARCHITECTURES:
        started = time.perf_counter()
        net, mean, std, train_loss = fit(arch, x, y, base)
        rows[arch] = {"train_loss": train_loss, "train_s": round(time.perf_counter() - started, 1)}
        for protocol, windows in held_out.items():
            metrics = evaluate(net, mean, std, *windows)
            metrics.pop("confusion")
            rows[arch][protocol] = metrics
        print(arch, rows[arch])
    path = write_result(
        f"contact_state_{args.protocol}",
        {
            "train_windows": len(y),
            "test_windows": {protocol: len(windows[1]) for protocol, windows in held_out.items()},
            "settings": vars(args),
            "methods": rows,
        },
        args.out,
    )
    lines = [
        f"trained on `{args.protocol}` ({len(y)} windows), held out per protocol:",
        "",
        "| method | fig3 accuracy | fig3 loss | tree accuracy | tree within one class | train time (s) |",
        "|---|---|---|---|---|---|",
    ]
    lines += [
        f"| {a} | {r['fig3']['accuracy'] * 100:.2f} % | {r['fig3']['loss']:.4f} | {r['tree']['accuracy'] * 100:.2f} % "
        f"| {r['tree']['within_one_class'] * 100:.2f} % | {r['train_s']} |"
        for a, r in rows.items()
    ]
    table = Path(__file__).resolve().parents[1] / "docs" / f"contact_state_table2_{args.protocol}.md"
    table.write_text("\n".join(lines) + "\n")
    print(f"wrote {path} and {table}")


if __name__ == "__main__":
    main()
