"""Benchmark harness: repeatable timings of the main computations, with the machine they ran on.

Meant for a ``gearmesh bench [--json] [--quick]`` command and for CI; it has no pytest
dependency (the pytest-benchmark tests in ``tests/benchmarks`` time the same cases)::

    >>> from gearmesh.verify.bench import run_benchmarks, format_report
    >>> result = run_benchmarks(["mesh_cycle_warm"], repeats=3, quick=True)  # doctest: +SKIP
    >>> print(format_report(result))                                         # doctest: +SKIP

Method: every case has a ``setup`` (not timed) that returns a state and a ``run(state)`` (timed).
The harness calls ``run`` once to warm up, then ``repeats`` times, each timed alone with
:func:`time.perf_counter` and the garbage collector paused (as :mod:`timeit` does), and reports
the median, minimum, maximum, quartiles and inter-quartile range of the samples [s], the units
of work of one run (positions, designs) and the median cost per unit. The result is a
JSON-ready dictionary (:func:`run_benchmarks`); :func:`format_report` makes a table of it.

Cases (register more with :func:`register`):

``mesh_cycle_cold``
    Model I, 1000 positions: every cache forgotten (:func:`gearmesh.stiffness.clear_caches`),
    the gear pair constructed anew (its fillet generated), stiffness tables built, load
    sharing, LSTE and corner contact solved at 150 N m. All inside the timed region.
``mesh_cycle_warm``
    Model I, 1000 positions: the :class:`~gearmesh.MeshModel` built in setup; timed is
    ``solve(150.0)`` only (load sharing, LSTE, corner contact), the stiffness reused.
``mesh_cycle_build_warm``
    Model I, 1000 positions, caches warm (fillet and tables exist): timed is build + solve.
``cracked_revolution``
    Model I with CRACK(2.5 mm, 1, 2.5 mm, 60 deg) on pinion tooth 1, 20 slices along the face
    width, a full revolution (30 mesh periods) at 200 positions per period, build + solve,
    caches warm (the cracked sections are computed in every run).
``reference_per_position``
    The slow reference path (:mod:`gearmesh.verify.reference`: adaptive ``quad`` per term and per
    position, Python loops) on one mesh period of Model I at 50 positions. Its per-position
    cost over that of ``mesh_cycle_cold`` is recorded as ``speedup_vs_reference``.

Quick mode (tests, CI) keeps the 1000-position mesh cycles (they take milliseconds) but uses
40 positions per period for the cracked revolution and 20 positions for the reference path,
and at most 3 repeats.

Targets (reported as pass/fail, never asserted here): ``mesh_cycle_warm`` median < 2 ms,
``mesh_cycle_cold`` median < 5 ms, ``speedup_vs_reference`` >= 300.
"""

from __future__ import annotations

import dataclasses
import datetime as _dt
import difflib
import gc
import math
import os
import platform
import statistics
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import InputError, check_integer

__all__ = [
    "CASES",
    "TARGETS",
    "BenchCase",
    "Target",
    "format_report",
    "machine_info",
    "register",
    "register_target",
    "run_benchmarks",
    "time_case",
]

WorkUnits = Mapping[str, int]


@dataclass(frozen=True, kw_only=True)
class BenchCase:
    """One benchmark case.

    Parameters
    ----------
    name : str
        Key in :data:`CASES` and in the result.
    description : str
        One line saying what is timed.
    setup : callable(params) -> state
        Untimed preparation; receives the case parameters (``params``, or ``quick_params`` in
        quick mode, merged over ``params``).
    run : callable(state)
        The timed work.
    params : mapping
        Parameters of a full run (sizes, torque...), passed to ``setup`` and reported.
    quick_params : mapping, optional
        Overrides of ``params`` in quick mode.
    work : mapping or callable(params) -> mapping
        Units of work of one run, e.g. ``{"positions": 1000, "designs": 1}``; the report gives
        the median cost per unit of each.
    max_repeats : int, optional
        At most this many timed runs (a case of minutes).
    warmup : bool
        Whether one untimed run comes first (pointless for a case that starts a new process).
    metrics : callable(result) -> mapping, optional
        Further figures of the last run's result (peak memory...), added to the case's report.
    requires : tuple of (module, extra), optional
        Modules the case needs and the extra that installs them; without them the case is skipped
        and the report says which extra it needs.
    """

    name: str
    description: str
    setup: Callable[[Mapping[str, Any]], Any]
    run: Callable[[Any], Any]
    params: Mapping[str, Any] = field(default_factory=dict)
    quick_params: Mapping[str, Any] | None = None
    work: WorkUnits | Callable[[Mapping[str, Any]], WorkUnits] = field(default_factory=dict)
    max_repeats: int | None = None
    warmup: bool = True
    metrics: Callable[[Any], Mapping[str, float]] | None = None
    requires: tuple[tuple[str, str], ...] = ()

    def missing(self) -> str:
        """Why the case cannot run here ("" if it can): the extra whose modules are not installed."""
        import importlib.util

        for module, extra in self.requires:
            if importlib.util.find_spec(module) is None:
                return f"needs {module} (pip install 'gearmesh[{extra}]')"
        return ""

    def resolved_params(self, quick: bool) -> dict[str, Any]:
        """The parameters of a full or a quick run."""
        out = dict(self.params)
        if quick and self.quick_params:
            out.update(self.quick_params)
        return out

    def work_units(self, params: Mapping[str, Any]) -> dict[str, int]:
        """Units of work of one run with ``params``."""
        w = self.work(params) if callable(self.work) else self.work
        return {str(k): int(v) for k, v in w.items()}


@dataclass(frozen=True, kw_only=True)
class Target:
    """A performance target, reported as pass/fail.

    ``metric`` is a key of the case's result (``median_s``, ``per_position_s``,
    ``speedup_vs_reference``...); the target passes if ``value op limit`` (op ``"<"``, ``"<="``,
    ``">"`` or ``">="``).
    """

    case: str
    metric: str
    op: str
    limit: float
    label: str

    def check(self, value: float | None) -> bool | None:
        """True or False, or None if the value was not measured."""
        if value is None or not math.isfinite(value):
            return None
        ops = {"<": value < self.limit, "<=": value <= self.limit, ">": value > self.limit}
        ops[">="] = value >= self.limit
        if self.op not in ops:
            raise InputError(f"target op {self.op!r} is not one of <, <=, >, >=")
        return bool(ops[self.op])


