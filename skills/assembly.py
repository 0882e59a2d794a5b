"""The assembly leaves this project ships; importing this module registers them."""

from skills import conditions, exceptions, insert, lock, motion, perturbation, search

__all__ = ["conditions", "exceptions", "insert", "lock", "motion", "perturbation", "search"]
