"""The six-state lock insertion (004 Fig. 4) on the inclined_lock cell with the shipped
classifier, with real physics."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from pegbt.core.pose import Pose
from pegbt.sim.task import InsertionTask
from pegbt.skills.contact_state.labels import TABLE4_TORQUES
from pegbt.skills.geometry import axial_error, upright
from pegbt.trees.testing import StandIn, assert_fallback_entered, assert_never_reached, assert_status, assert_visited
from tests.scenarios.conftest import AtStart, StopAfter

TREE = str(Path(__file__).resolve().parents[2] / "trees" / "lock_insertion.yaml")
# 004 Table 5 case 1, (alpha, beta) = (-25, -17) deg; seed 3 is one the shipped model takes in
CASE1 = {
    "fixture.tilt": "29.921865883277174 deg",
    "fixture.tilt_direction": "125.882745330601 deg",
    "random.hole_tilt": [0, 0],
    "random.hole_tilt_direction": [0, 0],
}
SEED = 3
# case 2, (alpha, beta) = (-18, 30) deg: on seed 0 the tip slides about 3 mm past the bore in S2
CASE2 = {
    "fixture.tilt": "34.5492411324196 deg",
    "fixture.tilt_direction": "28.15716535121029 deg",
    "random.hole_tilt": [0, 0],
    "random.hole_tilt_direction": [0, 0],
}
INSERTION_GIVES_UP = {"*/S5_Insertion": StandIn.fail()}
STATES = ["*/S1_Approach", "*/S2_Contact", "*/S3_Align", "*/S4_Fit", "*/S5_Insertion", "*/S6_Complete"]


def test_a_fixed_seed_goes_through_s1_to_s6_in_order_and_ends_inserted(pegbt_run) -> None:
    result = pegbt_run(TREE, seed=SEED, cell_params=CASE1)
    assert_status(result, "SUCCESS")
    assert_visited(result, [*STATES, "*/Inserted"])
    starts = [result.stages_of(state)[0].start_s for state in STATES]
    assert starts == sorted(starts)
    assert result.peak_force_n is not None and result.peak_force_n < 50.0


def test_align_finds_the_bore_when_the_tip_slid_off_the_perceived_hole_in_contact(pegbt_run) -> None:
    """Align's spiral stays centred on the perceived hole position (centring_gain), not on where
    the tip came to rest on the inclined plate; with the spiral around the resting point
    (`centring_gain: 0`) this episode times out in Align on every try until the 30 s limit."""
    result = pegbt_run(TREE, seed=0, cell_params=CASE2)
    assert_status(result, "SUCCESS")
    assert_visited(result, [*STATES, "*/Inserted"])
    assert len(result.stages_of("*/S2_Contact")) == 1  # no return to Contact was needed


def test_when_align_always_fails_the_tree_backs_off_retries_and_fails_as_the_yaml_says(pegbt_run) -> None:
    result = pegbt_run(TREE, seed=SEED, substitute={"*/S3_Align": StandIn.fail()})
    assert_status(result, "FAILURE")
    assert_fallback_entered(result, "*/align/back_off")
    # retry 3 on `align` inside retry 3 on `contact_to_insertion`: nine back-offs, three contacts
    assert len(result.stages_of("*/back_off/BackOff")) == 9
    assert len(result.stages_of("*/S2_Contact")) == 3
    assert (
        result.reason == "/lock_insertion/contact_to_insertion/to_depth/align_to_insertion/align/back_off/Fail: "
        "Align did not converge: backed off to retry"
    )
    assert_never_reached(result, "*/S4_Fit")


def test_the_force_guard_stops_a_peg_jammed_against_the_lock_base(pegbt_run) -> None:
    """A vision calibration 12 mm off in height (a cell override): S1's position control aims 4 mm
    into the lock base, the key jams against it and the wrist force climbs until the root guard
    stops the episode at its default 50 N, before any admittance state starts. The same seed
    without the bias goes in (the first test)."""
    jammed = {**CASE1, "sensors.perception.bias": ["0 mm", "0 mm", "-12 mm"]}
    result = pegbt_run(TREE, seed=SEED, cell_params=jammed)
    assert_status(result, "FAILURE")
    assert result.reason.startswith("/lock_insertion: guard 'ForceBelow' turned false: wrist force")
    assert result.reason.endswith("above the 50 N limit")
    assert result.stages_of("*/S1_Approach")[-1].status == "INVALID"  # stopped by the guard
    assert_never_reached(result, "*/S2_Contact")


def test_a_runaway_tilt_fails_align_at_once_and_its_back_off_turns_the_peg_upright(pegbt_run) -> None:
    """A classifier that keeps choosing the wrong direction, provoked by Table 4's torques with
    their signs flipped (a tree override): Align turns the key away from the hole axis. A try
    fails with the runaway reason as soon as the peg is 50 deg (`max_axis_tilt`) off the
    perceived hole axis, and its back-off turns the peg back to vertical, so that the next try
    does not fail on the same tilt at once."""
    flipped = {
        "tdx": [str(-v) for v in TABLE4_TORQUES[:, 0]],
        "tdy": [str(-v) for v in TABLE4_TORQUES[:, 1]],
    }
    result = pegbt_run(TREE, seed=SEED, cell_params=CASE1, params=flipped)
    aligns = result.stages_of("*/S3_Align")
    runaways = [i for i, stage in enumerate(aligns) if stage.reason.startswith("runaway tilt: peg axis")]
    assert runaways, [stage.reason for stage in aligns]
    first = aligns[runaways[0]]
    assert first.status == "FAILURE" and first.reason.endswith("(limits 40, 50 deg)")
    backoff = next(b for b in result.stages_of("*/back_off/BackOff") if b.start_s >= first.end_s)
    assert backoff.status == "SUCCESS"  # done: retreated 3 mm and within 1 deg of vertical
    retry = aligns[runaways[0] + 1]
    assert retry.end_s is not None and retry.end_s > retry.start_s  # not failed on its first tick
    assert not (result.reason or "").startswith("/lock_insertion/Inserted")  # never pushed across the base


def key_yaw(task: InsertionTask) -> float:
    """The key tab's turn from the true slot about the hole axis (rad), the peg tilted onto the
    axis: what the yaw servo takes out, against the perceived slot."""
    tip, hole = task.peg_tip_pose(), task.true_hole_pose()
    return axial_error(Pose(tip.position, upright(tip, hole)), hole)


SLOT_PLAY = math.radians(1.3)  # the key's yaw the slot leaves (lock_insertion.yaml, key_yaw_gain)
YAW_SEEDS = range(8)


def test_the_key_yaw_servo_turns_the_tab_onto_the_slot_so_that_align_finds_the_bore(pegbt_run) -> None:
    """Case 2: S1's turn to vertical and the contact leave the key up to 3 deg off the slot when
    Align starts. With the yaw servo the key reaches Align within the slot's 1.3 deg on
    at least 7 of seeds 0-7 and that first Align drops into the bore on at least 7; without it
    (`key_yaw_gain: 0`) at most 5 reach Align within it. Measured on MuJoCo 4.1.0 and 4.2.0
    alike: with the servo 8/8 within (0.87 deg at most, seeds 0-9 10/10) and 8/8 first Aligns
    in; without it 3/8 (seeds 0-9 4/10: the others 1.5-3.0 deg off)."""
    within = {"2 Hz": 0, "0 Hz": 0}
    aligned = 0
    for seed in YAW_SEEDS:
        for gain, stop in (("2 Hz", StopAfter("*/S3_Align")), ("0 Hz", StopAfter("*/S3_Align", started=True))):
            yaw = AtStart("*/S3_Align", key_yaw)
            result = pegbt_run(TREE, seed=seed, cell_params=CASE2, params={"key_yaw_gain": gain}, observers=[yaw, stop])
            assert yaw.values, f"seed {seed}, gain {gain}: no Align; {result.reason}"
            within[gain] += abs(yaw.values[0]) < SLOT_PLAY
            if gain == "2 Hz":
                aligned += result.stages_of("*/S3_Align")[0].status == "SUCCESS"
    assert within["2 Hz"] >= 7 and aligned >= 7, (within, aligned)
    assert within["0 Hz"] <= 5, within


@pytest.mark.golden(mujoco="4.2.0")
def test_on_case_2_seed_6_the_first_align_goes_in_with_the_key_yaw_servo_and_fails_without(pegbt_run) -> None:
    """Case 2, seed 6: the key comes to Align 0.2 deg off the slot with the servo and 2.2 deg
    off without it; there the first Align tilts away until the runaway limit (on 4.1.0 it timed
    out instead)."""
    result = pegbt_run(TREE, seed=6, cell_params=CASE2)
    assert_status(result, "SUCCESS")
    assert [stage.status for stage in result.stages_of("*/S3_Align")] == ["SUCCESS"]
    unturned = pegbt_run(TREE, seed=6, cell_params=CASE2, params={"key_yaw_gain": "0 Hz"})
    first = unturned.stages_of("*/S3_Align")[0]
    assert first.status == "FAILURE" and first.reason.startswith("runaway tilt: peg axis")


RETRY_SEEDS = range(6)


def test_a_retry_whose_contact_runs_the_peg_down_the_bore_goes_on_to_complete(pegbt_run) -> None:
    """Insertion giving up once the key is 7 mm in (a substituted node; the shipped tree met it
    as Insertion and Fit timeouts): a retry's Contact lets the peg run down to the bottom of the
    bore. C5 already holds there, so the tree goes on to S6 instead of aligning again from a
    contact point at the bottom, where C3 can never hold, until the time limit. On every one of
    seeds 0-5 the retry whose Contact runs the peg down (C5 holding after it, the true depth then
    past 24 mm) is followed by S6, no Align between them, and the episode inserts; at least 5 of
    the 6 get there. Measured on MuJoCo 4.1.0 and 4.2.0: seeds 0-11 12/12 on each, at 25.9-26.0
    mm, after one retry on 7 of them (4.2.0) or 5 (4.1.0), after two on the others."""
    reached = 0
    for seed in RETRY_SEEDS:
        depth = AtStart("*/S6_Complete", InsertionTask.insertion_depth)
        result = pegbt_run(TREE, seed=seed, cell_params=CASE1, substitute=INSERTION_GIVES_UP, observers=[depth])
        checks = result.stages_of("*/C5_reached")
        held = [check for check in checks if check.status == "SUCCESS"]
        if not held:
            continue
        assert checks[0].status == "FAILURE"  # the first contact is on the plate: it has to be a retry
        assert len(result.stages_of("*/S2_Contact")) >= 2
        after = [stage for stage in result.stages if stage.start_s >= held[0].start_s]
        assert not [stage for stage in after if stage.path.endswith("/S3_Align")], f"seed {seed} aligned again"
        assert result.stages_of("*/S6_Complete") and depth.values[0] > 24e-3
        assert_status(result, "SUCCESS")
        reached += 1
    assert reached >= 5


@pytest.mark.golden(mujoco="4.2.0")
def test_on_seed_3_the_first_retrys_contact_runs_the_peg_down_the_bore(pegbt_run) -> None:
    """Case 1, seed 3 (on 4.1.0 it took a second retry, as seed 5 does here)."""
    result = pegbt_run(TREE, seed=SEED, cell_params=CASE1, substitute=INSERTION_GIVES_UP)
    assert_status(result, "SUCCESS")
    assert len(result.stages_of("*/S2_Contact")) == 2
    assert len(result.stages_of("*/S3_Align")) == 1
    assert [stage.status for stage in result.stages_of("*/C5_reached")] == ["FAILURE", "SUCCESS"]
    assert_visited(result, ["*/S6_Complete", "*/Inserted"])
