//! The control loop of a scenario run, with its reference run in lockstep.
//!
//! Each period `k` (time `t = k dt`): the sensors read the true plant (and the environment's
//! wrench on it); the HLS gets the delayed reading, `observe` gives the orbital state to the
//! OBSW, `step` gives the facility command (timed alone); the command goes through the
//! command delay to the plant, which is integrated over the period; the reference orbital
//! robot advances with its own OBSW on its exact state. Metrics and the log see every period.
//!
//! The HLS runs under the safety [`Supervisor`] (limits from the scenario's `[safety]`
//! table). A fault ends the run after the period in which it was detected: that period's
//! record (with the safe command) and the fault (channel `/safety/fault`) are logged, the log
//! is finished, and the summary lists the fault. `[[fault]]` entries of the scenario inject
//! faults to test this path, one kind for each class the supervisor detects (see
//! [`FaultKind`]): they corrupt what the supervisor is given (the measurement, its timestamp,
//! the OBSW command), never the supervisor itself.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use orbhls_core::hls::Method;
use orbhls_core::hls::{Hls, ObswCommand};
use orbhls_core::lp::LpData;
use orbhls_core::safety::Supervisor;
use orbhls_core::{Force, OrbitalRobot};

use crate::contact::Environment;
use crate::energy::{EnergyBalance, WorkMeter};
use crate::error::{Result, SimError};
use crate::facility::{Facility, SimulatedFacility};
use crate::integrator::IntegratorStats;
use crate::log::live::LiveServer;
use crate::log::{McapLog, Scene, StepRecord, TransformTree};
use crate::metrics::{FaultRecord, Limits, Metrics, Sample, Summary};
use crate::obsw::{Obsw, ObswOutput};
use crate::passivity::PassivityTrack;
use crate::plant::{Actuation, BaseState};
use crate::reference::Reference;
use crate::scenario::config::{FacilityKind, FaultInjection, FaultKind};
use crate::scenario::{build, Scenario};
use crate::sensors::{CopyInto, Reading, Sensors};

/// How to run a scenario.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// The method (default: the scenario's).
    pub method: Option<Method>,
    /// The seed (default: the scenario's).
    pub seed: Option<u64>,
    /// Write an MCAP log here.
    pub mcap: Option<PathBuf>,
    /// Leave the wall-clock fields of the summary (`timing`, `wall_time_s`) at zero, so that
    /// two runs with the same seed give identical summaries.
    pub deterministic: bool,
}

/// The watchdog of the facility readings: each missed period gets the safe command; `limit`
/// in a row stop the run.
#[derive(Clone, Copy, Debug)]
struct Watchdog {
    in_row: usize,
    limit: usize,
}

impl Watchdog {
    fn new(limit: usize) -> Self {
        Self {
            in_row: 0,
            limit: limit.max(1),
        }
    }
    /// A period without a reading; true when the run must stop.
    fn missed(&mut self) -> bool {
        self.in_row += 1;
        self.in_row >= self.limit
    }
    fn received(&mut self) {
        self.in_row = 0;
    }
    /// The fault record of the stop at `t`.
    fn record(&self, t: f64) -> FaultRecord {
        FaultRecord {
            t,
            quantity: "watchdog".to_string(),
            index: None,
            value: self.in_row as f64,
            limit: self.limit as f64,
            message: format!(
                "watchdog: {} facility readings missed in a row (limit {})",
                self.in_row, self.limit
            ),
        }
    }
}

/// The momentum map measured on a vehicle facility: the orbital robot's `𝒥` at the measured
/// vehicle pose, its filtered twist and the measured joints.
struct FacilityMomentum(OrbitalRobot);

impl FacilityMomentum {
    fn of(&mut self, r: &Reading) -> orbhls_core::Result<Option<Force>> {
        let Some(v) = r.vehicle else { return Ok(None) };
        let robot = self.0.configure(&r.q)?;
        let moving = robot.with_base_twist(&v.pose, &v.twist, &r.qd)?;
        Ok(Some(moving.state().momentum_map))
    }
}

