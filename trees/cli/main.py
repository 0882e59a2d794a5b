"""The `pegbt` command line. Exit codes: 0 done, 1 success rate below --require, 2 bad input.

Commands from plug-ins: every entry point of the group `pegbt.commands` names a function
`add(subparsers)` that is given the `argparse` subparsers action of `pegbt` and adds its
command with `subparsers.add_parser(NAME, help=...)`, its options, and
`set_defaults(func=handler)`; `handler(args) -> int` returns the exit code and may raise
`pegbt.core.diagnostics.InputError`, printed as `file:line:col: message` lines with exit code 2.
`args.registry` is the SkillRegistry of the run (None: `SkillRegistry.default()`).
`pegbt.core.arguments` holds the option types the built-in commands use. An `add` runs every
time `pegbt` starts, `--help` included: it imports nothing heavy (torch, mujoco), leaving that to
its handler. A plug-in that fails to load is a warning, never the end of the CLI.

    [project.entry-points."pegbt.commands"]
    train = "pegbt.trees.learning.contact_state.command:add"     # `pegbt train contact-state`
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import itertools
import json
import os
import signal
import sys
import warnings
from collections.abc import Callable, Sequence
from dataclasses import replace
from importlib.metadata import entry_points
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn

from pegbt.core.arguments import (
    add_cell_params,
    assignments,
    fps,
    frame_size,
    grid_index,
    number,
    positive_int,
    rate,
    seed,
    speed,
)
from pegbt.core.diagnostics import Diagnostic, InputError
from pegbt.core.fields import parse_assignment
from pegbt.core.files import check_outputs, write_atomically
from pegbt.trees.cli import groot_options
from pegbt.trees.cli.completion import SHELLS, complete_if_asked, shellcode
from pegbt.trees.results.images import image_out

if TYPE_CHECKING:
    from pegbt.core.fields import Schema
    from pegbt.skills.registry import SkillRegistry

EXIT_OK, EXIT_BELOW_REQUIRED, EXIT_BAD_INPUT = 0, 1, 2
COMMANDS_GROUP = "pegbt.commands"
BACKENDS = ("local", "ray")  # pegbt.trees.runs.batch.open_backend; named here so that --help imports nothing
REPORT_PAGES = (".html", ".md")  # `pegbt report RESULTS --out` a batch report; any other extension plots a trace
JOINT_TRIES = 64  # combinations tried for a swept value the cell refuses alone (see _check_grid)


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # one line and exit 2, like every other bad input
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


# -- commands ---------------------------------------------------------------------------------


def _check_each(files: Sequence[str], check: Callable[[str], str]) -> int:
    """Check every file, print `ok FILE (what)` for the good ones, then raise all problems."""
    problems: list[Diagnostic] = []
    for file in files:
        try:
            what = check(file)
        except InputError as exc:
            problems.extend(exc.diagnostics)
            continue
        print(f"ok  {file}  ({what})")
    if problems:
        raise InputError(problems)
    return EXIT_OK


def _check_cell_file(ref: str, overrides: dict[str, Any] | None = None) -> Any:
    from pegbt.sim.cellfile import load_cell_config  # the schema only: no mujoco

    return load_cell_config(ref, overrides)


def cmd_validate(args: argparse.Namespace) -> int:
    """Each tree, and its leaves' needs against the capabilities of `--cell`, else of the tree's
    own `cell:` when it names one, known from the cell file alone (no mujoco)."""
    from pegbt.trees.engine.loader import load_tree
    from pegbt.trees.runs.cell_choice import cell_capabilities, check_capabilities

    params = assignments(args.param, "--param")
    cells: dict[str, tuple[str, frozenset[str]]] = {}

    def check(file: str) -> str:
        tree = load_tree(file, params, registry=args.registry, include_path=args.include_path or ())
        for warning in tree.warnings:  # worth a look, never a reason to refuse the tree
            print(warning, file=sys.stderr)
        ref = args.cell or tree.cell
        if ref is None:
            return f"{tree.node_count} nodes"
        if ref not in cells:
            cells[ref] = cell_capabilities(ref)
        name, capabilities = cells[ref]
        check_capabilities(tree, name, capabilities)
        return f"{tree.node_count} nodes, cell {name}"

    return _check_each(args.trees, check)


def cmd_cell_validate(args: argparse.Namespace) -> int:
    overrides = assignments(args.cell_param, "--cell-param")
    return _check_each(args.cells, lambda ref: _check_cell_file(ref, overrides).name)


def cmd_cell_params(args: argparse.Namespace) -> int:
    """Every cell parameter path with its default, or one cell's values (no mujoco)."""
    from pegbt.trees.cli.cell_params import cell_parameters

    print(cell_parameters(args.cell, assignments(args.cell_param, "--cell-param")))
    return EXIT_OK


