//! Wire codecs of the HLS's links (`docs/protocol.md`): the binary packet frame shared by the
//! arm link ([`arm`]) and the OBSW link ([`obsw`]), the XML messages of the vehicle link
//! ([`vehicle`]), sequence tracking ([`sequence`]) and the per-link counters ([`counters`]).
//!
//! Every binary packet is a [`HEADER_LEN`]-byte header (little-endian: magic, version, kind,
//! sequence counter, joint count, flags, timestamp) followed by a body of `f64` blocks whose
//! length the header determines. Encoding and decoding write into buffers and messages the
//! caller preallocated: nothing here allocates, and no input makes it panic. Every decoded
//! number is checked finite and every decoded rotation orthonormal, so a NaN or a sheared
//! frame never reaches a command; a failed decode leaves the message unchanged.

pub mod arm;
pub mod counters;
pub mod obsw;
pub mod sequence;
pub mod vehicle;

pub use arm::{ArmCommand, ArmState};
pub use counters::LinkCounters;
pub use obsw::{ObswAnswer, ObswState};
pub use sequence::{Arrival, SeqTracker};
pub use vehicle::{VehicleCommand, VehicleSetpoint, VehicleState};

use orbhls_core::spatial::{Mat3, Vec3};
use orbhls_core::{Force, Motion};
use thiserror::Error;

/// The first four bytes of every binary packet.
pub const MAGIC: [u8; 4] = *b"OHLS";
/// The protocol version of this codec; a packet of another version is refused.
pub const VERSION: u16 = 1;
/// The header's length in bytes: magic 4, version u16, kind u16, seq u32, n u16, flags u16,
/// stamp_ns u64.
pub const HEADER_LEN: usize = 24;
/// The longest packet (one Ethernet-MTU UDP payload); a longer one is [`CodecError::Oversized`].
pub const MAX_PACKET: usize = 1472;
/// The most joints a packet may carry.
pub const MAX_JOINTS: usize = 32;
/// [`Kind::ArmState`] flag: the `qd` block is present.
pub const FLAG_VELOCITY: u16 = 1;
/// [`Kind::ArmCommand`] flag: the supervisor's safe command (watchdog or fault).
pub const FLAG_SAFE: u16 = 1;
/// Tolerance of the rotation check: `max |RᵀR − I|` and `|det R − 1|` (and `| |q| − 1 |` for
/// a quaternion).
pub const ROTATION_TOL: f64 = 1e-9;

/// The kind of a binary packet (header bytes 6..8).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u16)]
pub enum Kind {
    /// Facility → HLS: the arm's measurements ([`ArmState`]).
    ArmState = 1,
    /// HLS → facility: the joint torques ([`ArmCommand`]).
    ArmCommand = 2,
    /// HLS → OBSW: the orbital robot's state ([`ObswState`]).
    ObswState = 3,
    /// OBSW → HLS: the OBSW's efforts ([`ObswAnswer`]).
    ObswAnswer = 4,
    /// Either side: opens a link (header only).
    Hello = 5,
    /// Either side: closes a link (header only).
    Bye = 6,
}

impl Kind {
    /// The kind of a wire code, `None` for an unknown one.
    pub fn from_code(code: u16) -> Option<Kind> {
        match code {
            1 => Some(Kind::ArmState),
            2 => Some(Kind::ArmCommand),
            3 => Some(Kind::ObswState),
            4 => Some(Kind::ObswAnswer),
            5 => Some(Kind::Hello),
            6 => Some(Kind::Bye),
            _ => None,
        }
    }
    /// The wire code.
    pub fn code(self) -> u16 {
        self as u16
    }
}

/// The header of a binary packet, after the magic and version.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Header {
    /// What the body holds.
    pub kind: Kind,
    /// Sequence counter; an answer echoes the seq of the packet it answers.
    pub seq: u32,
    /// Joint count of the body's joint blocks.
    pub n: u16,
    /// Kind-specific flags ([`FLAG_VELOCITY`], [`FLAG_SAFE`]).
    pub flags: u16,
    /// The sender's timestamp, ns.
    pub stamp_ns: u64,
}

impl Header {
    /// A header from its fields.
    pub fn new(kind: Kind, seq: u32, n: u16, flags: u16, stamp_ns: u64) -> Self {
        Self {
            kind,
            seq,
            n,
            flags,
            stamp_ns,
        }
    }
    /// Writes the [`HEADER_LEN`] header bytes at the start of `out`.
    pub fn write(&self, out: &mut [u8]) -> Result<(), CodecError> {
        check_out(out, HEADER_LEN)?;
        let mut w = Writer::new(out, 0);
        w.bytes(&MAGIC)?;
        w.bytes(&VERSION.to_le_bytes())?;
        w.bytes(&self.kind.code().to_le_bytes())?;
        w.bytes(&self.seq.to_le_bytes())?;
        w.bytes(&self.n.to_le_bytes())?;
        w.bytes(&self.flags.to_le_bytes())?;
        w.bytes(&self.stamp_ns.to_le_bytes())
    }
}

