"""The export layer: results in edge units (mm, um, deg, N m, N/(mm um), %) as dicts, JSON, CSV and
DataFrames. Every command and every result's ``to_dict``/``to_csv``/``to_json`` comes here.

Names carry their unit (``lste_um``, ``mesh_stiffness_N_per_m``); numbers that are not finite
(a limit not reached) become ``null`` in JSON and an empty cell in CSV, never ``inf`` or ``NaN``.
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Iterable, Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import schema
from ..deviations import tooth_numbers
from ..errors import InputError
from ..mesh import CornerContact, CrackEffect, MeshResult

if TYPE_CHECKING:
    from ..studies import DesignTable, HarrisMap, OptimisationResult, RpMap

__all__ = [
    "COLUMN_UNITS",
    "corner_record",
    "crack_effect_record",
    "csv_text",
    "design_csv",
    "design_dataframe",
    "design_record",
    "dumps",
    "harris_csv",
    "harris_record",
    "mesh_csv",
    "mesh_dataframe",
    "mesh_json",
    "mesh_record",
    "optimisation_record",
    "rp_map_csv",
    "rp_map_record",
    "stats_record",
]

# SI output column -> (exported name, factor to the edge unit)
COLUMN_UNITS: dict[str, tuple[str, float]] = {
    "mesh_stiffness_mean": ("mesh_stiffness_mean_N_per_m", 1.0),
    "mesh_stiffness_min": ("mesh_stiffness_min_N_per_m", 1.0),
    "mesh_stiffness_max": ("mesh_stiffness_max_N_per_m", 1.0),
    "mesh_stiffness_ptp": ("mesh_stiffness_ptp_N_per_m", 1.0),
    "lste_mean": ("lste_mean_um", 1e6),
    "lste_min": ("lste_min_um", 1e6),
    "lste_max": ("lste_max_um", 1e6),
    "lste_ptp": ("lste_ptp_um", 1e6),
    "lste_h1": ("lste_h1_um", 1e6),
    "lste_h2": ("lste_h2_um", 1e6),
    "lste_h3": ("lste_h3_um", 1e6),
    "higher_contact_fraction": ("higher_contact_fraction", 1.0),
    "corner_approach": ("corner_approach", 1.0),
    "corner_recess": ("corner_recess", 1.0),
    "corner_margin": ("corner_margin_um", 1e6),
    "rp": ("rp_percent", 100.0),
    "face_load_factor": ("face_load_factor", 1.0),
    "lste": ("lste_um", 1e6),
    "mesh_stiffness": ("mesh_stiffness_N_per_m", 1.0),
    "torque": ("torque_Nm", 1.0),
    "mesh_stiffness_per_width": ("mesh_stiffness_N_per_mm_um", 1e-9),
    "tangent_stiffness": ("tangent_stiffness_N_per_m", 1.0),
    "objective": ("objective_um", 1e6),
}


def _clean(obj: Any) -> Any:
    """A JSON-safe copy: numpy scalars and arrays as Python values, non-finite floats as None."""
    if isinstance(obj, Mapping):
        return {str(k): _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _clean(obj.tolist())
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        v = float(obj)
        return v if math.isfinite(v) else None
    return obj


def dumps(obj: Any, indent: int | None = 1) -> str:
    """JSON text of ``obj`` (see :func:`_clean`), ending in a newline."""
    return json.dumps(_clean(obj), indent=indent, allow_nan=False) + "\n"


def _cell(v: Any) -> str:
    if isinstance(v, (bool, np.bool_)):
        return str(int(v))
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        return f"{float(v):.10g}" if math.isfinite(v) else ""
    return str(v)


def csv_text(header: Sequence[str], rows: Iterable[Sequence[Any]]) -> str:
    """CSV text with a header; every row must have one cell per column."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    n = len(header)
    for i, r in enumerate(rows):
        if len(r) != n:
            raise InputError(f"CSV row {i + 1} has {len(r)} cells for {n} columns")  # a bug if it happens
        w.writerow([_cell(v) for v in r])
    return buf.getvalue()


def stats_record(stats: Mapping[str, Any], factor: float = 1.0) -> dict[str, Any]:
    """{min, max, mean, peak_to_peak} scaled to the edge unit."""
    return {k: float(v) * factor for k, v in stats.items()}


# --- mesh results ---------------------------------------------------------------------------------


