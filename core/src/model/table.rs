//! THE table of parameters: every value a user writes in a scenario file, passes to the Python
//! package or sets in the FMU, with its unit, display unit, accepted range, default and
//! description. Validation, the scenario keys and their error messages, the FMU's variables and
//! their declared ranges, the node's scenario message and the Python keywords all come from
//! [`PARAMETERS`]: adding a parameter is one row here (and the field it sets).
//!
//! Ranges are closed intervals in the display unit (the unit a user writes): what is declared is
//! exactly what is accepted. A maximum of `+inf` means infinity itself is accepted (no Voellmy
//! drag). The ranges are those over which the solver is tested to finish with its promised
//! accuracy (`tests/sweep.rs`).

use serde::{Deserialize, Serialize};
use std::fmt;

/// Which parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum ParamId {
    SemiLength,
    SemiWidth,
    Height,
    InitialSpeed,
    VoellmyXi,
    EpsX,
    EpsXy,
    Xi,
    U0,
    LengthScale,
    Gravity,
    Slope,
    InternalFriction,
    BedFront,
    BedRear,
    TEnd,
    OutputDt,
    TEndS,
    OutputDtS,
    Method,
    Model,
    Rtol,
    Atol,
    Rk4Step,
    Rk4StepS,
    MaxSteps,
    HMax,
    /// Flow density of the dynamic pressure.
    Density,
}

/// The two forms a scenario is written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Form {
    /// SI inputs: the release geometry in metres, ξ in m/s², times in seconds.
    Physical,
    /// The paper's dimensionless groups: ε_x, ε_xy, Ξ, u0, times in units of sqrt(L_x/g).
    Dimensionless,
}

impl Form {
    pub fn name(self) -> &'static str {
        match self {
            Form::Physical => "physical",
            Form::Dimensionless => "dimensionless",
        }
    }
}

/// Where a parameter is written in a scenario file of one form: `[section] key = value`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Key {
    pub form: Form,
    pub section: &'static str,
    pub key: &'static str,
}

/// Whether and how a parameter is an FMU variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fmi {
    /// Not an FMU variable.
    No,
    /// A fixed parameter, set before initialization.
    Parameter,
    /// An input a master may change between steps.
    Input,
}

/// A closed interval `[min, max]` in a parameter's display unit; `max = +inf` accepts infinity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    pub min: f64,
    pub max: f64,
}

impl Range {
    /// Whether `v` lies in the range (NaN never does).
    pub fn contains(&self, v: f64) -> bool {
        v >= self.min && v <= self.max
    }

    /// `[min, max]` with short numbers, e.g. `[0, 89]` or `[1e-06, inf]`.
    pub fn describe(&self) -> String {
        format!("[{}, {}]", short(self.min), short(self.max))
    }

    /// The range scaled by `factor` (to SI from the display unit).
    pub fn scaled(&self, factor: f64) -> Range {
        Range { min: self.min * factor, max: self.max * factor }
    }
}

/// What kind of value a parameter takes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParamKind {
    /// A real number. `unit` is the SI unit ("1" for a dimensionless group), `display` the unit
    /// a user writes and reads (degrees for angles), `to_si` the factor from display to SI.
    Real { unit: &'static str, display: &'static str, to_si: f64, range: Range },
    /// A whole number (a count), in the given range.
    Count { range: Range },
    /// One of a list of names; stored as the 1-based position.
    Choice { names: &'static [&'static str] },
}

impl ParamKind {
    /// A real in `unit` over `[min, max]` (SI = display).
    pub const fn real_si(unit: &'static str, min: f64, max: f64) -> ParamKind {
        real(unit, unit, 1.0, min, max)
    }

    /// The accepted values in SI (for a real: the display range times `to_si`).
    pub fn si_range(&self) -> Range {
        match *self {
            ParamKind::Real { to_si, range, .. } => range.scaled(to_si),
            ParamKind::Count { range } => range,
            ParamKind::Choice { names } => Range { min: 1.0, max: names.len() as f64 },
        }
    }

    /// Whether the SI value `v` is accepted (in range, and whole for a count or a choice).
    pub fn accepts(&self, v: f64) -> bool {
        let whole = !matches!(self, ParamKind::Real { .. });
        self.si_range().contains(v) && (!whole || v.fract() == 0.0)
    }

