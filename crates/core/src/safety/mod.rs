//! Safety supervision of an HLS that commands a real facility robot.
//!
//! [`Supervisor`] wraps any [`Hls`] modality and is itself an [`Hls`]. Each period it checks
//! the inputs (timestamps, the control period, NaN/∞, measured joint positions and velocities
//! against the URDF limits with margins, the measured vehicle pose against a workspace box and
//! its speed), runs the wrapped step, and checks its output (NaN/∞, joint torques against the
//! URDF effort limits, their rate of change, the vehicle set-points against the workspace, a
//! speed limit and a linear and an angular rate limit) and the momentum map `𝒥`: its change
//! over one period beyond what the wrench on the spacecraft explains,
//! `|𝒥_k − 𝒥_{k−1} − Ad_{g_mid}^{-T}(F̂_b + J_bᵀ F_e) dt| > tol` (6-vector norm, with the
//! wrapped modality's `g_b`, `V_b` and the midpoint `g_mid = g_b exp(dt V_b / 2)` of the
//! momentum-consistent integrator).
//!
//! On the first violation the supervisor latches a typed [`Fault`] and returns a safe command
//! in the same period, and every later period until the fault is cleared:
//! - the arm holds against gravity with damping, `τ = g(q) − D q̇`, computed on the
//!   facility's model (the fixed-base arm, or the vehicle-manipulator at the measured vehicle
//!   pose) and clamped to the torque limits; with a non-finite `q` (or one of the wrong
//!   length) the torque is zero (the arm's brakes hold it);
//! - a vehicle facility gets the last valid measured vehicle pose as its set-point, with zero
//!   twist; a wrench-controlled vehicle (M2) gets the gravity wrench of the
//!   vehicle-manipulator minus a damping wrench on the measured twist.
//!
//! [`Supervisor::clear_fault`] (or [`Hls::reset`]) clears the fault only when the condition
//! has gone: it re-checks the current measurement and returns
//! [`Error::SafetyFaultPersists`] naming the condition otherwise.
//!
//! Nothing allocates after construction, and no input makes the supervisor panic.

mod fault;

pub use fault::{Fault, Quantity};

use nalgebra::DVector;

use crate::algorithms::jacobian::transpose_mul_from_poses;
use crate::algorithms::{forward_kinematics, generalized_gravity};
use crate::data::Data;
use crate::error::{Error, Result};
use crate::hls::{FacilityCommand, Hls, Measurement, Method, ObswCommand, OrbitalState};
use crate::model::{FrameId, Model};
use crate::spatial::{exp_se3, log_so3, Force, Motion, Se3};

/// Joint damping of the safe hold when none is given (N m s/rad).
pub const DEFAULT_DAMPING: f64 = 5.0;

/// The limits and the safe command of a [`Supervisor`].
#[derive(Clone, Debug, PartialEq)]
pub struct SafetyConfig {
    /// Inward margin on the URDF joint position limits (rad or m): the allowed band is
    /// `[lower + margin, upper − margin]` (a negative margin widens it).
    pub position_margin: f64,
    /// Fraction of the URDF velocity limit allowed for the measured `|q̇|`.
    pub velocity_scale: f64,
    /// Fraction of the URDF effort limit allowed for the commanded `|τ|` (the safe hold is
    /// clamped to it too).
    pub torque_scale: f64,
    /// Largest `|τ_k − τ_{k−1}| / dt` of any joint (N m/s).
    pub torque_rate_limit: f64,
    /// Lower corner of the vehicle workspace box in the lab frame (m).
    pub workspace_min: [f64; 3],
    /// Upper corner of the vehicle workspace box in the lab frame (m).
    pub workspace_max: [f64; 3],
    /// Largest linear speed of the vehicle, measured or commanded (m/s).
    pub vehicle_speed_limit: f64,
    /// Largest angular speed of the vehicle, measured or commanded (rad/s).
    pub vehicle_angular_speed_limit: f64,
    /// Largest speed of the vehicle pose set-point between two periods, `|Δp| / dt` (m/s).
    pub vehicle_setpoint_rate_limit: f64,
    /// Largest angular speed of the vehicle pose set-point between two periods, the angle of
    /// the rotation `R_{k−1}ᵀ R_k` over `dt` (rad/s).
    pub vehicle_setpoint_angular_rate_limit: f64,
    /// Largest momentum-map jump per period beyond the applied wrench (6-vector norm).
    pub momentum_jump_tol: f64,
    /// Watchdog: the longest control period, `dt` or the time between two timestamps (s).
    pub max_period: f64,
    /// Joint damping `D` of the safe hold (N m s/rad), one per joint; empty: every joint
    /// [`DEFAULT_DAMPING`].
    pub damping: Vec<f64>,
    /// Damping of the safe hold of a wrench-controlled vehicle, linear (N s/m) and angular
    /// (N m s/rad).
    pub vehicle_damping: [f64; 2],
}

