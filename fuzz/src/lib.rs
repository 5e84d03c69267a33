//! The bodies of the fuzz targets: one function per target, taking the raw input bytes.
//!
//! A body panics only when a property fails: the library under test panicked, or it returned
//! `Ok` with a non-finite command, or the supervisor let a torque past its limit. Typed
//! errors are the expected answer to bad input and are ignored.
//!
//! `fuzz_targets/*.rs` call these functions under libFuzzer (`scripts/fuzz.sh`);
//! `tests/fuzz_regressions.rs` compiles this file as a module and replays the committed corpus
//! and crash reproducers through the same functions under `cargo test`.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use arbitrary::{Arbitrary, Unstructured};
use orbhls::algorithms::{
    aba, crba, forward_kinematics, frame_jacobian, momentum, rnea, update_frames,
};
use orbhls::hls::{
    Baseline, BaselineKind, FacilityCommand, Hls, HlsConfig, Measurement, ObswCommand, VehicleMap,
    VehicleMeasurement, M1, M2, M3,
};
use orbhls::safety::{SafetyConfig, Supervisor};
use orbhls::sim::link::codec::{
    decode_control, encode_control, peek_header, ArmCommand, ArmState, CodecError, Header,
    LinkCounters, ObswAnswer, ObswState, SeqTracker, VehicleCommand, VehicleSetpoint, VehicleState,
    MAX_JOINTS, MAX_PACKET,
};
use orbhls::sim::run::{RunOptions, Runner};
use orbhls::sim::scenario::{self, ScenarioConfig};
use orbhls::spatial::{Mat3, Vec3};
use orbhls::{model_from_urdf_str, Data, Force, Model, Motion, Root, Se3};

/// At most this many control periods are driven per input.
const MAX_PERIODS: usize = 16;

/// At most this many periods of a fuzzed scenario are run.
const SCENARIO_PERIODS: usize = 3;

/// The end-effector frame of the shipped orbital robot.
const EE: &str = "tool";

/// A configuration well inside the joint limits of the shipped LWR-4.
const Q0: [f64; 7] = [0.2, 0.5, -0.3, -1.2, 0.4, 0.8, -0.1];

// ---------------------------------------------------------------------------------------------
// urdf

/// Target `urdf`: the bytes (lossy UTF-8) as a URDF, with a fixed and with a floating root;
/// a model that loads then goes through the kinematics, Jacobian and dynamics algorithms.
/// Returns the number of models that loaded (0 to 2).
pub fn urdf(data: &[u8]) -> usize {
    let text = String::from_utf8_lossy(data);
    let mut loaded = 0;
    for root in [Root::Fixed, Root::Floating] {
        if let Ok(model) = model_from_urdf_str(&text, root) {
            run_algorithms(&model);
            loaded += 1;
        }
    }
    loaded
}

