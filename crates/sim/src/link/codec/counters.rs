//! The counters of one link: packets received, accepted, answered, lost, late, repeated, out
//! of order, and refused by class.

use serde::{Deserialize, Serialize};

use super::{Arrival, BadPacket, CodecError};

/// Packet counts of one link.
///
/// Every datagram read is counted once in `received`, by exactly one of [`LinkCounters::bad`]
/// (a refused packet) and [`LinkCounters::arrival`] (a decoded one), so that
/// `received = accepted + duplicate + out_of_order + short + oversized + wrong_version +
/// malformed`. `answered` and `late` are the caller's to count.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LinkCounters {
    /// Datagrams read, good or bad.
    pub received: u64,
    /// Decoded packets that were new (first, next or after a gap).
    pub accepted: u64,
    /// Answers sent.
    pub answered: u64,
    /// Packets skipped by the sequence counter (the sum of the gaps).
    pub missed: u64,
    /// Packets that arrived after their deadline.
    pub late: u64,
    /// Repeats of the newest packet.
    pub duplicate: u64,
    /// Packets older than the newest.
    pub out_of_order: u64,
    /// Refused: truncated.
    pub short: u64,
    /// Refused: longer than `MAX_PACKET`.
    pub oversized: u64,
    /// Refused: another protocol version.
    pub wrong_version: u64,
    /// Refused: any other defect.
    pub malformed: u64,
}

impl LinkCounters {
    /// Counts a refused packet under its class.
    pub fn bad(&mut self, e: &CodecError) {
        self.received += 1;
        let class = match e.class() {
            BadPacket::Short => &mut self.short,
            BadPacket::Oversized => &mut self.oversized,
            BadPacket::WrongVersion => &mut self.wrong_version,
            BadPacket::Malformed => &mut self.malformed,
        };
        *class += 1;
    }
    /// Counts a decoded packet by its arrival.
    pub fn arrival(&mut self, a: Arrival) {
        self.received += 1;
        match a {
            Arrival::First | Arrival::Next => self.accepted += 1,
            Arrival::Gap { missed } => {
                self.accepted += 1;
                self.missed += u64::from(missed);
            }
            Arrival::Duplicate => self.duplicate += 1,
            Arrival::Stale => self.out_of_order += 1,
        }
    }
    /// The refused packets, all classes.
    pub fn refused(&self) -> u64 {
        self.short + self.oversized + self.wrong_version + self.malformed
    }
}