impl Default for SafetyConfig {
    fn default() -> Self {
        Self {
            position_margin: 0.0,
            velocity_scale: 1.0,
            torque_scale: 1.0,
            torque_rate_limit: 1.0e4,
            workspace_min: [f64::NEG_INFINITY; 3],
            workspace_max: [f64::INFINITY; 3],
            vehicle_speed_limit: 1.0,
            vehicle_angular_speed_limit: 1.0,
            vehicle_setpoint_rate_limit: 2.0,
            vehicle_setpoint_angular_rate_limit: 2.0,
            momentum_jump_tol: 1.0,
            max_period: 0.01,
            damping: Vec::new(),
            vehicle_damping: [200.0, 50.0],
        }
    }
}

fn positive(what: &'static str, value: f64) -> Result<()> {
    if value > 0.0 && !value.is_nan() {
        Ok(())
    } else {
        Err(Error::OutOfRange {
            what,
            value,
            reason: "must be positive (infinity disables the check)",
        })
    }
}

impl SafetyConfig {
    /// Checks every parameter.
    pub fn check(&self, nq: usize) -> Result<()> {
        if self.position_margin.is_nan() || self.position_margin == f64::INFINITY {
            return Err(Error::OutOfRange {
                what: "position_margin",
                value: self.position_margin,
                reason: "must be a number below infinity",
            });
        }
        positive("velocity_scale", self.velocity_scale)?;
        positive("torque_scale", self.torque_scale)?;
        positive("torque_rate_limit", self.torque_rate_limit)?;
        positive("vehicle_speed_limit", self.vehicle_speed_limit)?;
        positive(
            "vehicle_angular_speed_limit",
            self.vehicle_angular_speed_limit,
        )?;
        positive(
            "vehicle_setpoint_rate_limit",
            self.vehicle_setpoint_rate_limit,
        )?;
        positive(
            "vehicle_setpoint_angular_rate_limit",
            self.vehicle_setpoint_angular_rate_limit,
        )?;
        positive("momentum_jump_tol", self.momentum_jump_tol)?;
        positive("max_period", self.max_period)?;
        for i in 0..3 {
            if self.workspace_min[i].is_nan()
                || self.workspace_max[i].is_nan()
                || self.workspace_min[i] > self.workspace_max[i]
            {
                return Err(Error::OutOfRange {
                    what: "workspace_min",
                    value: self.workspace_min[i],
                    reason: "each workspace_min must be at most workspace_max",
                });
            }
        }
        if !(self.damping.is_empty() || self.damping.len() == nq) {
            return Err(Error::Dimension {
                what: "damping",
                expected: nq,
                got: self.damping.len(),
            });
        }
        for &d in self.damping.iter().chain(&self.vehicle_damping) {
            if !(d.is_finite() && d >= 0.0) {
                return Err(Error::OutOfRange {
                    what: "damping",
                    value: d,
                    reason: "must be finite and non-negative",
                });
            }
        }
        Ok(())
    }
}

/// What one supervised period gave.
#[derive(Clone, Copy, Debug)]
pub struct Step<'a> {
    /// The command to send: the HLS's, or the safe command while a fault is latched.
    pub command: &'a FacilityCommand,
    /// The latched fault, if any.
    pub fault: Option<&'a Fault>,
    /// True when the fault was detected in this period.
    pub new_fault: bool,
}

/// The limits, per joint, and the state of the rate checks.
#[derive(Clone, Debug)]
struct Checker {
    config: SafetyConfig,
    lower: DVector<f64>,
    upper: DVector<f64>,
    velocity: DVector<f64>,
    effort: DVector<f64>,
    vehicle: bool,
    setpoints: bool,
    prev_tau: DVector<f64>,
    has_prev_tau: bool,
    prev_setpoint: Option<Se3>,
    last_t: Option<f64>,
}

