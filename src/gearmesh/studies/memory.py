"""The memory a large command needs, estimated before any work, and the budget it must fit in.

A sweep streams its designs a chunk at a time (:func:`~gearmesh.studies.sweep.sweep_chunks`) and
writes its output as the chunks arrive, so its peak resident memory is mostly a constant: the
interpreter with numpy and gearmesh, and the temporaries of one block of designs solved together
(every spring of them: at their positions and at the path-end events of the corner check). What
grows with the number of designs is what a run has to keep: the figure's columns (``--plot``), the
values of a ``list`` sweep (held by its :class:`~gearmesh.studies.sweep.SweepSpec`) and one
stiffness model per distinct crack. The Rp map, the Harris map and a comparison hold their whole
result (and its text): they grow with their designs, loads and positions.

Each estimate is a linear model in such sizes (the ``*_features`` functions), with coefficients
in bytes per unit (``*_COEFFICIENTS``) fitted to the peak resident memory (``VmHWM``) of measured
``gearmesh`` processes so that the model lies at or above every measurement and as close to them
as a linear model allows (``python -m gearmesh.verify.memory --fit``; the method, the runs and the
figures: ``docs/limits.md``); the estimate is the model times :data:`MARGIN`. A command refuses,
before any work, a run whose estimate exceeds the budget (:func:`memory_budget`: 2 GiB or half
the physical memory, whichever is smaller, or ``--memory-budget-GiB``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

from ..mesh.memory import MARGIN, check_budget, check_format, design_springs, estimate, memory_budget
from . import batch

if TYPE_CHECKING:
    from ..geometry import GearPair
    from .compare import Design
    from .sweep import SweepPlan

__all__ = [
    "COMPARE_COEFFICIENTS",
    "HARRIS_COEFFICIENTS",
    "MARGIN",
    "RP_MAP_COEFFICIENTS",
    "SWEEP_COEFFICIENTS",
    "check_budget",
    "compare_features",
    "design_springs",
    "estimate",
    "harris_features",
    "memory_budget",
    "rp_map_features",
    "sweep_features",
    "sweep_memory",
]

# bytes per unit of each feature: fitted by `python -m gearmesh.verify.memory --fit` (2 cores, 24 GiB,
# Linux, Python 3.11, numpy 2) and rounded up; the runs and their figures are in docs/limits.md
SWEEP_COEFFICIENTS: dict[str, float] = {
    "base": 41_300_000,
    "plot": 45_800_000,
    "block_cells": 65.2,
    "block_events": 0,
    "repeat_springs": 13.3,
    "cracked": 55_000_000,
    "model_cells": 29.4,
    "chunk_designs": 576,
    "designs": 0.16,
    "plot_designs": 195,
    "plot_inputs": 0,
    "list_values": 61.6,
    "curve_positions": 41.6,
}
RP_MAP_COEFFICIENTS: dict[str, float] = {
    "base": 40_700_000,
    "plot": 42_600_000,
    "block_cells": 70.9,
    "block_events": 0,
    "repeat_springs": 9.12,
    "designs": 133,
    "designs_csv": 38.8,
    "designs_json": 0,
    "plot_designs": 0,
}
HARRIS_COEFFICIENTS: dict[str, float] = {
    "base": 42_400_000,
    "plot": 84_200_000,
    "result_cells": 17.1,
    "result_positions": 130,
    "json_positions": 222,
    "csv_positions": 106,
}
COMPARE_COEFFICIENTS: dict[str, float] = {
    "base": 41_500_000,
    "plot": 75_300_000,
    "result_cells": 44.8,
    "result_positions": 96.2,
    "json_positions": 230,
    "plot_positions": 0,
}


def _blocks(cells: int, events: int, group: int) -> dict[str, float]:
    """The springs of one block of the evaluator (at most ``group`` designs, and as many as its
    :data:`~gearmesh.studies.batch.MEMORY_BUDGET` allows) and, where a group takes several blocks,
    those held over from the previous one while the next is solved."""
    block = min(group, max(1, batch.MEMORY_BUDGET // ((cells + events) * 8 * 10)))
    return {
        "block_cells": float(block * cells),
        "block_events": float(block * events),
        "repeat_springs": float(block * (cells + events) if block < group else 0),
    }


def sweep_features(
    plan: SweepPlan, output: str, *, plot: bool = False, curves: bool = False
) -> dict[str, float]:
    """The sizes that the memory of a ``gearmesh sweep`` run grows with (``output``: csv, json, table).

    A block of the evaluator holds at most the designs of one chunk that share a crack (in a grid
    every crack has as many); ``cracked`` is 1 where the stiffness models are cracked (their
    build takes its own temporaries), ``model_cells`` counts the springs of every model kept (one
    per distinct crack); ``curve_positions`` the positions of one chunk's per-position curves.
    """
    from .sweep import SWEEP_CHUNK

    check_format(output)
    n = plan.n_designs
    cells, events = design_springs(plan.pair, plan.span_positions, plan.n_periods, plan.n_face_slices)
    chunk = min(n, SWEEP_CHUNK)
    geometries = plan.source.geometries()
    group = min(chunk, math.ceil(n / geometries)) if plan.source.mode == "grid" else chunk
    k = len(plan.inputs)
    return {
        "base": 1.0,
        "plot": float(plot),
        **_blocks(cells, events, group),
        "cracked": float(plan.crack_swept or bool(plan.base_cracks)),
        "model_cells": float(geometries * cells),
        "chunk_designs": float(chunk),
        "designs": float(n),
        "plot_designs": float(n if plot else 0),
        "plot_inputs": float(n * k if plot else 0),
        "list_values": float(n * k if plan.source.mode == "list" else 0),
        "curve_positions": float(chunk * plan.span_positions if curves else 0),
    }


def rp_map_features(
    pair: GearPair,
    n_positions: int,
    n_designs: int,
    output: str,
    *,
    n_face_slices: int = 1,
    plot: bool = False,
) -> dict[str, float]:
    """The sizes of a ``gearmesh map --rp`` run: ``n_designs`` (Cn x Ln) evaluated as one table on
    one stiffness model of ``n_positions`` positions, the map and its output text held whole."""
    check_format(output)
    cells, events = design_springs(pair, n_positions, 1, n_face_slices)
    return {
        "base": 1.0,
        "plot": float(plot),
        **_blocks(cells, events, n_designs),
        "designs": float(n_designs),
        "designs_csv": float(n_designs if output == "csv" else 0),
        "designs_json": float(n_designs if output == "json" else 0),
        "plot_designs": float(n_designs if plot else 0),
    }


def harris_features(
    pair: GearPair, n_positions: int, n_torques: int, output: str, *, n_face_slices: int = 1, plot: int = 0
) -> dict[str, float]:
    """The sizes of a ``gearmesh map --harris`` run: one mesh result of ``n_positions`` positions per
    load, all held, and their output text; ``plot`` is the number of maps drawn (0, 1, or 2 with the
    unmodified pair beside the relief)."""
    check_format(output)
    cells, _ = design_springs(pair, n_positions, 1, n_face_slices)
    results = n_torques * max(1, plot)
    return {
        "base": 1.0,
        "plot": float(plot > 0),
        "result_cells": float(results * cells),
        "result_positions": float(results * n_positions),
        "json_positions": float(n_torques * n_positions if output == "json" else 0),
        "csv_positions": float(n_torques * n_positions if output == "csv" else 0),
    }


def compare_features(designs: Sequence[Design], output: str, *, plot: bool = False) -> dict[str, float]:
    """The sizes of a ``gearmesh compare`` run: every design's mesh result (positions over its span,
    and springs: slots x face slices at each) held at once, with its curves in the JSON."""
    from ..deviations import span_for, span_periods
    from ..mesh import face_slices

    check_format(output)
    positions = cells = 0
    for d in designs:
        n_periods = span_periods(d.pair, span_for(d.span, d.cracks, d.deviations, warn_short=False))
        lead = d.deviations is not None and d.deviations.has_lead
        slices = face_slices(d.pair, d.n_face_slices, lead=lead)
        positions += d.n_positions * n_periods
        cells += design_springs(d.pair, d.n_positions * n_periods, n_periods, slices)[0]
    return {
        "base": 1.0,
        "plot": float(plot),
        "result_cells": float(cells),
        "result_positions": float(positions),
        "json_positions": float(positions if output == "json" else 0),
        "plot_positions": float(positions if plot else 0),
    }


def sweep_memory(plan: SweepPlan, output: str, *, plot: bool = False, curves: bool = False) -> int:
    """Estimated peak resident memory [bytes] of ``gearmesh sweep`` with ``plan``, writing ``output``."""
    return estimate(sweep_features(plan, output, plot=plot, curves=curves), SWEEP_COEFFICIENTS)
