//! What the integration tests share: the oracle's reference data (tests/data/reference, made by
//! tests/oracle/make_reference.py) and a seeded stream of uniform numbers for sweeps.
#![allow(dead_code)]

use avalanche_simsol::model::Form;
use avalanche_simsol::scenario::{InputValue, Inputs, Scenario};
use avalanche_simsol::{Method, Options, Parameters, Tolerances};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// One reference scenario: its name and the scenario its keys make (the core's one scenario
/// structure, read from the same keys as a scenario file's).
#[derive(Debug, Clone)]
pub struct RefScenario {
    pub name: String,
    pub scenario: Scenario,
    pub t_end: f64,
}

#[derive(Deserialize)]
struct Entry {
    name: String,
    #[serde(flatten)]
    values: BTreeMap<String, InputValue>,
}

impl RefScenario {
    fn of(e: Entry) -> RefScenario {
        let pairs = e.values.iter().map(|(k, v)| (k.as_str(), v));
        let inputs = Inputs::from_pairs(Form::Dimensionless, pairs, &["oracle_method"])
            .unwrap_or_else(|err| panic!("reference {}: {err}", e.name));
        let scenario = Scenario::new(e.name.clone(), None, inputs, None).expect("reference parameters are valid");
        RefScenario { t_end: scenario.t_end, name: e.name, scenario }
    }

    pub fn params(&self) -> Parameters {
        self.scenario.params
    }

    pub fn options(&self, method: Method, rtol: f64, h_fixed: f64) -> Options {
        Options {
            method,
            tol: Tolerances { rtol, atol: rtol * 1e-2, h_fixed, h_max: f64::INFINITY },
            ..self.scenario.options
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
    let entries: Vec<Entry> = serde_json::from_str(&text).expect("scenarios.json parses");
    entries.into_iter().map(RefScenario::of).collect()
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

/// A seeded stream of uniform numbers in [0, 1) (SplitMix64), for sweeps.
pub fn uniforms(seed: u64) -> impl FnMut() -> f64 {
    let mut s = seed;
    move || {
        s = s.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        (z ^ (z >> 31)) as f64 / 2f64.powi(64)
    }
}