/// Everything of one run.
pub struct Runner {
    name: String,
    method: Method,
    seed: u64,
    steps: usize,
    dt: f64,
    env: Environment,
    facility: Box<dyn Facility>,
    hls: Supervisor<Box<dyn Hls>>,
    obsw: Box<dyn Obsw>,
    out: ObswOutput,
    act: Actuation,
    reference: Reference,
    metrics: Metrics,
    facility_momentum: FacilityMomentum,
    energy_robot: OrbitalRobot,
    hls_work: WorkMeter,
    ref_work: WorkMeter,
    hls_balance: EnergyBalance,
    ref_balance: EnergyBalance,
    log: Option<McapLog>,
    injections: Vec<FaultInjection>,
    given: Reading,
    current: Reading,
    watchdog: Watchdog,
    tau_buf: Vec<f64>,
    last_stamp: f64,
    faults: Vec<FaultRecord>,
    passivity: PassivityTrack,
    compensation: &'static str,
    deterministic: bool,
    /// Simulated seconds per wall-clock second, when paced.
    pace: Option<f64>,
}

fn core_at(t: f64) -> impl Fn(orbhls_core::Error) -> SimError {
    move |e| SimError::core(t, e)
}

impl Runner {
    /// Builds every part of the run at the initial state.
    pub fn new(s: &Scenario, opts: &RunOptions) -> Result<Self> {
        let obsw = build::obsw(s).map_err(core_at(0.0))?;
        let reference_obsw = build::obsw(s).map_err(core_at(0.0))?;
        Self::with_obsw(s, opts, obsw, reference_obsw)
    }

    /// The scenario's simulated facility at its initial state, seeded with `seed`.
    pub fn simulated_facility(s: &Scenario, seed: u64) -> Result<SimulatedFacility> {
        let c = &s.config;
        let plant = build::plant(s).map_err(core_at(0.0))?;
        let vehicle = plant.base().is_some();
        let n = c.orbital.q0.len();
        let sensors = Sensors::new(build::sensor_params(c), n, c.dt, seed, vehicle);
        let delays = (c.sensors.measurement_delay, c.sensors.command_delay);
        let qd0 = build::initial_qd(c);
        Ok(SimulatedFacility::new(
            build::environment(c),
            plant,
            sensors,
            &qd0,
            delays,
            c.dt,
        ))
    }

    /// As [`Runner::new`], with the given OBSW instances in place of the scenario's: `obsw`
    /// sees the HLS's orbital state, `reference_obsw` the reference run's exact state (two
    /// instances, so that a stateful controller keeps one state per run).
    pub fn with_obsw(
        s: &Scenario,
        opts: &RunOptions,
        obsw: Box<dyn Obsw>,
        reference_obsw: Box<dyn Obsw>,
    ) -> Result<Self> {
        let seed = opts.seed.unwrap_or(s.config.seed);
        let facility = Box::new(Self::simulated_facility(s, seed)?);
        Self::with_facility(s, opts, obsw, reference_obsw, facility)
    }

