"""The 1DCNN-GRU of 004 Table 1 and the baselines of 004 Table 2 (GRU, LSTM, 1DCNN,
1DCNN-LSTM, and the SVM of its reference [8] as a linear multi-class SVM on the flattened
window), in torch. For training and for checking the numpy forward pass a tree runs
(classifier.GruForward) against: torch is imported inside the functions, never at module import."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pegbt.skills.contact_state.classifier import ARCH, read_model
from pegbt.skills.contact_state.window import INPUTS

ARCHITECTURES = ("1dcnn-gru", "gru", "lstm", "1dcnn", "1dcnn-lstm", "svm")
MARGIN_LOSS = ("svm",)  # trained on the multi-class hinge loss with an L2 penalty, not cross-entropy


def build(arch: str, n_classes: int = 12, channels: int = 6, length: int = 25, dropout: float = 0.25) -> Any:
    """A torch module mapping (batch, length, channels) to class logits (batch, n_classes).

    1dcnn-gru is 004 Table 1 layer for layer: Conv1D 32 (k 3, same) -> MaxPool 2 (25 -> 13) ->
    Conv1D 64 -> MaxPool 2 (13 -> 7) -> Dropout -> GRU 128 -> Dense 12; 608, 6208, 74496 and
    1548 parameters as the table lists."""
    import torch
    from torch import nn

    if arch not in ARCHITECTURES:
        raise ValueError(f"unknown architecture {arch!r}; one of {', '.join(ARCHITECTURES)}")

    def features() -> nn.Module:
        return nn.Sequential(
            nn.Conv1d(channels, 32, 3, padding=1),
            nn.ReLU(),
            nn.MaxPool1d(2, ceil_mode=True),
            nn.Conv1d(32, 64, 3, padding=1),
            nn.ReLU(),
            nn.MaxPool1d(2, ceil_mode=True),
            nn.Dropout(dropout),
        )

    class Recurrent(nn.Module):
        """Optional conv front end, then a GRU or LSTM whose last hidden state feeds Dense."""

        def __init__(self, cell: str, conv: bool) -> None:
            super().__init__()
            self.conv = features() if conv else None
            rnn = nn.GRU if cell == "gru" else nn.LSTM
            self.rnn = rnn(64 if conv else channels, 128, batch_first=True)
            self.head = nn.Linear(128, n_classes)

        def forward(self, x: torch.Tensor) -> torch.Tensor:
            if self.conv is not None:
                x = self.conv(x.transpose(1, 2)).transpose(1, 2)
            out, _ = self.rnn(x)
            return self.head(out[:, -1])

    class Convolutional(nn.Module):
        def __init__(self) -> None:
            super().__init__()
            self.conv = features()
            self.head = nn.Linear(64 * ((length + 3) // 4), n_classes)

        def forward(self, x: torch.Tensor) -> torch.Tensor:
            return self.head(self.conv(x.transpose(1, 2)).flatten(1))

    if arch == "svm":  # one hyperplane per class over the window: Weston-Watkins hinge loss in training
        return nn.Sequential(nn.Flatten(), nn.Linear(length * channels, n_classes))
    if arch == "1dcnn":
        return Convolutional()
    cell = "gru" if arch.endswith("gru") else "lstm"
    return Recurrent(cell, conv=arch.startswith("1dcnn"))


def from_model_file(path: Path) -> Any:
    """The torch module of the model file at `path` (classifier.read_model), in evaluation mode:
    the network the numpy forward pass is checked and timed against."""
    import torch

    inputs, arrays = read_model(path)
    net = build(ARCH, channels=INPUTS[inputs])
    net.load_state_dict({name: torch.from_numpy(arrays[name]) for name in net.state_dict()})
    net.eval()
    return net
