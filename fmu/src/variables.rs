//! The table of FMU variables, for every interface and version: one parameter or input per row of
//! the core's parameter table [`PARAMETERS`] with an FMU role, then the FMU's own station-slot
//! settings (how many of the [`PROBES`] and [`SECTIONS`] slots are in use, and where), one output
//! per line of the core's
//! [`OUTPUTS`], one derivative per continuous state of [`STATES`] and one variable per event
//! indicator: the switches' of [`INDICATORS`], then the probes' arrivals' of
//! [`ARRIVAL_INDICATORS`]. Getters, setters, range checks, value references, both
//! `modelDescription.xml` and their GUIDs are all derived from [`variables()`].

use crate::inline::InlineStr;
use crate::state_machine::Version;
use avalanche_simsol::Mode;
use avalanche_simsol::continuous::{INDICATORS, IndicatorSpec, STATES};
use avalanche_simsol::field::stations::{ARRIVAL_INDICATORS, PROBES, SECTIONS};
use avalanche_simsol::model::params::xi_from_physical;
use avalanche_simsol::model::table::{Fmi, ParamKind, ParamSpec, Range};
use avalanche_simsol::model::{PARAMETERS, ParamId, ParameterError, Parameters, Tunables};
use avalanche_simsol::outputs::{Kind, OUTPUTS, Output};
use avalanche_simsol::scenario::{FieldKey, FieldSetup, Form, Inputs, Length, Plan, ProbeSpec, Scenario, SectionSpec};
use serde::{Deserialize, Serialize};
use std::sync::OnceLock;

/// The base type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    Enumeration(EnumType),
}

impl VarType {
    /// The type's name in version `v`'s description and messages (FMI 3.0: `Float64`, `Int32`).
    pub fn name(self, v: Version) -> &'static str {
        match (self, v) {
            (VarType::Real, Version::Fmi2) => "Real",
            (VarType::Real, Version::Fmi3) => "Float64",
            (VarType::Integer, Version::Fmi2) => "Integer",
            (VarType::Integer, Version::Fmi3) => "Int32",
            (VarType::Boolean, _) => "Boolean",
            (VarType::Enumeration(_), _) => "Enumeration",
        }
    }
}

/// A declared enumeration type: the modes of the outputs, or the choices of a parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EnumType {
    Mode,
    Choice(ParamId),
}

impl EnumType {
    /// Every enumeration type the variables use, in table order.
    pub fn all() -> Vec<EnumType> {
        let mut v = Vec::new();
        for var in variables() {
            if let VarType::Enumeration(e) = var.ty
                && !v.contains(&e)
            {
                v.push(e);
            }
        }
        v
    }

    /// The type's name: `Mode`, or the parameter's name capitalised (`Method`).
    pub fn name(self) -> String {
        match self {
            EnumType::Mode => "Mode".into(),
            EnumType::Choice(id) => {
                let name = id.spec().name;
                let mut c = name.rsplit('.').next().unwrap_or(name).chars();
                c.next().map(|f| f.to_uppercase().chain(c).collect()).unwrap_or_default()
            }
        }
    }

