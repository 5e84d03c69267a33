//! The TOML schema of a scenario: every key, its unit and its default. Unknown keys are
//! errors (`deny_unknown_fields`).

use orbhls_core::hls::HlsConfig;
use orbhls_core::safety::SafetyConfig;
use serde::Deserialize;

use crate::integrator::Scheme;

/// The scenario's `integrator`.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum IntegratorKind {
    /// Error-controlled embedded pair ([`Scheme::Adaptive`]).
    #[default]
    Adaptive,
    /// Fixed-step fourth-order RKMK ([`Scheme::Rkmk4`]).
    Rkmk4,
}

impl ScenarioConfig {
    /// The plants' integration scheme from `integrator`, `substeps` and `tolerance`.
    pub fn scheme(&self) -> Scheme {
        match self.integrator {
            IntegratorKind::Adaptive => Scheme::Adaptive {
                tolerance: self.tolerance,
            },
            IntegratorKind::Rkmk4 => Scheme::Rkmk4 {
                substeps: self.substeps,
            },
        }
    }
}

/// A scenario file.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ScenarioConfig {
    /// Name (default: the file stem).
    #[serde(default)]
    pub name: Option<String>,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Simulated duration (s).
    pub duration: f64,
    /// Control period (s).
    #[serde(default = "defaults::dt")]
    pub dt: f64,
    /// The integrator of the facility plant and of the reference run (see
    /// [`crate::integrator`]): `"adaptive"` (default), the error-controlled embedded pair that
    /// tries one step per control period and halves it where its error estimate exceeds
    /// `tolerance`; or `"rkmk4"`, fourth-order RKMK with `substeps` equal steps per period.
    #[serde(default)]
    pub integrator: IntegratorKind,
    /// Integration sub-steps per control period of the `"rkmk4"` integrator (the `"adaptive"`
    /// one chooses its own; 1 to 100).
    #[serde(default = "defaults::substeps")]
    pub substeps: usize,
    /// The `"adaptive"` integrator's tolerance: the largest accepted local error estimate of a
    /// step, max-norm over the state in its units (rad, rad/s, m, m/s); from 1e-12 to 1e-3.
    #[serde(default = "defaults::tolerance")]
    pub tolerance: f64,
    /// Seed of every noise source (overridden by `--seed`).
    #[serde(default = "defaults::seed")]
    pub seed: u64,
    /// Methods valid on this scenario (default: every method of the facility kind).
    #[serde(default)]
    pub methods: Option<Vec<String>>,
    /// The method run when none is given (default: the first valid one).
    #[serde(default)]
    pub method: Option<String>,
    /// The orbital robot.
    pub orbital: OrbitalConfig,
    /// The facility.
    pub facility: FacilityConfig,
    /// HLS options (`orbhls_core::hls::HlsConfig`: `p1_cutoff_hz`, `limit_tolerance`,
    /// `vehicle_map`, and the delay compensation `compensation`, `loop_delay`, `max_damping`,
    /// `vehicle_delay`). Unless given, `compensation` is `"both"`, `loop_delay` is the scenario's own,
    /// `sensors.measurement_delay + sensors.command_delay`, and `vehicle_delay` the admittance
    /// vehicle's set-point delay `delay_cycles / interface_hz` (see [`known_delays`]).
    #[serde(default)]
    pub hls: HlsConfig,
    /// Sensors and delays.
    #[serde(default)]
    pub sensors: SensorConfig,
    /// The client structure and contact model.
    #[serde(default)]
    pub contact: ContactConfig,
    /// Scripted pushes at the end-effector.
    #[serde(default, rename = "push")]
    pub pushes: Vec<PushConfig>,
    /// The OBSW.
    pub obsw: ObswConfig,
    /// The safety supervisor's limits (`orbhls_core::safety::SafetyConfig`; joint limits are
    /// the facility URDF's).
    #[serde(default)]
    pub safety: SafetyConfig,
    /// Faults injected into the run (for testing the supervisor).
    #[serde(default, rename = "fault")]
    pub faults: Vec<FaultInjection>,
}

