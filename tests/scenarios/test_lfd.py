"""Learning from a demonstration on the cranfield cells (003), trees with physics: the shipped
demonstrations (recorded by the teacher on seed 0's plate pose) replayed by trees/lfd_cranfield.yaml.
Perception is exact here unless a test says otherwise, so that what is tested is the transfer,
the feedback, phase stopping and ILC, not the luck of a vision error."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pegbt.sim import load_cell
from pegbt.skills.dmp.demonstration import load_demonstration
from pegbt.trees.engine.observers import Observer, Run
from pegbt.trees.engine.standins import StandIn
from pegbt.trees.learning.lfd.ilc import learn
from pegbt.trees.testing import FinalBlackboard, assert_never_reached, assert_status

ROOT = Path(__file__).resolve().parents[2]
TREE = str(ROOT / "trees" / "lfd_cranfield.yaml")
EXACT = {
    "sensors.perception.error_centre": 0.0,
    "sensors.perception.error_edge": 0.0,
    "sensors.perception.angle_error": 0.0,
}
NO_EXCEPTIONS = {"*/recover": StandIn.fail(reason="no exception strategies in this test")}


class PhaseLog(Observer):
    """The replay's phase (the `phase` key it writes) after every control period."""

    def __init__(self) -> None:
        self.times: list[float] = []
        self.phases: list[float] = []

    def advanced(self, run: Run) -> None:
        self.times.append(run.episode.clock.time)
        self.phases.append(float(run.ctx.blackboard.get("phase", 1.0)))

    def rate(self, start: float, end: float) -> float:
        """Mean d(ln x)/dt between two times: -alpha_x / tau while the phase runs freely."""
        t, x = np.array(self.times), np.log(self.phases)
        inside = (t >= start) & (t < end)
        return float(np.polyfit(t[inside], x[inside], 1)[0])


@pytest.mark.parametrize("stopping", ["phase", "time"])
@pytest.mark.parametrize(("cell", "demo"), [("cranfield", "round"), ("cranfield_square", "square")])
def test_a_demonstration_from_one_plate_pose_inserts_on_a_shifted_one(
    pegbt_run, cell: str, demo: str, stopping: str
) -> None:
    """Under either phase stopping; pegbt's time scaling halts the reference with the phase, so
    the replay alone inserts. Under 003's form (the phase alone slowed) the reference runs on to
    the frozen forcing term's equilibrium while the phase waits, and the round peg at seed 2 is
    held above the 8 N / 0.5 s exception threshold: the exception branch finishes the insertion."""
    recorded = load_demonstration(ROOT / "skills" / "models" / f"cranfield_{demo}_demo.npz")
    moved = load_cell(cell, EXACT).episode(2).task.true_hole_pose()
    assert np.linalg.norm(moved.position - recorded.part_pose.position) > 0.03  # 3 cm or more away, and turned
    params = {"demo": f"cranfield_{demo}_demo.npz", "phase_stopping": stopping}
    result = pegbt_run(TREE, cell=cell, seed=2, cell_params=EXACT, params=params)
    assert_status(result, "SUCCESS")
    if stopping == "time":
        assert_never_reached(result, "*/recover*")


def test_phase_stopping_slows_the_phase_while_the_peg_is_blocked_and_resumes(pegbt_run) -> None:
    """The plate 1 mm higher than perceived: the replayed peg meets it early and is held up while
    it slides to the hole. The phase slows to about half its rate, then resumes once the peg is in;
    without phase stopping the same replay ends in a persistent wrench error."""
    higher = {**EXACT, "sensors.perception.bias": [0.0, 0.0, -0.001]}
    log = PhaseLog()
    result = pegbt_run(TREE, cell="cranfield", seed=0, cell_params=higher, substitute=NO_EXCEPTIONS, observers=[log])
    (replay,) = result.stages_of("*/replay")
    assert replay.status == "SUCCESS"
    free = log.rate(0.2, 1.8)
    assert free == pytest.approx(
        -2.0 / load_demonstration(ROOT / "skills/models/cranfield_round_demo.npz").duration, rel=0.1
    )
    assert log.rate(2.6, 3.3) > 0.7 * free  # slowed: less negative
    assert log.rate(4.0, 6.0) == pytest.approx(free, rel=0.1)  # and running freely again
    unstopped = pegbt_run(
        TREE, cell="cranfield", seed=0, cell_params=higher, params={"stopping_gain": 0}, substitute=NO_EXCEPTIONS
    )
    (replay,) = unstopped.stages_of("*/replay")
    assert replay.status == "FAILURE" and "persistent F/T error" in replay.reason


def test_ilc_reduces_the_wrench_error_over_three_iterations(tmp_path: Path) -> None:
    # under pegbt's time-scaled phase stopping: with 003's form the first replay at this seed is
    # interrupted by the exception threshold and samples no whole trajectory (docs/design.md)
    cell = load_cell("cranfield", EXACT)
    history, adapted = learn(TREE, cell, 3, "cranfield_round_demo.npz", 3, tmp_path, {"phase_stopping": "time"})
    errors = [step.wrench_error for step in history]
    assert all(e is not None for e in errors) and errors[0] > errors[1] > errors[2]
    assert adapted is not None and len(adapted.times) == len(load_demonstration(tmp_path / "iteration_0.npz").times)
    demonstrated = load_demonstration(ROOT / "skills" / "models" / "cranfield_round_demo.npz").duration
    assert history[-1].replay_time is not None and history[-1].replay_time < 1.5 * demonstrated  # 003: 6.7 s of 5 s


def test_a_missed_hole_goes_to_the_exception_strategies_and_the_replay_resumes_shifted(pegbt_run) -> None:
    """A 4 mm calibration error: the replay stops on a persistent wrench error, the exception
    subtrees find the hole (003 sec. 3.4), and the replay resumes from where it stopped with the
    offset they found added (003 sec. 4): about the 4 mm the perception was off, the other way."""
    biased = {**EXACT, "sensors.perception.bias": [0.004, 0.0, 0.0]}
    board = FinalBlackboard()
    result = pegbt_run(TREE, cell="cranfield", seed=0, cell_params=biased, observers=[board])
    assert_status(result, "SUCCESS")
    (replay,) = result.stages_of("*/replay")
    assert replay.status == "FAILURE" and "persistent F/T error" in replay.reason
    (resumed,) = result.stages_of("*/recover/resume")
    assert resumed.status == "SUCCESS"
    offset = board.values["exception_offset"]
    assert offset[0] == pytest.approx(-0.004, abs=0.0015) and abs(offset[1]) < 0.0015
    assert board.values["phase"] < replay_phase(replay.reason)  # the phase went on from the stop


def replay_phase(reason: str) -> float:
    """The phase a `persistent F/T error ... at phase X ...` reason names."""
    return float(reason.split(" at phase ")[1].split()[0])


def test_a_bad_demonstration_file_is_a_load_error_naming_it(tmp_path: Path, capsys) -> None:
    from pegbt.trees.cli.main import main

    bad = tmp_path / "bad.npz"
    bad.write_text("not an archive")
    assert main(["validate", TREE, "--param", f"demo={bad}"]) == 2
    message = capsys.readouterr().err
    assert "lfd_cranfield.yaml:" in message and f"{bad}: not an .npz archive" in message
    assert main(["validate", TREE, "--param", f"demo={tmp_path / 'missing.npz'}"]) == 2
    assert "missing.npz: no such demonstration file" in capsys.readouterr().err
