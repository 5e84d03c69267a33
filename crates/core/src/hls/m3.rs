//! M3: a position-controlled (admittance) vehicle carries the arm (paper Sec. V-B3, Fig. 6).
//!
//! With the admittance's virtual inertia chosen as `M̂_b`, eq. (16) in (9) reduces to the
//! orbital robot's own Euler-Poincaré equation (5): the HLS integrates `(g_b, 𝒥)` from (5) and
//! (8) exactly as M1 and commands `(g_b, V_b)` to the vehicle. The arm torques follow
//! Theorem 1 (eq. 11, i = 2) in its inverse-dynamics form: the bottom rows of the
//! vehicle-manipulator's inverse dynamics at the measured vehicle motion and the orbital
//! robot's accelerations, minus `J̄ᵀ F_e`. With identical arms this is the paper's
//! `τ_2 = −τ_2d + τ̂` (`docs/method.md`, § Modalities and baselines).

use crate::error::{Error, Result};
use crate::hls::compensation::Compensator;
use crate::hls::facility::VehicleFacility;
use crate::hls::spacecraft::MomentumSpacecraft;
use crate::hls::{
    orbital_robot, CheckedMeasurement, CheckedPeriod, CheckedReset, FacilityCommand, Hls,
    HlsConfig, Method, OrbitalState, PassivityState, Validator,
};
use crate::integrate::{integrate_momentum_map, SpacecraftState};
use crate::lp::LpData;
use crate::model::Model;
use crate::spatial::{exp_se3, Force};
use crate::validate::check_facility_command;

/// The M3 modality.
#[derive(Clone, Debug)]
pub struct M3 {
    sim: MomentumSpacecraft,
    facility: VehicleFacility,
    validator: Validator,
    comp: Compensator,
    /// The set-point lead (s): the vehicle's known set-point delay under prediction.
    lead: f64,
    cmd: FacilityCommand,
}

impl M3 {
    /// An M3 HLS of `orbital` on the vehicle-manipulator `vm` (a floating model whose root is
    /// the vehicle flange `{B}` carrying the arm), with the F/T wrench at `ee_frame`.
    pub fn new(orbital: &Model, vm: &Model, ee_frame: &str, config: HlsConfig) -> Result<Self> {
        config.check()?;
        let facility = VehicleFacility::new(
            vm,
            orbital,
            ee_frame,
            "the M3 facility (vehicle-manipulator)",
        )?;
        let orb = orbital_robot(orbital, vm, ee_frame)?;
        Ok(Self {
            validator: config.validator(vm, true),
            facility,
            comp: Compensator::new(orb.nq(), &config),
            lead: if config.compensation.predicts() {
                config.vehicle_delay
            } else {
                0.0
            },
            cmd: FacilityCommand::new(orb.nq()),
            sim: MomentumSpacecraft::new(orb),
        })
    }

    /// The simulated spacecraft state `(g_b, 𝒥)` (already advanced by the last step).
    pub fn spacecraft(&self) -> &SpacecraftState {
        &self.sim.state
    }
}

impl Hls for M3 {
    fn method(&self) -> Method {
        Method::M3
    }

    fn validator(&self) -> &Validator {
        &self.validator
    }

    fn state(&self) -> &OrbitalState {
        self.sim.orb.state()
    }

    fn last_configuration(&self) -> Option<(&[f64], &LpData)> {
        self.sim.orb.last_configuration()
    }

    fn passivity(&self) -> Option<&PassivityState> {
        Some(self.comp.passivity.state())
    }

    fn reset_checked(&mut self, r: CheckedReset<'_>) -> Result<()> {
        self.sim.reset(&r)?;
        self.comp.reset();
        self.cmd.vehicle_pose = *r.g_b;
        self.cmd.vehicle_twist = *r.v_b;
        Ok(())
    }

    fn observe_checked(&mut self, m: CheckedMeasurement<'_>) -> Result<&OrbitalState> {
        let m = self.comp.predictor.measurement(m.get());
        self.sim.at(&m)?;
        Ok(self.sim.orb.state())
    }

    /// The arm torques at the orbital robot's accelerations; the spacecraft advanced by `dt`
    /// gives the vehicle's set-points, sent ahead by the known set-point delay `d` under
    /// prediction: `g_b exp(d V + ½ d² V̇_b)`, `V + d V̇_b`, with `V = V_b + dt V̇_b`.
    fn step_checked(&mut self, p: CheckedPeriod<'_>) -> Result<&FacilityCommand> {
        let (c, dt) = (p.command(), p.dt());
        let m = self.comp.predictor.measurement(p.measurement().get());
        let vehicle = m.vehicle.ok_or(Error::Missing("vehicle pose and twist"))?;
        let g_b = self.sim.state.g_b;
        let orb = self
            .sim
            .at(&m)?
            .accelerations(c.tau_hat, &c.f_b_hat, &m.f_e)?;
        self.comp.passivity.update(&orb, m.q, m.qd, dt);
        let f_d = self
            .comp
            .passivity
            .vehicle_port(&orb, &g_b, &vehicle.pose, dt);
        let (qdd, vdot_b) = (self.comp.passivity.qdd(), self.comp.passivity.vdot_b());
        let mut unused = Force::zero();
        self.facility.inverse_dynamics(
            &m,
            &vehicle,
            &vdot_b,
            qdd,
            &mut unused,
            self.cmd.tau.as_mut_slice(),
        )?;
        let (v_b, w_b) = (orb.lp().v_b, orb.base_wrench(&c.f_b_hat) + f_d);
        let mut next = self.sim.state;
        integrate_momentum_map(&mut next, &v_b, &w_b, dt);
        let (d, v_next) = (self.lead, v_b + vdot_b * dt);
        self.cmd.vehicle_pose = if d > 0.0 {
            next.g_b
                .compose(&exp_se3(&(v_next * d + vdot_b * (0.5 * d * d))))
        } else {
            next.g_b
        };
        self.cmd.vehicle_twist = v_next + vdot_b * d;
        check_facility_command(&self.cmd)?;
        self.sim.state = next;
        self.comp.passivity.commit(m.q, c, dt);
        self.comp.predictor.record(self.comp.passivity.qdd(), dt);
        Ok(&self.cmd)
    }
}
