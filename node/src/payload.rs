//! The messages the node publishes, serialized with serde as JSON or CBOR.
//!
//! A state message is the envelope (`schema_version`, `scenario`, `seq`) followed by one entry per
//! output of [`OUTPUTS`], in table order: adding an output to the table adds it here with no edit.

use avalanche_simsol::model::Axis;
use avalanche_simsol::outputs::{self, Group, Kind, OUTPUTS, Output, Record};
use avalanche_simsol::scenario::{Form, Scenario};
use avalanche_simsol::simulation::{Event, EventKind};
use serde::Serialize;
use serde::ser::{SerializeMap, Serializer};
use zenoh::bytes::Encoding;

/// Version of every message schema (state, status, scenario). Bumped on any change a subscriber
/// could notice other than an output added to the table.
pub const SCHEMA_VERSION: u32 = 1;

/// The keys of the state message's envelope; no output may be named like one of them.
pub const ENVELOPE_KEYS: [&str; 3] = ["schema_version", "scenario", "seq"];

/// How the payloads are serialized.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// JSON, Zenoh encoding `application/json`.
    Json,
    /// CBOR (RFC 8949), Zenoh encoding `application/cbor`.
    Cbor,
}

impl Format {
    pub fn encoding(self) -> Encoding {
        match self {
            Format::Json => Encoding::APPLICATION_JSON,
            Format::Cbor => Encoding::APPLICATION_CBOR,
        }
    }

    /// Serializes `value`, appending to `buf` (cleared first).
    pub fn encode_into<T: Serialize + ?Sized>(self, value: &T, buf: &mut Vec<u8>) -> Result<(), String> {
        buf.clear();
        match self {
            Format::Json => serde_json::to_writer(&mut *buf, value).map_err(|e| e.to_string()),
            Format::Cbor => ciborium::into_writer(value, &mut *buf).map_err(|e| e.to_string()),
        }
    }

    pub fn encode<T: Serialize + ?Sized>(self, value: &T) -> Result<Vec<u8>, String> {
        let mut buf = Vec::new();
        self.encode_into(value, &mut buf)?;
        Ok(buf)
    }
}

/// One output value as it appears in a payload.
enum Value {
    Real(f64),
    Integer(i64),
    Boolean(bool),
    Mode(&'static str),
}

fn value(o: &Output, r: &Record) -> Value {
    match (o.value)(r) {
        outputs::Value::Real(v) => Value::Real(v),
        outputs::Value::Integer(v) => Value::Integer(v),
        outputs::Value::Boolean(v) => Value::Boolean(v),
        outputs::Value::Mode(m) => Value::Mode(m.name()),
    }
}

impl Serialize for Value {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match *self {
            Value::Real(v) => s.serialize_f64(v),
            Value::Integer(v) => s.serialize_i64(v),
            Value::Boolean(v) => s.serialize_bool(v),
            Value::Mode(v) => s.serialize_str(v),
        }
    }
}

/// A state sample: the envelope, then every output of the table by name.
pub struct StateMessage<'a> {
    pub scenario: &'a str,
    pub seq: u64,
    pub record: &'a Record,
}

impl Serialize for StateMessage<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(ENVELOPE_KEYS.len() + OUTPUTS.len()))?;
        m.serialize_entry("schema_version", &SCHEMA_VERSION)?;
        m.serialize_entry("scenario", self.scenario)?;
        m.serialize_entry("seq", &self.seq)?;
        for o in OUTPUTS {
            m.serialize_entry(o.name, &value(o, self.record))?;
        }
        m.end()
    }
}

