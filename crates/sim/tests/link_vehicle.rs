//! The vehicle link between the two ends on loopback: the simulated vehicle facility served
//! (arm and vehicle links) in a thread, the HLS under the supervisor against it, both ends
//! patient enough that every cycle is answered whatever the speed of this build, so that the
//! run is deterministic; it is compared with the in-process run of the same scenario.

mod common;

use std::net::{SocketAddr, UdpSocket};
use std::time::Duration;

use orbhls_sim::link::{
    serve, ArmLinkOptions, FacilitySummary, RemoteFacility, ServeOptions, VehicleLink,
    VehicleLinkOptions,
};
use orbhls_sim::metrics::Summary;
use orbhls_sim::run::{RunOptions, Runner};
use orbhls_sim::scenario::{self, build, Scenario};

/// A shipped scenario cut to `duration` s.
fn scenario(name: &str, duration: f64) -> Scenario {
    let path = common::scenario_path(name);
    let mut config = scenario::load(&path).unwrap().config;
    config.duration = duration;
    scenario::from_config(&path, config).unwrap()
}

fn loopback() -> SocketAddr {
    "127.0.0.1:0".parse().unwrap()
}

/// Scenario `s` as the facility's and the HLS's ends of the arm and vehicle links.
fn linked(s: &Scenario) -> (Summary, FacilitySummary) {
    let arm = UdpSocket::bind(loopback()).unwrap();
    let vehicle = UdpSocket::bind(loopback()).unwrap();
    let (arm_addr, vehicle_addr) = (arm.local_addr().unwrap(), vehicle.local_addr().unwrap());
    let served = s.clone();
    let facility = std::thread::spawn(move || {
        let opts = ServeOptions {
            // 50 periods: far beyond any answer time of a test build.
            answer_window: 50.0,
            watchdog: 10,
            wait: Duration::from_secs(20),
            ..ServeOptions::default()
        };
        serve(&served, arm, Some(vehicle), &opts).unwrap()
    });
    let c = &s.config;
    let n = c.orbital.q0.len();
    let opts = ArmLinkOptions {
        facility: arm_addr,
        bind: loopback(),
        watchdog: 5,
        slack: 50.0,
        connect_timeout: Duration::from_secs(20),
    };
    let link = VehicleLinkOptions::for_scenario(s, Some(vehicle_addr), loopback())
        .unwrap()
        .expect("a vehicle facility");
    let remote = RemoteFacility::new(n, c.dt, s.steps(), opts)
        .unwrap()
        .with_vehicle(VehicleLink::new(c.dt, link).unwrap());
    let obsw = build::obsw(s).unwrap();
    let reference_obsw = build::obsw(s).unwrap();
    let runner = Runner::with_facility(
        s,
        &RunOptions::default(),
        obsw,
        reference_obsw,
        Box::new(remote),
    );
    let hls = runner.unwrap().run(|_| {}).unwrap();
    (hls, facility.join().unwrap())
}

/// Every cycle of both links answered, nothing missed or refused, at both ends.
fn assert_every_cycle_answered(s: &Scenario, hls: &Summary, fac: &FacilitySummary) {
    let steps = s.steps() as u64;
    let ratio = orbhls_sim::link::vehicle_ratio(s).unwrap().unwrap() as u64;
    let interface = steps.div_ceil(ratio);
    assert_eq!(fac.end, "complete");
    assert_eq!((fac.link.cycles, fac.link.missed_cycles), (steps, 0));
    let v = fac
        .vehicle_link
        .as_ref()
        .expect("the facility's vehicle link");
    assert_eq!(
        (v.cycles, v.missed_cycles, v.packets.answered),
        (interface, 0, interface)
    );
    assert_eq!(hls.links.len(), 2, "{:?}", hls.links);
    let (arm, vehicle) = (&hls.links[0], &hls.links[1]);
    assert_eq!(
        (arm.link.as_str(), vehicle.link.as_str()),
        ("arm", "vehicle")
    );
    assert_eq!((arm.missed_cycles, arm.packets.accepted), (0, steps));
    assert_eq!(vehicle.cycles, interface);
    assert_eq!(
        (vehicle.missed_cycles, vehicle.packets.accepted),
        (0, interface)
    );
    assert_eq!(vehicle.packets.refused(), 0);
    assert!(hls.faults.is_empty(), "{:?}", hls.faults);
}

/// The relative difference of `a` from `b`.
fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Scenario `name` cut to `duration` s over both links and in-process: the largest relative
/// difference of the tracking errors against the reference run.
fn tracking_difference(name: &str, duration: f64) -> f64 {
    let s = scenario(name, duration);
    let (hls, fac) = linked(&s);
    assert_every_cycle_answered(&s, &hls, &fac);
    let inproc = orbhls_sim::run::run(&s, &RunOptions::default()).unwrap();
    let (a, b) = (hls.tracking_error, inproc.tracking_error);
    println!("{name} over the links {a:?}\n{name} in-process    {b:?}");
    let d = [
        rel(a.q_max, b.q_max),
        rel(a.base_position_max, b.base_position_max),
        rel(a.base_rotation_max, b.base_rotation_max),
        rel(a.base_twist_max, b.base_twist_max),
    ];
    println!("relative differences {d:?}");
    d.into_iter().fold(0.0, f64::max)
}

#[test]
fn the_admittance_vehicle_over_both_links_tracks_as_in_process() {
    // Scenario 1 on the admittance vehicle (M3), 3 s: the approach to the client begins at
    // 1 s. The set-points cross exactly and the vehicle samples them every 4 ms either way;
    // but the HLS end sees the vehicle's pose every interface cycle (4 ms) and estimates the
    // twist from those poses, where the in-process run measures both every period. The
    // estimate's lag is a small part of the error: measured, at most 0.15 % apart.
    let d = tracking_difference("scenario1_vehicle.toml", 3.0);
    assert!(d <= 0.01, "tracking errors {:.3} % apart", d * 100.0);
}

#[test]
fn the_impedance_vehicle_over_both_links_tracks_as_in_process() {
    // Scenario 1 on the impedance vehicle (M2), 3 s. Its link runs every period, as the
    // facility takes the wrench: the same numbers cross, but the pose as a quaternion (to
    // rounding). Measured: at most 3.6e-7 apart.
    let d = tracking_difference("scenario1_impedance.toml", 3.0);
    assert!(d <= 1e-5, "tracking errors {d:e} apart");
}