fn non_finite(quantity: Quantity, index: usize, value: f64) -> Fault {
    Fault::NonFinite {
        quantity,
        index,
        value,
    }
}

fn limit(quantity: Quantity, index: usize, value: f64, limit: f64) -> Fault {
    Fault::Limit {
        quantity,
        index,
        value,
        limit,
    }
}

fn check_finite(quantity: Quantity, x: &[f64]) -> std::result::Result<(), Fault> {
    match x.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(non_finite(quantity, i, x[i])),
    }
}

fn check_len(quantity: Quantity, x: &[f64], n: usize) -> std::result::Result<(), Fault> {
    if x.len() == n {
        Ok(())
    } else {
        Err(Fault::Dimension {
            quantity,
            expected: n,
            got: x.len(),
        })
    }
}

fn pose_components(g: &Se3) -> [f64; 12] {
    let mut c = [0.0; 12];
    c[..9].copy_from_slice(g.rot.as_slice());
    c[9..].copy_from_slice(g.trans.as_slice());
    c
}

fn force_components(f: &Force) -> [f64; 6] {
    let mut c = [0.0; 6];
    f.write_to(&mut c);
    c
}

fn motion_components(m: &Motion) -> [f64; 6] {
    let mut c = [0.0; 6];
    m.write_to(&mut c);
    c
}

type Check = std::result::Result<(), Fault>;

impl Checker {
    fn n(&self) -> usize {
        self.lower.len()
    }

    fn timing(&self, t: Option<f64>, dt: f64) -> Check {
        let max = self.config.max_period;
        if !dt.is_finite() {
            return Err(non_finite(Quantity::Period, 0, dt));
        }
        if dt <= 0.0 {
            return Err(limit(Quantity::Period, 0, dt, 0.0));
        }
        if dt > max {
            return Err(limit(Quantity::Period, 0, dt, max));
        }
        let Some(t) = t else { return Ok(()) };
        if !t.is_finite() {
            return Err(non_finite(Quantity::Timestamp, 0, t));
        }
        if let Some(previous) = self.last_t {
            if t < previous {
                return Err(Fault::OutOfOrder { t, previous });
            }
            if t == previous {
                return Err(Fault::Stale { t, previous });
            }
            if t - previous > max {
                return Err(limit(Quantity::Period, 0, t - previous, max));
            }
        }
        Ok(())
    }

    fn workspace(&self, quantity: Quantity, p: &[f64]) -> Check {
        let c = &self.config;
        for i in 0..3 {
            if p[i] < c.workspace_min[i] {
                return Err(limit(quantity, i, p[i], c.workspace_min[i]));
            }
            if p[i] > c.workspace_max[i] {
                return Err(limit(quantity, i, p[i], c.workspace_max[i]));
            }
        }
        Ok(())
    }

    fn speeds(&self, lin: Quantity, ang: Quantity, m: &Motion) -> Check {
        let c = &self.config;
        let (v, w) = (m.lin.norm(), m.ang.norm());
        if v > c.vehicle_speed_limit {
            return Err(limit(lin, 0, v, c.vehicle_speed_limit));
        }
        if w > c.vehicle_angular_speed_limit {
            return Err(limit(ang, 0, w, c.vehicle_angular_speed_limit));
        }
        Ok(())
    }

    /// The measured joints and vehicle.
    fn measurement(&self, m: &Measurement) -> Check {
        let n = self.n();
        check_len(Quantity::JointPosition, m.q, n)?;
        check_len(Quantity::JointVelocity, m.qd, n)?;
        check_finite(Quantity::JointPosition, m.q)?;
        check_finite(Quantity::JointVelocity, m.qd)?;
        check_finite(Quantity::MeasuredWrench, &force_components(&m.f_e))?;
        if let Some(v) = &m.vehicle {
            check_finite(Quantity::VehiclePose, &pose_components(&v.pose))?;
            check_finite(Quantity::VehicleTwist, &motion_components(&v.twist))?;
        }
        self.joints(m.q, m.qd)?;
        if self.vehicle {
            let Some(v) = &m.vehicle else {
                return Err(Fault::Dimension {
                    quantity: Quantity::VehiclePose,
                    expected: 1,
                    got: 0,
                });
            };
            self.workspace(Quantity::VehiclePosition, v.pose.trans.as_slice())?;
            self.speeds(
                Quantity::VehicleSpeed,
                Quantity::VehicleAngularSpeed,
                &v.twist,
            )?;
        }
        Ok(())
    }

