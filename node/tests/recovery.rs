//! The reader (`avalanche_node::subscriber::Reader`) delivers every state of a run in order,
//! exactly once, filling what it missed from the node's history: joining mid-run, joining after
//! the run, and across a router that went away and came back.

mod common;
use avalanche_node::subscriber::{Reader, ReaderOptions};
use common::*;

/// Reads the whole run and checks it against the native run: every state, in order, once.
fn read_all(reader: &mut Reader, id: &str, states: &[avalanche_simsol::outputs::Record]) {
    for (seq, r) in states.iter().enumerate() {
        let s = reader.recv().expect("a state").expect("not the end yet");
        assert_eq!(s.seq, seq as u64);
        assert_eq!(s.message, native_message(id, seq as u64, r), "state {seq}");
    }
    assert_eq!(reader.recv().unwrap(), None, "the end, after the last state");
    assert_eq!(reader.final_status().unwrap()["status"], "finished");
}

#[test]
fn a_reader_that_joins_mid_run_gets_every_state_from_the_first() {
    let s = scenario_file("reader_mid_run", &fig4(40.0, 0.01));
    let states = native_states(&s);
    let port = free_port();
    let _router = listening("router", port);
    let client = connected("client", port);
    let early = client.declare_subscriber("test/reader_mid/m/state").wait().unwrap();
    let connect = endpoint(port);
    let mut node = Node::spawn(
        &s,
        &[
            "--mode",
            "client",
            "--connect",
            &connect,
            "--no-multicast",
            "--prefix",
            "test/reader_mid",
            "--id",
            "m",
            "--pace",
            "2",
            "--hold",
        ],
    );
    for _ in 0..200 {
        next(&early);
    }
    // Its bounded queue, left unread, would block the session.
    drop(early);
    let mut reader = Reader::new(&client, "test/reader_mid", "m", ReaderOptions::default()).unwrap();
    read_all(&mut reader, "m", &states);
    assert!(reader.recovered() >= 200, "the first states came from the history: {}", reader.recovered());
    assert_eq!(node.end_hold().code(), Some(0));
}
use zenoh::Wait;

#[test]
fn a_reader_that_starts_after_the_run_gets_it_all_while_the_node_holds_cbor() {
    let s = scenario_file("reader_after", &fig4(10.0, 0.01));
    let states = native_states(&s);
    let port = free_port();
    let _router = listening("router", port);
    let client = connected("client", port);
    let connect = endpoint(port);
    let mut node = Node::spawn(
        &s,
        &[
            "--mode",
            "client",
            "--connect",
            &connect,
            "--no-multicast",
            "--prefix",
            "test/reader_after",
            "--id",
            "a",
            "--encoding",
            "cbor",
            "--hold",
        ],
    );
    node.wait_stderr("holding");
    let mut reader = Reader::new(&client, "test/reader_after", "a", ReaderOptions::default()).unwrap();
    read_all(&mut reader, "a", &states);
    assert_eq!(reader.recovered(), states.len() as u64, "all from the history");
    assert_eq!(node.end_hold().code(), Some(0));
}

#[test]
fn a_reader_that_needs_states_beyond_the_history_fails_naming_them() {
    let s = scenario_file("reader_short", &fig4(10.0, 0.01));
    let port = free_port();
    let _router = listening("router", port);
    let client = connected("client", port);
    let connect = endpoint(port);
    let mut node = Node::spawn(
        &s,
        &[
            "--mode",
            "client",
            "--connect",
            &connect,
            "--no-multicast",
            "--prefix",
            "test/reader_short",
            "--id",
            "h",
            "--history",
            "100",
            "--hold",
        ],
    );
    node.wait_stderr("the history keeps the last 100 of the 1001 states");
    node.wait_stderr("holding");
    let mut reader = Reader::new(&client, "test/reader_short", "h", ReaderOptions::default()).unwrap();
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
    let port = free_port();
    let router = listening("router", port);
    let client = connected("client", port);
    let status = client.declare_subscriber("test/router_lost/r/status").wait().unwrap();
    let mut reader = Reader::new(&client, "test/router_lost", "r", ReaderOptions::default()).unwrap();
    let connect = endpoint(port);
    let mut node = Node::spawn(
        &s,
        &[
            "--mode",
            "client",
            "--connect",
            &connect,
            "--no-multicast",
            "--prefix",
            "test/router_lost",
            "--id",
            "r",
            "--pace",
            "2",
            "--hold",
        ],
    );
    for seq in 0..100 {
        assert_eq!(reader.recv().unwrap().unwrap().seq, seq);
    }
    router.close().wait().unwrap();
    node.wait_stderr("lost the connection to router");
    let _router = listening("router", port);
    node.wait_stderr("connected to router");
    for (seq, r) in states.iter().enumerate().skip(100) {
        let s = reader.recv().expect("a state").expect("not the end yet");
        assert_eq!(s.seq, seq as u64);
        assert_eq!(s.message, native_message("r", seq as u64, r), "state {seq}");
    }
    assert_eq!(reader.recv().unwrap(), None);
    assert!(reader.recovered() > 0, "the gap came from the history");
    let end = reader.final_status().unwrap();
    let end = &end;
    assert_eq!(end["status"], "finished");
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
