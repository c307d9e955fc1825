"""Running task-language expressions: processes ticked each control period (MODEL.md 7).

A :class:`Process` is a tickable behaviour: ``start(ctx)`` once, then
``tick(ctx)`` every control period returning RUNNING, SUCCEEDED or FAILED
(with ``reason``), and ``stop(ctx)`` when it is cut short. It declares
the actuators it commands (``base``, ``pan``) and writes its command for
them into ``ctx.commands`` during its tick; it may read and write named
values on ``ctx.values`` (the features Search found, for Track).
``terminates`` says whether it can succeed by itself: ServoC, for
instance, keeps the camera on its target for as long as it is asked to.

Composition, precisely:

- ``A : B`` (:class:`SequenceNode`): A is started and ticked; in the tick
  A succeeds B is started and ticked too (no idle control period); the
  composition succeeds when the last part succeeds and fails, with that
  part's reason, as soon as the running part fails.
- ``A || B`` (:class:`ParallelNode`): all parts are started together and
  every part still running is ticked each period, in the written order.
  It fails, with that part's reason, as soon as any part fails (the
  others are stopped; those after it in the written order are not
  ticked in that period). A part that succeeds is not ticked again. It
  succeeds in the first tick by whose end every part that ``terminates``
  has succeeded; the parts still running (the ones that never terminate)
  are then stopped. A composition none of whose parts terminates could
  never succeed and is refused before running.
- Two parts of one parallel composition that command the same actuator
  are an :class:`ActuatorConflict`, found before anything runs (and a
  process writing an actuator it did not declare is one too, at run
  time).

Calls are resolved by :func:`instantiate`: a defined name (a
:class:`~vgnav.language.syntax.Definition`) is expanded with its
arguments for its parameters; a call's output binding ``P(args)(x)``
makes the caller's name ``x`` stand for the first name in P's body that
is neither a parameter nor bound there (InitServo's ``s``: what Search
found). Any other name is looked up in a registry of process factories.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable, Iterable, Mapping

from vgnav.errors import VgnavError
from vgnav.language.syntax import Call, Definition, Landmark, Name, Number, Parallel, Sequence, to_text
from vgnav.interfaces import Status

__all__ = ["Context", "Process", "SequenceNode", "ParallelNode", "ActuatorConflict", "TaskError", "instantiate",
           "check_actuators", "run_until_done", "tick_process"]


class TaskError(VgnavError):
    """A task that cannot run: an unknown process, a wrong number of arguments, a composition that never ends."""


class ActuatorConflict(TaskError):
    """Two processes of one parallel composition command the same actuator."""


@dataclass
class Context:
    """What a tick sees: the time, the robot's latest measurement and proprioception (set by the executor),
    named values shared by processes, and the commands written this tick (actuator -> value)."""

    t_s: float = 0.0
    measurement: Any = None
    proprio: Any = None
    values: dict = field(default_factory=dict)
    commands: dict = field(default_factory=dict)
    writer: Any = None  # the process ticking now (for the actuator check)

    def command(self, actuator: str, value) -> None:
        """Set this tick's command for ``actuator`` (the ticking process must have declared it)."""
        if self.writer is None or actuator not in self.writer.actuators:
            who = self.writer.name if self.writer is not None else "no process"
            raise ActuatorConflict(f"{who} commands the {actuator}, which it did not declare")
        self.commands[actuator] = value


class Process:
    """Base of the primitive processes. Subclasses set ``actuators`` and ``terminates`` and override the hooks."""

    actuators: frozenset[str] = frozenset()
    terminates: bool = True

    def __init__(self, name: str | None = None):
        self.name = name or type(self).__name__
        self.status = Status.RUNNING
        self.reason: str | None = None

    def start(self, ctx: Context) -> None:  # noqa: B027 - an optional hook
        pass

    def tick(self, ctx: Context) -> Status:
        raise NotImplementedError

    def stop(self, ctx: Context) -> None:  # noqa: B027 - an optional hook
        pass

    def fail(self, reason: str) -> Status:
        self.reason = reason
        return Status.FAILED

    # the runtime's side
    def leaves(self) -> list["Process"]:
        return [self]

    def text(self) -> str:
        return self.name


class _Node(Process):
    def __init__(self, parts: list[Process], name: str):
        super().__init__(name)
        self.parts = parts
        self.actuators = frozenset().union(*(p.actuators for p in parts))

    def leaves(self):
        return [leaf for p in self.parts for leaf in p.leaves()]


def tick_process(p: Process, ctx: Context) -> Status:
    """Tick ``p`` once (a leaf as the writer of its commands) and record its status."""
    if isinstance(p, _Node):
        s = p.tick(ctx)
    else:
        ctx.writer = p
        s = p.tick(ctx)
        ctx.writer = None
    p.status = s
    return s


class SequenceNode(_Node):
    """``A : B : ...``: see the module's semantics."""

    def __init__(self, parts: list[Process], name: str | None = None):
        super().__init__(parts, name or " : ".join(p.text() for p in parts))
        self.terminates = all(p.terminates for p in parts)
        self.index = 0

    def start(self, ctx):
        self.index = 0
        self.parts[0].start(ctx)

    def tick(self, ctx):
        while True:
            part = self.parts[self.index]
            s = tick_process(part, ctx)
            if s is Status.FAILED:
                self.reason = part.reason
                return s
            if s is Status.RUNNING:
                return s
            self.index += 1
            if self.index == len(self.parts):
                return Status.SUCCEEDED
            self.parts[self.index].start(ctx)

    def stop(self, ctx):
        if self.index < len(self.parts):
            self.parts[self.index].stop(ctx)

    def current(self) -> Process:
        return self.parts[min(self.index, len(self.parts) - 1)]

    def text(self):
        return " : ".join(f"({p.text()})" if isinstance(p, SequenceNode) else p.text() for p in self.parts)


