"""Type stubs of the extension module ``orbhls._orbhls`` (re-exported by ``orbhls``).

Conventions used throughout:

* SI units: m, kg, s, rad, N, N m (prismatic joints: m, m/s, N).
* Twists are ``[v; w]`` (linear first) and wrenches ``[f; n]`` (force first), both in body
  frames unless stated otherwise; spatial momenta are ``[linear; angular]``.
* Poses are 4x4 homogeneous matrices ``[[R, p], [0, 0, 0, 1]]`` mapping frame coordinates to
  parent (world) coordinates; pose arguments are checked to be rigid motions (tolerance 1e-6).
* Fixed base: ``q``, ``v``, ``tau`` all have length ``nq``.
* Floating base: ``q`` holds the joint angles only (length ``nq``); ``v = [V_b; qdot]``
  (length ``6 + nq``) with ``V_b`` the body twist of the base in the base frame; generalized
  forces ``[F_b; tau]`` with ``F_b`` the wrench applied at the base, in the base frame. The
  base pose enters only through gravity (``base_pose`` arguments, identity by default).

Array arguments (``_ArrayLike``) are anything NumPy converts to ``float64``: lists, tuples,
integer or ``float32`` arrays. Results are new ``float64`` arrays. A wrong shape, a non-real
dtype or a NaN/infinite entry raises ``ValueError`` or ``TypeError`` whose message names the
argument and the expected shape, for example ``q: expected shape (7,), got (6,)``.
"""

from collections.abc import Callable
from os import PathLike
from pathlib import Path
from typing import Any, Literal, NotRequired, TypedDict, final

import numpy as np
import numpy.typing as npt
from typing_extensions import disjoint_base

_ArrayLike = npt.ArrayLike
_Vector = npt.NDArray[np.float64]
_Matrix = npt.NDArray[np.float64]

__version__: str

class OrbhlsError(ValueError):
    """An error reported by the orbhls core, with the core's message.

    Raised for URDF files that cannot be read or describe an invalid model (unsupported joint
    type, non-physical inertia, not a tree, ...), unknown frame names, operations that need a
    floating-base (or fixed-base) model, joint positions outside their limits by more than
    the tolerance, a non-positive time step, and numerical failures (an inertia that is not
    positive definite). It is a ``ValueError``, so ``except ValueError`` catches it too.

    :class:`Scenario` raises it too, with the simulator's message: for scenario files that
    cannot be parsed or checked (naming the file and the key) and for runs that fail
    (giving the simulated time).
    """

