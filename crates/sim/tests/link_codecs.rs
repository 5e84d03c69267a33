//! The wire codecs of the HLS's links (`docs/protocol.md`): exact round trips of every message
//! on random values, every class of bad packet produced and classified, sequence tracking
//! (wrap-around included), the link counters, the committed fuzz seeds, and a counting
//! allocator proving that encoding, decoding and classifying allocate nothing.

// The counting allocator of the workspace's own allocation tests.
#[path = "../../core/tests/counting_alloc/mod.rs"]
mod counting_alloc;

use std::path::Path;

use counting_alloc::{allocations, Counting};
use nalgebra::{Quaternion, UnitQuaternion};
use orbhls_core::spatial::{Mat3, Vec3};
use orbhls_core::{Force, Motion, Se3};
use orbhls_sim::link::codec::{
    decode_control, encode_control, peek_header, ArmCommand, ArmState, Arrival, BadPacket,
    CodecError, Header, Kind, LinkCounters, ObswAnswer, ObswState, SeqTracker, VehicleCommand,
    VehicleSetpoint, VehicleState, FLAG_SAFE, FLAG_VELOCITY, HEADER_LEN, MAX_JOINTS, MAX_PACKET,
    VERSION,
};
use proptest::collection::vec;
use proptest::prelude::*;

#[global_allocator]
static GLOBAL: Counting = Counting;

/// A rotation's round trip through the vehicle link's quaternion: each matrix entry within
/// this (9 ulp of 1; at most 7.8e-16 measured over 2e5 random rotations).
const QUAT_TOL: f64 = 2e-15;

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 300,
        ..ProptestConfig::default()
    }
}

// ---------------------------------------------------------------------------------------------
// Values

/// Any finite `f64`, extremes and subnormals included.
fn finite() -> impl Strategy<Value = f64> {
    any::<f64>().prop_filter("finite", |x| x.is_finite())
}

/// A pool of finite values that a message takes its numbers from in order.
fn pool() -> impl Strategy<Value = Vec<f64>> {
    vec(finite(), 128)
}

/// A rotation from four numbers (a quaternion, normalized).
fn rotation(q: [f64; 4]) -> Mat3 {
    let q = Quaternion::new(q[0], q[1], q[2], q[3]);
    UnitQuaternion::new_normalize(q)
        .to_rotation_matrix()
        .into_inner()
}

fn quaternion() -> impl Strategy<Value = [f64; 4]> {
    prop::array::uniform4(-1.0..1.0f64).prop_filter("not near zero", |q| {
        q.iter().map(|x| x * x).sum::<f64>() > 1e-2
    })
}

/// Takes numbers from a pool.
struct Take<'a>(std::iter::Cycle<std::slice::Iter<'a, f64>>);

impl<'a> Take<'a> {
    fn new(p: &'a [f64]) -> Self {
        Self(p.iter().cycle())
    }
    fn next(&mut self) -> f64 {
        *self.0.next().expect("a non-empty pool")
    }
    fn fill(&mut self, v: &mut [f64]) {
        v.iter_mut().for_each(|x| *x = self.next());
    }
    fn vec3(&mut self) -> Vec3 {
        Vec3::new(self.next(), self.next(), self.next())
    }
    fn force(&mut self) -> Force {
        Force::new(self.vec3(), self.vec3())
    }
    fn motion(&mut self) -> Motion {
        Motion::new(self.vec3(), self.vec3())
    }
}

fn arm_state(n: usize, has_qd: bool, p: &[f64]) -> ArmState {
    let mut t = Take::new(p);
    let mut s = ArmState::new(n);
    t.fill(&mut s.q);
    s.has_qd = has_qd;
    if has_qd {
        t.fill(&mut s.qd);
    }
    t.fill(&mut s.tau_measured);
    s.wrench = t.force();
    s
}

fn obsw_state(n: usize, q: [f64; 4], p: &[f64]) -> ObswState {
    let mut t = Take::new(p);
    let mut s = ObswState::new(n);
    s.t = t.next();
    s.state.g_b = Se3::new(rotation(q), t.vec3());
    s.state.v_b = t.motion();
    s.state.mu = t.motion();
    s.state.momentum_map = t.force();
    t.fill(s.state.q.as_mut_slice());
    t.fill(s.state.qd.as_mut_slice());
    s.f_e = t.force();
    s
}

fn obsw_answer(n: usize, p: &[f64]) -> ObswAnswer {
    let mut t = Take::new(p);
    let mut a = ObswAnswer::new(n);
    a.f_b_hat = t.force();
    t.fill(&mut a.tau_hat);
    a
}

fn arm_command(n: usize, safe: bool, p: &[f64]) -> ArmCommand {
    let mut c = ArmCommand::new(n);
    Take::new(p).fill(&mut c.tau);
    c.safe = safe;
    c
}

fn max_diff(a: &Mat3, b: &Mat3) -> f64 {
    (a - b).amax()
}

// ---------------------------------------------------------------------------------------------
// Round trips

