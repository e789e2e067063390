"""``gearmesh montecarlo PAIR``: the scatter of LSTE, harmonics, stiffness and corner contact over an
ISO 1328-1 tolerance class, on dask.distributed (needs the ``dask`` extra); with ``--speed-rpm``
also each sample's dynamic factor (:mod:`gearmesh.dynamics.tolerance`)."""

from __future__ import annotations

import argparse
import dataclasses
import sys
from typing import Any

from .. import schema
from ..errors import InputError
from .common import PROG, Outputs, add_field_flag, field_value, load, torque

HELP = (
    "Monte Carlo tolerance study: LSTE, harmonics, stiffness, corner contact over an ISO 1328-1 class "
    "(and Kv at --speed-rpm)"
)
EXAMPLE = "gearmesh montecarlo chen-shao-2013-model-1 --samples 10000 --tolerance-class 6 --output mc"

_MC = schema.montecarlo
_FLAGS = (
    "samples",
    "tolerance_class",
    "seed",
    "distribution",
    "span",
    "positions",
    "sidebands",
    "chunk_size",
    "speed_rpm",
)


def add_spec_flags(p: argparse.ArgumentParser, keys: tuple[str, ...] = _FLAGS) -> None:
    """The flags of the [montecarlo] fields ``keys`` (shared with ``optimize --robust``)."""
    for key in keys:
        f = _MC.MONTECARLO[key]
        default = f"[montecarlo] {key}" + (f", else {f.default_text()}" if f.default is not None else "")
        metavar = {
            "tolerance_class": "Q",
            "samples": "N",
            "seed": "S",
            "chunk_size": "N",
            "speed_rpm": "RPM",
        }.get(key)
        extra = {"metavar": metavar} if metavar and f.kind != "choice" else {}
        add_field_flag(p, f, dest=f"mc_{key}", default_text=default, **extra)


def spec_from(case: Any, args: argparse.Namespace, keys: tuple[str, ...] = _FLAGS) -> Any:
    """The case's [montecarlo] (or the defaults) with the flags ``keys`` applied."""
    from ..studies.montecarlo import MonteCarloSpec

    spec = case.montecarlo or MonteCarloSpec()
    changes = {}
    for key in keys:
        value = getattr(args, f"mc_{key}", None)
        if value is not None:
            f = _MC.MONTECARLO[key]
            changes[f.name] = field_value(f, value)
    return dataclasses.replace(spec, **changes) if changes else spec


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "config", metavar="PAIR", help="preset name or TOML file (a [montecarlo] table is optional)"
    )
    add_spec_flags(p)
    add_field_flag(p, schema.pair.TORQUE, "pinion torque (default: the case's)")
    add_field_flag(p, _MC.WORKERS, dest="workers")
    p.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="use the dask cluster of this scheduler (e.g. tcp://scheduler-host:8786) instead of a local one",
    )
    p.add_argument(
        "--output",
        metavar="DIR",
        help="directory of the run: manifest, samples/*.parquet, summary.csv/json; the same command "
        "resumes a killed run from its finished chunks (without it nothing is kept)",
    )
    p.add_argument("--plot", metavar="FILE", help="figure of histograms and ECDFs of the main quantities")
    p.add_argument("--format", choices=("table", "json"), default="table", help="summary printed on stdout")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def _need_extra() -> None:
    try:
        import distributed  # noqa: F401
        import pyarrow  # noqa: F401
        import tqdm  # noqa: F401
    except ImportError as exc:
        raise InputError(
            f"gearmesh montecarlo needs the dask extra ({exc.name} is missing): pip install 'gearmesh[dask]'"
        ) from None


def _check_directory(path: str) -> None:
    from pathlib import Path

    p = Path(path)
    if "\x00" in path or not path.strip():
        raise InputError(f"--output {path!r} is not a directory name")
    parent = p.resolve().parent
    if not parent.is_dir():
        raise InputError(f"--output {path}: the directory {str(parent)!r} does not exist")
    if p.exists() and not p.is_dir():
        raise InputError(f"--output {path} exists and is not a directory")


BYTES_PER_SAMPLE = 130  # the Parquet store (122 measured for the default columns) with a margin
DYNAMIC_BYTES_PER_SAMPLE = 24  # the three float64 columns of --speed-rpm, uncompressed
TEMPORARY_LIMIT = 10_000_000  # samples of a run without --output (its store lives in a temporary directory)


