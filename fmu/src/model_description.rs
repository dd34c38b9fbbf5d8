//! Both `modelDescription.xml`, FMI 2.0 and FMI 3.0, from one generator over the variable table,
//! and their GUID / instantiation token (a hash of the description without it).
//!
//! Units come from the variables' units, their display units from the parameter table's; the
//! dependencies of `<ModelStructure>` are found by evaluating the model itself: each output's
//! function on a record with one state changed at a time, each derivative's right-hand side in
//! every deformation mode with one state or one input changed at a time.

use crate::inline::InlineStr;
use crate::log::Category;
use crate::state_machine::Version;
use crate::units;
use crate::variables::{Causality, EnumType, Initial, Role, Settings, VarType, Variable, state_variables, variables};
use avalanche_simsol::continuous::STATES;
use avalanche_simsol::field::stations::{PROBES, SECTIONS, Stations};
use avalanche_simsol::model::table::ParamKind;
use avalanche_simsol::model::{Axis, Coefficients, Deformation, State, rhs};
use avalanche_simsol::outputs::Record;
use std::fmt::Write;
use std::sync::OnceLock;

/// The model identifier: the name of the shared library in the archives and of the archives.
pub const MODEL_IDENTIFIER: &str = "avalanche_simsol";
pub const MODEL_NAME: &str = "avalanche_simsol";

/// The FMU's version: the workspace's (`[workspace.package] version` in Cargo.toml).
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// The licence, as Cargo declares it; both texts are in each archive's `documentation/licenses/`.
pub const LICENSE: &str = env!("CARGO_PKG_LICENSE");

/// The licence texts, `documentation/licenses/<name>` in each archive.
pub const LICENSE_TEXTS: [(&str, &str); 2] =
    [("LICENSE-MIT", include_str!("../../LICENSE-MIT")), ("LICENSE-APACHE", include_str!("../../LICENSE-APACHE"))];

/// `generationDateAndTime` of both descriptions: a fixed time, set by hand when the version is
/// raised, not the clock at generation, so that the shipped descriptions and the tokens hashed
/// from them are reproducible (a test checks the form).
pub const GENERATION_DATE_AND_TIME: &str = "2026-12-22T00:00:00Z";

/// The copyright notice: the first line of LICENSE-MIT.
pub fn copyright() -> &'static str {
    LICENSE_TEXTS[0].1.lines().next().unwrap_or_default().trim()
}

/// The author: the holder the copyright notice names (after its year).
pub fn author() -> &'static str {
    let c = copyright();
    c.find(|ch: char| ch.is_ascii_digit())
        .map_or(c, |k| c[k..].trim_start_matches(|ch: char| ch.is_ascii_digit()).trim())
}

/// The default experiment: the default scenario `examples/physical_100m.toml`.
pub const DEFAULT_STOP_TIME: f64 = 60.0;
pub const DEFAULT_STEP_SIZE: f64 = 0.5;

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// A Real written so that it reads back to the same f64 (`INF` for infinity, as xs:double).
pub fn real(v: f64) -> String {
    if v == f64::INFINITY {
        "INF".into()
    } else if v == f64::NEG_INFINITY {
        "-INF".into()
    } else {
        format!("{v:?}")
    }
}

