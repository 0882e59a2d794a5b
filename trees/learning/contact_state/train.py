"""Training and evaluating the contact-state classifiers (004 sec. 4.1, Table 2) on windows the
data generator takes from a cell under one or both of its protocols (`tree`, what the tree's
states meet, for the shipped model; `fig3`, 004's own, for Table 2). Training seeds and held-out
seeds never overlap; accuracy is always reported on held-out windows of both protocols."""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from pegbt.core.files import write_atomically
from pegbt.skills.contact_state.classifier import ARCH, write_model
from pegbt.skills.contact_state.labels import N_CLASSES
from pegbt.skills.contact_state.window import INPUTS
from pegbt.trees.learning.contact_state.data import PROTOCOLS, GeneratorSettings, generate

HELD_OUT_SEEDS = 1_000_000  # episodes for testing start here; training uses 0, 1, 2, ...


@dataclass(frozen=True)
class TrainSettings:
    arch: str = ARCH
    seed: int = 0
    protocols: tuple[str, ...] = ("tree", "fig3")  # the data protocols trained on
    train_episodes: int = 400  # under `tree`
    fig3_episodes: int = 720  # under `fig3` (004 Fig. 3)
    test_episodes: int = 120  # held out, per protocol
    epochs: int = 30
    batch: int = 64
    lr: float = 2e-3
    inputs: str = "ft"  # the window's channels (skills.contact_state.window.INPUTS): Table 1's F/T


def episodes(settings: TrainSettings, protocol: str) -> int:
    return settings.fig3_episodes if protocol == "fig3" else settings.train_episodes


def training_seeds(settings: TrainSettings, protocol: str = "tree") -> range:
    n = episodes(settings, protocol)
    return range(settings.seed * n, settings.seed * n + n)


def held_out_seeds(n: int, offset: int = 0) -> range:
    return range(HELD_OUT_SEEDS + offset, HELD_OUT_SEEDS + offset + n)


def fit(
    arch: str, x: np.ndarray, y: np.ndarray, settings: TrainSettings, on_epoch: Callable[[], None] | None = None
) -> tuple[Any, np.ndarray, np.ndarray, float]:
    """Train one network; returns it with the input normalisation and the last epoch's loss."""
    import torch

    from pegbt.skills.contact_state.networks import MARGIN_LOSS, build

    torch.manual_seed(settings.seed)
    rng = np.random.default_rng(settings.seed)
    mean = x.reshape(-1, x.shape[-1]).mean(0)
    std = x.reshape(-1, x.shape[-1]).std(0) + 1e-6
    xt = torch.from_numpy(((x - mean) / std).astype(np.float32))
    yt = torch.from_numpy(y)
    net = build(arch, N_CLASSES, channels=x.shape[-1])
    margin = arch in MARGIN_LOSS
    optimiser = torch.optim.Adam(net.parameters(), lr=settings.lr, weight_decay=1e-4 if margin else 0.0)
    schedule = torch.optim.lr_scheduler.CosineAnnealingLR(optimiser, settings.epochs)
    loss_fn = torch.nn.MultiMarginLoss() if margin else torch.nn.CrossEntropyLoss()
    loss_value = float("nan")
    for _ in range(settings.epochs):
        net.train()
        order = torch.from_numpy(rng.permutation(len(xt)))
        total = 0.0
        for start in range(0, len(order), settings.batch):
            idx = order[start : start + settings.batch]
            optimiser.zero_grad()
            loss = loss_fn(net(xt[idx]), yt[idx])
            loss.backward()
            optimiser.step()
            total += float(loss.detach()) * len(idx)
        schedule.step()
        loss_value = total / len(xt)
        if on_epoch is not None:
            on_epoch()
    net.eval()
    return net, mean.astype(np.float32), std.astype(np.float32), loss_value


def logits(net: Any, mean: np.ndarray, std: np.ndarray, x: np.ndarray) -> Any:
    """The network's class scores (a torch tensor) for raw windows, normalised as in training."""
    import torch

    with torch.no_grad():
        return net(torch.from_numpy(((x - mean) / std).astype(np.float32)))


def evaluate(net: Any, mean: np.ndarray, std: np.ndarray, x: np.ndarray, y: np.ndarray) -> dict[str, Any]:
    """Accuracy, cross-entropy and confusion matrix on windows (the metrics of 004 Table 2)."""
    import torch

    scores = logits(net, mean, std, x)
    loss = float(torch.nn.functional.cross_entropy(scores, torch.from_numpy(y)))
    predicted = scores.argmax(1).numpy()
    confusion = np.zeros((N_CLASSES, N_CLASSES), int)
    np.add.at(confusion, (y, predicted), 1)
    # a neighbouring class still turns the peg within 45 deg of the right way
    near = np.minimum((predicted - y) % N_CLASSES, (y - predicted) % N_CLASSES) <= 1
    return {
        "accuracy": float((predicted == y).mean()),
        "within_one_class": float(near.mean()),
        "loss": loss,
        "windows": len(y),
        "confusion": confusion.tolist(),
    }


