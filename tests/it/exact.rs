//! Exact checks: closed forms, the stopping distance, the series at the hand-over, and the
//! measured convergence order of every method against the independent oracle.

use crate::common;

use avalanche_simsol::model::{Coefficients, DimensionlessInputs, UC, XC, centre_closed_form};
use avalanche_simsol::simulation::{EventKind, Mode, Simulation};
use avalanche_simsol::{Method, Model, Options, Parameters, Tolerances};

fn params(xi: f64, zeta_deg: f64, delta_deg: f64, u0: f64) -> Parameters {
    let d = DimensionlessInputs { eps_x: 0.2, xi, u0, ..DimensionlessInputs::FIG4 };
    Parameters::from_dimensionless(&d.with_degrees(zeta_deg, 35.0, delta_deg, delta_deg)).unwrap()
}

fn opts(method: Method, rtol: f64) -> Options {
    Options {
        method,
        tol: Tolerances { rtol, atol: rtol * 1e-2, h_fixed: 1e-2, h_max: f64::INFINITY },
        model: Model::Spreading,
        ..Options::default()
    }
}

#[test]
fn without_drag_the_centre_moves_as_u_equals_a_minus_c_times_t() {
    let p = params(f64::INFINITY, 45.0, 25.0, 0.0);
    let c = Coefficients::new(&p);
    for method in Method::ALL {
        for model in [Model::Spreading, Model::Rigid] {
            let mut sim = Simulation::new(p, Options { model, ..opts(method, 1e-9) }).unwrap();
            assert_eq!(*sim.coefficients(), c);
            for k in 1..=40 {
                let t = 0.25 * k as f64;
                sim.advance_to(t).unwrap();
                let (x, u) = (sim.state()[XC], sim.state()[UC]);
                let (xe, ue) = ((c.a - c.c) * t * t / 2.0, (c.a - c.c) * t);
                assert!((u - ue).abs() <= 1e-13 * ue.max(1.0), "{method} {model:?} t {t}: u {u} vs {ue}");
                assert!((x - xe).abs() <= 1e-13 * xe.max(1.0), "{method} {model:?} t {t}: x {x} vs {xe}");
            }
        }
    }
}

#[test]
fn a_pile_launched_on_a_gentle_slope_stops_at_u0_squared_over_2_c_minus_a() {
    let u0 = 1.5;
    let p = params(f64::INFINITY, 15.0, 25.0, u0);
    let c = Coefficients::new(&p);
    let (x_stop, t_stop) = (u0 * u0 / (2.0 * (c.c - c.a)), u0 / (c.c - c.a));
    for method in [Method::Dopri5, Method::Dop853, Method::Rodas4, Method::Auto] {
        for model in [Model::Spreading, Model::Rigid] {
            let mut deposit = None;
            let mut sim = Simulation::new(p, Options { model, ..opts(method, 1e-10) }).unwrap();
            sim.advance_to_with(2.0 * t_stop, &mut |e| {
                if e.kind == EventKind::Deposit {
                    deposit = Some(e.t)
                }
            })
            .unwrap();
            assert_eq!(sim.mode(), Mode::Deposited, "{method} {model:?}");
            let x = sim.state()[XC];
            // The 1e-9 speed threshold moves the deposit by ~1e-18; the rest is the tolerance.
            assert!((x - x_stop).abs() <= 1e-9 * x_stop, "{method} {model:?}: x {x} vs {x_stop}");
            let td = deposit.expect("a deposit event");
            assert!((td - t_stop).abs() <= 1e-8 * t_stop, "{method} {model:?}: t {td} vs {t_stop}");
            assert_eq!(sim.state()[UC], 0.0);
            assert_eq!(sim.state()[3], 0.0);
            assert_eq!(sim.state()[5], 0.0);
        }
    }
}

#[test]
fn rigid_pile_with_drag_matches_the_closed_form_riccati_solution() {
    // u' = a - k u², from rest: u = s tanh(r t), x = ln cosh(r t)/k.
    let p = params(10.0, 40.0, 30.0, 0.0);
    let c = Coefficients::new(&p);
    let (a, k) = (c.a - c.c, c.drag);
    let (s, r) = ((a / k).sqrt(), (a * k).sqrt());
    let mut sim = Simulation::new(p, Options { model: Model::Rigid, ..opts(Method::Dopri5, 1e-8) }).unwrap();
    for i in 1..=100 {
        let t = 0.1 * i as f64;
        sim.advance_to(t).unwrap();
        let (x, u) = (sim.state()[XC], sim.state()[UC]);
        assert!((u - s * (r * t).tanh()).abs() < 1e-14, "t {t}");
        assert!((x - (r * t).cosh().ln() / k).abs() < 1e-13 * x.max(1.0), "t {t}");
        assert_eq!(sim.state()[2], 1.0);
        assert_eq!(sim.state()[4], 1.0);
    }
    assert_eq!(sim.stats().steps, 0, "the rigid pile is closed form, not integrated");
}