class ParallelNode(_Node):
    """``A || B || ...``: see the module's semantics."""

    def __init__(self, parts: list[Process], name: str | None = None):
        super().__init__(parts, name or " || ".join(p.text() for p in parts))
        self.terminates = any(p.terminates for p in parts)
        self.done: set[int] = set()

    def start(self, ctx):
        self.done = set()
        for p in self.parts:
            p.start(ctx)

    def tick(self, ctx):
        for k, p in enumerate(self.parts):
            if k in self.done:
                continue
            s = tick_process(p, ctx)
            if s is Status.FAILED:
                self.reason = p.reason
                for j, q in enumerate(self.parts):
                    if j != k and j not in self.done:
                        q.stop(ctx)
                return s
            if s is Status.SUCCEEDED:
                self.done.add(k)
        if all(k in self.done for k, p in enumerate(self.parts) if p.terminates):
            for k, p in enumerate(self.parts):
                if k not in self.done:
                    p.stop(ctx)
            return Status.SUCCEEDED
        return Status.RUNNING

    def stop(self, ctx):
        for k, p in enumerate(self.parts):
            if k not in self.done:
                p.stop(ctx)

    def text(self):
        return " || ".join(f"({p.text()})" if isinstance(p, _Node) else p.text() for p in self.parts)


def check_actuators(p: Process) -> None:
    """Refuse a tree in which two parts of one parallel composition command the same actuator, or in which a
    parallel composition has no part that terminates."""
    if isinstance(p, ParallelNode):
        owner: dict[str, str] = {}
        for part in p.parts:
            for a in sorted(part.actuators):
                if a in owner:
                    raise ActuatorConflict(f"{owner[a]} and {part.text()} both command the {a} in {p.text()}")
                owner[a] = part.text()
        if not p.terminates:
            raise TaskError(f"{p.text()} never succeeds: none of its parts terminates")
    for part in getattr(p, "parts", []):
        check_actuators(part)


Factory = Callable[..., Process]


def _free_names(expr, params: set[str]) -> list[str]:
    seen: list[str] = []

    def walk(e):
        if isinstance(e, Call):
            for a in e.args:
                if isinstance(a, Name) and a.id not in params and a.id not in seen:
                    seen.append(a.id)
        else:
            for q in e.parts:
                walk(q)
    walk(expr)
    return seen


def instantiate(expr, registry: Mapping[str, Factory], definitions: Iterable[Definition] = (),
                env: Mapping[str, Any] | None = None, _depth: int = 0) -> Process:
    """The process tree for ``expr``: defined names expanded, primitives built by ``registry[name](*args)``.

    An argument is passed as the landmark id (str), the number (float), or, for a name, the value ``env``
    gives it (a parameter's argument, a bound output's name on ``ctx.values``), else the name itself.
    The tree is checked with :func:`check_actuators` before it is returned.
    """
    defs = {d.name: d for d in definitions}
    env = dict(env or {})
    if _depth > 32:
        raise TaskError("definitions nest more than 32 deep (a definition that calls itself?)")

    def value(a):
        if isinstance(a, Landmark):
            return a.id
        if isinstance(a, Number):
            return a.value
        return env.get(a.id, a.id)

    def build(e):
        if isinstance(e, Parallel):
            return ParallelNode([build(q) for q in e.parts])
        if isinstance(e, Sequence):
            return SequenceNode([build(q) for q in e.parts])
        if e.process in defs:
            d = defs[e.process]
            if len(e.args) != len(d.params):
                raise TaskError(f"{d.name} takes {len(d.params)} argument(s) ({', '.join(d.params)}), "
                                f"got {len(e.args)} in {to_text(e)}")
            inner = {p: value(a) for p, a in zip(d.params, e.args)}
            outputs = _free_names(d.body, set(d.params))
            for out, bound in zip(outputs, e.binds):
                inner[out] = env.get(bound, bound)
            for out in outputs[len(e.binds):]:
                inner.setdefault(out, f"{d.name}.{out}")
            node = instantiate(d.body, registry, definitions, inner, _depth + 1)
            node.name = to_text(e)
            return node
        if e.process not in registry:
            raise TaskError(f"unknown process {e.process!r} in {to_text(e)}")
        if e.binds:
            raise TaskError(f"{e.process} is a primitive process; only a defined one binds outputs ({to_text(e)})")
        factory = registry[e.process]
        try:  # a factory marked ``wants_env`` also gets the names in scope (Search(s) finds its door_i there)
            proc = factory(*[value(a) for a in e.args], **({"env": dict(env)} if getattr(factory, "wants_env", False)
                                                           else {}))
        except TypeError as err:
            raise TaskError(f"{to_text(e)}: {err}") from None
        proc.name = to_text(Call(e.process, tuple(Name(str(value(a))) if not isinstance(a, Number) else a
                                                 for a in e.args)))
        return proc

    root = build(expr)
    if _depth == 0:
        check_actuators(root)
    return root


def run_until_done(root: Process, ctx: Context, step: Callable[[Context], bool], max_ticks: int) -> Status:
    """Start ``root`` and tick it until it ends; ``step(ctx)`` runs after each tick (apply the commands, move
    time on, measure) and may return False to stop early (then the status is FAILED, reason ``stopped``)."""
    root.start(ctx)
    for _ in range(max_ticks):
        ctx.commands = {}
        s = tick_process(root, ctx)
        if s is not Status.RUNNING:
            return s
        if not step(ctx):
            root.stop(ctx)
            root.reason = root.reason or "stopped"
            return Status.FAILED
    root.stop(ctx)
    root.reason = "timeout"
    return Status.FAILED
