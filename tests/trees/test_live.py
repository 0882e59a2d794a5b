"""`pegbt run --live`: the tree drawn in a real pseudo-terminal as it ticks, nothing extra in a
pipe, and the same episode with and without it."""

from __future__ import annotations

import fcntl
import io
import math
import os
import pty
import re
import select
import struct
import subprocess
import sys
import termios
import time
from pathlib import Path

from rich.console import Console

from pegbt.trees.engine.runner import run_episode
from pegbt.trees.runs.batch import RunRequest, open_request
from pegbt.trees.watching.live import LiveView, sparkline

ROOT = Path(__file__).resolve().parents[2]
LOCK = str(ROOT / "trees" / "lock_insertion.yaml")
ESCAPE = re.compile(r"\x1b\[[0-9;?]*[A-Za-z]")
CURSOR_UP = re.compile(r"\x1b\[(\d*)A")


def _in_terminal(args: list[str], columns: int = 140, rows: int = 40, limit: float = 120.0) -> str:
    """What `pegbt ARGS` wrote to a pseudo-terminal of `columns` x `rows`, escapes and all."""
    leader, follower = pty.openpty()
    fcntl.ioctl(follower, termios.TIOCSWINSZ, struct.pack("HHHH", rows, columns, 0, 0))
    env = {k: v for k, v in os.environ.items() if k not in ("COLUMNS", "LINES", "NO_COLOR", "TTY_INTERACTIVE")}
    env.update(TERM="xterm-256color", MUJOCO_GL="egl")
    process = subprocess.Popen(
        [sys.executable, "-m", "pegbt.trees.cli.main", *args], stdin=follower, stdout=follower, stderr=follower, env=env
    )
    os.close(follower)
    chunks, deadline = [], time.monotonic() + limit
    while time.monotonic() < deadline:
        ready, _, _ = select.select([leader], [], [], 0.5)
        if ready:
            try:
                data = os.read(leader, 65536)
            except OSError:  # the follower closed: the command is done
                break
            if not data:
                break
            chunks.append(data)
        elif process.poll() is not None:
            break
    process.wait(timeout=10)
    os.close(leader)
    assert process.returncode == 0, b"".join(chunks).decode(errors="replace")[-2000:]
    return b"".join(chunks).decode("utf-8", errors="replace")


def _screens(raw: str) -> list[str]:
    """Each picture the live display drew, as plain text: rich redraws by moving the cursor up
    over the last picture, so the output splits there."""
    return [ESCAPE.sub("", part) for part in CURSOR_UP.split(raw)[::2]]


def test_the_tree_is_drawn_live_in_a_terminal_with_the_running_path_and_the_signals() -> None:
    raw = _in_terminal(["run", LOCK, "--live", "--live-speed", "10", "--quiet"])
    screens = _screens(raw)
    assert len(screens) > 5, "the picture is redrawn as the episode ticks"
    # mid-episode: a leaf running, its composites above it running too, the signals beside
    running = [s for s in screens if "▶ S5_Insertion" in s]
    assert running, "S5_Insertion is seen running"
    middle = running[0]
    assert "▶ contact_to_insertion" in middle and "▶ align_to_insertion" in middle
    assert "✔ S1_Approach" in middle and "✔ S2_Contact" in middle  # finished before it
    assert "running  S5_Insertion" in middle
    for signal in ("sim time", "force", "|F|", "torque", "depth", "10 x real time"):
        assert signal in middle
    times = [float(m) for s in screens for m in re.findall(r"sim time\s+([\d.]+) s", s)]
    assert times == sorted(times) and times[-1] > 4.0, "sim time advances to the end"
    last = ESCAPE.sub("", raw)
    assert "✔ S6_Complete" in last and "✔ Inserted" in last and "SUCCESS" in last


def test_live_paces_to_real_time() -> None:
    start = time.monotonic()
    _in_terminal(["run", LOCK, "--live", "--live-speed", "2", "--quiet", "--cell-param", "time_limit=2"])
    assert time.monotonic() - start >= 1.0, "2 s of sim time at 2x real time takes at least 1 s"


def test_in_a_pipe_live_prints_nothing_extra() -> None:
    def run(*extra: str) -> subprocess.CompletedProcess[str]:
        command = [sys.executable, "-m", "pegbt.trees.cli.main", "run", LOCK, "--cell-param", "time_limit=0.5", *extra]
        return subprocess.run(
            command, capture_output=True, text=True, check=True, env={**os.environ, "MUJOCO_GL": "egl"}
        )

    plain, live = run(), run("--live")
    wall = re.compile(r"mean wall time.*")  # the one line that differs from run to run
    assert wall.sub("", live.stdout) == wall.sub("", plain.stdout)
    assert live.stderr == plain.stderr and "\x1b" not in live.stderr + live.stdout
    assert "real time" not in live.stdout + live.stderr  # the live view's pace line


def test_an_episode_watched_live_is_bit_identical_to_one_not_watched() -> None:
    tree, cell = open_request(RunRequest(LOCK))
    screen = io.StringIO()
    view = LiveView(Console(file=screen, force_terminal=True, width=120, height=40), speed=math.inf)
    with view:
        watched = run_episode(tree, cell, 3, trace=True, observers=[view])
    alone = run_episode(tree, cell, 3, trace=True)
    assert "S1_Approach" in screen.getvalue()
    assert watched.trace == alone.trace and len(alone.trace) > 100
    assert {**watched.to_json(), "wall_time_s": 0} == {**alone.to_json(), "wall_time_s": 0}


def test_a_sparkline_spans_its_values_and_leaves_gaps_blank() -> None:
    assert sparkline([0.0, 1.0, math.nan, 0.5]) == "▁█ ▅"
    assert sparkline([math.nan]) == ""
