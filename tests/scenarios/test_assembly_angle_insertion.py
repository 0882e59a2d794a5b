"""000's tilted insertion on the round_hole cell, with real physics: the three-point-contact
search from a vision error and the generalised insertion."""

from __future__ import annotations

from pathlib import Path

import pytest

from pegbt.trees.observers import Observer, Run
from pegbt.trees.result import EpisodeResult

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
