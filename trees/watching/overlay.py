"""What a video frame of `pegbt render` shows over the rendered cell: sim time and the running
node's path along the top, and along the bottom the wrist force and the insertion depth as small
plots that grow as the episode goes (their axes fixed from the whole trace, so that they do not
jump). Drawn with Pillow (matplotlib's own dependency) straight onto the pixels: about a
millisecond a frame, where a matplotlib figure per frame would take tens."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from pegbt.trees.watching.watch import Watch

FORCE, DEPTH = (102, 204, 255), (255, 128, 230)  # cyan, magenta: as the terminal's live view
SHADE = 0.45  # the plots' background: the picture behind them darkened to this


@dataclass(frozen=True)
class Axes:
    """The plots' ranges: time 0 to `duration` s, force 0 to `force` N, depth in m."""

    duration: float
    force: float
    depth: tuple[float, float]


@cache
def _font(size: int) -> ImageFont.FreeTypeFont | ImageFont.ImageFont:
    return ImageFont.load_default(size=size)


def _fit(path: str, width: int, font: ImageFont.FreeTypeFont | ImageFont.ImageFont) -> str:
    """`path` with its leading parts cut (`.../align/S3_Align`) until it fits `width` pixels."""
    parts = path.strip("/").split("/")
    for start in range(len(parts)):
        text = ("…/" if start else "/") + "/".join(parts[start:])
        if font.getlength(text) <= width:
            return text
    return parts[-1]


def _plot(
    draw: ImageDraw.ImageDraw,
    box: tuple[int, int, int, int],
    times: np.ndarray,
    values: np.ndarray,
    span: tuple[float, float],
    duration: float,
    colour: tuple[int, int, int],
    label: str,
    font: ImageFont.FreeTypeFont | ImageFont.ImageFont,
) -> None:
    left, top, right, bottom = box
    low, high = span
    keep = np.isfinite(values)
    if keep.sum() >= 2:
        x = left + np.clip(times[keep] / duration, 0.0, 1.0) * (right - left)
        y = bottom - np.clip((values[keep] - low) / (high - low), 0.0, 1.0) * (bottom - top)
        draw.line(list(zip(x.tolist(), y.tolist(), strict=True)), fill=colour, width=1)
    draw.text((left + 2, top + 1), label, font=font, fill=colour)


def overlay(pixels: np.ndarray, watch: Watch, axes: Axes) -> np.ndarray:
    """`pixels` (h, w, 3 uint8) with the episode's state now drawn over it, as a new array."""
    height, width = pixels.shape[:2]
    size = max(8, height // 22)
    font = _font(size)
    plot_height = max(3 * size, height // 5)
    top = height - plot_height - 2
    shaded = pixels.copy()
    shaded[top:, :] = (shaded[top:, :] * SHADE).astype(np.uint8)
    shaded[: 2 * size + 6, :] = (shaded[: 2 * size + 6, :] * SHADE).astype(np.uint8)
    image = Image.fromarray(shaded)
    draw = ImageDraw.Draw(image)
    running = watch.running_path()
    draw.text((3, 2), f"t = {watch.time:6.3f} s", font=font, fill="white")
    status = watch.outcome.split(":", 1)[0] if watch.outcome else ""
    if status:
        colour = (120, 230, 120) if status == "SUCCESS" else (255, 110, 110)
        draw.text((width - 3, 2), status, font=font, fill=colour, anchor="ra")
    draw.text((3, size + 4), _fit(running, width - 6, font) if running else "", font=font, fill=(255, 220, 90))

    history = np.array(watch.history, dtype=float).reshape(-1, 3)
    half = width // 2
    force = history[-1, 1] if len(history) else math.nan
    depth = history[-1, 2] if len(history) else math.nan
    boxes = ((3, top + 2, half - 3, height - 3), (half + 3, top + 2, width - 3, height - 3))
    force_label = f"|F| {force:5.1f} N" if math.isfinite(force) else "|F| -"
    depth_label = f"depth {depth * 1e3:5.1f} mm" if math.isfinite(depth) else "depth -"
    _plot(draw, boxes[0], history[:, 0], history[:, 1], (0.0, axes.force), axes.duration, FORCE, force_label, font)
    _plot(draw, boxes[1], history[:, 0], history[:, 2], axes.depth, axes.duration, DEPTH, depth_label, font)
    return np.asarray(image)


def trace_axes(samples: list[dict[str, object]], duration: float) -> Axes:
    """The plots' ranges from a trace's samples of the episode: the largest force, the depth's
    range, each with a margin; sensible ranges where the trace has none."""
    forces = [float(np.linalg.norm(np.asarray(s["wrench"], dtype=float)[:3])) for s in samples if "wrench" in s]
    depths = [float(s["depth"]) for s in samples if isinstance(s.get("depth"), int | float)]  # type: ignore[arg-type]
    force = 1.1 * max(forces, default=1.0) or 1.0
    low, high = (min(depths), max(depths)) if depths else (0.0, 0.01)
    margin = 0.05 * (high - low) or 1e-3
    return Axes(max(duration, 1e-3), force, (low - margin, high + margin))
