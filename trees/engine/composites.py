"""Composites with BehaviorTree.CPP 4's semantics, on py_trees' Behaviour so that leaves, the
runner and observers see ordinary py_trees nodes (docs/design.md, "Tree semantics").

A tick is a generator, as in py_trees: it yields every node it ticked, children before their
parent. py_trees' Status has no SKIPPED: a node a precondition skipped (BT.CPP's SKIPPED, core's
`Outcome.SKIPPED`) is one of pegbt's own (`Outcomes`) with status INVALID and `was_skipped` set,
and `outcome(node)` says so; sequences, fallbacks and parallels step over it, and a composite
whose children were all skipped is skipped itself. Finished children are stopped with INVALID when their composite
starts again, as py_trees does, so a leaf's `terminate()` sees the same calls as before.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from collections.abc import Sequence as Seq
from typing import Any

import py_trees
from py_trees.behaviour import Behaviour
from py_trees.common import Status

from pegbt.core.verdict import Outcome
from pegbt.skills.base import KeyMap

_RUNNING, _SUCCESS, _FAILURE, _INVALID = Status.RUNNING, Status.SUCCESS, Status.FAILURE, Status.INVALID


def skipped(node: Behaviour) -> bool:
    """The node's last tick skipped it (a `skip_if` that held, a `run_once` that has run); only
    pegbt's composites and decorators skip, never a leaf."""
    return node.status is _INVALID and isinstance(node, Outcomes) and node.was_skipped


def outcome(node: Behaviour) -> Outcome:
    """How the node's last tick left it, SKIPPED included."""
    return Outcome.SKIPPED if skipped(node) else Outcome(node.status.name)


class Outcomes:
    """How pegbt's composites and decorators end a tick: take a status, or be skipped."""

    was_skipped = False
    status: Status
    stop: Callable[[Status], None]  # the node's own

    def finish(self, status: Status) -> Iterator[Behaviour]:
        """Take `status` (RUNNING, SUCCESS or FAILURE; a final one stops the node) and yield."""
        self.was_skipped = False
        if status is _RUNNING:
            self.status = status
        else:
            self.stop(status)
        yield self  # type: ignore[misc]

    def skip(self) -> Iterator[Behaviour]:
        self.stop(_INVALID)
        self.was_skipped = True
        yield self  # type: ignore[misc]

    def run(self) -> Iterator[Behaviour]:
        yield from self.finish(_RUNNING)


class Composite(Outcomes, py_trees.composites.Composite):
    """Shared stop/reset handling of the composites below."""

    def __init__(self, name: str, children: Seq[Behaviour]) -> None:
        super().__init__(name, children)

    def stop(self, new_status: Status = _INVALID) -> None:
        if new_status is _INVALID:  # halted from above: every child that ran stops too
            for child in self.children:
                if child.status is not _INVALID:
                    child.stop(_INVALID)
        self.terminate(new_status)
        self.status = new_status

    def reset_children(self, children: Seq[Behaviour] | None = None) -> None:
        """Stop (with INVALID) every child of `children` (default all) that is not INVALID."""
        for child in self.children if children is None else children:
            if child.status is not _INVALID:
                child.stop(_INVALID)

    def halt(self, children: Seq[Behaviour]) -> None:
        """Stop the RUNNING ones of `children` (BT.CPP's haltChild)."""
        for child in children:
            if child.status is _RUNNING:
                child.stop(_INVALID)


class _Ordered(Composite):
    """A composite that goes through its children in order, with memory (it resumes at the
    child it stopped at) or `reactive` (from the first child every tick)."""

    def __init__(self, name: str, children: Seq[Behaviour], reactive: bool) -> None:
        super().__init__(name, children)
        self.reactive = reactive
        self.index = 0
        self.skipped_count = 0  # children skipped in this activation, before `index`


