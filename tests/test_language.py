"""The task specification language: parsing, printing, errors (MODEL.md 7)."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mutations import SETTINGS
from vgnav.language import (PAPER_DEFINITIONS, Call, Landmark, Name, Number, Parallel, Sequence, TaskSyntaxError,
                            parse_definitions, parse_expression, to_text)


def test_the_papers_definitions_parse_as_written():
    d = {x.name: x for x in parse_definitions(PAPER_DEFINITIONS)}
    assert set(d) == {"InitServo", "Servo", "RelPosition"}
    assert d["InitServo"].params == ("door_i",)
    assert d["InitServo"].body == Parallel((Call("Search", (Name("s"),)), Call("ServoC")))
    assert d["Servo"].body == Parallel((Call("Track", (Name("s_d"), Name("s"))), Call("ServoM"), Call("ServoC")))
    assert d["RelPosition"].body == Sequence((Call("InitServo", (Name("door_i"),), ("s",)),
                                              Call("Servo", (Name("s"), Name("s_d")))))
    for x in d.values():
        assert parse_definitions(to_text(x)) == [x]


def test_precedence_and_parentheses():
    assert parse_expression("A || B : C") == Sequence((Parallel((Call("A"), Call("B"))), Call("C")))
    assert parse_expression("A || (B : C)") == Parallel((Call("A"), Sequence((Call("B"), Call("C")))))
    assert parse_expression("A : B : C") == Sequence((Call("A"), Call("B"), Call("C")))
    nested = parse_expression("A : (B : C)")
    assert nested == Sequence((Call("A"), Sequence((Call("B"), Call("C")))))
    assert to_text(nested) == "A : (B : C)"


def test_landmark_ids_are_not_compositions():
    e = parse_expression("RelPosition(door:D1, back) : Pass(door:D1)")
    assert e == Sequence((Call("RelPosition", (Landmark("door:D1"), Name("back"))), Call("Pass", (Landmark("door:D1"),))))
    e = parse_expression("FollowWall(wall:W6, right):Stop(corner:C7)")
    assert e.parts[1] == Call("Stop", (Landmark("corner:C7"),))
    assert parse_expression("Go(door:D2:front#2, 1.5, -2e-3)").args == (Landmark("door:D2:front#2"), Number(1.5),
                                                                        Number(-0.002))


@pytest.mark.parametrize("text, line, column, expected", [
    ("A || : B", 1, 6, "expected a process name or '('"),
    ("A(x", 1, 4, "expected ',' or ')' after the arguments of A"),
    ("A(x)(1)", 1, 6, "expected a name for an output of A"),
    ("A(x,)", 1, 5, "expected an argument"),
    ("(A || B", 1, 8, "expected ')' to close the '(' at line 1, column 1"),
    ("A B", 1, 3, "expected '||', ':' or the end of the expression"),
    ("A ! B", 1, 3, "unexpected character '!'"),
])
def test_expression_errors_say_where_and_what(text, line, column, expected):
    with pytest.raises(TaskSyntaxError) as err:
        parse_expression(text)
    assert (err.value.line, err.value.column) == (line, column)
    assert expected in str(err.value) and str(err.value).startswith(f"line {line}, column {column}: ")


def test_definition_errors_name_the_line():
    with pytest.raises(TaskSyntaxError, match=r"line 2, column 5: expected ',' or '\)' after the parameters of C"):
        parse_definitions("A := B\nC(x := D\n")
    with pytest.raises(TaskSyntaxError, match=r"line 3, column 10: expected ':=' after Go's head"):
        parse_definitions("# two definitions\nA := B || C\nGo(a, b) Search(a)\n")


names = st.sampled_from(["Search", "ServoC", "ServoM", "Track", "Pass", "FollowWall", "Stop", "X1"])
args = st.one_of(st.sampled_from(["s", "s_d", "door_i", "back", "right"]).map(Name),
                 st.sampled_from(["door:D1", "wall:W12", "corner:C3", "door:D2:front", "wall:W3#2"]).map(Landmark),
                 st.floats(-1e3, 1e3, allow_nan=False).map(Number))
calls = st.builds(Call, names, st.lists(args, max_size=3).map(tuple),
                  st.lists(st.sampled_from(["s", "t", "u"]), max_size=2).map(tuple))
exprs = st.recursive(calls, lambda inner: st.one_of(
    st.lists(inner, min_size=2, max_size=3).map(lambda ps: Parallel(tuple(ps))),
    st.lists(inner, min_size=2, max_size=3).map(lambda ps: Sequence(tuple(ps)))), max_leaves=12)


@settings(max_examples=300, deadline=None)
@given(exprs)
def test_print_then_parse_is_the_same_tree(e):
    text = to_text(e)
    assert parse_expression(text) == e, text


TOKENS = ["RelPosition", "Pass", "FollowWall", "Stop", "Search", "ServoC", "(", ")", ",", ":", "||", "door:D1",
          "wall:W3", "corner:C2", "back", "2.5", "-1", ":=", "s", " ", "\n", "#", "end", "1e999", "(s)"]


@SETTINGS
@given(st.lists(st.sampled_from(TOKENS), max_size=14).map("".join) | st.text(max_size=40))
def test_task_texts_parse_or_raise_syntax_errors(text):
    try:
        parse_expression(text)
    except TaskSyntaxError as err:
        assert "line" in str(err)
