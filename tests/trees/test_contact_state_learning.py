"""The contact-state learning pipeline: the data protocols run the lock tree itself with an
oracle, the shipped model's accuracy on held-out windows the cell generates here, and
`pegbt train contact-state` reproducible by seed."""

from __future__ import annotations

import json

import numpy as np
import pytest

from pegbt.skills.contact_state.classifier import DEFAULT_MODEL, resolve


@pytest.mark.parametrize("protocol", ["fig3", "tree"])
def test_the_shipped_model_reaches_its_reported_accuracy_on_fresh_held_out_windows(protocol: str) -> None:
    from pegbt.sim import load_cell
    from pegbt.skills.contact_state.classifier import load
    from pegbt.trees.learning.contact_state.data import GeneratorSettings, generate
    from pegbt.trees.learning.contact_state.train import held_out_seeds

    metrics = json.loads(resolve(DEFAULT_MODEL).with_suffix(".json").read_text())
    reported = metrics["held_out"][protocol]["accuracy"]
    # seeds beyond the benchmark's held-out range: never used in training or in the metrics;
    # twelve episodes, under fig3 one per class of Fig. 3
    seeds = held_out_seeds(12, offset=50_000)
    x, y = generate(load_cell("inclined_lock"), seeds, GeneratorSettings(protocol=protocol))
    assert len(y) > 100
    if protocol == "fig3":
        assert set(y.tolist()) == set(range(12))
    accuracy = float((load(DEFAULT_MODEL).predict_batch(x) == y).mean())
    assert accuracy >= reported - 0.1, f"{accuracy:.3f} on {len(y)} windows vs {reported:.3f} reported"


def test_pegbt_train_contact_state_is_reproducible_by_seed(tmp_path) -> None:
    """Two runs with one seed write the same model file, byte for byte, which loads without
    torch; the metrics beside it name both held-out protocols."""
    from pegbt.skills.contact_state.classifier import load
    from pegbt.trees.cli.main import main

    sizes = ["--episodes", "2", "--fig3-episodes", "3", "--test-episodes", "2", "--epochs", "2", "--seed", "7"]
    for name in ("a.npz", "b.npz"):
        assert main(["train", "contact-state", "--out", str(tmp_path / name), *sizes]) == 0
    assert (tmp_path / "a.npz").read_bytes() == (tmp_path / "b.npz").read_bytes()
    assert load(str(tmp_path / "a.npz")).inputs == "ft"
    metrics = json.loads((tmp_path / "a.json").read_text())
    assert set(metrics["held_out"]) == {"tree", "fig3"}
    assert metrics["settings"]["seed"] == 7 and metrics["train_windows"] > 0


def test_convert_writes_an_earlier_torch_model_through_the_training_export(tmp_path, capsys) -> None:
    """`pegbt train contact-state --convert` writes a torch model of an earlier pegbt through the
    export training uses: the model a network trained and saved in torch gives, byte for byte.
    Anything but such a file, and an --out that is not .npz, is a bad input naming it."""
    import torch

    from pegbt.skills.contact_state.networks import build
    from pegbt.trees.cli.main import main
    from pegbt.trees.learning.contact_state.train import save

    def convert(source: str, out: str) -> int:
        return main(["train", "contact-state", "--convert", str(tmp_path / source), "--out", str(tmp_path / out)])

    torch.manual_seed(0)
    net = build("1dcnn-gru")
    mean, std = np.linspace(-1, 1, 6, dtype=np.float32), np.linspace(1, 2, 6, dtype=np.float32)
    artefact = {"arch": "1dcnn-gru", "state_dict": net.state_dict(), "mean": mean.tolist(), "std": std.tolist()}
    torch.save({**artefact, "window": 25, "seed": 0}, tmp_path / "old.pt")  # what pegbt wrote before the .npz
    assert convert("old.pt", "a.npz") == 0
    save(net, mean, std, tmp_path / "b.npz", "ft")
    assert (tmp_path / "a.npz").read_bytes() == (tmp_path / "b.npz").read_bytes()
    torch.save({**artefact, "arch": "lstm"}, tmp_path / "lstm.pt")
    assert convert("lstm.pt", "c.npz") == convert("a.npz", "d.npz") == convert("old.pt", "e.pt") == 2
    err = capsys.readouterr().err
    assert "lstm.pt: not a torch contact-state model of pegbt (ValueError: arch 'lstm': only the 1dcnn-gru" in err
    assert "a.npz: not a torch contact-state model of pegbt" in err
    assert "e.pt: --out: a model file ends in .npz" in err
    assert not any((tmp_path / name).exists() for name in ("c.npz", "d.npz", "e.pt", "e.pt.npz"))


