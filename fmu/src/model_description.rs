//! `modelDescription.xml`, generated from the variable table, and the GUID derived from it.

use crate::log::Category;
use crate::variables::{Causality, EnumType, Initial, VarType, Variable, variables};
use std::fmt::Write;
use std::sync::OnceLock;

/// The model identifier: the name of the shared library in the archive and of the archive.
pub const MODEL_IDENTIFIER: &str = "avalanche_simsol";
pub const MODEL_NAME: &str = "avalanche_simsol";

/// The units of `<UnitDefinitions>`: name and SI base-unit exponents (m, s, rad).
const UNITS: [(&str, i32, i32, i32); 6] =
    [("m", 1, 0, 0), ("m/s", 1, -1, 0), ("m/s2", 1, -2, 0), ("m2", 2, 0, 0), ("s", 0, 1, 0), ("rad", 0, 0, 1)];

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

fn scalar_variable(out: &mut String, v: &Variable) {
    let _ = write!(out, "    <ScalarVariable name=\"{}\" valueReference=\"{}\"", esc(v.name), v.vr);
    let _ = write!(out, " description=\"{}\"", esc(v.description));
    let _ = write!(out, " causality=\"{}\" variability=\"{}\"", v.causality.name(), v.variability.name());
    if let Some(i) = v.initial {
        let _ = write!(out, " initial=\"{}\"", i.name());
    }
    out.push_str(">\n");
    let _ = write!(out, "      <{}", v.ty.name());
    if let VarType::Enumeration(e) = v.ty {
        let _ = write!(out, " declaredType=\"{}\"", e.name());
    }
    if let Some(u) = v.unit {
        let _ = write!(out, " unit=\"{}\"", esc(u));
    }
    if let Some(d) = v.display_unit {
        let _ = write!(out, " displayUnit=\"{}\"", esc(d));
    }
    if let (VarType::Real, Some(r)) = (v.ty, v.range) {
        if r.min.is_finite() {
            let _ = write!(out, " min=\"{}\"", real(r.min));
        }
        if r.max.is_finite() {
            let _ = write!(out, " max=\"{}\"", real(r.max));
        }
    }
    if let Some(s) = v.start() {
        match v.ty {
            VarType::Real => {
                let _ = write!(out, " start=\"{}\"", real(s));
            }
            VarType::Integer | VarType::Enumeration(_) => {
                let _ = write!(out, " start=\"{}\"", s as i64);
            }
            VarType::Boolean => {
                let _ = write!(out, " start=\"{}\"", if s != 0.0 { "true" } else { "false" });
            }
        }
    }
    out.push_str("/>\n    </ScalarVariable>\n");
}

