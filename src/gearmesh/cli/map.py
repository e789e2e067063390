"""``gearmesh map PAIR --rp | --harris``: the paper's Rp map (Fig. 5) or Harris map (Fig. 6)."""

from __future__ import annotations

import argparse
import itertools
import math
from typing import Any

from .. import schema
from ..errors import InputError
from .common import (
    Outputs,
    add_field_flag,
    add_memory_budget,
    add_quiet,
    floats,
    load,
    memory_budget,
    positions,
    progress,
    torque,
    value_range,
)

HELP = "the paper's maps: Rp over (Cn, Ln) (Fig. 5) or the Harris map, LSTE peak-to-peak over load (Fig. 6)"
EXAMPLE = "gearmesh map chen-shao-2013-model-1 --rp --cn 0:1.8:37 --torque-Nm 150 --plot rp.png"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("pair", metavar="PAIR", help="preset name or TOML file")
    kind = p.add_mutually_exclusive_group(required=True)
    kind.add_argument("--rp", action="store_true", help="relative peak-to-peak Rp map (Eq. 30)")
    kind.add_argument(
        "--harris",
        action="store_true",
        help="Harris map: LSTE peak-to-peak over load, with the relief and without (and the LSTE at each load)",
    )
    add_field_flag(p, schema.pair.TORQUE, "torque for --rp (default: the pair's)", dest="torque")
    p.add_argument(
        "--cn",
        default="0:1.8:37",
        metavar="RANGE",
        help="Cn grid for --rp: START:STOP:NUM or a list A,B,... (default 0:1.8:37)",
    )
    p.add_argument(
        "--ln",
        default="0:1.4:29",
        metavar="RANGE",
        help="Ln grid for --rp: START:STOP:NUM or a list A,B,... (default 0:1.4:29)",
    )
    p.add_argument(
        "--torques",
        default="5,50,100,150,200",
        metavar="T1,T2,...",
        help="loads for --harris [N m]: a list or START:STOP:NUM",
    )
    p.add_argument(
        "--tip-relief", dest="tip_relief", default="0.8,0.6", metavar="CN,LN", help="relief for --harris"
    )
    add_field_flag(
        p,
        schema.pair.POSITIONS,
        "positions per mesh period (default: the file's [analysis] positions, else 200)",
    )
    p.add_argument("--format", choices=("table", "csv", "json"), default="table", help="output format")
    p.add_argument("--output", help="write the output to this file")
    p.add_argument("--plot", help="write a figure (png, svg or pdf by suffix)")
    add_memory_budget(p)
    add_quiet(p)


def _axis(flag: str, text: str, module: float) -> list[float]:
    vals = value_range(flag, text, min_count=2)
    if any(b <= a for a, b in itertools.pairwise(vals)):
        raise InputError(f"{flag} = {text!r} must increase (an empty or inverted range)")
    schema.SWEEP_PARAMETERS[flag.lstrip("-")].check_array(vals, flag)  # the bounds of sweep and mesh
    if flag == "--cn":
        from ..deviations import check_cn

        check_cn(vals, module, flag)
    return vals


def _harris_inputs(args: argparse.Namespace) -> tuple[list[float], float, float]:
    torques = value_range("--torques", args.torques)
    for i, v in enumerate(torques, start=1):
        schema.pair.TORQUE.parse_number(v, f"--torques value {i}")
    h_cn, h_ln = floats("--tip-relief", args.tip_relief, 2)
    if h_cn < 0 or h_ln < 0 or not (math.isfinite(h_cn) and math.isfinite(h_ln)):
        raise InputError(f"--tip-relief = {args.tip_relief!r} must be >= 0")
    return torques, h_cn, h_ln


def memory_features(args: argparse.Namespace, case: Any) -> tuple[str, dict[str, float]]:
    """What the run is (for the refusal) and the sizes its memory grows with
    (:func:`gearmesh.studies.memory.rp_map_features` or ``harris_features``); nothing is computed."""
    from ..mesh import face_slices
    from ..studies import memory

    n = positions(args.positions, case)
    slices = face_slices(case.pair)
    if args.rp:
        designs = len(_axis("--cn", args.cn, case.pair.module)) * len(
            _axis("--ln", args.ln, case.pair.module)
        )
        what = f"the Rp map of {designs:,} designs"
        return what, memory.rp_map_features(
            case.pair, n, designs, args.format, n_face_slices=slices, plot=bool(args.plot)
        )
    torques, h_cn, h_ln = _harris_inputs(args)
    maps = (2 if h_cn or h_ln else 1) if args.plot else 0
    what = f"the Harris map of {len(torques):,} loads x {n} positions"
    return what, memory.harris_features(
        case.pair, n, len(torques), args.format, n_face_slices=slices, plot=maps
    )


def run(args: argparse.Namespace) -> int:
    from ..io.export import dumps, harris_csv, harris_record, rp_map_csv, rp_map_record
    from ..io.text import harris_text, rp_map_text
    from ..studies import evaluator, harris_map, memory, rp_map

    case = load(args.pair)
    Outputs.check(args.output, figures=[args.plot])
    budget = memory_budget(args)
    what, features = memory_features(args, case)
    coefficients = memory.RP_MAP_COEFFICIENTS if args.rp else memory.HARRIS_COEFFICIENTS
    advice = "use fewer Cn and Ln values or no --plot" if args.rp else "use fewer loads or positions"
    memory.check_budget(what, memory.estimate(features, coefficients), advice, budget)
    n = positions(args.positions, case)
    out = Outputs()
    if args.rp:
        t = torque(case, args.torque)
        cn, ln = _axis("--cn", args.cn, case.pair.module), _axis("--ln", args.ln, case.pair.module)
        ev = evaluator(case.pair, n, case.analysis.stiffness)
        rm = rp_map(ev, t, cn, ln, progress=progress(args.quiet))
        text = {"json": lambda: dumps(rp_map_record(rm), indent=None), "csv": lambda: rp_map_csv(rm)}.get(
            args.format, lambda: rp_map_text(rm)
        )()
        out.text(args.output, text)
        if args.plot:
            from ..plot import plot_rp_map

            out.figure(args.plot, plot_rp_map(rm))
    else:
        torques, h_cn, h_ln = _harris_inputs(args)
        hm = harris_map(case.pair, torques, h_cn, h_ln, n, case.analysis.stiffness)
        text = {"json": lambda: dumps(harris_record(hm), indent=None), "csv": lambda: harris_csv(hm)}.get(
            args.format, lambda: harris_text(hm)
        )()
        out.text(args.output, text)
        if args.plot:
            from ..plot import plot_harris

            maps = [hm]
            if h_cn or h_ln:  # the unmodified pair beside it: what the relief changes
                maps.append(harris_map(case.pair, torques, 0.0, 0.0, n, case.analysis.stiffness))
            out.figure(args.plot, plot_harris(maps))
    out.commit()
    return 0
