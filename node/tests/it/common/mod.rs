//! Helpers of the node's integration tests: loopback sessions on free ports with multicast
//! scouting off (a test session the node connects to, or an in-process router), the node binary as
//! a child process, reading a run as a subscriber, the native run to compare with.
#![allow(dead_code)] // each test binary uses a subset

use avalanche_simsol::outputs::{Kind, OUTPUTS, Record};
use avalanche_simsol::runner;
use avalanche_simsol::scenario::Scenario;
use avalanche_simsol::simulation::{Event, Mode};
use serde_json::Value;
use std::ffi::OsStr;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::mpsc;
use std::time::Duration;
use zenoh::handlers::FifoChannelHandler;
use zenoh::pubsub::Subscriber;
use zenoh::sample::{Sample, SampleKind};
use zenoh::{Config, Session, Wait};

/// Upper bound on any single wait, so that a broken node fails a test instead of hanging it.
pub const HANG_GUARD: Duration = Duration::from_secs(120);

/// A TCP port on 127.0.0.1 that was free a moment ago (bound to port 0 and released).
pub fn free_port() -> u16 {
    let l = std::net::TcpListener::bind("127.0.0.1:0").expect("bind 127.0.0.1:0");
    l.local_addr().unwrap().port()
}

pub fn endpoint(port: u16) -> String {
    format!("tcp/127.0.0.1:{port}")
}

fn base_config(mode: &str) -> Config {
    let mut c = Config::default();
    c.insert_json5("mode", &format!("\"{mode}\"")).unwrap();
    c.insert_json5("scouting/multicast/enabled", "false").unwrap();
    c
}

/// A session of `mode` listening on 127.0.0.1:`port`.
pub fn listening(mode: &str, port: u16) -> Session {
    let mut c = base_config(mode);
    c.insert_json5("listen/endpoints", &format!("[\"{}\"]", endpoint(port))).unwrap();
    zenoh::open(c).wait().expect("open a listening session")
}

/// A session of `mode` connected to 127.0.0.1:`port` (listening nowhere).
pub fn connected(mode: &str, port: u16) -> Session {
    let mut c = base_config(mode);
    c.insert_json5("connect/endpoints", &format!("[\"{}\"]", endpoint(port))).unwrap();
    c.insert_json5("listen/endpoints", "[]").unwrap();
    zenoh::open(c).wait().expect("open a connected session")
}

/// A test session (a peer) listening on a port of its own, and the node to start as a peer
/// connected to it and listening on another port, where a late joiner can reach the node alone.
pub struct Direct {
    pub session: Session,
    pub port: u16,
    pub node_port: u16,
}

impl Direct {
    pub fn new() -> Direct {
        let port = free_port();
        Direct { session: listening("peer", port), port, node_port: free_port() }
    }

    /// The node as that peer, publishing under `<prefix>/<id>`, with the `extra` flags.
    pub fn node(&self, scenario: &Path, prefix: &str, id: &str, extra: &[&str]) -> Node {
        let (connect, listen) = (endpoint(self.port), endpoint(self.node_port));
        let link = ["--mode", "peer", "--connect", &connect, "--listen", &listen, "--no-multicast"];
        Node::spawn(scenario, &publishing(&link, prefix, id, extra))
    }
}

/// An in-process router (a session of mode "router") on a port of its own and a client session of
/// it; the node is to start as another client.
pub struct Routed {
    pub client: Session,
    pub router: Session,
    pub port: u16,
}

impl Routed {
    pub fn new() -> Routed {
        Routed::on(free_port())
    }

    pub fn on(port: u16) -> Routed {
        let router = listening("router", port);
        Routed { client: connected("client", port), router, port }
    }

    /// The node as a client of this router, publishing under `<prefix>/<id>`, with the `extra` flags.
    pub fn node(&self, scenario: &Path, prefix: &str, id: &str, extra: &[&str]) -> Node {
        Node::spawn(scenario, &client_args(self.port, prefix, id, extra))
    }
}