def corner_record(cc: CornerContact, numbers: Any = None) -> dict[str, Any]:
    """Corner contact in edge units: booleans, worst margins [um] and each corner contact event."""

    def events(angle: np.ndarray, pair: np.ndarray, margin: np.ndarray) -> list[dict[str, Any]]:
        out = []
        for a, n, m in zip(angle, pair, margin, strict=True):
            if m < 0:
                ev: dict[str, Any] = {
                    "pinion_angle_deg": math.degrees(float(a)),
                    "penetration_um": -float(m) * 1e6,
                }
                if numbers is not None:
                    tp, tg = numbers(np.asarray(n))
                    ev["pinion_tooth"], ev["gear_tooth"] = int(tp), int(tg)
                out.append(ev)
        return out

    def worst(m: np.ndarray) -> float | None:
        return float(m.min()) * 1e6 if m.size else None

    return {
        "approach": cc.approach,
        "recess": cc.recess,
        "approach_min_margin_um": worst(cc.approach_margin),
        "recess_min_margin_um": worst(cc.recess_margin),
        "approach_events": events(cc.approach_angle, cc.approach_pair, cc.approach_margin),
        "recess_events": events(cc.recess_angle, cc.recess_pair, cc.recess_margin),
    }


def mesh_summary(res: MeshResult) -> dict[str, Any]:
    """The summary of a mesh result in edge units."""
    s = res.summary()
    out = {
        "mesh_stiffness_N_per_m": stats_record(s["mesh_stiffness"]),
        "mesh_stiffness_N_per_mm_um": stats_record(s["mesh_stiffness_per_width"], 1e-9),
        "tangent_stiffness_N_per_m": stats_record(s["tangent_stiffness"]),
        "lste_um": stats_record(s["lste"], 1e6),
        "pairs_in_contact": s["pairs_in_contact"],
    }
    if res.n_slices > 1:
        out["face_load_factor"] = res.face_load_factor
    return out


def mesh_record(res: MeshResult) -> dict[str, Any]:
    """JSON-ready dictionary of a mesh result in edge units (the README lists every key)."""
    harmonics = (res.harmonics(10) * 1e6).tolist() if res.evenly_spaced else []
    return {
        "label": res.label,
        "torque_Nm": res.torque,
        # the force normal to the flanks, F / cos(beta_b); for helical pairs also the transverse F
        "normal_force_N": res.force / math.cos(res.pair.base_helix_angle),
        **({"transverse_force_N": res.force} if res.pair.is_helical else {}),
        "n_positions": res.n_positions,
        "mesh_period_deg": math.degrees(res.pair.mesh_period),
        "pinion_angle_deg": np.degrees(res.pinion_angle).tolist(),
        "mesh_stiffness_N_per_m": res.mesh_stiffness.tolist(),
        "tangent_stiffness_N_per_m": res.tangent_stiffness.tolist(),
        "lste_um": (res.lste * 1e6).tolist(),
        "pairs_in_contact": res.pairs_in_contact.astype(int).tolist(),
        "load_sharing": res.load_sharing.T.tolist(),
        "pair_stiffness_N_per_m": res.pair_stiffness.T.tolist(),
        "contact_position_mm": (res.contact_position.T * 1e3).tolist(),
        "in_contact": res.in_contact.T.tolist(),
        "pinion_tooth": res.pinion_tooth.T.tolist(),
        "gear_tooth": res.gear_tooth.T.tolist(),
        "n_periods": res.n_periods,
        "corner_contact": corner_record(res.corner_contact, lambda n: tooth_numbers(res.pair, n)),
        "harmonics_um": harmonics,
        "summary": mesh_summary(res),
        **(face_record(res) if res.n_slices > 1 else {}),
    }


def face_record(res: MeshResult) -> dict[str, Any]:
    """The load along the face of a result with face slices (helical pairs, lead deviations)."""
    g = res.grid
    return {
        "face_slices": res.n_slices,
        "face_z_mm": g.slice_z * 1e3,
        "face_load_factor": res.face_load_factor,
        "face_load_factor_iso6336_method_c": res.face_load_factor_iso,
        "misalignment_um": res.misalignment * 1e6,
        "face_load_peak_factor": res.face_load_peak_factor,
        "face_load_distribution_N_per_mm": res.face_load_distribution * 1e-3,
        "face_end_load_N_per_mm": res.face_end_distribution * 1e-3,  # at faces A and B
        "contact_line_length_mm": res.contact_line_length * 1e3,
        "face_load_N_per_mm": res.face_load * 1e-3,
    }


