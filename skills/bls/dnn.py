"""002 sec. 4.2.1's comparison: the same wrench -> delta regression with small deep networks,
NN_3, DNN_10, DNN_20 and DNN_50 (that many hidden layers of 64 ReLU units; DNN_50 with residual
connections and dropout), trained by gradient descent on the same normalised data (eq. 2). They
plug into AdjustByContact through `Context.models["adjustment"]` as the BLS does, but learn
nothing incrementally (002 compares them without it). torch is imported when one is built."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

DEPTHS = {"NN_3": 3, "DNN_10": 10, "DNN_20": 20, "DNN_50": 50}
WIDTH = 64


class DeepAdjustment:
    """A trained network with the AdjustmentModel interface: predict (its outputs, trained in mm
    and deg, back in m and rad); add_samples and save refuse."""

    def __init__(self, name: str, network: Any, mean: np.ndarray, std: np.ndarray, scale: np.ndarray) -> None:
        self.name, self.network, self.mean, self.std, self.scale = name, network, mean, std, scale

    def predict(self, x: np.ndarray) -> np.ndarray:
        import torch

        with torch.no_grad():
            inputs = torch.as_tensor((np.atleast_2d(x) - self.mean) / self.std, dtype=torch.float32)
            return self.network(inputs).numpy().astype(float) / self.scale

    def add_samples(self, x: np.ndarray, y: np.ndarray) -> None:
        raise RuntimeError(f"{self.name} does not learn incrementally (002 compares it without)")

    def save(self, path: str | Path) -> Path:
        raise RuntimeError(f"{self.name} is a comparison network: nothing is saved")


def build(name: str, inputs: int = 6, outputs: int = 4, dropout: float = 0.1) -> Any:
    """The torch module for `name` (DEPTHS)."""
    import torch
    from torch import nn

    depth = DEPTHS[name]

    class Residual(nn.Module):
        """A hidden layer with a skip connection and dropout (DNN_50)."""

        def __init__(self) -> None:
            super().__init__()
            self.layer = nn.Sequential(nn.Linear(WIDTH, WIDTH), nn.ReLU(), nn.Dropout(dropout))

        def forward(self, x: torch.Tensor) -> torch.Tensor:
            return x + self.layer(x)

    layers: list[nn.Module] = [nn.Linear(inputs, WIDTH), nn.ReLU()]
    for _ in range(depth - 1):
        layers += [Residual()] if name == "DNN_50" else [nn.Linear(WIDTH, WIDTH), nn.ReLU()]
    layers.append(nn.Linear(WIDTH, outputs))
    return nn.Sequential(*layers)


def train(name: str, x: np.ndarray, y: np.ndarray, epochs: int = 1000, seed: int = 0) -> tuple[DeepAdjustment, float]:
    """Train `name` on (x, y) with Adam on the mean squared error (outputs in mm and deg so the
    four are of one size); returns the model and its final training loss."""
    import torch

    torch.manual_seed(seed)
    torch.set_num_threads(1)  # 16 rows: threads only contend
    mean, std = x.mean(axis=0), np.where(x.std(axis=0) > 1e-12, x.std(axis=0), 1.0)
    scale = np.array([1e3, 1e3, 180 / np.pi, 180 / np.pi])  # m, rad -> mm, deg
    network = build(name)
    inputs = torch.as_tensor((x - mean) / std, dtype=torch.float32)
    targets = torch.as_tensor(y * scale, dtype=torch.float32)
    optimiser = torch.optim.Adam(network.parameters(), lr=1e-3)
    loss = torch.zeros(())
    network.train()
    for _ in range(epochs):
        optimiser.zero_grad()
        loss = torch.nn.functional.mse_loss(network(inputs), targets)
        loss.backward()
        optimiser.step()
    network.eval()
    return DeepAdjustment(name, network, mean, std, scale), float(loss.detach())
