//! A bad scenario, a bad config or bad flags: a clear message and a non-zero exit before the
//! session is opened. An unreachable router: reported, retried with back-off, given up on.

use crate::common::*;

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
    fails_with(&good(), &["--config", &config_file("bad_config_syntax", "{ mode: \"peer\", ")], "Zenoh config");
}

#[test]
fn zenoh_config_file_with_a_bad_value() {
    fails_with(&good(), &["--config", &config_file("bad_config_value", "{ mode: \"emperor\" }")], "Zenoh config");
}

#[test]
fn zenoh_config_file_with_an_unknown_key() {
    let cfg = config_file("bad_config_key", "{ mode: \"peer\", no_such_section: { x: 1 } }");
    fails_with(&good(), &["--config", &cfg], "Zenoh config");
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
    fails_with(
        &good(),
        &["--pace", "1e-300"],
        "--pace 1e-300: give 0 (as fast as possible) or a factor in [0.001, 1000000]",
    );
    fails_with(&good(), &["--connect-timeout", "inf"], "--connect-timeout inf");
    fails_with(
        &good(),
        &["--connect-timeout", "1e300"],
        "--connect-timeout 1e300: give a number of seconds in [0, 86400]",
    );
    fails_with(&good(), &["--hold", "-1"], "--hold -1: give a number of seconds in [0, 1e9], or inf");
    fails_with(&good(), &["--hold", "nan"], "--hold NaN");
    fails_with(&good(), &["--settle", "61"], "--settle 61: give a number of seconds in [0, 60]");
    fails_with(&good(), &["--history", "0"], "--history 0: give a number of states in [1, 100000000]");
}

#[test]
fn zenoh_config_errors_name_the_key_and_the_value() {
    let cases = [
        ("{ connect: { timeout_ms: \"x\" } }", "`connect/timeout_ms` = \"x\": invalid type"),
        (
            "{ scouting: { multicast: { enabled: 3 } } }",
            "`scouting/multicast/enabled` = 3: invalid type: integer `3`, expected a boolean",
        ),
        (
            "{ connect: { timeout_ms: 1e300 } }",
            "`connect/timeout_ms` = 1e+300: invalid type: floating point `100000000000…",
        ),
    ];
    for (i, (text, needle)) in cases.iter().enumerate() {
        fails_with(&good(), &["--config", &config_file(&format!("cfg_named_{i}"), text)], needle);
    }
}

#[test]
fn zenoh_config_values_the_node_relies_on_are_checked_against_their_range() {
    let cases = [
        ("{ connect: { timeout_ms: -5 } }", "connect/timeout_ms of the Zenoh config", "= -5: allowed -1"),
        (
            "{ connect: { timeout_ms: { router: -1, peer: -1, client: 7200000 } } }",
            "connect/timeout_ms",
            "[0, 3600000]",
        ),
        ("{ listen: { timeout_ms: -2 } }", "listen/timeout_ms", "= -2: allowed -1"),
        (
            "{ connect: { retry: { period_init_ms: -1 } } }",
            "connect/retry/period_init_ms",
            "= -1: allowed milliseconds in [1, 3600000]",
        ),
        (
            "{ connect: { retry: { period_max_ms: 0 } } }",
            "connect/retry/period_max_ms",
            "= 0: allowed milliseconds in [1, 3600000]",
        ),
        (
            "{ connect: { retry: { period_increase_factor: 0.5 } } }",
            "connect/retry/period_increase_factor",
            "= 0.5: allowed a number in [1, 100]",
        ),
        ("{ mode: \"router\" }", "mode of the Zenoh config", "a router is zenohd's job"),
        (
            "{ connect: { endpoints: [\"tcp/127.0.0.1:7447#retry_period_init_ms=0\"] } }",
            "retry_period_init_ms = 0",
            "[1, 3600000]",
        ),
    ];
    for (i, (text, key, range)) in cases.iter().enumerate() {
        let (status, stderr) = Node::run_to_exit(&good(), &["--config", &config_file(&format!("cfg_rule_{i}"), text)]);
        assert_eq!(status.code(), Some(1), "{text}: {stderr}");
        assert!(stderr.contains(key) && stderr.contains(range), "{text}: {stderr}");
    }
}

/// A client's config whose open never returns: connect/timeout_ms: -1 makes Zenoh retry inside the
/// open for ever, towards a port where nothing listens.
fn config_whose_open_never_returns(test: &str) -> String {
    config_file(
        test,
        &format!(
            "{{ mode: \"client\", connect: {{ timeout_ms: -1, endpoints: [\"{}\"] }}, scouting: {{ multicast: {{ enabled: false }} }} }}",
            endpoint(free_port())
        ),
    )
}

#[test]
fn a_config_whose_open_never_returns_is_given_up_at_the_connect_timeout() {
    let cfg = config_whose_open_never_returns("cfg_forever");
    let (status, stderr) = Node::run_to_exit(&good(), &["--config", &cfg, "--connect-timeout", "2"]);
    assert_eq!(status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("gave up after 1 attempts") && stderr.contains("still under way"), "{stderr}");
}

