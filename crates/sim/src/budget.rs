//! The control-rate budget: the step time of an HLS modality at a control rate, under the
//! [`realtime`] settings.
//!
//! First the scenario runs in-process ([`Runner::step_with`]) for a stretch (its first
//! `min(seconds, duration)` seconds by default), recording in each period the measurement the
//! HLS was given and the OBSW command. Then a fresh HLS of the method, under the safety
//! [`Supervisor`] built as a run builds it, is driven by the absolute-deadline
//! [`Ticker`](crate::realtime::Ticker) at the budget's rate, with the recorded periods in
//! order (again from the start, after a reset to the initial state, when the budget is
//! longer than the stretch).
//! Each period's step is timed, `observe` plus the supervised `step_at` with the recorded
//! OBSW command, and a period whose step ends after its deadline (the end of the period) is
//! a deadline miss; the wake-up latency (from the release to the start of the step) is
//! recorded too, since a late wake-up can make a miss of a short step. The HLS is given the scenario's own `dt` and timestamps, so that it
//! integrates the same states as the recorded run: the wall-clock rate changes when the
//! step runs, not what it computes. The loop neither allocates nor locks; page faults are
//! counted over the loop alone.

use std::path::PathBuf;

use orbhls_core::hls::{Hls, Method, ObswCommand};
use orbhls_core::safety::Supervisor;
use orbhls_core::{Motion, Se3};
use serde::Serialize;

use crate::error::{Result, SimError};
use crate::obsw::ObswOutput;
use crate::realtime::{self, clock, faults, Kernel, LatencyHistogram, Machine, RealtimeConfig};
use crate::run::{RunOptions, Runner};
use crate::scenario::{self, build, Scenario};
use crate::sensors::Reading;

/// How to measure a budget.
#[derive(Clone, Debug)]
pub struct BudgetOptions {
    /// The method (default: the scenario's).
    pub method: Option<Method>,
    /// The control rate (Hz).
    pub rate_hz: f64,
    /// The length of the timed loop (s of wall-clock time): `round(rate_hz · seconds)` steps.
    pub seconds: f64,
    /// The real-time settings of the loop's thread.
    pub realtime: RealtimeConfig,
    /// The length of the recorded stretch of the scenario (s of simulated time; default
    /// `min(seconds, duration)`).
    pub stretch_seconds: Option<f64>,
}

impl Default for BudgetOptions {
    fn default() -> Self {
        Self {
            method: None,
            rate_hz: 1000.0,
            seconds: 5.0,
            realtime: RealtimeConfig {
                lock_memory: true,
                priority: None,
                cpu: None,
            },
            stretch_seconds: None,
        }
    }
}

/// The measured budget.
#[derive(Clone, Debug, Serialize)]
pub struct BudgetReport {
    /// The scenario's name.
    pub scenario: String,
    /// The method.
    pub method: String,
    /// The control rate (Hz).
    pub rate_hz: f64,
    /// Steps timed.
    pub steps: u64,
    /// Median step time (µs).
    pub p50_us: f64,
    /// 99th percentile of the step time (µs).
    pub p99_us: f64,
    /// 99.9th percentile of the step time (µs).
    pub p999_us: f64,
    /// Longest step (µs).
    pub max_us: f64,
    /// Mean step time (µs).
    pub mean_us: f64,
    /// Steps that ended after their period's deadline.
    pub deadline_misses: u64,
    /// 99th percentile of the wake-up latency, from a period's release to the start of its
    /// step (µs).
    pub wakeup_p99_us: f64,
    /// Longest wake-up latency (µs).
    pub wakeup_max_us: f64,
    /// Minor plus major page faults of the loop's thread during the loop (`None`: not
    /// available on this platform).
    pub page_faults: Option<u64>,
    /// The loop's scheduling policy, `SCHED_FIFO` or `SCHED_OTHER`.
    pub policy: &'static str,
    /// Its `SCHED_FIFO` priority.
    pub priority: Option<i32>,
    /// Whether memory was locked.
    pub memory_locked: bool,
    /// The CPU the loop was pinned to.
    pub cpu: Option<usize>,
    /// Periods of the recorded stretch of the scenario.
    pub recorded_steps: usize,
    /// Safety faults latched by the supervisor in the loop (the safe command was timed in
    /// the periods that followed).
    pub safety_faults: u64,
    /// The machine.
    pub machine: Machine,
    /// The kernel.
    pub kernel: Kernel,
    /// The real-time settings that could not be applied, and why.
    pub warnings: Vec<String>,
}

