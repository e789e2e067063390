"""Studies over many designs: sweeps, the paper's maps, optimum curves, tip-relief optimisation.

Modules::

    batch       ReliefEvaluator: many (torque, relief, error scale) designs on one stiffness model
    sweep       SweepSpec, design grids and the sweep over relief, load, crack and error scale (whole or in chunks)
    maps        the Rp map (Fig. 5), the Harris map (Fig. 6), optimum curves (Fig. 7)
    optimize    OptimizeSpec and the relief optimiser
    compare     several designs side by side: a summary table and their mesh results
"""

from .batch import OUTPUT_COLUMNS, DesignTable, ReliefEvaluator, evaluator
from .compare import SUMMARY_COLUMNS, Comparison, Design, compare
from .maps import HarrisMap, RpMap, harris_map, optimum_curves, rp_map
from .optimize import OptimisationResult, OptimizeSpec, optimise_relief
from .sweep import (
    PARAMETERS,
    SweepPlan,
    SweepSpec,
    design_grid,
    join_tables,
    plan_sweep,
    split_paper_relief,
    sweep,
    sweep_chunks,
)

__all__ = [
    "OUTPUT_COLUMNS",
    "PARAMETERS",
    "SUMMARY_COLUMNS",
    "Comparison",
    "Design",
    "DesignTable",
    "HarrisMap",
    "OptimisationResult",
    "OptimizeSpec",
    "ReliefEvaluator",
    "RpMap",
    "SweepPlan",
    "SweepSpec",
    "compare",
    "design_grid",
    "evaluator",
    "harris_map",
    "join_tables",
    "optimise_relief",
    "optimum_curves",
    "plan_sweep",
    "rp_map",
    "split_paper_relief",
    "sweep",
    "sweep_chunks",
]
