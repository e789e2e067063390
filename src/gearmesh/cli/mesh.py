"""``gearmesh mesh PAIR``: one loaded mesh analysis (stiffness, load sharing, LSTE, corner contact)."""

from __future__ import annotations

import argparse
import dataclasses
import math
from typing import Any

from .. import schema
from ..errors import InputError
from .common import (
    Outputs,
    add_field_flag,
    add_memory_budget,
    field_value,
    floats,
    load,
    memory_budget,
    torque,
)

HELP = "one loaded mesh cycle: stiffness, load sharing, LSTE"
EXAMPLE = (
    "gearmesh mesh chen-shao-2013-model-1 --torque-Nm 150 --tip-relief 0.8,0.6 --format csv "
    "--output mesh.csv --plot mesh.png"
)

OPTION_FLAGS = (
    schema.pair.SLICES,
    schema.pair.QUADRATURE_ORDER,
    schema.pair.ROOT_MODEL,
    schema.pair.TOOTH_MODEL,
)


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("pair", metavar="PAIR", help="preset name or TOML file")
    add_field_flag(p, schema.pair.TORQUE, "pinion torque (default: the pair's)", dest="torque")
    add_field_flag(p, schema.pair.POSITIONS, "positions per mesh period (default: the pair's, 400)")
    for f in OPTION_FLAGS:
        add_field_flag(p, f)
    add_field_flag(p, schema.pair.FACE_SLICES)
    add_field_flag(p, schema.deviations.MISALIGNMENT, dest="misalignment")
    p.add_argument(
        "--tip-relief",
        dest="tip_relief",
        metavar="CN,LN",
        help="linear tip relief on both members in the paper's normalised units: amount Cn (x 0.02 m) and "
        "radial length Ln (x 0.6 m), e.g. 0.8,0.6; replaces the file's tip relief, keeps its root relief and errors",
    )
    p.add_argument(
        "--crack",
        metavar="Q0,WC_W,Q2,ANGLE",
        help="root crack on pinion tooth 1, added to the file's [[crack]] tables: depths q0 and q2 [mm], width "
        "fraction Wc/W, angle [deg], e.g. 2,1,1,60; analyses a pinion revolution beside the healthy pair",
    )
    span = p.add_mutually_exclusive_group()
    span.add_argument(
        "--revolution",
        action="store_const",
        const="revolution",
        dest="span",
        help="analyse a full pinion revolution (teeth that differ)",
    )
    span.add_argument(
        "--hunting",
        action="store_const",
        const="hunting",
        dest="span",
        help="analyse the hunting period, lcm(z1, z2) mesh periods",
    )
    what = p.add_mutually_exclusive_group()
    what.add_argument(
        "--fourier",
        type=int,
        metavar="N",
        help="output the Fourier coefficients (mean, amplitude, phase, cos/sin) of mesh stiffness [N/m] and TE "
        "[um, urad, arcsec] at mesh orders 1..N instead of the per-position table: a dynamic model's excitation",
    )
    what.add_argument(
        "--spectrum",
        choices=("lste", "mesh_stiffness", "te_angle"),
        help="output the order spectrum (amplitude, phase; mesh and shaft orders) of this quantity instead of the "
        "per-position table; over --revolution or --hunting it shows the sidebands of teeth that differ",
    )
    p.add_argument("--format", choices=("table", "csv", "json"), default="table", help="output format")
    p.add_argument("--output", help="write the output to this file instead of standard output")
    p.add_argument(
        "--plot",
        help="write a figure (png, svg or pdf by suffix); spans of more than 4 mesh periods are drawn as an "
        "envelope with a zoom and the order spectrum",
    )
    p.add_argument(
        "--contact-pattern",
        dest="contact_pattern",
        metavar="PATH",
        help="write the contact pattern (line load over roll angle and face width) of a pair with face slices",
    )
    add_memory_budget(p)


def options_from(case: Any, args: argparse.Namespace) -> Any:
    """The case's stiffness options with the flags' overrides (each checked by its field)."""
    changes = {
        f.name: field_value(f, getattr(args, f.key))
        for f in OPTION_FLAGS
        if getattr(args, f.key, None) is not None
    }
    opts = case.analysis.stiffness
    return dataclasses.replace(opts, **changes) if changes else opts


