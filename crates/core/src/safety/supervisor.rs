//! The [`Supervisor`]: checks, the wrapped step, the momentum-map prediction, and the latched
//! fault with its safe command.

use nalgebra::DVector;

use crate::error::{Error, Result};
use crate::hls::{
    CheckedMeasurement, CheckedPeriod, CheckedReset, FacilityCommand, Hls, Measurement, Method,
    ObswCommand, OrbitalRobot, OrbitalState, PassivityState, Validator,
};
use crate::integrate::{integrate_momentum_map, SpacecraftState};
use crate::lp::LpData;
use crate::model::Model;
use crate::safety::checks::{Check, Checker};
use crate::safety::hold::SafeHold;
use crate::safety::{Fault, Quantity, SafetyConfig, DEFAULT_DAMPING};
use crate::spatial::{Force, Motion, Se3};
use crate::validate::Violation;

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

/// A safety supervisor around an HLS modality (see the module documentation).
#[derive(Clone, Debug)]
pub struct Supervisor<H: Hls> {
    inner: H,
    chk: Checker,
    hold: SafeHold,
    /// The orbital robot of the momentum-map prediction (its own copy: the prediction does not
    /// trust the wrapped HLS's kinematics).
    orbital: OrbitalRobot,
    out: FacilityCommand,
    fault: Option<Fault>,
    hold_pose: Option<Se3>,
    prediction: Option<Force>,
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
        let damping = if config.damping.is_empty() {
            DVector::from_element(n, DEFAULT_DAMPING)
        } else {
            DVector::from_column_slice(&config.damping)
        };
        let hold = SafeHold::new(facility, damping, config.vehicle_damping);
        let setpoints = hls.method() != Method::M2;
        Ok(Self {
            chk: Checker::new(facility, config, setpoints),
            hold,
            orbital: OrbitalRobot::new(orbital, ee_frame)?,
            out: FacilityCommand::new(n),
            fault: None,
            hold_pose: None,
            prediction: None,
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
        self.hold.damping.as_slice()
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
        if dt > 0.0 && dt.is_finite() {
            self.hold.dt = Some(dt);
        }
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

    /// The safe command for the measurement `m` (the last one received), without latching a
    /// fault: the answer to a watchdog event, a period in which no measurement arrived. The
    /// next checked step resumes the HLS's own commands (its torque-rate check compares them
    /// with the HLS's last command, not with this one).
    pub fn hold(&mut self, m: &Measurement) -> &FacilityCommand {
        self.safe_command(m);
        &self.out
    }

    fn safe_command(&mut self, m: &Measurement) {
        let (effort, setpoints) = (&self.chk.effort, self.chk.setpoints);
        self.hold
            .command(m, self.hold_pose, effort, setpoints, &mut self.out);
    }

    /// Checks, steps the wrapped HLS, checks its command; on success `out` holds it.
    fn nominal(&mut self, t: Option<f64>, m: &Measurement, c: &ObswCommand, dt: f64) -> Check {
        self.chk.timing(t, dt)?;
        self.chk.measurement(m)?;
        self.chk.command(c, dt)?;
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

    /// The momentum-map jump check, then the prediction for the next period: the discrete
    /// update of eq. (5) (`docs/method.md`, § The momentum-consistent integrator) from the
    /// wrapped HLS's `(g_b, 𝒥, V_b)` with the wrench `F̂_b + J_bᵀ F_e` on the spacecraft.
    fn momentum(&mut self, m: &Measurement, c: &ObswCommand, dt: f64) -> Check {
        let s = self.inner.state();
        let jm = s.momentum_map;
        if let Some(pred) = self.prediction {
            let jump = (jm.to_vec6() - pred.to_vec6()).norm();
            let tol = self.chk.config.momentum_jump_tol;
            if jump > tol || jump.is_nan() {
                return Err(Fault::Limit {
                    quantity: Quantity::MomentumJump,
                    index: 0,
                    value: jump,
                    limit: tol,
                });
            }
        }
        let (g_b, v_b) = (s.g_b, s.v_b);
        let Ok(jt_fe_b) = self.orbital.external_wrench_at_base(m.q, &m.f_e) else {
            self.prediction = None;
            return Ok(());
        };
        let mut next = SpacecraftState {
            g_b,
            momentum_map: jm,
        };
        integrate_momentum_map(&mut next, &v_b, &(c.f_b_hat + jt_fe_b), dt);
        self.prediction = Some(next.momentum_map);
        Ok(())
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
                let v = Violation::NonFinite {
                    quantity: Quantity::Timestamp,
                    index: 0,
                    value: t,
                };
                return Err(Fault::from(v).persists());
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

    /// Latches `f` from an observation, with the safe command.
    fn latch_in_observe(&mut self, f: Fault, m: &Measurement) {
        self.fault = Some(f);
        self.faults += 1;
        self.fresh = true;
        self.safe_command(m);
    }
}

impl<H: Hls> Hls for Supervisor<H> {
    fn method(&self) -> Method {
        self.inner.method()
    }

    fn validator(&self) -> &Validator {
        &self.chk.validator
    }

    fn state(&self) -> &OrbitalState {
        self.inner.state()
    }

    fn last_configuration(&self) -> Option<(&[f64], &LpData)> {
        self.inner.last_configuration()
    }

    fn passivity(&self) -> Option<&PassivityState> {
        self.inner.passivity()
    }

    fn reset_checked(&mut self, r: CheckedReset<'_>) -> Result<()> {
        self.reset(r.q, r.qd, r.g_b, r.v_b)
    }

    fn observe_checked(&mut self, m: CheckedMeasurement<'_>) -> Result<&OrbitalState> {
        self.observe(m.get())
    }

    fn step_checked(&mut self, p: CheckedPeriod<'_>) -> Result<&FacilityCommand> {
        let m = p.measurement();
        self.step(m.get(), p.command(), p.dt())
    }

    /// Resets the wrapped HLS and clears the fault, if the initial state passes the joint
    /// checks (and, for a vehicle facility, `g_b` lies in the workspace); otherwise returns
    /// [`Error::SafetyFaultPersists`].
    fn reset(&mut self, q: &[f64], qd: &[f64], g_b: &Se3, v_b: &Motion) -> Result<()> {
        self.chk
            .initial_state(q, qd, g_b, v_b)
            .map_err(|f| f.persists())?;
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
            self.latch_in_observe(f, m);
            return Err(Error::SafetyLatched(q));
        }
        if let Err(e) = self.inner.observe(m) {
            self.latch_in_observe(Fault::Hls(e.clone()), m);
            return Err(e);
        }
        Ok(self.inner.state())
    }

    /// A supervised period without a timestamp (only `dt` is watched): always `Ok`, with the
    /// safe command while a fault is latched (see [`Supervisor::fault`]).
    fn step(&mut self, m: &Measurement, c: &ObswCommand, dt: f64) -> Result<&FacilityCommand> {
        Ok(self.supervise(None, m, c, dt).command)
    }
}
