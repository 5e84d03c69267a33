//! The live view, `orbhls run --live`: a WebSocket client on loopback speaking the Foxglove
//! protocol subscribes to a live run and decodes its messages with the advertised schemas,
//! the same messages as in the run's MCAP file; a client that stops reading does not slow
//! the run; a live run is paced to real time; an address in use is a clear error.
//!
//! Every run is a child process on a port the system picks (`127.0.0.1:0`), killed if a
//! test fails; every wait is bounded.

mod common;
#[path = "common/log.rs"]
mod log_reader;

use std::collections::BTreeMap;
use std::io::{BufRead, BufReader};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::mpsc::{self, Receiver};
use std::time::{Duration, Instant};

use base64::Engine;
use common::{asset, temp_path};
use log_reader::{decode_log, list, num, text};
use orbhls_sim::log::TOPICS;
use prost::Message as _;
use prost_reflect::{DescriptorPool, DynamicMessage, MessageDescriptor};
use serde_json::Value;
use tungstenite::client::IntoClientRequest;
use tungstenite::{Message, WebSocket};

/// Every wait of these tests ends by this.
const TIMEOUT: Duration = Duration::from_secs(120);

/// Scenario 1 on the LWR-4, `duration` s long, written to a file of its own.
fn scenario(name: &str, duration: f64) -> PathBuf {
    let text = std::fs::read_to_string(asset("scenarios/scenario1_lwr4.toml")).unwrap();
    let assets = asset("").canonicalize().unwrap();
    let mut done = false;
    let mut out = String::new();
    for line in text.lines() {
        if !done && line.starts_with("duration = ") {
            out.push_str(&format!("duration = {duration:?}\n"));
            done = true;
        } else {
            out.push_str(&line.replace("\"../", &format!("\"{}/", assets.display())));
            out.push('\n');
        }
    }
    assert!(done, "the scenario has a duration");
    let path = temp_path(&format!("{name}.toml"));
    std::fs::write(&path, out).unwrap();
    path
}

/// A running `orbhls run`, killed when dropped.
struct Run {
    child: Child,
    stderr: Receiver<String>,
    started: Instant,
}

impl Run {
    /// Starts `orbhls run ARGS`; with `--live`, waits for the address it serves.
    fn start(args: &[&str]) -> (Self, Option<String>) {
        let (mut run, live) = Self::spawn(args);
        let addr = live.then(|| run.served());
        (run, addr)
    }

    /// Starts `orbhls run ARGS`; whether it is a live run.
    fn spawn(args: &[&str]) -> (Self, bool) {
        let started = Instant::now();
        let mut child = Command::new(env!("CARGO_BIN_EXE_orbhls"))
            .arg("run")
            .args(args)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let stderr = child.stderr.take().unwrap();
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stderr).lines() {
                let Ok(line) = line else { break };
                if tx.send(line).is_err() {
                    break;
                }
            }
        });
        let run = Self {
            child,
            stderr: rx,
            started,
        };
        (run, args.contains(&"--live"))
    }

    /// The address of the `live: serving ws://ADDR` line.
    fn served(&mut self) -> String {
        loop {
            let line = self
                .stderr
                .recv_timeout(TIMEOUT)
                .expect("the run says where it serves");
            if let Some(addr) = line.strip_prefix("live: serving ws://") {
                return addr.to_string();
            }
        }
    }

    /// Waits for the end of the run; its status and wall time since its start.
    fn wait(&mut self) -> (ExitStatus, Duration) {
        loop {
            if let Some(status) = self.child.try_wait().unwrap() {
                return (status, self.started.elapsed());
            }
            assert!(self.started.elapsed() < TIMEOUT, "the run did not end");
            std::thread::sleep(Duration::from_millis(5));
        }
    }

    /// What the run said on stderr, once it has ended: every line up to the pipe's end
    /// (the reader thread may still be forwarding them when the process has exited).
    fn said(&self) -> String {
        let mut lines = Vec::new();
        let until = Instant::now() + TIMEOUT;
        while let Some(left) = until.checked_duration_since(Instant::now()) {
            match self.stderr.recv_timeout(left) {
                Ok(line) => lines.push(line),
                Err(_) => break,
            }
        }
        lines.join("\n")
    }
}

