"""004 Table 2 on windows the inclined_lock cell generates: 1DCNN-GRU against GRU, LSTM, 1DCNN
and 1DCNN-LSTM, all trained on the same windows and tested on held-out seeds never trained on.

    python -m benchmarks.contact_state [--episodes 200] [--epochs 30] [--out FILE]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from benchmarks._common import write_result
from skills.contact_state.data import generate
from skills.contact_state.networks import ARCHITECTURES
from skills.contact_state.train import TrainSettings, evaluate, fit, held_out_seeds, training_seeds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=200, help="training episodes")
    parser.add_argument("--test-episodes", type=int, default=50)
    parser.add_argument("--epochs", type=int, default=30)
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    from sim import load_cell

    cell = load_cell("inclined_lock")
    base = TrainSettings(train_episodes=args.episodes, test_episodes=args.test_episodes, epochs=args.epochs)
    x, y = generate(cell, training_seeds(base))
    xt, yt = generate(cell, held_out_seeds(args.test_episodes))
    rows = {}
    for arch in ARCHITECTURES:
        started = time.perf_counter()
        net, mean, std, train_loss = fit(arch, x, y, base)
        metrics = evaluate(net, mean, std, xt, yt)
        metrics.pop("confusion")
        rows[arch] = {**metrics, "train_loss": train_loss, "train_s": round(time.perf_counter() - started, 1)}
        print(arch, rows[arch])
    path = write_result(
        "contact_state",
        {"train_windows": len(y), "test_windows": len(yt), "epochs": args.epochs, "methods": rows},
        args.out,
    )
    lines = [
        "| method | held-out loss | held-out accuracy | within one class | train time (s) |",
        "|---|---|---|---|---|",
    ]
    lines += [
        f"| {a} | {r['loss']:.4f} | {r['accuracy'] * 100:.2f} % | {r['within_one_class'] * 100:.2f} % "
        f"| {r['train_s']} |"
        for a, r in rows.items()
    ]
    table = Path(__file__).resolve().parents[1] / "docs" / "contact_state_table2.md"
    table.write_text("\n".join(lines) + "\n")
    print(f"wrote {path} and {table}")


if __name__ == "__main__":
    main()
