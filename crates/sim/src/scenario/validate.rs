//! Range checks of a scenario; each error names the key.

use orbhls_core::hls::Method;
use orbhls_core::model::{check_inertia, check_joint_structure};
use orbhls_core::spatial::{Mat3, Vec3};
use orbhls_core::{Model, ModelError, Se3, Spacecraft};

use crate::error::{Result, SimError};
use crate::scenario::config::*;
use crate::scenario::{build, facility_methods};

/// A failed check of `key`.
fn bad(file: &str, key: &str, what: impl std::fmt::Display) -> SimError {
    SimError::config(file, format!("`{key}` {what}"))
}

struct Checker<'a> {
    file: &'a str,
}

impl Checker<'_> {
    fn positive(&self, key: &str, x: f64) -> Result<()> {
        if x.is_finite() && x > 0.0 {
            Ok(())
        } else {
            Err(bad(self.file, key, format_args!("= {x}: must be positive")))
        }
    }
    fn non_negative(&self, key: &str, x: f64) -> Result<()> {
        if x.is_finite() && x >= 0.0 {
            Ok(())
        } else {
            Err(bad(
                self.file,
                key,
                format_args!("= {x}: must be non-negative"),
            ))
        }
    }
    fn range(&self, key: &str, x: f64, lo: f64, hi: f64) -> Result<()> {
        if x.is_finite() && x >= lo && x <= hi {
            Ok(())
        } else {
            Err(bad(
                self.file,
                key,
                format_args!("= {x}: must lie in [{lo}, {hi}]"),
            ))
        }
    }
    fn finite(&self, key: &str, x: &[f64]) -> Result<()> {
        if x.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(bad(self.file, key, "has a non-finite entry"))
        }
    }
    fn len(&self, key: &str, x: &[f64], n: usize) -> Result<()> {
        if x.len() == n {
            self.finite(key, x)
        } else {
            Err(bad(
                self.file,
                key,
                format_args!("has {} entries, the robot has {n} joints", x.len()),
            ))
        }
    }
    fn within_limits(&self, key: &str, q: &[f64], model: &Model) -> Result<()> {
        self.len(key, q, model.nq())?;
        for (i, (&x, l)) in q.iter().zip(model.limits()).enumerate() {
            if x < l.lower || x > l.upper {
                return Err(bad(
                    self.file,
                    key,
                    format_args!(
                        "[{i}] = {x}: outside the joint limits [{}, {}]",
                        l.lower, l.upper
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// Where the orbital robot comes from (the `[orbital]` table's model keys, checked).
#[derive(Clone, Debug, PartialEq)]
pub enum OrbitalSource<'a> {
    /// One URDF holding the spacecraft and the arm (`orbital.urdf`).
    Urdf(&'a str),
    /// An arm (`orbital.arm_urdf`) mounted on a spacecraft body.
    Composed {
        /// The arm's URDF.
        arm_urdf: &'a str,
        /// The spacecraft's mass properties (checked).
        spacecraft: Spacecraft,
        /// The arm's root link in the spacecraft frame.
        mount: Se3,
    },
}

/// The `[orbital]` keys of the spacecraft and its mount, in the order of `orbital_source`.
const SPACECRAFT_KEYS: [&str; 5] = ["mass", "com", "inertia", "mount_xyz", "mount_rpy"];

/// Checks the model keys of `[orbital]`: exactly one of `urdf` and `arm_urdf`; with
/// `arm_urdf`, the spacecraft's `mass`, `com` and `inertia` (physical: the errors name the
/// key) and the optional mount; with `urdf`, none of them.
pub fn orbital_source<'a>(file: &str, o: &'a OrbitalConfig) -> Result<OrbitalSource<'a>> {
    let given = [
        o.mass.is_some(),
        o.com.is_some(),
        o.inertia.is_some(),
        o.mount_xyz.is_some(),
        o.mount_rpy.is_some(),
    ];
    let arm_urdf = match (&o.urdf, &o.arm_urdf) {
        (Some(_), Some(_)) => {
            return Err(bad(
                file,
                "orbital.urdf",
                "and `orbital.arm_urdf` are both given: give one, the orbital robot's URDF or \
                 the arm's with the spacecraft's `mass`, `com` and `inertia`",
            ))
        }
        (None, None) => {
            return Err(SimError::config(
                file,
                "`orbital.urdf` or `orbital.arm_urdf` is needed: the orbital robot's URDF, or \
                 the arm's with the spacecraft's `mass`, `com` and `inertia`",
            ))
        }
        (Some(urdf), None) => {
            if let Some(i) = given.iter().position(|&g| g) {
                return Err(bad(
                    file,
                    &format!("orbital.{}", SPACECRAFT_KEYS[i]),
                    "is given with `orbital.urdf`: the spacecraft's mass properties and mount \
                     go with `orbital.arm_urdf`",
                ));
            }
            return Ok(OrbitalSource::Urdf(urdf));
        }
        (None, Some(arm)) => arm,
    };
    if let Some(i) = given[..3].iter().position(|&g| !g) {
        return Err(bad(
            file,
            &format!("orbital.{}", SPACECRAFT_KEYS[i]),
            "is missing: `orbital.arm_urdf` needs the spacecraft's `mass`, `com` and `inertia`",
        ));
    }
    let k = Checker { file };
    let (xyz, rpy) = (
        o.mount_xyz.unwrap_or_default(),
        o.mount_rpy.unwrap_or_default(),
    );
    k.finite("orbital.mount_xyz", &xyz)?;
    k.finite("orbital.mount_rpy", &rpy)?;
    let rows = o.inertia.unwrap_or_default();
    let spacecraft = Spacecraft::new(
        o.mass.unwrap_or_default(),
        Vec3::from(o.com.unwrap_or_default()),
        Mat3::from_fn(|i, j| rows[i][j]),
    );
    spacecraft.check().map_err(|e| spacecraft_err(file, e))?;
    Ok(OrbitalSource::Composed {
        arm_urdf,
        spacecraft,
        mount: Se3::from_xyz_rpy(xyz, rpy),
    })
}

/// A composition error, named by the key it comes from.
pub fn spacecraft_err(file: &str, e: ModelError) -> SimError {
    match e {
        ModelError::InvalidSpacecraft { field, reason } => {
            let key = match field {
                "mount" => "orbital.mount_rpy".to_string(),
                f => format!("orbital.{f}"),
            };
            bad(file, &key, format_args!("is invalid: {reason}"))
        }
        e => bad(
            file,
            "orbital.arm_urdf",
            format_args!("cannot be mounted: {e}"),
        ),
    }
}

/// Checks every key of `c` against the loaded models.
pub fn check(file: &str, c: &ScenarioConfig, orbital: &Model, facility: &Model) -> Result<()> {
    let k = Checker { file };
    k.positive("duration", c.duration)?;
    k.range("dt", c.dt, 1e-5, 0.1)?;
    k.range("substeps", c.substeps as f64, 1.0, 100.0)?;
    k.range("tolerance", c.tolerance, 1e-12, 1e-3)?;
    // The run preallocates per period: bound the count (1e8 periods, a day at 1 kHz).
    if c.duration / c.dt > 1e8 {
        return Err(bad(
            file,
            "duration",
            format_args!(
                "= {}: more than 1e8 control periods of dt = {}",
                c.duration, c.dt
            ),
        ));
    }
    // Theorem 1's joint-space map needs the orbital arm's joints (count, tree, kinds, axes),
    // not its links.
    check_joint_structure(orbital, facility).map_err(|e| {
        bad(
            file,
            "facility.arm_urdf",
            format_args!("does not have the orbital arm's joint structure: {e}"),
        )
    })?;
    for (key, m) in [
        ("orbital.ee_frame", orbital),
        ("orbital.ee_frame", facility),
    ] {
        m.frame_id(&c.orbital.ee_frame)
            .map_err(|e| bad(file, key, format_args!("= {:?}: {e}", c.orbital.ee_frame)))?;
    }
    k.within_limits("orbital.q0", &c.orbital.q0, facility)?;
    if let Some(qd0) = &c.orbital.qd0 {
        k.len("orbital.qd0", qd0, facility.nq())?;
    }
    k.finite("orbital.base_xyz", &c.orbital.base_xyz)?;
    k.finite("orbital.base_rpy", &c.orbital.base_rpy)?;
    k.finite("orbital.base_twist", &c.orbital.base_twist)?;
    facility_keys(&k, c, facility.nq())?;
    hls_and_sensors(&k, c)?;
    contact_keys(&k, c)?;
    safety_keys(&k, c, facility.nq())?;
    obsw_keys(&k, c, facility)
}

/// The `[safety]` table and the `[[fault]]` injections.
fn safety_keys(k: &Checker, c: &ScenarioConfig, n: usize) -> Result<()> {
    if !c.safety.damping.is_empty() {
        k.len("safety.damping", &c.safety.damping, n)?;
    }
    if c.dt > c.safety.max_period {
        return Err(bad(
            k.file,
            "safety.max_period",
            format_args!(
                "= {} s is shorter than the control period dt = {} s",
                c.safety.max_period, c.dt
            ),
        ));
    }
    c.safety
        .check(n)
        .map_err(|e| bad(k.file, "safety", format_args!("is invalid: {e}")))?;
    for (i, f) in c.faults.iter().enumerate() {
        fault_keys(k, c, &format!("fault[{i}]"), f, n)?;
    }
    Ok(())
}

/// One `[[fault]]` entry under `key`.
fn fault_keys(
    k: &Checker,
    c: &ScenarioConfig,
    key: &str,
    f: &FaultInjection,
    n: usize,
) -> Result<()> {
    k.range(&format!("{key}.t"), f.t, 0.0, c.duration)?;
    k.finite(&format!("{key}.value"), &[f.value])?;
    if f.kind.uses_joint() && f.joint >= n {
        return Err(bad(
            k.file,
            &format!("{key}.joint"),
            format_args!("= {}: the robot has {n} joints", f.joint),
        ));
    }
    let axes = f.kind.axes();
    if axes > 0 && f.axis >= axes {
        return Err(bad(
            k.file,
            &format!("{key}.axis"),
            format_args!("= {}: must be below {axes} for this kind", f.axis),
        ));
    }
    if f.kind.needs_vehicle() && c.facility.kind == FacilityKind::FixedBase {
        return Err(bad(
            k.file,
            &format!("{key}.kind"),
            "corrupts a vehicle measurement: it needs a vehicle facility",
        ));
    }
    if f.kind == FaultKind::LatePeriod {
        k.positive(&format!("{key}.value"), f.value)?;
    }
    Ok(())
}

fn facility_keys(k: &Checker, c: &ScenarioConfig, n: usize) -> Result<()> {
    let f = &c.facility;
    k.range("facility.errors.mass", f.errors.mass, 0.0, 0.5)?;
    k.range("facility.errors.com", f.errors.com, 0.0, 0.5)?;
    k.range("facility.errors.inertia", f.errors.inertia, 0.0, 0.5)?;
    k.range("facility.errors.gravity", f.errors.gravity, -0.5, 0.5)?;
    k.len("facility.friction.viscous", &f.friction.viscous, n)?;
    k.len("facility.friction.coulomb", &f.friction.coulomb, n)?;
    for (key, v) in [
        ("facility.friction.viscous", &f.friction.viscous),
        ("facility.friction.coulomb", &f.friction.coulomb),
    ] {
        for x in v.iter() {
            k.non_negative(key, *x)?;
        }
    }
    k.positive("facility.friction.velocity", f.friction.velocity)?;
    let v = &f.vehicle;
    k.positive("facility.vehicle.bandwidth_hz", v.bandwidth_hz)?;
    k.positive("facility.vehicle.damping", v.damping)?;
    k.positive("facility.vehicle.interface_hz", v.interface_hz)?;
    k.range(
        "facility.vehicle.delay_cycles",
        v.delay_cycles as f64,
        0.0,
        1000.0,
    )?;
    k.positive("facility.vehicle.max_linear_speed", v.max_linear_speed)?;
    k.positive("facility.vehicle.max_angular_speed", v.max_angular_speed)?;
    for i in 0..3 {
        if v.workspace_min[i] >= v.workspace_max[i] || v.workspace_min[i].is_nan() {
            return Err(bad(
                k.file,
                "facility.vehicle.workspace_min",
                "must lie below workspace_max on every axis",
            ));
        }
    }
    if f.kind == FacilityKind::AdmittanceVehicle {
        let p = c.orbital.base_xyz;
        if (0..3).any(|i| p[i] < v.workspace_min[i] || p[i] > v.workspace_max[i]) {
            return Err(bad(
                k.file,
                "orbital.base_xyz",
                "lies outside the vehicle's workspace box",
            ));
        }
    }
    let b = &f.vehicle_body;
    k.positive("facility.vehicle_body.mass", b.mass)?;
    check_inertia("vehicle_body", &build::body_inertia(b), true)
        .map_err(|e| bad(k.file, "facility.vehicle_body.inertia", e))
}

fn hls_and_sensors(k: &Checker, c: &ScenarioConfig) -> Result<()> {
    k.positive("hls.p1_cutoff_hz", c.hls.p1_cutoff_hz)?;
    k.non_negative("hls.limit_tolerance", c.hls.limit_tolerance)?;
    let s = &c.sensors;
    k.non_negative("sensors.encoder_resolution", s.encoder_resolution)?;
    k.non_negative("sensors.encoder_noise", s.encoder_noise)?;
    k.positive("sensors.velocity_cutoff_hz", s.velocity_cutoff_hz)?;
    k.non_negative("sensors.ft_force_noise", s.ft_force_noise)?;
    k.non_negative("sensors.ft_torque_noise", s.ft_torque_noise)?;
    k.finite("sensors.ft_force_bias", &s.ft_force_bias)?;
    k.finite("sensors.ft_torque_bias", &s.ft_torque_bias)?;
    k.non_negative("sensors.ft_force_threshold", s.ft_force_threshold)?;
    k.non_negative("sensors.ft_torque_threshold", s.ft_torque_threshold)?;
    k.positive("sensors.vehicle_twist_cutoff_hz", s.vehicle_twist_cutoff_hz)?;
    k.range(
        "sensors.measurement_delay",
        s.measurement_delay as f64,
        0.0,
        1000.0,
    )?;
    k.range("sensors.command_delay", s.command_delay as f64, 0.0, 1000.0)
}

fn contact_keys(k: &Checker, c: &ScenarioConfig) -> Result<()> {
    let ct = &c.contact;
    k.non_negative("contact.stiffness", ct.stiffness)?;
    k.non_negative("contact.damping", ct.damping)?;
    k.non_negative("contact.friction", ct.friction)?;
    k.positive("contact.slip_velocity", ct.slip_velocity)?;
    k.finite("contact.tool_point", &ct.tool_point)?;
    match ct.structure {
        StructureKind::None => {}
        StructureKind::Plane => {
            k.finite("contact.point", &ct.point)?;
            let n = ct.normal;
            let norm = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            if norm.is_nan() || norm <= 1e-9 {
                return Err(bad(k.file, "contact.normal", "must be a non-zero vector"));
            }
        }
        StructureKind::Box => {
            k.finite("contact.center", &ct.center)?;
            k.finite("contact.rpy", &ct.rpy)?;
            for x in ct.half_extents {
                k.positive("contact.half_extents", x)?;
            }
        }
    }
    if ct.structure != StructureKind::None && c.facility.kind == FacilityKind::FixedBase {
        return Err(bad(
            k.file,
            "contact.structure",
            "is not available on a fixed base: with the spacecraft simulated in software, a \
             lab-fixed structure cannot stand for an inertial one; script pushes instead",
        ));
    }
    for (i, p) in c.pushes.iter().enumerate() {
        k.non_negative(&format!("push[{i}].start"), p.start)?;
        k.positive(&format!("push[{i}].duration"), p.duration)?;
        k.finite(&format!("push[{i}].force"), &p.force)?;
        k.finite(&format!("push[{i}].torque"), &p.torque)?;
    }
    Ok(())
}

fn obsw_keys(k: &Checker, c: &ScenarioConfig, model: &Model) -> Result<()> {
    match &c.obsw {
        ObswConfig::JointPd(j) => {
            k.within_limits("obsw.q_goal", &j.q_goal, model)?;
            k.non_negative("obsw.t_start", j.t_start)?;
            k.positive("obsw.duration", j.duration)?;
            k.positive("obsw.bandwidth_hz", j.bandwidth_hz)?;
            k.positive("obsw.damping", j.damping)?;
            if let Some(kp) = &j.kp {
                k.len("obsw.kp", kp, model.nq())?;
            }
            if let Some(kd) = &j.kd {
                k.len("obsw.kd", kd, model.nq())?;
            }
            Ok(())
        }
        ObswConfig::CartesianPd(x) | ObswConfig::FullyActuated(x) => {
            k.finite("obsw.offset", &x.offset)?;
            k.non_negative("obsw.t_start", x.t_start)?;
            k.positive("obsw.duration", x.duration)?;
            k.positive("obsw.translation_hz", x.translation_hz)?;
            k.positive("obsw.rotation_hz", x.rotation_hz)?;
            k.positive("obsw.damping", x.damping)?;
            k.positive("obsw.posture_hz", x.posture_hz)?;
            k.positive("obsw.max_mass", x.max_mass)?;
            k.positive("obsw.max_inertia", x.max_inertia)?;
            k.positive("obsw.base_hz", x.base_hz)?;
            k.positive("obsw.base_damping", x.base_damping)
        }
    }
}

/// The valid methods and the default one.
pub fn methods(file: &str, c: &ScenarioConfig) -> Result<(Vec<Method>, Method)> {
    let supported = facility_methods(c.facility.kind);
    let parse = |key: &str, s: &str| -> Result<Method> {
        let m = Method::parse(s).ok_or_else(|| {
            bad(
                file,
                key,
                format_args!("= {s:?}: not a method (m1, m2, m3, p0, p1)"),
            )
        })?;
        if supported.contains(&m) {
            Ok(m)
        } else {
            Err(bad(
                file,
                key,
                format_args!("= {s:?}: not available on a {:?} facility", c.facility.kind),
            ))
        }
    };
    let methods = match &c.methods {
        Some(list) if list.is_empty() => return Err(bad(file, "methods", "is empty")),
        Some(list) => list
            .iter()
            .map(|s| parse("methods", s))
            .collect::<Result<Vec<_>>>()?,
        None => supported.to_vec(),
    };
    let default = match &c.method {
        Some(s) => {
            let m = parse("method", s)?;
            if !methods.contains(&m) {
                return Err(bad(
                    file,
                    "method",
                    format_args!("= {s:?}: not listed in `methods`"),
                ));
            }
            m
        }
        None => methods[0],
    };
    Ok((methods, default))
}
