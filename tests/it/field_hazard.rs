//! Exceedance maps against an independent brute force: each member's peak at every cell centre
//! from a dense sampling of its run (the field evaluated at 4000 times, the covered stretches'
//! ends bisected, the best sample refined by golden sections), thresholded. Members are drawn
//! with weight at the edges: starts from rest and with an initial speed, narrow piles, piles that
//! contract and stop, both frames and thicknesses, a minimum depth.

use avalanche_simsol::field::history::{Scan, Timeline};
use avalanche_simsol::field::map::{self, Extent, Frame, Grid, Projection, Thickness};
use avalanche_simsol::field::{Snapshot, Units};
use avalanche_simsol::hazard::{Counts, Quantity, RowWork, Spec};
use avalanche_simsol::scenario::Scenario;
use avalanche_simsol::simulation::{Budget, Simulation};

fn example(name: &str) -> Scenario {
    Scenario::from_file(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples").join(name)).unwrap()
}

fn record(s: &Scenario) -> Timeline {
    let mut sim = Simulation::new(s.params, s.options).unwrap();
    sim.set_horizon(s.t_end);
    Timeline::record(&mut sim, s.t_end, &Budget::default()).unwrap()
}

/// A member's peak of `quantity` at the point `(x, y)` (dimensionless) by brute force, in the
/// quantity's unit: dimensionless depth `h` or squared speed, taken where `h > floor`; None
/// where the depth never exceeds the floor.
fn brute_peak(
    tl: &Timeline,
    snaps: &[(f64, Snapshot)],
    x: f64,
    y: f64,
    depth: bool,
    floor: f64,
    eps: f64,
) -> Option<f64> {
    let h = |s: &Snapshot| s.depth_extended(x, y);
    let q = |s: &Snapshot| if depth { h(s) } else { s.speed_sq_extended(x, y, eps) };
    let covered = |s: &Snapshot| h(s) > floor;
    let (mut best, mut best_k) = (None::<f64>, 0);
    let keep = |best: &mut Option<f64>, v: f64| *best = Some(best.map_or(v, |b: f64| b.max(v)));
    for (k, (_, s)) in snaps.iter().enumerate() {
        if covered(s) && best.is_none_or(|b| q(s) > b) {
            (best, best_k) = (Some(q(s)), k);
        }
    }
    // The ends of the covered stretches, bisected: a speed may peak where the flow arrives.
    for w in snaps.windows(2) {
        let ((ta, sa), (tb, sb)) = (w[0], w[1]);
        if covered(&sa) != covered(&sb) {
            let (mut a, mut b) = if covered(&sa) { (tb, ta) } else { (ta, tb) }; // a bare, b covered
            for _ in 0..200 {
                let m = 0.5 * (a + b);
                if covered(&tl.snapshot(m)) { b = m } else { a = m }
            }
            keep(&mut best, q(&tl.snapshot(b)));
        }
    }
    best?;
    // Golden sections about the best sample, over the covered time.
    let (t0, t1) = (snaps[best_k.saturating_sub(1)].0, snaps[(best_k + 1).min(snaps.len() - 1)].0);
    let f = |t: f64| {
        let s = tl.snapshot(t);
        if covered(&s) { q(&s) } else { f64::NEG_INFINITY }
    };
    let (mut a, mut b) = (t0, t1);
    let r = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..100 {
        let (c, d) = (b - r * (b - a), a + r * (b - a));
        if f(c) > f(d) { b = d } else { a = c }
    }
    keep(&mut best, f(0.5 * (a + b)).max(f64::MIN));
    best
}

struct Case {
    base: &'static str,
    /// Per member: (key, low, high) drawn uniformly.
    vary: &'static [(&'static str, f64, f64)],
    quantity: Quantity,
    projection: Projection,
    thickness: Thickness,
    min_depth: f64,
}

