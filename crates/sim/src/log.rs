//! MCAP logs of a run: JSON messages with JSON-schema schemas (viewable in Foxglove), one
//! message per channel per control period, stamped with the simulated time
//! (`log_time = publish_time = t` in ns). Chunks are uncompressed.
//!
//! Channels: `/orbital_state` (the HLS's `g_b, V_b, μ, 𝒥, q, q̇`), `/reference_state`,
//! `/obsw_command`, `/facility_command`, `/measurement`, `/contact` (true wrench at the tool
//! and status, of the facility and of the reference), `/plant_state` (the facility's true
//! joints and vehicle, and the momentum map measured on it), `/tf`
//! (`foxglove.FrameTransforms`: the HLS's spacecraft and arm under `hls/`, the reference under
//! `reference/`, the facility under `facility/`, all from the frame `world`) and
//! `/contact/power` (the energy balance of the HLS run and of the reference: the power of the
//! external wrench, its work so far, the kinetic energy of the orbital robot, the work of the
//! OBSW's actuation and the energy created, see [`crate::energy::EnergyBalance`]).
//!
//! The modalities with a passivity observer (M1, M3) add `/hls/passivity` (schema
//! `orbhls.Passivity`: the observed energy, the kinetic energy, the port work and the
//! controller's damping and dissipation of every period).
//!
//! A run over the arm link (`orbhls hls connect`) adds [`LINK_TOPIC`] (`/link/arm`, schema
//! `orbhls.LinkPeriod`: the cycle, whether it was missed, the reading's arrival interval and
//! the time to its answer, µs), one message per period.
//!
//! A run that faults adds the channel [`FAULT_TOPIC`] (`/safety/fault`, schema
//! `orbhls.SafetyFault`: `t`, `quantity`, `index`, `value`, `limit`, `message`) with one
//! message per fault, stamped with the period in which it was detected.

mod messages;
mod schemas;
mod tf;

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use mcap::records::MessageHeader;
use mcap::{WriteOptions, Writer};
use serde::Serialize;

use crate::error::{Result, SimError};
use crate::metrics::FaultRecord;
pub use messages::StepRecord;
pub use tf::TransformTree;

/// The channels, in the order of [`TOPICS`].
pub const TOPICS: [&str; 9] = [
    "/orbital_state",
    "/reference_state",
    "/obsw_command",
    "/facility_command",
    "/measurement",
    "/contact",
    "/plant_state",
    "/tf",
    "/contact/power",
];

/// The channel of the passivity observer (M1, M3).
pub const PASSIVITY_TOPIC: &str = "/hls/passivity";

/// The channel of the safety supervisor's faults (created at the first fault).
pub const FAULT_TOPIC: &str = "/safety/fault";

/// The topic of the arm link's timing, per period (a run over the link).
pub const LINK_TOPIC: &str = "/link/arm";

/// An open MCAP log.
pub struct McapLog {
    writer: Writer<BufWriter<File>>,
    path: String,
    channels: [u16; 9],
    sequence: u32,
    buf: Vec<u8>,
    tf: TransformTree,
    fault_channel: Option<u16>,
    passivity_channel: Option<u16>,
    link_channel: Option<u16>,
}

fn output_error(path: &str, e: impl std::fmt::Display) -> SimError {
    SimError::Output {
        path: path.to_string(),
        message: e.to_string(),
    }
}

impl McapLog {
    /// Creates the log at `path` with its schemas and channels; `tf` names the frames.
    pub fn create(
        path: &Path,
        tf: TransformTree,
        metadata: &BTreeMap<String, String>,
    ) -> Result<Self> {
        let p = path.display().to_string();
        let file = File::create(path).map_err(|e| output_error(&p, e))?;
        let options = WriteOptions::new().compression(None).profile("");
        let mut writer = options
            .create(BufWriter::new(file))
            .map_err(|e| output_error(&p, e))?;
        let mut channels = [0u16; 9];
        for (i, topic) in TOPICS.iter().enumerate() {
            let (name, schema) = schemas::for_topic(topic);
            let data = serde_json::to_vec(&schema).map_err(|e| output_error(&p, e))?;
            let sid = writer
                .add_schema(name, "jsonschema", &data)
                .map_err(|e| output_error(&p, e))?;
            channels[i] = writer
                .add_channel(sid, topic, "json", &BTreeMap::new())
                .map_err(|e| output_error(&p, e))?;
        }
        writer
            .write_metadata(&mcap::records::Metadata {
                name: "orbhls".into(),
                metadata: metadata.clone(),
            })
            .map_err(|e| output_error(&p, e))?;
        Ok(Self {
            writer,
            path: p,
            channels,
            sequence: 0,
            buf: Vec::with_capacity(16 * 1024),
            tf,
            fault_channel: None,
            passivity_channel: None,
            link_channel: None,
        })
    }

    fn write<T: Serialize>(&mut self, channel: usize, t_ns: u64, msg: &T) -> Result<()> {
        self.write_on(self.channels[channel], t_ns, msg)
    }