@final
class Model:
    """A robot model loaded from URDF, fixed-base or floating-base (see the module doc for
    the conventions). Every URDF link is a frame under its own name; fixed joints are merged
    into their parent body.

    Methods may be called from several threads; calls on one model are serialized and run
    with the GIL released.
    """

    @staticmethod
    def from_urdf(
        path: str | PathLike[str],
        floating_base: bool = False,
        gravity: _ArrayLike = (0.0, 0.0, -9.81),
    ) -> Model:
        """Loads a URDF file.

        Args:
            path: the URDF file.
            floating_base: make the root link a free rigid body (the spacecraft or vehicle,
                ``nv = 6 + nq``) instead of fixing it to the world.
            gravity: gravity in the world frame (m/s^2), shape (3,); ``None`` means the
                default.

        Raises:
            OrbhlsError: the file cannot be read or parsed, or the model is invalid.
        """

    @staticmethod
    def orbital(
        arm_urdf: str | PathLike[str],
        mass: float,
        com: _ArrayLike,
        inertia: _ArrayLike,
        mount: _ArrayLike | None = None,
        gravity: _ArrayLike = (0.0, 0.0, 0.0),
        spacecraft_link: str = "spacecraft",
    ) -> Model:
        """An orbital robot composed in one call: an arm mounted on a spacecraft body.

        The arm's URDF is loaded fixed-base; the result is floating-base, its root body
        ``spacecraft_link`` the spacecraft (frame {B}). The arm's root link is rigidly
        attached at ``mount`` and its mass (with every fixed link merged into it) is added to
        the spacecraft body; every other arm link keeps its joint, inertia, limits and name,
        so the total mass is the spacecraft's plus the arm's.

        Args:
            arm_urdf: the arm's URDF file.
            mass: the spacecraft's mass (kg), finite and positive.
            com: its centre of mass in {B} (m), shape (3,).
            inertia: its inertia tensor about the centre of mass, axes of {B} (kg m^2),
                shape (3, 3): symmetric (to 1e-9 relative), positive definite, principal
                moments satisfying the triangle inequality.
            mount: the pose of the arm's root link in {B}, 4x4 (``None``: identity); its
                rotation must be orthonormal to 1e-9.
            gravity: gravity in the world frame (m/s^2), shape (3,); ``None`` means zero.
            spacecraft_link: the name of the spacecraft body; it must not be an arm link's.

        Raises:
            ValueError: ``com``, ``inertia``, ``mount`` or ``gravity`` of the wrong shape,
                with a non-finite entry (``com``, ``mount``, ``gravity``) or not a rigid
                motion (``mount``).
            TypeError: an argument of the wrong type.
            OrbhlsError: the arm's URDF cannot be read or is invalid, or the spacecraft is
                not physical (the message names ``mass``, ``com``, ``inertia`` or ``mount``),
                or ``spacecraft_link`` is the name of an arm link or frame.
        """

    @property
    def name(self) -> str:
        """The robot's name (from the URDF)."""
    @property
    def nq(self) -> int:
        """Number of joint coordinates (movable joints)."""
    @property
    def nv(self) -> int:
        """Number of generalized velocities: ``nq`` (fixed base) or ``6 + nq`` (floating)."""
    @property
    def is_floating(self) -> bool:
        """True for a floating-base model."""
    @property
    def joint_names(self) -> list[str]:
        """Names of the movable joints, in the order of ``q``."""
    @property
    def frame_names(self) -> list[str]:
        """Names of all frames: every URDF link (the root first), plus extra named frames."""
    @property
    def gravity(self) -> _Vector:
        """Gravity in the world frame (m/s^2), shape (3,)."""
    @property
    def lower(self) -> _Vector:
        """Lower position limits (rad or m), shape (nq,); ``-inf`` where unbounded."""
    @property
    def upper(self) -> _Vector:
        """Upper position limits (rad or m), shape (nq,); ``inf`` where unbounded."""
    @property
    def velocity_limit(self) -> _Vector:
        """Velocity limits (rad/s or m/s), shape (nq,); ``inf`` where none is given."""
    @property
    def effort_limit(self) -> _Vector:
        """Effort limits (N m or N), shape (nq,); ``inf`` where none is given."""
    @property
    def total_mass(self) -> float:
        """Total mass of the robot (kg), the root link included."""

    def crba(self, q: _ArrayLike) -> _Matrix:
        """Joint-space inertia matrix ``M(q)``, shape (nv, nv), symmetric positive definite.

        For a floating base ``M = [[M_b, M_bq], [M_bq^T, M_q]]``, all at the base frame:
        ``M_b`` is the locked inertia, ``M_q`` the fixed-base inertia of the arm.
        """

    def rnea(
        self, q: _ArrayLike, v: _ArrayLike, a: _ArrayLike, base_pose: _ArrayLike | None = None
    ) -> _Vector:
        """Inverse dynamics with gravity: the generalized forces ``M(q) a + c(q, v) + g(q)``,
        shape (nv,).

        Args:
            q: joint positions, shape (nq,).
            v: generalized velocities, shape (nv,) (floating: ``[V_b; qdot]``).
            a: generalized accelerations, shape (nv,) (floating: ``[dV_b/dt; qddot]``).
            base_pose: pose of the root in the world, 4x4 (only gravity depends on it).

        Returns:
            ``tau`` (N m); for a floating base ``[F_b; tau]``, ``F_b`` the base wrench in
            the base frame.
        """

    def aba(
        self, q: _ArrayLike, v: _ArrayLike, tau: _ArrayLike, base_pose: _ArrayLike | None = None
    ) -> _Vector:
        """Forward dynamics with gravity (articulated-body algorithm): the generalized
        acceleration, shape (nv,), under the generalized forces ``tau`` (shape (nv,); for a
        floating base ``[F_b; tau]`` with ``F_b`` the wrench at the base in the base frame).
        For a floating base the first six entries are ``dV_b/dt`` in the base frame.
        """

    def gravity_torques(self, q: _ArrayLike, base_pose: _ArrayLike | None = None) -> _Vector:
        """Generalized gravity ``g(q)``, shape (nv,): the generalized forces that hold the
        robot still against gravity (for a floating base, ``[F_b; tau]`` with the base
        wrench in the base frame)."""

    def bias_forces(self, q: _ArrayLike, v: _ArrayLike) -> _Vector:
        """Velocity bias ``c(q, v)`` (Coriolis and centrifugal forces, no gravity), shape
        (nv,): ``rnea(q, v, 0)`` without gravity."""

    def frame_pose(self, q: _ArrayLike, frame: str, base_pose: _ArrayLike | None = None) -> _Matrix:
        """Pose of the named frame in the world, 4x4; ``base_pose`` is the root's pose in the
        world (identity by default).

        Raises:
            OrbhlsError: unknown frame (the message lists the known ones).
        """

    def frame_jacobian(self, q: _ArrayLike, frame: str) -> _Matrix:
        """Body Jacobian of the named frame, shape (6, nv), linear rows first: the frame's
        body twist ``[v; w]`` (in the frame) is ``J @ v``. For a floating base the first six
        columns ``J_b`` map the base twist ``V_b``."""

    def momentum(self, q: _ArrayLike, v: _ArrayLike) -> _Vector:
        """Total spatial momentum ``[linear; angular]`` at the root, in the root frame, shape
        (6,). For a floating base this is ``p = M_b V_b + M_bq qdot`` at the base, in the
        base frame (the first six rows of ``M v``)."""

    def kinetic_energy(self, q: _ArrayLike, v: _ArrayLike) -> float:
        """Kinetic energy ``v^T M(q) v / 2`` (J)."""

    def potential_energy(self, q: _ArrayLike, base_pose: _ArrayLike | None = None) -> float:
        """Gravitational potential energy ``-sum m_i g . c_i`` (J), zero at the world origin;
        for a fixed base the root link is left out."""

    def locked_inertia(self, q: _ArrayLike) -> _Matrix:
        """Locked inertia ``M_b(q)``: the composite inertia of the whole robot at the base,
        in the base frame, 6x6 (linear first). Floating base only.

        Raises:
            OrbhlsError: the model has a fixed base.
        """

    def mechanical_connection(self, q: _ArrayLike) -> _Matrix:
        """Mechanical connection ``A_l = M_b^{-1} M_bq``, shape (6, nq): the locked velocity
        is ``mu = V_b + A_l qdot``. Floating base only (``OrbhlsError`` otherwise)."""

    def reduced_inertia(self, q: _ArrayLike) -> _Matrix:
        """Reduced inertia ``Lambda_q = M_q - M_bq^T A_l``, shape (nq, nq), symmetric positive
        definite. Floating base only (``OrbhlsError`` otherwise)."""

    def generalized_jacobian(self, q: _ArrayLike, frame: str) -> _Matrix:
        """Generalized Jacobian ``J_g = J - J_b A_l`` of the named frame, shape (6, nq),
        linear rows first. Floating base only (``OrbhlsError`` otherwise)."""

    # Batched calls: row ``k`` of every argument is state ``k``. Arguments are 2-D arrays of
    # ``N`` rows (any array-like, any memory layout); they are checked like the single-state
    # calls', with the row in the message (``q: non-finite value nan at index (3, 2)``,
    # ``v: expected shape (100, 13), got (99, 13)``); ``N = 0`` gives empty results. The loop
    # over the states runs with the GIL released, on the model's workspace. A failure at
    # state ``k`` raises ``OrbhlsError`` whose message starts with ``state k:``.

    def rnea_batch(
        self, q: _ArrayLike, v: _ArrayLike, a: _ArrayLike, base_pose: _ArrayLike | None = None
    ) -> _Matrix:
        """Inverse dynamics at ``N`` states: row ``k`` is ``rnea(q[k], v[k], a[k],
        base_pose[k])``, shape (N, nv).

        Args:
            q: joint positions, shape (N, nq).
            v: generalized velocities, shape (N, nv).
            a: generalized accelerations, shape (N, nv).
            base_pose: the root's pose in the world: one 4x4 pose for every state, or one per
                state, shape (N, 4, 4); identity by default.
        """

    def aba_batch(
        self, q: _ArrayLike, v: _ArrayLike, tau: _ArrayLike, base_pose: _ArrayLike | None = None
    ) -> _Matrix:
        """Forward dynamics at ``N`` states: row ``k`` is ``aba(q[k], v[k], tau[k],
        base_pose[k])``, shape (N, nv). ``q`` (N, nq); ``v`` and ``tau`` (N, nv);
        ``base_pose`` as in :meth:`rnea_batch`."""

    def crba_batch(self, q: _ArrayLike) -> npt.NDArray[np.float64]:
        """Joint-space inertia at ``N`` states, shape (N, nv, nv): ``[k]`` is ``crba(q[k])``;
        ``q`` has shape (N, nq)."""

    def frame_jacobian_batch(self, q: _ArrayLike, frame: str) -> npt.NDArray[np.float64]:
        """Body Jacobian of the named frame at ``N`` states, shape (N, 6, nv): ``[k]`` is
        ``frame_jacobian(q[k], frame)``; ``q`` has shape (N, nq).

        Raises:
            OrbhlsError: unknown frame (the message lists the known ones).
        """