/// The flags of a node that is a client of the router on `port`, publishing under `<prefix>/<id>`,
/// then the `extra` flags.
pub fn client_args(port: u16, prefix: &str, id: &str, extra: &[&str]) -> Vec<String> {
    publishing(&["--mode", "client", "--connect", &endpoint(port), "--no-multicast"], prefix, id, extra)
}

fn publishing(link: &[&str], prefix: &str, id: &str, extra: &[&str]) -> Vec<String> {
    link.iter().chain(&["--prefix", prefix, "--id", id]).chain(extra).map(|a| a.to_string()).collect()
}

pub fn scenario_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join("examples")
}

/// Writes `text` to the file `name` in the target's temporary directory; returns its path.
fn test_file(name: &str, text: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("node-scenarios");
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// A scenario file written for one test.
pub fn scenario_file(test: &str, toml: &str) -> PathBuf {
    test_file(&format!("{test}.toml"), toml)
}

/// A Zenoh config file written for one test; returns its path.
pub fn config_file(test: &str, json5: &str) -> String {
    test_file(&format!("{test}.json5"), json5).to_str().unwrap().to_string()
}

/// Fig. 4's parameters (dimensionless) with the given end time and output step.
pub fn fig4(t_end: f64, output_dt: f64) -> String {
    format!(
        "[dimensionless]\neps_x = 0.5\neps_xy = 1.0\nxi = 10.0\nzeta_deg = 40.0\nphi_deg = 35.0\ndelta_front_deg = 35.0\ndelta_rear_deg = 25.0\nu0 = 0.0\n[run]\nt_end = {t_end}\noutput_dt = {output_dt}\n"
    )
}

/// What the native run produces, in the order the node publishes it.
#[derive(Debug, Clone)]
pub enum Native {
    Event(Event),
    State(Box<Record>),
}

pub fn native(path: &Path) -> Vec<Native> {
    let s = Scenario::from_file(path).unwrap();
    let out = std::cell::RefCell::new(Vec::new());
    // The node's own loop: its states carry the scenario's probes and sections.
    runner::run_within(
        &s,
        runner::Follow::Stations,
        &avalanche_simsol::simulation::Budget::default(),
        |r: &Record| -> Result<(), ()> {
            out.borrow_mut().push(Native::State(Box::new(*r)));
            Ok(())
        },
        |e: &Event| out.borrow_mut().push(Native::Event(*e)),
    )
    .unwrap();
    out.into_inner()
}

pub fn native_states(path: &Path) -> Vec<Record> {
    native(path).into_iter().filter_map(|n| if let Native::State(r) = n { Some(*r) } else { None }).collect()
}

/// The node binary as a child process; killed when dropped. Its stderr lines go to a channel.
pub struct Node {
    pub child: Child,
    pub stderr: mpsc::Receiver<String>,
}

/// The node binary as a command, its stdin closed.
pub fn node_command() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_avalanche-node"));
    c.stdin(Stdio::null());
    c
}

/// Waits for `child` to exit (bounded by the hang guard).
pub fn wait_exit(child: &mut Child) -> ExitStatus {
    let deadline = std::time::Instant::now() + HANG_GUARD;
    loop {
        if let Some(s) = child.try_wait().unwrap() {
            return s;
        }
        assert!(std::time::Instant::now() < deadline, "the node did not exit");
        std::thread::sleep(Duration::from_millis(10));
    }
}

impl Node {
    pub fn spawn(scenario: &Path, args: &[impl AsRef<OsStr>]) -> Node {
        let mut child = node_command()
            .arg(scenario)
            .args(args)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("spawn avalanche-node");
        let (tx, rx) = mpsc::channel();
        let err = child.stderr.take().unwrap();
        std::thread::spawn(move || {
            for line in BufReader::new(err).lines().map_while(Result::ok) {
                eprintln!("[node] {line}");
                if tx.send(line).is_err() {
                    break;
                }
            }
        });
        Node { child, stderr: rx }
    }

