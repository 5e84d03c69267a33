//! `orbhls`: run HLS scenarios on the simulated facility.
//!
//! ```text
//! orbhls run SCENARIO.toml [--method m1|m2|m3|p0|p1] [--out run.mcap] [--summary run.json] [--seed N]
//! orbhls compare SCENARIO.toml --methods p1,m1 [--seed N] [--summary compare.json]
//! ```
//!
//! Exit codes: 0 success, 2 usage or configuration error, 1 run failure.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use orbhls_core::hls::Method;
use orbhls_sim::metrics::Summary;
use orbhls_sim::run::{RunOptions, Runner};
use orbhls_sim::{scenario, SimError};

mod table;

/// Hardware-in-the-loop simulation of orbital robots on simulated facility manipulators.
#[derive(Parser, Debug)]
#[command(name = "orbhls", version, about)]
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
    },
}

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
        } => run(&scenario, method, out, summary, seed),
        Command::Compare {
            scenario,
            methods,
            seed,
            summary,
        } => compare(&scenario, methods, seed, summary),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(if e.is_config() { 2 } else { 1 })
        }
    }
}

/// Runs with a progress bar on stderr that appears once the run has taken a second.
fn run_with_progress(s: &scenario::Scenario, opts: &RunOptions) -> Result<Summary, SimError> {
    let runner = Runner::new(s, opts)?;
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

fn run(
    path: &Path,
    method: Option<Method>,
    out: Option<PathBuf>,
    summary_path: Option<PathBuf>,
    seed: Option<u64>,
) -> Result<(), SimError> {
    let s = scenario::load(path)?;
    let opts = RunOptions {
        method,
        seed,
        mcap: out,
    };
    let summary = run_with_progress(&s, &opts)?;
    print!("{}", table::single(&summary));
    if let Some(p) = summary_path {
        write_json(&p, &summary)?;
    }
    Ok(())
}

fn compare(
    path: &Path,
    methods: Vec<Method>,
    seed: Option<u64>,
    summary_path: Option<PathBuf>,
) -> Result<(), SimError> {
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
        };
        summaries.push(run_with_progress(&s, &opts)?);
    }
    print!("{}", table::compare(&summaries));
    if let Some(p) = summary_path {
        write_json(&p, &summaries)?;
    }
    Ok(())
}
