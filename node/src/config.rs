//! The Zenoh configuration from the flags (over an optional JSON5 file), the checks of the
//! values the node relies on, and the key expressions.

use crate::zenoh_text;
use serde_json::Value;
use std::path::Path;
use zenoh::Config;
use zenoh::key_expr::KeyExpr;

/// Zenoh session mode a node may take.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SessionMode {
    /// Talks to other peers directly (the default; works on one machine with nothing else).
    Peer,
    /// Connects to a Zenoh router.
    Client,
}

/// What the flags say about the session.
#[derive(Debug, Clone, Default)]
pub struct SessionFlags {
    pub config_file: Option<std::path::PathBuf>,
    pub mode: Option<SessionMode>,
    pub connect: Vec<String>,
    pub listen: Vec<String>,
    pub no_multicast: bool,
}

fn json_list(items: &[String]) -> String {
    serde_json::to_string(items).unwrap_or_else(|_| "[]".into())
}

/// Builds the Zenoh configuration: the file (if any), then each flag given on top of it; then
/// checks the values the node relies on. Every error names the file or the flag, the key, the
/// value and what is allowed.
pub fn build(f: &SessionFlags) -> Result<Config, String> {
    let mut c = match &f.config_file {
        Some(p) => load_file(p)?,
        None => Config::default(),
    };
    if let Some(m) = f.mode {
        let v = match m {
            SessionMode::Peer => "\"peer\"",
            SessionMode::Client => "\"client\"",
        };
        c.insert_json5("mode", v).map_err(|e| format!("--mode: {}", zenoh_text(&e)))?;
    }
    if !f.connect.is_empty() {
        c.insert_json5("connect/endpoints", &json_list(&f.connect))
            .map_err(|e| format!("--connect {}: {}", f.connect.join(" "), zenoh_text(&e)))?;
    }
    if !f.listen.is_empty() {
        c.insert_json5("listen/endpoints", &json_list(&f.listen))
            .map_err(|e| format!("--listen {}: {}", f.listen.join(" "), zenoh_text(&e)))?;
    }
    if f.no_multicast {
        c.insert_json5("scouting/multicast/enabled", "false")
            .map_err(|e| format!("--no-multicast: {}", zenoh_text(&e)))?;
    }
    let origin = |key: &str, flag: Option<&str>| match (flag, &f.config_file) {
        (Some(flag), _) => flag.to_string(),
        (None, Some(p)) => format!("{key} of the Zenoh config {}", p.display()),
        (None, None) => format!("default {key}"),
    };
    let tree = tree(&c)?;
    for (key, flag, given) in
        [("connect/endpoints", "--connect", &f.connect), ("listen/endpoints", "--listen", &f.listen)]
    {
        let origin = origin(key, (!given.is_empty()).then_some(flag));
        let mut endpoints = Vec::new();
        strings(at(&tree, key), &mut endpoints);
        for ep in endpoints.iter().flat_map(|s| s.split('|')) {
            check_endpoint(ep).map_err(|why| format!("{origin}: endpoint `{ep}`: {why}"))?;
        }
    }
    let mode_flag = f.mode.map(|_| "--mode");
    for rule in &RULES {
        let v = at(&tree, rule.key);
        if !(v.is_null() || leaves(v).iter().all(|x| (rule.ok)(x))) {
            let origin = origin(rule.key, if rule.key == "mode" { mode_flag } else { None });
            return Err(format!("{origin} = {v}: allowed {}", rule.allowed));
        }
    }
    Ok(c)
}

/// The whole configuration as JSON (Zenoh writes it so for display).
fn tree(c: &Config) -> Result<Value, String> {
    use std::fmt::Write;
    let mut text = String::new();
    write!(text, "{c}").map_err(|_| "the Zenoh configuration cannot be written as JSON".to_string())?;
    serde_json::from_str(&text).map_err(|e| format!("the Zenoh configuration as JSON: {e}"))
}

/// The value at `key` (`a/b/c`); `null` when it is not set.
fn at<'a>(tree: &'a Value, key: &str) -> &'a Value {
    tree.pointer(&format!("/{key}")).unwrap_or(&Value::Null)
}

