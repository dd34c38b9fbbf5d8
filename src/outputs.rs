//! THE table of outputs. The CSV header, the FMU's variables, `modelDescription.xml` and the
//! Zenoh payload are all built from [`OUTPUTS`]: adding an output is one line here.

use crate::continuous::Continuous;
use crate::field::stations::{StationValues, Stations};
use crate::model::{F, FD, G, GD, Scales, State, UC, XC};
use crate::simulation::{Mode, Simulation};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// A snapshot of everything an output is computed from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// Dimensionless time.
    pub t: f64,
    /// Dimensionless state `[x_c, u_c, g, g', f, f']`.
    pub y: State,
    pub mode: Mode,
    pub mode_y: Mode,
    pub valid: bool,
    pub events: u64,
    pub scales: Scales,
    /// The probes' and sections' values (zeros without [`Record::with_stations`]).
    pub stations: StationValues,
}

impl Record {
    pub fn of(sim: &Simulation) -> Self {
        Record {
            t: sim.t(),
            y: *sim.state(),
            mode: sim.mode(),
            mode_y: sim.mode_y(),
            valid: sim.validity().valid(),
            events: sim.event_counts().total(),
            scales: sim.params().scales,
            stations: StationValues::default(),
        }
    }

    /// The record of the continuous-time view `c` now.
    pub fn of_continuous(c: &Continuous) -> Self {
        Record {
            t: c.t(),
            y: *c.state(),
            mode: c.mode(),
            mode_y: c.mode_y(),
            valid: c.validity().valid(),
            events: c.event_counts().total(),
            scales: c.params().scales,
            stations: StationValues::default(),
        }
    }

    /// This record with the values of `stations` in its state.
    pub fn with_stations(self, stations: &Stations) -> Self {
        Record { stations: stations.values(&self.y), ..self }
    }
    fn vx(&self) -> f64 {
        self.scales.velocity_x()
    }
    fn vy(&self) -> f64 {
        self.scales.velocity_y()
    }
}

/// The type of an output.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
    Boolean,
    /// One of the [`Mode`]s.
    Mode,
}

impl Kind {
    /// The kind's name in the tables the faces publish: `real`, `integer`, `boolean`, `mode`.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Real => "real",
            Kind::Integer => "integer",
            Kind::Boolean => "boolean",
            Kind::Mode => "mode",
        }
    }
}

/// An output's value, typed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i64),
    Boolean(bool),
    Mode(Mode),
}

impl Value {
    /// As a number: a real as it is, an integer or a boolean (0/1) as a real, a mode as its
    /// 1-based code (the FMU's Enumeration value).
    pub fn number(self) -> f64 {
        match self {
            Value::Real(v) => v,
            Value::Integer(v) => v as f64,
            Value::Boolean(v) => v as i32 as f64,
            Value::Mode(m) => m.code() as f64,
        }
    }

    /// Whether the value may leave as a result (a real must be finite).
    pub fn is_finite(self) -> bool {
        !matches!(self, Value::Real(v) if !v.is_finite())
    }
}

/// Physical (SI) or dimensionless, discrete, or the values at a probe or a section slot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    Physical,
    Dimensionless,
    Discrete,
    Probe,
    Section,
}

impl Group {
    /// The group's name in the tables the faces publish: `physical`, `dimensionless`, `discrete`.
    pub fn name(self) -> &'static str {
        match self {
            Group::Physical => "physical",
            Group::Dimensionless => "dimensionless",
            Group::Discrete => "discrete",
            Group::Probe => "probe",
            Group::Section => "section",
        }
    }

    /// Whether a run's physical CSV has the group's outputs (the probes and sections have a CSV
    /// of their own, `avalanche-simsol probe`).
    pub fn in_run_csv(self) -> bool {
        matches!(self, Group::Physical | Group::Discrete)
    }
}

