"""Contact-state models side by side on the same held-out windows the present tree generates
(seeds 1,000,000 on, never used in training), under both data protocols: to compare a model
retrained after the tree changed with the one it would replace (issue 14).

    python -m benchmarks.contact_state_held_out --models A.npz,B.npz [--test-episodes 120] [--out FILE]

A model is a path or a file in skills/models/. Writes benchmarks/results/contact_state_held_out.json."""

from __future__ import annotations

import argparse
import os
import time

from benchmarks._common import write_result
from pegbt.skills.contact_state.labels import N_CLASSES
from pegbt.trees.learning.contact_state.data import PROTOCOLS, GeneratorSettings, generate
from pegbt.trees.learning.contact_state.train import HELD_OUT_SEEDS, held_out_seeds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--models", required=True, help="comma-separated model files")
    parser.add_argument("--test-episodes", type=int, default=120, help="held-out episodes per protocol")
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    from pegbt.sim import load_cell
    from pegbt.skills.contact_state.classifier import load, resolve

    models = {name: load(name) for name in args.models.split(",")}
    widest = max(models.values(), key=lambda m: m.channels).inputs
    cell = load_cell("inclined_lock")
    started = time.perf_counter()
    held_out = {
        p: generate(cell, held_out_seeds(args.test_episodes), GeneratorSettings(protocol=p, inputs=widest))
        for p in PROTOCOLS
    }
    generation_s = round(time.perf_counter() - started, 1)
    scores: dict[str, dict[str, dict[str, float]]] = {}
    for name, model in models.items():
        scores[str(resolve(name))] = {}
        for protocol, (x, y) in held_out.items():
            predicted = model.predict_batch(x)
            near = ((predicted - y) % N_CLASSES <= 1) | ((y - predicted) % N_CLASSES <= 1)
            scores[str(resolve(name))][protocol] = {
                "accuracy": float((predicted == y).mean()),
                "within_one_class": float(near.mean()),
                "windows": len(y),
            }
        print(name, scores[str(resolve(name))], flush=True)
    path = write_result(
        "contact_state_held_out",
        {
            "held_out_seeds": [HELD_OUT_SEEDS, HELD_OUT_SEEDS + args.test_episodes - 1],
            "generation_s": generation_s,
            "load_average_at_end": list(os.getloadavg()),
            "models": scores,
        },
        args.out,
    )
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
