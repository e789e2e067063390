"""The human-readable tables the commands print (the ``table`` format)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ..mesh import MeshResult
from .export import design_columns, mesh_summary, optimisation_record

if TYPE_CHECKING:
    from ..studies import DesignTable, HarrisMap, OptimisationResult, RpMap

__all__ = [
    "DesignText",
    "crack_text",
    "design_text",
    "harris_text",
    "info_text",
    "mesh_text",
    "optimisation_text",
    "rp_map_text",
]


def info_text(d: dict[str, Any]) -> str:
    """The ``gearmesh info`` text of an :func:`~gearmesh.io.export.info_record`."""
    lines = [f"{d['name']}  ({d['source']})", "", "inputs"]
    keys = list(d["inputs"]["pinion"])
    lines.append(f"  {'':28s} {'pinion':>12s} {'gear':>12s}")
    for k in keys:
        lines.append(f"  {k:28s} {d['inputs']['pinion'][k]:>12.6g} {d['inputs']['gear'][k]:>12.6g}")
    lines.append(f"  {'torque_Nm':28s} {d['inputs']['torque_Nm']:>12.6g}")
    an = d["inputs"]["analysis"]
    lines.append("  analysis: " + ", ".join(f"{k} = {v}" for k, v in an.items()))
    lines += ["", "derived geometry", f"  {'':28s} {'pinion':>12s} {'gear':>12s}"]
    for k in d["pinion"]:
        a, b = d["pinion"][k], d["gear"][k]
        if isinstance(a, bool):
            lines.append(f"  {k:28s} {a!s:>12s} {b!s:>12s}")
        else:
            lines.append(f"  {k:28s} {a:>12.6g} {b:>12.6g}")
    p = d["path_of_contact_mm"]
    lines += [
        f"  centre_distance_mm            {d['centre_distance_mm']:.6g}",
        f"  operating_pressure_angle_deg  {d['operating_pressure_angle_deg']:.6g}",
        f"  base_pitch_mm                 {d['base_pitch_mm']:.6g}",
        f"  contact_ratio                 {d['contact_ratio']:.4f}",
        *(
            [
                f"  helix_angle_deg               {d['helix']['helix_angle_deg']:.6g} ({d['helix']['pinion_hand']}-hand pinion)",
                f"  base_helix_angle_deg          {d['helix']['base_helix_angle_deg']:.6g}",
                f"  transverse module / pressure  {d['helix']['transverse_module_mm']:.6g} mm / "
                f"{d['helix']['transverse_pressure_angle_deg']:.6g} deg",
                f"  overlap / total contact ratio {d['helix']['overlap_ratio']:.4f} / {d['helix']['total_contact_ratio']:.4f}",
            ]
            if d["helix"]["pinion_hand"] != "spur"
            else []
        ),
        "  path of contact [mm from T1]  " + "  ".join(f"{x:.4f}" for x in p["points"]),
        "",
        "stiffness per unit face width [N/(mm·µm)]",
        f"  ISO 6336-1 method B: c' = {d['iso6336']['c_prime_N_per_mm_um']:.3f}   "
        f"c_gamma_alpha = {d['iso6336']['c_gamma_alpha_N_per_mm_um']:.3f}   "
        f"c_gamma_beta = {d['iso6336']['c_gamma_beta_N_per_mm_um']:.3f}",
        f"  computed:  max single pair = {d['computed']['max_single_pair_stiffness_N_per_mm_um']:.3f}   "
        f"mean mesh = {d['computed']['mean_mesh_stiffness_N_per_mm_um']:.3f} "
        f"(at {d['computed']['at_torque_Nm']:g} N·m)",
    ]
    if d["assumptions"]:
        lines += ["", "inputs not stated by the source, chosen here"]
        for a in d["assumptions"]:
            lines.append(f"  {a['input']} = {a['value']}: {a['reason']}")
    if d["warnings"]:
        lines += ["", "warnings"] + [f"  {w}" for w in d["warnings"]]
    return "\n".join(lines) + "\n"


def mesh_text(res: MeshResult, max_rows: int = 25) -> str:
    """The ``gearmesh mesh`` summary table of a mesh result (every k-th position)."""
    s = mesh_summary(res)
    k, e = s["mesh_stiffness_N_per_m"], s["lste_um"]
    lines = [
        f"{res.label}: torque {res.torque:g} N·m, {res.n_positions} positions over {res.n_periods} mesh "
        f"period(s) of {math.degrees(res.pair.mesh_period):.4g} deg, contact ratio {res.pair.contact_ratio:.4f}",
        f"  mesh stiffness [N/m]  min {k['min']:.5g}  max {k['max']:.5g}  mean {k['mean']:.5g}  "
        f"peak-to-peak {k['peak_to_peak']:.5g}",
        f"  LSTE [µm]             min {e['min']:.5g}  max {e['max']:.5g}  mean {e['mean']:.5g}  "
        f"peak-to-peak {e['peak_to_peak']:.5g}",
        f"  pairs in contact      {s['pairs_in_contact']['min']} to {s['pairs_in_contact']['max']}",
    ]
    cc = res.corner_contact
    if cc.approach_margin.size:
        lines.append(
            f"  corner contact        approach {'YES' if cc.approach else 'no'} "
            f"(margin {cc.approach_margin.min() * 1e6:.3g} µm), recess {'YES' if cc.recess else 'no'} "
            f"(margin {cc.recess_margin.min() * 1e6:.3g} µm)"
        )
    if res.n_slices > 1:
        lines.append(
            f"  face load factor      K_Hbeta {res.face_load_factor:.4g} over {res.n_slices} face slices "
            f"(ISO 6336-1 method C for {res.misalignment * 1e6:.4g} µm misalignment: {res.face_load_factor_iso:.4g})"
        )
    if res.evenly_spaced:
        h = res.harmonics(5) * 1e6
        lines.append("  LSTE harmonics [µm]   " + "  ".join(f"{i + 1}x: {v:.3g}" for i, v in enumerate(h)))
    lines.append("")
    step = max(1, math.ceil(res.n_positions / max_rows))
    head = f"{'angle [deg]':>11s} {'K [N/m]':>12s} {'LSTE [µm]':>10s} {'n':>2s} " + " ".join(
        f"{'Lsf' + str(j):>6s}" for j in range(res.n_slots)
    )
    lines.append(head)
    for i in range(0, res.n_positions, step):
        lines.append(
            f"{math.degrees(res.pinion_angle[i]):11.4f} {res.mesh_stiffness[i]:12.5g} {res.lste[i] * 1e6:10.4f} "
            f"{int(res.pairs_in_contact[i]):2d} "
            + " ".join(f"{res.load_sharing[i, j]:6.3f}" for j in range(res.n_slots))
        )
    if step > 1:
        lines.append(f"(every {step}th position shown; --format csv or json gives all)")
    return "\n".join(lines) + "\n"


def crack_text(e: dict[str, Any]) -> str:
    """The crack-effect lines of ``gearmesh mesh`` (from :func:`~gearmesh.io.export.crack_effect_record`)."""
    k, ls, z, kp = (
        e["mesh_stiffness_N_per_m"],
        e["lste_um"],
        e["multi_pair_zone_deg"],
        e["cracked_pair_stiffness_N_per_m"],
    )
    return "\n".join(
        [
            "",
            f"crack effect over the {e['engaged_angle_deg']:.4g} deg in which a cracked tooth is in mesh",
            f"  cracked pair stiffness   max reduction {kp['max_reduction_percent']:.3g} %",
            f"  mesh stiffness [N/m]     mean {k['healthy_mean']:.5g} -> {k['cracked_mean']:.5g} "
            f"({k['mean_change_percent']:+.3g} %), min {k['healthy_min']:.5g} -> {k['cracked_min']:.5g}",
            f"  LSTE [µm]                mean {ls['healthy_mean']:.4g} -> {ls['cracked_mean']:.4g}, "
            f"max {ls['healthy_max']:.4g} -> {ls['cracked_max']:.4g}",
            f"  {z['pairs']}-pair zones [deg]     {z['healthy']:.4g} -> {z['cracked']:.4g}",
            "",
        ]
    )


def rp_map_text(rm: RpMap) -> str:
    """Best Rp and the best-Rp curve of an Rp map."""
    bc, bl, brp = rm.best
    i, j = np.unravel_index(int(np.argmax(rm.rp)), rm.rp.shape)
    return (
        f"Rp map at {rm.torque:g} N·m over Cn {rm.cn[0]:g}..{rm.cn[-1]:g} ({len(rm.cn)}) x Ln {rm.ln[0]:g}..{rm.ln[-1]:g} ({len(rm.ln)})\n"
        f"  best Rp {brp * 100:.2f} % at Cn = {bc:.4g}, Ln = {bl:.4g}{' (corner contact)' if rm.corner[i, j] else ''}\n"
        "  best-Rp curve (Ln: Cn): "
        + ", ".join(f"{a:.3g}: {b:.3g}" for a, b in zip(rm.ln, rm.best_cn, strict=True))
        + "\n"
    )


def harris_text(hm: HarrisMap) -> str:
    """One line per load of a Harris map."""
    return f"Harris map, Cn = {hm.cn:g}, Ln = {hm.ln:g}\n" + "".join(
        f"  {r.torque:8g} N·m  LSTE mean {r.lste.mean() * 1e6:8.3f} µm  peak-to-peak {np.ptp(r.lste) * 1e6:7.3f} µm  "
        f"corner contact {'yes' if r.corner_contact.any else 'no'}\n"
        for r in hm.results
    )


class DesignText:
    """The text summary of a sweep (:func:`design_text`) built from its chunks in order: every k-th
    design (k chosen from ``n_designs`` so that at most ``max_rows`` are shown) and the design of
    smallest LSTE peak-to-peak (the first of them, as ``numpy.argmin`` picks it)."""

    def __init__(self, n_designs: int, inputs: Sequence[str], max_rows: int = 40) -> None:
        self.n = n_designs
        self.inputs = tuple(inputs)
        self.step = max(1, math.ceil(n_designs / max_rows))
        self.names: list[str] | None = None
        self.rows: list[str] = []
        self.seen = 0
        self.best: float | None = None
        self.best_line = ""

    def add(self, table: DesignTable) -> DesignText:
        """Take the next chunk of designs."""
        cols = design_columns(table)
        if self.names is None:
            names = [
                *self.inputs,
                "lste_ptp_um",
                "rp_percent",
                "mesh_stiffness_mean_N_per_m",
                "corner_approach",
                "corner_recess",
            ]
            self.names = [c for c in names if c in cols]
        names = self.names
        lo, d = self.seen, table.n_designs
        for i in range(-(-lo // self.step) * self.step - lo, d, self.step):
            self.rows.append("  ".join(f"{float(cols[c][i]):14.6g}" for c in names))
        j = int(np.argmin(cols["lste_ptp_um"]))
        v = float(cols["lste_ptp_um"][j])
        b = self.best
        if b is None or (math.isnan(v) and not math.isnan(b)) or v < b:
            self.best = v
            self.best_line = ", ".join(f"{c} = {float(cols[c][j]):.6g}" for c in names)
        self.seen += d
        return self

    def text(self) -> str:
        """The summary of the designs taken."""
        names = self.names or []
        lines = [f"{self.n} designs", "  ".join(f"{c:>14s}" for c in names), *self.rows]
        if self.step > 1:
            lines.append(f"(every {self.step}th design shown; --format csv or json gives all)")
        lines.append("smallest LSTE peak-to-peak: " + self.best_line)
        return "\n".join(lines) + "\n"


def design_text(table: DesignTable, max_rows: int = 40) -> str:
    """Every k-th design of a sweep and the one of smallest LSTE peak-to-peak."""
    return DesignText(table.n_designs, table.inputs, max_rows).add(table).text()


def optimisation_text(res: OptimisationResult) -> str:
    """The optimum relief in the paper's units beside µm and mm, the objective, each load and the trade-off."""
    d = optimisation_record(res)
    m = res.module
    width = res.face_width
    k_unit, k_factor = ("N/(mm·µm)", 1e-9 / width) if width else ("N/m", 1.0)

    def relief(name: str, v: float) -> str:
        if not m:
            return f"{name} = {v:.4f}"
        if name.endswith("cn"):
            return f"{name} = {v:.4f} (amount {v * 0.02 * m * 1e6:.4g} µm)"
        return f"{name} = {v:.4f} (radial length {v * 0.6 * m * 1e3:.4g} mm)"

    lines = (
        []
        if d.get("feasible", True)
        else [
            "NO FEASIBLE DESIGN: every relief within the bounds has corner contact at some load; shown is the best "
            "design regardless (widen cn_bounds/ln_bounds or set avoid_corner_contact = false)"
        ]
    )
    lines += [
        "optimum tip relief: " + ", ".join(relief(k, v) for k, v in d["optimum"].items()),
        f"  objective {d['objective_um']:.4g} µm (unmodified {d['objective_unmodified_um']:.4g} µm, best grid point "
        f"{d['best_grid_objective_um']:.4g} µm), corner contact free: {'yes' if d['corner_contact_free'] else 'NO'}",
        f"  mean mesh stiffness {d['mean_mesh_stiffness_N_per_m'] * k_factor:.5g} {k_unit} vs "
        f"{d['mean_mesh_stiffness_unmodified_N_per_m'] * k_factor:.5g} unmodified ({d['stiffness_change_percent']:+.2f} %)",
        "  per load: "
        + "; ".join(
            f"{p['torque_Nm']:g} N·m: LSTE p-p {p['lste_ptp_um']:.3f} µm, Rp {p['rp_percent']:.1f} %"
            for p in d["per_load"]
        ),
        "  trade-off, the best design per relief amount:",
    ]
    a, b = res.names[0], res.names[1]
    head = f"    {a:>10s} {'[µm]':>8s} {b:>10s} {'[mm]':>8s} {'objective [µm]':>15s} {'mean K [' + k_unit + ']':>20s}"
    lines.append(head)
    for t in d["tradeoff"]:
        um = f"{t[a] * 0.02 * m * 1e6:8.4g}" if m else f"{'':8s}"
        mm = f"{t[b] * 0.6 * m * 1e3:8.4g}" if m else f"{'':8s}"
        lines.append(
            f"    {t[a]:10.4g} {um} {t[b]:10.4g} {mm} {t['objective_um']:15.4g} "
            f"{t['mean_mesh_stiffness_N_per_m'] * k_factor:20.4g}"
        )
    return "\n".join(lines) + "\n"
