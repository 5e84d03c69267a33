//! Proves with a counting global allocator that a control period of every shipped scenario
//! (sensing, observe, the OBSW, the HLS step, the plant's integration, the reference run and
//! the metrics) allocates nothing once the run is built; without a log, as in a real-time loop.

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use common::scenario_path;
use orbhls_core::hls::Method;
use orbhls_sim::run::{RunOptions, Runner};
use orbhls_sim::scenario;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(|c| c.get());
    f();
    ALLOCATIONS.with(|c| c.get()) - before
}

#[test]
fn a_control_period_does_not_allocate() {
    let cases = [
        ("scenario1_lwr4.toml", Method::M1),
        ("scenario1_lwr4.toml", Method::P0),
        ("scenario1_lwr4.toml", Method::P1),
        ("scenario1_vehicle.toml", Method::M3),
        ("scenario1_vehicle.toml", Method::P1),
        ("scenario2_vehicle.toml", Method::M3),
        ("scenario1_impedance.toml", Method::M2),
    ];
    for (name, method) in cases {
        let s = scenario::load(scenario_path(name)).unwrap();
        let opts = RunOptions {
            method: Some(method),
            ..RunOptions::default()
        };
        let mut runner = Runner::new(&s, &opts).unwrap();
        // The first period fills the command delay line.
        runner.step(0).unwrap();
        let n = allocations(|| {
            for k in 1..400 {
                runner.step(k).unwrap();
            }
        });
        assert_eq!(n, 0, "{name} with {}: {n} allocations", method.name());
    }
}