def test_the_tree_protocol_records_what_the_lock_trees_own_states_meet() -> None:
    """The windows come from the tree itself: the oracle is asked only while the classified
    states run, and the episode ends once Fit is done (C4), with the tree's own parameters."""
    from pegbt.sim import load_cell
    from pegbt.skills.contact_state.classifier import ROLE
    from pegbt.trees.engine.loader import load_tree
    from pegbt.trees.engine.runner import run_episode
    from pegbt.trees.learning.contact_state.data import ContactStateOracle, GeneratorSettings, WindowRecorder

    settings = GeneratorSettings()
    tree = load_tree(settings.tree)
    rng = np.random.default_rng([0, 4])
    oracle, recorder = ContactStateOracle(rng, settings, None), WindowRecorder(rng, settings, None)
    result = run_episode(tree, load_cell("inclined_lock"), 0, observers=(oracle, recorder), models={ROLE: oracle})
    assert result.reason == "C4: Fit is done"
    states = [p.rsplit("/", 1)[-1] for p in result.visited("*/S?_*")]
    assert states[:4] == ["S1_Approach", "S2_Contact", "S3_Align", "S4_Fit"]
    assert states[4:] in ([], ["S5_Insertion"])  # S5 may start in the tick Fit ends, then the episode does
    assert len(recorder.windows) == len(recorder.labels) > 10
    assert all(w.shape == (25, 6) for w in recorder.windows)


def test_table_2s_random_split_is_004s_70_30_of_the_recordings_and_the_seed_split_keeps_seeds_apart() -> None:
    """004 sec. 4.1 splits its recordings 70/30 at random: every window lands on exactly one
    side, the same seed splits the same way; the held-out protocol never shares a seed."""
    from benchmarks.contact_state import random_split
    from pegbt.trees.learning.contact_state.train import TrainSettings, held_out_seeds, training_seeds

    x = np.arange(1000 * 2, dtype=float).reshape(1000, 1, 2)
    y = np.arange(1000) % 12
    (x_train, y_train), (x_test, y_test) = random_split(x, y, seed=0)
    assert (len(y_train), len(y_test)) == (700, 300)
    seen = np.concatenate([x_train[:, 0, 0], x_test[:, 0, 0]])
    assert sorted(seen.tolist()) == x[:, 0, 0].tolist()
    assert np.array_equal(random_split(x, y, seed=0)[1][0], x_test)
    assert not np.array_equal(random_split(x, y, seed=1)[1][0], x_test)
    settings = TrainSettings(fig3_episodes=240)
    assert not set(training_seeds(settings, "fig3")) & set(held_out_seeds(60))


def test_table_2_trained_on_some_methods_lists_exactly_those_in_the_order_trained() -> None:
    """`--methods` trains a subset (the full budget without the slowest network): the table shows
    those rows, in the order they were trained, and no row for a method that never trained."""
    from benchmarks.contact_state import markdown

    row = {"train_s": 1.0, "train_accuracy": 0.9, "random": {"accuracy": 0.5}}
    settings = {"fig3_episodes": 3, "epochs": 2, "test_episodes": 2}
    results = {
        "random": {
            "train_windows": 7,
            "test_windows": 3,
            "methods": {"svm": row, "1dcnn-gru": row},
            "settings": settings,
            "ended": "2026-12-16 12:00 UTC",
            "load_average_at_end": [1.0, 1.0, 1.0],
        }
    }
    lines = [line for line in markdown("fig3", results).splitlines() if line.startswith("| ") and "%" in line]
    assert [line.split(" | ")[0] for line in lines] == ["| svm", "| 1dcnn-gru"]


def test_table_2s_noted_windows_are_the_generators_own_with_the_geometry_of_each() -> None:
    """The benchmark's windows carry their episode, order, tilt and direction error without
    changing a reading: the same windows as `generate`, each inside the fig3 protocol's bounds."""
    import math

    from benchmarks._contact_state_windows import generate_noted
    from pegbt.sim import load_cell
    from pegbt.trees.learning.contact_state.data import GeneratorSettings, generate

    cell, settings = load_cell("inclined_lock"), GeneratorSettings(protocol="fig3")
    seeds = range(5, 7)
    x, y = generate(cell, seeds, settings)
    noted = generate_noted(cell, seeds, settings)
    assert np.array_equal(noted["x"], x) and np.array_equal(noted["y"], y) and len(y) > 10
    assert sorted(set(noted["seed"].tolist())) == [5, 6]
    first = noted["seed"] == 5
    assert noted["order"][first].tolist() == list(range(int(first.sum())))
    assert (noted["tilt"] >= settings.label_below).all() and (noted["tilt"] <= math.radians(35)).all()
    assert (noted["off"] <= settings.direction_tolerance + 1e-9).all()
    assert noted["align_readings"].max() == 25 and (noted["align_readings"] >= 1).all()


def test_table_2s_docs_keep_the_analysis_round_the_table_the_benchmark_rewrites() -> None:
    from benchmarks.contact_state import TABLE_END, TABLE_START, with_table

    document = f"# Analysis\n\nby hand\n\n{TABLE_START}\nold table\n{TABLE_END}\n\nmore by hand\n"
    rewritten = with_table(document, "new table\n")
    assert rewritten == f"# Analysis\n\nby hand\n\n{TABLE_START}\nnew table\n{TABLE_END}\n\nmore by hand\n"
    assert with_table("", "t\n") == f"{TABLE_START}\nt\n{TABLE_END}\n"
