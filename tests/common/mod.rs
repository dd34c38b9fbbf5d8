//! Loading the oracle's reference data (tests/data/reference, made by tests/oracle/make_reference.py).
#![allow(dead_code)]

use avalanche_simsol::model::DimensionlessInputs;
use avalanche_simsol::{Method, Model, Options, Parameters, Tolerances};
use serde::Deserialize;
use std::path::PathBuf;

#[derive(Debug, Clone, Deserialize)]
pub struct RefScenario {
    pub name: String,
    pub eps_x: f64,
    pub eps_xy: f64,
    pub xi: serde_json::Value,
    pub zeta_deg: f64,
    pub phi_deg: f64,
    pub delta_front_deg: f64,
    pub delta_rear_deg: f64,
    pub u0: f64,
    pub model: String,
    pub t_end: f64,
    pub output_dt: f64,
}

impl RefScenario {
    pub fn params(&self) -> Parameters {
        let xi = match &self.xi {
            serde_json::Value::String(s) if s == "inf" => f64::INFINITY,
            v => v.as_f64().expect("xi is a number or \"inf\""),
        };
        Parameters::from_dimensionless(&DimensionlessInputs {
            eps_x: self.eps_x,
            eps_xy: self.eps_xy,
            xi,
            zeta: self.zeta_deg.to_radians(),
            phi: self.phi_deg.to_radians(),
            delta_front: self.delta_front_deg.to_radians(),
            delta_rear: self.delta_rear_deg.to_radians(),
            u0: self.u0,
            length_scale_m: 1.0,
            gravity_m_per_s2: 9.81,
        })
        .expect("reference parameters are valid")
    }

    pub fn options(&self, method: Method, rtol: f64, h_fixed: f64) -> Options {
        Options {
            method,
            tol: Tolerances { rtol, atol: rtol * 1e-2, h_fixed, h_max: f64::INFINITY },
            model: if self.model == "rigid" { Model::Rigid } else { Model::Spreading },
            ..Options::default()
        }
    }
}

pub struct Row {
    pub t: f64,
    pub y: [f64; 6],
    pub mode: String,
}

pub struct RefEvent {
    pub t: f64,
    pub kind: String,
    pub detail: String,
}

pub fn dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/reference")
}

pub fn scenarios() -> Vec<RefScenario> {
    let text = std::fs::read_to_string(dir().join("scenarios.json")).expect("scenarios.json");
    serde_json::from_str(&text).expect("scenarios.json parses")
}

pub fn scenario(name: &str) -> RefScenario {
    scenarios().into_iter().find(|s| s.name == name).unwrap_or_else(|| panic!("no reference scenario {name}"))
}

pub fn rows(name: &str) -> Vec<Row> {
    let text = std::fs::read_to_string(dir().join(format!("{name}.csv"))).expect("reference csv");
    text.lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let v: Vec<f64> = f[..7].iter().map(|s| s.parse().expect("number")).collect();
            Row { t: v[0], y: [v[1], v[2], v[3], v[4], v[5], v[6]], mode: f[7].to_string() }
        })
        .collect()
}

pub fn events(name: &str) -> Vec<RefEvent> {
    let text = std::fs::read_to_string(dir().join(format!("{name}_events.csv"))).expect("reference events");
    text.lines()
        .skip(1)
        .map(|l| {
            let mut f = l.splitn(3, ',');
            RefEvent {
                t: f.next().unwrap().parse().unwrap(),
                kind: f.next().unwrap().to_string(),
                detail: f.next().unwrap_or("").to_string(),
            }
        })
        .collect()
}