def mesh_json(res: MeshResult) -> str:
    """:func:`mesh_record` as JSON text."""
    return dumps(mesh_record(res))


def mesh_columns(res: MeshResult) -> list[str]:
    """Column names of :func:`mesh_csv`."""
    cols = [
        "pinion_angle_deg",
        "mesh_stiffness_N_per_m",
        "tangent_stiffness_N_per_m",
        "lste_um",
        "pairs_in_contact",
    ]
    for j in range(res.n_slots):
        cols += [
            f"pair{j}_contact_position_mm",
            f"pair{j}_stiffness_N_per_m",
            f"pair{j}_load_sharing",
            f"pair{j}_in_contact",
            f"pair{j}_pinion_tooth",
            f"pair{j}_gear_tooth",
        ]
    return cols


def _mesh_table(res: MeshResult, extra: Mapping[str, np.ndarray] | None = None) -> dict[str, np.ndarray]:
    cols: dict[str, np.ndarray] = {
        "pinion_angle_deg": np.degrees(res.pinion_angle),
        "mesh_stiffness_N_per_m": res.mesh_stiffness,
        "tangent_stiffness_N_per_m": res.tangent_stiffness,
        "lste_um": res.lste * 1e6,
        "pairs_in_contact": res.pairs_in_contact.astype(int),
    }
    for j in range(res.n_slots):
        cols[f"pair{j}_contact_position_mm"] = res.contact_position[:, j] * 1e3
        cols[f"pair{j}_stiffness_N_per_m"] = res.pair_stiffness[:, j]
        cols[f"pair{j}_load_sharing"] = res.load_sharing[:, j]
        cols[f"pair{j}_in_contact"] = res.in_contact[:, j].astype(int)
        cols[f"pair{j}_pinion_tooth"] = res.pinion_tooth[:, j].astype(int)
        cols[f"pair{j}_gear_tooth"] = res.gear_tooth[:, j].astype(int)
    if res.n_slices > 1:
        cols["contact_line_length_mm"] = res.contact_line_length * 1e3
        cols["face_load_max_N_per_mm"] = res.face_load.max(axis=1) * 1e-3
    for name, col in (extra or {}).items():
        if len(col) != res.n_positions:
            raise InputError(f"extra column {name!r} has {len(col)} values for {res.n_positions} positions")
        cols[name] = np.asarray(col)
    return cols


def _column_cells(a: np.ndarray) -> list[str]:
    """The CSV cells of one column, as :func:`_cell` writes them (whole numbers and booleans as
    integers, floats with 10 significant digits, a non-finite float as an empty cell), made a
    column at a time."""
    if np.issubdtype(a.dtype, np.integer) or a.dtype == bool:
        return list(map(str, a.astype(np.int64).tolist()))
    if a.dtype.kind != "f":
        return [_cell(v) for v in a]
    cells = list(map("{:.10g}".format, a.tolist()))
    for i in np.flatnonzero(~np.isfinite(a)).tolist():
        cells[i] = ""
    return cells


def _columns_csv(cols: Mapping[str, np.ndarray], header: bool = True) -> str:
    """CSV text of equal-length columns: the header (unless ``header`` is false) and one line per row."""
    head = ",".join(cols) + "\n" if header else ""
    cells = [_column_cells(np.asarray(a)) for a in cols.values()]
    if not cells or not cells[0]:
        return head
    return head + "\n".join(map(",".join, zip(*cells, strict=True))) + "\n"


def mesh_csv(res: MeshResult, extra: Mapping[str, np.ndarray] | None = None) -> str:
    """One row per position (columns :func:`mesh_columns`, then ``extra``, already in edge units)."""
    return _columns_csv(_mesh_table(res, extra))


def _pandas() -> Any:
    try:
        import pandas as pd
    except ImportError:
        raise InputError("to_dataframe needs pandas: pip install 'gearmesh[pandas]'") from None
    return pd


def mesh_dataframe(res: MeshResult) -> Any:
    """The per-position table of :func:`mesh_csv` as a pandas DataFrame indexed by pinion angle."""
    pd = _pandas()
    return pd.DataFrame(_mesh_table(res)).set_index("pinion_angle_deg")