/// Every string in `v` (a list of endpoints, or a map from mode to such lists).
fn strings<'a>(v: &'a Value, out: &mut Vec<&'a str>) {
    match v {
        Value::String(s) => out.push(s),
        Value::Array(a) => a.iter().for_each(|x| strings(x, out)),
        Value::Object(m) => m.values().for_each(|x| strings(x, out)),
        _ => {}
    }
}

/// The value, or each value of a map from mode to value.
fn leaves(v: &Value) -> Vec<&Value> {
    match v {
        Value::Object(m) => m.values().collect(),
        v => vec![v],
    }
}

/// A value of the Zenoh configuration the node relies on, and what it may be.
struct Rule {
    key: &'static str,
    ok: fn(&Value) -> bool,
    allowed: &'static str,
}

fn int_in(v: &Value, lo: i64, hi: i64) -> bool {
    v.as_i64().is_some_and(|x| (lo..=hi).contains(&x))
}

/// Longest wait the node accepts from a Zenoh setting: one hour, in milliseconds.
const HOUR_MS: i64 = 3_600_000;

fn timeout_ok(v: &Value) -> bool {
    int_in(v, -1, HOUR_MS)
}
fn period_ok(v: &Value) -> bool {
    int_in(v, 1, HOUR_MS)
}
fn factor_ok(v: &Value) -> bool {
    v.as_f64().is_some_and(|x| (1.0..=100.0).contains(&x))
}

const TIMEOUT: &str = "-1 (Zenoh retries until the node's --connect-timeout gives up) or milliseconds in [0, 3600000]";
const PERIOD: &str = "milliseconds in [1, 3600000]: after a lost connection Zenoh retries with this period, and the \
     node relies on it to reconnect";
const FACTOR: &str = "a number in [1, 100]";

/// The values the node relies on: its mode (the connection watch knows peers and routers), how
/// long the open may wait, and the retry period that brings a lost connection back.
const RULES: [Rule; 6] = [
    Rule {
        key: "mode",
        ok: |v| v.as_str().is_some_and(|m| m == "peer" || m == "client"),
        allowed: "\"peer\" or \"client\" (a router is zenohd's job)",
    },
    Rule { key: "connect/timeout_ms", ok: timeout_ok, allowed: TIMEOUT },
    Rule { key: "listen/timeout_ms", ok: timeout_ok, allowed: TIMEOUT },
    Rule { key: "connect/retry/period_init_ms", ok: period_ok, allowed: PERIOD },
    Rule { key: "connect/retry/period_max_ms", ok: period_ok, allowed: PERIOD },
    Rule { key: "connect/retry/period_increase_factor", ok: factor_ok, allowed: FACTOR },
];

/// The endpoint settings (after `#`) that override a key of [`RULES`] for one endpoint.
const ENDPOINT_RULES: [(&str, &str); 3] = [
    ("retry_period_init_ms", "connect/retry/period_init_ms"),
    ("retry_period_max_ms", "connect/retry/period_max_ms"),
    ("retry_period_increase_factor", "connect/retry/period_increase_factor"),
];

/// What Zenoh only finds out when it opens the session (and would then be retried in vain):
/// this build speaks TCP only, and a TCP address is `host:port`; and the retry settings an
/// endpoint may carry after `#`.
fn check_endpoint(ep: &str) -> Result<(), String> {
    let (proto, rest) = ep.split_once('/').ok_or("not of the form tcp/HOST:PORT")?;
    if proto != "tcp" {
        return Err(format!("protocol `{proto}` is not built in: this node speaks tcp only"));
    }
    let address = rest.split(['?', '#']).next().unwrap_or_default();
    let (host, port) = address.rsplit_once(':').ok_or("the address needs a port: tcp/HOST:PORT")?;
    if host.is_empty() || host == "[]" {
        return Err("the address needs a host: tcp/HOST:PORT".into());
    }
    port.parse::<u16>().map_err(|_| format!("port `{port}` is not a number in 0..=65535"))?;
    let settings = rest.split_once('#').map_or("", |(_, s)| s);
    for (name, value) in settings.split(';').filter_map(|kv| kv.split_once('=')) {
        let rule =
            ENDPOINT_RULES.iter().find(|(n, _)| *n == name).and_then(|(_, k)| RULES.iter().find(|r| r.key == *k));
        if let Some(rule) = rule {
            let v = serde_json::from_str::<Value>(value).unwrap_or(Value::Null);
            if !(rule.ok)(&v) {
                return Err(format!("{name} = {value}: allowed {}", rule.allowed));
            }
        }
    }
    Ok(())
}