    fn write_on<T: Serialize>(&mut self, channel_id: u16, t_ns: u64, msg: &T) -> Result<()> {
        self.buf.clear();
        serde_json::to_writer(&mut self.buf, msg).map_err(|e| output_error(&self.path, e))?;
        let header = MessageHeader {
            channel_id,
            sequence: self.sequence,
            log_time: t_ns,
            publish_time: t_ns,
        };
        self.writer
            .write_to_known_channel(&header, &self.buf)
            .map_err(|e| output_error(&self.path, e))
    }

    /// Writes one message on every channel for the period starting at `t`.
    pub fn write_step(&mut self, r: &StepRecord) -> Result<()> {
        let t_ns = (r.t * 1e9).round() as u64;
        self.write(0, t_ns, &messages::state(r.t, r.hls))?;
        self.write(1, t_ns, &messages::state(r.t, r.reference))?;
        self.write(2, t_ns, &messages::obsw(r.t, r.obsw))?;
        self.write(3, t_ns, &messages::facility(r.t, r.facility))?;
        self.write(4, t_ns, &messages::measurement(r.t, r.measurement))?;
        self.write(5, t_ns, &messages::contact(r))?;
        self.write(6, t_ns, &messages::plant(r))?;
        if let Some(p) = &r.passivity {
            let c = self.passivity_channel()?;
            self.write_on(c, t_ns, &messages::passivity(r.t, p))?;
        }
        if let Some(l) = &r.link {
            let c = self.added_channel(LINK_TOPIC)?;
            self.write_on(c, t_ns, &messages::link(r.t, l))?;
        }
        self.tf.update(r)?;
        self.buf.clear();
        serde_json::to_writer(&mut self.buf, &self.tf.message(t_ns))
            .map_err(|e| output_error(&self.path, e))?;
        let header = MessageHeader {
            channel_id: self.channels[7],
            sequence: self.sequence,
            log_time: t_ns,
            publish_time: t_ns,
        };
        self.writer
            .write_to_known_channel(&header, &self.buf)
            .map_err(|e| output_error(&self.path, e))?;
        self.write(8, t_ns, &messages::power(r))?;
        self.sequence = self.sequence.wrapping_add(1);
        Ok(())
    }

    /// The passivity channel, added at its first message.
    fn passivity_channel(&mut self) -> Result<u16> {
        if let Some(c) = self.passivity_channel {
            return Ok(c);
        }
        let c = self.add_channel(PASSIVITY_TOPIC)?;
        self.passivity_channel = Some(c);
        Ok(c)
    }

    /// The link channel, added at its first message.
    fn added_channel(&mut self, topic: &'static str) -> Result<u16> {
        if let Some(c) = self.link_channel {
            return Ok(c);
        }
        let c = self.add_channel(topic)?;
        self.link_channel = Some(c);
        Ok(c)
    }

    /// Adds the schema and the channel of `topic`.
    fn add_channel(&mut self, topic: &'static str) -> Result<u16> {
        let (name, schema) = schemas::for_topic(topic);
        let data = serde_json::to_vec(&schema).map_err(|e| output_error(&self.path, e))?;
        let sid = self
            .writer
            .add_schema(name, "jsonschema", &data)
            .map_err(|e| output_error(&self.path, e))?;
        let c = self
            .writer
            .add_channel(sid, topic, "json", &BTreeMap::new())
            .map_err(|e| output_error(&self.path, e))?;
        Ok(c)
    }

    /// Writes a fault of the safety supervisor on [`FAULT_TOPIC`], and flushes the file so
    /// that everything up to the fault is on disk.
    pub fn write_fault(&mut self, f: &FaultRecord) -> Result<()> {
        let channel = match self.fault_channel {
            Some(c) => c,
            None => {
                let data = serde_json::to_vec(&schemas::fault())
                    .map_err(|e| output_error(&self.path, e))?;
                let sid = self
                    .writer
                    .add_schema("orbhls.SafetyFault", "jsonschema", &data)
                    .map_err(|e| output_error(&self.path, e))?;
                let c = self
                    .writer
                    .add_channel(sid, FAULT_TOPIC, "json", &BTreeMap::new())
                    .map_err(|e| output_error(&self.path, e))?;
                self.fault_channel = Some(c);
                c
            }
        };
        let t_ns = (f.t * 1e9).round() as u64;
        self.buf.clear();
        serde_json::to_writer(&mut self.buf, f).map_err(|e| output_error(&self.path, e))?;
        let header = MessageHeader {
            channel_id: channel,
            sequence: self.sequence,
            log_time: t_ns,
            publish_time: t_ns,
        };
        self.writer
            .write_to_known_channel(&header, &self.buf)
            .map_err(|e| output_error(&self.path, e))?;
        self.writer.flush().map_err(|e| output_error(&self.path, e))
    }

    /// Writes the summary section and closes the file.
    pub fn finish(mut self) -> Result<()> {
        self.writer
            .finish()
            .map(|_| ())
            .map_err(|e| output_error(&self.path, e))
    }
}