def crack_effect_record(eff: CrackEffect) -> dict[str, Any]:
    """Edge-unit summary of a crack's effect; ``*_change_percent`` is (cracked - healthy) / healthy * 100."""

    def pct(a: float, b: float) -> float:
        return (b - a) / a * 100.0

    kp_h = eff.healthy.pair_stiffness[eff.cracked_pair]
    kp_c = eff.cracked.pair_stiffness[eff.cracked_pair]
    out: dict[str, Any] = {
        "engaged_positions": int(eff.engaged.sum()),
        "engaged_angle_deg": math.degrees(eff.engaged_angle),
        "cracked_pair_stiffness_N_per_m": {
            "healthy_mean": float(kp_h.mean()),
            "cracked_mean": float(kp_c.mean()),
            "max_reduction_percent": eff.max_pair_stiffness_reduction * 100.0,
        },
    }
    for key, attr, scale in (("mesh_stiffness_N_per_m", "mesh_stiffness", 1.0), ("lste_um", "lste", 1e6)):
        s = eff.stats(attr)
        h, c = s["healthy"], s["cracked"]
        out[key] = {
            "healthy_mean": h["mean"] * scale,
            "cracked_mean": c["mean"] * scale,
            "mean_change_percent": pct(h["mean"], c["mean"]),
            "healthy_min": h["min"] * scale,
            "cracked_min": c["min"] * scale,
            "healthy_max": h["max"] * scale,
            "cracked_max": c["max"] * scale,
            "healthy_peak_to_peak": h["peak_to_peak"] * scale,
            "cracked_peak_to_peak": c["peak_to_peak"] * scale,
        }
    zh, zc = math.degrees(eff.zone("healthy")), math.degrees(eff.zone("cracked"))
    out["multi_pair_zone_deg"] = {
        "pairs": eff.multi_pair,
        "healthy": zh,
        "cracked": zc,
        "change_deg": zc - zh,
    }
    out["corner_contact"] = {
        "healthy": corner_record(eff.healthy.corner_contact),
        "cracked": corner_record(eff.cracked.corner_contact),
    }
    return out


# --- study results ----------------------------------------------------------------------------------


def design_columns(table: DesignTable) -> dict[str, np.ndarray]:
    """Every column of a design table in edge units (inputs as given, outputs by :data:`COLUMN_UNITS`)."""
    out: dict[str, np.ndarray] = {}
    for name, arr in table.columns.items():
        if name in table.inputs or name not in COLUMN_UNITS:
            out[name] = arr
        else:
            edge, factor = COLUMN_UNITS[name]
            out[edge] = arr if arr.dtype == bool or factor == 1.0 else arr * factor
    return out


def design_csv(table: DesignTable) -> str:
    """Tidy CSV: a header and one row per design, edge units."""
    return _columns_csv(design_columns(table))


def design_record(table: DesignTable) -> dict[str, Any]:
    """JSON-ready dict: ``columns`` (name -> list) and, if computed, ``curves`` (edge units)."""
    out: dict[str, Any] = {"n_designs": table.n_designs, "columns": design_columns(table)}
    if table.curves:
        out["pinion_angle_deg"] = np.degrees(table.pinion_angle) if table.pinion_angle is not None else []
        out["curves"] = {COLUMN_UNITS[k][0]: v * COLUMN_UNITS[k][1] for k, v in table.curves.items()}
    return out


def design_dataframe(table: DesignTable) -> Any:
    """The design table as a pandas DataFrame (edge units)."""
    return _pandas().DataFrame(design_columns(table))


def rp_map_record(rm: RpMap) -> dict[str, Any]:
    """The Rp map in edge units."""
    bc, bl, brp = rm.best
    return {
        "torque_Nm": rm.torque,
        "cn": rm.cn,
        "ln": rm.ln,
        "rp_percent": rm.rp * 100.0,
        "lste_ptp_um": rm.lste_ptp * 1e6,
        "corner_contact": rm.corner,
        "best_cn_per_ln": rm.best_cn,
        "best": {"cn": bc, "ln": bl, "rp_percent": brp * 100.0},
    }


def rp_map_csv(rm: RpMap) -> str:
    """One row per (Cn, Ln) design."""
    rows = [
        [
            float(cv),
            float(lv),
            float(rm.rp[i, j]) * 100.0,
            float(rm.lste_ptp[i, j]) * 1e6,
            int(rm.corner[i, j]),
        ]
        for i, lv in enumerate(rm.ln)
        for j, cv in enumerate(rm.cn)
    ]
    return csv_text(["cn", "ln", "rp_percent", "lste_ptp_um", "corner_contact"], rows)


