//! Two nodes under one id would interleave their states: the second is refused before it
//! publishes anything, and a run that sees another node's token appear stops with `failed`.

mod common;
use common::*;
use zenoh::Wait;

#[test]
fn a_second_node_with_the_same_id_is_refused_before_it_publishes() {
    let s = scenario_file("ids_second", &fig4(1.0, 0.1));
    let port = free_port();
    let _router = listening("router", port);
    let client = connected("client", port);
    let connect = endpoint(port);
    let args =
        ["--mode", "client", "--connect", &connect, "--no-multicast", "--prefix", "test/ids_second", "--id", "dup"];
    let mut first = Node::spawn(&s, &[&args[..], &["--hold"]].concat());
    first.wait_stderr("holding");
    let sub = client.declare_subscriber("test/ids_second/**").wait().unwrap();
    let (status, stderr) = Node::run_to_exit(&s, &[&args[..], &["--hold", "0"]].concat());
    assert_eq!(status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("another node publishes under test/ids_second/dup"), "{stderr}");
    assert!(stderr.contains("give this one another --id"), "{stderr}");
    assert!(!stderr.contains("states) on"), "nothing declared:\n{stderr}");
    assert!(sub.try_recv().unwrap().is_none(), "the second node published nothing");
    assert_eq!(first.end_hold().code(), Some(0), "the first node carries on");
}

#[test]
fn another_nodes_token_appearing_mid_run_stops_the_run_with_failed() {
    // 100 time units at real time: far longer than the test.
    let s = scenario_file("ids_mid_run", &fig4(100.0, 0.01));
    let port = free_port();
    let _router = listening("router", port);
    let client = connected("client", port);
    let sub = client.declare_subscriber("test/ids_mid/x/**").wait().unwrap();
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
            "test/ids_mid",
            "--id",
            "x",
            "--pace",
            "1",
        ],
    );
    let mut states = 0;
    while states < 3 {
        let (leaf, _) = next_msg(&sub);
        states += u64::from(leaf == "state");
    }
    let _other = client.liveliness().declare_token("test/ids_mid/x/alive/0123456789abcdef").wait().unwrap();
    let failed = loop {
        let (leaf, msg) = next_msg(&sub);
        if leaf == "status" && status_of(&msg) != "event" {
            break msg;
        }
    };
    assert_eq!(status_of(&failed), "failed", "{failed}");
    let reason = failed["reason"].as_str().unwrap();
    assert!(
        reason.contains("another node publishes under test/ids_mid/x") && reason.contains("0123456789abcdef"),
        "{reason}"
    );
    assert_eq!(node.wait().code(), Some(1));
}
