"""Batches and their backends: which cell a run uses, seeds and sweep grids, local worker processes and
Ray."""
