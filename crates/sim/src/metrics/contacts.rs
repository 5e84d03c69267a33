//! Contact fidelity, contact by contact: each contact's impulse, the energy exchanged with the
//! environment, the coefficient of restitution and the energy the loop created, for the HLS
//! run and for the reference run, the `k`-th contact of one matched with the `k`-th of the
//! other.
//!
//! A contact is an interval of control periods with an external wrench (the contact point in
//! the structure, or a scripted push); gaps of at most [`MERGE_GAP`] periods are merged into
//! it (the contact model's chatter at a light touch). The contact's values:
//!
//! - impulse `∫ F dt`, the force part of the external wrench in the lab (inertial) frame (N s),
//!   the sum over the periods in contact of the force at the period's start times `dt`;
//! - energy exchanged `∫ F_e · V_e dt`, the work of the external wrench on the robot, both at
//!   the tool frame in that frame (J; negative when the environment takes energy), integrated
//!   by the plant's integrator at its stages (a sum of the power at the periods' starts would
//!   err by `~ k v² dt²` at the onset and the end, as much as the energy a stiff contact
//!   dissipates), over the same periods as the energy created below;
//! - restitution `e = −v_n,out / v_n,in`, the normal velocity of the contact point relative to
//!   the structure at the first and at the last period with the point inside the structure;
//!   null where a push acted in the contact, where the point never entered the structure or
//!   where it was not approaching at the first period;
//! - energy created `T_after − T_before − E_exchanged − W_obsw`, with `T` the orbital robot's
//!   kinetic energy at the last period before the contact and at the period that ends it (the
//!   `MERGE_GAP + 1`-th without a wrench, `MERGE_GAP + 1` periods after the last in contact),
//!   and `W_obsw` the work of the OBSW's actuation over the same periods: the energy neither the
//!   environment nor the OBSW put in. For the reference it is zero up to the integration and
//!   quadrature errors; for the HLS it is the energy the loop (delays, model errors, the
//!   facility's limits) added (positive) or removed (negative).
//!
//! The HLS run's wrench, impulse, energy exchanged and restitution are the facility's (its true
//! external wrench and end-effector motion), its kinetic energy and actuation work those of the
//! HLS's orbital state. On the fixed-base facility, whose end-effector does not follow the
//! simulated spacecraft, the energy created thus includes the work of the external force on
//! the spacecraft's motion, which the environment never sees: small over a short impact, large
//! over a long push.

use orbhls_core::spatial::Vec3;
use serde::Serialize;

use crate::contact::ContactStatus;

/// Gaps of at most this many periods without an external wrench do not end a contact.
pub const MERGE_GAP: usize = 3;

/// Contacts recorded without allocating (more allocate once each).
const RESERVED: usize = 32;

/// One run's inputs to the contact metrics at one period.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactSample {
    /// Start of the period (s).
    pub t: f64,
    /// The environment's action on the robot at `t`.
    pub status: ContactStatus,
    /// The orbital robot's kinetic energy at `t` (J).
    pub kinetic_energy: f64,
    /// The work of the OBSW's actuation over the period that ended at `t` (J).
    pub actuation_work: f64,
    /// The work of the external wrench over the period that ended at `t` (J), by the
    /// plant's integrator.
    pub external_work: f64,
}

/// One contact of one run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct ContactRecord {
    /// Start: the first period with an external wrench (s).
    pub start_s: f64,
    /// From the first to the end of the last period with an external wrench (s).
    pub duration_s: f64,
    /// `∫ F dt`, force part, lab (inertial) frame (N s).
    pub impulse: [f64; 3],
    /// Its norm (N s).
    pub impulse_norm: f64,
    /// Work of the external wrench on the robot, `∫ F_e · V_e dt` (J).
    pub energy_exchanged: f64,
    /// `−v_n,out / v_n,in`; null for pushes (see the module documentation).
    pub restitution: Option<f64>,
    /// Normal velocity of the contact point at the first period inside the structure (m/s,
    /// negative approaching); null if it never entered.
    pub normal_velocity_in: Option<f64>,
    /// Normal velocity at the last period inside the structure (m/s).
    pub normal_velocity_out: Option<f64>,
    /// Kinetic energy of the orbital robot at the last period before the contact (J).
    pub kinetic_energy_before: f64,
    /// Kinetic energy at the period that ends the contact, the `MERGE_GAP + 1`-th without an
    /// external wrench (J): late enough for the HLS's filtered velocities to have settled.
    pub kinetic_energy_after: f64,
    /// Work of the OBSW's actuation between these two periods (J).
    pub actuation_work: f64,
    /// `T_after − T_before − energy_exchanged − actuation_work` (J).
    pub energy_created: f64,
    /// The contact point was inside the structure in this contact.
    pub touching: bool,
    /// A scripted push acted in this contact.
    pub pushing: bool,
    /// False when the run ended during the contact (the values after are those of the last
    /// period).
    pub closed: bool,
}

