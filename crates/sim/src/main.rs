//! `orbhls`: run HLS scenarios on the simulated facility.
//!
//! ```text
//! orbhls run SCENARIO.toml [--method m1|m2|m3|p0|p1] [--out run.mcap] [--summary run.json] [--seed N] [--deterministic]
//!            [--live [ADDR]] [--pace FACTOR | --no-pace] [--live-linger S]
//! orbhls compare SCENARIO.toml --methods p1,m1 [--seed N] [--summary compare.json] [--deterministic]
//! orbhls analyze SCENARIO.toml [--delays 0..12] [--at start|goal] [--friction viscous|tangent|none] [--json analysis.json]
//! orbhls facility serve SCENARIO.toml --bind ADDR [--loss P --duplicate P --reorder P --jitter-us N]
//! orbhls hls connect SCENARIO.toml --facility ADDR [--obsw ADDR] [--method M] [--summary F] [--out F.mcap]
//! orbhls obsw serve SCENARIO.toml --bind ADDR
//! orbhls budget SCENARIO.toml --method M --rate HZ --seconds S [--json F] [--priority P] [--cpu N]
//! orbhls campaign run|replay|report ...   (the Python package's `python -m orbhls.campaign`)
//! ```
//!
//! Exit codes: 0 success, 2 usage or configuration error, 1 run failure, 3 safety fault (the
//! supervisor latched a fault and the run stopped after that period; the summary lists it and
//! the MCAP log is complete up to it).
#![forbid(unsafe_code)]

use std::ffi::OsString;
use std::ops::RangeInclusive;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use orbhls_core::hls::Method;
use orbhls_sim::analysis::{AnalysisOptions, FrictionModel, Point};
use orbhls_sim::log::live::LiveServer;
use orbhls_sim::metrics::Summary;
use orbhls_sim::run::{RunOptions, Runner};
use orbhls_sim::{scenario, SimError};

mod table;
mod wire;

/// Hardware-in-the-loop simulation of orbital robots on simulated facility manipulators.
///
/// Exit codes: 0 success, 1 run failure, 2 usage or configuration error, 3 safety fault (the
/// run stopped at the fault; the summary lists it and the MCAP log is complete up to it).
#[derive(Parser, Debug)]
#[command(name = "orbhls", version, about, long_about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run one scenario with one method.
    Run {
        /// The scenario file (TOML).
        scenario: PathBuf,
        /// The HLS method (default: the scenario's).
        #[arg(long, value_parser = parse_method)]
        method: Option<Method>,
        /// Write an MCAP log of the run.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Write the summary as JSON.
        #[arg(long)]
        summary: Option<PathBuf>,
        /// Seed of the noise (default: the scenario's).
        #[arg(long)]
        seed: Option<u64>,
        /// Zero the wall-clock fields of the summary (`timing`, `wall_time_s`): the same
        /// scenario and seed then give byte-identical summaries and logs.
        #[arg(long)]
        deterministic: bool,
        #[command(flatten)]
        live: LiveArgs,
    },
    /// Run one scenario with several methods and compare them side by side.
    Compare {
        /// The scenario file (TOML).
        scenario: PathBuf,
        /// Comma-separated methods, e.g. `p1,m1` (default: every valid one).
        #[arg(long, value_delimiter = ',', value_parser = parse_method)]
        methods: Vec<Method>,
        /// Seed of the noise (default: the scenario's).
        #[arg(long)]
        seed: Option<u64>,
        /// Write the summaries as a JSON array.
        #[arg(long)]
        summary: Option<PathBuf>,
        /// Zero the wall-clock fields of the summaries (`timing`, `wall_time_s`).
        #[arg(long)]
        deterministic: bool,
    },
    /// Linearize the fixed-base M1 loop at rest and print its spectral radius against the
    /// total loop delay (measurement plus command delay, in periods).
    Analyze {
        /// The scenario file (TOML): a fixed-base facility with the joint PD.
        scenario: PathBuf,
        /// Total loop delays in periods, `A..B` (inclusive) or one number.
        #[arg(long, default_value = "0..12", value_parser = parse_delays)]
        delays: RangeInclusive<usize>,
        /// Where to linearize: `start` (orbital.q0) or `goal` (obsw.q_goal).
        #[arg(long, default_value = "start", value_parser = parse_point)]
        at: Point,
        /// The plant's friction in the model: `viscous`, `tangent` (with the Coulomb slope at
        /// rest) or `none`.
        #[arg(long, default_value = "viscous", value_parser = parse_friction)]
        friction: FrictionModel,
        /// Write the analysis (with every eigenvalue) as JSON.
        #[arg(long)]
        json: Option<PathBuf>,
    },
    /// The simulated facility as its own process, on the arm link (`serve`).
    Facility {
        #[command(subcommand)]
        action: wire::FacilityCmd,
    },
    /// The HLS against a facility on the arm link (`connect`).
    Hls {
        #[command(subcommand)]
        action: wire::HlsCmd,
    },
    /// The scenario's example OBSW as its own process, on the OBSW link (`serve`).
    Obsw {
        #[command(subcommand)]
        action: wire::ObswCmd,
    },
    /// Time the HLS step at a control rate under real-time settings (SCHED_FIFO, mlockall,
    /// CPU affinity): p50, p99, p99.9 and max of the step time, deadline misses and page
    /// faults.
    Budget(orbhls_sim::budget::BudgetArgs),
    /// Campaigns of runs (`run FILE --out DIR`, `replay DIR RUN_ID`, `report DIR`): handed to
    /// the orbhls Python package, `python3 -m orbhls.campaign` (the interpreter is
    /// `$ORBHLS_PYTHON` when set), which runs them on local cores or on a Dask cluster.
    #[command(disable_help_flag = true)]
    Campaign {
        /// The arguments of `python3 -m orbhls.campaign` (`--help` for its own help).
        #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
        args: Vec<OsString>,
    },
}

