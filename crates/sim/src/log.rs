//! MCAP logs of a run, written through the Foxglove SDK: protobuf messages with their
//! schemas (file descriptor sets the SDK generates), in zstd-compressed chunks with chunk
//! indexes (no message indexes: a reader decompresses the chunks it needs), one message per
//! channel per control period (`/tf` every 10 ms of simulated time), stamped with the
//! simulated time (`log_time = publish_time = t` in ns). Every orbhls message also carries
//! `t` (s).
//!
//! The control loop only copies each period's values; a thread of the log's own encodes,
//! compresses and writes them, in order (the same run gives the same bytes), behind a
//! bounded queue (a loop faster than the disk waits for it rather than queueing without
//! bound). Its errors come back from the next [`McapLog::write_step`], from
//! [`McapLog::write_fault`] or from [`McapLog::finish`].
//!
//! Channels, their schemas and their fields (SI units: m, rad, s, N, N m, J, W; twists
//! `[v; ω]` linear first, wrenches `[f; n]` force first, quaternions `(x, y, z, w)`):
//!
//! - `/orbital_state` and `/reference_state` (`orbhls.OrbitalState`): the HLS's and the
//!   reference's spacecraft pose `g_b` (position, orientation), body twist `v_b`, locked
//!   velocity `mu`, momentum map `momentum_map` (inertial frame), joints `q`, `qd`
//!   (docs/method.md);
//! - `/obsw_command` (`orbhls.ObswCommand`): the OBSW's `tau_hat` and `f_b_hat`;
//! - `/facility_command` (`orbhls.FacilityCommand`): the HLS's facility command `tau`,
//!   `vehicle_wrench`, `vehicle_pose`, `vehicle_twist`;
//! - `/measurement` (`orbhls.Measurement`): the measurements given to the HLS, `q`, `qd`,
//!   the F/T wrench `f_e` and, on a vehicle facility, `vehicle` (`pose`, `twist`);
//! - `/contact` (`orbhls.Contact`): of the facility and of the reference, the true wrench at
//!   the tool `wrench` and the status `active`, `touching`, `pushing`, `depth`,
//!   `normal_force`;
//! - `/plant_state` (`orbhls.PlantState`): the facility's true joints `q`, `qd`, its
//!   `vehicle` and the momentum map measured on it, `momentum_map` (vehicle facilities;
//!   empty otherwise);
//! - `/tf` (`foxglove.FrameTransforms`): the HLS's spacecraft and arm under `hls/`, the
//!   reference under `reference/`, the facility under `facility/`, all from the frame
//!   `world`, a frame for every URDF link (those of fixed joints, `link_0` and `tool`, at
//!   their constant placements), every 10 ms of simulated time (the period at `t = 0` and then the first period
//!   at or after each 10 ms): a view's rate, where the states the frames come from are on
//!   the other channels every period;
//! - `/contact/power` (`orbhls.ContactPower`): the energy balance of the HLS run and of the
//!   reference (`hls`, `reference`): the power of the external wrench `power`, its work so
//!   far `energy_exchanged`, the kinetic energy of the orbital robot `kinetic_energy`, the
//!   work of the OBSW's actuation `actuation_work` and the energy created `energy_created`,
//!   see [`crate::energy::EnergyBalance`].
//!
//! The modalities with a passivity observer (M1, M3) add [`PASSIVITY_TOPIC`]
//! (`/hls/passivity`, schema `orbhls.Passivity`: the observed energy `observed`, the kinetic
//! energy, the port work `port_work` and the controller's `damping`, `dissipation`,
//! `dissipated`, and for M3 `port_observed`, `port_damping`, `port_dissipated`, every
//! period).
//!
//! The 3D scene for the Foxglove app's 3D panel (`foxglove.SceneUpdate`, see [`scene`]):
//! [`SCENE_TOPIC`] (`/scene`), the robots drawn from their URDFs, the vehicle and the client
//! structure, every entity attached to a frame of `/tf`, at `t = 0` and then every second
//! of simulated time (the first period at or after each second); and [`WRENCHES_TOPIC`]
//! (`/scene/wrenches`), the contact points and the contact and F/T wrenches as arrows, with
//! every `/tf`.
//!
//! The safety supervisor's state, [`SAFETY_STATE_TOPIC`] (`/safety/state`, schema
//! `orbhls.SafetyState`: `t`; `state`, 0 running, 1 holding (the arm link's reading missed,
//! the safe command sent), 2 stopped at a fault; `qd_usage` and `qd_joint`, the largest
//! `|q̇ᵢ| / q̇ᵢ,max` of the measured joint velocities and its joint; `tau_usage` and
//! `tau_joint`, the same for the commanded torques against the supervisor's limits; each over
//! the periods since the last message), with every `/tf`, and once more at a fault (see
//! [`safety_state`]).
//!
//! A run over the arm link (`orbhls hls connect`) adds [`LINK_TOPIC`] (`/link/arm`, schema
//! `orbhls.LinkPeriod`: the cycle `seq`, whether it was `missed`, the reading's arrival
//! interval `interval_us` and the time to its answer `answer_us`, µs), one message per
//! period; over the links of a vehicle facility also [`VEHICLE_LINK_TOPIC`]
//! (`/link/vehicle`, the same schema: the `IPOC` as `seq`, the `<Rob>`'s arrival interval and
//! the time to the `<Sen>`), one message per interface cycle.
//!
//! A run that faults adds the channel [`FAULT_TOPIC`] (`/safety/fault`, schema
//! `orbhls.SafetyFault`: `t`, `quantity`, `index` (absent where none), `value`, `limit`,
//! `message`) with one message per fault, stamped with the period in which it was detected,
//! and the same fault in a sentence on [`LOG_TOPIC`] (`/log`, `foxglove.Log`, level
//! `ERROR`, name `safety`), which the Foxglove app's Log panel lists.
//!
//! The same messages can also be served live over the Foxglove WebSocket protocol, with or
//! without a file: see [`live`] and [`McapLog::open`].

