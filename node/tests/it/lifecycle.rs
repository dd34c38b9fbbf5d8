//! Late joiners catch up by query; signals stop a run with a final status; a killed node's
//! liveliness token disappears.

use crate::common::*;
use zenoh::Wait;
use zenoh::query::Reply;
use zenoh::sample::SampleKind;

fn query_one(session: &zenoh::Session, key: &str) -> serde_json::Value {
    let replies: Vec<Reply> = session.get(key).wait().unwrap().iter().collect();
    assert_eq!(replies.len(), 1, "one reply to {key}");
    decode(replies[0].result().expect("an Ok reply"))
}

/// A session connected to the node's own port, once the node's declarations have reached it (the
/// liveliness token is declared after the queryables).
fn late_joiner(node_port: u16, alive_key: &str) -> zenoh::Session {
    let late = connected("peer", node_port);
    let alive = late.liveliness().declare_subscriber(format!("{alive_key}/*")).history(true).wait().unwrap();
    assert_eq!(next(&alive).kind(), SampleKind::Put);
    late
}

#[test]
fn late_joiner_after_the_run_gets_the_last_state_and_the_scenario_by_query() {
    let s = scenario_file("late_after", &fig4(10.0, 0.01));
    let states = native_states(&s);
    let t = Direct::new();
    let early = t.session.declare_subscriber("test/late_after/**").wait().unwrap();
    let alive = t.session.liveliness().declare_subscriber("test/late_after/*/alive/*").history(true).wait().unwrap();
    let mut node = t.node(&s, "test/late_after", "a", &["--wait-subscriber", "--hold"]);
    let token = next(&alive);
    assert_eq!(token.kind(), SampleKind::Put);
    assert!(token.key_expr().as_str().starts_with("test/late_after/a/alive/"), "{}", token.key_expr());
    let end = final_status(&early, |_| {});
    assert_eq!(status_of(&end), "finished", "{end}");
    // The late joiner: a new session that never subscribed, connected to the node only.
    let late = late_joiner(t.node_port, "test/late_after/a/alive");
    let last = query_one(&late, "test/late_after/a/state");
    assert_state(&last, "a", states.len() as u64 - 1, states.last().unwrap());
    let sc = query_one(&late, "test/late_after/*/scenario");
    assert_eq!(sc["schema_version"], avalanche_node::payload::SCHEMA_VERSION);
    assert_eq!(sc["scenario"], "a");
    assert_eq!(sc["steps"].as_u64(), Some(states.len() as u64));
    assert_eq!(sc["form"], "dimensionless");
    assert_eq!(sc["t_end"].as_f64(), Some(10.0));
    assert_eq!(sc["parameters"]["eps_x"].as_f64(), Some(0.5));
    let names: Vec<&str> = sc["outputs"].as_array().unwrap().iter().map(|o| o["name"].as_str().unwrap()).collect();
    // No probe or section: the table's outputs but their slots.
    let table = avalanche_simsol::outputs::OUTPUTS.iter().filter(|o| o.applies_with((0, 0)));
    assert_eq!(names, table.map(|o| o.name).collect::<Vec<_>>());
    // Still alive while holding; SIGTERM ends it cleanly (the run had finished: exit 0).
    let alive_now: Vec<Reply> = late.liveliness().get("test/late_after/**").wait().unwrap().iter().collect();
    assert_eq!(alive_now.len(), 1);
    node.signal("TERM");
    assert_eq!(node.wait().code(), Some(0));
    let gone = next(&alive);
    assert_eq!((gone.kind(), gone.key_expr()), (SampleKind::Delete, token.key_expr()));
}

#[test]
fn late_joiner_during_the_run_gets_a_recent_state_then_sigterm_publishes_stopped() {
    // 100 time units at real time (T = 0.319 s): 32 s, far longer than the test needs.
    let s = scenario_file("late_during", &fig4(100.0, 0.01));
    let states = native_states(&s);
    let t = Direct::new();
    let early = t.session.declare_subscriber("test/late_during/**").wait().unwrap();
    let mut node = t.node(&s, "test/late_during", "d", &["--wait-subscriber", "--pace", "1"]);
    let mut seen = Vec::new();
    while seen.len() < 5 {
        seen.push(next_state(&early)["seq"].as_u64().unwrap());
    }
    let late = late_joiner(t.node_port, "test/late_during/d/alive");
    let got = query_one(&late, "test/late_during/d/state");
    let seq = got["seq"].as_u64().unwrap();
    assert!(seq >= 4, "the latest state, not an old one: {seq}");
    assert_state(&got, "d", seq, &states[seq as usize]);
    node.signal("TERM");
    assert_eq!(node.wait().code(), Some(130));
    // Everything up to the stop arrived in order, then the final status.
    let stopped = final_status(&early, |msg| {
        let s = msg["seq"].as_u64().unwrap();
        assert_eq!(s, seen.len() as u64, "no gap");
        assert_state(&msg, "d", s, &states[s as usize]);
        seen.push(s);
    });
    assert_eq!(status_of(&stopped), "stopped", "{stopped}");
    assert_eq!(stopped["reason"], "signal");
    assert_eq!(stopped["steps"].as_u64(), Some(seen.len() as u64));
    assert!(seen.len() < states.len());
}

