"""Measured memory of the large commands: the peak resident set size of a ``gearmesh`` process, and
the fit of the cost model of :mod:`gearmesh.studies.memory` to such measurements.

Method: each run is a new process (``python -c DRIVER ... ARGV``, the command line of
``gearmesh ARGV``) with its outputs in a temporary directory and, for the fit, its memory budget
lifted (``--memory-budget-GiB 65536``, so that the model under test does not refuse it). Its peak
resident set size is the process's own high-water mark ``VmHWM`` read from ``/proc/self/status``
as the command returns (:func:`peak_rss`); its wall time is measured around the process. The
features of each run (:func:`~gearmesh.studies.memory.sweep_features`) are computed in this
process from the same command line. :func:`fit` finds the non-negative coefficients (bytes per
unit of each feature) of the tightest linear model that is nowhere below a measured peak (a
linear programme: the smallest sum of estimate / peak, every estimate >= its peak)::

    python -m gearmesh.verify.memory --fit [--json FILE]   # the campaign, a table, the coefficients
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .. import schema
from ..errors import InputError
from ..studies.memory import estimate

__all__ = ["CAMPAIGN", "features_of", "fit", "measure", "peak_rss", "sweep_argv"]

UNLIMITED = ("--memory-budget-GiB", "65536")
PRESET = "chen-shao-2013-model-1"


_DRIVER = """\
import os, sys
report = sys.argv.pop(1)
{prelude}
from gearmesh.cli import main
try:
    code = main(sys.argv[1:])
finally:
    peak = 0
    try:
        with open("/proc/self/status", encoding="ascii") as fh:
            peak = next(int(line.split()[1]) * 1024 for line in fh if line.startswith("VmHWM:"))
    except (OSError, StopIteration):
        import resource
        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * (1 if sys.platform == "darwin" else 1024)
    with open(report, "w", encoding="ascii") as fh:
        fh.write(str(peak))
