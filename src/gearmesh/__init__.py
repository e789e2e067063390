"""gearmesh: mesh stiffness, load sharing and loaded static transmission error of gear pairs.

The subpackages form a one-way flow, each importing only from those before it::

    errors, schema   error types; every input declared once (name, unit, bounds, default)
    geometry         gears, pairs, path of contact, generated root (ISO 21771, ISO 53)
    stiffness        tooth and pair stiffness models (Chen & Shao 2013, Eq. 24-25), ISO 6336-1
    presets          built-in gear pairs (the paper's Model I and Model II)
    deviations       profile modifications, per-tooth errors, cracks on chosen teeth
    mesh             the contact grid, load sharing, mesh stiffness, LSTE (Eq. 1-27)
    studies          sweeps, maps, optimisation over many designs
    dynamics         DTE, dynamic mesh force and Kv over speed from the static contact law
    io, plot, cli    the edges: input files and exports, figures (plot), the command line
    reproduce        the paper's section 3 as a reproducible study
    verify           reference implementation and benchmark harness (not part of the API)

The names below are imported on first use, so that ``import gearmesh`` stays cheap.

Quick start
-----------
>>> import gearmesh
>>> pair = gearmesh.preset("chen-shao-2013-model-1").pair
>>> round(pair.contact_ratio, 2)
1.65
>>> res = gearmesh.mesh_cycle(pair, torque=150.0, n_positions=200)
>>> int(res.pairs_in_contact.max())
2
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ._lazy import LazyExports

__version__ = "0.2.0"

_EXPORTS = {
    "GearmeshWarning": "errors",
    "InputError": "errors",
    "RangeWarning": "errors",
    "Gear": "geometry",
    "GearPair": "geometry",
    "Material": "geometry",
    "StiffnessOptions": "stiffness",
    "iso6336_stiffness": "stiffness",
    "pair_stiffness": "stiffness",
    "preset": "presets",
    "preset_names": "presets",
    "MeshModel": "mesh",
    "MeshResult": "mesh",
    "mesh_cycle": "mesh",
    "solve_load_sharing": "mesh",
}

__all__ = [
    "Gear",
    "GearPair",
    "GearmeshWarning",
    "InputError",
    "Material",
    "MeshModel",
    "MeshResult",
    "RangeWarning",
    "StiffnessOptions",
    "__version__",
    "iso6336_stiffness",
    "mesh_cycle",
    "pair_stiffness",
    "preset",
    "preset_names",
    "solve_load_sharing",
]


_LAZY = LazyExports(__name__, _EXPORTS, globals())


def __getattr__(name: str) -> Any:
    return _LAZY.get(name)


def __dir__() -> list[str]:
    return __all__


if TYPE_CHECKING:  # pragma: no cover
    from .errors import GearmeshWarning, InputError, RangeWarning
    from .geometry import Gear, GearPair, Material
    from .mesh import MeshModel, MeshResult, mesh_cycle, solve_load_sharing
    from .presets import preset, preset_names
    from .stiffness import StiffnessOptions, iso6336_stiffness, pair_stiffness
