"""Pipelines that make the learned models leaves use: they run trees on cells to generate
training data (so they sit above the runner, in the composition layer), train, and write the
artefacts the leaves load (docs/design.md, "Skills and the registry")."""
