"""The dynamics as a user asks for it: a pair, its deviations and cracks, a spec, one speed or many.

The mesh law is built once per analysis from the static mesh model (stiffness computed once,
at ``samples_per_period`` positions per mesh period over the span the teeth need); a cracked
pair is run beside the healthy one on the same grid, and their condition indicators are
computed over a revolution of the cracked member.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence

import numpy as np

from ..deviations import PairDeviations, ToothCrack, span_for, span_periods
from ..errors import InputError
from ..geometry import GearPair
from ..mesh import MeshModel, check_size
from ..stiffness import DEFAULT_OPTIONS, StiffnessOptions
from .iso6336 import IsoDynamicFactor, iso_dynamic_factor
from .law import MeshLaw
from .model import Bodies, Structure, lumped, torsional
from .result import DynamicAnalysis, DynamicResponse, RunUp, SpeedSweep
from .signal import ConditionIndicators, condition_indicators
from .solve import Integration, RawRuns, integrate_profile, integrate_speeds, not_steady_warning
from .spec import DynamicsSpec

__all__ = [
    "DIRECTIONS",
    "dynamic_laws",
    "indicators",
    "iso_for",
    "respond",
    "respond_law",
    "run_up",
    "speed_sweep",
    "structure_for",
    "sweep_law",
]

DIRECTIONS = ("up", "down", "both", "independent")


def structure_for(pair: GearPair, spec: DynamicsSpec, force: float) -> Structure:
    """The torsional or lumped structure of ``spec`` for ``pair`` under mesh force ``force`` [N]."""
    bodies = Bodies.of(
        pair, spec.density, spec.pinion_inertia, spec.gear_inertia, spec.pinion_mass, spec.gear_mass
    )
    if spec.model == "torsional":
        return torsional(pair, bodies, force)
    ky = spec.bearing_stiffness_y if spec.bearing_stiffness_y is not None else spec.bearing_stiffness_x
    return lumped(
        pair,
        bodies,
        force,
        spec.bearing_stiffness_x,
        ky,
        spec.bearing_damping,
        spec.bearing_damping,
        spec.bearing_damping_ratio,
    )


def integration_for(pair: GearPair, spec: DynamicsSpec) -> Integration:
    """The numerical and damping choices of ``spec`` (the backlash resolved)."""
    return Integration(
        damping_ratio=spec.damping_ratio,
        backlash=spec.backlash_from(pair.pressure_angle, pair.operating_pressure_angle),
        coast_stiffness=spec.coast_stiffness,
        rho_infinity=spec.rho_infinity,
        steps_per_mode=spec.steps_per_mode,
        periods=spec.periods,
        record_spans=spec.record_spans,
        steady_tolerance=spec.steady_tolerance,
    )


def dynamic_laws(
    pair: GearPair,
    torque: float,
    spec: DynamicsSpec,
    options: StiffnessOptions = DEFAULT_OPTIONS,
    *,
    deviations: PairDeviations | None = None,
    cracks: Sequence[ToothCrack] = (),
    span: str = "period",
    n_face_slices: int = 1,
    label: str = "",
) -> tuple[MeshLaw, MeshLaw | None]:
    """The mesh law of the pair (and of the healthy pair when cracked) on the dynamics grid."""
    if deviations is not None:
        deviations.resolve(pair)
    span = span_for(span, cracks, deviations)
    n_periods = span_periods(pair, span)
    spp = spec.samples_per_period
    check_size(spp, n_periods, "samples_per_period")
    model = MeshModel.build(
        pair, spp, options, n_periods=n_periods, cracks=cracks, n_face_slices=n_face_slices
    )
    law = MeshLaw.from_model(model, torque, deviations, label=label + (" cracked" if cracks else ""))
    healthy = None
    if cracks:
        healthy = MeshLaw.from_model(model.healthy(), torque, deviations, label=label + " healthy")
    return law, healthy


def iso_for(
    pair: GearPair,
    speeds: np.ndarray | Sequence[float],
    torque: float,
    spec: DynamicsSpec,
    structure: Structure,
    deviations: PairDeviations | None = None,
    warn_range: bool = True,
) -> IsoDynamicFactor:
    """ISO 6336-1 method B K_v at ``speeds`` with the case's reliefs and the spec's deviations."""

    def amount(member: str, kind: str) -> float:
        md = getattr(deviations, member) if deviations is not None else None
        rel = getattr(md.modification, kind) if md is not None else None
        return float(rel.amount) if rel is not None else 0.0

    relief = (
        amount("pinion", "tip"),
        amount("gear", "tip"),
        amount("pinion", "root"),
        amount("gear", "root"),
    )
    return iso_dynamic_factor(
        pair,
        np.asarray(speeds, dtype=float),
        torque,
        structure.equivalent_mass,
        fpb=spec.iso_fpb,
        ffa=spec.iso_ffa,
        relief=relief,
        sigma_hlim=spec.iso_sigma_hlim,
        material=spec.iso_material,
        warn_range=warn_range,
    )


def _response(law: MeshLaw, st: Structure, raw: RawRuns, s: int, spec: DynamicsSpec) -> DynamicResponse:
    assert raw.q is not None and raw.a is not None and raw.force is not None
    assert raw.spring_force is not None and raw.coast_force is not None
    q, a = raw.q[s], raw.a[s]
    n_rec = q.shape[0]
    idx = np.arange(n_rec) % law.n_samples
    angle = np.arange(n_rec) * law.angle_step
    speed = float(raw.speeds[s])
    force = raw.force[s]
    f0 = law.force
    pair = law.pair
    if st.members is None:
        rb1, rb2 = pair.pinion.base_radius, pair.gear.base_radius
        acc1 = rb1**2 * (f0 - force) / st.bodies.pinion_inertia
        acc2 = rb2**2 * (force - f0) / st.bodies.gear_inertia
    else:
        nx, ny = st.line_of_action
        (x1, y1), (x2, y2) = st.members
        acc1 = nx * a[:, x1] + ny * a[:, y1]
        acc2 = nx * a[:, x2] + ny * a[:, y2]
    tp, tg = law.teeth()
    acc = raw.acc[s]
    total_time = acc[4] if acc[4] > 0 else 1.0
    return DynamicResponse(
        label=law.label,
        model=st.name,
        speed=speed,
        torque=law.torque,
        force=f0,
        pinion_angle=angle,
        time=angle / speed,
        dte=q @ st.b,
        lste=law.lste[idx],
        mesh_force=force.copy(),
        pair_force=raw.spring_force[s].reshape(n_rec, law.n_slots, law.n_slices).sum(axis=2),
        coast_force=raw.coast_force[s].copy(),
        angular_te=q[:, -1].copy(),
        acceleration_pinion=acc1,
        acceleration_gear=acc2,
        pinion_tooth=tp[idx],
        gear_tooth=tg[idx],
        dynamic_factor=float(acc[7] / f0),
        contact_loss=float(acc[5] / total_time),
        coast_contact=float(acc[6] / total_time),
        steady=bool(raw.response_spans[s] > 0),
        response_spans=int(max(raw.response_spans[s], 1)),
        settle_periods=float(raw.settle_samples[s] / law.samples_per_period),
        input_work=float(acc[0] + acc[3]),
        dissipated_work=float(acc[1] + acc[2]),
        energy_change=float(raw.energy_end[s] - raw.energy_start[s]),
        error_estimate=float(acc[9]),
        sub_steps=int(raw.n_sub[s]),
        samples_per_period=law.samples_per_period,
        span_periods=law.n_periods,
        n_pinion=pair.pinion.n_teeth,
        n_gear=pair.gear.n_teeth,
        window=spec.spectrum_window,
        damping=raw.damping,
        backlash=raw.backlash,
    )


def respond_law(
    law: MeshLaw,
    structure: Structure,
    speed: float,
    spec: DynamicsSpec,
    integration: Integration | None = None,
) -> DynamicResponse:
    """The steady state of ``law`` on ``structure`` at pinion speed ``speed`` [rad/s]."""
    speed = _speed(speed)
    it = integration or integration_for(law.pair, spec)
    raw = integrate_speeds(law, structure, np.array([speed]), it)
    if raw.response_spans[0] == 0:
        not_steady_warning(raw.speeds * 30 / math.pi)
    return _response(law, structure, raw, 0, spec)


def indicators(
    res: DynamicResponse, spec: DynamicsSpec, member: str, history: dict[str, float] | None = None
) -> dict[str, ConditionIndicators]:
    """Condition indicators of the acceleration and the DTE over a revolution of ``member``."""
    teeth = res.n_pinion if member == "pinion" else res.n_gear
    out = {}
    for name in ("acceleration", "dte"):
        tsa = res.synchronous_average(name, member)
        hist = [history[name]] if history and name in history else []
        out[name] = condition_indicators(
            tsa, teeth, spec.mesh_harmonics, spec.shaft_orders, member, hist, quantity=name
        )
    return out


def _speed(speed: float) -> float:
    from .. import schema

    return float(schema.DYNAMICS["speed_rpm"].check(speed, "speed"))


def _torque(torque: float | None, spec: DynamicsSpec) -> float:
    """``torque`` [N m], else the spec's; one of them is required."""
    torque = torque if torque is not None else spec.torque
    if torque is None:
        raise InputError("no torque: give torque_Nm")
    return torque


