//! Scores of a run: momentum drift before contact, tracking errors against the reference,
//! contact statistics, the contact fidelity contact by contact ([`contacts`]) and the timing of
//! the HLS step. [`Summary`] is the JSON summary.

pub mod contacts;

use orbhls_core::hls::OrbitalState;
use orbhls_core::spatial::log_so3;
use orbhls_core::Force;
use serde::Serialize;

use crate::contact::ContactStatus;
use contacts::{ContactFidelity, ContactSample, ContactTrack};

/// A linear and an angular magnitude (N s and N m s for momenta).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Pair {
    /// Linear part.
    pub linear: f64,
    /// Angular part.
    pub angular: f64,
}

impl Pair {
    fn of(f: &Force) -> Self {
        Self {
            linear: f.lin.norm(),
            angular: f.ang.norm(),
        }
    }
    fn max(&mut self, o: Pair) {
        self.linear = self.linear.max(o.linear);
        self.angular = self.angular.max(o.angular);
    }
}

/// Largest errors against the reference run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Tracking {
    /// Joint positions, max over joints and time (rad).
    pub q_max: f64,
    /// Spacecraft position (m).
    pub base_position_max: f64,
    /// Spacecraft orientation, angle of `R_refᵀ R` (rad).
    pub base_rotation_max: f64,
    /// Spacecraft body twist, 6-norm (mixed m/s and rad/s).
    pub base_twist_max: f64,
}

impl Tracking {
    fn update(&mut self, s: &OrbitalState, r: &OrbitalState) {
        let dq =
            s.q.iter()
                .zip(r.q.iter())
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        self.q_max = self.q_max.max(dq);
        let dp = (s.g_b.trans - r.g_b.trans).norm();
        self.base_position_max = self.base_position_max.max(dp);
        let dr = log_so3(&(r.g_b.rot.transpose() * s.g_b.rot)).norm();
        self.base_rotation_max = self.base_rotation_max.max(dr);
        let dv = (s.v_b.to_vec6() - r.v_b.to_vec6()).norm();
        self.base_twist_max = self.base_twist_max.max(dv);
    }
}

/// Contact statistics of one run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct ContactSummary {
    /// Time of the first contact or push (s); null if none.
    pub first_s: Option<f64>,
    /// Total time with an external wrench (s).
    pub duration_s: f64,
    /// Number of contact onsets (pushes included).
    pub count: usize,
    /// `|𝒥(end) − 𝒥(first contact)|`.
    pub momentum_gain: Pair,
}

/// Timing of the HLS step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Timing {
    /// Median (µs).
    pub step_median_us: f64,
    /// Maximum (µs).
    pub step_max_us: f64,
}

/// The reference run's own statistics.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct ReferenceSummary {
    /// Its contacts.
    pub contact: ContactSummary,
    /// Its momentum drift before its first contact (zero up to rounding: it is the truth).
    pub momentum_drift_free: Pair,
}

/// Limits the facility hit.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Limits {
    /// Control periods with a saturated joint torque.
    pub torque_saturated_steps: usize,
    /// Control periods with the vehicle at its workspace or speed limits.
    pub vehicle_limited_steps: usize,
}

/// The summary of a run (JSON).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Method (`m1`, …).
    pub method: String,
    /// Control periods.
    pub steps: usize,
    /// Control period (s).
    pub dt: f64,
    /// `max |𝒥(t) − 𝒥(0)|` of the HLS's orbital state before the first contact.
    pub momentum_drift_free: Pair,
    /// Errors against the reference before the first contact of either run.
    pub tracking_error: Tracking,
    /// Contacts of the HLS run (from the facility's true external wrench).
    pub contact: ContactSummary,
    /// The HLS step alone.
    pub timing: Timing,
    /// The seed of the noise.
    pub seed: u64,
    /// Vehicles: the drift of the momentum map measured on the facility (vehicle pose, its
    /// filtered twist and the joints), as the paper's `𝒥̃`.
    pub facility_momentum_drift_free: Option<Pair>,
    /// Errors against the reference over the whole run.
    pub tracking_error_total: Tracking,
    /// The reference run.
    pub reference: ReferenceSummary,
    /// Facility limits.
    pub limits: Limits,
    /// Wall time of the whole run, reference included (s).
    pub wall_time_s: f64,
    /// Faults latched by the safety supervisor (the run ends at the first); in the JSON only
    /// when there is one, so that the summary of a nominal run keeps its keys.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub faults: Vec<FaultRecord>,
    /// The network links of the run (the HLS ends of the arm and OBSW links), when it drove
    /// a remote facility or OBSW.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub links: Vec<crate::link::LinkSummary>,
    /// The real-time settings of a link session's loop.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub realtime: Option<crate::realtime::RealtimeReport>,
    /// The HLS's delay compensation (`none`, `prediction`, `passivity`, `both`).
    pub compensation: String,
    /// M1, M3: the HLS's passivity observer over the run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub passivity: Option<crate::passivity::PassivitySummary>,
    /// The HLS run's contacts one by one, each with the reference's contact of the same rank
    /// (see [`contacts`]).
    pub contacts: Vec<ContactFidelity>,
}

