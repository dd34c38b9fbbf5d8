//! A bad scenario, a bad config or bad flags: a clear message and a non-zero exit before the
//! session is opened. An unreachable router: reported, retried with back-off, given up on.

mod common;
use common::*;

fn fails_with(scenario: &std::path::Path, args: &[&str], needle: &str) {
    let (status, stderr) = Node::run_to_exit(scenario, args);
    assert_eq!(status.code(), Some(1), "exit status; stderr:\n{stderr}");
    assert!(stderr.contains(needle), "stderr lacks `{needle}`:\n{stderr}");
    assert!(!stderr.contains("states) on"), "no session may be opened:\n{stderr}");
}

fn good() -> std::path::PathBuf {
    scenario_dir().join("physical_100m.toml")
}

#[test]
fn missing_scenario_file() {
    fails_with(std::path::Path::new("/nonexistent/scenario.toml"), &[], "cannot read /nonexistent/scenario.toml");
}

#[test]
fn scenario_that_is_not_toml() {
    let s = scenario_file("bad_toml", "[dimensionless\neps_x = 0.5\n");
    fails_with(&s, &[], "bad_toml.toml");
}

#[test]
fn scenario_with_a_parameter_out_of_range() {
    let s = scenario_file("bad_param", &fig4(1.0, 0.1).replace("phi_deg = 35.0", "phi_deg = 95.0"));
    fails_with(&s, &[], "`phi_deg` = 95 deg is out of range");
}

#[test]
fn zenoh_config_file_missing() {
    fails_with(
        &good(),
        &["--config", "/nonexistent/zenoh.json5"],
        "cannot read the Zenoh config /nonexistent/zenoh.json5",
    );
}

#[test]
fn zenoh_config_file_not_json5() {
    let p = scenario_file("bad_config_syntax", "").with_extension("json5");
    std::fs::write(&p, "{ mode: \"peer\", ").unwrap();
    fails_with(&good(), &["--config", p.to_str().unwrap()], "Zenoh config");
}

#[test]
fn zenoh_config_file_with_a_bad_value() {
    let p = scenario_file("bad_config_value", "").with_extension("json5");
    std::fs::write(&p, "{ mode: \"emperor\" }").unwrap();
    fails_with(&good(), &["--config", p.to_str().unwrap()], "Zenoh config");
}

#[test]
fn zenoh_config_file_with_an_unknown_key() {
    let p = scenario_file("bad_config_key", "").with_extension("json5");
    std::fs::write(&p, "{ mode: \"peer\", no_such_section: { x: 1 } }").unwrap();
    fails_with(&good(), &["--config", p.to_str().unwrap()], "Zenoh config");
}

#[test]
fn bad_endpoint() {
    fails_with(&good(), &["--connect", "nonsense"], "--connect nonsense");
    fails_with(&good(), &["--listen", "tcp/127.0.0.1"], "--listen: endpoint `tcp/127.0.0.1`: the address needs a port");
    fails_with(&good(), &["--connect", "udp/127.0.0.1:7447"], "tcp only");
}

#[test]
fn bad_keys_and_numbers() {
    fails_with(&good(), &["--id", "a/b"], "--id `a/b`");
    fails_with(&good(), &["--prefix", "avalanche/**"], "--prefix `avalanche/**`");
    fails_with(&good(), &["--pace", "-1"], "--pace -1");
    fails_with(&good(), &["--connect-timeout", "inf"], "--connect-timeout inf");
}

#[test]
fn unknown_flag_value_is_a_usage_error() {
    let (status, stderr) = Node::run_to_exit(&good(), &["--mode", "router"]);
    assert_eq!(status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("invalid value 'router'"), "{stderr}");
}

#[test]
fn unreachable_router_is_retried_with_back_off_then_given_up() {
    let port = free_port(); // nothing listens there
    let connect = endpoint(port);
    let (status, stderr) = Node::run_to_exit(
        &good(),
        &["--mode", "client", "--connect", &connect, "--no-multicast", "--connect-timeout", "3"],
    );
    assert_eq!(status.code(), Some(1), "{stderr}");
    let retries: Vec<&str> = stderr.lines().filter(|l| l.contains("retrying in")).collect();
    assert!(retries.len() >= 2, "at least two retries in 3 s with 0.25 s, 0.5 s back-off:\n{stderr}");
    assert!(retries[0].contains("attempt 1") && retries[0].contains("retrying in 0.25 s"), "{stderr}");
    assert!(retries[1].contains("attempt 2") && retries[1].contains("retrying in 0.50 s"), "{stderr}");
    assert!(stderr.contains("gave up after"), "{stderr}");
}

#[test]
fn signal_while_retrying_stops_the_node() {
    let connect = endpoint(free_port());
    let mut node = Node::spawn(
        &good(),
        &["--mode", "client", "--connect", &connect, "--no-multicast", "--connect-timeout", "600"],
    );
    node.wait_stderr("retrying in");
    node.signal("INT");
    assert_eq!(node.wait().code(), Some(130));
    node.wait_stderr("stopped by a signal while connecting");
}

#[test]
fn bad_endpoint_in_the_config_file() {
    let p = scenario_file("bad_config_endpoint", "").with_extension("json5");
    std::fs::write(&p, "{ mode: \"client\", connect: { endpoints: [\"tcp/127.0.0.1\"] } }").unwrap();
    fails_with(&good(), &["--config", p.to_str().unwrap()], "connect/endpoints of the Zenoh config");
}
