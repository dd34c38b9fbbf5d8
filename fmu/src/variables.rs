//! The table of FMU variables, for every interface and version: one parameter or input per row of
//! the core's parameter table [`PARAMETERS`] with an FMU role, one output per line of the core's
//! [`OUTPUTS`], one derivative per continuous state of [`STATES`] and one variable per event
//! indicator: the switches' of [`INDICATORS`], then the probes' arrivals' of
//! [`ARRIVAL_INDICATORS`]. Getters, setters, range checks, value references, both
//! `modelDescription.xml` and their GUIDs are all derived from [`variables()`].

use crate::inline::InlineStr;
use crate::state_machine::Version;
use avalanche_simsol::Simulation;
use avalanche_simsol::continuous::{INDICATORS, IndicatorSpec, STATES};
use avalanche_simsol::field::Units;
use avalanche_simsol::field::stations::{ARRIVAL_INDICATORS, PROBES, SECTIONS, Stations};
use avalanche_simsol::model::params::{PhysicalInputs, xi_from_physical};
use avalanche_simsol::model::table::{Fmi, Kind as ParamKind, ParamSpec, Range};
use avalanche_simsol::model::{PARAMETERS, ParamId, ParameterError, Parameters, Tunables};
use avalanche_simsol::outputs::{Kind, OUTPUTS, Output};
use avalanche_simsol::simulation::Options;
use avalanche_simsol::{Method, Mode, Model, Tolerances};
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
                let mut c = id.spec().name.chars();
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