def cmd_cell_show(args: argparse.Namespace) -> int:
    from pegbt.sim.describe import describe_cell

    print(describe_cell(args.cell, assignments(args.cell_param, "--cell-param")))
    return EXIT_OK


MAX_PIXELS = 8192  # a render this wide already takes ~200 MB; beyond it the GL context fails


def _pixels(text: str) -> int:
    """An image side in pixels, 1 to MAX_PIXELS: `--width 100000` is a message, not a crash."""
    value = positive_int(text)
    if value > MAX_PIXELS:
        raise argparse.ArgumentTypeError(f"at most {MAX_PIXELS} pixels, got {value}")
    return value


def _camera_distance(text: str) -> float:
    """A camera distance in m, above 1 cm and at most 20 m."""
    value = number(text, "a distance in m")
    if not 0.01 <= value <= 20.0:
        raise argparse.ArgumentTypeError(f"a camera distance from 0.01 to 20 m, got {value:g}")
    return value


RERUN_SCHEMES = ("rerun", "rerun+http", "rerun+https")  # what rerun-sdk's GrpcSink connects to


def _rerun_url(text: str) -> str:
    """A Rerun viewer's URL: `--rerun-connect bad` is a message, not rerun-sdk's traceback."""
    from urllib.parse import urlsplit

    try:
        parts = urlsplit(text)
        parts.port  # noqa: B018 - raises for a port that is no number
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"{text!r}: {exc}") from None
    if parts.scheme not in RERUN_SCHEMES or not parts.hostname:
        schemes = ", ".join(f"{scheme}://" for scheme in RERUN_SCHEMES)
        raise argparse.ArgumentTypeError(f"{text!r}: a viewer's URL starts {schemes} and names its host")
    return text


def cmd_cell_render(args: argparse.Namespace) -> int:
    os.environ.setdefault("MUJOCO_GL", "egl")  # headless: no display on a cell computer or in CI
    from pegbt.sim import load_cell
    from pegbt.sim.render import render_cell

    path = image_out({"--out": args.out}, [])
    cell = load_cell(args.cell, assignments(args.cell_param, "--cell-param"))
    out = render_cell(cell, path, args.width, args.height, args.seed, args.distance)
    print(f"wrote {out}")
    return EXIT_OK


def cmd_report(args: argparse.Namespace) -> int:
    """A batch report (`--out` .html or .md) of a results file, or the plot of one traced
    episode; a results file given for a plot is told where its report goes."""
    from pegbt.trees.results.batch_report import is_results_file, write_report
    from pegbt.trees.results.trace_plot import plot_trace

    if args.rerun or args.rerun_connect:
        return _report_rerun(args)
    if args.out is None:
        raise InputError([Diagnostic("pegbt report", 0, 0, "--out FILE, or --rerun OUT.rrd")])
    if Path(args.out).suffix.lower() in REPORT_PAGES:
        check_outputs({"--out": args.out}, [args.trace, *([args.with_trace] if args.with_trace else [])])
        out = write_report(args.trace, args.out, trace=args.with_trace)
        print(f"wrote {out}")
        return EXIT_OK
    if is_results_file(args.trace):  # an episode's plot or .btlog comes from a trace
        message = f"a results file: its report is --out FILE{' or FILE'.join(REPORT_PAGES)}"
        raise InputError([Diagnostic(args.trace, 0, 0, message)])
    if Path(args.out).suffix == ".btlog":  # Groot2's log viewer replays the episode
        from pegbt.trees.interop.btlog import convert_trace

        check_outputs({"--out": args.out}, [args.trace])
        print(f"wrote {convert_trace(args.trace, args.out, args.seed, args.registry, args.point)}")
        return EXIT_OK
    path = image_out({"--out": args.out}, [args.trace])
    out = plot_trace(args.trace, path, seed=args.seed, stages=args.stages, point=args.point)
    print(f"wrote {out}")
    return EXIT_OK


def cmd_render(args: argparse.Namespace) -> int:
    """A video of one traced episode, re-run and filmed offscreen (trees/watching/video.py)."""
    os.environ.setdefault("MUJOCO_GL", "egl")  # headless, as `pegbt cell render`
    from pegbt.trees.watching.video import VideoOptions, render_trace

    width, height = args.size
    options = VideoOptions(args.camera, width, height, args.speed, args.fps)
    path, frames, difference = render_trace(args.trace, args.out, args.seed, options, args.point)
    if difference:
        print(difference, file=sys.stderr)
    print(f"wrote {path} ({frames} frames)")
    return EXIT_OK