proptest! {
    #![proptest_config(config())]

    #[test]
    fn arm_state_round_trips(n in 0..=MAX_JOINTS, has_qd in any::<bool>(), seq in any::<u32>(),
                             stamp in any::<u64>(), p in pool()) {
        let s = arm_state(n, has_qd, &p);
        let mut buf = [0u8; MAX_PACKET];
        let len = s.encode(seq, stamp, &mut buf).unwrap();
        prop_assert_eq!(len, s.len());
        let mut d = ArmState::new(n);
        let h = d.decode(&buf[..len]).unwrap();
        let flags = if has_qd { FLAG_VELOCITY } else { 0 };
        prop_assert_eq!(h, Header::new(Kind::ArmState, seq, n as u16, flags, stamp));
        prop_assert_eq!(d, s);
    }

    #[test]
    fn arm_command_round_trips(n in 0..=MAX_JOINTS, safe in any::<bool>(), seq in any::<u32>(),
                               stamp in any::<u64>(), p in pool()) {
        let c = arm_command(n, safe, &p);
        let mut buf = [0u8; MAX_PACKET];
        let len = c.encode(seq, stamp, &mut buf).unwrap();
        prop_assert_eq!(len, c.len());
        let mut d = ArmCommand::new(n);
        let h = d.decode(&buf[..len]).unwrap();
        let flags = if safe { FLAG_SAFE } else { 0 };
        prop_assert_eq!(h, Header::new(Kind::ArmCommand, seq, n as u16, flags, stamp));
        prop_assert_eq!(d, c);
    }

    #[test]
    fn obsw_state_round_trips(n in 0..=MAX_JOINTS, q in quaternion(), seq in any::<u32>(),
                              stamp in any::<u64>(), p in pool()) {
        let s = obsw_state(n, q, &p);
        let mut buf = [0u8; MAX_PACKET];
        let len = s.encode(seq, stamp, &mut buf).unwrap();
        prop_assert_eq!(len, s.len());
        let mut d = ObswState::new(n);
        let h = d.decode(&buf[..len]).unwrap();
        prop_assert_eq!(h, Header::new(Kind::ObswState, seq, n as u16, 0, stamp));
        prop_assert_eq!(d, s);
    }

    #[test]
    fn obsw_answer_round_trips(n in 0..=MAX_JOINTS, seq in any::<u32>(), stamp in any::<u64>(),
                               p in pool()) {
        let a = obsw_answer(n, &p);
        let mut buf = [0u8; MAX_PACKET];
        let len = a.encode(seq, stamp, &mut buf).unwrap();
        prop_assert_eq!(len, a.len());
        let mut d = ObswAnswer::new(n);
        let h = d.decode(&buf[..len]).unwrap();
        prop_assert_eq!(h, Header::new(Kind::ObswAnswer, seq, n as u16, 0, stamp));
        prop_assert_eq!(d, a);
    }

    #[test]
    fn control_round_trips(hello in any::<bool>(), seq in any::<u32>(), n in any::<u16>(),
                           stamp in any::<u64>()) {
        let kind = if hello { Kind::Hello } else { Kind::Bye };
        let mut buf = [0u8; HEADER_LEN];
        prop_assert_eq!(encode_control(kind, seq, n, stamp, &mut buf).unwrap(), HEADER_LEN);
        prop_assert_eq!(decode_control(&buf).unwrap(), Header::new(kind, seq, n, 0, stamp));
        prop_assert_eq!(peek_header(&buf).unwrap(), Header::new(kind, seq, n, 0, stamp));
    }

    #[test]
    fn vehicle_state_round_trips(ipoc in any::<u64>(), stamp in any::<u64>(), q in quaternion(),
                                 p in pool()) {
        let pose = Se3::new(rotation(q), Take::new(&p).vec3());
        let s = VehicleState { ipoc, stamp_ns: stamp, pose };
        let mut buf = [0u8; MAX_PACKET];
        let len = s.encode(&mut buf).unwrap();
        let d = VehicleState::decode(&buf[..len]).unwrap();
        prop_assert_eq!((d.ipoc, d.stamp_ns, d.pose.trans), (ipoc, stamp, pose.trans));
        prop_assert!(max_diff(&d.pose.rot, &pose.rot) <= QUAT_TOL,
                     "rotation off by {:e}", max_diff(&d.pose.rot, &pose.rot));
    }

    #[test]
    fn vehicle_command_round_trips(ipoc in any::<u64>(), stamp in any::<u64>(),
                                   q in quaternion(), kind in 0..3u8, p in pool()) {
        let mut t = Take::new(&p);
        let setpoint = match kind {
            0 => VehicleSetpoint::Wrench(t.force()),
            1 => VehicleSetpoint::Pose(Se3::new(rotation(q), t.vec3())),
            _ => {
                let g = Se3::new(rotation(q), t.vec3());
                VehicleSetpoint::PoseTwist(g, t.motion())
            }
        };
        let c = VehicleCommand { ipoc, stamp_ns: stamp, setpoint };
        let mut buf = [0u8; MAX_PACKET];
        let len = c.encode(&mut buf).unwrap();
        let d = VehicleCommand::decode(&buf[..len]).unwrap();
        prop_assert_eq!((d.ipoc, d.stamp_ns), (ipoc, stamp));
        match (d.setpoint, setpoint) {
            (VehicleSetpoint::Wrench(a), VehicleSetpoint::Wrench(b)) => prop_assert_eq!(a, b),
            (VehicleSetpoint::Pose(a), VehicleSetpoint::Pose(b)) => {
                prop_assert_eq!(a.trans, b.trans);
                prop_assert!(max_diff(&a.rot, &b.rot) <= QUAT_TOL);
            }
            (VehicleSetpoint::PoseTwist(a, va), VehicleSetpoint::PoseTwist(b, vb)) => {
                prop_assert_eq!(a.trans, b.trans);
                prop_assert!(max_diff(&a.rot, &b.rot) <= QUAT_TOL);
                prop_assert_eq!(va, vb);
            }
            (a, b) => prop_assert!(false, "set-point {:?} decoded as {:?}", b, a),
        }
    }

    /// Arbitrary bytes, and a valid packet with one byte changed, never panic a decoder, and
    /// every error has a class.
    #[test]
    fn decoders_survive_arbitrary_bytes(bytes in vec(any::<u8>(), 0..1600),
                                        at in any::<prop::sample::Index>(), byte in any::<u8>()) {
        let mut valid = encode_arm_state();
        let i = at.index(valid.len());
        valid[i] = byte;
        for data in [&bytes[..], &valid[..]] {
            let _ = decode_all(data);
        }
    }
}

