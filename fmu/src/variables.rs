//! The table of FMU variables: the parameters and inputs defined here, then one variable for
//! every line of the core's [`OUTPUTS`] table. Getters, setters, range checks, value references,
//! `modelDescription.xml` and the GUID are all derived from [`variables()`].

use avalanche_simsol::model::params::{PhysicalInputs, xi_from_physical};
use avalanche_simsol::model::{ParameterError, Parameters, Tunables};
use avalanche_simsol::outputs::{Kind, OUTPUTS, Output};
use avalanche_simsol::simulation::Options;
use avalanche_simsol::{Method, Model, Tolerances};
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
    pub fn name(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::Enumeration(_) => "Enumeration",
        }
    }
}

/// The declared enumeration types.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EnumType {
    /// The modes of [`avalanche_simsol::Mode`], 1-based.
    Mode,
    /// The integration methods of [`Method`], 1-based.
    Method,
}

impl EnumType {
    pub const ALL: [EnumType; 2] = [EnumType::Mode, EnumType::Method];
    pub fn name(self) -> &'static str {
        match self {
            EnumType::Mode => "Mode",
            EnumType::Method => "Method",
        }
    }
    /// Items `(name, value, description)`.
    pub fn items(self) -> Vec<(&'static str, i32, &'static str)> {
        match self {
            EnumType::Mode => avalanche_simsol::Mode::ALL
                .iter()
                .map(|m| {
                    let d = match m {
                        avalanche_simsol::Mode::Rest => "released, not moving (slope too gentle to start)",
                        avalanche_simsol::Mode::Extend => "moving, extending (active pressure)",
                        avalanche_simsol::Mode::Contract => "moving, contracting (passive pressure)",
                        avalanche_simsol::Mode::Stick => "moving, rigid along this axis",
                        avalanche_simsol::Mode::Deposited => "stopped after moving, held by static friction",
                    };
                    (m.name(), m.code(), d)
                })
                .collect(),
            EnumType::Method => Method::ALL
                .iter()
                .map(|m| {
                    let d = match m {
                        Method::Rk4 => "classical Runge-Kutta 4, fixed step",
                        Method::Dopri5 => "Dormand-Prince 5(4), adaptive (default)",
                        Method::Dop853 => "Dormand-Prince 8(5,3), adaptive, for tight tolerances",
                        Method::Rodas4 => "RODAS4 Rosenbrock, L-stable, adaptive",
                        Method::Auto => "DOPRI5 with stiffness detection, switching to RODAS4",
                    };
                    (m.name(), method_code(*m), d)
                })
                .collect(),
        }
    }
}

/// The Enumeration value of a method (1-based).
pub fn method_code(m: Method) -> i32 {
    Method::ALL.iter().position(|x| *x == m).map_or(0, |i| i as i32 + 1)
}

/// The method of an Enumeration value.
pub fn method_of_code(code: i32) -> Option<Method> {
    usize::try_from(code).ok().and_then(|c| c.checked_sub(1)).and_then(|i| Method::ALL.get(i).copied())
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
    Independent,
}

impl Causality {
    pub fn name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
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

/// The values a variable accepts. Bounds may be infinite; an infinite value is accepted only
/// when the closed bound is itself infinite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    pub min: f64,
    pub min_open: bool,
    pub max: f64,
    pub max_open: bool,
}

impl Range {
    const fn new(min: f64, min_open: bool, max: f64, max_open: bool) -> Range {
        Range { min, min_open, max, max_open }
    }
    pub fn contains(&self, v: f64) -> bool {
        !v.is_nan()
            && if self.min_open { v > self.min } else { v >= self.min }
            && if self.max_open { v < self.max } else { v <= self.max }
    }
    /// Written as an interval, e.g. `(0.0, inf)` or `[0.0, 1.5707963267948966)`.
    pub fn describe(&self) -> String {
        let b = |v: f64| format!("{v:?}");
        format!(
            "{}{}, {}{}",
            if self.min_open { "(" } else { "[" },
            b(self.min),
            b(self.max),
            if self.max_open { ")" } else { "]" }
        )
    }
}

const POSITIVE: Range = Range::new(0.0, true, f64::INFINITY, true);
const NON_NEGATIVE: Range = Range::new(0.0, false, f64::INFINITY, true);
const HALF_PI: f64 = std::f64::consts::FRAC_PI_2;

/// The parameters (fixed, set before the run).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Param {
    SemiLength,
    SemiWidth,
    Height,
    Gravity,
    InternalFriction,
    InitialSpeed,
    Method,
    Rtol,
    Atol,
}

/// The inputs (a master may change them between steps).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Input {
    Slope,
    BedFront,
    BedRear,
    VoellmyXi,
}