    /// Waits for the exit (bounded by the hang guard).
    pub fn wait(&mut self) -> ExitStatus {
        wait_exit(&mut self.child)
    }

    /// Waits for a stderr line containing `needle`; returns it.
    pub fn wait_stderr(&self, needle: &str) -> String {
        loop {
            match self.stderr.recv_timeout(HANG_GUARD) {
                Ok(l) if l.contains(needle) => return l,
                Ok(_) => {}
                Err(e) => panic!("no stderr line with `{needle}`: {e}"),
            }
        }
    }

    /// Ends a node that holds after its run (SIGTERM) once the test has what it needs from it:
    /// a node that exits at once can lose the tail of its queue to a subscriber still reading a
    /// backlog. Returns the exit status.
    pub fn end_hold(&mut self) -> ExitStatus {
        self.signal("TERM");
        self.wait()
    }

    /// Sends a signal by name (INT, TERM).
    pub fn signal(&self, sig: &str) {
        let ok =
            Command::new("kill").arg(format!("-{sig}")).arg(self.child.id().to_string()).status().unwrap().success();
        assert!(ok, "kill -{sig} failed");
    }

    /// Runs the node to completion with nothing listening; returns its exit status and stderr.
    pub fn run_to_exit(scenario: &Path, args: &[impl AsRef<OsStr>]) -> (ExitStatus, String) {
        let mut n = Node::spawn(scenario, args);
        let status = n.wait();
        let mut text = String::new();
        while let Ok(l) = n.stderr.recv_timeout(Duration::from_secs(5)) {
            text.push_str(&l);
            text.push('\n');
        }
        (status, text)
    }
}

