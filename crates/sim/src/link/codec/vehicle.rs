//! The vehicle link (RSI-like XML over UDP, every 4 ms): the facility's vehicle pose
//! ([`VehicleState`], root `<Rob>`) and the HLS's answer echoing its `IPOC` cycle counter
//! ([`VehicleCommand`], root `<Sen>`), a pose set-point (M3, P1), with its body twist as a
//! feed-forward where the HLS gives one, or a wrench (M2).
//!
//! Encoding formats into the caller's buffer through a `core::fmt::Write` cursor; decoding
//! scans the bytes as `str`. Numbers are written in the shortest form that parses back to the
//! same `f64` (`{:e}`), so the numbers round-trip exactly; a pose travels as a unit quaternion,
//! so its rotation round-trips to rounding. Nothing allocates.

use core::fmt::{self, Write};

use nalgebra::{Quaternion, Rotation3, UnitQuaternion};
use orbhls_core::spatial::{Mat3, Vec3};
use orbhls_core::{Force, Motion, Se3};

use super::{check_rotation, CodecError, MAX_PACKET, ROTATION_TOL, VERSION};

/// Facility -> HLS every 4 ms: the vehicle flange's pose `{B}` in the lab (inertial) frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VehicleState {
    /// The facility's cycle counter, echoed by the answer.
    pub ipoc: u64,
    /// The facility's timestamp, ns.
    pub stamp_ns: u64,
    /// Pose of `{B}` in the lab frame, m.
    pub pose: Se3,
}

/// What the HLS commands the vehicle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum VehicleSetpoint {
    /// A pose set-point of `{B}` in the lab frame (M3, P1), m.
    Pose(Se3),
    /// A pose set-point with the body twist of `{B}` as a feed-forward (`<Pose>` and
    /// `<Twist>`: m/s and rad/s, in `{B}`).
    PoseTwist(Se3, Motion),
    /// An actuation wrench `[f; n]` in `{B}` (impedance vehicle, M2), N and N m.
    Wrench(Force),
}

/// HLS -> facility, echoing the answered state's `IPOC`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VehicleCommand {
    /// The answered [`VehicleState`]'s cycle counter.
    pub ipoc: u64,
    /// The HLS's timestamp, ns.
    pub stamp_ns: u64,
    /// The set-point.
    pub setpoint: VehicleSetpoint,
}

/// A root element of the vehicle link.
struct Root {
    open: &'static str,
    close: &'static str,
    what: &'static str,
}

/// The state's root element.
const ROB: Root = Root {
    open: "<Rob",
    close: "</Rob>",
    what: "root element <Rob>",
};

/// The command's root element.
const SEN: Root = Root {
    open: "<Sen",
    close: "</Sen>",
    what: "root element <Sen>",
};

/// The attributes of `<Pose>` in order (translation, then quaternion `w, x, y, z`).
const POSE: [(&str, &str); 7] = [
    ("X", "attribute X of <Pose>"),
    ("Y", "attribute Y of <Pose>"),
    ("Z", "attribute Z of <Pose>"),
    ("Qw", "attribute Qw of <Pose>"),
    ("Qx", "attribute Qx of <Pose>"),
    ("Qy", "attribute Qy of <Pose>"),
    ("Qz", "attribute Qz of <Pose>"),
];

/// The attributes of `<Twist>` in order (linear, then angular velocity).
const TWIST: [(&str, &str); 6] = [
    ("Vx", "attribute Vx of <Twist>"),
    ("Vy", "attribute Vy of <Twist>"),
    ("Vz", "attribute Vz of <Twist>"),
    ("Wx", "attribute Wx of <Twist>"),
    ("Wy", "attribute Wy of <Twist>"),
    ("Wz", "attribute Wz of <Twist>"),
];

/// The attributes of `<Wrench>` in order (force, then moment).
const WRENCH: [(&str, &str); 6] = [
    ("Fx", "attribute Fx of <Wrench>"),
    ("Fy", "attribute Fy of <Wrench>"),
    ("Fz", "attribute Fz of <Wrench>"),
    ("Tx", "attribute Tx of <Wrench>"),
    ("Ty", "attribute Ty of <Wrench>"),
    ("Tz", "attribute Tz of <Wrench>"),
];