    /// Joint positions and velocities against their limits (lengths checked).
    fn joints(&self, q: &[f64], qd: &[f64]) -> Check {
        let margin = self.config.position_margin;
        for i in 0..self.n() {
            let (lo, hi) = (self.lower[i] + margin, self.upper[i] - margin);
            if q[i] < lo {
                return Err(limit(Quantity::JointPosition, i, q[i], lo));
            }
            if q[i] > hi {
                return Err(limit(Quantity::JointPosition, i, q[i], hi));
            }
        }
        for i in 0..self.n() {
            if qd[i].abs() > self.velocity[i] {
                return Err(limit(
                    Quantity::JointVelocity,
                    i,
                    qd[i],
                    self.velocity[i].copysign(qd[i]),
                ));
            }
        }
        Ok(())
    }

    /// The OBSW command.
    fn command(&self, c: &ObswCommand) -> Check {
        check_len(Quantity::ObswTorque, c.tau_hat, self.n())?;
        check_finite(Quantity::ObswTorque, c.tau_hat)?;
        check_finite(Quantity::ObswWrench, &force_components(&c.f_b_hat))
    }

    /// The facility command of the wrapped HLS.
    fn output(&self, cmd: &FacilityCommand, dt: f64) -> Check {
        let n = self.n();
        let tau = cmd.tau.as_slice();
        check_len(Quantity::Torque, tau, n)?;
        check_finite(Quantity::Torque, tau)?;
        check_finite(
            Quantity::VehicleWrench,
            &force_components(&cmd.vehicle_wrench),
        )?;
        check_finite(
            Quantity::VehicleSetpointPosition,
            &pose_components(&cmd.vehicle_pose),
        )?;
        check_finite(
            Quantity::VehicleSetpointSpeed,
            &motion_components(&cmd.vehicle_twist),
        )?;
        for i in 0..n {
            if tau[i].abs() > self.effort[i] {
                return Err(limit(
                    Quantity::Torque,
                    i,
                    tau[i],
                    self.effort[i].copysign(tau[i]),
                ));
            }
        }
        if self.has_prev_tau {
            let max = self.config.torque_rate_limit;
            for i in 0..n {
                let rate = (tau[i] - self.prev_tau[i]) / dt;
                if rate.abs() > max {
                    return Err(limit(Quantity::TorqueRate, i, rate, max.copysign(rate)));
                }
            }
        }
        if self.setpoints {
            let p = cmd.vehicle_pose.trans;
            self.workspace(Quantity::VehicleSetpointPosition, p.as_slice())?;
            self.speeds(
                Quantity::VehicleSetpointSpeed,
                Quantity::VehicleSetpointAngularSpeed,
                &cmd.vehicle_twist,
            )?;
            if let Some(prev) = &self.prev_setpoint {
                let rate = (p - prev.trans).norm() / dt;
                let max = self.config.vehicle_setpoint_rate_limit;
                if rate > max {
                    return Err(limit(Quantity::VehicleSetpointRate, 0, rate, max));
                }
                let turn = log_so3(&(prev.rot.transpose() * cmd.vehicle_pose.rot)).norm();
                let rate = turn / dt;
                let max = self.config.vehicle_setpoint_angular_rate_limit;
                if rate > max {
                    return Err(limit(Quantity::VehicleSetpointAngularRate, 0, rate, max));
                }
            }
        }
        Ok(())
    }
}

/// A safety supervisor around an HLS modality (see the module documentation).
#[derive(Clone, Debug)]
pub struct Supervisor<H: Hls> {
    inner: H,
    chk: Checker,
    facility: Model,
    facility_data: Data,
    orbital: Model,
    orbital_data: Data,
    ee: FrameId,
    damping: DVector<f64>,
    out: FacilityCommand,
    fault: Option<Fault>,
    hold_pose: Option<Se3>,
    prediction: Option<Force>,
    scratch: DVector<f64>,
    faults: u64,
    /// A fault latched by `observe` in this period, not yet reported by a step.
    fresh: bool,
}

