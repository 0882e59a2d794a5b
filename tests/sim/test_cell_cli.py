"""The cell commands as a user runs them: show, params, validate, render."""

from __future__ import annotations

import matplotlib.image
import numpy as np
import pytest

from pegbt.trees.cli.main import main


def test_cell_show_names_the_clearance(capsys) -> None:
    assert main(["cell", "show", "round_hole"]) == 0
    assert "clearance   0.3 mm on the diameter" in capsys.readouterr().out


def test_cell_params_lists_override_paths(capsys) -> None:
    assert main(["cell", "params"]) == 0
    out = capsys.readouterr().out
    assert "fixture.tilt" in out and "sensors.force_torque.filter" in out


def test_cell_validate_reports_file_line_col(tmp_path, capsys) -> None:
    broken = tmp_path / "bad.yaml"
    broken.write_text("pegcell: 1\nname: bad\nfixture:\n  kind: round_hol\n")
    assert main(["cell", "validate", str(broken)]) == 2
    err = capsys.readouterr().err
    assert f"{broken}:4:9: fixture: kind: 'round_hol' is not one of" in err
    assert "did you mean 'round_hole'?" in err
    assert main(["cell", "show", "round_hole", "--cell-param", "fixture.tilt=20 dg"]) == 2
    assert "--cell-param fixture.tilt: fixture: tilt: unknown unit 'dg'" in capsys.readouterr().err


def test_cell_render_writes_a_picture(tmp_path) -> None:
    out = tmp_path / "cell.png"
    assert main(["cell", "render", "keyhole", "--out", str(out), "--width", "96", "--height", "72"]) == 0
    pixels = matplotlib.image.imread(out)
    assert pixels.shape[:2] == (72, 96)
    assert np.ptp(pixels[..., :3]) > 0.2  # a scene, not a blank frame


def test_cell_render_marks_the_true_and_perceived_holes_and_captions_the_cell(tmp_path) -> None:
    from matplotlib.colors import to_rgb

    from pegbt.sim.render import PERCEIVED, TRUE

    out = tmp_path / "cell.png"
    assert main(["cell", "render", "round_hole", "--out", str(out)]) == 0
    pixels = matplotlib.image.imread(out)[..., :3]
    assert pixels.shape[:2] == (480, 640)

    def near(colour: str) -> int:
        return int((np.abs(pixels - np.array(to_rgb(colour))).max(axis=2) < 0.1).sum())

    assert near(TRUE) > 30 and near(PERCEIVED) > 30  # both outlines, and their legend entries
    caption = pixels[-15:, :300]  # the caption's light box along the bottom edge
    assert caption.mean() > 0.5  # black background there without it


def test_cell_render_from_afar_shows_the_arm_and_refuses_a_bad_distance(tmp_path, capsys) -> None:
    near, far = tmp_path / "near.png", tmp_path / "far.png"
    arm = ["--cell-param", "embodiment.kind=ur5e", "--width", "96", "--height", "72"]
    assert main(["cell", "render", "round_hole", "--out", str(near), *arm]) == 0
    assert main(["cell", "render", "round_hole", "--out", str(far), "--distance", "1.6", *arm]) == 0
    assert np.abs(matplotlib.image.imread(near) - matplotlib.image.imread(far)).mean() > 0.02
    with pytest.raises(SystemExit) as exit_:
        main(["cell", "render", "round_hole", "--out", str(near), "--distance", "-1"])
    assert exit_.value.code == 2
    assert "a camera distance from 0.01 to 20 m, got -1" in capsys.readouterr().err


def test_the_picture_lights_the_plate_and_shows_its_bore() -> None:
    """The plate is lit (the cell's own spot light aims at the world origin, half a metre away)
    and the bore's opening reads darker than the plate around it: its walls face away from the
    light. The cell's model is left as it was: its camera sees what it saw."""
    from pegbt.sim import load_cell
    from pegbt.sim.render import scene_view

    cell = load_cell("round_hole", {})
    episode = cell.episode(0)
    lights = episode.model.light_diffuse.copy()
    view = scene_view(cell, episode, 320, 240)
    hole, radius = episode.task.true_hole_pose(), cell.config.target_hole.size / 2

    def brightness(offsets: list[np.ndarray]) -> np.ndarray:
        pixels = [view.project(hole.position + offset)[0] for offset in offsets]
        return np.array([view.pixels[round(v), round(u)].mean() for u, v in pixels])

    plate = brightness([2 * radius * d for d in (view.front, view.right, -view.right)])
    opening = brightness([0.6 * radius * d for d in (view.front, -view.front, -view.right)])
    assert plate.min() > 120  # of 255: a grey plate, not the dark cube of an unlit one
    assert opening.max() < plate.min() - 30
    assert np.array_equal(episode.model.light_diffuse, lights) and episode.model.nlight == 1
    episode.close()
