//! Sequence tracking of a link's packets: in order, lost, repeated or late, with the `u32`
//! counter's wrap-around handled by serial-number arithmetic (RFC 1982).

/// How a packet's sequence counter relates to the newest one seen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Arrival {
    /// The first packet seen.
    First,
    /// The successor of the newest.
    Next,
    /// Newer than the successor: `missed` packets were lost (or are late).
    Gap {
        /// The packets skipped.
        missed: u32,
    },
    /// The newest again.
    Duplicate,
    /// Older than the newest seen (out of order; also an old duplicate).
    Stale,
}

/// The newest sequence counter of a link.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SeqTracker {
    newest: Option<u32>,
}

impl SeqTracker {
    /// A tracker that has seen nothing.
    pub fn new() -> Self {
        Self { newest: None }
    }
    /// Classifies `seq` and, when it is newer, makes it the newest.
    ///
    /// `seq` is newer than the newest `s` when `seq − s` (mod 2³²) is in `1..2³¹`, older when
    /// it is in `2³¹..2³²` (the half-way distance 2³¹, undefined in RFC 1982, counts as older).
    pub fn classify(&mut self, seq: u32) -> Arrival {
        let Some(newest) = self.newest else {
            self.newest = Some(seq);
            return Arrival::First;
        };
        let ahead = seq.wrapping_sub(newest);
        let arrival = match ahead {
            0 => Arrival::Duplicate,
            1 => Arrival::Next,
            d if d < 1 << 31 => Arrival::Gap { missed: d - 1 },
            _ => Arrival::Stale,
        };
        if matches!(arrival, Arrival::Next | Arrival::Gap { .. }) {
            self.newest = Some(seq);
        }
        arrival
    }
    /// The newest sequence counter seen, if any.
    pub fn last(&self) -> Option<u32> {
        self.newest
    }
    /// Forgets every packet seen (a new session of the link).
    pub fn reset(&mut self) {
        self.newest = None;
    }
}