impl VehicleState {
    /// Encodes the XML message into `out`; returns its length.
    pub fn encode(&self, out: &mut [u8]) -> Result<usize, CodecError> {
        let mut c = Cursor::new(out);
        start(&mut c, &ROB, self.stamp_ns)?;
        write_pose(&mut c, &self.pose)?;
        end(&mut c, &ROB, self.ipoc)?;
        c.finish()
    }
    /// Decodes an XML message: size, version, elements, finite numbers, unit quaternion.
    pub fn decode(buf: &[u8]) -> Result<Self, CodecError> {
        let body = open(buf, &ROB)?;
        let stamp_ns = text_u64(body, "<Stamp>", "</Stamp>", "element <Stamp>")?;
        let pose_attrs = empty_element(body, "<Pose").ok_or(CodecError::Xml {
            what: "element <Pose>",
        })?;
        let pose = read_pose(pose_attrs)?;
        let ipoc = text_u64(body, "<IPOC>", "</IPOC>", "element <IPOC>")?;
        Ok(Self {
            ipoc,
            stamp_ns,
            pose,
        })
    }
}

impl VehicleCommand {
    /// Encodes the XML message into `out`; returns its length.
    pub fn encode(&self, out: &mut [u8]) -> Result<usize, CodecError> {
        let mut c = Cursor::new(out);
        start(&mut c, &SEN, self.stamp_ns)?;
        match &self.setpoint {
            VehicleSetpoint::Pose(g) => write_pose(&mut c, g)?,
            VehicleSetpoint::PoseTwist(g, v) => {
                write_pose(&mut c, g)?;
                write_twist(&mut c, v)?;
            }
            VehicleSetpoint::Wrench(f) => write_wrench(&mut c, f)?,
        }
        end(&mut c, &SEN, self.ipoc)?;
        c.finish()
    }
    /// Decodes an XML message: size, version, elements (exactly one of `<Pose>` and
    /// `<Wrench>`, `<Twist>` only with `<Pose>`), finite numbers, unit quaternion.
    pub fn decode(buf: &[u8]) -> Result<Self, CodecError> {
        let body = open(buf, &SEN)?;
        let stamp_ns = text_u64(body, "<Stamp>", "</Stamp>", "element <Stamp>")?;
        let setpoint = read_setpoint(body)?;
        let ipoc = text_u64(body, "<IPOC>", "</IPOC>", "element <IPOC>")?;
        Ok(Self {
            ipoc,
            stamp_ns,
            setpoint,
        })
    }
}

// ---------------------------------------------------------------------------------------------
// Encoding

/// A `fmt::Write` over a byte slice that counts what does not fit instead of failing.
struct Cursor<'a> {
    out: &'a mut [u8],
    len: usize,
}

impl<'a> Cursor<'a> {
    fn new(out: &'a mut [u8]) -> Self {
        Self { out, len: 0 }
    }
    /// The message's length, if it fits the buffer and [`MAX_PACKET`].
    fn finish(self) -> Result<usize, CodecError> {
        if self.len > MAX_PACKET {
            return Err(CodecError::Oversized {
                len: self.len,
                max: MAX_PACKET,
            });
        }
        if self.len > self.out.len() {
            return Err(CodecError::BufferTooSmall {
                need: self.len,
                have: self.out.len(),
            });
        }
        Ok(self.len)
    }
}

impl Write for Cursor<'_> {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        let end = self.len + s.len();
        if let Some(dst) = self.out.get_mut(self.len..end) {
            dst.copy_from_slice(s.as_bytes());
        }
        self.len = end;
        Ok(())
    }
}

/// Maps a formatting error (the cursor never fails) to a codec error.
fn fmt_err(_: fmt::Error) -> CodecError {
    CodecError::Xml {
        what: "formatted number",
    }
}

/// Writes the root's start tag and the `<Stamp>` element.
fn start(c: &mut Cursor<'_>, root: &Root, stamp_ns: u64) -> Result<(), CodecError> {
    write!(
        c,
        "{} Ver=\"{VERSION}\"><Stamp>{stamp_ns}</Stamp>",
        root.open
    )
    .map_err(fmt_err)
}

