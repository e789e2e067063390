"""``gearmesh sweep CONFIG``: a grid or list of designs (relief, load, crack, error scale) as one batch."""

from __future__ import annotations

import argparse
from collections.abc import Iterable, Iterator
from typing import Any

from .. import schema
from ..errors import InputError
from .common import (
    Outputs,
    add_field_flag,
    add_memory_budget,
    add_quiet,
    load,
    memory_budget,
    positions,
    progress,
    value_range,
)

HELP = "evaluate a grid or list of designs (relief, load, crack) as one batch"
EXAMPLE = "gearmesh sweep chen-shao-2013-model-1 --set cn=0:1.8:10 --set ln=0.2,0.6,1.0 --format csv --output sweep.csv"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("config", metavar="CONFIG", help="TOML file with a [sweep] table, or a preset with --set")
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="NAME=VALUES",
        help="sweep parameter: a list A,B,... or a range START:STOP:NUM, e.g. cn=0:1.8:10 or torque_Nm=50,100 "
        "(repeatable, one per parameter; replaces the file's values of that parameter)",
    )
    p.add_argument("--mode", choices=("grid", "list"), help="grid (cartesian product) or list (zipped)")
    add_field_flag(
        p,
        schema.pair.POSITIONS,
        "positions per mesh period (default: the file's [analysis] positions, else 200)",
    )
    p.add_argument("--curves", action="store_true", help="also output per-position LSTE and stiffness (JSON)")
    p.add_argument("--format", choices=("table", "csv", "json"), default="table", help="output format")
    p.add_argument("--output", help="write the output to this file")
    p.add_argument("--plot", help="figure of LSTE peak-to-peak against the first parameter")
    add_memory_budget(p)
    add_quiet(p)


def spec_from(case: object, sets: list[str], mode: str | None) -> object:
    """The case's [sweep] with the --set and --mode flags applied."""
    from ..studies import SweepSpec

    base = getattr(case, "sweep", None)
    values = dict(base.values) if base is not None else {}
    given: set[str] = set()
    for item in sets:
        if "=" not in item:
            raise InputError(f"--set {item!r} must be NAME=VALUES")
        name, text = (part.strip() for part in item.split("=", 1))
        if name in given:
            raise InputError(f"--set {name} is given twice; give each parameter once")
        given.add(name)
        if name not in schema.SWEEP_PARAMETERS:
            raise InputError(
                f"--set unknown sweep parameter {name!r}{schema.closest(name, schema.SWEEP_PARAMETERS)}"
            )
        vals = value_range(f"--set {name}", text)
        schema.SWEEP_PARAMETERS[name].check_array(vals, f"--set {name}")
        values[name] = tuple(vals)
    if not values:
        raise InputError("nothing to sweep: give a [sweep] table or --set NAME=VALUES")
    return SweepSpec(values=values, mode=mode or (base.mode if base is not None else "grid"))


def plan_from(args: argparse.Namespace, case: Any) -> tuple[Any, bool]:
    """The :class:`~gearmesh.studies.SweepPlan` of the command line (checked, nothing evaluated) and
    whether per-position curves are computed (only the JSON holds them)."""
    from ..studies import plan_sweep

    spec = spec_from(case, args.set, args.mode)
    plan = plan_sweep(
        case.pair,
        spec,  # type: ignore[arg-type]
        torque=case.torque,
        n_positions=positions(args.positions, case),
        options=case.analysis.stiffness,
        base=case.deviations,
        base_cracks=case.cracks,
        n_face_slices=case.analysis.n_face_slices,
    )
    return plan, bool(args.curves and args.format == "json")


def memory_features(args: argparse.Namespace, plan: Any) -> dict[str, float]:
    """The sizes the memory of this run grows with (:func:`gearmesh.studies.memory.sweep_features`)."""
    from ..studies.memory import sweep_features

    curves = bool(args.curves and args.format == "json")
    return sweep_features(plan, args.format, plot=bool(args.plot), curves=curves)


def run(args: argparse.Namespace) -> int:
    import os

    from ..io.stream import write_design_csv, write_design_json
    from ..io.text import DesignText
    from ..studies import join_tables, sweep_chunks
    from ..studies.memory import SWEEP_COEFFICIENTS, check_budget, estimate

    case = load(args.config)
    Outputs.check(args.output, figures=[args.plot])
    budget = memory_budget(args)
    plan, curves = plan_from(args, case)
    check_budget(
        f"the sweep of {plan.n_designs:,} designs",
        estimate(memory_features(args, plan), SWEEP_COEFFICIENTS),
        "write --format csv or table without --plot, or sweep fewer designs",
        budget,
    )
    chunks = sweep_chunks(plan, curves=curves, progress=progress(args.quiet))
    kept: list[object] = []
    if args.plot:
        chunks = _keep(chunks, kept, ("lste_ptp", "mesh_stiffness_mean"))
    out = Outputs()
    if args.format == "csv":
        out.stream(args.output, lambda fh: write_design_csv(fh, chunks))
    elif args.format == "json":
        # the JSON's columns wait beside the output (where its space is), or in the temporary directory
        regular = args.output and (os.path.isfile(args.output) or not os.path.exists(args.output))
        spill = os.path.dirname(os.path.realpath(args.output)) if regular else None
        out.stream(args.output, lambda fh: write_design_json(fh, chunks, spill))
    else:
        summary = DesignText(plan.n_designs, plan.inputs)
        out.stream(args.output, lambda fh: fh.write(_summary(summary, chunks)))
    if args.plot:
        from ..plot import plot_sweep

        out.figure_later(args.plot, lambda: plot_sweep(join_tables(kept), plan.inputs[0]))  # type: ignore[arg-type]
    out.commit()
    return 0


def _summary(summary: Any, chunks: Iterable[Any]) -> str:
    for t in chunks:
        summary.add(t)
    return str(summary.text())


def _keep(chunks: Iterable[Any], kept: list[object], outputs: tuple[str, ...]) -> Iterator[Any]:
    """The chunks passed on, with their inputs and ``outputs`` columns copied into ``kept`` (for the figure)."""
    import dataclasses

    for t in chunks:
        names = (*t.inputs, *outputs)
        kept.append(dataclasses.replace(t, columns={k: t.columns[k].copy() for k in names}, curves={}))
        yield t