def tip_relief(case: Any, text: str | None) -> Any:
    """The case's deviations, with ``--tip-relief CN,LN`` on both members if given."""
    from ..deviations import check_cn, paper_relief, with_tip_relief

    if text is None:
        return case.deviations
    try:
        cn, ln = floats("--tip-relief", text, 2)
    except InputError:
        raise InputError(f"--tip-relief = {text!r} must be two numbers CN,LN, e.g. 0.8,0.6") from None
    check_cn(cn, case.pair.module, "--tip-relief CN")
    if ln < 0:
        raise InputError(f"--tip-relief LN = {ln:g} is outside the allowed range [0, inf]")
    return with_tip_relief(case.deviations, paper_relief(case.pair.module, cn, ln))


def cracks_from(case: Any, text: str | None, options: Any) -> tuple[Any, ...]:
    """The case's cracks, plus ``--crack Q0,WC_W,Q2,ANGLE`` on pinion tooth 1 if given."""
    from ..deviations import ToothCrack
    from ..stiffness import Crack

    if text is None:
        return tuple(case.cracks)
    try:
        q0, wc, q2, angle = floats("--crack", text, 4)
    except InputError:
        raise InputError(f"--crack = {text!r} must be four numbers Q0,WC_W,Q2,ANGLE, e.g. 2,1,1,60") from None
    crack_table = schema.CRACK
    for name, key, v in (
        ("Q0", "q0_mm", q0),
        ("WC_W", "width_fraction", wc),
        ("Q2", "q2_mm", q2),
        ("ANGLE", "angle_deg", angle),
    ):
        crack_table[key].parse(v, name=f"--crack {name}")
    if any(c.member == "pinion" and c.tooth == 1 for c in case.cracks):
        raise InputError(
            "--crack puts a crack on pinion tooth 1, which the file's [[crack]] tables crack already"
        )
    tc = ToothCrack(member="pinion", tooth=1, crack=Crack.from_edge(q0, wc, q2, angle))
    try:
        tc.check(case.pair, options)
    except InputError as exc:
        raise InputError(f"--crack {exc}") from None
    return (*case.cracks, tc)


def _extent(args: argparse.Namespace, case: Any, devs: Any, cracks: Any, face: int | None) -> tuple[int, int]:
    """The mesh periods of the span that the analysis will take and its face slices."""
    from ..deviations import span_for, span_periods
    from ..mesh import face_slices

    span = span_for(args.span or case.analysis.span, cracks, devs, warn_short=False)
    return span_periods(case.pair, span), face_slices(
        case.pair, face, lead=devs is not None and devs.has_lead
    )


def memory_features(
    args: argparse.Namespace, case: Any, positions: int, devs: Any, cracks: Any, face: int | None
) -> dict[str, float]:
    """The sizes the memory of this run grows with (:func:`gearmesh.mesh.memory.mesh_features`)."""
    from ..mesh.memory import mesh_features

    n_periods, slices = _extent(args, case, devs, cracks, face)
    fmt = "table" if args.fourier is not None or args.spectrum is not None else args.format
    return mesh_features(
        case.pair, positions, n_periods, slices, fmt, cracked=bool(cracks), plot=bool(args.plot)
    )


def check_memory(
    args: argparse.Namespace,
    case: Any,
    positions: int,
    devs: Any,
    cracks: Any,
    face: int | None,
    positions_name: str,
) -> None:
    """Refuse, before any work, a run of more positions than an analysis takes
    (:func:`gearmesh.mesh.check_size`) or estimated above the memory budget (:mod:`gearmesh.mesh.memory`)."""
    from ..mesh import check_size
    from ..mesh.memory import MESH_COEFFICIENTS, check_budget, estimate

    n_periods, _ = _extent(args, case, devs, cracks, face)
    check_size(positions, n_periods, positions_name)
    check_budget(
        f"the mesh analysis of {positions:,} positions x {n_periods:,} mesh periods",
        estimate(memory_features(args, case, positions, devs, cracks, face), MESH_COEFFICIENTS),
        "use fewer positions or a shorter span",
        memory_budget(args),
    )


