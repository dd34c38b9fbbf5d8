//! THE table of outputs. The CSV header, the FMU's variables, `modelDescription.xml` and the
//! Zenoh payload are all built from [`OUTPUTS`]: adding an output is one line here.

use crate::continuous::Continuous;
use crate::field::Units;
use crate::field::history::PointHistory;
use crate::field::section::SectionHistory;
use crate::field::stations::{PROBES, ProbeValues, SECTIONS, SectionValues, StationValues, Stations};
use crate::model::{F, FD, G, GD, Scales, State, UC, XC};
use crate::simulation::{Mode, Simulation};
use crate::text::{Part, Text};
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

/// How an output is computed: from the whole record, or from one probe's or section's values.
#[derive(Debug, Clone, Copy)]
pub enum Compute {
    Record(fn(&Record) -> Value),
    Probe(fn(&ProbeValues) -> Value),
    Section(fn(&SectionValues) -> Value),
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
    pub compute: Compute,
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
            compute: Compute::Record($f),
        }
    };
}

/// One quantity of every probe or section slot: the output `PREFIX[K].STEM` of slot `K` (FMI's
/// structured name of an array of records, `probe[0].depth`),
/// described as `description` the slot, with `note` (what it holds outside the flow, and in a
/// slot not in use) in parentheses.
#[derive(Debug, Clone, Copy)]
pub struct SlotQuantity<V: 'static> {
    pub stem: &'static str,
    pub unit: &'static str,
    pub kind: Kind,
    pub description: &'static str,
    pub note: &'static str,
    /// A value of the flow at the probe's point (not of its located arrival): a column of the
    /// CLI's `probe` CSV.
    pub flow: bool,
    pub value: fn(&V) -> Value,
}

const FLOW: &str = "0 outside the footprint and while the slot is not in use";

/// The quantities of each probe slot.
pub const PROBE_QUANTITIES: &[SlotQuantity<ProbeValues>] = &[
    SlotQuantity {
        stem: "depth",
        unit: "m",
        kind: Kind::Real,
        description: "depth at",
        note: FLOW,
        flow: true,
        value: |p| real(p.depth_m),
    },
    SlotQuantity {
        stem: "u",
        unit: "m/s",
        kind: Kind::Real,
        description: "down-slope velocity at",
        note: FLOW,
        flow: true,
        value: |p| real(p.u_m_per_s),
    },
    SlotQuantity {
        stem: "v",
        unit: "m/s",
        kind: Kind::Real,
        description: "cross-slope velocity at",
        note: FLOW,
        flow: true,
        value: |p| real(p.v_m_per_s),
    },
    SlotQuantity {
        stem: "speed",
        unit: "m/s",
        kind: Kind::Real,
        description: "flow speed |u| at",
        note: FLOW,
        flow: true,
        value: |p| real(p.speed_m_per_s),
    },
    SlotQuantity {
        stem: "pressure",
        unit: "Pa",
        kind: Kind::Real,
        description: "dynamic pressure rho |u|^2 at",
        note: FLOW,
        flow: true,
        value: |p| real(p.pressure_pa),
    },
    SlotQuantity {
        stem: "arrived",
        unit: "",
        kind: Kind::Boolean,
        description: "the margin has reached",
        note: "false while the slot is not in use",
        flow: false,
        value: |p| Value::Boolean(p.arrived),
    },
    SlotQuantity {
        stem: "arrival_time",
        unit: "s",
        kind: Kind::Real,
        description: "time the margin reached",
        note: "-1 until then and while the slot is not in use",
        flow: false,
        value: |p| real(p.arrival_s),
    },
];

/// The quantities of each section slot.
pub const SECTION_QUANTITIES: &[SlotQuantity<SectionValues>] = &[
    SlotQuantity {
        stem: "flux",
        unit: "m3/s",
        kind: Kind::Real,
        description: "volume flux through",
        note: "0 while the slot is not in use",
        flow: true,
        value: |s| real(s.flux_m3_per_s),
    },
    SlotQuantity {
        stem: "volume",
        unit: "m3",
        kind: Kind::Real,
        description: "volume passed since the start through",
        note: "0 while the slot is not in use",
        flow: true,
        value: |s| real(s.volume_m3),
    },
];

