//! The flow field against facts that do not come from its own code: the volume of the pile, the
//! kinematics of its front, mass balance through a section and in the PDE, the geometry of the
//! volume downstream of a section, brute-force maxima, and the independent oracle's states.

use crate::common;

use avalanche_simsol::field::history::{Scan, Timeline, Work};
use avalanche_simsol::field::map::{self, Frame, Grid};
use avalanche_simsol::field::section::SectionHistory;
use avalanche_simsol::field::{Snapshot, Units};
use avalanche_simsol::model::{F, G, GD, State, UC, XC};
use avalanche_simsol::outputs::{Record, output};
use avalanche_simsol::scenario::Scenario;
use avalanche_simsol::simulation::{Budget, Simulation};
use avalanche_simsol::{Method, Options, Tolerances};
use std::f64::consts::{FRAC_PI_2, PI};

fn example(name: &str) -> Scenario {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples").join(name);
    Scenario::from_file(&p).unwrap()
}

fn record(s: &Scenario) -> (Simulation, Timeline) {
    let mut sim = Simulation::new(s.params, s.options).unwrap();
    sim.set_horizon(s.t_end);
    let tl = Timeline::record(&mut sim, s.t_end, &Budget::default()).unwrap();
    (sim, tl)
}

/// Gauss–Legendre nodes on [-1, 1] by the Golub–Welsch-free textbook Newton iteration, written
/// here apart from the crate's (which works on [0, 1]).
fn gauss(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            loop {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let k = k as f64;
                    (p0, p1) = (p1, ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k);
                }
                let dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-15 {
                    return (x, 2.0 / ((1.0 - x * x) * dp * dp));
                }
            }
        })
        .collect()
}

#[test]
fn the_volume_under_the_field_is_pi_over_2_to_rounding_at_every_output_time() {
    let s = example("fig04_eps_xy_1.toml");
    let (_, tl) = record(&s);
    let nodes = gauss(8);
    for k in 0..=100 {
        let t = 0.1 * k as f64;
        let y = tl.state(t);
        let snap = Snapshot::new(&y);
        // ∬ h dx dy over the footprint in polar coordinates x = x_c + g r cos θ, y = f r sin θ:
        // the integrand (1 − r²) r is a cubic in r (Gauss–Legendre exact) and constant in θ
        // (equal steps exact).
        let mut vol = 0.0;
        for &(z, w) in &nodes {
            let r = 0.5 * (z + 1.0);
            for j in 0..16 {
                let th = 2.0 * PI * j as f64 / 16.0;
                let h = snap.at(y[XC] + y[G] * r * th.cos(), y[F] * r * th.sin()).h;
                vol += 0.5 * w * r * h * 2.0 * PI / 16.0;
            }
        }
        vol *= y[G] * y[F];
        assert!((vol - FRAC_PI_2).abs() < 1e-14, "t = {t}: volume {vol}");
    }
}

#[test]
fn a_raster_sums_to_the_volume_as_its_cells_shrink() {
    let s = example("physical_100m.toml");
    let (_, tl) = record(&s);
    let units = Units::new(s.params.scales, 200.0);
    let exact = PI * 10.0 * 100.0 * 100.0 / 2.0;
    let mut errs = Vec::new();
    for cell in [8.0, 4.0, 2.0] {
        let ext = map::Extent { xmin: 100.0, xmax: 600.0, ymin: -200.0, ymax: 200.0 };
        let g = Grid::covering(&ext, cell, &Frame::default()).unwrap();
        let m = map::snapshot_maps(&tl.snapshot(tl.span().1 * 0.3), &g, &Frame::default(), &units);
        let v: f64 = m.depth.iter().sum::<f64>() * cell * cell;
        errs.push(((v - exact) / exact).abs());
    }
    assert!(errs[2] < 1e-4 && errs[2] < errs[0], "{errs:?}");
}

#[test]
fn the_velocity_at_the_front_is_the_front_speed_and_the_front_moves_with_it() {
    let s = example("physical_100m.toml");
    let (_, tl) = record(&s);
    let front_speed = output("front_speed").unwrap();
    let front = output("front").unwrap();
    for k in 1..60 {
        let t = s.t_end * k as f64 / 60.0;
        let y = tl.state(t);
        let r = Record { t, y, ..Record::of(&Simulation::new(s.params, s.options).unwrap()) };
        let snap = Snapshot::new(&y);
        let x_front = y[XC] + y[G] * (1.0 - 1e-12);
        let u = snap.at(x_front, 0.0).u * s.params.scales.velocity_x();
        let want = front_speed.value(&r).number();
        assert!((u - want).abs() <= 1e-9 * want.abs().max(1.0), "t = {t}: u {u} vs front speed {want}");
        // The front position's rate by central differences of the dense output.
        let d = 1e-4;
        let at = |t: f64| front.value(&Record { t, y: tl.state(t), ..r }).number();
        let rate = (at(t + d) - at(t - d)) / (2.0 * d * s.params.scales.time());
        assert!((rate - want).abs() < 1e-5 * want.abs().max(1.0), "t = {t}: d(front)/dt {rate} vs {want}");
    }
}