/// Where a variable's value comes from.
#[derive(Debug, Clone, Copy)]
pub enum Role {
    /// A parameter or an input: a row of the core's parameter table.
    Setting(&'static ParamSpec),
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
            Role::Setting(spec) => Some(Settings::default().get(spec.id)),
            _ => None,
        }
    }
    /// The row of the parameter table, for a parameter or input.
    pub fn spec(&self) -> Option<&'static ParamSpec> {
        match self.role {
            Role::Setting(spec) => Some(spec),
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

/// The start values the parameter table gives none for, or another one than the FMU's default
/// scenario `examples/physical_100m.toml` (a test compares): a 100 m × 100 m pile, 10 m high, on
/// a 40° slope, the friction angles of the paper's Fig. 4, ξ = 1000 m/s².
const SCENARIO_STARTS: &[(ParamId, f64)] = &[
    (ParamId::SemiLength, 100.0),
    (ParamId::SemiWidth, 100.0),
    (ParamId::Height, 10.0),
    (ParamId::InternalFriction, 35.0 * DEG),
    (ParamId::Slope, 40.0 * DEG),
    (ParamId::BedFront, 35.0 * DEG),
    (ParamId::BedRear, 25.0 * DEG),
    (ParamId::VoellmyXi, 1000.0),
];
const DEG: f64 = std::f64::consts::PI / 180.0;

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

/// How many parameters and inputs the FMU has.
pub const N_SETTINGS: usize = count_fmi_rows();

fn unit_of(u: &'static str) -> Option<&'static str> {
    match u {
        "" | "1" => None,
        u => Some(u),
    }
}

fn build() -> Vec<Variable> {
    let mut v: Vec<Variable> = Vec::new();
    for spec in fmi_rows() {
        let (ty, unit, display_unit) = match spec.kind {
            ParamKind::Real { unit, display, .. } => {
                (VarType::Real, unit_of(unit), (display != unit && !display.is_empty()).then_some(display))
            }
            ParamKind::Count { .. } => (VarType::Integer, None, None),
            ParamKind::Choice { .. } => (VarType::Enumeration(EnumType::Choice(spec.id)), None, None),
        };
        let (causality, variability, initial) = match spec.fmi {
            Fmi::Input => (Causality::Input, Variability::Continuous, None),
            _ => (Causality::Parameter, Variability::Fixed, Some(Initial::Exact)),
        };
        v.push(Variable {
            name: spec.name,
            vr: v.len() as u32,
            description: spec.description,
            ty,
            causality,
            variability,
            initial,
            unit,
            display_unit,
            range: Some(spec.si_range()),
            role: Role::Setting(spec),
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

/// The variable with value reference `vr` (binary search in the table's positions sorted by value
/// reference: every get and set goes through here).
pub fn by_vr(vr: u32) -> Option<&'static Variable> {
    static SORTED: OnceLock<[(u32, usize); N_VARIABLES]> = OnceLock::new();
    let sorted = SORTED.get_or_init(|| {
        let mut s: [(u32, usize); N_VARIABLES] = std::array::from_fn(|k| (variables()[k].vr, k));
        s.sort_unstable();
        s
    });
    sorted.binary_search_by_key(&vr, |(v, _)| *v).ok().map(|j| &variables()[sorted[j].1])
}

/// The variable named `name`.
pub fn by_name(name: &str) -> Option<&'static Variable> {
    variables().iter().find(|v| v.name == name)
}

/// The variable of a parameter-table row.
pub fn of_param(id: ParamId) -> Option<&'static Variable> {
    variables().iter().find(|v| v.spec().is_some_and(|s| s.id == id))
}

/// The variables of the continuous states, in the order of [`STATES`].
pub fn state_variables() -> impl Iterator<Item = &'static Variable> {
    (0..STATES.len()).filter_map(|k| variables().iter().find(|v| v.state() == Some(k)))
}

/// The values of every parameter and input (SI), in the order of the FMU's rows of the table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Settings {
    values: [f64; N_SETTINGS],
}

impl Default for Settings {
    fn default() -> Self {
        let mut values = [f64::NAN; N_SETTINGS];
        for (k, spec) in fmi_rows().enumerate() {
            values[k] = SCENARIO_STARTS
                .iter()
                .find(|(id, _)| *id == spec.id)
                .map(|(_, v)| *v)
                .or(spec.default_si())
                .unwrap_or(f64::NAN);
        }
        Settings { values }
    }
}

impl Settings {
    /// Where `id`'s value is held: its position among the rows with an FMU role, found by binary
    /// search in those rows sorted by id (every getter and each step's inputs go through here).
    fn position(id: ParamId) -> Option<usize> {
        static SORTED: OnceLock<[(ParamId, usize); N_SETTINGS]> = OnceLock::new();
        let sorted = SORTED.get_or_init(|| {
            let v: Vec<_> = fmi_rows().enumerate().map(|(k, s)| (s.id, k)).collect();
            let mut v: [(ParamId, usize); N_SETTINGS] =
                v.try_into().unwrap_or_else(|v: Vec<_>| panic!("{} FMU rows, not {N_SETTINGS}", v.len()));
            v.sort_unstable();
            v
        });
        sorted.binary_search_by(|(i, _)| i.cmp(&id)).ok().map(|j| sorted[j].1)
    }

    /// The value of a parameter or input (NaN for a row that is not an FMU variable).
    pub fn get(&self, id: ParamId) -> f64 {
        Self::position(id).map_or(f64::NAN, |k| self.values[k])
    }

    /// Stores a value already checked against its row's range.
    pub fn set(&mut self, id: ParamId, v: f64) {
        if let Some(k) = Self::position(id) {
            self.values[k] = v;
        }
    }

    /// Every value against its row's range (a deserialized state).
    pub fn check(&self) -> Result<(), ParameterError> {
        for (k, spec) in fmi_rows().enumerate() {
            spec.check(self.values[k])?;
        }
        Ok(())
    }

    /// The core's physical inputs.
    pub fn physical(&self) -> PhysicalInputs {
        use ParamId::*;
        PhysicalInputs {
            semi_length_m: self.get(SemiLength),
            semi_width_m: self.get(SemiWidth),
            height_m: self.get(Height),
            gravity_m_per_s2: self.get(Gravity),
            slope_rad: self.get(Slope),
            internal_friction_rad: self.get(InternalFriction),
            bed_front_rad: self.get(BedFront),
            bed_rear_rad: self.get(BedRear),
            voellmy_xi_m_per_s2: self.get(VoellmyXi),
            u0_m_per_s: self.get(InitialSpeed),
        }
    }

    /// The integration method chosen.
    pub fn method(&self) -> Method {
        let code = self.get(ParamId::Method);
        Method::ALL.get((code as usize).wrapping_sub(1)).copied().unwrap_or(Method::Dopri5)
    }

    /// Validated parameters and options, with `rtol` replaced by the experiment's tolerance when
    /// one was given.
    pub fn parameters(&self, tolerance: Option<f64>) -> Result<(Parameters, Options), ParameterError> {
        let params = Parameters::from_physical(&self.physical())?;
        let defaults = Options::default();
        let opts = Options {
            method: self.method(),
            tol: Tolerances {
                rtol: tolerance.unwrap_or(self.get(ParamId::Rtol)),
                atol: self.get(ParamId::Atol),
                ..defaults.tol
            },
            model: Model::Spreading,
            max_steps: self.get(ParamId::MaxSteps) as u64,
        };
        opts.validate()?;
        Ok((params, opts))
    }

    /// The probes and sections the settings ask for (the first `probe_count` and `section_count`
    /// slots, in metres from the release centre), followed in `sim` from its state on.
    pub fn stations(&self, sim: &Simulation) -> Result<Stations, String> {
        use ParamId::*;
        for id in [Density, ProbeCount, SectionCount] {
            id.spec().check(self.get(id)).map_err(|e| core_error(&e))?;
        }
        let density = self.get(Density);
        let units = Units::new(sim.params().scales, density);
        let slots = |count: ParamId, slots: usize| (0..slots).take(self.get(count) as usize);
        let probes: Vec<(f64, f64)> = slots(ProbeCount, PROBES)
            .map(|k| (units.x_of_m(self.get(ProbeX(k as u8))), units.y_of_m(self.get(ProbeY(k as u8)))))
            .collect();
        let sections: Vec<f64> =
            slots(SectionCount, SECTIONS).map(|k| units.x_of_m(self.get(SectionX(k as u8)))).collect();
        Stations::new(sim, &probes, &sections, density).map_err(|e| format!("the probes and sections: {e}"))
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
        assert!(by_vr(v.iter().map(|w| w.vr).max().unwrap() + 1).is_none());
    }

    #[test]
    fn the_parameters_and_inputs_are_the_tables_fmu_rows_with_its_ranges_and_units() {
        let settings: Vec<&Variable> = variables().iter().filter(|v| v.spec().is_some()).collect();
        let rows: Vec<&ParamSpec> = PARAMETERS.iter().filter(|p| p.fmi != Fmi::No).collect();
        assert_eq!(settings.len(), rows.len());
        assert_eq!(settings.len(), N_SETTINGS);
        for (v, p) in settings.iter().zip(rows) {
            assert_eq!(v.name, p.name);
            assert_eq!(v.range, Some(p.si_range()));
            assert_eq!(v.causality == Causality::Input, p.fmi == Fmi::Input);
        }
        let slope = by_name("slope").unwrap();
        assert_eq!((slope.unit, slope.display_unit), (Some("rad"), Some("deg")));
        assert_eq!(by_name("max_steps").unwrap().ty, VarType::Integer);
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
        Settings::default().parameters(None).unwrap();
    }

    #[test]
    fn core_errors_name_fmu_variables() {
        let mut s = Settings::default();
        s.set(ParamId::BedFront, 60f64.to_radians());
        let e = core_error(&s.parameters(None).unwrap_err());
        assert!(e.contains("`bed_friction_front`") && e.contains("`internal_friction`"), "{e}");
    }
}