/// Runs the main algorithms of a loaded model at two configurations; errors are allowed.
fn run_algorithms(model: &Model) {
    let mut data = Data::new(model);
    let (nq, nv) = (model.nq(), model.nv());
    let base = Se3::identity();
    let v: Vec<f64> = (0..nv).map(|i| 0.1 * (i as f64 + 1.0)).collect();
    let tau: Vec<f64> = (0..nv).map(|i| 1.0 - 0.2 * i as f64).collect();
    for q in [
        vec![0.0; nq],
        (0..nq).map(|i| 0.3 - 0.1 * i as f64).collect(),
    ] {
        if forward_kinematics(model, &mut data, &q).is_ok() {
            let _ = update_frames(model, &mut data);
        }
        let _ = rnea(model, &mut data, &base, &q, &v, &tau);
        let _ = crba(model, &mut data, &q);
        let _ = aba(model, &mut data, &base, &q, &v, &tau);
        if model.is_floating() {
            let _ = momentum(model, &mut data, &q, &v);
        }
        for id in model.frame_ids().take(4) {
            let _ = frame_jacobian(model, &mut data, &q, id);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// scenario

/// Target `scenario`: the bytes as a scenario TOML file in `assets/scenarios/`, parsed and
/// checked as [`scenario::load`] does; a scenario that passes then builds its run and runs
/// its first periods.
///
/// Only scenarios whose model paths name one of the shipped URDFs are checked, so that the
/// fuzzer never reads arbitrary files of the machine (a device file could block it).
/// Returns the number of runs that were built (one per valid method).
pub fn scenario(data: &[u8]) -> usize {
    let Ok(text) = std::str::from_utf8(data) else {
        return 0;
    };
    let Ok(config) = toml::from_str::<ScenarioConfig>(text) else {
        return 0;
    };
    let path = assets().join("scenarios").join("fuzz_input.toml");
    let orbital = [&config.orbital.urdf, &config.orbital.arm_urdf];
    if orbital
        .into_iter()
        .flatten()
        .any(|m| !is_shipped_urdf(&path, m))
        || !is_shipped_urdf(&path, &config.facility.arm_urdf)
    {
        return 0;
    }
    let Ok(s) = scenario::from_config(&path, config) else {
        return 0;
    };
    let _ = s.steps();
    let mut built = 0;
    for &method in &s.methods {
        let opts = RunOptions {
            method: Some(method),
            ..RunOptions::default()
        };
        if let Ok(mut runner) = Runner::new(&s, &opts) {
            built += 1;
            for k in 0..runner.steps().min(SCENARIO_PERIODS) {
                if runner.step(k).is_err() {
                    break;
                }
            }
        }
    }
    built
}

/// The folder of the shipped models and scenarios.
fn assets() -> &'static Path {
    static ASSETS: OnceLock<PathBuf> = OnceLock::new();
    ASSETS.get_or_init(|| {
        // The root package (tests/) or the fuzz package (fuzz/).
        let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
        let assets = if dir.join("assets").is_dir() {
            dir.join("assets")
        } else {
            dir.join("../assets")
        };
        assets.canonicalize().expect("the assets folder exists")
    })
}

/// True when `model`, relative to the scenario at `scenario`, is a URDF in `assets/`.
fn is_shipped_urdf(scenario: &Path, model: &str) -> bool {
    let dir = scenario.parent().unwrap_or(Path::new("."));
    match dir.join(model).canonicalize() {
        Ok(p) => p.parent() == Some(assets()) && p.extension().is_some_and(|e| e == "urdf"),
        Err(_) => false,
    }
}

// ---------------------------------------------------------------------------------------------
// Structured inputs of the step targets

/// A number, often a special one.
#[derive(Arbitrary, Clone, Copy, Debug)]
enum Value {
    /// `i · 1e-4`: within about ±3.3.
    Small(i16),
    /// Any bit pattern.
    Raw(f64),
    Zero,
    Nan,
    Inf,
    NegInf,
    Huge,
    NegHuge,
    Subnormal,
}

impl Value {
    fn get(self) -> f64 {
        match self {
            Value::Small(i) => f64::from(i) * 1e-4,
            Value::Raw(x) => x,
            Value::Zero => 0.0,
            Value::Nan => f64::NAN,
            Value::Inf => f64::INFINITY,
            Value::NegInf => f64::NEG_INFINITY,
            Value::Huge => 1e300,
            Value::NegHuge => -1e300,
            Value::Subnormal => 1e-320,
        }
    }
}

fn values<const N: usize>(v: &[Value; N]) -> [f64; N] {
    v.map(Value::get)
}

/// A joint vector: usually of the right length (7), sometimes not.
#[derive(Arbitrary, Clone, Debug)]
enum Vector {
    Joints([Value; 7]),
    Zeros,
    Any(Vec<Value>),
}

impl Vector {
    fn get(&self) -> Vec<f64> {
        match self {
            Vector::Joints(v) => values(v).to_vec(),
            Vector::Zeros => vec![0.0; 7],
            Vector::Any(v) => v.iter().take(32).map(|x| x.get()).collect(),
        }
    }
}

/// A pose: identity, from position and roll-pitch-yaw, or a raw (possibly not orthonormal)
/// rotation matrix.
#[derive(Arbitrary, Clone, Debug)]
enum Pose {
    Identity,
    XyzRpy([Value; 3], [Value; 3]),
    Raw([Value; 9], [Value; 3]),
}

impl Pose {
    fn get(&self) -> Se3 {
        match self {
            Pose::Identity => Se3::identity(),
            Pose::XyzRpy(x, r) => Se3::from_xyz_rpy(values(x), values(r)),
            Pose::Raw(r, x) => {
                let [x, y, z] = values(x);
                Se3::new(Mat3::from_row_slice(&values(r)), Vec3::new(x, y, z))
            }
        }
    }
}

fn wrench(w: &Option<[Value; 6]>) -> Force {
    w.as_ref()
        .map_or_else(Force::zero, |w| Force::from_slice(&values(w)))
}

fn twist(v: &Option<[Value; 6]>) -> Motion {
    v.as_ref()
        .map_or_else(Motion::zero, |v| Motion::from_slice(&values(v)))
}

/// One control period's inputs.
#[derive(Arbitrary, Clone, Debug)]
struct Period {
    q: Vector,
    /// `q` is an offset `0.1 q` from [`Q0`] (to get past the limit checks), not absolute.
    near_q0: bool,
    qd: Vector,
    tau: Vector,
    f_e: Option<[Value; 6]>,
    f_b: Option<[Value; 6]>,
    vehicle: Option<(Pose, Option<[Value; 6]>)>,
    /// The period; `None`: 1 ms.
    dt: Option<Value>,
    /// The supervisor's timestamp; `None`: a step without one (only `dt` is watched).
    t: Option<Value>,
    /// Reset the HLS (and clear a latched fault) before the period.
    reset: bool,
}

/// A period's inputs as the HLS takes them.
struct Inputs {
    q: Vec<f64>,
    qd: Vec<f64>,
    tau: Vec<f64>,
    f_e: Force,
    f_b: Force,
    vehicle: Option<VehicleMeasurement>,
    dt: f64,
}

impl Period {
    fn inputs(&self) -> Inputs {
        let q = self.q.get();
        let q = if self.near_q0 && q.len() == Q0.len() {
            q.iter().zip(Q0).map(|(x, q0)| q0 + 0.1 * x).collect()
        } else {
            q
        };
        Inputs {
            q,
            qd: self.qd.get(),
            tau: self.tau.get(),
            f_e: wrench(&self.f_e),
            f_b: wrench(&self.f_b),
            vehicle: self.vehicle.as_ref().map(|(pose, v)| VehicleMeasurement {
                pose: pose.get(),
                twist: twist(v),
            }),
            dt: self.dt.map_or(1e-3, Value::get),
        }
    }
}

impl Inputs {
    fn measurement(&self) -> Measurement<'_> {
        Measurement {
            q: &self.q,
            qd: &self.qd,
            f_e: self.f_e,
            vehicle: self.vehicle,
        }
    }
    fn command(&self) -> ObswCommand<'_> {
        ObswCommand {
            tau_hat: &self.tau,
            f_b_hat: self.f_b,
        }
    }
    /// The reset state: the vehicle measurement, or the identity at rest.
    fn reset(&self, hls: &mut dyn Hls) {
        let v = self.vehicle.unwrap_or_default();
        let _ = hls.reset(&self.q, &self.qd, &v.pose, &v.twist);
    }
}