/// Decodes `data` as every message; the number that decoded.
fn decode_all(data: &[u8]) -> usize {
    let results = [
        ArmState::new(7).decode(data).map(|_| ()),
        ArmCommand::new(7).decode(data).map(|_| ()),
        ObswState::new(7).decode(data).map(|_| ()),
        ObswAnswer::new(7).decode(data).map(|_| ()),
        decode_control(data).map(|_| ()),
        VehicleState::decode(data).map(|_| ()),
        VehicleCommand::decode(data).map(|_| ()),
    ];
    for e in results.iter().filter_map(|r| r.as_ref().err()) {
        let _ = e.class();
    }
    results.iter().filter(|r| r.is_ok()).count()
}

// ---------------------------------------------------------------------------------------------
// Fixed messages

const N: usize = 7;

fn values() -> Vec<f64> {
    (0..128).map(|i| 0.25 * i as f64 - 3.0).collect()
}

fn q0() -> [f64; 4] {
    [0.9, 0.1, -0.3, 0.2]
}

fn encode_arm_state() -> Vec<u8> {
    let s = arm_state(N, true, &values());
    let mut buf = vec![0; s.len()];
    s.encode(41, 1_000_000, &mut buf).unwrap();
    buf
}

fn encode_arm_command() -> Vec<u8> {
    let c = arm_command(N, false, &values());
    let mut buf = vec![0; c.len()];
    c.encode(41, 1_000_500, &mut buf).unwrap();
    buf
}

fn encode_obsw_state() -> Vec<u8> {
    let s = obsw_state(N, q0(), &values());
    let mut buf = vec![0; s.len()];
    s.encode(7, 2_000_000, &mut buf).unwrap();
    buf
}

fn encode_obsw_answer() -> Vec<u8> {
    let a = obsw_answer(N, &values());
    let mut buf = vec![0; a.len()];
    a.encode(7, 2_000_300, &mut buf).unwrap();
    buf
}

fn vehicle_state() -> VehicleState {
    VehicleState {
        ipoc: 42,
        stamp_ns: 123_456_789,
        pose: Se3::new(rotation(q0()), Vec3::new(0.5, -1.25, 2.0)),
    }
}

fn vehicle_command(wrench: bool) -> VehicleCommand {
    let setpoint = if wrench {
        VehicleSetpoint::Wrench(Force::new(
            Vec3::new(1.0, -2.0, 3.5),
            Vec3::new(0.1, 0.2, -0.3),
        ))
    } else {
        VehicleSetpoint::Pose(vehicle_state().pose)
    };
    VehicleCommand {
        ipoc: 42,
        stamp_ns: 123_460_000,
        setpoint,
    }
}

fn xml(v: &VehicleState) -> String {
    let mut buf = [0u8; MAX_PACKET];
    let len = v.encode(&mut buf).unwrap();
    String::from_utf8(buf[..len].to_vec()).unwrap()
}

fn xml_command(c: &VehicleCommand) -> String {
    let mut buf = [0u8; MAX_PACKET];
    let len = c.encode(&mut buf).unwrap();
    String::from_utf8(buf[..len].to_vec()).unwrap()
}

fn set_u16(buf: &mut [u8], at: usize, v: u16) {
    buf[at..at + 2].copy_from_slice(&v.to_le_bytes());
}

fn set_f64(buf: &mut [u8], at: usize, v: f64) {
    buf[at..at + 8].copy_from_slice(&v.to_le_bytes());
}

#[test]
fn the_vehicle_messages_read_as_specified() {
    let s = VehicleState {
        ipoc: 42,
        stamp_ns: 123_456_789,
        pose: Se3::from_translation(Vec3::new(0.5, -1.25, 2.0)),
    };
    assert_eq!(
        xml(&s),
        "<Rob Ver=\"1\"><Stamp>123456789</Stamp><Pose X=\"5e-1\" Y=\"-1.25e0\" Z=\"2e0\" \
         Qw=\"1e0\" Qx=\"0e0\" Qy=\"0e0\" Qz=\"0e0\"/><IPOC>42</IPOC></Rob>"
    );
    // The examples of docs/protocol.md.
    let ident = Se3::from_translation(Vec3::new(0.5, -1.25, 2.0));
    let pose = VehicleCommand {
        ipoc: 42,
        stamp_ns: 123_460_000,
        setpoint: VehicleSetpoint::Pose(ident),
    };
    assert_eq!(
        xml_command(&pose),
        "<Sen Ver=\"1\"><Stamp>123460000</Stamp><Pose X=\"5e-1\" Y=\"-1.25e0\" Z=\"2e0\" \
         Qw=\"1e0\" Qx=\"0e0\" Qy=\"0e0\" Qz=\"0e0\"/><IPOC>42</IPOC></Sen>"
    );
    assert_eq!(
        xml_command(&vehicle_command(true)),
        "<Sen Ver=\"1\"><Stamp>123460000</Stamp><Wrench Fx=\"1e0\" Fy=\"-2e0\" Fz=\"3.5e0\" \
         Tx=\"1e-1\" Ty=\"2e-1\" Tz=\"-3e-1\"/><IPOC>42</IPOC></Sen>"
    );
    let twist = Motion::new(Vec3::new(0.1, 0.0, 0.0), Vec3::new(0.0, 0.0, 0.5));
    let moving = VehicleCommand {
        setpoint: VehicleSetpoint::PoseTwist(ident, twist),
        ..pose
    };
    let moving_xml = xml_command(&moving);
    assert_eq!(
        moving_xml,
        "<Sen Ver=\"1\"><Stamp>123460000</Stamp><Pose X=\"5e-1\" Y=\"-1.25e0\" Z=\"2e0\" \
         Qw=\"1e0\" Qx=\"0e0\" Qy=\"0e0\" Qz=\"0e0\"/><Twist Vx=\"1e-1\" Vy=\"0e0\" \
         Vz=\"0e0\" Wx=\"0e0\" Wy=\"0e0\" Wz=\"5e-1\"/><IPOC>42</IPOC></Sen>"
    );
    assert_eq!(
        VehicleCommand::decode(moving_xml.as_bytes()).unwrap(),
        moving
    );
    // A twist goes with a pose, never with a wrench.
    let wrench_xml = xml_command(&vehicle_command(true));
    let with_twist = wrench_xml.replace(
        "<IPOC>",
        "<Twist Vx=\"0\" Vy=\"0\" Vz=\"0\" Wx=\"0\" Wy=\"0\" Wz=\"0\"/><IPOC>",
    );
    assert!(matches!(
        VehicleCommand::decode(with_twist.as_bytes()),
        Err(CodecError::Xml { .. })
    ));
    let text = "  <Sen Ver=\"1\">\n <Stamp> 5 </Stamp>\n <Wrench Fx=\"1\" Fy=\"-2.5\" Fz=\"0\" \
                Tx=\"1e-3\" Ty=\"0.0\" Tz=\"3\" />\n <IPOC>9</IPOC>\n</Sen>\n";
    let c = VehicleCommand::decode(text.as_bytes()).unwrap();
    assert_eq!((c.ipoc, c.stamp_ns), (9, 5));
    let f = Force::new(Vec3::new(1.0, -2.5, 0.0), Vec3::new(1e-3, 0.0, 3.0));
    assert_eq!(c.setpoint, VehicleSetpoint::Wrench(f));
}