fn parse_delays(s: &str) -> Result<RangeInclusive<usize>, String> {
    let num = |x: &str| {
        x.trim()
            .parse::<usize>()
            .map_err(|_| format!("`{s}` is not a delay range (e.g. 0..12)"))
    };
    let (a, b) = match s.split_once("..") {
        Some((a, b)) => (num(a)?, num(b.trim_start_matches('='))?),
        None => (num(s)?, num(s)?),
    };
    if a > b {
        return Err(format!("empty delay range `{s}`"));
    }
    Ok(a..=b)
}

fn parse_point(s: &str) -> Result<Point, String> {
    match s {
        "start" => Ok(Point::Start),
        "goal" => Ok(Point::Goal),
        _ => Err(format!("unknown point `{s}` (start, goal)")),
    }
}

fn parse_friction(s: &str) -> Result<FrictionModel, String> {
    match s {
        "viscous" => Ok(FrictionModel::Viscous),
        "tangent" => Ok(FrictionModel::Tangent),
        "none" => Ok(FrictionModel::None),
        _ => Err(format!(
            "unknown friction model `{s}` (viscous, tangent, none)"
        )),
    }
}

/// The live view of `orbhls run`.
#[derive(clap::Args, Debug)]
struct LiveArgs {
    /// Serve the log's channels live over the Foxglove WebSocket protocol on ADDR
    /// (default 127.0.0.1:8765; port 0 picks a free one), with or without `--out`. The
    /// address served is printed on stderr. A live run is paced to real time unless
    /// `--pace` or `--no-pace` says otherwise.
    #[arg(long, value_name = "ADDR", num_args = 0..=1,
          default_missing_value = orbhls_sim::log::live::DEFAULT_ADDR)]
    live: Option<String>,
    /// Pace the run to FACTOR simulated seconds per wall-clock second (1: real time;
    /// default 1 with `--live`, unpaced without).
    #[arg(long, value_name = "FACTOR", value_parser = parse_pace, conflicts_with = "no_pace")]
    pace: Option<f64>,
    /// Run as fast as possible, also with `--live`.
    #[arg(long)]
    no_pace: bool,
    /// Keep serving the live view this many seconds after the run ends.
    #[arg(long, value_name = "S", value_parser = parse_linger, requires = "live")]
    live_linger: Option<f64>,
}

impl LiveArgs {
    /// The pace factor of the run, if paced.
    fn pace(&self) -> Option<f64> {
        if self.no_pace {
            None
        } else {
            self.pace.or(self.live.as_ref().map(|_| 1.0))
        }
    }
}