    /// As [`Runner::with_obsw`], driving `facility` (the simulated one, or the HLS end of a
    /// facility link) instead of the scenario's simulated facility.
    pub fn with_facility(
        s: &Scenario,
        opts: &RunOptions,
        obsw: Box<dyn Obsw>,
        reference_obsw: Box<dyn Obsw>,
        facility: Box<dyn Facility>,
    ) -> Result<Self> {
        let c = &s.config;
        let method = opts.method.unwrap_or(s.default_method);
        s.check_method(method)?;
        let seed = opts.seed.unwrap_or(c.seed);
        let (q0, qd0) = (&c.orbital.q0, build::initial_qd(c));
        let (g_b0, v_b0) = build::initial_base(c);
        let ee = c.orbital.ee_frame.as_str();
        let env = build::environment(c);
        let inner = build::hls(s, method).map_err(core_at(0.0))?;
        let mut hls = Supervisor::new(inner, &s.orbital, &s.facility, ee, c.safety.clone())
            .map_err(|e| {
                SimError::config(s.path.display().to_string(), format!("`safety`: {e}"))
            })?;
        hls.reset(q0, &qd0, &g_b0, &v_b0).map_err(core_at(0.0))?;
        let vehicle = c.facility.kind != FacilityKind::FixedBase;
        let watchdog = Watchdog::new(facility.watchdog());
        let reference = Reference::new(
            &s.orbital,
            ee,
            reference_obsw,
            q0,
            &qd0,
            &g_b0,
            &v_b0,
            c.scheme(),
        )
        .map_err(core_at(0.0))?;
        let log = match &opts.mcap {
            Some(path) => Some(McapLog::create(
                path,
                TransformTree::new(&s.orbital, &s.facility),
                Scene::of(s)?,
                &metadata(s, method, seed),
            )?),
            None => None,
        };
        Ok(Self {
            name: s.name.clone(),
            method,
            seed,
            steps: s.steps(),
            dt: c.dt,
            obsw,
            out: ObswOutput::new(q0.len()),
            act: Actuation::new(q0.len(), g_b0),
            metrics: Metrics::new(s.steps(), c.dt),
            facility_momentum: FacilityMomentum(
                OrbitalRobot::new(&s.orbital, ee).map_err(core_at(0.0))?,
            ),
            energy_robot: OrbitalRobot::new(&s.orbital, ee).map_err(core_at(0.0))?,
            hls_work: WorkMeter::new(q0.len()),
            ref_work: WorkMeter::new(q0.len()),
            hls_balance: EnergyBalance::default(),
            ref_balance: EnergyBalance::default(),
            env,
            facility,
            hls,
            reference,
            log,
            injections: c.faults.clone(),
            given: Reading::new(q0.len(), vehicle),
            current: Reading::new(q0.len(), vehicle),
            watchdog,
            tau_buf: vec![0.0; q0.len()],
            last_stamp: f64::NEG_INFINITY,
            faults: Vec::new(),
            passivity: PassivityTrack::default(),
            compensation: c.hls.compensation.name(),
            deterministic: opts.deterministic,
            pace: None,
        })
    }

    /// Logs the run to the live server `live` (see [`crate::log::live`]) and to the MCAP
    /// file `mcap` if given, in place of the log of `RunOptions::mcap` (give the file here
    /// rather than there: the same messages then go to both). One run at a time per
    /// server: a run's channels stay on the server's context after it.
    pub fn with_live(
        mut self,
        s: &Scenario,
        mcap: Option<&Path>,
        live: &LiveServer,
    ) -> Result<Self> {
        if let Some(log) = self.log.take() {
            log.finish()?;
        }
        self.log = Some(McapLog::open(
            mcap,
            Some(live),
            TransformTree::new(&s.orbital, &s.facility),
            Scene::of(s)?,
            &metadata(s, self.method, self.seed),
        )?);
        Ok(self)
    }

    /// Paces the run to `factor` simulated seconds per wall-clock second (1: real time):
    /// a period that ends ahead of the wall clock waits for it, and a run that fell behind
    /// (a slow period) catches up without waiting. A `factor` that is not finite and
    /// positive leaves the run unpaced.
    pub fn paced(mut self, factor: f64) -> Self {
        self.pace = (factor.is_finite() && factor > 0.0).then_some(factor);
        self
    }

    /// Number of control periods.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The integration work so far of the facility plant and of the reference run.
    pub fn integrator_stats(&self) -> (IntegratorStats, IntegratorStats) {
        (
            self.facility.integrator_stats(),
            self.reference.integrator_stats(),
        )
    }

