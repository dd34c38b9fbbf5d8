//! The node and a subscriber, both in client mode, connected to a Zenoh router on loopback (a
//! session opened with mode "router"): every step still arrives, exactly.

use crate::common::*;
use zenoh::Wait;

#[test]
fn node_and_subscriber_as_clients_of_a_router_deliver_every_step() {
    let s = scenario_file("router", &fig4(10.0, 0.002));
    let expected = native(&s);
    let r = Routed::new();
    let sub = r.client.declare_subscriber("test/router/**").wait().unwrap();
    let mut node = r.node(&s, "test/router", "r", &["--wait-subscriber", "--hold"]);
    assert_whole_run(&sub, "r", &expected);
    assert_eq!(node.end_hold().code(), Some(0));
}

#[test]
fn node_started_before_the_router_connects_once_the_router_is_up() {
    let s = scenario_file("router_late", &fig4(2.0, 0.01));
    let expected = native(&s);
    let port = free_port();
    let args = client_args(port, "test/router_late", "r", &["--wait-subscriber", "--connect-timeout", "600", "--hold"]);
    let mut node = Node::spawn(&s, &args);
    node.wait_stderr("retrying in");
    let r = Routed::on(port);
    let sub = r.client.declare_subscriber("test/router_late/**").wait().unwrap();
    assert_whole_run(&sub, "r", &expected);
    assert_eq!(node.end_hold().code(), Some(0));
}

#[test]
fn zenoh_config_file_alone_sets_up_a_client_of_the_router() {
    let s = scenario_file("router_config", &fig4(1.0, 0.01));
    let expected = native(&s);
    let r = Routed::new();
    let sub = r.client.declare_subscriber("test/router_config/**").wait().unwrap();
    let cfg = config_file(
        "router_config",
        &format!(
            "{{ mode: \"client\", connect: {{ endpoints: [\"{}\"] }}, scouting: {{ multicast: {{ enabled: false }} }} }}",
            endpoint(r.port)
        ),
    );
    let mut node = Node::spawn(
        &s,
        &["--config", &cfg, "--prefix", "test/router_config", "--id", "c", "--wait-subscriber", "--hold"],
    );
    assert_whole_run(&sub, "c", &expected);
    assert_eq!(node.end_hold().code(), Some(0));
}
