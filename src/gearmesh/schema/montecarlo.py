"""Inputs of the Monte Carlo tolerance studies: ``[montecarlo]`` and the flags of ``gearmesh montecarlo``
and ``gearmesh optimize --robust``.

The tolerance classes are the flank tolerance classes of ISO 1328-1:2013 (1 to 11), and class 0,
which is not ISO's: no deviations at all (every sample is the nominal gear pair).
"""

from __future__ import annotations

from .core import Field, Table

__all__ = [
    "CHUNK_SIZE",
    "DISTRIBUTION",
    "MONTECARLO",
    "PERCENTILE",
    "ROBUST_SAMPLES",
    "SAMPLES",
    "SAMPLES_LIMIT",
    "SEED",
    "SIDEBANDS",
    "SPAN",
    "SPEED",
    "TOLERANCE_CLASS",
    "WORKERS",
]

SAMPLES_LIMIT = 1_000_000_000  # samples of one run (the Parquet store grows by ~150 bytes a sample)

SAMPLES = Field(
    "samples",
    "number of random samples (gear pairs drawn within the tolerance class)",
    kind="int",
    low=1,
    high=SAMPLES_LIMIT,
    default=1000,
    flag="--samples",
)
TOLERANCE_CLASS = Field(
    "tolerance_class",
    "ISO 1328-1:2013 flank tolerance class of both members, 1 (finest) to 11; 0 means no deviations",
    kind="int",
    low=0,
    high=11,
    default=None,
    flag="--tolerance-class",
    note="required for montecarlo and for optimize --robust",
    example=6,
)
SEED = Field(
    "seed",
    "root seed: sample i draws from numpy SeedSequence(seed, spawn_key=(i,))",
    kind="int",
    low=0,
    high=2**63 - 1,
    default=0,
    flag="--seed",
)
DISTRIBUTION = Field(
    "distribution",
    "distribution of each deviation within its tolerance: 'uniform' over [-T, T], or 'normal' with "
    "T = 3 sigma truncated at T",
    kind="choice",
    choices=("uniform", "normal"),
    default="uniform",
    flag="--distribution",
)
SPAN = Field(
    "span",
    "span each sample is evaluated over: the 'hunting' period (every tooth pair), a pinion 'revolution' "
    "or a 'gear_revolution'",
    kind="choice",
    choices=("hunting", "revolution", "gear_revolution"),
    default="hunting",
    flag="--span",
)
POSITIONS = Field(
    "positions",
    "positions per mesh period of each sample",
    kind="int",
    low=8,
    high=100_000,
    default=64,
    flag="--positions",
    note="a sample is also limited to 2,000,000 positions over its span; docs/montecarlo.md gives the "
    "discretisation error of each quantity",
)
SIDEBANDS = Field(
    "sidebands",
    "shaft orders on each side of a mesh harmonic searched for its largest sideband",
    kind="int",
    low=1,
    high=10,
    default=3,
    flag="--sidebands",
)
CHUNK_SIZE = Field(
    "chunk_size",
    "samples per task (default: sized to about one second of work)",
    kind="int",
    low=1,
    high=10_000_000,
    default=None,
    flag="--chunk-size",
)
WORKERS = Field(
    "workers",
    "worker processes of the local cluster (default: one per CPU)",
    kind="int",
    low=1,
    high=1024,
    default=None,
    flag="--workers",
)
PERCENTILE = Field(
    "percentile",
    "percentile of the objective over the samples that optimize --robust minimises",
    low=0.0,
    low_open=True,
    high=100.0,
    default=90.0,
    flag="--percentile",
)
SPEED = Field(
    "speed_rpm",
    "pinion speed at which every sample's dynamic factor Kv (max dynamic / static mesh force) is computed; "
    "not given: no dynamics",
    unit="rpm",
    attr="speed",
    low=0.0,
    high=1e6,
    low_open=True,
    default=None,
    flag="--speed-rpm",
    note="the dynamics settings (model, damping, samples_per_period, periods, inertias) come from the case's "
    "[dynamics] table, as in gearmesh dynamics; each sample is one time integration (docs/montecarlo.md)",
    example=3000.0,
)
ROBUST_SAMPLES = Field(
    "robust_samples",
    "samples every candidate design of optimize --robust is evaluated under (the same for all)",
    kind="int",
    low=1,
    high=100_000,
    default=64,
)

MONTECARLO = Table(
    "montecarlo",
    "the tolerance study of `gearmesh montecarlo` and the scatter of `gearmesh optimize --robust`",
    (
        TOLERANCE_CLASS,
        SAMPLES,
        SEED,
        DISTRIBUTION,
        SPAN,
        POSITIONS,
        SIDEBANDS,
        CHUNK_SIZE,
        SPEED,
        PERCENTILE,
        ROBUST_SAMPLES,
    ),
    notes="Each sample draws single pitch, profile slope and profile form deviations of every tooth of both "
    "members within the class's tolerances (ISO 1328-1:2013 clause 5.3); the case's tip and root relief "
    "are kept, its [errors] tables are refused. Flags override the table.",
)