    /// Items `(name, value, description)`, values 1-based.
    pub fn items(self) -> Vec<(&'static str, i32, &'static str)> {
        match self {
            EnumType::Mode => Mode::ALL
                .iter()
                .map(|m| {
                    let d = match m {
                        Mode::Rest => "released, not moving (slope too gentle to start)",
                        Mode::Extend => "moving, extending (active pressure)",
                        Mode::Contract => "moving, contracting (passive pressure)",
                        Mode::Stick => "moving, rigid along this axis",
                        Mode::Deposited => "stopped after moving, held by static friction",
                    };
                    (m.name(), m.code(), d)
                })
                .collect(),
            EnumType::Choice(id) => match id.spec().kind {
                ParamKind::Choice { names } => names.iter().zip(1..).map(|(n, v)| (*n, v, "")).collect(),
                _ => Vec::new(),
            },
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
    Local,
    Independent,
}

impl Causality {
    pub fn name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::Independent => "independent",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Fixed,
    Discrete,
    Continuous,
}

impl Variability {
    pub fn name(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Calculated,
}

impl Initial {
    pub fn name(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Calculated => "calculated",
        }
    }
}

/// Which setting of the FMU: a row of the core's parameter table, or one of the FMU's
/// station-slot settings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum SettingId {
    Param(ParamId),
    /// How many probe slots are in use (the first ones).
    ProbeCount,
    /// Probe slot `k`'s position from the release centre, down-slope and across [m].
    ProbeX(u8),
    ProbeY(u8),
    /// How many section slots are in use.
    SectionCount,
    /// Section slot `k`'s down-slope position from the release centre [m].
    SectionX(u8),
}

impl From<ParamId> for SettingId {
    fn from(id: ParamId) -> Self {
        SettingId::Param(id)
    }
}

/// A station-slot setting: the FMU follows a fixed number of probes and sections (the scenario
/// file lists its own), so which are in use and where are FMU parameters of their own.
#[derive(Debug, Clone, Copy)]
pub struct SlotSpec {
    pub id: SettingId,
    pub name: &'static str,
    pub description: &'static str,
    pub kind: ParamKind,
}

/// One parameter or input of the FMU: a row of the core's parameter table or a slot setting.
#[derive(Debug, Clone, Copy)]
pub enum Setting {
    Param(&'static ParamSpec),
    Slot(&'static SlotSpec),
}

impl Setting {
    pub fn id(self) -> SettingId {
        match self {
            Setting::Param(p) => SettingId::Param(p.id),
            Setting::Slot(s) => s.id,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Setting::Param(p) => p.name,
            Setting::Slot(s) => s.name,
        }
    }

    pub fn description(self) -> &'static str {
        match self {
            Setting::Param(p) => p.description,
            Setting::Slot(s) => s.description,
        }
    }

    /// The unit, range or choices.
    pub fn kind(self) -> ParamKind {
        match self {
            Setting::Param(p) => p.kind,
            Setting::Slot(s) => s.kind,
        }
    }

    /// An input a master may change between steps, or a fixed parameter.
    pub fn fmi(self) -> Fmi {
        match self {
            Setting::Param(p) => p.fmi,
            Setting::Slot(_) => Fmi::Parameter,
        }
    }

    /// The accepted values (SI).
    pub fn si_range(self) -> Range {
        self.kind().si_range()
    }

    /// Checks a value (SI): the message names the FMU variable, the value and the range.
    pub fn check(self, v: f64) -> Result<(), String> {
        match self {
            Setting::Param(p) => p.check(v).map_err(|e| core_error(&e)),
            Setting::Slot(s) if s.kind.accepts(v) => Ok(()),
            Setting::Slot(s) => {
                Err(format!("`{}` = {} is out of range: allowed {}", s.name, s.kind.show(v), s.kind.allowed()))
            }
        }
    }
}

/// Farthest a probe or section slot may lie from the release centre [m].
const STATION_REACH_M: f64 = 1e7;

/// How many slot settings there are: a count and positions per probe and per section.
const N_SLOT_SETTINGS: usize = 1 + 2 * PROBES + 1 + SECTIONS;

/// The id of slot setting `k`, in the FMU's order: `probe_count`, each probe's x and y,
/// `section_count`, each section's x.
const fn slot_id(k: usize) -> SettingId {
    let probes = 1 + 2 * PROBES;
    if k == 0 {
        SettingId::ProbeCount
    } else if k < probes {
        let j = ((k - 1) / 2) as u8;
        if (k - 1).is_multiple_of(2) { SettingId::ProbeX(j) } else { SettingId::ProbeY(j) }
    } else if k == probes {
        SettingId::SectionCount
    } else {
        SettingId::SectionX((k - probes - 1) as u8)
    }
}

/// The name and description of a slot setting: a position is named as the scenario file's key
/// of it, FMI's structured way (`[[probe]] x_m` of slot 1: `probe[1].x`, in metres).
fn slot_words(id: SettingId) -> (String, String) {
    let at = "position from the release centre of";
    let key = |table: &str, key: &str, k: u8| {
        let stem = FieldKey::of(table, key).expect("a key of the scenario's probes and sections").stem();
        format!("{table}[{k}].{stem}")
    };
    match id {
        SettingId::ProbeCount => {
            ("probe_count".into(), "how many of the probe slots are in use (probes 0 .. probe_count - 1)".into())
        }
        SettingId::ProbeX(k) => (key("probe", "x_m", k), format!("down-slope {at} probe {k}")),
        SettingId::ProbeY(k) => (key("probe", "y_m", k), format!("cross-slope {at} probe {k}")),
        SettingId::SectionCount => (
            "section_count".into(),
            "how many of the section slots are in use (sections 0 .. section_count - 1)".into(),
        ),
        SettingId::SectionX(k) => (key("section", "x_m", k), format!("down-slope {at} section {k}")),
        SettingId::Param(id) => (id.spec().name.into(), id.spec().description.into()),
    }
}

/// The slot settings, in the FMU's order ([`slot_id`]), their names formed once and held in
/// static memory ([`crate::inline`]).
fn slot_settings() -> &'static [SlotSpec; N_SLOT_SETTINGS] {
    type Name = InlineStr<96>;
    static WORDS: OnceLock<[(Name, Name); N_SLOT_SETTINGS]> = OnceLock::new();
    static SPECS: OnceLock<[SlotSpec; N_SLOT_SETTINGS]> = OnceLock::new();
    let words = WORDS.get_or_init(|| {
        let fit = |s: String| Name::new(&s).unwrap_or_else(|| panic!("`{s}` is longer than a table name may be"));
        std::array::from_fn(|k| {
            let (name, description) = slot_words(slot_id(k));
            (fit(name), fit(description))
        })
    });
    SPECS.get_or_init(|| {
        std::array::from_fn(|k| {
            let id = slot_id(k);
            let kind = match id {
                SettingId::ProbeCount => ParamKind::Count { range: Range { min: 0.0, max: PROBES as f64 } },
                SettingId::SectionCount => ParamKind::Count { range: Range { min: 0.0, max: SECTIONS as f64 } },
                _ => ParamKind::real_si("m", -STATION_REACH_M, STATION_REACH_M),
            };
            SlotSpec { id, name: words[k].0.as_str(), description: words[k].1.as_str(), kind }
        })
    })
}

/// Where a variable's value comes from.
#[derive(Debug, Clone, Copy)]
pub enum Role {
    /// A parameter or an input: a row of the core's parameter table, or a slot setting.
    Setting(Setting),
    /// An output of the core's table; `state` is its position in [`STATES`] if it is a
    /// continuous state.
    Output { output: &'static Output, state: Option<usize> },
    /// The time derivative of the continuous state `STATES[k]`.
    Derivative(usize),
    /// The event indicator `k` of [`indicators()`].
    Indicator(usize),
}

/// One FMU variable.
#[derive(Debug, Clone)]
pub struct Variable {
    pub name: &'static str,
    pub vr: u32,
    pub description: &'static str,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    /// SI unit as declared in `<UnitDefinitions>`; `None` for dimensionless and discrete.
    pub unit: Option<&'static str>,
    pub display_unit: Option<&'static str>,
    /// Accepted values of a parameter or an input (closed; what is declared is what is accepted).
    pub range: Option<Range>,
    pub role: Role,
}

impl Variable {
    /// 1-based index in `<ModelVariables>` (FMI 2.0's references in `<ModelStructure>`).
    pub fn index(&self) -> usize {
        variables().iter().position(|v| v.name == self.name).map_or(0, |k| k + 1)
    }
    /// The start value of a parameter or input.
    pub fn start(&self) -> Option<f64> {
        match self.role {
            Role::Setting(setting) => Some(Settings::default().get(setting.id())),
            _ => None,
        }
    }
    /// The setting, for a parameter or input.
    pub fn spec(&self) -> Option<Setting> {
        match self.role {
            Role::Setting(setting) => Some(setting),
            _ => None,
        }
    }
    /// The position in [`STATES`] of a continuous state.
    pub fn state(&self) -> Option<usize> {
        match self.role {
            Role::Output { state, .. } => state,
            _ => None,
        }
    }
}

/// How many event indicators the FMU has: the switches' and the arrivals'.
pub const N_INDICATORS: usize = INDICATORS.len() + ARRIVAL_INDICATORS.len();

/// The event indicators, in the order of the FMU's indicator vector: the switches of the
/// continuous view, then the arrival at each probe slot.
pub fn indicators() -> impl Iterator<Item = &'static IndicatorSpec> {
    INDICATORS.iter().chain(&ARRIVAL_INDICATORS)
}

/// The name of the core output that becomes the FMU's independent variable.
pub const INDEPENDENT: &str = "time";

/// The rows of the parameter table that are FMU variables.
fn fmi_rows() -> impl Iterator<Item = &'static ParamSpec> {
    PARAMETERS.iter().filter(|p| p.fmi != Fmi::No)
}