impl Drop for Run {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A channel as advertised.
struct Advertised {
    topic: String,
    schema: String,
    message: MessageDescriptor,
}

/// A client of the Foxglove WebSocket protocol.
struct Viewer {
    ws: WebSocket<TcpStream>,
    channels: BTreeMap<u64, Advertised>,
}

impl Viewer {
    /// Connects and reads `serverInfo` and the advertisements of every channel of
    /// [`TOPICS`].
    fn connect(addr: &str) -> Self {
        let stream = TcpStream::connect(addr).unwrap();
        stream.set_read_timeout(Some(TIMEOUT)).unwrap();
        let mut request = format!("ws://{addr}").into_client_request().unwrap();
        request
            .headers_mut()
            .insert("Sec-WebSocket-Protocol", "foxglove.sdk.v1".parse().unwrap());
        let (ws, response) = tungstenite::client(request, stream).unwrap();
        assert_eq!(
            response.headers()["Sec-WebSocket-Protocol"],
            "foxglove.sdk.v1"
        );
        let mut viewer = Self {
            ws,
            channels: BTreeMap::new(),
        };
        let mut info = false;
        while !(info
            && TOPICS
                .iter()
                .all(|t| viewer.channels.values().any(|c| c.topic == *t)))
        {
            let Message::Text(json) = viewer.ws.read().unwrap() else {
                continue;
            };
            let v: Value = serde_json::from_str(json.as_str()).unwrap();
            match v["op"].as_str().unwrap() {
                "serverInfo" => {
                    assert_eq!(v["name"], "orbhls");
                    info = true;
                }
                "advertise" => viewer.advertised(&v),
                _ => {}
            }
        }
        viewer
    }

    fn advertised(&mut self, v: &Value) {
        for c in v["channels"].as_array().unwrap() {
            assert_eq!(c["encoding"], "protobuf", "{c}");
            assert_eq!(c["schemaEncoding"], "protobuf", "{c}");
            let data = base64::engine::general_purpose::STANDARD
                .decode(c["schema"].as_str().unwrap())
                .unwrap();
            let schema = c["schemaName"].as_str().unwrap().to_string();
            let pool = DescriptorPool::decode(data.as_slice()).expect("a file descriptor set");
            let message = pool
                .get_message_by_name(&schema)
                .expect("the named message");
            self.channels.insert(
                c["id"].as_u64().unwrap(),
                Advertised {
                    topic: c["topic"].as_str().unwrap().to_string(),
                    schema,
                    message,
                },
            );
        }
    }

    /// Subscribes to `topics`, each with its channel's id as the subscription's.
    fn subscribe(&mut self, topics: &[&str]) {
        let subs: Vec<Value> = self
            .channels
            .iter()
            .filter(|(_, c)| topics.contains(&c.topic.as_str()))
            .map(|(id, _)| serde_json::json!({"id": id, "channelId": id}))
            .collect();
        assert_eq!(subs.len(), topics.len());
        let msg = serde_json::json!({"op": "subscribe", "subscriptions": subs});
        self.ws.send(Message::text(msg.to_string())).unwrap();
    }