/// A lifecycle message on the status key.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "status", rename_all = "lowercase")]
pub enum Status {
    /// The session is open and the run begins; `steps` states will follow.
    Started { steps: u64, t_end_s: f64, output_dt_s: f64, pace: f64 },
    /// An event of the simulation (start, handover, mode switch, deposit, rear moving up-slope).
    Event {
        event: &'static str,
        /// Mode before and after, for the switches.
        #[serde(skip_serializing_if = "Option::is_none")]
        from: Option<&'static str>,
        #[serde(skip_serializing_if = "Option::is_none")]
        to: Option<&'static str>,
        /// Time of the event in seconds and dimensionless.
        time: f64,
        t: f64,
        text: String,
    },
    /// Every state was published; `steps` of them, the last with `seq = steps - 1`.
    Finished { steps: u64, mode: &'static str, time: f64 },
    /// The run could not go on; `steps` states were published before.
    Failed { reason: String, steps: u64 },
    /// Stopped by a signal (SIGINT or SIGTERM) after `steps` states.
    Stopped { reason: String, steps: u64 },
}

/// A status message with its envelope.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StatusMessage<'a> {
    pub schema_version: u32,
    pub scenario: &'a str,
    #[serde(flatten)]
    pub status: Status,
}

impl<'a> StatusMessage<'a> {
    pub fn new(scenario: &'a str, status: Status) -> Self {
        StatusMessage { schema_version: SCHEMA_VERSION, scenario, status }
    }
}

fn axis_pair(from: Axis, to: Axis) -> (Option<&'static str>, Option<&'static str>) {
    (Some(from.name()), Some(to.name()))
}

/// The status message of a simulation event; `time_scale` converts dimensionless time to seconds.
pub fn event_status(e: &Event, time_scale: f64) -> Status {
    let (event, (from, to)) = match e.kind {
        EventKind::Start => ("start", (None, None)),
        EventKind::Handover => ("handover", (None, None)),
        EventKind::XSwitch { from, to } => ("x_switch", axis_pair(from, to)),
        EventKind::YSwitch { from, to } => ("y_switch", axis_pair(from, to)),
        EventKind::Deposit => ("deposit", (None, None)),
        EventKind::RearUpslope => ("rear_upslope", (None, None)),
    };
    Status::Event { event, from, to, time: e.t * time_scale, t: e.t, text: e.to_string() }
}

/// One output as the scenario reply describes it.
#[derive(Debug, Clone, Serialize)]
pub struct OutputInfo {
    pub name: &'static str,
    pub unit: &'static str,
    pub kind: &'static str,
    pub group: &'static str,
    pub description: &'static str,
}

impl OutputInfo {
    fn of(o: &Output) -> Self {
        OutputInfo {
            name: o.name,
            unit: o.unit,
            kind: match o.kind {
                Kind::Real => "real",
                Kind::Integer => "integer",
                Kind::Boolean => "boolean",
                Kind::Mode => "mode",
            },
            group: match o.group {
                Group::Physical => "physical",
                Group::Dimensionless => "dimensionless",
                Group::Discrete => "discrete",
            },
            description: o.description,
        }
    }
}

/// The reply of the scenario queryable: what runs, and the schema of the state messages.
#[derive(Debug, Clone, Serialize)]
pub struct ScenarioMessage<'a> {
    pub schema_version: u32,
    pub scenario: &'a str,
    pub name: &'a str,
    pub description: Option<&'a str>,
    pub form: &'static str,
    /// The validated dimensionless parameters with the physical scales (angles in radians;
    /// `xi: null` means no Voellmy drag, JSON having no infinity).
    pub parameters: &'a avalanche_simsol::Parameters,
    pub options: &'a avalanche_simsol::Options,
    pub t_end: f64,
    pub output_dt: f64,
    pub time_scale_s: f64,
    pub t_end_s: f64,
    pub output_dt_s: f64,
    /// Number of state messages of the run.
    pub steps: u64,
    pub outputs: Vec<OutputInfo>,
}