pub mod live;
mod messages;
pub mod safety_state;
pub mod scene;
mod tf;

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{self, BufWriter, Seek, SeekFrom, Write};
use std::marker::PhantomData;
use std::path::Path;
use std::sync::atomic::Ordering;
use std::sync::mpsc::{self, Receiver, SyncSender, TrySendError};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

use foxglove::messages::{log::Level, FrameTransforms, Log, SceneUpdate, Timestamp};
use foxglove::{
    Context, Encode, McapCompression, McapWriteOptions, McapWriterHandle, PartialMetadata,
    RawChannel,
};

use crate::error::{Result, SimError};
use crate::metrics::FaultRecord;
use live::{Counters, LiveServer};
pub use messages::StepRecord;
use messages::{
    Contact, ContactPower, FacilityCommand, LinkPeriod, Measurement, ObswCommand, Orbhls,
    OrbitalState, Passivity, PlantState, SafetyFault,
};
use safety_state::SafetyState;
pub use safety_state::SAFETY_STATE_TOPIC;
pub use scene::{Scene, SCENE_TOPIC, WRENCHES_TOPIC};
use tf::Frames;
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

/// The channel of the safety supervisor's faults (in the file from the first fault on).
pub const FAULT_TOPIC: &str = "/safety/fault";

/// The channel of the faults in a sentence, `foxglove.Log` (in the file from the first
/// fault on).
pub const LOG_TOPIC: &str = "/log";

/// The topic of the arm link's timing, per period (a run over the link).
pub const LINK_TOPIC: &str = "/link/arm";

/// The topic of the vehicle link's timing, per interface cycle (a run over the links of a
/// vehicle facility).
pub const VEHICLE_LINK_TOPIC: &str = "/link/vehicle";

