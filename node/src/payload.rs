//! The messages the node publishes, serialized with serde as JSON or CBOR.
//!
//! Every message is a type of this module written for the wire: the core's structs and enums are
//! copied field by field (exhaustive destructuring and matches), so that a rename or a new field
//! in the core is a compile error here instead of a silent change of the public schema. The names
//! of modes, events, output kinds and groups are the core's one name of each (every face writes
//! them alike), pinned by a test here. The one deliberate exception is the output table: a state
//! message is the envelope (`schema_version`, `scenario`, `seq`) followed by one entry per output
//! of [`OUTPUTS`] that applies to the run (the probe and section slots in use), in table order, so
//! that adding an output to the table adds it here with no edit.
//!
//! [`schema`] is the JSON Schema of every message, generated from these types (their doc comments
//! are its descriptions) and from the output table; `node/messages.schema.json` is its output,
//! checked by a test.

use avalanche_simsol::field::Units;
use avalanche_simsol::model::Axis;
use avalanche_simsol::model::{Scales, Tunables};
use avalanche_simsol::outputs::{self, OUTPUTS, Output, Record};
use avalanche_simsol::outputs::{Group, Kind};
use avalanche_simsol::scenario::{Form, Scenario};
use avalanche_simsol::simulation::{Event, EventKind, Mode, Model};
use avalanche_simsol::solver::{Method, Tolerances};
use avalanche_simsol::{Options, Parameters};
use schemars::generate::SchemaSettings;
use schemars::{JsonSchema, Schema, SchemaGenerator, json_schema};
use serde::Serialize;
use serde::ser::{SerializeMap, Serializer};
use serde_json::Value as Json;
use std::borrow::Cow;
use zenoh::bytes::Encoding;

/// Version of every message schema (state, status, scenario) and of the key layout. Bumped on
/// any change a subscriber could notice other than an output added to the table.
pub const SCHEMA_VERSION: u32 = 4;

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

/// A state sample: the envelope, then every output of the table that applies to it by name.
pub struct StateMessage<'a> {
    pub scenario: &'a str,
    pub seq: u64,
    pub record: &'a Record,
}

impl Serialize for StateMessage<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let outputs = || OUTPUTS.iter().filter(|o| o.applies(self.record));
        let mut m = s.serialize_map(Some(ENVELOPE_KEYS.len() + outputs().count()))?;
        m.serialize_entry("schema_version", &SCHEMA_VERSION)?;
        m.serialize_entry("scenario", self.scenario)?;
        m.serialize_entry("seq", &self.seq)?;
        for o in outputs() {
            m.serialize_entry(o.name, &value(o, self.record))?;
        }
        m.end()
    }
}

/// What the other end of a connection of the node's session is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Whatami {
    Router,
    Peer,
}

impl std::fmt::Display for Whatami {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Whatami::Router => "router",
            Whatami::Peer => "peer",
        })
    }
}

/// A connection of the node's session (to a router or a peer) that closed.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct LinkLoss {
    /// The Zenoh id of the router or peer.
    pub zid: String,
    pub whatami: Whatami,
    /// States published when the node saw the connection gone (the next state's `seq`).
    pub published: u64,
}

/// A lifecycle message on the status key.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[serde(tag = "status", rename_all = "lowercase")]
pub enum Status {
    /// The run begins; `steps` states will follow; the history keeps the last `history` of them.
    Started {
        /// The node's version: the workspace version, as `avalanche-node --version` and
        /// `avalanche_simsol.__version__` report it.
        version: &'static str,
        /// States the run will publish.
        steps: u64,
        /// End time of the run [s].
        t_end_s: f64,
        /// Output step [s].
        output_dt_s: f64,
        /// The `--pace` factor (0: as fast as possible).
        pace: f64,
        /// States the history keeps (the last ones).
        history: u64,
    },
    /// An event of the simulation (start, handover, mode switch, deposit, rear moving up-slope).
    Event {
        #[schemars(schema_with = "event_names")]
        event: &'static str,
        /// Deformation of the axis before and after, for the switches.
        #[serde(skip_serializing_if = "Option::is_none")]
        #[schemars(schema_with = "axis_names")]
        from: Option<&'static str>,
        #[serde(skip_serializing_if = "Option::is_none")]
        #[schemars(schema_with = "axis_names")]
        to: Option<&'static str>,
        /// Time of the event [s].
        time: f64,
        /// Time of the event, dimensionless.
        t: f64,
        /// The event as a sentence.
        text: String,
    },
    /// A connection came up after `lost` closed: states published meanwhile (before `published`)
    /// may be missing behind the lost connections; they are in the history.
    Reconnected { zid: String, whatami: Whatami, published: u64, lost: Vec<LinkLoss> },
    /// Every state was published; `steps` of them, the last with `seq = steps - 1`; `mode` is the
    /// final mode, `time` the end time [s].
    Finished {
        steps: u64,
        #[schemars(schema_with = "mode_names")]
        mode: &'static str,
        time: f64,
        link_losses: Vec<LinkLoss>,
    },
    /// The run could not go on; `steps` states were published before.
    Failed { reason: String, steps: u64, link_losses: Vec<LinkLoss> },
    /// Stopped by a signal (SIGINT or SIGTERM) after `steps` states.
    Stopped { reason: String, steps: u64, link_losses: Vec<LinkLoss> },
}