#[test]
fn the_header_is_laid_out_as_specified() {
    let mut buf = [0u8; HEADER_LEN];
    Header::new(
        Kind::ObswAnswer,
        0x0403_0201,
        0x0605,
        0x0807,
        0x1110_0f0e_0d0c_0b0a,
    )
    .write(&mut buf)
    .unwrap();
    let expected = [
        b'O', b'H', b'L', b'S', 1, 0, 4, 0, 1, 2, 3, 4, 5, 6, 7, 8, 0x0a, 0x0b, 0x0c, 0x0d, 0x0e,
        0x0f, 0x10, 0x11,
    ];
    assert_eq!(buf, expected);
    assert_eq!(ArmState::len_for(7, true), 24 + 8 * (21 + 6));
    assert_eq!(ObswState::len_for(7), 24 + 8 * (1 + 12 + 18 + 14 + 6));
}

// ---------------------------------------------------------------------------------------------
// Bad packets

fn class_of(r: Result<Header, CodecError>) -> (CodecError, BadPacket) {
    let e = r.unwrap_err();
    let c = e.class();
    (e, c)
}

#[test]
fn short_packets_are_short() {
    let buf = encode_arm_state();
    let (e, c) = class_of(ArmState::new(N).decode(&buf[..10]));
    assert_eq!(e, CodecError::Short { len: 10, need: 24 });
    assert_eq!(c, BadPacket::Short);
    let (e, c) = class_of(ArmState::new(N).decode(&buf[..buf.len() - 1]));
    let need = buf.len();
    assert_eq!(
        e,
        CodecError::Short {
            len: need - 1,
            need
        }
    );
    assert_eq!(c, BadPacket::Short);
    assert_eq!(
        e.to_string(),
        format!("packet of {} bytes, {need} needed", need - 1)
    );
    let (e, _) = class_of(ObswState::new(N).decode(&[]));
    assert_eq!(e, CodecError::Short { len: 0, need: 24 });
}

#[test]
fn oversized_packets_are_oversized() {
    let mut buf = encode_arm_state();
    buf.resize(MAX_PACKET + 1, 0);
    let (e, c) = class_of(ArmState::new(N).decode(&buf));
    assert_eq!(
        e,
        CodecError::Oversized {
            len: MAX_PACKET + 1,
            max: MAX_PACKET
        }
    );
    assert_eq!(c, BadPacket::Oversized);
    let mut text = xml(&vehicle_state()).into_bytes();
    text.resize(MAX_PACKET + 1, b' ');
    let e = VehicleState::decode(&text).unwrap_err();
    assert_eq!(e.class(), BadPacket::Oversized);
}

#[test]
fn another_version_is_wrong_version() {
    let mut buf = encode_obsw_answer();
    set_u16(&mut buf, 4, 2);
    let (e, c) = class_of(ObswAnswer::new(N).decode(&buf));
    assert_eq!(
        e,
        CodecError::WrongVersion {
            got: 2,
            expected: VERSION
        }
    );
    assert_eq!(c, BadPacket::WrongVersion);
}

#[test]
fn bad_magic_unknown_and_wrong_kinds_are_malformed() {
    let mut buf = encode_arm_command();
    buf[0] = b'X';
    let (e, c) = class_of(ArmCommand::new(N).decode(&buf));
    assert_eq!((e, c), (CodecError::BadMagic, BadPacket::Malformed));
    let mut buf = encode_arm_command();
    set_u16(&mut buf, 6, 99);
    let (e, c) = class_of(ArmCommand::new(N).decode(&buf));
    assert_eq!(
        (e, c),
        (CodecError::UnknownKind { got: 99 }, BadPacket::Malformed)
    );
    let buf = encode_arm_command();
    let (e, c) = class_of(ArmState::new(N).decode(&buf));
    let wrong = CodecError::WrongKind {
        got: Kind::ArmCommand,
        expected: Kind::ArmState,
    };
    assert_eq!((e, c), (wrong, BadPacket::Malformed));
    let (e, _) = class_of(decode_control(&buf));
    assert!(matches!(
        e,
        CodecError::WrongKind {
            got: Kind::ArmCommand,
            ..
        }
    ));
}

