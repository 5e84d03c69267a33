//! The link processes of the `orbhls` binary: `facility serve`, `hls connect`, `obsw serve`.

use std::io::Write;
use std::net::{SocketAddr, UdpSocket};
use std::path::PathBuf;
use std::time::Duration;

use clap::{Args, Subcommand};
use orbhls_core::hls::Method;
use orbhls_sim::link::{
    serve, serve_obsw, ArmLinkOptions, NetFaults, ObswLinkOptions, RemoteFacility, RemoteObsw,
    ServeOptions, VehicleLink, VehicleLinkOptions,
};
use orbhls_sim::obsw::Obsw;
use orbhls_sim::realtime::{self, RealtimeConfig, RealtimeReport};
use orbhls_sim::run::{RunOptions, Runner};
use orbhls_sim::scenario::{self, build};
use orbhls_sim::SimError;

use crate::{parse_method, report_faults, table, with_live_counters, write_json};
use orbhls_sim::log::live::LiveServer;

/// The real-time settings of a link process's loop.
#[derive(Args, Debug)]
pub struct RealtimeArgs {
    /// SCHED_FIFO at this priority (1 to 99) when permitted; ordinary scheduling with a
    /// warning otherwise.
    #[arg(long)]
    priority: Option<i32>,
    /// Pin the loop to this logical CPU.
    #[arg(long)]
    cpu: Option<usize>,
    /// Do not lock the process's memory (mlockall).
    #[arg(long)]
    no_mlock: bool,
}

/// Applies `a` to the calling thread; prints what could not be applied.
fn apply_realtime(a: &RealtimeArgs) -> RealtimeReport {
    let report = realtime::apply(&RealtimeConfig {
        lock_memory: !a.no_mlock,
        priority: a.priority,
        cpu: a.cpu,
    });
    for w in &report.warnings {
        eprintln!("warning: {w}");
    }
    report
}

/// `orbhls facility ...`
#[derive(Subcommand, Debug)]
pub enum FacilityCmd {
    /// Serve the scenario's simulated facility on the arm link (and a vehicle facility's
    /// vehicle link), in real time, as the clock master; prints `listening on ADDR` once
    /// bound (and `vehicle listening on ADDR`).
    Serve(FacilityServe),
}

/// `orbhls facility serve`.
#[derive(Args, Debug)]
pub struct FacilityServe {
    /// The scenario file (TOML).
    scenario: PathBuf,
    /// The address to bind (port 0: a free one).
    #[arg(long)]
    bind: SocketAddr,
    /// The vehicle link's address to bind (a vehicle facility; port 0: a free one).
    #[arg(long)]
    vehicle_bind: Option<SocketAddr>,
    /// Probability that a reading (sent) or a command (received) is lost.
    #[arg(long, default_value_t = 0.0)]
    loss: f64,
    /// Probability that a reading is sent twice.
    #[arg(long, default_value_t = 0.0)]
    duplicate: f64,
    /// Probability that a reading is held back behind the next one.
    #[arg(long, default_value_t = 0.0)]
    reorder: f64,
    /// Largest extra delay of a reading (µs, uniform).
    #[arg(long, default_value_t = 0)]
    jitter_us: u64,
    /// Seed of the injected faults.
    #[arg(long, default_value_t = 0)]
    fault_seed: u64,
    /// Seed of the sensor noise (default: the scenario's).
    #[arg(long)]
    seed: Option<u64>,
    /// Cycles in a row without an answer that stop the facility.
    #[arg(long, default_value_t = 100)]
    watchdog: usize,
    /// How long an answer is waited for after the reading is sent, as a fraction of the
    /// period (then the last command is held for the period).
    #[arg(long, default_value_t = 0.8)]
    answer_window: f64,
    /// Seconds to wait for the HLS's hello.
    #[arg(long, default_value_t = 30.0)]
    wait_s: f64,
    /// Write the facility's session summary as JSON.
    #[arg(long)]
    summary: Option<PathBuf>,
    #[command(flatten)]
    realtime: RealtimeArgs,
}

/// `orbhls hls ...`
#[derive(Subcommand, Debug)]
pub enum HlsCmd {
    /// Run the HLS under the safety supervisor against a facility on the arm link (and an
    /// OBSW on the OBSW link with `--obsw`, otherwise the scenario's OBSW in-process).
    Connect(HlsConnect),
}