    /// The HLS-side half of period `k`: sensing, observe, OBSW, the timed supervised step,
    /// the command to the facility. Returns the contact and whether a fault was detected in
    /// this period (or the watchdog stopped the run).
    fn control(
        &mut self,
        k: usize,
        t: f64,
    ) -> Result<((Force, crate::contact::ContactStatus), bool)> {
        let sensed = self.facility.sense(k, t)?;
        let (mut stamp, contact, missed) = (sensed.stamp, sensed.contact, sensed.missed);
        if !missed {
            self.given.copy_in(sensed.reading);
            self.current.copy_in(sensed.current);
        } else {
            // A watchdog event: the safe command at once, from the last measurement.
            let stop = self.watchdog.missed();
            self.act
                .copy_from_command(self.hls.hold(&self.given.measurement()));
            self.facility.command(k, &self.act, true)?;
            if stop {
                self.faults.push(self.watchdog.record(t));
            }
            return Ok((contact, stop));
        }
        self.watchdog.received();
        for f in self.injections.iter().filter(|f| f.period(self.dt) == k) {
            // What the HLS is given: the delayed reading, corrupted by this period's faults.
            corrupt_measurement(f, &mut self.given, &mut stamp, self.last_stamp, self.dt);
        }
        let m = self.given.measurement();
        if self.hls.observe(&m).is_ok() {
            self.obsw.external_wrench(&m.f_e);
            let state = self.hls.state();
            let command = match lp_at(&self.hls, &mut self.energy_robot, state.q.as_slice()) {
                Ok(lp) => self.obsw.command_configured(t, state, lp, &mut self.out),
                Err(_) => self.obsw.command(t, state, &mut self.out),
            };
            command.map_err(core_at(t))?;
        }
        self.tau_buf.copy_from_slice(&self.out.tau_hat);
        let mut f_b_hat = self.out.f_b_hat;
        for f in &self.injections {
            corrupt_command(f, k, self.dt, &mut self.tau_buf, &mut f_b_hat);
        }
        let c = ObswCommand {
            tau_hat: &self.tau_buf,
            f_b_hat,
        };
        let start = Instant::now();
        let step = self.hls.step_at(stamp, &m, &c, self.dt);
        let us = start.elapsed().as_secs_f64() * 1e6;
        self.metrics.step_time(us);
        self.act.copy_from_command(step.command);
        let new_fault = step.new_fault;
        if let (true, Some(f)) = (new_fault, step.fault) {
            self.faults.push(FaultRecord::new(t, f));
        }
        self.last_stamp = stamp;
        self.facility.command(k, &self.act, false)?;
        Ok((contact, new_fault))
    }

    /// The faults detected so far.
    pub fn faults(&self) -> &[FaultRecord] {
        &self.faults
    }

    /// Runs period `k`; returns whether the safety supervisor latched a fault in it.
    pub fn step(&mut self, k: usize) -> Result<bool> {
        self.step_with(k, &mut |_| {})
    }

