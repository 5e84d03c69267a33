//! The HLS end of the arm link against a scripted facility on loopback: every bad-packet
//! class counted, reordering and gaps handled, the watchdog's safe commands and its stop.

mod common;

use std::net::{SocketAddr, UdpSocket};
use std::time::Duration;

use orbhls_sim::facility::Facility;
use orbhls_sim::link::codec::{
    peek_header, ArmCommand, ArmState, Header, Kind, HEADER_LEN, MAX_PACKET, VERSION,
};
use orbhls_sim::link::{ArmLinkOptions, RemoteFacility};
use orbhls_sim::plant::Actuation;
use orbhls_sim::run::{RunOptions, Runner};
use orbhls_sim::scenario::{self, build};

const N: usize = 7;
const DT: f64 = 0.001;
const Q0: [f64; N] = [0.2, 0.5, -0.3, -1.2, 0.4, 0.8, -0.1];

/// The scripted facility's socket and the HLS's address.
struct Fake {
    sock: UdpSocket,
    hls: SocketAddr,
    buf: Vec<u8>,
}

impl Fake {
    fn reading(&self, seq: u32) -> Vec<u8> {
        let mut s = ArmState::new(N);
        s.q.copy_from_slice(&Q0);
        s.has_qd = true;
        let mut out = vec![0; MAX_PACKET];
        let len = s.encode(seq, u64::from(seq) * 1_000_000, &mut out).unwrap();
        out.truncate(len);
        out
    }
    fn send(&self, bytes: &[u8]) {
        self.sock.send_to(bytes, self.hls).unwrap();
    }
    fn send_reading(&self, seq: u32) {
        self.send(&self.reading(seq));
    }
    /// The next command (within 5 s).
    fn command(&mut self) -> (Header, ArmCommand) {
        let mut c = ArmCommand::new(N);
        loop {
            let (len, _) = self
                .sock
                .recv_from(&mut self.buf)
                .expect("a command within 5 s");
            if let Ok(h) = c.decode(&self.buf[..len]) {
                return (h, c);
            }
        }
    }
}

/// A remote facility connected to a scripted one that sent reading 0.
fn connect(slack: f64, watchdog: usize, steps: usize) -> (RemoteFacility, Fake) {
    connect_with(slack, watchdog, steps, None)
}

/// As [`connect`], with `first` as reading 0 (default: at rest at `Q0`).
fn connect_with(
    slack: f64,
    watchdog: usize,
    steps: usize,
    first: Option<Vec<u8>>,
) -> (RemoteFacility, Fake) {
    let sock = UdpSocket::bind("127.0.0.1:0").unwrap();
    sock.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
    let opts = ArmLinkOptions {
        facility: sock.local_addr().unwrap(),
        bind: "127.0.0.1:0".parse().unwrap(),
        watchdog,
        slack,
        connect_timeout: Duration::from_secs(5),
    };
    let hls = std::thread::spawn(move || RemoteFacility::connect(N, DT, steps, opts).unwrap());
    let mut buf = vec![0; 4096];
    let (len, from) = sock.recv_from(&mut buf).expect("a hello within 5 s");
    assert_eq!(peek_header(&buf[..len]).unwrap().kind, Kind::Hello);
    let fake = Fake {
        sock,
        hls: from,
        buf,
    };
    match first {
        Some(bytes) => fake.send(&bytes),
        None => fake.send_reading(0),
    }
    (hls.join().unwrap(), fake)
}

fn sense_ok(f: &mut RemoteFacility, k: usize) -> bool {
    let missed = f.sense(k, k as f64 * DT).unwrap().missed;
    f.command(k, &Actuation::new(N, Default::default()), missed)
        .unwrap();
    !missed
}