    /// The display unit ("" for a count or a choice).
    pub fn display_unit(&self) -> &'static str {
        match *self {
            ParamKind::Real { display, .. } => display,
            _ => "",
        }
    }

    /// SI → display value.
    pub fn to_display(&self, v: f64) -> f64 {
        match *self {
            ParamKind::Real { to_si, .. } => v / to_si,
            _ => v,
        }
    }

    /// A value for a message: in the display unit, short, with the unit.
    pub fn show(&self, si: f64) -> String {
        match *self {
            ParamKind::Choice { names } => {
                let i = si as usize;
                match names.get(i.wrapping_sub(1)) {
                    Some(n) if si.fract() == 0.0 => format!("\"{n}\""),
                    _ => short(si),
                }
            }
            _ => with_unit(short(self.to_display(si)), self.display_unit()),
        }
    }

    /// The accepted values for a message, in the display unit.
    pub fn allowed(&self) -> String {
        match *self {
            ParamKind::Real { display, range, .. } => {
                let inf = if range.max.is_infinite() { " (inf: none)" } else { "" };
                format!("{}{inf}", with_unit(range.describe(), display))
            }
            ParamKind::Count { range } => format!("a whole number in {}", range.describe()),
            ParamKind::Choice { names } => format!("one of {}", names.join(", ")),
        }
    }
}

/// The suffix a unit adds to a name in a file or a column: `_m`, `_m_per_s`, `_deg`, `_pa`,
/// `_m3` (none for a dimensionless or discrete value): a quantity's stem plus its unit's suffix
/// is its name in the scenario files, the CSV headers and Python's columns.
pub fn unit_suffix(unit: &str) -> String {
    match unit {
        "" | "1" => String::new(),
        u => format!("_{}", u.to_ascii_lowercase().replace('/', "_per_")),
    }
}

/// One row of the table.
#[derive(Debug, Clone, Copy)]
pub struct ParamSpec {
    pub id: ParamId,
    /// The canonical name: the FMU variable's name and the name in messages without a form. For
    /// a parameter of the physical form, `TABLE.STEM` of its key there (`slope.angle` for
    /// `[slope] angle_deg`): the stem is the key without its unit's suffix.
    pub name: &'static str,
    /// The scenario-file keys of the forms the parameter belongs to.
    pub keys: &'static [Key],
    pub kind: ParamKind,
    /// The value when none is given, in the display unit; `None`: the key is required unless it
    /// has a `fallback`.
    pub default: Option<f64>,
    /// The parameter whose value (made this one's unit) stands in when this one is not given: the
    /// fixed rk4 step in seconds falls back to the dimensionless step's default.
    pub fallback: Option<ParamId>,
    pub description: &'static str,
    pub fmi: Fmi,
}

const DEG: f64 = std::f64::consts::PI / 180.0;
const fn real(unit: &'static str, display: &'static str, to_si: f64, min: f64, max: f64) -> ParamKind {
    ParamKind::Real { unit, display, to_si, range: Range { min, max } }
}
const fn metres(min: f64, max: f64) -> ParamKind {
    real("m", "m", 1.0, min, max)
}
const fn group(min: f64, max: f64) -> ParamKind {
    real("1", "1", 1.0, min, max)
}
const fn seconds(min: f64, max: f64) -> ParamKind {
    real("s", "s", 1.0, min, max)
}
/// Angles are written in degrees and held in radians.
const ANGLE: ParamKind = real("rad", "deg", DEG, 0.0, 89.0);
const fn phys(section: &'static str, key: &'static str) -> Key {
    Key { form: Form::Physical, section, key }
}
const fn dimless(section: &'static str, key: &'static str) -> Key {
    Key { form: Form::Dimensionless, section, key }
}

/// The names of the integration methods, in [`crate::Method::ALL`] order.
pub const METHOD_NAMES: &[&str] = &["rk4", "dopri5", "dop853", "rodas4", "auto"];
/// The names of the models, in [`crate::simulation::Model`] order.
pub const MODEL_NAMES: &[&str] = &["spreading", "rigid"];

