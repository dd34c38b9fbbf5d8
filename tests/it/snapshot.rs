//! Snapshot/restore replays bit-identically: a copy, and a serde round trip.

use avalanche_simsol::model::DimensionlessInputs;
use avalanche_simsol::simulation::Simulation;
use avalanche_simsol::{Method, Model, Options, Parameters, Tolerances, Tunables};

fn fig4() -> Parameters {
    Parameters::from_dimensionless(&DimensionlessInputs::FIG4).unwrap()
}

fn trajectory(mut s: Simulation, from: f64) -> Vec<[u64; 7]> {
    (1..=60)
        .map(|k| {
            s.advance_to(from + 0.1 * k as f64).unwrap();
            let y = s.state();
            [
                s.t().to_bits(),
                y[0].to_bits(),
                y[1].to_bits(),
                y[2].to_bits(),
                y[3].to_bits(),
                y[4].to_bits(),
                y[5].to_bits(),
            ]
        })
        .collect()
}

#[test]
fn restoring_a_snapshot_replays_bit_identically_for_every_method() {
    for method in Method::ALL {
        for model in [Model::Spreading, Model::Rigid] {
            let tol = Tolerances { rtol: 1e-8, atol: 1e-10, h_fixed: 1e-2, h_max: f64::INFINITY };
            let mut s = Simulation::new(fig4(), Options { method, tol, model, ..Options::default() }).unwrap();
            s.advance_to(3.3).unwrap();
            let snap = s; // Copy is the snapshot
            let first = trajectory(s, 3.3);
            let again = trajectory(snap, 3.3);
            assert_eq!(first, again, "{method} {model:?}: copy");
            let bytes = postcard::to_stdvec(&snap).unwrap();
            let restored: Simulation = postcard::from_bytes(&bytes).unwrap();
            assert_eq!(restored, snap, "{method} {model:?}: serde round trip");
            assert_eq!(trajectory(restored, 3.3), first, "{method} {model:?}: serde replay");
        }
    }
}

#[test]
fn snapshot_across_a_slope_change_replays_bit_identically() {
    let mut s = Simulation::new(fig4(), Options::default()).unwrap();
    s.advance_to(2.0).unwrap();
    let snap = s;
    let flatter = Tunables { zeta: 20f64.to_radians(), ..s.params().tunables };
    s.set_tunables(flatter).unwrap();
    let a = trajectory(s, 2.0);
    let mut r = snap;
    r.set_tunables(flatter).unwrap();
    assert_eq!(trajectory(r, 2.0), a);
}

#[test]
fn every_state_of_a_run_passes_its_own_check() {
    for model in [Model::Spreading, Model::Rigid] {
        for method in Method::ALL {
            let opts = Options { method, model, ..Options::default() };
            let mut s = Simulation::new(fig4(), opts).unwrap();
            s.check().unwrap_or_else(|e| panic!("{method} at the start: {e}"));
            // rk4 refuses the stop of the flattened slope (no fixed step passes a stop).
            let k_end = if method == Method::Rk4 && model == Model::Spreading { 39 } else { 80 };
            for k in 1..=k_end {
                let t = 0.125 * k as f64;
                if k == 40 {
                    // A flatter slope: the pile decelerates and deposits.
                    s.set_tunables(Tunables { zeta: 20f64.to_radians(), ..fig4().tunables }).unwrap();
                }
                s.advance_to(t).unwrap();
                s.check().unwrap_or_else(|e| panic!("{method} {model:?} at t = {t}: {e}"));
            }
        }
    }
}

/// The spans of the numbers in a JSON text.
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut v = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = (b[i].is_ascii_digit() || b[i] == b'-') && i > 0 && b":[,".contains(&b[i - 1]);
        if starts {
            let j = (i + 1..b.len()).find(|&j| !(b[j].is_ascii_digit() || b".eE-+".contains(&b[j]))).unwrap_or(b.len());
            v.push((i, j));
            i = j;
        } else {
            i += 1;
        }
    }
    v
}

#[test]
fn a_tampered_snapshot_is_refused_or_goes_on_to_finite_values_or_an_error_never_to_nan() {
    for method in Method::ALL {
        // Finite step and horizon limits: JSON has no infinity.
        let tol = Tolerances { h_max: 100.0, ..Tolerances::default() };
        let mut s = Simulation::new(fig4(), Options { method, tol, ..Options::default() }).unwrap();
        s.set_horizon(100.0);
        s.advance_to(3.05).unwrap();
        let text = serde_json::to_string(&s).unwrap();
        assert_eq!(serde_json::from_str::<Simulation>(&text).unwrap(), s);
        let (mut changed, mut refused) = (0, 0);
        for (i, j) in numbers(&text) {
            for bad in ["1e300", "-1.5", "0"] {
                let mut t = text.clone();
                t.replace_range(i..j, bad);
                let Ok(mut tampered) = serde_json::from_str::<Simulation>(&t) else { continue };
                if tampered == s {
                    continue;
                }
                changed += 1;
                if tampered.check().is_err() {
                    refused += 1;
                    continue;
                }
                if tampered.advance_to(10.0).is_ok() {
                    let y = tampered.state();
                    assert!(y.iter().all(|v| v.is_finite()), "{method}: `{bad}` at {i} gave {y:?} with success");
                }
            }
        }
        // What is not refused is data a run does not read again before overwriting it (the
        // inactive method's stages, counters).
        eprintln!("{method}: {refused} of {changed} tampered snapshots refused");
        assert!(refused > 0, "{method}");
    }
}
