//! The JSON messages of the log, borrowing the run's buffers.

use nalgebra::{Rotation3, UnitQuaternion};
use orbhls_core::hls::{OrbitalState, PassivityState, VehicleMeasurement};
use orbhls_core::{Force, Motion, Se3};
use serde::Serialize;

use crate::contact::ContactStatus;
use crate::energy::EnergyBalance;
use crate::obsw::ObswOutput;
use crate::plant::{Actuation, BaseState};
use crate::sensors::Reading;

/// Everything logged for one control period.
pub struct StepRecord<'a> {
    /// Start of the period (s).
    pub t: f64,
    /// The HLS's orbital state (from `observe`).
    pub hls: &'a OrbitalState,
    /// The reference state.
    pub reference: &'a OrbitalState,
    /// The OBSW command.
    pub obsw: &'a ObswOutput,
    /// The HLS's facility command.
    pub facility: &'a Actuation,
    /// The measurements given to the HLS.
    pub measurement: &'a Reading,
    /// The facility's true external wrench at the tool (tool frame) and status.
    pub contact: (Force, ContactStatus),
    /// The reference's.
    pub ref_contact: (Force, ContactStatus),
    /// The facility's true joint positions.
    pub plant_q: &'a [f64],
    /// The facility's true joint velocities.
    pub plant_qd: &'a [f64],
    /// The vehicle's true pose and twist.
    pub plant_base: Option<BaseState>,
    /// The momentum map measured on a vehicle facility.
    pub facility_momentum: Option<Force>,
    /// The HLS's passivity observer (M1, M3).
    pub passivity: Option<PassivityState>,
    /// The energy balances of the HLS run (the facility's true contact power, the HLS's
    /// orbital state) and of the reference run.
    pub energy: (EnergyBalance, EnergyBalance),
    /// The period of the arm link, when the facility is remote.
    pub link: Option<crate::link::LinkPeriod>,
}

/// A quaternion `(x, y, z, w)`.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct Quat {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}

/// The unit quaternion of a pose's rotation.
pub fn quat(g: &Se3) -> Quat {
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(g.rot));
    Quat {
        x: q.i,
        y: q.j,
        z: q.k,
        w: q.w,
    }
}

/// A pose as position and quaternion.
#[derive(Serialize)]
pub struct Pose {
    position: [f64; 3],
    orientation: Quat,
}

fn pose(g: &Se3) -> Pose {
    Pose {
        position: [g.trans.x, g.trans.y, g.trans.z],
        orientation: quat(g),
    }
}

fn m6(m: &Motion) -> [f64; 6] {
    [m.lin.x, m.lin.y, m.lin.z, m.ang.x, m.ang.y, m.ang.z]
}

fn f6(f: &Force) -> [f64; 6] {
    [f.lin.x, f.lin.y, f.lin.z, f.ang.x, f.ang.y, f.ang.z]
}

/// `/orbital_state`, `/reference_state`.
#[derive(Serialize)]
pub struct StateMsg<'a> {
    t: f64,
    g_b: Pose,
    v_b: [f64; 6],
    mu: [f64; 6],
    momentum_map: [f64; 6],
    q: &'a [f64],
    qd: &'a [f64],
}

pub(crate) fn state(t: f64, s: &OrbitalState) -> StateMsg<'_> {
    StateMsg {
        t,
        g_b: pose(&s.g_b),
        v_b: m6(&s.v_b),
        mu: m6(&s.mu),
        momentum_map: f6(&s.momentum_map),
        q: s.q.as_slice(),
        qd: s.qd.as_slice(),
    }
}

/// `/obsw_command`.
#[derive(Serialize)]
pub struct ObswMsg<'a> {
    t: f64,
    tau_hat: &'a [f64],
    f_b_hat: [f64; 6],
}

pub(crate) fn obsw(t: f64, o: &ObswOutput) -> ObswMsg<'_> {
    ObswMsg {
        t,
        tau_hat: &o.tau_hat,
        f_b_hat: f6(&o.f_b_hat),
    }
}

/// `/facility_command`.
#[derive(Serialize)]
pub struct FacilityMsg<'a> {
    t: f64,
    tau: &'a [f64],
    vehicle_wrench: [f64; 6],
    vehicle_pose: Pose,
    vehicle_twist: [f64; 6],
}

pub(crate) fn facility(t: f64, c: &Actuation) -> FacilityMsg<'_> {
    FacilityMsg {
        t,
        tau: &c.tau,
        vehicle_wrench: f6(&c.vehicle_wrench),
        vehicle_pose: pose(&c.vehicle_pose),
        vehicle_twist: m6(&c.vehicle_twist),
    }
}

