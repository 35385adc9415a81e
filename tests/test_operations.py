"""Operations (Section 4.2) and the operation sets of Tables 1 and 2."""

import numpy as np
import pytest

from cmaplib.method.operations import (
    OPERATION_SETS,
    Change,
    apply_change,
    expand,
    propose,
    split_at_deviation,
    split_at_parameter,
)
from cmaplib.method.primitives import ArcSegment, LineSegment

# Table 1 of the paper, row by row: which sets contain the operation.
TABLE_1 = {
    "add": "ABCDE",
    "join_closest": "ABCDE",
    "join_second_closest": "BCDE",
    "join_third_closest": "DE",
    "merge_closest_two": "CDE",
    "merge_closest_three": "DE",
    "join_and_split": "E",
}


@pytest.mark.parametrize("name", "ABCDE")
def test_operation_sets_are_table_1(name):
    assert set(OPERATION_SETS[name]) == {op for op, sets in TABLE_1.items() if name in sets}


def test_table_2_has_eight_operations():
    assert len(OPERATION_SETS["table2"]) == 8
    assert "merge_second_third" in OPERATION_SETS["table2"]


def test_expand_makes_one_variant_per_primitive_kind():
    names = [op.name for op in expand("E", "lines+arcs")]
    assert names == [
        "add:line", "add:arc", "join_closest", "join_second_closest", "join_third_closest",
        "merge_closest_two:line", "merge_closest_two:arc",
        "merge_closest_three:line", "merge_closest_three:arc",
        "join_and_split:line", "join_and_split:arc",
    ]
    assert len(expand("A", "lines")) == 2


def test_unknown_operation_set_is_named():
    with pytest.raises(ValueError, match="parameters: operations = 'F': unknown operation set"):
        expand("F", "lines")
    with pytest.raises(ValueError, match=r"operations = \['teleport'\]: unknown operation"):
        expand(["add", "teleport"], "lines")


@pytest.fixture
def three_lines():
    return [
        LineSegment.from_points([[0, 0], [1, 0]]),
        LineSegment.from_points([[2, 0], [3, 0]]),
        LineSegment.from_points([[0, 5], [1, 5]]),
    ]


def test_join_refits_the_primitive_it_joins(three_lines):
    (op,) = [o for o in expand("B", "lines+arcs") if o.name == "join_second_closest"]
    change = propose(op, three_lines, [0, 1, 2], np.array([4.0, 0.0]), np.zeros(2))
    assert change.removed == (1,)
    (joined,) = change.added
    assert joined.kind == "line" and joined.n_points == 3 and joined.length == pytest.approx(2.0)


def test_merge_combines_the_points_of_the_closest_two(three_lines):
    (op,) = [o for o in expand("C", "lines+arcs") if o.name == "merge_closest_two:arc"]
    change = propose(op, three_lines, [1, 0, 2], np.array([1.5, 0.0]), np.zeros(2))
    assert change.removed == (0, 1)
    (merged,) = change.added
    assert isinstance(merged, ArcSegment) and merged.n_points == 5


def test_operations_needing_more_neighbours_do_not_apply(three_lines):
    merge3 = [o for o in expand("D", "lines") if o.name == "merge_closest_three:line"][0]
    assert propose(merge3, three_lines[:2], [0, 1], np.zeros(2), np.zeros(2)) is None


def test_split_at_the_largest_deviation_toward_the_middle():
    # an L: 6 points along x then 5 up y; the corner (5, 0) deviates most from the fitted line
    points = np.array([[x, 0.0] for x in range(6)] + [[5.0, y] for y in range(1, 6)])
    line = LineSegment.from_points(points)
    first, second = split_at_deviation(line)
    corner = int(np.flatnonzero((points == [5, 0]).all(axis=1))[0])
    assert corner in first
    assert sorted(np.r_[first, second].tolist()) == list(range(11))
    assert {tuple(p) for p in points[second]} == {(5.0, y) for y in range(1, 6)}


def test_split_needs_two_points():
    assert split_at_deviation(LineSegment.from_points([[0, 0]])) is None
    first, second = split_at_deviation(LineSegment.from_points([[0, 0], [1, 0]]))
    assert len(first) == len(second) == 1


def test_split_at_parameter():
    line = LineSegment.from_points([[0, 0], [1, 0], [3, 0], [4, 0]])
    before, after = split_at_parameter(line, float(line.parameter([[2.0, 0.0]])[0]))
    assert sorted(line.points[before][:, 0]) == [0, 1]
    assert split_at_parameter(line, -1.0) is None


def test_apply_change_keeps_a_deterministic_order():
    items = ["a", "b", "c", "d"]
    assert apply_change(items, Change((), ("x",))) == ["a", "b", "c", "d", "x"]
    assert apply_change(items, Change((3, 1), ("x",))) == ["a", "x", "c"]
    assert apply_change(items, Change((2,), ("x", "y"))) == ["a", "b", "x", "d", "y"]


def test_the_one_table_of_actions_names_both_forms_of_every_action_and_they_exist():
    # the greedy's four actions and the refinement's three moves: each a pair of a literal and a compiled form
    import importlib

    from cmaplib.method.operations import ACTIONS, OPERATIONS

    assert {a for a, _ in OPERATIONS.values()} == {k for k, a in ACTIONS.items() if a.scope == "greedy"}
    assert {k for k, a in ACTIONS.items() if a.scope == "refine"} == {"merge_neighbours", "handover", "split"}
    for name, action in ACTIONS.items():
        for form in (action.literal, action.compiled):
            module, function = form.rsplit(".", 1)
            assert callable(getattr(importlib.import_module(f"cmaplib.method.{module}"), function)), (name, form)
        assert (action.code is None) == (action.scope == "refine"), name
    # the refinement's proposals are named by the table's keys, in its order: merges, handovers, a split
    from cmaplib import ConstraintIdentifier
    from cmaplib.method import refine

    points = np.c_[np.linspace(0.0, 1.0, 8), np.zeros(8)]
    # a line of six points and a point apart from it: the line's moves are merges, handovers and its split
    identifier = ConstraintIdentifier(alpha=0.01, primitives="lines").fit(np.vstack([points[[0, 1, 2, 5, 6, 7]],
                                                                                     [[0.5, 1.0]]]))
    state = identifier._state
    index = max(range(len(state.primitives)), key=lambda i: state.primitives[i].n_points)
    others = refine._neighbours(state, index)
    names = [action for action, *_ in refine._proposals(state, index, ["line"], 0.01, others,
                                                        refine._ends(state.primitives[index]))]
    assert state.primitives[index].n_points >= 2 and len(others) >= 1
    assert set(names) == {"merge_neighbours", "handover", "split"} and names[0] == "merge_neighbours"
    assert names[-1] == "split"