    /// Runs period `k`, showing `observer` the period's record (what the log writes) before
    /// the plant and the reference advance; returns whether the safety supervisor latched a
    /// fault in this period (then the fault is logged and the plant advances under the safe
    /// command).
    pub fn step_with(&mut self, k: usize, observer: &mut dyn FnMut(&StepRecord)) -> Result<bool> {
        let t = k as f64 * self.dt;
        let (contact, new_fault) = self.control(k, t)?;
        self.reference.observe(&self.env, t)?;
        let facility_momentum = self
            .facility_momentum
            .of(&self.current)
            .map_err(core_at(t))?;
        let ref_contact = self.reference.contact();
        // The energy balances: a state the model cannot evaluate (a faulty measurement) gives
        // a NaN kinetic energy rather than ending the run.
        let hls = self.hls.state();
        let hls_ke = lp_at(&self.hls, &mut self.energy_robot, hls.q.as_slice())
            .map_or(f64::NAN, |lp| lp.kinetic_energy(&hls.mu, hls.qd.as_slice()));
        let hls_work = self.hls_work.work(hls, self.dt);
        self.hls_work.hold(&self.out);
        let ref_ke = self.reference.kinetic_energy().unwrap_or(f64::NAN);
        self.ref_work.hold(self.reference.command());
        let ref_work = self.ref_work.work(self.reference.state(), self.dt);
        let truth = self.facility.truth();
        let hls_ext = truth.map_or(f64::NAN, |x| x.contact_work) - self.hls_balance.exchanged;
        let ref_ext = self.reference.contact_work() - self.ref_balance.exchanged;
        self.hls_balance
            .update(contact.1.power, hls_ke, hls_work, hls_ext);
        self.ref_balance
            .update(ref_contact.1.power, ref_ke, ref_work, ref_ext);
        self.metrics.update(&Sample {
            t,
            hls: self.hls.state(),
            hls_status: contact.1,
            facility_momentum,
            reference: self.reference.state(),
            ref_status: ref_contact.1,
            hls_kinetic_energy: hls_ke,
            hls_actuation_work: hls_work,
            hls_external_work: hls_ext,
            ref_kinetic_energy: ref_ke,
            ref_actuation_work: ref_work,
            ref_external_work: ref_ext,
        });
        let record = StepRecord {
            t,
            hls: self.hls.state(),
            reference: self.reference.state(),
            obsw: &self.out,
            facility: &self.act,
            measurement: &self.given,
            contact,
            ref_contact,
            plant_q: truth.map_or(self.given.q.as_slice(), |x| x.q),
            plant_qd: truth.map_or(self.given.qd.as_slice(), |x| x.qd),
            plant_base: truth.map_or(
                self.given.vehicle.map(|v| BaseState {
                    pose: v.pose,
                    twist: v.twist,
                }),
                |x| x.base,
            ),
            facility_momentum,
            passivity: self.hls.passivity().copied(),
            energy: (self.hls_balance, self.ref_balance),
            link: self.facility.link_period(),
            vehicle_link: self.facility.vehicle_link_period(),
        };
        if let Some(p) = &record.passivity {
            self.passivity.update(p);
        }
        observer(&record);
        if let Some(log) = self.log.as_mut() {
            log.write_step(&record)?;
            if let (true, Some(f)) = (new_fault, self.faults.last()) {
                log.write_fault(f)?;
            }
        }
        self.facility.advance(t, self.dt)?;
        self.reference.advance(&self.env, t, self.dt)?;
        Ok(new_fault)
    }

    /// Runs every period, calling `progress(k)` every 100 periods, and returns the summary.
    /// A safety fault ends the run after its period: the summary then lists it in `faults`
    /// and counts the periods run in `steps`; the log is complete up to it.
    pub fn run(self, progress: impl FnMut(usize)) -> Result<Summary> {
        self.run_with(progress, |_| {})
    }

    /// As [`Runner::run`], showing `observer` the record of every period (see
    /// [`Runner::step_with`]).
    pub fn run_with(
        mut self,
        mut progress: impl FnMut(usize),
        mut observer: impl FnMut(&StepRecord),
    ) -> Result<Summary> {
        let start = Instant::now();
        let mut done = self.steps;
        for k in 0..self.steps {
            let step = self.step_with(k, &mut observer);
            let faulted = match step {
                Ok(f) => f,
                Err(e) => {
                    // Keep what was logged readable.
                    if let Some(log) = self.log.take() {
                        let _ = log.finish();
                    }
                    return Err(e);
                }
            };
            if k % 100 == 0 {
                progress(k);
            }
            if let Some(factor) = self.pace {
                let due = Duration::from_secs_f64((k + 1) as f64 * self.dt / factor);
                if let Some(ahead) = due.checked_sub(start.elapsed()) {
                    std::thread::sleep(ahead);
                }
            }
            if faulted {
                done = k + 1;
                break;
            }
        }
        progress(done);
        if let Err(e) = self.facility.finish() {
            if let Some(log) = self.log.take() {
                let _ = log.finish();
            }
            return Err(e);
        }
        let stats = self.facility.stats();
        let limits = Limits {
            torque_saturated_steps: stats.torque_saturated,
            vehicle_limited_steps: stats.vehicle_limited,
        };
        if let Some(log) = self.log.take() {
            log.finish()?;
        }
        let wall = start.elapsed().as_secs_f64();
        let mut summary = self.metrics.summary(
            &self.name,
            self.method.name(),
            done,
            self.seed,
            limits,
            wall,
        );
        summary.faults = std::mem::take(&mut self.faults);
        summary.links.extend(self.facility.link_summary());
        summary.links.extend(self.facility.vehicle_link_summary());
        summary.links.extend(self.obsw.link_summary());
        summary
            .links
            .extend(self.reference.obsw_link_summary().map(|mut l| {
                l.link = "reference_obsw".to_string();
                l
            }));
        summary.passivity = self.passivity.summary();
        summary.compensation = self.compensation.to_string();
        if self.deterministic {
            summary.clear_wall_clock();
        }
        Ok(summary)
    }
}

