"""`pegbt demo record|show` and `pegbt learn ilc`: 003's demonstrations and iterative learning as
`pegbt.commands` plug-ins (pyproject.toml names `add_demo` and `add_learn`). `add_*` import only
argparse helpers, since they run on every start of `pegbt`, `--help` included; the cell,
matplotlib and the trees load in the handlers."""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path
from typing import Any

from pegbt.core.arguments import add_cell_params, assignments, positive_int, seed
from pegbt.core.diagnostics import Diagnostic, InputError
from pegbt.core.files import check_outputs, write_with
from pegbt.trees.results.images import image_out

LFD_TREE = str(Path(__file__).resolve().parents[2] / "lfd_cranfield.yaml")


def add_demo(subparsers: Any) -> None:
    """Add `demo record` and `demo show` to the `pegbt` subparsers."""
    demo = subparsers.add_parser("demo", help="record and plot demonstrations (003)")
    actions = demo.add_subparsers(dest="action", required=True, metavar="ACTION")
    rec = actions.add_parser(
        "record", help="record a demonstration: the teacher guiding the peg by hand, or a tree running"
    )
    rec.add_argument("source", metavar="TREE_OR_TEACHER", help="'teacher', or a tree file to record as it runs")
    rec.add_argument("--cell", default="cranfield", help="a cell name or file (default cranfield)")
    rec.add_argument("--seed", type=seed, default=0, metavar="S", help="the episode: plate pose, teacher's style")
    rec.add_argument("-o", "--out", required=True, metavar="DEMO.npz")
    rec.add_argument("--param", action="append", metavar="NAME=VALUE", help="a tree param (with a tree)")
    add_cell_params(rec)
    rec.set_defaults(func=record_command)
    tilted = actions.add_parser(
        "record-set", help="record 000's demonstration set: the tilted teacher, one demonstration per seed"
    )
    tilted.add_argument("--cell", default="round_hole", help="a cell name or file (default round_hole)")
    tilted.add_argument("--seed", type=seed, default=0, metavar="S", help="the first seed")
    tilted.add_argument("--count", type=positive_int, default=50, metavar="N", help="demonstrations (000: 50)")
    tilted.add_argument("-o", "--out", required=True, metavar="FOLDER", help="written as demo_<seed>.npz")
    add_cell_params(tilted)
    tilted.set_defaults(func=record_set_command)
    show = actions.add_parser("show", help="plot a demonstration's pose and wrench")
    show.add_argument("demo", metavar="DEMO.npz")
    show.add_argument("--out", required=True, metavar="FILE.png", help="the image; its extension gives the format")
    show.set_defaults(func=show_command)


def add_learn(subparsers: Any) -> None:
    """Add `learn ilc` to the `pegbt` subparsers."""
    learn = subparsers.add_parser("learn", help="learn from repeated executions")
    methods = learn.add_subparsers(dest="method", required=True, metavar="METHOD")
    ilc = methods.add_parser("ilc", help="iterative learning control of a replayed demonstration (003 sec. 3.3)")
    ilc.add_argument("tree", metavar="TREE", nargs="?", default=LFD_TREE, help="default trees/lfd_cranfield.yaml")
    ilc.add_argument("--cell", default="cranfield")
    ilc.add_argument("--seed", type=seed, default=0, metavar="S", help="the one part pose the iterations run on")
    ilc.add_argument("--demo", default=None, help="the demonstration to start from (default: the tree's)")
    ilc.add_argument("--iterations", type=positive_int, default=5, metavar="N")
    ilc.add_argument("-o", "--out", required=True, metavar="ADAPTED.npz")
    ilc.add_argument("--plot", default=None, metavar="FILE.png", help="default: OUT with .png")
    ilc.add_argument("--param", action="append", metavar="NAME=VALUE", help="a tree param")
    add_cell_params(ilc)
    ilc.set_defaults(func=ilc_command)


def _demonstration(path: str) -> Any:
    from pegbt.skills.dmp.demonstration import DemonstrationError, load_demonstration
    from pegbt.skills.leaves.demonstration import resolve_demonstration

    try:
        return load_demonstration(resolve_demonstration(path))
    except DemonstrationError as exc:
        raise InputError([Diagnostic(str(exc.path), 0, 0, exc.problem)]) from None


def _inputs(*files: str | Path | None, cell: str | None = None) -> list[str | Path]:
    """The files a command reads: those named, and the cell's file (a named cell's too)."""
    from pegbt.trees.engine.sources import cell_file

    return [f for f in (*files, cell_file(cell) if cell else None) if f is not None]