/// The shipped models: the orbital LWR-4, the fixed-base LWR-4 (M1, P0, P1) and the
/// vehicle-manipulator (M2, M3).
struct Models {
    orbital: Model,
    ogfm: Model,
    vm: Model,
}

fn models() -> &'static Models {
    static MODELS: OnceLock<Models> = OnceLock::new();
    MODELS.get_or_init(|| {
        let orbital = include_str!("../../assets/orbital_lwr4.urdf");
        let arm = include_str!("../../assets/lwr4.urdf");
        Models {
            orbital: model_from_urdf_str(orbital, Root::Floating).expect("orbital_lwr4 loads"),
            ogfm: model_from_urdf_str(arm, Root::Fixed).expect("lwr4 loads"),
            vm: model_from_urdf_str(orbital, Root::Floating).expect("orbital_lwr4 loads"),
        }
    })
}

fn is_finite(c: &FacilityCommand) -> bool {
    c.tau.iter().all(|t| t.is_finite())
        && c.vehicle_wrench.is_finite()
        && c.vehicle_pose.is_finite()
        && c.vehicle_twist.is_finite()
}

// ---------------------------------------------------------------------------------------------
// hls_step

/// The modalities of `hls_step`.
#[derive(Arbitrary, Clone, Copy, Debug)]
enum Modality {
    M1,
    M2General,
    M2Paper,
    M3,
    P0,
    P1,
    P1Vehicle,
}