def _prepared(
    pair: GearPair,
    torque: float,
    spec: DynamicsSpec,
    options: StiffnessOptions,
    deviations: PairDeviations | None,
    cracks: Sequence[ToothCrack],
    span: str,
    n_face_slices: int,
    label: str,
) -> tuple[MeshLaw, MeshLaw | None, Structure]:
    """The mesh law (and the healthy one when cracked) and the structure a run of ``spec`` needs."""
    law, healthy = dynamic_laws(
        pair,
        torque,
        spec,
        options,
        deviations=deviations,
        cracks=cracks,
        span=span,
        n_face_slices=n_face_slices,
        label=label,
    )
    return law, healthy, structure_for(pair, spec, law.force)


def respond(
    pair: GearPair,
    spec: DynamicsSpec,
    *,
    speed: float | None = None,
    torque: float | None = None,
    options: StiffnessOptions = DEFAULT_OPTIONS,
    deviations: PairDeviations | None = None,
    cracks: Sequence[ToothCrack] = (),
    span: str = "period",
    n_face_slices: int = 1,
    label: str = "",
) -> DynamicAnalysis:
    """The periodic steady state of ``pair`` at pinion ``speed`` [rad/s] (default: the spec's).

    ``torque`` [N m] defaults to the spec's. With cracks the healthy pair runs beside the cracked
    one and both get their condition indicators over a revolution of the cracked member.
    """
    speed = speed if speed is not None else spec.speed
    if speed is None:
        raise InputError("no speed: give speed_rpm in [dynamics] or --speed-rpm")
    speed = _speed(speed)
    torque = _torque(torque, spec)
    law, healthy_law, st = _prepared(
        pair, torque, spec, options, deviations, cracks, span, n_face_slices, label
    )
    it = integration_for(pair, spec)
    res = respond_law(law, st, speed, spec, it)
    member = cracks[0].member if cracks else "pinion"
    if healthy_law is None:
        return DynamicAnalysis(
            result=res, indicators=indicators(res, spec, member), member=member, law=law, structure=st
        )
    healthy = respond_law(healthy_law, st, speed, spec, it)
    hi = indicators(healthy, spec, member)
    ci = indicators(res, spec, member, {k: v.residual_variance for k, v in hi.items()})
    return DynamicAnalysis(
        result=res,
        healthy=healthy,
        indicators=ci,
        healthy_indicators=hi,
        member=member,
        law=law,
        structure=st,
    )


