//! The history queryable (`<prefix>/<id>/history/*?seq=A..B`) and the status queryable, as a
//! subscriber without the reader uses them.

use crate::common::*;
use zenoh::Wait;
use zenoh::query::{ConsolidationMode, Reply};

/// A node that ran `scenario` through a router, publishing under `test/<test>/x`, and now holds;
/// the router and its client session.
fn held(test: &str, scenario: &std::path::Path, extra: &[&str]) -> (Routed, Node) {
    let r = Routed::new();
    let node = r.node(scenario, &format!("test/{test}"), "x", &[&["--hold"][..], extra].concat());
    node.wait_stderr("holding");
    (r, node)
}

/// The replies in the order they arrive (consolidation none).
fn get(session: &zenoh::Session, selector: &str) -> Vec<Reply> {
    session.get(selector).consolidation(ConsolidationMode::None).wait().unwrap().iter().collect()
}

fn error_text(r: &Reply) -> String {
    r.result().expect_err("an error reply").payload().try_to_string().unwrap().into_owned()
}

#[test]
fn a_range_comes_back_one_reply_per_state_in_order_with_the_published_payloads() {
    let s = scenario_file("history_range", &fig4(10.0, 0.01));
    let states = native_states(&s);
    let (r, mut node) = held("history_range", &s, &[]);
    let replies = get(&r.client, "test/history_range/x/history/*?seq=10..20");
    assert_eq!(replies.len(), 10);
    for (k, reply) in replies.iter().enumerate() {
        let sample = reply.result().expect("a state");
        let seq = 10 + k as u64;
        assert_eq!(sample.key_expr().as_str(), format!("test/history_range/x/history/{seq}"));
        assert_eq!(sample.encoding().to_string(), "application/json");
        assert_eq!(decode(sample), native_message("x", seq, &states[seq as usize]));
    }
    // Zenoh's default consolidation keeps one reply per key: with one key per state it keeps them
    // all, handed over at the end in no particular order.
    let consolidated: Vec<Reply> =
        r.client.get("test/history_range/x/history/*?seq=10..20").wait().unwrap().iter().collect();
    let mut seqs: Vec<u64> =
        consolidated.iter().map(|r| decode(r.result().unwrap())["seq"].as_u64().unwrap()).collect();
    seqs.sort();
    assert_eq!(seqs, (10..20).collect::<Vec<u64>>());
    let one = get(&r.client, "test/history_range/x/history/5");
    assert_eq!(one.len(), 1);
    assert_eq!(decode(one[0].result().unwrap()), native_message("x", 5, &states[5]));
    let tail = get(&r.client, "test/history_range/x/history/*?seq=990..");
    assert_eq!(tail.len(), 11, "from 990 to the last, 1000");
    let beyond = get(&r.client, "test/history_range/x/history/*?seq=995..2000");
    assert_eq!(beyond.len(), 6, "states not published are absent, with no error");
    assert!(beyond.iter().all(|r| r.result().is_ok()));
    assert_eq!(node.end_hold().code(), Some(0));
}

#[test]
fn a_malformed_request_gets_an_error_reply_that_says_how_to_ask() {
    let s = scenario_file("history_bad", &fig4(1.0, 0.1));
    let (r, mut node) = held("history_bad", &s, &[]);
    for selector in [
        "test/history_bad/x/history/*?seq=abc",
        "test/history_bad/x/history/*?seq=9..3",
        "test/history_bad/x/history/*",
    ] {
        let replies = get(&r.client, selector);
        assert_eq!(replies.len(), 1, "{selector}");
        let e = error_text(&replies[0]);
        assert!(e.starts_with("history: ") && e.contains("seq=A..B"), "{selector}: {e}");
    }
    assert_eq!(node.end_hold().code(), Some(0));
}

#[test]
fn states_beyond_the_history_get_an_error_reply_that_names_them() {
    let s = scenario_file("history_short", &fig4(10.0, 0.01));
    let states = native_states(&s);
    let (r, mut node) = held("history_short", &s, &["--history", "100"]);
    let replies = get(&r.client, "test/history_short/x/history/*?seq=895..905");
    assert_eq!(replies.len(), 1 + 4, "one error for 895..901, then 901..905");
    let e = error_text(&replies[0]);
    assert!(
        e.contains("seq 895..901 are no longer held") && e.contains("last 100 states") && e.contains("--history"),
        "{e}"
    );
    for (k, r) in replies[1..].iter().enumerate() {
        let seq = 901 + k as u64;
        assert_eq!(decode(r.result().unwrap()), native_message("x", seq, &states[seq as usize]));
    }
    assert_eq!(node.end_hold().code(), Some(0));
}

#[test]
fn the_status_queryable_answers_with_the_final_status_after_the_run() {
    let s = scenario_file("history_status", &fig4(1.0, 0.1));
    let (r, mut node) = held("history_status", &s, &[]);
    let replies = get(&r.client, "test/history_status/x/status");
    assert_eq!(replies.len(), 1);
    let m = decode(replies[0].result().unwrap());
    assert_eq!((status_of(&m), m["steps"].as_u64()), ("finished", Some(11)), "{m}");
    assert_eq!(node.end_hold().code(), Some(0));
}

/// Queries are answered in turn, a chunk of each at a time: a short one sent after long ones is
/// complete before any of them (answered one after the other, it came last).
#[test]
fn a_short_query_is_not_held_up_by_long_ones_sent_before_it() {
    let s = scenario_file("history_turns", &fig4(30.0, 0.01));
    let (r, mut node) = held("history_turns", &s, &[]);
    let done = std::sync::Arc::new(std::sync::Mutex::new(Vec::<&str>::new()));
    // Records its query's name when Zenoh drops the callback: after the query's last reply.
    struct Finished(&'static str, std::sync::Arc<std::sync::Mutex<Vec<&'static str>>>);
    impl Drop for Finished {
        fn drop(&mut self) {
            self.1.lock().unwrap().push(self.0);
        }
    }
    let counts = std::sync::Arc::new(std::sync::Mutex::new(std::collections::BTreeMap::<&str, u64>::new()));
    let ask = |name: &'static str, selector: &str| {
        let (finished, counts) = (Finished(name, done.clone()), counts.clone());
        r.client
            .get(selector)
            .consolidation(ConsolidationMode::None)
            .timeout(HANG_GUARD)
            .callback(move |reply: Reply| {
                let _ = &finished;
                assert!(reply.result().is_ok());
                *counts.lock().unwrap().entry(finished.0).or_default() += 1;
            })
            .wait()
            .unwrap();
    };
    for name in ["long0", "long1", "long2", "long3"] {
        ask(name, "test/history_turns/x/history/*?seq=0..");
    }
    ask("short", "test/history_turns/x/history/*?seq=2000..2010");
    let deadline = std::time::Instant::now() + HANG_GUARD;
    while done.lock().unwrap().len() < 5 {
        assert!(std::time::Instant::now() < deadline, "queries not answered: {:?}", done.lock().unwrap());
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    assert_eq!(done.lock().unwrap()[0], "short", "order of completion: {:?}", done.lock().unwrap());
    let counts = counts.lock().unwrap();
    assert_eq!(counts["short"], 10);
    assert!(["long0", "long1", "long2", "long3"].iter().all(|n| counts[n] == 3001), "{counts:?}");
    assert_eq!(node.end_hold().code(), Some(0));
}