/// Longest run, in time scales T = sqrt(L_x/g) (the dimensionless end time).
pub const T_END_MAX: f64 = 1e6;
/// Most output rows a run writes (t_end / output_dt + 1); about 350 MB of physical CSV.
pub const MAX_ROWS: f64 = 1e6;
/// Longest wall-clock time limit a run accepts, in seconds (11.6 days): a limit is a number of
/// seconds in (0, TIME_LIMIT_MAX_S].
pub const TIME_LIMIT_MAX_S: f64 = 1e6;

/// Every parameter. The order is the order of the FMU's parameters and inputs.
pub const PARAMETERS: &[ParamSpec] = &[
    ParamSpec {
        id: ParamId::SemiLength,
        name: "pile.semi_length",
        keys: &[phys("pile", "semi_length_m")],
        kind: metres(1e-3, 1e7),
        default: None,
        description: "L_x: down-slope semi-axis of the pile at release",
        fmi: Fmi::Parameter,
        fallback: None,
    },
    ParamSpec {
        id: ParamId::SemiWidth,
        name: "pile.semi_width",
        keys: &[phys("pile", "semi_width_m")],
        kind: metres(1e-3, 1e7),
        default: None,
        description: "L_y: cross-slope semi-axis of the pile at release",
        fmi: Fmi::Parameter,
        fallback: None,
    },
    ParamSpec {
        id: ParamId::Height,
        name: "pile.height",
        keys: &[phys("pile", "height_m")],
        kind: metres(1e-6, 1e6),
        default: None,
        description: "H: height of the pile at its centre at release",
        fmi: Fmi::Parameter,
        fallback: None,
    },
    ParamSpec {
        id: ParamId::Gravity,
        name: "pile.gravity",
        keys: &[phys("pile", "gravity_m_per_s2"), dimless("dimensionless", "gravity_m_per_s2")],
        kind: real("m/s2", "m/s2", 1.0, 1e-3, 1e3),
        default: Some(9.81),
        description: "gravitational acceleration",
        fmi: Fmi::Parameter,
        fallback: None,
    },
    ParamSpec {
        id: ParamId::InternalFriction,
        name: "friction.internal",
        keys: &[phys("friction", "internal_deg"), dimless("dimensionless", "phi_deg")],
        kind: ANGLE,
        default: None,
        description: "internal friction angle phi (the mean bed friction must not exceed it)",
        fmi: Fmi::Parameter,
        fallback: None,
    },
    ParamSpec {
        id: ParamId::InitialSpeed,
        name: "pile.initial_speed",
        keys: &[phys("pile", "initial_speed_m_per_s")],
        kind: real("m/s", "m/s", 1.0, 0.0, 1e5),
        default: Some(0.0),
        description: "initial down-slope speed of the centre of mass",
        fmi: Fmi::Parameter,
        fallback: None,
    },
    ParamSpec {
        id: ParamId::Method,
        name: "run.method",
        keys: &[phys("run", "method"), dimless("run", "method")],
        kind: ParamKind::Choice { names: METHOD_NAMES },
        default: Some(2.0),
        description: "integration method",
        fmi: Fmi::Parameter,
        fallback: None,
    },
    ParamSpec {
        id: ParamId::Rtol,
        name: "run.rtol",
        keys: &[phys("run", "rtol"), dimless("run", "rtol")],
        kind: group(1e-13, 1e-1),
        default: Some(1e-8),
        description: "relative tolerance of the adaptive integrators (and of rk4's step check)",
        fmi: Fmi::Parameter,
        fallback: None,
    },
    ParamSpec {
        id: ParamId::Atol,
        name: "run.atol",
        keys: &[phys("run", "atol"), dimless("run", "atol")],
        kind: group(1e-20, 1e-1),
        default: Some(1e-10),
        description: "absolute tolerance of the integrators on the dimensionless state",
        fmi: Fmi::Parameter,
        fallback: None,
    },
    ParamSpec {
        id: ParamId::MaxSteps,
        name: "run.max_steps",
        keys: &[phys("run", "max_steps"), dimless("run", "max_steps")],
        kind: ParamKind::Count { range: Range { min: 1.0, max: 1e9 } },
        default: Some(1e6),
        description: "most integrator steps a run (the FMU: one fmi2DoStep) may take before it stops with an error",
        fmi: Fmi::Parameter,
        fallback: None,
    },
    ParamSpec {
        id: ParamId::Slope,
        name: "slope.angle",
        keys: &[phys("slope", "angle_deg"), dimless("dimensionless", "zeta_deg")],
        kind: ANGLE,
        default: None,
        description: "slope angle zeta of the plane",
        fmi: Fmi::Input,
        fallback: None,
    },
    ParamSpec {
        id: ParamId::BedFront,
        name: "friction.bed_front",
        keys: &[phys("friction", "bed_front_deg"), dimless("dimensionless", "delta_front_deg")],
        kind: ANGLE,
        default: None,
        description: "bed friction angle at the front of the pile",
        fmi: Fmi::Input,
        fallback: None,
    },
    ParamSpec {
        id: ParamId::BedRear,
        name: "friction.bed_rear",
        keys: &[phys("friction", "bed_rear_deg"), dimless("dimensionless", "delta_rear_deg")],
        kind: ANGLE,
        default: None,
        description: "bed friction angle at the rear of the pile",
        fmi: Fmi::Input,
        fallback: None,
    },
    ParamSpec {
        id: ParamId::VoellmyXi,
        name: "friction.voellmy_xi",
        keys: &[phys("friction", "voellmy_xi_m_per_s2")],
        kind: real("m/s2", "m/s2", 1.0, 1e-3, f64::INFINITY),
        default: Some(f64::INFINITY),
        description: "Voellmy drag coefficient xi (inf: no drag)",
        fmi: Fmi::Input,
        fallback: None,
    },
    ParamSpec {
        id: ParamId::EpsX,
        name: "eps_x",
        keys: &[dimless("dimensionless", "eps_x")],
        kind: group(1e-6, 10.0),
        default: None,
        description: "aspect ratio H/L_x of the pile at release",
        fmi: Fmi::No,
        fallback: None,
    },
    ParamSpec {
        id: ParamId::EpsXy,
        name: "eps_xy",
        keys: &[dimless("dimensionless", "eps_xy")],
        kind: group(1e-2, 1e2),
        default: None,
        description: "ratio L_y/L_x of the semi-axes at release",
        fmi: Fmi::No,
        fallback: None,
    },
    ParamSpec {
        id: ParamId::Xi,
        name: "xi",
        keys: &[dimless("dimensionless", "xi")],
        kind: group(1e-6, f64::INFINITY),
        default: None,
        description: "dimensionless Voellmy number eps_x xi/g (inf: no drag)",
        fmi: Fmi::No,
        fallback: None,
    },
    ParamSpec {
        id: ParamId::U0,
        name: "u0",
        keys: &[dimless("dimensionless", "u0")],
        kind: group(0.0, 100.0),
        default: Some(0.0),
        description: "initial centre speed in units of sqrt(g L_x)",
        fmi: Fmi::No,
        fallback: None,
    },
    ParamSpec {
        id: ParamId::LengthScale,
        name: "length_scale",
        keys: &[dimless("dimensionless", "length_scale_m")],
        kind: metres(1e-3, 1e7),
        default: Some(1.0),
        description: "L_x used to report physical outputs of a dimensionless scenario",
        fmi: Fmi::No,
        fallback: None,
    },
    ParamSpec {
        id: ParamId::TEnd,
        name: "t_end",
        keys: &[dimless("run", "t_end")],
        kind: group(0.0, T_END_MAX),
        default: None,
        description: "end time of the run in units of sqrt(L_x/g)",
        fmi: Fmi::No,
        fallback: None,
    },
    ParamSpec {
        id: ParamId::OutputDt,
        name: "output_dt",
        keys: &[dimless("run", "output_dt")],
        kind: group(1e-9, T_END_MAX),
        default: None,
        description: "interval between output rows in units of sqrt(L_x/g)",
        fmi: Fmi::No,
        fallback: None,
    },
    ParamSpec {
        id: ParamId::TEndS,
        name: "t_end_s",
        keys: &[phys("run", "t_end_s")],
        kind: seconds(0.0, 1e10),
        default: None,
        description: "end time of the run",
        fmi: Fmi::No,
        fallback: None,
    },
    ParamSpec {
        id: ParamId::OutputDtS,
        name: "output_dt_s",
        keys: &[phys("run", "output_dt_s")],
        kind: seconds(1e-9, 1e10),
        default: None,
        description: "interval between output rows",
        fmi: Fmi::No,
        fallback: None,
    },
    ParamSpec {
        id: ParamId::Rk4Step,
        name: "rk4_step",
        keys: &[dimless("run", "rk4_step")],
        kind: group(1e-6, 1.0),
        default: Some(1e-2),
        description: "the fixed step of rk4 in units of sqrt(L_x/g)",
        fmi: Fmi::No,
        fallback: None,
    },
    ParamSpec {
        id: ParamId::Rk4StepS,
        name: "rk4_step_s",
        keys: &[phys("run", "rk4_step")],
        kind: seconds(1e-9, 1e4),
        default: None,
        description: "the fixed step of rk4 (default: 0.01 sqrt(L_x/g))",
        fmi: Fmi::No,
        fallback: Some(ParamId::Rk4Step),
    },
    ParamSpec {
        id: ParamId::Model,
        name: "model",
        keys: &[phys("run", "model"), dimless("run", "model")],
        kind: ParamKind::Choice { names: MODEL_NAMES },
        default: Some(1.0),
        description: "spreading (the similarity solution) or rigid (the Voellmy point mass)",
        fmi: Fmi::No,
        fallback: None,
    },
    ParamSpec {
        id: ParamId::HMax,
        name: "h_max",
        keys: &[],
        kind: group(f64::MIN_POSITIVE, f64::INFINITY),
        default: Some(f64::INFINITY),
        description: "largest integrator step in units of sqrt(L_x/g) (internal)",
        fmi: Fmi::No,
        fallback: None,
    },
    ParamSpec {
        id: ParamId::Density,
        name: "flow.density",
        keys: &[phys("flow", "density_kg_per_m3"), dimless("flow", "density_kg_per_m3")],
        kind: real("kg/m3", "kg/m3", 1.0, 1.0, 2e4),
        default: Some(200.0),
        description: "flow density for the dynamic pressure rho |u|^2",
        fmi: Fmi::Parameter,
        fallback: None,
    },
];

