//! Proves with a counting global allocator that the HLS's control loop over the arm link
//! (the reading received and decoded, observe, OBSW, the supervised step, the command encoded
//! and sent, the reference run and the metrics) allocates nothing once it is built, and
//! neither does a watchdog event (a missed reading answered with the safe command); nor does
//! it over the arm and vehicle links of a vehicle facility.

mod common;
// The counting allocator of the workspace's own allocation tests.
#[path = "../../core/tests/counting_alloc/mod.rs"]
mod counting_alloc;

use std::net::UdpSocket;
use std::time::Duration;

use counting_alloc::{allocations, Counting};
use orbhls_sim::facility::Facility;
use orbhls_sim::link::codec::{peek_header, ArmCommand, ArmState, Kind, MAX_PACKET};
use orbhls_sim::link::{
    serve, ArmLinkOptions, RemoteFacility, ServeOptions, VehicleLink, VehicleLinkOptions,
};
use orbhls_sim::plant::Actuation;
use orbhls_sim::run::{RunOptions, Runner};
use orbhls_sim::scenario::{self, build};

#[global_allocator]
static GLOBAL: Counting = Counting;

const DT: f64 = 0.001;

#[test]
fn the_control_loop_over_the_link_does_not_allocate() {
    let path = common::scenario_path("scenario1_lwr4.toml");
    let mut config = scenario::load(&path).unwrap().config;
    config.duration = 1.0;
    let s = scenario::from_config(&path, config.clone()).unwrap();
    let n = s.config.orbital.q0.len();
    let steps = s.steps();
    let fake = UdpSocket::bind("127.0.0.1:0").unwrap();
    fake.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
    let opts = ArmLinkOptions {
        facility: fake.local_addr().unwrap(),
        bind: "127.0.0.1:0".parse().unwrap(),
        watchdog: 1000,
        // The scripted facility answers as fast as it simulates, not on a clock.
        slack: 50.0,
        connect_timeout: Duration::from_secs(5),
    };
    let facility = RemoteFacility::new(n, DT, steps, opts).unwrap();
    let obsw = build::obsw(&s).unwrap();
    let reference_obsw = build::obsw(&s).unwrap();
    let mut runner = Runner::with_facility(
        &s,
        &RunOptions::default(),
        obsw,
        reference_obsw,
        Box::new(facility),
    )
    .unwrap();
    // The simulated facility in lockstep; the readings of cycles 300 and 301 are not sent.
    let script = std::thread::spawn(move || {
        let mut config = scenario::load(&path).unwrap().config;
        config.duration = 1.0;
        let s = scenario::from_config(&path, config).unwrap();
        let mut sim = Runner::simulated_facility(&s, s.config.seed).unwrap();
        let mut buf = vec![0; 4096];
        let (len, hls) = fake.recv_from(&mut buf).unwrap();
        assert_eq!(peek_header(&buf[..len]).unwrap().kind, Kind::Hello);
        let (mut state, mut cmd) = (ArmState::new(n), ArmCommand::new(n));
        let mut act = Actuation::new(n, Default::default());
        let mut out = vec![0; MAX_PACKET];
        for k in 0..steps {
            let r = sim.sense(k, k as f64 * DT).unwrap().reading;
            state.q.copy_from_slice(&r.q);
            state.qd.copy_from_slice(&r.qd);
            state.wrench = r.f_e;
            if k != 300 && k != 301 {
                let len = state
                    .encode(k as u32, (k * 1_000_000) as u64, &mut out)
                    .unwrap();
                fake.send_to(&out[..len], hls).unwrap();
            }
            loop {
                let (len, _) = fake.recv_from(&mut buf).unwrap();
                if cmd.decode(&buf[..len]).is_ok() {
                    break;
                }
            }
            act.tau.copy_from_slice(&cmd.tau);
            sim.command(k, &act, cmd.safe).unwrap();
            sim.advance(k as f64 * DT, DT).unwrap();
        }
    });
    // Warm-up: the first periods (the hello, the first reading).
    for k in 0..50 {
        runner.step(k).unwrap();
    }
    let mut faulted = false;
    let n_alloc = allocations(|| {
        for k in 50..steps {
            faulted |= runner.step(k).unwrap();
        }
    });
    script.join().unwrap();
    assert!(!faulted);
    assert_eq!(n_alloc, 0, "allocations in {} linked periods", steps - 50);
}

#[test]
fn the_control_loop_over_the_arm_and_vehicle_links_does_not_allocate() {
    // Scenario 1 on the admittance vehicle (M3) against the facility's own end of both links
    // (in a thread, patient: every cycle answered), 1 s: 250 interface cycles.
    let path = common::scenario_path("scenario1_vehicle.toml");
    let mut config = scenario::load(&path).unwrap().config;
    config.duration = 1.0;
    let s = scenario::from_config(&path, config).unwrap();
    let (n, steps) = (s.config.orbital.q0.len(), s.steps());
    let loopback: std::net::SocketAddr = "127.0.0.1:0".parse().unwrap();
    let arm = UdpSocket::bind(loopback).unwrap();
    let vehicle = UdpSocket::bind(loopback).unwrap();
    let (arm_addr, vehicle_addr) = (arm.local_addr().unwrap(), vehicle.local_addr().unwrap());
    let served = s.clone();
    let facility_end = std::thread::spawn(move || {
        let opts = ServeOptions {
            answer_window: 50.0,
            wait: Duration::from_secs(20),
            ..ServeOptions::default()
        };
        serve(&served, arm, Some(vehicle), &opts).unwrap()
    });
    let opts = ArmLinkOptions {
        facility: arm_addr,
        bind: loopback,
        watchdog: 1000,
        slack: 50.0,
        connect_timeout: Duration::from_secs(20),
    };
    let v = VehicleLinkOptions::for_scenario(&s, Some(vehicle_addr), loopback)
        .unwrap()
        .unwrap();
    let facility = RemoteFacility::new(n, DT, steps, opts)
        .unwrap()
        .with_vehicle(VehicleLink::new(DT, v).unwrap());
    let obsw = build::obsw(&s).unwrap();
    let reference_obsw = build::obsw(&s).unwrap();
    let mut runner = Runner::with_facility(
        &s,
        &RunOptions::default(),
        obsw,
        reference_obsw,
        Box::new(facility),
    )
    .unwrap();
    for k in 0..50 {
        runner.step(k).unwrap();
    }
    let mut faulted = false;
    let n_alloc = allocations(|| {
        for k in 50..steps {
            faulted |= runner.step(k).unwrap();
        }
    });
    let served = facility_end.join().unwrap();
    assert!(!faulted);
    assert_eq!(served.end, "complete");
    assert_eq!(served.link.missed_cycles, 0);
    let v = served.vehicle_link.unwrap();
    assert_eq!((v.packets.answered, v.missed_cycles), (250, 0));
    assert_eq!(n_alloc, 0, "allocations in {} linked periods", steps - 50);
}
