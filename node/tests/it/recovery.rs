//! The reader (`avalanche_node::subscriber::Reader`) delivers every state of a run in order,
//! exactly once, filling what it missed from the node's history: joining mid-run, joining after
//! the run, and across a router that went away and came back.

use crate::common::*;
use avalanche_node::subscriber::{Reader, ReaderOptions};
use avalanche_simsol::outputs::Record;
use serde_json::Value;
use zenoh::Wait;

/// Reads the states `from..` to the end and checks them against the native run: every state, in
/// order, once; then the end of the run, whose final status is `finished`. Returns that status.
fn read_to_end(reader: &mut Reader, id: &str, states: &[Record], from: usize) -> Value {
    read_states(reader, id, states, from..states.len());
    assert_eq!(reader.recv().unwrap(), None, "the end, after the last state");
    let end = reader.final_status().unwrap();
    assert_eq!(end["status"], "finished", "{end}");
    end
}

/// Reads the states `seqs` and checks each against the native run's.
fn read_states(reader: &mut Reader, id: &str, states: &[Record], seqs: std::ops::Range<usize>) {
    for seq in seqs {
        let s = reader.recv().expect("a state").expect("not the end yet");
        assert_eq!(s.seq, seq as u64);
        assert_eq!(s.message, native_message(id, seq as u64, &states[seq]), "state {seq}");
    }
}

#[test]
fn a_reader_that_joins_mid_run_gets_every_state_from_the_first() {
    let s = scenario_file("reader_mid_run", &fig4(40.0, 0.01));
    let states = native_states(&s);
    let r = Routed::new();
    let early = r.client.declare_subscriber("test/reader_mid/m/state").wait().unwrap();
    let mut node = r.node(&s, "test/reader_mid", "m", &["--pace", "2", "--hold"]);
    for _ in 0..200 {
        next(&early);
    }
    // Its bounded queue, left unread, would block the session.
    drop(early);
    let mut reader = Reader::new(&r.client, "test/reader_mid", "m", ReaderOptions::default()).unwrap();
    read_to_end(&mut reader, "m", &states, 0);
    assert!(reader.recovered() >= 200, "the first states came from the history: {}", reader.recovered());
    assert_eq!(node.end_hold().code(), Some(0));
}

#[test]
fn a_reader_that_starts_after_the_run_gets_it_all_while_the_node_holds_cbor() {
    let s = scenario_file("reader_after", &fig4(10.0, 0.01));
    let states = native_states(&s);
    let r = Routed::new();
    let mut node = r.node(&s, "test/reader_after", "a", &["--encoding", "cbor", "--hold"]);
    node.wait_stderr("holding");
    let mut reader = Reader::new(&r.client, "test/reader_after", "a", ReaderOptions::default()).unwrap();
    read_to_end(&mut reader, "a", &states, 0);
    assert_eq!(reader.recovered(), states.len() as u64, "all from the history");
    assert_eq!(node.end_hold().code(), Some(0));
}

#[test]
fn a_reader_that_needs_states_beyond_the_history_fails_naming_them() {
    let s = scenario_file("reader_short", &fig4(10.0, 0.01));
    let r = Routed::new();
    let mut node = r.node(&s, "test/reader_short", "h", &["--history", "100", "--hold"]);
    node.wait_stderr("the history keeps the last 100 of the 1001 states");
    node.wait_stderr("holding");
    let mut reader = Reader::new(&r.client, "test/reader_short", "h", ReaderOptions::default()).unwrap();
    let e = reader.recv().unwrap_err();
    assert!(e.starts_with("state 0 of test/reader_short/h cannot be had"), "{e}");
    assert!(e.contains("seq 0..901 are no longer held") && e.contains("--history"), "{e}");
    assert_eq!(node.end_hold().code(), Some(0));
}

#[test]
fn a_router_lost_mid_run_is_reported_and_the_reader_still_gets_every_state() {
    // 2001 states over 40 × 0.319 s / 2 ≈ 6.4 s.
    let s = scenario_file("router_lost", &fig4(40.0, 0.02));
    let states = native_states(&s);
    let r = Routed::new();
    let status = r.client.declare_subscriber("test/router_lost/r/status").wait().unwrap();
    let mut reader = Reader::new(&r.client, "test/router_lost", "r", ReaderOptions::default()).unwrap();
    let mut node = r.node(&s, "test/router_lost", "r", &["--pace", "2", "--hold"]);
    read_states(&mut reader, "r", &states, 0..100);
    r.router.close().wait().unwrap();
    node.wait_stderr("lost the connection to router");
    let _router = listening("router", r.port);
    node.wait_stderr("connected to router");
    let end = read_to_end(&mut reader, "r", &states, 100);
    assert!(reader.recovered() > 0, "the gap came from the history");
    let losses = end["link_losses"].as_array().unwrap();
    assert_eq!(losses.len(), 1, "{end}");
    assert_eq!(losses[0]["whatami"], "router");
    assert!(losses[0]["published"].as_u64().unwrap() >= 100, "{end}");
    node.wait_stderr("but 1 connection(s) closed during the run");
    node.wait_stderr("holding");
    assert_eq!(node.end_hold().code(), Some(3), "exit status 3: finished with a lost connection");
    let mut reconnected = None;
    while let Ok(Some(sample)) = status.try_recv() {
        let m = decode(&sample);
        if m["status"] == "reconnected" {
            reconnected = Some(m);
        }
    }
    let reconnected = reconnected.expect("a reconnected status reached the subscriber");
    assert_eq!(reconnected["lost"][0]["whatami"], "router", "{reconnected}");
}
