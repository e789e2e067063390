"""ISO 1328-1:2013 flank tolerances, random deviations within a tolerance class, and many such
samples at once for Monte Carlo studies.

Sampling model (every choice below is an option or documented in ``docs/montecarlo.md``):

* the tolerances of clause 5.3 for the class: single pitch ``fpT``, cumulative (total) pitch
  ``FpT``, profile slope ``fHaT`` and profile form ``ffaT`` (:func:`iso1328_tolerances`);
  class 0 is not ISO's: every tolerance is zero, the nominal gear;
* each tooth's single pitch deviation ``f_pt`` and profile slope deviation ``f_Ha`` are drawn
  independently, uniform over [-T, T] or normal with ``T = 3 sigma`` truncated at ``T``
  (``distribution``); the single pitch deviations are made to close around the gear (their mean
  removed) and the set is scaled down when needed so that every ``|f_pt| <= fpT`` and the range
  of the cumulative pitch deviation ``<= FpT``: every sample is a gear that passes inspection;
* the profile form deviation of each tooth is a sine of ``form_waves`` waves over the active
  profile, of peak-to-valley uniform in [0, ffaT] (or half-normal, truncated, for ``normal``) and
  a uniform phase;
* with ``helix`` (:func:`random_deviations`), the helix slope deviation ``f_Hbeta`` of each tooth
  uniform in [-fHbetaT, fHbetaT] and its helix form deviation a one-wave sine across the face of
  peak-to-valley uniform in [0, fFbetaT] with a uniform phase, drawn after the profile and pitch
  deviations (so those do not change).

Sample ``i`` of a study with root seed ``seed`` draws from its own stream,
``numpy.random.default_rng(numpy.random.SeedSequence(seed, spawn_key=(i,)))``, which is exactly
``SeedSequence(seed).spawn(n)[i]``: its deviations depend on ``(seed, i)`` only, never on how
the samples are chunked or which worker draws them.

References
----------
ISO 1328-1:2013, Cylindrical gears - ISO system of flank tolerance classification - Part 1:
Definitions and allowable values of deviations relevant to flanks of gear teeth, clause 5.3.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from .. import schema
from ..errors import InputError
from ..geometry import Gear, GearPair
from .lead import helix_form_wave
from .relief import ProfileModification, _rolls
from .teeth import MemberDeviations, PairDeviations, tooth_numbers

__all__ = [
    "DISTRIBUTIONS",
    "DeviationSamples",
    "draw_member",
    "helix_from_uniforms",
    "iso1328_tolerances",
    "member_from_uniforms",
    "random_deviations",
    "sample_deviations",
    "sample_seed",
]

DISTRIBUTIONS: tuple[str, ...] = schema.montecarlo.DISTRIBUTION.choices
_MEMBER_KEYS = ("position", "profile_slope", "profile_form", "form_phase")


def _iso_round(v: float) -> float:
    """ISO 1328-1:2013 rounding: >10 um to 1 um, 5-10 um to 0.5 um, <5 um to 0.1 um."""
    if v > 10.0:
        return float(round(v))
    if v >= 5.0:
        return round(v * 2.0) / 2.0
    return round(v, 1)


def iso1328_tolerances(gear: Gear, flank_class: int) -> dict[str, float]:
    """Flank tolerances of ISO 1328-1:2013 clause 5.3 for ``flank_class`` 1..11 [m] (0: all zero).

    fpT = (0.001 d + 0.4 m + 5) sqrt(2)^(A-5), FpT = (0.002 d + 0.55 sqrt(d) + 0.7 m + 12) sqrt(2)^(A-5),
    fHaT = (0.4 m + 0.001 d + 4) sqrt(2)^(A-5), ffaT = (0.55 m + 5) sqrt(2)^(A-5),
    fHbetaT = (0.05 sqrt(d) + 0.35 sqrt(b) + 4) sqrt(2)^(A-5), fFbetaT = (0.07 sqrt(d) + 0.45 sqrt(b) + 4)
    sqrt(2)^(A-5), d, m and the face width b in mm, results in um rounded as the standard says. The formulas are quoted from secondary sources
    (the standard's text was not available to check). Class 0 is not ISO's: a gear without
    deviations, every tolerance zero.
    """
    a = schema.montecarlo.TOLERANCE_CLASS.check(flank_class, "tolerance class")
    keys = ("single_pitch", "cumulative_pitch", "profile_slope", "profile_form", "helix_slope", "helix_form")
    if a == 0:
        return dict.fromkeys(keys, 0.0)
    d = 2.0 * gear.pitch_radius * 1e3
    m = gear.module * 1e3
    b = gear.face_width * 1e3
    f = math.sqrt(2.0) ** (a - 5)
    vals = {
        "single_pitch": (0.001 * d + 0.4 * m + 5.0) * f,
        "cumulative_pitch": (0.002 * d + 0.55 * math.sqrt(d) + 0.7 * m + 12.0) * f,
        "profile_slope": (0.4 * m + 0.001 * d + 4.0) * f,
        "profile_form": (0.55 * m + 5.0) * f,
        "helix_slope": (0.05 * math.sqrt(d) + 0.35 * math.sqrt(b) + 4.0) * f,
        "helix_form": (0.07 * math.sqrt(d) + 0.45 * math.sqrt(b) + 4.0) * f,
    }
    return {k: _iso_round(v) * 1e-6 for k, v in vals.items()}


_TAIL = 0.0013498980316300946  # Phi(-3): the normal's mass below -3 sigma


def _spread(u: np.ndarray, distribution: str) -> np.ndarray:
    """Uniform draws ``u`` in [0, 1) as deviations in [-1, 1]: uniform, or normal of sigma 1/3
    truncated at +-1 (by the inverse CDF, so one uniform draw makes one deviation)."""
    if distribution == "uniform":
        return -1.0 + 2.0 * u
    from scipy.special import ndtri

    return np.asarray(ndtri(_TAIL + (1.0 - 2.0 * _TAIL) * u) / 3.0)


def member_from_uniforms(
    tol: Mapping[str, float], u: np.ndarray, distribution: str = "uniform"
) -> dict[str, np.ndarray]:
    """Per-tooth deviations of many samples of one member from their uniform draws (module docstring).

    ``u`` has shape (samples, 4, z): the draws of the single pitch, profile slope, profile form
    and form phase of each tooth, in that order. Returns ``position`` (cumulative pitch, tooth 1
    the reference) [m], ``profile_slope`` [m], ``profile_form`` (peak-to-valley) [m] and
    ``form_phase`` [rad], each of shape (samples, z); every row depends on its own draws only.
    """
    schema.montecarlo.DISTRIBUTION.check(distribution, "distribution")
    f = _spread(u[:, 0], distribution) * tol["single_pitch"]
    f -= f.mean(axis=1, keepdims=True)
    pos = np.concatenate([np.zeros((len(f), 1)), np.cumsum(f[:, 1:], axis=1)], axis=1)
    scale = np.minimum(
        1.0,
        np.minimum(
            tol["single_pitch"] / np.maximum(np.max(np.abs(f), axis=1), 1e-300),
            tol["cumulative_pitch"] / np.maximum(np.ptp(pos, axis=1), 1e-300),
        ),
    )
    form = 0.0 + 1.0 * u[:, 2] if distribution == "uniform" else np.abs(_spread(u[:, 2], distribution))
    return {
        "position": pos * scale[:, None],
        "profile_slope": _spread(u[:, 1], distribution) * tol["profile_slope"],
        "profile_form": form * tol["profile_form"],
        "form_phase": 0.0 + 2.0 * math.pi * u[:, 3],
    }


def helix_from_uniforms(
    tol: Mapping[str, float], u: np.ndarray, distribution: str = "uniform"
) -> dict[str, np.ndarray]:
    """Per-tooth helix deviations of many samples of one member from their uniform draws.

    ``u`` has shape (samples, 3, z): the draws of the helix slope, helix form and helix form
    phase of each tooth. Returns ``helix_slope`` f_Hbeta in [-fHbetaT, fHbetaT] [m],
    ``helix_form`` f_Fbeta (peak-to-valley of a one-wave sine across the face) in [0, fFbetaT]
    [m] and ``helix_form_phase`` [rad], each (samples, z). With ``uniform`` these are exactly
    the draws of :func:`random_deviations` with ``helix``; ``normal`` spreads them as
    :func:`member_from_uniforms` spreads the profile slope and form.
    """
    schema.montecarlo.DISTRIBUTION.check(distribution, "distribution")
    form = u[:, 1] if distribution == "uniform" else np.abs(_spread(u[:, 1], distribution))
    return {
        "helix_slope": _spread(u[:, 0], distribution) * tol["helix_slope"],
        "helix_form": form * tol["helix_form"],
        "helix_form_phase": 2.0 * math.pi * u[:, 2],
    }


def draw_member(
    tol: Mapping[str, float], n_teeth: int, rng: np.random.Generator, distribution: str = "uniform"
) -> dict[str, np.ndarray]:
    """One member's per-tooth deviations within tolerances ``tol`` [m], drawn from ``rng``.

    ``4 n_teeth`` uniform draws, in the order of :func:`member_from_uniforms`, each array of
    ``n_teeth`` values.
    """
    u = rng.random((1, 4, n_teeth))
    return {k: v[0] for k, v in member_from_uniforms(tol, u, distribution).items()}


def random_deviations(
    gear: Gear,
    flank_class: int,
    seed: int,
    modification: ProfileModification | None = None,
    *,
    helix: bool = False,
) -> MemberDeviations:
    """Random per-tooth deviations within ISO 1328-1 ``flank_class``, reproducible from ``seed``.

    Single pitch deviations are uniform in [-fpT, fpT], made to close around the gear and scaled
    down if needed so that every |f_pt| <= fpT and the cumulative range <= FpT; profile slope is
    uniform in [-fHaT, fHaT]; profile form is a one-wave sine of peak-to-valley uniform in
    [0, ffaT] with a uniform phase (:func:`draw_member`). With ``helix``, then (from the same
    stream, after those) the helix slope uniform in [-fHbetaT, fHbetaT] and a one-wave helix form
    sine of peak-to-valley uniform in [0, fFbetaT] with a uniform phase, per tooth.
    """
    tol = iso1328_tolerances(gear, flank_class)
    rng = np.random.default_rng(schema.deviations.ERRORS["seed"].check(seed, "seed"))
    d = draw_member(tol, gear.n_teeth, rng)
    devs = MemberDeviations(
        modification=modification or ProfileModification(),
        position=d["position"],
        profile_slope=d["profile_slope"],
        profile_form=d["profile_form"],
        form_phase=d["form_phase"],
    )
    if not helix:
        return devs
    u = rng.random((3, gear.n_teeth))
    return dataclasses.replace(
        devs,
        helix_slope=(-1.0 + 2.0 * u[0]) * tol["helix_slope"],
        helix_form=u[1] * tol["helix_form"],
        helix_form_phase=2.0 * math.pi * u[2],
    )


# --- many samples ---------------------------------------------------------------------------------


def sample_seed(seed: int, index: int) -> np.random.SeedSequence:
    """The seed sequence of sample ``index``: ``SeedSequence(seed).spawn(index + 1)[index]``, made directly.

    Examples
    --------
    >>> import numpy as np
    >>> child = np.random.SeedSequence(7).spawn(4)[3]
    >>> bool(np.array_equal(sample_seed(7, 3).generate_state(4), child.generate_state(4)))
    True
    """
    seed = schema.montecarlo.SEED.check(seed, "seed")
    if isinstance(index, bool) or not isinstance(index, (int, np.integer)) or index < 0:
        raise InputError(f"sample index = {index!r} must be a whole number >= 0")
    return np.random.SeedSequence(seed, spawn_key=(int(index),))


@dataclass(frozen=True, kw_only=True, slots=True, eq=False)
class DeviationSamples:
    """Per-tooth deviations of both members for many samples (arrays (samples, z), SI).

    ``pinion`` and ``gear`` map ``position``, ``profile_slope``, ``profile_form`` [m] and
    ``form_phase`` [rad] to arrays of one row per sample, and, when the helix was drawn,
    ``helix_slope``, ``helix_form`` [m] and ``helix_form_phase`` [rad] too; :meth:`errors`
    evaluates them at the springs of a mesh without face slices as
    :meth:`gearmesh.deviations.ResolvedDeviations.errors` does for one sample,
    :meth:`face_errors` at face slices (lead deviations included), and :meth:`deviations`
    gives one sample as :class:`PairDeviations`.
    """

    pinion: dict[str, np.ndarray]
    gear: dict[str, np.ndarray]
    first: int = 0
    form_waves: float = 1.0
    helix_form_waves: float = 1.0

    @property
    def has_helix(self) -> bool:
        """True if the helix deviations were drawn."""
        return "helix_slope" in self.pinion

    @property
    def n_samples(self) -> int:
        """Number of samples (rows)."""
        return int(self.pinion["position"].shape[0])

    def __repr__(self) -> str:
        z1 = self.pinion["position"].shape[1]
        z2 = self.gear["position"].shape[1]
        return f"DeviationSamples({self.n_samples} samples from {self.first}, teeth {z1}/{z2})"

    def deviations(self, row: int, modification: ProfileModification | None = None) -> PairDeviations:
        """Sample ``row`` (0-based in this set) as :class:`PairDeviations`, with ``modification`` on both."""
        mod = modification or ProfileModification()

        def member(d: dict[str, np.ndarray]) -> MemberDeviations:
            def helix(key: str) -> np.ndarray | None:
                return np.array(d[key][row]) if key in d else None

            return MemberDeviations(
                modification=mod,
                form_waves=self.form_waves,
                position=np.array(d["position"][row]),
                profile_slope=np.array(d["profile_slope"][row]),
                profile_form=np.array(d["profile_form"][row]),
                form_phase=np.array(d["form_phase"][row]),
                helix_slope=helix("helix_slope"),
                helix_form=helix("helix_form"),
                helix_form_phase=helix("helix_form_phase"),
                helix_form_waves=self.helix_form_waves,
            )

        return PairDeviations(pinion=member(self.pinion), gear=member(self.gear))

    def errors(self, pair: GearPair, s: np.ndarray, pair_index: np.ndarray) -> np.ndarray:
        """Composite errors [m] of every sample at LOA positions ``s`` of pairs ``pair_index``:
        shape (samples, *broadcast(s, pair_index)); the per-tooth terms of Eq. 23 (position,
        profile slope and form of both members), added in the order of the single-sample path."""
        s = np.asarray(s, dtype=float)
        tp, tg = tooth_numbers(pair, np.asarray(pair_index))
        shape = np.broadcast_shapes(s.shape, np.shape(pair_index))
        tp = np.broadcast_to(tp, shape) - 1
        tg = np.broadcast_to(tg, shape) - 1
        xi_g = pair.line_of_action_length - s
        e = self._profile(pair, "pinion", tp, s) + self.pinion["position"][:, tp]
        return e + self._profile(pair, "gear", tg, xi_g) + self.gear["position"][:, tg]

    def periodic_errors(self, pair: GearPair, s: np.ndarray, pair_index: np.ndarray) -> np.ndarray:
        """:meth:`errors` on a grid that repeats every mesh period: shape (samples, K, Q, N).

        The spring ``(k, q, n)`` is pair ``pair_index[k, n]`` (K periods x N slots) at position
        ``s[q, n]`` (Q positions per period x N slots), as on the grid of
        :class:`~gearmesh.mesh.ContactGrid`. The per-tooth values are gathered once per pair
        rather than once per position, and the form sine is expanded,
        ``sin(a + phase) = sin a cos phase + cos a sin phase``; the result equals :meth:`errors`
        to rounding (1e-14 of the largest error), not bitwise.
        """
        s = np.asarray(s, dtype=float)
        tp, tg = tooth_numbers(pair, np.asarray(pair_index))
        e = self._periodic(pair, "pinion", tp - 1, s)
        return e + self._periodic(pair, "gear", tg - 1, pair.line_of_action_length - s)

    def _periodic(self, pair: GearPair, member: str, tooth: np.ndarray, xi: np.ndarray) -> np.ndarray:
        r = _rolls(pair, member)  # type: ignore[arg-type]
        d = self.pinion if member == "pinion" else self.gear
        u = (xi - r.sap) / (r.eap - r.sap)  # (Q, N)
        a = 2 * math.pi * self.form_waves * u
        half = 0.5 * d["profile_form"]
        coef = (
            d["position"],
            d["profile_slope"],
            half * np.cos(d["form_phase"]),
            half * np.sin(d["form_phase"]),
        )
        c = [x[:, tooth][:, :, None, :] for x in coef]  # (B, K, 1, N)
        return c[0] + c[1] * u + c[2] * np.sin(a) + c[3] * np.cos(a)

    def face_errors(
        self,
        pair: GearPair,
        s: np.ndarray,
        pair_index: np.ndarray,
        z: np.ndarray,
        z_index: np.ndarray,
    ) -> np.ndarray:
        """Composite errors [m] of every sample at springs on face slices, lead deviations included.

        The spring at LOA position ``s`` of pair ``pair_index`` lies at ``z[z_index]`` [m] from
        face A (``s``, ``pair_index`` and ``z_index`` broadcast; ``z`` (L,) are the few distinct
        distances, the slice centres). Returns (samples, *broadcast shape). The per-tooth
        profile terms are gathered at the shape of ``pair_index`` and the profile basis is
        evaluated at the shape of ``s``, the form sine expanded as in :meth:`periodic_errors`:
        a ``pair_index`` of shape (P, N, 1) against ``s`` of (P, N, S) gathers once per pair,
        not once per slice, and ``s`` of one mesh period (1, Q, N, S) against ``pair_index``
        (K, Q, N, 1) evaluates the basis once per period. The helix slope and form of each tooth
        are tabulated at the distances ``z`` once (:meth:`lead_table`) and gathered. Equal to
        the single-sample path to rounding (1e-14 of the largest error), not bitwise.
        """
        s = np.asarray(s, dtype=float)
        tp, tg = tooth_numbers(pair, np.asarray(pair_index))
        e = self._expanded(pair, "pinion", tp - 1, s)
        e = e + self._expanded(pair, "gear", tg - 1, pair.line_of_action_length - s)
        if self.has_helix:
            zi = np.asarray(z_index)
            e = e + self.lead_table(pair, "pinion", z)[:, tp - 1, zi]
            e = e + self.lead_table(pair, "gear", z)[:, tg - 1, zi]
        return e

    def folded_face_errors(
        self,
        pair: GearPair,
        s: np.ndarray,
        pair_index: np.ndarray,
        z: np.ndarray,
        z_index: np.ndarray,
    ) -> np.ndarray:
        """:meth:`face_errors` of points that repeat every mesh period: shape (samples, K, R, N, S).

        ``s`` (1, R, N, S') holds the positions of one period (S' = S, or 1 when the slices of a
        pair share their position), ``pair_index`` (K, R or 1, N, 1) the pairs of every period and
        ``z_index`` (S,) the slices. The position and profile terms of both members are seven
        coefficients per sample and tooth pair (the constant, and u, sin a, cos a of each member)
        against their basis at the positions of one period: one matrix product per (r, n) over
        the samples and periods, instead of a pass over every spring per term. Equal to
        :meth:`face_errors` to rounding.
        """
        s = np.asarray(s, dtype=float)
        idx = np.asarray(pair_index)
        b = self.n_samples
        k, r1, n, _ = idx.shape
        r, s1 = s.shape[1], s.shape[3]
        tp, tg = (t[..., 0] - 1 for t in tooth_numbers(pair, idx))  # (K, R', N)
        cp, cg = self._coefficients("pinion", tp), self._coefficients("gear", tg)
        c = np.stack([cp[0] + cg[0], cp[1], cp[2], cp[3], cg[1], cg[2], cg[3]], axis=-1)  # (B, K, R', N, 7)
        phi = [np.ones(s.shape[1:])]
        for member, xi in (("pinion", s[0]), ("gear", pair.line_of_action_length - s[0])):
            rl = _rolls(pair, member)  # type: ignore[arg-type]
            u = (xi - rl.sap) / (rl.eap - rl.sap)
            a = 2 * math.pi * self.form_waves * u
            phi += [u, np.sin(a), np.cos(a)]
        basis = np.stack(phi, axis=-2)  # (R, N, 7, S')
        ct = np.moveaxis(c.reshape(b * k, r1, n, 7), 0, 2)  # (R', N, B K, 7)
        e = np.moveaxis(ct @ basis, 2, 0).reshape(b, k, r, n, s1)  # (B, K, R, N, S')
        if self.has_helix:
            zi = np.asarray(z_index)
            lead = self.lead_table(pair, "pinion", z)[:, tp[..., None], zi]
            lead = lead + self.lead_table(pair, "gear", z)[:, tg[..., None], zi]  # (B, K, R', N, S)
            return e + lead
        return e

    def _coefficients(self, member: str, tooth: np.ndarray) -> list[np.ndarray]:
        """Position, profile slope and the two form-sine coefficients of the teeth ``tooth``."""
        d = self.pinion if member == "pinion" else self.gear
        half = 0.5 * d["profile_form"]
        return [
            x[:, tooth]
            for x in (
                d["position"],
                d["profile_slope"],
                half * np.cos(d["form_phase"]),
                half * np.sin(d["form_phase"]),
            )
        ]

    def lead_table(self, pair: GearPair, member: str, z: np.ndarray) -> np.ndarray:
        """Helix slope and form deviation [m] of every sample and tooth of ``member`` at distances
        ``z`` [m] from face A: shape (samples, teeth, len(z)); the formula of
        :meth:`gearmesh.deviations.ResolvedProfile.lead`, element by element."""
        d = self.pinion if member == "pinion" else self.gear
        u = np.asarray(z, dtype=float) / pair.face_width
        e = d["helix_slope"][:, :, None] * (u - 0.5)
        return e + helix_form_wave(
            u, d["helix_form"][:, :, None], self.helix_form_waves, d["helix_form_phase"][:, :, None]
        )

    def _expanded(self, pair: GearPair, member: str, tooth: np.ndarray, xi: np.ndarray) -> np.ndarray:
        """Position and profile terms of ``member``: per-tooth coefficients (samples, *tooth.shape)
        times the basis 1, u, sin a, cos a at ``xi`` (broadcasting with ``tooth``)."""
        r = _rolls(pair, member)  # type: ignore[arg-type]
        d = self.pinion if member == "pinion" else self.gear
        u = (xi - r.sap) / (r.eap - r.sap)
        a = 2 * math.pi * self.form_waves * u
        half = 0.5 * d["profile_form"]
        c = [
            x[:, tooth]
            for x in (
                d["position"],
                d["profile_slope"],
                half * np.cos(d["form_phase"]),
                half * np.sin(d["form_phase"]),
            )
        ]
        return c[0] + c[1] * u + c[2] * np.sin(a) + c[3] * np.cos(a)

    def _profile(self, pair: GearPair, member: str, tooth: np.ndarray, xi: np.ndarray) -> np.ndarray:
        r = _rolls(pair, member)  # type: ignore[arg-type]
        d = self.pinion if member == "pinion" else self.gear
        u = (xi - r.sap) / (r.eap - r.sap)
        e = d["profile_slope"][:, tooth] * u
        return e + 0.5 * d["profile_form"][:, tooth] * np.sin(
            2 * math.pi * self.form_waves * u + d["form_phase"][:, tooth]
        )


def sample_deviations(
    pair: GearPair,
    flank_class: int,
    seed: int,
    start: int,
    stop: int,
    distribution: str = "uniform",
    *,
    helix: bool = False,
) -> DeviationSamples:
    """Deviations of samples ``start`` .. ``stop - 1`` of both members within ``flank_class``.

    Each sample draws the pinion, then the gear (:func:`draw_member`) from its own stream
    (:func:`sample_seed`), so sample ``i`` is the same whatever ``start`` and ``stop``. With
    ``helix``, each sample then draws, from the same stream after those, the helix deviations
    of the pinion, then the gear (:func:`helix_from_uniforms`): the profile and pitch
    deviations are the same with or without ``helix``.

    Examples
    --------
    >>> from gearmesh.presets import preset
    >>> pair = preset("chen-shao-2013-model-1").pair
    >>> a = sample_deviations(pair, 6, seed=1, start=0, stop=8)
    >>> b = sample_deviations(pair, 6, seed=1, start=5, stop=6)
    >>> bool(np.array_equal(a.pinion["position"][5], b.pinion["position"][0]))
    True
    """
    if isinstance(start, bool) or isinstance(stop, bool) or not 0 <= start <= stop:
        raise InputError(f"samples {start!r}..{stop!r}: need 0 <= start <= stop")
    tol_p = iso1328_tolerances(pair.pinion, flank_class)
    tol_g = iso1328_tolerances(pair.gear, flank_class)
    schema.montecarlo.DISTRIBUTION.check(distribution, "distribution")
    n = stop - start
    z1, z2 = pair.pinion.n_teeth, pair.gear.n_teeth
    n_profile, n_helix = 4 * (z1 + z2), (3 * (z1 + z2) if helix else 0)
    u = np.empty((n, n_profile + n_helix))
    for row, i in enumerate(range(start, stop)):  # one stream per sample: one draw call each
        rng = np.random.default_rng(sample_seed(seed, i))
        u[row, :n_profile] = rng.random(n_profile)
        if helix:
            u[row, n_profile:] = rng.random(n_helix)
    out = {
        "pinion": member_from_uniforms(tol_p, u[:, : 4 * z1].reshape(n, 4, z1), distribution),
        "gear": member_from_uniforms(tol_g, u[:, 4 * z1 : n_profile].reshape(n, 4, z2), distribution),
    }
    if helix:
        h = u[:, n_profile:]
        out["pinion"].update(helix_from_uniforms(tol_p, h[:, : 3 * z1].reshape(n, 3, z1), distribution))
        out["gear"].update(helix_from_uniforms(tol_g, h[:, 3 * z1 :].reshape(n, 3, z2), distribution))
    return DeviationSamples(pinion=out["pinion"], gear=out["gear"], first=start)
