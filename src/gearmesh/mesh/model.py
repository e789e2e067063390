"""The mesh model: spring stiffness over the contact grid, computed once, and the loaded solve.

Each spring of the contact grid (a face slice of a tooth pair at a position) has the stiffness
of its tooth pair (Chen & Shao 2013, Eq. 24, by the models of the ``StiffnessOptions``) in the
share of its slice's width, and the composite error of its pair at its contact (Eq. 23). Under
the pinion torque ``T`` the normal force ``F = T / rb1`` is shared by the exact kernel of
:mod:`gearmesh.mesh.kernel`. Then

* pair deflection ``delta_j = delta - e_j``; springs with ``delta_j <= 0`` carry nothing (Eq. 4);
* load sharing factor of a pair ``Lsf_j = sum over its slices K delta / F`` (Eq. 22);
* mesh stiffness ``K = F / max delta_j`` (Eq. 6, 21): the paper's definition, the secant
  stiffness of the most deflected spring; the tangent stiffness ``sum K_j`` over the springs in
  contact is given beside it;
* LSTE ``= F/K + Ep_i + Eg_i = delta`` for the most deflected pair ``i`` (Eq. 26-27) [m along
  the line of action].

With all errors equal this reduces to ``K = sum K_j`` and ``Lsf_j = K_j / sum K`` (Eq. 11-12).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from functools import cached_property, partial
from typing import Any

import numpy as np

from .. import schema
from ..deviations import PairDeviations, ResolvedDeviations, ToothCrack, tooth_numbers
from ..errors import InputError, warn
from ..geometry import GearPair
from ..stiffness import DEFAULT_OPTIONS, StiffnessOptions, contact_model, tooth_model
from .corner import PathEvents, corner_contact, path_events
from .grid import ContactGrid
from .kernel import solve_coupled, solve_load_sharing
from .result import CornerContact, CrackEffect, MeshResult

__all__ = ["MeshModel", "crack_effect", "mesh_cycle", "pair_stiffness_at"]

StiffnessFunction = Callable[[np.ndarray, np.ndarray], np.ndarray]


def pair_stiffness_at(
    pair: GearPair,
    options: StiffnessOptions,
    cracks: Sequence[ToothCrack],
    s: np.ndarray,
    index: np.ndarray,
    share: float | np.ndarray = 1.0,
    face: tuple[float, float] = (0.0, 1.0),
) -> np.ndarray:
    """Stiffness [N/m] of the tooth pairs ``index`` at LOA positions ``s``, cracked teeth included.

    ``share`` is the face slice's share of the face width and ``face`` its extent (fractions);
    healthy teeth scale with the share, a cracked tooth is integrated over its slice.
    """
    width = pair.face_width
    tm = tooth_model(options)
    roll1, roll2 = pair.roll_angles(s)
    c1 = tm.total_compliance(pair.pinion, roll1, width)
    c2 = tm.total_compliance(pair.gear, roll2, width)
    if np.any(share != 1.0):
        c1 = c1 / share
        c2 = c2 / share
    for c in cracks:
        if c.crack.is_null:  # CRACK(0, ., 0, .) is the healthy tooth, exactly
            continue
        gear, comp, roll = (pair.pinion, c1, roll1) if c.member == "pinion" else (pair.gear, c2, roll2)
        mask = np.broadcast_to(index % gear.n_teeth + 1 == c.tooth, np.shape(roll))
        if mask.any():
            comp[mask] = tm.total_compliance(
                gear, np.asarray(roll)[mask], width * float(share), crack=c.crack, face=face
            )
    ch = contact_model(options).compliance(pair, s, width)
    if np.any(share != 1.0):
        ch = ch / share
    return 1.0 / (c1 + c2 + ch)


def _spring_stiffness(
    pair: GearPair, options: StiffnessOptions, cracks: Sequence[ToothCrack], grid: ContactGrid
) -> np.ndarray:
    """Stiffness of every spring (P, N, S) [N/m]; 0 outside the path."""
    s = grid.clipped_position(pair)
    index = grid.pair_index
    share = grid.slice_share
    active = [c for c in cracks if not c.crack.is_null]
    if grid.uniform_slices and not active:
        k = pair_stiffness_at(pair, options, (), s[..., 0], index)
        k = np.where(grid.in_path[..., 0], k, 0.0)
        return k[..., None] if grid.n_slices == 1 else k[..., None] * share
    if not active:  # helical, healthy: every spring at its own position, one vectorised call
        k = pair_stiffness_at(pair, options, (), s, index[..., None], share)
        return np.where(grid.in_path, k * _coverage(grid), 0.0)
    out = np.empty(s.shape)
    for j in range(grid.n_slices):  # a loop over face slices only for cracked teeth (few slices)
        out[..., j] = pair_stiffness_at(
            pair,
            options,
            active,
            s[..., j],
            index,
            share[j],
            (float(grid.slice_face[j, 0]), float(grid.slice_face[j, 1])),
        )
    return np.where(grid.in_path, out * _coverage(grid), 0.0)


def _coverage(grid: ContactGrid) -> np.ndarray | float:
    return 1.0 if grid.coverage is None else grid.coverage


@dataclass(frozen=True, kw_only=True, eq=False, repr=False)
class MeshModel:
    """Spring stiffness over a contact grid, computed once and reused.

    Build with :meth:`build` (the stiffness models of ``options``) or :meth:`from_stiffness`
    (a pair stiffness given by the user); :meth:`solve` then costs only the load sharing, so a
    new torque or new errors reuse the stiffness.
    """

    pair: GearPair
    options: StiffnessOptions
    grid: ContactGrid
    spring_stiffness: np.ndarray = field(repr=False)
    cracks: tuple[ToothCrack, ...] = ()
    source: str = "model"
    stiffness_at: StiffnessFunction = field(repr=False, default=None)  # type: ignore[assignment]
    coupling_length: float = 0.0

    # --- construction ------------------------------------------------------------------------
    @classmethod
    def build(
        cls,
        pair: GearPair,
        n_positions: int = 400,
        options: StiffnessOptions = DEFAULT_OPTIONS,
        *,
        n_periods: int = 1,
        pinion_angle: np.ndarray | None = None,
        cracks: Sequence[ToothCrack] = (),
        n_face_slices: int | None = None,
        coupling_length: float = 0.0,
    ) -> MeshModel:
        """Stiffness over ``n_periods`` mesh periods sampled at ``n_positions`` per period.

        Pinion angle 0 is the instant the pair of pinion tooth 1 and gear tooth 1 enters the
        path of contact at its start; the samples are ``k * period / n_positions`` (the end of
        the span is excluded, so the samples tile periodic results). Give ``pinion_angle``
        [rad] to choose them yourself. ``cracks`` puts root cracks on chosen teeth; the pairs
        they take part in get the cracked tooth stiffness (Eq. 25 over slices).
        ``n_face_slices`` cuts each tooth pair into springs along the face width (None: 1 for
        spur pairs, 30 for helical ones; lead deviations of a spur pair need more than one).
        ``coupling_length`` [m] couples the face slices of a tooth elastically
        (:func:`~gearmesh.mesh.kernel.coupled_stiffness`; 0, the default, leaves them independent).
        """
        cracks = tuple(cracks)
        for c in cracks:
            c.check(pair, options)
        tm = tooth_model(options)
        tm.check(pair.pinion, "pinion")
        tm.check(pair.gear, "gear")
        grid = ContactGrid.build(
            pair, n_positions, n_periods=n_periods, pinion_angle=pinion_angle, n_slices=n_face_slices
        )
        k = _spring_stiffness(pair, options, cracks, grid)
        k.setflags(write=False)
        coupling_length = schema.pair.COUPLING_LENGTH.check(coupling_length)
        return cls(
            pair=pair,
            options=options,
            grid=grid,
            spring_stiffness=k,
            cracks=cracks,
            source=options.tooth_model,
            stiffness_at=partial(pair_stiffness_at, pair, options, cracks),
            coupling_length=coupling_length,
        )

    @classmethod
    def from_stiffness(
        cls,
        pair: GearPair,
        stiffness: Callable[[np.ndarray], np.ndarray] | tuple[Any, Any],
        n_positions: int = 400,
        *,
        n_periods: int = 1,
        pinion_angle: np.ndarray | None = None,
        n_face_slices: int | None = None,
        source: str = "user",
    ) -> MeshModel:
        """A mesh model from a tooth-pair stiffness given by the user (measured, FE, another code).

        ``stiffness`` is either a function ``K(s)`` [N/m] of the contact position ``s`` [m]
        along the line of action (from T1, as :attr:`GearPair.path`), applied to every tooth
        pair, or a table ``(s, K)`` of positions [m] and stiffness [N/m] that covers the path of
        contact and is interpolated linearly. The geometry of ``pair`` places the pairs along
        the path; errors and reliefs are given to :meth:`solve` as usual, and the same load
        sharing solves it.

        Examples
        --------
        >>> from gearmesh import preset
        >>> pair = preset("chen-shao-2013-model-1").pair
        >>> model = MeshModel.from_stiffness(pair, lambda s: 3e8 + 0 * s, n_positions=50)
        >>> res = model.solve(100.0)
        >>> round(float(res.mesh_stiffness.min()) / 3e8, 6), round(float(res.mesh_stiffness.max()) / 3e8, 6)
        (1.0, 2.0)
        """
        fn = _stiffness_function(pair, stiffness)
        grid = ContactGrid.build(
            pair, n_positions, n_periods=n_periods, pinion_angle=pinion_angle, n_slices=n_face_slices
        )
        s = grid.clipped_position(pair)[..., 0]

        def at(s_: np.ndarray, _index: np.ndarray) -> np.ndarray:
            return fn(s_)

        k = np.where(grid.in_path[..., 0], at(s, grid.pair_index), 0.0)
        k = (k[..., None] * grid.slice_share).copy()
        k.setflags(write=False)
        return cls(
            pair=pair, options=DEFAULT_OPTIONS, grid=grid, spring_stiffness=k, source=source, stiffness_at=at
        )

    def healthy(self) -> MeshModel:
        """The same grid and options with every tooth healthy (the comparison of a cracked pair)."""
        if not self.cracks:
            return self
        k = _spring_stiffness(self.pair, self.options, (), self.grid)
        k.setflags(write=False)
        return replace(
            self,
            spring_stiffness=k,
            cracks=(),
            stiffness_at=partial(pair_stiffness_at, self.pair, self.options, ()),
        )

    # --- views --------------------------------------------------------------------------------
    @property
    def pinion_angle(self) -> np.ndarray:
        """Pinion angles of the positions (P,) [rad]."""
        return self.grid.pinion_angle

    @property
    def pair_index(self) -> np.ndarray:
        """Pair index of each slot (P, N)."""
        return self.grid.pair_index

    @property
    def contact_position(self) -> np.ndarray:
        """Contact position of each slot (P, N) [m] (first face slice)."""
        return self.grid.contact_position[..., 0]

    @property
    def in_path(self) -> np.ndarray:
        """Slots in the path of contact (P, N)."""
        return np.asarray(self.grid.in_path.any(axis=-1))

    @property
    def pair_stiffness(self) -> np.ndarray:
        """Stiffness of each tooth pair slot (P, N) [N/m], the sum over its face slices."""
        k = self.spring_stiffness
        return k[..., 0] if k.shape[-1] == 1 else k.sum(axis=-1)

    @property
    def n_periods(self) -> int:
        """Mesh periods spanned."""
        return self.grid.n_periods

    @property
    def n_positions(self) -> int:
        """Number of positions."""
        return self.grid.n_positions

    def __repr__(self) -> str:
        return f"MeshModel({self.source}, {self.grid!r}, cracks={len(self.cracks)})"

    def _repr_html_(self) -> str:
        """The notebook summary (:func:`gearmesh.io.html.mesh_model_html`)."""
        from ..io.html import mesh_model_html

        return mesh_model_html(self)

    # --- solving ------------------------------------------------------------------------------
    def spring_errors(self, devs: ResolvedDeviations) -> np.ndarray:
        """Composite error of every spring (P, N, S) [m] (Eq. 23), lead deviations at each slice."""
        s = self.grid.clipped_position(self.pair)
        if devs.has_lead and self.grid.n_slices == 1:
            warn(
                "lead deviations and misalignment need face slices; with one slice they are evaluated at mid-face"
            )
        e = devs.errors(s, self.grid.pair_index[..., None], self.grid.slice_z)
        return np.broadcast_to(e, s.shape)

    def solve(
        self,
        torque: float,
        errors: np.ndarray | None = None,
        label: str = "",
        deviations: PairDeviations | ResolvedDeviations | None = None,
    ) -> MeshResult:
        """Load sharing, mesh stiffness and LSTE under pinion ``torque`` [N m].

        Give the tooth deviations either as ``deviations`` (profile modifications and per-tooth
        errors, :mod:`gearmesh.deviations`) or directly as ``errors`` [m], shape
        ``(n_positions, n_slots)`` or ``(n_positions, n_slots, n_face_slices)``: the composite
        error of each pair slot (or spring) at each position (Eq. 23). Neither means ideal
        teeth. Corner contact is checked only with ``deviations`` or ideal teeth, since raw
        ``errors`` say nothing about the path ends.
        """
        torque = schema.pair.TORQUE.check(torque)
        force = torque / self.pair.pinion.base_radius
        k3 = self.spring_stiffness
        shape = k3.shape
        if errors is not None and deviations is not None:
            raise InputError("give errors or deviations, not both")
        devs = deviations.resolve(self.pair) if isinstance(deviations, PairDeviations) else deviations
        if devs is not None:
            e3 = self.spring_errors(devs)
        elif errors is None:
            e3 = np.zeros(shape)
        else:
            e = np.asarray(errors, dtype=float)
            if e.shape == shape[:2]:
                e3 = np.broadcast_to(e[..., None], shape)
            elif e.shape == shape:
                e3 = e
            else:
                raise InputError(
                    f"errors must have shape {shape[:2]} (positions, pair slots) or {shape}, got {e.shape}"
                )
        p, n, nf = shape
        if self.coupling_length > 0 and nf > 1:
            dz = float(self.grid.slice_share[0]) * self.pair.face_width
            ls = solve_coupled(k3, e3, force, self.coupling_length, dz)
        else:
            ls = solve_load_sharing(k3.reshape(p, n * nf), e3.reshape(p, n * nf), force)
        defl = ls.deflection.reshape(shape)
        load = ls.load.reshape(shape)
        contact3 = ls.in_contact.reshape(shape)
        if nf == 1:
            pair_defl, pair_load, in_contact, pair_err = (
                defl[..., 0],
                load[..., 0],
                contact3[..., 0],
                e3[..., 0],
            )
        else:
            pair_defl, pair_load, in_contact = (
                defl.max(axis=-1),
                load.sum(axis=-1),
                np.asarray(contact3.any(axis=-1)),
            )
            pair_err = np.min(np.where(self.grid.in_path, e3, np.inf), axis=-1)
            pair_err = np.where(np.isfinite(pair_err), pair_err, e3[..., 0])
            # the deflection of a pair is also evaluated at the two face ends, where an uneven
            # load is largest, half a slice beyond the outer slice centres
            end_defl, end_load = self._face_ends(k3, e3, ls.approach, devs)
            pair_defl = np.maximum(pair_defl, end_defl.max(axis=-1))
        max_defl = pair_defl.max(axis=-1)
        corner = self._corner(force, devs) if errors is None else CornerContact.none()
        teeth = tooth_numbers(self.pair, self.grid.pair_index)
        return MeshResult(
            pair=self.pair,
            options=self.options,
            grid=self.grid,
            pinion_angle=self.grid.pinion_angle,
            contact_position=self.contact_position,
            pair_index=self.grid.pair_index,
            in_path=self.in_path,
            pair_stiffness=self.pair_stiffness,
            errors=pair_err,
            torque=torque,
            force=force,
            lste=ls.approach,
            deflection=pair_defl,
            load_sharing=pair_load / force,
            mesh_stiffness=force / max_defl,
            tangent_stiffness=np.sum(np.where(ls.in_contact, k3.reshape(p, n * nf), 0.0), axis=-1),
            pairs_in_contact=in_contact.sum(axis=-1),
            in_contact=in_contact,
            pinion_tooth=teeth[0],
            gear_tooth=teeth[1],
            corner_contact=corner,
            n_periods=self.grid.n_periods,
            spring_stiffness=k3,
            spring_errors=e3,
            spring_load=load,
            face_end_load=None if nf == 1 else end_load,
            misalignment=0.0 if devs is None else float(devs.misalignment),
            label=label,
        )

    def _face_ends(
        self, k3: np.ndarray, e3: np.ndarray, delta: np.ndarray, devs: ResolvedDeviations | None
    ) -> tuple[np.ndarray, np.ndarray]:
        """Deflection [m] and load per unit face width [N/m] of every pair at faces A and B (P, N, 2).

        The errors there come from the deviations at the face ends (with raw errors: extrapolated
        from the two outer slices), the stiffness per unit width from the pair stiffness at the end
        point's own contact position; an end counts where it lies in the path and its outer slice
        is loaded.
        """
        g = self.grid
        b = self.pair.face_width
        s_end, inside = self.face_end_points(k3)
        if devs is not None:
            e_end = devs.errors(s_end, g.pair_index[..., None], np.array([0.0, b]))
        else:
            e_end = np.stack(
                [1.5 * e3[..., 0] - 0.5 * e3[..., 1], 1.5 * e3[..., -1] - 0.5 * e3[..., -2]], axis=-1
            )
        # the stiffness per unit face width at the end point itself (not at the outer slice's centre)
        k_per_width = np.where(inside, self.stiffness_at(s_end, g.pair_index[..., None]) / b, 0.0)
        defl = np.where(inside, np.maximum(delta[:, None, None] - e_end, 0.0), 0.0)
        return defl, k_per_width * defl

    def face_end_points(self, k3: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Where the face ends A and B of every pair are checked (:meth:`solve`): their LOA
        positions clipped onto the path [m] and whether each counts, both (P, N, 2).

        An end lies half a slice beyond its outer slice's centre along the contact line; it
        counts where it lies in the path and its outer slice has stiffness (``k3``, the model's
        spring stiffness by default).
        """
        g = self.grid
        k3 = self.spring_stiffness if k3 is None else k3
        b = self.pair.face_width
        path = self.pair.path
        outer = [0, g.n_slices - 1]
        h = 0.5 * g.slice_share[outer] * b * (self.pair.stagger if g.coverage is not None else 0.0)
        s_end = g.contact_position[..., outer] + np.array([h[0], -h[1]])
        inside = (s_end >= path.start) & (s_end <= path.end) & (k3[..., outer] > 0)
        return np.clip(s_end, path.start, path.end), inside

    def _corner(self, force: float, devs: ResolvedDeviations | None) -> CornerContact:
        return corner_contact(self, force, devs)

    @cached_property
    def events(self) -> PathEvents:
        """The springs at the path-end instants (:func:`~gearmesh.mesh.corner.path_events`),
        computed once: they depend on the stiffness, not on the load or the errors."""
        return path_events(self)