def save(net: Any, mean: np.ndarray, std: np.ndarray, out: Path, inputs: str) -> None:
    """Export a trained 1DCNN-GRU with its input normalisation to `out`: the .npz model file the
    tree loads with numpy alone (classifier.write_model, which refuses any other network)."""
    weights = {name: value.detach().cpu().numpy() for name, value in net.state_dict().items()}
    write_model(out, inputs, {"mean": mean, "std": std, **weights})


def read_torch_model(source: Path) -> tuple[Any, np.ndarray, np.ndarray, str]:
    """A model file of pegbt before the .npz format (a torch dict of `arch`, `state_dict`,
    `mean`, `std`, `window` and `inputs`) as `fit` returns a network: the torch module, loaded,
    its mean and std, and its inputs, for `save` to write as training does (`pegbt train
    contact-state --convert`). Raises what torch.load and load_state_dict raise for a file that
    is not one."""
    import torch

    from pegbt.skills.contact_state.networks import build

    artefact = torch.load(source, weights_only=True)
    if artefact["arch"] != ARCH:
        raise ValueError(f"arch {artefact['arch']!r}: only the {ARCH} runs in a tree")
    inputs = str(artefact.get("inputs", "ft"))  # models from before the input study took F/T
    net = build(ARCH, N_CLASSES, channels=INPUTS[inputs])
    net.load_state_dict(artefact["state_dict"])
    net.eval()
    mean, std = (np.asarray(artefact[key], np.float32) for key in ("mean", "std"))
    return net, mean, std, inputs


Progress = Callable[[str], None]
"""Told "episode" after each generated episode and "epoch" after each training epoch."""

Windows = tuple[np.ndarray, np.ndarray]


def total_episodes(settings: TrainSettings) -> int:
    """Episodes `dataset` runs: training under the chosen protocols, held out under all."""
    return sum(episodes(settings, p) for p in settings.protocols) + len(PROTOCOLS) * settings.test_episodes


def dataset(cell: Any, settings: TrainSettings, progress: Progress | None = None) -> tuple[Windows, dict[str, Windows]]:
    """The training windows of `settings.protocols` together, and the held-out windows of every
    protocol."""
    tick = progress or (lambda _: None)
    unknown = set(settings.protocols) - set(PROTOCOLS)
    if unknown or not settings.protocols:
        raise ValueError(f"protocols must be some of {', '.join(PROTOCOLS)}, not {sorted(unknown)}")
    train, held_out = [], {}
    for protocol in PROTOCOLS:
        s = GeneratorSettings(protocol=protocol, inputs=settings.inputs)
        if protocol in settings.protocols:
            train.append(generate(cell, training_seeds(settings, protocol), s, lambda: tick("episode")))
        held_out[protocol] = generate(cell, held_out_seeds(settings.test_episodes), s, lambda: tick("episode"))
    x, y = (np.concatenate(parts) for parts in zip(*train, strict=True))
    return (x, y), held_out


def train_contact_state(
    cell: Any, out: Path, settings: TrainSettings, progress: Progress | None = None
) -> dict[str, Any]:
    """Generate data from `cell`, train `settings.arch` (the 1DCNN-GRU), write the model to
    `out` and its training settings and metrics next to it (`out` with .json). Same seed, same
    model."""
    if settings.arch != ARCH:  # refused before the hour of data generation, not after it
        raise ValueError(f"only the {ARCH} is written as a model file the tree runs, not {settings.arch!r}")
    tick = progress or (lambda _: None)
    started = time.perf_counter()
    (x_train, y_train), held_out = dataset(cell, settings, progress)
    generated = time.perf_counter()
    net, mean, std, train_loss = fit(settings.arch, x_train, y_train, settings, on_epoch=lambda: tick("epoch"))
    trained = time.perf_counter()
    metrics = {
        "arch": settings.arch,
        "settings": asdict(settings),
        "train_windows": len(y_train),
        "train_class_counts": np.bincount(y_train, minlength=N_CLASSES).tolist(),
        "train_loss": train_loss,
        "held_out": {protocol: evaluate(net, mean, std, *windows) for protocol, windows in held_out.items()},
        "held_out_seeds": [HELD_OUT_SEEDS, HELD_OUT_SEEDS + settings.test_episodes],
        "generate_s": round(generated - started, 1),
        "train_s": round(trained - generated, 1),
    }
    save(net, mean, std, out, settings.inputs)
    write_atomically(out.with_suffix(".json"), json.dumps(metrics, indent=2) + "\n")
    return metrics