#[derive(Arbitrary, Debug)]
struct StepInput {
    modality: Modality,
    periods: Vec<Period>,
}

fn build(modality: Modality) -> Box<dyn Hls> {
    let Models { orbital, ogfm, vm } = models();
    let cfg = HlsConfig::default();
    let paper = HlsConfig {
        vehicle_map: VehicleMap::Paper,
        ..cfg
    };
    match modality {
        Modality::M1 => Box::new(M1::new(orbital, ogfm, EE, cfg).expect("M1 builds")),
        Modality::M2General => Box::new(M2::new(orbital, vm, EE, cfg).expect("M2 builds")),
        Modality::M2Paper => Box::new(M2::new(orbital, vm, EE, paper).expect("M2 builds")),
        Modality::M3 => Box::new(M3::new(orbital, vm, EE, cfg).expect("M3 builds")),
        Modality::P0 => Box::new(baseline(BaselineKind::P0, orbital, ogfm)),
        Modality::P1 => Box::new(baseline(BaselineKind::P1, orbital, ogfm)),
        Modality::P1Vehicle => Box::new(
            Baseline::on_vehicle(BaselineKind::P1, orbital, vm, EE, cfg)
                .expect("P1 (vehicle) builds"),
        ),
    }
}

fn baseline(kind: BaselineKind, orbital: &Model, ogfm: &Model) -> Baseline {
    Baseline::new(kind, orbital, ogfm, EE, HlsConfig::default()).expect("the baseline builds")
}

/// Target `hls_step`: one modality, built from the shipped models, driven through
/// `reset`/`observe`/`step` with arbitrary inputs: every `Ok` command is finite and of the
/// arm's length. Returns the number of `Ok` steps.
pub fn hls_step(data: &[u8]) -> usize {
    let Ok(input) = StepInput::arbitrary_take_rest(Unstructured::new(data)) else {
        return 0;
    };
    let mut hls = build(input.modality);
    let n = hls.nq();
    let mut ok = 0;
    for p in input.periods.iter().take(MAX_PERIODS) {
        let x = p.inputs();
        if p.reset {
            x.reset(hls.as_mut());
        }
        let m = x.measurement();
        let _ = hls.observe(&m);
        if let Ok(c) = hls.step(&m, &x.command(), x.dt) {
            assert!(
                is_finite(c),
                "{:?}: non-finite command {c:?}",
                input.modality
            );
            assert_eq!(c.tau.len(), n, "{:?}: command length", input.modality);
            ok += 1;
        }
    }
    ok
}

// ---------------------------------------------------------------------------------------------
// supervisor

/// The modalities of `supervisor`.
#[derive(Arbitrary, Clone, Copy, Debug)]
enum Supervised {
    M1,
    M2,
    M3,
    P0,
    P1,
}