/// Largest Zenoh config file the node reads: a config is a few kB; anything larger is not one.
const MAX_CONFIG_BYTES: u64 = 1 << 20;

/// The text of the config file `p`: a regular file of at most [`MAX_CONFIG_BYTES`], checked
/// before it is read (so that `/dev/zero` or a huge file is refused, not read until memory runs out).
fn read_config(p: &Path) -> Result<String, String> {
    use std::io::Read;
    let cannot = |e: &dyn std::fmt::Display| format!("cannot read the Zenoh config {}: {e}", p.display());
    let meta = std::fs::metadata(p).map_err(|e| cannot(&e))?;
    if !meta.is_file() {
        return Err(format!("the Zenoh config {} is not a regular file: give a JSON5 file", p.display()));
    }
    let mut text = String::new();
    let file = std::fs::File::open(p).map_err(|e| cannot(&e))?;
    file.take(MAX_CONFIG_BYTES + 1).read_to_string(&mut text).map_err(|e| cannot(&e))?;
    if text.len() as u64 > MAX_CONFIG_BYTES {
        return Err(format!(
            "the Zenoh config {} is larger than {} MiB: a Zenoh config is a few kB; give the right file",
            p.display(),
            MAX_CONFIG_BYTES >> 20
        ));
    }
    Ok(text)
}

fn load_file(p: &Path) -> Result<Config, String> {
    // Read it ourselves first: Zenoh's message for a missing file does not say which.
    let text = read_config(p)?;
    let e = match Config::from_json5(&text) {
        Ok(c) => return Ok(c),
        Err(e) => short_digits(&zenoh_text(&e)),
    };
    let file = format!("Zenoh config {}", p.display());
    let tree = match json5::from_str::<Value>(&text) {
        Ok(tree) => tree,
        Err(_) => return Err(format!("{file}: {e}")),
    };
    if !tree.is_object() {
        return Err(format!(
            "{file}: the file holds {} at the top level; a Zenoh config is one JSON5 object, \
             e.g. {{ mode: \"peer\", connect: {{ endpoints: [\"tcp/127.0.0.1:7447\"] }} }}",
            kind_of(&tree)
        ));
    }
    Err(match culprit(&tree, &mut Vec::new()) {
        Some(Culprit { key, value, why }) => {
            let why = match ZENOH_CHECKS.iter().find(|c| key.starts_with(c.under)) {
                Some(c) if why.contains(INVALID) => format!("refused by Zenoh's own check: allowed {}", c.allowed),
                _ => short_digits(&why),
            };
            format!("{file}: `{key}` = {value}: {why}")
        }
        None => format!("{file}: {e}"),
    })
}

/// What a JSON value is, for a message.
fn kind_of(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

/// Zenoh's message for a file that deserializes but fails one of its own checks (it names no key).
const INVALID: &str = "correctly deserialized, but it is invalid";

/// A check Zenoh makes after reading a config (its validators), and what it allows, for the keys
/// under `under`: Zenoh's message names neither. Each is pinned against Zenoh by a test.
struct ZenohCheck {
    under: &'static str,
    allowed: &'static str,
}

const ZENOH_CHECKS: [ZenohCheck; 3] = [
    ZenohCheck {
        under: "transport/link/tx/queue/size/",
        allowed: "whole numbers in [1, 16] (the batches each priority queue holds)",
    },
    ZenohCheck { under: "transport/link/tx/sequence_number_resolution", allowed: "\"8bit\", \"16bit\" or \"32bit\"" },
    ZenohCheck { under: "transport/auth/usrpwd", allowed: "`user` and `password` both, or neither" },
];

/// The key of a config file that Zenoh refuses, its value, and Zenoh's reason.
struct Culprit<'a> {
    key: String,
    value: &'a Value,
    why: String,
}

