//! The LWR-4 on a position-controlled (admittance) vehicle, e.g. a KUKA KR 120 under RSI.
//!
//! The vehicle samples the HLS's pose and twist set-points at its interface rate, applies them
//! `delay_cycles` interface periods later (holding each sample's pose extrapolated along its
//! twist), and tracks them with a cascaded servo: a position loop `V_des = V_ff + k_p e` with
//! `e = log(g⁻¹ g_ref)` and the speed limits applied to `V_des`, and a velocity loop
//! `V̇ = k_v (V_des − V)`. Unsaturated, that is the second-order lag
//! `V̇ = ω² e + 2ζω (V_ff − V)` with `k_p = ω / 2ζ`, `k_v = 2ζω`. Set-points outside the
//! workspace box are clamped into it. The vehicle is stiff: the arm's reaction does not move
//! it.
//!
//! The arm feels the imposed base motion: with the floating vehicle-manipulator model,
//! `M_q q̈ = τ − τ_f + J_qᵀ F_e − (M_bqᵀ V̇_b + c_q + g_q)`, the bracket being the joint rows of
//! the inverse dynamics at `(V̇_b, q̈ = 0)`.

use nalgebra::DMatrix;
use orbhls_core::algorithms::{crba, rnea};
use orbhls_core::linalg::{cholesky_in_place, cholesky_solve_in_place};
use orbhls_core::spatial::{exp_se3, log_se3, Vec3};
use orbhls_core::{Force, Motion, Se3};

use crate::contact::{ContactStatus, Environment};
use crate::error::{Result, SimError};
use crate::integrator::{Integrator, IntegratorStats, LieField, Scheme};
use crate::plant::fixed::check_finite;
use crate::plant::{Actuation, Arm, BaseState, Plant, PlantStats};

/// The vehicle's interface and servo.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ServoParams {
    /// Servo bandwidth `ω / 2π` (Hz).
    pub bandwidth_hz: f64,
    /// Servo damping ratio `ζ`.
    pub damping: f64,
    /// Interface period (s), e.g. 4 ms for RSI at 250 Hz.
    pub interface_period: f64,
    /// Delay of the set-points in interface periods.
    pub delay_cycles: usize,
    /// Lower corner of the workspace box of `{B}` (lab, m).
    pub workspace_min: Vec3,
    /// Upper corner of the workspace box (lab, m).
    pub workspace_max: Vec3,
    /// Linear speed limit (m/s).
    pub max_linear_speed: f64,
    /// Angular speed limit (rad/s).
    pub max_angular_speed: f64,
}

/// One set-point sample of the interface.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Sample {
    /// Time at which the vehicle starts to apply it.
    t0: f64,
    pose: Se3,
    twist: Motion,
}

/// The admittance vehicle: pose `g` of `{B}` in the lab, `z = [V_b; q; q̇]`.
#[derive(Clone, Debug)]
pub struct AdmittanceVehicle {
    arm: Arm,
    servo: ServoParams,
    g: Se3,
    z: Vec<f64>,
    scratch: Scratch,
    integrator: Integrator,
    iface: Interface,
    stats: PlantStats,
    work: f64,
}

/// The interface's set-point samples, oldest first.
#[derive(Clone, Debug)]
struct Interface {
    queue: Vec<Sample>,
    next_sample: f64,
}

/// Per-stage buffers.
#[derive(Clone, Debug)]
struct Scratch {
    v: Vec<f64>,
    a: Vec<f64>,
    gen: Vec<f64>,
    m_q: DMatrix<f64>,
    limited: bool,
}