def _check_disk(output: str | None, samples: int, per_sample: int = BYTES_PER_SAMPLE) -> None:
    """Refuse a run whose store would not fit on its disk, or a large one without --output."""
    import shutil
    import tempfile
    from pathlib import Path

    if output is None and samples > TEMPORARY_LIMIT:
        raise InputError(
            f"--samples {samples:,} without --output: a run of more than {TEMPORARY_LIMIT:,} samples needs "
            f"--output DIR (its samples take about {per_sample} bytes each)"
        )
    if output is not None:
        _check_directory(output)
    where = Path(output).resolve().parent if output is not None else Path(tempfile.gettempdir())
    need = samples * per_sample
    free = shutil.disk_usage(where).free
    if need > free:
        raise InputError(
            f"--samples {samples:,} need about {need / 2**30:.3g} GiB for the samples; {str(where)!r} has "
            f"{free / 2**30:.3g} GiB free"
        )


def run(args: argparse.Namespace) -> int:
    import contextlib
    import tempfile

    from ..io.export import dumps
    from ..studies.montecarlo import tolerance_study

    case = load(args.config)
    spec = spec_from(case, args)
    spec.required_class()
    if args.scheduler is not None and args.workers is not None:
        raise InputError("--workers sets the size of the local cluster; it cannot go with --scheduler")
    workers = field_value(_MC.WORKERS, args.workers)
    _check_disk(
        args.output,
        spec.samples,
        BYTES_PER_SAMPLE + (DYNAMIC_BYTES_PER_SAMPLE if spec.speed is not None else 0),
    )
    Outputs.check(figures=[args.plot])
    _need_extra()
    from ..io.export_montecarlo import SampleStore, summary_record, summary_text, write_summary
    from ..studies.distributed import choose_chunk_size, chunks, connect, run_study

    study = tolerance_study(
        case.pair,
        torque(case, args.torque_Nm),
        spec,
        case.analysis.stiffness,
        deviations=case.deviations,
        cracks=case.cracks,
        n_face_slices=case.analysis.n_face_slices,
        coupling_length=case.analysis.coupling_length,
    )
    if spec.speed is not None:  # each sample's Kv at the speed, with the case's [dynamics] settings
        from ..dynamics import DynamicsSpec
        from ..dynamics.tolerance import dynamic_tolerance_study

        study = dynamic_tolerance_study(study, case.dynamics or DynamicsSpec(), spec.speed)  # type: ignore[assignment]
        study.check_samples(spec.samples)  # type: ignore[attr-defined]
    with contextlib.ExitStack() as stack:
        directory = args.output or stack.enter_context(tempfile.TemporaryDirectory(prefix="gearmesh-mc-"))
        store = SampleStore(directory, study.inputs(), spec.samples)
        existing = store.check()
        if existing is not None and spec.chunk_size is not None:
            wanted = choose_chunk_size(study, spec.samples, requested=spec.chunk_size)
            if wanted != existing:
                raise InputError(
                    f"--chunk-size {spec.chunk_size} (= {wanted} samples in whole blocks): the run in {directory} "
                    f"uses chunks of {existing}; resume it without --chunk-size"
                )
        chunk = existing or choose_chunk_size(study, spec.samples, requested=spec.chunk_size)
        done = store.finished()
        n_chunks = len(chunks(spec.samples, chunk))
        try:
            if len(done) < n_chunks:
                with connect(workers, args.scheduler) as client:
                    store.open(chunk)
                    stats = run_study(
                        study,
                        spec.samples,
                        store.write,
                        chunk_size=chunk,
                        done=done,
                        client=client,
                        progress=not args.quiet,
                    )
                    stats = dataclasses.replace(stats, scheduler=args.scheduler)
            else:
                stats = run_study(study, spec.samples, store.write, chunk_size=chunk, done=done)
        except KeyboardInterrupt:
            kept = len(store.finished())
            where = (
                f"{kept} of {n_chunks} chunks are kept in {directory}: run the same command to resume"
                if args.output
                else "nothing was kept (no --output)"
            )
            print(f"{PROG}: interrupted; {where}", file=sys.stderr)
            return 130
        record = summary_record(store, study.nominal(), stats)
        unsteady = record["quantities"].get("dynamic_unsteady")
        if unsteady is not None and unsteady["max"] > 0:  # the workers' warnings do not reach this process
            n_unsteady = round(unsteady["mean"] * unsteady["n"])
            print(
                f"{PROG}: warning: {n_unsteady} of {unsteady['n']} samples did not reach their periodic "
                "steady state at this speed (column dynamic_unsteady): raise [dynamics] periods",
                file=sys.stderr,
            )
        if args.output:
            for path in write_summary(store, record):
                print(f"{PROG}: wrote {path}", file=sys.stderr)
        out = Outputs()
        out.text(None, dumps(record) if args.format == "json" else summary_text(record))
        if args.plot:
            from ..plot.montecarlo import plot_distributions

            out.figure(args.plot, plot_distributions(store, record))
        out.commit()
    return 0
