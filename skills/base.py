"""The leaf base class: declared parameters, blackboard keys and capabilities, sim-time access,
reasons. Leaves reach the cell only through the capabilities they declare (`needs`)."""

from __future__ import annotations

import inspect
import re
from collections import deque
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any, ClassVar, Literal

import numpy as np
import py_trees
from py_trees.common import Status

from pegbt.core.entries import Entry
from pegbt.core.fields import Field
from pegbt.core.pose import Pose
from pegbt.skills.capabilities import ArmView, CartesianArm, Clock, Frame, HoleEstimate, WristSensor

_MISSING: Any = object()
_SENTENCE_END = re.compile(r"(?<!\beq)(?<!\bsec)(?<!\bFig)(?<!\bi\.e)(?<!\be\.g)[.!?](?=\s+[A-Z`(])")
_STATUSES = tuple(Status)  # py_trees' tick checks membership in list(Status), built every tick
_RUNNING = Status.RUNNING


@dataclass(frozen=True)
class KeyMap:
    """How one leaf's declared blackboard keys name entries of the episode's blackboard: the
    composed `remap` of its ancestors, and for every other key the prefix of the blackboard
    scope the leaf sits in ("" at the top; an included tree has its own, see docs/design.md,
    "Blackboard scopes")."""

    renamed: Mapping[str, str] = field(default_factory=dict)
    scope: str = ""

    def name(self, key: str) -> str:
        renamed = self.renamed.get(key)
        return renamed if renamed is not None else self.scope + key


@dataclass
class Context:
    """What every node of one episode shares: the cell's clock, the capabilities the cell
    provides (name -> provider, see pegbt.skills.capabilities), the blackboard, the episode
    seed, the failures reported so far (sim time, node path, reason), and learned models given
    in place of the ones leaves would load (role -> model; data generators put an oracle here)."""

    clock: Clock
    capabilities: dict[str, Any] = field(default_factory=dict)  # the cell's, and those leaves provided
    blackboard: dict[str, Any] = field(default_factory=dict)
    seed: int = 0  # the episode's: leaves that draw random numbers mix it into their own seed
    # bounded: a condition failing on every tick of a long episode must not grow memory
    failures: deque[tuple[float, str, str]] = field(default_factory=lambda: deque(maxlen=256))
    models: Mapping[str, Any] = field(default_factory=dict)
    commander: Any = None  # the leaf whose arm command is in force (None: holding)

    def __post_init__(self) -> None:
        self.cell_capabilities = frozenset(self.capabilities)  # a leaf's provision never replaces these

    def report_failure(self, path: str, reason: str) -> None:
        self.failures.append((self.clock.time, path, reason))


class _CommandingArm(ArmView):
    """A leaf's view of the arm: the same arm, noting which leaf's command is in force, so that
    a leaf that stops holds the arm only if its own command is still the one running."""

    __slots__ = ("_ctx", "_leaf")

    def __init__(self, arm: CartesianArm, ctx: Context, leaf: Skill) -> None:
        super().__init__(arm)
        self._ctx, self._leaf = ctx, leaf

    def command_twist(self, twist: np.ndarray, frame: Frame = "world") -> None:
        self._ctx.commander = self._leaf
        self._arm.command_twist(twist, frame)

    def command_wrench(
        self, wrench: np.ndarray, target: Pose, stiffness: np.ndarray, damping: np.ndarray, frame: Frame = "world"
    ) -> None:
        self._ctx.commander = self._leaf
        self._arm.command_wrench(wrench, target, stiffness, damping, frame)

    def hold(self) -> None:
        self._ctx.commander = None
        self._arm.hold()


class UndeclaredEntry(LookupError):
    """A leaf read or wrote a blackboard entry it did not declare: the validator, the export's
    ports and the scope checks would all have judged the tree on a false declaration."""


class MistypedEntry(TypeError):
    """A leaf wrote a value that is not of the type its declaration of the entry states: every
    reader the validator let through was judged on that type."""


def declared(entries: Iterable[Entry | str]) -> dict[str, Entry]:
    """Declarations by key; a bare name (a plug-in's, a test's) declares an entry of any type."""
    return {e.name: e for e in (item if isinstance(item, Entry) else Entry(item) for item in entries)}