/// The zstd level of the chunks: level 1 compresses Scenario 1's log 5 % less than level 3
/// in two thirds of the time, and the log's thread is the slower of the two.
const ZSTD_LEVEL: u32 = 1;

/// zstd's own worker threads: a chunk is compressed in jobs of 2 MiB (at level 1) while the
/// log's thread encodes the next messages. The bytes do not depend on their number (one or
/// more), so a log is the same on every machine.
const ZSTD_THREADS: u32 = 2;

/// Chunks of 8 MiB (uncompressed): four zstd jobs each.
const CHUNK_SIZE: u64 = 8 << 20;

/// `/tf` at most every 10 ms of simulated time (100 Hz): a view's rate, where the states
/// the frames come from are logged every period.
const TF_PERIOD_NS: u64 = 10_000_000;

/// The scene's geometry at most every second of simulated time: a live view that joins late
/// gets it within a second; a file's reader seeks back to the last one.
const SCENE_PERIOD_NS: u64 = 1_000_000_000;

/// Periods queued for the log's thread at most.
const QUEUE: usize = 256;

/// The first error of the log's thread, kept for the control loop: the SDK's channels do
/// not return the errors of their sinks.
type Latch = Arc<Mutex<Option<SimError>>>;

fn latch(l: &Latch, e: SimError) {
    if let Ok(mut g) = l.lock() {
        g.get_or_insert(e);
    }
}

fn take(l: &Latch) -> Option<SimError> {
    l.lock().ok().and_then(|mut g| g.take())
}

/// The log's file, which latches its first error.
struct LatchedFile {
    inner: BufWriter<File>,
    path: String,
    error: Latch,
}

impl LatchedFile {
    fn latch<T>(&self, r: io::Result<T>) -> io::Result<T> {
        if let Err(e) = &r {
            latch(&self.error, output_error(&self.path, e));
        }
        r
    }
}

impl Write for LatchedFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let r = self.inner.write(buf);
        self.latch(r)
    }

    fn flush(&mut self) -> io::Result<()> {
        let r = self.inner.flush();
        self.latch(r)
    }
}

impl Seek for LatchedFile {
    fn seek(&mut self, pos: SeekFrom) -> io::Result<u64> {
        let r = self.inner.seek(pos);
        self.latch(r)
    }
}

/// A channel of messages `T`, encoded into the log thread's buffer (the SDK's typed
/// channels allocate a buffer per message).
struct Channel<T> {
    raw: Arc<RawChannel>,
    _message: PhantomData<fn(&T)>,
}

impl<T: Encode> Channel<T> {
    fn new(ctx: &Arc<Context>, topic: &str) -> std::result::Result<Self, foxglove::FoxgloveError> {
        let raw = ctx
            .channel_builder(topic)
            .message_encoding(T::get_message_encoding())
            .schema(T::get_schema())
            .build_raw()?;
        Ok(Self {
            raw,
            _message: PhantomData,
        })
    }

    /// Logs `msg` stamped `t_ns`, encoded in `buf`; the error names the topic.
    fn log(&self, msg: &T, t_ns: u64, buf: &mut Vec<u8>) -> std::result::Result<(), String> {
        buf.clear();
        msg.encode(buf)
            .map_err(|e| format!("{}: cannot encode the message: {e}", self.raw.topic()))?;
        self.raw
            .log_with_meta(buf, PartialMetadata::with_log_time(t_ns));
        Ok(())
    }
}

