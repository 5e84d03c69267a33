//! Embedding the M1 step in a 1 kHz control loop, as an OBSW tooling team would.
//!
//! The "facility" here is a fixed-base LWR-4 simulated with the core's forward dynamics; in a
//! lab it is the real arm behind its torque interface. The OBSW is the user's: a joint-space
//! PD of the free-floating orbital robot. Run: `cargo run --release --example m1_loop`.

use orbhls::algorithms::aba;
use orbhls::hls::{Hls, HlsConfig, Measurement, ObswCommand, M1};
use orbhls::{model_from_urdf_file, Data, Force, Model, Motion, Root, Se3};

const DT: f64 = 1e-3;

/// The user's OBSW: a joint PD towards a goal configuration; the spacecraft is unactuated.
struct JointPd {
    goal: [f64; 7],
}

impl JointPd {
    fn command(&self, q: &[f64], qd: &[f64], tau: &mut [f64; 7]) {
        let kp = [20.0, 20.0, 8.0, 8.0, 2.0, 1.0, 0.02];
        let kd = [4.0, 4.0, 1.5, 1.5, 0.3, 0.1, 0.002];
        for i in 0..7 {
            tau[i] = kp[i] * (self.goal[i] - q[i]) - kd[i] * qd[i];
        }
    }
}

/// The user's plant: here a simulated LWR-4 (semi-implicit Euler at 0.1 ms).
struct Plant {
    model: Model,
    data: Data,
    q: [f64; 7],
    qd: [f64; 7],
}

impl Plant {
    fn apply(&mut self, tau: &[f64]) -> orbhls::Result<()> {
        for _ in 0..10 {
            aba(
                &self.model,
                &mut self.data,
                &Se3::identity(),
                &self.q,
                &self.qd,
                tau,
            )?;
            for i in 0..7 {
                self.qd[i] += 1e-4 * self.data.ddq[i];
                self.q[i] += 1e-4 * self.qd[i];
            }
        }
        Ok(())
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let assets = concat!(env!("CARGO_MANIFEST_DIR"), "/assets");
    let orbital = model_from_urdf_file(format!("{assets}/orbital_lwr4.urdf"), Root::Floating)?;
    let ogfm = model_from_urdf_file(format!("{assets}/lwr4.urdf"), Root::Fixed)?;
    // Construction allocates; the loop below does not.
    let mut hls = M1::new(&orbital, &ogfm, "tool", HlsConfig::default())?;
    let obsw = JointPd {
        goal: [-0.4, 0.9, 0.3, -0.6, -0.5, 0.3, 0.6],
    };
    let mut plant = Plant {
        data: Data::new(&ogfm),
        model: ogfm,
        q: [0.2, 0.5, -0.3, -1.2, 0.4, 0.8, -0.1],
        qd: [0.0; 7],
    };
    hls.reset(&plant.q, &plant.qd, &Se3::identity(), &Motion::zero())?;
    let mut tau_hat = [0.0; 7];
    let start = hls.state().momentum_map;
    for k in 0..3000 {
        let (q, qd) = (plant.q, plant.qd);
        let m = Measurement {
            q: &q,
            qd: &qd,
            f_e: Force::zero(),
            vehicle: None,
        };
        let state = hls.observe(&m)?;
        obsw.command(state.q.as_slice(), state.qd.as_slice(), &mut tau_hat);
        let cmd = hls.step(
            &m,
            &ObswCommand {
                tau_hat: &tau_hat,
                f_b_hat: Force::zero(),
            },
            DT,
        )?;
        plant.apply(cmd.tau.as_slice())?;
        if k % 1000 == 0 {
            let s = hls.state();
            println!(
                "t = {:.1} s  spacecraft at {:?}  |𝒥| = {:.3e}",
                k as f64 * DT,
                s.g_b.trans.as_slice(),
                s.momentum_map.to_vec6().norm()
            );
        }
    }
    let drift = (hls.state().momentum_map.to_vec6() - start.to_vec6()).norm();
    let moved = hls.spacecraft().g_b.trans.norm();
    println!("after 3 s: spacecraft moved {moved:.3e} m, momentum map changed by {drift:.1e} N s");
    if drift > 1e-9 {
        return Err(format!("momentum map drifted by {drift:e}").into());
    }
    Ok(())
}
