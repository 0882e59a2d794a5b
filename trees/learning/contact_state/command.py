"""`pegbt train contact-state`: generate windows on a cell, train 004's 1DCNN-GRU contact-state
classifier (Table 1), write the model (an .npz, pegbt.skills.contact_state.classifier) and its
metrics; or, with `--convert`, write a torch model file of an earlier pegbt as that .npz.

A paper's own command, so it reaches the CLI as a plug-in, not as code in `pegbt.trees.cli.main`:
pyproject.toml names `add` under the entry point group `pegbt.commands` (the protocol is in the
`pegbt.trees.cli.main` docstring). `add` imports only argparse helpers, since it runs on every start
of `pegbt`, `--help` included; torch, rich and the cell load in the handler. Like a benchmark,
the handler is an application: it opens a MuJoCo cell (`pegbt.sim`) for the data generator, which
no leaf may do.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from pegbt.core.arguments import add_cell_params, assignments, positive_int
from pegbt.core.diagnostics import Diagnostic, InputError

PROTOCOL_CHOICES: dict[str, tuple[str, ...]] = {"tree": ("tree",), "fig3": ("fig3",), "both": ("tree", "fig3")}
"""`--protocol`: the data protocols of `pegbt.trees.learning.contact_state.data` each choice trains on."""


def add(subparsers: Any) -> None:
    """Add `train` with its model `contact-state` to the `pegbt` subparsers."""
    train = subparsers.add_parser("train", help="train a learned model on data a cell generates")
    models = train.add_subparsers(dest="model", required=True, metavar="MODEL")
    contact = models.add_parser("contact-state", help="the 1DCNN-GRU contact-state classifier (004)")
    contact.add_argument("--out", default="skills/models/contact_state_1dcnn_gru.npz", metavar="FILE.npz")
    contact.add_argument(
        "--convert",
        metavar="OLD.pt",
        help="write this torch model of an earlier pegbt to --out as .npz (the export training uses); no training",
    )
    contact.add_argument("--seed", type=int, default=0, metavar="S", help="fixes data, initialisation, order")
    contact.add_argument("--cell", default="inclined_lock", help="the cell that generates the data")
    contact.add_argument(
        "--protocol",
        choices=list(PROTOCOL_CHOICES),
        default="both",
        help="training data: as the tree drives the cell, as 004 Fig. 3 collects, or both (the shipped model)",
    )
    contact.add_argument(
        "--episodes", type=positive_int, default=400, metavar="N", help="training episodes as the tree drives the cell"
    )
    contact.add_argument(
        "--fig3-episodes", type=positive_int, default=720, metavar="N", help="training episodes as 004 Fig. 3 collects"
    )
    contact.add_argument(
        "--test-episodes", type=positive_int, default=120, metavar="N", help="held-out episodes per protocol"
    )
    contact.add_argument("--epochs", type=positive_int, default=30, metavar="N")
    contact.add_argument(
        "--inputs",
        choices=["ft", "ft_twist"],
        default="ft",
        help="the window's channels: F/T (004 Table 1, the shipped model) or F/T and tcp twist (issue 14)",
    )
    add_cell_params(contact)
    contact.set_defaults(func=train_contact_state_command)


def train_contact_state_command(args: argparse.Namespace) -> int:
    """Generate windows on the cell, train the 004 contact-state classifier, write it and its
    metrics; or convert `--convert`."""
    if Path(args.out).suffix != ".npz":  # the model's own kind, and .json is its training record's
        raise InputError([Diagnostic(args.out, 0, 0, "--out: a model file ends in .npz")])
    from pegbt.core.files import check_outputs
    from pegbt.trees.engine.sources import cell_file

    outputs = {"--out": args.out, "the training record beside --out": str(Path(args.out).with_suffix(".json"))}
    if args.convert is not None:
        check_outputs({"--out": args.out}, [args.convert])
        return _convert(args.convert, Path(args.out))
    check_outputs(outputs, [f for f in (cell_file(args.cell),) if f is not None])  # before any episode
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from pegbt.sim import load_cell
    from pegbt.trees.learning.contact_state.train import TrainSettings, total_episodes, train_contact_state

    settings = TrainSettings(
        seed=args.seed,
        protocols=PROTOCOL_CHOICES[args.protocol],
        train_episodes=args.episodes,
        fig3_episodes=args.fig3_episodes,
        test_episodes=args.test_episodes,
        epochs=args.epochs,
        inputs=args.inputs,
    )
    cell = load_cell(args.cell, assignments(args.cell_param, "--cell-param"))
    columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn())
    with Progress(*columns, console=Console(stderr=True), transient=True) as bar:
        tasks = {
            "episode": bar.add_task("data from the cell", total=total_episodes(settings)),
            "epoch": bar.add_task("training epochs", total=settings.epochs),
        }
        metrics = train_contact_state(cell, Path(args.out), settings, lambda what: bar.advance(tasks[what]))
    held = ", ".join(
        f"{protocol} {m['accuracy'] * 100:.2f} % of {m['windows']}" for protocol, m in metrics["held_out"].items()
    )
    print(
        f"wrote {args.out}: {metrics['train_windows']} training windows; held-out accuracy {held} windows; "
        f"{metrics['generate_s']} s generating, {metrics['train_s']} s training"
    )
    return 0


def _convert(source: str, out: Path) -> int:
    """`--convert`: the torch model at `source` written to `out` by the export training uses; a
    file that is not one is a bad input naming it."""
    import pickle

    from pegbt.skills.archive import ArchiveError
    from pegbt.trees.learning.contact_state.train import read_torch_model, save

    try:
        net, mean, std, inputs = read_torch_model(Path(source))
    except (OSError, EOFError, KeyError, RuntimeError, ValueError, pickle.UnpicklingError) as exc:
        problem = f"not a torch contact-state model of pegbt ({type(exc).__name__}: {exc})"
        raise InputError([Diagnostic(source, 0, 0, problem)]) from None
    try:
        save(net, mean, std, out, inputs)
    except ArchiveError as exc:  # arrays the model file would refuse (not finite, say)
        raise InputError([Diagnostic(source, 0, 0, exc.problem)]) from None
    except OSError as exc:
        raise InputError([Diagnostic(str(out), 0, 0, f"cannot write: {exc.strerror or exc}")]) from None
    print(f"wrote {out} from {source}")
    return 0