const fn count_fmi_rows() -> usize {
    let (mut n, mut i) = (0, 0);
    while i < PARAMETERS.len() {
        if !matches!(PARAMETERS[i].fmi, Fmi::No) {
            n += 1;
        }
        i += 1;
    }
    n
}

/// How many parameters and inputs the FMU has: the table's FMU rows, then the slot settings.
pub const N_SETTINGS: usize = count_fmi_rows() + N_SLOT_SETTINGS;

/// Every parameter and input, in the FMU's order: the table's FMU rows, then the slot settings.
pub fn settings() -> impl Iterator<Item = Setting> {
    fmi_rows().map(Setting::Param).chain(slot_settings().iter().map(Setting::Slot))
}

fn unit_of(u: &'static str) -> Option<&'static str> {
    match u {
        "" | "1" => None,
        u => Some(u),
    }
}

fn build() -> Vec<Variable> {
    let mut v: Vec<Variable> = Vec::new();
    for setting in settings() {
        let (ty, unit, display_unit) = match (setting.kind(), setting.id()) {
            (ParamKind::Real { unit, display, .. }, _) => {
                (VarType::Real, unit_of(unit), (display != unit && !display.is_empty()).then_some(display))
            }
            (ParamKind::Choice { .. }, SettingId::Param(id)) => {
                (VarType::Enumeration(EnumType::Choice(id)), None, None)
            }
            (ParamKind::Count { .. } | ParamKind::Choice { .. }, _) => (VarType::Integer, None, None),
        };
        let (causality, variability, initial) = match setting.fmi() {
            Fmi::Input => (Causality::Input, Variability::Continuous, None),
            _ => (Causality::Parameter, Variability::Fixed, Some(Initial::Exact)),
        };
        v.push(Variable {
            name: setting.name(),
            vr: v.len() as u32,
            description: setting.description(),
            ty,
            causality,
            variability,
            initial,
            unit,
            display_unit,
            range: Some(setting.si_range()),
            role: Role::Setting(setting),
        });
    }
    for o in OUTPUTS {
        let (ty, variability) = match o.kind {
            Kind::Real => (VarType::Real, Variability::Continuous),
            Kind::Integer => (VarType::Integer, Variability::Discrete),
            Kind::Boolean => (VarType::Boolean, Variability::Discrete),
            Kind::Mode => (VarType::Enumeration(EnumType::Mode), Variability::Discrete),
        };
        let (causality, initial) = if o.name == INDEPENDENT {
            (Causality::Independent, None)
        } else {
            (Causality::Output, Some(Initial::Calculated))
        };
        let state = STATES.iter().position(|s| s.output == o.name);
        v.push(Variable {
            name: o.name,
            vr: v.len() as u32,
            description: o.description,
            ty,
            causality,
            variability,
            initial,
            unit: unit_of(o.unit),
            display_unit: None,
            range: None,
            role: Role::Output { output: o, state },
        });
    }
    for (k, s) in STATES.iter().enumerate() {
        let (name, unit) = derivative_name_and_unit(k);
        v.push(Variable {
            name,
            vr: v.len() as u32,
            description: s.derivative,
            ty: VarType::Real,
            causality: Causality::Local,
            variability: Variability::Continuous,
            initial: Some(Initial::Calculated),
            unit: Some(unit),
            display_unit: None,
            range: None,
            role: Role::Derivative(k),
        });
    }
    for (k, i) in indicators().enumerate() {
        v.push(Variable {
            name: i.name,
            vr: v.len() as u32,
            description: i.description,
            ty: VarType::Real,
            causality: Causality::Local,
            variability: Variability::Continuous,
            initial: Some(Initial::Calculated),
            unit: None,
            display_unit: None,
            range: None,
            role: Role::Indicator(k),
        });
    }
    v
}

/// How many variables the FMU has.
pub const N_VARIABLES: usize = N_SETTINGS + OUTPUTS.len() + STATES.len() + N_INDICATORS;

/// `der(name)` of the state `STATES[k]` and its unit (its state's per second), formed once, held
/// in static memory ([`crate::inline`]).
fn derivative_name_and_unit(k: usize) -> (&'static str, &'static str) {
    type Name = InlineStr<64>;
    static NAMES: OnceLock<[(Name, Name); STATES.len()]> = OnceLock::new();
    let names = NAMES.get_or_init(|| {
        std::array::from_fn(|k| {
            let state = STATES[k].output;
            let unit = OUTPUTS.iter().find(|o| o.name == state).map_or("1", |o| o.unit);
            let fit = |s: String| Name::new(&s).unwrap_or_else(|| panic!("`{s}` is longer than a table name may be"));
            (fit(format!("der({state})")), fit(crate::units::per_second(unit)))
        })
    });
    (names[k].0.as_str(), names[k].1.as_str())
}

/// Every variable, in `<ModelVariables>` order, with its pinned value reference
/// ([`crate::value_references`]). Held in
/// static memory, not on the heap ([`crate::inline`]).
pub fn variables() -> &'static [Variable] {
    static TABLE: OnceLock<[Variable; N_VARIABLES]> = OnceLock::new();
    TABLE.get_or_init(|| {
        let mut v = build();
        crate::value_references::assign(&mut v);
        v.try_into().unwrap_or_else(|v: Vec<Variable>| panic!("{} variables, not {N_VARIABLES}", v.len()))
    })
}