def record_command(args: argparse.Namespace) -> int:
    """Record one demonstration and write it; exit 1 (nothing written) when the peg did not end inserted."""
    from pegbt.sim import load_cell
    from pegbt.trees.engine.loader import load_tree
    from pegbt.trees.learning.lfd.demonstrate import GUIDED_TREE, TEACHER, Teacher, record

    by_hand = args.source == TEACHER
    check_outputs({"-o": args.out}, _inputs(None if by_hand else args.source, cell=args.cell))
    params = assignments(args.param, "--param")
    cell = load_cell(args.cell, assignments(args.cell_param, "--cell-param"))
    tree = load_tree(GUIDED_TREE if by_hand else args.source, params=params, registry=getattr(args, "registry", None))
    recorder = record(cell, tree, args.seed, Teacher() if by_hand else None, args.source)
    demo = recorder.demonstration
    assert demo is not None
    if not recorder.inserted:
        print(f"not written: the peg did not end inserted ({len(demo.times)} samples, {demo.duration:.2f} s)")
        return 1
    demo.save(args.out)
    print(f"wrote {args.out}: {len(demo.times)} samples at {demo.rate:g} Hz, {demo.duration:.2f} s, {demo.source}")
    return 0


def record_set_command(args: argparse.Namespace) -> int:
    """Record `--count` tilted demonstrations into a folder; exit 1 if none ended inserted."""
    from pegbt.sim import load_cell
    from pegbt.trees.learning.lfd.tilted import record_set

    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise InputError([Diagnostic(args.out, 0, 0, "not a folder")])
    cell = load_cell(args.cell, assignments(args.cell_param, "--cell-param"))
    written = record_set(cell, range(args.seed, args.seed + args.count), out)
    print(f"wrote {len(written)} of {args.count} demonstrations to {out} (the others did not end inserted)")
    return 0 if written else 1


def show_command(args: argparse.Namespace) -> int:
    """Plot position, orientation, force and torque of a demonstration over time."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    image_out({"--out": args.out}, [args.demo])
    demo = _demonstration(args.demo)
    local = np.array([demo.pose(i).relative_to(demo.part_pose).position for i in range(len(demo.times))])
    fig, axes = plt.subplots(2, 2, figsize=(10, 6), sharex=True, layout="constrained")
    panels = [
        (axes[0, 0], local * 1e3, ("x", "y", "z"), "tip in the part's hole frame [mm]"),
        (axes[0, 1], demo.quaternions, ("qw", "qx", "qy", "qz"), "orientation (unit quaternion)"),
        (axes[1, 0], demo.wrenches[:, :3], ("Fx", "Fy", "Fz"), "force on the peg, tcp [N]"),
        (axes[1, 1], demo.wrenches[:, 3:], ("Mx", "My", "Mz"), "torque on the peg, tcp [N m]"),
    ]
    for ax, values, labels, title in panels:
        for column, label in zip(values.T, labels, strict=True):
            ax.plot(demo.times, column, label=label, linewidth=1)
        ax.set_title(title)
        ax.legend(loc="best", fontsize="small")
    for ax in axes[1]:
        ax.set_xlabel("time [s]")
    fig.suptitle(f"{Path(args.demo).name}: {demo.source or 'demonstration'} on {demo.cell}, {demo.duration:.2f} s")
    try:
        write_with(args.out, fig.savefig)
    finally:
        plt.close(fig)
    print(f"wrote {args.out}")
    return 0


def ilc_command(args: argparse.Namespace) -> int:
    """Run ILC over repeated executions on one part pose; write the last adapted trajectory and the plot."""
    from pegbt.sim import load_cell
    from pegbt.skills.leaves.demonstration import resolve_demonstration
    from pegbt.trees.engine.loader import load_tree
    from pegbt.trees.learning.lfd.ilc import learn, plot

    params = assignments(args.param, "--param")
    start = args.demo or params.pop("demo", None)
    tree = load_tree(args.tree, params=params)
    if start is None:
        start = tree.params.get("demo")
    if start is None:
        raise InputError([Diagnostic(args.tree, 0, 0, "the tree has no 'demo' param: give --demo")])
    picture = args.plot or str(Path(args.out).with_suffix(".png"))
    inputs = _inputs(*tree.sources, resolve_demonstration(str(start)), cell=args.cell)
    image_out({"--plot" if args.plot else "the plot beside -o": picture}, inputs, others={"-o": args.out})
    demonstration = _demonstration(str(start))
    cell = load_cell(args.cell, assignments(args.cell_param, "--cell-param"))

    def show(step: Any) -> None:
        error = "-" if step.wrench_error is None else f"{step.wrench_error:.2f} N"
        replay = "-" if step.replay_time is None else f"{step.replay_time:.2f} s"
        print(f"iteration {step.index}: wrench error {error}, replay {replay}, {step.status} {step.reason}".rstrip())

    with tempfile.TemporaryDirectory() as work:
        history, adapted = learn(args.tree, cell, args.seed, str(start), args.iterations, Path(work), params, show)
    if adapted is None:
        print("no replay reached its end: nothing written")
        return 1
    adapted.save(args.out)
    plot(history, demonstration.duration, Path(picture), f"ILC on {cell.name}, seed {args.seed}")
    print(f"wrote {args.out} and {picture}")
    return 0