    /// The next message data, `(topic, log time ns, message)`; `None` once the server has
    /// closed the connection.
    fn next(&mut self) -> Option<(String, u64, DynamicMessage)> {
        loop {
            let frame = match self.ws.read() {
                Ok(Message::Binary(b)) => b,
                Ok(Message::Close(_)) | Err(_) => return None,
                Ok(_) => continue,
            };
            // Opcode 1 (message data), subscription id (u32), log time (u64 ns), payload.
            assert_eq!(frame[0], 1, "a message data frame");
            let sub = u32::from_le_bytes(frame[1..5].try_into().unwrap()) as u64;
            let t = u64::from_le_bytes(frame[5..13].try_into().unwrap());
            let c = &self.channels[&sub];
            let msg = DynamicMessage::decode(c.message.clone(), &frame[13..])
                .unwrap_or_else(|e| panic!("{}: {e}", c.topic));
            return Some((c.topic.clone(), t, msg));
        }
    }
}

/// The summary JSON of a run.
fn summary(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn a_viewer_decodes_the_live_channels_the_same_as_the_file() {
    let toml = scenario("viewer", 2.0);
    let (mcap, json) = (temp_path("viewer.mcap"), temp_path("viewer.json"));
    let (mut run, addr) = Run::start(&[
        toml.to_str().unwrap(),
        "--live",
        "127.0.0.1:0",
        "--out",
        mcap.to_str().unwrap(),
        "--summary",
        json.to_str().unwrap(),
    ]);
    let mut viewer = Viewer::connect(&addr.unwrap());
    let schema = |topic: &str| {
        let c = viewer.channels.values().find(|c| c.topic == topic).unwrap();
        c.schema.clone()
    };
    assert_eq!(schema("/orbital_state"), "orbhls.OrbitalState");
    assert_eq!(schema("/tf"), "foxglove.FrameTransforms");
    viewer.subscribe(&["/orbital_state", "/tf", "/contact/power"]);
    let mut seen: Vec<(String, u64, DynamicMessage)> = Vec::new();
    while let Some(m) = viewer.next() {
        seen.push(m);
    }
    let (status, _) = run.wait();
    assert!(status.success(), "{}", run.said());

    // Decoded with the advertised schemas: the orbhls messages carry their time, /tf is the
    // tree from `world` of the HLS's robot and the others.
    let count = |topic: &str| seen.iter().filter(|m| m.0 == topic).count();
    // A paced run of 2 s: the viewer, subscribed within a few ms of the start, sees most of
    // it.
    assert!(
        count("/orbital_state") > 1000,
        "{}",
        count("/orbital_state")
    );
    // /tf every 10 ms.
    assert!(count("/tf") > 100, "{}", count("/tf"));
    for (topic, t, msg) in &seen {
        match topic.as_str() {
            "/orbital_state" | "/contact/power" => {
                assert!(
                    (num(msg, "t") - *t as f64 * 1e-9).abs() < 1e-9,
                    "{topic} at {t}"
                );
            }
            "/tf" => {
                let tfs = list(msg, "transforms");
                assert!(tfs.iter().any(|f| text(f, "parent_frame_id") == "world"));
                assert!(tfs
                    .iter()
                    .any(|f| text(f, "child_frame_id").starts_with("hls/")));
                assert!(tfs
                    .iter()
                    .any(|f| text(f, "child_frame_id").starts_with("reference/")));
            }
            other => panic!("not subscribed: {other}"),
        }
    }

    // The same messages in the file: every one the viewer saw equals the file's at its time.
    let logged = decode_log(&std::fs::read(&mcap).unwrap());
    // (Compared encoded: the two sides decode with descriptor pools of their own.)
    let file: BTreeMap<(&str, u64), Vec<u8>> = logged
        .iter()
        .map(|d| ((d.topic.as_str(), d.log_time), d.msg.encode_to_vec()))
        .collect();
    for (topic, t, msg) in &seen {
        let in_file = file.get(&(topic.as_str(), *t));
        assert_eq!(in_file, Some(&msg.encode_to_vec()), "{topic} at {t}");
    }

    let s = summary(&json);
    let live = &s["live"];
    assert_eq!(live["clients"], 1, "{live}");
    assert_eq!(live["subscriptions"], 3, "{live}");
    // With a file, the loop waits for the log's thread: every period is sent.
    assert_eq!(live["sent"], s["steps"], "{live}");
    assert_eq!(live["dropped"], 0, "{live}");
    for p in [toml, mcap, json] {
        let _ = std::fs::remove_file(p);
    }
}

/// The wall time of a run in its summary, s.
fn wall(s: &Value) -> f64 {
    s["wall_time_s"].as_f64().unwrap()
}

#[test]
fn a_stalled_viewer_does_not_slow_the_run() {
    // 14 s simulated, unpaced: about a second of wall time, long enough for a viewer to
    // subscribe early in the run.
    let toml = scenario("stalled", 14.0);
    let json = temp_path("stalled.json");
    let args = |json: &Path| {
        vec![
            toml.to_str().unwrap().to_string(),
            "--live".to_string(),
            "127.0.0.1:0".to_string(),
            "--no-pace".to_string(),
            "--summary".to_string(),
            json.to_str().unwrap().to_string(),
        ]
    };
    let alone_args = args(&json);
    let alone_args: Vec<&str> = alone_args.iter().map(String::as_str).collect();
    let run_alone = || {
        let (mut alone, _) = Run::start(&alone_args);
        assert!(alone.wait().0.success(), "{}", alone.said());
        wall(&summary(&json))
    };
    let before = run_alone();

    let stalled_args = args(&json);
    let stalled_args: Vec<&str> = stalled_args.iter().map(String::as_str).collect();
    let (mut run, addr) = Run::start(&stalled_args);
    let mut viewer = Viewer::connect(&addr.unwrap());
    viewer.subscribe(&TOPICS);
    // The viewer reads nothing more until the run has ended.
    let (status, _) = run.wait();
    assert!(status.success(), "{}", run.said());
    drop(run);
    let s = summary(&json);
    let stalled_wall = wall(&s);
    // The run alone once more, after: the slower of the two is the reference (the other
    // tests share the machine meanwhile).
    let alone_wall = before.max(run_alone());

    // What the viewer still got once it reads: what the sockets' buffers held when it
    // stopped reading (the SDK's queue for it, which dropped its oldest messages while the
    // run went, is gone with the server).
    let mut times = Vec::new();
    while let Some((topic, t, _)) = viewer.next() {
        if topic == "/orbital_state" {
            times.push(t);
        }
    }
    let steps = s["steps"].as_u64().unwrap();
    let dt_ns = 1_000_000;
    let first = times[0];
    let after_subscribing = steps - first / dt_ns;
    let gaps = times.windows(2).filter(|w| w[1] - w[0] > dt_ns).count();
    eprintln!(
        "unpaced 14 s: {alone_wall:.3} s alone, {stalled_wall:.3} s with a stalled viewer; \
         the viewer got {} of {after_subscribing} periods, {gaps} gaps; live {}",
        times.len(),
        s["live"]
    );
    // A generous factor, not a tight bound: the run shares two cores with the server's
    // threads and the test, and one slower run is no evidence of waiting; a loop that waited
    // for the viewer would not end at all (it reads nothing until the end).
    assert!(
        stalled_wall < 2.0 * alone_wall,
        "{stalled_wall} s with a stalled viewer, {alone_wall} s alone"
    );
    // Dropped, not queued: far fewer periods reached the viewer than were sent to it.
    assert!(
        (times.len() as u64) < after_subscribing / 2,
        "{} of {after_subscribing}",
        times.len()
    );
    assert_eq!(
        s["live"]["sent"].as_u64().unwrap() + s["live"]["dropped"].as_u64().unwrap(),
        steps
    );
    for p in [toml, json] {
        let _ = std::fs::remove_file(p);
    }
}

#[test]
fn a_live_run_is_paced_to_real_time() {
    let toml = scenario("paced", 1.0);
    let json = temp_path("paced.json");
    let (mut run, _) = Run::start(&[
        toml.to_str().unwrap(),
        "--live",
        "127.0.0.1:0",
        "--summary",
        json.to_str().unwrap(),
    ]);
    let (status, elapsed) = run.wait();
    assert!(status.success(), "{}", run.said());
    let s = summary(&json);
    // Lower bounds only: a loaded machine is slower, never faster.
    assert!(wall(&s) >= 0.99, "{}", wall(&s));
    assert!(elapsed >= Duration::from_secs(1), "{elapsed:?}");

    // `--pace 4`: a quarter of the simulated time.
    let (mut run, _) = Run::start(&[
        toml.to_str().unwrap(),
        "--live",
        "127.0.0.1:0",
        "--pace",
        "4",
        "--summary",
        json.to_str().unwrap(),
    ]);
    assert!(run.wait().0.success(), "{}", run.said());
    let quarter = wall(&summary(&json));
    assert!(quarter >= 0.24, "{quarter}");

    // `--no-pace --live-linger 1`: the run ends (its summary is written then), the server
    // serves a second more, and a viewer connecting after the run is still shown every
    // channel.
    let _ = std::fs::remove_file(&json);
    let (mut run, addr) = Run::start(&[
        toml.to_str().unwrap(),
        "--live",
        "127.0.0.1:0",
        "--no-pace",
        "--live-linger",
        "1",
        "--summary",
        json.to_str().unwrap(),
    ]);
    while !json.exists() {
        assert!(run.started.elapsed() < TIMEOUT, "the run did not end");
        std::thread::sleep(Duration::from_millis(5));
    }
    let ended = Instant::now();
    let viewer = Viewer::connect(&addr.unwrap());
    assert!(viewer.channels.len() >= TOPICS.len());
    let (status, _) = run.wait();
    assert!(status.success(), "{}", run.said());
    let lingered = ended.elapsed();
    assert!(lingered >= Duration::from_millis(900), "{lingered:?}");
    for p in [toml, json] {
        let _ = std::fs::remove_file(p);
    }
}

#[test]
fn an_address_in_use_is_a_clear_error() {
    let toml = scenario("in_use", 1.0);
    let taken = TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = taken.local_addr().unwrap().to_string();
    let (mut run, _) = Run::spawn(&[toml.to_str().unwrap(), "--live", &addr]);
    let (status, _) = run.wait();
    assert_eq!(status.code(), Some(1));
    let said = run.said();
    assert!(said.contains(&format!("cannot serve on {addr}")), "{said}");
    let (mut run, _) = Run::spawn(&[toml.to_str().unwrap(), "--live", "nowhere"]);
    assert_eq!(run.wait().0.code(), Some(1));
    let said = run.said();
    assert!(said.contains("is not an address"), "{said}");
    let _ = std::fs::remove_file(toml);
}