#[test]
fn a_signal_stops_a_config_whose_open_never_returns() {
    let cfg = config_whose_open_never_returns("cfg_forever_signal");
    let mut node = Node::spawn(&good(), &["--config", &cfg, "--connect-timeout", "600"]);
    node.wait_stderr("opening the Zenoh session");
    node.signal("TERM");
    assert_eq!(node.wait().code(), Some(130));
    node.wait_stderr("stopped by a signal while connecting");
}

/// The flags of a client of a router on a port where nothing listens, trying for `timeout` seconds.
fn client_of_no_router(timeout: &str) -> Vec<String> {
    let connect = endpoint(free_port());
    ["--mode", "client", "--connect", &connect, "--no-multicast", "--connect-timeout", timeout]
        .map(String::from)
        .to_vec()
}

#[test]
fn our_messages_name_no_source_file_of_a_dependency() {
    let (_, stderr) = Node::run_to_exit(&good(), &client_of_no_router("1"));
    let ours: Vec<&str> = stderr.lines().filter(|l| l.starts_with("avalanche-node:")).collect();
    assert!(ours.iter().any(|l| l.contains("Unable to connect")), "Zenoh's reason is kept:\n{stderr}");
    assert!(ours.iter().all(|l| !l.contains(".rs:")), "{stderr}");
}

/// Runs the node with stderr (and stdout) on /dev/full, where every write fails.
fn run_with_full_output(args: &[&str], envs: &[(&str, &str)]) -> std::process::ExitStatus {
    let full = || std::fs::OpenOptions::new().write(true).open("/dev/full").expect("/dev/full");
    let mut child = node_command().args(args).envs(envs.iter().copied()).stdout(full()).stderr(full()).spawn().unwrap();
    wait_exit(&mut child)
}

#[test]
fn a_full_stderr_neither_panics_the_node_nor_changes_its_exit_status() {
    let good = good();
    let good = good.to_str().unwrap();
    assert_eq!(run_with_full_output(&["/nonexistent/scenario.toml"], &[]).code(), Some(1));
    assert_eq!(run_with_full_output(&[good, "--no-multicast", "--hold", "0"], &[]).code(), Some(0));
    assert_eq!(
        run_with_full_output(&[good, "--no-multicast", "--hold", "0"], &[("RUST_LOG", "zenoh=debug")]).code(),
        Some(0)
    );
    assert_eq!(run_with_full_output(&[good, "--mode", "router"], &[]).code(), Some(2));
    assert_eq!(run_with_full_output(&["--help"], &[]).code(), Some(1), "help that cannot be written is a failure");
}

#[test]
fn zenohs_log_goes_to_stderr_not_stdout() {
    let out = node_command()
        .args([good().to_str().unwrap(), "--no-multicast", "--hold", "0"])
        .env("RUST_LOG", "zenoh=info")
        .output()
        .unwrap();
    assert!(out.status.success());
    assert!(out.stdout.is_empty(), "stdout: {}", String::from_utf8_lossy(&out.stdout));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.lines().any(|l| l.contains("INFO") && l.contains("zenoh")), "{stderr}");
}

#[test]
fn unknown_flag_value_is_a_usage_error() {
    let (status, stderr) = Node::run_to_exit(&good(), &["--mode", "router"]);
    assert_eq!(status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("invalid value 'router'"), "{stderr}");
}

#[test]
fn unreachable_router_is_retried_with_back_off_then_given_up() {
    let (status, stderr) = Node::run_to_exit(&good(), &client_of_no_router("3"));
    assert_eq!(status.code(), Some(1), "{stderr}");
    let retries: Vec<&str> = stderr.lines().filter(|l| l.contains("retrying in")).collect();
    assert!(retries.len() >= 2, "at least two retries in 3 s with 0.25 s, 0.5 s back-off:\n{stderr}");
    assert!(retries[0].contains("attempt 1") && retries[0].contains("retrying in 0.25 s"), "{stderr}");
    assert!(retries[1].contains("attempt 2") && retries[1].contains("retrying in 0.50 s"), "{stderr}");
    assert!(stderr.contains("gave up after"), "{stderr}");
}

#[test]
fn signal_while_retrying_stops_the_node() {
    let mut node = Node::spawn(&good(), &client_of_no_router("600"));
    node.wait_stderr("retrying in");
    node.signal("INT");
    assert_eq!(node.wait().code(), Some(130));
    node.wait_stderr("stopped by a signal while connecting");
}

#[test]
fn bad_endpoint_in_the_config_file() {
    let cfg = config_file("bad_config_endpoint", "{ mode: \"client\", connect: { endpoints: [\"tcp/127.0.0.1\"] } }");
    fails_with(&good(), &["--config", &cfg], "connect/endpoints of the Zenoh config");
}

#[test]
fn version_is_the_workspace_version() {
    let out = node_command().arg("--version").output().unwrap();
    assert!(out.status.success());
    assert_eq!(String::from_utf8(out.stdout).unwrap().trim(), format!("avalanche-node {}", workspace_version()));
    assert_eq!(avalanche_node::VERSION, workspace_version());
}