/// Where a variable's value lives.
#[derive(Debug, Clone, Copy)]
pub enum Role {
    Param(Param),
    Input(Input),
    Output(&'static Output),
}

/// One FMU variable.
#[derive(Debug, Clone, Copy)]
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
    /// Accepted values of a Real parameter or input (and of an Enumeration, as codes).
    pub range: Option<Range>,
    pub role: Role,
}

impl Variable {
    /// 1-based index in `<ModelVariables>`.
    pub fn index(&self) -> usize {
        self.vr as usize + 1
    }
    /// The start value of a parameter or input.
    pub fn start(&self) -> Option<f64> {
        let s = Settings::default();
        match self.role {
            Role::Param(p) => Some(s.param(p)),
            Role::Input(i) => Some(s.input(i)),
            Role::Output(_) => None,
        }
    }
    /// Whether a master may set the variable in a state where setting is legal at all.
    pub fn settable(&self, initialized: bool) -> bool {
        match self.role {
            Role::Param(_) => !initialized,
            Role::Input(_) => true,
            Role::Output(_) => false,
        }
    }
}

struct Def {
    name: &'static str,
    description: &'static str,
    ty: VarType,
    unit: Option<&'static str>,
    display_unit: Option<&'static str>,
    range: Range,
}

fn param_def(p: Param) -> Def {
    let real = |name, description, unit, display_unit, range| Def {
        name,
        description,
        ty: VarType::Real,
        unit,
        display_unit,
        range,
    };
    match p {
        Param::SemiLength => {
            real("release_semi_length", "L_x: down-slope semi-axis of the pile at release", Some("m"), None, POSITIVE)
        }
        Param::SemiWidth => {
            real("release_semi_width", "L_y: cross-slope semi-axis of the pile at release", Some("m"), None, POSITIVE)
        }
        Param::Height => {
            real("release_height", "H: height of the pile at its centre at release", Some("m"), None, POSITIVE)
        }
        Param::Gravity => real("gravity", "gravitational acceleration", Some("m/s2"), None, POSITIVE),
        Param::InternalFriction => real(
            "internal_friction",
            "internal friction angle phi (mean bed friction must not exceed it)",
            Some("rad"),
            Some("deg"),
            Range::new(0.0, true, HALF_PI, true),
        ),
        Param::InitialSpeed => {
            real("initial_speed", "initial down-slope speed of the centre of mass", Some("m/s"), None, NON_NEGATIVE)
        }
        Param::Method => Def {
            name: "method",
            description: "integration method",
            ty: VarType::Enumeration(EnumType::Method),
            unit: None,
            display_unit: None,
            range: Range::new(1.0, false, Method::ALL.len() as f64, false),
        },
        Param::Rtol => real(
            "rtol",
            "relative tolerance of the adaptive integrators (a tolerance given to fmi2SetupExperiment replaces it)",
            None,
            None,
            Range::new(1e-15, false, 1.0, true),
        ),
        // atol = 0 is refused: a state component held at exactly 0 (g' in stick, the rates of a
        // deposit) makes the core's error norm 0/0 (see fmu/CORE_REQUESTS.md).
        Param::Atol => real(
            "atol",
            "absolute tolerance of the adaptive integrators (dimensionless state), > 0",
            None,
            None,
            Range::new(0.0, true, 1.0, true),
        ),
    }
}

fn input_def(i: Input) -> Def {
    let angle = |name, description| Def {
        name,
        description,
        ty: VarType::Real,
        unit: Some("rad"),
        display_unit: Some("deg"),
        range: Range::new(0.0, false, HALF_PI, true),
    };
    match i {
        Input::Slope => angle("slope", "slope angle zeta of the plane (lower it to let the pile run out and deposit)"),
        Input::BedFront => angle("bed_friction_front", "bed friction angle at the front of the pile"),
        Input::BedRear => angle("bed_friction_rear", "bed friction angle at the rear of the pile"),
        Input::VoellmyXi => Def {
            name: "voellmy_xi",
            description: "Voellmy drag coefficient xi (inf: no drag)",
            ty: VarType::Real,
            unit: Some("m/s2"),
            display_unit: None,
            range: Range::new(0.0, true, f64::INFINITY, false),
        },
    }
}

const PARAMS: [Param; 9] = [
    Param::SemiLength,
    Param::SemiWidth,
    Param::Height,
    Param::Gravity,
    Param::InternalFriction,
    Param::InitialSpeed,
    Param::Method,
    Param::Rtol,
    Param::Atol,
];
const INPUTS: [Input; 4] = [Input::Slope, Input::BedFront, Input::BedRear, Input::VoellmyXi];

/// The name of the core output that becomes the FMU's independent variable.
pub const INDEPENDENT: &str = "time";