#[test]
fn mass_balance_holds_at_interior_points_by_finite_differences() {
    let s = example("fig04_eps_xy_1.toml");
    let (_, tl) = record(&s);
    let (dt, dx) = (1e-4, 1e-4);
    for &t in &[0.8, 2.0, 4.5, 6.0, 8.0] {
        let y = tl.state(t);
        let (at, bt) = (Snapshot::new(&tl.state(t - dt)), Snapshot::new(&tl.state(t + dt)));
        let sn = Snapshot::new(&y);
        for &(nu, mu) in &[(0.0, 0.0), (0.5, 0.3), (-0.6, -0.2), (0.2, -0.7)] {
            let (x, yy) = (y[XC] + y[G] * nu, y[F] * mu);
            let h_t = (bt.at(x, yy).h - at.at(x, yy).h) / (2.0 * dt);
            let flux_x = |x: f64| {
                let f = sn.at(x, yy);
                f.h * f.u
            };
            let flux_y = |yy: f64| {
                let f = sn.at(x, yy);
                f.h * f.v
            };
            let div = (flux_x(x + dx) - flux_x(x - dx)) / (2.0 * dx) + (flux_y(yy + dx) - flux_y(yy - dx)) / (2.0 * dx);
            let scale = h_t.abs().max(div.abs()).max(1e-3);
            assert!((h_t + div).abs() < 2e-6 * scale.max(1.0), "t = {t} at ({nu}, {mu}): h_t {h_t} + div {div}");
        }
    }
}

/// The volume of the paraboloid downstream of `x = x_s`: `∫_{ν_s}^1 (4/3)(1 − ν²)^{3/2} dν` in
/// closed form (the pile's volume is π/2 whatever g, f are).
fn downstream(nu: f64) -> f64 {
    let nu = nu.clamp(-1.0, 1.0);
    let prim = |v: f64| v * (5.0 - 2.0 * v * v) * (1.0 - v * v).sqrt() / 8.0 + 3.0 / 8.0 * v.asin();
    4.0 / 3.0 * (prim(1.0) - prim(nu))
}

#[test]
fn the_volume_through_a_section_is_the_pile_once_it_has_passed_and_the_cap_beyond_the_section_meanwhile() {
    let s = example("physical_dam.toml");
    let (_, tl) = record(&s);
    let units = Units::new(s.params.scales, 300.0);
    let scan = Scan::new(&tl, units.eps_xy()).unwrap();
    let mut work = Work::default();
    for xs_m in [150.0, 400.0, 800.0] {
        let xs = units.x_of_m(xs_m);
        let sec = SectionHistory::new(&scan, xs, &mut work);
        assert!(sec.last.is_some(), "the pile has passed {xs_m} m");
        assert!((sec.total - FRAC_PI_2).abs() < 1e-8, "{xs_m} m: total {} vs pi/2", sec.total);
        let (first, last) = (sec.first.unwrap(), sec.last.unwrap());
        for k in 0..=20 {
            let t = first + (last - first) * k as f64 / 20.0;
            let y = tl.state(t);
            let want = downstream((xs - y[XC]) / y[G]) - downstream((xs - 0.0) / 1.0);
            let got = sec.volume(&tl, t);
            assert!((got - want).abs() < 1e-7, "{xs_m} m, t = {t}: volume {got} vs cap {want}");
        }
        // The front reaches the section when x_c + g = x_s; the rear leaves when x_c − g = x_s.
        let yf = tl.state(first);
        let yl = tl.state(last);
        assert!((yf[XC] + yf[G] - xs).abs() < 1e-10 && (yl[XC] - yl[G] - xs).abs() < 1e-10);
    }
    // A section inside the released pile has its downstream part already past it.
    let sec = SectionHistory::new(&scan, 0.5, &mut work);
    assert_eq!(sec.first, Some(0.0));
    assert!((sec.total - (FRAC_PI_2 - downstream(0.5))).abs() < 1e-8, "{}", sec.total);
}

/// The flux through the section `x = xs` at `t` from the field itself: `∫ h u dy` along the
/// footprint's chord by Gauss–Legendre (exact: the integrand is quadratic in `y`).
fn flux_across(tl: &Timeline, xs: f64, t: f64, nodes: &[(f64, f64)]) -> f64 {
    let y = tl.state(t);
    let nu = (xs - y[XC]) / y[G];
    if nu.abs() >= 1.0 {
        return 0.0;
    }
    let (half, snap) = (y[F] * (1.0 - nu * nu).sqrt(), Snapshot::new(&y));
    nodes
        .iter()
        .map(|&(z, w)| {
            let f = snap.at(xs, half * z);
            w * half * f.h * f.u
        })
        .sum()
}