/// What an injected fault does: a corruption of what the runner gives the safety supervisor
/// (the measurement, its timestamp or the OBSW command) in the period starting at `t`, one
/// kind for each class of fault the supervisor detects.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum FaultKind {
    /// NaN in the measured joint position `q[joint]` for one period.
    NanMeasurement,
    /// `value` rad added to the measured joint position `q[joint]` for one period (an encoder
    /// glitch): beyond the joint limit, a joint position fault.
    PositionOffset,
    /// `value` rad/s added to the measured joint velocity `q̇[joint]` for one period (a glitch
    /// of the velocity filter): beyond the velocity limit, a joint velocity fault.
    VelocityOffset,
    /// `value` N m added to the OBSW torque of `joint` for one period: beyond the effort
    /// limit, a torque fault.
    TorqueSpike,
    /// `value` N m added to the OBSW torque of `joint` from `t` on (an offset that appears at
    /// once): within the effort limit but faster than the torque rate limit, a torque rate
    /// fault.
    TorqueStep,
    /// NaN in the OBSW torque of `joint` for one period: a non-finite OBSW command.
    NanCommand,
    /// `value` added to component `axis` of the OBSW spacecraft wrench `F̂_b` for one period
    /// (N for axes 0–2, N m for 3–5). On a position-controlled vehicle it moves or turns the
    /// simulated spacecraft, and with it the vehicle pose set-point: a set-point rate fault
    /// (linear for a force, angular for a moment) where the rate limit is tighter than the
    /// speed limit.
    WrenchSpike,
    /// The measurement timestamp repeats the previous one for one period: a stale measurement.
    StaleTimestamp,
    /// The measurement timestamp lies one period before the previous one (a measurement
    /// delivered out of order): an out-of-order fault.
    OutOfOrderTimestamp,
    /// The period arrives `value` s late: its measurement timestamp lies `value` s after the
    /// nominal one, so that the time since the previous period is `dt + value`; beyond the
    /// watchdog (`safety.max_period`), a control period fault.
    LatePeriod,
    /// `value` m added to the measured vehicle position along lab axis `axis` for one period
    /// (a tracking glitch; vehicle facilities): outside the workspace box, a vehicle position
    /// fault.
    VehiclePositionOffset,
    /// `value` added to component `axis` of the measured vehicle body twist for one period
    /// (m/s for axes 0–2, rad/s for 3–5; a glitch of the twist estimate; vehicle facilities).
    /// Beyond the vehicle speed limit it is a vehicle speed fault. Below it, on the
    /// wrench-controlled vehicle (M2, whose momentum map comes from the measured twist), the
    /// momentum map jumps by about the spacecraft's inertia times `value` with no wrench to
    /// explain it: a momentum-map jump fault.
    VehicleTwistOffset,
}

impl FaultKind {
    /// Whether `joint` selects a joint (else it is ignored).
    pub fn uses_joint(self) -> bool {
        matches!(
            self,
            FaultKind::NanMeasurement
                | FaultKind::PositionOffset
                | FaultKind::VelocityOffset
                | FaultKind::TorqueSpike
                | FaultKind::TorqueStep
                | FaultKind::NanCommand
        )
    }

    /// The number of components `axis` selects among (0: `axis` is ignored).
    pub fn axes(self) -> usize {
        match self {
            FaultKind::VehiclePositionOffset => 3,
            FaultKind::WrenchSpike | FaultKind::VehicleTwistOffset => 6,
            _ => 0,
        }
    }

    /// Whether the fault corrupts a vehicle measurement (vehicle facilities only).
    pub fn needs_vehicle(self) -> bool {
        matches!(
            self,
            FaultKind::VehiclePositionOffset | FaultKind::VehicleTwistOffset
        )
    }
}

/// A `[[fault]]` entry: a fault injected at the period starting at `t`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FaultInjection {
    /// What is injected.
    pub kind: FaultKind,
    /// Simulated time (s): the period `round(t / dt)`.
    pub t: f64,
    /// The joint (nan_measurement, position_offset, velocity_offset, torque_spike,
    /// torque_step, nan_command; default 0).
    #[serde(default)]
    pub joint: usize,
    /// The component (vehicle_position_offset: lab axis 0–2; wrench_spike,
    /// vehicle_twist_offset: 0–2 linear, 3–5 angular; default 0).
    #[serde(default)]
    pub axis: usize,
    /// The size of the corruption, in the unit of the corrupted quantity (see
    /// [`FaultKind`]; default 0).
    #[serde(default)]
    pub value: f64,
}