class _OrbitalState(TypedDict):
    """The orbital robot's state, as returned by :meth:`Hls.observe`."""

    base_pose: _Matrix
    """Spacecraft pose ``g_b``, 4x4, in the inertial frame."""
    base_twist: _Vector
    """Spacecraft body twist ``V_b = [v; w]``, shape (6,), in the base frame (m/s, rad/s)."""
    locked_velocity: _Vector
    """Locked velocity ``mu = V_b + A_l qdot``, shape (6,), linear first."""
    momentum: _Vector
    """Momentum map ``Ad_{g_b}^{-T} p``, shape (6,), ``[linear; angular]`` in the inertial
    frame (N s, N m s)."""
    q: _Vector
    """Joint positions (rad), shape (nq,)."""
    qd: _Vector
    """Joint velocities (rad/s), shape (nq,)."""

_Compensation = Literal["none", "prediction", "passivity", "both"]

class _Passivity(TypedDict):
    observed: float
    """The energy the loop has dissipated since the reset (J); negative when it created."""
    kinetic_energy: float
    """The orbital robot's kinetic energy (J)."""
    port_work: float
    """The work of the OBSW and the external wrench since the reset (J)."""
    damping: float
    """The joint damping of this period (1/s)."""
    dissipation: float
    """The energy the damping dissipates in this period (J)."""
    dissipated: float
    """Everything the damping has dissipated (J)."""
    port_observed: float
    """M3: the energy the port between the simulated spacecraft and the vehicle has
    dissipated (J); negative when the vehicle's lag created energy."""
    port_damping: float
    """M3: the damping of the locked momentum in this period (1/s)."""
    port_dissipated: float
    """M3: everything the locked-momentum damping has dissipated (J)."""

@disjoint_base
class Hls:
    """Base class of the HLS modalities; not constructible itself.

    Each control period of the facility:

    1. ``observe(q, qd, ...)`` gives the orbital robot's state for the on-board software
       (OBSW), from the measured joints and the simulated spacecraft;
    2. the OBSW computes its command ``(tau_hat, f_b_hat)``;
    3. ``step(q, qd, tau_hat, ...)`` returns the facility command for the period starting now,
       computed from the measurements and the simulated state now, and then advances the
       simulated spacecraft by ``dt``.

    The orbital robot is simulated in free fall (its model's gravity is ignored); the
    facility's gravity is compensated by the command. Measured inputs: joint positions ``q``
    (rad) and velocities ``qd`` (rad/s), shape (nq,); ``f_e`` the external wrench ``[f; n]``
    at the end-effector frame, in that frame (F/T sensor, N and N m), default zero; for M2 and
    M3 also the measured vehicle pose (4x4, lab frame) and body twist (``[v; w]`` in the
    vehicle flange frame). Joint positions outside their limits by more than
    ``limit_tolerance`` raise ``OrbhlsError``. On any error the state is left as it was.
    """

    def reset(
        self,
        q: _ArrayLike,
        qd: _ArrayLike,
        base_pose: _ArrayLike | None = None,
        base_twist: _ArrayLike | None = None,
    ) -> None:
        """Sets the orbital robot's state: joints ``(q, qd)``, spacecraft pose ``base_pose``
        (4x4, inertial frame; identity by default) and body twist ``base_twist`` (shape (6,),
        ``[v; w]`` in the base frame; zero by default)."""

    def observe(
        self,
        q: _ArrayLike,
        qd: _ArrayLike,
        f_e: _ArrayLike | None = None,
        vehicle_pose: _ArrayLike | None = None,
        vehicle_twist: _ArrayLike | None = None,
    ) -> _OrbitalState:
        """The orbital robot's state at these measurements, for the OBSW; does not advance
        the simulation. ``vehicle_pose`` and ``vehicle_twist`` are required by M2 and M3 and
        must be given together."""

    def step(
        self,
        q: _ArrayLike,
        qd: _ArrayLike,
        tau_hat: _ArrayLike,
        f_b_hat: _ArrayLike | None = None,
        f_e: _ArrayLike | None = None,
        dt: float = 1e-3,
        vehicle_pose: _ArrayLike | None = None,
        vehicle_twist: _ArrayLike | None = None,
    ) -> Any:
        """Facility command for the period starting now; then advances the simulated
        spacecraft by ``dt``.

        Args:
            q, qd: measured joint positions (rad) and velocities (rad/s), shape (nq,).
            tau_hat: the OBSW's joint torques (N m), shape (nq,).
            f_b_hat: the OBSW's spacecraft wrench ``[f; n]`` in the base frame, shape (6,);
                zero (free-floating) by default.
            f_e: measured external wrench at the end-effector frame, in that frame, shape
                (6,); zero by default.
            dt: the control period (s), positive.
            vehicle_pose, vehicle_twist: measured vehicle pose (4x4) and body twist (6,);
                required by M2 and M3.

        Returns:
            M1, P0, P1: the facility's joint torques (N m), shape (nq,).
            M2: ``(tau, vehicle_wrench)``: joint torques and the vehicle's actuation wrench
            ``[f; n]`` in the vehicle flange frame, shape (6,).
            M3: ``(tau, vehicle_pose, vehicle_twist)``: joint torques and the vehicle's
            set-points for the end of the period, a 4x4 pose and a body twist (6,).
        """

    @property
    def method(self) -> Literal["m1", "m2", "m3", "p0", "p1"]:
        """The modality's name."""
    @property
    def nq(self) -> int:
        """Number of arm joints."""
    @property
    def vehicle(self) -> bool:
        """True when the facility is a vehicle (M2, M3, P1 on a vehicle): ``observe`` and
        ``step`` then need ``vehicle_pose`` and ``vehicle_twist``."""
    @property
    def passivity(self) -> _Passivity | None:
        """The passivity observer of the last step (M1, M3; ``None`` for the others)."""
    @property
    def base_pose(self) -> _Matrix:
        """Spacecraft pose ``g_b`` (4x4, inertial frame) of the latest observation (``reset``,
        ``observe`` or the observation made by ``step``, i.e. before its advance)."""
    @property
    def base_twist(self) -> _Vector:
        """Spacecraft body twist ``V_b`` (6,), ``[v; w]`` in the base frame, of the latest
        observation."""
    @property
    def locked_velocity(self) -> _Vector:
        """Locked velocity ``mu = V_b + A_l qdot`` (6,), linear first, of the latest
        observation."""
    @property
    def momentum(self) -> _Vector:
        """Momentum map ``Ad_{g_b}^{-T} p`` (6,), ``[linear; angular]`` in the inertial frame,
        of the latest observation. Constant in free motion (no ``f_b_hat``, no ``f_e``)."""