class Skill(py_trees.behaviour.Behaviour):
    """Base of every leaf. Subclasses declare `params` (core.fields.Field per name), the
    blackboard keys they read and write, and implement py_trees' initialise/update/terminate.

    A leaf never blocks or steps physics: it reads sensors and sends one command per tick.
    Blackboard keys go through the node's KeyMap (declared name -> name on the blackboard)."""

    kind: ClassVar[Literal["skill", "condition"]] = "skill"
    params: ClassVar[Mapping[str, Field]] = {}
    # the entries read and written (core.entries.Entry: what each holds; the shipped ones in
    # pegbt.skills.entries); a bare name declares an entry of any type, unit and frame
    reads: ClassVar[tuple[Entry | str, ...]] = ()
    writes: ClassVar[tuple[Entry | str, ...]] = ()
    defaults: ClassVar[Mapping[str, Any]] = {}  # read keys with a default need no writer
    needs: ClassVar[frozenset[str]] = frozenset()  # capabilities (pegbt.skills.capabilities.CAPABILITIES)
    # capabilities this leaf establishes in the episode for the leaves after it, where a cell
    # offers them only once a leaf has run (LocateHole: a camera cell's hole estimate)
    provides: ClassVar[frozenset[str]] = frozenset()
    paper: ClassVar[str] = ""  # where the leaf comes from, shown by `pegbt skills` ("004 Fig. 4, S3")
    # never RUNNING: decides in the tick it starts (the validator's reactive-composite check)
    finishes_at_once: ClassVar[bool] = False

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        # the names follow the declarations: a leaf overriding them alone would read and write
        # entries that neither `read`/`write` nor the validator know
        for names, entries in (("keys_read", "entries_read"), ("keys_written", "entries_written")):
            if names in vars(cls):
                raise TypeError(f"{cls.__name__} overrides `{names}`: override `{entries}` (what each entry holds)")

    def __init__(
        self, name: str, params: Mapping[str, Any], ctx: Context, path: str, keys: KeyMap | Mapping[str, str]
    ) -> None:
        super().__init__(name)
        self.args = dict(params)
        self.ctx = ctx
        self.path = path
        self.key_map = keys if isinstance(keys, KeyMap) else KeyMap(dict(keys))
        self.reason = ""
        self._arm_view: _CommandingArm | None = None
        # what `read` and `write` accept: the declarations the validator checked, enforced
        self._writable = self.entries_written(self.args)
        self._readable = self.entries_read(self.args).keys() | self._writable.keys()  # a writer reads back its own
        self.reset()

    def tick(self) -> Iterator[py_trees.behaviour.Behaviour]:
        """pegbt owns the tick of every node, leaves as composites (docs/design.md, "Decisions",
        issue 27): py_trees' `Behaviour` is the data base (status, name, parent, iterator) and
        the authoring API (`initialise`/`update`/`terminate`), whose order this keeps step for
        step (initialise unless RUNNING, update, stop unless RUNNING, then the new status),
        without the debug f-string and the list of statuses py_trees builds on every tick of
        every leaf (issue 11)."""
        if self.status is not _RUNNING:
            self.initialise()
        new_status = self.update()  # self.status still the old one: terminate() may look at it
        if new_status not in _STATUSES:
            self.logger.error(f"A behaviour returned an invalid status, setting to INVALID [{new_status}][{self.name}]")
            new_status = Status.INVALID
        if new_status is not _RUNNING:
            self.stop(new_status)
        self.status = new_status
        yield self

    def stop(self, new_status: Status) -> None:
        """pegbt's stop, py_trees' order (terminate, then the status, then a fresh iterator),
        without its eagerly formatted debug message."""
        self.terminate(new_status)
        self.status = new_status
        self.iterator = self.tick()

    @classmethod
    def summary(cls) -> str:
        """The first sentence of the docstring's first paragraph, whole however many lines it
        runs over (a citation's `eq.`, `sec.`, `Fig.`, `i.e.`, `e.g.` end no sentence)."""
        paragraph = " ".join(inspect.cleandoc(cls.__doc__ or "").split("\n\n")[0].split())
        end = _SENTENCE_END.search(paragraph)
        return paragraph[: end.start() + 1] if end else paragraph

    @classmethod
    def entries_read(cls, params: Mapping[str, Any]) -> dict[str, Entry]:
        """The blackboard entries read, by key before remapping, with what each holds; override
        when a parameter names the key."""
        return declared(cls.reads)

    @classmethod
    def entries_written(cls, params: Mapping[str, Any]) -> dict[str, Entry]:
        return declared(cls.writes)

    @classmethod
    def keys_read(cls, params: Mapping[str, Any]) -> set[str]:
        """Blackboard keys read, before remapping."""
        return set(cls.entries_read(params))

    @classmethod
    def keys_written(cls, params: Mapping[str, Any]) -> set[str]:
        return set(cls.entries_written(params))

    @classmethod
    def needed(cls, params: Mapping[str, Any]) -> frozenset[str]:
        """The capabilities a node of this leaf uses with these params: `needs`; override where
        a parameter picks the capability (a hand leaf's `hand: left`)."""
        return cls.needs

    def reset(self) -> None:
        """Set up state kept across ticks, which `initialise()` cannot hold for a condition (a
        condition is initialised on every tick). Called once at construction, and by a guard on
        its condition whenever the node it guards starts."""

    def capability(self, name: str) -> Any:
        """The provider of a declared capability; the runner refuses, before anything ticks, a
        cell that lacks one a leaf of the tree needs (and no leaf provides)."""
        assert name in self.needed(self.args), f"{type(self).__name__} uses '{name}' without declaring it in `needs`"
        provider = self.ctx.capabilities.get(name)
        if provider is None:
            raise LookupError(f"no '{name}' yet: the cell has none, and no leaf that provides it has run")
        return provider

    def provide(self, name: str, provider: Any) -> None:
        """Establish a capability this leaf declares in `provides`, for the leaves after it,
        where the cell has none of its own (a camera cell's hole estimate: `LocateHole`'s)."""
        assert name in self.provides, f"{type(self).__name__} provides '{name}' without declaring it in `provides`"
        if name not in self.ctx.cell_capabilities:
            self.ctx.capabilities[name] = provider

    @property
    def arm(self) -> CartesianArm:
        if self._arm_view is None:
            self._arm_view = _CommandingArm(self.capability("arm"), self.ctx, self)
        return self._arm_view

    @property
    def wrist(self) -> WristSensor:
        return self.capability("wrist")

    @property
    def perception(self) -> HoleEstimate:
        return self.capability("perception")

    def terminate(self, new_status: Status) -> None:
        """A leaf that stops while its own arm command is still in force holds the arm, so that
        a preempted, halted or finished leaf never leaves its last command running. Subclasses
        that override this call it."""
        if self.ctx.commander is self:
            self.ctx.commander = None
            self.ctx.capabilities["arm"].hold()

    @property
    def now(self) -> float:
        return self.ctx.clock.time

    def read(self, key: str, default: Any = _MISSING) -> Any:
        if key not in self._readable:
            raise UndeclaredEntry(f"{type(self).__name__} reads '{key}' without declaring it in `reads`")
        name = self.key_map.name(key)
        if name in self.ctx.blackboard:
            return self.ctx.blackboard[name]
        if default is not _MISSING:
            return default
        if key in self.defaults:
            return self.defaults[key]
        raise KeyError(key if name == self.key_map.scope + key else name)  # a scope's prefix says nothing

    def write(self, key: str, value: Any) -> None:
        entry = self._writable.get(key)
        if entry is None:
            raise UndeclaredEntry(f"{type(self).__name__} writes '{key}' without declaring it in `writes`")
        if not entry.holds(value):
            raise MistypedEntry(
                f"{type(self).__name__} writes '{key}' as {type(value).__name__}, declared {entry.meaning()}"
            )
        self.ctx.blackboard[self.key_map.name(key)] = value

    def fail(self, reason: str) -> Status:
        """Return FAILURE from update() with a reason the runner reports."""
        self.reason = reason
        self.ctx.report_failure(self.path, reason)
        return Status.FAILURE


class Condition(Skill):
    """A leaf that only checks: SUCCESS when it holds, FAILURE otherwise, never RUNNING."""

    kind = "condition"
    finishes_at_once = True

    def check(self) -> bool | str:
        """True when the condition holds; False or a reason string when it does not."""
        raise NotImplementedError

    def update(self) -> Status:
        verdict = self.check()
        if verdict is True:
            return Status.SUCCESS
        return self.fail(verdict if isinstance(verdict, str) else f"{self.name} does not hold")
