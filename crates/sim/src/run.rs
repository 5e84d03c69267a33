//! The control loop of a scenario run, with its reference run in lockstep.
//!
//! Each period `k` (time `t = k dt`): the sensors read the true plant (and the environment's
//! wrench on it); the HLS gets the delayed reading, `observe` gives the orbital state to the
//! OBSW, `step` gives the facility command (timed alone); the command goes through the
//! command delay to the plant, which is integrated over the period; the reference orbital
//! robot advances with its own OBSW on its exact state. Metrics and the log see every period.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Instant;

use orbhls_core::hls::{Hls, Method};
use orbhls_core::lp::{decouple, set_base_twist, LpData};
use orbhls_core::spatial::Vec3;
use orbhls_core::{Data, Force, FrameId, Model};

use crate::contact::Environment;
use crate::error::{Result, SimError};
use crate::log::{McapLog, StepRecord, TransformTree};
use crate::metrics::{Limits, Metrics, Sample, Summary};
use crate::obsw::{Obsw, ObswOutput};
use crate::plant::{Actuation, Plant};
use crate::reference::Reference;
use crate::scenario::{build, Scenario};
use crate::sensors::{Delay, Reading, Sensors};

/// How to run a scenario.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// The method (default: the scenario's).
    pub method: Option<Method>,
    /// The seed (default: the scenario's).
    pub seed: Option<u64>,
    /// Write an MCAP log here.
    pub mcap: Option<PathBuf>,
}

/// The momentum map measured on a vehicle facility: the orbital robot's `𝒥` at the measured
/// vehicle pose, its filtered twist and the measured joints.
struct FacilityMomentum {
    model: Model,
    data: Data,
    lp: LpData,
    ee: FrameId,
}