impl Summary {
    /// Zeroes the wall-clock fields (`timing`, `wall_time_s`), the only ones that differ
    /// between two runs with the same seed.
    pub fn clear_wall_clock(&mut self) {
        self.timing = Timing::default();
        self.wall_time_s = 0.0;
    }
}

/// A fault of the safety supervisor, as the summary and the log give it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FaultRecord {
    /// Simulated time of the period in which it was detected (s).
    pub t: f64,
    /// The quantity's short name (`q`, `tau`, `momentum_jump`, …).
    pub quantity: String,
    /// Its index (joint, axis), where relevant.
    pub index: Option<usize>,
    /// The offending value (null in JSON when not finite).
    pub value: f64,
    /// The limit it crossed (null in JSON where none).
    pub limit: f64,
    /// The fault in a sentence.
    pub message: String,
}

impl FaultRecord {
    /// The record of `fault` detected at `t`.
    pub fn new(t: f64, fault: &orbhls_core::safety::Fault) -> Self {
        Self {
            t,
            quantity: fault.quantity().name().to_string(),
            index: fault.index(),
            value: fault.value(),
            limit: fault.limit(),
            message: fault.to_string(),
        }
    }
}

/// Momentum and contact bookkeeping of one trajectory.
#[derive(Clone, Copy, Debug, Default)]
struct Track {
    j0: Option<Force>,
    drift: Pair,
    first: Option<f64>,
    steps_in_contact: usize,
    onsets: usize,
    was_active: bool,
    j_contact: Option<Force>,
    j_last: Force,
}

impl Track {
    fn update(&mut self, t: f64, j: &Force, status: &ContactStatus) {
        let j0 = *self.j0.get_or_insert(*j);
        if status.active() && !self.was_active {
            self.onsets += 1;
        }
        self.was_active = status.active();
        if status.active() {
            self.steps_in_contact += 1;
            if self.first.is_none() {
                self.first = Some(t);
                self.j_contact = Some(*j);
            }
        }
        if self.first.is_none() {
            self.drift.max(Pair::of(&(*j - j0)));
        }
        self.j_last = *j;
    }
    fn contact(&self, dt: f64) -> ContactSummary {
        ContactSummary {
            first_s: self.first,
            duration_s: self.steps_in_contact as f64 * dt,
            count: self.onsets,
            momentum_gain: self
                .j_contact
                .map(|jc| Pair::of(&(self.j_last - jc)))
                .unwrap_or_default(),
        }
    }
}

/// One control period's inputs to the metrics.
pub struct Sample<'a> {
    /// Time (s).
    pub t: f64,
    /// The HLS's orbital state.
    pub hls: &'a OrbitalState,
    /// The facility's contact status.
    pub hls_status: ContactStatus,
    /// The momentum map measured on a vehicle facility.
    pub facility_momentum: Option<Force>,
    /// The reference state.
    pub reference: &'a OrbitalState,
    /// The reference's contact status.
    pub ref_status: ContactStatus,
    /// The kinetic energy of the HLS's orbital state (J).
    pub hls_kinetic_energy: f64,
    /// The work of the OBSW's actuation on the HLS's orbital robot over the last period (J).
    pub hls_actuation_work: f64,
    /// The work of the external wrench on the facility over the last period (J).
    pub hls_external_work: f64,
    /// The kinetic energy of the reference (J).
    pub ref_kinetic_energy: f64,
    /// The work of the reference OBSW's actuation over the last period (J).
    pub ref_actuation_work: f64,
    /// The work of the external wrench on the reference over the last period (J).
    pub ref_external_work: f64,
}