def _speeds(speeds: np.ndarray | Sequence[float]) -> np.ndarray:
    from .. import schema

    arr = np.atleast_1d(np.asarray(speeds, dtype=float)).ravel()
    if arr.size == 0:
        raise InputError("a speed sweep needs at least one speed")
    f = schema.DYNAMICS["speed_rpm"]
    f.check_array(arr, "speed", si=True)
    return np.sort(arr)


def _summaries(
    law: MeshLaw, st: Structure, raw: RawRuns, direction: str, label: str, order: np.ndarray
) -> SpeedSweep:
    assert raw.q is not None and raw.force is not None and raw.spring_force is not None
    dte = raw.q @ st.b  # (S, R)
    acc = raw.acc
    t = np.where(acc[:, 4] > 0, acc[:, 4], 1.0)
    diss = acc[:, 1] + acc[:, 2]
    bal = np.where(
        diss > 0,
        (acc[:, 0] + acc[:, 3] - diss - (raw.energy_end - raw.energy_start)) / np.where(diss > 0, diss, 1.0),
        0.0,
    )
    inv = np.argsort(order)
    return SpeedSweep(
        label=law.label,
        model=st.name,
        direction=direction,
        speed=raw.speeds[inv],
        torque=law.torque,
        force=law.force,
        dynamic_factor=(acc[:, 7] / law.force)[inv],
        max_force=acc[inv, 7],
        min_force=acc[inv, 8],
        max_pair_force=acc[inv, 10],
        contact_loss=(acc[:, 5] / t)[inv],
        coast_contact=(acc[:, 6] / t)[inv],
        dte_rms=np.sqrt(np.mean((dte - dte.mean(axis=1, keepdims=True)) ** 2, axis=1))[inv],
        dte_ptp=np.ptp(dte, axis=1)[inv],
        steady=(raw.response_spans > 0)[inv],
        energy_balance=bal[inv],
        natural_frequency=math.sqrt(law.mean_stiffness / st.equivalent_mass),
        n_pinion=law.pair.pinion.n_teeth,
    )