def _report_rerun(args: argparse.Namespace) -> int:
    """`pegbt report TRACE --rerun OUT.rrd`: a Rerun recording of every episode of the trace."""
    from pegbt.trees.results.batch_report import is_results_file
    from pegbt.trees.watching.rerun_log import rerun_from_trace

    if args.out is not None:
        raise InputError([Diagnostic("--out", 0, 0, "with --rerun the recording is the output: one or the other")])
    check_outputs({"--rerun": args.rerun}, [args.trace])
    if is_results_file(args.trace):
        message = "a results file: a recording is made from the run's --trace (recorded with --rerun for the 3D view)"
        raise InputError([Diagnostic(args.trace, 0, 0, message)])
    count = rerun_from_trace(args.trace, args.rerun, args.rerun_connect, args.seed)
    print(f"wrote {count} episode{'s' * (count != 1)} to {args.rerun or args.rerun_connect}")
    return EXIT_OK


def cmd_show(args: argparse.Namespace) -> int:
    from pegbt.trees.cli.show import render_dot, render_paths, render_text
    from pegbt.trees.engine.loader import load_tree

    params = assignments(args.param, "--param")
    tree = load_tree(args.tree, params, registry=args.registry, include_path=args.include_path or ())
    check_outputs({"--dot": args.dot}, tree.sources)
    print(render_paths(tree) if args.paths else render_text(tree))
    if args.dot:
        write_atomically(args.dot, render_dot(tree))
    return EXIT_OK


def cmd_export(args: argparse.Namespace) -> int:
    """The tree as BehaviorTree.CPP 4 XML in -o, and the Groot2 project (.btproj) beside it."""
    from pegbt.skills.registry import SkillRegistry
    from pegbt.trees.engine.loader import load_tree
    from pegbt.trees.interop.btcpp_export import write_btcpp

    registry = args.registry if args.registry is not None else SkillRegistry.default()
    params = assignments(args.param, "--param")
    tree = load_tree(args.tree, params, registry=registry, include_path=args.include_path or ())
    out = Path(args.out)
    check_outputs({"-o": args.out, "the .btproj beside it": str(out.with_suffix(".btproj"))}, tree.sources)
    for path in write_btcpp(tree, out, registry.items()):
        print(f"wrote {path}")
    return EXIT_OK


def cmd_skills(args: argparse.Namespace) -> int:
    """Every leaf of the registry, or the leaves named in full (trees/cli/skill_info.py)."""
    from pegbt.skills.registry import SkillRegistry
    from pegbt.trees.cli.console import console
    from pegbt.trees.cli.skill_info import chosen, details, listing

    registry = args.registry if args.registry is not None else SkillRegistry.default()
    out = console()
    if not args.names:
        out.print(listing(registry), markup=False, highlight=False)
    for name, cls in chosen(registry, args.names):
        out.print(details(name, cls), markup=False, highlight=False)
    return EXIT_OK


def cmd_completion(args: argparse.Namespace) -> int:
    """The shell's completion script (trees/cli/completion.py), or how to get argcomplete."""
    try:
        print(shellcode(args.shell), end="")
    except ImportError:
        print("pegbt completion: needs argcomplete: pip install 'pegbt[completion]'", file=sys.stderr)
        return EXIT_BAD_INPUT
    return EXIT_OK


def cmd_schema(args: argparse.Namespace) -> int:
    from pegbt.trees.engine.schema import tree_schema
    from pegbt.trees.results.results_schema import results_schema

    check_outputs({"--out": args.out}, [])
    schema = results_schema() if args.results else tree_schema(args.registry)
    text = json.dumps(schema, indent=2) + "\n"
    if args.out:
        write_atomically(args.out, text)
    else:
        sys.stdout.write(text)
    return EXIT_OK


class _Stop:
    """SIGINT, SIGTERM and SIGHUP as Ctrl-C: while the batch runs each raises KeyboardInterrupt
    (the finished episodes are kept); afterwards it is only remembered, so that writing the
    results is never cut short. `code` is the exit code: 128 + the signal's number."""

    def __init__(self) -> None:
        self.signum: int | None = None
        self.raising = True
        self._before: dict[int, Any] = {}

    def _handle(self, signum: int, _frame: Any) -> None:
        self.signum = self.signum or signum
        if self.raising:
            raise KeyboardInterrupt

    def __enter__(self) -> _Stop:
        from pegbt.trees.runs.batch import STOP_SIGNALS

        for signum in STOP_SIGNALS:
            self._before[signum] = signal.signal(signum, self._handle)
        return self

    def __exit__(self, *_exc: object) -> None:
        for signum, handler in self._before.items():
            signal.signal(signum, handler)

    @property
    def code(self) -> int:
        return 128 + (self.signum or signal.SIGINT)