/// `∫_a^b q dt` split at the run's piece boundaries (where the dense output is smooth), each piece
/// in 8 equal parts of 8 Gauss nodes; an end that is a root of the coverage (`root_a`, `root_b`),
/// where `q` behaves like a 3/2 power, is smoothed by `t = t_root ± L τ²` over its piece.
fn time_integral(tl: &Timeline, q: &dyn Fn(f64) -> f64, a: f64, b: f64, root_a: bool, root_b: bool) -> f64 {
    let nodes = gauss(8);
    let mut cuts = vec![a];
    cuts.extend(tl.trajectory().pieces().iter().map(|p| p.t1).filter(|&t| t > a && t < b));
    cuts.push(b);
    let parts = 8;
    let mut sum = 0.0;
    for (k, w) in cuts.windows(2).enumerate() {
        let (l, r) = (w[0], w[1]);
        let len = r - l;
        let (from_l, from_r) = (root_a && k == 0, root_b && k + 2 == cuts.len());
        // t(τ) and dt/dτ for τ in [0, 1]: a root at the left end, at the right end, at both
        // (split in the middle), or at neither.
        let map = |tau: f64| -> (f64, f64) {
            if from_l && from_r {
                if tau < 0.5 {
                    (l + 2.0 * len * tau * tau, 4.0 * len * tau)
                } else {
                    let s = 1.0 - tau;
                    (r - 2.0 * len * s * s, 4.0 * len * s)
                }
            } else if from_l {
                (l + len * tau * tau, 2.0 * len * tau)
            } else if from_r {
                (r - len * (1.0 - tau) * (1.0 - tau), 2.0 * len * (1.0 - tau))
            } else {
                (l + len * tau, len)
            }
        };
        for j in 0..parts {
            let (t0, t1) = (j as f64 / parts as f64, (j + 1) as f64 / parts as f64);
            for &(z, wt) in &nodes {
                let (t, dt) = map(t0 + (t1 - t0) * 0.5 * (z + 1.0));
                sum += 0.5 * (t1 - t0) * wt * q(t) * dt;
            }
        }
    }
    sum
}

#[test]
fn the_volume_passed_is_the_time_integral_of_the_flux_of_the_field_across_the_section() {
    let tight = Options {
        method: Method::Dop853,
        tol: Tolerances { rtol: 1e-12, atol: 1e-14, h_fixed: 1e-2, h_max: f64::INFINITY },
        ..Options::default()
    };
    let nodes = gauss(4);
    // With tight tolerances the dense output moves at the state's own rates (ẋ_c = u_c, ġ = g')
    // to far below the check; at the default ones the two differ by the solver's tolerance.
    for (name, sections, options, tol) in [
        ("physical_dam.toml", vec![0.75, 2.0, 4.0, 8.0, 16.0], Some(tight), 1e-11),
        ("fig04_eps_xy_1.toml", vec![0.3, 2.0, 4.0], Some(tight), 1e-11),
        ("fig04_eps_xy_1.toml", vec![0.3, 2.0], None, 5e-9),
    ] {
        let mut s = example(name);
        if let Some(o) = options {
            s.options = o;
        }
        let (_, tl) = record(&s);
        let scan = Scan::new(&tl, 1.0).unwrap();
        let mut work = Work::default();
        let (t_start, t_end) = tl.span();
        for xs in sections {
            let sec = SectionHistory::new(&scan, xs, &mut work);
            let first = sec.first.unwrap();
            let q = |t: f64| flux_across(&tl, xs, t, &nodes);
            let from_root = first > t_start;
            let (end, end_root) = sec.last.map_or((t_end, false), |l| (l, true));
            let whole = time_integral(&tl, &q, first, end, from_root, end_root);
            assert!((sec.total - whole).abs() < tol, "{name} x_s = {xs}: total {} vs the integral {whole}", sec.total);
            for k in 1..10 {
                let t = first + (end - first) * k as f64 / 10.0;
                let want = time_integral(&tl, &q, first, t, from_root, false);
                let got = sec.volume(&tl, t);
                assert!((got - want).abs() < tol, "{name} x_s = {xs}, t = {t}: volume {got} vs the integral {want}");
            }
        }
    }
}

/// The maximum over the run of `f(state)` by brute force: 20 000 equal steps of the dense
/// output, then golden sections around the best.
fn brute_max(tl: &Timeline, f: &dyn Fn(&State) -> f64) -> f64 {
    let (t0, t1) = tl.span();
    let n = 20_000;
    let at = |t: f64| f(&tl.state(t));
    let (mut best_k, mut best) = (0, f64::NEG_INFINITY);
    for k in 0..=n {
        let v = at(t0 + (t1 - t0) * k as f64 / n as f64);
        if v > best {
            (best_k, best) = (k, v);
        }
    }
    let h = (t1 - t0) / n as f64;
    let (mut a, mut b) = ((t0 + h * (best_k as f64 - 1.0)).max(t0), (t0 + h * (best_k as f64 + 1.0)).min(t1));
    let r = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..80 {
        let (c, d) = (b - r * (b - a), a + r * (b - a));
        if at(c) > at(d) {
            b = d;
        } else {
            a = c;
        }
    }
    best.max(at(0.5 * (a + b)))
}