impl Status {
    /// Whether this is the last lifecycle message of a run.
    pub fn is_final(&self) -> bool {
        matches!(self, Status::Finished { .. } | Status::Failed { .. } | Status::Stopped { .. })
    }
}

/// A status message with its envelope.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct StatusMessage<'a> {
    #[schemars(schema_with = "schema_version")]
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

/// The status message of a simulation event; `time_scale` converts dimensionless time to seconds.
pub fn event_status(e: &Event, time_scale: f64) -> Status {
    let (from, to) = e.kind.modes().map_or((None, None), |(from, to)| (Some(from.name()), Some(to.name())));
    Status::Event { event: e.kind.name(), from, to, time: e.t * time_scale, t: e.t, text: e.to_string() }
}

/// One output as the scenario reply describes it.
#[derive(Debug, Clone, Serialize, JsonSchema)]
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
            kind: o.kind.name(),
            group: o.group.name(),
            description: o.description,
        }
    }
}

/// `None` for infinity (no drag, no step bound): `null` in JSON and CBOR alike.
fn finite(x: f64) -> Option<f64> {
    if x.is_infinite() { None } else { Some(x) }
}

/// The slope, bed friction and drag of the scenario reply (angles in radians).
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct TunablesInfo {
    pub zeta: f64,
    pub delta_front: f64,
    pub delta_rear: f64,
    /// `None` (`null`): no Voellmy drag.
    pub xi: Option<f64>,
}

/// The physical scales of the scenario reply (m, m, m, m/s²).
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct ScalesInfo {
    pub length_x: f64,
    pub length_y: f64,
    pub height: f64,
    pub gravity: f64,
}

/// The validated dimensionless parameters of the scenario reply (angles in radians).
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct ParametersInfo {
    pub eps_x: f64,
    pub eps_xy: f64,
    pub phi: f64,
    pub u0: f64,
    pub tunables: TunablesInfo,
    pub scales: ScalesInfo,
}

impl ParametersInfo {
    fn of(p: &Parameters) -> Self {
        let Parameters { eps_x, eps_xy, phi, u0, tunables, scales } = *p;
        let Tunables { zeta, delta_front, delta_rear, xi } = tunables;
        let Scales { length_x, length_y, height, gravity } = scales;
        ParametersInfo {
            eps_x,
            eps_xy,
            phi,
            u0,
            tunables: TunablesInfo { zeta, delta_front, delta_rear, xi: finite(xi) },
            scales: ScalesInfo { length_x, length_y, height, gravity },
        }
    }
}

/// The tolerances and step limits of the scenario reply (dimensionless time).
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct TolerancesInfo {
    pub rtol: f64,
    pub atol: f64,
    pub h_fixed: f64,
    /// `None` (`null`): no bound on the step.
    pub h_max: Option<f64>,
}

/// The numerical options of the scenario reply.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct OptionsInfo {
    pub method: &'static str,
    pub tol: TolerancesInfo,
    pub model: &'static str,
    /// Most integrator steps one call of the simulation may take.
    pub max_steps: u64,
}