impl<'a> ScenarioMessage<'a> {
    pub fn new(id: &'a str, s: &'a Scenario, steps: u64) -> Self {
        let ts = s.params.scales.time();
        ScenarioMessage {
            schema_version: SCHEMA_VERSION,
            scenario: id,
            name: &s.name,
            description: s.description.as_deref(),
            form: match s.form {
                Form::Physical => "physical",
                Form::Dimensionless => "dimensionless",
            },
            parameters: &s.params,
            options: &s.options,
            t_end: s.t_end,
            output_dt: s.output_dt,
            time_scale_s: ts,
            t_end_s: s.t_end * ts,
            output_dt_s: s.output_dt * ts,
            steps,
            outputs: OUTPUTS.iter().map(OutputInfo::of).collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use avalanche_simsol::simulation::{Mode, Simulation};

    fn record() -> Record {
        let s = Scenario::from_toml(
            "[dimensionless]\neps_x = 0.1\neps_xy = 1.0\nxi = 10.0\nzeta_deg = 40.0\nphi_deg = 35.0\ndelta_front_deg = 35.0\ndelta_rear_deg = 25.0\n[run]\nt_end = 1.0\noutput_dt = 0.1\n",
            "unit",
        )
        .unwrap();
        let mut sim = Simulation::new(s.params, s.options).unwrap();
        sim.advance_to(0.5).unwrap();
        Record::of(&sim)
    }

    #[test]
    fn no_output_is_named_like_an_envelope_key() {
        for o in OUTPUTS {
            assert!(!ENVELOPE_KEYS.contains(&o.name), "output `{}` collides with the envelope", o.name);
        }
    }

    #[test]
    fn state_message_has_the_envelope_then_every_output_in_table_order() {
        let r = record();
        let bytes = Format::Json.encode(&StateMessage { scenario: "s1", seq: 7, record: &r }).unwrap();
        let text = String::from_utf8(bytes).unwrap();
        let v: serde_json::Map<String, serde_json::Value> = serde_json::from_str(&text).unwrap();
        let keys: Vec<&str> = v.keys().map(String::as_str).collect();
        let want: Vec<&str> = ENVELOPE_KEYS.iter().copied().chain(OUTPUTS.iter().map(|o| o.name)).collect();
        assert_eq!(keys.len(), want.len());
        // serde_json's map is sorted; the text keeps the table order.
        let mut at = 0;
        for k in &want {
            let pos = text[at..].find(&format!("\"{k}\":")).unwrap_or_else(|| panic!("{k} missing or out of order"));
            at += pos + 1;
        }
        assert_eq!(v["schema_version"], SCHEMA_VERSION);
        assert_eq!(v["scenario"], "s1");
        assert_eq!(v["seq"], 7);
        for o in OUTPUTS {
            let x = (o.value)(&r).number();
            match o.kind {
                Kind::Real => assert_eq!(v[o.name].as_f64().unwrap(), x, "{}", o.name),
                Kind::Integer => assert_eq!(v[o.name].as_i64().unwrap(), x as i64),
                Kind::Boolean => assert_eq!(v[o.name].as_bool().unwrap(), x != 0.0),
                Kind::Mode => assert_eq!(v[o.name].as_str().unwrap(), Mode::ALL[x as usize - 1].name()),
            }
        }
    }

    #[test]
    fn cbor_and_json_carry_the_same_values() {
        let r = record();
        let msg = StateMessage { scenario: "s1", seq: 3, record: &r };
        let j: serde_json::Value = serde_json::from_slice(&Format::Json.encode(&msg).unwrap()).unwrap();
        let c: serde_json::Value = ciborium::from_reader(&Format::Cbor.encode(&msg).unwrap()[..]).unwrap();
        assert_eq!(j, c);
    }

    #[test]
    fn status_messages_are_tagged() {
        let m = StatusMessage::new("s1", Status::Stopped { reason: "signal".into(), steps: 4 });
        let v: serde_json::Value = serde_json::from_slice(&Format::Json.encode(&m).unwrap()).unwrap();
        assert_eq!(
            v,
            serde_json::json!({"schema_version": 1, "scenario": "s1", "status": "stopped", "reason": "signal", "steps": 4})
        );
        let e =
            event_status(&Event { t: 2.0, kind: EventKind::XSwitch { from: Axis::Extend, to: Axis::Contract } }, 3.0);
        let v: serde_json::Value = serde_json::to_value(StatusMessage::new("s1", e)).unwrap();
        assert_eq!(v["status"], "event");
        assert_eq!(v["event"], "x_switch");
        assert_eq!(v["from"], "extend");
        assert_eq!(v["to"], "contract");
        assert_eq!(v["time"], 6.0);
        assert_eq!(v["t"], 2.0);
    }
}