fn parse_pace(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(f) if f.is_finite() && f > 0.0 => Ok(f),
        _ => Err(format!("`{s}` is not a positive number")),
    }
}

fn parse_linger(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(f) if f.is_finite() && f >= 0.0 => Ok(f),
        _ => Err(format!("`{s}` is not a number of seconds >= 0")),
    }
}

/// Exit code of a run stopped by a safety fault.
const EXIT_SAFETY_FAULT: u8 = 3;

fn parse_method(s: &str) -> Result<Method, String> {
    Method::parse(s).ok_or_else(|| format!("unknown method `{s}` (m1, m2, m3, p0, p1)"))
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run {
            scenario,
            method,
            out,
            summary,
            seed,
            deterministic,
            live,
        } => run(&scenario, method, out, summary, seed, deterministic, &live),
        Command::Compare {
            scenario,
            methods,
            seed,
            summary,
            deterministic,
        } => compare(&scenario, methods, seed, summary, deterministic),
        Command::Analyze {
            scenario,
            delays,
            at,
            friction,
            json,
        } => analyze(&scenario, delays, at, friction, json).map(|()| false),
        Command::Facility {
            action: wire::FacilityCmd::Serve(a),
        } => wire::facility_serve(&a),
        Command::Hls {
            action: wire::HlsCmd::Connect(a),
        } => wire::hls_connect(&a),
        Command::Obsw {
            action: wire::ObswCmd::Serve(a),
        } => wire::obsw_serve(&a),
        Command::Budget(args) => orbhls_sim::budget::command(&args).map(|()| false),
        Command::Campaign { args } => return campaign(&args),
    };
    match result {
        Ok(false) => ExitCode::SUCCESS,
        Ok(true) => ExitCode::from(EXIT_SAFETY_FAULT),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(if e.is_config() { 2 } else { 1 })
        }
    }
}

/// Runs with a progress bar on stderr that appears once the run has taken a second.
fn run_with_progress(s: &scenario::Scenario, opts: &RunOptions) -> Result<Summary, SimError> {
    run_runner(s, opts, Runner::new(s, opts)?)
}

