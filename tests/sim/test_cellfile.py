"""Cell files: every shipped cell loads, errors point at path:line:col like tree files, and
`--cell-param` overrides reach nested fields."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import pytest

from pegbt.core.diagnostics import InputError
from pegbt.sim.cellfile import cell_names, load_cell_config
from pegbt.trees.cli.main import main

SHIPPED = {"round_hole", "large_hole", "large_hole_small", "keyhole", "inclined_lock", "cranfield"}

BAD = """\
pegcell: 1
name: broken
fixture:
  kind: round_hole
  hole: {shape: round, size: "25.3 mm", depth: "40 kg"}
  tilte: "5 deg"
peg:
  size: "26 mm"
random:
  peg_tilt: ["50 deg", "20 deg"]
success: {}
"""


def test_shipped_cells_load():
    assert set(cell_names()) >= SHIPPED
    config = load_cell_config("round_hole")
    assert math.isclose(config.target_hole.size - config.peg.size, 0.3e-3)


def _errors(tmp_path, text: str) -> list[str]:
    path = tmp_path / "cell.yaml"
    path.write_text(text)
    with pytest.raises(InputError) as info:
        load_cell_config(path)
    return [str(d).replace(str(tmp_path), "DIR") for d in info.value.diagnostics]


def test_schema_errors_are_all_reported_with_positions(tmp_path):
    errors = _errors(tmp_path, BAD)
    assert "DIR/cell.yaml:5:48: fixture.hole: depth: '40 kg' is a mass, expected a length like '0.3 mm'" in errors
    assert "DIR/cell.yaml:6:3: fixture: unknown parameter 'tilte' (did you mean 'tilt'?)" in errors
    assert "DIR/cell.yaml:11:10: success: missing required parameter 'depth'" in errors
    assert len(errors) == 3


def test_geometry_errors(tmp_path):
    text = (
        BAD.replace('"40 kg"', '"40 mm"')
        .replace('  tilte: "5 deg"\n', "")
        .replace("success: {}", 'success: {depth: "38 mm"}')
    )
    assert _errors(tmp_path, text) == [
        "DIR/cell.yaml:7:9: peg size 26 mm does not fit the 25.3 mm hole",
        "DIR/cell.yaml:9:13: peg_tilt: low 0.872665 is above high 0.349066",
    ]


def test_hole_chamfers_load_and_must_fit_their_holes(tmp_path):
    config = load_cell_config("cranfield", {"fixture.hole.chamfer": "1 mm"})
    assert [h.chamfer for h in config.fixture.holes] == [0.001, 0.0, 0.0, 0.0]
    text = (
        BAD.replace('"40 kg"}', '"2 mm", chamfer: "3 mm"}')
        .replace('  tilte: "5 deg"\n', "")
        .replace('"26 mm"', '"25 mm"')
        .replace('["50 deg", "20 deg"]', "[0, 0]")
        .replace("success: {}", 'success: {depth: "1 mm"}')
    )
    assert _errors(tmp_path, text) == ["DIR/cell.yaml:5:65: chamfer 3 mm does not fit the 2 mm deep hole"]


def test_overrides_reach_nested_fields_and_are_checked():
    config = load_cell_config("inclined_lock", {"fixture.tilt": "20 deg", "random.peg_tilt": [0, "5 deg"]})
    assert math.isclose(config.fixture.tilt, math.radians(20))
    assert math.isclose(config.random.peg_tilt.high, math.radians(5))
    with pytest.raises(InputError) as info:
        load_cell_config("round_hole", {"fixture.tlt": "20 deg", "physics.timestep": "1 mm"})
    messages = [str(d) for d in info.value.diagnostics]
    assert any("unknown parameter 'tlt' (did you mean 'tilt'?)" in m for m in messages)
    assert any(m.startswith("--cell-param physics.timestep: physics: timestep:") for m in messages)


def test_unknown_cell_name_suggests_one():
    with pytest.raises(InputError, match="no cell named 'round_hol' \\(did you mean 'round_hole'\\?\\)"):
        load_cell_config("round_hol")


def test_describe_names_dimensions_without_mujoco():
    import subprocess
    import sys

    code = "import sys; from pegbt.sim.describe import describe_cell as d; print(d('keyhole'), 'mujoco' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert "clearance   0.5 mm on the diameter" in out
    assert "key slot 6.5 mm wide" in out
    assert out.strip().endswith("False")


ROUND_HOLE = (Path(__file__).resolve().parents[2] / "sim" / "cells" / "round_hole.yaml").read_text()


@pytest.mark.parametrize(
    ("old", "new", "expected"),
    [
        (
            "pegcell: 1\n",
            'pegcell: 1\ncontrol_period: "9 ms"\nphysics: {timestep: "2 ms"}\n',
            "2:17: control_period 9 ms is not a whole number of 2 ms timesteps",
        ),
        ('chamfer: "0.5 mm"', 'chamfer: "13 mm"', "13:12: chamfer 13 mm does not fit the 25 mm peg"),
        (
            'size: ["80 mm", "80 mm"]',
            'size: ["20 mm", "80 mm"]',
            "6:30: the hole does not fit inside the 20 x 80 mm plate",
        ),
        ('depth: "38 mm"', 'depth: "41 mm"', "23:10: success depth 41 mm is deeper than the 40 mm hole"),
        ("friction: [0.25, 0.35]", "friction: [-0.1, 0.35]", "21:13: friction: -0.1 is negative"),
        ('grasp: "60 mm"', 'grasp: "75 mm"', "15:10: grasp 75 mm is beyond the 70 mm peg"),
        (
            'peg_tilt: ["20 deg", "50 deg"]',
            'peg_tilt: ["20 deg", "190 deg"]',
            "19:13: peg_tilt: a tilt lies within 180 deg",
        ),
    ],
    ids=["timestep", "peg chamfer", "hole wider than plate", "success depth", "friction", "grasp", "tilt"],
)
def test_geometry_that_cannot_work_is_refused_at_its_value(tmp_path, capsys, old, new, expected) -> None:
    assert old in ROUND_HOLE
    path = tmp_path / "cell.yaml"
    path.write_text(ROUND_HOLE.replace(old, new, 1))
    done = subprocess.run(  # as a user runs it, in a process of its own
        [sys.executable, "-m", "pegbt.trees.cli.main", "cell", "validate", str(path)], capture_output=True, text=True
    )
    assert done.returncode == 2
    assert "Traceback" not in done.stderr
    assert done.stderr.strip() == f"{path}:{expected}"


def test_every_shipped_cell_validates(capsys) -> None:
    assert main(["cell", "validate", *cell_names()]) == 0
