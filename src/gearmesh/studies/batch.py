"""Many designs on one stiffness model: the batched evaluation behind every study.

The paper's section 3 (Chen & Shao 2013, Figs. 3-9) varies the tip relief, the load and a root
crack. Here every such study is a batch of *designs* evaluated together:

* the stiffness of each distinct geometry (pair, options, cracks) is computed once
  (:class:`~gearmesh.mesh.MeshModel`) and reused for every relief and load;
* the relief errors of all designs are built as one array (the relief kernel of
  :func:`gearmesh.deviations.paper_tip_relief`) and the load sharing of all designs is solved at
  once (:func:`~gearmesh.mesh.solve_batch`), in chunks of bounded memory, so a sweep of 10^6
  designs runs in constant memory;
* corner contact is checked for every design at the exact instants a pair enters or leaves the
  path of contact.

Relief in these studies is the paper's: linear tip relief of amount ``Cn * 0.02 m`` and radial
length ``Ln * 0.6 m`` (Eq. 28-29), on each member (the same on both unless given per member).
Rp (Eq. 30) is ``(P_n - P_m) / P_n`` with ``P_n`` the LSTE peak-to-peak without relief at the
same load and errors and ``P_m`` with it.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import schema
from ..deviations import (
    PairDeviations,
    ResolvedDeviations,
    ToothCrack,
    check_cn,
    max_relief_ln,
    paper_tip_relief,
)
from ..errors import InputError
from ..geometry import GearPair
from ..mesh import MeshModel, PathEvents, face_slices, solve_batch, span_spectrum
from ..stiffness import DEFAULT_OPTIONS, StiffnessOptions

__all__ = ["MEMORY_BUDGET", "OUTPUT_COLUMNS", "DesignTable", "ReliefEvaluator", "evaluator"]

MEMORY_BUDGET = 256 * 2**20  # bytes of temporaries per chunk
CURVE_LIMIT = 2 * 2**30  # bytes: per-position curves of a sweep are refused above this

# output columns of a design table: name -> (meaning, SI unit)
OUTPUT_COLUMNS: dict[str, tuple[str, str]] = {
    "mesh_stiffness_mean": ("mean mesh stiffness (Eq. 21)", "N/m"),
    "mesh_stiffness_min": ("smallest mesh stiffness", "N/m"),
    "mesh_stiffness_max": ("largest mesh stiffness", "N/m"),
    "mesh_stiffness_ptp": ("peak-to-peak of the mesh stiffness", "N/m"),
    "lste_mean": ("mean LSTE", "m"),
    "lste_min": ("smallest LSTE", "m"),
    "lste_max": ("largest LSTE", "m"),
    "lste_ptp": ("peak-to-peak of the LSTE", "m"),
    "lste_h1": ("LSTE amplitude at mesh order 1", "m"),
    "lste_h2": ("LSTE amplitude at mesh order 2", "m"),
    "lste_h3": ("LSTE amplitude at mesh order 3", "m"),
    "higher_contact_fraction": ("share of positions with the larger number of pairs in contact", "-"),
    "corner_approach": ("corner contact at the approach end (0/1)", "-"),
    "corner_recess": ("corner contact at the recess end (0/1)", "-"),
    "corner_margin": ("smallest error minus approach at the path ends; negative is corner contact", "m"),
    "face_load_factor": ("K_H_beta of the face load distribution (with face slices)", "-"),
    "rp": ("relative peak-to-peak Rp of Eq. 30, (P_n - P_m) / P_n", "-"),
}


@dataclass(frozen=True, kw_only=True, slots=True, eq=False)
class DesignTable:
    """One row per design: the inputs as given (their names carry their units) and the outputs
    of :data:`OUTPUT_COLUMNS` in SI; per-position curves optional (``lste`` [m],
    ``mesh_stiffness`` [N/m], one row per design)."""

    columns: dict[str, np.ndarray]
    inputs: tuple[str, ...] = ()
    pinion_angle: np.ndarray | None = None
    curves: dict[str, np.ndarray] = field(default_factory=dict)
    face_width: float | None = None  # [m] of the pair, for stiffness per unit width at the edges
    module: float | None = None  # [m] of the pair, for relief amounts and lengths at the edges

    @property
    def n_designs(self) -> int:
        """Number of designs (rows)."""
        return len(next(iter(self.columns.values())))

    def to_csv(self) -> str:
        """Tidy CSV in edge units (:func:`gearmesh.io.export.design_csv`)."""
        from ..io.export import design_csv

        return design_csv(self)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict in edge units (:func:`gearmesh.io.export.design_record`)."""
        from ..io.export import design_record

        return design_record(self)

    def to_dataframe(self) -> Any:
        """The table as a pandas DataFrame in edge units (needs pandas)."""
        from ..io.export import design_dataframe

        return design_dataframe(self)

    def _repr_html_(self) -> str:
        from ..io.html import design_table_html

        return design_table_html(self)

    def __repr__(self) -> str:
        return f"DesignTable({self.n_designs} designs; inputs {list(self.inputs)})"