/// The variable with value reference `vr`: every get and set goes through here, so it is a table
/// indexed by value reference (they are numbered from 0 up, one per line of
/// fmu/value-references.txt, a removed variable's number left unused).
pub fn by_vr(vr: u32) -> Option<&'static Variable> {
    static AT: OnceLock<Vec<Option<usize>>> = OnceLock::new();
    let at = AT.get_or_init(|| {
        let mut at = vec![None; variables().iter().map(|v| v.vr as usize + 1).max().unwrap_or(0)];
        for (k, v) in variables().iter().enumerate() {
            at[v.vr as usize] = Some(k);
        }
        at
    });
    at.get(vr as usize).copied().flatten().map(|k| &variables()[k])
}

/// The variable named `name`.
pub fn by_name(name: &str) -> Option<&'static Variable> {
    variables().iter().find(|v| v.name == name)
}

/// The variable of a setting (a parameter-table row or a slot setting).
pub fn of_param(id: impl Into<SettingId>) -> Option<&'static Variable> {
    let id = id.into();
    variables().iter().find(|v| v.spec().is_some_and(|s| s.id() == id))
}

/// The variables of the continuous states, in the order of [`STATES`].
pub fn state_variables() -> impl Iterator<Item = &'static Variable> {
    (0..STATES.len()).filter_map(|k| variables().iter().find(|v| v.state() == Some(k)))
}