/// One output.
#[derive(Debug, Clone, Copy)]
pub struct Output {
    /// Name in CSV headers, FMU variables and payloads.
    pub name: &'static str,
    /// SI unit (as in modelDescription.xml), "1" for dimensionless, "" for discrete.
    pub unit: &'static str,
    pub description: &'static str,
    pub kind: Kind,
    pub group: Group,
    /// The column header in the dimensionless CSV (`t,x_c,u_c,g,g_dot,f,f_dot,mode`), if the
    /// output is one of its columns.
    pub dimensionless_column: Option<&'static str>,
    /// The probe or section slot of a [`Group::Probe`] or [`Group::Section`] output.
    pub slot: Option<usize>,
    pub value: fn(&Record) -> Value,
}

macro_rules! out {
    ($name:literal, $unit:literal, $group:ident, $kind:ident, $col:expr, $desc:literal, $f:expr) => {
        Output {
            name: $name,
            unit: $unit,
            description: $desc,
            kind: Kind::$kind,
            group: Group::$group,
            dimensionless_column: $col,
            slot: None,
            value: $f,
        }
    };
}

/// A row of a probe or section slot: `probe_K_NAME` / `section_K_NAME`, described as `$desc` the
/// slot, with `$note` (what it holds outside the flow, and in a slot not in use) in parentheses.
macro_rules! slot {
    (
        $group:ident, $prefix:literal, $k:literal, $name:literal, $unit:literal, $kind:ident,
        $desc:literal, $note:literal, $f:expr
    ) => {
        Output {
            name: concat!($prefix, "_", $k, "_", $name),
            unit: $unit,
            description: concat!($desc, " ", $prefix, " ", $k, " (", $note, ")"),
            kind: Kind::$kind,
            group: Group::$group,
            dimensionless_column: None,
            slot: Some($k),
            value: $f,
        }
    };
}

/// The table: the rows given, then each probe slot's rows, then each section slot's.
macro_rules! table {
    ([$($row:expr),* $(,)?], probes [$($p:literal),*], sections [$($s:literal),*]) => {
        &[
            $($row,)*
            $(
                slot!(Probe, "probe", $p, "depth", "m", Real, "depth at",
                    "0 outside the footprint and while the slot is not in use",
                    |r| real(r.stations.probes[$p].depth_m)),
                slot!(Probe, "probe", $p, "u", "m/s", Real, "down-slope velocity at",
                    "0 outside the footprint and while the slot is not in use",
                    |r| real(r.stations.probes[$p].u_m_per_s)),
                slot!(Probe, "probe", $p, "v", "m/s", Real, "cross-slope velocity at",
                    "0 outside the footprint and while the slot is not in use",
                    |r| real(r.stations.probes[$p].v_m_per_s)),
                slot!(Probe, "probe", $p, "speed", "m/s", Real, "flow speed |u| at",
                    "0 outside the footprint and while the slot is not in use",
                    |r| real(r.stations.probes[$p].speed_m_per_s)),
                slot!(Probe, "probe", $p, "pressure", "Pa", Real, "dynamic pressure rho |u|^2 at",
                    "0 outside the footprint and while the slot is not in use",
                    |r| real(r.stations.probes[$p].pressure_pa)),
                slot!(Probe, "probe", $p, "arrived", "", Boolean, "the margin has reached",
                    "false while the slot is not in use",
                    |r| Value::Boolean(r.stations.probes[$p].arrived)),
                slot!(Probe, "probe", $p, "arrival_time", "s", Real, "time the margin reached",
                    "-1 until then and while the slot is not in use",
                    |r| real(r.stations.probes[$p].arrival_s)),
            )*
            $(
                slot!(Section, "section", $s, "flux", "m3/s", Real, "volume flux through",
                    "0 while the slot is not in use",
                    |r| real(r.stations.sections[$s].flux_m3_per_s)),
                slot!(Section, "section", $s, "volume", "m3", Real, "volume passed since the start through",
                    "0 while the slot is not in use",
                    |r| real(r.stations.sections[$s].volume_m3)),
            )*
        ]
    };
}

fn real(v: f64) -> Value {
    Value::Real(v)
}