fn build() -> Vec<Variable> {
    let mut v = Vec::new();
    let push = |v: &mut Vec<Variable>, d: Def, causality, variability, initial, role| {
        let vr = v.len() as u32;
        v.push(Variable {
            name: d.name,
            vr,
            description: d.description,
            ty: d.ty,
            causality,
            variability,
            initial,
            unit: d.unit,
            display_unit: d.display_unit,
            range: Some(d.range),
            role,
        });
    };
    for p in PARAMS {
        push(&mut v, param_def(p), Causality::Parameter, Variability::Fixed, Some(Initial::Exact), Role::Param(p));
    }
    for i in INPUTS {
        push(&mut v, input_def(i), Causality::Input, Variability::Continuous, None, Role::Input(i));
    }
    for o in OUTPUTS {
        let (ty, variability) = match o.kind {
            Kind::Real => (VarType::Real, Variability::Continuous),
            Kind::Integer => (VarType::Integer, Variability::Discrete),
            Kind::Boolean => (VarType::Boolean, Variability::Discrete),
            Kind::Mode => (VarType::Enumeration(EnumType::Mode), Variability::Discrete),
        };
        let unit = match o.unit {
            "" | "1" => None,
            u => Some(u),
        };
        let (causality, initial) = if o.name == INDEPENDENT {
            (Causality::Independent, None)
        } else {
            (Causality::Output, Some(Initial::Calculated))
        };
        let vr = v.len() as u32;
        v.push(Variable {
            name: o.name,
            vr,
            description: o.description,
            ty,
            causality,
            variability,
            initial,
            unit,
            display_unit: None,
            range: None,
            role: Role::Output(o),
        });
    }
    v
}

/// Every variable, in `<ModelVariables>` order; the value reference is the position.
pub fn variables() -> &'static [Variable] {
    static TABLE: OnceLock<Vec<Variable>> = OnceLock::new();
    TABLE.get_or_init(build)
}

/// The variable with value reference `vr`.
pub fn by_vr(vr: u32) -> Option<&'static Variable> {
    variables().get(vr as usize)
}

/// The variable named `name`.
pub fn by_name(name: &str) -> Option<&'static Variable> {
    variables().iter().find(|v| v.name == name)
}

/// The FMU name of a parameter or input.
pub fn param_name(p: Param) -> &'static str {
    param_def(p).name
}
pub fn input_name(i: Input) -> &'static str {
    input_def(i).name
}

/// The values of every parameter and input: what the master has set.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Settings {
    pub semi_length: f64,
    pub semi_width: f64,
    pub height: f64,
    pub gravity: f64,
    pub internal_friction: f64,
    pub initial_speed: f64,
    pub method: Method,
    pub rtol: f64,
    pub atol: f64,
    pub slope: f64,
    pub bed_front: f64,
    pub bed_rear: f64,
    pub voellmy_xi: f64,
}

/// The start values: the default scenario `examples/physical_100m.toml` (a 100 m x 100 m pile,
/// 10 m high, on a 40° slope, the friction angles of the paper's Fig. 4, xi = 1000 m/s²).
impl Default for Settings {
    fn default() -> Self {
        let tol = Tolerances::default();
        Settings {
            semi_length: 100.0,
            semi_width: 100.0,
            height: 10.0,
            gravity: 9.81,
            internal_friction: 35f64.to_radians(),
            initial_speed: 0.0,
            method: Options::default().method,
            rtol: tol.rtol,
            atol: tol.atol,
            slope: 40f64.to_radians(),
            bed_front: 35f64.to_radians(),
            bed_rear: 25f64.to_radians(),
            voellmy_xi: 1000.0,
        }
    }
}

impl Settings {
    pub fn param(&self, p: Param) -> f64 {
        match p {
            Param::SemiLength => self.semi_length,
            Param::SemiWidth => self.semi_width,
            Param::Height => self.height,
            Param::Gravity => self.gravity,
            Param::InternalFriction => self.internal_friction,
            Param::InitialSpeed => self.initial_speed,
            Param::Method => method_code(self.method) as f64,
            Param::Rtol => self.rtol,
            Param::Atol => self.atol,
        }
    }

    pub fn input(&self, i: Input) -> f64 {
        match i {
            Input::Slope => self.slope,
            Input::BedFront => self.bed_front,
            Input::BedRear => self.bed_rear,
            Input::VoellmyXi => self.voellmy_xi,
        }
    }