fn real(v: f64) -> Value {
    Value::Real(v)
}

/// The outputs of the pile: physical, dimensionless, discrete.
const PILE: &[Output] = &[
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
];

/// How many outputs there are: the pile's, then each probe slot's, then each section slot's.
pub const N_OUTPUTS: usize = PILE.len() + PROBES * PROBE_QUANTITIES.len() + SECTIONS * SECTION_QUANTITIES.len();

type Name = Text<32>;
type Description = Text<128>;

/// Runs `body` for each slot `k` of `slots` and each row `r` of `quantities`, slot by slot: the
/// order of the station rows in every table formed per slot (at compile time, hence no iterator).
macro_rules! each_slot {
    ($slots:expr, $quantities:expr, |$k:ident, $r:ident| $body:block) => {{
        let mut $k = 0;
        while $k < $slots {
            let mut q = 0;
            while q < $quantities.len() {
                let $r = &$quantities[q];
                $body
                q += 1;
            }
            $k += 1;
        }
    }};
}

/// The names and descriptions of the slot outputs, formed for every slot.
static SLOT_WORDS: [(Name, Description); N_OUTPUTS - PILE.len()] = {
    let mut words = [(Name::EMPTY, Description::EMPTY); N_OUTPUTS - PILE.len()];
    let mut i = 0;
    each_slot!(PROBES, PROBE_QUANTITIES, |k, r| {
        words[i] = slot_words("probe", k, r.stem, r.description, r.note);
        i += 1;
    });
    each_slot!(SECTIONS, SECTION_QUANTITIES, |k, r| {
        words[i] = slot_words("section", k, r.stem, r.description, r.note);
        i += 1;
    });
    words
};

const fn slot_words(
    prefix: &'static str,
    k: usize,
    stem: &'static str,
    description: &'static str,
    note: &'static str,
) -> (Name, Description) {
    use Part::{Num, Str};
    (
        Name::join(&[Str(prefix), Str("["), Num(k), Str("]."), Str(stem)]),
        Description::join(&[Str(description), Str(" "), Str(prefix), Str(" "), Num(k), Str(" ("), Str(note), Str(")")]),
    )
}

static TABLE: [Output; N_OUTPUTS] = {
    let blank = Output {
        name: "",
        unit: "",
        description: "",
        kind: Kind::Real,
        group: Group::Physical,
        dimensionless_column: None,
        slot: None,
        compute: Compute::Record(|_| Value::Real(0.0)),
    };
    let mut t = [blank; N_OUTPUTS];
    let mut i = 0;
    while i < PILE.len() {
        t[i] = PILE[i];
        i += 1;
    }
    // The row of station slot `k` in group `g`, named and described by its words.
    const fn slot_row(
        w: &'static (Name, Description),
        unit: &'static str,
        kind: Kind,
        g: Group,
        k: usize,
        compute: Compute,
    ) -> Output {
        Output {
            name: w.0.as_str(),
            unit,
            description: w.1.as_str(),
            kind,
            group: g,
            dimensionless_column: None,
            slot: Some(k),
            compute,
        }
    }
    each_slot!(PROBES, PROBE_QUANTITIES, |k, r| {
        t[i] = slot_row(&SLOT_WORDS[i - PILE.len()], r.unit, r.kind, Group::Probe, k, Compute::Probe(r.value));
        i += 1;
    });
    each_slot!(SECTIONS, SECTION_QUANTITIES, |k, r| {
        t[i] = slot_row(&SLOT_WORDS[i - PILE.len()], r.unit, r.kind, Group::Section, k, Compute::Section(r.value));
        i += 1;
    });
    t
};

/// Every output: the pile's (physical, dimensionless, discrete), then each probe slot's
/// [`PROBE_QUANTITIES`], then each section slot's [`SECTION_QUANTITIES`], for the
/// [`PROBES`] and [`SECTIONS`] slots of [`crate::field::stations`].
pub const OUTPUTS: &[Output] = &TABLE;