#[test]
fn another_joint_count_is_malformed() {
    let buf = encode_obsw_state();
    let (e, c) = class_of(ObswState::new(6).decode(&buf));
    assert_eq!(
        (e, c),
        (
            CodecError::JointCount {
                got: 7,
                expected: 6
            },
            BadPacket::Malformed
        )
    );
    let (e, _) = class_of(ArmState::new(8).decode(&encode_arm_state()));
    assert_eq!(
        e,
        CodecError::JointCount {
            got: 7,
            expected: 8
        }
    );
}

#[test]
fn longer_than_declared_is_malformed() {
    for buf in [
        encode_arm_state(),
        encode_arm_command(),
        encode_obsw_state(),
        encode_obsw_answer(),
    ] {
        let mut long = buf.clone();
        long.push(0);
        let e = decode_all_errors(&long);
        let want = CodecError::Length {
            got: buf.len() + 1,
            expected: buf.len(),
        };
        assert!(e.contains(&want), "{e:?}");
        assert_eq!(want.class(), BadPacket::Malformed);
    }
    let mut hello = [0u8; HEADER_LEN + 1];
    encode_control(Kind::Hello, 1, 7, 0, &mut hello).unwrap();
    assert_eq!(
        decode_control(&hello),
        Err(CodecError::Length {
            got: 25,
            expected: 24
        })
    );
}

/// The errors of the binary decoders that read the packet's kind.
fn decode_all_errors(data: &[u8]) -> Vec<CodecError> {
    [
        ArmState::new(N).decode(data),
        ArmCommand::new(N).decode(data),
        ObswState::new(N).decode(data),
        ObswAnswer::new(N).decode(data),
    ]
    .into_iter()
    .filter_map(Result::err)
    .collect()
}

