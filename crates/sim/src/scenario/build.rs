//! Builds the parts of a run from a checked [`Scenario`]: the true plant, the environment,
//! the sensors, the OBSW and the HLS.

use nalgebra::DMatrix;
use orbhls_core::hls::{Baseline, BaselineKind, Hls, Method, M1, M2, M3};
use orbhls_core::spatial::{Mat3, Vec3};
use orbhls_core::{Inertia, Model, Motion, OrbitalRobot, Se3};

use crate::contact::{ContactModel, Environment, Profile, Push, Structure};
use crate::obsw::{CartesianGains, CartesianPd, FullyActuated, JointPd, Obsw, Shaping};
use crate::plant::{
    perturbed, AdmittanceVehicle, Arm, FixedBase, Friction, ImpedanceVehicle, ModelErrors, Plant,
    ServoParams,
};
use crate::scenario::config::*;
use crate::scenario::Scenario;
use crate::sensors::{EncoderParams, FtParams, SensorParams};

fn v3(x: [f64; 3]) -> Vec3 {
    Vec3::new(x[0], x[1], x[2])
}

/// The inertia of a body given by mass, centre of mass and principal inertias.
pub fn body_inertia(b: &BodyConfig) -> Inertia {
    Inertia::from_com(b.mass, v3(b.com), Mat3::from_diagonal(&v3(b.inertia)))
}

/// The initial pose and body twist of `{B}`.
pub fn initial_base(c: &ScenarioConfig) -> (Se3, Motion) {
    let o = &c.orbital;
    (
        Se3::from_xyz_rpy(o.base_xyz, o.base_rpy),
        Motion::from_slice(&o.base_twist),
    )
}

/// The initial joint velocities.
pub fn initial_qd(c: &ScenarioConfig) -> Vec<f64> {
    c.orbital
        .qd0
        .clone()
        .unwrap_or_else(|| vec![0.0; c.orbital.q0.len()])
}

/// The structure, contact model and pushes.
pub fn environment(c: &ScenarioConfig) -> Environment {
    let ct = &c.contact;
    let structure = match ct.structure {
        StructureKind::None => Structure::None,
        StructureKind::Plane => Structure::Plane {
            point: v3(ct.point),
            normal: v3(ct.normal).normalize(),
        },
        StructureKind::Box => Structure::Box {
            pose: Se3::from_xyz_rpy(ct.center, ct.rpy),
            half: v3(ct.half_extents),
        },
    };
    let pushes = c
        .pushes
        .iter()
        .map(|p| Push {
            start: p.start,
            duration: p.duration,
            peak: orbhls_core::Force::new(v3(p.force), v3(p.torque)),
            profile: match p.profile {
                ProfileConfig::HalfSine => Profile::HalfSine,
                ProfileConfig::Constant => Profile::Constant,
            },
        })
        .collect();
    Environment {
        structure,
        contact: ContactModel {
            stiffness: ct.stiffness,
            damping: ct.damping,
            friction: ct.friction,
            slip_velocity: ct.slip_velocity,
            point: v3(ct.tool_point),
        },
        pushes,
    }
}

/// The sensor parameters.
pub fn sensor_params(c: &ScenarioConfig) -> SensorParams {
    let s = &c.sensors;
    SensorParams {
        encoder: EncoderParams {
            resolution: s.encoder_resolution,
            noise: s.encoder_noise,
        },
        velocity_cutoff_hz: s.velocity_cutoff_hz,
        ft: FtParams {
            force_noise: s.ft_force_noise,
            torque_noise: s.ft_torque_noise,
            force_bias: v3(s.ft_force_bias),
            torque_bias: v3(s.ft_torque_bias),
            tare_samples: s.ft_tare_samples,
            force_threshold: s.ft_force_threshold,
            torque_threshold: s.ft_torque_threshold,
        },
        vehicle_twist_cutoff_hz: s.vehicle_twist_cutoff_hz,
    }
}

/// The diagonal of the orbital robot's reduced inertia at `q`.
pub fn reduced_inertia_diagonal(
    orbital: &Model,
    ee: &str,
    q: &[f64],
) -> orbhls_core::Result<Vec<f64>> {
    let mut robot = OrbitalRobot::new(orbital, ee)?;
    let c = robot.configure(q)?;
    let lambda_q = &c.lp().lambda_q();
    Ok((0..lambda_q.nrows()).map(|i| lambda_q[(i, i)]).collect())
}