sys.exit(code)
"""


def peak_rss(
    argv: Sequence[str], cwd: str | None = None, timeout: float | None = None, prelude: str = ""
) -> dict[str, Any]:
    """Run ``gearmesh ARGV`` in a new process; its exit code, peak resident memory [bytes] and wall
    time [s], and the end of its standard error. ``prelude``: Python statements run in that process
    first (a test sets a module constant).

    The peak is the process's own high-water mark ``VmHWM`` (``/proc/self/status``), read by the
    process as its command returns; where there is no ``/proc``, its ``ru_maxrss``. (The
    ``ru_maxrss`` that ``wait4`` reports on Linux is no use: it keeps the high-water mark of the
    process image replaced by ``exec``, the parent's when the child was made by ``vfork``.)
    """
    with tempfile.TemporaryDirectory(prefix="gearmesh-rss-") as tmp:
        report = os.path.join(tmp, "peak")
        code = _DRIVER.format(prelude=prelude)
        t0 = time.perf_counter()
        try:
            done = subprocess.run(
                [sys.executable, "-c", code, report, *argv],
                capture_output=True,
                cwd=cwd,
                timeout=timeout,
                check=False,
            )
        except subprocess.TimeoutExpired as exc:
            raise RuntimeError(f"gearmesh {' '.join(argv)} took more than {timeout} s") from exc
        wall = time.perf_counter() - t0
        try:
            with open(report, encoding="ascii") as fh:
                peak = int(fh.read())
        except (OSError, ValueError):
            peak = 0
    tail = done.stderr[-400:].decode("utf-8", "replace")
    return {"exit": done.returncode, "peak_rss_bytes": peak, "wall_s": wall, "stderr": tail}


def sweep_argv(side: int, fmt: str, *extra: str, preset: str = PRESET, output: str = "out") -> list[str]:
    """``gearmesh sweep`` of ``side`` x ``side`` designs over (cn, ln), writing ``output.FMT``."""
    return _sweep([f"cn=0:1.8:{side}", f"ln=0:1.4:{side}"], fmt, *extra, preset=preset, output=output)


def _sweep(
    sets: Sequence[str], fmt: str, *extra: str, preset: str = PRESET, output: str = "out"
) -> list[str]:
    """``gearmesh sweep`` of the ``--set`` values ``sets``, writing ``output.FMT``."""
    given = [a for value in sets for a in ("--set", value)]
    return ["sweep", preset, *given, "--format", fmt, "--output", f"{output}.{fmt}", "--quiet", *extra]


def features_of(argv: Sequence[str]) -> tuple[dict[str, float], dict[str, float]]:
    """The features of the command line ``gearmesh ARGV`` (``sweep`` or ``map``) and the
    coefficients of its model, computed as the command computes them before any work."""
    from ..cli import map as map_cli
    from ..cli import sweep as sweep_cli
    from ..cli.common import load
    from ..cli.run import build_parser
    from ..studies import memory

    args = build_parser().parse_args(list(argv))
    if args.command == "sweep":
        plan, _ = sweep_cli.plan_from(args, load(args.config))
        return sweep_cli.memory_features(args, plan), memory.SWEEP_COEFFICIENTS
    if args.command == "map":
        _, features = map_cli.memory_features(args, load(args.pair))
        return features, memory.RP_MAP_COEFFICIENTS if args.rp else memory.HARRIS_COEFFICIENTS
    if args.command == "compare":
        from ..cli import compare as compare_cli

        return compare_cli.memory_features(args, compare_cli.designs_from(args)), memory.COMPARE_COEFFICIENTS
    if args.command == "mesh":
        from ..cli import mesh as mesh_cli
        from ..mesh.memory import MESH_COEFFICIENTS

        case = load(args.pair)
        devs = mesh_cli.tip_relief(case, args.tip_relief)
        cracks = mesh_cli.cracks_from(case, args.crack, mesh_cli.options_from(case, args))
        face = mesh_cli.field_value(schema.pair.FACE_SLICES, args.face_slices) or case.analysis.n_face_slices
        n = args.positions if args.positions is not None else case.analysis.positions_or(400)
        return mesh_cli.memory_features(args, case, int(n), devs, cracks, face), MESH_COEFFICIENTS
    raise InputError(f"no memory model for gearmesh {args.command}")


def measure(
    argv: Sequence[str],
    timeout: float | None = None,
    *,
    lift_budget: bool = True,
    allow_refusal: bool = False,
    prelude: str = "",
) -> dict[str, Any]:
    """One measured run of ``gearmesh ARGV`` in a temporary directory: the measurement of
    :func:`peak_rss`, the model's features and its estimate [bytes]. ``lift_budget`` adds
    ``--memory-budget-GiB 65536`` (to measure what the model would refuse); a refused run (exit 2)
    raises unless ``allow_refusal``."""
    from ..studies import memory

    argv = [*argv, *(UNLIMITED if lift_budget else ())]
    features, coefficients = features_of(argv)
    with tempfile.TemporaryDirectory(prefix="gearmesh-memory-") as tmp:
        run = peak_rss(argv, cwd=tmp, timeout=timeout, prelude=prelude)
    if run["exit"] != 0 and not (allow_refusal and run["exit"] == 2):
        raise RuntimeError(f"gearmesh {' '.join(argv)} failed: {run['stderr']}")
    designs = features.get("designs", features.get("result_positions", 0))
    return {
        "argv": list(argv),
        "n_designs": int(designs),
        **run,
        "features": features,
        "estimate_bytes": memory.estimate(features, coefficients),
    }


def _list_sweep(n: int) -> list[str]:
    return _sweep([f"cn=0:1.8:{n}", f"ln=0:1.4:{n}"], "csv", "--mode", "list", "--positions", "20")


def _crack_sweep(cracks: int, cn: int) -> list[str]:
    return _sweep([f"crack_q0_mm=0:2:{cracks}", f"cn=0:1.8:{cn}"], "csv", "--positions", "20")


def _map(kind: str, fmt: str, *extra: str, preset: str = PRESET) -> list[str]:
    return ["map", preset, kind, "--format", fmt, "--output", f"out.{fmt}", "--quiet", *extra]


def _campaign() -> dict[str, list[list[str]]]:
    sweeps: list[list[str]] = []
    for side in (1, 100, 316, 1000):
        for fmt in ("csv", "json", "table"):
            sweeps.append(sweep_argv(side, fmt, "--positions", "20"))
    for positions in ("10", "50", "100", "200", "400", "1000"):
        sweeps.append(sweep_argv(316, "table", "--positions", positions))
    for side in (1, 100, 316, 1000, 3163):  # the last: 10^7 designs drawn, about 9 minutes
        sweeps.append(sweep_argv(side, "csv", "--positions", "20", "--plot", "f.png"))
    three = ["--set", "torque_Nm=50:150:100", "--positions", "20", "--plot", "f.png"]
    sweeps.append(sweep_argv(100, "csv", *three))
    sweeps.append(sweep_argv(30, "csv", *three))
    for side in (316, 1000):
        sweeps.append(sweep_argv(side, "json", "--positions", "20", "--curves"))
    sweeps.append(sweep_argv(316, "json", "--positions", "200", "--curves"))
    sweeps += [_list_sweep(100_000), _list_sweep(1_000_000)]
    sweeps += [_crack_sweep(c, n) for c, n in ((20, 500), (5, 2000), (200, 50), (1000, 2))]
    sweeps.append(sweep_argv(316, "csv", "--positions", "20", preset="chen-shao-2013-model-2"))
    sweeps.append(sweep_argv(316, "csv", "--positions", "150", preset="chen-shao-2013-model-2"))
    for side, positions in ((100, "10"), (100, "40"), (316, "20")):
        sweeps.append(sweep_argv(side, "csv", "--positions", positions, preset="iso-tr-6336-30-example-1"))
    rp: list[list[str]] = []
    for side in (2, 100, 316, 1000):
        for fmt in ("csv", "json", "table"):
            rp.append(
                _map("--rp", fmt, "--cn", f"0:1.8:{side}", "--ln", f"0:1.4:{side}", "--positions", "20")
            )
    for positions in ("50", "200", "1000"):
        rp.append(_map("--rp", "csv", "--cn", "0:1.8:316", "--ln", "0:1.4:316", "--positions", positions))
    for side in (37, 316, 1000):
        rp.append(
            _map(
                "--rp",
                "table",
                "--cn",
                f"0:1.8:{side}",
                "--ln",
                f"0:1.4:{side}",
                "--positions",
                "20",
                "--plot",
                "f.png",
            )
        )
    rp.append(
        _map(
            "--rp",
            "csv",
            "--cn",
            "0:1.8:100",
            "--ln",
            "0:1.4:100",
            "--positions",
            "20",
            preset="iso-tr-6336-30-example-1",
        )
    )
    harris: list[list[str]] = []
    for n, positions in (("1", "200"), ("100", "200"), ("1000", "200"), ("300", "1000"), ("3000", "100")):
        for fmt in ("csv", "json", "table"):
            harris.append(_map("--harris", fmt, "--torques", f"1:200:{n}", "--positions", positions))
    for n in ("5", "300"):
        harris.append(
            _map("--harris", "table", "--torques", f"1:200:{n}", "--positions", "200", "--plot", "f.png")
        )
    harris.append(
        _map(
            "--harris",
            "json",
            "--torques",
            "1:200:100",
            "--positions",
            "100",
            preset="iso-tr-6336-30-example-1",
        )
    )
    compare: list[list[str]] = []
    for k, positions, span in (
        (2, "1000", ()),
        (2, "100000", ()),
        (6, "100000", ()),
        (2, "10000", ("--revolution",)),
        (40, "2000", ()),
    ):
        reliefs = [a for i in range(k) for a in ("--tip-relief", f"{0.05 * i:.2f},0.6")]
        for fmt in ("csv", "json", "table"):
            compare.append(
                [
                    "compare",
                    PRESET,
                    *reliefs,
                    "--positions",
                    positions,
                    *span,
                    "--format",
                    fmt,
                    "--output",
                    f"out.{fmt}",
                    "--quiet",
                ]
            )
    compare.append(
        [
            "compare",
            PRESET,
            "--tip-relief",
            "0,0",
            "--tip-relief",
            "0.8,0.6",
            "--positions",
            "100000",
            "--format",
            "table",
            "--output",
            "o.txt",
            "--plot",
            "f.png",
            "--quiet",
        ]
    )
    compare.append(
        [
            "compare",
            "iso-tr-6336-30-example-1",
            "--tip-relief",
            "0,0",
            "--tip-relief",
            "0.8,0.6",
            "--positions",
            "2000",
            "--format",
            "json",
            "--output",
            "o.json",
            "--quiet",
        ]
    )
    mesh: list[list[str]] = []
    for positions in ("1000", "100000", "500000", "1000000", "2000000"):
        for fmt in ("csv", "json", "table"):
            mesh.append(_mesh(PRESET, fmt, "--positions", positions))
    for positions in ("100000", "1000000"):
        mesh.append(_mesh(PRESET, "table", "--positions", positions, "--plot", "f.png"))
    mesh.append(_mesh(PRESET, "csv", "--positions", "10000", "--revolution"))
    mesh.append(_mesh(PRESET, "table", "--positions", "20000", "--revolution", "--plot", "f.png"))
    mesh.append(_mesh(PRESET, "json", "--positions", "20000", "--revolution", "--spectrum", "lste"))
    mesh.append(_mesh(PRESET, "json", "--positions", "5000", "--crack", "2,1,1,60"))
    mesh.append(_mesh(PRESET, "csv", "--positions", "5000", "--crack", "2,1,1,60", "--plot", "f.png"))
    for positions in ("2000", "20000"):
        for fmt in ("csv", "json"):
            mesh.append(_mesh("iso-tr-6336-30-example-1", fmt, "--positions", positions))
    mesh.append(_mesh("iso-tr-6336-30-example-1", "table", "--positions", "20000", "--face-slices", "100"))
    return {"sweep": sweeps, "rp": rp, "harris": harris, "compare": compare, "mesh": mesh}


def _mesh(preset: str, fmt: str, *extra: str) -> list[str]:
    return ["mesh", preset, "--format", fmt, "--output", f"out.{fmt}", *extra]


CAMPAIGN: dict[str, list[list[str]]] = _campaign()


def fit(points: Sequence[Mapping[str, Any]]) -> dict[str, float]:
    """The coefficients [bytes per unit] of the features of measured ``points``: non-negative, the
    model at or above every measured peak, and as close to them as a linear model allows (the sum
    of model / peak is smallest; ``scipy.optimize.linprog``)."""
    from scipy.optimize import linprog

    names = list(points[0]["features"])
    a = np.array([[p["features"][k] for k in names] for p in points], dtype=float)
    y = np.array([p["peak_rss_bytes"] for p in points], dtype=float)
    scale = np.maximum(np.abs(a).max(axis=0), 1.0)
    a_s = a / scale
    res = linprog((a_s / y[:, None]).sum(axis=0), A_ub=-a_s, b_ub=-y, bounds=(0, None), method="highs")
    if not res.success:  # pragma: no cover - a feasible programme: large coefficients always bound
        raise RuntimeError(f"the fit failed: {res.message}")
    return {k: float(c / sc) for k, c, sc in zip(names, res.x, scale, strict=True)}


def _report(points: Sequence[Mapping[str, Any]], coefficients: Mapping[str, float]) -> str:

    lines = [
        f"{'designs':>10} {'peak MiB':>9} {'model MiB':>9} {'estimate':>9} {'ratio':>6} {'wall s':>7}  command"
    ]
    for p in points:
        model = sum(coefficients[k] * v for k, v in p["features"].items())
        est = estimate(p["features"], coefficients)
        lines.append(
            f"{p['n_designs']:>10,} {p['peak_rss_bytes'] / 2**20:9.1f} {model / 2**20:9.1f} {est / 2**20:9.1f} "
            f"{p['peak_rss_bytes'] / model:6.3f} {p['wall_s']:7.1f}  {' '.join(p['argv'][2:])}"
        )
    return "\n".join(lines)


if (
    __name__ == "__main__"
):  # pragma: no cover - python -m gearmesh.verify.memory [--fit] [--json FILE] [GROUP...]
    import json

    groups = [g for g in sys.argv[1:] if g in CAMPAIGN] or list(CAMPAIGN)
    result: dict[str, Any] = {}
    for group in groups:
        measured = []
        for i, argv in enumerate(CAMPAIGN[group], start=1):
            print(
                f"[{group} {i}/{len(CAMPAIGN[group])}] gearmesh {' '.join(argv)}", file=sys.stderr, flush=True
            )
            measured.append(measure(argv))
        coefficients = fit(measured) if "--fit" in sys.argv else features_of(measured[0]["argv"])[1]
        print(f"{group}:")
        print(_report(measured, coefficients))
        print(json.dumps({k: round(v, 3) for k, v in coefficients.items()}, indent=1), flush=True)
        result[group] = {"points": measured, "coefficients": coefficients}
    if "--json" in sys.argv:
        with open(sys.argv[sys.argv.index("--json") + 1], "w", encoding="utf-8") as fh:
            json.dump(result, fh, indent=1)
