//! Kinetic and potential energy.
//!
//! `T = ½ Σ_i V_iᵀ I_i V_i = ½ vᵀ M v`; `U = −Σ_i m_i gᵀ c_i` with `c_i` the centre of mass
//! of body `i` in the world. For a fixed base the root body (the world) is left out of `U`.

use crate::algorithms::kinematics::{poses, velocities};
use crate::algorithms::{check_q, check_v};
use crate::data::Data;
use crate::error::Result;
use crate::model::Model;
use crate::spatial::Se3;

/// Kinetic energy `½ vᵀ M(q) v`.
pub fn kinetic_energy(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> Result<f64> {
    model.check(data)?;
    check_q(model, q)?;
    check_v(model, "v", v)?;
    poses(model, data, q);
    velocities(model, data, v);
    Ok((0..model.nbodies())
        .map(|i| model.inertias()[i].kinetic_energy(&data.v[i]))
        .sum())
}

/// Gravitational potential energy, with the root at pose `base` in the world.
pub fn potential_energy(model: &Model, data: &mut Data, base: &Se3, q: &[f64]) -> Result<f64> {
    model.check(data)?;
    check_q(model, q)?;
    poses(model, data, q);
    let first = if model.is_floating() { 0 } else { 1 };
    let mut u = 0.0;
    for i in first..model.nbodies() {
        let inertia = &model.inertias()[i];
        let c = base.act_point(&data.o_m_i[i].act_point(&inertia.com()));
        u -= inertia.mass * model.gravity().dot(&c);
    }
    Ok(u)
}