/// Every output: physical, dimensionless, discrete, then the probe and section slots
/// ([`crate::field::stations`]; the slot lists below are [`crate::field::stations::PROBES`] and
/// [`crate::field::stations::SECTIONS`] long, as a test checks).
pub const OUTPUTS: &[Output] = table!([
    out!("time", "s", Physical, Real, None, "time since release", |r| real(r.t * r.scales.time())),
    out!("x_c", "m", Physical, Real, None, "centre-of-mass position down-slope", |r| real(r.y[XC] * r.scales.length_x)),
    out!("u_c", "m/s", Physical, Real, None, "centre-of-mass speed down-slope", |r| real(r.y[UC] * r.vx())),
    out!("semi_length", "m", Physical, Real, None, "down-slope semi-axis g L_x", |r| real(r.y[G] * r.scales.length_x)),
    out!("semi_length_rate", "m/s", Physical, Real, None, "rate of the down-slope semi-axis", |r| real(
        r.y[GD] * r.vx()
    )),
    out!("semi_width", "m", Physical, Real, None, "cross-slope semi-axis f L_y", |r| real(r.y[F] * r.scales.length_y)),
    out!("semi_width_rate", "m/s", Physical, Real, None, "rate of the cross-slope semi-axis", |r| real(
        r.y[FD] * r.vy()
    )),
    out!("front", "m", Physical, Real, None, "front position (x_c + g) L_x", |r| real(
        (r.y[XC] + r.y[G]) * r.scales.length_x
    )),
    out!("rear", "m", Physical, Real, None, "rear position (x_c - g) L_x", |r| real(
        (r.y[XC] - r.y[G]) * r.scales.length_x
    )),
    out!("front_speed", "m/s", Physical, Real, None, "front speed (u_c + g')", |r| real((r.y[UC] + r.y[GD]) * r.vx())),
    out!("rear_speed", "m/s", Physical, Real, None, "rear speed (u_c - g')", |r| real((r.y[UC] - r.y[GD]) * r.vx())),
    out!("peak_depth", "m", Physical, Real, None, "depth at the centre H/(g f)", |r| real(
        r.scales.height / (r.y[G] * r.y[F])
    )),
    out!("footprint_area", "m2", Physical, Real, None, "area of the elliptic footprint pi g f L_x L_y", |r| {
        real(PI * r.y[G] * r.y[F] * r.scales.length_x * r.scales.length_y)
    }),
    out!("t", "1", Dimensionless, Real, Some("t"), "dimensionless time t/sqrt(L_x/g)", |r| real(r.t)),
    out!("x_c_dimless", "1", Dimensionless, Real, Some("x_c"), "dimensionless centre position", |r| real(r.y[XC])),
    out!("u_c_dimless", "1", Dimensionless, Real, Some("u_c"), "dimensionless centre speed", |r| real(r.y[UC])),
    out!("g", "1", Dimensionless, Real, Some("g"), "dimensionless down-slope semi-axis", |r| real(r.y[G])),
    out!("g_dot", "1", Dimensionless, Real, Some("g_dot"), "rate of g", |r| real(r.y[GD])),
    out!("f", "1", Dimensionless, Real, Some("f"), "dimensionless cross-slope semi-axis", |r| real(r.y[F])),
    out!("f_dot", "1", Dimensionless, Real, Some("f_dot"), "rate of f", |r| real(r.y[FD])),
    out!("mode", "", Discrete, Mode, Some("mode"), "down-slope mode: rest, extend, contract, stick, deposited", |r| {
        Value::Mode(r.mode)
    }),
    out!("mode_y", "", Discrete, Mode, None, "cross-slope mode: rest, extend, contract, stick, deposited", |r| {
        Value::Mode(r.mode_y)
    }),
    out!("moving", "", Discrete, Boolean, None, "the pile moves", |r| {
        Value::Boolean(r.mode != Mode::Rest && r.mode != Mode::Deposited)
    }),
    out!("valid", "", Discrete, Boolean, None, "the similarity assumptions hold now (docs/model.md section 7)", |r| {
        Value::Boolean(r.valid)
    }),
    out!("events", "", Discrete, Integer, None, "number of events so far (starts, switches, deposits)", |r| {
        Value::Integer(r.events as i64)
    }),
], probes [0, 1, 2, 3], sections [0, 1]);