impl Output {
    /// The output's value in `r`.
    pub fn value(&self, r: &Record) -> Value {
        match self.compute {
            Compute::Record(f) => f(r),
            Compute::Probe(f) => f(&r.stations.probes[self.slot.unwrap_or(0)]),
            Compute::Section(f) => f(&r.stations.sections[self.slot.unwrap_or(0)]),
        }
    }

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

/// What a located value measures, and so how it is shown: in SI for a physical scenario, in the
/// field's units for a dimensionless one (time `sqrt(L_x/g)`, depth `H`, speed `sqrt(g L_x)`,
/// pressure `rho g L_x`, volume `H L_x L_y`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Measure {
    Time,
    Depth,
    /// From a squared speed `u² + (ε_xy v)²`.
    Speed,
    /// From a squared speed: `ρ |u|²`.
    Pressure,
    Volume,
}

impl Measure {
    /// The SI unit.
    pub fn unit(self) -> &'static str {
        match self {
            Measure::Time => "s",
            Measure::Depth => "m",
            Measure::Speed => "m/s",
            Measure::Pressure => "Pa",
            Measure::Volume => "m3",
        }
    }

    /// The dimensionless value `v` as shown: in SI (`physical`) or in the field's units.
    pub fn show(self, v: f64, units: &Units, physical: bool) -> f64 {
        match (self, physical) {
            (Measure::Time, true) => units.time_s(v),
            (Measure::Depth, true) => units.depth_m(v),
            (Measure::Speed, true) => units.speed_m_per_s(v),
            (Measure::Pressure, true) => units.pressure_pa(v),
            (Measure::Volume, true) => units.volume_m3(v),
            (Measure::Speed, false) => v.sqrt(),
            (_, false) => v,
        }
    }
}

/// A value located over a whole run at one probe ([`PointHistory`]) or section
/// ([`SectionHistory`]): the hazard question's numbers, named `<station>.<stem>` plus the unit
/// suffix of a physical scenario ([`located_name`]) in every face that reports them (Python's
/// `simulate_many` outputs, `sol.probes()` / `sol.sections()`).
#[derive(Debug, Clone, Copy)]
pub struct Located {
    pub stem: &'static str,
    pub measure: Measure,
    pub description: &'static str,
    pub value: LocatedValue,
}

/// How a located value is read off a probe's or a section's history (dimensionless); `None`
/// when it does not occur in the run (a probe never reached, a section nothing crosses).
#[derive(Debug, Clone, Copy)]
pub enum LocatedValue {
    Probe(fn(&PointHistory) -> Option<f64>),
    Section(fn(&SectionHistory) -> Option<f64>),
}

impl Located {
    /// Whether it is a probe's value (else a section's).
    pub fn of_probe(&self) -> bool {
        matches!(self.value, LocatedValue::Probe(_))
    }
}

/// Every located value: a probe's, then a section's.
pub const LOCATED: &[Located] = &[
    Located {
        stem: "arrival_time",
        measure: Measure::Time,
        description: "first time the margin reaches the probe",
        value: LocatedValue::Probe(|h| h.arrival),
    },
    Located {
        stem: "passage_end",
        measure: Measure::Time,
        description: "time the last material leaves the probe (none while still covered at the end)",
        value: LocatedValue::Probe(|h| h.passage_end),
    },
    Located {
        stem: "peak_depth",
        measure: Measure::Depth,
        description: "largest depth at the probe",
        value: LocatedValue::Probe(|h| h.depth.map(|p| p.value)),
    },
    Located {
        stem: "peak_depth_time",
        measure: Measure::Time,
        description: "time of the largest depth at the probe",
        value: LocatedValue::Probe(|h| h.depth.map(|p| p.t)),
    },
    Located {
        stem: "peak_speed",
        measure: Measure::Speed,
        description: "largest flow speed |u| at the probe",
        value: LocatedValue::Probe(|h| h.speed_sq.map(|p| p.value)),
    },
    Located {
        stem: "peak_speed_time",
        measure: Measure::Time,
        description: "time of the largest flow speed at the probe",
        value: LocatedValue::Probe(|h| h.speed_sq.map(|p| p.t)),
    },
    Located {
        stem: "peak_pressure",
        measure: Measure::Pressure,
        description: "largest dynamic pressure rho |u|^2 at the probe",
        value: LocatedValue::Probe(|h| h.speed_sq.map(|p| p.value)),
    },
    Located {
        stem: "peak_pressure_time",
        measure: Measure::Time,
        description: "time of the largest dynamic pressure at the probe",
        value: LocatedValue::Probe(|h| h.speed_sq.map(|p| p.t)),
    },
    Located {
        stem: "first",
        measure: Measure::Time,
        description: "time the first material crosses the section",
        value: LocatedValue::Section(|h| h.first),
    },
    Located {
        stem: "last",
        measure: Measure::Time,
        description: "time the last material has crossed the section (none while material is on it at the end)",
        value: LocatedValue::Section(|h| h.last),
    },
    Located {
        stem: "volume_passed",
        measure: Measure::Volume,
        description: "volume that has crossed the section by the end of the run",
        value: LocatedValue::Section(|h| Some(h.total)),
    },
];