/// Changes to the default [`SafetyConfig`].
#[derive(Arbitrary, Clone, Debug)]
struct ConfigInput {
    position_margin: Option<Value>,
    velocity_scale: Option<Value>,
    torque_scale: Option<Value>,
    torque_rate_limit: Option<Value>,
    vehicle_speed_limit: Option<Value>,
    momentum_jump_tol: Option<Value>,
    max_period: Option<Value>,
    damping: Option<Vector>,
}

impl ConfigInput {
    fn get(&self) -> SafetyConfig {
        let d = SafetyConfig::default();
        let or = |v: Option<Value>, x: f64| v.map_or(x, Value::get);
        SafetyConfig {
            position_margin: or(self.position_margin, d.position_margin),
            velocity_scale: or(self.velocity_scale, d.velocity_scale),
            torque_scale: or(self.torque_scale, d.torque_scale),
            torque_rate_limit: or(self.torque_rate_limit, d.torque_rate_limit),
            vehicle_speed_limit: or(self.vehicle_speed_limit, d.vehicle_speed_limit),
            momentum_jump_tol: or(self.momentum_jump_tol, d.momentum_jump_tol),
            max_period: or(self.max_period, d.max_period),
            damping: self.damping.as_ref().map_or(d.damping, Vector::get),
            ..d
        }
    }
}

#[derive(Arbitrary, Debug)]
struct SupervisorInput {
    modality: Supervised,
    config: Option<ConfigInput>,
    periods: Vec<Period>,
}

/// Target `supervisor`: one modality under the safety supervisor (default or arbitrary
/// limits), driven with arbitrary inputs and timestamps: the command is always finite (a NaN
/// never reaches it) and within the scaled effort limits. Returns the number of periods
/// that passed every check (no fault latched after the step).
pub fn supervisor(data: &[u8]) -> usize {
    let Ok(input) = SupervisorInput::arbitrary_take_rest(Unstructured::new(data)) else {
        return 0;
    };
    let Models { orbital, ogfm, vm } = models();
    let config = input
        .config
        .as_ref()
        .map_or_else(SafetyConfig::default, ConfigInput::get);
    let cfg = HlsConfig::default();
    let periods = &input.periods[..input.periods.len().min(MAX_PERIODS)];
    match input.modality {
        Supervised::M1 => {
            let hls = M1::new(orbital, ogfm, EE, cfg).expect("M1 builds");
            supervise(hls, ogfm, config, periods)
        }
        Supervised::M2 => {
            let hls = M2::new(orbital, vm, EE, cfg).expect("M2 builds");
            supervise(hls, vm, config, periods)
        }
        Supervised::M3 => {
            let hls = M3::new(orbital, vm, EE, cfg).expect("M3 builds");
            supervise(hls, vm, config, periods)
        }
        Supervised::P0 => supervise(
            baseline(BaselineKind::P0, orbital, ogfm),
            ogfm,
            config,
            periods,
        ),
        Supervised::P1 => supervise(
            baseline(BaselineKind::P1, orbital, ogfm),
            ogfm,
            config,
            periods,
        ),
    }
}

/// Drives `hls` under a supervisor on `facility`; a configuration the supervisor refuses
/// ends the input. Returns the number of periods without a latched fault.
fn supervise<H: Hls>(hls: H, facility: &Model, config: SafetyConfig, periods: &[Period]) -> usize {
    let limits: Vec<f64> = facility
        .limits()
        .iter()
        .map(|l| l.effort * config.torque_scale)
        .collect();
    let Ok(mut sup) = Supervisor::new(hls, &models().orbital, facility, EE, config) else {
        return 0;
    };
    let mut nominal = 0;
    for (k, p) in periods.iter().enumerate() {
        let x = p.inputs();
        let m = x.measurement();
        if p.reset {
            x.reset(&mut sup);
            let _ = sup.clear_fault(&m);
        }
        let _ = sup.observe(&m);
        let c = x.command();
        let cmd = match p.t {
            Some(t) => sup.step_at(t.get(), &m, &c, x.dt).command,
            None => match sup.step(&m, &c, x.dt) {
                Ok(cmd) => cmd,
                Err(e) => panic!("period {k}: a supervised step failed: {e}"),
            },
        };
        let cmd = cmd.clone();
        if sup.fault().is_none() {
            nominal += 1;
        }
        assert!(is_finite(&cmd), "period {k}: non-finite command {cmd:?}");
        assert_eq!(cmd.tau.len(), limits.len(), "period {k}: command length");
        for (i, (t, e)) in cmd.tau.iter().zip(&limits).enumerate() {
            assert!(t.abs() <= *e, "period {k}: |tau[{i}]| = {} > {e}", t.abs());
        }
    }
    nominal
}