/// Reads and checks the header (length, MAX_PACKET, magic, version, known kind).
pub fn peek_header(buf: &[u8]) -> Result<Header, CodecError> {
    if buf.len() > MAX_PACKET {
        return Err(CodecError::Oversized {
            len: buf.len(),
            max: MAX_PACKET,
        });
    }
    let short = CodecError::Short {
        len: buf.len(),
        need: HEADER_LEN,
    };
    let head = buf.get(..HEADER_LEN).ok_or(short)?;
    if head.get(..4) != Some(&MAGIC[..]) {
        return Err(CodecError::BadMagic);
    }
    let version = read_u16(head, 4)?;
    if version != VERSION {
        return Err(CodecError::WrongVersion {
            got: version,
            expected: VERSION,
        });
    }
    let code = read_u16(head, 6)?;
    let kind = Kind::from_code(code).ok_or(CodecError::UnknownKind { got: code })?;
    Ok(Header::new(
        kind,
        read_u32(head, 8)?,
        read_u16(head, 12)?,
        read_u16(head, 14)?,
        read_u64(head, 16)?,
    ))
}

/// Writes a header-only [`Kind::Hello`] or [`Kind::Bye`] packet for `n` joints; returns its
/// length ([`HEADER_LEN`]).
pub fn encode_control(
    kind: Kind,
    seq: u32,
    n: u16,
    stamp_ns: u64,
    out: &mut [u8],
) -> Result<usize, CodecError> {
    if !matches!(kind, Kind::Hello | Kind::Bye) {
        return Err(CodecError::WrongKind {
            got: kind,
            expected: Kind::Hello,
        });
    }
    Header::new(kind, seq, n, 0, stamp_ns).write(out)?;
    Ok(HEADER_LEN)
}

/// Reads a [`Kind::Hello`] or [`Kind::Bye`] packet: the header checked, no body.
pub fn decode_control(buf: &[u8]) -> Result<Header, CodecError> {
    let h = peek_header(buf)?;
    if !matches!(h.kind, Kind::Hello | Kind::Bye) {
        return Err(CodecError::WrongKind {
            got: h.kind,
            expected: Kind::Hello,
        });
    }
    check_len(buf, HEADER_LEN)?;
    Ok(h)
}

/// Why a packet was refused, or a message could not be encoded.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CodecError {
    /// Fewer bytes than the header or the declared body need (or an empty or truncated XML
    /// message; `need` is then a lower bound).
    #[error("packet of {len} bytes, {need} needed")]
    Short {
        /// Bytes received.
        len: usize,
        /// Bytes needed.
        need: usize,
    },
    /// More than [`MAX_PACKET`] bytes.
    #[error("packet of {len} bytes, longer than the maximum of {max}")]
    Oversized {
        /// Bytes received (or to be sent).
        len: usize,
        /// The maximum, [`MAX_PACKET`].
        max: usize,
    },
    /// The first four bytes are not [`MAGIC`].
    #[error("bad magic: the packet does not start with \"OHLS\"")]
    BadMagic,
    /// Another protocol version.
    #[error("protocol version {got}, version {expected} expected")]
    WrongVersion {
        /// The packet's version.
        got: u16,
        /// This codec's [`VERSION`].
        expected: u16,
    },
    /// A kind code no [`Kind`] has.
    #[error("unknown packet kind {got}")]
    UnknownKind {
        /// The kind code.
        got: u16,
    },
    /// A known kind, but not the one this decoder reads.
    #[error("packet kind {got:?}, {expected:?} expected")]
    WrongKind {
        /// The packet's kind.
        got: Kind,
        /// The kind expected.
        expected: Kind,
    },
    /// The packet's joint count `n` is not the receiver's (or a message's blocks disagree on
    /// it, or it exceeds [`MAX_JOINTS`], then `expected` is that bound).
    #[error("joint count {got}, {expected} expected")]
    JointCount {
        /// The packet's (or the block's) joint count.
        got: usize,
        /// The receiver's joint count.
        expected: usize,
    },
    /// A NaN or an infinity in a block.
    #[error("non-finite value in {field}[{index}]")]
    NonFinite {
        /// The block (or XML element).
        field: &'static str,
        /// The index within the block.
        index: usize,
    },
    /// The output buffer cannot hold the encoded message.
    #[error("output buffer of {have} bytes, {need} needed")]
    BufferTooSmall {
        /// Bytes the message needs.
        need: usize,
        /// Bytes the buffer has.
        have: usize,
    },
    /// Vehicle link: a missing or malformed element or attribute, named by `what`.
    #[error("vehicle XML: missing or malformed {what}")]
    Xml {
        /// The element or attribute.
        what: &'static str,
    },
    /// Bytes after the body the header declares.
    #[error("packet of {got} bytes, longer than the {expected} bytes its header declares")]
    Length {
        /// Bytes received.
        got: usize,
        /// Bytes declared (header and body).
        expected: usize,
    },
    /// A rotation that is not orthonormal with det +1 (to [`ROTATION_TOL`]), or a quaternion
    /// that is not of unit norm.
    #[error("{field} is not a rotation (orthonormal with det +1 to 1e-9)")]
    NotRotation {
        /// The pose field.
        field: &'static str,
    },
}