/// The values of every parameter and input (SI), in the FMU's order of [`settings()`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Settings {
    values: [f64; N_SETTINGS],
}

/// What the FMU takes from the default scenario ([`Scenario::default_physical`]): its settings'
/// start values, and the run settings the FMU has no variable for (the end time and output
/// interval, which only make its plan whole: the master's experiment ends the run).
struct Defaults {
    settings: Settings,
    t_end_s: f64,
    output_dt_s: f64,
}

fn defaults() -> &'static Defaults {
    static DEFAULTS: OnceLock<Defaults> = OnceLock::new();
    DEFAULTS.get_or_init(|| {
        let scenario = Scenario::default_physical();
        let si = |id: ParamId| scenario.inputs.si(id).unwrap_or(f64::NAN);
        let mut values = [0.0; N_SETTINGS];
        for (v, setting) in values.iter_mut().zip(settings()) {
            if let SettingId::Param(id) = setting.id() {
                *v = si(id);
            }
        }
        Defaults { settings: Settings { values }, t_end_s: si(ParamId::TEndS), output_dt_s: si(ParamId::OutputDtS) }
    })
}

impl Default for Settings {
    /// The default scenario's values (`examples/physical_100m.toml`, through the core's
    /// [`Scenario::default_physical`]); no slot in use.
    fn default() -> Self {
        defaults().settings
    }
}