@final
class M1(Hls):
    """M1: a fixed-base facility manipulator (OGFM) executes the arm; the spacecraft
    ``(g_b, momentum map)`` is integrated in software from the Euler-Poincare equation using
    only the measured ``(q, qd)`` and ``f_e``. The command is the OGFM's inverse dynamics
    (with its gravity) at the orbital robot's joint acceleration, minus ``J^T f_e``
    (Theorem 1).

    Args:
        orbital: the orbital robot, a floating-base model.
        ogfm: the facility arm, a fixed-base model with the same joints.
        ee_frame: the frame of the F/T sensor (where ``f_e`` acts), in both models.
        limit_tolerance: how far (rad or m) a measured ``q`` may lie outside its limits.
        compensation: the delay compensation: ``"none"``, ``"prediction"`` (the measured
            joints propagated over ``loop_delay`` with the accelerations the HLS commanded),
            ``"passivity"`` (the energy observer and a joint damping that dissipates exactly
            the energy the loop created) or ``"both"``.
        loop_delay: the known loop delay in control periods (measurement and command delays
            together), an integer >= 0.
        max_damping: the passivity controller's largest damping (1/s), finite and >= 0.
    """

    def __new__(
        cls,
        orbital: Model,
        ogfm: Model,
        ee_frame: str,
        *,
        limit_tolerance: float = 0.02,
        compensation: _Compensation = "none",
        loop_delay: int = 1,
        max_damping: float = 200.0,
    ) -> M1: ...
    def step(
        self,
        q: _ArrayLike,
        qd: _ArrayLike,
        tau_hat: _ArrayLike,
        f_b_hat: _ArrayLike | None = None,
        f_e: _ArrayLike | None = None,
        dt: float = 1e-3,
        vehicle_pose: _ArrayLike | None = None,
        vehicle_twist: _ArrayLike | None = None,
    ) -> _Vector:
        """Joint torques (N m, shape (nq,)) for the period starting now; then advances the
        simulated spacecraft by ``dt``. See :meth:`Hls.step`."""

@final
class M2(Hls):
    """M2: a vehicle with a wrench (impedance) interface carries the arm; the spacecraft
    state is read from the measured vehicle pose and twist.

    Args:
        orbital: the orbital robot, a floating-base model.
        vm: the vehicle-manipulator, a floating-base model whose root is the vehicle flange.
        ee_frame: the frame of the F/T sensor, in both models.
        vehicle_map: ``"general"`` (inverse dynamics of the vehicle-manipulator at the
            orbital robot's accelerations: keeps pose, twist and joints for any vehicle) or
            ``"paper"`` (Theorem 2 of the paper: keeps the locked velocity; the pose follows
            only when the vehicle-manipulator's connection equals the orbital robot's).
        limit_tolerance: how far (rad or m) a measured ``q`` may lie outside its limits.
    """

    def __new__(
        cls,
        orbital: Model,
        vm: Model,
        ee_frame: str,
        vehicle_map: Literal["general", "paper"] = "general",
        *,
        limit_tolerance: float = 0.02,
    ) -> M2: ...
    def step(
        self,
        q: _ArrayLike,
        qd: _ArrayLike,
        tau_hat: _ArrayLike,
        f_b_hat: _ArrayLike | None = None,
        f_e: _ArrayLike | None = None,
        dt: float = 1e-3,
        vehicle_pose: _ArrayLike | None = None,
        vehicle_twist: _ArrayLike | None = None,
    ) -> tuple[_Vector, _Vector]:
        """``(tau, vehicle_wrench)`` for the period starting now: joint torques (N m, shape
        (nq,)) and the vehicle's actuation wrench ``[f; n]`` in the vehicle flange frame
        (shape (6,), gravity compensation included). ``vehicle_pose`` and ``vehicle_twist``
        are required. See :meth:`Hls.step`."""

@final
class M3(Hls):
    """M3: a position-controlled (admittance) vehicle carries the arm; the spacecraft is
    integrated as in M1 and commanded to the vehicle as pose and twist set-points.

    Args:
        orbital: the orbital robot, a floating-base model.
        vm: the vehicle-manipulator, a floating-base model whose root is the vehicle flange.
        ee_frame: the frame of the F/T sensor, in both models.
        limit_tolerance: how far (rad or m) a measured ``q`` may lie outside its limits.
        compensation: the delay compensation: ``"none"``, ``"prediction"`` (the measured
            joints propagated over ``loop_delay`` with the accelerations the HLS commanded),
            ``"passivity"`` (the energy observer and a joint damping that dissipates exactly
            the energy the loop created) or ``"both"``.
        loop_delay: the known loop delay in control periods (measurement and command delays
            together), an integer >= 0.
        max_damping: the passivity controller's largest damping (1/s), finite and >= 0.
        vehicle_delay: the vehicle's known set-point delay (s, finite and >= 0): under
            prediction the set-points are sent that far ahead.
    """

    def __new__(
        cls,
        orbital: Model,
        vm: Model,
        ee_frame: str,
        *,
        limit_tolerance: float = 0.02,
        compensation: _Compensation = "none",
        loop_delay: int = 1,
        max_damping: float = 200.0,
        vehicle_delay: float = 0.0,
    ) -> M3: ...
    def step(
        self,
        q: _ArrayLike,
        qd: _ArrayLike,
        tau_hat: _ArrayLike,
        f_b_hat: _ArrayLike | None = None,
        f_e: _ArrayLike | None = None,
        dt: float = 1e-3,
        vehicle_pose: _ArrayLike | None = None,
        vehicle_twist: _ArrayLike | None = None,
    ) -> tuple[_Vector, _Matrix, _Vector]:
        """``(tau, vehicle_pose, vehicle_twist)`` for the period starting now: joint torques
        (N m, shape (nq,)) and the vehicle set-points at the end of the period, a 4x4 pose in
        the inertial frame and a body twist ``[v; w]`` (6,). ``vehicle_pose`` and
        ``vehicle_twist`` (the measured vehicle) are required. See :meth:`Hls.step`."""

