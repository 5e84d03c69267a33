//! The OBSW link: the orbital robot's state sent to an OBSW on a computer of its own
//! ([`ObswState`]) and the OBSW's efforts answering it ([`ObswAnswer`]).

use orbhls_core::spatial::{Mat3, Vec3};
use orbhls_core::{Force, OrbitalState, Se3};

use super::{
    check_blocks, check_joints, check_out, check_rotation, expect_header, CodecError, Header, Kind,
    Reader, Writer, HEADER_LEN,
};

/// HLS -> OBSW each period. Body: `t` (f64, s), `g_b` (rotation 9 row-major then translation
/// 3), `V_b[6]`, `mu[6]`, `momentum_map[6]`, `q[n]`, `qd[n]`, `f_e[6]`.
#[derive(Clone, Debug, PartialEq)]
pub struct ObswState {
    /// Simulated time, s.
    pub t: f64,
    /// The orbital robot's state: `g_b`, `V_b` and `μ` (twists `[v; ω]` in `{B}`), the
    /// momentum map (inertial frame, `[f; n]`), `q`, `q̇`.
    pub state: OrbitalState,
    /// The external wrench at the end-effector `[f; n]`, tool frame, N and N m.
    pub f_e: Force,
}

impl ObswState {
    /// A state of `n` joints at rest at the origin, `t = 0`.
    pub fn new(n: usize) -> Self {
        Self {
            t: 0.0,
            state: OrbitalState::new(n),
            f_e: Force::zero(),
        }
    }
    /// The encoded byte length.
    pub fn len(&self) -> usize {
        Self::len_for(self.state.q.len())
    }
    /// The encoded byte length of a state of `n` joints.
    pub fn len_for(n: usize) -> usize {
        HEADER_LEN + 8 * (37 + 2 * n)
    }
    /// Always false: a packet has at least a header.
    pub fn is_empty(&self) -> bool {
        false
    }
    /// Encodes into `out` (the pose checked a rotation); returns the length.
    pub fn encode(&self, seq: u32, stamp_ns: u64, out: &mut [u8]) -> Result<usize, CodecError> {
        let s = &self.state;
        let n = s.q.len();
        check_joints(n)?;
        check_blocks(n, &[s.qd.len()])?;
        let len = self.len();
        check_out(out, len)?;
        Header::new(Kind::ObswState, seq, n as u16, 0, stamp_ns).write(out)?;
        let mut w = Writer::new(out, HEADER_LEN);
        w.block("t", &[self.t])?;
        write_pose(&mut w, &s.g_b)?;
        w.motion("v_b", &s.v_b)?;
        w.motion("mu", &s.mu)?;
        w.force("momentum_map", &s.momentum_map)?;
        w.block("q", s.q.as_slice())?;
        w.block("qd", s.qd.as_slice())?;
        w.force("f_e", &self.f_e)?;
        Ok(len)
    }
    /// Header checked (kind ObswState, n == the state's joint count), length exact, every
    /// value finite, `g_b` a rotation. On error `self` is unchanged.
    pub fn decode(&mut self, buf: &[u8]) -> Result<Header, CodecError> {
        let n = self.state.q.len();
        check_blocks(n, &[self.state.qd.len()])?;
        let h = expect_header(buf, Kind::ObswState, n, |_| Self::len_for(n))?;
        self.check(buf)?;
        self.read(buf)?;
        Ok(h)
    }
    /// Checks every value of the body finite and the pose a rotation.
    fn check(&self, buf: &[u8]) -> Result<(), CodecError> {
        let n = self.state.q.len();
        let mut r = Reader::body(buf);
        r.check("t", 1)?;
        read_pose(&mut r)?;
        for (field, len) in [("v_b", 6), ("mu", 6), ("momentum_map", 6)] {
            r.check(field, len)?;
        }
        r.check("q", n)?;
        r.check("qd", n)?;
        r.check("f_e", 6)
    }
    /// Reads the (checked) body into `self`.
    fn read(&mut self, buf: &[u8]) -> Result<(), CodecError> {
        let s = &mut self.state;
        let mut r = Reader::body(buf);
        let [t] = r.array("t")?;
        self.t = t;
        s.g_b = read_pose(&mut r)?;
        s.v_b = r.motion("v_b")?;
        s.mu = r.motion("mu")?;
        s.momentum_map = r.force("momentum_map")?;
        r.block("q", s.q.as_mut_slice())?;
        r.block("qd", s.qd.as_mut_slice())?;
        self.f_e = r.force("f_e")?;
        Ok(())
    }
}

