//! The paper's qualitative claims (docs/model.md §9) as tests.

use avalanche_simsol::model::{DimensionlessInputs, FD, GD, UC, XC};
use avalanche_simsol::simulation::{Mode, Simulation};
use avalanche_simsol::{Method, Model, Options, Parameters, Tolerances};

struct P {
    eps_x: f64,
    eps_xy: f64,
    xi: f64,
    zeta: f64,
    front: f64,
    rear: f64,
}

const BASE: P = P { eps_x: 0.2, eps_xy: 1.0, xi: 10.0, zeta: 40.0, front: 30.0, rear: 30.0 };

fn sim(p: &P) -> Simulation {
    let d = DimensionlessInputs { eps_x: p.eps_x, eps_xy: p.eps_xy, xi: p.xi, ..DimensionlessInputs::FIG4 };
    let params = Parameters::from_dimensionless(&d.with_degrees(p.zeta, 35.0, p.front, p.rear)).unwrap();
    let tol = Tolerances { rtol: 1e-9, atol: 1e-11, h_fixed: 1e-2, h_max: f64::INFINITY };
    Simulation::new(params, Options { method: Method::Dopri5, tol, model: Model::Spreading, ..Options::default() })
        .unwrap()
}

/// (g, f) at time t.
fn spreads(p: &P, t: f64) -> (f64, f64) {
    let mut s = sim(p);
    s.advance_to(t).unwrap();
    (s.state()[2], s.state()[4])
}

#[test]
fn no_rigid_body_motion_when_bed_friction_is_uniform() {
    // δ_front = δ_rear: g' and f' never both vanish after the start.
    for zeta in [35.0, 40.0, 50.0, 60.0] {
        for xi in [1.0, 10.0, 1000.0] {
            let p = P { zeta, xi, ..BASE };
            let mut s = sim(&p);
            for k in 1..=200 {
                s.advance_to(0.05 * k as f64).unwrap();
                let y = s.state();
                assert!(y[GD].abs() > 0.0 || y[FD].abs() > 0.0, "zeta {zeta} xi {xi}: rigid at t = {}", s.t());
                assert_ne!(s.mode(), Mode::Stick);
            }
        }
    }
}

#[test]
fn large_xi_gives_linear_speed_and_small_xi_a_speed_maximum() {
    // Ξ > 1000: u_c close to linear in t, x_c close to quadratic.
    let p = P { xi: 1e4, ..BASE };
    let mut s = sim(&p);
    s.advance_to(1.0).unwrap();
    let rate = s.state()[UC];
    for t in [2.0, 5.0, 10.0] {
        s.advance_to(t).unwrap();
        let u = s.state()[UC];
        assert!((u / (rate * t) - 1.0).abs() < 0.02, "u_c({t}) = {u} vs linear {}", rate * t);
        let x = s.state()[XC];
        assert!((x / (rate * t * t / 2.0) - 1.0).abs() < 0.02, "x_c({t}) = {x}");
    }
    // Small Ξ: u_c rises to a maximum and then falls.
    let p = P { xi: 1.0, ..BASE };
    let mut s = sim(&p);
    let mut u = Vec::new();
    for k in 1..=300 {
        s.advance_to(0.1 * k as f64).unwrap();
        u.push(s.state()[UC]);
    }
    let imax = u.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)).unwrap().0;
    assert!(imax > 0 && imax < u.len() - 1, "the maximum is inside the run, at index {imax}");
    assert!(u[u.len() - 1] < 0.99 * u[imax], "the speed falls after its maximum");
}

#[test]
fn longitudinal_spreading_exceeds_cross_slope_except_eps_xy_half_on_steep_slopes() {
    for zeta in [40.0, 50.0, 60.0] {
        let (g, f) = spreads(&P { zeta, eps_x: 0.5, front: 35.0, rear: 25.0, ..BASE }, 10.0);
        assert!(g - 1.0 > f - 1.0, "zeta {zeta} eps_xy 1: g {g} f {f}");
    }
    let (g, f) = spreads(&P { zeta: 60.0, eps_x: 0.5, eps_xy: 0.5, front: 35.0, rear: 25.0, ..BASE }, 10.0);
    assert!(f - 1.0 > g - 1.0, "zeta 60 eps_xy 0.5: g {g} f {f}");
}

#[test]
fn steeper_slopes_spread_less_down_slope_and_larger_eps_x_spreads_more() {
    let g_at = |zeta: f64, eps_x: f64| spreads(&P { zeta, eps_x, ..BASE }, 5.0).0;
    assert!(g_at(40.0, 0.2) > g_at(50.0, 0.2) && g_at(50.0, 0.2) > g_at(60.0, 0.2));
    assert!(g_at(40.0, 0.1) < g_at(40.0, 0.2) && g_at(40.0, 0.2) < g_at(40.0, 0.3));
}

#[test]
fn larger_delta_delta_hinders_down_slope_spreading_and_smaller_xi_reduces_it() {
    let g_dd = |rear: f64| spreads(&P { front: 35.0, rear, ..BASE }, 5.0).0;
    assert!(g_dd(35.0) > g_dd(30.0) && g_dd(30.0) > g_dd(25.0) && g_dd(25.0) > g_dd(20.0));
    let gf = |xi: f64| spreads(&P { xi, ..BASE }, 5.0);
    let (lo, hi) = (gf(1.0), gf(100.0));
    assert!(lo.0 < hi.0 && lo.1 < hi.1, "Xi 1: {lo:?}, Xi 100: {hi:?}");
}