/// The channels of the log, on the log's own context.
struct Channels {
    orbital_state: Channel<Orbhls<OrbitalState>>,
    reference_state: Channel<Orbhls<OrbitalState>>,
    obsw_command: Channel<Orbhls<ObswCommand>>,
    facility_command: Channel<Orbhls<FacilityCommand>>,
    measurement: Channel<Orbhls<Measurement>>,
    contact: Channel<Orbhls<Contact>>,
    plant_state: Channel<Orbhls<PlantState>>,
    tf: Channel<FrameTransforms>,
    power: Channel<Orbhls<ContactPower>>,
    scene: Channel<SceneUpdate>,
    wrenches: Channel<SceneUpdate>,
    safety: Channel<Orbhls<SafetyState>>,
    passivity: Channel<Orbhls<Passivity>>,
    link: Channel<Orbhls<LinkPeriod>>,
    vehicle_link: Channel<Orbhls<LinkPeriod>>,
    fault: Channel<Orbhls<SafetyFault>>,
    log: Channel<Log>,
}

impl Channels {
    /// Every channel: the SDK writes a channel into the file at its first message, so that
    /// those without one (the passivity observer's in M2, the link's, the faults') are not
    /// in the file.
    fn new(ctx: &Arc<Context>) -> std::result::Result<Self, foxglove::FoxgloveError> {
        Ok(Self {
            orbital_state: Channel::new(ctx, TOPICS[0])?,
            reference_state: Channel::new(ctx, TOPICS[1])?,
            obsw_command: Channel::new(ctx, TOPICS[2])?,
            facility_command: Channel::new(ctx, TOPICS[3])?,
            measurement: Channel::new(ctx, TOPICS[4])?,
            contact: Channel::new(ctx, TOPICS[5])?,
            plant_state: Channel::new(ctx, TOPICS[6])?,
            tf: Channel::new(ctx, TOPICS[7])?,
            power: Channel::new(ctx, TOPICS[8])?,
            scene: Channel::new(ctx, SCENE_TOPIC)?,
            wrenches: Channel::new(ctx, WRENCHES_TOPIC)?,
            safety: Channel::new(ctx, SAFETY_STATE_TOPIC)?,
            passivity: Channel::new(ctx, PASSIVITY_TOPIC)?,
            link: Channel::new(ctx, LINK_TOPIC)?,
            vehicle_link: Channel::new(ctx, VEHICLE_LINK_TOPIC)?,
            fault: Channel::new(ctx, FAULT_TOPIC)?,
            log: Channel::new(ctx, LOG_TOPIC)?,
        })
    }
}

/// One period's messages, copied from its record.
struct Period {
    t: f64,
    t_ns: u64,
    state: Orbhls<OrbitalState>,
    reference: Orbhls<OrbitalState>,
    obsw: Orbhls<ObswCommand>,
    facility: Orbhls<FacilityCommand>,
    measurement: Orbhls<Measurement>,
    contact: Orbhls<Contact>,
    plant: Orbhls<PlantState>,
    passivity: Option<Orbhls<Passivity>>,
    link: Option<Orbhls<LinkPeriod>>,
    vehicle_link: Option<Orbhls<LinkPeriod>>,
    power: Orbhls<ContactPower>,
    frames: Frames,
}

/// What the log's thread is given.
enum Packet {
    Period(Box<Period>),
    /// A fault, its sentence and the time stamp; answered once the file is flushed.
    Fault(Orbhls<SafetyFault>, Log, u64, SyncSender<()>),
}

/// Logs every message of a period.
fn log_period(
    c: &Channels,
    p: &Period,
    tf: Option<&FrameTransforms>,
    buf: &mut Vec<u8>,
) -> std::result::Result<(), String> {
    let t = p.t_ns;
    c.orbital_state.log(&p.state, t, buf)?;
    c.reference_state.log(&p.reference, t, buf)?;
    c.obsw_command.log(&p.obsw, t, buf)?;
    c.facility_command.log(&p.facility, t, buf)?;
    c.measurement.log(&p.measurement, t, buf)?;
    c.contact.log(&p.contact, t, buf)?;
    c.plant_state.log(&p.plant, t, buf)?;
    if let Some(m) = &p.passivity {
        c.passivity.log(m, t, buf)?;
    }
    if let Some(m) = &p.link {
        c.link.log(m, t, buf)?;
    }
    if let Some(m) = &p.vehicle_link {
        c.vehicle_link.log(m, t, buf)?;
    }
    if let Some(tf) = tf {
        c.tf.log(tf, t, buf)?;
    }
    c.power.log(&p.power, t, buf)
}

