"""004 Table 2 on windows the inclined_lock cell generates: 1DCNN-GRU against GRU, LSTM, 1DCNN,
1DCNN-LSTM and a linear SVM, all trained on the same windows by one recipe
(`train.TrainSettings`), measured two ways (issue 14):

- `random`, 004's own protocol (sec. 4.1): its 1,340 "sets" are the classifier's input samples,
  i.e. windows, so the windows of the `fig3` recordings are pooled and split at random, 70 % to
  train on and 30 % to test on; windows of one episode, taken every 4 ticks and so sharing 21 of
  their 25 readings with the next, fall on both sides;
- `seed`, held out by episode seed: trained on every window of the training seeds, tested on the
  windows of seeds 1,000,000 on that no training ever sees, under both data protocols.

Besides accuracy, each method's row holds its accuracy on its own training windows and, on the
`fig3` test windows, where the misread ones are: how far round Fig. 3a from the true class, by
tilt, by the angle off the class direction and by the window's order in its episode (the first
ones hold the readings of S2, before Align turned the peg).

By default they train on `fig3`, 004's own data protocol (the one its Table 2 reports);
`--protocol tree` trains on what the tree's states meet, and `--protocol both` on both, as the
shipped model does (these two with `--split seed` only). Windows are generated once and cached
under results/ (`_contact_state_windows`). Each method trains alone in this process, one after
another, so its train time is its own (other processes on the machine still share the cores:
the JSON records the load). Each split writes its own JSON, so the two can run as two processes;
the docs table shows every split whose JSON is there for the same settings.

    python -m benchmarks.contact_state [--protocol fig3|tree|both] [--split random|seed|both]
                                       [--fig3-episodes 720] [--test-episodes 120] [--epochs 30]
                                       [--methods 1dcnn-gru,svm] [--windows all|align]
                                       [--out-dir DIR] [--table-only]

`--windows align` keeps only the `fig3` windows made wholly of Align's readings, in training and
in the `fig3` tests alike (004 sec. 3.3 records the peg turned from alpha = theta to 0; the
first windows here still hold S2's readings, see docs/contact_state_table2_fig3.md); its JSON
goes to `--out-dir`, never over the table's.
"""

from __future__ import annotations

import argparse
import itertools
import json
import os
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks._common import HISTORY, RESULTS, write_result
from benchmarks._contact_state_windows import Windows, cached_windows, class_counts, concatenate, subset
from pegbt.skills.contact_state.labels import N_CLASSES
from pegbt.skills.contact_state.networks import ARCHITECTURES
from pegbt.trees.learning.contact_state.command import PROTOCOL_CHOICES
from pegbt.trees.learning.contact_state.data import PROTOCOLS, GeneratorSettings
from pegbt.trees.learning.contact_state.train import (
    TrainSettings,
    evaluate,
    fit,
    held_out_seeds,
    logits,
    training_seeds,
)

WINDOW = 25  # readings in a window (004 Table 1)
TRAIN_SHARE = 0.7  # 004 sec. 4.1: 70 % of the recordings to train on, 30 % to test on
SPLITS = {"random": ("random",), "seed": ("seed",), "both": ("random", "seed")}
DOCS = Path(__file__).resolve().parents[1] / "docs"
TABLE_START, TABLE_END = "<!-- table written by benchmarks/contact_state.py -->", "<!-- end of table -->"
# where the misread fig3 windows are: tilt from the hole axis (deg), angle off the class's turn
# direction (deg; fig3 keeps windows within 8), order of the window in its episode
BINS: dict[str, tuple[float, ...]] = {
    "tilt_deg": (2, 3, 5, 8, 12, 20, 28, 33),
    "off_deg": (0, 2, 4, 6, 8.01),
    "order": (0, 1, 3, 6, 10, 20, 1000),
    "align_readings": (1, 7, 13, 19, 25, 26),
}


def random_split(x: np.ndarray, y: np.ndarray, seed: int) -> tuple[tuple[np.ndarray, np.ndarray], ...]:
    """004's split: windows drawn at random, 70 % for training and the rest for testing."""
    train, test = random_rows(len(y), seed)
    return (x[train], y[train]), (x[test], y[test])