/// One contact of the HLS run with the matching contact of the reference run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ContactFidelity {
    /// The HLS run's contact (from the facility's true external wrench and motion, and the
    /// HLS's orbital state).
    #[serde(flatten)]
    pub hls: ContactRecord,
    /// The reference run's contact of the same rank; null if it had fewer contacts.
    pub reference: Option<ContactRecord>,
}

/// The contact of the moment, while it lasts.
#[derive(Clone, Copy, Debug, Default)]
struct Open {
    record: ContactRecord,
    impulse: Vec3,
    work: f64,
    exchanged: f64,
    last_active: f64,
    idle: usize,
}

/// The contacts of one run, sample by sample.
#[derive(Clone, Debug)]
pub struct ContactTrack {
    dt: f64,
    records: Vec<ContactRecord>,
    open: Option<Open>,
    last: ContactSample,
}

impl ContactTrack {
    /// An empty record for periods of `dt`.
    pub fn new(dt: f64) -> Self {
        Self {
            dt,
            records: Vec::with_capacity(RESERVED),
            open: None,
            last: ContactSample::default(),
        }
    }

    /// Adds the sample of one period (periods in order).
    pub fn update(&mut self, s: &ContactSample) {
        let st = &s.status;
        let active = st.active();
        if active && self.open.is_none() {
            self.open = Some(Open {
                record: ContactRecord {
                    start_s: s.t,
                    kinetic_energy_before: self.last.kinetic_energy,
                    ..ContactRecord::default()
                },
                ..Open::default()
            });
        }
        let dt = self.dt;
        let mut close = false;
        if let Some(o) = self.open.as_mut() {
            o.work += s.actuation_work;
            o.exchanged += s.external_work;
            let r = &mut o.record;
            if active {
                o.idle = 0;
                o.last_active = s.t;
                o.impulse += st.force * dt;
                r.pushing |= st.pushing;
                if st.touching {
                    r.touching = true;
                    r.normal_velocity_in.get_or_insert(st.normal_velocity);
                    r.normal_velocity_out = Some(st.normal_velocity);
                }
            } else {
                o.idle += 1;
                close = o.idle > MERGE_GAP;
            }
        }
        self.last = *s;
        if close {
            self.close(true);
        }
    }

    /// Ends the record: a contact still open closes at the last period.
    pub fn finish(&mut self) {
        if let Some(o) = self.open.as_ref() {
            let closed = o.idle > 0;
            self.close(closed);
        }
    }

    /// Closes the open contact at the last sample.
    fn close(&mut self, closed: bool) {
        let Some(o) = self.open.take() else { return };
        let mut r = o.record;
        r.kinetic_energy_after = self.last.kinetic_energy;
        r.actuation_work = o.work;
        r.energy_exchanged = o.exchanged;
        r.closed = closed;
        r.duration_s = o.last_active - r.start_s + self.dt;
        r.impulse = [o.impulse.x, o.impulse.y, o.impulse.z];
        r.impulse_norm = o.impulse.norm();
        r.restitution = match (r.pushing, r.normal_velocity_in, r.normal_velocity_out) {
            (false, Some(v_in), Some(v_out)) if v_in < 0.0 => Some(-v_out / v_in),
            _ => None,
        };
        r.energy_created = r.kinetic_energy_after
            - r.kinetic_energy_before
            - r.energy_exchanged
            - r.actuation_work;
        self.records.push(r);
    }

    /// The contacts closed so far.
    pub fn records(&self) -> &[ContactRecord] {
        &self.records
    }
}

/// The HLS run's contacts matched rank by rank with the reference's.
pub fn matched(hls: &[ContactRecord], reference: &[ContactRecord]) -> Vec<ContactFidelity> {
    hls.iter()
        .enumerate()
        .map(|(k, h)| ContactFidelity {
            hls: *h,
            reference: reference.get(k).copied(),
        })
        .collect()
}