impl Output {
    /// Whether the output has a value in `r`: every output but the probe and section slots not in
    /// use there.
    pub fn applies(&self, r: &Record) -> bool {
        self.applies_with(r.stations.used)
    }

    /// Whether the output has a value when the first `probes` probe slots and the first
    /// `sections` section slots are in use.
    pub fn applies_with(&self, (probes, sections): (usize, usize)) -> bool {
        match (self.group, self.slot) {
            (Group::Probe, Some(k)) => k < probes,
            (Group::Section, Some(k)) => k < sections,
            _ => true,
        }
    }
}

/// The output named `name`.
pub fn output(name: &str) -> Option<&'static Output> {
    OUTPUTS.iter().find(|o| o.name == name)
}

/// A CSV column header with its unit: `x_c_m`, `u_c_m_per_s`, `footprint_area_m2`.
pub fn csv_header(o: &Output) -> String {
    match o.unit {
        "" | "1" => o.name.to_string(),
        u => format!("{}_{}", o.name, u.replace('/', "_per_")),
    }
}

/// Formats a value for CSV (a mode by its name).
pub fn csv_value(v: Value) -> String {
    match v {
        Value::Mode(m) => m.name().to_string(),
        Value::Boolean(b) => format!("{}", b as i32),
        Value::Integer(i) => format!("{i}"),
        Value::Real(x) => format!("{x:.15e}"),
    }
}

/// The outputs of the dimensionless CSV with their headers, in table order.
pub fn dimensionless_columns() -> impl Iterator<Item = (&'static str, &'static Output)> {
    OUTPUTS.iter().filter_map(|o| o.dimensionless_column.map(|h| (h, o)))
}

/// The columns of a run's CSV with their headers, in table order: the dimensionless columns
/// `t,x_c,u_c,g,g_dot,f,f_dot,mode`, or every output but the dimensionless ones, headed with their
/// units (`x_c_m`, `u_c_m_per_s`, …).
pub fn csv_columns(dimensionless: bool) -> Vec<(String, &'static Output)> {
    if dimensionless {
        dimensionless_columns().map(|(h, o)| (h.to_string(), o)).collect()
    } else {
        OUTPUTS.iter().filter(|o| o.group.in_run_csv()).map(|o| (csv_header(o), o)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_dimensionless_columns_are_exactly_the_papers() {
        let h: Vec<&str> = dimensionless_columns().map(|(h, _)| h).collect();
        assert_eq!(h.join(","), "t,x_c,u_c,g,g_dot,f,f_dot,mode");
    }

    #[test]
    fn every_value_has_the_kind_its_output_declares() {
        let s = crate::scenario::Scenario::from_toml(
            "[dimensionless]\neps_x = 0.5\neps_xy = 1.0\nxi = 10.0\nzeta_deg = 40.0\nphi_deg = 35.0\n\
             delta_front_deg = 35.0\ndelta_rear_deg = 25.0\n[run]\nt_end = 1.0\noutput_dt = 0.1\n",
            "t",
        )
        .unwrap();
        let mut sim = Simulation::new(s.params, s.options).unwrap();
        sim.advance_to(0.7).unwrap();
        let r = Record::of(&sim);
        for o in OUTPUTS {
            let ok = matches!(
                ((o.value)(&r), o.kind),
                (Value::Real(_), Kind::Real)
                    | (Value::Integer(_), Kind::Integer)
                    | (Value::Boolean(_), Kind::Boolean)
                    | (Value::Mode(_), Kind::Mode)
            );
            assert!(ok, "{}", o.name);
        }
    }

    #[test]
    fn every_continuous_state_is_the_output_the_table_names() {
        let p = crate::model::Parameters::from_dimensionless(&crate::model::DimensionlessInputs::FIG4).unwrap();
        let mut sim = Simulation::new(p, crate::simulation::Options::default()).unwrap();
        sim.advance_to(2.0).unwrap();
        let c = Continuous::from_simulation(&sim);
        let r = Record::of_continuous(&c);
        for s in crate::continuous::STATES {
            let o = output(s.output).unwrap_or_else(|| panic!("no output {}", s.output));
            assert_eq!((o.value)(&r).number(), c.state()[s.index], "{}", s.output);
        }
    }
}