def check_designs(pair: GearPair, arrays: dict[str, np.ndarray]) -> None:
    """Every design within the bounds a mesh run applies (the same schema fields)."""
    params = schema.SWEEP_PARAMETERS
    params["torque_Nm"].check_array(arrays["torque_Nm"], "torque_Nm")
    params["error_scale"].check_array(arrays["error_scale"], "error_scale")
    if "crowning" in arrays:
        params["crowning_um"].check_array(arrays["crowning"], "crowning", si=True)
        params["mesh_misalignment_um"].check_array(arrays["misalignment"], "misalignment", si=True)
    ln_max = max_relief_ln(pair)
    for name in ("pinion_cn", "gear_cn"):
        check_cn(arrays[name], pair.module, name.replace("pinion_", "").replace("gear_", ""))
    for name in ("pinion_ln", "gear_ln"):
        ln = params["ln"].check_array(arrays[name], "ln")
        if ln.max() > ln_max + 1e-12:
            raise InputError(
                f"ln = {ln.max():.4g} gives a relief longer than the active profile; allowed up to {ln_max:.4g}"
            )


def check_curves(n_designs: int, n_positions: int) -> None:
    """Refuse per-position curves (LSTE and mesh stiffness) of more than :data:`CURVE_LIMIT` bytes."""
    if n_designs * n_positions * 8 * 2 > CURVE_LIMIT:
        raise InputError(
            f"per-position curves for {n_designs} designs x {n_positions} positions need about "
            f"{n_designs * n_positions * 16 / 2**30:.3g} GiB; the limit is {CURVE_LIMIT / 2**30:.0f} GiB "
            "(ask for summaries only, or fewer designs or positions)"
        )


@dataclass(frozen=True, slots=True)
class _Designs:
    """The per-design inputs of a batch (one value per design each)."""

    cn_p: np.ndarray
    ln_p: np.ndarray
    cn_g: np.ndarray
    ln_g: np.ndarray
    scale: np.ndarray
    crowning: np.ndarray
    misalignment: np.ndarray

    def __getitem__(self, sl: slice) -> _Designs:
        return _Designs(*(getattr(self, f)[sl] for f in self.__slots__))  # type: ignore[attr-defined]

    @property
    def has_lead(self) -> bool:
        return bool(np.any(self.crowning != 0) or np.any(self.misalignment != 0))