#[test]
fn peak_map_cells_match_a_brute_force_maximum_to_1e_6() {
    for name in ["fig04_eps_xy_1.toml", "physical_dam.toml"] {
        let s = example(name);
        let (_, tl) = record(&s);
        let units = Units::new(s.params.scales, 200.0);
        let scan = Scan::new(&tl, units.eps_xy()).unwrap();
        let frame = Frame::default();
        let ext = map::footprint_extent(&scan, &units, &frame);
        let cell = (ext.xmax - ext.xmin) / 23.0;
        let grid = Grid::covering(&ext, cell, &frame).unwrap();
        let maps = map::peak_maps(&scan, &grid, &frame, &units);
        let eps_xy = units.eps_xy();
        let mut checked = 0;
        for r in (0..grid.nrows).step_by(2) {
            for i in (r % 2..grid.ncols).step_by(2) {
                let (x, y) = (units.x_of_m(grid.x_centre(i)), units.y_of_m(grid.y_centre(r)));
                let cov = |st: &State| Snapshot::new(st).coverage(x, y);
                let depth = brute_max(&tl, &|st| Snapshot::new(st).depth_extended(x, y).max(0.0));
                let speed = brute_max(&tl, &|st| {
                    if cov(st) > 0.0 { Snapshot::new(st).speed_sq_extended(x, y, eps_xy) } else { 0.0 }
                });
                let k = r * grid.ncols + i;
                let (d, v) = (units.depth_m(depth), units.speed_m_per_s(speed));
                assert!(
                    (maps.depth[k] - d).abs() <= 1e-6 * d.max(1e-9 * units.depth_m(1.0)),
                    "{name} cell {i},{r}: peak depth {} vs brute force {d}",
                    maps.depth[k]
                );
                // The brute force samples the covered time only, so it stays below a peak at
                // the margin by up to its step times the margin's rate.
                assert!(
                    maps.speed[k] >= v * (1.0 - 1e-6) && maps.speed[k] <= v * (1.0 + 1e-3) + 1e-12,
                    "{name} cell {i},{r}: peak speed {} vs brute force {v}",
                    maps.speed[k]
                );
                checked += (d > 0.0) as usize;
            }
        }
        assert!(checked > 20, "{name}: {checked} covered cells checked");
    }
}

#[test]
fn probe_peaks_match_a_brute_force_maximum_also_just_after_arrival_and_before_exit() {
    // Points near the lateral margin of a narrow pile (eps_xy = 0.5): the speed there may peak
    // between the arrival (or the exit) and the nearest sample of the scan.
    let s = example("fig09_eps_x_0.2_eps_xy_0.5.toml");
    let (_, tl) = record(&s);
    let eps_xy = Units::new(s.params.scales, 200.0).eps_xy();
    let scan = Scan::new(&tl, eps_xy).unwrap();
    let mut work = Work::default();
    let mut checked = 0;
    for (x, y) in [(1.59, -0.8), (1.59, 0.8), (1.2, -0.85), (2.0, -0.75), (0.9, 0.9), (3.0, -0.6), (1.59, -0.81)] {
        let h = scan.analyse(x, y, &mut work);
        let cov = |st: &State| Snapshot::new(st).coverage(x, y);
        let speed = brute_max(&tl, &|st| {
            if cov(st) > 0.0 { Snapshot::new(st).speed_sq_extended(x, y, eps_xy) } else { 0.0 }
        });
        let depth = brute_max(&tl, &|st| Snapshot::new(st).depth_extended(x, y).max(0.0));
        let (Some(pv), Some(pd)) = (h.speed_sq, h.depth) else {
            assert_eq!((speed, depth), (0.0, 0.0), "({x}, {y}): no peaks, but brute force finds some");
            continue;
        };
        assert!(
            pv.value >= speed * (1.0 - 1e-6) && pv.value <= speed * (1.0 + 1e-3) + 1e-12,
            "({x}, {y}): peak speed² {} at t = {} vs brute force {speed}",
            pv.value,
            pv.t
        );
        assert!((pd.value - depth).abs() <= 1e-6 * depth.max(1e-9), "({x}, {y}): peak depth {} vs {depth}", pd.value);
        checked += 1;
    }
    assert!(checked >= 5, "{checked} covered points checked");
}

#[test]
fn a_point_on_the_centre_line_is_reached_when_the_oracles_front_reaches_it() {
    // The oracle's states (an independent SciPy solve) at 0.1 intervals, the front x_c + g
    // interpolated by cubic Hermite with its rate u_c + g': when it passes x, the margin
    // reaches (x, 0).
    let refs = common::rows("fig4_stick");
    let sc = common::scenario("fig4_stick");
    let opts = Options {
        method: Method::Dop853,
        tol: Tolerances { rtol: 1e-12, atol: 1e-14, h_fixed: 1e-2, h_max: f64::INFINITY },
        ..Options::default()
    };
    let mut sim = Simulation::new(sc.params(), opts).unwrap();
    let tl = Timeline::record(&mut sim, sc.t_end, &Budget::default()).unwrap();
    let scan = Scan::new(&tl, sc.params().eps_xy).unwrap();
    let mut work = Work::default();
    for &x in &[1.5, 2.5, 4.0, 6.0] {
        let front = |r: &common::Row| (r.y[XC] + r.y[G], r.y[UC] + r.y[GD]);
        let k = refs.windows(2).position(|w| front(&w[0]).0 < x && front(&w[1]).0 >= x).unwrap();
        let ((p0, m0), (p1, m1), h) = (front(&refs[k]), front(&refs[k + 1]), refs[k + 1].t - refs[k].t);
        let herm = |s: f64| {
            let (s2, s3) = (s * s, s * s * s);
            (2.0 * s3 - 3.0 * s2 + 1.0) * p0
                + (s3 - 2.0 * s2 + s) * h * m0
                + (-2.0 * s3 + 3.0 * s2) * p1
                + (s3 - s2) * h * m1
        };
        let (mut a, mut b) = (0.0, 1.0);
        for _ in 0..60 {
            let m = 0.5 * (a + b);
            if herm(m) < x { a = m } else { b = m }
        }
        let want = refs[k].t + h * a;
        let got = scan.analyse(x, 0.0, &mut work).arrival.unwrap();
        assert!((got - want).abs() < 1e-5, "x = {x}: arrival {got} vs the oracle's front {want}");
    }
}

