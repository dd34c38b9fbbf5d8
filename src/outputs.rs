//! THE table of outputs. The CSV header, the FMU's variables, `modelDescription.xml` and the
//! Zenoh payload are all built from [`OUTPUTS`]: adding an output is one line here.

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
        }
    }
    fn vx(&self) -> f64 {
        self.scales.velocity_x()
    }
    fn vy(&self) -> f64 {
        self.scales.velocity_y()
    }
}

/// The type of an output as an FMU sees it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
    Boolean,
    /// An enumeration of [`Mode`] values (1-based codes).
    Mode,
}

/// Physical (SI) or dimensionless.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    Physical,
    Dimensionless,
    Discrete,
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
    pub value: fn(&Record) -> f64,
}

macro_rules! out {
    ($name:literal, $unit:literal, $group:ident, $kind:ident, $desc:literal, $f:expr) => {
        Output { name: $name, unit: $unit, description: $desc, kind: Kind::$kind, group: Group::$group, value: $f }
    };
}

/// Every output, physical first.
pub const OUTPUTS: &[Output] = &[
    out!("time", "s", Physical, Real, "time since release", |r| r.t * r.scales.time()),
    out!("x_c", "m", Physical, Real, "centre-of-mass position down-slope", |r| r.y[XC] * r.scales.length_x),
    out!("u_c", "m/s", Physical, Real, "centre-of-mass speed down-slope", |r| r.y[UC] * r.vx()),
    out!("semi_length", "m", Physical, Real, "down-slope semi-axis g L_x", |r| r.y[G] * r.scales.length_x),
    out!("semi_length_rate", "m/s", Physical, Real, "rate of the down-slope semi-axis", |r| r.y[GD] * r.vx()),
    out!("semi_width", "m", Physical, Real, "cross-slope semi-axis f L_y", |r| r.y[F] * r.scales.length_y),
    out!("semi_width_rate", "m/s", Physical, Real, "rate of the cross-slope semi-axis", |r| r.y[FD] * r.vy()),
    out!("front", "m", Physical, Real, "front position (x_c + g) L_x", |r| (r.y[XC] + r.y[G]) * r.scales.length_x),
    out!("rear", "m", Physical, Real, "rear position (x_c - g) L_x", |r| (r.y[XC] - r.y[G]) * r.scales.length_x),
    out!("front_speed", "m/s", Physical, Real, "front speed (u_c + g')", |r| (r.y[UC] + r.y[GD]) * r.vx()),
    out!("rear_speed", "m/s", Physical, Real, "rear speed (u_c - g')", |r| (r.y[UC] - r.y[GD]) * r.vx()),
    out!("peak_depth", "m", Physical, Real, "depth at the centre H/(g f)", |r| r.scales.height / (r.y[G] * r.y[F])),
    out!("footprint_area", "m2", Physical, Real, "area of the elliptic footprint pi g f L_x L_y", |r| {
        PI * r.y[G] * r.y[F] * r.scales.length_x * r.scales.length_y
    }),
    out!("t", "1", Dimensionless, Real, "dimensionless time t/sqrt(L_x/g)", |r| r.t),
    out!("x_c_dimless", "1", Dimensionless, Real, "dimensionless centre position", |r| r.y[XC]),
    out!("u_c_dimless", "1", Dimensionless, Real, "dimensionless centre speed", |r| r.y[UC]),
    out!("g", "1", Dimensionless, Real, "dimensionless down-slope semi-axis", |r| r.y[G]),
    out!("g_dot", "1", Dimensionless, Real, "rate of g", |r| r.y[GD]),
    out!("f", "1", Dimensionless, Real, "dimensionless cross-slope semi-axis", |r| r.y[F]),
    out!("f_dot", "1", Dimensionless, Real, "rate of f", |r| r.y[FD]),
    out!("mode", "", Discrete, Mode, "down-slope mode: rest, extend, contract, stick, deposited", |r| r.mode.code()
        as f64),
    out!(
        "mode_y",
        "",
        Discrete,
        Mode,
        "cross-slope mode: rest, extend, contract, stick, deposited",
        |r| r.mode_y.code() as f64
    ),
    out!("moving", "", Discrete, Boolean, "the pile moves", |r| (r.mode != Mode::Rest && r.mode != Mode::Deposited)
        as i32 as f64),
    out!(
        "valid",
        "",
        Discrete,
        Boolean,
        "the similarity assumptions hold now (MODEL.md section 7)",
        |r| r.valid as i32 as f64
    ),
    out!("events", "", Discrete, Integer, "number of events so far (starts, switches, deposits)", |r| r.events as f64),
];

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

/// Formats the value of `o` for CSV (discrete modes by name).
pub fn csv_value(o: &Output, r: &Record) -> String {
    match o.kind {
        Kind::Mode => {
            let code = (o.value)(r) as usize;
            Mode::ALL.get(code.wrapping_sub(1)).map_or("?", |m| m.name()).to_string()
        }
        Kind::Boolean | Kind::Integer => format!("{}", (o.value)(r) as i64),
        Kind::Real => format!("{:.15e}", (o.value)(r)),
    }
}

/// The dimensionless CSV columns, exactly `t,x_c,u_c,g,g_dot,f,f_dot,mode`.
pub const DIMENSIONLESS_CSV: [(&str, &str); 8] = [
    ("t", "t"),
    ("x_c", "x_c_dimless"),
    ("u_c", "u_c_dimless"),
    ("g", "g"),
    ("g_dot", "g_dot"),
    ("f", "f"),
    ("f_dot", "f_dot"),
    ("mode", "mode"),
];