impl OptionsInfo {
    fn of(o: &Options) -> Self {
        let Options { method, tol, model, max_steps } = *o;
        let Tolerances { rtol, atol, h_fixed, h_max } = tol;
        OptionsInfo {
            method: match method {
                Method::Rk4 => "rk4",
                Method::Dopri5 => "dopri5",
                Method::Dop853 => "dop853",
                Method::Rodas4 => "rodas4",
                Method::Auto => "auto",
            },
            tol: TolerancesInfo { rtol, atol, h_fixed, h_max: finite(h_max) },
            model: match model {
                Model::Spreading => "spreading",
                Model::Rigid => "rigid",
            },
            max_steps,
        }
    }
}

/// The reply of the scenario queryable: what runs, and the schema of the state messages.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct ScenarioMessage<'a> {
    #[schemars(schema_with = "schema_version")]
    pub schema_version: u32,
    pub scenario: &'a str,
    pub name: &'a str,
    pub description: Option<&'a str>,
    pub form: &'static str,
    pub parameters: ParametersInfo,
    pub options: OptionsInfo,
    pub t_end: f64,
    pub output_dt: f64,
    pub time_scale_s: f64,
    pub t_end_s: f64,
    pub output_dt_s: f64,
    /// Number of state messages of the run.
    pub steps: u64,
    /// Number of states the history keeps (the last ones).
    pub history: u64,
    /// Flow density of the probes' dynamic pressure [kg/m³].
    pub density_kg_per_m3: f64,
    /// The probes (`probe_K_…` in the states, K their position here) and sections
    /// (`section_K_…`).
    pub probes: Vec<ProbeInfo>,
    pub sections: Vec<SectionInfo>,
    /// The outputs a state carries, in its order.
    pub outputs: Vec<OutputInfo>,
}

/// A probe as the scenario reply describes it: its name and position from the release centre.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct ProbeInfo {
    pub name: String,
    pub x_m: f64,
    pub y_m: f64,
}

/// A section as the scenario reply describes it.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct SectionInfo {
    pub name: String,
    pub x_m: f64,
}

impl<'a> ScenarioMessage<'a> {
    pub fn new(id: &'a str, s: &'a Scenario, steps: u64, history: u64) -> Self {
        let ts = s.params.scales.time();
        let units = Units::new(s.params.scales, s.density);
        ScenarioMessage {
            schema_version: SCHEMA_VERSION,
            scenario: id,
            name: &s.name,
            description: s.description.as_deref(),
            form: match s.form {
                Form::Physical => "physical",
                Form::Dimensionless => "dimensionless",
            },
            parameters: ParametersInfo::of(&s.params),
            options: OptionsInfo::of(&s.options),
            t_end: s.t_end,
            output_dt: s.output_dt,
            time_scale_s: ts,
            t_end_s: s.t_end * ts,
            output_dt_s: s.output_dt * ts,
            steps,
            history,
            density_kg_per_m3: s.density,
            probes: s
                .field
                .probes
                .iter()
                .map(|p| ProbeInfo {
                    name: p.name.clone(),
                    x_m: units.x_m(p.x.x(&units)),
                    y_m: units.y_m(p.y.y(&units)),
                })
                .collect(),
            sections: s
                .field
                .sections
                .iter()
                .map(|c| SectionInfo { name: c.name.clone(), x_m: units.x_m(c.x.x(&units)) })
                .collect(),
            outputs: OUTPUTS
                .iter()
                .filter(|o| o.applies_with((s.field.probes.len(), s.field.sections.len())))
                .map(OutputInfo::of)
                .collect(),
        }
    }
}

/// `{"const": SCHEMA_VERSION}`.
fn schema_version(_: &mut SchemaGenerator) -> Schema {
    json_schema!({ "type": "integer", "const": SCHEMA_VERSION })
}

fn names(names: impl IntoIterator<Item = &'static str>) -> Schema {
    json_schema!({ "type": "string", "enum": names.into_iter().collect::<Vec<_>>() })
}

/// The modes, by the core's names.
fn mode_names(_: &mut SchemaGenerator) -> Schema {
    names(Mode::ALL.map(Mode::name))
}

/// Every deformation of an axis.
const AXES: [Axis; 3] = [Axis::Extend, Axis::Contract, Axis::Stick];