/// The recorded stretch: per period, the measurement given to the HLS and the OBSW command.
struct Recording {
    readings: Vec<Reading>,
    commands: Vec<ObswOutput>,
}

/// Runs `s` with `method` for `periods` periods (fewer if a safety fault ends it), recording
/// each period.
fn record(s: &Scenario, method: Method, periods: usize) -> Result<Recording> {
    let opts = RunOptions {
        method: Some(method),
        ..RunOptions::default()
    };
    let mut runner = Runner::new(s, &opts)?;
    let mut rec = Recording {
        readings: Vec::with_capacity(periods),
        commands: Vec::with_capacity(periods),
    };
    for k in 0..periods.min(runner.steps()) {
        let faulted = runner.step_with(k, &mut |r| {
            rec.readings.push(r.measurement.clone());
            rec.commands.push(r.obsw.clone());
        })?;
        if faulted {
            break;
        }
    }
    Ok(rec)
}

/// What the timed loop counted.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LoopCounts {
    /// Steps timed.
    pub steps: u64,
    /// Steps that ended after their deadline.
    pub deadline_misses: u64,
    /// Page faults of the thread during the loop.
    pub page_faults: Option<u64>,
    /// Safety faults latched during the loop.
    pub safety_faults: u64,
}

/// The timed loop, built: the recording, the supervised HLS at its initial state and the
/// histogram.
pub struct BudgetLoop {
    hls: Supervisor<Box<dyn Hls>>,
    rec: Recording,
    initial: (Vec<f64>, Vec<f64>, Se3, Motion),
    dt: f64,
    period_ns: u64,
    steps: u64,
    histogram: LatencyHistogram,
    wakeup: LatencyHistogram,
}

fn option_error(s: &Scenario, message: String) -> SimError {
    SimError::config(s.path.display().to_string(), message)
}

impl BudgetLoop {
    /// Records the scenario's stretch and builds the HLS; checks the options.
    pub fn new(s: &Scenario, opts: &BudgetOptions) -> Result<Self> {
        let (rate, seconds) = (opts.rate_hz, opts.seconds);
        if !(rate.is_finite() && rate > 0.0 && rate <= 1e9) {
            return Err(option_error(
                s,
                format!("`--rate` {rate} Hz must be in (0, 1e9]"),
            ));
        }
        if !(seconds.is_finite() && seconds > 0.0) {
            return Err(option_error(
                s,
                format!("`--seconds` {seconds} must be positive"),
            ));
        }
        let steps = (rate * seconds).round();
        if !(1.0..=1e12).contains(&steps) {
            return Err(option_error(
                s,
                format!("`--rate` × `--seconds` = {steps} steps: at least 1 (and at most 10¹²)"),
            ));
        }
        let c = &s.config;
        let stretch = opts.stretch_seconds.unwrap_or(seconds.min(c.duration));
        if !(stretch.is_finite() && stretch > 0.0) {
            return Err(option_error(
                s,
                format!("stretch {stretch} s must be positive"),
            ));
        }
        let method = opts.method.unwrap_or(s.default_method);
        let periods = ((stretch / c.dt).round() as usize).max(1);
        let rec = record(s, method, periods)?;
        if rec.readings.is_empty() {
            return Err(option_error(
                s,
                "the scenario recorded no period".to_string(),
            ));
        }
        let core = |e| SimError::core(0.0, e);
        let inner = build::hls(s, method).map_err(core)?;
        let ee = c.orbital.ee_frame.as_str();
        let hls = Supervisor::new(inner, &s.orbital, &s.facility, ee, c.safety.clone())
            .map_err(|e| option_error(s, format!("`safety`: {e}")))?;
        let (g_b0, v_b0) = build::initial_base(c);
        let initial = (c.orbital.q0.clone(), build::initial_qd(c), g_b0, v_b0);
        let mut this = Self {
            hls,
            rec,
            initial,
            dt: c.dt,
            period_ns: ((1e9 / rate).round() as u64).max(1),
            steps: steps as u64,
            histogram: LatencyHistogram::new(),
            wakeup: LatencyHistogram::new(),
        };
        this.reset()?;
        Ok(this)
    }

