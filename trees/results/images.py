"""Image outputs (a plot, a render) checked before the work that makes them: a place
`check_outputs` refuses, or an extension matplotlib cannot write, found before any episode,
iteration or render rather than at the end."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

from pegbt.core.diagnostics import Diagnostic, InputError
from pegbt.core.files import check_outputs


def image_out(
    images: Mapping[str, str], inputs: Sequence[str | Path], others: Mapping[str, str | None] | None = None
) -> Path:
    """The first image path of `images` (option -> path), refused as above; the command's
    `others` outputs are checked with them (no two on one file)."""
    from matplotlib.backend_bases import FigureCanvasBase

    check_outputs({**(others or {}), **images}, inputs)
    kinds = FigureCanvasBase.get_supported_filetypes()
    for option, path in images.items():
        extension = Path(path).suffix.lower().lstrip(".")
        if extension not in kinds:
            known = ", ".join("." + k for k in sorted(kinds))
            raise InputError([Diagnostic(path, 0, 0, f"{option}: cannot write a '.{extension}' image; one of {known}")])
    return Path(next(iter(images.values())))