def harris_record(hm: HarrisMap) -> dict[str, Any]:
    """The Harris map in edge units."""
    return {
        "cn": hm.cn,
        "ln": hm.ln,
        "torque_Nm": hm.torques,
        "pinion_angle_deg": np.degrees(hm.results[0].pinion_angle),
        "lste_um": [r.lste * 1e6 for r in hm.results],
        "mesh_stiffness_N_per_m": [r.mesh_stiffness for r in hm.results],
        "summary": [mesh_summary(r) for r in hm.results],
    }


def harris_csv(hm: HarrisMap) -> str:
    """LSTE [um] against pinion angle, one column per load."""
    cols = {"pinion_angle_deg": np.degrees(hm.results[0].pinion_angle)}
    for r in hm.results:
        cols[f"lste_um_at_{r.torque:g}_Nm"] = r.lste * 1e6
    return _columns_csv(cols)


def optimisation_record(res: OptimisationResult) -> dict[str, Any]:
    """The optimum relief in edge units: the paper's Cn/Ln beside the amount [um] and radial length [mm]."""
    m = res.module
    absolute = {}
    for name, v in res.optimum.items():
        if name.endswith("cn"):
            absolute[name.replace("cn", "amount_um")] = v * 0.02 * m * 1e6
        else:
            absolute[name.replace("ln", "length_mm")] = v * 0.6 * m * 1e3
    h = res.harmonic

    def per_load(p: Mapping[str, float]) -> dict[str, float]:
        return {
            "torque_Nm": p["torque"],
            "lste_ptp_um": p["lste_ptp"] * 1e6,
            "rp_percent": p["rp"] * 100.0,
            f"lste_h{h}_um": p[f"lste_h{h}"] * 1e6,
            "mean_mesh_stiffness_N_per_m": p["mesh_stiffness_mean"],
            "corner_margin_um": p["corner_margin"] * 1e6,
        }

    return {
        "parameters": list(res.names),
        "objective_kind": res.objective_name if res.objective_name == "peak_to_peak" else f"harmonic {h}",
        "loads": [{"torque_Nm": t, "weight": w} for t, w in res.loads],
        "optimum": res.optimum,
        "optimum_absolute": absolute,
        "objective_um": res.objective * 1e6,
        "objective_unmodified_um": res.objective_unmodified * 1e6,
        "best_grid_objective_um": res.best_grid_objective * 1e6,
        "feasible": res.feasible,
        "corner_contact_free": res.feasible if res.corner_contact_free is None else res.corner_contact_free,
        "avoid_corner_contact": res.avoid_corner_contact,
        "per_load": [per_load(p) for p in res.per_load],
        "mean_mesh_stiffness_N_per_m": res.mean_stiffness,
        "mean_mesh_stiffness_unmodified_N_per_m": res.mean_stiffness_unmodified,
        "stiffness_change_percent": res.stiffness_change * 100.0,
        "tradeoff": [
            {
                res.names[0]: t[res.names[0]],
                res.names[1]: t[res.names[1]],
                "objective_um": t["objective"] * 1e6,
                "mean_mesh_stiffness_N_per_m": t["mesh_stiffness_mean"],
            }
            for t in res.tradeoff
        ],
        "evaluations": res.evaluations,
    }


# --- pair information ---------------------------------------------------------------------------------


def member_inputs(g: Any) -> dict[str, Any]:
    """A gear's inputs in edge units, named as in the input file."""
    return {
        "teeth": g.n_teeth,
        "module_mm": g.module * 1e3,
        "pressure_angle_deg": math.degrees(g.pressure_angle),
        "face_width_mm": g.face_width * 1e3,
        "addendum_coefficient": g.addendum_coefficient,
        "dedendum_coefficient": g.dedendum_coefficient,
        "root_radius_coefficient": g.root_radius_coefficient,
        "profile_shift_coefficient": g.profile_shift_coefficient,
        "bore_radius_mm": g.bore_radius * 1e3,
        "youngs_modulus_GPa": g.material.youngs_modulus * 1e-9,
        "poisson_ratio": g.material.poisson_ratio,
    }