@final
class P0(Hls):
    """P0 (baseline): the arm as in M1; the spacecraft integrated from the full Hamel
    equations with state ``(g_b, V_b)`` and the OBSW torques, so residual torques make it
    drift.

    Args: as :class:`M1`.
    """

    def __new__(
        cls, orbital: Model, ogfm: Model, ee_frame: str, *, limit_tolerance: float = 0.02
    ) -> P0: ...
    def step(
        self,
        q: _ArrayLike,
        qd: _ArrayLike,
        tau_hat: _ArrayLike,
        f_b_hat: _ArrayLike | None = None,
        f_e: _ArrayLike | None = None,
        dt: float = 1e-3,
        vehicle_pose: _ArrayLike | None = None,
        vehicle_twist: _ArrayLike | None = None,
    ) -> _Vector:
        """Joint torques (N m, shape (nq,)); then advances the spacecraft by ``dt``."""

@final
class P1(Hls):
    """P1 (baseline): the arm as in M1; the spacecraft from the first row of the Hamel
    equations, with the joint acceleration obtained by differentiating ``qd`` and a
    first-order low-pass at ``cutoff_hz``: it injects non-physical momentum.

    On a fixed-base ``ogfm`` the arm is driven as in :class:`M1`; on a floating one (a
    position-controlled vehicle carrying the arm, as for :class:`M3`) the integrated spacecraft
    pose and twist are the vehicle's set-points and ``step`` returns
    ``(tau, vehicle_pose, vehicle_twist)`` as :class:`M3` does.

    Args:
        orbital, ogfm, ee_frame, limit_tolerance: as :class:`M1` (``ogfm`` may also be a
            floating vehicle-manipulator model).
        cutoff_hz: cut-off frequency of the low-pass (Hz), positive.
    """

    def __new__(
        cls,
        orbital: Model,
        ogfm: Model,
        ee_frame: str,
        cutoff_hz: float = 10.0,
        *,
        limit_tolerance: float = 0.02,
    ) -> P1: ...
    def step(
        self,
        q: _ArrayLike,
        qd: _ArrayLike,
        tau_hat: _ArrayLike,
        f_b_hat: _ArrayLike | None = None,
        f_e: _ArrayLike | None = None,
        dt: float = 1e-3,
        vehicle_pose: _ArrayLike | None = None,
        vehicle_twist: _ArrayLike | None = None,
    ) -> _Vector | tuple[_Vector, _Matrix, _Vector]:
        """Joint torques (N m, shape (nq,)) on a fixed base, ``(tau, vehicle_pose,
        vehicle_twist)`` on a vehicle; then advances the spacecraft by ``dt``."""

# -------------------------------------------------------------------------------------------
# Scenario runner
# -------------------------------------------------------------------------------------------

class ScenarioNotFoundError(OrbhlsError, FileNotFoundError):
    """A scenario file that does not exist or cannot be read. Both an :class:`OrbhlsError`
    (so a ``ValueError``) and a ``FileNotFoundError``; the message names the file."""

class _ObswState(_OrbitalState):
    """The state given to a Python OBSW callback: the orbital state of
    :meth:`Hls.observe`, plus which run it belongs to."""

    run: Literal["hls", "reference"]
    """``"hls"``: the HLS's orbital state (what the OBSW sees on the facility);
    ``"reference"``: the reference run's exact state."""

_ObswCallback = Callable[[float, _ObswState], tuple[_ArrayLike, _ArrayLike]]
"""``(t, state) -> (f_b_hat, tau_hat)``: ``t`` the start of the control period (s), ``state``
a :class:`_ObswState`; returns the spacecraft wrench ``f_b_hat`` ``[f; n]`` in the base
frame (N, N m), shape (6,), and the joint torques ``tau_hat`` (N m), shape (nq,)."""

class _Pair(TypedDict):
    linear: float
    angular: float

class _Contact(TypedDict):
    first_s: float | None
    """Time of the first contact or push (s); ``None`` if none."""
    duration_s: float
    """Total time with an external wrench (s)."""
    count: int
    """Number of contact onsets (pushes included)."""
    momentum_gain: _Pair
    """``|J(end) - J(first contact)|`` (N s, N m s)."""

class _ContactRecord(TypedDict):
    """One contact of one run (an interval with an external wrench; gaps of at most 3
    periods merged), in the summary's ``contacts``."""

    start_s: float
    """The first period with an external wrench (s)."""
    duration_s: float
    """From the first to the end of the last period with an external wrench (s)."""
    impulse: list[float]
    """``int F dt``, force part of the external wrench in the lab (inertial) frame, 3
    components (N s)."""
    impulse_norm: float
    """Its norm (N s)."""
    energy_exchanged: float
    """Work of the external wrench on the robot, ``int F_e . V_e dt`` (J; negative when the
    environment takes energy)."""
    restitution: float | None
    """``-v_n,out / v_n,in`` of the contact point's normal velocity relative to the
    structure at the first and last period inside it; ``None`` for pushes."""
    normal_velocity_in: float | None
    """Normal velocity at the first period inside the structure (m/s, negative
    approaching); ``None`` if it never entered."""
    normal_velocity_out: float | None
    """Normal velocity at the last period inside the structure (m/s)."""
    kinetic_energy_before: float
    """Kinetic energy of the orbital robot at the last period before the contact (J)."""
    kinetic_energy_after: float
    """Kinetic energy at the period that ends the contact, the 4th without a wrench (J)."""
    actuation_work: float
    """Work of the OBSW's actuation between these two periods (J)."""
    energy_created: float
    """``kinetic_energy_after - kinetic_energy_before - energy_exchanged -
    actuation_work`` (J): zero up to integration error for the reference; for the HLS, the
    energy the loop added."""
    touching: bool
    """The contact point was inside the structure."""
    pushing: bool
    """A scripted push acted."""
    closed: bool
    """``False`` when the run ended during the contact."""

class _ContactFidelity(_ContactRecord):
    """A contact of the HLS run (the facility's true wrench and motion, the HLS's orbital
    state) with the reference run's contact of the same rank."""

    reference: _ContactRecord | None
    """``None`` if the reference had fewer contacts."""

class _Tracking(TypedDict):
    q_max: float
    """Joint positions, max over joints and time (rad)."""
    base_position_max: float
    """Spacecraft position (m)."""
    base_rotation_max: float
    """Spacecraft orientation, the angle of ``R_ref^T R`` (rad)."""
    base_twist_max: float
    """Spacecraft body twist, 6-norm (mixed m/s and rad/s)."""

class _Timing(TypedDict):
    step_median_us: float
    """Median duration of the HLS step alone (us)."""
    step_max_us: float
    """Its maximum (us)."""

class _ReferenceSummary(TypedDict):
    contact: _Contact
    momentum_drift_free: _Pair

class _Limits(TypedDict):
    torque_saturated_steps: int
    vehicle_limited_steps: int