impl FaultInjection {
    /// The control period it is injected in.
    pub fn period(&self, dt: f64) -> usize {
        (self.t / dt).round() as usize
    }
}

/// The simulated orbital robot and its initial state (Assumption 1: the facility starts in
/// the same state).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OrbitalConfig {
    /// URDF of the orbital robot (its root link the spacecraft), relative to the scenario
    /// file. Give either this or `arm_urdf` with the spacecraft's mass properties.
    #[serde(default)]
    pub urdf: Option<String>,
    /// URDF of the arm alone, relative to the scenario file, mounted on a spacecraft body
    /// (link `spacecraft`) given by `mass`, `com` and `inertia`: the orbital robot is composed
    /// by [`OrbitalBuilder`](orbhls_core::OrbitalBuilder), with the arm's root link (and its
    /// mass) rigidly attached at `mount_xyz` / `mount_rpy`.
    #[serde(default)]
    pub arm_urdf: Option<String>,
    /// Spacecraft mass (kg), with `arm_urdf`.
    #[serde(default)]
    pub mass: Option<f64>,
    /// Spacecraft centre of mass in `{B}` (m), with `arm_urdf`.
    #[serde(default)]
    pub com: Option<[f64; 3]>,
    /// Spacecraft inertia tensor about its centre of mass, axes of `{B}` (kg m², rows), with
    /// `arm_urdf`.
    #[serde(default)]
    pub inertia: Option<[[f64; 3]; 3]>,
    /// Position of the arm's root link in `{B}` (m; default zero), with `arm_urdf`.
    #[serde(default)]
    pub mount_xyz: Option<[f64; 3]>,
    /// Orientation of the arm's root link in `{B}`, roll-pitch-yaw (rad; default zero), with
    /// `arm_urdf`.
    #[serde(default)]
    pub mount_rpy: Option<[f64; 3]>,
    /// The end-effector frame (F/T sensor frame), in both models.
    #[serde(default = "defaults::ee_frame")]
    pub ee_frame: String,
    /// Initial joint positions (rad).
    pub q0: Vec<f64>,
    /// Initial joint velocities (rad/s; default zero).
    #[serde(default)]
    pub qd0: Option<Vec<f64>>,
    /// Initial position of `{B}` in the inertial (lab) frame (m).
    #[serde(default)]
    pub base_xyz: [f64; 3],
    /// Initial orientation of `{B}`, roll-pitch-yaw (rad).
    #[serde(default)]
    pub base_rpy: [f64; 3],
    /// Initial body twist of `{B}` `[v; ω]`.
    #[serde(default)]
    pub base_twist: [f64; 6],
}

/// Which facility.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum FacilityKind {
    /// The fixed-base LWR-4 (M1, P0, P1).
    FixedBase,
    /// The LWR-4 on a position-controlled vehicle (M3, P1).
    AdmittanceVehicle,
    /// The LWR-4 on a wrench-controlled vehicle (M2).
    ImpedanceVehicle,
}

/// The facility and how its true parameters differ from the HLS's model.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FacilityConfig {
    /// Facility kind.
    pub kind: FacilityKind,
    /// URDF of the facility arm (the HLS's model), relative to the scenario file.
    #[serde(default = "defaults::arm_urdf")]
    pub arm_urdf: String,
    /// Model errors of the true arm.
    #[serde(default)]
    pub errors: ErrorsConfig,
    /// Joint friction of the true arm.
    #[serde(default)]
    pub friction: FrictionConfig,
    /// Admittance vehicle: interface and servo.
    #[serde(default)]
    pub vehicle: VehicleConfig,
    /// Impedance vehicle: the vehicle body.
    #[serde(default)]
    pub vehicle_body: BodyConfig,
}

/// Model errors (see [`ModelErrors`](crate::plant::ModelErrors)).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct ErrorsConfig {
    /// Relative error of the link masses.
    pub mass: f64,
    /// Relative error of the centre-of-mass coordinates.
    pub com: f64,
    /// Relative error of the rotational inertias.
    pub inertia: f64,
    /// Relative gravity-compensation error.
    pub gravity: f64,
}

impl Default for ErrorsConfig {
    fn default() -> Self {
        Self {
            mass: 0.02,
            com: 0.02,
            inertia: 0.05,
            gravity: 0.003,
        }
    }
}