/// The row in [`PARAMETERS`] of each parameter, at the parameter's place in `ParamId`'s order
/// (checked when compiled: each parameter has exactly one row).
const ROW_OF: [usize; ParamId::COUNT] = {
    let mut row = [usize::MAX; ParamId::COUNT];
    let mut i = 0;
    while i < ParamId::COUNT {
        let id = PARAMETERS[i].id as usize;
        assert!(row[id] == usize::MAX, "a ParamId has two rows in PARAMETERS");
        row[id] = i;
        i += 1;
    }
    row
};

impl ParamId {
    /// How many parameters there are (one row of [`PARAMETERS`] each).
    pub const COUNT: usize = PARAMETERS.len();

    /// Every parameter in `ParamId`'s order: `ALL[id.index()] == id`.
    pub const ALL: [ParamId; ParamId::COUNT] = {
        let mut all = [ParamId::SemiLength; ParamId::COUNT];
        let mut k = 0;
        while k < ParamId::COUNT {
            all[k] = PARAMETERS[ROW_OF[k]].id;
            k += 1;
        }
        all
    };

    /// The parameter's place in `ParamId`'s order, 0 ≤ index < [`ParamId::COUNT`].
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The row of this parameter (an index, not a search: a member of an ensemble asks for it
    /// once per value).
    pub fn spec(self) -> &'static ParamSpec {
        &PARAMETERS[ROW_OF[self.index()]]
    }
}

