"""``gearmesh optimize CONFIG``: the tip relief that minimises the LSTE peak-to-peak or a harmonic."""

from __future__ import annotations

import argparse
import dataclasses
import sys
from typing import Any

from .. import schema
from ..errors import InputError
from ..schema.core import flag_name
from .common import (
    EXIT_INFEASIBLE,
    Outputs,
    add_field_flag,
    add_quiet,
    field_value,
    floats,
    load,
    positions,
    progress,
)

HELP = "tip relief that minimises LSTE peak-to-peak or a harmonic, free of corner contact"
EXAMPLE = "gearmesh optimize chen-shao-2013-model-1 --loads 100:0.3,150:0.7"

_OPT = schema.OPTIMIZE


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "config", metavar="CONFIG", help="preset name or TOML file (an [optimize] table is optional)"
    )
    p.add_argument(
        "--loads", metavar="T:W,...", help="duty cycle: torque [N m] and weight pairs, e.g. 100:0.3,150:0.7"
    )
    p.add_argument("--objective", choices=_OPT["objective"].choices, help=_OPT["objective"].meaning)
    add_field_flag(p, _OPT["harmonic"])
    p.add_argument(
        "--per-member", action="store_true", default=None, dest="per_member", help=_OPT["per_member"].meaning
    )
    p.add_argument("--cn-bounds", metavar="LOW,HIGH", help="bounds of Cn (default 0,2)")
    p.add_argument("--ln-bounds", metavar="LOW,HIGH", help="bounds of Ln (default 0,1.4)")
    add_field_flag(p, _OPT["grid"])
    p.add_argument(
        "--allow-corner-contact", action="store_true", help="do not exclude designs with corner contact"
    )
    add_field_flag(
        p,
        schema.pair.POSITIONS,
        "positions per mesh period (default: the file's [analysis] positions, else 200)",
    )
    p.add_argument("--format", choices=("table", "json"), default="table", help="output format")
    p.add_argument("--output", help="write the output to this file")
    p.add_argument(
        "--plot",
        help="figure of the trade-off between objective and mean mesh stiffness (with --robust: the ECDFs "
        "of the robust and the nominal optimum under the samples)",
    )
    p.add_argument(
        "--robust",
        action="store_true",
        help="minimise a percentile of the objective over samples of ISO 1328-1 tolerance scatter, the same "
        "samples for every candidate; positions per mesh period default to [montecarlo] positions",
    )
    from .montecarlo import add_spec_flags

    add_spec_flags(p, ("tolerance_class", "seed", "distribution", "span", "percentile"))
    add_field_flag(
        p,
        dataclasses.replace(schema.MONTECARLO["robust_samples"], flag="--samples"),
        dest="mc_robust_samples",
        metavar="N",
        default_text=f"[montecarlo] robust_samples, else {schema.MONTECARLO['robust_samples'].default}",
    )
    add_quiet(p)


def _loads(text: str) -> tuple[tuple[float, float], ...]:
    if not text.strip():
        raise InputError("--loads is empty; give TORQUE or TORQUE:WEIGHT items, e.g. 100:0.3,150:0.7")
    loads = []
    for part in text.split(","):
        bits = part.split(":")
        if len(bits) not in (1, 2) or not all(b.strip() for b in bits):
            raise InputError(f"--loads {text!r}: each load is TORQUE or TORQUE:WEIGHT")
        vals = floats("--loads", ",".join(bits))
        loads.append((vals[0], vals[1] if len(vals) == 2 else 1.0))
    return tuple(loads)


def spec_from(case: Any, args: argparse.Namespace) -> Any:
    """The case's [optimize] (or the defaults at the case's torque) with the flags applied."""
    from ..studies import OptimizeSpec

    spec = case.optimize or OptimizeSpec(loads=((case.torque, 1.0),))
    changes: dict[str, Any] = {}
    if args.loads is not None:
        changes["loads"] = _loads(args.loads)
    if args.objective is not None:
        changes["objective"] = args.objective
    if args.harmonic is not None:
        changes["harmonic"] = field_value(_OPT["harmonic"], args.harmonic)
    if args.per_member is not None:
        changes["per_member"] = True
    for flag, key in (("--cn-bounds", "cn_bounds"), ("--ln-bounds", "ln_bounds")):
        text = getattr(args, key)
        if text is not None:
            changes[key] = tuple(_OPT[key].parse(floats(flag, text, 2), name=flag))
    if args.grid is not None:
        changes["grid"] = field_value(_OPT["grid"], args.grid)
    if args.allow_corner_contact:
        changes["avoid_corner_contact"] = False
    return dataclasses.replace(spec, **changes) if changes else spec