def random_rows(n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """The rows of `random_split`: 70 % of n drawn at random for training, the rest for testing."""
    order = np.random.default_rng([seed, 70]).permutation(n)
    cut = round(TRAIN_SHARE * n)
    return order[:cut], order[cut:]


def where_misread(predicted: np.ndarray, windows: Windows) -> dict[str, Any]:
    """Accuracy by bin of each note, and the misread windows by their distance round Fig. 3a."""
    y = windows["y"]
    correct = predicted == y
    distance = np.minimum((predicted - y) % N_CLASSES, (y - predicted) % N_CLASSES)
    values = {
        "tilt_deg": np.degrees(windows["tilt"]),
        "off_deg": np.degrees(windows["off"]),
        "order": windows["order"].astype(float),
        "align_readings": windows["align_readings"].astype(float),
    }
    out: dict[str, Any] = {"misread_by_distance": np.bincount(distance[~correct], minlength=7)[1:].tolist()}
    for name, edges in BINS.items():
        rows = []
        for lo, hi in itertools.pairwise(edges):
            inside = (values[name] >= lo) & (values[name] < hi)
            accuracy = float(correct[inside].mean()) if inside.any() else None
            rows.append({"from": lo, "to": hi, "windows": int(inside.sum()), "accuracy": accuracy})
        out[name] = rows
    return out


def predicted(net: Any, mean: np.ndarray, std: np.ndarray, windows: Windows) -> np.ndarray:
    return logits(net, mean, std, windows["x"]).argmax(1).numpy()


def train_and_test(
    train: Windows,
    tests: dict[str, Windows],
    settings: TrainSettings,
    methods: tuple[str, ...],
    done: Callable[[dict[str, dict[str, Any]]], None] = lambda rows: None,
) -> dict[str, dict[str, Any]]:
    """The methods of Table 2 trained on `train`, one at a time, and tested on each test set;
    `done` is given the rows so far after each method (a long run keeps what it measured)."""
    rows: dict[str, dict[str, Any]] = {}
    for arch in methods:
        started = time.perf_counter()
        net, mean, std, train_loss = fit(arch, train["x"], train["y"], settings)
        row: dict[str, Any] = {"train_loss": train_loss, "train_s": round(time.perf_counter() - started, 1)}
        row["load_average"] = list(os.getloadavg())
        row["train_accuracy"] = float((predicted(net, mean, std, train) == train["y"]).mean())
        for name, windows in tests.items():
            row[name] = evaluate(net, mean, std, windows["x"], windows["y"])
            if name != "tree":  # fig3 windows: every label is its episode's class
                row[name]["where_misread"] = where_misread(predicted(net, mean, std, windows), windows)
        rows[arch] = row
        summary = {name: round(row[name]["accuracy"], 4) for name in tests}
        print(arch, f"train {row['train_accuracy']:.4f}", summary, f"{row['train_s']} s", flush=True)
        done(rows)
    return rows


def percent(value: float | None) -> str:
    return "-" if value is None else f"{value * 100:.2f} %"


def train_time(row: dict[str, Any]) -> str:
    """Seconds, with the 1-minute load average when the fit ended (the box is shared)."""
    load = row.get("load_average")
    return f"{row['train_s']}" + ("" if load is None else f" (load {load[0]:.1f})")


def table2(results: dict[str, dict[str, Any]]) -> list[str]:
    """Table 2 with one column group per split."""
    head = ["method"]
    if "random" in results:
        n = results["random"]
        head += [
            f"(a) random 70/30 ({n['train_windows']} / {n['test_windows']} windows)",
            "(a) on its training windows",
            "(a) train time (s)",
        ]
    if "seed" in results:
        n = results["seed"]["test_windows"]
        head += [f"(b) held out: `fig3` ({n['fig3']})", f"(b) `tree` ({n['tree']})", "(b) `tree` within one class"]
        head += ["(b) on its training windows", "(b) train time (s)"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for arch in next(iter(results.values()))["methods"]:
        row = [arch]
        if "random" in results:
            r = results["random"]["methods"].get(arch)
            row += [percent(r["random"]["accuracy"]), percent(r["train_accuracy"]), train_time(r)] if r else ["-"] * 3
        if "seed" in results:
            r = results["seed"]["methods"].get(arch)
            if r:
                row += [percent(r["fig3"]["accuracy"]), percent(r["tree"]["accuracy"])]
                row += [percent(r["tree"]["within_one_class"]), percent(r["train_accuracy"]), train_time(r)]
            else:
                row += ["-"] * 5
        lines.append("| " + " | ".join(row) + " |")
    return lines


def misread_table(results: dict[str, dict[str, Any]], arch: str) -> list[str]:
    """Accuracy of one method on the fig3 test windows by tilt, direction error and order."""
    splits = [(s, "random" if s == "random" else "fig3") for s in results if arch in results[s]["methods"]]
    head = ["windows"] + [f"({'a' if s == 'random' else 'b'}) n / accuracy" for s, _ in splits]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    labels = {
        "tilt_deg": "tilt {} to {} deg",
        "off_deg": "{} to {} deg off the class direction",
        "align_readings": "{} to {} of its 25 readings from Align (the rest S2's)",
    }
    for name in BINS:
        for i in range(len(BINS[name]) - 1):
            cells = []
            for split, test in splits:
                b = results[split]["methods"][arch][test]["where_misread"][name][i]
                cells.append(f"{b['windows']} / {percent(b['accuracy'])}")
            lo, hi = BINS[name][i], BINS[name][i + 1]
            if name == "order":
                label = "first window of its episode" if hi == 1 else f"window {lo:g} to {hi - 1:g} of its episode"
                label = f"window {lo:g} on of its episode" if hi >= 1000 else label
            elif name == "align_readings":
                label = labels[name].format(f"{lo:g}", f"{hi - 1:g}") if hi < 26 else "all 25 readings from Align"
            else:
                label = labels[name].format(f"{lo:g}", f"{min(hi, 8) if name == 'off_deg' else hi:g}")
            lines.append(f"| {label} | " + " | ".join(cells) + " |")
    distances = []
    for split, test in splits:
        d = results[split]["methods"][arch][test]["where_misread"]["misread_by_distance"]
        distances.append(" / ".join(str(v) for v in d))
    lines.append("| misread 1 / 2 / ... / 6 classes away | " + " | ".join(distances) + " |")
    return lines


def markdown(protocol: str, results: dict[str, dict[str, Any]]) -> str:
    """Table 2 for the splits in `results`, then where the first method misreads."""
    first = next(iter(next(iter(results.values()))["methods"]))
    lines = [
        f"trained on `{protocol}`; (a): 004's protocol, a random 70/30 split of the windows; "
        "(b): tested on seeds never trained on",
        "",
        *table2(results),
        "",
    ]
    for split, result in results.items():
        s = result["settings"]
        lines.append(
            f"- `{split}`: {s['fig3_episodes']} `fig3` training episodes, {s['epochs']} epochs, "
            f"{s['test_episodes']} held-out episodes per protocol; ended {result['ended']}, "
            f"load average at the end {' / '.join(f'{v:.1f}' for v in result['load_average_at_end'])}"
        )
    if "where_misread" in json.dumps(results):
        lines += ["", f"Where {first} misreads `fig3` test windows:", "", *misread_table(results, first)]
    return "\n".join(lines) + "\n"


def noted_data(settings: TrainSettings) -> tuple[Windows, dict[str, Windows], dict[str, Any]]:
    """Training windows of `settings.protocols`, held-out windows of every protocol, and how long
    each took to generate (0 where the cache held them)."""
    from pegbt.sim import load_cell

    cell = load_cell("inclined_lock")
    generation: dict[str, Any] = {}

    def windows(protocol: str, seeds: range) -> Windows:
        started = time.perf_counter()
        out, cached = cached_windows(cell, seeds, GeneratorSettings(protocol=protocol))
        generation[f"{protocol} {seeds.start}-{seeds.stop - 1}"] = 0.0 if cached else time.perf_counter() - started
        return out

    train = concatenate([windows(p, training_seeds(settings, p)) for p in settings.protocols])
    held_out = {p: windows(p, held_out_seeds(settings.test_episodes)) for p in PROTOCOLS}
    return train, held_out, {k: round(v, 1) for k, v in generation.items()}


def result_path(protocol: str, split: str, out_dir: Path) -> Path:
    return out_dir / f"contact_state_{protocol}_{split}.json"


def main() -> None:
    defaults = TrainSettings()
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--protocol", choices=list(PROTOCOL_CHOICES), default="fig3", help="training data")
    parser.add_argument("--split", choices=list(SPLITS), default="both", help="random: 004's 70/30; seed: held out")
    parser.add_argument("--episodes", type=int, default=defaults.train_episodes, help="training episodes, tree")
    parser.add_argument("--fig3-episodes", type=int, default=defaults.fig3_episodes, help="training episodes, fig3")
    parser.add_argument("--test-episodes", type=int, default=defaults.test_episodes, help="held out per protocol")
    parser.add_argument("--epochs", type=int, default=defaults.epochs)
    parser.add_argument(
        "--methods", default=",".join(ARCHITECTURES), help="comma-separated methods of Table 2 (default: all)"
    )
    parser.add_argument(
        "--windows",
        choices=("all", "align"),
        default="all",
        help="fig3 windows: all, or only those made wholly of Align's readings (004's traversal, no S2 readings)",
    )
    parser.add_argument("--out-dir", default=None, help="JSON here, no docs table (default: results, docs)")
    parser.add_argument("--table-only", action="store_true", help="write the docs table from the JSON there is")
    args = parser.parse_args()
    methods = tuple(args.methods.split(","))
    unknown = set(methods) - set(ARCHITECTURES)
    if unknown:
        parser.error(f"unknown method(s) {sorted(unknown)}: {', '.join(ARCHITECTURES)}")
    if args.windows != "all" and (args.protocol != "fig3" or args.out_dir is None):
        parser.error("--windows align is a variant of the fig3 protocol: --protocol fig3 with --out-dir")
    if args.protocol != "fig3" and args.split != "seed":
        parser.error("004's random 70/30 split is of the fig3 recordings: use --protocol fig3 or --split seed")
    if args.table_only:
        write_table(args.protocol, args)
        return
    import torch

    torch.set_num_threads(1)  # a shared 2-core box: one thread each, the train times comparable
    settings = TrainSettings(
        protocols=PROTOCOL_CHOICES[args.protocol],
        train_episodes=args.episodes,
        fig3_episodes=args.fig3_episodes,
        test_episodes=args.test_episodes,
        epochs=args.epochs,
    )
    train, held_out, generation = noted_data(settings)
    if args.windows == "align":
        train, held_out["fig3"] = (subset(w, w["align_readings"] == WINDOW) for w in (train, held_out["fig3"]))
    out_dir = Path(args.out_dir) if args.out_dir else RESULTS
    for split in SPLITS[args.split]:
        if split == "random":
            train_rows, test_rows = random_rows(len(train["y"]), settings.seed)
            part, tests = subset(train, train_rows), {"random": subset(train, test_rows)}
        else:
            part, tests = train, held_out
        sizes = {k: len(v["y"]) for k, v in tests.items()}
        path = result_path(args.protocol, split, out_dir)
        header = {
            "settings": {**vars(args), "split": split},
            "recipe": {k: v for k, v in vars(settings).items() if k not in ("arch", "protocols")},
            "generation_s": generation,
            "train_class_counts": class_counts(part),
            "train_windows": len(part["y"]),
            "test_windows": sizes["random"] if split == "random" else sizes,
        }

        def keep(rows: dict[str, dict[str, Any]], header: dict[str, Any] = header, path: Path = path) -> None:
            ended = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
            result = {**header, "ended": ended, "load_average_at_end": list(os.getloadavg()), "methods": rows}
            write_result(path.stem, result, str(path))

        train_and_test(part, tests, settings, methods, keep)
        print(f"wrote {path}")
    if args.out_dir is None:
        write_table(args.protocol, args)


def write_table(protocol: str, args: argparse.Namespace) -> None:
    """The docs table from every split's JSON whose settings match this run's but for the split."""
    same = ("fig3_episodes", "test_episodes", "epochs", "methods", "episodes")
    results = {}
    for split in ("random", "seed"):
        path = result_path(protocol, split, RESULTS)
        if path.exists():
            stored = json.loads(path.read_text())
            if all(stored["settings"][k] == getattr(args, k) for k in same):
                results[split] = stored
    methods = args.methods.split(",")
    subset_name = "" if set(methods) == set(ARCHITECTURES) else "_" + "_".join(methods)  # beside the full table
    # the table of every method sits in the write-up; a subset's beside the older tables
    table = (HISTORY if subset_name else DOCS) / f"contact_state_table2_{protocol}{subset_name}.md"
    table.write_text(with_table(table.read_text() if table.exists() else "", markdown(protocol, results)))
    print(f"wrote {table}")


def with_table(document: str, table: str) -> str:
    """`document` with the part between the table markers replaced by `table` (the analysis
    around it is written by hand and stays); the table alone when there are no markers."""
    if TABLE_START not in document or TABLE_END not in document:
        return f"{TABLE_START}\n{table}{TABLE_END}\n"
    before, rest = document.split(TABLE_START, 1)
    return f"{before}{TABLE_START}\n{table}{TABLE_END}{rest.split(TABLE_END, 1)[1]}"


if __name__ == "__main__":
    main()