CASES: dict[str, BenchCase] = {}
TARGETS: list[Target] = []


def register(case: BenchCase, *, replace: bool = False) -> BenchCase:
    """Add ``case`` to :data:`CASES`; a name already taken needs ``replace=True``."""
    if not isinstance(case, BenchCase):
        raise InputError("register() needs a BenchCase")
    if case.name in CASES and not replace:
        raise InputError(f"benchmark case {case.name!r} is already registered (pass replace=True)")
    CASES[case.name] = case
    return case


def register_target(target: Target) -> Target:
    """Add ``target`` to :data:`TARGETS`."""
    TARGETS.append(target)
    return target


# --- the built-in cases ---------------------------------------------------------------------------

PRESET = "chen-shao-2013-model-1"
TORQUE = 150.0  # [N m], the paper's default


def _new_gear(template: Any) -> Any:
    from ..geometry import Gear

    return Gear(**{f.name: getattr(template, f.name) for f in dataclasses.fields(template)})


def _setup_cold(params: Mapping[str, Any]) -> dict[str, Any]:
    from ..presets import preset

    pair = preset(params["preset"]).pair
    return {"pinion": pair.pinion, "gear": pair.gear, **params}


def _run_cold(state: dict[str, Any]) -> Any:
    from ..geometry import GearPair
    from ..mesh import MeshModel
    from ..stiffness import clear_caches

    clear_caches()
    pair = GearPair(pinion=_new_gear(state["pinion"]), gear=_new_gear(state["gear"]))
    return MeshModel.build(pair, state["positions"]).solve(state["torque"])


def _setup_warm(params: Mapping[str, Any]) -> dict[str, Any]:
    from ..mesh import MeshModel
    from ..presets import preset

    pair = preset(params["preset"]).pair
    model = MeshModel.build(pair, params["positions"])
    return {"model": model, "pair": pair, **params}


def _run_warm(state: dict[str, Any]) -> Any:
    return state["model"].solve(state["torque"])


def _run_build_warm(state: dict[str, Any]) -> Any:
    from ..mesh import MeshModel

    return MeshModel.build(state["pair"], state["positions"]).solve(state["torque"])


def _setup_cracked(params: Mapping[str, Any]) -> dict[str, Any]:
    from ..deviations import ToothCrack
    from ..mesh import MeshModel
    from ..presets import preset
    from ..stiffness import Crack, StiffnessOptions

    q0, wc, q2, angle_deg = params["crack_mm_deg"]
    crack = Crack(
        depth_start=q0 * 1e-3, width_fraction=wc, depth_end=q2 * 1e-3, angle=math.radians(angle_deg)
    )
    pair = preset(params["preset"]).pair
    state = {
        "pair": pair,
        "options": StiffnessOptions(n_slices=params["n_slices"]),
        "cracks": (ToothCrack(member="pinion", tooth=params["tooth"], crack=crack),),
        **params,
    }
    MeshModel.build(pair, 2, state["options"])  # tables of these options exist: caches warm
    return state


def _run_cracked(state: dict[str, Any]) -> Any:
    from ..mesh import MeshModel

    model = MeshModel.build(
        state["pair"],
        state["positions_per_period"],
        state["options"],
        n_periods=state["periods"],
        cracks=state["cracks"],
    )
    return model.solve(state["torque"])


def _setup_reference(params: Mapping[str, Any]) -> dict[str, Any]:
    from ..presets import preset

    return {"pair": preset(params["preset"]).pair, **params}


def _run_reference(state: dict[str, Any]) -> Any:
    from .reference import reference_mesh_cycle

    return reference_mesh_cycle(state["pair"], state["torque"], state["positions"])


def _positions(params: Mapping[str, Any]) -> dict[str, int]:
    return {"positions": int(params["positions"]), "designs": 1}


def _revolution_positions(params: Mapping[str, Any]) -> dict[str, int]:
    return {"positions": int(params["positions_per_period"] * params["periods"]), "designs": 1}


_MESH = {"preset": PRESET, "positions": 1000, "torque": TORQUE}

register(
    BenchCase(
        name="mesh_cycle_cold",
        description="Model I, 1000 positions; caches cleared and pair constructed anew, build + solve",
        setup=_setup_cold,
        run=_run_cold,
        params=_MESH,
        work=_positions,
    )
)
register(
    BenchCase(
        name="mesh_cycle_warm",
        description="Model I, 1000 positions; stiffness reused (model built in setup), solve only",
        setup=_setup_warm,
        run=_run_warm,
        params=_MESH,
        work=_positions,
    )
)
register(
    BenchCase(
        name="mesh_cycle_build_warm",
        description="Model I, 1000 positions; caches warm, build + solve",
        setup=_setup_warm,
        run=_run_build_warm,
        params=_MESH,
        work=_positions,
    )
)
register(
    BenchCase(
        name="cracked_revolution",
        description="Model I, CRACK(2.5, 1, 2.5, 60 deg) pinion tooth 1, 20 slices, 30 periods, build + solve",
        setup=_setup_cracked,
        run=_run_cracked,
        params={
            "preset": PRESET,
            "torque": TORQUE,
            "crack_mm_deg": (2.5, 1.0, 2.5, 60.0),
            "tooth": 1,
            "n_slices": 20,
            "periods": 30,
            "positions_per_period": 200,
        },
        quick_params={"positions_per_period": 40},
        work=_revolution_positions,
    )
)
register(
    BenchCase(
        name="reference_per_position",
        description="Model I, reference path (adaptive quad per term and position, Python loops)",
        setup=_setup_reference,
        run=_run_reference,
        params={"preset": PRESET, "positions": 50, "torque": TORQUE},
        quick_params={"positions": 20},
        work=_positions,
    )
)


def _setup_rp(params: Mapping[str, Any]) -> dict[str, Any]:
    import warnings

    from ..presets import preset

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # Model II's thin tip
        pair = preset(params["preset"]).pair
    return {"pair": pair, **params}