/// Writes the `<IPOC>` element and the root's end tag.
fn end(c: &mut Cursor<'_>, root: &Root, ipoc: u64) -> Result<(), CodecError> {
    write!(c, "<IPOC>{ipoc}</IPOC>{}", root.close).map_err(fmt_err)
}

/// Writes `<Pose .../>`: the translation and the rotation's unit quaternion.
fn write_pose(c: &mut Cursor<'_>, g: &Se3) -> Result<(), CodecError> {
    check_rotation(&g.rot, "Pose")?;
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(g.rot));
    let p = &g.trans;
    write_element(
        c,
        "<Pose",
        &POSE,
        &[p.x, p.y, p.z, q.w, q.i, q.j, q.k],
        "Pose",
    )
}

/// Writes `<Twist .../>`, linear velocity first.
fn write_twist(c: &mut Cursor<'_>, v: &Motion) -> Result<(), CodecError> {
    let (l, a) = (&v.lin, &v.ang);
    let x = [l.x, l.y, l.z, a.x, a.y, a.z];
    write_element(c, "<Twist", &TWIST, &x, "Twist")
}

/// Writes `<Wrench .../>`, force first.
fn write_wrench(c: &mut Cursor<'_>, f: &Force) -> Result<(), CodecError> {
    let (l, a) = (&f.lin, &f.ang);
    let v = [l.x, l.y, l.z, a.x, a.y, a.z];
    write_element(c, "<Wrench", &WRENCH, &v, "Wrench")
}

/// Writes an empty element whose attributes are finite numbers.
fn write_element(
    c: &mut Cursor<'_>,
    open: &str,
    attrs: &[(&str, &str)],
    values: &[f64],
    field: &'static str,
) -> Result<(), CodecError> {
    c.write_str(open).map_err(fmt_err)?;
    for (index, ((name, _), x)) in attrs.iter().zip(values).enumerate() {
        if !x.is_finite() {
            return Err(CodecError::NonFinite { field, index });
        }
        write!(c, " {name}=\"{x:e}\"").map_err(fmt_err)?;
    }
    c.write_str("/>").map_err(fmt_err)
}

// ---------------------------------------------------------------------------------------------
// Decoding

/// Checks the message's size, root element and version; returns the root's content.
fn open<'a>(buf: &'a [u8], root: &Root) -> Result<&'a str, CodecError> {
    if buf.len() > MAX_PACKET {
        return Err(CodecError::Oversized {
            len: buf.len(),
            max: MAX_PACKET,
        });
    }
    let short = CodecError::Short {
        len: buf.len(),
        need: buf.len() + root.close.len(),
    };
    let text = core::str::from_utf8(buf)
        .map_err(|_| CodecError::Xml { what: "UTF-8 text" })?
        .trim();
    // Empty, or cut within or right after the root's name.
    if root.open.starts_with(text) {
        return Err(short);
    }
    let bad_root = CodecError::Xml { what: root.what };
    let rest = text.strip_prefix(root.open).ok_or(bad_root.clone())?;
    if !rest.starts_with(|c: char| c.is_ascii_whitespace() || c == '>') {
        return Err(bad_root);
    }
    let tag_end = rest.find('>').ok_or(short.clone())?;
    check_version(rest.get(..tag_end).unwrap_or_default())?;
    let content = rest.get(tag_end + 1..).unwrap_or_default();
    content.strip_suffix(root.close).ok_or(short)
}

/// Checks the root's `Ver` attribute.
fn check_version(tag: &str) -> Result<(), CodecError> {
    let bad = CodecError::Xml {
        what: "attribute Ver of the root element",
    };
    let got: u16 = attr(tag, "Ver")
        .and_then(|v| v.trim().parse().ok())
        .ok_or(bad)?;
    if got != VERSION {
        return Err(CodecError::WrongVersion {
            got,
            expected: VERSION,
        });
    }
    Ok(())
}

/// The value of attribute `name` in a tag's attribute text (preceded by whitespace).
fn attr<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let bytes = tag.as_bytes();
    for (i, _) in tag.match_indices(name) {
        let spaced = i
            .checked_sub(1)
            .and_then(|j| bytes.get(j))
            .is_some_and(u8::is_ascii_whitespace);
        let value = tag
            .get(i + name.len()..)
            .and_then(|r| r.strip_prefix("=\""));
        if let (true, Some(v)) = (spaced, value) {
            return v.find('"').and_then(|end| v.get(..end));
        }
    }
    None
}

