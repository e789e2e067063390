"""The examples in ``examples/`` run as written (as scripts; each is a jupytext notebook), and what
they show holds: the notebook session builds a pair, compares three reliefs on one figure, shows
the HTML summaries and exports a DataFrame."""

from __future__ import annotations

import runpy
import warnings
from pathlib import Path

import numpy as np
import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def run_example(name: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> dict:
    monkeypatch.chdir(tmp_path)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # an example must run clean
        return runpy.run_path(str(EXAMPLES / name), run_name="__main__")


def test_every_example_is_tested():
    assert sorted(p.name for p in EXAMPLES.glob("*.py")) == [
        "dynamic_excitation.py",
        "notebook_tour.py",
        "relief_study.py",
    ]


def test_notebook_tour(tmp_path, monkeypatch):
    ns = run_example("notebook_tour.py", tmp_path, monkeypatch)
    p, comparison = ns["p"], ns["comparison"]
    assert len(p.figure.axes) == 3 and len(p.lines("lste")) == 3  # three reliefs on one figure
    assert [t.get_text() for t in p.axes[0].get_legend().get_texts()] == list(ns["reliefs"])
    assert (tmp_path / "three_reliefs.png").read_bytes()[:4] == b"\x89PNG"
    assert (tmp_path / "comparison.png").read_bytes()[:4] == b"\x89PNG"
    html = ns["results"][2]._repr_html_()
    assert "<table" in html and "µrad" in html and "N/(mm·µm)" in html
    assert "<table" in ns["model"]._repr_html_() and "Comparison of 3 designs" in comparison._repr_html_()
    assert comparison.models == 1
    if ns["table"] is not None:  # pandas installed
        assert list(ns["table"].index) == list(ns["reliefs"])
        np.testing.assert_allclose(
            ns["table"]["lste_ptp_um"].to_numpy(), comparison.columns["lste_ptp"] * 1e6
        )
        assert (tmp_path / "relieved.csv").read_text(encoding="utf-8").startswith("pinion_angle_deg,")


def test_dynamic_excitation(tmp_path, monkeypatch):
    ns = run_example("dynamic_excitation.py", tmp_path, monkeypatch)
    assert (tmp_path / "excitation.csv").read_text(encoding="utf-8").startswith("order_mesh,")
    k = ns["k"]
    stiffness = ns["ideal"].mesh_stiffness
    theta = ns["ideal"].pinion_angle
    full = ns["ideal"].order_spectrum("mesh_stiffness").evaluate(theta)  # every order: the samples again
    np.testing.assert_allclose(full, stiffness, rtol=1e-9)
    error = k.evaluate(theta) - stiffness  # ten orders of a stepped curve: 8.6 % rms of the peak-to-peak
    assert np.sqrt(np.mean(error**2)) < 0.1 * np.ptp(stiffness)
    assert ns["mesh_frequency_hz"] == pytest.approx(750.0)  # 30 teeth at 1500 rpm
    assert ns["once_per_rev"].min() > 0.1 and len(ns["span"].axes) == 3


@pytest.mark.slow
def test_relief_study(tmp_path, monkeypatch):
    ns = run_example("relief_study.py", tmp_path, monkeypatch)
    for name in ("rp_map.png", "harris.png", "sweep.png", "tradeoff.png"):
        assert (tmp_path / name).read_bytes()[:4] == b"\x89PNG"
    assert ns["optimum"].feasible and "µm" in ns["optimum"]._repr_html_()
