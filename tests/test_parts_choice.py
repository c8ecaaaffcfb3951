"""A parts choice is checked in one place (``comparison.parts.reported_parts``), for the Python
API and for ``compare --parts``: the same words, named after the option each was given by."""

from __future__ import annotations

import pytest

from motionscope.comparison.parts import GROUPS, reported_parts
from motionscope.comparison.repetitions import repetitions
from motionscope.errors import OptionError
from tests.command import motionscope as run_cli
from tests.command import one_line_error

RAISE = "bvh/bandai-2/dataset-2_raise-up-right-hand_normal_001.bvh"


def message(parts, **options) -> str:
    with pytest.raises(OptionError) as raised:
        reported_parts(parts, **options)
    return str(raised.value)


def test_a_group_or_part_names_are_the_choices():
    assert reported_parts("legs") == GROUPS["legs"]
    assert reported_parts(["right shank", "trunk"]) == ("trunk", "right shank")  # in PARTS' order
    assert message(["right thigh", "right elbow"]).startswith("parts right thigh,right elbow: expected arms, legs or all, or part names (")
    assert message(["right thigh", "right elbow"]).endswith("; not a part: 'right elbow'")
    assert message("hands").startswith("parts hands: expected arms, legs or all, or part names (")
    assert message("right thigh").endswith("; one part goes in a sequence: ['right thigh']")
    assert message([]).startswith("parts none: expected")
    assert message(["right thigh"], groups_only=True) == "parts right thigh: expected arms, legs or all"


def test_the_command_and_the_api_say_the_same(data_dir):
    take = data_dir / RAISE
    for given, names in (("right thigh,right elbow", ["right thigh", "right elbow"]), ("hands", "hands")):
        line = one_line_error(run_cli("compare", take, take, "--parts", given))
        assert line == "motionscope: error: --" + message(names if isinstance(names, list) else [names])
    line = one_line_error(run_cli("compare", take, take, "--repetitions", "--parts", "right thigh"))
    assert line == "motionscope: error: --" + message(["right thigh"], groups_only=True)
    with pytest.raises(OptionError, match="^parts right thigh: expected arms, legs or all$"):
        repetitions(take, take, parts=["right thigh"])  # a group only