class Sequence(_Ordered):
    """BT.CPP Sequence (with memory: a RUNNING child is resumed, earlier children are not ticked
    again) or, `reactive`, ReactiveSequence (every tick from the first child; a child that runs
    or fails halts the children after it)."""

    def tick(self) -> Iterator[Behaviour]:
        children = self.children
        if self.status is not _RUNNING:
            self.reset_children()
            self.index = self.skipped_count = 0
        start = 0 if self.reactive else self.index
        skips = 0 if self.reactive else self.skipped_count
        for index in range(start, len(children)):
            child = children[index]
            yield from child.tick()
            status = child.status
            if status is _SUCCESS:
                continue
            if status is _INVALID:
                skips += 1
                continue
            if self.reactive:
                self.reset_children(children[index + 1 :])
            if status is _RUNNING:
                self.index, self.skipped_count = index, skips
                yield from self.run()
            else:
                yield from self.finish(_FAILURE)
            return
        yield from self.skip() if skips == len(children) else self.finish(_SUCCESS)


class Fallback(_Ordered):
    """BT.CPP Fallback (with memory) or, `reactive`, ReactiveFallback: the first child that does
    not fail decides; a child that runs or succeeds after another had, halts those after it."""

    def tick(self) -> Iterator[Behaviour]:
        children = self.children
        if self.status is not _RUNNING:
            self.index = self.skipped_count = 0
        previous = self.index
        if self.reactive:
            start, skips = 0, 0
        else:
            start, skips = self.index, self.skipped_count
            self.reset_children(children[:start])
        for index in range(start, len(children)):
            child = children[index]
            yield from child.tick()
            status = child.status
            if status is _FAILURE:
                continue
            if status is _INVALID:
                skips += 1
                continue
            if index != previous:  # a higher-priority child took over: lower ones stop
                self.reset_children(children[index + 1 :])
            self.index, self.skipped_count = index, skips
            yield from self.run() if status is _RUNNING else self.finish(_SUCCESS)
            return
        yield from self.skip() if skips == len(children) else self.finish(_FAILURE)


def threshold(count: int, children: int) -> int:
    """A parallel's success or failure count: negative counts from the number of children (-1:
    all of them), as BT.CPP's ParallelNode."""
    return max(children + count + 1, 0) if count < 0 else count


class Parallel(Composite):
    """BT.CPP ParallelNode: ticks its unfinished children in order and decides after each one:
    SUCCESS once `success_count` have succeeded, FAILURE once `failure_count` have failed or
    success can no longer be reached; the others are halted then."""

    def __init__(self, name: str, children: Seq[Behaviour], success_count: int, failure_count: int) -> None:
        super().__init__(name, children)
        self.success_count = success_count
        self.success_needed = threshold(success_count, len(children))
        self.failure_allowed = threshold(failure_count, len(children))
        self.successes = self.failures = 0
        self.finished: set[int] = set()

    def tick(self) -> Iterator[Behaviour]:
        children = self.children
        if self.status is not _RUNNING:
            self.reset_children()
            self.successes = self.failures = 0
            self.finished = set()
        skips = 0
        for index, child in enumerate(children):
            if index in self.finished:
                continue
            yield from child.tick()
            status = child.status
            if status is _SUCCESS:
                self.finished.add(index)
                self.successes += 1
            elif status is _FAILURE:
                self.finished.add(index)
                self.failures += 1
            elif status is _INVALID:
                skips += 1
            if skips == len(children):
                break
            # with "all" (a negative count) the skipped children count as succeeded, as in BT.CPP
            counted = self.successes + (skips if self.success_count < 0 else 0)
            if counted >= self.success_needed:
                self.halt(children)
                yield from self.finish(_SUCCESS)
                return
            if len(children) - self.failures < self.success_needed or self.failures >= self.failure_allowed:
                self.halt(children)
                yield from self.finish(_FAILURE)
                return
        yield from self.skip() if skips == len(children) else self.run()


class _Branching(Composite):
    """A composite whose first child, a condition, chooses which other child runs."""

    def branch_for(self) -> Iterator[Behaviour]:
        """Tick the condition; the index of the child it chooses (1 then/do, 2 else) is left in
        `self.branch`, or 0 when the tick ended here (the condition runs, was skipped, or
        failed with no else)."""
        self.branch = 0
        condition = self.children[0]
        yield from condition.tick()
        if condition.status is _RUNNING:
            yield from self.run()
        elif skipped(condition):
            yield from self.skip()
        elif condition.status is _FAILURE and len(self.children) < 3:
            self.halt(self.children)
            yield from self.finish(_FAILURE)
        else:
            self.branch = 1 if condition.status is _SUCCESS else 2


