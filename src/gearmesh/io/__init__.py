"""The input/output edge: input files through the schema, the export layer, atomic files.

Modules::

    files    atomic output: complete files or none; special files written in place
    case     Case and AnalysisSettings
    toml     TOML input files and presets as cases (every rule from gearmesh.schema)
    export   results in edge units as dicts, JSON, CSV and DataFrames
    spectra  order spectra, Fourier coefficients and TE in µm, µrad, arcsec (dynamic models)
    compare  a comparison of designs as a table, CSV, JSON, DataFrame, HTML
    frames   DataFrames of the studies (Rp map, Harris map, optimum)
    html     the notebook summaries (_repr_html_) in edge units
    variants the [[variant]] tables of a file: the designs of gearmesh compare
    text     the human-readable tables the commands print
    docs     the example input file and the input reference, generated from the schema

Names are imported on first use (the command line's start-up stays short).
"""

from __future__ import annotations

from typing import Any

from .._lazy import LazyExports

_EXPORTS = {
    "AnalysisSettings": "case",
    "Case": "case",
    "example_config": "docs",
    "atomic_path": "files",
    "check_output_path": "files",
    "fill_text": "files",
    "write_bytes": "files",
    "write_text": "files",
    "load_case": "toml",
    "parse_case": "toml",
    "parse_values": "toml",
    "read_profile_table": "toml",
}

__all__ = sorted([*_EXPORTS, "EXAMPLE_CONFIG"])
_LAZY = LazyExports(__name__, _EXPORTS, globals(), cache=False)


def __getattr__(name: str) -> Any:
    if name == "EXAMPLE_CONFIG":
        from .docs import example_config

        return example_config()
    return _LAZY.get(name)
