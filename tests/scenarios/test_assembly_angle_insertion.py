"""000's tilted insertion on the round_hole cell, with real physics: the three-point-contact
search from a vision error and the generalised insertion."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pegbt.core.pose import Pose
from pegbt.trees.engine.observers import Observer, Run
from pegbt.trees.results.result import EpisodeResult

SEARCH = """\
pegbt: 1
name: search
cell: round_hole
root:
  skill: ThreePointContact
  timeout: "8 s"
"""


class MouthProbe(Observer):
    """Reads the ground truth once the episode ends: is the tip in the hole's mouth?"""

    def episode_ended(self, run: Run, result: EpisodeResult) -> None:
        self.in_mouth = run.episode.task.tip_in_mouth()


def _vision_error(x: str, y: str) -> dict[str, object]:
    return {
        "sensors.perception.error_centre": 0,
        "sensors.perception.error_edge": 0,
        "sensors.perception.angle_error": 0,
        "sensors.perception.bias": [x, y, "0 mm"],
    }


@pytest.mark.parametrize(("seed", "x", "y"), [(0, "3 mm", "0 mm"), (1, "0 mm", "-3 mm"), (3, "-2.1 mm", "2.1 mm")])
def test_three_point_contact_from_a_3_mm_vision_error_ends_in_contact(
    pegbt_run, tmp_path: Path, seed: int, x: str, y: str
) -> None:
    tree = tmp_path / "search.yaml"
    tree.write_text(SEARCH)
    probe = MouthProbe()
    result = pegbt_run(str(tree), seed=seed, cell_params=_vision_error(x, y), observers=[probe])
    assert result.tree_status == "SUCCESS"
    assert probe.in_mouth  # the truth: the tip's lowest rim point is inside the bore, the peg on the edge
    assert result.stages_of("/search")[0].end_s < 6.0


TREE = str(Path(__file__).resolve().parents[2] / "trees" / "assembly_angle_insertion.yaml")


@pytest.mark.parametrize(("seed", "tilt"), [(0, "40 deg"), (1, "50 deg"), (2, "20 deg")])
def test_the_generalised_insertion_goes_home_from_tilts_in_and_beyond_the_demonstrations(
    pegbt_run, seed: int, tilt: str
) -> None:
    """Demonstrated from 30-40 deg; 20 and 50 deg lie outside (000 sec. 4.2.2)."""
    result = pegbt_run(TREE, seed=seed, cell_params={"random.peg_tilt": [tilt, tilt]})
    assert result.status == "SUCCESS", result.reason
    stages = ["/assembly/tilted/ThreePointContact", "/assembly/tilted/generalise/GeneraliseInsertion"]
    assert [result.stages_of(path)[0].status for path in stages] == ["SUCCESS", "SUCCESS"]
    assert not result.stages_of("/assembly/recover")  # no exception strategy was needed
    assert result.peak_force_n is not None and result.peak_force_n < 50.0


def test_the_demonstrator_records_the_skill_from_the_three_point_contact(tmp_path: Path) -> None:
    import math

    from pegbt.sim import load_cell
    from pegbt.skills.assembly_angle import AssemblyAngle
    from pegbt.skills.dmp.assembly import in_hole_frame
    from pegbt.skills.dmp.demonstration import load_demonstration
    from pegbt.trees.learning.lfd.tilted import record_set

    (path,) = record_set(load_cell("round_hole"), [7], tmp_path)
    demo = load_demonstration(path)
    positions, quaternions = in_hole_frame(demo)
    first = AssemblyAngle.of_axis(np.array(Pose(np.zeros(3), quaternions[0]).z_axis))
    assert math.radians(29) < demo.task["c0"] < math.radians(41)  # the set's tilts, 30-40 deg
    assert 0.0 <= demo.task["lean0"] <= math.pi / 2  # one quadrant (000 sec. 4.1)
    assert abs(first.c - demo.task["c0"]) < math.radians(3)  # it starts tilted, at the contact
    assert positions[0, 2] > -0.005 and positions[-1, 2] < -0.038  # from the mouth to the bottom
    assert demo.rate == 25.0


def test_a_bad_demonstration_set_is_refused_where_the_tree_names_it(tmp_path: Path, capsys) -> None:
    from pegbt.trees.cli.main import main

    (tmp_path / "empty").mkdir()
    assert main(["validate", TREE, "--param", f"demos={tmp_path / 'empty'}"]) == 2
    message = capsys.readouterr().err
    assert "generalise.yaml:16:16: GeneraliseInsertion: demos:" in message
    assert message.rstrip().endswith("empty: holds no demonstration (*.npz)")
    stray = tmp_path / "stray.npz"
    stray.write_text("x")
    assert main(["demo", "record-set", "--count", "1", "-o", str(stray)]) == 2