#[test]
fn exceedance_counts_are_the_brute_force_peaks_thresholded_cell_by_cell() {
    let cases = [
        Case {
            base: "physical_dam.toml",
            vary: &[("bed_rear_deg", 22.0, 27.0), ("voellmy_xi_m_per_s2", 300.0, 3000.0)],
            quantity: Quantity::Pressure,
            projection: Projection::Plane,
            thickness: Thickness::Normal,
            min_depth: 0.0,
        },
        Case {
            base: "physical_dam.toml",
            vary: &[("bed_front_deg", 30.0, 35.0), ("angle_deg", 37.0, 45.0)],
            quantity: Quantity::Depth,
            projection: Projection::Horizontal,
            thickness: Thickness::Vertical,
            min_depth: 0.0,
        },
        Case {
            base: "physical_100m.toml",
            vary: &[("initial_speed_m_per_s", 0.0, 30.0), ("semi_width_m", 40.0, 100.0)],
            quantity: Quantity::Speed,
            projection: Projection::Horizontal,
            thickness: Thickness::Normal,
            min_depth: 0.5,
        },
        Case {
            // Arriving on a gentler slope: the piles brake, contract and stop.
            base: "physical_100m.toml",
            vary: &[("angle_deg", 24.0, 30.0), ("initial_speed_m_per_s", 10.0, 30.0)],
            quantity: Quantity::Depth,
            projection: Projection::Plane,
            thickness: Thickness::Normal,
            min_depth: 1.0,
        },
        Case {
            base: "physical_100m.toml",
            vary: &[("angle_deg", 24.0, 30.0), ("initial_speed_m_per_s", 10.0, 30.0)],
            quantity: Quantity::Pressure,
            projection: Projection::Plane,
            thickness: Thickness::Vertical,
            min_depth: 0.2,
        },
    ];
    let mut u = crate::common::uniforms(2024);
    let (mut compared, mut skipped) = (0usize, 0usize);
    for (c, case) in cases.iter().enumerate() {
        let base = example(case.base);
        let base = if case.base == "physical_100m.toml" { base.with("t_end_s", 60.0).unwrap() } else { base };
        let members: Vec<Scenario> = (0..6)
            .map(|_| {
                let mut s = base.clone();
                for &(key, lo, hi) in case.vary {
                    // Weight at the edges: a third of the draws at a bound.
                    let w = u();
                    let v = if w < 0.15 {
                        lo
                    } else if w < 0.3 {
                        hi
                    } else {
                        lo + (hi - lo) * u()
                    };
                    s = s.with(key, v).unwrap();
                }
                s
            })
            .collect();
        // One raster over every member's footprint, about 48 cells along it.
        let runs: Vec<Timeline> = members.iter().map(record).collect();
        let mut ext: Option<Extent> = None;
        for (s, tl) in members.iter().zip(&runs) {
            let units = Units::new(s.params.scales, s.density);
            let scan = Scan::new(tl, units.eps_xy()).unwrap();
            let frame = Frame::new(0.0, 0.0, case.projection, case.thickness, s.params.tunables.zeta);
            let e = map::footprint_extent(&scan, &units, &frame);
            ext = Some(ext.map_or(e, |a| avalanche_simsol::hazard::union(&a, &e)));
        }
        let ext = ext.unwrap();
        let cell = (ext.xmax - ext.xmin).max(ext.ymax - ext.ymin) / 48.0;
        let grid = Grid::covering(&ext, cell, &Frame::default()).unwrap();
        // Thresholds across the range of the base's peaks: zones with boundaries in the raster.
        let top = match case.quantity {
            Quantity::Depth => 10.0,
            Quantity::Speed => 25.0,
            Quantity::Pressure => 180e3,
        };
        let thresholds: Vec<f64> = [0.02, 0.1, 0.3, 0.6].iter().map(|f| f * top).collect();
        let spec = Spec {
            quantity: case.quantity,
            thresholds: thresholds.clone(),
            min_depth: case.min_depth,
            grid,
            x0: 0.0,
            y0: 0.0,
            projection: case.projection,
            thickness: case.thickness,
        };
        let mut all = Counts::new(spec.clone()).unwrap();
        let mut work = RowWork::default();
        for (i, (s, tl)) in members.iter().zip(&runs).enumerate() {
            let units = Units::new(s.params.scales, s.density);
            let scan = Scan::new(tl, units.eps_xy()).unwrap();
            let mut one = Counts::new(spec.clone()).unwrap();
            one.add(&scan, &s.params, s.density, &mut work);
            all.merge(&one);
            let counts = one.counts();
            let frame = spec.frame(s.params.tunables.zeta);
            let (t0, t1) = tl.span();
            let snaps: Vec<(f64, Snapshot)> = (0..=4000)
                .map(|k| {
                    let t = t0 + (t1 - t0) * k as f64 / 4000.0;
                    (t, tl.snapshot(t))
                })
                .collect();
            let floor = frame.normal_depth(case.min_depth) / units.depth_m(1.0);
            for r in 0..grid.nrows {
                for col in 0..grid.ncols {
                    let x = units.x_of_m(frame.x_on_plane(grid.x_centre(col)));
                    let y = units.y_of_m(grid.y_centre(r));
                    let depth = case.quantity == Quantity::Depth;
                    let peak = brute_peak(tl, &snaps, x, y, depth, floor, units.eps_xy());
                    for (j, &th) in thresholds.iter().enumerate() {
                        // The threshold in the brute force's unit.
                        let (p, t) = match case.quantity {
                            Quantity::Depth => (peak, (frame.normal_depth(th) / units.depth_m(1.0)).max(floor)),
                            Quantity::Speed => (peak, (th / units.u_m_per_s(1.0)).powi(2)),
                            Quantity::Pressure => (peak, units.pressure_pa(1.0).recip() * th),
                        };
                        let exceeds = p.is_some_and(|p| p > t);
                        if p.is_some_and(|p| (p - t).abs() <= 1e-6 * t) {
                            skipped += 1;
                            continue;
                        }
                        let got = counts[(j * grid.nrows + r) * grid.ncols + col];
                        assert_eq!(
                            got,
                            exceeds as u32,
                            "case {c} member {i}: cell {col},{r} ({}, {}) threshold {th}: peak {p:?} vs {t}",
                            grid.x_centre(col),
                            grid.y_centre(r)
                        );
                        compared += 1;
                    }
                }
            }
        }
        assert_eq!(all.members(), members.len() as u64);
        let sum = all.counts();
        assert!(sum.iter().any(|&n| n > 0 && (n as usize) < members.len()), "case {c}: no cell in between");
    }
    assert!(
        compared > 50_000 && skipped < compared / 1000,
        "{compared} compared, {skipped} within 1e-6 of a threshold"
    );
}

