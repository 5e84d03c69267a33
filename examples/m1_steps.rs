//! Runs N periods of the M1 step (observe + step) on the LWR-4, the joint positions
//! alternating between two nearby measurements so that every period decouples anew as on a
//! facility (an unchanged `q` would be served from the last configuration), for counting
//! instructions: `benches/callgrind_m1.sh` runs it under callgrind for two N and
//! reports the difference per period, which excludes start-up and model loading.
//! A second argument selects the delay compensation (`none`, `prediction`, `passivity`,
//! `both`; over a loop delay of 5 periods), for its added cost per period.
//! Run: `cargo run --release --example m1_steps -- 1000 [both]`.

use std::hint::black_box;

use orbhls::hls::{Compensation, Hls, HlsConfig, Measurement, ObswCommand, M1};
use orbhls::spatial::Vec3;
use orbhls::{model_from_urdf_file, Force, Motion, Root, Se3};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let periods: usize = std::env::args().nth(1).map_or(Ok(1000), |a| a.parse())?;
    let assets = concat!(env!("CARGO_MANIFEST_DIR"), "/assets");
    let orbital = model_from_urdf_file(format!("{assets}/orbital_lwr4.urdf"), Root::Floating)?;
    let ogfm = model_from_urdf_file(format!("{assets}/lwr4.urdf"), Root::Fixed)?;
    let compensation = match std::env::args().nth(2) {
        Some(name) => Compensation::parse(&name).ok_or("unknown compensation")?,
        None => Compensation::None,
    };
    let config = HlsConfig {
        compensation,
        loop_delay: 5,
        ..HlsConfig::default()
    };
    let mut hls = M1::new(&orbital, &ogfm, "tool", config)?;
    let q = [0.2, 0.5, -0.3, -1.2, 0.4, 0.8, -0.1];
    let q_next = [0.2001, 0.5, -0.3, -1.2, 0.4, 0.8, -0.1];
    let qd = [0.1, -0.2, 0.3, 0.1, -0.1, 0.2, 0.05];
    let tau = [0.5; 7];
    hls.reset(&q, &qd, &Se3::identity(), &Motion::zero())?;
    let f_e = Force::new(Vec3::new(1.0, 2.0, 3.0), Vec3::zeros());
    for k in 0..periods {
        let m = Measurement {
            q: black_box([&q, &q_next][k % 2]),
            qd: black_box(&qd),
            f_e,
            vehicle: None,
        };
        hls.observe(&m)?;
        black_box(hls.step(
            &m,
            &ObswCommand {
                tau_hat: &tau,
                f_b_hat: Force::zero(),
            },
            1e-3,
        )?);
    }
    println!(
        "{periods} M1 periods, spacecraft at {:?}",
        hls.spacecraft().g_b.trans.as_slice()
    );
    Ok(())
}