impl ParamSpec {
    /// The row whose key in `form` is `key`.
    pub fn by_key(form: Form, key: &str) -> Option<&'static ParamSpec> {
        PARAMETERS.iter().find(|p| p.key(form).is_some_and(|k| k.key == key))
    }

    /// The row named `name` (the canonical name).
    pub fn by_name(name: &str) -> Option<&'static ParamSpec> {
        PARAMETERS.iter().find(|p| p.name == name)
    }

    /// This parameter's key in `form`, if it belongs to that form.
    pub fn key(&self, form: Form) -> Option<&'static Key> {
        self.keys.iter().find(|k| k.form == form)
    }

    /// Whether a scenario must give this parameter (no default and no fallback).
    pub fn required(&self) -> bool {
        self.default.is_none() && self.fallback.is_none()
    }

    /// The accepted values in SI (for a real: the display range times `to_si`).
    pub fn si_range(&self) -> Range {
        self.kind.si_range()
    }

    /// The display unit ("" for a count or a choice).
    pub fn display_unit(&self) -> &'static str {
        self.kind.display_unit()
    }

    /// Display value → SI.
    pub fn to_si(&self, v: f64) -> f64 {
        match self.kind {
            ParamKind::Real { to_si, .. } => v * to_si,
            _ => v,
        }
    }

    /// SI → display value.
    pub fn to_display(&self, v: f64) -> f64 {
        self.kind.to_display(v)
    }

    /// Checks an SI value against the range (and, for a count or a choice, that it is whole).
    pub fn check(&self, v: f64) -> Result<(), ParameterError> {
        if self.kind.accepts(v) { Ok(()) } else { Err(ParameterError::Range { id: self.id, value: v }) }
    }

    /// The SI default.
    pub fn default_si(&self) -> Option<f64> {
        self.default.map(|d| self.to_si(d))
    }

    /// A value for a message: in the display unit, short, with the unit.
    pub fn show(&self, si: f64) -> String {
        self.kind.show(si)
    }

    /// The accepted values for a message, in the display unit.
    pub fn allowed(&self) -> String {
        self.kind.allowed()
    }

    /// The position (1-based) of `name` among a choice's names.
    pub fn choice(&self, name: &str) -> Option<f64> {
        match self.kind {
            ParamKind::Choice { names } => names.iter().position(|n| *n == name).map(|i| i as f64 + 1.0),
            _ => None,
        }
    }
}

