"""`pegbt.trees.engine.conformance`, which mypy checks, covers the capabilities table: one check per
name, its result the name's protocol and its argument the class a MuJoCo episode provides under
the name. mypy then proves each provider satisfies its protocol; here, that the checks are the
right ones and none is missing."""

from __future__ import annotations

import typing

import pytest

from pegbt.sim import load_cell
from pegbt.skills.capabilities import CAPABILITIES
from pegbt.trees.engine.conformance import CAPABILITY_CHECKS

# between them every capability: the dual-arm hand cell all but the camera, the camera cell its
# camera and the located hole estimate (its perception is what LocateHole reports)
CELLS = ("keyhole_dual_arm", "large_hole")


def test_every_capability_name_has_a_check():
    assert sorted(CAPABILITY_CHECKS) == sorted(CAPABILITIES)


@pytest.mark.parametrize("name", sorted(CAPABILITIES))
def test_a_check_gives_its_capabilitys_protocol(name):
    assert typing.get_type_hints(CAPABILITY_CHECKS[name])["return"] is CAPABILITIES[name][0]


@pytest.fixture(scope="module")
def provided() -> dict[str, set[type]]:
    """Capability name -> the classes the MuJoCo episodes of CELLS provide under it."""
    classes: dict[str, set[type]] = {}
    for cell in CELLS:
        episode = load_cell(cell).episode(0)
        for name, provider in episode.capabilities.items():
            classes.setdefault(name, set()).add(type(provider))
        episode.close()
    return classes


@pytest.mark.parametrize("name", sorted(CAPABILITIES))
def test_a_check_takes_the_classes_an_episode_provides(name, provided):
    hints = typing.get_type_hints(CAPABILITY_CHECKS[name])
    argument = next(hint for key, hint in hints.items() if key != "return")
    assert set(typing.get_args(argument) or (argument,)) == provided[name]