def _run_rp(state: dict[str, Any]) -> Any:
    from ..studies import evaluator, rp_map

    ev = evaluator(state["pair"], state["positions"])
    return rp_map(ev, state["torque"], np.linspace(0, 1.8, state["grid"]), np.linspace(0, 1.4, state["grid"]))


def _run_harris(state: dict[str, Any]) -> Any:
    from ..studies import harris_map

    return harris_map(state["pair"], state["torques"], 0.8, 0.6, state["positions"])


def _run_sweep(state: dict[str, Any]) -> Any:
    from ..studies import design_grid, sweep

    side = round(math.sqrt(state["designs"]))
    designs = design_grid(
        {"cn": np.linspace(0, 1.8, side).tolist(), "ln": np.linspace(0, 1.4, side).tolist()}
    )
    return sweep(state["pair"], designs, torque=state["torque"], n_positions=state["positions"])


def _setup_reproduce(params: Mapping[str, Any]) -> dict[str, Any]:
    import tempfile

    return {"dir": tempfile.mkdtemp(prefix="gearmesh-bench-"), **params}


def _run_reproduce(state: dict[str, Any]) -> Any:
    from ..reproduce import Settings, reproduce_chen_shao_2013

    return reproduce_chen_shao_2013(state["dir"], Settings.quick() if state["quick"] else Settings())


def _rp_work(params: Mapping[str, Any]) -> dict[str, int]:
    return {"positions": int(params["positions"] * params["grid"] ** 2), "designs": int(params["grid"] ** 2)}


for _model in ("1", "2"):
    register(
        BenchCase(
            name=f"rp_map_model{_model}",
            description=f"Model {'I' * int(_model)}: Rp map (Fig. 5), 61 x 61 designs x 500 positions, stiffness build included",
            setup=_setup_rp,
            run=_run_rp,
            params={
                "preset": f"chen-shao-2013-model-{_model}",
                "positions": 500,
                "grid": 61,
                "torque": TORQUE,
            },
            quick_params={"positions": 100, "grid": 15},
            work=_rp_work,
        )
    )
register(
    BenchCase(
        name="harris_map",
        description="Model I: Harris map (Fig. 6), five loads x 400 positions, build + five solves",
        setup=_setup_rp,
        run=_run_harris,
        params={"preset": PRESET, "positions": 400, "torques": (5.0, 50.0, 100.0, 150.0, 200.0)},
        work=lambda p: {"positions": int(p["positions"]) * 5, "designs": 5},
    )
)
register(
    BenchCase(
        name="sweep_designs",
        description="Model I: relief sweep, 10^5 designs x 100 positions, summaries only (chunked)",
        setup=_setup_rp,
        run=_run_sweep,
        params={"preset": PRESET, "positions": 100, "designs": 100_489, "torque": TORQUE},
        quick_params={"designs": 2_500},
        work=lambda p: {
            "positions": int(p["positions"]) * round(math.sqrt(p["designs"])) ** 2,
            "designs": round(math.sqrt(p["designs"])) ** 2,
        },
    )
)
register(
    BenchCase(
        name="reproduce_chen_shao_2013",
        description="the whole `gearmesh reproduce chen-shao-2013` (figures, data, report) into a temporary directory",
        setup=_setup_reproduce,
        run=_run_reproduce,
        params={"quick": False},
        quick_params={"quick": True},
        work={"designs": 1},
    )
)


def _setup_command(params: Mapping[str, Any]) -> dict[str, Any]:
    return {**params, "argv": [sys.executable, *params["argv"]]}


def _run_command(state: dict[str, Any]) -> Any:
    import subprocess

    done = subprocess.run(
        state["argv"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, timeout=120, check=False
    )
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(state['argv'])} failed: {done.stderr.decode(errors='replace')[-300:]}")
    return done.returncode


register(
    BenchCase(
        name="startup_import_numpy",
        description="a new Python process that imports numpy (the reference of the start-up target)",
        setup=_setup_command,
        run=_run_command,
        params={"argv": ("-c", "import numpy")},
        work={"designs": 1},
    )
)
register(
    BenchCase(
        name="startup_mesh_json",
        description="`gearmesh mesh chen-shao-2013-model-1 --format json` end to end in a new process",
        setup=_setup_command,
        run=_run_command,
        params={"argv": ("-m", "gearmesh.cli", "mesh", "chen-shao-2013-model-1", "--format", "json")},
        work={"positions": 400, "designs": 1},
    )
)

register_target(
    Target(case="mesh_cycle_warm", metric="median_s", op="<", limit=2e-3, label="warm solve < 2 ms")
)
register_target(
    Target(case="mesh_cycle_cold", metric="median_s", op="<", limit=5e-3, label="cold mesh cycle < 5 ms")
)
for _model in ("1", "2"):
    register_target(
        Target(
            case=f"rp_map_model{_model}",
            metric="median_s",
            op="<",
            limit=1.0,
            label=f"Rp map model {_model} < 1 s",
        )
    )
register_target(
    Target(
        case="reproduce_chen_shao_2013",
        metric="median_s",
        op="<",
        limit=30.0,
        label="full reproduction < 30 s",
    )
)
register_target(
    Target(
        case="startup_mesh_json",
        metric="startup_vs_numpy_import",
        op="<=",
        limit=3.0,
        label="mesh --format json <= 3x numpy import",
    )
)
register_target(
    Target(
        case="reference_per_position",
        metric="speedup_vs_reference",
        op=">=",
        limit=300.0,
        label="speedup vs reference >= 300x",
    )
)


# --- machine and timing -------------------------------------------------------------------------------


def _cpu_model() -> str | None:
    try:
        with open("/proc/cpuinfo", encoding="utf-8", errors="replace") as fh:
            for line in fh:
                key, _, value = line.partition(":")
                if key.strip() in ("model name", "Hardware", "cpu model") and value.strip():
                    return value.strip()
    except OSError:
        pass
    return platform.processor() or None