impl Drop for Node {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Decodes a payload by its encoding (application/json or application/cbor).
pub fn decode(sample: &Sample) -> Value {
    let bytes = sample.payload().to_bytes();
    match sample.encoding().to_string().as_str() {
        "application/json" => serde_json::from_slice(&bytes).expect("valid JSON"),
        "application/cbor" => ciborium::from_reader(&bytes[..]).expect("valid CBOR"),
        other => panic!("unexpected encoding {other}"),
    }
}

/// Next sample of `sub` (bounded by the hang guard).
pub fn next(sub: &Subscriber<FifoChannelHandler<Sample>>) -> Sample {
    sub.recv_timeout(HANG_GUARD).expect("subscriber channel").expect("a sample before the hang guard")
}

/// Next decoded message of `sub`, with the last chunk of its key (`state`, `status`).
pub fn next_msg(sub: &Subscriber<FifoChannelHandler<Sample>>) -> (String, Value) {
    let s = next(sub);
    assert_eq!(s.kind(), SampleKind::Put);
    let leaf = s.key_expr().as_str().rsplit('/').next().unwrap().to_string();
    (leaf, decode(&s))
}

/// Asserts that a state message is sample `seq` of scenario `id` and equals the native record,
/// output by output, exactly.
pub fn assert_state(msg: &Value, id: &str, seq: u64, r: &Record) {
    let m = msg.as_object().expect("a state message is an object");
    let outputs = || OUTPUTS.iter().filter(|o| o.applies(r));
    assert_eq!(m.len(), 3 + outputs().count(), "envelope + one entry per output in use: {msg}");
    assert_eq!(m["schema_version"], avalanche_node::payload::SCHEMA_VERSION);
    assert_eq!(m["scenario"], id);
    assert_eq!(m["seq"].as_u64(), Some(seq), "sequence number");
    for o in outputs() {
        let want = o.value(r).number();
        let got = &m[o.name];
        match o.kind {
            Kind::Real => assert_eq!(got.as_f64(), Some(want), "seq {seq}: {}", o.name),
            Kind::Integer => assert_eq!(got.as_i64(), Some(want as i64), "seq {seq}: {}", o.name),
            Kind::Boolean => assert_eq!(got.as_bool(), Some(want != 0.0), "seq {seq}: {}", o.name),
            Kind::Mode => assert_eq!(got.as_str(), Some(Mode::ALL[want as usize - 1].name()), "seq {seq}: {}", o.name),
        }
    }
}

/// The status message's `status` field.
pub fn status_of(msg: &Value) -> &str {
    msg["status"].as_str().expect("status field")
}

/// The next message of a run on `sub` (subscribed to `<prefix>/<id>/**`) past the `started` and
/// `event` statuses: a state (`Ok`) or a final status, `finished`, `stopped` or `failed` (`Err`).
/// Any other status fails the test.
fn next_past_progress(sub: &Subscriber<FifoChannelHandler<Sample>>) -> Result<Value, Value> {
    loop {
        let (leaf, msg) = next_msg(sub);
        if leaf == "state" {
            return Ok(msg);
        }
        match status_of(&msg) {
            "started" | "event" => {}
            "finished" | "stopped" | "failed" => return Err(msg),
            _ => panic!("unexpected status: {msg}"),
        }
    }
}

/// The next state on `sub` (subscribed to `<prefix>/<id>/**`), past the `started` and `event`
/// statuses; a final status fails the test.
pub fn next_state(sub: &Subscriber<FifoChannelHandler<Sample>>) -> Value {
    next_past_progress(sub).unwrap_or_else(|end| panic!("a state, not the end: {end}"))
}

/// Reads `sub` (subscribed to `<prefix>/<id>/**`) up to the run's final status, handing each state
/// on the way to `on_state`; returns the final status.
pub fn final_status(sub: &Subscriber<FifoChannelHandler<Sample>>, mut on_state: impl FnMut(Value)) -> Value {
    loop {
        match next_past_progress(sub) {
            Ok(state) => on_state(state),
            Err(end) => return end,
        }
    }
}

/// `[workspace.package] version` of the root Cargo.toml: the one version of every face.
pub fn workspace_version() -> String {
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../Cargo.toml")).unwrap();
    let manifest: toml::Table = text.parse().unwrap();
    manifest["workspace"]["package"]["version"].as_str().expect("[workspace.package] version").to_string()
}

/// Receives a whole run on `sub` (subscribed to `<prefix>/<id>/**`) and checks it against the
/// native run: `started`, then every event and state in the native order, then `finished`.
pub fn assert_whole_run(sub: &Subscriber<FifoChannelHandler<Sample>>, id: &str, expected: &[Native]) {
    let steps = expected.iter().filter(|n| matches!(n, Native::State(_))).count() as u64;
    let (leaf, first) = next_msg(sub);
    assert_eq!((leaf.as_str(), status_of(&first)), ("status", "started"), "{first}");
    assert_eq!(first["steps"].as_u64(), Some(steps));
    assert_eq!(first["version"], workspace_version(), "started reports the workspace version");
    let mut seq = 0;
    for n in expected {
        let (leaf, msg) = next_msg(sub);
        match n {
            Native::State(r) => {
                assert_eq!(leaf, "state", "expected state {seq}, got {msg}");
                assert_state(&msg, id, seq, r);
                seq += 1;
            }
            Native::Event(e) => {
                assert_eq!((leaf.as_str(), status_of(&msg)), ("status", "event"), "expected event {e}, got {msg}");
                assert_eq!(msg["t"].as_f64(), Some(e.t), "{msg}");
                assert_eq!(msg["text"].as_str(), Some(e.to_string().as_str()));
            }
        }
    }
    let (leaf, last) = next_msg(sub);
    assert_eq!((leaf.as_str(), status_of(&last)), ("status", "finished"), "{last}");
    assert_eq!(last["steps"].as_u64(), Some(steps));
    assert_eq!(last["link_losses"], serde_json::json!([]), "no connection lost: {last}");
}

/// The native run's state `seq` as the node publishes it (the reader's and the queries' view).
pub fn native_message(id: &str, seq: u64, r: &Record) -> Value {
    let bytes = avalanche_node::payload::Format::Json
        .encode(&avalanche_node::payload::StateMessage { scenario: id, seq, record: r })
        .unwrap();
    serde_json::from_slice(&bytes).unwrap()
}
