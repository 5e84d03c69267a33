//! The HLS's network links: the facility robot controller (clock master, over UDP) and the
//! on-board software when it runs on a computer of its own.
//!
//! [`codec`] holds the wire formats, specified for other implementers in `docs/protocol.md`.

pub mod codec;