def machine_info() -> dict[str, Any]:
    """Platform, Python, numpy/scipy versions, CPU count and model of this machine."""
    import scipy

    from .. import __version__

    usable: int | None
    try:
        usable = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        usable = os.cpu_count()
    threads = {
        k: os.environ[k]
        for k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")
        if k in os.environ
    }
    return {
        "platform": platform.platform(),
        "machine": platform.machine(),
        "python": platform.python_version(),
        "python_implementation": platform.python_implementation(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "gearmesh": __version__,
        "cpu_count": os.cpu_count(),
        "cpu_usable": usable,
        "cpu_model": _cpu_model(),
        "thread_env": threads,
    }


def _stats(times: Sequence[float]) -> dict[str, Any]:
    t = np.asarray(times, dtype=float)
    q1, med, q3 = (float(v) for v in np.percentile(t, [25.0, 50.0, 75.0]))
    return {
        "times_s": [float(v) for v in t],
        "median_s": float(statistics.median(t.tolist())),
        "min_s": float(t.min()),
        "max_s": float(t.max()),
        "mean_s": float(t.mean()),
        "q1_s": q1,
        "q3_s": q3,
        "iqr_s": q3 - q1,
        "spread_rel": float((t.max() - t.min()) / med) if med > 0 else 0.0,
    }


def time_case(case: BenchCase, repeats: int = 7, quick: bool = False) -> dict[str, Any]:
    """Time one case: setup, one warm-up run, ``repeats`` timed runs; statistics and per-unit costs."""
    repeats = check_integer("repeats", repeats, 1, 100_000)
    if case.max_repeats is not None:
        repeats = min(repeats, case.max_repeats)
    params = case.resolved_params(quick)
    state = case.setup(params)
    if case.warmup:
        case.run(state)  # warm-up (imports, first-call overheads, caches of the warm cases)
    times = []
    result = None
    gc_was_enabled = gc.isenabled()
    try:
        for _ in range(repeats):
            gc.collect()
            gc.disable()
            t0 = time.perf_counter()
            result = case.run(state)
            t1 = time.perf_counter()
            if gc_was_enabled:
                gc.enable()
            times.append(t1 - t0)
    finally:
        if gc_was_enabled:
            gc.enable()
    out: dict[str, Any] = {
        "name": case.name,
        "description": case.description,
        "params": {k: (list(v) if isinstance(v, tuple) else v) for k, v in params.items()},
        "repeats": repeats,
        "warmup_runs": int(case.warmup),
    }
    out.update(_stats(times))
    work = case.work_units(params)
    out["work"] = work
    for unit, n in work.items():
        if n > 0:
            single = unit[:-1] if unit.endswith("s") else unit
            out[f"per_{single}_s"] = out["median_s"] / n
            out[f"per_{single}_min_s"] = out["min_s"] / n
    if case.metrics is not None:
        out.update(case.metrics(result))
    return out


def _select(names: Sequence[str] | None) -> list[BenchCase]:
    if names is None:
        return list(CASES.values())
    if isinstance(names, str):
        names = [names]
    out = []
    for n in names:
        if n not in CASES:
            close = difflib.get_close_matches(n, CASES, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise InputError(f"unknown benchmark case {n!r}{hint} (known: {', '.join(CASES)})")
        out.append(CASES[n])
    return out


def run_benchmarks(
    names: Sequence[str] | None = None,
    repeats: int = 7,
    quick: bool = False,
    progress: Callable[[str, int, int], None] | None = None,
) -> dict[str, Any]:
    """Run the benchmark cases ``names`` (all registered if None) and return a JSON-ready dict.

    Parameters
    ----------
    names : sequence of str, optional
        Case names from :data:`CASES`, in the order to run; all of them if None.
    repeats : int
        Timed runs per case (after one warm-up run). Quick mode caps it at 3.
    quick : bool
        Smaller sizes for tests and CI (see the module docstring).

    Returns
    -------
    dict
        ``machine`` (:func:`machine_info`), ``cases`` (name -> statistics [s], ``work`` units,
        ``per_position_s``, ``per_design_s``...), ``derived`` (``speedup_vs_reference``:
        reference per-position cost over the cold fast path's, if both ran), ``targets``
        (label, value, limit, pass) and the run settings.
    """
    repeats = check_integer("repeats", repeats, 1, 100_000)
    if quick:
        repeats = min(repeats, 3)
    cases = _select(names)
    started = _dt.datetime.now(_dt.UTC)
    t0 = time.perf_counter()
    results = {}
    skipped = {c.name: c.missing() for c in cases if c.missing()}
    cases = [c for c in cases if c.name not in skipped]
    for i, c in enumerate(cases, start=1):
        if progress is not None:
            progress(c.name, i, len(cases))
        results[c.name] = time_case(c, repeats, quick)
    derived: dict[str, Any] = {}
    ref = results.get("reference_per_position")
    if ref is not None:
        for fast_name, key in (
            ("mesh_cycle_cold", "speedup_vs_reference"),
            ("mesh_cycle_build_warm", "speedup_vs_reference_build_warm"),
        ):
            fast = results.get(fast_name)
            if fast is not None and fast.get("per_position_s", 0.0) > 0.0:
                ratio = ref["per_position_s"] / fast["per_position_s"]
                ref[key] = ratio
                derived[key] = ratio
    start, ref_np = results.get("startup_mesh_json"), results.get("startup_import_numpy")
    if start is not None and ref_np is not None and ref_np["median_s"] > 0:
        derived["startup_vs_numpy_import"] = start["median_s"] / ref_np["median_s"]
        start["startup_vs_numpy_import"] = derived["startup_vs_numpy_import"]
    targets = []
    for t in TARGETS:
        if t.case not in results:
            continue  # only the targets of the cases that ran
        value = results.get(t.case, {}).get(t.metric)
        value = None if value is None else float(value)
        targets.append(
            {
                "label": t.label,
                "case": t.case,
                "metric": t.metric,
                "op": t.op,
                "limit": t.limit,
                "value": value,
                "pass": t.check(value),
            }
        )
    return {
        "benchmark": "gearmesh",
        "started_utc": started.isoformat(timespec="seconds"),
        "wall_time_s": time.perf_counter() - t0,
        "quick": bool(quick),
        "repeats": repeats,
        "machine": machine_info(),
        "cases": results,
        "skipped": skipped,
        "derived": derived,
        "targets": targets,
    }


def _fmt_time(t: float | None) -> str:
    if t is None or not math.isfinite(t):
        return "-"
    if t >= 1.0:
        return f"{t:.3f} s"
    if t >= 1e-3:
        return f"{t * 1e3:.3f} ms"
    if t >= 1e-6:
        return f"{t * 1e6:.2f} us"
    return f"{t * 1e9:.1f} ns"


def format_report(result: Mapping[str, Any]) -> str:
    """A plain-text table of a :func:`run_benchmarks` result: timings, per-position cost, targets."""
    m = result.get("machine", {})
    cases = result.get("cases", {})
    single = [
        f"{n}: {r.get('repeats')} run(s){'' if r.get('warmup_runs', 1) else ', no warm-up'}"
        for n, r in cases.items()
        if r.get("repeats") != result.get("repeats") or not r.get("warmup_runs", 1)
    ]
    lines = [
        f"gearmesh benchmarks ({'quick' if result.get('quick') else 'full'} mode, "
        f"{result.get('repeats')} repeats after 1 warm-up run; median, min, max, IQR of the timed runs"
        + (f"; {'; '.join(single)}" if single else "")
        + ")",
        f"machine: {m.get('cpu_model') or '?'}, {m.get('cpu_usable')} of {m.get('cpu_count')} CPUs usable, "
        f"{m.get('platform')}",
        f"python {m.get('python')} ({m.get('python_implementation')}), numpy {m.get('numpy')}, "
        f"scipy {m.get('scipy')}, gearmesh {m.get('gearmesh')}",
        "",
    ]
    header = ("case", "median", "min", "max", "IQR", "positions", "per position")
    rows = [header]
    for name, r in result.get("cases", {}).items():
        rows.append(
            (
                name,
                _fmt_time(r.get("median_s")),
                _fmt_time(r.get("min_s")),
                _fmt_time(r.get("max_s")),
                _fmt_time(r.get("iqr_s")),
                str(r.get("work", {}).get("positions", "-")),
                _fmt_time(r.get("per_position_s")),
            )
        )
    widths = [max(len(row[i]) for row in rows) for i in range(len(header))]
    for k, row in enumerate(rows):
        cells = [row[0].ljust(widths[0])] + [c.rjust(w) for c, w in zip(row[1:], widths[1:], strict=True)]
        lines.append("  ".join(cells))
        if k == 0:
            lines.append("  ".join("-" * w for w in widths))
    memory = [(name, r) for name, r in result.get("cases", {}).items() if "peak_rss_bytes" in r]
    if memory:
        lines.append("")
        for name, r in memory:
            designs = f"{r.get('work', {}).get('designs', 0):,} designs"
            estimated = f"estimated {r.get('estimate_bytes', 0) / 2**20:.0f} MiB"
            if r.get("refused"):
                lines.append(f"{name}: {designs} ({estimated}) REFUSED up front: {r['refused']}")
                continue
            lines.append(
                f"{name}: peak resident memory {r['peak_rss_bytes'] / 2**20:.0f} MiB for {designs} "
                f"({estimated}), {r.get('designs_per_s', 0):,.0f} designs/s"
            )
    skipped = result.get("skipped", {})
    if skipped:
        lines.append("")
        lines += [f"{name}: skipped, {why}" for name, why in skipped.items()]
    derived = result.get("derived", {})
    if derived:
        lines.append("")
        for key, val in derived.items():
            if key.startswith("speedup"):
                lines.append(f"{key}: {val:.0f}x (reference per-position cost / fast per-position cost)")
            else:
                lines.append(
                    f"{key}: {val:.2f}x (start-up of the command / start-up of python -c 'import numpy')"
                )
    targets = result.get("targets", [])
    if targets:
        lines.append("")
        lines.append("targets:")
        for t in targets:
            val = t.get("value")
            if val is None:
                shown, verdict = "not run", "-"
            else:
                shown = (
                    f"{val / 2**20:.0f} MiB"
                    if t["metric"].endswith("_bytes")
                    else f"{val:.0f}x"
                    if "speedup" in t["metric"]
                    else f"{val:.2f}x"
                    if "vs" in t["metric"]
                    else _fmt_time(val)
                )
                verdict = "PASS" if t.get("pass") else "FAIL"
            lines.append(f"  {t['label']:<32} {shown:>12}  {verdict}")
    return "\n".join(lines)


# --- dynamics (issue 13) ----------------------------------------------------------------------------
# ``dynamics_one_speed``: Model I, torsional model, 150 N m, 6000 rpm: 200 mesh periods at 64 samples
# per period to the periodic steady state (the steady-state test is switched off so that all 200
# periods run), the mesh law and structure built in setup. ``dynamics_sweep_200``: 200 speeds from
# 1000 to 30000 rpm swept up, each run for 200 periods (again without early stop), law reused.


def _setup_dynamics(params: Mapping[str, Any]) -> dict[str, Any]:
    from ..dynamics import DynamicsSpec, dynamic_laws, structure_for
    from ..dynamics.analysis import integration_for
    from ..presets import preset

    pair = preset(params["preset"]).pair
    spec = DynamicsSpec(
        samples_per_period=params["samples_per_period"],
        periods=params["periods"],
        record_spans=1,
        steady_tolerance=1e-300,
    )
    law, _ = dynamic_laws(pair, params["torque"], spec)
    st = structure_for(pair, spec, law.force)
    speeds = np.linspace(params["rpm_from"], params["rpm_to"], params["speeds"]) * math.pi / 30.0
    state = {"law": law, "structure": st, "integration": integration_for(pair, spec), "speeds": speeds}
    _run_dynamics(state)  # compiles the kernel (numba) outside the timed runs
    return state


def _run_dynamics(state: dict[str, Any]) -> Any:
    from ..dynamics.solve import integrate_speeds

    return integrate_speeds(
        state["law"],
        state["structure"],
        state["speeds"],
        state["integration"],
        continuation=True,
        store=False,
    )


def _dynamics_work(params: Mapping[str, Any]) -> dict[str, int]:
    n = int(params["speeds"]) * (int(params["periods"]) + 1) * int(params["samples_per_period"])
    return {"positions": n, "designs": int(params["speeds"])}


_DYN = {"preset": PRESET, "torque": TORQUE, "samples_per_period": 64, "periods": 200}
register(
    BenchCase(
        name="dynamics_one_speed",
        description="Model I torsional dynamics at 6000 rpm: 200 mesh periods x 64 samples to steady state",
        setup=_setup_dynamics,
        run=_run_dynamics,
        params={**_DYN, "rpm_from": 6000.0, "rpm_to": 6000.0, "speeds": 1},
        work=_dynamics_work,
        requires=(("numba", "dynamics"),),
    )
)
register(
    BenchCase(
        name="dynamics_sweep_200",
        description="Model I torsional dynamics: 200 speeds 1000-30000 rpm swept up, 200 periods x 64 samples each",
        setup=_setup_dynamics,
        run=_run_dynamics,
        params={**_DYN, "rpm_from": 1000.0, "rpm_to": 30000.0, "speeds": 200},
        quick_params={"speeds": 20},
        work=_dynamics_work,
        requires=(("numba", "dynamics"),),
    )
)
register_target(
    Target(
        case="dynamics_one_speed", metric="median_s", op="<", limit=0.2, label="dynamics one speed < 0.2 s"
    )
)
register_target(
    Target(
        case="dynamics_sweep_200", metric="median_s", op="<", limit=30.0, label="dynamics 200 speeds < 30 s"
    )
)


# --- the users' view: comparison of designs, order spectra ------------------------------------------------


def _setup_compare(params: Mapping[str, Any]) -> dict[str, Any]:
    from ..deviations import MemberDeviations, PairDeviations, ProfileModification, paper_relief
    from ..presets import preset
    from ..studies import Design

    pair = preset(params["preset"]).pair
    designs = []
    for cn, ln in ((0.0, 0.0), (0.8, 0.6), (0.45, 1.2)):
        m = MemberDeviations(modification=ProfileModification(tip=paper_relief(pair.module, cn, ln)))
        designs.append(
            Design(
                label=f"{cn}/{ln}",
                pair=pair,
                torque=params["torque"],
                n_positions=params["positions"],
                deviations=PairDeviations(pinion=m, gear=m),
            )
        )
    return {"designs": designs}


def _run_compare(state: dict[str, Any]) -> Any:
    from ..studies import compare

    return compare(state["designs"])


def _setup_spectrum(params: Mapping[str, Any]) -> dict[str, Any]:
    from ..mesh import MeshModel
    from ..presets import preset

    pair = preset(params["preset"]).pair
    res = MeshModel.build(pair, params["positions"], n_periods=pair.pinion.n_teeth).solve(params["torque"])
    return {"result": res}


def _run_spectrum(state: dict[str, Any]) -> Any:
    res = state["result"]
    return (
        res.order_spectrum("lste"),
        res.fourier_series("mesh_stiffness", 10),
        res.fourier_series("te_angle", 10),
    )


register(
    BenchCase(
        name="compare_three_reliefs",
        description="compare three tip reliefs of Model I (one stiffness model, three solves with corner contact, the table)",
        setup=_setup_compare,
        run=_run_compare,
        params={"preset": PRESET, "positions": 1000, "torque": TORQUE},
        quick_params={"positions": 200},
        work=lambda p: {"positions": 3 * int(p["positions"]), "designs": 3},
    )
)
register(
    BenchCase(
        name="order_spectrum_revolution",
        description="order spectrum of the LSTE and Fourier series of stiffness and TE over a pinion revolution",
        setup=_setup_spectrum,
        run=_run_spectrum,
        params={"preset": PRESET, "positions": 400, "torque": TORQUE},
        quick_params={"positions": 100},
        work=lambda p: {"positions": 30 * int(p["positions"])},
    )
)


# --- FE tier (issue 12) ---------------------------------------------------------------------------
#
# ``fe_tables_cold``: the FE tables of one 30-tooth gear (Model I) at the default mesh and 41 contact
# positions, built from nothing (memory cache cleared, a fresh disk cache directory) and written to
# the disk cache. ``fe_tables_cached``: the same tables read back from the disk cache (memory cache
# cleared). ``fe_mesh_cycle_build_warm``: a mesh cycle of 1000 positions with tooth_model = "fe",
# tables in memory, build + solve (compare ``mesh_cycle_build_warm``). ``fe_pair_mesh``: the FE
# pair's coupled, load-dependent load sharing over 1000 positions (tables in memory).
# Registered only where the extra gearmesh[fe] is installed, so that `gearmesh bench` runs without it.


def _fe_gear(params: Mapping[str, Any]) -> dict[str, Any]:
    import tempfile

    from ..presets import preset
    from ..stiffness.fe.settings import FeSettings

    pair = preset(params["preset"]).pair
    return {
        "pair": pair,
        "gear": pair.pinion,
        "settings": FeSettings(mesh_level=params["mesh_level"], n_rolls=params["positions"]),
        "dir": tempfile.mkdtemp(prefix="gearmesh-bench-fe-"),
        **params,
    }


def _run_fe_cold(state: dict[str, Any]) -> Any:
    import shutil

    from ..stiffness.fe import tables

    tables._cached.cache_clear()
    shutil.rmtree(state["dir"], ignore_errors=True)
    return tables.fe_tables(state["gear"], False, state["settings"], directory=state["dir"])


def _setup_fe_cached(params: Mapping[str, Any]) -> dict[str, Any]:
    state = _fe_gear(params)
    _run_fe_cold(state)
    return state


def _run_fe_cached(state: dict[str, Any]) -> Any:
    from ..stiffness.fe import tables

    tables._cached.cache_clear()
    table = tables.fe_tables(state["gear"], False, state["settings"], directory=state["dir"])
    if table.source != "cache":  # pragma: no cover - the case would time a build
        raise RuntimeError("fe_tables_cached did not read the disk cache")
    return table


def _setup_fe_warm(params: Mapping[str, Any]) -> dict[str, Any]:
    from ..stiffness import StiffnessOptions

    state = _setup_fe_cached(params)
    state["options"] = StiffnessOptions(tooth_model="fe")
    return state


def _run_fe_mesh_cycle(state: dict[str, Any]) -> Any:
    from ..mesh import MeshModel

    return MeshModel.build(state["pair"], state["mesh_positions"], state["options"]).solve(state["torque"])


def _run_fe_pair(state: dict[str, Any]) -> Any:
    from ..stiffness.fe import fe_mesh

    return fe_mesh(state["pair"], state["torque"], state["mesh_positions"], settings=state["settings"])


def _fe_available() -> bool:
    import importlib.util

    return all(importlib.util.find_spec(name) is not None for name in ("skfem", "triangle"))


if _fe_available():
    _FE = {"preset": PRESET, "positions": 41, "mesh_level": 2, "torque": TORQUE, "mesh_positions": 1000}

    register(
        BenchCase(
            name="fe_tables_cold",
            description="Model I gear (z = 30): FE tables at 41 positions, default mesh, built and cached anew",
            setup=_fe_gear,
            run=_run_fe_cold,
            params=_FE,
            work=_positions,
        )
    )
    register(
        BenchCase(
            name="fe_tables_cached",
            description="Model I gear: the same FE tables read back from the disk cache",
            setup=_setup_fe_cached,
            run=_run_fe_cached,
            params=_FE,
            work=_positions,
        )
    )
    register(
        BenchCase(
            name="fe_mesh_cycle_build_warm",
            description="Model I, 1000 positions, tooth_model = 'fe', tables in memory: build + solve",
            setup=_setup_fe_warm,
            run=_run_fe_mesh_cycle,
            params=_FE,
            work=lambda p: {"positions": int(p["mesh_positions"]), "designs": 1},
        )
    )
    register(
        BenchCase(
            name="fe_pair_mesh",
            description="Model I, 1000 positions: FE pair, coupled and load-dependent (Weber & Banaschek)",
            setup=_setup_fe_warm,
            run=_run_fe_pair,
            params=_FE,
            work=lambda p: {"positions": int(p["mesh_positions"]), "designs": 1},
        )
    )
    register_target(
        Target(
            case="fe_tables_cold",
            metric="median_s",
            op="<",
            limit=15.0,
            label="FE tables, 41 positions < 15 s",
        )
    )
    register_target(
        Target(
            case="fe_tables_cached",
            metric="median_s",
            op="<",
            limit=0.05,
            label="FE tables from cache < 50 ms",
        )
    )
    register_target(
        Target(
            case="fe_mesh_cycle_build_warm",
            metric="median_s",
            op="<",
            limit=5e-3,
            label="FE mesh cycle (warm) < 5 ms",
        )
    )


# --- Monte Carlo tolerance studies (issue 14) ----------------------------------------------------------
# Model I, ISO 1328-1 class 6, one revolution (30 mesh periods) at 64 positions per period, 150 N m.
# The kernel case runs in this process; the local-cluster cases start their LocalCluster in setup
# (not timed; it is closed when the case's state is dropped) and time ``run_study`` alone.


def _setup_mc(params: Mapping[str, Any]) -> dict[str, Any]:
    from ..presets import preset
    from ..studies.montecarlo import MonteCarloSpec, tolerance_study

    spec = MonteCarloSpec(tolerance_class=6, positions=params["positions"], span="revolution")
    study = tolerance_study(preset(PRESET).pair, TORQUE, spec)
    study.evaluate(0, study.block)  # first-call overheads
    return {"study": study, **params}


def _run_mc_kernel(state: dict[str, Any]) -> Any:
    return state["study"].evaluate(0, state["samples"])


class _ClusterState(dict):  # type: ignore[type-arg]
    """A case state that closes its dask cluster when it is dropped."""


def _setup_mc_cluster(params: Mapping[str, Any]) -> dict[str, Any]:
    import weakref

    from ..studies.distributed import choose_chunk_size

    state = _ClusterState(_setup_mc(params))
    try:
        from distributed import Client

        from ..studies.distributed import local_cluster
    except ImportError as exc:
        raise InputError(
            "the montecarlo_local_* cases need the dask extra: pip install 'gearmesh[dask]'"
        ) from exc
    cluster = local_cluster(params["workers"])
    client = Client(cluster, set_as_default=False)
    weakref.finalize(state, lambda: (client.close(), cluster.close()))
    state["client"] = client
    state["chunk"] = choose_chunk_size(state["study"], params["samples"])
    return state


def _run_mc_cluster(state: dict[str, Any]) -> Any:
    from ..studies.distributed import run_study

    def sink(index: int, start: int, stop: int, cols: Mapping[str, Any]) -> None:
        pass

    return run_study(
        state["study"],
        state["samples"],
        sink,
        chunk_size=state["chunk"],
        client=state["client"],
        progress=False,
    )


register(
    BenchCase(
        name="montecarlo_kernel",
        description="Model I, class 6, one revolution x 64 positions/period: samples evaluated in this process",
        setup=_setup_mc,
        run=_run_mc_kernel,
        params={"positions": 64, "samples": 4096},
        quick_params={"samples": 256},
        work=lambda p: {
            "samples": int(p["samples"]),
            "positions": int(p["samples"]) * 30 * int(p["positions"]),
        },
    )
)
for _workers in (1, 2):
    register(
        BenchCase(
            name=f"montecarlo_local_{_workers}worker{'s' if _workers > 1 else ''}",
            description=f"the same samples on a local dask cluster of {_workers} worker process(es), tasks of ~1 s",
            setup=_setup_mc_cluster,
            run=_run_mc_cluster,
            params={"positions": 64, "samples": 16384, "workers": _workers},
            quick_params={"samples": 2048},
            work=lambda p: {"samples": int(p["samples"])},
            requires=(("distributed", "dask"),),
        )
    )
register_target(
    Target(
        case="montecarlo_local_2workers",
        metric="per_sample_s",
        op="<",
        limit=120.0 / 1e5,
        label="10^5 MC samples < 2 min (2 workers)",
    )
)


# --- helical gears (issue 11) -------------------------------------------------------------------------
# ``helical_cycle_warm``: the ISO/TR 6336-30 example 1 pair (beta 15.8 deg), 30 face slices x 1000
# positions, the MeshModel built in setup; timed is solve(3000 N m) with 20 um mesh misalignment
# (load sharing over 30 slices of every pair, LSTE, face load, corner contact).
# ``helical_lead_sweep``: 100 crowning x 100 misalignment designs of the same pair at 200 positions
# as one batch on one stiffness model (the face load factor of each).


def _setup_helical(params: Mapping[str, Any]) -> dict[str, Any]:
    import warnings

    from ..deviations import PairDeviations
    from ..mesh import MeshModel
    from ..presets import preset

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the pinion lies outside the Sainsot fit (documented)
        pair = preset("iso-tr-6336-30-example-1").pair
        model = MeshModel.build(pair, params["positions"], n_face_slices=params["slices"])
    devs = PairDeviations(mesh_misalignment=params["misalignment_um"] * 1e-6)
    model.solve(params["torque"], deviations=devs)  # the path-end events, computed once
    return {"model": model, "devs": devs, "torque": params["torque"]}


def _run_helical(state: dict[str, Any]) -> Any:
    return state["model"].solve(state["torque"], deviations=state["devs"])


def _setup_helical_sweep(params: Mapping[str, Any]) -> dict[str, Any]:
    import warnings

    from ..presets import preset
    from ..studies import evaluator

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        pair = preset("iso-tr-6336-30-example-1").pair
        ev = evaluator(pair, params["positions"], n_face_slices=params["slices"])
    n = params["side"]
    crown, mis = np.meshgrid(np.linspace(0.0, 30e-6, n), np.linspace(0.0, 40e-6, n), indexing="ij")
    return {"ev": ev, "crown": crown.ravel(), "mis": mis.ravel(), "torque": params["torque"]}


def _run_helical_sweep(state: dict[str, Any]) -> Any:
    d = len(state["crown"])
    z = np.zeros(d)
    return state["ev"].evaluate(
        np.full(d, state["torque"]), z, z, z, z, crowning=state["crown"], misalignment=state["mis"]
    )


register(
    BenchCase(
        name="helical_cycle_warm",
        description="ISO/TR 6336-30 example 1, 30 face slices x 1000 positions, 20 um misalignment: solve only",
        setup=_setup_helical,
        run=_run_helical,
        params={"positions": 1000, "slices": 30, "torque": 3000.0, "misalignment_um": 20.0},
        quick_params={"positions": 200},
        work=lambda p: {"positions": int(p["positions"]), "designs": 1},
    )
)
register(
    BenchCase(
        name="helical_lead_sweep",
        description="ISO/TR example 1: 100 crowning x 100 misalignment designs, 30 slices x 200 positions, one batch",
        setup=_setup_helical_sweep,
        run=_run_helical_sweep,
        params={"positions": 200, "slices": 30, "side": 100, "torque": 3000.0},
        quick_params={"side": 20},
        work=lambda p: {
            "designs": int(p["side"]) ** 2,
            "positions": int(p["side"]) ** 2 * int(p["positions"]),
        },
    )
)
register_target(
    Target(
        case="helical_cycle_warm", metric="median_s", op="<", limit=0.02, label="helical cycle (warm) < 20 ms"
    )
)
register_target(
    Target(case="helical_lead_sweep", metric="median_s", op="<", limit=30.0, label="10^4 lead designs < 30 s")
)


# --- memory (issue 16) ---------------------------------------------------------------------------------
# ``sweep_memory``: `gearmesh sweep chen-shao-2013-model-1 --set cn=0:1.8:3163 --set ln=0:1.4:3163
# --positions 20 --format csv --output FILE` (10 004 569 designs; quick: 316 x 316 = 99 856) in a new
# process with the default memory budget, its CSV into a temporary directory. Reported: the wall time
# (the timed run), designs per second, the peak resident set size of that process (its own VmHWM,
# :func:`gearmesh.verify.memory.peak_rss`) and the cost model's estimate beside it. One run (a new
# process each time, so no warm-up). A refusal up front (exit 2) is reported with its reason.


def _setup_sweep_memory(params: Mapping[str, Any]) -> dict[str, Any]:
    from .memory import sweep_argv

    return {
        "argv": sweep_argv(params["side"], params["format"], "--positions", str(params["positions"])),
        **params,
    }


def _run_sweep_memory(state: dict[str, Any]) -> Any:
    from .memory import measure

    return measure(state["argv"], lift_budget=False, allow_refusal=True)


def _sweep_memory_metrics(result: Mapping[str, Any]) -> dict[str, Any]:
    """The figures of the run; a run refused up front has none (its target reads "not run")."""
    done = result["exit"] == 0
    return {
        "peak_rss_bytes": result["peak_rss_bytes"] if done else None,
        "estimate_bytes": result["estimate_bytes"],
        "run_wall_s": result["wall_s"],
        "designs_per_s": result["n_designs"] / result["wall_s"] if done else None,
        "refused": "" if done else result["stderr"].strip(),
    }


register(
    BenchCase(
        name="sweep_memory",
        description="`gearmesh sweep` of 3163 x 3163 designs (cn, ln), 20 positions, CSV to a file: time and peak RSS",
        setup=_setup_sweep_memory,
        run=_run_sweep_memory,
        params={"side": 3163, "format": "csv", "positions": 20},
        quick_params={"side": 316},
        work=lambda p: {
            "designs": int(p["side"]) ** 2,
            "positions": int(p["side"]) ** 2 * int(p["positions"]),
        },
        max_repeats=1,
        warmup=False,
        metrics=_sweep_memory_metrics,
    )
)
register_target(
    Target(
        case="sweep_memory",
        metric="peak_rss_bytes",
        op="<=",
        limit=2 * 2**30,
        label="sweep (CSV) peak resident memory <= 2 GiB",
    )
)


if __name__ == "__main__":  # pragma: no cover - python -m gearmesh.verify.bench [--quick] [--json]
    import json

    args = sys.argv[1:]
    res = run_benchmarks(quick="--quick" in args)
    print(json.dumps(res, indent=1) if "--json" in args else format_report(res))
