"""Monte Carlo outputs: the Parquet store of a run (one row per sample), its manifest, and the
percentile summary in edge units (CSV, JSON, a text table).

A run's directory::

    manifest.json            the inputs of the run (a resume with other inputs is refused),
                             the chunk size and the versions that computed it
    samples/part-NNNNNN.parquet   one file per finished chunk, written atomically; together a
                             Parquet dataset with one row per sample (``sample``, ``seed``, then
                             the quantities in edge units: ``lste_ptp_um``, ...; with a speed,
                             also ``dynamic_factor``, ``contact_loss_fraction``, ``dynamic_unsteady``)
    summary.csv, summary.json     percentiles, mean, spread and histograms of every quantity

Sample ``i`` of root seed ``seed`` drew its deviations from
``numpy.random.SeedSequence(seed, spawn_key=(i,))`` (:func:`gearmesh.deviations.iso1328.sample_seed`).
Pyarrow is needed (the ``dask`` extra); it is imported when a store is opened.
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InputError, warn
from ..studies.montecarlo import BOOLEAN_COLUMNS, DYNAMIC_COLUMNS, SAMPLE_COLUMNS, percentile_summary
from .export import COLUMN_UNITS, csv_text, dumps
from .files import atomic_path, write_text

__all__ = [
    "DYNAMIC_EDGE_COLUMNS",
    "EDGE_COLUMNS",
    "FORMAT",
    "SampleStore",
    "summary_csv",
    "summary_record",
    "summary_text",
]

FORMAT = "gearmesh-montecarlo/1"

# SI column -> (exported name, factor to the edge unit)
EDGE_COLUMNS: dict[str, tuple[str, float]] = {
    k: COLUMN_UNITS.get(k, (f"{k}_um", 1e6) if SAMPLE_COLUMNS[k][1] == "m" else (k, 1.0))
    for k in SAMPLE_COLUMNS
}
# the columns of a run with a speed (inputs with "dynamics"): dimensionless, exported as named
DYNAMIC_EDGE_COLUMNS: dict[str, tuple[str, float]] = {k: (k, 1.0) for k in DYNAMIC_COLUMNS}
_MEANINGS = {k: v[0] for k, v in {**SAMPLE_COLUMNS, **DYNAMIC_COLUMNS}.items()}


def _canonical(obj: Any) -> str:
    return json.dumps(json.loads(dumps(obj)), sort_keys=True, separators=(",", ":"))


def _differences(a: Mapping[str, Any], b: Mapping[str, Any], prefix: str = "") -> list[str]:
    out = []
    for k in sorted(set(a) | set(b)):
        va, vb = a.get(k), b.get(k)
        if isinstance(va, Mapping) and isinstance(vb, Mapping):
            out += _differences(va, vb, f"{prefix}{k}.")
        elif _canonical(va) != _canonical(vb):
            out.append(f"{prefix}{k}: {_short(vb)} in the directory, {_short(va)} now")
    return out


def _short(v: Any) -> str:
    text = json.dumps(json.loads(dumps(v)))
    return text if len(text) <= 40 else text[:37] + "..."


class SampleStore:
    """The on-disk store of a run: manifest, one Parquet file per finished chunk, the summary.

    ``inputs`` are the study's inputs (:meth:`gearmesh.studies.montecarlo.ToleranceStudy.inputs`);
    with ``n_samples`` they identify the run. :meth:`open` creates the directory or checks that
    the one found belongs to the same run.
    """

    def __init__(self, directory: str | os.PathLike[str], inputs: Mapping[str, Any], n_samples: int) -> None:
        self.directory = Path(directory)
        self.inputs = json.loads(dumps(inputs))
        self.n_samples = int(n_samples)
        self.chunk_size: int | None = None
        self.parts = self.directory / "samples"

    @property
    def columns(self) -> dict[str, tuple[str, float]]:
        """SI column -> (exported name, factor) of this run: :data:`EDGE_COLUMNS`, and
        :data:`DYNAMIC_EDGE_COLUMNS` when its inputs have a speed (``dynamics``)."""
        return {**EDGE_COLUMNS, **(DYNAMIC_EDGE_COLUMNS if "dynamics" in self.inputs else {})}

    # --- manifest ------------------------------------------------------------------------------
    @property
    def manifest_path(self) -> Path:
        """The manifest's path."""
        return self.directory / "manifest.json"

    def _read_manifest(self) -> dict[str, Any] | None:
        if not self.manifest_path.exists():
            return None
        try:
            m = json.loads(self.manifest_path.read_text(encoding="utf-8"))
            if m.get("format") != FORMAT:
                raise ValueError(f"format {m.get('format')!r}")
            int(m["chunk_size"])
            return dict(m)
        except (ValueError, KeyError, TypeError) as exc:
            raise InputError(
                f"{self.manifest_path}: not a gearmesh Monte Carlo manifest ({exc}); use another --output"
            ) from None

    def check(self) -> int | None:
        """The chunk size of the run found in the directory, or None if there is none.

        A directory that holds another run (other inputs or samples), or other files, is refused
        with the differences named.
        """
        import numpy

        found = self._read_manifest()
        if found is None:
            if self.directory.exists() and (
                not self.directory.is_dir()
                or any(not p.name.startswith(".") for p in self.directory.iterdir())
            ):
                raise InputError(f"{self.directory}: exists and holds no gearmesh run; use another --output")
            return None
        diffs = _differences(self.inputs, found.get("inputs", {}))
        if found.get("n_samples") != self.n_samples:
            diffs.insert(0, f"samples: {found.get('n_samples')} in the directory, {self.n_samples} now")
        if diffs:
            raise InputError(
                f"{self.directory} holds a run with other inputs ({'; '.join(diffs[:3])}"
                f"{'; ...' if len(diffs) > 3 else ''}); resume it with the same inputs, or use another --output"
            )
        if found.get("numpy") != numpy.__version__:
            warn(
                f"{self.directory} was started with NumPy {found.get('numpy')}, this is {numpy.__version__}: "
                "resumed samples may differ from the others in the last bits"
            )
        self.chunk_size = int(found["chunk_size"])
        return self.chunk_size

    def open(self, chunk_size: int) -> int:
        """Create the run's directory and manifest, or resume the run found there; returns the chunk size
        (a resume keeps the chunk size of the run it resumes)."""
        import numpy

        from .. import __version__

        found = self.check()
        if found is None:
            self.parts.mkdir(parents=True, exist_ok=True)
            manifest = {
                "format": FORMAT,
                "gearmesh": __version__,
                "numpy": numpy.__version__,
                "n_samples": self.n_samples,
                "chunk_size": int(chunk_size),
                "inputs": self.inputs,
                "inputs_sha256": hashlib.sha256(_canonical(self.inputs).encode()).hexdigest(),
            }
            write_text(self.manifest_path, dumps(manifest))
            found = int(chunk_size)
        self.parts.mkdir(parents=True, exist_ok=True)
        self.chunk_size = found
        return found

    # --- chunks ----------------------------------------------------------------------------------
    def part_path(self, index: int) -> Path:
        """The file of chunk ``index``."""
        return self.parts / f"part-{index:06d}.parquet"

    def finished(self) -> set[int]:
        """Indices of the chunks already on disk with the rows they should have (left-over
        temporaries of an interrupted write are removed)."""
        import pyarrow.parquet as pq

        if self.chunk_size is None or not self.parts.is_dir():
            return set()
        n_chunks = -(-self.n_samples // self.chunk_size)
        done = set()
        for p in self.parts.iterdir():
            if p.name.startswith("."):
                p.unlink(missing_ok=True)  # a temporary of a write that was killed
                continue
            if not (p.name.startswith("part-") and p.suffix == ".parquet"):
                continue
            try:
                index = int(p.stem[5:])
                rows = pq.ParquetFile(p).metadata.num_rows
            except (ValueError, OSError):
                continue
            want = min(self.n_samples, (index + 1) * self.chunk_size) - index * self.chunk_size
            if 0 <= index < n_chunks and rows == want:
                done.add(index)
        return done

    def write(self, index: int, start: int, stop: int, columns: Mapping[str, np.ndarray]) -> None:
        """Write chunk ``index`` (samples ``start`` .. ``stop - 1``, SI columns) atomically, in edge units."""
        import pyarrow as pa
        import pyarrow.parquet as pq

        seed = int(self.inputs["seed"])
        data: dict[str, Any] = {
            "sample": pa.array(np.asarray(columns["sample"], dtype=np.int64)),
            "seed": pa.array(np.full(stop - start, seed, dtype=np.int64)),
        }
        for key, (name, factor) in self.columns.items():
            v = np.asarray(columns[key])
            data[name] = pa.array(v.astype(bool) if key in BOOLEAN_COLUMNS else v * factor)
        table = pa.table(data)
        with atomic_path(self.part_path(index)) as tmp:
            pq.write_table(table, tmp)

    def column(self, name: str) -> np.ndarray:
        """One exported column over every finished chunk, in sample order."""
        import pyarrow.parquet as pq

        files = sorted(p for p in self.parts.glob("part-*.parquet"))
        if not files:
            raise InputError(f"{self.parts}: no finished chunks")
        return np.concatenate([pq.read_table(p, columns=[name]).column(0).to_numpy() for p in files])

    def table(self) -> Any:
        """Every finished chunk as one pyarrow Table (edge units)."""
        import pyarrow.parquet as pq

        return pq.read_table(self.parts)


# --- summary -------------------------------------------------------------------------------------


def summary_record(
    store: SampleStore, nominal: Mapping[str, float] | None = None, stats: Any = None
) -> dict[str, Any]:
    """Percentiles, mean, spread and histogram of every quantity of the run (edge units).

    ``nominal`` (SI, :meth:`~gearmesh.studies.montecarlo.ToleranceStudy.nominal`) adds the value
    of the pair without deviations beside each quantity. Corner contact is summarised as the
    share of samples that have it. Columns are read one at a time: the memory is that of one
    column of the run.
    """
    quantities: dict[str, Any] = {}
    shares: dict[str, float] = {}
    n = 0
    for key, (name, factor) in store.columns.items():
        v = store.column(name)
        n = len(v)
        if key in BOOLEAN_COLUMNS:
            shares[name] = float(np.mean(v))
            continue
        q = percentile_summary(v)
        if nominal is not None:
            q = {"nominal": nominal[key] * factor, **q}
        quantities[name] = {"meaning": _MEANINGS[key], **q}
    out: dict[str, Any] = {
        "format": FORMAT,
        "n_samples": n,
        "inputs": store.inputs,
        "quantities": quantities,
        "corner_contact_share": shares,
    }
    if stats is not None:
        out["run"] = {
            "computed_samples": stats.computed_samples,
            "computed_chunks": stats.computed_chunks,
            "resumed_chunks": stats.skipped_chunks,
            "wall_time_s": stats.seconds,
            "worker_threads": stats.threads,
            "samples_per_second": stats.samples_per_second,
            "task_cpu_s": stats.cpu_seconds,
            "samples_per_cpu_second": stats.samples_per_cpu_second,
            "scheduler": stats.scheduler or "local cluster",
        }
    return out


_STAT_COLUMNS = (
    "nominal",
    "mean",
    "std",
    "min",
    "p1",
    "p5",
    "p10",
    "p25",
    "p50",
    "p75",
    "p90",
    "p95",
    "p99",
    "max",
)


def summary_csv(record: Mapping[str, Any]) -> str:
    """One row per quantity: nominal, mean, std, min, percentiles, max (edge units in the names)."""
    rows = []
    for name, q in record["quantities"].items():
        rows.append([name, *(q.get(c) for c in _STAT_COLUMNS)])
    for name, share in record["corner_contact_share"].items():
        rows.append([f"{name}_share", None, share, *([None] * (len(_STAT_COLUMNS) - 2))])
    return csv_text(["quantity", *_STAT_COLUMNS], rows)


def summary_text(record: Mapping[str, Any]) -> str:
    """The summary as a short table for people."""
    lines = [
        f"Monte Carlo: {record['n_samples']:,} samples, ISO 1328-1 class {record['inputs']['tolerance_class']}, "
        f"seed {record['inputs']['seed']}, {record['inputs']['distribution']}, "
        f"{record['inputs']['n_periods']} mesh periods x {record['inputs']['positions']} positions"
        + (f" x {slices} face slices" if (slices := record["inputs"].get("n_face_slices", 1)) > 1 else ""),
    ]
    dyn = record["inputs"].get("dynamics")
    if dyn:
        lines.append(f"dynamics: Kv and contact loss of every sample at {dyn['speed_rpm']:g} rpm")
    run = record.get("run")
    if run:

        def rate(x: float) -> str:  # a helical pair runs below one sample a second
            return f"{x:.0f}" if x >= 10 else f"{x:.2g}"

        lines.append(
            f"run: {run['computed_samples']:,} samples computed ({run['resumed_chunks']} chunks resumed) in "
            f"{run['wall_time_s']:.1f} s on {run['worker_threads']} worker thread(s), "
            f"{rate(run['samples_per_second'])} samples/s ({rate(run['samples_per_cpu_second'])} per CPU second "
            "of the tasks)"
        )
    cols = ("nominal", "mean", "p5", "p50", "p95", "max")
    head = ["quantity", *cols]
    rows = [head]
    for name, q in record["quantities"].items():
        rows.append([name, *(f"{q[c]:.5g}" if q.get(c) is not None else "-" for c in cols)])
    widths = [max(len(r[i]) for r in rows) for i in range(len(head))]
    for k, r in enumerate(rows):
        lines.append(
            "  ".join([r[0].ljust(widths[0]), *(c.rjust(w) for c, w in zip(r[1:], widths[1:], strict=True))])
        )
        if k == 0:
            lines.append("  ".join("-" * w for w in widths))
    for name, share in record["corner_contact_share"].items():
        lines.append(f"{name}: {100 * share:.1f} % of the samples")
    return "\n".join(lines) + "\n"


def write_summary(store: SampleStore, record: Mapping[str, Any]) -> list[Path]:
    """``summary.csv`` and ``summary.json`` beside the samples (atomic); returns their paths."""
    return [
        write_text(store.directory / "summary.csv", summary_csv(record)),
        write_text(store.directory / "summary.json", dumps(record)),
    ]


# --- robust relief design ----------------------------------------------------------------------------


def robust_record(res: Any) -> dict[str, Any]:
    """:func:`gearmesh.io.export.optimisation_record` of a robust optimisation, with the comparison
    of the robust and the nominal optimum under the same samples (edge units). ``objective_um``
    is then the percentile of the weighted objective over the samples, and
    ``corner_contact_free`` means free in at least that percentage of the samples."""
    from .export import optimisation_record

    out = optimisation_record(res)
    rb = res.robust
    if rb is None:
        return out
    out["robust"] = {
        "percentile": rb.percentile,
        "samples": rb.n_samples,
        "tolerance_class": rb.tolerance_class,
        "seed": rb.seed,
        "distribution": rb.distribution,
        "robust_optimum": res.optimum,
        "robust_objective_percentile_um": rb.robust_percentile * 1e6,
        "robust_corner_free_share": rb.robust_free_share,
        "nominal_optimum": rb.nominal_optimum,
        "nominal_objective_without_scatter_um": rb.nominal_objective * 1e6,
        "nominal_objective_percentile_um": rb.nominal_percentile * 1e6,
        "nominal_corner_free_share": rb.nominal_free_share,
        "robust_objective_samples_um": (np.asarray(rb.robust_samples) * 1e6).tolist(),
        "nominal_objective_samples_um": (np.asarray(rb.nominal_samples) * 1e6).tolist(),
    }
    return out


def robust_text(res: Any) -> str:
    """The robust optimum beside the nominal one, for people."""
    from .text import optimisation_text

    rb = res.robust
    if rb is None:
        return str(optimisation_text(res))
    p = f"P{rb.percentile:g}"

    def design(d: Mapping[str, float]) -> str:
        return ", ".join(f"{k} = {v:.4f}" for k, v in d.items())

    lines = [
        f"robust design: {p} over {rb.n_samples} samples of ISO 1328-1 class {rb.tolerance_class} "
        f"(seed {rb.seed}, {rb.distribution}); the objective below is that percentile",
        str(optimisation_text(res)).rstrip("\n"),
        f"  robust optimum  {design(res.optimum)}: {p} {rb.robust_percentile * 1e6:.4g} µm, "
        f"corner contact free in {100 * rb.robust_free_share:.0f} % of the samples",
        f"  nominal optimum {design(rb.nominal_optimum)}: {p} {rb.nominal_percentile * 1e6:.4g} µm "
        f"(without scatter {rb.nominal_objective * 1e6:.4g} µm), corner contact free in "
        f"{100 * rb.nominal_free_share:.0f} % of the samples"
        + (
            f" (below {rb.percentile:g} %: not a candidate of the robust search)"
            if rb.nominal_free_share < rb.percentile / 100.0 and res.feasible
            else ""
        ),
    ]
    return "\n".join(lines) + "\n"
