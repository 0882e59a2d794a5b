"""The Hough-gradient circle fit of 002 sec. 2.2 (Illingworth and Kittler): Canny edges, Sobel
gradients, the centre where the edge pixels' gradient lines meet, then the radius as the most
frequent centre-to-edge distance; OpenCV's HOUGH_GRADIENT is that method. A detector's box is
square where the hole is round, so the centre and radius come from the fit, not the box."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pegbt.skills.vision.detect import Region
from pegbt.skills.vision.opencv import cv2


@dataclass(frozen=True)
class Circle:
    """A fitted circle in pixels (image x right, y down) and the fraction of its perimeter that
    lies on an edge pixel (the fit's support)."""

    u: float
    v: float
    radius: float
    support: float


def fit_circle(grey: np.ndarray, region: Region, canny_high: float = 80.0, votes: float = 12.0) -> Circle | None:
    """The circle of the hole inside `region` of a grey image, or None where the fit finds none.
    `canny_high` is Canny's upper threshold (the lower is half), `votes` the accumulator
    threshold at the centre."""
    cv = cv2()
    radius = float(np.sqrt(region.area / np.pi))
    margin = int(np.ceil(0.5 * radius)) + 3
    x0, y0 = max(region.x - margin, 0), max(region.y - margin, 0)
    x1 = min(region.x + region.width + margin, grey.shape[1])
    y1 = min(region.y + region.height + margin, grey.shape[0])
    crop = np.ascontiguousarray(grey[y0:y1, x0:x1])
    found = cv.HoughCircles(
        crop,
        cv.HOUGH_GRADIENT,
        dp=1,
        minDist=max(crop.shape),
        param1=canny_high,
        param2=votes,
        minRadius=max(int(0.7 * radius), 2),
        maxRadius=int(np.ceil(1.3 * radius)) + 1,
    )
    if found is None:
        return None
    u, v, r = (float(value) for value in found[0, 0, :3])
    # an edge pixel within 2 px of the circle counts as support
    edges = cv.dilate(cv.Canny(crop, canny_high / 2, canny_high), np.ones((5, 5), np.uint8)) > 0
    angles = np.linspace(0.0, 2 * np.pi, 90, endpoint=False)
    cols = np.clip(np.round(u + r * np.cos(angles)).astype(int), 0, crop.shape[1] - 1)
    rows = np.clip(np.round(v + r * np.sin(angles)).astype(int), 0, crop.shape[0] - 1)
    return Circle(u + x0, v + y0, r, float(edges[rows, cols].mean()))