/// The joint PD's gain matrices `(K_p, K_d)` in effect at the joints `q`: shaped by the
/// reduced inertia (`obsw.gains`: in full at `q`, in full at `orbital.q0`, or its diagonal at
/// `orbital.q0`); an explicit `kp` or `kd` makes them constant, replacing its matrix by a
/// diagonal one and shaping the other at `orbital.q0`.
pub fn joint_pd_gains(
    s: &Scenario,
    j: &JointPdConfig,
    q: &[f64],
) -> orbhls_core::Result<(DMatrix<f64>, DMatrix<f64>)> {
    let c = &s.config;
    let shaping = Shaping {
        bandwidth_hz: j.bandwidth_hz,
        damping: j.damping,
    };
    let scheduled = j.gains == GainShaping::Full && j.kp.is_none() && j.kd.is_none();
    let at = if scheduled { q } else { &c.orbital.q0 };
    let mut robot = OrbitalRobot::new(&s.orbital, &c.orbital.ee_frame)?;
    let lambda_q = robot.configure(at)?.lp().lambda_q().clone();
    let (kp, kd) = match j.gains {
        GainShaping::Full | GainShaping::FullAtStart => {
            JointPd::shaped_gain_matrices(&lambda_q, &shaping)
        }
        GainShaping::Diagonal => {
            let diag: Vec<f64> = lambda_q.diagonal().iter().copied().collect();
            let (kp, kd) = JointPd::shaped_gains(&diag, &shaping);
            (diagonal(&kp), diagonal(&kd))
        }
    };
    Ok((
        j.kp.as_deref().map(diagonal).unwrap_or(kp),
        j.kd.as_deref().map(diagonal).unwrap_or(kd),
    ))
}

fn diagonal(k: &[f64]) -> DMatrix<f64> {
    DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(k))
}

/// A fresh OBSW instance (one for the HLS run, one for the reference).
pub fn obsw(s: &Scenario) -> orbhls_core::Result<Box<dyn Obsw>> {
    let c = &s.config;
    let (q0, ee) = (&c.orbital.q0, c.orbital.ee_frame.as_str());
    let (g_b0, _) = initial_base(c);
    Ok(match &c.obsw {
        ObswConfig::JointPd(j)
            if j.gains == GainShaping::Full && j.kp.is_none() && j.kd.is_none() =>
        {
            Box::new(JointPd::scheduled(
                &s.orbital,
                ee,
                q0,
                &j.q_goal,
                j.t_start,
                j.duration,
                Shaping {
                    bandwidth_hz: j.bandwidth_hz,
                    damping: j.damping,
                },
            )?)
        }
        ObswConfig::JointPd(j) => {
            let (kp, kd) = joint_pd_gains(s, j, q0)?;
            Box::new(JointPd::with_matrices(
                q0, &j.q_goal, j.t_start, j.duration, kp, kd,
            ))
        }
        ObswConfig::CartesianPd(x) => Box::new(CartesianPd::new(
            &s.orbital,
            ee,
            q0,
            &g_b0,
            v3(x.offset),
            x.t_start,
            x.duration,
            gains(x),
        )?),
        ObswConfig::FullyActuated(x) => Box::new(FullyActuated::new(
            &s.orbital,
            ee,
            q0,
            &g_b0,
            v3(x.offset),
            x.t_start,
            x.duration,
            gains(x),
            Shaping {
                bandwidth_hz: x.base_hz,
                damping: x.base_damping,
            },
        )?),
    })
}

fn gains(x: &CartesianConfig) -> CartesianGains {
    let sh = |bandwidth_hz| Shaping {
        bandwidth_hz,
        damping: x.damping,
    };
    CartesianGains {
        translation: sh(x.translation_hz),
        rotation: sh(x.rotation_hz),
        posture: sh(x.posture_hz),
        max_mass: x.max_mass,
        max_inertia: x.max_inertia,
    }
}