def _stiffness_function(
    pair: GearPair, stiffness: Callable[[np.ndarray], np.ndarray] | tuple[Any, Any]
) -> Callable[[np.ndarray], np.ndarray]:
    path = pair.path
    if callable(stiffness):
        fn = stiffness
    else:
        try:
            s_tab, k_tab = (np.asarray(a, dtype=float) for a in stiffness)
        except (TypeError, ValueError):
            raise InputError("stiffness must be a function K(s) or a table (s [m], K [N/m])") from None
        if s_tab.ndim != 1 or s_tab.shape != k_tab.shape or len(s_tab) < 2:
            raise InputError("a stiffness table needs two 1-D arrays (s [m], K [N/m]) of equal length >= 2")
        if not (np.all(np.isfinite(s_tab)) and np.all(np.isfinite(k_tab))) or np.any(np.diff(s_tab) <= 0):
            raise InputError("a stiffness table needs finite values with strictly increasing positions s")
        tol = 1e-9 * path.base_pitch
        if s_tab[0] > path.start + tol or s_tab[-1] < path.end - tol:
            raise InputError(
                f"the stiffness table covers s = {s_tab[0] * 1e3:.6g}..{s_tab[-1] * 1e3:.6g} mm; the path of "
                f"contact runs {path.start * 1e3:.6g}..{path.end * 1e3:.6g} mm from T1"
            )

        def fn(s: np.ndarray) -> np.ndarray:
            return np.interp(s, s_tab, k_tab)

    probe = np.linspace(path.start, path.end, 33)
    values = np.asarray(fn(probe), dtype=float)
    if values.shape != probe.shape or not np.all(np.isfinite(values)) or np.any(values <= 0):
        raise InputError("the pair stiffness must be finite and > 0 along the whole path of contact [N/m]")

    def checked(s: np.ndarray) -> np.ndarray:
        k = np.asarray(fn(np.asarray(s, dtype=float)), dtype=float)
        if k.shape != np.shape(s) or not np.all(np.isfinite(k)) or np.any(k <= 0):
            raise InputError("the pair stiffness function returned a value that is not finite and > 0")
        return k

    return checked


