"""OpenCV, imported only when an image operation first runs, so that `pegbt --help`,
`pegbt validate` and every tree without a camera leaf never load it."""

from __future__ import annotations

from types import ModuleType


def cv2() -> ModuleType:
    """The `cv2` module, or an error saying which extra provides it."""
    try:
        import cv2 as module
    except ImportError as exc:  # the extra is optional
        raise RuntimeError("hole localisation needs OpenCV: pip install 'pegbt[vision]'") from exc
    return module
