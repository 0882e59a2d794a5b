"""One RGB-D camera frame, the value the `camera` capability hands a skill (docs/design.md,
"Capability protocols"). It lives in core because both sides use it: `pegbt.sim` makes frames,
skills read them, and neither imports the other (as `Verdict`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pegbt.core.pose import Pose


@dataclass(frozen=True)
class RGBDFrame:
    """One camera frame: colour (h, w, 3) uint8, metric depth (h, w) in m (0 where nothing is
    seen), the 3x3 pinhole intrinsics, and the camera's pose in `world` (+z along the view)."""

    rgb: np.ndarray
    depth: np.ndarray
    intrinsics: np.ndarray
    pose: Pose
    time: float