class IfThenElse(_Branching):
    """BT.CPP IfThenElse: the first child is ticked until it finishes (once per activation),
    then the second (SUCCESS) or the third (FAILURE; without one, FAILURE) decides."""

    def __init__(self, name: str, children: Seq[Behaviour]) -> None:
        super().__init__(name, children)
        self.branch = 0

    def tick(self) -> Iterator[Behaviour]:
        if self.status is not _RUNNING:
            self.reset_children()
            self.branch = 0
        if self.branch == 0:
            yield from self.branch_for()
            if self.branch == 0:
                return
        yield from _branch(self, self.children[self.branch])


class WhileDoElse(_Branching):
    """BT.CPP WhileDoElse: the first child every tick; while it succeeds the second runs, while
    it fails the third (without one, FAILURE), each halting the other."""

    def __init__(self, name: str, children: Seq[Behaviour]) -> None:
        super().__init__(name, children)
        self.branch = 0

    def tick(self) -> Iterator[Behaviour]:
        if self.status is not _RUNNING:
            self.reset_children()
        yield from self.branch_for()
        if self.branch == 0:
            return
        other = 3 - self.branch
        self.halt(self.children[other : other + 1])
        yield from _branch(self, self.children[self.branch])


class Switch(Composite):
    """BT.CPP SwitchN: every tick, the child whose case equals the blackboard value of `key`
    (compared as BT.CPP does: as numbers when both read as numbers, else as text), else the
    default child (the last one, when there is one more child than cases); a change of case
    halts the child that was running. No match and no default: FAILURE."""

    def __init__(
        self,
        name: str,
        children: Seq[Behaviour],
        key: str,
        cases: Seq[str],
        key_map: KeyMap,
        blackboard: Mapping[str, Any],
        report_failure: Any,
        path: str,
    ) -> None:
        super().__init__(name, children)
        self.key, self.cases, self.key_map, self.blackboard = key, list(cases), key_map, blackboard
        self.report_failure, self.path = report_failure, path
        self.running: Behaviour | None = None

    def chosen(self) -> Behaviour | None:
        name = self.key_map.name(self.key)
        if name in self.blackboard:
            value = self.blackboard[name]
            for case, child in zip(self.cases, self.children, strict=False):
                if case_matches(value, case):
                    return child
        return self.children[-1] if len(self.children) > len(self.cases) else None

    def tick(self) -> Iterator[Behaviour]:
        if self.status is not _RUNNING:
            self.reset_children()
            self.running = None
        child = self.chosen()
        if self.running is not None and self.running is not child:
            self.running.stop(_INVALID)
        self.running = None
        if child is None:
            value = self.blackboard.get(self.key_map.name(self.key), "<not set>")
            self.report_failure(self.path, f"no case of switch '{self.key}' matches {value!r} and there is no default")
            yield from self.finish(_FAILURE)
            return
        yield from child.tick()
        if child.status is _RUNNING:
            self.running = child
        yield from _outcome(self, child)


def case_matches(value: Any, case: str) -> bool:
    """BT.CPP's CheckStringEquality: equal as numbers when both read as numbers, else as text
    (booleans as `true`/`false`)."""
    text = ("true" if value else "false") if isinstance(value, bool) else str(value)
    if text == case:
        return True
    try:
        return float(text) == float(case)
    except ValueError:
        return False


def _branch(parent: Composite, child: Behaviour) -> Iterator[Behaviour]:
    yield from child.tick()
    yield from _outcome(parent, child)


def _outcome(parent: Composite, child: Behaviour) -> Iterator[Behaviour]:
    """The parent ends as its one chosen child did."""
    if child.status is _RUNNING:
        yield from parent.run()
    elif skipped(child):
        yield from parent.skip()
    else:
        yield from parent.finish(child.status)