/// Writes `g_b`: the rotation row-major, then the translation.
fn write_pose(w: &mut Writer<'_>, g: &Se3) -> Result<(), CodecError> {
    check_rotation(&g.rot, "g_b")?;
    // The transpose's column-major storage is the rotation's row-major order.
    let rt = g.rot.transpose();
    let mut a = [0.0; 12];
    for (slot, x) in a.iter_mut().zip(rt.iter().chain(g.trans.iter())) {
        *slot = *x;
    }
    w.block("g_b", &a)
}

/// Reads `g_b` and checks its rotation.
fn read_pose(r: &mut Reader<'_>) -> Result<Se3, CodecError> {
    let [r00, r01, r02, r10, r11, r12, r20, r21, r22, x, y, z] = r.array("g_b")?;
    let rot = Mat3::new(r00, r01, r02, r10, r11, r12, r20, r21, r22);
    check_rotation(&rot, "g_b")?;
    Ok(Se3::new(rot, Vec3::new(x, y, z)))
}

/// OBSW -> HLS, echoing the state's seq. Body: `f_b_hat[6]`, `tau_hat[n]`.
#[derive(Clone, Debug, PartialEq)]
pub struct ObswAnswer {
    /// The OBSW's spacecraft wrench `[f; n]` in `{B}`, N and N m.
    pub f_b_hat: Force,
    /// The OBSW's joint torques, N m (or N).
    pub tau_hat: Vec<f64>,
}

impl ObswAnswer {
    /// A zero answer of `n` joints.
    pub fn new(n: usize) -> Self {
        Self {
            f_b_hat: Force::zero(),
            tau_hat: vec![0.0; n],
        }
    }
    /// The encoded byte length.
    pub fn len(&self) -> usize {
        Self::len_for(self.tau_hat.len())
    }
    /// The encoded byte length of an answer of `n` joints.
    pub fn len_for(n: usize) -> usize {
        HEADER_LEN + 8 * (6 + n)
    }
    /// Always false: a packet has at least a header.
    pub fn is_empty(&self) -> bool {
        false
    }
    /// Encodes into `out`; `seq` echoes the answered [`ObswState`]'s. Returns the length.
    pub fn encode(&self, seq: u32, stamp_ns: u64, out: &mut [u8]) -> Result<usize, CodecError> {
        let n = self.tau_hat.len();
        check_joints(n)?;
        let len = self.len();
        check_out(out, len)?;
        Header::new(Kind::ObswAnswer, seq, n as u16, 0, stamp_ns).write(out)?;
        let mut w = Writer::new(out, HEADER_LEN);
        w.force("f_b_hat", &self.f_b_hat)?;
        w.block("tau_hat", &self.tau_hat)?;
        Ok(len)
    }
    /// Header checked (kind ObswAnswer, n == self.tau_hat.len()), length exact, every value
    /// finite. On error `self` is unchanged.
    pub fn decode(&mut self, buf: &[u8]) -> Result<Header, CodecError> {
        let n = self.tau_hat.len();
        let h = expect_header(buf, Kind::ObswAnswer, n, |_| Self::len_for(n))?;
        let mut r = Reader::body(buf);
        r.check("f_b_hat", 6)?;
        r.check("tau_hat", n)?;
        let mut r = Reader::body(buf);
        self.f_b_hat = r.force("f_b_hat")?;
        r.block("tau_hat", &mut self.tau_hat)?;
        Ok(h)
    }
}
