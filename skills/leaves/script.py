"""BehaviorTree.CPP's Script and ScriptCondition: blackboard scripts in the language of
pegbt.core.script (docs/guide/tree-files.md, "Scripts"), parsed when the tree loads, so that a syntax error is a
`file:line:col` diagnostic, and run through Skill.read/Skill.write, so that remapping and
blackboard scopes apply. An error at run time (a type error, a missing key) fails the leaf with
its message as the reason, where BehaviorTree.CPP 4.10's Script throws out of the tick (docs/guide/tree-files.md,
"Deliberate differences")."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

from py_trees.common import Status

from pegbt.core.entries import Entry
from pegbt.core.fields import Field, TextError
from pegbt.core.script import (
    Program,
    ScriptRuntimeError,
    ScriptSyntaxError,
    parse_condition,
    parse_script,
    run,
    shown,
)
from pegbt.skills.base import Condition, Skill, declared
from pegbt.skills.registry import register

_UNSET: Any = object()


def _located(parse: Callable[[str], Program]) -> Callable[[str], Program]:
    """`parse` raising the fields' TextError, which the loader reports at the character."""

    def checked(code: str) -> Program:
        try:
            return parse(code)
        except ScriptSyntaxError as exc:
            raise TextError(exc.message, exc.offset) from None

    return checked


class _ScriptLeaf(Skill):
    """What both leaves share: the blackboard keys are the parsed code's."""

    @classmethod
    def entries_read(cls, params: Mapping[str, Any]) -> dict[str, Entry]:
        return declared(params["code"].reads)  # a script knows no units: its entries agree with any

    @classmethod
    def entries_written(cls, params: Mapping[str, Any]) -> dict[str, Entry]:
        return declared(params["code"].writes)


@register
class Script(_ScriptLeaf):
    """Run statements on the blackboard (`attempts += 1; done = attempts >= 3`), then SUCCESS;
    FAILURE with the reason on a type error or a key that is not set (BehaviorTree.CPP's Script,
    except that it throws there)."""

    finishes_at_once = True

    params = {
        "code": Field(
            str,
            parse=_located(parse_script),
            doc="statements separated by ';'; `:=` creates a key, `=` `+=` `-=` `*=` `/=` change one",
        )
    }
    paper = "BehaviorTree.CPP 4, Script"

    def update(self) -> Status:
        try:
            run(self.args["code"], self.read, self.write)
        except ScriptRuntimeError as exc:
            return self.fail(f"script: {exc.message}")
        return Status.SUCCESS


@register
class ScriptCondition(_ScriptLeaf, Condition):
    """SUCCESS when an expression on the blackboard is true (`attempts >= 3 && !done`)
    (BehaviorTree.CPP's ScriptCondition)."""

    params = {
        "code": Field(
            str,
            parse=_located(parse_condition),
            doc="one expression that gives true or false, without assignments",
        )
    }
    paper = "BehaviorTree.CPP 4, ScriptCondition"

    def check(self) -> bool | str:
        program: Program = self.args["code"]
        try:
            result = run(program, self.read)
        except ScriptRuntimeError as exc:
            return f"script: {exc.message}"
        if not isinstance(result, bool):
            return f"`{program}` gives {shown(result)}, not true or false"
        return result or f"`{program}` is false ({self._values(program)})"

    def _values(self, program: Program) -> str:
        """The keys the expression reads, as they are now: why it is false. A key that `&&` or
        `||` did not need to read may be unset."""
        values = ((key, self.read(key, _UNSET)) for key in program.reads)
        return ", ".join(f"{key}={shown(value)}" for key, value in values if value is not _UNSET)
