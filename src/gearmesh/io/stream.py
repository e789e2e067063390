"""Streamed outputs of a sweep: CSV and JSON written a chunk of designs at a time into an open file.

The bytes are those of :func:`~gearmesh.io.export.design_csv` and of
``dumps(design_record(table), indent=None)`` for the whole table; no function here holds the whole
text. CSV rows are written as their chunk arrives. JSON lists each column whole before the next
one, so the chunks' columns (and curves) in edge units are first put into an unnamed temporary
file (:class:`Spill`, 8 bytes a number, removed however the run ends) and read back a chunk at a
time to be formatted.
"""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Iterable
from typing import IO, Any

import numpy as np

from ..studies import DesignTable
from .export import _clean, _columns_csv, design_columns, design_record

__all__ = ["Spill", "write_design_csv", "write_design_json"]

PER_DESIGN = ("columns", "curves")  # keys of design_record whose arrays have one row per design


def write_design_csv(fh: IO[str], chunks: Iterable[DesignTable]) -> int:
    """Write the CSV of consecutive design-table chunks to ``fh``; returns the number of designs."""
    n = 0
    for t in chunks:
        fh.write(_columns_csv(design_columns(t), header=n == 0))
        n += t.n_designs
    return n


class Spill:
    """Arrays put aside in an unnamed temporary file (in ``directory``, else the system's temporary
    directory) and read back one at a time."""

    def __init__(self, directory: str | os.PathLike[str] | None = None) -> None:
        self.fh = tempfile.TemporaryFile(dir=directory)  # noqa: SIM115 - closed by close()
        self.size = 0

    def put(self, a: np.ndarray) -> tuple[int, np.dtype[Any], tuple[int, ...]]:
        """Store ``a``; returns the key that :meth:`get` takes."""
        a = np.ascontiguousarray(a)
        key = (self.size, a.dtype, a.shape)
        self.fh.write(a.data)
        self.size += a.nbytes
        return key

    def get(self, key: tuple[int, np.dtype[Any], tuple[int, ...]]) -> np.ndarray:
        """The array stored under ``key``."""
        offset, dtype, shape = key
        self.fh.seek(offset)
        count = int(np.prod(shape))
        return np.frombuffer(self.fh.read(count * dtype.itemsize), dtype=dtype, count=count).reshape(shape)

    def close(self) -> None:
        self.fh.close()


def _items(a: np.ndarray) -> str:
    """The items of JSON list ``a`` (without its brackets), as ``dumps`` writes them."""
    values = a.tolist()
    if a.dtype.kind == "f" and not np.isfinite(a).all():
        values = _clean(values)
    return json.dumps(values, allow_nan=False)[1:-1]


def write_design_json(
    fh: IO[str], chunks: Iterable[DesignTable], spill_dir: str | os.PathLike[str] | None = None
) -> int:
    """Write ``dumps(design_record(table), indent=None)`` of the table the chunks make to ``fh``;
    returns the number of designs. The per-design arrays wait in a :class:`Spill` in ``spill_dir``."""
    spill = Spill(spill_dir)
    try:
        record: dict[str, Any] = {}  # the first chunk's record, its per-design parts as spill keys
        n = 0
        for t in chunks:
            rec = design_record(t)
            for key, value in rec.items():
                if key in PER_DESIGN:
                    part = record.setdefault(key, {})
                    for name, arr in value.items():
                        part.setdefault(name, []).append(spill.put(np.asarray(arr)))
                else:
                    record.setdefault(key, value)
            n += t.n_designs
        if not n:
            raise ValueError("no designs to write")
        record["n_designs"] = n
        fh.write("{")
        for i, (key, value) in enumerate(record.items()):
            fh.write((", " if i else "") + json.dumps(key) + ": ")
            if key not in PER_DESIGN:
                fh.write(json.dumps(_clean(value), allow_nan=False))
                continue
            fh.write("{")
            for j, (name, parts) in enumerate(value.items()):
                fh.write((", " if j else "") + json.dumps(name) + ": [")
                for k, part in enumerate(parts):
                    fh.write((", " if k else "") + _items(spill.get(part)))
                fh.write("]")
            fh.write("}")
        fh.write("}\n")
        return n
    finally:
        spill.close()