class _Summary(TypedDict):
    """The summary of a run: the same keys and values as the JSON written by
    ``orbhls run SCENARIO --summary run.json``."""

    scenario: str
    method: str
    steps: int
    dt: float
    """Control period (s)."""
    momentum_drift_free: _Pair
    """``max |J(t) - J(0)|`` of the HLS's momentum map before the first contact
    (N s, N m s)."""
    tracking_error: _Tracking
    """Errors against the reference run before the first contact of either run."""
    contact: _Contact
    """Contacts of the HLS run (from the facility's true external wrench)."""
    timing: _Timing
    seed: int
    facility_momentum_drift_free: _Pair | None
    """Vehicle facilities: the drift of the momentum map measured on the facility; ``None``
    on the fixed-base facility."""
    tracking_error_total: _Tracking
    """Errors against the reference over the whole run."""
    reference: _ReferenceSummary
    limits: _Limits
    wall_time_s: float
    """Wall time of the whole run, reference included (s)."""
    contacts: list[_ContactFidelity]
    """The HLS run's contacts one by one, each with the reference's of the same rank."""
    faults: NotRequired[list[_FaultRecord]]
    """Only when the safety supervisor stopped the run: its fault (the run ended after that
    period; ``steps`` counts the periods run and the time series end there)."""
    compensation: _Compensation
    """The HLS's delay compensation."""
    passivity: NotRequired[_PassivitySummary]
    """M1, M3: the HLS's passivity observer over the run."""

class _PassivitySummary(TypedDict):
    observed_min: float
    """The lowest observed energy (J): minus the most energy the loop had created and not
    dissipated at any period."""
    observed_end: float
    """The observed energy at the end (J)."""
    dissipated: float
    """What the controller dissipated (J)."""
    damping_max: float
    """Its largest damping (1/s)."""
    damped_periods: int
    """Periods with a non-zero damping."""
    port_observed_min: float
    """M3: the lowest energy observed at the port between the simulated spacecraft and the
    vehicle (J)."""
    port_dissipated: float
    """M3: what the locked-momentum damping dissipated (J)."""

class _FaultRecord(TypedDict):
    """A fault of the safety supervisor in a run's summary."""

    t: float
    """Start of the period in which it was detected (s)."""
    quantity: str
    """Short name: ``"q"``, ``"qd"``, ``"tau"``, ``"vehicle_speed"``, ..."""
    index: int | None
    """Joint or axis, where relevant."""
    value: float | None
    """The offending value (``None`` when not finite)."""
    limit: float | None
    """The limit it crossed (``None`` where none)."""
    message: str
    """The fault in a sentence."""

class _RunResult(TypedDict):
    """The result of :meth:`Scenario.run`: a plain ``dict`` with the summary and one
    ``float64`` array per time series (``bool`` for ``contact``, ``ref_contact``), row ``k``
    for the control period starting at ``t[k] = k dt``; ``N = steps``, ``n = nq``.

    States are those the log writes for the period: the HLS's orbital state from ``observe``
    (what the OBSW sees), the OBSW command, the facility command, and the reference run's
    state at the same time. Twists are ``[v; w]`` and wrenches ``[f; n]``.
    """

    summary: _Summary
    """As the CLI's summary JSON."""
    summary_json: str
    """The summary as ``orbhls run --summary`` writes it (the same bytes)."""
    t: _Vector
    """(N,): start of each control period (s)."""
    q: _Matrix
    """(N, n): joint positions of the HLS's orbital state, i.e. the measured joints (rad)."""
    qd: _Matrix
    """(N, n): joint velocities of the HLS's orbital state (rad/s)."""
    base_pose: _Matrix
    """(N, 4, 4): spacecraft pose ``g_b`` in the inertial frame."""
    base_twist: _Matrix
    """(N, 6): spacecraft body twist ``V_b`` in the base frame (m/s, rad/s)."""
    locked_velocity: _Matrix
    """(N, 6): locked velocity ``mu = V_b + A_l qdot``."""
    momentum: _Matrix
    """(N, 6): momentum map ``J``, ``[linear; angular]`` in the inertial frame (N s,
    N m s)."""
    tau_hat: _Matrix
    """(N, n): the OBSW's joint torques (N m)."""
    f_b_hat: _Matrix
    """(N, 6): the OBSW's spacecraft wrench, base frame (N, N m)."""
    tau: _Matrix
    """(N, n): the facility's commanded joint torques (N m), before the plant's limits and
    the command delay."""
    vehicle_wrench: _Matrix
    """(N, 6): M2: the vehicle actuation wrench (vehicle flange frame); zero otherwise."""
    vehicle_pose: _Matrix
    """(N, 4, 4): M3 (and P1 on a vehicle): the vehicle pose set-point (lab frame)."""
    vehicle_twist: _Matrix
    """(N, 6): M3: the vehicle body-twist set-point."""
    f_e: _Matrix
    """(N, 6): the true external (contact and push) wrench on the facility at the
    end-effector frame, in that frame (N, N m); zero out of contact."""
    f_e_measured: _Matrix
    """(N, 6): the F/T reading given to the HLS (noise, bias and delay included)."""
    contact: npt.NDArray[np.bool_]
    """(N,): an external wrench acts on the facility."""
    plant_q: _Matrix
    """(N, n): the facility's true joint positions (rad)."""
    plant_qd: _Matrix
    """(N, n): the facility's true joint velocities (rad/s)."""
    facility_momentum: _Matrix
    """(N, 6): vehicle facilities: the momentum map measured on the facility (the orbital
    robot's ``J`` at the measured vehicle pose, its filtered twist and the measured joints;
    inertial, linear first); NaN on the fixed-base facility."""
    ref_q: _Matrix
    """(N, n): the reference run's joint positions (rad)."""
    ref_qd: _Matrix
    """(N, n): the reference run's joint velocities (rad/s)."""
    ref_base_pose: _Matrix
    """(N, 4, 4): the reference run's spacecraft pose (inertial frame)."""
    ref_base_twist: _Matrix
    """(N, 6): the reference run's spacecraft body twist."""
    ref_locked_velocity: _Matrix
    """(N, 6): the reference run's locked velocity ``mu``."""
    ref_momentum: _Matrix
    """(N, 6): the reference run's momentum map (inertial, linear first)."""
    ref_f_e: _Matrix
    """(N, 6): the external wrench on the reference robot at its end-effector frame."""
    ref_contact: npt.NDArray[np.bool_]
    """(N,): an external wrench acts on the reference robot."""

