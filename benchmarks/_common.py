"""Shared by the benchmarks: where results go and what machine produced them."""

from __future__ import annotations

import json
import os
import platform
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from pegbt.trees.results.results_file import versions

RESULTS = Path(__file__).parent / "results"
# Markdown tables as each run wrote them; the site shows the JSON's figures (docs/gen_pages.py)
HISTORY = RESULTS / "history"


def machine() -> dict[str, Any]:
    """The machine and the versions that made a figure (a figure holds for them alone)."""
    return {
        "cpu": platform.processor() or platform.machine(),
        "cores": os.cpu_count(),
        "load_average": list(os.getloadavg()),
        "versions": versions(),
    }


def write_result(name: str, data: dict[str, Any], out: str | None = None) -> Path:
    path = Path(out) if out else RESULTS / f"{name}.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps({"benchmark": name, "machine": machine(), **data}, indent=2) + "\n")
    return path


def publish(
    name: str,
    summary: dict[str, Any],
    markdown: Callable[[dict[str, Any], str], str],
    argv: Sequence[str] | None,
    out: str | None = None,
    table: str = "",
) -> Path:
    """Write the JSON result, then the markdown (to `table` unless it is empty, and to stdout),
    which quotes the command line that made it."""
    path = write_result(name, summary, out)
    given = sys.argv[1:] if argv is None else list(argv)
    text = markdown(summary, " ".join([f"python -m benchmarks.{name}", *given]))
    if table:
        Path(table).write_text(text)
    print(text)
    print(f"wrote {path}")
    return path


def failure_lines(failures: Sequence[dict[str, Any]]) -> list[str]:
    """A markdown list of the failed episodes: seed, reason, and when it ended."""
    if not failures:
        return ["Failures: none."]
    return ["Failures:", *(f"- seed {f['seed']}: {f['reason']} (after {f['sim_time_s']:.2f} s)" for f in failures)]
