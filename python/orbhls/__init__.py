"""orbhls: hardware-in-the-loop simulation of orbital robots on facility manipulators.

An orbital robot (a spacecraft carrying a robot arm) is simulated on on-ground facility
manipulators through the inertia-decoupled (Lagrange-Poincare) equations of motion.

Conventions, everywhere: SI units; twists ``[v; w]`` linear first and wrenches ``[f; n]``
force first, in body frames; for a floating base the velocity is ``v = [V_b; qdot]`` with
``V_b`` the base body twist in the base frame, and generalized forces are
``[F_b; tau]`` with ``F_b`` the wrench at the base, in the base frame. Poses are 4x4
homogeneous matrices.

Contents:

* :class:`Model`: a URDF model and its rigid-body algorithms (CRBA, RNEA, ABA, Jacobians,
  momentum, energies) and, for a floating base, the Lagrange-Poincare quantities.
* :class:`M1`, :class:`M2`, :class:`M3`: the HLS modalities; :class:`P0`, :class:`P1`: the
  baselines. All derive from :class:`Hls`.
* :class:`Supervisor`: the safety supervisor around a modality: the same ``observe``,
  ``step`` and ``reset``, a safe command on a fault, and the latched ``fault`` (``None`` or a
  dict).
* :class:`Scenario`: the TOML scenarios of the simulated facility (``assets/scenarios``):
  ``Scenario.from_toml(path).run(method, obsw=None, log=None, seed=None)`` runs one on the
  simulated facility with its reference run and returns a dict with the summary (as the
  ``orbhls`` command line's JSON) and the time series as NumPy arrays; ``obsw`` may be a
  Python callable ``(t, state) -> (f_b_hat, tau_hat)``; ``log`` writes the MCAP log, which
  ``orbhls.log.read_log(path)`` reads back into NumPy arrays per channel (the ``log`` extra).
  ``Scenario.from_dict(config, base_dir)`` builds one from a dict with the file's keys.
* :class:`Campaign`: campaigns of scenario runs (Monte-Carlo dispersions and grid sweeps,
  locally or on a Dask cluster; ``orbhls.campaign``, ``docs/campaigns.md``);
  :class:`CampaignError`: a campaign file that cannot be run. Loaded on first use: they need
  the ``campaign`` extra (``pip install orbhls[campaign]``) only to write results.
* :class:`OrbhlsError`: errors reported by the core and the scenario runner (a
  ``ValueError``); :class:`ScenarioNotFoundError`: a scenario file that cannot be read (also
  a ``FileNotFoundError``).

Array arguments accept anything NumPy converts to ``float64`` (lists, tuples, integer or
``float32`` arrays). A wrong shape, a non-real dtype or a NaN raises ``ValueError`` or
``TypeError`` naming the argument and the expected shape.
"""

from typing import TYPE_CHECKING, Any

from ._orbhls import (
    M1,
    M2,
    M3,
    P0,
    P1,
    Hls,
    Model,
    OrbhlsError,
    Scenario,
    ScenarioNotFoundError,
    Supervisor,
    __version__,
    loop_analysis,
)

if TYPE_CHECKING:
    from .campaign import Campaign, CampaignError

__all__ = [
    "Campaign",
    "CampaignError",
    "Hls",
    "M1",
    "M2",
    "M3",
    "Model",
    "OrbhlsError",
    "P0",
    "P1",
    "Scenario",
    "ScenarioNotFoundError",
    "Supervisor",
    "__version__",
    "loop_analysis",
]


def __getattr__(name: str) -> Any:
    """``Campaign`` and ``CampaignError``, imported from ``orbhls.campaign`` on first use."""
    if name in ("Campaign", "CampaignError"):
        from . import campaign

        return getattr(campaign, name)
    raise AttributeError(f"module 'orbhls' has no attribute {name!r}")