/// `orbhls hls connect`.
#[derive(Args, Debug)]
pub struct HlsConnect {
    /// The scenario file (TOML).
    scenario: PathBuf,
    /// The facility's address.
    #[arg(long)]
    facility: SocketAddr,
    /// The facility's vehicle link address (a vehicle facility).
    #[arg(long)]
    vehicle: Option<SocketAddr>,
    /// The OBSW's address (default: the scenario's OBSW in this process).
    #[arg(long)]
    obsw: Option<SocketAddr>,
    /// The reference run's OBSW address (default: the scenario's OBSW in this process):
    /// a second instance of the OBSW at `--obsw`, so that the reference run is scored
    /// with the same controller.
    #[arg(long)]
    reference_obsw: Option<SocketAddr>,
    /// The HLS method (default: the scenario's).
    #[arg(long, value_parser = parse_method)]
    method: Option<Method>,
    /// Write the summary as JSON.
    #[arg(long)]
    summary: Option<PathBuf>,
    /// Write an MCAP log of the run.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Serve the log's channels live over the Foxglove WebSocket protocol on ADDR (default
    /// 127.0.0.1:8765), with or without `--out`; without it, a period the log's thread is
    /// behind on is dropped (counted), never waited for.
    #[arg(long, value_name = "ADDR", num_args = 0..=1,
          default_missing_value = orbhls_sim::log::live::DEFAULT_ADDR)]
    live: Option<String>,
    /// Cycles in a row without a facility reading that stop the run.
    #[arg(long, default_value_t = 5)]
    watchdog: usize,
    /// How late a facility reading may be, as a fraction of the period.
    #[arg(long, default_value_t = 0.5)]
    slack: f64,
    /// How long the OBSW's answer is waited for, as a fraction of the period (then its
    /// last answer is held for the period).
    #[arg(long, default_value_t = 0.5)]
    obsw_timeout: f64,
    /// Seconds to wait for the facility's first reading.
    #[arg(long, default_value_t = 10.0)]
    connect_timeout_s: f64,
    #[command(flatten)]
    realtime: RealtimeArgs,
}

/// `orbhls obsw ...`
#[derive(Subcommand, Debug)]
pub enum ObswCmd {
    /// Serve the scenario's example OBSW on the OBSW link; prints `listening on ADDR`.
    Serve(ObswServe),
}

/// `orbhls obsw serve`.
#[derive(Args, Debug)]
pub struct ObswServe {
    /// The scenario file (TOML).
    scenario: PathBuf,
    /// The address to bind (port 0: a free one).
    #[arg(long)]
    bind: SocketAddr,
    /// Seconds to wait for the first state, and without a state before stopping.
    #[arg(long, default_value_t = 30.0)]
    wait_s: f64,
}

fn bind(addr: SocketAddr, link: &'static str) -> Result<UdpSocket, SimError> {
    let sock = UdpSocket::bind(addr)
        .map_err(|e| SimError::link(link, format!("cannot bind {addr}: {e}")))?;
    let local = sock
        .local_addr()
        .map_err(|e| SimError::link(link, e.to_string()))?;
    if link == "vehicle" {
        println!("vehicle listening on {local}");
    } else {
        println!("listening on {local}");
    }
    let _ = std::io::stdout().flush();
    Ok(sock)
}

fn seconds(s: f64, what: &str) -> Result<Duration, SimError> {
    Duration::try_from_secs_f64(s)
        .map_err(|_| SimError::config(what, format!("`{what}` must be a non-negative number")))
}

/// `orbhls facility serve`.
pub fn facility_serve(a: &FacilityServe) -> Result<bool, SimError> {
    let s = scenario::load(&a.scenario)?;
    let faults = NetFaults {
        loss: a.loss,
        duplicate: a.duplicate,
        reorder: a.reorder,
        jitter_us: a.jitter_us,
    };
    faults
        .check()
        .map_err(|m| SimError::config("facility serve", m))?;
    let opts = ServeOptions {
        seed: a.seed,
        faults,
        fault_seed: a.fault_seed,
        watchdog: a.watchdog,
        answer_window: a.answer_window,
        wait: seconds(a.wait_s, "--wait-s")?,
    };
    let sock = bind(a.bind, "arm")?;
    let vehicle = a.vehicle_bind.map(|v| bind(v, "vehicle")).transpose()?;
    let rt = apply_realtime(&a.realtime);
    let mut summary = serve(&s, sock, vehicle, &opts)?;
    summary.realtime = rt;
    println!(
        "facility: {} cycles of {} ({}), answers {:.1} %, round trip p50 {:.0} us, p99 {:.0} us, missed {}",
        summary.cycles,
        summary.steps,
        summary.end,
        summary.link.answer_rate * 100.0,
        summary.link.latency_us.p50,
        summary.link.latency_us.p99,
        summary.link.missed_cycles
    );
    if let Some(v) = &summary.vehicle_link {
        println!(
            "vehicle: {} cycles, answers {:.1} %, round trip p50 {:.0} us, missed {}",
            v.cycles,
            v.answer_rate * 100.0,
            v.latency_us.p50,
            v.missed_cycles
        );
    }
    if let Some(p) = &a.summary {
        write_json(p, &summary)?;
    }
    Ok(summary.end == "watchdog")
}