impl<H: Hls> Supervisor<H> {
    /// Wraps `hls`, whose facility is `facility` (the fixed-base arm, or the floating
    /// vehicle-manipulator) and whose orbital robot is `orbital`, with the F/T wrench at
    /// `ee_frame` (a frame of the orbital model). Limits come from `facility`'s URDF limits
    /// and `config`.
    pub fn new(
        hls: H,
        orbital: &Model,
        facility: &Model,
        ee_frame: &str,
        config: SafetyConfig,
    ) -> Result<Self> {
        let n = hls.nq();
        if facility.nq() != n || orbital.nq() != n {
            return Err(Error::ModelMismatch(
                "the supervised HLS, its facility and its orbital robot have different joint counts",
            ));
        }
        if !orbital.is_floating() {
            return Err(Error::NeedsFloatingBase(
                "the supervisor's orbital robot model",
            ));
        }
        config.check(n)?;
        let limits = facility.limits();
        let lower = DVector::from_iterator(n, limits.iter().map(|l| l.lower));
        let upper = DVector::from_iterator(n, limits.iter().map(|l| l.upper));
        let velocity =
            DVector::from_iterator(n, limits.iter().map(|l| l.velocity * config.velocity_scale));
        let effort =
            DVector::from_iterator(n, limits.iter().map(|l| l.effort * config.torque_scale));
        let damping = if config.damping.is_empty() {
            DVector::from_element(n, DEFAULT_DAMPING)
        } else {
            DVector::from_column_slice(&config.damping)
        };
        let vehicle = facility.is_floating();
        let setpoints = vehicle && hls.method() != Method::M2;
        Ok(Self {
            chk: Checker {
                config,
                lower,
                upper,
                velocity,
                effort,
                vehicle,
                setpoints,
                prev_tau: DVector::zeros(n),
                has_prev_tau: false,
                prev_setpoint: None,
                last_t: None,
            },
            ee: orbital.frame_id(ee_frame)?,
            facility_data: Data::new(facility),
            facility: facility.clone(),
            orbital_data: Data::new(orbital),
            orbital: orbital.clone(),
            damping,
            out: FacilityCommand {
                tau: DVector::zeros(n),
                vehicle_wrench: Force::zero(),
                vehicle_pose: Se3::identity(),
                vehicle_twist: Motion::zero(),
            },
            fault: None,
            hold_pose: None,
            prediction: None,
            scratch: DVector::zeros(n),
            faults: 0,
            fresh: false,
            inner: hls,
        })
    }

    /// The wrapped HLS.
    pub fn inner(&self) -> &H {
        &self.inner
    }

    /// The configuration.
    pub fn config(&self) -> &SafetyConfig {
        &self.chk.config
    }

    /// The latched fault, if any.
    pub fn fault(&self) -> Option<&Fault> {
        self.fault.as_ref()
    }

    /// Number of faults latched since construction.
    pub fn fault_count(&self) -> u64 {
        self.faults
    }

    /// The joint damping `D` of the safe hold.
    pub fn damping(&self) -> &[f64] {
        self.damping.as_slice()
    }

    /// The last command returned (the HLS's or the safe one).
    pub fn command(&self) -> &FacilityCommand {
        &self.out
    }