fn with_unit(v: String, unit: &str) -> String {
    match unit {
        "" | "1" => v,
        u => format!("{v} {u}"),
    }
}

/// A number for a message: at most 6 significant digits, `inf`, `nan`.
pub fn short(v: f64) -> String {
    if v.is_nan() {
        return "nan".into();
    }
    if v.is_infinite() {
        return if v > 0.0 { "inf".into() } else { "-inf".into() };
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-4..1e6).contains(&a) {
        let digits = (5 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.digits$}");
        if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s }
    } else {
        let s = format!("{v:.5e}");
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        let m = if m.contains('.') { m.trim_end_matches('0').trim_end_matches('.') } else { m };
        format!("{m}e{e}")
    }
}

/// A parameter (or a group of them) that is not accepted.
#[derive(Debug, Clone, PartialEq)]
pub enum ParameterError {
    /// `id` = `value` (SI) is outside its range.
    Range { id: ParamId, value: f64 },
    /// A dimensionless group formed from the physical inputs `from` is outside its range.
    Derived { id: ParamId, value: f64, from: &'static [ParamId] },
    /// The mean bed friction angle δ̄ (tan δ̄ the mean of the front and rear tangents) exceeds
    /// the internal friction angle φ (radians).
    MeanFriction { delta_mean: f64, phi: f64 },
    /// The run would write more than [`MAX_ROWS`] rows.
    TooManyRows { rows: f64 },
    /// A required parameter was not given.
    Missing { id: ParamId },
    /// A value that no set of valid inputs produces (a corrupted snapshot): `what` = `value`.
    Inconsistent { what: &'static str, value: f64 },
}

impl ParameterError {
    /// The parameters the error concerns (those to change).
    pub fn params(&self) -> Vec<ParamId> {
        match self {
            ParameterError::Range { id, .. } | ParameterError::Missing { id } => vec![*id],
            ParameterError::Derived { from, .. } => from.to_vec(),
            ParameterError::MeanFriction { .. } => vec![ParamId::BedFront, ParamId::BedRear, ParamId::InternalFriction],
            ParameterError::TooManyRows { .. } => vec![ParamId::TEnd, ParamId::OutputDt],
            ParameterError::Inconsistent { .. } => vec![],
        }
    }

    /// The message with each parameter named by `name_of` (a scenario key, an FMU variable).
    pub fn render(&self, name_of: &dyn Fn(ParamId) -> String) -> String {
        let q = |id: ParamId| format!("`{}`", name_of(id));
        match self {
            ParameterError::Range { id, value } => {
                let s = id.spec();
                format!("{} = {} is out of range: allowed {}", q(*id), s.show(*value), s.allowed())
            }
            ParameterError::Derived { id, value, from } => {
                let s = id.spec();
                let inputs: Vec<String> = from.iter().map(|&f| q(f)).collect();
                format!(
                    "{} give {} = {}, out of range: allowed {} ({})",
                    inputs.join(" and "),
                    s.name,
                    s.show(*value),
                    s.allowed(),
                    s.description
                )
            }
            ParameterError::MeanFriction { delta_mean, phi } => format!(
                "the mean bed friction angle {} (tan of it the mean of {} and {}) exceeds {} = {}: \
                 lower the bed friction or raise the internal friction",
                short(delta_mean.to_degrees()),
                q(ParamId::BedFront),
                q(ParamId::BedRear),
                q(ParamId::InternalFriction),
                short(phi.to_degrees())
            ),
            ParameterError::TooManyRows { rows } => format!(
                "{} / {} asks for {} output rows, more than {}: choose a larger {}",
                q(ParamId::TEnd),
                q(ParamId::OutputDt),
                short(*rows),
                short(MAX_ROWS),
                q(ParamId::OutputDt)
            ),
            ParameterError::Inconsistent { what, value } => {
                format!("{what} = {} cannot come from valid inputs", short(*value))
            }
            ParameterError::Missing { id } => {
                format!("{} is missing: give {} ({})", q(*id), id.spec().allowed(), id.spec().description)
            }
        }
    }
}

impl fmt::Display for ParameterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.render(&|id| id.spec().name.to_string()))
    }
}

