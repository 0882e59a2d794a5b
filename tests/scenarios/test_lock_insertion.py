"""The six-state lock insertion (004 Fig. 4) on the inclined_lock cell with the shipped
classifier, with real physics."""

from __future__ import annotations

from pathlib import Path

from pegbt.skills.contact_state.labels import TABLE4_TORQUES
from pegbt.trees.testing import StandIn, assert_fallback_entered, assert_never_reached, assert_status, assert_visited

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


def test_the_key_yaw_servo_turns_the_tab_onto_the_slot_so_that_align_finds_the_bore(pegbt_run) -> None:
    """Case 2, seed 6: S1's turn to vertical and Align's turns about changing axes leave the key
    about 4 deg off the slot, which leaves 1.3 deg. Without the yaw servo (`key_yaw_gain: 0`) the
    tip sits centred and lined up on the bore's mouth and the first Align times out; with it the
    first Align drops into the bore and the episode goes in without a retry."""
    result = pegbt_run(TREE, seed=6, cell_params=CASE2)
    assert_status(result, "SUCCESS")
    assert [stage.status for stage in result.stages_of("*/S3_Align")] == ["SUCCESS"]
    unturned = pegbt_run(TREE, seed=6, cell_params=CASE2, params={"key_yaw_gain": "0 Hz"})
    first = unturned.stages_of("*/S3_Align")[0]
    assert first.status == "FAILURE" and first.reason.startswith("timeout")


def test_a_retry_whose_contact_runs_the_peg_down_the_bore_goes_on_to_complete(pegbt_run) -> None:
    """Insertion giving up once the key is 7 mm in (a substituted node; the shipped tree met it
    as Insertion and Fit timeouts): the retry's Contact lets the peg run down to the bottom of
    the bore. C5 already holds there, so the tree goes on to S6 instead of aligning again from a
    contact point at the bottom, where C3 can never hold, until the time limit. On seed 5 the first
    retry's Contact runs the peg down with the model retrained on the present tree and with the one
    before it (on seed 3 only with the one before; the retrained one needs a second retry there)."""
    result = pegbt_run(TREE, seed=5, cell_params=CASE1, substitute={"*/S5_Insertion": StandIn.fail()})
    assert_status(result, "SUCCESS")
    assert len(result.stages_of("*/S2_Contact")) == 2
    assert len(result.stages_of("*/S3_Align")) == 1
    assert [stage.status for stage in result.stages_of("*/C5_reached")] == ["FAILURE", "SUCCESS"]
    assert_visited(result, ["*/S6_Complete", "*/Inserted"])
