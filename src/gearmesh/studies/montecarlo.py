"""Monte Carlo tolerance studies: many gear pairs drawn within an ISO 1328-1 class, on one stiffness model.

A real gear is never the nominal gear. Each *sample* here is the case's gear pair with per-tooth
deviations of both members drawn within a flank tolerance class (single and cumulative pitch,
profile slope and form; :mod:`gearmesh.deviations.iso1328`), loaded by the case's torque and
evaluated over the hunting period (every tooth pair meets) or a revolution:

* the spring stiffness is computed once (:class:`~gearmesh.mesh.MeshModel`) and reused by every
  sample; only the errors change (Chen & Shao 2013, Eq. 23);
* the errors of a block of samples are one array and their load sharing is solved at once
  (:func:`~gearmesh.mesh.solve_batch`, the kernel of every study);
* each sample gives the LSTE peak-to-peak and mean, its amplitude once per pinion revolution,
  at mesh orders 1-3 and the largest sideband of each (shaft orders of either member), the
  smallest and the mean mesh stiffness (Eq. 21), and corner contact at the exact path-end
  instants (:data:`SAMPLE_COLUMNS`).

Determinism: sample ``i`` draws from ``SeedSequence(seed, spawn_key=(i,))``, and samples are
evaluated in blocks of :attr:`ToleranceStudy.block` aligned on multiples of the block size, so
the result of sample ``i`` depends on the inputs and ``i`` only: bitwise the same whatever the
chunking, the number of workers or the order in which chunks finish (on machines of the same
kind; another CPU or NumPy build may round differently).

:class:`RobustEvaluator` evaluates relief designs under one fixed set of samples, for
:func:`gearmesh.studies.optimise_relief` with ``robust=...``. The distributed engine that runs a
study over many workers is :mod:`gearmesh.studies.distributed` (needs the ``dask`` extra).
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import schema
from ..deviations import (
    MemberDeviations,
    PairDeviations,
    ResolvedDeviations,
    ToothCrack,
    iso1328_tolerances,
    paper_tip_relief,
    span_periods,
)
from ..deviations.iso1328 import DeviationSamples, sample_deviations
from ..errors import InputError
from ..geometry import GearPair
from ..mesh import MeshModel, PathEvents, check_size, face_slices, solve_batch, span_spectrum
from ..stiffness import DEFAULT_OPTIONS, StiffnessOptions

__all__ = [
    "DYNAMIC_COLUMNS",
    "SAMPLE_COLUMNS",
    "MonteCarloSpec",
    "RobustEvaluator",
    "ToleranceStudy",
    "percentile_summary",
    "tolerance_study",
]

_MC = schema.montecarlo
BLOCK_BUDGET = 64 * 2**20  # bytes of temporaries of one block of samples
BLOCK_MAX = 64  # samples per block at most
ROBUST_BUDGET = 256 * 2**20  # bytes of temporaries per chunk of robust evaluations
ROBUST_SAMPLE_LIMIT = 2**30  # bytes of the robust evaluator's precomputed sample errors

# output columns of one sample: name -> (meaning, SI unit)
SAMPLE_COLUMNS: dict[str, tuple[str, str]] = {
    "lste_ptp": ("peak-to-peak of the LSTE over the span", "m"),
    "lste_mean": ("mean LSTE", "m"),
    "lste_rev1": ("LSTE amplitude once per pinion revolution", "m"),
    "lste_h1": ("LSTE amplitude at mesh order 1", "m"),
    "lste_h2": ("LSTE amplitude at mesh order 2", "m"),
    "lste_h3": ("LSTE amplitude at mesh order 3", "m"),
    "lste_sb1": ("largest LSTE sideband of mesh order 1 (1..J shaft orders of either member)", "m"),
    "lste_sb2": ("largest LSTE sideband of mesh order 2", "m"),
    "lste_sb3": ("largest LSTE sideband of mesh order 3", "m"),
    "mesh_stiffness_min": ("smallest mesh stiffness (Eq. 21)", "N/m"),
    "mesh_stiffness_mean": ("mean mesh stiffness (Eq. 21)", "N/m"),
    "corner_approach": ("corner contact at the approach end (0/1)", "-"),
    "corner_recess": ("corner contact at the recess end (0/1)", "-"),
    "corner_margin": ("smallest error minus approach at the path ends; negative is corner contact", "m"),
}
BOOLEAN_COLUMNS = ("corner_approach", "corner_recess")
# output columns of a study with a speed (``speed_rpm``), filled by gearmesh.dynamics.tolerance
# (this package does not import the dynamics): name -> (meaning, SI unit)
DYNAMIC_COLUMNS: dict[str, tuple[str, str]] = {
    "dynamic_factor": (
        "dynamic factor Kv: largest dynamic mesh force over the static mesh force at speed_rpm "
        "(gearmesh.dynamics.respond)",
        "-",
    ),
    "contact_loss_fraction": ("fraction of the recorded time without drive-flank contact at speed_rpm", "-"),
    "dynamic_unsteady": (
        "1 where the response did not reach its periodic steady state in the integrated periods "
        "(the last recorded spans are reported, as gearmesh.dynamics.respond does with a warning), else 0",
        "-",
    ),
}


@dataclass(frozen=True, kw_only=True, slots=True)
class MonteCarloSpec:
    """A typed ``[montecarlo]`` (every field declared in :data:`gearmesh.schema.MONTECARLO`).

    ``tolerance_class`` None means not given (a study needs one); ``chunk_size`` None sizes the
    tasks to about a second of work; ``speed`` [rad/s] (``speed_rpm`` in the table) None means no
    dynamic factor (:mod:`gearmesh.dynamics.tolerance` computes it when given).
    """

    tolerance_class: int | None = None
    samples: int = 1000
    seed: int = 0
    distribution: str = "uniform"
    span: str = "hunting"
    positions: int = 64
    sidebands: int = 3
    chunk_size: int | None = None
    percentile: float = 90.0
    robust_samples: int = 64
    speed: float | None = None

    def __post_init__(self) -> None:
        for f in _MC.MONTECARLO.fields:
            value = getattr(self, f.name)
            if value is not None:
                object.__setattr__(self, f.name, f.check(value))

    def required_class(self, how: str = "--tolerance-class Q or [montecarlo] tolerance_class") -> int:
        """The tolerance class, or an error naming how to give it."""
        if self.tolerance_class is None:
            raise InputError(f"a tolerance class is required: give {how} (0 to 11)")
        return self.tolerance_class


_DRAWN = (
    "position",
    "profile_slope",
    "profile_form",
    "form_phase",
    "helix_slope",
    "helix_form",
    "helix_form_phase",
)


def _no_errors(deviations: PairDeviations | None) -> None:
    """Refuse the case's own per-tooth errors: the study draws them."""
    if deviations is None:
        return
    for member in ("pinion", "gear"):
        md = getattr(deviations, member)
        if md is None:
            continue
        given = [k for k in _DRAWN if getattr(md, k) is not None]
        if given or md.tables:
            what = ", ".join(given + (["table"] if md.tables else []))
            raise InputError(
                f"a tolerance study draws the per-tooth errors: remove the case's [errors.{member}] ({what}); "
                "its tip and root relief, lead modifications and misalignment are kept"
            )


