//! Time per full solve, per method, of the Fig. 4 scenario (with its stick event) and of a
//! strong-drag scenario (Ξ = 1e-5), at rtol 1e-6, 1e-8 and 1e-10. Reported as the median of
//! repeated warm runs in this process, with the spread, and as a ratio to dopri5 (the baseline)
//! measured in the same run (time ratio and speed-up). `cargo bench --bench solve`.

use avalanche_simsol::model::DimensionlessInputs;
use avalanche_simsol::simulation::Simulation;
use avalanche_simsol::{Method, Model, Options, Parameters, Tolerances};
use std::hint::black_box;

mod support;

fn params(xi: f64, front: f64, rear: f64, eps_x: f64) -> Parameters {
    let d = DimensionlessInputs { eps_x, xi, ..DimensionlessInputs::FIG4 };
    Parameters::from_dimensionless(&d.with_degrees(40.0, 35.0, front, rear)).unwrap()
}

/// Median and (min, max) seconds of one full solve to t = 10, and its right-hand-side calls.
fn time_solve(p: Parameters, o: Options) -> (f64, f64, f64, u64) {
    let solve = || {
        let mut s = Simulation::new(black_box(p), o).unwrap();
        s.advance_to(10.0).unwrap();
        black_box(s)
    };
    let rhs = solve().stats().rhs_evals;
    let (median, min, max) = support::per_call(15, || {
        solve();
    });
    (median, min, max, rhs)
}

fn main() {
    println!("machine: {}", support::machine::machine());
    let scenarios =
        [("fig4 (stick)", params(10.0, 35.0, 25.0, 0.5)), ("strong drag Xi=1e-5", params(1e-5, 30.0, 30.0, 0.2))];
    println!(
        "{:<22} {:>7} {:>7} {:>12} {:>22} {:>9} {:>10} {:>9}",
        "scenario", "method", "rtol", "median", "spread (min..max)", "rhs", "vs dopri5", "speed-up"
    );
    // Warm up (CPU clock, caches) before anything is timed, so the baseline is not the coldest.
    time_solve(scenarios[0].1, Options::default());
    for (name, p) in scenarios {
        for rtol in [1e-6, 1e-8, 1e-10] {
            let opts = |method| Options {
                method,
                tol: Tolerances { rtol, atol: rtol * 1e-2, h_fixed: 1e-2, h_max: f64::INFINITY },
                model: Model::Spreading,
                ..Options::default()
            };
            let methods = [Method::Dopri5, Method::Dop853, Method::Rodas4, Method::Auto];
            let runs: Vec<_> = methods.iter().map(|&m| time_solve(p, opts(m))).collect();
            // The baseline: dopri5, measured in this group like every other method.
            let base = runs[0].0;
            for (method, (med, lo, hi, rhs)) in methods.iter().zip(runs) {
                println!(
                    "{name:<22} {:>7} {rtol:>7.0e} {:>10.2} µs {:>9.2} .. {:>8.2} µs {rhs:>9} {:>9.2}x {:>8.1}x",
                    method.name(),
                    med * 1e6,
                    lo * 1e6,
                    hi * 1e6,
                    med / base,
                    base / med
                );
            }
        }
    }
}