    /// Steps the loop will time.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Periods of the recorded stretch.
    pub fn recorded_steps(&self) -> usize {
        self.rec.readings.len()
    }

    /// The step times of the last [`BudgetLoop::run`].
    pub fn histogram(&self) -> &LatencyHistogram {
        &self.histogram
    }

    /// The wake-up latencies (release to start of the step) of the last [`BudgetLoop::run`].
    pub fn wakeup(&self) -> &LatencyHistogram {
        &self.wakeup
    }

    fn reset(&mut self) -> Result<()> {
        let (q, qd, g_b, v_b) = &self.initial;
        self.hls
            .reset(q, qd, g_b, v_b)
            .map_err(|e| SimError::core(0.0, e))
    }

    /// The timed loop (see the module documentation): allocates nothing.
    pub fn run(&mut self) -> Result<LoopCounts> {
        self.histogram.clear();
        self.wakeup.clear();
        let period_ns = self.period_ns;
        let mut counts = LoopCounts::default();
        let faults_before = self.hls.fault_count();
        let pf_before = faults::page_faults();
        let mut ticker = clock::Ticker::new(self.period_ns);
        while counts.steps < self.steps {
            if counts.steps > 0 {
                // Untimed, in the slack before the next release.
                self.reset()?;
            }
            let left = (self.steps - counts.steps) as usize;
            let Self {
                hls,
                rec,
                dt,
                histogram,
                wakeup,
                ..
            } = self;
            let periods = rec.readings.iter().zip(&rec.commands).take(left);
            for (i, (r, o)) in periods.enumerate() {
                let deadline = ticker.wait();
                let start = clock::now_ns();
                wakeup.record_ns(start.saturating_sub(deadline.saturating_sub(period_ns)));
                supervised_period(hls, r, o, i as f64 * *dt, *dt);
                let end = clock::now_ns();
                histogram.record_ns(end.saturating_sub(start));
                counts.deadline_misses += u64::from(end > deadline);
                counts.steps += 1;
            }
        }
        counts.page_faults = match (pf_before, faults::page_faults()) {
            (Some(a), Some(b)) => Some(b.saturating_sub(a)),
            _ => None,
        };
        counts.safety_faults = self.hls.fault_count() - faults_before;
        Ok(counts)
    }
}

/// One timed period: `observe` and the supervised step with the recorded OBSW command.
fn supervised_period(
    hls: &mut Supervisor<Box<dyn Hls>>,
    r: &Reading,
    o: &ObswOutput,
    t: f64,
    dt: f64,
) {
    let m = r.measurement();
    // A failed observation latches a fault; the step then gives the safe command.
    let _ = hls.observe(&m);
    let c = ObswCommand {
        tau_hat: &o.tau_hat,
        f_b_hat: o.f_b_hat,
    };
    let step = hls.step_at(t, &m, &c, dt);
    std::hint::black_box(step.command);
}

/// Measures the budget of `s` with `opts`: records, applies the real-time settings to the
/// calling thread (they stay in force afterwards), runs the timed loop.
pub fn budget(s: &Scenario, opts: &BudgetOptions) -> Result<BudgetReport> {
    let mut l = BudgetLoop::new(s, opts)?;
    let rt = realtime::apply(&opts.realtime);
    let counts = l.run()?;
    let h = l.histogram();
    Ok(BudgetReport {
        scenario: s.name.clone(),
        method: opts.method.unwrap_or(s.default_method).name().to_string(),
        rate_hz: opts.rate_hz,
        steps: counts.steps,
        p50_us: h.percentile_us(0.5),
        p99_us: h.percentile_us(0.99),
        p999_us: h.percentile_us(0.999),
        max_us: h.max_us(),
        mean_us: h.mean_us(),
        deadline_misses: counts.deadline_misses,
        wakeup_p99_us: l.wakeup().percentile_us(0.99),
        wakeup_max_us: l.wakeup().max_us(),
        page_faults: counts.page_faults,
        policy: rt.policy,
        priority: rt.priority,
        memory_locked: rt.memory_locked,
        cpu: rt.cpu,
        recorded_steps: l.recorded_steps(),
        safety_faults: counts.safety_faults,
        machine: Machine::this(),
        kernel: Kernel::this(),
        warnings: rt.warnings,
    })
}

