"""Sweeps: a grid or a list of designs over the parameters of :data:`gearmesh.schema.SWEEP_PARAMETERS`.

Each parameter takes the bounds of the input it varies (the torque those of ``[load]``, a crack
depth those of ``[[crack]]``). Designs that share a crack share one stiffness model; their
reliefs, loads and error scales are evaluated as arrays (:class:`~.evaluator.ReliefEvaluator`).
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from .. import schema
from ..deviations import PairDeviations, ToothCrack, needed_span, span_periods
from ..errors import InputError
from ..geometry import GearPair
from ..mesh import face_slices
from ..schema.studies import SWEEP_DESIGNS_LIMIT, SWEEP_VALUES_LIMIT
from ..stiffness import DEFAULT_OPTIONS, Crack, StiffnessOptions
from .batch import DesignTable, ReliefEvaluator, check_curves, check_designs, evaluator

__all__ = [
    "PARAMETERS",
    "SWEEP_CHUNK",
    "SweepPlan",
    "SweepSpec",
    "design_grid",
    "join_tables",
    "plan_sweep",
    "split_paper_relief",
    "sweep",
    "sweep_chunks",
]

SWEEP_CHUNK = 16_384  # designs evaluated together by sweep_chunks (the unit a sweep is streamed in)

PARAMETERS: dict[str, str] = {
    name: f.meaning + (f" [{f.unit}]" if f.unit else " [-]") for name, f in schema.SWEEP_PARAMETERS.items()
}
_CRACK_PARAMS = ("crack_q0_mm", "crack_width_fraction", "crack_q2_mm", "crack_angle_deg")
_CRACK_DEFAULTS = {
    "crack_q0_mm": 0.0,
    "crack_width_fraction": 1.0,
    "crack_q2_mm": 0.0,
    "crack_angle_deg": 45.0,
}


def _check_name(name: str) -> None:
    if name not in PARAMETERS:
        raise InputError(f"unknown sweep parameter {name!r}{schema.closest(name, PARAMETERS)}")


@dataclass(frozen=True, kw_only=True, slots=True, eq=False)
class SweepSpec:
    """A typed ``[sweep]``: ``mode`` ('grid' or 'list') and the values of each parameter (edge units)."""

    values: Mapping[str, tuple[float, ...]]
    mode: str = "grid"

    def __post_init__(self) -> None:
        schema.SWEEP["mode"].check(self.mode, "[sweep] mode")
        if not self.values:
            raise InputError("a sweep needs at least one parameter")
        clean = {}
        for name, vals in self.values.items():
            _check_name(name)
            vals = tuple(float(v) for v in np.atleast_1d(np.asarray(vals, dtype=float)))
            if len(vals) == 0:
                raise InputError(f"sweep parameter {name} has no values")
            if len(vals) > SWEEP_VALUES_LIMIT:
                raise InputError(
                    f"sweep parameter {name} has {len(vals):,} values; the limit is {SWEEP_VALUES_LIMIT:,}"
                )
            schema.SWEEP_PARAMETERS[name].check_array(vals, f"sweep {name}")
            clean[name] = vals
        both = {"cn", "ln"} & set(clean)
        per = {k for k in clean if k.startswith(("pinion_", "gear_"))}
        if both and per:
            raise InputError(
                f"sweep parameters {sorted(both)} and {sorted(per)} both set the relief; use one kind"
            )
        if self.mode == "grid":
            total = math.prod(len(v) for v in clean.values())
            if total > SWEEP_DESIGNS_LIMIT:
                raise InputError(f"the grid has {total:,} designs; the limit is {SWEEP_DESIGNS_LIMIT:,}")
        else:
            lengths = {len(v) for v in clean.values()}
            if len(lengths) != 1:
                raise InputError(
                    "a list sweep needs equal lengths; got "
                    + ", ".join(f"{n}: {len(v)}" for n, v in clean.items())
                )
        object.__setattr__(self, "values", clean)

    @property
    def n_designs(self) -> int:
        """Number of designs."""
        lengths = [len(v) for v in self.values.values()]
        return math.prod(lengths) if self.mode == "grid" else lengths[0]

    def designs(self) -> dict[str, np.ndarray]:
        """One array per parameter, one value per design."""
        return self.chunk(0, self.n_designs)

    def chunk(self, lo: int, hi: int) -> dict[str, np.ndarray]:
        """Designs ``lo`` to ``hi - 1`` of :meth:`designs`, made without the others."""
        return _take(self.mode, {n: np.asarray(v, dtype=float) for n, v in self.values.items()}, lo, hi)


def _take(mode: str, values: Mapping[str, np.ndarray], lo: int, hi: int) -> dict[str, np.ndarray]:
    """Designs ``lo`` to ``hi - 1`` of a grid of ``values`` (its indices unravelled, the last
    parameter varying fastest) or of a list (sliced)."""
    if mode == "grid":
        index = np.unravel_index(np.arange(lo, hi), tuple(len(v) for v in values.values()))
        return {n: v[i] for (n, v), i in zip(values.items(), index, strict=True)}
    return {n: v[lo:hi] for n, v in values.items()}


def design_grid(values: Mapping[str, Sequence[float]], mode: str = "grid") -> dict[str, np.ndarray]:
    """All designs of a grid (cartesian product) or a list (values zipped, equal lengths)."""
    if mode not in ("grid", "list"):
        raise InputError(f"sweep mode = {mode!r} is not one of grid, list")
    return SweepSpec(values={k: tuple(v) for k, v in values.items()}, mode=mode).designs()


def split_paper_relief(
    pair: GearPair, deviations: PairDeviations | None
) -> tuple[tuple[float, float, float, float], PairDeviations | None]:
    """The case's tip relief as the paper's (pinion Cn, Ln, gear Cn, Ln), and the rest of its deviations.

    Studies vectorise the paper's linear radial tip relief; another tip relief is refused.
    """
    relief = [0.0, 0.0, 0.0, 0.0]
    if deviations is None:
        return (0.0, 0.0, 0.0, 0.0), None
    members: dict[str, object] = {}
    for i, m in enumerate(("pinion", "gear")):
        md = getattr(deviations, m)
        if md is not None and md.modification.tip is not None:
            tip = md.modification.tip
            if tip.shape != "linear" or tip.convention != "radial":
                raise InputError(
                    f"a study takes the case's {m} tip relief only as linear radial relief (cn/ln); "
                    f"it has shape {tip.shape!r}, convention {tip.convention!r}"
                )
            relief[2 * i] = tip.amount / (0.02 * pair.module)
            relief[2 * i + 1] = tip.length / (0.6 * pair.module)
            md = dataclasses.replace(md, modification=dataclasses.replace(md.modification, tip=None))
        members[m] = md
    return (relief[0], relief[1], relief[2], relief[3]), dataclasses.replace(deviations, **members)  # type: ignore[arg-type]


class _Source:
    """The designs of a sweep, taken a chunk at a time: a :class:`SweepSpec` (a grid is never
    materialised) or a mapping of equal-length arrays (a list)."""

    def __init__(self, designs: Mapping[str, np.ndarray] | SweepSpec) -> None:
        if isinstance(designs, SweepSpec):
            self.mode = designs.mode
            self.values = {k: np.asarray(v, dtype=float) for k, v in designs.values.items()}
            self.n = designs.n_designs
        else:
            if not designs:
                raise InputError("a sweep needs at least one parameter")
            self.mode = "list"
            self.values = {name: np.asarray(v, dtype=float) for name, v in designs.items()}
            self.n = len(next(iter(self.values.values())))
            for name, vals in self.values.items():
                _check_name(name)
                if len(vals) != self.n:
                    raise InputError("every sweep parameter needs one value per design")
        self.names = tuple(self.values)

    def take(self, lo: int, hi: int) -> dict[str, np.ndarray]:
        """Designs ``lo`` to ``hi - 1``, one array per parameter."""
        return _take(self.mode, self.values, lo, hi)

    def geometries(self) -> int:
        """Distinct cracks among the designs (stiffness models to build); 1 without a swept crack."""
        crack = [c for c in _CRACK_PARAMS if c in self.names]
        if not crack:
            return 1
        if self.mode == "grid":  # every combination of the crack parameters' values
            return math.prod(len(self.values[c]) for c in crack)
        return len(np.unique(np.stack([self.values[c] for c in crack], axis=1), axis=0))


@dataclass(frozen=True, kw_only=True, slots=True, eq=False)
class SweepPlan:
    """A sweep resolved before any design is evaluated (:func:`plan_sweep`): what every design shares,
    and the sizes that bound its memory (:mod:`gearmesh.studies.memory`)."""

    pair: GearPair
    source: _Source = dataclasses.field(repr=False)
    torque: float  # [N m] where torque_Nm is not swept
    relief: tuple[float, float, float, float]  # pinion Cn, Ln, gear Cn, Ln where not swept
    base: PairDeviations | None
    base_cracks: tuple[ToothCrack, ...]
    n_positions: int
    n_periods: int
    n_face_slices: int
    options: StiffnessOptions

    @property
    def inputs(self) -> tuple[str, ...]:
        """The swept parameters, in order."""
        return self.source.names

    @property
    def n_designs(self) -> int:
        """Number of designs."""
        return self.source.n

    @property
    def crack_swept(self) -> bool:
        """Whether a crack parameter is swept (then designs are grouped by crack)."""
        return any(c in self.source.names for c in _CRACK_PARAMS)

    @property
    def span_positions(self) -> int:
        """Positions of one design over its span (positions per period x periods)."""
        return self.n_positions * self.n_periods

    def __repr__(self) -> str:
        return f"SweepPlan({self.n_designs:,} designs of {list(self.inputs)}, {self.span_positions} positions each)"


def plan_sweep(
    pair: GearPair,
    designs: Mapping[str, np.ndarray] | SweepSpec,
    *,
    torque: float,
    n_positions: int = 200,
    options: StiffnessOptions = DEFAULT_OPTIONS,
    base: PairDeviations | None = None,
    base_cracks: Sequence[ToothCrack] = (),
    relief: tuple[float, float, float, float] | None = None,
    n_face_slices: int | None = None,
) -> SweepPlan:
    """Resolve a sweep (arguments of :func:`sweep`; ``designs`` may also be a :class:`SweepSpec`,
    whose grid is then never materialised) and check every value of every parameter against the
    bounds a mesh run applies, before any design is evaluated."""
    source = _Source(designs)
    case_relief, base = split_paper_relief(pair, base)
    relief = relief if relief is not None else case_relief
    if base is not None and base.pinion is None and base.gear is None:
        base = None
    names = source.names
    if "mesh_misalignment_um" in names and base is not None and base.mesh_misalignment != 0:
        base = dataclasses.replace(base, mesh_misalignment=0.0)  # the swept value replaces the case's
    lead = "crowning_um" in names or "mesh_misalignment_um" in names or (base is not None and base.has_lead)
    if "error_scale" in names and base is None:
        raise InputError("sweep parameter error_scale needs tooth errors in the case ([errors] tables)")
    swept_crack = (
        (ToothCrack(member="pinion", tooth=1, crack=Crack.from_edge(1.0, 1.0, 1.0, 45.0)),)
        if any(c in names for c in _CRACK_PARAMS)
        else ()
    )
    plan = SweepPlan(
        pair=pair,
        source=source,
        torque=torque,
        relief=relief,
        base=base,
        base_cracks=tuple(base_cracks),
        n_positions=n_positions,
        n_periods=span_periods(pair, needed_span((*base_cracks, *swept_crack), base)),
        n_face_slices=face_slices(pair, n_face_slices, lead=lead),
        options=options,
    )
    for name, vals in source.values.items():  # the bounds of evaluate(), on each value once
        check_designs(pair, _inputs(plan, {name: vals}, len(vals)))
    return plan


def _inputs(plan: SweepPlan, col: Mapping[str, np.ndarray], d: int) -> dict[str, np.ndarray]:
    """The evaluator's inputs of ``d`` designs with swept columns ``col``; the case's values elsewhere."""
    r = plan.relief
    params = schema.SWEEP_PARAMETERS
    return {
        "torque_Nm": col.get("torque_Nm", np.full(d, plan.torque)),
        "pinion_cn": col.get("pinion_cn", col.get("cn", np.full(d, r[0]))),
        "pinion_ln": col.get("pinion_ln", col.get("ln", np.full(d, r[1]))),
        "gear_cn": col.get("gear_cn", col.get("cn", np.full(d, r[2]))),
        "gear_ln": col.get("gear_ln", col.get("ln", np.full(d, r[3]))),
        "error_scale": col.get("error_scale", np.ones(d)),
        "crowning": col.get("crowning_um", np.zeros(d)) * params["crowning_um"].factor,
        "misalignment": col.get("mesh_misalignment_um", np.zeros(d)) * params["mesh_misalignment_um"].factor,
    }


def _evaluator(plan: SweepPlan, crack: tuple[float, ...] | None) -> ReliefEvaluator:
    """The evaluator of the designs with the swept ``crack`` (q0, width fraction, q2, angle; edge
    units), or of every design without a swept crack."""
    cracks = plan.base_cracks
    if crack is not None:
        cracks = (*cracks, ToothCrack(member="pinion", tooth=1, crack=Crack.from_edge(*crack)))
    return evaluator(
        plan.pair,
        plan.n_positions,
        plan.options,
        n_periods=plan.n_periods,
        cracks=cracks,
        base=plan.base,
        n_face_slices=plan.n_face_slices,
    )


def sweep_chunks(
    plan: SweepPlan,
    *,
    curves: bool = False,
    progress: Callable[[int, int], None] | None = None,
    chunk_size: int | None = None,
) -> Iterator[DesignTable]:
    """The designs of ``plan`` evaluated ``chunk_size`` at a time (default :data:`SWEEP_CHUNK`), in
    order: one :class:`DesignTable` per chunk, as :func:`sweep` would give for those rows.

    Only one chunk of designs is held at a time; the stiffness model of each distinct crack is
    built once and reused for every chunk. The per-position curves of the whole sweep are refused
    up front above :data:`~gearmesh.studies.batch.CURVE_LIMIT`; the stiffness model of a sweep
    without a swept crack is built here, before the first chunk is asked for.
    """
    chunk = SWEEP_CHUNK if chunk_size is None else int(chunk_size)
    if chunk < 1:
        raise InputError(f"chunk_size = {chunk_size} must be >= 1")
    if curves:
        check_curves(plan.n_designs, plan.span_positions)
    models: dict[tuple[float, ...] | None, ReliefEvaluator] = {}
    if not plan.crack_swept:
        models[None] = _evaluator(plan, None)
    else:  # every distinct crack's model now (they are all kept anyway): a crack that leaves no
        for key in _crack_keys(plan):  # load-bearing section fails before the first chunk is out
            models[key] = _evaluator(plan, key)
    return _chunks(plan, models, chunk, curves, progress)


def _crack_keys(plan: SweepPlan) -> list[tuple[float, ...]]:
    """The distinct swept cracks (q0, width fraction, q2, angle; edge units), as :func:`_evaluate`
    groups the designs by them: every combination of a grid's values, the distinct rows of a list."""
    values = plan.source.values
    if plan.source.mode == "grid":
        axes = [
            np.asarray(values[c], dtype=float) if c in values else np.array([_CRACK_DEFAULTS[c]])
            for c in _CRACK_PARAMS
        ]
        rows = np.stack([a.ravel() for a in np.meshgrid(*axes, indexing="ij")], axis=1)
    else:
        n = plan.n_designs
        rows = np.stack(
            [
                np.asarray(values[c], dtype=float) if c in values else np.full(n, _CRACK_DEFAULTS[c])
                for c in _CRACK_PARAMS
            ],
            axis=1,
        )
    return [tuple(float(v) for v in key) for key in np.unique(rows, axis=0)]


