//! The facility as the control loop sees it: a measurement each period, a command back.
//!
//! [`SimulatedFacility`] is the built-in one (plant, sensors, environment and pushes, the
//! scenario's measurement and command delays), used in-process by [`Runner`](crate::run::Runner)
//! and served over the arm link by `orbhls facility serve`; the HLS end of that link
//! ([`RemoteFacility`](crate::link::RemoteFacility)) implements the same trait, so that one
//! control loop drives either.

use orbhls_core::Force;

use crate::contact::{ContactStatus, Environment};
use crate::error::Result;
use crate::integrator::IntegratorStats;
use crate::plant::{Actuation, BaseState, Plant, PlantStats};
use crate::sensors::{Delay, Reading, Sensors};

/// One period's measurement as the control loop receives it.
pub struct Sensed<'a> {
    /// The reading the HLS is given (after the measurement delay).
    pub reading: &'a Reading,
    /// The facility's newest reading (no delay): the facility-side momentum map uses it.
    pub current: &'a Reading,
    /// The time the reading was taken (s).
    pub stamp: f64,
    /// The true external wrench on the tool (tool frame) and the contact's state, where the
    /// facility knows them (the simulated one); otherwise the measured wrench and no contact.
    pub contact: (Force, ContactStatus),
    /// No reading arrived for this period (a watchdog event): `reading` is the last one.
    pub missed: bool,
}

/// The true state of a simulated facility, for the log and the energy bookkeeping.
#[derive(Clone, Copy)]
pub struct Truth<'a> {
    /// Arm joint positions.
    pub q: &'a [f64],
    /// Arm joint velocities.
    pub qd: &'a [f64],
    /// The vehicle's pose and twist, if the facility has one.
    pub base: Option<BaseState>,
    /// Work done on the tool by the environment so far (J).
    pub contact_work: f64,
}

/// A facility the control loop drives, period by period: [`Facility::sense`], then
/// [`Facility::command`], then [`Facility::advance`].
pub trait Facility {
    /// The measurement of period `k` (time `t`).
    fn sense(&mut self, k: usize, t: f64) -> Result<Sensed<'_>>;
    /// The command of period `k` (`safe`: the supervisor's safe command of a watchdog event).
    fn command(&mut self, k: usize, act: &Actuation, safe: bool) -> Result<()>;
    /// The end of period `k`: a simulated facility integrates over `[t, t + dt]`.
    fn advance(&mut self, t: f64, dt: f64) -> Result<()>;
    /// The true state, where the facility knows it.
    fn truth(&self) -> Option<Truth<'_>>;
    /// The limits the plant hit so far (zero where unknown).
    fn stats(&self) -> PlantStats;
    /// The plant's integration work so far (zero where there is none).
    fn integrator_stats(&self) -> IntegratorStats;
    /// Periods in a row without a reading that stop the run (a simulated facility never
    /// misses one).
    fn watchdog(&self) -> usize {
        usize::MAX
    }
    /// The last period of the facility's link, if it is remote (for the log).
    fn link_period(&self) -> Option<crate::link::LinkPeriod> {
        None
    }
    /// The vehicle link's interface cycle that starts in the last period, if the facility is
    /// remote and has a vehicle (for the log).
    fn vehicle_link_period(&self) -> Option<crate::link::LinkPeriod> {
        None
    }
    /// The statistics of the facility's link, if it is remote.
    fn link_summary(&mut self) -> Option<crate::link::LinkSummary> {
        None
    }
    /// The statistics of the facility's vehicle link, if it is remote and has one.
    fn vehicle_link_summary(&mut self) -> Option<crate::link::LinkSummary> {
        None
    }
    /// Ends the session (a remote facility is told the run is over).
    fn finish(&mut self) -> Result<()> {
        Ok(())
    }
}

/// The built-in simulated facility: the plant with its sensors, environment and delays.
pub struct SimulatedFacility {
    env: Environment,
    plant: Box<dyn Plant>,
    sensors: Sensors,
    meas_delay: Delay<Reading>,
    measurement_delay: usize,
    cmd_delay: Option<Delay<Actuation>>,
    command_delay: usize,
    applied: Actuation,
    dt: f64,
}

impl SimulatedFacility {
    /// The facility at its initial state: the sensors started at the plant's state (joint
    /// velocities `qd0`) with the environment's wrench at `t = 0`.
    pub fn new(
        env: Environment,
        mut plant: Box<dyn Plant>,
        mut sensors: Sensors,
        qd0: &[f64],
        delays: (usize, usize),
        dt: f64,
    ) -> Self {
        let (w0, _) = plant.external_wrench(&env, 0.0);
        sensors.start(plant.q(), qd0, plant.base(), &w0);
        let n = plant.nq();
        let pose = plant.base().map(|b| b.pose).unwrap_or_default();
        Self {
            meas_delay: Delay::new(delays.0, sensors.reading()),
            measurement_delay: delays.0,
            cmd_delay: None,
            command_delay: delays.1,
            applied: Actuation::new(n, pose),
            env,
            plant,
            sensors,
            dt,
        }
    }

    /// The plant.
    pub fn plant(&self) -> &dyn Plant {
        self.plant.as_ref()
    }

    /// The command applied in the last period (after the command delay).
    pub fn applied(&self) -> &Actuation {
        &self.applied
    }
}

impl Facility for SimulatedFacility {
    fn sense(&mut self, _k: usize, t: f64) -> Result<Sensed<'_>> {
        // The measurement was taken `measurement_delay` periods ago.
        let stamp = t - self.measurement_delay as f64 * self.dt;
        let contact = self.plant.external_wrench(&self.env, t);
        let reading = self
            .sensors
            .sample(self.plant.q(), self.plant.base(), &contact.0);
        let delayed = self.meas_delay.push(reading);
        Ok(Sensed {
            reading: delayed,
            current: self.sensors.reading(),
            stamp,
            contact,
            missed: false,
        })
    }

    fn command(&mut self, _k: usize, act: &Actuation, _safe: bool) -> Result<()> {
        let d = self.command_delay;
        let delay = self.cmd_delay.get_or_insert_with(|| Delay::new(d, act));
        self.applied.copy_from(delay.push(act));
        Ok(())
    }

    fn advance(&mut self, t: f64, dt: f64) -> Result<()> {
        self.plant.advance(&self.applied, &self.env, t, dt)
    }

    fn truth(&self) -> Option<Truth<'_>> {
        Some(Truth {
            q: self.plant.q(),
            qd: self.plant.qd(),
            base: self.plant.base(),
            contact_work: self.plant.contact_work(),
        })
    }

    fn stats(&self) -> PlantStats {
        self.plant.stats()
    }

    fn integrator_stats(&self) -> IntegratorStats {
        self.plant.integrator_stats()
    }
}