    /// Stores a value already checked against the variable's range.
    pub fn set(&mut self, role: Role, v: f64) {
        match role {
            Role::Param(p) => match p {
                Param::SemiLength => self.semi_length = v,
                Param::SemiWidth => self.semi_width = v,
                Param::Height => self.height = v,
                Param::Gravity => self.gravity = v,
                Param::InternalFriction => self.internal_friction = v,
                Param::InitialSpeed => self.initial_speed = v,
                Param::Method => {
                    if let Some(m) = method_of_code(v as i32) {
                        self.method = m;
                    }
                }
                Param::Rtol => self.rtol = v,
                Param::Atol => self.atol = v,
            },
            Role::Input(i) => match i {
                Input::Slope => self.slope = v,
                Input::BedFront => self.bed_front = v,
                Input::BedRear => self.bed_rear = v,
                Input::VoellmyXi => self.voellmy_xi = v,
            },
            Role::Output(_) => {}
        }
    }

    /// The core's physical inputs.
    pub fn physical(&self) -> PhysicalInputs {
        PhysicalInputs {
            semi_length_m: self.semi_length,
            semi_width_m: self.semi_width,
            height_m: self.height,
            gravity_m_per_s2: self.gravity,
            slope_rad: self.slope,
            internal_friction_rad: self.internal_friction,
            bed_front_rad: self.bed_front,
            bed_rear_rad: self.bed_rear,
            voellmy_xi_m_per_s2: self.voellmy_xi,
            u0_m_per_s: self.initial_speed,
        }
    }

    /// Validated parameters and options, with `rtol` replaced by the experiment's tolerance when
    /// one was given.
    pub fn parameters(&self, tolerance: Option<f64>) -> Result<(Parameters, Options), String> {
        let params = Parameters::from_physical(&self.physical()).map_err(|e| core_error(&e))?;
        let defaults = Options::default();
        let opts = Options {
            method: self.method,
            tol: Tolerances { rtol: tolerance.unwrap_or(self.rtol), atol: self.atol, ..defaults.tol },
            model: Model::Spreading,
            ..defaults
        };
        opts.validate().map_err(|e| core_error(&e))?;
        Ok((params, opts))
    }

    /// The tunables of the inputs, for a simulation whose fixed parameters are `params`.
    pub fn tunables(&self, params: &Parameters) -> Tunables {
        Tunables {
            zeta: self.slope,
            delta_front: self.bed_front,
            delta_rear: self.bed_rear,
            xi: xi_from_physical(self.voellmy_xi, params.eps_x, params.scales.gravity),
        }
    }
}

/// A core validation error in the FMU's words: the table's canonical names are the FMU's
/// variable names.
pub fn core_error(e: &ParameterError) -> String {
    e.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_references_are_positions_and_names_unique() {
        let v = variables();
        for (i, var) in v.iter().enumerate() {
            assert_eq!(var.vr as usize, i);
            assert_eq!(by_vr(var.vr).unwrap().name, var.name);
            assert_eq!(v.iter().filter(|w| w.name == var.name).count(), 1, "{} twice", var.name);
        }
        assert!(by_vr(v.len() as u32).is_none());
    }

    #[test]
    fn every_core_output_is_a_variable_with_its_unit() {
        for o in OUTPUTS {
            let var = by_name(o.name).unwrap_or_else(|| panic!("{} missing", o.name));
            assert!(matches!(var.role, Role::Output(x) if x.name == o.name));
            assert_eq!(var.unit.unwrap_or("1"), if o.unit.is_empty() { "1" } else { o.unit });
        }
        assert_eq!(variables().iter().filter(|v| v.causality == Causality::Independent).count(), 1);
    }

    #[test]
    fn start_values_lie_in_their_ranges_and_validate() {
        for v in variables() {
            if let (Some(s), Some(r)) = (v.start(), v.range) {
                assert!(r.contains(s), "{} start {} outside {}", v.name, s, r.describe());
            }
        }
        Settings::default().parameters(None).unwrap();
    }

    #[test]
    fn ranges_reject_nan_and_open_bounds() {
        assert!(!POSITIVE.contains(f64::NAN));
        assert!(!POSITIVE.contains(0.0));
        assert!(!POSITIVE.contains(f64::INFINITY));
        assert!(NON_NEGATIVE.contains(0.0));
        let xi = input_def(Input::VoellmyXi).range;
        assert!(xi.contains(f64::INFINITY));
        assert!(!xi.contains(f64::NEG_INFINITY));
        assert_eq!(xi.describe(), "(0.0, inf]");
    }

    #[test]
    fn method_codes_round_trip() {
        for m in Method::ALL {
            assert_eq!(method_of_code(method_code(m)), Some(m));
        }
        assert_eq!(method_of_code(0), None);
        assert_eq!(method_of_code(6), None);
        assert_eq!(method_of_code(-1), None);
    }

    #[test]
    fn core_errors_name_fmu_variables() {
        let s = Settings { bed_front: 60f64.to_radians(), ..Default::default() };
        let e = s.parameters(None).unwrap_err();
        assert!(e.contains("`bed_friction_front`") && e.contains("`internal_friction`"), "{e}");
    }
}