#[test]
fn a_deposit_keeps_its_cells_covered_and_their_peak_is_reached_once() {
    let text = "[dimensionless]\neps_x = 0.1\neps_xy = 1.0\nxi = \"inf\"\nzeta_deg = 20.0\nphi_deg = 35.0\n\
                delta_front_deg = 25.0\ndelta_rear_deg = 25.0\nu0 = 0.5\n[run]\nt_end = 6.0\noutput_dt = 0.1\n";
    let s = Scenario::from_toml(text, "stop").unwrap();
    let (sim, tl) = record(&s);
    assert_eq!(sim.mode().name(), "deposited");
    let scan = Scan::new(&tl, 1.0).unwrap();
    let mut work = Work::default();
    let y = tl.state(s.t_end);
    let h = scan.analyse(y[XC], 0.0, &mut work);
    assert!(h.covered_at_end && h.passage_end.is_none(), "{h:?}");
    let peak = h.depth.unwrap();
    let truth = brute_max(&tl, &|st| Snapshot::new(st).depth_extended(y[XC], 0.0).max(0.0));
    assert!((peak.value - truth).abs() < 1e-9 * truth, "{} vs {truth}", peak.value);
}

#[test]
fn the_peak_depth_just_after_a_start_from_rest_is_the_dense_maximum() {
    // Points inside the release thicken while the pile starts and then thin: their peak lies in
    // the first samples, where the start from rest makes every rate 0. The two points,
    // then a seeded sweep over the release with weight at its margin.
    let s = example("physical_dam.toml");
    let (_, tl) = record(&s);
    let units = Units::new(s.params.scales, 300.0);
    let scan = Scan::new(&tl, units.eps_xy()).unwrap();
    let mut work = Work::default();
    let mut points = vec![(units.x_of_m(-10.0), units.y_of_m(99.0)), (units.x_of_m(20.0), units.y_of_m(15.0))];
    let mut u = common::uniforms(17);
    for _ in 0..300 {
        let r = if u() < 0.5 { 1.0 - 0.05 * u() } else { u().sqrt() };
        let th = 2.0 * PI * u();
        points.push((r * th.cos(), r * th.sin()));
    }
    let mut after_start = 0;
    for (x, y) in points {
        let h = scan.analyse(x, y, &mut work);
        let truth = brute_max(&tl, &|st| Snapshot::new(st).depth_extended(x, y).max(0.0));
        let pd = h.depth.expect("a point of the release is covered");
        assert!(
            (pd.value - truth).abs() <= 1e-6 * truth,
            "({x}, {y}): peak depth {} at t = {} vs the dense maximum {truth}",
            pd.value,
            pd.t
        );
        after_start += (pd.t > 0.0) as usize;
    }
    assert!(after_start > 100, "{after_start} points peak after the start");
}

#[test]
fn a_point_is_covered_by_one_rule_at_the_release_margin_with_an_initial_speed() {
    // With u0 > 0 the margin moves from the first instant: a point on it, or a rounding away
    // from it, is covered at the start exactly when its depth at t = 0 is positive, and is
    // reached later only if some later depth is.
    let text = "[pile]\nsemi_length_m = 100.0\nsemi_width_m = 100.0\nheight_m = 10.0\ninitial_speed_m_per_s = 25.0\n[friction]\ninternal_deg = 35.0\n\
                bed_front_deg = 35.0\nbed_rear_deg = 25.0\nvoellmy_xi_m_per_s2 = 1000.0\n[slope]\nangle_deg = 40.0\n[run]\nt_end_s = 20.0\noutput_dt_s = 0.5\n";
    let s = Scenario::from_toml(text, "moving").unwrap();
    let (_, tl) = record(&s);
    let scan = Scan::new(&tl, 1.0).unwrap();
    let mut work = Work::default();
    let at0 = tl.snapshot(0.0);
    let mut u = common::uniforms(5);
    let (mut covered, mut bare) = (0, 0);
    for k in 0..2000 {
        let th = 2.0 * PI * u();
        let (c, sn) = (th.cos(), th.sin());
        // On the margin as rounding gives it, or an ulp or two to either side.
        let (x, y) = match k % 5 {
            0 => (c, sn),
            1 => (c.next_up(), sn),
            2 => (c, sn.next_down()),
            3 => (c * (1.0 + 1e-15), sn),
            _ => ((0.6f64).copysign(c), (0.8f64).copysign(sn)),
        };
        let h = scan.analyse(x, y, &mut work);
        let depth0 = at0.at(x, y).h;
        if depth0 > 0.0 {
            covered += 1;
            assert_eq!(h.arrival, Some(0.0), "({x}, {y}) has depth {depth0} at t = 0: {h:?}");
            assert!(h.depth.is_some_and(|p| p.value >= depth0), "({x}, {y}): {h:?}");
        } else if let Some(a) = h.arrival {
            let p = h.depth.expect("a point reached has a peak depth");
            assert!(p.value > 0.0 && tl.snapshot(p.t).at(x, y).h > 0.0, "({x}, {y}) reached at {a}: {h:?}");
        } else {
            bare += 1;
            for j in 0..=400 {
                let t = tl.span().1 * j as f64 / 400.0;
                assert_eq!(tl.snapshot(t).at(x, y).h, 0.0, "({x}, {y}) never reached, but covered at t = {t}");
            }
        }
        // A probe followed while the run steps decides the start by the same rule.
        let sim = Simulation::new(s.params, s.options).unwrap();
        let st = avalanche_simsol::field::stations::Stations::new(&sim, &[(x, y)], &[], 200.0).unwrap();
        assert_eq!(st.values(sim.state()).probes[0].arrived, depth0 > 0.0, "({x}, {y}): the station at t = 0");
    }
    assert!(covered > 100 && bare > 100, "{covered} covered at the start, {bare} never reached");
}

