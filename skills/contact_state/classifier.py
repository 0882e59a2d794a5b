"""Loading a trained contact-state model and classifying one F/T window with it.

An artefact is a torch file holding the architecture name, the weights, the input
normalisation (per-channel mean and std of the training windows) and the window length.

The 1DCNN-GRU of 004 Table 1, which the lock tree's S3-S5 run on every tick, is evaluated by a
numpy transcription of its forward pass (`GruForward`): one window through torch took about
0.5 ms on one thread, mostly operator dispatch for a network of 0.08 M parameters, the numpy
pass about 0.1 ms (issue 11; `benchmarks/throughput.py`). It reproduces torch's logits to
float32 rounding (~1e-5, checked in tests/skills/test_contact_state.py). The other
architectures, Table 2's baselines, run through torch."""

from __future__ import annotations

from collections.abc import Callable
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from pegbt.skills.contact_state.window import INPUTS

MODELS = Path(__file__).resolve().parents[1] / "models"
DEFAULT_MODEL = "contact_state_1dcnn_gru.pt"
ROLE = "contact_state"  # the key under which a Context gives a model in place of the file (an oracle)


def resolve(model: str) -> Path:
    """A path as given if it exists, else a file of that name under skills/models/."""
    path = Path(model)
    return path if path.exists() else MODELS / model


def _conv_weights(weight: np.ndarray) -> np.ndarray:
    """A Conv1d weight (out, in, k) as the (k * in, out) matrix `_conv_same` multiplies by."""
    out, inputs, k = weight.shape
    return np.ascontiguousarray(weight.transpose(2, 1, 0).reshape(k * inputs, out))


def _conv_same(x: np.ndarray, weight: np.ndarray, bias: np.ndarray) -> np.ndarray:
    """torch's Conv1d, kernel 3, padding 1, on (n, length, channels): the cross-correlation
    out[t] = sum_k W_k x[t + k - 1] as one matrix product over the three shifted windows."""
    n, length, channels = x.shape
    padded = np.zeros((n, length + 2, channels), x.dtype)
    padded[:, 1:-1] = x
    shifted = np.concatenate([padded[:, :length], padded[:, 1 : length + 1], padded[:, 2:]], axis=2)
    return shifted @ weight + bias


def _pool2(x: np.ndarray) -> np.ndarray:
    """MaxPool1d(2, ceil_mode=True) along the length: an odd last sample is a window of its own."""
    if x.shape[1] % 2:
        x = np.concatenate([x, x[:, -1:]], axis=1)
    n, length, channels = x.shape
    return x.reshape(n, length // 2, 2, channels).max(axis=2)


class GruForward:
    """The 1DCNN-GRU's forward pass (pegbt.skills.contact_state.networks, arch `1dcnn-gru`) in
    numpy float32, from the network's state dict: conv 6 (or 12) -> 32, ReLU, max-pool, conv 32->64,
    ReLU, max-pool (dropout is the identity in evaluation), a GRU of 128 over the 7 pooled
    steps from a zero state, and the dense layer on its last state. The GRU is torch's
    (gates r, z, n in that order in the stacked weights):
    r = s(W_ir x + b_ir + W_hr h + b_hr), z = s(W_iz x + b_iz + W_hz h + b_hz),
    n = tanh(W_in x + b_in + r (W_hn h + b_hn)), h' = (1 - z) n + z h.
    The sigmoid is taken as s(x) = (1 + tanh(x / 2)) / 2, which never overflows as e^-x does
    for a large negative input, with the halving folded into the r and z rows of the weights
    and biases (a power of two: exact)."""

    def __init__(self, state: dict[str, np.ndarray]) -> None:
        f32 = {name: np.asarray(value, np.float32) for name, value in state.items()}
        self.conv1 = (_conv_weights(f32["conv.0.weight"]), f32["conv.0.bias"])
        self.conv2 = (_conv_weights(f32["conv.3.weight"]), f32["conv.3.bias"])
        self.hidden = f32["rnn.weight_hh_l0"].shape[1]
        h2 = 2 * self.hidden
        self.w_input = np.ascontiguousarray(f32["rnn.weight_ih_l0"].T)
        # the r and z gates add both biases to the input's part; n keeps b_hn inside r (...)
        self.b_input = f32["rnn.bias_ih_l0"].copy()
        self.b_input[:h2] += f32["rnn.bias_hh_l0"][:h2]
        self.w_hidden = np.ascontiguousarray(f32["rnn.weight_hh_l0"].T)
        self.b_hidden_n = f32["rnn.bias_hh_l0"][h2:].copy()
        for gates in (self.w_input, self.w_hidden):
            gates[:, :h2] *= 0.5
        self.b_input[:h2] *= 0.5
        self.w_head = np.ascontiguousarray(f32["head.weight"].T)
        self.b_head = f32["head.bias"]

    def __call__(self, x: np.ndarray) -> np.ndarray:
        """Logits (n, classes) of normalised windows (n, length, 6), float32."""
        x = _pool2(np.maximum(_conv_same(x, *self.conv1), 0.0))
        x = _pool2(np.maximum(_conv_same(x, *self.conv2), 0.0))
        gates_in = x @ self.w_input + self.b_input  # (n, steps, 3 hidden): every step's input at once
        h2 = 2 * self.hidden
        in_rz, in_n = gates_in[:, :, :h2], gates_in[:, :, h2:]
        h = np.zeros((x.shape[0], self.hidden), np.float32)
        for step in range(gates_in.shape[1]):
            g_h = h @ self.w_hidden
            rz = 0.5 + 0.5 * np.tanh(in_rz[:, step] + g_h[:, :h2])  # s() of the unhalved sums
            r, z = rz[:, : self.hidden], rz[:, self.hidden :]
            n = np.tanh(in_n[:, step] + r * (g_h[:, h2:] + self.b_hidden_n))
            h = n + z * (h - n)  # (1 - z) n + z h
        return h @ self.w_head + self.b_head


class ContactStateClassifier:
    def __init__(self, artefact: dict[str, Any]) -> None:
        self.arch = artefact["arch"]
        self.mean = np.asarray(artefact["mean"], np.float32)
        self.std = np.asarray(artefact["std"], np.float32)
        self.length = int(artefact["window"])
        self.inputs = str(artefact.get("inputs", "ft"))  # models from before the input study took F/T
        self.channels = INPUTS[self.inputs]
        if self.arch == "1dcnn-gru":
            state = {name: value.detach().cpu().numpy() for name, value in artefact["state_dict"].items()}
            self._forward: Callable[[np.ndarray], np.ndarray] = GruForward(state)
            return
        import torch

        from pegbt.skills.contact_state.networks import build

        torch.set_num_threads(1)  # one window per tick: threads only contend with the workers
        self.network = build(self.arch, channels=self.channels)
        self.network.load_state_dict(artefact["state_dict"])
        self.network.eval()
        self._forward = self._torch_forward

    def _torch_forward(self, x: np.ndarray) -> np.ndarray:
        import torch

        with torch.inference_mode():
            return self.network(torch.from_numpy(x)).numpy()

    def logits(self, windows: np.ndarray) -> np.ndarray:
        """Class scores (n, 12) for windows (n, length, channels) of compensated, mean-filtered
        wrenches, then the tcp twist: the model takes the leading channels of its input."""
        x = (np.asarray(windows, np.float32)[..., : self.channels] - self.mean) / self.std
        return self._forward(x)

    def predict_batch(self, windows: np.ndarray) -> np.ndarray:
        """Class indices for windows (n, length, channels), as `logits` takes them."""
        return self.logits(windows).argmax(1)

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
