//! The Zenoh configuration from the flags (over an optional JSON5 file), and the key expressions.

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

/// Builds the Zenoh configuration: the file (if any), then each flag given on top of it.
/// Every error names the file or the flag.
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
        c.insert_json5("mode", v).map_err(|e| format!("--mode: {e}"))?;
    }
    if !f.connect.is_empty() {
        c.insert_json5("connect/endpoints", &json_list(&f.connect))
            .map_err(|e| format!("--connect {}: {e}", f.connect.join(" ")))?;
    }
    if !f.listen.is_empty() {
        c.insert_json5("listen/endpoints", &json_list(&f.listen))
            .map_err(|e| format!("--listen {}: {e}", f.listen.join(" ")))?;
    }
    if f.no_multicast {
        c.insert_json5("scouting/multicast/enabled", "false").map_err(|e| format!("--no-multicast: {e}"))?;
    }
    for (key, flag, given) in
        [("connect/endpoints", "--connect", &f.connect), ("listen/endpoints", "--listen", &f.listen)]
    {
        let origin = match (&f.config_file, given.is_empty()) {
            (_, false) => flag.to_string(),
            (Some(p), true) => format!("{key} of the Zenoh config {}", p.display()),
            (None, true) => format!("default {key}"),
        };
        let json = c.get_json(key).map_err(|e| format!("{origin}: {e}"))?;
        let value: serde_json::Value = serde_json::from_str(&json).map_err(|e| format!("{origin}: {e}"))?;
        let mut endpoints = Vec::new();
        strings(&value, &mut endpoints);
        for ep in endpoints.iter().flat_map(|s| s.split('|')) {
            check_endpoint(ep).map_err(|why| format!("{origin}: endpoint `{ep}`: {why}"))?;
        }
    }
    Ok(c)
}

/// Every string in `v` (a list of endpoints, or a map from mode to such lists).
fn strings<'a>(v: &'a serde_json::Value, out: &mut Vec<&'a str>) {
    match v {
        serde_json::Value::String(s) => out.push(s),
        serde_json::Value::Array(a) => a.iter().for_each(|x| strings(x, out)),
        serde_json::Value::Object(m) => m.values().for_each(|x| strings(x, out)),
        _ => {}
    }
}

/// What Zenoh only finds out when it opens the session (and would then be retried in vain):
/// this build speaks TCP only, and a TCP address is `host:port`.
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
    Ok(())
}

fn load_file(p: &Path) -> Result<Config, String> {
    // Read it ourselves first: Zenoh's message for a missing file does not say which.
    let text = std::fs::read_to_string(p).map_err(|e| format!("cannot read the Zenoh config {}: {e}", p.display()))?;
    Config::from_json5(&text).map_err(|e| format!("Zenoh config {}: {e}", p.display()))
}

/// The key expressions of one node.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Keys {
    pub state: KeyExpr<'static>,
    pub status: KeyExpr<'static>,
    pub scenario: KeyExpr<'static>,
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
    /// `<prefix>/<id>/{state,status,scenario,alive}`; the prefix is one or more chunks, the id
    /// exactly one, neither with wildcards.
    pub fn new(prefix: &str, id: &str) -> Result<Keys, String> {
        let prefix_ke = KeyExpr::new(prefix.to_string())
            .map_err(|e| format!("--prefix `{prefix}` is not a key expression: {e}"))?;
        if prefix_ke.is_wild() {
            return Err(format!("--prefix `{prefix}` must not contain wildcards (`*`, `**`, `$*`)"));
        }
        if id.is_empty() || id.contains('/') {
            return Err(format!("--id `{id}` must be one non-empty key-expression chunk (no `/`)"));
        }
        let id_ke =
            KeyExpr::new(id.to_string()).map_err(|e| format!("--id `{id}` is not a key-expression chunk: {e}"))?;
        if id_ke.is_wild() {
            return Err(format!("--id `{id}` must not contain wildcards (`*`, `$*`)"));
        }
        let k = |leaf: &str| -> Result<KeyExpr<'static>, String> {
            KeyExpr::new(format!("{prefix}/{id}/{leaf}"))
                .map_err(|e| format!("key expression {prefix}/{id}/{leaf}: {e}"))
        };
        Ok(Keys { state: k("state")?, status: k("status")?, scenario: k("scenario")?, alive: k("alive")? })
    }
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

    #[test]
    fn keys_are_checked() {
        let k = Keys::new("avalanche", "fig04").unwrap();
        assert_eq!(k.state.as_str(), "avalanche/fig04/state");
        assert_eq!(k.alive.as_str(), "avalanche/fig04/alive");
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
