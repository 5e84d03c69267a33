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
* :class:`OrbhlsError`: errors reported by the core (a ``ValueError``).

Array arguments accept anything NumPy converts to ``float64`` (lists, tuples, integer or
``float32`` arrays). A wrong shape, a non-real dtype or a NaN raises ``ValueError`` or
``TypeError`` naming the argument and the expected shape.
"""

from ._orbhls import M1, M2, M3, P0, P1, Hls, Model, OrbhlsError, __version__

__all__ = [
    "Hls",
    "M1",
    "M2",
    "M3",
    "Model",
    "OrbhlsError",
    "P0",
    "P1",
    "__version__",
]

# -------------------------------------------------------------------------------------------
# Scenario runner: ``orbhls.Scenario`` will wrap the scenario runner of crates/sim. It does
# not exist yet; it will be imported from ._orbhls and added to __all__ here.
# -------------------------------------------------------------------------------------------