/// Joint friction of the true arm: `τ_f = b q̇ + c tanh(q̇ / v_c)`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct FrictionConfig {
    /// Viscous coefficients `b` per joint (N m s/rad).
    pub viscous: Vec<f64>,
    /// Coulomb levels `c` per joint (N m).
    pub coulomb: Vec<f64>,
    /// Smoothing velocity `v_c` (rad/s).
    pub velocity: f64,
}

impl Default for FrictionConfig {
    fn default() -> Self {
        Self {
            viscous: vec![0.02, 0.02, 0.01, 0.01, 0.002, 0.001, 1e-4],
            coulomb: vec![0.05, 0.05, 0.02, 0.02, 0.005, 0.002, 2e-4],
            velocity: 0.01,
        }
    }
}

/// The admittance vehicle (defaults from the KR 120 under RSI: 250 Hz, a few cycles of
/// delay, a servo of about ten hertz).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct VehicleConfig {
    /// Servo bandwidth (Hz).
    pub bandwidth_hz: f64,
    /// Servo damping ratio.
    pub damping: f64,
    /// Interface rate (Hz).
    pub interface_hz: f64,
    /// Set-point delay in interface cycles.
    pub delay_cycles: usize,
    /// Workspace box of `{B}`, lower corner (lab, m).
    pub workspace_min: [f64; 3],
    /// Workspace box of `{B}`, upper corner (lab, m).
    pub workspace_max: [f64; 3],
    /// Linear speed limit (m/s).
    pub max_linear_speed: f64,
    /// Angular speed limit (rad/s).
    pub max_angular_speed: f64,
}

impl Default for VehicleConfig {
    fn default() -> Self {
        Self {
            bandwidth_hz: 8.0,
            damping: 0.9,
            interface_hz: 250.0,
            delay_cycles: 2,
            workspace_min: [-1.5, -2.0, 0.5],
            workspace_max: [2.5, 2.0, 2.5],
            max_linear_speed: 1.0,
            max_angular_speed: 1.5,
        }
    }
}

/// A rigid body: the impedance vehicle (mass, centre of mass in `{B}`, principal inertias
/// about it, axes parallel to `{B}`).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct BodyConfig {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in `{B}` (m).
    pub com: [f64; 3],
    /// Principal inertias about the centre of mass (kg m²).
    pub inertia: [f64; 3],
}

impl Default for BodyConfig {
    fn default() -> Self {
        Self {
            mass: 20.0,
            com: [0.0, 0.0, -0.15],
            inertia: [0.4, 0.5, 0.3],
        }
    }
}

/// Sensors and delays.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct SensorConfig {
    /// Encoder quantization step (rad).
    pub encoder_resolution: f64,
    /// Encoder noise standard deviation (rad).
    pub encoder_noise: f64,
    /// Joint-velocity low-pass cut-off (Hz).
    pub velocity_cutoff_hz: f64,
    /// F/T force noise standard deviation per axis (N).
    pub ft_force_noise: f64,
    /// F/T moment noise standard deviation per axis (N m).
    pub ft_torque_noise: f64,
    /// F/T force bias (N).
    pub ft_force_bias: [f64; 3],
    /// F/T moment bias (N m).
    pub ft_torque_bias: [f64; 3],
    /// Readings averaged by the tare before the run.
    pub ft_tare_samples: usize,
    /// Contact threshold on the force (N).
    pub ft_force_threshold: f64,
    /// Contact threshold on the moment (N m).
    pub ft_torque_threshold: f64,
    /// Vehicle-twist low-pass cut-off (Hz).
    pub vehicle_twist_cutoff_hz: f64,
    /// Measurement delay (control periods).
    pub measurement_delay: usize,
    /// Command delay (control periods).
    pub command_delay: usize,
}

impl Default for SensorConfig {
    fn default() -> Self {
        Self {
            encoder_resolution: 1e-6,
            encoder_noise: 2e-6,
            velocity_cutoff_hz: 100.0,
            ft_force_noise: 0.05,
            ft_torque_noise: 0.002,
            ft_force_bias: [0.3, -0.2, 0.5],
            ft_torque_bias: [0.01, -0.02, 0.005],
            ft_tare_samples: 500,
            ft_force_threshold: 0.6,
            ft_torque_threshold: 0.03,
            vehicle_twist_cutoff_hz: 10.0,
            measurement_delay: 1,
            command_delay: 0,
        }
    }
}