@dataclass(frozen=True, slots=True)
class ReliefEvaluator:
    """Evaluates many (torque, relief, error scale) designs on one stiffness model.

    ``base`` are the deviations of the case that the relief adds to (spacing errors, root
    relief, tables ...), or None.
    """

    model: MeshModel
    base: ResolvedDeviations | None = None

    @property
    def pair(self) -> GearPair:
        """The gear pair of the model."""
        return self.model.pair

    def _base(self, s: np.ndarray, index: np.ndarray, z: np.ndarray | None = None) -> np.ndarray | None:
        """The case's own errors at (s, index, z); None without them."""
        return None if self.base is None else self.base.errors(s, index, z)

    def _errors(
        self, s: np.ndarray, z: np.ndarray | None, base: np.ndarray | None, d: _Designs
    ) -> np.ndarray:
        """Errors of every design (leading axis) at positions ``s`` (and face positions ``z``):
        the designs' tip relief and lead deviations plus ``scale`` times the case's ``base``."""
        pair = self.pair
        shape = (-1,) + (1,) * s.ndim
        a = [np.asarray(v, dtype=float).reshape(shape) for v in (d.cn_p, d.ln_p, d.cn_g, d.ln_g, d.scale)]
        e = np.zeros((len(d.cn_p),) + (1,) * s.ndim)
        if np.any(d.cn_p > 0):
            e = e + paper_tip_relief(pair, "pinion", a[0], a[1], s)
        if np.any(d.cn_g > 0):
            e = e + paper_tip_relief(pair, "gear", a[2], a[3], pair.line_of_action_length - s)
        if base is not None:
            e = e + a[4] * base
        if d.has_lead:
            if z is None:
                raise InputError("crowning and misalignment designs need face slices")
            b = pair.face_width
            zz = np.broadcast_to(z, s.shape)
            crown = d.crowning.reshape(shape)
            # both members crowned alike (parabolic): 2 C (2 z/b - 1)^2 on the pair
            e = e + 2.0 * crown * (2.0 * zz / b - 1.0) ** 2
            e = e + d.misalignment.reshape(shape) * (zz / b - 0.5)
        return e

    def evaluate(
        self,
        torque: np.ndarray,
        cn_p: np.ndarray,
        ln_p: np.ndarray,
        cn_g: np.ndarray | None = None,
        ln_g: np.ndarray | None = None,
        *,
        error_scale: np.ndarray | float = 1.0,
        crowning: np.ndarray | float = 0.0,
        misalignment: np.ndarray | float = 0.0,
        curves: bool = False,
        rp: bool = True,
        progress: Callable[[int, int], None] | None = None,
    ) -> DesignTable:
        """Summary of every design; arrays broadcast to one value per design.

        ``torque`` [N m], relief amounts ``cn`` and lengths ``ln`` (the paper's units) of pinion
        and gear, ``error_scale`` multiplying the base deviations, ``crowning`` [m] (parabolic, on
        both members) and ``misalignment`` [m] (the equivalent lead slope of the mesh; both need
        face slices). Designs are processed in chunks whose temporaries stay under
        :data:`MEMORY_BUDGET`.
        """
        cn_g = cn_p if cn_g is None else cn_g
        ln_g = ln_p if ln_g is None else ln_g
        arrays = np.broadcast_arrays(
            *(
                np.atleast_1d(np.asarray(a, dtype=float))
                for a in (torque, cn_p, ln_p, cn_g, ln_g, error_scale, crowning, misalignment)
            )
        )
        torque, cn_p, ln_p, cn_g, ln_g, scale, crown, mis = (np.ascontiguousarray(a) for a in arrays)
        check_designs(
            self.pair,
            {
                "torque_Nm": torque,
                "pinion_cn": cn_p,
                "gear_cn": cn_g,
                "pinion_ln": ln_p,
                "gear_ln": ln_g,
                "error_scale": scale,
                "crowning": crown,
                "misalignment": mis,
            },
        )
        designs = _Designs(
            cn_p=cn_p, ln_p=ln_p, cn_g=cn_g, ln_g=ln_g, scale=scale, crowning=crown, misalignment=mis
        )
        if designs.has_lead and self.model.grid.n_slices == 1:
            raise InputError("crowning and misalignment designs need face slices (n_face_slices > 1)")
        if self.model.coupling_length > 0:
            raise InputError("the batched studies solve uncoupled face slices; set coupling_length_mm = 0")
        d = len(torque)
        model = self.model
        p, n, nf = model.spring_stiffness.shape
        k = model.spring_stiffness.reshape(p, n * nf)
        s = model.grid.clipped_position(self.pair)
        z = model.grid.slice_z
        index = model.pair_index[..., None]
        force = torque / self.pair.pinion.base_radius
        events = model.events
        # springs of one design: its positions, and the path-end events of its corner check
        # (periods x slices events of slots x slices springs for a pair with face slices)
        springs = p * n * nf + events.k_approach.size + events.k_recess.size
        chunk = max(1, int(MEMORY_BUDGET // (springs * 8 * 10)))
        if curves:
            check_curves(d, p)
        cols: dict[str, np.ndarray] = {
            name: np.empty(d) for name in OUTPUT_COLUMNS if name not in ("rp", "face_load_factor")
        }
        cols["corner_approach"] = np.empty(d, dtype=bool)
        cols["corner_recess"] = np.empty(d, dtype=bool)
        if nf > 1:
            cols["face_load_factor"] = np.empty(d)
            share = model.grid.slice_share
        out_curves = {"lste": np.empty((d, p)), "mesh_stiffness": np.empty((d, p))} if curves else {}
        high = math.ceil(self.pair.contact_ratio - 1e-12)
        harm_idx = np.array([1, 2, 3]) * model.n_periods
        base_pos = self._base(s, index, z)
        event_bases = (
            self._base(events.arrive_s, events.arrive_index, events.arrive_z),
            self._base(events.s_approach, events.index_approach, events.z_approach),
            self._base(events.s_recess, events.index_recess, events.z_recess),
        )
        for lo in range(0, d, chunk):
            hi = min(d, lo + chunk)
            sl = slice(lo, hi)
            dd = designs[sl]
            e = self._errors(s, z, base_pos, dd)
            e = np.broadcast_to(e, (hi - lo, p, n, nf)).reshape(hi - lo, p, n * nf)
            delta, kmesh, ncon = solve_batch(k, e, force[sl, None], nf)
            cols["mesh_stiffness_mean"][sl] = kmesh.mean(axis=1)
            cols["mesh_stiffness_min"][sl] = kmesh.min(axis=1)
            cols["mesh_stiffness_max"][sl] = kmesh.max(axis=1)
            cols["mesh_stiffness_ptp"][sl] = np.ptp(kmesh, axis=1)
            cols["lste_mean"][sl] = delta.mean(axis=1)
            cols["lste_min"][sl] = delta.min(axis=1)
            cols["lste_max"][sl] = delta.max(axis=1)
            cols["lste_ptp"][sl] = np.ptp(delta, axis=1)
            _, amp, _ = span_spectrum(delta, model.n_periods)
            for i, h in enumerate(harm_idx):
                cols[f"lste_h{i + 1}"][sl] = amp[:, h] if h < amp.shape[1] else 0.0
            cols["higher_contact_fraction"][sl] = np.mean(ncon >= high, axis=1)
            if nf > 1:  # the face load distribution: spring loads summed over the pairs, per unit width
                load = k * np.maximum(delta[..., None] - e, 0.0)
                face = load.reshape(hi - lo, p, n, nf).sum(axis=2).mean(axis=1) / share
                cols["face_load_factor"][sl] = face.max(axis=1) / face.mean(axis=1)
            ma, mr = self._corner_margins(events, event_bases, force[sl], dd)
            cols["corner_approach"][sl] = ma < 0
            cols["corner_recess"][sl] = mr < 0
            cols["corner_margin"][sl] = np.minimum(ma, mr)
            if curves:
                out_curves["lste"][sl] = delta
                out_curves["mesh_stiffness"][sl] = kmesh
            if progress is not None:
                progress(hi, d)
        if rp:
            cols["rp"] = self._rp(torque, scale, cols["lste_ptp"], crown, mis)
        return DesignTable(
            columns=cols,
            pinion_angle=model.pinion_angle if curves else None,
            curves=out_curves,
            face_width=self.pair.face_width,
            module=self.pair.module,
        )

    def _rp(
        self, torque: np.ndarray, scale: np.ndarray, ptp: np.ndarray, crown: np.ndarray, mis: np.ndarray
    ) -> np.ndarray:
        """Rp (Eq. 30) of each design against the pair without tip relief at the same torque, errors
        and lead deviations."""
        keys = np.stack([torque, scale, crown, mis], axis=1)
        uniq, inv = np.unique(keys, axis=0, return_inverse=True)
        zeros = np.zeros(len(uniq))
        ref = self.evaluate(
            uniq[:, 0],
            zeros,
            zeros,
            error_scale=uniq[:, 1],
            crowning=uniq[:, 2],
            misalignment=uniq[:, 3],
            rp=False,
        ).columns["lste_ptp"]
        pn = ref[inv.ravel()]
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(pn > 0, (pn - ptp) / pn, 0.0)

    def _corner_margins(
        self,
        ev: PathEvents,
        bases: tuple[np.ndarray | None, np.ndarray | None, np.ndarray | None],
        force: np.ndarray,
        d: _Designs,
    ) -> tuple[np.ndarray, np.ndarray]:
        """Smallest approach and recess margins [m] of each design over the span's events."""
        e_arrive = self._errors(ev.arrive_s, ev.arrive_z, bases[0], d)
        e_a = self._errors(ev.s_approach, ev.z_approach, bases[1], d)
        e_r = self._errors(ev.s_recess, ev.z_recess, bases[2], d)
        e_r = np.broadcast_to(e_r, (len(d.cn_p), *ev.s_recess.shape))
        f = force[:, None]
        d_a, _, _ = solve_batch(ev.k_approach, e_a, f)
        d_r, _, _ = solve_batch(ev.k_recess, e_r, f)
        cols = np.broadcast_to(ev.leave_col[None, :, None], (*e_r.shape[:2], 1))
        leave = np.take_along_axis(e_r, cols, axis=-1)[..., 0]
        return (e_arrive - d_a).min(axis=1), (leave - d_r).min(axis=1)


def evaluator(
    pair: GearPair,
    n_positions: int = 200,
    options: StiffnessOptions = DEFAULT_OPTIONS,
    *,
    n_periods: int = 1,
    cracks: Sequence[ToothCrack] = (),
    base: PairDeviations | None = None,
    n_face_slices: int | None = None,
) -> ReliefEvaluator:
    """A :class:`ReliefEvaluator` for ``pair`` (stiffness computed here, once)."""
    n_face_slices = face_slices(pair, n_face_slices, lead=base is not None and base.has_lead)
    model = MeshModel.build(
        pair, n_positions, options, n_periods=n_periods, cracks=cracks, n_face_slices=n_face_slices
    )
    return ReliefEvaluator(model=model, base=base.resolve(pair) if base is not None else None)
