"""The exception strategies of 003 on the Cranfield plate, with real physics. A fixed perception
offset comes from the cell's own model: a huge error std clipped at `error_max` gives an error of
exactly `error_max`, in a direction the seed draws."""

from __future__ import annotations

from pathlib import Path

from pegbt.trees.testing import assert_fallback_entered, assert_never_reached, assert_status, assert_visited

TREE = str(Path(__file__).resolve().parents[2] / "trees" / "cranfield_insertion.yaml")
BRANCHES = "/cranfield/nominal_or_exceptions/recover/exception_strategies"
FORCE_LIMIT = 50.0  # the tree's ForceBelow guard


def offset(metres: float) -> dict[str, float]:
    return {
        "sensors.perception.error_centre": 1.0,
        "sensors.perception.error_edge": 1.0,
        "sensors.perception.error_max": metres,
    }


def test_an_offset_within_the_sweep_is_found_by_the_verification(pegbt_run) -> None:
    result = pegbt_run(TREE, seed=1, cell_params=offset(0.002))
    assert_status(result, "SUCCESS")
    assert_visited(result, ["*/nominal_insert@guard", f"{BRANCHES}/verification/PenetrationFound", "*/insert_again"])
    assert [s.status for s in result.stages_of("*/nominal_insert")] == ["FAILURE"]
    assert "persistent F/T error" in result.stages_of("*/nominal_insert")[0].reason  # not a timeout
    assert [s.status for s in result.stages_of(f"{BRANCHES}/verification")] == ["SUCCESS"]
    assert_never_reached(result, f"{BRANCHES}/stochastic_search*")
    assert result.peak_force_n is not None and result.peak_force_n < FORCE_LIMIT


def test_an_offset_beyond_the_sweep_but_within_the_circle_is_found_by_the_bounded_search(pegbt_run) -> None:
    # pegbt's "points" variant; 003's random walk (the default) may wander off first (seed 0 does)
    result = pegbt_run(TREE, seed=0, params={"search": "stochastic_points"}, cell_params=offset(0.0065))
    assert_status(result, "SUCCESS")
    assert [s.status for s in result.stages_of(f"{BRANCHES}/verification")] == ["FAILURE"]
    assert_fallback_entered(result, f"{BRANCHES}/stochastic_points")
    assert [s.status for s in result.stages_of(f"{BRANCHES}/stochastic_points")] == ["SUCCESS"]
    assert [s.status for s in result.stages_of("*/insert_again")] == ["SUCCESS"]
    assert result.peak_force_n is not None and result.peak_force_n < FORCE_LIMIT


def test_an_offset_beyond_the_circle_fails_the_bounded_search_in_time_and_says_why(pegbt_run) -> None:
    # pegbt's "points" variant never leaves the 15 mm circle around the perceived hole
    result = pegbt_run(TREE, seed=0, params={"search": "stochastic_points"}, cell_params=offset(0.010))
    assert_status(result, "FAILURE")
    assert result.reason == (
        f"{BRANCHES}/stochastic_points/stochastic_search/StochasticSearch: "
        "no hole within the 15 mm search circle after 25 s"
    )
    assert_never_reached(result, "*/insert_again")
    # the tree's bound: approach 4 s + nominal 5 s + verification 3 + 6 + 6 s + search 3 + 25 s,
    # inside the cell's 60 s episode limit
    assert result.sim_time_s < 52.0
    assert result.peak_force_n is not None and result.peak_force_n < FORCE_LIMIT


def test_the_spiral_can_stand_in_for_the_stochastic_search(pegbt_run) -> None:
    result = pegbt_run(TREE, seed=0, params={"search": "spiral_search"}, cell_params=offset(0.0065))
    assert_status(result, "SUCCESS")
    assert_fallback_entered(result, f"{BRANCHES}/spiral_search")
    assert_never_reached(result, f"{BRANCHES}/stochastic_search*")


def test_a_square_peg_at_small_error_goes_in_without_an_exception(pegbt_run) -> None:
    result = pegbt_run(TREE, cell="cranfield_square", seed=0, cell_params=offset(0.0))
    assert_status(result, "SUCCESS")
    assert [s.status for s in result.stages_of("*/nominal_insert")] == ["SUCCESS"]
    assert_never_reached(result, "*/recover*")