/// The model errors of the true arm.
pub fn model_errors(c: &ScenarioConfig) -> ModelErrors {
    let e = &c.facility.errors;
    ModelErrors {
        mass: e.mass,
        com: e.com,
        inertia: e.inertia,
        gravity: e.gravity,
    }
}

/// The true facility arm: the HLS's model perturbed; for the impedance vehicle the vehicle
/// body's mass and inertia are off by the same relative amounts.
pub fn true_arm(s: &Scenario) -> orbhls_core::Result<Arm> {
    let c = &s.config;
    let errors = model_errors(c);
    let mut model = perturbed(&s.facility, &errors)?;
    if c.facility.kind == FacilityKind::ImpedanceVehicle {
        let nominal = body_inertia(&c.facility.vehicle_body);
        let b = &c.facility.vehicle_body;
        let scaled = Inertia::from_com(
            b.mass * (1.0 + errors.mass),
            v3(b.com),
            Mat3::from_diagonal(&v3(b.inertia)) * (1.0 + errors.inertia),
        );
        let r = model.inertias()[0];
        let mut e = model.edit();
        e.set_inertia(
            0,
            Inertia {
                mass: r.mass - nominal.mass + scaled.mass,
                h: r.h - nominal.h + scaled.h,
                i_o: r.i_o - nominal.i_o + scaled.i_o,
            },
        )?;
        model = e.build()?;
    }
    let f = &c.facility.friction;
    let friction = Friction {
        viscous: f.viscous.clone(),
        coulomb: f.coulomb.clone(),
        velocity: f.velocity,
    };
    let tool = model.frame_id(&c.orbital.ee_frame)?;
    Ok(Arm::new(model, tool, friction))
}

/// The vehicle's servo parameters.
pub fn servo_params(c: &ScenarioConfig) -> ServoParams {
    let v = &c.facility.vehicle;
    ServoParams {
        bandwidth_hz: v.bandwidth_hz,
        damping: v.damping,
        interface_period: 1.0 / v.interface_hz,
        delay_cycles: v.delay_cycles,
        workspace_min: v3(v.workspace_min),
        workspace_max: v3(v.workspace_max),
        max_linear_speed: v.max_linear_speed,
        max_angular_speed: v.max_angular_speed,
    }
}

/// The true plant at the initial state.
pub fn plant(s: &Scenario) -> orbhls_core::Result<Box<dyn Plant>> {
    let c = &s.config;
    let arm = true_arm(s)?;
    let (q0, qd0) = (&c.orbital.q0, initial_qd(c));
    let (g_b0, v_b0) = initial_base(c);
    Ok(match c.facility.kind {
        FacilityKind::FixedBase => Box::new(FixedBase::new(arm, q0, &qd0, c.scheme())),
        FacilityKind::AdmittanceVehicle => Box::new(AdmittanceVehicle::new(
            arm,
            servo_params(c),
            g_b0,
            q0,
            &qd0,
            c.scheme(),
        )),
        FacilityKind::ImpedanceVehicle => Box::new(ImpedanceVehicle::new(
            arm,
            g_b0,
            &v_b0,
            q0,
            &qd0,
            c.scheme(),
        )),
    })
}

/// The HLS of `method` (checked valid for the scenario by the caller).
pub fn hls(s: &Scenario, method: Method) -> orbhls_core::Result<Box<dyn Hls>> {
    let c = &s.config;
    let (o, f, ee) = (&s.orbital, &s.facility, c.orbital.ee_frame.as_str());
    let cfg = c.hls;
    let vehicle = c.facility.kind != FacilityKind::FixedBase;
    Ok(match method {
        Method::M1 => Box::new(M1::new(o, f, ee, cfg)?),
        Method::M2 => Box::new(M2::new(o, f, ee, cfg)?),
        Method::M3 => Box::new(M3::new(o, f, ee, cfg)?),
        Method::P0 => Box::new(Baseline::new(BaselineKind::P0, o, f, ee, cfg)?),
        Method::P1 if vehicle => Box::new(Baseline::on_vehicle(BaselineKind::P1, o, f, ee, cfg)?),
        Method::P1 => Box::new(Baseline::new(BaselineKind::P1, o, f, ee, cfg)?),
    })
}
