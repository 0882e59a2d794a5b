"""The contact-state classifier: Table 4 labels from geometry, Table 1's network and Table 2's
others, the input window (the learning pipeline is tested in tests/trees)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from pegbt.skills.contact_state.labels import TABLE4_TORQUES, correction_rotation, label_from_geometry, turn_direction
from pegbt.skills.contact_state.window import WrenchWindow
from pegbt.skills.controllers.admittance import Admittance


def _hole_axis(direction: float, tilt: float) -> np.ndarray:
    """The hole axis in tcp that the rotation vector tilt * (cos d, sin d, 0) reaches from +z."""
    axis = np.array([math.cos(direction), math.sin(direction), 0.0])
    return math.cos(tilt) * np.array([0, 0, 1.0]) + math.sin(tilt) * np.cross(axis, [0, 0, 1.0])


@pytest.mark.parametrize("k", range(12))
def test_each_class_is_the_turn_its_table_4_torques_make(k: int) -> None:
    direction = math.atan2(*turn_direction(k)[::-1])
    hole_axis = _hole_axis(direction, math.radians(20))
    assert correction_rotation(hole_axis) == pytest.approx(math.radians(20) * turn_direction(k)[:2])
    assert label_from_geometry(hole_axis) == k
    # eq. 9 in free motion turns the peg at -t_d / B_d: along the class's turn direction
    omega = Admittance.steady_velocity(np.r_[0, 0, 0, TABLE4_TORQUES[k], 0], np.r_[1e3, 1e3, 1e3, 1.6, 1.6, 10])
    assert omega[3:5] / np.linalg.norm(omega[3:5]) == pytest.approx(turn_direction(k))


def test_the_1dcnn_gru_is_table_1_layer_for_layer() -> None:
    torch = pytest.importorskip("torch")
    from pegbt.skills.contact_state.networks import build

    net = build("1dcnn-gru")
    counts = [sum(p.numel() for p in m.parameters()) for m in (net.conv[0], net.conv[3], net.rnn, net.head)]
    assert counts == [608, 6208, 74496, 1548]
    assert net(torch.zeros(2, 25, 6)).shape == (2, 12)
    assert net.conv(torch.zeros(1, 6, 25)).shape == (1, 64, 7)  # 25 -> 13 -> 7 as Table 1


def test_the_window_holds_moving_means_of_the_last_readings() -> None:
    window = WrenchWindow(length=3, mean_of=2)
    for value in (1.0, 3.0, 5.0, 7.0):
        window.push(np.full(6, value))
    assert window.full
    assert window.array()[:, 0] == pytest.approx([2.0, 4.0, 6.0])


@pytest.mark.parametrize("arch", ["1dcnn-gru", "gru", "lstm", "1dcnn", "1dcnn-lstm", "svm"])
def test_every_table_2_method_maps_a_window_to_12_class_scores(arch: str) -> None:
    torch = pytest.importorskip("torch")
    from pegbt.skills.contact_state.networks import build

    assert build(arch)(torch.zeros(3, 25, 6)).shape == (3, 12)


def test_the_window_is_the_moving_mean_numpy_gives_bit_for_bit() -> None:
    from collections import deque

    rng = np.random.default_rng(0)
    raw: deque[np.ndarray] = deque(maxlen=5)
    filtered: deque[np.ndarray] = deque(maxlen=25)
    window = WrenchWindow()
    for k in range(200):
        wrench = rng.standard_normal(6) * 10.0 ** rng.uniform(-3, 3)
        raw.append(wrench)
        filtered.append(np.mean(raw, axis=0))
        window.push(wrench)
        assert window.full == (len(filtered) == 25)
        assert np.array_equal(window.array(), np.array(filtered))
        if k == 100:
            raw.clear(), filtered.clear(), window.clear()


def test_the_numpy_forward_pass_gives_torchs_logits_and_classes() -> None:
    """The shipped 1DCNN-GRU through numpy (what the lock tree runs every tick) against the same
    weights in torch: logits within float32 rounding, the same class for every window."""
    import torch

    from pegbt.skills.contact_state.classifier import DEFAULT_MODEL, load, resolve
    from pegbt.skills.contact_state.networks import from_model_file

    classifier = load(DEFAULT_MODEL)
    net = from_model_file(resolve(DEFAULT_MODEL))
    rng = np.random.default_rng(1)
    windows = (rng.standard_normal((2000, 25, 6)) * 2 * classifier.std + classifier.mean).astype(np.float32)
    with torch.no_grad():
        expected = net(torch.from_numpy((windows - classifier.mean) / classifier.std)).numpy()
    logits = classifier.logits(windows)
    assert np.abs(logits - expected).max() < 1e-5
    assert np.array_equal(logits.argmax(1), expected.argmax(1))
    assert [classifier.predict(w) for w in windows[:50]] == list(expected.argmax(1)[:50])


@pytest.mark.parametrize("channels", [6, 12])
def test_a_model_files_declared_shapes_are_the_torch_networks(channels: int) -> None:
    """`shapes`, which a model file is checked against without torch, names every array of
    networks.build's 1DCNN-GRU state dict with its shape, and the normalisation besides."""
    from pegbt.skills.contact_state.classifier import shapes
    from pegbt.skills.contact_state.networks import build

    state = {name: tuple(value.shape) for name, value in build("1dcnn-gru", channels=channels).state_dict().items()}
    assert shapes(channels) == {"mean": (channels,), "std": (channels,), **state}


