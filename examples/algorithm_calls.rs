//! Runs one algorithm N times on the LWR-4 (fixed or floating base) over a fixed set of
//! states, for counting instructions: `benches/callgrind_algorithms.sh` runs it under
//! callgrind for two N and reports the difference per call, which excludes start-up.
//! Run: `cargo run --release --example algorithm_calls -- rnea fixed 1000`.

use std::hint::black_box;

use orbhls::algorithms::{aba, crba, frame_jacobian, rnea};
use orbhls::{model_from_urdf_file, Data, Root, Se3};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let op = args.next().unwrap_or_else(|| "rnea".into());
    let base = args.next().unwrap_or_else(|| "fixed".into());
    let calls: usize = args.next().map_or(Ok(1000), |a| a.parse())?;
    let assets = concat!(env!("CARGO_MANIFEST_DIR"), "/assets");
    let model = match base.as_str() {
        "fixed" => model_from_urdf_file(format!("{assets}/lwr4.urdf"), Root::Fixed)?,
        "floating" => model_from_urdf_file(format!("{assets}/orbital_lwr4.urdf"), Root::Floating)?,
        other => return Err(format!("base must be fixed or floating, not {other}").into()),
    };
    let mut data = Data::new(&model);
    let tool = model.frame_id("tool")?;
    let (nq, nv) = (model.nq(), model.nv());
    let states: Vec<[Vec<f64>; 3]> = (0..16)
        .map(|s| {
            let x = |k: usize, c: f64| ((s * 7 + k) as f64 * c).sin();
            [
                (0..nq).map(|k| x(k, 0.37)).collect(),
                (0..nv).map(|k| x(k, 0.71)).collect(),
                (0..nv).map(|k| x(k, 1.13)).collect(),
            ]
        })
        .collect();
    let g = Se3::identity();
    for c in 0..calls {
        let [q, v, a] = &states[c % states.len()];
        let q = black_box(q.as_slice());
        match op.as_str() {
            "rnea" => rnea(&model, &mut data, &g, q, v, a)?,
            "crba" => crba(&model, &mut data, q)?,
            "aba" => aba(&model, &mut data, &g, q, v, a)?,
            "jacobian" => frame_jacobian(&model, &mut data, q, tool)?,
            other => return Err(format!("unknown operation {other}").into()),
        }
        black_box(&data);
    }
    println!("{calls} calls of {op} ({base} base)");
    Ok(())
}