/// A vehicle's pose and twist.
#[derive(Serialize)]
pub struct VehicleMsg {
    pose: Pose,
    twist: [f64; 6],
}

fn vehicle(v: &VehicleMeasurement) -> VehicleMsg {
    VehicleMsg {
        pose: pose(&v.pose),
        twist: m6(&v.twist),
    }
}

/// `/measurement`.
#[derive(Serialize)]
pub struct MeasurementMsg<'a> {
    t: f64,
    q: &'a [f64],
    qd: &'a [f64],
    f_e: [f64; 6],
    vehicle: Option<VehicleMsg>,
}

pub(crate) fn measurement(t: f64, r: &Reading) -> MeasurementMsg<'_> {
    MeasurementMsg {
        t,
        q: &r.q,
        qd: &r.qd,
        f_e: f6(&r.f_e),
        vehicle: r.vehicle.as_ref().map(vehicle),
    }
}

/// One side's contact.
#[derive(Serialize)]
pub struct ContactSide {
    wrench: [f64; 6],
    active: bool,
    touching: bool,
    pushing: bool,
    depth: f64,
    normal_force: f64,
}

fn side(c: &(Force, ContactStatus)) -> ContactSide {
    ContactSide {
        wrench: f6(&c.0),
        active: c.1.active(),
        touching: c.1.touching,
        pushing: c.1.pushing,
        depth: c.1.depth,
        normal_force: c.1.normal_force,
    }
}

/// `/contact`.
#[derive(Serialize)]
pub struct ContactMsg {
    t: f64,
    facility: ContactSide,
    reference: ContactSide,
}

pub(crate) fn contact(r: &StepRecord) -> ContactMsg {
    ContactMsg {
        t: r.t,
        facility: side(&r.contact),
        reference: side(&r.ref_contact),
    }
}

/// One run's energy balance.
#[derive(Serialize)]
pub struct PowerSide {
    power: f64,
    energy_exchanged: f64,
    kinetic_energy: f64,
    actuation_work: f64,
    energy_created: f64,
}

fn power_side(b: &EnergyBalance) -> PowerSide {
    PowerSide {
        power: b.power,
        energy_exchanged: b.exchanged,
        kinetic_energy: b.kinetic,
        actuation_work: b.actuation,
        energy_created: b.created,
    }
}

/// `/contact/power`.
#[derive(Serialize)]
pub struct PowerMsg {
    t: f64,
    hls: PowerSide,
    reference: PowerSide,
}

pub(crate) fn power(r: &StepRecord) -> PowerMsg {
    PowerMsg {
        t: r.t,
        hls: power_side(&r.energy.0),
        reference: power_side(&r.energy.1),
    }
}

/// `/plant_state`.
#[derive(Serialize)]
pub struct PlantMsg<'a> {
    t: f64,
    q: &'a [f64],
    qd: &'a [f64],
    vehicle: Option<VehicleMsg>,
    momentum_map: Option<[f64; 6]>,
}

pub(crate) fn plant<'a>(r: &StepRecord<'a>) -> PlantMsg<'a> {
    PlantMsg {
        t: r.t,
        q: r.plant_q,
        qd: r.plant_qd,
        vehicle: r.plant_base.map(|b| {
            vehicle(&VehicleMeasurement {
                pose: b.pose,
                twist: b.twist,
            })
        }),
        momentum_map: r.facility_momentum.as_ref().map(f6),
    }
}

/// `/hls/passivity`.
#[derive(Serialize)]
pub struct PassivityMsg {
    t: f64,
    observed: f64,
    kinetic_energy: f64,
    port_work: f64,
    damping: f64,
    dissipation: f64,
    dissipated: f64,
    port_observed: f64,
    port_damping: f64,
    port_dissipated: f64,
}

pub(crate) fn passivity(t: f64, p: &PassivityState) -> PassivityMsg {
    PassivityMsg {
        t,
        observed: p.observed,
        kinetic_energy: p.kinetic_energy,
        port_work: p.port_work,
        damping: p.damping,
        dissipation: p.dissipation,
        dissipated: p.dissipated,
        port_observed: p.port_observed,
        port_damping: p.port_damping,
        port_dissipated: p.port_dissipated,
    }
}

/// `/link/arm`.
#[derive(Serialize)]
pub struct LinkMsg {
    t: f64,
    seq: u32,
    missed: bool,
    interval_us: f64,
    answer_us: f64,
}

pub(crate) fn link(t: f64, l: &crate::link::LinkPeriod) -> LinkMsg {
    LinkMsg {
        t,
        seq: l.seq,
        missed: l.missed,
        interval_us: l.interval_us,
        answer_us: l.answer_us,
    }
}
