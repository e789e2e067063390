"""Figures of Monte Carlo tolerance studies: histograms and ECDFs of the samples, and the robust
relief optimum beside the nominal one. matplotlib is imported when a figure is made."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .core import _pyplot

__all__ = ["MAIN_QUANTITIES", "plot_distributions", "plot_robust"]

MAIN_QUANTITIES = ("lste_ptp_um", "lste_h1_um", "lste_sb1_um", "mesh_stiffness_min_N_per_m")


def _ecdf(ax: Any, values: np.ndarray, label: str | None = None, **kw: Any) -> None:
    v = np.sort(np.asarray(values, dtype=float))
    ax.step(v, np.arange(1, v.size + 1) / v.size, where="post", label=label, **kw)


def plot_distributions(
    store: Any, record: Mapping[str, Any], quantities: Sequence[str] = MAIN_QUANTITIES
) -> Any:
    """Histogram (left) and empirical CDF (right) of each quantity of a run, with the nominal value
    and the 5th, 50th and 95th percentiles marked. ``store`` gives the columns
    (:class:`gearmesh.io.export_montecarlo.SampleStore`), ``record`` the summary. A run with a
    speed also shows ``dynamic_factor`` when ``quantities`` is the default."""
    plt = _pyplot()
    if quantities is MAIN_QUANTITIES and "dynamic_factor" in record["quantities"]:
        quantities = (*MAIN_QUANTITIES, "dynamic_factor")

    fig, axes = plt.subplots(len(quantities), 2, figsize=(10, 2.6 * len(quantities)), squeeze=False)
    inputs = record["inputs"]
    for row, name in enumerate(quantities):
        q = record["quantities"][name]
        v = store.column(name)
        ax_h, ax_e = axes[row]
        ax_h.hist(v, bins=q["edges"], color="C0", alpha=0.8)
        ax_h.set_ylabel("samples")
        _ecdf(ax_e, v, color="C0")
        ax_e.set_ylabel("ECDF")
        ax_e.set_ylim(0, 1)
        for ax in (ax_h, ax_e):
            if q.get("nominal") is not None:
                ax.axvline(q["nominal"], color="k", lw=1.2, label="nominal")
            for p, style in (("p5", ":"), ("p50", "--"), ("p95", ":")):
                ax.axvline(q[p], color="C3", lw=1.0, ls=style, label=p)
            ax.set_xlabel(name)
            ax.grid(alpha=0.3)
        if row == 0:
            ax_e.legend(fontsize=8, loc="lower right")
    fig.suptitle(
        f"{record['n_samples']:,} samples, ISO 1328-1 class {inputs['tolerance_class']}, "
        f"{inputs['torque_Nm']:g} N m, seed {inputs['seed']}"
    )
    fig.tight_layout()
    return fig


def plot_robust(result: Any) -> Any:
    """ECDFs of the objective of the robust and the nominal relief optimum under the same samples,
    with the percentile that the robust design minimises (``result``: an
    :class:`~gearmesh.studies.OptimisationResult` with ``robust``)."""
    plt = _pyplot()

    rb = result.robust
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for label, values, color in (
        ("robust optimum " + _design(result.optimum), rb.robust_samples, "C0"),
        ("nominal optimum " + _design(rb.nominal_optimum), rb.nominal_samples, "C1"),
    ):
        _ecdf(ax, np.asarray(values) * 1e6, label=label, color=color)
    ax.axhline(rb.percentile / 100.0, color="k", lw=0.8, ls=":")
    ax.axvline(rb.robust_percentile * 1e6, color="C0", lw=1.0, ls="--")
    ax.axvline(rb.nominal_percentile * 1e6, color="C1", lw=1.0, ls="--")
    name = (
        "LSTE peak-to-peak"
        if result.objective_name == "peak_to_peak"
        else f"LSTE mesh order {result.harmonic}"
    )
    ax.set_xlabel(f"weighted {name} [um]")
    ax.set_ylabel("ECDF over the samples")
    ax.set_title(
        f"{rb.n_samples} samples, ISO 1328-1 class {rb.tolerance_class}: P{rb.percentile:g} "
        f"{rb.robust_percentile * 1e6:.3g} um (robust) vs {rb.nominal_percentile * 1e6:.3g} um (nominal)"
    )
    ax.set_ylim(0, 1)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    return fig


def _design(d: Mapping[str, float]) -> str:
    return "(" + ", ".join(f"{k} {v:.3g}" for k, v in d.items()) + ")"
