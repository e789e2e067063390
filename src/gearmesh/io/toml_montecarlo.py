"""The ``[montecarlo]`` table of an input file, read through :data:`gearmesh.schema.MONTECARLO`."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from .. import schema
from ..errors import InputError

if TYPE_CHECKING:
    from ..studies.montecarlo import MonteCarloSpec

__all__ = ["read_montecarlo"]


def read_montecarlo(raw: Any, where: str = "") -> MonteCarloSpec | None:
    """A typed :class:`MonteCarloSpec` from a ``[montecarlo]`` table (edge units), or None without one.

    Examples
    --------
    >>> read_montecarlo({"tolerance_class": 6, "samples": 500}).samples
    500
    """
    if raw is None:
        return None
    from ..studies.montecarlo import MonteCarloSpec

    label = "[montecarlo]"
    vals = schema.MONTECARLO.read(raw, where, label)
    vals = {schema.MONTECARLO[k].name: v for k, v in vals.items()}  # speed_rpm fills speed (SI)
    try:
        return MonteCarloSpec(**vals)
    except InputError as exc:
        raise InputError(f"{where}{label} {exc}") from None