fn run_runner(
    s: &scenario::Scenario,
    opts: &RunOptions,
    runner: Runner,
) -> Result<Summary, SimError> {
    let bar =
        ProgressBar::with_draw_target(Some(runner.steps() as u64), ProgressDrawTarget::hidden());
    let method = opts.method.unwrap_or(s.default_method).name();
    bar.set_style(
        ProgressStyle::with_template("{prefix} [{bar:40}] {percent:>3}% {elapsed}/{duration}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    bar.set_prefix(format!("{} {method}", s.name));
    let start = Instant::now();
    let mut shown = false;
    let summary = runner.run(|k| {
        if !shown && start.elapsed() > Duration::from_secs(1) {
            bar.set_draw_target(ProgressDrawTarget::stderr());
            shown = true;
        }
        bar.set_position(k as u64);
    });
    bar.finish_and_clear();
    summary
}

fn write_json(path: &Path, value: &impl serde::Serialize) -> Result<(), SimError> {
    let err = |e: String| SimError::Output {
        path: path.display().to_string(),
        message: e,
    };
    let text = serde_json::to_string_pretty(value).map_err(|e| err(e.to_string()))?;
    std::fs::write(path, text + "\n").map_err(|e| err(e.to_string()))
}

/// Reports the faults of a run on stderr; returns whether there was one.
fn report_faults(summary: &Summary) -> bool {
    for f in &summary.faults {
        eprintln!(
            "safety fault: {} {} at t = {:.4} s: {}; the run stopped after this period with the safe command (exit code {EXIT_SAFETY_FAULT})",
            summary.scenario, summary.method, f.t, f.message
        );
    }
    !summary.faults.is_empty()
}

fn run(
    path: &Path,
    method: Option<Method>,
    out: Option<PathBuf>,
    summary_path: Option<PathBuf>,
    seed: Option<u64>,
    deterministic: bool,
    live: &LiveArgs,
) -> Result<bool, SimError> {
    let s = scenario::load(path)?;
    let Some(addr) = &live.live else {
        let opts = RunOptions {
            method,
            seed,
            mcap: out,
            deterministic,
        };
        let mut runner = Runner::new(&s, &opts)?;
        if let Some(f) = live.pace() {
            runner = runner.paced(f);
        }
        let summary = run_runner(&s, &opts, runner)?;
        print!("{}", table::single(&summary));
        if let Some(p) = summary_path {
            write_json(&p, &summary)?;
        }
        return Ok(report_faults(&summary));
    };
    let opts = RunOptions {
        method,
        seed,
        mcap: None,
        deterministic,
    };
    let server = LiveServer::start(addr)?;
    eprintln!("live: serving ws://{}", server.addr());
    let mut runner = Runner::new(&s, &opts)?.with_live(&s, out.as_deref(), &server)?;
    if let Some(f) = live.pace() {
        runner = runner.paced(f);
    }
    let summary = run_runner(&s, &opts, runner)?;
    let live_summary = server.summary();
    eprintln!(
        "live: {} clients, {} periods sent, {} dropped",
        live_summary.clients, live_summary.sent, live_summary.dropped
    );
    print!("{}", table::single(&summary));
    if let Some(p) = summary_path {
        write_json(&p, &with_live_counters(&p, &summary, &live_summary)?)?;
    }
    if let Some(s) = live.live_linger {
        std::thread::sleep(Duration::from_secs_f64(s));
    }
    server.stop();
    Ok(report_faults(&summary))
}

/// The run's summary with the live view's counters as `live` (for the JSON at `path`).
fn with_live_counters(
    path: &Path,
    summary: &orbhls_sim::metrics::Summary,
    live: &orbhls_sim::log::live::LiveSummary,
) -> Result<serde_json::Value, SimError> {
    let mut value = serde_json::to_value(summary).map_err(|e| SimError::Output {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    if let Some(map) = value.as_object_mut() {
        map.insert(
            "live".to_string(),
            serde_json::to_value(live).unwrap_or_default(),
        );
    }
    Ok(value)
}

fn compare(
    path: &Path,
    methods: Vec<Method>,
    seed: Option<u64>,
    summary_path: Option<PathBuf>,
    deterministic: bool,
) -> Result<bool, SimError> {
    let s = scenario::load(path)?;
    let methods = if methods.is_empty() {
        s.methods.clone()
    } else {
        methods
    };
    for m in &methods {
        s.check_method(*m)?;
    }
    let mut summaries = Vec::new();
    for m in methods {
        let opts = RunOptions {
            method: Some(m),
            seed,
            mcap: None,
            deterministic,
        };
        summaries.push(run_with_progress(&s, &opts)?);
    }
    print!("{}", table::compare(&summaries));
    if let Some(p) = summary_path {
        write_json(&p, &summaries)?;
    }
    let mut faulted = false;
    for s in &summaries {
        faulted |= report_faults(s);
    }
    Ok(faulted)
}

fn analyze(
    path: &Path,
    delays: RangeInclusive<usize>,
    at: Point,
    friction: FrictionModel,
    json: Option<PathBuf>,
) -> Result<(), SimError> {
    let s = scenario::load(path)?;
    let opts = AnalysisOptions {
        delays,
        at,
        friction,
    };
    let a = orbhls_sim::analysis::analyze(&s, &opts)?;
    print!("{}", table::analysis(&a));
    if let Some(p) = json {
        write_json(&p, &a)?;
    }
    Ok(())
}

/// Runs `python3 -m orbhls.campaign ARGS` and returns its exit code.
fn campaign(args: &[OsString]) -> ExitCode {
    let python = std::env::var_os("ORBHLS_PYTHON").unwrap_or_else(|| "python3".into());
    let status = std::process::Command::new(&python)
        .args(["-m", "orbhls.campaign"])
        .args(args)
        .status();
    match status {
        Ok(s) => ExitCode::from(s.code().map_or(1, |c| c.clamp(0, 255) as u8)),
        Err(e) => {
            eprintln!(
                "error: `orbhls campaign` runs in the orbhls Python package, and `{}` could not \
                 be started ({e}): install the package (`pip install 'orbhls[campaign]'`) and set \
                 ORBHLS_PYTHON to its interpreter",
                python.to_string_lossy()
            );
            ExitCode::from(2)
        }
    }
}
