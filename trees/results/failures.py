"""Failure reasons grouped for the table a run ends with: reasons that differ only in measured
values (`/lock/S3_Align: tilt 63.2 deg beyond 40 deg`, `... 71.0 deg ...`) are one line, the
numbers elided (`tilt <x> deg beyond <x> deg`), with the node they came from and their count."""

from __future__ import annotations

import re
from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass

ELIDED = "<x>"
# A number standing as a word: not part of a node name (`S3_Align`, `Wait#2`), a path
# (`/a/b2`), a file name (`004_tree.yaml`) or an identifier.
_NUMBER = re.compile(r"(?<![\w/#.])[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?(?![\w/#])")
# `/tree/node: why`, as leaves' reasons and the runner's timeouts read
_AT_NODE = re.compile(r"^(/[^:\s]*): (.*)$", re.DOTALL)


@dataclass(frozen=True)
class FailureGroup:
    node: str  # the node path the reason names, "" for the cell's or the task's reasons
    reason: str  # the reason, numbers elided where the group holds differing values
    episodes: int


def split_node(reason: str) -> tuple[str, str]:
    """(`/tree/node`, `why`) of a reason naming a node; ("", reason) otherwise."""
    match = _AT_NODE.match(reason)
    return (match.group(1), match.group(2)) if match else ("", reason)


def elide_numbers(text: str) -> str:
    return _NUMBER.sub(ELIDED, text)


def group_failures(reasons: Iterable[str]) -> list[FailureGroup]:
    """Groups by node and elided reason, most frequent first. A group whose reasons are all
    the same keeps its numbers: there is nothing to elide."""
    counts: Counter[tuple[str, str]] = Counter()
    written: dict[tuple[str, str], set[str]] = {}
    for reason in reasons:
        node, why = split_node(reason)
        key = (node, elide_numbers(why))
        counts[key] += 1
        written.setdefault(key, set()).add(why)
    groups = []
    for (node, elided), count in counts.most_common():
        whys = written[(node, elided)]
        groups.append(FailureGroup(node, next(iter(whys)) if len(whys) == 1 else elided, count))
    return groups
