//! A subscriber in the test receives every state of a run, in order, with no loss, each equal to
//! the native run's state for that step, with the events as status messages where they belong.

use crate::common::*;
use zenoh::Wait;

fn stream_whole_run(test: &str, scenario: &std::path::Path, extra: &[&str]) {
    let expected = native(scenario);
    let events = expected.iter().filter(|n| matches!(n, Native::Event(_))).count();
    assert!(events >= 2, "the run should switch modes on the way ({events} events)");
    let t = Direct::new();
    let prefix = format!("test/{test}");
    let sub = t.session.declare_subscriber(format!("{prefix}/**")).wait().unwrap();
    let mut node = t.node(scenario, &prefix, "run", &[&["--wait-subscriber", "--hold"][..], extra].concat());
    assert_whole_run(&sub, "run", &expected);
    assert_eq!(node.end_hold().code(), Some(0));
}

#[test]
fn every_state_arrives_in_order_and_equals_the_native_run_json() {
    // 10 001 states with switches and a deposit on the way.
    let s = scenario_file("stream_json", &fig4(10.0, 0.001));
    stream_whole_run("stream_json", &s, &[]);
}

#[test]
fn every_state_arrives_in_order_and_equals_the_native_run_cbor() {
    // With two probes and a section: their values ride in every state.
    let s = scenario_dir().join("physical_dam.toml");
    stream_whole_run("stream_cbor", &s, &["--encoding", "cbor"]);
    let states = native_states(&s);
    let last = states.last().unwrap().stations;
    assert_eq!(last.used, (2, 1));
    assert!(last.probes[0].arrived && last.sections[0].volume_m3 > 0.0, "{last:?}");
}

#[test]
fn paced_run_delivers_every_state_and_takes_at_least_the_paced_time() {
    // Fig. 4 with L_x = 1 m: T = sqrt(1 m / 9.81 m/s²) = 0.319 s, so t_end = 1 is 0.319 s of
    // physical time; at half real time (pace 0.5) the last state is due 0.638 s after the start.
    let s = scenario_file("stream_paced", &fig4(1.0, 0.05));
    let scenario = avalanche_simsol::scenario::Scenario::from_file(&s).unwrap();
    let due = std::time::Duration::from_secs_f64(scenario.t_end * scenario.params.scales.time() / 0.5);
    let start = std::time::Instant::now();
    stream_whole_run("stream_paced", &s, &["--pace", "0.5"]);
    // A lower bound only: the node cannot publish the last state before it is due.
    assert!(start.elapsed() >= due, "{:?} < {due:?}", start.elapsed());
}

#[test]
fn drop_congestion_publishes_valid_states_in_increasing_order() {
    // Whether anything is dropped depends on the machine; what arrives must be in order and exact.
    let s = scenario_file("stream_drop", &fig4(10.0, 0.001));
    let states = native_states(&s);
    let t = Direct::new();
    let sub = t.session.declare_subscriber("test/stream_drop/**").wait().unwrap();
    let mut node = t.node(&s, "test/stream_drop", "d", &["--wait-subscriber", "--congestion", "drop", "--hold"]);
    let mut last: Option<u64> = None;
    let end = final_status(&sub, |msg| {
        let seq = msg["seq"].as_u64().unwrap();
        assert!(last.is_none_or(|l| seq > l), "seq {seq} after {last:?}");
        assert_state(&msg, "d", seq, &states[seq as usize]);
        last = Some(seq);
    });
    assert_eq!(status_of(&end), "finished", "{end}");
    assert_eq!(node.end_hold().code(), Some(0));
}

#[test]
fn slow_subscriber_with_a_small_queue_still_gets_every_state_intact() {
    // Back-pressure from a 16-message queue and a reader that pauses: the node blocks, loses
    // nothing, garbles nothing.
    let s = scenario_file("stream_slow", &fig4(10.0, 0.0005));
    let states = native_states(&s);
    let t = Direct::new();
    let sub = t
        .session
        .declare_subscriber("test/stream_slow/s/state")
        .with(zenoh::handlers::FifoChannel::new(16))
        .wait()
        .unwrap();
    let mut node = t.node(&s, "test/stream_slow", "s", &["--wait-subscriber", "--hold"]);
    for (seq, r) in states.iter().enumerate() {
        if seq % 500 == 0 {
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        let (_, msg) = next_msg(&sub);
        assert_state(&msg, "s", seq as u64, r);
    }
    assert_eq!(node.end_hold().code(), Some(0));
}