/// Puts a NaN and an infinity at each value of each block of `buf` (blocks given as field,
/// offset, length); `decode` must refuse naming the block and index, leaving its message
/// unchanged.
fn check_non_finite<M: Clone + PartialEq + std::fmt::Debug>(
    buf: &[u8],
    blocks: &[(&'static str, usize, usize)],
    fresh: &M,
    decode: impl Fn(&mut M, &[u8]) -> Result<Header, CodecError>,
) {
    for &(field, at, len) in blocks {
        for index in 0..len {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut b = buf.to_vec();
                set_f64(&mut b, at + 8 * index, bad);
                let mut m = fresh.clone();
                let e = decode(&mut m, &b).unwrap_err();
                assert_eq!(e, CodecError::NonFinite { field, index });
                assert_eq!(e.class(), BadPacket::Malformed);
                assert_eq!(&m, fresh, "{field}[{index}]: the message changed");
            }
        }
    }
}

#[test]
fn non_finite_values_are_refused_in_every_block() {
    let h = HEADER_LEN;
    let arm = [
        ("q", h, N),
        ("qd", h + 8 * N, N),
        ("tau_measured", h + 16 * N, N),
        ("wrench", h + 24 * N, 6),
    ];
    check_non_finite(
        &encode_arm_state(),
        &arm,
        &ArmState::new(N),
        ArmState::decode,
    );
    let cmd = [("tau", h, N)];
    check_non_finite(
        &encode_arm_command(),
        &cmd,
        &ArmCommand::new(N),
        ArmCommand::decode,
    );
    let obsw = [
        ("t", h, 1),
        ("g_b", h + 8, 12),
        ("v_b", h + 8 * 13, 6),
        ("mu", h + 8 * 19, 6),
        ("momentum_map", h + 8 * 25, 6),
        ("q", h + 8 * 31, N),
        ("qd", h + 8 * (31 + N), N),
        ("f_e", h + 8 * (31 + 2 * N), 6),
    ];
    check_non_finite(
        &encode_obsw_state(),
        &obsw,
        &ObswState::new(N),
        ObswState::decode,
    );
    let answer = [("f_b_hat", h, 6), ("tau_hat", h + 48, N)];
    check_non_finite(
        &encode_obsw_answer(),
        &answer,
        &ObswAnswer::new(N),
        ObswAnswer::decode,
    );
}

#[test]
fn a_state_without_velocities_leaves_qd_zero() {
    let s = arm_state(N, false, &values());
    let mut buf = [0u8; MAX_PACKET];
    let len = s.encode(1, 2, &mut buf).unwrap();
    assert_eq!(len, ArmState::len_for(N, false));
    let mut d = arm_state(N, true, &values());
    d.decode(&buf[..len]).unwrap();
    assert!(!d.has_qd);
    assert_eq!(d.qd, vec![0.0; N]);
    // The same bytes with the flag set are short by the qd block.
    set_u16(&mut buf, 14, FLAG_VELOCITY);
    let e = ArmState::new(N).decode(&buf[..len]).unwrap_err();
    let need = ArmState::len_for(N, true);
    assert_eq!(e, CodecError::Short { len, need });
}

#[test]
fn a_pose_that_is_not_a_rotation_is_refused() {
    let buf = encode_obsw_state();
    let fresh = ObswState::new(N);
    // R00 scaled by 1 + 1e-6; then a reflection (det -1).
    let r00 = HEADER_LEN + 8;
    let mut b = buf.clone();
    let x = f64::from_le_bytes(b[r00..r00 + 8].try_into().unwrap());
    set_f64(&mut b, r00, x * (1.0 + 1e-6));
    let mut m = fresh.clone();
    let e = m.decode(&b).unwrap_err();
    assert_eq!(e, CodecError::NotRotation { field: "g_b" });
    assert_eq!(e.class(), BadPacket::Malformed);
    assert_eq!(m, fresh);
    let mut b = buf.clone();
    for i in 0..3 {
        let at = r00 + 8 * i;
        let x = f64::from_le_bytes(b[at..at + 8].try_into().unwrap());
        set_f64(&mut b, at, -x);
    }
    assert_eq!(
        ObswState::new(N).decode(&b),
        Err(CodecError::NotRotation { field: "g_b" })
    );
    // A sender cannot send one either.
    let mut s = obsw_state(N, q0(), &values());
    s.state.g_b.rot *= 2.0;
    let mut out = [0u8; MAX_PACKET];
    assert_eq!(
        s.encode(0, 0, &mut out),
        Err(CodecError::NotRotation { field: "g_b" })
    );
    let mut v = vehicle_state();
    v.pose.rot[(0, 1)] += 1e-6;
    assert_eq!(
        v.encode(&mut out),
        Err(CodecError::NotRotation { field: "Pose" })
    );
    // A quaternion of norm 1 + 1e-6.
    let text = xml(&vehicle_state());
    let qw = text
        .split("Qw=\"")
        .nth(1)
        .unwrap()
        .split('"')
        .next()
        .unwrap();
    let w: f64 = qw.parse().unwrap();
    let bad = text.replace(&format!("Qw=\"{qw}\""), &format!("Qw=\"{:e}\"", w + 1e-6));
    let e = VehicleState::decode(bad.as_bytes()).unwrap_err();
    assert_eq!(e, CodecError::NotRotation { field: "Pose" });
    assert_eq!(e.class(), BadPacket::Malformed);
}

#[test]
fn encoding_checks_its_inputs() {
    let mut out = [0u8; MAX_PACKET];
    let s = arm_state(N, true, &values());
    let need = s.len();
    assert_eq!(
        s.encode(0, 0, &mut out[..need - 1]),
        Err(CodecError::BufferTooSmall {
            need,
            have: need - 1
        })
    );
    let mut t = s.clone();
    t.tau_measured[3] = f64::NAN;
    assert_eq!(
        t.encode(0, 0, &mut out),
        Err(CodecError::NonFinite {
            field: "tau_measured",
            index: 3
        })
    );
    let mut t = s.clone();
    t.qd.pop();
    assert_eq!(
        t.encode(0, 0, &mut out),
        Err(CodecError::JointCount {
            got: N - 1,
            expected: N
        })
    );
    let big = ArmCommand::new(MAX_JOINTS + 1);
    assert_eq!(
        big.encode(0, 0, &mut out),
        Err(CodecError::JointCount {
            got: MAX_JOINTS + 1,
            expected: MAX_JOINTS
        })
    );
    assert_eq!(
        encode_control(Kind::Bye, 0, 7, 0, &mut out[..10]),
        Err(CodecError::BufferTooSmall { need: 24, have: 10 })
    );
    assert!(matches!(
        encode_control(Kind::ArmState, 0, 7, 0, &mut out),
        Err(CodecError::WrongKind { .. })
    ));
    let v = vehicle_state();
    let len = v.encode(&mut out).unwrap();
    assert_eq!(
        v.encode(&mut out[..len - 1]),
        Err(CodecError::BufferTooSmall {
            need: len,
            have: len - 1
        })
    );
    let mut c = vehicle_command(true);
    if let VehicleSetpoint::Wrench(f) = &mut c.setpoint {
        f.ang.y = f64::INFINITY;
    }
    assert_eq!(
        c.encode(&mut out),
        Err(CodecError::NonFinite {
            field: "Wrench",
            index: 4
        })
    );
}

/// Decodes a vehicle state from text.
fn vehicle(text: &str) -> Result<VehicleState, CodecError> {
    VehicleState::decode(text.as_bytes())
}

#[test]
fn bad_vehicle_xml_is_classified() {
    let good = xml(&vehicle_state());
    assert!(vehicle(&good).is_ok());
    let xml_err = |what| Err(CodecError::Xml { what });
    // Missing elements and attributes.
    let no_ipoc = good.replace("<IPOC>42</IPOC>", "");
    assert_eq!(vehicle(&no_ipoc), xml_err("element <IPOC>"));
    let no_stamp = good.replace("<Stamp>123456789</Stamp>", "");
    assert_eq!(vehicle(&no_stamp), xml_err("element <Stamp>"));
    let no_pose = good.replace("<Pose", "<Posture");
    assert_eq!(vehicle(&no_pose), xml_err("element <Pose>"));
    let i = good.find(" Qz=").unwrap();
    let j = good[i + 1..]
        .find(' ')
        .map_or(good.find("/>").unwrap(), |k| i + 1 + k);
    let no_qz = format!("{}{}", &good[..i], &good[j..]);
    assert_eq!(vehicle(&no_qz), xml_err("attribute Qz of <Pose>"));
    let no_ver = good.replace(" Ver=\"1\"", "");
    assert_eq!(
        vehicle(&no_ver),
        xml_err("attribute Ver of the root element")
    );
    let not_number = good.replace("X=\"5e-1\"", "X=\"half\"");
    assert_eq!(vehicle(&not_number), xml_err("attribute X of <Pose>"));
    let bad_ipoc = good.replace("<IPOC>42<", "<IPOC>-42<");
    assert_eq!(vehicle(&bad_ipoc), xml_err("element <IPOC>"));
    assert_eq!(
        vehicle(&good.replace("Rob", "Sen")),
        xml_err("root element <Rob>")
    );
    assert_eq!(
        vehicle("<Robot Ver=\"1\"></Robot>"),
        xml_err("root element <Rob>")
    );
    assert_eq!(
        VehicleState::decode(&[0xff, 0xfe]),
        Err(CodecError::Xml { what: "UTF-8 text" })
    );
    for e in [no_ipoc, no_qz, not_number] {
        assert_eq!(vehicle(&e).unwrap_err().class(), BadPacket::Malformed);
    }
    // Non-finite numbers.
    let nan = good.replace("Y=\"-1.25e0\"", "Y=\"NaN\"");
    assert_eq!(
        vehicle(&nan),
        Err(CodecError::NonFinite {
            field: "Pose",
            index: 1
        })
    );
    let inf = good.replace("Z=\"2e0\"", "Z=\"1e999\"");
    assert_eq!(
        vehicle(&inf),
        Err(CodecError::NonFinite {
            field: "Pose",
            index: 2
        })
    );
    // Another version.
    let v2 = good.replace("Ver=\"1\"", "Ver=\"2\"");
    let e = vehicle(&v2).unwrap_err();
    assert_eq!(
        e,
        CodecError::WrongVersion {
            got: 2,
            expected: 1
        }
    );
    assert_eq!(e.class(), BadPacket::WrongVersion);
    // Empty and truncated.
    assert_eq!(vehicle("").unwrap_err().class(), BadPacket::Short);
    assert_eq!(vehicle("  \n").unwrap_err().class(), BadPacket::Short);
    for cut in [2, 4, 10, 40, good.len() - 1] {
        let e = vehicle(&good[..cut]).unwrap_err();
        assert_eq!(e.class(), BadPacket::Short, "cut at {cut}: {e:?}");
    }
}

#[test]
fn bad_vehicle_commands_are_classified() {
    let pose = xml_command(&vehicle_command(false));
    let wrench = xml_command(&vehicle_command(true));
    let w = wrench.find("<Wrench").unwrap();
    let w_end = wrench[w..].find("/>").unwrap() + w + 2;
    let both = pose.replace("<IPOC>", &format!("{}<IPOC>", &wrench[w..w_end]));
    let neither = wrench.replace(&wrench[w..w_end], "");
    let what = "set-point (exactly one element <Pose> or <Wrench>; <Twist> only with <Pose>)";
    for text in [both, neither] {
        assert_eq!(
            VehicleCommand::decode(text.as_bytes()),
            Err(CodecError::Xml { what })
        );
    }
    let no_tz = wrench.replace(" Tz=", " Tq=");
    assert_eq!(
        VehicleCommand::decode(no_tz.as_bytes()),
        Err(CodecError::Xml {
            what: "attribute Tz of <Wrench>"
        })
    );
    // A state is not a command, nor the other way round.
    let state = xml(&vehicle_state());
    assert!(VehicleCommand::decode(state.as_bytes()).is_err());
    assert!(VehicleState::decode(pose.as_bytes()).is_err());
}

// ---------------------------------------------------------------------------------------------
// Sequence tracking and counters

#[test]
fn sequence_tracking_classifies_arrivals() {
    let mut t = SeqTracker::new();
    assert_eq!(t.last(), None);
    assert_eq!(t.classify(10), Arrival::First);
    assert_eq!(t.classify(11), Arrival::Next);
    assert_eq!(t.classify(11), Arrival::Duplicate);
    assert_eq!(t.classify(15), Arrival::Gap { missed: 3 });
    assert_eq!(t.classify(13), Arrival::Stale);
    assert_eq!(t.classify(11), Arrival::Stale);
    assert_eq!(t.last(), Some(15));
    assert_eq!(t.classify(16), Arrival::Next);
    t.reset();
    assert_eq!(t.classify(3), Arrival::First);
}

#[test]
fn sequence_tracking_wraps_around() {
    let mut t = SeqTracker::new();
    t.classify(u32::MAX - 1);
    assert_eq!(t.classify(u32::MAX), Arrival::Next);
    assert_eq!(t.classify(0), Arrival::Next);
    assert_eq!(t.classify(u32::MAX), Arrival::Stale);
    assert_eq!(t.classify(3), Arrival::Gap { missed: 2 });
    assert_eq!(t.last(), Some(3));
    let mut t = SeqTracker::new();
    t.classify(u32::MAX - 2);
    assert_eq!(t.classify(1), Arrival::Gap { missed: 3 });
    // The farthest newer and the half-way distance.
    let mut t = SeqTracker::new();
    t.classify(0);
    assert_eq!(t.classify(1 << 31), Arrival::Stale);
    assert_eq!(
        t.classify((1 << 31) - 1),
        Arrival::Gap {
            missed: (1 << 31) - 2
        }
    );
}

#[test]
fn counters_count_by_class_and_arrival() {
    let mut c = LinkCounters::default();
    let mut t = SeqTracker::new();
    for seq in [1, 2, 2, 5, 4, 6] {
        c.arrival(t.classify(seq));
    }
    let errors = [
        CodecError::Short { len: 3, need: 24 },
        CodecError::Oversized {
            len: 2000,
            max: 1472,
        },
        CodecError::WrongVersion {
            got: 9,
            expected: 1,
        },
        CodecError::BadMagic,
        CodecError::NonFinite {
            field: "q",
            index: 0,
        },
        CodecError::Xml {
            what: "element <IPOC>",
        },
    ];
    for e in &errors {
        c.bad(e);
    }
    let expected = LinkCounters {
        received: 12,
        accepted: 4,
        answered: 0,
        missed: 2,
        late: 0,
        duplicate: 1,
        out_of_order: 1,
        short: 1,
        oversized: 1,
        wrong_version: 1,
        malformed: 3,
    };
    assert_eq!(c, expected);
    assert_eq!(c.refused(), 6);
    assert_eq!(
        c.received,
        c.accepted + c.duplicate + c.out_of_order + c.refused()
    );
    let json = serde_json::to_string(&c).unwrap();
    assert_eq!(serde_json::from_str::<LinkCounters>(&json).unwrap(), c);
}

#[test]
fn errors_name_the_field_and_sizes() {
    let cases = [
        (
            CodecError::NonFinite {
                field: "tau_hat",
                index: 2,
            },
            "non-finite value in tau_hat[2]",
        ),
        (
            CodecError::JointCount {
                got: 7,
                expected: 6,
            },
            "joint count 7, 6 expected",
        ),
        (
            CodecError::Length {
                got: 81,
                expected: 80,
            },
            "packet of 81 bytes, longer than the 80 bytes its header declares",
        ),
        (
            CodecError::BufferTooSmall { need: 80, have: 8 },
            "output buffer of 8 bytes, 80 needed",
        ),
    ];
    for (e, text) in cases {
        assert_eq!(e.to_string(), text);
    }
}

// ---------------------------------------------------------------------------------------------
// Allocation

#[test]
fn encoding_decoding_and_classifying_allocate_nothing() {
    let (mut state, mut cmd) = (arm_state(N, true, &values()), ArmCommand::new(N));
    let (mut obsw, mut answer) = (obsw_state(N, q0(), &values()), obsw_answer(N, &values()));
    let (vs, vc, vw) = (
        vehicle_state(),
        vehicle_command(false),
        vehicle_command(true),
    );
    let mut buf = [0u8; MAX_PACKET];
    let (mut tracker, mut counters) = (SeqTracker::new(), LinkCounters::default());
    let n = allocations(|| {
        for seq in 0..4u32 {
            let len = state.encode(seq, 1, &mut buf).unwrap();
            let h = state.decode(&buf[..len]).unwrap();
            counters.arrival(tracker.classify(h.seq));
            let len = cmd.encode(seq, 2, &mut buf).unwrap();
            cmd.decode(&buf[..len]).unwrap();
            let len = obsw.encode(seq, 3, &mut buf).unwrap();
            obsw.decode(&buf[..len]).unwrap();
            let len = answer.encode(seq, 4, &mut buf).unwrap();
            answer.decode(&buf[..len]).unwrap();
            let len = encode_control(Kind::Hello, seq, 7, 5, &mut buf).unwrap();
            decode_control(&buf[..len]).unwrap();
            let len = vs.encode(&mut buf).unwrap();
            VehicleState::decode(&buf[..len]).unwrap();
            let len = vc.encode(&mut buf).unwrap();
            VehicleCommand::decode(&buf[..len]).unwrap();
            let len = vw.encode(&mut buf).unwrap();
            VehicleCommand::decode(&buf[..len]).unwrap();
            // Refused packets: a wrong kind, a short one, bad XML.
            let e = state.decode(&buf[..len]).unwrap_err();
            counters.bad(&e);
            let e = obsw.decode(&buf[..3]).unwrap_err();
            counters.bad(&e);
            let e = VehicleState::decode(&buf[..len]).unwrap_err();
            counters.bad(&e);
        }
    });
    assert_eq!(n, 0, "{n} allocations");
    assert_eq!(counters.accepted, 4);
    assert_eq!(counters.refused(), 12);
}

// ---------------------------------------------------------------------------------------------
// Fuzz seeds

/// The seed corpus of the fuzz target `link`: valid packets of every kind and a few bad ones.
fn seeds() -> Vec<(&'static str, Vec<u8>)> {
    let mut hello = vec![0; HEADER_LEN];
    encode_control(Kind::Hello, 0, N as u16, 0, &mut hello).unwrap();
    let mut bye = vec![0; HEADER_LEN];
    encode_control(Kind::Bye, 9, N as u16, 10, &mut bye).unwrap();
    let no_qd = {
        let s = arm_state(N, false, &values());
        let mut b = vec![0; s.len()];
        s.encode(3, 4, &mut b).unwrap();
        b
    };
    let mut bad_version = encode_arm_state();
    set_u16(&mut bad_version, 4, 2);
    let mut nan = encode_obsw_answer();
    set_f64(&mut nan, HEADER_LEN + 8, f64::NAN);
    let mut not_rotation = encode_obsw_state();
    set_f64(&mut not_rotation, HEADER_LEN + 16, 0.5);
    let vehicle_v2 = xml(&vehicle_state()).replace("Ver=\"1\"", "Ver=\"2\"");
    vec![
        ("arm_state", encode_arm_state()),
        ("arm_state_no_qd", no_qd),
        ("arm_command", encode_arm_command()),
        ("obsw_state", encode_obsw_state()),
        ("obsw_answer", encode_obsw_answer()),
        ("hello", hello),
        ("bye", bye),
        ("vehicle_state", xml(&vehicle_state()).into_bytes()),
        (
            "vehicle_pose",
            xml_command(&vehicle_command(false)).into_bytes(),
        ),
        (
            "vehicle_wrench",
            xml_command(&vehicle_command(true)).into_bytes(),
        ),
        ("bad_short", encode_arm_state()[..40].to_vec()),
        ("bad_version", bad_version),
        ("bad_nan", nan),
        ("bad_rotation", not_rotation),
        ("bad_vehicle_version", vehicle_v2.into_bytes()),
    ]
}

/// The committed corpus `fuzz/corpus/link/` holds exactly these seeds (written by this test
/// with `ORBHLS_WRITE_LINK_CORPUS=1`); the valid ones decode, the bad ones do not.
#[test]
fn the_link_fuzz_seeds_are_current() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus/link");
    let write = std::env::var_os("ORBHLS_WRITE_LINK_CORPUS").is_some();
    if write {
        std::fs::create_dir_all(&dir).unwrap();
    }
    for (name, bytes) in seeds() {
        let path = dir.join(name);
        if write {
            std::fs::write(&path, &bytes).unwrap();
        }
        let committed = std::fs::read(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(committed, bytes, "{name} is not current");
        let ok = decode_all(&bytes);
        assert_eq!(ok, usize::from(!name.starts_with("bad")), "{name}");
    }
}