#[test]
fn every_bad_packet_class_is_counted_and_the_cycles_kept_in_order() {
    // A long slack: the script's packets are queued before each period, so no wait matters.
    let (mut f, mut fake) = connect(20.0, 5, 100);
    assert!(sense_ok(&mut f, 0));
    assert_eq!(fake.command().0.seq, 0);

    let good = fake.reading(1);
    fake.send(&good[..10]); // short
    fake.send(&[0u8; MAX_PACKET + 100]); // oversized
    let mut wrong_version = good.clone();
    wrong_version[4..6].copy_from_slice(&(VERSION + 1).to_le_bytes());
    fake.send(&wrong_version);
    let mut bad_magic = good.clone();
    bad_magic[0] = b'X';
    fake.send(&bad_magic); // malformed
    let mut nan = good.clone();
    nan[HEADER_LEN..HEADER_LEN + 8].copy_from_slice(&f64::NAN.to_le_bytes());
    fake.send(&nan); // malformed: a NaN never reaches the HLS
    fake.send(&good);
    fake.send(&good); // duplicate
    assert!(sense_ok(&mut f, 1));
    assert_eq!(fake.command().0.seq, 1);

    // Cycle 3 overtakes cycle 2: 2 is given up when 3 comes (the HLS keeps up with the
    // facility), 3 is used in its period, and 2 is counted out of order when it comes.
    fake.send_reading(3);
    fake.send_reading(2);
    assert!(!sense_ok(&mut f, 2));
    let (h, c) = fake.command();
    assert_eq!((h.seq, c.safe), (2, true));
    assert!(sense_ok(&mut f, 3));
    assert_eq!(fake.command().0.seq, 3);
    fake.send_reading(4);
    assert!(sense_ok(&mut f, 4));

    let summary = f.summary();
    let s = summary.packets;
    assert_eq!(
        (s.short, s.oversized, s.wrong_version, s.malformed),
        (1, 1, 1, 2),
        "{s:?}"
    );
    assert_eq!((s.duplicate, s.out_of_order), (1, 1), "{s:?}");
    // New readings 0, 1, 3, 4; the gap before 3.
    assert_eq!((s.accepted, s.missed), (4, 1), "{s:?}");
    assert_eq!(s.received, 11, "every datagram counted once: {s:?}");
    assert_eq!(summary.missed_cycles, 1);
}

#[test]
fn a_missed_reading_gets_the_safe_command_and_a_late_one_is_counted() {
    let (mut f, mut fake) = connect(0.5, 5, 100);
    assert!(sense_ok(&mut f, 0));
    fake.command();
    // Nothing for cycle 1: missed at its deadline, answered with the safe flag.
    assert!(!sense_ok(&mut f, 1));
    let (h, _) = fake.command();
    assert_eq!(h.seq, 1);
    assert_eq!(h.flags & 1, 1, "the safe flag");
    // Cycle 1 comes after all, then cycle 2: the first is late, the second is used.
    fake.send_reading(1);
    fake.send_reading(2);
    assert!(sense_ok(&mut f, 2));
    let summary = f.summary();
    let s = summary.packets;
    assert_eq!(
        (summary.missed_cycles, s.late, s.accepted),
        (1, 1, 3),
        "{s:?}"
    );
}

#[test]
fn the_watchdog_stops_the_run_after_missed_readings_with_safe_commands() {
    let path = common::scenario_path("scenario1_lwr4.toml");
    let s = scenario::load(&path).unwrap();
    // A slack of 5 periods: the script's answers are never late, even on a loaded machine.
    let (facility, mut fake) = connect(5.0, 5, s.steps());
    let runner = std::thread::spawn(move || {
        let obsw = build::obsw(&s).unwrap();
        let reference_obsw = build::obsw(&s).unwrap();
        let r = Runner::with_facility(
            &s,
            &RunOptions::default(),
            obsw,
            reference_obsw,
            Box::new(facility),
        )
        .unwrap();
        r.run(|_| {}).unwrap()
    });
    // Ten cycles answered, then silence.
    for k in 0..10u32 {
        let (h, c) = fake.command();
        assert_eq!((h.seq, c.safe), (k, false));
        if k < 9 {
            fake.send_reading(k + 1);
        }
    }
    for k in 10..15u32 {
        let (h, c) = fake.command();
        assert_eq!(
            (h.seq, c.safe),
            (k, true),
            "the safe command of a missed cycle"
        );
        assert!(c.tau.iter().all(|t| t.is_finite()));
    }
    let summary = runner.join().unwrap();
    assert_eq!(summary.steps, 15);
    assert_eq!(summary.faults.len(), 1);
    assert_eq!(summary.faults[0].quantity, "watchdog");
    let arm = &summary.links[0];
    assert_eq!((arm.packets.accepted, arm.missed_cycles), (10, 5));
    // The session ends with a goodbye.
    let mut buf = vec![0; 4096];
    let (len, _) = fake.sock.recv_from(&mut buf).unwrap();
    assert_eq!(peek_header(&buf[..len]).unwrap().kind, Kind::Bye);
}