/// Accumulates the scores over a run; no allocation per step.
#[derive(Clone, Debug)]
pub struct Metrics {
    dt: f64,
    hls: Track,
    facility: Option<Track>,
    reference: Track,
    hls_contacts: ContactTrack,
    ref_contacts: ContactTrack,
    tracking: Tracking,
    tracking_total: Tracking,
    step_us: Vec<f64>,
}

impl Metrics {
    /// Metrics for a run of `steps` periods of `dt`.
    pub fn new(steps: usize, dt: f64) -> Self {
        Self {
            dt,
            hls: Track::default(),
            facility: None,
            reference: Track::default(),
            hls_contacts: ContactTrack::new(dt),
            ref_contacts: ContactTrack::new(dt),
            tracking: Tracking::default(),
            tracking_total: Tracking::default(),
            step_us: Vec::with_capacity(steps + 1),
        }
    }

    /// Adds one period.
    pub fn update(&mut self, s: &Sample) {
        self.hls.update(s.t, &s.hls.momentum_map, &s.hls_status);
        if let Some(j) = s.facility_momentum {
            self.facility
                .get_or_insert_with(Track::default)
                .update(s.t, &j, &s.hls_status);
        }
        self.reference
            .update(s.t, &s.reference.momentum_map, &s.ref_status);
        self.hls_contacts.update(&ContactSample {
            t: s.t,
            status: s.hls_status,
            kinetic_energy: s.hls_kinetic_energy,
            actuation_work: s.hls_actuation_work,
            external_work: s.hls_external_work,
        });
        self.ref_contacts.update(&ContactSample {
            t: s.t,
            status: s.ref_status,
            kinetic_energy: s.ref_kinetic_energy,
            actuation_work: s.ref_actuation_work,
            external_work: s.ref_external_work,
        });
        if self.hls.first.is_none() && self.reference.first.is_none() {
            self.tracking.update(s.hls, s.reference);
        }
        self.tracking_total.update(s.hls, s.reference);
    }

    /// Records the duration of one HLS step (µs).
    pub fn step_time(&mut self, us: f64) {
        if self.step_us.len() < self.step_us.capacity() {
            self.step_us.push(us);
        }
    }

    /// The current HLS momentum drift before contact.
    pub fn drift(&self) -> Pair {
        self.hls.drift
    }

    fn timing(&mut self) -> Timing {
        if self.step_us.is_empty() {
            return Timing::default();
        }
        self.step_us.sort_by(f64::total_cmp);
        let n = self.step_us.len();
        let median = if n % 2 == 1 {
            self.step_us[n / 2]
        } else {
            0.5 * (self.step_us[n / 2 - 1] + self.step_us[n / 2])
        };
        Timing {
            step_median_us: median,
            step_max_us: self.step_us[n - 1],
        }
    }

    /// The summary, with the run's identification filled in by the caller.
    #[allow(clippy::too_many_arguments)]
    pub fn summary(
        &mut self,
        scenario: &str,
        method: &str,
        steps: usize,
        seed: u64,
        limits: Limits,
        wall_time_s: f64,
    ) -> Summary {
        self.hls_contacts.finish();
        self.ref_contacts.finish();
        Summary {
            scenario: scenario.to_string(),
            method: method.to_string(),
            steps,
            dt: self.dt,
            momentum_drift_free: self.hls.drift,
            tracking_error: self.tracking,
            contact: self.hls.contact(self.dt),
            timing: self.timing(),
            seed,
            facility_momentum_drift_free: self.facility.map(|f| f.drift),
            tracking_error_total: self.tracking_total,
            reference: ReferenceSummary {
                contact: self.reference.contact(self.dt),
                momentum_drift_free: self.reference.drift,
            },
            limits,
            wall_time_s,
            faults: Vec::new(),
            links: Vec::new(),
            realtime: None,
            compensation: String::new(),
            passivity: None,
            contacts: contacts::matched(self.hls_contacts.records(), self.ref_contacts.records()),
        }
    }
}