@final
class Scenario:
    """A scenario of the simulated facility (the TOML files of ``assets/scenarios``, as run
    by the ``orbhls`` command line): the orbital robot, the facility and its model errors,
    the sensors and delays, the contacts and pushes, and the on-board software (OBSW).

    Load with :meth:`from_toml`, or build from a dict of the same keys with :meth:`from_dict`;
    :meth:`run` runs it on the simulated facility with its reference run (the orbital robot
    alone in free fall, with the same OBSW, the same pushes and the same client structure),
    the truth every run is scored against. A scenario is immutable; runs may be made from
    several threads (each run releases the GIL).
    """

    @staticmethod
    def from_toml(path: str | PathLike[str]) -> Scenario:
        """Reads, parses and checks a scenario file; model paths in it are relative to its
        folder.

        Raises:
            ScenarioNotFoundError: the file does not exist or cannot be read.
            OrbhlsError: a TOML syntax error, an unknown key, a missing or out-of-range
                value, a model file that cannot be loaded, or a method not available on the
                facility; the message names the file and the key, e.g.
                ``scenario.toml: `dt` = 0.5: must lie in [0.00001, 0.1]``.
        """

    @staticmethod
    def from_dict(config: dict[str, Any], base_dir: str | PathLike[str] | None = None) -> Scenario:
        """Builds a scenario from a dict with the keys of a scenario file, for example a file
        read with ``tomllib`` and then changed, checked by the same rules as the file.

        Values are ``bool``, ``int``, ``float``, ``str`` (``os.PathLike`` too), lists or
        tuples, NumPy arrays and scalars, and dicts for tables (a list of dicts for ``push``
        and ``fault``); ``None`` is not a value (leave the key out for its default).

        Args:
            config: the scenario's keys. Without a ``name`` key the scenario is called
                ``"scenario"``.
            base_dir: the folder model paths (``orbital.urdf``, ``facility.arm_urdf``) are
                relative to; ``None``: the current folder.

        Raises:
            TypeError: ``config`` is not a dict, a key is not a ``str``, or a value has none
                of the types above (the message names the key).
            ValueError: ``base_dir`` is not a folder.
            OrbhlsError: an unknown key, a missing, mistyped or out-of-range value, a model
                file that cannot be loaded: the message starts with ``scenario dict:`` and
                names the key, e.g. ``scenario dict: unknown field `colour`, expected one of
                ... in `facility```.
        """

    @property
    def name(self) -> str:
        """The ``name`` key, or the file's stem (``"scenario"`` for :meth:`from_dict`)."""
    @property
    def description(self) -> str:
        """The ``description`` key (empty by default)."""
    @property
    def path(self) -> Path | None:
        """The scenario file, as given to :meth:`from_toml`; ``None`` for :meth:`from_dict`."""
    @property
    def facility(self) -> Literal["fixed_base", "admittance_vehicle", "impedance_vehicle"]:
        """The facility kind (``facility.kind``)."""
    @property
    def methods(self) -> list[Literal["m1", "m2", "m3", "p0", "p1"]]:
        """The methods valid on this scenario: its ``methods`` key, in that order, or every
        method of the facility (fixed base: m1, p0, p1; admittance vehicle: m3, p1;
        impedance vehicle: m2)."""
    @property
    def default_method(self) -> Literal["m1", "m2", "m3", "p0", "p1"]:
        """The ``method`` key, or the first valid method."""
    @property
    def dt(self) -> float:
        """Control period (s)."""
    @property
    def duration(self) -> float:
        """Simulated duration (s)."""
    @property
    def steps(self) -> int:
        """Number of control periods, ``round(duration / dt)``."""
    @property
    def seed(self) -> int:
        """The ``seed`` key: the seed of every noise source when :meth:`run` gets none."""
    @property
    def nq(self) -> int:
        """Number of arm joints (``n``)."""
    @property
    def ee_frame(self) -> str:
        """The end-effector (F/T sensor) frame."""
    def run(
        self,
        method: Literal["m1", "m2", "m3", "p0", "p1"] | None = None,
        obsw: _ObswCallback | None = None,
        log: str | PathLike[str] | None = None,
        seed: int | None = None,
        series: bool = True,
        deterministic: bool = False,
    ) -> _RunResult:
        """Runs the scenario on the simulated facility with its reference run, in lockstep.

        The run is deterministic: the same scenario, method, OBSW and seed give identical
        time series (the timing entries of the summary excepted).

        Args:
            method: the HLS method, one of :attr:`methods` (case-insensitive); ``None``:
                :attr:`default_method`.
            obsw: ``None`` for the scenario's OBSW, or a callable
                ``(t, state) -> (f_b_hat, tau_hat)`` (see :data:`_ObswCallback`) that replaces
                it in both runs: each control period it is called first with the HLS's state
                (``state["run"] == "hls"``), whose command goes to the HLS, then with the
                reference run's exact state (``"reference"``), so twice per period with the
                same ``t``; a stateful controller should keep one state per ``state["run"]``.
                ``state`` holds new arrays: ``base_pose`` (4, 4) in the inertial frame,
                ``base_twist`` (6,) in the base frame, ``locked_velocity`` (6,), ``momentum``
                (6,) (inertial, linear first), ``q`` and ``qd`` (n,). The GIL is held only
                during the call. The return value must be a pair (tuple or list) of
                array-likes of shapes (6,) and (n,) with finite entries, otherwise
                ``ValueError`` (naming ``obsw return value`` and the expected shapes); that
                error, or any exception raised by the callable, stops the run and propagates
                unchanged, with a note giving the time and the run.
            log: write the MCAP log of the run here, as ``orbhls run --out`` does: protobuf
                messages (their schemas in the file, zstd-compressed chunks) on
                ``/orbital_state``, ``/reference_state``, ``/obsw_command``,
                ``/facility_command``, ``/measurement``, ``/contact``, ``/plant_state``,
                ``/tf`` (``foxglove.FrameTransforms``) and ``/contact/power`` (the energy
                balance of the HLS run and of the reference), one per channel per control
                period, ``/hls/passivity`` with M1 and M3, and ``/safety/fault`` and ``/log``
                (``foxglove.Log``) on a fault; :func:`orbhls.log.read_log` reads it back into
                arrays.
            seed: seed of every noise source (an int in [0, 2**64)); ``None``: :attr:`seed`.
            series: ``False``: return the summary only (no time series are kept; campaigns).
            deterministic: zero the wall-clock fields of the summary (``timing``,
                ``wall_time_s``), as ``orbhls run --deterministic``: the same scenario, method
                and seed then give byte-identical ``summary_json``.

        Returns:
            A ``dict`` (see :class:`_RunResult`): ``result["summary"]``,
            ``result["summary_json"]`` and, unless ``series=False``, the time series
            ``result["t"]``, ``result["q"]``, ... as NumPy arrays of ``steps`` rows.

        Raises:
            ValueError: an unknown method name.
            OrbhlsError: a method not valid on this scenario, or the run failed (a
                diverging simulation, an HLS error such as joints beyond their limits); the
                message gives the simulated time.
            OSError: the log cannot be written.
        """