/// The name of the located value `q` of the station `station`: `dam.arrival_time_s` for a
/// physical scenario, `dam.arrival_time` for a dimensionless one.
pub fn located_name(station: &str, q: &Located, physical: bool) -> String {
    if physical {
        format!("{station}.{}{}", q.stem, unit_suffix(q.measure.unit()))
    } else {
        format!("{station}.{}", q.stem)
    }
}

pub use crate::model::table::unit_suffix;

/// The output named `name`.
pub fn output(name: &str) -> Option<&'static Output> {
    OUTPUTS.iter().find(|o| o.name == name)
}

/// A CSV column header with its unit: `x_c_m`, `u_c_m_per_s`, `footprint_area_m2`.
pub fn csv_header(o: &Output) -> String {
    format!("{}{}", o.name, unit_suffix(o.unit))
}

/// Formats a value for CSV (see [`push_csv_value`]).
pub fn csv_value(v: Value) -> String {
    let mut s = String::new();
    push_csv_value(&mut s, v);
    s
}

/// Appends a value as CSV writes it: a mode by its name, a boolean as 0 or 1, a real number in
/// the shortest form that reads back as the same `f64` (`0.25`, `-3.0`, `1.5e-7`, `6.02e+23`: the
/// `zmij` crate's shortest round-trip digits, exponent notation below 1e-5 and from 1e16).
pub fn push_csv_value(out: &mut String, v: Value) {
    match v {
        Value::Mode(m) => out.push_str(m.name()),
        Value::Boolean(b) => out.push(if b { '1' } else { '0' }),
        Value::Integer(i) => {
            use std::fmt::Write;
            let _ = write!(out, "{i}");
        }
        Value::Real(x) => out.push_str(zmij::Buffer::new().format(x)),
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

    /// Every real reads back as the same bits, in a few characters: a seeded sweep over all
    /// exponents (subnormals, the extremes, signed zeros) and the values a run writes.
    #[test]
    fn a_real_in_the_csv_reads_back_exactly_in_its_shortest_form() {
        let mut bits = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            bits ^= bits << 13;
            bits ^= bits >> 7;
            bits ^= bits << 17;
            bits
        };
        let edges = [0.0, -0.0, 1.0, -3.0, 0.1, 1e-5, 9.999999999999999e-6, 1e16, f64::MIN_POSITIVE, 5e-324, f64::MAX];
        let random = (0..200_000).map(|_| f64::from_bits(next())).filter(|x| x.is_finite());
        for x in edges.into_iter().chain(random) {
            let s = csv_value(Value::Real(x));
            assert_eq!(s.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{x:e} written {s}");
            assert!(s.len() <= 24, "{s}");
        }
        assert_eq!(csv_value(Value::Real(0.25)), "0.25");
        assert_eq!(csv_value(Value::Real(1.0)), "1.0");
        assert_eq!(csv_value(Value::Real(1.5e-7)), "1.5e-7");
        assert_eq!(csv_value(Value::Real(6.02e23)), "6.02e+23");
        assert_eq!(csv_value(Value::Boolean(true)), "1");
        assert_eq!(csv_value(Value::Integer(-7)), "-7");
    }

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
                (o.value(&r), o.kind),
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
            assert_eq!(o.value(&r).number(), c.state()[s.index], "{}", s.output);
        }
    }
}