/// `value` at `path` in an otherwise empty config, as JSON5 text.
fn alone(path: &[&str], value: &Value) -> String {
    path.iter().rev().fold(value.clone(), |v, k| Value::Object([(k.to_string(), v)].into_iter().collect())).to_string()
}

/// The key of `v` (at `path`) that Zenoh refuses, with its value and Zenoh's reason: Zenoh's
/// message for a file names no key. Each key is tried alone in an otherwise empty config (read
/// and checked as Zenoh reads a file), down to the deepest one refused (a key refused as unknown
/// ends the search: its parent has no such key).
fn culprit<'a>(v: &'a Value, path: &mut Vec<&'a str>) -> Option<Culprit<'a>> {
    let Value::Object(m) = v else { return None };
    m.iter().find_map(|(k, child)| {
        path.push(k);
        let found = Config::from_json5(&alone(path, child)).err().map(|e| {
            let why = zenoh_text(&e);
            let deeper = if why.contains("unknown field") { None } else { culprit(child, path) };
            deeper.unwrap_or_else(|| Culprit { key: path.join("/"), value: child, why })
        });
        path.pop();
        found
    })
}

/// `text` with runs of more than 12 digits cut (Zenoh writes `1e300` out in full).
fn short_digits(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut run = 0;
    for c in text.chars() {
        run = if c.is_ascii_digit() { run + 1 } else { 0 };
        if run <= 12 {
            out.push(c);
        } else if run == 13 {
            out.push('…');
        }
    }
    out
}

/// The key expressions of one node.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Keys {
    /// `<prefix>/<id>`.
    pub base: String,
    pub state: KeyExpr<'static>,
    pub status: KeyExpr<'static>,
    pub scenario: KeyExpr<'static>,
    /// `<prefix>/<id>/history/*`: the history queryable (one reply key per state).
    pub history: KeyExpr<'static>,
    /// `<prefix>/<id>/alive/*`: the liveliness tokens of the nodes under this id (one, normally).
    pub alive: KeyExpr<'static>,
}

/// A scenario name as one key-expression chunk: characters other than ASCII letters, digits and
/// `_ - . = , + [ ]` become `_`.
pub fn sanitize_id(name: &str) -> String {
    let s: String =
        name.chars().map(|c| if c.is_ascii_alphanumeric() || "_-.=,+[]".contains(c) { c } else { '_' }).collect();
    if s.is_empty() { "scenario".into() } else { s }
}

impl Keys {
    /// `<prefix>/<id>/{state,status,scenario,history/*,alive/*}`; the prefix is one or more
    /// chunks, the id exactly one, neither with wildcards.
    pub fn new(prefix: &str, id: &str) -> Result<Keys, String> {
        let prefix_ke = KeyExpr::new(prefix.to_string())
            .map_err(|e| format!("--prefix `{prefix}` is not a key expression: {}", zenoh_text(&e)))?;
        if prefix_ke.is_wild() {
            return Err(format!("--prefix `{prefix}` must not contain wildcards (`*`, `**`, `$*`)"));
        }
        if id.is_empty() || id.contains('/') {
            return Err(format!("--id `{id}` must be one non-empty key-expression chunk (no `/`)"));
        }
        let id_ke = KeyExpr::new(id.to_string())
            .map_err(|e| format!("--id `{id}` is not a key-expression chunk: {}", zenoh_text(&e)))?;
        if id_ke.is_wild() {
            return Err(format!("--id `{id}` must not contain wildcards (`*`, `$*`)"));
        }
        let base = format!("{prefix}/{id}");
        let k = |leaf: &str| key(&format!("{base}/{leaf}"));
        Ok(Keys {
            state: k("state")?,
            status: k("status")?,
            scenario: k("scenario")?,
            history: k("history/*")?,
            alive: k("alive/*")?,
            base,
        })
    }

    /// The liveliness token of the node whose Zenoh id is `zid`: `<prefix>/<id>/alive/<zid>`.
    pub fn alive_of(&self, zid: &str) -> Result<KeyExpr<'static>, String> {
        key(&format!("{}/alive/{zid}", self.base))
    }
}