impl BudgetReport {
    /// A human-readable table.
    pub fn table(&self) -> String {
        let opt = |x: Option<String>| x.unwrap_or_else(|| "-".to_string());
        let rows = [
            ("scenario", self.scenario.clone()),
            ("method", self.method.clone()),
            ("rate", format!("{} Hz", self.rate_hz)),
            ("steps", self.steps.to_string()),
            ("p50", format!("{:.2} µs", self.p50_us)),
            ("p99", format!("{:.2} µs", self.p99_us)),
            ("p99.9", format!("{:.2} µs", self.p999_us)),
            ("max", format!("{:.2} µs", self.max_us)),
            ("mean", format!("{:.2} µs", self.mean_us)),
            ("deadline misses", self.deadline_misses.to_string()),
            ("wake-up p99", format!("{:.2} µs", self.wakeup_p99_us)),
            ("wake-up max", format!("{:.2} µs", self.wakeup_max_us)),
            ("page faults", opt(self.page_faults.map(|p| p.to_string()))),
            ("policy", self.policy.to_string()),
            ("priority", opt(self.priority.map(|p| p.to_string()))),
            ("memory locked", self.memory_locked.to_string()),
            ("cpu", opt(self.cpu.map(|c| c.to_string()))),
            ("safety faults", self.safety_faults.to_string()),
            (
                "machine",
                format!(
                    "{} ({} logical cores)",
                    self.machine.cpu_model, self.machine.logical_cores
                ),
            ),
            (
                "kernel",
                format!("{} {}", self.kernel.release, self.kernel.version),
            ),
        ];
        let mut out = String::new();
        for (k, v) in rows {
            out += &format!("{k:<16} {v}\n");
        }
        out
    }
}

/// The `orbhls budget` command line.
#[derive(clap::Args, Clone, Debug)]
pub struct BudgetArgs {
    /// The scenario file (TOML).
    pub scenario: PathBuf,
    /// The HLS method (default: the scenario's).
    #[arg(long, value_parser = parse_method)]
    pub method: Option<Method>,
    /// The control rate (Hz).
    #[arg(long)]
    pub rate: f64,
    /// The length of the timed loop (s).
    #[arg(long, default_value_t = 5.0)]
    pub seconds: f64,
    /// Write the report as JSON.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Run the loop under SCHED_FIFO at this priority (1 to 99).
    #[arg(long)]
    pub priority: Option<i32>,
    /// Pin the loop to this logical CPU.
    #[arg(long)]
    pub cpu: Option<usize>,
    /// Do not lock memory (mlockall).
    #[arg(long)]
    pub no_mlock: bool,
}

fn parse_method(s: &str) -> std::result::Result<Method, String> {
    Method::parse(s).ok_or_else(|| format!("unknown method `{s}` (m1, m2, m3, p0, p1)"))
}

/// `orbhls budget`: measures, prints the table on stdout and the warnings on stderr, writes
/// the JSON report.
pub fn command(a: &BudgetArgs) -> Result<()> {
    let s = scenario::load(&a.scenario)?;
    let opts = BudgetOptions {
        method: a.method,
        rate_hz: a.rate,
        seconds: a.seconds,
        realtime: RealtimeConfig {
            lock_memory: !a.no_mlock,
            priority: a.priority,
            cpu: a.cpu,
        },
        stretch_seconds: None,
    };
    let report = budget(&s, &opts)?;
    for w in &report.warnings {
        eprintln!("warning: {w}");
    }
    print!("{}", report.table());
    if let Some(path) = &a.json {
        let err = |e: String| SimError::Output {
            path: path.display().to_string(),
            message: e,
        };
        let text = serde_json::to_string_pretty(&report).map_err(|e| err(e.to_string()))?;
        std::fs::write(path, text + "\n").map_err(|e| err(e.to_string()))?;
    }
    Ok(())
}