def _harmonic_bins(pair: GearPair, n_periods: int, n_total: int, sidebands: int) -> dict[str, Any]:
    """FFT bins of the LSTE over ``n_periods`` mesh periods: per revolution, mesh orders, sidebands."""
    z1, z2 = pair.pinion.n_teeth, pair.gear.n_teeth
    shaft = [n_periods // z for z in (z1, z2) if n_periods % z == 0]
    n_bins = n_total // 2 + 1
    top = 3 * n_periods + sidebands * max(shaft, default=0)
    if top >= n_total // 2 + (n_total % 2):
        per = n_total // n_periods
        need = 2 * (3 * n_periods + sidebands * max(shaft, default=0)) // n_periods + 1
        raise InputError(
            f"positions = {per} per mesh period cannot resolve mesh order 3 and its {sidebands} sidebands; "
            f"give at least {need}"
        )
    sb = {}
    for h in (1, 2, 3):
        idx = sorted(
            {h * n_periods + sgn * j * b for b in shaft for j in range(1, sidebands + 1) for sgn in (-1, 1)}
        )
        sb[h] = np.array([i for i in idx if 0 < i < n_bins], dtype=np.int64)
    rev1 = n_periods // z1 if n_periods % z1 == 0 else None
    return {"h": [h * n_periods for h in (1, 2, 3)], "sb": sb, "rev1": rev1}


def _block_size(n_rows: int, n_springs: int) -> int:
    """Samples per block: a power of two, at most :data:`BLOCK_MAX`, temporaries within the budget."""
    fit = max(1, BLOCK_BUDGET // (n_rows * n_springs * 8 * 16))
    return int(min(BLOCK_MAX, 2 ** int(math.log2(fit))))


def summaries(
    model: MeshModel,
    events: PathEvents,
    bins: Mapping[str, Any],
    force: np.ndarray,
    e_grid: np.ndarray,
    e_arrive: np.ndarray,
    e_approach: np.ndarray,
    e_recess: np.ndarray,
    keys: Sequence[str] | None = None,
    *,
    ends: tuple[np.ndarray, np.ndarray] | None = None,
) -> dict[str, np.ndarray]:
    """The columns of :data:`SAMPLE_COLUMNS` for rows of errors (one row per sample or design).

    ``force`` (R,) [N]; ``e_grid`` (R, P, N, S) [m] at the springs of ``model``; ``e_arrive`` (R, E)
    at the arriving contact, ``e_approach`` (R, E, J) and ``e_recess`` (R, E, J0) at the springs of
    the path-end instants of ``events`` (the leaving spring at ``events.leave_col``). ``ends``, for
    a model with face slices, is ``(inside, e_end)``: which face ends count (P, N, 2) and the errors
    there (R, P, N, 2) (:meth:`~gearmesh.mesh.MeshModel.face_end_points`); the mesh stiffness then
    takes the deflection at the face ends into account as :meth:`~gearmesh.mesh.MeshModel.solve`
    does. ``keys`` limits the output (all by default).
    """
    p, n, nf = model.spring_stiffness.shape
    rows = len(force)
    k = model.spring_stiffness.reshape(p, n * nf)
    e = np.broadcast_to(e_grid, (rows, p, n, nf)).reshape(rows, p, n * nf)
    delta, kmesh, _ = solve_batch(k, e, force[:, None], nf)
    if ends is not None:
        # the most deflected point may be a face end, half a slice beyond the outer slice centres
        inside, e_end = ends
        d_end = np.max(np.where(inside, delta[:, :, None, None] - e_end, -np.inf), axis=(2, 3))
        f = force[:, None]
        with np.errstate(divide="ignore"):
            kmesh = np.where(d_end > f / kmesh, f / d_end, kmesh)
    want = set(SAMPLE_COLUMNS if keys is None else keys)
    out: dict[str, np.ndarray] = {}
    if "lste_ptp" in want:
        out["lste_ptp"] = np.ptp(delta, axis=1)
    if "lste_mean" in want:
        out["lste_mean"] = delta.mean(axis=1)
    if want & {"lste_rev1", "lste_h1", "lste_h2", "lste_h3", "lste_sb1", "lste_sb2", "lste_sb3"}:
        _, amp, _ = span_spectrum(delta, model.n_periods)
        rev1 = bins["rev1"]
        out["lste_rev1"] = amp[:, rev1] if rev1 is not None else np.zeros(rows)
        for i, h in enumerate(bins["h"], start=1):
            out[f"lste_h{i}"] = amp[:, h]
            sb = bins["sb"][i]
            out[f"lste_sb{i}"] = amp[:, sb].max(axis=1) if sb.size else np.zeros(rows)
    if "mesh_stiffness_min" in want:
        out["mesh_stiffness_min"] = kmesh.min(axis=1)
    if "mesh_stiffness_mean" in want:
        out["mesh_stiffness_mean"] = kmesh.mean(axis=1)
    if want & {"corner_approach", "corner_recess", "corner_margin"}:
        f = force[:, None]
        d_a, _, _ = solve_batch(events.k_approach, e_approach, f)
        d_r, _, _ = solve_batch(events.k_recess, e_recess, f)
        ma = (e_arrive - d_a).min(axis=1)
        e_leave = e_recess[:, np.arange(e_recess.shape[1]), events.leave_col]
        mr = (e_leave - d_r).min(axis=1)
        out["corner_approach"] = ma < 0
        out["corner_recess"] = mr < 0
        out["corner_margin"] = np.minimum(ma, mr)
    return {key: out[key] for key in SAMPLE_COLUMNS if key in out}


ErrorSet = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, "np.ndarray | None"]


def _fold(s: np.ndarray, k: int, tol: float) -> np.ndarray:
    """``s`` (K R, ...) as (1, R, ...) if it repeats every R rows to ``tol``, else as (K, R, ...)."""
    s4 = s.reshape(k, s.shape[0] // k, *s.shape[1:])
    return s4[:1] if bool(np.all(np.abs(s4 - s4[:1]) <= tol)) else s4


@dataclass(frozen=True, slots=True, eq=False)
class _FaceSet:
    """Points on face slices, laid out for :meth:`DeviationSamples.face_errors`: positions ``s``,
    pair indices ``index`` and slice numbers ``zi`` broadcast to (K, R, ...) and the result is
    reshaped to ``shape``. Where the positions repeat every mesh period ``s`` has one period
    (1, R, ...), and where a pair's slices share their pair index (always) or their position
    (spur pairs) those axes have length 1: the per-tooth and per-position terms are evaluated
    once each, not once per spring."""

    s: np.ndarray
    index: np.ndarray
    zi: np.ndarray
    shape: tuple[int, ...]


@dataclass(frozen=True, slots=True, eq=False)
class _Points:
    """Where errors are evaluated: the springs of the grid, the path-end instants and, with face
    slices, the face ends of every pair (``face``: the grid, the arriving contacts, the approach
    and recess springs, the face ends; ``z`` the slice centres, then faces A and B [m])."""

    s_grid: np.ndarray  # (P, N, S)
    i_grid: np.ndarray  # (P, N, 1)
    s_arrive: np.ndarray  # (E,)
    i_arrive: np.ndarray  # (E,)
    periodic: bool  # the grid repeats every mesh period (to 1e-12 pb; the first period's positions are used)
    # with face slices: the points of own_errors (grid, arriving, approach, recess, face ends)
    z: np.ndarray | None = None  # (S + 2,) [m], None without face slices
    face: tuple[_FaceSet, ...] = ()
    s_ends: np.ndarray | None = None  # (P, N, 2)
    inside_ends: np.ndarray | None = None  # (P, N, 2)

    @classmethod
    def of(cls, model: MeshModel, events: PathEvents) -> _Points:
        nn = events.pair_index
        s = model.grid.clipped_position(model.pair)
        idx = model.pair_index[..., None]
        k, p = model.n_periods, model.n_positions
        periodic = False
        tol = 1e-12 * model.pair.path.base_pitch  # the angles k period + q step round differently
        if p % k == 0 and model.grid.uniform_slices:
            q = p // k
            s4 = s.reshape(k, q, *s.shape[1:])
            i4 = idx.reshape(k, q, *idx.shape[1:])
            periodic = bool(np.all(np.abs(s4 - s4[:1]) <= tol)) and bool(
                np.array_equal(i4, np.broadcast_to(i4[:, :1], i4.shape))
            )
        s_arrive = np.full(len(nn), model.pair.path.start)
        n_s = model.grid.n_slices
        if n_s == 1:
            return cls(s_grid=s, i_grid=idx, s_arrive=s_arrive, i_arrive=nn, periodic=periodic)
        z = np.concatenate([model.grid.slice_z, [0.0, model.pair.face_width]])
        s_ends, inside = model.face_end_points()
        n = model.grid.n_slots
        kk = k if p % k == 0 else 1
        # a spur pair's slices share their position: the profile terms are evaluated once per pair
        s_g = s[..., :1] if model.grid.uniform_slices else s
        face = [
            _FaceSet(
                s=_fold(s_g, kk, tol),
                index=idx.reshape(kk, p // kk, n, 1),
                zi=np.arange(n_s),
                shape=(p, n, n_s),
            ),
            _FaceSet(s=s_arrive, index=nn, zi=np.tile(np.arange(n_s), len(nn) // n_s), shape=(len(nn),)),
        ]
        for s_ev, i_ev in (
            (events.s_approach, events.index_approach),
            (events.s_recess, events.index_recess),
        ):
            # the events are (mesh period, slice) and their springs (pair slot, slice), as
            # path_events lays them out; a spring's pair index does not depend on its slice
            e, m = s_ev.shape
            shape3 = (e, m // n_s, n_s)
            face.append(
                _FaceSet(
                    s=_fold(s_ev.reshape(shape3), model.n_periods, tol),
                    index=i_ev.reshape(shape3)[..., :1].reshape(model.n_periods, -1, m // n_s, 1),
                    zi=np.arange(n_s),
                    shape=(e, m),
                )
            )
        face.append(
            _FaceSet(
                s=_fold(s_ends, kk, tol),
                index=idx.reshape(kk, p // kk, n, 1),
                zi=np.array([n_s, n_s + 1]),
                shape=(p, n, 2),
            )
        )
        return cls(
            s_grid=s,
            i_grid=idx,
            s_arrive=s_arrive,
            i_arrive=nn,
            periodic=p % k == 0 and face[0].s.shape[0] == 1,  # the grid's positions were folded
            z=z,
            face=tuple(face),
            s_ends=s_ends,
            inside_ends=inside,
        )

    def errors(self, fn: Any, events: PathEvents) -> ErrorSet:
        """``fn(s, index, z)`` at the grid, the arriving contacts, the approach and the recess
        instants and (with face slices) the face ends; ``z`` [m] is None without face slices."""
        if self.z is None:
            return (
                fn(self.s_grid, self.i_grid, None),
                fn(self.s_arrive, self.i_arrive, None),
                fn(events.s_approach, events.index_approach, None),
                fn(events.s_recess, events.index_recess, None),
                None,
            )
        n_s = len(self.z) - 2
        return (
            fn(self.s_grid, self.i_grid, self.z[:n_s]),
            fn(self.s_arrive, self.i_arrive, events.arrive_z),
            fn(events.s_approach, events.index_approach, events.z_approach),
            fn(events.s_recess, events.index_recess, events.z_recess),
            fn(self.s_ends, self.i_grid, self.z[n_s:]),
        )


@dataclass(frozen=True, kw_only=True, eq=False, repr=False)
class ToleranceStudy:
    """One gear pair, load and tolerance class; evaluates any range of samples (:meth:`evaluate`).

    Build with :func:`tolerance_study`. The object is picklable: a distributed run sends it to
    every worker once (0.2 MB for spur Model I; a helical pair's carries its stiffness model of
    every face slice, 0.63 GB for the ISO/TR 6336-30 example at the default settings). With face slices (helical pairs, lead modifications or
    misalignment) and ``helix`` (the default), each sample also draws the helix slope and form
    deviations of every tooth (:func:`~gearmesh.deviations.iso1328.sample_deviations`).
    """

    model: MeshModel
    torque: float
    tolerance_class: int
    seed: int = 0
    distribution: str = "uniform"
    sidebands: int = 3
    span: str = "hunting"
    deviations: PairDeviations | None = None
    helix: bool = True
    base: ResolvedDeviations | None = field(init=False, default=None)
    events: PathEvents = field(init=False)
    bins: dict[str, Any] = field(init=False)
    base_errors: tuple[Any, ...] = field(init=False)
    points: _Points = field(init=False)

    def __post_init__(self) -> None:
        schema.pair.TORQUE.check(self.torque)
        _MC.TOLERANCE_CLASS.check(self.tolerance_class, "tolerance_class")
        _MC.SEED.check(self.seed, "seed")
        _MC.DISTRIBUTION.check(self.distribution, "distribution")
        _MC.SIDEBANDS.check(self.sidebands, "sidebands")
        _no_errors(self.deviations)
        pair = self.model.pair
        base = self.deviations.resolve(pair) if self.deviations is not None else None
        events = self.model.events  # cached on the model: nominal() and copies reuse it
        points = _Points.of(self.model, events)
        object.__setattr__(self, "base", base)
        object.__setattr__(self, "events", events)
        object.__setattr__(self, "points", points)
        object.__setattr__(
            self,
            "bins",
            _harmonic_bins(pair, self.model.n_periods, self.model.n_positions, self.sidebands),
        )
        zero = (None, None, None, None, None)
        object.__setattr__(
            self, "base_errors", points.errors(base.errors, events) if base is not None else zero
        )

    @property
    def pair(self) -> GearPair:
        """The gear pair."""
        return self.model.pair

    @property
    def force(self) -> float:
        """Normal force [N]."""
        return self.torque / self.pair.pinion.base_radius

    @property
    def block(self) -> int:
        """Samples evaluated together; blocks start at multiples of it (see the module docstring)."""
        p, n, nf = self.model.spring_stiffness.shape
        return _block_size(p, n * nf)

    def __repr__(self) -> str:
        return (
            f"ToleranceStudy(class {self.tolerance_class}, seed {self.seed}, {self.distribution}, "
            f"{self.model.n_periods} mesh periods x {self.model.n_positions // self.model.n_periods} positions, "
            f"{self.torque:g} N m)"
        )

    @property
    def draws_helix(self) -> bool:
        """True if the samples draw helix deviations: ``helix`` and a mesh with face slices."""
        return self.helix and self.model.grid.n_slices > 1

    def draw(self, start: int, stop: int) -> DeviationSamples:
        """The per-tooth deviations of samples ``start`` .. ``stop - 1``."""
        return sample_deviations(
            self.pair,
            self.tolerance_class,
            self.seed,
            start,
            stop,
            self.distribution,
            helix=self.draws_helix,
        )

    def sample(self, index: int) -> PairDeviations:
        """Sample ``index`` as :class:`PairDeviations` (with the case's reliefs, lead modifications
        and misalignment), for the single-sample path."""
        one = self.draw(index, index + 1).deviations(0)
        if self.deviations is None:
            return one
        members: list[MemberDeviations] = []
        for m in ("pinion", "gear"):
            drawn: MemberDeviations = getattr(one, m)
            case: MemberDeviations | None = getattr(self.deviations, m)
            members.append(
                drawn
                if case is None
                else dataclasses.replace(drawn, modification=case.modification, lead=case.lead)
            )
        return PairDeviations(
            pinion=members[0],
            gear=members[1],
            mesh_misalignment=self.deviations.mesh_misalignment,
            shaft_deflection=self.deviations.shaft_deflection,
        )

    def own_errors(self, devs: DeviationSamples) -> ErrorSet:
        """Errors of ``devs`` alone at the grid (samples, P, N, S), at the path-end instants and,
        with face slices, at the face ends (samples, P, N, 2) (else None)."""
        if self.model.grid.n_slices > 1:
            return self._face_errors(devs)

        def fn(s: np.ndarray, index: np.ndarray) -> np.ndarray:
            return devs.errors(self.pair, s, index)

        pts = self.points
        if pts.periodic:
            k, q, n = (
                self.model.n_periods,
                self.model.n_positions // self.model.n_periods,
                self.model.grid.n_slots,
            )
            s_q = pts.s_grid[:q, :, 0]
            i_k = pts.i_grid[::q, :, 0]
            grid = devs.periodic_errors(self.pair, s_q, i_k).reshape(devs.n_samples, k * q, n, 1)
        else:
            grid = fn(pts.s_grid, pts.i_grid)
        return (
            grid,
            fn(pts.s_arrive, pts.i_arrive),
            fn(self.events.s_approach, self.events.index_approach),
            fn(self.events.s_recess, self.events.index_recess),
            None,
        )

    def _face_errors(self, devs: DeviationSamples) -> ErrorSet:
        """:meth:`own_errors` of a mesh with face slices (profile, pitch and helix deviations)."""
        pts, b = self.points, devs.n_samples
        assert pts.z is not None
        out = []
        for fs in pts.face:
            folded = fs.s.ndim == 4 and fs.s.shape[0] == 1
            errors = devs.folded_face_errors if folded else devs.face_errors
            e = errors(self.pair, fs.s, fs.index, pts.z, fs.zi)
            full = np.broadcast_shapes(fs.s.shape, fs.index.shape, fs.zi.shape)
            out.append(np.broadcast_to(e, (b, *full)).reshape(b, *fs.shape))
        return (out[0], out[1], out[2], out[3], out[4])

    def sample_errors(self, devs: DeviationSamples) -> ErrorSet:
        """Errors of ``devs`` (case's reliefs, lead modifications and misalignment included) at
        the points of :meth:`own_errors`."""
        own = self.own_errors(devs)
        return tuple(  # type: ignore[return-value]
            e if b is None or e is None else b + e for b, e in zip(self.base_errors, own, strict=True)
        )

    def _block(self, first: int) -> dict[str, np.ndarray]:
        size = self.block
        devs = self.draw(first, first + size)
        e_grid, e_arr, e_a, e_r, e_end = self.sample_errors(devs)
        force = np.full(size, self.force)
        pts = self.points
        ends = None if e_end is None or pts.inside_ends is None else (pts.inside_ends, e_end)
        return summaries(self.model, self.events, self.bins, force, e_grid, e_arr, e_a, e_r, ends=ends)

    def evaluate(self, start: int, stop: int) -> dict[str, np.ndarray]:
        """Columns of :data:`SAMPLE_COLUMNS` (SI) and ``sample`` for samples ``start`` .. ``stop - 1``.

        Samples are evaluated in whole blocks aligned on multiples of :attr:`block` (a range that
        is not aligned computes its edge blocks whole and keeps what it asked for).
        """
        if not 0 <= start <= stop:
            raise InputError(f"samples {start}..{stop}: need 0 <= start <= stop")
        size = self.block
        parts = []
        for first in range(start - start % size, stop, size):
            cols = self._block(first)
            lo, hi = max(start, first) - first, min(stop, first + size) - first
            parts.append({k: v[lo:hi] for k, v in cols.items()})
        out = {k: np.concatenate([p[k] for p in parts]) if parts else np.zeros(0) for k in SAMPLE_COLUMNS}
        for k in BOOLEAN_COLUMNS:
            out[k] = out[k].astype(bool)
        out["sample"] = np.arange(start, stop, dtype=np.int64)
        return out

    def nominal(self) -> dict[str, float]:
        """The columns of the nominal pair (no deviations beyond the case's reliefs) [SI]."""
        zero = dataclasses.replace(self, tolerance_class=0)
        cols = zero._block(0)
        return {k: float(v[0]) for k, v in cols.items()}

    def seconds_per_sample(self, blocks: int = 1) -> float:
        """Measured cost of one sample on this machine [s] (``blocks`` blocks, after a warm-up block)."""
        self._block(0)
        t0 = time.perf_counter()
        for b in range(blocks):
            self._block((b + 1) * self.block)
        return (time.perf_counter() - t0) / (blocks * self.block)

    def inputs(self) -> dict[str, Any]:
        """Everything that determines the samples' results, as JSON-ready values (for a run's manifest)."""
        pair = self.pair

        def gear(g: Any) -> dict[str, Any]:
            out: dict[str, Any] = {}
            for f in dataclasses.fields(g):
                v = getattr(g, f.name)
                out[f.name] = (
                    dataclasses.asdict(v) if dataclasses.is_dataclass(v) and not isinstance(v, type) else v
                )
            return out

        devs = None
        if self.deviations is not None:
            devs = {
                m: None
                if getattr(self.deviations, m) is None
                else repr(getattr(self.deviations, m).modification)
                for m in ("pinion", "gear")
            }
        out: dict[str, Any] = {
            "pinion": gear(pair.pinion),
            "gear": gear(pair.gear),
            "options": dataclasses.asdict(self.model.options),
            "cracks": [repr(c) for c in self.model.cracks],
            "positions": self.model.n_positions // self.model.n_periods,
            "n_periods": self.model.n_periods,
            "n_face_slices": self.model.grid.n_slices,
            "span": self.span,
            "torque_Nm": self.torque,
            "tolerance_class": self.tolerance_class,
            "seed": self.seed,
            "distribution": self.distribution,
            "sidebands": self.sidebands,
            "modifications": devs,
            "block": self.block,
            "tolerances_um": {
                m: {k: v * 1e6 for k, v in iso1328_tolerances(g, self.tolerance_class).items()}
                for m, g in (("pinion", pair.pinion), ("gear", pair.gear))
            },
        }
        if self.model.grid.n_slices > 1:  # (absent for spur runs, whose manifests stay as they were)
            dv = self.deviations
            out["face"] = {
                "helix_drawn": self.draws_helix,
                "lead": None
                if dv is None
                else {m: repr(getattr(getattr(dv, m), "lead", None)) for m in ("pinion", "gear")},
                "misalignment_um": 0.0 if dv is None else dv.misalignment * 1e6,
            }
        return out


def tolerance_study(
    pair: GearPair,
    torque: float,
    spec: MonteCarloSpec,
    options: StiffnessOptions = DEFAULT_OPTIONS,
    *,
    deviations: PairDeviations | None = None,
    cracks: Sequence[ToothCrack] = (),
    n_face_slices: int | None = None,
    coupling_length: float = 0.0,
    helix: bool = True,
) -> ToleranceStudy:
    """A :class:`ToleranceStudy` of ``pair`` under ``torque`` [N m] with the settings of ``spec``.

    The stiffness model spans ``spec.span`` at ``spec.positions`` per mesh period and is built
    here, once. ``deviations`` may carry tip and root relief, lead modifications and
    misalignment (kept on every sample) but no per-tooth errors (the study draws those).
    Helical pairs and lead deviations or misalignment are analysed on ``n_face_slices`` face
    slices (None: as :func:`gearmesh.analyse` chooses), and then every sample also draws the
    helix slope and form deviations of each tooth, unless ``helix`` is False. The face slices
    are solved uncoupled: ``coupling_length`` [m] > 0 is refused.

    Examples
    --------
    >>> from gearmesh.presets import preset
    >>> pair = preset("chen-shao-2013-model-1").pair
    >>> study = tolerance_study(pair, 150.0, MonteCarloSpec(tolerance_class=6, positions=20))
    >>> cols = study.evaluate(0, 4)
    >>> cols["lste_ptp"].shape, bool(np.all(cols["lste_ptp"] > study.nominal()["lste_ptp"]))
    ((4,), True)
    """
    tclass = spec.required_class()
    if coupling_length != 0:
        raise InputError(
            f"coupling_length_mm = {coupling_length * 1e3:g}: a tolerance study solves the face slices "
            "uncoupled; give coupling_length_mm = 0"
        )
    if not isinstance(helix, bool):
        raise InputError(f"helix = {helix!r} must be true or false")
    lead = deviations is not None and deviations.has_lead
    n_face_slices = face_slices(pair, n_face_slices, lead=lead)
    if lead and n_face_slices == 1:
        raise InputError(
            "face_slices = 1: the case's lead modifications or misalignment need face slices in a tolerance "
            "study (leave face_slices out for the default)"
        )
    _no_errors(deviations)
    n_periods = span_periods(pair, spec.span)
    check_size(spec.positions, n_periods)
    if deviations is not None:
        deviations.resolve(pair)
    model = MeshModel.build(
        pair, spec.positions, options, n_periods=n_periods, cracks=cracks, n_face_slices=n_face_slices
    )
    return ToleranceStudy(
        model=model,
        torque=torque,
        tolerance_class=tclass,
        seed=spec.seed,
        distribution=spec.distribution,
        sidebands=spec.sidebands,
        span=spec.span,
        deviations=deviations,
        helix=helix,
    )


# --- robust design ----------------------------------------------------------------------------------


_ROBUST_SPUR_ONLY = (
    "robust relief design is implemented for spur pairs on one face slice; this mesh has {n} face slices "
    "(a helical pair, lead modifications or misalignment)"
)


@dataclass(frozen=True, kw_only=True, eq=False, repr=False)
class RobustEvaluator:
    """Relief designs under one fixed set of samples (samples ``0 .. n_samples - 1`` of ``study``).

    :meth:`evaluate` gives, for every design (torque, Cn, Ln of each member in the paper's units,
    Eq. 28-29) and every sample, the columns an optimiser needs; the samples' errors are drawn
    and evaluated once, here, so every candidate design meets the same scatter.
    """

    study: ToleranceStudy
    n_samples: int
    percentile: float = 90.0
    sample_errors: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] = field(init=False)

    def __post_init__(self) -> None:
        _MC.ROBUST_SAMPLES.check(self.n_samples, "samples")
        _MC.PERCENTILE.check(self.percentile, "percentile")
        if self.study.model.grid.n_slices > 1:
            raise InputError(_ROBUST_SPUR_ONLY.format(n=self.study.model.grid.n_slices))
        p, n, _ = self.study.model.spring_stiffness.shape
        need = self.n_samples * p * n * 8
        if need > ROBUST_SAMPLE_LIMIT:
            raise InputError(
                f"samples = {self.n_samples} over {p:,} positions need {need / 2**30:.2g} GiB of sample errors; "
                f"the limit is {ROBUST_SAMPLE_LIMIT / 2**30:g} GiB (give fewer samples or positions)"
            )
        e = self.study.own_errors(self.study.draw(0, self.n_samples))[:4]
        for a in e:
            assert a is not None
            a.setflags(write=False)
        object.__setattr__(self, "sample_errors", e)

    @property
    def model(self) -> MeshModel:
        """The stiffness model."""
        return self.study.model

    def __repr__(self) -> str:
        return f"RobustEvaluator({self.n_samples} samples, percentile {self.percentile:g}, {self.study!r})"

    def statistic(self, values: np.ndarray) -> np.ndarray:
        """The percentile over the samples (last axis) of ``values``."""
        return np.percentile(values, self.percentile, axis=-1)

    def _relief(
        self, s: np.ndarray, cn_p: np.ndarray, ln_p: np.ndarray, cn_g: np.ndarray, ln_g: np.ndarray
    ) -> np.ndarray:
        pair = self.study.pair
        shape = (-1,) + (1,) * s.ndim
        a = [np.asarray(v, dtype=float).reshape(shape) for v in (cn_p, ln_p, cn_g, ln_g)]
        e = paper_tip_relief(pair, "pinion", a[0], a[1], s)
        return e + paper_tip_relief(pair, "gear", a[2], a[3], pair.line_of_action_length - s)

    def evaluate(
        self,
        torque: np.ndarray,
        cn_p: np.ndarray,
        ln_p: np.ndarray,
        cn_g: np.ndarray | None = None,
        ln_g: np.ndarray | None = None,
        keys: Sequence[str] = (
            "lste_ptp",
            "lste_h1",
            "lste_h2",
            "lste_h3",
            "mesh_stiffness_mean",
            "corner_margin",
        ),
    ) -> dict[str, np.ndarray]:
        """Columns ``keys`` of every design (rows) under every sample (columns): shape (designs, samples).

        The case's reliefs of the study are replaced by the designs' tip relief (its root relief
        is kept); designs are checked as a sweep checks them.
        """
        from .batch import check_designs

        cn_g = cn_p if cn_g is None else cn_g
        ln_g = ln_p if ln_g is None else ln_g
        arrays = np.broadcast_arrays(
            *(np.atleast_1d(np.asarray(a, dtype=float)) for a in (torque, cn_p, ln_p, cn_g, ln_g))
        )
        torque, cn_p, ln_p, cn_g, ln_g = (np.ascontiguousarray(a) for a in arrays)
        check_designs(
            self.study.pair,
            {
                "torque_Nm": torque,
                "pinion_cn": cn_p,
                "gear_cn": cn_g,
                "pinion_ln": ln_p,
                "gear_ln": ln_g,
                "error_scale": np.ones_like(torque),
            },
        )
        st = self.study
        d, ns = len(torque), self.n_samples
        p, n, nf = st.model.spring_stiffness.shape
        per_row = p * n * nf * 8 * 12  # bytes of temporaries of one (design, sample) row
        s_chunk = int(min(ns, max(1, ROBUST_BUDGET // per_row)))
        chunk = max(1, int(ROBUST_BUDGET // (s_chunk * per_row)))
        out = {k: np.empty((d, ns), dtype=bool if k in BOOLEAN_COLUMNS else float) for k in keys}
        pts, ev = st.points, st.events
        where = (pts.s_grid, pts.s_arrive, ev.s_approach, ev.s_recess)
        for lo in range(0, d, chunk):
            sl = slice(lo, min(d, lo + chunk))
            dc = sl.stop - lo
            rels = []
            for s, base in zip(where, st.base_errors[:4], strict=True):
                rel = self._relief(s, cn_p[sl], ln_p[sl], cn_g[sl], ln_g[sl])
                rels.append(rel if base is None else rel + base)
            for s0 in range(0, ns, s_chunk):
                ss = slice(s0, min(ns, s0 + s_chunk))
                m = ss.stop - s0
                parts = []
                for rel, samp in zip(rels, self.sample_errors, strict=True):
                    e = rel[:, None] + samp[None, ss]
                    parts.append(e.reshape(dc * m, *e.shape[2:]))
                force = np.repeat(torque[sl] / st.pair.pinion.base_radius, m)
                cols = summaries(
                    st.model, ev, st.bins, force, parts[0], parts[1], parts[2], parts[3], keys=keys
                )
                for k in keys:
                    out[k][sl, ss] = cols[k].reshape(dc, m)
        return out


def robust_evaluator(
    pair: GearPair,
    spec: MonteCarloSpec,
    options: StiffnessOptions = DEFAULT_OPTIONS,
    *,
    torque: float = 1.0,
    base: PairDeviations | None = None,
    cracks: Sequence[ToothCrack] = (),
) -> RobustEvaluator:
    """A :class:`RobustEvaluator` of ``spec.robust_samples`` samples (``base``: root relief only, no tip relief)."""
    n_slices = face_slices(pair, None, lead=base is not None and base.has_lead)
    if n_slices > 1:  # refused before the stiffness model is built (RobustEvaluator refuses it too)
        raise InputError(_ROBUST_SPUR_ONLY.format(n=n_slices))
    study = tolerance_study(pair, torque, spec, options, deviations=base, cracks=cracks)
    return RobustEvaluator(study=study, n_samples=spec.robust_samples, percentile=spec.percentile)


# --- summaries ----------------------------------------------------------------------------------------

PERCENTILES = (1.0, 5.0, 10.0, 25.0, 50.0, 75.0, 90.0, 95.0, 99.0)


def percentile_summary(
    values: np.ndarray, percentiles: Sequence[float] = PERCENTILES, bins: int = 40
) -> dict[str, Any]:
    """Mean, standard deviation, extremes, percentiles and a histogram of one quantity's samples.

    Percentiles are NumPy's default (linear interpolation between order statistics). The
    histogram has ``bins`` equal bins between the extremes (``edges`` and ``counts``).

    Examples
    --------
    >>> s = percentile_summary(np.arange(101.0), percentiles=(50.0, 90.0), bins=2)
    >>> s["p50"], s["p90"], s["counts"]
    (50.0, 90.0, [50, 51])
    """
    v = np.asarray(values, dtype=float)
    if v.size == 0:
        raise InputError("no samples to summarise")
    out: dict[str, Any] = {
        "n": int(v.size),
        "mean": float(v.mean()),
        "std": float(v.std(ddof=1)) if v.size > 1 else 0.0,
        "min": float(v.min()),
        "max": float(v.max()),
    }
    for q, x in zip(percentiles, np.percentile(v, list(percentiles)), strict=True):
        out[f"p{q:g}"] = float(x)
    lo, hi = out["min"], out["max"]
    if hi == lo:
        hi = lo + (abs(lo) * 1e-9 or 1e-30)
    counts, edges = np.histogram(v, bins=bins, range=(lo, hi))
    out["edges"] = edges.tolist()
    out["counts"] = counts.astype(int).tolist()
    return out
