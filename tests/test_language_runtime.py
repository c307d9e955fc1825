"""The task language's runtime: composition semantics, actuator ownership, expansion of definitions."""

import pytest

from vgnav.language import PAPER_DEFINITIONS, parse_definitions, parse_expression
from vgnav.language.runtime import (ActuatorConflict, Context, ParallelNode, Process, SequenceNode, TaskError,
                                    instantiate, run_until_done)
from vgnav.interfaces import Status


class Timed(Process):
    """Succeeds (or fails) after n ticks; logs its ticks; commands its actuators with its name."""

    def __init__(self, n, actuators=(), fail=False, terminates=True, log=None):
        super().__init__()
        self.n, self.fail_at_end, self.log = n, fail, log if log is not None else []
        self.actuators, self.terminates = frozenset(actuators), terminates
        self.ticks, self.started, self.stopped = 0, 0, 0

    def start(self, ctx):
        self.started += 1

    def stop(self, ctx):
        self.stopped += 1

    def tick(self, ctx):
        self.ticks += 1
        self.log.append((ctx.t_s, self.name))
        for a in self.actuators:
            ctx.command(a, self.name)
        if self.terminates and self.ticks >= self.n:
            return self.fail("broke") if self.fail_at_end else Status.SUCCEEDED
        return Status.RUNNING


def drive(root, max_ticks=50):
    ctx = Context()

    def step(c):
        c.t_s += 1
        return True
    return run_until_done(root, ctx, step, max_ticks), ctx


def test_sequence_starts_the_next_in_the_tick_the_first_succeeds_and_fails_with_the_part():
    log = []
    a, b = Timed(2, log=log), Timed(3, log=log)
    a.name, b.name = "A", "B"
    status, ctx = drive(SequenceNode([a, b]))
    assert status is Status.SUCCEEDED
    assert log == [(0, "A"), (1, "A"), (1, "B"), (2, "B"), (3, "B")]
    assert b.started == 1 and a.stopped == 0
    c, d = Timed(2, fail=True), Timed(1)
    seq = SequenceNode([c, d])
    status, _ = drive(seq)
    assert status is Status.FAILED and seq.reason == "broke" and d.started == 0 and d.ticks == 0


def test_parallel_succeeds_when_every_terminating_part_has_and_stops_the_rest():
    search, servo_c = Timed(3, {"base"}), Timed(0, {"pan"}, terminates=False)
    par = ParallelNode([search, servo_c])
    status, ctx = drive(par)
    assert status is Status.SUCCEEDED and search.ticks == 3 and servo_c.ticks == 3 and servo_c.stopped == 1
    # a part that succeeded early is not ticked again; the composition waits for the slower one
    fast, slow = Timed(1, {"base"}), Timed(4, {"pan"})
    status, _ = drive(ParallelNode([fast, slow]))
    assert status is Status.SUCCEEDED and fast.ticks == 1 and slow.ticks == 4 and fast.stopped == 0


def test_parallel_fails_as_soon_as_a_part_fails():
    broken, other = Timed(2, {"base"}, fail=True), Timed(10, {"pan"})
    par = ParallelNode([broken, other])
    status, _ = drive(par)
    # it failed in its 2nd tick, before the other part's 2nd tick in that period: that one is stopped, not ticked
    assert status is Status.FAILED and par.reason == "broke" and other.ticks == 1 and other.stopped == 1


def test_same_actuator_in_one_parallel_composition_is_refused_before_running():
    registry = {"Search": lambda s: Timed(2, {"base"}), "ServoM": lambda: Timed(2, {"base"}),
                "ServoC": lambda: Timed(0, {"pan"}, terminates=False)}
    with pytest.raises(ActuatorConflict, match=r"Search\(s\) and ServoM both command the base"):
        instantiate(parse_expression("Search(s) || ServoM || ServoC"), registry)
    # in sequence the same actuator is fine: one after the other
    root = instantiate(parse_expression("(Search(s) || ServoC) : ServoM"), registry)
    assert drive(root)[0] is Status.SUCCEEDED
    # nested: the conflict is inside the left part
    with pytest.raises(ActuatorConflict):
        instantiate(parse_expression("(Search(s) || ServoM) : ServoC"), registry)


def test_writing_an_undeclared_actuator_is_caught():
    class Rogue(Timed):
        def tick(self, ctx):
            ctx.command("base", 1.0)
            return Status.RUNNING
    with pytest.raises(ActuatorConflict, match="did not declare"):
        drive(Rogue(1, {"pan"}))


def test_a_parallel_composition_that_never_ends_is_refused():
    registry = {"ServoC": lambda: Timed(0, {"pan"}, terminates=False), "Track": lambda a, b: Timed(0, terminates=False)}
    with pytest.raises(TaskError, match="never succeeds"):
        instantiate(parse_expression("Track(s_d, s) || ServoC"), registry)


def test_the_papers_definitions_expand_with_their_bindings():
    made = []

    def factory(kind, actuators, terminates=True):
        def make(*args):
            p = Timed(2, actuators, terminates=terminates)
            p.args = args
            made.append((kind, args))
            return p
        return make
    registry = {"Search": factory("Search", {"base"}), "ServoC": factory("ServoC", {"pan"}, False),
                "Track": factory("Track", (), False), "ServoM": factory("ServoM", {"base"})}
    defs = parse_definitions(PAPER_DEFINITIONS)
    root = instantiate(parse_expression("RelPosition(door:D1, goal)"), registry, defs)
    assert isinstance(root, SequenceNode) and root.name == "RelPosition(door:D1, goal)"
    # InitServo's output s is what the caller binds: Search writes it, Track reads the same name
    search_args = next(a for k, a in made if k == "Search")
    track_args = next(a for k, a in made if k == "Track")
    # (RelPosition's own s is local to it: a scoped name on ctx.values)
    assert search_args == ("RelPosition.s",) and track_args == ("goal", "RelPosition.s")
    assert drive(root)[0] is Status.SUCCEEDED


def test_unknown_processes_and_wrong_arity():
    with pytest.raises(TaskError, match="unknown process 'Fly'"):
        instantiate(parse_expression("Fly(door:D1)"), {})
    defs = parse_definitions(PAPER_DEFINITIONS)
    with pytest.raises(TaskError, match="RelPosition takes 2 argument"):
        instantiate(parse_expression("RelPosition(door:D1)"), {}, defs)


def test_timeout():
    p = Timed(100)
    assert drive(p, max_ticks=5)[0] is Status.FAILED and p.reason == "timeout"