/// Every kind of event, one of each.
const EVENT_KINDS: [EventKind; 6] = [
    EventKind::Start,
    EventKind::Handover,
    EventKind::XSwitch { from: Axis::Extend, to: Axis::Contract },
    EventKind::YSwitch { from: Axis::Extend, to: Axis::Contract },
    EventKind::Deposit,
    EventKind::RearUpslope,
];

/// An axis's deformations, by the core's names (the match makes a new one a compile error here).
fn axis_names(_: &mut SchemaGenerator) -> Schema {
    for a in AXES {
        match a {
            Axis::Extend | Axis::Contract | Axis::Stick => {}
        }
    }
    names(AXES.map(Axis::name))
}

/// The events, by the core's names (the match makes a new kind a compile error here).
fn event_names(_: &mut SchemaGenerator) -> Schema {
    for k in EVENT_KINDS {
        match k {
            EventKind::Start
            | EventKind::Handover
            | EventKind::XSwitch { .. }
            | EventKind::YSwitch { .. }
            | EventKind::Deposit
            | EventKind::RearUpslope => {}
        }
    }
    names(EVENT_KINDS.map(EventKind::name))
}

/// The schema of one output's value.
fn output_schema(o: &Output) -> Json {
    let mut v = match o.kind {
        // JSON has no infinity: a non-finite value is `null` there.
        Kind::Real => json_schema!({ "type": ["number", "null"] }),
        Kind::Integer => json_schema!({ "type": "integer" }),
        Kind::Boolean => json_schema!({ "type": "boolean" }),
        Kind::Mode => names(Mode::ALL.map(Mode::name)),
    };
    let unit = if o.unit.is_empty() { String::new() } else { format!(" [{}]", o.unit) };
    v.insert("description".into(), Json::String(format!("{}{unit}", o.description)));
    v.to_value()
}

/// The state message: the envelope, then the outputs of the table. The probe and section outputs
/// of every slot are listed, not required: a state carries those of the slots in use (the
/// scenario reply lists them).
impl JsonSchema for StateMessage<'_> {
    fn schema_name() -> Cow<'static, str> {
        "StateMessage".into()
    }

    fn json_schema(g: &mut SchemaGenerator) -> Schema {
        let mut properties = serde_json::Map::new();
        properties.insert("schema_version".into(), schema_version(g).to_value());
        properties.insert(
            "scenario".into(),
            serde_json::json!({ "type": "string", "description": "The scenario id (the key's <id>)." }),
        );
        properties.insert(
            "seq".into(),
            serde_json::json!({
                "type": "integer",
                "minimum": 0,
                "description": "The state's number: 0, 1, 2, ... without gaps."
            }),
        );
        let mut required: Vec<&str> = ENVELOPE_KEYS.to_vec();
        let every = (avalanche_simsol::field::stations::PROBES, avalanche_simsol::field::stations::SECTIONS);
        for o in OUTPUTS.iter().filter(|o| o.applies_with(every)) {
            properties.insert(o.name.into(), output_schema(o));
            if !matches!(o.group, Group::Probe | Group::Section) {
                required.push(o.name);
            }
        }
        json_schema!({
            "description": "A state on <prefix>/<id>/state, and each reply of <prefix>/<id>/history/*.",
            "type": "object",
            "properties": properties,
            "required": required,
            "additionalProperties": false
        })
    }
}

/// The JSON Schema (draft 2020-12) of every message of the node: a state, a status, the scenario
/// reply (each under `$defs`, the document any one of them). CBOR payloads carry the same values.
pub fn schema() -> Json {
    let mut g = SchemaGenerator::new(SchemaSettings::draft2020_12().for_serialize());
    let one_of: Vec<Json> =
        [g.subschema_for::<StateMessage>(), g.subschema_for::<StatusMessage>(), g.subschema_for::<ScenarioMessage>()]
            .into_iter()
            .map(Schema::to_value)
            .collect();
    serde_json::json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": format!("avalanche-node messages, schema_version {SCHEMA_VERSION}"),
        "description": "What avalanche-node publishes: StateMessage on <prefix>/<id>/state (and the history's \
    replies), StatusMessage on <prefix>/<id>/status, ScenarioMessage as the reply of <prefix>/<id>/scenario. \
    Generated from the node's wire types (node/src/payload.rs); see node/README.md.",
        "oneOf": one_of,
        "$defs": g.take_definitions(true),
    })
}