#[test]
fn a_deposit_reaches_its_peak_depth_when_it_stops() {
    // A pile arriving on a gentler slope brakes and contracts: the depth over the place where
    // it stops grows until it is deposited and then stays; its peak is reached at the stop.
    let text = "[pile]\nsemi_length_m = 30.0\nsemi_width_m = 20.0\nheight_m = 2.0\ninitial_speed_m_per_s = 25.0\n[friction]\ninternal_deg = 33.0\n\
                bed_front_deg = 24.0\nbed_rear_deg = 22.0\nvoellmy_xi_m_per_s2 = 1000.0\n[slope]\nangle_deg = 18.0\n[run]\nt_end_s = 300.0\noutput_dt_s = 1.0\n";
    let s = Scenario::from_toml(text, "runout").unwrap();
    let (sim, tl) = record(&s);
    assert_eq!(sim.mode().name(), "deposited");
    let stop = tl.events().iter().find(|e| e.kind == avalanche_simsol::simulation::EventKind::Deposit);
    let stop = stop.expect("a deposit event").t;
    let scan = Scan::new(&tl, s.params.eps_xy).unwrap();
    let mut work = Work::default();
    let y = tl.state(s.t_end);
    let mut checked = 0;
    for (dx, dy) in [(0.0, 0.0), (0.5, 0.0), (0.9, 0.0), (0.97, 0.0), (0.8, 0.3), (0.6, -0.6)] {
        let (x, yy) = (y[XC] + dx * y[G], dy * y[F]);
        let h = scan.analyse(x, yy, &mut work);
        let p = h.depth.unwrap();
        assert!(h.covered_at_end && p.t <= stop, "({x}, {yy}): peak depth at {} after the stop at {stop}", p.t);
        if tl.snapshot(stop).depth_extended(x, yy) == p.value {
            assert_eq!(p.t, stop, "({x}, {yy}): the plateau's value is reached at the stop");
            checked += 1;
        }
    }
    assert!(checked > 0, "no point peaks on the plateau");
}

#[test]
fn with_a_minimum_depth_a_point_is_covered_and_peaks_only_where_the_depth_exceeds_it() {
    let s = example("physical_dam.toml");
    let (_, tl) = record(&s);
    let eps_xy = s.params.eps_xy;
    let d = 0.1; // 1 m of the dam's 10 m
    let scan = Scan::with_min_depth(&tl, eps_xy, d).unwrap();
    let mut work = Work::default();
    let mut u = common::uniforms(11);
    let mut reached = 0;
    for _ in 0..60 {
        let (x, y) = (-1.0 + 9.0 * u(), 1.8 * (u() - 0.5));
        let h = scan.analyse(x, y, &mut work);
        let deep = |st: &State| Snapshot::new(st).depth_extended(x, y) > d;
        let speed =
            brute_max(&tl, &|st| if deep(st) { Snapshot::new(st).speed_sq_extended(x, y, eps_xy) } else { 0.0 });
        let depth = brute_max(&tl, &|st| Snapshot::new(st).depth_extended(x, y));
        match (h.arrival, h.speed_sq) {
            (None, _) => assert!(depth <= d * (1.0 + 1e-9), "({x}, {y}) never deeper than {d}, but {depth}"),
            (Some(a), Some(p)) => {
                reached += 1;
                assert!((Snapshot::new(&tl.state(a)).depth_extended(x, y) - d).abs() < 1e-9 || a == tl.span().0);
                // The brute force samples the deep stretch only: below a peak at its end by up to its
                // step times the rate there.
                assert!(
                    p.value >= speed * (1.0 - 1e-6) && p.value <= speed * (1.0 + 3e-3) + 1e-12,
                    "({x}, {y}): {} vs {speed}",
                    p.value
                );
                let end = h.passage_end.map_or(0.0, |e| Snapshot::new(&tl.state(e)).depth_extended(x, y) - d);
                assert!(end.abs() < 1e-9, "({x}, {y}): the depth at the passage end is {d} + {end}");
                assert!((h.depth.unwrap().value - depth).abs() <= 1e-6 * depth, "({x}, {y})");
            }
            (Some(_), None) => panic!("({x}, {y}): reached without a peak speed"),
        }
    }
    assert!(reached > 15, "{reached} points reached");
}