    /// One supervised period with the measurement's timestamp `t` (s): a timestamp that does
    /// not advance (stale) or goes back (out of order), or that is more than
    /// [`SafetyConfig::max_period`] after the previous one, is a fault. Never fails: the
    /// returned command is the HLS's, or the safe command with the fault.
    pub fn step_at(&mut self, t: f64, m: &Measurement, c: &ObswCommand, dt: f64) -> Step<'_> {
        self.supervise(Some(t), m, c, dt)
    }

    fn supervise(&mut self, t: Option<f64>, m: &Measurement, c: &ObswCommand, dt: f64) -> Step<'_> {
        let was_latched = self.fault.is_some();
        if !was_latched {
            if let Err(f) = self.nominal(t, m, c, dt) {
                self.fault = Some(f);
                self.faults += 1;
            }
        }
        if self.fault.is_some() {
            self.safe_command(m);
            self.chk.prev_tau.copy_from(&self.out.tau);
            self.chk.has_prev_tau = true;
        }
        Step {
            command: &self.out,
            fault: self.fault.as_ref(),
            new_fault: (!was_latched && self.fault.is_some()) || std::mem::take(&mut self.fresh),
        }
    }

    /// Checks, steps the wrapped HLS, checks its command; on success `out` holds it.
    fn nominal(&mut self, t: Option<f64>, m: &Measurement, c: &ObswCommand, dt: f64) -> Check {
        self.chk.timing(t, dt)?;
        self.chk.measurement(m)?;
        self.chk.command(c)?;
        match self.inner.step(m, c, dt) {
            Err(e) => return Err(Fault::Hls(e)),
            Ok(cmd) => {
                self.chk.output(cmd, dt)?;
                self.out.tau.copy_from(&cmd.tau);
                self.out.vehicle_wrench = cmd.vehicle_wrench;
                self.out.vehicle_pose = cmd.vehicle_pose;
                self.out.vehicle_twist = cmd.vehicle_twist;
            }
        }
        self.momentum(m, c, dt)?;
        self.chk.prev_tau.copy_from(&self.out.tau);
        self.chk.has_prev_tau = true;
        if self.chk.setpoints {
            self.chk.prev_setpoint = Some(self.out.vehicle_pose);
        }
        if let Some(v) = &m.vehicle {
            self.hold_pose = Some(v.pose);
        }
        if t.is_some() {
            self.chk.last_t = t;
        }
        Ok(())
    }

    /// The momentum-map jump check, then the prediction for the next period.
    fn momentum(&mut self, m: &Measurement, c: &ObswCommand, dt: f64) -> Check {
        let s = self.inner.state();
        let jm = s.momentum_map;
        if let Some(pred) = self.prediction {
            let jump = (jm.to_vec6() - pred.to_vec6()).norm();
            let tol = self.chk.config.momentum_jump_tol;
            if jump > tol || jump.is_nan() {
                return Err(limit(Quantity::MomentumJump, 0, jump, tol));
            }
        }
        let (g_b, v_b) = (s.g_b, s.v_b);
        if forward_kinematics(&self.orbital, &mut self.orbital_data, m.q).is_err() {
            self.prediction = None;
            return Ok(());
        }
        let jt_fe_b = transpose_mul_from_poses(
            &self.orbital,
            &self.orbital_data,
            self.ee,
            &m.f_e,
            self.scratch.as_mut_slice(),
        );
        let w_b = c.f_b_hat + jt_fe_b;
        let g_mid = g_b.compose(&exp_se3(&(v_b * (0.5 * dt))));
        self.prediction = Some(jm + g_mid.act_force(&w_b) * dt);
        Ok(())
    }

    /// The safe command for the measurement `m` into `out`.
    fn safe_command(&mut self, m: &Measurement) {
        let n = self.chk.n();
        let out = &mut self.out;
        out.tau.fill(0.0);
        out.vehicle_wrench = Force::zero();
        out.vehicle_twist = Motion::zero();
        out.vehicle_pose = self.hold_pose.unwrap_or_else(Se3::identity);
        let q_ok = m.q.len() == n && m.q.iter().all(|q| q.is_finite());
        if !q_ok {
            return;
        }
        let measured_pose = m
            .vehicle
            .map(|v| v.pose)
            .filter(|p| p.is_finite())
            .or(self.hold_pose)
            .unwrap_or_else(Se3::identity);
        let base = if self.chk.vehicle {
            measured_pose
        } else {
            Se3::identity()
        };
        if generalized_gravity(&self.facility, &mut self.facility_data, &base, m.q).is_err() {
            return;
        }
        let g = self.facility_data.g.as_slice();
        let off = self.facility.base_dofs();
        let qd_ok = m.qd.len() == n;
        for i in 0..n {
            let qd = if qd_ok && m.qd[i].is_finite() {
                m.qd[i]
            } else {
                0.0
            };
            let tau = g[off + i] - self.damping[i] * qd;
            let e = self.chk.effort[i];
            out.tau[i] = if tau.is_finite() {
                tau.clamp(-e, e)
            } else {
                0.0
            };
        }
        if self.chk.vehicle && !self.chk.setpoints {
            let mut w = Force::from_slice(&g[..6]);
            if let Some(v) = m.vehicle.filter(|v| v.twist.is_finite()) {
                let [dl, da] = self.chk.config.vehicle_damping;
                w -= Force::new(v.twist.lin * dl, v.twist.ang * da);
            }
            if w.is_finite() {
                out.vehicle_wrench = w;
            }
        }
    }

    /// Clears the latched fault if its condition has gone: the measurement `m` must pass
    /// every input check. Timing faults clear with it (the timestamp checks restart at the
    /// next period); use [`Supervisor::clear_fault_at`] to re-check the timestamp too. Output
    /// faults (torques, rates, set-points, momentum jump) are checked again from the next
    /// period on. Otherwise returns [`Error::SafetyFaultPersists`] naming the condition.
    pub fn clear_fault(&mut self, m: &Measurement) -> Result<()> {
        self.clear(None, m)
    }

    /// As [`Supervisor::clear_fault`], also requiring that the timestamp `t` advances past
    /// the last valid one.
    pub fn clear_fault_at(&mut self, t: f64, m: &Measurement) -> Result<()> {
        self.clear(Some(t), m)
    }

    fn clear(&mut self, t: Option<f64>, m: &Measurement) -> Result<()> {
        if self.fault.is_none() {
            return Ok(());
        }
        self.chk.measurement(m).map_err(|f| f.persists())?;
        if let (Some(t), Some(previous)) = (t, self.chk.last_t) {
            if !t.is_finite() {
                return Err(non_finite(Quantity::Timestamp, 0, t).persists());
            }
            if t < previous {
                return Err(Fault::OutOfOrder { t, previous }.persists());
            }
            if t == previous {
                return Err(Fault::Stale { t, previous }.persists());
            }
        }
        self.fault = None;
        self.fresh = false;
        self.chk.last_t = None;
        self.chk.prev_setpoint = self.hold_pose.filter(|_| self.chk.setpoints);
        self.prediction = None;
        Ok(())
    }
}