/// The checked-in output of [`schema`], relative to the node crate.
pub const SCHEMA_FILE: &str = "messages.schema.json";

#[cfg(test)]
mod tests {
    use super::*;
    use avalanche_simsol::model::Axis;
    use avalanche_simsol::outputs::{Group, Kind};
    use avalanche_simsol::simulation::{EventKind, Mode, Simulation};

    /// The names the schema publishes come from the core's one name of each mode, event, output
    /// kind and group; this pins them, so that a rename in the core fails here instead of changing
    /// the wire silently.
    #[test]
    fn the_wire_spells_modes_events_kinds_and_groups_as_schema_4_does() {
        let modes: Vec<&str> = Mode::ALL.iter().map(|m| m.name()).collect();
        assert_eq!(modes, ["rest", "extend", "contract", "stick", "deposited"]);
        let events: Vec<&str> = EVENT_KINDS.iter().map(|k| k.name()).collect();
        assert_eq!(events, ["start", "handover", "x_switch", "y_switch", "deposit", "rear_upslope"]);
        let axes: Vec<&str> = AXES.iter().map(|a| a.name()).collect();
        assert_eq!(axes, ["extend", "contract", "stick"]);
        let kinds: Vec<&str> =
            [Kind::Real, Kind::Integer, Kind::Boolean, Kind::Mode].iter().map(|k| k.name()).collect();
        assert_eq!(kinds, ["real", "integer", "boolean", "mode"]);
        let groups = [Group::Physical, Group::Dimensionless, Group::Discrete, Group::Probe, Group::Section];
        let groups: Vec<&str> = groups.iter().map(|g| g.name()).collect();
        assert_eq!(groups, ["physical", "dimensionless", "discrete", "probe", "section"]);
    }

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

    /// A state of the Fig. 4 case at t = 1 with two probes (one reached, one not) and a
    /// section.
    fn record_with_stations() -> Record {
        let s = Scenario::from_toml(
            "[dimensionless]\neps_x = 0.5\neps_xy = 1.0\nxi = 10.0\nzeta_deg = 40.0\nphi_deg = 35.0\n\
             delta_front_deg = 35.0\ndelta_rear_deg = 25.0\n[run]\nt_end = 1.0\noutput_dt = 0.1\n\
             [[probe]]\nname = \"a\"\nx = 1.2\ny = 0.0\n[[probe]]\nname = \"b\"\nx = 9.0\ny = 0.0\n\
             [[section]]\nname = \"s\"\nx = 0.5\n",
            "unit",
        )
        .unwrap();
        let mut sim = Simulation::new(s.params, s.options).unwrap();
        let mut st = avalanche_simsol::runner::stations_of(&s, &sim).unwrap();
        st.advance(&mut sim, 1.0, &mut |_| {}, &avalanche_simsol::simulation::Budget::default()).unwrap();
        Record::of(&sim).with_stations(&st)
    }

    #[test]
    fn state_message_has_the_envelope_then_every_output_in_table_order() {
        for r in [record(), record_with_stations()] {
            state_message_holds(&r);
        }
        let r = record_with_stations();
        assert!(r.stations.probes[0].arrived && !r.stations.probes[1].arrived);
        let v: serde_json::Value =
            serde_json::from_slice(&Format::Json.encode(&StateMessage { scenario: "s1", seq: 0, record: &r }).unwrap())
                .unwrap();
        for (k, present) in [("probe_1_depth", true), ("probe_2_depth", false), ("section_0_volume", true)] {
            assert_eq!(v.get(k).is_some(), present, "{k}");
        }
        assert!(v["probe_0_arrived"].as_bool().unwrap() && v["probe_0_depth"].as_f64().unwrap() > 0.0);
        assert_eq!(v["probe_1_arrival_time"], -1.0);
    }