def _chunks(
    plan: SweepPlan,
    models: dict[tuple[float, ...] | None, ReliefEvaluator],
    chunk: int,
    curves: bool,
    progress: Callable[[int, int], None] | None,
) -> Iterator[DesignTable]:
    n = plan.n_designs
    for lo in range(0, n, chunk):
        hi = min(n, lo + chunk)

        def prog(k: int, _: int, lo: int = lo) -> None:
            if progress is not None:
                progress(lo + k, n)

        yield _evaluate(plan, models, plan.source.take(lo, hi), hi - lo, curves, prog)


def _evaluate(
    plan: SweepPlan,
    models: dict[tuple[float, ...] | None, ReliefEvaluator],
    col: dict[str, np.ndarray],
    d: int,
    curves: bool,
    progress: Callable[[int, int], None],
) -> DesignTable:
    """One chunk of designs: grouped by crack (one stiffness model each), evaluated as arrays."""
    x = _inputs(plan, col, d)
    groups: list[tuple[np.ndarray | slice, tuple[float, ...] | None]]
    if plan.crack_swept:
        keys = np.stack([col.get(c, np.full(d, _CRACK_DEFAULTS[c])) for c in _CRACK_PARAMS], axis=1)
        uniq, inv = np.unique(keys, axis=0, return_inverse=True)
        inv = inv.ravel()
        groups = [(np.nonzero(inv == u)[0], tuple(float(v) for v in key)) for u, key in enumerate(uniq)]
    else:
        groups = [(slice(None), None)]
    tables: list[tuple[np.ndarray | slice, DesignTable]] = []
    done = 0
    for rows, key in groups:
        if key not in models:
            models[key] = _evaluator(plan, key)

        def prog(k: int, _: int, done: int = done) -> None:
            progress(done + k, d)

        t = models[key].evaluate(
            x["torque_Nm"][rows],
            x["pinion_cn"][rows],
            x["pinion_ln"][rows],
            x["gear_cn"][rows],
            x["gear_ln"][rows],
            error_scale=x["error_scale"][rows],
            crowning=x["crowning"][rows],
            misalignment=x["misalignment"][rows],
            curves=curves,
            progress=prog,
        )
        tables.append((rows, t))
        done += t.n_designs
    first = tables[0][1]
    if len(tables) == 1:
        columns, curves_out = {**col, **first.columns}, first.curves
    else:
        columns = dict(col)
        for name, arr in first.columns.items():
            columns[name] = np.empty(d, dtype=arr.dtype)
        curves_out = {name: np.empty((d, arr.shape[1])) for name, arr in first.curves.items()}
        for rows, t in tables:
            for name, arr in t.columns.items():
                columns[name][rows] = arr
            for name, arr in t.curves.items():
                curves_out[name][rows] = arr
    return DesignTable(
        columns=columns,
        inputs=plan.inputs,
        pinion_angle=first.pinion_angle,
        curves=curves_out,
        face_width=plan.pair.face_width,
        module=plan.pair.module,
    )


