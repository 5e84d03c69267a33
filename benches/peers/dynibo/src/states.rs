//! The states shared by every harness of the peer comparison: SplitMix64 from the seed of
//! pinocchio_bench.cpp, drawn in the same order. benches/peers.rs includes this file.

/// Number of states cycled through by every timing loop.
pub const STATES: usize = 64;

/// The SplitMix64 generator of the other harnesses.
struct SplitMix(u64);

impl SplitMix {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// One state in orbhls's conventions: joint angles, generalized velocity, acceleration and
/// force (for a floating base the six base entries come first, linear or force part first).
pub struct State {
    /// Joint angles, in [-1, 1].
    pub q: Vec<f64>,
    /// Generalized velocity, in [-1, 1].
    pub v: Vec<f64>,
    /// Generalized acceleration, in [-1, 1].
    pub a: Vec<f64>,
    /// Generalized force, in [-5, 5].
    pub tau: Vec<f64>,
}

/// The state set for `nq` joints and `nb` base coordinates.
pub fn states(nq: usize, nb: usize) -> Vec<State> {
    let mut rng = SplitMix(20261213);
    (0..STATES)
        .map(|_| {
            let q = (0..nq).map(|_| rng.uniform(-1.0, 1.0)).collect();
            let v = (0..nq + nb).map(|_| rng.uniform(-1.0, 1.0)).collect();
            let a = (0..nq + nb).map(|_| rng.uniform(-1.0, 1.0)).collect();
            let tau = (0..nq + nb).map(|_| rng.uniform(-5.0, 5.0)).collect();
            State { q, v, a, tau }
        })
        .collect()
}