/// Scenario 1 cut to `duration` s.
fn scenario1(duration: f64) -> orbhls_sim::scenario::Scenario {
    let path = common::scenario_path("scenario1_lwr4.toml");
    let mut config = scenario::load(&path).unwrap().config;
    config.duration = duration;
    scenario::from_config(&path, config).unwrap()
}

/// The arm-link packet of cycle `k`'s reading of the simulated facility.
fn packet(r: &orbhls_sim::sensors::Reading, k: usize) -> Vec<u8> {
    let mut st = ArmState::new(N);
    st.q.copy_from_slice(&r.q);
    st.qd.copy_from_slice(&r.qd);
    st.wrench = r.f_e;
    let mut out = vec![0; MAX_PACKET];
    let len = st
        .encode(k as u32, (k * 1_000_000) as u64, &mut out)
        .unwrap();
    out.truncate(len);
    out
}

/// Scenario 1 over the arm link with the simulated facility in lockstep (no clock: each
/// reading is sent when the previous command has come), the readings of the `dropped`
/// cycles not sent. Returns the summary and the cycles answered with the safe command.
fn lockstep(duration: f64, dropped: &[usize]) -> (orbhls_sim::metrics::Summary, Vec<usize>) {
    let s = scenario1(duration);
    let steps = s.steps();
    let mut sim = Runner::simulated_facility(&s, s.config.seed).unwrap();
    let first = packet(sim.sense(0, 0.0).unwrap().reading, 0);
    // A long slack: the scripted facility answers as fast as it simulates, not on a clock.
    let (facility, mut fake) = connect_with(50.0, 5, steps, Some(first));
    let runner = std::thread::spawn(move || {
        let obsw = build::obsw(&s).unwrap();
        let reference_obsw = build::obsw(&s).unwrap();
        let opts = RunOptions::default();
        let r = Runner::with_facility(&s, &opts, obsw, reference_obsw, Box::new(facility));
        r.unwrap().run(|_| {}).unwrap()
    });
    let mut act = Actuation::new(N, Default::default());
    let mut safe = Vec::new();
    for k in 0..steps {
        let (h, c) = fake.command();
        assert_eq!(h.seq as usize, k);
        if c.safe {
            safe.push(k);
        }
        act.tau.copy_from_slice(&c.tau);
        sim.command(k, &act, c.safe).unwrap();
        sim.advance(k as f64 * DT, DT).unwrap();
        if k + 1 < steps {
            let bytes = packet(
                sim.sense(k + 1, (k + 1) as f64 * DT).unwrap().reading,
                k + 1,
            );
            if !dropped.contains(&(k + 1)) {
                fake.send(&bytes);
            }
        }
    }
    (runner.join().unwrap(), safe)
}

#[test]
fn over_the_link_the_run_is_the_in_process_run_bit_for_bit() {
    // The same f64 bits cross the link and the same arithmetic runs in the same order.
    let (linked, safe) = lockstep(1.0, &[]);
    let inproc = orbhls_sim::run::run(&scenario1(1.0), &RunOptions::default()).unwrap();
    assert!(safe.is_empty());
    assert_eq!(linked.tracking_error, inproc.tracking_error);
    assert_eq!(linked.tracking_error_total, inproc.tracking_error_total);
    assert_eq!(linked.reference, inproc.reference);
    assert_eq!(linked.links[0].packets.accepted, 1000);
}

#[test]
fn dropped_readings_during_the_motion_get_safe_commands_and_the_run_goes_on() {
    // During the joint motion (0.5 s to 5.5 s): two in a row, then one.
    let dropped = [700, 701, 1100];
    let (clean, _) = lockstep(1.5, &[]);
    let (linked, safe) = lockstep(1.5, &dropped);
    assert_eq!(safe, dropped);
    assert!(linked.faults.is_empty(), "{:?}", linked.faults);
    assert_eq!(linked.links[0].missed_cycles, 3);
    let (a, b) = (linked.tracking_error.q_max, clean.tracking_error.q_max);
    println!("q_max {a:e} with the drops, {b:e} without");
    // Measured: 1.3 % more than without the drops.
    assert!(a <= 1.05 * b, "q_max {a} against {b}");
}