    fn state_message_holds(r: &Record) {
        let r = *r;
        let bytes = Format::Json.encode(&StateMessage { scenario: "s1", seq: 7, record: &r }).unwrap();
        let text = String::from_utf8(bytes).unwrap();
        let v: serde_json::Map<String, serde_json::Value> = serde_json::from_str(&text).unwrap();
        let keys: Vec<&str> = v.keys().map(String::as_str).collect();
        let applies = || OUTPUTS.iter().filter(|o| o.applies(&r));
        let want: Vec<&str> = ENVELOPE_KEYS.iter().copied().chain(applies().map(|o| o.name)).collect();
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
        for o in applies() {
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

    fn json(m: &impl Serialize) -> String {
        String::from_utf8(Format::Json.encode(m).unwrap()).unwrap()
    }

    #[test]
    fn status_messages_have_the_documented_layout() {
        let loss = || vec![LinkLoss { zid: "ab12".into(), whatami: Whatami::Router, published: 30 }];
        let cases = [
            (
                Status::Started {
                    version: "0.1.0",
                    steps: 121,
                    t_end_s: 60.0,
                    output_dt_s: 0.5,
                    pace: 0.0,
                    history: 100000,
                },
                r#"{"schema_version":4,"scenario":"s1","status":"started","version":"0.1.0","steps":121,"t_end_s":60.0,"output_dt_s":0.5,"pace":0.0,"history":100000}"#,
            ),
            (
                Status::Reconnected { zid: "cd34".into(), whatami: Whatami::Router, published: 57, lost: loss() },
                r#"{"schema_version":4,"scenario":"s1","status":"reconnected","zid":"cd34","whatami":"router","published":57,"lost":[{"zid":"ab12","whatami":"router","published":30}]}"#,
            ),
            (
                Status::Finished { steps: 121, mode: "stick", time: 60.0, link_losses: loss() },
                r#"{"schema_version":4,"scenario":"s1","status":"finished","steps":121,"mode":"stick","time":60.0,"link_losses":[{"zid":"ab12","whatami":"router","published":30}]}"#,
            ),
            (
                Status::Failed { reason: "why".into(), steps: 3, link_losses: vec![] },
                r#"{"schema_version":4,"scenario":"s1","status":"failed","reason":"why","steps":3,"link_losses":[]}"#,
            ),
            (
                Status::Stopped { reason: "signal".into(), steps: 4, link_losses: vec![] },
                r#"{"schema_version":4,"scenario":"s1","status":"stopped","reason":"signal","steps":4,"link_losses":[]}"#,
            ),
        ];
        for (status, want) in cases {
            assert_eq!(json(&StatusMessage::new("s1", status)), want);
        }
        let e =
            event_status(&Event { t: 2.0, kind: EventKind::XSwitch { from: Axis::Extend, to: Axis::Contract } }, 3.0);
        assert_eq!(
            json(&StatusMessage::new("s1", e)),
            r#"{"schema_version":4,"scenario":"s1","status":"event","event":"x_switch","from":"extend","to":"contract","time":6.0,"t":2.0,"text":"t = 2.000000000000: down-slope extend -> contract"}"#
        );
    }

    #[test]
    fn the_scenario_message_has_the_documented_layout() {
        let s = Scenario::from_toml(
            "name = \"golden\"\ndescription = \"layout guard\"\n[dimensionless]\neps_x = 0.5\neps_xy = 1.0\nxi = \"inf\"\nzeta_deg = 30.0\nphi_deg = 30.0\ndelta_front_deg = 30.0\ndelta_rear_deg = 30.0\n[run]\nt_end = 1.0\noutput_dt = 0.5\n",
            "unit",
        )
        .unwrap();
        let text = json(&ScenarioMessage::new("g", &s, 3, 10));
        let outputs = OUTPUTS.iter().filter(|o| o.applies_with((0, 0))).map(OutputInfo::of).collect::<Vec<_>>();
        let outputs = serde_json::to_string(&outputs).unwrap();
        let a = 30f64.to_radians();
        let ts = s.params.scales.time();
        let want = format!(
            r#"{{"schema_version":4,"scenario":"g","name":"golden","description":"layout guard","form":"dimensionless","parameters":{{"eps_x":0.5,"eps_xy":1.0,"phi":{a:?},"u0":0.0,"tunables":{{"zeta":{a:?},"delta_front":{a:?},"delta_rear":{a:?},"xi":null}},"scales":{{"length_x":1.0,"length_y":1.0,"height":0.5,"gravity":9.81}}}},"options":{{"method":"dopri5","tol":{{"rtol":1e-8,"atol":1e-10,"h_fixed":0.01,"h_max":null}},"model":"spreading","max_steps":1000000}},"t_end":1.0,"output_dt":0.5,"time_scale_s":{ts:?},"t_end_s":{ts:?},"output_dt_s":{:?},"steps":3,"history":10,"density_kg_per_m3":200.0,"probes":[],"sections":[],"outputs":{outputs}}}"#,
            0.5 * ts
        );
        assert_eq!(text, want);
        // The same in CBOR: `null` for the infinities too.
        let c: serde_json::Value =
            ciborium::from_reader(&Format::Cbor.encode(&ScenarioMessage::new("g", &s, 3, 10)).unwrap()[..]).unwrap();
        assert_eq!(c, serde_json::from_str::<serde_json::Value>(&text).unwrap());
    }

    #[test]
    fn the_scenario_message_lists_the_probes_and_sections_and_only_their_outputs() {
        let s = Scenario::from_file(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/physical_dam.toml"),
        )
        .unwrap();
        let v: serde_json::Value = serde_json::from_str(&json(&ScenarioMessage::new("dam", &s, 161, 10))).unwrap();
        assert_eq!(v["density_kg_per_m3"], 300.0);
        assert_eq!(
            v["probes"],
            serde_json::json!([{"name": "dam", "x_m": 800.0, "y_m": 0.0}, {"name": "dam_east_60m", "x_m": 800.0, "y_m": 60.0}])
        );
        assert_eq!(v["sections"], serde_json::json!([{"name": "dam_line", "x_m": 800.0}]));
        let names: Vec<&str> = v["outputs"].as_array().unwrap().iter().map(|o| o["name"].as_str().unwrap()).collect();
        assert!(names.contains(&"probe_1_pressure") && names.contains(&"section_0_flux"));
        assert!(!names.contains(&"probe_2_depth") && !names.contains(&"section_1_flux"));
        let pressure = v["outputs"].as_array().unwrap().iter().find(|o| o["name"] == "probe_0_pressure").unwrap();
        assert_eq!((pressure["unit"].as_str(), pressure["group"].as_str()), (Some("Pa"), Some("probe")));
    }
    /// The schema checked in beside the crate is what [`schema`] generates (write it anew with
    /// `AVALANCHE_NODE_WRITE_SCHEMA=1 cargo test -p avalanche-node --lib schema`).
    #[test]
    fn the_checked_in_schema_is_the_generators_output() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(SCHEMA_FILE);
        let text = serde_json::to_string_pretty(&schema()).unwrap() + "\n";
        if std::env::var_os("AVALANCHE_NODE_WRITE_SCHEMA").is_some() {
            std::fs::write(&path, &text).unwrap();
        }
        let file = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            file == text,
            "node/{SCHEMA_FILE} is not the output of payload::schema(): write it anew with \
             AVALANCHE_NODE_WRITE_SCHEMA=1 cargo test -p avalanche-node --lib schema"
        );
    }