#[test]
fn closed_form_covers_every_branch_and_agrees_with_the_ode() {
    // Each branch of u' = a - k u|u| against a fine RK4 integration of the same ODE.
    for (a, k, u0) in [
        (0.3, 0.0, 0.2),
        (0.3, 0.5, 0.1),
        (0.3, 0.5, 2.0),
        (0.3, 0.5, (0.3f64 / 0.5).sqrt()),
        (0.0, 0.5, 1.0),
        (-0.2, 0.5, 1.0),
        (-0.2, 0.0, 1.0),
    ] {
        let tau = 1.0;
        let (mut x, mut u) = (0.0f64, u0);
        let n = 20000;
        let h = tau / n as f64;
        let f = |u: f64| a - k * u * u.abs();
        for _ in 0..n {
            let k1 = f(u);
            let k2 = f(u + 0.5 * h * k1);
            let k3 = f(u + 0.5 * h * k2);
            let k4 = f(u + h * k3);
            let (l1, l2, l3, l4) = (u, u + 0.5 * h * k1, u + 0.5 * h * k2, u + h * k3);
            u += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            x += h / 6.0 * (l1 + 2.0 * l2 + 2.0 * l3 + l4);
        }
        let (xc, uc) = centre_closed_form(a, k, 0.0, u0, tau);
        assert!((xc - x).abs() < 1e-12 && (uc - u).abs() < 1e-12, "a {a} k {k} u0 {u0}: ({xc}, {uc}) vs ({x}, {u})");
    }
}

#[test]
fn series_matches_the_oracle_up_to_the_hand_over() {
    // The oracle integrates from t = 1e-5 with SciPy at rtol 1e-13; the run's series (of the
    // order its options take) is used up to the hand-over time chosen for the tolerance. Every
    // oracle row before the hand-over, and the hand-over state itself (one integrator step of the
    // oracle grid later), must agree within the tolerance.
    for name in ["fig4_stick", "gentle", "strong_drag", "stick_start", "eps_xy_half"] {
        let sc = common::scenario(name);
        let rows = common::rows(name);
        for rtol in [1e-4, 1e-6, 1e-8, 1e-10] {
            let p = sc.params();
            let sim = Simulation::new(p, opts(Method::Dopri5, rtol)).unwrap();
            let (series, _, ts, _) = sim.series().expect("starts from rest");
            assert_eq!(series.order(), opts(Method::Dopri5, rtol).series_order());
            assert!(ts >= 0.05 || name == "strong_drag", "{name} rtol {rtol:e}: hand-over only at {ts}");
            let mut checked = 0;
            for r in rows.iter().filter(|r| r.t <= ts) {
                let y = series.eval(r.t);
                for i in 0..6 {
                    let tol = rtol * 1e-2 + rtol * r.y[i].abs();
                    assert!(
                        (y[i] - r.y[i]).abs() <= tol,
                        "{name} rtol {rtol:e} t {} component {i}: series {} vs oracle {}",
                        r.t,
                        y[i],
                        r.y[i]
                    );
                }
                checked += 1;
            }
            // And the integrated solution continues it: at the first row after the hand-over.
            let r = rows.iter().find(|r| r.t > ts).unwrap();
            let mut s = sim;
            s.advance_to(r.t).unwrap();
            for i in 0..6 {
                assert!(
                    (s.state()[i] - r.y[i]).abs() <= 10.0 * rtol * r.y[i].abs().max(1.0),
                    "{name} rtol {rtol:e}: after hand-over, component {i}"
                );
            }
            if name != "strong_drag" {
                assert!(checked >= 1, "{name} rtol {rtol:e}: no oracle row before the hand-over {ts}");
            }
        }
    }
}

