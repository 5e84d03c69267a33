//! The arm link (FRI-like, 1 kHz): the facility's measurements ([`ArmState`]) and the HLS's
//! joint torques answering them ([`ArmCommand`]).

use orbhls_core::Force;

use super::{
    check_blocks, check_joints, check_out, expect_header, CodecError, Header, Kind, Reader, Writer,
    FLAG_SAFE, FLAG_VELOCITY, HEADER_LEN,
};

/// Facility -> HLS, every cycle. Body: `q[n]`, `qd[n]` (if [`FLAG_VELOCITY`]),
/// `tau_measured[n]`, `wrench[6]` (f64 LE each; wrench force first, tool frame).
#[derive(Clone, Debug, PartialEq)]
pub struct ArmState {
    /// Joint positions, rad (or m).
    pub q: Vec<f64>,
    /// Whether the `qd` block is sent (header flag [`FLAG_VELOCITY`]).
    pub has_qd: bool,
    /// Joint velocities, rad/s (or m/s); zero after decoding a packet without them.
    pub qd: Vec<f64>,
    /// Measured joint torques, N m (or N).
    pub tau_measured: Vec<f64>,
    /// The F/T sensor's wrench `[f; n]` in the tool frame, N and N m.
    pub wrench: Force,
}

impl ArmState {
    /// A state of `n` joints, zero, with velocities.
    pub fn new(n: usize) -> Self {
        Self {
            q: vec![0.0; n],
            has_qd: true,
            qd: vec![0.0; n],
            tau_measured: vec![0.0; n],
            wrench: Force::zero(),
        }
    }
    /// The encoded byte length.
    pub fn len(&self) -> usize {
        Self::len_for(self.q.len(), self.has_qd)
    }
    /// The encoded byte length of a state of `n` joints, with or without velocities.
    pub fn len_for(n: usize, has_qd: bool) -> usize {
        HEADER_LEN + 8 * ((2 + usize::from(has_qd)) * n + 6)
    }
    /// Always false: a packet has at least a header.
    pub fn is_empty(&self) -> bool {
        false
    }
    /// Encodes into `out` with the given sequence counter and timestamp; returns the length.
    pub fn encode(&self, seq: u32, stamp_ns: u64, out: &mut [u8]) -> Result<usize, CodecError> {
        let n = self.q.len();
        check_joints(n)?;
        check_blocks(n, &[self.qd.len(), self.tau_measured.len()])?;
        let len = self.len();
        check_out(out, len)?;
        let flags = if self.has_qd { FLAG_VELOCITY } else { 0 };
        Header::new(Kind::ArmState, seq, n as u16, flags, stamp_ns).write(out)?;
        let mut w = Writer::new(out, HEADER_LEN);
        w.block("q", &self.q)?;
        if self.has_qd {
            w.block("qd", &self.qd)?;
        }
        w.block("tau_measured", &self.tau_measured)?;
        w.force("wrench", &self.wrench)?;
        Ok(len)
    }
    /// Header checked (kind ArmState, n == self.q.len()), body length exact (shorter: Short;
    /// longer than the declared body: CodecError::Length, class Malformed), every value finite.
    /// On error `self` is unchanged.
    pub fn decode(&mut self, buf: &[u8]) -> Result<Header, CodecError> {
        let n = self.q.len();
        check_blocks(n, &[self.qd.len(), self.tau_measured.len()])?;
        let has_qd = |h: &Header| h.flags & FLAG_VELOCITY != 0;
        let h = expect_header(buf, Kind::ArmState, n, |h| Self::len_for(n, has_qd(h)))?;
        self.check(buf, has_qd(&h))?;
        self.read(buf, has_qd(&h))?;
        Ok(h)
    }
    /// Checks every value of the body finite.
    fn check(&self, buf: &[u8], has_qd: bool) -> Result<(), CodecError> {
        let n = self.q.len();
        let mut r = Reader::body(buf);
        r.check("q", n)?;
        if has_qd {
            r.check("qd", n)?;
        }
        r.check("tau_measured", n)?;
        r.check("wrench", 6)
    }
    /// Reads the (checked) body into `self`.
    fn read(&mut self, buf: &[u8], has_qd: bool) -> Result<(), CodecError> {
        let mut r = Reader::body(buf);
        r.block("q", &mut self.q)?;
        self.has_qd = has_qd;
        if has_qd {
            r.block("qd", &mut self.qd)?;
        } else {
            self.qd.fill(0.0);
        }
        r.block("tau_measured", &mut self.tau_measured)?;
        self.wrench = r.force("wrench")?;
        Ok(())
    }
}

/// HLS -> facility, answering [`ArmState`] seq (echoes it). Body: `tau[n]`.
#[derive(Clone, Debug, PartialEq)]
pub struct ArmCommand {
    /// Joint torques, N m (or N).
    pub tau: Vec<f64>,
    /// The supervisor's safe command (header flag [`FLAG_SAFE`]).
    pub safe: bool,
}

impl ArmCommand {
    /// A zero command of `n` joints.
    pub fn new(n: usize) -> Self {
        Self {
            tau: vec![0.0; n],
            safe: false,
        }
    }
    /// The encoded byte length.
    pub fn len(&self) -> usize {
        Self::len_for(self.tau.len())
    }
    /// The encoded byte length of a command of `n` joints.
    pub fn len_for(n: usize) -> usize {
        HEADER_LEN + 8 * n
    }
    /// Always false: a packet has at least a header.
    pub fn is_empty(&self) -> bool {
        false
    }
    /// Encodes into `out`; `seq` echoes the answered [`ArmState`]'s. Returns the length.
    pub fn encode(&self, seq: u32, stamp_ns: u64, out: &mut [u8]) -> Result<usize, CodecError> {
        let n = self.tau.len();
        check_joints(n)?;
        let len = self.len();
        check_out(out, len)?;
        let flags = if self.safe { FLAG_SAFE } else { 0 };
        Header::new(Kind::ArmCommand, seq, n as u16, flags, stamp_ns).write(out)?;
        Writer::new(out, HEADER_LEN).block("tau", &self.tau)?;
        Ok(len)
    }
    /// Header checked (kind ArmCommand, n == self.tau.len()), length exact, every value
    /// finite. On error `self` is unchanged.
    pub fn decode(&mut self, buf: &[u8]) -> Result<Header, CodecError> {
        let n = self.tau.len();
        let h = expect_header(buf, Kind::ArmCommand, n, |_| Self::len_for(n))?;
        Reader::body(buf).check("tau", n)?;
        Reader::body(buf).block("tau", &mut self.tau)?;
        self.safe = h.flags & FLAG_SAFE != 0;
        Ok(h)
    }
}