#[test]
fn query_before_any_state_is_answered_with_an_error() {
    let s = scenario_file("early_query", &fig4(1.0, 0.1));
    let t = Direct::new();
    let alive = t.session.liveliness().declare_subscriber("test/early_query/*/alive/*").history(true).wait().unwrap();
    // No subscriber of the state: the node waits before publishing anything.
    let mut node = t.node(&s, "test/early_query", "q", &["--wait-subscriber"]);
    assert_eq!(next(&alive).kind(), SampleKind::Put);
    let replies: Vec<Reply> = t.session.get("test/early_query/q/state").wait().unwrap().iter().collect();
    assert_eq!(replies.len(), 1);
    let err = replies[0].result().expect_err("an error reply");
    assert_eq!(err.payload().try_to_string().unwrap(), "no state published yet");
    let replies: Vec<Reply> = t.session.get("test/early_query/q/status").wait().unwrap().iter().collect();
    assert_eq!(replies.len(), 1);
    let err = replies[0].result().expect_err("an error reply");
    assert_eq!(err.payload().try_to_string().unwrap(), "the run has not started yet");
    node.signal("INT");
    assert_eq!(node.wait().code(), Some(130));
}

#[test]
fn killed_node_liveliness_token_disappears() {
    let s = scenario_file("killed", &fig4(100.0, 0.01));
    let t = Direct::new();
    let sub = t.session.declare_subscriber("test/killed/k/state").wait().unwrap();
    let alive = t.session.liveliness().declare_subscriber("test/killed/*/alive/*").history(true).wait().unwrap();
    let mut node = t.node(&s, "test/killed", "k", &["--wait-subscriber", "--pace", "1"]);
    let up = next(&alive);
    assert_eq!(up.kind(), SampleKind::Put);
    assert!(up.key_expr().as_str().starts_with("test/killed/k/alive/"), "{}", up.key_expr());
    next(&sub); // mid-run
    node.child.kill().unwrap(); // SIGKILL: no chance to clean up
    node.wait();
    let gone = next(&alive);
    assert_eq!((gone.kind(), gone.key_expr()), (SampleKind::Delete, up.key_expr()));
}

#[test]
fn simulation_failure_mid_run_publishes_failed_with_the_reason_and_exits_1() {
    // RK4 with a fixed step far beyond its stability limit on a strongly dragged pile.
    let toml = fig4(10.0, 0.1).replace("xi = 10.0", "xi = 0.001") + "method = \"rk4\"\nrk4_step = 0.5\n";
    let s = scenario_file("sim_fails", &toml);
    let t = Direct::new();
    let sub = t.session.declare_subscriber("test/sim_fails/**").wait().unwrap();
    let mut node = t.node(&s, "test/sim_fails", "f", &["--wait-subscriber", "--hold"]);
    let mut states = 0;
    let failed = final_status(&sub, |msg| {
        assert_eq!(msg["seq"].as_u64(), Some(states));
        states += 1;
    });
    assert_eq!(status_of(&failed), "failed", "{failed}");
    assert_eq!(failed["steps"].as_u64(), Some(states));
    let reason = failed["reason"].as_str().unwrap();
    assert!(reason.starts_with("simulation failed:") && reason.contains("rk4"), "{reason}");
    assert_eq!(node.end_hold().code(), Some(1), "a failed run holds its history, then exits with 1");
    node.wait_stderr("rk4");
}

#[test]
fn sigterm_during_a_long_solver_step_stops_the_run_within_the_step() {
    // RK4 with its smallest step, 1e-6: the interval to the second output (t = 10) would take 10⁷
    // steps, beyond the run's budget of 10⁶; were the signal looked at only between output steps,
    // the run would end when that budget ran out, as failed (exit 1).
    let s = scenario_file("cancel", &(fig4(10.0, 10.0) + "method = \"rk4\"\nrk4_step = 1e-6\n"));
    let t = Direct::new();
    let sub = t.session.declare_subscriber("test/cancel/**").wait().unwrap();
    let mut node = t.node(&s, "test/cancel", "c", &["--wait-subscriber"]);
    assert_eq!(next_state(&sub)["seq"], 0);
    node.signal("TERM");
    let stopped = final_status(&sub, |msg| panic!("no state after the first before the stop: {msg}"));
    assert_eq!((status_of(&stopped), stopped["steps"].as_u64()), ("stopped", Some(1)), "{stopped}");
    assert_eq!(node.wait().code(), Some(130));
}

#[test]
fn a_subscriber_leaving_after_the_run_is_reported_as_such_not_as_a_loss() {
    let s = scenario_file("leave_after", &fig4(1.0, 0.01));
    let t = Direct::new();
    let sub = t.session.declare_subscriber("test/leave_after/**").wait().unwrap();
    let mut node = t.node(&s, "test/leave_after", "l", &["--wait-subscriber", "--hold"]);
    assert_eq!(status_of(&final_status(&sub, |_| {})), "finished");
    node.wait_stderr("holding");
    // The subscriber has read the run and leaves.
    drop(sub);
    t.session.close().wait().unwrap();
    let line = node.wait_stderr("closed after the run");
    assert!(line.contains("(101 states published)") && !line.contains("may miss"), "{line}");
    node.signal("TERM");
    assert_eq!(node.wait().code(), Some(0), "a loss after the run is no loss of the run");
}