/// The decoupled quantities at the joints `q` (eq. 4): the HLS's own when its last
/// configuration is at `q` (the same values, not recomputed), otherwise those of `robot`
/// configured at `q`.
fn lp_at<'a>(
    hls: &'a impl Hls,
    robot: &'a mut OrbitalRobot,
    q: &[f64],
) -> orbhls_core::Result<&'a LpData> {
    match hls.last_configuration() {
        Some((at, lp)) if at == q => Ok(lp),
        _ => Ok(robot.configure(q)?.into_lp()),
    }
}

/// Applies the measurement side of injection `f` (in its period) to the reading `r` and the
/// timestamp (`last` is the previous period's).
fn corrupt_measurement(f: &FaultInjection, r: &mut Reading, stamp: &mut f64, last: f64, dt: f64) {
    match f.kind {
        FaultKind::NanMeasurement => r.q[f.joint] = f64::NAN,
        FaultKind::PositionOffset => r.q[f.joint] += f.value,
        FaultKind::VelocityOffset => r.qd[f.joint] += f.value,
        FaultKind::StaleTimestamp => *stamp = last,
        FaultKind::OutOfOrderTimestamp => *stamp = last - dt,
        FaultKind::LatePeriod => *stamp += f.value,
        FaultKind::VehiclePositionOffset => {
            if let Some(v) = r.vehicle.as_mut() {
                v.pose.trans[f.axis] += f.value;
            }
        }
        FaultKind::VehicleTwistOffset => {
            if let Some(v) = r.vehicle.as_mut() {
                match f.axis {
                    0..=2 => v.twist.lin[f.axis] += f.value,
                    _ => v.twist.ang[f.axis - 3] += f.value,
                }
            }
        }
        FaultKind::TorqueSpike
        | FaultKind::TorqueStep
        | FaultKind::NanCommand
        | FaultKind::WrenchSpike => {}
    }
}

/// Applies the OBSW-command side of injection `f` in period `k`.
fn corrupt_command(f: &FaultInjection, k: usize, dt: f64, tau_hat: &mut [f64], f_b: &mut Force) {
    let at = f.period(dt);
    match f.kind {
        FaultKind::TorqueSpike if at == k => tau_hat[f.joint] += f.value,
        FaultKind::TorqueStep if at <= k => tau_hat[f.joint] += f.value,
        FaultKind::NanCommand if at == k => tau_hat[f.joint] = f64::NAN,
        FaultKind::WrenchSpike if at == k => match f.axis {
            0..=2 => f_b.lin[f.axis] += f.value,
            _ => f_b.ang[f.axis - 3] += f.value,
        },
        _ => {}
    }
}

/// The log's metadata record.
fn metadata(s: &Scenario, method: Method, seed: u64) -> BTreeMap<String, String> {
    BTreeMap::from([
        ("scenario".to_string(), s.name.clone()),
        ("method".to_string(), method.name().to_string()),
        ("seed".to_string(), seed.to_string()),
        ("dt".to_string(), s.config.dt.to_string()),
        ("steps".to_string(), s.steps().to_string()),
    ])
}

/// Loads nothing: runs `s` with `opts` to the end.
pub fn run(s: &Scenario, opts: &RunOptions) -> Result<Summary> {
    Runner::new(s, opts)?.run(|_| {})
}
