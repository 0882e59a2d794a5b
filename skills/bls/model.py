"""A broad learning system (Chen and Liu 2017; 002 sec. 3.2-3.3) for regression.

- eq. 3: n groups of mapped features Z_i = phi(X W_ei + b_ei) and m groups of enhancement nodes
  H_j = xi(Z^n W_hj + b_hj), the W_hj orthogonal (so the enhancement inputs are uncorrelated);
  every weight and bias random, drawn once from the seed;
- eq. 4: Y = [Z^n | H^m] W;
- eq. 5-6: W the ridge solution (lambda I + A^T A)^-1 A^T Y of A = [Z^n | H^m] (eq. 7: the
  pseudo-inverse as lambda -> 0);
- eq. 8-10: data-incremental learning: new rows X_a, Y_a update W without refitting from scratch.

Eq. 10 is the pseudo-inverse form of the row update (lambda -> 0). It is done here in the same
update's ridge form: the inverse P = (lambda I + A^T A)^-1 is kept and updated by the Woodbury
identity when rows A_x arrive, and W += P' A_x^T (Y_a - A_x W). That is exactly the eq. 6 fit on
all rows seen, for the lambda the model was made with, at the cost of the new rows only.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pegbt.core.files import write_with

FORMAT = 1


@dataclass(frozen=True)
class BLSShape:
    """The network's breadth: `groups` mapped-feature groups of `features` nodes each, and
    `enhancement` enhancement nodes (one orthogonal group), with the ridge `regularisation`
    lambda of eq. 6."""

    groups: int = 10
    features: int = 10
    enhancement: int = 200
    regularisation: float = 0.1  # measured on the dev poses: 1e-3 let learnt samples swing the fit


class BroadLearningSystem:
    """Inputs normalised by eq. 2 with the mean and std of the first training set; outputs as
    given. `fit` solves eq. 6; `add_samples` is eq. 8-10's increment."""

    def __init__(self, inputs: int, outputs: int, shape: BLSShape = BLSShape(), seed: int = 0) -> None:
        self.shape, self.inputs, self.outputs = shape, inputs, outputs
        rng = np.random.default_rng(seed)
        self.feature_weights = rng.uniform(-1.0, 1.0, (shape.groups, inputs, shape.features))
        self.feature_biases = rng.uniform(-1.0, 1.0, (shape.groups, shape.features))
        mapped = shape.groups * shape.features
        raw = rng.uniform(-1.0, 1.0, (mapped, shape.enhancement))
        # orthonormal columns (or rows, when wider than tall): eq. 3's orthogonal W_h
        q, _ = np.linalg.qr(raw if mapped >= shape.enhancement else raw.T)
        self.enhancement_weights = q if mapped >= shape.enhancement else q.T
        self.enhancement_biases = rng.uniform(-1.0, 1.0, shape.enhancement)
        self.mean = np.zeros(inputs)
        self.std = np.ones(inputs)
        self.weights = np.zeros((mapped + shape.enhancement, outputs))
        self.inverse: np.ndarray | None = None  # P = (lambda I + A^T A)^-1
        self.seen = np.zeros((0, inputs))  # every input row learnt: P follows from them (save, load)

    def normalise(self, x: np.ndarray) -> np.ndarray:
        """002 eq. 2: F_norm = (F - F_mean) / F_std."""
        return (np.atleast_2d(x) - self.mean) / self.std

    def nodes(self, x: np.ndarray) -> np.ndarray:
        """A = [Z^n | H^m] of raw inputs (eq. 3-4); phi and xi are tanh."""
        x = self.normalise(x)
        z = np.tanh(np.einsum("ni,gif->ngf", x, self.feature_weights) + self.feature_biases).reshape(len(x), -1)
        h = np.tanh(z @ self.enhancement_weights + self.enhancement_biases)
        return np.hstack([z, h])

    def fit(self, x: np.ndarray, y: np.ndarray) -> None:
        """Train from scratch (eq. 6); the normalisation of eq. 2 is taken from `x`."""
        x, y = np.atleast_2d(x), np.atleast_2d(y)
        self.mean = x.mean(axis=0)
        self.std = np.where(x.std(axis=0) > 1e-12, x.std(axis=0), 1.0)
        a = self.nodes(x)
        self.inverse = np.linalg.inv(self.shape.regularisation * np.eye(a.shape[1]) + a.T @ a)
        self.weights = self.inverse @ a.T @ y
        self.seen = x.copy()

    def add_samples(self, x: np.ndarray, y: np.ndarray) -> None:
        """eq. 8-10: learn rows (X_a, Y_a) on top of what is learnt, without refitting: the
        result equals `fit` on every row seen so far (the normalisation stays the first fit's)."""
        if self.inverse is None:
            raise RuntimeError("add_samples before fit: the broad learning system has no data yet")
        ax, y = self.nodes(x), np.atleast_2d(y)
        p = self.inverse
        gain = p @ ax.T @ np.linalg.inv(np.eye(len(ax)) + ax @ p @ ax.T)  # Woodbury
        self.inverse = p - gain @ ax @ p
        self.weights = self.weights + self.inverse @ ax.T @ (y - ax @ self.weights)
        self.seen = np.vstack([self.seen, np.atleast_2d(x)])

    @property
    def samples(self) -> int:
        """Rows learnt so far, the first fit's and every increment's."""
        return len(self.seen)

    def predict(self, x: np.ndarray) -> np.ndarray:
        """Y = A W (eq. 4), one row per input row."""
        return self.nodes(x) @ self.weights

    # --- save and load --------------------------------------------------------------------

    def save(self, path: str | Path) -> Path:
        """Write the model, learnt increments included, to an .npz file: the random weights, the
        output weights and the inputs seen (P is rebuilt from them on loading, exactly)."""
        if self.inverse is None:
            raise RuntimeError("an untrained broad learning system has nothing to save")
        s = self.shape

        def savez(temporary: Path) -> None:  # through a temporary file: a failed write keeps the old model
            with open(temporary, "wb") as handle:
                np.savez(
                    handle,
                    format=FORMAT,
                    shape=np.array([s.groups, s.features, s.enhancement]),
                    regularisation=s.regularisation,
                    sizes=np.array([self.inputs, self.outputs]),
                    feature_weights=self.feature_weights,
                    feature_biases=self.feature_biases,
                    enhancement_weights=self.enhancement_weights,
                    enhancement_biases=self.enhancement_biases,
                    mean=self.mean,
                    std=self.std,
                    weights=self.weights,
                    seen=self.seen,
                )

        return write_with(path, savez)

    @classmethod
    def load(cls, path: str | Path) -> BroadLearningSystem:
        """A model written by `save`; raises ValueError naming the file if it is not one."""
        try:
            with np.load(path, allow_pickle=False) as data:
                if int(data["format"]) != FORMAT:
                    raise ValueError(f"{path}: broad learning system format {int(data['format'])}, expected {FORMAT}")
                groups, features, enhancement = (int(v) for v in data["shape"])
                inputs, outputs = (int(v) for v in data["sizes"])
                model = cls(inputs, outputs, BLSShape(groups, features, enhancement, float(data["regularisation"])))
                for name in (
                    "feature_weights",
                    "feature_biases",
                    "enhancement_weights",
                    "enhancement_biases",
                    "mean",
                    "std",
                    "weights",
                    "seen",
                ):
                    setattr(model, name, np.array(data[name]))
        except (OSError, KeyError, ValueError) as exc:
            raise ValueError(f"{path}: not a broad learning system file ({exc})") from exc
        a = model.nodes(model.seen)
        model.inverse = np.linalg.inv(model.shape.regularisation * np.eye(a.shape[1]) + a.T @ a)
        return model
