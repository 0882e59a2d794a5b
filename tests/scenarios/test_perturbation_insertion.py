"""The four-stage perturbation tree of paper 001 on the keyhole cell: each case of Table I, the
reorientation branch, the torque-based key search, and the switching logic without physics."""

from __future__ import annotations

from pathlib import Path

import pytest

from benchmarks.perturbation_insertion import table_i_case
from pegbt.trees.testing import StandIn, assert_fallback_entered, assert_never_reached, assert_status, assert_visited

TREE = str(Path(__file__).resolve().parents[2] / "trees" / "perturbation_insertion.yaml")
AS_IS = "/perturbation_insertion/as_is/stages"
REORIENTED = "/perturbation_insertion/reorientation/stages"
SEARCH = "/search_unless_in_the_bore/Searching"
ALIGN = "/align_unless_past_the_entrance/Aligning"


def _ran(result, path: str) -> list[str]:
    return [s.status for s in result.stages_of(path)]


# seeds of the default keyhole draws (0-180 deg axial error, so most are reoriented first)
@pytest.mark.parametrize(
    ("seed", "case", "stages"),
    [
        (0, 1, REORIENTED),  # approaching, searching, aligning, inserting
        (3, 2, REORIENTED),  # the key was aligned when the tip dropped in: no aligning
        (5, 3, AS_IS),  # caught at the entrance on landing: no searching
        (10, 4, REORIENTED),  # straight in: neither
    ],
)
def test_each_case_of_table_i(pegbt_run, seed: int, case: int, stages: str) -> None:
    result = pegbt_run(TREE, seed=seed)
    assert_status(result, "SUCCESS")
    assert table_i_case(result.stages) == case
    searched, aligned = case in (1, 2), case in (1, 3)
    assert _ran(result, stages + SEARCH) == (["SUCCESS"] if searched else [])
    assert _ran(result, stages + ALIGN) == (["SUCCESS"] if aligned else [])
    assert_visited(result, [stages + "/Approaching", stages + "/Inserting"])
    assert result.peak_force_n is not None and result.peak_force_n < 60.0


def test_a_large_axial_error_is_reoriented_and_still_inserted(pegbt_run) -> None:
    result = pegbt_run(TREE, seed=1, cell_params={"random.peg_axial": ["150 deg", "150 deg"]})
    assert_status(result, "SUCCESS")
    assert_fallback_entered(result, "/perturbation_insertion/reorientation")
    assert _ran(result, "*/as_is/AxialErrorBelow") == ["FAILURE"]
    assert _ran(result, "*/reorientation/Reorient") == ["SUCCESS"]
    assert_never_reached(result, AS_IS + "/*")


def test_when_rubbing_cannot_seat_the_key_the_torque_finds_the_slot(pegbt_run) -> None:
    """A rub range set wider than rubbing absorbs: Aligning gives up, TurnToKey sweeps the peg
    about its axis until the slot catches the tab, with no reorientation."""
    result = pegbt_run(
        TREE, seed=0, params={"rub_range": "60 deg"}, cell_params={"random.peg_axial": ["25 deg", "25 deg"]}
    )
    assert_status(result, "SUCCESS")
    assert _ran(result, AS_IS + ALIGN) == ["FAILURE"]
    assert _ran(result, AS_IS + "/align_unless_past_the_entrance/TurnToKey") == ["SUCCESS"]
    assert_never_reached(result, "*/reorientation*")


def test_an_axial_error_beyond_the_wrist_range_fails_with_a_reason(pegbt_run) -> None:
    result = pegbt_run(
        TREE, seed=0, cell_params={"random.peg_axial": ["90 deg", "90 deg"], "embodiment.wrist_range": "30 deg"}
    )
    assert_status(result, "FAILURE")
    assert "beyond the wrist range 30 deg" in result.stages_of("*/reorientation/Reorient")[0].reason
    assert_never_reached(result, REORIENTED + "/*")
    # nor does the exception branch search for a hole the key cannot enter
    assert result.reason.startswith("/perturbation_insertion/exception_strategies/AxialErrorBelow:")
    assert_never_reached(result, "*/exception_strategies/stochastic_search*")


# --- the switching logic without physics: every robot leaf replaced, on the clock cell --------

ROBOT_FREE = {
    "*@guard": StandIn.succeed(),
    "*/AxialErrorBelow": StandIn.succeed(),
    "*/Reorient": StandIn.succeed(),
    "*/Approaching": StandIn.succeed(ticks=3),
    "*/Searching": StandIn.succeed(ticks=5),
    "*/Aligning": StandIn.succeed(ticks=5),
    "*/TurnToKey": StandIn.succeed(ticks=5),
    "*/Inserting": StandIn.succeed(ticks=3),
    "*/exception_strategies/stochastic_search": StandIn.fail(ticks=4, reason="no hole in the search circle"),
}