#[test]
fn a_zone_touched_between_two_samples_is_found() {
    // The row where the 3 m depth zone of the dam reaches farthest across: there the zone exists
    // for a moment only, between two samples of the run (its margin peaks at 1e-8 above 0).
    let s = example("physical_dam.toml");
    let tl = record(&s);
    let units = Units::new(s.params.scales, s.density);
    let scan = Scan::new(&tl, units.eps_xy()).unwrap();
    let theta = 0.3; // 3 m of the 10 m pile, dimensionless
    let (t0, t1) = tl.span();
    let margin = |t: f64, y: f64| {
        let st = tl.state(t);
        let (g, f) = (st[avalanche_simsol::model::G], st[avalanche_simsol::model::F]);
        1.0 - (y / f).powi(2) - theta * g * f
    };
    let best = |y: f64| {
        let (mut bt, mut bm) = (t0, f64::NEG_INFINITY);
        for k in 0..=20_000 {
            let t = t0 + (t1 - t0) * k as f64 / 20_000.0;
            if margin(t, y) > bm {
                (bt, bm) = (t, margin(t, y));
            }
        }
        let h = (t1 - t0) / 20_000.0;
        let (mut a, mut b) = (bt - h, bt + h);
        for _ in 0..100 {
            let (c, d) = (b - 0.618 * (b - a), a + 0.618 * (b - a));
            if margin(c, y) > margin(d, y) { b = d } else { a = c }
        }
        (0.5 * (a + b), margin(0.5 * (a + b), y))
    };
    // Bisect for the row whose margin peaks at 1e-5.
    let (mut lo, mut hi) = (0.0, 2.0);
    for _ in 0..80 {
        let m = 0.5 * (lo + hi);
        if best(m).1 > 1e-8 { lo = m } else { hi = m }
    }
    let y = lo;
    let (tm, mm) = best(y);
    assert!(mm > 0.0 && mm < 2e-8, "{mm}");
    let samples_inside = scan.times().iter().filter(|&&t| margin(t, y) > 0.0).count();
    assert_eq!(samples_inside, 0, "the zone must lie between samples for this test");
    // A one-row raster through it, 41 cells across the zone's length.
    let st = tl.state(tm);
    let (xc, g) = (st[avalanche_simsol::model::XC], st[avalanche_simsol::model::G]);
    let half = g * mm.sqrt();
    let cell = units.x_m(4.0 * half) / 41.0;
    let grid = Grid::new(41, 1, units.x_m(xc - 2.0 * half), units.y_m(y) - 0.5 * cell, cell).unwrap();
    let spec = Spec {
        quantity: Quantity::Depth,
        thresholds: vec![units.depth_m(theta)],
        min_depth: 0.0,
        grid,
        x0: 0.0,
        y0: 0.0,
        projection: Projection::Plane,
        thickness: Thickness::Normal,
    };
    let mut counts = Counts::new(spec).unwrap();
    counts.add(&scan, &s.params, s.density, &mut RowWork::default());
    let got = counts.counts();
    let mut inside = 0;
    for (i, &c) in got.iter().enumerate() {
        let x = units.x_of_m(grid.x_centre(i));
        let yy = units.y_of_m(grid.y_centre(0));
        // The peak depth there by brute force, about the touch.
        let peak = (0..=4000)
            .map(|k| tm - 0.01 + 0.02 * k as f64 / 4000.0)
            .map(|t| avalanche_simsol::field::Snapshot::new(&tl.state(t)).depth_extended(x, yy))
            .fold(f64::NEG_INFINITY, f64::max);
        if (peak - theta).abs() > 1e-11 {
            assert_eq!(c, (peak > theta) as u32, "cell {i}: peak {peak} vs {theta}");
        }
        inside += (peak > theta) as usize;
    }
    assert!(inside > 10, "{inside} cells inside the touched zone");
}