def _recorded_run(args: argparse.Namespace) -> tuple[Any, dict[str, Any], list[Any]]:
    """The request, configuration and finished episodes of `--resume OUT` / `--replay OUT`.
    Options given beside them that define the batch must agree with the file."""
    from pegbt.trees.results.results_file import load_results, request_of

    source = args.resume or args.replay
    config, previous = load_results(source)
    request = request_of(config, trace=bool(args.trace))
    given = {
        "TREE": (args.tree and str(Path(args.tree).resolve()), config["tree"]["path"]),
        "--cell": (args.cell, config["request"].get("cell")),
        "--param": (args.param and assignments(args.param, "--param"), config["request"].get("params")),
        "--cell-param": (
            args.cell_param and assignments(args.cell_param, "--cell-param"),
            config["request"].get("cell_params"),
        ),
        "--episodes": (args.episodes, config["episodes"]),
        "--seed": (args.seed, config["seed"]),
        "--grid": (getattr(args, "grid", None) and _grid(args.grid), config.get("grid")),
    }
    mismatched = [name for name, (mine, theirs) in given.items() if mine is not None and mine != theirs]
    if args.resume and args.json not in (None, args.resume):
        mismatched.append("--json (a resumed batch writes its own results file)")
    if mismatched:
        message = f"the configuration of the results differs in {', '.join(mismatched)}"
        raise InputError([Diagnostic(source, 0, 0, message)])
    return request, config, previous if args.resume else []


def _grid(texts: Sequence[str] | None) -> dict[str, list[Any]]:
    """`--grid PATH=[v1, v2]` options as `{path: [values]}`, in the order given; the values are
    read as YAML, as `--cell-param` reads one."""
    grid: dict[str, list[Any]] = {}
    for text in texts or ():
        path, values = parse_assignment(text, "--grid")
        where = f"--grid {text}"
        if not isinstance(values, list) or not values:
            raise InputError([Diagnostic(where, 0, 0, "expected PATH=[value, ...], a YAML list of values")])
        if path in grid:
            raise InputError([Diagnostic(where, 0, 0, f"'{path}' is swept by an earlier --grid")])
        grid[path] = values
    return grid


def _check_grid(grid: dict[str, list[Any]], cell_ref: str | None, cell_params: dict[str, Any]) -> None:
    """Refuse, before anything runs, a swept path that is no cell parameter (with a
    did-you-mean), one also given as --cell-param, and every value the cell refuses (a
    value out of range, a chamfer past the peg's radius), the cell's messages naming --grid."""
    from pegbt.core.diagnostics import did_you_mean
    from pegbt.core.fields import flatten
    from pegbt.trees.runs.cell_choice import cell_capabilities

    schema: Schema
    if cell_ref is None or cell_ref == "clock":
        from pegbt.trees.engine.clock import CLOCK_FIELDS as schema
    else:
        from pegbt.sim.cellfile import SCHEMA as schema  # the schema only: no mujoco
    paths = [path for path, _ in flatten(schema)]
    problems = []
    for path in grid:
        if path not in paths:
            hint = did_you_mean(path, paths) or "; `pegbt cell params` lists them"
            problems.append(Diagnostic(f"--grid {path}", 0, 0, f"no cell parameter '{path}'{hint}"))
        elif path in cell_params:
            problems.append(Diagnostic(f"--grid {path}", 0, 0, "also given as --cell-param: one or the other"))
    if problems:
        raise InputError(problems)
    # Each value alone, against the base parameters: a sum of checks, not a product, so that the
    # first episode of a large sweep starts at once. A value refused alone may fit beside other
    # swept values (a larger peg with a larger hole): it is refused only if none of the first
    # JOINT_TRIES combinations that hold it fits either. A combination the cell refuses only as
    # a whole (a chamfer past the peg's radius) fails its own episodes with the cell's reason.
    from pegbt.trees.runs.grid import Grid

    def refusal(point: dict[str, Any]) -> InputError | None:
        try:
            cell_capabilities(cell_ref, cell_params | point)
        except InputError as exc:
            return exc
        return None

    for path, values in grid.items():
        others = Grid({p: v for p, v in grid.items() if p != path})
        for value in values:
            alone = refusal({path: value})
            if alone is None:
                continue
            if any(refusal({**other, path: value}) is None for other in itertools.islice(others, JOINT_TRIES)):
                continue
            named = {f"--cell-param {path}": f"--grid {path}={value}"}
            raise InputError(
                [Diagnostic(named.get(d.path, d.path), d.line, d.col, d.message) for d in alone.diagnostics]
            )