/// The log's thread: writes every packet in order, then closes the file.
struct LogThread {
    _ctx: Arc<Context>,
    /// The file (none for a live view only).
    writer: Option<McapWriterHandle<LatchedFile>>,
    /// The live view's counters (a live view only).
    live: Option<Arc<Counters>>,
    channels: Channels,
    tf: TransformTree,
    scene: Scene,
    /// The simulated time from which the next `/tf` is due (ns).
    next_tf_ns: u64,
    /// The simulated time from which the scene's geometry is due again (ns).
    next_scene_ns: u64,
    buf: Vec<u8>,
    path: String,
    error: Latch,
}

impl LogThread {
    fn period(&mut self, p: &Period) -> Result<()> {
        let tf = if p.t_ns >= self.next_tf_ns {
            self.next_tf_ns = p.t_ns + TF_PERIOD_NS;
            self.tf.update(&p.frames)?;
            Some(self.tf.message(p.t_ns))
        } else {
            None
        };
        let due = tf.is_some();
        log_period(&self.channels, p, tf, &mut self.buf)
            .map_err(|e| output_error(&self.path, e))?;
        self.scene(p, due)
            .map_err(|e| output_error(&self.path, e))?;
        if let Some(live) = &self.live {
            live.sent.fetch_add(1, Ordering::Relaxed);
        }
        Ok(())
    }

    /// The scene's messages of a period: the geometry when due, the wrenches with `/tf`.
    fn scene(&mut self, p: &Period, tf: bool) -> std::result::Result<(), String> {
        let (t, ts) = (p.t_ns, timestamp(p.t_ns).unwrap_or(Timestamp::MAX));
        if t >= self.next_scene_ns {
            self.next_scene_ns = t + SCENE_PERIOD_NS;
            let msg = self.scene.geometry(ts);
            self.channels.scene.log(msg, t, &mut self.buf)?;
        }
        if tf {
            let msg = self.scene.wrenches(ts, &p.contact.0, &p.measurement.0);
            self.channels.wrenches.log(msg, t, &mut self.buf)?;
        }
        let missed = p.link.as_ref().is_some_and(|l| l.0.missed);
        let gauge = self.scene.gauge();
        gauge.observe(&p.measurement.0.qd, &p.facility.0.tau, missed);
        if tf {
            let msg = gauge.message(p.t, false);
            self.channels.safety.log(&msg, t, &mut self.buf)?;
        }
        Ok(())
    }

    fn serve(mut self, rx: Receiver<Packet>) -> Result<()> {
        for packet in rx {
            match packet {
                Packet::Period(p) => {
                    if let Err(e) = self.period(&p) {
                        latch(&self.error, e);
                    }
                }
                Packet::Fault(fault, line, t, done) => {
                    let stopped = self.scene.gauge().message(t as f64 * 1e-9, true);
                    let c = &self.channels;
                    let logged = c
                        .fault
                        .log(&fault, t, &mut self.buf)
                        .and_then(|()| c.log.log(&line, t, &mut self.buf))
                        .and_then(|()| c.safety.log(&stopped, t, &mut self.buf))
                        .map_err(|e| output_error(&self.path, e))
                        .and_then(|()| match self.writer.as_mut() {
                            Some(w) => w.flush().map_err(|e| output_error(&self.path, e)),
                            None => Ok(()),
                        });
                    if let Err(e) = logged {
                        latch(&self.error, e);
                    }
                    let _ = done.send(());
                }
            }
            if self.error.lock().map_or(true, |g| g.is_some()) {
                // Stop at the first error: the control loop reports it.
                break;
            }
        }
        let Some(writer) = self.writer else {
            return Ok(());
        };
        let mut file = writer.close().map_err(|e| output_error(&self.path, e))?;
        file.flush().map_err(|e| output_error(&self.path, e))
    }
}