// The order is measured on a pile launched with u0 > 0 (stop_drag, before its stop at t ≈ 8.5):
// from rest the C/|u_c| term is singular at t = 0 and the first step after the hand-over limits
// a fixed-step method's accuracy.
#[test]
fn rk4_converges_with_order_four() {
    let e: Vec<f64> = [0.02, 0.01, 0.005]
        .iter()
        .map(|&h| {
            let sc = common::scenario("stop_drag");
            let mut sim = Simulation::new(sc.params(), sc.options(Method::Rk4, 1e-8, h)).unwrap();
            let mut worst: f64 = 0.0;
            for r in common::rows("stop_drag").iter().filter(|r| r.t <= 6.0) {
                sim.advance_to(r.t).unwrap();
                for i in 0..6 {
                    worst = worst.max((sim.state()[i] - r.y[i]).abs() / r.y[i].abs().max(1.0));
                }
            }
            worst
        })
        .collect();
    for w in e.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!((3.7..4.4).contains(&order), "rk4 observed order {order} from errors {e:?}");
    }
}

#[test]
fn adaptive_methods_converge_with_their_order_at_fixed_steps() {
    // Every step accepted at h = h_max (tolerances loose): the error ratio between h and h/2 is
    // 2^order. auto is dopri5 on this non-stiff case.
    for (method, hs, lo, hi) in [
        (Method::Dopri5, &[0.5, 0.25, 0.125][..], 4.6, 5.6),
        (Method::Auto, &[0.5, 0.25, 0.125], 4.6, 5.6),
        // h = 1 is not yet asymptotic, h = 0.125 reaches the oracle's own accuracy.
        (Method::Dop853, &[0.5, 0.25], 7.3, 8.8),
        (Method::Rodas4, &[0.25, 0.125, 0.0625], 3.6, 4.6),
    ] {
        let e: Vec<f64> = hs.iter().map(|&h| fixed_step_error(method, h)).collect();
        for w in e.windows(2) {
            let order = (w[0] / w[1]).log2();
            eprintln!("{method}: observed order {order:.2} from errors {e:?}");
            assert!((lo..hi).contains(&order), "{method}: observed order {order} from errors {e:?}");
        }
    }
}

fn fixed_step_error(method: Method, h: f64) -> f64 {
    let sc = common::scenario("stop_drag");
    let rows = common::rows("stop_drag");
    // The loosest tolerances the table accepts: with h_max = h every step is accepted.
    let mut o = sc.options(method, 0.1, 1e-2);
    o.tol.atol = 0.1;
    o.tol.h_max = h;
    let mut sim = Simulation::new(sc.params(), o).unwrap();
    let mut worst: f64 = 0.0;
    for r in rows.iter().filter(|r| r.t <= 6.0 && r.t > 0.0 && (r.t / 2.0 - (r.t / 2.0).round()).abs() < 1e-9) {
        sim.advance_to(r.t).unwrap();
        for i in 0..6 {
            worst = worst.max((sim.state()[i] - r.y[i]).abs() / r.y[i].abs().max(1.0));
        }
    }
    assert_eq!(sim.stats().rejected, 0);
    worst
}

#[test]
fn advancing_in_small_pieces_lands_on_each_time_and_keeps_the_step_size() {
    let sc = common::scenario("gentle");
    let mut one = Simulation::new(sc.params(), opts(Method::Dopri5, 1e-8)).unwrap();
    one.advance_to(10.0).unwrap();
    let mut many = Simulation::new(sc.params(), opts(Method::Dopri5, 1e-8)).unwrap();
    for k in 1..=1000 {
        let t = k as f64 * 0.01;
        many.advance_to(t).unwrap();
        assert_eq!(many.t(), t);
    }
    for i in 0..6 {
        assert!((one.state()[i] - many.state()[i]).abs() < 1e-7 * one.state()[i].abs().max(1.0));
    }
    // At most one extra (clipped) step per communication point, and no restarts of the history.
    assert!(many.stats().steps <= one.stats().steps + 1000, "{:?} vs {:?}", many.stats(), one.stats());
    assert!(many.stats().rejected <= one.stats().rejected + 5, "{:?} vs {:?}", many.stats(), one.stats());
}

#[test]
fn a_horizon_keeps_steps_from_going_past_it_without_limiting_later_targets() {
    let sc = common::scenario("gentle");
    let mut free = Simulation::new(sc.params(), opts(Method::Dopri5, 1e-6)).unwrap();
    let mut bounded = free;
    bounded.set_horizon(3.0);
    free.advance_to(3.0).unwrap();
    bounded.advance_to(3.0).unwrap();
    // The last step of the free run ends past 3 and the state at 3 is interpolated; the bounded
    // one lands on 3. Both agree to the tolerance.
    for i in 0..6 {
        assert!((free.state()[i] - bounded.state()[i]).abs() < 1e-5 * free.state()[i].abs().max(1.0));
    }
    // A target a rounding error past the horizon (a master's accumulated time) is reached too.
    bounded.advance_to(3.0 * (1.0 + 2.0 * f64::EPSILON)).expect("a hair past the horizon");
    bounded.advance_to(4.0).expect("a target past the horizon is still reached");
    assert_eq!(bounded.t(), 4.0);
}