def join_tables(chunks: Iterable[DesignTable], n_designs: int | None = None) -> DesignTable:
    """One table of consecutive chunks (of :func:`sweep_chunks`); ``n_designs``, when known, lets
    every column be allocated once and filled in place."""
    it = iter(chunks)
    first = next(it, None)
    if first is None:
        raise InputError("no designs to join")
    if n_designs is None:
        rest = list(it)
        n_designs = first.n_designs + sum(t.n_designs for t in rest)
        it = iter(rest)
    columns = {k: np.empty(n_designs, dtype=v.dtype) for k, v in first.columns.items()}
    curves = {k: np.empty((n_designs, v.shape[1])) for k, v in first.curves.items()}
    lo = 0
    for t in itertools.chain([first], it):
        hi = lo + t.n_designs
        for k, v in t.columns.items():
            columns[k][lo:hi] = v
        for k, v in t.curves.items():
            curves[k][lo:hi] = v
        lo = hi
    if lo != n_designs:
        raise InputError(f"the chunks hold {lo} designs, not {n_designs}")
    return dataclasses.replace(first, columns=columns, curves=curves)


def sweep(
    pair: GearPair,
    designs: Mapping[str, np.ndarray] | SweepSpec,
    *,
    torque: float,
    n_positions: int = 200,
    options: StiffnessOptions = DEFAULT_OPTIONS,
    base: PairDeviations | None = None,
    base_cracks: Sequence[ToothCrack] = (),
    relief: tuple[float, float, float, float] | None = None,
    curves: bool = False,
    progress: Callable[[int, int], None] | None = None,
    n_face_slices: int | None = None,
) -> DesignTable:
    """Evaluate ``designs`` (parameter name -> one value per design, see :data:`PARAMETERS`; or a
    :class:`SweepSpec`) into one table.

    Unswept inputs come from the case: ``torque`` [N m], ``base`` deviations (a linear radial
    tip relief in them is the unswept relief, :func:`split_paper_relief`; or give ``relief`` as
    pinion Cn, Ln, gear Cn, Ln) and ``base_cracks``. Designs that share a crack share one
    stiffness model; their reliefs and loads are evaluated as arrays, a chunk at a time
    (:func:`sweep_chunks`, the streaming form of this function, for tables too large to hold).
    """
    plan = plan_sweep(
        pair,
        designs,
        torque=torque,
        n_positions=n_positions,
        options=options,
        base=base,
        base_cracks=base_cracks,
        relief=relief,
        n_face_slices=n_face_slices,
    )
    return join_tables(sweep_chunks(plan, curves=curves, progress=progress), plan.n_designs)