/// A dam-like scenario of the sweep below: `kind` 0 a flow down a steep slope from rest, 1 a pile
/// launched on a gentle slope that deposits, 2 a pile whose front brakes harder than its rear
/// (it contracts down-slope); the friction, drag, size, method and tolerance drawn from `u`.
fn swept_scenario(kind: usize, u: &mut impl FnMut() -> f64) -> Scenario {
    let mut pick = |lo: f64, hi: f64| lo + (hi - lo) * u();
    let (slope, front, rear, speed) = match kind {
        0 => (pick(32.0, 45.0), pick(30.0, 36.0), pick(20.0, 30.0), 0.0),
        1 => (pick(18.0, 26.0), pick(30.0, 34.0), pick(28.0, 33.0), pick(10.0, 35.0)),
        _ => (pick(35.0, 45.0), pick(20.0, 27.0), pick(28.0, 34.0), pick(0.0, 10.0)),
    };
    let (length, width, height) = (pick(30.0, 150.0), pick(20.0, 150.0), pick(2.0, 12.0));
    let xi = 10f64.powf(pick(2.3, 3.7));
    let t_end = pick(30.0, 100.0);
    let method = ["dopri5", "dop853", "rodas4", "auto"][(pick(0.0, 4.0) as usize).min(3)];
    let rtol = 10f64.powf(pick(-9.0, -4.0));
    let toml = format!(
        "[pile]\nsemi_length_m = {length}\nsemi_width_m = {width}\nheight_m = {height}\ninitial_speed_m_per_s = {speed}\n\
         [friction]\ninternal_deg = 38.0\nbed_front_deg = {front}\nbed_rear_deg = {rear}\nvoellmy_xi_m_per_s2 = {xi}\n\
         [slope]\nangle_deg = {slope}\n[run]\nt_end_s = {t_end}\noutput_dt_s = 1.0\nmethod = \"{method}\"\nrtol = {rtol}\n"
    );
    Scenario::from_toml(&toml, "swept").unwrap_or_else(|e| panic!("{toml}: {e}"))
}