/// The units the variables use, in table order, each with its display units and factors.
fn units_used() -> Vec<(String, Vec<(&'static str, f64)>)> {
    let mut out: Vec<(String, Vec<(&'static str, f64)>)> = Vec::new();
    for v in variables() {
        let Some(u) = v.unit else { continue };
        let k = match out.iter().position(|(n, _)| n == u) {
            Some(k) => k,
            None => {
                out.push((u.to_string(), Vec::new()));
                out.len() - 1
            }
        };
        if let (Some(d), Some(spec)) = (v.display_unit, v.spec())
            && let ParamKind::Real { to_si, .. } = spec.kind()
            && !out[k].1.iter().any(|(n, _)| *n == d)
        {
            out[k].1.push((d, 1.0 / to_si));
        }
    }
    out
}

/// A record of a moving pile with every state away from 0, to probe the outputs with, and
/// stations with every probe and section slot in use inside its footprint (off its axes), that
/// give the record's station values at any state.
fn probe_record() -> (Record, Stations) {
    let plan = Settings::default().plan(None).unwrap_or_else(|e| panic!("default settings: {e}"));
    let params = plan.params;
    let release = avalanche_simsol::runner::start(
        &plan,
        &Default::default(),
        avalanche_simsol::runner::Follow::Pile,
        f64::INFINITY,
        &mut |_| {},
    )
    .unwrap_or_else(|e| panic!("default settings: {e}"))
    .sim;
    let probes: [(f64, f64); PROBES] = std::array::from_fn(|k| {
        let k = k as f64;
        (0.2 + 0.35 * k, (0.2 + 0.1 * k) * if k % 2.0 == 0.0 { 1.0 } else { -1.0 })
    });
    let sections: [f64; SECTIONS] = std::array::from_fn(|k| 0.4 + 0.5 * k as f64);
    let stations = Stations::new(&release, &probes, &sections, 200.0)
        .unwrap_or_else(|e| panic!("stations of the probe record: {e}"));
    let r = Record {
        t: 1.3,
        y: State::new(0.7, 0.45, 1.6, 0.3, 1.2, -0.05),
        mode: avalanche_simsol::Mode::Extend,
        mode_y: avalanche_simsol::Mode::Extend,
        valid: true,
        events: 2,
        scales: params.scales,
        stations: Default::default(),
    };
    (r.with_stations(&stations), stations)
}

/// The states (positions in [`STATES`]) an output depends on.
fn output_dependencies(v: &Variable) -> Vec<usize> {
    let Role::Output { output, .. } = v.role else { return Vec::new() };
    let (r, stations) = probe_record();
    let base = output.value(&r).number();
    (0..STATES.len())
        .filter(|&k| {
            let mut q = r;
            let i = STATES[k].index;
            q.y[i] += 0.37 * (1.0 + q.y[i].abs());
            output.value(&q.with_stations(&stations)).number() != base
        })
        .collect()
}

/// The states (positions in [`STATES`]) and the inputs (variables) the derivative of
/// `STATES[k]` depends on, in any deformation mode.
fn derivative_dependencies(k: usize) -> (Vec<usize>, Vec<&'static Variable>) {
    let settings = Settings::default();
    let Ok(params) = settings.plan(None).map(|p| p.params) else { return (Vec::new(), Vec::new()) };
    let c = Coefficients::new(&params);
    let y = probe_record().0.y;
    let modes = [Axis::Extend, Axis::Contract, Axis::Stick];
    let all: Vec<Deformation> =
        modes.iter().flat_map(|&x| modes.iter().map(move |&ym| Deformation { x, y: ym })).collect();
    let i = STATES[k].index;
    let states = (0..STATES.len())
        .filter(|&j| {
            all.iter().any(|&m| {
                let mut q = y;
                let s = STATES[j].index;
                q[s] += 0.37 * (1.0 + q[s].abs());
                rhs(&c, m, &q)[i] != rhs(&c, m, &y)[i]
            })
        })
        .collect();
    let inputs = variables()
        .iter()
        .filter(|v| v.causality == Causality::Input)
        .filter(|v| {
            let Some(spec) = v.spec() else { return false };
            let mut s = settings;
            let x = s.get(spec.id());
            let r = spec.si_range();
            s.set(spec.id(), if x.is_finite() && x * 0.9 >= r.min { x * 0.9 } else { r.max.min(1e4) });
            let p = avalanche_simsol::Parameters { tunables: s.tunables(&params), ..params };
            let c2 = Coefficients::new(&p);
            all.iter().any(|&m| rhs(&c2, m, &y)[i] != rhs(&c, m, &y)[i])
        })
        .collect();
    (states, inputs)
}

/// A reference to a variable in `<ModelStructure>`: its index (FMI 2.0) or value reference.
fn reference(v: &Variable, version: Version) -> String {
    match version {
        Version::Fmi2 => v.index().to_string(),
        Version::Fmi3 => v.vr.to_string(),
    }
}

fn refs(vs: &[&Variable], version: Version) -> String {
    vs.iter().map(|v| reference(v, version)).collect::<Vec<_>>().join(" ")
}

fn state_variable(k: usize) -> Option<&'static Variable> {
    state_variables().nth(k)
}

/// The FMI 3.0 type of a Real variable with a unit: `(name, unit, display unit)`, the name the
/// unit's, with the display unit after a colon when there is one.
fn float_type(v: &Variable) -> Option<(String, String, Option<&'static str>)> {
    let u = v.unit?;
    let name = match v.display_unit {
        Some(d) => format!("{u}:{d}"),
        None => u.to_string(),
    };
    Some((name, u.to_string(), v.display_unit))
}

/// Every FMI 3.0 Float64Type the variables use, in table order.
fn float_types() -> Vec<(String, String, Option<&'static str>)> {
    let mut out: Vec<(String, String, Option<&'static str>)> = Vec::new();
    for t in variables().iter().filter(|v| v.ty == VarType::Real).filter_map(float_type) {
        if !out.iter().any(|o| o.0 == t.0) {
            out.push(t);
        }
    }
    out
}

/// The type-specific attributes of a variable.
fn attributes(v: &Variable, version: Version) -> String {
    let mut a = String::new();
    if let VarType::Enumeration(e) = v.ty {
        let _ = write!(a, " declaredType=\"{}\"", esc(&e.name()));
    }
    match (version, float_type(v)) {
        // FMI 3.0: the unit by a declared Float64Type (as the Reference FMUs do), which every
        // importer reads.
        (Version::Fmi3, Some(t)) => {
            let _ = write!(a, " declaredType=\"{}\"", esc(&t.0));
        }
        _ => {
            if let Some(u) = v.unit {
                let _ = write!(a, " unit=\"{}\"", esc(u));
            }
            if let Some(d) = v.display_unit {
                let _ = write!(a, " displayUnit=\"{}\"", esc(d));
            }
        }
    }
    if let Some(r) = v.range {
        let (lo, hi) = match v.ty {
            VarType::Real => (real(r.min), real(r.max)),
            _ => (format!("{}", r.min as i64), format!("{}", r.max as i64)),
        };
        if r.min.is_finite() {
            let _ = write!(a, " min=\"{lo}\"");
        }
        if r.max.is_finite() {
            let _ = write!(a, " max=\"{hi}\"");
        }
    }
    if let Some(s) = v.start() {
        let text = match v.ty {
            VarType::Real => real(s),
            VarType::Integer | VarType::Enumeration(_) => format!("{}", s as i64),
            VarType::Boolean => (if s != 0.0 { "true" } else { "false" }).into(),
        };
        let _ = write!(a, " start=\"{text}\"");
    }
    if let Role::Derivative(k) = v.role
        && let Some(s) = state_variable(k)
    {
        let _ = write!(a, " derivative=\"{}\"", reference(s, version));
    }
    if v.state().is_some() {
        let _ = write!(a, " reinit=\"true\"");
    }
    a
}

fn common_attributes(v: &Variable) -> String {
    let mut a = format!(
        "name=\"{}\" valueReference=\"{}\" description=\"{}\" causality=\"{}\" variability=\"{}\"",
        esc(v.name),
        v.vr,
        esc(v.description),
        v.causality.name(),
        v.variability.name()
    );
    if let Some(i) = v.initial {
        let _ = write!(a, " initial=\"{}\"", i.name());
    }
    a
}

fn variable(out: &mut String, v: &Variable, version: Version) {
    let _ = writeln!(out, "    <!-- index {}, value reference {} -->", v.index(), v.vr);
    match version {
        Version::Fmi2 => {
            let _ = writeln!(
                out,
                "    <ScalarVariable {}>\n      <{}{}/>\n    </ScalarVariable>",
                common_attributes(v),
                v.ty.name(version),
                attributes(v, version)
            );
        }
        Version::Fmi3 => {
            let _ = writeln!(out, "    <{} {}{}/>", v.ty.name(version), common_attributes(v), attributes(v, version));
        }
    }
}

/// `<ModelExchange>` and `<CoSimulation>` of each version.
fn interfaces(version: Version) -> String {
    let id = MODEL_IDENTIFIER;
    match version {
        Version::Fmi2 => format!(
            "  <ModelExchange modelIdentifier=\"{id}\" needsExecutionTool=\"false\" completedIntegratorStepNotNeeded=\"true\" canBeInstantiatedOnlyOncePerProcess=\"false\" canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\" providesDirectionalDerivative=\"true\"/>\n  <CoSimulation modelIdentifier=\"{id}\" needsExecutionTool=\"false\" canHandleVariableCommunicationStepSize=\"true\" canInterpolateInputs=\"false\" maxOutputDerivativeOrder=\"0\" canRunAsynchronuously=\"false\" canBeInstantiatedOnlyOncePerProcess=\"false\" canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\" providesDirectionalDerivative=\"false\"/>\n"
        ),
        Version::Fmi3 => format!(
            "  <ModelExchange modelIdentifier=\"{id}\" needsExecutionTool=\"false\" canBeInstantiatedOnlyOncePerProcess=\"false\" canGetAndSetFMUState=\"true\" canSerializeFMUState=\"true\" providesDirectionalDerivatives=\"true\" providesAdjointDerivatives=\"true\" providesPerElementDependencies=\"false\" needsCompletedIntegratorStep=\"false\" providesEvaluateDiscreteStates=\"false\"/>\n  <!-- Events are located inside fmi3DoStep: no Event Mode (hasEventMode=\"false\", so eventModeUsed must be fmi3False), and no early return (mightReturnEarlyFromDoStep=\"false\"). -->\n  <CoSimulation modelIdentifier=\"{id}\" needsExecutionTool=\"false\" canBeInstantiatedOnlyOncePerProcess=\"false\" canGetAndSetFMUState=\"true\" canSerializeFMUState=\"true\" providesDirectionalDerivatives=\"false\" providesAdjointDerivatives=\"false\" providesPerElementDependencies=\"false\" maxOutputDerivativeOrder=\"0\" providesIntermediateUpdate=\"false\" mightReturnEarlyFromDoStep=\"false\" canReturnEarlyAfterIntermediateUpdate=\"false\" hasEventMode=\"false\" providesEvaluateDiscreteStates=\"false\" canHandleVariableCommunicationStepSize=\"true\"/>\n"
        ),
    }
}

/// The document of `version`, with `token` as its GUID or instantiation token.
fn document(version: Version, token: &str) -> String {
    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    x.push_str("<!-- Generated from the variable table of fmu/src/variables.rs by the binary gen-model-description of the crate avalanche-fmu (a test fails when this file differs from it). Do not edit. -->\n");
    let description =
        "Similarity solution of a finite granular avalanche on an inclined plane with Coulomb and Voellmy bed friction";
    let pkg = VERSION;
    let about = format!(
        "author=\"{}\" version=\"{pkg}\" copyright=\"{}\" license=\"{}\" generationTool=\"avalanche-fmu {pkg}\" generationDateAndTime=\"{GENERATION_DATE_AND_TIME}\"",
        esc(author()),
        esc(copyright()),
        esc(LICENSE)
    );
    let n_indicators = variables().iter().filter(|v| matches!(v.role, Role::Indicator(_))).count();
    match version {
        Version::Fmi2 => {
            let _ = writeln!(
                x,
                "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{MODEL_NAME}\" guid=\"{token}\" description=\"{description}\" {about} variableNamingConvention=\"structured\" numberOfEventIndicators=\"{n_indicators}\">"
            );
        }
        Version::Fmi3 => {
            let _ = writeln!(
                x,
                "<fmiModelDescription fmiVersion=\"3.0\" modelName=\"{MODEL_NAME}\" instantiationToken=\"{token}\" description=\"{description}\" {about} variableNamingConvention=\"structured\">"
            );
        }
    }
    x.push_str(&interfaces(version));
    x.push_str("  <UnitDefinitions>\n");
    for (name, displays) in units_used() {
        let e = units::parse(&name).unwrap_or([0; 4]);
        let _ = write!(x, "    <Unit name=\"{}\">\n      <BaseUnit", esc(&name));
        for (attr, p) in units::BASE.iter().zip(e) {
            if p != 0 {
                let _ = write!(x, " {attr}=\"{p}\"");
            }
        }
        x.push_str("/>\n");
        for (d, factor) in displays {
            let _ = writeln!(x, "      <DisplayUnit name=\"{}\" factor=\"{}\"/>", esc(d), real(factor));
        }
        x.push_str("    </Unit>\n");
    }
    x.push_str("  </UnitDefinitions>\n  <TypeDefinitions>\n");
    if version == Version::Fmi3 {
        for (name, unit, display) in float_types() {
            let d = display.map_or(String::new(), |d| format!(" displayUnit=\"{}\"", esc(d)));
            let _ = writeln!(x, "    <Float64Type name=\"{}\" unit=\"{}\"{d}/>", esc(&name), esc(&unit));
        }
    }
    for e in EnumType::all() {
        let item = |name: &str, value: i32, desc: &str| {
            let d = if desc.is_empty() { String::new() } else { format!(" description=\"{}\"", esc(desc)) };
            format!("<Item name=\"{}\" value=\"{value}\"{d}/>", esc(name))
        };
        match version {
            Version::Fmi2 => {
                let _ = writeln!(x, "    <SimpleType name=\"{}\">\n      <Enumeration>", esc(&e.name()));
                for (name, value, desc) in e.items() {
                    let _ = writeln!(x, "        {}", item(name, value, desc));
                }
                x.push_str("      </Enumeration>\n    </SimpleType>\n");
            }
            Version::Fmi3 => {
                let _ = writeln!(x, "    <EnumerationType name=\"{}\">", esc(&e.name()));
                for (name, value, desc) in e.items() {
                    let _ = writeln!(x, "      {}", item(name, value, desc));
                }
                x.push_str("    </EnumerationType>\n");
            }
        }
    }
    x.push_str("  </TypeDefinitions>\n  <LogCategories>\n");
    for c in Category::ALL {
        let _ = writeln!(x, "    <Category name=\"{}\" description=\"{}\"/>", c.name(), esc(&c.description(version)));
    }
    x.push_str("  </LogCategories>\n");
    let _ = writeln!(
        x,
        "  <DefaultExperiment startTime=\"0.0\" stopTime=\"{}\" tolerance=\"{}\" stepSize=\"{}\"/>",
        real(DEFAULT_STOP_TIME),
        real(Settings::default().get(avalanche_simsol::model::ParamId::Rtol)),
        real(DEFAULT_STEP_SIZE)
    );
    x.push_str("  <ModelVariables>\n");
    for v in variables() {
        variable(&mut x, v, version);
    }
    x.push_str("  </ModelVariables>\n  <ModelStructure>\n");
    x.push_str(&structure(version));
    x.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
    x
}

/// `<ModelStructure>`: outputs, derivatives, initial unknowns (and FMI 3.0's event indicators).
fn structure(version: Version) -> String {
    let mut x = String::new();
    let tag = |fmi2_group: &str, fmi3: &str, v: &Variable, deps: &str| match version {
        Version::Fmi2 => {
            let _ = fmi2_group;
            format!("      <Unknown index=\"{}\" dependencies=\"{deps}\"/>\n", v.index())
        }
        Version::Fmi3 => format!("    <{fmi3} valueReference=\"{}\" dependencies=\"{deps}\"/>\n", v.vr),
    };
    let group = |x: &mut String, name: &str, body: String| match version {
        Version::Fmi2 => {
            let _ = write!(x, "    <{name}>\n{body}    </{name}>\n");
        }
        Version::Fmi3 => x.push_str(&body),
    };
    let outputs: Vec<&Variable> = variables().iter().filter(|v| v.causality == Causality::Output).collect();
    let mut body = String::new();
    for v in &outputs {
        let deps: Vec<&Variable> = output_dependencies(v).into_iter().filter_map(state_variable).collect();
        body.push_str(&tag("Outputs", "Output", v, &refs(&deps, version)));
    }
    group(&mut x, "Outputs", body);
    let derivatives: Vec<&Variable> = variables().iter().filter(|v| matches!(v.role, Role::Derivative(_))).collect();
    let mut body = String::new();
    for v in &derivatives {
        let Role::Derivative(k) = v.role else { continue };
        let (states, inputs) = derivative_dependencies(k);
        let mut deps: Vec<&Variable> = states.into_iter().filter_map(state_variable).collect();
        deps.extend(inputs);
        deps.sort_by_key(|d| d.vr);
        body.push_str(&tag("Derivatives", "ContinuousStateDerivative", v, &refs(&deps, version)));
    }
    group(&mut x, "Derivatives", body);
    // At initialization the outputs and derivatives depend on the exact parameters and the inputs.
    let knowns: Vec<&Variable> =
        variables().iter().filter(|v| v.initial == Some(Initial::Exact) || v.causality == Causality::Input).collect();
    let mut body = String::new();
    for v in variables().iter().filter(|v| v.causality == Causality::Output || matches!(v.role, Role::Derivative(_))) {
        body.push_str(&tag("InitialUnknowns", "InitialUnknown", v, &refs(&knowns, version)));
    }
    group(&mut x, "InitialUnknowns", body);
    if version == Version::Fmi3 {
        for v in variables().iter().filter(|v| matches!(v.role, Role::Indicator(_))) {
            let _ = writeln!(x, "    <EventIndicator valueReference=\"{}\"/>", v.vr);
        }
    }
    x
}

/// 128-bit FNV-1a.
fn fnv1a_128(bytes: &[u8]) -> u128 {
    let mut h: u128 = 0x6c62272e07bb014262b821756295c58d;
    for b in bytes {
        h ^= *b as u128;
        h = h.wrapping_mul(0x0000000001000000000000000000013B);
    }
    h
}

/// The GUID (FMI 2.0) or instantiation token (FMI 3.0) in binary: the hash of that version's
/// description without it, so any change of the variable table changes it.
pub fn token_bytes(version: Version) -> &'static [u8; 16] {
    static G: [OnceLock<[u8; 16]>; 2] = [OnceLock::new(), OnceLock::new()];
    G[version as usize].get_or_init(|| fnv1a_128(document(version, "").as_bytes()).to_be_bytes())
}

/// The token as written in `modelDescription.xml`: `{8-4-4-4-12}` hex digits (held in static
/// memory, [`crate::inline`]).
pub fn token(version: Version) -> &'static str {
    type Token = InlineStr<38>;
    static G: [OnceLock<Token>; 2] = [OnceLock::new(), OnceLock::new()];
    G[version as usize]
        .get_or_init(|| {
            let h: String = token_bytes(version).iter().map(|b| format!("{b:02x}")).collect();
            let t = format!("{{{}-{}-{}-{}-{}}}", &h[0..8], &h[8..12], &h[12..16], &h[16..20], &h[20..32]);
            Token::new(&t).unwrap_or_else(|| panic!("the token {t} has 38 characters"))
        })
        .as_str()
}

/// The FMI 2.0 GUID.
pub fn guid() -> &'static str {
    token(Version::Fmi2)
}

