"""The finite element tier: a 2-D FE model of the whole gear, as a tooth model and as the check of
the potential energy model (optional extra ``gearmesh[fe]``: scikit-fem and triangle).

Modules, in the order they build on each other::

    settings   FeSettings: mesh level, table size, load strip, sector
    outline    the FE domains from the exact generated profile (whole gear with bore, sector,
               tooth clamped at the root circle)
    solver     meshing (Triangle), assembly (scikit-fem, quadratic triangles), one sparse LU
    tables     Weber deflection, contact-point displacement and influence coefficients over the
               roll angle, cached on disk
    model      FeToothModel, registered as tooth_model = "fe"
    contact    Weber & Banaschek's load-dependent contact, registered as contact_model =
               "weber_banaschek" (needs no extra)
    pair       the FE pair over a mesh period: coupled, load-dependent load sharing, LSTE
    validate   the potential energy model, the FE model and ISO 6336-1 side by side

Only :mod:`.solver` imports scikit-fem and triangle, when tables are built; tables read from the
disk cache need neither. The names below are imported on first use.

>>> from gearmesh.stiffness.fe import FeSettings
>>> FeSettings().mesh_level
2
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ..._lazy import LazyExports

_EXPORTS = {
    "DEFAULT_SETTINGS": "settings",
    "FeSettings": "settings",
    "FeTable": "tables",
    "build_tables": "tables",
    "cache_dir": "tables",
    "fe_tables": "tables",
    "FeToothModel": "model",
    "WeberBanaschekContact": "contact",
    "weber_banaschek_compliance": "contact",
    "FeMesh": "pair",
    "fe_mesh": "pair",
    "Validation": "validate",
    "validate_pair": "validate",
}

__all__ = [
    "DEFAULT_SETTINGS",
    "FeMesh",
    "FeSettings",
    "FeTable",
    "FeToothModel",
    "Validation",
    "WeberBanaschekContact",
    "build_tables",
    "cache_dir",
    "fe_mesh",
    "fe_tables",
    "validate_pair",
    "weber_banaschek_compliance",
]


_LAZY = LazyExports(__name__, _EXPORTS, globals())


def __getattr__(name: str) -> Any:
    return _LAZY.get(name)


def __dir__() -> list[str]:
    return __all__


if TYPE_CHECKING:  # pragma: no cover
    from .contact import WeberBanaschekContact, weber_banaschek_compliance
    from .model import FeToothModel
    from .pair import FeMesh, fe_mesh
    from .settings import DEFAULT_SETTINGS, FeSettings
    from .tables import FeTable, build_tables, cache_dir, fe_tables
    from .validate import Validation, validate_pair