// ---------------------------------------------------------------------------------------------
// link

/// A rotation that went through the vehicle link's quaternion twice: each matrix entry within
/// this of the first decode.
const LINK_QUAT_TOL: f64 = 1e-14;

/// Target `link`: the bytes decoded as every message of the links (the binary decoders for the
/// joint count in the header, if it is a valid one); each error is classified and counted.
/// Every `Ok` message is finite, and re-encodes to bytes that decode to the same message.
/// Returns the number of decoders that accepted the bytes.
pub fn link(data: &[u8]) -> usize {
    let n = peek_header(data).map_or(7, |h| usize::from(h.n).min(MAX_JOINTS));
    let mut counters = LinkCounters::default();
    let mut seq = SeqTracker::new();
    // The sequence counter of a binary packet, the low 32 bits of a vehicle message's IPOC.
    let mut count = |r: Result<u32, CodecError>| match r {
        Ok(s) => {
            counters.arrival(seq.classify(s));
            1
        }
        Err(e) => {
            counters.bad(&e);
            0
        }
    };
    let ipoc = |i: u64| i as u32;
    let ok = count(link_arm_state(data, n).map(|h| h.seq))
        + count(link_arm_command(data, n).map(|h| h.seq))
        + count(link_obsw_state(data, n).map(|h| h.seq))
        + count(link_obsw_answer(data, n).map(|h| h.seq))
        + count(link_control(data).map(|h| h.seq))
        + count(link_vehicle_state(data).map(ipoc))
        + count(link_vehicle_command(data).map(ipoc));
    assert_eq!(counters.received, 7, "every decode is counted once");
    ok
}

/// Re-encodes with `encode` and decodes into a fresh message with `decode`: the same
/// message and header.
fn link_again<M: PartialEq + std::fmt::Debug>(
    m: &M,
    h: &Header,
    fresh: M,
    encode: impl Fn(&M, u32, u64, &mut [u8]) -> Result<usize, CodecError>,
    decode: impl Fn(&mut M, &[u8]) -> Result<Header, CodecError>,
) {
    let mut buf = [0u8; MAX_PACKET];
    let len = encode(m, h.seq, h.stamp_ns, &mut buf).expect("a decoded message re-encodes");
    let mut again = fresh;
    let h2 = decode(&mut again, &buf[..len]).expect("a re-encoded message decodes");
    assert_eq!(
        (h2.kind, h2.seq, h2.n, h2.stamp_ns),
        (h.kind, h.seq, h.n, h.stamp_ns)
    );
    assert_eq!(&again, m, "the message changed in a round trip");
}

fn all_finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn link_arm_state(data: &[u8], n: usize) -> Result<Header, CodecError> {
    let mut m = ArmState::new(n);
    let h = m.decode(data)?;
    assert!(all_finite(&m.q) && all_finite(&m.qd) && all_finite(&m.tau_measured));
    assert!(m.wrench.is_finite(), "non-finite {m:?}");
    link_again(&m, &h, ArmState::new(n), ArmState::encode, ArmState::decode);
    Ok(h)
}

fn link_arm_command(data: &[u8], n: usize) -> Result<Header, CodecError> {
    let mut m = ArmCommand::new(n);
    let h = m.decode(data)?;
    assert!(all_finite(&m.tau), "non-finite {m:?}");
    link_again(
        &m,
        &h,
        ArmCommand::new(n),
        ArmCommand::encode,
        ArmCommand::decode,
    );
    Ok(h)
}