/// `orbhls hls connect`.
pub fn hls_connect(a: &HlsConnect) -> Result<bool, SimError> {
    let s = scenario::load(&a.scenario)?;
    let c = &s.config;
    let n = c.orbital.q0.len();
    let any: SocketAddr = ([0, 0, 0, 0], 0).into();
    let local = if a.facility.ip().is_loopback() {
        ([127, 0, 0, 1], 0).into()
    } else {
        any
    };
    let arm = ArmLinkOptions {
        facility: a.facility,
        bind: local,
        watchdog: a.watchdog,
        slack: a.slack,
        connect_timeout: seconds(a.connect_timeout_s, "--connect-timeout-s")?,
    };
    let remote = |addr: SocketAddr| -> Result<Box<dyn Obsw>, SimError> {
        let opts = ObswLinkOptions {
            obsw: addr,
            bind: local,
            timeout: a.obsw_timeout,
            watchdog: a.watchdog,
        };
        Ok(Box::new(RemoteObsw::new(n, c.dt, opts)?))
    };
    let example = || build::obsw(&s).map_err(|e| SimError::core(0.0, e));
    let obsw = a.obsw.map_or_else(example, remote)?;
    let reference_obsw = a.reference_obsw.map_or_else(example, remote)?;
    let opts = RunOptions {
        method: a.method,
        seed: None,
        // With `--live` the file is given to the live log.
        mcap: a.out.clone().filter(|_| a.live.is_none()),
        deterministic: false,
    };
    let mut facility = RemoteFacility::new(n, c.dt, s.steps(), arm)?;
    if let Some(v) = VehicleLinkOptions::for_scenario(&s, a.vehicle, local)? {
        facility = facility.with_vehicle(VehicleLink::new(c.dt, v)?);
    }
    let mut runner = Runner::with_facility(&s, &opts, obsw, reference_obsw, Box::new(facility))?;
    let server = a.live.as_deref().map(LiveServer::start).transpose()?;
    if let Some(server) = &server {
        eprintln!("live: serving ws://{}", server.addr());
        runner = runner.with_live(&s, a.out.as_deref(), server)?;
    }
    let rt = apply_realtime(&a.realtime);
    let mut summary = runner.run(|_| {})?;
    summary.realtime = Some(rt);
    let live = server.map(|server| {
        let l = server.summary();
        eprintln!(
            "live: {} clients, {} periods sent, {} dropped",
            l.clients, l.sent, l.dropped
        );
        server.stop();
        l
    });
    print!("{}", table::single(&summary));
    for l in &summary.links {
        println!(
            "{} link: answers {:.1} %, latency p50 {:.0} us, p99 {:.0} us, jitter p99 {:.0} us, missed {}",
            l.link,
            l.answer_rate * 100.0,
            l.latency_us.p50,
            l.latency_us.p99,
            l.jitter_us.p99,
            l.missed_cycles
        );
    }
    match (&a.summary, &live) {
        (Some(p), Some(l)) => write_json(p, &with_live_counters(p, &summary, l)?)?,
        (Some(p), None) => write_json(p, &summary)?,
        _ => {}
    }
    Ok(report_faults(&summary))
}

/// `orbhls obsw serve`.
pub fn obsw_serve(a: &ObswServe) -> Result<bool, SimError> {
    let s = scenario::load(&a.scenario)?;
    let n = s.config.orbital.q0.len();
    let mut obsw = build::obsw(&s).map_err(|e| SimError::core(0.0, e))?;
    let wait = seconds(a.wait_s, "--wait-s")?;
    let sock = bind(a.bind, "obsw")?;
    let summary = serve_obsw(&sock, obsw.as_mut(), n, wait, wait)?;
    println!(
        "obsw: {} states answered, {} bad packets",
        summary.answered,
        summary.packets.short
            + summary.packets.oversized
            + summary.packets.wrong_version
            + summary.packets.malformed
    );
    Ok(false)
}
