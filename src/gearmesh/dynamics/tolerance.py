"""The dynamic factor of every sample of a Monte Carlo tolerance study, at one speed.

:class:`DynamicToleranceStudy` wraps a :class:`~gearmesh.studies.montecarlo.ToleranceStudy`
(the studies package does not import the dynamics) and adds, to the study's columns of each
sample, the columns of :data:`~gearmesh.studies.montecarlo.DYNAMIC_COLUMNS`:

* ``dynamic_factor``: Kv = the largest dynamic mesh force over the static mesh force F0 in the
  recorded steady state, as :func:`gearmesh.dynamics.respond` computes it
  (``DynamicResponse.dynamic_factor``);
* ``contact_loss_fraction``: the fraction of the recorded time without drive-flank contact
  (``DynamicResponse.contact_loss``).

Sample ``i`` runs the mesh law of ``study.sample(i)`` (its drawn per-tooth deviations with the
case's reliefs) over the study's span, on the grid of ``samples_per_period`` positions per mesh
period of the case's ``[dynamics]`` settings, exactly as ``respond(pair, spec, speed=...,
torque=study.torque, deviations=study.sample(i), span=study.span, ...)`` would. What does not
change between samples is built once, here: the stiffness model on the dynamics grid (the
springs' stiffness does not depend on the errors), the structure (masses, inertias, bearings)
and the integration settings. Each sample is then its own time integration from the static
equilibrium to the periodic steady state: a loop over the samples calling the compiled
integrator (numba, the ``dynamics`` extra; without it the same code runs in Python, far slower).
That integration dominates the cost (docs/montecarlo.md gives it per sample).

A sample's result depends on the study, the speed, the dynamics settings and its index only,
so the chunking and the number of workers do not change it.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..deviations import PairDeviations
from ..errors import InputError
from ..mesh import MeshModel, check_size
from ..studies.montecarlo import DYNAMIC_COLUMNS, ToleranceStudy
from .analysis import integration_for, structure_for
from .law import MeshLaw
from .model import Structure
from .solve import MAX_STEPS, Integration, integrate_speeds, run_steps
from .spec import DynamicsSpec

__all__ = ["DynamicToleranceStudy", "dynamic_tolerance_study"]


@dataclass(frozen=True, kw_only=True, eq=False, repr=False)
class DynamicToleranceStudy:
    """A tolerance study whose samples also get their dynamic factor at pinion ``speed`` [rad/s].

    It has the interface :func:`gearmesh.studies.distributed.run_study` and the ``montecarlo``
    command use (:meth:`evaluate`, :attr:`block`, :meth:`nominal`, :meth:`seconds_per_sample`,
    :meth:`inputs`) and is picklable. ``spec`` gives the dynamics settings (its own speed and
    torque are not used: the speed is ``speed``, the torque the study's).
    """

    study: ToleranceStudy
    spec: DynamicsSpec
    speed: float
    dynamics_model: MeshModel = field(init=False)
    structure: Structure = field(init=False)
    integration: Integration = field(init=False)

    def __post_init__(self) -> None:
        from .. import schema

        schema.montecarlo.SPEED.check(self.speed, "speed")
        st = self.study
        n_periods = st.model.n_periods
        spp = self.spec.samples_per_period
        check_size(spp, n_periods, "samples_per_period")
        model = MeshModel.build(
            st.pair,
            spp,
            st.model.options,
            n_periods=n_periods,
            cracks=st.model.cracks,
            n_face_slices=st.model.grid.n_slices,
        )
        object.__setattr__(self, "dynamics_model", model)
        object.__setattr__(self, "structure", structure_for(st.pair, self.spec, st.force))
        object.__setattr__(self, "integration", integration_for(st.pair, self.spec))
        self.check_samples(1)

    def steps_per_sample(self) -> float:
        """Time steps at most of one sample's integration (:func:`~gearmesh.dynamics.solve.run_steps`
        of the nominal pair: the errors do not change the step)."""
        law = MeshLaw.from_model(self.dynamics_model, self.study.torque, None)
        return run_steps(law, self.structure, np.array([self.speed]), self.integration)

    def check_samples(self, n_samples: int) -> None:
        """Refuse, before any work, ``n_samples`` samples whose integrations together exceed the
        step bound of one dynamics run (:data:`~gearmesh.dynamics.solve.MAX_STEPS`)."""
        total = self.steps_per_sample() * n_samples
        if total > MAX_STEPS:
            raise InputError(
                f"{'one sample' if n_samples == 1 else f'{n_samples:,} samples'} at "
                f"{self.speed * 30 / math.pi:.6g} rpm {'needs' if n_samples == 1 else 'need'} about {total:.3g} time "
                f"steps (limit {MAX_STEPS:.3g}); ask for fewer samples, [dynamics] periods or "
                "samples_per_period, or a higher --speed-rpm"
            )

    def __repr__(self) -> str:
        return f"DynamicToleranceStudy({self.speed * 30 / math.pi:g} rpm, {self.spec.model}, {self.study!r})"

    @property
    def block(self) -> int:
        """1: each sample is its own time integration, so chunks need not be whole static blocks
        (the static columns of a chunk are still computed in the study's aligned blocks)."""
        return 1

    def respond_sample(self, deviations: PairDeviations | None) -> tuple[float, float, float]:
        """Kv, the contact-loss fraction and 1.0 if the response did not settle (else 0.0) of the
        pair with ``deviations`` at :attr:`speed`."""
        st = self.study
        law = MeshLaw.from_model(self.dynamics_model, st.torque, deviations)
        raw = integrate_speeds(law, self.structure, np.array([self.speed]), self.integration, store=False)
        # as in respond, the last recorded spans are reported; not warned here (the warning would
        # come from a worker, unformatted): the column says so and the command counts them
        unsteady = raw.response_spans[0] == 0
        acc = raw.acc[0]
        total_time = acc[4] if acc[4] > 0 else 1.0
        return float(acc[7] / law.force), float(acc[5] / total_time), float(unsteady)

    def evaluate(self, start: int, stop: int) -> dict[str, np.ndarray]:
        """The study's columns (:meth:`ToleranceStudy.evaluate`) and those of ``DYNAMIC_COLUMNS``
        for samples ``start`` .. ``stop - 1`` (one time integration per sample, in a loop)."""
        out = self.study.evaluate(start, stop)
        kv = np.empty(stop - start)
        loss = np.empty(stop - start)
        unsteady = np.empty(stop - start)
        for j, i in enumerate(range(start, stop)):
            kv[j], loss[j], unsteady[j] = self.respond_sample(self.study.sample(i))
        out["dynamic_factor"] = kv
        out["contact_loss_fraction"] = loss
        out["dynamic_unsteady"] = unsteady
        return out

    def nominal(self) -> dict[str, float]:
        """The columns of the nominal pair (the case's reliefs only) [SI]."""
        out = self.study.nominal()
        out["dynamic_factor"], out["contact_loss_fraction"], out["dynamic_unsteady"] = self.respond_sample(
            self.study.deviations
        )
        return out

    def seconds_per_sample(self, blocks: int = 1) -> float:
        """Measured cost of one sample with its dynamics [s] (``blocks`` samples after a warm-up one,
        which also compiles the integrator on first use)."""
        self.evaluate(0, 1)
        t0 = time.perf_counter()
        self.evaluate(1, 1 + blocks)
        return (time.perf_counter() - t0) / blocks

    def inputs(self) -> dict[str, Any]:
        """The study's inputs and the dynamics ones (speed, settings), JSON-ready."""
        out = self.study.inputs()
        spec = dataclasses.asdict(self.spec)
        spec.pop("speed")
        spec.pop("torque")
        out["dynamics"] = {
            "speed_rpm": float(f"{self.speed * 30 / math.pi:.12g}"),  # 3000, not 2999.9999999999995
            "spec_si": spec,
            "columns": list(DYNAMIC_COLUMNS),
        }
        return out


def dynamic_tolerance_study(study: ToleranceStudy, spec: DynamicsSpec, speed: float) -> DynamicToleranceStudy:
    """:class:`DynamicToleranceStudy` of ``study`` at pinion ``speed`` [rad/s] with the settings of ``spec``.

    Examples
    --------
    >>> from gearmesh.presets import preset
    >>> from gearmesh.studies.montecarlo import MonteCarloSpec, tolerance_study
    >>> pair = preset("chen-shao-2013-model-1").pair
    >>> st = tolerance_study(pair, 150.0, MonteCarloSpec(tolerance_class=6, positions=20, span="revolution"))
    >>> dyn = dynamic_tolerance_study(st, DynamicsSpec(periods=20, record_spans=1), 300.0)
    >>> cols = dyn.evaluate(0, 2)
    >>> bool(np.all(cols["dynamic_factor"] > 1.0))
    True
    """
    return DynamicToleranceStudy(study=study, spec=spec, speed=speed)
