//! Two nodes under one id would interleave their states: the second is refused before it
//! publishes anything, and a run that sees another node's token appear stops with `failed`.

use crate::common::*;
use zenoh::Wait;

#[test]
fn a_second_node_with_the_same_id_is_refused_before_it_publishes() {
    let s = scenario_file("ids_second", &fig4(1.0, 0.1));
    let r = Routed::new();
    let mut first = r.node(&s, "test/ids_second", "dup", &["--hold"]);
    first.wait_stderr("holding");
    let sub = r.client.declare_subscriber("test/ids_second/**").wait().unwrap();
    let (status, stderr) = Node::run_to_exit(&s, &client_args(r.port, "test/ids_second", "dup", &["--hold", "0"]));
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
    let r = Routed::new();
    let sub = r.client.declare_subscriber("test/ids_mid/x/**").wait().unwrap();
    let mut node = r.node(&s, "test/ids_mid", "x", &["--pace", "1"]);
    for _ in 0..3 {
        next_state(&sub);
    }
    let _other = r.client.liveliness().declare_token("test/ids_mid/x/alive/0123456789abcdef").wait().unwrap();
    let failed = final_status(&sub, |_| {});
    assert_eq!(status_of(&failed), "failed", "{failed}");
    let reason = failed["reason"].as_str().unwrap();
    assert!(
        reason.contains("another node publishes under test/ids_mid/x") && reason.contains("0123456789abcdef"),
        "{reason}"
    );
    assert_eq!(node.wait().code(), Some(1));
}
