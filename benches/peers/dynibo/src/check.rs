//! Cross-check against orbhls before anything is timed: every operation, on every state, is
//! converted to orbhls's conventions and compared with the reference file that the orbhls
//! harness writes (`peers --reference FILE --gravity 9.80665`, dynibo's fixed gravity).

use std::collections::HashMap;

use nalgebra::Vector6;

use crate::arm::{rotation, Arm};
use crate::convert::{
    aba_to_orbhls, bias_to_orbhls, jacobian_to_orbhls, mass_matrix_to_orbhls, swap_base,
};
use crate::m1::M1Dynibo;
use crate::states::states;

/// Largest accepted difference, relative to the largest entry of the reference.
pub const TOLERANCE: f64 = 1e-9;

/// Reference outputs by `(<label>/<operation>, state)`.
pub struct Reference(HashMap<(String, usize), Vec<f64>>);

impl Reference {
    /// Reads a reference file (`<label>/<operation> <state> <values...>` lines).
    pub fn read(path: &str) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
        let mut map = HashMap::new();
        for (n, line) in text.lines().enumerate() {
            let bad = || format!("{path}:{}: malformed line", n + 1);
            let mut words = line.split_whitespace();
            let name = words.next().ok_or_else(bad)?.to_string();
            let k = words.next().ok_or_else(bad)?.parse().map_err(|_| bad())?;
            let values = words
                .map(str::parse)
                .collect::<Result<Vec<f64>, _>>()
                .map_err(|_| bad())?;
            map.insert((name, k), values);
        }
        Ok(Self(map))
    }

    fn get(&self, name: &str, k: usize) -> Result<&[f64], String> {
        self.0
            .get(&(name.to_string(), k))
            .map(Vec::as_slice)
            .ok_or_else(|| format!("the reference has no {name} for state {k}"))
    }
}

/// `max |a - b| / max |b|`, or infinity if the lengths differ.
fn relative_difference(a: &[f64], b: &[f64]) -> f64 {
    if a.len() != b.len() {
        return f64::INFINITY;
    }
    let scale = b
        .iter()
        .fold(0.0f64, |m, x| m.max(x.abs()))
        .max(f64::MIN_POSITIVE);
    let diff = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    diff / scale
}

/// Compares every operation of `arm` on every state with the reference; prints the largest
/// relative difference of each operation to stderr and fails if one exceeds [`TOLERANCE`].
pub fn check(label: &str, arm: &mut impl Arm, reference: &Reference) -> Result<(), String> {
    let nv = arm.nv();
    let floating = arm.floating();
    let mut worst: Vec<(&str, f64)> = ["rnea", "crba", "aba", "frame_jacobian", "bias"]
        .iter()
        .map(|n| (*n, 0.0))
        .collect();
    let mut swapped = vec![0.0; nv];
    for k in 0..arm.states().len() {
        let v = arm.states()[k].v.clone();
        arm.rnea(k);
        swap_base_if(floating, arm.forces(), &mut swapped);
        let r0 = relative_difference(&swapped, reference.get(&format!("{label}/rnea"), k)?);
        arm.crba(k);
        let m = mass_matrix_to_orbhls(arm.mass(), nv, floating);
        let r1 = relative_difference(&m, reference.get(&format!("{label}/crba"), k)?);
        arm.aba(k);
        let ddq = aba_to_orbhls(arm.accelerations(), &v, floating);
        let r2 = relative_difference(&ddq, reference.get(&format!("{label}/aba"), k)?);
        let rot = rotation(&arm.tool_pose(k));
        arm.frame_jacobian(k);
        let j = jacobian_to_orbhls(arm.jacobian(), &rot, nv, floating);
        let r3 = relative_difference(&j, reference.get(&format!("{label}/frame_jacobian"), k)?);
        // The mass matrix of state k is still in place: only `crba` writes it.
        let r4 = if arm.bias(k) {
            let c = bias_to_orbhls(arm.forces(), arm.mass(), &v, nv);
            relative_difference(&c, reference.get(&format!("{label}/bias"), k)?)
        } else {
            0.0
        };
        for (w, r) in worst.iter_mut().zip([r0, r1, r2, r3, r4]) {
            // A NaN must fail the check, so it is kept as the worst.
            if r.is_nan() || r > w.1 {
                w.1 = r;
            }
        }
    }
    let mut failed = Vec::new();
    for (name, r) in &worst {
        if *name == "bias" && !floating {
            continue;
        }
        eprintln!(
            "check dynibo {label}/{name} vs orbhls: max relative difference {r:.1e} over {} states",
            arm.states().len()
        );
        if r.is_nan() || *r > TOLERANCE {
            failed.push(format!("{label}/{name} ({r:.1e})"));
        }
    }
    if failed.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "dynibo disagrees with orbhls beyond {TOLERANCE:e} relative: {}",
            failed.join(", ")
        ))
    }
}

fn swap_base_if(floating: bool, x: &[f64], out: &mut [f64]) {
    if floating {
        swap_base(x, out);
    } else {
        out.copy_from_slice(x);
    }
}

/// Runs the M1 step written with dynibo over every state in turn, from the spacecraft at rest
/// at the origin (as the reference), and compares each OGFM torque with orbhls's M1.
pub fn check_m1(m1: &mut M1Dynibo, reference: &Reference) -> Result<(), String> {
    let s = states(7, 0);
    let fe = Vector6::new(1.0, 2.0, 3.0, 0.0, 0.0, 0.0);
    m1.reset(&s[0].q, &s[0].v).map_err(|e| e.to_string())?;
    let mut worst = 0.0f64;
    for (k, s) in s.iter().enumerate() {
        let tau = m1
            .step(&s.q, &s.v, &s.tau, &fe, 1e-3)
            .map_err(|e| e.to_string())?;
        let r = relative_difference(tau, reference.get("hls/m1_step", k)?);
        if r.is_nan() || r > worst {
            worst = r;
        }
    }
    eprintln!(
        "check dynibo hls/m1_step vs orbhls M1: max relative difference {worst:.1e} over {} successive steps",
        s.len()
    );
    if worst.is_nan() || worst > TOLERANCE {
        return Err(format!(
            "the M1 step written with dynibo disagrees with orbhls's M1 beyond {TOLERANCE:e} relative ({worst:.1e})"
        ));
    }
    Ok(())
}
