"""``gearmesh compare DESIGN DESIGN ...``: several designs side by side, a table and overlaid curves."""

from __future__ import annotations

import argparse

from .. import schema
from ..errors import InputError
from .common import (
    Outputs,
    add_field_flag,
    add_memory_budget,
    add_quiet,
    field_value,
    memory_budget,
    progress,
    torque,
)

HELP = "several designs side by side: a table of summary figures and overlaid curves"
EXAMPLE = (
    "gearmesh compare chen-shao-2013-model-1 --tip-relief 0,0 --tip-relief 0.8,0.6 --tip-relief 1.2,1.0 "
    "--plot compare.png"
)


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "designs",
        nargs="+",
        metavar="DESIGN",
        help="preset name or TOML file; a file with [[variant]] tables gives one design per variant",
    )
    p.add_argument(
        "--tip-relief",
        dest="tip_relief",
        action="append",
        default=[],
        metavar="CN,LN",
        help="a linear tip relief on both members in the paper's units (amount Cn x 0.02 m, radial length "
        "Ln x 0.6 m; 0,0 is none), replacing the design's tip relief; repeatable: every design is compared "
        "with every relief",
    )
    add_field_flag(
        p, schema.pair.TORQUE, "pinion torque of every design (default: each design's)", dest="torque"
    )
    add_field_flag(
        p, schema.pair.POSITIONS, "positions per mesh period of every design (default: each design's)"
    )
    span = p.add_mutually_exclusive_group()
    span.add_argument(
        "--revolution",
        action="store_const",
        const="revolution",
        dest="span",
        help="analyse a pinion revolution",
    )
    span.add_argument(
        "--hunting", action="store_const", const="hunting", dest="span", help="analyse the hunting period"
    )
    p.add_argument("--format", choices=("table", "csv", "json"), default="table", help="output format")
    p.add_argument("--output", help="write the output to this file instead of standard output")
    p.add_argument("--plot", help="figure of the overlaid curves (png, svg or pdf by suffix)")
    add_memory_budget(p)
    add_quiet(p)


def designs_from(args: argparse.Namespace) -> list:  # type: ignore[type-arg]
    """The designs of the command line: each DESIGN (or its variants), times each --tip-relief."""
    from ..io.variants import design_of, load_designs
    from .common import warn_design
    from .mesh import tip_relief

    cases = load_designs(args.designs)
    for case in cases:
        warn_design(case)
    n = field_value(schema.pair.POSITIONS, args.positions) if args.positions is not None else None
    out = []
    for case in cases:
        changes: dict = {}  # type: ignore[type-arg]
        if args.torque is not None:
            changes["torque"] = torque(case, args.torque)
        if n is not None:
            changes["n_positions"] = n
        if args.span is not None:
            changes["span"] = args.span
        reliefs = args.tip_relief or [None]
        for text in reliefs:
            d = dict(changes)
            label = case.name
            if text is not None:
                d["deviations"] = tip_relief(case, text)
                cn, ln = (float(v) for v in text.split(","))
                what = "no tip relief" if cn == 0 or ln == 0 else f"Cn {cn:g}, Ln {ln:g}"
                label = f"{case.name}, {what}" if len(cases) > 1 else what
            out.append(design_of(case, label=label, **d))
    if len(out) < 2:
        raise InputError(
            "compare needs at least two designs: give two DESIGNs, a file with [[variant]] tables, or --tip-relief twice"
        )
    return out


def memory_features(args: argparse.Namespace, designs: list) -> dict[str, float]:  # type: ignore[type-arg]
    """The sizes the memory of this run grows with (:func:`gearmesh.studies.memory.compare_features`)."""
    from ..studies import memory

    return memory.compare_features(designs, args.format, plot=bool(args.plot))


def run(args: argparse.Namespace) -> int:
    from ..io.compare import comparison_csv, comparison_json, comparison_text
    from ..studies import compare, memory

    Outputs.check(args.output, figures=[args.plot])
    budget = memory_budget(args)
    designs = designs_from(args)
    memory.check_budget(
        f"the comparison of {len(designs)} designs",
        memory.estimate(memory_features(args, designs), memory.COMPARE_COEFFICIENTS),
        "compare fewer designs, or at fewer positions or over a shorter span",
        budget,
    )
    c = compare(designs, progress=progress(args.quiet))
    out = Outputs()
    text = {"csv": comparison_csv, "json": comparison_json}.get(args.format, comparison_text)(c)
    out.text(args.output, text)
    if args.plot:
        from ..plot import plot_comparison

        out.figure(args.plot, plot_comparison(c))
    out.commit()
    return 0
