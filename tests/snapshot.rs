//! Snapshot/restore replays bit-identically: a copy, and a serde round trip.

use avalanche_simsol::model::DimensionlessInputs;
use avalanche_simsol::simulation::Simulation;
use avalanche_simsol::{Method, Model, Options, Parameters, Tolerances, Tunables};

fn fig4() -> Parameters {
    Parameters::from_dimensionless(&DimensionlessInputs {
        eps_x: 0.5,
        eps_xy: 1.0,
        xi: 10.0,
        zeta: 40f64.to_radians(),
        phi: 35f64.to_radians(),
        delta_front: 35f64.to_radians(),
        delta_rear: 25f64.to_radians(),
        u0: 0.0,
        length_scale_m: 1.0,
        gravity_m_per_s2: 9.81,
    })
    .unwrap()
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