/// The attribute text of the first empty element `<Name .../>` in `body`.
fn empty_element<'a>(body: &'a str, open: &str) -> Option<&'a str> {
    for (i, _) in body.match_indices(open) {
        let rest = body.get(i + open.len()..)?;
        if rest.starts_with(|c: char| c.is_ascii_whitespace()) {
            return rest.find("/>").and_then(|end| rest.get(..end));
        }
    }
    None
}

/// The unsigned integer content of the first element `open ... close` in `body`.
fn text_u64(body: &str, open: &str, close: &str, what: &'static str) -> Result<u64, CodecError> {
    let bad = CodecError::Xml { what };
    let start = body.find(open).ok_or(bad.clone())? + open.len();
    let rest = body.get(start..).ok_or(bad.clone())?;
    let end = rest.find(close).ok_or(bad.clone())?;
    let text = rest.get(..end).ok_or(bad.clone())?;
    text.trim().parse().map_err(|_| bad)
}

/// Reads `N` finite numbers from the attributes of an element.
fn numbers<const N: usize>(
    tag: &str,
    attrs: &[(&str, &'static str); N],
    field: &'static str,
) -> Result<[f64; N], CodecError> {
    let mut v = [0.0; N];
    for (index, (slot, (name, what))) in v.iter_mut().zip(attrs).enumerate() {
        let bad = CodecError::Xml { what };
        let x: f64 = attr(tag, name)
            .and_then(|s| s.trim().parse().ok())
            .ok_or(bad)?;
        if !x.is_finite() {
            return Err(CodecError::NonFinite { field, index });
        }
        *slot = x;
    }
    Ok(v)
}

/// Reads a pose from the attributes of `<Pose>`; the quaternion must be of unit norm.
fn read_pose(tag: &str) -> Result<Se3, CodecError> {
    let [x, y, z, w, i, j, k] = numbers(tag, &POSE, "Pose")?;
    let q = Quaternion::new(w, i, j, k);
    if (q.norm() - 1.0).abs() > ROTATION_TOL {
        return Err(CodecError::NotRotation { field: "Pose" });
    }
    let rot: Mat3 = UnitQuaternion::new_normalize(q)
        .to_rotation_matrix()
        .into_inner();
    Ok(Se3::new(rot, Vec3::new(x, y, z)))
}

/// Reads a wrench from the attributes of `<Wrench>`.
fn read_wrench(tag: &str) -> Result<Force, CodecError> {
    let [fx, fy, fz, tx, ty, tz] = numbers(tag, &WRENCH, "Wrench")?;
    Ok(Force::new(Vec3::new(fx, fy, fz), Vec3::new(tx, ty, tz)))
}

/// Reads a twist from the attributes of `<Twist>`.
fn read_twist(tag: &str) -> Result<Motion, CodecError> {
    let [vx, vy, vz, wx, wy, wz] = numbers(tag, &TWIST, "Twist")?;
    Ok(Motion::new(Vec3::new(vx, vy, vz), Vec3::new(wx, wy, wz)))
}

/// Reads the command's set-point: exactly one of `<Pose>` and `<Wrench>`, and `<Twist>`
/// only with `<Pose>`.
fn read_setpoint(body: &str) -> Result<VehicleSetpoint, CodecError> {
    let twist = empty_element(body, "<Twist");
    match (
        empty_element(body, "<Pose"),
        empty_element(body, "<Wrench"),
        twist,
    ) {
        (Some(p), None, None) => read_pose(p).map(VehicleSetpoint::Pose),
        (Some(p), None, Some(v)) => Ok(VehicleSetpoint::PoseTwist(read_pose(p)?, read_twist(v)?)),
        (None, Some(w), None) => read_wrench(w).map(VehicleSetpoint::Wrench),
        _ => Err(CodecError::Xml {
            what: "set-point (exactly one element <Pose> or <Wrench>; <Twist> only with <Pose>)",
        }),
    }
}
