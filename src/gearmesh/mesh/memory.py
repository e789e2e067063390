"""The memory budget of a command and the estimate of one mesh analysis, made before any work.

A command estimates the peak resident memory of its run from a linear model in the sizes that the
memory grows with (the ``*_features`` functions: here for ``gearmesh mesh``; those of the studies
are in :mod:`gearmesh.studies.memory`), with coefficients in bytes per unit fitted to the peak
resident memory of measured ``gearmesh`` processes so that the model lies at or above every
measurement and as close to them as a linear model allows (``python -m gearmesh.verify.memory
--fit``; the method, the runs and the figures: ``docs/limits.md``). The estimate is the model
times :data:`MARGIN`. A run estimated above the budget (:func:`memory_budget`: 2 GiB or half the
physical memory, whichever is smaller, or ``--memory-budget-GiB``) is refused before any work
(:func:`check_budget`).
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping

from ..errors import InputError
from ..geometry import GearPair
from ..schema.limits import DEFAULT_MEMORY_BUDGET

__all__ = [
    "MARGIN",
    "MESH_COEFFICIENTS",
    "check_budget",
    "check_format",
    "design_springs",
    "estimate",
    "memory_budget",
    "mesh_features",
]

MARGIN = 1.15  # the estimate is the fitted model times this (for machines and cases not measured)

# bytes per unit of each feature of mesh_features: fitted by `python -m gearmesh.verify.memory --fit
# mesh` (2 cores, 24 GiB, Linux, Python 3.11, numpy 2) and rounded up; the runs are in docs/limits.md
MESH_COEFFICIENTS: dict[str, float] = {
    "base": 40_800_000,
    "plot": 41_300_000,
    "result_cells": 111,
    "result_positions": 248,
    "csv_positions": 1308,
    "json_positions": 2675,
    "plot_positions": 0,
}


def memory_budget(given: float | None = None) -> int:
    """The budget [bytes]: ``given`` (bytes, from ``--memory-budget-GiB``), else
    :data:`~gearmesh.schema.limits.DEFAULT_MEMORY_BUDGET` (2 GiB) or half the physical memory,
    whichever is smaller."""
    if given is not None:
        return int(given)
    try:
        physical = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):  # pragma: no cover - platforms without sysconf
        return DEFAULT_MEMORY_BUDGET
    return int(min(DEFAULT_MEMORY_BUDGET, physical // 2)) if physical > 0 else DEFAULT_MEMORY_BUDGET


def design_springs(
    pair: GearPair, span_positions: int, n_periods: int, n_face_slices: int
) -> tuple[int, int]:
    """The springs of one design on a stiffness model: at its positions (positions over the span x
    tooth-pair slots, as the contact grid counts them, x face slices) and, at most, at the path-end
    events of its corner-contact check (periods x slices events of slots + 1 pairs x slices
    springs, at the approach and at the recess)."""
    slots = math.floor(pair.total_contact_ratio) + 1
    return span_positions * slots * n_face_slices, 2 * n_periods * n_face_slices * (slots + 1) * n_face_slices


def check_format(output: str) -> None:
    """Refuse an output format that the memory models do not know."""
    if output not in ("csv", "json", "table"):
        raise InputError(f"output format {output!r} is not one of csv, json, table")


def mesh_features(
    pair: GearPair,
    n_positions: int,
    n_periods: int,
    n_face_slices: int,
    output: str,
    *,
    cracked: bool = False,
    plot: bool = False,
) -> dict[str, float]:
    """The sizes of a ``gearmesh mesh`` run (``output``: csv, json, table): one mesh result of
    ``n_positions`` x ``n_periods`` positions (with ``cracked``, the healthy one beside it) held
    whole, its springs (positions x slots x face slices), its output text, and a figure."""
    check_format(output)
    results = 2 if cracked else 1
    positions = n_positions * n_periods
    cells, _ = design_springs(pair, positions, n_periods, n_face_slices)
    return {
        "base": 1.0,
        "plot": float(plot),
        "result_cells": float(results * cells),
        "result_positions": float(results * positions),
        "csv_positions": float(positions if output == "csv" else 0),
        "json_positions": float(positions if output == "json" else 0),
        "plot_positions": float(results * positions if plot else 0),
    }


def estimate(features: Mapping[str, float], coefficients: Mapping[str, float]) -> int:
    """Peak resident memory [bytes] of a run with ``features``: the model times :data:`MARGIN`."""
    return math.ceil(MARGIN * sum(coefficients[k] * v for k, v in features.items()))


def check_budget(what: str, needed: int, advice: str, budget: int | None = None) -> None:
    """Refuse, in one line, a run whose estimate ``needed`` [bytes] exceeds ``budget`` (default
    :func:`memory_budget`)."""
    limit = memory_budget() if budget is None else budget
    if needed > limit:
        raise InputError(
            f"{what} needs about {needed / 2**30:.3g} GiB of memory (estimated); the budget is "
            f"{limit / 2**30:.3g} GiB: {advice}, or raise --memory-budget-GiB"
        )
