"""Outputs never destroy anything (issue 26, section 1): every command writes through
`pegbt.core.files`, which refuses before any work an output that is not a regular file, that is
an input (an include too), or that another run holds, and which leaves no half file and no
temporary file when the disk fills. Each case runs `pegbt` as a user would, in a subprocess."""

from __future__ import annotations

import os
import resource
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
LOGIC = str(ROOT / "examples" / "logic.yaml")
PEGBT = [sys.executable, "-m", "pegbt.trees.cli.main"]
SLOW = "pegbt: 1\nname: slow\nroot:\n  skill: Wait\n  with: {duration: 20000 s}\n"


def _refused(*args: str, text: str, timeout: float = 60) -> str:
    """Run pegbt; it must exit 2 with one line holding `text` and no traceback, within `timeout`."""
    done = subprocess.run([*PEGBT, *args], capture_output=True, text=True, timeout=timeout)
    assert done.returncode == 2, done.stderr
    assert "Traceback" not in done.stderr + done.stdout
    lines = [line for line in done.stderr.splitlines() if text in line]
    assert lines, done.stderr
    return lines[0]


def test_a_device_a_fifo_and_a_symlink_loop_are_refused_as_outputs_and_left_alone(tmp_path) -> None:
    before = os.stat("/dev/null")
    _refused("run", LOGIC, "--json", "/dev/null", text="is a character device, not a regular file")
    after = os.stat("/dev/null")
    assert stat.S_ISCHR(after.st_mode) and after.st_ino == before.st_ino
    fifo = tmp_path / "fifo.json"
    os.mkfifo(fifo)
    _refused("run", LOGIC, "--trace", str(fifo), text="is a FIFO, not a regular file", timeout=30)
    loop = tmp_path / "loop.json"
    loop.symlink_to(tmp_path / "loop.json")
    _refused("run", LOGIC, "--json", str(loop), text="a symlink loop")
    _refused("schema", "--out", str(fifo), text="is a FIFO")
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)


def test_no_output_lands_on_an_included_file(tmp_path) -> None:
    """show --dot, export -o and run --json onto a file the tree includes: refused, the file kept."""
    part = tmp_path / "part.yaml"
    part.write_text("pegbt: 1\nname: part\nroot:\n  skill: Wait\n  with: {duration: 0.1 s}\n")
    tree = tmp_path / "tree.yaml"
    tree.write_text("pegbt: 1\nname: whole\nroot:\n  include: part.yaml\n")
    kept = part.read_text()
    _refused("show", str(tree), "--dot", str(part), text="--dot: is an input of this command")
    _refused("export", str(tree), "-o", str(part), text="-o: is an input of this command")
    _refused("run", str(tree), "--json", str(part), text="--json: is an input of this command")
    hard = tmp_path / "hard.yaml"
    os.link(part, hard)  # another name of the same file is the same file
    _refused("run", str(tree), "--trace", str(hard), text="--trace: is an input of this command")
    assert part.read_text() == kept