def write_model_file(path: Path, header: dict[str, object], arrays: dict[str, np.ndarray]) -> Path:
    np.savez(path, header=np.array(json.dumps(header)), **arrays)
    return path


def shipped_model() -> tuple[dict[str, object], dict[str, np.ndarray]]:
    """The header and arrays of the shipped model file, to write wrong ones from."""
    from pegbt.skills.contact_state.classifier import DEFAULT_MODEL, resolve

    with np.load(resolve(DEFAULT_MODEL), allow_pickle=False) as shipped:
        return json.loads(str(shipped["header"])), {k: shipped[k] for k in shipped.files if k != "header"}


def test_a_bad_model_file_is_an_error_naming_it(tmp_path: Path) -> None:
    """Every way a model file can be wrong is an ArchiveError naming the file (a tree reports it
    at its `model` parameter, tests/trees/test_cli.py): never a traceback from inside the
    forward pass."""
    import torch

    from pegbt.skills.archive import ArchiveError
    from pegbt.skills.contact_state.classifier import load

    header, arrays = shipped_model()
    shape = "rnn.weight_hh_l0 has shape \\(384, 64\\), the 1dcnn-gru of inputs 'ft' has \\(384, 128\\)"
    wrong = {  # file: header, arrays, what the error says after the file's name
        "shape": (header, {**arrays, "rnn.weight_hh_l0": arrays["rnn.weight_hh_l0"][:, :64]}, shape),
        "nan": (header, {**arrays, "head.bias": np.full(12, np.nan, np.float32)}, r"head\.bias is not finite"),
        "std": (header, {**arrays, "std": np.zeros(6, np.float32)}, "std is not positive"),
        "inputs": ({**header, "inputs": "twist"}, arrays, "inputs 'twist' is none of ft, ft_twist"),
        "twelve": ({**header, "inputs": "ft_twist"}, arrays, r"mean has shape \(6,\), .* \(12,\)"),
        "arch": ({**header, "arch": "1dcnn-lstm"}, arrays, "arch '1dcnn-lstm': only the 1dcnn-gru"),
        "window": ({**header, "window": 50}, arrays, "window 50: the states keep 25 readings"),
        "version": ({**header, "version": 2}, arrays, "version 2 is not 1"),
        "missing": (
            header,
            {k: v for k, v in arrays.items() if k != "conv.3.bias"},
            r"not a pegbt contact-state model: no conv\.3\.bias",
        ),
        "strings": (header, {**arrays, "mean": np.array(["a"] * 6)}, "array 'mean' holds <U1 values, not numbers"),
    }
    for name, (head, values, message) in wrong.items():
        with pytest.raises(ArchiveError, match=rf"{name}\.npz: {message}"):
            load(str(write_model_file(tmp_path / f"{name}.npz", head, values)))
    old = {"arch": "1dcnn-gru", "state_dict": {}, "mean": [0.0] * 6, "std": [1.0] * 6, "window": 25}
    torch.save(old, tmp_path / "old.pt")  # the format before
    with pytest.raises(ArchiveError, match=r"old\.pt: not a pegbt contact-state model: no header array; .* --convert"):
        load(str(tmp_path / "old.pt"))
    with pytest.raises(ArchiveError, match=r"gone\.npz: no contact-state model; train one"):
        load(str(tmp_path / "gone.npz"))
