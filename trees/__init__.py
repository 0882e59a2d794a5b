"""Composition: YAML tree files, loader and validator, runner, CLI, reports, pytest plugin."""