/// An open MCAP log, or a live view of the run, or both.
pub struct McapLog {
    tx: Option<SyncSender<Packet>>,
    /// A live view without a file: periods are dropped (and counted here) rather than
    /// waited for when the log's thread is behind.
    lossy: Option<Arc<Counters>>,
    thread: Option<JoinHandle<Result<()>>>,
    error: Latch,
    path: String,
}

fn output_error(path: &str, e: impl std::fmt::Display) -> SimError {
    SimError::Output {
        path: path.to_string(),
        message: e.to_string(),
    }
}

fn timestamp(t_ns: u64) -> Option<Timestamp> {
    u32::try_from(t_ns / 1_000_000_000)
        .ok()
        .and_then(|sec| Timestamp::new_checked(sec, (t_ns % 1_000_000_000) as u32))
}

impl McapLog {
    /// Creates the log at `path` with its channels and starts its thread; `tf` names the
    /// frames, `scene` draws them.
    pub fn create(
        path: &Path,
        tf: TransformTree,
        scene: Scene,
        metadata: &BTreeMap<String, String>,
    ) -> Result<Self> {
        Self::open(Some(path), None, tf, scene, metadata)
    }

    /// As [`McapLog::create`], the file optional, and with `live` the same messages also
    /// served by the live server, on its context (at least one of the two). With a file the
    /// control loop waits for a log's thread behind it, as with a file alone; without one
    /// it does not wait: the period is dropped and counted in the live summary.
    pub fn open(
        path: Option<&Path>,
        live: Option<&LiveServer>,
        tf: TransformTree,
        scene: Scene,
        metadata: &BTreeMap<String, String>,
    ) -> Result<Self> {
        let p = match (path, live) {
            (Some(path), _) => path.display().to_string(),
            (None, Some(live)) => format!("ws://{}", live.addr()),
            (None, None) => return Err(output_error("log", "neither a file nor a live view")),
        };
        let error = Latch::default();
        // A context of its own (or the live server's): runs in parallel threads write to
        // their own files.
        let ctx = live.map_or_else(Context::new, |l| l.context().clone());
        let writer = match path {
            Some(path) => {
                let file = File::create(path).map_err(|e| output_error(&p, e))?;
                let file = LatchedFile {
                    inner: BufWriter::new(file),
                    path: p.clone(),
                    error: error.clone(),
                };
                let options = McapWriteOptions::new()
                    .compression(Some(McapCompression::Zstd))
                    .compression_level(ZSTD_LEVEL)
                    .compression_threads(ZSTD_THREADS)
                    .chunk_size(Some(CHUNK_SIZE))
                    .emit_message_indexes(false)
                    .profile("");
                let writer = ctx
                    .mcap_writer_with_options(options)
                    .create(file)
                    .map_err(|e| output_error(&p, e))?;
                Some(writer)
            }
            None => None,
        };
        let channels = Channels::new(&ctx).map_err(|e| output_error(&p, e))?;
        if let Some(writer) = &writer {
            writer
                .write_metadata("orbhls", metadata.clone())
                .map_err(|e| output_error(&p, e))?;
        }
        if let Some(e) = take(&error) {
            return Err(e);
        }
        let live = live.map(|l| l.counters().clone());
        let lossy = if writer.is_none() { live.clone() } else { None };
        let state = LogThread {
            _ctx: ctx,
            writer,
            live,
            channels,
            tf,
            scene,
            next_tf_ns: 0,
            next_scene_ns: 0,
            buf: Vec::with_capacity(4096),
            path: p.clone(),
            error: error.clone(),
        };
        let (tx, rx) = mpsc::sync_channel(QUEUE);
        let thread = std::thread::Builder::new()
            .name("orbhls-log".into())
            .spawn(move || state.serve(rx))
            .map_err(|e| output_error(&p, e))?;
        Ok(Self {
            tx: Some(tx),
            lossy,
            thread: Some(thread),
            error,
            path: p,
        })
    }