/// The client structure.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum StructureKind {
    /// None.
    #[default]
    None,
    /// A plane.
    Plane,
    /// A box.
    Box,
}

/// The client structure (lab frame) and the contact model.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct ContactConfig {
    /// Structure kind.
    pub structure: StructureKind,
    /// Plane: a point of the surface (m).
    pub point: [f64; 3],
    /// Plane: outward normal (normalized on load).
    pub normal: [f64; 3],
    /// Box: centre (m).
    pub center: [f64; 3],
    /// Box: orientation, roll-pitch-yaw (rad).
    pub rpy: [f64; 3],
    /// Box: half extents (m).
    pub half_extents: [f64; 3],
    /// Normal stiffness (N/m).
    pub stiffness: f64,
    /// Normal damping (N s/m).
    pub damping: f64,
    /// Friction coefficient.
    pub friction: f64,
    /// Friction regularization velocity (m/s).
    pub slip_velocity: f64,
    /// The contact point in the tool frame (m).
    pub tool_point: [f64; 3],
}

impl Default for ContactConfig {
    fn default() -> Self {
        Self {
            structure: StructureKind::None,
            point: [0.0; 3],
            normal: [0.0, 0.0, 1.0],
            center: [0.0; 3],
            rpy: [0.0; 3],
            half_extents: [0.1; 3],
            stiffness: 5000.0,
            damping: 40.0,
            friction: 0.3,
            slip_velocity: 0.005,
            tool_point: [0.0, 0.0, 0.0],
        }
    }
}

/// Push time profile.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum ProfileConfig {
    /// Half-sine.
    #[default]
    HalfSine,
    /// Constant.
    Constant,
}

/// A scripted push (tool frame).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PushConfig {
    /// Start (s).
    pub start: f64,
    /// Duration (s).
    pub duration: f64,
    /// Peak force in the tool frame (N).
    #[serde(default)]
    pub force: [f64; 3],
    /// Peak moment in the tool frame (N m).
    #[serde(default)]
    pub torque: [f64; 3],
    /// Profile.
    #[serde(default)]
    pub profile: ProfileConfig,
}

/// The OBSW.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ObswConfig {
    /// Free-floating joint PD between two configurations.
    JointPd(JointPdConfig),
    /// Free-floating Cartesian PD.
    CartesianPd(CartesianConfig),
    /// Spacecraft and end-effector pose regulation.
    FullyActuated(CartesianConfig),
}

/// The joint PD.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct JointPdConfig {
    /// Goal configuration (rad); the start is `orbital.q0`.
    pub q_goal: Vec<f64>,
    /// Start of the motion (s).
    #[serde(default)]
    pub t_start: f64,
    /// Duration of the motion (s).
    pub duration: f64,
    /// Bandwidth of the inertia-shaped gains (Hz).
    #[serde(default = "defaults::joint_hz")]
    pub bandwidth_hz: f64,
    /// Damping ratio.
    #[serde(default = "defaults::damping")]
    pub damping: f64,
    /// How the gains are shaped by the reduced inertia `Λ_q`.
    #[serde(default)]
    pub gains: GainShaping,
    /// Explicit per-joint proportional gains (N m/rad), overriding the shaped ones (the gains
    /// are then constant: the other one shaped at `orbital.q0`).
    #[serde(default)]
    pub kp: Option<Vec<f64>>,
    /// Explicit per-joint derivative gains (N m s/rad).
    #[serde(default)]
    pub kd: Option<Vec<f64>>,
}

/// The joint PD's gain shaping (`obsw.gains`).
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum GainShaping {
    /// `K_p = ω² Λ_q(q)`, `K_d = 2ζω Λ_q(q)` at the state's joints, every period: every mode
    /// of the free arm at the stated bandwidth, at every configuration.
    #[default]
    Full,
    /// `K_p = ω² Λ_q(q₀)`, `K_d = 2ζω Λ_q(q₀)`, constant: the stated bandwidth at the start
    /// only (away from it, the modes spread: up to 9 Hz at scenario 1's goal).
    FullAtStart,
    /// `k_p,i = ω² Λ_q,ii(q₀)`, `k_d,i = 2ζω Λ_q,ii(q₀)` from the diagonal only: the coupled
    /// modes get much faster velocity loops, which 2 ms of loop delay destabilize at
    /// scenario 1's start (see `docs/loop-analysis.md`).
    Diagonal,
}

