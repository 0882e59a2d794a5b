"""The assembly leaves this project ships; importing this module registers them."""

from skills import conditions, exceptions, insert, motion, perturbation, search

__all__ = ["conditions", "exceptions", "insert", "motion", "perturbation", "search"]