impl AdmittanceVehicle {
    /// The true `arm` (a floating model rooted at the flange `{B}`) on a vehicle at rest at
    /// `pose`, joints at `(q0, qd0)`, integrated by `scheme`.
    pub fn new(
        arm: Arm,
        servo: ServoParams,
        pose: Se3,
        q0: &[f64],
        qd0: &[f64],
        scheme: Scheme,
    ) -> Self {
        let n = arm.model.nq();
        let mut z = vec![0.0; 6];
        z.extend_from_slice(q0);
        z.extend_from_slice(qd0);
        let hold = Sample {
            t0: f64::NEG_INFINITY,
            pose,
            twist: Motion::zero(),
        };
        Self {
            scratch: Scratch {
                v: vec![0.0; n + 6],
                a: vec![0.0; n + 6],
                gen: vec![0.0; n + 6],
                m_q: DMatrix::zeros(n, n),
                limited: false,
            },
            integrator: Integrator::new(scheme, 6 + 2 * n),
            iface: Interface {
                queue: vec![hold; servo.delay_cycles + 1],
                next_sample: 0.0,
            },
            arm,
            servo,
            g: pose,
            z,
            stats: PlantStats::default(),
            work: 0.0,
        }
    }
}

impl Interface {
    /// Samples the set-point when an interface period starts at `t`; true when clamped.
    fn sample(&mut self, p: &ServoParams, cmd: &Actuation, t: f64) -> bool {
        if t + 1e-9 < self.next_sample {
            return false;
        }
        let clamped = cmd
            .vehicle_pose
            .trans
            .zip_map(&p.workspace_min, f64::max)
            .zip_map(&p.workspace_max, f64::min);
        let limited = clamped != cmd.vehicle_pose.trans;
        let delay = p.delay_cycles as f64 * p.interface_period;
        self.queue.rotate_left(1);
        *self.queue.last_mut().expect("the queue is never empty") = Sample {
            t0: self.next_sample + delay,
            pose: Se3::new(cmd.vehicle_pose.rot, clamped),
            twist: cmd.vehicle_twist,
        };
        self.next_sample += p.interface_period;
        limited
    }

    /// The sample that the vehicle applies at `t` (the oldest one already due).
    fn current(&self, t: f64) -> Sample {
        *self
            .queue
            .iter()
            .rev()
            .find(|s| s.t0 <= t + 1e-9)
            .unwrap_or(&self.queue[0])
    }
}

/// The vehicle-manipulator's vector field for one period.
struct Field<'a> {
    arm: &'a mut Arm,
    env: &'a Environment,
    servo: &'a ServoParams,
    iface: &'a mut Interface,
    cmd: &'a Actuation,
    reference: Sample,
    s: &'a mut Scratch,
    power: f64,
}

impl Field<'_> {
    /// The servo's base acceleration at `(t, g, V)`.
    fn servo_acceleration(&mut self, t: f64, g: &Se3, v: &Motion) -> Motion {
        let r = &self.reference;
        let dt = if r.t0.is_finite() { t - r.t0 } else { 0.0 };
        let g_rel = g.inv_compose(&r.pose.compose(&exp_se3(&(r.twist * dt))));
        let e = log_se3(&g_rel);
        let p = self.servo;
        let w = 2.0 * std::f64::consts::PI * p.bandwidth_hz;
        let (kp, kv) = (w / (2.0 * p.damping), 2.0 * p.damping * w);
        let mut v_des = g_rel.act_motion(&r.twist) + e * kp;
        self.s.limited |= clamp_norm(&mut v_des.lin, p.max_linear_speed);
        self.s.limited |= clamp_norm(&mut v_des.ang, p.max_angular_speed);
        (v_des - *v) * kv
    }
}

/// Scales `x` down to norm `max`; true when it did.
fn clamp_norm(x: &mut Vec3, max: f64) -> bool {
    let n = x.norm();
    if n > max {
        *x *= max / n;
        true
    } else {
        false
    }
}