def _open_recording(args: argparse.Namespace, tree_name: str, cell_ref: str | None) -> Any:
    """The Rerun recording of `--rerun` / `--rerun-connect` (pegbt.trees.watching.rerun_log)."""
    from pegbt.trees.watching.rerun_log import RerunLog

    return RerunLog(f"{tree_name} on {cell_ref or 'clock'}", args.rerun, args.rerun_connect)


def _end_recording(log: Any, kind: type[BaseException] | None) -> bool:
    """Close the recording once the results are written (abandon it after an error: RerunLog's
    policy). A recording that fails is one warning line: it never decides whether the results
    are kept, nor hides the error that ended the run."""
    try:
        log.__exit__(kind, None, None)
    except InputError as exc:
        for diagnostic in exc.diagnostics:
            print(f"warning: the recording: {diagnostic}", file=sys.stderr)
    return False  # an exception that ended the run goes on


def cmd_run(args: argparse.Namespace) -> int:
    """`pegbt run` and `pegbt sweep` (a run over a grid of cell parameters): one batch, on
    either backend, streamed into one results file."""
    from pegbt.trees.cli.console import EpisodeBar, episode_progress
    from pegbt.trees.cli.console import console as output
    from pegbt.trees.engine.sources import cell_file
    from pegbt.trees.results.results_file import ResultsWriter, TraceWriter, partial_path, results_path, run_config
    from pegbt.trees.results.summary import summary
    from pegbt.trees.runs.batch import EpisodeSink, RunRequest, plan_run, run_plan
    from pegbt.trees.runs.grid import Grid
    from pegbt.trees.watching.live import live_view

    if args.resume and args.replay:
        raise InputError([Diagnostic(args.resume, 0, 0, "--resume and --replay: one or the other")])
    if args.resume:  # OUT.partial.jsonl names the batch as OUT does
        args.resume = str(results_path(args.resume))
    if args.address and args.backend != "ray":
        raise InputError([Diagnostic("--address", 0, 0, "only with --backend ray")])
    if args.address and args.workers:
        raise InputError([Diagnostic("--workers", 0, 0, "with --address the cluster's CPUs run the episodes")])
    if args.resume or args.replay:
        request, recorded, previous = _recorded_run(args)
        first, count, grid = recorded["seed"], recorded["episodes"], recorded.get("grid") or {}
    elif args.tree is None:
        raise InputError([Diagnostic(f"pegbt {args.command}", 0, 0, "a TREE, or --resume OUT or --replay OUT")])
    else:
        request = RunRequest(
            tree_file=args.tree,
            params=assignments(args.param, "--param"),
            cell=args.cell,
            cell_params=assignments(args.cell_param, "--cell-param"),
            trace=bool(args.trace),
            include_path=tuple(args.include_path or ()),
        )
        previous, first, count = [], args.seed if args.seed is not None else 0, args.episodes or 1
        grid = _grid(getattr(args, "grid", None))
        if args.command == "sweep" and not grid:
            raise InputError([Diagnostic("--grid", 0, 0, "a sweep needs at least one --grid PATH=[values]")])
    recording = bool(args.rerun or args.rerun_connect)
    request = dataclasses.replace(request, scene=recording)  # the trace records what the recording draws
    points = Grid(grid) if grid else None  # lazy: never a list of every combination
    if points is not None:
        points.refuse_beyond()
    json_out = args.resume or args.json
    groot_options.check(args, count * max(1, len(points or ())) - len(previous))
    outputs = {
        "--json": json_out,
        "--trace": args.trace,
        "--btlog": getattr(args, "btlog", None),
        "--rerun": args.rerun,
        "--json's partial file": json_out and str(partial_path(json_out)),
    }
    read_first: list[str] = [request.tree_file, *([args.replay] if args.replay else [])]
    check_outputs(outputs, read_first)  # before any work
    if json_out and not args.resume and partial_path(json_out).exists():  # never overwrite finished episodes
        # (one another run holds is refused by check_outputs above)
        message = f"holds the episodes of a batch that broke off: `pegbt run --resume {json_out}`, or remove it"
        raise InputError([Diagnostic(str(partial_path(json_out)), 0, 0, message)])
    plan = plan_run(request, range(first, first + count), args.registry, points=points, previous=previous)
    cell_ref, tree = plan.cell_ref, plan.tree
    if grid:
        _check_grid(grid, cell_ref, request.cell_params)
    cell_path = cell_file(cell_ref)
    inputs: list[str | Path] = [
        *tree.sources,  # the tree and every file it includes
        *([cell_path] if cell_path else []),
        *read_first,
    ]
    check_outputs(outputs, inputs)  # again, now that the includes and the cell file are known
    backend = {"name": args.backend, **({"address": args.address} if args.address else {})}
    # Ray without --workers: every core of a local instance, or whatever the cluster at --address has
    workers = args.workers or (1 if args.backend == "local" else None if args.address else os.cpu_count())
    config = run_config(
        request,
        cell_ref,
        first,
        count,
        workers,
        sys.argv,
        grid=grid,
        backend=backend,
        trace=args.trace,
        sources=tree.sources,
    )
    plan = replace(plan, config=config)
    console = output(stderr=True)
    live = live_view(args.live, args.live_speed, console)  # None off a terminal: nothing extra printed
    with (
        _Stop() as stop,
        groot_options.observers(args, tree, args.registry) as watching,
        contextlib.ExitStack() as after_results,  # left first: the recording ends after the results are written
    ):
        # the recording and the trace first: a partial file made before either fails would stay
        recording_log = _open_recording(args, tree.name, cell_ref) if recording else None
        if recording_log is not None:
            after_results.push(lambda kind, *_: _end_recording(recording_log, kind))
        trace = TraceWriter(args.trace, request, plan.cell_name, grid) if args.trace else None
        try:
            writer = ResultsWriter(json_out, config, previous, resuming=bool(args.resume)) if json_out else None
        except InputError:
            if trace is not None:
                trace.close()
            raise
        with episode_progress(console, disable=args.quiet) as progress:
            total = count * max(1, len(points or ()))
            # the recording reads an episode's trace records before the trace writer drops them
            recorder = recording_log.sink(points, drop=trace is None) if recording_log is not None else None
            sinks: list[EpisodeSink] = [EpisodeBar(progress, total, previous)]
            sinks += [sink for sink in (writer, recorder, trace) if sink is not None]
            try:
                batch = run_plan(
                    plan,
                    workers,
                    sinks,
                    args.registry,
                    backend=args.backend,
                    address=args.address,
                    observers=watching,
                    watch_first=[live] if live else [],
                )
            finally:
                stop.raising = False  # a second signal now waits for the results to be written
                if live is not None:
                    live.close()
                if trace is not None:
                    trace.close()
        if writer is not None:
            writer.finish(batch)
        output().print(summary(batch))
    if batch.interrupted:
        console.print(f"interrupted: kept the {len(batch.episodes)} finished episodes")
        return stop.code
    if getattr(args, "require", None) is not None and batch.success_rate < args.require:
        console.print(f"success rate {batch.success_rate:.1%} is below the required {args.require:.1%}")
        return EXIT_BELOW_REQUIRED
    return EXIT_OK