def sweep_law(
    law: MeshLaw,
    structure: Structure,
    speeds: np.ndarray | Sequence[float],
    spec: DynamicsSpec,
    direction: str = "up",
    integration: Integration | None = None,
) -> SpeedSweep:
    """Steady states of ``law`` over ``speeds`` [rad/s], swept ``direction`` (see :data:`DIRECTIONS`).

    'up' and 'down' start each speed from the end of the previous one (in increasing or
    decreasing order), 'both' runs 'up' and then 'down' from the top speed's state (the result's
    ``down``), 'independent' starts every speed from the static equilibrium.
    """
    if direction not in DIRECTIONS:
        raise InputError(f"direction = {direction!r} is not one of {', '.join(DIRECTIONS)}")
    sp = _speeds(speeds)
    it = integration or integration_for(law.pair, spec)
    if direction == "down":
        order = np.arange(sp.size)[::-1]
        raw = integrate_speeds(law, structure, sp[order], it, continuation=True)
        out = _summaries(law, structure, raw, "down", law.label, order)
    else:
        order = np.arange(sp.size)
        raw = integrate_speeds(law, structure, sp, it, continuation=direction != "independent")
        out = _summaries(law, structure, raw, "up" if direction == "both" else direction, law.label, order)
        if direction == "both":
            rorder = np.arange(sp.size)[::-1]
            raw_d = integrate_speeds(law, structure, sp[rorder], it, continuation=True, initial=raw.final)
            down = _summaries(law, structure, raw_d, "down", law.label, rorder)
            out = dataclasses.replace(out, down=down)
    missing = ~out.steady if out.down is None else ~(out.steady & out.down.steady)
    not_steady_warning(out.speed_rpm[missing])
    return out


def speed_sweep(
    pair: GearPair,
    speeds: np.ndarray | Sequence[float],
    spec: DynamicsSpec,
    *,
    direction: str = "up",
    torque: float | None = None,
    options: StiffnessOptions = DEFAULT_OPTIONS,
    deviations: PairDeviations | None = None,
    cracks: Sequence[ToothCrack] = (),
    span: str = "period",
    n_face_slices: int = 1,
    label: str = "",
    iso: bool = True,
) -> SpeedSweep:
    """Kv and the other summaries over pinion ``speeds`` [rad/s], with ISO 6336-1 method B beside them."""
    torque = _torque(torque, spec)
    sp = _speeds(speeds)
    law, _, st = _prepared(pair, torque, spec, options, deviations, cracks, span, n_face_slices, label)
    out = sweep_law(law, st, sp, spec, direction)
    if iso:
        out = dataclasses.replace(out, iso=iso_for(pair, sp, torque, spec, st, deviations))
    return out


def run_up(
    pair: GearPair,
    speed_start: float,
    speed_end: float,
    spec: DynamicsSpec,
    *,
    torque: float | None = None,
    options: StiffnessOptions = DEFAULT_OPTIONS,
    deviations: PairDeviations | None = None,
    cracks: Sequence[ToothCrack] = (),
    span: str = "period",
    n_face_slices: int = 1,
    label: str = "",
) -> RunUp:
    """A run-up from ``speed_start`` to ``speed_end`` [rad/s] over ``spec.ramp_time`` seconds."""
    speed_start, speed_end = _speed(speed_start), _speed(speed_end)
    torque = _torque(torque, spec)
    law, _, st = _prepared(pair, torque, spec, options, deviations, cracks, span, n_face_slices, label)
    it = integration_for(pair, spec)
    raw = integrate_profile(law, st, speed_start, speed_end, spec.ramp_time, it)
    dte = raw.q @ st.b
    spp = law.samples_per_period
    n_per = (raw.force.size - 1) // spp
    f = raw.force[: n_per * spp].reshape(n_per, spp)
    sp = raw.speed[: n_per * spp].reshape(n_per, spp).mean(axis=1)
    loss = float(raw.acc[5] / raw.acc[4]) if raw.acc[4] > 0 else 0.0
    return RunUp(
        label=law.label,
        model=st.name,
        time=raw.time,
        speed=raw.speed,
        pinion_angle=np.arange(raw.force.size) * law.angle_step,
        dte=dte,
        mesh_force=raw.force,
        force=law.force,
        torque=law.torque,
        period_speed=sp,
        period_factor=f.max(axis=1) / law.force,
        contact_loss=loss,
    )