def run(args: argparse.Namespace) -> int:
    from ..io.export import crack_effect_record, dumps, mesh_record, mesh_summary
    from ..io.text import crack_text, mesh_text
    from ..mesh import analyse

    case = load(args.pair)
    t = torque(case, args.torque)
    if args.positions is not None:
        positions, positions_name = field_value(schema.pair.POSITIONS, args.positions), "--positions"
    else:
        positions = case.analysis.positions_or(schema.pair.POSITIONS.default)
        positions_name = f"{case.source}: [analysis] positions"
    face = field_value(schema.pair.FACE_SLICES, args.face_slices) or case.analysis.n_face_slices
    options = options_from(case, args)
    Outputs.check(args.output, figures=[args.plot, args.contact_pattern])
    devs = tip_relief(case, args.tip_relief)
    if args.misalignment is not None:  # replaces the file's [load] mesh_misalignment_um
        import dataclasses as _dc

        from ..deviations import PairDeviations

        value = field_value(schema.deviations.MISALIGNMENT, args.misalignment)
        devs = (
            _dc.replace(devs, mesh_misalignment=value)
            if devs is not None
            else PairDeviations(mesh_misalignment=value)
        )
    cracks = cracks_from(case, args.crack, options)
    if (
        args.contact_pattern
        and not case.pair.is_helical
        and (face or 1) == 1
        and not (devs and devs.has_lead)
    ):
        raise InputError(
            "--contact-pattern needs face slices (a helical pair, lead deviations or --face-slices)"
        )
    check_memory(args, case, positions, devs, cracks, face, positions_name)
    an = analyse(
        case.pair,
        t,
        positions,
        options,
        span=args.span or case.analysis.span,
        deviations=devs,
        cracks=cracks,
        n_face_slices=face,
        coupling_length=case.analysis.coupling_length,
        label=case.name,
        positions_name=positions_name,
    )
    res, healthy = an.result, an.healthy
    out = Outputs()
    if args.fourier is not None or args.spectrum is not None:
        out.text(args.output, _spectral(res, args))
    elif args.format == "csv":
        extra = {}
        if healthy is not None:
            extra = {
                "healthy_mesh_stiffness_N_per_m": healthy.mesh_stiffness,
                "healthy_lste_um": healthy.lste * 1e6,
                "healthy_pairs_in_contact": healthy.pairs_in_contact.astype(int),
            }
        out.text(args.output, res.to_csv(extra=extra))
    elif args.format == "json":
        d = mesh_record(res)
        if healthy is not None and an.effect is not None:
            d["cracks"] = [
                {
                    "member": c.member,
                    "tooth": c.tooth,
                    "q0_mm": c.crack.depth_start * 1e3,
                    "width_fraction": c.crack.width_fraction,
                    "q2_mm": c.crack.depth_end * 1e3,
                    "angle_deg": math.degrees(c.crack.angle),
                }
                for c in cracks
            ]
            d["healthy"] = {
                "mesh_stiffness_N_per_m": healthy.mesh_stiffness,
                "lste_um": healthy.lste * 1e6,
                "pairs_in_contact": healthy.pairs_in_contact.astype(int),
                "pair_stiffness_N_per_m": healthy.pair_stiffness.T,
                "summary": mesh_summary(healthy),
            }
            d["crack_effect"] = crack_effect_record(an.effect)
        out.text(args.output, dumps(d))
    else:
        text = mesh_text(res)
        if an.effect is not None:
            text += crack_text(crack_effect_record(an.effect))
        out.text(args.output, text)
    if args.plot:
        from ..plot import plot_mesh, plot_span
        from ..plot.compare import LONG_SPAN

        shown = [healthy, res] if healthy is not None else [res]
        long = res.n_periods > LONG_SPAN
        quantity = args.spectrum if args.spectrum is not None else "lste"
        out.figure(args.plot, plot_span(shown, quantity) if long else plot_mesh(shown))
    if args.contact_pattern:
        from ..plot.contact import plot_contact_pattern

        out.figure(args.contact_pattern, plot_contact_pattern(res))
    out.commit()
    return 0


def _spectral(res: Any, args: argparse.Namespace) -> str:
    """The Fourier coefficients (``--fourier N``) or the order spectrum (``--spectrum Q``) as text."""
    from ..errors import check_integer
    from ..io import spectra

    if args.fourier is not None:
        n = check_integer("--fourier", args.fourier, 1, 10_000)
        if args.format == "json":
            return spectra.fourier_json(res, n)
        if args.format == "csv":
            return spectra.fourier_csv(res, n)
        return spectra.fourier_text(res, n)
    spec = res.order_spectrum(args.spectrum)
    if args.format == "json":
        return spectra.dumps(spectra.spectrum_record(spec), indent=None)
    if args.format == "csv":
        return spectra.spectrum_csv(spec)
    return spectra.spectrum_text(spec)
