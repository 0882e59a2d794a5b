"""Shared by the contact-state studies of issue 14 (`contact_state_inputs`, `contact_state_rate`):
windows of each data protocol kept apart, one 1DCNN-GRU trained and scored held out by seed
(protocol (b) of Table 2), and the lock tree run with a trained model on some Table 5 cases.

torch runs on one thread in these processes: the box has two cores, shared with the tree's
workers and other sessions."""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks.lock_insertion import run_case
from pegbt.trees.learning.contact_state.data import PROTOCOLS, GeneratorSettings, generate
from pegbt.trees.learning.contact_state.train import (
    TrainSettings,
    evaluate,
    fit,
    held_out_seeds,
    save,
    training_seeds,
)

Windows = tuple[np.ndarray, np.ndarray]


def add_budget_arguments(
    parser: argparse.ArgumentParser, episodes: int, fig3_episodes: int, test_episodes: int, tree_episodes: int
) -> None:
    """The options every study shares: its training budget, the Table 5 cases the tree runs
    with each trained model, the workers and the output path; the defaults are the study's."""
    parser.add_argument("--episodes", type=int, default=episodes, help="training episodes, tree")
    parser.add_argument("--fig3-episodes", type=int, default=fig3_episodes, help="training episodes, fig3")
    parser.add_argument("--test-episodes", type=int, default=test_episodes, help="held-out episodes per protocol")
    parser.add_argument("--epochs", type=int, default=15)
    parser.add_argument("--tree-cases", default="case2,case4", help="Table 5 cases the tree runs (empty: none)")
    parser.add_argument("--tree-episodes", type=int, default=tree_episodes, help="dev seeds 0.. per case")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", default=None)


def one_thread() -> None:
    import torch

    torch.set_num_threads(1)


def training_windows(cell: Any, settings: TrainSettings) -> dict[str, Windows]:
    """The windows of each protocol's training seeds (0..), with the channels of `settings.inputs`."""
    return {
        p: generate(cell, training_seeds(settings, p), GeneratorSettings(protocol=p, inputs=settings.inputs))
        for p in PROTOCOLS
    }


def held_out_windows(cell: Any, settings: TrainSettings) -> dict[str, Windows]:
    """The windows of each protocol's held-out seeds (1,000,000.., never trained on)."""
    return {
        p: generate(cell, held_out_seeds(settings.test_episodes), GeneratorSettings(protocol=p, inputs=settings.inputs))
        for p in PROTOCOLS
    }


def protocol_windows(cell: Any, settings: TrainSettings) -> tuple[dict[str, Windows], dict[str, Windows]]:
    """Training and held-out windows of every protocol, each protocol on its own."""
    return training_windows(cell, settings), held_out_windows(cell, settings)


def pooled(windows: dict[str, Windows], protocols: tuple[str, ...], channels: int) -> Windows:
    """The windows of `protocols` together, with their first `channels` channels."""
    x = np.concatenate([windows[p][0][..., :channels] for p in protocols])
    return x, np.concatenate([windows[p][1] for p in protocols])


def train_and_score(
    train: Windows, held_out: dict[str, Windows], settings: TrainSettings, out: Path | None = None
) -> dict[str, Any]:
    """A 1DCNN-GRU trained on `train`, its accuracy on each protocol's held-out windows (with
    the same channels), and the model written to `out` if given (a file `--param model=` takes)."""
    channels = train[0].shape[-1]
    started = time.perf_counter()
    net, mean, std, loss = fit("1dcnn-gru", *train, settings)
    row: dict[str, Any] = {"train_windows": len(train[1]), "train_loss": loss}
    row["train_s"] = round(time.perf_counter() - started, 1)
    for protocol, (x, y) in held_out.items():
        metrics = evaluate(net, mean, std, x[..., :channels], y)
        metrics.pop("confusion")
        row[protocol] = metrics
    if out is not None:
        save(net, mean, std, out, settings.inputs)
        row["model"] = str(out)
    return row


def tree_success(
    model: Path, cases: list[str], episodes: int, workers: int, cell_params: dict[str, Any] | None = None
) -> dict[str, dict[str, Any]]:
    """The lock tree with `model` deciding the torques, on dev seeds 0..episodes-1 of each case."""
    results = {}
    for case in cases:
        r = run_case(case, episodes, workers, {"model": str(model)}, 0, cell_params)
        results[case] = {k: r[k] for k in ("episodes", "success_rate", "mean_time_s", "peak_force_n", "failures")}
        print(model.name, case, results[case], flush=True)
    return results
