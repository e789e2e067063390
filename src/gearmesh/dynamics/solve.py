"""Running the integrator: one speed, many speeds (independent or swept up/down), a run-up.

The mesh damping is ``c_m = 2 zeta sqrt(k_mean m_e)`` on the mean static tangent stiffness
``k_mean`` and the equivalent mass ``m_e``; spring ``j`` gets ``c_j = c_m k_j / k_mean`` while it
is in contact (so the damping of the whole mesh is ``c_m`` when its contacting stiffness is
``k_mean``), and none out of contact. Each run starts from the static equilibrium at pinion
angle 0 (``delta`` = LSTE, at rest) or, in a sweep up or down, from the end of the previous
speed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError, warn
from . import kernel
from .law import MeshLaw
from .model import Structure

__all__ = ["Integration", "RawProfile", "RawRuns", "integrate_profile", "integrate_speeds"]

MAX_RECORD_VALUES = 200_000_000  # recorded floats of one call (about 1.6 GB)
MAX_STEPS = 20_000_000_000  # sub-steps of one call


@dataclass(frozen=True, kw_only=True, slots=True)
class Integration:
    """The numerical and damping choices of a run (SI); see :class:`~.spec.DynamicsSpec`."""

    damping_ratio: float = 0.05
    backlash: float | None = None
    coast_stiffness: str = "drive"
    rho_infinity: float = 1.0
    steps_per_mode: int = 64
    periods: int = 200
    record_spans: int = 4
    steady_tolerance: float = 1e-6


@dataclass(frozen=True, kw_only=True, eq=False)
class RawRuns:
    """Arrays of constant-speed runs (S speeds, R recorded samples, D coordinates, M springs)."""

    speeds: np.ndarray
    q: np.ndarray | None  # (S, R, D)
    a: np.ndarray | None  # (S, R, D)
    force: np.ndarray | None  # (S, R)
    spring_force: np.ndarray | None  # (S, R, M)
    coast_force: np.ndarray | None  # (S, R)
    acc: np.ndarray  # (S, n_acc)
    settle_samples: np.ndarray  # (S,)
    response_spans: np.ndarray  # (S,) 1 or 2 (periodic), 0 (not steady)
    energy_start: np.ndarray
    energy_end: np.ndarray
    final: np.ndarray  # (S, 4, D)
    n_sub: np.ndarray  # (S,)
    damping: float  # c_m [N s/m]
    backlash: float | None
    omega_max: float


@dataclass(frozen=True, kw_only=True, eq=False)
class RawProfile:
    """Arrays of one run along a speed profile (N + 1 samples)."""

    speed: np.ndarray
    time: np.ndarray
    q: np.ndarray
    a: np.ndarray
    force: np.ndarray
    acc: np.ndarray
    damping: float


def _coast(law: MeshLaw, how: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    if how == "drive":
        ks, ke = law.interval_stiffness
        return (
            np.ascontiguousarray(ks),
            np.ascontiguousarray(ke),
            np.zeros(ks.shape),
            np.zeros(ks.shape),
        )
    if how == "mean":
        km = np.full((law.n_samples, 1), law.mean_stiffness)
        return km, km.copy(), np.zeros((law.n_samples, 1)), np.zeros((law.n_samples, 1))
    raise InputError(f"coast_stiffness = {how!r} is not one of drive, mean")


def _common(law: MeshLaw, st: Structure, it: Integration) -> dict[str, object]:
    law.check_backlash(it.backlash)
    kc0, kc1, ec0, ec1 = (
        _coast(law, it.coast_stiffness)
        if it.backlash is not None
        else (
            np.zeros((law.n_samples, 1)),
            np.zeros((law.n_samples, 1)),
            np.zeros((law.n_samples, 1)),
            np.zeros((law.n_samples, 1)),
        )
    )
    kmean = law.mean_stiffness
    cm = 2.0 * it.damping_ratio * math.sqrt(kmean * st.equivalent_mass)
    am, af, beta, gamma = kernel.alpha_parameters(it.rho_infinity)
    return {
        "k0": np.ascontiguousarray(law.interval_stiffness[0]),
        "k1": np.ascontiguousarray(law.interval_stiffness[1]),
        "e0": np.ascontiguousarray(law.interval_errors[0]),
        "e1": np.ascontiguousarray(law.interval_errors[1]),
        "ed0": np.ascontiguousarray(law.interval_slopes[0]),
        "ed1": np.ascontiguousarray(law.interval_slopes[1]),
        "kc0": kc0,
        "kc1": kc1,
        "ec0": ec0,
        "ec1": ec1,
        "cfac": cm / kmean,
        "jb": it.backlash if it.backlash is not None else 0.0,
        "dtheta": law.angle_step,
        "span": law.n_samples,
        "mm": np.ascontiguousarray(st.mass),
        "cm": np.ascontiguousarray(st.damping),
        "km": np.ascontiguousarray(st.stiffness),
        "b": np.ascontiguousarray(st.b),
        "f0": np.ascontiguousarray(st.f0),
        "am": am,
        "af": af,
        "beta": beta,
        "gamma": gamma,
        "_damping": cm,
    }


def _n_sub(law: MeshLaw, omega_max: float, steps_per_mode: int, speed: np.ndarray) -> np.ndarray:
    """Sub-steps per grid interval so that the highest mode has ``steps_per_mode`` steps a period."""
    n = np.ceil(law.angle_step * omega_max * steps_per_mode / (2.0 * math.pi * speed) - 1e-9)
    # held below 2^62 so that the cast cannot wrap (a speed of 1e-300 rad/s asks for ~1e300); the
    # step count of such a run is then far above MAX_STEPS and refused by the caller
    return np.clip(n, 1.0, 2.0**62).astype(np.int64)


def run_steps(law: MeshLaw, st: Structure, speeds: np.ndarray, it: Integration) -> float:
    """Time steps at most of :func:`integrate_speeds` with these arguments (settling and recording
    every speed), the figure its :data:`MAX_STEPS` bound applies to."""
    n_sub = _n_sub(
        law, st.highest_frequency(law.peak_stiffness), it.steps_per_mode, np.asarray(speeds, dtype=float)
    )
    spans_settle = max(2, math.ceil(it.periods / law.n_periods))
    return float(np.sum(n_sub)) * (spans_settle + it.record_spans) * law.n_samples


def integrate_speeds(
    law: MeshLaw,
    st: Structure,
    speeds: np.ndarray,
    it: Integration,
    *,
    continuation: bool = False,
    store: bool = True,
    initial: np.ndarray | None = None,
) -> RawRuns:
    """Constant-speed runs at ``speeds`` [rad/s] to the periodic steady state, then recorded.

    ``continuation`` starts each speed from the end of the previous one (a sweep up or down in
    the order given); otherwise each starts from the static equilibrium (or ``initial``, the
    ``final`` array of an earlier call for its last speed).
    """
    speeds = np.ascontiguousarray(np.asarray(speeds, dtype=float).ravel())
    if speeds.size == 0 or np.any(~(speeds > 0)) or not np.all(np.isfinite(speeds)):
        raise InputError("speeds must be finite and > 0")
    c = _common(law, st, it)
    damping = float(c.pop("_damping"))  # type: ignore[arg-type]
    omega_max = st.highest_frequency(law.peak_stiffness)
    n_sub = _n_sub(law, omega_max, it.steps_per_mode, speeds)
    span = law.n_samples
    spans_settle = max(2, math.ceil(it.periods / law.n_periods))  # at least one comparison after the start
    max_settle = spans_settle * span
    n_record = it.record_spans * span
    s_count = speeds.size
    nd = st.n_dofs
    m = law.n_springs
    total_steps = run_steps(law, st, speeds, it)
    if total_steps > MAX_STEPS:
        raise InputError(
            f"the run needs about {total_steps:.3g} time steps (limit {MAX_STEPS:.3g}); ask for fewer periods, "
            "speeds or samples, or higher speeds"
        )
    if store and s_count * n_record * (2 * nd + m + 2) > MAX_RECORD_VALUES:
        raise InputError(
            f"recording {s_count} speeds x {n_record} samples needs too much memory; ask for fewer record_spans"
        )
    q0 = st.static_state(float(law.lste[0]), law.force)
    qi = np.tile(q0, (s_count, 1))
    vi = np.zeros((s_count, nd))
    ai = np.zeros((s_count, nd))
    fi = np.full(s_count, law.force)
    if initial is not None:
        qi[:] = initial[-1, 0]
        vi[:] = initial[-1, 1]
        ai[:] = initial[-1, 2]
        fi[:] = initial[-1, 3, 0]
    h = law.angle_step / n_sub / speeds
    sinvs = np.stack(
        [
            kernel.effective_inverse(
                st.mass,
                st.damping,
                st.stiffness,
                float(hh),
                float(c["am"]),  # type: ignore[arg-type]
                float(c["af"]),  # type: ignore[arg-type]
                float(c["beta"]),  # type: ignore[arg-type]
                float(c["gamma"]),  # type: ignore[arg-type]
            )
            for hh in h
        ]
    )
    scale_delta = max(float(np.max(np.abs(law.lste))), law.force / law.mean_stiffness)
    qscale = np.maximum(np.abs(q0), 1e-3 * scale_delta)
    qscale[-1] = scale_delta
    vscale = qscale * (2.0 * math.pi / law.pair.mesh_period)
    shape_r = (s_count, n_record) if store else (1, 1)
    rec_q = np.zeros((*shape_r, nd))
    rec_a = np.zeros((*shape_r, nd))
    rec_f = np.zeros(shape_r)
    rec_spring = np.zeros((*shape_r, m))
    rec_coast = np.zeros(shape_r)
    acc = np.zeros((s_count, 16))
    info = np.zeros((s_count, 4))
    final = np.zeros((s_count, 4, max(nd, 1)))
    kernel.run_constant(
        **c,
        omegas=speeds,
        n_subs=n_sub,
        sinvs=sinvs,
        q_init=qi,
        v_init=vi,
        a_init=ai,
        f_init=fi,
        continuation=continuation,
        max_settle=max_settle,
        tol=it.steady_tolerance,
        qscale=qscale,
        vscale=vscale,
        n_record=n_record,
        store=store,
        rec_q=rec_q,
        rec_a=rec_a,
        rec_f=rec_f,
        rec_spring=rec_spring,
        rec_coast=rec_coast,
        acc=acc,
        info=info,
        final=final,
    )
    return RawRuns(
        speeds=speeds,
        q=rec_q if store else None,
        a=rec_a if store else None,
        force=rec_f if store else None,
        spring_force=rec_spring if store else None,
        coast_force=rec_coast if store else None,
        acc=acc,
        settle_samples=info[:, 0].astype(np.int64),
        response_spans=info[:, 1].astype(np.int64),
        energy_start=info[:, 2],
        energy_end=info[:, 3],
        final=final,
        n_sub=n_sub,
        damping=damping,
        backlash=it.backlash,
        omega_max=omega_max,
    )


def integrate_profile(
    law: MeshLaw, st: Structure, speed_start: float, speed_end: float, duration: float, it: Integration
) -> RawProfile:
    """A run-up (or run-down) with the speed linear in time from ``speed_start`` to ``speed_end`` [rad/s].

    The grid fixes the pinion angle of every sample; with ``Omega(t) = Omega0 + alpha t`` the
    speed at angle ``theta`` is ``sqrt(Omega0^2 + 2 alpha theta)``. The run starts from the
    static equilibrium; the mean transmitted load is taken to stay F0 (the drive supplies the
    torque that accelerates the inertias).
    """
    for name, val in (("speed_start", speed_start), ("speed_end", speed_end), ("duration", duration)):
        if not (val > 0 and math.isfinite(val)):
            raise InputError(f"{name} = {val!r} must be finite and > 0")
    c = _common(law, st, it)
    damping = float(c.pop("_damping"))  # type: ignore[arg-type]
    alpha = (speed_end - speed_start) / duration
    angle = 0.5 * (speed_start + speed_end) * duration
    n_steps = max(1, math.ceil(angle / law.angle_step))
    if n_steps > 50_000_000:
        raise InputError(
            f"the run-up spans {n_steps:,} samples (limit 50,000,000); shorten ramp_time_s or lower the speeds"
        )
    theta = np.arange(n_steps + 1) * law.angle_step
    if alpha != 0:
        om = np.maximum(np.sqrt(np.maximum(speed_start**2 + 2.0 * alpha * theta, 0.0)), 1e-9)
        time = (om - speed_start) / alpha
    else:
        om = np.full(theta.shape, speed_start)
        time = theta / speed_start
    omega_max = st.highest_frequency(law.peak_stiffness)
    n_sub = _n_sub(law, omega_max, it.steps_per_mode, np.minimum(om[:-1], om[1:]))
    if float(np.sum(n_sub)) > MAX_STEPS:
        raise InputError("the run-up needs too many time steps; shorten ramp_time_s or raise the start speed")
    nd = st.n_dofs
    q = st.static_state(float(law.lste[0]), law.force)
    v = np.zeros(nd)
    a = np.zeros(nd)
    fstate = np.array([law.force])
    rec_q = np.zeros((n_steps + 1, nd))
    rec_a = np.zeros((n_steps + 1, nd))
    rec_f = np.zeros(n_steps + 1)
    acc = np.zeros(16)
    acc[8] = 1e300
    kernel.run_profile(
        **c,
        omega=om,
        n_subs=n_sub,
        q=q,
        v=v,
        a=a,
        fstate=fstate,
        rec_q=rec_q,
        rec_a=rec_a,
        rec_f=rec_f,
        acc=acc,
    )
    return RawProfile(speed=om, time=time, q=rec_q, a=rec_a, force=rec_f, acc=acc, damping=damping)


def not_steady_warning(speeds_rpm: np.ndarray) -> None:
    """Warn about the speeds whose response did not become periodic within the periods run."""
    if speeds_rpm.size:
        shown = ", ".join(f"{v:.6g}" for v in speeds_rpm[:5]) + (" ..." if speeds_rpm.size > 5 else "")
        warn(
            f"no periodic steady state within the periods run at {speeds_rpm.size} speed(s) ({shown} rpm); "
            "the last spans are reported (raise periods, or the response is not periodic)"
        )