impl std::error::Error for ParameterError {}

/// A number, or "inf" for infinity, as scenario files and JSON data write it (JSON and TOML have
/// no infinity). Reading accepts a number, or the strings `inf`, `infinity` (any case).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaybeInf(pub f64);

impl MaybeInf {
    /// The value of a word: `inf` or `infinity` (any case, an optional `+`) is infinity; any
    /// other word, a number written as a string included, is `None` (a number is written as a
    /// number).
    pub fn parse(s: &str) -> Option<f64> {
        let t = s.trim().to_ascii_lowercase();
        match t.as_str() {
            "inf" | "+inf" | "infinity" | "+infinity" => Some(f64::INFINITY),
            _ => None,
        }
    }
}

impl Serialize for MaybeInf {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        if self.0 == f64::INFINITY { s.serialize_str("inf") } else { s.serialize_f64(self.0) }
    }
}

impl<'de> Deserialize<'de> for MaybeInf {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = MaybeInf;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number, or \"inf\" for infinity")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<MaybeInf, E> {
                Ok(MaybeInf(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<MaybeInf, E> {
                Ok(MaybeInf(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<MaybeInf, E> {
                Ok(MaybeInf(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<MaybeInf, E> {
                MaybeInf::parse(v).map(MaybeInf).ok_or_else(|| {
                    E::custom(format!("\"{v}\" is not a number: give a number, or \"inf\" for infinity"))
                })
            }
        }
        d.deserialize_any(V)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_parameter_finds_its_own_row_by_index() {
        // Against a search of the table (the brute force the index replaces).
        assert_eq!(ParamId::ALL.len(), PARAMETERS.len());
        for (k, &id) in ParamId::ALL.iter().enumerate() {
            assert_eq!(id.index(), k);
            let searched = PARAMETERS.iter().find(|p| p.id == id).expect("a row");
            let found = id.spec();
            assert!(found.id == id && found.name == searched.name, "{id:?}: {}", found.name);
        }
        for p in PARAMETERS {
            assert_eq!(ParamId::ALL[p.id.index()], p.id);
        }
    }

    #[test]
    fn maybe_inf_reads_infinity_as_a_word_and_numbers_only_as_numbers() {
        for w in ["inf", "INF", " +Infinity ", "infinity"] {
            assert_eq!(MaybeInf::parse(w), Some(f64::INFINITY), "{w}");
        }
        for w in ["1e3", "-inf", "nan", "", "infinite"] {
            assert_eq!(MaybeInf::parse(w), None, "{w}");
        }
    }

    #[test]
    fn every_id_has_exactly_one_row_and_keys_are_unique_per_form() {
        for p in PARAMETERS {
            assert_eq!(PARAMETERS.iter().filter(|q| q.id == p.id).count(), 1, "{:?}", p.id);
            assert_eq!(PARAMETERS.iter().filter(|q| q.name == p.name).count(), 1, "{}", p.name);
            for k in p.keys {
                assert_eq!(ParamSpec::by_key(k.form, k.key).map(|q| q.id), Some(p.id), "{}", k.key);
            }
        }
    }

    /// One name per quantity: an FMU parameter or input is named `TABLE.STEM` by its physical
    /// key (the key without its unit's suffix); its unit and display unit carry the rest.
    #[test]
    fn an_fmu_parameter_is_named_by_its_physical_key() {
        for p in PARAMETERS.iter().filter(|p| p.fmi != Fmi::No) {
            let key =
                p.key(Form::Physical).unwrap_or_else(|| panic!("{}: an FMU parameter has a physical key", p.name));
            let stem = key.key.strip_suffix(&unit_suffix(p.display_unit())).unwrap_or(key.key);
            assert_eq!(p.name, format!("{}.{stem}", key.section), "{}", key.key);
        }
        assert_eq!(ParamId::Slope.spec().name, "slope.angle");
        assert_eq!(unit_suffix("m/s2"), "_m_per_s2");
        assert_eq!(unit_suffix("Pa"), "_pa");
    }

    #[test]
    fn defaults_lie_in_their_ranges() {
        for p in PARAMETERS {
            if let Some(d) = p.default_si() {
                p.check(d).unwrap_or_else(|e| panic!("{}: default {e}", p.name));
            }
        }
    }

    #[test]
    fn ranges_are_closed_and_refuse_nan() {
        let s = ParamId::Slope.spec();
        assert!(s.check(89f64.to_radians()).is_ok() && s.check(0.0).is_ok());
        assert!(s.check(89.000001f64.to_radians()).is_err() && s.check(-1e-300).is_err());
        assert!(s.check(f64::NAN).is_err());
        let xi = ParamId::Xi.spec();
        assert!(xi.check(f64::INFINITY).is_ok() && xi.check(1e-6).is_ok() && xi.check(0.0).is_err());
        assert!(ParamId::MaxSteps.spec().check(10.5).is_err());
        assert!(ParamId::Method.spec().check(5.0).is_ok() && ParamId::Method.spec().check(6.0).is_err());
    }

    #[test]
    fn messages_use_the_display_unit_and_short_numbers() {
        let e = ParameterError::Range { id: ParamId::Slope, value: -1f64.to_radians() };
        assert_eq!(e.render(&|_| "zeta_deg".into()), "`zeta_deg` = -1 deg is out of range: allowed [0, 89] deg");
        let e = ParameterError::Range { id: ParamId::SemiLength, value: 1e308 };
        assert_eq!(e.to_string(), "`pile.semi_length` = 1e308 m is out of range: allowed [0.001, 1e7] m");
        assert_eq!(short(0.1 + 0.2), "0.3");
        assert_eq!(short(123456.7), "123457");
        assert_eq!(short(1.5e-9), "1.5e-9");
        assert_eq!(short(f64::INFINITY), "inf");
    }

    #[test]
    fn maybe_inf_reads_numbers_and_infinity_words_and_names_the_forms_otherwise() {
        let v: MaybeInf = serde_json::from_str("\"INF\"").unwrap();
        assert_eq!(v.0, f64::INFINITY);
        let v: MaybeInf = serde_json::from_str("3").unwrap();
        assert_eq!(v.0, 3.0);
        let e = serde_json::from_str::<MaybeInf>("\"foo\"").unwrap_err().to_string();
        assert!(e.contains("\"foo\" is not a number") && e.contains("inf"), "{e}");
        let e = serde_json::from_str::<MaybeInf>("\"nan\"").unwrap_err().to_string();
        assert!(e.contains("not a number"), "{e}");
    }
}