def mesh_cycle(
    pair: GearPair,
    torque: float,
    n_positions: int = 400,
    options: StiffnessOptions = DEFAULT_OPTIONS,
    errors: np.ndarray | None = None,
) -> MeshResult:
    """One mesh period of ``pair`` under pinion ``torque`` [N m].

    Examples
    --------
    >>> from gearmesh.presets import preset
    >>> res = mesh_cycle(preset("chen-shao-2013-model-1").pair, torque=150.0, n_positions=100)
    >>> int(res.pairs_in_contact.min()), int(res.pairs_in_contact.max())
    (1, 2)
    """
    return MeshModel.build(pair, n_positions, options).solve(torque, errors)


def crack_effect(healthy: MeshResult, cracked: MeshResult, cracks: Sequence[ToothCrack]) -> CrackEffect:
    """How a crack changes the mesh; the two results must cover the same positions.

    Compares, over the positions where a cracked tooth is in the path of contact: the stiffness
    of the pairs with a cracked tooth, the mesh stiffness, the length of the zones with the
    higher number of pairs in contact, and the LSTE (:class:`CrackEffect`).
    """
    import math

    if healthy.pinion_angle.shape != cracked.pinion_angle.shape or not np.array_equal(
        healthy.pinion_angle, cracked.pinion_angle
    ):
        raise InputError("healthy and cracked results must cover the same pinion angles")
    cracked_pair = np.zeros(cracked.in_path.shape, dtype=bool)
    for c in cracks:
        teeth = cracked.pinion_tooth if c.member == "pinion" else cracked.gear_tooth
        cracked_pair |= (teeth == c.tooth) & cracked.in_path
    engaged = np.asarray(cracked_pair.any(axis=1))
    if not engaged.any():
        raise InputError("no cracked tooth is in mesh over the analysed span; analyse a full revolution")
    step = float(np.mean(np.diff(cracked.pinion_angle))) if cracked.n_positions > 1 else 0.0
    return CrackEffect(
        healthy=healthy,
        cracked=cracked,
        engaged=engaged,
        cracked_pair=cracked_pair,
        multi_pair=math.ceil(cracked.pair.contact_ratio - 1e-12),
        angle_step=step,
    )