/// The scan `runner::locate` makes, which samples only the pieces of the run in which the pile
/// can reach a station (`Scan::around`), gives every station the history the scan of the whole
/// run gives (bit for bit), and both agree with a brute force on the dense output: 20,000
/// samples of the run, every covered sample inside a located interval, every interval covered, the
/// peaks the largest values sampled. Random dam-like runs (a flow, a deposit, a contracting pile;
/// each adaptive method), with stations at the edges: on the release margin, just inside and beyond the
/// front at the end (the run-out of a deposit, reached at the last instant), at the rear at the end,
/// just inside and beyond the farthest the front ever gets, and at random.
#[test]
fn a_scan_around_the_stations_is_the_scan_of_the_whole_run_and_agrees_with_brute_force() {
    use avalanche_simsol::field::history::PointHistory;
    use avalanche_simsol::runner::{Follow, locate};
    use avalanche_simsol::scenario::{FieldSetup, Length, ProbeSpec, SectionSpec};
    let mut u = common::uniforms(1818);
    let (mut windowed, mut reached, mut missed, mut cases) = (0, 0, 0, 0);
    for case in 0..30 {
        let s = swept_scenario(case % 3, &mut u);
        let units = Units::new(s.params.scales, 300.0);
        let (_, tl) = record(&s);
        let (t0, t1) = tl.span();
        // The brute force's samples, and the farthest the front gets.
        let m = 20_000;
        let dense: Vec<(f64, Snapshot)> = (0..=m)
            .map(|k| {
                let t = if k == m { t1 } else { t0 + (t1 - t0) * k as f64 / m as f64 };
                (t, tl.snapshot(t))
            })
            .collect();
        let reach = dense.iter().map(|(_, sn)| sn.xc() + sn.g()).fold(f64::NEG_INFINITY, f64::max);
        let f_max = dense.iter().map(|(_, sn)| sn.f()).fold(0.0, f64::max);
        let end = tl.snapshot(t1);
        let (front, rear, g) = (end.xc() + end.g(), end.xc() - end.g(), end.g());
        // Even cases: every edge and random points over the whole run. Odd ones: a dam somewhere
        // down the track (its probes, its section), with the front at the end or the farthest
        // the front gets, so that most of the run is left unsampled.
        let edges = [
            (1.0, 0.0),
            (-1.0, 0.0),
            (0.0, 1.0),
            (front - 1e-7 * g, 0.0),
            (front + 1e-7 * g, 0.0),
            (rear + 1e-7 * g, 0.0),
            (rear - 1e-7 * g, 0.3 * end.f()),
            (reach - 1e-6 * g, 0.0),
            (reach + 1e-6 * g, 0.0),
        ];
        let mut points = Vec::new();
        if case % 2 == 0 {
            points.extend(edges);
            for _ in 0..5 {
                points.push((-1.5 + (reach + 2.5) * u(), f_max * (2.4 * u() - 1.2)));
            }
        } else {
            let dam = 2.0 + (reach - 2.0).max(0.0) * (0.2 + 0.6 * u());
            points.extend([(dam, 0.0), (dam, f_max * (2.4 * u() - 1.2)), (dam + 0.1 * u(), f_max * u())]);
            points.extend(if case % 4 == 1 { &edges[3..5] } else { &edges[7..9] });
        }
        let field = FieldSetup {
            probes: points
                .iter()
                .enumerate()
                .map(|(k, &(x, y))| ProbeSpec { name: format!("p{k}"), x: Length::Scaled(x), y: Length::Scaled(y) })
                .collect(),
            sections: [points[0].0, front - 1e-7 * g, reach + 1e-6 * g, points[2].0]
                .iter()
                .enumerate()
                .map(|(k, &x)| SectionSpec { name: format!("s{k}"), x: Length::Scaled(x) })
                .collect(),
            ..FieldSetup::default()
        };
        let mut sim =
            avalanche_simsol::runner::start(&s.plan(), &field, Follow::Pile, s.t_end, &mut |_| {}).unwrap().sim;
        let found = locate(&s.plan(), &field, &Budget::default(), &mut sim).unwrap();
        assert_eq!((sim.t(), sim.state()), (tl.span().1, &tl.state(tl.span().1)), "case {case}: the same run");
        let whole = Scan::new(&tl, units.eps_xy()).unwrap();
        let xs: Vec<f64> = points.iter().map(|p| p.0).collect();
        windowed += usize::from(Scan::around(&tl, units.eps_xy(), &xs).unwrap().times().len() < whole.times().len());
        let mut work = Work::default();
        for (k, &(x, y)) in points.iter().enumerate() {
            let full: PointHistory = whole.analyse(x, y, &mut work);
            assert_eq!(found.probes[k], full, "case {case}, probe ({x}, {y}): around the stations vs the whole run");
            // The brute force: every covered sample in a located interval, each interval covered.
            let cov = |t: f64| tl.snapshot(t).coverage(x, y);
            let eps = 1e-9 * (1.0 + t1.abs());
            let inside = |t: f64| work.intervals.iter().any(|iv| t >= iv.a - eps && t <= iv.b + eps);
            let (mut depth, mut speed) = (None::<f64>, None::<f64>);
            let mut keep = |sn: &Snapshot| {
                depth = Some(depth.unwrap_or(0.0).max(sn.depth_extended(x, y)));
                speed = Some(speed.unwrap_or(0.0).max(sn.speed_sq_extended(x, y, units.eps_xy())));
            };
            for (k, (t, sn)) in dense.iter().enumerate() {
                if sn.coverage(x, y) > 0.0 {
                    assert!(inside(*t), "case {case}, ({x}, {y}): covered at t = {t}, outside {:?}", work.intervals);
                    keep(sn);
                }
                // Where the point is reached or left between two samples, the crossing by bisection
                // (the speed peaks there when the front arrives fast).
                if let Some((tp, sp)) = k.checked_sub(1).map(|j| &dense[j])
                    && (sp.coverage(x, y) > 0.0) != (sn.coverage(x, y) > 0.0)
                {
                    let (mut bare, mut covered) = if sn.coverage(x, y) > 0.0 { (*tp, *t) } else { (*t, *tp) };
                    for _ in 0..100 {
                        let mid = 0.5 * (bare + covered);
                        if cov(mid) > 0.0 { covered = mid } else { bare = mid }
                    }
                    keep(&tl.snapshot(covered));
                }
            }
            for iv in &work.intervals {
                assert!(cov(0.5 * (iv.a + iv.b)) > 0.0, "case {case}, ({x}, {y}): {iv:?} is not covered");
                for (end, root) in [(iv.a, iv.a_root), (iv.b, iv.b_root)] {
                    assert!(!root || cov(end).abs() < 1e-9, "case {case}, ({x}, {y}): coverage {} at {end}", cov(end));
                }
            }
            match (full.depth, full.speed_sq, depth, speed) {
                (Some(pd), Some(pv), Some(d), Some(v)) => {
                    // The largest sampled depth refined by golden sections between its neighbours.
                    let best = dense.iter().position(|(_, sn)| sn.depth_extended(x, y) == d).unwrap_or(0);
                    let at = |t: f64| tl.snapshot(t).depth_extended(x, y);
                    let (mut a, mut b) = (dense[best.saturating_sub(1)].0, dense[(best + 1).min(m)].0);
                    for _ in 0..80 {
                        let (c, e) = (b - 0.618 * (b - a), a + 0.618 * (b - a));
                        if at(c) > at(e) { b = e } else { a = c }
                    }
                    let d = d.max(at(0.5 * (a + b)));
                    assert!(
                        pd.value >= d - 1e-12 && pd.value <= d + 1e-9 * d.max(1e-3),
                        "case {case}: depth {pd:?} vs {d}"
                    );
                    assert!(
                        pv.value >= v - 1e-12 && pv.value <= v * (1.0 + 1e-3) + 1e-9,
                        "case {case}: speed {pv:?} vs {v}"
                    );
                    reached += 1;
                }
                // A touch between the brute force's samples, found (and checked covered) above.
                (Some(_), Some(_), None, None) => assert!(!work.intervals.is_empty()),
                (None, None, None, None) => missed += 1,
                other => panic!("case {case}, ({x}, {y}): peaks {other:?}"),
            }
        }
        for (k, sec) in field.sections.iter().enumerate() {
            let xs = sec.x.x(&units);
            let full = SectionHistory::new(&whole, xs, &mut work);
            let got = &found.sections[k];
            assert_eq!(
                (got.first, got.last, got.covered_at_end, got.total),
                (full.first, full.last, full.covered_at_end, full.total),
                "case {case}, section {xs}"
            );
        }
        cases += 1;
    }
    assert_eq!(cases, 30);
    assert!(windowed >= 12, "{windowed} of 30 runs scanned around their stations only");
    assert!(reached >= 120 && missed >= 50, "{reached} probes reached, {missed} never");
}