/// The Cartesian controllers.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CartesianConfig {
    /// End-effector displacement of the goal, in the inertial frame (m).
    pub offset: [f64; 3],
    /// Start of the motion (s).
    #[serde(default)]
    pub t_start: f64,
    /// Duration of the motion (s).
    pub duration: f64,
    /// Translation bandwidth (Hz).
    #[serde(default = "defaults::translation_hz")]
    pub translation_hz: f64,
    /// Rotation bandwidth (Hz).
    #[serde(default = "defaults::rotation_hz")]
    pub rotation_hz: f64,
    /// Damping ratio of the end-effector PD.
    #[serde(default = "defaults::damping")]
    pub damping: f64,
    /// Null-space posture bandwidth (Hz).
    #[serde(default = "defaults::posture_hz")]
    pub posture_hz: f64,
    /// Largest effective mass the translation gains are scaled with (kg).
    #[serde(default = "defaults::max_mass")]
    pub max_mass: f64,
    /// Largest effective inertia the rotation gains are scaled with (kg m²).
    #[serde(default = "defaults::max_inertia")]
    pub max_inertia: f64,
    /// Spacecraft bandwidth (Hz; fully actuated only).
    #[serde(default = "defaults::base_hz")]
    pub base_hz: f64,
    /// Spacecraft damping ratio (fully actuated only).
    #[serde(default = "defaults::damping")]
    pub base_damping: f64,
}

/// Default values.
pub mod defaults {
    /// 1 ms.
    pub fn dt() -> f64 {
        1e-3
    }
    /// 4 sub-steps.
    pub fn substeps() -> usize {
        4
    }
    /// The adaptive integrator's tolerance (1e-6).
    pub fn tolerance() -> f64 {
        crate::integrator::DEFAULT_TOLERANCE
    }
    /// Seed 1.
    pub fn seed() -> u64 {
        1
    }
    /// The flange.
    pub fn ee_frame() -> String {
        "tool".into()
    }
    /// The LWR-4 asset next to the scenarios.
    pub fn arm_urdf() -> String {
        "../lwr4.urdf".into()
    }
    /// Joint PD bandwidth (Hz).
    pub fn joint_hz() -> f64 {
        2.0
    }
    /// Damping ratio.
    pub fn damping() -> f64 {
        1.0
    }
    /// End-effector translation bandwidth (Hz).
    pub fn translation_hz() -> f64 {
        1.0
    }
    /// End-effector rotation bandwidth (Hz).
    pub fn rotation_hz() -> f64 {
        1.5
    }
    /// Posture bandwidth (Hz).
    pub fn posture_hz() -> f64 {
        0.5
    }
    /// Effective-mass cap of the translation gains (kg).
    pub fn max_mass() -> f64 {
        5.0
    }
    /// Effective-inertia cap of the rotation gains (kg m²).
    pub fn max_inertia() -> f64 {
        0.1
    }
    /// Spacecraft bandwidth (Hz).
    pub fn base_hz() -> f64 {
        0.1
    }
}

/// The delay compensation of a scenario whose `[hls]` table (in `raw`, the parsed file) does not
/// set it: both the predictor and the passivity controller (the best of the variants measured in
/// the validation report), over the delays the scenario knows, the loop delay of the sensors and
/// the vehicle's set-point delay.
pub fn known_delays(config: &mut ScenarioConfig, raw: &toml::Table) {
    let given = |key: &str| {
        raw.get("hls")
            .and_then(|h| h.as_table())
            .is_some_and(|h| h.contains_key(key))
    };
    if !given("compensation") {
        config.hls.compensation = orbhls_core::hls::Compensation::Both;
    }
    if !given("loop_delay") {
        config.hls.loop_delay = config.sensors.measurement_delay + config.sensors.command_delay;
    }
    if !given("vehicle_delay") && config.facility.kind == FacilityKind::AdmittanceVehicle {
        let v = &config.facility.vehicle;
        if v.interface_hz > 0.0 {
            // Not the command delay: under prediction the simulated spacecraft already runs at
            // the time the commands arrive.
            config.hls.vehicle_delay = v.delay_cycles as f64 / v.interface_hz;
        }
    }
}