/// The document, with `guid` in its root element.
fn document(guid: &str) -> String {
    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    x.push_str("<!-- Generated from the variable table of fmu/src/variables.rs by the binary gen-model-description of the crate avalanche-fmu (a test fails when this file differs from it). Do not edit. -->\n");
    let _ = writeln!(
        x,
        "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{MODEL_NAME}\" guid=\"{guid}\" description=\"Similarity solution of a finite granular avalanche on an inclined plane with Coulomb and Voellmy bed friction\" generationTool=\"avalanche-fmu {}\" version=\"{}\" variableNamingConvention=\"flat\" numberOfEventIndicators=\"0\">",
        env!("CARGO_PKG_VERSION"),
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        x,
        "  <CoSimulation modelIdentifier=\"{MODEL_IDENTIFIER}\" needsExecutionTool=\"false\" canHandleVariableCommunicationStepSize=\"true\" canInterpolateInputs=\"false\" maxOutputDerivativeOrder=\"0\" canRunAsynchronuously=\"false\" canBeInstantiatedOnlyOncePerProcess=\"false\" canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\" providesDirectionalDerivative=\"false\"/>"
    );
    x.push_str("  <UnitDefinitions>\n");
    for (name, m, s, rad) in UNITS {
        let _ = write!(x, "    <Unit name=\"{}\">\n      <BaseUnit", esc(name));
        for (attr, e) in [("m", m), ("s", s), ("rad", rad)] {
            if e != 0 {
                let _ = write!(x, " {attr}=\"{e}\"");
            }
        }
        x.push_str("/>\n");
        if name == "rad" {
            let _ = writeln!(x, "      <DisplayUnit name=\"deg\" factor=\"{}\"/>", real(180.0 / std::f64::consts::PI));
        }
        x.push_str("    </Unit>\n");
    }
    x.push_str("  </UnitDefinitions>\n");
    x.push_str("  <TypeDefinitions>\n");
    for e in EnumType::ALL {
        let _ = writeln!(x, "    <SimpleType name=\"{}\">\n      <Enumeration>", e.name());
        for (name, value, desc) in e.items() {
            let _ =
                writeln!(x, "        <Item name=\"{}\" value=\"{value}\" description=\"{}\"/>", esc(name), esc(desc));
        }
        x.push_str("      </Enumeration>\n    </SimpleType>\n");
    }
    x.push_str("  </TypeDefinitions>\n");
    x.push_str("  <LogCategories>\n");
    for c in Category::ALL {
        let _ = writeln!(x, "    <Category name=\"{}\" description=\"{}\"/>", c.name(), esc(c.description()));
    }
    x.push_str("  </LogCategories>\n");
    let _ = writeln!(
        x,
        "  <DefaultExperiment startTime=\"0.0\" stopTime=\"{}\" stepSize=\"{}\" tolerance=\"{}\"/>",
        real(DEFAULT_STOP_TIME),
        real(DEFAULT_STEP_SIZE),
        real(crate::variables::Settings::default().rtol)
    );
    x.push_str("  <ModelVariables>\n");
    for v in variables() {
        let _ = writeln!(x, "    <!-- index {} -->", v.index());
        scalar_variable(&mut x, v);
    }
    x.push_str("  </ModelVariables>\n");
    x.push_str("  <ModelStructure>\n    <Outputs>\n");
    let outputs: Vec<&Variable> = variables().iter().filter(|v| v.causality == Causality::Output).collect();
    // Inputs act over the step that follows the communication point at which they are set: no
    // output depends on an input at the same instant.
    for v in &outputs {
        let _ = writeln!(x, "      <Unknown index=\"{}\" dependencies=\"\"/>", v.index());
    }
    x.push_str("    </Outputs>\n    <InitialUnknowns>\n");
    // The initial outputs depend on the exact parameters and on the inputs.
    let knowns: Vec<String> = variables()
        .iter()
        .filter(|v| v.initial == Some(Initial::Exact) || v.causality == Causality::Input)
        .map(|v| v.index().to_string())
        .collect();
    for v in &outputs {
        let _ = writeln!(x, "      <Unknown index=\"{}\" dependencies=\"{}\"/>", v.index(), knowns.join(" "));
    }
    x.push_str("    </InitialUnknowns>\n  </ModelStructure>\n");
    x.push_str("</fmiModelDescription>\n");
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

/// The GUID in binary: the hash of the description without its GUID, so any change of the
/// variable table changes it.
pub fn guid_bytes() -> &'static [u8; 16] {
    static G: OnceLock<[u8; 16]> = OnceLock::new();
    G.get_or_init(|| fnv1a_128(document("").as_bytes()).to_be_bytes())
}

/// The GUID as written in `modelDescription.xml`: `{8-4-4-4-12}` hex digits.
pub fn guid() -> &'static str {
    static G: OnceLock<String> = OnceLock::new();
    G.get_or_init(|| {
        let h: String = guid_bytes().iter().map(|b| format!("{b:02x}")).collect();
        format!("{{{}-{}-{}-{}-{}}}", &h[0..8], &h[8..12], &h[12..16], &h[16..20], &h[20..32])
    })
}

/// The whole `modelDescription.xml`.
pub fn model_description() -> String {
    document(guid())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn guid_is_stable_and_shaped() {
        assert_eq!(guid().len(), 38);
        assert!(guid().starts_with('{') && guid().ends_with('}'));
        assert_eq!(guid(), guid());
        assert!(model_description().contains(guid()));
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
}