impl LieField for Field<'_> {
    fn eval(&mut self, t: f64, g: &Se3, z: &[f64], dz: &mut [f64]) -> Result<Motion> {
        let n = self.s.m_q.nrows();
        let v_b = Motion::from_slice(&z[..6]);
        let (q, qd) = (&z[6..6 + n], &z[6 + n..]);
        let vdot = self.servo_acceleration(t, g, &v_b);
        let core = |e| SimError::core(t, e);
        let s = &mut *self.s;
        s.v[..6].copy_from_slice(&z[..6]);
        s.v[6..].copy_from_slice(qd);
        vdot.write_to(&mut s.a[..6]);
        let arm = &mut *self.arm;
        rnea(&arm.model, &mut arm.data, g, q, &s.v, &s.a).map_err(core)?;
        let (g_e, v_e) = arm.tool_motion().map_err(core)?;
        let (w, status) = self.env.wrench(t, &g.compose(&g_e), &v_e);
        self.power = status.power;
        s.gen.fill(0.0);
        for i in 0..n {
            s.gen[6 + i] = -arm.data.tau[6 + i];
        }
        arm.add_joint_torques(qd, &mut s.gen, 6);
        arm.add_tool_wrench(q, &w, &mut s.gen).map_err(core)?;
        crba(&arm.model, &mut arm.data, q).map_err(core)?;
        s.m_q.copy_from(&arm.data.m.view((6, 6), (n, n)));
        cholesky_in_place(&mut s.m_q, "arm inertia M_q").map_err(core)?;
        cholesky_solve_in_place(&s.m_q, &mut s.gen[6..]);
        vdot.write_to(&mut dz[..6]);
        dz[6..6 + n].copy_from_slice(qd);
        dz[6 + n..].copy_from_slice(&s.gen[6..]);
        Ok(v_b)
    }
    fn integrand(&self) -> f64 {
        self.power
    }
    /// Samples the set-point (at the start of an interface period) and holds the one due at
    /// `t` over the step.
    fn begin_step(&mut self, t: f64) -> bool {
        self.s.limited |= self.iface.sample(self.servo, self.cmd, t);
        let r = self.iface.current(t);
        let changed = r != self.reference;
        self.reference = r;
        changed
    }
}

impl Plant for AdmittanceVehicle {
    fn nq(&self) -> usize {
        self.scratch.m_q.nrows()
    }
    fn q(&self) -> &[f64] {
        &self.z[6..6 + self.nq()]
    }
    fn qd(&self) -> &[f64] {
        &self.z[6 + self.nq()..]
    }
    fn base(&self) -> Option<BaseState> {
        Some(BaseState {
            pose: self.g,
            twist: Motion::from_slice(&self.z[..6]),
        })
    }
    fn tool_pose(&mut self) -> orbhls_core::Result<Se3> {
        let n = self.nq();
        orbhls_core::algorithms::forward_kinematics(
            &self.arm.model,
            &mut self.arm.data,
            &self.z[6..6 + n],
        )?;
        Ok(self.g.compose(&orbhls_core::algorithms::frame_pose(
            &self.arm.model,
            &self.arm.data,
            self.arm.tool,
        )?))
    }
    fn external_wrench(&mut self, env: &Environment, t: f64) -> (Force, ContactStatus) {
        let n = self.nq();
        self.scratch.v[..6].copy_from_slice(&self.z[..6]);
        self.scratch.v[6..].copy_from_slice(&self.z[6 + n..]);
        self.arm
            .environment_wrench(env, t, &self.g, &self.z[6..6 + n], &self.scratch.v)
            .unwrap_or_default()
    }
    fn advance(&mut self, cmd: &Actuation, env: &Environment, t: f64, dt: f64) -> Result<()> {
        if self.arm.saturate(&cmd.tau) {
            self.stats.torque_saturated += 1;
        }
        self.scratch.limited = false;
        let mut field = Field {
            arm: &mut self.arm,
            env,
            servo: &self.servo,
            reference: self.iface.current(t),
            iface: &mut self.iface,
            cmd,
            s: &mut self.scratch,
            power: 0.0,
        };
        self.work += self
            .integrator
            .advance(&mut field, t, dt, &mut self.g, &mut self.z)?;
        if self.scratch.limited {
            self.stats.vehicle_limited += 1;
        }
        check_finite(&self.z, t + dt)
    }
    fn stats(&self) -> PlantStats {
        self.stats
    }
    fn contact_work(&self) -> f64 {
        self.work
    }
    fn integrator_stats(&self) -> IntegratorStats {
        self.integrator.stats()
    }
}

impl AdmittanceVehicle {
    /// The vehicle's servo parameters.
    pub fn servo(&self) -> &ServoParams {
        &self.servo
    }

    /// The true arm.
    pub fn arm(&self) -> &Arm {
        &self.arm
    }
}