/// The whole `modelDescription.xml` of `version`.
pub fn model_description(version: Version) -> String {
    document(version, token(version))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::by_name;

    #[test]
    fn tokens_are_stable_shaped_and_differ_between_versions() {
        for v in [Version::Fmi2, Version::Fmi3] {
            assert_eq!(token(v).len(), 38);
            assert!(token(v).starts_with('{') && token(v).ends_with('}'));
            assert!(model_description(v).contains(token(v)));
        }
        assert_ne!(token(Version::Fmi2), token(Version::Fmi3));
    }

    #[test]
    fn log_categories_name_the_statuses_of_their_version() {
        for (v, own, other) in [(Version::Fmi2, "fmi2Error", "fmi3"), (Version::Fmi3, "fmi3Error", "fmi2")] {
            let md = model_description(v);
            let cats = &md[md.find("<LogCategories>").unwrap()..md.find("</LogCategories>").unwrap()];
            assert!(cats.contains(own) && !cats.contains(other), "{cats}");
        }
    }

    #[test]
    fn both_descriptions_say_who_made_it_under_which_licence_in_which_version() {
        assert_eq!(copyright(), "Copyright (c) 2026 The avalanche-simsol developers");
        assert_eq!(author(), "The avalanche-simsol developers");
        assert_eq!(LICENSE, "MIT OR Apache-2.0");
        // xs:dateTime in UTC: YYYY-MM-DDThh:mm:ssZ.
        let t = GENERATION_DATE_AND_TIME.as_bytes();
        assert!(t.len() == 20 && t[4] == b'-' && t[10] == b'T' && t[19] == b'Z', "{GENERATION_DATE_AND_TIME}");
        for v in [Version::Fmi2, Version::Fmi3] {
            let md = model_description(v);
            let head = md.lines().find(|l| l.starts_with("<fmiModelDescription")).unwrap();
            for attr in [
                format!("author=\"{}\"", author()),
                format!("version=\"{VERSION}\""),
                format!("copyright=\"{}\"", copyright()),
                "license=\"MIT OR Apache-2.0\"".into(),
                format!("generationDateAndTime=\"{GENERATION_DATE_AND_TIME}\""),
            ] {
                assert!(head.contains(&attr), "{attr} in {head}");
            }
        }
    }

    #[test]
    fn reals_read_back_exactly() {
        for v in [0.1, 1e-8, 35f64.to_radians(), std::f64::consts::FRAC_PI_2, 9.81] {
            assert_eq!(real(v).parse::<f64>().unwrap(), v);
        }
        assert_eq!(real(f64::INFINITY), "INF");
    }

    #[test]
    fn escaping() {
        assert_eq!(esc("a<b & \"c\">"), "a&lt;b &amp; &quot;c&quot;&gt;");
    }

    #[test]
    fn units_are_those_the_variables_use_with_degrees_for_radians() {
        let u = units_used();
        let names: Vec<&str> = u.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, ["m", "m/s2", "rad", "m/s", "kg/m3", "s", "m2", "Pa", "m3/s", "m3", "1/s"]);
        for n in names {
            units::parse(n).unwrap_or_else(|e| panic!("{e}"));
        }
        let rad = &u.iter().find(|(n, _)| n == "rad").unwrap().1;
        assert_eq!(rad.len(), 1);
        assert_eq!(rad[0].0, "deg");
        assert!((rad[0].1 - 180.0 / std::f64::consts::PI).abs() < 1e-12);
    }

    #[test]
    fn dependencies_come_from_the_model_itself() {
        let states = |name: &str| -> Vec<&str> {
            output_dependencies(by_name(name).unwrap()).iter().map(|&k| STATES[k].output).collect()
        };
        assert_eq!(states("front"), ["x_c_dimless", "g"]);
        assert_eq!(states("peak_depth"), ["g", "f"]);
        assert!(states("mode").is_empty());
        // A state output is the state: it depends on itself.
        assert_eq!(states("x_c_dimless"), ["x_c_dimless"]);
        let names = |k: usize| {
            let (s, i) = derivative_dependencies(k);
            let mut n: Vec<&str> = s.iter().map(|&k| STATES[k].output).collect();
            n.extend(i.iter().map(|v| v.name));
            n
        };
        assert_eq!(names(0), ["u_c_dimless"]);
        assert_eq!(names(2), ["g_dot"]);
        assert_eq!(
            names(5),
            [
                "u_c_dimless",
                "g",
                "f",
                "f_dot",
                "slope.angle",
                "friction.bed_front",
                "friction.bed_rear",
                "friction.voellmy_xi"
            ]
        );
    }
}