impl FacilityMomentum {
    fn new(orbital: &Model, ee: &str) -> orbhls_core::Result<Self> {
        let model = orbital.clone().with_gravity(Vec3::zeros());
        Ok(Self {
            ee: model.frame_id(ee)?,
            data: Data::new(&model),
            lp: LpData::new(&model)?,
            model,
        })
    }
    fn of(&mut self, r: &Reading) -> orbhls_core::Result<Option<Force>> {
        let Some(v) = r.vehicle else { return Ok(None) };
        decouple(
            &self.model,
            &mut self.data,
            &mut self.lp,
            &r.q,
            None,
            self.ee,
        )?;
        set_base_twist(&mut self.lp, &v.pose, &v.twist, &r.qd);
        Ok(Some(self.lp.momentum_map))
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
    plant: Box<dyn Plant>,
    sensors: Sensors,
    meas_delay: Delay<Reading>,
    cmd_delay: Option<Delay<Actuation>>,
    command_delay: usize,
    hls: Box<dyn Hls>,
    obsw: Box<dyn Obsw>,
    out: ObswOutput,
    act: Actuation,
    reference: Reference,
    metrics: Metrics,
    facility_momentum: FacilityMomentum,
    log: Option<McapLog>,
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

    /// As [`Runner::new`], with the given OBSW instances in place of the scenario's: `obsw`
    /// sees the HLS's orbital state, `reference_obsw` the reference run's exact state (two
    /// instances, so that a stateful controller keeps one state per run).
    pub fn with_obsw(
        s: &Scenario,
        opts: &RunOptions,
        obsw: Box<dyn Obsw>,
        reference_obsw: Box<dyn Obsw>,
    ) -> Result<Self> {
        let c = &s.config;
        let method = opts.method.unwrap_or(s.default_method);
        s.check_method(method)?;
        let seed = opts.seed.unwrap_or(c.seed);
        let (q0, qd0) = (&c.orbital.q0, build::initial_qd(c));
        let (g_b0, v_b0) = build::initial_base(c);
        let ee = c.orbital.ee_frame.as_str();
        let env = build::environment(c);
        let mut plant = build::plant(s).map_err(core_at(0.0))?;
        let mut hls = build::hls(s, method).map_err(core_at(0.0))?;
        hls.reset(q0, &qd0, &g_b0, &v_b0).map_err(core_at(0.0))?;
        let vehicle = plant.base().is_some();
        let mut sensors = Sensors::new(build::sensor_params(c), q0.len(), c.dt, seed, vehicle);
        let (w0, _) = plant.external_wrench(&env, 0.0);
        sensors.start(plant.q(), &qd0, plant.base(), &w0);
        let reference = Reference::new(
            &s.orbital,
            ee,
            reference_obsw,
            q0,
            &qd0,
            &g_b0,
            &v_b0,
            c.substeps,
        )
        .map_err(core_at(0.0))?;
        let log = match &opts.mcap {
            Some(path) => Some(McapLog::create(
                path,
                TransformTree::new(&s.orbital, &s.facility),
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
            meas_delay: Delay::new(c.sensors.measurement_delay, sensors.reading()),
            cmd_delay: None,
            command_delay: c.sensors.command_delay,
            obsw,
            out: ObswOutput::new(q0.len()),
            act: Actuation::new(q0.len(), g_b0),
            metrics: Metrics::new(s.steps(), c.dt),
            facility_momentum: FacilityMomentum::new(&s.orbital, ee).map_err(core_at(0.0))?,
            env,
            plant,
            sensors,
            hls,
            reference,
            log,
        })
    }

    /// Number of control periods.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The HLS-side half of period `k`: sensing, observe, OBSW, the timed step.
    fn control(&mut self, t: f64) -> Result<(Force, crate::contact::ContactStatus)> {
        let (w, status) = self.plant.external_wrench(&self.env, t);
        let reading = self.sensors.sample(self.plant.q(), self.plant.base(), &w);
        let m = self.meas_delay.push(reading).measurement();
        let state = self.hls.observe(&m).map_err(core_at(t))?;
        self.obsw
            .command(t, state, &mut self.out)
            .map_err(core_at(t))?;
        let start = Instant::now();
        let cmd = self
            .hls
            .step(&m, &self.out.command(), self.dt)
            .map_err(core_at(t))?;
        let us = start.elapsed().as_secs_f64() * 1e6;
        self.metrics.step_time(us);
        self.act.copy_from_command(cmd);
        Ok((w, status))
    }

    /// Runs period `k`.
    pub fn step(&mut self, k: usize) -> Result<()> {
        self.step_with(k, &mut |_| {})
    }

    /// Runs period `k`, showing `observer` the period's record (what the log writes) before
    /// the plant and the reference advance.
    pub fn step_with(&mut self, k: usize, observer: &mut dyn FnMut(&StepRecord)) -> Result<()> {
        let t = k as f64 * self.dt;
        let contact = self.control(t)?;
        self.reference.observe(&self.env, t)?;
        let facility_momentum = self
            .facility_momentum
            .of(self.sensors.reading())
            .map_err(core_at(t))?;
        let ref_contact = self.reference.contact();
        self.metrics.update(&Sample {
            t,
            hls: self.hls.state(),
            hls_status: contact.1,
            facility_momentum,
            reference: self.reference.state(),
            ref_status: ref_contact.1,
        });
        let record = StepRecord {
            t,
            hls: self.hls.state(),
            reference: self.reference.state(),
            obsw: &self.out,
            facility: &self.act,
            measurement: self.meas_delay.current(),
            contact,
            ref_contact,
            plant_q: self.plant.q(),
            plant_qd: self.plant.qd(),
            plant_base: self.plant.base(),
            facility_momentum,
        };
        observer(&record);
        if let Some(log) = self.log.as_mut() {
            log.write_step(&record)?;
        }
        let d = self.command_delay;
        let delay = self
            .cmd_delay
            .get_or_insert_with(|| Delay::new(d, &self.act));
        let applied = delay.push(&self.act);
        self.plant.advance(applied, &self.env, t, self.dt)?;
        self.reference.advance(&self.env, t, self.dt)
    }

    /// Runs every period, calling `progress(k)` every 100 periods, and returns the summary.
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
        for k in 0..self.steps {
            self.step_with(k, &mut observer)?;
            if k % 100 == 0 {
                progress(k);
            }
        }
        progress(self.steps);
        let stats = self.plant.stats();
        let limits = Limits {
            torque_saturated_steps: stats.torque_saturated,
            vehicle_limited_steps: stats.vehicle_limited,
        };
        if let Some(log) = self.log.take() {
            log.finish()?;
        }
        let wall = start.elapsed().as_secs_f64();
        Ok(self.metrics.summary(
            &self.name,
            self.method.name(),
            self.steps,
            self.seed,
            limits,
            wall,
        ))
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
