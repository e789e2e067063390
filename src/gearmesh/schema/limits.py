"""Limits of the large commands: the memory budget a run's estimate must fit in.

The estimate itself (a model fitted to measured peak memory) is in :mod:`gearmesh.studies.memory`.
"""

from __future__ import annotations

from .core import Field

__all__ = ["DEFAULT_MEMORY_BUDGET", "MEMORY_BUDGET"]

DEFAULT_MEMORY_BUDGET = 2 * 2**30  # bytes; the budget is this or half the physical memory, the smaller

MEMORY_BUDGET = Field(
    "memory_budget_GiB",
    "memory the run may take, as estimated before any work (a run estimated above it is refused)",
    unit="GiB",
    low=0.0,
    low_open=True,
    high=65536.0,
    flag="--memory-budget-GiB",
    note="default: 2 GiB or half the physical memory, whichever is smaller",
)