fn key(k: &str) -> Result<KeyExpr<'static>, String> {
    KeyExpr::new(k.to_string()).map_err(|e| format!("key expression {k}: {}", zenoh_text(&e)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flags_override_the_defaults() {
        let c = build(&SessionFlags {
            mode: Some(SessionMode::Client),
            connect: vec!["tcp/127.0.0.1:7447".into()],
            listen: vec!["tcp/127.0.0.1:7448".into()],
            no_multicast: true,
            ..Default::default()
        })
        .unwrap();
        assert_eq!(c.get_json("mode").unwrap(), "\"client\"");
        assert!(c.get_json("connect/endpoints").unwrap().contains("tcp/127.0.0.1:7447"));
        assert!(c.get_json("listen/endpoints").unwrap().contains("tcp/127.0.0.1:7448"));
        assert_eq!(c.get_json("scouting/multicast/enabled").unwrap(), "false");
    }

    #[test]
    fn bad_endpoint_is_refused_with_the_flag_named() {
        let e = build(&SessionFlags { connect: vec!["nonsense".into()], ..Default::default() }).unwrap_err();
        assert!(e.starts_with("--connect nonsense"), "{e}");
    }

    #[test]
    fn endpoints_zenoh_would_refuse_only_at_open_are_refused_now() {
        let listen = |ep: &str| build(&SessionFlags { listen: vec![ep.into()], ..Default::default() });
        assert!(listen("tcp/127.0.0.1:7447").is_ok());
        assert!(listen("tcp/[::1]:7447").is_ok());
        assert!(listen("tcp/localhost:7447").is_ok());
        assert!(listen("tcp/127.0.0.1").unwrap_err().contains("needs a port"));
        assert!(listen("tcp/127.0.0.1:99999").unwrap_err().contains("port `99999`"));
        assert!(listen("tcp/:7447").unwrap_err().contains("needs a host"));
        assert!(listen("udp/127.0.0.1:7447").unwrap_err().contains("tcp only"));
        let e = build(&SessionFlags { connect: vec!["tcp/127.0.0.1:1|tcp/127.0.0.1".into()], ..Default::default() })
            .unwrap_err();
        assert!(e.starts_with("--connect: endpoint `tcp/127.0.0.1`"), "{e}");
        // The defaults pass.
        build(&SessionFlags::default()).unwrap();
    }

    /// A config file written for one test, in the system's temporary directory.
    fn config_file(name: &str, text: &str) -> std::path::PathBuf {
        let p = std::env::temp_dir().join(format!("avalanche-node-config-{}-{name}.json5", std::process::id()));
        std::fs::write(&p, text).unwrap();
        p
    }

    fn load_error(name: &str, text: &str) -> String {
        let p = config_file(name, text);
        let e = load_file(&p).err().unwrap_or_else(|| panic!("{text} was accepted"));
        std::fs::remove_file(&p).unwrap();
        e
    }

    #[test]
    fn a_value_zenohs_own_checks_refuse_is_named_with_its_key_and_range() {
        let e = load_error("queue", "{ transport: { link: { tx: { queue: { size: { data: 1e9 } } } } } }");
        assert!(e.contains("`transport/link/tx/queue/size/data` = 1000000000"), "{e}");
        assert!(e.contains("allowed whole numbers in [1, 16]") && !e.contains("correctly deserialized"), "{e}");
        let e = load_error("seq", "{ transport: { link: { tx: { sequence_number_resolution: \"64bit\" } } } }");
        assert!(
            e.contains("`transport/link/tx/sequence_number_resolution` = \"64bit\"") && e.contains("\"32bit\""),
            "{e}"
        );
        let e = load_error("usrpwd", "{ mode: \"peer\", transport: { auth: { usrpwd: { user: \"a\" } } } }");
        assert!(e.contains("`transport/auth/usrpwd/user` = \"a\"") && e.contains("both, or neither"), "{e}");
        // A mode-dependent value is named down to the mode.
        let e = load_error("mode_dep", "{ connect: { timeout_ms: { router: -1, peer: -1, client: \"x\" } } }");
        assert!(e.contains("`connect/timeout_ms/client` = \"x\": "), "{e}");
        // An unknown key is named, not its contents.
        let e = load_error("unknown", "{ mode: \"peer\", no_such_section: { x: 1 } }");
        assert!(e.contains("`no_such_section` = {\"x\":1}: unknown field"), "{e}");
    }

    /// The ranges [`ZENOH_CHECKS`] states are Zenoh's: each end accepted, one beyond refused.
    #[test]
    fn the_ranges_stated_for_zenohs_own_checks_are_zenohs() {
        let ok = |text: &str| Config::from_json5(text).is_ok();
        for q in [
            "control",
            "real_time",
            "interactive_high",
            "interactive_low",
            "data_high",
            "data",
            "data_low",
            "background",
        ] {
            let size =
                |n: i64| format!("{{ transport: {{ link: {{ tx: {{ queue: {{ size: {{ {q}: {n} }} }} }} }} }} }}");
            assert!(ok(&size(1)) && ok(&size(16)), "{q}");
            assert!(!ok(&size(0)) && !ok(&size(17)), "{q}");
        }
        let bits =
            |b: &str| format!("{{ transport: {{ link: {{ tx: {{ sequence_number_resolution: \"{b}\" }} }} }} }}");
        assert!(["8bit", "16bit", "32bit"].iter().all(|b| ok(&bits(b))));
        assert!(!ok(&bits("64bit")));
        let auth = |inner: &str| format!("{{ transport: {{ auth: {{ usrpwd: {{ {inner} }} }} }} }}");
        assert!(ok(&auth("")) && ok(&auth("user: \"a\", password: \"b\"")));
        assert!(!ok(&auth("user: \"a\"")) && !ok(&auth("password: \"b\"")));
    }

    #[test]
    fn a_config_that_is_not_an_object_says_so() {
        for (text, kind) in [("[1, 2]", "an array"), ("\"x\"", "a string"), ("3", "a number")] {
            let e = load_error("top", text);
            assert!(e.contains(&format!("holds {kind} at the top level; a Zenoh config is one JSON5 object")), "{e}");
            assert!(!e.contains("hex string") && !e.contains("expected struct"), "{e}");
        }
    }

    #[test]
    fn a_config_path_that_is_not_a_small_regular_file_is_refused_before_reading() {
        let e = load_file(Path::new("/dev/zero")).unwrap_err();
        assert!(e.contains("/dev/zero is not a regular file"), "{e}");
        let e = load_file(&std::env::temp_dir()).unwrap_err();
        assert!(e.contains("is not a regular file"), "{e}");
        let p = config_file("huge", &" ".repeat((MAX_CONFIG_BYTES + 1) as usize));
        let e = load_file(&p).unwrap_err();
        std::fs::remove_file(&p).unwrap();
        assert!(e.contains("is larger than 1 MiB"), "{e}");
    }

    #[test]
    fn keys_are_checked() {
        let k = Keys::new("avalanche", "fig04").unwrap();
        assert_eq!(k.state.as_str(), "avalanche/fig04/state");
        assert_eq!(k.alive.as_str(), "avalanche/fig04/alive/*");
        assert_eq!(k.history.as_str(), "avalanche/fig04/history/*");
        assert_eq!(k.alive_of("0a1b").unwrap().as_str(), "avalanche/fig04/alive/0a1b");
        assert!(Keys::new("site/a", "x").is_ok());
        assert!(Keys::new("avalanche/*", "x").unwrap_err().contains("wildcards"));
        assert!(Keys::new("avalanche", "a/b").unwrap_err().contains("one non-empty"));
        assert!(Keys::new("avalanche", "*").unwrap_err().contains("wildcards"));
        assert!(Keys::new("avalanche//x", "a").unwrap_err().contains("not a key expression"));
        assert!(Keys::new("avalanche", "a?b").is_err());
    }

    #[test]
    fn ids_from_names_are_valid_chunks() {
        assert_eq!(sanitize_id("fig04[eps_x=0.1]"), "fig04[eps_x=0.1]");
        assert_eq!(sanitize_id("a b/c*d?e#f$"), "a_b_c_d_e_f_");
        assert_eq!(sanitize_id(""), "scenario");
        for n in ["fig04[eps_x=0.1]", "a b/c*d?e#f$", "physical_100m"] {
            Keys::new("avalanche", &sanitize_id(n)).unwrap();
        }
    }
}
