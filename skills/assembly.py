"""The assembly leaves this project ships; importing this module registers them."""

from skills import conditions, insert, motion, perturbation, search

__all__ = ["conditions", "insert", "motion", "perturbation", "search"]