def test_a_second_run_on_the_same_results_is_refused_while_the_first_runs(tmp_path) -> None:
    tree = tmp_path / "slow.yaml"
    tree.write_text(SLOW)
    out = tmp_path / "out.json"
    first = subprocess.Popen(
        [
            *PEGBT,
            "run",
            str(tree),
            "--quiet",
            "--episodes",
            "3",
            "--cell-param",
            "time_limit=20000",
            "--json",
            str(out),
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        partial = Path(f"{out}.partial.jsonl")
        end = time.monotonic() + 60
        while not partial.exists():
            assert time.monotonic() < end and first.poll() is None, "the first run never started its batch"
            time.sleep(0.05)
        _refused("run", LOGIC, "--json", str(out), text="another pegbt run is writing")
        _refused("run", "--resume", str(out), text="another pegbt run is writing")
        assert first.poll() is None  # the first run goes on, its partial file whole
        assert partial.read_text().startswith('{"type": "config"')
    finally:
        first.send_signal(signal.SIGINT)
        first.communicate(timeout=60)
    assert out.exists() and not partial.exists()  # the interrupted first run kept what it had


@pytest.mark.skipif(not hasattr(resource, "RLIMIT_FSIZE"), reason="no file-size limit to stand in for a full disk")
def test_a_full_disk_is_one_line_naming_the_file_and_what_it_kept(tmp_path) -> None:
    """RLIMIT_FSIZE makes writes past 600 bytes fail as a full disk would (EFBIG, not ENOSPC:
    the same path through the code); the partial file keeps the episodes written before."""
    out = tmp_path / "out.json"

    def small_disk() -> None:
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (6000, 6000))

    done = subprocess.run(
        [*PEGBT, "run", LOGIC, "--quiet", "--episodes", "200", "--json", str(out)],
        capture_output=True,
        text=True,
        timeout=120,
        preexec_fn=small_disk,
    )
    assert done.returncode == 2, done.stderr
    assert "Traceback" not in done.stderr
    (line,) = [line for line in done.stderr.splitlines() if "cannot write" in line]
    assert f"{out}.partial.jsonl" in line and "episodes finished before" in line
    assert not [p.name for p in tmp_path.iterdir() if p.name.endswith(".tmp")]


def test_readers_refuse_a_fifo_at_once(tmp_path) -> None:
    fifo = tmp_path / "results.json"
    os.mkfifo(fifo)
    _refused("report", str(fifo), "--out", str(tmp_path / "r.html"), text="not a regular file (a FIFO)", timeout=30)
    _refused("run", "--resume", str(fifo), text="not a regular file (a FIFO)", timeout=30)
    _refused("report", str(fifo), "--out", str(tmp_path / "r.png"), text="not a regular file (a FIFO)", timeout=30)


def test_learn_ilc_checks_its_plot_before_any_episode(tmp_path) -> None:
    """Refused before the first iteration (today's mistake was finding out after all of them)."""
    tree = ROOT / "trees" / "lfd_cranfield.yaml"
    kept = tree.read_bytes()
    _refused("learn", "ilc", str(tree), "-o", str(tmp_path / "a.npz"), "--plot", str(tree), text="--plot: is an input")
    assert tree.read_bytes() == kept and not (tmp_path / "a.npz").exists()


def test_path_edge_cases_are_one_line(tmp_path) -> None:
    """A tree that is a symlink loop, and output names past the file system's limit once pegbt's
    suffixes (`.partial.jsonl`, the temporary file's) are added."""
    loop = tmp_path / "loop.yaml"
    loop.symlink_to(loop)
    assert _refused("validate", str(loop), text="a symlink loop") == f"{loop}:1:1: cannot read file: a symlink loop"
    long_enough_alone = tmp_path / ("b" * 240 + ".json")  # fits, but its partial file does not
    _refused("run", LOGIC, "--json", str(long_enough_alone), text="the name is longer than the file system allows")
    too_long = tmp_path / ("c" * 300 + ".json")
    _refused("run", LOGIC, "--json", str(too_long), text="--json: the name is longer than the file system allows")
    assert list(tmp_path.iterdir()) == [loop]


def test_a_model_or_demonstration_a_tree_names_is_an_input_too(tmp_path) -> None:
    """The files leaf parameters name (Field.file) are among the tree's sources: no output lands
    on them, and the results record their digests for --resume."""
    from pegbt.trees.engine.loader import load_tree

    lock, lfd = ROOT / "trees" / "lock_insertion.yaml", ROOT / "trees" / "lfd_cranfield.yaml"
    model = ROOT / "skills" / "models" / "contact_state_1dcnn_gru.npz"
    demo = ROOT / "skills" / "models" / "cranfield_round_demo.npz"
    assert str(model.resolve()) in load_tree(lock).sources and str(demo.resolve()) in load_tree(lfd).sources
    kept = model.read_bytes()
    _refused("run", str(lock), "--json", str(model), text="--json: is an input of this command")
    _refused("export", str(lfd), "-o", str(demo), text="-o: is an input of this command")
    assert model.read_bytes() == kept


def test_an_image_the_work_would_end_in_is_checked_before_the_work(tmp_path) -> None:
    """`learn ilc --plot a.txt` found out after every iteration that matplotlib cannot write
    .txt; now it is refused at once, and so is a plot on the trajectory's own file."""
    out = tmp_path / "a.npz"
    _refused("learn", "ilc", "-o", str(out), "--plot", str(tmp_path / "a.txt"), text="--plot: cannot write a '.txt'")
    _refused("learn", "ilc", "-o", str(out), "--plot", str(out), text="--plot: the same file as -o")
    assert not out.exists()


def test_a_trace_given_through_a_symlink_is_written_where_the_link_points(tmp_path) -> None:
    target = tmp_path / "else" / "t.jsonl"
    target.parent.mkdir()
    target.write_text("old\n")
    link = tmp_path / "link.jsonl"
    link.symlink_to(target)
    done = subprocess.run([*PEGBT, "run", LOGIC, "--quiet", "--trace", str(link)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert link.is_symlink() and target.read_text().startswith('{"type": "run"')