_ROBUST_KEYS = ("tolerance_class", "seed", "distribution", "span", "percentile", "robust_samples")


def _robust(case: Any, args: argparse.Namespace, spec: Any, base: Any) -> Any:
    """The robust evaluator of ``--robust`` (samples drawn once, here), or None."""
    from .montecarlo import spec_from as mc_spec_from

    given = [k for k in _ROBUST_KEYS if getattr(args, f"mc_{k}", None) is not None]
    if not args.robust:
        if given:
            raise InputError(f"{flag_name(schema.MONTECARLO[given[0]])} goes with --robust")
        return None
    from ..studies.montecarlo import robust_evaluator

    mc = mc_spec_from(case, args, _ROBUST_KEYS)
    mc.required_class("--tolerance-class Q or [montecarlo] tolerance_class with --robust")
    if mc.speed is not None:  # the table is shared with gearmesh montecarlo; said, not dropped silently
        import warnings

        from ..errors import GearmeshWarning

        warnings.warn(
            "[montecarlo] speed_rpm is not used by optimize --robust (its objective is static); ignored",
            GearmeshWarning,
            stacklevel=2,
        )
        mc = dataclasses.replace(mc, speed=None)
    if args.positions is not None:
        mc = dataclasses.replace(mc, positions=positions(args.positions))
    return robust_evaluator(
        case.pair, mc, case.analysis.stiffness, torque=spec.loads[0][0], base=base, cracks=case.cracks
    )


def run(args: argparse.Namespace) -> int:
    from ..deviations import needed_span, span_periods
    from ..io.export import dumps, optimisation_record
    from ..io.text import optimisation_text
    from ..studies import ReliefEvaluator, evaluator, split_paper_relief

    case = load(args.config)
    Outputs.check(args.output, figures=[args.plot])
    spec = spec_from(case, args)
    relief, base = split_paper_relief(case.pair, case.deviations)
    if any(relief):
        raise InputError(
            "optimize designs the tip relief: remove the case's tip relief ([modification.*.tip]) or use sweep; "
            "its root relief and tooth errors are kept"
        )
    robust = _robust(case, args, spec, base)
    out = Outputs()
    if robust is not None:  # the nominal optimum on the same stiffness model, beside the robust one
        from ..io.export_montecarlo import robust_record, robust_text

        ev = ReliefEvaluator(model=robust.model, base=robust.study.base)
        res = spec.run(ev, progress=progress(args.quiet), robust=robust)
        out.text(args.output, dumps(robust_record(res)) if args.format == "json" else robust_text(res))
        if args.plot:
            from ..plot.montecarlo import plot_robust

            out.figure(args.plot, plot_robust(res))
    else:
        n_periods = span_periods(case.pair, needed_span(case.cracks, base))
        ev = evaluator(
            case.pair,
            positions(args.positions, case),
            case.analysis.stiffness,
            n_periods=n_periods,
            cracks=case.cracks,
            base=base,
        )
        res = spec.run(ev, progress=progress(args.quiet))
        out.text(
            args.output, dumps(optimisation_record(res)) if args.format == "json" else optimisation_text(res)
        )
        if args.plot:
            from ..plot import plot_tradeoff

            out.figure(args.plot, plot_tradeoff(res))
    out.commit()
    if not res.feasible:
        print(
            "gearmesh: no feasible design: every relief within the bounds has corner contact at some load "
            "(the output shows the best one regardless); widen cn_bounds/ln_bounds or set avoid_corner_contact = false",
            file=sys.stderr,
        )
        return EXIT_INFEASIBLE
    return 0