def member_geometry(g: Any) -> dict[str, Any]:
    """A gear's derived geometry in edge units."""
    return {
        "pitch_radius_mm": g.pitch_radius * 1e3,
        "base_radius_mm": g.base_radius * 1e3,
        "tip_radius_mm": g.tip_radius * 1e3,
        "root_radius_mm": g.root_radius * 1e3,
        "form_radius_mm": g.form_radius * 1e3,
        "base_half_angle_deg": math.degrees(g.base_half_angle),
        "root_half_angle_deg": math.degrees(g.fillet.root_half_angle),
        "tip_thickness_mm": g.tip_thickness * 1e3,
        "pitch_thickness_mm": float(g.tooth_thickness(g.pitch_radius)) * 1e3,
        "undercut": g.undercut,
    }


def helix_record(pair: Any) -> dict[str, Any]:
    """The helix of a pair in edge units (ISO 21771): angles, transverse values, ratios."""
    return {
        "helix_angle_deg": math.degrees(pair.helix_angle),
        "pinion_hand": pair.pinion.hand if pair.is_helical else "spur",
        "base_helix_angle_deg": math.degrees(pair.base_helix_angle),
        "transverse_module_mm": pair.pinion.transverse_module * 1e3,
        "transverse_pressure_angle_deg": math.degrees(pair.transverse_pressure_angle),
        "overlap_ratio": pair.overlap_ratio,
        "total_contact_ratio": pair.total_contact_ratio,
        "axial_pitch_mm": pair.pinion.axial_pitch * 1e3 if pair.is_helical else None,
    }


def info_record(case: Any, torque: float, computed: MeshResult, iso: Any) -> dict[str, Any]:
    """Inputs, derived geometry, ISO 6336-1 stiffness and the computed stiffness of ideal teeth."""
    pair = case.pair
    path = pair.path
    options = computed.options
    width_mm = pair.face_width * 1e3
    return {
        "name": case.name,
        "source": case.source,
        "inputs": {
            "pinion": member_inputs(pair.pinion),
            "gear": member_inputs(pair.gear),
            "torque_Nm": torque,
            "analysis": {
                "positions": case.analysis.positions_or(schema.pair.POSITIONS.default),
                "slices": options.n_slices,
                "quadrature_order": options.quadrature_order,
                "root_model": options.root_model,
                "fillet_foundation": options.fillet_foundation,
                "plane_strain": options.plane_strain,
                "tooth_model": options.tooth_model,
                "contact_model": options.contact_model,
            },
        },
        "assumptions": [{"input": a, "value": v, "reason": r} for a, v, r in case.assumptions],
        "pinion": member_geometry(pair.pinion),
        "gear": member_geometry(pair.gear),
        "centre_distance_mm": pair.centre_distance * 1e3,
        "operating_pressure_angle_deg": math.degrees(pair.operating_pressure_angle),
        "base_pitch_mm": path.base_pitch * 1e3,
        "line_of_action_T1T2_mm": pair.line_of_action_length * 1e3,
        "contact_ratio": path.contact_ratio,
        "helix": helix_record(pair),
        "path_of_contact_mm": {
            "start": path.start * 1e3,
            "end": path.end * 1e3,
            "transitions": [t * 1e3 for t in path.transitions],
            "points": [t * 1e3 for t in path.points],
            "measured_from": "pinion base tangent point T1, along the line of action",
        },
        "iso6336": {
            "method": "ISO 6336-1 method B",
            "c_prime_N_per_mm_um": iso.c_prime_N_per_mm_um,
            "c_gamma_alpha_N_per_mm_um": iso.c_gamma_alpha_N_per_mm_um,
            "c_gamma_beta_N_per_mm_um": iso.c_gamma_beta_N_per_mm_um,
            "virtual_teeth": list(iso.virtual_teeth),
            "q_prime_mm_um_per_N": iso.q_prime_mm_um_per_N,
            "c_th_N_per_mm_um": iso.c_prime_theoretical_N_per_mm_um,
            "C_M": iso.c_m,
            "C_R": iso.c_r,
            "C_B": iso.c_b,
            "material_ratio": iso.material_ratio,
            "load_factor": iso.load_factor,
        },
        "computed": {
            "max_single_pair_stiffness_N_per_mm_um": float(computed.pair_stiffness.max()) * 1e-6 / width_mm,
            "mean_mesh_stiffness_N_per_mm_um": float(computed.mesh_stiffness.mean()) * 1e-6 / width_mm,
            "at_torque_Nm": torque,
            "positions": computed.n_positions,
            "teeth": "ideal (the file's deviations and cracks are not applied here; see gearmesh mesh)",
        },
        "warnings": pair.design_warnings(),
    }