fn link_obsw_state(data: &[u8], n: usize) -> Result<Header, CodecError> {
    let mut m = ObswState::new(n);
    let h = m.decode(data)?;
    let s = &m.state;
    let poses = all_finite(s.g_b.rot.as_slice()) && all_finite(s.g_b.trans.as_slice());
    let twists = s.v_b.is_finite() && s.mu.is_finite() && s.momentum_map.is_finite();
    let joints = all_finite(s.q.as_slice()) && all_finite(s.qd.as_slice());
    assert!(m.t.is_finite() && poses && twists && joints && m.f_e.is_finite());
    link_again(
        &m,
        &h,
        ObswState::new(n),
        ObswState::encode,
        ObswState::decode,
    );
    Ok(h)
}

fn link_obsw_answer(data: &[u8], n: usize) -> Result<Header, CodecError> {
    let mut m = ObswAnswer::new(n);
    let h = m.decode(data)?;
    assert!(
        all_finite(&m.tau_hat) && m.f_b_hat.is_finite(),
        "non-finite {m:?}"
    );
    link_again(
        &m,
        &h,
        ObswAnswer::new(n),
        ObswAnswer::encode,
        ObswAnswer::decode,
    );
    Ok(h)
}

fn link_control(data: &[u8]) -> Result<Header, CodecError> {
    let h = decode_control(data)?;
    let mut buf = [0u8; MAX_PACKET];
    let len = encode_control(h.kind, h.seq, h.n, h.stamp_ns, &mut buf).expect("re-encodes");
    // Control packets carry no flags: a receiver ignores them, a sender writes 0.
    assert_eq!(decode_control(&buf[..len]), Ok(Header { flags: 0, ..h }));
    Ok(h)
}

/// A pose decoded from the vehicle link: finite, and within [`LINK_QUAT_TOL`] of `b`.
fn same_pose(a: &Se3, b: &Se3) -> bool {
    let finite = all_finite(a.rot.as_slice()) && all_finite(a.trans.as_slice());
    finite && a.trans == b.trans && (a.rot - b.rot).amax() <= LINK_QUAT_TOL
}

fn link_vehicle_state(data: &[u8]) -> Result<u64, CodecError> {
    let m = VehicleState::decode(data)?;
    let mut buf = [0u8; MAX_PACKET];
    let len = m
        .encode(&mut buf)
        .expect("a decoded vehicle state re-encodes");
    let again = VehicleState::decode(&buf[..len]).expect("and decodes");
    assert_eq!((again.ipoc, again.stamp_ns), (m.ipoc, m.stamp_ns));
    assert!(same_pose(&again.pose, &m.pose), "{again:?} != {m:?}");
    Ok(m.ipoc)
}

fn link_vehicle_command(data: &[u8]) -> Result<u64, CodecError> {
    let m = VehicleCommand::decode(data)?;
    let mut buf = [0u8; MAX_PACKET];
    let len = m
        .encode(&mut buf)
        .expect("a decoded vehicle command re-encodes");
    let again = VehicleCommand::decode(&buf[..len]).expect("and decodes");
    assert_eq!((again.ipoc, again.stamp_ns), (m.ipoc, m.stamp_ns));
    let same = match (&again.setpoint, &m.setpoint) {
        (VehicleSetpoint::Pose(a), VehicleSetpoint::Pose(b)) => same_pose(a, b),
        (VehicleSetpoint::PoseTwist(a, va), VehicleSetpoint::PoseTwist(b, vb)) => {
            same_pose(a, b) && va.is_finite() && va == vb
        }
        (VehicleSetpoint::Wrench(a), VehicleSetpoint::Wrench(b)) => a.is_finite() && a == b,
        _ => false,
    };
    assert!(same, "{again:?} != {m:?}");
    Ok(m.ipoc)
}