impl Settings {
    /// Where `id`'s value is held: its position among the settings (every get and set, and each
    /// step's inputs, go through here). A parameter-table row is found by its index, in a table
    /// made once; the few slot settings follow the rows, in their own order.
    fn position(id: SettingId) -> Option<usize> {
        /// Each parameter-table row's position among the settings, made at compile time.
        const ROWS: [Option<usize>; ParamId::COUNT] = {
            let mut at = [None; ParamId::COUNT];
            let (mut k, mut i) = (0, 0);
            while i < PARAMETERS.len() {
                if !matches!(PARAMETERS[i].fmi, Fmi::No) {
                    at[PARAMETERS[i].id.index()] = Some(k);
                    k += 1;
                }
                i += 1;
            }
            at
        };
        match id {
            SettingId::Param(p) => ROWS[p.index()],
            slot => slot_settings().iter().position(|s| s.id == slot).map(|j| count_fmi_rows() + j),
        }
    }

    /// The value of a parameter or input (NaN for a row that is not an FMU variable).
    pub fn get(&self, id: impl Into<SettingId>) -> f64 {
        Self::position(id.into()).map_or(f64::NAN, |k| self.values[k])
    }

    /// Stores a value already checked against its setting's range.
    pub fn set(&mut self, id: impl Into<SettingId>, v: f64) {
        if let Some(k) = Self::position(id.into()) {
            self.values[k] = v;
        }
    }

    /// Every value against its setting's range (a deserialized state).
    pub fn check(&self) -> Result<(), String> {
        for (k, setting) in settings().enumerate() {
            setting.check(self.values[k])?;
        }
        Ok(())
    }

    /// The plan of the run: the FMU's values written into a physical scenario (the default
    /// scenario's end time and output interval make it whole), `run.rtol` replaced by the
    /// experiment's tolerance when one was given, validated by the core's one builder.
    pub fn plan(&self, tolerance: Option<f64>) -> Result<Plan, ParameterError> {
        let d = defaults();
        let mut inputs = Inputs::new(Form::Physical);
        for (k, spec) in fmi_rows().enumerate() {
            inputs.set_si(spec.id, self.values[k])?;
        }
        inputs.set_si(ParamId::TEndS, d.t_end_s)?;
        inputs.set_si(ParamId::OutputDtS, d.output_dt_s)?;
        if let Some(t) = tolerance {
            inputs.set_si(ParamId::Rtol, t)?;
        }
        inputs.plan()
    }

    /// The probes and sections the settings ask for: the first `probe_count` and `section_count`
    /// slots, in metres from the release centre, named `probe_K` and `section_K`.
    pub fn field(&self) -> Result<FieldSetup, String> {
        use SettingId::*;
        for id in [ProbeCount, SectionCount] {
            let setting = of_param(id).and_then(Variable::spec).expect("a slot count is a setting");
            setting.check(self.get(id))?;
        }
        let probes = (0..self.get(ProbeCount) as u8)
            .map(|k| ProbeSpec {
                name: format!("probe_{k}"),
                x: Length::Metres(self.get(ProbeX(k))),
                y: Length::Metres(self.get(ProbeY(k))),
            })
            .collect();
        let sections = (0..self.get(SectionCount) as u8)
            .map(|k| SectionSpec { name: format!("section_{k}"), x: Length::Metres(self.get(SectionX(k))) })
            .collect();
        Ok(FieldSetup { probes, sections, ..FieldSetup::default() })
    }

