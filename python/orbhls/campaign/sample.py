"""The draws of each run: the seeding rule.

Run ``k`` (its Monte-Carlo draw, the same in every grid cell) has the seed sequence
``SeedSequence([master_seed, k])``, spawned into two children: the first feeds
``numpy.random.default_rng``, which draws the dispersions in declaration order; the second
gives the run's noise seed (the scenario's ``seed``), the top 63 bits of its first
``uint64`` word (TOML integers are signed 64-bit). So a run's seed and draws depend on the
master seed and ``k`` alone: not on the number of runs, the number of workers or the order
the runs are done in.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .spec import Dispersion


def streams(master_seed: int, draw: int) -> tuple[int, np.random.Generator]:
    """The noise seed and the generator of the dispersions for Monte-Carlo draw ``draw``.

    Returns
    -------
    seed : int
        In ``[0, 2**63)``.
    rng : numpy.random.Generator
        Draws the dispersions, in declaration order.
    """
    draws, noise = np.random.SeedSequence([master_seed, draw]).spawn(2)
    seed = int(noise.generate_state(1, dtype=np.uint64)[0] >> np.uint64(1))
    return seed, np.random.default_rng(draws)


def value(d: Dispersion, rng: np.random.Generator) -> Any:
    """One draw of a dispersion: a ``float``, or for ``choice`` one of its values as given
    (an ``int`` stays an ``int``)."""
    p = d.params
    if d.dist == "uniform":
        return float(rng.uniform(p["low"], p["high"]))
    if d.dist == "normal":
        return float(rng.normal(p["mean"], p["std"]))
    if d.dist == "lognormal":
        return float(rng.lognormal(p["mean"], p["sigma"]))
    return p["values"][int(rng.integers(len(p["values"])))]


def sample(
    master_seed: int, draw: int, dispersions: tuple[Dispersion, ...]
) -> tuple[int, dict[str, Any]]:
    """The noise seed and the dispersed values ``{key: value}`` of Monte-Carlo draw
    ``draw``."""
    seed, rng = streams(master_seed, draw)
    return seed, {d.key: value(d, rng) for d in dispersions}