def _logic(pegbt_run, **overrides: StandIn):
    """The first matching rule wins: the test's own rules go before the defaults."""
    defaults = {k: v for k, v in ROBOT_FREE.items() if k not in overrides}
    return pegbt_run(TREE, cell="clock", substitute={**overrides, **defaults})


@pytest.mark.parametrize(
    ("in_the_bore", "past_the_entrance", "case"),
    [(False, False, 1), (False, True, 2), (True, False, 3), (True, True, 4)],
)
def test_a_stage_is_skipped_when_its_switch_already_holds(pegbt_run, in_the_bore, past_the_entrance, case) -> None:
    verdict = {True: StandIn.succeed(), False: StandIn.fail(reason="not yet")}
    result = _logic(
        pegbt_run, **{"*/in_the_bore": verdict[in_the_bore], "*/past_the_entrance": verdict[past_the_entrance]}
    )
    assert_status(result, "SUCCESS")
    assert table_i_case(result.stages) == case
    assert bool(result.stages_of(AS_IS + SEARCH)) is not in_the_bore
    assert bool(result.stages_of(AS_IS + ALIGN)) is not past_the_entrance
    assert_never_reached(result, "*/TurnToKey")
    assert_never_reached(result, "*/reorientation*")


def test_a_large_perceived_error_goes_to_reorientation_first(pegbt_run) -> None:
    result = _logic(
        pegbt_run,
        **{"*/AxialErrorBelow": StandIn.fail(reason="axial error 120 deg"), "*/in_the_bore": StandIn.fail()},
        **{"*/past_the_entrance": StandIn.fail()},
    )
    assert_status(result, "SUCCESS")
    assert_never_reached(result, AS_IS + "/*")
    assert_visited(result, ["*/reorientation/Reorient", REORIENTED + "/Approaching", REORIENTED + "/Inserting"])


def test_a_failed_torque_search_falls_back_to_reorientation(pegbt_run) -> None:
    result = _logic(
        pegbt_run,
        **{"*/in_the_bore": StandIn.fail(), "*/past_the_entrance": StandIn.fail()},
        **{"*/as_is/stages/*/Aligning": StandIn.fail(reason="timeout"), "*/as_is/stages/*/TurnToKey": StandIn.fail()},
    )
    assert_status(result, "SUCCESS")
    assert_visited(
        result, [AS_IS + ALIGN, AS_IS + "/align_unless_past_the_entrance/TurnToKey", "*/reorientation/Reorient"]
    )
    assert table_i_case(result.stages) == 1  # the case of the attempt that inserted


def test_a_failed_search_fails_the_attempt_with_its_reason(pegbt_run) -> None:
    result = _logic(
        pegbt_run,
        **{"*/in_the_bore": StandIn.fail(), "*/past_the_entrance": StandIn.fail()},
        **{"*/Searching": StandIn.fail(ticks=4, reason="no hole")},
    )
    assert_status(result, "FAILURE")
    assert_never_reached(result, "*/Inserting")
    assert_visited(result, [AS_IS + SEARCH, "*/reorientation/Reorient", REORIENTED + SEARCH])


def test_where_both_attempts_fail_the_exception_search_finds_the_hole(pegbt_run) -> None:
    result = _logic(
        pegbt_run,
        **{"*/as_is": StandIn.fail(reason="stuck"), "*/reorientation": StandIn.fail(reason="stuck again")},
        **{"*/exception_strategies/stochastic_search": StandIn.succeed(ticks=6)},
        **{"*/in_the_bore": StandIn.succeed(), "*/past_the_entrance": StandIn.succeed()},
    )
    assert_status(result, "SUCCESS")
    assert_fallback_entered(result, "/perturbation_insertion/exception_strategies")
    assert_visited(result, ["*/exception_strategies/stochastic_search", "*/exception_strategies/stages/Inserting"])


def test_at_a_large_perception_error_the_exception_branch_still_inserts(pegbt_run) -> None:
    # 2.5 mm perception error: seed 4 leaves the hole beyond the spiral pattern's reach twice
    result = pegbt_run(TREE, seed=4, cell_params={"sensors.perception.error_centre": "2.5 mm"})
    assert_status(result, "SUCCESS")
    assert_fallback_entered(result, "/perturbation_insertion/exception_strategies")
    assert [s.status for s in result.stages_of("*/exception_strategies/stochastic_search")] == ["SUCCESS"]


def test_the_root_force_guard_stops_the_tree(pegbt_run) -> None:
    result = pegbt_run(TREE, seed=3, params={"force_limit": "5 N"})
    assert_status(result, "FAILURE")
    assert result.reason.startswith("/perturbation_insertion: guard 'ForceBelow' turned false: wrist force")
    assert_never_reached(result, "*/Inserting")