    /// The tunables of the inputs, for a run whose fixed parameters are `params`.
    pub fn tunables(&self, params: &Parameters) -> Tunables {
        use ParamId::*;
        Tunables {
            zeta: self.get(Slope),
            delta_front: self.get(BedFront),
            delta_rear: self.get(BedRear),
            xi: xi_from_physical(self.get(VoellmyXi), params.eps_x, params.scales.gravity),
        }
    }
}

/// A core validation error in the FMU's words: each parameter named by its FMU variable.
pub fn core_error(e: &ParameterError) -> String {
    e.render(&|id| of_param(id).map_or(id.spec().name, |v| v.name).to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_references_and_names_are_unique() {
        let v = variables();
        for var in v {
            assert_eq!(by_vr(var.vr).unwrap().name, var.name);
            assert_eq!(v.iter().filter(|w| w.name == var.name).count(), 1, "{} twice", var.name);
        }
        let max = v.iter().map(|w| w.vr).max().unwrap();
        assert!(by_vr(max + 1).is_none() && by_vr(u32::MAX).is_none());
        // The look-up is a table indexed by value reference: the numbers stay dense.
        assert!((max as usize) < 2 * N_VARIABLES, "value references up to {max} for {N_VARIABLES} variables");
    }

    /// Every setting is held where `settings()` lists it, and a table row that is no FMU
    /// variable has no place (its value reads as NaN).
    #[test]
    fn each_setting_is_found_at_its_place() {
        for (k, setting) in settings().enumerate() {
            assert_eq!(Settings::position(setting.id()), Some(k), "{:?}", setting.id());
        }
        for row in PARAMETERS.iter().filter(|p| p.fmi == Fmi::No) {
            assert_eq!(Settings::position(row.id.into()), None, "{:?}", row.id);
            assert!(defaults().settings.get(row.id).is_nan());
        }
    }

    #[test]
    fn the_parameters_and_inputs_are_the_tables_fmu_rows_with_its_ranges_and_units() {
        let settings: Vec<&Variable> = variables().iter().filter(|v| v.spec().is_some()).collect();
        let rows: Vec<&ParamSpec> = PARAMETERS.iter().filter(|p| p.fmi != Fmi::No).collect();
        assert_eq!(settings.len(), rows.len() + N_SLOT_SETTINGS);
        assert_eq!(settings.len(), N_SETTINGS);
        for (v, p) in settings.iter().zip(rows) {
            assert_eq!(v.name, p.name);
            assert_eq!(v.range, Some(p.si_range()));
            assert_eq!(v.causality == Causality::Input, p.fmi == Fmi::Input);
        }
        let slope = by_name("slope.angle").unwrap();
        assert_eq!((slope.unit, slope.display_unit), (Some("rad"), Some("deg")));
        assert_eq!(by_name("run.max_steps").unwrap().ty, VarType::Integer);
        assert_eq!(EnumType::Choice(ParamId::Method).name(), "Method");
    }

    #[test]
    fn every_core_output_is_a_variable_with_its_unit_and_every_state_has_a_derivative() {
        for o in OUTPUTS {
            let var = by_name(o.name).unwrap_or_else(|| panic!("{} missing", o.name));
            assert!(matches!(var.role, Role::Output { output, .. } if output.name == o.name));
            assert_eq!(var.unit.unwrap_or("1"), if o.unit.is_empty() { "1" } else { o.unit });
        }
        assert_eq!(variables().iter().filter(|v| v.causality == Causality::Independent).count(), 1);
        assert_eq!(state_variables().count(), STATES.len());
        for s in STATES {
            let d = by_name(&format!("der({})", s.output)).unwrap();
            assert_eq!(d.unit, Some("1/s"));
        }
    }

    #[test]
    fn start_values_lie_in_their_ranges_and_validate() {
        for v in variables() {
            if let (Some(s), Some(r)) = (v.start(), v.range) {
                assert!(r.contains(s), "{} start {} outside {}", v.name, s, r.describe());
            }
        }
        Settings::default().check().unwrap();
        Settings::default().plan(None).unwrap();
    }

    #[test]
    fn the_defaults_are_the_default_scenarios_and_the_plan_is_the_core_builders() {
        let s = Scenario::default_physical();
        let d = Settings::default();
        for spec in fmi_rows() {
            assert_eq!(d.get(spec.id).to_bits(), s.inputs.si(spec.id).unwrap().to_bits(), "{}", spec.name);
        }
        assert_eq!(d.plan(None).unwrap(), s.plan());
        let mut m = d;
        m.set(ParamId::Method, 4.0);
        assert_eq!(m.plan(None).unwrap().options.method, avalanche_simsol::Method::Rodas4);
        assert_eq!(m.plan(Some(1e-5)).unwrap().options.tol.rtol, 1e-5);
        // A method code out of range is an error, never a silent dopri5.
        m.set(ParamId::Method, 9.0);
        assert!(core_error(&m.plan(None).unwrap_err()).contains("`run.method`"));
    }

    /// Every parameter, input and output of the FMU is a name of the one names table (the
    /// README's), a slot's with its index as `[K]`.
    #[test]
    fn every_variable_is_named_as_the_names_table_says() {
        let table = avalanche_simsol::names::name_table();
        let generic = |name: &str| {
            let mut out = String::new();
            let mut rest = name;
            while let Some(i) = rest.find('[') {
                let j = rest[i..].find(']').map_or(rest.len(), |j| i + j);
                out.push_str(&rest[..i]);
                out.push_str("[K]");
                rest = &rest[(j + 1).min(rest.len())..];
            }
            out + rest
        };
        for v in variables().iter().filter(|v| matches!(v.role, Role::Setting(_) | Role::Output { .. })) {
            if matches!(v.name, "probe_count" | "section_count") {
                continue; // the FMU's own: how many slots are in use
            }
            let cell = format!("| `{}`", generic(v.name));
            assert!(table.contains(&cell), "{} is not in the names table", v.name);
        }
    }

    #[test]
    fn there_is_a_slot_setting_per_probe_and_section_slot() {
        for k in 0..PROBES as u8 {
            assert_eq!(of_param(SettingId::ProbeX(k)).unwrap().name, format!("probe[{k}].x"));
            assert_eq!(of_param(SettingId::ProbeY(k)).unwrap().name, format!("probe[{k}].y"));
        }
        for k in 0..SECTIONS as u8 {
            assert_eq!(of_param(SettingId::SectionX(k)).unwrap().name, format!("section[{k}].x"));
        }
        let count = of_param(SettingId::ProbeCount).unwrap();
        assert_eq!(count.range, Some(Range { min: 0.0, max: PROBES as f64 }));
        let e = count.spec().unwrap().check(5.0).unwrap_err();
        assert_eq!(e, "`probe_count` = 5 is out of range: allowed a whole number in [0, 4]");
        let mut s = Settings::default();
        s.set(SettingId::ProbeCount, 2.0);
        s.set(SettingId::ProbeX(1), 800.0);
        let f = s.field().unwrap();
        assert_eq!((f.probes.len(), f.sections.len()), (2, 0));
        assert_eq!((f.probes[1].name.as_str(), f.probes[1].x), ("probe_1", Length::Metres(800.0)));
    }

    #[test]
    fn core_errors_name_fmu_variables() {
        let mut s = Settings::default();
        s.set(ParamId::BedFront, 60f64.to_radians());
        let e = core_error(&s.plan(None).unwrap_err());
        assert!(e.contains("`friction.bed_front`") && e.contains("`friction.internal`"), "{e}");
    }
}