class _Fault(TypedDict):
    """A fault latched by :class:`Supervisor`."""

    quantity: str
    """Short name: ``"q"``, ``"qd"``, ``"tau"``, ``"tau_rate"``, ``"momentum_jump"``,
    ``"period"``, ``"timestamp"``, ``"vehicle_position"``, ..."""
    description: str
    """The quantity in words."""
    index: int | None
    """Joint or axis, where relevant."""
    value: float
    """The offending value (NaN for a non-finite input)."""
    limit: float
    """The limit it crossed (NaN where none)."""
    message: str
    """The fault in a sentence."""

@final
class Supervisor:
    """The safety supervisor around a modality, with the same ``observe``, ``step`` and
    ``reset``.

    Each period it checks the inputs (timestamps when ``t`` is given, the period ``dt``, NaN,
    measured joints against the URDF position and velocity limits with margins, the vehicle's
    workspace box and speed) and the wrapped modality's command (NaN, torque limits, torque
    rate, vehicle set-points, the momentum-map jump beyond the applied wrench). On a fault it
    latches and ``step`` returns a safe command in the same period: the arm holds against
    gravity with damping, ``g(q) - D qd``, clamped to the torque limits (zero torque when
    ``q`` is not finite); a vehicle holds its last valid measured pose with zero twist.
    ``fault`` is then a dict until ``clear_fault`` or ``reset`` clears it, which they do only
    once the condition has gone (``OrbhlsError`` otherwise). The wrapped ``hls`` should not be
    stepped directly afterwards.
    """

    def __init__(
        self,
        hls: Hls,
        orbital: Model,
        facility: Model,
        ee_frame: str,
        *,
        position_margin: float = -0.02,
        velocity_scale: float = 1.0,
        torque_scale: float = 1.5,
        torque_rate_limit: float = 1e5,
        workspace_min: _ArrayLike | None = None,
        workspace_max: _ArrayLike | None = None,
        vehicle_speed_limit: float = 2.0,
        vehicle_angular_speed_limit: float = 2.0,
        vehicle_setpoint_rate_limit: float = 4.0,
        vehicle_setpoint_angular_rate_limit: float = 4.0,
        momentum_jump_tol: float = 5.0,
        max_period: float = 0.005,
        damping: _ArrayLike | None = None,
        vehicle_damping: _ArrayLike | None = None,
    ) -> None: ...
    def reset(
        self,
        q: _ArrayLike,
        qd: _ArrayLike,
        base_pose: _ArrayLike | None = None,
        base_twist: _ArrayLike | None = None,
    ) -> None:
        """Resets the wrapped modality and clears the fault, if the state passes the checks."""
    def observe(
        self,
        q: _ArrayLike,
        qd: _ArrayLike,
        f_e: _ArrayLike | None = None,
        vehicle_pose: _ArrayLike | None = None,
        vehicle_twist: _ArrayLike | None = None,
    ) -> _OrbitalState:
        """The wrapped modality's observation; raises ``OrbhlsError`` when a check fails or
        while a fault is latched."""
    def step(
        self,
        q: _ArrayLike,
        qd: _ArrayLike,
        tau_hat: _ArrayLike,
        f_b_hat: _ArrayLike | None = None,
        f_e: _ArrayLike | None = None,
        dt: float = 1e-3,
        vehicle_pose: _ArrayLike | None = None,
        vehicle_twist: _ArrayLike | None = None,
        t: float | None = None,
    ) -> Any:
        """The command as :meth:`Hls.step` returns it, or the safe command on a fault; never
        raises on a fault. ``t``: the measurement timestamp (s)."""
    def clear_fault(
        self,
        q: _ArrayLike,
        qd: _ArrayLike,
        f_e: _ArrayLike | None = None,
        vehicle_pose: _ArrayLike | None = None,
        vehicle_twist: _ArrayLike | None = None,
        t: float | None = None,
    ) -> None:
        """Clears the fault if the measurement passes every input check."""
    @property
    def fault(self) -> _Fault | None:
        """The latched fault, or ``None``."""
    @property
    def damping(self) -> _Vector:
        """The joint damping ``D`` of the safe hold (N m s/rad)."""
    @property
    def method(self) -> Literal["m1", "m2", "m3", "p0", "p1"]:
        """The wrapped modality."""
    @property
    def nq(self) -> int:
        """Number of arm joints."""

class _LoopAnalysis(TypedDict):
    scenario: str
    q: _Vector
    dt: float
    orbital_hz: _Vector
    orbital_damping_rates: _Vector
    delays: npt.NDArray[np.int64]
    spectral_radius: _Vector
    dominant_hz: _Vector
    fast_mode_modulus: _Vector
    fast_mode_hz: _Vector
    eigenvalues: list[npt.NDArray[np.complex128]]
    first_unstable_delay: int | None

def loop_analysis(
    scenario: Scenario,
    delays: tuple[int, int] = (0, 12),
    at: Literal["start", "goal"] = "start",
    friction: Literal["viscous", "tangent", "none"] = "viscous",
) -> _LoopAnalysis:
    """The fixed-base M1 loop of ``scenario`` (a fixed-base facility with the joint PD)
    linearized at rest at ``orbital.q0`` (``at="start"``) or ``obsw.q_goal`` (``"goal"``), for
    every total loop delay ``d`` of ``delays`` (inclusive bounds, periods; ``d`` =
    ``sensors.measurement_delay + sensors.command_delay``, 1 by default).

    ``friction``: the plant's friction in the model, its viscous part (``"viscous"``), with
    the Coulomb term's slope at rest (``"tangent"``, small oscillations) or none.

    Returns a dict: ``delays`` and, per delay, ``spectral_radius`` (stable below 1),
    ``dominant_hz`` (frequency of the eigenvalue of largest modulus), ``fast_mode_modulus``
    and ``fast_mode_hz`` (the largest eigenvalue above 20 Hz), ``eigenvalues`` (one complex
    array per delay, by decreasing modulus); ``orbital_hz`` and ``orbital_damping_rates``,
    the free orbital arm's natural frequencies and velocity-loop rates under the PD;
    ``first_unstable_delay`` (``None``: stable over the range); ``q`` and ``dt``.

    Raises:
        OrbhlsError: the scenario has no fixed-base facility or no joint PD.
        ValueError: an unknown ``at`` or ``friction``, or an empty range.
    """