    /// The schema describes what the types write: every key of every status and of the state and
    /// scenario messages is a property of its definition, and the required ones are there.
    #[test]
    fn the_schema_lists_every_key_the_messages_carry() {
        let s = schema();
        let defs = &s["$defs"];
        let keys = |v: &serde_json::Value| v.as_object().unwrap().keys().cloned().collect::<Vec<_>>();
        let r = record_with_stations();
        let state: serde_json::Value =
            serde_json::from_slice(&Format::Json.encode(&StateMessage { scenario: "s", seq: 1, record: &r }).unwrap())
                .unwrap();
        let props = &defs["StateMessage"]["properties"];
        for k in keys(&state) {
            assert!(props.get(&k).is_some(), "state key {k} not in the schema");
        }
        for k in defs["StateMessage"]["required"].as_array().unwrap() {
            assert!(state.get(k.as_str().unwrap()).is_some(), "{k} required but absent");
        }
        assert_eq!(props["mode"]["enum"], serde_json::json!(["rest", "extend", "contract", "stick", "deposited"]));
        assert_eq!(props["schema_version"]["const"], SCHEMA_VERSION);
        let text = serde_json::to_string(defs).unwrap();
        for word in ["x_switch", "rear_upslope", "\"router\"", "\"peer\"", "\"started\"", "\"reconnected\"", "version"]
        {
            assert!(text.contains(word), "{word} not in the schema");
        }
    }
}
