"""Gear dynamics driven by the exact static contact law: DTE, dynamic mesh force, Kv over speed,
run-up, order spectra and condition indicators (see docs/dynamics.md for every formula's source).

Modules, in the order they build on each other::

    spec       DynamicsSpec: the typed [dynamics] table
    law        MeshLaw: the static model's springs and errors on the dynamics grid
    model      masses and inertias; the torsional and the lumped (bearing) structure
    kernel     the generalised-alpha integrator with the exact piecewise-linear mesh force
    solve      runs at constant speeds (settle, steady state, record) and along a speed ramp
    signal     order spectra, synchronous average, RMS, kurtosis, crest factor, FM0, FM4, NA4
    iso6336    the dynamic factor of ISO 6336-1:2019 method B
    result     DynamicResponse, DynamicAnalysis, SpeedSweep, RunUp (SI)
    analysis   one analysis as asked: a pair at one speed, a sweep, a run-up

Names are imported on first use (the numba-compiled kernel loads only when a run needs it).

Examples
--------
>>> import gearmesh
>>> from gearmesh.dynamics import DynamicsSpec, respond
>>> pair = gearmesh.preset("chen-shao-2013-model-1").pair
>>> an = respond(pair, DynamicsSpec(periods=20, record_spans=1), speed=300.0, torque=150.0)
>>> 1.0 < an.result.dynamic_factor < 2.0
True
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from .._lazy import LazyExports

_EXPORTS = {
    "DynamicsSpec": "spec",
    "MeshLaw": "law",
    "Bodies": "model",
    "Structure": "model",
    "disc_properties": "model",
    "equivalent_mass": "model",
    "lumped": "model",
    "torsional": "model",
    "Integration": "solve",
    "ConditionIndicators": "signal",
    "OrderSpectrum": "signal",
    "condition_indicators": "signal",
    "order_spectrum": "signal",
    "synchronous_average": "signal",
    "IsoDynamicFactor": "iso6336",
    "iso_dynamic_factor": "iso6336",
    "DynamicAnalysis": "result",
    "DynamicResponse": "result",
    "RunUp": "result",
    "SpeedSweep": "result",
    "DIRECTIONS": "analysis",
    "dynamic_laws": "analysis",
    "respond": "analysis",
    "respond_law": "analysis",
    "run_up": "analysis",
    "speed_sweep": "analysis",
    "structure_for": "analysis",
    "sweep_law": "analysis",
}

__all__ = [
    "DIRECTIONS",
    "Bodies",
    "ConditionIndicators",
    "DynamicAnalysis",
    "DynamicResponse",
    "DynamicsSpec",
    "Integration",
    "IsoDynamicFactor",
    "MeshLaw",
    "OrderSpectrum",
    "RunUp",
    "SpeedSweep",
    "Structure",
    "condition_indicators",
    "disc_properties",
    "dynamic_laws",
    "equivalent_mass",
    "iso_dynamic_factor",
    "lumped",
    "order_spectrum",
    "respond",
    "respond_law",
    "run_up",
    "speed_sweep",
    "structure_for",
    "sweep_law",
    "synchronous_average",
    "torsional",
]


_LAZY = LazyExports(__name__, _EXPORTS, globals())


def __getattr__(name: str) -> Any:
    return _LAZY.get(name)


def __dir__() -> list[str]:
    return __all__


if TYPE_CHECKING:  # pragma: no cover
    from .analysis import (
        DIRECTIONS,
        dynamic_laws,
        respond,
        respond_law,
        run_up,
        speed_sweep,
        structure_for,
        sweep_law,
    )
    from .iso6336 import IsoDynamicFactor, iso_dynamic_factor
    from .law import MeshLaw
    from .model import Bodies, Structure, disc_properties, equivalent_mass, lumped, torsional
    from .result import DynamicAnalysis, DynamicResponse, RunUp, SpeedSweep
    from .signal import (
        ConditionIndicators,
        OrderSpectrum,
        condition_indicators,
        order_spectrum,
        synchronous_average,
    )
    from .solve import Integration
    from .spec import DynamicsSpec