# -- parser -----------------------------------------------------------------------------------


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="pegbt", description="Behaviour trees for peg-in-hole assembly, in YAML, on a MuJoCo cell.")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    def params(sub: argparse.ArgumentParser) -> None:
        sub.add_argument("--param", action="append", metavar="NAME=VALUE", help="override a tree param")
        sub.add_argument(
            "--include-path",
            action="append",
            metavar="DIR",
            help="a further folder `include:` may read from (besides the tree's own and pegbt:)",
        )

    validate = commands.add_parser("validate", help="check tree files; every problem as file:line:col")
    validate.add_argument("trees", nargs="+", metavar="TREE")
    validate.add_argument(
        "--cell",
        help="also check the leaves' needs against this cell's capabilities ('clock', a cell name or file); "
        "default: each tree's own cell",
    )
    params(validate)
    validate.set_defaults(func=cmd_validate)

    show = commands.add_parser("show", help="print a tree with each node's parameters")
    show.add_argument("tree", metavar="TREE")
    show.add_argument("--dot", metavar="FILE", help="also write Graphviz dot")
    show.add_argument(
        "--paths", action="store_true", help="print every node's path instead, as results and test globs name them"
    )
    params(show)
    show.set_defaults(func=cmd_show)

    export = commands.add_parser("export", help="write the tree as BehaviorTree.CPP 4 XML and a Groot2 project")
    export.add_argument("tree", metavar="TREE")
    export.add_argument("--format", choices=("btcpp",), default="btcpp", help="the format (default btcpp)")
    export.add_argument(
        "-o", "--out", required=True, metavar="OUT.xml", help="the XML; OUT.btproj is written beside it"
    )
    params(export)
    export.set_defaults(func=cmd_export)

    skills = commands.add_parser("skills", help="list every registered skill and condition, or show those named")
    skills.add_argument("names", nargs="*", metavar="NAME", help="a skill or condition to show in full")
    skills.set_defaults(func=cmd_skills)

    schema = commands.add_parser("schema", help="write the JSON Schema of tree files (or of results files)")
    schema.add_argument("--out", metavar="FILE", help="write here instead of stdout")
    schema.add_argument("--results", action="store_true", help="the schema of `pegbt run --json` results files")
    schema.set_defaults(func=cmd_schema)

    cell = commands.add_parser("cell", help="look at cells: validate, show, render")
    cell_commands = cell.add_subparsers(dest="cell_command", required=True, parser_class=_Parser)

    cell_validate = cell_commands.add_parser("validate", help="check cell files; every problem as file:line:col")
    cell_validate.add_argument("cells", nargs="+", metavar="CELL")
    add_cell_params(cell_validate)
    cell_validate.set_defaults(func=cmd_cell_validate)
    cell_params = cell_commands.add_parser(
        "params", help="every cell parameter path, for --cell-param; with CELL, that cell's values"
    )
    cell_params.add_argument("cell", metavar="CELL", nargs="?", help="'clock', a cell name (round_hole) or file")
    add_cell_params(cell_params)
    cell_params.set_defaults(func=cmd_cell_params)
    cell_show = cell_commands.add_parser("show", help="fixture, dimensions, clearance, embodiment, sensors, ranges")
    cell_show.add_argument("cell", metavar="CELL", help="a cell name (round_hole) or file")
    add_cell_params(cell_show)
    cell_show.set_defaults(func=cmd_cell_show)
    cell_render = cell_commands.add_parser("render", help="render the cell offscreen to a PNG")
    cell_render.add_argument("cell", metavar="CELL")
    cell_render.add_argument("--out", required=True, metavar="FILE.png")
    cell_render.add_argument("--width", type=_pixels, default=640, help=f"pixels, at most {MAX_PIXELS}")
    cell_render.add_argument("--height", type=_pixels, default=480, help=f"pixels, at most {MAX_PIXELS}")
    cell_render.add_argument("--seed", type=seed, default=0, help="the episode whose start is shown")
    cell_render.add_argument(
        "--distance",
        type=_camera_distance,
        metavar="M",
        help="camera distance from the hole in m (default: 3 plates; 2 shows an arm)",
    )
    add_cell_params(cell_render)
    cell_render.set_defaults(func=cmd_cell_render)

    def point_option(sub: argparse.ArgumentParser) -> None:
        sub.add_argument(
            "--point", type=grid_index, metavar="K", help="a sweep's trace: the combination, its place in the grid"
        )

    def rerun_options(sub: argparse.ArgumentParser) -> None:
        sub.add_argument(
            "--rerun", metavar="OUT.rrd", help="write the episodes as a Rerun recording (pegbt[rerun]; see docs/guide)"
        )
        sub.add_argument(
            "--rerun-connect",
            type=_rerun_url,
            metavar="URL",
            help="stream the recording live to a Rerun viewer (rerun+http://HOST:PORT/proxy; `rerun` listens on 9876)",
        )

    def batch(sub: argparse.ArgumentParser) -> None:
        """The options of a batch, `pegbt run`'s and `pegbt sweep`'s."""
        sub.add_argument("tree", metavar="TREE", nargs="?", help="the tree (optional with --resume/--replay)")
        sub.add_argument("--cell", help="'clock', a cell name (round_hole) or a cell file; default: the tree's cell")
        sub.add_argument("--episodes", type=positive_int, metavar="N", help="how many episodes (default 1)")
        sub.add_argument("--seed", type=seed, metavar="S", help="episode i uses seed S+i (default 0)")
        params(sub)
        add_cell_params(sub)
        sub.add_argument("--json", metavar="OUT", help="write the episode results as JSON")
        sub.add_argument(
            "--trace",
            metavar="OUT",
            help="write status changes and sensor samples as JSON Lines (OUT.gz: compressed); with --rerun also "
            "what rebuilds the recording (`pegbt report OUT --rerun`)",
        )
        rerun_options(sub)
        sub.add_argument(
            "--workers",
            type=positive_int,
            metavar="K",
            help="run episodes in K processes (Ray: a local instance's CPUs)",
        )
        sub.add_argument("--backend", choices=BACKENDS, default="local", help="local processes (default) or Ray tasks")
        sub.add_argument("--address", metavar="auto|HOST:PORT", help="the Ray cluster to run on (--backend ray)")
        sub.add_argument("--quiet", action="store_true", help="no progress bar")
        sub.add_argument(
            "--live", action="store_true", help="show the tree ticking in the terminal (the first episode)"
        )
        sub.add_argument(
            "--live-speed", type=speed, default=1.0, metavar="X", help="--live at X times real time (default 1; inf)"
        )
        sub.add_argument("--resume", metavar="OUT", help="continue the batch of this --json results file")
        sub.add_argument("--replay", metavar="OUT", help="run the batch of this --json results file again")
        sub.set_defaults(func=cmd_run)

    run = commands.add_parser("run", help="tick a tree on a cell for some episodes")
    batch(run)
    run.add_argument("--require", type=rate, metavar="RATE", help="exit 1 below this success rate")
    groot_options.add_options(run)

    sweep = commands.add_parser("sweep", help="run a tree for every combination of a grid of cell parameters")
    batch(sweep)
    sweep.add_argument(
        "--grid",
        action="append",
        metavar="PATH=[V, ...]",
        help="a cell parameter path (as --cell-param) and the values it takes, a YAML list; repeat for a grid",
    )

    report = commands.add_parser(
        "report", help="plot a trace (an image), or report a batch's results file (.html or .md)"
    )
    report.add_argument("trace", metavar="TRACE|RESULTS", help="a --trace file, or a --json results file")
    report.add_argument(
        "--out",
        metavar="FILE",
        help=(
            "an image of one traced episode (its extension gives the format), the episode as OUT.btlog"
            " for Groot2, or a batch's report.html / report.md"
        ),
    )
    report.add_argument(
        "--seed", type=seed, help="which episode of the trace (default: the first; with --rerun, every one)"
    )
    report.add_argument("--stages", default=None, metavar="GLOB", help="nodes to shade (default: the root's children)")
    report.add_argument(
        "--with-trace", metavar="TRACE", help="a batch report's trace, for its episode plots (default: the run's own)"
    )
    point_option(report)
    rerun_options(report)
    report.set_defaults(func=cmd_report)

    completion = commands.add_parser(
        "completion", help="print the script that makes bash or zsh complete pegbt (eval it in your shell's rc file)"
    )
    completion.add_argument("shell", choices=SHELLS)
    completion.set_defaults(func=cmd_completion)
    render = commands.add_parser("render", help="a video (.mp4 or .gif) of a traced episode, re-run offscreen")
    render.add_argument("trace", metavar="TRACE", help="a --trace file of `pegbt run`")
    render.add_argument("-o", "--out", required=True, metavar="OUT.mp4|OUT.gif")
    render.add_argument("--seed", type=seed, help="which episode of the trace (default: the first)")
    point_option(render)
    render.add_argument(
        "--camera", default="overview", help="'overview' (as `pegbt cell render`) or a camera of the cell by name"
    )
    render.add_argument(
        "--speed", type=speed, default=1.0, metavar="X", help="sim seconds per video second (default 1)"
    )
    render.add_argument(
        "--size", type=frame_size, default=(320, 240), metavar="WxH", help="frame size (default 320x240)"
    )
    render.add_argument("--fps", type=fps, help="frames per second of video (default 25 for .mp4, 10 for .gif)")
    render.set_defaults(func=cmd_render)
    _add_plugin_commands(commands)
    return parser


def _add_plugin_commands(commands: Any) -> None:
    """The commands of the `pegbt.commands` entry points (see the module docstring)."""
    for entry in entry_points(group=COMMANDS_GROUP):
        try:
            entry.load()(commands)
        except Exception as exc:  # noqa: BLE001 - a broken plug-in must not take the CLI down
            warnings.warn(f"pegbt: cannot add the commands of {entry.name} ({entry.value}): {exc}", stacklevel=2)


def main(argv: Sequence[str] | None = None, registry: SkillRegistry | None = None) -> int:
    """Run `pegbt` with `argv`; `registry` replaces `SkillRegistry.default()` for every command
    that loads trees (tests pass one holding their own leaves)."""
    if hasattr(signal, "SIGPIPE"):  # `pegbt ... | head` ends quietly, as Unix tools do
        signal.signal(signal.SIGPIPE, signal.SIG_DFL)
    parser = build_parser()
    complete_if_asked(parser)  # a shell asking for completions: answered, and the process exits
    args = parser.parse_args(argv)
    args.registry = registry
    try:
        return args.func(args)
    except InputError as exc:
        for diagnostic in exc.diagnostics:
            print(diagnostic, file=sys.stderr)
        return EXIT_BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())
