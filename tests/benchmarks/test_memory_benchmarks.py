"""The memory benchmark (opt-in, minutes): a 10^7-design ``gearmesh sweep`` to CSV in a new process.

Run with::

    .venv/bin/python -m pytest tests/benchmarks/test_memory_benchmarks.py -m benchmark --benchmark-enable

It runs the ``sweep_memory`` case of :data:`gearmesh.verify.bench.CASES` (3163 x 3163 = 10 004 569
designs of Model I at 20 positions, CSV to a temporary file, the default memory budget) and asserts
the issue's target: the run completes within 2 GiB of peak resident memory (or is refused up front
with its reason, which then fails the test with that reason). The wall time, designs per second, the
peak and the model's estimate are in ``extra_info``.
"""

from __future__ import annotations

import pytest

from gearmesh.verify.bench import CASES

pytestmark = pytest.mark.benchmark(group="gearmesh-memory")


def test_sweep_of_ten_million_designs_within_2_gib(benchmark):
    case = CASES["sweep_memory"]
    params = case.resolved_params(quick=False)
    state = case.setup(params)
    result = benchmark.pedantic(case.run, args=(state,), rounds=1, iterations=1, warmup_rounds=0)
    metrics = case.metrics(result)
    benchmark.extra_info.update({"case": case.name, **{k: v for k, v in metrics.items() if k != "refused"}})
    assert result["exit"] == 0, f"refused up front: {metrics['refused']}"
    assert result["n_designs"] == 3163**2
    assert 0 < result["peak_rss_bytes"] <= 2 * 2**30, f"peak {result['peak_rss_bytes'] / 2**20:.0f} MiB"
    assert result["peak_rss_bytes"] <= result["estimate_bytes"]  # the model bounds what it admitted
