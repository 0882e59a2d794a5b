"""Loading a trained contact-state model and classifying one F/T window with it.

An artefact is a torch file holding the architecture name, the weights, the input
normalisation (per-channel mean and std of the training windows) and the window length."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

MODELS = Path(__file__).resolve().parents[1] / "models"
DEFAULT_MODEL = "contact_state_1dcnn_gru.pt"
ROLE = "contact_state"  # the key under which a Context gives a model in place of the file (an oracle)


def resolve(model: str) -> Path:
    """A path as given if it exists, else a file of that name under skills/models/."""
    path = Path(model)
    return path if path.exists() else MODELS / model


class ContactStateClassifier:
    def __init__(self, artefact: dict[str, Any]) -> None:
        import torch

        from pegbt.skills.contact_state.networks import build

        torch.set_num_threads(1)  # one window per tick: threads only contend with the workers
        self.arch = artefact["arch"]
        self.network = build(self.arch)
        self.network.load_state_dict(artefact["state_dict"])
        self.network.eval()
        self.mean = np.asarray(artefact["mean"], np.float32)
        self.std = np.asarray(artefact["std"], np.float32)
        self.length = int(artefact["window"])

    def predict_batch(self, windows: np.ndarray) -> np.ndarray:
        """Class indices for windows (n, length, 6) of compensated, mean-filtered wrenches."""
        import torch

        x = (np.asarray(windows, np.float32) - self.mean) / self.std
        with torch.no_grad():
            return self.network(torch.from_numpy(x)).argmax(1).numpy()

    def predict(self, window: np.ndarray) -> int:
        return int(self.predict_batch(window[None])[0])


@lru_cache(maxsize=4)
def load(model: str = DEFAULT_MODEL) -> ContactStateClassifier:
    """The classifier stored at `model` (cached: one load per process and file)."""
    import torch

    path = resolve(model)
    if not path.exists():
        raise FileNotFoundError(f"no contact-state model at {path}; train one with `pegbt train contact-state`")
    return ContactStateClassifier(torch.load(path, weights_only=True))
