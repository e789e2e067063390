"""One mesh analysis as a user asks for it: the span the teeth need, the cracked pair beside the
healthy one, and the size bound of a run."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from ..deviations import PairDeviations, ToothCrack, span_for, span_periods
from ..errors import InputError
from ..geometry import GearPair
from ..geometry.plausibility import check_deflection
from ..stiffness import DEFAULT_OPTIONS, StiffnessOptions
from .grid import face_slices
from .model import MeshModel, crack_effect
from .result import CrackEffect, MeshResult

__all__ = ["MESH_POSITIONS_LIMIT", "MeshAnalysis", "analyse", "check_size"]

MESH_POSITIONS_LIMIT = (
    2_000_000  # positions x periods of one analysis (held for JSON output, ~2.5 kB of memory each)
)


def check_size(n_positions: int, n_periods: int, name: str = "positions") -> None:
    """Refuse an analysis of more than :data:`MESH_POSITIONS_LIMIT` positions over its span."""
    total = n_positions * n_periods
    if total > MESH_POSITIONS_LIMIT:
        raise InputError(
            f"{name} = {n_positions} over {n_periods} mesh period(s) is {total:,} positions; "
            f"the limit is {MESH_POSITIONS_LIMIT:,} (about 2.5 kB of memory each for the JSON output)"
        )


def _check_face_contact(res: MeshResult, deviations: PairDeviations | None) -> None:
    """Refuse a misalignment that leaves a single face slice of each loaded tooth pair in contact:
    an edge contact that the face slices cannot resolve."""
    if res.n_slices < 2 or deviations is None or deviations.misalignment == 0:
        return
    loaded = (res.spring_load > 0).sum(axis=2)  # loaded slices of each pair (P, N)
    if loaded.max() <= 1:
        key = "mesh_misalignment_um" if deviations.mesh_misalignment else "shaft_deflection_um"
        raise InputError(
            f"{key} = {deviations.misalignment * 1e6:.6g} um (with the shaft deflection) unloads all but one face "
            f"slice of every tooth pair: an edge contact the {res.n_slices} face slices cannot resolve; "
            "reduce the misalignment or add crowning or end relief"
        )


@dataclass(frozen=True, kw_only=True, slots=True, eq=False)
class MeshAnalysis:
    """A mesh result; with cracks also the healthy pair at the same positions and the crack's effect."""

    result: MeshResult
    healthy: MeshResult | None = None
    effect: CrackEffect | None = None
    span: str = "period"

    def __repr__(self) -> str:
        return f"MeshAnalysis({self.result!r}, span={self.span!r}, cracked={self.effect is not None})"


def analyse(
    pair: GearPair,
    torque: float,
    n_positions: int = 400,
    options: StiffnessOptions = DEFAULT_OPTIONS,
    *,
    span: str = "period",
    deviations: PairDeviations | None = None,
    cracks: Sequence[ToothCrack] = (),
    n_face_slices: int | None = None,
    coupling_length: float = 0.0,
    label: str = "",
    positions_name: str = "positions",
) -> MeshAnalysis:
    """The loaded mesh of ``pair`` under ``torque`` [N m] over ``span``, with deviations and cracks.

    A crack widens a one-period span to its member's revolution and adds the healthy pair at the
    same positions; teeth that differ over one period are analysed as asked, with a warning.
    """
    if deviations is not None:
        deviations.resolve(pair)  # bad relief lengths or tooth numbers fail before any work
    span = span_for(span, cracks, deviations)
    n_face_slices = face_slices(pair, n_face_slices, lead=deviations is not None and deviations.has_lead)
    n_periods = span_periods(pair, span)
    check_size(n_positions, n_periods, positions_name)
    model = MeshModel.build(
        pair,
        n_positions,
        options,
        n_periods=n_periods,
        cracks=cracks,
        n_face_slices=n_face_slices,
        coupling_length=coupling_length,
    )
    res = model.solve(torque, label=label + (" cracked" if cracks else ""), deviations=deviations)
    _check_face_contact(res, deviations)
    check_deflection(float(res.deflection.max()), pair.module)
    if not cracks:
        return MeshAnalysis(result=res, span=span)
    healthy = model.healthy().solve(torque, label=label + " healthy", deviations=deviations)
    return MeshAnalysis(result=res, healthy=healthy, effect=crack_effect(healthy, res, cracks), span=span)
