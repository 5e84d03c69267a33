//! Rust throughput of the rigid-body algorithms over a batch of LWR-4 states: the reference
//! for the Python batched calls (`benches/python_batch.py` runs this and compares).
//!
//! Run: `cargo run --release --example batch_throughput [N] [REPEATS]` (defaults 10000 and
//! 15). For each model and algorithm it loops the single-state call over the `N` states with
//! one workspace, `REPEATS` times, and prints the medians over the loops of the wall-clock
//! time and of the thread's CPU time per state, and the CPU time of the same loop storing
//! every result in a buffer allocated once for the batch (which a batched call has to do):
//! `<model> <algorithm> <wall ns> <cpu ns> <cpu ns storing>`, one line each. The CPU time (`CLOCK_THREAD_CPUTIME_ID`, what Python's `time.thread_time_ns`
//! reads) leaves out the time the thread waits for a core, so it stays steady on a shared
//! machine; where that clock is not available it is the wall-clock time.
//!
//! State `k` (the same formula as in `benches/python_batch.py`), joint `i`:
//! `q = 0.9 upper_i sin(0.7 k + 1.3 i)`, and for every velocity index `i`
//! `v = sin(0.3 k + 0.5 i)`, `a = cos(0.2 k + 0.9 i)`, `tau = 5 sin(0.11 k + 0.4 i)`.

use std::hint::black_box;
use std::time::Instant;

use orbhls::algorithms::{aba, crba, frame_jacobian, rnea};
use orbhls::{model_from_urdf_file, Data, Model, Root, Se3};

/// The `n` states of the batch, row-major: `(q, v, a, tau)`.
struct States {
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    tau: Vec<f64>,
}

fn states(model: &Model, n: usize) -> States {
    let (nq, nv) = (model.nq(), model.nv());
    let mut s = States {
        q: Vec::with_capacity(n * nq),
        v: Vec::with_capacity(n * nv),
        a: Vec::with_capacity(n * nv),
        tau: Vec::with_capacity(n * nv),
    };
    for k in 0..n {
        let k = k as f64;
        for (i, lim) in model.limits().iter().enumerate() {
            let i = i as f64;
            s.q.push(0.9 * lim.upper * (0.7 * k + 1.3 * i).sin());
        }
        for i in 0..nv {
            let i = i as f64;
            s.v.push((0.3 * k + 0.5 * i).sin());
            s.a.push((0.2 * k + 0.9 * i).cos());
            s.tau.push(5.0 * (0.11 * k + 0.4 * i).sin());
        }
    }
    s
}

// The thread's CPU clock, shared with benches/scaling.rs.
#[path = "../benches/common/thread_cpu_time.rs"]
mod thread_cpu_time;

use thread_cpu_time::thread_cpu_time;

/// Medians over `repeats` of the wall-clock and CPU time per state of `step` looped over `n`
/// states (ns).
fn time_ns(n: usize, repeats: usize, mut step: impl FnMut(usize)) -> (f64, f64) {
    let per_state = |s: f64| s * 1e9 / n.max(1) as f64;
    let (mut wall, mut cpu): (Vec<f64>, Vec<f64>) = (0..repeats)
        .map(|_| {
            let (start, cpu_start) = (Instant::now(), thread_cpu_time());
            for k in 0..n {
                step(k);
            }
            let w = start.elapsed().as_secs_f64();
            let c = match (cpu_start, thread_cpu_time()) {
                (Some(a), Some(b)) => b.saturating_sub(a).as_secs_f64(),
                _ => w,
            };
            (per_state(w), per_state(c))
        })
        .unzip();
    wall.sort_by(f64::total_cmp);
    cpu.sort_by(f64::total_cmp);
    (wall[wall.len() / 2], cpu[cpu.len() / 2])
}

/// Times `step` over the `n` states, bare and storing each result (`result(data)`) in a
/// buffer allocated once for the batch, as the Python batched calls do; prints
/// `<label> <alg> <wall ns> <cpu ns> <cpu ns storing>`.
fn measure(
    (label, alg): (&str, &str),
    (n, repeats): (usize, usize),
    data: &mut Data,
    mut step: impl FnMut(&mut Data, usize),
    result: impl Fn(&Data) -> &[f64],
) {
    let (wall, cpu) = time_ns(n, repeats, |k| {
        step(data, k);
        black_box(result(data));
    });
    let mut out = Vec::with_capacity(n * result(data).len());
    let (_, cpu_store) = time_ns(n, repeats, |k| {
        if k == 0 {
            out.clear();
        }
        step(data, k);
        out.extend_from_slice(result(data));
    });
    black_box(&out);
    println!("{label} {alg} {wall:.1} {cpu:.1} {cpu_store:.1}");
}

fn run(label: &str, model: &Model, n: usize, repeats: usize) -> Result<(), orbhls::Error> {
    let (nq, nv) = (model.nq(), model.nv());
    let s = states(model, n);
    let mut data = Data::new(model);
    let base = Se3::identity();
    let tool = model.frame_id("tool")?;
    let q = |k: usize| &s.q[k * nq..(k + 1) * nq];
    let v = |k: usize| &s.v[k * nv..(k + 1) * nv];
    let a = |k: usize| &s.a[k * nv..(k + 1) * nv];
    let tau = |k: usize| &s.tau[k * nv..(k + 1) * nv];
    // Every state is checked once, so that the timed loops below cannot fail.
    for k in 0..n {
        rnea(model, &mut data, &base, q(k), v(k), a(k))?;
        aba(model, &mut data, &base, q(k), v(k), tau(k))?;
    }
    let size = (n, repeats);
    measure(
        (label, "rnea"),
        size,
        &mut data,
        |d, k| {
            let _ = rnea(model, d, &base, q(k), v(k), a(k));
        },
        |d| d.tau.as_slice(),
    );
    measure(
        (label, "crba"),
        size,
        &mut data,
        |d, k| {
            let _ = crba(model, d, q(k));
        },
        |d| d.m.as_slice(),
    );
    measure(
        (label, "aba"),
        size,
        &mut data,
        |d, k| {
            let _ = aba(model, d, &base, q(k), v(k), tau(k));
        },
        |d| d.ddq.as_slice(),
    );
    measure(
        (label, "frame_jacobian"),
        size,
        &mut data,
        |d, k| {
            let _ = frame_jacobian(model, d, q(k), tool);
        },
        |d| d.j.as_slice(),
    );
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().map_or(Ok(10_000), |a| a.parse())?;
    let repeats: usize = args.next().map_or(Ok(15), |a| a.parse())?;
    let assets = concat!(env!("CARGO_MANIFEST_DIR"), "/assets");
    let fixed = model_from_urdf_file(format!("{assets}/lwr4.urdf"), Root::Fixed)?;
    let floating = model_from_urdf_file(format!("{assets}/orbital_lwr4.urdf"), Root::Floating)?;
    println!(
        "# median time per state over {repeats} loops of {n} states (ns): wall clock, CPU, CPU storing the results"
    );
    run("lwr4_fixed", &fixed, n, repeats.max(1))?;
    run("lwr4_floating", &floating, n, repeats.max(1))?;
    Ok(())
}