#[test]
fn the_rear_moving_up_slope_is_located_where_u_c_equals_g_dot_whatever_the_output_grid() {
    use avalanche_simsol::simulation::EventKind;
    // stop_drag: a pile launched at u0 = 1 on a gentle slope extends while it slows; its rear
    // stops and turns up-slope before the pile deposits.
    let sc = common::scenario("stop_drag");
    let mut times = Vec::new();
    for dt in [0.1, 1.0, 3.0] {
        let mut sim = Simulation::new(sc.params(), sc.options(Method::Dopri5, 1e-10, 1e-2)).unwrap();
        let mut rear = None;
        let mut t = 0.0;
        while t < sc.t_end {
            t = (t + dt).min(sc.t_end);
            sim.advance_to_with(t, &mut |e| {
                if e.kind == EventKind::RearUpslope {
                    rear = Some(e.t);
                }
            })
            .unwrap();
        }
        times.push(rear.expect("the rear moves up-slope"));
        assert_eq!(sim.validity().rear_upslope_since, rear);
    }
    assert!(times.iter().all(|&t| (t - times[0]).abs() < 1e-9), "{times:?}");
    // At that time u_c − g' = 0, by the oracle's rows around it (linear interpolation).
    let rows = common::rows("stop_drag");
    let k = rows.iter().position(|r| r.t > times[0]).unwrap();
    let (a, b) = (&rows[k - 1], &rows[k]);
    let (ra, rb) = (a.y[1] - a.y[3], b.y[1] - b.y[3]);
    assert!(ra > 0.0 && rb < 0.0, "{ra} {rb}");
    let t_lin = a.t + (b.t - a.t) * ra / (ra - rb);
    assert!((t_lin - times[0]).abs() < 1e-3, "{t_lin} vs {}", times[0]);
}

/// Issue 17: a pile released barely moving (u0 in (0, 1e-13], down to the smallest subnormal) was
/// refused by every method ("step size too small", and "try rodas4" when rodas4 had failed). It
/// behaves like one at rest: it starts as the series from rest at the time that series moves at
/// u0, and its run is the run from rest shifted by that time, with every method.
#[test]
fn a_pile_released_barely_moving_runs_with_every_method_as_one_from_rest() {
    let fig4 = |u0: f64| {
        let d = DimensionlessInputs { u0, ..DimensionlessInputs::FIG4 };
        Parameters::from_dimensionless(&d.with_degrees(40.0, 35.0, 35.0, 25.0)).unwrap()
    };
    for method in Method::ALL {
        let o = opts(method, 1e-8);
        let mut rest = Simulation::new(fig4(0.0), o).unwrap();
        for u0 in [1e-13, 1e-16, 1e-300, f64::MIN_POSITIVE, 5e-324] {
            let mut events = Vec::new();
            let mut sim = Simulation::new_with(fig4(u0), o, &mut |e| events.push(e.kind)).unwrap();
            // Its state at release is the one given, to within the tolerances.
            let y = *sim.state();
            assert!(y[UC] > 0.0 && (y[UC] - u0).abs() <= 1e-15 * u0, "{method} u0 {u0:e}: u_c {:e}", y[UC]);
            assert!((0..6).all(|i| i == UC || (y[i] - [0.0, 0.0, 1.0, 0.0, 1.0, 0.0][i]).abs() <= 1e-12), "{y:?}");
            for k in 1..=20 {
                let t = 0.5 * k as f64;
                sim.advance_to_with(t, &mut |e| events.push(e.kind)).unwrap_or_else(|e| panic!("{method} {u0:e}: {e}"));
                rest.advance_to(t).unwrap();
                let (a, b) = (sim.state(), rest.state());
                let off = (0..6).map(|i| (a[i] - b[i]).abs() / b[i].abs().max(1.0)).fold(0.0, f64::max);
                assert!(off <= 1e-7, "{method} u0 {u0:e} at t = {t}: off the run from rest by {off:e}");
            }
            rest = Simulation::new(fig4(0.0), o).unwrap();
            // No start from rest (it was moving): the series hands over, and the stick follows.
            assert!(!events.contains(&EventKind::Start) && events.contains(&EventKind::Handover), "{events:?}");
            assert_eq!(sim.mode(), Mode::Stick, "{method} u0 {u0:e}");
        }
    }
}
