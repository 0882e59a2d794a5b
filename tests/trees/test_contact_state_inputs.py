"""The classifier's inputs (issue 14's input study): the window the lock tree's states keep holds
the F/T reading and then the tcp twist; a model takes the leading channels its input names, so
Table 1's F/T models see exactly what they saw before."""

from __future__ import annotations

import numpy as np
import pytest


def test_a_twist_window_is_the_ft_window_followed_by_the_moving_peg_s_twist() -> None:
    from pegbt.sim import load_cell
    from pegbt.trees.learning.contact_state.data import GeneratorSettings, generate

    cell = load_cell("inclined_lock")
    ft, labels = generate(cell, [5], GeneratorSettings(protocol="fig3"))
    both, both_labels = generate(cell, [5], GeneratorSettings(protocol="fig3", inputs="ft_twist"))
    assert ft.shape[1:] == (25, 6) and both.shape == (*ft.shape[:2], 12)
    assert np.array_equal(both[..., :6], ft) and np.array_equal(both_labels, labels)
    # Align turns the peg: the angular twist about the tcp x, y axes is far from zero
    assert np.abs(both[..., 9:11]).max() > 0.05
    with pytest.raises(ValueError, match="unknown inputs"):
        generate(cell, [5], GeneratorSettings(protocol="fig3", inputs="twist"))


def test_a_model_takes_the_leading_channels_of_its_input(tmp_path) -> None:
    """A trained network exported to its model file (what `pegbt train contact-state` writes)
    gives through numpy the trained torch module's logits, on 6 and on 12 channels; an F/T model
    given a 12-channel window classifies it as its 6 F/T channels."""
    import torch

    from pegbt.skills.contact_state.classifier import load
    from pegbt.trees.learning.contact_state.train import TrainSettings, fit, save

    rng = np.random.default_rng(3)
    windows = rng.standard_normal((64, 25, 12)).astype(np.float32)
    y = rng.integers(0, 12, 64)
    settings = TrainSettings(epochs=1)
    for inputs, channels in (("ft", 6), ("ft_twist", 12)):
        net, mean, std, _ = fit("1dcnn-gru", windows[..., :channels], y, settings)
        save(net, mean, std, tmp_path / f"{inputs}.npz", inputs)
        classifier = load(str(tmp_path / f"{inputs}.npz"))
        assert classifier.inputs == inputs
        with torch.no_grad():
            expected = net(torch.from_numpy((windows[..., :channels] - mean) / std)).numpy()
        assert np.abs(classifier.logits(windows) - expected).max() < 1e-5
        assert np.array_equal(classifier.logits(windows), classifier.logits(windows[..., :channels]))