impl<H: Hls> Hls for Supervisor<H> {
    fn method(&self) -> Method {
        self.inner.method()
    }

    fn nq(&self) -> usize {
        self.inner.nq()
    }

    /// Resets the wrapped HLS and clears the fault, if the initial state passes the joint
    /// checks (and, for a vehicle facility, `g_b` lies in the workspace); otherwise returns
    /// [`Error::SafetyFaultPersists`].
    fn reset(&mut self, q: &[f64], qd: &[f64], g_b: &Se3, v_b: &Motion) -> Result<()> {
        let n = self.chk.n();
        let check = || -> Check {
            check_len(Quantity::JointPosition, q, n)?;
            check_len(Quantity::JointVelocity, qd, n)?;
            check_finite(Quantity::JointPosition, q)?;
            check_finite(Quantity::JointVelocity, qd)?;
            check_finite(Quantity::VehiclePose, &pose_components(g_b))?;
            check_finite(Quantity::VehicleTwist, &motion_components(v_b))?;
            self.chk.joints(q, qd)?;
            if self.chk.vehicle {
                self.chk
                    .workspace(Quantity::VehiclePosition, g_b.trans.as_slice())?;
            }
            Ok(())
        };
        check().map_err(|f| f.persists())?;
        self.inner.reset(q, qd, g_b, v_b)?;
        self.fault = None;
        self.fresh = false;
        self.chk.last_t = None;
        self.chk.has_prev_tau = false;
        self.chk.prev_setpoint = None;
        self.prediction = None;
        self.hold_pose = if self.chk.vehicle { Some(*g_b) } else { None };
        Ok(())
    }

    /// The wrapped HLS's observation after the input checks; a failed check latches the
    /// fault, and while a fault is latched this returns [`Error::SafetyLatched`].
    fn observe(&mut self, m: &Measurement) -> Result<&OrbitalState> {
        if let Some(f) = &self.fault {
            return Err(Error::SafetyLatched(f.quantity().description()));
        }
        if let Err(f) = self.chk.measurement(m) {
            let q = f.quantity().description();
            self.fault = Some(f);
            self.faults += 1;
            self.fresh = true;
            self.safe_command(m);
            return Err(Error::SafetyLatched(q));
        }
        if let Err(e) = self.inner.observe(m) {
            self.fault = Some(Fault::Hls(e.clone()));
            self.faults += 1;
            self.fresh = true;
            self.safe_command(m);
            return Err(e);
        }
        Ok(self.inner.state())
    }

    /// A supervised period without a timestamp (only `dt` is watched): always `Ok`, with the
    /// safe command while a fault is latched (see [`Supervisor::fault`]).
    fn step(&mut self, m: &Measurement, c: &ObswCommand, dt: f64) -> Result<&FacilityCommand> {
        Ok(self.supervise(None, m, c, dt).command)
    }

    fn state(&self) -> &OrbitalState {
        self.inner.state()
    }
}
