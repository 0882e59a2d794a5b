"""Conditions over simulation time that leaves share."""

from __future__ import annotations


class HeldFor:
    """How long a condition has held without a break: C2's steady contact force (004), the
    settled force of 003's approach, a persistent wrench error, a contact lost for a while."""

    def __init__(self) -> None:
        self.since: float | None = None

    def update(self, holds: bool, now: float) -> float:
        """Note whether the condition holds at `now`; how long it has held (0 when it does not)."""
        if not holds:
            self.since = None
            return 0.0
        if self.since is None:
            self.since = now
        return now - self.since

    def reset(self) -> None:
        self.since = None