    /// Sends a packet; the thread's error if it has stopped.
    fn send(&mut self, packet: Packet) -> Result<()> {
        if let Some(e) = take(&self.error) {
            return Err(e);
        }
        let sent = self.tx.as_ref().map(|tx| tx.send(packet).is_ok());
        if sent == Some(true) {
            return Ok(());
        }
        // The thread has stopped: its own error, or the latched one.
        Err(match self.join() {
            Err(e) => e,
            Ok(()) => take(&self.error)
                .unwrap_or_else(|| output_error(&self.path, "the log is already closed")),
        })
    }

    /// Closes the queue and waits for the thread.
    fn join(&mut self) -> Result<()> {
        self.tx = None;
        match self.thread.take().map(JoinHandle::join) {
            Some(Ok(r)) => r,
            Some(Err(_)) => Err(output_error(&self.path, "the log's thread panicked")),
            None => Ok(()),
        }
    }

    /// Writes one message on every channel for the period starting at `t`.
    pub fn write_step(&mut self, r: &StepRecord) -> Result<()> {
        let period = Period {
            t: r.t,
            t_ns: (r.t * 1e9).round() as u64,
            state: messages::state(r.t, r.hls),
            reference: messages::state(r.t, r.reference),
            obsw: messages::obsw(r.t, r.obsw),
            facility: messages::facility(r.t, r.facility),
            measurement: messages::measurement(r.t, r.measurement),
            contact: messages::contact(r),
            plant: messages::plant(r),
            passivity: r.passivity.as_ref().map(|p| messages::passivity(r.t, p)),
            link: r.link.as_ref().map(|l| messages::link(r.t, l)),
            vehicle_link: r.vehicle_link.as_ref().map(|l| messages::link(r.t, l)),
            power: messages::power(r),
            frames: Frames::of(r),
        };
        let packet = Packet::Period(Box::new(period));
        if let (Some(counters), Some(tx)) = (&self.lossy, &self.tx) {
            match tx.try_send(packet) {
                Err(TrySendError::Full(_)) => {
                    counters.dropped.fetch_add(1, Ordering::Relaxed);
                    return match take(&self.error) {
                        Some(e) => Err(e),
                        None => Ok(()),
                    };
                }
                Err(TrySendError::Disconnected(packet)) => return self.send(packet),
                Ok(()) => return Ok(()),
            }
        }
        self.send(packet)
    }

    /// Writes a fault of the safety supervisor on [`FAULT_TOPIC`] and on [`LOG_TOPIC`], and
    /// flushes the file so that everything up to the fault is on disk.
    pub fn write_fault(&mut self, f: &FaultRecord) -> Result<()> {
        let t_ns = (f.t * 1e9).round() as u64;
        let line = Log {
            timestamp: timestamp(t_ns),
            level: Level::Error as i32,
            message: f.message.clone(),
            name: "safety".into(),
            file: String::new(),
            line: 0,
        };
        let (done, flushed) = mpsc::sync_channel(1);
        self.send(Packet::Fault(messages::fault(f), line, t_ns, done))?;
        if flushed.recv().is_err() {
            // The thread stopped before the flush: its error.
            self.join()?;
        }
        match take(&self.error) {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// Writes the summary section and closes the file.
    pub fn finish(mut self) -> Result<()> {
        let joined = self.join();
        match take(&self.error) {
            Some(e) => Err(e),
            None => joined,
        }
    }
}

impl Drop for McapLog {
    /// A log dropped unfinished is still closed, so that what was written reads back.
    fn drop(&mut self) {
        let _ = self.join();
    }
}