/// The class a bad packet is counted under.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BadPacket {
    /// Shorter than its header or declared body (truncated).
    Short,
    /// Longer than [`MAX_PACKET`].
    Oversized,
    /// Another protocol version.
    WrongVersion,
    /// Anything else: bad magic, unknown or wrong kind, joint count, non-finite value, not a
    /// rotation, trailing bytes, malformed XML.
    Malformed,
}

impl CodecError {
    /// The class this error is counted under.
    pub fn class(&self) -> BadPacket {
        match self {
            CodecError::Short { .. } => BadPacket::Short,
            CodecError::Oversized { .. } => BadPacket::Oversized,
            CodecError::WrongVersion { .. } => BadPacket::WrongVersion,
            _ => BadPacket::Malformed,
        }
    }
}

/// Checks a rotation matrix: `max |RᵀR − I| ≤ ROTATION_TOL` and `|det R − 1| ≤ ROTATION_TOL`.
pub fn check_rotation(r: &Mat3, field: &'static str) -> Result<(), CodecError> {
    let e = r.transpose() * r - Mat3::identity();
    let orthonormal = e.iter().all(|x| x.abs() <= ROTATION_TOL);
    if orthonormal && (r.determinant() - 1.0).abs() <= ROTATION_TOL {
        Ok(())
    } else {
        Err(CodecError::NotRotation { field })
    }
}

// ---------------------------------------------------------------------------------------------
// Little-endian helpers

/// The `N` bytes at `at`, or [`CodecError::Short`].
fn read_array<const N: usize>(buf: &[u8], at: usize) -> Result<[u8; N], CodecError> {
    let short = CodecError::Short {
        len: buf.len(),
        need: at + N,
    };
    let bytes = buf.get(at..at + N).ok_or(short.clone())?;
    bytes.try_into().map_err(|_| short)
}

/// The `u16` at `at`.
fn read_u16(buf: &[u8], at: usize) -> Result<u16, CodecError> {
    read_array(buf, at).map(u16::from_le_bytes)
}

/// The `u32` at `at`.
fn read_u32(buf: &[u8], at: usize) -> Result<u32, CodecError> {
    read_array(buf, at).map(u32::from_le_bytes)
}

/// The `u64` at `at`.
fn read_u64(buf: &[u8], at: usize) -> Result<u64, CodecError> {
    read_array(buf, at).map(u64::from_le_bytes)
}

/// Checks that `buf` is exactly `total` bytes: fewer is [`CodecError::Short`], more is
/// [`CodecError::Length`].
fn check_len(buf: &[u8], total: usize) -> Result<(), CodecError> {
    use std::cmp::Ordering;
    match buf.len().cmp(&total) {
        Ordering::Less => Err(CodecError::Short {
            len: buf.len(),
            need: total,
        }),
        Ordering::Greater => Err(CodecError::Length {
            got: buf.len(),
            expected: total,
        }),
        Ordering::Equal => Ok(()),
    }
}

/// The header of a packet of `kind` for `n` joints whose total length is `total(header)`,
/// all checked: header, kind, joint count, exact length.
fn expect_header(
    buf: &[u8],
    kind: Kind,
    n: usize,
    total: impl Fn(&Header) -> usize,
) -> Result<Header, CodecError> {
    check_joints(n)?;
    let h = peek_header(buf)?;
    if h.kind != kind {
        return Err(CodecError::WrongKind {
            got: h.kind,
            expected: kind,
        });
    }
    if usize::from(h.n) != n {
        return Err(CodecError::JointCount {
            got: usize::from(h.n),
            expected: n,
        });
    }
    check_len(buf, total(&h))?;
    Ok(h)
}

