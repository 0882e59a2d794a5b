"""Loading a trained contact-state model and classifying one F/T window with it, numpy only.

A model file is an .npz (pegbt.skills.archive) of format `pegbt-contact-state`, version 1:
- `header`: `arch` ("1dcnn-gru", 004 Table 1), `window` (25 readings, Table 1's input) and
  `inputs` (a key of window.INPUTS: the leading channels of a reading the model takes);
- `mean`, `std`: the input normalisation, per channel (of the training windows);
- the network's weights under their torch state-dict names, in torch's layout (`shapes`).
`pegbt train contact-state` writes it from the trained torch module (`write_model`); the file of
the same name with .json beside it records that training and its held-out metrics, and nothing
in it is read to classify.

The 1DCNN-GRU, which the lock tree's S3-S5 run on every tick, is evaluated by a numpy
transcription of its forward pass (`GruForward`): one window through torch took about 0.5 ms on
one thread, mostly operator dispatch for a network of 0.08 M parameters, the numpy pass about
0.1 ms (issue 11; `benchmarks/throughput.py`), and importing torch about 2 s more before the first
classification (issue 25). It reproduces torch's logits to float32 rounding (~1e-5, checked in
tests/skills/test_contact_state.py). Table 2's other architectures exist only in training
(`networks.build`): no tree runs them."""

from __future__ import annotations

from collections.abc import Mapping
from functools import lru_cache
from pathlib import Path

import numpy as np

from pegbt.skills.archive import ArchiveError, read_archive, write_archive
from pegbt.skills.contact_state.labels import N_CLASSES
from pegbt.skills.contact_state.window import INPUTS, LENGTH

MODELS = Path(__file__).resolve().parents[1] / "models"
DEFAULT_MODEL = "contact_state_1dcnn_gru.npz"
ROLE = "contact_state"  # the key under which a Context gives a model in place of the file (an oracle)
FORMAT, VERSION = "pegbt-contact-state", 1
ARCH = "1dcnn-gru"
HIDDEN = 128  # the GRU's units (004 Table 1)
CONVERT_HINT = "if it is the torch model of an earlier pegbt: `pegbt train contact-state --convert FILE --out NEW.npz`"


def resolve(model: str) -> Path:
    """A path as given if it exists, else a file of that name under skills/models/."""
    path = Path(model)
    return path if path.exists() else MODELS / model


def shapes(channels: int) -> dict[str, tuple[int, ...]]:
    """Every array of a model file taking `channels` channels, with its shape: the normalisation,
    then 004 Table 1's layers in torch's layout (Conv1d (out, in, kernel); the GRU's gates r, z, n
    stacked in its weights and biases; Linear (out, in)), the names networks.build's state dict
    gives them."""
    return {
        "mean": (channels,),
        "std": (channels,),
        "conv.0.weight": (32, channels, 3),
        "conv.0.bias": (32,),
        "conv.3.weight": (64, 32, 3),
        "conv.3.bias": (64,),
        "rnn.weight_ih_l0": (3 * HIDDEN, 64),
        "rnn.weight_hh_l0": (3 * HIDDEN, HIDDEN),
        "rnn.bias_ih_l0": (3 * HIDDEN,),
        "rnn.bias_hh_l0": (3 * HIDDEN,),
        "head.weight": (N_CLASSES, HIDDEN),
        "head.bias": (N_CLASSES,),
    }


ARRAYS = tuple(shapes(INPUTS["ft"]))  # the names are those of every input


def _check(path: Path, inputs: object, arrays: Mapping[str, np.ndarray]) -> None:
    """Raise ArchiveError unless `arrays` are the model of `inputs` that `shapes` declares, finite,
    with a positive std (it divides)."""
    if not isinstance(inputs, str) or inputs not in INPUTS:
        raise ArchiveError(path, f"inputs {inputs!r} is none of {', '.join(INPUTS)}")
    for name, shape in shapes(INPUTS[inputs]).items():
        if name not in arrays:
            raise ArchiveError(path, f"no {name} array")
        if np.shape(arrays[name]) != shape:
            raise ArchiveError(
                path, f"{name} has shape {np.shape(arrays[name])}, the {ARCH} of inputs {inputs!r} has {shape}"
            )
        if not np.all(np.isfinite(arrays[name])):
            raise ArchiveError(path, f"{name} is not finite")
    if not np.all(np.asarray(arrays["std"]) > 0):
        raise ArchiveError(path, "std is not positive")


def write_model(path: Path, inputs: str, arrays: Mapping[str, np.ndarray]) -> None:
    """Write the model of `inputs` (`arrays` as `shapes` declares them, as float32) to `path`;
    raises ArchiveError, naming `path`, for arrays `read_model` would refuse."""
    _check(path, inputs, arrays)
    path.parent.mkdir(parents=True, exist_ok=True)
    header = {"format": FORMAT, "version": VERSION, "arch": ARCH, "window": LENGTH, "inputs": inputs}
    write_archive(path, header, {name: np.asarray(arrays[name], np.float32) for name in ARRAYS})


def read_model(path: Path) -> tuple[str, dict[str, np.ndarray]]:
    """The inputs and the arrays of the model file at `path`, checked against `shapes`; raises
    ArchiveError naming the file for anything else."""
    try:
        header, arrays = read_archive(path, FORMAT, VERSION, ARRAYS, "contact-state model")
    except ArchiveError as exc:
        if path.suffix == ".pt":  # the format before this one
            raise ArchiveError(path, f"{exc.problem}; {CONVERT_HINT}") from None
        raise
    if header.get("arch") != ARCH:
        raise ArchiveError(path, f"arch {header.get('arch')!r}: only the {ARCH} (004 Table 1) runs in a tree")
    if header.get("window") != LENGTH:
        raise ArchiveError(path, f"window {header.get('window')!r}: the states keep {LENGTH} readings")
    _check(path, header.get("inputs"), arrays)
    return header["inputs"], arrays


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

    def __init__(self, state: Mapping[str, np.ndarray]) -> None:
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
    """A model's normalisation and forward pass (`read_model`'s inputs and arrays)."""

    def __init__(self, inputs: str, arrays: Mapping[str, np.ndarray]) -> None:
        self.inputs = inputs
        self.channels = INPUTS[inputs]
        self.mean = np.asarray(arrays["mean"], np.float32)
        self.std = np.asarray(arrays["std"], np.float32)
        self._forward = GruForward(arrays)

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
    """The classifier stored at `model`, a path or a file in skills/models (cached: one load per
    process and file); raises ArchiveError naming the file if it is missing or not a model."""
    path = resolve(model)
    if not path.exists():
        raise ArchiveError(path, "no contact-state model; train one with `pegbt train contact-state`")
    return ContactStateClassifier(*read_model(path))