/// Checks that a message's joint count is at most [`MAX_JOINTS`].
fn check_joints(n: usize) -> Result<(), CodecError> {
    if n > MAX_JOINTS {
        return Err(CodecError::JointCount {
            got: n,
            expected: MAX_JOINTS,
        });
    }
    Ok(())
}

/// Checks that every block of `blocks` has the length `n`.
fn check_blocks(n: usize, blocks: &[usize]) -> Result<(), CodecError> {
    match blocks.iter().find(|&&len| len != n) {
        Some(&len) => Err(CodecError::JointCount {
            got: len,
            expected: n,
        }),
        None => Ok(()),
    }
}

/// Checks the output buffer's size for a message of `need` bytes.
fn check_out(out: &[u8], need: usize) -> Result<(), CodecError> {
    if out.len() < need {
        return Err(CodecError::BufferTooSmall {
            need,
            have: out.len(),
        });
    }
    Ok(())
}

/// Reads consecutive little-endian `f64` blocks, each checked finite.
struct Reader<'a> {
    buf: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    /// A reader of the body of `buf` (after the header).
    fn body(buf: &'a [u8]) -> Self {
        Self {
            buf,
            at: HEADER_LEN,
        }
    }
    /// The next value, element `index` of `field`.
    fn value(&mut self, field: &'static str, index: usize) -> Result<f64, CodecError> {
        let x = f64::from_le_bytes(read_array(self.buf, self.at)?);
        self.at += 8;
        if x.is_finite() {
            Ok(x)
        } else {
            Err(CodecError::NonFinite { field, index })
        }
    }
    /// Skips a block of `len` values, checking each.
    fn check(&mut self, field: &'static str, len: usize) -> Result<(), CodecError> {
        for i in 0..len {
            self.value(field, i)?;
        }
        Ok(())
    }
    /// Reads a block into `dst`.
    fn block(&mut self, field: &'static str, dst: &mut [f64]) -> Result<(), CodecError> {
        for (i, d) in dst.iter_mut().enumerate() {
            *d = self.value(field, i)?;
        }
        Ok(())
    }
    /// Reads a fixed-size block.
    fn array<const N: usize>(&mut self, field: &'static str) -> Result<[f64; N], CodecError> {
        let mut a = [0.0; N];
        self.block(field, &mut a)?;
        Ok(a)
    }
    /// Reads a wrench `[f; n]`.
    fn force(&mut self, field: &'static str) -> Result<Force, CodecError> {
        let [a, b, c, d, e, f] = self.array(field)?;
        Ok(Force::new(Vec3::new(a, b, c), Vec3::new(d, e, f)))
    }
    /// Reads a twist `[v; ω]`.
    fn motion(&mut self, field: &'static str) -> Result<Motion, CodecError> {
        let [a, b, c, d, e, f] = self.array(field)?;
        Ok(Motion::new(Vec3::new(a, b, c), Vec3::new(d, e, f)))
    }
}

/// Writes consecutive little-endian values into a buffer, `f64` checked finite.
struct Writer<'a> {
    out: &'a mut [u8],
    at: usize,
}

impl<'a> Writer<'a> {
    /// A writer at byte `at` of `out`.
    fn new(out: &'a mut [u8], at: usize) -> Self {
        Self { out, at }
    }
    /// Writes raw bytes.
    fn bytes(&mut self, b: &[u8]) -> Result<(), CodecError> {
        let have = self.out.len();
        let need = self.at + b.len();
        let dst = self
            .out
            .get_mut(self.at..need)
            .ok_or(CodecError::BufferTooSmall { need, have })?;
        dst.copy_from_slice(b);
        self.at = need;
        Ok(())
    }
    /// Writes a block of finite values.
    fn block(&mut self, field: &'static str, src: &[f64]) -> Result<(), CodecError> {
        for (index, x) in src.iter().enumerate() {
            if !x.is_finite() {
                return Err(CodecError::NonFinite { field, index });
            }
            self.bytes(&x.to_le_bytes())?;
        }
        Ok(())
    }
    /// Writes a wrench `[f; n]`.
    fn force(&mut self, field: &'static str, f: &Force) -> Result<(), CodecError> {
        let (l, a) = (&f.lin, &f.ang);
        self.block(field, &[l.x, l.y, l.z, a.x, a.y, a.z])
    }
    /// Writes a twist `[v; ω]`.
    fn motion(&mut self, field: &'static str, m: &Motion) -> Result<(), CodecError> {
        let (l, a) = (&m.lin, &m.ang);
        self.block(field, &[l.x, l.y, l.z, a.x, a.y, a.z])
    }
}
